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
//! A tableau of the embedded driver in `embedded.rs`: events, kinks and the
//! observer work as for `dopri5.rs`, on the order-7 interpolant.

use super::dense::Interpolant;
use super::dop853_coefficients::{A, C, D, E3, E5, STAGES, STAGES_DENSE};
use super::embedded::Tableau;
use super::{Dense, Settings, Stats, System};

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

/// The DOP853 tableau.
pub(super) struct Dop853;

/// The stages of a step, the FSAL one and the dense output's three extra
/// ones, and the scratch space of a stage argument.
pub(super) struct Stages<const N: usize> {
    k: [[f64; N]; STAGES_DENSE],
    yt: [f64; N],
}

impl<const N: usize> Tableau<N> for Dop853 {
    const ORDER: f64 = 8.0;
    // Hairer's DOP853 bounds: the step may shrink to a sixth or grow threefold.
    const MIN_FACTOR: f64 = 1.0 / 6.0;
    const MAX_FACTOR: f64 = 3.0;
    const KIND: Interpolant = Interpolant::Dop853;
    type Stages = Stages<N>;

    fn stages() -> Stages<N> {
        Stages { k: [[0.0; N]; STAGES_DENSE], yt: [0.0; N] }
    }

    #[inline(always)]
    fn first(k: &Stages<N>) -> &[f64; N] {
        &k.k[0]
    }

    #[inline(always)]
    fn first_mut(k: &mut Stages<N>) -> &mut [f64; N] {
        &mut k.k[0]
    }

    #[inline(always)]
    fn trial<P: System<N>>(
        p: &P,
        (t, h, t_new): (f64, f64, f64),
        y: &[f64; N],
        k: &mut Stages<N>,
        y1: &mut [f64; N],
        _: &mut [f64; N],
        s: &Settings<N>,
        stats: &mut Stats,
    ) -> f64 {
        let (k, yt) = (&mut k.k, &mut k.yt);
        for st in 1..STAGES {
            stage_argument(y, h, k, st, yt);
            let ts = if st == STAGES - 1 { t_new } else { t + C[st] * h };
            p.rhs(ts, yt, &mut k[st]);
        }
        // The order-8 solution (row 12 of A holds its weights).
        stage_argument(y, h, k, STAGES, y1);
        stats.rhs_evaluations += STAGES as u64 - 1;
        error_norm(y, y1, k, h, s.rtol, &s.atol)
    }

    #[inline(always)]
    fn fsal<P: System<N>>(p: &P, t_new: f64, y1: &[f64; N], k: &mut Stages<N>, f1: &mut [f64; N], stats: &mut Stats) {
        p.rhs(t_new, y1, f1);
        k.k[STAGES] = *f1;
        stats.rhs_evaluations += 1;
    }

    /// The three extra stages of the order-7 interpolant, then its rows.
    #[inline(always)]
    fn complete<P: System<N>>(
        p: &P,
        (t, h): (f64, f64),
        ya: &[f64; N],
        yb: &[f64; N],
        _: &[f64; N],
        k: &mut Stages<N>,
        dense: &mut Dense<N>,
        stats: &mut Stats,
    ) {
        let kk = &mut k.k;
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
    }

    #[inline(always)]
    fn advance(k: &mut Stages<N>, f1: &[f64; N]) {
        k.k[0] = *f1;
    }
}
