//! Engine groups that shut down early, on the staging walk: a stage's
//! `cutoff` at a time since its ignition, or when the vehicle's thrust
//! acceleration rises through a value (the Saturn V's centre engines). The
//! stage burns on with its other groups, at their thrust and mass flow, as
//! in flight; until this module, the walk burnt every group to the stage's
//! burnout, so the closed loop planned a Saturn V's S-II on five J-2s after
//! the centre one was off (its time to go fell 0.81 s a second, and the
//! cycles disagreed all through the burn: BENCHMARKS.md, "The plan's engine
//! cut-offs").
//!
//! A cut-off at a time is placed exactly on the walk's clock: the stretch it
//! falls in ends there, as for a timed trigger. One at an acceleration ends
//! the stretch where the vacuum, full-throttle acceleration F/m reaches it
//! (the mass falls linearly in a stretch, so that instant is exact). A walk
//! from mid-flight is told which groups are off already and when the
//! stages burning ignited ([`Burns::engines`]); a stage that ignites on the
//! walk ignites on its clock.

use super::Burns;
use crate::vehicle::sequence::CutoffAt;
use crate::vehicle::Vehicle;

/// Relative tolerance of "the clock has reached a cut-off's time" (as the
/// jettisons' `DUE_RELATIVE`).
const DUE_RELATIVE: f64 = 1e-12;

/// The walk's engine state: one flag per engine group (stage-major, off
/// when set) and each stage's ignition on the walk's clock.
#[derive(Debug, Clone, Default)]
pub(super) struct Engines {
    /// Index of stage i's first group in `off`.
    from: Vec<usize>,
    off: Vec<bool>,
    ignited_s: Vec<Option<f64>>,
}

impl Engines {
    /// The state for `v`: empty (nothing to track) when no stage has a cut-off.
    pub(super) fn of(v: &Vehicle) -> Engines {
        let any = (0..v.stages.len()).any(|i| v.sequence.stage(i).is_some_and(|e| !e.cutoffs.is_empty()));
        if !any {
            return Engines::default();
        }
        let mut from = Vec::with_capacity(v.stages.len());
        let mut n = 0;
        for st in &v.stages {
            from.push(n);
            n += st.engines.len();
        }
        Engines { from, off: vec![false; n], ignited_s: vec![None; v.stages.len()] }
    }

    fn tracked(&self) -> bool {
        !self.off.is_empty()
    }

    fn is_off(&self, i: usize, j: usize) -> bool {
        self.from.get(i).and_then(|&k| self.off.get(k + j)).copied().unwrap_or(false)
    }
}

impl Burns<'_> {
    /// The engine groups the flight has shut down already (`off(stage,
    /// group)`) and when the stages burning now ignited (`ignition_s(stage)`,
    /// s since lift-off on the walk's clock; `None`: now): a walk from a
    /// state in flight. Without it the walk starts with every group running
    /// and the burning stages ignited at its start.
    pub fn engines(mut self, off: impl Fn(usize, usize) -> bool, ignition_s: impl Fn(usize) -> Option<f64>) -> Self {
        if !self.engines.tracked() {
            return self;
        }
        let v = self.vehicle;
        for i in 0..self.state.len() {
            for j in 0..v.stages[i].engines.len() {
                if off(i, j) {
                    let k = self.engines.from[i] + j;
                    self.engines.off[k] = true;
                }
            }
            if self.state[i].ignited {
                self.engines.ignited_s[i] = ignition_s(i).or(self.engines.ignited_s[i]);
            }
        }
        self
    }

    /// Note the ignition of stage `i` now (if the walk had not seen it).
    pub(super) fn note_ignition(&mut self, i: usize) {
        let now = self.now();
        if let Some(t) = self.engines.ignited_s.get_mut(i) {
            t.get_or_insert(now);
        }
    }

    /// Stage `i`'s engine groups still running.
    fn running(&self, i: usize) -> impl Iterator<Item = &crate::vehicle::Engine> + '_ {
        let e = &self.engines;
        self.vehicle.stages[i].engines.iter().enumerate().filter(move |(j, _)| !e.is_off(i, *j)).map(|(_, g)| g)
    }

    /// Stage `i`'s full-throttle mass flow with its running groups, kg/s.
    pub(super) fn flow(&self, i: usize) -> f64 {
        if !self.engines.tracked() {
            return self.vehicle.stages[i].mass_flow();
        }
        self.running(i).map(|g| g.total_mass_flow()).sum()
    }

    /// Stage `i`'s vacuum thrust with its running groups, N.
    pub(super) fn vacuum_thrust(&self, i: usize) -> f64 {
        if !self.engines.tracked() {
            return self.vehicle.stages[i].thrust(0.0, 0.0);
        }
        self.running(i).map(|g| g.thrust(0.0, 0.0)).sum()
    }

    /// The cut-offs of the burning stages that are due now, at mass `m_kg`
    /// and vacuum thrust `thrust_n`: their groups are off. True when one was.
    pub(super) fn cut_due(&mut self, stages: &[usize], m_kg: f64, thrust_n: f64) -> bool {
        if !self.engines.tracked() {
            return false;
        }
        let v = self.vehicle;
        let now = self.now();
        let mut any = false;
        for &i in stages {
            let Some(ev) = v.sequence.stage(i) else { continue };
            for c in &ev.cutoffs {
                if self.engines.is_off(i, c.engine) {
                    continue;
                }
                let due = match c.at {
                    CutoffAt::Time(ts) => self.engines.ignited_s[i]
                        .is_some_and(|ign| ign + ts <= now + DUE_RELATIVE * (ign + ts).abs().max(1.0)),
                    CutoffAt::AccelerationG(a) => {
                        m_kg > 0.0 && thrust_n / m_kg >= a * crate::body::G0 * (1.0 - DUE_RELATIVE)
                    }
                };
                if due {
                    let k = self.engines.from[i] + c.engine;
                    self.engines.off[k] = true;
                    any = true;
                }
            }
        }
        any
    }

    /// Full-throttle seconds from now to the first cut-off of the burning
    /// `stages` (mass `m_kg`, total vacuum thrust `thrust_n` and mass flow
    /// `flow_kg_s` constant through the stretch); infinite for none.
    pub(super) fn to_next_cutoff(&self, stages: &[usize], m_kg: f64, thrust_n: f64, flow_kg_s: f64) -> f64 {
        if !self.engines.tracked() {
            return f64::INFINITY;
        }
        let v = self.vehicle;
        let now = self.now();
        let mut next = f64::INFINITY;
        for &i in stages {
            let Some(ev) = v.sequence.stage(i) else { continue };
            for c in ev.cutoffs.iter().filter(|c| !self.engines.is_off(i, c.engine)) {
                let dt = match c.at {
                    CutoffAt::Time(ts) => self.engines.ignited_s[i].map_or(f64::INFINITY, |ign| ign + ts - now),
                    // F/(m − ṁ·t) = a·g0 at t = (m − F/(a·g0))/ṁ.
                    CutoffAt::AccelerationG(a) => (m_kg - thrust_n / (a * crate::body::G0)) / flow_kg_s,
                };
                if dt > 0.0 {
                    next = next.min(dt);
                }
            }
        }
        next
    }
}
