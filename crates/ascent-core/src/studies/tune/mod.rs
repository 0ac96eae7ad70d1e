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

mod judge;
mod minimise;
mod space;
mod types;

use crate::flight::{self, Discard, Flight, FlightError, TelemetrySink};
use crate::mission::{Mission, Options};
use crate::vehicle::Vehicle;
use judge::*;
pub use judge::{apsides_dv, payload_for_dv, peak_acceleration_g, propellant_left_kg, INCLINATION_TOLERANCE_DEG};
use minimise::*;
use space::*;
pub use types::*;

/// How the search flies a candidate.
pub(crate) type Fly = fn(&Vehicle, &Mission, &Options, &mut dyn TelemetrySink) -> Result<Flight, FlightError>;

/// What flies a candidate, shared by the threads of a scan.
struct Flier<'a> {
    vehicle: &'a Vehicle,
    solver: Options,
    peak_interval_s: f64,
    /// Judge the peak sensed acceleration (samples made).
    peak: bool,
    fly: Fly,
}

impl Flier<'_> {
    /// The flight of mission `m`, and its peak sensed acceleration (g0; 0
    /// when not judged).
    fn fly(&self, m: &Mission) -> (Result<Flight, FlightError>, f64) {
        if self.peak {
            // The flight records no samples at all with telemetry off; the
            // peak comes at an event (a burnout, a limit engaging), and events
            // are sampled whenever samples are recorded.
            let mut sink = PeakAcceleration::default();
            let sampled = Options { sample_interval_s: Some(self.peak_interval_s), ..self.solver };
            let r = (self.fly)(self.vehicle, m, &sampled, &mut sink);
            (r, sink.peak_g)
        } else {
            ((self.fly)(self.vehicle, m, &self.solver, &mut Discard), 0.0)
        }
    }
}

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
    /// Told the flights flown after each flight ([`tune_observed`]).
    observe: &'a mut dyn FnMut(usize),
    /// Threads for the scans' flights ([`TuneOptions::threads`]).
    threads: usize,
}

impl Search<'_> {
    fn exhausted(&self) -> bool {
        self.flown >= self.cap
    }

    /// [`Search::eval`], `None` once the flight budget is spent.
    fn try_eval(&mut self, u: &[f64]) -> Option<f64> {
        (!self.exhausted()).then(|| self.eval(u))
    }

    /// How a candidate is flown: the part of a search that shares nothing
    /// between candidates (the scans fly it on worker threads).
    fn flier(&self) -> Flier<'_> {
        Flier {
            vehicle: self.vehicle,
            solver: self.solver,
            peak_interval_s: self.peak_interval_s,
            peak: self.judge.options.reject_acceleration_g.is_some(),
            fly: self.fly,
        }
    }

    /// Fly the candidate at scaled point `u`; its merit (−∞ when it could
    /// not be flown or the budget is spent).
    fn eval(&mut self, u: &[f64]) -> f64 {
        if self.exhausted() {
            return f64::NEG_INFINITY;
        }
        let x = self.space.values(u);
        let m = self.space.mission(self.base, &x);
        let flown = self.flier().fly(&m);
        self.record(x, m, flown)
    }

    /// [`Search::eval`] of every point of `us`, in order, the flights flown
    /// on `threads` threads: the same merits, bests and flight count as
    /// evaluating them one by one (the points the budget leaves unflown in
    /// turn are flown and dropped).
    fn eval_all(&mut self, us: &[Vec<f64>]) -> Vec<f64> {
        if self.threads <= 1 || us.len() < 2 {
            return us.iter().map(|u| self.eval(u)).collect();
        }
        let room = self.cap.saturating_sub(self.flown).min(us.len());
        let candidates: Vec<(Vec<f64>, Mission)> = us[..room]
            .iter()
            .map(|u| {
                let x = self.space.values(u);
                let m = self.space.mission(self.base, &x);
                (x, m)
            })
            .collect();
        let flier = self.flier();
        let flown = crate::studies::parallel::map(&candidates, self.threads, |(_, m)| flier.fly(m));
        let mut merits = Vec::with_capacity(us.len());
        for ((x, m), f) in candidates.into_iter().zip(flown) {
            merits.push(if self.exhausted() { f64::NEG_INFINITY } else { self.record(x, m, f) });
        }
        merits.resize(us.len(), f64::NEG_INFINITY);
        merits
    }

    /// Count and judge a candidate's flight (values `x`, mission `m`); its merit.
    fn record(&mut self, x: Vec<f64>, m: Mission, (result, peak): (Result<Flight, FlightError>, f64)) -> f64 {
        self.flown += 1;
        (self.observe)(self.flown);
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

/// Tune the open-loop atmospheric phase of `mission` for `vehicle` (see the
/// module docs). Every flight is flown with `options.solver` and telemetry
/// off; at most `options.max_flights` flights.
///
/// ```
/// use ascent_core::tune;
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let t = tune::tune(&z.vehicle, &z.mission, &tune::TuneOptions::default())?;
/// assert!(t.reached && t.miss.apoapsis_m.abs() <= 1000.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tune(vehicle: &Vehicle, mission: &Mission, options: &TuneOptions) -> Result<Tuning, TuneError> {
    tune_by(vehicle, mission, options, flight::simulate_with)
}

/// [`tune`], calling `observe` with the number of flights flown after each
/// flight (at most `options.max_flights`): a caller's progress report. The
/// search is the same, flight for flight.
///
/// ```
/// use ascent_core::tune;
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let mut seen = 0;
/// let t = tune::tune_observed(&z.vehicle, &z.mission, &tune::TuneOptions::default(), &mut |n| seen = n)?;
/// assert_eq!(seen, t.flights_flown);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tune_observed(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &TuneOptions,
    observe: &mut dyn FnMut(usize),
) -> Result<Tuning, TuneError> {
    tune_by_observed(vehicle, mission, options, flight::simulate_with, observe)
}

/// [`tune`], each candidate flown by `fly`.
pub(crate) fn tune_by(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &TuneOptions,
    fly: Fly,
) -> Result<Tuning, TuneError> {
    tune_by_observed(vehicle, mission, options, fly, &mut |_| {})
}

/// [`tune_by`], telling `observe` the flights flown after each.
fn tune_by_observed(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &TuneOptions,
    fly: Fly,
    observe: &mut dyn FnMut(usize),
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
        observe,
        threads: options.threads,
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
        Shape::Plane => iterations += search_plane(&mut s, scan_cap),
        Shape::Table => iterations += search_table(&mut s, scan_cap),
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
    Ok(tuning_of(j, space.parameters(&x), iterations, flown, options, mission))
}

/// The answer from the judged flight of `mission`.
fn tuning_of(
    j: Judged,
    parameters: Vec<TunedParameter>,
    iterations: u32,
    flights_flown: usize,
    options: &TuneOptions,
    mission: Mission,
) -> Tuning {
    Tuning {
        parameters,
        iterations,
        flights_flown,
        miss: j.miss,
        reached: j.reached,
        propellant_left_kg: j.propellant_kg,
        tolerance_m: options.tolerance_m,
        shortfall: (!j.reached).then_some(j.shortfall),
        bounds: j.bounds,
        mission,
        flight: j.flight,
    }
}

/// The tune's judgement of a flight chosen elsewhere (the optimal
/// ascent's, for `payload`'s optimal method): its miss, bounds and
/// shortfall as a [`Tuning`] of `flown`, whose law's numbers are its
/// parameters (bounded as the optimiser bounds a pitch knot, −30° to 90°).
pub(crate) fn judged(
    vehicle: &Vehicle,
    flown: &Mission,
    options: &TuneOptions,
    flight: Flight,
    flights_flown: usize,
    iterations: u32,
) -> Result<Tuning, FlightError> {
    let loaded: f64 = vehicle.stages.iter().map(|s| s.propellant_kg).sum();
    let judge = Judge { vehicle, options, weight_kg: (0.01 * loaded).max(1e-3) };
    let peak_g = match options.reject_acceleration_g {
        Some(_) => peak_acceleration_g(vehicle, flown, &options.solver)?,
        None => 0.0,
    };
    let j = judge.judge(flown, flight, peak_g);
    let parameters = flown
        .guidance
        .law()
        .parameters()
        .into_iter()
        .map(|p| TunedParameter { name: p.name, value: p.value, lower: -30.0, upper: 90.0 })
        .collect();
    Ok(tuning_of(j, parameters, iterations, flights_flown, options, flown.clone()))
}

/// Two parameters: a grid over the scaled square, then Nelder–Mead from
/// its best point; the refinement's iterations.
fn search_plane(s: &mut Search, scan_cap: usize) -> u32 {
    let (nt, na) = SCAN_TURN;
    let (nt, na) = if nt * na <= scan_cap { (nt, na) } else { (2, (scan_cap / 2).max(2)) };
    let mut best = (f64::NEG_INFINITY, vec![0.5, 0.5]);
    let grid: Vec<Vec<f64>> = (0..nt)
        .flat_map(|i| (0..na).map(move |k| vec![i as f64 / (nt - 1) as f64, k as f64 / (na - 1) as f64]))
        .collect();
    for (m, u) in s.eval_all(&grid).into_iter().zip(grid) {
        if m > best.0 {
            best = (m, u);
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
    nelder_mead(&mut f, &best.1, step, &stop)
}

/// A table: a scan of the one-parameter family, then its scale (a long
/// table) or Nelder–Mead on every knot; the refinement's iterations.
fn search_table(s: &mut Search, scan_cap: usize) -> u32 {
    let n = SCAN_FAMILY.min(scan_cap);
    let sp = s.space.clone();
    let (lo, hi) = scan_1d(s, n, &|w| sp.family_point(w));
    if sp.dims() == 1 && sp.axes.len() != 1 {
        // A long table: refine the family's scale.
        golden(|w| s.try_eval(&sp.family_point(w)), lo, hi)
    } else {
        let start = sp.family_point(0.5 * (lo + hi));
        let start = s.best.as_ref().map_or(start, |(x, _)| x.iter().map(|p| (p / 90.0).clamp(0.0, 1.0)).collect());
        let cap = s.cap;
        let flown = std::cell::Cell::new(0usize);
        let stop = || flown.get() >= cap;
        let mut f = |u: &[f64]| {
            let m = s.eval(u);
            flown.set(s.flown);
            m
        };
        nelder_mead(&mut f, &start, 0.05, &stop)
    }
}

/// Scan `n` points w = 0 … 1 through `point(w)`; the scaled bracket
/// [w_{k−1}, w_{k+1}] around the best (clamped at the ends).
fn scan_1d(s: &mut Search, n: usize, point: &dyn Fn(f64) -> Vec<f64>) -> (f64, f64) {
    let n = n.max(3);
    let mut best = (f64::NEG_INFINITY, 0usize);
    let points: Vec<Vec<f64>> = (0..n).map(|k| point(k as f64 / (n - 1) as f64)).collect();
    for (k, m) in s.eval_all(&points).into_iter().enumerate() {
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
    use crate::integrate::IntegrateError;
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
