//! `ascent optimize`: the optimal ascent (`ascent_core::optimize`), printed
//! as `simulate` prints a flight plus the optimisation, and the optimal
//! vehicle file with `-o`. Exit 0 only when the target is reached.

use crate::export::{optimum, vehicle_file};
use crate::fly::{self, Outputs};
use crate::message::bad;
use crate::output;
use crate::resolve::Optimizing;
use anyhow::{Context, Result};
use ascent_core::tune::TuneError;
use ascent_core::FlightError;
use ascent_core::{optimize, optimize::OptimizeError};
use std::io::Write;

/// Run `ascent optimize`.
pub fn run(r: &Optimizing) -> Result<()> {
    let f = &r.flying;
    let (loaded, mission) = (&f.setup.loaded, &f.setup.mission);
    let vehicle = &loaded.file.vehicle;
    // A node, a launch time or a window: the launch solved first, as tune
    // and payload solve it, and the mission at the lift-off optimised.
    let launch = fly::launch(vehicle, mission, &f.solver.sampled, &f.judge)?;
    let mission = launch.as_ref().map_or(mission, |l| &l.mission);
    let Outputs { file: out, plot, mut maps } = fly::open_outputs(f, mission, output::OPTIMAL_VEHICLE)?;
    let o = match optimize::optimize(vehicle, mission, &r.options) {
        Ok(o) => o,
        Err(
            OptimizeError::Flight(FlightError::Mission(e))
            | OptimizeError::Tune(TuneError::Flight(FlightError::Mission(e))),
        ) => return bad(format!("{}: mission: {e}", loaded.source)),
        Err(
            OptimizeError::Flight(FlightError::Vehicle(e))
            | OptimizeError::Tune(TuneError::Flight(FlightError::Vehicle(e))),
        ) => return bad(format!("{}: {e}", loaded.source)),
        Err(e) => return Err(anyhow::Error::new(e).context("optimisation failed")),
    };
    // The optimum again, as `simulate` flies it (the command's solver
    // settings, telemetry sampled for the summary).
    let (mut flight, highlights) =
        fly::fly_again(vehicle, &o.mission, &f.solver.sampled, plot, &mut maps, "optimal flight")?;
    flight.launch = launch.as_ref().map(|l| l.report(&flight));
    maps.finish(&vehicle.name, &flight, &o.mission)?;
    let verdict = f.judge.verdict(&flight, &o.mission);
    let mut summary = fly::summary(f, &o.mission, &flight, &highlights, false, None, &verdict)?;
    if f.setup.plan.summary == Some(crate::export::report::Style::Json) {
        // The flight's JSON document with the optimisation beside its fields.
        let mut doc: serde_json::Value = serde_json::from_str(&summary)?;
        if let Some(map) = doc.as_object_mut() {
            map.insert("optimization".into(), optimum::json(&o));
        }
        summary = serde_json::to_string_pretty(&doc)? + "\n";
    } else {
        summary.push_str(&optimum::text(&o));
    }
    if let Some(mut w) = out {
        let shown = w.path().display().to_string();
        let header = format!(
            "Optimised by `ascent optimize` ({} flights, final mass {:.1} kg): [mission] flies the optimal pitch table and cut-off with `ascent simulate`.",
            o.sqp.evaluations, o.flight.end_mass_kg
        );
        let text = vehicle_file::tuned(&loaded.text, &o.mission, &f.body_name, f.payload_kg, &header)
            .with_context(|| format!("cannot edit {} into an optimal vehicle file", loaded.source))?;
        w.write_all(text.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
        w.commit()?;
    }
    fly::print_summary(&summary, &f.setup.plan)?;
    if o.reached {
        return Ok(());
    }
    // The result is printed (its document says `reached: false`): the
    // message goes to stderr, never a second document on stdout.
    let mut why = if verdict.reached {
        "the optimiser ended with the constraints unmet (the path's)".to_string()
    } else {
        format!("the optimiser ended with the constraints unmet: {}", verdict.missed())
    };
    if let Some(sh) = o.shortfall.filter(|sh| sh.dv_m_s > 0.0) {
        why = format!("{why}; {}", crate::export::tuning::short_by(&sh, "optimum"));
    }
    f.judge.not_reached(format!("target not reached: {why}"), "optimize", 1)
}
