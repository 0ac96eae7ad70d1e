//! # ascent-core
//!
//! The physics core of the `ascent` rocket-ascent simulator: vehicles,
//! bodies and atmospheres, equations of motion, integrators with event
//! location, Keplerian orbits, the flight sequencer, and the textbook Δv
//! estimators of seed 002.
//!
//! Pure: no file or terminal I/O, no global state, no panics on any input —
//! every fallible call returns a `Result`. Units are SI (m, s, kg, N, Pa,
//! rad) inside; states are in the body-centred inertial frame.
//!
//! ```
//! use ascent_core::Options;
//! let f = ascent_core::load_str(ascent_core::ZMAP_TOML)?;          // the seed's vehicle
//! let flight = ascent_core::simulate(&f.vehicle, &f.mission, &Options::default())?;
//! let orbit = flight.final_orbit.expect("the seed's vehicle reaches orbit");
//! assert_eq!(flight.outcome, ascent_core::Outcome::Orbit);
//! assert!(orbit.periapsis_altitude_m > 70e3); // above Kerbin's air
//! println!("{:?}: periapsis {:.0} m", flight.outcome, orbit.periapsis_altitude_m);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
// The core promises no undefined behaviour on any input; its fuzzing runs
// without AddressSanitizer on that account (fuzz/RESULTS.md).
#![forbid(unsafe_code)]

mod atmosphere;
mod body;
mod check;
mod constants;
mod dynamics;
mod environment;
mod epoch;
mod estimate;
mod figure;
mod file;
mod flight;
mod gravity;
mod guidance;
mod integrate;
mod mission;
mod orbit;
mod roots;
mod staging;
mod studies;
mod vector;
mod vehicle;
mod wind;

// The public surface: every module above is private, and what a user of
// the crate reaches is listed here, by hand. A new public item is a line
// below (and a doc example); an item not listed is the crate's own.

// The vector type of every state.
pub use vector::Vec3;

// The vehicle file: load, echo, the schema of its keys.
pub use file::schema;
pub use file::{
    custom_body_name, line_col, load_str, load_str_with, parse_cutoff, parse_direction, LoadError, VehicleFile,
};
pub use file::{echo, fmt_num, MAX_ECHO_CHARS, MAX_IGNITIONS, ZMAP_TOML};

// The vehicle, its parts and its sequence of events.
pub use check::{Problem, MAX_THRUST_N};
pub use vehicle::curve;
pub use vehicle::sequence;
pub use vehicle::trigger;
pub use vehicle::{stage_place, Aero, DragTable, DragTableProblem, Engine, Field, Place, Stage, Vehicle, VehicleError};
pub use vehicle::{
    MAX_AREA_M2, MAX_DRAG_COEFFICIENT, MAX_DRAG_TABLE_POINTS, MAX_ENGINE_COUNT, MAX_EXHAUST_VELOCITY_M_S,
    MAX_MASS_FLOW_KG_S, MAX_MASS_KG, MAX_PROPELLANT_RATIO, MAX_STAGES, MIN_EXHAUST_VELOCITY_M_S, MIN_MASS_FLOW_KG_S,
    MIN_MASS_KG,
};

// The planet: bodies, atmospheres, the environment and gravity seams.
pub use atmosphere::{ksp, us76};
pub use atmosphere::{Air, Atmosphere, AIR_GAMMA, ORBIT_DENSITY_KG_M3, US76_DEFAULT_TOP_M};
pub use atmosphere::{KSP_KERBIN_EQUIVALENT_SCALE_HEIGHT_M, US76_EQUIVALENT_SCALE_HEIGHT_M};
pub use body::{Body, GravityModel, GroundModel, PRESETS};
pub use body::{MAX_ATMOSPHERE_TOP_M, MAX_MU_M3_S2, MAX_RADIUS_M, MAX_SCALE_HEIGHT_M, MAX_SURFACE_DENSITY_KG_M3};
pub use body::{MAX_SURFACE_PRESSURE_PA, MIN_ATMOSPHERE_TOP_M, MIN_MU_M3_S2, MIN_RADIUS_M, MIN_SCALE_HEIGHT_M};
pub use constants::{G0, G_SEED_000};
pub use environment::{CoRotating, Environment};
pub use epoch::{format_utc, gmst_rad, parse_utc};
pub use figure::{Figure, MAX_FLATTENING, WGS84_FLATTENING};
pub use gravity::{nodal_regression_rad_s, sun_synchronous_inclination_rad, SUN_MEAN_MOTION_RAD_S};
pub use gravity::{Gravity, GravityField, InverseSquare, Oblateness, EARTH_J2, J2, MAX_J2};
pub use wind::{
    parse_wind_text, Wind, WindKnot, WindPoint, WindTable, WindTextError, WindTextProblem, MAX_WIND_POINTS,
};

// The mission: target, site, guidance and the numerical options.
pub use guidance::law::{self, Law};
pub use guidance::DEFAULT_CYCLE_FRACTION;
pub use guidance::{exponential_pitch, interpolate, null_radial_pitch, CIRCULARISATION_MAX_PITCH_RAD, Q_LIMITER_GAIN};
pub use guidance::{Exponential, GravityTurn, PitchTable, Seed, Steer, UpperLaw, MAX_PITCH_TABLE_POINTS};
pub use mission::{AltitudeFloor, PathConstraints, RISE_TILT_TOLERANCE_DEG};
pub use mission::{ClosedLoop, Cutoff, LaunchDirection, LaunchSite, Mission, MissionError, Options, Target};
pub use mission::{Guidance, KickTrigger, TableAxis, Targeting, ThrottleLimits, Timed, Upper, Yaw};
pub use mission::{Parking, MAX_PARKING_COAST_S, MIN_SAMPLE_INTERVAL_S};
pub use mission::{Raan, Schedule, MAX_WINDOW_S};

// A flight: simulate, its report, its telemetry.
pub use flight::{argument_of_latitude, BurnKind, BurnReport};
pub use flight::{
    checked_constraints, PathCheck, PathConstraint, PathPeak, PathReport, PathStatus, ACTIVE_FRACTION,
    ALPHA_MIN_SPEED_M_S,
};
pub use flight::{
    drag_impact, Drop, DropFate, DropKind, DropPoint, Ground, ImpactPoint, BURN_UP_FRACTION, JSON_SCHEMA_VERSION,
};
pub use flight::{
    method_by_name, segment_limit, simulate, simulate_extended, simulate_with, Extras, BASE_SEGMENTS, GROUND_M,
    MAX_SAMPLES, MAX_SEGMENTS,
};
pub use flight::{
    Cell, Discard, Sample, SampleEvent, StageSet, TelemetrySink, COLUMNS, COLUMN_COUNT, LEADING_COLUMNS,
    STAGE_SET_CAPACITY,
};
pub use flight::{
    CircularisationEnd, CircularisationReport, CutoffReport, DeltaVBudget, EventName, EventRecord, FinalOrbit, Flight,
    FlightError, GuidanceEnd, GuidanceReport, HighestPoint, Highlights, LaunchReport, MaxQ, OrbitJ2, Outcome, Phase,
    Reason, StageReport, Summary, TargetMiss,
};
pub use flight::{Remedy, Tolerances, Unmet, Verdict, APSIS_TOLERANCE_M};

// The equations of motion and the integrators.
pub use dynamics::{EventKind, Propulsion, Segment, State, IDEAL, STATE_LEN};
pub use integrate::{solve, solve_observed, Dense, Direction, IntegrateError, Method, Observer, Settings, Stats};
pub use integrate::{Stop, System, Unobserved, RK4_STABILITY_LIMIT};
pub use roots::{anderson_bjorck, illinois, Bracket, IllinoisSettings, Root, RootError, Termination};

// The staging walk: the stages' burns and masses.
pub use staging::{attached_mass_kg, burn_time_for_dv, burns, next_group, pad_state, separating, Burn, Burns};

// Orbits from states, and Kepler's equation.
pub use orbit::PARABOLIC_TOLERANCE;
pub use orbit::{apsides, perifocal_state, time_to_apoapsis, Conic, ConicKind, Elements, OrbitError};
pub use orbit::{
    barker_mean_anomaly, eccentric_anomaly, eccentric_to_true_anomaly, hyperbolic_anomaly, hyperbolic_max_true_anomaly,
    hyperbolic_to_true_anomaly, mean_anomaly_elliptic, mean_anomaly_hyperbolic, parabolic_true_anomaly,
    true_to_eccentric_anomaly, true_to_hyperbolic_anomaly,
};
pub use orbit::{circular_speed, hyperbolic_excess_speed, parabolic_speed, period, vis_viva_speed};
pub use orbit::{impact_on_sphere, ConicImpact};

// The textbook estimators of seed 002, one namespace per chapter, and the
// budget built from them.
pub use estimate::budget;
pub use estimate::{drag, gravity_turn, impulsive, multistage, rotation, tsiolkovsky};
pub use estimate::{EstimateError, EARTH_MU_BOOK_M3_S2, EARTH_RADIUS_BOOK_M, GRAVITATIONAL_CONSTANT_BOOK};

// Studies of many flights: tuning, payload, sweeps and Monte Carlo, the
// published experiments.
pub use studies::{batch, optimize, payload, tune, window};
pub use studies::{gravity_turn, work_precision, ExperimentError, GravityTurnRun, WorkPrecisionPoint};
