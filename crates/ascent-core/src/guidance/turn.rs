//! The ascent's choice of steering law, and the gravity turn's modes.
//!
//! A gravity turn rises vertically, pitches over to a fixed angle at a kick
//! speed or altitude, and, once the flight-path angle has come down to that
//! pitch, follows the velocity (air-relative inside the atmosphere, inertial
//! above it). Each switch is a located event of the flight.

use super::Guidance;
use super::Steer;
use std::f64::consts::FRAC_PI_2;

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
    match guidance {
        Guidance::Exponential { tau_s } => Steer::Exponential(*tau_s),
        Guidance::PitchTable { axis, points } => Steer::Table(*axis, points.as_slice()),
        Guidance::GravityTurn { kick_angle_rad, .. } => match turn {
            TurnMode::Vertical => Steer::Vertical,
            TurnMode::PitchOver => Steer::FixedPitch(FRAC_PI_2 - kick_angle_rad),
            TurnMode::Follow => {
                if inside_atmosphere || !has_atmosphere {
                    Steer::SurfacePrograde
                } else {
                    Steer::Prograde
                }
            }
        },
    }
}
