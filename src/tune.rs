//! `ascent tune`: tune the open-loop atmospheric phase for the target,
//! print the tuned flight as `simulate` does plus the tuning, and write the
//! tuned vehicle file with `-o`.

use crate::cli::{bad, bad_flag, BadInput};
use crate::export::campaign::WorkEstimate;
use crate::export::{text, vehicle_file};
use crate::simulate::{self, SimulateArgs};
use crate::sweep::{WorkArgs, PROBE_TIME};
use crate::units;
use anyhow::{Context, Result};
use ascent_core::flight::{self, Discard, FlightError, Outcome, Sample};
use ascent_core::integrate::Method;
use ascent_core::mission::{Mission, MissionError, Options};
use ascent_core::studies::tune::{self, TuneError, TuneOptions};
use ascent_core::vehicle::Vehicle;
use clap::Args;
use std::io::Write;
use std::ops::ControlFlow;
use std::time::Instant;

/// Options of `ascent tune`: the mission flags of `simulate` (its `-o` is
/// the tuned vehicle file here) and the search's own.
#[derive(Debug, Clone, Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub sim: SimulateArgs,

    /// Largest miss of each target apsis that counts as reached, e.g. 1km.
    #[arg(long, value_parser = units::parse_length, default_value = "1km", value_name = "DIST", allow_hyphen_values = true)]
    pub tolerance: f64,

    /// Largest number of flights the search may fly.
    #[arg(long, default_value_t = TuneOptions::default().max_flights, value_name = "N")]
    pub max_flights: usize,

    /// Reject flights whose maximum dynamic pressure exceeds this, e.g. 30kPa
    /// (a judgement: --max-q throttles instead).
    #[arg(long, value_parser = units::parse_pressure_or_pa, value_name = "PRESSURE", allow_hyphen_values = true)]
    pub reject_q: Option<f64>,

    /// Reject flights whose thrust acceleration exceeds this many g0
    /// (a judgement: --max-accel throttles instead).
    #[arg(long, value_parser = units::parse_g, value_name = "G", allow_hyphen_values = true)]
    pub reject_accel: Option<f64>,

    #[command(flatten)]
    pub work: WorkArgs,
}

/// Help of `-o` for `ascent tune` (the flag is `simulate`'s, whose help speaks of telemetry).
pub const OUTPUT_HELP: &str =
    "Write the tuned vehicle file here: the input with [mission] set to the tuned flight ('-' for stdout; the summary then goes to stderr)";

/// A search option out of range (of `tune` or `payload`), named by its flag:
/// exit 2 with the flag, the value and the reason.
pub(crate) fn search_option_error(e: &MissionError) -> Result<()> {
    let flag = match e {
        MissionError::OutOfRange { field: "tolerance", .. } => "--tolerance",
        MissionError::OutOfRange { field: "max_flights", .. } => "--max-flights",
        MissionError::OutOfRange { field: "reject_q", .. } => "--reject-q",
        MissionError::OutOfRange { field: "reject_accel", .. } => "--reject-accel",
        MissionError::OutOfRange { field: "resolution", .. } => "--resolution",
        MissionError::OutOfRange { field: "max_tunes", .. } => "--max-tunes",
        _ => return bad(format!("option {e}")),
    };
    let value = e.value().map(ascent_core::file::fmt_num).unwrap_or_default();
    bad_flag(flag, &value, format!("{flag} {value}: {}", e.reason()))
}

/// The time one flight of `mission` takes with `solver`, s. The flight is
/// flown over a flight-time horizon that grows fourfold (from 1 s, or 1000
/// fixed steps) until it ends on its own or takes a quarter of
/// [`PROBE_TIME`]; a flight cut short is extrapolated over the length of the
/// same flight flown with the default (adaptive) solver, which is quick.
/// So the timing itself takes about [`PROBE_TIME`] at most, whatever the step.
pub(crate) fn time_one_flight(vehicle: &Vehicle, mission: &Mission, solver: &Options) -> f64 {
    let quick = Options { max_time_s: solver.max_time_s, sample_interval_s: None, ..Options::default() };
    let length = flight::simulate_with(vehicle, mission, &quick, &mut Discard).map_or(solver.max_time_s, |f| f.end_t_s);
    let mut horizon = match solver.method {
        Method::Rk4 { step_s } => 1000.0 * step_s,
        _ => 1.0,
    };
    loop {
        let cut = horizon < solver.max_time_s && horizon < length;
        let opts = Options { max_time_s: horizon.min(solver.max_time_s), sample_interval_s: None, ..*solver };
        let started = Instant::now();
        let result = flight::simulate_with(vehicle, mission, &opts, &mut Discard);
        let secs = started.elapsed().as_secs_f64();
        match result {
            // Stopped by the horizon: long enough to extrapolate, or fly further.
            Ok(f) if cut && f.outcome == Outcome::TimeLimit => {
                if secs >= PROBE_TIME.as_secs_f64() / 4.0 && f.end_t_s > 0.0 {
                    return secs * length / f.end_t_s;
                }
                horizon *= 4.0;
            }
            // Ended on its own (or failed): what a whole flight costs.
            _ => return secs,
        }
    }
}

/// The estimate of a search of at most `flights` flights (`cap` names the
/// flags that set it), from one flight timed; printed as `work` says.
pub(crate) fn estimate_search(
    command: &'static str,
    work: &WorkArgs,
    vehicle: &Vehicle,
    mission: &Mission,
    solver: &Options,
    flights: u64,
    cap: &str,
) {
    if work.quiet && !work.dry_run {
        return;
    }
    let per_flight_s = time_one_flight(vehicle, mission, solver);
    let estimate = WorkEstimate { command, flights, cap: Some(cap.to_string()), timed: 1, per_flight_s, threads: 1 };
    work.report(&estimate);
}

/// A search (`tune`, or `payload`'s tunes) stopped because its flights kept
/// stopping at the integrator's step limit: with the fixed-step RK4, the
/// user's `--step` is the cause (exit 2, naming it); otherwise exit 1.
pub(crate) fn step_limit_error(what: &str, sim: &SimulateArgs, e: &TuneError) -> Option<anyhow::Error> {
    let TuneError::StepLimit { flights, run, max_steps, t_s } = *e else { return None };
    let stopped = format!(
        "{what} stopped after {flights} flights: {run} flights in a row hit the integrator's limit of \
         {max_steps} steps (the last by t = {t_s:.3} s of flight)"
    );
    Some(match sim.options(false).method {
        Method::Rk4 { step_s } => {
            let value = format!("{}s", ascent_core::file::fmt_num(step_s));
            BadInput {
                message: format!(
                    "{stopped}: --step {value} is too small for these flights; use a larger --step \
                     (the default is 0.1s) or an adaptive integrator (--integrator dopri5)"
                ),
                field: Some("--step".into()),
                value: Some(value),
                ..BadInput::default()
            }
            .into()
        }
        _ => anyhow::anyhow!("{stopped}: the adaptive integrator cannot finish these flights (try a looser --rtol)"),
    })
}

/// Run `ascent tune`.
pub fn run(args: &TuneArgs) -> Result<()> {
    let sim = &args.sim;
    let loaded = sim.mission.load()?;
    let mut mission = sim.mission.mission(&loaded)?;
    sim.apply(&mut mission)?;
    if let Err(e) = mission.validate() {
        return bad(format!("{}: mission: {e}", loaded.source));
    }
    if let Err(e) = sim.options(true).validate() {
        return bad(format!("option {e}"));
    }
    let options = TuneOptions {
        tolerance_m: args.tolerance,
        max_flights: args.max_flights,
        reject_dynamic_pressure_pa: args.reject_q,
        reject_acceleration_g: args.reject_accel,
        solver: sim.options(false),
    };
    if let Err(e) = options.validate() {
        return search_option_error(&e);
    }
    let vehicle = &loaded.file.vehicle;
    let estimate = || {
        let flights = options.max_flights as u64;
        estimate_search("tune", &args.work, vehicle, &mission, &options.solver, flights, "--max-flights")
    };
    if args.work.dry_run {
        // Nothing opened, nothing written.
        estimate();
        return Ok(());
    }
    // Refused before any work when it cannot be written or is the input.
    // `-o` and `--plot` (the tuned flight's page), refused before any work.
    let simulate::Outputs { file: out, mut plot, to_stdout } =
        sim.open_outputs(&loaded, &mission, crate::output::TUNED_VEHICLE)?;
    estimate();
    let tuning = match tune::tune(vehicle, &mission, &options) {
        Ok(t) => t,
        Err(TuneError::Flight(FlightError::Mission(e))) => return bad(format!("{}: mission: {e}", loaded.source)),
        Err(TuneError::Flight(FlightError::Vehicle(e))) => return bad(format!("{}: {e}", loaded.source)),
        Err(e) => {
            return Err(
                step_limit_error("tuning", sim, &e).unwrap_or_else(|| anyhow::Error::new(e).context("tuning failed"))
            )
        }
    };
    // The tuned flight again, as `simulate` flies it (telemetry sampled for
    // the summary's highlights): the same flight, sampling does not steer
    // the integrator.
    let mut highlights = text::Highlights::default();
    let mut sink = |s: &Sample| {
        highlights.observe(s);
        if let Some(p) = plot.as_mut() {
            p.observe(s);
        }
        ControlFlow::Continue(())
    };
    let flight = flight::simulate_with(vehicle, &tuning.mission, &sim.options(true), &mut sink)
        .context("simulation of the tuned flight failed")?;
    if let Some(p) = plot {
        p.finish(&flight)?;
    }
    let summary = simulate::summary(sim, &loaded, &tuning.mission, &flight, highlights, false, Some(&tuning))?;
    if let Some(mut o) = out {
        let shown = o.path().display().to_string();
        let body = sim.mission.body.clone().unwrap_or_else(|| loaded.file.body_name.clone());
        let header = format!(
            "Tuned by `ascent tune` ({} flights): [mission] repeats the tuned flight with `ascent simulate`.\n\
             The search's solver settings are not in the file: simulate with the same --integrator/--rtol/--step/--max-time.",
            tuning.flights_flown
        );
        let text = vehicle_file::tuned(&loaded.text, &tuning.mission, &body, sim.mission.payload, &header)
            .with_context(|| format!("cannot edit {} into a tuned vehicle file", loaded.source))?;
        o.write_all(text.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
        o.commit()?;
    }
    simulate::print_summary(&summary, to_stdout)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        tune: TuneArgs,
    }

    fn sim(args: &[&str]) -> SimulateArgs {
        Cli::try_parse_from([&["ascent"][..], args].concat()).unwrap().tune.sim
    }

    #[test]
    fn a_search_stopped_at_the_step_limit_names_the_step_under_rk4() {
        let e = TuneError::StepLimit { flights: 4, run: 3, max_steps: 10_000_000, t_s: 10.0 };
        let err = step_limit_error("tuning", &sim(&["--integrator", "rk4", "--step", "1e-6s"]), &e).unwrap();
        let bad = err.downcast_ref::<BadInput>().expect("exit 2: the user's --step");
        assert_eq!((bad.field.as_deref(), bad.value.as_deref()), (Some("--step"), Some("1e-6s")));
        assert!(bad.message.starts_with("tuning stopped after 4 flights: 3 flights in a row hit"), "{}", bad.message);
        assert!(bad.message.contains("--step 1e-6s is too small"), "{}", bad.message);
        // The adaptive integrator: not a flag's fault, exit 1.
        let err = step_limit_error("the payload search", &sim(&[]), &e).unwrap();
        assert!(err.downcast_ref::<BadInput>().is_none());
        assert!(err.to_string().starts_with("the payload search stopped after 4 flights"), "{err}");
        assert!(
            step_limit_error("tuning", &sim(&[]), &TuneError::Options(MissionError::BadTable("x".into()))).is_none()
        );
    }
}
