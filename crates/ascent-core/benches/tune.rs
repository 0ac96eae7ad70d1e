//! Speed of a whole tune (issue 9: the Z-MAP to 80 km well under a second).
//!
//! `cargo bench -p ascent-core --bench tune` — prints the time per tune and,
//! once per case, the flights it flies and whether it reached the target.

use ascent_core::{tune::tune, tune::TuneOptions};
use ascent_core::{Guidance, KickTrigger};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn tunes(c: &mut Criterion) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("the embedded vehicle loads");
    let mut turn = z.mission.clone();
    turn.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
        trigger: KickTrigger::Speed(50.0),
        kick_angle_rad: 5f64.to_radians(),
    });
    let mut slim = z.vehicle.clone();
    slim.aero.reference_area_m2 = std::f64::consts::PI * 1.25 * 1.25 / 4.0;
    let mut kerbin = z.mission.clone();
    kerbin.body = z.body("kerbin", true).expect("a preset");
    kerbin.drag = true;
    let cases = [
        ("zmap 80 km kerbin-seed, exponential", &z.vehicle, &z.mission),
        ("zmap 80 km kerbin-seed, gravity turn", &z.vehicle, &turn),
        ("slim zmap 80 km kerbin drag, exponential", &slim, &kerbin),
    ];
    let options = TuneOptions::default();
    let mut group = c.benchmark_group("tune");
    group.sample_size(20);
    for (name, vehicle, mission) in cases {
        let t = tune(vehicle, mission, &options).expect("the tune runs");
        eprintln!(
            "{name}: reached {}, {} flights flown, {} iterations, {:.1} kg left",
            t.reached, t.flights_flown, t.iterations, t.propellant_left_kg
        );
        group.bench_function(name, |b| b.iter(|| tune(black_box(vehicle), black_box(mission), black_box(&options))));
    }
    group.finish();
}

criterion_group!(benches, tunes);
criterion_main!(benches);
