//! The gravity field of the central body, queried at a position.
//!
//! The equations of motion ([`crate::dynamics`]) ask a [`Gravity`] for the
//! acceleration at r; today's field is the point mass's inverse square
//! −μ·r/|r|³ ([`InverseSquare`], S0-3, S0-4). A new field (J2, say) is a new
//! type implementing [`Gravity`]; the integrator and the right-hand side do
//! not change. The Keplerian quantities (apsides, energy, the cut-off
//! events) use the field's central term [`Gravity::mu`].
//!
//! **Units:** positions in m (body-centred inertial frame), accelerations in m/s².

use crate::vector::Vec3;

/// A gravity field.
///
/// Queried on the hot path (every right-hand-side evaluation): the
/// implementations are small `Copy` values dispatched statically.
///
/// ```
/// use ascent_core::{Gravity, InverseSquare};
/// use ascent_core::Vec3;
/// let g = InverseSquare { mu_m3_s2: 3.986_004_418e14 };
/// let r = Vec3::new(6.371e6, 0.0, 0.0);
/// let a = g.acceleration(&r, 1.0 / r.norm());
/// assert!((a.x + 9.820).abs() < 1e-3 && a.y == 0.0 && a.z == 0.0); // toward the centre
/// ```
pub trait Gravity {
    /// The central term's gravitational parameter μ, m³/s².
    fn mu(&self) -> f64;

    /// The gravitational acceleration at `r`, m/s²; `inv_rn` is 1/|r|,
    /// worked out once by the caller.
    fn acceleration(&self, r: &Vec3, inv_rn: f64) -> Vec3;
}

/// The field of a point mass (or a spherical body): −μ·r/|r|³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseSquare {
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
}

impl Gravity for InverseSquare {
    #[inline]
    fn mu(&self) -> f64 {
        self.mu_m3_s2
    }

    #[inline]
    fn acceleration(&self, r: &Vec3, inv_rn: f64) -> Vec3 {
        r * (-self.mu_m3_s2 * (inv_rn * inv_rn * inv_rn))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_square_points_down_with_mu_over_r_squared() {
        let g = InverseSquare { mu_m3_s2: 3.986004418e14 };
        let r = Vec3::new(0.0, 7.0e6, 0.0);
        let a = g.acceleration(&r, 1.0 / 7.0e6);
        assert!(a.x == 0.0 && a.z == 0.0 && a.y < 0.0);
        assert!((a.norm() - 3.986004418e14 / 49.0e12).abs() < 1e-12);
        assert_eq!(g.mu(), 3.986004418e14);
    }
}
