//! `ascent optimize` end to end on Betts' Delta III (vehicles/delta-iii-gto.toml,
//! all five elements): the published optimum's final mass within 0.1 %, a
//! within 1e-5, e within 1e-4, the angles within 0.01°; the `-o` file that
//! `simulate` flies into the same orbit with the same mass; byte-identical
//! output run to run; bad flags.

use crate::{ascent, repo};
use serde_json::Value;

/// Betts' published optimal final mass, kg (Practical Methods for Optimal
/// Control, 2nd ed., SIAM 2010, the Delta III example).
const BETTS_KG: f64 = 7529.712;

fn delta3() -> String {
    repo("vehicles/delta-iii-gto.toml").display().to_string()
}

#[test]
fn delta_iii_reaches_betts_optimum_and_simulate_repeats_it() {
    let dir = tempfile::tempdir().unwrap();
    let optimal = dir.path().join("optimal.toml");
    let out =
        ascent().args(["optimize", &delta3(), "--vertical-rise", "0s", "--json", "-o"]).arg(&optimal).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let o: Value = serde_json::from_slice(&out.stdout).unwrap();
    let opt = &o["optimization"];
    assert_eq!(opt["reached"], true);
    let mass = opt["final_mass_kg"].as_f64().unwrap();
    assert!(mass >= 7522.0, "final mass {mass} kg against Betts' {BETTS_KG} kg");
    // Betts' five elements (a = 24,361.14 km, e = 0.7308, i = 28.5°,
    // Ω = 269.8°, ω = 130.5°) at the optimum.
    let orbit = &o["final_orbit"];
    let get = |k: &str| orbit[k].as_f64().unwrap();
    assert!((get("semi_major_axis_m") / 24_361_140.0 - 1.0).abs() < 1e-5, "a {}", get("semi_major_axis_m"));
    assert!((get("eccentricity") - 0.7308).abs() < 1e-4, "e {}", get("eccentricity"));
    for (k, want) in [("inclination_deg", 28.5), ("ascending_node_deg", 269.8), ("argument_of_periapsis_deg", 130.5)] {
        assert!((get(k) - want).abs() < 0.01, "{k} {} against {want}", get(k));
    }
    // The written file, flown by simulate at its default tolerance.
    let s = ascent().args(["simulate", "--json"]).arg(&optimal).output().unwrap();
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    let s: Value = serde_json::from_slice(&s.stdout).unwrap();
    let orbit = &s["final_orbit"];
    let apo = orbit["apoapsis_altitude_m"].as_f64().unwrap();
    let peri = orbit["periapsis_altitude_m"].as_f64().unwrap();
    let inc = orbit["inclination_deg"].as_f64().unwrap();
    assert!((apo - 35_786_116.112).abs() < 1000.0, "apoapsis {apo}");
    assert!((peri - 179_873.888).abs() < 1000.0, "periapsis {peri}");
    assert!((inc - 28.5).abs() < 0.05, "inclination {inc}");
    for (k, want) in [("ascending_node_deg", 269.8), ("argument_of_periapsis_deg", 130.5)] {
        let got = orbit[k].as_f64().unwrap();
        assert!((got - want).abs() < 0.05, "simulate's {k} {got} against {want}");
    }
    let m = s["end_mass_kg"].as_f64().unwrap();
    assert!((m - mass).abs() <= 1e-3 * mass, "simulate {m} kg, optimize {mass} kg");
}

#[test]
fn delta_iii_written_with_air_lit_boosters_reaches_the_same_optimum() {
    // tests/data/delta-iii-airlit.toml: the same vehicle as flown (6 SRBs on
    // the pad, 3 air-lit at their burnout, the core as one stage). The
    // optimiser's phases follow the burn sequence the staging model gives.
    let out = ascent()
        .args([
            "optimize",
            repo("tests/data/delta-iii-airlit.toml").to_str().unwrap(),
            "--vertical-rise",
            "0s",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let o: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(o["optimization"]["reached"], true);
    let mass = o["optimization"]["final_mass_kg"].as_f64().unwrap();
    assert!(mass >= 7522.0, "final mass {mass} kg against Betts' {BETTS_KG} kg");
}

#[test]
fn optimize_output_is_byte_identical_run_to_run() {
    let args = ["optimize", &delta3(), "--vertical-rise", "0s"];
    let a = ascent().args(args).output().unwrap();
    let b = ascent().args(args).output().unwrap();
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    let text = String::from_utf8(a.stdout).unwrap();
    assert!(text.contains("Optimisation (direct shooting, SQP)") && text.contains("target reached"), "{text}");
}

#[test]
fn bad_optimizer_flags_exit_2() {
    for (flag, value) in [("--knots", "0"), ("--knots-last", "1000"), ("--vertical-rise", "-1s")] {
        let out = ascent().args(["optimize", &delta3(), flag, value]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{flag} {value}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn a_circular_target_drops_the_files_argument_of_periapsis() {
    // The Delta III file targets Betts' ω; flags that make the target a
    // circular 200 km orbit leave ω meaning nothing (there is no
    // periapsis), so it is not a constraint and the orbit is reached (it
    // stalled on ω before). The node stays: it is the plane's.
    let out = ascent()
        .args(["optimize", &delta3(), "--target-altitude", "200km", "--inclination", "28.5", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let o: Value = serde_json::from_slice(&out.stdout).unwrap();
    let names = o["optimization"]["constraint_names"].as_array().unwrap();
    assert!(!names.iter().any(|n| n == "argument_of_periapsis_rad"), "{names:?}");
    assert!(names.iter().any(|n| n == "ascending_node_rad"), "{names:?}");
    assert_eq!(o["optimization"]["reached"], true);
}

/// An optimum that misses its target exits 1 with the result as the one
/// JSON document on stdout (`reached: false`), the reason on stderr: never
/// a second, error document after it (stdout would not parse as JSON).
#[test]
fn an_unmet_target_exits_1_with_one_json_document() {
    let out = ascent().args(["optimize", "--payload", "5t", "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let o: Value = serde_json::from_slice(&out.stdout).expect("stdout is one JSON document");
    assert_eq!(o["optimization"]["reached"], false);
    assert!(String::from_utf8_lossy(&out.stderr).contains("target not reached"));
}

/// Python's `optimize` defaults (literals in its `#[pyo3(signature)]`, which
/// cannot call Rust) are the core's `OptimizeOptions::default()`, as the
/// binary's flags read them: one question, one answer from every door.
#[test]
fn python_optimize_defaults_are_the_cores() {
    let text = std::fs::read_to_string(repo("python/src/studies.rs")).expect("python/src/studies.rs reads");
    let at = text.find("pub fn optimize<").expect("python's optimize is there");
    let sig_at = text[..at].rfind("#[pyo3(signature = (").expect("optimize has a signature");
    let sig = &text[sig_at..at];
    let value = |key: &str| -> f64 {
        let k = sig.find(&format!("{key}=")).unwrap_or_else(|| panic!("{key} has a default in {sig}"));
        let rest = &sig[k + key.len() + 1..];
        let end = rest.find([',', ')']).expect("the default ends");
        rest[..end].trim().parse().unwrap_or_else(|_| panic!("{key}'s default is a number in {sig}"))
    };
    let core = ascent_core::optimize::OptimizeOptions::default();
    assert_eq!(value("vertical_rise_s"), core.vertical_rise_s);
    assert_eq!(value("knots"), core.knots_before as f64);
    assert_eq!(value("knots_last"), core.knots_last as f64);
    assert_eq!(value("max_iterations"), core.sqp.max_iterations as f64);
}

/// `ascent optimize ARGS --payload PAYLOAD --json` in the repository: its
/// output and its one JSON document.
fn optimize_in_repo(args: &[&str], payload: &str) -> (std::process::Output, Value) {
    let out = ascent().current_dir(repo("")).arg("optimize").args(args).args(["--payload", payload, "--json"]).output();
    let out = out.unwrap();
    let o = serde_json::from_slice(&out.stdout).expect("one document");
    (out, o)
}

/// A flight that comes down keeps its propellant, and counted as mass it
/// looked better than any orbit: from its own guess (the tuned closed loop,
/// 11.6 t in orbit) the SQP walked the Ariane 5 to a 400 km equatorial
/// orbit (a 5.2° dogleg from Kourou) into an impact at 22 s with 652 t
/// "left". Such a flight is now worth nothing in orbit: the optimiser ends
/// in orbit in the plane (within 1.4 km of the periapsis at 100 iterations).
#[test]
fn the_optimiser_does_not_trade_the_orbit_for_a_crash_with_full_tanks() {
    let (out, o) =
        optimize_in_repo(&["vehicles/ariane5-eca.toml", "--target-altitude", "400km", "--inclination", "0"], "4701kg");
    assert_eq!(o["outcome"], "orbit", "{}", String::from_utf8_lossy(&out.stderr));
    assert!(o["end_mass_kg"].as_f64().unwrap() < 20_000.0, "{}", o["end_mass_kg"]);
    let i = o["final_orbit"]["inclination_deg"].as_f64().unwrap();
    assert!(i.abs() < 0.05, "the dogleg flown: i = {i}");
}

/// A plane out of reach is answered, not broken off (issue 18 items 7 and
/// "converges or reports why not"). The Delta II from the Cape to an
/// equatorial 400 km orbit with half its payload needs some 24° of plane
/// change that its second stage cannot give: the SQP used to end at its
/// 16th iteration with "the QP subproblem had no solution" (its penalty
/// grown to 1e10, the interior point defeated). Now a subproblem that fails
/// twice is solved rescaled, the iteration ends at the nearest point it finds ("the
/// constraints are out of reach"), and the answer is the shortfall from
/// that optimum's flight, in Δv and payload, never 0 m/s. Since the closed
/// loop plans from the propellant left at its cycle (2026-12-25) the tuned
/// start differs and this case spends its 100 iterations closing the plane
/// slowly (21.5° left, 2,867 m/s short) instead of stalling at 12: either
/// end is the nearest point found, neither a broken subproblem.
#[test]
fn an_out_of_reach_plane_ends_infeasible_with_its_shortfall() {
    let (out, o) = optimize_in_repo(
        &["vehicles/delta-ii-7920.toml", "--target-altitude", "400km", "--inclination", "0"],
        "2544kg",
    );
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let opt = &o["optimization"];
    assert!(opt["end"] == "infeasible" || opt["end"] == "max-iterations", "{opt}");
    assert_eq!(opt["reached"], false);
    let short = &opt["shortfall"];
    let dv = short["dv_m_s"].as_f64().expect("a shortfall in m/s");
    // The plane change alone, 2·v·sin(Δi/2) at 7.67 km/s for the 24° left,
    // is some 3.2 km/s; the propellant left is none.
    assert!(dv > 2000.0 && dv < 4500.0, "{short}");
    assert_eq!(short["reason"], "delta-v");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("short by") && stderr.contains("m/s of Δv"), "{stderr}");
}

/// A guess that falls is lifted before the SQP starts. The Delta IV
/// Heavy's tuned closed loop to GTO holds its DCSS's altitude by pointing
/// some 29° below the horizon; that pitch sampled at the knots and flown
/// open-loop dived into the ground, the SQP's first point was an impact,
/// and it ended there (its QP subproblem failed, 667 t "in orbit"). Lifted, the same
/// start ends in orbit near the target.
#[test]
fn a_guess_that_falls_is_lifted_into_space() {
    let gto = ["vehicles/delta-iv-heavy.toml", "--target-apoapsis", "35786km", "--target-periapsis", "250km"];
    let (out, o) = optimize_in_repo(&gto, "5758kg");
    assert_eq!(o["outcome"], "orbit", "{}", String::from_utf8_lossy(&out.stderr));
    let m = o["end_mass_kg"].as_f64().unwrap();
    assert!(m > 10_000.0 && m < 40_000.0, "{m}");
}

/// A reachable target is not called out of reach because the step box
/// collapsed: the Falcon 9 to 400 km at 51.6° with 11.4 t (the tuned start
/// since 2026-12-25) refuses steps until its box is 1e-7 of a radian, then
/// crawls with 1.5e-3 of violation left while the box grows back; the
/// stall watch counted those iterations and ended it "infeasible" at its
/// 34th. Iterations with the box under a thousandth of its size are not
/// counted now; the plane out of reach (0° from the Cape) still is.
#[test]
fn a_collapsed_box_is_not_taken_for_an_unreachable_target() {
    let (_, o) =
        optimize_in_repo(&["vehicles/falcon9.toml", "--target-altitude", "400km", "--inclination", "51.6"], "11400kg");
    let opt = &o["optimization"];
    assert_ne!(opt["end"], "infeasible", "{opt}");
    let i = o["final_orbit"]["inclination_deg"].as_f64().unwrap();
    assert!((i - 51.6).abs() < 0.05, "i = {i}");
    let (_, o) =
        optimize_in_repo(&["vehicles/falcon9.toml", "--target-altitude", "400km", "--inclination", "0"], "11400kg");
    assert_eq!(o["optimization"]["end"], "infeasible", "{}", o["optimization"]);
}
