use super::*;
use crate::estimate::budget::{budget, BudgetOptions};
use crate::file;
use crate::vehicle::{Aero, Engine, Stage};
use approx::assert_relative_eq;

fn engine(count: u32, mdot: f64, ve_sl: f64, ve_vac: f64) -> Engine {
    Engine { count, mass_flow_kg_s: mdot, exhaust_velocity_sl_m_s: ve_sl, exhaust_velocity_vac_m_s: ve_vac }
}

fn stage(name: &str, dry: f64, prop: f64, engines: Vec<Engine>, with_next: bool) -> Stage {
    Stage {
        name: name.into(),
        dry_mass_kg: dry,
        propellant_kg: prop,
        engines,
        burns_with_next: with_next,
        ignitions: None,
    }
}

fn vehicle(stages: Vec<Stage>, payload: f64) -> Vehicle {
    Vehicle::new("test", stages, payload, Aero::constant(0.5, 2.0)).unwrap()
}

fn zmap() -> file::VehicleFile {
    file::load_str(file::ZMAP_TOML).unwrap()
}

/// Boosters 2 x 100 kg/s for 10 s beside a core of 50 kg/s for 60 s, then an upper stage.
fn boosters_and_core() -> Vehicle {
    vehicle(
        vec![
            stage("boosters", 400.0, 2000.0, vec![engine(2, 100.0, 2000.0, 2400.0)], true),
            stage("core", 800.0, 3000.0, vec![engine(1, 50.0, 2500.0, 3000.0)], false),
            stage("upper", 200.0, 800.0, vec![engine(1, 4.0, 1000.0, 3300.0)], false),
        ],
        100.0,
    )
}

/// `n` strap-ons listed as separate stages beside a core, then an upper
/// stage; booster `i` carries `600 + step·i` kg at 20 kg/s.
fn strap_ons(n: usize, step: f64) -> Vehicle {
    let mut stages: Vec<Stage> = (0..n)
        .map(|i| stage(&format!("b{i}"), 50.0, 600.0 + step * i as f64, vec![engine(1, 20.0, 2200.0, 2600.0)], true))
        .collect();
    stages.push(stage("core", 2000.0, 15000.0, vec![engine(1, 150.0, 2600.0, 3100.0)], false));
    stages.push(stage("upper", 500.0, 3000.0, vec![engine(1, 10.0, 1500.0, 3300.0)], false));
    vehicle(stages, 1000.0)
}

#[test]
fn runtime_rules() {
    let v = boosters_and_core();
    let mut s = pad_state(&v);
    assert_relative_eq!(attached_mass_kg(&v, &s), 7300.0);
    assert_eq!(next_group(&v, &s), Some(0..2));
    assert_eq!(separating(&v, &s), 0..0);
    s[0].ignited = true;
    s[1].ignited = true;
    assert_eq!(next_group(&v, &s), Some(2..3));
    // The core runs dry first: it waits for the boosters below it.
    s[1].burnt_out = true;
    s[1].propellant_kg = 0.0;
    assert_eq!(separating(&v, &s), 0..0);
    s[0].burnt_out = true;
    s[0].propellant_kg = 0.0;
    assert_eq!(separating(&v, &s), 0..2);
    s[0].separated = true;
    s[1].separated = true;
    assert_relative_eq!(attached_mass_kg(&v, &s), 1100.0);
    // The last stage never separates, and nothing is left to ignite.
    s[2].ignited = true;
    s[2].burnt_out = true;
    assert_eq!(separating(&v, &s), 2..2);
    assert_eq!(next_group(&v, &s), None);
    assert!(!s[2].is_burning());
}

#[test]
fn burns_from_the_pad_by_hand() {
    let v = boosters_and_core();
    let b: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    assert_eq!(b.len(), 3);
    // 1: boosters + core for 10 s; 2000 kg of the boosters and 500 of the core.
    assert_eq!(b[0].stages, vec![0, 1]);
    assert_eq!((b[0].start_s, b[0].duration_s), (0.0, 10.0));
    assert_relative_eq!(b[0].mass_start_kg, 7300.0);
    assert_relative_eq!(b[0].mass_end_kg, 4800.0, max_relative = 1e-15);
    assert_relative_eq!(b[0].mass_flow_kg_s, 250.0);
    assert_relative_eq!(b[0].thrust_vac_n, 200.0 * 2400.0 + 50.0 * 3000.0);
    let ve1 = (200.0 * 2400.0 + 50.0 * 3000.0) / 250.0;
    assert_relative_eq!(b[0].dv_vac_m_s, ve1 * (7300.0_f64 / 4800.0).ln(), max_relative = 1e-14);
    assert_eq!(b[0].separated, 0..1);
    assert_relative_eq!(b[0].thrust_n(&v, 1e5, 1e5), 200.0 * 2000.0 + 50.0 * 2500.0, max_relative = 1e-15);
    // 2: the core alone on its 2500 kg left, after dropping 400 kg.
    assert_eq!(b[1].stages, vec![1]);
    assert_relative_eq!(b[1].start_s, 10.0);
    assert_relative_eq!(b[1].duration_s, 50.0, max_relative = 1e-14);
    assert_relative_eq!(b[1].mass_start_kg, 4400.0, max_relative = 1e-15);
    assert_relative_eq!(b[1].dv_vac_m_s, 3000.0 * (4400.0_f64 / 1900.0).ln(), max_relative = 1e-13);
    assert_eq!(b[1].separated, 1..2);
    // 3: the upper stage, which stays with the payload.
    assert_eq!(b[2].stages, vec![2]);
    assert_relative_eq!(b[2].start_s, 60.0, max_relative = 1e-14);
    assert_relative_eq!(b[2].duration_s, 200.0);
    assert_relative_eq!(b[2].mass_start_kg, 1100.0, max_relative = 1e-15);
    assert_relative_eq!(b[2].dv_vac_m_s, 3300.0 * (1100.0_f64 / 300.0).ln(), max_relative = 1e-14);
    assert_eq!(b[2].separated, 2..2);
}

#[test]
fn core_empty_before_boosters_separates_with_them() {
    let v = vehicle(
        vec![
            stage("boosters", 300.0, 4000.0, vec![engine(1, 100.0, 2000.0, 2400.0)], true),
            stage("core", 500.0, 1000.0, vec![engine(1, 50.0, 2500.0, 3000.0)], false),
            stage("upper", 100.0, 500.0, vec![engine(1, 5.0, 1000.0, 3200.0)], false),
        ],
        50.0,
    );
    let mut walk = burns(&v, &pad_state(&v));
    let b1 = walk.next().unwrap();
    assert_eq!((b1.stages.clone(), b1.duration_s, b1.separated), (vec![0, 1], 20.0, 0..0));
    assert!(walk.state()[1].burnt_out && !walk.state()[1].separated);
    let b2 = walk.next().unwrap();
    assert_eq!((b2.stages.clone(), b2.duration_s, b2.separated), (vec![0], 20.0, 0..2));
    assert_relative_eq!(b2.mass_start_kg, 50.0 + 300.0 + 2000.0 + 500.0 + 600.0);
    let b3 = walk.next().unwrap();
    assert_eq!(b3.stages, vec![2]);
    assert_relative_eq!(b3.mass_start_kg, 650.0);
    assert!(walk.next().is_none());
}

#[test]
fn zmap_burns_match_the_budget_before_it_used_them() {
    // `ascent budget --json` of the embedded Z-MAP on main, before the
    // budget walked `burns`: (burn time, ignition mass, burnout mass, vacuum dv).
    let main = [
        (23.692191053828658, 20980.0, 13731.847990902199, 926.8815663780788),
        (34.693446079436555, 11756.847990902199, 9380.0, 708.7590761821019),
        (129.72363226170333, 5173.0, 2873.0, 1989.7052340982623),
        (307.6923076923077, 2085.0, 1885.0, 311.5080392130273),
    ];
    let v = zmap().vehicle;
    let b: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    assert_eq!(b.len(), main.len());
    for (burn, &(t, m0, m1, dv)) in b.iter().zip(&main) {
        assert_eq!((burn.duration_s, burn.mass_start_kg, burn.mass_end_kg), (t, m0, m1));
        assert_relative_eq!(burn.dv_vac_m_s, dv, max_relative = 1e-13);
    }
    let stages: Vec<Vec<usize>> = b.iter().map(|b| b.stages.clone()).collect();
    assert_eq!(stages, [vec![0, 1], vec![1], vec![2], vec![3]]);
    let separated: Vec<Range<usize>> = b.iter().map(|b| b.separated.clone()).collect();
    assert_eq!(separated, [0..1, 1..2, 2..3, 3..3]);
}

#[test]
fn burn_time_on_the_zmap_by_hand() {
    let z = zmap();
    let v = &z.vehicle;
    let pad = pad_state(v);
    // Boosters + core: 2 x 118.71 kg/s at 1912.3 m/s and 68.51 kg/s at 3138.1 m/s.
    let mdot1 = 2.0 * 118.71 + 68.51;
    let ve1: f64 = (2.0 * 118.71 * 1912.3 + 68.51 * 3138.1) / mdot1;
    let m0 = 20_980.0;
    let t = burn_time_for_dv(v, &pad, 500.0).unwrap();
    assert_relative_eq!(t, m0 * (1.0 - (-500.0 / ve1).exp()) / mdot1, max_relative = 1e-12);
    // 2000 m/s: the boosters' 23.69 s, the core's remaining 2377 kg, then the Terrier.
    let t1 = 5625.0 / (2.0 * 118.71);
    let m1 = m0 - mdot1 * t1;
    let core_left = 4000.0 - 68.51 * t1;
    let t2 = core_left / 68.51;
    let m2 = m1 - 1975.0;
    let dv12 = ve1 * (m0 / m1).ln() + 3138.1 * (m2 / (m2 - core_left)).ln();
    let m3 = m2 - core_left - 4207.0;
    let t3 = m3 * (1.0 - (-(2000.0 - dv12) / 3383.3).exp()) / 17.73;
    let t = burn_time_for_dv(v, &pad, 2000.0).unwrap();
    assert_relative_eq!(t, t1 + t2 + t3, max_relative = 1e-12);

    // Mid-flight: boosters gone, the core burning with 1000 kg left.
    let mut s = pad.clone();
    s[0] = StageFuel { propellant_kg: 0.0, ignited: true, burnt_out: true, separated: true };
    s[1] = StageFuel { propellant_kg: 1000.0, ignited: true, burnt_out: false, separated: false };
    let m0: f64 = 1840.0 + 4207.0 + 1000.0 + 3088.0 + 245.0;
    let dv_core: f64 = 3138.1 * (m0 / (m0 - 1000.0)).ln();
    let m_upper = m0 - 1000.0 - 4207.0;
    let t = burn_time_for_dv(v, &s, 1500.0).unwrap();
    let t_upper = m_upper * (1.0 - (-(1500.0 - dv_core) / 3383.3).exp()) / 17.73;
    assert_relative_eq!(t, 1000.0 / 68.51 + t_upper, max_relative = 1e-12);

    // The Terrier ignited and just run dry (not yet marked): the Ant
    // ignites and still carries the Terrier's dry mass this burn.
    s[1] = StageFuel { propellant_kg: 0.0, ignited: true, burnt_out: true, separated: true };
    s[2] = StageFuel { propellant_kg: 0.0, ignited: true, burnt_out: false, separated: false };
    let m0: f64 = 1840.0 + 788.0 + 245.0;
    let t = burn_time_for_dv(v, &s, 100.0).unwrap();
    assert_relative_eq!(t, m0 * (1.0 - (-100.0_f64 / 3089.1).exp()) / 0.65, max_relative = 1e-12);

    // No Δv takes no time; more than the vehicle has, or NaN, is None.
    assert_eq!(burn_time_for_dv(v, &pad, 0.0), Some(0.0));
    assert_eq!(burn_time_for_dv(v, &pad, -5.0), Some(0.0));
    assert_eq!(burn_time_for_dv(v, &pad, 20_000.0), None);
    assert_eq!(burn_time_for_dv(v, &pad, f64::NAN), None);
    let all = burns(v, &pad).map(|b| b.duration_s).sum::<f64>();
    let dv = burns(v, &pad).map(|b| b.dv_vac_m_s).sum::<f64>();
    assert_relative_eq!(burn_time_for_dv(v, &pad, dv * (1.0 - 1e-12)).unwrap(), all, max_relative = 1e-9);
}

#[test]
fn summed_dv_is_the_budgets_vacuum_dv() {
    let z = zmap();
    for v in [z.vehicle.clone(), boosters_and_core(), strap_ons(20, 7.0), strap_ons(3, 0.0)] {
        let b = budget(&v, &z.mission, &BudgetOptions::default()).unwrap();
        let burns: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
        assert_eq!(burns.len(), b.phases.len());
        let dv: f64 = burns.iter().map(|b| b.dv_vac_m_s).sum();
        assert_relative_eq!(dv, b.available.dv_vacuum_m_s, max_relative = 1e-12);
        for (burn, phase) in burns.iter().zip(&b.phases) {
            assert_eq!(burn.duration_s, phase.burn_time_s);
            assert_eq!(burn.mass_start_kg, phase.ignition_mass_kg);
            assert_eq!(burn.mass_end_kg, phase.burnout_mass_kg);
        }
    }
}

#[test]
fn many_strap_ons_are_walked_without_a_cap() {
    // 24 boosters of different burn times: each burns out alone.
    let v = strap_ons(24, 7.0);
    let b: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    assert_eq!(b.len(), 26);
    for (k, burn) in b.iter().take(24).enumerate() {
        assert_eq!(burn.stages.len(), 25 - k);
        assert_eq!(burn.separated, k..k + 1);
    }
    // Identical boosters as separate stages and as one stage of 24 engines.
    let separate = strap_ons(24, 0.0);
    let mut stages = vec![stage("boosters", 24.0 * 50.0, 24.0 * 600.0, vec![engine(24, 20.0, 2200.0, 2600.0)], true)];
    stages.extend(separate.stages[24..].iter().cloned());
    let single = vehicle(stages, 1000.0);
    let a: Vec<Burn> = burns(&separate, &pad_state(&separate)).collect();
    let c: Vec<Burn> = burns(&single, &pad_state(&single)).collect();
    assert_eq!(a.len(), 3);
    assert_eq!(c.len(), 3);
    for (x, y) in a.iter().zip(&c) {
        assert_relative_eq!(x.dv_vac_m_s, y.dv_vac_m_s, max_relative = 1e-12);
        assert_relative_eq!(x.duration_s, y.duration_s, max_relative = 1e-12);
        assert_relative_eq!(x.mass_start_kg, y.mass_start_kg, max_relative = 1e-12);
    }
    // As many stages as the validator accepts: one burn per burnout, no cap.
    let n = crate::vehicle::MAX_STAGES - 2;
    let v = strap_ons(n, 1.0);
    assert_eq!(burns(&v, &pad_state(&v)).count(), n + 2);
    let dv: f64 = burns(&v, &pad_state(&v)).map(|b| b.dv_vac_m_s).sum();
    assert!(burn_time_for_dv(&v, &pad_state(&v), 0.999 * dv).is_some());
}

#[test]
fn odd_states_do_not_panic() {
    let v = boosters_and_core();
    assert_eq!(burns(&v, &[]).count(), 0);
    assert_eq!(burn_time_for_dv(&v, &[], 10.0), None);
    // A fresh stage with no propellant is skipped as empty.
    let mut s = pad_state(&v);
    s[2].propellant_kg = 0.0;
    let b: Vec<Burn> = burns(&v, &s).collect();
    assert_eq!(b.len(), 2);
    let mut s = pad_state(&v);
    s[0].propellant_kg = f64::NAN;
    assert!(burns(&v, &s).count() <= 3);
}

/// `boosters_and_core` with a fairing (50 kg on the upper stage at 70 s,
/// during the upper burn), an escape tower (30 kg on the upper stage at an
/// altitude) and a skirt (20 kg on the core at 100 s, after the core has
/// gone: it goes with it).
fn with_jettisons() -> Vehicle {
    use crate::vehicle::sequence::{Jettison, JettisonAt};
    let mut v = boosters_and_core();
    let j = |name: &str, mass_kg, stage, at| Jettison { name: name.into(), mass_kg, stage, at };
    v.sequence.jettisons = vec![
        j("fairing", 50.0, 2, JettisonAt::Time(70.0)),
        j("tower", 30.0, 2, JettisonAt::Altitude(80e3)),
        j("skirt", 20.0, 1, JettisonAt::Time(100.0)),
    ];
    v
}

#[test]
fn the_walk_drops_each_jettison_when_it_goes() {
    let v = with_jettisons();
    let walk: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    // Boosters + core 0–10 s, core 10–60 s, upper 60–70 s (ended by the
    // fairing's time), upper 70–260 s.
    let starts: Vec<f64> = walk.iter().map(|b| b.start_s).collect();
    assert_eq!(walk.len(), 4, "{starts:?}");
    assert_relative_eq!(walk[2].start_s, 60.0, max_relative = 1e-12);
    assert_relative_eq!(walk[2].duration_s, 10.0, max_relative = 1e-12);
    assert_relative_eq!(walk[3].duration_s, 190.0, max_relative = 1e-12);
    // Everything aboard at lift-off: 7,300 kg of stages and payload + 100 kg.
    assert_relative_eq!(walk[0].mass_start_kg, 7400.0);
    // The tower (an altitude) goes at the first separation, the fairing at
    // its time; the skirt goes with the core and is never jettisoned.
    let names = |b: &Burn| b.jettisoned.iter().map(|&k| v.sequence.jettisons[k].name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&walk[0]), ["tower"]);
    assert!(names(&walk[1]).is_empty());
    assert_eq!(names(&walk[2]), ["fairing"]);
    assert!(names(&walk[3]).is_empty());
    // Mass continuity: each m0 is the last m1 less what separated (with the
    // skirt the core still holds) and what was jettisoned.
    let skirt = |i: usize| if i == 1 { 20.0 } else { 0.0 };
    let dry = |b: &Burn| b.separated.clone().map(|i| v.stages[i].dry_mass_kg + skirt(i)).sum::<f64>();
    let jet = |b: &Burn| b.jettisoned.iter().map(|&k| v.sequence.jettisons[k].mass_kg).sum::<f64>();
    for k in 1..walk.len() {
        let p = &walk[k - 1];
        assert_relative_eq!(walk[k].mass_start_kg, p.mass_end_kg - dry(p) - jet(p), max_relative = 1e-12);
    }
    // The core's m0 has no skirt subtracted (it is the core's until it
    // separates) and the upper stage ignites with the fairing only.
    assert_relative_eq!(walk[1].mass_start_kg, 7400.0 - 2000.0 - 500.0 - 400.0 - 30.0, max_relative = 1e-12);
    assert_relative_eq!(walk[2].mass_start_kg, 100.0 + 200.0 + 800.0 + 50.0, max_relative = 1e-12);
    // The last stretch's Δv is Tsiolkovsky's without the fairing.
    let m0 = 100.0 + 200.0 + 800.0 - 40.0;
    assert_relative_eq!(walk[3].dv_vac_m_s, 3300.0 * (m0 / (300.0_f64)).ln(), max_relative = 1e-12);
}

#[test]
fn a_walk_from_mid_flight_knows_what_is_gone() {
    let v = with_jettisons();
    // During the upper burn at 65 s, the tower dropped already, 20 kg burnt.
    let mut s = pad_state(&v);
    for f in &mut s[..2] {
        f.ignited = true;
        f.burnt_out = true;
        f.separated = true;
        f.propellant_kg = 0.0;
    }
    s[2].ignited = true;
    s[2].propellant_kg = 780.0;
    let walk: Vec<Burn> = burns(&v, &s).since_liftoff(65.0).jettisoned(&[false, true, false]).collect();
    assert_eq!(walk.len(), 2);
    assert_relative_eq!(walk[0].duration_s, 5.0, max_relative = 1e-12);
    assert_relative_eq!(walk[0].mass_start_kg, 100.0 + 200.0 + 780.0 + 50.0, max_relative = 1e-12);
    assert_eq!(walk[0].jettisoned, [0]);
    assert_relative_eq!(walk[1].mass_start_kg, 100.0 + 200.0 + 760.0, max_relative = 1e-12);
    // Past the fairing's time it is gone without being told.
    let late: Vec<Burn> = burns(&v, &s).since_liftoff(75.0).jettisoned(&[false, true, false]).collect();
    assert_eq!(late.len(), 1, "{late:?}");
    assert_relative_eq!(late[0].mass_start_kg, 100.0 + 200.0 + 780.0, max_relative = 1e-12);
    // Not told about the tower, the walk keeps it to the next separation:
    // there is none, so to the end.
    let told_nothing: Vec<Burn> = burns(&v, &s).since_liftoff(75.0).collect();
    assert_relative_eq!(told_nothing[0].mass_start_kg, 100.0 + 200.0 + 780.0 + 30.0, max_relative = 1e-12);
}

/// A core of five equal engines (a group of four and a centre one, 100 kg/s
/// each, V_e 3,000 m/s in vacuum) whose centre one shuts down at `at`, then
/// an upper stage.
fn centre_engine_cut(at: crate::vehicle::sequence::CutoffAt) -> Vehicle {
    use crate::vehicle::sequence::{EngineCutoff, StageEvents};
    let centre = vec![engine(4, 100.0, 2500.0, 3000.0), engine(1, 100.0, 2500.0, 3000.0)];
    let mut v = vehicle(
        vec![
            stage("core", 1000.0, 20000.0, centre, false),
            stage("upper", 200.0, 1000.0, vec![engine(1, 10.0, 1000.0, 3300.0)], false),
        ],
        100.0,
    );
    let core = StageEvents { cutoffs: vec![EngineCutoff { engine: 1, at }], ..Default::default() };
    v.sequence.stages = vec![core, StageEvents::default()];
    v
}

#[test]
fn the_walk_burns_on_without_an_engine_group_cut_off_at_a_time() {
    use crate::vehicle::sequence::CutoffAt;
    let v = centre_engine_cut(CutoffAt::Time(20.0));
    let walk: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    assert_eq!(walk.len(), 3, "{walk:?}");
    // Five engines for 20 s (10,000 kg), then four for the other 10,000 kg.
    assert_relative_eq!(walk[0].duration_s, 20.0, max_relative = 1e-12);
    assert_relative_eq!(walk[0].mass_flow_kg_s, 500.0, max_relative = 1e-12);
    assert_relative_eq!(walk[1].duration_s, 25.0, max_relative = 1e-12);
    assert_relative_eq!(walk[1].mass_flow_kg_s, 400.0, max_relative = 1e-12);
    assert_relative_eq!(walk[1].thrust_vac_n, 400.0 * 3000.0, max_relative = 1e-12);
    assert_eq!(walk[1].separated, 0..1);
    // Equal exhaust velocities: the core's Δv is the uncut core's.
    let m0: f64 = 22_300.0;
    assert_relative_eq!(
        walk[0].dv_vac_m_s + walk[1].dv_vac_m_s,
        3000.0 * (m0 / (m0 - 20_000.0)).ln(),
        max_relative = 1e-12
    );
    assert_relative_eq!(walk[2].duration_s, 100.0, max_relative = 1e-12);
    // Burn time for a Δv counts the slower second stretch.
    let dv_core = walk[0].dv_vac_m_s + walk[1].dv_vac_m_s;
    assert_relative_eq!(burn_time_for_dv(&v, &pad_state(&v), dv_core).unwrap(), 45.0, max_relative = 1e-9);
}

#[test]
fn the_walk_cuts_an_engine_group_where_the_acceleration_reaches_its_value() {
    use crate::vehicle::sequence::CutoffAt;
    // F/m = 1.5e6 N / m reaches 100 m/s² at m = 15,000 kg: 14.6 s in.
    let v = centre_engine_cut(CutoffAt::AccelerationG(100.0 / crate::body::G0));
    let walk: Vec<Burn> = burns(&v, &pad_state(&v)).collect();
    assert_eq!(walk.len(), 3, "{walk:?}");
    assert_relative_eq!(walk[0].duration_s, 14.6, max_relative = 1e-12);
    assert_relative_eq!(walk[0].mass_end_kg, 15_000.0, max_relative = 1e-12);
    assert_relative_eq!(walk[1].duration_s, 12_700.0 / 400.0, max_relative = 1e-12);
}

#[test]
fn a_walk_from_mid_flight_knows_which_engine_groups_are_off() {
    use crate::vehicle::sequence::CutoffAt;
    let v = centre_engine_cut(CutoffAt::Time(20.0));
    let mut s = pad_state(&v);
    s[0].ignited = true;
    s[0].propellant_kg = 8000.0;
    // Told that the centre engine is off: four engines to the burnout.
    let off: Vec<Burn> = burns(&v, &s).since_liftoff(30.0).engines(|i, j| (i, j) == (0, 1), |_| Some(0.0)).collect();
    assert_relative_eq!(off[0].duration_s, 20.0, max_relative = 1e-12);
    assert_relative_eq!(off[0].mass_flow_kg_s, 400.0, max_relative = 1e-12);
    // At 10 s, ignited at 0: five engines to 20 s, then four.
    let on: Vec<Burn> = burns(&v, &s).since_liftoff(10.0).engines(|_, _| false, |_| Some(0.0)).collect();
    assert_relative_eq!(on[0].duration_s, 10.0, max_relative = 1e-12);
    assert_relative_eq!(on[1].duration_s, 3000.0 / 400.0, max_relative = 1e-12);
    // Not told when it ignited, the walk counts from its own start.
    let untold: Vec<Burn> = burns(&v, &s).since_liftoff(10.0).collect();
    assert_relative_eq!(untold[0].duration_s, 16.0, max_relative = 1e-12);
    // A vehicle without cut-offs walks as before.
    let plain = boosters_and_core();
    let a: Vec<Burn> = burns(&plain, &pad_state(&plain)).collect();
    let b: Vec<Burn> = burns(&plain, &pad_state(&plain)).engines(|_, _| true, |_| Some(5.0)).collect();
    assert_eq!(a, b);
}
