//! The largest payload by flight: a search over the payload mass that
//! flies the best ascent it can find at every step — by default the optimal
//! ascent ([`optimize::optimize`], [`PayloadMethod::Optimal`]), or the
//! tuned program of the file's family ([`tune::tune`], [`PayloadMethod::Tune`])
//! — and keeps the largest payload whose flight still reaches the target
//! orbit. Each optimisation after the first starts from the last reached
//! one's optimum ([`optimize::optimize_from`]). Below, "tune" stands for
//! either probe.
//!
//! # The search
//!
//! With the optimal ascent the payload is first found as one program
//! ([`optimize::max_payload`]: the payload a variable beside the ascent's
//! controls, the objective the payload), from the start below; its answer
//! is the first probe, and the bracket steps up from it by the resolution.
//! One missed probe there closes the search: some ten optimisations become
//! two. The probe above can still reach (the program meets the orbit to
//! its own tolerance, the probes are judged within the tune's, worth a few
//! kilograms), and then the search goes on as below; it starts from the
//! start below when the program does not reach the target.
//!
//! 1. **Start**: the larger of the budget's textbook estimate of the
//!    largest payload ([`budget::budget`]'s `max_payload`) and the vehicle's
//!    own payload (a real vehicle's file carries its published payload),
//!    else 1 % of the empty vehicle's mass.
//! 2. **Bracket**: from the start, step up while the tune reaches the target
//!    and down while it does not, each step twice the one before
//!    (geometric), the first step guided by the probe's margin (below), until
//!    one payload reaches and a larger one does not. Stepping down ends at
//!    zero: when even the empty vehicle does not reach the target, the
//!    answer is a payload of 0, not reached, with the empty vehicle's
//!    [`Shortfall`].
//! 3. **Refine**: regula falsi on the probes' margins (a payload mass, kg:
//!    for a reached tune the payload that its Δv to spare would carry, ≥ 0;
//!    for a failed one minus the shortfall's payload, < 0; unknown when the
//!    failed tune's propellant could have corrected its miss), the estimate
//!    kept at least 5 % of the bracket (and half a resolution) from its ends,
//!    and a bisection whenever the same end moved twice in a row (the
//!    Illinois idea, by halving instead of weighting), and a bisection when
//!    either margin is unknown. It stops when the
//!    bracket is no wider than the resolution
//!    `max(resolution_kg, relative_resolution × lower end)` — by default
//!    1 kg or 0.1 %, whichever is larger.
//!
//! 4. **Re-probe**: when the answer's flight leaves more propellant than
//!    the resolution would carry, the edge above it may be false (an
//!    optimisation can end short of its optimum: out of iterations, or in
//!    another valley). The payload that propellant would carry, less a
//!    fifth, is flown from the answer's own ascent; when it reaches, the
//!    search brackets and refines again from there (at most three rounds).
//!    When the one-program capacity ends near the orbit but not in it, the
//!    search starts at its payload, from its ascent, instead of at the
//!    start (1.).
//!
//! Every probe is one tune (at most [`tune::TuneOptions::max_flights`]
//! flights); the search flies at most [`PayloadOptions::max_tunes`] tunes
//! and, when that is not enough, reports the bracket it has
//! ([`PayloadSearch::converged`] false). Nothing is random: the same input
//! gives the same probes and the same answer, bit for bit.
//!
//! The margin's Δv to spare is the ideal vacuum Δv of the propellant left
//! in the stages still attached (Tsiolkovsky along the staging walk, S2-1.9),
//! and the payload for a Δv is the payload whose addition removes that much
//! of the vehicle's ideal Δv from the pad (docs/equations.md, "Payload
//! search: the margin as a payload"). The guide only chooses where to fly
//! next; the answer is decided by the flights.
//!
//! What "reaches" means — apsides within the tune's tolerance, the target
//! inclination once the mission has one, the rejection bounds — is the
//! tune's ([`Tuning::reached`]): when the closed-loop guidance lands, this
//! search follows it unchanged.
//!
//! **Units:** SI, masses in kg.

use crate::estimate::budget::{self, BudgetOptions};
use crate::flight::{DeltaVBudget, FlightError};
use crate::mission::{Mission, MissionError, Problem};
use crate::studies::optimize::{self, OptimizeError, OptimizeOptions, WarmStart};
use crate::studies::tune::{self, Shortfall, TuneError, TuneOptions, Tuning};
use crate::vehicle::Vehicle;
use serde::Serialize;
use thiserror::Error;

mod bracket;
mod margin;

use bracket::{bracket, bracket_up, refine, reprobe};
use margin::{compare, with_payload};
pub use margin::{dv_to_spare_m_s, payload_for_dv_spare};

/// What flies each payload of the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PayloadMethod {
    /// The optimal ascent (`optimize`): the same answer whatever program
    /// the file names.
    #[default]
    Optimal,
    /// The file's program family tuned, with its upper-stage mode (`tune`).
    Tune,
}

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PayloadOptions {
    /// What flies each payload.
    pub method: PayloadMethod,
    /// The optimiser's settings ([`PayloadMethod::Optimal`]); by default
    /// [`OptimizeOptions::default`] with [`PROBE_ITERATIONS`] SQP iterations
    /// a probe.
    #[serde(skip)]
    pub optimize: OptimizeOptions,
    /// Absolute resolution: the search stops once the bracket is no wider
    /// than the larger of this and [`PayloadOptions::relative_resolution`] ×
    /// its lower end, kg.
    pub resolution_kg: f64,
    /// Relative resolution (0.001 = 0.1 %), see [`PayloadOptions::resolution_kg`].
    pub relative_resolution: f64,
    /// Most tunes the search flies (bracket and refinement).
    pub max_tunes: usize,
    /// The settings of every tune.
    pub tune: TuneOptions,
    /// The settings of the budget whose estimate is compared.
    pub budget: BudgetOptions,
}

/// SQP iterations of each of the search's optimisations: fewer than
/// `ascent optimize`'s 100, as the search flies some of them and re-probes
/// an edge an optimisation ended short of (module docs, "Re-probe").
pub const PROBE_ITERATIONS: usize = 60;

fn probe_settings() -> OptimizeOptions {
    let mut o = OptimizeOptions::default();
    o.sqp.max_iterations = PROBE_ITERATIONS;
    o
}

impl Default for PayloadOptions {
    fn default() -> Self {
        PayloadOptions {
            method: PayloadMethod::Optimal,
            optimize: probe_settings(),
            resolution_kg: 1.0,
            relative_resolution: 1e-3,
            max_tunes: 40,
            tune: TuneOptions::default(),
            budget: BudgetOptions::default(),
        }
    }
}

/// Largest number of tunes accepted (a bound on a search's time).
pub const MAX_TUNES: usize = 1000;

impl PayloadOptions {
    /// Check the options (and the tune's, [`TuneOptions::validate`]).
    pub fn validate(&self) -> Result<(), MissionError> {
        let rule = |field: &'static str, value: f64, reason: &str| MissionError::OutOfRange {
            field,
            value,
            problem: Problem::Rule(reason.into()),
        };
        if !(self.resolution_kg.is_finite() && self.resolution_kg >= 0.0) {
            return Err(rule("resolution", self.resolution_kg, "must be a finite mass >= 0"));
        }
        if !(self.relative_resolution.is_finite() && (0.0..0.5).contains(&self.relative_resolution)) {
            return Err(rule("relative_resolution", self.relative_resolution, "must be within 0 <= r < 0.5"));
        }
        if self.resolution_kg == 0.0 && self.relative_resolution == 0.0 {
            return Err(rule("resolution", 0.0, "must be positive (or the relative resolution must be)"));
        }
        if !(2..=MAX_TUNES).contains(&self.max_tunes) {
            return Err(rule("max_tunes", self.max_tunes as f64, &format!("must be within 2..={MAX_TUNES}")));
        }
        self.tune.validate()
    }

    /// The bracket width at which the search stops, with lower end `lo_kg`.
    pub fn width_kg(&self, lo_kg: f64) -> f64 {
        self.resolution_kg.max(self.relative_resolution * lo_kg.max(0.0))
    }
}

/// What the found payload leaves at the end of its tuned flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Margin {
    /// Propellant left in the stages still attached, kg.
    pub propellant_left_kg: f64,
    /// The ideal vacuum Δv of that propellant (S2-1.9 along the staging walk), m/s.
    pub dv_to_spare_m_s: f64,
    /// The payload that Δv would carry besides ([`payload_for_dv_spare`]), kg.
    pub payload_equivalent_kg: f64,
}

/// The budget's estimate beside the flown answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// The budget's largest payload, kg; `None` when it has none (or failed).
    pub payload_kg: Option<f64>,
    /// Flown − estimate, kg.
    pub difference_kg: Option<f64>,
    /// (Flown − estimate) / estimate, %.
    pub difference_pct: Option<f64>,
    /// The budget's required V_ch with the flown payload, m/s.
    pub required_v_ch_m_s: Option<f64>,
    /// The budget's effective available Δv with the flown payload, m/s.
    pub available_dv_m_s: Option<f64>,
    /// The budget's margin with the flown payload (available − required), m/s.
    pub margin_m_s: Option<f64>,
    /// Whether the budget included a drag loss (Q_a, S2-4.27).
    pub drag_included: bool,
    /// The budget's drag loss estimate, m/s (0 when not included).
    pub drag_loss_m_s: f64,
    /// The budget's ballistic efficiency η_b with the flown payload (S2-4.15).
    pub eta_b: Option<f64>,
    /// Why there is no estimate (the budget's note or error); `None` when
    /// there is one. The binary words it.
    pub note: Option<EstimateNote>,
}

/// Why the budget gives no largest payload.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EstimateNote {
    /// The budget ran and found none (its own note).
    Budget(#[serde(skip)] budget::PayloadNote),
    /// The budget could not be computed (its error, worded by its `Display`).
    Failed(#[serde(serialize_with = "display")] crate::estimate::EstimateError),
}

/// An error serialised as its message.
fn display<S: serde::Serializer>(e: &crate::estimate::EstimateError, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(e)
}

/// One tune of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// The payload flown, kg.
    pub payload_kg: f64,
    /// The tune reached the target.
    pub reached: bool,
    /// The guide: + the payload the Δv to spare would carry, − the
    /// shortfall's payload, kg; `None` when unknown.
    pub margin_kg: Option<f64>,
    /// Flights this tune flew (for a tune none of whose candidates could
    /// be flown, which reports no count, its cap
    /// [`TuneOptions::max_flights`]).
    pub flights: usize,
}

/// The result of a payload search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadSearch {
    /// What flew each payload.
    pub method: PayloadMethod,
    /// Some payload ≥ 0 reaches the target (false: even the empty vehicle does not).
    pub reached: bool,
    /// The largest payload whose tuned flight reached the target, kg (0 when none).
    pub payload_kg: f64,
    /// The smallest payload found not to reach it, kg (`None` when unreachable empty).
    pub failed_kg: Option<f64>,
    /// The resolution the search stopped at ([`PayloadOptions::width_kg`]), kg.
    pub resolution_kg: f64,
    /// The bracket is within the resolution (false: [`PayloadOptions::max_tunes`] ran out).
    pub converged: bool,
    /// Every probe agrees with the answer: none above it reached, none at
    /// or below it failed. False when the tune's success is not monotone
    /// in the payload (an open-loop program can hit the target with one
    /// payload and miss it with a lighter one): the answer is then the edge
    /// the search found, nearest the start.
    pub monotone: bool,
    /// What the payload's tuned flight leaves (zeros when not reached).
    pub margin: Margin,
    /// The tuned flight's Δv and losses (the empty vehicle's best flight when not reached).
    pub delta_v: DeltaVBudget,
    /// `None` when reached; else how far short the empty vehicle's best tune is.
    pub shortfall: Option<Shortfall>,
    /// Tunes flown.
    pub tunes: usize,
    /// Flights flown, all tunes.
    pub flights_flown: usize,
    /// The budget's estimate and the difference.
    pub estimate: Estimate,
    /// Every tune in the order flown.
    pub probes: Vec<Probe>,
    /// The tune of the answer (the empty vehicle's when not reached).
    pub tuning: Tuning,
}

/// Why a payload search could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PayloadError {
    /// A search option out of range.
    #[error(transparent)]
    Options(MissionError),
    /// A tune could not be carried out.
    #[error(transparent)]
    Tune(#[from] TuneError),
    /// The optimal ascent cannot fly this mission (kept for code that
    /// matches it: since 2026-12-25 a parking orbit is flown).
    #[error(transparent)]
    Optimal(OptimizeError),
}

impl From<OptimizeError> for PayloadError {
    fn from(e: OptimizeError) -> Self {
        match e {
            OptimizeError::Tune(t) => PayloadError::Tune(t),
            OptimizeError::Flight(f) => PayloadError::Tune(TuneError::Flight(f)),
            e @ OptimizeError::ParkingOrbit => PayloadError::Optimal(e),
            // Neither comes from an input the search checked; as a flight that failed.
            OptimizeError::LastStageNotLit | OptimizeError::NoElements => {
                PayloadError::Tune(TuneError::NoFlight(FlightError::TooManyEvents { t_s: 0.0, limit: 0 }))
            }
        }
    }
}

/// One probe's tune and guide.
struct Tuned {
    probe: Probe,
    tuning: Option<Tuning>,
}

/// The search's state.
struct Search<'a> {
    vehicle: &'a Vehicle,
    mission: &'a Mission,
    options: &'a PayloadOptions,
    probes: Vec<Probe>,
    flights: usize,
    /// How the tunes fly a candidate ([`crate::flight::simulate_with`]).
    fly: tune::Fly,
    /// The last reached optimum, where the next optimisation starts.
    warm: Option<WarmStart>,
    /// Told the probes made after each ([`payload_observed`]).
    observe: &'a mut dyn FnMut(usize),
}

impl Search<'_> {
    fn exhausted(&self) -> bool {
        self.probes.len() >= self.options.max_tunes
    }

    /// Tune with payload `p`. A tune none of whose candidates could be
    /// flown counts as not reached, with no guide.
    fn probe(&mut self, p: f64) -> Result<Tuned, PayloadError> {
        if self.options.method == PayloadMethod::Optimal {
            return self.probe_optimal(p);
        }
        let v = with_payload(self.vehicle, p);
        // A tune stopped at the step limit (`TuneError::StepLimit`) stops
        // the search: every other payload's flights would stop there too.
        let (probe, tuning) = match tune::tune_by(&v, self.mission, &self.options.tune, self.fly) {
            Ok(t) => {
                let margin = if t.reached {
                    Some(payload_for_dv_spare(&v, dv_to_spare_m_s(&v, &t.flight)))
                } else {
                    // A miss the propellant left could correct (Δv short 0)
                    // says nothing about the distance to the edge.
                    t.shortfall.filter(|s| s.dv_m_s > 0.0).and_then(|s| s.payload_kg).map(|x| -x)
                };
                self.flights += t.flights_flown;
                (Probe { payload_kg: p, reached: t.reached, margin_kg: margin, flights: t.flights_flown }, Some(t))
            }
            Err(TuneError::NoFlight(_)) if p > 0.0 => {
                self.flights += self.options.tune.max_flights;
                (Probe { payload_kg: p, reached: false, margin_kg: None, flights: self.options.tune.max_flights }, None)
            }
            Err(e) => return Err(e.into()),
        };
        self.probes.push(probe);
        (self.observe)(self.probes.len());
        Ok(Tuned { probe, tuning })
    }

    /// The optimal ascent with payload `p`, judged as a tune's flight is
    /// (apsides within the tune's tolerance, the plane, the bounds). An
    /// optimisation whose flights all fail counts as not reached, with no
    /// guide (a heavy payload can fall back before any orbit).
    fn probe_optimal(&mut self, p: f64) -> Result<Tuned, PayloadError> {
        let v = with_payload(self.vehicle, p);
        let settings = &self.options.optimize;
        let mut result = optimize::optimize_from(&v, self.mission, settings, self.warm.as_ref());
        if self.warm.is_some() && !result.as_ref().is_ok_and(|o| o.reached) {
            // A warm start that fails may only have started in the wrong
            // valley: the payload is judged by a start of its own too.
            if let Ok(o) = &result {
                self.flights += o.sqp.evaluations + o.tune_flights + 1;
            }
            result = optimize::optimize_from(&v, self.mission, settings, None);
        }
        let (probe, tuning) = match result {
            Ok(o) => {
                // The optimum's own flight is flown once more, with telemetry.
                let flights = o.sqp.evaluations + o.tune_flights + 1;
                self.flights += flights;
                let iterations = u32::try_from(o.sqp.iterations).unwrap_or(u32::MAX);
                let t = tune::judged(&v, &o.mission, &self.options.tune, o.flight, flights, iterations)
                    .map_err(|e| PayloadError::Tune(TuneError::Flight(e)))?;
                let reached = t.reached;
                let margin = if reached {
                    self.warm = Some(o.warm);
                    Some(payload_for_dv_spare(&v, dv_to_spare_m_s(&v, &t.flight)))
                } else {
                    t.shortfall.filter(|s| s.dv_m_s > 0.0).and_then(|s| s.payload_kg).map(|x| -x)
                };
                (Probe { payload_kg: p, reached, margin_kg: margin, flights }, Some(t))
            }
            // Bad input, or flights at the step limit: every payload would fail alike.
            Err(
                e @ (OptimizeError::Flight(FlightError::Mission(_) | FlightError::Vehicle(_))
                | OptimizeError::ParkingOrbit
                | OptimizeError::Tune(TuneError::StepLimit { .. })),
            ) => return Err(e.into()),
            Err(_) if p > 0.0 => {
                self.flights += self.options.tune.max_flights;
                (Probe { payload_kg: p, reached: false, margin_kg: None, flights: self.options.tune.max_flights }, None)
            }
            Err(e) => return Err(e.into()),
        };
        self.probes.push(probe);
        (self.observe)(self.probes.len());
        Ok(Tuned { probe, tuning })
    }
}

impl Search<'_> {
    /// The largest payload as one program ([`optimize::max_payload`]) from
    /// `start`, judged as a probe. When it did not reach the target (out of
    /// iterations a little short of the orbit, say) its flights are counted,
    /// its ascent is where the next optimisation starts, and its payload is
    /// where the search starts.
    fn probe_capacity(&mut self, start: f64) -> Result<Capacity, PayloadError> {
        // A parking orbit: the program has no transfer burn; the search's
        // probes (each an optimal ascent and its transfer) answer alone.
        if self.mission.targeting.parking.is_some() {
            return Ok(Capacity::None);
        }
        let c = match optimize::max_payload(self.vehicle, self.mission, &self.options.optimize, start) {
            Ok(c) => c,
            Err(
                e @ (OptimizeError::Flight(FlightError::Mission(_) | FlightError::Vehicle(_))
                | OptimizeError::ParkingOrbit
                | OptimizeError::Tune(TuneError::StepLimit { .. })),
            ) => return Err(e.into()),
            Err(_) => return Ok(Capacity::None),
        };
        let (p, o) = (c.payload_kg, c.optimum);
        let flights = o.sqp.evaluations + o.tune_flights + 1;
        self.flights += flights;
        // Its ascent flew this payload into (or near) the orbit.
        let near = || if p.is_finite() && p > 0.0 { Capacity::Near(p) } else { Capacity::None };
        if !o.reached {
            self.warm = Some(o.warm);
            return Ok(near());
        }
        let v = with_payload(self.vehicle, p);
        let iterations = u32::try_from(o.sqp.iterations).unwrap_or(u32::MAX);
        let t = tune::judged(&v, &o.mission, &self.options.tune, o.flight, flights, iterations)
            .map_err(|e| PayloadError::Tune(TuneError::Flight(e)))?;
        self.warm = Some(o.warm);
        if !t.reached {
            return Ok(near());
        }
        let margin = Some(payload_for_dv_spare(&v, dv_to_spare_m_s(&v, &t.flight)));
        let probe = Probe { payload_kg: p, reached: true, margin_kg: margin, flights };
        self.probes.push(probe);
        (self.observe)(self.probes.len());
        Ok(Capacity::Reached(p, Box::new(Tuned { probe, tuning: Some(t) })))
    }
}

/// What the one-program capacity gave the search.
enum Capacity {
    /// Its payload reached the target: the first probe.
    Reached(f64, Box<Tuned>),
    /// It ended near the orbit with this payload: the search starts there,
    /// from its ascent.
    Near(f64),
    /// Nothing to start from.
    None,
}

/// The largest payload whose tuned ascent reaches the target of `mission`
/// (see the module docs). `vehicle.payload_kg` is only a starting point when
/// the budget has no estimate.
///
/// ```no_run
/// use ascent_core::payload;
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let p = payload::payload(&z.vehicle, &z.mission, &payload::PayloadOptions::default())?;
/// assert!(p.reached && p.payload_kg > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn payload(vehicle: &Vehicle, mission: &Mission, options: &PayloadOptions) -> Result<PayloadSearch, PayloadError> {
    payload_observed(vehicle, mission, options, &mut |_| {})
}

/// [`payload`], calling `observe` with the number of probes (tunes or
/// optimisations) made after each (at most `options.max_tunes`): a
/// caller's progress report. The search is the same, probe for probe.
///
/// ```no_run
/// use ascent_core::payload;
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let mut probes = 0;
/// let p = payload::payload_observed(&z.vehicle, &z.mission, &payload::PayloadOptions::default(), &mut |n| probes = n)?;
/// assert_eq!(probes, p.probes.len());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn payload_observed(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &PayloadOptions,
    observe: &mut dyn FnMut(usize),
) -> Result<PayloadSearch, PayloadError> {
    payload_by(vehicle, mission, options, crate::flight::simulate_with, observe)
}

/// A payload that reached the target: its mass, its margin (kg, the guide
/// to the edge) and its tune.
type Reached = (f64, Option<f64>, Tuning);
/// A payload that did not: its mass and its margin (negative: short).
type Missed = (f64, Option<f64>);

/// What the bracketing found: the heaviest payload reached (with its tune)
/// and the lightest missed; when even the empty vehicle misses, or the tunes
/// run out first, the best failed tune.
struct Bracketed {
    lo: Option<Reached>,
    hi: Option<Missed>,
    empty_fail: Option<Tuning>,
}

/// [`payload`], every tune's candidates flown by `fly`.
fn payload_by(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &PayloadOptions,
    fly: tune::Fly,
    observe: &mut dyn FnMut(usize),
) -> Result<PayloadSearch, PayloadError> {
    options.validate().map_err(PayloadError::Options)?;
    vehicle.validate().map_err(|e| PayloadError::Tune(TuneError::Flight(FlightError::from(e))))?;
    mission.validate().map_err(|e| PayloadError::Tune(TuneError::Flight(FlightError::from(e))))?;
    let estimated = budget::budget(vehicle, mission, &options.budget);
    let estimate_kg = match &estimated {
        Ok(b) => b.max_payload.payload_kg.filter(|p| p.is_finite() && *p >= 0.0),
        Err(_) => None,
    };
    let empty_kg = vehicle.lift_off_mass() - vehicle.payload_kg;
    let start = [estimate_kg.unwrap_or(0.0).max(vehicle.payload_kg), 0.01 * empty_kg]
        .into_iter()
        .find(|p| p.is_finite() && *p > 0.0)
        .unwrap_or(1.0);
    let mut s = Search { vehicle, mission, options, probes: Vec::new(), flights: 0, fly, warm: None, observe };
    // The optimal ascent finds the payload as one program first; the
    // search then only checks its edge (a probe a resolution above).
    let capacity = match options.method {
        PayloadMethod::Optimal => s.probe_capacity(start)?,
        PayloadMethod::Tune => Capacity::None,
    };
    let Bracketed { lo, hi, empty_fail } = match capacity {
        Capacity::Reached(p, first) => {
            // Just inside the resolution: one missed probe closes the bracket.
            let step = s.options.width_kg(p) * (1.0 - 1e-9);
            bracket_up(&mut s, p, *first, step)?
        }
        Capacity::Near(p) => bracket(&mut s, p)?,
        Capacity::None => bracket(&mut s, start)?,
    };
    let (lo, hi) = refine(&mut s, lo, hi)?;
    let (lo, hi) = reprobe(&mut s, lo, hi)?;
    conclude(s, (lo, hi, empty_fail), estimate_kg, &estimated)
}

/// The search's answer from its final bracket.
fn conclude(
    s: Search,
    (lo, hi, empty_fail): (Option<Reached>, Option<Missed>, Option<Tuning>),
    estimate_kg: Option<f64>,
    estimated: &Result<budget::Budget, crate::estimate::EstimateError>,
) -> Result<PayloadSearch, PayloadError> {
    let (vehicle, mission, options) = (s.vehicle, s.mission, s.options);
    let tunes = s.probes.len();
    let flights_flown = s.flights;
    let probes = s.probes;
    let (reached, payload_kg, tuning) = match (lo, empty_fail) {
        (Some((p, _, t)), _) => (true, p, t),
        (None, Some(t)) => (false, 0.0, t),
        (None, None) => {
            // Every probe was unflyable (no tune result at all).
            return Err(PayloadError::Tune(TuneError::NoFlight(FlightError::TooManyEvents { t_s: 0.0, limit: 0 })));
        }
    };
    let failed_kg = if reached { hi.map(|(p, _)| p) } else { None };
    let resolution_kg = options.width_kg(payload_kg);
    let converged = !reached || failed_kg.is_some_and(|f| f - payload_kg <= resolution_kg);
    let monotone = probes.iter().all(|x| {
        if x.reached {
            failed_kg.is_none_or(|f| x.payload_kg < f)
        } else {
            !reached || x.payload_kg > payload_kg
        }
    });
    let flown = with_payload(vehicle, payload_kg);
    let margin = if reached {
        let dv = dv_to_spare_m_s(&flown, &tuning.flight);
        Margin {
            propellant_left_kg: tuning.propellant_left_kg,
            dv_to_spare_m_s: dv,
            payload_equivalent_kg: payload_for_dv_spare(&flown, dv),
        }
    } else {
        Margin { propellant_left_kg: 0.0, dv_to_spare_m_s: 0.0, payload_equivalent_kg: 0.0 }
    };
    let estimate = compare(&flown, mission, options, estimate_kg, estimated, payload_kg);
    Ok(PayloadSearch {
        method: options.method,
        reached,
        payload_kg,
        failed_kg,
        resolution_kg,
        converged,
        monotone,
        margin,
        delta_v: tuning.flight.delta_v,
        shortfall: tuning.shortfall,
        tunes,
        flights_flown,
        estimate,
        probes,
        tuning,
    })
}

#[cfg(test)]
mod tests {
    use super::margin::pad_dv;
    use super::*;
    use crate::file;

    #[test]
    fn payload_for_dv_spare_takes_the_dv_off() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let v = &z.vehicle;
        let x = payload_for_dv_spare(v, 50.0);
        assert!(x > 0.0);
        let lost = pad_dv(v) - pad_dv(&with_payload(v, v.payload_kg + x));
        assert!((lost - 50.0).abs() < 1e-6, "{lost}");
        assert_eq!(payload_for_dv_spare(v, 0.0), 0.0);
        assert_eq!(payload_for_dv_spare(v, f64::NAN), 0.0);
    }

    #[test]
    fn options_are_checked() {
        let ok = PayloadOptions::default();
        assert!(ok.validate().is_ok());
        assert_eq!(ok.width_kg(500.0), 1.0);
        assert_eq!(ok.width_kg(5000.0), 5.0);
        for bad in [
            PayloadOptions { resolution_kg: -1.0, ..ok },
            PayloadOptions { resolution_kg: f64::NAN, ..ok },
            PayloadOptions { resolution_kg: 0.0, relative_resolution: 0.0, ..ok },
            PayloadOptions { relative_resolution: 0.6, ..ok },
            PayloadOptions { max_tunes: 1, ..ok },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn a_search_whose_flights_hit_the_step_limit_stops_at_its_first_tune() {
        // Issue 23: with every flight at the step limit, the search flew
        // all its tunes' budgets (about 13 hours at --step 0.0001s).
        // The tuned method's probes fly through `fly` (the optimal method's
        // optimisations fly the real flight).
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let options = PayloadOptions { method: PayloadMethod::Tune, ..PayloadOptions::default() };
        let e = payload_by(&z.vehicle, &z.mission, &options, tune::tests::at_the_step_limit, &mut |_| {}).unwrap_err();
        assert!(matches!(e, PayloadError::Tune(TuneError::StepLimit { flights: tune::STEP_LIMIT_RUN, .. })), "{e:?}");
    }
}
