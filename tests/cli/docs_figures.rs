//! The documents' figures against what the binary prints (issue 21, part 4).
//!
//! - Every ```text block of README.md, BENCHMARKS.md, VALIDATION.md and
//!   docs/*.md that starts with a `$ ascent …` line is run, and each of its
//!   lines must appear in the command's output, in order (a `...` line stands
//!   for lines left out). A line that states a work estimate ("estimated …
//!   CPU time") is a timing: only what comes before "estimated" is compared.
//! - The figures quoted in prose and tables (the tour's counts, the tune's τ
//!   and Δv, the payload tables, the vehicle library's flights, budgets and
//!   payloads in README.md and docs/vehicles.md, BENCHMARKS.md's evaluation
//!   counts and tolerance table, VALIDATION.md's drop zones) are rebuilt from
//!   the binary's output, formatted as the document writes them, and must be
//!   found in the document (whitespace and line breaks aside): this file and
//!   `docs_figures/` (benchmarks.rs, validation.rs, vehicles.rs).
//! - Heavy checks (blocks and quotes that run `payload`, `tune`, `optimize`
//!   or `sweep`) are `#[ignore]`d, so that `cargo test` stays short (issue 21
//!   item 6); `.ci/run` runs them: `cargo test --workspace --locked --test
//!   cli docs_figures -- --ignored`.
//! - Timings (µs, ms, seconds of wall time) cannot be checked: the README's
//!   Speed section must point to BENCHMARKS.md for them, and the README's
//!   wall-time table must name the processor, the command and the date.
//!
//! A number that changes fails here (or in `.ci/run`) until the document is
//! updated.

use crate::{ascent, repo};
use serde_json::Value;
use std::fs;

mod benchmarks;
mod validation;
mod vehicles;

fn read(path: &str) -> String {
    fs::read_to_string(repo(path)).unwrap_or_else(|e| panic!("cannot read {path}: {e}"))
}

/// Whitespace runs (line breaks included) as one space.
fn squash(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// stdout then stderr of `ascent ARGS`, run from the repository root.
fn run(args: &[&str]) -> String {
    let out = ascent().current_dir(repo("")).args(args).output().expect("runs");
    assert!(
        out.status.success(),
        "ascent {} exited {:?}: {}",
        args.join(" "),
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr)
}

fn json(args: &[&str]) -> Value {
    let out = ascent().current_dir(repo("")).args(args).output().expect("runs");
    assert!(out.status.success(), "ascent {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// The number that follows `prefix` in `text` (the first occurrence).
fn after(text: &str, prefix: &str) -> f64 {
    let at = text.find(prefix).unwrap_or_else(|| panic!("{prefix:?} not in the output:\n{text}"));
    let rest = text[at + prefix.len()..].trim_start();
    let end = rest.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+')).unwrap_or(rest.len());
    rest[..end].trim_end_matches('.').parse().unwrap_or_else(|_| panic!("no number after {prefix:?}: {rest:.40}"))
}

/// `x` with `decimals` decimals and thousands separators: 3722.9 → "3,722.9".
fn grouped(x: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, x.abs());
    let (int, frac) = s.split_once('.').map_or((s.as_str(), None), |(i, f)| (i, Some(f)));
    let mut out = String::new();
    for (i, c) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    if let Some(f) = frac {
        out.push('.');
        out.push_str(f);
    }
    if x < 0.0 {
        format!("−{out}")
    } else {
        out
    }
}

/// Every quoted figure must be found in `doc`; the message lists all that are not.
fn assert_quoted(doc: &str, quotes: &[String]) {
    let text = squash(&read(doc));
    let missing: Vec<&String> = quotes.iter().filter(|q| !text.contains(&squash(q))).collect();
    assert!(missing.is_empty(), "{doc} does not say what the binary prints; expected to find:\n{missing:#?}");
}

/// A work estimate's line ("…, estimated 562 days of CPU time, …"): a
/// timing, which depends on the machine and the build. What comes before
/// "estimated" (the command and the flight count) must be the same.
fn is_timing(line: &str) -> bool {
    line.contains("estimated") && line.contains("CPU time")
}

fn same_line(doc: &str, out: &str) -> bool {
    if is_timing(doc) {
        is_timing(out) && doc.split("estimated").next() == out.split("estimated").next()
    } else {
        doc == out
    }
}

/// The ```text blocks of `doc` that start with `$ ascent `: (line number, block lines).
fn command_blocks(doc: &str) -> Vec<(usize, Vec<String>)> {
    let text = read(doc);
    let mut blocks = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((n, line)) = lines.next() {
        if line.trim_end() == "```text" {
            let body: Vec<String> =
                lines.by_ref().map(|(_, l)| l).take_while(|l| !l.starts_with("```")).map(String::from).collect();
            if body.first().is_some_and(|l| l.starts_with("$ ascent ") || l == "$ ascent") {
                blocks.push((n + 1, body));
            }
        }
    }
    blocks
}

/// The lines of `block` (after its command) that are not in `output` in order.
fn lines_not_in_order(block: &[String], output: &str) -> Vec<String> {
    let out: Vec<&str> = output.lines().collect();
    let mut i = 0;
    let mut missing = Vec::new();
    for line in &block[1..] {
        if line.trim() == "..." {
            continue;
        }
        match out[i..].iter().position(|o| same_line(line, o)) {
            Some(k) => i += k + 1,
            None => missing.push(line.clone()),
        }
    }
    missing
}

/// The documents whose `$ ascent` blocks are run: README.md, BENCHMARKS.md,
/// VALIDATION.md and docs/*.md.
fn documents() -> Vec<String> {
    let mut docs: Vec<String> = ["README.md", "BENCHMARKS.md", "VALIDATION.md"].map(String::from).into();
    let mut more: Vec<String> = fs::read_dir(repo("docs"))
        .expect("docs/")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    more.sort();
    docs.extend(more);
    docs
}

/// Commands too slow for the default `cargo test` (issue 21 item 6): their
/// blocks and quotes are checked by `.ci/run` (`-- --ignored`).
fn is_heavy(args: &[&str]) -> bool {
    matches!(args.first(), Some(&("payload" | "tune" | "optimize" | "sweep")))
}

/// Run every `$ ascent` block of every document whose command is heavy (or not).
fn check_blocks(heavy: bool) -> usize {
    let mut wrong = Vec::new();
    let mut count = 0;
    for doc in documents() {
        for (n, block) in command_blocks(&doc) {
            let args: Vec<&str> = block[0].split_whitespace().skip(2).collect();
            if is_heavy(&args) != heavy {
                continue;
            }
            count += 1;
            let output = run(&args);
            for line in lines_not_in_order(&block, &output) {
                wrong.push(format!("{doc}:{n} `{}`: not printed (in this order): {line:?}", block[0]));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    count
}

#[test]
fn output_blocks_are_what_the_binary_prints() {
    let count = check_blocks(false);
    assert!(count >= 6, "only {count} cheap `$ ascent` text blocks in the documents");
}

#[test]
#[ignore = "heavy: run by .ci/run"]
fn heavy_output_blocks_are_what_the_binary_prints() {
    let count = check_blocks(true);
    assert!(count >= 3, "only {count} heavy `$ ascent` text blocks in the documents");
}

#[test]
fn a_changed_line_or_order_is_caught() {
    let out = "a 1.0\nb 2.0\nc 3.0\n";
    let block = |lines: &[&str]| lines.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(lines_not_in_order(&block(&["$ ascent", "a 1.0", "...", "c 3.0"]), out).is_empty());
    assert_eq!(lines_not_in_order(&block(&["$ ascent", "a 1.1"]), out), ["a 1.1"]);
    assert_eq!(lines_not_in_order(&block(&["$ ascent", "c 3.0", "a 1.0"]), out), ["a 1.0"]);
    let est = "x: 9 flights, estimated 5 days of CPU time (1.2 ms a flight)";
    assert!(lines_not_in_order(
        &block(&["$ ascent", est]),
        "x: 9 flights, estimated 7 years of CPU time (0.3 s a flight)"
    )
    .is_empty());
    assert!(!lines_not_in_order(
        &block(&["$ ascent", est]),
        "x: 8 flights, estimated 5 days of CPU time (1.2 ms a flight)"
    )
    .is_empty());
    assert_eq!(grouped(3722.94, 1), "3,722.9");
    assert_eq!(grouped(-635.3, 1), "−635.3");
    assert_eq!(grouped(148012.3, 0), "148,012");
    assert_eq!(after("gravity loss   596.6\n", "gravity loss"), 596.6);
}

/// The slim Z-MAP of the README (`diameter_m = 1.25`), written into `dir`.
fn slim_zmap(dir: &tempfile::TempDir) -> String {
    let slim = dir.path().join("slim.toml");
    let zmap = read("vehicles/zmap.toml");
    let line = zmap.lines().find(|l| l.starts_with("diameter_m")).expect("zmap.toml has diameter_m");
    fs::write(&slim, zmap.replacen(line, "diameter_m = 1.25", 1)).unwrap();
    slim.to_str().unwrap().to_string()
}

/// (loaded, left) of the stage row starting `stage` of a text summary.
fn stage_left(out: &str, stage: &str) -> (f64, f64) {
    let row = out.lines().find(|l| l.trim_start().starts_with(stage)).expect("stage row");
    let cells: Vec<&str> = row.split_whitespace().collect();
    (cells[2].parse::<f64>().unwrap(), cells[3].parse::<f64>().unwrap())
}

fn f(x: f64, d: usize) -> String {
    format!("{x:.d$}")
}

/// The README's prose around `simulate` and `budget` (cheap).
#[test]
fn readme_tour_prose_quotes_the_binary() {
    let sim = run(&["simulate"]);
    let drag = run(&["simulate", "--drag"]);
    let quotes = vec![
        // The tour.
        format!(
            "solver line counts the work ({} right-hand-side evaluations with `--drag`)",
            after(&drag, "rtol 1e-9:")
        ),
        // Budget before flight.
        format!(
            "`ascent simulate` spends {} m/s of ideal Δv on the same target, {} m/s of it to gravity",
            f(after(&sim, "ideal dv (integral of T/m)"), 0),
            f(after(&sim, "gravity loss"), 0)
        ),
        // Speed.
        format!(
            "The default flight takes {} right-hand-side evaluations at rtol 1e-9 ({} accepted and {} rejected steps",
            after(&sim, "rtol 1e-9:"),
            after(&sim, "evaluations,"),
            after(&sim, "accepted and")
        ),
        format!("{} with `--drag`", after(&drag, "rtol 1e-9:")),
    ];
    assert_quoted("README.md", &quotes);
}

/// The figures in the comments of the README's command lists.
#[test]
fn readme_command_comments_quote_the_binary() {
    let seed = run(&["simulate"]);
    let closed = run(&["simulate", "--upper", "closed-loop"]);
    let dry = run(&["simulate", "--upper", "closed-loop", "--target-apoapsis", "250km", "--target-periapsis", "80km"]);
    let kerbin = run(&["budget", "--body", "kerbin", "--target-altitude", "80km"]);
    let quotes = vec![
        format!(
            "# {} x {} km instead of the seed's {} x {} km",
            f(after(&closed, "final orbit: apoapsis"), 2),
            f(after(&closed, "km, periapsis"), 2),
            f(after(&seed, "final orbit: apoapsis"), 0),
            f(after(&seed, "km, periapsis"), 0)
        ),
        format!("# runs dry: short by about {} m/s", f(after(&dry, "short by about"), 0)),
        format!("# rotation saves {} m/s", f(-after(&kerbin, "(S2-4.20)"), 0)),
    ];
    assert_quoted("README.md", &quotes);
}

/// The README's prose around `tune` (heavy).
#[test]
#[ignore = "heavy: run by .ci/run"]
fn readme_tune_prose_quotes_the_binary() {
    let sim = run(&["simulate"]);
    let budget = run(&["budget"]);
    let tune = run(&["tune"]);
    let gt = run(&["tune", "--guidance", "gravity-turn"]);
    let dir = tempfile::tempdir().unwrap();
    let slim_tune = run(&["tune", &slim_zmap(&dir), "--body", "kerbin", "--drag"]);
    let fat = run(&["tune", "--body", "kerbin", "--drag"]);
    let (upper_loaded, upper_left) = stage_left(&sim, "3 upper");
    let (_, kick_left) = stage_left(&sim, "4 kick");
    let (slim_loaded, slim_left) = stage_left(&slim_tune, "3 upper");
    assert_eq!(upper_loaded, slim_loaded);
    let quotes = vec![
        format!(
            "The seed's τ = 170 s reaches {} × 80 km with {} kg left; the tuned τ = {} s spends {} m/s of ideal Δv \
             (gravity loss {}, steering {}) against the seed flight's {} ({}, {}) and `ascent budget`'s V_ch = {} m/s.",
            f(after(&sim, "final orbit: apoapsis"), 0),
            f(upper_left + kick_left, 1),
            f(after(&tune, "tau_s"), 1),
            f(after(&tune, "ideal dv (integral of T/m)"), 1),
            f(after(&tune, "gravity loss"), 1),
            f(after(&tune, "steering loss"), 1),
            f(after(&sim, "ideal dv (integral of T/m)"), 1),
            f(after(&sim, "gravity loss"), 1),
            f(after(&sim, "steering loss"), 1),
            f(after(&budget, "required V_ch"), 1),
        ),
        format!(
            "τ = {} s and spends {} m/s of ideal Δv (gravity {}, drag {}, steering {})",
            f(after(&slim_tune, "tau_s"), 1),
            f(after(&slim_tune, "ideal dv (integral of T/m)"), 1),
            f(after(&slim_tune, "gravity loss"), 1),
            f(after(&slim_tune, "drag loss"), 1),
            f(after(&slim_tune, "steering loss"), 1),
        ),
        format!("the upper stage's cut at the {} kg it burns", f(slim_loaded - slim_left, 1)),
        format!(
            "the search runs to its upper bound, τ = {} s, and says it is short by about {} m/s ({} kg of payload)",
            f(after(&fat, "tau_s"), 0),
            f(after(&fat, "short by"), 0),
            f(after(&fat, "(about"), 0)
        ),
        format!(
            "`ascent tune` flies {} flights, with `--guidance gravity-turn` {}",
            after(&tune, "atmospheric phase:"),
            after(&gt, "atmospheric phase:")
        ),
    ];
    assert_quoted("README.md", &quotes);
}

/// The README's payload section: its prose and the Z-MAP rows of its table.
#[test]
#[ignore = "heavy: run by .ci/run"]
fn readme_payload_figures_quote_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let slim = slim_zmap(&dir);
    let seed = json(&["payload", "--json"]);
    let kd = json(&["payload", "--body", "kerbin", "--drag", "--json"]);
    let kd10 = json(&["payload", "--body", "kerbin", "--drag", "--tolerance", "10km", "--json"]);
    let sl = json(&["payload", &slim, "--body", "kerbin", "--drag", "--json"]);
    let text = run(&["payload"]);
    let n = |v: &Value, p: &str| v.pointer(p).and_then(Value::as_f64).unwrap_or_else(|| panic!("no number at {p}"));
    let row = |v: &Value| {
        (
            grouped(n(v, "/payload_kg"), 1),
            n(v, "/tunes"),
            n(v, "/flights_flown"),
            grouped(n(v, "/estimate/payload_kg"), 1),
            grouped(n(v, "/estimate/difference_pct"), 1),
        )
    };
    let (p, t, fl, b, d) = row(&seed);
    let mut quotes = vec![
        format!("| {p} kg ({t} optimisations, {fl} flights,"),
        format!("| {b} kg | {d} % |"),
        format!(
            "the budget is {:.0} m/s too optimistic at the flown payload",
            n(&seed, "/estimate/margin_m_s") - n(&seed, "/margin/dv_to_spare_m_s")
        ),
        format!("whose long burn costs the flight {:.1} m/s of gravity loss", n(&seed, "/delta_v/gravity_loss_m_s")),
        format!("(η_b = {:.3})", after(&text, "η_b =")),
        format!(
            "its Q_a (S2-4.27, {:.0} m/s for the 5.14 m Z-MAP) is far below the flight's {} m/s of drag and {} m/s of steering",
            n(&kd, "/estimate/drag_loss_m_s"),
            grouped(n(&kd, "/delta_v/drag_loss_m_s"), 1),
            grouped(n(&kd, "/delta_v/steering_loss_m_s"), 1)
        ),
    ];
    let (p, t, fl, b, d) = row(&kd);
    quotes.push(format!(
        "| {p} kg, {:.1} kg of propellant left ({t} optimisations, {fl} flights,",
        n(&kd, "/margin/propellant_left_kg")
    ));
    quotes.push(format!("{} kg with `--tolerance 10km` | {b} kg | {d} % |", grouped(n(&kd10, "/payload_kg"), 1)));
    let (p, t, fl, b, d) = row(&sl);
    quotes.push(format!("| {p} kg ({t} optimisations, {fl} flights,"));
    quotes.push(format!("| {b} kg | {d} % |"));
    // The Speed section's end-to-end line.
    quotes.push(format!("`ascent payload` flies {} flights on the Z-MAP", n(&seed, "/flights_flown")));
    assert_quoted("README.md", &quotes);
}

/// The timings the README keeps are stated with what measured them.
#[test]
fn readme_timings_name_their_machine_and_command() {
    let readme = squash(&read("README.md"));
    let speed = &readme[readme.find("## Speed").expect("a Speed section")..];
    for needed in ["BENCHMARKS.md", "/usr/bin/time"] {
        assert!(speed.contains(needed), "README's Speed section does not name {needed}");
    }
    let table = &readme[readme.find("**Which to trust for what.**").expect("the payload table")..];
    let intro = &table[..table.find("| case |").expect("the table")];
    for needed in ["release binary", "/usr/bin/time", "AMD EPYC", "2026-"] {
        assert!(intro.contains(needed), "the payload table's wall times are not stated with {needed:?}: {intro}");
    }
}

fn n0(v: &Value, p: &str) -> f64 {
    v.pointer(p).and_then(Value::as_f64).unwrap_or_else(|| panic!("no number at {p} in {v:.200}"))
}
