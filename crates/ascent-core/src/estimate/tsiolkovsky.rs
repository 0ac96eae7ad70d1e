//! Rocket equation, Tsiolkovsky number, specific impulse of combined flows
//! (S2-1.1…1.16).
//!
//! The book uses the exhaust velocity V_e (S2-1.4) and the specific impulse
//! I_s (S2-1.14) interchangeably in the rocket equation (S2-1.9, 1.16); both
//! are velocities in m/s here (multiply a specific impulse in seconds by
//! g0 = 9.80665 m/s² before calling).

use super::{finite, non_negative, positive, EstimateError, Result};

/// Largest exponent for which `exp` stays finite (ln of `f64::MAX`).
const MAX_EXP_ARG: f64 = 709.782_712_893_384;

/// Velocity change of a rocket burning from `m_start_kg` down to `m_final_kg`
/// with effective exhaust velocity `exhaust_velocity_m_s`:
/// ΔV = V_e·ln(m_s/m_f) (S2-1.9).
///
/// Units: exhaust velocity m/s, masses kg, result m/s.
///
/// Errors: non-positive or non-finite inputs, or `m_start_kg < m_final_kg`.
///
/// ```
/// use ascent_core::tsiolkovsky::delta_v;
/// // A mass ratio of e gives one exhaust velocity.
/// let dv = delta_v(3000.0, std::f64::consts::E * 1000.0, 1000.0)?;
/// assert!((dv - 3000.0).abs() < 1e-9);
/// assert!(delta_v(3000.0, 1000.0, 2000.0).is_err()); // final mass above start
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn delta_v(exhaust_velocity_m_s: f64, m_start_kg: f64, m_final_kg: f64) -> Result<f64> {
    positive("exhaust velocity", exhaust_velocity_m_s)?;
    positive("start mass", m_start_kg)?;
    positive("final mass", m_final_kg)?;
    if m_start_kg < m_final_kg {
        return Err(EstimateError::OutOfRange {
            what: "start mass",
            value: m_start_kg,
            expected: "start mass >= final mass",
        });
    }
    Ok(exhaust_velocity_m_s * (m_start_kg / m_final_kg).ln())
}

/// Tsiolkovsky number (mass ratio) Z = m_s/m_f = e^{ΔV/I_s} needed for a
/// velocity change `delta_v_m_s` (S2-1.10, 1.16).
///
/// Units: both velocities m/s, result dimensionless.
///
/// Errors: negative ΔV, non-positive I_s, non-finite inputs, or a ratio so
/// large it overflows (`BeyondLimit`).
pub fn tsiolkovsky_number(delta_v_m_s: f64, exhaust_velocity_m_s: f64) -> Result<f64> {
    non_negative("delta-v", delta_v_m_s)?;
    positive("exhaust velocity", exhaust_velocity_m_s)?;
    let x = delta_v_m_s / exhaust_velocity_m_s;
    if x >= MAX_EXP_ARG {
        return Err(EstimateError::BeyondLimit { what: "delta-v / exhaust velocity", value: x, limit: MAX_EXP_ARG });
    }
    Ok(x.exp())
}

/// Propellant mass needed to give a final (burnout) mass `m_final_kg` the
/// velocity change `delta_v_m_s`: m_p = m_f·(Z − 1), Z from (S2-1.16).
///
/// Units: velocities m/s, masses kg.
///
/// Errors: as [`tsiolkovsky_number`], plus non-positive final mass or an
/// overflowing result.
pub fn propellant_mass(delta_v_m_s: f64, exhaust_velocity_m_s: f64, m_final_kg: f64) -> Result<f64> {
    positive("final mass", m_final_kg)?;
    let z = tsiolkovsky_number(delta_v_m_s, exhaust_velocity_m_s)?;
    finite("propellant mass", m_final_kg * (z - 1.0))
}

/// Propellant mass to burn from a start mass `m_start_kg` for a velocity
/// change `delta_v_m_s`: m_p = m_s·(1 − 1/Z), Z from (S2-1.16).
///
/// Units: velocities m/s, masses kg.
///
/// Errors: negative ΔV, non-positive exhaust velocity or start mass,
/// non-finite inputs.
pub fn propellant_mass_from_start(delta_v_m_s: f64, exhaust_velocity_m_s: f64, m_start_kg: f64) -> Result<f64> {
    non_negative("delta-v", delta_v_m_s)?;
    positive("exhaust velocity", exhaust_velocity_m_s)?;
    positive("start mass", m_start_kg)?;
    // 1 − e^{−x} without cancellation for small x.
    let x = delta_v_m_s / exhaust_velocity_m_s;
    Ok(-m_start_kg * (-x).exp_m1())
}

/// One propellant (or working-mass) flow of an engine set.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MassFlow {
    /// Mass flow taken from on board, kg/s.
    pub mass_flow_kg_s: f64,
    /// Effective exhaust velocity of this flow, m/s.
    pub exhaust_velocity_m_s: f64,
}

/// Total thrust of several flows F = Σ ṁ_n·V_en (S2-1.11).
///
/// Units: mass flows kg/s, exhaust velocities m/s, result N.
///
/// Errors: empty list, negative mass flow or non-positive exhaust velocity,
/// non-finite values.
pub fn combined_thrust(flows: &[MassFlow]) -> Result<f64> {
    if flows.is_empty() {
        return Err(EstimateError::Empty { what: "mass flows" });
    }
    let mut thrust = 0.0;
    for f in flows {
        non_negative("mass flow", f.mass_flow_kg_s)?;
        positive("exhaust velocity", f.exhaust_velocity_m_s)?;
        thrust += f.mass_flow_kg_s * f.exhaust_velocity_m_s;
    }
    finite("thrust", thrust)
}

/// Combined specific impulse (effective exhaust velocity) of several flows
/// burning together: I_s = Σ ṁ_n·V_en / Σ ṁ_k (S2-1.14). All flows are taken
/// to come from on board (the book's n and k sets coincide), e.g. boosters
/// and core stage burning together.
///
/// Units: mass flows kg/s, velocities m/s, result m/s.
///
/// Errors: empty list, negative mass flows, zero total flow, non-positive
/// exhaust velocities, non-finite values.
pub fn combined_exhaust_velocity(flows: &[MassFlow]) -> Result<f64> {
    let thrust = combined_thrust(flows)?;
    let total: f64 = flows.iter().map(|f| f.mass_flow_kg_s).sum();
    positive("total mass flow", total)?;
    finite("combined exhaust velocity", thrust / total)
}

/// Mass flow of an engine with thrust `thrust_n` and specific impulse
/// `specific_impulse_m_s`: ṁ = F/I_s (S2-1.13).
///
/// Units: thrust N, specific impulse m/s, result kg/s.
///
/// Errors: negative thrust, non-positive specific impulse, non-finite values.
pub fn mass_flow(thrust_n: f64, specific_impulse_m_s: f64) -> Result<f64> {
    non_negative("thrust", thrust_n)?;
    positive("specific impulse", specific_impulse_m_s)?;
    finite("mass flow", thrust_n / specific_impulse_m_s)
}

/// Burn time of `propellant_mass_kg` at a constant mass flow
/// `mass_flow_kg_s`: t = m_p/ṁ (from (S2-1.6)).
///
/// Units: mass kg, mass flow kg/s, result s.
///
/// Errors: negative propellant mass, non-positive flow, non-finite values.
pub fn burn_time(propellant_mass_kg: f64, mass_flow_kg_s: f64) -> Result<f64> {
    non_negative("propellant mass", propellant_mass_kg)?;
    positive("mass flow", mass_flow_kg_s)?;
    finite("burn time", propellant_mass_kg / mass_flow_kg_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rocket_equation_round_trip() {
        let dv = delta_v(3000.0, 100.0, 25.0).unwrap();
        assert_relative_eq!(dv, 3000.0 * 4.0_f64.ln(), max_relative = 1e-15);
        let z = tsiolkovsky_number(dv, 3000.0).unwrap();
        assert_relative_eq!(z, 4.0, max_relative = 1e-14);
        assert_relative_eq!(propellant_mass(dv, 3000.0, 25.0).unwrap(), 75.0, max_relative = 1e-13);
        assert_relative_eq!(propellant_mass_from_start(dv, 3000.0, 100.0).unwrap(), 75.0, max_relative = 1e-13);
        assert_eq!(delta_v(3000.0, 10.0, 10.0).unwrap(), 0.0);
        assert_eq!(tsiolkovsky_number(0.0, 3000.0).unwrap(), 1.0);
    }

    #[test]
    fn combined_flows() {
        let flows = [
            MassFlow { mass_flow_kg_s: 100.0, exhaust_velocity_m_s: 2500.0 },
            MassFlow { mass_flow_kg_s: 300.0, exhaust_velocity_m_s: 3000.0 },
        ];
        assert_relative_eq!(combined_thrust(&flows).unwrap(), 1.15e6, max_relative = 1e-15);
        assert_relative_eq!(combined_exhaust_velocity(&flows).unwrap(), 2875.0, max_relative = 1e-15);
        let mdot = mass_flow(1.15e6, 2875.0).unwrap();
        assert_relative_eq!(mdot, 400.0, max_relative = 1e-15);
        assert_relative_eq!(burn_time(4000.0, mdot).unwrap(), 10.0, max_relative = 1e-15);
    }

    #[test]
    fn bad_inputs_are_errors() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(delta_v(bad, 10.0, 5.0).is_err());
            assert!(delta_v(3000.0, bad, 5.0).is_err());
            assert!(delta_v(3000.0, 10.0, bad).is_err());
            assert!(tsiolkovsky_number(100.0, bad).is_err());
            assert!(propellant_mass(100.0, 3000.0, bad).is_err());
            assert!(propellant_mass_from_start(100.0, 3000.0, bad).is_err());
            assert!(mass_flow(1.0, bad).is_err());
            assert!(burn_time(1.0, bad).is_err());
            assert!(combined_exhaust_velocity(&[MassFlow { mass_flow_kg_s: 1.0, exhaust_velocity_m_s: bad }]).is_err());
        }
        for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
            assert!(tsiolkovsky_number(bad, 3000.0).is_err());
            assert!(mass_flow(bad, 3000.0).is_err());
            assert!(burn_time(bad, 1.0).is_err());
            assert!(combined_thrust(&[MassFlow { mass_flow_kg_s: bad, exhaust_velocity_m_s: 1.0 }]).is_err());
        }
        assert!(delta_v(3000.0, 5.0, 10.0).is_err());
        assert!(tsiolkovsky_number(1e6, 1.0).is_err());
        assert!(combined_thrust(&[]).is_err());
        assert!(combined_exhaust_velocity(&[MassFlow { mass_flow_kg_s: 0.0, exhaust_velocity_m_s: 1.0 }]).is_err());
    }
}
