//! The optimisation section of `ascent optimize`: the optimum's final mass,
//! the initial guess's, the miss, the SQP's iterations and flights, in text
//! and as the JSON summary's `optimization` object.

use ascent_core::{optimize::Optimum, optimize::SqpEnd};
use serde_json::json;
use std::fmt::Write;

/// The SQP's end, in words.
fn end_words(e: SqpEnd) -> &'static str {
    match e {
        SqpEnd::Converged => "converged",
        SqpEnd::MaxIterations => "iteration limit reached",
        SqpEnd::LineSearch => "no further decrease along the search direction",
        SqpEnd::Subproblem => "the QP subproblem had no solution",
    }
}

/// The SQP's end as a JSON word.
fn end_key(e: SqpEnd) -> &'static str {
    match e {
        SqpEnd::Converged => "converged",
        SqpEnd::MaxIterations => "max-iterations",
        SqpEnd::LineSearch => "line-search",
        SqpEnd::Subproblem => "subproblem",
    }
}

/// The text section.
pub fn text(o: &Optimum) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "\nOptimisation (direct shooting, SQP)");
    let _ = writeln!(
        t,
        "  final mass {:.3} kg (initial guess, the tuned closed loop: {:.1} kg)",
        o.flight.end_mass_kg, o.initial_mass_kg
    );
    let _ = writeln!(
        t,
        "  {}: {} iterations, {} flights (+ {} for the initial guess's tune)",
        end_words(o.sqp.end),
        o.sqp.iterations,
        o.sqp.evaluations,
        o.tune_flights
    );
    if let [rp, energy, ..] = o.constraints.as_slice() {
        let _ = writeln!(t, "  constraints: periapsis {rp:+.2e}, energy {energy:+.2e} (relative)");
    }
    let _ = writeln!(t, "  {}", if o.reached { "target reached" } else { "target not reached" });
    t
}

/// The JSON object.
pub fn json(o: &Optimum) -> serde_json::Value {
    json!({
        "final_mass_kg": o.flight.end_mass_kg,
        "initial_guess_mass_kg": o.initial_mass_kg,
        "end": end_key(o.sqp.end),
        "iterations": o.sqp.iterations,
        "flights": o.sqp.evaluations,
        "tune_flights": o.tune_flights,
        "constraints": o.constraints,
        "reached": o.reached,
    })
}
