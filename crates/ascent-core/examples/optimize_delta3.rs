//! Betts' Delta III by `optimize::optimize`: final mass, flights, time.
//! `cargo run --release -p ascent-core --example optimize_delta3 [FILE]`
use ascent_core::{file, optimize};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "vehicles/delta-iii-gto.toml".into());
    let f = file::load_str(&std::fs::read_to_string(path)?)?;
    let t = Instant::now();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    let mut s = optimize::OptimizeOptions::default();
    if let Some(v) = env("KB") {
        s.knots_before = v as usize;
    }
    if let Some(v) = env("KL") {
        s.knots_last = v as usize;
    }
    if let Some(v) = env("IT") {
        s.sqp.max_iterations = v as usize;
    }
    if let Some(v) = env("RISE") {
        s.vertical_rise_s = v;
    }
    if let Some(v) = env("FD") {
        s.sqp.fd_step = v;
    }
    if let Some(v) = env("TR") {
        s.sqp.trust = v;
    }
    let o = optimize::optimize(&f.vehicle, &f.mission, &s)?;
    println!(
        "final mass {:.3} kg (guess {:.1} kg, {} tune flights), {:?} after {} iterations, {} evaluations, {:.2} s; constraints {:?}",
        o.flight.end_mass_kg,
        o.initial_mass_kg,
        o.tune_flights,
        o.sqp.end,
        o.sqp.iterations,
        o.sqp.evaluations,
        t.elapsed().as_secs_f64(),
        o.constraints
    );
    if let ascent_core::guidance::Guidance::PitchTable(p) = &o.mission.guidance {
        for (t, q) in &p.points {
            println!("  {t:9.3} s {:8.4} deg", q.to_degrees());
        }
    }
    Ok(())
}
