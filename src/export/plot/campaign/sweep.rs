//! The campaign page's sweep panels: the margin against one swept field
//! (a line with each bin's min–max, failures crossed) or over two (a heat
//! map with its colour bar, failed cells crossed).

use super::bins::{Cell, Sweep};
use super::{names, notes, CampaignPlot, MARGIN_AXIS};
use crate::export::plot::style::{self, anchored, text, GREEN, RED};
use crate::export::plot::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

impl CampaignPlot {
    pub(super) fn sweep_line(&self, area: &DrawingArea<SVGBackend, Shift>, s: &Sweep) -> Result<(), PlotError> {
        let (ax, _, cells) = s.view();
        let pts: Vec<(f64, Cell)> = (0..ax.n).map(|i| (ax.centre(i), cells[i])).collect();
        let (y0, y1) = style::extent(pts.iter().filter(|p| p.1.n > 0).flat_map(|p| [p.1.min, p.1.max]));
        let (y0, y1) = style::padded(y0, y1, 0.08);
        let name = self.setup.parameters.first().map_or("parameter", String::as_str);
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .margin_right(28)
            .caption(format!("Propellant margin against {name}"), text(style::PANEL))
            .x_label_area_size(56)
            .y_label_area_size(96)
            .build_cartesian_2d(ax.lo..ax.hi, y0..y1)?;
        style::mesh(&mut chart, &names::axis_label(name), MARGIN_AXIS).draw()?;
        // Runs of bins with a margin are lines; a bin with only failed flights breaks them.
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut run = Vec::new();
        for (x, c) in &pts {
            match c.mean() {
                Some(m) => run.push((*x, m)),
                None if !run.is_empty() => runs.push(std::mem::take(&mut run)),
                None => {}
            }
        }
        runs.push(run);
        for (i, run) in runs.iter().filter(|r| !r.is_empty()).enumerate() {
            let s = chart.draw_series(LineSeries::new(run.iter().copied(), GREEN.stroke_width(3)))?;
            if i == 0 {
                s.label("mean margin").legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], GREEN.stroke_width(3)));
            }
        }
        let spread: Vec<&(f64, Cell)> = pts.iter().filter(|p| p.1.n > 1 && p.1.max > p.1.min).collect();
        if !spread.is_empty() {
            chart
                .draw_series(
                    spread
                        .iter()
                        .map(|p| PathElement::new([(p.0, p.1.min), (p.0, p.1.max)], GREEN.mix(0.5).stroke_width(2))),
                )?
                .label("min–max in the bin")
                .legend(|(x, y)| PathElement::new([(x + 11, y - 7), (x + 11, y + 7)], GREEN.mix(0.5).stroke_width(2)));
        }
        let failed: Vec<f64> = pts.iter().filter(|p| p.1.n == 0 && p.1.failed > 0).map(|p| p.0).collect();
        if !failed.is_empty() {
            chart
                .draw_series(
                    failed.into_iter().map(|x| Cross::new((x, y0 + 0.04 * (y1 - y0)), 7, RED.stroke_width(2))),
                )?
                .label("no margin (flight failed)")
                .legend(|(x, y)| Cross::new((x + 11, y), 6, RED.stroke_width(2)));
        }
        let note = notes(0, s.outside + self.mismatched, 0, "");
        if !note.is_empty() {
            chart.draw_series([EmptyElement::at((ax.lo, y0))
                + Text::new(note, (10, -6), anchored(style::TICK, HPos::Left, VPos::Bottom))])?;
        }
        style::series_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }

    pub(super) fn sweep_map(&self, area: &DrawingArea<SVGBackend, Shift>, s: &Sweep) -> Result<(), PlotError> {
        let (ax, ay, cells) = s.view();
        let (m0, m1) = style::extent(cells.iter().filter_map(Cell::mean));
        let (m0, m1) = if m0 < m1 { (m0, m1) } else { style::padded(m0, m1, 0.0) };
        let (map, bar) = area.split_horizontally(area.dim_in_pixel().0.saturating_sub(150));
        let xn = self.setup.parameters.first().map_or("parameter 1", String::as_str);
        let yn = self.setup.parameters.get(1).map_or("parameter 2", String::as_str);
        let mut chart = ChartBuilder::on(&map)
            .margin(14)
            .caption("Propellant margin (kg) over the sweep", text(style::PANEL))
            .x_label_area_size(56)
            .y_label_area_size(96)
            .build_cartesian_2d(ax.lo..ax.hi, ay.lo..ay.hi)?;
        style::mesh(&mut chart, &names::axis_label(xn), &names::axis_label(yn)).disable_mesh().draw()?;
        for j in 0..ay.n {
            for i in 0..ax.n {
                let c = &cells[j * ax.n + i];
                let r = [(ax.edge(i), ay.edge(j)), (ax.edge(i + 1), ay.edge(j + 1))];
                match c.mean() {
                    Some(m) => {
                        chart.draw_series([Rectangle::new(r, style::ramp((m - m0) / (m1 - m0)).filled())])?;
                    }
                    None if c.failed > 0 => {
                        chart.draw_series([Rectangle::new(r, RGBColor(215, 215, 215).filled())])?;
                        let centre = (ax.centre(i), ay.centre(j));
                        chart.draw_series([Cross::new(centre, 5, RED.stroke_width(2))])?;
                    }
                    None => {}
                }
            }
        }
        // The colour bar, with the scale's ends and middle, and the failure key.
        let (_, bh) = bar.dim_in_pixel();
        let (top, bottom) = (70i32, bh as i32 - 150);
        let steps = 64;
        let at = |f: f64| bottom - ((bottom - top) as f64 * f).round() as i32;
        for k in 0..steps {
            let (f0, f1) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            // Each step reaches the next one's edge: no gaps in the bar.
            bar.draw(&Rectangle::new([(14, at(f1)), (44, at(f0))], style::ramp((f0 + f1) / 2.0).filled()))?;
        }
        for f in [0.0, 0.5, 1.0] {
            let y = at(f);
            let v = m0 + f * (m1 - m0);
            // Whole kilograms once the scale spans tens of them (not 1535.357).
            let label = if m1 - m0 >= 10.0 { format!("{v:.0}") } else { style::tick(v) };
            bar.draw_text(&label, &anchored(style::TICK, HPos::Left, VPos::Center), (50, y))?;
        }
        bar.draw_text("kg", &anchored(style::TICK, HPos::Left, VPos::Bottom), (14, top - 8))?;
        bar.draw(&Rectangle::new([(14, bottom + 30), (44, bottom + 50)], RGBColor(215, 215, 215).filled()))?;
        bar.draw(&Cross::new((29, bottom + 40), 5, RED.stroke_width(2)))?;
        bar.draw_text("failed", &anchored(style::TICK, HPos::Left, VPos::Center), (50, bottom + 40))?;
        let note = notes(0, s.outside + self.mismatched, 0, "");
        if !note.is_empty() {
            bar.draw_text(&note, &anchored(style::TICK, HPos::Left, VPos::Top), (14, bottom + 64))?;
        }
        Ok(())
    }
}
