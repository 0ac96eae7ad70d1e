//! Atmospheric drag loss of a launch (S2-4.22…4.27).
//!
//! The estimate assumes, as the book does, that almost all of the drag loss
//! is collected in the dense layers during the nearly vertical climb, where
//! the drag F_a = C_x·S_m·ρ(h)·V²/2 (S2-4.23), the speed follows the
//! drag-free vertical climb V² = 2·(K/R0²)·(W_s − 1)·h (S2-4.24) and the
//! density the barometric law ρ = ρ0·e^{−h/H} (S2-4.25). Then
//! Q_a ≈ ∫F_a·dh/m (S2-4.22) = (W_s − 1)·(C_x/m)·S_m·ρ0·g·∫₀^∞ h·e^{−h/H} dh
//! = (W_s − 1)·(C_x/m)·S_m·ρ0·g·H² (S2-4.27), with g = K/R0² the surface
//! gravity and m the vehicle mass in the dense layers (≈ lift-off mass). Q_a
//! is a work per unit mass (m²/s²) and enters the characteristic velocity
//! through (S2-4.9) (see [`super::gravity_turn`]).

use super::{finite, non_negative, positive, EstimateError, Result};

/// Height of the homogeneous atmosphere (scale height) of the Earth quoted
/// by the book, m (S2 §4.4).
pub const EARTH_SCALE_HEIGHT_M: f64 = 7150.0;

/// Boltzmann constant, J/K (exact SI value; the book rounds to 1.38·10⁻²³).
pub const BOLTZMANN_J_K: f64 = 1.380_649e-23;

/// Molar gas constant, J/(mol·K) (exact SI value).
pub const MOLAR_GAS_CONSTANT_J_MOL_K: f64 = 8.314_462_618_153_24;

/// Barometric density ρ(h) = ρ0·e^{−h/H} (S2-4.25).
///
/// Units: densities kg/m³, altitude and scale height m.
///
/// Errors: non-positive ρ0 or H, non-finite inputs, overflow (very negative h).
pub fn barometric_density(rho0_kg_m3: f64, altitude_m: f64, scale_height_m: f64) -> Result<f64> {
    positive("surface density", rho0_kg_m3)?;
    finite("altitude", altitude_m)?;
    positive("scale height", scale_height_m)?;
    finite("density", rho0_kg_m3 * (-altitude_m / scale_height_m).exp())
}

/// Scale height H = R·T/(μ_m·g) for a molar mass μ_m in kg/mol (S2-4.26,
/// with k the molar gas constant).
///
/// Units: temperature K, molar mass kg/mol, gravity m/s², result m.
///
/// Errors: non-positive or non-finite inputs.
pub fn scale_height_molar(temperature_k: f64, molar_mass_kg_mol: f64, gravity_m_s2: f64) -> Result<f64> {
    positive("temperature", temperature_k)?;
    positive("molar mass", molar_mass_kg_mol)?;
    positive("surface gravity", gravity_m_s2)?;
    finite("scale height", MOLAR_GAS_CONSTANT_J_MOL_K * temperature_k / (molar_mass_kg_mol * gravity_m_s2))
}

/// Scale height H = k·T/(m_m·g) for a molecular mass m_m in kg (S2-4.26,
/// with k the Boltzmann constant).
///
/// Units: temperature K, molecular mass kg, gravity m/s², result m.
///
/// Errors: non-positive or non-finite inputs.
pub fn scale_height_molecular(temperature_k: f64, molecule_mass_kg: f64, gravity_m_s2: f64) -> Result<f64> {
    positive("temperature", temperature_k)?;
    positive("molecular mass", molecule_mass_kg)?;
    positive("surface gravity", gravity_m_s2)?;
    finite("scale height", BOLTZMANN_J_K * temperature_k / (molecule_mass_kg * gravity_m_s2))
}

/// Drag loss (work of drag per unit mass) of a launch,
/// Q_a ≈ (W_s − 1)·(C_x/m)·S_m·ρ0·g·H² (S2-4.22…4.27), see the module docs.
///
/// Arguments: start overload `w_s` (S2-4.11), drag coefficient `c_x`,
/// vehicle mass `mass_kg`, midsection (reference) area `midsection_m2`,
/// surface density `rho0_kg_m3`, surface gravity `gravity_m_s2` (K/R0²),
/// scale height `scale_height_m`.
///
/// Units: mass kg, area m², density kg/m³, gravity m/s², H m; result m²/s².
///
/// Errors: `CannotLiftOff` for W_s ≤ 1; negative C_x; non-positive mass,
/// area, ρ0, g or H; non-finite inputs or result.
///
/// ```
/// use ascent_core::drag::drag_loss;
/// let q = drag_loss(1.5, 0.3, 10_000.0, 1.0, 1.225, 9.81, 8500.0)?;
/// let expected = (1.5 - 1.0) * (0.3 / 10_000.0) * 1.0 * 1.225 * 9.81 * 8500.0f64.powi(2);
/// assert!((q - expected).abs() < 1e-12 * expected);
/// assert!(drag_loss(1.0, 0.3, 10_000.0, 1.0, 1.225, 9.81, 8500.0).is_err()); // W_s = 1: no lift-off
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn drag_loss(
    w_s: f64,
    c_x: f64,
    mass_kg: f64,
    midsection_m2: f64,
    rho0_kg_m3: f64,
    gravity_m_s2: f64,
    scale_height_m: f64,
) -> Result<f64> {
    finite("start overload", w_s)?;
    if w_s <= 1.0 {
        return Err(EstimateError::CannotLiftOff { w_s });
    }
    non_negative("drag coefficient", c_x)?;
    positive("vehicle mass", mass_kg)?;
    positive("midsection area", midsection_m2)?;
    positive("surface density", rho0_kg_m3)?;
    positive("surface gravity", gravity_m_s2)?;
    positive("scale height", scale_height_m)?;
    let q = (w_s - 1.0) * (c_x / mass_kg) * midsection_m2 * rho0_kg_m3 * gravity_m_s2 * scale_height_m * scale_height_m;
    finite("drag loss", q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn barometric_law() {
        let rho = barometric_density(1.225, EARTH_SCALE_HEIGHT_M, EARTH_SCALE_HEIGHT_M).unwrap();
        assert_relative_eq!(rho, 1.225 / std::f64::consts::E, max_relative = 1e-15);
        // H = kT/(m g) both ways agree (N_A = R/k), and the Earth value
        // 7.15 km corresponds to T ≈ 244.4 K for air.
        let h1 = scale_height_molar(244.4, 0.028_97, 9.81).unwrap();
        let na = MOLAR_GAS_CONSTANT_J_MOL_K / BOLTZMANN_J_K;
        let h2 = scale_height_molecular(244.4, 0.028_97 / na, 9.81).unwrap();
        assert_relative_eq!(h1, h2, max_relative = 1e-12);
        assert_relative_eq!(h1, EARTH_SCALE_HEIGHT_M, max_relative = 1e-3);
    }

    #[test]
    fn drag_loss_matches_numerical_integral() {
        let (w_s, cx, m, s, rho0, g, h) = (1.5, 0.3, 2.0e5, 10.0, 1.225, 9.81, EARTH_SCALE_HEIGHT_M);
        let q = drag_loss(w_s, cx, m, s, rho0, g, h).unwrap();
        // Integrate F_a/m dh with (S2-4.23…4.25) by the midpoint rule.
        let n = 200_000;
        let top = 40.0 * h;
        let dh = top / n as f64;
        let mut sum = 0.0;
        for k in 0..n {
            let z = (k as f64 + 0.5) * dh;
            let v2 = 2.0 * g * (w_s - 1.0) * z;
            sum += cx * s * rho0 * (-z / h).exp() * v2 / 2.0 / m * dh;
        }
        assert_relative_eq!(q, sum, max_relative = 1e-8);
        assert_eq!(drag_loss(w_s, 0.0, m, s, rho0, g, h).unwrap(), 0.0);
    }

    #[test]
    fn bad_inputs_are_errors() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(barometric_density(bad, 0.0, 7e3).is_err());
            assert!(barometric_density(1.2, 0.0, bad).is_err());
            assert!(scale_height_molar(bad, 0.029, 9.8).is_err());
            assert!(scale_height_molar(250.0, bad, 9.8).is_err());
            assert!(scale_height_molar(250.0, 0.029, bad).is_err());
            assert!(scale_height_molecular(bad, 4.8e-26, 9.8).is_err());
            assert!(scale_height_molecular(250.0, bad, 9.8).is_err());
            assert!(scale_height_molecular(250.0, 4.8e-26, bad).is_err());
            assert!(drag_loss(bad, 0.3, 1e5, 10.0, 1.2, 9.8, 7e3).is_err());
            assert!(drag_loss(1.5, 0.3, bad, 10.0, 1.2, 9.8, 7e3).is_err());
            assert!(drag_loss(1.5, 0.3, 1e5, bad, 1.2, 9.8, 7e3).is_err());
            assert!(drag_loss(1.5, 0.3, 1e5, 10.0, bad, 9.8, 7e3).is_err());
            assert!(drag_loss(1.5, 0.3, 1e5, 10.0, 1.2, bad, 7e3).is_err());
            assert!(drag_loss(1.5, 0.3, 1e5, 10.0, 1.2, 9.8, bad).is_err());
        }
        assert!(barometric_density(1.2, f64::NAN, 7e3).is_err());
        assert!(barometric_density(1.2, -1e7, 7e3).is_err());
        assert!(drag_loss(1.5, -0.3, 1e5, 10.0, 1.2, 9.8, 7e3).is_err());
        assert!(drag_loss(1.5, f64::NAN, 1e5, 10.0, 1.2, 9.8, 7e3).is_err());
        assert_eq!(drag_loss(1.0, 0.3, 1e5, 10.0, 1.2, 9.8, 7e3), Err(EstimateError::CannotLiftOff { w_s: 1.0 }));
    }
}
