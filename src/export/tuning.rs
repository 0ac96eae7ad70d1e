//! The text of `ascent tune`'s tuning section: parameters, flights flown,
//! miss distances, and the answer — reached, or short by how much Δv and
//! payload.

use ascent_core::{tune::Shortfall, tune::ShortfallBasis, tune::Tuning, PathConstraint, PathStatus};
use std::fmt::Write;

/// A number to `digits` significant digits, without trailing zeros.
fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let exp = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - exp).max(0) as usize;
    let t = format!("{x:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// "short by … m/s of Δv (about … kg of payload), from the `flight`'s
/// final orbit": a shortfall in words (`tune`'s and `optimize`'s).
pub fn short_by(sh: &Shortfall, flight: &str) -> String {
    let from = match sh.basis {
        ShortfallBasis::FinalOrbit => format!("from the {flight}'s final orbit"),
        ShortfallBasis::EndState => format!("estimated from the {flight}'s end state"),
    };
    let payload = match sh.payload_kg {
        Some(p) => format!("about {} kg of payload", sig(p, 4)),
        None => "more than the whole payload".into(),
    };
    format!("short by {} m/s of Δv ({payload}), {from}", sig(sh.dv_m_s, 4))
}

/// A signed distance in m, `+93.8 m`.
fn signed_m(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1} m", x)
    } else {
        "open (no apoapsis)".into()
    }
}

/// A path constraint's name in the text.
pub(super) fn constraint_name(c: PathConstraint) -> &'static str {
    match c {
        PathConstraint::MaxQ => "max q",
        PathConstraint::MaxQAlpha => "max q*alpha",
        PathConstraint::MaxAcceleration => "max sensed acceleration",
        PathConstraint::MinAltitude => "min altitude after exit",
        PathConstraint::VerticalRise => "vertical rise",
    }
}

/// Which path constraints the chosen flight violates, or which are active.
fn path_line(s: &mut String, t: &Tuning) {
    let checks = &t.flight.path.checks;
    if checks.is_empty() {
        let _ = writeln!(s, "  path constraints: none on");
        return;
    }
    let named = |status: PathStatus| -> Vec<&str> {
        checks.iter().filter(|c| c.status == status).map(|c| constraint_name(c.constraint)).collect()
    };
    let violated = named(PathStatus::Violated);
    if !violated.is_empty() {
        let _ = writeln!(s, "  path constraints VIOLATED by the best flight found: {}", violated.join(", "));
        return;
    }
    let active = named(PathStatus::Active);
    let active = if active.is_empty() { "none".to_string() } else { active.join(", ") };
    let _ = writeln!(s, "  path constraints met ({} on); active at the result: {active}", checks.len());
}

/// The tuning section, appended after the flight's summary.
pub fn text(t: &Tuning) -> String {
    titled(t, "Tuning of the atmospheric phase", "refinement iterations")
}

/// [`text`] under another heading: a payload probe's optimisation is no
/// tune of the atmospheric phase.
pub fn titled(t: &Tuning, heading: &str, iterations: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n{heading}: {} flights flown, {} {iterations}", t.flights_flown, t.iterations);
    for p in &t.parameters {
        let _ = writeln!(
            s,
            "  {:<24} {:>14}   (searched {} … {})",
            p.name,
            sig(p.value, 8),
            sig(p.lower, 6),
            sig(p.upper, 6)
        );
    }
    let mut miss = format!(
        "  miss: apoapsis {}, periapsis {} (tolerance {} m)",
        signed_m(t.miss.apoapsis_m),
        signed_m(t.miss.periapsis_m),
        sig(t.tolerance_m, 6)
    );
    if let Some(i) = t.miss.inclination_deg {
        let _ = write!(miss, ", inclination {:+.3}°", i);
    }
    let _ = writeln!(s, "{miss}; impulsive Δv to the target apsides {} m/s", sig(t.miss.dv_m_s, 4));
    if !t.bounds.met {
        let mut over = Vec::new();
        let b = &t.bounds;
        if let (Some(limit), Some(q)) = (b.reject_q_pa, b.max_q_pa) {
            if q > limit {
                over.push(format!("max-Q {} kPa above --reject-q {} kPa", sig(q / 1e3, 4), sig(limit / 1e3, 4)));
            }
        }
        if let (Some(limit), Some(a)) = (b.reject_acceleration_g, b.peak_acceleration_g) {
            if a > limit {
                over.push(format!("peak acceleration {} g above --reject-accel {} g", sig(a, 4), sig(limit, 4)));
            }
        }
        if !over.is_empty() {
            let _ = writeln!(s, "  the best flight found exceeds a rejection bound: {}", over.join("; "));
        }
    }
    path_line(&mut s, t);
    match &t.shortfall {
        None => {
            let _ = writeln!(s, "  target reached, {} kg of propellant left", sig(t.propellant_left_kg, 6));
        }
        Some(sh) => {
            if sh.dv_m_s > 0.0 {
                let _ = writeln!(s, "  target unreachable: {}", short_by(sh, "best flight"));
            } else if t.bounds.met {
                let _ = writeln!(
                    s,
                    "  target not reached within tolerance: the propellant left ({} kg) would give the {} m/s still needed, but this sequence does not fly it",
                    sig(t.propellant_left_kg, 6),
                    sig(t.miss.dv_m_s, 4)
                );
            } else {
                let _ = writeln!(s, "  no flight within the bounds was found");
            }
        }
    }
    s
}
