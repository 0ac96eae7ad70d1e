//! The wind against an independent calculation: a constant 30 m/s from the
//! west changes the air-relative speed and q at max-Q as the flight's own
//! state says (v_air = v − ω×r − w at the max-Q sample, q = ½ρ|v_air|²),
//! and a head or tail wind moves max-Q the right way.

use ascent_core::{load_str, simulate, EventName, Flight, Mission, Options, Vec3, Wind, WindPoint};

const FALCON9: &str = include_str!("data/falcon9.toml");

fn fly(wind: Option<(f64, f64)>) -> (Flight, Mission) {
    let f = load_str(FALCON9).unwrap();
    let mut mission = f.mission.clone();
    if let Some((speed, from_deg)) = wind {
        mission.wind =
            Wind::new(vec![WindPoint { altitude_m: 0.0, speed_m_s: speed, from_rad: from_deg.to_radians() }]);
    }
    mission.validate().unwrap();
    let flight = simulate(&f.vehicle, &mission, &Options::default()).unwrap();
    (flight, mission)
}

#[test]
fn a_west_wind_changes_the_air_speed_and_q_at_max_q_as_the_state_says() {
    let (flight, mission) = fly(Some((30.0, 270.0)));
    let max_q = flight.max_q.unwrap();
    // The reported peak is a max-Q event's sample (the first such event may
    // be a lower local peak).
    let s = flight
        .samples
        .iter()
        .find(|s| s.t_s == max_q.t_s && s.event.as_ref().is_some_and(|e| e.name == EventName::MaxQ))
        .expect("the max-Q sample");
    let r = Vec3::new(s.x_m, s.y_m, s.z_m);
    let v = Vec3::new(s.vx_m_s, s.vy_m_s, s.vz_m_s);
    let omega = mission.body.rotation_rate_rad_s;
    let ground = v - Vec3::new(-omega * r.y, omega * r.x, 0.0);
    // 30 m/s toward the east, along the local east (−y, x, 0)/ρ.
    let rho_xy = (r.x * r.x + r.y * r.y).sqrt();
    let w = Vec3::new(-r.y, r.x, 0.0) * (30.0 / rho_xy);
    let v_air = ground - w;
    let airspeed = v_air.norm();
    assert!((s.surface_speed_m_s - ground.norm()).abs() < 1e-9 * ground.norm(), "ground speed");
    assert!((s.mach * s.speed_of_sound_m_s - airspeed).abs() < 1e-9 * airspeed, "mach·a vs |v_air|");
    let density = mission.body.atmosphere.air(s.altitude_m).density_kg_m3;
    let q = 0.5 * density * airspeed * airspeed;
    assert!((s.dynamic_pressure_pa - q).abs() < 1e-9 * q, "q {} vs ½ρv² {q}", s.dynamic_pressure_pa);
    // A tail wind (the flight heads east, climbing): the air speed is below
    // the ground speed by the wind's share along the path.
    assert!(airspeed < ground.norm() - 10.0, "{airspeed} vs {}", ground.norm());
    assert!((max_q.airspeed_m_s.unwrap() - airspeed).abs() < 1e-9 * airspeed);
    assert!((max_q.q_pa - s.dynamic_pressure_pa).abs() < 1e-9 * q);
}

#[test]
fn a_head_wind_raises_max_q_and_brings_it_lower_a_tail_wind_the_opposite() {
    let (calm, _) = fly(None);
    let (head, _) = fly(Some((30.0, 90.0)));
    let (tail, _) = fly(Some((30.0, 270.0)));
    let (c, h, t) = (calm.max_q.unwrap(), head.max_q.unwrap(), tail.max_q.unwrap());
    assert!(c.airspeed_m_s.is_none());
    assert!(h.q_pa > c.q_pa && c.q_pa > t.q_pa, "q: head {} calm {} tail {}", h.q_pa, c.q_pa, t.q_pa);
    // The calm and head-wind peaks sit on the tropopause (11 km
    // geopotential, 11,019 m: the density's slope jumps there), the tail
    // wind's is higher, past the throttle bucket's end.
    assert!(
        h.altitude_m <= c.altitude_m + 1e-3 && c.altitude_m + 1_000.0 < t.altitude_m,
        "altitude: head {} calm {} tail {}",
        h.altitude_m,
        c.altitude_m,
        t.altitude_m
    );
}

#[test]
fn a_profile_is_flown_across_its_points_without_failing_steps_and_a_zero_scale_is_calm() {
    let f = load_str(FALCON9).unwrap();
    let mut mission = f.mission.clone();
    let points = (0..40)
        .map(|k| WindPoint {
            altitude_m: 1_000.0 * k as f64,
            speed_m_s: 5.0 + (k as f64 * 0.7).sin().abs() * 40.0,
            from_rad: ((200.0 + 7.0 * k as f64) % 360.0).to_radians(),
        })
        .collect();
    mission.wind = Wind::new(points);
    mission.validate().unwrap();
    let windy = simulate(&f.vehicle, &mission, &Options::default()).unwrap();
    let calm = simulate(&f.vehicle, &f.mission, &Options::default()).unwrap();
    assert_eq!(windy.outcome, calm.outcome);
    // The knots cost steps but not many rejected ones.
    let (w, c) = (windy.solver.rejected_steps, calm.solver.rejected_steps);
    // A few redone steps per point crossed (a kink: `finish_step` redoes
    // the step that reaches it to end just past it, each a rejected step).
    assert!(w <= c + 3 * 40, "rejected steps: windy {w}, calm {c}");
    mission.wind.scale = 0.0;
    // Compared at rtol 1e-11: max-Q falls on the tropopause (11,019 m, a
    // kink of US76), so its q is the speed there, whose global error at
    // rtol 1e-9 is ~1e-6 relative (q 32,768.25 against 32,768.30 at 1e-12),
    // and two flights stepped differently (the still wind's points are
    // events) differ by that much: 1.7e-6 once the pitch table's points
    // were stepped onto, 8e-8 before, by luck.
    let tight = Options { rtol: 1e-11, ..Options::default() };
    let still = simulate(&f.vehicle, &mission, &tight).unwrap();
    let calm = simulate(&f.vehicle, &f.mission, &tight).unwrap();
    let (a, b) = (still.max_q.unwrap(), calm.max_q.unwrap());
    assert!((a.q_pa - b.q_pa).abs() < 1e-7 * b.q_pa, "{a:?} against {b:?}");
}
