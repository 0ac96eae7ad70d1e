//! `sweep` and `montecarlo`: the core's batch API (every flight on the
//! core's worker threads, the GIL released), the rows gathered column by
//! column under the names of the binary's per-flight CSV.

use crate::flight::Solver;
use crate::vehicle::Vehicle;
use ascent_core::batch::{self, Axis, CampaignRow, FieldPath, FlightNumbers, Grid, MonteCarlo, Variants};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ops::ControlFlow;

/// The numeric columns of a row after its inputs, as in the CSV.
pub const NUMBER_COLUMNS: [&str; 10] = [
    "apoapsis_m",
    "periapsis_m",
    "inclination_deg",
    "eccentricity",
    "dv_ideal_m_s",
    "gravity_loss_m_s",
    "drag_loss_m_s",
    "steering_loss_m_s",
    "propellant_left_kg",
    "flight_time_s",
];

fn numbers(n: &FlightNumbers) -> [f64; 10] {
    [
        n.apoapsis_m,
        n.periapsis_m,
        n.inclination_deg,
        n.eccentricity,
        n.dv_ideal_m_s,
        n.gravity_loss_m_s,
        n.drag_loss_m_s,
        n.steering_loss_m_s,
        n.propellant_left_kg,
        n.flight_time_s,
    ]
}

/// The rows of a batch, column by column.
#[derive(Default)]
struct Rows {
    index: Vec<u64>,
    inputs: Vec<Vec<f64>>,
    outcome: Vec<&'static str>,
    reason: Vec<String>,
    numbers: Vec<Vec<f64>>,
}

impl Rows {
    fn new(fields: usize, capacity: usize) -> Rows {
        Rows {
            index: Vec::with_capacity(capacity),
            inputs: (0..fields).map(|_| Vec::with_capacity(capacity)).collect(),
            outcome: Vec::with_capacity(capacity),
            reason: Vec::with_capacity(capacity),
            numbers: (0..NUMBER_COLUMNS.len()).map(|_| Vec::with_capacity(capacity)).collect(),
        }
    }

    fn push(&mut self, row: &CampaignRow<'_>) -> ControlFlow<()> {
        self.index.push(row.index);
        for (column, &x) in self.inputs.iter_mut().zip(row.inputs) {
            column.push(x);
        }
        self.outcome.push(row.outcome.name());
        self.reason.push(row.outcome.reason().unwrap_or("").to_string());
        let xs = row.numbers.as_ref().map_or([f64::NAN; 10], numbers);
        for (column, x) in self.numbers.iter_mut().zip(xs) {
            column.push(x);
        }
        ControlFlow::Continue(())
    }

    fn into_dict<'py>(self, py: Python<'py>, fields: &[FieldPath]) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("index", PyArray1::from_vec(py, self.index))?;
        for (f, column) in fields.iter().zip(self.inputs) {
            out.set_item(f.as_str(), PyArray1::from_vec(py, column))?;
        }
        out.set_item("outcome", self.outcome)?;
        out.set_item("reason", self.reason)?;
        for (name, column) in NUMBER_COLUMNS.iter().zip(self.numbers) {
            out.set_item(name, PyArray1::from_vec(py, column))?;
        }
        Ok(out)
    }
}

/// Fly flights `range` (all when `None`) of `variants` on `threads` threads.
fn fly<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    variants: &dyn Variants,
    solver: &Solver,
    threads: usize,
    range: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let (options, _) = solver.options()?;
    let (start, stop) = range.unwrap_or((0, variants.len()));
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let capacity = usize::try_from(stop.saturating_sub(start)).unwrap_or(usize::MAX).min(1 << 20);
    let mut rows = Rows::new(variants.fields().len(), capacity);
    py.detach(|| batch::run(v, m, &options, variants, start..stop, threads, &mut |row| rows.push(row)))
        .map_err(crate::refused)?;
    rows.into_dict(py, variants.fields())
}

/// A grid sweep: `axes` is (field, start, stop, n) per axis, the last axis
/// varying fastest.
#[pyfunction]
#[pyo3(signature = (vehicle, axes, solver, threads, range=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    axes: Vec<(String, f64, f64, u64)>,
    solver: Solver,
    threads: usize,
    range: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let mut fields = Vec::with_capacity(axes.len());
    let mut ranges = Vec::with_capacity(axes.len());
    for (field, start, stop, n) in axes {
        fields.push(FieldPath::resolve(&field, v, m).map_err(crate::refused)?);
        ranges.push(Axis { start, stop, n });
    }
    let grid = Grid::new(fields, ranges).map_err(crate::refused)?;
    fly(py, vehicle, &grid, &solver, threads, range)
}

/// A Monte Carlo campaign of `n` flights drawing the dispersions file
/// `text` (named `source` in messages) under `seed`.
#[pyfunction]
#[pyo3(signature = (vehicle, text, source, seed, n, solver, threads, range=None))]
#[allow(clippy::too_many_arguments)]
pub fn montecarlo<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    text: &str,
    source: &str,
    seed: u64,
    n: u64,
    solver: Solver,
    threads: usize,
    range: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let (v, m) = (&vehicle.file.vehicle, &vehicle.file.mission);
    let dispersions = batch::load_dispersions(text, v, m).map_err(|e| crate::load_error(py, source, &e))?;
    let mc = MonteCarlo::new(dispersions, seed, n).map_err(crate::refused)?;
    fly(py, vehicle, &mc, &solver, threads, range)
}
