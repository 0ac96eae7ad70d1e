//! Validation against published results and numerical evidence
//! (VALIDATION.md lists every case; `cargo run --release -p ascent-core
//! --example validation` regenerates it).

use ascent_core::gravity_turn::TABLE_4_1;
use ascent_core::{EARTH_MU_BOOK_M3_S2, EARTH_RADIUS_BOOK_M};

use ascent_core::Method;
use ascent_core::{gravity_turn, work_precision, WorkPrecisionPoint};

/// Seed 002 (Nesterenko, KhAI 2009), table 4.1: a pure gravity turn at
/// constant thrust acceleration on the book's Earth (K = 3.986·10¹⁴ m³/s²,
/// R0 = 6371 km, no atmosphere, no rotation), flown by the simulator's own
/// equations of motion with the initial tilt solved so that the path is
/// horizontal when local circular speed is reached.
///
/// Measured (rtol 1e-11, `--example table_4_1`): η_b 0.10–0.22 % above the
/// book, V_ch 0.05–0.11 % below, R/R0 − 1 within the book's 4-decimal
/// printing. The problem is dimensionless in W_s, our result converges to 9
/// digits as rtol shrinks, and the book's own V_ch, η_b and R satisfy its
/// (4.9) to 0.008 %: so the residual 0.1–0.2 % is the book's numerical
/// integration, not a different model. The one row off by more than 0.5 %,
/// R/R0 − 1 at W_s = 10 (0.00126 against 0.0013), is the book's rounding to
/// four decimals: 0.00126 prints as 0.0013.
#[test]
fn val_seed002_table_4_1_from_the_simulator() {
    for row in TABLE_4_1.iter().filter(|r| r.w_s > 1.0) {
        let run = gravity_turn(EARTH_MU_BOOK_M3_S2, EARTH_RADIUS_BOOK_M, row.w_s, 1e-9).unwrap();
        assert!(run.flight_path_angle_rad.abs() < 1e-10, "W_s {}: not solved: {run:?}", row.w_s);
        let eta_err = (run.eta_b - row.eta_b) / row.eta_b;
        let vch_err = (run.v_ch_m_s / 1000.0 - row.v_ch_km_s) / row.v_ch_km_s;
        assert!(eta_err.abs() < 5e-3, "W_s {}: eta_b {} vs {}", row.w_s, run.eta_b, row.eta_b);
        assert!(vch_err.abs() < 5e-3, "W_s {}: V_ch {} vs {}", row.w_s, run.v_ch_m_s, row.v_ch_km_s);
        // The book's systematic offset, measured: its eta_b is low and its V_ch high.
        assert!(eta_err > 0.0 && vch_err < 0.0, "W_s {}: {eta_err} {vch_err}", row.w_s);
        let r_err = run.radius_ratio_minus_1 - row.r_over_r0_minus_1;
        assert!(
            r_err.abs() <= 0.5e-4 || (r_err / row.r_over_r0_minus_1).abs() < 5e-3,
            "W_s {}: R/R0 - 1 {} vs {}",
            row.w_s,
            run.radius_ratio_minus_1,
            row.r_over_r0_minus_1
        );
        // Bounds (S2-4.13, 4.14): 1 − 1/W_s < η_b < 1.
        assert!(run.eta_b > 1.0 - 1.0 / row.w_s && run.eta_b < 1.0);
    }
}

fn zmap_work_precision(drag: bool) -> (Vec<WorkPrecisionPoint>, Vec<WorkPrecisionPoint>) {
    let z = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
    let mut m = z.mission.clone();
    m.drag = drag;
    let dp: Vec<(Method, f64)> =
        [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12].iter().map(|&r| (Method::DormandPrince45, r)).collect();
    let rk: Vec<(Method, f64)> = [2.0, 1.0, 0.5].iter().map(|&h| (Method::Rk4 { step_s: h }, 1e-9)).collect();
    (work_precision(&z.vehicle, &m, &dp, 1e-13).unwrap(), work_precision(&z.vehicle, &m, &rk, 1e-13).unwrap())
}

/// Least-squares slope of log(position error) against log(x).
fn slope(points: &[WorkPrecisionPoint], x: impl Fn(&WorkPrecisionPoint) -> f64) -> f64 {
    let xs: Vec<f64> = points.iter().map(|p| x(p).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.position_error.max(1e-300).ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Work–precision of the whole Z-MAP flight (staging, events, circularisation):
/// Dormand–Prince shows at least its fifth order and reaches 1e-12 relative
/// with no floor above 1e-9; RK4 shows its fourth order in the step.
/// Measured (`--example work_precision`): drag off, dopri5 rtol 1e-6 → 1e-12
/// takes 163 → 1189 evaluations for 3.5e-7 → 4.5e-13; RK4 at 2, 1, 0.5 s
/// steps: 7.9e-9, 4.5e-10, 2.7e-11 (order 4.1).
#[test]
fn val_work_precision_of_the_zmap_flight() {
    for drag in [false, true] {
        let (dp, rk) = zmap_work_precision(drag);
        let best = dp.iter().map(|p| p.position_error).fold(f64::INFINITY, f64::min);
        assert!(best < 1e-11, "drag {drag}: best {best}");
        assert!(dp.last().unwrap().velocity_error < 1e-9, "drag {drag}: {:?}", dp.last());
        // Adaptive: error against work. Fixed step: error against the step
        // (the evaluations spent locating events blur the work axis).
        let order_dp = -slope(&dp, |p| p.rhs_evaluations as f64);
        assert!(order_dp > 4.5, "drag {drag}: dopri5 order {order_dp}");
        let order_rk = slope(&rk, |p| match p.method {
            Method::Rk4 { step_s } => step_s,
            Method::DormandPrince45 | Method::DormandPrince853 => f64::NAN,
        });
        assert!((3.5..6.0).contains(&order_rk), "drag {drag}: rk4 order {order_rk}");
        // Work grows as the tolerance shrinks.
        assert!(dp.windows(2).all(|w| w[1].rhs_evaluations > w[0].rhs_evaluations));
    }
}
