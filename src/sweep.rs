//! `ascent sweep`: fly a grid of variants of the vehicle (`--vary
//! FIELD=START:STOP:N`, cartesian, the last `--vary` fastest) and stream one
//! CSV row per flight; and what `sweep` and `montecarlo` share: the campaign
//! flags (`-o`, `--shard`, `--threads`, tolerances) and the run loop.

use crate::cli::{bad_flag, echo, BadInput, Loaded, MissionArgs};
use crate::export::campaign::{CampaignSummary, CampaignWriter, JsonAxis, Progress, SweepSummary, WorkEstimate};
use crate::output;
use crate::units;
use anyhow::{Context, Result};
use ascent_core::mission::{Mission, Options};
use ascent_core::studies::batch::{self, Axis, CampaignRow, FieldPath, Grid, Variants};
use clap::Args;
use std::cell::Cell;
use std::ops::{ControlFlow, Range};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `--dry-run` and `--quiet`: the work estimate of `sweep`, `montecarlo`,
/// `tune` and `payload`.
#[derive(Debug, Clone, Copy, Args)]
pub struct WorkArgs {
    /// Only estimate the work: fly the first flights, print the flight count
    /// and the estimated CPU and wall time on stderr, and exit 0 without
    /// writing any output.
    #[arg(long)]
    pub dry_run: bool,

    /// Do not print the work estimate that precedes a run estimated to take
    /// more than a minute (--dry-run prints it regardless).
    #[arg(long)]
    pub quiet: bool,
}

impl WorkArgs {
    /// Print `estimate` on stderr: always under --dry-run, else when the run
    /// is estimated to take more than [`WorkEstimate::NOTICE_S`] and not --quiet.
    pub fn report(&self, estimate: &WorkEstimate) {
        if self.dry_run || (!self.quiet && estimate.worth_a_notice()) {
            output::write_stderr(estimate.text().as_bytes());
        }
    }
}

/// Flights timed (one thread) before a campaign, for its estimate.
pub const PROBE_FLIGHTS: u64 = 64;

/// Wall time after which the timing stops early (slow flights), s.
pub const PROBE_TIME: Duration = Duration::from_millis(500);

/// The threads that actually run at once: `threads`, at most the machine's cores.
pub fn effective_threads(threads: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    threads.clamp(1, cores.max(1))
}

/// A shard: the K-th (0-based) of N slices of the flights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub k: u64,
    /// Number of shards.
    pub n: u64,
}

/// `K/N` with 0 ≤ K < N.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s.split_once('/').ok_or("expected K/N, e.g. 0/4 (K from 0 to N-1)")?;
    let k: u64 = k.trim().parse().map_err(|_| format!("K = {}: not a whole number", echo(k)))?;
    let n: u64 = n.trim().parse().map_err(|_| format!("N = {}: not a whole number", echo(n)))?;
    if n == 0 || k >= n {
        return Err(format!("{k}/{n}: K must be from 0 to N-1 (0-based, as Slurm's and Kubernetes' indices)"));
    }
    Ok(Shard { k, n })
}

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=256).contains(&n) => Ok(n),
        _ => Err(format!("{}: must be a whole number from 1 to 256", echo(s))),
    }
}

/// The flags `sweep` and `montecarlo` share.
#[derive(Debug, Clone, Args)]
pub struct CampaignArgs {
    #[command(flatten)]
    pub mission: MissionArgs,

    /// Write the per-flight CSV here ('-' for stdout).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Fly only the K-th of N contiguous slices of the flights (0-based K).
    /// The shards' CSVs, concatenated in shard order, are the unsharded CSV
    /// (the header is written by shard 0 only).
    #[arg(long, value_parser = parse_shard, value_name = "K/N")]
    pub shard: Option<Shard>,

    /// Worker threads (default: the machine's cores). The output does not depend on it.
    #[arg(long, value_parser = parse_threads, value_name = "N")]
    pub threads: Option<usize>,

    /// Relative tolerance of the integrator.
    #[arg(long, value_parser = units::parse_positive, default_value = "1e-9", allow_hyphen_values = true)]
    pub rtol: f64,

    /// Give up on a flight after this much flight time, e.g. 2h.
    #[arg(long, value_parser = units::parse_duration_or_seconds, default_value = "86400s", value_name = "TIME", allow_hyphen_values = true)]
    pub max_time: f64,

    /// Also draw the campaign page here (SVG, '-' for stdout): final orbits by
    /// outcome, histograms of the propellant margin and inclination, and the
    /// margin against a sweep's one or two parameters. Drawn from the rows the
    /// CSV gets, in flat memory; a shard draws the flights it flew.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub work: WorkArgs,
}

impl CampaignArgs {
    /// The solver options (telemetry off).
    pub fn options(&self) -> Options {
        Options { rtol: self.rtol, max_time_s: self.max_time, sample_interval_s: None, ..Options::default() }
    }

    /// The flights this process flies, of `total`.
    pub fn range(&self, total: u64) -> Range<u64> {
        match self.shard {
            // `parse_shard` checked K < N.
            Some(s) => batch::shard(total, s.k, s.n).unwrap_or(0..0),
            None => 0..total,
        }
    }

    pub(crate) fn threads(&self) -> usize {
        self.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

/// Fly `variants`' flights of this shard, writing the CSV to `-o` (or to
/// stdout when `default_stdout`) and the page to `--plot`, and handing
/// every row to `observe`.
pub fn fly(
    args: &CampaignArgs,
    loaded: &Loaded,
    mission: &Mission,
    variants: &dyn Variants,
    default_stdout: bool,
    campaign: plot::Campaign,
    observe: &mut dyn FnMut(&CampaignRow<'_>),
) -> Result<Range<u64>> {
    let options = args.options();
    if let Err(e) = options.validate() {
        return Err(BadInput { message: format!("option {e}"), ..BadInput::default() }.into());
    }
    let range = args.range(variants.len());
    let path = claim_outputs(args, default_stdout)?;
    // Opened before any flight: a path that cannot be written is refused first.
    let out = match &path {
        Some(p) => Some(output::create_for(p, output::CSV)?),
        None => None,
    };
    let shown = path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
    let cannot_write = |e: std::io::Error| anyhow::Error::new(e).context(format!("cannot write {shown}"));
    // The plot's output too, refused like the CSV's.
    let mut page = match &args.plot {
        Some(p) => Some(plot::open(p, args, loaded, mission, variants, range.clone(), campaign)?),
        None => None,
    };
    let mut writer = out.map(CampaignWriter::new);
    if let Some(w) = writer.as_mut() {
        // The header goes with the first shard only (or the unsharded run).
        if args.shard.is_none_or(|s| s.k == 0) {
            let names: Vec<String> = variants.fields().iter().map(|f| f.to_string()).collect();
            w.write_header(&names).map_err(cannot_write)?;
        }
    }
    let mut progress = Progress::new(range.end - range.start);
    let mut write_error = None;
    let failed = Cell::new(false);
    let mut handle = |row: &CampaignRow<'_>| {
        observe(row);
        if let Some(p) = page.as_mut() {
            p.observe(row);
        }
        progress.tick();
        if let Some(w) = writer.as_mut() {
            if let Err(e) = w.write_row(row) {
                // A closed pipe or a full disk: no more flights.
                write_error = Some(e);
                failed.set(true);
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    };
    // The first flights are timed for the estimate, and handed on as any other.
    let mut result = probe(loaded, mission, &options, variants, range.clone(), &mut handle);
    if let Ok((timed, secs)) = result {
        let rest = range.start + timed..range.end;
        if !failed.get() && !rest.is_empty() {
            let estimate = WorkEstimate::campaign(
                command(campaign),
                range.end - range.start,
                timed,
                secs,
                effective_threads(args.threads()),
            );
            args.work.report(&estimate);
            result = batch::run(&loaded.file.vehicle, mission, &options, variants, rest, args.threads(), &mut handle)
                .map(|n| (timed + n, secs));
        }
    }
    progress.finish();
    if let Some(e) = write_error {
        return Err(cannot_write(e));
    }
    result.map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?;
    if let Some(w) = writer {
        w.finish().map_err(cannot_write)?.commit()?;
    }
    if let Some(p) = page {
        p.finish()?;
    }
    Ok(range)
}

/// Claim the CSV's output (`-o`, or stdout when `default_stdout`) and the
/// page's ([`output::claim`]) before any output is created: one that is an
/// input or the other is refused. The CSV's path is returned.
pub fn claim_outputs(args: &CampaignArgs, default_stdout: bool) -> Result<Option<PathBuf>> {
    let path = match (&args.output, default_stdout) {
        (Some(p), _) => Some(p.clone()),
        (None, true) => Some(PathBuf::from("-")),
        (None, false) => None,
    };
    if let Some(p) = &args.plot {
        if !cfg!(feature = "plot") {
            return bad_flag("--plot", p.display(), "--plot: this ascent was built without its `plot` feature");
        }
        if p.as_os_str() == "-" && args.output.is_none() && default_stdout {
            return bad_flag(
                "--plot",
                "-",
                "--plot -: the CSV already goes to stdout (sweep writes it there without -o)",
            );
        }
    }
    if let Some(p) = &path {
        output::claim(p, output::CSV)?;
    }
    if let Some(p) = &args.plot {
        output::claim(p, output::PLOT)?;
    }
    Ok(path)
}

/// The command a campaign page or estimate names.
fn command(campaign: plot::Campaign) -> &'static str {
    match campaign {
        plot::Campaign::Sweep => "sweep",
        plot::Campaign::MonteCarlo => "montecarlo",
    }
}

/// Fly the first flights of `range` on one thread, handing each row to
/// `handle`, until [`PROBE_FLIGHTS`] are flown or [`PROBE_TIME`] has passed
/// (or `handle` stops): the flights handed and the seconds they took.
fn probe(
    loaded: &Loaded,
    mission: &Mission,
    options: &Options,
    variants: &dyn Variants,
    range: Range<u64>,
    handle: &mut dyn FnMut(&CampaignRow<'_>) -> ControlFlow<()>,
) -> Result<(u64, f64), batch::BatchError> {
    let end = range.start + (range.end - range.start).min(PROBE_FLIGHTS);
    let started = Instant::now();
    let mut timed = |row: &CampaignRow<'_>| {
        handle(row)?;
        if started.elapsed() >= PROBE_TIME {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    };
    let n = batch::run(&loaded.file.vehicle, mission, options, variants, range.start..end, 1, &mut timed)?;
    Ok((n, started.elapsed().as_secs_f64()))
}

/// `--dry-run` of `sweep` and `montecarlo`: time the first flights of this
/// shard, print the estimate, write nothing.
pub fn dry_run(
    args: &CampaignArgs,
    loaded: &Loaded,
    mission: &Mission,
    variants: &dyn Variants,
    campaign: plot::Campaign,
) -> Result<()> {
    let options = args.options();
    if let Err(e) = options.validate() {
        return Err(BadInput { message: format!("option {e}"), ..BadInput::default() }.into());
    }
    let range = args.range(variants.len());
    let (timed, secs) = probe(loaded, mission, &options, variants, range.clone(), &mut |_| ControlFlow::Continue(()))
        .map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?;
    args.work.report(&WorkEstimate::campaign(
        command(campaign),
        range.end - range.start,
        timed,
        secs,
        effective_threads(args.threads()),
    ));
    Ok(())
}

/// Options of `ascent sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub campaign: CampaignArgs,

    /// FIELD=START:STOP:N: N values of a numeric field of the vehicle or mission,
    /// by its vehicle-file key path in the key's unit (mission.guidance.tau_s=100:250:16,
    /// payload.mass_kg=1000:3000:11, stage[1].propellant_kg=…, stage.core.dry_mass_kg=…,
    /// stage[0].engines[0].isp_vac_s=…, mission.launch.latitude_deg=…). Repeat for a grid;
    /// the last --vary varies fastest.
    #[arg(long, required = true, value_name = "FIELD=START:STOP:N")]
    pub vary: Vec<String>,
}

/// `sweep --json`, as its `--help` says it.
pub const JSON_HELP: &str = "Print the campaign's summary as JSON on stdout (the grid, the flights \
    flown, their outcomes, where the rows went); the per-flight CSV goes to -o only, and without -o \
    it is not written. Errors too come as one JSON object on stdout.";

/// Parse one `--vary` against the vehicle and mission.
fn parse_vary(text: &str, loaded: &Loaded, mission: &Mission) -> Result<(FieldPath, Axis)> {
    fn bad<T>(text: &str, msg: String) -> Result<T> {
        bad_flag("--vary", text, format!("--vary {}: {msg}", echo(text)))
    }
    let Some((path, spec)) = text.split_once('=') else {
        return bad(text, "expected FIELD=START:STOP:N".into());
    };
    let parts: Vec<&str> = spec.split(':').collect();
    let [start, stop, n] = parts[..] else {
        return bad(text, "expected FIELD=START:STOP:N (three numbers after =, separated by :)".into());
    };
    let num = |s: &str, what: &str| -> Result<f64> {
        match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => bad(text, format!("{what} = {}: not a finite number (in the unit the key names)", echo(s))),
        }
    };
    let (start, stop) = (num(start, "START")?, num(stop, "STOP")?);
    let n: u64 = match n.trim().parse() {
        Ok(n) if n >= 1 => n,
        _ => return bad(text, format!("N = {}: must be a whole number of at least 1", echo(n))),
    };
    let field = match FieldPath::resolve(path.trim(), &loaded.file.vehicle, mission) {
        Ok(f) => f,
        Err(e) => return bad(text, e.to_string()),
    };
    Ok((field, Axis { start, stop, n }))
}

/// Run `ascent sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let c = &args.campaign;
    let loaded = c.mission.load()?;
    let mission = c.mission.mission(&loaded)?;
    let mut fields = Vec::new();
    let mut axes = Vec::new();
    for v in &args.vary {
        let (f, a) = parse_vary(v, &loaded, &mission)?;
        if fields.iter().any(|g: &FieldPath| g.as_str() == f.as_str()) {
            return bad_flag("--vary", v, format!("--vary {}: {} is varied twice", echo(v), echo(&f)));
        }
        fields.push(f);
        axes.push(a);
    }
    let grid = Grid::new(fields, axes.clone()).map_err(|e| BadInput {
        message: format!("--vary: {e}"),
        field: Some("--vary".into()),
        value: Some(echo(args.vary.join(" "))),
        ..BadInput::default()
    })?;
    if c.work.dry_run {
        return dry_run(c, &loaded, &mission, &grid, plot::Campaign::Sweep);
    }
    let json = c.mission.json;
    // With --json, the rows go to -o only (none without it) and the summary
    // to stdout, or to stderr when -o - or --plot - takes stdout.
    let mut summary = CampaignSummary::default();
    let range = fly(c, &loaded, &mission, &grid, !json, plot::Campaign::Sweep, &mut |row| summary.observe(row))
        .context("sweep failed")?;
    if !json {
        return Ok(());
    }
    let names: Vec<String> = grid.fields().iter().map(|f| f.to_string()).collect();
    let axes: Vec<JsonAxis<'_>> =
        names.iter().zip(&axes).map(|(field, a)| JsonAxis { field, start: a.start, stop: a.stop, n: a.n }).collect();
    let rows = c.output.as_ref().map(|p| p.display().to_string());
    let text = summary.sweep_json(&SweepSummary {
        source: &loaded.source,
        axes: &axes,
        grid_flights: grid.len(),
        range,
        shard: c.shard.map(|s| format!("{}/{}", s.k, s.n)),
        rows: rows.as_deref(),
    })?;
    if stdout_taken(c, &[]) {
        output::write_stderr(text.as_bytes());
        return Ok(());
    }
    output::write_stdout(text.as_bytes())
}

/// Whether another output takes stdout (`-o -`, `--plot -`, or one of
/// `others`, each its flag and path): then `--json`'s summary goes to stderr
/// instead, as the Monte Carlo's text does, so that `--json -o -` keeps
/// writing the rows to stdout as it did before `--json` was honoured.
pub fn stdout_taken(args: &CampaignArgs, others: &[(&str, Option<&std::path::Path>)]) -> bool {
    let outputs = [("-o", args.output.as_deref()), ("--plot", args.plot.as_deref())];
    outputs.iter().chain(others).any(|(_, path)| path.is_some_and(|p| p.as_os_str() == "-"))
}

/// `--plot` of `sweep` and `montecarlo`: the campaign page, opened before
/// the first flight (refused like `-o`), fed every row the CSV gets, drawn
/// and written after the last.
pub mod plot {
    use super::CampaignArgs;
    use crate::cli::{bad_flag, Loaded};
    use crate::output::{self, Output};
    use anyhow::Result;
    use ascent_core::mission::Mission;
    use ascent_core::studies::batch::{CampaignRow, Variants};
    use std::ops::Range;
    use std::path::Path;

    /// Where the page goes and what it is built from.
    pub struct Plot {
        out: Output,
        #[cfg(feature = "plot")]
        page: crate::export::plot::campaign::CampaignPlot,
        /// Whether the rows' values are the page's parameters (a sweep).
        #[cfg(feature = "plot")]
        swept: bool,
    }

    /// What the page is of: its command, and whether the values flown are
    /// swept parameters (`sweep`) or draws (`montecarlo`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Campaign {
        /// `ascent sweep`: the values are the grid's.
        Sweep,
        /// `ascent montecarlo`: the values are dispersed draws.
        MonteCarlo,
    }

    /// Open the page's output, claimed by [`super::claim_outputs`]: not the
    /// CSV's file, not stdout when the CSV goes there, not an input.
    pub fn open(
        path: &Path,
        args: &CampaignArgs,
        loaded: &Loaded,
        mission: &Mission,
        variants: &dyn Variants,
        range: Range<u64>,
        campaign: Campaign,
    ) -> Result<Plot> {
        let shown = path.display().to_string();
        if !cfg!(feature = "plot") {
            return bad_flag("--plot", &shown, "--plot: this ascent was built without its `plot` feature");
        }
        // Claimed with the CSV's output (`claim_outputs`).
        let out = output::create_for(path, output::PLOT)?;
        #[cfg(feature = "plot")]
        {
            let (setup, swept) = setup(args, loaded, mission, variants, range, campaign);
            Ok(Plot { out, page: crate::export::plot::campaign::CampaignPlot::new(setup), swept })
        }
        #[cfg(not(feature = "plot"))]
        {
            let _ = (args, loaded, mission, variants, range, campaign);
            Ok(Plot { out })
        }
    }

    /// The page's title, parameters and target mark.
    #[cfg(feature = "plot")]
    fn setup(
        args: &CampaignArgs,
        loaded: &Loaded,
        mission: &Mission,
        variants: &dyn Variants,
        range: Range<u64>,
        campaign: Campaign,
    ) -> (crate::export::plot::campaign::CampaignSetup, bool) {
        let fields = variants.fields();
        let swept = campaign == Campaign::Sweep && (1..=2).contains(&fields.len());
        let command = super::command(campaign);
        let total = variants.len();
        // The count is on the page's second line; a shard says which flights it drew.
        let flights = match args.shard {
            Some(s) => format!(
                ", flights {}–{} of {total} (shard {}/{})",
                range.start,
                range.end.saturating_sub(1).max(range.start),
                s.k,
                s.n
            ),
            None => String::new(),
        };
        let what = match campaign {
            Campaign::Sweep => {
                let names: Vec<String> = fields.iter().map(crate::cli::echo).collect();
                format!("over {}", names.join(" × "))
            }
            Campaign::MonteCarlo => format!("{} dispersed fields", fields.len()),
        };
        let title = format!(
            "ascent {command}: {} ({}), {what}{flights}",
            crate::cli::echo(&loaded.file.vehicle.name),
            loaded.source
        );
        // A sweep of the target itself has no one target to mark.
        let varies_target = fields.iter().any(|f| f.as_str().starts_with("mission.target."));
        let t = &mission.target;
        let target_m = (!varies_target).then_some((t.apoapsis_altitude_m, t.periapsis_altitude_m));
        let parameters = if swept { fields.iter().map(|f| f.to_string()).collect() } else { Vec::new() };
        (crate::export::plot::campaign::CampaignSetup { title, parameters, target_m }, swept)
    }

    impl Plot {
        /// One row, as the CSV gets it.
        pub fn observe(&mut self, _row: &CampaignRow<'_>) {
            #[cfg(feature = "plot")]
            {
                use crate::export::plot::campaign::{CampaignPoint, Ended};
                use ascent_core::flight::Outcome;
                use ascent_core::studies::batch::RowOutcome;
                let row = _row;
                let outcome = match row.outcome {
                    RowOutcome::Flown(o) => Ended::Flown(*o),
                    RowOutcome::Invalid(_) => Ended::Invalid,
                    RowOutcome::Failed(_) => Ended::Error,
                };
                let n = row.numbers;
                let get = |f: fn(&ascent_core::studies::batch::FlightNumbers) -> f64| n.as_ref().map_or(f64::NAN, f);
                // The margin is the CSV's propellant_left_kg, of the flights that reached orbit.
                let margin_kg =
                    if outcome == Ended::Flown(Outcome::Orbit) { get(|n| n.propellant_left_kg) } else { f64::NAN };
                self.page.push(&CampaignPoint {
                    outcome,
                    apoapsis_m: get(|n| n.apoapsis_m),
                    periapsis_m: get(|n| n.periapsis_m),
                    inclination_deg: get(|n| n.inclination_deg),
                    margin_kg,
                    params: if self.swept { row.inputs } else { &[] },
                });
            }
        }

        /// Draw the page and write it through the safe output.
        pub fn finish(self) -> Result<()> {
            #[cfg(feature = "plot")]
            {
                let svg = self.page.render()?;
                crate::export::plot::write_page(self.out, &svg)
            }
            #[cfg(not(feature = "plot"))]
            {
                drop(self.out);
                Ok(())
            }
        }
    }
}
