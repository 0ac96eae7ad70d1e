//! Textbook estimators of seed 002 (Nesterenko, KhAI 2009).
//!
//! S. Yu. Nesterenko, *Estimating the parameters of rocket systems for orbit
//! insertion and impulsive inter-orbit manoeuvres* (KhAI, 2009). Equation
//! numbers of the book are cited as `(S2-x.y)`.
//!
//! All quantities are SI inside: m, s, kg, m/s, m/s², m³/s² (gravitational
//! parameter `K`, called `mu` in argument names), radians for angles. Every
//! fallible function returns [`Result`] with [`EstimateError`]; no function of
//! this module panics on any input.
//!
//! # Contents
//!
//! * [`tsiolkovsky`] — rocket equation ΔV = V_e·ln(m_s/m_f) (S2-1.9),
//!   Tsiolkovsky number Z (S2-1.10, 1.16), propellant mass, thrust and mass
//!   flow (S2-1.11, 1.13), combined specific impulse of several flows
//!   (S2-1.14), burn time.
//! * [`crate::orbit`] (once `estimate::twobody`) — circular, parabolic and hyperbolic-excess speeds
//!   (S2-2.35, 2.38, 2.43), conic geometry from apsides (S2-2.25…2.27),
//!   speeds on a conic (S2-2.28…2.30), period (S2-2.50), Kepler's equation
//!   for elliptic (S2-2.46…2.49), hyperbolic (S2-2.51…2.54) and parabolic
//!   (S2-2.55) motion in both directions, anomaly conversions.
//! * [`impulsive`] — circular→parabolic impulse (S2-3.3), finite-thrust
//!   correction (S2-3.12), Hohmann transfer (S2-3.13…3.18).
//! * [`gravity_turn`] — start overload (S2-4.11), ballistic efficiency and
//!   turn radius approximations (S2-4.15, 4.16) and bounds (S2-4.13, 4.14),
//!   characteristic velocity to a circular orbit (S2-4.9), launch to an
//!   elliptical orbit (S2-4.17…4.19), and the reference table 4.1.
//! * [`rotation`] — saving from the rotation of the body (S2-4.20, 4.21),
//!   generalised to a launch latitude.
//! * [`drag`] — barometric atmosphere (S2-4.25, 4.26) and drag-loss estimate
//!   (S2-4.22…4.27).
//! * [`multistage`] — structural parameter (S2-5.5), single-stage ratios and
//!   limit (S2-5.6…5.10), stage masses (S2-5.16…5.29) and the optimal split of
//!   ΔV between stages (S2-5.30).
//! * [`budget`] — all of the above combined for one vehicle and one target:
//!   the Δv of each burn phase (the staging walk of [`crate::staging`] from
//!   the pad), the V_ch the target needs, the margin, the largest payload,
//!   and the S2-5.30 split against the actual staging (`ascent budget`).
//!
//! # Book errata found while implementing
//!
//! * (S2-4.19) prints the two correction terms with the square root over the
//!   whole term; the physically right expression is the sum of (S2-4.17) and
//!   (S2-4.18) added to (S2-4.9). See [`gravity_turn::launch_to_ellipse`].
//! * (S2-4.21) lacks a factor 2: the pericentre speed is
//!   √(2KA/((A+P)P)). See [`rotation::pericentre_speed`].
//! * (S2-5.27…5.29) lack a factor 1/Z_i when the product runs from n = i. See
//!   [`multistage`].
//! * (S2-4.14) refers to "(5.12)", meaning (S2-4.12); (S2-5.20) sums from
//!   n = i where n = 1 is meant.

use thiserror::Error;

pub mod budget;
pub mod drag;
pub mod gravity_turn;
pub mod impulsive;
pub mod multistage;
pub mod rotation;
pub mod tsiolkovsky;

/// Gravitational constant as given in the book, m³·s⁻²·kg⁻¹ (S2-2.2).
pub const GRAVITATIONAL_CONSTANT_BOOK: f64 = 6.672e-11;

/// Earth's gravitational parameter used for table 4.1 of the book, m³/s².
pub const EARTH_MU_BOOK_M3_S2: f64 = 3.986e14;

/// Earth's mean radius used for table 4.1 of the book, m.
pub const EARTH_RADIUS_BOOK_M: f64 = 6.371e6;

/// Result type of this module.
pub type Result<T> = std::result::Result<T, EstimateError>;

/// Errors of the estimators. Every variant carries the offending value(s).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EstimateError {
    /// The vehicle breaks one of its rules (`Vehicle::validate`, the one home of them).
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
    /// The mission breaks one of its rules (`Mission::validate_for_estimate`).
    #[error(transparent)]
    Mission(#[from] crate::mission::MissionError),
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
        /// Human-readable admissible range.
        expected: &'static str,
    },
    /// A demanded value reaches or exceeds what the system can deliver
    /// (e.g. ΔV ≥ I_s·ln s, Z ≥ s).
    #[error("{what} = {value} reaches or exceeds the limit {limit}")]
    BeyondLimit {
        /// Name of the quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// The limit it must stay below.
        limit: f64,
    },
    /// Start overload W_s ≤ 1: thrust does not exceed weight, no lift-off.
    #[error("start overload W_s = {w_s} <= 1: the vehicle cannot lift off")]
    CannotLiftOff {
        /// The offending start overload.
        w_s: f64,
    },
    /// The requested inclination is below the launch latitude and cannot be
    /// reached by a direct launch.
    #[error("inclination {inclination_rad} rad is below launch latitude {latitude_rad} rad")]
    InclinationUnreachable {
        /// Requested inclination, rad.
        inclination_rad: f64,
        /// Launch latitude, rad.
        latitude_rad: f64,
    },
    /// An iterative solver hit its iteration cap.
    #[error("{what}: no convergence after {iterations} iterations (residual {residual})")]
    NoConvergence {
        /// Which solver.
        what: &'static str,
        /// Iterations performed.
        iterations: u32,
        /// Last residual.
        residual: f64,
    },
    /// A list input was empty.
    #[error("{what} must not be empty")]
    Empty {
        /// Name of the list.
        what: &'static str,
    },
    /// A state that has no orbit (from [`crate::orbit`]; its domain errors
    /// become the variants above of the same names).
    #[error(transparent)]
    Orbit(crate::orbit::OrbitError),
    /// Two list inputs that must have the same length differ.
    #[error("{what}: lengths differ ({left} vs {right})")]
    LengthMismatch {
        /// Names of the lists.
        what: &'static str,
        /// Length of the first list.
        left: usize,
        /// Length of the second list.
        right: usize,
    },
}

impl From<crate::orbit::OrbitError> for EstimateError {
    /// Variant for variant: an estimator's error reads and matches the same
    /// whether its check failed here or in orbit/.
    fn from(e: crate::orbit::OrbitError) -> Self {
        use crate::orbit::OrbitError as O;
        match e {
            O::NonFinite { what, value } => EstimateError::NonFinite { what, value },
            O::NonPositive { what, value } => EstimateError::NonPositive { what, value },
            O::Negative { what, value } => EstimateError::Negative { what, value },
            O::OutOfRange { what, value, expected } => EstimateError::OutOfRange { what, value, expected },
            O::NoConvergence { what, iterations, residual } => {
                EstimateError::NoConvergence { what, iterations, residual }
            }
            state @ (O::BadMu { .. } | O::BadPosition { .. } | O::BadVelocity { .. }) => EstimateError::Orbit(state),
        }
    }
}

/// Bisection to machine precision on [lo, hi], keeping `below(lo)` true and
/// `below(hi)` false; returns the final bracket. Shared by the searches of
/// [`multistage`] and [`budget`].
pub(crate) fn bisect(
    what: &'static str,
    mut lo: f64,
    mut hi: f64,
    mut below: impl FnMut(f64) -> Result<bool>,
) -> Result<(f64, f64)> {
    // Halving a float bracket reaches adjacent floats in ~1100 steps at most.
    const MAX_BISECTIONS: u32 = 2000;
    for _ in 0..MAX_BISECTIONS {
        let mid = lo + 0.5 * (hi - lo);
        if mid <= lo || mid >= hi {
            return Ok((lo, hi));
        }
        if below(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Err(EstimateError::NoConvergence { what, iterations: MAX_BISECTIONS, residual: hi - lo })
}

/// Checks that `value` is finite.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(EstimateError::NonFinite { what, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(EstimateError::NonPositive { what, value })
    }
}

/// Checks that `value` is finite and non-negative.
pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(EstimateError::Negative { what, value })
    }
}

#[cfg(test)]
mod tests {
    use super::EstimateError;
    use crate::orbit::{self, OrbitError};

    #[test]
    fn orbit_errors_become_the_estimators_variant_for_variant() {
        // orbit/ answers in its own type; an estimator's `?` turns each into
        // the EstimateError of the same name and message it always gave.
        let cases = [
            orbit::circular_speed(-1.0, 7e6).unwrap_err(),
            orbit::circular_speed(f64::NAN, 7e6).unwrap_err(),
            orbit::eccentric_anomaly(1.5, 1.0).unwrap_err(),
            orbit::Conic::from_apsides(7e6, -1.0).unwrap_err(),
        ];
        for e in cases {
            let converted = EstimateError::from(e);
            assert_eq!(converted.to_string(), e.to_string(), "{e:?}");
            let same_kind = matches!(
                (e, &converted),
                (OrbitError::NonFinite { .. }, EstimateError::NonFinite { .. })
                    | (OrbitError::NonPositive { .. }, EstimateError::NonPositive { .. })
                    | (OrbitError::Negative { .. }, EstimateError::Negative { .. })
                    | (OrbitError::OutOfRange { .. }, EstimateError::OutOfRange { .. })
            );
            assert!(same_kind, "{e:?} became {converted:?}");
        }
        let stateless = OrbitError::BadMu { mu: 0.0 };
        assert_eq!(EstimateError::from(stateless), EstimateError::Orbit(stateless));
        assert_eq!(EstimateError::from(stateless).to_string(), stateless.to_string());
    }
}
