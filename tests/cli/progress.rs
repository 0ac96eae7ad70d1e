//! The progress line (issue 21 item 8): on a terminal's stderr, `tune`,
//! `payload` and the campaigns show their count, rate and ETA; piped, or
//! under `--quiet` or `--json`, nothing. The terminal is a pseudo-terminal
//! from Python's `pty` module (skipped where there is no python3).

use crate::ascent;
use std::path::Path;

/// Run the binary with `args` on a pseudo-terminal (stdin, stdout and
/// stderr all on it); what the terminal got.
fn on_a_terminal(dir: &Path, args: &[&str]) -> Option<String> {
    let bin = assert_cmd::cargo::cargo_bin("ascent");
    let script = "import os, pty, sys\n\
                  status = pty.spawn(sys.argv[1:])\n\
                  sys.exit(os.waitstatus_to_exitcode(status))\n";
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(bin)
        .args(args)
        .current_dir(dir)
        .stdin(std::process::Stdio::null())
        .output()
        .ok()?;
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn long_runs_show_progress_with_an_eta_on_a_terminal_only() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = ["sweep", "--vary", "mission.guidance.tau_s=150:200:6", "-o", "rows.csv"];
    let Some(shown) = on_a_terminal(dir.path(), &sweep) else {
        eprintln!("skipped: no python3 for a pseudo-terminal");
        return;
    };
    assert!(shown.contains("6/6 flights") && shown.contains("done in"), "{shown:?}");
    let tune = on_a_terminal(dir.path(), &["tune", "-o", "tuned.toml"]).unwrap();
    // The first flight against the cap, then the count it stopped at.
    assert!(tune.contains("1/≤600 flights, ") && tune.contains("ETA ≤ "), "{tune:?}");
    assert!(tune.contains(" flights, ") && tune.contains("done in "), "{tune:?}");
    let payload = on_a_terminal(dir.path(), &["payload", "--ascent", "tune", "-o", "heavy.toml"]).unwrap();
    assert!(payload.contains("1/≤40 probes, ") && payload.contains("done in "), "{payload:?}");
    // Silent under --quiet and --json, on the terminal too.
    for quiet in [
        &["sweep", "--vary", "mission.guidance.tau_s=150:200:6", "-o", "rows.csv", "--quiet"][..],
        &["sweep", "--vary", "mission.guidance.tau_s=150:200:6", "-o", "rows.csv", "--json"],
        &["tune", "--quiet"],
        &["tune", "--json"],
        &["payload", "--ascent", "tune", "--json"],
    ] {
        let text = on_a_terminal(dir.path(), quiet).unwrap();
        assert!(!text.contains(" flights, ") && !text.contains(" probes, "), "{quiet:?}: {text:?}");
    }
    // Piped (not a terminal): nothing on stderr but what was there before.
    let piped = ascent().current_dir(dir.path()).args(sweep).output().unwrap();
    assert!(piped.status.success());
    assert!(!String::from_utf8_lossy(&piped.stderr).contains("flights, "));
}
