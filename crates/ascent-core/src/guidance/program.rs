//! The registry of the ascent programs: the guidance a vehicle file's
//! `[mission.guidance]` table names with its `program` key. Each law lives
//! in its own module and implements [`Law`]; this file lists them, and is
//! the one place that matches on [`Guidance`]'s variants (static dispatch on
//! the hot path, `Clone`/`PartialEq`/`Serialize` for the mission).
//!
//! Registering a law: a variant below, and its arm in [`Guidance::law`],
//! [`Guidance::law_mut`], [`Guidance::steer`], [`Guidance::read`],
//! [`Guidance::ALL`] and [`Guidance::registered`]. The file's parser, the
//! schema, the sweep, the tuner and the writers then take it from here.

use super::law::{KeyError, Keys, Law};
use super::{Exponential, GravityTurn, PitchTable};
use serde::Serialize;

/// What starts the pitch-over of a gravity turn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum KickTrigger {
    /// Surface-relative speed, m/s.
    Speed(f64),
    /// Altitude, m.
    Altitude(f64),
}

/// The variable a pitch table is indexed by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TableAxis {
    /// Time since lift-off, s.
    Time,
    /// Altitude, m.
    Altitude,
}

/// The ascent guidance: where the thrust points until engine cut-off.
///
/// Pitch is the angle of the thrust above the local horizontal, in the launch
/// plane (the plane through the body's centre containing the launch azimuth).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "program", rename_all = "kebab-case")]
pub enum Guidance {
    /// Seed 000's program α(t) = (π/2)·exp(−t/τ) (S0-10).
    Exponential(Exponential),
    /// Vertical rise, a pitch-over "kick", then thrust along the velocity.
    GravityTurn(GravityTurn),
    /// Pitch interpolated linearly in a table, held constant beyond its ends.
    PitchTable(PitchTable),
}

impl Default for Guidance {
    fn default() -> Self {
        Guidance::Exponential(Exponential::default())
    }
}

impl Guidance {
    /// The `program` names of the registered laws, in the order messages list them.
    pub const ALL: [&'static str; 3] = ["exponential", "gravity-turn", "pitch-table"];

    /// One value of each registered law, in the order of [`Guidance::ALL`]
    /// (the vehicle-file schema asks them their keys).
    pub fn registered() -> Vec<Guidance> {
        vec![
            Guidance::Exponential(Exponential::default()),
            Guidance::GravityTurn(GravityTurn::default()),
            Guidance::PitchTable(PitchTable { axis: TableAxis::Time, points: Vec::new() }),
        ]
    }

    /// The law named `program`, read from its keys ([`Keys`]); `None` for
    /// a name no law is registered under.
    pub fn read(program: &str, keys: &mut dyn Keys) -> Option<Result<Guidance, KeyError>> {
        Some(match program {
            "exponential" => Exponential::read(keys).map(Guidance::Exponential),
            "gravity-turn" => GravityTurn::read(keys).map(Guidance::GravityTurn),
            "pitch-table" => PitchTable::read(keys).map(Guidance::PitchTable),
            _ => return None,
        })
    }

    /// The registered law named `program` with its defaults (what
    /// [`Guidance::registered`] lists).
    pub fn named(program: &str) -> Option<Guidance> {
        Guidance::registered().into_iter().find(|g| g.law().program() == program)
    }

    /// Become `base` again, keeping this value's allocation when both are
    /// the same law (a sweep restores its mission before every flight).
    pub fn reset_to(&mut self, base: &Guidance) {
        match (self, base) {
            (Guidance::PitchTable(a), Guidance::PitchTable(b)) => {
                a.axis = b.axis;
                a.points.clone_from(&b.points);
            }
            (this, _) => this.clone_from(base),
        }
    }

    /// The law, to ask.
    pub fn law(&self) -> &dyn Law {
        match self {
            Guidance::Exponential(l) => l,
            Guidance::GravityTurn(l) => l,
            Guidance::PitchTable(l) => l,
        }
    }

    /// The law's steering in gravity-turn mode `turn` ([`Law::steer`]),
    /// dispatched statically: the flight asks at every segment.
    pub fn steer(&self, turn: super::TurnMode, inside_atmosphere: bool, has_atmosphere: bool) -> super::Steer<'_> {
        match self {
            Guidance::Exponential(l) => l.steer(turn, inside_atmosphere, has_atmosphere),
            Guidance::GravityTurn(l) => l.steer(turn, inside_atmosphere, has_atmosphere),
            Guidance::PitchTable(l) => l.steer(turn, inside_atmosphere, has_atmosphere),
        }
    }

    /// The law, to change its parameters.
    pub fn law_mut(&mut self) -> &mut dyn Law {
        match self {
            Guidance::Exponential(l) => l,
            Guidance::GravityTurn(l) => l,
            Guidance::PitchTable(l) => l,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One value of every registered law.
    fn each() -> Vec<Guidance> {
        vec![
            Guidance::default(),
            Guidance::GravityTurn(GravityTurn::default()),
            Guidance::GravityTurn(GravityTurn { trigger: KickTrigger::Altitude(900.0), kick_angle_rad: 0.1 }),
            Guidance::PitchTable(PitchTable { axis: TableAxis::Time, points: vec![(0.0, 1.5), (60.0, 0.5)] }),
        ]
    }

    #[test]
    fn every_law_is_registered_under_the_program_name_its_json_carries() {
        let mut seen = Vec::new();
        for g in each() {
            let name = g.law().program();
            assert!(Guidance::ALL.contains(&name), "{name} is not listed in Guidance::ALL");
            let json = serde_json::to_value(&g).unwrap();
            assert_eq!(json["program"], name);
            seen.push(name);
        }
        for name in Guidance::ALL {
            assert!(seen.contains(&name), "{name} has no value in this test");
        }
    }

    #[test]
    fn every_parameter_reads_back_what_was_set_and_unknown_names_are_refused() {
        for mut g in each() {
            let before = g.clone();
            assert!(!g.law_mut().set("no_such_key", 1.0));
            assert_eq!(g, before);
            for p in before.law().parameters() {
                assert_eq!(g.law().get(&p.name), Some(p.value), "{}", p.name);
                assert!(g.law_mut().set(&p.name, p.value + 1.0), "{}", p.name);
                let got = g.law().get(&p.name).unwrap();
                assert!((got - (p.value + 1.0)).abs() < 1e-9, "{}: {got}", p.name);
            }
            g.law().validate().unwrap();
        }
    }

    #[test]
    fn every_tunable_is_a_parameter_and_every_file_key_is_declared() {
        let ctx = crate::guidance::law::TuneContext { first_burn_s: 100.0, pad_altitude_m: 0.0 };
        for g in each() {
            let law = g.law();
            for t in law.tunables(&ctx) {
                assert!(law.get(&t.name).is_some(), "{} tunes {} it does not have", law.program(), t.name);
                assert!(t.lower < t.upper);
            }
            for (key, _) in law.file_keys() {
                assert!(law.keys().iter().any(|k| k.name == key), "{} writes {key} it does not read", law.program());
            }
        }
    }

    #[test]
    fn the_kick_is_the_gravity_turns_alone() {
        use super::super::law::{Cue, Moment};
        use super::super::TurnMode;
        let now = Moment { turn: TurnMode::Vertical, since_liftoff_s: 0.0, altitude_m: 0.0 };
        for g in each() {
            let kick = matches!(g.law().next_event(&now), Some((_, Cue::Kick)));
            assert_eq!(kick, g.law().program() == "gravity-turn");
        }
    }
}
