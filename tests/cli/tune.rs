//! `ascent tune` end to end: the tuned flight printed as `simulate` prints
//! it plus the tuning; `-o tuned.toml` that `simulate` repeats bit for bit;
//! byte-identical output run to run; the unreachable target; bad input.

use crate::{ascent, json, repo};
use predicates::prelude::*;
use serde_json::Value;

#[test]
fn tune_prints_the_simulate_summary_and_the_tuning() {
    let t = json(&["tune", "--json"]);
    let s = json(&["simulate", "--json"]);
    // Every field of simulate's JSON is there, plus `tuning`.
    for k in s.as_object().unwrap().keys() {
        assert!(t.get(k).is_some(), "{k} missing");
    }
    let tuning = &t["tuning"];
    assert_eq!(tuning["reached"], true);
    assert_eq!(tuning["parameters"][0]["name"], "tau_s");
    let tau = tuning["parameters"][0]["value"].as_f64().unwrap();
    assert_eq!(t["mission"]["guidance"]["tau_s"].as_f64().unwrap(), tau);
    assert!(tuning["flights_flown"].as_u64().unwrap() >= 10);
    assert!(tuning["iterations"].as_u64().is_some());
    assert!(tuning["miss"]["apoapsis_m"].as_f64().unwrap().abs() <= 1000.0);
    assert!(tuning["miss"]["periapsis_m"].as_f64().unwrap().abs() <= 1000.0);
    assert!(tuning["miss"]["inclination_deg"].is_null());
    assert!(tuning["shortfall"].is_null());
    assert_eq!(t["outcome"], "orbit");
    // The text: simulate's summary, then the tuning.
    ascent()
        .arg("tune")
        .assert()
        .success()
        .stdout(predicate::str::contains("Outcome: orbit reached"))
        .stdout(predicate::str::contains("Delta-v budget (m/s)"))
        .stdout(predicate::str::contains("Tuning of the atmospheric phase:"))
        .stdout(predicate::str::contains("tau_s"))
        .stdout(predicate::str::contains("target reached,"));
}

#[test]
fn tune_output_is_byte_identical_run_to_run() {
    for args in
        [&["tune"][..], &["tune", "--json"], &["tune", "--body", "kerbin", "--drag", "--guidance", "gravity-turn"]]
    {
        let a = ascent().args(args).output().unwrap();
        let b = ascent().args(args).output().unwrap();
        assert!(a.status.success());
        assert_eq!(a.stdout, b.stdout, "{args:?}");
    }
}

#[test]
fn the_tuned_file_repeats_the_tuned_flight_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("zmap.toml");
    std::fs::copy(repo("vehicles/zmap.toml"), &src).unwrap();
    for flags in [
        &["--guidance", "gravity-turn", "--body", "kerbin", "--drag", "--rotation", "--azimuth", "80.3"][..],
        &["--max-q", "25kPa", "--payload", "1.5t", "--target-apoapsis", "100km", "--latitude", "-0.1"],
        &[],
    ] {
        let out = dir.path().join("tuned.toml");
        let mut args = vec!["tune", "--json"];
        args.extend_from_slice(flags);
        let tuned = ascent().args(&args).arg(&src).arg("-o").arg(&out).output().unwrap();
        assert!(tuned.status.success(), "{}", String::from_utf8_lossy(&tuned.stderr));
        let t: Value = serde_json::from_slice(&tuned.stdout).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.starts_with("# Tuned by `ascent tune`"));
        // The user's comments survive.
        assert!(text.contains("# Stage 2: LV-909 \"Terrier\"."));
        let again = ascent().args(["simulate", "--json"]).arg(&out).output().unwrap();
        assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
        let s: Value = serde_json::from_slice(&again.stdout).unwrap();
        // The same flight, bit for bit (serde_json prints f64s round-trip).
        for k in ["final_orbit", "end_position_m", "end_velocity_m_s", "events", "stages", "delta_v", "mission"] {
            assert_eq!(t[k], s[k], "{flags:?}: {k}");
        }
    }
    // The input is untouched.
    assert_eq!(std::fs::read(&src).unwrap(), std::fs::read(repo("vehicles/zmap.toml")).unwrap());
}

#[test]
fn the_tuned_file_keeps_a_stages_own_throttle() {
    // The Delta IV Heavy's core flies its own throttle (issue 19 item 1):
    // `tune -o` writes the key back untouched and the file flies the tuned flight.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tuned.toml");
    let tuned = ascent()
        .current_dir(repo(""))
        .args(["tune", "--json", "vehicles/delta-iv-heavy.toml", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(tuned.status.success(), "{}", String::from_utf8_lossy(&tuned.stderr));
    let t: Value = serde_json::from_slice(&tuned.stdout).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("own_throttle = true"), "{text}");
    let again = ascent().args(["simulate", "--json"]).arg(&out).output().unwrap();
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    let s: Value = serde_json::from_slice(&again.stdout).unwrap();
    for k in ["final_orbit", "events", "stages", "delta_v"] {
        assert_eq!(t[k], s[k], "{k}");
    }
}

#[test]
fn tune_refuses_to_overwrite_the_vehicle_file() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("zmap.toml");
    std::fs::copy(repo("vehicles/zmap.toml"), &src).unwrap();
    ascent()
        .arg("tune")
        .arg(&src)
        .arg("-o")
        .arg(&src)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("refusing to overwrite it"));
    assert_eq!(std::fs::read(&src).unwrap(), std::fs::read(repo("vehicles/zmap.toml")).unwrap());
}

#[test]
fn an_unreachable_target_is_answered_not_failed() {
    let t = json(&["tune", "--json", "--target-altitude", "2000km"]);
    let tuning = &t["tuning"];
    assert_eq!(tuning["reached"], false);
    let dv = tuning["shortfall"]["dv_m_s"].as_f64().unwrap();
    let kg = tuning["shortfall"]["payload_kg"].as_f64().unwrap();
    assert!(dv > 0.0 && kg > 0.0 && kg < 1840.0, "{dv} {kg}");
    assert_eq!(tuning["shortfall"]["basis"], "final-orbit");
    ascent()
        .args(["tune", "--target-altitude", "2000km"])
        .assert()
        .success()
        .stdout(predicate::str::contains("target unreachable: short by "))
        .stdout(predicate::str::contains(" m/s of Δv (about "))
        .stdout(predicate::str::contains(" kg of payload), from the best flight's final orbit"));
}

#[test]
fn bad_input_exits_2_naming_file_field_and_value() {
    let cases: &[(&[&str], &str)] = &[
        (&["tune", "--tolerance", "0m"], "--tolerance 0: must be a positive finite distance"),
        (&["tune", "--max-flights", "3"], "--max-flights 3: must be within 8..=100000"),
        (&["tune", "--reject-q", "0Pa"], "'0Pa' must be positive"),
        (&["tune", "--tau", "-3s"], "tau_s = -3: must be positive"),
        (&["tune", "--kick-angle", "5"], "--kick-speed/--kick-angle apply to the gravity turn"),
        (&["tune", "--target-altitude", "-5km"], "target.apoapsis_m = -5000: must be above the launch site"),
    ];
    for (args, want) in cases {
        ascent().args(*args).assert().code(2).stderr(predicate::str::contains(*want));
    }
    // A bad vehicle file: its message, exit 2, as JSON with file, field and value.
    let e = crate::json_refusal(ascent().current_dir(repo("")).args(["tune", "--json", "tests/bad/bad-cutoff.toml"]));
    assert_eq!(e["kind"], "input");
    assert_eq!(e["file"], "tests/bad/bad-cutoff.toml");
    assert_eq!(e["field"], "mission.cutoff");
    assert!(e["value"].is_string());
    let e = crate::json_refusal(ascent().args(["tune", "--json", "--tolerance", "-1km"]));
    assert_eq!(e["field"], "--tolerance");
    assert_eq!(e["value"], "-1000");
}

#[test]
fn tune_help_describes_its_output_as_the_tuned_vehicle_file() {
    ascent()
        .args(["tune", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("Write the tuned vehicle file here"))
        .stdout(predicate::str::contains("--reject-q"))
        .stdout(predicate::str::contains("--tolerance"));
}

/// `ascent ARGS`: the first line of its stderr, the process killed then,
/// and how long that line took, s.
pub fn first_stderr_line(args: &[&str]) -> (String, f64) {
    use std::io::BufRead;
    let started = std::time::Instant::now();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufReader::new(child.stderr.take().unwrap()).read_line(&mut line).unwrap();
    let secs = started.elapsed().as_secs_f64();
    let _ = child.kill();
    child.wait().unwrap();
    (line, secs)
}

#[test]
fn a_tune_of_tiny_fixed_steps_is_estimated_before_it_flies() {
    // Issue 23, item 6: `tune --integrator rk4 --step 0.0001s` flew for
    // over 120 s (about 15 min in release: 600 flights of 1.5 s at most)
    // without a word. Its flights do not hit the step limit (4 M steps of
    // the 10 M), so it may run, but says so first, and --dry-run stops there.
    let slow = ["tune", "--integrator", "rk4", "--step", "0.0001s"];
    let started = std::time::Instant::now();
    let out = ascent().args(slow).args(["--dry-run", "-o", "/nonexistent-dir/t.toml"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(started.elapsed().as_secs_f64() < 30.0, "the estimate times one flight, about half a second");
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("ascent tune: up to 600 flights (--max-flights), estimated up to "), "{err}");
    // More than a minute, whatever the build's speed (minutes with the test
    // profile's optimised core, hours unoptimised): that is when it is said.
    assert!(
        [" min of CPU time", " h of CPU time", " days of CPU time"].iter().any(|u| err.contains(u)),
        "more than a minute: {err}"
    );
    // Run for real: the estimate comes first, within seconds.
    let (line, secs) = first_stderr_line(&slow);
    assert!(line.starts_with("ascent tune: up to 600 flights"), "{line}");
    assert!(secs < 30.0, "{secs} s");
    // A normal tune is short: nothing is said (its stderr stays clean).
    let out = ascent().args(["tune", "--max-flights", "8", "--dry-run", "--quiet"]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("up to 8 flights"));
}

/// `--threads` (issue 22 item 5): the tune's scans fly on the threads asked
/// for, and the optimiser's difference columns too; the answer is the same
/// byte for byte whatever the count. A gravity turn (its 7 × 17 grid scan)
/// and a pitch table (its family scan); `optimize` and `payload` share the
/// flag.
#[test]
fn the_answer_is_the_same_on_every_thread_count() {
    let run = |args: &[&str]| {
        let out = ascent().current_dir(repo("")).args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        out.stdout
    };
    for case in [
        &["tune", "--guidance", "gravity-turn", "--json"][..],
        &["tune", "vehicles/falcon9.toml", "--json"],
        &["optimize", "--json"],
    ] {
        let one = run(&[case, &["--threads", "1"]].concat());
        for threads in ["2", "3"] {
            assert!(run(&[case, &["--threads", threads]].concat()) == one, "{case:?}: --threads {threads} differs");
        }
    }
    for cmd in ["tune", "payload", "optimize"] {
        ascent()
            .args([cmd, "--threads", "0"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("must be a whole number from 1 to 256"));
    }
}
