//! The commands: each takes its resolved command line ([`crate::resolve`])
//! and none uses another. What several share lives below them: [`crate::fly`]
//! (the flying commands), [`crate::search`] (`tune`, `payload`),
//! [`crate::campaign`] (`sweep`, `montecarlo`), and every result is written
//! through [`crate::export::report`].

mod budget;
mod montecarlo;
mod optimize;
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
        Resolved::Optimize(r) => optimize::run(r),
    }
}

#[cfg(test)]
mod tests {
    /// Each command's source, by name.
    const SOURCES: [(&str, &str); 7] = [
        ("budget", include_str!("budget.rs")),
        ("montecarlo", include_str!("montecarlo.rs")),
        ("optimize", include_str!("optimize.rs")),
        ("payload", include_str!("payload.rs")),
        ("simulate", include_str!("simulate.rs")),
        ("sweep", include_str!("sweep.rs")),
        ("tune", include_str!("tune.rs")),
    ];

    #[test]
    fn no_command_uses_another() {
        for (name, text) in SOURCES {
            for (other, _) in SOURCES {
                for path in [format!("crate::command::{other}"), format!("super::{other}")] {
                    assert!(!text.contains(&path), "command/{name}.rs uses {path}: share through the floors below");
                }
            }
            assert!(!text.contains("use super::"), "command/{name}.rs reaches into command/");
            assert!(!text.contains("crate::args::"), "command/{name}.rs reads raw flags: take the resolved structure");
        }
    }
}
