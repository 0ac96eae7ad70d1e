//! The timed cut-off of the vacuum phase (`[mission.upper] mode = "timed"`,
//! `cutoff_s`): the open-loop program flies every stage, the engines are cut
//! at a given time after lift-off and the flight ends there (or earlier, when
//! the propellant runs out). The optimiser's cut-off (`studies/optimize/`):
//! the optimal steering table and the moment the last burn stops, flown by
//! `simulate` as they were optimised. The flight's side is the
//! `TimedCutoff` event (`flight/events.rs`, `flight/handlers.rs`).

use super::law::{check, positive, Caption, FileValue, Key, KeyError, Keys, LawError, Parameter};
use super::upper::UpperLaw;
use serde::Serialize;

/// Settings of the timed cut-off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timed {
    /// Cut-off time after lift-off, s.
    pub cutoff_s: f64,
}

impl Timed {
    /// The mode from its keys: `cutoff_s`, which it needs.
    pub fn read(keys: &mut dyn Keys) -> Result<Timed, KeyError> {
        Ok(Timed { cutoff_s: keys.number("cutoff_s").ok_or(KeyError::Missing("cutoff_s"))? })
    }
}

impl UpperLaw for Timed {
    fn mode(&self) -> &'static str {
        "timed"
    }

    fn keys(&self) -> &'static [Key] {
        const KEYS: [Key; 1] = [Key::number("cutoff_s")];
        &KEYS
    }

    fn validate(&self) -> Result<(), LawError> {
        positive("upper.cutoff_s", self.cutoff_s)?;
        check(self.cutoff_s < 1e7, "upper.cutoff_s", self.cutoff_s, "must be below 1e7 s")
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![Parameter { name: "cutoff_s".into(), value: self.cutoff_s }]
    }

    fn file_keys(&self) -> Option<Vec<(&'static str, FileValue)>> {
        Some(vec![("cutoff_s", FileValue::Number(self.cutoff_s))])
    }

    fn caption(&self) -> Option<Vec<Caption>> {
        Some(vec![
            Caption::Text("engines cut at "),
            Caption::Fixed(self.cutoff_s, 2),
            Caption::Text(" s after lift-off"),
        ])
    }
}
