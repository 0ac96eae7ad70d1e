//! `ascent sweep`: fly a grid of variants of the vehicle (`--vary
//! FIELD=START:STOP:N`, cartesian, the last `--vary` fastest) and stream one
//! CSV row per flight; with `--format text|json`, a summary of the
//! campaign instead, the rows going to `-o` only.

use crate::campaign::{dry_run, fly, plot};
use crate::export::campaign::{CampaignSummary, SweepSummary};
use crate::export::report::{self, SweepReport};
use crate::fly::print_summary;
use crate::resolve::Sweep;
use anyhow::{Context, Result};
use ascent_core::batch::Variants;

/// Run `ascent sweep`.
pub fn run(r: &Sweep) -> Result<()> {
    let c = &r.campaign;
    if c.work.dry_run {
        return dry_run(c, plot::Campaign::Sweep);
    }
    let plan = &c.setup.plan;
    // With a summary, the rows go to -o only (none without it) and the
    // summary to stdout, or to stderr when -o - or --plot - takes stdout.
    let mut summary = CampaignSummary::default();
    let range = fly(c, plot::Campaign::Sweep, &mut |row| summary.observe(row)).context("sweep failed")?;
    let Some(style) = plan.summary else { return Ok(()) };
    let names: Vec<String> = c.variants.fields().iter().map(|f| f.to_string()).collect();
    let axes = SweepReport::axes(&names, &r.axes);
    let rows = plan.output.as_ref().map(|p| p.display().to_string());
    let sweep = SweepSummary {
        source: &c.setup.loaded.source,
        axes: &axes,
        grid_flights: c.variants.len(),
        range,
        shard: c.shard.map(|s| format!("{}/{}", s.k, s.n)),
        rows: rows.as_deref(),
    };
    let text = report::render(&SweepReport { summary: &summary, sweep }, style)?;
    print_summary(&text, plan)
}
