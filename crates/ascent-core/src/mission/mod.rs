//! What a flight is asked to do: body, launch site, target orbit, guidance,
//! throttle limits, and the numerical options of the simulation.
//!
//! **Units:** SI and radians throughout; readable units are converted at the
//! edges (file loader, command line).

use crate::atmosphere::Atmosphere;
use crate::body::Body;
pub use crate::check::Problem;
use crate::check::{fmt_num, round_deg};
use crate::guidance::law::LawError;
pub use crate::guidance::{ClosedLoop, Timed, Upper};
pub use crate::guidance::{Guidance, KickTrigger, TableAxis};
use crate::integrate::Method;
use crate::wind::Wind;
use serde::Serialize;
use thiserror::Error;

mod json;
mod parking;
mod site;
mod window;

pub use parking::{Parking, PlaneChange, MAX_PARKING_COAST_S};
pub use window::{Raan, Schedule, MAX_WINDOW_S};

/// Target orbit, as altitudes above the body's surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Target {
    /// Apoapsis altitude, m: engine cut-off when the predicted apoapsis reaches it.
    pub apoapsis_altitude_m: f64,
    /// Periapsis altitude, m: the circularisation burn ends when it is reached.
    pub periapsis_altitude_m: f64,
}

impl Target {
    /// A circular orbit at `altitude_m`.
    pub fn circular(altitude_m: f64) -> Target {
        Target { apoapsis_altitude_m: altitude_m, periapsis_altitude_m: altitude_m }
    }
}

/// Where the vehicle stands at t = 0. Serialised with each angle in
/// radians and, beside it, in the file's degrees (`latitude_deg`, …: the
/// file's keys, so a JSON mission can be written back as a file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchSite {
    /// Geocentric latitude, rad.
    pub latitude_rad: f64,
    /// East longitude of the pad on the rotating body, rad (in [−π, 2π]).
    /// It changes nothing in the flight (the inertial x axis is the site's
    /// meridian at t = 0): it only places the reported longitudes.
    pub longitude_rad: f64,
    /// Altitude of the pad above the reference sphere, m (≥ 0).
    pub altitude_m: f64,
    /// Launch azimuth, rad clockwise from north (π/2 = due east).
    pub azimuth_rad: f64,
}

impl Default for LaunchSite {
    fn default() -> Self {
        LaunchSite { latitude_rad: 0.0, longitude_rad: 0.0, altitude_m: 0.0, azimuth_rad: std::f64::consts::FRAC_PI_2 }
    }
}

/// Throttle limits applied during powered flight.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ThrottleLimits {
    /// Largest thrust acceleration, in units of g0 = 9.80665 m/s².
    pub max_acceleration_g: Option<f64>,
    /// Largest dynamic pressure, Pa (a proportional limiter holds it within a
    /// few percent of this value).
    pub max_dynamic_pressure_pa: Option<f64>,
}

/// The floor of [`PathConstraints::min_altitude`]: the lowest altitude the
/// flight may come down to once it has left the atmosphere.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AltitudeFloor {
    /// No floor.
    Off,
    /// The atmosphere's top (none on an airless body): the default.
    AtmosphereTop,
    /// This altitude, m.
    Altitude(f64),
}

/// The ascent's path constraints (issue 18): limits the flight's
/// [`PathReport`](crate::flight::PathReport) is checked against. `simulate`
/// only reports them; `tune` (and so `payload`) does not accept a flight
/// that violates one. They judge, they do not fly: the throttle limits
/// ([`ThrottleLimits`]) are what throttles the engines to hold a q or an
/// acceleration; a path constraint on the same quantity is the check that
/// the flight, throttled or not, stayed within it. `None` (or
/// [`AltitudeFloor::Off`]): switched off. Serialised with `min_altitude_m`
/// (the file's key: the floor's altitude, null for `off` and the
/// atmosphere's top) beside `min_altitude`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathConstraints {
    /// Largest dynamic pressure ½ρ|v_rel|², Pa.
    pub max_q_pa: Option<f64>,
    /// Largest q·α, Pa·rad (α: between the thrust and the air-relative velocity).
    pub max_q_alpha_pa_rad: Option<f64>,
    /// Largest sensed (thrust and drag over mass) acceleration, g0.
    pub max_acceleration_g: Option<f64>,
    /// Lowest altitude after the atmosphere's exit.
    pub min_altitude: AltitudeFloor,
    /// The rise straight up after lift-off (clear the tower), s: the
    /// thrust within [`RISE_TILT_TOLERANCE_DEG`] of the local vertical so long.
    pub vertical_rise_s: Option<f64>,
}

/// Largest tilt of the thrust from the local vertical that counts as rising
/// straight up during [`PathConstraints::vertical_rise_s`], deg.
pub const RISE_TILT_TOLERANCE_DEG: f64 = 0.5;

impl PathConstraints {
    /// Every constraint off (the default of a mission built in code, and
    /// what Betts' Delta III problem has).
    pub const NONE: PathConstraints = PathConstraints {
        max_q_pa: None,
        max_q_alpha_pa_rad: None,
        max_acceleration_g: None,
        min_altitude: AltitudeFloor::Off,
        vertical_rise_s: None,
    };

    /// The defaults of a vehicle file that declares no `[mission.path]`,
    /// from published vehicles (docs/equations.md, "Path constraints"):
    /// max q 45 kPa (Falcon 9, the Shuttle and Saturn V peaked at 30–35 kPa,
    /// throttled; the library's vehicles carry no throttle bucket, so the
    /// limit leaves them a margin above), q·α 5,000 Pa·rad (ascent
    /// envelopes of a few thousand Pa·rad), the atmosphere's top as the
    /// floor after exit, and a 5 s vertical rise. The sensed acceleration
    /// is off: steering cannot lower it, only the throttle can (the
    /// library's Atlas V reaches 6.7 g0 at its booster's burnout, where the
    /// real one throttles), and `tune` does not fly the throttle: the
    /// throttle limit `[mission.throttle] max_acceleration_g` holds it.
    pub const PUBLISHED: PathConstraints = PathConstraints {
        max_q_pa: Some(45_000.0),
        max_q_alpha_pa_rad: Some(5_000.0),
        max_acceleration_g: None,
        min_altitude: AltitudeFloor::AtmosphereTop,
        vertical_rise_s: Some(5.0),
    };

    /// Whether every constraint is off.
    pub fn is_none(&self) -> bool {
        *self == PathConstraints::NONE
    }

    /// The floor after the atmosphere's exit on `body`, m (`None`: off, or
    /// the atmosphere's top of an airless body).
    pub fn floor_m(&self, body: &Body) -> Option<f64> {
        match self.min_altitude {
            AltitudeFloor::Off => None,
            AltitudeFloor::AtmosphereTop => body.atmosphere.top(),
            AltitudeFloor::Altitude(h) => Some(h),
        }
    }

    /// Check each limit that is on.
    pub fn validate(&self) -> Result<(), MissionError> {
        if let Some(q) = self.max_q_pa {
            positive("path.max_q_pa", q)?;
        }
        if let Some(qa) = self.max_q_alpha_pa_rad {
            positive("path.max_q_alpha_pa_rad", qa)?;
        }
        if let Some(a) = self.max_acceleration_g {
            positive("path.max_acceleration_g", a)?;
        }
        if let AltitudeFloor::Altitude(h) = self.min_altitude {
            non_negative("path.min_altitude_m", h)?;
        }
        if let Some(t) = self.vertical_rise_s {
            non_negative("path.vertical_rise_s", t)?;
        }
        Ok(())
    }
}

impl Default for PathConstraints {
    fn default() -> Self {
        PathConstraints::NONE
    }
}

/// How the ascent decides to cut the engines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cutoff {
    /// When the exact Keplerian apoapsis reaches the target.
    #[default]
    Keplerian,
    /// When seed 000's flat-field estimate H = h + v²·sin²γ/(2g) reaches the target.
    FlatField,
}

/// A complete mission description.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mission {
    /// The central body (rotation already switched on or off as wanted).
    pub body: Body,
    /// The launch site.
    pub launch: LaunchSite,
    /// The target orbit.
    pub target: Target,
    /// Ascent guidance.
    pub guidance: Guidance,
    /// Throttle limits.
    pub throttle: ThrottleLimits,
    /// Aerodynamic drag on or off (seed 000's final system drops it).
    pub drag: bool,
    /// Engine cut-off rule.
    pub cutoff: Cutoff,
    /// Orbit-plane target and the vacuum phase's guidance (the seed's
    /// sequence by default; left out of the JSON when it is the default, so
    /// the seed's output stays as it was).
    #[serde(skip_serializing_if = "Targeting::is_default")]
    pub targeting: Targeting,
    /// Yaw out of the launch plane while the ascent program steers (none
    /// by default: left out of the JSON when empty).
    #[serde(skip_serializing_if = "Yaw::is_empty")]
    pub yaw: Yaw,
    /// The wind relative to the ground, against altitude (none by default:
    /// left out of the JSON when empty).
    #[serde(skip_serializing_if = "Wind::is_empty")]
    pub wind: Wind,
    /// The path constraints the flight is judged by (reported by
    /// `simulate`, honoured by `tune`).
    pub path: PathConstraints,
    /// The launch time, the window and a target plane at an epoch (none by
    /// default: left out of the JSON then).
    #[serde(skip_serializing_if = "Schedule::is_default")]
    pub schedule: Schedule,
}

/// A yaw schedule: the thrust direction turned about the local vertical,
/// out of the launch plane, by an angle interpolated linearly in a table of
/// (time after lift-off s, yaw rad), held beyond its ends; positive
/// clockwise seen from above (it adds to the launch azimuth: to the right
/// of the direction of flight). It acts while the ascent program steers
/// (not in the closed loop's or the circularisation's phases, which steer
/// the whole direction themselves). A dog-leg, or the plane change an
/// optimal ascent makes to reach a target node.
///
/// Serialised as `points` (yaw in radians) and `points_deg` (in the file's
/// degrees: `[mission.yaw] points`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Yaw {
    /// (time after lift-off s, yaw rad), times strictly increasing.
    pub points: Vec<(f64, f64)>,
}

impl Yaw {
    /// No yaw.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// Which of the two launch azimuths into an inclined plane to fly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LaunchDirection {
    /// Heading north of east (or west): the ascending node's side.
    #[default]
    Northerly,
    /// Heading south of east (or west).
    Southerly,
}

/// The orbit plane and the vacuum phase. Serialised with each angle in
/// radians and, beside it, in the file's degrees under the file's key
/// (`inclination_deg`, `ascending_node_deg`, `argument_of_periapsis_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Targeting {
    /// Target inclination, rad (`None`: the plane the launch azimuth gives).
    /// When given, the launch azimuth is solved from it
    /// ([`Mission::launch_azimuth`]).
    pub inclination_rad: Option<f64>,
    /// Northerly or southerly launch into the target plane.
    pub direction: LaunchDirection,
    /// Guidance of the vacuum phase.
    pub upper: Upper,
    /// Target longitude of the ascending node, rad, in the inertial frame
    /// whose x axis is the launch site's meridian at t = 0 (`None`: free).
    /// Reached by `optimize` (with a yaw schedule), reported by every flight.
    pub node_rad: Option<f64>,
    /// Target argument of periapsis, rad (`None`: free).
    pub periapsis_argument_rad: Option<f64>,
    /// A parking orbit and a restart (`[mission.parking]`; `None`: one ascent to the target).
    pub parking: Option<Parking>,
}

impl Targeting {
    /// No inclination, northerly, the seed's sequence.
    pub fn is_default(&self) -> bool {
        *self == Targeting::default()
    }
}

/// Numerical options of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Options {
    /// Integration method.
    pub method: Method,
    /// Relative tolerance of the adaptive method; absolute tolerances are this
    /// times a natural scale of each component (body radius, circular speed, …).
    pub rtol: f64,
    /// Largest step, s.
    pub max_step_s: f64,
    /// Give up (outcome "time limit") after this much flight time, s.
    pub max_time_s: f64,
    /// Telemetry sample interval, s; `None` records no periodic samples
    /// (events are still recorded).
    pub sample_interval_s: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::DormandPrince45,
            rtol: 1e-9,
            max_step_s: 100.0,
            max_time_s: 86_400.0,
            sample_interval_s: Some(1.0),
        }
    }
}

/// A body, mission or options value out of range. [`Mission::validate`],
/// [`Body::validate`] and [`Options::validate`] are the one home of these
/// rules; the file loader reports the same errors at the key's line and column.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MissionError {
    /// A value out of its range.
    #[error("{field} = {}: {}", fmt_num(*.value), .problem.text(&|x| x))]
    OutOfRange {
        /// Which field, as a key path relative to the mission
        /// (`target.apoapsis_m`, `body.gm_m3_s2`; see [`MissionError::field`]).
        field: &'static str,
        /// The value, in the unit the key names (degrees for `_deg`).
        value: f64,
        /// What it must be.
        problem: Problem,
    },
    /// A bad point of a pitch table (0-based index).
    #[error("guidance.points[{index}]: {reason}")]
    BadPoint {
        /// 0-based index of the point.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A malformed pitch table as a whole.
    #[error("guidance.points: {0}")]
    BadTable(String),
}

impl From<LawError> for MissionError {
    fn from(e: LawError) -> Self {
        match e {
            LawError::OutOfRange { field, value, problem } => MissionError::OutOfRange { field, value, problem },
            LawError::BadPoint { index, reason } => MissionError::BadPoint { index, reason },
            LawError::BadTable(reason) => MissionError::BadTable(reason),
        }
    }
}

impl MissionError {
    /// The file key path of the offending value: `mission.target.apoapsis_m`,
    /// `mission.guidance.points[3]`, or `body.atmosphere.top_m` for the file's
    /// own `[body]` table. `None` for an option (options are not in a file).
    pub fn field(&self) -> Option<String> {
        match self {
            MissionError::OutOfRange { field, .. } => {
                if field.starts_with("body.") {
                    Some(field.to_string())
                } else if field.contains('.') {
                    Some(format!("mission.{field}"))
                } else {
                    None
                }
            }
            MissionError::BadPoint { index, .. } => Some(format!("mission.guidance.points[{index}]")),
            MissionError::BadTable(_) => Some("mission.guidance.points".into()),
        }
    }

    /// The offending value, in the unit its key names.
    pub fn value(&self) -> Option<f64> {
        match self {
            MissionError::OutOfRange { value, .. } => Some(*value),
            _ => None,
        }
    }

    /// The reason alone, without the field and value.
    pub fn reason(&self) -> String {
        match self {
            MissionError::OutOfRange { problem, .. } => problem.text(&|x| x),
            MissionError::BadPoint { reason, .. } => reason.clone(),
            MissionError::BadTable(reason) => reason.clone(),
        }
    }
}

fn check(ok: bool, field: &'static str, value: f64, reason: &str) -> Result<(), MissionError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(MissionError::OutOfRange { field, value, problem: Problem::Rule(reason.into()) })
    }
}

fn fail(field: &'static str, value: f64, problem: Problem) -> Result<(), MissionError> {
    Err(MissionError::OutOfRange { field, value, problem })
}

fn positive(field: &'static str, value: f64) -> Result<(), MissionError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        fail(field, value, Problem::NotPositive)
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), MissionError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        fail(field, value, Problem::Negative)
    }
}

fn finite(field: &'static str, value: f64) -> Result<(), MissionError> {
    if value.is_finite() {
        Ok(())
    } else {
        fail(field, value, Problem::NotFinite)
    }
}

fn at_most(field: &'static str, value: f64, limit: f64) -> Result<(), MissionError> {
    if value <= limit {
        Ok(())
    } else {
        fail(field, value, Problem::TooLarge { limit })
    }
}

fn at_least(field: &'static str, value: f64, limit: f64, why: &'static str) -> Result<(), MissionError> {
    if value >= limit {
        Ok(())
    } else {
        fail(field, value, Problem::TooSmall { limit, why })
    }
}

impl Body {
    /// Check the body's values against physical bounds (see the `MAX_`/`MIN_`
    /// constants in [`crate::body`]), so that every accepted body flies.
    pub fn validate(&self) -> Result<(), MissionError> {
        use crate::body::*;
        positive("body.gm_m3_s2", self.mu_m3_s2)?;
        at_least("body.gm_m3_s2", self.mu_m3_s2, MIN_MU_M3_S2, MIN_MU_WHY)?;
        at_most("body.gm_m3_s2", self.mu_m3_s2, MAX_MU_M3_S2)?;
        positive("body.radius_m", self.radius_m)?;
        at_least("body.radius_m", self.radius_m, MIN_RADIUS_M, MIN_RADIUS_WHY)?;
        at_most("body.radius_m", self.radius_m, MAX_RADIUS_M)?;
        let w = self.rotation_rate_rad_s;
        finite("body.rotation_rate_rad_s", w)?;
        let max_rate_rad_s = self.breakup_rate();
        if w.abs() > max_rate_rad_s {
            return fail("body.rotation_rate_rad_s", w, Problem::RotationTooFast { max_rate_rad_s });
        }
        if let Atmosphere::Exponential { surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m } =
            self.atmosphere
        {
            non_negative("body.atmosphere.density_kg_m3", surface_density_kg_m3)?;
            at_most("body.atmosphere.density_kg_m3", surface_density_kg_m3, MAX_SURFACE_DENSITY_KG_M3)?;
            non_negative("body.atmosphere.pressure_pa", surface_pressure_pa)?;
            at_most("body.atmosphere.pressure_pa", surface_pressure_pa, MAX_SURFACE_PRESSURE_PA)?;
            positive("body.atmosphere.scale_height_m", scale_height_m)?;
            at_least("body.atmosphere.scale_height_m", scale_height_m, MIN_SCALE_HEIGHT_M, MIN_SCALE_HEIGHT_WHY)?;
            at_most("body.atmosphere.scale_height_m", scale_height_m, MAX_SCALE_HEIGHT_M)?;
            positive("body.atmosphere.top_m", top_altitude_m)?;
            at_least("body.atmosphere.top_m", top_altitude_m, MIN_ATMOSPHERE_TOP_M, MIN_ATMOSPHERE_TOP_WHY)?;
            at_most("body.atmosphere.top_m", top_altitude_m, MAX_ATMOSPHERE_TOP_M)?;
        }
        if let Atmosphere::Us1976 { top_altitude_m, .. } = self.atmosphere {
            positive("body.atmosphere.top_m", top_altitude_m)?;
            at_least("body.atmosphere.top_m", top_altitude_m, MIN_ATMOSPHERE_TOP_M, MIN_ATMOSPHERE_TOP_WHY)?;
            // The standard tabulates to 1000 km: no air is modelled above.
            at_most("body.atmosphere.top_m", top_altitude_m, crate::atmosphere::us76::TABLE_TOP_M)?;
        }
        if let Some(o) = self.oblateness {
            finite("body.j2", o.j2)?;
            if o.j2.abs() > crate::gravity::MAX_J2 {
                let within = format!(
                    "must be within ±{} (a field truncated at J2 models no body beyond)",
                    crate::gravity::MAX_J2
                );
                return fail("body.j2", o.j2, Problem::Rule(within));
            }
            positive("body.j2_radius_m", o.reference_radius_m)?;
            at_most("body.j2_radius_m", o.reference_radius_m, MAX_RADIUS_M)?;
        }
        if self.gravity == crate::body::GravityModel::J2 && self.oblateness.is_none() {
            return fail("gravity", f64::NAN, Problem::Rule(format!("the body {} has no J2", self.name)));
        }
        if let Some(f) = self.flattening {
            finite("body.flattening", f)?;
            non_negative("body.flattening", f)?;
            at_most("body.flattening", f, crate::figure::MAX_FLATTENING)?;
        }
        if self.ground == crate::body::GroundModel::Ellipsoid && self.flattening.is_none() {
            return fail("ground", f64::NAN, Problem::Rule(format!("the body {} has no flattening", self.name)));
        }
        Ok(())
    }
}

impl Mission {
    /// Check every value against its range and against the body. This is the
    /// one home of the mission rules: the file loader, the command line and
    /// the estimators call it.
    pub fn validate(&self) -> Result<(), MissionError> {
        self.body.validate()?;
        let l = &self.launch;
        finite("launch.latitude_deg", l.latitude_rad.to_degrees())?;
        check(
            l.latitude_rad.abs() <= std::f64::consts::FRAC_PI_2,
            "launch.latitude_deg",
            l.latitude_rad.to_degrees(),
            "must be within ±90°",
        )?;
        finite("launch.longitude_deg", l.longitude_rad.to_degrees())?;
        check(
            (-std::f64::consts::PI..=std::f64::consts::TAU).contains(&l.longitude_rad),
            "launch.longitude_deg",
            l.longitude_rad.to_degrees(),
            "must be within -180° to 360°",
        )?;
        non_negative("launch.altitude_m", l.altitude_m)?;
        finite("launch.azimuth_deg", l.azimuth_rad.to_degrees())?;
        let t = &self.target;
        if !t.apoapsis_altitude_m.is_finite() {
            return fail("target.apoapsis_m", t.apoapsis_altitude_m, Problem::NotFinite);
        }
        check(
            t.apoapsis_altitude_m > l.altitude_m && t.apoapsis_altitude_m > 0.0,
            "target.apoapsis_m",
            t.apoapsis_altitude_m,
            "must be above the launch site",
        )?;
        positive("target.periapsis_m", t.periapsis_altitude_m)?;
        if t.periapsis_altitude_m > t.apoapsis_altitude_m {
            return fail(
                "target.periapsis_m",
                t.periapsis_altitude_m,
                Problem::Rule(format!("must not exceed apoapsis_m = {}", fmt_num(t.apoapsis_altitude_m))),
            );
        }
        // A bound orbit needs a finite apoapsis well inside any sensible range.
        check(t.apoapsis_altitude_m < 1e12, "target.apoapsis_m", t.apoapsis_altitude_m, "must be below 1e12 m")?;
        self.guidance.law().validate()?;
        if let Some(a) = self.throttle.max_acceleration_g {
            positive("throttle.max_acceleration_g", a)?;
        }
        if let Some(q) = self.throttle.max_dynamic_pressure_pa {
            positive("throttle.max_dynamic_pressure_pa", q)?;
        }
        self.targeting.upper.law().validate()?;
        for (field, a) in [
            ("target.ascending_node_deg", self.targeting.node_rad),
            ("target.argument_of_periapsis_deg", self.targeting.periapsis_argument_rad),
        ] {
            if let Some(a) = a {
                let deg = a.to_degrees();
                finite(field, deg)?;
                check((0.0..=360.0).contains(&deg), field, deg, "must be within 0 to 360 degrees")?;
            }
        }
        self.validate_yaw()?;
        self.validate_wind()?;
        self.path.validate()?;
        self.validate_parking()?;
        self.validate_schedule()?;
        self.launch_azimuth()?;
        Ok(())
    }

    /// The yaw table: finite pairs, times increasing, yaw within ±90°, at
    /// most [`crate::guidance::MAX_PITCH_TABLE_POINTS`] points.
    fn validate_yaw(&self) -> Result<(), MissionError> {
        let points = &self.yaw.points;
        let n = points.len();
        let max = crate::guidance::MAX_PITCH_TABLE_POINTS;
        check(n <= max, "yaw.points", n as f64, &format!("at most {max} points are accepted"))?;
        for (i, &(t, y)) in points.iter().enumerate() {
            let field = "yaw.points";
            if !t.is_finite() || !y.is_finite() {
                return fail(
                    field,
                    i as f64,
                    Problem::Rule(format!("point {i} must be a pair of finite numbers [t_s, yaw_deg]")),
                );
            }
            if y.abs() > std::f64::consts::FRAC_PI_2 + 1e-12 {
                return fail(
                    field,
                    y.to_degrees(),
                    Problem::Rule(format!("point {i}: yaw must be within ±90 degrees")),
                );
            }
            if i > 0 && t <= points[i - 1].0 {
                return fail(field, t, Problem::Rule(format!("point {i}: time does not increase")));
            }
        }
        Ok(())
    }

    /// The wind profile: finite points, altitudes increasing, speeds ≥ 0,
    /// directions within [0°, 360°], at most [`crate::wind::MAX_WIND_POINTS`]
    /// points; a finite scale ≥ 0.
    fn validate_wind(&self) -> Result<(), MissionError> {
        let field = "wind.points";
        let points = self.wind.points();
        let n = points.len();
        let max = crate::wind::MAX_WIND_POINTS;
        check(n <= max, field, n as f64, &format!("at most {max} points are accepted"))?;
        for (i, p) in points.iter().enumerate() {
            let deg = p.from_rad.to_degrees();
            if !(p.altitude_m.is_finite() && p.speed_m_s.is_finite() && deg.is_finite()) {
                let rule = format!("point {i} must be three finite numbers [altitude_m, speed_m_s, from_deg]");
                return fail(field, i as f64, Problem::Rule(rule));
            }
            if p.speed_m_s < 0.0 {
                return fail(field, p.speed_m_s, Problem::Rule(format!("point {i}: speed must not be negative")));
            }
            if !(0.0..=360.0 + 1e-9).contains(&deg) {
                let rule = format!("point {i}: direction must be within 0 to 360 degrees");
                return fail(field, round_deg(deg), Problem::Rule(rule));
            }
            if i > 0 && p.altitude_m <= points[i - 1].altitude_m {
                return fail(field, p.altitude_m, Problem::Rule(format!("point {i}: altitude does not increase")));
            }
        }
        let s = self.wind.scale;
        finite("wind.scale", s)?;
        non_negative("wind.scale", s)
    }

    /// The launch azimuth the flight flies, rad clockwise from north: the
    /// site's `azimuth_rad`, or, with a target inclination, the azimuth
    /// solved from it with the rotation correction (docs/equations.md,
    /// "Launch azimuth from the target inclination"): the inertial azimuth
    /// sin β_i = cos i / cos φ, northerly or southerly, then the surface
    /// azimuth whose velocity, added to the surface's eastward speed, points
    /// along β_i at the target's periapsis speed (the parking orbit's, with
    /// one: the ascent flies to it).
    ///
    /// An inclination below the site's latitude (or above 180° − latitude)
    /// cannot be flown directly: the azimuth is then due east (due west),
    /// and the plane change is the flight's dogleg ([`Mission::dogleg_rad`]).
    pub fn launch_azimuth(&self) -> Result<f64, MissionError> {
        let Some(i) = self.targeting.inclination_rad else {
            return Ok(self.launch.azimuth_rad);
        };
        let deg = i.to_degrees();
        finite("target.inclination_deg", deg)?;
        check((0.0..=180.0).contains(&deg), "target.inclination_deg", deg, "must be within 0 to 180 degrees")?;
        let phi = self.site_latitude_rad();
        // Below the site's latitude (or above 180° − latitude) no direct
        // launch lies in the target plane: the flight launches due east (due
        // west for the retrograde side), the plane nearest the target's, and
        // yaws to the target plane on the way up (a dogleg, [`Mission::dogleg_rad`]).
        let beta_i = (i.cos() / phi.cos()).clamp(-1.0, 1.0).asin(); // in [−π/2, π/2]: east of north (west when negative)
        let beta_i = match self.targeting.direction {
            LaunchDirection::Northerly => beta_i,
            LaunchDirection::Southerly => std::f64::consts::PI - beta_i,
        };
        let b = &self.body;
        // The orbit the ascent flies to: with a parking orbit, that one (the
        // transfer burn leaves it later). The target's speed there instead
        // launched a Falcon 9 GTO at 35° on another azimuth than its ascent
        // to the parking orbit alone (the parking orbit at 34.85°).
        let (peri, apo) = match self.targeting.parking {
            Some(p) => (p.periapsis_altitude_m, p.apoapsis_altitude_m),
            None => (self.target.periapsis_altitude_m, self.target.apoapsis_altitude_m),
        };
        let rp = b.radius_m + peri;
        let ra = b.radius_m + apo;
        let v_orbit = (2.0 * b.mu_m3_s2 * ra / (rp * (ra + rp))).sqrt();
        let v_surface = b.rotation_rate_rad_s * (b.radius_m + self.launch.altitude_m) * phi.cos();
        let east = v_orbit * beta_i.sin() - v_surface;
        let north = v_orbit * beta_i.cos();
        Ok(east.atan2(north).rem_euclid(std::f64::consts::TAU))
    }

    /// The plane change a direct launch cannot make, rad: how far the target
    /// inclination lies below the site's latitude (or above 180° − latitude),
    /// 0 when the target plane passes over the site or no inclination is
    /// targeted. The flight yaws it off on the way up (the dogleg); its cost
    /// is the flight's plane-change loss.
    pub fn dogleg_rad(&self) -> f64 {
        let Some(i) = self.targeting.inclination_rad else {
            return 0.0;
        };
        let phi = self.site_latitude_rad().abs();
        (phi - i).max(i - (std::f64::consts::PI - phi)).max(0.0)
    }

    /// [`Mission::validate`], and the one rule the estimators add: the target
    /// periapsis at or above the launch site (the budget's ascent climbs to it
    /// from the pad; a flight may still aim below a high pad).
    pub fn validate_for_estimate(&self) -> Result<(), MissionError> {
        self.validate()?;
        let (peri, pad) = (self.target.periapsis_altitude_m, self.launch.altitude_m);
        check(peri >= pad, "target.periapsis_m", peri, "must be at or above the launch site")
    }
}

/// The finest telemetry sample interval accepted, s.
pub const MIN_SAMPLE_INTERVAL_S: f64 = 1e-6;

impl Options {
    /// Check the numerical options.
    pub fn validate(&self) -> Result<(), MissionError> {
        check(self.rtol > 0.0 && self.rtol <= 1e-2, "rtol", self.rtol, "must be in (0, 0.01]")?;
        check(self.rtol >= 1e-14, "rtol", self.rtol, "must be at least 1e-14 (double precision)")?;
        check(self.max_step_s > 0.0, "max_step_s", self.max_step_s, "must be positive")?;
        check(self.max_time_s > 0.0, "max_time_s", self.max_time_s, "must be positive")?;
        // As RK4's step below: a limit that asks for more steps than any
        // flight may take (a 1e-12 s step ran the 10-million-step limit for
        // minutes before failing) is refused up front.
        check(
            self.max_time_s / self.max_step_s <= 1e9,
            "max_step_s",
            self.max_step_s,
            "is too small for the time limit",
        )?;
        if let Some(dt) = self.sample_interval_s {
            check(dt > 0.0, "sample_interval_s", dt, "must be positive")?;
            // The number of samples is counted as the flight goes (a short
            // flight may sample finely whatever its time limit): see
            // `flight::MAX_SAMPLES`. Here only an interval finer than any
            // telemetry needs is refused (the integrator's event location is
            // itself 1e-10 s at best).
            check(dt >= MIN_SAMPLE_INTERVAL_S, "sample_interval_s", dt, "must be at least 1e-6 s")?;
        }
        if let Method::Rk4 { step_s } = self.method {
            check(step_s > 0.0, "step_s", step_s, "must be positive")?;
            check(self.max_time_s / step_s <= 1e9, "step_s", step_s, "is too small for the time limit")?;
        }
        Ok(())
    }
}
