//! Tuning of the atmospheric phase: a derivative-free search over the
//! open-loop parameters of the mission's pitch program for the flight that
//! reaches the target orbit with the most propellant left, and, where no
//! flight does, how far short the best one is (Δv and payload).
//!
//! # What is varied
//!
//! Only the parameters of the open-loop program the mission already flies
//! ([`Guidance`]): the exponential program's τ; the gravity turn's kick speed
//! (or kick altitude) and kick angle; a pitch table's pitches (its abscissae
//! are kept). Everything else — vehicle, body, site, target, throttle limits,
//! cut-off rule, the vacuum phase — is flown as given. The ranges come from
//! the vehicle, never from a hand-tuned start (the ranges are listed at the
//! private `space` function).
//!
//! # How a flight is judged
//!
//! Each candidate is flown with [`flight::simulate_with`] into [`Discard`]
//! (telemetry off) and judged from its [`Flight`] alone:
//!
//! * **reached**: outcome orbit, apoapsis and periapsis within
//!   [`TuneOptions::tolerance_m`] of the target, and no rejection bound
//!   ([`TuneOptions::reject_dynamic_pressure_pa`],
//!   [`TuneOptions::reject_acceleration_g`]) exceeded;
//! * **miss Δv**: the impulsive Δv that would take the flight's end orbit to
//!   the target apsides, two tangential impulses at the apsides
//!   ([`apsides_dv`], docs/equations.md "Tuning: the miss Δv and the
//!   payload shortfall"). For a flight in orbit it is computed from the final
//!   orbit; for a flight that ran dry, fell or stopped on the way, from the
//!   conic of its end state (an estimate), except for a flight that ran dry
//!   under the closed-loop guidance, whose report's Δv to go (the planned
//!   path's, losses to come included) is used instead. With a target
//!   inclination, the plane change 2·v·sin(Δi/2) at the target's circular
//!   speed is added;
//! * **merit** (maximised): the propellant left after spending the miss Δv
//!   from what is left (Tsiolkovsky through the stages still attached,
//!   S2-1.9); when what is left cannot give it, minus the payload whose
//!   removal buys the difference; less a penalty for apsides outside the
//!   tolerance and for a rejection bound exceeded. It is continuous across
//!   "ran dry" → "orbit", so the search climbs from one to the other.
//!
//! The answer is the reached flight with the most propellant left; if none
//! was reached, the flight of best merit with its [`Shortfall`].
//!
//! # The search
//!
//! In coordinates scaled to [0, 1] per parameter (logarithmic for τ and the
//! kick speed or altitude): a coarse scan first (a 1-D grid; a 2-D grid for
//! the gravity turn; a one-parameter family of exponential tables for a
//! pitch table), then a refinement from the best point of the scan —
//! golden-section search in 1-D on the scan cell around it, Nelder–Mead in
//! n-D with a simplex of one scan cell — every step capped so that a tune
//! flies at most [`TuneOptions::max_flights`] flights. Nothing is random:
//! the same input gives the same flights in the same order and the same
//! result, bit for bit.
//!
//! # The closed loop
//!
//! The search varies only the open-loop atmospheric program: a closed-loop
//! vacuum guidance selected by the mission (`[mission.upper]`) is flown as
//! the mission says, and steers the rest of the way to the target apsides
//! and plane; the tuner then finds the atmospheric phase that leaves it the
//! most propellant. The target inclination (`target.inclination_deg`)
//! enters the miss and counts against [`INCLINATION_TOLERANCE_DEG`].
//!
//! **Units:** SI; the parameters are named in the vehicle file's keys and
//! units (`tau_s`, `kick_speed_m_s`, `kick_angle_deg`,
//! `points[i].pitch_deg`), the mission carries radians as usual.

use crate::flight::{self, Discard, Flight, FlightError, Outcome, Sample, TelemetrySink};
use crate::guidance::law::TuneContext;
use crate::integrate::IntegrateError;
use crate::mission::{Mission, MissionError, Options};
use crate::orbit::apsides;
use crate::roots::{self, Bracket};
use crate::staging::{self, StageFuel};
use crate::vehicle::Vehicle;
use crate::Vec3;
use serde::Serialize;
use std::ops::ControlFlow;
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
}

impl Default for TuneOptions {
    fn default() -> Self {
        TuneOptions {
            tolerance_m: 1000.0,
            max_flights: 600,
            reject_dynamic_pressure_pa: None,
            reject_acceleration_g: None,
            solver: Options::default(),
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
        if !(self.tolerance_m.is_finite() && self.tolerance_m > 0.0) {
            return Err(rule("tolerance", self.tolerance_m, "must be a positive finite distance"));
        }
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
pub struct Parameter {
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
}

/// The result of a tune.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tuning {
    /// The tuned parameters.
    pub parameters: Vec<Parameter>,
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
struct StepLimitRun {
    run: usize,
    /// (max steps, t s) of the last.
    last: Option<(u64, f64)>,
}

impl StepLimitRun {
    /// Note a flight's result; true once [`STEP_LIMIT_RUN`] in a row hit the limit.
    fn note(&mut self, r: Result<(), &FlightError>) -> bool {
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

/// The target inclination of `mission`, deg (`target.inclination_deg`),
/// `None` when the mission flies a plane of its azimuth: the one place the
/// tuner reads it.
fn target_inclination_deg(mission: &Mission) -> Option<f64> {
    mission.targeting.inclination_rad.map(f64::to_degrees)
}

/// Largest inclination miss that counts as reached, deg (issue 9: 0.05°).
pub const INCLINATION_TOLERANCE_DEG: f64 = 0.05;

/// Speed on a conic with apsides `r` and `r_other` at apsis `r`:
/// v = √(2μ·r_other / (r·(r + r_other))) (vis-viva, S2-2.20, at an apsis).
fn apsis_speed(mu: f64, r: f64, r_other: f64) -> f64 {
    (2.0 * mu * r_other / (r * (r + r_other))).sqrt()
}

/// Impulsive Δv from the conic of apsides radii (`rp`, `ra`) to the target
/// apsides radii (`target_p`, `target_a`) by two tangential impulses, the
/// cheaper order of: at `rp` move the far apsis to `target_a`, then there
/// move the near one to `target_p`; or at `ra` move the near apsis to
/// `target_p`, then there the far one to `target_a`. m, m³/s² → m/s.
/// (Coplanar: a plane change, once there is an inclination target, is not in it.)
pub fn apsides_dv(mu: f64, rp: f64, ra: f64, target_p: f64, target_a: f64) -> f64 {
    let v = |r: f64, other: f64| apsis_speed(mu, r, other);
    let first = (v(rp, target_a) - v(rp, ra)).abs() + (v(target_a, target_p) - v(target_a, rp)).abs();
    let second = (v(ra, target_p) - v(ra, rp)).abs() + (v(target_p, target_a) - v(target_p, ra)).abs();
    first.min(second)
}

/// How far below every flight that ended in space a flight that ended on
/// the ground (or never lifted off, or ran out of time) ranks, kg of merit.
const IMPACT_PENALTY_KG: f64 = 1e9;

/// A miss Δv beyond this is taken as this (a flight that fell back on the
/// pad has a near-radial conic whose apsis Δv is unbounded), m/s.
const MAX_MISS_DV_M_S: f64 = 1e5;

/// The state of each stage at the end of `f`, for the staging walk.
fn end_fuel(f: &Flight) -> Vec<StageFuel> {
    f.stages
        .iter()
        .map(|s| StageFuel {
            propellant_kg: s.propellant_left_kg,
            ignited: s.ignition_t_s.is_some(),
            burnt_out: s.burnout_t_s.is_some(),
            separated: s.separation_t_s.is_some(),
        })
        .collect()
}

/// Propellant left in the stages still attached at the end of `f`, kg.
pub fn propellant_left_kg(f: &Flight) -> f64 {
    f.stages.iter().filter(|s| s.separation_t_s.is_none()).map(|s| s.propellant_left_kg).sum()
}

/// The propellant that spending `dv_m_s` from `fuel` takes at full throttle
/// in vacuum (Tsiolkovsky along the staging walk, S2-1.9), kg; `Err(missing)`
/// with the Δv the stages cannot give, m/s.
fn propellant_for_dv(v: &Vehicle, fuel: &[StageFuel], dv_m_s: f64) -> Result<f64, f64> {
    let mut remaining = dv_m_s;
    let mut spent = 0.0;
    // Every burn empties a stage: the walk ends after at most n burns.
    for b in staging::burns(v, fuel) {
        if remaining <= 0.0 {
            break;
        }
        let ve = b.exhaust_velocity_vac_m_s();
        if b.dv_vac_m_s >= remaining {
            return Ok(spent + b.mass_start_kg * (1.0 - (-remaining / ve).exp()));
        }
        remaining -= b.dv_vac_m_s;
        spent += b.propellant_kg;
    }
    if remaining <= 0.0 {
        Ok(spent)
    } else {
        Err(remaining)
    }
}

/// Ideal vacuum Δv of `v` from the pad with payload `payload_kg` (S2-1.9
/// along the staging walk), m/s.
fn pad_dv(v: &Vehicle, payload_kg: f64) -> f64 {
    let mut w = v.clone();
    w.payload_kg = payload_kg;
    staging::burns(&w, &staging::pad_state(&w)).map(|b| b.dv_vac_m_s).sum()
}

/// The payload whose removal adds `dv_m_s` to the vehicle's ideal Δv from
/// the pad, kg; `None` when removing all of it does not.
pub fn payload_for_dv(v: &Vehicle, dv_m_s: f64) -> Option<f64> {
    if dv_m_s.is_nan() || dv_m_s <= 0.0 {
        return Some(0.0);
    }
    let p = v.payload_kg;
    let base = pad_dv(v, p);
    let f = |x: f64| Ok::<f64, ()>(pad_dv(v, p - x) - base - dv_m_s);
    let fb = f(p).ok()?;
    if fb < 0.0 || p <= 0.0 {
        return None;
    }
    let settings = roots::Settings { x_tolerance: 1e-6 * p.max(1.0), ..roots::Settings::default() };
    let root = roots::illinois(f, |y| y < 0.0, Bracket { a: 0.0, fa: -dv_m_s, b: p, fb }, &settings).ok()?;
    // The root lies in the final bracket; its upper end buys at least dv.
    Some(root.bracket.b)
}

/// The largest sensed acceleration (thrust and drag over mass) of a flight,
/// g0, from its samples. The peak comes just before an event (a burnout, a
/// throttle limit engaging), whose own sample shows the state after it; so
/// at an event the force of the last two samples since the event before
/// (one configuration of engines) is extrapolated linearly to the event's
/// time — never downwards — and divided by the mass at the event.
#[derive(Default)]
struct PeakAcceleration {
    peak_g: f64,
    /// (time s, force over g0 kg) of the last two samples with thrust
    /// since the last event, newest last.
    history: [Option<(f64, f64)>; 2],
}

impl TelemetrySink for PeakAcceleration {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        self.peak_g = self.peak_g.max(s.acceleration_g);
        if s.event.is_some() {
            if let [older, Some((t1, f1))] = self.history {
                let slope = match older {
                    Some((t0, f0)) if t1 > t0 => ((f1 - f0) / (t1 - t0)).max(0.0),
                    _ => 0.0,
                };
                if s.t_s > t1 && s.mass_kg > 0.0 {
                    let f = f1 + slope * (s.t_s - t1);
                    self.peak_g = self.peak_g.max(f / s.mass_kg);
                }
            }
            self.history = [None, None];
        }
        if s.thrust_n > 0.0 {
            self.history = [self.history[1], Some((s.t_s, s.acceleration_g * s.mass_kg))];
        }
        ControlFlow::Continue(())
    }
}

/// The peak sensed acceleration of the flight of `vehicle` on `mission`, g0,
/// as the tuner judges [`TuneOptions::reject_acceleration_g`]: sampled at
/// `options.sample_interval_s` (1 s when `None`) and at every event.
pub fn peak_acceleration_g(vehicle: &Vehicle, mission: &Mission, options: &Options) -> Result<f64, FlightError> {
    let mut sink = PeakAcceleration::default();
    let sampled = Options { sample_interval_s: Some(options.sample_interval_s.unwrap_or(1.0)), ..*options };
    flight::simulate_with(vehicle, mission, &sampled, &mut sink)?;
    Ok(sink.peak_g)
}

/// A flight and its judgement.
#[derive(Clone)]
struct Judged {
    flight: Flight,
    merit: f64,
    reached: bool,
    propellant_kg: f64,
    miss: Miss,
    shortfall: Shortfall,
    bounds: Bounds,
}

/// The judge: the fixed inputs of every candidate's evaluation.
struct Judge<'a> {
    vehicle: &'a Vehicle,
    options: &'a TuneOptions,
    /// Penalty scale, kg: 1 % of the propellant loaded.
    weight_kg: f64,
}

impl Judge<'_> {
    fn judge(&self, mission: &Mission, f: Flight, peak_g: f64) -> Judged {
        let body = &mission.body;
        let mu = body.mu_m3_s2;
        let rt_a = body.radius_m + mission.target.apoapsis_altitude_m;
        let rt_p = body.radius_m + mission.target.periapsis_altitude_m;
        let (basis, rp, ra, incl) = match (&f.final_orbit, f.outcome) {
            (Some(o), Outcome::Orbit) => (
                ShortfallBasis::FinalOrbit,
                body.radius_m + o.periapsis_altitude_m,
                body.radius_m + o.apoapsis_altitude_m,
                o.inclination_deg,
            ),
            _ => {
                let r = Vec3::from(f.end_position_m);
                let v = Vec3::from(f.end_velocity_m_s);
                let energy = 0.5 * v.norm_squared() - mu / r.norm();
                let h = r.cross(&v).norm();
                let (rp, ra) = apsides(energy, h, mu);
                let incl = f.final_orbit.map_or(f64::NAN, |o| o.inclination_deg);
                (ShortfallBasis::EndState, rp, ra, incl)
            }
        };
        let mut dv = apsides_dv(mu, rp.max(1.0), ra, rt_p, rt_a);
        let target_incl = target_inclination_deg(mission);
        // A plane error costs the single-impulse plane change at the target
        // orbit's mean circular speed, 2·v·sin(Δi/2) (the isosceles velocity
        // triangle of a turn of the velocity by Δi at constant speed).
        if let (Some(i), true) = (target_incl, incl.is_finite()) {
            let v_circ = (2.0 * mu / (rt_a + rt_p)).sqrt();
            dv += 2.0 * v_circ * ((incl - i).to_radians().abs() / 2.0).sin();
        }
        // A flight that ran dry under the closed loop: its guidance knows the
        // Δv still to go along the planned path (losses to come included),
        // a better figure than the end state's conic.
        if let (Some(g), Outcome::OutOfPropellant) = (&f.guidance, f.outcome) {
            if g.dv_to_go_m_s.is_finite() && g.dv_to_go_m_s > 0.0 {
                dv = g.dv_to_go_m_s;
            }
        }
        if dv.is_nan() || dv > MAX_MISS_DV_M_S {
            dv = MAX_MISS_DV_M_S;
        }
        let miss = Miss {
            apoapsis_m: ra - rt_a,
            periapsis_m: rp - rt_p,
            inclination_deg: target_incl.map(|i| incl - i),
            dv_m_s: dv,
        };
        let tol = self.options.tolerance_m;
        let excess = |m: f64| if m.is_finite() { (m.abs() - tol).max(0.0) / tol } else { 1e3 };
        let mut off = excess(miss.apoapsis_m) + excess(miss.periapsis_m);
        if let Some(di) = miss.inclination_deg {
            off += if di.is_finite() {
                (di.abs() - INCLINATION_TOLERANCE_DEG).max(0.0) / INCLINATION_TOLERANCE_DEG
            } else {
                1e3
            };
        }
        let mut over = 0.0;
        if let (Some(limit), Some(q)) = (self.options.reject_dynamic_pressure_pa, f.max_q) {
            over += (q.q_pa / limit - 1.0).max(0.0);
        }
        if let Some(limit) = self.options.reject_acceleration_g {
            over += (peak_g / limit - 1.0).max(0.0);
        }
        let propellant_kg = propellant_left_kg(&f);
        // The propellant left after a fall to the ground, a lift-off that
        // never came or the time limit cannot be spent any more: such a
        // flight is short by the whole miss Δv, and ranks below every flight
        // that ended in space (IMPACT_PENALTY_KG), so a search never prefers
        // crashing early with full tanks.
        let usable =
            matches!(f.outcome, Outcome::Orbit | Outcome::Suborbital | Outcome::OutOfPropellant | Outcome::Escape);
        let spent = if usable { propellant_for_dv(self.vehicle, &end_fuel(&f), dv) } else { Err(dv) };
        let (mut merit, short_dv) = match spent {
            Ok(spent) => (propellant_kg - spent, 0.0),
            Err(missing) => match payload_for_dv(self.vehicle, missing) {
                Some(p) => (-p, missing),
                // Past the whole payload: keep falling with the Δv missing.
                None => (-self.vehicle.payload_kg - missing, missing),
            },
        };
        if !usable {
            merit -= IMPACT_PENALTY_KG;
        }
        if !merit.is_finite() {
            merit = -MAX_MISS_DV_M_S - self.vehicle.payload_kg;
        }
        merit -= self.weight_kg * off.min(1e3);
        let violated = over > 0.0;
        if violated {
            merit = merit.min(0.0) - self.weight_kg * (1.0 + over.min(1e3));
        }
        let reached = f.outcome == Outcome::Orbit && off == 0.0 && !violated;
        let shortfall = Shortfall { dv_m_s: short_dv, payload_kg: payload_for_dv(self.vehicle, short_dv), basis };
        let bounds = Bounds {
            met: !violated,
            max_q_pa: f.max_q.map(|q| q.q_pa),
            reject_q_pa: self.options.reject_dynamic_pressure_pa,
            peak_acceleration_g: self.options.reject_acceleration_g.map(|_| peak_g),
            reject_acceleration_g: self.options.reject_acceleration_g,
        };
        Judged { flight: f, merit, reached, propellant_kg, miss, shortfall, bounds }
    }
}

/// One searched parameter, in scaled coordinates u ∈ [0, 1].
#[derive(Debug, Clone, PartialEq)]
struct Axis {
    name: String,
    lower: f64,
    upper: f64,
    log: bool,
}

impl Axis {
    /// The scaled coordinate of `x`, the inverse of [`Axis::value`] (clamped to [0, 1]).
    fn unit(&self, x: f64) -> f64 {
        let u = if self.log {
            (x / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (x - self.lower) / (self.upper - self.lower)
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        }
    }

    fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let x = if self.log {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + (self.upper - self.lower) * u
        };
        x.clamp(self.lower, self.upper)
    }
}

/// The program's parameters and how to put them into a mission: the law's
/// tunables (its own ranges, [`crate::guidance::Law::tunables`]) and, for a
/// table law, the abscissae of its knots.
#[derive(Debug, Clone, PartialEq)]
struct Space {
    axes: Vec<Axis>,
    knots: Option<Vec<f64>>,
}

/// How the search walks a space.
enum Shape {
    /// One parameter: a scan, then a golden-section search.
    Line,
    /// Two parameters (a gravity turn's trigger and angle): a grid, then Nelder–Mead.
    Plane,
    /// A table's knots: a scan of a one-parameter family, then its scale
    /// (a long table) or Nelder–Mead on every knot.
    Table,
}

/// Longest first burn considered, s (a bound on τ's range).
const MAX_FIRST_BURN_S: f64 = 1e5;

/// The burn time T₁ of the first group from the pad (the staging walk
/// until the first group's last stage is empty), s; 100 s when the walk
/// gives none.
fn first_burn_s(vehicle: &Vehicle) -> f64 {
    let groups = vehicle.burn_groups();
    let first_end = groups.first().map_or(0, |g| g.end);
    let mut t1 = 0.0;
    for b in staging::burns(vehicle, &staging::pad_state(vehicle)) {
        if b.stages.iter().any(|&i| i >= first_end) {
            break;
        }
        t1 += b.duration_s;
    }
    if t1.is_finite() && t1 > 0.0 {
        t1.min(MAX_FIRST_BURN_S)
    } else {
        100.0
    }
}

/// The search space of `mission`'s program, its ranges derived from
/// `vehicle` by the law ([`crate::guidance::Law::tunables`]).
fn space(vehicle: &Vehicle, mission: &Mission) -> Space {
    let law = mission.guidance.law();
    let ctx = TuneContext { first_burn_s: first_burn_s(vehicle), pad_altitude_m: mission.launch.altitude_m };
    let axes = law
        .tunables(&ctx)
        .into_iter()
        .map(|t| Axis { name: t.name, lower: t.lower, upper: t.upper, log: t.log })
        .collect();
    Space { axes, knots: law.knots() }
}

impl Space {
    fn shape(&self) -> Shape {
        match (&self.knots, self.axes.len()) {
            (Some(_), _) => Shape::Table,
            (None, 2) => Shape::Plane,
            (None, _) => Shape::Line,
        }
    }

    /// A table too long to move every knot: the family's one coordinate.
    fn long_table(&self) -> bool {
        self.knots.is_some() && self.axes.len() > MAX_TUNED_KNOTS
    }

    /// Number of coordinates the refinement moves.
    fn dims(&self) -> usize {
        if self.long_table() {
            1
        } else {
            self.axes.len()
        }
    }

    /// The parameter values at scaled point `u`.
    fn values(&self, u: &[f64]) -> Vec<f64> {
        if self.long_table() {
            self.family(u[0])
        } else {
            self.axes.iter().zip(u).map(|(a, &x)| a.value(x)).collect()
        }
    }

    /// A pitch table's scan family: pitch_i = 90°·exp(−(x_i − x_0)/s), s
    /// from 2 % to 5 × the table's span (log in `w` ∈ [0, 1]), deg.
    fn family(&self, w: f64) -> Vec<f64> {
        let Some(xs) = &self.knots else { return Vec::new() };
        let (x0, x1) = (xs.first().copied().unwrap_or(0.0), xs.last().copied().unwrap_or(1.0));
        let span = if x1 > x0 { x1 - x0 } else { 1.0 };
        let s = 0.02 * span * 250f64.powf(w.clamp(0.0, 1.0));
        xs.iter().map(|&x| 90.0 * (-(x - x0) / s).exp()).collect()
    }

    /// The scaled point of a family member (table knots of `family(w)`).
    fn family_point(&self, w: f64) -> Vec<f64> {
        if self.knots.is_some() && !self.long_table() {
            self.family(w).iter().map(|p| (p / 90.0).clamp(0.0, 1.0)).collect()
        } else {
            vec![w]
        }
    }

    /// The mission with the parameter values `x` (in the keys' units).
    fn mission(&self, base: &Mission, x: &[f64]) -> Mission {
        let mut m = base.clone();
        let law = m.guidance.law_mut();
        for (a, &v) in self.axes.iter().zip(x) {
            law.set(&a.name, v);
        }
        m
    }

    /// The scaled coordinates of the mission's own program, where the
    /// space has one coordinate per parameter (not a long table's family).
    fn units_of(&self, mission: &Mission) -> Option<Vec<f64>> {
        if self.long_table() {
            return None;
        }
        let law = mission.guidance.law();
        self.axes.iter().map(|a| law.get(&a.name).map(|x| a.unit(x))).collect()
    }

    /// The parameters reported for values `x`.
    fn parameters(&self, x: &[f64]) -> Vec<Parameter> {
        self.axes
            .iter()
            .zip(x)
            .map(|(a, &v)| Parameter { name: a.name.clone(), value: v, lower: a.lower, upper: a.upper })
            .collect()
    }
}

/// How the search flies a candidate.
pub(crate) type Fly = fn(&Vehicle, &Mission, &Options, &mut dyn TelemetrySink) -> Result<Flight, FlightError>;

/// The search state: flights flown, the best found.
struct Search<'a> {
    vehicle: &'a Vehicle,
    base: &'a Mission,
    space: Space,
    judge: Judge<'a>,
    solver: Options,
    /// Sample interval of the flights that judge the acceleration bound, s.
    peak_interval_s: f64,
    flown: usize,
    cap: usize,
    /// Best by merit: (merit, values, judged).
    best: Option<(Vec<f64>, Judged)>,
    /// Best reached, by propellant left.
    best_reached: Option<(Vec<f64>, Judged)>,
    last_error: Option<FlightError>,
    /// The flights in a row at the step limit; the search stops at [`STEP_LIMIT_RUN`].
    step_limit: StepLimitRun,
    /// How a candidate is flown: [`flight::simulate_with`] (a test's stand-in otherwise).
    fly: Fly,
    step_limited: bool,
}

impl Search<'_> {
    fn exhausted(&self) -> bool {
        self.flown >= self.cap
    }

    /// [`Search::eval`], `None` once the flight budget is spent.
    fn try_eval(&mut self, u: &[f64]) -> Option<f64> {
        (!self.exhausted()).then(|| self.eval(u))
    }

    /// Fly the candidate at scaled point `u`; its merit (−∞ when it could
    /// not be flown or the budget is spent).
    fn eval(&mut self, u: &[f64]) -> f64 {
        if self.exhausted() {
            return f64::NEG_INFINITY;
        }
        self.flown += 1;
        let x = self.space.values(u);
        let m = self.space.mission(self.base, &x);
        let (result, peak) = if self.judge.options.reject_acceleration_g.is_some() {
            // The flight records no samples at all with telemetry off; the
            // peak comes at an event (a burnout, a limit engaging), and events
            // are sampled whenever samples are recorded.
            let mut sink = PeakAcceleration::default();
            let sampled = Options { sample_interval_s: Some(self.peak_interval_s), ..self.solver };
            let r = (self.fly)(self.vehicle, &m, &sampled, &mut sink);
            (r, sink.peak_g)
        } else {
            ((self.fly)(self.vehicle, &m, &self.solver, &mut Discard), 0.0)
        };
        if self.step_limit.note(result.as_ref().map(|_| ())) {
            // No more flights: every later `eval` finds the budget spent.
            self.step_limited = true;
            self.cap = self.flown;
        }
        let f = match result {
            Ok(f) => f,
            Err(e) => {
                self.last_error = Some(e);
                return f64::NEG_INFINITY;
            }
        };
        let j = self.judge.judge(&m, f, peak);
        let merit = j.merit;
        if j.reached && self.best_reached.as_ref().is_none_or(|(_, b)| j.propellant_kg > b.propellant_kg) {
            self.best_reached = Some((x.clone(), j.clone()));
        }
        if self.best.as_ref().is_none_or(|(_, b)| merit > b.merit) {
            self.best = Some((x, j));
        }
        merit
    }
}

/// Points of the coarse 1-D scan.
const SCAN_1D: usize = 33;
/// Grid of the gravity turn's scan: trigger × angle.
const SCAN_TURN: (usize, usize) = (7, 17);
/// Points of a pitch table's family scan.
const SCAN_FAMILY: usize = 25;
/// Golden-section steps at most.
const GOLDEN_STEPS: u32 = 60;
/// Scaled width at which the golden-section search stops.
const GOLDEN_WIDTH: f64 = 1e-7;

/// Golden-section search for a maximum of `f` on [a, b] (scaled); returns
/// the number of steps taken. `f` returns `None` when no more flights may
/// be flown, which ends the search.
fn golden(mut f: impl FnMut(f64) -> Option<f64>, mut a: f64, mut b: f64) -> u32 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (Some(mut fc), Some(mut fd)) = (f(c), f(d)) else { return 0 };
    let mut steps = 0;
    while steps < GOLDEN_STEPS && b - a > GOLDEN_WIDTH {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            let Some(v) = f(c) else { break };
            fc = v;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            let Some(v) = f(d) else { break };
            fd = v;
        }
        steps += 1;
    }
    steps
}

/// Nelder–Mead steps at most (each one to n + 1 flights).
const NM_STEPS: u32 = 400;
/// Simplex size (scaled) at which Nelder–Mead stops.
const NM_SIZE: f64 = 1e-6;

/// Nelder–Mead for a maximum of `f` from `start` with initial step `step`
/// per coordinate, points clamped to [0, 1]; returns the number of steps.
fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> f64, start: &[f64], step: f64, stop: &dyn Fn() -> bool) -> u32 {
    let n = start.len();
    let clamp = |p: Vec<f64>| -> Vec<f64> { p.into_iter().map(|x| x.clamp(0.0, 1.0)).collect() };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let s0 = start.to_vec();
    let f0 = f(&s0);
    simplex.push((s0, f0));
    for i in 0..n {
        let mut p = start.to_vec();
        // Step inward where the start sits on the upper bound.
        p[i] = if p[i] + step <= 1.0 { p[i] + step } else { p[i] - step };
        let p = clamp(p);
        let fp = f(&p);
        simplex.push((p, fp));
    }
    let mut steps = 0;
    // Order best first; ties keep their order (stable sort): deterministic.
    let order = |s: &mut Vec<(Vec<f64>, f64)>| s.sort_by(|a, b| b.1.total_cmp(&a.1));
    while steps < NM_STEPS && !stop() {
        order(&mut simplex);
        let size = simplex[1..]
            .iter()
            .map(|(p, _)| p.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        if size < NM_SIZE {
            break;
        }
        steps += 1;
        let worst = simplex[n].clone();
        let centroid: Vec<f64> =
            (0..n).map(|k| simplex[..n].iter().map(|(p, _)| p[k]).sum::<f64>() / n as f64).collect();
        let along =
            |t: f64| -> Vec<f64> { clamp(centroid.iter().zip(&worst.0).map(|(c, w)| c + t * (c - w)).collect()) };
        let xr = along(1.0);
        let fr = f(&xr);
        if fr > simplex[0].1 {
            let xe = along(2.0);
            let fe = f(&xe);
            simplex[n] = if fe > fr { (xe, fe) } else { (xr, fr) };
        } else if fr > simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr > worst.1 {
                let x = along(0.5);
                let fx = f(&x);
                (x, fx)
            } else {
                let x = along(-0.5);
                let fx = f(&x);
                (x, fx)
            };
            if fc > worst.1.max(fr) {
                simplex[n] = (xc, fc);
            } else {
                // Shrink towards the best.
                let best = simplex[0].0.clone();
                for item in simplex.iter_mut().skip(1) {
                    let p = clamp(best.iter().zip(&item.0).map(|(b, x)| b + 0.5 * (x - b)).collect());
                    let fp = f(&p);
                    *item = (p, fp);
                }
            }
        }
    }
    steps
}

/// Tune the open-loop atmospheric phase of `mission` for `vehicle` (see the
/// module docs). Every flight is flown with `options.solver` and telemetry
/// off; at most `options.max_flights` flights.
///
/// ```
/// use ascent_core::{file, studies::tune};
/// let z = file::load_str(file::ZMAP_TOML)?;
/// let t = tune::tune(&z.vehicle, &z.mission, &tune::TuneOptions::default())?;
/// assert!(t.reached && t.miss.apoapsis_m.abs() <= 1000.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tune(vehicle: &Vehicle, mission: &Mission, options: &TuneOptions) -> Result<Tuning, TuneError> {
    tune_by(vehicle, mission, options, flight::simulate_with)
}

/// [`tune`], each candidate flown by `fly`.
pub(crate) fn tune_by(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &TuneOptions,
    fly: Fly,
) -> Result<Tuning, TuneError> {
    vehicle.validate().map_err(FlightError::from)?;
    mission.validate().map_err(FlightError::from)?;
    options.validate().map_err(TuneError::Options)?;
    let mut solver = options.solver;
    let peak_interval_s = solver.sample_interval_s.unwrap_or(1.0);
    solver.sample_interval_s = None;
    let loaded: f64 = vehicle.stages.iter().map(|s| s.propellant_kg).sum();
    let space = space(vehicle, mission);
    let mut s = Search {
        vehicle,
        base: mission,
        judge: Judge { vehicle, options, weight_kg: (0.01 * loaded).max(1e-3) },
        space,
        solver,
        peak_interval_s,
        flown: 0,
        cap: options.max_flights,
        best: None,
        best_reached: None,
        last_error: None,
        step_limit: StepLimitRun::default(),
        step_limited: false,
        fly,
    };
    // Leave the refinement at least a third of the budget.
    let scan_cap = options.max_flights - options.max_flights / 3;
    let mut iterations = 0;
    // The file's own program is one candidate among the scan's (the search
    // does not start from it, but never answers worse than it).
    if let Some(u) = s.space.units_of(mission) {
        s.eval(&u);
    }
    match s.space.shape() {
        Shape::Line => {
            let n = SCAN_1D.min(scan_cap);
            let (lo, hi) = scan_1d(&mut s, n, &|w| vec![w]);
            iterations += golden(|u| s.try_eval(&[u]), lo, hi);
        }
        Shape::Plane => {
            let (nt, na) = SCAN_TURN;
            let (nt, na) = if nt * na <= scan_cap { (nt, na) } else { (2, (scan_cap / 2).max(2)) };
            let mut best = (f64::NEG_INFINITY, vec![0.5, 0.5]);
            for i in 0..nt {
                for k in 0..na {
                    let u = vec![i as f64 / (nt - 1) as f64, k as f64 / (na - 1) as f64];
                    let m = s.eval(&u);
                    if m > best.0 {
                        best = (m, u);
                    }
                }
            }
            let step = 1.0 / (na - 1) as f64;
            let cap = s.cap;
            let flown = std::cell::Cell::new(0usize);
            let stop = || flown.get() >= cap;
            let mut f = |u: &[f64]| {
                let m = s.eval(u);
                flown.set(s.flown);
                m
            };
            iterations += nelder_mead(&mut f, &best.1, step, &stop);
        }
        Shape::Table => {
            let n = SCAN_FAMILY.min(scan_cap);
            let sp = s.space.clone();
            let (lo, hi) = scan_1d(&mut s, n, &|w| sp.family_point(w));
            if sp.dims() == 1 && sp.axes.len() != 1 {
                // A long table: refine the family's scale.
                iterations += golden(|w| s.try_eval(&sp.family_point(w)), lo, hi);
            } else {
                let start = sp.family_point(0.5 * (lo + hi));
                let start =
                    s.best.as_ref().map_or(start, |(x, _)| x.iter().map(|p| (p / 90.0).clamp(0.0, 1.0)).collect());
                let cap = s.cap;
                let flown = std::cell::Cell::new(0usize);
                let stop = || flown.get() >= cap;
                let mut f = |u: &[f64]| {
                    let m = s.eval(u);
                    flown.set(s.flown);
                    m
                };
                iterations += nelder_mead(&mut f, &start, 0.05, &stop);
            }
        }
    }
    let flown = s.flown;
    if s.step_limited {
        let (max_steps, t_s) = s.step_limit.last.unwrap_or_default();
        return Err(TuneError::StepLimit { flights: flown, run: s.step_limit.run, max_steps, t_s });
    }
    let space = s.space.clone();
    let chosen = match (s.best_reached.take(), s.best.take()) {
        (Some(r), _) => r,
        (None, Some(b)) => b,
        (None, None) => {
            return Err(TuneError::NoFlight(s.last_error.unwrap_or(FlightError::TooManyEvents { t_s: 0.0, limit: 0 })))
        }
    };
    let (x, j) = chosen;
    let mission = space.mission(mission, &x);
    Ok(Tuning {
        parameters: space.parameters(&x),
        iterations,
        flights_flown: flown,
        miss: j.miss,
        reached: j.reached,
        propellant_left_kg: j.propellant_kg,
        tolerance_m: options.tolerance_m,
        shortfall: (!j.reached).then_some(j.shortfall),
        bounds: j.bounds,
        mission,
        flight: j.flight,
    })
}

/// Scan `n` points w = 0 … 1 through `point(w)`; the scaled bracket
/// [w_{k−1}, w_{k+1}] around the best (clamped at the ends).
fn scan_1d(s: &mut Search, n: usize, point: &dyn Fn(f64) -> Vec<f64>) -> (f64, f64) {
    let n = n.max(3);
    let mut best = (f64::NEG_INFINITY, 0usize);
    for k in 0..n {
        let w = k as f64 / (n - 1) as f64;
        let m = s.eval(&point(w));
        if m > best.0 {
            best = (m, k);
        }
    }
    let k = best.1;
    let h = 1.0 / (n - 1) as f64;
    ((k as f64 - 1.0).max(0.0) * h, ((k + 1) as f64 * h).min(1.0))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::file;
    use crate::mission::{Guidance, KickTrigger};

    #[test]
    fn apsides_dv_is_zero_on_target_and_a_hohmann_between_circles() {
        let mu = 3.5316e12;
        let r = 680_000.0;
        assert_eq!(apsides_dv(mu, r, r, r, r), 0.0);
        // Circle to circle: the Hohmann transfer (S2-3.13…3.15).
        let r2 = 700_000.0;
        let a = (r + r2) / 2.0;
        let hohmann = ((mu * (2.0 / r - 1.0 / a)).sqrt() - (mu / r).sqrt())
            + ((mu / r2).sqrt() - (mu * (2.0 / r2 - 1.0 / a)).sqrt());
        let dv = apsides_dv(mu, r, r, r2, r2);
        assert!((dv - hohmann).abs() < 1e-9 * hohmann, "{dv} vs {hohmann}");
    }

    #[test]
    fn payload_for_dv_buys_the_dv() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let v = &z.vehicle;
        let p = payload_for_dv(v, 100.0).unwrap();
        assert!(p > 0.0 && p < v.payload_kg);
        let gained = pad_dv(v, v.payload_kg - p) - pad_dv(v, v.payload_kg);
        assert!((gained - 100.0).abs() < 1e-3, "{gained}");
        assert_eq!(payload_for_dv(v, 0.0), Some(0.0));
        assert_eq!(payload_for_dv(v, 1e5), None);
    }

    #[test]
    fn a_run_of_flights_at_the_step_limit_stops_the_search() {
        let limit = |t_s| FlightError::Integrate(IntegrateError::TooManySteps { t_s, max_steps: 10_000_000 });
        let other = FlightError::TooManyEvents { t_s: 1.0, limit: 10 };
        let mut run = StepLimitRun::default();
        // A flight that flies, or fails otherwise, breaks the run.
        assert!(!run.note(Err(&limit(1.0))));
        assert!(!run.note(Err(&limit(2.0))));
        assert!(!run.note(Ok(())));
        assert!(!run.note(Err(&limit(3.0))));
        assert!(!run.note(Err(&other)));
        for k in 1..STEP_LIMIT_RUN {
            assert!(!run.note(Err(&limit(k as f64))));
        }
        assert!(run.note(Err(&limit(9.5))));
        assert_eq!(run.last, Some((10_000_000, 9.5)));
    }

    /// A stand-in for a flight whose solver stops at the step limit (as a
    /// flight of RK4 at 1 µs does after 10 s of flight and 10 M steps).
    pub(crate) fn at_the_step_limit(
        _: &Vehicle,
        _: &Mission,
        _: &Options,
        _: &mut dyn TelemetrySink,
    ) -> Result<Flight, FlightError> {
        Err(FlightError::Integrate(IntegrateError::TooManySteps { t_s: 10.0, max_steps: 10_000_000 }))
    }

    #[test]
    fn a_tune_whose_flights_hit_the_step_limit_stops_after_a_run_of_them() {
        // Issue 23: the tune flew its whole budget (600 flights, hours)
        // when every flight stopped at the step limit.
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        for guidance in [
            z.mission.guidance.clone(),
            Guidance::GravityTurn(crate::guidance::GravityTurn {
                trigger: KickTrigger::Speed(50.0),
                kick_angle_rad: 0.1,
            }),
        ] {
            let m = Mission { guidance, ..z.mission.clone() };
            let e = tune_by(&z.vehicle, &m, &TuneOptions::default(), at_the_step_limit).unwrap_err();
            assert_eq!(
                e,
                TuneError::StepLimit { flights: STEP_LIMIT_RUN, run: STEP_LIMIT_RUN, max_steps: 10_000_000, t_s: 10.0 }
            );
        }
    }

    #[test]
    fn golden_finds_the_maximum_of_a_parabola() {
        let mut n = 0;
        let steps = golden(
            |x| {
                n += 1;
                Some(-(x - 0.3) * (x - 0.3))
            },
            0.0,
            1.0,
        );
        assert!(steps > 10 && n as u32 == steps + 2);
        // A budget of 5 evaluations: 3 steps, then it stops.
        let mut left = 5;
        let steps = golden(
            |x| {
                (left > 0).then(|| {
                    left -= 1;
                    -x
                })
            },
            0.0,
            1.0,
        );
        assert_eq!(steps, 3);
    }

    #[test]
    fn nelder_mead_finds_the_maximum_of_a_bowl() {
        let mut best = (f64::NEG_INFINITY, vec![]);
        let mut f = |u: &[f64]| {
            let v = -(u[0] - 0.2).powi(2) - 3.0 * (u[1] - 0.7).powi(2);
            if v > best.0 {
                best = (v, u.to_vec());
            }
            v
        };
        nelder_mead(&mut f, &[0.9, 0.1], 0.1, &|| false);
        assert!((best.1[0] - 0.2).abs() < 1e-4 && (best.1[1] - 0.7).abs() < 1e-4, "{:?}", best.1);
    }
}
