//! Every kink known in advance is stepped onto (issue 22, item 3): a
//! time-keyed pitch table's slope changes at each of its points, and a step
//! that straddled one failed its error test and was tried again. The steps
//! now end on the points, so a table costs about what the smooth program it
//! samples costs, and the flight is at least as accurate.

use ascent_core::{load_str, simulate, EventName, Flight, Options, ZMAP_TOML};

/// The embedded Z-MAP with its exponential program (τ = 170 s) or a table
/// of `n` points sampling it every `step_s` seconds.
fn zmap(table: Option<(usize, f64)>, rtol: f64) -> Flight {
    let text = match table {
        None => ZMAP_TOML.to_string(),
        Some((n, step_s)) => {
            let points: Vec<String> = (0..n)
                .map(|k| {
                    let t = k as f64 * step_s;
                    format!("[{t}, {}]", 90.0 * (-t / 170.0).exp())
                })
                .collect();
            let table =
                format!("guidance = {{ program = \"pitch-table\", by = \"time\", points = [{}] }}", points.join(", "));
            ZMAP_TOML.replacen("guidance = { program = \"exponential\", tau_s = 170.0 }", &table, 1)
        }
    };
    let f = load_str(&text).unwrap();
    simulate(&f.vehicle, &f.mission, &Options { rtol, ..Options::default() }).unwrap()
}

#[test]
fn a_long_pitch_table_costs_about_what_its_smooth_program_costs() {
    let smooth = zmap(None, 1e-9);
    // 100 points 2 s apart: the table covers the whole ascent.
    let table = zmap(Some((100, 2.0)), 1e-9);
    let (s, t) = (smooth.solver, table.solver);
    // Before, 34 of 115 steps were rejected and the table cost 2.3 times
    // the evaluations. A step now ends on each point it reaches: more
    // steps (one per point at least), but none fails for a kink.
    assert!(t.rejected_steps <= s.rejected_steps + 5, "rejected: table {t:?}, smooth {s:?}");
    // The table steers until the cut-off (the coast after it is not steered).
    let cutoff = table.events.iter().find(|e| e.name == EventName::CutOff).expect("a cut-off").t_s;
    let reached = (0..100).filter(|&k| f64::from(k) * 2.0 < cutoff).count() as u64;
    assert!(t.accepted_steps >= reached, "a step ends on each of the {reached} points flown: {t:?}");
    // The steps the points force (2 s apart, where the program's are 3.6 s
    // long) are the whole extra cost: 599 evaluations against 313.
    assert!(t.rhs_evaluations as f64 <= 2.0 * s.rhs_evaluations as f64, "table {t:?}, smooth {s:?}");
}

#[test]
fn a_pitch_table_flight_converges_with_the_tolerance() {
    // A coarse table (8 points 25 s apart): against the flight at 1e-12,
    // the flight at 1e-9 is within its tolerance's reach.
    let coarse = zmap(Some((8, 25.0)), 1e-9);
    let fine = zmap(Some((8, 25.0)), 1e-12);
    let dm = (coarse.end_mass_kg - fine.end_mass_kg).abs() / fine.end_mass_kg;
    assert!(dm < 1e-7, "end mass {} against {} ({dm:e})", coarse.end_mass_kg, fine.end_mass_kg);
    assert!(coarse.solver.rejected_steps <= 3, "{:?}", coarse.solver);
}
