//! Seed 002's table 4.1 by shooting: a pure gravity turn at constant thrust
//! acceleration, with the initial tilt found by the core's root finder so
//! that the path turns horizontal exactly at local circular speed. The
//! circular-speed stop is this study's own event, added by a wrapper
//! [`System`] around the flight's [`Segment`].

use super::ExperimentError;
use crate::dynamics::{position, velocity, EventKind, Propulsion, Segment, State, IDEAL, STATE_LEN};
use crate::guidance::Steer;
use crate::integrate::{self, Direction, Method, Settings, Stats, System};
use crate::roots::{self, Bracket, RootError};
use crate::vector::Vec3;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// One gravity turn at constant thrust acceleration, solved so that the path
/// turns horizontal exactly when local circular speed is reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GravityTurnRun {
    /// Start overload W_s = w·R0²/K (S2-4.11).
    pub w_s: f64,
    /// Thrust acceleration w, m/s².
    pub acceleration_m_s2: f64,
    /// Natural log of the tilt from the vertical at the start speed, ln(rad):
    /// the one free parameter of the family of gravity turns from rest.
    pub ln_tilt: f64,
    /// Speed at which the integration starts (reached by a vertical rise), m/s.
    pub start_speed_m_s: f64,
    /// R/R0 − 1 where the path is horizontal at circular speed.
    pub radius_ratio_minus_1: f64,
    /// Ballistic efficiency η_b = (2K/R0 − K/R)/V_ch² (S2-4.8, 4.9 with Q_a = 0).
    pub eta_b: f64,
    /// Characteristic velocity V_ch = w·t, m/s.
    pub v_ch_m_s: f64,
    /// Duration of the turn, s.
    pub time_s: f64,
    /// Residual of the shooting: flight-path angle at circular speed, rad.
    pub flight_path_angle_rad: f64,
    /// Shooting iterations.
    pub iterations: u32,
    /// Work of the integrator over all shooting iterations.
    pub solver: Stats,
}

enum Shot {
    /// Circular speed reached at (flight-path angle, radius, V_ch, t).
    Circular(f64, f64, f64, f64),
    /// Fell back to the surface first: turned too early.
    Impact,
    /// Never turned horizontal in time: stayed too steep.
    TooSteep,
}

/// The flight's segment with one more event in front of its own: inertial
/// speed rising through local circular speed, |v|²·|r|/μ − 1 = 0. Event 0 is
/// that; event i + 1 is the segment's event i.
struct StopAtCircularSpeed<'s, 'a> {
    segment: &'s Segment<'a>,
}

impl System<STATE_LEN> for StopAtCircularSpeed<'_, '_> {
    #[inline]
    fn rhs(&self, t: f64, y: &State, dy: &mut State) {
        self.segment.rhs(t, y, dy);
    }
    fn event_count(&self) -> usize {
        1 + self.segment.event_count()
    }
    fn event(&self, index: usize, t: f64, y: &State) -> f64 {
        match index {
            0 => velocity(y).norm_squared() * position(y).norm() / self.segment.mu() - 1.0,
            i => self.segment.event(i - 1, t, y),
        }
    }
    fn event_direction(&self, index: usize) -> Direction {
        match index {
            0 => Direction::Rising,
            i => self.segment.event_direction(i - 1),
        }
    }
    fn event_is_kink(&self, index: usize) -> bool {
        index > 0 && self.segment.event_is_kink(index - 1)
    }
    fn next_kink_after(&self, t: f64) -> f64 {
        self.segment.next_kink_after(t)
    }
}

/// Fly a pure gravity turn at constant thrust acceleration `w_s`·K/R0² about
/// a point mass of parameter `mu` and radius `r0` (no atmosphere, no
/// rotation), from rest on the surface, and solve for the initial tilt that
/// makes the path horizontal exactly at local circular speed.
///
/// The vertical rise from rest to `start_speed` = 10⁻³ m/s is taken in closed
/// form (it lasts 10⁻⁴ s or less and climbs below a millimetre); from there the
/// simulator's equations of motion (dynamics::Segment, thrust along the
/// velocity) are integrated by Dormand–Prince at `rtol`, with absolute
/// tolerances small enough that the tiny initial horizontal velocity is
/// integrated to relative accuracy. The tilt is found by bisection and then
/// Illinois regula falsi ([`crate::roots::illinois`]) on its logarithm (the family of gravity turns from rest spans hundreds of decades
/// of initial tilt when W_s is near 1).
///
/// Units: m³/s², m → see [`GravityTurnRun`].
pub fn gravity_turn(mu: f64, r0: f64, w_s: f64, rtol: f64) -> Result<GravityTurnRun, ExperimentError> {
    check_inputs(mu, r0, w_s, rtol)?;
    let turn = Turn::new(mu, r0, w_s, rtol);
    let mut stats = Stats::default();
    // f(ln tilt) = flight-path angle when circular speed is reached: positive
    // when too steep, negative when the path turned over too early. (Asking
    // instead for the speed where the path turns horizontal is ill-posed: near
    // the solution a path that is a hair too steep never turns horizontal.)
    let value = |s: &Shot| match *s {
        Shot::Circular(gamma, ..) => gamma,
        Shot::Impact => -FRAC_PI_2,
        Shot::TooSteep => FRAC_PI_2,
    };
    let lo = -690.0; // tilt 1e-300 rad: stays vertical
    let hi = (1.5f64).ln(); // 86° from the vertical: turns over at once
    let f_lo = value(&turn.shoot(lo, &mut stats)?);
    let f_hi = value(&turn.shoot(hi, &mut stats)?);

    if !(f_lo > 0.0 && f_hi < 0.0) {
        return Err(ExperimentError::NoSolution { w_s });
    }
    // Bisection while either end is a clamped value (impact or too steep),
    // then Illinois regula falsi on the smooth angle, until the angle is
    // below 1e-13 rad or the bracket below 1e-15 relative.
    let mut best = None;
    let mut f = |ln_tilt: f64| -> Result<f64, ExperimentError> {
        let shot = turn.shoot(ln_tilt, &mut stats)?;
        if let Shot::Circular(gamma, rn, vch, t) = shot {
            best = Some((ln_tilt, gamma, rn, vch, t));
        }
        Ok(value(&shot))
    };
    let rules = roots::IllinoisSettings {
        x_tolerance: 0.0,
        x_relative_tolerance: 1e-15,
        f_tolerance: 1e-13,
        max_iterations: 200,
        secant_after_halving: false,
        secant_below: FRAC_PI_2,
        halve_after_bisection: true,
    };
    let iterations = match roots::illinois(&mut f, |f| f > 0.0, Bracket { a: lo, fa: f_lo, b: hi, fb: f_hi }, &rules) {
        Ok(root) => root.evaluations,
        Err(RootError::Function(e)) => return Err(e),
        Err(_) => return Err(ExperimentError::NoSolution { w_s }),
    };
    let Some((ln_tilt, gamma, rn, v_ch, t)) = best else {
        return Err(ExperimentError::NoSolution { w_s });
    };
    Ok(GravityTurnRun {
        w_s,
        acceleration_m_s2: turn.w,
        ln_tilt,
        start_speed_m_s: turn.v1,
        radius_ratio_minus_1: rn / r0 - 1.0,
        eta_b: (2.0 * mu / r0 - mu / rn) / (v_ch * v_ch),
        v_ch_m_s: v_ch,
        time_s: t,
        flight_path_angle_rad: gamma,
        iterations,
        solver: stats,
    })
}

/// The arguments of [`gravity_turn`], checked.
fn check_inputs(mu: f64, r0: f64, w_s: f64, rtol: f64) -> Result<(), ExperimentError> {
    if !(mu.is_finite() && mu > 0.0) {
        return Err(ExperimentError::OutOfRange { what: "mu", value: mu, reason: "must be positive" });
    }
    if !(r0.is_finite() && r0 > 0.0) {
        return Err(ExperimentError::OutOfRange { what: "r0", value: r0, reason: "must be positive" });
    }
    if !(w_s.is_finite() && w_s > 1.0 && w_s <= 1000.0) {
        return Err(ExperimentError::OutOfRange { what: "w_s", value: w_s, reason: "must be in (1, 1000]" });
    }
    if !(rtol.is_finite() && (1e-14..=1e-4).contains(&rtol)) {
        return Err(ExperimentError::OutOfRange { what: "rtol", value: rtol, reason: "must be in [1e-14, 1e-4]" });
    }
    Ok(())
}

/// The family of gravity turns of one start overload: the body, the thrust
/// acceleration and the closed-form vertical rise to the start speed.
struct Turn {
    mu: f64,
    r0: f64,
    w_s: f64,
    rtol: f64,
    /// Surface gravity, m/s².
    g0: f64,
    /// Thrust acceleration, m/s².
    w: f64,
    /// Start speed, m/s, reached at t1 (s) and height h1 (m).
    v1: f64,
    t1: f64,
    h1: f64,
}

impl Turn {
    fn new(mu: f64, r0: f64, w_s: f64, rtol: f64) -> Turn {
        let g0 = mu / (r0 * r0);
        let w = w_s * g0;
        let v1 = 1e-3;
        let t1 = v1 / (w - g0);
        let h1 = 0.5 * v1 * t1;
        Turn { mu, r0, w_s, rtol, g0, w, v1, t1, h1 }
    }

    /// Fly the turn that starts tilted by e^`ln_tilt` rad from the vertical.
    fn shoot(&self, ln_tilt: f64, stats: &mut Stats) -> Result<Shot, ExperimentError> {
        let Turn { mu, r0, w_s, rtol, g0, w, v1, t1, h1 } = *self;
        let tilt = ln_tilt.exp();
        // Constant mass and thrust: the thrust acceleration is exactly w.
        let thrust = Propulsion { thrust_vac_n: w, thrust_pressure_n: 0.0, mass_flow_kg_s: 0.0 };
        let mut seg = Segment::point_mass(mu, r0, thrust, 1.0, Steer::Prograde);
        seg.push_event(EventKind::AltitudeDown(0.0));
        let problem = StopAtCircularSpeed { segment: &seg };
        let mut y: State = [0.0; STATE_LEN];
        y[0] = r0 + h1;
        y[3] = v1 * tilt.cos();
        y[4] = v1 * tilt.sin();
        y[IDEAL] = w * t1;
        let vscale = (mu / r0).sqrt();
        let mut atol = [1e-300; STATE_LEN];
        atol[0] = rtol * r0;
        atol[3] = rtol * vscale;
        atol[IDEAL] = rtol * vscale;
        for a in atol.iter_mut().skip(7) {
            *a = (*a).max(rtol * vscale);
        }
        let settings = Settings {
            method: Method::DormandPrince45,
            rtol,
            atol,
            max_step_s: 1e4,
            initial_step_s: 0.0,
            max_steps: 2_000_000,
        };
        // Long enough for the slowest turn (W_s → 1 needs V_ch → ∞).
        let t_max = t1 + 200.0 * (r0 / g0).sqrt() / (w_s - 1.0).max(1e-3);
        let stop = integrate::solve(&problem, t1, &y, t_max, &settings, stats, &mut |_| {})?;
        Ok(match stop.event {
            Some(0) => {
                let r = Vec3::new(stop.y[0], stop.y[1], stop.y[2]);
                let v = Vec3::new(stop.y[3], stop.y[4], stop.y[5]);
                Shot::Circular(crate::dynamics::flight_path_angle(&r, &v), r.norm(), stop.y[IDEAL], stop.t)
            }
            Some(_) => Shot::Impact,
            None => Shot::TooSteep,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimate::gravity_turn::TABLE_4_1;

    #[test]
    fn bad_inputs_are_errors() {
        assert!(gravity_turn(-1.0, 1.0, 2.0, 1e-9).is_err());
        assert!(gravity_turn(3.986e14, 6.371e6, 1.0, 1e-9).is_err());
        assert!(gravity_turn(3.986e14, 6.371e6, f64::NAN, 1e-9).is_err());
        assert!(gravity_turn(3.986e14, 6.371e6, 2.0, 0.5).is_err());
    }

    #[test]
    fn one_row_of_table_4_1() {
        let row = TABLE_4_1.iter().find(|r| r.w_s == 2.0).unwrap();
        let run = gravity_turn(3.986e14, 6.371e6, 2.0, 1e-10).unwrap();
        assert!(run.flight_path_angle_rad.abs() < 1e-9);
        assert!((run.eta_b - row.eta_b).abs() / row.eta_b < 5e-3, "{run:?}");
        assert!((run.v_ch_m_s / 1000.0 - row.v_ch_km_s).abs() / row.v_ch_km_s < 5e-3, "{run:?}");
    }
}
