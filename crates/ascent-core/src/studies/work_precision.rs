//! Work–precision of the integrators on a whole flight: final-state error
//! against a tight reference flight, versus right-hand-side evaluations.

use super::ExperimentError;
use crate::flight;
use crate::integrate::Method;
use crate::mission::{Mission, Options};
use crate::vector::Vec3;
use crate::vehicle::Vehicle;
use serde::Serialize;

/// One point of a work–precision study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkPrecisionPoint {
    /// The method.
    pub method: Method,
    /// Relative tolerance (adaptive method; the default for RK4).
    pub rtol: f64,
    /// Right-hand-side evaluations of the whole flight.
    pub rhs_evaluations: u64,
    /// |r − r_ref| / |r_ref| at the end of the flight.
    pub position_error: f64,
    /// |v − v_ref| / |v_ref| at the end.
    pub velocity_error: f64,
    /// |t_end − t_ref|, s.
    pub end_time_error_s: f64,
}

/// Fly `vehicle` on `mission` once per case (method and tolerance; the
/// tolerance is ignored by RK4, whose step is in the method), without
/// telemetry, and measure the final state's error against a reference flight
/// flown by Dormand–Prince at `reference_rtol`. The flight ends on a located
/// event, so the error includes where that event was found.
pub fn work_precision(
    vehicle: &Vehicle,
    mission: &Mission,
    cases: &[(Method, f64)],
    reference_rtol: f64,
) -> Result<Vec<WorkPrecisionPoint>, ExperimentError> {
    let base = Options { sample_interval_s: None, ..Options::default() };
    let state = |f: &flight::Flight| {
        let [x, y, z] = f.end_position_m;
        let [vx, vy, vz] = f.end_velocity_m_s;
        (Vec3::new(x, y, z), Vec3::new(vx, vy, vz))
    };
    let reference = flight::simulate(vehicle, mission, &Options { rtol: reference_rtol, ..base })?;
    let (r_ref, v_ref) = state(&reference);
    let mut out = Vec::new();
    for &(method, rtol) in cases {
        let f = flight::simulate(vehicle, mission, &Options { method, rtol, ..base })?;
        let (r, v) = state(&f);
        out.push(WorkPrecisionPoint {
            method,
            rtol,
            rhs_evaluations: f.solver.rhs_evaluations,
            position_error: (r - r_ref).norm() / r_ref.norm(),
            velocity_error: (v - v_ref).norm() / v_ref.norm(),
            end_time_error_s: (f.end_t_s - reference.end_t_s).abs(),
        });
    }
    Ok(out)
}
