//! The tuner's settings, its answer and its errors.

use crate::flight::{Flight, FlightError};
use crate::integrate::IntegrateError;
use crate::mission::{Mission, MissionError, Options};
use serde::Serialize;
use thiserror::Error;

/// The search's settings and the flight's constraints beyond the mission.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TuneOptions {
    /// Largest miss of each apsis that counts as reaching the target, m.
    pub tolerance_m: f64,
    /// Largest number of flights one tune may fly (at least 8).
    pub max_flights: usize,
    /// Reject (do not count as reached) a flight whose maximum dynamic
    /// pressure exceeds this, Pa. Unlike the mission's throttle limit, which
    /// throttles to hold it, this only judges.
    pub reject_dynamic_pressure_pa: Option<f64>,
    /// Reject a flight whose sensed acceleration (thrust and drag over
    /// mass, the telemetry's `acceleration_g`) exceeds this many g0. Judged
    /// on the flight's samples, every event among them (where the peak
    /// comes); only then are samples made, at the solver's interval.
    pub reject_acceleration_g: Option<f64>,
    /// The solver options every candidate is flown with (telemetry off:
    /// the sample interval serves only the acceleration bound).
    pub solver: Options,
    /// Threads for the flights of the scans, which are independent (1:
    /// none started). The answer is the same for every count.
    pub threads: usize,
}

impl Default for TuneOptions {
    fn default() -> Self {
        TuneOptions {
            tolerance_m: crate::flight::APSIS_TOLERANCE_M,
            max_flights: 600,
            reject_dynamic_pressure_pa: None,
            reject_acceleration_g: None,
            solver: Options::default(),
            threads: 2,
        }
    }
}

/// Smallest flight budget accepted: one scan point per parameter and a few more.
pub const MIN_FLIGHTS: usize = 8;

/// Largest flight budget accepted (a bound on a tune's time).
pub const MAX_FLIGHTS: usize = 100_000;

/// Largest number of pitch-table knots tuned one by one; a longer table is
/// tuned as the one-parameter family of its scan only.
pub const MAX_TUNED_KNOTS: usize = 16;

impl TuneOptions {
    /// Check the options (the solver options by [`Options::validate`]).
    pub fn validate(&self) -> Result<(), MissionError> {
        let rule = |field: &'static str, value: f64, reason: &str| MissionError::OutOfRange {
            field,
            value,
            problem: crate::mission::Problem::Rule(reason.into()),
        };
        crate::flight::Tolerances { apsis_m: self.tolerance_m, ..Default::default() }.validate()?;
        if !(MIN_FLIGHTS..=MAX_FLIGHTS).contains(&self.max_flights) {
            return Err(rule(
                "max_flights",
                self.max_flights as f64,
                &format!("must be within {MIN_FLIGHTS}..={MAX_FLIGHTS}"),
            ));
        }
        if let Some(q) = self.reject_dynamic_pressure_pa {
            if !(q.is_finite() && q > 0.0) {
                return Err(rule("reject_q", q, "must be a positive finite pressure"));
            }
        }
        if let Some(a) = self.reject_acceleration_g {
            if !(a.is_finite() && a > 0.0) {
                return Err(rule("reject_accel", a, "must be a positive finite number of g0"));
            }
        }
        self.solver.validate()
    }
}

/// One tuned parameter: its vehicle-file key, value and the range searched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TunedParameter {
    /// The key under `[mission.guidance]` (`tau_s`, `kick_angle_deg`,
    /// `points[2].pitch_deg`, …), in its unit.
    pub name: String,
    /// The tuned value, in the key's unit.
    pub value: f64,
    /// Lower end of the range searched.
    pub lower: f64,
    /// Upper end of the range searched.
    pub upper: f64,
}

/// How far the chosen flight's end orbit is from the target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Miss {
    /// Apoapsis altitude − target apoapsis altitude, m (infinite when open).
    pub apoapsis_m: f64,
    /// Periapsis altitude − target periapsis altitude, m.
    pub periapsis_m: f64,
    /// Inclination − target inclination, deg; `None` while the mission has
    /// no inclination target.
    pub inclination_deg: Option<f64>,
    /// Impulsive Δv from the end orbit to the target apsides ([`apsides_dv`]), m/s.
    pub dv_m_s: f64,
}

/// What the miss Δv of a flight that did not reach the target was computed from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShortfallBasis {
    /// The final orbit of a flight that ended in orbit.
    FinalOrbit,
    /// The conic of the end state of a flight that ran dry, fell or stopped
    /// on the way (an estimate).
    EndState,
}

/// Why the best flight is short of the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShortfallReason {
    /// The miss needs more Δv than the propellant left gives
    /// ([`Shortfall::dv_m_s`] > 0).
    DeltaV,
    /// The propellant left would give the Δv still needed, but the flight
    /// did not end within the tolerance (the sequence, not the vehicle).
    Tolerance,
    /// The flight breaks the mission's path constraints or a rejection
    /// bound ([`Tuning::bounds`], the flight's `path` checks say which).
    Constraints,
}

/// How far short of the target the best flight is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shortfall {
    /// Δv missing: the miss Δv less what the propellant left can give
    /// (Tsiolkovsky through the stages still attached), m/s; zero when the
    /// propellant left would do but the flight did not end within tolerance.
    pub dv_m_s: f64,
    /// The payload whose removal buys that Δv (Tsiolkovsky through every
    /// stage from the pad), kg; `None` when even no payload would not.
    pub payload_kg: Option<f64>,
    /// What the miss Δv was computed from.
    pub basis: ShortfallBasis,
    /// Why it is short: never a bare 0 m/s.
    pub reason: ShortfallReason,
}

/// The chosen flight against the rejection bounds of [`TuneOptions`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounds {
    /// No bound exceeded (true when none was set).
    pub met: bool,
    /// The flight's maximum dynamic pressure, Pa (`None` in vacuum).
    pub max_q_pa: Option<f64>,
    /// The bound on it ([`TuneOptions::reject_dynamic_pressure_pa`]), Pa.
    pub reject_q_pa: Option<f64>,
    /// Its peak sensed acceleration, g0 ([`peak_acceleration_g`]); `None`
    /// when no acceleration bound was set (not measured).
    pub peak_acceleration_g: Option<f64>,
    /// The bound on it ([`TuneOptions::reject_acceleration_g`]), g0.
    pub reject_acceleration_g: Option<f64>,
    /// No path constraint of the mission violated (each one's check is the
    /// flight's `path.checks`; `met` includes this).
    pub path_constraints_met: bool,
}

/// The result of a tune.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tuning {
    /// The tuned parameters.
    pub parameters: Vec<TunedParameter>,
    /// Refinement iterations (golden-section or Nelder–Mead steps).
    pub iterations: u32,
    /// Flights flown, scan and refinement.
    pub flights_flown: usize,
    /// The chosen flight's miss.
    pub miss: Miss,
    /// The chosen flight reaches the target within tolerance and bounds.
    pub reached: bool,
    /// Propellant left in the stages still attached at the end, kg.
    pub propellant_left_kg: f64,
    /// The tolerance the apsides were judged with, m.
    pub tolerance_m: f64,
    /// `None` when reached; else how far short the best flight is.
    pub shortfall: Option<Shortfall>,
    /// The chosen flight against the rejection bounds.
    pub bounds: Bounds,
    /// The tuned mission: the input with the tuned parameters.
    #[serde(skip)]
    pub mission: Mission,
    /// The chosen flight, flown with telemetry off.
    #[serde(skip)]
    pub flight: Flight,
}

/// Why a tune could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TuneError {
    /// The vehicle, mission or options were refused before any flight.
    #[error(transparent)]
    Flight(#[from] FlightError),
    /// A tuning option out of range.
    #[error(transparent)]
    Options(MissionError),
    /// No candidate could be flown at all (every one failed).
    #[error("no candidate flight could be flown: {0}")]
    NoFlight(FlightError),
    /// [`STEP_LIMIT_RUN`] flights in a row stopped at the integrator's step
    /// limit: the solver settings (a fixed step far too small, a tolerance
    /// far too tight) would make every flight as long, so the search stops
    /// rather than fly the rest of its budget that way.
    #[error("{run} flights in a row stopped at the integrator's limit of {max_steps} steps (the last by t = {t_s} s), after {flights} flights")]
    StepLimit {
        /// Flights flown in all.
        flights: usize,
        /// How many in a row hit the limit ([`STEP_LIMIT_RUN`]).
        run: usize,
        /// The integrator's step limit.
        max_steps: u64,
        /// Flight time the last of them reached, s.
        t_s: f64,
    },
}

/// Flights in a row that may stop at the integrator's step limit before a
/// tune (and so a payload search) gives up with [`TuneError::StepLimit`].
pub const STEP_LIMIT_RUN: usize = 3;

/// The flights in a row that stopped at the step limit.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct StepLimitRun {
    pub(super) run: usize,
    /// (max steps, t s) of the last.
    pub(super) last: Option<(u64, f64)>,
}

impl StepLimitRun {
    /// Note a flight's result; true once [`STEP_LIMIT_RUN`] in a row hit the limit.
    pub(super) fn note(&mut self, r: Result<(), &FlightError>) -> bool {
        match r {
            Err(FlightError::Integrate(IntegrateError::TooManySteps { t_s, max_steps })) => {
                self.run += 1;
                self.last = Some((*max_steps, *t_s));
            }
            _ => self.run = 0,
        }
        self.run >= STEP_LIMIT_RUN
    }
}
