//! Speed of writing telemetry rows (BENCHMARKS.md): the binary's CSV writer
//! (`src/export/csv.rs`, compiled in here by path, as the binary has no
//! library target) on the samples of real Z-MAP flights.
//!
//! `cargo bench --bench csv` — time per batch of rows into a reused
//! in-memory buffer (criterion also prints rows/s), for the current writer
//! and the csv-crate writer it replaced (`csv_baseline.rs`, the reference
//! of every pass in BENCHMARKS.md), on the drag-on flight (the figure of
//! record) and on the default flight; divide by the row counts it prints.

#[allow(dead_code, unused_imports)]
#[path = "../src/export/csv.rs"]
mod csv_writer;

mod csv_baseline;

use ascent_core::Options;
use ascent_core::{simulate, Sample};
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use std::hint::black_box;

/// Times writing `samples` with one writer type: `$w` is its module.
macro_rules! bench_writer {
    ($group:expr, $label:expr, $w:ident, $samples:expr, $names:expr, $out:expr) => {
        $group.bench_function($label, |b| {
            b.iter(|| {
                $out.clear();
                let mut w = $w::TelemetryWriter::new(&mut *$out, $names.clone());
                for s in $samples {
                    w.write_row(black_box(s)).expect("writes to memory");
                }
                let _ = w.finish().expect("flushes to memory");
            })
        })
    };
}

/// Both writers on one flight's samples, after checking that they write the
/// same bytes.
fn flight_rows(
    group: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>,
    flight: &str,
    samples: &[Sample],
    names: &[String],
) {
    let mut a = csv_writer::TelemetryWriter::new(Vec::new(), names.to_vec());
    let mut b = csv_baseline::TelemetryWriter::new(Vec::new(), names.to_vec());
    for s in samples {
        a.write_row(s).expect("writes to memory");
        b.write_row(s).expect("writes to memory");
    }
    let a = a.finish().expect("flushes");
    assert_eq!(a, b.finish().expect("flushes"));
    eprintln!("{flight}: {} rows per batch", samples.len());
    group.throughput(Throughput::Elements(samples.len() as u64));
    let names = names.to_vec();
    let out = &mut Vec::with_capacity(1 << 20);
    bench_writer!(group, format!("rows of {flight}"), csv_writer, samples, names, out);
    bench_writer!(group, format!("rows of {flight}, writer before (csv crate)"), csv_baseline, samples, names, out);
}

fn rows(c: &mut Criterion) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("the embedded vehicle loads");
    let names: Vec<String> = z.vehicle.stages.iter().map(|s| s.name.clone()).collect();
    let mut group = c.benchmark_group("telemetry csv");
    let mut mission = z.mission.clone();
    mission.drag = true;
    let f = simulate(&z.vehicle, &mission, &Options::default()).expect("the flight runs");
    flight_rows(&mut group, "a Z-MAP flight (drag on, 1 Hz)", &f.samples, &names);
    let f = simulate(&z.vehicle, &z.mission, &Options::default()).expect("the flight runs");
    flight_rows(&mut group, "the default Z-MAP flight (1 Hz)", &f.samples, &names);
    group.finish();
}

criterion_group!(benches, rows);
criterion_main!(benches);
