//! The circularisation law: in the orbital plane, pitched so that the radial
//! velocity reaches zero as the speed reaches local circular speed.

use super::{horizontal, Context, MIN_SPEED_M_S};
use crate::vector::Vec3;

/// Largest pitch (up or down) the circularisation law commands, rad (30°).
pub const MAX_PITCH_RAD: f64 = std::f64::consts::FRAC_PI_6;

/// Pitch (rad) that brings the radial velocity to zero as the horizontal
/// speed reaches circular speed, for a burn in the orbital plane.
///
/// Time-to-go t_go = (m/ṁ)·(1 − exp(−Δv_go/v_e)) with Δv_go the remaining
/// velocity to a circular orbit here; the wanted radial acceleration is
/// −v_r/t_go, to which gravity less the centrifugal term is added, and the
/// sine of the pitch is that over the thrust acceleration. t_go is replaced
/// by sqrt(t_go² + (5 s)²), so the law stays calm at the end of the burn and
/// the right-hand side stays smooth.
///
/// The pitch is held within ±[`MAX_PITCH_RAD`]: a stage too weak to hold the
/// radial velocity (thrust acceleration near or below g − v_h²/r: issue 9's
/// T/W ≈ 0.1 kick stage) would otherwise point almost straight up, gain no
/// horizontal speed, and stop on the eccentricity minimum seconds later with
/// its propellant unburnt. Held at 30°, most of its thrust goes into the
/// horizontal speed that lowers g − v_h²/r; the burn sags a little and
/// reaches orbit where propellant allows.
/// Units: m³/s², m, m/s, m/s², 1/s (ṁ/m), m/s → rad.
pub fn null_radial_pitch(mu: f64, rn: f64, vr: f64, vh: f64, accel: f64, flow_rate: f64, ve: f64) -> f64 {
    null_radial_sine(mu, rn, vr, vh, accel, flow_rate, ve).asin()
}

/// The sine of [`null_radial_pitch`]: what the thrust direction needs (its
/// cosine is √(1 − s²) as the pitch lies within ±30°), without the `asin`
/// and `sin_cos` of going through the angle.
#[inline]
fn null_radial_sine(mu: f64, rn: f64, vr: f64, vh: f64, accel: f64, flow_rate: f64, ve: f64) -> f64 {
    // One division by r for the circular speed and gravity less the
    // centrifugal term (μ/r² − v_h²/r), to keep the chain of divisions and
    // roots short: this runs in every right-hand side of the burn.
    let inv_rn = 1.0 / rn;
    let mu_over_r = mu * inv_rn;
    let v_circ = mu_over_r.sqrt();
    let dv_go = ((v_circ - vh).powi(2) + vr * vr).sqrt();
    // Divisions by what is known early (the exhaust velocity, the flow rate,
    // the acceleration) as multiplications by their reciprocals, which are
    // worked out beside the chain instead of on it.
    let t_go = if flow_rate > 0.0 { (1.0 - (-dv_go * (1.0 / ve)).exp()) * (1.0 / flow_rate) } else { f64::INFINITY };
    // Held at 5 s or more, smoothly (a kink would cost the integrator accuracy).
    let t_go = (t_go * t_go + 25.0).sqrt();
    let need = (mu_over_r - vh * vh) * inv_rn - vr / t_go;
    if accel > 0.0 {
        // sin 30° = 1/2 exactly.
        let s_max = 0.5;
        (need * (1.0 / accel)).clamp(-s_max, s_max)
    } else {
        0.0
    }
}

/// The thrust direction of the null-radial law in context `c`, with vacuum
/// exhaust velocity `ve` (m/s) for the time-to-go.
#[inline]
pub(super) fn null_radial_direction(c: &Context, ve: f64) -> Vec3 {
    let up = c.r * (1.0 / c.rn);
    let vr = c.v.dot(&up);
    let h = c.v - up * vr;
    let vh = h.norm();
    // The horizontal velocity's direction (as `horizontal` finds it, without
    // finding the vertical and the speed again).
    let hdir = if vh > MIN_SPEED_M_S { h * (1.0 / vh) } else { horizontal(&c.r, &c.v, &c.plane_normal) };
    let inv_m = 1.0 / c.mass_kg;
    let accel = c.thrust_n * inv_m;
    let flow = c.mass_flow_kg_s * inv_m;
    let s = null_radial_sine(c.mu, c.rn, vr, vh, accel, flow, ve);
    let co = (1.0 - s * s).sqrt();
    up * s + hdir * co
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_and_cosine_agree_with_the_angle() {
        // Across the clamp and inside it: the direction built from the sine
        // is the one built from the pitch angle, to rounding.
        for &(vr, vh, accel) in &[(50.0, 2000.0, 8.0), (-30.0, 2200.0, 3.0), (400.0, 1500.0, 1.0), (0.0, 2295.0, 20.0)]
        {
            let (mu, rn, flow, ve) = (3.5316e12, 680_000.0, 0.01, 3000.0);
            let s = null_radial_sine(mu, rn, vr, vh, accel, flow, ve);
            let pitch = null_radial_pitch(mu, rn, vr, vh, accel, flow, ve);
            assert!(pitch.abs() <= MAX_PITCH_RAD + 1e-15);
            let (ps, pc) = pitch.sin_cos();
            assert!((ps - s).abs() < 1e-15, "{ps} {s}");
            assert!((pc - (1.0 - s * s).sqrt()).abs() < 1e-15);
        }
    }
}
