//! The path constraints the optimal ascent holds (issue 18, item 2): the
//! largest dynamic pressure q and the largest q·α of `[mission.path]`, each
//! one inequality of the program.
//!
//! A peak over the flight is not a smooth function of the controls (the
//! instant of the peak jumps between integration steps), so each is
//! aggregated over the flight's telemetry at fixed times — the dense
//! output at [`SAMPLE_S`] intervals, smooth in the controls — by the
//! Kreisselmeier–Steinhauser function KS = max gₖ + ln Σ exp(ρ(gₖ − max g))/ρ
//! of gₖ = value/limit − 1 (Kreisselmeier and Steinhauser, 1979; Martins
//! and Ning, *Engineering Design Optimization*, 2021, §5.7), a smooth upper
//! bound of the largest gₖ, above it by at most ln N / ρ. The limit is
//! taken [`MARGIN`] tighter, so that the peak the flight reports (over
//! every step, between the samples too) stays within it.
//!
//! α is each sample's own ([`Sample::alpha_rad`]): the angle between the
//! thrust as flown (pitch and yaw) and the velocity relative to the air
//! (the rotating atmosphere and its wind), as the flight's path check
//! measures it, while the engines burn in air.

use crate::flight::{Sample, TelemetrySink};
use crate::mission::Mission;
use std::ops::ControlFlow;

/// The telemetry interval the aggregates read, s.
pub const SAMPLE_S: f64 = 0.5;

/// The KS function's sharpness ρ.
pub const RHO: f64 = 200.0;

/// The fraction by which each limit is tightened.
pub const MARGIN: f64 = 2e-3;

/// The limits a mission declares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLimits {
    /// Largest q, Pa.
    pub max_q_pa: Option<f64>,
    /// Largest q·α, Pa·rad.
    pub max_q_alpha_pa_rad: Option<f64>,
}

impl PathLimits {
    /// The mission's limits (none on an airless body or when switched off).
    pub fn of(mission: &Mission) -> PathLimits {
        let air = !matches!(mission.body.atmosphere, crate::atmosphere::Atmosphere::Vacuum);
        let keep = |x: Option<f64>| x.filter(|v| air && v.is_finite() && *v > 0.0);
        PathLimits { max_q_pa: keep(mission.path.max_q_pa), max_q_alpha_pa_rad: keep(mission.path.max_q_alpha_pa_rad) }
    }

    /// How many inequalities they make.
    pub fn count(&self) -> usize {
        usize::from(self.max_q_pa.is_some()) + usize::from(self.max_q_alpha_pa_rad.is_some())
    }
}

/// A streaming KS aggregate.
#[derive(Debug, Clone, Copy)]
struct Ks {
    max: f64,
    sum: f64,
}

impl Ks {
    const EMPTY: Ks = Ks { max: f64::NEG_INFINITY, sum: 0.0 };

    fn add(&mut self, g: f64) {
        if !g.is_finite() {
            return;
        }
        if g > self.max {
            self.sum = self.sum * (RHO * (self.max - g)).exp() + 1.0;
            self.max = g;
        } else {
            self.sum += (RHO * (g - self.max)).exp();
        }
    }

    fn value(&self) -> f64 {
        if self.sum > 0.0 {
            self.max + self.sum.ln() / RHO
        } else {
            -1.0
        }
    }
}

/// The sink that aggregates a flight's samples.
pub(super) struct Aggregate {
    limits: PathLimits,
    q: Ks,
    q_alpha: Ks,
}

impl Aggregate {
    pub(super) fn new(limits: PathLimits) -> Aggregate {
        Aggregate { limits, q: Ks::EMPTY, q_alpha: Ks::EMPTY }
    }

    /// The constraints, in the order of [`PathLimits::count`]: q, then q·α.
    pub(super) fn values(&self) -> Vec<f64> {
        let mut out = Vec::new();
        if self.limits.max_q_pa.is_some() {
            out.push(self.q.value());
        }
        if self.limits.max_q_alpha_pa_rad.is_some() {
            out.push(self.q_alpha.value());
        }
        out
    }
}

impl TelemetrySink for Aggregate {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        let q = s.dynamic_pressure_pa;
        if let Some(limit) = self.limits.max_q_pa {
            self.q.add(q / (limit * (1.0 - MARGIN)) - 1.0);
        }
        // α as the flight's own path check measures it: against the air
        // (the wind's too), the thrust as flown (the yaw's too).
        if let Some(limit) = self.limits.max_q_alpha_pa_rad.filter(|_| s.alpha_rad.is_finite()) {
            self.q_alpha.add(q * s.alpha_rad / (limit * (1.0 - MARGIN)) - 1.0);
        }
        ControlFlow::Continue(())
    }

    fn ground_track(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ks_bounds_the_largest_value_from_above_by_at_most_ln_n_over_rho() {
        let mut k = Ks::EMPTY;
        let values = [-0.5, 0.1, 0.2, 0.05, -1.0];
        for v in values {
            k.add(v);
        }
        let ks = k.value();
        assert!(ks >= 0.2 && ks <= 0.2 + (values.len() as f64).ln() / RHO, "{ks}");
        // One value: exactly it.
        let mut one = Ks::EMPTY;
        one.add(0.3);
        assert!((one.value() - 0.3).abs() < 1e-15);
    }
}
