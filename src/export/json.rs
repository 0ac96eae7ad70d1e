//! The JSON documents: a flight summary, a budget, a Δv split, and an error.
//! Field names carry their units and are a contract: add, never rename.

use ascent_core::estimate::budget::{Budget, DvSplit};
use ascent_core::flight::{Flight, Summary};
use ascent_core::mission::Mission;
use ascent_core::studies::tune::Tuning;
use ascent_core::vehicle::Vehicle;
use serde::Serialize;

/// The JSON summary of a flight: what was flown and what happened.
#[derive(Serialize)]
struct FlightSummary<'a> {
    vehicle: &'a str,
    source: &'a str,
    body: &'a str,
    rotation: bool,
    drag: bool,
    lift_off_mass_kg: f64,
    mission: &'a Mission,
    integrator: &'a str,
    rtol: f64,
    /// The outcome in plain words (worded here; the core's `outcome` is typed).
    outcome_description: &'static str,
    #[serde(flatten)]
    flight: &'a Flight,
    /// `ascent tune` only: how the flight was tuned.
    #[serde(skip_serializing_if = "Option::is_none")]
    tuning: Option<&'a Tuning>,
    /// Highlights, margins and the reasons of the outcome.
    summary: &'a Summary,
}

#[derive(Serialize)]
struct JsonBudget<'a> {
    source: &'a str,
    #[serde(flatten)]
    budget: &'a Budget,
}

#[derive(Serialize)]
struct JsonSplit<'a> {
    source: &'a str,
    vehicle: &'a str,
    #[serde(flatten)]
    split: &'a DvSplit,
}

/// One error as a JSON object. `kind` is `usage` (the command line),
/// `input` (a bad vehicle file, flag or mission: exit 2) or `failure`
/// (anything else: exit 1). Fields that do not apply are null.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ErrorObject {
    /// `usage`, `input` or `failure`.
    pub kind: &'static str,
    /// The file the error is in, as the user named it.
    pub file: Option<String>,
    /// 1-based line in that file.
    pub line: Option<usize>,
    /// 1-based column in that file.
    pub column: Option<usize>,
    /// The field (key or flag) at fault.
    pub field: Option<String>,
    /// The value at fault, as written.
    pub value: Option<String>,
    /// The whole message, as stderr would show it after `error: `.
    pub message: String,
}

fn pretty<T: Serialize>(v: &T) -> serde_json::Result<String> {
    let mut t = serde_json::to_string_pretty(v)?;
    t.push('\n');
    Ok(t)
}

/// The JSON summary of a flight, with its [`Summary`] (and `ascent tune`'s
/// `tuning` object when given).
#[allow(clippy::too_many_arguments)]
pub fn flight_summary(
    source: &str,
    vehicle: &Vehicle,
    mission: &Mission,
    integrator: &str,
    rtol: f64,
    flight: &Flight,
    summary: &Summary,
    tuning: Option<&Tuning>,
) -> serde_json::Result<String> {
    pretty(&FlightSummary {
        vehicle: &vehicle.name,
        source,
        body: &mission.body.name,
        rotation: mission.body.rotation_rate_rad_s != 0.0,
        drag: mission.drag,
        lift_off_mass_kg: vehicle.lift_off_mass(),
        mission,
        integrator,
        rtol,
        outcome_description: super::text::outcome_text(flight.outcome),
        flight,
        tuning,
        summary,
    })
}

/// The JSON of a budget.
pub fn budget(source: &str, budget: &Budget) -> serde_json::Result<String> {
    pretty(&JsonBudget { source, budget })
}

/// The JSON of an optimal Δv split.
pub fn dv_split(source: &str, vehicle: &str, split: &DvSplit) -> serde_json::Result<String> {
    pretty(&JsonSplit { source, vehicle, split })
}

/// The JSON of an error.
pub fn error(e: &ErrorObject) -> String {
    pretty(e).unwrap_or_else(|_| "{\"kind\": \"failure\", \"message\": \"cannot format the error\"}\n".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::file;
    use ascent_core::flight::{self, Highlights};
    use ascent_core::mission::{Options, Target};

    #[test]
    fn the_summary_reaches_the_json_beside_the_old_fields() {
        let f = file::load_str(file::ZMAP_TOML).unwrap();
        let mut m = f.mission.clone();
        m.target = Target::circular(2_000_000.0);
        let fl = flight::simulate(&f.vehicle, &m, &Options::default()).unwrap();
        let summary = Summary::new(&fl, &Highlights::of(&fl.samples));
        let text = flight_summary("zmap", &f.vehicle, &m, "dopri5", 1e-9, &fl, &summary, None).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["outcome"], serde_json::json!(fl.outcome));
        assert_eq!(v["outcome_description"], super::super::text::outcome_text(fl.outcome));
        let s = &v["summary"];
        assert_eq!(s["propellant_left_kg"].as_f64(), Some(fl.propellant_left_kg()));
        assert_eq!(s["highest_point"]["altitude_m"].as_f64(), summary.highest_point.map(|p| p.altitude_m));
        let reasons: Vec<&str> =
            s["reasons"].as_array().unwrap().iter().map(|r| r["reason"].as_str().unwrap()).collect();
        assert_eq!(reasons, ["losses", "highest-point", "apoapsis-short"]);
        assert!(s["against_target"].is_null());
    }
}
