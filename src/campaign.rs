//! What the campaigns (`sweep`, `montecarlo`) share: the run loop over a
//! shard's flights in parallel, streaming each row to the CSV, the page and
//! the summary; the timing of the first flights for the work estimate;
//! `--dry-run`; and the campaign page.

use crate::export::campaign::{CampaignWriter, WorkEstimate};
use crate::export::progress::FLIGHTS;
use crate::message::{bad_flag, BadInput};
use crate::output;
use crate::resolve::{Campaign, Plan};
use crate::work::{self, effective_threads, PROBE_FLIGHTS, PROBE_TIME};
use anyhow::Result;
use ascent_core::{batch, batch::CampaignRow, batch::Variants};
use ascent_core::{Mission, Options};
use std::cell::Cell;
use std::ops::{ControlFlow, Range};
use std::path::PathBuf;
use std::time::Instant;

/// Fly the campaign's flights of this shard, writing the CSV to the plan's
/// output and the page to `--plot`, and handing every row to `observe`.
pub fn fly<V: Variants>(
    c: &Campaign<V>,
    campaign: plot::Campaign,
    observe: &mut dyn FnMut(&CampaignRow<'_>),
) -> Result<Range<u64>> {
    let (setup, variants, options) = (&c.setup, &c.variants as &dyn Variants, &c.options);
    let range = c.range();
    let path = claim_outputs(&setup.plan)?;
    // Opened before any flight: a path that cannot be written is refused first.
    let out = match &path {
        Some(p) => Some(output::create_for(p, output::CSV)?),
        None => None,
    };
    let shown = path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
    let cannot_write = |e: std::io::Error| anyhow::Error::new(e).context(format!("cannot write {shown}"));
    // The plot's output too, refused like the CSV's.
    let mut page = match &setup.plan.plot {
        Some(p) => Some(plot::open(p, c, variants, range.clone(), campaign)?),
        None => None,
    };
    let v = &setup.loaded.file.vehicle;
    let drops = variants.extras().drop_zones.then_some((v.stages.len(), v.sequence.jettisons.len()));
    let mut writer = out.map(|o| {
        let w = CampaignWriter::new(o).with_winds(c.wind_names.clone());
        match drops {
            Some((s, j)) => w.with_drops(s, j),
            None => w,
        }
    });
    if let Some(w) = writer.as_mut() {
        // The header goes with the first shard only (or the unsharded run).
        if c.shard.is_none_or(|s| s.k == 0) {
            let names: Vec<String> = variants.fields().iter().map(|f| f.to_string()).collect();
            w.write_header(&names).map_err(cannot_write)?;
        }
    }
    let mut progress = work::progress(&c.work, &setup.plan, range.end - range.start, FLIGHTS);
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
    let vehicle = &setup.loaded.file.vehicle;
    let mut result = probe(c, options, variants, range.clone(), &mut handle);
    if let Ok((timed, secs)) = result {
        let rest = range.start + timed..range.end;
        if !failed.get() && !rest.is_empty() {
            let estimate = WorkEstimate::campaign(
                command(campaign),
                range.end - range.start,
                timed,
                secs,
                effective_threads(c.threads),
            );
            work::report(&c.work, &estimate);
            result = batch::run(vehicle, &setup.mission, options, variants, rest, c.threads, &mut handle)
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

/// Claim the CSV's output (the plan's: `-o`, or stdout where the command
/// or the format puts it there) and the page's ([`output::claim`]) before
/// any output is created: one that is an input or the other is refused.
/// The CSV's path is returned.
pub fn claim_outputs(plan: &Plan) -> Result<Option<PathBuf>> {
    if let Some(p) = &plan.plot {
        if !cfg!(feature = "plot") {
            return bad_flag("--plot", p.display(), "--plot: this ascent was built without its `plot` feature");
        }
    }
    if let Some(p) = &plan.output {
        output::claim(p, output::CSV)?;
    }
    if let Some(p) = &plan.plot {
        output::claim(p, output::PLOT)?;
    }
    Ok(plan.output.clone())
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
fn probe<V>(
    c: &Campaign<V>,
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
    let (vehicle, mission): (_, &Mission) = (&c.setup.loaded.file.vehicle, &c.setup.mission);
    let n = batch::run(vehicle, mission, options, variants, range.start..end, 1, &mut timed)?;
    Ok((n, started.elapsed().as_secs_f64()))
}

/// `--dry-run` of `sweep` and `montecarlo`: time the first flights of this
/// shard, print the estimate, write nothing.
pub fn dry_run<V: Variants>(c: &Campaign<V>, campaign: plot::Campaign) -> Result<()> {
    let range = c.range();
    let (timed, secs) = probe(c, &c.options, &c.variants, range.clone(), &mut |_| ControlFlow::Continue(()))
        .map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?;
    work::report(
        &c.work,
        &WorkEstimate::campaign(command(campaign), range.end - range.start, timed, secs, effective_threads(c.threads)),
    );
    Ok(())
}

/// `--plot` of `sweep` and `montecarlo`: the campaign page, opened before
/// the first flight (refused like `-o`), fed every row the CSV gets, drawn
/// and written after the last.
pub mod plot {
    use crate::message::bad_flag;
    use crate::output::{self, Output};
    use crate::resolve::Campaign as Resolved;
    use anyhow::Result;
    use ascent_core::{batch::CampaignRow, batch::Variants};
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
    pub fn open<V>(
        path: &Path,
        c: &Resolved<V>,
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
            let (setup, swept) = setup(c, variants, range, campaign);
            Ok(Plot { out, page: crate::export::plot::campaign::CampaignPlot::new(setup), swept })
        }
        #[cfg(not(feature = "plot"))]
        {
            let _ = (c, variants, range, campaign);
            Ok(Plot { out })
        }
    }

    /// The page's title, parameters and target mark.
    #[cfg(feature = "plot")]
    fn setup<V>(
        c: &Resolved<V>,
        variants: &dyn Variants,
        range: Range<u64>,
        campaign: Campaign,
    ) -> (crate::export::plot::campaign::CampaignSetup, bool) {
        let fields = variants.fields();
        let swept = campaign == Campaign::Sweep && (1..=2).contains(&fields.len());
        let command = super::command(campaign);
        let total = variants.len();
        // The count is on the page's second line; a shard says which flights it drew.
        let (loaded, mission) = (&c.setup.loaded, &c.setup.mission);
        let flights = match c.shard {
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
                let names: Vec<String> = fields.iter().map(crate::message::echo).collect();
                format!("over {}", names.join(" × "))
            }
            Campaign::MonteCarlo => format!("{} dispersed fields", fields.len()),
        };
        let title = format!(
            "ascent {command}: {} ({}), {what}{flights}",
            crate::message::echo(&loaded.file.vehicle.name),
            loaded.source
        );
        // A sweep of the target itself has no one target to mark.
        let varies_target = fields.iter().any(|f| f.as_str().starts_with("mission.target."));
        let t = &mission.target;
        let target_m = (!varies_target).then_some((t.apoapsis_altitude_m, t.periapsis_altitude_m));
        let parameters = if swept { fields.iter().map(|f| f.to_string()).collect() } else { Vec::new() };
        let footprint_radius_m = variants.extras().drop_zones.then_some(mission.body.radius_m);
        let dispersions = c.dispersions.clone();
        let setup = crate::export::plot::campaign::CampaignSetup {
            title,
            parameters,
            target_m,
            footprint_radius_m,
            dispersions,
        };
        (setup, swept)
    }

    impl Plot {
        /// One row, as the CSV gets it.
        pub fn observe(&mut self, _row: &CampaignRow<'_>) {
            #[cfg(feature = "plot")]
            {
                use crate::export::plot::campaign::{CampaignPoint, Ended};
                use ascent_core::batch::RowOutcome;
                use ascent_core::Outcome;
                let row = _row;
                let outcome = match row.outcome {
                    RowOutcome::Flown(o) => Ended::Flown(*o),
                    RowOutcome::Invalid(_) => Ended::Invalid,
                    RowOutcome::Failed(_) => Ended::Error,
                };
                let n = row.numbers;
                let get = |f: fn(&ascent_core::batch::FlightNumbers) -> f64| n.as_ref().map_or(f64::NAN, f);
                // The margin is the CSV's propellant_left_kg, of the flights that reached orbit.
                let margin_kg =
                    if outcome == Ended::Flown(Outcome::Orbit) { get(|n| n.propellant_left_kg) } else { f64::NAN };
                self.page.push_drops(row.index, row.drops);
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
