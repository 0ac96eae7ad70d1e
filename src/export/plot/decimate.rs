//! The flight page's memory: [`Decimator`] keeps a bounded,
//! peak-preserving decimation of a stream of samples (each bucket's minimum
//! and maximum per series), so a flight of any length plots in flat memory.

use super::style;

/// The extremes of one series over one bucket (NaN when it saw no finite value).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extremes {
    t_min: f64,
    v_min: f64,
    t_max: f64,
    v_max: f64,
}

impl Extremes {
    const EMPTY: Extremes = Extremes { t_min: f64::NAN, v_min: f64::NAN, t_max: f64::NAN, v_max: f64::NAN };

    fn add(&mut self, t: f64, v: f64) {
        if !v.is_finite() {
            return;
        }
        if self.v_min.is_nan() || v < self.v_min {
            (self.t_min, self.v_min) = (t, v);
        }
        if self.v_max.is_nan() || v > self.v_max {
            (self.t_max, self.v_max) = (t, v);
        }
    }

    fn merge(&mut self, o: &Extremes) {
        if !o.v_min.is_nan() {
            self.add(o.t_min, o.v_min);
            self.add(o.t_max, o.v_max);
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Bucket<const S: usize> {
    n: u64,
    /// The first sample's time and track point.
    t: f64,
    track: [f64; 2],
    ext: [Extremes; S],
}

impl<const S: usize> Bucket<S> {
    fn new(t: f64, track: [f64; 2]) -> Self {
        Bucket { n: 0, t, track, ext: [Extremes::EMPTY; S] }
    }

    fn merge(&mut self, o: &Bucket<S>) {
        self.n += o.n;
        for (a, b) in self.ext.iter_mut().zip(&o.ext) {
            a.merge(b);
        }
    }
}

/// A stream of (time, track point, `S` values) decimated to at most `cap`
/// buckets of equal sample count: when full, neighbours merge in pairs and
/// the count per bucket doubles. Each bucket keeps every series' minimum
/// and maximum (with their times), so peaks survive, and its first track
/// point (the trajectory is smooth). Memory is `cap` buckets whatever the
/// stream's length.
#[derive(Debug, Clone)]
pub struct Decimator<const S: usize> {
    cap: usize,
    per_bucket: u64,
    done: Vec<Bucket<S>>,
    open: Option<Bucket<S>>,
    last: Option<(f64, [f64; 2])>,
    count: u64,
}

impl<const S: usize> Decimator<S> {
    /// An empty decimator of at most `cap` (≥ 2) buckets.
    pub fn new(cap: usize) -> Self {
        let cap = cap.max(2);
        Decimator { cap, per_bucket: 1, done: Vec::with_capacity(cap), open: None, last: None, count: 0 }
    }

    /// One sample, in time order.
    pub fn push(&mut self, t: f64, track: [f64; 2], values: [f64; S]) {
        self.count += 1;
        self.last = Some((t, track));
        let b = self.open.get_or_insert_with(|| Bucket::new(t, track));
        b.n += 1;
        for (e, v) in b.ext.iter_mut().zip(values) {
            e.add(t, v);
        }
        if b.n >= self.per_bucket {
            if let Some(b) = self.open.take() {
                self.done.push(b);
            }
            if self.done.len() >= self.cap {
                self.compact();
            }
        }
    }

    /// Merge neighbouring buckets in pairs, in place.
    fn compact(&mut self) {
        let n = self.done.len();
        for i in 0..n / 2 {
            let mut b = self.done[2 * i];
            b.merge(&self.done[2 * i + 1]);
            self.done[i] = b;
        }
        if n % 2 == 1 {
            self.done[n / 2] = self.done[n - 1];
        }
        self.done.truncate(n.div_ceil(2));
        self.per_bucket *= 2;
    }

    /// Samples seen.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Buckets held now (at most the cap; the tests check it).
    #[cfg(test)]
    pub fn buckets(&self) -> usize {
        self.done.len() + usize::from(self.open.is_some())
    }

    /// Memory held, in buckets (the buffer's capacity: it never grows past
    /// the cap; the tests check it).
    #[cfg(test)]
    pub fn capacity(&self) -> usize {
        self.done.capacity()
    }

    fn all(&self) -> impl Iterator<Item = &Bucket<S>> {
        self.done.iter().chain(self.open.iter())
    }

    /// Series `k` as polylines in time order (a bucket without a finite value
    /// breaks the line), `f` applied to each value.
    pub fn series(&self, k: usize, f: impl Fn(f64) -> f64) -> Vec<Vec<(f64, f64)>> {
        let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut cur = Vec::new();
        for b in self.all() {
            let Some(e) = b.ext.get(k) else { break };
            if e.v_min.is_nan() {
                if !cur.is_empty() {
                    lines.push(std::mem::take(&mut cur));
                }
                continue;
            }
            let (a, z) = if e.t_min <= e.t_max {
                ((e.t_min, e.v_min), (e.t_max, e.v_max))
            } else {
                ((e.t_max, e.v_max), (e.t_min, e.v_min))
            };
            cur.push((a.0, f(a.1)));
            if z != a {
                cur.push((z.0, f(z.1)));
            }
        }
        if !cur.is_empty() {
            lines.push(cur);
        }
        lines
    }

    /// The track: each bucket's first point and the last sample's, as (t, x, y).
    pub fn track(&self) -> Vec<(f64, f64, f64)> {
        let mut v: Vec<(f64, f64, f64)> = self.all().map(|b| (b.t, b.track[0], b.track[1])).collect();
        if let Some((t, p)) = self.last {
            if v.last().is_none_or(|l| l.0 < t) {
                v.push((t, p[0], p[1]));
            }
        }
        v
    }

    /// The finite extent of series `k`.
    pub fn extent(&self, k: usize) -> (f64, f64) {
        style::extent(self.all().filter_map(|b| b.ext.get(k)).flat_map(|e| [e.v_min, e.v_max]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::plot::flight::FLIGHT_BUCKETS;

    #[test]
    fn a_million_samples_keep_flat_memory_and_their_peaks() {
        let mut d: Decimator<2> = Decimator::new(FLIGHT_BUCKETS);
        let cap0 = d.capacity();
        for i in 0..1_000_000u64 {
            let t = i as f64 * 0.01;
            // A single spike and a single dip, far from any bucket edge.
            let spike = if i == 654_321 { 1e6 } else { (t * 0.1).sin() };
            let gap = if (400_000..500_000).contains(&i) { f64::NAN } else { t };
            d.push(t, [t, t * 2.0], [spike, gap]);
            assert!(d.buckets() <= FLIGHT_BUCKETS);
        }
        assert_eq!(d.count(), 1_000_000);
        assert_eq!(d.capacity(), cap0, "the bucket buffer never grew");
        assert!(d.buckets() >= FLIGHT_BUCKETS / 2);
        let s = d.series(0, |v| v);
        let n: usize = s.iter().map(Vec::len).sum();
        assert!(n <= 2 * FLIGHT_BUCKETS, "{n} points");
        assert!(s.iter().flatten().any(|p| p.1 == 1e6 && (p.0 - 6543.21).abs() < 1e-9), "the spike survives");
        let (lo, hi) = d.extent(0);
        assert!((-1.0..-0.999).contains(&lo) && hi == 1e6, "{lo} {hi}");
        // The NaN stretch is a gap: two lines, none inside it.
        let g = d.series(1, |v| v);
        assert_eq!(g.len(), 2);
        assert!(g.iter().flatten().all(|p| !(4000.0..5000.0).contains(&p.0)));
        let tr = d.track();
        assert!(tr.len() <= FLIGHT_BUCKETS + 1);
        assert_eq!(tr.last().map(|p| p.0), Some(9999.99), "the last sample ends the track");
        assert!(tr.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn short_streams_are_kept_whole() {
        let mut d: Decimator<1> = Decimator::new(8);
        for i in 0..5 {
            d.push(i as f64, [0.0, 0.0], [i as f64 * 10.0]);
        }
        assert_eq!(d.series(0, |v| v), vec![vec![(0.0, 0.0), (1.0, 10.0), (2.0, 20.0), (3.0, 30.0), (4.0, 40.0)]]);
    }
}
