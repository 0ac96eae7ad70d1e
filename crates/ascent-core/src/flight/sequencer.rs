//! The sequencer: the flight's discrete state (phase, stages, gravity-turn
//! mode, planned circularisation) and the loop that builds a segment,
//! integrates it to its first event, and applies that event.

use super::limits::GROUND_M;
use super::memo::RecordMemo;
use super::names::{EventName, Phase};
use super::path::PathMeter;
use super::plan::EventState;
use super::plane::PlaneMeter;
use super::report::{
    BurnKind, BurnReport, CircularisationEnd, CircularisationReport, CutoffReport, DeltaVBudget, EventRecord,
    FinalOrbit, Flight, FlightError, GuidanceReport, MaxQ, OrbitJ2, Outcome, StageReport,
};
use super::sampler::Sampler;
use super::stages::{StageTimes, Stages};
use super::telemetry::{make_sample, Frame, Sample, SampleEvent, TelemetrySink};
use crate::body::Body;
use crate::dynamics::{position, velocity, Segment, State, DRAG, GRAVITY, IDEAL, STATE_LEN, STEERING, U};
use crate::guidance::TurnMode;
use crate::integrate::{self, Settings, Stats};
use crate::mission::{Mission, Options};
use crate::orbit::Elements;
use crate::staging::{air_lit, next_group_from};
use crate::vector::Vec3;
use crate::vehicle::Vehicle;

pub(super) struct Sequencer<'a> {
    pub vehicle: &'a Vehicle,
    pub mission: &'a Mission,
    pub options: &'a Options,
    pub body: &'a Body,
    pub t: f64,
    pub y: State,
    /// Each stage's propellant and flags, as the staging model reads them,
    /// and the burning stages (`stages.rs`).
    pub(super) fuel: Stages,
    pub times: Vec<StageTimes>,
    pub mass0: f64,
    pub phase: Phase,
    pub engines_on: bool,
    pub turn: TurnMode,
    pub t_liftoff: f64,
    pub circ_start: Option<f64>,
    pub plane_normal: Vec3,
    pub frame: Frame,
    pub events: Vec<EventRecord>,
    pub sink: &'a mut dyn TelemetrySink,
    pub record_samples: bool,
    pub telemetry_stopped: bool,
    pub last_sample_t: Option<f64>,
    /// Samples handed to the sink so far (at most [`super::limits::MAX_SAMPLES`]).
    pub samples: usize,
    pub next_sample_t: f64,
    pub stats: Stats,
    pub h_next: f64,
    pub max_q: Option<MaxQ>,
    pub path: PathMeter,
    /// The plane-change part of the steering loss (flights that can leave their plane).
    pub(super) plane: PlaneMeter,
    pub cutoff: Option<CutoffReport>,
    pub circ: Option<CircularisationReport>,
    pub circ_dv_start: f64,
    pub outcome: Option<Outcome>,
    pub dv_scale: f64,
    /// Jettisons, throttle buckets, engine cut-offs and coasts (`profile.rs`, `jettison.rs`).
    pub ev: EventState,
    /// Ignitions each stage has used (first ignition and every relight).
    pub ignitions_used: Vec<u32>,
    /// The closed loop's last solution.
    pub peg: Option<crate::guidance::peg::Solution>,
    /// The closed loop's report, once engaged.
    pub guidance: Option<GuidanceReport>,
    /// With `coast`: the transfer orbit's periapsis radius, m (set at engage).
    pub transfer_periapsis_m: Option<f64>,
    /// Time of the last guidance cycle, s (the next is
    /// `cycle_interval_s` later, also when the last one found no solution).
    pub last_cycle_t: f64,
    /// Time from the last guidance cycle to the next, s: `cycle_s`, or
    /// longer while the solutions agree (`cycle_fraction`).
    pub cycle_interval_s: f64,
    /// The plane the closed loop keeps, the vehicle having neared its
    /// vertex (see `closed_loop.rs`, `VERTEX_EAST_COMPONENT`).
    pub kept_plane: Option<crate::vector::Vec3>,
    /// What the flight does beyond the ascent (`simulate_extended`).
    pub extras: super::Extras,
    /// The items dropped so far, at separation (with `drop_zones`).
    pub separated: Vec<super::drop::Separated>,
    /// Coasting on to the ground after an end short of orbit (`to_ground`).
    pub falling: bool,
    /// Flying the ascent to the parking orbit (`[mission.parking]`).
    pub parking_leg: bool,
    /// When the upper stage relights in the parking orbit, s (planned at its cut-off).
    pub restart_t: Option<f64>,
    /// The burn under way (`parking.rs`): which, and its start's time and integrals.
    pub burn_open: Option<(BurnKind, [f64; 5])>,
    /// The burns closed so far (missions with a parking orbit).
    pub burns: Vec<BurnReport>,
    /// The propulsion of the burning set it was worked out for (`stages.rs`).
    pub(super) propulsion_memo: std::cell::Cell<Option<(u64, Option<usize>, crate::dynamics::Propulsion)>>,
    /// What the records of one instant share (`records.rs`).
    pub(super) record_memo: RecordMemo,
}

impl<'a> Sequencer<'a> {
    pub(super) fn new(
        vehicle: &'a Vehicle,
        mission: &'a Mission,
        options: &'a Options,
        sink: &'a mut dyn TelemetrySink,
    ) -> Self {
        let body = &mission.body;
        // Validated before the flight: the solved azimuth exists.
        let (up, normal) = mission.launch_frame();
        let r0 = mission.pad_position();
        let v0 = Vec3::new(-body.rotation_rate_rad_s * r0.y, body.rotation_rate_rad_s * r0.x, 0.0);
        let mut y = [0.0; STATE_LEN];
        y[..3].copy_from_slice(r0.as_slice());
        y[3..6].copy_from_slice(v0.as_slice());
        let fuel = Stages::new(vehicle);
        let mut frame = Frame::new(up, v0.norm(), mission.launch.longitude_rad);
        frame.sample_ground = sink.ground_track();
        let times = vec![StageTimes::default(); fuel.len()];
        Sequencer {
            vehicle,
            mission,
            options,
            body,
            t: 0.0,
            y,
            fuel,
            times,
            mass0: vehicle.lift_off_mass(),
            phase: Phase::Ascent,
            engines_on: true,
            turn: TurnMode::Vertical,
            t_liftoff: 0.0,
            circ_start: None,
            plane_normal: normal,
            frame,
            // About three records per stage (ignition, burnout, separation)
            // and a few of the flight's own.
            events: Vec::with_capacity(3 * vehicle.stages.len() + 16),
            sink,
            record_samples: options.sample_interval_s.is_some(),
            telemetry_stopped: false,
            last_sample_t: None,
            samples: 0,
            next_sample_t: 0.0,
            stats: Stats::default(),
            h_next: 0.0,
            max_q: None,
            path: PathMeter::new(mission),
            plane: PlaneMeter::new(mission.dogleg_rad() > 0.0 || !mission.yaw.is_empty()),
            cutoff: None,
            circ: None,
            circ_dv_start: 0.0,
            outcome: None,
            dv_scale: serial_vacuum_dv(vehicle).max(10.0),
            ev: EventState::new(vehicle),
            ignitions_used: vec![0; vehicle.stages.len()],
            peg: None,
            guidance: None,
            transfer_periapsis_m: None,
            last_cycle_t: 0.0,
            cycle_interval_s: 0.0,
            kept_plane: None,
            extras: super::Extras::default(),
            separated: Vec::new(),
            falling: false,
            parking_leg: mission.targeting.parking.is_some(),
            restart_t: None,
            burn_open: mission.targeting.parking.map(|_| (BurnKind::Ascent, [0.0; 5])),
            burns: Vec::new(),
            propulsion_memo: None.into(),
            record_memo: RecordMemo::default(),
        }
    }

    /// Whether a coast on the conic of (r, v) clears the ground and, when
    /// drag is on, the atmosphere: its periapsis above both.
    pub(super) fn coast_survives(&self, r: &crate::vector::Vec3, v: &crate::vector::Vec3) -> bool {
        let floor = if self.mission.drag { self.top().unwrap_or(0.0).max(0.0) } else { 0.0 };
        match Elements::from_state(self.body.mu_m3_s2, r, v) {
            Ok(el) => el.periapsis_radius_m - self.body.radius_m > floor,
            Err(_) => false,
        }
    }

    pub(super) fn top(&self) -> Option<f64> {
        self.body.atmosphere.top()
    }

    pub(super) fn inside_atmosphere(&self) -> bool {
        match self.top() {
            Some(top) => self.body.height_m(&position(&self.y)) < top,
            None => false,
        }
    }

    fn settings(&self) -> Settings<STATE_LEN> {
        let b = self.body;
        // Velocities and Δv integrals are measured against the smaller of the
        // surface circular speed and what the vehicle can do, so a short hop
        // is integrated as tightly, relative to its own Δv, as an orbital flight.
        let vscale = (b.mu_m3_s2 / b.radius_m).sqrt().min(self.dv_scale);
        let rtol = self.options.rtol;
        let mut atol = [0.0; STATE_LEN];
        for (i, a) in atol.iter_mut().enumerate() {
            *a = rtol
                * match i {
                    0..=2 => b.radius_m,
                    U => 100.0,
                    _ => vscale,
                };
        }
        Settings {
            method: self.options.method,
            rtol,
            atol,
            max_step_s: self.options.max_step_s,
            initial_step_s: self.h_next,
            max_steps: 10_000_000,
        }
    }

    /// Whether stage `i` has an ignition left.
    pub(super) fn can_ignite(&self, i: usize) -> bool {
        self.vehicle.stages[i].ignitions.is_none_or(|n| self.ignitions_used[i] < n)
    }

    pub(super) fn ignite_next_group(&mut self) -> bool {
        let Some(group) = next_group_from(self.vehicle, &self.fuel, self.fuel.first_attached()) else {
            return false;
        };
        if !group.clone().all(|i| self.can_ignite(i)) {
            return false;
        }
        if self.start_coast(group.start) {
            return true;
        }
        let lit: Vec<usize> = group.filter(|&i| !air_lit(self.vehicle, i)).collect();
        for &i in &lit {
            self.fuel.ignite(i);
            self.times[i].ignition = Some(self.t);
            self.ignitions_used[i] += 1;
        }
        self.engines_on = true;
        self.record_each(EventName::Ignition, &lit);
        true
    }

    /// Separate burnt-out stages from the bottom; ignite the next group if
    /// nothing burns. Returns false when no propellant is left at all.
    pub(super) fn stage(&mut self, ignite: bool) -> bool {
        self.separate_due();
        self.rebase();
        if !self.fuel.burning().is_empty() {
            return true;
        }
        if ignite {
            self.ignite_next_group()
        } else {
            next_group_from(self.vehicle, &self.fuel, self.fuel.first_attached()).is_some()
        }
    }

    /// Whether thrust can ever exceed weight on the pad: the lift margin at
    /// the lowest mass the pad phase reaches (the first burnout), where it
    /// is largest. Decided once, before the flight, so that the outcome of a
    /// vehicle that never lifts off does not depend on the time limit.
    fn can_lift_off(&self, seg: &Segment) -> bool {
        let u_end = self.u_limit();
        if !u_end.is_finite() {
            return false;
        }
        let mut y = self.y;
        y[U] = u_end;
        let d = seg.derive(0.0, &y);
        seg.lift_margin(&d) > 0.0
    }

    /// The lift-off check: does the thrust, held vertical on the pad, exceed
    /// the weight at t = 0? The guidance takes over once it flies. True when
    /// the vehicle can never lift off.
    fn lift_off_check(&mut self) -> bool {
        self.phase = Phase::Pad;
        let seg = self.base_segment();
        let d = seg.derive(0.0, &self.y);
        if seg.lift_margin(&d) > 0.0 {
            self.phase = Phase::Ascent;
            self.record(EventName::LiftOff, None);
            false
        } else {
            !self.can_lift_off(&seg)
        }
    }

    /// Integrate `seg` from the current state to its first event (or the
    /// time limit), sampling the telemetry every `sample_dt` on the way.
    fn integrate(&mut self, seg: &Segment, sample_dt: f64) -> Result<integrate::Stop<STATE_LEN>, FlightError> {
        self.record_memo.forget();
        let settings = self.settings();
        let phase = self.phase;
        let burning = self.burning();
        let record = self.record_samples;
        let frame = &mut self.frame;
        let sink = &mut *self.sink;
        let stopped = &mut self.telemetry_stopped;
        let last_sample_t = &mut self.last_sample_t;
        let samples = &mut self.samples;
        let next_sample = &mut self.next_sample_t;
        self.plane.begin(seg, self.t, &self.y);
        let mut observer = Sampler {
            record,
            stopped,
            last_sample_t,
            samples,
            next_sample,
            sample_dt,
            sink,
            seg,
            phase,
            burning,
            frame,
            path: &mut self.path,
            plane: &mut self.plane,
        };
        Ok(integrate::solve_observed(
            seg,
            self.t,
            &self.y,
            self.options.max_time_s,
            &settings,
            &mut self.stats,
            &mut observer,
        )?)
    }

    pub(super) fn run(&mut self) -> Result<(), FlightError> {
        self.ignite_next_group();
        self.t_liftoff = 0.0;
        if self.mission.guidance.law().kicked_on_the_pad(self.mission.launch.altitude_m) {
            self.turn = TurnMode::PitchOver;
        }
        let never_lifts_off = self.lift_off_check();
        let sample_dt = self.options.sample_interval_s.unwrap_or(f64::INFINITY);
        let limit = super::limits::segment_limit(self.vehicle, self.mission);
        // The event list and its tags, reused from segment to segment (no
        // allocation per segment once they have grown).
        let mut events = Vec::new();
        let mut tags = Vec::new();
        for _ in 0..limit {
            if self.telemetry_stopped {
                return Err(self.stopped_why());
            }
            self.burn_out(None);
            self.apply_due();
            self.engage_if_due();
            if self.outcome.is_none() && self.phase != Phase::Pad && self.body.height_m(&position(&self.y)) < GROUND_M {
                // A located event can leave the state a hair below the ground
                // (its interpolant dipped there): that is an impact.
                self.rebase();
                self.engines_on = false;
                self.record(EventName::Impact, None);
                self.outcome = Some(Outcome::Impact);
            }
            if self.outcome.is_some() && !self.fall_to_ground() {
                return Ok(());
            }
            let mut seg = self.base_segment();
            self.ev.own_seg = self.own_stage().map(|k| (k, seg.own));
            events.clear();
            seg.events = std::mem::take(&mut events);
            self.arm(&mut seg, &mut tags);
            let stop = self.integrate(&seg, sample_dt)?;
            if seg.propulsion.mass_flow_kg_s > 0.0 || seg.own.mass_flow_kg_s > 0.0 {
                self.path.derived(&seg, stop.t, &seg.derive(stop.t, &stop.y)); // before a burnout or cut-off
            }
            self.t = stop.t;
            self.y = stop.y;
            self.h_next = stop.next_step_s;
            let Some(index) = stop.event else {
                // A vehicle that can never lift off is that, whenever the
                // time limit stops it.
                let on_pad = self.phase == Phase::Pad && never_lifts_off;
                self.outcome = Some(if on_pad { Outcome::NoLiftOff } else { Outcome::TimeLimit });
                self.record(EventName::TimeLimit, None);
                return Ok(());
            };
            let Some(&tag) = tags.get(index) else {
                events = std::mem::take(&mut seg.events);
                continue;
            };
            self.handle(tag, &seg)?;
            events = std::mem::take(&mut seg.events);
        }
        Err(FlightError::TooManyEvents { t_s: self.t, limit })
    }

    /// Mark stage `forced` (the one whose burnout event fired) and every
    /// burning stage within a hair of empty as burnt out, then stage: separate,
    /// ignite the next group when nothing burns, or end the flight when no
    /// propellant is left. Also run before every segment, so a burnout that
    /// coincides with another event (max-Q at the engines' cut, say) is never
    /// missed.
    pub(super) fn burn_out(&mut self, forced: Option<usize>) {
        if !self.engines_on {
            return;
        }
        self.rebase();
        let due = |s: &Self, k: usize| {
            forced == Some(k) || s.fuel[k].propellant_kg <= 1e-9 * s.vehicle.stages[k].propellant_kg.max(1.0)
        };
        if !self.fuel.burning().iter().any(|&k| due(self, k)) {
            return;
        }
        let lit = self.fuel.burning().to_vec();
        let mut kept = None;
        for k in lit {
            if due(self, k) {
                // A thrust curve's end leaves what it did not burn in the case.
                if self.curve(k).is_none() {
                    self.fuel.set_propellant(k, 0.0);
                }
                self.fuel.burn_out(k);
                self.times[k].burnout = Some(self.t);
                self.rebase();
                self.record_kept(&mut kept, EventName::Burnout, Some(k));
            }
        }
        if self.phase == Phase::Pad {
            self.outcome = Some(Outcome::NoLiftOff);
            return;
        }
        let ignite = matches!(self.phase, Phase::Ascent | Phase::Circularise | Phase::ClosedLoop);
        if !self.stage(ignite) {
            // No propellant left anywhere.
            self.engines_on = false;
            if self.phase == Phase::Circularise {
                self.end_circularisation(CircularisationEnd::OutOfPropellant);
            }
            self.close_burn();
            self.record(EventName::PropellantExhausted, None);
            self.outcome = Some(self.classify(true));
            self.finish_guidance(true);
        } else if self.phase == Phase::ClosedLoop {
            // The vehicle changed: a fresh solution over the burns left.
            self.guidance_cycle();
        }
    }

    pub(super) fn classify(&self, exhausted: bool) -> Outcome {
        let mu = self.body.mu_m3_s2;
        let Ok(el) = Elements::from_state(mu, &position(&self.y), &velocity(&self.y)) else {
            return Outcome::Impact;
        };
        if el.specific_energy_j_kg >= 0.0 {
            Outcome::Escape
        } else if el.periapsis_radius_m - self.body.radius_m >= self.body.atmosphere.stable_altitude() {
            Outcome::Orbit
        } else if exhausted {
            Outcome::OutOfPropellant
        } else {
            Outcome::Suborbital
        }
    }

    pub(super) fn finish(mut self, samples: Vec<Sample>) -> Result<Flight, FlightError> {
        self.rebase();
        self.finish_guidance(false);
        let outcome = self.outcome.unwrap_or(Outcome::TimeLimit);
        let r = position(&self.y);
        let v = velocity(&self.y);
        let radius = self.body.radius_m;
        let final_orbit = Elements::from_state(self.body.mu_m3_s2, &r, &v).ok().map(|el| FinalOrbit {
            apoapsis_altitude_m: el.apoapsis_radius_m - radius,
            periapsis_altitude_m: el.periapsis_radius_m - radius,
            semi_major_axis_m: el.semi_major_axis_m,
            eccentricity: el.eccentricity,
            inclination_deg: el.inclination_rad.to_degrees(),
            period_s: el.period_s,
            specific_energy_j_kg: el.specific_energy_j_kg,
            ascending_node_deg: el.raan_rad.to_degrees(),
            argument_of_periapsis_deg: el.argument_of_periapsis_rad.to_degrees(),
            j2: self.body.flown_oblateness().and_then(|o| {
                OrbitJ2::of(self.body.mu_m3_s2, o, el.semi_major_axis_m, el.eccentricity, el.inclination_rad)
            }),
        });
        let y = &self.y;
        let speed_change = v.norm() - self.frame.v_start;
        let delta_v = DeltaVBudget {
            ideal_m_s: y[IDEAL],
            gravity_loss_m_s: y[GRAVITY],
            drag_loss_m_s: y[DRAG],
            steering_loss_m_s: y[STEERING],
            plane_change_loss_m_s: self.plane.loss_m_s(),
            speed_change_m_s: speed_change,
            residual_m_s: y[IDEAL] - (speed_change + y[GRAVITY] + y[DRAG] + y[STEERING]),
        };
        let stages = self
            .vehicle
            .stages
            .iter()
            .zip(self.fuel.iter().zip(&self.times))
            .map(|(st, (f, t))| StageReport {
                name: st.name.clone(),
                propellant_loaded_kg: st.propellant_kg,
                propellant_left_kg: f.propellant_kg,
                ignition_t_s: t.ignition,
                burnout_t_s: t.burnout,
                separation_t_s: t.separation,
            })
            .collect();
        if self.record_samples && self.last_sample_t != Some(self.t) {
            let seg = self.base_segment();
            let s = make_sample(
                &seg,
                self.t,
                &self.y,
                self.phase,
                self.burning(),
                Some(SampleEvent { name: EventName::End, stage: None }),
                &self.frame,
            );
            self.emit(&s);
        }
        if self.telemetry_stopped {
            return Err(self.stopped_why());
        }
        let (drops, landing) = (self.drops()?, self.landing(outcome));
        let jettisoned = self.jettisons_dropped();
        Ok(Flight {
            outcome,
            end_t_s: self.t,
            end_mass_kg: self.mass0,
            end_altitude_m: self.body.height_m(&r),
            end_position_m: [r.x, r.y, r.z],
            end_velocity_m_s: [v.x, v.y, v.z],
            end_ground: self.frame.ground(&self.base_segment(), self.t, &self.y),
            end_iip: self.frame.impact(&self.base_segment(), self.t, &self.y),
            end_iip_drag: None,
            final_orbit,
            target_apoapsis_altitude_m: self.mission.target.apoapsis_altitude_m,
            target_periapsis_altitude_m: self.mission.target.periapsis_altitude_m,
            events: self.events,
            stages,
            jettisoned,
            max_q: self.max_q,
            path: self.path.report(self.mission, (self.t, self.body.height_m(&r))),
            cutoff: self.cutoff,
            circularisation: self.circ,
            delta_v,
            solver: self.stats,
            guidance: self.guidance,
            drops,
            landing,
            burns: self.burns,
            launch: None,
            samples,
        })
    }
}

/// Vacuum Δv of the stages fired one after another (a scale for the
/// integration tolerances, not a budget), m/s.
fn serial_vacuum_dv(v: &Vehicle) -> f64 {
    let mut m = v.lift_off_mass();
    let mut dv = 0.0;
    for s in &v.stages {
        let m1 = m - s.propellant_kg;
        dv += s.thrust(0.0, 0.0) / s.mass_flow() * (m / m1).ln();
        m = m1 - s.dry_mass_kg;
    }
    if dv.is_finite() {
        dv
    } else {
        f64::INFINITY
    }
}
