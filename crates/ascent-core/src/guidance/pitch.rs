//! Open-loop pitch programs: seed 000's exponential law and pitch tables.
//!
//! Pitch is the thrust direction's angle above the local horizontal, rad.

use std::f64::consts::FRAC_PI_2;

/// Seed 000's pitch program α(t) = (π/2)·exp(−t/τ) (S0-10), rad; `t` is time
/// since lift-off, s; `tau_s` the time constant, s.
#[inline]
pub fn exponential_pitch(tau_s: f64, t: f64) -> f64 {
    FRAC_PI_2 * (-t / tau_s).exp()
}

/// Linear interpolation in a table, held constant beyond its ends.
pub fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    match points {
        [] => FRAC_PI_2,
        [(_, p)] => *p,
        _ => {
            if x <= points[0].0 {
                return points[0].1;
            }
            let last = points[points.len() - 1];
            if x >= last.0 {
                return last.1;
            }
            // The first abscissa beyond x; tables are sorted (validated), so a
            // binary search finds it in log time for long tables too.
            let i = points.partition_point(|&(xi, _)| xi <= x).clamp(1, points.len() - 1);
            let (x0, p0) = points[i - 1];
            let (x1, p1) = points[i];
            p0 + (p1 - p0) * (x - x0) / (x1 - x0)
        }
    }
}

/// The first abscissa of a table beyond `x` (infinity past its end): where
/// [`interpolate`]'s slope next changes.
pub fn next_knot_after(points: &[(f64, f64)], x: f64) -> f64 {
    if points.len() < 2 {
        return f64::INFINITY;
    }
    points.get(points.partition_point(|&(xi, _)| xi <= x)).map_or(f64::INFINITY, |p| p.0)
}

/// `(x, angle rad)` pairs as `(x, angle deg)`, for the JSON's `points_deg`
/// (a pitch table's, a yaw schedule's): the file's unit ([`file_degrees`]).
pub(crate) fn degrees_of(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points.iter().map(|&(x, a)| (x, file_degrees(a))).collect()
}

/// An angle in radians as the degrees a vehicle file would give it: of the
/// doubles within a few ulps of `rad.to_degrees()`, the one with the
/// shortest decimal form whose `to_radians()` is `rad` exactly (the file's
/// 28.5° reads back 28.5, not 28.500000000000004, and the file written
/// from it flies the same radians); `rad.to_degrees()` when none is.
pub(crate) fn file_degrees(rad: f64) -> f64 {
    let first = rad.to_degrees();
    if !first.is_finite() {
        return first;
    }
    let (mut below, mut above) = (first, first);
    let mut best: Option<f64> = None;
    let mut consider = |d: f64| {
        if d.to_radians() == rad && best.is_none_or(|b| d.to_string().len() < b.to_string().len()) {
            best = Some(d);
        }
    };
    consider(first);
    for _ in 0..4 {
        below = below.next_down();
        above = above.next_up();
        consider(below);
        consider(above);
    }
    best.unwrap_or(first)
}

#[cfg(test)]
mod tests {
    #[test]
    fn file_degrees_read_back_as_the_file_wrote_them() {
        use super::file_degrees;
        for deg in [28.5, 59.2, 19.3, 90.0, 0.0, -5.25, 45.5, 200.0, 79.0, 51.6, 1e-3] {
            let rad = f64::to_radians(deg);
            assert_eq!(file_degrees(rad), deg, "{deg}");
        }
        // An angle no file wrote: still its degrees, within an ulp or two.
        let rad = 0.123_456_789_f64;
        assert!((file_degrees(rad) - rad.to_degrees()).abs() <= 4.0 * f64::EPSILON * rad.to_degrees());
        assert_eq!(file_degrees(rad).to_radians(), rad);
    }

    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn table_interpolates_and_holds() {
        let pts = [(0.0, 1.5), (10.0, 1.0), (20.0, 0.0)];
        assert_eq!(interpolate(&pts, -5.0), 1.5);
        assert_relative_eq!(interpolate(&pts, 5.0), 1.25);
        assert_eq!(interpolate(&pts, 10.0), 1.0);
        assert_relative_eq!(interpolate(&pts, 15.0), 0.5);
        assert_eq!(interpolate(&pts, 25.0), 0.0);
        assert_eq!(interpolate(&[(3.0, 0.2)], 100.0), 0.2);
    }

    #[test]
    fn search_agrees_with_a_scan_on_a_long_table() {
        let pts: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64 * 0.7, (i as f64 * 0.01).sin())).collect();
        for k in 0..3000 {
            let x = k as f64 * 0.2333 - 10.0;
            let scan = if x <= pts[0].0 {
                pts[0].1
            } else if x >= pts[pts.len() - 1].0 {
                pts[pts.len() - 1].1
            } else {
                let i = pts.iter().position(|&(xi, _)| xi > x).unwrap();
                let (x0, p0) = pts[i - 1];
                let (x1, p1) = pts[i];
                p0 + (p1 - p0) * (x - x0) / (x1 - x0)
            };
            assert_eq!(interpolate(&pts, x), scan, "x = {x}");
        }
    }
}
