//! DOP853: the explicit Runge–Kutta pair of order 8 with error estimators of
//! orders 5 and 3 and a continuous extension of order 7, by Dormand & Prince
//! as given by Hairer, Nørsett & Wanner (*Solving ODEs I*, 2nd ed., §II.10,
//! code DOP853). Twelve stages per step, the thirteenth (at the step's end) is
//! the next step's first (FSAL); the dense output needs three more, spent
//! only on the steps an event is located in or the observer wants. The
//! coefficients are in `dop853_coefficients.rs`.
//!
//! The error norm blends the two estimates as DOP853 does:
//! err = |h|·‖e₅‖² / sqrt(N·(‖e₅‖² + 0.01·‖e₃‖²)), with e_k = Σ E_k,i·k_i scaled
//! by atol + rtol·max(|y₀|, |y₁|), which behaves like an order-8 estimate
//! (exponent 1/8 in the step control).
//!
//! Events, kinks and the observer work as in `dopri5.rs`, on the order-7
//! interpolant.

use super::control::Controller;
use super::dense::{Interpolant, ROWS};
use super::dop853_coefficients::{A, C, D, E3, E5, STAGES, STAGES_DENSE};
use super::dopri5::{initial_step, validate};
use super::events::{finish_step, EventState, LazyDense, Next};
use super::{all_finite, Dense, IntegrateError, Observer, Problem, Settings, Stats, Stop};

/// y + h·Σ_{j<s} a_sj·k_j into `out` (the stage's argument).
#[inline]
fn stage_argument<const N: usize>(y: &[f64; N], h: f64, k: &[[f64; N]; STAGES_DENSE], s: usize, out: &mut [f64; N]) {
    let a = &A[s];
    for i in 0..N {
        let mut acc = 0.0;
        for j in 0..s {
            acc += a[j] * k[j][i];
        }
        out[i] = y[i] + h * acc;
    }
}

/// The blended error norm of DOP853 (see the module text).
fn error_norm<const N: usize>(
    y0: &[f64; N],
    y1: &[f64; N],
    k: &[[f64; N]; STAGES_DENSE],
    h: f64,
    rtol: f64,
    atol: &[f64; N],
) -> f64 {
    let (mut e5, mut e3) = (0.0, 0.0);
    for i in 0..N {
        let (mut s5, mut s3) = (0.0, 0.0);
        for j in 0..STAGES {
            s5 += E5[j] * k[j][i];
            s3 += E3[j] * k[j][i];
        }
        let sc = atol[i] + rtol * y0[i].abs().max(y1[i].abs());
        e5 += (s5 / sc) * (s5 / sc);
        e3 += (s3 / sc) * (s3 / sc);
    }
    let mut deno = e5 + 0.01 * e3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * e5 / (deno * N as f64).sqrt()
}

pub(super) fn dop853<const N: usize, P: Problem<N>>(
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
    let mut k = [[0.0; N]; STAGES_DENSE];
    p.rhs(t, &y, &mut k[0]);
    stats.rhs_evaluations += 1;
    let mut ev = EventState::new(p, t, &y, &k[0], super::event_time_tolerance(s.rtol), stats);
    let mut h = if s.initial_step_s > 0.0 {
        s.initial_step_s.min(s.max_step_s)
    } else {
        initial_step(p, t, t_end - t, &y, &k[0], s, stats, 8.0)
    };
    // Hairer's DOP853 bounds: the step may shrink to a sixth or grow threefold.
    let mut control = Controller::new(8.0, 1.0 / 6.0, 3.0);
    let mut yt = [0.0; N];
    let mut y1 = [0.0; N];
    let mut steps: u64 = 0;
    let mut redo = 0u32;
    let mut dense_buffer = Dense { t0: t, h: 0.0, t_stop: t, kind: Interpolant::Dop853, c: [[0.0; N]; ROWS] };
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
        let t_new = if last { t_end } else { t + h };
        for st in 1..STAGES {
            stage_argument(&y, h, &k, st, &mut yt);
            let ts = if st == STAGES - 1 { t_new } else { t + C[st] * h };
            p.rhs(ts, &yt, &mut k[st]);
        }
        // The order-8 solution (row 12 of A holds its weights).
        stage_argument(&y, h, &k, STAGES, &mut y1);
        stats.rhs_evaluations += STAGES as u64 - 1;
        let en = error_norm(&y, &y1, &k, h, s.rtol, &s.atol);
        if !en.is_finite() || !all_finite(&y1) {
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
        // The FSAL stage (the next step's first); the three extra stages of
        // the dense output only if an event or the observer needs it.
        let mut f_new = [0.0; N];
        p.rhs(t_new, &y1, &mut f_new);
        k[STAGES] = f_new;
        stats.rhs_evaluations += 1;
        let h_next = control.accepted(h, en).min(s.max_step_s);
        let (ya, yb, kk) = (&y, &y1, &mut k);
        let mut complete = |dense: &mut Dense<N>, stats: &mut Stats| {
            let mut yt = [0.0; N];
            for st in STAGES + 1..STAGES_DENSE {
                stage_argument(ya, h, kk, st, &mut yt);
                p.rhs(t + C[st] * h, &yt, &mut kk[st]);
            }
            stats.rhs_evaluations += (STAGES_DENSE - STAGES - 1) as u64;
            for i in 0..N {
                let dy = yb[i] - ya[i];
                let bspl = h * kk[0][i] - dy;
                dense.c[0][i] = ya[i];
                dense.c[1][i] = dy;
                dense.c[2][i] = bspl;
                dense.c[3][i] = dy - h * kk[STAGES][i] - bspl;
                for (r, d) in D.iter().enumerate() {
                    let mut acc = 0.0;
                    for j in 0..STAGES_DENSE {
                        acc += d[j] * kk[j][i];
                    }
                    dense.c[4 + r][i] = h * acc;
                }
            }
        };
        let mut dense = LazyDense::new(&mut dense_buffer, (t, h, t_new), Interpolant::Dop853, &mut complete);
        match finish_step(
            p,
            &mut ev,
            &mut dense,
            (&y1, &f_new),
            (t, h, h_next),
            &mut redo,
            &mut control,
            stats,
            observer,
        )? {
            Next::Redo(short) => {
                h = short;
                continue;
            }
            Next::Stop(stop) => return Ok(stop),
            Next::Advance => {}
        }
        t = t_new;
        y = y1;
        k[0] = f_new;
        if last {
            return Ok(Stop { t, y, event: None, next_step_s: h_next });
        }
        h = h_next;
    }
}
