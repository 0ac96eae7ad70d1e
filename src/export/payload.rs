//! The text and JSON of `ascent payload`: the largest payload by flight, the
//! margin it leaves, the tuned flight's Δv and losses, and the budget's
//! estimate beside it with what the budget counts differently.

use super::text::{esc, estimate_note_text, user_name};
use super::tuning;
use ascent_core::payload::{Margin, PayloadMethod, PayloadSearch, Probe};
use ascent_core::tune::{Shortfall, ShortfallReason, Tuning};
use ascent_core::DeltaVBudget;
use ascent_core::Mission;
use ascent_core::PathStatus;
use serde::Serialize;
use std::fmt::Write;

/// The search's method as the text says it: the flight's adjective and the
/// probes' noun.
fn words(m: PayloadMethod) -> (&'static str, &'static str) {
    match m {
        PayloadMethod::Optimal => ("optimal", "optimisations"),
        PayloadMethod::Tune => ("tuned", "tunes"),
    }
}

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
    search: SearchWords<'a>,
    /// The tuned mission of the answer.
    mission: &'a Mission,
}

/// The core's [`PayloadSearch`], field for field in its order, with the
/// estimate's note worded by the binary (the core holds no prose;
/// `the_payload_json_is_the_cores_with_the_note_worded` checks that no field
/// is missing or extra).
#[derive(Serialize)]
struct SearchWords<'a> {
    method: PayloadMethod,
    reached: bool,
    payload_kg: f64,
    failed_kg: Option<f64>,
    resolution_kg: f64,
    converged: bool,
    monotone: bool,
    margin: &'a Margin,
    delta_v: &'a DeltaVBudget,
    shortfall: &'a Option<Shortfall>,
    tunes: usize,
    flights_flown: usize,
    estimate: EstimateWords<'a>,
    probes: &'a [Probe],
    tuning: &'a Tuning,
}

/// The core's `Estimate`, field for field, its note worded.
#[derive(Serialize)]
struct EstimateWords<'a> {
    #[serde(flatten)]
    numbers: EstimateNumbers<'a>,
    note: String,
}

/// The numbers of an [`Estimate`], in its order.
#[derive(Serialize)]
struct EstimateNumbers<'a> {
    payload_kg: Option<f64>,
    difference_kg: Option<f64>,
    difference_pct: Option<f64>,
    required_v_ch_m_s: Option<f64>,
    available_dv_m_s: Option<f64>,
    margin_m_s: Option<f64>,
    drag_included: bool,
    drag_loss_m_s: f64,
    eta_b: &'a Option<f64>,
}

impl<'a> SearchWords<'a> {
    fn of(p: &'a PayloadSearch) -> Self {
        let e = &p.estimate;
        SearchWords {
            method: p.method,
            reached: p.reached,
            payload_kg: p.payload_kg,
            failed_kg: p.failed_kg,
            resolution_kg: p.resolution_kg,
            converged: p.converged,
            monotone: p.monotone,
            margin: &p.margin,
            delta_v: &p.delta_v,
            shortfall: &p.shortfall,
            tunes: p.tunes,
            flights_flown: p.flights_flown,
            estimate: EstimateWords {
                numbers: EstimateNumbers {
                    payload_kg: e.payload_kg,
                    difference_kg: e.difference_kg,
                    difference_pct: e.difference_pct,
                    required_v_ch_m_s: e.required_v_ch_m_s,
                    available_dv_m_s: e.available_dv_m_s,
                    margin_m_s: e.margin_m_s,
                    drag_included: e.drag_included,
                    drag_loss_m_s: e.drag_loss_m_s,
                    eta_b: &e.eta_b,
                },
                note: estimate_note_text(e.note.as_ref()).into_owned(),
            },
            probes: &p.probes,
            tuning: &p.tuning,
        }
    }
}

/// The JSON of a payload search (`payload_kg` at the top level).
pub fn json(source: &str, vehicle: &str, mission: &Mission, search: &PayloadSearch) -> serde_json::Result<String> {
    super::json::pretty(&JsonPayload {
        source,
        vehicle,
        body: &mission.body.name,
        rotation: mission.body.rotation_rate_rad_s != 0.0,
        drag: mission.drag,
        target_periapsis_altitude_m: mission.target.periapsis_altitude_m,
        target_apoapsis_altitude_m: mission.target.apoapsis_altitude_m,
        search: SearchWords::of(search),
        mission: &search.tuning.mission,
    })
}

/// Why the empty vehicle's best flight is short: its Δv, or (when no Δv
/// is missing) the tolerance or the constraints it breaks, never a bare
/// 0 m/s.
fn shortfall_line(s: &mut String, sh: &Shortfall, t: &Tuning, method: PayloadMethod) {
    let best = match method {
        PayloadMethod::Optimal => "optimised",
        PayloadMethod::Tune => "tuned",
    };
    match sh.reason {
        ShortfallReason::DeltaV => {
            let _ = writeln!(
                s,
                "  shortfall of the empty vehicle's best {best} flight: {:.1} m/s of Δv{}",
                sh.dv_m_s,
                match sh.payload_kg {
                    Some(x) => format!(" (about {x:.1} kg of payload on the vehicle as loaded)"),
                    None => String::new(),
                }
            );
        }
        ShortfallReason::Tolerance => {
            let _ = writeln!(
                s,
                "  shortfall of the empty vehicle's best {best} flight: no Δv; its {:.1} kg of propellant left would give the {:.1} m/s still needed, but its flight ends outside the tolerance",
                t.propellant_left_kg, t.miss.dv_m_s
            );
        }
        ShortfallReason::Constraints => {
            let broken: Vec<&str> = t
                .flight
                .path
                .checks
                .iter()
                .filter(|c| c.status == PathStatus::Violated)
                .map(|c| tuning::constraint_name(c.constraint))
                .collect();
            let which = if broken.is_empty() { "a rejection bound".to_string() } else { broken.join(", ") };
            let _ = writeln!(
                s,
                "  shortfall of the empty vehicle's best {best} flight: no Δv is missing, but its flight breaks {which} (the Path block below)"
            );
        }
    }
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
            "  payload: {:.1} kg reaches the target with the {} ascent{failed} (resolution {:.1} kg{})",
            p.payload_kg,
            words(p.method).0,
            p.resolution_kg,
            if p.converged { "" } else { ", NOT converged: the --max-tunes limit ran out" }
        );
        let _ = writeln!(
            s,
            "  margin: {:.1} kg of propellant left, {:.1} m/s of Δv to spare (about {:.1} kg more payload)",
            p.margin.propellant_left_kg, p.margin.dv_to_spare_m_s, p.margin.payload_equivalent_kg
        );
        if p.margin.payload_equivalent_kg > p.resolution_kg {
            let why = if p.converged {
                "yet the heavier probes failed: their ascents did not converge, the vehicle did not run dry"
            } else {
                "the search stopped at --max-tunes"
            };
            let _ = writeln!(
                s,
                "  NOT the largest payload: its flight leaves more than the resolution's worth of propellant; {why}"
            );
        }
    } else {
        let _ = writeln!(s, "  payload: 0 kg — the target is unreachable even without payload");
        if let Some(sh) = &p.shortfall {
            shortfall_line(&mut s, sh, &p.tuning, p.method);
        }
    }
    let _ = writeln!(s, "  search: {} {}, {} flights flown", p.tunes, words(p.method).1, p.flights_flown);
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
        if p.reached { words(p.method).0 } else { "empty vehicle's best" },
        d.ideal_m_s,
        d.speed_change_m_s,
        d.gravity_loss_m_s,
        d.drag_loss_m_s,
        d.steering_loss_m_s,
        d.residual_m_s
    );
    s.push_str(&estimate_text(p));
    s.push_str(&match p.method {
        PayloadMethod::Optimal => {
            tuning::titled(&p.tuning, "The optimal ascent flown (its pitch table)", "SQP iterations")
        }
        PayloadMethod::Tune => tuning::text(&p.tuning),
    });
    super::text::path_block(&mut s, &p.tuning.flight.path);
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
            let _ = writeln!(s, "  no largest payload: {}", estimate_note_text(e.note.as_ref()));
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

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::payload::{payload, PayloadOptions};

    /// Every key of `v` and below, as dotted paths (array items by index).
    fn keys(v: &serde_json::Value, at: &str, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let p = format!("{at}.{k}");
                    out.push(p.clone());
                    keys(x, &p, out);
                }
            }
            serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| keys(x, &format!("{at}[{i}]"), out)),
            _ => {}
        }
    }

    #[test]
    fn the_payload_json_is_the_cores_with_the_note_worded() {
        let f = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
        let options = PayloadOptions { max_tunes: 3, ..PayloadOptions::default() };
        let p = payload(&f.vehicle, &f.mission, &options).unwrap();
        let core = serde_json::to_value(&p).unwrap();
        let ours: serde_json::Value =
            serde_json::from_value(serde_json::to_value(SearchWords::of(&p)).unwrap()).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        keys(&core, "", &mut a);
        keys(&ours, "", &mut b);
        // The core's typed note is an object or null; ours is its words.
        a.retain(|k| !k.starts_with(".estimate.note."));
        assert_eq!(a, b);
        assert_eq!(ours["estimate"]["note"], estimate_note_text(p.estimate.note.as_ref()).as_ref());
        assert_eq!(core["payload_kg"], ours["payload_kg"]);
    }

    #[test]
    fn the_notes_are_worded_as_before_they_were_typed() {
        use ascent_core::budget::PayloadNote;
        use ascent_core::payload::EstimateNote;
        assert_eq!(estimate_note_text(None), "");
        let n = EstimateNote::Budget(PayloadNote::NegativeMargin(-12.345));
        assert_eq!(estimate_note_text(Some(&n)), "even without payload the margin is negative (-12.3 m/s)");
        let n = EstimateNote::Budget(PayloadNote::NoLiftOff);
        assert_eq!(estimate_note_text(Some(&n)), "cannot lift off even without payload (W_s <= 1)");
    }
}
