//! Speed of `optimize::optimize` on Betts' Delta III (issue 18: at most 2 s
//! on the 2-core machine, from no hand-made initial guess).
//!
//! `cargo bench -p ascent-core --bench optimize` — prints the time per solve
//! and, once, the final mass, the SQP's iterations and the flights flown.

use ascent_core::{optimize::optimize, optimize::OptimizeOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn solves(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vehicles/delta-iii-gto.toml");
    let text = std::fs::read_to_string(path).expect("vehicles/delta-iii-gto.toml");
    let f = ascent_core::load_str(&text).expect("the Delta III file loads");
    // Betts' problem has no vertical rise.
    let options = OptimizeOptions { vertical_rise_s: 0.0, ..Default::default() };
    let o = optimize(&f.vehicle, &f.mission, &options).expect("the solve runs");
    eprintln!(
        "delta III: {:.3} kg, {:?}, {} iterations, {} flights + {} of the tune",
        o.flight.end_mass_kg, o.sqp.end, o.sqp.iterations, o.sqp.evaluations, o.tune_flights
    );
    let mut group = c.benchmark_group("optimize");
    group.sample_size(10);
    group.bench_function("delta III GTO, apsides", |b| {
        b.iter(|| optimize(black_box(&f.vehicle), black_box(&f.mission), black_box(&options)))
    });
    group.finish();
}

criterion_group!(benches, solves);
criterion_main!(benches);
