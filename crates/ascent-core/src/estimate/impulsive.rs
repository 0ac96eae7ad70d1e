//! Impulsive manoeuvres and the Hohmann transfer (S2-3.1…3.18).

use std::f64::consts::{PI, SQRT_2};

use super::{finite, positive, Result};
use crate::orbit::circular_speed;

/// Exact coefficient of the finite-thrust correction (S2-3.12),
/// ((31 − 12·ln 2)·√2 − 32) / (48·(√2 − 1)) = 0.003899…, printed as 0.0039
/// in the book.
pub const FINITE_THRUST_COEFFICIENT: f64 = 0.003_899_091_303_451_067;

/// Impulse to leave a circular orbit of radius `r0_m` on a parabola with
/// unlimited thrust: ΔV∞ = V_II − V_I = (√2 − 1)·√(K/r0) (S2-3.1…3.3).
///
/// Units: `mu` m³/s², `r0_m` m, result m/s.
///
/// Errors: non-positive or non-finite inputs.
pub fn escape_delta_v(mu: f64, r0_m: f64) -> Result<f64> {
    Ok((SQRT_2 - 1.0) * circular_speed(mu, r0_m)?)
}

/// Finite-thrust factor V_ch/V_ch∞ ≈ 1 + 0.0039·(g0/w_t)² (S2-3.12).
///
/// `local_gravity_m_s2` is g0 = K/r0², the gravitational acceleration on the
/// initial circular orbit (from (S2-3.10): V0² = K/r0 = g0·r0), and
/// `thrust_acceleration_m_s2` is the reactive acceleration w_t = F_t/m
/// (S2-1.31), taken as constant during the burn. The approximation is a
/// small-(g0/w_t) expansion for a burn starting at local circular speed: the
/// book quotes < 0.4 % at w_t = g0 and ≈ 1.5 % at w_t = 0.5·g0; it is not
/// meant for thrust accelerations much below g0.
///
/// Units: accelerations m/s², result dimensionless (≥ 1).
///
/// Errors: non-positive or non-finite inputs.
pub fn finite_thrust_factor(local_gravity_m_s2: f64, thrust_acceleration_m_s2: f64) -> Result<f64> {
    positive("local gravity", local_gravity_m_s2)?;
    positive("thrust acceleration", thrust_acceleration_m_s2)?;
    let q = local_gravity_m_s2 / thrust_acceleration_m_s2;
    finite("finite-thrust factor", 1.0 + FINITE_THRUST_COEFFICIENT * q * q)
}

/// Characteristic velocity of the circular→parabolic escape from radius
/// `r0_m` with a finite constant thrust acceleration: (S2-3.3) times the
/// factor of (S2-3.12) with g0 = K/r0².
///
/// Units: `mu` m³/s², `r0_m` m, acceleration m/s², result m/s.
///
/// Errors: non-positive or non-finite inputs.
pub fn escape_delta_v_finite_thrust(mu: f64, r0_m: f64, thrust_acceleration_m_s2: f64) -> Result<f64> {
    let dv = escape_delta_v(mu, r0_m)?;
    let g0 = mu / (r0_m * r0_m);
    Ok(dv * finite_thrust_factor(g0, thrust_acceleration_m_s2)?)
}

/// Result of a Hohmann transfer between two circular orbits (S2-3.13…3.18).
/// Burn magnitudes are characteristic velocities (always ≥ 0); for a
/// descending transfer (r1 > r2) the first burn is at the transfer
/// apocentre and the second at its pericentre.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hohmann {
    /// Radius of the departure circular orbit, m.
    pub r_departure_m: f64,
    /// Radius of the arrival circular orbit, m.
    pub r_arrival_m: f64,
    /// Semi-major axis of the transfer ellipse a = (R_min + R_max)/2, m (S2-3.13).
    pub transfer_semi_major_axis_m: f64,
    /// Transfer-orbit speed at its pericentre R_min, m/s (S2-3.14).
    pub v_pericentre_m_s: f64,
    /// Transfer-orbit speed at its apocentre R_max, m/s (S2-3.15).
    pub v_apocentre_m_s: f64,
    /// Circular speed on the departure orbit, m/s.
    pub v_circular_departure_m_s: f64,
    /// Circular speed on the arrival orbit, m/s.
    pub v_circular_arrival_m_s: f64,
    /// First (departure) burn, m/s (S2-3.16 when ascending).
    pub dv1_m_s: f64,
    /// Second (arrival) burn, m/s (S2-3.17 when ascending).
    pub dv2_m_s: f64,
    /// Total characteristic velocity, m/s (S2-3.18).
    pub dv_total_m_s: f64,
    /// Transfer time, half the period of the transfer ellipse, s (S2-2.50).
    pub transfer_time_s: f64,
}

/// Hohmann transfer from a circular orbit of radius `r1_m` to one of radius
/// `r2_m` (either direction) (S2-3.13…3.18, time from (S2-2.50)).
///
/// Units: `mu` m³/s², radii m; fields as suffixed.
///
/// Errors: non-positive or non-finite inputs.
///
/// ```
/// use ascent_core::impulsive::hohmann;
/// let (mu, r1, r2) = (3.986_004_418e14, 6.678e6, 4.2164e7); // LEO to GEO
/// let h = hohmann(mu, r1, r2)?;
/// let a: f64 = (r1 + r2) / 2.0;
/// let v = |r: f64| (mu * (2.0 / r - 1.0 / a)).sqrt(); // vis-viva on the transfer
/// let dv = (v(r1) - (mu / r1).sqrt()) + ((mu / r2).sqrt() - v(r2));
/// assert!((h.dv_total_m_s - dv).abs() < 1e-6 && (h.dv_total_m_s - 3893.0).abs() < 5.0);
/// assert!((h.transfer_time_s - std::f64::consts::PI * (a.powi(3) / mu).sqrt()).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn hohmann(mu: f64, r1_m: f64, r2_m: f64) -> Result<Hohmann> {
    positive("gravitational parameter", mu)?;
    positive("departure radius", r1_m)?;
    positive("arrival radius", r2_m)?;
    let (r_min, r_max) = if r1_m <= r2_m { (r1_m, r2_m) } else { (r2_m, r1_m) };
    let sum = r_min + r_max;
    let a = 0.5 * sum;
    // (S2-3.14, 3.15), written to avoid overflow of K·R.
    let v_p = ((2.0 * mu / r_min) * (r_max / sum)).sqrt();
    let v_a = ((2.0 * mu / r_max) * (r_min / sum)).sqrt();
    let vc_min = circular_speed(mu, r_min)?;
    let vc_max = circular_speed(mu, r_max)?;
    let burn_p = v_p - vc_min; // (S2-3.16)
    let burn_a = vc_max - v_a; // (S2-3.17)
    let (dv1, dv2, vc1, vc2) =
        if r1_m <= r2_m { (burn_p, burn_a, vc_min, vc_max) } else { (burn_a, burn_p, vc_max, vc_min) };
    let transfer_time = PI * a * (a / mu).sqrt();
    let h = Hohmann {
        r_departure_m: r1_m,
        r_arrival_m: r2_m,
        transfer_semi_major_axis_m: a,
        v_pericentre_m_s: v_p,
        v_apocentre_m_s: v_a,
        v_circular_departure_m_s: vc1,
        v_circular_arrival_m_s: vc2,
        dv1_m_s: dv1.max(0.0),
        dv2_m_s: dv2.max(0.0),
        dv_total_m_s: dv1.max(0.0) + dv2.max(0.0),
        transfer_time_s: transfer_time,
    };
    for (what, v) in [
        ("transfer semi-major axis", h.transfer_semi_major_axis_m),
        ("transfer speed", h.v_pericentre_m_s),
        ("transfer speed", h.v_apocentre_m_s),
        ("transfer time", h.transfer_time_s),
    ] {
        finite(what, v)?;
    }
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::{parabolic_speed, vis_viva_speed};
    use approx::assert_relative_eq;

    const MU: f64 = 3.986e14;

    #[test]
    fn escape_impulse() {
        let r = 6.571e6;
        let dv = escape_delta_v(MU, r).unwrap();
        assert_relative_eq!(dv, parabolic_speed(MU, r).unwrap() - circular_speed(MU, r).unwrap(), max_relative = 1e-14);
        // Book: error of the impulsive estimate < 0.4 % at w_t = g0 and a bit
        // over 1.5 % at w_t = 0.5 g0.
        let g0 = MU / (r * r);
        let f1 = finite_thrust_factor(g0, g0).unwrap();
        let f05 = finite_thrust_factor(g0, 0.5 * g0).unwrap();
        assert!(f1 - 1.0 < 0.004 && f1 > 1.0);
        assert!(f05 - 1.0 > 0.015 && f05 - 1.0 < 0.016);
        assert_relative_eq!(FINITE_THRUST_COEFFICIENT, 0.0039, max_relative = 0.001);
        let ln2 = 2f64.ln();
        assert_relative_eq!(
            FINITE_THRUST_COEFFICIENT,
            ((31.0 - 12.0 * ln2) * SQRT_2 - 32.0) / (48.0 * (SQRT_2 - 1.0)),
            max_relative = 1e-12
        );
        assert_relative_eq!(escape_delta_v_finite_thrust(MU, r, g0).unwrap(), dv * f1, max_relative = 1e-15);
    }

    #[test]
    fn hohmann_identities() {
        let (r1, r2) = (6.571e6, 4.2164e7);
        let h = hohmann(MU, r1, r2).unwrap();
        let a = h.transfer_semi_major_axis_m;
        assert_relative_eq!(a, 0.5 * (r1 + r2), max_relative = 1e-15);
        // Vis-viva energy and angular momentum of the transfer ellipse.
        assert_relative_eq!(h.v_pericentre_m_s, vis_viva_speed(MU, r1, a).unwrap(), max_relative = 1e-12);
        assert_relative_eq!(h.v_apocentre_m_s, vis_viva_speed(MU, r2, a).unwrap(), max_relative = 1e-12);
        assert_relative_eq!(0.5 * h.v_pericentre_m_s.powi(2) - MU / r1, -MU / (2.0 * a), max_relative = 1e-12);
        assert_relative_eq!(h.v_pericentre_m_s * r1, h.v_apocentre_m_s * r2, max_relative = 1e-12);
        assert_relative_eq!(h.dv1_m_s, h.v_pericentre_m_s - (MU / r1).sqrt(), max_relative = 1e-12);
        assert_relative_eq!(h.dv2_m_s, (MU / r2).sqrt() - h.v_apocentre_m_s, max_relative = 1e-12);
        assert_relative_eq!(h.dv_total_m_s, h.dv1_m_s + h.dv2_m_s, max_relative = 1e-15);
        assert_relative_eq!(h.transfer_time_s, 0.5 * crate::orbit::period(MU, a).unwrap(), max_relative = 1e-12);
        // 200 km LEO → GEO: the textbook ≈ 3.93 km/s in ≈ 5.3 h.
        assert!((h.dv_total_m_s - 3935.0).abs() < 10.0, "{}", h.dv_total_m_s);
        assert!((h.transfer_time_s / 3600.0 - 5.3).abs() < 0.1);
        // Round trip: the way down costs the same, burns swapped.
        let d = hohmann(MU, r2, r1).unwrap();
        assert_relative_eq!(d.dv1_m_s, h.dv2_m_s, max_relative = 1e-12);
        assert_relative_eq!(d.dv2_m_s, h.dv1_m_s, max_relative = 1e-12);
        assert_relative_eq!(d.dv_total_m_s, h.dv_total_m_s, max_relative = 1e-12);
        assert_relative_eq!(d.transfer_time_s, h.transfer_time_s, max_relative = 1e-12);
        // Same orbit: nothing to do.
        let z = hohmann(MU, r1, r1).unwrap();
        assert!(z.dv_total_m_s.abs() < 1e-9);
    }

    #[test]
    fn bad_inputs_are_errors() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(escape_delta_v(bad, 7e6).is_err());
            assert!(escape_delta_v(MU, bad).is_err());
            assert!(finite_thrust_factor(bad, 1.0).is_err());
            assert!(finite_thrust_factor(1.0, bad).is_err());
            assert!(escape_delta_v_finite_thrust(MU, 7e6, bad).is_err());
            assert!(hohmann(bad, 7e6, 8e6).is_err());
            assert!(hohmann(MU, bad, 8e6).is_err());
            assert!(hohmann(MU, 7e6, bad).is_err());
        }
    }
}
