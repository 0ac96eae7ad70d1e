//! The largest payload as one program (`optimize::max_payload`): the
//! payload a variable beside the ascent's, found with its ascent in one
//! solve. What makes it the answer: the last stage burns to depletion, the
//! orbit is met to the program's tolerance, a heavier payload's own optimal
//! ascent misses, the tuned program (another method, another code) carries
//! no more, and the answer does not depend on where the program started.

use ascent_core::optimize::{self, OptimizeOptions};
use ascent_core::payload::{self, PayloadMethod, PayloadOptions};
use ascent_core::{load_str, ZMAP_TOML};

#[test]
fn the_program_burns_the_last_stage_out_into_the_orbit_and_a_heavier_payload_misses() {
    let z = load_str(ZMAP_TOML).unwrap();
    let settings = OptimizeOptions::default();
    let c = optimize::max_payload(&z.vehicle, &z.mission, &settings, z.vehicle.payload_kg).unwrap();
    assert!(c.optimum.reached && c.optimum.exact, "{:?}", c.optimum.constraints);
    // Depleted: the kick stage's 200 kg of propellant all burnt (what is
    // left over would carry more payload).
    let last = z.vehicle.stages.last().unwrap();
    let left = c.optimum.flight.end_mass_kg - c.payload_kg - last.dry_mass_kg;
    assert!(left.abs() < 0.01, "propellant left {left} kg");
    // A payload 0.5 % heavier: its own optimal ascent, from the answer's,
    // misses the orbit to the same tolerance.
    let mut heavier = z.vehicle.clone();
    heavier.payload_kg = 1.005 * c.payload_kg;
    let o = optimize::optimize_from(&heavier, &z.mission, &settings, Some(&c.optimum.warm)).unwrap();
    assert!(!o.exact, "{} kg met the orbit too: {:?}", heavier.payload_kg, o.constraints);
    // The tuned program (the file's exponential family and the closed
    // loop) carries no more.
    let tune = PayloadOptions { method: PayloadMethod::Tune, ..PayloadOptions::default() };
    let tuned = payload::payload(&z.vehicle, &z.mission, &tune).unwrap();
    assert!(tuned.reached && tuned.payload_kg < c.payload_kg, "tune {} optimal {}", tuned.payload_kg, c.payload_kg);
}

#[test]
fn the_answer_does_not_depend_on_the_start() {
    // From the file's payload, from lighter and heavier ones (the heavier
    // start's tune misses: the start is moved lighter; the lighter one's
    // flight leaves the kick stage unlit: it is moved heavier).
    let z = load_str(ZMAP_TOML).unwrap();
    let settings = OptimizeOptions::default();
    let answers: Vec<f64> = [1840.0, 3000.0, 3767.0]
        .iter()
        .map(|&start| {
            let c = optimize::max_payload(&z.vehicle, &z.mission, &settings, start).unwrap();
            assert!(c.optimum.reached, "from {start}");
            c.payload_kg
        })
        .collect();
    let (lo, hi) = answers.iter().fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo <= 1e-3 * lo, "{answers:?}");
}
