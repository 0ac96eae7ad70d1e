//! The one driver of the adaptive embedded explicit Runge–Kutta methods:
//! the step loop (step-size control, rejection, the last step onto t_end),
//! the first-same-as-last stage, the lazily completed dense output, events
//! and kinks, for any [`Tableau`]. Dormand–Prince 5(4) (`dopri5.rs`) and
//! DOP853 (`dop853.rs`) are two tableaus of it.
//!
//! The tableau is a type parameter with associated constants, so each
//! method gets its own monomorphised copy of the loop: no dynamic dispatch
//! and no indirection in the step, the stages are the tableau's own code
//! (summed in the order it gives, so the results are those of the two
//! hand-written loops this driver replaced, to the bit).
//!
//! Also here: the settings check and the starting-step heuristic of
//! Hairer, Nørsett & Wanner (ODE I, §II.4), which every tableau shares.

use super::control::Controller;
use super::dense::{Interpolant, ROWS};
use super::events::{finish_step, EventState, LazyDense, Next};
use super::{all_finite, Dense, IntegrateError, Observer, Settings, Stats, Stop, System};

/// An embedded explicit Runge–Kutta pair with FSAL and a dense output: what
/// the [`solve_embedded`] driver asks of a method.
pub(super) trait Tableau<const N: usize> {
    /// Order of the step-control error estimate plus one (the `k` of
    /// h·(1/err)^(1/k)); also the order the starting step is chosen for.
    const ORDER: f64;
    /// Bounds of the step factor after an accepted step.
    const MIN_FACTOR: f64;
    const MAX_FACTOR: f64;
    /// The interpolant [`Tableau::complete`] fills in.
    const KIND: Interpolant;
    /// The stages of one step (and any scratch space the tableau needs),
    /// allocated once per solution.
    type Stages;

    /// Zeroed stages.
    fn stages() -> Self::Stages;
    /// The first stage, f(t, y) at the step's start.
    fn first(k: &Self::Stages) -> &[f64; N];
    /// The first stage, to be written.
    fn first_mut(k: &mut Self::Stages) -> &mut [f64; N];
    /// One trial step of length `h` from (t, y) to `t_new` (`step` = (t, h, t_new)): the stages into
    /// `k`, the solution into `y1`, and, if the tableau's error estimate
    /// needs it, f(t_new, y1) into `f1`. Counts its evaluations; returns the
    /// scaled error norm (accepted when ≤ 1).
    #[allow(clippy::too_many_arguments)]
    fn trial<P: System<N>>(
        p: &P,
        step: (f64, f64, f64),
        y: &[f64; N],
        k: &mut Self::Stages,
        y1: &mut [f64; N],
        f1: &mut [f64; N],
        s: &Settings<N>,
        stats: &mut Stats,
    ) -> f64;
    /// After the trial is accepted: make `f1` = f(t_new, y1), the next
    /// step's first stage, if [`Tableau::trial`] did not.
    fn fsal<P: System<N>>(p: &P, t_new: f64, y1: &[f64; N], k: &mut Self::Stages, f1: &mut [f64; N], stats: &mut Stats);
    /// The coefficients of the interpolant of the accepted `step` = (t, h) (and the
    /// evaluations they need beyond the step's own, counted).
    #[allow(clippy::too_many_arguments)]
    fn complete<P: System<N>>(
        p: &P,
        step: (f64, f64),
        y: &[f64; N],
        y1: &[f64; N],
        f1: &[f64; N],
        k: &mut Self::Stages,
        dense: &mut Dense<N>,
        stats: &mut Stats,
    );
    /// The step is taken: `f1` becomes the first stage.
    fn advance(k: &mut Self::Stages, f1: &[f64; N]);
}

/// The settings an adaptive method needs, checked.
pub(super) fn validate<const N: usize>(s: &Settings<N>) -> Result<(), IntegrateError> {
    if !(s.rtol.is_finite() && s.rtol > 0.0) {
        return Err(IntegrateError::BadSettings { what: "rtol", value: s.rtol });
    }
    if let Some(a) = s.atol.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
        return Err(IntegrateError::BadSettings { what: "atol", value: *a });
    }
    if s.max_step_s.is_nan() || s.max_step_s <= 0.0 {
        return Err(IntegrateError::BadSettings { what: "max_step_s", value: s.max_step_s });
    }
    Ok(())
}

/// The first step of an adaptive method of order `order` (one extra
/// right-hand-side evaluation).
#[allow(clippy::too_many_arguments)]
pub(super) fn initial_step<const N: usize, P: System<N>>(
    p: &P,
    t0: f64,
    span: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    s: &Settings<N>,
    stats: &mut Stats,
    order: f64,
) -> f64 {
    // Hairer, Nørsett & Wanner, §II.4, "Starting step size".
    let mut d0 = 0.0;
    let mut d1 = 0.0;
    for i in 0..N {
        let sc = s.atol[i] + s.rtol * y0[i].abs();
        d0 += (y0[i] / sc).powi(2);
        d1 += (f0[i] / sc).powi(2);
    }
    d0 = (d0 / N as f64).sqrt();
    d1 = (d1 / N as f64).sqrt();
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    // Norms can overflow when a component's tolerance is tiny next to its
    // derivative: fall back to a small fraction of the interval.
    let h0 = if h0.is_finite() && h0 > 0.0 { h0 } else { 1e-6 * span };
    let h0 = h0.min(s.max_step_s).min(span);
    let mut y1 = [0.0; N];
    for i in 0..N {
        y1[i] = y0[i] + h0 * f0[i];
    }
    let mut f1 = [0.0; N];
    p.rhs(t0 + h0, &y1, &mut f1);
    stats.rhs_evaluations += 1;
    let mut d2 = 0.0;
    for i in 0..N {
        let sc = s.atol[i] + s.rtol * y0[i].abs();
        d2 += ((f1[i] - f0[i]) / sc).powi(2);
    }
    d2 = (d2 / N as f64).sqrt() / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(1.0 / order) };
    let h = (100.0 * h0).min(h1).min(s.max_step_s);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        h0
    }
}

/// Integrate with the adaptive method of tableau `T` from (t0, y0) toward
/// `t_end`, stopping at the first event (see [`super::solve`]).
pub(super) fn solve_embedded<T: Tableau<N>, const N: usize, P: System<N>>(
    p: &P,
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    s: &Settings<N>,
    stats: &mut Stats,
    observer: &mut dyn Observer<N>,
) -> Result<Stop<N>, IntegrateError> {
    validate(s)?;
    let mut t = t0;
    let mut y = *y0;
    let mut k = T::stages();
    p.rhs(t, &y, T::first_mut(&mut k));
    stats.rhs_evaluations += 1;
    let mut ev = EventState::new(p, t, &y, T::first(&k), super::event_time_tolerance(s.rtol), stats);
    let mut h = if s.initial_step_s > 0.0 {
        s.initial_step_s.min(s.max_step_s)
    } else {
        initial_step(p, t, t_end - t, &y, T::first(&k), s, stats, T::ORDER)
    };
    let mut control = Controller::new(T::ORDER, T::MIN_FACTOR, T::MAX_FACTOR);
    let (mut y1, mut f1) = ([0.0; N], [0.0; N]);
    let mut steps: u64 = 0;
    let mut redo = 0u32;
    let mut dense_buffer = Dense { t0: t, h: 0.0, t_stop: t, kind: T::KIND, c: [[0.0; N]; ROWS] };
    loop {
        if steps >= s.max_steps {
            return Err(IntegrateError::TooManySteps { t_s: t, max_steps: s.max_steps });
        }
        steps += 1;
        let last = t + h * 1.0001 >= t_end;
        if last {
            h = t_end - t;
        }
        if h <= 8.0 * f64::EPSILON * t.abs().max(1.0) && !last {
            return Err(IntegrateError::StepSizeUnderflow { t_s: t });
        }
        // A known kink ahead within the step: end the step on it (a kink
        // within a few ulps is stepped over; it cannot be stepped to). The
        // step is only ever shortened: stretched to a kink just beyond it,
        // a step redone to end just past an event's kink would reach
        // across that kink again.
        let kink = p.next_kink_after(t);
        let on_kink = kink <= t + h && kink < t_end && kink - t > 64.0 * f64::EPSILON * t.abs().max(1.0);
        if on_kink {
            h = kink - t;
        }
        let last = last && !on_kink;
        let t_new = if last {
            t_end
        } else if on_kink {
            kink
        } else {
            t + h
        };
        let en = T::trial(p, (t, h, t_new), &y, &mut k, &mut y1, &mut f1, s, stats);
        if !en.is_finite() || !all_finite(&y1) {
            // Try a much smaller step before giving up.
            stats.rejected_steps += 1;
            h = control.failed(h);
            if h <= 8.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(IntegrateError::NonFinite { t_s: t });
            }
            continue;
        }
        if en > 1.0 {
            stats.rejected_steps += 1;
            h = control.rejected(h, en);
            continue;
        }
        stats.accepted_steps += 1;
        // The FSAL stage (the next step's first); the dense output's extra
        // stages, if any, only if an event or the observer needs it.
        T::fsal(p, t_new, &y1, &mut k, &mut f1, stats);
        let h_next = control.accepted(h, en).min(s.max_step_s);
        let (ya, yb, fb, kk) = (&y, &y1, &f1, &mut k);
        let mut complete =
            |dense: &mut Dense<N>, stats: &mut Stats| T::complete(p, (t, h), ya, yb, fb, kk, dense, stats);
        let mut dense = LazyDense::new(&mut dense_buffer, (t, h, t_new), T::KIND, &mut complete);
        // The events are checked once per step: a redone step leaves the
        // accepted values as they were.
        match finish_step(p, &mut ev, &mut dense, (&y1, &f1), (t, h, h_next), &mut redo, &mut control, stats, observer)?
        {
            Next::Redo(short) => {
                h = short;
                continue;
            }
            Next::Stop(stop) => return Ok(stop),
            Next::Advance => {}
        }
        t = t_new;
        y = y1;
        T::advance(&mut k, &f1);
        if last {
            return Ok(Stop { t, y, event: None, next_step_s: h_next });
        }
        h = h_next;
    }
}
