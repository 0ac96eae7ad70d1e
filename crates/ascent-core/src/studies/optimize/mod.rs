//! The ascent as an optimal-control problem (issue 18): direct shooting over
//! the real flight. The controls are a pitch table by time over every phase
//! and the last stage's cut-off time; each evaluation flies
//! `flight::simulate_with` (the same integrator and events as `simulate`);
//! an SQP over a clarabel QP finds the most mass in the target orbit.
//!
//! Why direct shooting over the flight rather than collocation: the
//! optimum is then a flight of the product's own sequencer (staging, events,
//! the same integrator), so `simulate` flies the written table into the same
//! orbit by construction; the price is a flight per finite-difference
//! column, a few tens of flights per iteration, over two threads.
//!
//! The initial guess needs no hand-made input: `studies::tune` with the
//! closed-loop upper stage (the vehicle's own program family tuned for the
//! apsides, PEG above the atmosphere) flown once, its pitch sampled at the
//! knots and its cut-off time taken.
//!
//! | file | holds |
//! |---|---|
//! | `mod.rs` | [`optimize`]: the initial guess, the solve, the optimal flight ([`Optimum`]) |
//! | `problem.rs` | the nonlinear program over the flight ([`Ascent`]) |
//! | `capacity.rs` | the largest payload as one program: the payload a variable ([`max_payload`]) |
//! | `qp.rs` | the SQP's elastic QP subproblem, solved by clarabel |
//! | `sqp.rs` | the SQP: damped BFGS, ℓ1 merit and line search, parallel finite differences ([`Nlp`], [`minimise`]) |

mod capacity;
mod parking;
mod path;
mod problem;
mod qp;
mod sqp;

pub use crate::mission::PlaneChange;
pub use capacity::{max_payload, Capacity};
pub use parking::{ParkingAlternative, ParkingPlane};
pub use path::PathLimits;
pub use problem::{Ascent, Constraint, EvalError, MAX_YAW_RAD, MIN_PITCH_RAD, TIME_SCALE_S};
pub use sqp::{minimise, Nlp, Point, SqpEnd, SqpResult, SqpSettings};

use crate::flight::{self, EventName, Flight, FlightError, Outcome as End};
use crate::guidance::interpolate;
use crate::mission::{ClosedLoop, Mission, Options, Upper};
use crate::studies::tune::{self, Shortfall, TuneError, TuneOptions};
use crate::vehicle::Vehicle;
use std::f64::consts::PI;
use thiserror::Error;

/// The largest miss of a targeted angle (inclination with a node, node,
/// argument of periapsis) the optimum may have and count as reached, deg.
pub const ANGLE_TOLERANCE_DEG: f64 = 0.01;

/// The inclination miss of the launch plane's flight above which the
/// optimiser steers the plane (yaw knots), deg: a fifth of the tune's
/// tolerance.
const PLANE_TOLERANCE_DEG: f64 = 0.01;

/// The inclination miss the optimum may have and count as reached, deg
/// (`tune`'s tolerance).
const PLANE_REACHED_DEG: f64 = 0.05;

/// What counts as the target reached at an optimum: as `tune` judges (in
/// orbit, both apsides within its 1 km, the inclination within 0.05°), the
/// node and the argument of periapsis within [`ANGLE_TOLERANCE_DEG`].
pub const REACHED: flight::Tolerances = flight::Tolerances {
    apsis_m: flight::APSIS_TOLERANCE_M,
    inclination_deg: PLANE_REACHED_DEG,
    node_deg: ANGLE_TOLERANCE_DEG,
    periapsis_argument_deg: ANGLE_TOLERANCE_DEG,
};

/// The largest value of a path constraint's aggregate (0 at its limit,
/// tightened by `path::MARGIN`) that counts as held.
const PATH_TOLERANCE: f64 = 1e-4;

/// The largest violation of a constraint (relative energy and shape, rad,
/// the path's aggregates) at which a point counts as meeting them: 1e-6 of
/// a low orbit's energy is some 7 m of its semi-major axis.
pub const FEASIBLE_TOLERANCE: f64 = 1e-6;

/// `p` meets its constraints, the last `k` of them inequalities, within
/// [`FEASIBLE_TOLERANCE`].
fn meets(p: &Point, k: usize) -> bool {
    let me = p.constraints.len() - k.min(p.constraints.len());
    p.constraints.iter().enumerate().all(
        |(i, c)| {
            if i < me {
                c.abs() <= FEASIBLE_TOLERANCE
            } else {
                *c <= FEASIBLE_TOLERANCE
            }
        },
    )
}

/// Fresh starts of a stalled SQP (see [`optimize`]).
const RESTARTS: usize = 4;

/// Settings of [`optimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizeOptions {
    /// The vertical rise after lift-off, s (pitch 90°, not optimised); 0:
    /// none, the pitch at lift-off is free (Betts' Delta III).
    pub vertical_rise_s: f64,
    /// Pitch knots between the rise and the last stage's ignition.
    pub knots_before: usize,
    /// Pitch knots over the last stage's burn.
    pub knots_last: usize,
    /// Relative tolerance of every flight (tight, so that the finite
    /// differences see little integration noise).
    pub rtol: f64,
    /// The SQP's settings (its `threads` also fly the initial guess's
    /// tune scans).
    pub sqp: SqpSettings,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            vertical_rise_s: 5.0,
            knots_before: 12,
            knots_last: 8,
            rtol: 1e-10,
            sqp: SqpSettings {
                // `ascent optimize`'s and Python's default: the same
                // question gets the same answer from the crate.
                max_iterations: 100,
                constraint_tol: 1e-8,
                step_tol: 1e-6,
                fd_step: 3e-4,
                trust: 0.3,
                threads: 2,
            },
        }
    }
}

/// Why no optimum could be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptimizeError {
    /// The vehicle or mission was refused, or a flight failed.
    #[error(transparent)]
    Flight(#[from] FlightError),
    /// The initial guess's tune failed.
    #[error(transparent)]
    Tune(#[from] TuneError),
    /// The initial guess never lit a stage.
    #[error("the initial guess never ignites a stage")]
    LastStageNotLit,
    /// A flight's final state has no orbit elements.
    #[error("a flight ended with no orbit elements")]
    NoElements,
    /// The mission has a parking orbit (`[mission.parking]`) and the
    /// program has no transfer burn: [`max_payload`]'s, whose payload
    /// would be the most the parking orbit takes, none left to leave it.
    /// ([`optimize`] flies such a mission since 2026-12-25: the ascent to
    /// the parking orbit optimised, the closed loop's transfer after it.)
    #[error("the largest payload as one program does not fly a parking orbit and its restart ([mission.parking])")]
    ParkingOrbit,
}

impl From<EvalError> for OptimizeError {
    fn from(e: EvalError) -> Self {
        match e {
            EvalError::Flight(f) => OptimizeError::Flight(f),
            EvalError::NoElements => OptimizeError::NoElements,
        }
    }
}

/// The optimum found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The optimal mission: the pitch table and the timed cut-off.
    pub mission: Mission,
    /// Its flight, with the options' telemetry.
    pub flight: Flight,
    /// The constraints there, in the order of `constraint_kinds`.
    pub constraints: Vec<f64>,
    /// What each constraint holds.
    pub constraint_kinds: Vec<Constraint>,
    /// Where a nearby problem may start ([`optimize_from`]).
    pub warm: WarmStart,
    /// The SQP's end, iterations and evaluations (with a parking orbit
    /// weighed both ways, [`Optimum::parking_plane`], the iterations and
    /// evaluations of both; the end and the point the chosen one's).
    pub sqp: SqpResult,
    /// The initial guess's final mass, kg (a warm start's: the optimum it
    /// came from). With a parking orbit: the guess's mass in the parking
    /// orbit less the propellant the optimum's transfer burnt.
    pub initial_mass_kg: f64,
    /// Flights flown by the initial guess's tune (0 from a warm start).
    pub tune_flights: usize,
    /// The optimum's flight is in orbit with both apsides within 1 km of
    /// the target's (`tune`'s default tolerance).
    pub reached: bool,
    /// The SQP's last point meets every constraint within
    /// [`FEASIBLE_TOLERANCE`] (the orbit exactly, not within 1 km).
    pub exact: bool,
    /// For a target not reached, how far short the optimum's flight is,
    /// judged as `tune` judges its best flight: the impulsive Δv from its
    /// final orbit (or end state) to the target's apsides and plane, less
    /// what its propellant left gives, and the payload that Δv is worth
    /// (issue 18 item 7: an unreachable target answered with the shortfall
    /// from the optimum). `None` when reached, or when the miss is within
    /// the tune's tolerances but not the optimiser's.
    pub shortfall: Option<Shortfall>,
    /// With a parking orbit, where the plane is turned and the choice it
    /// was weighed against ([`ParkingPlane`]); `None` without one.
    pub parking_plane: Option<ParkingPlane>,
}

/// The optimisation's figures under the JSON documents' names (the
/// binary's `optimization` object and Python's are this one, serialised).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Figures {
    /// The optimum's final mass, kg.
    pub final_mass_kg: f64,
    /// The initial guess's final mass, kg.
    pub initial_guess_mass_kg: f64,
    /// How the SQP ended ([`SqpEnd::key`]).
    pub end: &'static str,
    /// SQP iterations.
    pub iterations: usize,
    /// Flights of the SQP.
    pub flights: usize,
    /// Flights of the initial guess's tune.
    pub tune_flights: usize,
    /// The constraints at the optimum, named by `constraint_names`.
    pub constraints: Vec<f64>,
    /// Each constraint's [`Constraint::key`].
    pub constraint_names: Vec<&'static str>,
    /// The target reached, the path constraints held.
    pub reached: bool,
    /// How far short, for a target not reached ([`Optimum::shortfall`]).
    pub shortfall: Option<Shortfall>,
    /// With a parking orbit, where the plane is turned
    /// ([`Optimum::parking_plane`]; absent without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parking_plane: Option<ParkingPlane>,
}

impl Optimum {
    /// The figures the documents carry.
    pub fn figures(&self) -> Figures {
        Figures {
            final_mass_kg: self.flight.end_mass_kg,
            initial_guess_mass_kg: self.initial_mass_kg,
            end: self.sqp.end.key(),
            iterations: self.sqp.iterations,
            flights: self.sqp.evaluations,
            tune_flights: self.tune_flights,
            constraints: self.constraints.clone(),
            constraint_names: self.constraint_kinds.iter().map(|k| k.key()).collect(),
            reached: self.reached,
            shortfall: self.shortfall,
            parking_plane: self.parking_plane,
        }
    }
}

/// The initial guess: the tuned closed-loop flight, its pitch samples (time
/// after lift-off, rad), its lift-off and last-stage ignition times, s.
struct Guess {
    samples: Vec<(f64, f64)>,
    /// The last stage lit, by index.
    stage: usize,
    last_ignition_s: f64,
    cutoff_s: f64,
    mass_kg: f64,
    flights: usize,
    /// The tune reached the target.
    reached: bool,
}

fn initial_guess(vehicle: &Vehicle, mission: &Mission, threads: usize) -> Result<Guess, OptimizeError> {
    let mut m = mission.clone();
    // The guess flies the plane through the site, as before the closed
    // loop targeted a node: the optimiser reaches the node by its own yaw.
    m.targeting.node_rad = None;
    if !matches!(m.targeting.upper, Upper::ClosedLoop(_)) {
        m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    }
    // Its scans on the optimiser's threads (the answer is the same).
    let tuned = tune::tune(vehicle, &m, &TuneOptions { threads, ..TuneOptions::default() })?;
    let f = flight::simulate(vehicle, &tuned.mission, &Options::default())?;
    let t0 = f.events.iter().find(|e| e.name == EventName::LiftOff).map_or(0.0, |e| e.t_s);
    // The last stage the guess lights burns to the cut-off (a vehicle
    // that reaches its orbit before lighting its top stage is optimised
    // without it).
    let (stage, last) = f
        .stages
        .iter()
        .enumerate()
        .rev()
        .find_map(|(i, s)| s.ignition_t_s.map(|t| (i, t)))
        .ok_or(OptimizeError::LastStageNotLit)?;
    let samples = f.samples.iter().map(|s| (s.t_s - t0, s.pitch_deg.to_radians())).collect::<Vec<_>>();
    let mut clean: Vec<(f64, f64)> = Vec::with_capacity(samples.len());
    for s in samples {
        // The table interpolation wants increasing times: events share a time with a sample.
        if clean.last().is_none_or(|p| s.0 > p.0) && s.1.is_finite() {
            clean.push(s);
        }
    }
    Ok(Guess {
        samples: clean,
        last_ignition_s: last - t0,
        stage,
        cutoff_s: f.end_t_s - t0,
        mass_kg: f.end_mass_kg,
        flights: tuned.flights_flown,
        reached: tuned.reached,
    })
}

/// The problem and its initial point from a tune (no warm start): the
/// tuned closed-loop flight's pitch at the knots, its cut-off time, no yaw
/// — or the yaw knots when that flight misses the target inclination.
fn cold_start<'a>(
    vehicle: &'a Vehicle,
    mission: &'a Mission,
    settings: &OptimizeOptions,
    options: Options,
) -> Result<Start<'a>, OptimizeError> {
    let knots = (settings.knots_before.max(1), settings.knots_last.max(1));
    let guess = initial_guess(vehicle, mission, settings.sqp.threads)?;
    let burn_s = vehicle.stages.get(guess.stage).map_or(1.0, |s| s.burn_time());
    let rise_s = settings.vertical_rise_s.clamp(0.0, (0.5 * guess.last_ignition_s).max(0.0));
    let grid = (rise_s, guess.last_ignition_s, knots.0, knots.1);
    let mut problem = Ascent::new(vehicle, mission, options, grid, burn_s);
    let cutoff_s = guess.cutoff_s.max(guess.last_ignition_s + 1.0);
    let mut x0: Vec<f64> = problem
        .knot_times(cutoff_s)
        .iter()
        .map(|&t| interpolate(&guess.samples, t).clamp(MIN_PITCH_RAD, std::f64::consts::FRAC_PI_2))
        .collect();
    x0.extend(std::iter::repeat_n(0.0, problem.yaw_knots));
    x0.push(cutoff_s / TIME_SCALE_S);
    // A target inclination the launch plane misses: steer the plane too.
    let missed = |f: &Flight| {
        let (Some(i), Some(o)) = (mission.targeting.inclination_rad, &f.final_orbit) else { return false };
        (o.inclination_deg - i.to_degrees()).abs() > PLANE_TOLERANCE_DEG
    };
    // The guess flown once: whether it misses the plane, and whether it
    // stays up (zero yaw knots added below do not move it).
    let first = problem.fly(&x0).ok();
    if problem.yaw_knots == 0 && first.as_ref().is_some_and(missed) {
        problem = problem.with_plane();
        let n = knots.0 + knots.1;
        x0.splice(n..n, std::iter::repeat_n(0.0, problem.yaw_knots));
    }
    if !first.as_ref().is_some_and(stays_up) {
        lift_a_falling_guess(&problem, &mut x0, knots);
    }
    Ok(Start {
        problem,
        x0,
        initial_mass_kg: guess.mass_kg,
        tune_flights: guess.flights + 1,
        guess: Some((guess.stage, guess.reached)),
    })
}

/// How far the last stage's knots of a guess that falls are lifted, in
/// turn, until its flight stays up, rad (5°, 10°, 20°, 30°).
const GUESS_LIFTS_RAD: [f64; 4] = [PI / 36.0, PI / 18.0, PI / 9.0, PI / 6.0];

/// A flight that ends in space (in orbit, short of it above the ground, or
/// escaping): where an SQP can start.
fn stays_up(f: &Flight) -> bool {
    matches!(f.outcome, End::Orbit | End::Suborbital | End::Escape)
}

/// A guess that flies into the ground, lifted. The closed loop can hold a
/// weak upper stage's altitude by pointing below the horizon (the Delta IV
/// Heavy's DCSS to GTO, some −29°) and correct as it goes; the same pitch
/// sampled at the knots and flown open-loop dives, and an SQP started at an
/// impact sees no gradient to the orbit. The last stage's knots are raised
/// by each of [`GUESS_LIFTS_RAD`] in turn, and the first guess whose flight
/// stays up is kept (the guess unchanged when none does). Called only for a
/// guess that falls: every other start is the same as before. (Its flights
/// are not counted in `tune_flights`.)
fn lift_a_falling_guess(problem: &Ascent, x0: &mut [f64], (before, last): (usize, usize)) {
    for lift in GUESS_LIFTS_RAD {
        let mut x = x0.to_vec();
        x[before..before + last].iter_mut().for_each(|p| *p = (*p + lift).min(std::f64::consts::FRAC_PI_2));
        if problem.fly(&x).is_ok_and(|f| stays_up(&f)) {
            x0.copy_from_slice(&x);
            return;
        }
    }
}

/// The SQP from `x0`; a stalled SQP (its box shrunk to nothing after
/// refused steps, its curvature misled) is started afresh from where it
/// stopped, with a new curvature and the full box, while that still gains.
fn solve<P: Nlp<Error = EvalError>>(problem: &P, x0: &[f64], settings: &SqpSettings) -> Result<SqpResult, EvalError> {
    let mut sqp = minimise(problem, x0, settings)?;
    for _ in 0..RESTARTS {
        // Nor is a violation at its minimum started again: the constraints
        // are out of reach from here, and a fresh curvature would walk back
        // to the same point.
        if matches!(sqp.end, SqpEnd::Converged | SqpEnd::Infeasible) || sqp.iterations >= settings.max_iterations {
            break;
        }
        let left = SqpSettings { max_iterations: settings.max_iterations - sqp.iterations, ..*settings };
        let again = minimise(problem, &sqp.x, &left)?;
        let k = problem.inequalities();
        let feasible = |p: &Point| meets(p, k);
        let better =
            again.point.objective < sqp.point.objective - 1e-9 || (feasible(&again.point) && !feasible(&sqp.point));
        let (iterations, evaluations) = (sqp.iterations + again.iterations, sqp.evaluations + again.evaluations);
        let stop = !better;
        if better || again.end == SqpEnd::Converged {
            sqp = again;
        }
        sqp.iterations = iterations;
        sqp.evaluations = evaluations;
        if stop {
            break;
        }
    }
    Ok(sqp)
}

/// The most mass in the mission's target orbit (periapsis, apoapsis and,
/// when given, the inclination) by a pitch table over every phase and the
/// last stage's cut-off time.
pub fn optimize(vehicle: &Vehicle, mission: &Mission, settings: &OptimizeOptions) -> Result<Optimum, OptimizeError> {
    optimize_from(vehicle, mission, settings, None)
}

/// Where an optimisation may start instead of from a tune: a previous
/// optimum's grid and decision vector ([`Optimum::warm`]), for a nearby
/// problem (the same vehicle with another payload, say).
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    /// End of the vertical rise, s; the last stage's ignition after lift-off, s.
    rise_s: f64,
    last_ignition_s: f64,
    knots: (usize, usize),
    burn_s: f64,
    x: Vec<f64>,
    mass_kg: f64,
    /// With a parking orbit, where the plane is turned (the choice is the
    /// optimum's, kept by the problems it starts).
    plane: PlaneChange,
}

/// [`optimize`], from `warm` when given (no tune for the initial guess;
/// its grid and knots are kept, so `settings`' knots must be the ones it
/// was made with, else the guess is made afresh).
pub fn optimize_from(
    vehicle: &Vehicle,
    mission: &Mission,
    settings: &OptimizeOptions,
    warm: Option<&WarmStart>,
) -> Result<Optimum, OptimizeError> {
    if mission.targeting.parking.is_some() {
        return parking::optimize(vehicle, mission, settings, warm);
    }
    let start = start(vehicle, mission, settings, warm)?;
    let sqp = solve(&start.problem, &start.x0, &settings.sqp)?;
    finish(&start.problem, sqp, settings, (start.initial_mass_kg, start.tune_flights))
}

/// The problem and where its SQP starts.
struct Start<'a> {
    problem: Ascent<'a>,
    x0: Vec<f64>,
    initial_mass_kg: f64,
    tune_flights: usize,
    /// From a tune: the last stage its flight lit, and whether it reached
    /// the target (`None` from a warm start).
    guess: Option<(usize, bool)>,
}

/// The inputs checked, the problem made, its initial point: from `warm`
/// when given (and made with these knots), else from a tune.
fn start<'a>(
    vehicle: &'a Vehicle,
    mission: &'a Mission,
    settings: &OptimizeOptions,
    warm: Option<&WarmStart>,
) -> Result<Start<'a>, OptimizeError> {
    vehicle.validate().map_err(FlightError::from)?;
    mission.validate().map_err(FlightError::from)?;
    let options = Options { rtol: settings.rtol, sample_interval_s: None, ..Options::default() };
    let knots = (settings.knots_before.max(1), settings.knots_last.max(1));
    let warm = warm.filter(|w| w.knots == knots);
    match warm {
        Some(w) => {
            let grid = (w.rise_s, w.last_ignition_s, knots.0, knots.1);
            let mut problem = Ascent::new(vehicle, mission, options, grid, w.burn_s);
            if w.x.len() > knots.0 + knots.1 + 1 {
                problem = problem.with_plane();
            }
            Ok(Start { problem, x0: w.x.clone(), initial_mass_kg: w.mass_kg, tune_flights: 0, guess: None })
        }
        None => cold_start(vehicle, mission, settings, options),
    }
}

/// The optimum of `problem` at the SQP's end: its flight with telemetry,
/// judged reached as `tune` judges (in orbit, both apsides within its
/// 1 km, the plane and the targeted angles, the path constraints held).
fn finish(
    problem: &Ascent,
    sqp: SqpResult,
    settings: &OptimizeOptions,
    (initial_mass_kg, tune_flights): (f64, usize),
) -> Result<Optimum, OptimizeError> {
    let (vehicle, mission) = (problem.vehicle, problem.mission);
    let knots = (problem.knots_before, problem.knots_last);
    let m = problem.mission_for(&sqp.x);
    let flight = flight::simulate(vehicle, &m, &Options { rtol: settings.rtol, ..Options::default() })?;
    // The constraints at the optimum, the path's aggregates included: the
    // SQP's own evaluation of its last point (flights are deterministic).
    let point = sqp.point.clone();
    // Held by the aggregates; reached as every command judges it (the
    // verdict: in orbit, both apsides within 1 km, the inclination within
    // 0.05°, the node and the argument of periapsis within
    // ANGLE_TOLERANCE_DEG, and the flight's own check of every path
    // constraint it declares, the sensed acceleration's too, which the
    // pitch does not move).
    let path_ok = point.constraints.iter().rev().take(problem.inequalities()).all(|c| *c <= PATH_TOLERANCE);
    let reached = path_ok && flight::Verdict::of(&flight, mission, &REACHED).reached;
    let end_mass_kg = flight.end_mass_kg;
    let exact = meets(&point, problem.inequalities());
    let shortfall = if reached {
        None
    } else {
        tune::judged(vehicle, &m, &TuneOptions::default(), flight.clone(), 0, 0).ok().and_then(|t| t.shortfall)
    };
    Ok(Optimum {
        mission: m,
        flight,
        constraints: point.constraints,
        constraint_kinds: problem.constraint_kinds(),
        warm: WarmStart {
            rise_s: problem.rise_s,
            last_ignition_s: problem.last_ignition_s,
            knots,
            burn_s: problem.burn_s,
            x: sqp.x.clone(),
            mass_kg: end_mass_kg,
            plane: PlaneChange::AtTheRestart,
        },
        sqp,
        initial_mass_kg,
        tune_flights,
        reached,
        exact,
        shortfall,
        parking_plane: None,
    })
}
