//! Speed of writing telemetry rows (BENCHMARKS.md): the binary's CSV writer
//! (`src/export/csv.rs`, compiled in here by path, as the binary has no
//! library target) on the samples of a real Z-MAP flight.
//!
//! `cargo bench --bench csv` — time per batch of rows into a reused
//! in-memory buffer (criterion also prints rows/s), for the current writer,
//! the one before its memo (`csv_before.rs`) and the csv-crate writer
//! (`csv_baseline.rs`); divide by the row count it prints (it also prints
//! how many number cells the memo copied).

#[allow(dead_code, unused_imports)]
#[path = "../src/export/csv.rs"]
mod csv_writer;

mod csv_baseline;
mod csv_before;

use ascent_core::file;
use ascent_core::flight::{self, simulate};
use ascent_core::mission::Options;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

fn rows(c: &mut Criterion) {
    let z = file::load_str(file::ZMAP_TOML).expect("the embedded vehicle loads");
    let mut mission = z.mission.clone();
    mission.drag = true;
    let f = simulate(&z.vehicle, &mission, &Options::default()).expect("the flight runs");
    let names: Vec<String> = z.vehicle.stages.iter().map(|s| s.name.clone()).collect();
    eprintln!("{} rows per batch", f.samples.len());
    let mut group = c.benchmark_group("telemetry csv");
    group.throughput(Throughput::Elements(f.samples.len() as u64));
    let mut out: Vec<u8> = Vec::with_capacity(1 << 20);
    group.bench_function("rows of a Z-MAP flight (drag on, 1 Hz)", |b| {
        b.iter(|| {
            out.clear();
            let mut w = csv_writer::TelemetryWriter::new(&mut out, names.clone());
            for s in &f.samples {
                w.write_row(black_box(s)).expect("writes to memory");
            }
            let _ = w.finish().expect("flushes to memory");
        })
    });
    group.bench_function("rows of a Z-MAP flight (drag on, 1 Hz), writer before the memo", |b| {
        b.iter(|| {
            out.clear();
            let mut w = csv_before::TelemetryWriter::new(&mut out, names.clone());
            for s in &f.samples {
                w.write_row(black_box(s)).expect("writes to memory");
            }
            let _ = w.finish().expect("flushes to memory");
        })
    });
    group.bench_function("rows of a Z-MAP flight (drag on, 1 Hz), writer before (csv crate)", |b| {
        b.iter(|| {
            out.clear();
            let mut w = csv_baseline::TelemetryWriter::new(&mut out, names.clone());
            for s in &f.samples {
                w.write_row(black_box(s)).expect("writes to memory");
            }
            let _ = w.finish().expect("flushes to memory");
        })
    });
    // The three write the same bytes.
    let mut a = csv_writer::TelemetryWriter::new(Vec::new(), names.clone());
    let mut b = csv_baseline::TelemetryWriter::new(Vec::new(), names.clone());
    let mut c = csv_before::TelemetryWriter::new(Vec::new(), names.clone());
    for s in &f.samples {
        a.write_row(s).expect("writes to memory");
        b.write_row(s).expect("writes to memory");
        c.write_row(s).expect("writes to memory");
    }
    eprintln!(
        "{} of {} number cells copied from the memo",
        a.memo_hits(),
        f.samples.len() * (flight::COLUMN_COUNT - 3)
    );
    let a = a.finish().expect("flushes");
    assert_eq!(a, b.finish().expect("flushes"));
    assert_eq!(a, c.finish().expect("flushes"));
    group.finish();
}

criterion_group!(benches, rows);
criterion_main!(benches);
