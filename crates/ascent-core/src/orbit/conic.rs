//! Conics (S2-2.20…2.57): the characteristic speeds (circular, parabolic,
//! hyperbolic excess, vis-viva), the period, and [`Conic`] — a Keplerian
//! orbit given by its pericentre and eccentricity, with its radius, speeds
//! and time of flight at any true anomaly.
//!
//! Notation of the book: gravitational parameter K = γM (S2-2.8) — `mu` in
//! the argument names; pericentre P, apocentre A, focal parameter
//! (semi-latus rectum) p, relative eccentricity ε, true anomaly ϑ.

use std::f64::consts::TAU;

use super::error::{finite, non_negative, positive, OrbitError, Result};
use super::kepler::{
    barker_mean_anomaly, eccentric_anomaly, eccentric_to_true_anomaly, hyperbolic_anomaly, hyperbolic_to_true_anomaly,
    mean_anomaly_elliptic, mean_anomaly_hyperbolic, parabolic_true_anomaly, true_to_eccentric_anomaly,
    true_to_hyperbolic_anomaly,
};

/// Circular (first cosmic at the surface) speed V = √(K/r) (S2-2.35).
///
/// Units: `mu` m³/s², `r_m` m, result m/s.
///
/// Errors: non-positive or non-finite inputs.
pub fn circular_speed(mu: f64, r_m: f64) -> Result<f64> {
    positive("gravitational parameter", mu)?;
    positive("radius", r_m)?;
    finite("circular speed", (mu / r_m).sqrt())
}

/// Parabolic (escape; second cosmic at the surface) speed V = √(2K/r)
/// (S2-2.38).
///
/// Units: `mu` m³/s², `r_m` m, result m/s.
///
/// Errors: non-positive or non-finite inputs.
pub fn parabolic_speed(mu: f64, r_m: f64) -> Result<f64> {
    positive("gravitational parameter", mu)?;
    positive("radius", r_m)?;
    finite("parabolic speed", (2.0 * mu / r_m).sqrt())
}

/// Hyperbolic excess speed V∞ = √(V² − 2K/r) of a body moving at `speed_m_s`
/// at radius `r_m` (S2-2.43). Zero at exactly parabolic speed.
///
/// Units: `mu` m³/s², `r_m` m, speeds m/s.
///
/// Errors: non-positive or non-finite inputs; a speed below the local
/// parabolic speed (bound orbit, no excess speed) is `OutOfRange`.
pub fn hyperbolic_excess_speed(mu: f64, r_m: f64, speed_m_s: f64) -> Result<f64> {
    let v_esc = parabolic_speed(mu, r_m)?;
    non_negative("speed", speed_m_s)?;
    if speed_m_s < v_esc {
        return Err(OrbitError::OutOfRange {
            what: "speed",
            value: speed_m_s,
            expected: "speed >= local parabolic speed sqrt(2K/r)",
        });
    }
    // (V − V_esc)(V + V_esc) avoids cancellation near the parabolic speed.
    finite("hyperbolic excess speed", ((speed_m_s - v_esc) * (speed_m_s + v_esc)).sqrt())
}

/// Vis-viva (energy integral) speed V = √(K·(2/r − 1/a)) (S2-2.20, 2.28).
/// `semi_major_axis_m` is positive for an ellipse, negative for a hyperbola
/// and infinite for a parabola.
///
/// Units: `mu` m³/s², lengths m, result m/s.
///
/// Errors: non-positive `mu` or `r_m`, NaN or zero semi-major axis, or a
/// radius beyond the apocentre of an ellipse (r > 2a).
pub fn vis_viva_speed(mu: f64, r_m: f64, semi_major_axis_m: f64) -> Result<f64> {
    positive("gravitational parameter", mu)?;
    positive("radius", r_m)?;
    if semi_major_axis_m.is_nan() {
        return Err(OrbitError::NonFinite { what: "semi-major axis", value: semi_major_axis_m });
    }
    if semi_major_axis_m == 0.0 {
        return Err(OrbitError::OutOfRange { what: "semi-major axis", value: semi_major_axis_m, expected: "a != 0" });
    }
    let v2 = mu * (2.0 / r_m - 1.0 / semi_major_axis_m);
    if v2 < 0.0 {
        return Err(OrbitError::OutOfRange { what: "radius", value: r_m, expected: "r <= 2a for an ellipse" });
    }
    finite("speed", v2.sqrt())
}

/// Orbital period T = 2π·√(a³/K) (S2-2.50).
///
/// Units: `mu` m³/s², `semi_major_axis_m` m, result s.
///
/// Errors: non-positive or non-finite inputs (only ellipses have a period).
pub fn period(mu: f64, semi_major_axis_m: f64) -> Result<f64> {
    positive("gravitational parameter", mu)?;
    positive("semi-major axis", semi_major_axis_m)?;
    finite("period", period_unchecked(mu, semi_major_axis_m))
}

/// T = 2π·a·√(a/K) without checks (a > 0, K > 0): the one period formula.
#[inline]
pub(super) fn period_unchecked(mu: f64, semi_major_axis_m: f64) -> f64 {
    TAU * semi_major_axis_m * (semi_major_axis_m / mu).sqrt()
}

/// r = p/(1 + ε·cos ϑ) (S2-2.25) without checks: the one conic-radius formula.
#[inline]
pub(super) fn radius_on_conic(p: f64, e: f64, cos_true_anomaly: f64) -> f64 {
    p / (1.0 + e * cos_true_anomaly)
}

/// A Keplerian conic given by its pericentre P and eccentricity ε
/// (S2-2.25, 2.26); ellipse for ε < 1, parabola for ε = 1, hyperbola for
/// ε > 1. Always valid once constructed.
///
/// ```
/// use ascent_core::Conic;
/// let gto = Conic::from_apsides(6.678e6, 4.2164e7)?; // pericentre and apocentre radii, m
/// assert!((gto.semi_major_axis_m() - 2.4421e7).abs() < 1e-3);
/// assert!((gto.eccentricity() - 35.486 / 48.842).abs() < 1e-9);
/// assert!((gto.radius_at(std::f64::consts::PI)? - 4.2164e7).abs() < 1e-3);
/// assert!(Conic::from_apsides(7.0e6, 6.0e6).is_err()); // apocentre below pericentre
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Conic {
    pericentre_m: f64,
    eccentricity: f64,
}

impl Conic {
    /// Ellipse (or circle) from pericentre P and apocentre A:
    /// a = (A + P)/2 (S2-2.27), ε = (A − P)/(A + P) (from S2-2.26).
    ///
    /// Units: m.
    ///
    /// Errors: non-positive or non-finite radii, or P > A.
    pub fn from_apsides(pericentre_m: f64, apocentre_m: f64) -> Result<Self> {
        positive("pericentre", pericentre_m)?;
        positive("apocentre", apocentre_m)?;
        if pericentre_m > apocentre_m {
            return Err(OrbitError::OutOfRange {
                what: "pericentre",
                value: pericentre_m,
                expected: "pericentre <= apocentre",
            });
        }
        let e = (apocentre_m - pericentre_m) / (apocentre_m + pericentre_m);
        Ok(Self { pericentre_m, eccentricity: e })
    }

    /// Any conic from pericentre P and eccentricity ε ≥ 0 (S2-2.26).
    ///
    /// Units: m.
    ///
    /// Errors: non-positive or non-finite P, negative or non-finite ε.
    pub fn from_pericentre_eccentricity(pericentre_m: f64, eccentricity: f64) -> Result<Self> {
        positive("pericentre", pericentre_m)?;
        non_negative("eccentricity", eccentricity)?;
        Ok(Self { pericentre_m, eccentricity })
    }

    /// Pericentre radius P (S2-2.26).
    ///
    /// Units: m.
    pub fn pericentre_m(&self) -> f64 {
        self.pericentre_m
    }

    /// Relative eccentricity ε (S2-2.21, 2.31…2.40).
    ///
    /// Units: dimensionless.
    pub fn eccentricity(&self) -> f64 {
        self.eccentricity
    }

    /// Semi-major axis a = P/(1 − ε) (S2-2.26), m: positive for an ellipse,
    /// negative for a hyperbola (S2-2.40), +∞ for a parabola (S2-2.36).
    ///
    /// Units: m.
    pub fn semi_major_axis_m(&self) -> f64 {
        if self.eccentricity == 1.0 {
            f64::INFINITY
        } else {
            self.pericentre_m / (1.0 - self.eccentricity)
        }
    }

    /// Focal parameter p = a(1 − ε²) = P(1 + ε) (S2-2.26).
    ///
    /// Units: m.
    pub fn focal_parameter_m(&self) -> f64 {
        self.pericentre_m * (1.0 + self.eccentricity)
    }

    /// Apocentre A = a(1 + ε) (S2-2.26); `None` for open conics.
    ///
    /// Units: m.
    pub fn apocentre_m(&self) -> Option<f64> {
        (self.eccentricity < 1.0).then(|| self.pericentre_m * (1.0 + self.eccentricity) / (1.0 - self.eccentricity))
    }

    /// Radius at true anomaly ϑ, r = p/(1 + ε·cos ϑ) (S2-2.25).
    ///
    /// Units: ϑ rad, result m.
    ///
    /// Errors: non-finite ϑ, or ϑ at/beyond the asymptote of an open conic.
    pub fn radius_at(&self, true_anomaly_rad: f64) -> Result<f64> {
        finite("true anomaly", true_anomaly_rad)?;
        let cos = true_anomaly_rad.cos();
        if 1.0 + self.eccentricity * cos <= 0.0 {
            return Err(OrbitError::OutOfRange {
                what: "true anomaly",
                value: true_anomaly_rad,
                expected: "1 + e cos(theta) > 0",
            });
        }
        finite("radius", radius_on_conic(self.focal_parameter_m(), self.eccentricity, cos))
    }

    fn speed_scale(&self, mu: f64) -> Result<f64> {
        positive("gravitational parameter", mu)?;
        finite("speed", (mu / self.focal_parameter_m()).sqrt())
    }

    /// Speed at true anomaly ϑ, V = √(K/p)·√(1 + 2ε·cos ϑ + ε²) (S2-2.28).
    ///
    /// Units: `mu` m³/s², ϑ rad, result m/s.
    ///
    /// Errors: non-positive `mu`, non-finite ϑ, ϑ beyond the asymptote.
    pub fn speed_at(&self, mu: f64, true_anomaly_rad: f64) -> Result<f64> {
        self.radius_at(true_anomaly_rad)?;
        let e = self.eccentricity;
        let q = 1.0 + 2.0 * e * true_anomaly_rad.cos() + e * e;
        Ok(self.speed_scale(mu)? * q.max(0.0).sqrt())
    }

    /// Transverse speed V_φ = √(K/p)·(1 + ε·cos ϑ) (S2-2.29).
    ///
    /// Units: `mu` m³/s², ϑ rad, result m/s.
    ///
    /// Errors: as [`Conic::speed_at`].
    pub fn transverse_speed_at(&self, mu: f64, true_anomaly_rad: f64) -> Result<f64> {
        self.radius_at(true_anomaly_rad)?;
        Ok(self.speed_scale(mu)? * (1.0 + self.eccentricity * true_anomaly_rad.cos()))
    }

    /// Radial speed V_r = √(K/p)·ε·sin ϑ (S2-2.30), positive moving outwards.
    ///
    /// Units: `mu` m³/s², ϑ rad, result m/s.
    ///
    /// Errors: as [`Conic::speed_at`].
    pub fn radial_speed_at(&self, mu: f64, true_anomaly_rad: f64) -> Result<f64> {
        self.radius_at(true_anomaly_rad)?;
        Ok(self.speed_scale(mu)? * self.eccentricity * true_anomaly_rad.sin())
    }

    /// Pericentre speed √(K/p)·(1 + ε) (S2-2.28 at ϑ = 0).
    ///
    /// Units: `mu` m³/s², result m/s.
    ///
    /// Errors: non-positive or non-finite `mu`.
    pub fn pericentre_speed(&self, mu: f64) -> Result<f64> {
        Ok(self.speed_scale(mu)? * (1.0 + self.eccentricity))
    }

    /// Apocentre speed √(K/p)·(1 − ε) (S2-2.28 at ϑ = π).
    ///
    /// Units: `mu` m³/s², result m/s.
    ///
    /// Errors: non-positive `mu`; open conic (no apocentre).
    pub fn apocentre_speed(&self, mu: f64) -> Result<f64> {
        self.require_ellipse()?;
        Ok(self.speed_scale(mu)? * (1.0 - self.eccentricity))
    }

    /// Orbital period (S2-2.50).
    ///
    /// Units: `mu` m³/s², result s.
    ///
    /// Errors: non-positive `mu`; open conic.
    pub fn period_s(&self, mu: f64) -> Result<f64> {
        self.require_ellipse()?;
        period(mu, self.semi_major_axis_m())
    }

    fn require_ellipse(&self) -> Result<()> {
        if self.eccentricity < 1.0 {
            Ok(())
        } else {
            Err(OrbitError::OutOfRange {
                what: "eccentricity",
                value: self.eccentricity,
                expected: "e < 1 (closed orbit)",
            })
        }
    }

    /// Time scale √(|a|³/K) (ellipse, hyperbola) or √(2P³/K) (parabola).
    fn time_scale(&self, mu: f64) -> Result<f64> {
        positive("gravitational parameter", mu)?;
        let t = if self.eccentricity == 1.0 {
            let p = self.pericentre_m;
            (2.0 * p / mu).sqrt() * p
        } else {
            let a = self.semi_major_axis_m().abs();
            (a / mu).sqrt() * a
        };
        positive("time scale", t)
    }

    /// Time since pericentre passage at true anomaly ϑ: t − t_P = √(a³/K)·τ
    /// with τ = E − ε·sin E (ellipse, S2-2.46…2.49), √(|a|³/K)·(ε·sinh H − H)
    /// (hyperbola, S2-2.51…2.54), or √(2P³/K)·(D + D³/3) (parabola, S2-2.55).
    /// Negative before pericentre; on an ellipse whole revolutions of ϑ add
    /// whole periods.
    ///
    /// Units: `mu` m³/s², ϑ rad, result s.
    ///
    /// Errors: non-positive `mu`, non-finite ϑ, ϑ beyond the asymptote of an
    /// open conic, overflow.
    pub fn time_since_pericentre(&self, mu: f64, true_anomaly_rad: f64) -> Result<f64> {
        let scale = self.time_scale(mu)?;
        let e = self.eccentricity;
        let m = if e < 1.0 {
            mean_anomaly_elliptic(e, true_to_eccentric_anomaly(e, true_anomaly_rad)?)?
        } else if e == 1.0 {
            barker_mean_anomaly(true_anomaly_rad)?
        } else {
            mean_anomaly_hyperbolic(e, true_to_hyperbolic_anomaly(e, true_anomaly_rad)?)?
        };
        finite("time since pericentre", scale * m)
    }

    /// True anomaly at a time `t_s` after pericentre passage, the inverse of
    /// [`Conic::time_since_pericentre`] (S2-2.46…2.55).
    ///
    /// Units: `mu` m³/s², time s, result rad.
    ///
    /// Errors: non-positive `mu`, non-finite time, solver failure.
    pub fn true_anomaly_at_time(&self, mu: f64, t_s: f64) -> Result<f64> {
        let scale = self.time_scale(mu)?;
        finite("time", t_s)?;
        let m = t_s / scale;
        let e = self.eccentricity;
        if e < 1.0 {
            eccentric_to_true_anomaly(e, eccentric_anomaly(e, m)?)
        } else if e == 1.0 {
            parabolic_true_anomaly(m)
        } else {
            hyperbolic_to_true_anomaly(e, hyperbolic_anomaly(e, m)?)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::orbit::*;
    use approx::assert_relative_eq;
    use std::f64::consts::{PI, TAU};

    const MU: f64 = 3.986e14;

    fn assert_close(a: f64, b: f64, rel: f64, abs: f64) {
        let d = (a - b).abs();
        assert!(d <= abs || d <= rel * a.abs().max(b.abs()), "{a} vs {b}: diff {d}");
    }

    #[test]
    fn cosmic_speeds() {
        // (S2-2.56, 2.57): 7.91 and 11.19 km/s at the Earth's surface.
        let v1 = circular_speed(MU, 6.371e6).unwrap();
        let v2 = parabolic_speed(MU, 6.371e6).unwrap();
        assert_relative_eq!(v1, 7910.0, max_relative = 1e-3);
        assert_relative_eq!(v2, 11190.0, max_relative = 1e-3);
        assert_relative_eq!(v2 / v1, 2f64.sqrt(), max_relative = 1e-15);
        assert_eq!(hyperbolic_excess_speed(MU, 6.371e6, v2).unwrap(), 0.0);
        let vinf = hyperbolic_excess_speed(MU, 7e6, 12000.0).unwrap();
        assert_relative_eq!(vinf * vinf, 12000.0f64.powi(2) - 2.0 * MU / 7e6, max_relative = 1e-12);
    }

    #[test]
    fn conic_geometry_and_speeds() {
        let c = Conic::from_apsides(7e6, 4.2e7).unwrap();
        let a = c.semi_major_axis_m();
        let e = c.eccentricity();
        assert_relative_eq!(a, 2.45e7, max_relative = 1e-15);
        assert_relative_eq!(c.focal_parameter_m(), a * (1.0 - e * e), max_relative = 1e-14);
        assert_relative_eq!(c.apocentre_m().unwrap(), 4.2e7, max_relative = 1e-14);
        assert_relative_eq!(c.radius_at(0.0).unwrap(), 7e6, max_relative = 1e-15);
        assert_relative_eq!(c.radius_at(PI).unwrap(), 4.2e7, max_relative = 1e-14);
        for th in [0.0, 0.3, 1.0, 2.0, 3.0, -1.5, 7.0] {
            let r = c.radius_at(th).unwrap();
            let v = c.speed_at(MU, th).unwrap();
            // Vis-viva and the components (S2-2.28…2.30).
            assert_relative_eq!(v, vis_viva_speed(MU, r, a).unwrap(), max_relative = 1e-13);
            let vt = c.transverse_speed_at(MU, th).unwrap();
            let vr = c.radial_speed_at(MU, th).unwrap();
            assert_relative_eq!(vt * vt + vr * vr, v * v, max_relative = 1e-13);
            // Angular momentum r·V_φ = √(K p) (S2-2.21).
            assert_relative_eq!(r * vt, (MU * c.focal_parameter_m()).sqrt(), max_relative = 1e-13);
        }
        assert_relative_eq!(
            c.pericentre_speed(MU).unwrap() * 7e6,
            c.apocentre_speed(MU).unwrap() * 4.2e7,
            max_relative = 1e-13
        );
        assert_relative_eq!(c.period_s(MU).unwrap(), TAU * (a.powi(3) / MU).sqrt(), max_relative = 1e-14);
        let h = Conic::from_pericentre_eccentricity(7e6, 1.5).unwrap();
        assert!(h.semi_major_axis_m() < 0.0);
        assert!(h.apocentre_m().is_none());
        assert!(h.period_s(MU).is_err());
        assert!(h.apocentre_speed(MU).is_err());
        // Hyperbolic excess speed √(K/|a|) (S2-2.43).
        let th = 1.9;
        let r = h.radius_at(th).unwrap();
        let v = h.speed_at(MU, th).unwrap();
        assert_relative_eq!(
            hyperbolic_excess_speed(MU, r, v).unwrap(),
            (MU / h.semi_major_axis_m().abs()).sqrt(),
            max_relative = 1e-12
        );
        assert!(h.radius_at(hyperbolic_max_true_anomaly(1.5).unwrap() + 1e-9).is_err());
        let p = Conic::from_pericentre_eccentricity(7e6, 1.0).unwrap();
        assert_eq!(p.semi_major_axis_m(), f64::INFINITY);
        assert_relative_eq!(p.pericentre_speed(MU).unwrap(), parabolic_speed(MU, 7e6).unwrap(), max_relative = 1e-15);
    }

    #[test]
    fn time_of_flight_round_trip() {
        for e in [0.0, 0.2, 0.95, 1.0, 1.3, 4.0] {
            let c = Conic::from_pericentre_eccentricity(7e6, e).unwrap();
            for th in [0.0, 0.5, 1.5, -1.0, 2.0] {
                if c.radius_at(th).is_err() {
                    continue;
                }
                let t = c.time_since_pericentre(MU, th).unwrap();
                let back = c.true_anomaly_at_time(MU, t).unwrap();
                assert_close(back, th, 1e-11, 1e-13);
            }
        }
        // Half an ellipse takes half a period.
        let c = Conic::from_apsides(7e6, 9e6).unwrap();
        assert_relative_eq!(
            c.time_since_pericentre(MU, PI).unwrap(),
            0.5 * c.period_s(MU).unwrap(),
            max_relative = 1e-14
        );
    }

    #[test]
    fn bad_inputs_are_errors() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(circular_speed(bad, 1.0).is_err());
            assert!(circular_speed(1.0, bad).is_err());
            assert!(parabolic_speed(bad, 1.0).is_err());
            assert!(parabolic_speed(1.0, bad).is_err());
            assert!(hyperbolic_excess_speed(bad, 1.0, 10.0).is_err());
            assert!(period(bad, 1.0).is_err());
            assert!(period(1.0, bad).is_err());
            assert!(vis_viva_speed(bad, 1.0, 1.0).is_err());
            assert!(Conic::from_apsides(bad, 1.0).is_err());
            assert!(Conic::from_apsides(1.0, bad).is_err());
            assert!(Conic::from_pericentre_eccentricity(bad, 0.5).is_err());
        }
        for bad in [-0.1, 1.0, 1.5, f64::NAN, f64::INFINITY] {
            assert!(eccentric_anomaly(bad, 1.0).is_err());
            assert!(mean_anomaly_elliptic(bad, 1.0).is_err());
            assert!(true_to_eccentric_anomaly(bad, 1.0).is_err());
            assert!(eccentric_to_true_anomaly(bad, 1.0).is_err());
        }
        for bad in [0.5, 1.0, -2.0, f64::NAN, f64::INFINITY] {
            assert!(hyperbolic_anomaly(bad, 1.0).is_err());
            assert!(mean_anomaly_hyperbolic(bad, 1.0).is_err());
            assert!(true_to_hyperbolic_anomaly(bad, 0.1).is_err());
            assert!(hyperbolic_to_true_anomaly(bad, 0.1).is_err());
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(eccentric_anomaly(0.5, bad).is_err());
            assert!(hyperbolic_anomaly(1.5, bad).is_err());
            assert!(parabolic_true_anomaly(bad).is_err());
            assert!(barker_mean_anomaly(bad).is_err());
            let c = Conic::from_apsides(7e6, 8e6).unwrap();
            assert!(c.radius_at(bad).is_err());
            assert!(c.true_anomaly_at_time(MU, bad).is_err());
            assert!(c.time_since_pericentre(MU, bad).is_err());
            assert!(c.speed_at(bad, 0.0).is_err());
        }
        assert!(Conic::from_apsides(8e6, 7e6).is_err());
        assert!(Conic::from_pericentre_eccentricity(7e6, -0.1).is_err());
        assert!(hyperbolic_excess_speed(MU, 7e6, 100.0).is_err());
        assert!(vis_viva_speed(MU, 3e7, 1e7).is_err());
        assert!(vis_viva_speed(MU, 3e7, 0.0).is_err());
        assert!(barker_mean_anomaly(PI).is_err());
        assert!(mean_anomaly_hyperbolic(2.0, 1e4).is_err());
    }
}
