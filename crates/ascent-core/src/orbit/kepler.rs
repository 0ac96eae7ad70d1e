//! Kepler's equation and the anomalies (S2-2.46…2.55): mean, eccentric,
//! hyperbolic and true anomaly on ellipses, parabolas (Barker) and hyperbolas.
//!
//! Notation of the book: relative eccentricity ε, true anomaly ϑ, eccentric
//! anomaly E, mean anomaly τ (here `m`). The hyperbolic anomaly (the book
//! reuses the letter E, (S2-2.52)) is called H here.
//!
//! Kepler's equation is solved by a Halley iteration safeguarded by a
//! bisection bracket, with starting guesses that stay good near ε → 1
//! (a cubic starter from the series of sin/sinh) and for large hyperbolic
//! mean anomalies (an asinh starter). The residuals are evaluated in a
//! cancellation-free form, so the solution reproduces the mean anomaly to
//! machine precision for any admissible eccentricity.

use std::f64::consts::{PI, TAU};

use super::error::{finite, OrbitError, Result};

/// Iteration cap of the Kepler solvers.
const MAX_ITER: u32 = 300;

fn check_elliptic(e: f64) -> Result<f64> {
    finite("eccentricity", e)?;
    if (0.0..1.0).contains(&e) {
        Ok(e)
    } else {
        Err(OrbitError::OutOfRange { what: "eccentricity", value: e, expected: "0 <= e < 1 (ellipse)" })
    }
}

fn check_hyperbolic(e: f64) -> Result<f64> {
    finite("eccentricity", e)?;
    if e > 1.0 {
        Ok(e)
    } else {
        Err(OrbitError::OutOfRange { what: "eccentricity", value: e, expected: "e > 1 (hyperbola)" })
    }
}

/// x − sin x without cancellation for small |x|.
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() >= 1.0 {
        return x - x.sin();
    }
    let x2 = x * x;
    let mut term = x * x2 / 6.0;
    let mut sum = term;
    let mut k = 2.0;
    while k < 40.0 {
        term *= -x2 / (k * 2.0 * (k * 2.0 + 1.0));
        sum += term;
        if term.abs() <= f64::EPSILON * 0.25 * sum.abs() {
            break;
        }
        k += 1.0;
    }
    sum
}

/// sinh x − x without cancellation for small |x|.
fn sinh_minus_x(x: f64) -> f64 {
    if x.abs() >= 1.0 {
        return x.sinh() - x;
    }
    let x2 = x * x;
    let mut term = x * x2 / 6.0;
    let mut sum = term;
    let mut k = 2.0;
    while k < 40.0 {
        term *= x2 / (k * 2.0 * (k * 2.0 + 1.0));
        sum += term;
        if term.abs() <= f64::EPSILON * 0.25 * sum.abs() {
            break;
        }
        k += 1.0;
    }
    sum
}

/// asinh(num/den) for num, den > 0 without overflow: `f64::asinh` overflows
/// above `f64::MAX / 2`, and num/den itself may overflow.
fn asinh_of_ratio(num: f64, den: f64) -> f64 {
    let x = num / den;
    if x < 1e150 {
        x.asinh()
    } else {
        // asinh(x) = ln(2x) + O(x⁻²), exact in double precision here.
        std::f64::consts::LN_2 + num.ln() - den.ln()
    }
}

/// Positive real root of a·x + b·x³ = c (a, b, c > 0), used as the starting
/// guess of Kepler's equation near ε → 1 (S2-2.47 with sin E ≈ E − E³/6).
fn cubic_starter(a: f64, b: f64, c: f64) -> f64 {
    // x³ + p·x − q = 0 with p = a/b, q = c/b:
    // x = 2√(p/3)·sinh(asinh((3q/(2p))·√(3/p))/3).
    let p = a / b;
    let arg = (1.5 * c / a) * (3.0 / p).sqrt();
    2.0 * (p / 3.0).sqrt() * (arg.asinh() / 3.0).sinh()
}

/// Solves f(x) = 0 for increasing f on [lo, hi] (f(lo) ≤ 0 ≤ f(hi)) by
/// Halley steps, falling back to bisection whenever a step leaves the
/// bracket. `f` returns (f, f', f'').
fn halley_bracketed(
    what: &'static str,
    f: impl Fn(f64) -> (f64, f64, f64),
    mut lo: f64,
    mut hi: f64,
    x0: f64,
) -> Result<f64> {
    let mut x = if x0.is_nan() { lo + 0.5 * (hi - lo) } else { x0.max(lo).min(hi) };
    let mut last = f64::NAN;
    for _ in 0..MAX_ITER {
        let (fx, d1, d2) = f(x);
        last = fx;
        if fx == 0.0 {
            return Ok(x);
        }
        if fx.is_nan() {
            return Err(OrbitError::NonFinite { what, value: fx });
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = -fx / d1;
        let halley = -fx / (d1 + 0.5 * newton * d2);
        let step = if halley.is_finite() { halley } else { newton };
        let tol = 2.0 * f64::EPSILON * x.abs() + f64::MIN_POSITIVE;
        let raw = x + step;
        // The bracket is closed: the root may sit on an end to rounding
        // (e.g. E ≈ M/(1 − e) for tiny M).
        let inside = raw >= lo && raw <= hi;
        if inside && step.abs() <= tol {
            return Ok(raw);
        }
        let xn = if inside { raw } else { lo + 0.5 * (hi - lo) };
        if !xn.is_finite() {
            return Err(OrbitError::NonFinite { what, value: xn });
        }
        if hi - lo <= 2.0 * f64::EPSILON * xn.abs() + f64::MIN_POSITIVE {
            return Ok(xn);
        }
        x = xn;
    }
    Err(OrbitError::NoConvergence { what, iterations: MAX_ITER, residual: last })
}

/// Splits `x` into `k·2π + r` with r in [−π, π]; returns (k·2π, r).
fn split_revolutions(x: f64) -> (f64, f64) {
    let k = (x / TAU).round();
    let offset = k * TAU;
    (offset, x - offset)
}

/// Elliptic mean anomaly τ = E − ε·sin E (S2-2.47), evaluated as
/// (1 − ε)·E + ε·(E − sin E) so it is accurate even for ε → 1, small E.
///
/// Units: angles rad.
///
/// Errors: ε outside [0, 1) or non-finite E.
pub fn mean_anomaly_elliptic(e: f64, eccentric_anomaly_rad: f64) -> Result<f64> {
    check_elliptic(e)?;
    finite("eccentric anomaly", eccentric_anomaly_rad)?;
    let x = eccentric_anomaly_rad;
    Ok((1.0 - e) * x + e * x_minus_sin(x))
}

/// Solves the elliptic Kepler equation τ = E − ε·sin E (S2-2.47) for E, to
/// machine precision for any ε in [0, 1) and any finite τ (whole revolutions
/// are carried over: E − τ stays in [−ε, ε]).
///
/// Units: angles rad.
///
/// Errors: ε outside [0, 1), non-finite τ, or (never observed) no
/// convergence within the iteration cap.
pub fn eccentric_anomaly(e: f64, mean_anomaly_rad: f64) -> Result<f64> {
    check_elliptic(e)?;
    finite("mean anomaly", mean_anomaly_rad)?;
    if e == 0.0 {
        return Ok(mean_anomaly_rad);
    }
    let (offset, r) = split_revolutions(mean_anomaly_rad);
    let m = r.abs().min(PI);
    let sign = if r < 0.0 { -1.0 } else { 1.0 };
    if m == 0.0 || m == PI {
        return Ok(sign * m + offset);
    }
    let one_minus_e = 1.0 - e;
    // E − M = ε sin E ∈ [0, ε] and (1 − ε)E ≤ M on [0, π].
    let lo = m;
    let hi = (m + e).min(PI).min(m / one_minus_e);
    let x0 =
        if e > 0.8 && m < 1.0 { cubic_starter(one_minus_e, e / 6.0, m) } else { m + e * m.sin() / (1.0 - e * m.cos()) };
    let f = |x: f64| {
        let half = (0.5 * x).sin();
        (one_minus_e * x + e * x_minus_sin(x) - m, one_minus_e + 2.0 * e * half * half, e * x.sin())
    };
    let ea = halley_bracketed("elliptic Kepler equation", f, lo, hi, x0)?;
    Ok(sign * ea + offset)
}

/// Hyperbolic mean anomaly |τ| = ε·sinh H − H (S2-2.52), evaluated as
/// (ε − 1)·H + ε·(sinh H − H) (accurate for ε → 1, small H).
///
/// Units: angles rad (H dimensionless).
///
/// Errors: ε ≤ 1, non-finite H, or overflow of sinh H.
pub fn mean_anomaly_hyperbolic(e: f64, hyperbolic_anomaly: f64) -> Result<f64> {
    check_hyperbolic(e)?;
    finite("hyperbolic anomaly", hyperbolic_anomaly)?;
    let h = hyperbolic_anomaly;
    finite("hyperbolic mean anomaly", (e - 1.0) * h + e * sinh_minus_x(h))
}

/// Solves the hyperbolic Kepler equation τ = ε·sinh H − H (S2-2.51, 2.52) for
/// H (signed: negative τ gives negative H), to machine precision for any
/// ε > 1 and any finite τ (e.g. ε = 1.000001, or τ = 10⁶).
///
/// Units: dimensionless.
///
/// Errors: ε ≤ 1, non-finite τ, or no convergence within the iteration cap.
pub fn hyperbolic_anomaly(e: f64, mean_anomaly: f64) -> Result<f64> {
    check_hyperbolic(e)?;
    finite("mean anomaly", mean_anomaly)?;
    let m = mean_anomaly.abs();
    let sign = if mean_anomaly < 0.0 { -1.0 } else { 1.0 };
    if m == 0.0 {
        return Ok(mean_anomaly);
    }
    let e_minus_1 = e - 1.0;
    // sinh H = (M + H)/ε ≥ M/ε and (ε − 1)·sinh H ≤ M.
    let lo = asinh_of_ratio(m, e);
    let hi = asinh_of_ratio(m, e_minus_1);
    let cubic = cubic_starter(e_minus_1, e / 6.0, m);
    let x0 = if cubic < 1.0 { cubic } else { asinh_of_ratio(m + lo, e) };
    let f = |x: f64| {
        let half = (0.5 * x).sinh();
        (e_minus_1 * x + e * sinh_minus_x(x) - m, e_minus_1 + 2.0 * e * half * half, e * x.sinh())
    };
    let h = halley_bracketed("hyperbolic Kepler equation", f, lo, hi, x0)?;
    Ok(sign * h)
}

/// Parabolic (Barker) mean anomaly D + D³/3 with D = tan(ϑ/2) (S2-2.55); the
/// time from pericentre is √(2P³/K) times this value.
///
/// Units: true anomaly rad, result dimensionless.
///
/// Errors: non-finite ϑ or |ϑ| ≥ π (the parabola reaches infinity there).
pub fn barker_mean_anomaly(true_anomaly_rad: f64) -> Result<f64> {
    finite("true anomaly", true_anomaly_rad)?;
    if true_anomaly_rad.abs() >= PI {
        return Err(OrbitError::OutOfRange {
            what: "true anomaly",
            value: true_anomaly_rad,
            expected: "|theta| < pi on a parabola",
        });
    }
    let d = (0.5 * true_anomaly_rad).tan();
    finite("parabolic mean anomaly", d + d * d * d / 3.0)
}

/// Inverse of [`barker_mean_anomaly`]: true anomaly ϑ on a parabola from the
/// Barker mean anomaly D + D³/3 (S2-2.55), by the closed-form cubic root
/// D = 2·sinh(asinh(3τ/2)/3) and one Newton polish.
///
/// Units: result rad in (−π, π); it rounds to ±π for |τ| ≳ 10⁴⁷.
///
/// Errors: non-finite input.
pub fn parabolic_true_anomaly(barker_mean_anomaly: f64) -> Result<f64> {
    finite("parabolic mean anomaly", barker_mean_anomaly)?;
    let m = barker_mean_anomaly;
    let d = if m.abs() > 1e100 {
        // D³/3 dominates; the neglected D is ~1e-66 relative.
        3f64.cbrt() * m.cbrt()
    } else {
        let mut d = 2.0 * ((1.5 * m).asinh() / 3.0).sinh();
        let f = d + d * d * d / 3.0 - m;
        let step = f / (1.0 + d * d);
        if step.is_finite() {
            d -= step;
        }
        d
    };
    Ok(2.0 * d.atan())
}

/// Eccentric anomaly from true anomaly,
/// tan(ϑ/2) = √((1+ε)/(1−ε))·tan(E/2) (S2-2.49), in the quadrant-safe atan2
/// form; whole revolutions of ϑ are carried over to E.
///
/// Units: angles rad.
///
/// Errors: ε outside [0, 1) or non-finite ϑ.
pub fn true_to_eccentric_anomaly(e: f64, true_anomaly_rad: f64) -> Result<f64> {
    check_elliptic(e)?;
    finite("true anomaly", true_anomaly_rad)?;
    let (offset, th) = split_revolutions(true_anomaly_rad);
    let (s, c) = (0.5 * th).sin_cos();
    Ok(2.0 * ((1.0 - e).sqrt() * s).atan2((1.0 + e).sqrt() * c) + offset)
}

/// True anomaly from eccentric anomaly, inverse of
/// [`true_to_eccentric_anomaly`] (S2-2.49).
///
/// Units: angles rad.
///
/// Errors: ε outside [0, 1) or non-finite E.
pub fn eccentric_to_true_anomaly(e: f64, eccentric_anomaly_rad: f64) -> Result<f64> {
    check_elliptic(e)?;
    finite("eccentric anomaly", eccentric_anomaly_rad)?;
    let (offset, ea) = split_revolutions(eccentric_anomaly_rad);
    let (s, c) = (0.5 * ea).sin_cos();
    Ok(2.0 * ((1.0 + e).sqrt() * s).atan2((1.0 - e).sqrt() * c) + offset)
}

/// Largest true anomaly reachable on a hyperbola (asymptote direction)
/// ϑ_m = π − arccos(1/ε) (S2-2.44).
///
/// Units: result rad.
///
/// Errors: ε ≤ 1 or non-finite.
pub fn hyperbolic_max_true_anomaly(e: f64) -> Result<f64> {
    check_hyperbolic(e)?;
    Ok(PI - (1.0 / e).acos())
}

/// Hyperbolic anomaly from true anomaly,
/// tan(ϑ/2) = √((ε+1)/(ε−1))·tanh(H/2) (S2-2.54).
///
/// Units: ϑ rad, H dimensionless.
///
/// Errors: ε ≤ 1, non-finite ϑ, or |ϑ| ≥ ϑ_m (S2-2.44).
pub fn true_to_hyperbolic_anomaly(e: f64, true_anomaly_rad: f64) -> Result<f64> {
    let th_max = hyperbolic_max_true_anomaly(e)?;
    finite("true anomaly", true_anomaly_rad)?;
    if true_anomaly_rad.abs() >= th_max {
        return Err(OrbitError::OutOfRange {
            what: "true anomaly",
            value: true_anomaly_rad,
            expected: "|theta| < pi - acos(1/e) on a hyperbola",
        });
    }
    let t = ((e - 1.0) / (e + 1.0)).sqrt() * (0.5 * true_anomaly_rad).tan();
    if t.abs() >= 1.0 {
        return Err(OrbitError::OutOfRange {
            what: "true anomaly",
            value: true_anomaly_rad,
            expected: "|theta| < pi - acos(1/e) on a hyperbola",
        });
    }
    Ok(2.0 * t.atanh())
}

/// True anomaly from hyperbolic anomaly, inverse of
/// [`true_to_hyperbolic_anomaly`] (S2-2.54).
///
/// Units: H dimensionless, result rad.
///
/// Errors: ε ≤ 1 or non-finite H.
pub fn hyperbolic_to_true_anomaly(e: f64, hyperbolic_anomaly: f64) -> Result<f64> {
    check_hyperbolic(e)?;
    finite("hyperbolic anomaly", hyperbolic_anomaly)?;
    let t = ((e + 1.0) / (e - 1.0)).sqrt() * (0.5 * hyperbolic_anomaly).tanh();
    Ok(2.0 * t.atan())
}

#[cfg(test)]
mod tests {
    use crate::orbit::*;
    use std::f64::consts::{PI, TAU};

    fn assert_close(a: f64, b: f64, rel: f64, abs: f64) {
        let d = (a - b).abs();
        assert!(d <= abs || d <= rel * a.abs().max(b.abs()), "{a} vs {b}: diff {d}");
    }

    fn m_grid() -> Vec<f64> {
        vec![
            0.0,
            1e-300,
            1e-200,
            1e-15,
            1e-12,
            1e-9,
            1e-6,
            1e-4,
            1e-3,
            0.01,
            0.1,
            0.3,
            0.5,
            1.0,
            1.5,
            2.0,
            2.5,
            3.0,
            3.1,
            PI - 1e-9,
            PI,
            3.2,
            4.0,
            6.0,
            TAU - 1e-6,
            10.0,
            100.0,
            1e4,
            1e6,
            -1e-10,
            -0.7,
            -3.0,
            -50.0,
        ]
    }

    #[test]
    fn elliptic_kepler_round_trip() {
        for e in [0.0, 0.1, 0.5, 0.9, 0.99, 0.999999, 1.0 - 1e-12] {
            for m in m_grid() {
                let ea = eccentric_anomaly(e, m).unwrap();
                let back = mean_anomaly_elliptic(e, ea).unwrap();
                assert_close(back, m, 1e-12, 1e-14);
                // E − M = e sin E stays within [−e, e].
                assert!((ea - m).abs() <= e + 1e-12, "e={e} m={m} E={ea}");
                // Plain form of (S2-2.47) agrees at its own precision.
                assert_close(ea - e * ea.sin(), m, 1e-12, 1e-14 + 4.0 * f64::EPSILON * ea.abs());
            }
        }
    }

    #[test]
    fn hyperbolic_kepler_round_trip() {
        for e in [1.000001, 1.0 + 1e-12, 1.5, 5.0, 100.0, 1e6] {
            for m in [
                0.0, 1e-300, 1e-15, 1e-9, 1e-4, 0.01, 0.1, 1.0, 3.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6, 1e12, 1e100,
                -1e-6, -2.0, -1e6,
            ] {
                let h = hyperbolic_anomaly(e, m).unwrap();
                let back = mean_anomaly_hyperbolic(e, h).unwrap();
                assert_close(back, m, 1e-12, 1e-14);
            }
        }
    }

    #[test]
    fn kepler_stress_pseudorandom() {
        // Deterministic LCG over eccentricities near 0, mid and near 1 and
        // mean anomalies over many magnitudes; every solve must converge.
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let (u, v, w) = (next(), next(), next());
            let e = if u < 0.5 { u * 2.0 } else { 1.0 - 10f64.powf(-16.0 * (u - 0.5) * 2.0) };
            let e = e.min(1.0 - f64::EPSILON);
            let m = (if w < 0.5 { -1.0 } else { 1.0 }) * 10f64.powf(-300.0 + 306.0 * v);
            let ea = eccentric_anomaly(e, m).unwrap();
            assert_close(mean_anomaly_elliptic(e, ea).unwrap(), m, 1e-12, 1e-14);
            let eh = 1.0 + 10f64.powf(-12.0 + 18.0 * u);
            let h = hyperbolic_anomaly(eh, m).unwrap();
            assert_close(mean_anomaly_hyperbolic(eh, h).unwrap(), m, 1e-12, 1e-14);
        }
    }

    #[test]
    fn parabolic_round_trip() {
        for th in [0.0, 1e-200, 1e-8, 0.1, 1.0, 2.0, 3.0, PI - 1e-3, -0.5, -3.1] {
            let m = barker_mean_anomaly(th).unwrap();
            let back = parabolic_true_anomaly(m).unwrap();
            assert_close(back, th, 1e-12, 1e-14);
        }
        for m in [0.0, 1e-300, 1e-9, 0.5, 3.0, 1e3, 1e6, 1e200, -7.0] {
            let th = parabolic_true_anomaly(m).unwrap();
            let d = (0.5 * th).tan();
            if m.abs() < 1e12 {
                assert_close(d + d * d * d / 3.0, m, 1e-12, 1e-14);
            } else {
                assert!(th >= PI - 1e-12);
            }
        }
    }

    #[test]
    fn anomaly_conversions_round_trip() {
        for e in [0.0, 0.3, 0.9, 0.999999] {
            for th in [0.0, 0.4, 1.5, 3.0, PI, -2.0, 7.0, -20.0] {
                let ea = true_to_eccentric_anomaly(e, th).unwrap();
                let back = eccentric_to_true_anomaly(e, ea).unwrap();
                assert_close(back, th, 1e-12, 1e-12);
                // r = a(1 − e cos E) (S2-2.48) against the conic equation.
                if e > 0.0 {
                    let c = Conic::from_pericentre_eccentricity(7e6, e).unwrap();
                    assert_close(c.radius_at(th).unwrap(), c.semi_major_axis_m() * (1.0 - e * ea.cos()), 1e-9, 1e-6);
                }
            }
        }
        for e in [1.000001, 1.5, 5.0, 100.0] {
            let th_max = hyperbolic_max_true_anomaly(e).unwrap();
            for f in [0.0, 0.1, 0.5, 0.9, 0.999, -0.7] {
                let th = f * th_max;
                let h = true_to_hyperbolic_anomaly(e, th).unwrap();
                assert_close(hyperbolic_to_true_anomaly(e, h).unwrap(), th, 1e-10, 1e-12);
                // r = |a|(e cosh H − 1) (S2-2.53).
                let c = Conic::from_pericentre_eccentricity(7e6, e).unwrap();
                assert_close(c.radius_at(th).unwrap(), c.semi_major_axis_m().abs() * (e * h.cosh() - 1.0), 1e-8, 1e-6);
            }
            assert!(true_to_hyperbolic_anomaly(e, th_max).is_err());
        }
    }
}
