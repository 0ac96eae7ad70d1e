//! `ascent montecarlo`: N flights of the vehicle with dispersed inputs
//! (a TOML dispersions file), each flight's draw depending only on the seed
//! and its index; the per-flight CSV and a summary (success rate, mean,
//! standard deviation and percentiles of the final orbit and propellant
//! margin, outcome counts) in flat memory.

use crate::cli::{bad_flag, BadInput};
use crate::export::campaign::CampaignSummary;
use crate::output;
use crate::sweep::{dry_run, fly, plot, CampaignArgs};
use anyhow::{Context, Result};
use ascent_core::studies::batch::{load_dispersions, MonteCarlo, MAX_FLIGHTS};
use clap::Args;
use std::io::{Read, Write};
use std::path::PathBuf;

/// The most a dispersions file may hold, bytes.
pub const MAX_DISPERSIONS_BYTES: u64 = 1024 * 1024;

fn parse_count(s: &str) -> Result<u64, String> {
    match s.parse::<u64>() {
        Ok(n) if n <= MAX_FLIGHTS => Ok(n),
        _ => Err(format!("{s}: must be a whole number from 0 to {MAX_FLIGHTS}")),
    }
}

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

fn bad_file<T>(file: &str, message: String) -> Result<T> {
    Err(BadInput { message, file: Some(file.to_string()), ..BadInput::default() }.into())
}

/// The dispersions file's text: a regular file of at most [`MAX_DISPERSIONS_BYTES`].
fn read(path: &std::path::Path) -> Result<String> {
    let shown = path.display().to_string();
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) => return bad_file(&shown, format!("{shown}: cannot read: {e}")),
    };
    if !meta.is_file() {
        return bad_file(&shown, format!("{shown}: not a regular file"));
    }
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) => return bad_file(&shown, format!("{shown}: cannot read: {e}")),
    };
    let mut bytes = Vec::new();
    if let Err(e) = f.take(MAX_DISPERSIONS_BYTES + 1).read_to_end(&mut bytes) {
        return bad_file(&shown, format!("{shown}: cannot read: {e}"));
    }
    if bytes.len() as u64 > MAX_DISPERSIONS_BYTES {
        return bad_file(&shown, format!("{shown}: larger than 1 MiB, the most a dispersions file may hold"));
    }
    match String::from_utf8(bytes) {
        Ok(t) => Ok(t),
        Err(_) => bad_file(&shown, format!("{shown}: not UTF-8 text")),
    }
}

/// Run `ascent montecarlo`.
pub fn run(args: &MonteCarloArgs) -> Result<()> {
    let c = &args.campaign;
    let loaded = c.mission.load()?;
    let mission = c.mission.mission(&loaded)?;
    let shown = args.dispersions.display().to_string();
    let text = read(&args.dispersions)?;
    let dispersions = load_dispersions(&text, &loaded.file.vehicle, &mission).map_err(|e| BadInput {
        message: format!("{shown}: {e}"),
        file: Some(shown.clone()),
        line: e.line,
        column: e.column,
        field: e.field.clone(),
        value: e.value.clone(),
    })?;
    let mc = MonteCarlo::new(dispersions, args.seed, args.flights)
        .map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?;
    if c.work.dry_run {
        return dry_run(c, &loaded, &mission, &mc, plot::Campaign::MonteCarlo);
    }
    if let (Some(j), Some(p)) = (&args.summary_json, &c.plot) {
        if (j.as_os_str() == "-" && p.as_os_str() == "-") || output::same_file(j, p) {
            let shown = p.display().to_string();
            return bad_flag(
                "--plot",
                &shown,
                format!("--plot {shown}: is also the JSON summary's output (--summary-json)"),
            );
        }
    }
    // The JSON summary's output is opened before any flight, as the CSV's.
    let json_out = match &args.summary_json {
        Some(p) => Some(output::create(p, c.mission.vehicle.as_deref())?),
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
