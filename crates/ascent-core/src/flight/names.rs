//! The flight's shared vocabulary, below every other file of `flight/`:
//! the phases ([`Phase`]), the typed names of recorded events
//! ([`EventName`]) and the sequencer's internal [`Tag`]s (why an event
//! function was armed). A leaf: it imports nothing from the flight.

use serde::Serialize;
use std::fmt;

/// Flight phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// On the pad, thrust below weight.
    Pad,
    /// Powered ascent until cut-off.
    Ascent,
    /// Unpowered coast toward apoapsis.
    Coast,
    /// The circularisation burn.
    Circularise,
    /// Closed-loop guidance to the target orbit (`mission.upper`).
    ClosedLoop,
    /// Flight over.
    Done,
}

impl Phase {
    /// Lower-case name, as in telemetry.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Pad => "pad",
            Phase::Ascent => "ascent",
            Phase::Coast => "coast",
            Phase::Circularise => "circularise",
            Phase::ClosedLoop => "closed-loop",
            Phase::Done => "done",
        }
    }
}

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
    /// The vehicle coasts before the next stage ignites, or in its parking orbit.
    CoastStart,
    /// The upper stage relit in its parking orbit (`[mission.parking]`).
    Restart,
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
            EventName::Restart => "restart",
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
    /// The timed cut-off (`Upper::Timed`): the flight ends there.
    TimedCutoff,
    /// The end of the coast in the parking orbit: the upper stage relights.
    Restart,
}

/// The `item` of an engine cut-off's event: its group, 1-based (`engine 2`).
/// A walk from the end of a flight reads the groups off again by it
/// ([`crate::Flight::end_walk`]).
pub(crate) fn engine_item(group: usize) -> String {
    format!("engine {}", group + 1)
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
            EventName::Restart,
        ] {
            let json = serde_json::to_string(&e).expect("a unit variant serialises");
            assert_eq!(json, format!("\"{}\"", e.as_str()));
        }
    }
}
