//! The optimal ascent of a mission with a parking orbit (issue 19 items 4
//! and 5): the ascent to the parking orbit is the program, the transfer
//! the closed loop's.
//!
//! With the parking orbit given, the transfer's Δv from it is fixed, so
//! the most mass at the end is the most in the parking orbit: the program
//! is the ascent to it ([`Mission::to_the_parking_orbit`]), solved as any
//! other. Its optimum is then flown whole (a timed cut-off into the
//! parking orbit, the coast, the restart and the closed loop's transfer
//! burn: `flight/parking.rs`) and judged against the mission's own target.
//!
//! A target inclination the site cannot launch into is reached either way
//! ([`PlaneChange`]): the parking orbit in the nearest plane the site
//! reaches and the plane turned at the restart, or the ascent yawing into
//! the target's plane. Both are solved and the one that ends heavier (of
//! those that reach) is the optimum; a warm start keeps its own choice.

use super::{finish, solve, start, OptimizeError, OptimizeOptions, Optimum, WarmStart, REACHED};
use crate::flight::{self, FlightError};
use crate::mission::{Mission, Options, PlaneChange};
use crate::studies::tune::{self, TuneOptions};
use crate::vehicle::Vehicle;

/// The plane change an optimum with a parking orbit chose, and the other
/// choice it was weighed against.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParkingPlane {
    /// Where the plane is turned.
    pub change: PlaneChange,
    /// The other choice, when it was solved: where it turns the plane, its
    /// final mass (kg), and whether it reached the target.
    pub other: Option<ParkingAlternative>,
}

/// A choice of [`ParkingPlane`] not taken.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParkingAlternative {
    /// Where it turns the plane.
    pub change: PlaneChange,
    /// Its optimum's final mass, kg.
    pub final_mass_kg: f64,
    /// Whether it reached the target.
    pub reached: bool,
}

/// The optimal ascent of `mission`, which has a parking orbit (see the
/// module's docs).
pub(super) fn optimize(
    vehicle: &Vehicle,
    mission: &Mission,
    settings: &OptimizeOptions,
    warm: Option<&WarmStart>,
) -> Result<Optimum, OptimizeError> {
    mission.validate().map_err(FlightError::from)?;
    let choices: &[PlaneChange] = match warm {
        Some(w) => std::slice::from_ref(&w.plane),
        None if mission.dogleg_rad() > 0.0 => &[PlaneChange::AtTheRestart, PlaneChange::OnTheWayUp],
        None => &[PlaneChange::AtTheRestart],
    };
    let mut best: Option<Optimum> = None;
    let mut spent = (0, 0, 0);
    let mut first_error = None;
    for &change in choices {
        let o = match one(vehicle, mission, settings, warm, change) {
            Ok(o) => o,
            Err(e) => {
                first_error.get_or_insert(e);
                continue;
            }
        };
        spent = (spent.0 + o.tune_flights, spent.1 + o.sqp.evaluations, spent.2 + o.sqp.iterations);
        best = Some(match best {
            None => o,
            Some(b) if better(&o, &b) => weighed(o, &b),
            Some(b) => weighed(b, &o),
        });
    }
    let mut o = match (best, first_error) {
        (Some(o), _) => o,
        (None, Some(e)) => return Err(e),
        (None, None) => return Err(OptimizeError::NoElements),
    };
    // The work of every choice weighed.
    (o.tune_flights, o.sqp.evaluations, o.sqp.iterations) = spent;
    Ok(o)
}

/// Whether `a` beats `b`: it reaches and `b` does not, or both alike and
/// `a` ends heavier.
fn better(a: &Optimum, b: &Optimum) -> bool {
    (a.reached && !b.reached) || (a.reached == b.reached && a.flight.end_mass_kg > b.flight.end_mass_kg)
}

/// `chosen`, with `other` noted as the choice it was weighed against.
fn weighed(mut chosen: Optimum, other: &Optimum) -> Optimum {
    if let (Some(p), Some(q)) = (&mut chosen.parking_plane, &other.parking_plane) {
        p.other = Some(ParkingAlternative {
            change: q.change,
            final_mass_kg: other.flight.end_mass_kg,
            reached: other.reached,
        });
    }
    chosen
}

/// The optimum with the plane turned where `change` says, flown whole.
fn one(
    vehicle: &Vehicle,
    mission: &Mission,
    settings: &OptimizeOptions,
    warm: Option<&WarmStart>,
    change: PlaneChange,
) -> Result<Optimum, OptimizeError> {
    let Some(leg) = mission.to_the_parking_orbit(change) else { return Err(OptimizeError::NoElements) };
    let start = start(vehicle, &leg, settings, warm)?;
    let sqp = solve(&start.problem, &start.x0, &settings.sqp)?;
    let optimum = finish(&start.problem, sqp, settings, (start.initial_mass_kg, start.tune_flights))?;
    with_the_transfer(vehicle, mission, optimum, settings, change)
}

/// The ascent's optimum `leg` flown on through the coast and the closed
/// loop's transfer burn (a timed cut-off into the parking orbit hands the
/// burns after it to the closed loop), and judged against the mission's
/// own target. The constraints and the SQP's figures stay the ascent's
/// (the parking orbit's); the flight, its final mass and whether it
/// reached are the whole mission's.
fn with_the_transfer(
    vehicle: &Vehicle,
    mission: &Mission,
    leg: Optimum,
    settings: &OptimizeOptions,
    change: PlaneChange,
) -> Result<Optimum, OptimizeError> {
    let mut m = mission.clone();
    m.guidance = leg.mission.guidance.clone();
    m.yaw = leg.mission.yaw.clone();
    m.targeting.upper = leg.mission.targeting.upper;
    let flight = flight::simulate(vehicle, &m, &Options { rtol: settings.rtol, ..Options::default() })?;
    let reached = leg.reached && flight::Verdict::of(&flight, mission, &REACHED).reached;
    let shortfall = if reached {
        None
    } else {
        tune::judged(vehicle, &m, &TuneOptions::default(), flight.clone(), 0, 0).ok().and_then(|t| t.shortfall)
    };
    // The guess's mass in the parking orbit less what the transfer burnt
    // at the optimum: the same burn from the same parking orbit. (The warm
    // start keeps the ascent's figures: it starts the ascent's problem.)
    let transfer_kg = leg.flight.end_mass_kg - flight.end_mass_kg;
    let initial_mass_kg = leg.initial_mass_kg - transfer_kg;
    let warm = WarmStart { plane: change, ..leg.warm.clone() };
    let parking_plane = Some(ParkingPlane { change, other: None });
    Ok(Optimum { mission: m, flight, reached, shortfall, initial_mass_kg, warm, parking_plane, ..leg })
}
