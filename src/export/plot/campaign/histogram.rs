//! The campaign page's histograms: 40 bins of a final number, the values
//! outside them and the flights without one counted in a note; when every
//! flight has the same value, a sentence saying so instead of one bar on a
//! meaningless axis.

use super::bins::Histogram;
use super::notes;
use crate::export::plot::style::{self, anchored, text};
use crate::export::plot::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Decimals a single value is given in (and to which values are "the same").
pub(super) const SINGLE_DECIMALS: usize = 3;

/// What a histogram shows: its title, axis, unit, the flights counted
/// (`flights in orbit`, said when some are missing), what the missing
/// lack, and its colour.
#[derive(Debug, Clone, Copy)]
pub(super) struct Spec<'a> {
    pub(super) title: &'a str,
    pub(super) x_desc: &'a str,
    pub(super) unit: &'a str,
    pub(super) who: &'a str,
    pub(super) missing: &'a str,
    pub(super) colour: RGBColor,
}

/// "all 2000 flights at 0.000 deg", with the spread when not exactly one value.
pub(super) fn single_text(spec: &Spec, h: &Histogram, (v, n, spread): (f64, u64, f64)) -> String {
    let who = if h.missing > 0 { spec.who } else { "flights" };
    let v = if v == 0.0 { 0.0 } else { v };
    let mut s = format!("all {n} {who} at {v:.*} {}", SINGLE_DECIMALS, spec.unit);
    if spread > 0.0 {
        s += &format!(" (within {} {})", style::tick(spread), spec.unit);
    }
    s
}

pub(super) fn histogram(area: &DrawingArea<SVGBackend, Shift>, spec: &Spec, h: &Histogram) -> Result<(), PlotError> {
    let (axis, counts, below, above) = h.view();
    let note = notes(below, above, h.missing, spec.missing);
    if let Some(single) = h.single(SINGLE_DECIMALS) {
        let (w, ht) = area.dim_in_pixel();
        let (cx, cy) = (w as i32 / 2, ht as i32 / 2);
        area.draw_text(spec.title, &anchored(style::PANEL, HPos::Center, VPos::Top), (cx, 14))?;
        area.draw(&Rectangle::new([(40, 60), (w as i32 - 40, ht as i32 - 30)], style::GREY.mix(0.4)))?;
        let line = single_text(spec, h, single);
        area.draw_text(&line, &anchored(style::PANEL, HPos::Center, VPos::Center), (cx, cy - 16))?;
        area.draw_text(spec.x_desc, &anchored(style::AXIS, HPos::Center, VPos::Center), (cx, cy + 22))?;
        let why = if single.2 > 0.0 { "(a spread too small to draw)" } else { "(no spread to draw)" };
        area.draw_text(why, &anchored(style::TICK, HPos::Center, VPos::Center), (cx, cy + 52))?;
        if !note.is_empty() {
            area.draw_text(&note, &anchored(style::TICK, HPos::Center, VPos::Center), (cx, cy + 80))?;
        }
        return Ok(());
    }
    let most = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .margin_right(28)
        .caption(spec.title, text(style::PANEL))
        .x_label_area_size(56)
        .y_label_area_size(96)
        .build_cartesian_2d(axis.lo..axis.hi, 0.0..most * 1.12)?;
    style::mesh(&mut chart, spec.x_desc, "flights").disable_x_mesh().x_labels(7).draw()?;
    let bars = || counts.iter().enumerate().filter(|(_, n)| **n > 0);
    let rect = |(i, n): (usize, &u64)| [(axis.edge(i), 0.0), (axis.edge(i + 1), *n as f64)];
    chart.draw_series(bars().map(|b| Rectangle::new(rect(b), spec.colour.mix(0.85).filled())))?;
    chart.draw_series(bars().map(|b| Rectangle::new(rect(b), WHITE.stroke_width(1))))?;
    if !note.is_empty() {
        chart.draw_series([EmptyElement::at((axis.lo, most * 1.12))
            + Text::new(note, (10, 6), anchored(style::TICK, HPos::Left, VPos::Top))])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::tests::texts;
    use super::super::{CampaignPlot, CampaignPoint, CampaignSetup, FIRST_PASS};
    use ascent_core::Outcome;

    fn flight(i: u64, inclination_deg: f64, apoapsis_m: f64) -> CampaignPoint<'static> {
        CampaignPoint {
            outcome: Outcome::Orbit.into(),
            apoapsis_m,
            periapsis_m: 80_000.0,
            inclination_deg,
            margin_kg: 100.0 + (i % 50) as f64,
            params: &[],
        }
    }

    #[test]
    fn one_value_for_every_flight_is_said_not_drawn_as_one_bar() {
        // Past the first pass too: the extremes are kept over every flight, in flat memory.
        for n in [2000u64, FIRST_PASS as u64 + 500] {
            let setup = CampaignSetup { target_m: Some((80_000.0, 80_000.0)), ..CampaignSetup::default() };
            let mut plot = CampaignPlot::new(setup);
            for i in 0..n {
                plot.push(&flight(i, 0.0, 97_000.0 + (i % 100) as f64));
            }
            let t = texts(&plot.render().unwrap());
            let has = |s: &str| t.iter().any(|x| x == s);
            assert!(has(&format!("all {n} flights at 0.000 deg")), "{t:?}");
            assert!(has(&format!("all {n} flights at 80.000 km")), "the periapsis too");
            for title in
                ["Final apoapsis", "Final periapsis", "Final inclination", "Propellant margin (propellant_left_kg)"]
            {
                assert!(has(title), "{title}");
            }
            // The apoapsis and the margin spread: drawn, with their axes.
            assert!(has("apoapsis altitude (km)") && has("propellant left (kg), flights in orbit"));
            assert!(!t.iter().any(|x| x.starts_with("all ") && x.ends_with(" kg")), "the margin is a histogram");
        }
    }

    #[test]
    fn a_spread_too_small_to_print_is_one_value_with_its_spread_and_missing_flights_are_said() {
        let mut plot = CampaignPlot::new(CampaignSetup::default());
        for i in 0..100u64 {
            plot.push(&flight(i, 28.5 + 1e-7 * i as f64, 97_000.0 + i as f64));
        }
        plot.push(&CampaignPoint { inclination_deg: f64::NAN, ..flight(0, 0.0, f64::INFINITY) });
        let t = texts(&plot.render().unwrap());
        assert!(t.iter().any(|x| x == "all 100 flights with an orbit at 28.500 deg (within 9.9e-6 deg)"), "{t:?}");
        assert!(t.iter().any(|x| x == "1 without an orbit"));
        assert!(t.iter().any(|x| x == "1 open or without an orbit"), "the open orbit's apoapsis");
    }

    #[test]
    fn an_apsis_far_from_the_target_is_counted_outside_the_range() {
        let setup = CampaignSetup { target_m: Some((80_000.0, 80_000.0)), ..CampaignSetup::default() };
        let mut plot = CampaignPlot::new(setup);
        for i in 0..50u64 {
            plot.push(&flight(i, 0.1 * i as f64, if i == 7 { 8_600_000.0 } else { 80_000.0 + 100.0 * i as f64 }));
        }
        assert_eq!((plot.apoapsis.above, plot.apoapsis.first.len()), (1, 49));
        let t = texts(&plot.render().unwrap());
        assert!(t.iter().filter(|x| *x == "1 outside the range").count() >= 2, "the scatter and the apoapsis");
    }
}
