//! What the sequencer does when an event function ends a segment: one
//! handler per [`Tag`], the cut-off and the end of the circularisation in
//! their own functions.

use super::names::{EventName, Phase, Tag};
use super::report::{CircularisationEnd, CutoffReport, FlightError, Outcome};
use super::sequencer::Sequencer;
use crate::dynamics::{flat_field_apoapsis, Segment};
use crate::guidance::TurnMode;
use crate::orbit::Elements;

impl Sequencer<'_> {
    /// Apply the event that ended the segment `seg`, by its tag.
    pub(super) fn handle(&mut self, tag: Tag, seg: &Segment) -> Result<(), FlightError> {
        match tag {
            Tag::Burnout(i) => self.burn_out(Some(i)),
            Tag::Cutoff => self.on_cutoff(seg),
            Tag::AtmosphereExit => {
                self.record(EventName::AtmosphereExit, None);
                if self.phase == Phase::Coast && self.circ.is_none() && self.restart_t.is_none() {
                    self.plan_circularisation();
                }
            }
            Tag::AtmosphereEntry => self.record(EventName::AtmosphereEntry, None),
            Tag::Impact => {
                self.rebase();
                self.engines_on = false;
                self.record(EventName::Impact, None);
                self.outcome = Some(Outcome::Impact);
            }
            Tag::Apoapsis => {
                self.record(EventName::Apoapsis, None);
                self.start_circularisation();
            }
            Tag::CircStart => self.start_circularisation(),
            Tag::CircEndPeriapsis | Tag::CircEndEccentricity => self.on_circularisation_end(tag),
            Tag::LiftOff => {
                self.phase = Phase::Ascent;
                self.t_liftoff = self.t;
                self.record(EventName::LiftOff, None);
            }
            Tag::Kick => {
                self.turn = TurnMode::PitchOver;
                self.record(EventName::PitchOver, None);
            }
            Tag::CaughtUp => {
                self.turn = TurnMode::Follow;
                self.record(EventName::GravityTurn, None);
            }
            Tag::TableBreak => {}
            Tag::Engage => self.engage(),
            Tag::GuidanceCycle => self.guidance_cycle(),
            Tag::GuidedCutoff => self.guided_cutoff(),
            Tag::Restart => self.restart(),
            Tag::TimedCutoff => {
                self.rebase();
                self.engines_on = false;
                if self.parking_leg {
                    // Into the parking orbit: coast, and the closed loop's
                    // transfer burn after the restart.
                    self.parking_cutoff();
                } else {
                    self.phase = Phase::Done;
                    self.record(EventName::CutOff, None);
                    self.outcome = Some(self.classify(false));
                }
            }
            Tag::Apex => self.record(EventName::Apex, None),
            Tag::MaxQ => {
                let d = seg.derive(self.t, &self.y);
                if self.max_q.is_none_or(|m| d.q > m.q_pa) {
                    self.record(EventName::MaxQ, None);
                }
            }
            Tag::QLimit => {
                let d = seg.derive(self.t, &self.y);
                let on = d.q >= seg.max_q;
                self.record(if on { EventName::QLimitOn } else { EventName::QLimitOff }, None);
            }
            Tag::AccelLimit => {
                let d = seg.derive(self.t, &self.y);
                let on = d.thrust_full_n / d.mass_kg >= seg.max_accel;
                self.record(if on { EventName::AccelerationLimitOn } else { EventName::AccelerationLimitOff }, None);
            }
            Tag::Vehicle => self.apply_due(),
        }
        Ok(())
    }

    /// The cut-off event: cut the engines and coast, unless the cut-off
    /// would fall short of the apoapsis or the closed loop takes over.
    fn on_cutoff(&mut self, seg: &Segment) {
        let d = seg.derive(self.t, &self.y);
        if d.v.dot(&d.r) < 0.0 && self.closed_loop().is_none() && !self.coast_survives(&d.r, &d.v) {
            // Falling, and the conic of a cut-off here dips into the
            // ground (or, with drag, into the atmosphere) before it
            // comes back up to the apoapsis that "reached" the target:
            // issue 9's Falcon 9-like flight cut off at 54 km
            // descending and fell. Not a cut-off: keep burning. (A
            // falling vehicle whose conic clears them coasts once
            // round to that apoapsis, as the seed's sequence wants.)
            return;
        }
        if self.closed_loop().is_some() {
            // Where the seed's sequence would cut off, the closed loop takes over.
            self.engage();
            return;
        }
        let el = Elements::from_state(self.body.mu_m3_s2, &d.r, &d.v).ok();
        self.cutoff = Some(CutoffReport {
            t_s: self.t,
            altitude_m: d.altitude_m,
            speed_m_s: d.v.norm(),
            keplerian_apoapsis_altitude_m: el.map_or(f64::NAN, |e| e.apoapsis_radius_m - self.body.radius_m),
            flat_field_apoapsis_altitude_m: flat_field_apoapsis(self.body.mu_m3_s2, self.body.radius_m, &self.y),
            rule: self.mission.cutoff,
        });
        self.rebase();
        self.engines_on = false;
        self.phase = Phase::Coast;
        self.record(EventName::CutOff, None);
        // The coast is Keplerian from here unless drag acts on it.
        if !self.inside_atmosphere() || !self.mission.drag {
            self.plan_circularisation();
        }
    }

    /// The circularisation's end event: the periapsis reached or the
    /// eccentricity at its minimum.
    fn on_circularisation_end(&mut self, tag: Tag) {
        self.rebase();
        self.engines_on = false;
        let why = if tag == Tag::CircEndPeriapsis {
            CircularisationEnd::PeriapsisReached
        } else {
            CircularisationEnd::MinimumEccentricity
        };
        self.end_circularisation(why);
        self.phase = Phase::Done;
        self.record(EventName::CircularisationEnd, None);
        self.outcome = Some(self.classify(false));
    }
}
