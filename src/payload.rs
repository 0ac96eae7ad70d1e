//! `ascent payload`: the largest payload that the tuned ascent still puts
//! into the target orbit (core `studies::payload`), beside the budget's
//! estimate; `-o` writes the tuned vehicle file carrying that payload.

use crate::cli::bad;
use crate::export;
use crate::simulate;
use crate::tune::TuneArgs;
use crate::units;
use anyhow::{Context, Result};
use ascent_core::flight::{self, FlightError, Sample};
use ascent_core::studies::payload::{self, PayloadError, PayloadOptions};
use ascent_core::studies::tune::{TuneError, TuneOptions};
use clap::Args;
use std::io::Write;
use std::ops::ControlFlow;

/// Options of `ascent payload`: `tune`'s (the mission flags of `simulate`
/// and the search's own) and the payload search's.
#[derive(Debug, Clone, Args)]
pub struct PayloadArgs {
    #[command(flatten)]
    pub tune: TuneArgs,

    /// Stop when the payload is known to this, e.g. 1kg (default: the larger of 1 kg and 0.1 %).
    #[arg(long, value_parser = units::parse_mass, value_name = "KG", allow_hyphen_values = true)]
    pub resolution: Option<f64>,

    /// Most tunes the payload search may fly.
    #[arg(long, default_value_t = PayloadOptions::default().max_tunes, value_name = "N")]
    pub max_tunes: usize,
}

/// Help of `-o` for `ascent payload`.
pub const OUTPUT_HELP: &str =
    "Write the tuned vehicle file carrying the payload found: the input with [payload] and [mission] set ('-' for stdout; the summary then goes to stderr)";

/// Run `ascent payload`.
pub fn run(args: &PayloadArgs) -> Result<()> {
    let sim = &args.tune.sim;
    let loaded = sim.mission.load()?;
    let mut mission = sim.mission.mission(&loaded)?;
    sim.apply(&mut mission)?;
    if let Err(e) = mission.validate() {
        return bad(format!("{}: mission: {e}", loaded.source));
    }
    if let Err(e) = sim.options(true).validate() {
        return bad(format!("option {e}"));
    }
    let t = &args.tune;
    let defaults = PayloadOptions::default();
    let options = PayloadOptions {
        resolution_kg: args.resolution.unwrap_or(defaults.resolution_kg),
        relative_resolution: if args.resolution.is_some() { 0.0 } else { defaults.relative_resolution },
        max_tunes: args.max_tunes,
        tune: TuneOptions {
            tolerance_m: t.tolerance,
            max_flights: t.max_flights,
            reject_dynamic_pressure_pa: t.reject_q,
            reject_acceleration_g: t.reject_accel,
            solver: sim.options(false),
        },
        budget: defaults.budget,
    };
    if let Err(e) = options.validate() {
        return crate::tune::search_option_error(&e);
    }
    let vehicle = &loaded.file.vehicle;
    let estimate = || {
        let flights = (options.max_tunes as u64).saturating_mul(options.tune.max_flights as u64);
        let cap = "--max-tunes × --max-flights";
        crate::tune::estimate_search("payload", &t.work, vehicle, &mission, &options.tune.solver, flights, cap)
    };
    if t.work.dry_run {
        // Nothing opened, nothing written.
        estimate();
        return Ok(());
    }
    // Refused before any work when it cannot be written or is the input.
    let simulate::Outputs { file: out, plot, to_stdout } =
        sim.open_outputs(&loaded, &mission, crate::output::TUNED_VEHICLE)?;
    estimate();
    let search = match payload::payload(vehicle, &mission, &options) {
        Ok(s) => s,
        Err(PayloadError::Tune(TuneError::Flight(FlightError::Mission(e)))) => {
            return bad(format!("{}: mission: {e}", loaded.source))
        }
        Err(PayloadError::Tune(TuneError::Flight(FlightError::Vehicle(e)))) => {
            return bad(format!("{}: {e}", loaded.source))
        }
        Err(PayloadError::Tune(e @ TuneError::StepLimit { .. })) => {
            return Err(crate::tune::step_limit_error("the payload search", sim, &e)
                .unwrap_or_else(|| anyhow::Error::new(e).context("payload search failed")))
        }
        Err(e) => return Err(anyhow::Error::new(e).context("payload search failed")),
    };
    if let Some(p) = plot {
        // The answer's flight again with telemetry (sampling does not steer the integrator).
        let mut p = p;
        let mut w = vehicle.clone();
        w.payload_kg = search.payload_kg;
        let mut sink = |s: &Sample| {
            p.observe(s);
            ControlFlow::Continue(())
        };
        let flight = flight::simulate_with(&w, &search.tuning.mission, &sim.options(true), &mut sink)
            .context("simulation of the payload's tuned flight failed")?;
        p.finish(&flight)?;
    }
    let summary = if sim.mission.json {
        export::payload::json(&loaded.source, &vehicle.name, &mission, &search)?
    } else {
        export::payload::text(&loaded.source, &vehicle.name, &mission, &search)
    };
    if let Some(mut o) = out {
        let shown = o.path().display().to_string();
        let body = sim.mission.body.clone().unwrap_or_else(|| loaded.file.body_name.clone());
        let header = format!(
            "Payload by `ascent payload` ({} tunes, {} flights): [payload] is the largest found, [mission] its tuned flight.\n\
             The search's solver settings are not in the file: simulate with the same --integrator/--rtol/--step/--max-time.",
            search.tunes, search.flights_flown
        );
        let text =
            export::vehicle_file::tuned(&loaded.text, &search.tuning.mission, &body, Some(search.payload_kg), &header)
                .with_context(|| format!("cannot edit {} into a vehicle file", loaded.source))?;
        o.write_all(text.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
        o.commit()?;
    }
    simulate::print_summary(&summary, to_stdout)
}
