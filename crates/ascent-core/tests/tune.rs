//! Tuning of the atmospheric phase (`studies::tune`): convergence on the
//! Z-MAP on `kerbin-seed` (drag off) and on `kerbin` (drag on; the seed's
//! 5.14 m and a slim 1.25 m variant), each program; the knife-edge gravity
//! turn of a Falcon 9–like vehicle; determinism; the tuned mission flying the
//! same flight with telemetry on; the unreachable target's shortfall; the
//! rejection bounds; bad options.

use ascent_core::Outcome;
use ascent_core::Vehicle;
use ascent_core::VehicleFile;
use ascent_core::{tune, tune::ShortfallBasis, tune::TuneError, tune::TuneOptions, tune::Tuning};
use ascent_core::{Guidance, KickTrigger, Mission, Options, TableAxis, Target};

fn zmap() -> VehicleFile {
    ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap()
}

/// The Z-MAP on `kerbin` (rotating) with drag on, of diameter `d_m`.
fn zmap_on_kerbin(d_m: f64) -> (Vehicle, Mission) {
    let z = zmap();
    let mut v = z.vehicle.clone();
    v.aero.reference_area_m2 = std::f64::consts::PI * d_m * d_m / 4.0;
    let mut m = z.mission.clone();
    m.body = z.body("kerbin", true).unwrap();
    m.drag = true;
    (v, m)
}

fn run(v: &Vehicle, m: &Mission) -> Tuning {
    tune::tune(v, m, &TuneOptions::default()).unwrap()
}

/// Reached, within the tolerance, in orbit, and the report agrees with the flight.
fn assert_reached(t: &Tuning, m: &Mission) {
    assert!(t.reached, "not reached: {:?} {:?}", t.miss, t.shortfall);
    assert!(t.shortfall.is_none());
    assert_eq!(t.flight.outcome, Outcome::Orbit);
    let o = t.flight.final_orbit.unwrap();
    let da = o.apoapsis_altitude_m - m.target.apoapsis_altitude_m;
    let dp = o.periapsis_altitude_m - m.target.periapsis_altitude_m;
    assert!(da.abs() <= 1000.0 && dp.abs() <= 1000.0, "{da} {dp}");
    assert!((t.miss.apoapsis_m - da).abs() < 1e-6 && (t.miss.periapsis_m - dp).abs() < 1e-6);
    assert!(t.flights_flown <= TuneOptions::default().max_flights);
    assert_eq!(t.propellant_left_kg, tune::propellant_left_kg(&t.flight));
}

fn propellant_after(v: &Vehicle, m: &Mission) -> (Outcome, f64) {
    let f = ascent_core::simulate(v, m, &Options { sample_interval_s: None, ..Options::default() }).unwrap();
    (f.outcome, tune::propellant_left_kg(&f))
}

#[test]
fn the_zmap_on_kerbin_seed_converges_with_more_propellant_than_the_seeds_tau() {
    let z = zmap();
    let t = run(&z.vehicle, &z.mission);
    assert_reached(&t, &z.mission);
    assert_eq!(t.parameters.len(), 1);
    assert_eq!(t.parameters[0].name, "tau_s");
    let Guidance::Exponential(ascent_core::Exponential { tau_s }) = t.mission.guidance else {
        panic!("{:?}", t.mission.guidance)
    };
    assert_eq!(tau_s, t.parameters[0].value);
    // The seed's τ = 170 s overshoots to 97 km with 205.6 kg left (5.6 in the
    // upper stage, the kick stage untouched); issue 9's hand-picked τ = 40 s
    // reaches 80.7 × 79.4 km with 597.7 kg. The tune must beat both.
    let (_, seed) = propellant_after(&z.vehicle, &z.mission);
    let mut hand = z.mission.clone();
    hand.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 40.0 });
    let (_, by_hand) = propellant_after(&z.vehicle, &hand);
    assert!(t.propellant_left_kg > by_hand && by_hand > seed, "{} {by_hand} {seed}", t.propellant_left_kg);
    // Everything else flies as given.
    let mut back = t.mission.clone();
    back.guidance = z.mission.guidance.clone();
    assert_eq!(back, z.mission);
}

#[test]
fn the_zmap_on_kerbin_seed_converges_with_a_gravity_turn_and_a_pitch_table() {
    let z = zmap();
    let mut m = z.mission.clone();
    m.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
        trigger: KickTrigger::Speed(50.0),
        kick_angle_rad: 5f64.to_radians(),
    });
    let t = run(&z.vehicle, &m);
    assert_reached(&t, &m);
    let names: Vec<&str> = t.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["kick_speed_m_s", "kick_angle_deg"]);
    m.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
        trigger: KickTrigger::Altitude(1000.0),
        kick_angle_rad: 5f64.to_radians(),
    });
    let t = run(&z.vehicle, &m);
    assert_reached(&t, &m);
    assert_eq!(t.parameters[0].name, "kick_altitude_m");
    let xs = [0.0, 5000.0, 15000.0, 30000.0, 60000.0];
    m.guidance = Guidance::PitchTable(ascent_core::PitchTable {
        axis: TableAxis::Altitude,
        points: xs.iter().map(|&x| (x, 1.0)).collect(),
    });
    let t = run(&z.vehicle, &m);
    assert_reached(&t, &m);
    assert_eq!(t.parameters.len(), 5);
    let Guidance::PitchTable(ascent_core::PitchTable { points, .. }) = &t.mission.guidance else { panic!() };
    // The abscissae are kept; the pitches are the tuned values.
    for ((p, &x), par) in points.iter().zip(&xs).zip(&t.parameters) {
        assert_eq!(p.0, x);
        assert_eq!(p.1, par.value.to_radians());
        assert!((0.0..=90.0).contains(&par.value));
    }
}

#[test]
fn the_slim_zmap_on_kerbin_with_drag_converges() {
    let (v, m) = zmap_on_kerbin(1.25);
    let t = run(&v, &m);
    assert_reached(&t, &m);
    let mut turn = m.clone();
    turn.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
        trigger: KickTrigger::Speed(50.0),
        kick_angle_rad: 5f64.to_radians(),
    });
    let t = run(&v, &turn);
    assert_reached(&t, &turn);
}

#[test]
fn the_seeds_fat_zmap_on_kerbin_with_drag_is_answered_with_a_shortfall() {
    // The seed's 5.14 m diameter on kerbin with drag: no program reaches
    // 80 km; each answer is a shortfall from the best flight's end state.
    let (v, m) = zmap_on_kerbin(5.14);
    let t = run(&v, &m);
    assert!(!t.reached);
    let s = t.shortfall.unwrap();
    assert_eq!(s.basis, ShortfallBasis::EndState);
    // The best flight is one that ended in space (a flight that fell back
    // with propellant left ranks below every one that did: its propellant
    // cannot be spent any more). Kerbin's circular speed at 80 km is
    // 2279 m/s: the shortfall is some but not all of it. (It was 908 m/s
    // while crashes with unburnt propellant counted as near misses.)
    assert!(s.dv_m_s > 100.0 && s.dv_m_s < 2279.0, "{s:?}");
    let p = s.payload_kg.unwrap();
    assert!(p > 0.0 && p < v.payload_kg, "{p}");
    // Δv missing ≤ the miss Δv (the propellant left pays for part of it).
    assert!(s.dv_m_s <= t.miss.dv_m_s);
}

#[test]
fn an_unreachable_target_is_answered_with_the_dv_and_payload_short() {
    let z = zmap();
    let mut m = z.mission.clone();
    m.target = Target::circular(2_000_000.0);
    let t = run(&z.vehicle, &m);
    assert!(!t.reached);
    let s = t.shortfall.unwrap();
    // The best flight reaches the target apoapsis and runs dry raising the
    // periapsis: the shortfall is the impulsive Δv still needed from its
    // final orbit, every kilogram of propellant spent.
    assert_eq!(t.flight.outcome, Outcome::Orbit);
    assert_eq!(s.basis, ShortfallBasis::FinalOrbit);
    assert!(t.propellant_left_kg < 1e-6);
    assert!((s.dv_m_s - t.miss.dv_m_s).abs() < 1e-9 * s.dv_m_s.max(1.0));
    let o = t.flight.final_orbit.unwrap();
    let mu = m.body.mu_m3_s2;
    let r = m.body.radius_m;
    let by_hand = tune::apsides_dv(mu, r + o.periapsis_altitude_m, r + o.apoapsis_altitude_m, r + 2e6, r + 2e6);
    assert_eq!(by_hand, t.miss.dv_m_s);
    assert!(s.dv_m_s > 50.0 && s.dv_m_s < 1000.0, "{s:?}");
    let p = s.payload_kg.unwrap();
    assert!(p > 0.0 && p < z.vehicle.payload_kg);
    assert_eq!(tune::payload_for_dv(&z.vehicle, s.dv_m_s), Some(p));
    // And the 80 km target of the same vehicle is reachable.
    assert!(run(&z.vehicle, &z.mission).reached);
}

const F9_LIKE: &str = r#"
name = "Falcon 9-like, 24.5 t payload"
[aero]
drag_coefficient = 0.3
diameter_m = 3.7
[payload]
mass_kg = 24500.0
[[stage]]
name = "first"
dry_mass_kg = 25600.0
propellant_kg = 395700.0
engines = [{ count = 9, mass_flow_kg_s = 299.7, isp_sl_s = 282.0, isp_vac_s = 311.0 }]
[[stage]]
name = "second"
dry_mass_kg = 3900.0
propellant_kg = 92670.0
engines = [{ mass_flow_kg_s = 287.5, isp_sl_s = 100.0, isp_vac_s = 348.0 }]
[mission]
body = "earth"
drag = true
rotation = true
target = { apoapsis_m = 200000.0, periapsis_m = 200000.0 }
launch = { latitude_deg = 28.5, azimuth_deg = 90.0 }
guidance = { program = "gravity-turn", kick_speed_m_s = 50.0, kick_angle_deg = 5.0 }
"#;

#[test]
fn the_knife_edge_gravity_turn_is_found() {
    let f = ascent_core::load_str(F9_LIKE).unwrap();
    let at = |deg: f64| {
        let mut m = f.mission.clone();
        m.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger: KickTrigger::Speed(50.0),
            kick_angle_rad: deg.to_radians(),
        });
        propellant_after(&f.vehicle, &m).0
    };
    // The landscape: at a 50 m/s kick, 3.45° runs dry, 3.55° orbits, 3.6°
    // runs dry again, 4.5° falls back. (Before the closed-loop merge, with
    // the old circularisation law and event location, the edge sat at
    // 3.5° dry / 3.6° orbit / 3.7° impact: a knife edge either way.)
    assert_eq!(at(3.45), Outcome::OutOfPropellant);
    assert_eq!(at(3.55), Outcome::Orbit);
    assert_eq!(at(3.6), Outcome::OutOfPropellant);
    assert_eq!(at(4.5), Outcome::Impact);
    // The file's 5° falls back; the tune starts from nothing of it.
    assert_eq!(at(5.0), Outcome::Impact);
    let t = run(&f.vehicle, &f.mission);
    assert_reached(&t, &f.mission);
    assert!(t.propellant_left_kg > 0.0);
}

#[test]
fn a_tune_is_deterministic_and_its_mission_flies_the_same_flight_with_telemetry() {
    let (v, m) = zmap_on_kerbin(1.25);
    let a = run(&v, &m);
    let b = run(&v, &m);
    let json = |t: &Tuning| serde_json::to_string(&(t, &t.flight, &t.mission)).unwrap();
    assert_eq!(json(&a), json(&b));
    // Telemetry sampled (as `ascent simulate` flies it): the same end state, bit for bit.
    let f = ascent_core::simulate(&v, &a.mission, &Options::default()).unwrap();
    assert!(!f.samples.is_empty());
    assert_eq!(f.end_position_m, a.flight.end_position_m);
    assert_eq!(f.end_velocity_m_s, a.flight.end_velocity_m_s);
    assert_eq!(serde_json::to_string(&f.final_orbit).unwrap(), serde_json::to_string(&a.flight.final_orbit).unwrap());
}

#[test]
fn a_rejection_bound_is_respected_or_reported() {
    let (v, mut m) = zmap_on_kerbin(1.25);
    // With the closed loop flying the vacuum phase, a steeper ascent still
    // ends on the target (the seed's cut-off → coast → circularise sequence
    // overshoots it).
    m.targeting.upper = ascent_core::Upper::ClosedLoop(Default::default());
    let free = run(&v, &m);
    let q = free.flight.max_q.unwrap().q_pa;
    let bound = 0.97 * q;
    let opts = TuneOptions { reject_dynamic_pressure_pa: Some(bound), ..TuneOptions::default() };
    let t = tune::tune(&v, &m, &opts).unwrap();
    assert!(t.reached, "{:?}", t.bounds);
    assert!(
        t.bounds.met
            && t.flight.max_q.unwrap().q_pa <= bound
            && t.bounds.max_q_pa == Some(t.flight.max_q.unwrap().q_pa)
    );
    // A bound no flight can meet: never reached.
    let opts = TuneOptions { reject_dynamic_pressure_pa: Some(1.0), ..TuneOptions::default() };
    let t = tune::tune(&v, &m, &opts).unwrap();
    assert!(!t.reached && !t.bounds.met);
}

#[test]
fn the_flight_budget_is_a_hard_cap() {
    let z = zmap();
    for n in [8, 20, 50] {
        let opts = TuneOptions { max_flights: n, ..TuneOptions::default() };
        let t = tune::tune(&z.vehicle, &z.mission, &opts).unwrap();
        assert!(t.flights_flown <= n, "{} > {n}", t.flights_flown);
    }
}

#[test]
fn bad_options_and_missions_are_refused_before_any_flight() {
    let z = zmap();
    for opts in [
        TuneOptions { tolerance_m: 0.0, ..TuneOptions::default() },
        TuneOptions { tolerance_m: f64::NAN, ..TuneOptions::default() },
        TuneOptions { max_flights: 7, ..TuneOptions::default() },
        TuneOptions { reject_acceleration_g: Some(-1.0), ..TuneOptions::default() },
    ] {
        assert!(matches!(tune::tune(&z.vehicle, &z.mission, &opts), Err(TuneError::Options(_))), "{opts:?}");
    }
    let mut m = z.mission.clone();
    m.target.apoapsis_altitude_m = -5.0;
    assert!(matches!(tune::tune(&z.vehicle, &m, &TuneOptions::default()), Err(TuneError::Flight(_))));
}

/// Largest sensed acceleration of a flight, g0: over dense samples, and as
/// the tuner judges it (samples every 1 s and at events, carried forward to
/// each event).
fn peak_g(v: &Vehicle, m: &Mission) -> (f64, f64) {
    let dense = ascent_core::simulate(
        v,
        m,
        &Options { sample_interval_s: Some(0.01), max_time_s: 20_000.0, ..Options::default() },
    )
    .unwrap();
    let all = dense.samples.iter().map(|s| s.acceleration_g).fold(0.0, f64::max);
    (all, tune::peak_acceleration_g(v, m, &Options::default()).unwrap())
}

#[test]
fn the_acceleration_bound_judges_the_peak_which_comes_at_an_event() {
    let (v, m) = zmap_on_kerbin(1.25);
    let free = run(&v, &m);
    let (all, at_events) = peak_g(&v, &free.mission);
    // Judged to within 0.1 % (from samples 1 s apart).
    assert!((at_events / all - 1.0).abs() < 1e-3, "peak {all} g, judged {at_events} g");
    assert!(at_events > 1.0);
    let bound = 0.9 * at_events;
    let opts = TuneOptions { reject_acceleration_g: Some(bound), ..TuneOptions::default() };
    let t = tune::tune(&v, &m, &opts).unwrap();
    if t.reached {
        assert!(peak_g(&v, &t.mission).0 <= bound * (1.0 + 1e-3));
    } else {
        // The peak comes at a burnout, set by the vehicle, not the pitch
        // program: the answer says which bound is exceeded.
        assert!(t.shortfall.is_some());
        assert!(!t.bounds.met);
        assert!(t.bounds.peak_acceleration_g.unwrap() > bound);
        assert_eq!(t.bounds.reject_acceleration_g, Some(bound));
    }
    assert!(free.bounds.met && free.bounds.peak_acceleration_g.is_none());
}
