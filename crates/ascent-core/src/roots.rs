//! The core's bracketed root finders, generic over the function (a closure
//! that may fail), over one [`Bracket`] type and one set of errors:
//!
//! - [`illinois`]: Illinois regula falsi with a bisection safeguard, used by
//!   the table 4.1 shooting in [`crate::studies`]. [`IllinoisSettings`] carries that
//!   caller's rules (when a secant step is trusted, when an end value is
//!   halved, when to stop) so that its iteration sequence stays exactly as it was.
//! - [`anderson_bjorck`]: the integrator's event location (on the dense output
//!   and by re-stepping RK4). Regula falsi with the Anderson–Björck scaling
//!   of the retained end, which keeps the convergence superlinear (order about
//!   1.7) where the Illinois halving is only linear-with-restarts, plus a
//!   *straddling step*: each secant point is aimed a fraction of the
//!   tolerance past the estimated root (just back across it when that is the
//!   far end), so the
//!   bracket closes in one more evaluation instead of by bisection of the
//!   far side (the old event finder spent about 20 evaluations per location,
//!   69 for a linear event function; this one spends 2 for a linear one).
//!   A bisection step is forced whenever two steps running failed to halve
//!   the bracket, so the worst case stays within twice bisection's count.
//!
//! The bracket is [a, b] with a < b; `near` classifies a function value as
//! lying on a's side of the root (e.g. `g ≤ 0` for a rising crossing). The
//! finder keeps a on the near side and b strictly on the far side.

use thiserror::Error;

/// The tolerances and rules of [`illinois`]: when a step may take the
/// regula falsi (secant) point, when the Illinois halving applies, when to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IllinoisSettings {
    /// Stop once the bracket is at most this wide, in units of x.
    pub x_tolerance: f64,
    /// Or once it is narrower than this fraction of max(|a|, 1) (0 for no
    /// relative test).
    pub x_relative_tolerance: f64,
    /// Or once a function value is smaller than this in magnitude (0 for no
    /// residual test).
    pub f_tolerance: f64,
    /// Largest number of function evaluations inside the bracket.
    pub max_iterations: u32,
    /// Take the secant point only when the previous step at least halved the
    /// bracket (so the first step is always a bisection); otherwise bisect.
    pub secant_after_halving: bool,
    /// End values at or above this magnitude are stand-ins (a clamped value
    /// such as "fell back to the surface"), not samples of a smooth function:
    /// no secant is drawn through them. `f64::INFINITY` for none.
    pub secant_below: f64,
    /// Apply the Illinois halving of the stale end's value also after a
    /// bisection step (otherwise only after secant steps).
    pub halve_after_bisection: bool,
}

impl Default for IllinoisSettings {
    /// The integrator's event-location rules (bisection until a step has
    /// halved the bracket, Illinois only after secant steps, at most 200
    /// evaluations, no residual test) with an absolute tolerance of 1e-12.
    fn default() -> Self {
        IllinoisSettings {
            x_tolerance: 1e-12,
            x_relative_tolerance: 0.0,
            f_tolerance: 0.0,
            max_iterations: 200,
            secant_after_halving: true,
            secant_below: f64::INFINITY,
            halve_after_bisection: false,
        }
    }
}

/// A bracket: the function's values at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// Near end (f(a) on the near side).
    pub a: f64,
    /// f(a).
    pub fa: f64,
    /// Far end, b > a (f(b) on the far side).
    pub b: f64,
    /// f(b).
    pub fb: f64,
}

/// Why the finder stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The bracket became narrower than the tolerance.
    Width,
    /// A function value fell below `f_tolerance` (at the end just moved).
    Residual,
    /// `max_iterations` evaluations were spent; the bracket is still valid.
    IterationLimit,
}

/// The result: the final bracket (a on the near side, b on the far side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The final bracket.
    pub bracket: Bracket,
    /// Function evaluations inside the bracket.
    pub evaluations: u32,
    /// Why it stopped.
    pub termination: Termination,
}

/// Why no root could be bracketed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum RootError<E> {
    /// The interval is not finite or not a < b.
    #[error("interval [{a}, {b}] is not a finite a < b")]
    BadInterval {
        /// Near end.
        a: f64,
        /// Far end.
        b: f64,
    },
    /// f(a) is not on the near side or f(b) is not on the far side.
    #[error("no sign change: f({a}) = {fa}, f({b}) = {fb}")]
    NotBracketed {
        /// Near end.
        a: f64,
        /// f(a).
        fa: f64,
        /// Far end.
        b: f64,
        /// f(b).
        fb: f64,
    },
    /// The function returned NaN.
    #[error("the function is NaN at x = {x}")]
    NotFinite {
        /// Where.
        x: f64,
        /// The bracket at that point.
        bracket: Bracket,
    },
    /// The function itself failed.
    #[error("the function failed: {0}")]
    Function(E),
}

/// Find a root of `f` in `bracket` by Illinois regula falsi with a bisection
/// safeguard (the rules in `settings`). `near(f)` says whether a value lies on
/// the side of `bracket.a`; `f(a)` must be near and `f(b)` not.
///
/// Each step: stop if the bracket is within tolerance; take the secant point
/// b − f(b)·(b − a)/(f(b) − f(a)) if [`IllinoisSettings`] allows it and it lies
/// strictly inside, else the midpoint; evaluate; move the end on that side;
/// when the same end moves twice running, halve the other end's value
/// (Illinois), so that the secant cannot stall on one side.
///
/// Errors: a bad interval or no sign change (before any evaluation), a NaN
/// value, or `f`'s own error. Never panics.
///
/// ```
/// use ascent_core::{illinois, Bracket, IllinoisSettings};
/// // √2 as the root of x² − 2 on [1, 2]: "near" is the side where f < 0.
/// let f = |x: f64| Ok::<f64, ()>(x * x - 2.0);
/// let root = illinois(f, |v| v < 0.0, Bracket { a: 1.0, fa: -1.0, b: 2.0, fb: 2.0 }, &IllinoisSettings::default())
///     .unwrap();
/// assert!((root.bracket.a - 2f64.sqrt()).abs() < 1e-12);
/// ```
pub fn illinois<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    near: impl Fn(f64) -> bool,
    bracket: Bracket,
    settings: &IllinoisSettings,
) -> Result<Root, RootError<E>> {
    let Bracket { mut a, mut fa, mut b, mut fb } = bracket;
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(RootError::BadInterval { a, b });
    }
    if fa.is_nan() || fb.is_nan() || !near(fa) || near(fb) {
        return Err(RootError::NotBracketed { a, fa, b, fb });
    }
    // Which end moved last: -1 the near end a, +1 the far end b.
    let mut side = 0i32;
    let mut width = b - a;
    let mut evaluations = 0u32;
    let done =
        |a: f64, b: f64| b - a <= settings.x_tolerance || b - a < settings.x_relative_tolerance * a.abs().max(1.0);
    for _ in 0..settings.max_iterations {
        if done(a, b) {
            return Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::Width });
        }
        let mid = 0.5 * (a + b);
        let smooth = fa.abs() < settings.secant_below && fb.abs() < settings.secant_below;
        let halved = !settings.secant_after_halving || b - a <= 0.5 * width;
        let secant = if fb != fa { b - fb * (b - a) / (fb - fa) } else { f64::NAN };
        let x = if smooth && halved && secant > a && secant < b { secant } else { mid };
        let bisected = x == mid;
        width = b - a;
        let fx = f(x).map_err(RootError::Function)?;
        evaluations += 1;
        if fx.is_nan() {
            return Err(RootError::NotFinite { x, bracket: Bracket { a, fa, b, fb } });
        }
        let halve = settings.halve_after_bisection || !bisected;
        if near(fx) {
            a = x;
            fa = fx;
            if side == -1 && halve {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 && halve {
                fa *= 0.5;
            }
            side = 1;
        }
        if fx.abs() < settings.f_tolerance {
            return Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::Residual });
        }
    }
    Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::IterationLimit })
}

/// Find a root of `f` in `bracket` to an absolute bracket width `x_tolerance`
/// by Anderson–Björck regula falsi with straddling steps and a bisection
/// safeguard (see the module text). `near(f)` says whether a value lies on
/// the side of `bracket.a`; `f(a)` must be near and `f(b)` not. At most
/// `max_iterations` evaluations; the result's bracket keeps a near and b far.
///
/// Anderson & Björck, "A new high order method of regula falsi type for
/// computing a root of an equation", BIT 13 (1973) 253–264: when the same end
/// is kept twice running, its value is scaled by m = 1 − f(x)/f(moved end)
/// (or ½ when m ≤ 0) before the next secant.
///
/// Errors: as [`illinois`]. Never panics.
///
/// ```
/// use ascent_core::{anderson_bjorck, Bracket};
/// // The time at which cos t falls through 0: π/2.
/// let f = |t: f64| Ok::<f64, ()>(t.cos());
/// let root = anderson_bjorck(f, |v| v > 0.0, Bracket { a: 1.0, fa: 1f64.cos(), b: 2.0, fb: 2f64.cos() }, 1e-13, 100)
///     .unwrap();
/// assert!((root.bracket.a - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
pub fn anderson_bjorck<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    near: impl Fn(f64) -> bool,
    bracket: Bracket,
    x_tolerance: f64,
    max_iterations: u32,
) -> Result<Root, RootError<E>> {
    let Bracket { mut a, mut fa, mut b, mut fb } = bracket;
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(RootError::BadInterval { a, b });
    }
    if fa.is_nan() || fb.is_nan() || !near(fa) || near(fb) {
        return Err(RootError::NotBracketed { a, fa, b, fb });
    }
    // The values the secant is drawn through: the ends' values, the
    // retained one scaled down by the Anderson–Björck rule.
    let (mut sa, mut sb) = (fa, fb);
    // Which end moved last: -1 the near end a, +1 the far end b.
    let mut side = 0i32;
    let mut evaluations = 0u32;
    // Widths before the last three steps, for the bisection safeguard
    // (regula falsi may keep one end twice before the scaling moves the other).
    let mut widths = [f64::INFINITY; 3];
    let tol = x_tolerance.max(0.0);
    // The straddling step: a fraction of the tolerance, so that a bracket
    // closed by it is within tolerance with room for rounding.
    let delta = 0.45 * tol;
    for _ in 0..max_iterations {
        let w = b - a;
        if w <= tol {
            return Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::Width });
        }
        let mid = a + 0.5 * w;
        let x = if w > 0.5 * widths[0] {
            // Three steps without halving the bracket: bisect.
            widths = [f64::INFINITY; 3];
            mid
        } else {
            widths = [widths[1], widths[2], w];
            let secant = if sb != sa { b - sb * w / (sb - sa) } else { f64::NAN };
            if secant.is_nan() {
                mid
            } else {
                // Rounding may put it on an end when that end's value is tiny.
                let secant = secant.clamp(a, b);
                if b - secant < delta {
                    // At the far end: step just back across the root estimate.
                    secant - delta
                } else {
                    // Aim a little past the estimate, so that a far-side
                    // point keeps a margin of about δ/2 from the root (an
                    // end value at rounding level could change sign when
                    // the caller re-evaluates it), and a point next to the
                    // near end closes the bracket.
                    secant + 0.5 * delta
                }
            }
        };
        // Rounding can leave the point on an end: bisect; if even the
        // midpoint is not strictly inside, the bracket is as narrow as it gets.
        let x = if x > a && x < b { x } else { mid };
        if !(x > a && x < b) {
            return Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::Width });
        }
        let fx = f(x).map_err(RootError::Function)?;
        evaluations += 1;
        if fx.is_nan() {
            return Err(RootError::NotFinite { x, bracket: Bracket { a, fa, b, fb } });
        }
        if near(fx) {
            if side == -1 {
                let m = 1.0 - fx / sa;
                sb *= if m > 0.0 { m } else { 0.5 };
            } else {
                sb = fb;
            }
            a = x;
            fa = fx;
            sa = fx;
            side = -1;
        } else {
            if side == 1 {
                let m = 1.0 - fx / sb;
                sa *= if m > 0.0 { m } else { 0.5 };
            } else {
                sa = fa;
            }
            b = x;
            fb = fx;
            sb = fx;
            side = 1;
        }
    }
    Ok(Root { bracket: Bracket { a, fa, b, fb }, evaluations, termination: Termination::IterationLimit })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn rising(g: f64) -> bool {
        g <= 0.0
    }

    fn solve(f: impl Fn(f64) -> f64, a: f64, b: f64, s: &IllinoisSettings) -> Result<Root, RootError<Infallible>> {
        let bracket = Bracket { a, fa: f(a), b, fb: f(b) };
        illinois(|x| Ok(f(x)), rising, bracket, s)
    }

    #[test]
    fn linear() {
        let s = IllinoisSettings { x_tolerance: 1e-13, ..IllinoisSettings::default() };
        let r = solve(|x| 3.0 * x - 1.0, 0.0, 2.0, &s).unwrap();
        assert_eq!(r.termination, Termination::Width);
        let Bracket { a, b, fa, fb } = r.bracket;
        assert!((a - 1.0 / 3.0).abs() <= 1e-16 && b > a && b - a <= 1e-13, "{r:?}");
        assert!(fa <= 0.0 && fb > 0.0);
        // The secant lands on the root; as a zero is on the near side, the
        // far end then needs bisections to close in (log₂(2/1e-13) ≈ 44).
        assert!(r.evaluations <= 50, "{r:?}");
    }

    #[test]
    fn cubic() {
        // x³ − 2x − 5 = 0 at x = 2.0945514815423265 (Wallis' equation).
        let root = 2.094_551_481_542_326_5;
        let s = IllinoisSettings { x_tolerance: 1e-13, ..IllinoisSettings::default() };
        let r = solve(|x| x * x * x - 2.0 * x - 5.0, 1.0, 3.0, &s).unwrap();
        assert!(r.bracket.a <= root + 1e-15 && root <= r.bracket.b + 1e-15, "{r:?}");
        assert!((r.bracket.b - root).abs() < 1e-13, "{r:?}");
        assert!(r.evaluations <= 60, "{r:?}");
        // The shooting's rules reach it too.
        let s = IllinoisSettings {
            x_tolerance: 0.0,
            x_relative_tolerance: 1e-15,
            secant_after_halving: false,
            halve_after_bisection: true,
            ..IllinoisSettings::default()
        };
        let r = solve(|x| x * x * x - 2.0 * x - 5.0, 1.0, 3.0, &s).unwrap();
        assert!((r.bracket.b - root).abs() < 1e-13, "{r:?}");
    }

    #[test]
    fn root_at_an_end() {
        // f(a) = 0 exactly is on the near side of a rising crossing: the
        // bracket closes onto a, and b stays strictly on the far side.
        let r = solve(|x| x, 0.0, 1.0, &IllinoisSettings::default()).unwrap();
        assert!(r.bracket.b > 0.0 && r.bracket.b <= 1e-12, "{r:?}");
        assert_eq!(r.bracket.a, 0.0);
        // A root at the far end cannot be bracketed (f(b) = 0 is near).
        assert!(matches!(
            solve(|x| x - 1.0, 0.0, 1.0, &IllinoisSettings::default()),
            Err(RootError::NotBracketed { .. })
        ));
    }

    #[test]
    fn flat_functions() {
        // No sign change at all.
        assert!(matches!(solve(|_| 1.0, 0.0, 1.0, &IllinoisSettings::default()), Err(RootError::NotBracketed { .. })));
        // Almost flat over most of the bracket: the secant stalls, the
        // bisection safeguard and the Illinois rule still converge.
        let f = |x: f64| (x - 0.7).powi(9) + 1e-30 * (x - 0.7);
        let r = solve(f, 0.0, 1.0, &IllinoisSettings::default()).unwrap();
        assert_eq!(r.termination, Termination::Width);
        assert!((r.bracket.b - 0.7).abs() < 1e-12, "{r:?}");
        assert!(r.evaluations < 100, "{r:?}");
        // A step: only bisection can find it.
        let r = solve(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, 1.0, &IllinoisSettings::default()).unwrap();
        assert!((r.bracket.b - 0.3).abs() < 1e-12, "{r:?}");
    }

    #[test]
    fn nan_is_an_error_not_a_panic() {
        let f = |x: f64| if x > 0.25 && x < 0.75 { f64::NAN } else { x - 0.5 };
        let r = solve(f, 0.0, 1.0, &IllinoisSettings::default());
        assert!(matches!(r, Err(RootError::NotFinite { x, .. }) if x == 0.5), "{r:?}");
        assert!(matches!(
            solve(|_| f64::NAN, 0.0, 1.0, &IllinoisSettings::default()),
            Err(RootError::NotBracketed { .. })
        ));
        for (a, b) in [(1.0, 0.0), (0.0, f64::NAN), (f64::NEG_INFINITY, 0.0), (0.5, 0.5)] {
            assert!(matches!(solve(|x| x, a, b, &IllinoisSettings::default()), Err(RootError::BadInterval { .. })));
        }
    }

    #[test]
    fn errors_of_the_function_pass_through() {
        let bracket = Bracket { a: 0.0, fa: -1.0, b: 1.0, fb: 1.0 };
        let r = illinois(
            |x| if x > 0.4 { Err("boom") } else { Ok(x - 0.5) },
            rising,
            bracket,
            &IllinoisSettings::default(),
        );
        assert_eq!(r, Err(RootError::Function("boom")));
    }

    #[test]
    fn residual_and_iteration_limits() {
        let s = IllinoisSettings { f_tolerance: 1e-3, ..IllinoisSettings::default() };
        let r = solve(|x| x - 0.5, 0.0, 1.0, &s).unwrap();
        // The first step bisects onto the root itself.
        assert_eq!((r.termination, r.evaluations), (Termination::Residual, 1));
        let s = IllinoisSettings { max_iterations: 3, x_tolerance: 0.0, ..IllinoisSettings::default() };
        let r = solve(|x| x - 0.123, 0.0, 1.0, &s).unwrap();
        assert_eq!((r.termination, r.evaluations), (Termination::IterationLimit, 3));
        assert!(r.bracket.a <= 0.123 && 0.123 < r.bracket.b);
    }

    #[test]
    fn the_near_predicate_chooses_the_side() {
        // A falling crossing: near is g ≥ 0.
        let f = |x: f64| 0.25 - x;
        let bracket = Bracket { a: 0.0, fa: f(0.0), b: 1.0, fb: f(1.0) };
        let r = illinois(|x| Ok::<_, Infallible>(f(x)), |g| g >= 0.0, bracket, &IllinoisSettings::default()).unwrap();
        assert!(r.bracket.b > 0.25 && r.bracket.b - 0.25 <= 1e-12, "{r:?}");
    }

    fn ab(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<Root, RootError<Infallible>> {
        let bracket = Bracket { a, fa: f(a), b, fb: f(b) };
        anderson_bjorck(|x| Ok(f(x)), rising, bracket, tol, 200)
    }

    #[test]
    fn anderson_bjorck_closes_a_linear_bracket_in_two() {
        for (k, c) in [(3.0, 1.0), (1e-3, 2e-4), (7.0, -0.5)] {
            let f = |x: f64| k * x - c;
            let root = c / k;
            let r = ab(f, -1.0, 2.0, 1e-10).unwrap();
            assert_eq!(r.termination, Termination::Width);
            let Bracket { a, b, fa, fb } = r.bracket;
            assert!(fa <= 0.0 && fb > 0.0 && b - a <= 1e-10, "{r:?}");
            assert!(a <= root + 1e-15 && root <= b + 1e-15, "{r:?}");
            // The secant lands on the root, the straddling step closes the bracket.
            assert!(r.evaluations <= 3, "{r:?}");
        }
    }

    #[test]
    fn anderson_bjorck_is_superlinear_on_smooth_functions() {
        let root = 2.094_551_481_542_326_5;
        let r = ab(|x| x * x * x - 2.0 * x - 5.0, 1.0, 3.0, 1e-13).unwrap();
        assert!(r.bracket.a <= root + 1e-15 && root <= r.bracket.b + 1e-15, "{r:?}");
        assert!(r.evaluations <= 10, "{r:?}");
        let s = IllinoisSettings { x_tolerance: 1e-13, ..IllinoisSettings::default() };
        let old = solve(|x| x * x * x - 2.0 * x - 5.0, 1.0, 3.0, &s).unwrap();
        assert!(old.evaluations >= 2 * r.evaluations, "{old:?} vs {r:?}");
        // Strongly curved: exp and a quarter-period of a sine.
        let r = ab(|x: f64| x.exp() - 10.0, 0.0, 5.0, 1e-12).unwrap();
        assert!((r.bracket.b - 10f64.ln()).abs() < 1e-12 && r.evaluations <= 12, "{r:?}");
        let r = ab(|x: f64| -(x.cos()), 0.0, 3.0, 1e-12).unwrap();
        assert!((r.bracket.b - std::f64::consts::FRAC_PI_2).abs() < 1e-12 && r.evaluations <= 12, "{r:?}");
        // Illinois with the event rules needs several times as many.
        let s = IllinoisSettings { x_tolerance: 1e-12, ..IllinoisSettings::default() };
        let old = solve(|x: f64| x.exp() - 10.0, 0.0, 5.0, &s).unwrap();
        assert!(old.evaluations > r.evaluations, "{old:?} vs {r:?}");
    }

    #[test]
    fn anderson_bjorck_safeguards() {
        // Flat almost everywhere: the bisection safeguard bounds the work.
        let f = |x: f64| (x - 0.7).powi(9) + 1e-30 * (x - 0.7);
        let r = ab(f, 0.0, 1.0, 1e-12).unwrap();
        assert_eq!(r.termination, Termination::Width);
        assert!((r.bracket.b - 0.7).abs() < 1e-12 && r.evaluations < 100, "{r:?}");
        // A step function.
        let r = ab(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, 1.0, 1e-12).unwrap();
        assert!((r.bracket.b - 0.3).abs() < 1e-12 && r.evaluations < 100, "{r:?}");
        // A root at the near end: b closes onto it from the far side.
        let r = ab(|x| x, 0.0, 1.0, 1e-12).unwrap();
        assert!(r.bracket.a == 0.0 && r.bracket.b > 0.0 && r.bracket.b <= 1e-12, "{r:?}");
        // Errors, not panics.
        assert!(matches!(ab(|_| 1.0, 0.0, 1.0, 1e-12), Err(RootError::NotBracketed { .. })));
        assert!(matches!(ab(|x| x, 1.0, 0.0, 1e-12), Err(RootError::BadInterval { .. })));
        let nan = |x: f64| if x > 0.2 && x < 0.8 { f64::NAN } else { x - 0.5 };
        assert!(matches!(ab(nan, 0.0, 1.0, 1e-12), Err(RootError::NotFinite { .. })));
        // The iteration cap ends with a valid bracket.
        let bracket = Bracket { a: 0.0, fa: -(0.123f64.powi(3)), b: 1.0, fb: 0.877f64.powi(3) };
        let r = anderson_bjorck(|x| Ok::<_, Infallible>((x - 0.123).powi(3)), rising, bracket, 0.0, 4).unwrap();
        assert_eq!((r.termination, r.evaluations), (Termination::IterationLimit, 4));
        assert!(r.bracket.a <= 0.123 && 0.123 < r.bracket.b);
    }
}
