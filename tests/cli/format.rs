//! `--format text|json|csv`, resolved in one place for every command that
//! prints a result: `--json` is `--format json`, a conflicting pair is exit
//! 2, CSV puts the rows on stdout where a command has rows.

use crate::{ascent, json_refusal, repo};

fn dispersions() -> String {
    repo("docs/campaigns/zmap-dispersions.toml").to_str().unwrap().to_string()
}

/// Every command with a result, as a short run.
fn commands() -> Vec<Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    vec![
        s(&["simulate"]),
        s(&["budget"]),
        s(&["budget", "--dv", "3km/s"]),
        s(&["sweep", "--vary", "payload.mass_kg=1000:1100:2"]),
        [s(&["montecarlo", "--dispersions"]), vec![dispersions()], s(&["-n", "3", "--seed", "1"])].concat(),
        s(&["tune"]),
        s(&["payload", "--max-tunes", "3"]),
    ]
}

fn stdout_of(args: &[String]) -> Vec<u8> {
    let out = ascent().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

#[test]
fn every_command_prints_valid_json_with_format_json_the_same_as_with_json() {
    for c in commands() {
        let format = stdout_of(&[c.clone(), vec!["--format".into(), "json".into()]].concat());
        let v: serde_json::Value = serde_json::from_slice(&format).unwrap_or_else(|e| panic!("{c:?}: {e}"));
        assert!(v.is_object(), "{c:?}: {v}");
        let json = stdout_of(&[c.clone(), vec!["--json".into()]].concat());
        if c[0] == "simulate" || c[0] == "budget" || c[0] == "montecarlo" {
            assert_eq!(format, json, "{c:?}: --format json and --json differ");
        } else {
            // Same fields (the sweep's and searches' documents are deterministic too).
            let w: serde_json::Value = serde_json::from_slice(&json).unwrap();
            assert_eq!(v, w, "{c:?}");
        }
        // `--json --format json` says the same thing twice: accepted.
        let both = stdout_of(&[c.clone(), vec!["--json".into(), "--format=json".into()]].concat());
        assert_eq!(both, json, "{c:?}");
    }
}

#[test]
fn json_beside_another_format_is_refused_with_exit_2() {
    for c in commands() {
        for other in ["text", "csv"] {
            let mut cmd = ascent();
            cmd.args(&c).args(["--json", "--format", other]);
            let e = json_refusal(&mut cmd);
            assert_eq!(e["field"], "--format", "{c:?} {other}: {e}");
            assert_eq!(e["value"], other, "{c:?}: {e}");
            let m = e["message"].as_str().unwrap();
            assert!(m.contains("conflicts with --json"), "{c:?}: {m}");
        }
    }
    // Without --json the refusal is text on stderr, exit 2.
    let out = ascent().args(["simulate", "--format", "text", "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn format_csv_puts_the_rows_on_stdout() {
    let csv = stdout_of(&["simulate".into(), "--format".into(), "csv".into()]);
    let dash = stdout_of(&["simulate".into(), "-o".into(), "-".into()]);
    assert!(csv.starts_with(b"t_s,phase,"), "{}", String::from_utf8_lossy(&csv[..40]));
    assert_eq!(csv, dash, "simulate --format csv is -o -");

    let mc = [commands()[4].clone(), vec!["--format".into(), "csv".into()]].concat();
    let out = ascent().args(&mc).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.starts_with(b"index,"), "montecarlo --format csv: the rows on stdout");
    assert_eq!(out.stdout.iter().filter(|&&b| b == b'\n').count(), 4, "header and 3 rows");
    assert!(String::from_utf8_lossy(&out.stderr).contains("success rate"), "the summary on stderr");

    let sweep = commands()[3].clone();
    assert_eq!(stdout_of(&[sweep.clone(), vec!["--format".into(), "csv".into()]].concat()), stdout_of(&sweep));
}

#[test]
fn format_csv_is_refused_where_there_are_no_rows_or_they_would_go_elsewhere() {
    for c in [&["budget"][..], &["tune"], &["payload"]] {
        let out = ascent().args(c).args(["--format", "csv"]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{c:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("--format csv: {} has no rows", c[0])), "{err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rows.csv");
    let out = ascent().args(["simulate", "--format", "csv", "-o"]).arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--format csv writes the rows to stdout"));
    assert!(!file.exists(), "nothing written");
    let out = ascent().args(["simulate", "--format", "csv", "--plot", "-"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--plot -: the CSV already goes to stdout"));
}

#[test]
fn sweep_format_text_is_a_summary_and_the_rows_go_to_o() {
    let dir = tempfile::tempdir().unwrap();
    let rows = dir.path().join("rows.csv");
    let mut args = commands()[3].clone();
    args.extend(["--format".into(), "text".into(), "-o".into(), rows.to_str().unwrap().into()]);
    let text = String::from_utf8(stdout_of(&args)).unwrap();
    assert!(text.starts_with("Sweep of embedded zmap.toml: flights 0..2 (2) of a grid of 2\n"), "{text}");
    assert!(text.contains("  payload.mass_kg from 1000 to 1100 (2 values)\n"), "{text}");
    assert!(text.contains("success rate (orbit): 1.0000 (2 of 2)"), "{text}");
    assert!(text.contains(&format!("rows: {}", rows.display())), "{text}");
    let csv = std::fs::read_to_string(&rows).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    // Without -o the rows are not written, and the summary says so.
    let text = String::from_utf8(stdout_of(&[commands()[3].clone(), vec!["--format=text".into()]].concat())).unwrap();
    assert!(text.contains("rows: not written"), "{text}");
}

#[test]
fn a_usage_error_under_format_json_is_a_json_object() {
    let e = json_refusal(ascent().args(["simulate", "--format", "json", "--no-such-flag"]));
    assert_eq!(e["kind"], "usage", "{e}");
    let e = json_refusal(ascent().args(["budget", "--format=json", "--dv", "-1"]));
    assert_eq!(e["kind"], "usage", "{e}");
}
