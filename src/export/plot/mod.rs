//! SVG plots (the `plot` feature, on by default): a flight's page
//! ([`flight::FlightPlot`], fed by the telemetry sink) and a campaign's page
//! ([`campaign::CampaignPlot`], fed one [`campaign::CampaignPoint`] per
//! flight). Both take their data as a stream and keep a bounded amount of it
//! (decimated per series, or binned to a fixed grid), so a long flight or a
//! 10⁶-flight campaign plots with flat memory. Drawing is `plotters`' SVG
//! backend: pure Rust, no fonts or system libraries (the viewer lays out
//! the text). The same input gives the same bytes.

pub mod campaign;
mod decimate;
pub mod flight;
#[cfg(test)]
mod gallery;
mod ground;
mod style;

use crate::output::Output;
use anyhow::{Context, Result};
use std::fmt;
use std::io::Write;

/// Write a page to an output opened with [`crate::output::create_for`]
/// (`"--plot"`), and commit it: the one way every command writes its plot.
pub fn write_page(mut out: Output, svg: &str) -> Result<()> {
    let shown = out.path().display().to_string();
    out.write_all(svg.as_bytes()).with_context(|| format!("cannot write {shown}"))?;
    out.commit()
}

/// A plot could not be drawn (a backend error, reported as text).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot draw the plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        PlotError(e.to_string())
    }
}
