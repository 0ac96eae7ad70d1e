//! A parking orbit and its restart (`[mission.parking]`, issue 19 item 5):
//! the closed loop's aim on the way to the parking orbit, the cut-off into
//! it, the coast's end (fixed, or where the transfer burn puts the periapsis
//! at the target's argument of periapsis), the relight of the upper stage,
//! and the report of each burn.
//!
//! The transfer burn is the closed loop again (`closed_loop.rs`), aimed at
//! the target's apsides with the insertion at the periapsis (`peg.rs`,
//! `Insertion::at_periapsis`): the periapsis lies where the burn ends. The
//! coast therefore ends a burn's sweep before the argument of latitude
//! u = ω. With a target periapsis above the parking orbit the burn aims at
//! the transfer orbit (periapsis here, the target's apoapsis) and the
//! circularisation at its apoapsis (`circularise.rs`) raises the periapsis.

use super::names::{EventName, Phase};
use super::report::{BurnKind, BurnReport};
use super::sequencer::Sequencer;
use crate::dynamics::{position, velocity, DRAG, GRAVITY, IDEAL, STEERING};
use crate::guidance::peg::{self, Insertion};
use crate::orbit::{Conic, Elements};
use crate::staging::burn_time_for_dv;
use crate::vector::Vec3;
use std::f64::consts::{PI, TAU};

/// The secant steps of the free coast's search after its first (the
/// preview's miss falls by orders of magnitude a step: a Falcon 9 GTO
/// from 0.2° to under 1e-4° in two).
const PREVIEW_ITERATIONS: usize = 6;

/// The free coast's search ends with the previewed end this close to the
/// aim, rad (1e-4°, a five-hundredth of the verdict's tolerance on ω).
const PREVIEW_TOLERANCE_RAD: f64 = 1e-4 * PI / 180.0;

/// The state `du` rad of argument of latitude ahead of (`r`, `v`) on its
/// conic `el`: the radius of the conic at the true anomaly there, the
/// radial and transverse speeds (μ/h)·e·sin ν and (μ/h)(1 + e·cos ν).
fn ahead_on_conic(mu: f64, r: &Vec3, v: &Vec3, el: &Elements, du: f64) -> (Vec3, Vec3) {
    let h = r.cross(v);
    let x = r.normalize();
    let y = h.normalize().cross(&x);
    let (s, c) = du.sin_cos();
    let up = x * c + y * s;
    let along = y * c - x * s;
    let nu = el.true_anomaly_rad + du;
    let e = el.eccentricity;
    let k = mu / el.angular_momentum_m2_s;
    (up * el.radius_at(nu), up * (k * e * nu.sin()) + along * (k * (1.0 + e * nu.cos())))
}

/// The argument of latitude of (r, v), rad in [0, 2π): the angle from the
/// ascending node to r in the orbit's plane (from the x axis for an
/// equatorial orbit).
pub fn argument_of_latitude(r: &Vec3, v: &Vec3) -> f64 {
    let h = r.cross(v);
    let node = Vec3::new(-h.y, h.x, 0.0);
    let node = if node.norm() > 1e-12 * h.norm() { node.normalize() } else { Vec3::new(1.0, 0.0, 0.0) };
    let across = h.normalize().cross(&node);
    r.dot(&across).atan2(r.dot(&node)).rem_euclid(TAU)
}

impl Sequencer<'_> {
    /// The parking orbit's periapsis and apoapsis radii while the ascent
    /// flies to it, m (`None` after its cut-off, or without one).
    pub(super) fn parking_aim(&self) -> Option<(f64, f64)> {
        let p = self.mission.targeting.parking.filter(|_| self.parking_leg)?;
        let r = self.body.radius_m;
        Some((r + p.periapsis_altitude_m, r + p.apoapsis_altitude_m))
    }

    /// The closed loop reached the parking orbit: the engines are off (the
    /// caller cut them); coast, and plan the restart.
    pub(super) fn parking_cutoff(&mut self) {
        self.parking_leg = false;
        self.close_burn();
        self.phase = Phase::Coast;
        self.record(EventName::CutOff, None);
        self.record(EventName::CoastStart, None);
        let fixed = self.mission.targeting.parking.and_then(|p| p.coast_s);
        let coast = fixed.unwrap_or_else(|| self.free_coast_s());
        self.restart_t = Some(self.t + coast);
        if coast <= 0.0 {
            self.restart();
        }
    }

    /// The free coast, s: to where the transfer burn, started there, ends
    /// at u = ω (the target's argument of periapsis; without one, the next
    /// node, which puts the apoapsis over the equator).
    ///
    /// A first estimate from the burn's length and angular rates, then a
    /// secant search on the coast's angle with a preview of the burn
    /// ([`peg::predict_end`]): the burn's own end, its sideways drift from
    /// a plane change included, measured in the plane it ends in.
    fn free_coast_s(&self) -> f64 {
        let mu = self.body.mu_m3_s2;
        let (r, v) = (position(&self.y), velocity(&self.y));
        let Ok(el) = Elements::from_state(mu, &r, &v) else { return 0.0 };
        let (du, aim) = self.first_coast_angle(&r, &v, &el);
        let du = self.previewed_coast_angle(&r, &v, &el, du, aim).unwrap_or(du);
        // On an orbit circular to the last bits the two apsides' formulas
        // (h²/μ(1 + e) and a(1 + e), e clamped at 0) can cross by an ulp:
        // refused as apsides, that gave no coast at all (the optimal
        // ascent's parking orbit of a Falcon 9 GTO at 35° flown at rtol
        // 1e-10 restarted at its cut-off, ω 74.9° for 180°).
        let (rp, ra) = (el.periapsis_radius_m, el.apoapsis_radius_m);
        let Ok(conic) = Conic::from_apsides(rp.min(ra), ra.max(rp)) else { return 0.0 };
        let nu = el.true_anomaly_rad;
        match (conic.time_since_pericentre(mu, nu + du), conic.time_since_pericentre(mu, nu)) {
            (Ok(t1), Ok(t0)) if t1 >= t0 => t1 - t0,
            _ => 0.0,
        }
    }

    /// The coast's angle by the burn's length alone, rad, and the argument
    /// of latitude the burn is to end at.
    fn first_coast_angle(&self, r: &Vec3, v: &Vec3, el: &Elements) -> (f64, f64) {
        let mu = self.body.mu_m3_s2;
        let (rp, ra) = self.transfer_apsides(r.norm());
        // The burn's length by Tsiolkovsky (S0-14) from the speed now to the
        // periapsis speed of the orbit it flies to, v_p = √(2μ r_a / (r_p (r_p + r_a))).
        let vp = (2.0 * mu * ra / (rp * (rp + ra))).sqrt();
        let burn = self.burn_time((vp - v.norm()).max(0.0));
        // The angle it sweeps: its length times the mean of the angular
        // rates at its ends.
        let swept = 0.5 * burn * (el.angular_momentum_m2_s / r.norm_squared() + vp / rp);
        let u_now = argument_of_latitude(r, v);
        let ahead = |u: f64| (u - swept - u_now).rem_euclid(TAU);
        match self.mission.targeting.periapsis_argument_rad {
            Some(w) => (ahead(w), w),
            None if ahead(0.0) <= ahead(PI) => (ahead(0.0), 0.0),
            None => (ahead(PI), PI),
        }
    }

    /// The coast's angle from `du`, rad, at which the previewed transfer
    /// burn ends at the argument of latitude `aim`; `None` when a preview
    /// fails (the first estimate stands).
    fn previewed_coast_angle(&self, r: &Vec3, v: &Vec3, el: &Elements, du: f64, aim: f64) -> Option<f64> {
        let mu = self.body.mu_m3_s2;
        let tl = self.planned_burns();
        let cycle_s = self.closed_loop()?.cycle_s;
        let plane = |r: &Vec3, v: &Vec3| (self.fresh_plane(r, v), self.flies_dogleg());
        let miss = |du: f64| {
            let (r1, v1) = ahead_on_conic(mu, r, v, el, du);
            let (rp, ra) = self.transfer_apsides(r1.norm());
            let ins = Insertion::at_periapsis(mu, rp, ra);
            let (re, ve) = peg::predict_end(r1, v1, mu, &tl, &ins, &plane, cycle_s)?;
            Some((argument_of_latitude(&re, &ve) - aim + PI).rem_euclid(TAU) - PI)
        };
        // The end moves about one for one with the coast's angle.
        let (mut d0, mut m0) = (du, miss(du)?);
        let mut d1 = du - m0;
        for _ in 0..PREVIEW_ITERATIONS {
            let m1 = miss(d1)?;
            if m1.abs() <= PREVIEW_TOLERANCE_RAD {
                return Some(d1.rem_euclid(TAU));
            }
            let slope = (m1 - m0) / (d1 - d0);
            let step = if slope.is_finite() && slope > 0.1 { m1 / slope } else { m1 };
            (d0, m0) = (d1, m1);
            d1 -= step;
        }
        None
    }

    /// The transfer burn's periapsis and apoapsis radii, m, for a restart at
    /// radius `r_m`: what [`Sequencer::restart`] will aim at.
    fn transfer_apsides(&self, r_m: f64) -> (f64, f64) {
        let radius = self.body.radius_m;
        let t = self.mission.target;
        let two_burns = self.mission.targeting.parking.is_some_and(|p| p.two_burns(&t));
        let mut rp = radius + t.periapsis_altitude_m;
        if let Some(r) = self.transfer_periapsis_m {
            rp = rp.min(r);
        }
        if two_burns {
            rp = rp.min(r_m);
        }
        (rp, radius + t.apoapsis_altitude_m)
    }

    /// Tsiolkovsky's burn time of `dv` at full vacuum thrust (S0-14), s:
    /// the stages cut off now, from the mass now (the staging walk's
    /// `burn_time_for_dv` beyond them, or when none is left).
    fn burn_time(&self, dv: f64) -> f64 {
        let lit = self.fuel.burning();
        let flow: f64 = lit.iter().map(|&k| self.vehicle.stages[k].mass_flow()).sum();
        let thrust: f64 = lit.iter().map(|&k| self.vehicle.stages[k].thrust(0.0, 0.0)).sum();
        let propellant: f64 = lit.iter().map(|&k| self.fuel[k].propellant_kg).sum();
        if flow > 0.0 && thrust > 0.0 {
            let t = self.mass0 / flow * (1.0 - (-dv * flow / thrust).exp());
            if t * flow <= propellant {
                return t;
            }
        }
        burn_time_for_dv(self.vehicle, &self.fuel, dv).unwrap_or(propellant / flow.max(f64::MIN_POSITIVE))
    }

    /// The restart: relight the upper stage (an ignition counted) and hand
    /// the burn to the closed loop, aimed at the target or the transfer orbit.
    pub(super) fn restart(&mut self) {
        self.restart_t = None;
        self.rebase();
        let two_burns = self.mission.targeting.parking.is_some_and(|p| p.two_burns(&self.mission.target));
        if two_burns {
            self.transfer_periapsis_m = Some(position(&self.y).norm());
        }
        self.phase = Phase::ClosedLoop;
        if !self.relight() {
            self.record(EventName::Restart, None);
            self.engines_on = false;
            self.phase = Phase::Done;
            self.record(EventName::PropellantExhausted, None);
            self.outcome = Some(self.classify(true));
            self.finish_guidance(true);
            return;
        }
        self.engines_on = true;
        self.open_burn(BurnKind::Transfer);
        self.record(EventName::Restart, None);
        self.peg = None;
        match &mut self.guidance {
            Some(g) => {
                g.ended_by = super::report::GuidanceEnd::Aborted;
                g.converged = false;
            }
            // After a timed cut-off (the optimal ascent's) the closed loop
            // takes over here.
            None => self.guidance = Some(self.engaged_now()),
        }
        self.guidance_cycle();
    }

    /// Relight the stages that were cut off (an ignition each); one that has
    /// used its ignitions is out for good and the next group lights instead.
    /// `false`: nothing burns.
    pub(super) fn relight(&mut self) -> bool {
        let relit = self.fuel.burning().to_vec();
        if relit.iter().any(|&k| !self.can_ignite(k)) {
            for &k in &relit {
                self.fuel.burn_out(k);
            }
            self.stage(false);
        } else {
            for &k in &relit {
                self.ignitions_used[k] += 1;
            }
        }
        !self.fuel.burning().is_empty() || self.ignite_next_group()
    }

    /// The integrals now: time, ideal Δv, gravity, drag and steering losses.
    fn integrals(&self) -> [f64; 5] {
        [self.t, self.y[IDEAL], self.y[GRAVITY], self.y[DRAG], self.y[STEERING]]
    }

    /// Start a burn's report (missions with a parking orbit only).
    pub(super) fn open_burn(&mut self, burn: BurnKind) {
        if self.mission.targeting.parking.is_some() {
            self.burn_open = Some((burn, self.integrals()));
        }
    }

    /// End the burn under way, if any, and keep its report.
    pub(super) fn close_burn(&mut self) {
        let Some((burn, a)) = self.burn_open.take() else { return };
        let b = self.integrals();
        let start_t_s = if burn == BurnKind::Ascent { self.t_liftoff } else { a[0] };
        self.burns.push(BurnReport {
            burn,
            start_t_s,
            end_t_s: b[0],
            ideal_m_s: b[1] - a[1],
            gravity_loss_m_s: b[2] - a[2],
            drag_loss_m_s: b[3] - a[3],
            steering_loss_m_s: b[4] - a[4],
            end_argument_of_latitude_deg: argument_of_latitude(&position(&self.y), &velocity(&self.y)).to_degrees(),
        });
    }
}
