//! The commands: each takes its resolved command line ([`crate::resolve`])
//! and none uses another. What several share lives below them: [`crate::fly`]
//! (the flying commands), [`crate::search`] (`tune`, `payload`),
//! [`crate::campaign`] (`sweep`, `montecarlo`), and every result is written
//! through [`crate::export::report`].

mod budget;
mod montecarlo;
mod payload;
mod simulate;
mod sweep;
mod tune;

use crate::resolve::Resolved;
use anyhow::Result;

/// Run a resolved command.
pub fn run(resolved: &Resolved) -> Result<()> {
    match resolved {
        Resolved::Simulate(r) => simulate::run(r),
        Resolved::Budget(r) => budget::run(r),
        Resolved::Sweep(r) => sweep::run(r),
        Resolved::MonteCarlo(r) => montecarlo::run(r),
        Resolved::Tune(r) => tune::run(r),
        Resolved::Payload(r) => payload::run(r),
    }
}
