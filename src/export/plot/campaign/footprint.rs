//! The Monte Carlo page's footprint row (`montecarlo --drop-zones --plot`):
//! a panel per dropped item (the first [`MAX_PANELS`]), its impact points
//! (a uniform sample of [`MAX_MAP_IMPACTS`], as the maps keep them) in km east and
//! north of the mean impact point, and its 1σ, 2σ, 3σ ellipses from the
//! streamed footprint (docs/equations.md, "Impact footprints"). Both axes
//! have the same scale, so an ellipse's shape and azimuth are as on the ground.

use super::super::style::{self, anchored, text, BLUE, INK, ORANGE, RED};
use super::super::PlotError;
use crate::export::footprint::{ImpactPoints, MAX_MAP_IMPACTS};
use ascent_core::batch::{Footprint, Footprints, Spread};
use ascent_core::Drop;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Most items drawn (a panel each).
pub const MAX_PANELS: usize = 4;

/// Points on each ellipse.
const OUTLINE: usize = 120;

/// The footprints and the points of the row, fed one flight's drops at a time.
#[derive(Debug, Clone)]
pub struct FootprintRow {
    footprints: Footprints,
    points: ImpactPoints,
}

/// East and north of (`lat`, `lon`) from the mean point of `s`, km, by the
/// footprint's orthographic projection.
fn east_north(s: &Spread, radius_m: f64, lat: f64, lon: f64) -> (f64, f64) {
    let up = |la: f64, lo: f64| {
        let (sf, cf) = la.to_radians().sin_cos();
        let (sl, cl) = lo.to_radians().sin_cos();
        [cf * cl, cf * sl, sf]
    };
    let p = up(lat, lon);
    let (sf, cf) = s.latitude_deg.to_radians().sin_cos();
    let (sl, cl) = s.longitude_deg.to_radians().sin_cos();
    let (e, n) = ([-sl, cl, 0.0], [-sf * cl, -sf * sl, cf]);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    (radius_m * dot(p, e) / 1e3, radius_m * dot(p, n) / 1e3)
}

impl FootprintRow {
    /// None yet, on the sphere of `radius_m`.
    pub fn new(radius_m: f64) -> Self {
        FootprintRow { footprints: Footprints::new(radius_m), points: ImpactPoints::default() }
    }

    /// The drops of flight `index`.
    pub fn push(&mut self, index: u64, drops: &[Drop]) {
        self.footprints.observe(drops);
        self.points.observe(index, drops);
    }

    /// The row: a panel per item, or a line saying nothing came down.
    pub fn draw(&self, area: &DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError> {
        let items: Vec<&Footprint> =
            self.footprints.items().iter().filter(|f| f.scatter.count() > 0).take(MAX_PANELS).collect();
        if items.is_empty() {
            area.draw_text(
                "Impact footprints: no dropped item reached the ground",
                &anchored(style::PANEL, HPos::Left, VPos::Top),
                (24, 24),
            )?;
            return Ok(());
        }
        let cells = area.split_evenly((1, items.len()));
        for (cell, it) in cells.iter().zip(items) {
            self.panel(cell, it)?;
        }
        Ok(())
    }

    fn panel(&self, area: &DrawingArea<SVGBackend, Shift>, it: &Footprint) -> Result<(), PlotError> {
        let Some(s) = it.scatter.spread() else { return Ok(()) };
        let r = self.footprints.radius_m();
        let pts: Vec<(f64, f64)> = self.points.of(it).iter().map(|p| east_north(&s, r, p[1], p[0])).collect();
        let rings: Vec<Vec<(f64, f64)>> = s.ellipses.iter().map(outline).collect();
        // A square-ish window in km, equal scales: the half-width covers every point and the 3σ ellipse.
        let half = pts.iter().chain(rings.iter().flatten()).map(|p| p.0.abs().max(p.1.abs())).fold(0.0, f64::max);
        let half = if half > 0.0 { 1.15 * half } else { 1.0 };
        let (w, h) = area.dim_in_pixel();
        let aspect = f64::from(w.saturating_sub(130).max(1)) / f64::from(h.saturating_sub(110).max(1));
        let (hx, hy) = if aspect >= 1.0 { (half * aspect, half) } else { (half, half / aspect) };
        let caption = format!("Impacts: {} ({} of {} drops)", it.name, it.impacts, drops(it));
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .margin_right(28)
            .caption(caption, text(style::PANEL))
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(-hx..hx, -hy..hy)?;
        style::mesh(&mut chart, "km east of the mean impact point", "km north").x_labels(7).y_labels(7).draw()?;
        let shown = if it.impacts as usize > MAX_MAP_IMPACTS {
            format!("impact points ({MAX_MAP_IMPACTS} drawn at random)")
        } else {
            "impact points".to_string()
        };
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, BLUE.mix(0.5).filled())))?
            .label(shown)
            .legend(|(x, y)| Circle::new((x + 11, y), 4, BLUE.filled()));
        for ((e, ring), colour) in s.ellipses.iter().zip(&rings).zip([RED, ORANGE, INK]) {
            let mut closed = ring.clone();
            if let Some(&first) = ring.first() {
                closed.push(first);
            }
            chart
                .draw_series([PathElement::new(closed, colour.stroke_width(2))])?
                .label(format!(
                    "{}σ ({:.1} %): {} × {} km",
                    e.sigma,
                    100.0 * e.probability,
                    style::tick(e.semi_major_m / 1e3),
                    style::tick(e.semi_minor_m / 1e3)
                ))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 22, y)], colour.stroke_width(2)));
        }
        chart
            .draw_series([Cross::new((0.0, 0.0), 7, INK.stroke_width(2))])?
            .label(format!("mean {:.3}°, {:.3}°", s.latitude_deg, s.longitude_deg))
            .legend(|(x, y)| Cross::new((x + 11, y), 5, INK.stroke_width(2)));
        style::series_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    }
}

/// All of an item's drops, whatever their fate.
fn drops(it: &Footprint) -> u64 {
    it.impacts + it.re_entries + it.orbiting + it.aloft
}

/// An ellipse's outline in the east/north plane, km (not closed).
fn outline(e: &ascent_core::batch::Ellipse) -> Vec<(f64, f64)> {
    let from_east = (90.0 - e.azimuth_deg).to_radians();
    let (c, s) = (from_east.cos(), from_east.sin());
    (0..OUTLINE)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / OUTLINE as f64;
            let (u, v) = (e.semi_major_m * t.cos() / 1e3, e.semi_minor_m * t.sin() / 1e3);
            (c * u - s * v, s * u + c * v)
        })
        .collect()
}
