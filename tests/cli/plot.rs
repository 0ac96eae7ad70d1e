//! `ascent simulate --plot` end to end: the page parses as XML, has its
//! panels, axis labels and event labels, is the same bytes for the same
//! flight, and goes through the same safe output as the CSV. (Built
//! without the `plot` feature, `--plot` is refused instead: `plot_off.rs`.)
#![cfg(feature = "plot")]

use crate::{ascent, repo};
use predicates::prelude::*;
use std::fs;

/// The text of every <text> element of an SVG, trimmed.
fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the plot is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .filter(|t| !t.is_empty())
        .collect()
}

fn plot(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flight.svg");
    ascent().arg("simulate").args(args).arg("--plot").arg(&path).assert().success();
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    fs::read_to_string(&path).unwrap()
}

#[test]
fn the_flight_page_has_its_panels_axes_and_events() {
    let svg = plot(&[]);
    let t = texts(&svg);
    let has = |s: &str| t.iter().any(|x| x == s);
    for panel in [
        "Trajectory, to scale (both axes km)",
        "Altitude",
        "Speed (inertial and surface-relative)",
        "Dynamic pressure",
        "Acceleration (sensed)",
        "Pitch and inertial flight-path angle",
        "Mass",
        "Δv spent and its losses",
        "Events (numbered on every panel)",
    ] {
        assert!(has(panel), "panel {panel:?} missing");
    }
    for axis in [
        "time (s)",
        "altitude (km)",
        "speed (m/s)",
        "q (kPa)",
        "acceleration (g0)",
        "above local horizontal (deg)",
        "mass (t)",
        "Δv (m/s)",
        "up from the launch site (km)",
    ] {
        assert!(has(axis), "axis label {axis:?} missing");
    }
    for legend in [
        "inertial",
        "relative to the rotating surface",
        "pitch: the thrust's direction",
        "flight-path angle of the inertial velocity",
        "gravity loss",
        "drag loss",
        "steering loss",
        // The target (the Z-MAP's, circular at 80 km) on the altitude and
        // speed panels and over the trajectory.
        "target orbit's altitude (80 km)",
        "target orbit's inertial speed at 80 km (vis-viva)",
    ] {
        assert!(has(legend), "legend {legend:?} missing");
    }
    assert_eq!(t.iter().filter(|x| *x == "target orbit's altitude (80 km)").count(), 2, "altitude and trajectory");
    assert!(has("along the launch site's horizontal, range over the rotating ground (km)"));
    assert!(has("longitude (deg east, on the rotating body)"));
    assert!(t.iter().any(|x| x.starts_with("top of the atmosphere (70 km)")));
    // The default flight's events, each in the list with its time.
    let json = ascent().args(["simulate", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    // The list: a number, the time, then the names at that time.
    for e in v["events"].as_array().unwrap() {
        let name = e["name"].as_str().unwrap();
        let label = match e["stage"].as_str() {
            Some(stage) => format!("{name} {stage}"),
            None => name.to_string(),
        };
        let at = format!("{:.1} s", e["t_s"].as_f64().unwrap());
        let listed = t.windows(2).any(|w| w[0] == at && w[1].split(", ").any(|l| l == label));
        assert!(listed, "event {label:?} at {at} not listed");
    }
    // Each numbered event is marked on the trajectory and on all seven time panels.
    let marks = t.iter().filter(|x| *x == "1").count();
    assert!(marks >= 8, "event 1 marked {marks} times");
}

#[test]
fn the_same_flight_draws_the_same_bytes() {
    let a = plot(&["--drag"]);
    let b = plot(&["--drag"]);
    assert_eq!(a, b);
    // A different flight draws a different page.
    assert_ne!(a, plot(&[]));
    // With drag, the impact flight's events are listed too.
    assert!(texts(&a).iter().any(|x| x.contains("impact")));
}

#[test]
fn a_long_flight_keeps_the_page_bounded() {
    // 10x the samples: the page holds a bounded decimation of them.
    let short = plot(&["--sample-interval", "1s"]);
    let long = plot(&["--sample-interval", "0.01s"]);
    texts(&long);
    assert!(long.len() < short.len() * 3, "{} vs {} bytes", long.len(), short.len());
}

#[test]
fn the_plot_and_the_summary_can_share_the_terminal() {
    ascent()
        .args(["simulate", "--plot", "-"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("<svg"))
        .stderr(predicate::str::contains("Outcome: orbit reached"));
}

#[test]
fn the_plot_output_is_refused_where_the_csv_is() {
    let dir = tempfile::tempdir().unwrap();
    let v = dir.path().join("v.toml");
    fs::copy(repo("vehicles/zmap.toml"), &v).unwrap();
    let original = fs::read(&v).unwrap();
    ascent()
        .current_dir(dir.path())
        .args(["simulate", "v.toml", "--plot", "./v.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--plot ./v.toml: this is the vehicle file v.toml"));
    assert_eq!(fs::read(&v).unwrap(), original);
    fs::create_dir(dir.path().join("d")).unwrap();
    ascent()
        .current_dir(dir.path())
        .args(["simulate", "--plot", "d"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--plot d: is a directory"));
    ascent()
        .current_dir(dir.path())
        .args(["simulate", "-o", "x.csv", "--plot", "./x.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is also the CSV output"));
    ascent()
        .args(["simulate", "-o", "-", "--plot", "-"])
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains("the CSV already goes to stdout"));
    // With --json the refusal is one JSON object naming the flag.
    let e = crate::json_refusal(ascent().current_dir(dir.path()).args(["simulate", "--json", "--plot", "d"]));
    assert_eq!((e["kind"].as_str(), e["field"].as_str()), (Some("input"), Some("--plot")), "{e}");
    // Nothing was written by any refused run.
    let mut names: Vec<String> =
        fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    names.sort();
    assert_eq!(names, ["d", "v.toml"]);
}

#[test]
fn a_refused_run_leaves_the_old_plot_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.svg");
    fs::write(&path, "old").unwrap();
    // A bad option is refused before the flight, after the plot path was named.
    ascent().args(["simulate", "--sample-interval", "0s", "--plot"]).arg(&path).assert().code(2);
    assert_eq!(fs::read_to_string(&path).unwrap(), "old", "the old file is untouched");
}

/// `ascent tune --plot` draws the tuned flight: the page of the flight that
/// `simulate` flies from the tuned file, byte for byte.
#[test]
fn tune_plots_the_tuned_flight() {
    let dir = tempfile::tempdir().unwrap();
    let (page, tuned) = (dir.path().join("tuned.svg"), dir.path().join("tuned.toml"));
    ascent().arg("tune").arg("-o").arg(&tuned).arg("--plot").arg(&page).assert().success();
    let again = dir.path().join("again.svg");
    ascent().arg("simulate").arg(&tuned).arg("--plot").arg(&again).assert().success();
    let (a, b) = (fs::read_to_string(&page).unwrap(), fs::read_to_string(&again).unwrap());
    assert!(texts(&a).iter().any(|t| t == "Altitude"));
    // The titles name different files; every other byte is the same flight.
    let strip = |s: &str| s.lines().filter(|l| !l.contains(".toml")).collect::<Vec<_>>().join("\n");
    assert_eq!(strip(&a), strip(&b), "tune --plot draws the flight the tuned file repeats");
    // And it is not the untuned flight's page.
    let untuned = plot(&[]);
    assert_ne!(strip(&a), strip(&untuned));
}

#[test]
fn an_elliptic_target_marks_both_apsides_and_keeps_the_flight_readable() {
    let gto = repo("vehicles/falcon9-gto.toml");
    let t = texts(&plot(&[gto.to_str().unwrap()]));
    let has = |s: &str| t.iter().any(|x| x == s);
    // The GTO's apogee is 190 times the flight's highest point: named, not
    // drawn, so the altitude curve is not flattened onto the axis.
    assert!(has("target apoapsis (35786 km, above the panel)"), "{t:?}");
    assert_eq!(t.iter().filter(|x| *x == "target periapsis (185 km)").count(), 2, "altitude and trajectory");
    assert!(has("target orbit's inertial speed at 185 km (vis-viva)"));
}
