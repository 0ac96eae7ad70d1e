//! The adaptive Dormand–Prince 5(4) pair with its order-4 dense output
//! (Hairer, Nørsett & Wanner, ODE I, §II.4–6, code DOPRI5): a tableau of the
//! embedded driver in `embedded.rs`. Six new stages per step; the seventh,
//! f at the step's end, is both in the error estimate and the next step's
//! first (FSAL), and the interpolant needs nothing more.

use super::dense::Interpolant;
use super::embedded::Tableau;
use super::{lin, Dense, Settings, Stats, System};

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

fn error_norm<const N: usize>(y0: &[f64; N], y1: &[f64; N], err: &[f64; N], rtol: f64, atol: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sc = atol[i] + rtol * y0[i].abs().max(y1[i].abs());
        let q = err[i] / sc;
        s += q * q;
    }
    (s / N as f64).sqrt()
}

/// The Dormand–Prince 5(4) tableau.
pub(super) struct Dopri5;

/// The stages k1–k6 of a step (k7 is the driver's f1) and the scratch
/// space of the stage arguments and the error estimate.
pub(super) struct Stages<const N: usize> {
    k1: [f64; N],
    k2: [f64; N],
    k3: [f64; N],
    k4: [f64; N],
    k5: [f64; N],
    k6: [f64; N],
    yt: [f64; N],
    err: [f64; N],
}

impl<const N: usize> Tableau<N> for Dopri5 {
    const ORDER: f64 = 5.0;
    const MIN_FACTOR: f64 = 0.2;
    const MAX_FACTOR: f64 = 5.0;
    const KIND: Interpolant = Interpolant::Dopri5;
    type Stages = Stages<N>;

    fn stages() -> Stages<N> {
        let z = [0.0; N];
        Stages { k1: z, k2: z, k3: z, k4: z, k5: z, k6: z, yt: z, err: z }
    }

    #[inline(always)]
    fn first(k: &Stages<N>) -> &[f64; N] {
        &k.k1
    }

    #[inline(always)]
    fn first_mut(k: &mut Stages<N>) -> &mut [f64; N] {
        &mut k.k1
    }

    #[inline(always)]
    fn trial<P: System<N>>(
        p: &P,
        (t, h, t_new): (f64, f64, f64),
        y: &[f64; N],
        k: &mut Stages<N>,
        y1: &mut [f64; N],
        k7: &mut [f64; N],
        s: &Settings<N>,
        stats: &mut Stats,
    ) -> f64 {
        let yt = &mut k.yt;
        lin(y, h, [(A21, &k.k1)], yt);
        p.rhs(t + C2 * h, yt, &mut k.k2);
        lin(y, h, [(A31, &k.k1), (A32, &k.k2)], yt);
        p.rhs(t + C3 * h, yt, &mut k.k3);
        lin(y, h, [(A41, &k.k1), (A42, &k.k2), (A43, &k.k3)], yt);
        p.rhs(t + C4 * h, yt, &mut k.k4);
        lin(y, h, [(A51, &k.k1), (A52, &k.k2), (A53, &k.k3), (A54, &k.k4)], yt);
        p.rhs(t + C5 * h, yt, &mut k.k5);
        lin(y, h, [(A61, &k.k1), (A62, &k.k2), (A63, &k.k3), (A64, &k.k4), (A65, &k.k5)], yt);
        p.rhs(t_new, yt, &mut k.k6);
        lin(y, h, [(A71, &k.k1), (A73, &k.k3), (A74, &k.k4), (A75, &k.k5), (A76, &k.k6)], y1);
        p.rhs(t_new, y1, k7);
        stats.rhs_evaluations += 6;
        let (k1, k3, k4, k5, k6) = (&k.k1, &k.k3, &k.k4, &k.k5, &k.k6);
        for i in 0..N {
            k.err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        error_norm(y, y1, &k.err, s.rtol, &s.atol)
    }

    #[inline(always)]
    fn fsal<P: System<N>>(_: &P, _: f64, _: &[f64; N], _: &mut Stages<N>, _: &mut [f64; N], _: &mut Stats) {
        // k7 = f(t_new, y1) is already in the error estimate.
    }

    #[inline(always)]
    fn complete<P: System<N>>(
        _: &P,
        (_, h): (f64, f64),
        ya: &[f64; N],
        yb: &[f64; N],
        kg: &[f64; N],
        k: &mut Stages<N>,
        dense: &mut Dense<N>,
        _: &mut Stats,
    ) {
        let (ka, kc, kd, ke, kf) = (&k.k1, &k.k3, &k.k4, &k.k5, &k.k6);
        for i in 0..N {
            let ydiff = yb[i] - ya[i];
            let bspl = h * ka[i] - ydiff;
            dense.c[0][i] = ya[i];
            dense.c[1][i] = ydiff;
            dense.c[2][i] = bspl;
            dense.c[3][i] = ydiff - h * kg[i] - bspl;
            dense.c[4][i] = h * (D1 * ka[i] + D3 * kc[i] + D4 * kd[i] + D5 * ke[i] + D6 * kf[i] + D7 * kg[i]);
        }
    }

    #[inline(always)]
    fn advance(k: &mut Stages<N>, k7: &[f64; N]) {
        k.k1 = *k7;
    }
}
