//! What a flight produces: the outcome, the event list, stage, cut-off,
//! circularisation and max-Q reports, the final orbit and the Δv budget.
//!
//! These are the types across the core/binary boundary: typed (an
//! [`EventName`], a [`CircularisationEnd`]), never prose to be parsed back.

use super::ground::{Ground, ImpactPoint};
use super::names::EventName;
use super::telemetry::Sample;
use crate::integrate::{IntegrateError, Stats};
use crate::mission::{Cutoff, MissionError};
use crate::staging::{burns, Burns, StageFuel};
use crate::vehicle::Vehicle;
use crate::vehicle::VehicleError;
use serde::Serialize;
use thiserror::Error;

/// The version of the JSON layout of the crate's serialised results (a
/// [`Flight`], a `Mission`, a budget, a tuning, …) and so of the documents
/// the `ascent` binary and the Python package build from them: their
/// `schema_version` field (the binary's `schemas/*.schema.json`). Fields
/// are only ever added, which keeps the version; one removed, renamed or
/// changing its meaning or unit would raise it.
///
/// ```
/// assert_eq!(ascent_core::JSON_SCHEMA_VERSION, 1);
/// ```
pub const JSON_SCHEMA_VERSION: u32 = 1;

/// How a flight ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// A stable orbit: periapsis above the atmosphere (or the surface).
    Orbit,
    /// The sequence finished but the periapsis is inside the atmosphere or below the surface.
    Suborbital,
    /// The vehicle hit the ground.
    Impact,
    /// All propellant was spent before a stable orbit was reached.
    OutOfPropellant,
    /// Specific energy ≥ 0 at the end: the vehicle leaves the body.
    Escape,
    /// The time limit was reached first.
    TimeLimit,
    /// Thrust never exceeded weight on the pad.
    NoLiftOff,
}

/// One recorded event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventRecord {
    /// Time, s.
    pub t_s: f64,
    /// What happened (serialised as its name: `lift-off`, `burnout`, …).
    pub name: EventName,
    /// The stage concerned, if any, by name.
    pub stage: Option<String>,
    /// The stage concerned, if any, by index (0-based, in file order).
    pub stage_index: Option<usize>,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// What the event concerns beyond its stage, when anything: the name of
    /// a jettisoned mass (`fairing`), the engine group cut off (`engine 1`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub item: Option<String>,
    /// Where it happened over the ground (latitude, longitude, heading,
    /// ground speed, distance flown), flattened into the event's fields.
    #[serde(flatten)]
    pub ground: Ground,
}

/// What a stage did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageReport {
    /// Stage name.
    pub name: String,
    /// Propellant loaded, kg.
    pub propellant_loaded_kg: f64,
    /// Propellant left at the end (or at separation), kg.
    pub propellant_left_kg: f64,
    /// Ignition time, s.
    pub ignition_t_s: Option<f64>,
    /// Burnout time, s.
    pub burnout_t_s: Option<f64>,
    /// Separation time, s.
    pub separation_t_s: Option<f64>,
}

/// The Δv budget of the flight (docs/equations.md, "The loss integrals").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DeltaVBudget {
    /// Ideal Δv ∫T/m dt, m/s.
    pub ideal_m_s: f64,
    /// Gravity loss ∫ −g·v̂ dt, m/s.
    pub gravity_loss_m_s: f64,
    /// Drag loss ∫ −(D·v̂)/m dt, m/s.
    pub drag_loss_m_s: f64,
    /// Steering loss ∫ (T/m)(1 − cos β) dt, m/s.
    pub steering_loss_m_s: f64,
    /// Of the steering loss, the part that turned the plane of motion,
    /// ∫ (T/m)(1 − cos ψ) dt with ψ the thrust's angle out of the plane, m/s;
    /// kept for flights that can leave their plane (a dogleg below the
    /// site's latitude, a yaw table), `None` otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plane_change_loss_m_s: Option<f64>,
    /// Change of inertial speed |v_end| − |v_start|, m/s.
    pub speed_change_m_s: f64,
    /// ideal − (speed change + losses), m/s: zero to integration accuracy.
    pub residual_m_s: f64,
}

/// Engine cut-off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CutoffReport {
    /// Time, s.
    pub t_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    /// Exact Keplerian apoapsis altitude at cut-off, m.
    pub keplerian_apoapsis_altitude_m: f64,
    /// Seed 000's flat-field estimate at cut-off, m.
    pub flat_field_apoapsis_altitude_m: f64,
    /// The rule that cut the engines.
    pub rule: Cutoff,
}

/// The circularisation burn beside seed 000's impulsive estimate (S0-14).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CircularisationReport {
    /// Apoapsis altitude the burn was planned at, m.
    pub apoapsis_altitude_m: f64,
    /// Impulsive Δv at apoapsis to the target periapsis (S0-14: v* − v_a), m/s.
    pub impulsive_dv_m_s: f64,
    /// Burn time of that Δv from Tsiolkovsky, m1 = m0/exp(Δv/q), t = (m0 − m1)/ω, s;
    /// NaN (null in JSON) when the propellant left cannot give that Δv.
    pub impulsive_burn_time_s: f64,
    /// Planned start: half the burn time before apoapsis, s.
    pub planned_start_t_s: f64,
    /// Actual start, s.
    pub start_t_s: Option<f64>,
    /// Actual end, s.
    pub end_t_s: Option<f64>,
    /// Ideal Δv the finite burn spent, m/s.
    pub finite_dv_m_s: Option<f64>,
    /// Why the burn ended.
    pub ended_by: Option<CircularisationEnd>,
}

/// Maximum dynamic pressure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MaxQ {
    /// Time, s.
    pub t_s: f64,
    /// Dynamic pressure, Pa.
    pub q_pa: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Surface-relative (ground-relative) speed, m/s.
    pub surface_speed_m_s: f64,
    /// Mach number there (air-relative speed over the speed of sound; the
    /// air moves with the surface when there is no wind).
    pub mach: f64,
    /// Air-relative speed, m/s, with a wind (`None`, and left out of the
    /// JSON, without one: it is the surface speed then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airspeed_m_s: Option<f64>,
}

/// The final orbit: the osculating Keplerian elements of the end state
/// about the central term μ (with J2 they drift; [`OrbitJ2`] gives how).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinalOrbit {
    /// Apoapsis altitude, m (infinite when open).
    pub apoapsis_altitude_m: f64,
    /// Periapsis altitude, m.
    pub periapsis_altitude_m: f64,
    /// Semi-major axis, m.
    pub semi_major_axis_m: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination, deg.
    pub inclination_deg: f64,
    /// Period, s (infinite when open).
    pub period_s: f64,
    /// Specific orbital energy, J/kg.
    pub specific_energy_j_kg: f64,
    /// Longitude of the ascending node, deg in [0, 360), in the inertial
    /// frame whose x axis is the launch site's meridian at t = 0 (0 for an
    /// equatorial orbit).
    pub ascending_node_deg: f64,
    /// Argument of periapsis, deg in [0, 360) (from the node; for an
    /// equatorial orbit from the x axis, 0 for a circular one).
    pub argument_of_periapsis_deg: f64,
    /// With J2 flown: the orbit's nodal regression and sun-synchronous
    /// inclination (`None`, and left out of the JSON, for a spherical body).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub j2: Option<OrbitJ2>,
}

/// What J2 does to the final orbit (secular first-order theory, from the
/// osculating a, e and i: [`crate::gravity::nodal_regression_rad_s`],
/// [`crate::gravity::sun_synchronous_inclination_rad`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitJ2 {
    /// What the final orbit's elements are: `"osculating"` (the Keplerian
    /// elements of the end state; under J2 they oscillate about the mean
    /// ones with the orbit's period).
    pub elements: &'static str,
    /// The secular rate of the ascending node, deg per day of 86 400 s
    /// (negative: westward, for a prograde orbit).
    pub nodal_regression_deg_day: f64,
    /// The inclination that would make an orbit of this a and e
    /// sun-synchronous (its node turning 360° per 365.2422 days), deg;
    /// `None` (null) where none does (|cos i| > 1).
    pub sun_synchronous_inclination_deg: Option<f64>,
}

impl OrbitJ2 {
    /// For an ellipse of semi-major axis `a_m`, eccentricity `e` and
    /// inclination `i_rad` about μ `mu` with `o`; `None` for an open orbit.
    pub fn of(mu: f64, o: crate::gravity::Oblateness, a_m: f64, e: f64, i_rad: f64) -> Option<OrbitJ2> {
        let rate = crate::gravity::nodal_regression_rad_s(mu, o, a_m, e, i_rad)?;
        Some(OrbitJ2 {
            elements: "osculating",
            nodal_regression_deg_day: rate.to_degrees() * 86_400.0,
            sun_synchronous_inclination_deg: crate::gravity::sun_synchronous_inclination_rad(mu, o, a_m, e)
                .map(f64::to_degrees),
        })
    }
}

/// Which burn of a multi-burn mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BurnKind {
    /// Lift-off to the parking orbit's cut-off.
    Ascent,
    /// The restart in the parking orbit, to the target (or the transfer orbit).
    Transfer,
    /// The burn at the transfer orbit's apoapsis that raises the periapsis.
    Apoapsis,
}

/// One burn of a multi-burn mission: when, and its share of the Δv budget
/// (the same integrals as [`DeltaVBudget`], over the burn).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BurnReport {
    /// Which burn.
    pub burn: BurnKind,
    /// Start (lift-off, or the ignition), s.
    pub start_t_s: f64,
    /// End (the cut-off or the propellant's end), s.
    pub end_t_s: f64,
    /// Ideal Δv, ∫F/m dt, m/s.
    pub ideal_m_s: f64,
    /// Gravity loss, m/s.
    pub gravity_loss_m_s: f64,
    /// Drag loss, m/s.
    pub drag_loss_m_s: f64,
    /// Steering loss, m/s.
    pub steering_loss_m_s: f64,
    /// The argument of latitude at the burn's end, deg (from the ascending node).
    pub end_argument_of_latitude_deg: f64,
}

/// The launch: when, on which pass, and the node reached against the
/// target's (issue 19 item 6). The nodes are in the target's own frame: the
/// inertial right ascension (a `raan_deg` target), else from the site's
/// meridian at t = 0 (the window's opening).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LaunchReport {
    /// The lift-off on the calendar, ISO 8601 UTC (`None`: no time given).
    pub launch_time_utc: Option<String>,
    /// The lift-off after t = 0 (the window's opening), s.
    pub launch_delay_s: f64,
    /// Whether the launch time was solved in a window.
    pub window: bool,
    /// The pass flown.
    pub pass: crate::mission::LaunchDirection,
    /// The frame of the nodes: `"inertial"` (RAAN) or `"site-meridian"`.
    pub node_frame: &'static str,
    /// The target's node at the insertion, deg in [0, 360).
    pub target_node_deg: f64,
    /// The flown orbit's node at the end, deg in [0, 360) (`None`: no orbit).
    pub node_deg: Option<f64>,
    /// Flown minus target, deg in (−180, 180].
    pub node_miss_deg: Option<f64>,
}

/// Everything a simulation produces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Flight {
    /// How it ended.
    pub outcome: Outcome,
    /// Time at the end, s.
    pub end_t_s: f64,
    /// Mass at the end, kg.
    pub end_mass_kg: f64,
    /// Altitude at the end, m.
    pub end_altitude_m: f64,
    /// Position at the end (body-centred inertial), m.
    pub end_position_m: [f64; 3],
    /// Velocity at the end (body-centred inertial), m/s.
    pub end_velocity_m_s: [f64; 3],
    /// Where the flight ended over the ground.
    pub end_ground: Ground,
    /// The vacuum instantaneous impact point at the end (`None`: the coast never comes down).
    pub end_iip: Option<ImpactPoint>,
    /// The impact point with drag at the end ([`super::drag_impact`]): not
    /// worked out by the flight (`None`); a caller that wants it sets it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_iip_drag: Option<ImpactPoint>,
    /// Orbit at the end.
    pub final_orbit: Option<FinalOrbit>,
    /// Target apoapsis altitude, m.
    pub target_apoapsis_altitude_m: f64,
    /// Target periapsis altitude, m.
    pub target_periapsis_altitude_m: f64,
    /// Events in time order.
    pub events: Vec<EventRecord>,
    /// Stages.
    pub stages: Vec<StageReport>,
    /// Per jettison (the vehicle's `sequence.jettisons`, in order): whether
    /// it was dropped (false for one that went with its carrier). Not in
    /// the JSON: the events carry the jettisons.
    #[serde(skip)]
    pub jettisoned: Vec<bool>,
    /// Maximum dynamic pressure.
    pub max_q: Option<MaxQ>,
    /// The path quantities (peak q, q·α, sensed acceleration, lowest
    /// altitude after the atmosphere's exit) and the mission's constraints
    /// checked against them.
    pub path: super::path::PathReport,
    /// Engine cut-off.
    pub cutoff: Option<CutoffReport>,
    /// Circularisation.
    pub circularisation: Option<CircularisationReport>,
    /// Δv budget.
    pub delta_v: DeltaVBudget,
    /// Solver statistics.
    pub solver: Stats,
    /// The closed-loop guidance, when it flew (absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guidance: Option<GuidanceReport>,
    /// Where each separated stage and jettisoned part comes down, with
    /// [`crate::Extras::drop_zones`] (absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drops: Option<Vec<super::drop::Drop>>,
    /// Where a flight that ended short of orbit landed, having coasted on to
    /// the ground with [`crate::Extras::to_ground`] (the outcome is then
    /// `impact`; absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<super::drop::DropPoint>,
    /// Each burn of a mission with a parking orbit (`[mission.parking]`):
    /// the ascent, the transfer and the apoapsis burn, with their Δv and
    /// losses (absent from the JSON for a one-burn mission).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub burns: Vec<BurnReport>,
    /// The launch time and the node against the target, for a mission that
    /// names a node, a launch time or a window (set by the caller from
    /// `studies::window`; absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub launch: Option<LaunchReport>,
    /// Telemetry (not part of the JSON summary): filled by [`super::simulate`]
    /// when a sample interval is set; empty from [`super::simulate_with`],
    /// which hands every sample to its sink instead.
    #[serde(skip)]
    pub samples: Vec<Sample>,
}

impl Flight {
    /// Propellant left in the stages still attached at the end, kg: the
    /// flight's propellant margin.
    pub fn propellant_left_kg(&self) -> f64 {
        self.stages.iter().filter(|s| s.separation_t_s.is_none()).map(|s| s.propellant_left_kg).sum()
    }

    /// The staging walk from the end state (`end_fuel`, with the jettisons
    /// the flight dropped gone): what the propellant left is worth.
    pub fn end_walk<'a>(&self, v: &'a Vehicle) -> Burns<'a> {
        let off = |i: usize, j: usize| {
            let item = super::names::engine_item(j);
            self.events.iter().any(|e| {
                e.name == EventName::EngineCutoff && e.stage_index == Some(i) && e.item.as_deref() == Some(&item)
            })
        };
        burns(v, &self.end_fuel()).jettisoned(&self.jettisoned).engines(off, |_| None)
    }

    /// The state of each stage at the end, for a staging walk from there
    /// (what the propellant left is worth: `staging::Burns`).
    pub fn end_fuel(&self) -> Vec<StageFuel> {
        self.stages
            .iter()
            .map(|s| StageFuel {
                propellant_kg: s.propellant_left_kg,
                ignited: s.ignition_t_s.is_some(),
                burnt_out: s.burnout_t_s.is_some(),
                separated: s.separation_t_s.is_some(),
            })
            .collect()
    }
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlightError {
    /// The vehicle breaks an invariant.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The mission or options are out of range.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// The integrator failed. (Not a `source`: the message already carries
    /// it, and a chain printer would repeat it.)
    #[error("integration failed: {0}")]
    Integrate(IntegrateError),
    /// Events kept firing without progress.
    #[error("more than {limit} events by t = {t_s} s: the flight was stopped")]
    TooManyEvents {
        /// Time reached, s.
        t_s: f64,
        /// The limit.
        limit: usize,
    },
    /// The sample interval asked for more samples than a flight hands on
    /// ([`super::MAX_SAMPLES`]).
    #[error("more than {limit} telemetry samples by t = {t_s} s: the sample interval is too small for this flight")]
    TooManySamples {
        /// Time of the last sample handed on, s.
        t_s: f64,
        /// The limit.
        limit: usize,
    },
    /// The telemetry sink asked to stop (it could not take a sample, e.g. a
    /// write failed; the sink keeps its own reason).
    #[error("telemetry stopped the flight at t = {t_s} s")]
    TelemetryStopped {
        /// Time reached, s.
        t_s: f64,
    },
}

impl From<IntegrateError> for FlightError {
    fn from(e: IntegrateError) -> Self {
        FlightError::Integrate(e)
    }
}

/// Why the circularisation burn ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CircularisationEnd {
    /// The periapsis reached the target.
    PeriapsisReached,
    /// The eccentricity stopped falling before the target periapsis.
    MinimumEccentricity,
    /// No propellant was left.
    OutOfPropellant,
}

impl CircularisationEnd {
    /// The name as in the JSON (`periapsis-reached`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            CircularisationEnd::PeriapsisReached => "periapsis-reached",
            CircularisationEnd::MinimumEccentricity => "minimum-eccentricity",
            CircularisationEnd::OutOfPropellant => "out-of-propellant",
        }
    }
}

impl std::fmt::Display for CircularisationEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// Why the closed-loop guidance ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GuidanceEnd {
    /// The orbital energy reached the target's (the aimed transfer orbit's
    /// with `coast`): engines cut. How well the apsides match is in the
    /// report's misses: a solution that saturated its pitch (a state the
    /// open-loop phase left too steep or too weak to correct) can reach the
    /// energy off target.
    TargetReached,
    /// No propellant (or no ignition) was left first.
    OutOfPropellant,
    /// The vehicle hit the ground, or the time limit came first.
    Aborted,
}

/// What the closed-loop guidance did and how far from the target it ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GuidanceReport {
    /// Time it took over from the open-loop program, s.
    pub engaged_at_s: f64,
    /// Altitude there, m.
    pub engaged_altitude_m: f64,
    /// Guidance cycles solved (one per cycle and per staging).
    pub cycles: u32,
    /// The last solution converged and the burns left could reach the target.
    pub converged: bool,
    /// Time to go of the last solution, s.
    pub t_go_s: f64,
    /// Δv still to go at the end, m/s: the last solution's estimate of what
    /// the burns left could not give (0 when the target was reached).
    pub dv_to_go_m_s: f64,
    /// Final apoapsis minus target apoapsis, m (`None` for an open orbit).
    pub apoapsis_error_m: Option<f64>,
    /// Final periapsis minus target periapsis, m.
    pub periapsis_error_m: Option<f64>,
    /// Final inclination minus target, deg (`None` without a target inclination).
    pub inclination_error_deg: Option<f64>,
    /// Why it ended.
    pub ended_by: GuidanceEnd,
}
