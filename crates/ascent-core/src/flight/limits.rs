//! The flight's limits: the altitude of the ground event and the number of
//! segments a flight may use. A leaf below the sequencer.

use crate::mission::Mission;
use crate::vehicle::Vehicle;

/// Altitude of the impact event, m: a millimetre below the sphere, so that a
/// pad at altitude 0 (whose computed altitude may round to −1e−9 m) is above
/// it at the start and a vehicle that sinks from the pad is caught.
pub const GROUND_M: f64 = -1e-3;

/// Largest number of telemetry samples one flight hands its sink (events'
/// rows included): the flight stops with
/// [`super::FlightError::TooManySamples`] when a sample interval asks for
/// more. Counted as the flight goes, so a short flight may sample finely
/// whatever its time limit.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Segments any flight may use before the allowance for its stages and
/// pitch-table breakpoints (see [`segment_limit`]).
pub const BASE_SEGMENTS: usize = 20_000;

/// Largest number of integration segments a flight of one stage may use
/// (kept for callers of the first API: the limit now grows with the vehicle,
/// see [`segment_limit`]).
pub const MAX_SEGMENTS: usize = BASE_SEGMENTS;

/// The largest number of segments the flight of `vehicle` on `mission` may
/// use: [`BASE_SEGMENTS`] plus 8 per stage and 2 per pitch- or yaw-table or
/// wind-profile point, so a vehicle with many stages or a long table never runs into it.
pub fn segment_limit(vehicle: &Vehicle, mission: &Mission) -> usize {
    let table = mission.guidance.law().breakpoints();
    BASE_SEGMENTS
        + 8 * vehicle.stages.len()
        + 2 * (table + mission.yaw.points.len() + mission.wind.points().len())
        + vehicle.sequence.segment_allowance()
}
