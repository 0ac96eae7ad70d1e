//! The optimisation section of `ascent optimize`: the optimum's final mass,
//! the initial guess's, the miss, the SQP's iterations and flights, in text
//! and as the JSON summary's `optimization` object.

use ascent_core::optimize::{Constraint, Optimum, SqpEnd};
use std::fmt::Write;

/// The SQP's end, in words.
fn end_words(e: SqpEnd) -> &'static str {
    match e {
        SqpEnd::Converged => "converged",
        SqpEnd::MaxIterations => "iteration limit reached",
        SqpEnd::LineSearch => "no further decrease along the search direction",
        SqpEnd::Subproblem => "the QP subproblem had no solution",
        SqpEnd::Infeasible => "the constraints are out of reach: the violation stopped falling",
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
    let mut relative = Vec::new();
    let mut angles = Vec::new();
    let mut path = Vec::new();
    for (kind, c) in o.constraint_kinds.iter().zip(&o.constraints) {
        match kind {
            Constraint::Energy => relative.push(format!("energy {c:+.2e}")),
            Constraint::SemiLatusRectum => relative.push(format!("semi-latus rectum {c:+.2e}")),
            Constraint::EccentricityRadial => relative.push(format!("eccentricity along r {c:+.2e}")),
            Constraint::EccentricityTransverse => relative.push(format!("eccentricity across r {c:+.2e}")),
            Constraint::Inclination => angles.push(format!("inclination {:+.2e}", c.to_degrees())),
            Constraint::Node => angles.push(format!("node {:+.2e}", c.to_degrees())),
            Constraint::PeriapsisArgument => angles.push(format!("argument of periapsis {:+.2e}", c.to_degrees())),
            Constraint::MaxQ => path.push(format!("max q {}", held(*c))),
            Constraint::MaxQAlpha => path.push(format!("max q·α {}", held(*c))),
            Constraint::MinAltitude => path.push(format!("lowest altitude after the exit {}", held(*c))),
        }
    }
    let _ = write!(t, "  constraints: {}", relative.join(", "));
    if !angles.is_empty() {
        let _ = write!(t, "; {} (deg)", angles.join(", "));
    }
    t.push('\n');
    if !path.is_empty() {
        let _ = writeln!(t, "  path constraints: {}", path.join(", "));
    }
    if let Some(p) = &o.parking_plane {
        let _ = write!(t, "  parking orbit: the plane turned {}", p.change.words());
        match p.other {
            Some(q) => {
                let how = if q.reached { "reached" } else { "not reached" };
                let _ = writeln!(t, ", chosen over turning it {} ({:.1} kg, {how})", q.change.words(), q.final_mass_kg);
            }
            None => t.push('\n'),
        }
    }
    if let Some(orbit) = &o.flight.final_orbit {
        let targeting = &o.mission.targeting;
        for (name, got, want) in [
            ("ascending node", orbit.ascending_node_deg, targeting.node_rad),
            ("argument of periapsis", orbit.argument_of_periapsis_deg, targeting.periapsis_argument_rad),
        ] {
            if let Some(w) = want {
                let _ = writeln!(t, "  {name} {got:.4} deg (target {:.4} deg)", w.to_degrees());
            }
        }
    }
    match o.shortfall.filter(|sh| sh.dv_m_s > 0.0) {
        _ if o.reached => t.push_str("  target reached\n"),
        Some(sh) => {
            let _ = writeln!(t, "  target not reached: {}", super::tuning::short_by(&sh, "optimum"));
        }
        None => t.push_str("  target not reached\n"),
    }
    t
}

/// A path constraint's state from its KS aggregate (≤ 0: held; near 0:
/// active).
fn held(ks: f64) -> &'static str {
    if ks > 1e-4 {
        "violated"
    } else if ks > -2e-2 {
        "active"
    } else {
        "inactive"
    }
}

/// The JSON object: the core's figures.
pub fn json(o: &Optimum) -> serde_json::Value {
    serde_json::to_value(o.figures()).unwrap_or(serde_json::Value::Null)
}
