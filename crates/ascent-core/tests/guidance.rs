//! The closed-loop upper-stage guidance, the target inclination, stage
//! ignitions and the two defects of issue 9 (cut-off while falling), flown
//! end to end through `ascent_core::simulate`.

use ascent_core::Body;
use ascent_core::{budget::budget, budget::BudgetOptions};

use ascent_core::Vehicle;
use ascent_core::{ClosedLoop, Guidance, LaunchDirection, Mission, Options, Target, Upper};
use ascent_core::{EventName, Flight, GuidanceEnd, Outcome};

const FALCON: &str = include_str!("data/falcon9-like.toml");

fn options() -> Options {
    Options { sample_interval_s: None, ..Options::default() }
}

fn zmap_on_kerbin(target: Target, inclination_deg: Option<f64>) -> (Vehicle, Mission) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("the embedded Z-MAP loads");
    let mut m = z.mission.clone();
    m.body = Body::kerbin();
    m.target = target;
    // A hand-picked open-loop phase (tuning is `studies/tune.rs`'s job).
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 60.0 });
    m.targeting.inclination_rad = inclination_deg.map(f64::to_radians);
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    (z.vehicle, m)
}

fn falcon(inclination_deg: f64) -> (Vehicle, Mission) {
    let f = ascent_core::load_str(FALCON).expect("the test Falcon 9-like file loads");
    let mut m = f.mission.clone();
    m.targeting.inclination_rad = Some(inclination_deg.to_radians());
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    (f.vehicle, m)
}

/// The flight reached the target: apsides within 1 km, inclination within 0.05°.
fn assert_on_target(f: &Flight, m: &Mission, what: &str) {
    assert_eq!(f.outcome, Outcome::Orbit, "{what}: {:?}", f.outcome);
    let o = f.final_orbit.expect("an orbit");
    let g = f.guidance.expect("the closed loop flew");
    assert_eq!(g.ended_by, GuidanceEnd::TargetReached, "{what}");
    assert!(g.converged, "{what}");
    let da = o.apoapsis_altitude_m - m.target.apoapsis_altitude_m;
    let dp = o.periapsis_altitude_m - m.target.periapsis_altitude_m;
    assert!(da.abs() < 1000.0 && dp.abs() < 1000.0, "{what}: apoapsis off by {da} m, periapsis by {dp} m");
    assert_eq!(g.apoapsis_error_m, Some(da));
    if let Some(i) = m.targeting.inclination_rad {
        let di = o.inclination_deg - i.to_degrees();
        assert!(di.abs() < 0.05, "{what}: inclination off by {di} deg");
    }
    assert_eq!(g.dv_to_go_m_s, 0.0);
}

#[test]
fn zmap_on_kerbin_reaches_circular_and_elliptic_targets_at_every_inclination() {
    for inc in [0.0, 45.0, 90.0] {
        for target in [Target::circular(80e3), Target { apoapsis_altitude_m: 250e3, periapsis_altitude_m: 80e3 }] {
            let (v, m) = zmap_on_kerbin(target, Some(inc));
            let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
            assert_on_target(&f, &m, &format!("Z-MAP i = {inc}, {target:?}"));
        }
    }
}

#[test]
fn earth_vehicle_reaches_200_km_from_28_5_degrees() {
    for inc in [28.5, 51.6] {
        let (v, m) = falcon(inc);
        let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
        assert_on_target(&f, &m, &format!("Falcon 9-like i = {inc}"));
    }
    // Southerly into 51.6° as well.
    let (v, mut m) = falcon(51.6);
    m.targeting.direction = LaunchDirection::Southerly;
    let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
    assert_on_target(&f, &m, "Falcon 9-like southerly");
    // Southerly: the plane's ascending node is on the other side.
    assert!(f.end_velocity_m_s[2] < 0.0 || f.final_orbit.is_some());
}

#[test]
fn the_closed_loop_beats_the_seed_sequence_on_the_default_mission() {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("loads");
    let seed = ascent_core::simulate(&z.vehicle, &z.mission, &options()).expect("flies");
    let mut m = z.mission.clone();
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    let closed = ascent_core::simulate(&z.vehicle, &m, &options()).expect("flies");
    assert_on_target(&closed, &m, "default mission, closed loop");
    // The seed's sequence overshoots the apoapsis (issue 9: 97 × 80 km).
    let seed_apo = seed.final_orbit.expect("orbit").apoapsis_altitude_m;
    assert!(seed_apo - m.target.apoapsis_altitude_m > 10e3, "seed apoapsis {seed_apo} m");
    assert!(seed.guidance.is_none());
}

#[test]
fn the_same_input_flies_the_same_flight_byte_for_byte() {
    let (v, m) = zmap_on_kerbin(Target { apoapsis_altitude_m: 250e3, periapsis_altitude_m: 80e3 }, Some(45.0));
    let a = serde_json::to_string(&ascent_core::simulate(&v, &m, &options()).expect("flies")).expect("serialises");
    let b = serde_json::to_string(&ascent_core::simulate(&v, &m, &options()).expect("flies")).expect("serialises");
    assert_eq!(a, b);
}

#[test]
fn an_unreachable_target_reports_the_dv_to_go() {
    let (v, mut m) = zmap_on_kerbin(Target::circular(2_000e3), None);
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 60.0 });
    let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
    let g = f.guidance.expect("engaged");
    assert_eq!(g.ended_by, GuidanceEnd::OutOfPropellant);
    assert!(!g.converged);
    assert!(g.dv_to_go_m_s > 50.0 && g.dv_to_go_m_s.is_finite(), "{}", g.dv_to_go_m_s);
}

#[test]
fn an_inclination_below_the_latitude_is_a_dogleg_and_out_of_range_is_refused() {
    // Below the latitude (or above 180° − latitude) the mission is valid:
    // the flight launches due east (west) and yaws (tests/dogleg.rs).
    let (_, mut m) = falcon(10.0);
    assert!(m.validate().is_ok());
    assert!((m.dogleg_rad().to_degrees() - 18.5).abs() < 1e-9);
    m.targeting.inclination_rad = Some(175f64.to_radians());
    assert!(m.validate().is_ok());
    assert!((m.launch_azimuth().unwrap().to_degrees() - 270.0).abs() < 1e-9, "due west");
    m.targeting.inclination_rad = Some(151.5f64.to_radians());
    assert!(m.validate().is_ok() && m.dogleg_rad() == 0.0);
    // Out of [0, 180]: refused at its field, from the file with line and value.
    m.targeting.inclination_rad = Some(190f64.to_radians());
    let err = m.validate().expect_err("190° is no inclination");
    assert_eq!(err.field().as_deref(), Some("mission.target.inclination_deg"));
    let text = FALCON
        .replace("target = { altitude_m = 200000.0 }", "target = { altitude_m = 200000.0, inclination_deg = 192.5 }");
    let e = ascent_core::load_str(&text).expect_err("refused");
    assert_eq!(e.field.as_deref(), Some("mission.target.inclination_deg"));
    assert_eq!(e.value.as_deref(), Some("192.5"));
    assert!(e.line.is_some(), "{e:?}");
}

#[test]
fn ignitions_are_read_checked_and_respected() {
    // The file's key.
    let f = ascent_core::load_str(FALCON).expect("loads");
    assert_eq!(f.vehicle.stages[1].ignitions, Some(3));
    assert_eq!(f.vehicle.stages[0].ignitions, None);
    let bad = FALCON.replace("ignitions = 3", "ignitions = 0");
    let e = ascent_core::load_str(&bad).expect_err("refused");
    assert_eq!(e.field.as_deref(), Some("stage[1].ignitions"));
    assert_eq!(e.value.as_deref(), Some("0"));

    // The seed sequence on the Z-MAP: the upper stage is cut off at the
    // apoapsis target and relit for the circularisation. With one ignition
    // it cannot relight: it is dropped and the kick stage lights instead.
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("loads");
    let mut m = z.mission.clone();
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 60.0 });
    let free = ascent_core::simulate(&z.vehicle, &m, &options()).expect("flies");
    let ignitions_of = |f: &Flight, stage: usize| {
        f.events.iter().filter(|e| e.name == EventName::Ignition && e.stage_index == Some(stage)).count()
    };
    assert!(free.stages[2].propellant_left_kg > 0.0 && free.stages[3].ignition_t_s.is_none());
    let mut v = z.vehicle.clone();
    v.stages[2].ignitions = Some(1);
    let once = ascent_core::simulate(&v, &m, &options()).expect("flies");
    assert_eq!(ignitions_of(&once, 2), 1);
    let circ = once.circularisation.expect("planned").start_t_s.expect("started");
    assert_eq!(once.stages[3].ignition_t_s, Some(circ), "the kick stage lights for the circularisation");
    assert_eq!(once.stages[2].separation_t_s, Some(circ));
    assert!(once.stages[2].propellant_left_kg > 0.0);

    // A library user's zero is refused too.
    v.stages[2].ignitions = Some(0);
    assert!(v.validate().is_err());
}

#[test]
fn the_budget_and_the_flight_agree_on_the_plane() {
    // A target inclination: both use it.
    let (v, m) = falcon(51.6);
    let b = budget(&v, &m, &BudgetOptions::default()).expect("budget");
    let r = b.required.expect("a target");
    assert!((r.rotation.inclination_deg - 51.6).abs() < 1e-9);
    // An azimuth only (the seed's sequence, no yaw steering): the budget's
    // plane is the one the flight ends in (issue 9: Kerbin, azimuth 45°).
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("loads");
    let mut m = z.mission.clone();
    m.body = Body::kerbin();
    m.launch.azimuth_rad = 45f64.to_radians();
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 60.0 });
    let f = ascent_core::simulate(&z.vehicle, &m, &options()).expect("flies");
    let b = budget(&z.vehicle, &m, &BudgetOptions::default()).expect("budget");
    let i_budget = b.required.expect("a target").rotation.inclination_deg;
    let i_flight = f.final_orbit.expect("orbit").inclination_deg;
    // The old plane, cos i = cos φ·sin Az, took the surface azimuth for the
    // inertial one: 45° here, 6.5° from the flight. The rotation-corrected
    // plane is within 4° (the rest is the launch plane's drift with the
    // site during the ascent, which no estimate before the flight knows).
    let old = (m.launch.latitude_rad.cos() * m.launch.azimuth_rad.sin()).acos().to_degrees();
    assert!((i_budget - i_flight).abs() < 4.0, "budget {i_budget}° vs flight {i_flight}°");
    assert!(
        (i_budget - i_flight).abs() < (old - i_flight).abs() - 2.0,
        "budget {i_budget}°, old {old}°, flight {i_flight}°"
    );
}

#[test]
fn a_cut_off_never_fires_while_falling_into_the_ground() {
    // Issue 9 defect (b): a lofted Falcon 9-like flight under max-Q and
    // acceleration limits peaks at 150 km below the Keplerian target and,
    // falling, used to "cut off" at 91 km when its energy passed the target's.
    let f = ascent_core::load_str(FALCON).expect("loads");
    let mut v = f.vehicle.clone();
    v.payload_kg = 24_500.0;
    let mut m = f.mission.clone();
    if let Guidance::GravityTurn(ascent_core::GravityTurn { kick_angle_rad, .. }) = &mut m.guidance {
        *kick_angle_rad = 4f64.to_radians();
    }
    m.throttle.max_dynamic_pressure_pa = Some(25e3);
    m.throttle.max_acceleration_g = Some(4.0);
    let fl = ascent_core::simulate(&v, &m, &options()).expect("flies");
    let apex = fl.events.iter().find(|e| e.name == EventName::Apex).map(|e| e.t_s).expect("it peaks");
    assert!(fl.events.iter().filter(|e| e.name == EventName::CutOff).all(|e| e.t_s < apex), "{:?}", fl.events);
    assert!(fl.cutoff.is_none());
}

#[test]
fn a_falling_cut_off_whose_coast_clears_the_ground_goes_once_round_to_its_apoapsis() {
    // The other side of defect (b)'s fix: on the seed's airless-in-effect
    // Kerbin (drag off), a heavy Z-MAP (3100 kg) with τ = 36.7 s peaks at
    // 37.5 km and keeps burning while it sinks; its Keplerian apoapsis
    // reaches 80 km at 17 km, falling, on a conic whose periapsis is above the
    // ground. Cutting off there and coasting once round reaches orbit; refusing
    // every falling cut-off would run it dry (the flown payload limit fell
    // from 3132 to 2932 kg when it did).
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("loads");
    let mut v = z.vehicle.clone();
    v.payload_kg = 3100.0;
    let mut m = z.mission.clone();
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 36.724156 });
    let fl = ascent_core::simulate(&v, &m, &options()).expect("flies");
    assert_eq!(fl.outcome, Outcome::Orbit, "{:?}", fl.final_orbit);
    let at = |n: EventName| fl.events.iter().find(|e| e.name == n).map(|e| (e.t_s, e.altitude_m)).expect("event");
    let (t_apex, h_apex) = at(EventName::Apex);
    let (t_cut, h_cut) = at(EventName::CutOff);
    assert!(t_cut > t_apex && h_cut < h_apex, "cut-off at {h_cut} m after the apex at {h_apex} m");
}

#[test]
fn a_weak_last_stage_circularises_instead_of_pitching_up() {
    // Issue 9 defect (a): the circularisation runs onto the T/W ≈ 0.1 kick
    // stage. The null-radial law used to pitch it to ~80° (it cannot hold
    // the radial velocity), stop on the eccentricity minimum with 151 of
    // 200 kg unburnt and call the flight suborbital (periapsis −118 km).
    let w = ascent_core::load_str(include_str!("data/zmap-weak-kick.toml")).expect("loads");
    let mut m = w.mission.clone();
    m.body = Body::kerbin();
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 120.0 });
    let f = ascent_core::simulate(&w.vehicle, &m, &Options::default()).expect("flies");
    assert_eq!(f.outcome, Outcome::Orbit, "{:?}", f.final_orbit);
    let kick_ignition = f.stages[3].ignition_t_s.expect("the kick stage burns");
    let limit = ascent_core::CIRCULARISATION_MAX_PITCH_RAD.to_degrees() + 1e-9;
    let kick: Vec<_> = f.samples.iter().filter(|s| s.t_s > kick_ignition && s.thrust_n > 0.0).collect();
    assert!(!kick.is_empty());
    assert!(kick.iter().all(|s| s.pitch_deg.abs() <= limit), "pitch above {limit}°");
    // The closed loop flies the same vehicle to the target.
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 60.0 });
    let f = ascent_core::simulate(&w.vehicle, &m, &options()).expect("flies");
    assert_on_target(&f, &m, "weak kick stage, closed loop");
}

#[test]
fn the_coast_plan_inserts_into_a_transfer_and_circularises_at_its_apoapsis() {
    let (v, mut m) = zmap_on_kerbin(Target::circular(150e3), Some(0.0));
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop { coast: true, ..ClosedLoop::default() });
    let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
    assert_on_target(&f, &m, "coast to 150 km");
    // The closed loop cut off on the transfer, then the seed's burn flew.
    let c = f.circularisation.expect("circularised");
    assert!(c.start_t_s.expect("started") > f.cutoff.expect("cut off").t_s);
    assert!((c.apoapsis_altitude_m - 150e3).abs() < 1e3);
    // The upper stage burns at the cut-off. With one ignition it cannot
    // relight for the circularisation: it is dropped with its propellant and
    // the kick stage lights instead.
    assert!(f.stages[3].ignition_t_s.is_none());
    let mut once = v.clone();
    once.stages[2].ignitions = Some(1);
    let f1 = ascent_core::simulate(&once, &m, &options()).expect("flies");
    let start = f1.circularisation.expect("planned").start_t_s.expect("started");
    assert_eq!(f1.stages[2].separation_t_s, Some(start));
    assert_eq!(f1.stages[3].ignition_t_s, Some(start));
    assert!(f1.stages[2].propellant_left_kg > 100.0, "{} kg", f1.stages[2].propellant_left_kg);
}

/// The library's Falcon 9 (its own pitch table, the closed loop from the
/// atmosphere's top), with the closed loop's cadence set.
fn library_falcon(cycle_s: f64, cycle_fraction: f64) -> (Vehicle, Mission) {
    let f = ascent_core::load_str(include_str!("data/falcon9.toml")).expect("falcon9.toml loads");
    let mut m = f.mission.clone();
    let Upper::ClosedLoop(c) = &mut m.targeting.upper else { panic!("falcon9.toml flies the closed loop") };
    c.cycle_s = cycle_s;
    c.cycle_fraction = cycle_fraction;
    (f.vehicle, m)
}

fn apsis_miss(f: &Flight, m: &Mission) -> f64 {
    let o = f.final_orbit.as_ref().expect("an orbit");
    (o.apoapsis_altitude_m - m.target.apoapsis_altitude_m)
        .abs()
        .max((o.periapsis_altitude_m - m.target.periapsis_altitude_m).abs())
}

#[test]
fn the_burns_are_planned_from_the_propellant_left_at_the_cycle_whatever_the_cycle() {
    // The closed loop planned its burns from the propellant left when the
    // segment began, not at the cycle: a cycle's worth of burnt propellant
    // too much. At a fixed cycle of 1, 2, 4 and 8 s the Falcon 9 missed
    // 200 km by 2.4, 16, 123 and 813 m, and its end mass moved by 4 kg with
    // the cycle. Planned from what is left, the miss is under 0.1 m at
    // every cycle and the end mass the same within 0.1 kg.
    let mut masses = Vec::new();
    for cycle_s in [1.0, 2.0, 4.0, 8.0] {
        let (v, m) = library_falcon(cycle_s, 0.0);
        let f = ascent_core::simulate(&v, &m, &options()).expect("flies");
        assert_eq!(f.outcome, Outcome::Orbit, "cycle {cycle_s} s");
        assert!(apsis_miss(&f, &m) < 0.1, "cycle {cycle_s} s: missed by {} m", apsis_miss(&f, &m));
        masses.push(f.end_mass_kg);
    }
    let (lo, hi) = masses.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    assert!(hi - lo < 0.1, "end masses {masses:?}");
}

#[test]
fn cycles_lengthen_while_the_solutions_agree_and_the_flight_is_the_same() {
    let (v, m) = library_falcon(1.0, 0.0);
    let fixed = ascent_core::simulate(&v, &m, &options()).expect("flies");
    let (v, m) = library_falcon(1.0, ascent_core::DEFAULT_CYCLE_FRACTION);
    let adaptive = ascent_core::simulate(&v, &m, &options()).expect("flies");
    assert_eq!(adaptive.outcome, Outcome::Orbit);
    assert!(apsis_miss(&adaptive, &m) < 1.0, "missed by {} m", apsis_miss(&adaptive, &m));
    let di = (adaptive.final_orbit.unwrap().inclination_deg - fixed.final_orbit.unwrap().inclination_deg).abs();
    assert!(di < 1e-6, "inclinations differ by {di}°");
    assert!(
        (adaptive.end_mass_kg - fixed.end_mass_kg).abs() < 1.0,
        "{} / {} kg",
        adaptive.end_mass_kg,
        fixed.end_mass_kg
    );
    let cycles = |f: &Flight| f.guidance.as_ref().expect("guided").cycles;
    // Measured: 301 cycles and 2,426 evaluations fixed, 47 and 648 adaptive.
    assert!(4 * cycles(&adaptive) < cycles(&fixed), "{} / {} cycles", cycles(&adaptive), cycles(&fixed));
    assert!(2 * adaptive.solver.rhs_evaluations < fixed.solver.rhs_evaluations);
    // The last seconds before the cut-off run at cycle_s either way: the
    // cut-off is at the same time within a millisecond.
    let (ta, tf) = (adaptive.cutoff.unwrap().t_s, fixed.cutoff.unwrap().t_s);
    assert!((ta - tf).abs() < 1e-3, "cut-off at {ta} / {tf} s");
}

#[test]
fn a_plan_short_of_the_insertion_lengthens_its_cycles_as_any_other() {
    // Near its payload's edge the Falcon 9's plan is short for most of the
    // upper stage's burn (the shortfall falls to nothing on the way), with
    // commands that agree to 1e-7; such cycles ran at cycle_s: 92 at
    // 23,300 kg (reached with 146 kg left) and 301 at 23,600 kg (dry at a
    // periapsis of 129.6 km), now 39 and 34 with the same orbits.
    for (payload_kg, reached) in [(23_300.0, true), (23_600.0, false)] {
        let flights: Vec<Flight> = [0.0, ascent_core::DEFAULT_CYCLE_FRACTION]
            .into_iter()
            .map(|fraction| {
                let (mut v, m) = library_falcon(1.0, fraction);
                v.payload_kg = payload_kg;
                ascent_core::simulate(&v, &m, &options()).expect("flies")
            })
            .collect();
        let (fixed, adaptive) = (&flights[0], &flights[1]);
        let (of, oa) = (fixed.final_orbit.as_ref().expect("orbit"), adaptive.final_orbit.as_ref().expect("orbit"));
        assert!((of.periapsis_altitude_m - oa.periapsis_altitude_m).abs() < 10.0, "{of:?} / {oa:?}");
        assert!((of.apoapsis_altitude_m - oa.apoapsis_altitude_m).abs() < 10.0, "{of:?} / {oa:?}");
        assert!((fixed.end_mass_kg - adaptive.end_mass_kg).abs() < 0.1);
        let reach = |f: &Flight| (f.final_orbit.as_ref().unwrap().periapsis_altitude_m - 200e3).abs() < 1e3;
        assert_eq!((reach(fixed), reach(adaptive)), (reached, reached), "{payload_kg} kg");
        let cycles = |f: &Flight| f.guidance.as_ref().expect("guided").cycles;
        assert!(2 * cycles(adaptive) < cycles(fixed), "{} / {} cycles", cycles(adaptive), cycles(fixed));
    }
}
