//! The one- and many-dimensional searches (golden section, Nelder–Mead).

/// Points of the coarse 1-D scan.
pub(super) const SCAN_1D: usize = 33;
/// Grid of the gravity turn's scan: trigger × angle.
pub(super) const SCAN_TURN: (usize, usize) = (7, 17);
/// Points of a pitch table's family scan.
pub(super) const SCAN_FAMILY: usize = 25;
/// Golden-section steps at most.
pub(super) const GOLDEN_STEPS: u32 = 60;
/// Scaled width at which the golden-section search stops.
pub(super) const GOLDEN_WIDTH: f64 = 1e-7;

/// Golden-section search for a maximum of `f` on [a, b] (scaled); returns
/// the number of steps taken. `f` returns `None` when no more flights may
/// be flown, which ends the search.
pub(super) fn golden(mut f: impl FnMut(f64) -> Option<f64>, mut a: f64, mut b: f64) -> u32 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (Some(mut fc), Some(mut fd)) = (f(c), f(d)) else { return 0 };
    let mut steps = 0;
    while steps < GOLDEN_STEPS && b - a > GOLDEN_WIDTH {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            let Some(v) = f(c) else { break };
            fc = v;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            let Some(v) = f(d) else { break };
            fd = v;
        }
        steps += 1;
    }
    steps
}

/// Nelder–Mead steps at most (each one to n + 1 flights).
pub(super) const NM_STEPS: u32 = 400;
/// Simplex size (scaled) at which Nelder–Mead stops.
pub(super) const NM_SIZE: f64 = 1e-6;

/// Nelder–Mead for a maximum of `f` from `start` with initial step `step`
/// per coordinate, points clamped to [0, 1]; returns the number of steps.
pub(super) fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> f64, start: &[f64], step: f64, stop: &dyn Fn() -> bool) -> u32 {
    let n = start.len();
    let clamp = |p: Vec<f64>| -> Vec<f64> { p.into_iter().map(|x| x.clamp(0.0, 1.0)).collect() };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let s0 = start.to_vec();
    let f0 = f(&s0);
    simplex.push((s0, f0));
    for i in 0..n {
        let mut p = start.to_vec();
        // Step inward where the start sits on the upper bound.
        p[i] = if p[i] + step <= 1.0 { p[i] + step } else { p[i] - step };
        let p = clamp(p);
        let fp = f(&p);
        simplex.push((p, fp));
    }
    let mut steps = 0;
    // Order best first; ties keep their order (stable sort): deterministic.
    let order = |s: &mut Vec<(Vec<f64>, f64)>| s.sort_by(|a, b| b.1.total_cmp(&a.1));
    while steps < NM_STEPS && !stop() {
        order(&mut simplex);
        let size = simplex[1..]
            .iter()
            .map(|(p, _)| p.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        if size < NM_SIZE {
            break;
        }
        steps += 1;
        let worst = simplex[n].clone();
        let centroid: Vec<f64> =
            (0..n).map(|k| simplex[..n].iter().map(|(p, _)| p[k]).sum::<f64>() / n as f64).collect();
        let along =
            |t: f64| -> Vec<f64> { clamp(centroid.iter().zip(&worst.0).map(|(c, w)| c + t * (c - w)).collect()) };
        let xr = along(1.0);
        let fr = f(&xr);
        if fr > simplex[0].1 {
            let xe = along(2.0);
            let fe = f(&xe);
            simplex[n] = if fe > fr { (xe, fe) } else { (xr, fr) };
        } else if fr > simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr > worst.1 {
                let x = along(0.5);
                let fx = f(&x);
                (x, fx)
            } else {
                let x = along(-0.5);
                let fx = f(&x);
                (x, fx)
            };
            if fc > worst.1.max(fr) {
                simplex[n] = (xc, fc);
            } else {
                // Shrink towards the best.
                let best = simplex[0].0.clone();
                for item in simplex.iter_mut().skip(1) {
                    let p = clamp(best.iter().zip(&item.0).map(|(b, x)| b + 0.5 * (x - b)).collect());
                    let fp = f(&p);
                    *item = (p, fp);
                }
            }
        }
    }
    steps
}
