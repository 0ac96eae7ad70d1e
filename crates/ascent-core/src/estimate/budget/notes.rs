//! Why a part of the budget is what it is, as typed reasons: the binary
//! words them (the core holds no prose).

use super::super::EstimateError;

/// What the budget's margin compares, or why there is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarginNote {
    /// The available Δv (first phase at the mean of the sea-level and vacuum
    /// exhaust velocities, later phases in vacuum) minus the required V_ch.
    AvailableMinusRequired,
    /// The vehicle cannot lift off: its start overload `w_s` is ≤ 1.
    CannotLiftOff {
        /// The start overload W_s (S2-4.11).
        w_s: f64,
    },
}

/// Why there is no S2-5.30 staging comparison.
#[derive(Debug, Clone, PartialEq)]
pub enum StagingNote {
    /// The vehicle carries no payload; the optimum is sized for a payload > 0.
    NoPayload,
    /// The optimum cannot be sized (beyond the stages' velocity limit, or
    /// not finite).
    CannotBeSized(EstimateError),
}

/// Why the drag loss was included or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DragNote {
    /// Drag is off in the mission.
    Off,
    /// There is no atmosphere at the pad.
    NoAtmosphere,
    /// The vehicle has no drag area (no drag coefficient or no area).
    NoDragArea,
    /// Included: the vertical climb through the dense layers at the
    /// lift-off mass (S2-4.22…4.27).
    VerticalClimb,
}

/// What the rotation correction did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationNote {
    /// The body does not rotate.
    Off,
    /// A launch from a pole: the surface does not move.
    Pole,
    /// A saving (a prograde launch).
    Saving,
    /// A penalty (a retrograde launch).
    Penalty,
}
