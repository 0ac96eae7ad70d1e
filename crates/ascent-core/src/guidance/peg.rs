//! Closed-loop vacuum guidance to a target orbit: a powered-explicit-guidance
//! (PEG-like) law in the spirit of the Shuttle's PEG and its successor UPFG,
//! written from the equations in docs/equations.md ("Closed-loop guidance").
//!
//! Insertion is at the target periapsis radius r_T, radial velocity zero,
//! horizontal speed v_T = √(μ·(2/r_T − 2/(r_a + r_p))) (the circular speed for
//! a circular target), in a target plane. The thrust direction is, in the
//! local frame (up, in-plane horizontal ĥ, plane normal n̂):
//!
//! f_r = A + B·τ + (μ/r² − v_h²/r)/a,  f_n = E + F·τ,  f_h = √(1 − f_r² − f_n²)
//!
//! (τ time since the cycle's solution, a the thrust acceleration). The
//! gravity-and-centrifugal term makes the net radial acceleration (A + B·τ)·a
//! and the net out-of-plane acceleration (E + F·τ)·a, so A, B, E, F follow
//! from the thrust integrals b₀ = ∫a, b₁ = ∫t·a, c₀ = ∫(T−t)·a,
//! c₁ = ∫(T−t)·t·a over the time to go T, and T from the angular momentum
//! still to gain, h_T − h = ∫ r·f_h·a dt. The integrals are taken over the
//! vehicle's remaining burns (every stage left, the staging model's walk,
//! with the acceleration limit), so one solution spans all the stages.
//!
//! Its gravity model is the sphere's μ/r², whatever field the flight flies:
//! with J2 (docs/equations.md, "J2 gravity") the law does not model the
//! oblateness, and re-solving from the flown state every cycle corrects for
//! it as for any unmodelled force (a J2 flight reaches its target:
//! `tests/j2.rs`).
//!
//! Every loop is bounded; a solution that fails (a singular system, a
//! non-finite number) keeps the previous one.

use super::Context;
use crate::vector::Vec3;

/// Largest |f_r| the law commands (the rest goes to the horizontal).
pub const MAX_RADIAL_FRACTION: f64 = 0.95;
/// Largest |f_n| the law commands.
pub const MAX_NORMAL_FRACTION: f64 = 0.7;
/// Secant iterations for the time to go, per solution.
pub const MAX_ITERATIONS: usize = 24;
/// Below this time to go the solution is frozen (the linear system becomes
/// singular as T → 0); the last coefficients are flown to the cut-off, s.
pub const FREEZE_T_GO_S: f64 = 4.0;
/// Simpson intervals per burn stretch.
const NODES: usize = 16;

mod preview;
pub use preview::predict_end;

/// A stretch of burn at constant full-throttle thrust and mass flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Vacuum thrust, N.
    pub thrust_n: f64,
    /// Mass flow at full throttle, kg/s.
    pub mass_flow_kg_s: f64,
    /// Mass at the start, kg.
    pub mass_start_kg: f64,
    /// Propellant burnt in the stretch, kg.
    pub propellant_kg: f64,
}

/// A stretch of the predicted thrust-acceleration history.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Span {
    /// Full throttle: a = F / (m₀ − ṁ·t).
    Free { thrust_n: f64, mass_flow_kg_s: f64, mass_start_kg: f64, duration_s: f64 },
    /// Held at the acceleration limit.
    Capped { accel_m_s2: f64, duration_s: f64 },
}

impl Span {
    fn duration(&self) -> f64 {
        match *self {
            Span::Free { duration_s, .. } | Span::Capped { duration_s, .. } => duration_s,
        }
    }

    fn accel(&self, t: f64) -> f64 {
        match *self {
            Span::Free { thrust_n, mass_flow_kg_s, mass_start_kg, .. } => {
                thrust_n / (mass_start_kg - mass_flow_kg_s * t).max(1e-9)
            }
            Span::Capped { accel_m_s2, .. } => accel_m_s2,
        }
    }
}

/// The predicted thrust-acceleration history of the remaining burns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Timeline {
    spans: Vec<Span>,
    /// Total burn time left, s.
    pub total_s: f64,
}

impl Timeline {
    /// The history of `pieces` burnt one after another at full throttle,
    /// held at `max_accel_m_s2` (infinite for no limit).
    pub fn new(pieces: &[Stretch], max_accel_m_s2: f64) -> Timeline {
        let mut spans = Vec::new();
        for p in pieces {
            if !(p.thrust_n > 0.0
                && p.mass_flow_kg_s > 0.0
                && p.propellant_kg > 0.0
                && p.mass_start_kg > p.propellant_kg)
            {
                continue;
            }
            let m_end = p.mass_start_kg - p.propellant_kg;
            let m_cap = p.thrust_n / max_accel_m_s2; // F/m = a_max here
            if m_cap.partial_cmp(&m_end) != Some(std::cmp::Ordering::Greater) {
                spans.push(Span::Free {
                    thrust_n: p.thrust_n,
                    mass_flow_kg_s: p.mass_flow_kg_s,
                    mass_start_kg: p.mass_start_kg,
                    duration_s: p.propellant_kg / p.mass_flow_kg_s,
                });
                continue;
            }
            let m_free_end = m_cap.min(p.mass_start_kg);
            if p.mass_start_kg > m_free_end {
                spans.push(Span::Free {
                    thrust_n: p.thrust_n,
                    mass_flow_kg_s: p.mass_flow_kg_s,
                    mass_start_kg: p.mass_start_kg,
                    duration_s: (p.mass_start_kg - m_free_end) / p.mass_flow_kg_s,
                });
            }
            // Capped: ṁ_eff = ṁ·a_max·m/F, so m decays exponentially.
            let d = (m_free_end / m_end).ln() * p.thrust_n / (p.mass_flow_kg_s * max_accel_m_s2);
            if d.is_finite() && d > 0.0 {
                spans.push(Span::Capped { accel_m_s2: max_accel_m_s2, duration_s: d });
            }
        }
        let total_s = spans.iter().map(Span::duration).sum();
        Timeline { spans, total_s }
    }

    /// Thrust acceleration at `t` s from now (0 beyond the last burn), m/s².
    pub fn accel(&self, t: f64) -> f64 {
        let mut start = 0.0;
        for s in &self.spans {
            let end = start + s.duration();
            if t < end {
                return s.accel((t - start).max(0.0));
            }
            start = end;
        }
        0.0
    }

    /// Quadrature nodes (t, weight·a(t)) over [0, T] (Simpson per span).
    fn nodes(&self, t_go: f64, out: &mut Vec<(f64, f64)>) {
        out.clear();
        let mut start = 0.0;
        for s in &self.spans {
            if start >= t_go {
                break;
            }
            let end = (start + s.duration()).min(t_go);
            let h = (end - start) / NODES as f64;
            if h > 0.0 {
                for k in 0..=NODES {
                    let w = if k == 0 || k == NODES {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let tl = h * k as f64;
                    out.push((start + tl, w * h / 3.0 * s.accel(tl)));
                }
            }
            start += s.duration();
        }
    }

    /// Δv of the whole history, m/s.
    #[cfg(test)]
    pub fn delta_v(&self) -> f64 {
        let mut nodes = Vec::new();
        self.nodes(self.total_s, &mut nodes);
        nodes.iter().map(|&(_, wa)| wa).sum()
    }

    /// Burn time for `dv` m/s (the total when it is more than the burns give), s.
    pub fn time_for_dv(&self, dv: f64) -> f64 {
        let mut left = dv;
        let mut start = 0.0;
        for s in &self.spans {
            let d = s.duration();
            let got = match *s {
                Span::Free { thrust_n, mass_flow_kg_s, mass_start_kg, duration_s } => {
                    let ve = thrust_n / mass_flow_kg_s;
                    let full = ve * (mass_start_kg / (mass_start_kg - mass_flow_kg_s * duration_s)).ln();
                    if full >= left {
                        let m1 = mass_start_kg / (left / ve).exp();
                        return start + (mass_start_kg - m1) / mass_flow_kg_s;
                    }
                    full
                }
                Span::Capped { accel_m_s2, duration_s } => {
                    if accel_m_s2 * duration_s >= left {
                        return start + left / accel_m_s2;
                    }
                    accel_m_s2 * duration_s
                }
            };
            left -= got;
            start += d;
        }
        self.total_s
    }
}

/// The insertion the law aims at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Insertion {
    /// Radius, m.
    pub radius_m: f64,
    /// Horizontal speed there, m/s.
    pub speed_m_s: f64,
}

impl Insertion {
    /// Insertion at the periapsis of an orbit of radii `rp` × `ra` (m) about `mu`.
    pub fn at_periapsis(mu: f64, rp: f64, ra: f64) -> Insertion {
        Insertion { radius_m: rp, speed_m_s: (2.0 * mu * ra / (rp * (ra + rp))).sqrt() }
    }
}

/// The coefficients of one guidance cycle: what the steering law flies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Time of the solution (time since lift-off, as [`Context::t_s`]), s.
    pub t0_s: f64,
    /// Radial coefficients A (1) and B (1/s).
    pub a: f64,
    /// See `a`.
    pub b: f64,
    /// Out-of-plane coefficients E (1) and F (1/s).
    pub e: f64,
    /// See `e`.
    pub f: f64,
    /// Unit normal of the target plane.
    pub normal: Vec3,
}

/// How far two commands' steering differs over the burn left: the largest
/// difference of their radial and out-of-plane coefficients (a + b·τ and
/// e + f·τ, each from its own solution's time) at `t_s` and `t_go_s` later,
/// as fractions of the thrust (1e-3 is about 0.06°). The gravity term is the
/// same for both and cancels; the fractions are linear in time, so the ends
/// bound the difference. Infinite when either is not finite.
pub fn command_change(old: &Command, new: &Command, t_s: f64, t_go_s: f64) -> f64 {
    let at = |c: &Command, t: f64| {
        let tau = t - c.t0_s;
        (c.a + c.b * tau, c.e + c.f * tau)
    };
    let (r0, n0, r1, n1) = (at(old, t_s), at(new, t_s), at(old, t_s + t_go_s), at(new, t_s + t_go_s));
    let d = [(old.normal - new.normal).norm(), r0.0 - n0.0, r0.1 - n0.1, r1.0 - n1.0, r1.1 - n1.1];
    if d.iter().all(|x| x.is_finite()) {
        d.iter().fold(0.0, |w, x| w.max(x.abs()))
    } else {
        f64::INFINITY
    }
}

/// A solution of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// The command to fly.
    pub command: Command,
    /// Time to go, s.
    pub t_go_s: f64,
    /// The burns left can reach the insertion (false: `t_go_s` is all the
    /// burn time left and `shortfall_m_s` is what is missing).
    pub reachable: bool,
    /// The time to go converged within the iteration cap.
    pub converged: bool,
    /// Δv still to go, estimated beyond the burns left, m/s (0 when reachable).
    pub shortfall_m_s: f64,
    /// The slope of the angular-momentum miss against the time to go at the
    /// solution, by its last secant, m²/s² (NaN when none was taken): the
    /// next cycle's first secant step starts from it.
    pub slope: f64,
}

/// Where a cycle's search for the time to go starts: the last cycle's time
/// to go, carried to now, and its slope ([`Solution::slope`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warm {
    /// Time to go, s (≤ 0 for none).
    pub t_go_s: f64,
    /// Slope of the miss, m²/s² (NaN for none).
    pub slope: f64,
}

/// Unit normal of the plane of inclination `i` (rad) through position `r`
/// whose motion is closest to velocity `v` (the plane's normal z-component
/// is cos i). At a latitude above `i` the nearest reachable plane (heading
/// due east or west) is returned.
pub fn target_plane(r: &Vec3, v: &Vec3, inclination_rad: f64) -> Vec3 {
    let up = r / r.norm();
    let east = Vec3::z().cross(&up);
    let en = east.norm();
    if en < 1e-12 {
        // At a pole every plane through it is polar.
        return current_plane(r, v);
    }
    let east = east / en;
    let north = up.cross(&east);
    let beta = (inclination_rad.cos() / north.z.max(1e-12)).clamp(-1.0, 1.0);
    let alpha = (1.0 - beta * beta).max(0.0).sqrt();
    let n1 = east * alpha + north * beta;
    let n2 = east * (-alpha) + north * beta;
    // The horizontal direction of motion of normal n is n × up.
    if n1.cross(&up).dot(v) >= n2.cross(&up).dot(v) {
        n1
    } else {
        n2
    }
}

/// The target plane of a dogleg: the plane of inclination `i` (rad) about
/// the same line of nodes as the plane of motion (`r`, `v`). Below the
/// site's latitude no plane of inclination `i` passes over the vehicle; of
/// the planes of inclination `i` this one's normal is nearest the current
/// one's (the angle between them is the inclination change alone), so the
/// plane change is least. The closed loop takes it once, when it engages,
/// and steers to it (the distance from it nulled with the out-of-plane
/// speed, [`Start::dogleg`]): a plane chosen afresh every cycle would move
/// away as the vehicle yaws towards it.
pub fn dogleg_plane(r: &Vec3, v: &Vec3, inclination_rad: f64) -> Vec3 {
    let h = current_plane(r, v);
    node_plane(inclination_rad, h.x.atan2(-h.y))
}

/// Unit normal of the plane of inclination `i` and ascending node `node`
/// (rad, from the inertial x axis): h/|h| = (sin i sin Ω, −sin i cos Ω, cos i).
pub fn node_plane(inclination_rad: f64, node_rad: f64) -> Vec3 {
    let (si, ci) = inclination_rad.sin_cos();
    let (sn, cn) = node_rad.sin_cos();
    Vec3::new(si * sn, -si * cn, ci)
}

/// Unit normal of the current orbit plane (z when the motion is radial).
pub fn current_plane(r: &Vec3, v: &Vec3) -> Vec3 {
    let h = r.cross(v);
    let n = h.norm();
    if n > 1e-9 {
        h / n
    } else {
        Vec3::z()
    }
}

/// Local frame of a command at position `r`: (up, in-plane horizontal, normal).
#[inline]
fn frame(r: &Vec3, rn: f64, normal: &Vec3) -> (Vec3, Vec3, Vec3) {
    let up = r / rn;
    let h = normal.cross(&up);
    let hn = h.norm();
    let h = if hn > 1e-12 { h / hn } else { Vec3::y() };
    (up, h, up.cross(&h))
}

/// The thrust direction of `cmd` in context `c`.
#[inline]
pub fn direction(cmd: &Command, c: &Context) -> Vec3 {
    let (up, hdir, n) = frame(&c.r, c.rn, &cmd.normal);
    let accel = if c.mass_kg > 0.0 { c.thrust_n / c.mass_kg } else { 0.0 };
    if accel.is_nan() || accel <= 0.0 {
        return hdir;
    }
    let vr = c.v.dot(&up);
    let vh2 = (c.v - up * vr).norm_squared();
    let tau = c.t_s - cmd.t0_s;
    let fr = (cmd.a + cmd.b * tau + (c.mu / (c.rn * c.rn) - vh2 / c.rn) / accel)
        .clamp(-MAX_RADIAL_FRACTION, MAX_RADIAL_FRACTION);
    let fn_ = (cmd.e + cmd.f * tau).clamp(-MAX_NORMAL_FRACTION, MAX_NORMAL_FRACTION);
    let fh = (1.0 - fr * fr - fn_ * fn_).max(0.0).sqrt();
    let d = up * fr + n * fn_ + hdir * fh;
    let dn = d.norm();
    if dn > 0.0 && dn.is_finite() {
        d / dn
    } else {
        hdir
    }
}

/// Everything a cycle's solution starts from.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    /// Time since lift-off, s.
    pub t_s: f64,
    /// Position, m.
    pub r: Vec3,
    /// Velocity, m/s.
    pub v: Vec3,
    /// Gravitational parameter, m³/s².
    pub mu: f64,
    /// Unit normal of the target plane.
    pub normal: Vec3,
    /// A dogleg: the vehicle is not in the target plane (the plane of
    /// [`dogleg_plane`]), and its distance from it, r·n̂, is nulled with the
    /// out-of-plane speed v·n̂. Otherwise the plane passes through the
    /// vehicle and only the out-of-plane speed is nulled.
    pub dogleg: bool,
}

#[derive(Clone, Copy)]
struct Linear {
    a: f64,
    b: f64,
    e: f64,
    f: f64,
    hgain: f64,
}

/// Solve for `T` given: the steering coefficients and the angular momentum gained.
fn evaluate(s: &Start, ins: &Insertion, tl: &Timeline, t_go: f64, nodes: &mut Vec<(f64, f64)>) -> Option<Linear> {
    let rn = s.r.norm();
    let (up, hdir, n) = frame(&s.r, rn, &s.normal);
    let vr = s.v.dot(&up);
    let (vn, offset) = if s.dogleg { (s.v.dot(&s.normal), s.r.dot(&s.normal)) } else { (s.v.dot(&n), 0.0) };
    let vh = s.v.dot(&hdir);
    tl.nodes(t_go, nodes);
    let (mut b0, mut b1, mut c0, mut c1) = (0.0, 0.0, 0.0, 0.0);
    for &(t, wa) in nodes.iter() {
        b0 += wa;
        b1 += wa * t;
        c0 += wa * (t_go - t);
        c1 += wa * (t_go - t) * t;
    }
    let det = b0 * c1 - b1 * c0;
    if !det.is_finite() || det.abs() <= 1e-12 * (b0 * c1).abs().max(1e-300) {
        return None;
    }
    let solve2 = |p: f64, q: f64| ((p * c1 - b1 * q) / det, (b0 * q - c0 * p) / det);
    let (a, b) = solve2(-vr, ins.radius_m - rn - vr * t_go);
    let (e, f) = solve2(-vn, -vn * t_go - offset);
    let (e, f) = if s.dogleg { within_yaw_limit((e, f), solve2(0.0, -offset), t_go) } else { (e, f) };
    // Gravity-minus-centrifugal term, linear between now and insertion.
    let a0 = tl.accel(0.0);
    let at = tl.accel((t_go - 1e-9).max(0.0)).max(a0 * 1e-3);
    if a0.is_nan() || a0 <= 0.0 {
        return None;
    }
    let g0 = (s.mu / (rn * rn) - vh * vh / rn) / a0;
    let gt = (s.mu / (ins.radius_m * ins.radius_m) - ins.speed_m_s * ins.speed_m_s / ins.radius_m) / at;
    let mut hgain = 0.0;
    for &(t, wa) in nodes.iter() {
        let x = if t_go > 0.0 { t / t_go } else { 0.0 };
        let fr = (a + b * t + g0 + (gt - g0) * x).clamp(-MAX_RADIAL_FRACTION, MAX_RADIAL_FRACTION);
        let fnn = (e + f * t).clamp(-MAX_NORMAL_FRACTION, MAX_NORMAL_FRACTION);
        let fh = (1.0 - fr * fr - fnn * fnn).max(0.0).sqrt();
        let r_here = rn + (ins.radius_m - rn) * x;
        hgain += r_here * fh * wa;
    }
    let ok = [a, b, e, f, hgain].iter().all(|x| x.is_finite());
    ok.then_some(Linear { a, b, e, f, hgain })
}

/// The largest out-of-plane fraction a dogleg's plan may ask for: twice the
/// thrust sideways (the steering itself is clamped to
/// [`MAX_NORMAL_FRACTION`]). A plan beyond the clamp is flown clamped and
/// re-planned each cycle as the distance closes; one beyond this limit is
/// out of reach. Measured on a Falcon 9 from the Cape (5 t to 20°, the
/// final inclination): 27.28° with the limit at 0.7, 26.92° at 1.0, 26.57°
/// at 1.4, 26.18° at 2.0; at 2.8 a 15 t one to 25° runs away to 29.6°, and
/// at 4.0 the 5 t one to 25° to 30.6°.
const DOGLEG_PLAN_LIMIT: f64 = 2.0;

/// A dogleg's out-of-plane steering f_n = e + f·t (t from now to t_go)
/// planned within [`DOGLEG_PLAN_LIMIT`]: `full` nulls the out-of-plane speed
/// and the distance from the target plane, `offset` is the distance's part
/// of it (linear in the distance). When `full` asks for more than the limit
/// anywhere in the burn (its ends: f_n is linear), the distance is nulled
/// only in part, the largest part the limit allows (bisection on the
/// fraction k of the distance: the peak |f_n| is convex in k); the speed is
/// always nulled. Clamped instead, the steering pushed sideways at the
/// limit through the whole burn and never turned back: a Falcon 9 asked for
/// 24° from the Cape's 28.5° (a plane 500 km away) ended at 41.6°; now 26.3°,
/// the target not reached but the orbit on the target's side.
fn within_yaw_limit(full: (f64, f64), offset: (f64, f64), t_go: f64) -> (f64, f64) {
    let limit = DOGLEG_PLAN_LIMIT;
    let peak = |k: f64| {
        let (e, f) = (full.0 - (1.0 - k) * offset.0, full.1 - (1.0 - k) * offset.1);
        e.abs().max((e + f * t_go).abs())
    };
    if peak(1.0) <= limit || !peak(1.0).is_finite() {
        return full;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    if peak(0.0) > limit {
        hi = 0.0;
    }
    for _ in 0..50 {
        if hi - lo < 1e-6 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if peak(mid) <= limit {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let k = lo;
    (full.0 - (1.0 - k) * offset.0, full.1 - (1.0 - k) * offset.1)
}

/// What the warm start of a cycle found: the solution (time to go, its
/// linear solution, the slope), or the evaluations it made, for the cold
/// search to go on from (the guess's, and the first secant step's).
enum WarmStart {
    Solved(f64, Linear, f64),
    Tried(Option<(f64, Linear)>, Option<(f64, (f64, Linear))>),
}

/// The warm start's evaluations: `g` at the guess, then one secant step
/// from it along the last cycle's slope, while inside (0, T_max).
fn warm_steps(
    g: &impl Fn(f64, &mut Vec<(f64, f64)>) -> Option<(f64, Linear)>,
    nodes: &mut Vec<(f64, f64)>,
    warm: Warm,
    guess: f64,
    t_max: f64,
    tol: f64,
) -> Option<WarmStart> {
    if !(warm.slope.is_finite() && warm.slope > 0.0 && warm.t_go_s > 0.0 && warm.t_go_s < t_max) {
        return Some(WarmStart::Tried(None, None));
    }
    let (g0, l0) = g(guess, nodes)?;
    if g0.abs() <= tol {
        return Some(WarmStart::Solved(guess, l0, warm.slope));
    }
    let t = guess - g0 / warm.slope;
    let mut second = None;
    if t > 0.0 && t < t_max && t != guess {
        let (g1, l1) = g(t, nodes)?;
        if g1.abs() <= tol {
            return Some(WarmStart::Solved(t, l1, (g1 - g0) / (t - guess)));
        }
        second = Some((t, (g1, l1)));
    }
    Some(WarmStart::Tried(Some((g0, l0)), second))
}

/// One cycle: the time to go and the coefficients from `start` to `ins`
/// over the burns of `tl`, starting the search from `warm` (a time to go
/// ≤ 0 for none). `None` when no finite solution exists (the caller keeps
/// its last one).
///
/// Warm-started from the last cycle, the first secant step takes
/// the last cycle's slope instead of a second trial 5 % away, and a guess or
/// first step that already meets the tolerance is the solution, without the
/// evaluation at the end of the burns (the insertion is reached before it,
/// so it is reachable). In flight this takes about 2 evaluations a cycle
/// instead of 5 (BENCHMARKS.md, "issue 22").
pub fn solve(start: &Start, ins: &Insertion, tl: &Timeline, warm: Warm) -> Option<Solution> {
    if tl.total_s.is_nan() || tl.total_s <= 0.0 {
        return None;
    }
    let rn = start.r.norm();
    let (up, hdir, n) = frame(&start.r, rn, &start.normal);
    let h_now = rn * start.v.dot(&hdir);
    let dh = ins.radius_m * ins.speed_m_s - h_now;
    let mut nodes = Vec::with_capacity(64);
    let t_max = tl.total_s;
    let guess = if warm.t_go_s > 0.0 && warm.t_go_s.is_finite() {
        warm.t_go_s.min(t_max)
    } else {
        let vr = start.v.dot(&up);
        let vn = start.v.dot(&n);
        let dv = ((ins.speed_m_s - start.v.dot(&hdir)).powi(2) + vr * vr + vn * vn).sqrt();
        // (A timeline of less than a millisecond is all the guess can be.)
        tl.time_for_dv(dv).max(1e-3).min(t_max)
    };
    let g = |t: f64, nodes: &mut Vec<(f64, f64)>| evaluate(start, ins, tl, t, nodes).map(|l| (l.hgain - dh, l));
    let command = |l: &Linear| Command { t0_s: start.t_s, a: l.a, b: l.b, e: l.e, f: l.f, normal: start.normal };
    let tol = 1e-7 * (ins.radius_m * ins.speed_m_s).abs().max(1.0);
    // Warm: the guess, one secant step; either within tolerance is the solution.
    let (first, second) = match warm_steps(&g, &mut nodes, warm, guess, t_max, tol)? {
        WarmStart::Solved(t_go_s, l, slope) => {
            let (reachable, converged, shortfall_m_s) = (true, true, 0.0);
            return Some(Solution { command: command(&l), t_go_s, reachable, converged, shortfall_m_s, slope });
        }
        WarmStart::Tried(first, second) => (first, second),
    };
    // All the burns left are not enough: fly them all, report the rest.
    let (g_max, l_max) = g(t_max, &mut nodes)?;
    if g_max < 0.0 {
        return Some(Solution {
            command: command(&l_max),
            t_go_s: t_max,
            reachable: false,
            converged: true,
            shortfall_m_s: -g_max / ins.radius_m,
            slope: f64::NAN,
        });
    }
    let (mut t0, (mut g0, mut l0)) = (guess, first.map_or_else(|| g(guess, &mut nodes), Some)?);
    let (mut t1, (mut g1, mut l1)) = match second {
        Some(s) => s,
        None => {
            let t1 = if g0 < 0.0 { (guess * 1.05).min(t_max) } else { guess * 0.95 };
            (t1, g(t1, &mut nodes)?)
        }
    };
    // Bracket kept when found: [lo, hi] with g(lo) < 0 ≤ g(hi).
    let (mut lo, mut hi) = (0.0, t_max);
    for (t, gv) in [(t0, g0), (t1, g1)] {
        if gv < 0.0 {
            lo = f64::max(lo, t);
        } else {
            hi = f64::min(hi, t);
        }
    }
    for _ in 0..MAX_ITERATIONS {
        let slope = (g1 - g0) / (t1 - t0);
        if g1.abs() <= tol {
            return Some(Solution {
                command: command(&l1),
                t_go_s: t1,
                reachable: true,
                converged: true,
                shortfall_m_s: 0.0,
                slope,
            });
        }
        let mut t2 = if slope.is_finite() && slope > 0.0 { t1 - g1 / slope } else { f64::NAN };
        if !(t2 > lo && t2 < hi) {
            t2 = 0.5 * (lo + hi);
        }
        let (g2, l2) = g(t2, &mut nodes)?;
        if g2 < 0.0 {
            lo = t2;
        } else {
            hi = t2;
        }
        (t0, g0, l0) = (t1, g1, l1);
        (t1, g1, l1) = (t2, g2, l2);
    }
    let _ = l0;
    Some(Solution {
        command: command(&l1),
        t_go_s: t1,
        reachable: true,
        converged: g1.abs() <= 1e3 * tol,
        shortfall_m_s: 0.0,
        slope: (g1 - g0) / (t1 - t0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const COLD: Warm = Warm { t_go_s: 0.0, slope: f64::NAN };

    #[test]
    fn the_command_change_is_the_steering_difference_over_the_burn_left() {
        let c = |t0_s: f64, a: f64, b: f64, e: f64, f: f64| Command { t0_s, a, b, e, f, normal: Vec3::z() };
        let old = c(10.0, -0.2, 1e-3, 0.01, -1e-4);
        // The same lines, written from a later time: no change.
        let same = c(12.0, -0.2 + 2e-3, 1e-3, 0.01 - 2e-4, -1e-4);
        assert!(command_change(&old, &same, 12.0, 100.0) < 1e-15);
        // A radial offset of 1e-3 now and a slope that adds 1e-3 at the end.
        let moved = c(12.0, -0.2 + 2e-3 + 1e-3, 1e-3 + 1e-5, 0.01 - 2e-4, -1e-4);
        assert_relative_eq!(command_change(&old, &moved, 12.0, 100.0), 2e-3, max_relative = 1e-9);
        // The out-of-plane line counts the same way.
        let yawed = c(12.0, -0.2 + 2e-3, 1e-3, 0.01 - 2e-4 + 5e-4, -1e-4);
        assert_relative_eq!(command_change(&old, &yawed, 12.0, 100.0), 5e-4, max_relative = 1e-9);
        // A new plane is a change.
        let tilted = Command { normal: Vec3::new(0.0, 0.01, 1.0).normalize(), ..same };
        assert!(command_change(&old, &tilted, 12.0, 100.0) > 9e-3);
        let broken = Command { a: f64::NAN, ..same };
        assert_eq!(command_change(&old, &broken, 12.0, 100.0), f64::INFINITY);
    }

    #[test]
    fn timeline_matches_tsiolkovsky_and_the_limit() {
        let p = Stretch { thrust_n: 3000.0, mass_flow_kg_s: 1.0, mass_start_kg: 1000.0, propellant_kg: 500.0 };
        let tl = Timeline::new(&[p], f64::INFINITY);
        assert_relative_eq!(tl.total_s, 500.0);
        assert_relative_eq!(tl.delta_v(), 3000.0 * 2f64.ln(), max_relative = 1e-6);
        assert_relative_eq!(tl.time_for_dv(3000.0 * 1.5f64.ln()), 1000.0 - 1000.0 / 1.5, max_relative = 1e-9);
        // Held at 4 m/s² from m = 750 kg down: same Δv, longer burn.
        let capped = Timeline::new(&[p], 4.0);
        assert_relative_eq!(capped.delta_v(), 3000.0 * 2f64.ln(), max_relative = 1e-6);
        assert!(capped.total_s > 500.0);
        assert_relative_eq!(capped.accel(capped.total_s - 1.0), 4.0);
    }

    #[test]
    fn target_plane_has_the_inclination_and_follows_the_motion() {
        let lat = 0.3f64;
        let r = Vec3::new(lat.cos(), 0.0, lat.sin()) * 6.4e6;
        let v = Vec3::new(0.0, 7000.0, 100.0);
        for i in [0.5f64, 1.0, 1.5] {
            let n = target_plane(&r, &v, i);
            assert_relative_eq!(n.norm(), 1.0, max_relative = 1e-12);
            assert!(n.dot(&r).abs() < 1e-6);
            assert_relative_eq!(n.z, i.cos(), max_relative = 1e-12);
            assert!(n.cross(&r).dot(&v) > 0.0);
        }
    }

    #[test]
    fn a_warm_start_finds_the_cold_solution() {
        let mu: f64 = 3.5316e12;
        let r0: f64 = 680e3;
        let v_c = (mu / r0).sqrt();
        let start = Start {
            t_s: 0.0,
            r: Vec3::new(r0, 0.0, 0.0),
            v: Vec3::new(0.0, v_c - 500.0, 10.0),
            mu,
            normal: Vec3::z(),
            dogleg: false,
        };
        let piece = Stretch { thrust_n: 20_000.0, mass_flow_kg_s: 6.0, mass_start_kg: 2000.0, propellant_kg: 1000.0 };
        let tl = Timeline::new(&[piece], f64::INFINITY);
        let ins = Insertion::at_periapsis(mu, r0, r0);
        let cold = solve(&start, &ins, &tl, COLD).expect("a solution");
        assert!(cold.reachable && cold.converged && cold.slope > 0.0, "{cold:?}");
        // From the solution itself, from guesses 10 % off, with the slope
        // right, halved and doubled: the same time to go within the
        // tolerance of the miss (1e-7 of h, over the slope), the same plane.
        let h_tol = 1e-7 * ins.radius_m * ins.speed_m_s / cold.slope;
        for (dt, k) in [(0.0, 1.0), (0.1, 1.0), (-0.1, 1.0), (0.1, 0.5), (-0.1, 2.0)] {
            let warm = Warm { t_go_s: cold.t_go_s * (1.0 + dt), slope: cold.slope * k };
            let sol = solve(&start, &ins, &tl, warm).expect("a solution");
            assert!(sol.reachable && sol.converged && sol.slope > 0.0, "{sol:?}");
            assert!((sol.t_go_s - cold.t_go_s).abs() <= 2.0 * h_tol, "{dt} {k}: {} vs {}", sol.t_go_s, cold.t_go_s);
            assert_relative_eq!(sol.command.e, cold.command.e, max_relative = 1e-4, epsilon = 1e-9);
        }
        // Out of reach, a warm start still finds the shortfall.
        let short = Timeline::new(&[Stretch { propellant_kg: 50.0, ..piece }], f64::INFINITY);
        let sol = solve(&start, &ins, &short, Warm { t_go_s: 0.5 * short.total_s, slope: cold.slope }).expect("one");
        assert!(!sol.reachable && sol.slope.is_nan());
        assert_relative_eq!(sol.t_go_s, short.total_s);
    }

    #[test]
    fn solve_finds_the_time_to_go_and_the_shortfall() {
        let mu: f64 = 3.5316e12;
        let r0: f64 = 680e3;
        let v_c = (mu / r0).sqrt();
        let start = Start {
            t_s: 0.0,
            r: Vec3::new(r0, 0.0, 0.0),
            v: Vec3::new(0.0, v_c - 500.0, 0.0),
            mu,
            normal: Vec3::z(),
            dogleg: false,
        };
        let piece = Stretch { thrust_n: 20_000.0, mass_flow_kg_s: 6.0, mass_start_kg: 2000.0, propellant_kg: 1000.0 };
        let tl = Timeline::new(&[piece], f64::INFINITY);
        let ins = Insertion::at_periapsis(mu, r0, r0);
        let sol = solve(&start, &ins, &tl, COLD).expect("a solution");
        assert!(sol.reachable && sol.converged);
        // A little above the rocket-equation time of 500 m/s: some thrust holds the altitude.
        let t_ideal = tl.time_for_dv(500.0);
        assert!(sol.t_go_s > t_ideal && sol.t_go_s < 1.1 * t_ideal, "{} vs {t_ideal}", sol.t_go_s);
        // In plane: no yaw.
        assert!(sol.command.e.abs() < 1e-12 && sol.command.f.abs() < 1e-12);
        // With 50 kg of propellant (~80 m/s) it is out of reach: all the burn, and the rest reported.
        let short = Timeline::new(&[Stretch { propellant_kg: 50.0, ..piece }], f64::INFINITY);
        let sol = solve(&start, &ins, &short, COLD).expect("a solution");
        assert!(!sol.reachable);
        assert_relative_eq!(sol.t_go_s, short.total_s);
        assert!(sol.shortfall_m_s > 350.0 && sol.shortfall_m_s < 450.0, "{}", sol.shortfall_m_s);
        // No burns: no solution (the caller keeps its last one).
        assert!(solve(&start, &ins, &Timeline::new(&[], f64::INFINITY), COLD).is_none());
        // A burn shorter than the guess's 1 ms floor (a stage engaged with
        // 2 g of propellant left; found by flying random vehicles, where the
        // floor above the end panicked): all of it, and the rest reported.
        let crumb = Timeline::new(&[Stretch { propellant_kg: 0.002, ..piece }], f64::INFINITY);
        assert!(crumb.total_s > 0.0 && crumb.total_s < 1e-3);
        let sol = solve(&start, &ins, &crumb, COLD).expect("a solution");
        assert!(!sol.reachable);
        assert_relative_eq!(sol.t_go_s, crumb.total_s);
    }
}
