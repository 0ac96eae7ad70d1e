//! The text and JSON of `ascent payload`: the largest payload by flight, the
//! margin it leaves, the tuned flight's Δv and losses, and the budget's
//! estimate beside it with what the budget counts differently.

use super::text::{esc, user_name};
use super::tuning;
use ascent_core::payload::PayloadSearch;
use ascent_core::Mission;
use serde::Serialize;
use std::fmt::Write;

/// A number with `decimals` decimals, or `n/a`.
fn opt(x: Option<f64>, decimals: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "n/a".into(),
    }
}

/// The JSON object of `ascent payload`.
#[derive(Serialize)]
struct JsonPayload<'a> {
    source: &'a str,
    vehicle: &'a str,
    body: &'a str,
    rotation: bool,
    drag: bool,
    target_periapsis_altitude_m: f64,
    target_apoapsis_altitude_m: f64,
    #[serde(flatten)]
    search: &'a PayloadSearch,
    /// The tuned mission of the answer.
    mission: &'a Mission,
}

/// The JSON of a payload search (`payload_kg` at the top level).
pub fn json(source: &str, vehicle: &str, mission: &Mission, search: &PayloadSearch) -> serde_json::Result<String> {
    let mut t = serde_json::to_string_pretty(&JsonPayload {
        source,
        vehicle,
        body: &mission.body.name,
        rotation: mission.body.rotation_rate_rad_s != 0.0,
        drag: mission.drag,
        target_periapsis_altitude_m: mission.target.periapsis_altitude_m,
        target_apoapsis_altitude_m: mission.target.apoapsis_altitude_m,
        search,
        mission: &search.tuning.mission,
    })?;
    t.push('\n');
    Ok(t)
}

/// The text of a payload search.
pub fn text(source: &str, vehicle: &str, mission: &Mission, p: &PayloadSearch) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Largest payload by flight: {} ({})", user_name(vehicle), esc(source));
    let _ = writeln!(
        s,
        "  body {}, rotation {}, drag {}; target {:.1} x {:.1} km",
        user_name(&mission.body.name),
        if mission.body.rotation_rate_rad_s != 0.0 { "on" } else { "off" },
        if mission.drag { "on" } else { "off" },
        mission.target.periapsis_altitude_m / 1e3,
        mission.target.apoapsis_altitude_m / 1e3
    );
    if p.reached {
        let failed = match p.failed_kg {
            Some(f) => format!("; {f:.1} kg does not"),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "  payload: {:.1} kg reaches the target with the tuned ascent{failed} (resolution {:.1} kg{})",
            p.payload_kg,
            p.resolution_kg,
            if p.converged { "" } else { ", NOT converged: the tune limit ran out" }
        );
        let _ = writeln!(
            s,
            "  margin: {:.1} kg of propellant left, {:.1} m/s of Δv to spare (about {:.1} kg more payload)",
            p.margin.propellant_left_kg, p.margin.dv_to_spare_m_s, p.margin.payload_equivalent_kg
        );
    } else {
        let _ = writeln!(s, "  payload: 0 kg — the target is unreachable even without payload");
        if let Some(sh) = &p.shortfall {
            let _ = writeln!(
                s,
                "  shortfall of the empty vehicle's best tuned flight: {:.1} m/s of Δv{}",
                sh.dv_m_s,
                match sh.payload_kg {
                    Some(x) => format!(" (about {x:.1} kg of payload on the vehicle as loaded)"),
                    None => String::new(),
                }
            );
        }
    }
    let _ = writeln!(s, "  search: {} tunes, {} flights flown", p.tunes, p.flights_flown);
    if !p.monotone {
        let _ = writeln!(
            s,
            "  note: the tunes were not monotone in the payload (a heavier one reached or a lighter one failed); \
             this is the edge nearest the start"
        );
    }
    let d = &p.delta_v;
    let _ = writeln!(
        s,
        "\nThe {} flight's Δv (m/s): ideal {:.1} = speed change {:.1} + gravity loss {:.1} + drag loss {:.1} + steering loss {:.1} (residual {:.2})",
        if p.reached { "tuned" } else { "empty vehicle's best" },
        d.ideal_m_s,
        d.speed_change_m_s,
        d.gravity_loss_m_s,
        d.drag_loss_m_s,
        d.steering_loss_m_s,
        d.residual_m_s
    );
    s.push_str(&estimate_text(p));
    s.push_str(&tuning::text(&p.tuning));
    s
}

/// The payload search's comparison with the budget's estimate: the
/// estimate, and what the budget counts differently from the flight.
fn estimate_text(p: &PayloadSearch) -> String {
    let mut s = String::new();
    let d = &p.delta_v;
    let e = &p.estimate;
    let _ = writeln!(s, "\nThe budget's estimate (`ascent budget`, textbook estimators):");
    match e.payload_kg {
        Some(est) => {
            let _ = writeln!(
                s,
                "  largest payload {est:.1} kg; flown − estimate = {:+.1} kg ({}%)",
                e.difference_kg.unwrap_or(f64::NAN),
                e.difference_pct.map_or("n/a".into(), |x| format!("{x:+.1} "))
            );
        }
        None => {
            let _ = writeln!(s, "  no largest payload: {}", e.note);
        }
    }
    if let Some(m) = e.margin_m_s {
        let _ = writeln!(
            s,
            "  with the flown payload the budget has {} m/s available (effective) against {} m/s required: margin {:+.1} m/s, where the flight left {:.1} m/s",
            opt(e.available_dv_m_s, 1),
            opt(e.required_v_ch_m_s, 1),
            m,
            p.margin.dv_to_spare_m_s
        );
        let gap = m - p.margin.dv_to_spare_m_s;
        let _ = writeln!(
            s,
            "  so the budget is {:.1} m/s {} than this flight. What it counts differently:",
            gap.abs(),
            if gap >= 0.0 { "more optimistic" } else { "more pessimistic" }
        );
    } else {
        let _ = writeln!(s, "  What the budget counts differently from the flight:");
    }
    let _ = writeln!(
        s,
        "  - gravity: the book's gravity turn at a constant thrust acceleration (W_s, η_b = {}; S2-4.11, 4.15); a weak upper stage \
         burns longer than that model assumes (optimistic), a stage that accelerates harder than W_s less (pessimistic); the flight's gravity loss is {:.1} m/s",
        opt(e.eta_b, 3),
        d.gravity_loss_m_s
    );
    let _ = writeln!(
        s,
        "  - drag: {}; the flight's drag loss is {:.1} m/s",
        if e.drag_included {
            format!("the work Q_a of S2-4.27 (an exponential atmosphere's estimate), {:.1} m/s", e.drag_loss_m_s)
        } else {
            "none (drag off or no atmosphere)".to_string()
        },
        d.drag_loss_m_s
    );
    let _ = writeln!(
        s,
        "  - steering: none (the turn is taken as ideal); the flight's steering loss is {:.1} m/s",
        d.steering_loss_m_s
    );
    let _ = writeln!(
        s,
        "  - thrust: the first burn phase at the mean of its sea-level and vacuum exhaust velocities, later ones in vacuum; \
         the flight's thrust follows the ambient pressure and the throttle limits"
    );
    let _ = writeln!(
        s,
        "  - the orbit: the burns onto the target ellipse are impulsive with the finite-thrust factor (S2-3.12); \
         the flight flies its program and its circularisation burn, judged within the tune's tolerance"
    );
    s
}
