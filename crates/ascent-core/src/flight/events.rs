//! The flight's events: their typed names ([`EventName`], as reported), and
//! which event functions each phase arms in a segment (internal [`Tag`]s,
//! which the sequencer's handler dispatches on).
//!
//! The list of armed events grows as the vehicle needs: one burnout per
//! burning stage however many there are, never a dropped event.

use super::report::Phase;
use super::sequencer::Sequencer;
use super::GROUND_M;
use crate::dynamics::{position, EventKind, Segment};
use crate::guidance::law::{Cue, Moment, Watch};
use crate::mission::Cutoff;
use serde::Serialize;
use std::fmt;

/// What happened at a recorded event (serialised as its kebab-case name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventName {
    /// Thrust exceeded weight: the vehicle left the pad.
    LiftOff,
    /// A stage's engines ignited.
    Ignition,
    /// A stage ran dry.
    Burnout,
    /// A burnt-out stage was dropped.
    Separation,
    /// Dynamic pressure passed a maximum.
    MaxQ,
    /// The dynamic-pressure throttle limit engaged.
    QLimitOn,
    /// The dynamic-pressure throttle limit released.
    QLimitOff,
    /// The acceleration throttle limit engaged.
    AccelerationLimitOn,
    /// The acceleration throttle limit released.
    AccelerationLimitOff,
    /// Gravity turn: the pitch-over kick began.
    PitchOver,
    /// Gravity turn: the vehicle began following its velocity.
    GravityTurn,
    /// A powered vehicle stopped climbing.
    Apex,
    /// The engines were cut off on the target apoapsis.
    #[serde(rename = "cut-off")]
    CutOff,
    /// The vehicle left the atmosphere.
    AtmosphereExit,
    /// The vehicle entered the atmosphere.
    AtmosphereEntry,
    /// The coast reached apoapsis.
    Apoapsis,
    /// The closed-loop guidance took over.
    GuidanceEngaged,
    /// The circularisation burn began.
    CircularisationStart,
    /// The circularisation burn ended.
    CircularisationEnd,
    /// No propellant was left anywhere.
    PropellantExhausted,
    /// The vehicle hit the ground.
    Impact,
    /// The time limit was reached.
    TimeLimit,
    /// The last sample of a flight (telemetry only).
    End,
    /// A mass was jettisoned (fairing, escape tower, interstage): its name is
    /// the record's `item`.
    Jettison,
    /// An engine group of a stage shut down early (its `item` names it).
    EngineCutoff,
    /// A stage's commanded throttle stepped (a profile's step, a bucket's edge).
    ThrottleStep,
    /// The vehicle coasts before the next stage ignites.
    CoastStart,
}

impl EventName {
    /// The name as reported (`lift-off`, `cut-off`, `max-q`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            EventName::LiftOff => "lift-off",
            EventName::Ignition => "ignition",
            EventName::Burnout => "burnout",
            EventName::Separation => "separation",
            EventName::MaxQ => "max-q",
            EventName::QLimitOn => "q-limit-on",
            EventName::QLimitOff => "q-limit-off",
            EventName::AccelerationLimitOn => "acceleration-limit-on",
            EventName::AccelerationLimitOff => "acceleration-limit-off",
            EventName::PitchOver => "pitch-over",
            EventName::GravityTurn => "gravity-turn",
            EventName::Apex => "apex",
            EventName::CutOff => "cut-off",
            EventName::AtmosphereExit => "atmosphere-exit",
            EventName::AtmosphereEntry => "atmosphere-entry",
            EventName::Apoapsis => "apoapsis",
            EventName::GuidanceEngaged => "guidance-engaged",
            EventName::CircularisationStart => "circularisation-start",
            EventName::CircularisationEnd => "circularisation-end",
            EventName::PropellantExhausted => "propellant-exhausted",
            EventName::Impact => "impact",
            EventName::TimeLimit => "time-limit",
            EventName::End => "end",
            EventName::Jettison => "jettison",
            EventName::EngineCutoff => "engine-cutoff",
            EventName::ThrottleStep => "throttle-step",
            EventName::CoastStart => "coast-start",
        }
    }
}

impl fmt::Display for EventName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl PartialEq<&str> for EventName {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// Why the sequencer armed an event function: what to do when it fires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Tag {
    Burnout(usize),
    Cutoff,
    AtmosphereExit,
    AtmosphereEntry,
    Impact,
    Apoapsis,
    Apex,
    CircStart,
    CircEndPeriapsis,
    CircEndEccentricity,
    LiftOff,
    Kick,
    CaughtUp,
    TableBreak,
    MaxQ,
    QLimit,
    AccelLimit,
    /// A vehicle event (jettison, throttle change, engine cut-off, end of a
    /// coast): the handler applies whatever is due.
    Vehicle,
    /// The closed loop takes over (altitude reached).
    Engage,
    /// The closed loop's next cycle.
    GuidanceCycle,
    /// The closed loop's cut-off: the target energy reached.
    GuidedCutoff,
}

impl Sequencer<'_> {
    /// Arm the event functions that can end the next segment: push them onto
    /// `seg` and their tags onto `tags` (emptied first), in the same order.
    pub(super) fn arm(&self, seg: &mut Segment, tags: &mut Vec<Tag>) {
        let body = self.body;
        let limits = &self.mission.throttle;
        let inside = self.inside_atmosphere();
        tags.clear();
        let mut push = |seg: &mut Segment, k: EventKind, tag: Tag| {
            seg.push_event(k);
            tags.push(tag);
        };
        let powered = self.engines_on
            && matches!(self.phase, Phase::Pad | Phase::Ascent | Phase::Circularise | Phase::ClosedLoop);
        if powered {
            for i in 0..self.fuel.len() {
                if self.active(i) {
                    push(
                        seg,
                        EventKind::Burnout {
                            stage: i,
                            propellant_kg: self.fuel[i].propellant_kg,
                            mass_flow_kg_s: self.stage_flow(i),
                        },
                        Tag::Burnout(i),
                    );
                }
            }
            if let Some(a) = limits.max_acceleration_g {
                push(seg, EventKind::AccelerationLimit(a * crate::body::G0), Tag::AccelLimit);
            }
            if let (Some(q), true) = (limits.max_dynamic_pressure_pa, inside) {
                push(seg, EventKind::DynamicPressureLimit(q), Tag::QLimit);
            }
            // Where a powered vehicle stops climbing the velocity direction
            // used by the loss integrals can flip (a radial path stops and
            // falls back): end the segment there.
            if self.phase != Phase::Pad {
                push(seg, EventKind::Apoapsis, Tag::Apex);
            }
        }
        let r_target_apo = body.radius_m + self.mission.target.apoapsis_altitude_m;
        match self.phase {
            Phase::Pad => push(seg, EventKind::LiftOff, Tag::LiftOff),
            Phase::Ascent => {
                match self.mission.cutoff {
                    Cutoff::Keplerian => push(seg, EventKind::ApoapsisReaches { radius_m: r_target_apo }, Tag::Cutoff),
                    Cutoff::FlatField => push(
                        seg,
                        EventKind::FlatFieldApoapsisReaches { altitude_m: self.mission.target.apoapsis_altitude_m },
                        Tag::Cutoff,
                    ),
                }
                push(seg, EventKind::AltitudeDown(GROUND_M), Tag::Impact);
                if let Some(h) = self.engage_altitude() {
                    push(seg, EventKind::AltitudeUp(h), Tag::Engage);
                }
                let now = Moment {
                    turn: self.turn,
                    since_liftoff_s: self.t - self.t_liftoff,
                    altitude_m: position(&self.y).norm() - body.radius_m,
                };
                if let Some((watch, cue)) = self.mission.guidance.law().next_event(&now) {
                    let kind = match watch {
                        Watch::SurfaceSpeedUp(v) => EventKind::SurfaceSpeed(v),
                        Watch::AltitudeUp(h) => EventKind::AltitudeUp(h),
                        Watch::FlightPathAngleDown(g) => EventKind::FlightPathAngleDown(g),
                        Watch::SinceLiftoff(t) => EventKind::Time(t + self.t_liftoff),
                    };
                    let tag = match cue {
                        Cue::Kick => Tag::Kick,
                        Cue::CaughtUp => Tag::CaughtUp,
                        Cue::TableBreak => Tag::TableBreak,
                    };
                    push(seg, kind, tag);
                }
            }
            Phase::Coast => {
                push(seg, EventKind::AltitudeDown(GROUND_M), Tag::Impact);
                push(seg, EventKind::Apoapsis, Tag::Apoapsis);
                if let Some(ts) = self.circ_start {
                    push(seg, EventKind::Time(ts), Tag::CircStart);
                }
            }
            Phase::Circularise => {
                let rp = body.radius_m + self.mission.target.periapsis_altitude_m;
                push(seg, EventKind::PeriapsisReaches { radius_m: rp }, Tag::CircEndPeriapsis);
                push(seg, EventKind::EccentricityMinimum, Tag::CircEndEccentricity);
                push(seg, EventKind::AltitudeDown(GROUND_M), Tag::Impact);
            }
            Phase::ClosedLoop => {
                if self.cutoff_armed() {
                    push(seg, EventKind::EnergyReaches { energy_j_kg: self.target_energy() }, Tag::GuidedCutoff);
                }
                push(seg, EventKind::AltitudeDown(GROUND_M), Tag::Impact);
                if let Some(t) = self.next_cycle_t() {
                    push(seg, EventKind::Time(t), Tag::GuidanceCycle);
                }
            }
            Phase::Done => {}
        }
        if let Some(top) = self.top() {
            if matches!(self.phase, Phase::Ascent | Phase::Coast | Phase::Circularise | Phase::ClosedLoop) {
                // The segment ends at the top, so each side's model may go on
                // smoothly past it for the trial steps that reach across (a
                // cut there fails every such step's error test): below, the
                // atmosphere's own continuation; above, vacuum. No state on
                // the far side is kept.
                if inside {
                    push(seg, EventKind::AltitudeUp(top), Tag::AtmosphereExit);
                    if !matches!(self.phase, Phase::Circularise | Phase::ClosedLoop) {
                        push(seg, EventKind::MaxQ, Tag::MaxQ);
                    }
                    seg.atmosphere = seg.atmosphere.continued_past_top();
                } else {
                    push(seg, EventKind::AltitudeDown(top), Tag::AtmosphereEntry);
                    seg.atmosphere = crate::atmosphere::Atmosphere::Vacuum;
                }
            }
        }
        self.arm_vehicle_events(seg, tags);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_serialise_as_reported() {
        for e in [
            EventName::LiftOff,
            EventName::Ignition,
            EventName::Burnout,
            EventName::Separation,
            EventName::MaxQ,
            EventName::QLimitOn,
            EventName::QLimitOff,
            EventName::AccelerationLimitOn,
            EventName::AccelerationLimitOff,
            EventName::PitchOver,
            EventName::GravityTurn,
            EventName::Apex,
            EventName::CutOff,
            EventName::AtmosphereExit,
            EventName::AtmosphereEntry,
            EventName::Apoapsis,
            EventName::GuidanceEngaged,
            EventName::CircularisationStart,
            EventName::CircularisationEnd,
            EventName::PropellantExhausted,
            EventName::Impact,
            EventName::TimeLimit,
            EventName::End,
            EventName::Jettison,
            EventName::EngineCutoff,
            EventName::ThrottleStep,
            EventName::CoastStart,
        ] {
            let json = serde_json::to_string(&e).expect("a unit variant serialises");
            assert_eq!(json, format!("\"{}\"", e.as_str()));
        }
    }
}
