//! `ascent payload` end to end: the payload, margin, flight Δv and the
//! budget's estimate in text and JSON; byte-identical reruns; `-o` a vehicle
//! file carrying the payload whose flight `simulate` repeats; the
//! unreachable case answered; bad input exit 2 with file, field and value.

use crate::{ascent, json, repo};
use predicates::prelude::*;
use serde_json::Value;

#[test]
fn payload_reports_the_payload_its_margin_and_the_budget_beside_it() {
    let p = json(&["payload", "--json"]);
    assert_eq!(p["reached"], true);
    let kg = p["payload_kg"].as_f64().unwrap();
    let failed = p["failed_kg"].as_f64().unwrap();
    let res = p["resolution_kg"].as_f64().unwrap();
    assert!(kg > 0.0 && failed > kg && failed - kg <= res, "{kg} {failed} {res}");
    // 0.1 % above 1 tonne.
    assert!((res - 1e-3 * kg).abs() < 1e-9 * kg, "{res}");
    assert!(p["margin"]["propellant_left_kg"].as_f64().unwrap() >= 0.0);
    assert!(p["margin"]["dv_to_spare_m_s"].as_f64().is_some());
    assert!(p["delta_v"]["gravity_loss_m_s"].as_f64().unwrap() > 0.0);
    assert!(p["tunes"].as_u64().unwrap() >= 2);
    assert!(p["flights_flown"].as_u64().unwrap() >= p["tunes"].as_u64().unwrap());
    assert_eq!(p["probes"].as_array().unwrap().len() as u64, p["tunes"].as_u64().unwrap());
    assert_eq!(p["tuning"]["reached"], true);
    // The budget's estimate is `ascent budget`'s largest payload.
    let b = json(&["budget", "--json"]);
    let est = b["max_payload"]["payload_kg"].as_f64().unwrap();
    assert_eq!(p["estimate"]["payload_kg"].as_f64().unwrap(), est);
    assert!((p["estimate"]["difference_kg"].as_f64().unwrap() - (kg - est)).abs() < 1e-9);
    // The text says the same.
    ascent()
        .arg("payload")
        .assert()
        .success()
        .stdout(predicate::str::contains("Largest payload by flight"))
        .stdout(predicate::str::contains(format!("payload: {kg:.1} kg reaches the target")))
        .stdout(predicate::str::contains(format!("largest payload {est:.1} kg")))
        .stdout(predicate::str::contains("What it counts differently"))
        .stdout(predicate::str::contains("The optimal ascent flown (its pitch table):"))
        .stdout(predicate::str::contains("SQP iterations"));
}

#[test]
fn payload_output_is_byte_identical_run_to_run() {
    // The seed's model, and Kerbin with drag, where the optimiser's program
    // does not converge and the search goes on by probes (12 optimisations):
    // the path where a run-to-run difference would show. At a 10 kg
    // resolution it costs 10 s of CPU a run instead of 22 s at 1 kg (the
    // text is the same search as the JSON, printed otherwise).
    for args in [
        &["payload", "--json"][..],
        &["payload", "--body", "kerbin", "--drag", "--tolerance", "10km", "--resolution", "10kg", "--json"],
    ] {
        let a = ascent().args(args).output().unwrap();
        let b = ascent().args(args).output().unwrap();
        assert!(a.status.success(), "{args:?}");
        assert_eq!(a.stdout, b.stdout, "{args:?}");
    }
}

#[test]
fn the_payload_file_flies_the_payload_into_orbit() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("zmap.toml");
    std::fs::copy(repo("vehicles/zmap.toml"), &src).unwrap();
    let out = dir.path().join("payload.toml");
    let run =
        ascent().args(["payload", "--json", "--resolution", "10kg"]).arg(&src).arg("-o").arg(&out).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let p: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(p["resolution_kg"].as_f64().unwrap(), 10.0);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("# Payload by `ascent payload`"));
    let s = json(&["simulate", "--json", out.to_str().unwrap()]);
    assert_eq!(s["outcome"], "orbit");
    let carried = s["lift_off_mass_kg"].as_f64().unwrap() - 20980.0 + 1840.0;
    assert!((carried - p["payload_kg"].as_f64().unwrap()).abs() < 1e-6, "{carried}");
    assert_eq!(s["mission"], p["mission"]);
    // The input is untouched.
    assert_eq!(std::fs::read(&src).unwrap(), std::fs::read(repo("vehicles/zmap.toml")).unwrap());
}

#[test]
fn a_vehicle_short_of_orbit_even_empty_is_answered_with_zero_and_the_shortfall() {
    // The Z-MAP with a tenth of the propellant of every stage.
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("short.toml");
    let mut text = std::fs::read_to_string(repo("vehicles/zmap.toml")).unwrap();
    for (full, tenth) in [("5625.0", "562.5"), ("4000.0", "400.0"), ("2300.0", "230.0"), ("200.0 ", "20.0 ")] {
        let key = format!("propellant_kg = {full}");
        assert!(text.contains(&key), "{key}");
        text = text.replace(&key, &format!("propellant_kg = {tenth}"));
    }
    std::fs::write(&src, text).unwrap();
    let p = json(&["payload", "--json", src.to_str().unwrap()]);
    assert_eq!(p["reached"], false);
    assert_eq!(p["payload_kg"].as_f64().unwrap(), 0.0);
    assert!(p["failed_kg"].is_null());
    assert!(p["shortfall"]["dv_m_s"].as_f64().unwrap() > 0.0, "{}", p["shortfall"]);
    assert_eq!(p["shortfall"]["reason"], "delta-v");
    ascent()
        .arg("payload")
        .arg(&src)
        .assert()
        .success()
        .stdout(predicate::str::contains("the target is unreachable even without payload"))
        .stdout(predicate::str::contains("shortfall of the empty vehicle's best optimised flight"));
}

#[test]
fn bad_input_exits_2_naming_file_field_and_value() {
    let cases: &[(&[&str], &str)] = &[
        (&["payload", "--resolution", "0kg"], "--resolution 0: must be positive"),
        (&["payload", "--resolution", "-1kg"], "must be zero or a positive mass"),
        (&["payload", "--max-tunes", "1"], "--max-tunes 1: must be within 2..=1000"),
        (&["payload", "--max-flights", "3"], "--max-flights 3: must be within 8..=100000"),
        (&["payload", "--target-altitude", "-5km"], "target.apoapsis_m = -5000: must be above the launch site"),
    ];
    for (args, want) in cases {
        ascent().args(*args).assert().code(2).stderr(predicate::str::contains(*want));
    }
    let e =
        crate::json_refusal(ascent().current_dir(repo("")).args(["payload", "--json", "tests/bad/bad-cutoff.toml"]));
    assert_eq!(e["kind"], "input");
    assert_eq!(e["file"], "tests/bad/bad-cutoff.toml");
    assert_eq!(e["field"], "mission.cutoff");
    assert!(e["value"].is_string());
    let e = crate::json_refusal(ascent().args(["payload", "--json", "--max-tunes", "1"]));
    assert_eq!(e["field"], "--max-tunes");
    assert_eq!(e["value"], "1");
}

#[test]
fn payload_help_describes_its_output() {
    ascent()
        .args(["payload", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("Write the tuned vehicle file carrying the payload found"))
        .stdout(predicate::str::contains("--resolution"))
        .stdout(predicate::str::contains("--max-tunes"));
}

#[test]
fn a_payload_search_of_tiny_fixed_steps_is_estimated_before_it_flies() {
    // Issue 23, item 6: the payload search with `--step 0.0001s` would take
    // about 13 hours, and said nothing.
    let slow = ["payload", "--integrator", "rk4", "--step", "0.0001s"];
    let out = ascent().args(slow).arg("--dry-run").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("ascent payload: up to 24000 flights (--max-tunes × --max-flights), estimated up to "),
        "{err}"
    );
    let (line, secs) = crate::tune::first_stderr_line(&slow);
    assert!(line.starts_with("ascent payload: up to 24000 flights"), "{line}");
    assert!(secs < 30.0, "{secs} s");
    // --quiet: no estimate before the run.
    let out = ascent().args(["payload", "--quiet", "--max-tunes", "2", "--max-flights", "8"]).output().unwrap();
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_target_missed_only_by_a_path_constraint_names_the_constraint_not_0_m_s() {
    // 2 kPa of dynamic pressure: no ascent holds it, whatever its Δv
    // (issue 18 item 7: never a bare 0.0 m/s shortfall).
    let args = ["payload", "--ascent", "tune", "--path-max-q", "2kPa"];
    let p = json(&[&args[..], &["--json"]].concat());
    assert_eq!(p["reached"], false);
    assert_eq!(p["shortfall"]["reason"], "constraints", "{}", p["shortfall"]);
    assert_eq!(p["shortfall"]["dv_m_s"].as_f64().unwrap(), 0.0);
    ascent()
        .args(args)
        .assert()
        .success()
        .stdout(predicate::str::contains("no Δv is missing, but its flight breaks max q"))
        .stdout(predicate::str::contains("0.0 m/s of Δv").not());
}

#[test]
fn a_parking_orbit_mission_is_tuned_and_flown_by_the_optimal_ascent() {
    // Falcon 9 to GTO by a parking orbit and a restart (published 8,300 kg
    // at 27 deg; docs/vehicles.md explains the gap: no reserve). Both
    // methods fly it; until 2026-12-25 the optimal ascent refused it (exit 2).
    let gto = repo("vehicles/falcon9-gto.toml");
    let gto = gto.to_str().unwrap();
    let tuned = json(&["payload", "--json", "--ascent", "tune", "--resolution", "100kg", gto]);
    assert_eq!(tuned["reached"], true);
    let tuned_kg = tuned["payload_kg"].as_f64().unwrap();
    assert!((8_300.0..8_300.0 * 1.15).contains(&tuned_kg), "{tuned_kg} kg");
    // The optimal ascent to the parking orbit, the closed loop's transfer
    // after it: more than the closed loop's own ascent carries (9,102.3 kg
    // against 8,944.2 kg at the default resolution).
    let optimal = json(&["payload", "--json", "--resolution", "100kg", gto]);
    assert_eq!(optimal["reached"], true, "{optimal}");
    let optimal_kg = optimal["payload_kg"].as_f64().unwrap();
    assert!(optimal_kg > tuned_kg, "{optimal_kg} kg against {tuned_kg} kg tuned");
    assert!(optimal_kg < 8_300.0 * 1.15, "{optimal_kg} kg");
    // `optimize` writes a file that flies the same flight: a timed cut-off
    // into the parking orbit, the restart, the closed loop's transfer.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("optimal.toml");
    let o = json(&["optimize", gto, "--json", "-o", file.to_str().unwrap()]);
    assert_eq!(o["verdict"]["reached"], true, "{}", o["verdict"]);
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("mode = \"timed\"") && text.contains("parking = {"), "{text}");
    let again = json(&["simulate", file.to_str().unwrap(), "--json"]);
    assert_eq!(again["end_mass_kg"], o["end_mass_kg"]);
    let burns: Vec<_> = again["burns"].as_array().unwrap().iter().map(|b| b["burn"].clone()).collect();
    assert_eq!(burns, ["ascent", "transfer"]);
    let closed = json(&["simulate", gto, "--json"]);
    let (opt, cl) = (o["end_mass_kg"].as_f64().unwrap(), closed["end_mass_kg"].as_f64().unwrap());
    assert!(opt > cl + 100.0, "{opt} kg optimal against {cl} kg by the closed loop");
}

#[test]
fn an_answer_that_leaves_propellant_says_it_is_not_the_largest() {
    // Two tunes: the start reaches with about 490 kg of payload's worth of
    // propellant left and the next probe misses; the bracket is far wider
    // than the resolution, and the report must not pass it off as the edge.
    let out = ascent().args(["payload", "--max-tunes", "2", "--ascent", "tune"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("NOT the largest payload: its flight leaves more than the resolution's worth of propellant; the search stopped at --max-tunes"),
        "{text}"
    );
    // A converged answer at the edge says nothing of the kind.
    let out = ascent().args(["payload", "--ascent", "tune"]).output().unwrap();
    assert!(!String::from_utf8(out.stdout).unwrap().contains("NOT the largest"));
}
