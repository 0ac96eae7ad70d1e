//! Seed 002's table 4.1 from the simulator, beside the book's (a Markdown table).
//!
//! `cargo run --release -p ascent-core --example table_4_1`
use ascent_core::gravity_turn;
use ascent_core::gravity_turn::TABLE_4_1;
use ascent_core::{EARTH_MU_BOOK_M3_S2, EARTH_RADIUS_BOOK_M};

fn main() {
    let rtol = 1e-11;
    println!("Book's Earth: K = {EARTH_MU_BOOK_M3_S2:e} m^3/s^2, R0 = {EARTH_RADIUS_BOOK_M} m; Dormand-Prince rtol {rtol:e}.");
    println!();
    println!("| W_s | R/R0-1 ours | book | err % | eta_b ours | book | err % | V_ch ours (km/s) | book | err % | shots | RHS evals |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let (mut worst_r, mut worst_eta, mut worst_v) = (0.0f64, 0.0f64, 0.0f64);
    for row in TABLE_4_1.iter().filter(|r| r.w_s > 1.0) {
        match gravity_turn(EARTH_MU_BOOK_M3_S2, EARTH_RADIUS_BOOK_M, row.w_s, rtol) {
            Ok(r) => {
                let e = |a: f64, b: f64| 100.0 * (a - b) / b;
                let (er, ee, ev) = (
                    e(r.radius_ratio_minus_1, row.r_over_r0_minus_1),
                    e(r.eta_b, row.eta_b),
                    e(r.v_ch_m_s / 1000.0, row.v_ch_km_s),
                );
                worst_r = worst_r.max(er.abs());
                worst_eta = worst_eta.max(ee.abs());
                worst_v = worst_v.max(ev.abs());
                println!(
                    "| {:.2} | {:.5} | {:.4} | {:+.2} | {:.4} | {:.4} | {:+.2} | {:.4} | {:.4} | {:+.3} | {} | {} |",
                    row.w_s,
                    r.radius_ratio_minus_1,
                    row.r_over_r0_minus_1,
                    er,
                    r.eta_b,
                    row.eta_b,
                    ee,
                    r.v_ch_m_s / 1000.0,
                    row.v_ch_km_s,
                    ev,
                    r.iterations,
                    r.solver.rhs_evaluations
                );
            }
            Err(e) => println!("| {:.2} | error: {e} |", row.w_s),
        }
    }
    println!();
    println!("Worst errors: R/R0-1 {worst_r:.2} %, eta_b {worst_eta:.2} %, V_ch {worst_v:.3} %.");
}
