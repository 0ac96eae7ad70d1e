//! BENCHMARKS.md: the figures the binary prints (evaluation and step counts,
//! the tune's flights); its timings are the measurements of their sections.

use super::{assert_quoted, json};
use serde_json::Value;

const DOC: &str = "BENCHMARKS.md";

/// BENCHMARKS.md's evaluations per tolerance (tools/wp_methods.py's table).
#[test]
fn benchmarks_work_precision_table_is_the_binarys() {
    let flight = |m: &str, rtol: &str| json(&["simulate", "--json", "--integrator", m, "--rtol", rtol]);
    let end = |v: &Value| -> Vec<f64> {
        v["end_position_m"].as_array().expect("end_position_m").iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let reference = end(&flight("dop853", "1e-13"));
    let dist = |a: &[f64]| a.iter().zip(&reference).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    // Python's "{:.2e}": two decimals, a signed two-digit exponent.
    let sci = |x: f64| {
        let s = format!("{x:.2e}");
        let (m, e) = s.split_once('e').unwrap();
        let e: i32 = e.parse().unwrap();
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    };
    let mut quotes = Vec::new();
    for rtol in ["1e-06", "1e-07", "1e-08", "1e-09", "1e-10", "1e-11", "1e-12"] {
        let mut row = format!("| {rtol} |");
        for m in ["dopri5", "dop853"] {
            let f = flight(m, rtol);
            row += &format!(" {} | {} m |", f["solver"]["rhs_evaluations"], sci(dist(&end(&f))));
        }
        quotes.push(row);
    }
    assert_quoted(DOC, &quotes);
}

/// (evaluations, accepted, rejected, guidance cycles) of `simulate ARGS --json`.
fn counts(args: &[&str]) -> (u64, u64, u64, Option<u64>) {
    let mut a = vec!["simulate", "--json"];
    a.extend_from_slice(args);
    let v = json(&a);
    let s = |k: &str| v["solver"][k].as_u64().unwrap_or_else(|| panic!("no solver.{k}"));
    (s("rhs_evaluations"), s("accepted_steps"), s("rejected_steps"), v["guidance"]["cycles"].as_u64())
}

fn thousands(n: u64) -> String {
    super::grouped(n as f64, 0)
}

/// The Z-MAP's counts in the targets' table and the flights' table, and
/// the per-vehicle and per-body tables of the issue 22 section.
#[test]
fn benchmarks_evaluation_counts_are_the_binarys() {
    let mut q = Vec::new();
    let (e, a, r, _) = counts(&[]);
    q.push(format!("{e} evaluations ({a} accepted + {r} rejected steps)"));
    q.push(format!("| Z-MAP seed mission, rtol 1e-9, no telemetry | 34.8 µs (33.6–35.1) | {e} ({a} + {r} steps) |"));
    let (e, a, r, _) = counts(&["--rtol", "1e-6"]);
    q.push(format!("| {e} ({a} + {r}) | 142 ns |"));
    let (e, ..) = counts(&["--rtol", "1e-12"]);
    q.push(format!("| 113.6 µs (112.1–114.0) | {e} |"));
    let (e, a, r, _) = counts(&["--drag"]);
    q.push(format!("| 99.5 µs (98.6–103.0) | {e} ({a} + {r}) |"));
    let (e, a, r, _) = counts(&["--body", "kerbin"]);
    q.push(format!("| 47.7 µs (47.7–47.7) | {e} ({a} + {r}) |"));
    for (name, file) in [
        ("Z-MAP", ""),
        ("Falcon 9", "falcon9"),
        ("Soyuz-2.1b", "soyuz-2.1b"),
        ("Saturn V", "saturn-v"),
        ("Atlas V 401", "atlas-v-401"),
        ("Delta III GTO", "delta-iii-gto"),
    ] {
        let path = format!("vehicles/{file}.toml");
        let args: Vec<&str> = if file.is_empty() { vec![] } else { vec![&path] };
        let (e, a, r, c) = counts(&args);
        let c = c.map_or("—".to_string(), thousands);
        q.push(format!("| {name} | {} | {} + {r} | {c} |", thousands(e), thousands(a)));
    }
    for (label, args) in [
        ("Z-MAP on Kerbin (KSP curves), drag on (`--body kerbin --drag`)", &["--body", "kerbin", "--drag"][..]),
        (
            "the same on the exponential Kerbin (`--body kerbin-exponential --drag`)",
            &["--body", "kerbin-exponential", "--drag"],
        ),
        ("Z-MAP on Kerbin, no drag (`--body kerbin`)", &["--body", "kerbin"]),
        ("the same, exponential (`--body kerbin-exponential`)", &["--body", "kerbin-exponential"]),
        ("Z-MAP with `--drag` (default body)", &["--drag"]),
    ] {
        let (e, _, r, _) = counts(args);
        q.push(format!("| {label} | {} | {r} |", thousands(e)));
    }
    let (e, ..) = counts(&["--drag"]);
    q.push(format!("takes {} evaluations, not 1,611", thousands(e)));
    assert_quoted(DOC, &q);
}

/// The flights of the tune bench's three cases, as `ascent tune` flies them.
#[test]
#[ignore = "heavy: run by .ci/run"]
fn benchmarks_tune_flights_are_the_binarys() {
    let flights = |args: &[&str]| {
        let mut a = vec!["tune"];
        a.extend_from_slice(args);
        super::after(&super::run(&a), "atmospheric phase:")
    };
    let dir = tempfile::tempdir().unwrap();
    let slim = super::slim_zmap(&dir);
    let q = vec![format!(
        "2.34 ms, {} flights (exponential); 11.2 ms, 246 flights (gravity turn; `ascent tune --guidance \
         gravity-turn` flies {} today); 4.03 ms, {} flights (slim Z-MAP",
        flights(&[]),
        flights(&["--guidance", "gravity-turn"]),
        flights(&[&slim, "--body", "kerbin", "--drag"])
    )];
    assert_quoted(DOC, &q);
}
