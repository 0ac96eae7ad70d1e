//! The flight page's map panel: the ground track, the vacuum IIP track, the
//! launch site and the drop points (`--drop-zones`) over the coastlines of
//! Natural Earth's 1:110m land (public domain; `data/land-110m.txt`, made by
//! `tools/land_from_topojson.py` from the npm package world-atlas 2.0.2; see
//! `data/README.md`; for the Earth only). Equirectangular, longitude east and latitude north in
//! degrees, the longitude's scale shrunk by cos φ at the view's middle so a
//! kilometre east is as long as one north there. Longitudes are unwrapped
//! from the first point on, so a track across the antimeridian stays
//! continuous; the coastlines are drawn shifted by whole turns to fill the
//! view, each segment clipped to it.
//!
//! The tracks keep at most [`MAX_TRAIL`] points each (every other point
//! dropped and the stride doubled past that), so memory is flat in the
//! flight's length.

use super::style::{self, text, BLUE, GREY, INK, ORANGE, PURPLE, RED};
use super::PlotError;
use ascent_core::{Flight, Sample};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The land rings, as the file holds them.
const LAND: &str = include_str!("../../../data/land-110m.txt");

/// Most points kept per track.
pub const MAX_TRAIL: usize = 4096;

/// A track's points (longitude unwrapped, latitude), thinned by halving.
#[derive(Debug, Clone, Default)]
struct Trail {
    pts: Vec<(f64, f64)>,
    stride: usize,
    seen: usize,
    /// A gap (no IIP) since the last point kept: a new part starts.
    parts: Vec<usize>,
    gap: bool,
}

impl Trail {
    fn push(&mut self, p: Option<(f64, f64)>, unwrap_from: Option<f64>) {
        let stride = self.stride.max(1);
        let due = self.seen.is_multiple_of(stride);
        self.seen += 1;
        let Some((lon, lat)) = p.filter(|p| p.0.is_finite() && p.1.is_finite()) else {
            self.gap = true;
            return;
        };
        if !due {
            return;
        }
        let reference = self.pts.last().map(|q| q.0).or(unwrap_from).unwrap_or(lon);
        let lon = lon + 360.0 * ((reference - lon) / 360.0).round();
        if self.gap || self.pts.is_empty() {
            self.parts.push(self.pts.len());
            self.gap = false;
        }
        self.pts.push((lon, lat));
        if self.pts.len() > MAX_TRAIL {
            // Keep the even points; a part's start moves to its first kept point.
            self.pts = self.pts.iter().step_by(2).copied().collect();
            for s in &mut self.parts {
                *s = s.div_ceil(2);
            }
            self.parts.dedup();
            self.stride = stride * 2;
        }
    }

    fn lines(&self) -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        for (i, &s) in self.parts.iter().enumerate() {
            let e = self.parts.get(i + 1).copied().unwrap_or(self.pts.len());
            if s < e {
                out.push(self.pts[s..e].to_vec());
            }
        }
        out
    }
}

/// The ground track and the IIP track of a flight, fed sample by sample.
#[derive(Debug, Clone, Default)]
pub struct GroundMap {
    ground: Trail,
    iip: Trail,
    /// Whether the body is the Earth (the coastlines are drawn only then).
    earth: bool,
}

impl GroundMap {
    /// The map of a flight around `body`: the Earth's coastlines only for
    /// the Earth (a preset named `earth…` of the Earth's radius, to 1 %).
    pub fn new(body: &ascent_core::Body) -> Self {
        let earth =
            body.name.starts_with("earth") && (body.radius_m / ascent_core::Body::earth().radius_m - 1.0).abs() < 0.01;
        GroundMap { earth, ..GroundMap::default() }
    }

    /// One telemetry sample.
    pub fn observe(&mut self, s: &Sample) {
        self.ground.push(Some((s.longitude_deg, s.latitude_deg)), None);
        let site = self.ground.pts.first().map(|p| p.0);
        let iip = s.iip_latitude_deg.is_finite().then_some((s.iip_longitude_deg, s.iip_latitude_deg));
        self.iip.push(iip, self.ground.pts.last().map(|p| p.0).or(site));
    }

    /// The panel, with the flight's drop points.
    pub fn draw(&self, area: &DrawingArea<SVGBackend, Shift>, flight: &Flight) -> Result<(), PlotError> {
        let near = self.ground.pts.last().or(self.ground.pts.first()).map_or(0.0, |p| p.0);
        let unwrap = |lon: f64| lon + 360.0 * ((near - lon) / 360.0).round();
        let drops: Vec<(String, (f64, f64))> = flight
            .drops
            .iter()
            .flatten()
            .filter_map(|d| d.point.map(|p| (d.name.clone(), (unwrap(p.longitude_deg), p.latitude_deg))))
            .collect();
        let ground = self.ground.lines();
        let iip = self.iip.lines();
        let all = || ground.iter().flatten().chain(iip.iter().flatten()).chain(drops.iter().map(|d| &d.1));
        let (x0, x1) = style::extent(all().map(|p| p.0));
        let (y0, y1) = style::extent(all().map(|p| p.1));
        let (margin, x_lab, y_lab) = (16u32, 56u32, 96u32);
        let (w, h) = area.dim_in_pixel();
        let (pw, ph) = (w.saturating_sub(2 * margin + y_lab) as f64, h.saturating_sub(2 * margin + x_lab + 40) as f64);
        let ((xa, xb), (ya, yb)) = view((x0, x1), (y0, y1), (pw, ph));
        let caption = if self.earth {
            "Ground track over the coastlines (Natural Earth 1:110m)"
        } else {
            "Ground track (no coastlines: the body is not the Earth)"
        };
        let mut chart = ChartBuilder::on(area)
            .margin(margin)
            .caption(caption, text(style::PANEL))
            .x_label_area_size(x_lab)
            .y_label_area_size(y_lab)
            .build_cartesian_2d(xa..xb, ya..yb)?;
        style::mesh(&mut chart, "longitude (deg east, on the rotating body)", "latitude (deg north)").draw()?;
        if self.earth {
            let coast = coastlines((xa, xb), (ya, yb));
            chart
                .draw_series(coast.into_iter().map(|seg| PathElement::new(seg, GREY.stroke_width(1))))?
                .label("coastline")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], GREY.stroke_width(1)));
        }
        for (k, line) in ground.iter().enumerate() {
            let s = chart.draw_series([PathElement::new(line.clone(), BLUE.stroke_width(3))])?;
            if k == 0 {
                s.label("ground track").legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], BLUE.stroke_width(3)));
            }
        }
        for (k, line) in iip.iter().enumerate() {
            let s = chart.draw_series([PathElement::new(line.clone(), ORANGE.stroke_width(2))])?;
            if k == 0 {
                s.label("impact point (vacuum IIP)")
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], ORANGE.stroke_width(2)));
            }
        }
        if let Some(&site) = self.ground.pts.first() {
            chart
                .draw_series([TriangleMarker::new(site, 9, INK.filled())])?
                .label("launch site")
                .legend(|(x, y)| TriangleMarker::new((x + 11, y), 6, INK.filled()));
        }
        for (k, (name, p)) in drops.iter().enumerate() {
            let s = chart.draw_series([EmptyElement::at(*p)
                + Cross::new((0, 0), 7, RED.stroke_width(3))
                + Text::new(name.clone(), (10, 4 + 20 * k as i32), text(style::TICK).color(&PURPLE))])?;
            if k == 0 {
                s.label("drop points (--drop-zones)").legend(|(x, y)| Cross::new((x + 11, y), 5, RED.stroke_width(3)));
            }
        }
        style::series_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}

/// The view, deg: the extent padded (at least 4° each way), then widened on
/// the short axis so that a degree of longitude is cos φ of a degree of
/// latitude on screen (φ the view's middle latitude); latitudes within ±90.
fn view(x: (f64, f64), y: (f64, f64), pixels: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let (x, y) = if x.0.is_finite() { (x, y) } else { ((-10.0, 10.0), (-10.0, 10.0)) };
    let span = (x.1 - x.0).max(y.1 - y.0).max(8.0);
    let (mut xa, mut xb) = (x.0 - 0.1 * span, x.1 + 0.1 * span);
    let (mut ya, mut yb) = (y.0 - 0.1 * span, y.1 + 0.1 * span);
    let c = ((ya + yb) / 2.0).to_radians().cos().max(0.2);
    let (kx, ky) = ((xb - xa) * c / pixels.0.max(1.0), (yb - ya) / pixels.1.max(1.0));
    if kx > ky {
        let grow = (kx * pixels.1 - (yb - ya)) / 2.0;
        (ya, yb) = (ya - grow, yb + grow);
    } else {
        let grow = (ky * pixels.0 / c - (xb - xa)) / 2.0;
        (xa, xb) = (xa - grow, xb + grow);
    }
    // Past a pole the view slides back (its height kept while it fits).
    if yb > 90.0 {
        (ya, yb) = ((ya - (yb - 90.0)).max(-90.0), 90.0);
    }
    if ya < -90.0 {
        (ya, yb) = (-90.0, (yb + (-90.0 - ya)).min(90.0));
    }
    ((xa, xb), (ya, yb))
}

/// The land rings' segments inside the view, shifted by whole turns.
fn coastlines(x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let rings: Vec<Vec<(f64, f64)>> = LAND
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .filter_map(|p| {
                    let (a, b) = p.split_once(',')?;
                    Some((a.parse().ok()?, b.parse().ok()?))
                })
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    let first = ((x.0 + 180.0) / 360.0).floor() as i64;
    let last = ((x.1 + 180.0) / 360.0).floor() as i64;
    for turn in first.max(-3)..=last.min(3) {
        let shift = 360.0 * turn as f64;
        for ring in &rings {
            let mut run: Vec<(f64, f64)> = Vec::new();
            for w in ring.windows(2) {
                let (a, b) = ((w[0].0 + shift, w[0].1), (w[1].0 + shift, w[1].1));
                // A ring across the antimeridian (Fiji, Chukotka) jumps there: no segment.
                let hop = if (b.0 - a.0).abs() > 180.0 { None } else { clip(a, b, x, y) };
                match hop {
                    Some((p, q)) => {
                        if run.last() != Some(&p) && !run.is_empty() {
                            out.push(std::mem::take(&mut run));
                        }
                        if run.is_empty() {
                            run.push(p);
                        }
                        run.push(q);
                    }
                    None => {
                        if run.len() >= 2 {
                            out.push(std::mem::take(&mut run));
                        }
                        run.clear();
                    }
                }
            }
            if run.len() >= 2 {
                out.push(run);
            }
        }
    }
    out
}

/// The part of segment a–b inside the box x × y (Liang–Barsky), if any.
fn clip(a: (f64, f64), b: (f64, f64), x: (f64, f64), y: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x.0), (dx, x.1 - a.0), (-dy, a.1 - y.0), (dy, y.1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_land_file_is_natural_earths_and_small() {
        assert!(LAND.len() < 300_000);
        let rings = LAND.lines().filter(|l| !l.starts_with('#')).count();
        assert!(rings > 100, "{rings}");
        // Florida's tip and Cape Canaveral's coast are in the 110m land.
        let segs = coastlines((-82.0, -79.0), (24.0, 30.0));
        assert!(!segs.is_empty());
        assert!(segs.iter().flatten().all(|p| (-82.0..=-79.0).contains(&p.0) && (24.0..=30.0).contains(&p.1)));
        // Fiji's ring crosses the antimeridian: no segment spans the world at its latitude.
        let world = coastlines((-180.0, 180.0), (-30.0, 30.0));
        assert!(world.iter().all(|s| s.windows(2).all(|w| (w[1].0 - w[0].0).abs() < 90.0)));
    }

    #[test]
    fn a_track_across_the_antimeridian_stays_continuous_and_thins() {
        let mut t = Trail::default();
        for i in 0..(3 * MAX_TRAIL) {
            let lon = 170.0 + 20.0 * i as f64 / (3 * MAX_TRAIL) as f64;
            let lon = if lon >= 180.0 { lon - 360.0 } else { lon };
            t.push(Some((lon, 0.0)), None);
        }
        assert!(t.pts.len() <= MAX_TRAIL);
        assert!(t.pts.windows(2).all(|w| (w[1].0 - w[0].0).abs() < 1.0), "unwrapped");
        assert!(t.pts.last().unwrap().0 > 180.0);
    }

    #[test]
    fn segments_are_clipped_to_the_view() {
        assert_eq!(clip((0.0, 0.0), (2.0, 0.0), (1.0, 3.0), (-1.0, 1.0)), Some(((1.0, 0.0), (2.0, 0.0))));
        assert_eq!(clip((0.0, 5.0), (2.0, 5.0), (0.0, 3.0), (-1.0, 1.0)), None);
    }
}
