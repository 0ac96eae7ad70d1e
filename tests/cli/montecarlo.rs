//! `ascent montecarlo` end to end: the counter-based stream (same seed, same
//! bytes at any thread count), draws inside their bounds, the summary against
//! the CSV, and bad dispersions files as exit 2 naming file, line, field, value.

use crate::{ascent, repo};
use predicates::prelude::*;
use std::path::{Path, PathBuf};

/// The example dispersions of the Z-MAP.
pub fn example() -> PathBuf {
    repo("docs/campaigns/zmap-dispersions.toml")
}

/// `ascent montecarlo ARGS`; it must succeed. (stdout, stderr)
pub fn montecarlo(args: &[&str]) -> (String, String) {
    let out = ascent().arg("montecarlo").args(args).output().unwrap();
    assert!(out.status.success(), "ascent montecarlo {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    (String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn csv_of(dir: &Path, name: &str, args: &[&str]) -> String {
    let path = dir.join(name);
    let e = example();
    let mut a = vec!["--dispersions", e.to_str().unwrap(), "-o", path.to_str().unwrap()];
    a.extend_from_slice(args);
    montecarlo(&a);
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn the_same_seed_gives_the_same_bytes_with_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let one = csv_of(dir.path(), "1.csv", &["-n", "60", "--seed", "42", "--threads", "1"]);
    let two = csv_of(dir.path(), "2.csv", &["-n", "60", "--seed", "42", "--threads", "2"]);
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 61);
    let other = csv_of(dir.path(), "3.csv", &["-n", "60", "--seed", "43", "--threads", "2"]);
    assert_ne!(one, other);
    // Flight i depends on (seed, i) only: the first 20 of 60 are the 20 of a shorter run.
    let short = csv_of(dir.path(), "4.csv", &["-n", "20", "--seed", "42"]);
    assert!(one.starts_with(&short));
}

#[test]
fn draws_follow_their_declarations() {
    let dir = tempfile::tempdir().unwrap();
    let csv = csv_of(dir.path(), "d.csv", &["-n", "200", "--seed", "1"]);
    let lines: Vec<Vec<f64>> =
        csv.lines().skip(1).map(|l| l.split(',').take(7).map(|x| x.parse().unwrap()).collect()).collect();
    let col = |j: usize| lines.iter().map(|r| r[j]).collect::<Vec<f64>>();
    // Boosters' mass flow: nominal 118.71, 1 % normal.
    let mf = col(1);
    let mean = mf.iter().sum::<f64>() / mf.len() as f64;
    let sd = (mf.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (mf.len() - 1) as f64).sqrt();
    assert!((mean - 118.71).abs() < 0.4, "{mean}");
    assert!((sd / 1.1871 - 1.0).abs() < 0.25, "{sd}");
    // Isp (s): nominal 3138.1/g0, truncated at ±1.5 %.
    let isp0 = 3138.1 / 9.80665;
    assert!(col(2).iter().all(|x| (x / isp0 - 1.0).abs() <= 0.015 + 1e-12));
    // Upper dry mass 788 ± 20 kg, uniform; tau 170 ± 3 s.
    assert!(col(3).iter().all(|x| (768.0..=808.0).contains(x)));
    assert!(col(6).iter().all(|x| (167.0..=173.0).contains(x)));
    assert!(col(6).iter().any(|x| *x < 168.0) && col(6).iter().any(|x| *x > 172.0));
}

#[test]
fn the_summary_agrees_with_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("s.json");
    let csv_path = dir.path().join("m.csv");
    let e = example();
    let (text, _) = montecarlo(&[
        "--dispersions",
        e.to_str().unwrap(),
        "-n",
        "100",
        "--seed",
        "9",
        "--summary-json",
        json.to_str().unwrap(),
        "-o",
        csv_path.to_str().unwrap(),
        // A payload this heavy fails in some of the flights (76 of 100
        // reach orbit with seed 9; 2100 kg did before the weak-last-stage
        // circularisation was fixed, when more flights failed).
        "--payload",
        "2200kg",
    ]);
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let orbits: Vec<&Vec<&str>> = rows.iter().filter(|r| r[7] == "orbit").collect();
    assert_eq!(j["flights"], 100);
    assert_eq!(j["orbits"].as_u64().unwrap() as usize, orbits.len());
    assert!(!orbits.is_empty() && orbits.len() < 100, "the test needs both outcomes: {}", orbits.len());
    let total: u64 = j["outcomes"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(total, 100);
    assert_eq!(j["success_rate"].as_f64().unwrap(), orbits.len() as f64 / 100.0);
    let apo: Vec<f64> = orbits.iter().map(|r| r[9].parse().unwrap()).collect();
    let mean = apo.iter().sum::<f64>() / apo.len() as f64;
    let q = &j["quantities"][0];
    assert_eq!(q["name"], "apoapsis_m");
    assert!((q["mean"].as_f64().unwrap() - mean).abs() < 1e-6 * mean);
    let mut sorted = apo.clone();
    sorted.sort_by(f64::total_cmp);
    let rank = (0.5 * sorted.len() as f64).ceil() as usize;
    let p50 = q["p50"].as_f64().unwrap();
    let accuracy = j["percentile_relative_accuracy"].as_f64().unwrap();
    assert!(accuracy <= 1e-6, "{accuracy}");
    assert!((p50 - sorted[rank - 1]).abs() <= accuracy * p50, "{p50} vs {}", sorted[rank - 1]);
    assert!(text.contains(&format!("success rate (orbit): {:.4}", orbits.len() as f64 / 100.0)), "{text}");
    assert!(text.lines().all(|l| l.chars().count() <= 100), "the summary stays within 100 columns:\n{text}");
    assert!(text.contains("apoapsis_m") && text.contains("propellant_left_kg"), "{text}");
}

fn fails_with(toml: &str, parts: &[&str], field: &str, line: u64) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, toml).unwrap();
    let p = path.to_str().unwrap();
    let out = ascent().args(["montecarlo", "--dispersions", p, "-n", "3", "--seed", "1"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains(p), "{stderr}");
    for part in parts {
        assert!(stderr.contains(part), "{part:?} not in {stderr}");
    }
    let j = crate::json_refusal(ascent().args(["montecarlo", "--json", "--dispersions", p, "-n", "3", "--seed", "1"]));
    assert_eq!(j["file"], p);
    assert_eq!(j["field"], field);
    assert_eq!(j["line"], line);
}

#[test]
fn bad_dispersions_name_file_line_field_and_value() {
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass\"\nkind = \"normal\"\nsigma = 1.0\n",
        &["line 2, column 9", "dispersion[0]: field = \"payload.mass\": unknown field"],
        "dispersion[0].field",
        2,
    );
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsigma = -1.0\n",
        &["line 4", "dispersion[0]: sigma = -1: must be zero or positive"],
        "dispersion[0].sigma",
        4,
    );
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"gauss\"\nsigma = 1.0\n",
        &["kind = \"gauss\": must be normal, uniform or truncated-normal"],
        "dispersion[0].kind",
        3,
    );
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"uniform\"\nmin = 1.0\nmax = 1.0\n",
        &["max = 1: must exceed min = 1"],
        "dispersion[0].max",
        5,
    );
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"truncated-normal\"\nsigma = 1.0\nmin = 0.5\nmax = 3.0\n",
        &["min = 0.5: must be at most the mean 0"],
        "dispersion[0].min",
        5,
    );
    fails_with(
        "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsigma = 1.0\n\n[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsigma = 2.0\n",
        &["dispersion[1]: field = \"payload.mass_kg\": dispersed twice"],
        "dispersion[1].field",
        7,
    );
    ascent()
        .args(["montecarlo", "--dispersions", "/nonexistent/d.toml", "-n", "3", "--seed", "1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("/nonexistent/d.toml: cannot read"));
}

#[test]
fn an_unknown_key_in_a_dispersion_is_an_error_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsgma = 1.0\n").unwrap();
    ascent()
        .args(["montecarlo", "--dispersions", path.to_str().unwrap(), "-n", "3", "--seed", "1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("line 4").and(predicate::str::contains("sgma")));
}

#[test]
fn a_closed_pipe_stops_the_campaign_at_once() {
    // Issue 23, item 5: a broken pipe flew the whole campaign and exited 0.
    let e = example();
    let d = e.to_str().unwrap();
    for (threads, via_stdout) in [(1usize, false), (2, false), (1, true), (2, true)] {
        let t = threads.to_string();
        let args = ["montecarlo", "--dispersions", d, "-n", "200000", "--seed", "1", "--threads", &t, "--quiet"];
        let limit = std::time::Duration::from_secs(120);
        let (secs, code, err) = crate::sweep::first_line_then_close(&args, via_stdout, limit);
        // Quietly, with the status of a SIGPIPE death (128 + 13); with the
        // CSV on stdout the summary would go to stderr, and none is printed.
        assert_eq!((code, err.as_str()), (Some(141), ""), "a closed pipe ends the run quietly with 141");
        // Against a tenth of the campaign (20 000 flights) flown in the same
        // test (see sweep's test: a wave of 1024 flights a thread now takes
        // about a process's start-up; the flights flown after the stop are
        // counted in ascent-core's tests/batch.rs).
        let tenth =
            ["montecarlo", "--dispersions", d, "-n", "20000", "--seed", "1", "--threads", &t, "-o", "/dev/null"];
        crate::sweep::assert_ends_before_half_of(secs, threads, &tenth);
    }
}

#[test]
fn a_campaign_of_a_trillion_flights_is_estimated_before_it_flies() {
    // Issue 23, item 7: `-n 1000000000000` (the cap) started flying with no word.
    let e = example();
    let base = ["montecarlo", "--dispersions", e.to_str().unwrap(), "-n", "1000000000000", "--seed", "1"];
    let out = ascent().args(base).arg("--dry-run").output().unwrap();
    assert!(out.status.success());
    assert!(out.stdout.is_empty(), "a dry run prints no summary");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("ascent montecarlo: 1000000000000 flights, estimated "), "{err}");
    assert!(err.contains("years") || err.contains("days"), "{err}");
    // --quiet does not silence a dry run; in --json mode it is on stderr only.
    let out = ascent().args(base).args(["--dry-run", "--quiet", "--json"]).output().unwrap();
    assert!(out.status.success() && out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("1000000000000 flights"));
    // Flown for real (no CSV file: the summary comes at the end), the
    // estimate comes first, on stderr, after the first flights.
    let (line, _) = crate::tune::first_stderr_line(&base);
    assert!(line.starts_with("ascent montecarlo: 1000000000000 flights, estimated "), "{line}");
    // Above the cap, or past what 64 bits hold: refused, naming the flag and the value.
    for n in ["1000000000001", "99999999999999999999"] {
        ascent()
            .args(["montecarlo", "--dispersions", e.to_str().unwrap(), "-n", n, "--seed", "1"])
            .assert()
            .code(2)
            .stderr(
                predicate::str::contains("--flights")
                    .and(predicate::str::contains(format!("{n}: must be a whole number from 0 to 1000000000000"))),
            );
    }
}

#[test]
fn a_dry_run_writes_no_output_and_no_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, json) = (dir.path().join("o.csv"), dir.path().join("s.json"));
    let e = example();
    let out = ascent()
        .args(["montecarlo", "--dispersions", e.to_str().unwrap(), "-n", "100", "--seed", "1", "--dry-run", "-o"])
        .arg(&csv)
        .arg("--summary-json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!csv.exists() && !json.exists());
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("ascent montecarlo: 100 flights, estimated "));
}

/// `--json` was accepted and ignored (the text came out): it now prints the
/// document `--summary-json` writes, on stdout, and the rows go to `-o`.
#[test]
fn json_prints_the_summary_json_document() {
    let dir = tempfile::tempdir().unwrap();
    let e = example();
    let file = dir.path().join("summary.json");
    let csv = dir.path().join("rows.csv");
    let (stdout, _) = montecarlo(&[
        "--dispersions",
        e.to_str().unwrap(),
        "-n",
        "8",
        "--seed",
        "7",
        "--json",
        "-o",
        csv.to_str().unwrap(),
        "--summary-json",
        file.to_str().unwrap(),
    ]);
    let doc: serde_json::Value = serde_json::from_str(&stdout).expect("JSON on stdout, not the text");
    assert_eq!(stdout, std::fs::read_to_string(&file).unwrap(), "the same document as --summary-json");
    assert_eq!((doc["flights"].as_u64(), doc["seed"].as_u64()), (Some(8), Some(7)));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 9);
    let total: u64 = doc["outcomes"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(total, 8);
    // Without -o: the summary alone.
    let (alone, _) = montecarlo(&["--dispersions", e.to_str().unwrap(), "-n", "8", "--seed", "7", "--json"]);
    assert_eq!(alone, stdout);
}

/// With `--json`, stdout is the summary's: `-o -`, `--plot -` and
/// `--summary-json -` are refused (exit 2, naming the flag).
#[test]
fn json_with_another_output_on_stdout_puts_the_summary_on_stderr() {
    let e = example();
    let d = e.to_str().unwrap();
    let base = ["montecarlo", "--dispersions", d, "-n", "2", "--seed", "1", "--json"];
    // The rows on stdout, the summary document on stderr.
    let out = ascent().args(base).args(["-o", "-"]).output().unwrap();
    assert!(out.status.success());
    let csv = String::from_utf8(out.stdout).unwrap();
    assert!(csv.starts_with("index,") && csv.lines().count() == 3, "{csv}");
    let doc: serde_json::Value = serde_json::from_slice(&out.stderr).unwrap();
    assert!(doc.is_object(), "{doc}");
    // --summary-json - writes the document to stdout; --json's copy goes to stderr.
    let out = ascent().args(base).args(["--summary-json", "-"]).output().unwrap();
    assert!(out.status.success());
    let on_stdout: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let on_stderr: serde_json::Value = serde_json::from_slice(&out.stderr).unwrap();
    assert_eq!(on_stdout, on_stderr);
}

/// A jettison's, a throttle bucket's and a cut-off's numbers are field
/// paths of the dispersions too (uniform deviations in the key's unit).
#[test]
fn the_event_plans_numbers_can_be_dispersed() {
    let dir = tempfile::tempdir().unwrap();
    let file = crate::sweep::every_number_file(dir.path());
    let dispersions = dir.path().join("d.toml");
    std::fs::write(
        &dispersions,
        "[[dispersion]]\nfield = \"jettison.fairing.mass_kg\"\nkind = \"uniform\"\nmin = -20.0\nmax = 20.0\n\n\
         [[dispersion]]\nfield = \"stage.upper.throttle_bucket.level\"\nkind = \"uniform\"\nmin = -0.1\nmax = 0.1\n\n\
         [[dispersion]]\nfield = \"stage[0].engines[0].cutoff.time_s\"\nkind = \"uniform\"\nmin = -2.0\nmax = 2.0\n",
    )
    .unwrap();
    let csv = dir.path().join("mc.csv");
    let (f, d, o) = (file.to_str().unwrap(), dispersions.to_str().unwrap(), csv.to_str().unwrap());
    montecarlo(&[f, "--dispersions", d, "-n", "8", "--seed", "3", "-o", o]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0][1..4],
        ["jettison.fairing.mass_kg", "stage.upper.throttle_bucket.level", "stage[0].engines[0].cutoff.time_s"]
    );
    assert_eq!(rows.len(), 9);
    for (j, (lo, hi)) in [(80.0, 120.0), (0.6, 0.8), (13.0, 17.0)].into_iter().enumerate() {
        let xs: Vec<f64> = rows[1..].iter().map(|r| r[j + 1].parse().unwrap()).collect();
        assert!(xs.iter().all(|x| (lo..=hi).contains(x)), "{}: {xs:?}", rows[0][j + 1]);
        assert!(xs.iter().any(|x| *x != xs[0]), "{}: {xs:?}", rows[0][j + 1]);
    }
    assert!(rows[1..].iter().all(|r| r[4] == "orbit"), "{text}");
}
