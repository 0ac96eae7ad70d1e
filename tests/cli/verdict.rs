//! The target's verdict on every flying command (issue 18 item 5): the
//! summary says "target reached" or what was missed by how much and the mode
//! that would reach it; `--strict` makes a target not reached exit 3; without
//! it the old statuses stay (0 with a note on stderr; `optimize` and a missed
//! window 1), the deprecation path of the README's "0 whatever the outcome".

use crate::{ascent, repo};
use serde_json::Value;

/// Run `args`: (exit code, stdout, stderr).
fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = ascent().current_dir(repo("")).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn the_seed_flight_misses_its_apoapsis_names_the_closed_loop_and_exits_0_with_a_note() {
    let (code, out, err) = run(&["simulate"]);
    assert_eq!(code, Some(0), "{err}");
    let line = "  target not reached: apoapsis +17.07 km (tolerance 1.00 km); `--upper closed-loop` steers to both apsides and the plane";
    assert!(out.contains(line), "{out}");
    assert!(err.contains("note: target not reached: apoapsis +17.07 km"), "{err}");
    assert!(err.contains("--strict makes it exit 3, which will become the default"), "{err}");
}

#[test]
fn strict_exits_3_after_the_summary_and_0_when_the_tolerance_takes_the_miss() {
    let (code, out, err) = run(&["simulate", "--strict"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(out.contains("Outcome: orbit reached") && out.contains("Delta-v budget"), "the summary is printed: {out}");
    assert!(err.starts_with("error: target not reached: apoapsis +17.07 km"), "{err}");
    let (code, out, err) = run(&["simulate", "--strict", "--tolerance", "20km"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("  target reached\n"), "{out}");
    assert!(err.is_empty(), "nothing to say: {err}");
}

#[test]
fn strict_json_is_one_document_with_the_verdict_and_exit_3() {
    let (code, out, err) = run(&["simulate", "--strict", "--json"]);
    assert_eq!(code, Some(3), "{err}");
    let v: Value = serde_json::from_str(&out).expect("stdout is one JSON document");
    let verdict = &v["verdict"];
    assert_eq!(verdict["reached"], false);
    assert_eq!(verdict["remedy"], "closed-loop");
    assert_eq!(verdict["unmet"].as_array().map(Vec::len), Some(1));
    assert_eq!(verdict["unmet"][0]["kind"], "apoapsis");
    let miss = verdict["unmet"][0]["miss_m"].as_f64().unwrap();
    let reported = v["summary"]["against_target"]["apoapsis_m"].as_f64().unwrap();
    assert_eq!(miss, reported, "the verdict's miss is the summary's");
    assert_eq!(verdict["tolerances"]["apsis_m"], 1000.0);
    assert!(err.contains("target not reached"), "{err}");
}

/// The case: the seed's sequence flies the launch plane, which a
/// rotating Kerbin turns away from the target's (60° asked, 42° flown): it
/// was printed as "orbit reached" with exit 0 and no word of the plane.
#[test]
fn a_plane_the_seed_sequence_cannot_turn_to_is_named_and_the_closed_loop_reaches_it() {
    let (code, out, _) = run(&["simulate", "--body", "kerbin", "--inclination", "60", "--strict"]);
    assert_eq!(code, Some(3));
    assert!(out.contains("inclination -18.022 deg (tolerance 0.050 deg); `--upper closed-loop`"), "{out}");
    let (code, out, err) =
        run(&["simulate", "--body", "kerbin", "--inclination", "60", "--upper", "closed-loop", "--strict"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("  target reached\n"), "{out}");
}

#[test]
fn a_flight_short_of_orbit_is_told_another_ascent_or_less_payload() {
    let (code, out, _) = run(&["simulate", "--payload", "4000kg", "--strict", "--json"]);
    assert_eq!(code, Some(3));
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"]["unmet"][0]["kind"], "outcome");
    assert_eq!(v["verdict"]["unmet"][0]["outcome"], v["outcome"]);
    assert_eq!(v["verdict"]["remedy"], "ascent-or-payload");
}

#[test]
fn optimize_keeps_exit_1_for_a_target_not_reached_and_strict_makes_it_3() {
    for (flags, want) in [(&[][..], 1), (&["--strict"][..], 3)] {
        let mut args = vec!["optimize", "--payload", "5t", "--json", "--max-iterations", "5"];
        args.extend_from_slice(flags);
        let (code, out, err) = run(&args);
        assert_eq!(code, Some(want), "{flags:?}: {err}");
        let v: Value = serde_json::from_str(&out).expect("one document");
        assert_eq!(v["optimization"]["reached"], false);
        assert_eq!(v["verdict"]["reached"], false);
        assert!(err.contains("target not reached: the optimiser ended with the constraints unmet"), "{err}");
    }
}

#[test]
fn a_tuned_flight_that_reaches_is_quiet_under_strict() {
    let (code, out, err) = run(&["tune", "--strict", "--json", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"]["reached"], v["tuning"]["reached"], "tune's verdict is its search's");
    assert_eq!(v["verdict"]["reached"], true);
    assert!(err.is_empty(), "{err}");
}

#[test]
fn a_missed_window_is_exit_1_as_before_and_3_under_strict_with_a_json_error() {
    let iss = "examples/soyuz-iss-window.toml";
    let text = std::fs::read_to_string(repo(iss)).unwrap().replace("width_s = 86400.0", "width_s = 600.0");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("short.toml");
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    let (code, _, err) = run(&["simulate", f, "-o", "/dev/null"]);
    assert_eq!(code, Some(1), "{err}");
    let (code, out, err) = run(&["simulate", f, "--json", "--strict"]);
    assert_eq!(code, Some(3), "{err}");
    let e: Value = serde_json::from_str(&out).expect("one JSON error object: no result was printed");
    assert_eq!(e["kind"], "failure");
    assert!(e["message"].as_str().unwrap().contains("the window misses the plane by"), "{e}");
}

#[test]
fn a_payload_search_with_no_answer_exits_0_with_a_note_and_3_under_strict() {
    let args = ["payload", "--body", "earth", "--ascent", "tune", "--quiet", "--json"];
    let (code, out, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).expect("one document");
    assert_eq!(v["reached"], false);
    assert!(err.contains("note: target not reached: not even the empty vehicle reaches the target"), "{err}");
    let (code, out, err) = run(&[&args[..], &["--strict"]].concat());
    assert_eq!(code, Some(3), "{err}");
    assert!(serde_json::from_str::<Value>(&out).is_ok(), "the report is still the one document: {out}");
}

#[test]
fn a_tolerance_that_is_not_positive_is_refused_naming_the_flag() {
    for (cmd, bad) in [("simulate", "-1km"), ("simulate", "0km"), ("tune", "0m")] {
        let (code, out, err) = run(&[cmd, "--tolerance", bad]);
        assert_eq!(code, Some(2), "{cmd} {bad}: {err}");
        assert!(out.is_empty(), "nothing flown, nothing printed: {out}");
        assert!(err.contains("--tolerance") && err.contains("must be a positive finite distance"), "{err}");
    }
}

/// A flight in its orbit that breaks a path constraint its file declares
/// (the Atlas V's q·α) is not "reached", as `tune`, `optimize` and `payload`
/// judge it; a parking-orbit mission (the optimiser flies none yet) is named
/// no mode that would reach what it misses.
#[test]
fn a_broken_path_constraint_is_not_reached_and_a_parking_mission_gets_no_false_remedy() {
    let (_, out, _) = run(&["simulate", "vehicles/atlas-v-401.toml", "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"]["reached"], false);
    let unmet = v["verdict"]["unmet"].as_array().unwrap();
    assert!(unmet.iter().any(|u| u["kind"] == "path" && u["constraint"] == "max-q-alpha"), "{unmet:?}");
    assert_eq!(v["verdict"]["remedy"], "optimize");
    // The Falcon 9 GTO reaches its ω since it turns the plane in the
    // transfer burn (180.00° for 180°; 179.94° before, a miss): a fixed
    // coast puts the perigee elsewhere, a miss no mode is named for.
    let (_, out, _) = run(&["simulate", "vehicles/falcon9-gto.toml", "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"]["reached"], true, "{}", v["verdict"]);
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("vehicles/falcon9-gto.toml")).unwrap();
    let fixed =
        text.replace("parking = { altitude_m = 185000.0 }", "parking = { altitude_m = 185000.0, coast_s = 600.0 }");
    assert_ne!(fixed, text, "the file's parking line");
    let path = dir.path().join("falcon9-gto-fixed-coast.toml");
    std::fs::write(&path, fixed).unwrap();
    let (_, out, _) = run(&["simulate", path.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"]["unmet"][0]["kind"], "periapsis-argument", "{}", v["verdict"]);
    assert!(v["verdict"]["remedy"].is_null(), "{}", v["verdict"]);
    // A miss of the ascent's own (here max q: 33 kPa flown against 30 kPa
    // asked) is the optimal ascent's to mend: it flies parking orbits since
    // 2026-12-25.
    let strict_q = text.replace(
        "parking = { altitude_m = 185000.0 }",
        "parking = { altitude_m = 185000.0 }\npath = { max_q_pa = 30000.0 }",
    );
    let path = dir.path().join("falcon9-gto-30kpa.toml");
    std::fs::write(&path, strict_q).unwrap();
    let (_, out, _) = run(&["simulate", path.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    let unmet = v["verdict"]["unmet"].as_array().unwrap();
    assert!(unmet.iter().any(|u| u["kind"] == "path" && u["constraint"] == "max-q"), "{unmet:?}");
    assert_eq!(v["verdict"]["remedy"], "optimize", "{}", v["verdict"]);
}
