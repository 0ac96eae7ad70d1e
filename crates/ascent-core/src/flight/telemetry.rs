//! The telemetry schema: one [`Sample`] per row, its columns defined once
//! ([`COLUMNS`], [`Sample::fields`]), and the [`TelemetrySink`] that takes
//! samples as the flight makes them, so a front end can stream rows to a
//! file with memory flat in flight length.

use super::ground::{body_fixed, ground, impact_point, Track};
use super::names::{EventName, Phase};
use crate::dynamics::{flight_path_angle, Derived, Segment, State, DRAG, GRAVITY, IDEAL, STEERING};
use crate::orbit::apsides;
use crate::vector::Vec3;
use serde::Serialize;
use std::fmt;
use std::ops::ControlFlow;

/// The largest number of stages a [`StageSet`] can name: every vehicle the
/// validator accepts fits.
pub const STAGE_SET_CAPACITY: usize = 256;
const _: () = assert!(crate::vehicle::MAX_STAGES <= STAGE_SET_CAPACITY);

/// A set of stage indices (0-based), printed 1-based and joined by `+`
/// (`1+2`), empty when no stage is in it. Fixed size, no allocation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct StageSet([u64; STAGE_SET_CAPACITY / 64]);

impl StageSet {
    /// The empty set.
    pub const EMPTY: StageSet = StageSet([0; STAGE_SET_CAPACITY / 64]);

    /// Add stage `i`; false (and nothing added) when `i` is beyond the capacity.
    pub fn insert(&mut self, i: usize) -> bool {
        if i >= STAGE_SET_CAPACITY {
            return false;
        }
        self.0[i / 64] |= 1 << (i % 64);
        true
    }

    /// Whether stage `i` is in the set.
    pub fn contains(&self, i: usize) -> bool {
        i < STAGE_SET_CAPACITY && self.0[i / 64] & (1 << (i % 64)) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|w| *w == 0)
    }

    /// The stage indices in increasing order (word by word, lowest set bit
    /// first: a telemetry row prints its set without testing 256 bits).
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                if bits == 0 {
                    return None;
                }
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                Some(w * 64 + i)
            })
        })
    }
}

impl fmt::Display for StageSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, i) in self.iter().enumerate() {
            if k > 0 {
                f.write_str("+")?;
            }
            write!(f, "{}", i + 1)?;
        }
        Ok(())
    }
}

impl Serialize for StageSet {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The event a sample was taken at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SampleEvent {
    /// What happened.
    pub name: EventName,
    /// The stage concerned (0-based), if any.
    pub stage: Option<usize>,
}

impl SampleEvent {
    /// The telemetry label: `name`, or `name:stage name` when a stage is concerned.
    pub fn label(&self, stage_names: &[String]) -> String {
        match self.stage.and_then(|i| stage_names.get(i)) {
            Some(n) => format!("{}:{n}", self.name),
            None => self.name.as_str().to_string(),
        }
    }
}

/// One telemetry sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Flight phase.
    pub phase: Phase,
    /// Burning stages (printed 1-based, joined by '+'; empty when none burn).
    pub stages: StageSet,
    /// The event at this sample; `None` for periodic samples.
    pub event: Option<SampleEvent>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Altitude above the sphere, m.
    pub altitude_m: f64,
    /// Distance flown over the ground: the surface arc of the ground track
    /// from the launch site (summed between integrator step ends), m.
    pub downrange_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    /// Speed relative to the rotating surface, m/s.
    pub surface_speed_m_s: f64,
    /// Radial (vertical) speed, m/s.
    pub vertical_speed_m_s: f64,
    /// Inertial flight-path angle above the local horizontal, deg.
    pub flight_path_angle_deg: f64,
    /// Thrust direction above the local horizontal, deg (NaN when the engines are off).
    pub pitch_deg: f64,
    /// Throttle in [0, 1].
    pub throttle: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Drag force magnitude, N.
    pub drag_n: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Non-gravitational (sensed) acceleration, in g0.
    pub acceleration_g: f64,
    /// Keplerian apoapsis altitude, m (infinite when open).
    pub apoapsis_altitude_m: f64,
    /// Keplerian periapsis altitude, m.
    pub periapsis_altitude_m: f64,
    /// Ideal Δv spent so far, m/s.
    pub dv_ideal_m_s: f64,
    /// Gravity loss so far, m/s.
    pub loss_gravity_m_s: f64,
    /// Drag loss so far, m/s.
    pub loss_drag_m_s: f64,
    /// Steering loss so far, m/s.
    pub loss_steering_m_s: f64,
    /// Position x (inertial), m.
    pub x_m: f64,
    /// Position y, m.
    pub y_m: f64,
    /// Position z, m.
    pub z_m: f64,
    /// Velocity x (inertial), m/s.
    pub vx_m_s: f64,
    /// Velocity y, m/s.
    pub vy_m_s: f64,
    /// Velocity z, m/s.
    pub vz_m_s: f64,
    /// ideal − (speed change + losses) so far, m/s: zero to integration accuracy.
    pub dv_residual_m_s: f64,
    /// Inertial speed gained since the start, m/s.
    pub speed_change_m_s: f64,
    /// Mach number: air-relative speed (the surface-relative one without a
    /// wind) over the local speed of sound (0 outside the atmosphere).
    pub mach: f64,
    /// Speed of sound of the atmosphere model here, m/s (0 outside the atmosphere).
    pub speed_of_sound_m_s: f64,
    /// Latitude of the point below the vehicle, deg (north positive; a sphere).
    pub latitude_deg: f64,
    /// East longitude on the rotating body, deg, in [−180, 180).
    pub longitude_deg: f64,
    /// Heading of the ground-relative velocity, deg clockwise from north (NaN: not moving over the ground).
    pub heading_deg: f64,
    /// Horizontal ground-relative speed, m/s.
    pub ground_speed_m_s: f64,
    /// Great-circle distance over the surface from the (rotating) launch
    /// site, m: what `downrange_m` was before it became the distance flown.
    pub great_circle_range_m: f64,
    /// Latitude of the vacuum instantaneous impact point, deg (NaN when the coast never comes down).
    pub iip_latitude_deg: f64,
    /// East longitude of the vacuum instantaneous impact point, deg, in [−180, 180) (NaN likewise).
    pub iip_longitude_deg: f64,
    /// Great-circle distance from the launch site to the vacuum impact point, m (NaN likewise).
    pub iip_range_m: f64,
    /// The angle of attack α between the thrust and the air-relative
    /// velocity (the wind's too), rad: what the path constraints' q·α
    /// measures; NaN without thrust, without air or below
    /// [`super::ALPHA_MIN_SPEED_M_S`] (not a CSV column).
    pub alpha_rad: f64,
}

/// Number of telemetry columns.
pub const COLUMN_COUNT: usize = 41;

/// The cells of a row before its numbers (see [`Sample::numbers`]): time,
/// phase, stages and event.
pub const LEADING_COLUMNS: usize = 4;

/// The telemetry columns, in order, units in the names: the one definition
/// the CSV header (and any other tabular export) is written from.
pub const COLUMNS: [&str; COLUMN_COUNT] = [
    "t_s",
    "phase",
    "stages",
    "event",
    "mass_kg",
    "altitude_m",
    "downrange_m",
    "speed_m_s",
    "surface_speed_m_s",
    "vertical_speed_m_s",
    "flight_path_angle_deg",
    "pitch_deg",
    "throttle",
    "thrust_n",
    "drag_n",
    "dynamic_pressure_pa",
    "acceleration_g",
    "apoapsis_altitude_m",
    "periapsis_altitude_m",
    "dv_ideal_m_s",
    "loss_gravity_m_s",
    "loss_drag_m_s",
    "loss_steering_m_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "dv_residual_m_s",
    "speed_change_m_s",
    // Appended (never reordered): columns after this line came later.
    "mach",
    "speed_of_sound_m_s",
    "latitude_deg",
    "longitude_deg",
    "heading_deg",
    "ground_speed_m_s",
    "great_circle_range_m",
    "iip_latitude_deg",
    "iip_longitude_deg",
    "iip_range_m",
];

/// One cell of a telemetry row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A number in SI units (NaN: not applicable).
    Number(f64),
    /// The flight phase.
    Phase(Phase),
    /// The burning stages.
    Stages(StageSet),
    /// The event at the sample, if any.
    Event(Option<SampleEvent>),
}

impl Sample {
    /// The row's cells, in the order of [`COLUMNS`].
    pub fn cells(&self) -> [Cell; COLUMN_COUNT] {
        let numbers = self.numbers();
        std::array::from_fn(|i| match i {
            0 => Cell::Number(self.t_s),
            1 => Cell::Phase(self.phase),
            2 => Cell::Stages(self.stages),
            3 => Cell::Event(self.event),
            _ => Cell::Number(numbers[i - LEADING_COLUMNS]),
        })
    }

    /// The numbers of the row after its first [`LEADING_COLUMNS`] cells (time,
    /// phase, stages, event), in the order of [`COLUMNS`]: what a writer
    /// needs without building the [`Cell`] array (about 1.3 KiB) per row.
    pub fn numbers(&self) -> [f64; COLUMN_COUNT - LEADING_COLUMNS] {
        [
            self.mass_kg,
            self.altitude_m,
            self.downrange_m,
            self.speed_m_s,
            self.surface_speed_m_s,
            self.vertical_speed_m_s,
            self.flight_path_angle_deg,
            self.pitch_deg,
            self.throttle,
            self.thrust_n,
            self.drag_n,
            self.dynamic_pressure_pa,
            self.acceleration_g,
            self.apoapsis_altitude_m,
            self.periapsis_altitude_m,
            self.dv_ideal_m_s,
            self.loss_gravity_m_s,
            self.loss_drag_m_s,
            self.loss_steering_m_s,
            self.x_m,
            self.y_m,
            self.z_m,
            self.vx_m_s,
            self.vy_m_s,
            self.vz_m_s,
            self.dv_residual_m_s,
            self.speed_change_m_s,
            self.mach,
            self.speed_of_sound_m_s,
            self.latitude_deg,
            self.longitude_deg,
            self.heading_deg,
            self.ground_speed_m_s,
            self.great_circle_range_m,
            self.iip_latitude_deg,
            self.iip_longitude_deg,
            self.iip_range_m,
        ]
    }
}

/// Takes telemetry samples, in time order, as the flight makes them.
///
/// Return [`ControlFlow::Break`] to stop the flight (a write failed, say):
/// the flight then ends with [`super::FlightError::TelemetryStopped`] and the
/// sink keeps its own reason.
pub trait TelemetrySink {
    /// One sample.
    fn sample(&mut self, s: &Sample) -> ControlFlow<()>;
    /// Whether the samples need their ground-track fields: `downrange_m`,
    /// `great_circle_range_m`, the latitude, longitude, heading and ground
    /// speed, and the vacuum impact point (`iip_*`). The default is yes. A
    /// sink that says no (the optimiser's path constraints, which look at q
    /// and α only) gets them as NaN, and the flight skips their cost (a
    /// fifth of an optimiser's flight); the flight's own summary and events
    /// keep them either way.
    fn ground_track(&self) -> bool {
        true
    }
}

/// Collects every sample.
impl TelemetrySink for Vec<Sample> {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        self.push(s.clone());
        ControlFlow::Continue(())
    }
}

/// Any closure over a sample.
impl<F: FnMut(&Sample) -> ControlFlow<()>> TelemetrySink for F {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        self(s)
    }
}

/// Discards every sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl TelemetrySink for Discard {
    fn sample(&mut self, _: &Sample) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// What a sample needs beyond the state: the flight's fixed frame of reference.
#[derive(Debug, Clone)]
pub(super) struct Frame {
    /// Launch site's unit up vector at t = 0 (it turns with the body).
    pub site0: Vec3,
    /// Inertial speed at t = 0, m/s.
    pub v_start: f64,
    /// The site's east longitude, rad.
    pub longitude0_rad: f64,
    /// The ground track so far (moved on at every accepted step's end).
    pub track: Track,
    /// The body-fixed unit vectors below the vehicle at the site and every
    /// accepted step's end, when kept (drop zones: their cross-range).
    pub trace: Option<Vec<Vec3>>,
    /// Whether the samples get their ground-track fields
    /// ([`TelemetrySink::ground_track`]); NaN when not.
    pub sample_ground: bool,
}

impl Frame {
    /// The frame of a flight from the site `site0` (its up vector at t = 0).
    pub(super) fn new(site0: Vec3, v_start: f64, longitude0_rad: f64) -> Frame {
        Frame { site0, v_start, longitude0_rad, track: Track::new(site0), trace: None, sample_ground: true }
    }

    /// Keep the ground track's points from now on (the site first).
    pub(super) fn keep_trace(&mut self) {
        self.trace = Some(vec![self.site0]);
    }

    /// Move the ground track on to the state `y` at `t` (an accepted step's end).
    pub(super) fn step_end(&mut self, seg: &Segment, t: f64, y: &State) {
        let r = Vec3::new(y[0], y[1], y[2]);
        self.track.advance(seg.omega, &seg.figure, t, &r);
        if let Some(trace) = &mut self.trace {
            let u = body_fixed(seg.omega, t, &r);
            if u.iter().all(|x| x.is_finite()) && trace.len() < 1_000_000 {
                trace.push(u);
            }
        }
    }

    /// Where the state `y` is over the ground at `t`.
    pub(super) fn ground(&self, seg: &Segment, t: f64, y: &State) -> super::ground::Ground {
        let (r, v) = (Vec3::new(y[0], y[1], y[2]), Vec3::new(y[3], y[4], y[5]));
        let flown = self.track.at(seg.omega, &seg.figure, t, &r);
        ground(&seg.figure, (seg.omega, self.longitude0_rad), t, (&r, &v), flown)
    }

    /// The vacuum instantaneous impact point of the state `y` at `t`.
    pub(super) fn impact(&self, seg: &Segment, t: f64, y: &State) -> Option<super::ground::ImpactPoint> {
        let (r, v) = (Vec3::new(y[0], y[1], y[2]), Vec3::new(y[3], y[4], y[5]));
        impact_point((seg.mu(), &seg.figure, seg.omega), (self.longitude0_rad, &self.site0), t, (&r, &v))
    }
}

/// The sample of the state `y` at `t` in segment `seg`.
pub(super) fn make_sample(
    seg: &Segment,
    t: f64,
    y: &State,
    phase: Phase,
    stages: StageSet,
    event: Option<SampleEvent>,
    frame: &Frame,
) -> Sample {
    let d: Derived = seg.derive(t, y);
    let up = d.r / d.rn;
    let (rp, ra) = {
        let energy = 0.5 * d.v.norm_squared() - seg.mu() / d.rn;
        apsides(energy, d.r.cross(&d.v).norm(), seg.mu())
    };
    let (downrange, g, iip) = if frame.sample_ground {
        let site0 = frame.site0;
        let (s, c) = (seg.omega * t).sin_cos();
        let site = Vec3::new(c * site0.x - s * site0.y, s * site0.x + c * site0.y, site0.z);
        (super::ground::surface_distance(&seg.figure, &up, &site), frame.ground(seg, t, y), frame.impact(seg, t, y))
    } else {
        (f64::NAN, super::ground::Ground::UNKNOWN, None)
    };
    let pitch = if d.thrust_n > 0.0 { d.direction.dot(&up).clamp(-1.0, 1.0).asin().to_degrees() } else { f64::NAN };
    let speed = d.v.norm();
    let speed_change = speed - frame.v_start;
    Sample {
        t_s: t,
        phase,
        stages,
        event,
        mass_kg: d.mass_kg,
        altitude_m: d.altitude_m,
        downrange_m: g.downrange_m,
        speed_m_s: speed,
        surface_speed_m_s: (d.v - seg.surface_velocity(&d.r)).norm(),
        vertical_speed_m_s: d.v.dot(&up),
        flight_path_angle_deg: flight_path_angle(&d.r, &d.v).to_degrees(),
        pitch_deg: pitch,
        throttle: d.throttle,
        thrust_n: d.thrust_n,
        drag_n: d.drag.norm(),
        dynamic_pressure_pa: d.q,
        acceleration_g: ((d.direction * d.thrust_n + d.drag) / d.mass_kg).norm() / crate::body::G0,
        apoapsis_altitude_m: ra - seg.radius_m,
        periapsis_altitude_m: rp - seg.radius_m,
        dv_ideal_m_s: y[IDEAL],
        loss_gravity_m_s: y[GRAVITY],
        loss_drag_m_s: y[DRAG],
        loss_steering_m_s: y[STEERING],
        x_m: d.r.x,
        y_m: d.r.y,
        z_m: d.r.z,
        vx_m_s: d.v.x,
        vy_m_s: d.v.y,
        vz_m_s: d.v.z,
        dv_residual_m_s: y[IDEAL] - (speed_change + y[GRAVITY] + y[DRAG] + y[STEERING]),
        speed_change_m_s: speed_change,
        mach: d.mach,
        speed_of_sound_m_s: d.speed_of_sound_m_s,
        latitude_deg: g.latitude_deg,
        longitude_deg: g.longitude_deg,
        heading_deg: g.heading_deg.unwrap_or(f64::NAN),
        ground_speed_m_s: g.ground_speed_m_s,
        great_circle_range_m: downrange,
        iip_latitude_deg: iip.map_or(f64::NAN, |p| p.latitude_deg),
        iip_longitude_deg: iip.map_or(f64::NAN, |p| p.longitude_deg),
        iip_range_m: iip.map_or(f64::NAN, |p| p.range_m),
        alpha_rad: if d.thrust_n > 0.0 && d.density > 0.0 && d.v_rel.norm() > super::ALPHA_MIN_SPEED_M_S {
            d.direction.cross(&d.v_rel).norm().atan2(d.direction.dot(&d.v_rel))
        } else {
            f64::NAN
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_sets_print_one_based() {
        let mut s = StageSet::EMPTY;
        assert_eq!(s.to_string(), "");
        s.insert(0);
        s.insert(2);
        s.insert(200);
        assert_eq!(s.to_string(), "1+3+201");
        assert!(!s.insert(STAGE_SET_CAPACITY));
        assert!(s.contains(200) && !s.contains(1));
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![0, 2, 200]);
        let mut all = StageSet::EMPTY;
        for i in 0..STAGE_SET_CAPACITY {
            all.insert(i);
        }
        assert!(all.iter().eq(0..STAGE_SET_CAPACITY));
    }

    #[test]
    fn columns_and_fields_agree() {
        let names: std::collections::HashSet<_> = COLUMNS.iter().collect();
        assert_eq!(names.len(), COLUMN_COUNT, "column names are unique");
    }
}
