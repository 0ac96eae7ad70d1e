//! The adaptive Dormand–Prince 5(4) pair with its order-4 dense output and
//! the starting-step heuristic (Hairer, Nørsett & Wanner, ODE I, §II.4–6).

use super::control::Controller;
use super::dense::{Interpolant, ROWS};
use super::events::{finish_step, EventState, LazyDense, Next};
use super::{all_finite, lin, Dense, IntegrateError, Observer, Problem, Settings, Stats, Stop};

// Dormand–Prince 5(4) coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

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

fn error_norm<const N: usize>(y0: &[f64; N], y1: &[f64; N], err: &[f64; N], rtol: f64, atol: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sc = atol[i] + rtol * y0[i].abs().max(y1[i].abs());
        let q = err[i] / sc;
        s += q * q;
    }
    (s / N as f64).sqrt()
}
/// The first step of an adaptive method of order `order` (one extra
/// right-hand-side evaluation).
#[allow(clippy::too_many_arguments)]
pub(super) fn initial_step<const N: usize, P: Problem<N>>(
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

pub(super) fn dopri5<const N: usize, P: Problem<N>>(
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
    let mut k1 = [0.0; N];
    p.rhs(t, &y, &mut k1);
    stats.rhs_evaluations += 1;
    let mut ev = EventState::new(p, t, &y, &k1, super::event_time_tolerance(s.rtol), stats);
    let mut h = if s.initial_step_s > 0.0 {
        s.initial_step_s.min(s.max_step_s)
    } else {
        initial_step(p, t, t_end - t, &y, &k1, s, stats, 5.0)
    };
    let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let mut yt = [0.0; N];
    let mut y1 = [0.0; N];
    let mut err = [0.0; N];
    let mut steps: u64 = 0;
    let mut control = Controller::new(5.0, 0.2, 5.0);
    let mut redo = 0u32;
    let mut dense_buffer = Dense { t0: t, h: 0.0, t_stop: t, kind: Interpolant::Dopri5, c: [[0.0; N]; ROWS] };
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
        lin(&y, h, [(A21, &k1)], &mut yt);
        p.rhs(t + C2 * h, &yt, &mut k2);
        lin(&y, h, [(A31, &k1), (A32, &k2)], &mut yt);
        p.rhs(t + C3 * h, &yt, &mut k3);
        lin(&y, h, [(A41, &k1), (A42, &k2), (A43, &k3)], &mut yt);
        p.rhs(t + C4 * h, &yt, &mut k4);
        lin(&y, h, [(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)], &mut yt);
        p.rhs(t + C5 * h, &yt, &mut k5);
        lin(&y, h, [(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)], &mut yt);
        let t_new = if last { t_end } else { t + h };
        p.rhs(t_new, &yt, &mut k6);
        lin(&y, h, [(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)], &mut y1);
        p.rhs(t_new, &y1, &mut k7);
        stats.rhs_evaluations += 6;
        for i in 0..N {
            err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        let en = error_norm(&y, &y1, &err, s.rtol, &s.atol);
        if !en.is_finite() || !all_finite(&y1) {
            // Try a much smaller step before giving up.
            stats.rejected_steps += 1;
            h = control.failed(h);
            if h <= 8.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(IntegrateError::NonFinite { t_s: t });
            }
            continue;
        }
        if en <= 1.0 {
            stats.accepted_steps += 1;
            let (ya, yb, ka, kc, kd, ke, kf, kg) = (&y, &y1, &k1, &k3, &k4, &k5, &k6, &k7);
            let mut complete = |dense: &mut Dense<N>, _: &mut Stats| {
                for i in 0..N {
                    let ydiff = yb[i] - ya[i];
                    let bspl = h * ka[i] - ydiff;
                    dense.c[0][i] = ya[i];
                    dense.c[1][i] = ydiff;
                    dense.c[2][i] = bspl;
                    dense.c[3][i] = ydiff - h * kg[i] - bspl;
                    dense.c[4][i] = h * (D1 * ka[i] + D3 * kc[i] + D4 * kd[i] + D5 * ke[i] + D6 * kf[i] + D7 * kg[i]);
                }
            };
            let mut dense = LazyDense::new(&mut dense_buffer, (t, h, t_new), Interpolant::Dopri5, &mut complete);
            let h_next = control.accepted(h, en).min(s.max_step_s);
            // The events are checked once per step: a redone step leaves the
            // accepted values as they were.
            match finish_step(
                p,
                &mut ev,
                &mut dense,
                (&y1, &k7),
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
            k1 = k7;
            if last {
                return Ok(Stop { t, y, event: None, next_step_s: h_next });
            }
            h = h_next;
        } else {
            stats.rejected_steps += 1;
            h = control.rejected(h, en);
        }
    }
}
