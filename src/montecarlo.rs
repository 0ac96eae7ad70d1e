//! `ascent montecarlo`: N flights of the vehicle with dispersed inputs
//! (a TOML dispersions file), each flight's draw depending only on the seed
//! and its index; the per-flight CSV and a summary (success rate, mean,
//! standard deviation and percentiles of the final orbit and propellant
//! margin, outcome counts) in flat memory.

use crate::cli::BadInput;
use crate::export::campaign::CampaignSummary;
use crate::output;
use crate::sweep::{dry_run, fly, plot, CampaignArgs};
use anyhow::{Context, Result};
use ascent_core::studies::batch::{load_dispersions, MonteCarlo, MAX_FLIGHTS};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// The most a dispersions file may hold, bytes.
pub const MAX_DISPERSIONS_BYTES: u64 = 1024 * 1024;

fn parse_count(s: &str) -> Result<u64, String> {
    match s.parse::<u64>() {
        Ok(n) if n <= MAX_FLIGHTS => Ok(n),
        _ => Err(format!("{}: must be a whole number from 0 to {MAX_FLIGHTS}", crate::cli::echo(s))),
    }
}

/// `montecarlo --json`, as its `--help` says it.
pub const JSON_HELP: &str = "Print the summary as JSON on stdout (the document --summary-json \
    writes) instead of the text; the per-flight CSV goes to -o. Errors too come as one JSON object on stdout.";

/// Options of `ascent montecarlo`.
#[derive(Debug, Clone, Args)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    pub campaign: CampaignArgs,

    /// The dispersions file (TOML, [[dispersion]] tables; see README, "Monte Carlo").
    #[arg(long, value_name = "FILE")]
    pub dispersions: PathBuf,

    /// Number of flights (of the whole campaign; a shard flies its slice).
    #[arg(short = 'n', long = "flights", value_parser = parse_count, value_name = "N")]
    pub flights: u64,

    /// Seed of the counter-based random stream.
    #[arg(long, value_name = "S")]
    pub seed: u64,

    /// Also write the summary as JSON here.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
}

/// The dispersions file, read as the vehicle file is (`-`: standard input).
const DISPERSIONS_FILE: crate::cli::InputKind =
    crate::cli::InputKind { what: "dispersions file", flag: Some("--dispersions"), max_bytes: MAX_DISPERSIONS_BYTES };

/// Run `ascent montecarlo`.
pub fn run(args: &MonteCarloArgs) -> Result<()> {
    let c = &args.campaign;
    crate::cli::one_stdin(&[("VEHICLE", c.mission.vehicle.as_deref()), ("--dispersions", Some(&args.dispersions))])?;
    let loaded = c.mission.load()?;
    let mission = c.mission.mission(&loaded)?;
    let (text, shown) = crate::cli::read_input(&args.dispersions, &DISPERSIONS_FILE)?;
    // The loader's message may repeat a long value whole: cut here.
    let dispersions = load_dispersions(&text, &loaded.file.vehicle, &mission).map_err(|e| BadInput {
        message: match &e.value {
            Some(v) => crate::cli::cut_in(&format!("{shown}: {e}"), v),
            None => format!("{shown}: {e}"),
        },
        file: Some(shown.clone()),
        line: e.line,
        column: e.column,
        field: e.field.clone(),
        value: e.value.as_deref().map(crate::cli::echo),
    })?;
    let mc = MonteCarlo::new(dispersions, args.seed, args.flights)
        .map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?;
    // Every output claimed (checked against the inputs and each other)
    // before any is created; the JSON summary's opened before any flight.
    crate::sweep::claim_outputs(c, false)?;
    if c.work.dry_run {
        return dry_run(c, &loaded, &mission, &mc, plot::Campaign::MonteCarlo);
    }
    let json_out = match &args.summary_json {
        Some(p) => Some(output::create_for(p, output::SUMMARY_JSON)?),
        None => None,
    };
    let mut summary = CampaignSummary::default();
    let range = fly(c, &loaded, &mission, &mc, false, plot::Campaign::MonteCarlo, &mut |row| summary.observe(row))
        .context("Monte Carlo failed")?;
    if let Some(mut out) = json_out {
        let shown = out.path().display().to_string();
        let text = summary.json(&loaded.source, args.seed, range.clone())?;
        out.write_all(text.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
        out.commit()?;
    }
    if c.mission.json {
        // The document --summary-json writes, on stdout, or on stderr when
        // -o -, --plot - or --summary-json - takes stdout.
        let text = summary.json(&loaded.source, args.seed, range)?;
        if crate::sweep::stdout_taken(c, &[("--summary-json", args.summary_json.as_deref())]) {
            output::write_stderr(text.as_bytes());
            return Ok(());
        }
        return output::write_stdout(text.as_bytes());
    }
    let text = summary.text(&loaded.source, args.seed, range);
    // The summary goes to stderr when stdout carries the CSV or the page.
    let to_stdout = |p: &Option<PathBuf>| p.as_ref().is_some_and(|p| p.as_os_str() == "-");
    if to_stdout(&c.output) || to_stdout(&c.plot) || to_stdout(&args.summary_json) {
        output::write_stderr(text.as_bytes());
        Ok(())
    } else {
        output::write_stdout(text.as_bytes())
    }
}
