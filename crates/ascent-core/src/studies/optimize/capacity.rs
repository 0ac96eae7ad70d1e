//! The largest payload in the target orbit as one nonlinear program: the
//! ascent's program ([`Ascent`]: the pitch and yaw knots, the cut-off) with
//! the payload mass one more variable, and the payload the objective.
//!
//! A search over the payload solves one optimal ascent per probe (some ten
//! of them, each a few thousand flights); here the program finds the
//! payload and its ascent together, so the answer costs about one
//! optimisation. At its solution the last stage burns to depletion (the
//! cut-off at its bound: propellant left over would carry more payload)
//! and the orbit is met; the search in `studies::payload` then checks the
//! edge with a probe of its own one resolution above.

use super::problem::{Ascent, EvalError};
use super::sqp::{Nlp, Point, SqpResult};
use super::{finish, solve, start, OptimizeError, OptimizeOptions, Optimum};
use crate::mission::Mission;
use crate::vehicle::Vehicle;

/// The largest payload found and the optimal ascent that carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct Capacity {
    /// The payload, kg.
    pub payload_kg: f64,
    /// Its optimal ascent (the vehicle with that payload), judged as
    /// [`super::optimize`] judges.
    pub optimum: Optimum,
}

/// The program: the ascent's variables, then the payload in units of
/// `scale_kg`.
struct FreePayload<'a> {
    ascent: Ascent<'a>,
    scale_kg: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl<'a> FreePayload<'a> {
    fn new(ascent: Ascent<'a>, scale_kg: f64) -> Self {
        let mut lower = ascent.lower().to_vec();
        let mut upper = ascent.upper().to_vec();
        lower.push(0.0);
        // Up to the whole vehicle's mass: a bound the flights, not the box, decide.
        upper.push(ascent.vehicle.lift_off_mass() / scale_kg);
        FreePayload { ascent, scale_kg, lower, upper }
    }

    /// The vehicle carrying the payload of `x`.
    fn vehicle(&self, x: &[f64]) -> Vehicle {
        let mut v = self.ascent.vehicle.clone();
        v.payload_kg = x.last().copied().unwrap_or(0.0).max(0.0) * self.scale_kg;
        v
    }
}

impl Nlp for FreePayload<'_> {
    type Error = EvalError;

    fn lower(&self) -> &[f64] {
        &self.lower
    }

    fn upper(&self) -> &[f64] {
        &self.upper
    }

    fn inequalities(&self) -> usize {
        self.ascent.inequalities()
    }

    fn evaluate(&self, x: &[f64]) -> Result<Point, EvalError> {
        let v = self.vehicle(x);
        let n = x.len().saturating_sub(1);
        let mut point = self.ascent.flown_by(&v).evaluate(&x[..n])?;
        point.objective = -x.last().copied().unwrap_or(0.0);
        Ok(point)
    }
}

/// The payload's unit in the program, as a fraction of the last stage's
/// wet mass and the starting payload. Measured on the library (Falcon 9,
/// Z-MAP): at 1 the finite differences' step (3e-4 of a unit, some 40 kg)
/// and the box are too coarse for the payload and the SQP stalls about
/// 1 % short; from 0.1 down to 0.03 it ends within 0.05 % of the search's
/// answer.
const PAYLOAD_UNIT: f64 = 0.05;

/// Starting payloads tried for one initial guess: its tune must reach the
/// target (else the program starts infeasible, and may stay so) and must
/// light the top stage (else the program keeps it unlit, as dead weight).
const STARTS: usize = 5;

/// Programs solved at most: one that ends short of the orbit (its QP
/// broken down on the way, say) is solved again from a lighter start.
const SOLVES: usize = 3;

/// The lighter start after a program that did not meet the orbit.
const RETRY_FRACTION: f64 = 0.85;

/// The largest payload `vehicle` carries into `mission`'s target, and its
/// optimal ascent: one program from the optimal ascent's own initial guess
/// with about `start_kg` of payload — lighter when that guess misses the
/// target, heavier when it leaves the top stage unlit — solved again from
/// a lighter start when it ends short of the orbit. The answer is the
/// last program's; it met the orbit when its optimum is `reached` (as
/// `tune` judges; [`Optimum::exact`]: to the program's own tolerance).
/// A mission with a parking orbit is refused
/// ([`OptimizeError::ParkingOrbit`]): the program has no transfer burn.
pub fn max_payload(
    vehicle: &Vehicle,
    mission: &Mission,
    settings: &OptimizeOptions,
    start_kg: f64,
) -> Result<Capacity, OptimizeError> {
    if mission.targeting.parking.is_some() {
        return Err(OptimizeError::ParkingOrbit);
    }
    let mut p = start_kg.max(0.0);
    let mut spent = (0, 0);
    let mut answer = None;
    for _ in 0..SOLVES {
        let (mut c, start_kg, guess_reached) = solve_from(vehicle, mission, settings, p)?;
        c.optimum.tune_flights += spent.0;
        c.optimum.sqp.evaluations += spent.1;
        spent = (c.optimum.tune_flights, c.optimum.sqp.evaluations);
        let met = c.optimum.reached;
        answer = Some(c);
        // From a guess that missed too, a lighter start has nothing better.
        if met || !guess_reached {
            break;
        }
        p = RETRY_FRACTION * start_kg;
    }
    answer.ok_or(OptimizeError::NoElements)
}

/// One program: the initial guess from about `start_kg` (see
/// [`max_payload`]), solved; the start it used, kg, and whether the
/// guess's tune reached the target.
fn solve_from(
    vehicle: &Vehicle,
    mission: &Mission,
    settings: &OptimizeOptions,
    start_kg: f64,
) -> Result<(Capacity, f64, bool), OptimizeError> {
    let top = vehicle.stages.len().saturating_sub(1);
    let mut carrying = vehicle.clone();
    let (mut p, mut lo, mut hi) = (start_kg, None::<f64>, None::<f64>);
    let mut tune_flights = 0;
    let mut tries = 0;
    let begin = loop {
        carrying.payload_kg = p;
        let begin = start(&carrying, mission, settings, None)?;
        tune_flights += begin.tune_flights;
        tries += 1;
        match begin.guess {
            Some((_, false)) => hi = Some(p),
            Some((stage, true)) if stage < top => lo = Some(p),
            _ => break begin,
        }
        if tries >= STARTS {
            break begin;
        }
        p = match (lo, hi) {
            (Some(a), Some(b)) => 0.5 * (a + b),
            (Some(a), None) => 1.4 * a.max(1.0),
            (_, Some(b)) => 0.7 * b,
            (None, None) => p,
        };
    };
    let last = vehicle.stages.last().map_or(1.0, |s| s.wet_mass());
    let scale_kg = (PAYLOAD_UNIT * (last + p)).max(1.0);
    let program = FreePayload::new(begin.problem.clone(), scale_kg);
    let mut x0 = begin.x0.clone();
    x0.push(p / scale_kg);
    let sqp = solve(&program, &x0, &settings.sqp)?;
    let flown = program.vehicle(&sqp.x);
    let payload_kg = flown.payload_kg;
    let n = sqp.x.len().saturating_sub(1);
    let ascent = SqpResult { x: sqp.x[..n].to_vec(), ..sqp };
    let problem = begin.problem.flown_by(&flown);
    let optimum = finish(&problem, ascent, settings, (begin.initial_mass_kg, tune_flights))?;
    let reached = begin.guess.is_none_or(|(_, r)| r);
    Ok((Capacity { payload_kg, optimum }, p, reached))
}
