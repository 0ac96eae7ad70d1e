//! The work estimate that precedes a long run (`sweep`, `montecarlo`,
//! `tune`, `payload`): how the first flights are timed, and when the
//! estimate is printed (`--dry-run`, `--quiet`); and whether the run's
//! progress line is (`--quiet`, `--json`).

use crate::args::FormatArg;
use crate::args::WorkArgs;
use crate::export::campaign::WorkEstimate;
use crate::export::progress::{Counted, Progress};
use crate::output;
use crate::resolve::Plan;
use std::time::Duration;

/// Flights timed (one thread) before a campaign, for its estimate.
pub const PROBE_FLIGHTS: u64 = 64;

/// Wall time after which the timing stops early (slow flights), s.
pub const PROBE_TIME: Duration = Duration::from_millis(500);

/// The threads that actually run at once: `threads`, at most the machine's cores.
pub fn effective_threads(threads: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    threads.clamp(1, cores.max(1))
}

/// Print `estimate` on stderr: always under --dry-run, else when the run
/// is estimated to take more than [`WorkEstimate::NOTICE_S`] and not --quiet.
pub fn report(work: &WorkArgs, estimate: &WorkEstimate) {
    if work.dry_run || (!work.quiet && estimate.worth_a_notice()) {
        output::write_stderr(estimate.text().as_bytes());
    }
}

/// The progress line of a long run of `total` things (a terminal's stderr
/// only): silent under `--quiet`, and under `--json`, whose reader is a
/// program.
pub fn progress(work: &WorkArgs, plan: &Plan, total: u64, counted: Counted) -> Progress {
    Progress::new(total, counted, !work.quiet && plan.format != FormatArg::Json)
}
