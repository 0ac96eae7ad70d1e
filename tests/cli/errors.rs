//! Bad input: exact messages, exit code 2, nothing written.

use crate::{ascent, repo};
use predicates::prelude::*;

#[test]
fn every_bad_file_gets_its_exact_message_and_exit_code_2() {
    let expected: toml::Table =
        toml::from_str(&std::fs::read_to_string(repo("tests/bad-expected.toml")).unwrap()).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(repo("tests/bad"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 40, "the corpus has {} files", names.len());
    let dir = tempfile::tempdir().unwrap();
    for file in &names {
        let name = file.trim_end_matches(".toml");
        let want =
            expected.get(name).and_then(|v| v.as_str()).unwrap_or_else(|| panic!("no expected message for {file}"));
        let out_csv = dir.path().join(format!("{name}.csv"));
        for command in ["simulate", "budget"] {
            let mut cmd = ascent();
            cmd.current_dir(repo("")).arg(command).arg(format!("tests/bad/{file}"));
            if command == "simulate" {
                cmd.arg("-o").arg(&out_csv);
            }
            cmd.assert()
                .code(2)
                .stdout(predicate::str::is_empty())
                .stderr(predicate::eq(format!("error: tests/bad/{file}: {want}\n")));
            assert!(!out_csv.exists(), "{file}: a CSV was written");
        }
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "nothing is written for bad input");
    assert_eq!(expected.len(), names.len(), "tests/bad-expected.toml lists files that do not exist");
}

#[test]
fn bad_flags_exit_2_with_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--target-altitude", "-5km"], "target.apoapsis_m = -5000: must be above the launch site"),
        (&["simulate", "--target-altitude", "80 parsecs"], "'80 parsecs' is not a length"),
        (&["simulate", "--rtol", "0"], "'0' must be positive"),
        (&["simulate", "--rtol", "0.5"], "rtol = 0.5: must be in (0, 0.01]"),
        (
            &["simulate", "--body", "mars"],
            "--body mars: unknown body (known: kerbin, kerbin-seed, earth, kerbin-exponential, earth-exponential)",
        ),
        (&["simulate", "--sample-interval", "0s"], "sample_interval_s = 0: must be positive"),
        (&["simulate", "--sample-interval", "1e-7s"], "sample_interval_s = 1e-7: must be at least 1e-6 s"),
        (&["simulate", "--tau", "-3s"], "tau_s = -3: must be positive"),
        (&["simulate", "--kick-angle", "5"], "--kick-speed/--kick-angle apply to the gravity turn"),
        (&["simulate", "--latitude", "-95"], "launch.latitude_deg = -95: must be within ±90°"),
        (&["simulate", "--longitude", "-190"], "launch.longitude_deg = -190: must be within -180° to 360°"),
        (&["simulate", "--integrator", "euler"], "invalid value 'euler'"),
        (&["simulate", "--no-such-flag"], "unexpected argument '--no-such-flag'"),
        (&["simulate", "no/such/file.toml"], "no/such/file.toml: cannot read"),
        (&["launch"], "unrecognized subcommand 'launch'"),
    ];
    for (args, want) in cases {
        ascent()
            .args(*args)
            .assert()
            .code(2)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(*want));
    }
}

/// A fine sample interval is judged by the flight's own samples (issue 22,
/// item 6): 5 ms over the 86 400 s time limit would be 17 million samples,
/// but the default flight ends after about 47 000. (That the CSV of a
/// flight stopped by the limit is not left behind is the rule of every
/// failed flight, tested with the unwritable outputs below.)
#[test]
fn the_sample_limit_is_the_flights_not_the_time_limits() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("fine.csv");
    ascent().args(["simulate", "--sample-interval", "0.005s", "-o"]).arg(&csv).assert().success();
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!((40_000..60_000).contains(&rows), "{rows}");
    // 1 µs: the limit about 10 s in; exit 2, naming the flag.
    ascent()
        .args(["simulate", "--sample-interval", "0.000001s"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--sample-interval 0.000001s: more than 10000000 samples by t = "));
}

#[test]
fn an_unwritable_output_fails_without_litter() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing-dir").join("out.csv");
    ascent()
        .args(["simulate", "-o"])
        .arg(&target)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no such directory"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_vehicle_too_heavy_to_lift_is_an_outcome_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("brick.toml");
    std::fs::write(
        &path,
        "name = \"brick\"\n[aero]\ndrag_coefficient = 0.3\ndiameter_m = 1.5\n[[stage]]\nname = \"core\"\ndry_mass_kg = 50000.0\npropellant_kg = 9000.0\nengines = [{ mass_flow_kg_s = 50.0, isp_sl_s = 280.0, isp_vac_s = 310.0 }]\n",
    )
    .unwrap();
    ascent()
        .arg("simulate")
        .arg(&path)
        .assert()
        .success()
        .stdout(predicate::str::contains("Outcome: does not lift off: thrust never exceeds weight"));
}

/// A 5 MB stage name: the message about it echoes a cut name (its first 80
/// characters and its length), in every command and in `--json`, so the
/// message is a line, not 5 MB (it was echoed in full). Exit 2, the field
/// named.
#[test]
fn a_huge_stage_name_is_cut_in_the_message() {
    let dir = tempfile::tempdir().unwrap();
    let name = "x".repeat(5_000_000);
    let bad = std::fs::read_to_string(repo("tests/bad/negative-propellant.toml"))
        .unwrap()
        .replace("\"core\"", &format!("\"{name}\""));
    let path = dir.path().join("huge-name.toml");
    std::fs::write(&path, bad).unwrap();
    for command in ["simulate", "budget", "tune", "payload"] {
        let out = ascent().arg(command).arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{command}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.len() < 2_000, "{command}: a message of {} bytes", err.len());
        assert!(
            err.contains("… (5000000 bytes)\": propellant_kg = -5: must be a positive finite number"),
            "{command}: {err}"
        );
        assert!(out.stdout.is_empty(), "{command}");
        let out = ascent().arg(command).arg("--json").arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{command} --json");
        assert!(out.stdout.len() < 2_000, "{command} --json: {} bytes", out.stdout.len());
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["field"], "stage[0].propellant_kg");
    }
}

/// A value of 100 kB, the size of a careless paste or a hostile argument.
fn huge() -> String {
    "x".repeat(100_000)
}

/// Run `args` twice, plainly and with `--json`: each must exit 2 with a
/// message of under 2 kB (the value was echoed whole, up to three times)
/// that names `flag` and notes the value's length, and the JSON error
/// object must be as small, its `value` (when known) cut with the length.
fn assert_cut(args: &[String], flag: &str) {
    let out = ascent().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{flag}: {}", &err[..err.len().min(300)]);
    assert!(out.stdout.is_empty(), "{flag}: stdout");
    // (2.5 kB: the list of known field paths alone is about 1.9 kB.)
    assert!(err.len() < 2_500, "{flag}: a message of {} bytes", err.len());
    assert!(err.contains(flag), "{flag}: {err}");
    assert!(err.contains(" bytes)") || err.contains(" bytes cut)"), "{flag}: the length is not noted: {err}");
    let out = ascent().args(args).arg("--json").output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{flag} --json");
    assert!(out.stdout.len() < 2_500, "{flag} --json: {} bytes", out.stdout.len());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON error object");
    let message = json["message"].as_str().unwrap();
    assert!(message.contains(flag) || json["field"] == flag, "{flag} --json: {json}");
    if let Some(v) = json["value"].as_str() {
        assert!(v.len() < 200 && (v.len() <= 80 || v.contains(" bytes)")), "{flag} --json: value {v}");
    }
}

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// Clap's own errors repeat the value whole (its first line and its tip):
/// a value outside the choices, a flag that does not exist, a value its
/// parser refuses (the units' message, the shard's, the thread count's,
/// the flight count's).
#[test]
fn clap_errors_cut_a_huge_value() {
    let x = huge();
    assert_cut(&args(&["simulate", "--integrator", &x]), "--integrator");
    assert_cut(&args(&["simulate", &format!("--{x}")]), "unexpected argument");
    assert_cut(&args(&["simulate", "--target-altitude", &x]), "--target-altitude");
    assert_cut(&args(&["simulate", "--max-time", &x]), "--max-time");
    assert_cut(&args(&["simulate", "--rtol", &x]), "--rtol");
    assert_cut(&args(&["sweep", "--vary", "payload.mass_kg=1:2:2", "--shard", &format!("{x}/2")]), "--shard");
    assert_cut(&args(&["sweep", "--vary", "payload.mass_kg=1:2:2", "--threads", &x]), "--threads");
    let d = repo("docs/campaigns/zmap-dispersions.toml").display().to_string();
    assert_cut(&args(&["montecarlo", "--dispersions", &d, "--seed", "1", "-n", &x]), "--flights");
    assert_cut(&args(&["montecarlo", "--dispersions", &d, "-n", "1", "--seed", &x]), "--seed");
}

/// The binary's own refusals of a flag's value: `--body`, and every
/// `--vary` message (no `=`, a bad number, a bad count, an unknown field).
#[test]
fn flag_refusals_cut_a_huge_value() {
    let x = huge();
    assert_cut(&args(&["simulate", "--body", &x]), "--body");
    assert_cut(&args(&["budget", "--body", &x]), "--body");
    assert_cut(&args(&["sweep", "--vary", &x]), "--vary");
    assert_cut(&args(&["sweep", "--vary", &format!("payload.mass_kg={x}:2:2")]), "--vary");
    assert_cut(&args(&["sweep", "--vary", &format!("payload.mass_kg=1:2:{x}")]), "--vary");
    assert_cut(&args(&["sweep", "--vary", &format!("{x}=1:2:2")]), "--vary");
    assert_cut(&args(&["sweep", "--vary", &format!("payload.mass_kg=1:2:2:{x}")]), "--vary");
}

/// A custom body with a 100 kB name, and `--body` naming another: the list
/// of known bodies cuts the file's name too.
#[test]
fn the_known_bodies_cut_a_huge_custom_body_name() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("vehicles/zmap.toml")).unwrap();
    let path = dir.path().join("body.toml");
    let x = huge();
    std::fs::write(&path, format!("{text}\n[body]\nname = \"{x}\"\nradius_m = 600000.0\ngm_m3_s2 = 3.5316e12\n"))
        .unwrap();
    assert_cut(&args(&["simulate", path.to_str().unwrap(), "--body", "mars"]), "--body mars");
}

/// The readable output of `tune` and `payload` names the vehicle and the
/// body: a 100 kB vehicle name is cut there, as in `simulate`'s and
/// `budget`'s text (the JSON keeps it whole: it is data).
#[test]
fn tune_and_payload_text_cut_a_huge_vehicle_name() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("vehicles/zmap.toml")).unwrap();
    let x = huge();
    let path = dir.path().join("named.toml");
    std::fs::write(&path, text.replacen("name = \"Z-MAP Satellite Launch Kit\"", &format!("name = \"{x}\""), 1))
        .unwrap();
    for command in ["tune", "payload"] {
        let out = ascent().arg(command).arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{command}: {}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(stdout.len() < 20_000, "{command}: {} bytes of text", stdout.len());
        assert!(stdout.contains("… (100000 bytes)"), "{command}: the name is not cut with its length");
    }
}

/// The dispersions file: a 100 kB field path, kind or key. The loader's
/// message repeated the value whole (100 kB on stderr, 200 kB in `--json`);
/// a key, which serde's message names, is cut by the last resort that
/// bounds every message (its first and last half kilobyte).
#[test]
fn dispersions_messages_cut_a_huge_value() {
    let dir = tempfile::tempdir().unwrap();
    let x = huge();
    let cases = [
        (format!("[[dispersion]]\nfield = \"{x}\"\nkind = \"normal\"\nsigma = 0.01\n"), "dispersion[0]: field"),
        (format!("[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"{x}\"\nsigma = 0.01\n"), "dispersion[0]: kind"),
        (
            format!("[[dispersion]]\nfield = \"payload.mass_kg\"\n{x} = 1\nkind = \"normal\"\nsigma = 0.01\n"),
            "unknown field",
        ),
    ];
    for (i, (text, flag)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("d{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let d = path.to_str().unwrap();
        assert_cut(&args(&["montecarlo", "--dispersions", d, "-n", "1", "--seed", "1"]), flag);
    }
}

/// A vehicle path of 100 kB (longer than any the system opens) is cut in
/// the "cannot read" message.
#[test]
fn a_huge_input_path_is_cut() {
    let x = huge();
    assert_cut(&args(&["simulate", &x]), "cannot read");
    assert_cut(&args(&["budget", &format!("{x}.toml")]), "cannot read");
}

/// An output path is cut in every refusal that repeats it: a missing
/// directory (the path and its directory, both up to PATH_MAX), a directory
/// given as the output, an output that is the vehicle file.
#[test]
fn a_long_output_path_is_cut() {
    let dir = tempfile::tempdir().unwrap();
    // 3,000 bytes: 15 components of 199 bytes, under PATH_MAX and NAME_MAX.
    let component = "d".repeat(199);
    let missing = (0..15).map(|_| component.as_str()).collect::<Vec<_>>().join("/");
    let out = format!("{missing}/out.csv");
    assert!(out.len() > 2_900);
    let run = |args: &[&str]| {
        let out = ascent().current_dir(dir.path()).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.len() < 600, "a message of {} bytes: {err}", err.len());
        assert!(err.contains(" bytes)"), "the length is noted: {err}");
        err
    };
    assert!(run(&["simulate", "-o", &out]).contains("-o "));
    assert!(run(&["simulate", "--plot", &format!("{missing}/p.svg")]).contains("--plot "));
    // A long name of a directory that exists, and of the vehicle file itself.
    let long = "v".repeat(200);
    std::fs::create_dir(dir.path().join(&long)).unwrap();
    assert!(run(&["simulate", "-o", &long]).contains("is a directory"));
    let vehicle = format!("{}.toml", "w".repeat(200));
    std::fs::copy(crate::repo("vehicles/zmap.toml"), dir.path().join(&vehicle)).unwrap();
    assert!(run(&["simulate", &vehicle, "-o", &vehicle]).contains("this is the vehicle file"));
}

/// `--wind FILE`: a bad file is exit 2 at its line, a bad point names the
/// flag and the file; a good one (plain or a Wyoming sounding) flies, and
/// the max-Q line adds the airspeed.
#[test]
fn wind_files_are_read_or_refused_at_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let short = write("short.txt", "0 5 270\n1000 8\n");
    let back = write("back.txt", "0 5 270\n1000 8 270\n500 9 270\n");
    let empty = write("empty.txt", "# nothing\n");
    for (file, want) in [
        (&short, format!("{}:2: not a wind point", short.display())),
        (&back, format!("--wind {}: wind.points = 500: point 2: altitude does not increase", back.display())),
        (&empty, format!("{}: no wind points", empty.display())),
    ] {
        ascent()
            .arg("simulate")
            .arg("--wind")
            .arg(file)
            .assert()
            .code(2)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(want));
    }
    let plain = write("plain.txt", "# altitude_m speed_m_s from_deg\n0 5 270\n10000, 40, 280\n");
    let out = ascent().arg("simulate").arg("--wind").arg(&plain).assert().success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(text.lines().any(|l| l.starts_with("Max-Q:") && l.contains("airspeed")), "{text}");
    let calm = ascent().arg("simulate").assert().success();
    assert!(!String::from_utf8(calm.get_output().stdout.clone()).unwrap().contains("airspeed"));
}
