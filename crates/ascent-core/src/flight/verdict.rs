//! Whether a flight reached its mission's target, what it missed, and the
//! mode that would reach it ([`Verdict`]): one judgement for every command
//! (`simulate`, `tune`, `optimize`, `payload` and the Python bindings), so
//! that the same flight is "reached" or not whichever door asked.
//!
//! The target is the mission's: both apsides, and, where the mission names
//! them, the inclination, the longitude of the ascending node and the
//! argument of periapsis (not for a circular target, where it is undefined);
//! and every path constraint the mission declares held (the flight's
//! [`super::PathReport`]), as `tune`, `optimize` and `payload` judge.

use super::path::{PathConstraint, PathStatus};
use super::report::{FinalOrbit, Flight, Outcome};
use crate::guidance::Upper;
use crate::mission::Mission;
use serde::Serialize;
use std::f64::consts::TAU;

/// The largest miss of each apsis that counts as reached by default, m
/// (`tune`'s `--tolerance`, `simulate`'s and the optimiser's).
pub const APSIS_TOLERANCE_M: f64 = 1000.0;

/// How close counts as reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerances {
    /// Largest miss of each apsis, m (`tune`'s `--tolerance`, 1 km by default).
    pub apsis_m: f64,
    /// Largest miss of the inclination, deg.
    pub inclination_deg: f64,
    /// Largest miss of the longitude of the ascending node, deg.
    pub node_deg: f64,
    /// Largest miss of the argument of periapsis, deg.
    pub periapsis_argument_deg: f64,
}

impl Default for Tolerances {
    /// 1 km on each apsis, 0.05° on the inclination, the node and the
    /// argument of periapsis: what `tune` judges by.
    fn default() -> Self {
        Tolerances { apsis_m: APSIS_TOLERANCE_M, inclination_deg: 0.05, node_deg: 0.05, periapsis_argument_deg: 0.05 }
    }
}

impl Tolerances {
    /// Check every tolerance is a positive finite number (an apsis's
    /// `tolerance`, the angles' `inclination_tolerance`, …).
    pub fn validate(&self) -> Result<(), crate::mission::MissionError> {
        let fields = [
            ("tolerance", self.apsis_m, "must be a positive finite distance"),
            ("inclination_tolerance", self.inclination_deg, "must be a positive finite angle"),
            ("node_tolerance", self.node_deg, "must be a positive finite angle"),
            ("periapsis_argument_tolerance", self.periapsis_argument_deg, "must be a positive finite angle"),
        ];
        for (field, value, reason) in fields {
            if !(value.is_finite() && value > 0.0) {
                return Err(crate::mission::MissionError::OutOfRange {
                    field,
                    value,
                    problem: crate::mission::Problem::Rule(reason.into()),
                });
            }
        }
        Ok(())
    }
}

/// One part of the target missed (serialised with a kebab-case `kind` tag).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Unmet {
    /// The flight did not end in orbit: nothing else can be judged.
    Outcome {
        /// How it ended.
        outcome: Outcome,
    },
    /// The apoapsis is off by more than the tolerance.
    Apoapsis {
        /// Final minus target, m.
        miss_m: f64,
        /// The tolerance, m.
        tolerance_m: f64,
    },
    /// The periapsis is off by more than the tolerance.
    Periapsis {
        /// Final minus target, m.
        miss_m: f64,
        /// The tolerance, m.
        tolerance_m: f64,
    },
    /// The inclination is off by more than the tolerance.
    Inclination {
        /// Final minus target, deg.
        miss_deg: f64,
        /// The tolerance, deg.
        tolerance_deg: f64,
    },
    /// The longitude of the ascending node is off by more than the tolerance.
    Node {
        /// Final minus target, deg, in (−180, 180].
        miss_deg: f64,
        /// The tolerance, deg.
        tolerance_deg: f64,
    },
    /// The argument of periapsis is off by more than the tolerance.
    PeriapsisArgument {
        /// Final minus target, deg, in (−180, 180].
        miss_deg: f64,
        /// The tolerance, deg.
        tolerance_deg: f64,
    },
    /// A path constraint the mission declares is broken (its check in the
    /// flight's `path`).
    Path {
        /// Which.
        constraint: PathConstraint,
        /// The flight's value, in the check's unit.
        value: f64,
        /// Its limit.
        limit: f64,
    },
}

/// What would reach a target the flown mode missed (kebab-case names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Remedy {
    /// The closed-loop upper stage (`--upper closed-loop`): it steers to both
    /// apsides and the plane in one burn, where the seed's sequence cuts off
    /// on the apoapsis alone and flies the launch plane.
    ClosedLoop,
    /// The optimal ascent (`ascent optimize`): every element the mission
    /// names, the node and the plane change by yaw included, within the
    /// path constraints.
    Optimize,
    /// Another ascent or less payload: the flight did not reach orbit
    /// (`ascent optimize` flies the best ascent with this payload, `ascent
    /// payload` finds the most the vehicle carries to the target).
    AscentOrPayload,
    /// Less payload: the optimal ascent did not reach orbit with this one
    /// (`ascent payload` finds the most the vehicle carries to the target).
    LessPayload,
}

impl Remedy {
    /// What to run, in a sentence's words.
    pub fn advice(self) -> &'static str {
        match self {
            Remedy::ClosedLoop => "`--upper closed-loop` steers to both apsides and the plane (or `ascent optimize`)",
            Remedy::Optimize => "`ascent optimize` flies to every element of the target within the path constraints",
            Remedy::LessPayload => "`ascent payload` finds the most this vehicle carries to the target",
            Remedy::AscentOrPayload => {
                "`ascent optimize` flies the best ascent with this payload, `ascent payload` finds the most this vehicle carries to the target"
            }
        }
    }
}

/// The judgement of a flight against its mission's target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Every part of the target within its tolerance, in orbit.
    pub reached: bool,
    /// What was missed, in the order apoapsis, periapsis, inclination,
    /// node, argument of periapsis, then each path constraint broken (or
    /// only the outcome, short of orbit).
    pub unmet: Vec<Unmet>,
    /// The mode that would reach it (`None` when reached).
    pub remedy: Option<Remedy>,
    /// The tolerances judged by.
    pub tolerances: Tolerances,
}

impl Verdict {
    /// `f` (flown on `mission`) against the mission's target.
    ///
    /// ```
    /// use ascent_core::{Tolerances, Verdict};
    /// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
    /// let f = ascent_core::simulate(&z.vehicle, &z.mission, &Default::default())?;
    /// // The seed's sequence overshoots the 80 km apoapsis by about 17 km.
    /// let v = Verdict::of(&f, &z.mission, &Tolerances::default());
    /// assert!(!v.reached && v.remedy.is_some());
    /// assert!(Verdict::of(&f, &z.mission, &Tolerances { apsis_m: 20e3, ..Default::default() }).reached);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn of(f: &Flight, mission: &Mission, tolerances: &Tolerances) -> Verdict {
        // Short of orbit the outcome says it all (a fall through the air
        // breaks every path limit on the way down).
        let unmet =
            match (f.outcome, &f.final_orbit) {
                (Outcome::Orbit, Some(o)) => {
                    let mut unmet = orbit_unmet(o, mission, tolerances);
                    unmet.extend(f.path.checks.iter().filter(|c| c.status == PathStatus::Violated).map(|c| {
                        Unmet::Path { constraint: c.constraint, value: c.value.unwrap_or(f64::NAN), limit: c.limit }
                    }));
                    unmet
                }
                (outcome, _) => vec![Unmet::Outcome { outcome }],
            };
        let remedy = remedy(&unmet, mission);
        Verdict { reached: unmet.is_empty(), unmet, remedy, tolerances: *tolerances }
    }

    /// The verdict of an optimum (`ascent optimize`'s flight): the optimiser
    /// is not its own remedy. Short of orbit it is less payload; a miss it
    /// ended with has none to name (the optimiser's own end says why).
    pub fn of_an_optimum(mut self) -> Verdict {
        self.remedy = match self.remedy {
            Some(Remedy::AscentOrPayload) => Some(Remedy::LessPayload),
            Some(Remedy::LessPayload) => Some(Remedy::LessPayload),
            _ => None,
        };
        self
    }

    /// One line for a summary: "target reached", or "target not reached: "
    /// and [`Verdict::missed`].
    pub fn sentence(&self) -> String {
        if self.reached {
            return "target reached".to_string();
        }
        let mut s = format!("target not reached: {}", self.missed());
        if let Some(r) = self.remedy {
            s.push_str("; ");
            s.push_str(r.advice());
        }
        s
    }

    /// What was missed, in words ("" when reached).
    pub fn missed(&self) -> String {
        let parts: Vec<String> = self.unmet.iter().map(describe).collect();
        parts.join(", ")
    }
}

/// The parts of the target an orbit misses.
fn orbit_unmet(o: &FinalOrbit, mission: &Mission, tol: &Tolerances) -> Vec<Unmet> {
    let t = &mission.target;
    let mut out = Vec::new();
    let apsis = |got: f64, want: f64| {
        let miss = got - want;
        (!within(miss, tol.apsis_m)).then_some(miss)
    };
    if let Some(miss_m) = apsis(o.apoapsis_altitude_m, t.apoapsis_altitude_m) {
        out.push(Unmet::Apoapsis { miss_m, tolerance_m: tol.apsis_m });
    }
    if let Some(miss_m) = apsis(o.periapsis_altitude_m, t.periapsis_altitude_m) {
        out.push(Unmet::Periapsis { miss_m, tolerance_m: tol.apsis_m });
    }
    let targeting = &mission.targeting;
    if let Some(i) = targeting.inclination_rad {
        let miss_deg = o.inclination_deg - i.to_degrees();
        if !within(miss_deg, tol.inclination_deg) {
            out.push(Unmet::Inclination { miss_deg, tolerance_deg: tol.inclination_deg });
        }
    }
    if let Some(node) = targeting.node_rad {
        let miss_deg = angle_miss_deg(o.ascending_node_deg, node);
        if !within(miss_deg, tol.node_deg) {
            out.push(Unmet::Node { miss_deg, tolerance_deg: tol.node_deg });
        }
    }
    let circular = t.apoapsis_altitude_m == t.periapsis_altitude_m;
    if let Some(w) = targeting.periapsis_argument_rad.filter(|_| !circular) {
        let miss_deg = angle_miss_deg(o.argument_of_periapsis_deg, w);
        if !within(miss_deg, tol.periapsis_argument_deg) {
            out.push(Unmet::PeriapsisArgument { miss_deg, tolerance_deg: tol.periapsis_argument_deg });
        }
    }
    out
}

/// |`miss`| ≤ `tolerance` (false for a NaN: a miss never measured is no hit).
fn within(miss: f64, tolerance: f64) -> bool {
    miss.abs() <= tolerance
}

/// `got_deg` − `want_rad`, deg, wrapped into (−180, 180].
fn angle_miss_deg(got_deg: f64, want_rad: f64) -> f64 {
    let d = (got_deg.to_radians() - want_rad).rem_euclid(TAU);
    (if d > std::f64::consts::PI { d - TAU } else { d }).to_degrees()
}

/// The mode that would reach what `unmet` lists, flown on `mission`.
fn remedy(unmet: &[Unmet], mission: &Mission) -> Option<Remedy> {
    let first = unmet.first()?;
    if matches!(first, Unmet::Outcome { .. }) {
        return Some(Remedy::AscentOrPayload);
    }
    // Only the optimal ascent steers to the node and the argument of
    // periapsis and holds the path constraints; the closed loop reaches the
    // apsides and the plane. With a parking orbit the optimiser flies the
    // ascent to it (the transfer is the closed loop's, after the same
    // coast): it mends the ascent's misses, not an argument of periapsis,
    // which the coast places; for that alone nothing here names a mode.
    let beyond_the_loop =
        unmet.iter().any(|u| matches!(u, Unmet::Node { .. } | Unmet::PeriapsisArgument { .. } | Unmet::Path { .. }));
    let only_the_perigee = unmet.iter().all(|u| matches!(u, Unmet::PeriapsisArgument { .. }));
    match mission.targeting.upper {
        Upper::Seed if !beyond_the_loop => Some(Remedy::ClosedLoop),
        _ if mission.targeting.parking.is_some() && only_the_perigee => None,
        _ => Some(Remedy::Optimize),
    }
}

/// One unmet part in words.
fn describe(u: &Unmet) -> String {
    match *u {
        Unmet::Outcome { outcome } => format!("the flight ended {} (not in orbit)", outcome_words(outcome)),
        Unmet::Apoapsis { miss_m, tolerance_m } => {
            format!("apoapsis {:+.2} km (tolerance {:.2} km)", miss_m / 1e3, tolerance_m / 1e3)
        }
        Unmet::Periapsis { miss_m, tolerance_m } => {
            format!("periapsis {:+.2} km (tolerance {:.2} km)", miss_m / 1e3, tolerance_m / 1e3)
        }
        Unmet::Inclination { miss_deg, tolerance_deg } => {
            format!("inclination {miss_deg:+.3} deg (tolerance {tolerance_deg:.3} deg)")
        }
        Unmet::Node { miss_deg, tolerance_deg } => {
            format!("ascending node {miss_deg:+.3} deg (tolerance {tolerance_deg:.3} deg)")
        }
        Unmet::PeriapsisArgument { miss_deg, tolerance_deg } => {
            format!("argument of periapsis {miss_deg:+.3} deg (tolerance {tolerance_deg:.3} deg)")
        }
        Unmet::Path { constraint, .. } => format!("{} broken (the Path block)", path_words(constraint)),
    }
}

/// A path constraint, as a phrase.
fn path_words(c: PathConstraint) -> &'static str {
    match c {
        PathConstraint::MaxQ => "max q",
        PathConstraint::MaxQAlpha => "max q*alpha",
        PathConstraint::MaxAcceleration => "max sensed acceleration",
        PathConstraint::MinAltitude => "the lowest altitude after the exit",
        PathConstraint::VerticalRise => "the vertical rise",
    }
}

/// How a flight ended, as a phrase.
fn outcome_words(o: Outcome) -> &'static str {
    match o {
        Outcome::Orbit => "in orbit",
        Outcome::Suborbital => "suborbital",
        Outcome::Impact => "in an impact",
        Outcome::OutOfPropellant => "out of propellant",
        Outcome::Escape => "on an escape trajectory",
        Outcome::TimeLimit => "at the time limit",
        Outcome::NoLiftOff => "on the pad (no lift-off)",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zmap() -> crate::VehicleFile {
        crate::load_str(crate::ZMAP_TOML).expect("the embedded vehicle loads")
    }

    /// The Z-MAP with 3 t more payload: it comes down short of orbit.
    fn too_heavy() -> (crate::VehicleFile, Flight) {
        let z = zmap();
        let mut v = z.vehicle.clone();
        v.payload_kg += 3000.0;
        let f = crate::simulate(&v, &z.mission, &Default::default()).expect("it flies");
        (z, f)
    }

    #[test]
    fn the_seed_flight_misses_its_apoapsis_and_is_told_the_closed_loop() {
        let z = zmap();
        let f = crate::simulate(&z.vehicle, &z.mission, &Default::default()).expect("it flies");
        let v = Verdict::of(&f, &z.mission, &Tolerances::default());
        assert!(!v.reached);
        assert!(matches!(v.unmet[..], [Unmet::Apoapsis { miss_m, .. }] if (miss_m - 17_073.0).abs() < 10.0));
        assert_eq!(v.remedy, Some(Remedy::ClosedLoop));
        assert!(v
            .sentence()
            .starts_with("target not reached: apoapsis +17.07 km (tolerance 1.00 km); `--upper closed-loop`"));
    }

    #[test]
    fn a_plane_and_a_node_missed_are_named_and_only_the_optimiser_reaches_a_node() {
        let z = zmap();
        let f = crate::simulate(&z.vehicle, &z.mission, &Default::default()).expect("it flies");
        let o = f.final_orbit.expect("an orbit");
        let mut m = z.mission.clone();
        m.targeting.inclination_rad = Some((o.inclination_deg + 0.5).to_radians());
        let tol = Tolerances { apsis_m: 20e3, ..Default::default() };
        let v = Verdict::of(&f, &m, &tol);
        assert!(matches!(v.unmet[..], [Unmet::Inclination { miss_deg, .. }] if (miss_deg + 0.5).abs() < 1e-9));
        assert_eq!(v.remedy, Some(Remedy::ClosedLoop));
        // The node 359.99° away is 0.01° off, within the tolerance: wrapped.
        m.targeting.inclination_rad = Some(o.inclination_deg.to_radians());
        m.targeting.node_rad = Some((o.ascending_node_deg - 359.99).to_radians());
        assert!(Verdict::of(&f, &m, &tol).reached);
        m.targeting.node_rad = Some((o.ascending_node_deg + 10.0).to_radians());
        let v = Verdict::of(&f, &m, &tol);
        assert!(matches!(v.unmet[..], [Unmet::Node { miss_deg, .. }] if (miss_deg + 10.0).abs() < 1e-9));
        assert_eq!(v.remedy, Some(Remedy::Optimize));
    }

    #[test]
    fn a_flight_short_of_orbit_is_told_another_ascent_or_less_payload_and_nan_never_passes() {
        let (z, f) = too_heavy();
        assert_ne!(f.outcome, Outcome::Orbit);
        let verdict = Verdict::of(&f, &z.mission, &Tolerances::default());
        assert_eq!(verdict.unmet, vec![Unmet::Outcome { outcome: f.outcome }]);
        assert_eq!(verdict.remedy, Some(Remedy::AscentOrPayload));
        let z = zmap();
        let mut f = crate::simulate(&z.vehicle, &z.mission, &Default::default()).expect("it flies");
        if let Some(o) = f.final_orbit.as_mut() {
            o.periapsis_altitude_m = f64::NAN;
        }
        let v = Verdict::of(&f, &z.mission, &Tolerances { apsis_m: 1e9, ..Default::default() });
        assert!(!v.reached, "a NaN apsis is a miss");
    }

    #[test]
    fn an_optimum_is_not_told_to_optimise() {
        let (z, f) = too_heavy();
        let verdict = Verdict::of(&f, &z.mission, &Tolerances::default()).of_an_optimum();
        assert_eq!(verdict.remedy, Some(Remedy::LessPayload));
        assert!(!verdict.sentence().contains("ascent optimize"), "{}", verdict.sentence());
        let f = crate::simulate(&z.vehicle, &z.mission, &Default::default()).expect("it flies");
        let verdict = Verdict::of(&f, &z.mission, &Tolerances::default()).of_an_optimum();
        assert_eq!(verdict.remedy, None);
        assert_eq!(verdict.sentence(), "target not reached: apoapsis +17.07 km (tolerance 1.00 km)");
    }

    #[test]
    fn a_broken_path_constraint_is_unmet_and_told_the_optimiser() {
        let z = zmap();
        let mut m = z.mission.clone();
        // The seed's flight peaks at 121 kPa: 50 kPa is broken.
        m.path.max_q_pa = Some(50e3);
        let f = crate::simulate(&z.vehicle, &m, &Default::default()).expect("it flies");
        let v = Verdict::of(&f, &m, &Tolerances { apsis_m: 20e3, ..Default::default() });
        assert!(
            matches!(v.unmet[..], [Unmet::Path { constraint: PathConstraint::MaxQ, value, limit }]
            if value > limit && limit == 50e3),
            "{:?}",
            v.unmet
        );
        assert_eq!(v.remedy, Some(Remedy::Optimize), "the closed loop holds no path constraint");
        assert!(v.sentence().contains("max q broken"), "{}", v.sentence());
    }

    #[test]
    fn a_tolerance_must_be_positive_and_finite() {
        assert!(Tolerances::default().validate().is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Tolerances { apsis_m: bad, ..Default::default() }.validate().unwrap_err();
            assert!(e.to_string().contains("tolerance"), "{e}");
            let e = Tolerances { node_deg: bad, ..Default::default() }.validate().unwrap_err();
            assert!(e.to_string().contains("node_tolerance"), "{e}");
        }
    }

    #[test]
    fn angles_wrap_into_the_half_open_circle() {
        assert!((angle_miss_deg(359.0, 1f64.to_radians()) + 2.0).abs() < 1e-9);
        assert!((angle_miss_deg(1.0, 359f64.to_radians()) - 2.0).abs() < 1e-9);
        assert!((angle_miss_deg(180.0, 0.0) - 180.0).abs() < 1e-9);
    }
}
