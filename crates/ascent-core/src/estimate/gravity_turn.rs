//! Gravity-turn launch to orbit (S2-4.1…4.19) and the book's table 4.1.
//!
//! In a gravity turn the thrust stays along the velocity and the path turns
//! from vertical to horizontal by gravity alone. With the ballistic
//! efficiency η_b = 2∫V·dV_ch / V_ch² (S2-4.8) the characteristic velocity to
//! a circular orbit of radius R is (S2-4.9). For a constant thrust
//! acceleration w, i.e. constant start overload W_s = w·R0²/K (S2-4.11), the
//! book fits its numerical results (table 4.1) by (S2-4.15) for η_b and
//! (S2-4.16) for the radius R at which local circular speed is reached.

use super::{finite, non_negative, positive, EstimateError, Result};

/// Start overload (thrust-to-weight at lift-off) W_s = w·R0²/K (S2-4.11),
/// where w is the thrust acceleration at the start.
///
/// Units: `thrust_acceleration_m_s2` m/s², `mu` m³/s², `r0_m` m; result
/// dimensionless.
///
/// Errors: non-positive or non-finite inputs.
pub fn start_overload(thrust_acceleration_m_s2: f64, mu: f64, r0_m: f64) -> Result<f64> {
    positive("thrust acceleration", thrust_acceleration_m_s2)?;
    positive("gravitational parameter", mu)?;
    positive("body radius", r0_m)?;
    finite("start overload", thrust_acceleration_m_s2 * (r0_m / mu) * r0_m)
}

fn check_lift_off(w_s: f64) -> Result<f64> {
    finite("start overload", w_s)?;
    if w_s > 1.0 {
        Ok(w_s)
    } else {
        Err(EstimateError::CannotLiftOff { w_s })
    }
}

/// Bounds on the ballistic efficiency: vertical-climb value 1 − 1/W_s
/// (S2-4.13, from (S2-4.10)) and horizontal-flight value 1 (S2-4.14, from
/// (S2-4.12); the book misprints the reference as "(5.12)"). Returns
/// `(lower, upper)`.
///
/// Units: dimensionless.
///
/// Errors: `CannotLiftOff` for W_s ≤ 1, non-finite W_s.
pub fn ballistic_efficiency_bounds(w_s: f64) -> Result<(f64, f64)> {
    check_lift_off(w_s)?;
    Ok((1.0 - 1.0 / w_s, 1.0))
}

/// Ballistic efficiency of a constant-overload gravity turn,
/// η_b ≈ 1/[1 + 0.67·ln(1 + 0.85/(W_s² − 1))]² (S2-4.15); the book states an
/// error below 2.5 % against its table 4.1 (worst here 1.8 %, at W_s = 1.2).
///
/// Units: dimensionless.
///
/// Errors: `CannotLiftOff` for W_s ≤ 1, non-finite W_s.
pub fn ballistic_efficiency(w_s: f64) -> Result<f64> {
    check_lift_off(w_s)?;
    // W_s² − 1 = (W_s − 1)(W_s + 1) keeps precision near W_s → 1.
    let d = (w_s - 1.0) * (w_s + 1.0);
    let den = 1.0 + 0.67 * (0.85 / d).ln_1p();
    Ok(1.0 / (den * den))
}

/// Radius ratio R/R0 at which a constant-overload gravity turn reaches local
/// circular speed, R/R0 ≈ 1 + 0.218/(1.8·W_s² − 0.5·W_s − 0.3) (S2-4.16). The
/// book's "error < 1 %" holds for R/R0 itself (worst 0.22 %, at W_s = 1.1);
/// for R/R0 − 1 the deviation from table 4.1 reaches several percent.
///
/// Units: dimensionless.
///
/// Errors: `CannotLiftOff` for W_s ≤ 1, non-finite W_s.
pub fn turn_radius_ratio(w_s: f64) -> Result<f64> {
    check_lift_off(w_s)?;
    let den = 1.8 * w_s * w_s - 0.5 * w_s - 0.3;
    finite("turn radius ratio", 1.0 + 0.218 / den)
}

/// Characteristic velocity to a circular orbit of radius `r_m` from the
/// surface `r0_m`, V_ch = √((1/η_b)·(2K/R0 − K/R + 2Q_a)) (S2-4.9), where
/// `drag_loss_m2_s2` is Q_a, the work of the drag force per unit mass
/// (S2-4.6), counted positive as a loss (0 for no atmosphere).
///
/// Units: `mu` m³/s², radii m, Q_a m²/s², result m/s.
///
/// Errors: non-positive or non-finite `mu`, radii; R < R0; η_b outside (0, 1];
/// negative or non-finite Q_a.
pub fn characteristic_velocity_circular(mu: f64, r0_m: f64, r_m: f64, eta_b: f64, drag_loss_m2_s2: f64) -> Result<f64> {
    positive("gravitational parameter", mu)?;
    positive("body radius", r0_m)?;
    positive("orbit radius", r_m)?;
    positive("ballistic efficiency", eta_b)?;
    non_negative("drag loss", drag_loss_m2_s2)?;
    if eta_b > 1.0 {
        return Err(EstimateError::OutOfRange {
            what: "ballistic efficiency",
            value: eta_b,
            expected: "0 < eta_b <= 1",
        });
    }
    if r_m < r0_m {
        return Err(EstimateError::OutOfRange {
            what: "orbit radius",
            value: r_m,
            expected: "orbit radius >= body radius",
        });
    }
    let radicand = 2.0 * mu / r0_m - mu / r_m + 2.0 * drag_loss_m2_s2;
    finite("characteristic velocity", (radicand / eta_b).sqrt())
}

/// Estimate of a constant-overload gravity turn to circular speed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GravityTurnEstimate {
    /// Start overload W_s (S2-4.11).
    pub w_s: f64,
    /// Ballistic efficiency η_b (S2-4.15).
    pub eta_b: f64,
    /// Radius ratio R/R0 (S2-4.16).
    pub radius_ratio: f64,
    /// Radius R at which circular speed is reached, m.
    pub radius_m: f64,
    /// Local circular speed √(K/R), m/s (S2-2.35).
    pub circular_speed_m_s: f64,
    /// Drag loss Q_a that was included, m²/s².
    pub drag_loss_m2_s2: f64,
    /// Characteristic velocity V_ch (S2-4.9), m/s.
    pub v_ch_m_s: f64,
}

/// Gravity turn at start overload `w_s` from a body of radius `r0_m`:
/// η_b by (S2-4.15), R by (S2-4.16), V_ch by (S2-4.9) with the drag loss
/// Q_a = `drag_loss_m2_s2` (0 for none).
///
/// Units: `mu` m³/s², `r0_m` m, Q_a m²/s²; fields as suffixed.
///
/// Errors: `CannotLiftOff` for W_s ≤ 1; non-positive or non-finite inputs;
/// negative Q_a.
///
/// ```
/// use ascent_core::{gravity_turn::ballistic_efficiency_bounds, gravity_turn::gravity_turn_circular, gravity_turn::start_overload};
/// let (mu, r0) = (3.5316e12, 600_000.0); // Kerbin
/// let w_s = start_overload(15.0, mu, r0)?; // 15 m/s² of thrust at lift-off
/// assert!((w_s - 15.0 / (mu / (r0 * r0))).abs() < 1e-12);
/// let turn = gravity_turn_circular(mu, r0, w_s, 0.0)?;
/// let (lo, hi) = ballistic_efficiency_bounds(w_s)?;
/// assert!(lo <= turn.eta_b && turn.eta_b <= hi);
/// assert!(turn.v_ch_m_s > turn.circular_speed_m_s); // the turn costs more than orbital speed
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn gravity_turn_circular(mu: f64, r0_m: f64, w_s: f64, drag_loss_m2_s2: f64) -> Result<GravityTurnEstimate> {
    positive("gravitational parameter", mu)?;
    positive("body radius", r0_m)?;
    let eta_b = ballistic_efficiency(w_s)?;
    let radius_ratio = turn_radius_ratio(w_s)?;
    let radius_m = finite("turn radius", radius_ratio * r0_m)?;
    let v_ch_m_s = characteristic_velocity_circular(mu, r0_m, radius_m, eta_b, drag_loss_m2_s2)?;
    Ok(GravityTurnEstimate {
        w_s,
        eta_b,
        radius_ratio,
        radius_m,
        circular_speed_m_s: (mu / radius_m).sqrt(),
        drag_loss_m2_s2,
        v_ch_m_s,
    })
}

/// Estimate of a launch to an elliptical orbit (S2-4.17…4.19).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EllipticLaunch {
    /// The underlying gravity turn to circular speed at radius R.
    pub turn: GravityTurnEstimate,
    /// Pericentre of the target orbit, m.
    pub pericentre_m: f64,
    /// Apocentre of the target orbit, m.
    pub apocentre_m: f64,
    /// Correction ΔV_ch1 to reach the intermediate orbit (pericentre R,
    /// apocentre P) (S2-4.17), m/s; negative when P < R (engines cut off
    /// slightly before circular speed at R).
    pub dv_ch1_m_s: f64,
    /// Burn at P raising the apocentre to A (S2-4.18), m/s (≥ 0).
    pub dv_ch2_m_s: f64,
    /// Total characteristic velocity, m/s (S2-4.19 as corrected).
    pub v_ch_m_s: f64,
}

/// Launch to an elliptical orbit with pericentre `pericentre_m` (P) and
/// apocentre `apocentre_m` (A) (S2-4.17…4.19): a gravity turn to circular
/// speed at R (S2-4.9, 4.15, 4.16), a Hohmann-type correction from R onto
/// the intermediate ellipse with apocentre P,
/// ΔV_ch1 = √(K/R)·(√(2P/(R+P)) − 1) (S2-4.17), and a burn at P to raise the
/// apocentre to A, ΔV_ch2 = √(2K/P)·|√(A/(A+P)) − √(R/(R+P))| (S2-4.18).
///
/// V_ch = V_ch(S2-4.9) + ΔV_ch1 + ΔV_ch2. The book's (S2-4.19) prints the two
/// correction terms as √(K/R·(…)) and √(2K/P·|…|), i.e. with the square root
/// over the whole term, which contradicts its own (S2-4.17) and (S2-4.18) and
/// is dimensionally wrong; this function implements the sum of (S2-4.17) and
/// (S2-4.18) as the text describes. Also unlike (S2-4.19), the drag loss Q_a
/// is kept inside the gravity-turn term as in (S2-4.9) (pass 0 for the
/// book's drag-free form).
///
/// Units: `mu` m³/s², radii m, Q_a m²/s²; fields as suffixed.
///
/// Errors: `CannotLiftOff` for W_s ≤ 1; non-positive or non-finite inputs;
/// P < R0 or P > A (`OutOfRange`); negative Q_a.
pub fn launch_to_ellipse(
    mu: f64,
    r0_m: f64,
    w_s: f64,
    pericentre_m: f64,
    apocentre_m: f64,
    drag_loss_m2_s2: f64,
) -> Result<EllipticLaunch> {
    let turn = gravity_turn_circular(mu, r0_m, w_s, drag_loss_m2_s2)?;
    let p = positive("pericentre", pericentre_m)?;
    let a = positive("apocentre", apocentre_m)?;
    if p < r0_m {
        return Err(EstimateError::OutOfRange { what: "pericentre", value: p, expected: "pericentre >= body radius" });
    }
    if p > a {
        return Err(EstimateError::OutOfRange { what: "pericentre", value: p, expected: "pericentre <= apocentre" });
    }
    let r = turn.radius_m;
    let dv1 = turn.circular_speed_m_s * ((2.0 * p / (r + p)).sqrt() - 1.0);
    let dv2 = (2.0 * mu / p).sqrt() * ((a / (a + p)).sqrt() - (r / (r + p)).sqrt()).abs();
    let v_ch = finite("characteristic velocity", turn.v_ch_m_s + dv1 + dv2)?;
    Ok(EllipticLaunch { turn, pericentre_m: p, apocentre_m: a, dv_ch1_m_s: dv1, dv_ch2_m_s: dv2, v_ch_m_s: v_ch })
}

/// One row of the book's table 4.1 (gravity turn at constant overload,
/// computed numerically by the author for Earth, K = 3.986·10¹⁴ m³/s²,
/// R0 = 6371 km).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityTurnTableRow {
    /// Start overload W_s.
    pub w_s: f64,
    /// R/R0 − 1, relative altitude where circular speed is reached.
    pub r_over_r0_minus_1: f64,
    /// Ballistic efficiency η_b.
    pub eta_b: f64,
    /// Characteristic velocity, **km/s** as printed in the book
    /// (`f64::INFINITY` for W_s = 1).
    pub v_ch_km_s: f64,
}

const fn row(w_s: f64, r_over_r0_minus_1: f64, eta_b: f64, v_ch_km_s: f64) -> GravityTurnTableRow {
    GravityTurnTableRow { w_s, r_over_r0_minus_1, eta_b, v_ch_km_s }
}

/// Table 4.1 of the book, all 24 rows as printed, including the limiting row
/// W_s = 1.0 (η_b = 0, V_ch = ∞, stored as `f64::INFINITY`), which the
/// functions of this module reject with `CannotLiftOff`. Earth constants:
/// [`super::EARTH_MU_BOOK_M3_S2`], [`super::EARTH_RADIUS_BOOK_M`].
pub const TABLE_4_1: [GravityTurnTableRow; 24] = [
    row(1.0, 0.2178, 0.0000, f64::INFINITY),
    row(1.1, 0.1667, 0.2264, 17.7714),
    row(1.2, 0.1308, 0.3317, 14.5060),
    row(1.3, 0.1052, 0.4170, 12.8196),
    row(1.4, 0.0865, 0.4880, 11.7651),
    row(1.5, 0.0724, 0.5477, 11.0430),
    row(1.6, 0.0616, 0.5982, 10.5199),
    row(1.7, 0.0531, 0.6410, 10.1255),
    row(1.8, 0.0463, 0.6776, 9.8192),
    row(1.9, 0.0408, 0.7091, 9.5756),
    row(2.0, 0.0362, 0.7363, 9.3781),
    row(2.1, 0.0324, 0.7599, 9.2154),
    row(2.2, 0.0291, 0.7805, 9.0794),
    row(2.3, 0.0264, 0.7986, 8.9645),
    row(2.4, 0.0240, 0.8146, 8.8664),
    row(2.5, 0.0219, 0.8287, 8.7818),
    row(2.6, 0.0201, 0.8413, 8.7084),
    row(2.7, 0.0186, 0.8526, 8.6442),
    row(2.8, 0.0172, 0.8627, 8.5876),
    row(2.9, 0.0159, 0.8718, 8.5376),
    row(3.0, 0.0148, 0.8801, 8.4931),
    row(4.0, 0.0081, 0.9318, 8.2273),
    row(5.0, 0.0051, 0.9559, 8.1110),
    row(10.0, 0.0013, 0.9882, 7.9620),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimate::impulsive::hohmann;
    use crate::estimate::{EARTH_MU_BOOK_M3_S2 as K, EARTH_RADIUS_BOOK_M as R0};
    use approx::assert_relative_eq;

    fn rows() -> impl Iterator<Item = &'static GravityTurnTableRow> {
        TABLE_4_1.iter().filter(|r| r.w_s > 1.0)
    }

    #[test]
    fn table_eta_b_within_2_5_percent() {
        let mut worst: f64 = 0.0;
        for r in rows() {
            let err = (ballistic_efficiency(r.w_s).unwrap() / r.eta_b - 1.0).abs();
            assert!(err < 0.025, "W_s = {}: eta_b error {:.3} %", r.w_s, 100.0 * err);
            worst = worst.max(err);
        }
        // Measured: 1.83 % at W_s = 1.2.
        assert!(worst > 0.018 && worst < 0.0185, "worst {worst}");
    }

    #[test]
    fn table_radius_ratio_within_1_percent() {
        // The book's "< 1 %" refers to R/R0 itself: for R/R0 − 1 the fit
        // deviates by up to 2.6 % (W_s = 2.6), and at W_s = 10 the printed
        // 0.0013 carries ±4 % rounding alone.
        let mut worst: f64 = 0.0;
        let mut worst_minus_1: f64 = 0.0;
        for r in rows() {
            let fit = turn_radius_ratio(r.w_s).unwrap();
            let err = (fit / (1.0 + r.r_over_r0_minus_1) - 1.0).abs();
            assert!(err < 0.01, "W_s = {}: R/R0 error {:.3} %", r.w_s, 100.0 * err);
            worst = worst.max(err);
            worst_minus_1 = worst_minus_1.max(((fit - 1.0) / r.r_over_r0_minus_1 - 1.0).abs());
        }
        assert!(worst < 0.0025, "worst {worst}"); // measured 0.22 % at W_s = 1.1
        assert!(worst_minus_1 > 0.01, "R/R0 - 1 interpretation would also hold");
        // Limiting row W_s = 1: (S2-4.16) tends to 1.218 against 1.2178.
        let limit = 1.0 + 0.218 / (1.8 - 0.5 - 0.3);
        assert_relative_eq!(limit, 1.0 + TABLE_4_1[0].r_over_r0_minus_1, max_relative = 2e-4);
        assert_relative_eq!(turn_radius_ratio(1.0 + 1e-12).unwrap(), limit, max_relative = 1e-9);
        assert!(ballistic_efficiency(1.0 + 1e-12).unwrap() < 3e-3);
    }

    #[test]
    fn table_v_ch_reproduced_by_4_9() {
        let mut worst: f64 = 0.0;
        for r in rows() {
            let radius = R0 * (1.0 + r.r_over_r0_minus_1);
            let v = characteristic_velocity_circular(K, R0, radius, r.eta_b, 0.0).unwrap();
            let err = (v / (1000.0 * r.v_ch_km_s) - 1.0).abs();
            assert!(err < 1e-3, "W_s = {}: V_ch error {:.4} %", r.w_s, 100.0 * err);
            worst = worst.max(err);
        }
        assert!(worst < 1e-4, "worst {worst}"); // measured 0.0077 % at W_s = 1.3
        assert!(TABLE_4_1[0].v_ch_km_s.is_infinite());
    }

    #[test]
    fn table_v_ch_by_full_approximation_and_bounds() {
        for r in rows() {
            let g = gravity_turn_circular(K, R0, r.w_s, 0.0).unwrap();
            // η_b within 2.5 % → V_ch within ~1.25 %.
            let err = (g.v_ch_m_s / (1000.0 * r.v_ch_km_s) - 1.0).abs();
            assert!(err < 0.0125, "W_s = {}: {:.3} %", r.w_s, 100.0 * err);
            let (lo, hi) = ballistic_efficiency_bounds(r.w_s).unwrap();
            assert!(r.eta_b > lo && r.eta_b < hi);
            assert!(g.eta_b > lo && g.eta_b < hi);
        }
    }

    #[test]
    fn overload_and_drag_term() {
        let g0 = K / (R0 * R0);
        assert_relative_eq!(start_overload(2.0 * g0, K, R0).unwrap(), 2.0, max_relative = 1e-15);
        let a = characteristic_velocity_circular(K, R0, 6.6e6, 0.8, 0.0).unwrap();
        let b = characteristic_velocity_circular(K, R0, 6.6e6, 0.8, 1e6).unwrap();
        assert_relative_eq!(b * b - a * a, 2e6 / 0.8, max_relative = 1e-9);
    }

    #[test]
    fn elliptic_launch() {
        let w_s = 1.6;
        let turn = gravity_turn_circular(K, R0, w_s, 0.0).unwrap();
        let r = turn.radius_m;
        // Target circle at R: no corrections.
        let same = launch_to_ellipse(K, R0, w_s, r, r, 0.0).unwrap();
        assert!(same.dv_ch1_m_s.abs() < 1e-9 && same.dv_ch2_m_s.abs() < 1e-9);
        assert_relative_eq!(same.v_ch_m_s, turn.v_ch_m_s, max_relative = 1e-14);
        // Target circle at P > R: the corrections are a Hohmann transfer R → P.
        let p = r + 3e5;
        let l = launch_to_ellipse(K, R0, w_s, p, p, 0.0).unwrap();
        let h = hohmann(K, r, p).unwrap();
        assert_relative_eq!(l.dv_ch1_m_s, h.dv1_m_s, max_relative = 1e-12);
        assert_relative_eq!(l.dv_ch2_m_s, h.dv2_m_s, max_relative = 1e-12);
        // P < R: negative first correction (earlier cut-off).
        let low = launch_to_ellipse(K, R0, w_s, r - 5e4, 7.5e6, 0.0).unwrap();
        assert!(low.dv_ch1_m_s < 0.0 && low.dv_ch2_m_s > 0.0);
        assert_relative_eq!(low.v_ch_m_s, turn.v_ch_m_s + low.dv_ch1_m_s + low.dv_ch2_m_s, max_relative = 1e-15);
    }

    #[test]
    fn bad_inputs_are_errors() {
        for w in [1.0, 0.5, 0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(ballistic_efficiency(w).is_err());
            assert!(turn_radius_ratio(w).is_err());
            assert!(ballistic_efficiency_bounds(w).is_err());
            assert!(gravity_turn_circular(K, R0, w, 0.0).is_err());
            assert!(launch_to_ellipse(K, R0, w, 6.6e6, 7e6, 0.0).is_err());
        }
        assert_eq!(ballistic_efficiency(1.0), Err(EstimateError::CannotLiftOff { w_s: 1.0 }));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(start_overload(bad, K, R0).is_err());
            assert!(start_overload(10.0, bad, R0).is_err());
            assert!(start_overload(10.0, K, bad).is_err());
            assert!(characteristic_velocity_circular(bad, R0, 6.6e6, 0.8, 0.0).is_err());
            assert!(characteristic_velocity_circular(K, bad, 6.6e6, 0.8, 0.0).is_err());
            assert!(characteristic_velocity_circular(K, R0, bad, 0.8, 0.0).is_err());
            assert!(characteristic_velocity_circular(K, R0, 6.6e6, bad, 0.0).is_err());
            assert!(gravity_turn_circular(bad, R0, 2.0, 0.0).is_err());
            assert!(gravity_turn_circular(K, bad, 2.0, 0.0).is_err());
            assert!(launch_to_ellipse(K, R0, 2.0, bad, 7e6, 0.0).is_err());
            assert!(launch_to_ellipse(K, R0, 2.0, 6.6e6, bad, 0.0).is_err());
        }
        for bad in [-1.0, f64::NAN] {
            assert!(characteristic_velocity_circular(K, R0, 6.6e6, 0.8, bad).is_err());
            assert!(gravity_turn_circular(K, R0, 2.0, bad).is_err());
        }
        assert!(characteristic_velocity_circular(K, R0, 6.6e6, 1.5, 0.0).is_err());
        assert!(characteristic_velocity_circular(K, R0, 6.0e6, 0.8, 0.0).is_err());
        assert!(launch_to_ellipse(K, R0, 2.0, 6.0e6, 7e6, 0.0).is_err());
        assert!(launch_to_ellipse(K, R0, 2.0, 8e6, 7e6, 0.0).is_err());
    }
}
