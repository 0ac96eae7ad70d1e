//! The campaign page's histograms.

use super::bins::Axis;
use crate::export::plot::style::{self, anchored, text};
use crate::export::plot::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

pub(super) fn histogram(
    area: &DrawingArea<SVGBackend, Shift>,
    title: &str,
    x_desc: &str,
    axis: Axis,
    counts: &[u64],
    note: &str,
    colour: RGBColor,
) -> Result<(), PlotError> {
    let most = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .margin_right(28)
        .caption(title, text(style::PANEL))
        .x_label_area_size(56)
        .y_label_area_size(96)
        .build_cartesian_2d(axis.lo..axis.hi, 0.0..most * 1.12)?;
    style::mesh(&mut chart, x_desc, "flights").disable_x_mesh().x_labels(7).draw()?;
    chart.draw_series(counts.iter().enumerate().filter(|(_, n)| **n > 0).map(|(i, n)| {
        Rectangle::new([(axis.edge(i), 0.0), (axis.edge(i + 1), *n as f64)], colour.mix(0.85).filled())
    }))?;
    chart.draw_series(
        counts
            .iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(i, n)| Rectangle::new([(axis.edge(i), 0.0), (axis.edge(i + 1), *n as f64)], WHITE.stroke_width(1))),
    )?;
    if !note.is_empty() {
        chart.draw_series([EmptyElement::at((axis.lo, most * 1.12))
            + Text::new(note.to_string(), (10, 6), anchored(style::TICK, HPos::Left, VPos::Top))])?;
    }
    Ok(())
}
