//! The search space: the law's tunables in scaled coordinates.

use super::types::*;
use crate::guidance::law::TuneContext;
use crate::mission::Mission;
use crate::staging::{self};
use crate::vehicle::Vehicle;

/// One searched parameter, in scaled coordinates u ∈ [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axis {
    pub(super) name: String,
    pub(super) lower: f64,
    pub(super) upper: f64,
    pub(super) log: bool,
}

impl Axis {
    /// The scaled coordinate of `x`, the inverse of [`Axis::value`] (clamped to [0, 1]).
    pub(super) fn unit(&self, x: f64) -> f64 {
        let u = if self.log {
            (x / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (x - self.lower) / (self.upper - self.lower)
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        }
    }

    pub(super) fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let x = if self.log {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + (self.upper - self.lower) * u
        };
        x.clamp(self.lower, self.upper)
    }
}

/// The program's parameters and how to put them into a mission: the law's
/// tunables (its own ranges, [`crate::guidance::Law::tunables`]) and, for a
/// table law, the abscissae of its knots.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Space {
    pub(super) axes: Vec<Axis>,
    pub(super) knots: Option<Vec<f64>>,
}

/// How the search walks a space.
pub(super) enum Shape {
    /// One parameter: a scan, then a golden-section search.
    Line,
    /// Two parameters (a gravity turn's trigger and angle): a grid, then Nelder–Mead.
    Plane,
    /// A table's knots: a scan of a one-parameter family, then its scale
    /// (a long table) or Nelder–Mead on every knot.
    Table,
}

/// Longest first burn considered, s (a bound on τ's range).
pub(super) const MAX_FIRST_BURN_S: f64 = 1e5;

/// The burn time T₁ of the first group from the pad (the staging walk
/// until the first group's last stage is empty), s; 100 s when the walk
/// gives none.
pub(super) fn first_burn_s(vehicle: &Vehicle) -> f64 {
    let groups = vehicle.burn_groups();
    let first_end = groups.first().map_or(0, |g| g.end);
    let mut t1 = 0.0;
    for b in staging::burns(vehicle, &staging::pad_state(vehicle)) {
        if b.stages.iter().any(|&i| i >= first_end) {
            break;
        }
        t1 += b.duration_s;
    }
    if t1.is_finite() && t1 > 0.0 {
        t1.min(MAX_FIRST_BURN_S)
    } else {
        100.0
    }
}

/// The search space of `mission`'s program, its ranges derived from
/// `vehicle` by the law ([`crate::guidance::Law::tunables`]).
pub(super) fn space(vehicle: &Vehicle, mission: &Mission) -> Space {
    let law = mission.guidance.law();
    let ctx = TuneContext { first_burn_s: first_burn_s(vehicle), pad_altitude_m: mission.launch.altitude_m };
    let axes = law
        .tunables(&ctx)
        .into_iter()
        .map(|t| Axis { name: t.name, lower: t.lower, upper: t.upper, log: t.log })
        .collect();
    Space { axes, knots: law.knots() }
}

impl Space {
    pub(super) fn shape(&self) -> Shape {
        match (&self.knots, self.axes.len()) {
            (Some(_), _) => Shape::Table,
            (None, 2) => Shape::Plane,
            (None, _) => Shape::Line,
        }
    }

    /// A table too long to move every knot: the family's one coordinate.
    pub(super) fn long_table(&self) -> bool {
        self.knots.is_some() && self.axes.len() > MAX_TUNED_KNOTS
    }

    /// Number of coordinates the refinement moves.
    pub(super) fn dims(&self) -> usize {
        if self.long_table() {
            1
        } else {
            self.axes.len()
        }
    }

    /// The parameter values at scaled point `u`.
    pub(super) fn values(&self, u: &[f64]) -> Vec<f64> {
        if self.long_table() {
            self.family(u[0])
        } else {
            self.axes.iter().zip(u).map(|(a, &x)| a.value(x)).collect()
        }
    }

    /// A pitch table's scan family: pitch_i = 90°·exp(−(x_i − x_0)/s), s
    /// from 2 % to 5 × the table's span (log in `w` ∈ [0, 1]), deg.
    pub(super) fn family(&self, w: f64) -> Vec<f64> {
        let Some(xs) = &self.knots else { return Vec::new() };
        let (x0, x1) = (xs.first().copied().unwrap_or(0.0), xs.last().copied().unwrap_or(1.0));
        let span = if x1 > x0 { x1 - x0 } else { 1.0 };
        let s = 0.02 * span * 250f64.powf(w.clamp(0.0, 1.0));
        xs.iter().map(|&x| 90.0 * (-(x - x0) / s).exp()).collect()
    }

    /// The scaled point of a family member (table knots of `family(w)`).
    pub(super) fn family_point(&self, w: f64) -> Vec<f64> {
        if self.knots.is_some() && !self.long_table() {
            self.family(w).iter().map(|p| (p / 90.0).clamp(0.0, 1.0)).collect()
        } else {
            vec![w]
        }
    }

    /// The mission with the parameter values `x` (in the keys' units).
    pub(super) fn mission(&self, base: &Mission, x: &[f64]) -> Mission {
        let mut m = base.clone();
        let law = m.guidance.law_mut();
        for (a, &v) in self.axes.iter().zip(x) {
            law.set(&a.name, v);
        }
        m
    }

    /// The scaled coordinates of the mission's own program, where the
    /// space has one coordinate per parameter (not a long table's family).
    pub(super) fn units_of(&self, mission: &Mission) -> Option<Vec<f64>> {
        if self.long_table() {
            return None;
        }
        let law = mission.guidance.law();
        self.axes.iter().map(|a| law.get(&a.name).map(|x| a.unit(x))).collect()
    }

    /// The parameters reported for values `x`.
    pub(super) fn parameters(&self, x: &[f64]) -> Vec<TunedParameter> {
        self.axes
            .iter()
            .zip(x)
            .map(|(a, &v)| TunedParameter { name: a.name.clone(), value: v, lower: a.lower, upper: a.upper })
            .collect()
    }
}
