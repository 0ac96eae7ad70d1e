//! The error type of orbit/: its own, so that the orbital mechanics (a floor
//! below the estimators, the flight and the dynamics) imports nothing above
//! it. The estimators convert it into theirs (`From<OrbitError> for
//! EstimateError`, variant for variant, same messages).

use thiserror::Error;

/// Why an orbit could not be worked out: a state that has none (the first
/// three), or an input of the conic and Kepler functions out of its domain.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum OrbitError {
    /// μ must be positive and finite.
    #[error("gravitational parameter {mu} m³/s² must be positive and finite")]
    BadMu {
        /// The value given.
        mu: f64,
    },
    /// The position is at the centre or not finite.
    #[error("position of magnitude {r_m} m has no orbit (zero or not finite)")]
    BadPosition {
        /// |r|.
        r_m: f64,
    },
    /// The velocity is not finite.
    #[error("velocity of magnitude {v_m_s} m/s is not finite")]
    BadVelocity {
        /// |v|.
        v_m_s: f64,
    },
    /// An input (or an intermediate result) was NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Name of the quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input that must be strictly positive was zero or negative.
    #[error("{what} must be positive, got {value}")]
    NonPositive {
        /// Name of the quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input that must be non-negative was negative.
    #[error("{what} must be non-negative, got {value}")]
    Negative {
        /// Name of the quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input lies outside its admissible range.
    #[error("{what} = {value} is out of range (expected {expected})")]
    OutOfRange {
        /// Name of the quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// The admissible range.
        expected: &'static str,
    },
    /// An iterative solver (Kepler's equation) hit its iteration cap.
    #[error("{what}: no convergence after {iterations} iterations (residual {residual})")]
    NoConvergence {
        /// Which solver.
        what: &'static str,
        /// Iterations performed.
        iterations: u32,
        /// Last residual.
        residual: f64,
    },
}

/// Result type of the conic and Kepler functions.
pub type Result<T> = std::result::Result<T, OrbitError>;

/// Checks that `value` is finite.
pub(super) fn finite(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(OrbitError::NonFinite { what, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(super) fn positive(what: &'static str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(OrbitError::NonPositive { what, value })
    }
}

/// Checks that `value` is finite and non-negative.
pub(super) fn non_negative(what: &'static str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(OrbitError::Negative { what, value })
    }
}
