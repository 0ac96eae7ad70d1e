//! Physics checks of the equations of motion, the integrators and the flight
//! sequencer against closed forms.

use approx::assert_relative_eq;
use ascent_core::Atmosphere;
use ascent_core::Body;
use ascent_core::{Propulsion, Segment, State, IDEAL, STATE_LEN};

use ascent_core::Steer;
use ascent_core::Vec3;
use ascent_core::{Aero, Engine, Stage, Vehicle};
use ascent_core::{Flight, Outcome};
use ascent_core::{Guidance, KickTrigger, Mission, Options, Target};
use ascent_core::{Method, Settings, Stats};

fn segment(mu: f64, propulsion: Propulsion, mass0: f64, steer: Steer<'static>) -> Segment<'static> {
    Segment::point_mass(mu, 6.0e5, propulsion, mass0, steer)
}

fn tight(rtol: f64) -> Settings<STATE_LEN> {
    Settings {
        method: Method::DormandPrince45,
        rtol,
        atol: [rtol; STATE_LEN],
        max_step_s: 1e4,
        initial_step_s: 0.0,
        max_steps: 1_000_000,
    }
}

#[test]
fn vertical_burn_without_gravity_matches_tsiolkovsky() {
    // 1000 kg, 900 kg of it propellant, ṁ = 10 kg/s, v_e = 3000 m/s: Δv = v_e·ln 10.
    let p = Propulsion { thrust_vac_n: 10.0 * 3000.0, thrust_pressure_n: 0.0, mass_flow_kg_s: 10.0 };
    let mut seg = segment(0.0, p, 1000.0, Steer::Vertical);
    seg.push_event(ascent_core::EventKind::Burnout { stage: 0, propellant_kg: 900.0, mass_flow_kg_s: 10.0 });
    let mut y: State = [0.0; STATE_LEN];
    y[0] = 6.0e5;
    let mut st = Stats::default();
    let stop = ascent_core::solve(&seg, 0.0, &y, 1000.0, &tight(1e-12), &mut st, &mut |_| {}).unwrap();
    assert_eq!(stop.event, Some(0));
    assert_relative_eq!(stop.t, 90.0, epsilon = 1e-9);
    let dv = 3000.0 * 10f64.ln();
    assert_relative_eq!(stop.y[3], dv, max_relative = 1e-9);
    assert_relative_eq!(stop.y[IDEAL], dv, max_relative = 1e-9);
    // Altitude gained: ∫v dt = v_e·(t − (m(t)/ṁ)·ln(m0/m(t))) for a burn from rest.
    let h = 3000.0 * (90.0 - (100.0 / 10.0) * 10f64.ln());
    assert_relative_eq!(stop.y[0] - 6.0e5, h, max_relative = 1e-9);
}

#[test]
fn a_coast_conserves_energy_and_angular_momentum_over_an_orbit() {
    let mu = 3.986004418e14;
    let r0 = 7.0e6;
    let seg = segment(mu, Propulsion::default(), 1000.0, Steer::Prograde);
    let mut y: State = [0.0; STATE_LEN];
    y[0] = r0;
    y[4] = 1.2 * (mu / r0).sqrt(); // e = 0.44
    y[5] = 0.1 * (mu / r0).sqrt(); // inclined
    let energy = |y: &State| {
        0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]) - mu / (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt()
    };
    let hvec = |y: &State| Vec3::new(y[0], y[1], y[2]).cross(&Vec3::new(y[3], y[4], y[5]));
    let e0 = energy(&y);
    let a = -mu / (2.0 * e0);
    let period = 2.0 * std::f64::consts::PI * (a * a * a / mu).sqrt();
    let mut st = Stats::default();
    let stop = ascent_core::solve(&seg, 0.0, &y, period, &tight(1e-11), &mut st, &mut |_| {}).unwrap();
    assert_relative_eq!(energy(&stop.y), e0, max_relative = 1e-9);
    assert!((hvec(&stop.y) - hvec(&y)).norm() / hvec(&y).norm() < 1e-9);
    // Back where it started after one period.
    assert!((Vec3::new(stop.y[0], stop.y[1], stop.y[2]) - Vec3::new(r0, 0.0, 0.0)).norm() / r0 < 1e-8);
}

fn zmap() -> (Vehicle, Mission) {
    let f = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
    (f.vehicle, f.mission)
}

fn fly(v: &Vehicle, m: &Mission, o: &Options) -> Flight {
    ascent_core::simulate(v, m, o).unwrap()
}

fn budget_relative_residual(f: &Flight) -> f64 {
    f.delta_v.residual_m_s.abs() / f.delta_v.ideal_m_s
}

#[test]
fn the_seed_mission_reaches_orbit_above_the_atmosphere() {
    let (v, m) = zmap();
    let f = fly(&v, &m, &Options::default());
    assert_eq!(f.outcome, Outcome::Orbit);
    let o = f.final_orbit.unwrap();
    assert!(o.periapsis_altitude_m > 70_000.0, "periapsis {}", o.periapsis_altitude_m);
    // The burn ends on the target periapsis, located as an event.
    assert_relative_eq!(o.periapsis_altitude_m, 80_000.0, epsilon = 1e-3);
    assert!(budget_relative_residual(&f) < 1e-6);
    let names: Vec<&str> = f.events.iter().map(|e| e.name.as_str()).collect();
    for want in ["lift-off", "burnout", "separation", "cut-off", "circularisation-start", "circularisation-end"] {
        assert!(names.contains(&want), "missing event {want} in {names:?}");
    }
}

#[test]
fn booster_burnout_is_located_exactly() {
    let (v, m) = zmap();
    let f = fly(&v, &m, &Options::default());
    // Full throttle from t = 0: 5625 kg at 2 × 118.71 kg/s.
    let t = f.stages[0].burnout_t_s.unwrap();
    assert_relative_eq!(t, 5625.0 / (2.0 * 118.71), epsilon = 1e-6);
    let e = f.events.iter().find(|e| e.name == "separation").unwrap();
    // Mass at separation: lift-off − the boosters' whole propellant − what the
    // core burnt by then − booster dry mass.
    let m_expected = v.lift_off_mass() - 5625.0 - 68.51 * t - 1975.0;
    // A stage within 1e-9 of its load of empty is declared burnt out (here the
    // last ~1e-8 kg, when max-Q is located at the same instant): 1e-11 relative.
    assert_relative_eq!(e.mass_kg, m_expected, max_relative = 1e-11);
}

#[test]
fn mass_bookkeeping_is_exact() {
    let (v, m) = zmap();
    for drag in [false, true] {
        let f = fly(&v, &Mission { drag, ..m.clone() }, &Options::default());
        let attached: f64 = v
            .stages
            .iter()
            .zip(&f.stages)
            .filter(|(_, s)| s.separation_t_s.is_none())
            .map(|(st, s)| st.dry_mass_kg + s.propellant_left_kg)
            .sum();
        assert_relative_eq!(f.end_mass_kg, v.payload_kg + attached, max_relative = 1e-14);
        for (st, s) in v.stages.iter().zip(&f.stages) {
            assert!(s.propellant_left_kg >= 0.0 && s.propellant_left_kg <= st.propellant_kg);
        }
    }
}

#[test]
fn the_budget_identity_holds_with_and_without_drag_and_rotation() {
    let (v, m) = zmap();
    let cases = [
        Mission { drag: true, ..m.clone() },
        Mission { body: Body::kerbin(), drag: true, ..m.clone() },
        Mission {
            body: Body::kerbin(),
            drag: true,
            guidance: Guidance::GravityTurn(ascent_core::GravityTurn {
                trigger: KickTrigger::Speed(60.0),
                kick_angle_rad: 0.12,
            }),
            ..m.clone()
        },
        m.clone(),
    ];
    for mission in &cases {
        let f = fly(&v, mission, &Options::default());
        assert!(budget_relative_residual(&f) < 1e-6, "{:?}: residual {:?}", mission.body.name, f.delta_v);
        for s in &f.samples {
            assert!(s.t_s.is_finite() && s.mass_kg > 0.0 && s.altitude_m.is_finite());
        }
        assert!(f.samples.windows(2).all(|w| w[0].t_s <= w[1].t_s), "time goes backwards");
    }
}

#[test]
fn with_drag_the_seed_vehicle_loses_its_delta_v_to_drag() {
    // Seed 000's C_x = 0.52 on a 5.14 m diameter (20.75 m²) at ρ0 = 1.3 kg/m³:
    // no expected outcome to tune toward, but the drag loss must be visible
    // and the vehicle must not reach the orbit it reaches without drag.
    let (v, m) = zmap();
    let f = fly(&v, &Mission { drag: true, ..m }, &Options::default());
    assert_ne!(f.outcome, Outcome::Orbit);
    assert!(f.delta_v.drag_loss_m_s > 1000.0, "{:?}", f.delta_v);
    assert!(f.max_q.is_some());
}

#[test]
fn the_flight_converges_as_the_tolerance_shrinks() {
    let (v, m) = zmap();
    let run = |rtol: f64| {
        let f = fly(&v, &m, &Options { rtol, sample_interval_s: None, ..Options::default() });
        (f.end_t_s, f.final_orbit.unwrap().apoapsis_altitude_m, f.solver.rhs_evaluations)
    };
    let (t_ref, a_ref, _) = run(1e-12);
    let mut last = f64::INFINITY;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let (t, a, n) = run(rtol);
        let err = (a - a_ref).abs() + (t - t_ref).abs() * 100.0;
        assert!(err < last, "rtol {rtol}: error {err} (previous {last}), {n} evaluations");
        last = err;
    }
    // Measured: 1.1 m, 0.14 m, 0.002 m at rtol 1e-6, 1e-8, 1e-10 (apoapsis
    // radius 697 km: 3e-9 relative at 1e-10).
    assert!(last < 1e-2, "at rtol 1e-10 the apoapsis is off by {last} m");
}

#[test]
fn rk4_and_dormand_prince_agree() {
    let (v, m) = zmap();
    let a = fly(&v, &m, &Options { sample_interval_s: None, ..Options::default() });
    let b =
        fly(&v, &m, &Options { method: Method::Rk4 { step_s: 0.02 }, sample_interval_s: None, ..Options::default() });
    let (oa, ob) = (a.final_orbit.unwrap(), b.final_orbit.unwrap());
    assert_relative_eq!(oa.apoapsis_altitude_m, ob.apoapsis_altitude_m, max_relative = 1e-5);
    assert_relative_eq!(a.end_t_s, b.end_t_s, max_relative = 1e-6);
}

fn single_stage(thrust_n: f64, propellant_kg: f64, dry_kg: f64, isp_s: f64) -> Vehicle {
    let ve = isp_s * ascent_core::G0;
    Vehicle::new(
        "test",
        vec![Stage {
            name: "one".into(),
            dry_mass_kg: dry_kg,
            propellant_kg,
            engines: vec![Engine {
                count: 1,
                mass_flow_kg_s: thrust_n / ve,
                exhaust_velocity_sl_m_s: ve,
                exhaust_velocity_vac_m_s: ve,
            }],
            burns_with_next: false,
            ignitions: None,
        }],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap()
}

fn vacuum_mission(body: Body) -> Mission {
    Mission {
        body: Body { atmosphere: Atmosphere::Vacuum, ..body },
        guidance: Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger: KickTrigger::Speed(20.0),
            kick_angle_rad: 0.2,
        }),
        ..zmap().1
    }
}

#[test]
fn too_heavy_to_lift_is_an_outcome() {
    // Weight 1000 kg × 9.8 m/s² ≈ 9.8 kN against 5 kN of thrust, never enough.
    let v = single_stage(5000.0, 100.0, 900.0, 300.0);
    let f = fly(&v, &vacuum_mission(Body::kerbin()), &Options::default());
    assert_eq!(f.outcome, Outcome::NoLiftOff);
    assert!(f.delta_v.speed_change_m_s.abs() < 1e-6);
}

#[test]
fn a_vehicle_that_burns_down_to_lift_off_waits_on_the_pad() {
    // Thrust 9 kN: below the 9.81 kN weight at first, above it once ~83 kg are burnt.
    let v = single_stage(9000.0, 600.0, 400.0, 300.0);
    let m = vacuum_mission(Body::kerbin().without_rotation());
    let f = fly(&v, &m, &Options::default());
    let lift = f.events.iter().find(|e| e.name == "lift-off").expect("it lifts off");
    let g = Body::kerbin().surface_gravity();
    let mdot = 9000.0 / (300.0 * ascent_core::G0);
    let t_expected = (1000.0 - 9000.0 / g) / mdot;
    assert_relative_eq!(lift.t_s, t_expected, epsilon = 1e-6);
    assert_relative_eq!(lift.altitude_m, 0.0, epsilon = 1e-6);
    assert!(budget_relative_residual(&f) < 1e-6);
}

#[test]
fn an_eastward_launch_from_a_latitude_keeps_that_inclination() {
    let (v, mut m) = zmap();
    m.body = Body::kerbin();
    m.drag = false;
    m.launch.latitude_rad = 20f64.to_radians();
    m.guidance = Guidance::Exponential(ascent_core::Exponential { tau_s: 170.0 });
    let f = fly(&v, &m, &Options::default());
    let o = f.final_orbit.unwrap();
    // Due east from 20°: the orbit's inclination is 20° (the plane only drifts
    // through the surface's eastward velocity, which lies in that plane).
    assert_relative_eq!(o.inclination_deg, 20.0, epsilon = 1e-6);
}

#[test]
fn too_much_delta_v_escapes_and_a_short_clock_stops() {
    let v = single_stage(2.0e5, 9000.0, 1000.0, 450.0);
    let mut m = vacuum_mission(Body::kerbin().without_rotation());
    // The flat-field estimate of a 10⁹ m apoapsis needs ~140 km/s: the
    // vehicle passes escape speed (3.4 km/s) long before it would cut off.
    m.target = Target::circular(1e9);
    m.cutoff = ascent_core::Cutoff::FlatField;
    let f = fly(&v, &m, &Options::default());
    assert_eq!(f.outcome, Outcome::Escape, "{:?}", f.final_orbit);
    let f = fly(&v, &m, &Options { max_time_s: 5.0, ..Options::default() });
    assert_eq!(f.outcome, Outcome::TimeLimit);
    assert_relative_eq!(f.end_t_s, 5.0);
}

#[test]
fn the_flat_field_cutoff_stops_at_the_seeds_estimate() {
    let (v, mut m) = zmap();
    m.cutoff = ascent_core::Cutoff::FlatField;
    let f = fly(&v, &m, &Options::default());
    let c = f.cutoff.unwrap();
    assert_relative_eq!(c.flat_field_apoapsis_altitude_m, 80_000.0, epsilon = 1e-3);
    // The flat field underestimates the apoapsis (gravity falls with height).
    assert!(c.keplerian_apoapsis_altitude_m > 80_000.0);
}

#[test]
fn losses_have_their_signs() {
    let (v, m) = zmap();
    let f = fly(&v, &Mission { body: Body::kerbin(), drag: true, ..m }, &Options::default());
    // On KSP's Kerbin with drag the Z-MAP climbs and falls back: while it
    // climbs, gravity costs speed; falling, it gives speed back.
    let top = f.samples.iter().max_by(|a, b| a.altitude_m.total_cmp(&b.altitude_m)).unwrap();
    assert!(top.loss_gravity_m_s > 0.0);
    let s = f.samples.last().unwrap();
    assert!(s.loss_gravity_m_s < top.loss_gravity_m_s);
    assert!(s.loss_drag_m_s > 0.0 && s.loss_steering_m_s >= 0.0);
    assert_relative_eq!(s.loss_drag_m_s, f.delta_v.drag_loss_m_s, max_relative = 1e-12);
}
