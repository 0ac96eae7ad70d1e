//! The Monte Carlo page's list of its dispersions: each field as the file
//! names it, its distribution and parameters, and whether the deviation is
//! a fraction of the nominal value (shown in %) or in the key's unit.

use super::names::unit_of;
use crate::export::plot::style::{self, anchored};
use crate::export::plot::PlotError;
use ascent_core::batch::{Dispersion, Distribution};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Rows the list takes at most per column (one column up to this many).
const ROWS: usize = 12;
/// Height of a row, px.
const ROW_H: u32 = 26;

/// The list's height for `n` dispersions, px (0 for none).
pub(super) fn height(n: usize) -> u32 {
    if n == 0 {
        return 0;
    }
    70 + ROW_H * n.div_ceil(columns(n)).min(ROWS) as u32
}

fn columns(n: usize) -> usize {
    if n > ROWS {
        2
    } else {
        1
    }
}

/// One dispersion in words: `payload.mass_kg: normal, σ 10 kg`,
/// `stage[0].engines[0].mass_flow_kg_s: normal, σ 1 % of the nominal`.
pub(super) fn describe(d: &Dispersion) -> String {
    let field = d.field.to_string();
    let leaf = field.rsplit('.').next().unwrap_or(&field);
    let unit = unit_of(leaf).1.unwrap_or("");
    let num = |v: f64| {
        let (v, u) = if d.relative { (v * 100.0, "%") } else { (v, unit) };
        if u.is_empty() {
            style::tick(v)
        } else {
            format!("{} {u}", style::tick(v))
        }
    };
    let mean = |m: f64| if m == 0.0 { String::new() } else { format!(", mean {}", num(m)) };
    let what = match d.distribution {
        Distribution::Normal { mean: m, sigma } => format!("normal, σ {}{}", num(sigma), mean(m)),
        Distribution::Uniform { min, max } => format!("uniform, {} to {}", num(min), num(max)),
        Distribution::TruncatedNormal { mean: m, sigma, min, max } => {
            format!("truncated normal, σ {}{}, within {} to {}", num(sigma), mean(m), num(min), num(max))
        }
    };
    let of = if d.relative { " of the nominal" } else { "" };
    format!("{field}: {what}{of}")
}

/// The list, in the file's order, in one or two columns; past what they
/// hold, a count of the rest.
pub(super) fn draw(area: &DrawingArea<SVGBackend, Shift>, list: &[Dispersion]) -> Result<(), PlotError> {
    let (w, _) = area.dim_in_pixel();
    let title =
        format!("Dispersions ({} fields; each flight flies the nominal value plus a deviation drawn so)", list.len());
    area.draw_text(&title, &anchored(style::PANEL, HPos::Left, VPos::Top), (24, 16))?;
    let cols = columns(list.len());
    let rows = list.len().div_ceil(cols).min(ROWS);
    let col_w = (w as i32 - 48) / cols as i32;
    let max_chars = (col_w as usize / 9).max(20);
    for (i, d) in list.iter().enumerate().take(rows * cols) {
        let (col, r) = (i / rows, i % rows);
        let (x, y) = (24 + col as i32 * col_w, 58 + r as i32 * ROW_H as i32);
        let mut line = describe(d);
        if i + 1 == rows * cols && list.len() > rows * cols {
            line = format!("… {} more (the dispersions file lists them)", list.len() - i);
        } else if line.chars().count() > max_chars {
            line = line.chars().take(max_chars - 1).collect::<String>() + "…";
        }
        area.draw_text(&line, &anchored(style::TICK, HPos::Left, VPos::Top), (x, y))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_dispersion_reads_with_its_distribution_and_unit() {
        let z = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/campaigns/zmap-dispersions.toml"))
                .unwrap();
        let list = ascent_core::batch::load_dispersions(&text, &z.vehicle, &z.mission).unwrap();
        let lines: Vec<String> = list.iter().map(describe).collect();
        assert_eq!(
            lines,
            [
                "stage[0].engines[0].mass_flow_kg_s: normal, σ 1 % of the nominal",
                "stage.core.engines[0].isp_vac_s: truncated normal, σ 0.5 %, within -1.5 % to 1.5 % of the nominal",
                "stage.upper.dry_mass_kg: uniform, -20 kg to 20 kg",
                "payload.mass_kg: normal, σ 10 kg",
                "aero.drag_coefficient: normal, σ 5 % of the nominal",
                "mission.guidance.tau_s: uniform, -3 s to 3 s",
            ]
        );
        let shifted = Dispersion { distribution: Distribution::Normal { mean: 2.0, sigma: 1.0 }, ..list[3].clone() };
        assert_eq!(describe(&shifted), "payload.mass_kg: normal, σ 1 kg, mean 2 kg");
        assert_eq!((height(0), height(6), height(12), height(13), height(1000)), (0, 226, 382, 252, 382));
    }
}
