//! The progress line on stderr of the long runs (issue 21 item 8): a
//! campaign's flights (`sweep`, `montecarlo`), a tune's flights, a payload
//! search's probes, with the rate and an ETA. Drawn only when stderr is a
//! terminal and the run was not asked to be quiet (`--quiet`) or to speak
//! JSON (`--json`), at most five times a second, the line redrawn in place
//! (`\r`) and ended once at the finish. The text is [`line`]'s, tested
//! without a terminal.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// What is counted, and whether the total is known or only a cap (a
/// search may end before it: its ETA is then an upper bound).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counted {
    /// The plural noun (`flights`, `probes`).
    pub unit: &'static str,
    /// `total` is the most there can be, not what there will be.
    pub capped: bool,
}

/// A campaign's flights: a known total.
pub const FLIGHTS: Counted = Counted { unit: "flights", capped: false };
/// A tune's flights: at most `--max-flights`.
pub const SEARCH_FLIGHTS: Counted = Counted { unit: "flights", capped: true };
/// A payload search's probes (tunes or optimisations): at most `--max-tunes`.
pub const PROBES: Counted = Counted { unit: "probes", capped: true };

/// A progress line of `total` things counted as `counted` says.
pub struct Progress {
    total: u64,
    done: u64,
    counted: Counted,
    started: Instant,
    last: Option<Instant>,
    on: bool,
}

impl Progress {
    /// A line for `total` things; drawn when `shown` (neither `--quiet` nor
    /// `--json`) and stderr is a terminal.
    pub fn new(total: u64, counted: Counted, shown: bool) -> Progress {
        let on = shown && std::io::stderr().is_terminal();
        Progress { total, done: 0, counted, started: Instant::now(), last: None, on }
    }

    /// One more done.
    pub fn tick(&mut self) {
        self.set(self.done + 1);
    }

    /// `done` done so far.
    pub fn set(&mut self, done: u64) {
        self.done = done;
        if !self.on {
            return;
        }
        let now = Instant::now();
        if self.last.is_some_and(|l| now - l < Duration::from_millis(200)) && self.done < self.total {
            return;
        }
        self.draw(now);
    }

    fn draw(&mut self, now: Instant) {
        self.last = Some(now);
        let text = line(self.done, self.total, (now - self.started).as_secs_f64(), self.counted);
        crate::output::write_stderr(format!("\r{text}\x1b[K").as_bytes());
    }

    /// End the line: drawn once more with the final count (a search that
    /// stopped before its cap: where it stopped, with the time it took),
    /// then a newline.
    pub fn finish(&mut self) {
        if self.on && self.last.is_some() {
            // A search that ended before its cap is done: its cap was only a bound.
            if self.counted.capped {
                self.total = self.done;
            }
            self.draw(Instant::now());
            crate::output::write_stderr(b"\n");
        }
    }
}

/// The progress text after `elapsed_s` with `done` of `total` done:
/// `[#####     ] 120/400 flights, 35/s, ETA 8.0 s` (a capped total not
/// reached: `120/≤400`, `ETA ≤ 8.0 s`; all done: the time it took).
pub fn line(done: u64, total: u64, elapsed_s: f64, counted: Counted) -> String {
    const WIDTH: usize = 30;
    let frac = if total == 0 { 1.0 } else { (done as f64 / total as f64).min(1.0) };
    let filled = ((frac * WIDTH as f64) as usize).min(WIDTH);
    let rate = done as f64 / elapsed_s.max(1e-9);
    let at_most = if counted.capped && done < total { "≤" } else { "" };
    let rate = if rate >= 10.0 { format!("{rate:.0}/s") } else { format!("{rate:.2}/s") };
    let eta = if done >= total {
        format!("done in {}", super::campaign::duration(elapsed_s))
    } else if done == 0 {
        "ETA unknown".to_string()
    } else {
        let left = (total - done) as f64 * elapsed_s / done as f64;
        let sep = if counted.capped { " ≤ " } else { " " };
        format!("ETA{sep}{}", super::campaign::duration(left))
    };
    format!(
        "[{}{}] {done}/{at_most}{total} {}, {rate}, {eta}",
        "#".repeat(filled),
        " ".repeat(WIDTH - filled),
        counted.unit
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_gives_the_count_the_rate_and_the_eta() {
        assert_eq!(line(100, 400, 4.0, FLIGHTS), "[#######                       ] 100/400 flights, 25/s, ETA 12.0 s");
        assert_eq!(line(3, 40, 6.0, PROBES), "[##                            ] 3/≤40 probes, 0.50/s, ETA ≤ 74.0 s");
        assert_eq!(
            line(400, 400, 16.0, SEARCH_FLIGHTS),
            "[##############################] 400/400 flights, 25/s, done in 16.0 s"
        );
        assert!(line(0, 10, 0.0, FLIGHTS).ends_with("0/10 flights, 0.00/s, ETA unknown"));
        assert!(line(0, 0, 0.0, FLIGHTS).contains("done in"));
    }

    #[test]
    fn nothing_is_drawn_when_not_shown() {
        // Off: `set` only counts (stderr is not read back; `on` is what decides).
        let mut p = Progress::new(10, FLIGHTS, false);
        p.tick();
        p.set(5);
        assert!(!p.on && p.done == 5 && p.last.is_none());
    }
}
