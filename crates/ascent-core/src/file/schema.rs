//! The one declaration of the vehicle file's keys: each key's path as the
//! file spells it (`stage[].engines[].isp_vac_s`), its kind and unit, the
//! rule its value must meet, a one-line doc, and how a number is read from
//! and written to the built [`Vehicle`](crate::vehicle::Vehicle)/[`Mission`](crate::mission::Mission) (in the key's unit).
//!
//! The keys of `[mission.guidance]` besides `program` are the laws' own
//! ([`Law::keys`](crate::guidance::law::Law::keys), `get`, `set`): [`law_keys`] asks the
//! registered laws instead of listing them again.
//!
//! Users: the parser's own range checks read the declared bounds
//! ([`admits`], [`whole`]), the sweep's field paths and the dispersions
//! (through them) resolve a path here, the file writer of the binary writes
//! each `[mission]` table's declared numbers with [`Access::get_si_in`], and
//! the tests check that the set of keys the parser's raw types accept is the
//! set declared here, that every declared number is a field path, has its
//! bound refused by the parser and round-trips parse → write → parse.

use crate::atmosphere::Atmosphere;
use crate::body::{GravityModel, GroundModel};
use crate::figure::MAX_FLATTENING;
use crate::gravity::MAX_J2;
use crate::mission::{Guidance, Upper};

/// The rule a number's value must meet (checked by the one home of the
/// rules, `Vehicle::validate`/`Mission::validate`, or by the parser).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// Any finite number.
    Finite,
    /// Finite and in [lo, hi].
    Range(f64, f64),
    /// Finite and non-zero (a sign carries a meaning).
    NonZero,
    /// A throttle level: finite, > 0 and ≤ 1.
    Level,
}

impl Bound {
    /// Whether `x` meets the bound.
    pub fn admits(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Bound::Positive => x > 0.0,
                Bound::NonNegative => x >= 0.0,
                Bound::Finite => true,
                Bound::Range(lo, hi) => (lo..=hi).contains(&x),
                Bound::NonZero => x != 0.0,
                Bound::Level => x > 0.0 && x <= 1.0,
            }
    }
}

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A number in `unit` (`"kg"`, `"deg"`, `"1"` for none).
    Number {
        /// The unit its name ends with.
        unit: &'static str,
        /// Its rule.
        bound: Bound,
    },
    /// A whole number from `min` to `max`.
    Whole {
        /// Smallest value.
        min: i64,
        /// Largest value.
        max: i64,
    },
    /// `true` or `false`.
    Flag,
    /// One of these words.
    Word(&'static [&'static str]),
    /// Free text (a name).
    Text,
    /// A table of number rows (`[[t_s, level], …]`).
    Table,
}

/// Which engine field of an engine group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineKey {
    /// kg/s.
    MassFlow,
    /// Sea-level exhaust velocity, m/s.
    VeSl,
    /// Vacuum exhaust velocity, m/s.
    VeVac,
    /// Sea-level Isp, s.
    IspSl,
    /// Vacuum Isp, s.
    IspVac,
    /// Vacuum thrust of one engine: sets the mass flow, keeping the exhaust velocity.
    ThrustVac,
}

/// How a number is read from and written to the built vehicle and mission.
/// `None`: a key that is not a number (a word, flag, name or table); every
/// declared number has a variant (a test checks it), so it is a field path.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub enum Access {
    None,
    Payload,
    DragCoefficient,
    ReferenceArea,
    Diameter,
    DryMass,
    Propellant,
    Engine(EngineKey),
    TargetApoapsis,
    TargetPeriapsis,
    TargetAltitude,
    Latitude,
    Longitude,
    LaunchAltitude,
    Azimuth,
    MaxAcceleration,
    MaxDynamicPressure,
    PathMaxQ,
    PathMaxQAlpha,
    PathMaxAcceleration,
    PathMinAltitude,
    PathVerticalRise,
    Gm,
    Radius,
    RotationPeriod,
    /// `body.j2` (the body's J2 value, flown or not).
    J2,
    /// `body.j2_radius_m`.
    J2Radius,
    /// `body.flattening` (the body's flattening, flown or not).
    Flattening,
    Density,
    DensityFactor,
    Pressure,
    ScaleHeight,
    AtmosphereTop,
    /// `mission.wind.scale`: a factor on the wind profile.
    WindScale,
    Inclination,
    /// `mission.target.ascending_node_deg`.
    Node,
    /// `mission.target.argument_of_periapsis_deg`.
    PeriapsisArgument,
    /// `mission.target.raan_deg` (with `epoch_utc`).
    Raan,
    /// `mission.window.width_s`.
    WindowWidth,
    /// `mission.target.mean_motion_rev_day`.
    RaanMeanMotion,
    EngageAltitude,
    UpperCycle,
    UpperCycleFraction,
    UpperCutoff,
    /// `mission.parking.*`: the parking orbit's apsides and fixed coast.
    ParkingPeriapsis,
    ParkingApoapsis,
    ParkingAltitude,
    ParkingCoast,
    WetMass,
    CoastBefore,
    /// A stage's `ballistic_coefficient_kg_m2` (its default when the file gives none).
    StageBallistic,
    /// A number of a stage's `throttle_bucket`.
    Bucket(BucketKey),
    /// A number of an engine group's `cutoff`.
    Cutoff(CutoffKey),
    /// A number of a strap-on's `ignite` or `separate` table.
    Trigger(TriggerKey),
    /// A number of a `[[jettison]]` (at [`Slot::jettison`]).
    Jettison(JettisonKey),
    /// A parameter of the guidance law under `[mission.guidance]`.
    Law(&'static str),
}

/// Which number of a stage's throttle bucket.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BucketKey {
    Level,
    FromQ,
    ToQ,
    FromTime,
    ToTime,
}

/// Which number of an engine group's cut-off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum CutoffKey {
    Time,
    Acceleration,
}

/// Which number of a strap-on's `ignite` or `separate` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum TriggerKey {
    IgniteTime,
    IgniteAltitude,
    SeparateTime,
}

/// Which number of a jettison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum JettisonKey {
    Mass,
    Time,
    Altitude,
    DynamicPressure,
    /// `ballistic_coefficient_kg_m2` (its default when the file gives none).
    Ballistic,
}

/// One declared key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// The path as the file spells it; `[]` stands for an index.
    pub path: &'static str,
    /// What it holds.
    pub kind: Kind,
    /// One line of doc.
    pub doc: &'static str,
    /// How a number reaches the model.
    pub access: Access,
    /// Sibling keys that cannot be given with it (either one of a pair).
    pub excludes: &'static [&'static str],
    /// In the file (`false`: a field path only, `body.atmosphere.density_factor`).
    pub in_file: bool,
}

const fn num(path: &'static str, unit: &'static str, bound: Bound, access: Access, doc: &'static str) -> Key {
    Key { path, kind: Kind::Number { unit, bound }, doc, access, excludes: &[], in_file: true }
}

const fn other(path: &'static str, kind: Kind, doc: &'static str) -> Key {
    Key { path, kind, doc, access: Access::None, excludes: &[], in_file: true }
}

const fn excl(mut k: Key, excludes: &'static [&'static str]) -> Key {
    k.excludes = excludes;
    k
}

use Access as A;
use Bound::*;
use BucketKey as BK;
use EngineKey as E;
use TriggerKey as TK;

/// The prefix of a stage's keys and of an engine group's.
pub const STAGE: &str = "stage[].";
/// The prefix of an engine group's keys.
pub const ENGINE: &str = "stage[].engines[].";
/// The prefix of a jettison's keys.
pub const JETTISON: &str = "jettison[].";
/// The prefix of the guidance law's keys.
pub const GUIDANCE: &str = "mission.guidance.";

/// Every key of the vehicle file but the guidance law's own, in the order
/// the field-path messages list them (the laws' keys come after
/// `mission.launch.azimuth_deg`).
pub const KEYS: &[Key] = &[
    other("name", Kind::Text, "The vehicle's name."),
    num("payload.mass_kg", "kg", NonNegative, A::Payload, "Payload above the last stage."),
    num("aero.drag_coefficient", "1", NonNegative, A::DragCoefficient, "Constant drag coefficient."),
    other("aero.drag_coefficient_table", Kind::Table, "Points [mach, drag_coefficient], Mach increasing."),
    excl(num("aero.reference_area_m2", "m2", Positive, A::ReferenceArea, "Drag reference area."), &["diameter_m"]),
    excl(
        num("aero.diameter_m", "m", Positive, A::Diameter, "Diameter; the reference area is pi d^2 / 4."),
        &["reference_area_m2"],
    ),
    num("mission.target.apoapsis_m", "m", Positive, A::TargetApoapsis, "Target apoapsis altitude."),
    num("mission.target.periapsis_m", "m", Positive, A::TargetPeriapsis, "Target periapsis altitude."),
    excl(
        num("mission.target.altitude_m", "m", Positive, A::TargetAltitude, "Circular target: both apsides."),
        &["apoapsis_m", "periapsis_m"],
    ),
    num("mission.launch.latitude_deg", "deg", Range(-90.0, 90.0), A::Latitude, "Latitude of the pad."),
    num("mission.launch.longitude_deg", "deg", Range(-180.0, 360.0), A::Longitude, "East longitude of the pad."),
    num("mission.launch.altitude_m", "m", NonNegative, A::LaunchAltitude, "Altitude of the pad."),
    num("mission.launch.azimuth_deg", "deg", Finite, A::Azimuth, "Launch azimuth, from north."),
    num("mission.throttle.max_acceleration_g", "g", Positive, A::MaxAcceleration, "Acceleration limit."),
    num("mission.throttle.max_dynamic_pressure_pa", "Pa", Positive, A::MaxDynamicPressure, "Max-q limit."),
    num("mission.path.max_q_pa", "Pa", Positive, A::PathMaxQ, "Path constraint: largest q (false: off)."),
    num(
        "mission.path.max_q_alpha_pa_rad",
        "Pa rad",
        Positive,
        A::PathMaxQAlpha,
        "Path constraint: largest q times the angle of attack (false: off).",
    ),
    num(
        "mission.path.max_acceleration_g",
        "g",
        Positive,
        A::PathMaxAcceleration,
        "Path constraint: largest sensed acceleration (false: off).",
    ),
    num(
        "mission.path.min_altitude_m",
        "m",
        NonNegative,
        A::PathMinAltitude,
        "Path constraint: lowest altitude after the atmosphere's exit (default its top; false: off).",
    ),
    num(
        "mission.path.vertical_rise_s",
        "s",
        NonNegative,
        A::PathVerticalRise,
        "Path constraint: the rise straight up after lift-off (false: off).",
    ),
    num("body.gm_m3_s2", "m3/s2", Positive, A::Gm, "Gravitational parameter of the body."),
    num("body.radius_m", "m", Positive, A::Radius, "Radius of the body's sphere."),
    num("body.rotation_period_s", "s", NonZero, A::RotationPeriod, "Sidereal rotation period (negative: retrograde)."),
    num("body.j2", "1", Range(-MAX_J2, MAX_J2), A::J2, "Second zonal harmonic J2 (flown with mission.gravity = \"j2\")."),
    num("body.j2_radius_m", "m", Positive, A::J2Radius, "Reference radius of j2 (default: radius_m)."),
    num(
        "body.flattening",
        "1",
        Range(0.0, MAX_FLATTENING),
        A::Flattening,
        "Flattening (a − b)/a of the body's ellipsoid, radius_m its equatorial radius (flown with mission.ground = \"ellipsoid\").",
    ),
    num("body.atmosphere.density_kg_m3", "kg/m3", NonNegative, A::Density, "Surface density (exponential)."),
    Key {
        in_file: false,
        ..num("body.atmosphere.density_factor", "1", Positive, A::DensityFactor, "Factor on the base's density.")
    },
    num("body.atmosphere.pressure_pa", "Pa", NonNegative, A::Pressure, "Surface pressure (exponential)."),
    num("body.atmosphere.scale_height_m", "m", Positive, A::ScaleHeight, "Scale height (exponential)."),
    num("body.atmosphere.top_m", "m", Positive, A::AtmosphereTop, "Altitude of the atmosphere's top."),
    other("body.name", Kind::Text, "The body's name."),
    other("body.atmosphere.model", Kind::Word(&["exponential", "us1976", "kerbin-ksp"]), "Atmosphere model."),
    other("mission.body", Kind::Text, "A preset body, or the file's own [body]."),
    other("mission.rotation", Kind::Flag, "Whether the body rotates."),
    other("mission.gravity", Kind::Word(&GravityModel::ALL), "The body's gravity field: spherical, or j2 (the body's J2)."),
    other(
        "mission.ground",
        Kind::Word(&GroundModel::ALL),
        "The ground heights, latitudes and impacts are measured over: sphere, or ellipsoid (the body's flattening).",
    ),
    other("mission.drag", Kind::Flag, "Whether drag is flown."),
    other("mission.cutoff", Kind::Word(&["keplerian", "flat-field"]), "How the cut-off is decided."),
    num("mission.target.inclination_deg", "deg", Range(0.0, 180.0), A::Inclination, "Target inclination."),
    num(
        "mission.target.ascending_node_deg",
        "deg",
        Range(0.0, 360.0),
        A::Node,
        "Target longitude of the ascending node, from the site's meridian at t = 0 (the lift-off, or the window's opening).",
    ),
    excl(
        num(
            "mission.target.raan_deg",
            "deg",
            Range(0.0, 360.0),
            A::Raan,
            "Target right ascension of the ascending node at target.epoch_utc (needs launch.time_utc and longitude_deg).",
        ),
        &["ascending_node_deg"],
    ),
    other("mission.target.epoch_utc", Kind::Text, "The epoch of raan_deg, ISO 8601 UTC (2024-06-01T12:00:00Z)."),
    num(
        "mission.target.mean_motion_rev_day",
        "rev/day",
        Range(0.0, 20.0),
        A::RaanMeanMotion,
        "Mean motion of the orbit raan_deg belongs to (a TLE's), for its J2 regression (default: the target orbit's).",
    ),
    num(
        "mission.target.argument_of_periapsis_deg",
        "deg",
        Range(0.0, 360.0),
        A::PeriapsisArgument,
        "Target argument of periapsis (optimize reaches it).",
    ),
    other("mission.yaw.points", Kind::Table, "Yaw out of the launch plane [t_s, yaw_deg], while the program steers."),
    other(
        "mission.wind.points",
        Kind::Table,
        "Wind against altitude [altitude_m, speed_m_s, from_deg] (blowing from, clockwise from north).",
    ),
    Key {
        in_file: false,
        ..num("mission.wind.scale", "1", NonNegative, A::WindScale, "Factor on the wind profile's speeds.")
    },
    other("mission.launch.direction", Kind::Word(&["northerly", "southerly"]), "Direction of the launch."),
    other(
        "mission.launch.time_utc",
        Kind::Text,
        "t = 0 on the calendar, ISO 8601 UTC: the lift-off, or the window's opening.",
    ),
    excl(
        num("mission.window.width_s", "s", Range(0.0, crate::mission::MAX_WINDOW_S), A::WindowWidth, "The launch window after t = 0: the launch time is solved in it for the target plane."),
        &["close_utc"],
    ),
    excl(
        other("mission.window.close_utc", Kind::Text, "The launch window's close, ISO 8601 UTC (after launch.time_utc)."),
        &["width_s"],
    ),
    other("mission.guidance.program", Kind::Word(&Guidance::ALL), "The guidance law."),
    other("mission.upper.mode", Kind::Word(&Upper::ALL), "Upper-stage guidance."),
    num(
        "mission.upper.engage_altitude_m",
        "m",
        NonNegative,
        A::EngageAltitude,
        "Altitude where the closed loop engages.",
    ),
    num("mission.upper.cycle_s", "s", Range(0.01, 100.0), A::UpperCycle, "Guidance cycle of the closed loop."),
    num(
        "mission.upper.cycle_fraction",
        "1",
        Range(0.0, 1.0),
        A::UpperCycleFraction,
        "Longest guidance cycle while the solutions agree, as a fraction of the time to go (0: every cycle cycle_s).",
    ),
    num("mission.upper.cutoff_s", "s", Positive, A::UpperCutoff, "Cut-off time of the timed mode, after lift-off."),
    other("mission.upper.coast", Kind::Flag, "Whether the closed loop may coast."),
    num("mission.parking.periapsis_m", "m", Positive, A::ParkingPeriapsis, "Parking orbit's periapsis altitude."),
    num("mission.parking.apoapsis_m", "m", Positive, A::ParkingApoapsis, "Parking orbit's apoapsis altitude."),
    excl(
        num("mission.parking.altitude_m", "m", Positive, A::ParkingAltitude, "Circular parking orbit: both apsides."),
        &["apoapsis_m", "periapsis_m"],
    ),
    num("mission.parking.coast_s", "s", NonNegative, A::ParkingCoast, "Fixed coast in the parking orbit (else free)."),
    other("stage[].name", Kind::Text, "The stage's name."),
    other("stage[].burns_with_next", Kind::Flag, "Burns in parallel with the next stage."),
    num("stage[].dry_mass_kg", "kg", Positive, A::DryMass, "Dry mass of the stage."),
    excl(num("stage[].propellant_kg", "kg", Positive, A::Propellant, "Propellant of the stage."), &["wet_mass_kg"]),
    excl(num("stage[].wet_mass_kg", "kg", Positive, A::WetMass, "Dry mass plus propellant."), &["propellant_kg"]),
    num("stage[].coast_before_s", "s", NonNegative, A::CoastBefore, "Coast before the stage ignites."),
    num(
        "stage[].ballistic_coefficient_kg_m2",
        "kg/m2",
        Positive,
        A::StageBallistic,
        "Ballistic coefficient m/(C_d·A) of the separated stage (drop zones); default dry mass over the aero's C_d·A.",
    ),
    other("stage[].throttle", Kind::Table, "Throttle schedule [t_s, level]."),
    excl(
        num("stage[].ignite.time_s", "s", Positive, A::Trigger(TK::IgniteTime), "Air-lit: ignites at this time after lift-off."),
        &["altitude_m", "after_burnout", "after_separation"],
    ),
    excl(
        num("stage[].ignite.altitude_m", "m", Positive, A::Trigger(TK::IgniteAltitude), "Air-lit: ignites rising through this altitude."),
        &["time_s", "after_burnout", "after_separation"],
    ),
    excl(
        other("stage[].ignite.after_burnout", Kind::Text, "Air-lit: ignites when the stage of this name burns out."),
        &["time_s", "altitude_m", "after_separation"],
    ),
    excl(
        other("stage[].ignite.after_separation", Kind::Text, "Air-lit: ignites when the stage of this name separates."),
        &["time_s", "altitude_m", "after_burnout"],
    ),
    excl(
        num("stage[].separate.time_s", "s", Positive, A::Trigger(TK::SeparateTime), "Held after burnout: separates at this time after lift-off."),
        &["after_burnout", "after_separation"],
    ),
    excl(
        other("stage[].separate.after_burnout", Kind::Text, "Held after burnout: separates when the stage of this name burns out."),
        &["time_s", "after_separation"],
    ),
    excl(
        other("stage[].separate.after_separation", Kind::Text, "Held after burnout: separates with the stage of this name."),
        &["time_s", "after_burnout"],
    ),
    other("stage[].own_throttle", Kind::Flag, "Its throttle and bucket drive its engines only, beside others."),
    excl(other("stage[].thrust_curve.points", Kind::Table, "Solid motor: vacuum thrust of one engine [t_s, thrust_n]."), &["file"]),
    excl(other("stage[].thrust_curve.file", Kind::Text, "Solid motor: a RASP .eng file, relative to this file."), &["points"]),
    other("stage[].thrust_curve.scale_to_propellant", Kind::Flag, "Scale the curve's thrust to burn propellant_kg."),
    other("stage[].ignitions", Kind::Whole { min: 1, max: crate::file::MAX_IGNITIONS as i64 }, "Ignitions."),
    num("stage[].throttle_bucket.level", "1", Level, A::Bucket(BK::Level), "Throttle level of the bucket."),
    excl(
        num("stage[].throttle_bucket.from_q_pa", "Pa", Positive, A::Bucket(BK::FromQ), "Bucket starts at this q."),
        &["from_s", "to_s"],
    ),
    excl(
        num("stage[].throttle_bucket.to_q_pa", "Pa", Positive, A::Bucket(BK::ToQ), "Bucket ends at this q."),
        &["from_s", "to_s"],
    ),
    excl(
        num("stage[].throttle_bucket.from_s", "s", NonNegative, A::Bucket(BK::FromTime), "Bucket starts at this time."),
        &["from_q_pa", "to_q_pa"],
    ),
    excl(
        num("stage[].throttle_bucket.to_s", "s", NonNegative, A::Bucket(BK::ToTime), "Bucket ends at this time."),
        &["from_q_pa", "to_q_pa"],
    ),
    other("stage[].engines[].count", Kind::Whole { min: 1, max: u32::MAX as i64 }, "Engines in the group."),
    excl(
        num("stage[].engines[].mass_flow_kg_s", "kg/s", Positive, A::Engine(E::MassFlow), "Mass flow of one engine."),
        &["thrust_vac_n"],
    ),
    excl(
        num(
            "stage[].engines[].exhaust_velocity_sl_m_s",
            "m/s",
            NonNegative,
            A::Engine(E::VeSl),
            "Sea-level exhaust velocity.",
        ),
        &["isp_sl_s"],
    ),
    excl(
        num(
            "stage[].engines[].exhaust_velocity_vac_m_s",
            "m/s",
            Positive,
            A::Engine(E::VeVac),
            "Vacuum exhaust velocity.",
        ),
        &["isp_vac_s"],
    ),
    excl(
        num("stage[].engines[].isp_sl_s", "s", NonNegative, A::Engine(E::IspSl), "Sea-level Isp."),
        &["exhaust_velocity_sl_m_s"],
    ),
    excl(
        num("stage[].engines[].isp_vac_s", "s", Positive, A::Engine(E::IspVac), "Vacuum Isp."),
        &["exhaust_velocity_vac_m_s"],
    ),
    excl(
        num("stage[].engines[].thrust_vac_n", "N", Positive, A::Engine(E::ThrustVac), "Vacuum thrust of one engine."),
        &["mass_flow_kg_s"],
    ),
    excl(
        num(
            "stage[].engines[].cutoff.time_s",
            "s",
            NonNegative,
            A::Cutoff(CutoffKey::Time),
            "Cut the engines at this burn time.",
        ),
        &["acceleration_g"],
    ),
    excl(
        num(
            "stage[].engines[].cutoff.acceleration_g",
            "g",
            Positive,
            A::Cutoff(CutoffKey::Acceleration),
            "Cut the engines at this acceleration.",
        ),
        &["time_s"],
    ),
    other("jettison[].name", Kind::Text, "The jettisoned part's name."),
    num("jettison[].mass_kg", "kg", Positive, A::Jettison(JettisonKey::Mass), "Its mass."),
    other("jettison[].stage", Kind::Text, "The stage it rides on."),
    excl(
        num("jettison[].at.time_s", "s", NonNegative, A::Jettison(JettisonKey::Time), "Jettisoned at this time."),
        &["altitude_m", "dynamic_pressure_pa"],
    ),
    excl(
        num(
            "jettison[].at.altitude_m",
            "m",
            NonNegative,
            A::Jettison(JettisonKey::Altitude),
            "Jettisoned at this altitude.",
        ),
        &["time_s", "dynamic_pressure_pa"],
    ),
    excl(
        num(
            "jettison[].at.dynamic_pressure_pa",
            "Pa",
            Positive,
            A::Jettison(JettisonKey::DynamicPressure),
            "Jettisoned below this q.",
        ),
        &["time_s", "altitude_m"],
    ),
    num(
        "jettison[].ballistic_coefficient_kg_m2",
        "kg/m2",
        Positive,
        A::Jettison(JettisonKey::Ballistic),
        "Ballistic coefficient m/(C_d·A) of the dropped part (drop zones); default mass over 1.28 times the aero's area.",
    ),
];

/// One value of every registered law (the schema asks them their keys).
fn laws() -> Vec<Guidance> {
    Guidance::registered()
}

/// A key of a law under `[mission.guidance]`: (key, program, numeric,
/// exclusive). `exclusive`: the law takes one of several such keys
/// (`Law::alternatives`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LawKey {
    /// The key, relative to `[mission.guidance]`.
    pub key: &'static str,
    /// The `program` of the law that reads it.
    pub program: &'static str,
    /// A number (a field path), not a word or table.
    pub numeric: bool,
    /// One of the law's alternative keys (`kick_speed_m_s` or `kick_altitude_m`).
    pub exclusive: bool,
}

/// Every key of every registered law, in the registry's order, each once.
pub fn law_keys() -> Vec<LawKey> {
    let mut out: Vec<LawKey> = Vec::new();
    for g in laws() {
        let law = g.law();
        for k in law.keys() {
            let key = k.name;
            if out.iter().any(|k| k.key == key) {
                continue;
            }
            let exclusive = law.alternatives().contains(&key);
            let numeric = k.kind == crate::guidance::law::KeyKind::Number;
            out.push(LawKey { key, program: law.program(), numeric, exclusive });
        }
    }
    out
}

/// The declared key at `path` (its spelling with `[]`), not the laws'.
pub fn key(path: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.path == path)
}

/// The bound of the declared number at `path` (`None`: not a declared number).
pub fn bound(path: &str) -> Option<Bound> {
    match key(path)?.kind {
        Kind::Number { bound, .. } => Some(bound),
        _ => None,
    }
}

/// Whether `x` meets the bound declared at `path`; a path that declares no
/// number admits nothing (so a misspelt path fails every file, and a test).
pub fn admits(path: &str, x: f64) -> bool {
    bound(path).is_some_and(|b| b.admits(x))
}

/// The (smallest, largest) of the declared whole number at `path`.
pub fn whole(path: &str) -> Option<(i64, i64)> {
    match key(path)?.kind {
        Kind::Whole { min, max } => Some((min, max)),
        _ => None,
    }
}

/// The keys of a stage (relative, `dry_mass_kg`) that are field paths.
pub fn stage_numbers() -> impl Iterator<Item = (&'static str, Access)> {
    relative(STAGE)
}

/// The keys of an engine group (relative, `isp_vac_s`) that are field paths.
pub fn engine_numbers() -> impl Iterator<Item = (&'static str, Access)> {
    relative(ENGINE)
}

/// The keys of a jettison (relative, `at.time_s`) that are field paths.
pub fn jettison_numbers() -> impl Iterator<Item = (&'static str, Access)> {
    relative(JETTISON)
}

fn relative(prefix: &'static str) -> impl Iterator<Item = (&'static str, Access)> {
    KEYS.iter()
        .filter(|k| k.access != Access::None)
        .filter_map(move |k| k.path.strip_prefix(prefix).filter(|r| !r.contains("[]")).map(|r| (r, k.access)))
}

/// The field paths outside the stages, in the order messages list them:
/// the declared numbers up to `mission.launch.azimuth_deg`, the laws'
/// numbers, then the rest.
pub fn fixed_numbers() -> Vec<(String, Access)> {
    let top = KEYS.iter().filter(|k| k.access != Access::None && !k.path.contains("[]"));
    let mut out = Vec::new();
    for k in top {
        out.push((k.path.to_string(), k.access));
        if k.path == "mission.launch.azimuth_deg" {
            for l in law_keys().into_iter().filter(|l| l.numeric) {
                out.push((format!("{GUIDANCE}{}", l.key), Access::Law(l.key)));
            }
        }
    }
    out
}

/// (density, pressure, scale height, top) of an exponential atmosphere.
pub fn exponential_numbers(a: &Atmosphere) -> Option<(f64, f64, f64, f64)> {
    match *a {
        Atmosphere::Exponential { surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m } => {
            Some((surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m))
        }
        // The tabulated models (US76, KSP's curves) have no free numbers to vary.
        Atmosphere::Vacuum | Atmosphere::Us1976 { .. } | Atmosphere::KerbinKsp { .. } => None,
    }
}

mod access;
pub use access::Slot;

#[cfg(test)]
mod tests;
