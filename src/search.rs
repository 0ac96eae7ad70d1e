//! What the searches (`tune`, and `payload`'s tunes) share besides the
//! core's search: the estimate of their work from one flight timed, and
//! the error of a search stopped at the integrator's step limit.

use crate::args::WorkArgs;
use crate::export::campaign::WorkEstimate;
use crate::message::BadInput;
use crate::resolve::Solver;
use crate::work::{self, PROBE_TIME};
use ascent_core::tune::TuneError;
use ascent_core::Method;
use ascent_core::Vehicle;
use ascent_core::{Discard, Outcome};
use ascent_core::{Mission, Options};
use std::time::Instant;

/// The time one flight of `mission` takes with `solver`, s. The flight is
/// flown over a flight-time horizon that grows fourfold (from 1 s, or 1000
/// fixed steps) until it ends on its own or takes a quarter of
/// [`PROBE_TIME`]; a flight cut short is extrapolated over the length of the
/// same flight flown with the default (adaptive) solver, which is quick.
/// So the timing itself takes about [`PROBE_TIME`] at most, whatever the step.
pub fn time_one_flight(vehicle: &Vehicle, mission: &Mission, solver: &Options) -> f64 {
    let quick = Options { max_time_s: solver.max_time_s, sample_interval_s: None, ..Options::default() };
    let length =
        ascent_core::simulate_with(vehicle, mission, &quick, &mut Discard).map_or(solver.max_time_s, |f| f.end_t_s);
    let mut horizon = match solver.method {
        Method::Rk4 { step_s } => 1000.0 * step_s,
        _ => 1.0,
    };
    loop {
        let cut = horizon < solver.max_time_s && horizon < length;
        let opts = Options { max_time_s: horizon.min(solver.max_time_s), sample_interval_s: None, ..*solver };
        let started = Instant::now();
        let result = ascent_core::simulate_with(vehicle, mission, &opts, &mut Discard);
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
pub fn estimate_search(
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
    work::report(work, &estimate);
}

/// A search (`tune`, or `payload`'s tunes) stopped because its flights kept
/// stopping at the integrator's step limit: with the fixed-step RK4, the
/// user's `--step` is the cause (exit 2, naming it); otherwise exit 1.
pub fn step_limit_error(what: &str, solver: &Solver, e: &TuneError) -> Option<anyhow::Error> {
    let TuneError::StepLimit { flights, run, max_steps, t_s } = *e else { return None };
    let stopped = format!(
        "{what} stopped after {flights} flights: {run} flights in a row hit the integrator's limit of \
         {max_steps} steps (the last by t = {t_s:.3} s of flight)"
    );
    Some(match solver.sampled.method {
        Method::Rk4 { step_s } => {
            let value = format!("{}s", ascent_core::fmt_num(step_s));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::args::FlightArgs;
    use crate::message::BadInput;
    use ascent_core::MissionError;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        flight: FlightArgs,
    }

    fn sim(args: &[&str]) -> Solver {
        crate::resolve::solver(&Cli::try_parse_from([&["ascent"][..], args].concat()).unwrap().flight).unwrap()
    }

    #[test]
    fn a_search_stopped_at_the_step_limit_names_the_step_under_rk4() {
        let e = TuneError::StepLimit { flights: 4, run: 3, max_steps: 10_000_000, t_s: 10.0 };
        let err =
            step_limit_error("tuning", &sim(&["--integrator", "rk4", "--step", "1e-6s", "--max-time", "10s"]), &e)
                .unwrap();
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
