//! `budget`, `tune`, `payload` and `optimize`: the estimate and the searches, each a
//! summary document (JSON text) for the Python half.

use crate::flight::{columns, document, Solver};
use crate::vehicle::Vehicle;
use ascent_core::budget::{Budget, BudgetOptions};
use ascent_core::optimize::{OptimizeOptions, Optimum};
use ascent_core::payload::{PayloadMethod, PayloadOptions, PayloadSearch};
use ascent_core::tune::TuneOptions;
use ascent_core::Options;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

/// A document with the vehicle's `source` ahead of the core's fields.
#[derive(Serialize)]
struct Sourced<'a, T: Serialize> {
    source: &'a str,
    #[serde(flatten)]
    inner: &'a T,
}

fn sourced<T: Serialize>(v: &Vehicle, inner: &T) -> PyResult<String> {
    serde_json::to_string(&Sourced { source: &v.source, inner }).map_err(crate::refused)
}

/// The textbook Δv budget of `vehicle`'s mission (the binary's `budget
/// --json` numbers; its notes typed, as the core gives them, not worded).
#[pyfunction]
#[pyo3(signature = (vehicle, transfer_to_altitude_m=None, inclination_rad=None))]
pub fn budget(
    py: Python<'_>,
    vehicle: &Vehicle,
    transfer_to_altitude_m: Option<f64>,
    inclination_rad: Option<f64>,
) -> PyResult<String> {
    let options = BudgetOptions { transfer_to_altitude_m, inclination_rad };
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let b: Budget = py.detach(|| ascent_core::budget::budget(v, m, &options)).map_err(crate::refused)?;
    sourced(vehicle, &b)
}

/// The tune's settings as the Python half passes them (a dict).
#[derive(FromPyObject)]
pub struct Search {
    #[pyo3(item)]
    tolerance_m: f64,
    #[pyo3(item)]
    max_flights: usize,
    #[pyo3(item)]
    reject_dynamic_pressure_pa: Option<f64>,
    #[pyo3(item)]
    reject_acceleration_g: Option<f64>,
}

impl Search {
    /// The core's options, candidates flown with `solver` without samples
    /// (as the binary flies them).
    fn options(&self, solver: Options) -> TuneOptions {
        TuneOptions {
            tolerance_m: self.tolerance_m,
            max_flights: self.max_flights,
            reject_dynamic_pressure_pa: self.reject_dynamic_pressure_pa,
            reject_acceleration_g: self.reject_acceleration_g,
            solver: Options { sample_interval_s: None, ..solver },
            // The core's default: its scans on two threads (the answer is the same).
            ..TuneOptions::default()
        }
    }
}

/// Tune `vehicle`'s guidance to its target: the tuned vehicle (its mission
/// the tuned one), the tuned flight's summary document (with `tuning`) and
/// its telemetry, flown again with samples as `ascent tune` does.
#[pyfunction]
pub fn tune<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    search: Search,
    solver: Solver,
) -> PyResult<(Vehicle, String, Bound<'py, PyDict>)> {
    let (sampled, name) = solver.options()?;
    let options = search.options(sampled);
    options.validate().map_err(|e| crate::refused(format!("option {e}")))?;
    let v = &vehicle.file.vehicle;
    let (tuning, flight) = py
        .detach(|| {
            let tuning = ascent_core::tune::tune(v, &vehicle.file.mission, &options).map_err(|e| e.to_string())?;
            let flight = ascent_core::simulate(v, &tuning.mission, &sampled).map_err(|e| e.to_string())?;
            Ok::<_, String>((tuning, flight))
        })
        .map_err(crate::refused)?;
    let mut tuned = vehicle.clone();
    tuned.file.mission = tuning.mission.clone();
    let tolerances = ascent_core::Tolerances { apsis_m: tuning.tolerance_m, ..Default::default() };
    let verdict = ascent_core::Verdict::of(&flight, &tuning.mission, &tolerances);
    let doc = document(&tuned, &tuning.mission, &flight, (name, solver.rtol()), Some(&tuning), &verdict)?;
    let telemetry = columns(py, &tuned, &flight.samples)?;
    Ok((tuned, doc, telemetry))
}

/// The largest payload `vehicle` takes to its target (every probe a tune),
/// against the budget's estimate.
#[pyfunction]
#[pyo3(signature = (vehicle, search, solver, resolution_kg=None, max_tunes=None, ascent="optimal"))]
pub fn payload(
    py: Python<'_>,
    vehicle: &Vehicle,
    search: Search,
    solver: Solver,
    resolution_kg: Option<f64>,
    max_tunes: Option<usize>,
    ascent: &str,
) -> PyResult<String> {
    let defaults = PayloadOptions::default();
    let method = match ascent {
        "optimal" => PayloadMethod::Optimal,
        "tune" => PayloadMethod::Tune,
        other => {
            return Err(crate::refused(format!("ascent = {other:?}: must be \"optimal\" or \"tune\"")));
        }
    };
    // As the binary: the optimiser's vertical rise is the mission's.
    let rise = vehicle.file.mission.path.vertical_rise_s.unwrap_or(0.0);
    let options = PayloadOptions {
        method,
        optimize: OptimizeOptions { vertical_rise_s: rise, ..defaults.optimize },
        // As the binary's --resolution: an absolute resolution replaces the relative one.
        resolution_kg: resolution_kg.unwrap_or(defaults.resolution_kg),
        relative_resolution: if resolution_kg.is_some() { 0.0 } else { defaults.relative_resolution },
        max_tunes: max_tunes.unwrap_or(defaults.max_tunes),
        tune: search.options(solver.options()?.0),
        budget: defaults.budget,
    };
    options.validate().map_err(|e| crate::refused(format!("option {e}")))?;
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let found: PayloadSearch = py.detach(|| ascent_core::payload::payload(v, m, &options)).map_err(crate::refused)?;
    let doc = PayloadDocument {
        source: &vehicle.source,
        vehicle: &v.name,
        body: &m.body.name,
        rotation: m.body.rotation_rate_rad_s != 0.0,
        drag: m.drag,
        target_periapsis_altitude_m: m.target.periapsis_altitude_m,
        target_apoapsis_altitude_m: m.target.apoapsis_altitude_m,
        search: &found,
        mission: &found.tuning.mission,
    };
    serde_json::to_string(&doc).map_err(crate::refused)
}

/// The binary's `payload --json` document, field for field (the
/// estimate's note typed, as the core gives it, not worded).
#[derive(Serialize)]
struct PayloadDocument<'a> {
    source: &'a str,
    vehicle: &'a str,
    body: &'a str,
    rotation: bool,
    drag: bool,
    target_periapsis_altitude_m: f64,
    target_apoapsis_altitude_m: f64,
    #[serde(flatten)]
    search: &'a PayloadSearch,
    /// The tuned mission of the answer.
    mission: &'a ascent_core::Mission,
}

/// The optimal ascent of `vehicle` to its target (`ascent optimize`): the
/// optimal vehicle (its mission the optimum's pitch table and timed
/// cut-off), the optimum flown again as `simulate` flies it (its summary
/// document, with `optimization`, and its telemetry). The settings' ranges
/// are the binary's flags', and so are the defaults: the core's
/// `OptimizeOptions::default()` (100 SQP iterations; a test holds the
/// literals here to it, so one question gets one answer from every door).
#[pyfunction]
#[pyo3(signature = (vehicle, solver, vertical_rise_s=5.0, knots=12, knots_last=8, max_iterations=100))]
pub fn optimize<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    solver: Solver,
    vertical_rise_s: f64,
    knots: usize,
    knots_last: usize,
    max_iterations: usize,
) -> PyResult<(Vehicle, String, Bound<'py, PyDict>)> {
    if !(0.0..=600.0).contains(&vertical_rise_s) {
        return Err(crate::refused(format!("vertical_rise_s = {vertical_rise_s}: must be within 0 to 600 s")));
    }
    for (name, n) in [("knots", knots), ("knots_last", knots_last)] {
        if !(1..=200).contains(&n) {
            return Err(crate::refused(format!("{name} = {n}: must be within 1 to 200")));
        }
    }
    let (sampled, name) = solver.options()?;
    let mut settings = OptimizeOptions { vertical_rise_s, knots_before: knots, knots_last, ..Default::default() };
    settings.sqp.max_iterations = max_iterations.clamp(1, 10_000);
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let (o, flight) = py
        .detach(|| {
            let o = ascent_core::optimize::optimize(v, m, &settings).map_err(|e| e.to_string())?;
            let flight = ascent_core::simulate(v, &o.mission, &sampled).map_err(|e| e.to_string())?;
            Ok::<_, String>((o, flight))
        })
        .map_err(crate::refused)?;
    let mut optimal = vehicle.clone();
    optimal.file.mission = o.mission.clone();
    let verdict = ascent_core::Verdict::of(&flight, &o.mission, &ascent_core::optimize::REACHED).of_an_optimum();
    let doc = document(&optimal, &o.mission, &flight, (name, solver.rtol()), None, &verdict)?;
    let mut doc: serde_json::Value = serde_json::from_str(&doc).map_err(crate::refused)?;
    if let Some(map) = doc.as_object_mut() {
        map.insert("optimization".into(), optimization(&o));
    }
    let telemetry = columns(py, &optimal, &flight.samples)?;
    Ok((optimal, doc.to_string(), telemetry))
}

/// The optimisation's figures, under the binary's `optimization` names
/// (the core's [`Optimum::figures`]).
fn optimization(o: &Optimum) -> serde_json::Value {
    serde_json::to_value(o.figures()).unwrap_or(serde_json::Value::Null)
}
