//! The work estimate that precedes a long run (`sweep`, `montecarlo`,
//! `tune`, `payload`): how the first flights are timed, and when the
//! estimate is printed (`--dry-run`, `--quiet`).

use crate::args::WorkArgs;
use crate::export::campaign::WorkEstimate;
use crate::output;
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
