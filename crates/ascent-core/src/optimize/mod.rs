//! The ascent as an optimal-control problem (issue 18): direct shooting over
//! the real flight. The controls are a pitch table by time over every phase
//! and the last stage's cut-off time; each evaluation flies
//! `flight::simulate_with` (the same integrator and events as `simulate`);
//! an SQP over a clarabel QP finds the most mass in the target orbit.
//!
//! | file | holds |
//! |---|---|
//! | `qp.rs` | the SQP's elastic QP subproblem, solved by clarabel |
//! | `sqp.rs` | the SQP: damped BFGS, ℓ1 merit and line search, parallel finite differences ([`Nlp`], [`minimise`]) |

mod qp;
mod sqp;

pub use sqp::{minimise, Nlp, Point, SqpEnd, SqpResult, SqpSettings};
