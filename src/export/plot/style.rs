//! What both pages share: page width, font sizes (plotters writes
//! `font-size` as size / 1.24, so 14 is the smallest that prints ≥ 11 px),
//! a palette of contrasting colours, and the range helpers every panel uses.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Page width, px.
pub const WIDTH: u32 = 1600;
/// Tick labels, legends, event list.
pub const TICK: f64 = 18.0;
/// Axis descriptions.
pub const AXIS: f64 = 20.0;
/// Panel titles.
pub const PANEL: f64 = 24.0;
/// Page title.
pub const PAGE: f64 = 32.0;

/// A sans-serif text style of `size`, black.
pub fn text(size: f64) -> TextStyle<'static> {
    TextStyle::from(("sans-serif", size).into_font()).color(&BLACK)
}

/// A text style anchored at (`h`, `v`).
pub fn anchored(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    text(size).pos(Pos::new(h, v))
}

/// The Okabe–Ito palette (safe for the common colour-vision
/// deficiencies), darkened where a light one would vanish on white: blue.
/// Series drawn together take colours of different hue *and* lightness
/// (blue, vermilion, bluish green, reddish purple, orange, black), never
/// vermilion beside orange, which protan and deutan eyes see alike.
pub const BLUE: RGBColor = RGBColor(0, 90, 181);
/// Vermilion.
pub const RED: RGBColor = RGBColor(213, 64, 0);
/// Bluish green.
pub const GREEN: RGBColor = RGBColor(0, 140, 100);
/// Reddish purple.
pub const PURPLE: RGBColor = RGBColor(170, 80, 150);
/// Orange (Okabe–Ito's): yellower and lighter than the vermilion.
pub const ORANGE: RGBColor = RGBColor(230, 159, 0);
/// Sky blue, darkened.
pub const SKY: RGBColor = RGBColor(40, 140, 200);
/// Grey for marks behind the data.
pub const GREY: RGBColor = RGBColor(120, 120, 120);
/// Near black.
pub const INK: RGBColor = RGBColor(30, 30, 30);

/// A drawable range around `lo..hi`: padded by `pad` of its span, widened
/// when empty or a single value, (0, 1) when nothing finite was seen.
pub fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let w = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - w, hi + w);
    }
    let span = hi - lo;
    (lo - pad * span, hi + pad * span)
}

/// The finite extent of some values: (min, max), or (NaN, NaN) for none.
pub fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values.into_iter().filter(|v| v.is_finite()).fold((f64::NAN, f64::NAN), |(lo, hi), v| {
        (if lo.is_nan() || v < lo { v } else { lo }, if hi.is_nan() || v > hi { v } else { hi })
    })
}

/// A tick label: few digits, no trailing noise (`0.5`, `120`, `1.2e6`).
/// Up to six decimals, so that the ticks of a narrow axis differ (an
/// inclination spread over 28.5000–28.5004° labelled 28.5 five times with
/// three); the ticks are round numbers, so a wide axis keeps its short labels.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e6).contains(&a) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    }
}

/// Viridis-like colour for `f` in [0, 1] (linear between five of its stops).
pub fn ramp(f: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let f = if f.is_finite() { f.clamp(0.0, 1.0) } else { 0.0 };
    let x = f * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let w = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * w).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A chart of two f64 axes on the SVG page.
pub type Chart<'a> = ChartContext<
    'a,
    SVGBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The mesh every panel draws: white minor lines, faint grey major ones,
/// tick and axis-label fonts, the two axis labels, ticks by [`tick`]. The
/// caller adds what its panel differs by (a disabled mesh, tick counts) and
/// draws it.
pub fn mesh<'a, 'b>(
    chart: &'b mut Chart<'a>,
    x_desc: &str,
    y_desc: &str,
) -> plotters::chart::MeshStyle<
    'a,
    'b,
    plotters::coord::types::RangedCoordf64,
    plotters::coord::types::RangedCoordf64,
    SVGBackend<'a>,
> {
    let mut m = chart.configure_mesh();
    m.light_line_style(WHITE)
        .bold_line_style(GREY.mix(0.25))
        .label_style(text(TICK))
        .axis_desc_style(text(AXIS))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&tick_of)
        .y_label_formatter(&tick_of);
    m
}

/// The series legend every chart draws (in `corner`): the tick font on a
/// nearly opaque white box with a grey border. Any coordinate system.
pub fn series_legend<'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    corner: SeriesLabelPosition,
) -> Result<(), super::PlotError> {
    chart
        .configure_series_labels()
        .position(corner)
        .label_font(text(TICK))
        .background_style(WHITE.mix(0.9))
        .border_style(GREY)
        .draw()?;
    Ok(())
}

/// [`tick`] of a tick value, as the mesh's formatters take it.
fn tick_of(v: &f64) -> String {
    tick(*v)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn ranges_are_always_drawable() {
        assert_eq!(padded(f64::NAN, f64::NAN, 0.05), (0.0, 1.0));
        assert_eq!(padded(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (lo, hi) = padded(10.0, 10.0, 0.05);
        assert!(lo < 10.0 && hi > 10.0);
        assert_eq!(padded(0.0, 100.0, 0.1), (-10.0, 110.0));
        assert_eq!(extent([3.0, f64::NAN, -1.0, f64::INFINITY]), (-1.0, 3.0));
        assert_eq!(tick(120.0), "120");
        assert_eq!(tick(28.5002), "28.5002");
        assert_eq!(tick(0.1 + 0.2), "0.3");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(2.5e7), "2.5e7");
        assert_eq!(ramp(0.0), RGBColor(68, 1, 84));
        assert_eq!(ramp(1.0), RGBColor(253, 231, 37));
    }

    /// Distance between two colours in RGB.
    pub fn apart(a: RGBColor, b: RGBColor) -> f64 {
        let d = |x: u8, y: u8| x as f64 - y as f64;
        d(a.0, b.0).hypot(d(a.1, b.1)).hypot(d(a.2, b.2))
    }

    #[test]
    fn the_orange_is_not_the_vermilion() {
        // They were 57 apart (200, 120, 0 against 213, 64, 0), one colour to a deutan eye.
        assert!(apart(ORANGE, RED) > 90.0);
    }
}
