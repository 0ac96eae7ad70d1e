//! Guidance: where the thrust points and how hard it pushes.
//!
//! [`crate::mission::Guidance`] is what the user asks for; [`Steer`] is the
//! law in force during one integration segment (a gravity turn passes through
//! three of them, switched at located events). Every law sees the whole
//! [`Context`]: time, state, mass, thrust, mass flow and the atmosphere, so a
//! closed-loop law (linear-tangent steering, PEG/UPFG-like guidance) has what
//! it needs.
//!
//! | file | holds |
//! |---|---|
//! | `mod.rs` | [`Steer`], [`Context`], the local frame |
//! | `pitch.rs` | open-loop pitch programs: seed 000's exponential (S0-10), tables |
//! | `law.rs` | the [`Law`] trait every ascent program implements, and [`law::Keys`], how laws read their file keys |
//! | `program.rs` | the registry: [`Guidance`], one variant per law |
//! | `exponential.rs`, `gravity_turn.rs`, `pitch_table.rs` | one module per ascent program |
//! | `turn.rs` | the gravity turn's modes and the ascent's choice of law |
//! | `circularise.rs` | the circularisation law (null the radial velocity at circular speed) |
//! | `throttle.rs` | throttle limits (acceleration, dynamic pressure) |
//! | `upper.rs` | the [`UpperLaw`] trait of the vacuum phase's modes, and their registry [`Upper`] |
//! | `seed.rs`, `closed_loop.rs` | one module per vacuum-phase mode (the closed loop's settings, keys, rules) |
//! | `peg.rs` | closed-loop vacuum guidance to a target orbit (PEG-like, pitch and yaw): the closed loop's mathematics |
//!
//! **Frame:** body-centred inertial. **Units:** rad, s, m.

mod circularise;
mod closed_loop;
mod exponential;
mod gravity_turn;
pub mod law;
pub mod peg;
mod pitch;
mod pitch_table;
mod program;
mod seed;
mod throttle;
mod timed;
mod turn;
pub mod upper;

pub use circularise::{null_radial_pitch, MAX_PITCH_RAD as CIRCULARISATION_MAX_PITCH_RAD};
pub use closed_loop::{ClosedLoop, DEFAULT_CYCLE_FRACTION};
pub use exponential::Exponential;
pub use gravity_turn::GravityTurn;
pub use law::Law;
pub(crate) use pitch::{degrees_of, file_degrees};
pub use pitch::{exponential_pitch, interpolate, next_knot_after};
pub use pitch_table::{PitchTable, MAX_PITCH_TABLE_POINTS};
pub use program::{Guidance, KickTrigger, TableAxis};
pub use seed::Seed;
pub use throttle::Q_LIMITER_GAIN;
pub use throttle::{compose, throttle_beside, OwnThrottle, Piece, ThrottleCommand, ThrottleProfile};
pub use timed::Timed;
pub use turn::{ascent_steer, TurnMode};
pub use upper::{Upper, UpperLaw};

use crate::vector::Vec3;
use std::f64::consts::FRAC_PI_2;

/// Speed below which a velocity has no usable direction, m/s.
pub const MIN_SPEED_M_S: f64 = 1e-6;

/// The steering law of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer<'a> {
    /// Along the local vertical.
    Vertical,
    /// A fixed pitch above the local horizontal, in the launch plane, rad.
    FixedPitch(f64),
    /// Seed 000's α(t) = (π/2)·exp(−t/τ), τ in s (S0-10).
    Exponential(f64),
    /// A pitch table (abscissa, pitch rad).
    Table(TableAxis, &'a [(f64, f64)]),
    /// Along the velocity relative to the rotating atmosphere.
    SurfacePrograde,
    /// Along the inertial velocity.
    Prograde,
    /// Along the horizontal part of the inertial velocity (in the orbital
    /// plane, perpendicular to the radius): a burn centred on apoapsis that
    /// neither lifts nor drops it.
    Horizontal,
    /// Circularisation: in the orbital plane, pitched so that the radial
    /// velocity reaches zero when the speed reaches local circular speed
    /// (time-to-go from Tsiolkovsky with this vacuum exhaust velocity, m/s).
    /// Needs the thrust and mass of the [`Context`].
    NullRadial(f64),
    /// Closed-loop guidance: the current cycle's command ([`peg::Command`]).
    /// Needs the thrust and mass of the [`Context`].
    Peg(peg::Command),
}

/// Everything a steering law may look at, at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    /// Time since lift-off, s (pitch programs run on it).
    pub t_s: f64,
    /// Position (body-centred inertial), m.
    pub r: Vec3,
    /// |r|, m.
    pub rn: f64,
    /// Inertial velocity, m/s.
    pub v: Vec3,
    /// Velocity relative to the rotating atmosphere, m/s.
    pub v_rel: Vec3,
    /// Altitude above the sphere, m.
    pub altitude_m: f64,
    /// Gravitational parameter of the body, m³/s².
    pub mu: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Thrust at the current throttle, N.
    pub thrust_n: f64,
    /// Mass flow at the current throttle, kg/s.
    pub mass_flow_kg_s: f64,
    /// Atmospheric density, kg/m³.
    pub density_kg_m3: f64,
    /// Normal of the launch plane (the plane open-loop pitch programs steer in).
    pub plane_normal: Vec3,
}

/// The local frame at a position: unit up, and the unit horizontal direction
/// in the launch plane of normal `plane_normal`.
#[inline]
pub fn local_frame(r: &Vec3, plane_normal: &Vec3) -> (Vec3, Vec3) {
    let up = r / r.norm();
    let h = plane_normal.cross(&up);
    let hn = h.norm();
    let horizontal = if hn > 1e-12 { h / hn } else { any_perpendicular(&up) };
    (up, horizontal)
}

fn any_perpendicular(u: &Vec3) -> Vec3 {
    let a = if u.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let p = u.cross(&a);
    p / p.norm()
}

/// The direction `d` turned by `yaw` rad about the local vertical at `r`
/// (1/|r| = `inv_rn`), clockwise seen from above: its horizontal part
/// turned, its vertical part kept.
#[inline]
pub fn yawed(d: Vec3, r: &Vec3, inv_rn: f64, yaw: f64) -> Vec3 {
    if yaw == 0.0 {
        return d;
    }
    let up = r * inv_rn;
    let (s, c) = yaw.sin_cos();
    // Rodrigues' rotation about −up by +yaw (about up by −yaw).
    d * c - up.cross(&d) * s + up * (up.dot(&d) * (1.0 - c))
}

/// Unit vector along `w`, or straight up when `w` is too short to have a direction.
#[inline]
fn follow(w: &Vec3, r: &Vec3) -> Vec3 {
    let n = w.norm();
    if n > MIN_SPEED_M_S {
        w / n
    } else {
        r / r.norm()
    }
}

/// Unit horizontal direction of the inertial velocity (in the orbital plane),
/// or the launch plane's horizontal when the velocity is vertical.
#[inline]
fn horizontal(r: &Vec3, v: &Vec3, plane_normal: &Vec3) -> Vec3 {
    let up = r / r.norm();
    let h = v - up * v.dot(&up);
    let n = h.norm();
    if n > MIN_SPEED_M_S {
        h / n
    } else {
        local_frame(r, plane_normal).1
    }
}

impl Steer<'_> {
    /// Pitch commanded by a pitch law at time `t` and altitude `h`, rad;
    /// `None` for velocity-following laws.
    pub fn pitch(&self, t: f64, altitude_m: f64) -> Option<f64> {
        match *self {
            Steer::Vertical => Some(FRAC_PI_2),
            Steer::FixedPitch(p) => Some(p),
            Steer::Exponential(tau) => Some(exponential_pitch(tau, t)),
            Steer::Table(TableAxis::Time, pts) => Some(interpolate(pts, t)),
            Steer::Table(TableAxis::Altitude, pts) => Some(interpolate(pts, altitude_m)),
            Steer::SurfacePrograde | Steer::Prograde | Steer::Horizontal | Steer::NullRadial(_) | Steer::Peg(_) => None,
        }
    }

    /// Unit thrust direction in the context `c`.
    #[inline]
    pub fn steer(&self, c: &Context) -> Vec3 {
        match self {
            Steer::SurfacePrograde => follow(&c.v_rel, &c.r),
            Steer::Prograde => follow(&c.v, &c.r),
            Steer::Horizontal => horizontal(&c.r, &c.v, &c.plane_normal),
            Steer::NullRadial(ve) => circularise::null_radial_direction(c, *ve),
            Steer::Peg(cmd) => peg::direction(cmd, c),
            _ => {
                let pitch = self.pitch(c.t_s, c.altitude_m).unwrap_or(FRAC_PI_2);
                let (up, horizontal) = local_frame(&c.r, &c.plane_normal);
                let (s, c) = pitch.sin_cos();
                up * s + horizontal * c
            }
        }
    }

    /// Unit thrust direction from the kinematic state alone (no thrust or
    /// mass known: [`Steer::NullRadial`] falls back to [`Steer::Horizontal`]).
    /// Kept for callers of the first API; new code builds a [`Context`] and
    /// calls [`Steer::steer`].
    #[inline]
    pub fn direction(&self, t: f64, r: &Vec3, v: &Vec3, v_rel: &Vec3, altitude_m: f64, plane_normal: &Vec3) -> Vec3 {
        match self {
            Steer::NullRadial(_) | Steer::Peg(_) => horizontal(r, v, plane_normal),
            _ => self.steer(&Context {
                t_s: t,
                r: *r,
                rn: r.norm(),
                v: *v,
                v_rel: *v_rel,
                altitude_m,
                mu: 0.0,
                mass_kg: 0.0,
                thrust_n: 0.0,
                mass_flow_kg_s: 0.0,
                density_kg_m3: 0.0,
                plane_normal: *plane_normal,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn exponential_program_matches_the_seed() {
        let s = Steer::Exponential(170.0);
        assert_relative_eq!(s.pitch(0.0, 0.0).unwrap(), FRAC_PI_2);
        assert_relative_eq!(s.pitch(170.0, 0.0).unwrap(), FRAC_PI_2 / std::f64::consts::E, max_relative = 1e-15);
    }

    #[test]
    fn pitch_direction_lies_in_the_launch_plane() {
        let r = Vec3::new(6.0e5, 0.0, 0.0);
        let n = Vec3::z(); // launch plane = equator, heading +y (east)
        let d = Steer::FixedPitch(0.3).direction(0.0, &r, &Vec3::zeros(), &Vec3::zeros(), 0.0, &n);
        assert_relative_eq!(d.norm(), 1.0, max_relative = 1e-15);
        assert_relative_eq!(d.x, 0.3f64.sin(), max_relative = 1e-15);
        assert_relative_eq!(d.y, 0.3f64.cos(), max_relative = 1e-15);
        assert_eq!(d.z, 0.0);
        // Following a zero velocity falls back to the vertical.
        let d = Steer::Prograde.direction(0.0, &r, &Vec3::zeros(), &Vec3::zeros(), 0.0, &n);
        assert_eq!(d, Vec3::x());
    }

    #[test]
    fn null_radial_without_thrust_is_horizontal() {
        let r = Vec3::new(6.0e5, 0.0, 0.0);
        let v = Vec3::new(100.0, 2000.0, 0.0);
        let d = Steer::NullRadial(3000.0).direction(0.0, &r, &v, &v, 0.0, &Vec3::z());
        assert!((d - Vec3::y()).norm() < 1e-15, "{d}");
    }
}
