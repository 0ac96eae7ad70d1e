//! Single- and multistage rockets (S2-5.1…5.30).
//!
//! Notation: payload m_PL, vehicle (rocket) mass m = m_t + m_p with
//! structure (engines, tanks) m_t and propellant m_p (S2-5.2…5.4), structural
//! parameter s = (m_t + m_p)/m_t, the ratio of the fuelled to the empty
//! rocket (S2-5.5). Stages are numbered in the order they are dropped: index
//! 0 of every slice is the first stage. M_n is the mass of stage n with
//! everything above it (S2-5.16), M_{N+1} = m_PL (S2-5.17), and the lift-off
//! mass is M_1 (S2-5.19).
//!
//! The per-stage ratios (S2-5.22…5.25) are used recursively from the payload
//! down. The book's payload-referred forms (S2-5.27…5.29) lack a factor
//! 1/Z_i when their product starts at n = i; the consistent forms are
//! m_i/m_PL = s_i(Z_i − 1)/(Z_i(s_i − 1))·Π_{n=i}^{N}, m_i^(t)/m_PL =
//! (Z_i − 1)/(Z_i(s_i − 1))·Π_{n=i}^{N}, m_i^(p)/m_PL = ((Z_i − 1)/Z_i)·
//! Π_{n=i}^{N}, with Π_{n=i}^{N} = M_i/m_PL of (S2-5.26); the tests check
//! them against the recursion.
//!
//! The optimal split (S2-5.30) minimises ln(M_1/m_PL) = Σ ln[Z_n(s_n − 1)/
//! (s_n − Z_n)] subject to Σ I_n·ln Z_n = V_ch (S2-5.20). This is a convex
//! problem in x_n = ln Z_n; its Lagrange condition is exactly
//! I_n·(1 − Z_n/s_n) = c for all stages. With the bounds Z_n ≥ 1 (no stage can
//! give negative ΔV) the KKT solution is Z_n = max(1, s_n·(1 − c/I_n)): a
//! stage whose I_n·(1 − 1/s_n) ≤ c is so poor that it gets no ΔV and zero
//! mass (it should be left out). The common value c is found by bisection
//! on Σ I_n·ln Z_n(c) = V_ch, which is continuous and strictly decreasing
//! from the vehicle limit Σ I_n·ln s_n at c = 0.

use super::{finite, non_negative, positive, EstimateError, Result};

/// Structural parameter s = (m_t + m_p)/m_t (S2-5.5).
///
/// Units: masses kg, result dimensionless (> 1 for any propellant).
///
/// Errors: non-positive structure mass, negative propellant mass,
/// non-finite inputs.
pub fn structural_parameter(structure_mass_kg: f64, propellant_mass_kg: f64) -> Result<f64> {
    positive("structure mass", structure_mass_kg)?;
    non_negative("propellant mass", propellant_mass_kg)?;
    finite("structural parameter", 1.0 + propellant_mass_kg / structure_mass_kg)
}

fn check_s(s: f64) -> Result<f64> {
    finite("structural parameter", s)?;
    if s > 1.0 {
        Ok(s)
    } else {
        Err(EstimateError::OutOfRange { what: "structural parameter", value: s, expected: "s > 1" })
    }
}

/// Limit characteristic velocity of a single stage (no payload, all
/// propellant burnt), V_ch,max = I_s·ln s (S2-5.10). The book's examples:
/// H₂/O₂ I_s = 4000 m/s, s = 10 (S2-5.13) and kerosene/O₂ I_s = 3000 m/s,
/// s = 20 (S2-5.14) both give ≈ 9000 m/s (S2-5.15).
///
/// Units: specific impulse m/s, result m/s.
///
/// Errors: non-positive or non-finite I_s, s ≤ 1 or non-finite.
pub fn velocity_limit(specific_impulse_m_s: f64, structural_parameter: f64) -> Result<f64> {
    positive("specific impulse", specific_impulse_m_s)?;
    let s = check_s(structural_parameter)?;
    Ok(specific_impulse_m_s * s.ln())
}

/// Mass ratios of a single-stage system to its payload (S2-5.6…5.9).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SingleStageRatios {
    /// m_s/m_PL = Z(s − 1)/(s − Z) (S2-5.6).
    pub start_over_payload: f64,
    /// m/m_PL = s(Z − 1)/(s − Z) (S2-5.7).
    pub vehicle_over_payload: f64,
    /// m_t/m_PL = (Z − 1)/(s − Z) (S2-5.8).
    pub structure_over_payload: f64,
    /// m_p/m_PL = (s − 1)(Z − 1)/(s − Z) (S2-5.9).
    pub propellant_over_payload: f64,
}

/// Single-stage mass ratios for Tsiolkovsky number `z` and structural
/// parameter `s` (S2-5.6…5.9).
///
/// Units: dimensionless.
///
/// Errors: non-finite inputs, Z < 1 or s ≤ 1 (`OutOfRange`), Z ≥ s
/// (`BeyondLimit`: the payload fraction would be ≤ 0).
pub fn single_stage_ratios(z: f64, s: f64) -> Result<SingleStageRatios> {
    finite("Tsiolkovsky number", z)?;
    let s = check_s(s)?;
    if z < 1.0 {
        return Err(EstimateError::OutOfRange { what: "Tsiolkovsky number", value: z, expected: "Z >= 1" });
    }
    if z >= s {
        return Err(EstimateError::BeyondLimit { what: "Tsiolkovsky number", value: z, limit: s });
    }
    let d = s - z;
    let r = SingleStageRatios {
        start_over_payload: z * (s - 1.0) / d,
        vehicle_over_payload: s * (z - 1.0) / d,
        structure_over_payload: (z - 1.0) / d,
        propellant_over_payload: (s - 1.0) * (z - 1.0) / d,
    };
    finite("start/payload ratio", r.start_over_payload)?;
    Ok(r)
}

/// Design parameters of one stage.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageDesign {
    /// Specific impulse (effective exhaust velocity), m/s.
    pub specific_impulse_m_s: f64,
    /// Structural parameter s = (m_t + m_p)/m_t (S2-5.5), > 1.
    pub structural_parameter: f64,
}

/// Masses and ΔV of one stage of a sized vehicle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageMasses {
    /// Tsiolkovsky number Z_n of the stage (S2-5.21).
    pub z: f64,
    /// ΔV of the stage, I_s·ln Z_n, m/s (S2-5.20).
    pub dv_m_s: f64,
    /// M_n: mass at ignition of the stage, with all upper stages and the
    /// payload, kg (S2-5.16, 5.22).
    pub mass_at_ignition_kg: f64,
    /// M_{n+1}: mass carried by the stage (upper stages + payload), kg.
    pub upper_mass_kg: f64,
    /// m_n: mass of the stage itself, kg (S2-5.18, 5.23).
    pub stage_mass_kg: f64,
    /// m_n^(t): structure mass of the stage, kg (S2-5.24).
    pub structure_mass_kg: f64,
    /// m_n^(p): propellant mass of the stage, kg (S2-5.25).
    pub propellant_mass_kg: f64,
}

/// A multistage vehicle sized for a payload.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StagedVehicle {
    /// Stages, first (dropped first) at index 0.
    pub stages: Vec<StageMasses>,
    /// Payload mass m_PL, kg.
    pub payload_mass_kg: f64,
    /// Lift-off mass M_1 (S2-5.19), kg.
    pub lift_off_mass_kg: f64,
    /// Total characteristic velocity Σ I_s ln Z_n (S2-5.20), m/s.
    pub total_dv_m_s: f64,
}

/// Optimal split of ΔV between stages (S2-5.30).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OptimalSplit {
    /// The common value c = I_s⁽ⁿ⁾·(1 − Z_n/s_n) of all stages that carry
    /// ΔV, m/s (S2-5.30).
    pub lagrange_value_m_s: f64,
    /// The vehicle sized at the optimum.
    pub vehicle: StagedVehicle,
}

fn check_stages(stages: &[StageDesign]) -> Result<()> {
    if stages.is_empty() {
        return Err(EstimateError::Empty { what: "stages" });
    }
    for st in stages {
        positive("specific impulse", st.specific_impulse_m_s)?;
        check_s(st.structural_parameter)?;
    }
    Ok(())
}

/// Limit characteristic velocity of a multistage vehicle with no payload,
/// Σ I_s⁽ⁿ⁾·ln s_n (S2-5.10, 5.20).
///
/// Units: m/s.
///
/// Errors: empty list, non-positive I_s, s ≤ 1, non-finite values.
pub fn vehicle_limit(stages: &[StageDesign]) -> Result<f64> {
    check_stages(stages)?;
    finite("vehicle limit", stages.iter().map(|st| st.specific_impulse_m_s * st.structural_parameter.ln()).sum())
}

/// Builds the vehicle from the top down, given Z_n and s_n − Z_n (passed
/// separately to keep precision near Z → s).
fn build_vehicle(stages: &[StageDesign], z: &[f64], s_minus_z: &[f64], payload_kg: f64) -> Result<StagedVehicle> {
    let mut out = vec![
        StageMasses {
            z: 1.0,
            dv_m_s: 0.0,
            mass_at_ignition_kg: 0.0,
            upper_mass_kg: 0.0,
            stage_mass_kg: 0.0,
            structure_mass_kg: 0.0,
            propellant_mass_kg: 0.0,
        };
        stages.len()
    ];
    let mut upper = payload_kg;
    let mut total_dv = 0.0;
    for n in (0..stages.len()).rev() {
        let s = stages[n].structural_parameter;
        let zn = z[n];
        // (S2-5.23): m_n / M_{n+1} = s(Z − 1)/(s − Z).
        let stage_mass = upper * (s * (zn - 1.0) / s_minus_z[n]);
        let m_at = upper + stage_mass;
        if !m_at.is_finite() {
            return Err(EstimateError::NonFinite {
                what: "stage mass (ΔV too close to the vehicle limit)",
                value: m_at,
            });
        }
        let dv = stages[n].specific_impulse_m_s * zn.ln();
        total_dv += dv;
        out[n] = StageMasses {
            z: zn,
            dv_m_s: dv,
            mass_at_ignition_kg: m_at,
            upper_mass_kg: upper,
            stage_mass_kg: stage_mass,
            structure_mass_kg: stage_mass / s,              // (S2-5.24)
            propellant_mass_kg: stage_mass * (s - 1.0) / s, // (S2-5.25)
        };
        upper = m_at;
    }
    Ok(StagedVehicle { stages: out, payload_mass_kg: payload_kg, lift_off_mass_kg: upper, total_dv_m_s: total_dv })
}

/// Sizes a multistage vehicle for a given split of ΔV between its stages:
/// Z_n = e^{ΔV_n/I_n} (S2-5.21), then M_n, m_n and its structure and
/// propellant from (S2-5.16…5.25) upwards from the payload.
///
/// Units: ΔV m/s, masses kg.
///
/// Errors: empty or mismatched lists, bad stage parameters, negative or
/// non-finite ΔV_n, non-positive payload, and `BeyondLimit` when a stage's
/// ΔV_n ≥ I_n·ln s_n (its payload ratio would be ≤ 0).
pub fn masses_for_split(stages: &[StageDesign], dv_split_m_s: &[f64], payload_mass_kg: f64) -> Result<StagedVehicle> {
    check_stages(stages)?;
    if dv_split_m_s.len() != stages.len() {
        return Err(EstimateError::LengthMismatch {
            what: "stages vs delta-v split",
            left: stages.len(),
            right: dv_split_m_s.len(),
        });
    }
    positive("payload mass", payload_mass_kg)?;
    let mut z = Vec::with_capacity(stages.len());
    let mut d = Vec::with_capacity(stages.len());
    for (st, &dv) in stages.iter().zip(dv_split_m_s) {
        non_negative("stage delta-v", dv)?;
        let limit = st.specific_impulse_m_s * st.structural_parameter.ln();
        if dv >= limit {
            return Err(EstimateError::BeyondLimit { what: "stage delta-v", value: dv, limit });
        }
        let zn = (dv / st.specific_impulse_m_s).exp();
        let sz = st.structural_parameter - zn;
        if sz <= 0.0 {
            return Err(EstimateError::BeyondLimit {
                what: "stage Tsiolkovsky number",
                value: zn,
                limit: st.structural_parameter,
            });
        }
        z.push(zn);
        d.push(sz);
    }
    build_vehicle(stages, &z, &d, payload_mass_kg)
}

/// Optimal split of the total characteristic velocity `total_dv_m_s` between
/// the stages for minimum lift-off mass at the payload `payload_mass_kg`:
/// I_s⁽ⁿ⁾·(1 − Z_n/s_n) equal for all stages (S2-5.30), solved for the common
/// value by bisection (see the module docs; stages too poor to help get
/// Z_n = 1, zero ΔV and zero mass). Returns per-stage Z_n, ΔV_n and masses
/// (S2-5.16…5.25) and the lift-off mass.
///
/// Units: ΔV m/s, masses kg, Lagrange value m/s.
///
/// Errors: empty list, bad stage parameters, negative or non-finite ΔV,
/// non-positive payload, `BeyondLimit` when ΔV ≥ Σ I_n·ln s_n, `NonFinite`
/// if the masses overflow extremely close to the limit.
///
/// ```
/// use ascent_core::{multistage::optimal_split, multistage::StageDesign};
/// let stages = [StageDesign { specific_impulse_m_s: 3000.0, structural_parameter: 10.0 }; 2];
/// let s = optimal_split(&stages, 6000.0, 1000.0)?;
/// // Two equal stages share the Δv equally.
/// for st in &s.vehicle.stages {
///     assert!((st.dv_m_s - 3000.0).abs() < 1e-6);
/// }
/// assert!((s.vehicle.total_dv_m_s - 6000.0).abs() < 1e-6 && s.vehicle.lift_off_mass_kg > 1000.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn optimal_split(stages: &[StageDesign], total_dv_m_s: f64, payload_mass_kg: f64) -> Result<OptimalSplit> {
    let limit = vehicle_limit(stages)?;
    non_negative("total delta-v", total_dv_m_s)?;
    positive("payload mass", payload_mass_kg)?;
    if total_dv_m_s >= limit {
        return Err(EstimateError::BeyondLimit { what: "total delta-v", value: total_dv_m_s, limit });
    }
    // ΔV delivered for a common value c (KKT, Z_n ≥ 1).
    let dv_of = |c: f64| -> f64 {
        stages
            .iter()
            .map(|st| {
                let i = st.specific_impulse_m_s;
                let ln_z = st.structural_parameter.ln() + (-c / i).ln_1p();
                i * ln_z.max(0.0)
            })
            .sum()
    };
    let c_max =
        stages.iter().map(|st| st.specific_impulse_m_s * (1.0 - 1.0 / st.structural_parameter)).fold(0.0, f64::max);
    let c = if total_dv_m_s == 0.0 {
        c_max
    } else {
        // dv_of(0) = limit > V, dv_of(c_max) = 0 ≤ V.
        let (lo, hi) = super::bisect("optimal stage split", 0.0, c_max, |mid| Ok(dv_of(mid) > total_dv_m_s))?;
        // Pick the bracket end with the smaller residual; c = 0 is excluded.
        if lo > 0.0 && (dv_of(lo) - total_dv_m_s).abs() < (dv_of(hi) - total_dv_m_s).abs() {
            lo
        } else {
            hi
        }
    };
    let mut z = Vec::with_capacity(stages.len());
    let mut d = Vec::with_capacity(stages.len());
    for st in stages {
        let i = st.specific_impulse_m_s;
        let s = st.structural_parameter;
        let zn = s * (1.0 - c / i);
        if zn > 1.0 && total_dv_m_s > 0.0 {
            z.push(zn);
            d.push(s * c / i); // s − Z_n without cancellation
        } else {
            z.push(1.0);
            d.push(s - 1.0);
        }
    }
    let vehicle = build_vehicle(stages, &z, &d, payload_mass_kg)?;
    Ok(OptimalSplit { lagrange_value_m_s: c, vehicle })
}

/// An actual stage given by its masses.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActualStage {
    /// Specific impulse, m/s.
    pub specific_impulse_m_s: f64,
    /// Structure (dry) mass m_t, kg.
    pub structure_mass_kg: f64,
    /// Propellant mass m_p, kg.
    pub propellant_mass_kg: f64,
}

/// Performance of one actual stage.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StagePerformance {
    /// Specific impulse, m/s.
    pub specific_impulse_m_s: f64,
    /// Structural parameter s (S2-5.5).
    pub structural_parameter: f64,
    /// Mass at ignition M_n, kg (S2-5.16).
    pub mass_at_ignition_kg: f64,
    /// Mass at burnout M_n − m_p, kg.
    pub mass_at_burnout_kg: f64,
    /// Tsiolkovsky number Z_n = M_n/(M_n − m_p) (S2-5.21).
    pub z: f64,
    /// ΔV of the stage, I_s·ln Z_n, m/s (S2-5.20).
    pub dv_m_s: f64,
}

/// Performance of an actual multistage vehicle.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActualPerformance {
    /// Stages, first at index 0.
    pub stages: Vec<StagePerformance>,
    /// Lift-off mass M_1, kg.
    pub lift_off_mass_kg: f64,
    /// Total characteristic velocity (S2-5.20), m/s.
    pub total_dv_m_s: f64,
}

impl ActualPerformance {
    /// The stage design parameters (I_s, s), e.g. to compare with
    /// [`optimal_split`] at the same total ΔV and payload; s from (S2-5.5).
    ///
    /// Units: I_s in m/s, s dimensionless.
    pub fn design(&self) -> Vec<StageDesign> {
        self.stages
            .iter()
            .map(|p| StageDesign {
                specific_impulse_m_s: p.specific_impulse_m_s,
                structural_parameter: p.structural_parameter,
            })
            .collect()
    }
}

/// Z_n and ΔV_n of each stage of an actual vehicle (S2-5.16, 5.20, 5.21)
/// with the payload `payload_mass_kg` on top.
///
/// Units: masses kg, velocities m/s.
///
/// Errors: empty list, non-positive I_s or structure mass, negative
/// propellant or payload mass, non-finite values.
pub fn actual_performance(stages: &[ActualStage], payload_mass_kg: f64) -> Result<ActualPerformance> {
    if stages.is_empty() {
        return Err(EstimateError::Empty { what: "stages" });
    }
    non_negative("payload mass", payload_mass_kg)?;
    for st in stages {
        positive("specific impulse", st.specific_impulse_m_s)?;
        positive("structure mass", st.structure_mass_kg)?;
        non_negative("propellant mass", st.propellant_mass_kg)?;
    }
    let mut out = Vec::with_capacity(stages.len());
    let mut upper = payload_mass_kg;
    for st in stages.iter().rev() {
        let m_at = finite("mass", upper + st.structure_mass_kg + st.propellant_mass_kg)?;
        let burnout = upper + st.structure_mass_kg;
        // ln(M/(M − m_p)) = −ln(1 − m_p/M).
        let ln_z = -(-st.propellant_mass_kg / m_at).ln_1p();
        out.push(StagePerformance {
            specific_impulse_m_s: st.specific_impulse_m_s,
            structural_parameter: structural_parameter(st.structure_mass_kg, st.propellant_mass_kg)?,
            mass_at_ignition_kg: m_at,
            mass_at_burnout_kg: burnout,
            z: m_at / burnout,
            dv_m_s: st.specific_impulse_m_s * ln_z,
        });
        upper = m_at;
    }
    out.reverse();
    let total = out.iter().map(|p| p.dv_m_s).sum();
    Ok(ActualPerformance { stages: out, lift_off_mass_kg: upper, total_dv_m_s: total })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn st(i: f64, s: f64) -> StageDesign {
        StageDesign { specific_impulse_m_s: i, structural_parameter: s }
    }

    #[test]
    fn book_limit_examples() {
        // (S2-5.13…5.15): both ≈ 9000 m/s.
        let h2o2 = velocity_limit(4000.0, 10.0).unwrap();
        let kero = velocity_limit(3000.0, 20.0).unwrap();
        assert_relative_eq!(h2o2, 4000.0 * 10f64.ln(), max_relative = 1e-15);
        assert_relative_eq!(kero, 3000.0 * 20f64.ln(), max_relative = 1e-15);
        assert!((h2o2 - 9000.0).abs() < 250.0, "{h2o2}"); // 9210 m/s
        assert!((kero - 9000.0).abs() < 250.0, "{kero}"); // 8987 m/s
        assert_relative_eq!(structural_parameter(1.0, 9.0).unwrap(), 10.0, max_relative = 1e-15);
    }

    #[test]
    fn single_stage_ratios_consistent() {
        let (z, s) = (3.0, 10.0);
        let r = single_stage_ratios(z, s).unwrap();
        assert_relative_eq!(r.start_over_payload, r.vehicle_over_payload + 1.0, max_relative = 1e-14);
        assert_relative_eq!(
            r.vehicle_over_payload,
            r.structure_over_payload + r.propellant_over_payload,
            max_relative = 1e-14
        );
        assert_relative_eq!(r.vehicle_over_payload / r.structure_over_payload, s, max_relative = 1e-14);
        // Z = m_s / m_f with m_f = m_PL + m_t (S2-5.4).
        assert_relative_eq!(r.start_over_payload / (1.0 + r.structure_over_payload), z, max_relative = 1e-14);
        assert!(matches!(single_stage_ratios(10.0, 10.0), Err(EstimateError::BeyondLimit { .. })));
    }

    #[test]
    fn identical_stages_split_equally() {
        let stages = [st(3000.0, 12.0); 3];
        let opt = optimal_split(&stages, 9000.0, 1000.0).unwrap();
        for s in &opt.vehicle.stages {
            assert_relative_eq!(s.dv_m_s, 3000.0, max_relative = 1e-12);
        }
        assert_relative_eq!(opt.vehicle.total_dv_m_s, 9000.0, max_relative = 1e-12);
    }

    #[test]
    fn optimum_condition_and_minimality() {
        let stages = [st(2900.0, 14.0), st(3300.0, 11.0), st(4400.0, 8.0)];
        let payload = 5000.0;
        let total = 9400.0;
        let opt = optimal_split(&stages, total, payload).unwrap();
        let c = opt.lagrange_value_m_s;
        for (sm, sd) in opt.vehicle.stages.iter().zip(&stages) {
            assert!(sm.z > 1.0 && sm.z < sd.structural_parameter);
            let cond = sd.specific_impulse_m_s * (1.0 - sm.z / sd.structural_parameter);
            assert_relative_eq!(cond, c, max_relative = 1e-10);
        }
        assert_relative_eq!(opt.vehicle.total_dv_m_s, total, max_relative = 1e-12);
        // Masses of the optimum reproduced by masses_for_split.
        let dvs: Vec<f64> = opt.vehicle.stages.iter().map(|s| s.dv_m_s).collect();
        let again = masses_for_split(&stages, &dvs, payload).unwrap();
        assert_relative_eq!(again.lift_off_mass_kg, opt.vehicle.lift_off_mass_kg, max_relative = 1e-9);
        // Perturbed splits with the same total are heavier.
        for (i, j) in [(0, 1), (1, 2), (0, 2), (1, 0), (2, 1), (2, 0)] {
            for delta in [1.0, 10.0, 100.0] {
                let mut p = dvs.clone();
                p[i] += delta;
                p[j] -= delta;
                let m = masses_for_split(&stages, &p, payload).unwrap();
                assert!(m.lift_off_mass_kg > opt.vehicle.lift_off_mass_kg, "perturbation ({i},{j},{delta}) lighter");
            }
        }
        // Book's mass relations: M_n = M_{n+1} + m_n, m_n = m_t + m_p,
        // s_n = m_n/m_t, Z_n = M_n/(M_n − m_p).
        for (sm, sd) in opt.vehicle.stages.iter().zip(&stages) {
            assert_relative_eq!(sm.mass_at_ignition_kg, sm.upper_mass_kg + sm.stage_mass_kg, max_relative = 1e-14);
            assert_relative_eq!(sm.stage_mass_kg, sm.structure_mass_kg + sm.propellant_mass_kg, max_relative = 1e-14);
            assert_relative_eq!(sm.stage_mass_kg / sm.structure_mass_kg, sd.structural_parameter, max_relative = 1e-14);
            assert_relative_eq!(
                sm.mass_at_ignition_kg / (sm.mass_at_ignition_kg - sm.propellant_mass_kg),
                sm.z,
                max_relative = 1e-12
            );
        }
        // Payload-referred forms (S2-5.26…5.29, corrected by 1/Z_i).
        for (i, sm) in opt.vehicle.stages.iter().enumerate() {
            let prod: f64 = opt.vehicle.stages[i..]
                .iter()
                .zip(&stages[i..])
                .map(|(m, d)| m.z * (d.structural_parameter - 1.0) / (d.structural_parameter - m.z))
                .product();
            let (z, s) = (sm.z, stages[i].structural_parameter);
            assert_relative_eq!(sm.mass_at_ignition_kg / payload, prod, max_relative = 1e-10);
            assert_relative_eq!(
                sm.stage_mass_kg / payload,
                s * (z - 1.0) / (z * (s - 1.0)) * prod,
                max_relative = 1e-10
            );
            assert_relative_eq!(
                sm.structure_mass_kg / payload,
                (z - 1.0) / (z * (s - 1.0)) * prod,
                max_relative = 1e-10
            );
            assert_relative_eq!(sm.propellant_mass_kg / payload, (z - 1.0) / z * prod, max_relative = 1e-10);
        }
    }

    #[test]
    fn two_stage_optimum_against_scan() {
        let stages = [st(3000.0, 20.0), st(4000.0, 10.0)];
        let (total, payload) = (9500.0, 1.0);
        let opt = optimal_split(&stages, total, payload).unwrap();
        let mut best = f64::INFINITY;
        for k in 1..2000 {
            let dv1 = total * k as f64 / 2000.0;
            if let Ok(v) = masses_for_split(&stages, &[dv1, total - dv1], payload) {
                best = best.min(v.lift_off_mass_kg);
            }
        }
        assert!(opt.vehicle.lift_off_mass_kg <= best * (1.0 + 1e-12));
        assert_relative_eq!(opt.vehicle.lift_off_mass_kg, best, max_relative = 1e-5);
    }

    #[test]
    fn useless_stage_gets_nothing() {
        // A poor third stage: I(1 − 1/s) = 500 below the common value.
        let stages = [st(3000.0, 15.0), st(3000.0, 15.0), st(600.0, 6.0)];
        let opt = optimal_split(&stages, 3000.0, 100.0).unwrap();
        assert_eq!(opt.vehicle.stages[2].z, 1.0);
        assert_eq!(opt.vehicle.stages[2].stage_mass_kg, 0.0);
        assert_relative_eq!(opt.vehicle.total_dv_m_s, 3000.0, max_relative = 1e-12);
        let zero = optimal_split(&stages, 0.0, 100.0).unwrap();
        assert_eq!(zero.vehicle.lift_off_mass_kg, 100.0);
    }

    #[test]
    fn near_and_beyond_limit() {
        let stages = [st(3000.0, 20.0), st(4000.0, 10.0)];
        let limit = vehicle_limit(&stages).unwrap();
        let near = optimal_split(&stages, limit * (1.0 - 1e-6), 1.0).unwrap();
        assert!(near.vehicle.lift_off_mass_kg.is_finite() && near.vehicle.lift_off_mass_kg > 1e6);
        for v in [limit, limit + 1.0, 1e9] {
            assert!(matches!(optimal_split(&stages, v, 1.0), Err(EstimateError::BeyondLimit { .. })));
        }
        // Extremely close: either a finite result or an error, never NaN.
        match optimal_split(&stages, limit * (1.0 - 1e-15), 1.0) {
            Ok(o) => assert!(o.vehicle.lift_off_mass_kg.is_finite()),
            Err(e) => assert!(matches!(e, EstimateError::NonFinite { .. } | EstimateError::BeyondLimit { .. })),
        }
        assert!(matches!(
            masses_for_split(&stages, &[3000.0 * 20f64.ln(), 0.0], 1.0),
            Err(EstimateError::BeyondLimit { .. })
        ));
    }

    #[test]
    fn actual_vehicle_round_trip() {
        let stages = [st(2900.0, 14.0), st(3300.0, 11.0)];
        let opt = optimal_split(&stages, 7000.0, 2000.0).unwrap();
        let actual: Vec<ActualStage> = opt
            .vehicle
            .stages
            .iter()
            .zip(&stages)
            .map(|(m, d)| ActualStage {
                specific_impulse_m_s: d.specific_impulse_m_s,
                structure_mass_kg: m.structure_mass_kg,
                propellant_mass_kg: m.propellant_mass_kg,
            })
            .collect();
        let perf = actual_performance(&actual, 2000.0).unwrap();
        assert_relative_eq!(perf.total_dv_m_s, 7000.0, max_relative = 1e-12);
        assert_relative_eq!(perf.lift_off_mass_kg, opt.vehicle.lift_off_mass_kg, max_relative = 1e-12);
        for (p, m) in perf.stages.iter().zip(&opt.vehicle.stages) {
            assert_relative_eq!(p.z, m.z, max_relative = 1e-12);
            assert_relative_eq!(p.dv_m_s, m.dv_m_s, max_relative = 1e-10);
        }
        for (a, b) in perf.design().iter().zip(&stages) {
            assert_relative_eq!(a.structural_parameter, b.structural_parameter, max_relative = 1e-12);
        }
        // Off-optimum vehicle: optimum at the same ΔV is lighter.
        let off = [
            ActualStage { specific_impulse_m_s: 2900.0, structure_mass_kg: 4000.0, propellant_mass_kg: 52000.0 },
            ActualStage { specific_impulse_m_s: 3300.0, structure_mass_kg: 2000.0, propellant_mass_kg: 20000.0 },
        ];
        let perf = actual_performance(&off, 1000.0).unwrap();
        let best = optimal_split(&perf.design(), perf.total_dv_m_s, 1000.0).unwrap();
        assert!(best.vehicle.lift_off_mass_kg <= perf.lift_off_mass_kg * (1.0 + 1e-12));
    }

    #[test]
    fn bad_inputs_are_errors() {
        let good = [st(3000.0, 10.0)];
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(structural_parameter(bad, 1.0).is_err());
            assert!(velocity_limit(bad, 10.0).is_err());
            assert!(vehicle_limit(&[st(bad, 10.0)]).is_err());
            assert!(optimal_split(&[st(bad, 10.0)], 1000.0, 1.0).is_err());
            assert!(optimal_split(&good, 1000.0, bad).is_err());
            assert!(masses_for_split(&good, &[1000.0], bad).is_err());
            assert!(actual_performance(
                &[ActualStage { specific_impulse_m_s: bad, structure_mass_kg: 1.0, propellant_mass_kg: 1.0 }],
                1.0
            )
            .is_err());
            assert!(actual_performance(
                &[ActualStage { specific_impulse_m_s: 3000.0, structure_mass_kg: bad, propellant_mass_kg: 1.0 }],
                1.0
            )
            .is_err());
        }
        for bad in [1.0, 0.5, -1.0, f64::NAN, f64::INFINITY] {
            assert!(velocity_limit(3000.0, bad).is_err());
            assert!(single_stage_ratios(2.0, bad).is_err());
            assert!(optimal_split(&[st(3000.0, bad)], 1000.0, 1.0).is_err());
        }
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(structural_parameter(1.0, bad).is_err());
            assert!(optimal_split(&good, bad, 1.0).is_err());
            assert!(masses_for_split(&good, &[bad], 1.0).is_err());
            assert!(actual_performance(
                &[ActualStage { specific_impulse_m_s: 3000.0, structure_mass_kg: 1.0, propellant_mass_kg: bad }],
                1.0
            )
            .is_err());
            assert!(actual_performance(
                &[ActualStage { specific_impulse_m_s: 3000.0, structure_mass_kg: 1.0, propellant_mass_kg: 1.0 }],
                bad
            )
            .is_err());
        }
        for bad in [0.5, f64::NAN] {
            assert!(single_stage_ratios(bad, 10.0).is_err());
        }
        assert!(optimal_split(&[], 1000.0, 1.0).is_err());
        assert!(vehicle_limit(&[]).is_err());
        assert!(masses_for_split(&good, &[1.0, 2.0], 1.0).is_err());
        assert!(actual_performance(&[], 1.0).is_err());
    }
}
