//! The SQP's quadratic subproblem, in its elastic (Sℓ1QP) form so that it
//! always has a solution, even where the linearised constraints and the
//! bounds contradict each other:
//!
//! min ½ dᵀBd + gᵀd + ρ·Σ(pᵢ + qᵢ) + ρ·Σ sₖ
//! subject to  J d + c = p − q,  p, q ≥ 0   (the equalities)
//!             Jₖ d + cₖ ≤ sₖ,  sₖ ≥ 0      (the inequalities, the last rows)
//!             lo ≤ d ≤ hi
//!
//! (Fletcher's ℓ1 SQP; Nocedal & Wright, Numerical Optimization, 2nd ed.,
//! §18.5). Solved by the `clarabel` interior-point solver. Matrices are dense
//! and row-major: the problems here have tens of variables.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT, ZeroConeT,
};

/// One subproblem.
pub(super) struct Subproblem<'a> {
    /// The Hessian approximation, n × n, row-major, symmetric positive definite.
    pub b: &'a [f64],
    /// The objective's gradient, n.
    pub g: &'a [f64],
    /// The constraints' Jacobian, m × n, row-major.
    pub jac: &'a [f64],
    /// The constraints' values, m.
    pub c: &'a [f64],
    /// Lower bounds of the step, n.
    pub lo: &'a [f64],
    /// Upper bounds of the step, n.
    pub hi: &'a [f64],
    /// The ℓ1 penalty on the constraints' violation after the step.
    pub penalty: f64,
    /// How many of the last constraints are inequalities c ≤ 0.
    pub inequalities: usize,
}

/// The subproblem's solution.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Step {
    /// The step, n.
    pub d: Vec<f64>,
    /// The constraints' multipliers, m (L = f + λᵀc; ≥ 0 for an inequality).
    pub lambda: Vec<f64>,
}

/// Columns of a sparse matrix, built column by column.
struct Columns {
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    nzval: Vec<f64>,
}

impl Columns {
    fn new() -> Columns {
        Columns { colptr: vec![0], rowval: Vec::new(), nzval: Vec::new() }
    }

    fn push(&mut self, row: usize, value: f64) {
        if value != 0.0 {
            self.rowval.push(row);
            self.nzval.push(value);
        }
    }

    fn end_column(&mut self) {
        self.colptr.push(self.rowval.len());
    }

    fn build(self, rows: usize) -> CscMatrix<f64> {
        let cols = self.colptr.len() - 1;
        CscMatrix::new(rows, cols, self.colptr, self.rowval, self.nzval)
    }
}

/// The slacks' cost in the retry of a failed subproblem ([`solve_rescaled`]).
const PENALTY_SCALE: f64 = 1e4;

/// Solve the subproblem; `None` when clarabel finds no solution (or the
/// input is not finite).
pub(super) fn solve(sp: &Subproblem) -> Option<Step> {
    solve_scaled(sp, 1.0)
}

/// Solve the subproblem with its objective divided by `w = penalty /
/// PENALTY_SCALE`; `None` when that is no larger penalty, or clarabel fails
/// again. A large penalty (the SQP raises it where the linearisation
/// cannot be met, up to some 1e10) can defeat the interior point; divided,
/// the slacks weigh a moderate number: the minimiser is the same, and the
/// multipliers are scaled back by `w`. The SQP's last resort before it
/// gives up on a subproblem.
pub(super) fn solve_rescaled(sp: &Subproblem) -> Option<Step> {
    let w = sp.penalty / PENALTY_SCALE;
    (w > 1.0).then(|| solve_scaled(sp, w)).flatten()
}

/// [`solve`] with the objective divided by `w` (≥ 1).
fn solve_scaled(sp: &Subproblem, w: f64) -> Option<Step> {
    let n = sp.g.len();
    let m = sp.c.len();
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let sizes_ok = sp.b.len() == n * n && sp.jac.len() == m * n && sp.lo.len() == n && sp.hi.len() == n;
    if !sizes_ok || ![sp.b, sp.g, sp.jac, sp.c].iter().all(|v| finite(v)) || !sp.penalty.is_finite() {
        return None;
    }
    if sp.lo.iter().zip(sp.hi).any(|(l, h)| l.is_nan() || h.is_nan() || l > h) {
        return None;
    }
    let mi = sp.inequalities.min(m);
    let me = m - mi;
    let nv = n + 2 * me + mi;
    // P: the upper triangle of blockdiag(B, 0).
    let mut p = Columns::new();
    for j in 0..nv {
        if j < n {
            for i in 0..=j {
                p.push(i, 0.5 * (sp.b[i * n + j] + sp.b[j * n + i]) / w);
            }
        }
        p.end_column();
    }
    let p = p.build(nv);
    let mut q: Vec<f64> = sp.g.iter().map(|g| g / w).collect();
    q.extend(std::iter::repeat_n(sp.penalty / w, 2 * me + mi));
    // Rows: me equalities; then the nonnegative cone: mi inequalities,
    // p ≥ 0 (me), q ≥ 0 (me), s ≥ 0 (mi), d ≤ hi (n), −d ≤ −lo (n).
    let (ineq, p_row, q_row, s_row, box_row) = (me, m, m + me, m + 2 * me, m + 2 * me + mi);
    let rows = box_row + 2 * n;
    let mut a = Columns::new();
    for j in 0..n {
        for i in 0..m {
            a.push(i, sp.jac[i * n + j]);
        }
        a.push(box_row + j, 1.0);
        a.push(box_row + n + j, -1.0);
        a.end_column();
    }
    for i in 0..me {
        a.push(i, -1.0);
        a.push(p_row + i, -1.0);
        a.end_column();
    }
    for i in 0..me {
        a.push(i, 1.0);
        a.push(q_row + i, -1.0);
        a.end_column();
    }
    for k in 0..mi {
        a.push(ineq + k, -1.0);
        a.push(s_row + k, -1.0);
        a.end_column();
    }
    let a = a.build(rows);
    // A finite stand-in for an infinite bound.
    let big = 1e20;
    let mut bvec: Vec<f64> = sp.c.iter().map(|c| -c).collect();
    bvec.extend(std::iter::repeat_n(0.0, 2 * me + mi));
    bvec.extend(sp.hi.iter().map(|h| h.min(big)));
    bvec.extend(sp.lo.iter().map(|l| (-l).min(big)));
    let cones: Vec<SupportedConeT<f64>> =
        if me > 0 { vec![ZeroConeT(me), NonnegativeConeT(rows - me)] } else { vec![NonnegativeConeT(rows)] };
    let settings = DefaultSettingsBuilder::default().verbose(false).max_iter(200).build().ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &bvec, &cones, settings).ok()?;
    solver.solve();
    let sol = &solver.solution;
    if !matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return None;
    }
    let d: Vec<f64> = sol.x[..n].to_vec();
    let lambda: Vec<f64> = sol.z[..m].iter().map(|z| z * w).collect();
    (finite(&d) && finite(&lambda)).then_some(Step { d, lambda })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_quadratic_with_an_equality() {
        // min ½(d0² + d1²) − d0 − 2 d1, d0 + d1 = 1 (c = −1), d ≤ 0.8.
        // Unbounded optimum of the equality: d = (0, 1) → d1 at its bound 0.8, d0 = 0.2.
        let b = [1.0, 0.0, 0.0, 1.0];
        let sp = Subproblem {
            b: &b,
            g: &[-1.0, -2.0],
            jac: &[1.0, 1.0],
            c: &[-1.0],
            lo: &[-10.0, -10.0],
            hi: &[0.8, 0.8],
            penalty: 1e3,
            inequalities: 0,
        };
        let s = solve(&sp).unwrap();
        assert!((s.d[0] - 0.2).abs() < 1e-6 && (s.d[1] - 0.8).abs() < 1e-6, "{:?}", s.d);
        // Stationarity in d0 (not at a bound): d0 − 1 + λ = 0.
        assert!((s.d[0] - 1.0 + s.lambda[0]).abs() < 1e-6, "{:?}", s.lambda);
    }

    #[test]
    fn contradictory_linearisation_is_answered_elastically() {
        // d0 = 5 asked, d0 ≤ 1 allowed: the step goes to the bound.
        let sp = Subproblem {
            b: &[1.0],
            g: &[0.0],
            jac: &[1.0],
            c: &[-5.0],
            lo: &[-1.0],
            hi: &[1.0],
            penalty: 10.0,
            inequalities: 0,
        };
        let s = solve(&sp).unwrap();
        assert!((s.d[0] - 1.0).abs() < 1e-6);
        // The same with the penalty an infeasible SQP grows to (the merit's
        // weight at its cap): scaled, the interior point still solves it,
        // and the multiplier is the penalty's.
        let sp = Subproblem { penalty: 1e10, ..sp };
        for s in [solve(&sp).unwrap(), solve_rescaled(&sp).unwrap()] {
            assert!((s.d[0] - 1.0).abs() < 1e-6, "{s:?}");
            assert!((s.lambda[0].abs() / 1e10 - 1.0).abs() < 1e-3, "{s:?}");
        }
    }

    #[test]
    fn an_inequality_holds_the_step_where_it_binds_and_not_elsewhere() {
        // min ½d² − 2d with d − 1 ≤ 0 (c = −1, J = 1): the bound binds at d = 1, λ = 1.
        let sp = Subproblem {
            b: &[1.0],
            g: &[-2.0],
            jac: &[1.0],
            c: &[-1.0],
            lo: &[-10.0],
            hi: &[10.0],
            penalty: 1e3,
            inequalities: 1,
        };
        let s = solve(&sp).unwrap();
        assert!((s.d[0] - 1.0).abs() < 1e-6 && (s.lambda[0] - 1.0).abs() < 1e-5, "{s:?}");
        // Not binding: min ½d² − 0.5d, d ≤ 1: d = 0.5, λ = 0.
        let sp = Subproblem { g: &[-0.5], ..sp };
        let s = solve(&sp).unwrap();
        assert!((s.d[0] - 0.5).abs() < 1e-6 && s.lambda[0].abs() < 1e-6, "{s:?}");
    }

    #[test]
    fn non_finite_input_is_refused() {
        let sp = Subproblem {
            b: &[f64::NAN],
            g: &[0.0],
            jac: &[],
            c: &[],
            lo: &[-1.0],
            hi: &[1.0],
            penalty: 1.0,
            inequalities: 0,
        };
        assert!(solve(&sp).is_none());
    }
}
