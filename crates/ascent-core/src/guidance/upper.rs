//! The seam of the vacuum phase's guidance (`[mission.upper]`, after the
//! open-loop ascent): what every mode answers, and the registry of the
//! modes, [`Upper`]. Each mode lives in its own module (`seed.rs`,
//! `closed_loop.rs`) and implements [`UpperLaw`]; this file lists them, and
//! is the one place that matches on [`Upper`]'s variants (besides the
//! sequencer's use of the closed loop's settings, `flight/closed_loop.rs`).
//!
//! Registering a mode: a variant below, and its arm in [`Upper::law`],
//! [`Upper::read`], [`Upper::ALL`] and [`Upper::registered`].

use super::law::{Caption, FileValue, Key, KeyError, Keys, LawError, Parameter};
use super::{ClosedLoop, Seed};
use serde::Serialize;

/// A guidance mode of the vacuum phase.
pub trait UpperLaw {
    /// The file's `mode` key (`closed-loop`), also the JSON's.
    fn mode(&self) -> &'static str;

    /// The keys of `[mission.upper]` the mode reads, besides `mode`.
    fn keys(&self) -> &'static [Key];

    /// Check the mode's values against their ranges.
    fn validate(&self) -> Result<(), LawError>;

    /// Every parameter with its value, in the keys' units.
    fn parameters(&self) -> Vec<Parameter>;

    /// The `[mission.upper]` keys that write the mode back to a vehicle file
    /// (after `mode`), in the order they are written; `None` when the mode
    /// is the default and the table is left out.
    fn file_keys(&self) -> Option<Vec<(&'static str, FileValue)>>;

    /// The text summary's line for the mode; `None`: no line (the seed's sequence).
    fn caption(&self) -> Option<Vec<Caption>>;
}

/// The guidance of the vacuum phase, after the open-loop ascent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(tag = "mode", rename_all = "kebab-case")]
pub enum Upper {
    /// The seed's sequence: cut-off when the apoapsis reaches the target,
    /// coast, circularise at apoapsis.
    #[default]
    Seed,
    /// Closed-loop guidance to the target apsides and inclination in one
    /// burn over every remaining stage (`guidance/peg.rs`).
    ClosedLoop(ClosedLoop),
}

impl Upper {
    /// The `mode` names of the registered modes, in the order messages list them.
    pub const ALL: [&'static str; 2] = ["seed", "closed-loop"];

    /// One value of each registered mode, in the order of [`Upper::ALL`].
    pub fn registered() -> Vec<Upper> {
        vec![Upper::Seed, Upper::ClosedLoop(ClosedLoop::default())]
    }

    /// The mode named `mode`, read from its keys; `None` for a name no mode
    /// is registered under.
    pub fn read(mode: &str, keys: &mut dyn Keys) -> Option<Result<Upper, KeyError>> {
        Some(match mode {
            "seed" => Seed::read(keys).map(|_| Upper::Seed),
            "closed-loop" => ClosedLoop::read(keys).map(Upper::ClosedLoop),
            _ => return None,
        })
    }

    /// The registered mode named `mode` with its defaults.
    pub fn named(mode: &str) -> Option<Upper> {
        Upper::registered().into_iter().find(|u| u.law().mode() == mode)
    }

    /// The mode, to ask.
    pub fn law(&self) -> &dyn UpperLaw {
        match self {
            Upper::Seed => &Seed,
            Upper::ClosedLoop(c) => c,
        }
    }
}
