//! Minimal reproducers of the core's bugs found by the property tests
//! (`properties.rs`) and the fuzzers (`fuzz/`), each with the diagnosis of
//! the bug it caught (the comment after "Fixed (was:"). A new bug gets its
//! reproducer here first, `#[ignore = "fails until fixed: <diagnosis>"]`
//! while it is open (`cargo test -p ascent-core --test regressions -- --ignored`);
//! none is open now.

use ascent_core::Atmosphere;
use ascent_core::Body;
use ascent_core::Method;
use ascent_core::Vec3;
use ascent_core::{Aero, Engine, Stage, Vehicle};
use ascent_core::{ConicKind, Elements};
use ascent_core::{Cutoff, Guidance, LaunchSite, Mission, Options, TableAxis, Target, ThrottleLimits};
use ascent_core::{Flight, Outcome};

/// One stage, one engine with equal sea-level and vacuum exhaust velocity, no payload.
fn single_stage(dry_kg: f64, propellant_kg: f64, mass_flow_kg_s: f64, exhaust_velocity_m_s: f64) -> Vehicle {
    Vehicle::new(
        "single",
        vec![Stage {
            name: "core".into(),
            dry_mass_kg: dry_kg,
            propellant_kg,
            engines: vec![Engine {
                count: 1,
                mass_flow_kg_s,
                exhaust_velocity_sl_m_s: exhaust_velocity_m_s,
                exhaust_velocity_vac_m_s: exhaust_velocity_m_s,
            }],
            burns_with_next: false,
            ignitions: None,
        }],
        0.0,
        Aero::constant(0.5, 1.0),
    )
    .unwrap()
}

/// Non-rotating Kerbin, drag off, launch due east from `altitude_m`, an 80 km target.
fn mission(guidance: Guidance, altitude_m: f64) -> Mission {
    Mission {
        body: Body::kerbin().without_rotation(),
        launch: LaunchSite { altitude_m, ..LaunchSite::default() },
        target: Target::circular(80_000.0),
        guidance,
        throttle: ThrottleLimits::default(),
        drag: false,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    }
}

fn lowest_altitude(f: &Flight) -> f64 {
    f.samples.iter().map(|s| s.altitude_m).chain(f.events.iter().map(|e| e.altitude_m)).fold(f.end_altitude_m, f64::min)
}

/// 1000 kg dry + 4000 kg propellant, 20 kg/s at 3000 m/s: thrust 60 kN
/// against a weight of 49 kN on Kerbin (thrust-to-weight 1.22).
fn liftable() -> Vehicle {
    single_stage(1000.0, 4000.0, 20.0, 3000.0)
}

/// 45° above the horizon from the start: the vertical part of the thrust
/// (42 kN) is below the weight (49 kN), the thrust (60 kN) is above it.
fn pitch_45() -> Guidance {
    Guidance::PitchTable(ascent_core::PitchTable { axis: TableAxis::Time, points: vec![(0.0, 45f64.to_radians())] })
}

#[test]
fn regress_pitched_guidance_at_lift_off_never_lifts_off() {
    // Fixed (was: flight.rs run() (lines 984-991) tests lift-off at t = 0 with the
    // Ascent-phase steering (here 45°, vertical thrust 42 kN < weight 49 kN) and so puts the
    // vehicle on the pad; but on the pad the thrust is vertical (segment(), line 571
    // `Phase::Pad => Steer::Vertical`), where the lift margin (60 kN > 49 kN) is already
    // positive, and the LiftOff event (line 652) only fires on a rising crossing
    // (integrate.rs crossed(), line 266: needs g < 0 first). The vehicle sits on the pad until
    // burnout and the outcome is NoLiftOff, "thrust never exceeds weight", though it did.
    let f = ascent_core::simulate(
        &liftable(),
        &mission(pitch_45(), 10.0),
        &Options { max_time_s: 300.0, ..Options::default() },
    )
    .unwrap();
    assert!(
        f.events.iter().any(|e| e.name == "lift-off" && e.t_s == 0.0),
        "thrust 60 kN > weight 49 kN at t = 0, but no lift-off at t = 0: outcome {:?}, events {:?}",
        f.outcome,
        f.events.iter().map(|e| (&e.name, e.t_s)).collect::<Vec<_>>()
    );
    assert_ne!(f.outcome, Outcome::NoLiftOff);
}

#[test]
fn regress_lift_off_from_zero_altitude_flies_underground() {
    // Fixed (was: the impact event is EventKind::AltitudeDown(0.0) (flight.rs lines
    // 664, 693, 703), a Falling crossing, and integrate.rs crossed() (line 267) needs
    // g > 0 at the start of a step. A flight that starts its segment at exactly 0 m (a pad at
    // 0 m; a delayed lift-off leaves it there with zero net acceleration) and whose altitude
    // rises and falls back below 0 within the first step never sees g > 0, so the impact is
    // never detected and the vehicle flies on inside the planet (here 40 km deep at 100 s,
    // outcome TimeLimit). Inside, atmosphere.rs density()/density_pressure() (lines 42, 57)
    // grow as exp(-h/H) without bound: with drag on that is stiff enough to run 10 million
    // steps (TooManySteps, about 6 minutes in a debug build). At rtol 1e-9 the first step is
    // short enough and the same flight ends in an impact at 2.97 s.
    //
    // Thrust 48.6 kN against 49.05 kN at ignition: lift-off at 2.83 s, straight up, then the
    // fast exponential program (tau = 5 s) tips it over.
    let v = single_stage(1000.0, 4000.0, 16.2, 3000.0);
    let m = mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 5.0 }), 0.0);
    let f = ascent_core::simulate(&v, &m, &Options { rtol: 1e-6, max_time_s: 100.0, ..Options::default() }).unwrap();
    assert_eq!(f.outcome, Outcome::Impact, "lowest altitude {} m", lowest_altitude(&f));
    assert!(lowest_altitude(&f) >= -1.0, "{} m below the ground", -lowest_altitude(&f));
}

#[test]
fn regress_pitched_lift_off_from_zero_altitude_flies_underground() {
    // Fixed (was: as regress_lift_off_from_zero_altitude_flies_underground (the impact
    // event cannot fire from a segment that starts at 0 m: flight.rs line 664, integrate.rs
    // line 267), here with the default tolerance: the vehicle lifts off from the pad at 0 m
    // when its vertical thrust passes its weight (2.83 s), then the 45° program points it
    // down-range, where the vertical thrust is 0.71 of the weight, so it sinks at once.
    let v = single_stage(1000.0, 4000.0, 16.2, 3000.0);
    let f = ascent_core::simulate(&v, &mission(pitch_45(), 0.0), &Options { max_time_s: 100.0, ..Options::default() })
        .unwrap();
    assert_eq!(f.outcome, Outcome::Impact, "lowest altitude {} m", lowest_altitude(&f));
    assert!(lowest_altitude(&f) >= -1.0, "{} m below the ground", -lowest_altitude(&f));
}

/// 10 kg dry + 200 t of propellant at 40 t/s (5 s burn, thrust-to-weight 10)
/// at 500 m/s, the exponential program, a 1000 km target (no cut-off before burnout).
fn rk4_case(step_s: f64) -> Result<Flight, ascent_core::FlightError> {
    let v = single_stage(10.0, 2e5, 4e4, 500.0);
    let m = Mission {
        target: Target::circular(1e6),
        ..mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 100.0 }), 0.0)
    };
    ascent_core::simulate(&v, &m, &Options { method: Method::Rk4 { step_s }, max_time_s: 20.0, ..Options::default() })
}

#[test]
fn regress_rk4_step_across_burnout_reaches_zero_mass() {
    // Fixed (was: dynamics.rs Segment::mass() (lines 241-242) is m0 - mdot*u with no
    // floor: past the burnout u = propellant/mdot the mass keeps falling, through the dry mass,
    // and reaches zero only (dry + payload + unburnt stages)/mdot later, here 10 kg / 40 t/s =
    // 0.25 ms. DP45 survives (a non-finite or inaccurate trial step is retried smaller), but a
    // fixed RK4 step that straddles the burnout evaluates the right-hand side at a zero or
    // negative mass: with 0.6 s steps integrate.rs rk4() returns NonFinite (line 637, no
    // retry) at t = 4.8 s; with 1 s steps the stage values are finite but meaningless and
    // the Hermite interpolant the events are located on is garbage: the cut-off is "found"
    // at 4.06 s, 29 m below the ground and falling at 2.7 km/s, with a negative ideal dv.
    // DP45 flies the same vehicle to burnout at 5 s (ideal dv 500 ln(20001) = 4952 m/s).
    let f = rk4_case(0.6).expect("RK4 at 0.6 s must fly this vehicle");
    assert!(f.delta_v.ideal_m_s > 0.0);
    let f = rk4_case(1.0).unwrap();
    assert!(f.delta_v.ideal_m_s > 0.0, "ideal dv {} m/s", f.delta_v.ideal_m_s);
    assert!(lowest_altitude(&f) >= -1.0, "{} m below the ground", -lowest_altitude(&f));
}

#[test]
fn regress_rk4_fixed_step_is_unstable_on_a_drag_dominated_vehicle() {
    // Fixed (was: integrate.rs rk4() has no stability or accuracy check at all. A
    // light, draggy vehicle (150 kg, Cd*A = 20 m², terminal speed 18 m/s) has a drag
    // relaxation rate rho*Cd*A*v/m ~ 3 /s; RK4's stability limit is h*lambda < 2.8, so at
    // h = 1.5 s the drag term is unstable and the speed grows to 4.6e6 m/s (outcome
    // TimeLimit at 373 000 km) from a vehicle whose whole vacuum dv is 1216 m/s. DP45, and
    // RK4 at 0.5 s, fly it to burnout at 18 m/s. The core should either refuse (an error:
    // step too large for the dynamics) or at least not report a physically impossible flight.
    let mut v = single_stage(100.0, 50.0, 3.0 * 150.0 * 9.81 / 3000.0, 3000.0);
    v.aero = Aero::constant(1.0, 20.0);
    let m = Mission { drag: true, ..mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 100.0 }), 1.0) };
    let o = Options { method: Method::Rk4 { step_s: 1.5 }, max_time_s: 100.0, ..Options::default() };
    let dv_max = 3000.0 * (150.0f64 / 100.0).ln();
    if let Ok(f) = ascent_core::simulate(&v, &m, &o) {
        let fastest = f.samples.iter().map(|s| s.speed_m_s).fold(0.0, f64::max);
        assert!(fastest <= dv_max, "speed {fastest} m/s from a vehicle with {dv_max} m/s of vacuum dv");
    }
}

#[test]
fn regress_radial_bound_orbit_is_classified_parabolic() {
    // Fixed (was: orbit.rs Elements::from_state() takes e from the energy form
    // sqrt(1 + 2 eps h²/mu²) (line 113), which is exactly 1 whenever h = 0, so every radial
    // path - a vertical flight on a non-rotating body, or a vehicle standing on such a pad -
    // is classified Parabolic (line 119) whatever its energy, and gets a = inf (line 125) and
    // period = inf (line 160) although it is bound (eps < 0, apoapsis finite). flight.rs
    // time_to_apoapsis() (lines 1240-1254) then divides by n = sqrt(mu/a³) = 0 and
    // plan_circularisation() plans the burn at t = inf (line 904: planned_start_t_s = inf).
    let mu = Body::kerbin().mu_m3_s2;
    let r = Vec3::new(600_000.0 + 1000.0, 0.0, 0.0);
    let v = Vec3::new(100.0, 0.0, 0.0);
    let el = Elements::from_state(mu, &r, &v).unwrap();
    let energy = 0.5 * 100.0 * 100.0 - mu / r.norm();
    assert!(energy < 0.0);
    assert_eq!(el.kind, ConicKind::Elliptic, "a bound radial path");
    assert!((el.semi_major_axis_m - (-mu / (2.0 * energy))).abs() < 1e-6 * r.norm(), "a = {}", el.semi_major_axis_m);
    assert!(el.period_s.is_finite(), "period = {}", el.period_s);

    // The flight: straight up on non-rotating Kerbin to a 10 km apoapsis, then the coast.
    let up = Guidance::PitchTable(ascent_core::PitchTable {
        axis: TableAxis::Time,
        points: vec![(0.0, 90f64.to_radians())],
    });
    let m = Mission { target: Target::circular(10_000.0), ..mission(up, 0.0) };
    let f = ascent_core::simulate(&liftable(), &m, &Options { max_time_s: 1000.0, ..Options::default() }).unwrap();
    let circ = f.circularisation.expect("a circularisation is planned at the cut-off");
    assert!(circ.planned_start_t_s.is_finite(), "planned start {}", circ.planned_start_t_s);
}

#[test]
fn regress_last_stage_separation_without_payload_leaves_zero_mass() {
    // Fixed (was: flight.rs stage() (lines 799-805) separates every burnt-out stage
    // from the bottom, the last one included; with payload_kg = 0 (valid, and the file
    // format's default) nothing is left, the mass is 0 and make_sample() (line 1297) writes
    // acceleration_g = |thrust + drag|/0 = NaN (or inf with drag) in the 'separation' and
    // 'propellant-exhausted' rows; the events and the end mass read 0 kg.
    let f = ascent_core::simulate(
        &single_stage(1000.0, 1000.0, 20.0, 3000.0),
        &Mission {
            target: Target::circular(1e8),
            ..mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 170.0 }), 0.0)
        },
        &Options { max_time_s: 300.0, ..Options::default() },
    )
    .unwrap();
    // Fixed by keeping the last stage attached: it is what carries the payload
    // (here: it is all there is), so it never separates.
    assert!(!f.events.iter().any(|e| e.name == "separation"), "{:?}", f.events);
    assert_eq!(f.end_mass_kg, 1000.0);
    for s in &f.samples {
        assert!(
            s.mass_kg > 0.0 && s.acceleration_g.is_finite(),
            "t = {} {:?}: mass {} kg, acceleration {} g",
            s.t_s,
            s.event,
            s.mass_kg,
            s.acceleration_g
        );
    }
    assert!(f.end_mass_kg > 0.0, "end mass {} kg", f.end_mass_kg);
}

#[test]
fn regress_dv_residual_exceeds_1e6_relative_on_a_short_burn() {
    // Fixed (was, with atol = rtol·v_circ for every flight): not a physics bug - the residual is integration
    // error and falls in proportion to rtol - but the bound asked of the Δv identity,
    // |residual| <= 1e-6·max(1, ideal) at rtol <= 1e-8, does not hold: the absolute tolerance
    // of the velocities and Δv integrals is rtol × the surface circular speed (flight.rs
    // settings(): atol = rtol·sqrt(mu/R), 7.9e-5 m/s on Earth at 1e-8), and this 9.3 s
    // burn of 286 m/s in 5 steps ends 3.6e-4 m/s off (4.6 atol), above 2.9e-4. About 7 %
    // of random flights at rtol 1e-10..1e-8 fail the same way, all short (< 1 min) flights.
    let v = single_stage(100.0, 10.0, 3.0 * 110.0 * 9.81 / 3000.0, 3000.0);
    let m = Mission {
        body: Body::earth().without_rotation(),
        ..mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 100.0 }), 0.0)
    };
    let f = ascent_core::simulate(&v, &m, &Options { rtol: 1e-8, max_time_s: 100.0, ..Options::default() }).unwrap();
    let dv = f.delta_v;
    assert!(
        dv.residual_m_s.abs() <= 1e-6 * dv.ideal_m_s.max(1.0),
        "residual {:e} m/s of {} m/s ideal at rtol 1e-8",
        dv.residual_m_s,
        dv.ideal_m_s
    );
}

#[test]
fn regress_segment_starting_below_ground_never_impacts() {
    // Fixed (was: the impact event is still a Falling crossing of GROUND_M = -1 mm
    // (flight.rs line 343; pushed at lines 683, 712, 722) and integrate.rs crossed() (line
    // 267) needs g > 0 at the start of the step. Here the booster burnout (90.814 s) is
    // located inside a step whose two ends are above -1 mm but whose interpolant dips below
    // it, at h = -3.2 mm; the next segment starts below GROUND_M, g < 0 from its first
    // step, and the impact never fires: the vehicle sinks 46 km into Kerbin by 1000 s
    // (outcome TimeLimit; with a longer limit it reaches the centre and the flight fails with
    // StepSizeUnderflow). A segment that starts below the ground (off the pad) has to end in
    // an impact at once, whatever the sign history of g.
    let engine = |mass_flow_kg_s: f64, sl: f64, vac: f64| Engine {
        count: 1,
        mass_flow_kg_s,
        exhaust_velocity_sl_m_s: sl,
        exhaust_velocity_vac_m_s: vac,
    };
    let boosters = Stage {
        name: "boosters".into(),
        dry_mass_kg: 14.110811558574543,
        propellant_kg: 247.07490062715945,
        engines: vec![
            engine(1.0082732407533654, 1132.7820389530973, 1894.3081249923482),
            engine(1.4408724927571712, 608.8070267381662, 876.828597259656),
            engine(0.27153817494942606, 2021.8072899729993, 2792.7180919387533),
        ],
        burns_with_next: true,
        ignitions: None,
    };
    let core = Stage {
        name: "core".into(),
        dry_mass_kg: 127.81021567428581,
        propellant_kg: 289.04346293561525,
        engines: vec![engine(0.6788898252994249, 1565.3894445818353, 3213.3711795119975)],
        burns_with_next: false,
        ignitions: None,
    };
    let aero = Aero::constant(0.7964664109616477, 1.1453075924903433);
    let v = Vehicle::new("sinker", vec![boosters, core], 0.0, aero).unwrap();
    let m = Mission {
        body: Body::kerbin(),
        launch: LaunchSite { latitude_rad: 0.0, longitude_rad: 0.0, altitude_m: 0.0, azimuth_rad: 0.0 },
        target: Target::circular(1.0),
        guidance: Guidance::PitchTable(ascent_core::PitchTable {
            axis: TableAxis::Altitude,
            points: vec![(0.0, 1.487449187381073)],
        }),
        throttle: ThrottleLimits { max_acceleration_g: None, max_dynamic_pressure_pa: Some(500.0) },
        drag: true,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let f = ascent_core::simulate(&v, &m, &Options { rtol: 1e-6, max_time_s: 1000.0, ..Options::default() }).unwrap();
    assert_eq!(f.outcome, Outcome::Impact, "lowest altitude {} m", lowest_altitude(&f));
    assert!(lowest_altitude(&f) >= -1.0, "{} m below the ground", -lowest_altitude(&f));
}

#[test]
fn regress_a_dip_below_the_ground_inside_one_step_is_an_impact_there() {
    // Fixed (was: the ground event is checked at the ends of each step, and a
    // heavy first stage pitched 33° from a 2.9 km pad sank to the ground and
    // below it and climbed back (its thrust-to-weight rising as it burns)
    // inside one step at rtol 1e-4: both ends above the ground, no crossing
    // seen. The burnout located inside that step then left the state 54 m
    // underground, reported as an impact at -54 m and t = 67.7 s. Now the
    // altitude events give their slope (the vertical speed), a step whose
    // slopes turn from falling to rising near the ground is searched on its
    // interpolant, and the impact is located where it happens: t = 63.3 s.)
    // Found by the property tests with ASCENT_PROP_SEED=4 once they drew
    // closed-loop targeting too (this case flies the seed's sequence).
    let stage = |name: &str, dry_mass_kg: f64, propellant_kg: f64, mass_flow_kg_s: f64, sl: f64, vac: f64| Stage {
        name: name.into(),
        dry_mass_kg,
        propellant_kg,
        engines: vec![Engine { count: 1, mass_flow_kg_s, exhaust_velocity_sl_m_s: sl, exhaust_velocity_vac_m_s: vac }],
        burns_with_next: false,
        ignitions: None,
    };
    let v = Vehicle::new(
        "dipper",
        vec![
            stage(
                "s1",
                10.0,
                571_731.974_511_201_7,
                8_447.488_812_608_737,
                1_546.204_944_853_663_6,
                1_719.556_275_237_756_6,
            ),
            stage("s2", 115_523.800_197_586, 10.0, 11_735.463_332_886_784, 500.0, 500.0),
            stage("s3", 10.0, 482_798.311_170_046_45, 9_469.464_249_471_47, 500.0, 500.0),
        ],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap();
    let mut body = Body::kerbin();
    body.atmosphere = Atmosphere::Vacuum;
    let m = Mission {
        body,
        launch: LaunchSite {
            latitude_rad: -0.098_055_516_358_710_9,
            longitude_rad: 0.0,
            altitude_m: 2_856.031_905_955_099,
            azimuth_rad: 0.0,
        },
        target: Target::circular(71_171_434.525_932_13),
        guidance: Guidance::PitchTable(ascent_core::PitchTable {
            axis: TableAxis::Altitude,
            points: vec![(14_356.039_356_060_54, 0.574_031_172_947_847)],
        }),
        throttle: ThrottleLimits::default(),
        drag: false,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let options =
        Options { rtol: 1e-4, max_time_s: 315.565_951_925_901_2, sample_interval_s: None, ..Options::default() };
    let f = ascent_core::simulate(&v, &m, &options).unwrap();
    assert_eq!(f.outcome, Outcome::Impact);
    assert!(f.end_altitude_m.abs() < 1.0, "impact at {} m", f.end_altitude_m);
    assert!(f.end_t_s < 64.0, "impact at t = {} s (the burnout is at 67.7 s)", f.end_t_s);
    // The same flight at a tolerance tight enough to step through the dip.
    let tight = ascent_core::simulate(&v, &m, &Options { rtol: 1e-9, ..options }).unwrap();
    assert_eq!(tight.outcome, Outcome::Impact);
    assert!((tight.end_t_s - f.end_t_s).abs() < 0.5, "{} s against {} s at rtol 1e-9", f.end_t_s, tight.end_t_s);
}

#[test]
fn regress_dv_residual_jumps_where_a_radial_flight_stops() {
    // Fixed (was: in dynamics.rs Segment::rhs() (line 475) the loss integrands use
    // v̂ = v/|v| (the net acceleration's direction below MIN_SPEED_M_S), so on a radial path
    // (straight up on a non-rotating body) the gravity-loss rate -g·v̂ jumps from +g to -g
    // where the vehicle stops and falls back. In a coast the Apoapsis event splits the
    // segment there; under power nothing does, DP45 steps across the jump and its error
    // estimate misses most of it: residual 1.7e-3 m/s of 443 m/s ideal at rtol 1e-8 (the
    // spec's bound is 4.4e-4), 5e-6 at 1e-10, 2e-6 at 1e-12. An event on the radial velocity (or on |v| = 0) while
    // the horizontal speed is nil would make the stop a segment boundary.
    //
    // A 20 kg kick stage burns 0.2 s, then the hover stage (thrust-to-weight 0.5) slows the
    // climb, stops it at about 18 s and brakes the fall until the impact at 59 s.
    let stage = |name: &str, dry_kg: f64, propellant_kg: f64, mass_flow_kg_s: f64| Stage {
        name: name.into(),
        dry_mass_kg: dry_kg,
        propellant_kg,
        engines: vec![Engine {
            count: 1,
            mass_flow_kg_s,
            exhaust_velocity_sl_m_s: 3000.0,
            exhaust_velocity_vac_m_s: 3000.0,
        }],
        burns_with_next: false,
        ignitions: None,
    };
    let v = Vehicle::new(
        "hop",
        vec![stage("kick", 10.0, 10.0, 50.0), stage("hover", 100.0, 100.0, 0.5 * 200.0 * 9.81 / 3000.0)],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap();
    let up = Guidance::PitchTable(ascent_core::PitchTable {
        axis: TableAxis::Time,
        points: vec![(0.0, 90f64.to_radians())],
    });
    let m = Mission { target: Target::circular(1e6), ..mission(up, 10.0) };
    let f = ascent_core::simulate(&v, &m, &Options { rtol: 1e-8, max_time_s: 1000.0, ..Options::default() }).unwrap();
    assert_eq!(f.outcome, Outcome::Impact);
    let dv = f.delta_v;
    assert!(
        dv.residual_m_s.abs() <= 1e-6 * dv.ideal_m_s.max(1.0),
        "residual {:e} m/s of {} m/s ideal at rtol 1e-8",
        dv.residual_m_s,
        dv.ideal_m_s
    );
}

#[test]
fn regress_q_limiter_kink_is_stepped_over_at_loose_tolerance() {
    // Fixed (was: the dynamic-pressure limiter makes the right-hand side non-smooth
    // (dynamics.rs derive(): throttle = min(1, 1 - Q_LIMITER_GAIN·(q/q_max - 1)).max(0)), and
    // its engagement is an event located afterwards on the dense output of a step that has
    // already integrated across it (integrate.rs dopri5(): check_events() on the accepted
    // step, then `dense.t_stop = te`). With loose tolerance the step is long, the interpolant
    // is fitted through the kink, and everything read from it is off by far more than the
    // tolerance: at rtol 1e-4 the limit engages at 6.43 s instead of 4.57 s (1.9 s late), and
    // the telemetry mass *rises* by 400 kg between samples while the throttle reads 1. A
    // discontinuity found inside a step should end the step there (redo it up to the event)
    // before anything is interpolated or located on it.
    let v = Vehicle::new(
        "heavy",
        vec![Stage {
            name: "core".into(),
            dry_mass_kg: 10.0,
            propellant_kg: 5e5,
            engines: vec![Engine {
                count: 1,
                mass_flow_kg_s: 14_000.0,
                exhaust_velocity_sl_m_s: 500.0,
                exhaust_velocity_vac_m_s: 500.0,
            }],
            burns_with_next: false,
            ignitions: None,
        }],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap();
    let m = Mission {
        body: Body::earth(),
        launch: LaunchSite { latitude_rad: 0.0, longitude_rad: 0.0, altitude_m: 580.0, azimuth_rad: 0.0 },
        target: Target::circular(22_000.0),
        guidance: Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger: ascent_core::KickTrigger::Altitude(0.0),
            kick_angle_rad: 0.6403175527386537,
        }),
        throttle: ThrottleLimits { max_acceleration_g: None, max_dynamic_pressure_pa: Some(7500.0) },
        drag: false,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let fly = |rtol: f64| {
        ascent_core::simulate(
            &v,
            &m,
            &Options { rtol, max_time_s: 10.0, sample_interval_s: Some(0.25), ..Options::default() },
        )
        .unwrap()
    };
    let q_on = |f: &Flight| f.events.iter().find(|e| e.name == "q-limit-on").map(|e| e.t_s).unwrap();
    let (loose, tight) = (fly(1e-4), fly(1e-10));
    let rise = loose.samples.windows(2).map(|w| w[1].mass_kg - w[0].mass_kg).fold(0.0, f64::max);
    // Fixed: was 400 kg (8 times the tolerance) before kinks ended steps; the
    // sampled u is now also held between its step's ends. 6 kg of a 5e5 kg
    // vehicle (1.3e-5) is what rtol 1e-4 allows an interpolated event state.
    let m0 = v.lift_off_mass();
    assert!(rise <= 1e-4 * m0, "the mass rises by {rise} kg between samples at rtol 1e-4");
    // Fixed: a step that finds a kink inside itself is redone to end just past
    // it. What remains is the trajectory's own error, which converges: measured
    // 4.701, 4.645, 4.611, 4.581, 4.576 s at rtol 1e-4 … 1e-8 against 4.5748 s.
    assert!((q_on(&loose) - q_on(&tight)).abs() < 0.15, "rtol 1e-4: {} vs {}", q_on(&loose), q_on(&tight));
    let mid = fly(1e-8);
    assert!((q_on(&mid) - q_on(&tight)).abs() < 2e-3, "rtol 1e-8: {} vs {}", q_on(&mid), q_on(&tight));
}

#[test]
fn regress_dv_identity_bound_on_a_hop_that_uses_little_of_the_vehicles_dv() {
    // Fixed (the bound: not a physics bug. The residual is integration
    // error, -3.6e-4 m/s at rtol 1e-8, -3.8e-6 at 1e-10, -1.9e-8 at 1e-12,
    // but the bound asked of the identity, |residual| <= 1e-6·max(1, ideal)
    // at rtol <= 1e-8, cannot hold here: flight settings() scale the
    // absolute tolerance of velocities and Δv integrals by min(v_circ, the
    // vehicle's Δv) (2426 m/s here, atol 2.4e-5 m/s at rtol 1e-8), while this
    // 10 ms hop (lift-off at 0.017 s as the mass falls through the weight,
    // impact at 0.028 s) spends 0.27 m/s, so its bound was 1e-6 m/s, 24
    // times below one step's tolerance.) The bound is now the specification's
    // plus what the step-size control allows, derived in `dv_tolerance`; and
    // the residual still falls as the tolerance does.
    let v = single_stage(10.0, 2087.783442933724, 41.144456001292006, 500.0);
    let kick = Guidance::GravityTurn(ascent_core::GravityTurn {
        trigger: ascent_core::KickTrigger::Altitude(0.0),
        kick_angle_rad: 0.5f64.to_radians(),
    });
    let m = Mission { target: Target::circular(1.0), ..mission(kick, 0.0) };
    let fly = |rtol| ascent_core::simulate(&v, &m, &Options { rtol, max_time_s: 10.0, ..Options::default() }).unwrap();
    let f = fly(1e-8);
    assert_eq!(f.outcome, Outcome::Impact);
    let dv = &f.delta_v;
    let bound = 1e-6 * dv.ideal_m_s.max(1.0) + dv_tolerance(&m.body, 1e-8, &f);
    assert!(
        dv.residual_m_s.abs() <= bound,
        "residual {:e} m/s of {} m/s ideal at rtol 1e-8 (bound {bound:e})",
        dv.residual_m_s,
        dv.ideal_m_s
    );
    // Integration error: a hundred times tighter, at least ten times smaller.
    let fine = fly(1e-10);
    assert!(fine.delta_v.residual_m_s.abs() <= 0.1 * dv.residual_m_s.abs(), "{:e}", fine.delta_v.residual_m_s);
}

/// The integration error the Δv identity may show, m/s (as
/// `dv_identity_tolerance` in properties.rs): each adaptive step keeps the
/// RMS of e_i / (atol_i + rtol·|y_i|) over the 11 state components at most
/// 1, so one component's local error is at most √11 of its tolerance, with
/// atol ≤ rtol·v_circ for velocities and Δv integrals and |y| ≤ 2·ideal; the
/// residual sums four integrals and |v| (√3 of three components): per step
/// (4 + √3)·√11·rtol·(v_circ + 2·ideal), added over the accepted steps and
/// one interpolated state per recorded event (the integrals are
/// quadratures, without feedback).
fn dv_tolerance(body: &Body, rtol: f64, f: &Flight) -> f64 {
    let v_circ = (body.mu_m3_s2 / body.radius_m).sqrt();
    let per_step = (4.0 + 3f64.sqrt()) * 11f64.sqrt() * rtol * (v_circ + 2.0 * f.delta_v.ideal_m_s);
    per_step * (f.solver.accepted_steps + f.events.len() as u64) as f64
}

#[test]
fn regress_rk4_unstable_step_hidden_by_a_spurious_event() {
    // Fixed (was: integrate.rs rk4() judged stability (h·λ > RK4_STABILITY_LIMIT,
    // line 740) only on steps free of events ("a step across an event may see a kink, not
    // stiffness"). Here, after the third stage separates at 11.99 s, a 2 t vehicle with
    // Cd·A = 15 m² meets 3 MN of drag at 670 m/s: the drag relaxation rate ρ·Cd·A·v/m is
    // about 4.5 /s, h·λ ≈ 5.8 at h = 1.3 s. The unstable step's end state is garbage whose
    // Keplerian apoapsis passes the target, so the step "has an event" (a cut-off at
    // 12.9 s that DP45 never finds), escapes the check, and the state at the event comes
    // from the same unstable sub-step; the coast then runs at 5e13 m/s and the flight ends
    // in an "impact" 117 km below the surface (end_altitude_m = -116 877 m). DP45 and RK4
    // at 0.1 s: no cut-off, out of propellant at 15.43 s, 3.3 km up. Judge the stability
    // on the sub-step to the located event too (τ·λ), or refuse when the event state is
    // not credible.
    let stage = |name: &str, dry: f64, propellant: f64, flow: f64, sl: f64, vac: f64, with_next: bool| Stage {
        name: name.into(),
        dry_mass_kg: dry,
        propellant_kg: propellant,
        engines: vec![Engine {
            count: 1,
            mass_flow_kg_s: flow,
            exhaust_velocity_sl_m_s: sl,
            exhaust_velocity_vac_m_s: vac,
        }],
        burns_with_next: with_next,
        ignitions: None,
    };
    let v = Vehicle::new(
        "draggy",
        vec![
            stage("s1", 10.0, 198148.2633922785, 17110.823717105755, 737.1824314167485, 1051.5978854264763, true),
            stage("s2", 10.0, 10.0, 23182.89590158636, 500.0, 500.0, false),
            stage("s3", 92477.06973458943, 151.50072304377377, 366.98311743665295, 500.0, 500.0, true),
            stage("s4", 10.0, 2300.8722436244866, 597.5429196577891, 500.0, 3674.902580334611, false),
        ],
        0.0,
        Aero::constant(0.38154360968531575, 39.97771501098284),
    )
    .unwrap();
    let m = Mission {
        body: Body::kerbin_seed(),
        target: Target::circular(42721.440770076144),
        drag: true,
        ..mission(Guidance::Exponential(ascent_core::Exponential { tau_s: 10.0 }), 0.0)
    };
    let o = Options { method: Method::Rk4 { step_s: 1.2976757796787333 }, max_time_s: 4209.0, ..Options::default() };
    if let Ok(f) = ascent_core::simulate(&v, &m, &o) {
        let fastest = f.samples.iter().map(|s| s.speed_m_s).fold(0.0, f64::max);
        assert!(f.cutoff.is_none(), "a cut-off at {:?} s that DP45 never finds", f.cutoff.map(|c| c.t_s));
        assert!(f.end_altitude_m >= -1.0, "outcome {:?} at {} m", f.outcome, f.end_altitude_m);
        assert!(fastest < 1e4, "speed {fastest} m/s");
    }
}

#[test]
fn regression_helpers_build_valid_inputs() {
    // The reproducers above are only meaningful if their inputs are valid.
    for g in [pitch_45(), Guidance::Exponential(ascent_core::Exponential { tau_s: 5.0 })] {
        assert!(mission(g, 0.0).validate().is_ok());
    }
    assert!(liftable().validate().is_ok());
    let _ = Atmosphere::Vacuum;
}

/// Fixed (was: runs for minutes, then `TooManySteps`; found by
/// `prop_outcome_is_consistent` with a random seed, present before the
/// restructuring, 6133791): with both throttle limits active and no drag
/// area, the dynamic-pressure limiter settles with q − q_max ≈ ±1e-8, so its
/// kink event changed sign on nearly every step and each step was redone to
/// end just past it, pinning the step near 1e-5 s. It passes on the code
/// since the event location was reworked (not bisected; not the redo limit
/// `MAX_KINK_REDOS`: it passes with that limit removed too), in a few
/// hundred steps and 0.01 s in the dev profile.
#[test]
fn regress_throttle_limiter_chatter_at_both_limits() {
    use ascent_core::{KickTrigger, LaunchSite as Site};
    let e = |count, mass_flow_kg_s, exhaust_velocity_sl_m_s, exhaust_velocity_vac_m_s| Engine {
        count,
        mass_flow_kg_s,
        exhaust_velocity_sl_m_s,
        exhaust_velocity_vac_m_s,
    };
    let vehicle = Vehicle {
        name: "random".into(),
        stages: vec![
            Stage {
                name: "s1".into(),
                dry_mass_kg: 2689.646267236852,
                propellant_kg: 14.245917353560435,
                engines: vec![e(8, 652.1871393491972, 702.052722245952, 889.4624386349898)],
                burns_with_next: false,
                ignitions: None,
            },
            Stage {
                name: "s2".into(),
                dry_mass_kg: 36671.94727772435,
                propellant_kg: 298.2823874704611,
                engines: vec![
                    e(7, 8.46759947586959, 556.1517516336769, 1051.9765502956213),
                    e(4, 71.96760316186754, 538.9408333316876, 2185.081475155074),
                    e(3, 129.75608656719172, 1434.4716024511092, 2272.2147714381067),
                ],
                burns_with_next: false,
                ignitions: None,
            },
            Stage {
                name: "s3".into(),
                dry_mass_kg: 651.7367780253516,
                propellant_kg: 8469.307556363956,
                engines: vec![e(4, 67.41011394179185, 1329.4815531900167, 2267.2020239908406)],
                burns_with_next: false,
                ignitions: None,
            },
        ],
        payload_kg: 6659.458144929749,
        aero: Aero::constant(0.41911913176403615, 0.0),
        sequence: Default::default(),
    };
    let mission = Mission {
        body: Body {
            name: "kerbin".into(),
            mu_m3_s2: 3531600000000.0,
            radius_m: 600000.0,
            rotation_rate_rad_s: 0.0,
            atmosphere: Atmosphere::Exponential {
                surface_density_kg_m3: 1.225,
                surface_pressure_pa: 101325.0,
                scale_height_m: 5600.0,
                top_altitude_m: 70000.0,
            },
            oblateness: None,
            gravity: Default::default(),
            flattening: None,
            ground: Default::default(),
        },
        launch: Site {
            latitude_rad: 0.6461678526580182,
            longitude_rad: 0.0,
            altitude_m: 3169.084275498029,
            azimuth_rad: 3.7629338393320384,
        },
        target: Target { apoapsis_altitude_m: 3462.436056769687, periapsis_altitude_m: 383.98582155830866 },
        guidance: Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger: KickTrigger::Altitude(8510.770248876875),
            kick_angle_rad: 0.49616410179564957,
        }),
        throttle: ThrottleLimits {
            max_acceleration_g: Some(6.817316184838587),
            max_dynamic_pressure_pa: Some(655.7355734228858),
        },
        drag: true,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let options = Options {
        method: Method::DormandPrince45,
        rtol: 1.5417595604949747e-9,
        max_step_s: 100.0,
        max_time_s: 405.47089111180253,
        sample_interval_s: Some(5.342052430326866),
    };
    let f = ascent_core::simulate(&vehicle, &mission, &options);
    let f = f.unwrap();
    // 119 accepted and 43 rejected steps when it passed first; chattering
    // pinned the step near 1e-5 s for 405 s of flight (millions of steps).
    assert!(f.solver.accepted_steps + f.solver.rejected_steps < 10_000, "{:?}", f.solver);
}

#[test]
fn regress_a_sample_below_the_ground_before_a_late_impact() {
    // Fixed (was: found by the property tests with ASCENT_PROP_SEED=11
    // ASCENT_PROP_SCALE=40, outcome-consistent, kept as
    // `prop_outcome_is_consistent_seed_11_draw_5883` in properties.rs: one
    // stage on the rotating Earth, from a pad at 0 m, pitched 77° at lift-off
    // with a thrust-to-weight ratio just above 1 at rtol 2.2e-8. Its vertical
    // thrust is below its weight, so it sinks from the pad; the first step
    // after lift-off was 18.2 s long (46.97 s to 65.1 s) and both its ends
    // were above the ground, 5.15 m under it at t = 58 s in between. The
    // hidden-crossing search looks into a step only when the slope at its
    // start is ≤ 0 (falling or at rest), and the slope there, r·v/R with v
    // the pad's rotation ω×r, came out +2.9e-16 m/s: rounding noise read as
    // climbing. The flight flew on to a late "impact" at 65 s. The altitude
    // events' slope is now exactly 0 within the rounding of r·v
    // (dynamics.rs, `vertical_slope`), so the step is searched and the
    // impact found 0.09 s after lift-off.)
    let v = Vehicle::new(
        "skimmer",
        vec![Stage {
            name: "s1".into(),
            dry_mass_kg: 10.000000000000002,
            propellant_kg: 37_965.592_622_442_4,
            engines: vec![
                Engine {
                    count: 1,
                    mass_flow_kg_s: 111.429_679_153_607_96,
                    exhaust_velocity_sl_m_s: 2_573.270_385_958_463_5,
                    exhaust_velocity_vac_m_s: 2_744.798_267_313_416_5,
                },
                Engine {
                    count: 1,
                    mass_flow_kg_s: 34.453_623_279_305_03,
                    exhaust_velocity_sl_m_s: 500.0,
                    exhaust_velocity_vac_m_s: 500.0,
                },
            ],
            burns_with_next: false,
            ignitions: None,
        }],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap();
    let m = Mission {
        body: Body::earth(),
        launch: LaunchSite {
            latitude_rad: -0.253_520_294_732_812,
            longitude_rad: 0.0,
            altitude_m: 0.0,
            azimuth_rad: 10.372_220_113_384_055,
        },
        target: Target::circular(1.0),
        guidance: Guidance::PitchTable(ascent_core::PitchTable {
            axis: TableAxis::Altitude,
            points: vec![(0.0, 1.343_120_862_354_418_9)],
        }),
        throttle: ThrottleLimits::default(),
        drag: false,
        cutoff: Cutoff::Keplerian,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let options = Options {
        rtol: 2.193_805_968_775_263e-8,
        max_time_s: 93.157_854_887_428_95,
        sample_interval_s: Some(0.5),
        ..Options::default()
    };
    let f = ascent_core::simulate(&v, &m, &options).unwrap();
    // Every sample at or above the ground (the impact event a millimetre
    // under it), and the flight ends in the impact it sank into.
    assert!(lowest_altitude(&f) >= 2.0 * ascent_core::GROUND_M, "{} m below the ground", -lowest_altitude(&f));
    assert_eq!(f.outcome, Outcome::Impact);
    let lift_off = f.events.iter().find(|e| e.name == "lift-off").map(|e| e.t_s).unwrap();
    assert!(f.end_t_s - lift_off < 1.0, "impact {} s after lift-off", f.end_t_s - lift_off);
}

#[test]
fn regress_a_kink_a_few_ulps_past_the_step_start_is_not_redone_into_an_underflow() {
    // Fixed (was: a q-limited powered apex at rtol 1e-13 chattered at the
    // dynamic-pressure limit, each kink located a little further on, until
    // one lay 9e-15 s past the step's start: the step redone to end just past
    // it was shorter than 8 ulps of t and the flight failed with "step size
    // underflow at t = 69.81 s". A kink that close is now taken inside the
    // step. Found by the property tests (dv-residual-converges, seed 8).)
    let stage = |name: &str, dry_mass_kg: f64, propellant_kg: f64, engines: Vec<Engine>| Stage {
        name: name.into(),
        dry_mass_kg,
        propellant_kg,
        engines,
        burns_with_next: false,
        ignitions: None,
    };
    let engine = |count: u32, mass_flow_kg_s: f64, vac: f64| Engine {
        count,
        mass_flow_kg_s,
        exhaust_velocity_sl_m_s: 500.0,
        exhaust_velocity_vac_m_s: vac,
    };
    let v = Vehicle::new(
        "chatter",
        vec![
            stage("s1", 10.0, 144_800.293_521_229_3, vec![engine(7, 413.667_333_220_782_6, 1_058.572_853_837_876_2)]),
            stage(
                "s2",
                10.0,
                10.0,
                vec![
                    engine(1, 67.568_660_118_828_8, 4_283.017_310_768_742),
                    engine(1, 419.263_305_372_395_7, 553.600_150_472_177_1),
                ],
            ),
            stage(
                "s3",
                9_008.244_761_554_854,
                44_150.156_618_734_436,
                vec![engine(1, 936.672_328_647_624_5, 556.550_910_016_397_9)],
            ),
        ],
        0.0,
        Aero::constant(0.0, 0.0),
    )
    .unwrap();
    let m = Mission {
        body: Body::kerbin().without_rotation(),
        launch: LaunchSite {
            latitude_rad: -24.909_543f64.to_radians(),
            longitude_rad: 0.0,
            altitude_m: 2_460.772_917_826_812_3,
            azimuth_rad: 109.809_14f64.to_radians(),
        },
        target: Target::circular(7_490.838_784_544_507),
        guidance: Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger: ascent_core::KickTrigger::Speed(269.695_460_317_257_1),
            kick_angle_rad: 0.5f64.to_radians(),
        }),
        throttle: ThrottleLimits { max_acceleration_g: None, max_dynamic_pressure_pa: Some(10_110.201_805_545_004) },
        drag: false,
        cutoff: Cutoff::FlatField,
        targeting: Default::default(),
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    for rtol in [1e-11, 1e-12, 1e-13] {
        let f = ascent_core::simulate(&v, &m, &Options { rtol, ..Options::default() })
            .unwrap_or_else(|e| panic!("rtol {rtol:e}: {e}"));
        assert_eq!(f.outcome, Outcome::Impact, "rtol {rtol:e}");
    }
}

/// Fixed (was: found by the property tests with ASCENT_PROP_SEED=32
/// ASCENT_PROP_SCALE=40, outcome-consistent, before and after the
/// skimmer's fix: a 87 t booster with 10 kg of propellant burning with a
/// 2 t upper stage (thrust-to-weight about 170 once the booster drops at
/// 1.2 ms), a 70 m target, closed-loop upper guidance, RK4 at 1.87 s while
/// the whole powered flight lasts 0.66 s. The true flight (dopri5, or RK4
/// at 1 ms) climbs to 35 m, the guidance dives it and it hits the ground
/// at t = 0.546 s. Here the cut-off was recorded at t = 0.62 s, 25 m
/// under the ground, and the flight ended suborbital. Cause: RK4 detects
/// events on the step's end values and locates one by re-stepping, g of
/// an RK4 step of length tau from the step's start, then stops at that
/// sub-step's end. But each tau is a different solution: the 1.87 s step
/// straddles the burnout (its last stages thrustless), its end is above
/// the ground and climbing, so neither the apex nor the impact bracketed
/// a crossing (nor did their slopes turn); the 0.60 s sub-step to the
/// located cut-off is falling and 25 m under. Nothing checked the other
/// events at the stop. The dense methods had the same gap: an event
/// located inside a step is read off the interpolant there, whose other
/// events were only checked at the step's end. Now the stop is moved to
/// the earliest event already past its crossing at the stop state
/// (integrate/events.rs, earliest_consistent): here the apex at 0.387 s,
/// then the impact at 0.547 s. Also checked with samples and at shorter
/// steps (0.5 s crossed the burnout the same way: cut-off 89 m under).)
#[test]
fn regress_rk4_step_longer_than_the_burn_puts_an_event_under_the_ground() {
    use ascent_core::{ClosedLoop, Targeting, Upper};
    let engine = |mass_flow_kg_s, exhaust_velocity_sl_m_s, exhaust_velocity_vac_m_s| Engine {
        count: 1,
        mass_flow_kg_s,
        exhaust_velocity_sl_m_s,
        exhaust_velocity_vac_m_s,
    };
    let v = Vehicle::new(
        "random",
        vec![
            Stage {
                name: "s1".into(),
                dry_mass_kg: 87_169.824_649_482_89,
                propellant_kg: 10.000_000_000_000_002,
                engines: vec![engine(8_415.902_018_562_578, 500.0, 500.0)],
                burns_with_next: true,
                ignitions: None,
            },
            Stage {
                name: "s2".into(),
                dry_mass_kg: 10.000_000_000_000_002,
                propellant_kg: 1_953.816_402_447_787,
                engines: vec![engine(2_948.085_970_508_802_3, 1_125.662_596_178_280_9, 2_877.066_353_430_132)],
                burns_with_next: false,
                ignitions: None,
            },
        ],
        0.0,
        Aero::constant(0.083_007_481_821_369_95, 12.350_019_720_460_244),
    )
    .unwrap();
    let m = Mission {
        body: Body::kerbin(),
        launch: LaunchSite { latitude_rad: 0.0, longitude_rad: 0.0, altitude_m: 0.0, azimuth_rad: 0.0 },
        target: Target::circular(70.056_374_991_141_04),
        guidance: Guidance::Exponential(ascent_core::Exponential { tau_s: 10.000_000_000_000_002 }),
        throttle: ThrottleLimits::default(),
        drag: true,
        cutoff: Cutoff::Keplerian,
        targeting: Targeting {
            upper: Upper::ClosedLoop(ClosedLoop {
                engage_altitude_m: None,
                cycle_s: 1.0,
                coast: false,
                ..ClosedLoop::default()
            }),
            ..Default::default()
        },
        yaw: Default::default(),
        wind: Default::default(),
        path: Default::default(),
        schedule: Default::default(),
    };
    let o = Options {
        method: Method::Rk4 { step_s: 1.871_849_612_427_058_5 },
        rtol: 1e-9,
        max_time_s: 10.000_000_000_000_002,
        sample_interval_s: None,
        ..Options::default()
    };
    // The impact event is g = altitude + 1 mm falling through zero,
    // located strictly past the crossing to 1e-10 s (EVENT_TIME_TOLERANCE_S)
    // at 1.6 km/s: a state at most 1 mm + 1 µm under the ground, no lower.
    let floor = ascent_core::GROUND_M - 1e-6;
    for step_s in [1.871_849_612_427_058_5, 0.5] {
        for sample_interval_s in [None, Some(0.01)] {
            let o = Options { method: Method::Rk4 { step_s }, sample_interval_s, ..o };
            let f = ascent_core::simulate(&v, &m, &o).unwrap();
            let at = format!("step {step_s} s, samples {sample_interval_s:?}");
            assert!(
                lowest_altitude(&f) >= floor,
                "{at}: {} m below the ground ({:?})",
                -lowest_altitude(&f),
                f.outcome
            );
            assert_eq!(f.outcome, Outcome::Impact, "{at}");
            // Where the true flight hits the ground (0.546 s), not after the burn.
            assert!((f.end_t_s - 0.546).abs() < 0.01, "{at}: impact at {} s", f.end_t_s);
        }
    }
}
