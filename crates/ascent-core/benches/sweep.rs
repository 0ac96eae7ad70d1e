//! A 10 000-flight sweep through the batch API (`studies::batch::run`):
//! τ × payload over the Z-MAP, on one thread and on every core, no
//! telemetry; the figure reported is flights per second.
//!
//! `cargo bench -p ascent-core --bench sweep` (or `-- --quick` for one short
//! measurement). Criterion's "thrpt" line is in flights/s.

use ascent_core::Options;
use ascent_core::{batch, batch::Axis, batch::FieldPath, batch::Grid};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::ops::ControlFlow;
use std::time::Duration;

const FLIGHTS: u64 = 10_000;

fn sweep(c: &mut Criterion) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("the embedded vehicle loads");
    let field = |p: &str| FieldPath::resolve(p, &z.vehicle, &z.mission).expect("a Z-MAP field");
    let grid = Grid::new(
        vec![field("mission.guidance.tau_s"), field("payload.mass_kg")],
        vec![Axis { start: 100.0, stop: 250.0, n: 100 }, Axis { start: 1000.0, stop: 2400.0, n: 100 }],
    )
    .expect("a 100 × 100 grid");
    assert_eq!(batch::Variants::len(&grid), FLIGHTS);
    let options = Options::default();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut group = c.benchmark_group("sweep");
    group.throughput(Throughput::Elements(FLIGHTS));
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(1));
    for threads in [1, cores] {
        group.bench_function(format!("10000 flights, {threads} thread(s)"), |b| {
            b.iter(|| {
                let mut orbits = 0u64;
                batch::run(&z.vehicle, &z.mission, &options, &grid, 0..FLIGHTS, threads, &mut |row| {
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

criterion_group!(benches, sweep);
criterion_main!(benches);
