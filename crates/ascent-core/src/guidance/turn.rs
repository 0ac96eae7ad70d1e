//! The ascent's choice of steering law, and the gravity turn's modes (the
//! law itself is `gravity_turn.rs`).

use super::Guidance;
use super::Steer;

/// The phase of a gravity turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurnMode {
    /// Rising vertically until the kick.
    Vertical,
    /// Held at the kick pitch until the flight-path angle comes down to it.
    PitchOver,
    /// Following the velocity.
    Follow,
}

/// The steering law of the powered ascent for `guidance` in gravity-turn mode
/// `turn`; `inside_atmosphere` picks air-relative over inertial following
/// (`has_atmosphere` false: there is no air to follow, inertial is the same).
pub fn ascent_steer(guidance: &Guidance, turn: TurnMode, inside_atmosphere: bool, has_atmosphere: bool) -> Steer<'_> {
    guidance.steer(turn, inside_atmosphere, has_atmosphere)
}
