//! The campaign page (sweeps, Monte Carlo): [`CampaignPlot`] takes one
//! [`CampaignPoint`] per flight, keeps a bounded summary and renders one SVG
//! page: final periapsis against apoapsis coloured by outcome; for a one-
//! or two-parameter sweep, the margin against the parameter(s) (a line, or
//! a heat map, `sweep`), without one the count of each outcome; histograms
//! of the final apoapsis, periapsis, inclination and propellant margin
//! (`histogram`); a Monte Carlo's dispersions, listed (`dispersions`). A
//! Monte Carlo with `--drop-zones` adds a row: each dropped item's impact
//! points and ellipses (`footprint`). Axes name the keys in words and units
//! (`names`).
//!
//! Memory is flat in the number of flights: each picture keeps the first
//! [`FIRST_PASS`] values as they are, then fixes its range from them and
//! bins everything after to a fixed grid (values beyond the range are
//! counted and said on the page, never dropped silently): the binned data
//! are in `bins`, the panels here.

mod bins;
mod dispersions;
mod footprint;
mod histogram;
mod names;
mod sweep;

use super::style::{self, anchored, text, BLUE, GREEN, GREY, INK, ORANGE, PURPLE, RED, SKY};
use super::PlotError;
use ascent_core::Outcome;
#[cfg(test)]
use bins::Axis;
use bins::{at_least, Histogram, Scatter, Sweep};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Values each picture keeps as they come before it fixes its range and bins.
pub const FIRST_PASS: usize = 4096;
/// Histogram bins.
pub const HISTOGRAM_BINS: usize = 40;
/// Scatter grid once binned (columns × rows): about a cell per 4 × 4 px.
pub const SCATTER_GRID: (usize, usize) = (160, 110);
/// The least span of each scatter axis, km: apsides that agree to the metre
/// (a guided periapsis) still get readable ticks.
pub const SCATTER_MIN_SPAN_KM: f64 = 1.0;

/// With a target, the scatter shows apsides within this many times the
/// target's apoapsis altitude of zero (the rest are counted in its note).
pub const SCATTER_WINDOW: f64 = 4.0;
/// Most bins along a sweep parameter.
pub const SWEEP_BINS_1D: usize = 200;
/// Most bins along each parameter of a 2-D sweep.
pub const SWEEP_BINS_2D: usize = 80;

/// How a campaign's flight ended, as its CSV's `outcome` column says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// It flew, and ended so.
    Flown(Outcome),
    /// The variant broke a vehicle or mission rule and was not flown (`invalid`).
    Invalid,
    /// The flight itself failed (`error`).
    Error,
}

impl From<Outcome> for Ended {
    fn from(o: Outcome) -> Self {
        Ended::Flown(o)
    }
}

/// One flight of a campaign, as the plot needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CampaignPoint<'a> {
    /// How the flight ended.
    pub outcome: Ended,
    /// Final apoapsis altitude, m (infinite or NaN when open or unknown).
    pub apoapsis_m: f64,
    /// Final periapsis altitude, m.
    pub periapsis_m: f64,
    /// Final inclination, deg (NaN when unknown).
    pub inclination_deg: f64,
    /// Propellant left at the end, kg (NaN when the flight has none to report).
    pub margin_kg: f64,
    /// The varied parameters' values, in the order of [`CampaignSetup::parameters`].
    pub params: &'a [f64],
}

/// What the page says around the data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CampaignSetup {
    /// Page title (command, vehicle, campaign size, say).
    pub title: String,
    /// The varied parameters' names with units (`kick angle (deg)`): one or
    /// two draw the margin against them.
    pub parameters: Vec<String>,
    /// The target orbit (apoapsis, periapsis), m, marked on the scatter.
    pub target_m: Option<(f64, f64)>,
    /// With drop zones, the body's radius, m: the page draws the footprints.
    pub footprint_radius_m: Option<f64>,
    /// A Monte Carlo's dispersions, as its file declares them: listed.
    pub dispersions: Vec<ascent_core::batch::Dispersion>,
}

/// Outcomes in page order, with their legend words and colours.
const OUTCOMES: [(Ended, &str, RGBColor); KINDS] = [
    (Ended::Flown(Outcome::Orbit), "orbit", GREEN),
    (Ended::Flown(Outcome::Suborbital), "suborbital", ORANGE),
    (Ended::Flown(Outcome::Impact), "impact", RED),
    (Ended::Flown(Outcome::OutOfPropellant), "out of propellant", PURPLE),
    (Ended::Flown(Outcome::Escape), "escape", SKY),
    (Ended::Flown(Outcome::TimeLimit), "time limit", GREY),
    (Ended::Flown(Outcome::NoLiftOff), "no lift-off", INK),
    (Ended::Invalid, "invalid (not flown)", RGBColor(170, 170, 170)),
    (Ended::Error, "error", RGBColor(120, 60, 30)),
];

/// The longest title drawn at the page size (about 17 px a character at 32 px).
const TITLE_FULL_SIZE_CHARS: usize = 84;

/// The margin's axis words: which number it is.
const MARGIN_AXIS: &str = "propellant left (kg), flights in orbit";

/// Outcome kinds a page counts.
const KINDS: usize = 9;

fn outcome_index(o: Ended) -> usize {
    OUTCOMES.iter().position(|(x, _, _)| *x == o).unwrap_or(0)
}

/// The campaign page, fed one flight at a time ([`push`](Self::push)) and
/// drawn by [`render`](Self::render). Memory is bounded whatever the count.
#[derive(Debug, Clone)]
pub struct CampaignPlot {
    setup: CampaignSetup,
    flights: u64,
    outcomes: [u64; KINDS],
    scatter: Scatter,
    margin: Histogram,
    inclination: Histogram,
    apoapsis: Histogram,
    periapsis: Histogram,
    sweep: Option<Sweep>,
    /// Flights whose parameter count was not the setup's.
    mismatched: u64,
    /// The footprint row, with drop zones.
    footprints: Option<footprint::FootprintRow>,
}

impl CampaignPlot {
    /// An empty campaign page.
    pub fn new(setup: CampaignSetup) -> Self {
        let dims = setup.parameters.len();
        let sweep = (1..=2).contains(&dims).then(|| Sweep { dims, ..Sweep::default() });
        let target = setup.target_m.map(|(a, p)| (a / 1000.0, p / 1000.0));
        let footprints = setup.footprint_radius_m.map(footprint::FootprintRow::new);
        // The apsides' histograms keep to the scatter's window about the target.
        let window = target.map(|(a, _)| SCATTER_WINDOW * a.abs().max(SCATTER_MIN_SPAN_KM));
        CampaignPlot {
            setup,
            flights: 0,
            outcomes: [0; KINDS],
            scatter: Scatter { target, ..Scatter::default() },
            margin: Histogram::default(),
            inclination: Histogram::default(),
            apoapsis: Histogram { window, ..Histogram::default() },
            periapsis: Histogram { window, ..Histogram::default() },
            sweep,
            mismatched: 0,
            footprints,
        }
    }

    /// The drops of flight `index` (drawn with drop zones only).
    pub fn push_drops(&mut self, index: u64, drops: &[ascent_core::Drop]) {
        if let Some(f) = &mut self.footprints {
            f.push(index, drops);
        }
    }

    /// One flight.
    pub fn push(&mut self, p: &CampaignPoint<'_>) {
        self.flights += 1;
        let k = outcome_index(p.outcome);
        self.outcomes[k] += 1;
        self.scatter.push(p.apoapsis_m / 1000.0, p.periapsis_m / 1000.0, k);
        self.margin.push(p.margin_kg);
        self.inclination.push(p.inclination_deg);
        self.apoapsis.push(p.apoapsis_m / 1000.0);
        self.periapsis.push(p.periapsis_m / 1000.0);
        if let Some(s) = &mut self.sweep {
            if p.params.len() == s.dims {
                let q = [p.params[0], p.params.get(1).copied().unwrap_or(0.0)];
                s.push(q, p.margin_kg);
            } else {
                self.mismatched += 1;
            }
        }
    }

    /// Flights seen (the tests check the count).
    #[cfg(test)]
    pub fn flights(&self) -> u64 {
        self.flights
    }

    /// Values held in memory now, over all pictures (bounded by
    /// 6 × [`FIRST_PASS`] plus the fixed grids; the tests check the bound).
    #[cfg(test)]
    pub fn held(&self) -> usize {
        let grid = |g: &Option<(Axis, Axis, Vec<[u32; KINDS]>)>| g.as_ref().map_or(0, |x| x.2.len());
        self.scatter.first.len()
            + grid(&self.scatter.grid)
            + self.margin.first.len()
            + self.margin.fixed.as_ref().map_or(0, |f| f.1.len())
            + [&self.inclination, &self.apoapsis, &self.periapsis]
                .iter()
                .map(|h| h.first.len() + h.fixed.as_ref().map_or(0, |f| f.1.len()))
                .sum::<usize>()
            + self.sweep.as_ref().map_or(0, |s| s.first.len() + s.grid.as_ref().map_or(0, |g| g.2.len()))
    }

    /// The page as SVG text.
    pub fn render(&self) -> Result<String, PlotError> {
        let (width, title_h, row_h) = (style::WIDTH, 70u32, 600u32);
        let list_h = dispersions::height(self.setup.dispersions.len());
        let mut svg = String::new();
        {
            let rows = if self.footprints.is_some() { 4 } else { 3 };
            let height = title_h + rows * row_h + list_h;
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let (top, rest) = root.split_vertically(title_h);
            // A long title (a sweep's field paths, a shard) in a smaller size, to stay on the page.
            let size =
                if self.setup.title.chars().count() > TITLE_FULL_SIZE_CHARS { style::PANEL } else { style::PAGE };
            top.draw_text(&self.setup.title, &anchored(size, HPos::Left, VPos::Top), (24, 12))?;
            let counts: Vec<String> = OUTCOMES
                .iter()
                .zip(self.outcomes)
                .filter(|(_, n)| *n > 0)
                .map(|((_, name, _), n)| format!("{n} {name}"))
                .collect();
            let summary = format!("{} flights: {}", self.flights, counts.join(", "));
            top.draw_text(&summary, &anchored(style::AXIS, HPos::Left, VPos::Top), (24, 44))?;
            let (grid, rest) = rest.split_vertically(3 * row_h);
            let (list, below) = rest.split_vertically(list_h);
            if !self.setup.dispersions.is_empty() {
                dispersions::draw(&list, &self.setup.dispersions)?;
            }
            if let Some(f) = &self.footprints {
                f.draw(&below)?;
            }
            let cells = grid.split_evenly((3, 2));
            self.scatter_panel(&cells[0])?;
            match &self.sweep {
                Some(s) if s.dims == 1 => self.sweep_line(&cells[1], s)?,
                Some(s) => self.sweep_map(&cells[1], s)?,
                None => self.outcome_bars(&cells[1])?,
            }
            for (cell, (spec, h)) in cells[2..].iter().zip(self.histograms()) {
                histogram::histogram(cell, &spec, h)?;
            }
            root.present()?;
        }
        Ok(svg)
    }

    /// The four histograms (final apoapsis, periapsis, inclination, and
    /// the margin) with what each shows.
    fn histograms(&self) -> [(histogram::Spec<'static>, &Histogram); 4] {
        let spec = |title, x_desc, unit, colour| histogram::Spec {
            title,
            x_desc,
            unit,
            who: "flights with an orbit",
            missing: "without an orbit",
            colour,
        };
        [
            (
                histogram::Spec {
                    missing: "open or without an orbit",
                    ..spec("Final apoapsis", "apoapsis altitude (km)", "km", SKY)
                },
                &self.apoapsis,
            ),
            (spec("Final periapsis", "periapsis altitude (km)", "km", PURPLE), &self.periapsis),
            (
                spec("Final inclination", "inclination of the final orbit (deg, inertial)", "deg", BLUE),
                &self.inclination,
            ),
            (
                histogram::Spec {
                    who: "flights in orbit",
                    missing: "without a margin value (not in orbit)",
                    ..spec("Propellant margin (propellant_left_kg)", MARGIN_AXIS, "kg", GREEN)
                },
                &self.margin,
            ),
        ]
    }

    /// The target (apoapsis, periapsis), km.
    fn target_km(&self) -> Option<(f64, f64)> {
        self.setup.target_m.map(|(a, p)| (a / 1000.0, p / 1000.0))
    }

    /// The scatter's ranges (apoapsis, periapsis), km: the binned grid's,
    /// or the points' and the target's padded; each at least
    /// [`SCATTER_MIN_SPAN_KM`] wide.
    fn scatter_ranges(&self) -> ((f64, f64), (f64, f64)) {
        let s = &self.scatter;
        let (xs, ys): (Vec<f64>, Vec<f64>) = match &s.grid {
            Some((ax, ay, _)) => (vec![ax.lo, ax.hi], vec![ay.lo, ay.hi]),
            None => s.first.iter().map(|p| (p.0, p.1)).chain(self.target_km()).unzip(),
        };
        let (x0, x1) = style::extent(xs);
        let (y0, y1) = style::extent(ys);
        let (x0, x1) = if s.grid.is_some() { (x0, x1) } else { style::padded(x0, x1, 0.06) };
        let (y0, y1) = if s.grid.is_some() { (y0, y1) } else { style::padded(y0, y1, 0.06) };
        (at_least(x0, x1, SCATTER_MIN_SPAN_KM), at_least(y0, y1, SCATTER_MIN_SPAN_KM))
    }

    /// The corner of the scatter (over `ranges`) with the fewest flights
    /// under it, where the legend goes.
    fn scatter_legend_corner(&self, ranges: ((f64, f64), (f64, f64))) -> SeriesLabelPosition {
        let s = &self.scatter;
        let ((x0, x1), (y0, y1)) = ranges;
        let corners = [
            (SeriesLabelPosition::UpperLeft, (0.0, 0.45), (0.55, 1.0)),
            (SeriesLabelPosition::LowerLeft, (0.0, 0.45), (0.0, 0.45)),
            (SeriesLabelPosition::LowerRight, (0.55, 1.0), (0.0, 0.45)),
            (SeriesLabelPosition::UpperRight, (0.55, 1.0), (0.55, 1.0)),
        ];
        let weight = |fx: (f64, f64), fy: (f64, f64)| -> u64 {
            let inside = |x: f64, y: f64| {
                let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
                (fx.0..=fx.1).contains(&u) && (fy.0..=fy.1).contains(&v)
            };
            match &s.grid {
                None => s.first.iter().filter(|p| inside(p.0, p.1)).count() as u64,
                Some((ax, ay, cells)) => (0..ay.n)
                    .flat_map(|j| (0..ax.n).map(move |i| (i, j)))
                    .filter(|&(i, j)| inside(ax.centre(i), ay.centre(j)))
                    .map(|(i, j)| cells[j * ax.n + i].iter().map(|&n| u64::from(n)).sum::<u64>())
                    .sum(),
            }
        };
        let mut best = (u64::MAX, SeriesLabelPosition::UpperLeft);
        for (pos, fx, fy) in corners {
            let w = weight(fx, fy);
            if w < best.0 {
                best = (w, pos);
            }
        }
        best.1
    }

    fn scatter_panel(&self, area: &DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError> {
        let s = &self.scatter;
        let target = self.target_km();
        let ((x0, x1), (y0, y1)) = self.scatter_ranges();
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .margin_right(28)
            .caption("Final orbit of each flight", text(style::PANEL))
            .x_label_area_size(56)
            .y_label_area_size(96)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        style::mesh(&mut chart, "apoapsis altitude (km)", "periapsis altitude (km)").x_labels(7).y_labels(7).draw()?;
        let mut shown = [false; KINDS];
        match &s.grid {
            None => {
                for k in 0..OUTCOMES.len() {
                    let colour = OUTCOMES[k].2;
                    let pts: Vec<(f64, f64)> =
                        s.first.iter().filter(|p| usize::from(p.2) == k).map(|p| (p.0, p.1)).collect();
                    if pts.is_empty() {
                        continue;
                    }
                    shown[k] = true;
                    chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.mix(0.8).filled())))?
                        .label(OUTCOMES[k].1)
                        .legend(move |(x, y)| Circle::new((x + 11, y), 5, colour.filled()));
                }
            }
            Some((ax, ay, cells)) => {
                // Each cell in its commonest outcome's colour, darker with more flights.
                let most = cells.iter().map(|c| c.iter().map(|&n| u64::from(n)).sum::<u64>()).max().unwrap_or(1);
                let scale = ((most as f64) + 1.0).ln();
                for j in 0..ay.n {
                    for i in 0..ax.n {
                        let c = &cells[j * ax.n + i];
                        let total: u64 = c.iter().map(|&n| u64::from(n)).sum();
                        if total == 0 {
                            continue;
                        }
                        let k = (0..KINDS).max_by_key(|&k| (c[k], std::cmp::Reverse(k))).unwrap_or(0);
                        shown[k] = true;
                        let alpha = 0.3 + 0.7 * ((total as f64) + 1.0).ln() / scale;
                        let r = [(ax.edge(i), ay.edge(j)), (ax.edge(i + 1), ay.edge(j + 1))];
                        chart.draw_series([Rectangle::new(r, OUTCOMES[k].2.mix(alpha).filled())])?;
                    }
                }
                for (k, (_, name, colour)) in OUTCOMES.iter().enumerate() {
                    if shown[k] {
                        let colour = *colour;
                        chart
                            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                            .label(format!("{name} (density)"))
                            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 22, y + 6)], colour.filled()));
                    }
                }
            }
        }
        // Circular orbits: periapsis = apoapsis.
        let (d0, d1) = (x0.max(y0), x1.min(y1));
        if d0 < d1 {
            chart
                .draw_series([PathElement::new([(d0, d0), (d1, d1)], INK.stroke_width(1))])?
                .label("circular (periapsis = apoapsis)")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], INK.stroke_width(1)));
        }
        if let Some(t) = target {
            chart
                .draw_series([Cross::new(t, 9, INK.stroke_width(3))])?
                .label("target")
                .legend(|(x, y)| Cross::new((x + 11, y), 6, INK.stroke_width(3)));
        }
        let note = notes(0, s.outside, s.open, "open or without an orbit (not shown)");
        if !note.is_empty() {
            chart
                .draw_series([EmptyElement::at((x0, y0))
                    + Text::new(note, (10, -6), anchored(style::TICK, HPos::Left, VPos::Bottom))])?;
        }
        let corner = self.scatter_legend_corner(((x0, x1), (y0, y1)));
        style::series_legend(&mut chart, corner)?;
        Ok(())
    }

    fn outcome_bars(&self, area: &DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError> {
        let most = self.outcomes.iter().copied().max().unwrap_or(0).max(1) as f64;
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .margin_right(28)
            .caption("Outcomes", text(style::PANEL))
            .x_label_area_size(56)
            .y_label_area_size(210)
            .build_cartesian_2d(0.0..most * 1.15, 0.0..OUTCOMES.len() as f64)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .light_line_style(WHITE)
            .bold_line_style(GREY.mix(0.25))
            .label_style(text(style::TICK))
            .axis_desc_style(text(style::AXIS))
            .x_desc("flights")
            .y_labels(OUTCOMES.len() * 2 + 1)
            .y_label_formatter(&|v| {
                let k = OUTCOMES.len() as f64 - v - 0.5;
                if (k - k.round()).abs() < 1e-6 && k >= 0.0 {
                    OUTCOMES.get(k.round() as usize).map_or(String::new(), |o| o.1.to_string())
                } else {
                    String::new()
                }
            })
            .x_label_formatter(&|v| style::tick(*v))
            .draw()?;
        for (k, ((_, _, colour), n)) in OUTCOMES.iter().zip(self.outcomes).enumerate() {
            let y = (OUTCOMES.len() - 1 - k) as f64;
            chart.draw_series([Rectangle::new([(0.0, y + 0.15), (n as f64, y + 0.85)], colour.filled())])?;
            chart.draw_series([EmptyElement::at((n as f64, y + 0.5))
                + Text::new(n.to_string(), (6, 0), anchored(style::TICK, HPos::Left, VPos::Center))])?;
        }
        Ok(())
    }
}

/// "n below the range, n above, n <what>" for the values a picture does not show.
fn notes(below: u64, above: u64, missing: u64, what: &str) -> String {
    let mut parts = Vec::new();
    if below > 0 {
        parts.push(format!("{below} below the range"));
    }
    if above > 0 {
        parts.push(format!("{above} {}", if below > 0 { "above" } else { "outside the range" }));
    }
    if missing > 0 && !what.is_empty() {
        parts.push(format!("{missing} {what}"));
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(i: u64, params: &[f64]) -> CampaignPoint<'_> {
        // A deterministic spread: apsides near 80 km, margins near 300 kg.
        let u = ((i * 2_654_435_761) % 1_000_003) as f64 / 1_000_003.0;
        let w = ((i * 40_503 + 17) % 999_983) as f64 / 999_983.0;
        let outcome = if u < 0.1 {
            Outcome::Suborbital
        } else if u < 0.12 {
            Outcome::Impact
        } else {
            Outcome::Orbit
        };
        CampaignPoint {
            outcome: outcome.into(),
            apoapsis_m: 80_000.0 + 20_000.0 * (u - 0.5),
            periapsis_m: 78_000.0 + 30_000.0 * (w - 0.5),
            inclination_deg: 0.5 * w,
            margin_kg: if outcome == Outcome::Orbit { 300.0 + 100.0 * (u - w) } else { f64::NAN },
            params,
        }
    }

    #[test]
    fn a_million_flights_keep_flat_memory() {
        let setup = CampaignSetup {
            title: "synthetic".into(),
            parameters: vec!["a".into(), "b".into()],
            target_m: Some((80_000.0, 80_000.0)),
            footprint_radius_m: None,
            dispersions: Vec::new(),
        };
        let mut plot = CampaignPlot::new(setup);
        // Well past every picture's first pass (failed flights have no margin).
        let mut held_later = 0;
        let mut most_held = 0;
        for i in 0..1_000_000u64 {
            let params = [(i % 37) as f64, (i % 23) as f64 * 0.5];
            plot.push(&point(i, &params));
            if i == 100_000 {
                held_later = plot.held();
            }
            most_held = most_held.max(plot.held());
        }
        assert_eq!(plot.flights(), 1_000_000);
        // Once the first pass is binned, nothing more is held however many come.
        assert_eq!(plot.held(), held_later);
        assert!(plot.scatter.first.is_empty() && plot.margin.first.is_empty(), "the first passes were let go");
        assert!(most_held <= 6 * FIRST_PASS + SCATTER_GRID.0 * SCATTER_GRID.1 + 4 * HISTOGRAM_BINS + 80 * 80);
        // Every flight is counted somewhere: in a bin, beyond the range, or without a value.
        let (_, c, lo, hi) = plot.margin.view();
        assert_eq!(c.iter().sum::<u64>() + lo + hi + plot.margin.missing, 1_000_000);
        assert_eq!(plot.margin.count() + plot.margin.missing, 1_000_000);
        let sweep = plot.sweep.as_ref().unwrap();
        let (ax, ay, cells) = sweep.view();
        assert_eq!((ax.n, ay.n), (37, 23), "one cell per swept value");
        let total: u64 = cells.iter().map(|c| c.n + c.failed).sum();
        assert_eq!(total + sweep.outside, 1_000_000);
        let svg = plot.render().unwrap();
        assert!(roxmltree::Document::parse(&svg).is_ok());
        assert!(svg.len() < 4_000_000, "{} bytes", svg.len());
        // To look at the binned page: ASCENT_PLOT_DUMP=dir.
        if let Some(dir) = std::env::var_os("ASCENT_PLOT_DUMP") {
            std::fs::write(std::path::Path::new(&dir).join("campaign-binned.svg"), &svg).unwrap();
        }
    }

    /// The page's text elements, trimmed (the panels' tests read them).
    pub(super) fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .map(|t| t.trim().to_string())
            .collect()
    }

    #[test]
    fn one_parameter_draws_a_line_and_none_the_outcome_counts() {
        let setup =
            |parameters: Vec<String>| CampaignSetup { title: "t".into(), parameters, ..CampaignSetup::default() };
        let mut line = CampaignPlot::new(setup(vec!["kick angle (deg)".into()]));
        let mut bars = CampaignPlot::new(setup(Vec::new()));
        for i in 0..300u64 {
            let p = [(i % 30) as f64];
            line.push(&point(i, &p));
            bars.push(&point(i, &[]));
        }
        let t = texts(&line.render().unwrap());
        for want in ["Propellant margin against kick angle (deg)", "mean margin", "min–max in the bin"] {
            assert!(t.iter().any(|x| x == want), "{want:?} missing");
        }
        let t = texts(&bars.render().unwrap());
        assert!(t.iter().any(|x| x == "Outcomes"));
        // Each outcome's count is written beside its bar.
        let n = |o: Outcome| bars.outcomes[outcome_index(o.into())].to_string();
        for o in [Outcome::Orbit, Outcome::Suborbital, Outcome::Impact] {
            assert!(t.contains(&n(o)), "{o:?}");
        }
        assert_eq!(bars.outcomes.iter().sum::<u64>(), 300);
    }

    #[test]
    fn the_binned_scatter_holds_the_target_and_a_metre_wide_cloud_gets_a_readable_range() {
        // Every flight 17 km above the target's apoapsis, on the target's periapsis to the metre.
        let setup = CampaignSetup { target_m: Some((80_000.0, 80_000.0)), ..CampaignSetup::default() };
        let mut plot = CampaignPlot::new(setup);
        for i in 0..(FIRST_PASS as u64 + 10) {
            let mut p = point(i, &[]);
            p.outcome = Outcome::Orbit.into();
            p.apoapsis_m = 97_000.0 + (i % 100) as f64;
            p.periapsis_m = 80_000.0 + 1e-6 * (i % 3) as f64;
            plot.push(&p);
        }
        let (ax, ay, _) = plot.scatter.grid.as_ref().expect("binned past the first pass");
        assert!(ax.lo < 80.0 && ax.hi > 97.1, "{ax:?}");
        assert!(ay.hi - ay.lo >= SCATTER_MIN_SPAN_KM, "{ay:?}");
        assert!(plot.render().is_ok());
    }

    #[test]
    fn a_far_outlier_is_counted_not_drawn_so_the_orbits_near_the_target_stay_readable() {
        // 20 orbits within a kilometre of an 80 km target, and one escape-like
        // flight at 8600 km: without the window the cluster shrinks to a dot.
        let setup = CampaignSetup { target_m: Some((80_000.0, 80_000.0)), ..CampaignSetup::default() };
        let mut plot = CampaignPlot::new(setup);
        for i in 0..21u64 {
            let mut p = point(i, &[]);
            p.outcome = Outcome::Orbit.into();
            p.apoapsis_m = if i == 20 { 8_600_000.0 } else { 80_000.0 + 50.0 * i as f64 };
            p.periapsis_m = 80_000.0;
            plot.push(&p);
        }
        assert_eq!(plot.scatter.outside, 1);
        assert_eq!(plot.scatter.first.len(), 20);
        let svg = plot.render().unwrap();
        assert!(svg.contains("1 outside the range"), "the note counts it");
    }

    #[test]
    fn invalid_and_failed_rows_are_counted() {
        let mut plot = CampaignPlot::new(CampaignSetup::default());
        for ended in [Ended::Invalid, Ended::Error, Ended::Error] {
            plot.push(&CampaignPoint {
                outcome: ended,
                apoapsis_m: f64::NAN,
                periapsis_m: f64::NAN,
                inclination_deg: f64::NAN,
                margin_kg: f64::NAN,
                params: &[],
            });
        }
        let t = texts(&plot.render().unwrap());
        assert!(t.iter().any(|x| x == "3 flights: 1 invalid (not flown), 2 error"), "{t:?}");
    }

    #[test]
    fn the_outcomes_have_colours_apart() {
        for (i, a) in OUTCOMES.iter().enumerate() {
            for b in &OUTCOMES[i + 1..] {
                let d = crate::export::plot::style::tests::apart(a.2, b.2);
                // The closest pair: out of propellant's purple and the time limit's grey.
                assert!(d > 70.0, "{} and {} too alike ({d:.0})", a.1, b.1);
            }
        }
    }

    #[test]
    fn an_empty_campaign_still_draws() {
        let plot = CampaignPlot::new(CampaignSetup::default());
        assert!(texts(&plot.render().unwrap()).iter().any(|x| x == "0 flights:"));
    }

    #[test]
    fn axes_bin_values_and_sweep_grids() {
        let a = Axis::over([0.0, 1.0, 2.0, 3.0].into_iter(), 10, true, 0.0);
        assert_eq!((a.lo, a.hi, a.n), (-0.5, 3.5, 4));
        assert_eq!((a.bin(0.0), a.bin(3.0), a.bin(-1.0), a.bin(9.0)), (Ok(0), Ok(3), Err(false), Err(true)));
        let h = Axis::over([0.0, 10.0].into_iter(), 5, false, 0.0);
        assert_eq!((h.bin(10.0), h.bin(0.0), h.bin(f64::NAN)), (Ok(4), Ok(0), Err(false)));
        assert_eq!(notes(1, 2, 3, "x"), "1 below the range, 2 above, 3 x");
    }
}
