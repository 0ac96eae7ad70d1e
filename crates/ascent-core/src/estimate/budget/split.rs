//! The S2-5.30 optimal split of a Δv between the stages: against the actual
//! vehicle ([`Staging`], part of every budget) and for a stated Δv
//! ([`split_for_dv`]).

use serde::Serialize;

use super::super::{finite, multistage, non_negative, positive, tsiolkovsky, EstimateError, Result};
use super::available::flows;
use super::notes::StagingNote;
use crate::vehicle::Vehicle;

/// One stage of the S2-5.30 comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StagingRow {
    /// Stage name.
    pub name: String,
    /// I_s: the stage's vacuum exhaust velocity (S2-1.14), m/s.
    pub specific_impulse_m_s: f64,
    /// s = (dry + propellant)/dry (S2-5.5).
    pub structural_parameter: f64,
    /// Z_n of the actual stage, serial (S2-5.21).
    pub actual_z: f64,
    /// Δv of the actual stage, serial (S2-5.20), m/s.
    pub actual_dv_m_s: f64,
    /// Z_n of the optimum (S2-5.30).
    pub optimal_z: f64,
    /// Δv of the stage at the optimum, m/s.
    pub optimal_dv_m_s: f64,
    /// Structure mass of the stage at the optimum, same payload, kg (S2-5.24).
    pub optimal_structure_mass_kg: f64,
    /// Propellant mass of the stage at the optimum, same payload, kg (S2-5.25).
    pub optimal_propellant_mass_kg: f64,
}

/// The S2-5.30 split against the actual vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Staging {
    /// Stages, first at index 0.
    pub stages: Vec<StagingRow>,
    /// Serial Δv of the actual vehicle Σ I_s ln Z_n (S2-5.20), m/s.
    pub serial_dv_m_s: f64,
    /// The common value I_s(1 − Z_n/s_n) of the optimum (S2-5.30), m/s.
    pub lagrange_value_m_s: f64,
    /// Lift-off mass of the actual vehicle, kg.
    pub actual_lift_off_mass_kg: f64,
    /// Lift-off mass of the optimum for the same Δv and payload, kg.
    pub optimal_lift_off_mass_kg: f64,
    /// actual − optimal lift-off mass, kg (≥ 0).
    pub lift_off_saving_kg: f64,
    /// Payload of the actual vehicle, kg.
    pub actual_payload_kg: f64,
    /// Payload of the optimum at the actual lift-off mass and the same Δv, kg.
    pub optimal_payload_kg: f64,
    /// optimal − actual payload, kg (≥ 0).
    pub payload_gain_kg: f64,
}

/// One stage of the optimal split for a stated Δv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SplitRow {
    /// Stage name.
    pub name: String,
    /// I_s: the stage's vacuum exhaust velocity, m/s.
    pub specific_impulse_m_s: f64,
    /// s = (dry + propellant)/dry of the file's stage (S2-5.5).
    pub structural_parameter: f64,
    /// Z_n (S2-5.21).
    pub z: f64,
    /// Δv of the stage I_s ln Z_n (S2-5.20), m/s.
    pub dv_m_s: f64,
    /// M_n: mass at ignition with everything above (S2-5.16, 5.22), kg.
    pub mass_at_ignition_kg: f64,
    /// M_n/m_PL (S2-5.26).
    pub mass_at_ignition_over_payload: f64,
    /// m_n: the stage itself (S2-5.23, 5.27), kg.
    pub stage_mass_kg: f64,
    /// m_n^(t): its structure (S2-5.24, 5.28), kg.
    pub structure_mass_kg: f64,
    /// m_n^(p): its propellant (S2-5.25, 5.29), kg.
    pub propellant_mass_kg: f64,
    /// The file's structure (dry) mass, kg, for comparison.
    pub file_structure_mass_kg: f64,
    /// The file's propellant mass, kg, for comparison.
    pub file_propellant_mass_kg: f64,
}

/// The optimal split of a stated Δv (S2-5.30) and the resulting masses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DvSplit {
    /// The stated Δv, m/s.
    pub dv_m_s: f64,
    /// Payload (the file's), kg.
    pub payload_kg: f64,
    /// Limit Σ I_s ln s of these stages (S2-5.10, 5.20), m/s.
    pub limit_m_s: f64,
    /// Common value I_s(1 − Z_n/s_n) (S2-5.30), m/s.
    pub lagrange_value_m_s: f64,
    /// Lift-off mass M_1 (S2-5.19), kg.
    pub lift_off_mass_kg: f64,
    /// Lift-off mass of the file's vehicle, kg.
    pub actual_lift_off_mass_kg: f64,
    /// Serial Δv of the file's vehicle (S2-5.20), m/s.
    pub actual_serial_dv_m_s: f64,
    /// Stages, first at index 0.
    pub stages: Vec<SplitRow>,
}

/// The optimal split (S2-5.30) of a stated Δv `dv_m_s` between the stages of
/// `vehicle`, each taken as a serial stage with I_s = its vacuum exhaust
/// velocity and s = (dry + propellant)/dry (S2-5.5), for the vehicle's
/// payload; masses from (S2-5.16…5.29) ([`multistage::optimal_split`]).
///
/// Units: m/s, kg.
///
/// Errors: invalid vehicle values, a payload of zero (S2-5.30 sizes stages
/// for a payload > 0: `NonPositive`), a negative or non-finite Δv, and
/// `BeyondLimit` (carrying the limit Σ I_s ln s) when Δv reaches it.
///
/// ```
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let split = ascent_core::budget::split_for_dv(&z.vehicle, 3000.0)?;
/// assert_eq!(split.stages.len(), z.vehicle.stages.len());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn split_for_dv(vehicle: &Vehicle, dv_m_s: f64) -> Result<DvSplit> {
    vehicle.validate()?;
    non_negative("delta-v", dv_m_s)?;
    positive("payload mass", vehicle.payload_kg)?;
    // Stage I_s in vacuum does not depend on the reference pressure.
    let actual = actual_stages(vehicle, 0.0)?;
    let perf = multistage::actual_performance(&actual, vehicle.payload_kg)?;
    let design = perf.design();
    let limit = multistage::vehicle_limit(&design)?;
    let opt = multistage::optimal_split(&design, dv_m_s, vehicle.payload_kg)?;
    let stages = vehicle
        .stages
        .iter()
        .zip(&design)
        .zip(&opt.vehicle.stages)
        .map(|((st, d), m)| SplitRow {
            name: st.name.clone(),
            specific_impulse_m_s: d.specific_impulse_m_s,
            structural_parameter: d.structural_parameter,
            z: m.z,
            dv_m_s: m.dv_m_s,
            mass_at_ignition_kg: m.mass_at_ignition_kg,
            mass_at_ignition_over_payload: m.mass_at_ignition_kg / vehicle.payload_kg,
            stage_mass_kg: m.stage_mass_kg,
            structure_mass_kg: m.structure_mass_kg,
            propellant_mass_kg: m.propellant_mass_kg,
            file_structure_mass_kg: st.dry_mass_kg,
            file_propellant_mass_kg: st.propellant_kg,
        })
        .collect();
    Ok(DvSplit {
        dv_m_s,
        payload_kg: vehicle.payload_kg,
        limit_m_s: limit,
        lagrange_value_m_s: opt.lagrange_value_m_s,
        lift_off_mass_kg: opt.vehicle.lift_off_mass_kg,
        actual_lift_off_mass_kg: perf.lift_off_mass_kg,
        actual_serial_dv_m_s: perf.total_dv_m_s,
        stages,
    })
}

fn actual_stages(vehicle: &Vehicle, p_sl: f64) -> Result<Vec<multistage::ActualStage>> {
    vehicle
        .stages
        .iter()
        .map(|st| {
            Ok(multistage::ActualStage {
                specific_impulse_m_s: tsiolkovsky::combined_exhaust_velocity(&flows(&[st], 0.0, p_sl))?,
                structure_mass_kg: st.dry_mass_kg,
                propellant_mass_kg: st.propellant_kg,
            })
        })
        .collect()
}

/// `Ok(Err(note))` when the comparison does not apply.
pub(super) fn staging(vehicle: &Vehicle, p_sl: f64) -> Result<std::result::Result<Staging, StagingNote>> {
    if vehicle.payload_kg <= 0.0 {
        return Ok(Err(StagingNote::NoPayload));
    }
    let actual = actual_stages(vehicle, p_sl)?;
    let perf = multistage::actual_performance(&actual, vehicle.payload_kg)?;
    let design = perf.design();
    let opt = match multistage::optimal_split(&design, perf.total_dv_m_s, vehicle.payload_kg) {
        Ok(o) => o,
        Err(e @ (EstimateError::BeyondLimit { .. } | EstimateError::NonFinite { .. })) => {
            return Ok(Err(StagingNote::CannotBeSized(e)));
        }
        Err(e) => return Err(e),
    };
    // All masses of the optimum are proportional to the payload.
    let per_payload = opt.vehicle.lift_off_mass_kg / vehicle.payload_kg;
    let optimal_payload = finite("optimal payload", perf.lift_off_mass_kg / per_payload)?;
    let stages = vehicle
        .stages
        .iter()
        .zip(&perf.stages)
        .zip(&opt.vehicle.stages)
        .map(|((st, a), o)| StagingRow {
            name: st.name.clone(),
            specific_impulse_m_s: a.specific_impulse_m_s,
            structural_parameter: a.structural_parameter,
            actual_z: a.z,
            actual_dv_m_s: a.dv_m_s,
            optimal_z: o.z,
            optimal_dv_m_s: o.dv_m_s,
            optimal_structure_mass_kg: o.structure_mass_kg,
            optimal_propellant_mass_kg: o.propellant_mass_kg,
        })
        .collect();
    Ok(Ok(Staging {
        stages,
        serial_dv_m_s: perf.total_dv_m_s,
        lagrange_value_m_s: opt.lagrange_value_m_s,
        actual_lift_off_mass_kg: perf.lift_off_mass_kg,
        optimal_lift_off_mass_kg: opt.vehicle.lift_off_mass_kg,
        lift_off_saving_kg: perf.lift_off_mass_kg - opt.vehicle.lift_off_mass_kg,
        actual_payload_kg: vehicle.payload_kg,
        optimal_payload_kg: optimal_payload,
        payload_gain_kg: optimal_payload - vehicle.payload_kg,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Body;
    use crate::estimate::budget::test_support::*;
    use crate::estimate::budget::{budget, BudgetOptions};
    use crate::estimate::EstimateError;
    use approx::assert_relative_eq;

    #[test]
    fn staging_optimum_is_lighter_and_carries_more() {
        for v in [zmap().0, two_stage(800.0)] {
            let b = budget(&v, &mission(Body::kerbin(), 80e3), &BudgetOptions::default()).unwrap();
            let st = b.staging.unwrap();
            assert!(st.optimal_lift_off_mass_kg <= st.actual_lift_off_mass_kg * (1.0 + 1e-12));
            assert!(st.lift_off_saving_kg >= -1e-9 && st.payload_gain_kg >= -1e-9);
            let opt_dv: f64 = st.stages.iter().map(|r| r.optimal_dv_m_s).sum();
            assert_relative_eq!(opt_dv, st.serial_dv_m_s, max_relative = 1e-9);
            // The optimum with the larger payload has the actual lift-off mass.
            let design: Vec<multistage::StageDesign> = st
                .stages
                .iter()
                .map(|r| multistage::StageDesign {
                    specific_impulse_m_s: r.specific_impulse_m_s,
                    structural_parameter: r.structural_parameter,
                })
                .collect();
            let o = multistage::optimal_split(&design, st.serial_dv_m_s, st.optimal_payload_kg).unwrap();
            assert_relative_eq!(o.vehicle.lift_off_mass_kg, st.actual_lift_off_mass_kg, max_relative = 1e-9);
        }
        // No payload: not applicable, said so.
        let b = budget(&two_stage(0.0), &mission(Body::kerbin(), 80e3), &BudgetOptions::default()).unwrap();
        assert!(b.staging.is_none() && b.staging_note == Some(StagingNote::NoPayload));
    }

    #[test]
    fn split_for_a_stated_dv() {
        let (v, _) = zmap();
        let s = split_for_dv(&v, 10_000.0).unwrap();
        let dv: f64 = s.stages.iter().map(|r| r.dv_m_s).sum();
        assert_relative_eq!(dv, 10_000.0, max_relative = 1e-9);
        let stages: f64 = s.stages.iter().map(|r| r.stage_mass_kg).sum();
        assert_relative_eq!(s.lift_off_mass_kg, stages + v.payload_kg, max_relative = 1e-12);
        for r in &s.stages {
            assert_relative_eq!(r.stage_mass_kg, r.structure_mass_kg + r.propellant_mass_kg, max_relative = 1e-12);
            assert_relative_eq!(
                r.mass_at_ignition_over_payload * v.payload_kg,
                r.mass_at_ignition_kg,
                max_relative = 1e-12
            );
        }
        assert_relative_eq!(s.stages[0].mass_at_ignition_kg, s.lift_off_mass_kg, max_relative = 1e-15);
        // Beyond the limit: an error carrying the limit.
        let limit = s.limit_m_s;
        match split_for_dv(&v, 99_000.0) {
            Err(EstimateError::BeyondLimit { limit: l, .. }) => assert_relative_eq!(l, limit),
            other => panic!("expected BeyondLimit, got {other:?}"),
        }
        assert!(split_for_dv(&v, f64::NAN).is_err());
        assert!(split_for_dv(&v, -1.0).is_err());
        assert!(matches!(split_for_dv(&two_stage(0.0), 3000.0), Err(EstimateError::NonPositive { .. })));
    }
}
