//! A small dense SQP for equality and inequality constraints and bounds: the elastic QP
//! subproblem (`qp.rs`), a damped BFGS approximation of the Lagrangian's
//! Hessian (Powell's damping, Nocedal & Wright §18.3, procedure 18.2), the ℓ1
//! merit function with a backtracking (Armijo) line search (§18.4, §18.5) and
//! a box on each step (a trust region in the variables' own scale). A
//! subproblem the interior point cannot solve is retried with a fresh
//! curvature and a smaller box, then rescaled (`qp::solve_rescaled`); a
//! problem whose constraints are out of reach ends at a local minimum of
//! their violation ([`SqpEnd::Infeasible`]) instead of running out of
//! iterations. Gradients
//! by forward finite differences, their columns on worker threads: each
//! column is the same computation whichever thread makes it, so the result
//! does not depend on the thread count.

use super::qp::{solve as solve_qp, solve_rescaled, Subproblem};

/// A problem: minimise f(x) subject to c(x) = 0 (the first constraints),
/// c(x) ≤ 0 (the last [`Nlp::inequalities`]) and lower ≤ x ≤ upper.
pub trait Nlp: Sync {
    /// How many of the last constraints are inequalities c ≤ 0 (none by default).
    fn inequalities(&self) -> usize {
        0
    }
    /// Why an evaluation failed.
    type Error: Send;
    /// Lower bounds, one per variable.
    fn lower(&self) -> &[f64];
    /// Upper bounds, one per variable.
    fn upper(&self) -> &[f64];
    /// The objective and the constraints at `x`.
    fn evaluate(&self, x: &[f64]) -> Result<Point, Self::Error>;
}

/// The objective and the constraints at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// f(x).
    pub objective: f64,
    /// c(x).
    pub constraints: Vec<f64>,
}

/// Settings of the SQP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqpSettings {
    /// Largest number of iterations.
    pub max_iterations: usize,
    /// Converged when every |cᵢ| is at most this…
    pub constraint_tol: f64,
    /// …and the QP step's largest component at most this.
    pub step_tol: f64,
    /// Forward-difference step, in the variables' units.
    pub fd_step: f64,
    /// The box on each step, at first, in the variables' units.
    pub trust: f64,
    /// Worker threads for the difference columns (1: none).
    pub threads: usize,
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings { max_iterations: 100, constraint_tol: 1e-9, step_tol: 1e-7, fd_step: 1e-7, trust: 1.0, threads: 2 }
    }
}

/// How the iteration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SqpEnd {
    /// The constraints met and the step negligible.
    Converged,
    /// The iteration limit.
    MaxIterations,
    /// No step along the QP's direction decreased the merit function.
    LineSearch,
    /// The QP subproblem had no solution.
    Subproblem,
    /// The constraints cannot be met from here: with the merit's weight
    /// at its cap (the merit is then the violation, in effect), the
    /// violation stopped falling for [`STALLED_ITERATIONS`] iterations — a
    /// local minimum of the violation, the nearest the iteration gets to
    /// the constraints (Nocedal & Wright §18.5, the elastic mode's answer
    /// to an infeasible problem).
    Infeasible,
}

impl SqpEnd {
    /// Its name in the JSON documents (an identifier, not prose).
    pub fn key(self) -> &'static str {
        match self {
            SqpEnd::Converged => "converged",
            SqpEnd::MaxIterations => "max-iterations",
            SqpEnd::LineSearch => "line-search",
            SqpEnd::Subproblem => "subproblem",
            SqpEnd::Infeasible => "infeasible",
        }
    }
}

/// The SQP's result.
#[derive(Debug, Clone, PartialEq)]
pub struct SqpResult {
    /// The last accepted point.
    pub x: Vec<f64>,
    /// f and c there.
    pub point: Point,
    /// Iterations made.
    pub iterations: usize,
    /// Evaluations of the problem (line search and differences).
    pub evaluations: usize,
    /// Why it stopped.
    pub end: SqpEnd,
}

/// One difference column: ∂f/∂xⱼ and ∂c/∂xⱼ.
type Column<E> = Result<(f64, Vec<f64>), E>;

/// The gradient (n) and Jacobian (m × n, row-major) at `x` by forward
/// differences; a step that would leave the box is taken backwards.
fn differences<P: Nlp>(p: &P, x: &[f64], at: &Point, s: &SqpSettings) -> Result<(Vec<f64>, Vec<f64>), P::Error> {
    let n = x.len();
    let m = at.constraints.len();
    let column = |j: usize| -> Column<P::Error> {
        let mut xp = x.to_vec();
        let h = if x[j] + s.fd_step <= p.upper()[j] { s.fd_step } else { -s.fd_step };
        xp[j] += h;
        let q = p.evaluate(&xp)?;
        let dc = q.constraints.iter().zip(&at.constraints).map(|(a, b)| (a - b) / h).collect();
        Ok(((q.objective - at.objective) / h, dc))
    };
    let columns: Vec<usize> = (0..n).collect();
    let cols = crate::studies::parallel::map(&columns, s.threads, |&j| column(j));
    let mut g = vec![0.0; n];
    let mut jac = vec![0.0; m * n];
    for (j, c) in cols.into_iter().enumerate() {
        let (gj, dc) = c?;
        g[j] = gj;
        for i in 0..m.min(dc.len()) {
            jac[i * n + j] = dc[i];
        }
    }
    Ok((g, jac))
}

/// The largest weight of the constraints in the ℓ1 merit function (the
/// problems here are scaled: objective and constraints of order 1).
const MAX_MERIT_WEIGHT: f64 = 1e6;

/// Iterations without a 0.1 % fall of the violation, the merit's weight at
/// its cap, after which the constraints count as out of reach
/// ([`SqpEnd::Infeasible`]).
pub const STALLED_ITERATIONS: usize = 12;

/// The largest violation (as [`violation`]) below which a stall is not
/// taken for infeasibility: near the constraints the iteration may crawl.
const STALL_FLOOR: f64 = 1e-4;

/// The ℓ1 violation: |c| of the equalities, max(0, c) of the last `k`
/// (inequalities).
fn l1(v: &[f64], k: usize) -> f64 {
    let me = v.len() - k.min(v.len());
    v.iter().enumerate().map(|(i, x)| if i < me { x.abs() } else { x.max(0.0) }).sum()
}

/// The largest violation (as [`l1`], the largest term).
fn violation(v: &[f64], k: usize) -> f64 {
    let me = v.len() - k.min(v.len());
    v.iter().enumerate().fold(0.0, |a, (i, x)| a.max(if i < me { x.abs() } else { x.max(0.0) }))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// Powell's damped BFGS update of `b` (n × n) with the step `s` and the
/// change of the Lagrangian's gradient `y`.
fn bfgs(b: &mut [f64], s: &[f64], y: &[f64]) {
    let n = s.len();
    let bs: Vec<f64> = (0..n).map(|i| (0..n).map(|j| b[i * n + j] * s[j]).sum()).collect();
    let sbs: f64 = s.iter().zip(&bs).map(|(a, b)| a * b).sum();
    let sy: f64 = s.iter().zip(y).map(|(a, b)| a * b).sum();
    if sbs <= 1e-300 || !sbs.is_finite() || !sy.is_finite() {
        return;
    }
    let theta = if sy >= 0.2 * sbs { 1.0 } else { 0.8 * sbs / (sbs - sy) };
    let r: Vec<f64> = y.iter().zip(&bs).map(|(y, bs)| theta * y + (1.0 - theta) * bs).collect();
    let sr: f64 = s.iter().zip(&r).map(|(a, b)| a * b).sum();
    if sr <= 1e-300 {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
        }
    }
}

/// The state of the iteration at an accepted point.
struct Iterate {
    x: Vec<f64>,
    point: Point,
    g: Vec<f64>,
    jac: Vec<f64>,
}

/// Minimise `problem` from `x0` (moved into the bounds first).
pub fn minimise<P: Nlp>(problem: &P, x0: &[f64], s: &SqpSettings) -> Result<SqpResult, P::Error> {
    let (lo, hi) = (problem.lower(), problem.upper());
    let n = x0.len();
    let x: Vec<f64> = (0..n).map(|i| x0[i].max(lo[i]).min(hi[i])).collect();
    let point = problem.evaluate(&x)?;
    let (g, jac) = differences(problem, &x, &point, s)?;
    let mut evaluations = 1 + n;
    let mut it = Iterate { x, point, g, jac };
    let mut b: Vec<f64> = (0..n * n).map(|k| if k % (n + 1) == 0 { 1.0 } else { 0.0 }).collect();
    let mut mu = 0.0f64;
    let mut trust = s.trust;
    let mut end = SqpEnd::MaxIterations;
    let mut iterations = 0;
    // The curvature was just reset (after a failed subproblem).
    let mut fresh = false;
    let mut stall = Stall::new();
    while iterations < s.max_iterations {
        iterations += 1;
        let c = &it.point.constraints;
        let dlo: Vec<f64> = (0..n).map(|i| (lo[i] - it.x[i]).max(-trust)).collect();
        let dhi: Vec<f64> = (0..n).map(|i| (hi[i] - it.x[i]).min(trust)).collect();
        let penalty = 1e3 * (1.0 + max_abs(&it.g)).max(10.0 * mu);
        let inequalities = problem.inequalities();
        let sp = Subproblem { b: &b, g: &it.g, jac: &it.jac, c, lo: &dlo, hi: &dhi, penalty, inequalities };
        // An ill-conditioned curvature can defeat the interior point: once,
        // start it afresh with a smaller box; when that fails too, solve it
        // rescaled (a penalty grown large) before giving up.
        let step = solve_qp(&sp).or_else(|| if fresh { solve_rescaled(&sp) } else { None });
        let Some(step) = step else {
            if fresh {
                end = SqpEnd::Subproblem;
                break;
            }
            fresh = true;
            trust *= 0.5;
            b.iter_mut().enumerate().for_each(|(k, v)| *v = if k % (n + 1) == 0 { 1.0 } else { 0.0 });
            continue;
        };
        fresh = false;
        // A step the box cut short is no sign of convergence: after refused
        // steps the box can be smaller than the step tolerance.
        let d_max = max_abs(&step.d);
        if violation(c, problem.inequalities()) <= s.constraint_tol && d_max <= s.step_tol && d_max < 0.5 * trust {
            end = SqpEnd::Converged;
            break;
        }
        // The merit's weight follows the multipliers, capped: where the
        // elastic slacks are active the QP's multipliers sit at its
        // penalty, and a weight (hence a next penalty) grown from them
        // would grow tenfold each iteration until the QP breaks down.
        mu = mu.max((1.1 * max_abs(&step.lambda) + 1e-6).min(MAX_MERIT_WEIGHT));
        let Some((xt, pt, evals)) = line_search(problem, &it, &step.d, mu, s) else {
            // Start the curvature afresh with a smaller box; give up when
            // that box is already tiny.
            evaluations += 20;
            if stall.after(mu, &it.point.constraints, inequalities) {
                end = SqpEnd::Infeasible;
                break;
            }
            if trust < 1e-6 * s.trust {
                end = SqpEnd::LineSearch;
                break;
            }
            trust *= 0.1;
            b.iter_mut().enumerate().for_each(|(k, v)| *v = if k % (n + 1) == 0 { 1.0 } else { 0.0 });
            continue;
        };
        evaluations += evals;
        let (gt, jt) = differences(problem, &xt, &pt, s)?;
        evaluations += n;
        let m = pt.constraints.len();
        let sv: Vec<f64> = xt.iter().zip(&it.x).map(|(a, b)| a - b).collect();
        let y: Vec<f64> = (0..n)
            .map(|j| {
                gt[j] - it.g[j] + (0..m).map(|i| (jt[i * n + j] - it.jac[i * n + j]) * step.lambda[i]).sum::<f64>()
            })
            .collect();
        bfgs(&mut b, &sv, &y);
        // A full step accepted: the box may grow back.
        if max_abs(&sv) >= 0.99 * trust {
            trust = (2.0 * trust).min(s.trust);
        }
        it = Iterate { x: xt, point: pt, g: gt, jac: jt };
        // While the box is a thousandth of its size or less (shrunk by
        // refused steps, growing back) slow progress is the box's, not a
        // stall: a Falcon 9 to 51.6° with 11.4 t, reachable, ended
        // "infeasible" at its 34th iteration with 1.5e-3 left and its box at
        // 1e-7 of a radian; the planes out of reach stall with the box at a
        // few hundredths.
        if trust < 1e-3 * s.trust {
            continue;
        }
        if stall.after(mu, &it.point.constraints, inequalities) {
            end = SqpEnd::Infeasible;
            break;
        }
    }
    Ok(SqpResult { x: it.x, point: it.point, iterations, evaluations, end })
}

/// The watch on the violation for [`SqpEnd::Infeasible`].
struct Stall {
    best: f64,
    count: usize,
}

impl Stall {
    fn new() -> Stall {
        Stall { best: f64::INFINITY, count: 0 }
    }

    /// After an iteration ending at constraints `c` with merit weight `mu`:
    /// whether the violation has stalled long enough.
    fn after(&mut self, mu: f64, c: &[f64], k: usize) -> bool {
        let v = l1(c, k);
        if mu < MAX_MERIT_WEIGHT || violation(c, k) <= STALL_FLOOR || v < (1.0 - 1e-3) * self.best {
            self.best = self.best.min(v);
            self.count = 0;
            return false;
        }
        self.count += 1;
        self.count >= STALLED_ITERATIONS
    }
}

/// Backtrack along `d` from the iterate until the ℓ1 merit f + μ‖c‖₁
/// decreases enough (Armijo); `None` when no step of the 20 tried does. A
/// point the problem cannot evaluate counts as no decrease.
fn line_search<P: Nlp>(p: &P, it: &Iterate, d: &[f64], mu: f64, s: &SqpSettings) -> Option<(Vec<f64>, Point, usize)> {
    let (lo, hi) = (p.lower(), p.upper());
    let n = d.len();
    let c = &it.point.constraints;
    let m = c.len();
    let lin: Vec<f64> = (0..m).map(|i| c[i] + (0..n).map(|j| it.jac[i * n + j] * d[j]).sum::<f64>()).collect();
    let k = p.inequalities();
    let slope = it.g.iter().zip(d).map(|(g, d)| g * d).sum::<f64>() - mu * (l1(c, k) - l1(&lin, k));
    let phi0 = it.point.objective + mu * l1(c, k);
    let accept = |pt: &Point, alpha: f64| {
        let phi = pt.objective + mu * l1(&pt.constraints, k);
        phi.is_finite() && phi <= phi0 + 1e-4 * alpha * slope.min(0.0)
    };
    let clamp = |x: Vec<f64>| -> Vec<f64> { (0..n).map(|i| x[i].max(lo[i]).min(hi[i])).collect() };
    let mut alpha = 1.0;
    let mut evaluations = 0;
    for k in 1..=20 {
        let xt = clamp((0..n).map(|i| it.x[i] + alpha * d[i]).collect());
        evaluations += 1;
        let Ok(pt) = p.evaluate(&xt) else {
            alpha *= 0.5;
            continue;
        };
        if accept(&pt, alpha) {
            return Some((xt, pt, evaluations));
        }
        if k == 1 {
            // The full step refused: a second-order correction (Nocedal &
            // Wright §18.3, the Maratos effect), the least-norm step that
            // cancels the constraints' value after the full step to first
            // order, tried once before backtracking.
            if let Some(dc) = least_norm(&it.jac, &pt.constraints, n, k) {
                let xc = clamp((0..n).map(|i| xt[i] + dc[i]).collect());
                evaluations += 1;
                if let Ok(pc) = p.evaluate(&xc) {
                    if accept(&pc, 1.0) {
                        return Some((xc, pc, evaluations));
                    }
                }
            }
        }
        alpha *= 0.5;
    }
    let _ = s;
    None
}

/// The least-norm solution d of J d = −c over the equalities and the
/// violated inequalities (the last `k` rows, those with c > 0) (J m × n,
/// row-major): d = −Jᵀ (J Jᵀ)⁻¹ c; `None` when J Jᵀ is singular.
fn least_norm(jac: &[f64], c: &[f64], n: usize, k: usize) -> Option<Vec<f64>> {
    let all = c.len();
    if all == 0 || jac.len() != all * n {
        return None;
    }
    let me = all - k.min(all);
    let keep: Vec<usize> = (0..all).filter(|&i| i < me || c[i] > 0.0).collect();
    let m = keep.len();
    if m == 0 {
        return None;
    }
    let rows: Vec<f64> = keep.iter().flat_map(|&i| jac[i * n..(i + 1) * n].iter().copied()).collect();
    let c: Vec<f64> = keep.iter().map(|&i| c[i]).collect();
    let c = c.as_slice();
    let j = nalgebra::DMatrix::from_row_slice(m, n, &rows);
    let jjt = &j * j.transpose();
    let y = jjt.lu().solve(&nalgebra::DVector::from_column_slice(c))?;
    let d = -(j.transpose() * y);
    d.iter().all(|v| v.is_finite()).then(|| d.iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hock–Schittkowski problem 6: min (1 − x0)², 10(x1 − x0²) = 0, from
    /// (−1.2, 1); optimum (1, 1), f = 0.
    struct Hs6;
    impl Nlp for Hs6 {
        type Error = ();
        fn lower(&self) -> &[f64] {
            &[-10.0, -10.0]
        }
        fn upper(&self) -> &[f64] {
            &[10.0, 10.0]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Point, ()> {
            Ok(Point { objective: (1.0 - x[0]).powi(2), constraints: vec![10.0 * (x[1] - x[0] * x[0])] })
        }
    }

    /// A constrained quadratic with an active bound: min Σ(xi − 2)²,
    /// x0 + x1 + x2 = 3, x2 ≤ 0.5: optimum (1.25, 1.25, 0.5).
    struct Quadratic;
    impl Nlp for Quadratic {
        type Error = ();
        fn lower(&self) -> &[f64] {
            &[-5.0, -5.0, -5.0]
        }
        fn upper(&self) -> &[f64] {
            &[5.0, 5.0, 0.5]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Point, ()> {
            let f = x.iter().map(|v| (v - 2.0).powi(2)).sum();
            Ok(Point { objective: f, constraints: vec![x.iter().sum::<f64>() - 3.0] })
        }
    }

    /// HS071: min x0 x3 (x0 + x1 + x2) + x2, Σx² = 40 (its inequality
    /// x0x1x2x3 ≥ 25 is active at the optimum, here an equality), 1 ≤ x ≤ 5;
    /// optimum f = 17.0140173.
    struct Hs71;
    impl Nlp for Hs71 {
        type Error = ();
        fn lower(&self) -> &[f64] {
            &[1.0; 4]
        }
        fn upper(&self) -> &[f64] {
            &[5.0; 4]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Point, ()> {
            let f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
            let c = vec![x.iter().map(|v| v * v).sum::<f64>() - 40.0, x[0] * x[1] * x[2] * x[3] - 25.0];
            Ok(Point { objective: f, constraints: c })
        }
    }

    /// Out of reach: min Σx², x0 + x1 = 5 within 0 ≤ x ≤ 1. The nearest
    /// point is (1, 1), 3 short.
    struct OutOfReach;
    impl Nlp for OutOfReach {
        type Error = ();
        fn lower(&self) -> &[f64] {
            &[0.0, 0.0]
        }
        fn upper(&self) -> &[f64] {
            &[1.0, 1.0]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Point, ()> {
            Ok(Point { objective: x[0] * x[0] + x[1] * x[1], constraints: vec![x[0] + x[1] - 5.0] })
        }
    }

    #[test]
    fn an_out_of_reach_constraint_ends_infeasible_at_the_nearest_point() {
        let r = minimise(&OutOfReach, &[0.2, 0.1], &SqpSettings { trust: 0.3, ..Default::default() }).unwrap();
        assert_eq!(r.end, SqpEnd::Infeasible, "{r:?}");
        assert!((r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 1.0).abs() < 1e-6, "{:?}", r.x);
        assert!((r.point.constraints[0] + 3.0).abs() < 1e-6);
        assert!(r.iterations < 40, "{}", r.iterations);
    }

    #[test]
    fn hs6_from_its_standard_start() {
        let r = minimise(&Hs6, &[-1.2, 1.0], &SqpSettings::default()).unwrap();
        assert_eq!(r.end, SqpEnd::Converged);
        assert!((r.x[0] - 1.0).abs() < 1e-5 && (r.x[1] - 1.0).abs() < 1e-5, "{:?}", r.x);
    }

    #[test]
    fn quadratic_with_an_active_bound() {
        let r = minimise(&Quadratic, &[0.0, 0.0, 0.0], &SqpSettings::default()).unwrap();
        assert_eq!(r.end, SqpEnd::Converged);
        for (x, want) in r.x.iter().zip([1.25, 1.25, 0.5]) {
            assert!((x - want).abs() < 1e-6, "{:?}", r.x);
        }
    }

    #[test]
    fn hs71_and_the_thread_count_does_not_matter() {
        let one = SqpSettings { threads: 1, ..Default::default() };
        let a = minimise(&Hs71, &[1.0, 5.0, 5.0, 1.0], &one).unwrap();
        let b = minimise(&Hs71, &[1.0, 5.0, 5.0, 1.0], &SqpSettings { threads: 3, ..one }).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.end, SqpEnd::Converged);
        assert!((a.point.objective - 17.0140173).abs() < 1e-5, "{}", a.point.objective);
    }
}
