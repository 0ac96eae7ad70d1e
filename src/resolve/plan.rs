//! The output plan: `--json` and `--format` resolved in one place, with
//! `-o`, `--plot` and `--summary-json`: the format, how the summary is
//! written, and which output takes stdout.

use crate::args::{Command, FormatArg, MissionArgs};
use crate::export::report::Style;
use crate::message::{bad_flag, echo};
use anyhow::Result;
use std::path::{Path, PathBuf};

/// Where a command's result goes and in which form, from `--json`,
/// `--format`, `-o`, `--plot` (and `--summary-json`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    /// The format asked for, or the command's default.
    pub format: FormatArg,
    /// How the summary is written; `None`: the command writes no summary
    /// (a sweep whose result is its CSV).
    pub summary: Option<Style>,
    /// The main output: `-o`, or stdout (`-`) where the format or the
    /// command puts the rows there without `-o`.
    pub output: Option<PathBuf>,
    /// `--plot`.
    pub plot: Option<PathBuf>,
    /// `montecarlo --summary-json`.
    pub summary_json: Option<PathBuf>,
    /// `simulate --kml`.
    pub kml: Option<PathBuf>,
    /// `simulate --geojson`.
    pub geojson: Option<PathBuf>,
    /// `simulate --iip-drag`: the summary's end point gets its impact point with drag.
    pub iip_drag: bool,
}

impl Plan {
    /// How the summary is written (text for a command without one, which
    /// does not ask).
    pub fn style(&self) -> Style {
        self.summary.unwrap_or(Style::Text)
    }

    /// Whether another output takes stdout: then the summary goes to stderr.
    pub fn stdout_taken(&self) -> bool {
        [&self.output, &self.plot, &self.summary_json, &self.kml, &self.geojson]
            .into_iter()
            .any(|p| p.as_ref().is_some_and(|p| is_dash(p)))
    }
}

fn is_dash(p: &Path) -> bool {
    p.as_os_str() == "-"
}

/// What a command's format may be: the command's name, its default (CSV:
/// the rows are the result, `sweep`), and whether it has rows to write as
/// CSV at all.
pub(super) struct Formats {
    command: &'static str,
    default: FormatArg,
    csv: bool,
}

pub(super) const SIMULATE: Formats = Formats { command: "simulate", default: FormatArg::Text, csv: true };
pub(super) const BUDGET: Formats = Formats { command: "budget", default: FormatArg::Text, csv: false };
pub(super) const TUNE: Formats = Formats { command: "tune", default: FormatArg::Text, csv: false };
pub(super) const PAYLOAD: Formats = Formats { command: "payload", default: FormatArg::Text, csv: false };
pub(super) const OPTIMIZE: Formats = Formats { command: "optimize", default: FormatArg::Text, csv: false };
pub(super) const SWEEP: Formats = Formats { command: "sweep", default: FormatArg::Csv, csv: true };
pub(super) const MONTECARLO: Formats = Formats { command: "montecarlo", default: FormatArg::Text, csv: true };

fn format_name(f: FormatArg) -> &'static str {
    match f {
        FormatArg::Text => "text",
        FormatArg::Json => "json",
        FormatArg::Csv => "csv",
    }
}

/// Whether errors are written as JSON: `--json` or `--format json`.
pub fn json_errors(command: &Command) -> bool {
    let m = match command {
        Command::Simulate(a) => &a.flight.mission,
        Command::Budget(a) => &a.mission,
        Command::Sweep(a) => &a.campaign.mission,
        Command::Montecarlo(a) => &a.campaign.mission,
        Command::Tune(a) => &a.flight.mission,
        Command::Payload(a) => &a.flight.mission,
        Command::Optimize(a) => &a.flight.mission,
        Command::Completions { .. } | Command::Man { .. } => return false,
    };
    m.json || m.format == Some(FormatArg::Json)
}

/// The output plan: `--json` and `--format` in one place. `--json` is
/// `--format json`; another `--format` beside it is refused. A format the
/// command has no writer for is refused. CSV puts the rows on stdout, so it
/// takes no `-o FILE` (save in a sweep, whose result the CSV is).
pub(super) fn plan(
    m: &MissionArgs,
    formats: &Formats,
    output: Option<&PathBuf>,
    plot: Option<&PathBuf>,
    summary_json: Option<&PathBuf>,
) -> Result<Plan> {
    let format = match (m.json, m.format) {
        (true, Some(f)) if f != FormatArg::Json => {
            let f = format_name(f);
            return bad_flag(
                "--format",
                f,
                format!("--format {f} conflicts with --json (which is --format json): give one of them"),
            );
        }
        (true, _) => FormatArg::Json,
        (false, Some(f)) => f,
        (false, None) => formats.default,
    };
    let command = formats.command;
    if format == FormatArg::Csv && !formats.csv {
        return bad_flag(
            "--format",
            "csv",
            format!("--format csv: {command} has no rows to write as CSV; use --format text or --format json"),
        );
    }
    let rows_are_result = formats.default == FormatArg::Csv;
    let mut output_implied = false;
    let output = match (format, output) {
        (FormatArg::Csv, Some(p)) if !rows_are_result && !is_dash(p) => {
            let shown = p.display().to_string();
            return bad_flag(
                "--output",
                &shown,
                format!(
                    "--format csv writes the rows to stdout, and -o {} would take them: leave out one of them",
                    echo(&shown)
                ),
            );
        }
        (FormatArg::Csv, None) => {
            output_implied = true;
            Some(PathBuf::from("-"))
        }
        (_, p) => p.cloned(),
    };
    if let Some(p) = plot {
        if output_implied && is_dash(p) {
            let why = if rows_are_result {
                format!("{command} writes it there without -o")
            } else {
                "--format csv writes it there".to_string()
            };
            return bad_flag("--plot", "-", format!("--plot -: the CSV already goes to stdout ({why})"));
        }
    }
    let summary = match format {
        FormatArg::Json => Some(Style::Json),
        FormatArg::Text => Some(Style::Text),
        // The rows are the result; beside them a command with a summary
        // writes its text (on stderr, stdout carrying the rows).
        FormatArg::Csv => (!rows_are_result).then_some(Style::Text),
    };
    Ok(Plan {
        format,
        summary,
        output,
        plot: plot.cloned(),
        summary_json: summary_json.cloned(),
        kml: None,
        geojson: None,
        iip_drag: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        mission: MissionArgs,
    }

    /// The plan of `args` for a command of `formats`, with `-o` `output`.
    fn plan_of(formats: &Formats, args: &[&str], output: Option<&str>) -> Result<Plan> {
        let m = Cli::try_parse_from([&["ascent"][..], args].concat()).unwrap().mission;
        plan(&m, formats, output.map(PathBuf::from).as_ref(), None, None)
    }

    fn refusal(r: Result<Plan>) -> String {
        let e = r.expect_err("refused");
        let b = e.downcast_ref::<crate::message::BadInput>().expect("exit 2");
        assert_eq!(b.field.as_deref(), Some("--format"));
        b.message.clone()
    }

    #[test]
    fn json_is_format_json_and_the_default_is_the_commands() {
        for f in [&SIMULATE, &BUDGET, &TUNE, &PAYLOAD, &SWEEP, &MONTECARLO] {
            let json = plan_of(f, &["--json"], None).unwrap();
            assert_eq!(json, plan_of(f, &["--format", "json"], None).unwrap(), "{}", f.command);
            assert_eq!(json, plan_of(f, &["--json", "--format=json"], None).unwrap(), "{}", f.command);
            assert_eq!(json.summary, Some(Style::Json));
            assert_eq!(plan_of(f, &[], None).unwrap().format, f.default, "{}", f.command);
        }
        // A sweep's default: the rows on stdout, no summary.
        let sweep = plan_of(&SWEEP, &[], None).unwrap();
        assert_eq!((sweep.summary, sweep.output.as_deref()), (None, Some(Path::new("-"))));
        // With a summary its rows go to -o only.
        assert_eq!(plan_of(&SWEEP, &["--format", "text"], None).unwrap().output, None);
    }

    #[test]
    fn conflicts_and_formats_without_a_writer_are_refused() {
        let m = refusal(plan_of(&SIMULATE, &["--json", "--format", "text"], None));
        assert!(m.contains("--format text conflicts with --json"), "{m}");
        for f in [&BUDGET, &TUNE, &PAYLOAD] {
            let m = refusal(plan_of(f, &["--format", "csv"], None));
            assert!(m.starts_with(&format!("--format csv: {} has no rows", f.command)), "{m}");
        }
        let e = plan_of(&MONTECARLO, &["--format", "csv"], Some("rows.csv")).expect_err("two places for the rows");
        assert!(e.to_string().contains("--format csv writes the rows to stdout"), "{e}");
        // `-o -` beside it says the same thing twice; a sweep's -o FILE is its CSV's place.
        assert!(plan_of(&MONTECARLO, &["--format", "csv"], Some("-")).is_ok());
        assert_eq!(plan_of(&SWEEP, &["--format", "csv"], Some("r.csv")).unwrap().output, Some("r.csv".into()));
    }

    #[test]
    fn csv_beside_a_summary_sends_the_summary_to_stderr() {
        let p = plan_of(&MONTECARLO, &["--format", "csv"], None).unwrap();
        assert_eq!((p.summary, p.stdout_taken()), (Some(Style::Text), true));
        let p = plan_of(&SIMULATE, &[], None).unwrap();
        assert_eq!((p.summary, p.stdout_taken()), (Some(Style::Text), false));
    }
}
