//! The environment of a flight: what the air is and how it moves, queried at
//! a position and a time.
//!
//! The equations of motion ([`crate::dynamics`]) ask an [`Environment`] for
//! the air at (r, t) — density, pressure, temperature, speed of sound — and
//! for the air's velocity there; they know nothing of altitude profiles or of
//! the body's rotation. Every atmosphere model ([`Atmosphere`]: vacuum,
//! exponential, U.S. 1976, KSP's Kerbin) is an environment of still air;
//! [`CoRotating`] is the environment the flight uses today: one of those
//! atmospheres carried round with the body, v_air = ω×r (S0-6), and a wind
//! profile relative to the ground on top of it ([`crate::wind`]: calm by
//! default).
//!
//! A new model is a new type implementing [`Environment`]; the integrator
//! and the right-hand side do not change.
//!
//! **Units:** positions in m (body-centred inertial frame), times in s,
//! densities in kg/m³, pressures in Pa, temperatures in K, speeds in m/s.

use crate::atmosphere::{Air, Atmosphere};
use crate::vector::Vec3;
use crate::wind::WindTable;

/// The air around a flight, as the equations of motion see it.
///
/// Queried on the hot path (every right-hand-side evaluation): the
/// implementations are small, `Copy`-able values dispatched statically.
///
/// ```
/// use ascent_core::Body;
/// use ascent_core::{CoRotating, Environment};
/// use ascent_core::Vec3;
/// let earth = Body::earth();
/// let env = CoRotating::of(&earth);
/// let pad = Vec3::new(earth.radius_m, 0.0, 0.0); // on the equator
/// assert!((env.air(&pad, 0.0, 0.0).density_kg_m3 - 1.225).abs() < 1e-3);
/// // The air turns with the Earth: about 465 m/s eastward at the equator.
/// let wind = env.air_velocity(&pad, 0.0);
/// assert!((wind.y - earth.rotation_rate_rad_s * earth.radius_m).abs() < 1e-9 && wind.x == 0.0);
/// assert!((wind.y - 465.1).abs() < 0.5);
/// ```
pub trait Environment {
    /// The state of the air at position `r` and time `t`; `altitude_m` is
    /// |r| − R, worked out once by the caller.
    fn air(&self, r: &Vec3, altitude_m: f64, t: f64) -> Air;

    /// The rate of change dρ/dt of the density seen by a vehicle at `r`
    /// whose altitude changes at `altitude_rate_m_s`, where the density is
    /// `density` (from [`Environment::air`] at the same point), kg/(m³·s).
    fn density_rate(&self, r: &Vec3, altitude_m: f64, t: f64, density: f64, altitude_rate_m_s: f64) -> f64;

    /// The air's velocity at `r` and time `t`, inertial frame, m/s.
    fn air_velocity(&self, r: &Vec3, t: f64) -> Vec3;

    /// The rate of change of the air's velocity seen by a vehicle at `r`
    /// moving at `v` (inertial), m/s²: the air-relative acceleration is the
    /// vehicle's acceleration minus this.
    fn air_velocity_rate(&self, r: &Vec3, v: &Vec3, t: f64) -> Vec3;

    /// The altitude where the air ends with a jump (the model's top), m, if
    /// there is one: the flight treats it as an event and a kink.
    fn top(&self) -> Option<f64>;

    /// Whether the air's velocity has a kink at `altitude_m` (a wind
    /// profile's point): the flight steps onto it as onto the top. None by
    /// default.
    fn is_kink_altitude(&self, _altitude_m: f64) -> bool {
        false
    }

    /// The model for a segment that lives below the top and ends where the
    /// vehicle rises through it: the same air below the top, carried on
    /// smoothly past it (see [`Atmosphere::continued_past_top`]), so the
    /// trial steps that reach across do not see the jump.
    fn continued_past_top(&self) -> Self
    where
        Self: Sized;

    /// The model for a segment that lives above the top: no air.
    fn above_top(&self) -> Self
    where
        Self: Sized;
}

/// Still air: an atmosphere at rest in the inertial frame (a body that does
/// not turn).
impl Environment for Atmosphere {
    #[inline]
    fn air(&self, _r: &Vec3, altitude_m: f64, _t: f64) -> Air {
        Atmosphere::air(self, altitude_m)
    }

    #[inline]
    fn density_rate(&self, _r: &Vec3, altitude_m: f64, _t: f64, density: f64, altitude_rate_m_s: f64) -> f64 {
        match *self {
            // The exponential's dρ/dh = −ρ/H, from the density at hand.
            Atmosphere::Exponential { scale_height_m, .. } => -density / scale_height_m * altitude_rate_m_s,
            Atmosphere::Vacuum => 0.0,
            _ => self.density_gradient(altitude_m) * altitude_rate_m_s,
        }
    }

    #[inline]
    fn air_velocity(&self, _r: &Vec3, _t: f64) -> Vec3 {
        Vec3::zeros()
    }

    #[inline]
    fn air_velocity_rate(&self, _r: &Vec3, _v: &Vec3, _t: f64) -> Vec3 {
        Vec3::zeros()
    }

    #[inline]
    fn top(&self) -> Option<f64> {
        Atmosphere::top(self)
    }

    fn continued_past_top(&self) -> Self {
        Atmosphere::continued_past_top(self)
    }

    fn above_top(&self) -> Self {
        Atmosphere::Vacuum
    }
}

/// An atmosphere turning with its body about +z at `rotation_rate_rad_s`,
/// and a wind relative to the turning ground: the air's velocity is
/// ω×r (S0-6) plus the wind's east and north components at the vehicle's
/// altitude along the local east and north (docs/equations.md, "Wind").
/// The flight's environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoRotating<'a> {
    /// The atmosphere's profile.
    pub atmosphere: Atmosphere,
    /// Rotation rate of the air about +z, rad/s (the body's).
    pub rotation_rate_rad_s: f64,
    /// The wind relative to the ground ([`WindTable::CALM`]: none).
    pub wind: WindTable<'a>,
}

impl CoRotating<'static> {
    /// No air, no rotation.
    pub const VACUUM: CoRotating<'static> =
        CoRotating { atmosphere: Atmosphere::Vacuum, rotation_rate_rad_s: 0.0, wind: WindTable::CALM };

    /// The atmosphere of `body`, turning with it, no wind.
    pub fn of(body: &crate::body::Body) -> CoRotating<'static> {
        CoRotating { atmosphere: body.atmosphere, rotation_rate_rad_s: body.rotation_rate_rad_s, wind: WindTable::CALM }
    }
}

impl CoRotating<'_> {
    /// The same air with the wind `wind` blowing in it.
    pub fn with_wind(self, wind: WindTable<'_>) -> CoRotating<'_> {
        CoRotating { atmosphere: self.atmosphere, rotation_rate_rad_s: self.rotation_rate_rad_s, wind }
    }
}

impl Environment for CoRotating<'_> {
    #[inline]
    fn air(&self, r: &Vec3, altitude_m: f64, t: f64) -> Air {
        Environment::air(&self.atmosphere, r, altitude_m, t)
    }

    #[inline]
    fn density_rate(&self, r: &Vec3, altitude_m: f64, t: f64, density: f64, altitude_rate_m_s: f64) -> f64 {
        self.atmosphere.density_rate(r, altitude_m, t, density, altitude_rate_m_s)
    }

    /// ω×r, and the wind (none when calm: the same numbers as without one).
    #[inline]
    fn air_velocity(&self, r: &Vec3, _t: f64) -> Vec3 {
        let turning = Vec3::new(-self.rotation_rate_rad_s * r.y, self.rotation_rate_rad_s * r.x, 0.0);
        if self.wind.is_calm() {
            turning
        } else {
            turning + self.wind.velocity(r)
        }
    }

    /// d(ω×r)/dt = ω×v, and the wind's rate along the path.
    #[inline]
    fn air_velocity_rate(&self, r: &Vec3, v: &Vec3, _t: f64) -> Vec3 {
        let turning = Vec3::new(0.0, 0.0, self.rotation_rate_rad_s).cross(v);
        if self.wind.is_calm() {
            turning
        } else {
            turning + self.wind.rate(r, v)
        }
    }

    #[inline]
    fn top(&self) -> Option<f64> {
        self.atmosphere.top()
    }

    fn is_kink_altitude(&self, altitude_m: f64) -> bool {
        self.wind.is_knot(altitude_m)
    }

    fn continued_past_top(&self) -> Self {
        CoRotating { atmosphere: self.atmosphere.continued_past_top(), ..*self }
    }

    fn above_top(&self) -> Self {
        CoRotating { atmosphere: Atmosphere::Vacuum, ..*self }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Body;

    #[test]
    fn co_rotating_air_moves_with_the_surface_and_keeps_the_profile() {
        let body = Body::earth();
        let env = CoRotating::of(&body);
        let r = Vec3::new(body.radius_m + 1000.0, 0.0, 0.0);
        assert_eq!(env.air(&r, 1000.0, 0.0), body.atmosphere.air(1000.0));
        let v_air = env.air_velocity(&r, 0.0);
        assert_eq!(v_air, Vec3::new(0.0, body.rotation_rate_rad_s * r.x, 0.0));
        // Still air: the same profile, no motion.
        assert_eq!(Environment::air_velocity(&body.atmosphere, &r, 0.0), Vec3::zeros());
        // ω×v for a vehicle moving east at 100 m/s on the x axis: −ω·100 along x.
        let dv = env.air_velocity_rate(&r, &Vec3::new(0.0, 100.0, 0.0), 0.0);
        assert_eq!(dv, Vec3::new(-body.rotation_rate_rad_s * 100.0, 0.0, 0.0));
        // Either side of the top: the profile carried on, or no air; the rotation kept.
        let top = env.top().unwrap();
        let past = Environment::continued_past_top(&env);
        assert!(past.air(&r, top + 1000.0, 0.0).density_kg_m3 > 0.0);
        assert_eq!(env.air(&r, top + 1000.0, 0.0).density_kg_m3, 0.0);
        let above = env.above_top();
        assert_eq!(above.air(&r, 1000.0, 0.0), crate::atmosphere::Air::default());
        assert_eq!(above.air_velocity(&r, 0.0), v_air);
    }

    #[test]
    fn density_rate_follows_each_models_slope() {
        let r = Vec3::zeros();
        for atm in [Body::kerbin_seed().atmosphere, Atmosphere::US1976, Atmosphere::KERBIN_KSP] {
            let h = 5000.0;
            let rho = atm.density(h);
            let rate = atm.density_rate(&r, h, 0.0, rho, 10.0);
            let slope = (atm.density(h + 0.5) - atm.density(h - 0.5)) / 1.0;
            assert!((rate - 10.0 * slope).abs() <= 1e-6 * rate.abs(), "{atm:?}: {rate} vs {}", 10.0 * slope);
        }
        assert_eq!(Atmosphere::Vacuum.density_rate(&r, 0.0, 0.0, 0.0, 10.0), 0.0);
    }
}
