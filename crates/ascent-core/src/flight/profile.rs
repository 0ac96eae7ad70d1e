//! The sequencer's side of a vehicle's event plan ([`crate::vehicle::sequence`]):
//! stage throttle profiles and buckets (the segment's commanded throttle),
//! engine groups shutting down early, and coasts before a stage ignites.
//! Jettisons are in `jettison.rs`.
//!
//! Every change here is applied at a segment boundary: [`Sequencer::arm_vehicle_events`]
//! arms the event functions that end a segment where a change is due, and
//! [`Sequencer::apply_due`] (run at each of them and before every segment)
//! applies whatever is due. Each condition is tested with the same
//! expression as its event function, so a located event is always applied.
//! A vehicle without a plan skips all of it and flies exactly as before.

use super::names::{EventName, Phase, Tag};
use super::plan::Window;
use super::sequencer::Sequencer;
use crate::body::G0;
use crate::dynamics::{EventKind, Segment};
use crate::guidance::{OwnThrottle, ThrottleCommand};
use crate::vehicle::sequence::{BucketWindow, CutoffAt};

/// Push an event function and its tag.
pub(super) fn push(seg: &mut Segment, tags: &mut Vec<Tag>, k: EventKind) {
    seg.push_event(k);
    tags.push(Tag::Vehicle);
}

impl Sequencer<'_> {
    /// Full-throttle mass flow of stage `i` with its running engine groups, kg/s.
    pub(super) fn stage_flow(&self, i: usize) -> f64 {
        let st = &self.vehicle.stages[i];
        if !self.ev.any {
            return st.mass_flow();
        }
        st.engines.iter().enumerate().filter(|(j, _)| !self.ev.is_cut(i, *j)).map(|(_, e)| e.total_mass_flow()).sum()
    }

    fn powered(&self) -> bool {
        self.engines_on && matches!(self.phase, Phase::Pad | Phase::Ascent | Phase::Circularise | Phase::ClosedLoop)
    }

    fn ignition(&self, i: usize) -> f64 {
        self.times[i].ignition.unwrap_or(self.t)
    }

    /// The commanded throttle of the next segment.
    pub(super) fn throttle_command(&self) -> ThrottleCommand {
        if !self.ev.any {
            return ThrottleCommand::FULL;
        }
        self.throttle_plan().0
    }

    /// The burning stage with its own throttle (`own_throttle`) while a
    /// stage without one burns beside it.
    pub(super) fn own_stage(&self) -> Option<usize> {
        if !self.ev.any || !self.engines_on {
            return None;
        }
        let own = |i: usize| self.vehicle.sequence.stage(i).is_some_and(|e| e.own_throttle || e.thrust_curve.is_some());
        let burning = || self.fuel.burning().iter().copied();
        let k = burning().find(|&i| own(i))?;
        // A thrust curve is its own command even alone (solids do not throttle).
        (self.curve(k).is_some() || burning().any(|i| !own(i))).then_some(k)
    }

    /// Stage `i`'s thrust curve, if it has one.
    pub(super) fn curve(&self, i: usize) -> Option<&crate::vehicle::curve::ThrustCurve> {
        self.vehicle.sequence.stage(i).and_then(|e| e.thrust_curve.as_ref())
    }

    /// When stage `i`'s thrust curve ends (its burnout at the latest), s.
    pub(super) fn curve_end(&self, i: usize) -> Option<f64> {
        self.curve(i).map(|c| self.ignition(i) + c.end_s())
    }

    /// The own-throttle stage's running engines and command for a segment
    /// starting now (zero mass flow without one).
    pub(super) fn own_throttle(&self) -> OwnThrottle {
        let Some(k) = self.own_stage() else {
            return OwnThrottle::default();
        };
        let command = ThrottleCommand { t0_s: self.t, ..self.plan_of(|i| i == k).0 };
        let mut o = OwnThrottle { command, ..OwnThrottle::default() };
        for (j, e) in self.vehicle.stages[k].engines.iter().enumerate() {
            if !self.ev.is_cut(k, j) {
                let mdot = e.total_mass_flow();
                o.thrust_vac_n += mdot * e.exhaust_velocity_vac_m_s;
                o.thrust_pressure_n += mdot * (e.exhaust_velocity_sl_m_s - e.exhaust_velocity_vac_m_s);
                o.mass_flow_kg_s += mdot;
            }
        }
        o
    }

    /// The own-throttle stage's propellant now, kg (0 without one).
    pub(super) fn own_propellant(&self) -> f64 {
        self.own_stage().map_or(0.0, |k| self.fuel[k].propellant_kg)
    }

    /// The shared command now (every burning stage but the own-throttle
    /// one) and the time either command next changes course.
    pub(super) fn throttle_plan(&self) -> (ThrottleCommand, f64) {
        let own = self.own_stage();
        let (command, next) = self.plan_of(|i| Some(i) != own);
        match own {
            Some(k) => (command, next.min(self.plan_of(|i| i == k).1)),
            None => (command, next),
        }
    }

    /// The commanded throttle now of the burning stages `pick` chooses (the
    /// lowest of their profiles and engaged buckets: they share one
    /// throttle, as the mass bookkeeping of `dynamics` needs) and the time
    /// it next changes course: a profile's breakpoint, or where another
    /// command crosses below it.
    fn plan_of(&self, pick: impl Fn(usize) -> bool) -> (ThrottleCommand, f64) {
        let t = self.t;
        let mut next = f64::INFINITY;
        if !self.powered() {
            return (ThrottleCommand::FULL, next);
        }
        // (level now, slope)
        let mut cands: Vec<(f64, f64)> = Vec::new();
        for i in self.fuel.burning().iter().copied().filter(|&i| pick(i)) {
            let Some(ev) = self.vehicle.sequence.stage(i) else {
                continue;
            };
            let ign = self.ignition(i);
            if let Some(c) = &ev.thrust_curve {
                let st = &self.vehicle.stages[i];
                let pc = past_breakpoints(t, ign, |x| c.command(st, x));
                cands.push((pc.level, pc.slope_per_s));
                if pc.ends_s.is_finite() {
                    next = next.min(ign + pc.ends_s);
                }
            }
            if let Some(p) = &ev.throttle {
                let pc = past_breakpoints(t, ign, |x| p.piece(x));
                cands.push((pc.level, pc.slope_per_s));
                if pc.ends_s.is_finite() {
                    next = next.min(ign + pc.ends_s);
                }
            }
            if let (Some(b), Window::In) = (&ev.bucket, self.ev.bucket[i]) {
                cands.push((b.level, 0.0));
            }
        }
        let Some(&best) = cands.iter().min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))) else {
            return (ThrottleCommand::FULL, next);
        };
        for &(l, s) in &cands {
            if s < best.1 {
                let tc = t + (l - best.0) / (best.1 - s);
                if tc > t {
                    next = next.min(tc);
                }
            }
        }
        (ThrottleCommand { t0_s: t, level: best.0, slope_per_s: best.1 }, next)
    }

    /// Arm the event functions of the plan: throttle changes, bucket edges,
    /// engine cut-offs, the end of a coast, jettisons.
    pub(super) fn arm_vehicle_events(&self, seg: &mut Segment, tags: &mut Vec<Tag>) {
        if !self.ev.any {
            return;
        }
        if self.powered() {
            let (_, next) = self.throttle_plan();
            if next.is_finite() {
                push(seg, tags, EventKind::Time(next));
            }
            let inside = self.inside_atmosphere();
            for &i in self.fuel.burning() {
                let Some(ev) = self.vehicle.sequence.stage(i) else {
                    continue;
                };
                let ign = self.ignition(i);
                if let Some(b) = &ev.bucket {
                    match (b.window, self.ev.bucket[i]) {
                        (BucketWindow::Time { from_s, .. }, Window::Before) => {
                            push(seg, tags, EventKind::Time(ign + from_s))
                        }
                        (BucketWindow::Time { to_s, .. }, Window::In) => push(seg, tags, EventKind::Time(ign + to_s)),
                        (BucketWindow::DynamicPressure { from_pa, .. }, Window::Before) if inside => {
                            push(seg, tags, EventKind::DynamicPressureLimit(from_pa))
                        }
                        (BucketWindow::DynamicPressure { to_pa, .. }, Window::In) if inside => {
                            push(seg, tags, EventKind::DynamicPressureLimit(to_pa))
                        }
                        _ => {}
                    }
                }
                for c in &ev.cutoffs {
                    if self.ev.is_cut(i, c.engine) {
                        continue;
                    }
                    match c.at {
                        CutoffAt::Time(ts) => push(seg, tags, EventKind::Time(ign + ts)),
                        CutoffAt::AccelerationG(a) => push(seg, tags, EventKind::ThrustAccelerationUp(a * G0)),
                    }
                }
            }
        }
        if let (Some(tc), Phase::Ascent | Phase::ClosedLoop) = (self.ev.coast_until, self.phase) {
            push(seg, tags, EventKind::Time(tc));
        }
        self.arm_jettisons(seg, tags);
        self.arm_triggers(seg, tags);
    }

    /// Apply every change of the plan that is due now.
    pub(super) fn apply_due(&mut self) {
        if !self.ev.any || self.outcome.is_some() {
            return;
        }
        self.end_coast_if_due();
        self.apply_jettisons();
        self.apply_triggers();
        self.apply_stage_events();
        self.ev.was_powered = self.powered();
    }

    /// Start the coast before burn group `first..` if it has one not yet
    /// flown (in the ascent, the closed loop's included: a published coast
    /// before an ignition is flown whoever steers; a circularisation burn
    /// ignites when planned). Returns true when the coast started (nothing
    /// ignites now).
    pub(super) fn start_coast(&mut self, first: usize) -> bool {
        if !self.ev.any || !ascending(self.phase) || self.ev.coasted.get(first) != Some(&false) {
            return false;
        }
        let c = self.vehicle.sequence.stage(first).map_or(0.0, |s| s.coast_before_s);
        if c <= 0.0 {
            return false;
        }
        self.ev.coasted[first] = true;
        self.rebase();
        self.engines_on = false;
        self.ev.coast_until = Some(self.t + c);
        self.record(EventName::CoastStart, Some(first));
        true
    }

    fn end_coast_if_due(&mut self) {
        let Some(tc) = self.ev.coast_until else {
            return;
        };
        if !ascending(self.phase) {
            // Cut off (or ended) during the coast: nothing more to ignite here.
            self.ev.coast_until = None;
            return;
        }
        if self.t >= tc {
            self.ev.coast_until = None;
            self.rebase();
            self.ignite_next_group();
        }
    }

    /// A stage's profile steps, bucket edges and engine cut-offs that are
    /// due. While the engines are off (a coast) they still happen, but a
    /// throttle step is recorded only while the engines run.
    fn apply_stage_events(&mut self) {
        let powered = self.powered() && self.ev.was_powered;
        // Each burning stage in turn, as the set stands when it is reached.
        let mut from = 0;
        while let Some(i) = self.fuel.burning_from(from) {
            from = i + 1;
            let Some(ev) = self.vehicle.sequence.stage(i) else {
                continue;
            };
            let ign = self.ignition(i);
            if let Some(p) = &ev.throttle {
                // A step of the profile (two points at one time) is passed.
                let steps = p.points.windows(2).filter(|w| w[0].0 == w[1].0).map(|w| w[0].0);
                let passed = steps.filter(|x| self.t >= ign + x).count();
                while self.ev.steps_done[i] < passed {
                    self.ev.steps_done[i] += 1;
                    if powered {
                        self.record(EventName::ThrottleStep, Some(i));
                    }
                }
            }
            if let Some(b) = ev.bucket {
                let d = self.base_segment().derive(self.t, &self.y);
                let state = self.ev.bucket[i];
                let flip = match (b.window, state) {
                    (BucketWindow::Time { from_s, .. }, Window::Before) => self.t >= ign + from_s,
                    (BucketWindow::Time { to_s, .. }, Window::In) => self.t >= ign + to_s,
                    (BucketWindow::DynamicPressure { from_pa, .. }, Window::Before) => d.q - from_pa > 0.0,
                    (BucketWindow::DynamicPressure { to_pa, .. }, Window::In) => d.q - to_pa < 0.0,
                    _ => false,
                };
                if flip {
                    self.ev.bucket[i] = if state == Window::Before { Window::In } else { Window::After };
                    if powered {
                        self.record(EventName::ThrottleStep, Some(i));
                    }
                }
            }
            for c in ev.cutoffs.clone() {
                if self.ev.is_cut(i, c.engine) {
                    continue;
                }
                let due = match c.at {
                    CutoffAt::Time(ts) => self.t >= ign + ts,
                    CutoffAt::AccelerationG(a) => {
                        let d = self.base_segment().derive(self.t, &self.y);
                        d.thrust_n / d.mass_kg - a * G0 >= 0.0
                    }
                };
                if due {
                    self.rebase();
                    self.ev.cut(i, c.engine);
                    self.fuel.touch();
                    self.rebase();
                    self.record(EventName::EngineCutoff, Some(i));
                    if let Some(e) = self.events.last_mut() {
                        e.item = Some(super::names::engine_item(c.engine));
                    }
                }
            }
        }
    }
}

/// The powered ascent, by the file's program or by the closed loop.
fn ascending(phase: Phase) -> bool {
    matches!(phase, Phase::Ascent | Phase::ClosedLoop)
}

/// The piece of a piecewise-linear command (a throttle profile, a thrust
/// curve) started at `ign`, at time `t`: a breakpoint just passed (its event
/// located a hair past it) is passed, whatever t − ign rounds to (the test
/// is on absolute times); the piece after it is extended back to t.
fn past_breakpoints(t: f64, ign: f64, piece: impl Fn(f64) -> crate::guidance::Piece) -> crate::guidance::Piece {
    let mut pc = piece(t - ign);
    for _ in 0..3 {
        if ign + pc.ends_s <= t {
            let x = pc.ends_s;
            let after = piece(x);
            pc = crate::guidance::Piece { level: after.level + after.slope_per_s * (t - ign - x), ..after };
        } else {
            break;
        }
    }
    pc
}
