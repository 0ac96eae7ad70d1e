//! Orbital elements from a state vector (elliptic, parabolic and hyperbolic
//! motion), apsides from energy and angular momentum, the perifocal state at
//! a true anomaly, and the time to the next apoapsis.
//!
//! **Frame:** body-centred inertial. **Units:** m, m/s, m³/s², rad, s.

use super::conic::{period_unchecked, radius_on_conic};
use super::OrbitError;
use crate::vector::Vec3;
use serde::Serialize;
use std::f64::consts::PI;

/// The kind of conic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConicKind {
    /// e < 1 (specific energy < 0).
    Elliptic,
    /// e = 1 within rounding (specific energy ≈ 0).
    Parabolic,
    /// e > 1 (specific energy > 0).
    Hyperbolic,
}

/// Orbital elements and derived quantities of a state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Elements {
    /// Conic kind.
    pub kind: ConicKind,
    /// Specific orbital energy v²/2 − μ/r, J/kg.
    pub specific_energy_j_kg: f64,
    /// Magnitude of the specific angular momentum |r × v|, m²/s.
    pub angular_momentum_m2_s: f64,
    /// Semi-major axis, m: positive for ellipses, negative for hyperbolas, infinite for parabolas.
    pub semi_major_axis_m: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Semi-latus rectum (focal parameter) p = h²/μ, m.
    pub semi_latus_rectum_m: f64,
    /// Inclination to the body's equator, rad.
    pub inclination_rad: f64,
    /// Right ascension (longitude) of the ascending node, rad in [0, 2π);
    /// 0 for an equatorial orbit.
    pub raan_rad: f64,
    /// Argument of periapsis, rad in [0, 2π), from the ascending node (for an
    /// equatorial orbit: from +x, i.e. the longitude of periapsis); 0 for a
    /// circular orbit.
    pub argument_of_periapsis_rad: f64,
    /// Periapsis radius, m.
    pub periapsis_radius_m: f64,
    /// Apoapsis radius, m (infinite for open orbits).
    pub apoapsis_radius_m: f64,
    /// True anomaly, rad in (−π, π]; 0 for a circular orbit (measured from the current radius).
    pub true_anomaly_rad: f64,
    /// Period, s (infinite for open orbits).
    pub period_s: f64,
}

/// Relative tolerance on |ε|·r/μ (specific energy against the local
/// potential) under which an orbit is called parabolic.
pub const PARABOLIC_TOLERANCE: f64 = 1e-12;

/// Apoapsis and periapsis radii from specific energy, angular momentum and μ.
///
/// Well conditioned everywhere: r_p = h²/(μ(1+e)) and, for bound orbits,
/// r_a = a·(1+e) (no division by 1 − e, which loses all accuracy on the
/// nearly radial paths of early ascent). Units: J/kg, m²/s, m³/s² → m.
///
/// ```
/// // An 80 km circular orbit of the seed's Kerbin: both apsides at r.
/// let (mu, r): (f64, f64) = (3.5316e12, 600e3 + 80e3);
/// let v = (mu / r).sqrt();
/// let (a, b) = ascent_core::apsides(0.5 * v * v - mu / r, r * v, mu);
/// // (e from the energy is good to about √ε: well under 0.1 m here)
/// assert!((a - r).abs() < 0.1 && (b - r).abs() < 0.1);
/// ```
#[inline]
pub fn apsides(energy: f64, h: f64, mu: f64) -> (f64, f64) {
    let e = eccentricity_from_energy(energy, h, mu);
    let rp = h * h / (mu * (1.0 + e));
    let ra = if energy < 0.0 { -mu / (2.0 * energy) * (1.0 + e) } else { f64::INFINITY };
    (rp, ra)
}

/// Eccentricity e = √(1 + 2εh²/μ²) from specific energy ε and angular
/// momentum h (clamped at 0 against rounding on circular orbits).
#[inline]
fn eccentricity_from_energy(energy: f64, h: f64, mu: f64) -> f64 {
    (1.0 + 2.0 * energy * h * h / (mu * mu)).max(0.0).sqrt()
}

impl Elements {
    /// Elements of position `r` and velocity `v` about a body of parameter `mu`.
    ///
    /// ```
    /// use ascent_core::{Elements, Vec3};
    /// let mu = 3.986_004_418e14;
    /// let r = Vec3::new(7.0e6, 0.0, 0.0);
    /// let v = Vec3::new(0.0, (mu / 7.0e6_f64).sqrt(), 0.0); // the circular speed
    /// let el = Elements::from_state(mu, &r, &v)?;
    /// assert!(el.eccentricity < 1e-12);
    /// assert!((el.semi_major_axis_m - 7.0e6).abs() < 1e-3);
    /// assert!((el.period_s - 2.0 * std::f64::consts::PI * (7.0e6_f64.powi(3) / mu).sqrt()).abs() < 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_state(mu: f64, r: &Vec3, v: &Vec3) -> Result<Elements, OrbitError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(OrbitError::BadMu { mu });
        }
        let rn = r.norm();
        if !(rn.is_finite() && rn > 0.0) {
            return Err(OrbitError::BadPosition { r_m: rn });
        }
        let vn = v.norm();
        if !vn.is_finite() {
            return Err(OrbitError::BadVelocity { v_m_s: vn });
        }
        let hv = r.cross(v);
        let h = hv.norm();
        let energy = 0.5 * vn * vn - mu / rn;
        let e_vec = v.cross(&hv) / mu - r / rn;
        // The eccentricity vector is accurate in direction; its magnitude is
        // taken from the energy form, consistent with `apsides`.
        let e = eccentricity_from_energy(energy, h, mu);
        // The kind follows the energy: a radial path has e = 1 whatever its
        // energy (a degenerate conic) and is bound when ε < 0.
        let kind = if energy.abs() * rn / mu <= PARABOLIC_TOLERANCE {
            ConicKind::Parabolic
        } else if energy < 0.0 {
            ConicKind::Elliptic
        } else {
            ConicKind::Hyperbolic
        };
        let a = if kind == ConicKind::Parabolic { f64::INFINITY } else { -mu / (2.0 * energy) };
        let p = h * h / mu;
        let (rp, ra) = apsides(energy, h, mu);
        let inclination = if h > 0.0 { (hv.z / h).clamp(-1.0, 1.0).acos() } else { 0.0 };
        let en = e_vec.norm();
        let true_anomaly = if en > 1e-14 {
            let cos_nu = (e_vec.dot(r) / (en * rn)).clamp(-1.0, 1.0);
            let nu = cos_nu.acos();
            if r.dot(v) < 0.0 {
                -nu
            } else {
                nu
            }
        } else {
            0.0
        };
        let node = Vec3::z().cross(&hv);
        let nn = node.norm();
        let wrap = |a: f64| if a < 0.0 { a + 2.0 * PI } else { a };
        let equatorial = nn <= 1e-12 * h.max(f64::MIN_POSITIVE);
        let raan = if equatorial { 0.0 } else { wrap(node.y.atan2(node.x)) };
        let argp = if en <= 1e-14 {
            0.0
        } else if equatorial {
            let lon = e_vec.y.atan2(e_vec.x);
            wrap(if hv.z < 0.0 { -lon } else { lon })
        } else {
            let c = (node.dot(&e_vec) / (nn * en)).clamp(-1.0, 1.0);
            let w = c.acos();
            if e_vec.z < 0.0 {
                2.0 * PI - w
            } else {
                w
            }
        };
        let period = if kind == ConicKind::Elliptic { period_unchecked(mu, a) } else { f64::INFINITY };
        Ok(Elements {
            kind,
            specific_energy_j_kg: energy,
            angular_momentum_m2_s: h,
            semi_major_axis_m: a,
            eccentricity: e,
            semi_latus_rectum_m: p,
            inclination_rad: inclination,
            raan_rad: raan,
            argument_of_periapsis_rad: argp,
            periapsis_radius_m: rp,
            apoapsis_radius_m: ra,
            true_anomaly_rad: true_anomaly,
            period_s: period,
        })
    }

    /// Radius at true anomaly ν on this conic, r = p/(1 + e·cos ν), m.
    pub fn radius_at(&self, true_anomaly_rad: f64) -> f64 {
        radius_on_conic(self.semi_latus_rectum_m, self.eccentricity, true_anomaly_rad.cos())
    }
}

/// Position and velocity in the orbital plane (x toward periapsis) at true
/// anomaly ν of the conic with semi-latus rectum `p` and eccentricity `e`.
/// Units: m, m³/s², rad → m, m/s.
pub fn perifocal_state(mu: f64, p: f64, e: f64, nu: f64) -> (Vec3, Vec3) {
    let (s, c) = nu.sin_cos();
    let r = radius_on_conic(p, e, c);
    let k = (mu / p).sqrt();
    (Vec3::new(r * c, r * s, 0.0), Vec3::new(-k * s, k * (e + c), 0.0))
}

/// Time from the state (`r`, `v`) with elements `el` to the next apoapsis on
/// its Keplerian ellipse, s: (π − M)/n with the mean anomaly M from the
/// eccentric anomaly of the state, wrapped into [0, 2π). 0 for a hyperbola or
/// no orbit (a ≤ 0 or NaN) and for a circle (e < 1e-12), where every point is
/// an apoapsis; +∞ for a parabola (a = +∞, mean motion 0).
/// Units: m³/s², m, m/s → s.
///
/// M is E − e·sin E in its plain form (not [`super::mean_anomaly_elliptic`]'s
/// cancellation-free one) so that it returns, bit for bit, what the flight
/// sequencer's own copy returned.
pub fn time_to_apoapsis(mu: f64, r: &Vec3, v: &Vec3, el: &Elements) -> f64 {
    let a = el.semi_major_axis_m;
    let e = el.eccentricity;
    if a.is_nan() || a <= 0.0 || e < 1e-12 {
        return 0.0;
    }
    let rn = r.norm();
    let cos_e = ((1.0 - rn / a) / e).clamp(-1.0, 1.0);
    let sin_e = r.dot(v) / (e * (mu * a).sqrt());
    let ecc_anomaly = sin_e.atan2(cos_e);
    let mean = ecc_anomaly - e * ecc_anomaly.sin();
    let n = (mu / (a * a * a)).sqrt();
    let dm = PI - mean;
    let dm = if dm < 0.0 { dm + 2.0 * PI } else { dm };
    dm / n
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MU: f64 = 3.986004418e14;

    #[test]
    fn circular_orbit() {
        let r = 7.0e6;
        let v = (MU / r).sqrt();
        let el = Elements::from_state(MU, &Vec3::new(r, 0.0, 0.0), &Vec3::new(0.0, v, 0.0)).unwrap();
        assert_eq!(el.kind, ConicKind::Elliptic);
        assert!(el.eccentricity < 1e-7);
        assert_relative_eq!(el.semi_major_axis_m, r, max_relative = 1e-14);
        assert_relative_eq!(el.periapsis_radius_m, r, max_relative = 1e-12);
        assert_relative_eq!(el.apoapsis_radius_m, r, max_relative = 1e-12);
        assert_relative_eq!(el.period_s, 2.0 * PI * (r * r * r / MU).sqrt(), max_relative = 1e-14);
        assert_eq!(el.inclination_rad, 0.0);
    }

    #[test]
    fn round_trip_through_perifocal_state() {
        for &(p, e) in &[(7.0e6, 0.0), (7.0e6, 0.3), (8.0e6, 0.95), (7.0e6, 1.0), (9.0e6, 1.7), (9.0e6, 12.0)] {
            for &nu in &[0.0, 0.4, 1.5, -2.0, 2.5] {
                if e >= 1.0 && (1.0 + e * f64::cos(nu)) <= 0.05 {
                    continue; // beyond the asymptote
                }
                let (r, v) = perifocal_state(MU, p, e, nu);
                let el = Elements::from_state(MU, &r, &v).unwrap();
                assert_relative_eq!(el.semi_latus_rectum_m, p, max_relative = 1e-12);
                assert_relative_eq!(el.eccentricity, e, epsilon = 1e-12);
                assert_relative_eq!(el.periapsis_radius_m, p / (1.0 + e), max_relative = 1e-12);
                if e < 1.0 {
                    assert_relative_eq!(el.apoapsis_radius_m, p / (1.0 - e), max_relative = 1e-10);
                    assert_relative_eq!(el.semi_major_axis_m, p / (1.0 - e * e), max_relative = 1e-10);
                } else {
                    assert!(el.apoapsis_radius_m.is_infinite());
                }
                if e > 1e-9 {
                    assert_relative_eq!(el.true_anomaly_rad, nu, epsilon = 1e-9);
                }
                assert_relative_eq!(el.radius_at(nu), r.norm(), max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn kinds_and_radial_paths() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let vesc = (2.0 * MU / 7.0e6).sqrt();
        let el = Elements::from_state(MU, &r, &Vec3::new(0.0, vesc, 0.0)).unwrap();
        assert_eq!(el.kind, ConicKind::Parabolic);
        assert!(el.apoapsis_radius_m.is_infinite() && el.period_s.is_infinite());
        let el = Elements::from_state(MU, &r, &Vec3::new(0.0, 1.5 * vesc, 0.0)).unwrap();
        assert_eq!(el.kind, ConicKind::Hyperbolic);
        assert!(el.semi_major_axis_m < 0.0);
        // Straight up at half escape speed: r_a from energy, r_p = 0.
        let v = 0.5 * vesc;
        let el = Elements::from_state(MU, &r, &Vec3::new(v, 0.0, 0.0)).unwrap();
        let ra_exact = 1.0 / (1.0 / 7.0e6 - v * v / (2.0 * MU));
        assert_relative_eq!(el.apoapsis_radius_m, ra_exact, max_relative = 1e-13);
        assert_eq!(el.periapsis_radius_m, 0.0);
    }

    #[test]
    fn node_and_periapsis_angles() {
        // Perifocal state rotated by ω = 0.7 about z, i = 0.5 about x, Ω = 1.2 about z.
        let (r, v) = perifocal_state(MU, 8.0e6, 0.3, 0.9);
        let rot = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), 1.2)
            * nalgebra::Rotation3::from_axis_angle(&Vec3::x_axis(), 0.5)
            * nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), 0.7);
        let el = Elements::from_state(MU, &(rot * r), &(rot * v)).unwrap();
        assert_relative_eq!(el.raan_rad, 1.2, epsilon = 1e-12);
        assert_relative_eq!(el.inclination_rad, 0.5, epsilon = 1e-12);
        assert_relative_eq!(el.argument_of_periapsis_rad, 0.7, epsilon = 1e-12);
        assert_relative_eq!(el.true_anomaly_rad, 0.9, epsilon = 1e-12);
    }

    #[test]
    fn inclination_of_a_polar_orbit() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let el = Elements::from_state(MU, &r, &Vec3::new(0.0, 0.0, 7500.0)).unwrap();
        assert_relative_eq!(el.inclination_rad, PI / 2.0, epsilon = 1e-15);
    }

    #[test]
    fn bad_states_are_errors() {
        let z = Vec3::zeros();
        let x = Vec3::new(1.0, 0.0, 0.0);
        assert!(Elements::from_state(MU, &z, &x).is_err());
        assert!(Elements::from_state(-1.0, &x, &x).is_err());
        assert!(Elements::from_state(MU, &x, &Vec3::new(f64::NAN, 0.0, 0.0)).is_err());
    }

    #[test]
    fn time_to_apoapsis_against_keplers_equation() {
        // Time of flight from ν to apoapsis by the conic's solution of Kepler's
        // equation, t(π) − t(ν), against the state's time to apoapsis.
        for &(p, e) in &[(7.0e6, 0.01), (7.2e6, 0.3), (9.0e6, 0.9), (6.6e6, 1e-6)] {
            let conic = crate::orbit::Conic::from_pericentre_eccentricity(p / (1.0 + e), e).unwrap();
            let t_apo = conic.time_since_pericentre(MU, PI).unwrap();
            for &nu in &[0.0, 0.4, 1.5, 3.0, -0.3, -2.5] {
                let (r, v) = perifocal_state(MU, p, e, nu);
                let el = Elements::from_state(MU, &r, &v).unwrap();
                let expect = t_apo - conic.time_since_pericentre(MU, nu).unwrap();
                let got = time_to_apoapsis(MU, &r, &v, &el);
                assert!((got - expect).abs() <= 1e-9 * el.period_s, "p={p} e={e} ν={nu}: {got} vs {expect}");
                assert!((0.0..el.period_s).contains(&got));
            }
        }
    }

    #[test]
    fn time_to_apoapsis_of_circles_and_open_orbits() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let vc = (MU / 7.0e6).sqrt();
        let v = Vec3::new(100.0, 1.1 * vc, 0.0);
        let el = Elements::from_state(MU, &r, &v).unwrap();
        assert!(time_to_apoapsis(MU, &r, &v, &el) > 0.0);
        // A circle (to 1e-12): every point is an apoapsis.
        assert_eq!(time_to_apoapsis(MU, &r, &v, &Elements { eccentricity: 9e-13, ..el }), 0.0);
        // Hyperbola (a < 0) and no orbit (a NaN): no apoapsis ahead.
        let vh = Vec3::new(0.0, 1.5 * vc, 0.0);
        let hyp = Elements::from_state(MU, &r, &vh).unwrap();
        assert!(hyp.semi_major_axis_m < 0.0);
        assert_eq!(time_to_apoapsis(MU, &r, &vh, &hyp), 0.0);
        assert_eq!(time_to_apoapsis(MU, &r, &v, &Elements { semi_major_axis_m: f64::NAN, ..el }), 0.0);
        // A parabola (a = ∞): the mean motion is 0, the time infinite.
        let vp = Vec3::new(0.0, 2f64.sqrt() * vc, 0.0);
        let par = Elements::from_state(MU, &r, &vp).unwrap();
        assert_eq!(par.kind, ConicKind::Parabolic);
        assert_eq!(time_to_apoapsis(MU, &r, &vp, &par), f64::INFINITY);
        // Exactly at apoapsis: a whole period to the next one... or zero.
        let (r, v) = perifocal_state(MU, 7.5e6, 0.2, PI);
        let el = Elements::from_state(MU, &r, &v).unwrap();
        let t = time_to_apoapsis(MU, &r, &v, &el);
        assert!(t < 1e-6 * el.period_s || (el.period_s - t) < 1e-6 * el.period_s, "{t}");
    }
}
