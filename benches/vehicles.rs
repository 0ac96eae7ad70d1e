//! Speed of one flight of every library vehicle (`vehicles/*.toml`), as the
//! file flies it: its own mission and guidance, rtol 1e-9, no telemetry
//! (BENCHMARKS.md, "Real vehicles").
//!
//! `cargo bench --bench vehicles` — prints, once per vehicle, the
//! right-hand-side evaluations and steps its flight costs, then times it.
//! `cargo bench --bench vehicles -- falcon9` times one.

use ascent_core::simulate;
use ascent_core::Options;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;

fn library_vehicles(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("the vehicle library is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    let options = Options { sample_interval_s: None, ..Options::default() };
    for path in paths {
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("vehicle").to_string();
        let text = std::fs::read_to_string(&path).expect("the vehicle file is readable");
        let f = ascent_core::load_str(&text).expect("every library vehicle loads");
        let flight = simulate(&f.vehicle, &f.mission, &options).expect("every library vehicle flies");
        eprintln!(
            "{name}: {:?}, {} right-hand-side evaluations, {} accepted + {} rejected steps",
            flight.outcome, flight.solver.rhs_evaluations, flight.solver.accepted_steps, flight.solver.rejected_steps
        );
        c.bench_function(&format!("{name}, one flight, rtol 1e-9"), |b| {
            b.iter(|| simulate(black_box(&f.vehicle), black_box(&f.mission), black_box(&options)))
        });
    }
}

criterion_group!(benches, library_vehicles);
criterion_main!(benches);
