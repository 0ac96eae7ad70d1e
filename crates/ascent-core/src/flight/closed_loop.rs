//! Flying the closed-loop upper-stage guidance (`mission.upper = closed-loop`):
//! when it takes over, its cycles (a solution every `cycle_s` and at every
//! staging), its cut-off on the target energy, and its report.
//!
//! The law itself lives in `guidance/peg.rs`; this file feeds it the state,
//! the target plane and the remaining burns (the staging model's walk, with
//! stages that have used their ignitions left out).

use super::names::{EventName, Phase};
use super::report::{CutoffReport, GuidanceEnd, GuidanceReport};
use super::sequencer::Sequencer;
use crate::dynamics::{flat_field_apoapsis, position, velocity};
use crate::guidance::peg::{self, Insertion, Start, Stretch, Timeline, Warm, FREEZE_T_GO_S};
use crate::mission::Upper;
use crate::orbit::Elements;
use crate::staging::burns;
use crate::vector::Vec3;

/// The energy cut-off is armed only this close to the planned end, s: on the
/// way, a lofted solution may pass the target energy and lose it again
/// (thrust against a climb that must be stopped), and a cut-off there would
/// end the burn hundreds of seconds early.
pub const CUTOFF_WINDOW_S: f64 = 20.0;

/// The time to the next guidance cycle after a solution `new` at `t_s`
/// (time since lift-off), s, with `last` the solution flown until now and
/// the interval it was flown for.
///
/// `cycle_s` with `cycle_fraction` = 0 (or no solution, one that did not
/// converge, or one whose reach differs from the last one's: a plan that
/// became reachable or stopped being). Otherwise a cycle whose command agrees with the
/// last one's, carried to now ([`peg::command_change`] at most
/// [`AGREEMENT`]), doubles the interval, up to `cycle_fraction` × the time
/// to go and never past the opening of the cut-off's window (the cut-off
/// is armed by the cycle there); inside the window, up to the freeze
/// ([`FREEZE_T_GO_S`] before the end). One that disagrees by at most twice
/// the agreement halves the interval (the solutions drift apart slowly:
/// the interval was too long, not the solution wrong); one that disagrees
/// more goes back to `cycle_s`. The interval follows the solutions alone,
/// never the integrator's steps, so a flight converges as the tolerance
/// tightens.
///
/// Two solutions that both cannot reach the insertion (the burns left fly
/// to their end, the rest reported short) follow the same rule: at a
/// payload's edge the plan is short for most of the burn, by a shortfall
/// that falls to nothing as the burn goes on, with commands that agree to
/// 1e-7; at `cycle_s` there a Falcon 9 at its tuned payload took 290
/// cycles, now 38, with the same orbit and 0.01 kg less at the end, and
/// `payload --ascent tune` 3.3 times less CPU.
///
/// (Before 2026-12-25 inside the window the cycles ran at
/// `cycle_s`, 16 of them for commands that agreed to 1e-6, and every
/// disagreement went back to `cycle_s`, so a burn whose solutions drift
/// by 2e-4 a second, the Saturn V's S-II, climbed 1, 2, 4, 8, 16 s again
/// after each. BENCHMARKS.md, "The plan's engine cut-offs".)
pub fn next_interval(
    c: &crate::mission::ClosedLoop,
    last: Option<(&peg::Solution, f64)>,
    new: Option<&peg::Solution>,
    t_s: f64,
) -> f64 {
    let (Some(new), Some((last, interval))) = (new, last) else {
        return c.cycle_s;
    };
    if !(c.cycle_fraction > 0.0 && new.converged && new.reachable == last.reachable) {
        return c.cycle_s;
    }
    let change = peg::command_change(&last.command, &new.command, t_s, new.t_go_s);
    if change > 2.0 * AGREEMENT {
        return c.cycle_s;
    }
    if change > AGREEMENT {
        return (0.5 * interval).max(c.cycle_s);
    }
    let longest = if new.t_go_s <= CUTOFF_WINDOW_S {
        new.t_go_s - FREEZE_T_GO_S
    } else {
        (c.cycle_fraction * new.t_go_s).min(new.t_go_s - CUTOFF_WINDOW_S)
    };
    (2.0 * interval).min(longest).max(c.cycle_s)
}

/// Two cycles' commands agree when their steering fractions differ by at
/// most this over the burn left (about 0.1°): the longer cycles of
/// `cycle_fraction` are taken only then. At 5e-4 the library's flights took
/// 1.3–3.5 times the cycles of 2e-3 (the Saturn V 248 against 137, the
/// PSLV-XL 417 against 240) for the same misses and end masses within
/// 2.5 kg.
pub const AGREEMENT: f64 = 2e-3;

/// The plane through the vehicle of the target inclination is kept fixed
/// once its normal's east component falls below this (the plane's heading
/// at the vehicle within about 6° of due east or west: the vehicle within
/// 0.5° of latitude of the vertex for a 30° plane). Near the vertex that
/// plane turns fast with the vehicle's latitude (its east component is
/// √(1 − (cos i / cos φ)²)), so each cycle steered to a different plane:
/// the Saturn V's S-IVB solutions jumped by up to 0.12 between cycles 1 s
/// apart, and the Delta II's (launched at 28.5° into 28.7°) disagreed all
/// through its burn. Kept: the Saturn V's jumps under 1e-5, and its cycles
/// and the Delta II's 123 → 44 with 5 kg more at the end (BENCHMARKS.md,
/// "The plan's engine cut-offs"). At 0.2 and 0.3 the Saturn V kept its
/// plane from the engagement on and lost 17 kg.
pub const VERTEX_EAST_COMPONENT: f64 = 0.1;

impl Sequencer<'_> {
    /// The closed loop's settings, when it is selected; with a timed
    /// cut-off into a parking orbit (the optimal ascent's), the default
    /// closed loop's for the burns after it.
    pub(super) fn closed_loop(&self) -> Option<crate::mission::ClosedLoop> {
        match self.mission.targeting.upper {
            Upper::ClosedLoop(c) => Some(c),
            Upper::Timed(_) if self.mission.targeting.parking.is_some() && !self.parking_leg => {
                Some(crate::mission::ClosedLoop::default())
            }
            Upper::Seed | Upper::Timed(_) => None,
        }
    }

    /// Altitude at which the closed loop takes over, m (`None` in the seed's sequence).
    pub(super) fn engage_altitude(&self) -> Option<f64> {
        let c = self.closed_loop()?;
        Some(c.engage_altitude_m.unwrap_or_else(|| match self.top() {
            Some(top) => top,
            None => 0.5 * self.mission.target.periapsis_altitude_m,
        }))
    }

    /// Periapsis and apoapsis radii the burn aims at, m: the target's, or
    /// with `coast` the transfer orbit's (periapsis at the insertion altitude).
    fn aim(&self) -> (f64, f64) {
        if let Some(parking) = self.parking_aim() {
            return parking;
        }
        let b = self.body;
        let t = self.mission.target;
        let ra = b.radius_m + t.apoapsis_altitude_m;
        let mut rp = b.radius_m + t.periapsis_altitude_m;
        if let Some(r) = self.transfer_periapsis_m {
            rp = rp.min(r);
        }
        (rp, ra)
    }

    /// Specific orbital energy of the orbit the burn aims at, J/kg.
    pub(super) fn target_energy(&self) -> f64 {
        let (rp, ra) = self.aim();
        -self.body.mu_m3_s2 / (ra + rp)
    }

    /// Time of the next guidance cycle, s (none once the solution is frozen).
    pub(super) fn next_cycle_t(&self) -> Option<f64> {
        let c = self.closed_loop()?;
        let frozen = self.peg.as_ref().is_some_and(|g| g.t_go_s <= FREEZE_T_GO_S);
        (!frozen).then_some(self.last_cycle_t + self.cycle_interval_s.max(c.cycle_s))
    }

    /// Time to go now, by the last solution, s.
    fn t_go_now(&self) -> Option<f64> {
        let p = self.peg.as_ref()?;
        Some(p.t_go_s - (self.t - self.t_liftoff - p.command.t0_s))
    }

    /// Whether the energy cut-off is armed (near the planned end; see
    /// [`CUTOFF_WINDOW_S`]).
    pub(super) fn cutoff_armed(&self) -> bool {
        self.t_go_now().is_none_or(|t| t <= CUTOFF_WINDOW_S)
    }

    /// The remaining burns as the law plans them: every stage left, in the
    /// staging model's order, without stages that cannot ignite again.
    pub(super) fn planned_burns(&self) -> Timeline {
        let mut from = self.fuel.to_vec();
        for (k, f) in from.iter_mut().enumerate() {
            let limit = self.vehicle.stages[k].ignitions;
            let used = self.ignitions_used[k];
            let burning_now = f.is_burning() && self.engines_on;
            // A stage not burning now needs an ignition to contribute.
            if !burning_now && limit.is_some_and(|n| used >= n) {
                f.propellant_kg = 0.0;
            }
        }
        let since = |t: f64| t - self.t_liftoff;
        let pieces: Vec<Stretch> = burns(self.vehicle, &from)
            .since_liftoff(since(self.t))
            .jettisoned(&self.jettisons_dropped())
            .engines(|i, j| self.ev.is_cut(i, j), |i| self.times[i].ignition.map(since))
            .take(crate::staging::most_burns(self.vehicle, self.vehicle.stages.len()))
            .map(|b| Stretch {
                thrust_n: b.thrust_vac_n,
                mass_flow_kg_s: b.mass_flow_kg_s,
                mass_start_kg: b.mass_start_kg,
                propellant_kg: b.propellant_kg,
            })
            .collect();
        let a_max = self.mission.throttle.max_acceleration_g.map_or(f64::INFINITY, |a| a * crate::body::G0);
        Timeline::new(&pieces, a_max)
    }

    fn insertion(&self) -> Insertion {
        let (rp, ra) = self.aim();
        Insertion::at_periapsis(self.body.mu_m3_s2, rp, ra)
    }

    /// The target's plane when a node is named: its inclination and node.
    fn node_plane(&self) -> Option<Vec3> {
        let t = &self.mission.targeting;
        t.inclination_rad.zip(t.node_rad).map(|(i, n)| peg::node_plane(i, n))
    }

    /// Whether the closed loop flies to a fixed plane, nulling the distance
    /// from it too (a dogleg's): a named node, or a target inclination the
    /// site cannot launch into directly.
    ///
    /// With a parking orbit the plane change is the transfer burn's, with
    /// the burn's Δv (issue 19 item 4), and the ascent flies to the nearest
    /// plane the site reaches, due east or west. The transfer burn steers to
    /// the target inclination's plane through the vehicle, as a direct
    /// launch does, whatever its coast and argument of periapsis: the
    /// coast's end, when free, is placed by a preview of that burn
    /// (`parking.rs`), sideways drift included, so the periapsis lands where
    /// the argument of periapsis asks. (A plane about the parking orbit's
    /// line of nodes, the earlier rule for a burn planned to end at a node,
    /// made the answer jump between ω = 180° and 179.999999°: 261.7 against
    /// 343.0 kg left on the Falcon 9 GTO.)
    pub(super) fn flies_dogleg(&self) -> bool {
        let t = &self.mission.targeting;
        let below = t.inclination_rad.is_some() && self.mission.dogleg_rad() > 0.0;
        self.node_plane().is_some() || (t.parking.is_none() && below)
    }

    /// The inclination the closed loop steers to when it flies no fixed
    /// plane: on the way to a parking orbit before a plane change, the one
    /// the site reaches nearest the target's; otherwise the target's (the
    /// nearest reachable plane when it does not pass over the vehicle).
    fn leg_inclination(&self, i: f64) -> f64 {
        if !(self.parking_leg && self.mission.targeting.parking.is_some()) {
            return i;
        }
        self.mission.parking_inclination_rad().unwrap_or(i)
    }

    /// The plane the closed loop steers to: the target's when a node is
    /// named; a dogleg's, chosen once at engagement and kept, or the plane
    /// kept at its vertex; otherwise
    /// [`Sequencer::fresh_plane`].
    fn guided_plane(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        if let Some(n) = self.kept_plane {
            return n;
        }
        match &self.peg {
            Some(p) if self.flies_dogleg() && self.node_plane().is_none() => p.command.normal,
            _ => self.fresh_plane(r, v),
        }
    }

    /// The plane a cycle at (`r`, `v`) would choose afresh: the target's when
    /// a node is named; a dogleg's (the nearest plane of the target
    /// inclination about the current line of nodes); otherwise the plane of
    /// [`Sequencer::leg_inclination`] nearest the vehicle, or the current
    /// plane when no inclination is asked.
    pub(super) fn fresh_plane(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        if let Some(n) = self.node_plane() {
            return n;
        }
        match self.mission.targeting.inclination_rad {
            Some(i) if self.flies_dogleg() => peg::dogleg_plane(r, v, i),
            Some(i) => peg::target_plane(r, v, self.leg_inclination(i)),
            None => peg::current_plane(r, v),
        }
    }

    /// Whether the closed loop flies a fixed plane, nulling the distance
    /// from it with the out-of-plane speed: a dogleg's ([`Sequencer::flies_dogleg`]),
    /// or the plane through the vehicle once it was kept at its vertex
    /// ([`Sequencer::keep_at_the_vertex`]).
    fn fixed_plane(&self) -> bool {
        self.flies_dogleg() || self.kept_plane.is_some()
    }

    /// Keep the plane `normal` of this cycle from now on when the vehicle
    /// nears its vertex (see [`VERTEX_EAST_COMPONENT`]); it is then flown
    /// as a fixed plane, as a dogleg's. Only for a target inclination flown
    /// as the plane through the vehicle, without a parking orbit.
    fn keep_at_the_vertex(&mut self, r: &Vec3, normal: &Vec3) {
        let t = &self.mission.targeting;
        if self.fixed_plane() || t.parking.is_some() || t.inclination_rad.is_none() {
            return;
        }
        let east = Vec3::z().cross(r);
        let en = east.norm();
        if en > 1e-9 * r.norm() && (normal.dot(&east) / en).abs() < VERTEX_EAST_COMPONENT {
            self.kept_plane = Some(*normal);
        }
    }

    /// Solve a guidance cycle from the current state; keeps the last
    /// solution when none is found.
    pub(super) fn guidance_cycle(&mut self) {
        // The propellant burnt since the segment began is taken off first:
        // the burns are planned from what is left now.
        self.rebase();
        let r = position(&self.y);
        let v = velocity(&self.y);
        let normal = self.guided_plane(&r, &v);
        self.keep_at_the_vertex(&r, &normal);
        let dogleg = self.fixed_plane();
        let start = Start { t_s: self.t - self.t_liftoff, r, v, mu: self.body.mu_m3_s2, normal, dogleg };
        let tl = self.planned_burns();
        let warm = self.peg.as_ref().map_or(Warm { t_go_s: 0.0, slope: f64::NAN }, |p| Warm {
            t_go_s: p.t_go_s - (start.t_s - p.command.t0_s),
            slope: p.slope,
        });
        self.last_cycle_t = self.t;
        if let Some(report) = &mut self.guidance {
            report.cycles += 1;
        }
        let solved = peg::solve(&start, &self.insertion(), &tl, warm);
        self.cycle_interval_s = self.closed_loop().map_or(0.0, |c| {
            let last = self.peg.as_ref().map(|p| (p, self.cycle_interval_s.max(c.cycle_s)));
            next_interval(&c, last, solved.as_ref(), start.t_s)
        });
        match solved {
            Some(sol) => {
                if let Some(report) = &mut self.guidance {
                    report.converged = sol.converged && sol.reachable;
                    report.t_go_s = sol.t_go_s;
                    report.dv_to_go_m_s = sol.shortfall_m_s;
                }
                self.peg = Some(sol);
            }
            None => {
                if let Some(report) = &mut self.guidance {
                    report.converged = false;
                }
                if let Some(p) = &mut self.peg {
                    // Keep flying the last command, but do not freeze on it
                    // forever: the next cycle tries again.
                    p.t_go_s = p.t_go_s.max(FREEZE_T_GO_S + 1.0);
                }
            }
        }
        // Inside the window already past the target energy (the event only
        // sees a rising crossing): the cut-off is now.
        if self.phase == Phase::ClosedLoop && self.cutoff_armed() && self.orbit_energy() >= self.target_energy() {
            self.guided_cutoff();
        }
    }

    /// The closed loop's engagement as a state, not only as a crossing: an
    /// ascent already at or above the engage altitude engages now. The
    /// engage event shares its function with the atmosphere's exit when
    /// it engages at the top; of two events located at one instant only
    /// one ends the segment, and the next starts on the other's zero, so
    /// its crossing is never seen again (a Falcon 9 dogleg at rtol 1e-12
    /// flew open-loop to burnout that way).
    pub(super) fn engage_if_due(&mut self) {
        if self.phase != Phase::Ascent || self.guidance.is_some() || self.outcome.is_some() {
            return;
        }
        if self.engage_altitude().is_some_and(|h| self.body.height_m(&position(&self.y)) >= h) {
            self.engage();
        }
    }

    /// The closed loop's report as it takes over now.
    pub(super) fn engaged_now(&self) -> GuidanceReport {
        GuidanceReport {
            engaged_at_s: self.t,
            engaged_altitude_m: self.body.height_m(&position(&self.y)),
            cycles: 0,
            converged: false,
            t_go_s: f64::NAN,
            dv_to_go_m_s: 0.0,
            apoapsis_error_m: None,
            periapsis_error_m: None,
            inclination_error_deg: None,
            ended_by: GuidanceEnd::Aborted,
        }
    }

    /// The closed loop takes over from the open-loop program.
    pub(super) fn engage(&mut self) {
        self.rebase();
        self.phase = Phase::ClosedLoop;
        self.guidance = Some(self.engaged_now());
        if self.closed_loop().is_some_and(|c| c.coast) {
            // The transfer's periapsis: where the ascent is heading anyway (its
            // apoapsis now), not below the atmosphere's top or the vehicle.
            let mu = self.body.mu_m3_s2;
            let r = position(&self.y);
            let apo = Elements::from_state(mu, &r, &velocity(&self.y))
                .ok()
                .filter(|e| e.specific_energy_j_kg < 0.0)
                .map_or(0.0, |e| e.apoapsis_radius_m);
            let low = (self.body.radius_m + self.top().unwrap_or(0.0)).max(r.norm());
            let rp = self.body.radius_m + self.mission.target.periapsis_altitude_m;
            let quarter = low + 0.25 * (rp - low).max(0.0);
            self.transfer_periapsis_m = Some(apo.min(quarter).max(low));
        }
        self.record(EventName::GuidanceEngaged, None);
        self.guidance_cycle();
    }

    fn orbit_energy(&self) -> f64 {
        0.5 * velocity(&self.y).norm_squared() - self.body.mu_m3_s2 / position(&self.y).norm()
    }

    /// The target energy is reached: cut the engines, the flight is over.
    pub(super) fn guided_cutoff(&mut self) {
        let mu = self.body.mu_m3_s2;
        let r = position(&self.y);
        let v = velocity(&self.y);
        let el = Elements::from_state(mu, &r, &v).ok();
        self.cutoff = Some(CutoffReport {
            t_s: self.t,
            altitude_m: self.body.height_m(&r),
            speed_m_s: v.norm(),
            keplerian_apoapsis_altitude_m: el.map_or(f64::NAN, |e| e.apoapsis_radius_m - self.body.radius_m),
            flat_field_apoapsis_altitude_m: flat_field_apoapsis(mu, self.body.radius_m, &self.y),
            rule: self.mission.cutoff,
        });
        self.rebase();
        self.engines_on = false;
        if let Some(g) = &mut self.guidance {
            g.ended_by = GuidanceEnd::TargetReached;
            g.dv_to_go_m_s = 0.0;
            g.converged = true;
        }
        if self.parking_leg {
            self.parking_cutoff();
            return;
        }
        self.close_burn();
        // With `coast` (or a parking orbit below the target's periapsis) the
        // transfer orbit's periapsis is set.
        if self.transfer_periapsis_m.is_some() && self.aim().0 < self.aim().1 {
            // On the transfer orbit: coast to its apoapsis and circularise there.
            self.phase = Phase::Coast;
            self.record(EventName::CutOff, None);
            if !self.inside_atmosphere() || !self.mission.drag {
                self.plan_circularisation();
            }
            return;
        }
        self.phase = Phase::Done;
        self.record(EventName::CutOff, None);
        self.outcome = Some(self.classify(false));
    }

    /// Fill the report's misses from the final state (and the Δv to go when
    /// the propellant ran out).
    pub(super) fn finish_guidance(&mut self, exhausted: bool) {
        let mu = self.body.mu_m3_s2;
        let r = position(&self.y);
        let v = velocity(&self.y);
        let el = Elements::from_state(mu, &r, &v).ok();
        let radius = self.body.radius_m;
        let target = self.mission.target;
        let inclination = self.mission.targeting.inclination_rad;
        // The plane the closed loop flew to (a dogleg's is fixed at engagement).
        let normal = self.guided_plane(&r, &v);
        let Some(g) = &mut self.guidance else {
            return;
        };
        if exhausted && g.ended_by != GuidanceEnd::TargetReached {
            g.ended_by = GuidanceEnd::OutOfPropellant;
            // What is missing: the angular momentum still to gain at the
            // insertion radius, and the radial and out-of-plane speeds to null.
            let ins =
                Insertion::at_periapsis(mu, radius + target.periapsis_altitude_m, radius + target.apoapsis_altitude_m);
            let up = r / r.norm();
            let hdir = normal.cross(&up).normalize();
            let dh = ins.radius_m * ins.speed_m_s - r.norm() * v.dot(&hdir);
            let vr = v.dot(&up);
            let vn = v.dot(&normal);
            let dv = ((dh / ins.radius_m).max(0.0).powi(2) + vr * vr + vn * vn).sqrt();
            g.dv_to_go_m_s = if dv.is_finite() { dv } else { f64::NAN };
        }
        if let Some(el) = el.filter(|e| e.specific_energy_j_kg < 0.0) {
            g.apoapsis_error_m = Some(el.apoapsis_radius_m - radius - target.apoapsis_altitude_m);
            g.periapsis_error_m = Some(el.periapsis_radius_m - radius - target.periapsis_altitude_m);
        }
        if let (Some(el), Some(i)) = (el, inclination) {
            g.inclination_error_deg = Some((el.inclination_rad - i).to_degrees());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::peg::{Command, Solution};
    use crate::mission::ClosedLoop;

    fn solution(t0_s: f64, a: f64, b: f64, t_go_s: f64) -> Solution {
        let command = Command { t0_s, a, b, e: 0.0, f: 0.0, normal: Vec3::z() };
        Solution { command, t_go_s, reachable: true, converged: true, shortfall_m_s: 0.0, slope: 1.0 }
    }

    const ADAPTIVE: ClosedLoop =
        ClosedLoop { engage_altitude_m: None, cycle_s: 1.0, cycle_fraction: 0.1, coast: false };

    #[test]
    fn an_agreeing_solution_doubles_the_cycle_up_to_its_bounds() {
        // The same steering line, solved 2 s later: it agrees.
        let last = solution(100.0, -0.2, 1e-3, 302.0);
        let new = solution(102.0, -0.2 + 2e-3, 1e-3, 300.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 2.0)), Some(&new), 102.0), 4.0);
        // Up to the fraction of the time to go...
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 20.0)), Some(&new), 102.0), 30.0);
        // ... and never past the cut-off window's opening.
        let near = solution(102.0, -0.2 + 2e-3, 1e-3, 30.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&near), 102.0), 3.0);
        let window = solution(102.0, -0.2 + 2e-3, 1e-3, CUTOFF_WINDOW_S + 1.5);
        let w = next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&window), 102.0);
        assert_eq!(w, 1.5, "the next cycle is at the window's opening");
        let closing = solution(102.0, -0.2 + 2e-3, 1e-3, 20.5);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&closing), 102.0), 1.0);
        // Inside the window: doubling on, up to the freeze.
        let inside = solution(102.0, -0.2 + 2e-3, 1e-3, 19.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 4.0)), Some(&inside), 102.0), 8.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 16.0)), Some(&inside), 102.0), 19.0 - FREEZE_T_GO_S);
        let last_seconds = solution(102.0, -0.2 + 2e-3, 1e-3, FREEZE_T_GO_S + 0.5);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 16.0)), Some(&last_seconds), 102.0), 1.0);
    }

    #[test]
    fn a_disagreeing_or_doubtful_solution_shortens_the_cycle() {
        let last = solution(100.0, -0.2, 1e-3, 302.0);
        let turned = solution(102.0, -0.2 + 2e-3 + 3.0 * AGREEMENT, 1e-3, 300.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&turned), 102.0), 1.0);
        // A drift just past the agreement halves the interval instead.
        let drifted = solution(102.0, -0.2 + 2e-3 + 1.5 * AGREEMENT, 1e-3, 300.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&drifted), 102.0), 4.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 1.0)), Some(&drifted), 102.0), 1.0);
        let mut short = solution(102.0, -0.2 + 2e-3, 1e-3, 300.0);
        short.reachable = false;
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&short), 102.0), 1.0);
        // Short and short again, agreeing: the cycle lengthens as any other.
        let mut last_short = last;
        last_short.reachable = false;
        assert_eq!(next_interval(&ADAPTIVE, Some((&last_short, 8.0)), Some(&short), 102.0), 16.0);
        let reached = solution(102.0, -0.2 + 2e-3, 1e-3, 300.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last_short, 8.0)), Some(&reached), 102.0), 1.0);
        let mut unconverged = solution(102.0, -0.2 + 2e-3, 1e-3, 300.0);
        unconverged.converged = false;
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), Some(&unconverged), 102.0), 1.0);
        assert_eq!(next_interval(&ADAPTIVE, None, Some(&unconverged), 102.0), 1.0);
        assert_eq!(next_interval(&ADAPTIVE, Some((&last, 8.0)), None, 102.0), 1.0);
        // cycle_fraction = 0 is the fixed cycle of before.
        let fixed = ClosedLoop { cycle_fraction: 0.0, ..ADAPTIVE };
        let agreeing = solution(102.0, -0.2 + 2e-3, 1e-3, 300.0);
        assert_eq!(next_interval(&fixed, Some((&last, 8.0)), Some(&agreeing), 102.0), 1.0);
    }
}
