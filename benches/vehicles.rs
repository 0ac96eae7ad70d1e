//! Speed of one flight of every library vehicle (`vehicles/*.toml`), as the
//! file flies it: its own mission and guidance, rtol 1e-9, no telemetry
//! (BENCHMARKS.md, "Real vehicles").
//!
//! `cargo bench --bench vehicles` — prints, once per vehicle, the
//! right-hand-side evaluations and steps its flight costs, then times it.
//! `cargo bench --bench vehicles -- falcon9` times one.
//!
//! The heterogeneous sweep (`-- heterogeneous`): the Falcon 9's payload ×
//! target apoapsis grid, 6 × 6 flights from 2 t to LEO (cheap) to 22 t
//! aimed at 40 000 km (every stage burnt out, the longest closed loop), on
//! one thread and on every core: flights that differ in cost, as users
//! sweep them (issue 22). Criterion's "thrpt" line is in flights/s.

use ascent_core::Options;
use ascent_core::{batch, batch::Axis, batch::FieldPath, batch::Grid};
use ascent_core::{simulate, VehicleFile};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Duration;

fn load(name: &str) -> VehicleFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles").join(name);
    let text = std::fs::read_to_string(&path).expect("the vehicle file is readable");
    ascent_core::load_str(&text).expect("every library vehicle loads")
}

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

fn heterogeneous_sweep(c: &mut Criterion) {
    let f = load("falcon9.toml");
    let field = |p: &str| FieldPath::resolve(p, &f.vehicle, &f.mission).expect("a Falcon 9 field");
    let grid = Grid::new(
        vec![field("payload.mass_kg"), field("mission.target.apoapsis_m")],
        vec![Axis { start: 2000.0, stop: 22000.0, n: 6 }, Axis { start: 200e3, stop: 40e6, n: 6 }],
    )
    .expect("a 6 × 6 grid");
    let flights = batch::Variants::len(&grid);
    let options = Options::default();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut group = c.benchmark_group("heterogeneous sweep");
    group.throughput(Throughput::Elements(flights));
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(1));
    for threads in [1, cores] {
        group.bench_function(format!("falcon9 payload x apoapsis, {flights} flights, {threads} thread(s)"), |b| {
            b.iter(|| {
                let mut orbits = 0u64;
                batch::run(&f.vehicle, &f.mission, &options, &grid, 0..flights, threads, &mut |row| {
                    orbits += u64::from(row.outcome.name() == "orbit");
                    ControlFlow::Continue(())
                })
                .expect("the sweep runs");
                orbits
            })
        });
    }
    group.finish();
}

criterion_group!(benches, library_vehicles, heterogeneous_sweep);
criterion_main!(benches);
