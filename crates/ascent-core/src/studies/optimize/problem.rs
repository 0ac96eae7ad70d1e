//! The ascent as a nonlinear program, by direct shooting over the real
//! flight: the decision vector is a pitch table by time (pitch above the
//! local horizontal in the launch plane, `guidance::PitchTable`) and the last
//! stage's cut-off time (`Upper::Timed`); each evaluation flies
//! `flight::simulate_with`, the same sequencer, integrator and events as
//! `simulate`.
//!
//! The table: 90° from lift-off to the end of the vertical rise (fixed),
//! then `knots_before` knots up to the last stage's ignition, spaced as
//! (k/K)² of the span (denser early, where the pitch-over and the air shape
//! the path)
//! (with no rise, the first of them at lift-off: the pitch there is free),
//! then `knots_last` knots evenly spaced from that ignition to the cut-off
//! (they move with the cut-off, so none falls past it). Variables: the
//! knots' pitch in radians, then the cut-off time in units of
//! [`TIME_SCALE_S`].
//!
//! With a target node the thrust also yaws out of the launch plane
//! (`mission.yaw`): one yaw knot at the last stage's ignition and one at
//! each of its pitch knots, the yaw 0 at the end of the rise (or at
//! lift-off) and linear between; the yaw variables follow the pitch ones.
//!
//! The objective: −(final mass) / (the last stage's wet mass + the
//! payload). The constraints: the specific orbital energy (the orbit's
//! size, smooth through parabolic speeds, where the apoapsis is not) and
//! the semi-latus rectum (its shape), each relative to the target's — or,
//! for a circular target, the energy and the eccentricity vector's two
//! components in the plane (the periapsis radius a(1 − e) has a cone's tip
//! at e = 0, where Newton's method stalls some 100 m short); then, in
//! radians, the inclination and the node when a node is targeted (the yaw
//! moves them) and the argument of periapsis when it is targeted. Without a
//! node the inclination is the launch plane's (see [`Ascent::measure`]).

use super::path::{self, Aggregate, PathLimits};
use super::sqp::{Nlp, Point};
use crate::flight::{self, Discard, Flight, FlightError, Outcome as End};
use crate::guidance::{Guidance, PitchTable, TableAxis};
use crate::mission::{Mission, Options, Timed, Upper};
use crate::orbit::Elements;
use crate::vector::Vec3;
use crate::vehicle::Vehicle;
use std::f64::consts::FRAC_PI_2;

/// The cut-off time's unit in the decision vector, s.
pub const TIME_SCALE_S: f64 = 100.0;

/// The knots before the last stage are spaced as (k/K)^KNOT_POWER of the
/// span: denser early, where the pitch-over and the air shape the path.
pub const KNOT_POWER: f64 = 2.0;

/// Lowest pitch a knot may take, rad (−30°).
pub const MIN_PITCH_RAD: f64 = -0.5235987755982988;

/// Largest yaw a knot may take either way, rad (70°). It was 30°, which
/// held far doglegs short of their closest approach: the Saturn V to 0°
/// from the Cape ended at i 21.8° with its knots at the bound, at 70° it
/// ends at 10.7° (the shortfall then the vehicle's, not the box's).
pub const MAX_YAW_RAD: f64 = 1.2217304763960306;

/// The signed difference `a − b` of two angles, rad, in (−π, π].
pub(super) fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Why an evaluation has no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    /// The flight was refused or failed.
    Flight(FlightError),
    /// The final state has no orbit elements (zero angular momentum).
    NoElements,
}

/// What a constraint of the program holds (their order in
/// [`Point::constraints`] is [`Ascent::constraint_kinds`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// (specific energy − target's) / |target's|.
    Energy,
    /// (semi-latus rectum h²/μ − target's) / target's: with the energy, the
    /// orbit's shape, smooth in the state (the periapsis radius a(1 − e)
    /// has a cone's tip at e = 0).
    SemiLatusRectum,
    /// For a circular target, the eccentricity vector's component along
    /// the radius at the end…
    EccentricityRadial,
    /// …and along the horizontal in the orbit's plane (both smooth; the
    /// eccentricity's magnitude is not at 0).
    EccentricityTransverse,
    /// Inclination − target's, rad.
    Inclination,
    /// Longitude of the ascending node − target's, rad, in (−π, π].
    Node,
    /// Argument of periapsis − target's, rad, in (−π, π].
    PeriapsisArgument,
    /// KS(q/q_max − 1) ≤ 0: the largest dynamic pressure (an inequality).
    MaxQ,
    /// KS(q·α/limit − 1) ≤ 0: the largest q·α (an inequality).
    MaxQAlpha,
    /// KS((floor − h)/10 km) ≤ 0: the lowest altitude after the
    /// atmosphere's exit (an inequality).
    MinAltitude,
}

impl Constraint {
    /// Its name in the JSON documents (an identifier, not prose).
    pub fn key(self) -> &'static str {
        match self {
            Constraint::Energy => "energy_relative",
            Constraint::SemiLatusRectum => "semi_latus_rectum_relative",
            Constraint::EccentricityRadial => "eccentricity_radial",
            Constraint::EccentricityTransverse => "eccentricity_transverse",
            Constraint::Inclination => "inclination_rad",
            Constraint::Node => "ascending_node_rad",
            Constraint::PeriapsisArgument => "argument_of_periapsis_rad",
            Constraint::MaxQ => "max_q_ks",
            Constraint::MaxQAlpha => "max_q_alpha_ks",
            Constraint::MinAltitude => "min_altitude_ks",
        }
    }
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
    /// Yaw knots (0 without a target node).
    pub yaw_knots: usize,
    /// The last stage's full-throttle burn time, s (the cut-off's bound).
    pub burn_s: f64,
    /// The path constraints held (the last constraints, inequalities).
    pub path: PathLimits,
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
        let yaw_knots = if mission.targeting.node_rad.is_some() { knots_last + 1 } else { 0 };
        let mut lower = vec![MIN_PITCH_RAD; n];
        let mut upper = vec![FRAC_PI_2; n];
        lower.extend(std::iter::repeat_n(-MAX_YAW_RAD, yaw_knots));
        upper.extend(std::iter::repeat_n(MAX_YAW_RAD, yaw_knots));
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
            yaw_knots,
            burn_s,
            path: PathLimits::of(mission),
            lower,
            upper,
            mass_scale_kg,
        }
    }

    /// The same problem steering the plane too: yaw knots (as for a node
    /// target) and the inclination a constraint. For a target inclination
    /// the launch plane misses (the azimuth's rotation correction is an
    /// estimate; the closed loop corrects the plane, a pitch table cannot).
    pub fn with_plane(mut self) -> Self {
        if self.yaw_knots > 0 {
            return self;
        }
        let k = self.knots_last + 1;
        let n = self.knots_before + self.knots_last;
        let cut = (self.lower[n], self.upper[n]);
        self.lower.truncate(n);
        self.upper.truncate(n);
        self.lower.extend(std::iter::repeat_n(-MAX_YAW_RAD, k));
        self.upper.extend(std::iter::repeat_n(MAX_YAW_RAD, k));
        self.lower.push(cut.0);
        self.upper.push(cut.1);
        self.yaw_knots = k;
        self
    }

    /// The same problem (grid, bounds, limits) flown by `vehicle`: the
    /// vehicle with another payload, say.
    pub fn flown_by<'b>(&self, vehicle: &'b Vehicle) -> Ascent<'b>
    where
        'a: 'b,
    {
        Ascent { vehicle, ..self.clone() }
    }

    /// The knots' times after lift-off for a cut-off at `cutoff_s`.
    pub fn knot_times(&self, cutoff_s: f64) -> Vec<f64> {
        let (a, b) = (self.rise_s, self.last_ignition_s);
        // With no vertical rise the first knot is the pitch at lift-off.
        let first = usize::from(a > 0.0);
        let k_end = self.knots_before - 1 + first;
        let before = (first..=k_end).map(|k| a + (b - a) * (k as f64 / k_end.max(1) as f64).powf(KNOT_POWER));
        let last = (1..=self.knots_last).map(|k| b + (cutoff_s - b) * k as f64 / self.knots_last as f64);
        before.chain(last).collect()
    }

    /// The target is circular (both apsides the same): its eccentricity
    /// vector, not its shape, is constrained.
    fn circular(&self) -> bool {
        let t = &self.mission.target;
        t.apoapsis_altitude_m == t.periapsis_altitude_m
    }

    /// The targeted argument of periapsis, rad: none for a circular target,
    /// whose periapsis is nowhere (a file's ω kept under flags that make
    /// the target circular, say).
    pub fn periapsis_argument_rad(&self) -> Option<f64> {
        self.mission.targeting.periapsis_argument_rad.filter(|_| !self.circular())
    }

    /// The constraints' meanings, in their order.
    pub fn constraint_kinds(&self) -> Vec<Constraint> {
        let t = &self.mission.targeting;
        let mut k = if self.circular() {
            vec![Constraint::Energy, Constraint::EccentricityRadial, Constraint::EccentricityTransverse]
        } else {
            vec![Constraint::Energy, Constraint::SemiLatusRectum]
        };
        if self.yaw_knots > 0 {
            k.push(Constraint::Inclination);
        }
        if t.node_rad.is_some() {
            k.push(Constraint::Node);
        }
        if self.periapsis_argument_rad().is_some() {
            k.push(Constraint::PeriapsisArgument);
        }
        if self.path.max_q_pa.is_some() {
            k.push(Constraint::MaxQ);
        }
        if self.path.max_q_alpha_pa_rad.is_some() {
            k.push(Constraint::MaxQAlpha);
        }
        if self.path.min_altitude_m.is_some() {
            k.push(Constraint::MinAltitude);
        }
        k
    }

    /// The cut-off time of the decision vector `x`, s.
    pub fn cutoff_s(&self, x: &[f64]) -> f64 {
        x.last().copied().unwrap_or(0.0) * TIME_SCALE_S
    }

    /// The mission that `x` describes: the pitch table, the yaw table and
    /// the timed cut-off.
    pub fn mission_for(&self, x: &[f64]) -> Mission {
        let cutoff_s = self.cutoff_s(x);
        let n = self.knots_before + self.knots_last;
        let times = self.knot_times(cutoff_s);
        let mut points = if self.rise_s > 0.0 { vec![(0.0, FRAC_PI_2), (self.rise_s, FRAC_PI_2)] } else { Vec::new() };
        // Each angle is one a file can hold exactly: the radians of some
        // degrees, so that the written table (in degrees) flies these very
        // radians (a change of an ulp, far under the differences' step).
        let snap = |a: f64| a.to_degrees().to_radians();
        points.extend(times.iter().copied().zip(x.iter().copied().map(snap)));
        // Times strictly increasing (a cut-off at the ignition would give
        // knots at one time): drop any knot not past the one before it.
        points.dedup_by(|b, a| b.0 <= a.0);
        let mut m = self.mission.clone();
        m.guidance = Guidance::PitchTable(PitchTable { axis: TableAxis::Time, points });
        m.targeting.upper = Upper::Timed(Timed { cutoff_s });
        if self.yaw_knots > 0 {
            let yaw_times = &times[n - self.yaw_knots..];
            let mut yaw = vec![(self.rise_s, 0.0)];
            yaw.extend(yaw_times.iter().copied().zip(x[n..n + self.yaw_knots].iter().copied().map(snap)));
            yaw.dedup_by(|b, a| b.0 <= a.0);
            m.yaw.points = yaw;
        }
        m
    }

    /// Fly `x`.
    pub fn fly(&self, x: &[f64]) -> Result<Flight, FlightError> {
        Ok(self.fly_with_path(x)?.0)
    }

    /// Fly `x`, and aggregate its path constraints (none when the mission
    /// has none: then no telemetry is made).
    fn fly_with_path(&self, x: &[f64]) -> Result<(Flight, Vec<f64>), FlightError> {
        let m = self.mission_for(x);
        if self.path.count() == 0 {
            return Ok((flight::simulate_with(self.vehicle, &m, &self.options, &mut Discard)?, Vec::new()));
        }
        let options = Options { sample_interval_s: Some(path::SAMPLE_S), ..self.options };
        let mut sink = Aggregate::new(self.path);
        let f = flight::simulate_with(self.vehicle, &m, &options, &mut sink)?;
        Ok((f, sink.values()))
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
        let energy = (el.specific_energy_j_kg - energy_t) / energy_t.abs();
        let mut constraints = if self.circular() {
            // e = ((v² − μ/r) r − (r·v) v)/μ, resolved on the radius and the
            // in-plane horizontal.
            let rn = r.norm();
            let e = (r * (v.norm_squared() - mu / rn) - v * r.dot(&v)) / mu;
            let up = r / rn;
            let h = r.cross(&v);
            let along = h.cross(&up) / h.norm().max(f64::MIN_POSITIVE);
            vec![energy, e.dot(&up), e.dot(&along)]
        } else {
            let p_t = 2.0 * rp_t * ra_t / (rp_t + ra_t);
            vec![energy, (el.semi_latus_rectum_m - p_t) / p_t]
        };
        let targeting = &self.mission.targeting;
        if self.yaw_knots > 0 {
            // The yaw moves the plane: the inclination is a constraint too.
            let i_t = targeting.inclination_rad.unwrap_or(el.inclination_rad);
            constraints.push(el.inclination_rad - i_t);
        }
        if let Some(node) = targeting.node_rad {
            constraints.push(angle_difference(el.raan_rad, node));
        }
        if let Some(w) = self.periapsis_argument_rad() {
            constraints.push(angle_difference(el.argument_of_periapsis_rad, w));
        }
        // A flight that came down (or never lifted off) keeps its
        // propellant: its mass measures no ascent, and counted it would
        // reward crashing early with full tanks (an SQP walked the Ariane 5
        // to 0° from 11.6 t in orbit to an impact at 22 s with 652 t "left").
        // It counts as nothing in orbit, below every flight that ended in
        // space, as `tune`'s judge ranks it.
        let in_space = !matches!(f.outcome, End::Impact | End::NoLiftOff);
        let mass_kg = if in_space { f.end_mass_kg } else { 0.0 };
        Ok(Point { objective: -mass_kg / self.mass_scale_kg, constraints })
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

    fn inequalities(&self) -> usize {
        self.path.count()
    }

    fn evaluate(&self, x: &[f64]) -> Result<Point, EvalError> {
        let (f, path) = self.fly_with_path(x).map_err(EvalError::Flight)?;
        let mut point = self.measure(&f)?;
        point.constraints.extend(path);
        Ok(point)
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
    fn a_flight_that_came_down_is_worth_nothing_in_orbit_whatever_it_kept() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let a = Ascent::new(&z.vehicle, &z.mission, Options::default(), (0.0, 100.0, 4, 2), 200.0);
        let flown = flight::simulate(&z.vehicle, &z.mission, &Options::default()).unwrap();
        let good = a.measure(&flown).unwrap().objective;
        assert!(good < 0.0, "{good}");
        let mut heavy = z.vehicle.clone();
        heavy.payload_kg += 3000.0;
        let down = flight::simulate(&heavy, &z.mission, &Options::default()).unwrap();
        assert_eq!(down.outcome, Outcome::Impact);
        assert!(down.end_mass_kg > flown.end_mass_kg, "it came down heavier than the orbit's");
        assert_eq!(a.measure(&down).unwrap().objective, 0.0);
    }

    #[test]
    fn knots_follow_the_cutoff_and_start_at_lift_off_without_a_rise() {
        let z = file::load_str(file::ZMAP_TOML).unwrap();
        let a = Ascent::new(&z.vehicle, &z.mission, Options::default(), (0.0, 100.0, 4, 2), 200.0);
        // Spaced as the square of k/K before the last stage: denser early.
        let want = [0.0, 100.0 / 9.0, 400.0 / 9.0, 100.0, 200.0, 300.0];
        for (got, want) in a.knot_times(300.0).iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{got} {want}");
        }
        let b = Ascent::new(&z.vehicle, &z.mission, Options::default(), (5.0, 105.0, 4, 2), 200.0);
        assert_eq!(b.knot_times(205.0), vec![11.25, 30.0, 61.25, 105.0, 155.0, 205.0]);
        let m = b.mission_for(&[1.0, 0.9, 0.8, 0.7, 0.5, 0.2, 2.5]);
        assert_eq!(m.targeting.upper, Upper::Timed(Timed { cutoff_s: 250.0 }));
    }
}
