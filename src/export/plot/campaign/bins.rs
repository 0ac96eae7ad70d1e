//! The campaign page's data in flat memory: each picture keeps the first
//! [`FIRST_PASS`] values as they are, then fixes its range from them and
//! bins everything after to a fixed grid ([`Axis`]): the outcome scatter
//! ([`Scatter`]), the histograms ([`Histogram`]) and the margin against a
//! sweep's parameters ([`Sweep`] of [`Cell`]s). Values beyond the range are
//! counted, never dropped silently.

use super::{
    FIRST_PASS, HISTOGRAM_BINS, KINDS, SCATTER_GRID, SCATTER_MIN_SPAN_KM, SCATTER_WINDOW, SWEEP_BINS_1D, SWEEP_BINS_2D,
};
use crate::export::plot::style;

/// A binned axis: `n` equal bins over `lo..hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Axis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) n: usize,
}

impl Axis {
    /// Bins over the finite `values`: for sweep parameters (`grid`), one bin
    /// per distinct value centred on it when there are at most `max_bins`;
    /// otherwise `max_bins` over the range widened by `pad` of it.
    pub(super) fn over(values: impl Iterator<Item = f64> + Clone, max_bins: usize, grid: bool, pad: f64) -> Axis {
        let (mn, mx) = style::extent(values.clone());
        if !(mn.is_finite() && mx.is_finite()) {
            return Axis { lo: 0.0, hi: 1.0, n: max_bins.max(1) };
        }
        if grid {
            let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            let k = v.len();
            if k == 1 {
                let w = if mn == 0.0 { 0.5 } else { mn.abs() * 0.05 };
                return Axis { lo: mn - w, hi: mn + w, n: 1 };
            }
            if k <= max_bins {
                let step = (mx - mn) / (k - 1) as f64;
                return Axis { lo: mn - step / 2.0, hi: mx + step / 2.0, n: k };
            }
        }
        let (lo, hi) = style::padded(mn, mx, pad);
        Axis { lo, hi, n: max_bins.max(1) }
    }

    /// The axis widened about its middle to span at least `min`.
    pub(super) fn at_least(self, min: f64) -> Axis {
        let (lo, hi) = at_least(self.lo, self.hi, min);
        Axis { lo, hi, ..self }
    }

    /// The bin of `v`, `Err(false)` below the range, `Err(true)` above (NaN: below).
    pub(super) fn bin(&self, v: f64) -> Result<usize, bool> {
        if v.is_nan() || v < self.lo {
            return Err(false);
        }
        if v > self.hi {
            return Err(true);
        }
        let i = ((v - self.lo) / (self.hi - self.lo) * self.n as f64).floor();
        Ok((i as usize).min(self.n - 1))
    }

    pub(super) fn edge(&self, i: usize) -> f64 {
        self.lo + (self.hi - self.lo) * i as f64 / self.n as f64
    }

    pub(super) fn centre(&self, i: usize) -> f64 {
        self.lo + (self.hi - self.lo) * (i as f64 + 0.5) / self.n as f64
    }
}

/// A streaming histogram: the first pass held, then fixed bins.
#[derive(Debug, Clone, Default)]
pub(super) struct Histogram {
    pub(super) first: Vec<f64>,
    pub(super) fixed: Option<(Axis, Vec<u64>)>,
    pub(super) below: u64,
    pub(super) above: u64,
    pub(super) missing: u64,
    /// The finite values' count, least and greatest, over every value (not
    /// only the first pass): whether they are all one value.
    pub(super) seen: u64,
    pub(super) least: f64,
    pub(super) most: f64,
    /// Values beyond ± this are counted below or above, not binned (the
    /// apsides near a target, as the scatter shows them).
    pub(super) window: Option<f64>,
}

impl Histogram {
    pub(super) fn push(&mut self, v: f64) {
        if !v.is_finite() {
            self.missing += 1;
            return;
        }
        if let Some(w) = self.window.filter(|w| v.abs() > *w) {
            if v < -w {
                self.below += 1;
            } else {
                self.above += 1;
            }
            return;
        }
        if self.seen == 0 || v < self.least {
            self.least = v;
        }
        if self.seen == 0 || v > self.most {
            self.most = v;
        }
        self.seen += 1;
        if let Some((axis, counts)) = &mut self.fixed {
            match axis.bin(v) {
                Ok(i) => counts[i] += 1,
                Err(false) => self.below += 1,
                Err(true) => self.above += 1,
            }
            return;
        }
        self.first.push(v);
        if self.first.len() >= FIRST_PASS {
            // Room for later values beyond the first pass's range.
            let (axis, counts) = Self::bin_all(&self.first, 0.1);
            self.fixed = Some((axis, counts));
            self.first = Vec::new();
        }
    }

    pub(super) fn bin_all(values: &[f64], pad: f64) -> (Axis, Vec<u64>) {
        let axis = Axis::over(values.iter().copied(), HISTOGRAM_BINS, false, pad);
        let mut counts = vec![0; axis.n];
        for v in values {
            if let Ok(i) = axis.bin(*v) {
                counts[i] += 1;
            }
        }
        (axis, counts)
    }

    /// The bins to draw, and how many fell below and above them.
    pub(super) fn view(&self) -> (Axis, Vec<u64>, u64, u64) {
        match &self.fixed {
            Some((a, c)) => (*a, c.clone(), self.below, self.above),
            None => {
                let (a, c) = Self::bin_all(&self.first, 0.0);
                (a, c, self.below, self.above)
            }
        }
    }

    /// When every value prints the same to `decimals` (an inclination of
    /// 0.000 deg for every flight): (that value, how many, their spread).
    /// Bins of such values would be one bar on a meaningless axis.
    pub(super) fn single(&self, decimals: usize) -> Option<(f64, u64, f64)> {
        let same = format!("{:.*}", decimals, self.least) == format!("{:.*}", decimals, self.most);
        (self.seen > 0 && same).then_some((self.least, self.seen, self.most - self.least))
    }

    /// Values counted (the tests check that none is lost).
    #[cfg(test)]
    pub(super) fn count(&self) -> u64 {
        match &self.fixed {
            Some((_, c)) => c.iter().sum::<u64>() + self.below + self.above,
            None => self.first.len() as u64 + self.below + self.above,
        }
    }
}

/// Final periapsis against apoapsis (km), per outcome: points, then a density grid.
#[derive(Debug, Clone, Default)]
pub(super) struct Scatter {
    pub(super) first: Vec<(f64, f64, u8)>,
    pub(super) grid: Option<(Axis, Axis, Vec<[u32; KINDS]>)>,
    pub(super) outside: u64,
    pub(super) open: u64,
    /// The target (apoapsis, periapsis), km: inside the binned grid's range too.
    pub(super) target: Option<(f64, f64)>,
}

impl Scatter {
    pub(super) fn push(&mut self, apo_km: f64, peri_km: f64, outcome: usize) {
        if !(apo_km.is_finite() && peri_km.is_finite()) {
            self.open += 1;
            return;
        }
        // With a target, the picture is of the orbits near it: a flight whose
        // apsides are beyond SCATTER_WINDOW × the target's apoapsis altitude
        // (an escape, a fall from the pad with a periapsis near the centre)
        // is counted in the note, not drawn, so it cannot shrink the others
        // to a dot.
        if let Some((ta, _)) = self.target {
            let w = SCATTER_WINDOW * ta.abs().max(SCATTER_MIN_SPAN_KM);
            if apo_km.abs() > w || peri_km.abs() > w {
                self.outside += 1;
                return;
            }
        }
        if let Some((ax, ay, cells)) = &mut self.grid {
            match (ax.bin(apo_km), ay.bin(peri_km)) {
                (Ok(i), Ok(j)) => {
                    let c = &mut cells[j * ax.n + i][outcome];
                    *c = c.saturating_add(1);
                }
                _ => self.outside += 1,
            }
            return;
        }
        self.first.push((apo_km, peri_km, outcome as u8));
        if self.first.len() >= FIRST_PASS {
            // The range holds the target, as the unbinned picture's does.
            let t = self.target;
            let xs = self.first.iter().map(|p| p.0).chain(t.map(|t| t.0));
            let ys = self.first.iter().map(|p| p.1).chain(t.map(|t| t.1));
            let ax = Axis::over(xs, SCATTER_GRID.0, false, 0.1).at_least(SCATTER_MIN_SPAN_KM);
            let ay = Axis::over(ys, SCATTER_GRID.1, false, 0.1).at_least(SCATTER_MIN_SPAN_KM);
            let mut cells = vec![[0u32; KINDS]; ax.n * ay.n];
            for &(x, y, o) in &self.first {
                if let (Ok(i), Ok(j)) = (ax.bin(x), ay.bin(y)) {
                    cells[j * ax.n + i][usize::from(o)] += 1;
                }
            }
            self.grid = Some((ax, ay, cells));
            self.first = Vec::new();
        }
    }
}

/// Margin per sweep cell: sum, flights with a margin, flights without one.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Cell {
    pub(super) sum: f64,
    pub(super) n: u64,
    pub(super) failed: u64,
    pub(super) min: f64,
    pub(super) max: f64,
}

impl Cell {
    pub(super) fn add(&mut self, m: f64) {
        if m.is_finite() {
            if self.n == 0 || m < self.min {
                self.min = m;
            }
            if self.n == 0 || m > self.max {
                self.max = m;
            }
            self.sum += m;
            self.n += 1;
        } else {
            self.failed += 1;
        }
    }

    pub(super) fn mean(&self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

/// The margin against one or two parameters: the first pass, then a grid.
#[derive(Debug, Clone, Default)]
pub(super) struct Sweep {
    pub(super) dims: usize,
    pub(super) first: Vec<([f64; 2], f64)>,
    pub(super) grid: Option<(Axis, Axis, Vec<Cell>)>,
    pub(super) outside: u64,
}

impl Sweep {
    pub(super) fn push(&mut self, p: [f64; 2], margin: f64) {
        if let Some((ax, ay, cells)) = &mut self.grid {
            match (ax.bin(p[0]), ay.bin(p[1])) {
                (Ok(i), Ok(j)) => cells[j * ax.n + i].add(margin),
                _ => self.outside += 1,
            }
            return;
        }
        self.first.push((p, margin));
        if self.first.len() >= FIRST_PASS {
            self.grid = Some(self.bin_all(0.1));
            self.first = Vec::new();
        }
    }

    pub(super) fn bin_all(&self, pad: f64) -> (Axis, Axis, Vec<Cell>) {
        let max = if self.dims == 1 { SWEEP_BINS_1D } else { SWEEP_BINS_2D };
        let ax = Axis::over(self.first.iter().map(|q| q.0[0]), max, true, pad);
        let ay = if self.dims == 1 {
            Axis { lo: 0.0, hi: 1.0, n: 1 }
        } else {
            Axis::over(self.first.iter().map(|q| q.0[1]), max, true, pad)
        };
        let mut cells = vec![Cell::default(); ax.n * ay.n];
        for (p, m) in &self.first {
            let j = if self.dims == 1 { Ok(0) } else { ay.bin(p[1]) };
            if let (Ok(i), Ok(j)) = (ax.bin(p[0]), j) {
                cells[j * ax.n + i].add(*m);
            }
        }
        (ax, ay, cells)
    }

    pub(super) fn view(&self) -> (Axis, Axis, Vec<Cell>) {
        match &self.grid {
            Some((a, b, c)) => (*a, *b, c.clone()),
            None => self.bin_all(0.0),
        }
    }
}

/// `lo..hi` widened about its middle to span at least `min`.
pub(super) fn at_least(lo: f64, hi: f64, min: f64) -> (f64, f64) {
    if hi - lo >= min {
        return (lo, hi);
    }
    let mid = 0.5 * (lo + hi);
    (mid - 0.5 * min, mid + 0.5 * min)
}
