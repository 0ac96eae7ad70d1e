//! The registry of the ascent programs: the guidance a vehicle file's
//! `[mission.guidance]` table names with its `program` key.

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
    Exponential {
        /// Time constant τ, s.
        tau_s: f64,
    },
    /// Vertical rise, a pitch-over "kick", then thrust along the velocity
    /// (surface-relative inside the atmosphere, inertial above it).
    GravityTurn {
        /// When the pitch-over starts.
        trigger: KickTrigger,
        /// Tilt from the vertical held until the velocity has turned as far, rad.
        kick_angle_rad: f64,
    },
    /// Pitch interpolated linearly in a table of (time s or altitude m, pitch rad),
    /// held constant beyond its ends.
    PitchTable {
        /// The table's abscissa.
        axis: TableAxis,
        /// (abscissa, pitch rad), abscissae strictly increasing.
        points: Vec<(f64, f64)>,
    },
}

impl Default for Guidance {
    fn default() -> Self {
        Guidance::Exponential { tau_s: 170.0 }
    }
}
