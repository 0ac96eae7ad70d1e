//! Event bookkeeping over the root finder: the event values at the last
//! accepted point (as many as the problem has, sized once per solve), sign
//! changes in the requested direction, and their location on the dense output
//! by [`crate::roots::anderson_bjorck`].

use super::control::Controller;
use super::{Dense, Direction, IntegrateError, Observer, Problem, Stats, Stop};
use crate::roots::{self, Bracket, RootError};

/// The event values g_i at the last accepted point, with scratch space for
/// the next: allocated once per [`super::solve`] call, never per step.
pub(super) struct EventState {
    /// g_i at the last accepted point.
    pub(super) g: Vec<f64>,
    /// g_i at the end of the step being checked.
    pub(super) g_new: Vec<f64>,
    /// Tolerance on the located times, s.
    pub(super) time_tolerance_s: f64,
}

impl EventState {
    pub(super) fn new<const N: usize, P: Problem<N>>(
        p: &P,
        t: f64,
        y: &[f64; N],
        dy: &[f64; N],
        time_tolerance_s: f64,
        stats: &mut Stats,
    ) -> EventState {
        let n = p.event_count();
        let g: Vec<f64> = (0..n).map(|i| p.event_with_derivative(i, t, y, dy)).collect();
        stats.event_evaluations += n as u64;
        EventState { g, g_new: vec![0.0; n], time_tolerance_s }
    }

    /// Number of event functions.
    pub(super) fn n(&self) -> usize {
        self.g.len()
    }

    /// Evaluate every event function at (t, y), where f(t, y) = `dy`, into `g_new`.
    pub(super) fn evaluate_new<const N: usize, P: Problem<N>>(
        &mut self,
        p: &P,
        t: f64,
        y: &[f64; N],
        dy: &[f64; N],
        stats: &mut Stats,
    ) {
        for (i, gn) in self.g_new.iter_mut().enumerate() {
            *gn = p.event_with_derivative(i, t, y, dy);
        }
        stats.event_evaluations += self.g_new.len() as u64;
    }

    /// Make the values in `g_new` the accepted ones.
    pub(super) fn advance(&mut self) {
        std::mem::swap(&mut self.g, &mut self.g_new);
    }
}

/// Whether g went from `a` to `b` across zero in direction `dir`: rising is
/// from ≤ 0 to > 0, falling from ≥ 0 to < 0. A function that starts a step at
/// exactly zero (a segment that begins on the ground, say) is therefore seen
/// leaving it, and the located point is always strictly past the crossing, so
/// the next segment never starts on it.
pub(super) fn crossing(dir: Direction, a: f64, b: f64) -> Option<bool> {
    let rising = a <= 0.0 && b > 0.0;
    let falling = a >= 0.0 && b < 0.0;
    match dir {
        Direction::Rising if rising => Some(true),
        Direction::Falling if falling => Some(false),
        Direction::Either if rising || falling => Some(rising),
        _ => None,
    }
}

/// Largest number of event-function evaluations per location.
pub(super) const LOCATE_MAX_ITERATIONS: u32 = 200;

/// Locate a crossing of `g` in the bracket to the absolute tolerance `tol`
/// (Anderson–Björck with straddling steps; see [`crate::roots`]).
pub(super) fn find<E>(
    g: impl FnMut(f64) -> Result<f64, E>,
    rising: bool,
    bracket: Bracket,
    tol: f64,
) -> Result<roots::Root, RootError<E>> {
    roots::anderson_bjorck(g, near_side(rising), bracket, tol, LOCATE_MAX_ITERATIONS)
}

/// Which values lie on the near side of a crossing (`rising`: g ≤ 0).
pub(super) fn near_side(rising: bool) -> impl Fn(f64) -> bool {
    move |g: f64| if rising { g <= 0.0 } else { g >= 0.0 }
}

/// The located time from the root finder's answer: the far end of the final
/// bracket (strictly past the crossing). A NaN event value inside the step is
/// an error; a bracket that is not one (impossible after [`crossing`]) keeps
/// the step's end, where the crossing is known to have happened.
pub(super) fn far_end<E>(
    result: Result<roots::Root, RootError<E>>,
    index: usize,
    t_step: f64,
    b: f64,
) -> Result<f64, IntegrateError> {
    match result {
        Ok(root) => Ok(root.bracket.b),
        Err(RootError::NotFinite { .. }) => Err(IntegrateError::EventNotFinite { index, t_s: t_step }),
        Err(_) => Ok(b),
    }
}

/// Locate the crossing of event `index` within the step described by `dense`,
/// knowing g(a) = ga is on the near side and g(b) = gb strictly on the far side
/// (`rising`: near is g ≤ 0, far g > 0). Returns a time on the far side within
/// `time_tolerance_s` of the crossing.
#[allow(clippy::too_many_arguments)]
fn locate<const N: usize, P: Problem<N>>(
    p: &P,
    index: usize,
    dense: &Dense<N>,
    rising: bool,
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
    time_tolerance_s: f64,
    stats: &mut Stats,
) -> Result<f64, IntegrateError> {
    let mut y = [0.0; N];
    let tol = time_tolerance_s + 4.0 * f64::EPSILON * b.abs().max(a.abs());
    let g = |t: f64| {
        dense.eval(t, &mut y);
        stats.event_evaluations += 1;
        Ok::<f64, std::convert::Infallible>(p.event(index, t, &y))
    };
    let result = find(g, rising, Bracket { a, fa: ga, b, fb: gb }, tol);
    far_end(result, index, a, b)
}

/// Completes an accepted step's interpolant: the evaluations it needs
/// beyond the step's own (counted into the [`Stats`]) and its coefficients.
pub(super) type Completion<'a, const N: usize> = &'a mut dyn FnMut(&mut Dense<N>, &mut Stats);

/// An accepted step's interpolant, completed on first use. DOP853's needs
/// three more right-hand-side evaluations per step: they are spent only on
/// the steps an event is located in or the observer wants, not on every step
/// of a flight nobody records.
pub(super) struct LazyDense<'a, 'd, const N: usize> {
    /// The interpolant: its span at once, its coefficients once completed
    /// (a buffer that lives for the whole solution, not one per step).
    dense: &'d mut Dense<N>,
    complete: Option<Completion<'a, N>>,
}

impl<'a, 'd, const N: usize> LazyDense<'a, 'd, N> {
    /// The interpolant over [t0, t0 + h] (ending at `t_stop`) of `kind`, in
    /// `buffer`, whose coefficients `complete` fills in when first needed.
    pub(super) fn new(
        buffer: &'d mut Dense<N>,
        (t0, h, t_stop): (f64, f64, f64),
        kind: super::dense::Interpolant,
        complete: Completion<'a, N>,
    ) -> Self {
        buffer.t0 = t0;
        buffer.h = h;
        buffer.t_stop = t_stop;
        buffer.kind = kind;
        LazyDense { dense: buffer, complete: Some(complete) }
    }

    /// The complete interpolant.
    pub(super) fn get(&mut self, stats: &mut Stats) -> &mut Dense<N> {
        if let Some(complete) = self.complete.take() {
            complete(self.dense, stats);
        }
        self.dense
    }
}

/// Check events over a step; return the earliest triggered (index, time).
/// The values at the step's end are left in `g_new`: [`EventState::advance`]
/// makes them the accepted ones once the step is taken (so each step
/// evaluates every event function once, and its end values start the next).
/// The interpolant is completed only when a crossing is to be located.
pub(super) fn check_events<const N: usize, P: Problem<N>>(
    p: &P,
    ev: &mut EventState,
    dense: &mut LazyDense<N>,
    (y1, f1): (&[f64; N], &[f64; N]),
    stats: &mut Stats,
) -> Result<Option<(usize, f64)>, IntegrateError> {
    let t0 = dense.dense.t_start();
    let t1 = dense.dense.t_end();
    let mut best: Option<(usize, f64)> = None;
    ev.evaluate_new(p, t1, y1, f1, stats);
    for i in 0..ev.n() {
        let (g_old, g_now) = (ev.g[i], ev.g_new[i]);
        if let Some(rising) = crossing(p.event_direction(i), g_old, g_now) {
            let d = dense.get(stats);
            let t = locate(p, i, d, rising, t0, g_old, t1, g_now, ev.time_tolerance_s, stats)?;
            if best.is_none_or(|(_, tb)| t < tb) {
                best = Some((i, t));
            }
        }
    }
    Ok(best)
}

/// After an accepted step whose events `hit` were checked by
/// [`check_events`]: make the step's end values the accepted ones, show the
/// step (cut at an event) to the observer if it wants it, and return the
/// stop if an event ends the solution.
pub(super) fn accept<const N: usize>(
    ev: &mut EventState,
    hit: Option<(usize, f64)>,
    dense: &mut LazyDense<N>,
    y1: &[f64; N],
    next_step_s: f64,
    observer: &mut dyn Observer<N>,
    stats: &mut Stats,
) -> Option<Stop<N>> {
    ev.advance();
    let t_new = dense.dense.t_stop;
    let stop = hit.map(|(index, te)| {
        let mut y = *y1;
        if te < t_new {
            let d = dense.get(stats);
            d.eval(te, &mut y);
            d.t_stop = te;
        }
        Stop { t: te.min(t_new), y, event: Some(index), next_step_s }
    });
    if observer.wants(dense.dense.t_start(), dense.dense.t_end()) {
        observer.step(dense.get(stats));
    }
    stop
}

/// Where an accepted step of a dense-output method goes next.
pub(super) enum Next<const N: usize> {
    /// Redo the step with this length: it ends just past a kink.
    Redo(f64),
    /// An event ends the solution here.
    Stop(Stop<N>),
    /// Take the step and go on.
    Advance,
}

/// Largest number of times in a row a step is redone to end past a kink.
const MAX_KINK_REDOS: u32 = 6;

/// The shared end of an accepted step (dopri5, dop853): check the events
/// once; a kink inside the step is redone to end just past it (at most
/// [`MAX_KINK_REDOS`] times in a row), so the interpolant it is located on
/// does not straddle it; otherwise [`accept`] the step.
#[allow(clippy::too_many_arguments)]
pub(super) fn finish_step<const N: usize, P: Problem<N>>(
    p: &P,
    ev: &mut EventState,
    dense: &mut LazyDense<N>,
    (y1, f1): (&[f64; N], &[f64; N]),
    (t, h, h_next): (f64, f64, f64),
    redo: &mut u32,
    control: &mut Controller,
    stats: &mut Stats,
    observer: &mut dyn Observer<N>,
) -> Result<Next<N>, IntegrateError> {
    let hit = check_events(p, ev, dense, (y1, f1), stats)?;
    if let Some((index, te)) = hit {
        let short = te - t;
        if *redo < MAX_KINK_REDOS && p.event_is_kink(index) && short < 0.9 * h && short > 1e-9 * h.max(1e-9) {
            control.redone();
            *redo += 1;
            stats.rejected_steps += 1;
            return Ok(Next::Redo(short * 1.000_001 + 4.0 * f64::EPSILON * t.abs().max(1.0)));
        }
    }
    *redo = 0;
    Ok(match accept(ev, hit, dense, y1, h_next, observer, stats) {
        Some(stop) => Next::Stop(stop),
        None => Next::Advance,
    })
}
