//! Speed of whole flights and of their parts: the figures that matter for
//! sweeps and Monte Carlo (BENCHMARKS.md).
//!
//! `cargo bench -p ascent-core --bench flight` — prints, once per case, the
//! right-hand-side evaluations each flight costs, then times:
//! - a Z-MAP flight at rtol 1e-9 and 1e-6 without telemetry (seed mission,
//!   drag on, rotating Kerbin), and with DOP853 at 1e-9 and 1e-12;
//! - the seed mission at 1e-9 with 1 Hz telemetry (discarded, and collected);
//! - one right-hand-side evaluation (powered, in the atmosphere, with drag);
//! - the reference flight to the top of the atmosphere (the phases
//!   tools/bench_scipy.py flies with scipy's DOP853, for the cross-tool ratio).

use ascent_core::Body;
use ascent_core::{Propulsion, Segment, State};

use ascent_core::Options;
use ascent_core::Steer;
use ascent_core::{simulate, simulate_with, Discard, EventName};
use ascent_core::{Method, System};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn flights(c: &mut Criterion) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("the embedded vehicle loads");
    let mut drag = z.mission.clone();
    drag.drag = true;
    let mut kerbin = z.mission.clone();
    kerbin.body = Body::kerbin();
    let cases = [("zmap seed mission", &z.mission), ("zmap drag on", &drag), ("zmap kerbin rotating", &kerbin)];
    for rtol in [1e-9, 1e-6] {
        let options = Options { rtol, sample_interval_s: None, ..Options::default() };
        for (name, mission) in &cases {
            let f = simulate(&z.vehicle, mission, &options).expect("the flight runs");
            eprintln!(
                "{name}, rtol {rtol:e}: {:?}, {} right-hand-side evaluations, {} accepted + {} rejected steps",
                f.outcome, f.solver.rhs_evaluations, f.solver.accepted_steps, f.solver.rejected_steps
            );
            c.bench_function(&format!("{name}, rtol {rtol:e}, no telemetry"), |b| {
                b.iter(|| simulate(black_box(&z.vehicle), black_box(mission), black_box(&options)))
            });
        }
    }
    for rtol in [1e-9, 1e-12] {
        let options = Options { rtol, method: Method::DormandPrince853, sample_interval_s: None, ..Options::default() };
        let f = simulate(&z.vehicle, &z.mission, &options).expect("the flight runs");
        eprintln!("zmap seed mission, dop853 rtol {rtol:e}: {} right-hand-side evaluations", f.solver.rhs_evaluations);
        c.bench_function(&format!("zmap seed mission, dop853 rtol {rtol:e}, no telemetry"), |b| {
            b.iter(|| simulate(black_box(&z.vehicle), black_box(&z.mission), black_box(&options)))
        });
    }
    let options = Options { rtol: 1e-12, sample_interval_s: None, ..Options::default() };
    c.bench_function("zmap seed mission, rtol 1e-12, no telemetry", |b| {
        b.iter(|| simulate(black_box(&z.vehicle), black_box(&z.mission), black_box(&options)))
    });
    // 1 Hz telemetry: made and discarded (the cost inside the flight), and
    // collected into the flight's Vec (what `simulate` does).
    let with_telemetry = Options { sample_interval_s: Some(1.0), ..Options::default() };
    let f = simulate(&z.vehicle, &z.mission, &with_telemetry).expect("the flight runs");
    eprintln!("zmap seed mission, 1 Hz telemetry: {} samples", f.samples.len());
    c.bench_function("zmap seed mission, rtol 1e-9, telemetry every 1 s (discarded)", |b| {
        b.iter(|| simulate_with(black_box(&z.vehicle), black_box(&z.mission), black_box(&with_telemetry), &mut Discard))
    });
    c.bench_function("zmap seed mission, rtol 1e-9, telemetry every 1 s (collected)", |b| {
        b.iter(|| simulate(black_box(&z.vehicle), black_box(&z.mission), black_box(&with_telemetry)))
    });
}

/// The independent check's flight (tests/data/reference-flight.toml: Z-MAP on
/// rotating Kerbin with drag) from the pad to the top of the atmosphere, the
/// phases tools/reference_flight.py flies with scipy: the Rust side of the
/// cross-tool ratio (tools/bench_scipy.py runs both).
fn reference_flight(c: &mut Criterion) {
    let text = include_str!("../tests/data/reference-flight.toml");
    let z = ascent_core::load_str(text).expect("the reference vehicle loads");
    let full = Options { rtol: 1e-12, sample_interval_s: None, ..Options::default() };
    let f = simulate(&z.vehicle, &z.mission, &full).expect("the flight runs");
    let Some(exit) = f.events.iter().find(|e| e.name == EventName::AtmosphereExit) else {
        panic!("the reference flight leaves the atmosphere");
    };
    for (label, method) in [("dopri5", Method::DormandPrince45), ("dop853", Method::DormandPrince853)] {
        for rtol in [1e-9, 1e-10, 1e-12] {
            let options = Options { rtol, method, sample_interval_s: None, max_time_s: exit.t_s, ..Options::default() };
            let f = simulate(&z.vehicle, &z.mission, &options).expect("the flight runs");
            let p = f.end_position_m;
            eprintln!(
                "reference flight to atmosphere exit, {label} rtol {rtol:e}: {} right-hand-side evaluations, end t {} s, r [{}, {}, {}] m",
                f.solver.rhs_evaluations, f.end_t_s, p[0], p[1], p[2]
            );
            c.bench_function(&format!("reference flight to atmosphere exit, {label} rtol {rtol:e}"), |b| {
                b.iter(|| simulate(black_box(&z.vehicle), black_box(&z.mission), black_box(&options)))
            });
        }
    }
}

/// One right-hand-side evaluation: powered flight in Kerbin's atmosphere with
/// drag and the seed's exponential pitch program (the ascent's common case).
fn rhs(c: &mut Criterion) {
    let body = Body::kerbin_seed();
    let propulsion = Propulsion { thrust_vac_n: 454_000.0, thrust_pressure_n: -58_000.0, mass_flow_kg_s: 305.9 };
    let mut seg = Segment::point_mass(body.mu_m3_s2, body.radius_m, propulsion, 20_980.0, Steer::Exponential(170.0));
    seg.environment = ascent_core::CoRotating {
        atmosphere: body.atmosphere,
        rotation_rate_rad_s: 0.0,
        wind: ascent_core::WindTable::CALM,
    };
    seg.p_sl = 101_325.0;
    seg.cd_area_m2 = 0.3 * 2.0;
    seg.mass_floor_kg = 5_000.0;
    seg.plane_normal = ascent_core::Vec3::new(0.0, 0.0, 1.0);
    let r = body.radius_m + 8_000.0;
    let y: State = [r, 0.0, 0.0, 300.0, 250.0, 0.0, 20.0, 700.0, 150.0, 20.0, 5.0];
    let mut dy = [0.0; 11];
    seg.rhs(20.0, &y, &mut dy);
    assert!(dy.iter().all(|v| v.is_finite()), "{dy:?}");
    c.bench_function("right-hand side, powered in the atmosphere with drag", |b| {
        b.iter(|| {
            seg.rhs(black_box(20.0), black_box(&y), &mut dy);
            black_box(dy[3])
        })
    });
    // The circularisation burn in vacuum on the null-radial law (the kick
    // stage of the Z-MAP burns for about 300 s: most of a flight's steps).
    let kick = Propulsion { thrust_vac_n: 0.65 * 3089.1, thrust_pressure_n: 0.0, mass_flow_kg_s: 0.65 };
    let mut seg = Segment::point_mass(body.mu_m3_s2, body.radius_m, kick, 245.0, Steer::NullRadial(3089.1));
    seg.mass_floor_kg = 50.0;
    seg.plane_normal = ascent_core::Vec3::new(0.0, 0.0, 1.0);
    let r = body.radius_m + 80_000.0;
    let y: State = [r, 0.0, 0.0, 15.0, 2150.0, 0.0, 30.0, 100.0, 10.0, 0.0, 1.0];
    seg.rhs(20.0, &y, &mut dy);
    assert!(dy.iter().all(|v| v.is_finite()), "{dy:?}");
    c.bench_function("right-hand side, circularisation burn (null-radial law)", |b| {
        b.iter(|| {
            seg.rhs(black_box(20.0), black_box(&y), &mut dy);
            black_box(dy[3])
        })
    });
}

criterion_group!(benches, flights, rhs, reference_flight);
criterion_main!(benches);
