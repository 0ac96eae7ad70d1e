//! The largest payload with a zero margin: bisection on the payload mass,
//! recomputing both sides of the budget at every step.

use serde::Serialize;

use super::super::{bisect, finite, EstimateError, Result};
use super::required::lift_off;
use super::{evaluate, margins, BudgetOptions};
use crate::mission::Mission;
use crate::vehicle::Vehicle;

/// The largest payload for a zero margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaxPayload {
    /// The largest payload with a margin ≥ 0, kg; `None` if no payload ≥ 0 works.
    pub payload_kg: Option<f64>,
    /// The margin at that payload (0 to solver precision), m/s.
    pub margin_m_s: Option<f64>,
    /// Lift-off mass with that payload, kg.
    pub lift_off_mass_kg: Option<f64>,
    /// How it was found, or why there is none (the binary words it; not
    /// serialised by the core, as the budget's other notes).
    #[serde(skip)]
    pub note: PayloadNote,
}

/// How the largest payload was found, or why there is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PayloadNote {
    /// Bisection on the payload mass, recomputing the vehicle's Δv and the
    /// target's V_ch at every step.
    Bisection,
    /// The vehicle cannot lift off even without payload (W_s ≤ 1).
    NoLiftOff,
    /// Even without payload the margin is negative: this margin, m/s.
    NegativeMargin(f64),
}

/// Margin with payload `payload_kg`; `None` when the vehicle cannot lift off.
fn margin_with_payload(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &BudgetOptions,
    payload_kg: f64,
) -> Result<Option<f64>> {
    let mut v = vehicle.clone();
    v.payload_kg = payload_kg;
    Ok(margins(&evaluate(&v, mission, options)?).0)
}

/// The largest payload with a margin ≥ 0 (see the budget's module docs).
pub(super) fn max_payload(vehicle: &Vehicle, mission: &Mission, options: &BudgetOptions) -> Result<MaxPayload> {
    let none = |note: PayloadNote| MaxPayload { payload_kg: None, margin_m_s: None, lift_off_mass_kg: None, note };
    let empty = vehicle.lift_off_mass() - vehicle.payload_kg;
    match margin_with_payload(vehicle, mission, options, 0.0)? {
        None => return Ok(none(PayloadNote::NoLiftOff)),
        Some(m) if m < 0.0 => return Ok(none(PayloadNote::NegativeMargin(m))),
        Some(_) => {}
    }
    // Upper end of the bracket: the payload at which W_s = 1 (no lift-off).
    let pad = lift_off(vehicle, mission)?;
    let mut hi = finite("payload bracket", (pad.thrust_n / pad.gravity_m_s2 - empty).max(1.0))?;
    let mut bracketed = false;
    for _ in 0..200 {
        match margin_with_payload(vehicle, mission, options, hi)? {
            Some(m) if m >= 0.0 => hi = finite("payload bracket", 2.0 * hi + 1.0)?,
            _ => {
                bracketed = true;
                break;
            }
        }
    }
    if !bracketed {
        return Err(EstimateError::NoConvergence { what: "largest payload bracket", iterations: 200, residual: hi });
    }
    let (lo, _) = bisect("largest payload", 0.0, hi, |mid| {
        Ok(matches!(margin_with_payload(vehicle, mission, options, mid)?, Some(m) if m >= 0.0))
    })?;
    let margin = margin_with_payload(vehicle, mission, options, lo)?;
    Ok(MaxPayload {
        payload_kg: Some(lo),
        margin_m_s: margin,
        lift_off_mass_kg: Some(empty + lo),
        note: PayloadNote::Bisection,
    })
}

#[cfg(test)]
mod tests {
    use crate::body::Body;
    use crate::estimate::budget::test_support::*;
    use crate::estimate::budget::{budget, BudgetOptions};
    use approx::assert_relative_eq;

    #[test]
    fn margin_sign_and_max_payload() {
        let m = mission(airless(Body::kerbin()), 100e3);
        let light = budget(&two_stage(500.0), &m, &BudgetOptions::default()).unwrap();
        assert!(light.margin_m_s.unwrap() > 0.0);
        let max = light.max_payload.payload_kg.unwrap();
        assert!(max > 500.0);
        assert!(light.max_payload.margin_m_s.unwrap().abs() < 1e-6);
        // Recomputed with that payload: margin zero, slightly more: negative.
        let at = budget(&two_stage(max), &m, &BudgetOptions::default()).unwrap();
        assert!(at.margin_m_s.unwrap().abs() < 1e-6, "margin {}", at.margin_m_s.unwrap());
        let heavy = budget(&two_stage(max + 50.0), &m, &BudgetOptions::default()).unwrap();
        assert!(heavy.margin_m_s.unwrap() < 0.0);
        assert_relative_eq!(heavy.max_payload.payload_kg.unwrap(), max, max_relative = 1e-9);
        // The Z-MAP on the seed's Kerbin, and with drag on KSP's Kerbin.
        let (v, zm) = zmap();
        let b = budget(&v, &zm, &BudgetOptions::default()).unwrap();
        assert!(b.max_payload.payload_kg.unwrap() > v.payload_kg);
        assert!(b.max_payload.margin_m_s.unwrap().abs() < 1e-6);
        let mut dragged = zm.clone();
        dragged.body = Body::kerbin();
        dragged.drag = true;
        let b = budget(&v, &dragged, &BudgetOptions::default()).unwrap();
        assert!(b.max_payload.margin_m_s.unwrap().abs() < 1e-6);
        // Far beyond: no payload works (one stage, limit 3000 ln 10 < 7 km/s).
        let far = mission(airless(Body::earth()), 200e3);
        let single = vehicle(vec![stage("only", 1000.0, 9000.0, vec![engine(1, 100.0, 2600.0, 3000.0)], false)], 500.0);
        let b = budget(&single, &far, &BudgetOptions::default()).unwrap();
        assert!(b.margin_m_s.unwrap() < 0.0);
        assert!(b.max_payload.payload_kg.is_none());
        assert!(matches!(b.max_payload.note, super::PayloadNote::NoLiftOff | super::PayloadNote::NegativeMargin(_)));
    }
}
