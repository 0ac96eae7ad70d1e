//! What goes into a solution and what comes out: the [`Method`] and its
//! [`Settings`], the work counters [`Stats`], the [`Stop`] and the
//! [`IntegrateError`].

use serde::Serialize;
use thiserror::Error;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4).
    DormandPrince45,
    /// Adaptive Dormand–Prince 8(5,3), DOP853: fewer right-hand-side
    /// evaluations than 5(4) at tight tolerances.
    #[serde(rename = "dop853")]
    DormandPrince853,
    /// Classical Runge–Kutta 4 with a fixed step, s.
    Rk4 {
        /// The step, s.
        step_s: f64,
    },
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings<const N: usize> {
    /// The method.
    pub method: Method,
    /// Relative tolerance (adaptive method).
    pub rtol: f64,
    /// Absolute tolerance per component (adaptive method).
    pub atol: [f64; N],
    /// Largest step, s.
    pub max_step_s: f64,
    /// First step to try, s; 0 lets the solver choose.
    pub initial_step_s: f64,
    /// Largest number of steps (accepted + rejected) in one call.
    pub max_steps: u64,
}

/// Work counters of a solution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Evaluations of the right-hand side (including those for events).
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Evaluations of event functions.
    pub event_evaluations: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.rhs_evaluations += o.rhs_evaluations;
        self.accepted_steps += o.accepted_steps;
        self.rejected_steps += o.rejected_steps;
        self.event_evaluations += o.event_evaluations;
    }
}

/// Why a solution could not go on.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum IntegrateError {
    /// The step size fell below what double precision can resolve.
    #[error("step size underflow at t = {t_s} s")]
    StepSizeUnderflow {
        /// Time reached.
        t_s: f64,
    },
    /// More steps than `max_steps`.
    #[error("more than {max_steps} steps before t = {t_s} s")]
    TooManySteps {
        /// Time reached.
        t_s: f64,
        /// The limit.
        max_steps: u64,
    },
    /// The derivative or state became NaN or infinite.
    #[error("the state became non-finite at t = {t_s} s")]
    NonFinite {
        /// Time reached.
        t_s: f64,
    },
    /// An event function returned NaN while its crossing was being located.
    #[error("event function {index} is NaN inside the step from t = {t_s} s")]
    EventNotFinite {
        /// The event.
        index: usize,
        /// Start of the step, s.
        t_s: f64,
    },
    /// A fixed step too large for the dynamics (h·λ beyond RK4's stability interval).
    #[error(
        "RK4 step {step_s} s is unstable at t = {t_s} s (h·λ = {h_lambda:.2} > 2.5): use a smaller --step or dopri5"
    )]
    Unstable {
        /// Time reached.
        t_s: f64,
        /// The step.
        step_s: f64,
        /// Step times the estimated Lipschitz constant.
        h_lambda: f64,
    },
    /// Settings out of range.
    #[error("invalid solver setting {what} = {value}")]
    BadSettings {
        /// Which setting.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

/// How a call to [`super::solve`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop<const N: usize> {
    /// Time at the stop, s.
    pub t: f64,
    /// State at the stop.
    pub y: [f64; N],
    /// The event that stopped it, or `None` at the end time.
    pub event: Option<usize>,
    /// Step size to continue with, s.
    pub next_step_s: f64,
}
