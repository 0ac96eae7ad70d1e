//! The seam of the ascent programs: what every guidance law answers, so
//! that the sequencer, the validation, the tuner, the sweep and the writers
//! ask the law instead of matching on the program.
//!
//! Adding a law: one module under `guidance/` with a type implementing
//! [`Law`], and one line in `program.rs` (the registry).

use super::{Steer, TurnMode};
use crate::check::Problem;

/// A parameter of a law, in the unit its vehicle-file key names
/// (`kick_angle_deg` in degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The key, relative to `[mission.guidance]` (`tau_s`, `points[3].pitch_deg`).
    pub name: String,
    /// Its value, in the key's unit.
    pub value: f64,
}

/// The range a tuner searches for one parameter, in the key's unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Tunable {
    /// The key, relative to `[mission.guidance]`.
    pub name: String,
    /// Smallest value searched.
    pub lower: f64,
    /// Largest value searched.
    pub upper: f64,
    /// Searched on a log scale (a relative knife edge).
    pub log: bool,
}

/// A value of a law's vehicle-file key, as a writer writes it.
#[derive(Debug, Clone, PartialEq)]
pub enum FileValue {
    /// A number in the key's unit.
    Number(f64),
    /// An angle, rad (a `_deg` key: the writer writes the degrees whose
    /// conversion gives back these very radians).
    Radians(f64),
    /// A word (`by = "altitude"`).
    Word(&'static str),
    /// A table of `[x, angle_deg]` pairs, the angles in rad.
    AngleTable(Vec<(f64, f64)>),
}

/// What the tuner knows of the vehicle and the site, for the laws' ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuneContext {
    /// Burn time of the first group from the pad, s (positive, finite).
    pub first_burn_s: f64,
    /// Altitude of the pad, m.
    pub pad_altitude_m: f64,
}

/// A value of a law out of its range: the key (relative to
/// `[mission.guidance]`), the value in the key's unit and the reason.
#[derive(Debug, Clone, PartialEq)]
pub enum LawError {
    /// One value out of range.
    OutOfRange {
        /// The key, relative to the mission (`guidance.tau_s`).
        field: &'static str,
        /// The value, in the key's unit.
        value: f64,
        /// What it must be.
        problem: Problem,
    },
    /// A bad point of a table (0-based index), and why.
    BadPoint {
        /// 0-based index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A malformed table as a whole.
    BadTable(String),
}

/// The variable an event of a law watches, rising or falling through a
/// value. The flight turns it into a located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Watch {
    /// Surface-relative speed rising through this value, m/s.
    SurfaceSpeedUp(f64),
    /// Altitude rising through this value, m.
    AltitudeUp(f64),
    /// Flight-path angle falling through this value, rad.
    FlightPathAngleDown(f64),
    /// Time since lift-off reaching this value, s.
    SinceLiftoff(f64),
}

/// What an event of a law means to the flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cue {
    /// The gravity turn's pitch-over starts (`TurnMode::Vertical` → `PitchOver`).
    Kick,
    /// The velocity has turned to the kick pitch (`PitchOver` → `Follow`).
    CaughtUp,
    /// A breakpoint of a table (the steering's slope changes).
    TableBreak,
}

/// Where the flight is when it asks a law for its next event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    /// The gravity turn's phase the flight is in.
    pub turn: TurnMode,
    /// Time since lift-off, s.
    pub since_liftoff_s: f64,
    /// Altitude above the reference sphere, m.
    pub altitude_m: f64,
}

/// An ascent guidance law: the open-loop program flown from the pad to the
/// engine cut-off (or to the closed loop's engage).
pub trait Law {
    /// The file's `program` key (`gravity-turn`), also the JSON's.
    fn program(&self) -> &'static str;

    /// The keys of `[mission.guidance]` the law reads, besides `program`.
    fn keys(&self) -> &'static [&'static str];

    /// Keys of [`Law::keys`] of which the law takes exactly one (the gravity
    /// turn's kick trigger, `kick_speed_m_s` or `kick_altitude_m`): numbers
    /// even when this value of the law has no such parameter.
    fn alternatives(&self) -> &'static [&'static str] {
        &[]
    }

    /// The steering law in force in gravity-turn mode `turn` (laws without
    /// modes ignore it); `inside_atmosphere` picks air-relative over
    /// inertial following (`has_atmosphere` false: inertial is the same).
    fn steer(&self, turn: TurnMode, inside_atmosphere: bool, has_atmosphere: bool) -> Steer<'_>;

    /// The next event the law wants located, from `now`.
    fn next_event(&self, now: &Moment) -> Option<(Watch, Cue)> {
        let _ = now;
        None
    }

    /// Whether the law's kick is already due on the pad at `pad_altitude_m`
    /// (the flight starts in `TurnMode::PitchOver`).
    fn kicked_on_the_pad(&self, pad_altitude_m: f64) -> bool {
        let _ = pad_altitude_m;
        false
    }

    /// Breakpoints the law adds to the flight (sizes its segment limit).
    fn breakpoints(&self) -> usize {
        0
    }

    /// Check the law's values against their ranges.
    fn validate(&self) -> Result<(), LawError>;

    /// Every parameter with its value, in the keys' units (what the file
    /// writer writes, a sweep reads and the text shows).
    fn parameters(&self) -> Vec<Parameter>;

    /// The `[mission.guidance]` keys that write the law back to a vehicle
    /// file (after `program`), in the order they are written.
    fn file_keys(&self) -> Vec<(&'static str, FileValue)>;

    /// Set parameter `name` to `value` (in the key's unit); `false` when the
    /// law has no such parameter (the value is left as it was).
    fn set(&mut self, name: &str, value: f64) -> bool;

    /// The parameter `name`, in its key's unit, if the law has it.
    fn get(&self, name: &str) -> Option<f64> {
        self.parameters().into_iter().find(|p| p.name == name).map(|p| p.value)
    }

    /// The parameters a tuner moves, with their ranges.
    fn tunables(&self, ctx: &TuneContext) -> Vec<Tunable>;

    /// The abscissae of a table law's knots, one per tunable (a tuner scans
    /// a one-parameter family over a long table instead of every knot).
    fn knots(&self) -> Option<Vec<f64>> {
        None
    }
}

/// Shared range checks of the laws, in the words of every other rule.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), LawError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(LawError::OutOfRange { field, value, problem: Problem::NotPositive })
    }
}

pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), LawError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(LawError::OutOfRange { field, value, problem: Problem::Negative })
    }
}

pub(crate) fn check(ok: bool, field: &'static str, value: f64, reason: &str) -> Result<(), LawError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(LawError::OutOfRange { field, value, problem: Problem::Rule(reason.into()) })
    }
}
