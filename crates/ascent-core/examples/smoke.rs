use ascent_core::Options;
fn main() {
    let f = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
    let mut m = f.mission.clone();
    if std::env::args().any(|a| a == "drag") {
        m.drag = true;
    }
    let fl = ascent_core::simulate(&f.vehicle, &m, &Options::default()).unwrap();
    for e in &fl.events {
        println!(
            "{:10.3} {:24} {:12?} {:10.1} {:8.1} {:9.1}",
            e.t_s, e.name, e.stage, e.altitude_m, e.speed_m_s, e.mass_kg
        );
    }
    println!("{:?} {:?}", fl.outcome, fl.final_orbit);
    println!("{:?}\n{:?}\n{:?}\n{:?}", fl.delta_v, fl.cutoff, fl.circularisation, fl.solver);
    for s in &fl.stages {
        println!("{:?}", s);
    }
}
