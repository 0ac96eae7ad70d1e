//! Work–precision of the Z-MAP flight (Markdown tables): final-state error
//! against a very tight reference versus right-hand-side evaluations, for each
//! integrator, with drag off (the seed's mission, ends in orbit) and on (ends
//! on impact).
//!
//! `cargo run --release -p ascent-core --example work_precision`

use ascent_core::work_precision;
use ascent_core::Method;

fn main() {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).expect("embedded vehicle");
    let reference = 1e-13;
    let mut cases: Vec<(Method, f64)> = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
        .iter()
        .map(|&r| (Method::DormandPrince45, r))
        .collect();
    for step in [2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02] {
        cases.push((Method::Rk4 { step_s: step }, 1e-9));
    }
    println!("Reference: Dormand-Prince at rtol {reference:e}. Errors are relative (|dr|/|r|, |dv|/|v|) at the end of the flight.");
    for drag in [false, true] {
        let mut m = z.mission.clone();
        m.drag = drag;
        println!();
        println!(
            "Drag {}:",
            if drag { "on (the flight ends on impact)" } else { "off (the seed's mission, ends in orbit)" }
        );
        println!();
        println!("| method | RHS evaluations | position error | velocity error | end-time error (s) |");
        println!("|---|---:|---:|---:|---:|");
        for p in work_precision(&z.vehicle, &m, &cases, reference).expect("flights run") {
            let name = match p.method {
                Method::DormandPrince45 => format!("dopri5 rtol {:.0e}", p.rtol),
                Method::DormandPrince853 => format!("dop853 rtol {:.0e}", p.rtol),
                Method::Rk4 { step_s } => format!("rk4 step {step_s} s"),
            };
            println!(
                "| {} | {} | {:.2e} | {:.2e} | {:.2e} |",
                name, p.rhs_evaluations, p.position_error, p.velocity_error, p.end_time_error_s
            );
        }
    }
}
