//! A preview of a closed-loop burn: the law flown over its own plan, in a
//! vacuum about a point mass, to see where the burn ends before it starts.
//!
//! The free coast of a parking orbit (`flight/parking.rs`) ends where the
//! transfer burn, started there, puts the periapsis at the target's
//! argument of periapsis. Where the burn ends depends on more than its
//! length: a burn that also turns the plane carries the vehicle sideways,
//! out of the parking orbit's plane (a Falcon 9 turning 1.5° at the node,
//! about 10 km north, which moved the periapsis 0.2° off the node). The
//! preview flies the law as the flight will, cycle by cycle (each cycle's
//! plane from `plane`, its burns from the same timeline, shifted), and
//! returns the state at the planned end.

use super::{direction, solve, Command, Insertion, Span, Start, Timeline, Warm};
use crate::guidance::Context;
use crate::vector::Vec3;

/// The longest integration step of a preview, s (classical Runge–Kutta on
/// a smooth burn: at 1 s the end position of a 50 s Falcon 9 transfer
/// burn agrees with a 0.25 s step's to well under a metre).
const STEP_S: f64 = 1.0;

/// The most cycles a preview flies before it gives up.
const MAX_CYCLES: usize = 400;

impl Timeline {
    /// The same history `dt` s later: what is left of it then.
    pub fn after(&self, dt: f64) -> Timeline {
        let mut spans = Vec::with_capacity(self.spans.len());
        let mut start = 0.0;
        for s in &self.spans {
            let d = s.duration();
            let end = start + d;
            if end > dt {
                let gone = (dt - start).max(0.0);
                spans.push(match *s {
                    Span::Free { thrust_n, mass_flow_kg_s, mass_start_kg, duration_s } => Span::Free {
                        thrust_n,
                        mass_flow_kg_s,
                        mass_start_kg: mass_start_kg - mass_flow_kg_s * gone,
                        duration_s: duration_s - gone,
                    },
                    Span::Capped { accel_m_s2, duration_s } => {
                        Span::Capped { accel_m_s2, duration_s: duration_s - gone }
                    }
                });
            }
            start = end;
        }
        let total_s = spans.iter().map(Span::duration).sum();
        Timeline { spans, total_s }
    }
}

/// The law's burn from (`r`, `v`) over `tl` to `ins`, previewed: the state
/// at its planned end (position, velocity), or `None` when a cycle finds no
/// solution. A cycle that cannot reach the insertion flies all the burns
/// left, as the flight's does (a later cycle may reach it). `plane` gives each
/// cycle's target plane and whether the distance from it is nulled too
/// (a dogleg's); `cycle_s` is the shortest interval between cycles (the
/// interval is a tenth of the time to go, as the flight's default cadence
/// takes when its cycles agree).
pub fn predict_end(
    r: Vec3,
    v: Vec3,
    mu: f64,
    tl: &Timeline,
    ins: &Insertion,
    plane: &dyn Fn(&Vec3, &Vec3) -> (Vec3, bool),
    cycle_s: f64,
) -> Option<(Vec3, Vec3)> {
    let (mut r, mut v, mut t) = (r, v, 0.0);
    let mut warm = Warm { t_go_s: 0.0, slope: f64::NAN };
    for _ in 0..MAX_CYCLES {
        let (normal, dogleg) = plane(&r, &v);
        let start = Start { t_s: t, r, v, mu, normal, dogleg };
        let sol = solve(&start, ins, &tl.after(t), warm)?;
        let end = t + sol.t_go_s;
        let frozen = sol.t_go_s <= super::FREEZE_T_GO_S;
        let next = if frozen { end } else { (t + (0.1 * sol.t_go_s).max(cycle_s)).min(end) };
        (r, v) = fly(&sol.command, tl, mu, (r, v), t, next);
        if !(r.norm().is_finite() && v.norm().is_finite()) {
            return None;
        }
        warm = Warm { t_go_s: sol.t_go_s - (next - t), slope: sol.slope };
        t = next;
        if next >= end {
            return Some((r, v));
        }
    }
    None
}

/// The state after flying `cmd` from `t0` to `t1` (s from the preview's
/// start) with the thrust acceleration of `tl`: classical Runge–Kutta in
/// steps of at most [`STEP_S`].
fn fly(cmd: &Command, tl: &Timeline, mu: f64, y: (Vec3, Vec3), t0: f64, t1: f64) -> (Vec3, Vec3) {
    let accel = |t: f64, r: &Vec3, v: &Vec3| {
        let rn = r.norm();
        let a = tl.accel(t);
        let ctx = Context {
            t_s: t,
            r: *r,
            rn,
            v: *v,
            v_rel: *v,
            altitude_m: 0.0,
            mu,
            mass_kg: 1.0,
            thrust_n: a,
            mass_flow_kg_s: 0.0,
            density_kg_m3: 0.0,
            plane_normal: cmd.normal,
        };
        r * (-mu / (rn * rn * rn)) + direction(cmd, &ctx) * a
    };
    let n = ((t1 - t0) / STEP_S).ceil().max(1.0);
    let h = (t1 - t0) / n;
    let (mut r, mut v) = y;
    for k in 0..n as usize {
        let t = t0 + h * k as f64;
        let (k1r, k1v) = (v, accel(t, &r, &v));
        let (r2, v2) = (r + k1r * (0.5 * h), v + k1v * (0.5 * h));
        let (k2r, k2v) = (v2, accel(t + 0.5 * h, &r2, &v2));
        let (r3, v3) = (r + k2r * (0.5 * h), v + k2v * (0.5 * h));
        let (k3r, k3v) = (v3, accel(t + 0.5 * h, &r3, &v3));
        let (r4, v4) = (r + k3r * h, v + k3v * h);
        let (k4r, k4v) = (v4, accel(t + h, &r4, &v4));
        r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    (r, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::peg::{target_plane, Stretch};

    fn stage() -> Timeline {
        let s =
            Stretch { thrust_n: 981_000.0, mass_flow_kg_s: 287.0, mass_start_kg: 40_000.0, propellant_kg: 30_000.0 };
        Timeline::new(&[s], f64::INFINITY)
    }

    #[test]
    fn a_timeline_later_is_what_is_left_of_it() {
        let tl = stage();
        let later = tl.after(30.0);
        assert!((later.total_s - (tl.total_s - 30.0)).abs() < 1e-9);
        for t in [0.0, 10.0, 50.0] {
            assert!((later.accel(t) - tl.accel(t + 30.0)).abs() < 1e-9 * tl.accel(t + 30.0));
        }
        assert_eq!(tl.after(tl.total_s + 1.0).total_s, 0.0);
    }

    #[test]
    fn a_previewed_burn_reaches_the_insertion_it_plans() {
        let mu = 3.986_004_418e14;
        let rp = 6_378_137.0 + 185_000.0;
        let ra = 6_378_137.0 + 35_786_000.0;
        let r = Vec3::new(rp, 0.0, 0.0);
        let v = Vec3::new(0.0, (mu / rp).sqrt(), 0.0);
        let ins = Insertion::at_periapsis(mu, rp, ra);
        let plane = |r: &Vec3, v: &Vec3| (target_plane(r, v, 0.0), false);
        let (re, ve) = predict_end(r, v, mu, &stage(), &ins, &plane, 1.0).expect("a previewed burn");
        let el = crate::orbit::Elements::from_state(mu, &re, &ve).expect("an orbit");
        // The law flown without the flight's energy cut-off: its apsides come
        // within tens of kilometres of the target's at the planned end.
        assert!((el.apoapsis_radius_m - ra).abs() < 0.01 * ra, "apoapsis {}", el.apoapsis_radius_m);
        assert!((el.periapsis_radius_m - rp).abs() < 5_000.0, "periapsis {}", el.periapsis_radius_m);
    }
}
