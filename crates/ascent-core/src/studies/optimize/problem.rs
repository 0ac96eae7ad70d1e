//! The ascent as a nonlinear program, by direct shooting over the real
//! flight: the decision vector is a pitch table by time (pitch above the
//! local horizontal in the launch plane, `guidance::PitchTable`) and the last
//! stage's cut-off time (`Upper::Timed`); each evaluation flies
//! `flight::simulate_with`, the same sequencer, integrator and events as
//! `simulate`.
//!
//! The table: 90° from lift-off to the end of the vertical rise (fixed),
//! then `knots_before` knots evenly spaced up to the last stage's ignition
//! (with no rise, the first of them at lift-off: the pitch there is free),
//! then `knots_last` knots evenly spaced from that ignition to the cut-off
//! (they move with the cut-off, so none falls past it). Variables: the
//! knots' pitch in radians, then the cut-off time in units of
//! [`TIME_SCALE_S`].
//!
//! The objective: −(final mass) / (the last stage's wet mass + the
//! payload). The constraints, each relative: the periapsis radius and the
//! specific orbital energy (the orbit's size, smooth through parabolic
//! speeds, where the apoapsis is not) against the target's. The
//! inclination is the launch plane's (see [`Ascent::measure`]).

use super::sqp::{Nlp, Point};
use crate::flight::{self, Discard, Flight, FlightError};
use crate::guidance::{Guidance, PitchTable, TableAxis};
use crate::mission::{Mission, Options, Timed, Upper};
use crate::orbit::Elements;
use crate::vector::Vec3;
use crate::vehicle::Vehicle;
use std::f64::consts::FRAC_PI_2;

/// The cut-off time's unit in the decision vector, s.
pub const TIME_SCALE_S: f64 = 100.0;

/// Lowest pitch a knot may take, rad (−30°).
pub const MIN_PITCH_RAD: f64 = -0.5235987755982988;

/// Why an evaluation has no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    /// The flight was refused or failed.
    Flight(FlightError),
    /// The final state has no orbit elements (zero angular momentum).
    NoElements,
}

/// The grid of the table and the problem's fixed data.
#[derive(Debug, Clone)]
pub struct Ascent<'a> {
    /// The vehicle flown.
    pub vehicle: &'a Vehicle,
    /// The mission: body, site, target; its guidance and upper-stage mode
    /// are replaced at each evaluation.
    pub mission: &'a Mission,
    /// The solver options each flight is flown with.
    pub options: Options,
    /// End of the vertical rise after lift-off, s.
    pub rise_s: f64,
    /// The last stage's ignition after lift-off, s.
    pub last_ignition_s: f64,
    /// Knots between the rise and the last stage's ignition.
    pub knots_before: usize,
    /// Knots over the last stage's burn.
    pub knots_last: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    mass_scale_kg: f64,
}

impl<'a> Ascent<'a> {
    /// The problem; `burn_s` is the last stage's full-throttle burn time.
    pub fn new(
        vehicle: &'a Vehicle,
        mission: &'a Mission,
        options: Options,
        grid: (f64, f64, usize, usize),
        burn_s: f64,
    ) -> Ascent<'a> {
        let (rise_s, last_ignition_s, knots_before, knots_last) = grid;
        let n = knots_before + knots_last;
        let mut lower = vec![MIN_PITCH_RAD; n];
        let mut upper = vec![FRAC_PI_2; n];
        lower.push((last_ignition_s + 1.0) / TIME_SCALE_S);
        upper.push((last_ignition_s + burn_s.max(1.0)) / TIME_SCALE_S);
        let last = vehicle.stages.last().map_or(1.0, |s| s.wet_mass());
        let mass_scale_kg = (last + vehicle.payload_kg).max(1.0);
        Ascent {
            vehicle,
            mission,
            options,
            rise_s,
            last_ignition_s,
            knots_before,
            knots_last,
            lower,
            upper,
            mass_scale_kg,
        }
    }

    /// The knots' times after lift-off for a cut-off at `cutoff_s`.
    pub fn knot_times(&self, cutoff_s: f64) -> Vec<f64> {
        let (a, b) = (self.rise_s, self.last_ignition_s);
        // With no vertical rise the first knot is the pitch at lift-off.
        let first = usize::from(a > 0.0);
        let k_end = self.knots_before - 1 + first;
        let before = (first..=k_end).map(|k| a + (b - a) * k as f64 / k_end.max(1) as f64);
        let last = (1..=self.knots_last).map(|k| b + (cutoff_s - b) * k as f64 / self.knots_last as f64);
        before.chain(last).collect()
    }

    /// The cut-off time of the decision vector `x`, s.
    pub fn cutoff_s(&self, x: &[f64]) -> f64 {
        x.last().copied().unwrap_or(0.0) * TIME_SCALE_S
    }

    /// The mission that `x` describes: the pitch table and the timed cut-off.
    pub fn mission_for(&self, x: &[f64]) -> Mission {
        let cutoff_s = self.cutoff_s(x);
        let mut points = if self.rise_s > 0.0 { vec![(0.0, FRAC_PI_2), (self.rise_s, FRAC_PI_2)] } else { Vec::new() };
        points.extend(self.knot_times(cutoff_s).into_iter().zip(x.iter().copied()));
        // Times strictly increasing (a cut-off at the ignition would give
        // knots at one time): drop any knot not past the one before it.
        points.dedup_by(|b, a| b.0 <= a.0);
        let mut m = self.mission.clone();
        m.guidance = Guidance::PitchTable(PitchTable { axis: TableAxis::Time, points });
        m.targeting.upper = Upper::Timed(Timed { cutoff_s });
        m
    }

    /// Fly `x`.
    pub fn fly(&self, x: &[f64]) -> Result<Flight, FlightError> {
        flight::simulate_with(self.vehicle, &self.mission_for(x), &self.options, &mut Discard)
    }

    /// The objective and constraints of a flight.
    pub fn measure(&self, f: &Flight) -> Result<Point, EvalError> {
        let body = &self.mission.body;
        let mu = body.mu_m3_s2;
        let r = Vec3::from(f.end_position_m);
        let v = Vec3::from(f.end_velocity_m_s);
        let el = Elements::from_state(mu, &r, &v).map_err(|_| EvalError::NoElements)?;
        let t = &self.mission.target;
        let rp_t = body.radius_m + t.periapsis_altitude_m;
        let ra_t = body.radius_m + t.apoapsis_altitude_m;
        let energy_t = -mu / (rp_t + ra_t);
        // The inclination is not a constraint: the table steers in the
        // launch plane, which the launch azimuth (solved from the target
        // inclination) fixes; pitch moves the inclination only through the
        // rotating air's drag (1e-5 rad per rad), and constraining it
        // drives the multipliers and the merit's penalty without bound.
        let constraints =
            vec![(el.periapsis_radius_m - rp_t) / rp_t, (el.specific_energy_j_kg - energy_t) / energy_t.abs()];
        Ok(Point { objective: -f.end_mass_kg / self.mass_scale_kg, constraints })
    }
}

impl Nlp for Ascent<'_> {
    type Error = EvalError;

    fn lower(&self) -> &[f64] {
        &self.lower
    }

    fn upper(&self) -> &[f64] {
        &self.upper
    }

    fn evaluate(&self, x: &[f64]) -> Result<Point, EvalError> {
        let f = self.fly(x).map_err(EvalError::Flight)?;
        self.measure(&f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::file;
    use crate::flight::{EventName, Outcome};

    #[test]
    fn the_timed_cutoff_ends_the_flight_at_its_time() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let mut m = z.mission.clone();
        m.targeting.upper = Upper::Timed(Timed { cutoff_s: 30.0 });
        let f = flight::simulate(&z.vehicle, &m, &Options::default()).unwrap();
        assert!((f.end_t_s - 30.0).abs() < 1e-9, "{}", f.end_t_s);
        assert_eq!(f.events.last().map(|e| e.name), Some(EventName::CutOff));
        assert_eq!(f.outcome, Outcome::Suborbital);
        // No circularisation, no coast: the flight ends at the cut-off.
        assert!(f.circularisation.is_none());
    }

    #[test]
    fn the_timed_mode_loads_from_the_file_and_needs_its_time() {
        let with = |upper: &str| file::ZMAP_TOML.replace("drag = false\n", &format!("drag = false\nupper = {upper}\n"));
        let f = file::load_str(&with("{ mode = \"timed\", cutoff_s = 120.5 }")).unwrap();
        assert_eq!(f.mission.targeting.upper, Upper::Timed(Timed { cutoff_s: 120.5 }));
        let e = file::load_str(&with("{ mode = \"timed\" }")).unwrap_err().to_string();
        assert!(e.contains("mission.upper: missing cutoff_s"), "{e}");
        let e = file::load_str(&with("{ mode = \"seed\", cutoff_s = 3.0 }")).unwrap_err().to_string();
        assert!(e.contains("cutoff_s belongs to mode = \"timed\""), "{e}");
        let e = file::load_str(&with("{ mode = \"timed\", cutoff_s = -3.0 }")).unwrap_err().to_string();
        assert!(e.contains("cutoff_s"), "{e}");
    }

    #[test]
    fn knots_follow_the_cutoff_and_start_at_lift_off_without_a_rise() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let a = Ascent::new(&z.vehicle, &z.mission, Options::default(), (0.0, 100.0, 4, 2), 200.0);
        assert_eq!(a.knot_times(300.0), vec![0.0, 100.0 / 3.0, 200.0 / 3.0, 100.0, 200.0, 300.0]);
        let b = Ascent::new(&z.vehicle, &z.mission, Options::default(), (5.0, 105.0, 4, 2), 200.0);
        assert_eq!(b.knot_times(205.0), vec![30.0, 55.0, 80.0, 105.0, 155.0, 205.0]);
        let m = b.mission_for(&[1.0, 0.9, 0.8, 0.7, 0.5, 0.2, 2.5]);
        assert_eq!(m.targeting.upper, Upper::Timed(Timed { cutoff_s: 250.0 }));
    }
}
