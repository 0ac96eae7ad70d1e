//! `ascent man --all DIR` and `ascent completions`: a page per command, and
//! completions of the vehicle file, the body names and every enumerated value.

use crate::ascent;
use std::fs;

/// The commands of `ascent --help`, as the man pages name them.
const COMMANDS: [&str; 9] =
    ["simulate", "budget", "sweep", "montecarlo", "tune", "payload", "optimize", "completions", "man"];

#[test]
fn man_all_writes_a_parseable_page_per_command() {
    let dir = tempfile::tempdir().unwrap();
    ascent().args(["man", "--all"]).arg(dir.path()).assert().success().stdout("");
    let mut names: Vec<String> =
        fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    let mut expected: Vec<String> = COMMANDS.iter().map(|c| format!("ascent-{c}.1")).collect();
    expected.push("ascent.1".into());
    expected.sort();
    assert_eq!(names, expected);
    let page = |name: &str| fs::read_to_string(dir.path().join(name)).unwrap();
    // The top-level page is `ascent man`'s, less the help command's entry.
    let top = page("ascent.1");
    assert!(top.contains(".TH ascent 1"), "{top}");
    for c in COMMANDS {
        let text = page(&format!("ascent-{c}.1"));
        assert!(text.contains(&format!(".TH ascent-{c} 1")), "{c}: {text}");
        assert!(text.contains(".SH NAME") && text.contains(".SH SYNOPSIS"), "{c}");
        // Each page is the command's own: its flags (roff escapes the hyphens).
        let flag = match c {
            "simulate" => "iip\\-drag",
            "budget" => "transfer\\-to",
            "sweep" => "vary",
            "montecarlo" => "dispersions",
            "tune" => "max\\-flights",
            "payload" => "max\\-tunes",
            "optimize" => "knots\\-last",
            "completions" => "SHELL",
            _ => "all",
        };
        assert!(text.contains(flag), "{c}: no {flag}");
        // Every line a roff request, text, or a continuation: nothing unbalanced.
        assert_eq!(text.matches(".RS").count(), text.matches(".RE").count(), "{c}");
        assert!(top.contains(&format!("ascent\\-{c}(1)")), "ascent.1 does not refer to ascent-{c}(1)");
    }
    // Written again over itself: the same pages.
    ascent().args(["man", "--all"]).arg(dir.path()).assert().success();
    // A directory that is not there: refused, nothing written.
    ascent().args(["man", "--all"]).arg(dir.path().join("missing")).assert().code(2);
    // `ascent man` alone is the top-level page on stdout.
    ascent().arg("man").assert().success().stdout(predicates::str::contains(".TH ascent 1"));
}

#[test]
fn bash_completes_vehicle_files_body_names_and_enumerated_values() {
    let out = ascent().args(["completions", "bash"]).output().unwrap();
    assert!(out.status.success());
    let script = String::from_utf8(out.stdout).unwrap();
    // --body: the core's presets, one list.
    let presets = ascent_core::PRESETS.join(" ");
    assert!(script.contains(&format!("compgen -W \"{presets}\"")), "no body names");
    for values in
        ["dopri5 rk4 dop853", "seed closed-loop timed", "text json csv", "keplerian flat-field", "optimal tune"]
    {
        assert!(script.contains(&format!("compgen -W \"{values}\"")), "no {values}");
    }
    // The vehicle argument: *.toml files and directories.
    assert!(script.contains("compgen -f -X '!*.toml'"), "no vehicle-file hint");
    assert!(script.contains("complete -F _ascent_vehicle"));
    // zsh and fish: the vehicle is a file, --body the presets.
    let zsh = String::from_utf8(ascent().args(["completions", "zsh"]).output().unwrap().stdout).unwrap();
    assert!(zsh.contains(":_files") && zsh.contains(&format!(":BODY:({presets})")));

    // And bash itself, where there is one: what a user gets at the TAB.
    if std::process::Command::new("bash").arg("--version").output().is_err() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("vehicles")).unwrap();
    for f in ["vehicles/a.toml", "vehicles/notes.txt", "b.toml"] {
        fs::write(dir.path().join(f), "").unwrap();
    }
    fs::write(dir.path().join("ascent.bash"), &script).unwrap();
    let complete = |words: &str| -> String {
        let probe = format!(
            "source ./ascent.bash 2>/dev/null; COMP_WORDS=({words}); COMP_CWORD=$((${{#COMP_WORDS[@]}}-1)); \
             _ascent_vehicle ascent \"${{COMP_WORDS[COMP_CWORD]}}\" \"${{COMP_WORDS[COMP_CWORD-1]}}\" 2>/dev/null; \
             echo \"${{COMPREPLY[*]}}\""
        );
        let out = std::process::Command::new("bash").arg("-c").arg(probe).current_dir(dir.path()).output().unwrap();
        String::from_utf8(out.stdout).unwrap().trim().to_string()
    };
    assert_eq!(complete("ascent simulate ve"), "vehicles");
    assert_eq!(complete("ascent simulate vehicles/"), "vehicles/a.toml");
    assert_eq!(complete("ascent tune b"), "b.toml");
    assert_eq!(complete("ascent simulate --body ea"), "earth earth-exponential");
    assert_eq!(complete("ascent budget --integrator d"), "");
    assert_eq!(complete("ascent simulate --integrator d"), "dopri5 dop853");
    assert_eq!(complete("ascent sim"), "simulate");
}
