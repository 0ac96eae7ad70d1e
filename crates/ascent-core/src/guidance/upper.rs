//! The seam of the vacuum phase's guidance (`[mission.upper]`, after the
//! open-loop ascent): what every mode answers, and the registry of the
//! modes, [`Upper`]. Each mode lives in its own module (`seed.rs`,
//! `closed_loop.rs`, `timed.rs`) and implements [`UpperLaw`]; this file lists them, and
//! is the one place that matches on [`Upper`]'s variants (besides the
//! sequencer's use of the closed loop's settings, `flight/closed_loop.rs`).
//!
//! Registering a mode: a variant below, and its arm in [`Upper::law`],
//! [`Upper::read`], [`Upper::ALL`] and [`Upper::registered`].

use super::law::{Caption, FileValue, Key, KeyError, Keys, LawError, Parameter};
use super::{ClosedLoop, Seed, Timed};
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
    /// The open-loop program flies every stage; the engines are cut at a
    /// given time after lift-off and the flight ends there (`timed.rs`).
    Timed(Timed),
}

impl Upper {
    /// The `mode` names of the registered modes, in the order messages list them.
    pub const ALL: [&'static str; 3] = ["seed", "closed-loop", "timed"];

    /// One value of each registered mode, in the order of [`Upper::ALL`].
    pub fn registered() -> Vec<Upper> {
        vec![Upper::Seed, Upper::ClosedLoop(ClosedLoop::default()), Upper::Timed(Timed { cutoff_s: 100.0 })]
    }

    /// The mode named `mode`, read from its keys; `None` for a name no mode
    /// is registered under.
    pub fn read(mode: &str, keys: &mut dyn Keys) -> Option<Result<Upper, KeyError>> {
        Some(match mode {
            "seed" => Seed::read(keys).map(|_| Upper::Seed),
            "closed-loop" => ClosedLoop::read(keys).map(Upper::ClosedLoop),
            "timed" => Timed::read(keys).map(Upper::Timed),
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
            Upper::Timed(t) => t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn each() -> Vec<Upper> {
        let mut v = Upper::registered();
        v.push(Upper::ClosedLoop(ClosedLoop {
            engage_altitude_m: Some(40e3),
            cycle_s: 2.0,
            cycle_fraction: 0.0,
            coast: true,
        }));
        v
    }

    #[test]
    fn every_mode_is_registered_under_the_name_its_json_carries() {
        let names: Vec<&str> = Upper::registered().iter().map(|u| u.law().mode()).collect();
        assert_eq!(names, Upper::ALL);
        for u in each() {
            let json = serde_json::to_value(u).unwrap();
            assert_eq!(json["mode"], u.law().mode());
            assert_eq!(Upper::named(u.law().mode()).map(|n| n.law().mode()), Some(u.law().mode()));
            u.law().validate().unwrap();
        }
        assert_eq!(serde_json::to_string(&Upper::Seed).unwrap(), r#"{"mode":"seed"}"#);
        assert_eq!(
            serde_json::to_string(&Upper::ClosedLoop(ClosedLoop::default())).unwrap(),
            r#"{"mode":"closed-loop","engage_altitude_m":null,"cycle_s":1.0,"cycle_fraction":0.1,"coast":false}"#
        );
        assert_eq!(
            serde_json::to_string(&Upper::Timed(Timed { cutoff_s: 250.5 })).unwrap(),
            r#"{"mode":"timed","cutoff_s":250.5}"#
        );
    }

    #[test]
    fn every_file_key_and_parameter_is_declared() {
        for u in each() {
            let law = u.law();
            let declared = |name: &str| law.keys().iter().any(|k| k.name == name);
            for (key, _) in law.file_keys().unwrap_or_default() {
                assert!(declared(key), "{} writes {key} it does not read", law.mode());
            }
            for p in law.parameters() {
                assert!(declared(&p.name), "{} has {} it does not read", law.mode(), p.name);
            }
        }
    }
}
