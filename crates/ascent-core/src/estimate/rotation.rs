//! Saving of characteristic velocity from the rotation of the body
//! (S2-4.20, 4.21), and its generalisation to a launch latitude.
//!
//! The book treats a launch from the equator: the vehicle already has the
//! surface speed V_r, and by the law of cosines the needed velocity change
//! at the pericentre is √(V_P² + V_r² − 2·V_P·V_r·cos i) instead of V_P.
//!
//! Generalisation (not in the book). From latitude φ the surface moves east
//! at V_r·cos φ. A direct launch into inclination i heads at the azimuth az
//! (clockwise from north) with sin az = cos i / cos φ (spherical
//! trigonometry of the orbit plane through the site), which needs
//! |φ| ≤ i ≤ π − |φ|. Taking, as the book does, the insertion velocity V_P
//! to be reached above the launch site, the relative velocity is
//! |V_P·(sin az, cos az) − (V_r·cos φ, 0)|, so
//! ΔV_ch = √(V_P² + V_r²·cos²φ − 2·V_P·V_r·cos i) − V_P:
//! the cross term does not depend on φ, and φ = 0 gives back (S2-4.20).

use std::f64::consts::{FRAC_PI_2, PI};

use super::{finite, non_negative, positive, EstimateError, Result};

/// Rotation speed of the Earth's surface at the equator used by the book,
/// m/s (S2 §4.4).
pub const EARTH_EQUATORIAL_ROTATION_SPEED_M_S: f64 = 463.0;

/// Speed needed at the pericentre of an orbit with pericentre P and
/// apocentre A, V_P = √(2K·A/((A+P)·P)) (S2-4.21 corrected, from (S2-2.28)).
///
/// The book prints (S2-4.21) as √(K·A/((A+P)·P)), without the factor 2; that
/// would give √(K/(2P)) for a circular orbit instead of the circular speed
/// √(K/P), so the factor 2 is restored here (it also matches (S2-3.14)).
///
/// Units: `mu` m³/s², radii m, result m/s.
///
/// Errors: non-positive or non-finite inputs, P > A.
pub fn pericentre_speed(mu: f64, pericentre_m: f64, apocentre_m: f64) -> Result<f64> {
    // The conic's own validation (positive radii, P ≤ A), then vis-viva at P.
    let conic = crate::orbit::Conic::from_apsides(pericentre_m, apocentre_m)?;
    positive("gravitational parameter", mu)?;
    finite("pericentre speed", conic.pericentre_speed(mu)?)
}

/// Eastward surface speed of a rotating body at latitude φ, ω·R·cos φ: the
/// V_r of (S2-4.20) at the equator, generalised to a launch latitude.
///
/// Units: `angular_rate_rad_s` rad/s (negative for retrograde rotation),
/// `radius_m` m, latitude rad, result m/s.
///
/// Errors: non-finite inputs, non-positive radius, |φ| > π/2.
pub fn surface_rotation_speed(angular_rate_rad_s: f64, radius_m: f64, latitude_rad: f64) -> Result<f64> {
    finite("angular rate", angular_rate_rad_s)?;
    positive("radius", radius_m)?;
    check_latitude(latitude_rad, true)?;
    finite("surface rotation speed", angular_rate_rad_s * radius_m * latitude_rad.cos())
}

fn check_latitude(latitude_rad: f64, allow_pole: bool) -> Result<f64> {
    finite("latitude", latitude_rad)?;
    let ok = if allow_pole { latitude_rad.abs() <= FRAC_PI_2 } else { latitude_rad.abs() < FRAC_PI_2 };
    if ok {
        Ok(latitude_rad)
    } else {
        Err(EstimateError::OutOfRange {
            what: "latitude",
            value: latitude_rad,
            expected: if allow_pole { "|latitude| <= pi/2" } else { "|latitude| < pi/2" },
        })
    }
}

fn check_inclination(inclination_rad: f64) -> Result<f64> {
    finite("inclination", inclination_rad)?;
    if (0.0..=PI).contains(&inclination_rad) {
        Ok(inclination_rad)
    } else {
        Err(EstimateError::OutOfRange { what: "inclination", value: inclination_rad, expected: "0 <= i <= pi" })
    }
}

fn check_reachable(inclination_rad: f64, latitude_rad: f64) -> Result<()> {
    let phi = latitude_rad.abs();
    if inclination_rad < phi || inclination_rad > PI - phi {
        Err(EstimateError::InclinationUnreachable { inclination_rad, latitude_rad })
    } else {
        Ok(())
    }
}

/// Rotation correction for a launch from the equator into inclination i,
/// ΔV_ch = √(V_P² + V_r² − 2·V_P·V_r·cos i) − V_P (S2-4.20); negative means
/// a saving (prograde launches), positive a penalty (retrograde).
///
/// Units: speeds m/s, inclination rad, result m/s.
///
/// Errors: non-positive V_P, negative V_r, non-finite inputs, i outside
/// [0, π].
pub fn rotation_correction_equator(v_p_m_s: f64, v_r_m_s: f64, inclination_rad: f64) -> Result<f64> {
    rotation_correction(v_p_m_s, v_r_m_s, 0.0, inclination_rad)
}

/// Launch azimuth (clockwise from north) for a direct launch from latitude φ
/// into inclination i, from sin az = cos i / cos φ; returns the northbound
/// solution in [−π/2, π/2] (the southbound one is π − az). Generalisation of
/// (S2-4.20), see the module docs.
///
/// Units: angles rad.
///
/// Errors: non-finite inputs, i outside [0, π], |φ| ≥ π/2, and
/// `InclinationUnreachable` when i < |φ| or i > π − |φ|.
pub fn launch_azimuth(inclination_rad: f64, latitude_rad: f64) -> Result<f64> {
    check_inclination(inclination_rad)?;
    check_latitude(latitude_rad, false)?;
    check_reachable(inclination_rad, latitude_rad)?;
    let s = (inclination_rad.cos() / latitude_rad.cos()).clamp(-1.0, 1.0);
    Ok(s.asin())
}

/// Rotation correction for a launch from latitude φ into inclination i,
/// ΔV_ch = √(V_P² + V_r²·cos²φ − 2·V_P·V_r·cos i) − V_P, with V_r the
/// equatorial surface speed (generalisation of (S2-4.20), see the module
/// docs; φ = 0 is exactly (S2-4.20)). Negative means a saving.
///
/// Units: speeds m/s, angles rad, result m/s.
///
/// Errors: non-positive V_P, negative V_r, non-finite inputs, i outside
/// [0, π], |φ| ≥ π/2, `InclinationUnreachable` when i < |φ| or i > π − |φ|.
///
/// ```
/// use ascent_core::{rotation::launch_azimuth, rotation::rotation_correction, rotation::surface_rotation_speed};
/// let v_r = surface_rotation_speed(7.292_115e-5, 6.378_137e6, 0.0)?; // Earth's equator
/// assert!((v_r - 465.1).abs() < 0.1);
/// // Due east from the equator the surface's speed is saved in full.
/// let saving = rotation_correction(7800.0, v_r, 0.0, 0.0)?;
/// assert!((saving + v_r).abs() < 1e-9);
/// // From 28.5° N into 28.5°: due east.
/// let az = launch_azimuth(28.5f64.to_radians(), 28.5f64.to_radians())?;
/// assert!((az - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn rotation_correction(v_p_m_s: f64, v_r_equator_m_s: f64, latitude_rad: f64, inclination_rad: f64) -> Result<f64> {
    positive("pericentre speed", v_p_m_s)?;
    non_negative("surface rotation speed", v_r_equator_m_s)?;
    check_inclination(inclination_rad)?;
    check_latitude(latitude_rad, false)?;
    check_reachable(inclination_rad, latitude_rad)?;
    let v_s = v_r_equator_m_s * latitude_rad.cos();
    // √(V_P² + X) − V_P = X / (√(V_P² + X) + V_P), no cancellation.
    let x = v_s * v_s - 2.0 * v_p_m_s * v_r_equator_m_s * inclination_rad.cos();
    let root = (v_p_m_s * v_p_m_s + x).max(0.0).sqrt();
    finite("rotation correction", x / (root + v_p_m_s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MU: f64 = 3.986e14;
    const VR: f64 = EARTH_EQUATORIAL_ROTATION_SPEED_M_S;

    #[test]
    fn pericentre_speed_matches_vis_viva() {
        let (p, a) = (6.6e6, 4.2e7);
        let v = pericentre_speed(MU, p, a).unwrap();
        let expect = crate::orbit::vis_viva_speed(MU, p, 0.5 * (p + a)).unwrap();
        assert_relative_eq!(v, expect, max_relative = 1e-13);
        assert_relative_eq!(pericentre_speed(MU, p, p).unwrap(), (MU / p).sqrt(), max_relative = 1e-14);
    }

    #[test]
    fn equatorial_launch() {
        let vp = (MU / 6.6e6).sqrt();
        let east = rotation_correction_equator(vp, VR, 0.0).unwrap();
        assert_relative_eq!(east, -VR, max_relative = 1e-12);
        let west = rotation_correction_equator(vp, VR, PI).unwrap();
        assert_relative_eq!(west, VR, max_relative = 1e-12);
        let i: f64 = 0.9;
        let direct = (vp * vp + VR * VR - 2.0 * vp * VR * i.cos()).sqrt() - vp;
        assert_relative_eq!(rotation_correction_equator(vp, VR, i).unwrap(), direct, max_relative = 1e-10);
        assert_eq!(rotation_correction_equator(vp, 0.0, i).unwrap(), 0.0);
    }

    #[test]
    fn latitude_generalisation() {
        let vp = 7800.0;
        let phi = 28.5_f64.to_radians();
        // Due-east launch: i = φ, az = 90°, saving is the local surface speed.
        let az = launch_azimuth(phi, phi).unwrap();
        assert_relative_eq!(az, FRAC_PI_2, max_relative = 1e-7);
        let dv = rotation_correction(vp, VR, phi, phi).unwrap();
        assert_relative_eq!(dv, -VR * phi.cos(), max_relative = 1e-12);
        // General case against explicit vector subtraction.
        let i = 51.6_f64.to_radians();
        let az = launch_azimuth(i, phi).unwrap();
        let vs = VR * phi.cos();
        let (e, n) = (vp * az.sin() - vs, vp * az.cos());
        let expect = (e * e + n * n).sqrt() - vp;
        assert_relative_eq!(rotation_correction(vp, VR, phi, i).unwrap(), expect, max_relative = 1e-10);
        // Polar orbit: azimuth north, cost = √(V_P² + v_s²) − V_P.
        assert!(launch_azimuth(FRAC_PI_2, phi).unwrap().abs() < 1e-15);
        // Surface speed.
        let omega = 7.292115e-5;
        assert_relative_eq!(surface_rotation_speed(omega, 6.378e6, 0.0).unwrap(), 465.1, max_relative = 1e-3);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let phi = 0.5;
        assert_eq!(
            launch_azimuth(0.3, phi),
            Err(EstimateError::InclinationUnreachable { inclination_rad: 0.3, latitude_rad: phi })
        );
        assert!(rotation_correction(7800.0, VR, phi, 0.3).is_err());
        assert!(rotation_correction(7800.0, VR, -phi, PI - 0.3).is_err());
        for bad in [f64::NAN, f64::INFINITY, -0.1, 4.0] {
            assert!(launch_azimuth(bad, 0.0).is_err());
            assert!(rotation_correction_equator(7800.0, VR, bad).is_err());
        }
        for bad in [f64::NAN, 2.0, -2.0, FRAC_PI_2] {
            assert!(launch_azimuth(1.0, bad).is_err());
            assert!(rotation_correction(7800.0, VR, bad, 1.0).is_err());
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(rotation_correction_equator(bad, VR, 0.5).is_err());
            assert!(pericentre_speed(bad, 7e6, 8e6).is_err());
            assert!(pericentre_speed(MU, bad, 8e6).is_err());
            assert!(pericentre_speed(MU, 7e6, bad).is_err());
            assert!(surface_rotation_speed(7e-5, bad, 0.0).is_err());
        }
        for bad in [-1.0, f64::NAN] {
            assert!(rotation_correction_equator(7800.0, bad, 0.5).is_err());
        }
        assert!(surface_rotation_speed(f64::NAN, 6e6, 0.0).is_err());
        assert!(pericentre_speed(MU, 8e6, 7e6).is_err());
    }
}
