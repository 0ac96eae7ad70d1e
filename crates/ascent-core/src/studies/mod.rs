//! Studies: many flights of the simulator's own equations of motion, for
//! one answer. The product's campaigns and searches live here (the binary's
//! `sweep`, `montecarlo`, `tune` and `payload` are thin layers over them),
//! beside the experiments that reproduce published results or measure the
//! numerics.
//!
//! | module | file | what |
//! |---|---|---|
//! | [`batch`] | `batch.rs`, `batch/` | sweeps and Monte Carlo campaigns: one row per flight, streamed in index order on worker threads; the vehicle-file field paths, the dispersions file, the flat-memory statistics, shards |
//! | [`tune`] | `tune.rs` | tuning of the atmospheric phase's open-loop guidance parameters for the target orbit, and the shortfall when it is out of reach (`ascent tune`) |
//! | [`payload`] | `payload.rs` | the largest payload by flight: a search over the payload mass that re-tunes at every step (`ascent payload`) |
//! | [`gravity_turn`] | `table_4_1.rs` | seed 002's table 4.1: a pure gravity turn at constant thrust acceleration from a vertical start, on the book's airless, non-rotating Earth, shot onto circular speed |
//! | `parallel` | `parallel.rs` | independent work (difference columns, scans) on worker threads, the answers in order: the same for every thread count |
//! | [`work_precision`] | `work_precision.rs` | final-state error of a whole flight against a very tight reference, versus right-hand-side evaluations, per integrator |
//!
//! Each has its own error type ([`batch::BatchError`], [`tune::TuneError`],
//! [`payload::PayloadError`]); the two experiments share
//! [`ExperimentError`].
//!
//! **Units:** SI, except a field path's value, which is in the unit its key names.

use crate::flight::FlightError;
use crate::integrate::IntegrateError;
use thiserror::Error;

pub mod batch;
pub mod optimize;
mod parallel;
pub mod payload;
mod table_4_1;
pub mod tune;
pub mod window;
mod work_precision;

pub use table_4_1::{gravity_turn, GravityTurnRun};
pub use work_precision::{work_precision, WorkPrecisionPoint};

/// Why an experiment could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExperimentError {
    /// An input out of range.
    #[error("{what} = {value}: {reason}")]
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The shooting on the initial tilt did not bracket a solution.
    #[error("no initial tilt brings the path horizontal at circular speed for W_s = {w_s}")]
    NoSolution {
        /// Start overload.
        w_s: f64,
    },
    /// The integrator failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// A flight failed.
    #[error(transparent)]
    Flight(#[from] FlightError),
}
