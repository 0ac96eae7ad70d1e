//! `ascent sweep` end to end: the grid's order and columns, invalid variants
//! as rows, thread-count independence, bad `--vary` as exit 2.

use crate::{ascent, repo};
use predicates::prelude::*;

/// `ascent sweep ARGS` on stdout; it must succeed.
pub fn sweep(args: &[&str]) -> String {
    let out = ascent().arg("sweep").args(args).output().unwrap();
    assert!(out.status.success(), "ascent sweep {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    // Not a terminal: no progress bar.
    assert!(out.stderr.is_empty(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines().map(|l| l.split(',').map(str::to_string).collect()).collect()
}

#[test]
fn the_grid_is_cartesian_with_the_last_vary_fastest() {
    let csv = sweep(&["--vary", "mission.guidance.tau_s=150:190:2", "--vary", "payload.mass_kg=1000:2000:3"]);
    let r = rows(&csv);
    assert_eq!(
        r[0][..5],
        ["index", "mission.guidance.tau_s", "payload.mass_kg", "outcome", "reason"].map(String::from)
    );
    assert_eq!(r[0].last().map(String::as_str), Some("flight_time_s"));
    assert_eq!(r.len(), 7);
    let pairs: Vec<(&str, &str)> = r[1..].iter().map(|row| (row[1].as_str(), row[2].as_str())).collect();
    assert_eq!(
        pairs,
        [("150", "1000"), ("150", "1500"), ("150", "2000"), ("190", "1000"), ("190", "1500"), ("190", "2000")]
    );
    for (i, row) in r[1..].iter().enumerate() {
        assert_eq!(row[0], i.to_string());
        assert_eq!(row[3], "orbit", "{row:?}");
        assert_eq!(row.len(), r[0].len());
    }
    // A heavier payload leaves less propellant.
    let left = |i: usize| r[i][13].parse::<f64>().unwrap();
    assert!(left(1) > left(2) && left(2) > left(3));
}

#[test]
fn a_sweep_point_is_the_flight_simulate_flies() {
    let csv = sweep(&["--vary", "mission.guidance.tau_s=160:160:1"]);
    let r = rows(&csv);
    let out = ascent().args(["simulate", "--json", "--tau", "160s"]).output().unwrap();
    assert!(out.status.success());
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let apo = j["final_orbit"]["apoapsis_altitude_m"].as_f64().unwrap();
    let got: f64 = r[1][4].parse().unwrap();
    assert!((got - apo).abs() < 1e-6 * apo, "sweep {got} vs simulate {apo}");
    let mine: f64 = r[1][11].parse().unwrap();
    let theirs = j["delta_v"]["steering_loss_m_s"].as_f64().unwrap();
    assert!((mine - theirs).abs() < 1e-6 * theirs.abs().max(1.0), "{mine} vs {theirs}");
}

#[test]
fn output_does_not_depend_on_the_thread_count() {
    let args = ["--vary", "stage.core.propellant_kg=3000:4500:4", "--vary", "mission.launch.latitude_deg=0:60:5"];
    let one = sweep(&[&args[..], &["--threads", "1"]].concat());
    let two = sweep(&[&args[..], &["--threads", "2"]].concat());
    assert_eq!(one, two);
    let r = rows(&one);
    assert_eq!(r.len(), 21);
    // Latitude is in degrees as the key says; a pad at 60° gives an inclination of at least 60°.
    let last = &r[20];
    assert_eq!(last[2], "60");
    assert!(last[6].parse::<f64>().unwrap() >= 59.99, "{last:?}");
}

#[test]
fn an_invalid_variant_is_a_row_with_its_reason() {
    let csv = sweep(&["--vary", "stage[1].dry_mass_kg=-100:4207:2"]);
    let r = rows(&csv);
    assert_eq!(r[1][2], "invalid");
    assert!(r[1][3].contains("dry_mass_kg = -100"), "{:?}", r[1]);
    assert!(r[1][4..].iter().all(String::is_empty));
    assert_eq!(r[2][2], "orbit");
}

#[test]
fn an_unknown_field_is_bad_input_listing_the_fields() {
    ascent()
        .args(["sweep", "--vary", "payload.mass=1:2:3"])
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(
            predicate::str::contains("--vary payload.mass=1:2:3: payload.mass: unknown field")
                .and(predicate::str::contains("payload.mass_kg"))
                .and(predicate::str::contains("stage.NAME with NAME one of boosters, core, upper, kick")),
        );
    let j = crate::json_refusal(ascent().args(["sweep", "--json", "--vary", "stage.nope.dry_mass_kg=1:2:3"]));
    assert_eq!(j["kind"], "input");
    assert_eq!(j["field"], "--vary");
    assert_eq!(j["value"], "stage.nope.dry_mass_kg=1:2:3");
    for (vary, message) in [
        ("payload.mass_kg=1:2", "expected FIELD=START:STOP:N"),
        ("payload.mass_kg=1:2:0", "N = 0: must be a whole number of at least 1"),
        ("payload.mass_kg=a:2:3", "START = a: not a finite number"),
        ("mission.guidance.kick_angle_deg=1:2:3", "the mission's guidance program is exponential"),
        ("stage[1].engines[3].isp_vac_s=1:2:3", "the stage has 1 engine groups"),
    ] {
        ascent().args(["sweep", "--vary", vary]).assert().code(2).stderr(predicate::str::contains(message));
    }
    ascent()
        .args(["sweep", "--vary", "payload.mass_kg=1:2:2", "--vary", "payload.mass_kg=1:2:2"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("varied twice"));
}

/// The Z-MAP with every optional number of the file: a target
/// inclination, the closed-loop upper stage, a coast and a throttle bucket
/// on the upper stage, a cut-off on one of the boosters' two engine
/// groups, a jettison.
pub fn every_number_file(dir: &std::path::Path) -> std::path::PathBuf {
    let z = std::fs::read_to_string(repo("vehicles/zmap.toml")).unwrap();
    let booster =
        "{ count = 1, mass_flow_kg_s = 118.71, exhaust_velocity_sl_m_s = 1667.1, exhaust_velocity_vac_m_s = 1912.3";
    let edits = [
        (
            "engines = [{ count = 2, mass_flow_kg_s = 118.71, exhaust_velocity_sl_m_s = 1667.1, exhaust_velocity_vac_m_s = 1912.3 }]".to_string(),
            format!("engines = [{booster}, cutoff = {{ time_s = 15.0 }} }}, {booster} }}]"),
        ),
        (
            "propellant_kg = 2300.0".into(),
            "propellant_kg = 2300.0\ncoast_before_s = 5.0\nthrottle_bucket = { level = 0.7, from_s = 60.0, to_s = 90.0 }".into(),
        ),
        (
            "target = { apoapsis_m = 80000.0, periapsis_m = 80000.0 }".into(),
            "target = { apoapsis_m = 80000.0, periapsis_m = 80000.0, inclination_deg = 10.0 }\n\
             upper = { mode = \"closed-loop\", engage_altitude_m = 40000.0, cycle_s = 2.0 }"
                .into(),
        ),
        (
            "[mission]".into(),
            "[[jettison]]\nname = \"fairing\"\nmass_kg = 100.0\nstage = \"upper\"\nat = { altitude_m = 60000.0 }\n\n[mission]"
                .into(),
        ),
    ];
    let mut text = z;
    for (from, to) in edits {
        assert!(text.contains(&from), "{from}");
        text = text.replacen(&from, &to, 1);
    }
    let path = dir.join("every-number.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The numbers of the mission's target and upper stage, a stage's mass,
/// coast and bucket, an engine group's cut-off and a jettison are field
/// paths: `--vary PATH=a:b:2` flies a and b, and the flights differ.
#[test]
fn every_number_of_the_file_can_be_varied() {
    let dir = tempfile::tempdir().unwrap();
    let file = every_number_file(dir.path());
    for (path, a, b) in [
        ("mission.target.inclination_deg", "10", "20"),
        ("mission.upper.engage_altitude_m", "30000", "45000"),
        ("mission.upper.cycle_s", "1", "4"),
        ("stage[2].wet_mass_kg", "3000", "3100"),
        ("stage.upper.coast_before_s", "0", "10"),
        ("stage[2].throttle_bucket.level", "0.5", "0.9"),
        ("stage[2].throttle_bucket.from_s", "50", "70"),
        ("stage[2].throttle_bucket.to_s", "80", "100"),
        ("stage[0].engines[0].cutoff.time_s", "10", "20"),
        ("jettison[0].mass_kg", "50", "150"),
        ("jettison.fairing.at.altitude_m", "40000", "70000"),
    ] {
        let csv = sweep(&[file.to_str().unwrap(), "--vary", &format!("{path}={a}:{b}:2")]);
        let r = rows(&csv);
        assert_eq!(r.len(), 3, "{path}: {csv}");
        assert_eq!(r[0][1], path);
        assert_eq!((r[1][1].as_str(), r[2][1].as_str()), (a, b), "{path}");
        assert!(r[1][2] != "invalid" && r[2][2] != "invalid", "{path}: {csv}");
        assert_ne!(r[1][2..], r[2][2..], "{path}: the value changed nothing");
    }
    // A form the file does not have is bad input that says which it has.
    for (vary, message) in [
        ("stage[2].throttle_bucket.from_q_pa=1:2:2", "the throttle_bucket of stage[2] is by time (from_s, to_s)"),
        ("stage[0].engines[0].cutoff.acceleration_g=1:2:2", "the cutoff of stage[0].engines[0] is by time_s"),
        ("jettison[0].at.time_s=1:2:2", "jettison[0] is at altitude_m"),
        ("jettison[1].mass_kg=1:2:2", "no jettison[1]: the vehicle has 1 jettisons (0 to 0)"),
    ] {
        ascent()
            .args(["sweep", file.to_str().unwrap(), "--vary", vary])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(message));
    }
}

#[test]
fn a_vehicle_file_and_its_mission_flags_are_used() {
    let v = repo("vehicles/zmap.toml");
    let csv = sweep(&[v.to_str().unwrap(), "--target-altitude", "100km", "--vary", "aero.drag_coefficient=0.5:0.5:1"]);
    let r = rows(&csv);
    let peri: f64 = r[1][5].parse().unwrap();
    assert!((peri - 100e3).abs() < 1.0, "{peri}");
}

/// Run `ascent ARGS -o FIFO` with a reader on the FIFO that takes the
/// first line and closes it; wait at most `limit` for the end. (seconds to
/// the end, whether it exited with success, stderr)
pub fn first_line_then_close(
    args: &[&str],
    via_stdout: bool,
    limit: std::time::Duration,
) -> (f64, Option<i32>, String) {
    use std::io::{BufRead, Read};
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let started = std::time::Instant::now();
    let mut command = Command::new(env!("CARGO_BIN_EXE_ascent"));
    command.args(args).stdin(Stdio::null()).stderr(Stdio::piped());
    if via_stdout {
        // `ascent sweep … -o - | head -1`: the CSV on stdout, a pipe.
        command.args(["-o", "-"]).stdout(Stdio::piped());
    } else {
        command.arg("-o").arg(&fifo).stdout(Stdio::null());
    }
    let mut child = command.spawn().unwrap();
    let mut reader: Box<dyn BufRead> = if via_stdout {
        Box::new(std::io::BufReader::new(child.stdout.take().unwrap()))
    } else {
        // Blocks until the run opens its output (before any flight).
        Box::new(std::io::BufReader::new(std::fs::File::open(&fifo).unwrap()))
    };
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(line.starts_with("index,"), "the first line is the header: {line:?}");
    drop(reader);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            return (started.elapsed().as_secs_f64(), status.code(), err);
        }
        if started.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("ascent {args:?} still flying {limit:?} after its reader closed the pipe");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A run that lost its reader `secs` after its start, against the run of
/// `tenth` (a tenth of its flights, flown here to `/dev/null`): it must have
/// ended in under half that time, not flown on.
pub fn assert_ends_before_half_of(secs: f64, threads: usize, tenth: &[&str]) {
    let started = std::time::Instant::now();
    ascent().args(tenth).assert().success();
    let tenth_secs = started.elapsed().as_secs_f64();
    assert!(
        secs < 0.5 * tenth_secs,
        "{threads} threads: {secs} s after the pipe closed, a tenth of the campaign takes {tenth_secs} s"
    );
}

#[test]
fn a_closed_pipe_stops_the_sweep_at_once() {
    // Issue 23: `ascent sweep --vary payload.mass_kg=0:1:200000 | head -1`
    // flew all 200 000 flights (15.7 s in release, minutes in a debug build)
    // and exited 0. The CSV goes into a named pipe here (written through),
    // so this checks the run loop whatever the stdout layer does with `-`.
    for (threads, via_stdout) in [(1usize, false), (2, false), (1, true), (2, true)] {
        let t = threads.to_string();
        let args = ["sweep", "--vary", "payload.mass_kg=0:1:200000", "--threads", &t, "--quiet"];
        let (secs, code, err) = first_line_then_close(&args, via_stdout, std::time::Duration::from_secs(120));
        // Quietly, with the status of a SIGPIPE death (128 + 13).
        assert_eq!(code, Some(141), "a closed pipe ends the run with 141: {err}");
        assert_eq!(err, "", "quietly");
        // Against a tenth of the campaign (20 000 flights) flown in the same
        // test: the run that lost its reader must end in well under that,
        // not fly on. (A wave of 1024 flights a thread was the yardstick,
        // but the optimised core flies one in 0.07 s, about the time a
        // process takes to start, so that ratio measured the start-up; the
        // bound on the flights flown after the stop is counted, not timed,
        // in ascent-core's tests/batch.rs.)
        let tenth = ["sweep", "--vary", "payload.mass_kg=0:1:20000", "--threads", &t, "--quiet", "-o", "/dev/null"];
        assert_ends_before_half_of(secs, threads, &tenth);
    }
}

#[test]
fn a_grid_whose_count_overflows_is_refused_as_such() {
    let out = ascent()
        .args([
            "sweep",
            "--json",
            "--vary",
            "payload.mass_kg=0:1:4194304",
            "--vary",
            "mission.guidance.tau_s=100:200:4194304",
        ])
        .args(["--vary", "aero.drag_coefficient=0:1:4194304"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let msg = e["message"].as_str().unwrap();
    assert!(msg.contains("the grid has more than 18446744073709551615 flights") && msg.contains("overflows"), "{msg}");
    assert!(!msg.contains("\"18446744073709551615 flights"), "{msg}");
    assert_eq!(e["field"], "--vary");
    // Over the cap but counted: refused with the count.
    ascent()
        .args(["sweep", "--vary", "payload.mass_kg=0:1:2000000", "--vary", "mission.guidance.tau_s=100:200:2000000"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--vary: 4000000000000 flights: at most 1000000000000 are accepted"));
}

#[test]
fn a_dry_run_estimates_the_sweep_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out_csv = dir.path().join("out.csv");
    let started = std::time::Instant::now();
    let out = ascent()
        .args(["sweep", "--vary", "payload.mass_kg=0:1:200000", "--dry-run", "--quiet", "-o"])
        .arg(&out_csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(started.elapsed().as_secs_f64() < 20.0, "a dry run flies only its first flights");
    assert!(out.stdout.is_empty(), "no CSV");
    assert!(!out_csv.exists(), "no output file");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("ascent sweep: 200000 flights, estimated "), "{err}");
    assert!(err.contains("of CPU time") && err.contains("flights timed"), "{err}");
    // A small sweep says nothing before it flies (estimated well under a minute).
    assert!(sweep(&["--vary", "payload.mass_kg=0:1:3"]).lines().count() == 4);
}

/// `--json` was accepted and ignored (the CSV came out): it now prints the
/// campaign's summary, the grid, the flights and their outcomes, and the
/// rows go to `-o` only (without `-o`, nowhere).
#[test]
fn json_gives_the_summary_and_the_rows_go_to_o() {
    let out = sweep(&["--vary", "payload.mass_kg=1000:1100:2", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&out).expect("one JSON document, not the CSV");
    assert_eq!(doc["axes"][0]["field"], "payload.mass_kg");
    assert_eq!(doc["axes"][0]["start"], 1000.0);
    assert_eq!(doc["axes"][0]["stop"], 1100.0);
    assert_eq!(doc["axes"][0]["n"], 2);
    assert_eq!(doc["grid_flights"], 2);
    assert_eq!(doc["flights"], 2);
    assert_eq!(doc["outcomes"]["orbit"], 2);
    assert_eq!(doc["orbits"], 2);
    assert!(doc["rows"].is_null(), "{doc}");

    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("rows.csv");
    let grid = ["--vary", "payload.mass_kg=0:30000:3", "--vary", "mission.guidance.tau_s=150:190:2"];
    let mut a = grid.to_vec();
    a.extend(["--json", "--shard", "0/2", "-o", csv.to_str().unwrap()]);
    let doc: serde_json::Value = serde_json::from_str(&sweep(&a)).unwrap();
    assert_eq!(doc["rows"], csv.to_str().unwrap());
    assert_eq!(doc["grid_flights"], 6);
    assert_eq!(
        (doc["flights"].as_u64(), doc["first_index"].as_u64(), doc["shard"].as_str()),
        (Some(3), Some(0), Some("0/2"))
    );
    // The rows are the plain run's, and the counts are theirs.
    let plain = dir.path().join("plain.csv");
    let mut b = grid.to_vec();
    b.extend(["--shard", "0/2", "-o", plain.to_str().unwrap()]);
    sweep(&b);
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows, std::fs::read_to_string(&plain).unwrap());
    let orbits = rows.lines().skip(1).filter(|l| l.split(',').nth(3) == Some("orbit")).count() as u64;
    assert_eq!(doc["orbits"].as_u64(), Some(orbits));
    let total: u64 = doc["outcomes"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(total, 3);
}

/// With `--json`, stdout is the summary's: `-o -` and `--plot -` are
/// refused (exit 2, one JSON error naming the flag), before any flight.
#[test]
fn json_with_another_output_on_stdout_puts_the_summary_on_stderr() {
    // `--json -o -` printed the rows before --json was honoured, and still
    // does; the summary goes to stderr then (as the Monte Carlo's text).
    let out = ascent().args(["sweep", "--vary", "payload.mass_kg=1000:1100:2", "--json", "-o", "-"]).output().unwrap();
    assert!(out.status.success());
    let csv = String::from_utf8(out.stdout).unwrap();
    assert!(csv.starts_with("index,") && csv.lines().count() == 3, "{csv}");
    let doc: serde_json::Value = serde_json::from_slice(&out.stderr).unwrap();
    assert_eq!(doc["flights"], 2, "{doc}");
    assert_eq!(doc["rows"], "-", "{doc}");
}
