//! `ascent montecarlo`: N flights of the vehicle with dispersed inputs
//! (a TOML dispersions file), each flight's draw depending only on the seed
//! and its index; the per-flight CSV and a summary (success rate, mean,
//! standard deviation and percentiles of the final orbit and propellant
//! margin, outcome counts) in flat memory.

use crate::campaign::{claim_outputs, dry_run, fly, plot};
use crate::export::campaign::CampaignSummary;
use crate::export::report::{self, MonteCarloReport, Style};
use crate::fly::print_summary;
use crate::output;
use crate::resolve::Dispersed;
use anyhow::{Context, Result};
use std::io::Write;

/// Run `ascent montecarlo`.
pub fn run(r: &Dispersed) -> Result<()> {
    let c = &r.campaign;
    let plan = &c.setup.plan;
    // Every output claimed (checked against the inputs and each other)
    // before any is created; the JSON summary's opened before any flight.
    claim_outputs(plan)?;
    if c.work.dry_run {
        return dry_run(c, plot::Campaign::MonteCarlo);
    }
    let json_out = match &plan.summary_json {
        Some(p) => Some(output::create_for(p, output::SUMMARY_JSON)?),
        None => None,
    };
    let mut summary = CampaignSummary::default();
    let range = fly(c, plot::Campaign::MonteCarlo, &mut |row| summary.observe(row)).context("Monte Carlo failed")?;
    let r = MonteCarloReport { summary: &summary, source: &c.setup.loaded.source, seed: r.seed, range };
    if let Some(mut out) = json_out {
        let shown = out.path().display().to_string();
        let text = report::render(&r, Style::Json)?;
        out.write_all(text.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
        out.commit()?;
    }
    // On stdout, or on stderr when -o -, --plot - or --summary-json -
    // (or --format csv) takes stdout.
    print_summary(&report::render(&r, plan.style())?, plan)
}
