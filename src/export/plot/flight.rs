//! The flight page: [`FlightPlot`] takes the telemetry stream (it is a
//! [`TelemetrySink`]), keeps a bounded, peak-preserving decimation of each
//! series ([`Decimator`]) and renders one SVG page with the [`Flight`]
//! report's events: the trajectory to scale over the planet's surface and
//! the atmosphere's top, and panels against time (altitude, speed, dynamic
//! pressure, acceleration, pitch and flight-path angle, mass, Δv and its
//! losses), every event numbered on each panel and listed; under the
//! trajectory, the ground track on a map (`ground.rs`).

use super::style::{self, anchored, text, BLUE, GREEN, GREY, INK, PURPLE, RED, SKY};
use super::PlotError;
use ascent_core::Body;
use ascent_core::{Flight, Sample, TelemetrySink};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::ops::ControlFlow;

pub use super::decimate::Decimator;

/// Buckets a [`FlightPlot`] keeps: each gives two points (its minimum and
/// maximum) per series, so a panel gets at most ~2 points per pixel.
pub const FLIGHT_BUCKETS: usize = 512;

// The series a flight page draws, in `Decimator` order.
const ALTITUDE: usize = 0;
const SPEED: usize = 1;
const AIR_SPEED: usize = 2;
const Q: usize = 3;
const ACCEL: usize = 4;
const PITCH: usize = 5;
const FPA: usize = 6;
const MASS: usize = 7;
const DV_IDEAL: usize = 8;
const LOSS_GRAVITY: usize = 9;
const LOSS_DRAG: usize = 10;
const LOSS_STEERING: usize = 11;
const SERIES: usize = 12;

/// The flight page, fed sample by sample (as a [`TelemetrySink`] or through
/// [`observe`](Self::observe)) and drawn with the flight's report by
/// [`render`](Self::render). Memory is flat in flight length.
#[derive(Debug, Clone)]
pub struct FlightPlot {
    title: String,
    radius_m: f64,
    /// The body's gravitational parameter, m³/s² (the target's speed).
    mu: f64,
    atmosphere_top_m: Option<f64>,
    stage_names: Vec<String>,
    data: Decimator<SERIES>,
    map: super::ground::GroundMap,
}

impl FlightPlot {
    /// A plot of a flight around `body`, titled `title` (vehicle and source,
    /// say), with the stages' names for the event labels.
    pub fn new(title: impl Into<String>, body: &Body, stage_names: Vec<String>) -> Self {
        FlightPlot {
            title: title.into(),
            radius_m: body.radius_m,
            mu: body.mu_m3_s2,
            atmosphere_top_m: body.atmosphere.top(),
            stage_names,
            data: Decimator::new(FLIGHT_BUCKETS),
            map: super::ground::GroundMap::new(body),
        }
    }

    /// One telemetry sample, in time order.
    pub fn observe(&mut self, s: &Sample) {
        self.map.observe(s);
        self.data.push(
            s.t_s,
            [s.great_circle_range_m, s.altitude_m],
            [
                s.altitude_m,
                s.speed_m_s,
                s.surface_speed_m_s,
                s.dynamic_pressure_pa,
                s.acceleration_g,
                s.pitch_deg,
                s.flight_path_angle_deg,
                s.mass_kg,
                s.dv_ideal_m_s,
                s.loss_gravity_m_s,
                s.loss_drag_m_s,
                s.loss_steering_m_s,
            ],
        );
    }

    /// The page as SVG text, the flight's events marked and listed.
    pub fn render(&self, flight: &Flight) -> Result<String, PlotError> {
        let clusters = clusters(flight, &self.stage_names);
        let t_end = flight.end_t_s.max(self.data.track().last().map_or(0.0, |p| p.0));
        let (width, title_h, traj_h, panel_h) = (style::WIDTH, 70u32, 600u32, 380u32);
        let height = title_h + 2 * traj_h + 4 * panel_h;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let (top, rest) = root.split_vertically(title_h);
            top.draw_text(&self.title, &anchored(style::PAGE, HPos::Left, VPos::Top), (24, 12))?;
            let summary = format!(
                "{} · end t = {:.1} s · {} samples",
                crate::export::text::outcome_text(flight.outcome),
                flight.end_t_s,
                self.data.count()
            );
            top.draw_text(&summary, &anchored(style::AXIS, HPos::Left, VPos::Top), (24, 44))?;
            let (traj, rest) = rest.split_vertically(traj_h);
            self.trajectory(&traj, flight, &clusters)?;
            let (map, panels) = rest.split_vertically(traj_h);
            self.map.draw(&map, flight)?;
            let cells = panels.split_evenly((4, 2));
            for (cell, p) in cells.iter().zip(self.panels(flight, t_end)) {
                time_panel(cell, &p, t_end, &clusters)?;
            }
            if let Some(cell) = cells.get(7) {
                event_list(cell, &clusters)?;
            }
            root.present()?;
        }
        Ok(svg)
    }

    /// The seven panels against time, each with its curves: the flight's
    /// (solid), the target's (dashed) and the end's values (a dot).
    fn panels(&self, flight: &Flight, t_end: f64) -> Vec<Panel> {
        let d = &self.data;
        let km = |v: f64| v / 1000.0;
        let id = |v: f64| v;
        let (mass_unit, mass_scale) = if d.extent(MASS).1 >= 10_000.0 { ("t", 1e-3) } else { ("kg", 1.0) };
        let mass = move |v: f64| v * mass_scale;
        let solid = |k: usize, name: &str, colour: RGBColor, f: &dyn Fn(f64) -> f64| Curve {
            name: name.to_string(),
            colour,
            pen: Pen::Solid,
            lines: d.series(k, f),
        };
        let level = |name: String, colour: RGBColor, v: f64| Curve {
            name,
            colour,
            pen: Pen::Dashed,
            lines: vec![vec![(0.0, v), (t_end.max(1e-9) * 1.01, v)]],
        };
        let mut altitude = vec![solid(ALTITUDE, "altitude", BLUE, &km)];
        // A level far above the flight (a GTO's apoapsis) would flatten its
        // curve: named in the legend, not drawn.
        let top_km = km(d.extent(ALTITUDE).1);
        for (name, h, colour) in target_levels(flight) {
            let h = km(h);
            let mut c = level(format!("{name} ({} km)", style::tick(h)), colour, h);
            if top_km.is_finite() && top_km > 0.0 && h > 3.0 * top_km {
                c.name = format!("{name} ({} km, above the panel)", style::tick(h));
                c.lines.clear();
            }
            altitude.push(c);
        }
        let mut speed =
            vec![solid(SPEED, "inertial", BLUE, &id), solid(AIR_SPEED, "relative to the rotating surface", RED, &id)];
        if let Some((h, v)) = self.target_speed(flight) {
            let name = format!("target orbit's inertial speed at {} km (vis-viva)", style::tick(h / 1000.0));
            speed.push(level(name, GREEN, v));
        }
        let mut losses = vec![
            solid(DV_IDEAL, "ideal ∫T/m dt", INK, &id),
            solid(LOSS_GRAVITY, "gravity loss", BLUE, &id),
            solid(LOSS_DRAG, "drag loss", RED, &id),
            solid(LOSS_STEERING, "steering loss", GREEN, &id),
        ];
        if let Some(v) = flight.delta_v.plane_change_loss_m_s.filter(|v| v.is_finite()) {
            losses.push(Curve {
                name: format!("plane-change loss at the end ({v:.1} m/s, part of the steering loss)"),
                colour: PURPLE,
                pen: Pen::Dot,
                lines: vec![vec![(flight.end_t_s, v)]],
            });
        }
        let panel = |title: &str, y_desc: String, curves: Vec<Curve>, underlay: bool| Panel {
            title: title.to_string(),
            y_desc,
            curves,
            underlay,
        };
        vec![
            panel("Altitude", "altitude (km)".into(), altitude, false),
            panel("Speed (inertial and surface-relative)", "speed (m/s)".into(), speed, true),
            panel("Dynamic pressure", "q (kPa)".into(), vec![solid(Q, "dynamic pressure", PURPLE, &km)], false),
            panel(
                "Acceleration (sensed)",
                "acceleration (g0)".into(),
                vec![solid(ACCEL, "thrust + drag", GREEN, &id)],
                false,
            ),
            panel(
                "Pitch and inertial flight-path angle",
                "above local horizontal (deg)".into(),
                vec![
                    solid(PITCH, "pitch: the thrust's direction", RED, &id),
                    solid(FPA, "flight-path angle of the inertial velocity", BLUE, &id),
                ],
                false,
            ),
            panel("Mass", format!("mass ({mass_unit})"), vec![solid(MASS, "mass", INK, &mass)], false),
            panel("Δv spent and its losses", "Δv (m/s)".into(), losses, false),
        ]
    }

    /// The target orbit's inertial speed by vis-viva, m/s, at the altitude
    /// (m) where the flight ended, held within the target's apsides: where a
    /// flight that ends on the target orbit ends.
    fn target_speed(&self, flight: &Flight) -> Option<(f64, f64)> {
        let (ha, hp) = (flight.target_apoapsis_altitude_m, flight.target_periapsis_altitude_m);
        let (lo, hi) = (ha.min(hp), ha.max(hp));
        if !(lo.is_finite() && hi.is_finite() && self.mu > 0.0) || self.radius_m + lo <= 0.0 {
            return None;
        }
        let h = if flight.end_altitude_m.is_finite() { flight.end_altitude_m.clamp(lo, hi) } else { lo };
        let (r, a) = (self.radius_m + h, self.radius_m + (lo + hi) / 2.0);
        let v = (self.mu * (2.0 / r - 1.0 / a)).sqrt();
        v.is_finite().then_some((h, v))
    }

    /// The trajectory to scale over the body's surface, the atmosphere's top,
    /// the target's altitudes and the event numbers.
    fn trajectory(
        &self,
        area: &DrawingArea<SVGBackend, Shift>,
        flight: &Flight,
        clusters: &[Cluster],
    ) -> Result<(), PlotError> {
        let r = self.radius_m / 1000.0;
        let track = self.data.track();
        let place = |s_m: f64, h_m: f64| self.place(s_m, h_m);
        let pts: Vec<(f64, f64)> = track.iter().map(|&(_, s, h)| place(s, h)).collect();
        let (x0, x1) = style::extent(pts.iter().map(|p| p.0).chain([0.0]));
        // The surface under the whole path is in view too.
        let under = track.iter().map(|&(_, s, _)| place(s, 0.0).1);
        let (y0, y1) = style::extent(pts.iter().map(|p| p.1).chain(under).chain([0.0]));
        let top_km = self.atmosphere_top_m.map(|t| t / 1000.0);
        // The target's insertion altitude (its periapsis): an apoapsis far
        // out (a GTO's) would shrink the path to a dot.
        let insertion = target_levels(flight).into_iter().last();
        let y1 = y1.max(top_km.unwrap_or(0.0)).max(insertion.map_or(0.0, |t| t.1 / 1000.0));
        let (margin, x_lab, y_lab) = (16u32, 56u32, 96u32);
        let (w, h) = area.dim_in_pixel();
        let (pw, ph) = (w.saturating_sub(2 * margin + y_lab) as f64, h.saturating_sub(2 * margin + x_lab + 40) as f64);
        let ((xa, xb), (ya, yb)) = equal_scale((x0, x1), (y0, y1), (pw, ph));
        let mut chart = ChartBuilder::on(area)
            .margin(margin)
            .caption("Trajectory, to scale (both axes km)", text(style::PANEL))
            .x_label_area_size(x_lab)
            .y_label_area_size(y_lab)
            .build_cartesian_2d(xa..xb, ya..yb)?;
        // Downrange is the range over the rotating ground, so the path is the
        // one the ground sees (not the inertial one).
        let x_desc = "along the launch site's horizontal, range over the rotating ground (km)";
        style::mesh(&mut chart, x_desc, "up from the launch site (km)").draw()?;
        // An arc of radius `rr` (km) about the centre across the view, clipped to it.
        let arc = |rr: f64| -> Vec<(f64, f64)> {
            (0..=400)
                .map(|i| {
                    let x = xa + (xb - xa) * i as f64 / 400.0;
                    let x = x.clamp(-rr, rr);
                    (x, (rr * rr - x * x).sqrt() - r)
                })
                .filter(|p| p.1 >= ya && p.1 <= yb)
                .collect()
        };
        let mut ground = arc(r);
        if let (Some(&(gx1, _)), Some(&(gx0, _))) = (ground.last(), ground.first()) {
            ground.push((gx1, ya));
            ground.push((gx0, ya));
            chart
                .draw_series([Polygon::new(ground, RGBColor(205, 190, 160).filled())])?
                .label("surface")
                .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 22, y + 6)], RGBColor(205, 190, 160).filled()));
        }
        if let Some(t) = top_km {
            chart
                .draw_series(LineSeries::new(arc(r + t), SKY.stroke_width(2)))?
                .label(format!("top of the atmosphere ({} km)", style::tick(t)))
                .legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], SKY.stroke_width(2)));
        }
        if let Some((name, h, colour)) = insertion {
            let h = h / 1000.0;
            chart
                .draw_series(DashedLineSeries::new(arc(r + h), 10, 7, colour.stroke_width(2)))?
                .label(format!("{name} ({} km)", style::tick(h)))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new([(0, 0), (6, 0)], colour.stroke_width(2))
                        + PathElement::new([(9, 0), (15, 0)], colour.stroke_width(2))
                        + PathElement::new([(18, 0), (22, 0)], colour.stroke_width(2))
                });
        }
        chart
            .draw_series(LineSeries::new(pts.clone(), RED.stroke_width(3)))?
            .label("trajectory")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 22, y)], RED.stroke_width(3)));
        let px_per_km = pw / (xb - xa);
        self.path_numbers(&mut chart, &track, clusters, px_per_km)?;
        style::series_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
    /// (downrange, altitude), m → the plane of the trajectory, km, the launch
    /// site at the origin and the body's centre at (0, −R).
    fn place(&self, s_m: f64, h_m: f64) -> (f64, f64) {
        let r = self.radius_m / 1000.0;
        let th = s_m / self.radius_m;
        let rr = r + h_m / 1000.0;
        (rr * th.sin(), rr * th.cos() - r)
    }

    /// The event numbers on the trajectory.
    fn path_numbers(
        &self,
        chart: &mut style::Chart,
        track: &[(f64, f64, f64)],
        clusters: &[Cluster],
        px_per_km: f64,
    ) -> Result<(), PlotError> {
        // Event numbers beside the path: off it along its normal (the side
        // facing up, or left where it climbs straight up), further out when a
        // label already stands within a label's width.
        let dt = 0.005 * t_end_of(track);
        let mut placed: Vec<(f64, f64)> = Vec::new();
        for c in clusters {
            let (Some((s0, h0)), Some((sa, ha)), Some((sb, hb))) =
                (at_time(track, c.t), at_time(track, c.t - dt), at_time(track, c.t + dt))
            else {
                continue;
            };
            let p = self.place(s0, h0);
            let (a, b) = (self.place(sa, ha), self.place(sb, hb));
            let (nx, ny) = label_normal(a, b, px_per_km);
            let (ux, uy) = (p.0 * px_per_km, -p.1 * px_per_km);
            // Out to six label widths; past that the number is left off (the
            // dot stays; the list and the time panels have it).
            let off = (0..6)
                .map(|level| (nx * (18.0 + 22.0 * level as f64), ny * (18.0 + 22.0 * level as f64)))
                .find(|off| placed.iter().all(|q| (q.0 - (ux + off.0)).hypot(q.1 - (uy + off.1)) > 24.0));
            let Some(off) = off else {
                chart.draw_series([EmptyElement::at(p) + Circle::new((0, 0), 4, INK.filled())])?;
                continue;
            };
            placed.push((ux + off.0, uy + off.1));
            let (ox, oy) = (off.0.round() as i32, off.1.round() as i32);
            let lead = ((off.0 * 0.6).round() as i32, (off.1 * 0.6).round() as i32);
            chart.draw_series([EmptyElement::at(p)
                + Circle::new((0, 0), 4, INK.filled())
                + PathElement::new([(0, 0), lead], GREY.stroke_width(1))
                + Text::new(c.number.to_string(), (ox, oy), anchored(style::TICK, HPos::Center, VPos::Center))])?;
        }
        Ok(())
    }
}

/// The view of the trajectory, km: the extent `x` × `y` with a margin, then
/// widened on the axis that is short for a plot area of `pixels` (width,
/// height), so that both axes have the same scale.
fn equal_scale(x: (f64, f64), y: (f64, f64), pixels: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let ((x0, x1), (y0, y1), (pw, ph)) = (x, y, pixels);
    let span = (x1 - x0).max(y1 - y0).max(1.0);
    let (mut xa, mut xb) = (x0 - 0.05 * span, x1 + 0.05 * span);
    let (mut ya, mut yb) = (y0.min(-0.02 * span), y1 + 0.12 * span);
    let (kx, ky) = ((xb - xa) / pw.max(1.0), (yb - ya) / ph.max(1.0));
    if kx > ky {
        let grow = (kx * ph - (yb - ya)) / 2.0;
        (ya, yb) = (ya - grow, yb + grow);
    } else {
        let grow = (ky * pw - (xb - xa)) / 2.0;
        (xa, xb) = (xa - grow, xb + grow);
    }
    ((xa, xb), (ya, yb))
}

/// The screen direction (y down) of the path from `a` to `b` (km), and its
/// unit normal pointing up, or left where the path climbs straight up.
fn label_normal(a: (f64, f64), b: (f64, f64), px_per_km: f64) -> (f64, f64) {
    let (dx, dy) = ((b.0 - a.0) * px_per_km, -(b.1 - a.1) * px_per_km);
    let len = dx.hypot(dy);
    let (mut nx, mut ny) = if len > 1e-9 { (-dy / len, dx / len) } else { (0.0, -1.0) };
    if ny > 0.3 || (ny.abs() <= 0.3 && nx > 0.0) {
        (nx, ny) = (-nx, -ny);
    }
    (nx, ny)
}

impl TelemetrySink for FlightPlot {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        self.observe(s);
        ControlFlow::Continue(())
    }
}

/// Events at (nearly) one time, drawn as one numbered mark.
#[derive(Debug, Clone, PartialEq)]
struct Cluster {
    number: usize,
    t: f64,
    labels: Vec<String>,
}

/// The flight's events grouped where they are closer than 0.2 % of the
/// flight's length (they would share a pixel), numbered from 1.
fn clusters(flight: &Flight, stage_names: &[String]) -> Vec<Cluster> {
    let tol = 0.002 * flight.end_t_s.abs().max(1e-9);
    let mut out: Vec<Cluster> = Vec::new();
    for e in &flight.events {
        let label = match (&e.stage, e.stage_index.and_then(|i| stage_names.get(i))) {
            (Some(n), _) | (None, Some(n)) => format!("{} {n}", e.name),
            (None, None) => e.name.as_str().to_string(),
        };
        match out.last_mut() {
            Some(c) if (e.t_s - c.t).abs() <= tol => c.labels.push(label),
            _ => out.push(Cluster { number: out.len() + 1, t: e.t_s, labels: vec![label] }),
        }
    }
    out
}

/// The last time on a track (0 when empty).
fn t_end_of(track: &[(f64, f64, f64)]) -> f64 {
    track.last().map_or(0.0, |p| p.0)
}

/// The track point at time `t` (linear between the kept points).
fn at_time(track: &[(f64, f64, f64)], t: f64) -> Option<(f64, f64)> {
    let first = track.first()?;
    if t <= first.0 {
        return Some((first.1, first.2));
    }
    let i = track.partition_point(|p| p.0 < t);
    let Some(b) = track.get(i) else {
        return track.last().map(|p| (p.1, p.2));
    };
    let a = track[i - 1];
    let w = if b.0 > a.0 { (t - a.0) / (b.0 - a.0) } else { 0.0 };
    Some((a.1 + w * (b.1 - a.1), a.2 + w * (b.2 - a.2)))
}

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pen {
    /// The flight's own series.
    Solid,
    /// A reference: the target's (dashes, so it is no series of the flight).
    Dashed,
    /// A value known only at one time (a dot).
    Dot,
}

/// A curve to draw: name, colour, pen, polylines.
#[derive(Debug, Clone)]
struct Curve {
    name: String,
    colour: RGBColor,
    pen: Pen,
    lines: Vec<Vec<(f64, f64)>>,
}

/// A panel against time: title, y axis, curves; with `underlay` the first
/// curve is drawn wider, so it still shows where a later one covers it
/// (surface-relative speed on a body without rotation).
#[derive(Debug, Clone)]
struct Panel {
    title: String,
    y_desc: String,
    curves: Vec<Curve>,
    underlay: bool,
}

/// The target's altitudes to mark (name, m, colour): one line for a
/// circular target, its apoapsis and periapsis otherwise.
fn target_levels(flight: &Flight) -> Vec<(&'static str, f64, RGBColor)> {
    let (ha, hp) = (flight.target_apoapsis_altitude_m, flight.target_periapsis_altitude_m);
    if !(ha.is_finite() && hp.is_finite()) {
        return Vec::new();
    }
    if (ha - hp).abs() < 1.0 {
        vec![("target orbit's altitude", hp, GREEN)]
    } else {
        vec![("target apoapsis", ha, GREEN), ("target periapsis", hp, PURPLE)]
    }
}

/// The legend's sample of a curve at (x, y), 24 px wide.
fn pen_sample(area: &DrawingArea<SVGBackend, Shift>, c: &Curve, x: i32, y: i32) -> Result<(), PlotError> {
    match c.pen {
        Pen::Solid => area.draw(&PathElement::new([(x, y), (x + 24, y)], c.colour.stroke_width(4)))?,
        Pen::Dashed => {
            for k in 0..3 {
                area.draw(&PathElement::new([(x + 9 * k, y), (x + 9 * k + 6, y)], c.colour.stroke_width(3)))?;
            }
        }
        Pen::Dot => area.draw(&Circle::new((x + 12, y), 6, c.colour.filled()))?,
    }
    Ok(())
}

/// The legend's rows: each item's (row, x) in a width of `w` px, centred.
fn legend_rows(names: &[&str], w: i32) -> Vec<(usize, i32)> {
    let item = |name: &str| 34 + (name.chars().count() as f64 * 9.5) as i32;
    let gap = 26;
    let mut rows: Vec<Vec<(usize, i32)>> = vec![Vec::new()];
    let mut used = 0;
    for (i, name) in names.iter().enumerate() {
        let wi = item(name);
        if used > 0 && used + gap + wi > w - 16 {
            rows.push(Vec::new());
            used = 0;
        }
        let x = if used == 0 { 0 } else { used + gap };
        if let Some(r) = rows.last_mut() {
            r.push((i, x));
        }
        used = x + wi;
    }
    let mut out = vec![(0, 0); names.len()];
    for (r, row) in rows.iter().enumerate() {
        let width = row.last().map_or(0, |&(i, x)| x + item(names[i]));
        for &(i, x) in row {
            out[i] = (r, (w - width) / 2 + x);
        }
    }
    out
}

/// One panel against time, events numbered along its top.
fn time_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    t_end: f64,
    clusters: &[Cluster],
) -> Result<(), PlotError> {
    let curves = &panel.curves;
    let (lo, hi) = style::extent(curves.iter().flat_map(|l| l.lines.iter().flatten().map(|p| p.1)));
    let (lo, hi) = style::padded(lo, hi, 0.04);
    // Room above the data for two rows of event numbers.
    let hi_room = hi + 0.16 * (hi - lo);
    let (t0, t1) = (0.0, if t_end > 0.0 { t_end * 1.01 } else { 1.0 });
    // The title and, for more than one curve, the legend in rows under it:
    // outside the data, so it never hides a curve.
    let (w, _) = area.dim_in_pixel();
    let names: Vec<&str> = curves.iter().map(|c| c.name.as_str()).collect();
    let places = if curves.len() > 1 { legend_rows(&names, w as i32) } else { Vec::new() };
    let rows = places.iter().map(|p| p.0 + 1).max().unwrap_or(0) as u32;
    let (head, body) = area.split_vertically(40 + 26 * rows);
    head.draw_text(&panel.title, &anchored(style::PANEL, HPos::Center, VPos::Top), (w as i32 / 2, 10))?;
    for (c, &(row, x)) in curves.iter().zip(&places) {
        let y = 50 + 26 * row as i32;
        pen_sample(&head, c, x, y)?;
        head.draw_text(&c.name, &anchored(style::TICK, HPos::Left, VPos::Center), (x + 30, y))?;
    }
    let mut chart = ChartBuilder::on(&body)
        .margin(12)
        .margin_top(4)
        .margin_right(28)
        .x_label_area_size(56)
        .y_label_area_size(92)
        .build_cartesian_2d(t0..t1, lo..hi_room)?;
    style::mesh(&mut chart, "time (s)", &panel.y_desc).x_labels(8).y_labels(6).draw()?;
    event_marks(&mut chart, clusters, (t0, t1), (lo, hi, hi_room))?;
    for (j, c) in curves.iter().enumerate() {
        let width = if j == 0 && panel.underlay { 5 } else { 2 };
        for seg in &c.lines {
            match c.pen {
                Pen::Solid => chart.draw_series(LineSeries::new(seg.iter().copied(), c.colour.stroke_width(width)))?,
                Pen::Dashed => {
                    chart.draw_series(DashedLineSeries::new(seg.iter().copied(), 10, 7, c.colour.stroke_width(2)))?
                }
                Pen::Dot => chart.draw_series(seg.iter().map(|&p| Circle::new(p, 6, c.colour.filled())))?,
            };
        }
    }
    Ok(())
}

/// Each event's line across a time panel and its number along the top.
fn event_marks(
    chart: &mut style::Chart,
    clusters: &[Cluster],
    (t0, t1): (f64, f64),
    (lo, hi, hi_room): (f64, f64, f64),
) -> Result<(), PlotError> {
    let (pw, _) = chart.plotting_area().dim_in_pixel();
    let px_per_s = pw as f64 / (t1 - t0);
    let mut placed: Vec<(f64, usize)> = Vec::new();
    for c in clusters {
        chart.draw_series([PathElement::new([(c.t, lo), (c.t, hi)], GREY.mix(0.7).stroke_width(1))])?;
        // Where events crowd closer than two numbers' widths, a number that
        // fits in neither row is left off (its line stays; the list has it).
        let width = 12.0 + 9.0 * c.number.to_string().len() as f64;
        let free = |l: &usize| placed.iter().all(|(t, pl)| pl != l || (c.t - t).abs() * px_per_s > width);
        let Some(level) = (0..2).find(free) else { continue };
        placed.push((c.t, level));
        let y = hi_room - (0.02 + 0.07 * level as f64) * (hi_room - lo);
        // A number at the left edge starts right of the axis instead of on it.
        let (h, dx) = if (c.t - t0) * px_per_s < 8.0 { (HPos::Left, 4) } else { (HPos::Center, 0) };
        chart
            .draw_series([EmptyElement::at((c.t, y))
                + Text::new(c.number.to_string(), (dx, 0), anchored(style::TICK, h, VPos::Top))])?;
    }
    Ok(())
}

/// The numbered list of events (two columns when one does not hold them).
fn event_list(area: &DrawingArea<SVGBackend, Shift>, clusters: &[Cluster]) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    area.draw_text("Events (numbered on every panel)", &anchored(style::PANEL, HPos::Left, VPos::Top), (24, 16))?;
    let row = 26i32;
    let rows = ((h as i32 - 70) / row).max(1) as usize;
    let columns = if clusters.len() > rows { 2 } else { 1 };
    let col_w = (w as i32 - 40) / columns as i32;
    let max_chars = (col_w as usize / 9).max(12);
    for (i, c) in clusters.iter().enumerate().take(rows * columns) {
        let (col, r) = (i / rows, i % rows);
        let (x, y) = (24 + col as i32 * col_w, 58 + r as i32 * row);
        if i + 1 == rows * columns && clusters.len() > rows * columns {
            let more = clusters.len() - i;
            let line = format!("… {more} more (all in the CSV's event column)");
            area.draw_text(&line, &anchored(style::TICK, HPos::Left, VPos::Top), (x, y))?;
            break;
        }
        // Number, time and names in columns (SVG collapses runs of spaces).
        let mut line = c.labels.join(", ");
        let room = max_chars.saturating_sub(14).max(8);
        if line.chars().count() > room {
            line = line.chars().take(room - 1).collect::<String>() + "…";
        }
        area.draw_text(&c.number.to_string(), &anchored(style::TICK, HPos::Right, VPos::Top), (x + 22, y))?;
        area.draw_text(&format!("{:.1} s", c.t), &anchored(style::TICK, HPos::Right, VPos::Top), (x + 112, y))?;
        area.draw_text(&line, &anchored(style::TICK, HPos::Left, VPos::Top), (x + 128, y))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::EventRecord;

    #[test]
    fn many_events_stay_listed_or_counted() {
        let loaded = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
        let names: Vec<String> = loaded.vehicle.stages.iter().map(|s| s.name.clone()).collect();
        let mut plot = FlightPlot::new("many events", &loaded.mission.body, names);
        let options = ascent_core::Options::default();
        let mut flight = ascent_core::simulate_with(&loaded.vehicle, &loaded.mission, &options, &mut plot).unwrap();
        // 80 more events, 2 s apart: more than the list's two columns hold.
        let e = flight.events[0].clone();
        flight.events = (0..80).map(|i| EventRecord { t_s: 2.0 * i as f64, ..e.clone() }).collect();
        let svg = plot.render(&flight).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let t: Vec<&str> =
            doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).map(str::trim).collect();
        let more = t.iter().find(|x| x.starts_with('…')).expect("the overflow is said");
        let shown = t.iter().filter(|x| x.ends_with(" s") && x.contains('.')).count();
        assert_eq!(more, &format!("… {} more (all in the CSV's event column)", 80 - shown));
        // Crowded numbers are left off rather than drawn over each other: the
        // first is on every time panel and the path, the list has them all.
        assert!(t.iter().filter(|x| **x == "1").count() >= 8, "on the path and 7 panels");
        assert!(t.iter().filter(|x| **x == "3").count() < 8, "4 s after 1 and 2 there is no room");
        if let Some(dir) = std::env::var_os("ASCENT_PLOT_DUMP") {
            std::fs::write(std::path::Path::new(&dir).join("many-events.svg"), &svg).unwrap();
        }
    }

    /// The Z-MAP's default flight and its page's data.
    fn zmap_flight() -> (FlightPlot, Flight, f64) {
        let loaded = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
        let names: Vec<String> = loaded.vehicle.stages.iter().map(|s| s.name.clone()).collect();
        let mut plot = FlightPlot::new("z", &loaded.mission.body, names);
        let options = ascent_core::Options::default();
        let flight = ascent_core::simulate_with(&loaded.vehicle, &loaded.mission, &options, &mut plot).unwrap();
        (plot, flight, loaded.mission.body.mu_m3_s2)
    }

    #[test]
    fn every_panel_draws_its_curves_in_colours_far_apart() {
        let (plot, mut flight, _) = zmap_flight();
        flight.delta_v.plane_change_loss_m_s = Some(12.5);
        flight.target_apoapsis_altitude_m = 120_000.0;
        for p in plot.panels(&flight, flight.end_t_s) {
            for (i, a) in p.curves.iter().enumerate() {
                for b in &p.curves[i + 1..] {
                    let (x, y) = (a.colour, b.colour);
                    let d = (x.0 as f64 - y.0 as f64).hypot(x.1 as f64 - y.1 as f64).hypot(x.2 as f64 - y.2 as f64);
                    // Vermilion (213, 64, 0) and the old orange (200, 120, 0) were 57 apart.
                    assert!(d > 90.0, "{}: {:?} and {:?} too alike ({d:.0})", p.title, a.name, b.name);
                }
            }
        }
    }

    #[test]
    fn the_target_is_marked_and_the_plane_change_loss_dotted() {
        let (plot, mut flight, mu) = zmap_flight();
        let panels = plot.panels(&flight, flight.end_t_s);
        let names =
            |k: usize, panels: &[Panel]| -> Vec<String> { panels[k].curves.iter().map(|c| c.name.clone()).collect() };
        // The Z-MAP's target is circular at 80 km: one line, and the circular speed there.
        assert!(names(0, &panels).contains(&"target orbit's altitude (80 km)".to_string()));
        let (h, v) = plot.target_speed(&flight).unwrap();
        assert_eq!(h, 80_000.0, "the flight ends above the target: held to its altitude");
        assert!((v - (mu / (plot.radius_m + 80_000.0)).sqrt()).abs() < 1e-9);
        let speed = &panels[1].curves;
        let target = speed.iter().find(|c| c.name == "target orbit's inertial speed at 80 km (vis-viva)").unwrap();
        assert_eq!((target.pen, target.lines[0][0].1), (Pen::Dashed, v));
        assert!(!names(6, &panels).iter().any(|n| n.starts_with("plane-change")), "none without a plane change");
        // An elliptic target: both apsides; one far above the flight is named, not drawn.
        flight.target_apoapsis_altitude_m = 35_786_000.0;
        flight.target_periapsis_altitude_m = 185_000.0;
        flight.delta_v.plane_change_loss_m_s = Some(12.5);
        let panels = plot.panels(&flight, flight.end_t_s);
        let apo = panels[0].curves.iter().find(|c| c.name.starts_with("target apoapsis")).unwrap();
        assert_eq!(apo.name, "target apoapsis (35786 km, above the panel)");
        assert!(apo.lines.is_empty());
        assert!(names(0, &panels).contains(&"target periapsis (185 km)".to_string()));
        let dot = panels[6].curves.last().unwrap();
        assert_eq!(dot.name, "plane-change loss at the end (12.5 m/s, part of the steering loss)");
        assert_eq!((dot.pen, dot.lines[0][0]), (Pen::Dot, (flight.end_t_s, 12.5)));
        // And on the page: the legend rows say it.
        let svg = plot.render(&flight).unwrap();
        assert!(svg.contains("plane-change loss at the end (12.5 m/s, part of the steering loss)"));
        assert!(svg.contains("target periapsis (185 km)"));
    }

    #[test]
    fn interpolates_the_track() {
        let tr = [(0.0, 0.0, 0.0), (10.0, 100.0, 50.0)];
        assert_eq!(at_time(&tr, 5.0), Some((50.0, 25.0)));
        assert_eq!(at_time(&tr, 20.0), Some((100.0, 50.0)));
        assert_eq!(at_time(&[], 1.0), None);
    }
}
