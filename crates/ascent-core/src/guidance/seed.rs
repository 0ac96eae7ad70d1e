//! The seed's vacuum phase (`[mission.upper] mode = "seed"`, the default):
//! cut-off when the apoapsis reaches the target, coast, circularise at
//! apoapsis (`flight/circularise.rs`). It has no keys.

use super::law::{Caption, FileValue, Key, KeyError, Keys, LawError, Parameter};
use super::upper::UpperLaw;

/// The seed's sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Seed;

impl Seed {
    /// The mode from its keys (it has none).
    pub fn read(_keys: &mut dyn Keys) -> Result<Seed, KeyError> {
        Ok(Seed)
    }
}

impl UpperLaw for Seed {
    fn mode(&self) -> &'static str {
        "seed"
    }

    fn keys(&self) -> &'static [Key] {
        &[]
    }

    fn validate(&self) -> Result<(), LawError> {
        Ok(())
    }

    fn parameters(&self) -> Vec<Parameter> {
        Vec::new()
    }

    fn file_keys(&self) -> Option<Vec<(&'static str, FileValue)>> {
        None
    }

    fn caption(&self) -> Option<Vec<Caption>> {
        None
    }
}
