//! The staging model: which stages burn, in what groups, with what mass and
//! Δv, in time order. One home for the rules that the flight sequencer
//! applies at run time and that the estimators walk ahead of time.
//!
//! # The rules
//!
//! * **Ignition** ([`next_group`]): the next burn group starts at the first
//!   stage that is neither separated nor ignited (nor air-lit) and extends
//!   over every stage marked `burns_with_next` (strap-on boosters) to the
//!   first stage that is not, its **core**; the groups are those of
//!   [`Vehicle::burn_groups`]. Every stage of the group ignites with it
//!   except the air-lit ones.
//! * **Air-lit strap-ons** ([`air_lit`]): a strap-on with an `ignite`
//!   trigger waits, once its core burns, for the trigger: a time since
//!   lift-off, an altitude, another stage's burnout or separation
//!   ([`crate::vehicle::trigger::Trigger`]); then it ignites. If its core
//!   burns out first it never ignites: it counts as burnt out, with its
//!   propellant, and separates by the next rule ([`abandon`]).
//! * **Separation** ([`separating`]): burnt-out stages separate from the
//!   bottom — a stage goes when it and every stage below it are burnt out (a
//!   core that runs dry before its boosters waits for them). The last stage
//!   never separates: it stays with the payload. "Below" is the stage
//!   list's order: a stage listed earlier is further out. So a set of
//!   ground-lit boosters listed before the air-lit set drops at its burnout
//!   while the air-lit set burns (Delta II: six GEM-40s gone at about 66 s,
//!   the three air-lit still burning), and an air-lit set listed before its
//!   core keeps the core attached while it burns. A strap-on with a
//!   `separate` trigger is held after its burnout until the trigger (a
//!   time, another stage's burnout or separation) or its core's burnout,
//!   whichever comes first ([`separating_at`]); the stages above it wait with it.
//! * **Mass** ([`attached_mass_kg`]): the payload plus the dry mass and the
//!   propellant left of every stage not separated, and the jettisons their
//!   carriers still hold. The walk drops a jettison when it is jettisoned
//!   (`jettison.rs`): at its time on the walk's clock, or, at an altitude
//!   or a dynamic pressure, at the next separation.
//!
//! # Walking ahead
//!
//! [`burns`] walks the rules from any state at full throttle in vacuum and
//! yields one [`Burn`] per stretch where the set of burning stages and the
//! attached mass's composition are constant: the burning stages run down
//! together until the first of them is empty or a timed trigger comes due;
//! a stage that empties, and any other within [`BURNT_OUT_RELATIVE`] of its
//! loaded propellant, is burnt out; the burnt-out stages separate by the
//! rule above; when nothing burns the next group ignites. A time trigger
//! (ignition or held separation) is placed exactly on the walk's clock
//! (full-throttle seconds since lift-off, [`Burns::since_liftoff`]) and a
//! burnout or separation trigger at that event. An altitude cannot be known
//! ahead: **the walk lights an altitude-triggered strap-on at the first
//! burnout of another stage of its burn group** (its ground-lit partners'
//! burnout, where such sets are lit). An engine group's `cutoff` ends its
//! stretch too, and the stage burns on with its other groups (`engines.rs`).
//! Every burn empties a stage or passes a timed trigger or a cut-off, so a
//! vehicle of n stages gives at most 3n burns and one more per cut-off
//! ([`most_burns`]): the walk is O(n²) in time at worst and needs no cap. The Δv of a burn is
//! Tsiolkovsky's ΔV = V_e·ln(m_0/m_1) (S0-14, S2-1.9) with V_e the
//! thrust-weighted vacuum exhaust velocity of the burning engines (S2-1.14).
//!
//! [`burn_time_for_dv`] spends a Δv along that walk; the budget
//! ([`crate::estimate::budget`]) reports the walk from the pad.

use std::ops::Range;

mod engines;
mod jettison;

use crate::vehicle::trigger::{core_of, group_start, Trigger};
use crate::vehicle::Vehicle;

/// A stage whose propellant falls to this fraction of its loaded propellant
/// or below is burnt out (the same relative tolerance the flight uses for
/// burnouts that coincide).
pub const BURNT_OUT_RELATIVE: f64 = 1e-9;

/// The state of one stage's propellant and its place in the sequence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageFuel {
    /// Propellant left, kg.
    pub propellant_kg: f64,
    /// The stage's engines have been ignited.
    pub ignited: bool,
    /// The stage has run dry (its engines are out for good).
    pub burnt_out: bool,
    /// The stage has separated from the vehicle.
    pub separated: bool,
}

impl StageFuel {
    /// Ignited, not burnt out and not separated: its engines run when the
    /// vehicle's engines are on.
    pub fn is_burning(&self) -> bool {
        self.ignited && !self.burnt_out && !self.separated
    }

    /// Some propellant is left (false for zero, a negative amount or NaN).
    pub fn has_propellant(&self) -> bool {
        self.propellant_kg > 0.0
    }
}

/// Every stage full, nothing ignited: the vehicle on the pad.
pub fn pad_state(v: &Vehicle) -> Vec<StageFuel> {
    v.stages
        .iter()
        .map(|s| StageFuel { propellant_kg: s.propellant_kg, ignited: false, burnt_out: false, separated: false })
        .collect()
}

/// Number of stages both the vehicle and the state describe.
fn len(v: &Vehicle, s: &[StageFuel]) -> usize {
    v.stages.len().min(s.len())
}

/// The group of stages to ignite next: from the first stage neither
/// separated nor ignited nor air-lit, over every `burns_with_next` stage to
/// the first stage that is not. `None` when every stage has been ignited or
/// is gone. The air-lit stages in it do not ignite with it ([`air_lit`]).
pub fn next_group(v: &Vehicle, s: &[StageFuel]) -> Option<Range<usize>> {
    next_group_from(v, s, 0)
}

/// [`next_group`] for a state whose stages below `from` have all
/// separated: the search starts there.
pub(crate) fn next_group_from(v: &Vehicle, s: &[StageFuel], from: usize) -> Option<Range<usize>> {
    let n = len(v, s);
    let first = (from.min(n)..n).find(|&i| !s[i].separated && !s[i].ignited && !air_lit(v, i))?;
    let mut last = first;
    while v.stages[last].burns_with_next && last + 1 < n {
        last += 1;
    }
    Some(first..last + 1)
}

/// Stage `i` is an air-lit strap-on: it has an `ignite` trigger and does
/// not ignite with its burn group.
pub fn air_lit(v: &Vehicle, i: usize) -> bool {
    v.sequence.ignite(i).is_some()
}

/// Air-lit stage `i` is waiting for its trigger: not ignited, not burnt
/// out, not separated, its core ignited.
pub fn waiting(v: &Vehicle, s: &[StageFuel], i: usize) -> bool {
    let n = len(v, s);
    i < n && air_lit(v, i) && !s[i].ignited && !s[i].burnt_out && !s[i].separated && {
        let core = core_of(&v.stages[..n], i);
        s[core].ignited
    }
}

/// Air-lit stages still waiting whose core has burnt out never ignite:
/// mark them burnt out (their propellant stays on board). Whether any was.
pub fn abandon(v: &Vehicle, s: &mut [StageFuel]) -> bool {
    let n = len(v, s);
    let mut any = false;
    for i in 0..n {
        if waiting(v, s, i) && s[core_of(&v.stages[..n], i)].burnt_out {
            s[i].burnt_out = true;
            any = true;
        }
    }
    any
}

/// Whether the burnout or separation that waiting stage `i`'s trigger
/// names has happened; `None` for a time or altitude trigger.
pub fn stage_event_due(v: &Vehicle, s: &[StageFuel], i: usize) -> Option<bool> {
    match v.sequence.ignite(i)? {
        Trigger::Burnout(j) => Some(s.get(j).is_some_and(|f| f.burnt_out)),
        Trigger::Separation(j) => Some(s.get(j).is_some_and(|f| f.separated)),
        Trigger::Time(_) | Trigger::Altitude(_) => None,
    }
}

/// Burnt-out stage `i` is held by its `separate` trigger at `since_liftoff_s`
/// (stages `run` separate with it now).
fn held(v: &Vehicle, s: &[StageFuel], i: usize, since_liftoff_s: f64, run: &Range<usize>) -> bool {
    let Some(t) = v.sequence.separate(i) else { return false };
    if s[core_of(&v.stages[..len(v, s)], i)].burnt_out {
        return false;
    }
    match t {
        Trigger::Time(x) => since_liftoff_s < x,
        Trigger::Burnout(j) => !s.get(j).is_some_and(|f| f.burnt_out),
        Trigger::Separation(j) => !(run.contains(&j) || s.get(j).is_some_and(|f| f.separated)),
        Trigger::Altitude(_) => false,
    }
}

/// The stages to separate now: from the lowest stage still attached, the run
/// of burnt-out stages; never the last stage. Empty when none is due. A
/// held stage ([`separating_at`]) counts as released: the time is unknown here.
pub fn separating(v: &Vehicle, s: &[StageFuel]) -> Range<usize> {
    separating_at(v, s, f64::INFINITY)
}

/// [`separating`] at `since_liftoff_s` after lift-off: a burnt-out stage
/// held by its `separate` trigger stops the run.
pub fn separating_at(v: &Vehicle, s: &[StageFuel], since_liftoff_s: f64) -> Range<usize> {
    separating_from(v, s, 0, since_liftoff_s)
}

/// [`separating_at`] for a state whose stages below `from` have all
/// separated: the walk starts there (the flight knows where its attached
/// stages begin).
pub(crate) fn separating_from(v: &Vehicle, s: &[StageFuel], from: usize, since_liftoff_s: f64) -> Range<usize> {
    let n = len(v, s);
    let mut first = from.min(n);
    while first < n && s[first].separated {
        first += 1;
    }
    let mut end = first;
    while end + 1 < n && s[end].burnt_out && !s[end].separated && !held(v, s, end, since_liftoff_s, &(first..end)) {
        end += 1;
    }
    first..end
}

/// Mass still attached: payload + dry mass and propellant left of every stage
/// not separated, kg.
pub fn attached_mass_kg(v: &Vehicle, s: &[StageFuel]) -> f64 {
    let m = v.payload_kg
        + v.stages
            .iter()
            .zip(s)
            .filter(|(_, f)| !f.separated)
            .map(|(st, f)| st.dry_mass_kg + f.propellant_kg)
            .sum::<f64>();
    // Every jettison counts with its carrier here; the walk takes off
    // those it has dropped (`jettison.rs`).
    let carried = |j: &&crate::vehicle::sequence::Jettison| s.get(j.stage).is_some_and(|f| !f.separated);
    let jettisons = &v.sequence.jettisons;
    if jettisons.is_empty() {
        m
    } else {
        m + jettisons.iter().filter(carried).map(|j| j.mass_kg).sum::<f64>()
    }
}

/// A stretch of the burn where the set of burning stages is constant (full
/// throttle, vacuum), ended by the first burnout among them.
#[derive(Debug, Clone, PartialEq)]
pub struct Burn {
    /// Indices of the burning stages, in stage order.
    pub stages: Vec<usize>,
    /// Start, s after the state the walk began from (coasts not counted).
    pub start_s: f64,
    /// Duration at full throttle, s.
    pub duration_s: f64,
    /// Attached mass at the start, kg.
    pub mass_start_kg: f64,
    /// Mass at the end, before any separation, kg.
    pub mass_end_kg: f64,
    /// Propellant burned (including what the burnout tolerance counts as
    /// burned), kg: `mass_start_kg − mass_end_kg` up to rounding.
    pub propellant_kg: f64,
    /// Total mass flow of the burning stages, kg/s.
    pub mass_flow_kg_s: f64,
    /// Total vacuum thrust of the burning stages, N.
    pub thrust_vac_n: f64,
    /// Δv in vacuum, V_e·ln(m_0/m_1) with V_e = thrust/mass flow (S2-1.9, 1.14), m/s.
    pub dv_vac_m_s: f64,
    /// Stages that separate at the end of the burn (see [`separating`]).
    pub separated: Range<usize>,
    /// Jettisons dropped at the end of the burn (indices into
    /// `vehicle.sequence.jettisons`; see the module doc's "Mass").
    pub jettisoned: Vec<usize>,
}

impl Burn {
    /// Vacuum exhaust velocity of the burning engines, thrust/mass flow (S2-1.14), m/s.
    pub fn exhaust_velocity_vac_m_s(&self) -> f64 {
        self.thrust_vac_n / self.mass_flow_kg_s
    }

    /// Thrust of the burning stages at ambient pressure `p_pa` (reference
    /// sea-level pressure `p_sl_pa`, see [`crate::vehicle::Engine::thrust`]), N.
    pub fn thrust_n(&self, v: &Vehicle, p_pa: f64, p_sl_pa: f64) -> f64 {
        self.stages.iter().filter_map(|&i| v.stages.get(i)).map(|st| st.thrust(p_pa, p_sl_pa)).sum()
    }
}

/// The walk of [`burns`]: an iterator of [`Burn`]s that also shows the state
/// after the last burn it yielded.
#[derive(Debug, Clone)]
pub struct Burns<'a> {
    vehicle: &'a Vehicle,
    state: Vec<StageFuel>,
    time_s: f64,
    /// The walk's start, full-throttle seconds since lift-off (its clock
    /// for time triggers).
    clock_s: f64,
    /// Per jettison: dropped already (see `jettison.rs`).
    gone: Vec<bool>,
    /// Engine groups shut down early (see `engines.rs`).
    engines: engines::Engines,
}

/// Walks the staging rules from `from` at full throttle in vacuum (see the
/// module docs). A stage that is burning in `from` but has no propellant left
/// counts as burnt out; stages beyond the shorter of the vehicle and `from`
/// are ignored.
///
/// ```
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// // From the pad: the boosters with the core, the core alone, the upper stage.
/// let walk: Vec<_> = ascent_core::burns(&z.vehicle, &ascent_core::pad_state(&z.vehicle)).collect();
/// assert!(walk.len() >= 3);
/// let dv: f64 = walk.iter().map(|b| b.dv_vac_m_s).sum();
/// assert!(dv > 3000.0 && walk.iter().all(|b| b.mass_end_kg < b.mass_start_kg));
/// # Ok::<(), ascent_core::LoadError>(())
/// ```
pub fn burns<'a>(v: &'a Vehicle, from: &[StageFuel]) -> Burns<'a> {
    let mut state: Vec<StageFuel> = from[..len(v, from)].to_vec();
    for s in &mut state {
        if s.is_burning() && !s.has_propellant() {
            s.burnt_out = true;
        }
    }
    let gone = vec![false; v.sequence.jettisons.len()];
    Burns { vehicle: v, state, time_s: 0.0, clock_s: 0.0, gone, engines: engines::Engines::of(v) }
}

impl Burns<'_> {
    /// The state after the burns yielded so far (and their separations).
    pub fn state(&self) -> &[StageFuel] {
        &self.state
    }

    /// The walk starts `t_s` after lift-off (the clock of time triggers;
    /// 0, from the pad, by default).
    pub fn since_liftoff(mut self, t_s: f64) -> Self {
        self.clock_s = t_s;
        self
    }

    fn now(&self) -> f64 {
        self.clock_s + self.time_s
    }

    /// Ignite groups until something burns; false when nothing is left.
    fn ignite(&mut self) -> bool {
        let v = self.vehicle;
        loop {
            self.light_air_lit();
            if self.state.iter().any(StageFuel::is_burning) {
                return true;
            }
            let Some(group) = next_group(v, &self.state) else {
                return false;
            };
            for i in group.filter(|&i| !air_lit(v, i)) {
                let s = &mut self.state[i];
                s.ignited = true;
                if !s.has_propellant() {
                    s.burnt_out = true;
                }
            }
        }
    }

    /// Abandon or light the waiting air-lit stages whose trigger is due
    /// (an altitude trigger at another burnout in its group: see the module doc).
    fn light_air_lit(&mut self) {
        let v = self.vehicle;
        if !v.sequence.has_triggers() {
            return;
        }
        abandon(v, &mut self.state);
        let now = self.now();
        for i in 0..self.state.len() {
            if !waiting(v, &self.state, i) {
                continue;
            }
            let due = match v.sequence.ignite(i) {
                Some(Trigger::Time(x)) => x <= now,
                Some(Trigger::Altitude(_)) => {
                    let core = core_of(&v.stages[..self.state.len()], i);
                    (group_start(&v.stages, i)..=core).any(|k| k != i && self.state[k].burnt_out)
                }
                _ => stage_event_due(v, &self.state, i).unwrap_or(false),
            };
            if due {
                let s = &mut self.state[i];
                s.ignited = true;
                if !s.has_propellant() {
                    s.burnt_out = true;
                }
            }
        }
    }

    /// Full-throttle seconds to the next timed trigger: a waiting stage's
    /// ignition time, a held stage's separation time or a jettison's time
    /// (infinite for none).
    fn to_next_trigger(&self) -> f64 {
        let v = self.vehicle;
        let now = self.now();
        // A jettison at a time ends the stretch it falls in (`jettison.rs`).
        let mut next = if self.gone.is_empty() { f64::INFINITY } else { self.next_jettison_s() };
        if !v.sequence.has_triggers() {
            return next - now;
        }
        let n = self.state.len();
        for (i, f) in self.state.iter().enumerate() {
            if let (true, Some(Trigger::Time(x))) = (waiting(v, &self.state, i), v.sequence.ignite(i)) {
                next = next.min(x);
            }
            let held = f.burnt_out && !f.separated && !self.state[core_of(&v.stages[..n], i)].burnt_out;
            if let (true, Some(Trigger::Time(x))) = (held, v.sequence.separate(i)) {
                if x > now {
                    next = next.min(x);
                }
            }
        }
        next - now
    }
}

impl Iterator for Burns<'_> {
    type Item = Burn;

    fn next(&mut self) -> Option<Burn> {
        if !self.ignite() {
            return None;
        }
        let v = self.vehicle;
        let jettisons = !self.gone.is_empty();
        if jettisons {
            // What the clock has passed is gone (a walk from mid-flight).
            self.drop_due(self.now(), false);
        }
        let stages: Vec<usize> = (0..self.state.len()).filter(|&i| self.state[i].is_burning()).collect();
        for &i in &stages {
            self.note_ignition(i);
        }
        let m0 = attached_mass_kg(v, &self.state) - if jettisons { self.dropped_mass_kg() } else { 0.0 };
        let thrust_of = |w: &Self| -> f64 { stages.iter().map(|&i| w.vacuum_thrust(i)).sum() };
        let mut thrust = thrust_of(self);
        if self.cut_due(&stages, m0, thrust) {
            thrust = thrust_of(self);
        }
        let mass_flow: f64 = stages.iter().map(|&i| self.flow(i)).sum();
        let to_trigger = self.to_next_trigger().min(self.to_next_cutoff(&stages, m0, thrust, mass_flow));
        // The first to run dry; it is burnt out whatever rounding leaves.
        let mut first = stages[0];
        let mut dt = f64::INFINITY;
        for &i in &stages {
            let t = self.state[i].propellant_kg / self.flow(i);
            if t < dt {
                dt = t;
                first = i;
            }
        }
        // A timed trigger before the first burnout ends the stretch there.
        let by_trigger = to_trigger < dt;
        if by_trigger {
            dt = to_trigger;
        }
        let mut burned = 0.0;
        for &i in &stages {
            let b = self.flow(i) * dt;
            let s = &mut self.state[i];
            let left = s.propellant_kg - b;
            if (i == first && !by_trigger) || left <= BURNT_OUT_RELATIVE * v.stages[i].propellant_kg {
                burned += s.propellant_kg;
                s.propellant_kg = 0.0;
                s.burnt_out = true;
            } else {
                burned += b;
                s.propellant_kg = left;
            }
        }
        let m1 = m0 - burned;
        if v.sequence.has_triggers() {
            abandon(v, &mut self.state);
        }
        let separated = separating_at(v, &self.state, self.now() + dt);
        for s in &mut self.state[separated.clone()] {
            s.separated = true;
        }
        let jettisoned = if jettisons { self.drop_due(self.now() + dt, !separated.is_empty()) } else { Vec::new() };
        let start = self.time_s;
        self.time_s += dt;
        Some(Burn {
            stages,
            start_s: start,
            duration_s: dt,
            mass_start_kg: m0,
            mass_end_kg: m1,
            propellant_kg: burned,
            mass_flow_kg_s: mass_flow,
            thrust_vac_n: thrust,
            dv_vac_m_s: thrust / mass_flow * (m0 / m1).ln(),
            separated,
            jettisoned,
        })
    }
}

/// A bound on the burns of a walk over `n` stages of `v`: every burn empties
/// a stage or passes a timed trigger or an engine group's cut-off, so 3n + 1
/// plus one per cut-off always suffice.
pub fn most_burns(v: &Vehicle, n: usize) -> usize {
    let cutoffs: usize = (0..n).filter_map(|i| v.sequence.stage(i)).map(|e| e.cutoffs.len()).sum();
    4 * n + 2 + cutoffs
}

/// Burn time of `dv_m_s` in vacuum at full throttle through the stages left
/// in `from` (Tsiolkovsky, S0-14), s; `None` when their propellant is not
/// enough (or `dv_m_s` is NaN). A Δv ≤ 0 takes no time.
pub fn burn_time_for_dv(v: &Vehicle, from: &[StageFuel], dv_m_s: f64) -> Option<f64> {
    let mut walk = burns(v, from);
    let mut remaining = dv_m_s;
    let mut time = 0.0;
    for _ in 0..most_burns(v, len(v, from)) {
        if remaining <= 0.0 {
            return Some(time);
        }
        let b = walk.next()?;
        let ve = b.thrust_vac_n / b.mass_flow_kg_s;
        let m0 = b.mass_start_kg;
        let m_needed = m0 / (remaining / ve).exp();
        let t_needed = (m0 - m_needed) / b.mass_flow_kg_s;
        if t_needed <= b.duration_s {
            return Some(time + t_needed);
        }
        remaining -= ve * (m0 / (m0 - b.mass_flow_kg_s * b.duration_s)).ln();
        time += b.duration_s;
    }
    None
}

impl Vehicle {
    /// The burn groups in firing order: each is a half-open range of stage
    /// indices that ignite together (a run of `burns_with_next` stages and the
    /// stage after them).
    /// (The staging model's rule, walked from the pad: `staging::next_group`.)
    pub fn burn_groups(&self) -> Vec<std::ops::Range<usize>> {
        let mut fuel = pad_state(self);
        let mut groups = Vec::new();
        while let Some(g) = next_group(self, &fuel) {
            for f in &mut fuel[g.clone()] {
                f.ignited = true;
            }
            groups.push(g);
        }
        groups
    }
}

#[cfg(test)]
mod tests;
