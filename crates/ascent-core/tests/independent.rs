//! The library's flight against an independent integration of the same
//! equations (tools/reference_flight.py: Python, scipy's DOP853 at rtol 1e-12,
//! written from the equations, not from this crate's source).
//!
//! "A simulator is believed when it reproduces results it did not produce."
//!
//! The flight: tests/data/reference-flight.toml, from the pad through booster
//! burnout, core burnout and upper-stage ignition, cut-off on the Keplerian
//! apoapsis, and the coast with drag to the top of the atmosphere.
//!
//! Needs python3 with scipy and numpy. Without them the test prints
//! "skipped: python3 with scipy not found" and passes, unless the environment
//! variable CI is set (to anything but "", "0" or "false"), where it fails.

use ascent_core::Options;
use ascent_core::{EventRecord, Flight, Sample};
use std::collections::HashMap;
use std::path::PathBuf;
use std::process::Command;

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scipy_available() -> bool {
    Command::new("python3").args(["-c", "import scipy, numpy"]).output().map(|o| o.status.success()).unwrap_or(false)
}

/// Values of a flat JSON object: numbers and strings only (what the script prints).
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Num(f64),
    Str(String),
}

/// Parse a flat JSON object `{"key": number | "string", ...}`.
fn parse_flat_json(text: &str) -> Result<HashMap<String, Value>, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    let skip_ws = |i: &mut usize| {
        while *i < chars.len() && chars[*i].is_whitespace() {
            *i += 1;
        }
    };
    let string = |i: &mut usize| -> Result<String, String> {
        if chars.get(*i) != Some(&'"') {
            return Err(format!("expected '\"' at {i}"));
        }
        *i += 1;
        let mut s = String::new();
        loop {
            match chars.get(*i) {
                None => return Err("unterminated string".into()),
                Some('"') => {
                    *i += 1;
                    return Ok(s);
                }
                Some('\\') => {
                    let c = chars.get(*i + 1).ok_or("bad escape")?;
                    s.push(match c {
                        'n' => '\n',
                        't' => '\t',
                        other => *other,
                    });
                    *i += 2;
                }
                Some(c) => {
                    s.push(*c);
                    *i += 1;
                }
            }
        }
    };
    let mut map = HashMap::new();
    skip_ws(&mut i);
    if chars.get(i) != Some(&'{') {
        return Err("expected '{'".into());
    }
    i += 1;
    loop {
        skip_ws(&mut i);
        if chars.get(i) == Some(&'}') {
            break;
        }
        let key = string(&mut i)?;
        skip_ws(&mut i);
        if chars.get(i) != Some(&':') {
            return Err(format!("expected ':' after {key:?}"));
        }
        i += 1;
        skip_ws(&mut i);
        let value = if chars.get(i) == Some(&'"') {
            Value::Str(string(&mut i)?)
        } else {
            let start = i;
            while i < chars.len() && !matches!(chars[i], ',' | '}') && !chars[i].is_whitespace() {
                i += 1;
            }
            let tok: String = chars[start..i].iter().collect();
            Value::Num(tok.parse().map_err(|e| format!("{key}: {tok:?}: {e}"))?)
        };
        map.insert(key, value);
        skip_ws(&mut i);
        match chars.get(i) {
            Some(',') => i += 1,
            Some('}') => break,
            _ => return Err(format!("expected ',' or '}}' at {i}")),
        }
    }
    Ok(map)
}

struct Reference(HashMap<String, Value>);

impl Reference {
    fn num(&self, key: &str) -> f64 {
        match self.0.get(key) {
            Some(Value::Num(x)) => *x,
            other => panic!("reference: {key}: expected a number, got {other:?}"),
        }
    }

    fn text(&self, key: &str) -> String {
        match self.0.get(key) {
            Some(Value::Str(s)) => s.clone(),
            Some(Value::Num(x)) => x.to_string(),
            None => panic!("reference: {key} missing"),
        }
    }

    fn state(&self, prefix: &str) -> [f64; 7] {
        ["x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "mass_kg"].map(|k| self.num(&format!("{prefix}_{k}")))
    }

    fn losses(&self, prefix: &str) -> [f64; 4] {
        ["dv_ideal_m_s", "loss_gravity_m_s", "loss_drag_m_s", "loss_steering_m_s"]
            .map(|k| self.num(&format!("{prefix}_{k}")))
    }
}

fn event<'a>(f: &'a Flight, name: &str, stage: Option<&str>) -> &'a EventRecord {
    f.events
        .iter()
        .find(|e| e.name == name && e.stage.as_deref() == stage)
        .unwrap_or_else(|| panic!("the library's flight has no event {name} {stage:?}: {:#?}", f.events))
}

fn sample<'a>(f: &'a Flight, label: &str) -> &'a Sample {
    let names: Vec<String> = f.stages.iter().map(|s| s.name.clone()).collect();
    f.samples
        .iter()
        .find(|s| s.event.is_some_and(|e| e.label(&names) == label))
        .unwrap_or_else(|| panic!("no telemetry sample at event {label}"))
}

fn state(s: &Sample) -> [f64; 7] {
    [s.x_m, s.y_m, s.z_m, s.vx_m_s, s.vy_m_s, s.vz_m_s, s.mass_kg]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn library_flight_matches_the_independent_scipy_integration() {
    if !scipy_available() {
        if std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false")) {
            panic!("CI is set but python3 with scipy and numpy is not importable: the independent check cannot run");
        }
        eprintln!("skipped: python3 with scipy not found");
        return;
    }
    let root = repo_root();
    let data = root.join("tests/data/reference-flight.toml");
    let script = root.join("tools/reference_flight.py");

    // The reference.
    let out = Command::new("python3").arg(&script).arg(&data).output().expect("run python3");
    assert!(
        out.status.success(),
        "{} failed: {}\n{}",
        script.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let py = Reference(parse_flat_json(&String::from_utf8_lossy(&out.stdout)).expect("parse the script's JSON"));

    // The library.
    let f = ascent_core::load_str(&std::fs::read_to_string(&data).expect("read the vehicle file")).expect("load");
    let fl =
        ascent_core::simulate(&f.vehicle, &f.mission, &Options { rtol: 1e-12, ..Default::default() }).expect("fly");

    eprintln!(
        "reference: scipy {} numpy {} python {}, {} at rtol {}",
        py.text("scipy_version"),
        py.text("numpy_version"),
        py.text("python_version"),
        py.text("method"),
        py.text("rtol")
    );
    let mut worst_t: f64 = 0.0;
    let mut worst_r: f64 = 0.0;
    let mut worst_v: f64 = 0.0;
    let mut worst_m: f64 = 0.0;
    let mut worst_m_raw: f64 = 0.0;

    // Lift-off mass, and the event times.
    let liftoff = event(&fl, "lift-off", None);
    assert_eq!(liftoff.t_s, 0.0, "the vehicle lifts off at once");
    let dm = rel(liftoff.mass_kg, py.num("liftoff_mass_kg"));
    eprintln!("lift-off mass: rust {} ref {} rel {dm:.2e}", liftoff.mass_kg, py.num("liftoff_mass_kg"));
    worst_m = worst_m.max(dm);
    let times = [
        ("booster burnout", event(&fl, "burnout", Some("boosters")).t_s, py.num("booster_burnout_t_s")),
        ("core burnout", event(&fl, "burnout", Some("core")).t_s, py.num("core_burnout_t_s")),
        ("cut-off", event(&fl, "cut-off", None).t_s, py.num("cutoff_t_s")),
        ("atmosphere exit", event(&fl, "atmosphere-exit", None).t_s, py.num("atmosphere_exit_t_s")),
    ];
    for (what, tr, tp) in times {
        let d = rel(tr, tp);
        eprintln!("t {what:16}: rust {tr:.12} ref {tp:.12} diff {:+.3e} s rel {d:.2e}", tr - tp);
        println!("VALIDATION|independent|{what} time (s)|{tp:.9}|{tr:.9}|{d:.2e}");
        worst_t = worst_t.max(d);
    }
    // The upper stage ignites at the core's burnout, and cut-off comes before the atmosphere exit.
    assert_eq!(event(&fl, "ignition", Some("upper")).t_s, event(&fl, "burnout", Some("core")).t_s);
    assert!(event(&fl, "cut-off", None).altitude_m < 70_000.0);

    // Mass at the core's burnout (before its separation): pure bookkeeping.
    let (mr, mp) = (event(&fl, "burnout", Some("core")).mass_kg, py.num("core_burnout_mass_before_separation_kg"));
    let d = rel(mr, mp);
    eprintln!("mass at core burnout: rust {mr} ref {mp} rel {d:.2e}");
    worst_m = worst_m.max(d);

    // States at cut-off and at the atmosphere exit.
    let upper_mdot: f64 = f.vehicle.stages[2].engines.iter().map(|e| e.count as f64 * e.mass_flow_kg_s).sum();
    let t_cut_r = event(&fl, "cut-off", None).t_s;
    for (label, prefix) in [("cut-off", "cutoff"), ("atmosphere-exit", "atmosphere_exit")] {
        let s = sample(&fl, label);
        let (r, p) = (state(s), py.state(prefix));
        let dr = norm(&[r[0] - p[0], r[1] - p[1], r[2] - p[2]]) / norm(&p[0..3]);
        let dv = norm(&[r[3] - p[3], r[4] - p[4], r[5] - p[5]]) / norm(&p[3..6]);
        let names = ["x", "y", "z", "vx", "vy", "vz", "mass"];
        for k in 0..7 {
            eprintln!("{label:15} {:4}: rust {:+.12e} ref {:+.12e} diff {:+.3e}", names[k], r[k], p[k], r[k] - p[k]);
        }
        // The mass at cut-off moves with the cut-off time (m' = -mdot of the
        // upper stage): compare the bookkeeping at the same instant.
        let mp_at_rust_t = p[6] - upper_mdot * (t_cut_r - py.num("cutoff_t_s"));
        let dm = rel(r[6], mp_at_rust_t);
        let dm_raw = rel(r[6], p[6]);
        eprintln!(
            "{label:15}: |dr|/|r| {dr:.2e}  |dv|/|v| {dv:.2e}  mass rel {dm_raw:.2e} (at the same cut-off time {dm:.2e})"
        );
        println!("VALIDATION|independent|{label} position (m)|{:.3}|{:.3}|{dr:.2e}", norm(&p[0..3]), norm(&r[0..3]));
        println!("VALIDATION|independent|{label} velocity (m/s)|{:.6}|{:.6}|{dv:.2e}", norm(&p[3..6]), norm(&r[3..6]));
        println!("VALIDATION|independent|{label} mass (kg)|{:.6}|{:.6}|{dm:.2e}", mp_at_rust_t, r[6]);
        worst_r = worst_r.max(dr);
        worst_v = worst_v.max(dv);
        worst_m = worst_m.max(dm);
        worst_m_raw = worst_m_raw.max(dm_raw);
        // Delta-v integrals (information; asserted loosely against the ideal Delta-v).
        let lr = [s.dv_ideal_m_s, s.loss_gravity_m_s, s.loss_drag_m_s, s.loss_steering_m_s];
        let lp = py.losses(prefix);
        for (k, what) in ["ideal dv", "gravity loss", "drag loss", "steering loss"].iter().enumerate() {
            let d = (lr[k] - lp[k]).abs() / lp[0];
            eprintln!("{label:15} {what:13}: rust {:.9} ref {:.9} m/s, diff/ideal {d:.2e}", lr[k], lp[k]);
            assert!(d < 1e-6, "{label}: {what}: rust {} ref {}", lr[k], lp[k]);
        }
    }

    eprintln!(
        "worst relative differences: event time {worst_t:.2e}, position {worst_r:.2e}, velocity {worst_v:.2e}, \
         mass {worst_m:.2e} (as flown, with the cut-off time difference: {worst_m_raw:.2e})"
    );
    assert!(worst_t < 1e-8, "event times differ by {worst_t:.2e} relative");
    assert!(worst_r < 1e-8, "positions differ by {worst_r:.2e} relative");
    assert!(worst_v < 1e-8, "velocities differ by {worst_v:.2e} relative");
    assert!(worst_m < 1e-12, "masses differ by {worst_m:.2e} relative");
    // As flown, the mass after cut-off carries mdot·(cut-off time difference):
    // 17.73 kg/s × 2.7e-9 s / 5102 kg ≈ 1e-11 at the time of writing.
    assert!(worst_m_raw < 1e-9, "masses after cut-off differ by {worst_m_raw:.2e} relative");
}

#[test]
fn flat_json_parser_reads_what_the_script_prints() {
    let m = parse_flat_json("{\n \"a_t_s\": 23.5,\n \"n\": 806, \"s\": \"1.17.1\", \"e\": -1e-12}\n").unwrap();
    assert_eq!(m["a_t_s"], Value::Num(23.5));
    assert_eq!(m["n"], Value::Num(806.0));
    assert_eq!(m["s"], Value::Str("1.17.1".into()));
    assert_eq!(m["e"], Value::Num(-1e-12));
    assert!(parse_flat_json("[1]").is_err());
}

/// The scipy flight at `rtol`: its atmosphere-exit time and position, and
/// its right-hand-side evaluations.
fn scipy_exit(script: &std::path::Path, data: &std::path::Path, rtol: f64) -> (f64, [f64; 3], f64) {
    let out = Command::new("python3")
        .arg(script)
        .arg(data)
        .args(["--method", "DOP853", "--rtol", &format!("{rtol:e}")])
        .output()
        .expect("run python3");
    assert!(out.status.success(), "{} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr));
    let py = Reference(parse_flat_json(&String::from_utf8_lossy(&out.stdout)).expect("parse the script's JSON"));
    let r = [py.num("atmosphere_exit_x_m"), py.num("atmosphere_exit_y_m"), py.num("atmosphere_exit_z_m")];
    (py.num("atmosphere_exit_t_s"), r, py.num("nfev"))
}

/// Issue 11: at the same final error, a flight needs at most the
/// right-hand-side evaluations of a DOP853 reference, at every tolerance from
/// 1e-6 to 1e-12. Each tool's error is its distance from its own tight run
/// at the top of the atmosphere (the two models differ by about 1e-8 m,
/// more than the tightest errors compared); ascent's figure is its cheapest
/// run at least as accurate, over both methods and a grid of tolerances
/// (tools/wp_reference.py prints the table).
#[test]
fn evaluations_at_equal_error_are_at_most_scipys_dop853() {
    if !scipy_available() {
        if std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false")) {
            panic!("CI is set but python3 with scipy and numpy is not importable: the check cannot run");
        }
        eprintln!("skipped: python3 with scipy not found");
        return;
    }
    use ascent_core::Method;
    let root = repo_root();
    let data = root.join("tests/data/reference-flight.toml");
    let script = root.join("tools/reference_flight.py");
    let f = ascent_core::load_str(&std::fs::read_to_string(&data).expect("read the vehicle file")).expect("load");
    let (t_exit, scipy_ref, _) = scipy_exit(&script, &data, 1e-13);
    // The same flight cut at scipy's exit instant, no samples after the
    // first (so DOP853 builds its interpolant only where an event needs it,
    // as solve_ivp does).
    let fly = |method: Method, rtol: f64| {
        let options = Options { method, rtol, max_time_s: t_exit, sample_interval_s: Some(1e5), ..Default::default() };
        let fl = ascent_core::simulate(&f.vehicle, &f.mission, &options).expect("fly");
        (fl.end_position_m, fl.solver.rhs_evaluations as f64)
    };
    let (ascent_ref, _) = fly(Method::DormandPrince853, 1e-14);
    let mut runs = Vec::new();
    for method in [Method::DormandPrince45, Method::DormandPrince853] {
        for k in 20..55 {
            let (r, n) = fly(method, 10f64.powf(-k as f64 / 4.0));
            runs.push((n, norm(&[r[0] - ascent_ref[0], r[1] - ascent_ref[1], r[2] - ascent_ref[2]]), method, k));
        }
    }
    for k in 6..=12 {
        let rtol = 10f64.powi(-k);
        let (_, r, n) = scipy_exit(&script, &data, rtol);
        let err = norm(&[r[0] - scipy_ref[0], r[1] - scipy_ref[1], r[2] - scipy_ref[2]]);
        let best = runs
            .iter()
            .filter(|run| run.1 <= err)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or_else(|| panic!("scipy rtol {rtol:e}: no ascent run as accurate as {err:.2e} m"));
        eprintln!(
            "scipy rtol {rtol:e}: {n} evaluations, error {err:.2e} m; ascent {:?} rtol 1e{:.2}: {} evaluations, {:.2e} m",
            best.2,
            -(best.3 as f64) / 4.0,
            best.0,
            best.1
        );
        assert!(
            best.0 <= n,
            "scipy rtol {rtol:e}: ascent needs {} evaluations for {:.2e} m, scipy {n} for {err:.2e} m",
            best.0,
            best.1
        );
    }
}
