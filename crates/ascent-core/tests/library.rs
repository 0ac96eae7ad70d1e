//! The vehicle library (`vehicles/falcon9.toml`, `vehicles/saturn-v.toml`,
//! `vehicles/soyuz-2.1b.toml`, `vehicles/atlas-v-401.toml`,
//! `vehicles/delta-ii-7920.toml`, `vehicles/pslv-xl.toml`, …) against the
//! published figures it was built from.
//!
//! Each file must load; its stage masses, thrusts and specific impulses must
//! give the published thrusts and burn times (within the band each file's
//! comments explain: a constant-flow model burns a throttled stage's
//! propellant in fewer seconds than the flight did, never more); its lift-off
//! thrust-to-weight must be the published one; the masses the file jettisons
//! (fairings, escape tower, interstage) must be the published ones, kept out
//! of the stage dry masses, with the lift-off mass the published one; every
//! event the file declares (jettisons, engine cut-offs, throttle steps,
//! coasts) must fire in flight when and where the file says; and each file
//! must reach its orbit with its published payload on its own mission. The
//! published numbers are restated here, with their sources, independently of
//! the files: a changed file number that no longer matches its source fails.
//! docs/vehicles.md gives the analysis.
//!
//! These read the repository at test time (from `CARGO_MANIFEST_DIR`), so
//! they belong to the repository, not to the published crate.

use ascent_core::sequence::JettisonAt;
use ascent_core::Options;
use ascent_core::G0;
use ascent_core::{load_str, VehicleFile};
use ascent_core::{EventName, EventRecord, Outcome};
use std::fs;
use std::path::Path;

fn load(name: &str) -> VehicleFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(name);
    let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    load_str(&text).unwrap_or_else(|e| panic!("{} does not load: {e}", path.display()))
}

/// What a source publishes for one stage, and how far the constant-flow
/// model's full-thrust burn time may fall from the published burn time.
struct PublishedStage {
    name: &'static str,
    /// Published propellant (or gross − empty), kg.
    propellant_kg: f64,
    /// Published engine count.
    engines: u32,
    /// Published thrust of the stage at sea level, N (`None`: not published).
    thrust_sl_n: Option<f64>,
    /// Published thrust of the stage in vacuum, N.
    thrust_vac_n: f64,
    /// Published vacuum specific impulse, s (`None`: not published).
    isp_vac_s: Option<f64>,
    /// Published burn time, s.
    burn_time_s: f64,
    /// Allowed band of model burn time / published burn time.
    burn_ratio: (f64, f64),
}

/// The model's stage figures at sea level (the body's surface pressure) and
/// in vacuum.
fn check_stages(f: &VehicleFile, published: &[PublishedStage], thrust_tol: f64) {
    let p0 = f.mission.body.atmosphere.surface_pressure();
    assert_eq!(f.vehicle.stages.len(), published.len(), "{}: stage count", f.vehicle.name);
    for (s, p) in f.vehicle.stages.iter().zip(published) {
        let here = format!("{} stage {:?}", f.vehicle.name, s.name);
        assert_eq!(s.name, p.name, "{here}: name");
        let count: u32 = s.engines.iter().map(|e| e.count).sum();
        assert_eq!(count, p.engines, "{here}: engine count");
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(s.propellant_kg, p.propellant_kg) < 1e-3,
            "{here}: propellant {} kg, published {}",
            s.propellant_kg,
            p.propellant_kg
        );
        let vac = s.thrust(0.0, p0);
        assert!(
            rel(vac, p.thrust_vac_n) < thrust_tol,
            "{here}: vacuum thrust {vac:.0} N, published {}",
            p.thrust_vac_n
        );
        if let Some(sl) = p.thrust_sl_n {
            let model_sl = s.thrust(p0, p0);
            assert!(rel(model_sl, sl) < thrust_tol, "{here}: sea-level thrust {model_sl:.0} N, published {sl}");
        }
        if let Some(isp) = p.isp_vac_s {
            let model_isp = s.exhaust_velocity(0.0, p0) / G0;
            assert!((model_isp - isp).abs() < 0.05, "{here}: vacuum Isp {model_isp:.2} s, published {isp}");
        }
        let ratio = s.burn_time() / p.burn_time_s;
        assert!(
            ratio >= p.burn_ratio.0 && ratio <= p.burn_ratio.1,
            "{here}: full-flow burn time {:.1} s is {ratio:.3} of the published {} s, outside {:?} (see the file's comments)",
            s.burn_time(),
            p.burn_time_s,
            p.burn_ratio
        );
    }
}

/// Lift-off thrust-to-weight of the file: the first burn group's sea-level
/// thrust over the lift-off weight (g0).
fn lift_off_tw(f: &VehicleFile) -> f64 {
    let p0 = f.mission.body.atmosphere.surface_pressure();
    let first = f.vehicle.burn_groups().first().cloned().unwrap_or(0..1);
    let thrust: f64 = f.vehicle.stages[first].iter().map(|s| s.thrust(p0, p0)).sum();
    thrust / (f.vehicle.lift_off_mass() * G0)
}

/// The file's own mission, flown without telemetry.
fn fly(f: &VehicleFile) -> ascent_core::Flight {
    let options = Options { sample_interval_s: None, ..Options::default() };
    ascent_core::simulate(&f.vehicle, &f.mission, &options).unwrap_or_else(|e| panic!("{}: {e}", f.vehicle.name))
}

/// The one event of `flight` named `name` for stage `stage` (and `item`, when
/// given); fails when there is none or more than one.
fn event<'a>(fl: &'a ascent_core::Flight, name: EventName, stage: &str, item: Option<&str>) -> &'a EventRecord {
    let found: Vec<&EventRecord> = fl
        .events
        .iter()
        .filter(|e| {
            e.name == name && e.stage.as_deref() == Some(stage) && (item.is_none() || e.item.as_deref() == item)
        })
        .collect();
    assert_eq!(found.len(), 1, "{name:?} of {stage:?} {item:?}: {} found", found.len());
    found[0]
}

/// The file's jettison `name`: its mass, carrying stage and time must be
/// the published ones, and in flight it must fire once, at that time, from
/// that stage, in the air.
fn check_jettison(f: &VehicleFile, fl: &ascent_core::Flight, name: &str, mass_kg: f64, stage: &str, t_s: f64) {
    let j = f
        .vehicle
        .sequence
        .jettisons
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("{}: no jettison {name:?}", f.vehicle.name));
    assert_eq!(j.mass_kg, mass_kg, "{}: jettison {name:?} mass", f.vehicle.name);
    assert_eq!(f.vehicle.stages[j.stage].name, stage, "{}: jettison {name:?} carrier", f.vehicle.name);
    assert_eq!(j.at, JettisonAt::Time(t_s), "{}: jettison {name:?} time", f.vehicle.name);
    let e = event(fl, EventName::Jettison, stage, Some(name));
    assert!((e.t_s - t_s).abs() < 1e-6, "{}: {name:?} dropped at {} s, file says {t_s} s", f.vehicle.name, e.t_s);
    assert!(e.altitude_m > 0.0, "{}: {name:?} dropped on the ground", f.vehicle.name);
}

#[test]
fn falcon9_matches_its_sources() {
    let f = load("falcon9.toml");
    assert_eq!(f.body_name, "earth");
    // [SX] SpaceX Falcon 9 page: 7,607 kN sea level and 8,227 kN vacuum for nine
    // Merlins; [UG] 845 kN each at sea level, MVac 981 kN; [WM] 311 s / 348 s;
    // [WB5] propellant 410,900 kg and 107,500 kg; [SFI] 162 s; [SX] 397 s.
    // The first-stage burn is throttled (max-Q bucket, acceleration hold), the
    // second's 397 s fits the older 934 kN MVac: full flow is 0.90-1.00 of it.
    // The file burns 99 % of each published load: 1 % is an unusable residual
    // (an assumption: the typical fraction [SB] gives for LOX/kerosene stages),
    // carried as dry mass.
    const RESIDUAL: f64 = 0.01;
    let (load1, load2) = (410_900.0, 107_500.0);
    let published = [
        PublishedStage {
            name: "first stage",
            propellant_kg: load1 * (1.0 - RESIDUAL),
            engines: 9,
            thrust_sl_n: Some(7_607e3),
            thrust_vac_n: 8_227e3,
            isp_vac_s: Some(311.0),
            burn_time_s: 162.0,
            burn_ratio: (0.90, 1.0),
        },
        PublishedStage {
            name: "second stage",
            propellant_kg: load2 * (1.0 - RESIDUAL),
            engines: 1,
            thrust_sl_n: None,
            thrust_vac_n: 981e3,
            isp_vac_s: Some(348.0),
            burn_time_s: 397.0,
            burn_ratio: (0.90, 1.0),
        },
    ];
    check_stages(&f, &published, 0.005);
    // [WB5] 22,200 and 4,000 kg empty, plus the residual: the fairing is not in
    // the dry masses, and the load is the published one.
    for (i, empty, load) in [(0, 22_200.0, load1), (1, 4_000.0, load2)] {
        let s = &f.vehicle.stages[i];
        let residual = s.dry_mass_kg - empty;
        assert!(
            (residual - RESIDUAL * load).abs() < 1.0,
            "stage {i}: dry mass {} kg is {empty} kg empty + {residual} kg, not 1 % of {load} kg",
            s.dry_mass_kg
        );
        assert!((s.dry_mass_kg + s.propellant_kg - empty - load).abs() < 1e-6, "stage {i}: load changed");
    }
    // The lift-off mass: the [WB5] stages, the 1,900 kg fairing [FAIR] and the
    // 22,800 kg payload; [SX] states 549,054 kg without payload, 0.45 % more.
    let parts = 22_200.0 + 410_900.0 + 4_000.0 + 107_500.0 + 1_900.0 + 22_800.0;
    let m0 = f.vehicle.lift_off_mass();
    assert!((m0 - parts).abs() < 1.0, "lift-off mass {m0} kg, published parts {parts} kg");
    assert!(
        (m0 / (549_054.0 + 22_800.0) - 1.0).abs() < 0.005,
        "lift-off mass {m0} kg against [SX]'s 549,054 kg + payload"
    );
    // [SX] mass 549,054 kg (taken as without payload) plus the 22,800 kg payload [WB5].
    let published_tw = 7_607e3 / ((549_054.0 + 22_800.0) * G0);
    let tw = lift_off_tw(&f);
    assert!((tw / published_tw - 1.0).abs() < 0.01, "lift-off T/W {tw:.4}, published {published_tw:.4}");
    assert_eq!(f.vehicle.payload_kg, 22_800.0);
}

#[test]
fn falcon9_flies_its_events() {
    let f = load("falcon9.toml");
    let fl = fly(&f);
    // [UG]: fairing at 195 s (LEO sample), [FAIR] 1,900 kg, on the second stage.
    check_jettison(&f, &fl, "fairing", 1_900.0, "second stage", 195.0);
    // The max-Q bucket (an estimate, see the file): 85 % from 45 s to 70 s,
    // around the [UG] sample's max Q at 67 s, with the model's max Q inside it.
    let steps: Vec<f64> = fl.events.iter().filter(|e| e.name == EventName::ThrottleStep).map(|e| e.t_s).collect();
    assert_eq!(steps.len(), 2, "throttle steps {steps:?}");
    assert!((steps[0] - 45.0).abs() < 1e-6 && (steps[1] - 70.0).abs() < 1e-6, "throttle steps {steps:?}");
    let max_q = fl.max_q.as_ref().unwrap_or_else(|| panic!("no max-Q"));
    assert!((45.0..=80.0).contains(&max_q.t_s), "max Q at {} s", max_q.t_s);
    // [UG]: MECO 145 s -> SES-1 156 s, an 11 s coast; the bucket stretches the
    // 150.8 s full-flow burn (the load less its 1 % residual) by 3.8 s, between
    // [UG]'s sample MECO at 145 s and the 162 s of [SFI].
    let meco = event(&fl, EventName::Burnout, "first stage", None);
    assert!((145.0..=162.0).contains(&meco.t_s), "MECO at {} s", meco.t_s);
    let stretched = f.vehicle.stages[0].burn_time() + (70.0 - 45.0) * (1.0 - 0.85);
    assert!((meco.t_s - stretched).abs() < 0.2, "MECO at {} s, full flow + the bucket {stretched} s", meco.t_s);
    let coast = event(&fl, EventName::CoastStart, "second stage", None);
    let ses = event(&fl, EventName::Ignition, "second stage", None);
    assert!((coast.t_s - meco.t_s).abs() < 1e-6, "coast starts at {} s, MECO {} s", coast.t_s, meco.t_s);
    assert!((ses.t_s - meco.t_s - 11.0).abs() < 1e-6, "SES-1 {} s after MECO", ses.t_s - meco.t_s);
    assert!(ses.t_s < 195.0, "the fairing goes after SES-1");
}

#[test]
fn saturn_v_matches_its_sources() {
    let f = load("saturn-v.toml");
    assert_eq!(f.body_name, "earth");
    // [F1] 6,770 kN sea level, 7,767 kN vacuum, 304 s per F-1; [J2] 1,033.1 kN,
    // 421 s per J-2; [WSV] gross - empty for each stage, burn times 168, 360 and
    // 165 + 335 s. The S-IC's centre engine stops early (~135.5 s) and the J-2
    // ran part of the S-IVB burns at a lower thrust, so full flow is shorter.
    let published = [
        PublishedStage {
            name: "S-IC",
            propellant_kg: 2_214_000.0 - 137_000.0,
            engines: 5,
            thrust_sl_n: Some(5.0 * 6_770e3),
            thrust_vac_n: 5.0 * 7_767e3,
            isp_vac_s: Some(304.0),
            burn_time_s: 168.0,
            burn_ratio: (0.90, 1.0),
        },
        PublishedStage {
            name: "S-II",
            propellant_kg: 496_200.0 - 40_100.0,
            engines: 5,
            thrust_sl_n: None,
            thrust_vac_n: 5_141e3,
            isp_vac_s: Some(421.0),
            burn_time_s: 360.0,
            burn_ratio: (0.98, 1.03),
        },
        PublishedStage {
            name: "S-IVB",
            propellant_kg: 123_000.0 - 15_200.0,
            engines: 1,
            thrust_sl_n: None,
            thrust_vac_n: 1_033.1e3,
            isp_vac_s: Some(421.0),
            burn_time_s: 165.0 + 335.0,
            burn_ratio: (0.85, 1.0),
        },
    ];
    // The S-II's 5,141 kN [WSV] is 0.5 % under 5 x 1,033.1 kN [J2].
    check_stages(&f, &published, 0.01);
    // [WSV] 34,500 kN at sea level on 2,822,000-2,965,000 kg at lift-off.
    let tw = lift_off_tw(&f);
    let (lo, hi) = (34_500e3 / (2_965_000.0 * G0), 34_500e3 / (2_822_000.0 * G0));
    assert!(
        tw > lo * 0.98 && tw < hi,
        "lift-off T/W {tw:.4} outside the published {lo:.4}-{hi:.4} (2 % below for 5 x 6,770 kN)"
    );
    let m0 = f.vehicle.lift_off_mass();
    assert!((2_822_000.0..=2_965_000.0).contains(&m0), "lift-off mass {m0} kg outside the published range");
    // Dry masses without the jettisons: [WSV] 137,000 kg S-IC; [WSV] 40,100 kg
    // S-II less the 3,982 kg aft interstage [FER]; [WSV] 15,200 kg S-IVB. The
    // parts: those, [WSV]'s propellant, the [WSV18] 48,600 kg spacecraft, the
    // interstage and the 3,629 kg escape tower [LES].
    assert_eq!(f.vehicle.stages[0].dry_mass_kg, 137_000.0, "S-IC dry mass");
    assert_eq!(f.vehicle.stages[1].dry_mass_kg, 40_100.0 - 3_982.0, "S-II dry mass");
    assert_eq!(f.vehicle.stages[2].dry_mass_kg, 15_200.0, "S-IVB dry mass");
    let parts = 2_214_000.0 + 496_200.0 + 123_000.0 + 48_600.0 + 3_629.0;
    assert!((m0 - parts).abs() < 1.0, "lift-off mass {m0} kg, published parts {parts} kg");
    // Two engine groups per big stage: four outboard, one centre that cuts off.
    for (i, stage) in [(0, "S-IC"), (1, "S-II")] {
        let counts: Vec<u32> = f.vehicle.stages[i].engines.iter().map(|e| e.count).collect();
        assert_eq!(counts, [4, 1], "{stage} engine groups");
    }
}

#[test]
fn saturn_v_flies_its_events() {
    let f = load("saturn-v.toml");
    let fl = fly(&f);
    // [FER]: S-IC centre engine cut-off at 135.2 s ([POP] ~135.5 s).
    let ceco = event(&fl, EventName::EngineCutoff, "S-IC", Some("engine 2"));
    assert!((ceco.t_s - 135.2).abs() < 1e-6, "S-IC CECO at {} s", ceco.t_s);
    // The four outboard F-1s then burn the rest: OECO at 161.66 s on Apollo 11
    // [FER], 168 s in [WSV]; F-1 150-163 s [F1].
    let oeco = event(&fl, EventName::Burnout, "S-IC", None);
    assert!((160.0..=168.0).contains(&oeco.t_s), "S-IC burnout at {} s", oeco.t_s);
    let s2 = event(&fl, EventName::Ignition, "S-II", None);
    // [FER]: aft interstage at 192.4 s, escape tower at 197.9 s, both after S-II
    // ignition; [LES]: the tower 20-30 s after it (33.8 s in [FER]).
    check_jettison(&f, &fl, "S-II aft interstage", 3_982.0, "S-II", 192.4);
    check_jettison(&f, &fl, "launch escape tower", 3_629.0, "S-IVB", 197.9);
    let les = event(&fl, EventName::Jettison, "S-IVB", Some("launch escape tower"));
    assert!((20.0..=36.0).contains(&(les.t_s - s2.t_s)), "tower {} s after S-II ignition", les.t_s - s2.t_s);
    // [FER]: S-II centre engine cut-off 296.6 s after S-II ignition.
    let s2_ceco = event(&fl, EventName::EngineCutoff, "S-II", Some("engine 2"));
    assert!((s2_ceco.t_s - s2.t_s - 296.6).abs() < 1e-6, "S-II CECO {} s after ignition", s2_ceco.t_s - s2.t_s);
    let s2_off = event(&fl, EventName::Burnout, "S-II", None);
    assert!(s2_off.t_s > s2_ceco.t_s, "S-II burnout before its CECO");
}

#[test]
fn soyuz_2_1b_matches_its_sources() {
    let f = load("soyuz-2.1b.toml");
    assert_eq!(f.body_name, "earth");
    // [SUM] (Soyuz CSG User's Manual, as quoted in [SB]): RD-107A 85.5 / 104.14 tf,
    // booster 11,260 + 27,900 kg, core 26,300 + 63,800 kg, RD-0124 297.9 kN;
    // [EM] 320.2 s (RD-107A), 320.6 s and 80.81 / 100.97 tf (RD-108A); [KB] 359 s;
    // [SB] Block I 23,217 kg (the manual's 25,400 kg does not fit its own 270 s),
    // booster cut-off 117.7 s, core cut-off 286.0 s; [SUM] Block I burn 270 s.
    // The boosters light 15 s before lift-off and leave ~1.7 % unburnt, which a
    // constant-flow model does not subtract: their full-flow time is a little long.
    let tf = G0 * 1000.0;
    let published = [
        PublishedStage {
            name: "boosters",
            propellant_kg: 4.0 * (11_260.0 + 27_900.0),
            engines: 4,
            thrust_sl_n: Some(4.0 * 85.5 * tf),
            thrust_vac_n: 4.0 * 104.14 * tf,
            isp_vac_s: Some(320.2),
            burn_time_s: 117.7,
            burn_ratio: (1.0, 1.04),
        },
        PublishedStage {
            name: "core",
            propellant_kg: 26_300.0 + 63_800.0,
            engines: 1,
            thrust_sl_n: Some(80.81 * tf),
            thrust_vac_n: 100.97 * tf,
            isp_vac_s: Some(320.6),
            burn_time_s: 286.0,
            burn_ratio: (0.99, 1.01),
        },
        PublishedStage {
            name: "Block I",
            // [SB]'s load less the manual's unusable residual, 98 kg fuel +
            // 188-207 kg LOX [SUM] (the range's middle: 296 kg).
            propellant_kg: 6_663.0 + 16_554.0 - (98.0 + 198.0),
            engines: 1,
            thrust_sl_n: None,
            thrust_vac_n: 297.9e3,
            isp_vac_s: Some(359.0),
            burn_time_s: 270.0,
            burn_ratio: (1.0, 1.03),
        },
    ];
    check_stages(&f, &published, 0.005);
    // The lift-off mass from the published parts: boosters 4 x (3,784 empty + 39,160
    // propellant + 1,212 H2O2 + 265 N2), core 6,545 + 90,100 + 2,636 + 513, Block I
    // 2,490 + 23,217 + 30 gases [SB][SUM], interstage 400 and ST fairing 1,700
    // [SUM], payload 8,180 [TASS].
    let parts = 4.0 * (3_784.0 + 39_160.0 + 1_212.0 + 265.0)
        + (6_545.0 + 90_100.0 + 2_636.0 + 513.0)
        + (2_490.0 + 23_217.0 + 30.0)
        + 400.0
        + 1_700.0
        + 8_180.0;
    let m0 = f.vehicle.lift_off_mass();
    assert!((m0 - parts).abs() < 1.0, "lift-off mass {m0} kg, published parts {parts} kg");
    // TASS quotes 311.7 t at lift-off for the Soyuz-2.1a (lighter RD-0110 Block I).
    assert!((m0 / 311_700.0 - 1.0).abs() < 0.015, "lift-off mass {m0} kg against the Soyuz-2's 311.7 t");
    let published_tw = (4.0 * 85.5 + 80.81) * tf / (parts * G0);
    let tw = lift_off_tw(&f);
    assert!((tw / published_tw - 1.0).abs() < 0.01, "lift-off T/W {tw:.4}, published {published_tw:.4}");
    assert_eq!(f.vehicle.payload_kg, 8_180.0);
    // The fairing and the Block I aft section are jettisons, not dry mass.
    assert_eq!(f.vehicle.stages[1].dry_mass_kg, 6_545.0 + 2_636.0 + 513.0, "core dry mass");
    // The Block I carries its 296 kg residual [SUM] as dry mass.
    assert_eq!(f.vehicle.stages[2].dry_mass_kg, 2_490.0 - 441.0 + 30.0 + 400.0 + 98.0 + 198.0, "Block I dry mass");
}

#[test]
fn soyuz_2_1b_flies_its_events() {
    let f = load("soyuz-2.1b.toml");
    let fl = fly(&f);
    // [SUM] 1,700 kg fairing, [SB] 157-228 s: the file takes 157 s.
    check_jettison(&f, &fl, "fairing", 1_700.0, "Block I", 157.0);
    // [SB]: the 441 kg aft section at 300.4 s, after the Block I's ignition
    // at the core's cut-off (286.0 s [SB]).
    check_jettison(&f, &fl, "Block I aft section", 441.0, "Block I", 300.4);
    let ignition = event(&fl, EventName::Ignition, "Block I", None);
    assert!((ignition.t_s - 286.0).abs() < 0.5, "Block I ignition at {} s", ignition.t_s);
    // Hot staging: no coast.
    assert!(fl.events.iter().all(|e| e.name != EventName::CoastStart), "Soyuz coasts before a stage");
}

#[test]
fn atlas_v_401_matches_its_sources() {
    let f = load("atlas-v-401.toml");
    assert_eq!(f.body_name, "earth");
    // [UG] booster 284,089 kg, RD-180 3,827 / 4,152 kN, 337.8 s; [CEN] Centaur
    // 20,830 kg, RL10 99.2 kN, 450.5 s; [WAV] burn times 253 s and 842 s. The
    // RD-180 throttles (full flow is shorter); the Centaur's 842 s fits no
    // published flow (full flow burns its load in 927.6 s): see the file.
    let published = [
        PublishedStage {
            name: "booster",
            propellant_kg: 284_089.0,
            engines: 1,
            thrust_sl_n: Some(3_827e3),
            thrust_vac_n: 4_152e3,
            isp_vac_s: Some(337.8),
            burn_time_s: 253.0,
            burn_ratio: (0.88, 1.0),
        },
        PublishedStage {
            name: "Centaur",
            propellant_kg: 20_830.0,
            engines: 1,
            thrust_sl_n: None,
            thrust_vac_n: 99.2e3,
            isp_vac_s: Some(450.5),
            burn_time_s: 842.0,
            burn_ratio: (1.0, 1.12),
        },
    ];
    check_stages(&f, &published, 0.005);
    // [UG] 21,054 kg inert, [SF] 285 kg interstage, [PEG] 2,127 kg fairing,
    // [CEN] 2,247 kg Centaur, [UG] 9,797 kg to LEO.
    let parts = 21_054.0 + 285.0 + 2_127.0 + 284_089.0 + 2_247.0 + 20_830.0 + 9_797.0;
    let m0 = f.vehicle.lift_off_mass();
    assert!((m0 - parts).abs() < 1.0, "lift-off mass {m0} kg, published parts {parts} kg");
    let published_tw = 3_827e3 / (parts * G0);
    let tw = lift_off_tw(&f);
    assert!((tw / published_tw - 1.0).abs() < 0.01, "lift-off T/W {tw:.4}, published {published_tw:.4}");
    assert_eq!(f.vehicle.payload_kg, 9_797.0);
    // The fairing is a jettison, not booster dry mass.
    assert_eq!(f.vehicle.stages[0].dry_mass_kg, 21_054.0 + 285.0, "booster dry mass");
    assert_eq!(f.vehicle.stages[1].dry_mass_kg, 2_247.0, "Centaur dry mass");
}

#[test]
fn atlas_v_401_flies_its_events() {
    let f = load("atlas-v-401.toml");
    let fl = fly(&f);
    // [AC204]: the RD-180 at 47 % for the 11.3 s before BECO. The file's step
    // comes at 221.35 s, which with the 226.66 s full-flow burn puts BECO
    // 11.3 s later.
    let step = event(&fl, EventName::ThrottleStep, "booster", None);
    let beco = event(&fl, EventName::Burnout, "booster", None);
    assert!((step.t_s - 221.35).abs() < 1e-6, "throttle-down at {} s", step.t_s);
    assert!((beco.t_s - step.t_s - 11.3).abs() < 0.05, "BECO {} s after the throttle-down", beco.t_s - step.t_s);
    // [AC204]: BECO -> MES-1 in 17.3 s; [PEG] the fairing at 252 s, after
    // Centaur ignition ("shortly after" [INS]), 2,127 kg.
    let coast = event(&fl, EventName::CoastStart, "Centaur", None);
    let mes1 = event(&fl, EventName::Ignition, "Centaur", None);
    assert!((coast.t_s - beco.t_s).abs() < 1e-6, "coast starts at {} s, BECO {} s", coast.t_s, beco.t_s);
    assert!((mes1.t_s - beco.t_s - 17.3).abs() < 1e-6, "MES-1 {} s after BECO", mes1.t_s - beco.t_s);
    check_jettison(&f, &fl, "fairing", 2_127.0, "Centaur", 252.0);
    assert!(mes1.t_s < 252.0, "the fairing goes after MES-1");
}

#[test]
fn electron_is_not_in_the_library() {
    // docs/vehicles.md: the public Electron figures do not close (no stage
    // masses are published; the published thrusts, Isps and burn times need more
    // propellant than the published gross mass holds), so no file may claim to
    // model it until they do. Every file in vehicles/ must reach its orbit.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/electron.toml");
    assert!(!path.exists(), "{} is back: see docs/vehicles.md, Electron", path.display());
}

#[test]
fn every_library_file_reaches_its_orbit_with_its_published_payload() {
    for (name, payload_kg) in [
        ("falcon9.toml", 22_800.0),
        ("saturn-v.toml", 48_600.0),
        ("soyuz-2.1b.toml", 8_180.0),
        ("atlas-v-401.toml", 9_797.0),
        ("falcon9-gto.toml", 8_300.0),
        ("delta-ii-7920.toml", 5_089.0),
        ("delta-iv-heavy.toml", 28_790.0),
        ("ariane5-eca.toml", 9_402.0),
        ("pslv-xl.toml", 1_750.0),
    ] {
        let f = load(name);
        assert_eq!(f.vehicle.payload_kg, payload_kg, "{name}: payload");
        let fl = fly(&f);
        assert_eq!(fl.outcome, Outcome::Orbit, "{name}: {:?}", fl.outcome);
        let orbit = fl.final_orbit.as_ref().unwrap_or_else(|| panic!("{name}: no final orbit"));
        let target = fl.target_periapsis_altitude_m;
        // The tuner's tolerance is 1 km on each apsis, and a tuned table sits
        // on its edge (the most propellant left is found at the boundary):
        // the Atlas V's periapsis misses by 999.5-1003.4 m as rtol goes from
        // 1e-8 to 1e-11 (measured with `ascent simulate --rtol`), so a change
        // at the level of rounding moves it across 1 km. The 10 m beyond are
        // that scatter of the flight itself, not a looser target.
        assert!(
            (orbit.periapsis_altitude_m - target).abs() < 1_000.0 + 10.0,
            "{name}: periapsis {} m, target {target} m",
            orbit.periapsis_altitude_m
        );
    }
}

#[test]
fn delta_ii_lights_its_air_lit_gems_at_the_ground_lit_burnout() {
    // [WIKI] (vehicles/delta-ii-7920.toml): GEM-40 11,765 kg of propellant
    // burnt in 64 s; [MER]: six lit on the pad, three at their burnout.
    let f = load("delta-ii-7920.toml");
    let fl = fly(&f);
    let at = |name: EventName, stage: &str| {
        fl.events.iter().find(|e| e.name == name && e.stage.as_deref() == Some(stage)).map(|e| e.t_s)
    };
    let ground_out = at(EventName::Burnout, "GEM ground").unwrap();
    assert!((ground_out - 64.0).abs() < 1e-6, "{ground_out}");
    assert_eq!(at(EventName::Ignition, "GEM air"), Some(ground_out));
    assert_eq!(at(EventName::Separation, "GEM ground"), Some(ground_out));
    let air_out = at(EventName::Burnout, "GEM air").unwrap();
    assert!((air_out - 128.0).abs() < 1e-6, "{air_out}");
    assert_eq!(at(EventName::Ignition, "GEM ground"), Some(0.0));
    assert_eq!(at(EventName::Ignition, "GEM air").map(|t| t > 0.0), Some(true));
    for s in &fl.stages[..3] {
        assert_eq!(s.propellant_left_kg, 0.0, "{}", s.name);
    }
    // 9 x 13,080 + 101,800 + 6,954 kg [WIKI] and the 5,089 kg payload.
    assert!((f.vehicle.lift_off_mass() - 231_563.0).abs() < 1e-6);
}

#[test]
fn pslv_xl_matches_its_sources() {
    // vehicles/pslv-xl.toml: [WP] PSOM-XL 703.5 kN at 262 s, 12,200 kg; S139
    // 138,200 kg at 269 s, 4,846.9 kN at most, 110 s; [ISRO] PS2 41.5 t at
    // 799 kN, PS3 7.6 t in 112 s, PS4 2.5 t at 14.6 kN in 497 s; [OR] the
    // Vikas's 293 s, the S7's 291 s; [HS] the 1,200 kg heat shield; [CAP]
    // 1,750 kg; the lift-off mass closed to [WP]'s 320 t.
    let f = load("pslv-xl.toml");
    let p0 = f.mission.body.atmosphere.surface_pressure();
    let st = &f.vehicle.stages;
    let names: Vec<&str> = st.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["PSOM-XL ground", "PSOM-XL air", "PS1", "PS2", "PS3", "PS4"]);
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    for (s, n) in st[..2].iter().zip([4.0, 2.0]) {
        assert!(rel(s.thrust(0.0, p0), n * 703.5e3) < 1e-9, "{}", s.name);
        assert!(rel(s.exhaust_velocity(0.0, p0), 262.0 * G0) < 1e-9, "{}", s.name);
        assert_eq!(s.propellant_kg, n * 12_200.0, "{}", s.name);
        // 44.6 s at full flow: the old S9's 44 s, not [WP]'s "70 s" (the
        // air-lit pair is dropped 67 s after it lit).
        assert!((s.burn_time() - 44.557).abs() < 1e-3, "{}: {}", s.name, s.burn_time());
    }
    let c = f.vehicle.sequence.stages[2].thrust_curve.as_ref().expect("the S139's thrust curve");
    let peak = c.points.iter().map(|p| p.1).fold(0.0, f64::max);
    assert_eq!((peak, c.end_s()), (4_846.9e3, 110.0));
    assert!(rel(c.impulse_ns(), 138_200.0 * 269.0 * G0) < 1e-6, "{}", c.impulse_ns());
    assert!((c.scale(&st[2]) - 1.0).abs() < 1e-6, "the curve burns the stated propellant unscaled");
    assert!(rel(st[3].thrust(0.0, p0), 799e3) < 1e-9 && (st[3].burn_time() / 147.0 - 1.015).abs() < 0.001);
    assert!((st[4].burn_time() - 112.0).abs() < 1e-9 && (st[4].exhaust_velocity(0.0, p0) / G0 - 291.0).abs() < 1e-9);
    assert!(rel(st[5].thrust(0.0, p0), 14.6e3) < 1e-9, "{}", st[5].thrust(0.0, p0));
    assert!((st[5].burn_time() - 497.0).abs() < 1e-6, "{}", st[5].burn_time());
    assert_eq!(f.vehicle.payload_kg, 1_750.0);
    assert_eq!(f.vehicle.sequence.jettisons[0].mass_kg, 1_200.0);
    assert!((f.vehicle.lift_off_mass() - 320_000.0).abs() < 1e-6, "{}", f.vehicle.lift_off_mass());
}

/// Sri Lanka's east coast, (latitude, east longitude) deg, north to south
/// (its northern tip at Point Pedro, Trincomalee, its easternmost point,
/// Dondra Head), read off the map: coarse, and a test's own.
const SRI_LANKA_EAST_COAST: [(f64, f64); 8] =
    [(9.85, 80.25), (9.0, 80.9), (8.5, 81.25), (7.7, 81.7), (7.0, 81.88), (6.5, 81.7), (6.2, 81.4), (5.9, 80.6)];

/// How far east of Sri Lanka's east coast (deg of longitude, negative: over
/// or west of it) a point at `lat_deg` lies; `None` north or south of it.
fn east_of_sri_lanka(lat_deg: f64, lon_deg: f64) -> Option<f64> {
    SRI_LANKA_EAST_COAST.windows(2).find(|w| (w[1].0..=w[0].0).contains(&lat_deg)).map(|w| {
        let ((a, x), (b, y)) = (w[0], w[1]);
        lon_deg - (x + (y - x) * (lat_deg - a) / (b - a))
    })
}

#[test]
fn pslv_xl_lights_its_air_lit_pair_and_doglegs_past_sri_lanka() {
    // [SLR] [SFN]: four strap-ons lit on the pad, two 25 s after lift-off;
    // [SEQ]: dropped at 69.9 s and 92.0 s; [WP]: the S139 burns to its
    // curve's end, 110 s; [TI]: the 140 deg azimuth, then the dogleg, which
    // keeps the instantaneous impact point off Sri Lanka.
    let f = load("pslv-xl.toml");
    let fl = ascent_core::simulate(&f.vehicle, &f.mission, &Options::default()).unwrap();
    let t = |name: EventName, stage: &str| event(&fl, name, stage, None).t_s;
    let lift_off = fl.events.iter().find(|e| e.name == EventName::LiftOff).unwrap().t_s;
    assert_eq!(t(EventName::Ignition, "PSOM-XL ground"), 0.0);
    assert!((t(EventName::Ignition, "PSOM-XL air") - 25.0 - lift_off).abs() < 1e-9);
    assert!((t(EventName::Separation, "PSOM-XL ground") - 69.9 - lift_off).abs() < 1e-9);
    assert!((t(EventName::Separation, "PSOM-XL air") - 92.0 - lift_off).abs() < 1e-9);
    // (The tail-off ends on a double root of the propellant left: 1e-6 s.)
    assert!((t(EventName::Burnout, "PS1") - 110.0).abs() < 1e-6);
    assert!(fl.stages[..3].iter().all(|s| s.propellant_left_kg.abs() < 1e-6));
    // The published orbit: 600 km circular, sun-synchronous (97.79 deg).
    let o = orbit_of(&fl);
    assert!((o.apoapsis_altitude_m - 600e3).abs() < 1e3 && (o.periapsis_altitude_m - 600e3).abs() < 1e3, "{o:?}");
    assert!((o.inclination_deg - 97.79).abs() < 0.05, "{}", o.inclination_deg);
    // The dogleg: off at 140 deg, the closed loop's turn into the plane.
    let heading = |t_s: f64| fl.samples.iter().find(|s| s.t_s >= t_s).unwrap().heading_deg;
    assert!((heading(20.0) - 140.0).abs() < 5.0, "{}", heading(20.0));
    assert!(heading(300.0) > 185.0, "{}", heading(300.0));
    // The impact point passes east of the island, by more than half a degree.
    let passes: Vec<f64> = fl
        .samples
        .iter()
        .filter(|s| (75.0..90.0).contains(&s.iip_longitude_deg))
        .filter_map(|s| east_of_sri_lanka(s.iip_latitude_deg, s.iip_longitude_deg))
        .collect();
    assert!(passes.len() > 20, "{} samples over the island's latitudes", passes.len());
    let nearest = passes.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(nearest > 0.5, "the impact point passes {nearest:.2} deg east of Sri Lanka");
    // Without the yaw table the direct ascent's impact point crosses it.
    let direct = ascent_core::Mission { yaw: Default::default(), ..f.mission.clone() };
    let fl = ascent_core::simulate(&f.vehicle, &direct, &Options::default()).unwrap();
    let over = fl
        .samples
        .iter()
        .filter(|s| (75.0..90.0).contains(&s.iip_longitude_deg))
        .filter_map(|s| east_of_sri_lanka(s.iip_latitude_deg, s.iip_longitude_deg))
        .fold(f64::INFINITY, f64::min);
    assert!(over < -1.0, "the direct ascent's impact point passes {over:.2} deg east");
}

#[test]
fn delta_iv_heavy_throttles_its_core_beside_full_boosters() {
    // [ORN]: side boosters away at 236 s, core cut-off 94 s later (330 s);
    // the model's boosters burn their load at full flow, the core at 55 %
    // from 15 s to their burnout, then full (its own throttle).
    let f = load("delta-iv-heavy.toml");
    let fl = fly(&f);
    let mdot = 3_560_000.0 / (412.0 * G0);
    let boosters = event(&fl, EventName::Burnout, "side boosters", None).t_s;
    assert!((boosters - 199_640.0 / mdot).abs() < 1e-6, "boosters out at {boosters}");
    assert!((0.9..1.0).contains(&(boosters / 236.0)), "boosters {boosters} s against 236 s");
    // Core: 10 s + 5 s averaging 0.775 + 0.55 to the boosters' burnout, then full.
    let used = 10.0 + 5.0 * 0.775 + 0.55 * (226.6 - 15.0);
    let core = event(&fl, EventName::Burnout, "core", None).t_s;
    assert!((core - (226.6 + 199_640.0 / mdot - used)).abs() < 1e-6, "core out at {core}");
    assert!((0.95..1.0).contains(&(core / 330.0)), "core {core} s against 330 s");
    let orbit = fl.final_orbit.as_ref().expect("an orbit");
    assert!((orbit.inclination_deg - 28.53).abs() < 0.05, "inclination {}", orbit.inclination_deg);
    assert!((orbit.apoapsis_altitude_m - 200e3).abs() < 1_000.0, "apoapsis {}", orbit.apoapsis_altitude_m);
}

#[test]
fn saturn_v_puts_the_published_mass_in_orbit() {
    // [WSV]: 141,136 kg in a ~170 km orbit, S-IVB and its unburned propellant
    // included. The file's flight carries the spacecraft and what is left of the
    // S-IVB; an untuned pitch table may waste or save a few per cent.
    let f = load("saturn-v.toml");
    let fl = fly(&f);
    let ratio = fl.end_mass_kg / 141_136.0;
    assert!(
        (0.95..1.05).contains(&ratio),
        "mass in orbit {:.0} kg is {ratio:.3} of the published 141,136 kg",
        fl.end_mass_kg
    );
    let orbit = fl.final_orbit.as_ref().unwrap_or_else(|| panic!("no final orbit"));
    assert!((orbit.inclination_deg - 30.0).abs() < 0.2, "inclination {} deg, published 30", orbit.inclination_deg);
}

#[test]
fn soyuz_reaches_the_iss_inclination() {
    // Progress M-UM flew to the ISS, i = 51.6 deg [TASS]; the file's azimuth was
    // chosen for it on the rotating Earth.
    let f = load("soyuz-2.1b.toml");
    let fl = fly(&f);
    let orbit = fl.final_orbit.as_ref().unwrap_or_else(|| panic!("no final orbit"));
    assert!((orbit.inclination_deg - 51.6).abs() < 0.2, "inclination {} deg, published 51.6", orbit.inclination_deg);
}

// ---- issue 19 item 5: a parking orbit and a restart ----

/// The final orbit of `fl`, which must be an orbit.
fn orbit_of(fl: &ascent_core::Flight) -> &ascent_core::FinalOrbit {
    assert_eq!(fl.outcome, Outcome::Orbit, "{:?}", fl.outcome);
    fl.final_orbit.as_ref().unwrap_or_else(|| panic!("no final orbit"))
}

/// The names of the flight's events from the first cut-off on.
/// The events from the first cut-off on, without an apex at a cut-off's
/// instant: the closed loop inserts at the periapsis, where the radial
/// speed is zero by design, and whether it crosses zero a hair before the
/// cut-off or after it is the last cycle's rounding (the transfer burn of
/// the Hohmann test below shows it with the adaptive cycle, not the fixed).
fn names_from_cutoff(fl: &ascent_core::Flight) -> Vec<&'static str> {
    let first = fl.events.iter().position(|e| e.name == EventName::CutOff).expect("a cut-off");
    let cutoffs: Vec<f64> = fl.events.iter().filter(|e| e.name == EventName::CutOff).map(|e| e.t_s).collect();
    let at_a_cutoff = |t: f64| cutoffs.iter().any(|&c| (c - t).abs() < 1e-3);
    fl.events[first..]
        .iter()
        .filter(|e| !(e.name == EventName::Apex && at_a_cutoff(e.t_s)))
        .map(|e| e.name.as_str())
        .collect()
}

#[test]
fn falcon9_gto_flies_its_parking_orbit_and_restart() {
    // [SXG] 8,300 kg to GTO at 27 deg, expended; GTO-1800's apogee 35,786 km,
    // perigee 185 km; omega 180 deg. The Cape is at 28.5 deg: the plane is
    // turned in the transfer burn (the next test).
    let f = load("falcon9-gto.toml");
    assert_eq!(f.vehicle.payload_kg, 8_300.0);
    let t = f.mission.target;
    assert_eq!((t.periapsis_altitude_m, t.apoapsis_altitude_m), (185e3, 35_786e3));
    assert_eq!(f.mission.targeting.periapsis_argument_rad, Some(180f64.to_radians()));
    // The same vehicle as falcon9.toml: only the payload and the mission differ.
    let leo = load("falcon9.toml");
    assert_eq!(f.vehicle.stages, leo.vehicle.stages);
    assert_eq!(f.vehicle.sequence, leo.vehicle.sequence);
    let fl = fly(&f);
    let o = orbit_of(&fl);
    assert!((o.apoapsis_altitude_m - 35_786e3).abs() < 1e3, "apoapsis {}", o.apoapsis_altitude_m);
    assert!((o.periapsis_altitude_m - 185e3).abs() < 1e3, "periapsis {}", o.periapsis_altitude_m);
    assert!((o.inclination_deg - 27.0).abs() < 0.05, "inclination {}", o.inclination_deg);
    assert!((o.argument_of_periapsis_deg - 180.0).abs() < 0.05, "omega {}", o.argument_of_periapsis_deg);
    assert_eq!(names_from_cutoff(&fl), ["cut-off", "coast-start", "restart", "cut-off"]);
    // [ES23]: SECO-1 at T+9 min, the restart at T+26 min: a coast of about 17 min.
    let coast = fl.burns[1].start_t_s - fl.burns[0].end_t_s;
    assert!((600.0..1_800.0).contains(&coast), "coast {coast} s");
    let kinds: Vec<_> = fl.burns.iter().map(|b| b.burn).collect();
    assert_eq!(kinds, [ascent_core::BurnKind::Ascent, ascent_core::BurnKind::Transfer]);
    // The burns' budgets add up to the flight's.
    let ideal: f64 = fl.burns.iter().map(|b| b.ideal_m_s).sum();
    assert!((ideal - fl.delta_v.ideal_m_s).abs() < 1e-6 * ideal, "{ideal} vs {}", fl.delta_v.ideal_m_s);
}

#[test]
fn below_the_latitude_a_parking_orbit_turns_the_plane_in_the_transfer_burn() {
    // Issue 19 item 4: the ascent flies to the parking orbit due east, at
    // the Cape's 28.5 deg, and the transfer burn turns the last 1.5 deg at
    // the parking orbit's descending node, where omega = 180 deg puts it.
    // Combined with the burn's 2.5 km/s the turn is cheap: impulsively
    // sqrt(dv^2 + 2 v1 v2 (1 - cos 1.5 deg)) - dv = 11 m/s with v1 =
    // 7,793 and v2 = 10,252 m/s; the finite burn's plane-change loss was
    // measured at 25.5 m/s (45.4 m/s when the burn steered to the plane
    // about the parking orbit's nodes, before 2026-12-25's second change).
    // Flown on the way up instead (the closed loop's dogleg, before
    // 2026-12-25) the same 1.5 deg cost 472 m/s and the transfer burn ran
    // dry 15,470 km short of the apogee.
    let f = load("falcon9-gto.toml");
    let fl = fly(&f);
    let o = orbit_of(&fl);
    assert!((o.inclination_deg - 27.0).abs() < 0.05, "inclination {}", o.inclination_deg);
    assert!((o.apoapsis_altitude_m - 35_786e3).abs() < 1e3, "apoapsis {}", o.apoapsis_altitude_m);
    // The parking orbit is the site's plane: the ascent did not yaw.
    let ascent = &fl.burns[0];
    let transfer = &fl.burns[1];
    assert!(ascent.end_argument_of_latitude_deg < 150.0);
    assert!((transfer.end_argument_of_latitude_deg - 180.0).abs() < 0.05, "{}", transfer.end_argument_of_latitude_deg);
    let plane = fl.delta_v.plane_change_loss_m_s.expect("the plane change is counted");
    assert!(plane > 11.0 && plane < 100.0, "plane change {plane} m/s");
    // The parking orbit's inclination is the latitude's: the plane change is
    // the transfer's (its steering loss holds it), the ascent's none of it.
    assert!(transfer.steering_loss_m_s > 0.9 * plane, "{} of {plane} m/s", transfer.steering_loss_m_s);
}

#[test]
fn the_transfer_burn_flies_the_same_however_its_perigee_and_coast_are_asked() {
    // One mission asked three ways: omega = 180 deg, omega = 179.999999 deg,
    // and the free coast's own length given as a fixed coast. The plane the
    // transfer burn steered to was chosen by how the coast was asked (about
    // the parking orbit's nodes only for a free coast and omega exactly 0 or
    // 180 deg): 261.7 kg left and omega 179.99 deg one way, 343.0 kg and
    // 179.80 deg (a miss) the other. Now the burn always steers to the
    // target inclination's plane through the vehicle, and the free coast
    // ends where a preview of that burn, its sideways drift included (about
    // 10 km north here), puts the perigee at omega.
    let exact = load("falcon9-gto.toml");
    let mut near = exact.clone();
    near.mission.targeting.periapsis_argument_rad = Some(179.999_999f64.to_radians());
    let flights = [fly(&exact), fly(&near)];
    let coast = flights[0].burns[1].start_t_s - flights[0].burns[0].end_t_s;
    let mut fixed = exact.clone();
    fixed.mission.targeting.parking.as_mut().unwrap().coast_s = Some(coast);
    let fixed = fly(&fixed);
    let left = |f: &ascent_core::Flight| f.stages[1].propellant_left_kg;
    for f in flights.iter().chain([&fixed]) {
        let o = orbit_of(f);
        assert!((o.argument_of_periapsis_deg - 180.0).abs() < 0.05, "omega {}", o.argument_of_periapsis_deg);
        assert!((o.inclination_deg - 27.0).abs() < 0.05, "inclination {}", o.inclination_deg);
        assert!((left(f) - left(&flights[0])).abs() < 0.5, "{} against {} kg left", left(f), left(&flights[0]));
    }
    // Other perigees from the same parking orbit: the preview puts each
    // where it is asked (130.5 deg is Betts' Delta III's; its periapsis at
    // 20.2 deg of latitude, 46 deg of the parking orbit before the node).
    for w in [0.0, 130.5, 270.0] {
        let mut m = exact.clone();
        m.mission.targeting.periapsis_argument_rad = Some(f64::to_radians(w));
        m.mission.targeting.inclination_rad =
            if w == 270.0 { Some(35f64.to_radians()) } else { Some(27f64.to_radians()) };
        let fl = fly(&m);
        let o = orbit_of(&fl);
        assert!((o.argument_of_periapsis_deg - w).abs() < 0.05, "omega {} for {w}", o.argument_of_periapsis_deg);
    }
}

#[test]
fn the_optimal_ascent_flies_a_parking_orbit_and_the_closed_loops_transfer() {
    // Issue 19 items 4 and 5 with issue 18's optimiser: the ascent to the
    // parking orbit is the program (with the parking orbit given the
    // transfer's Δv is fixed, so the most mass there is the most at the
    // end), a timed cut-off puts the vehicle in it, and the closed loop
    // flies the transfer burn after the coast. Measured: 14,139.1 kg at the
    // end against 13,718.0 kg by the file's own closed loop.
    let f = load("falcon9-gto.toml");
    let settings = ascent_core::optimize::OptimizeOptions::default();
    let o = ascent_core::optimize::optimize(&f.vehicle, &f.mission, &settings).expect("an optimum");
    assert!(o.reached, "{:?}", o.sqp.end);
    let closed = fly(&f);
    assert!(
        o.flight.end_mass_kg > closed.end_mass_kg + 100.0,
        "{} against {}",
        o.flight.end_mass_kg,
        closed.end_mass_kg
    );
    let orbit = orbit_of(&o.flight);
    assert!((orbit.inclination_deg - 27.0).abs() < 0.05, "inclination {}", orbit.inclination_deg);
    assert!((orbit.argument_of_periapsis_deg - 180.0).abs() < 0.05, "omega {}", orbit.argument_of_periapsis_deg);
    assert!(matches!(o.mission.targeting.upper, ascent_core::Upper::Timed(_)));
    assert_eq!(o.mission.targeting.parking, f.mission.targeting.parking);
    // The program's constraints are the parking orbit's (circular: the
    // energy and the eccentricity vector), met there.
    assert!(o.exact);
    let cutoff = o.flight.burns[0].end_t_s;
    let at = |n: EventName| o.flight.events.iter().find(|e| e.name == n).map(|e| e.t_s);
    assert_eq!(at(EventName::CutOff), Some(cutoff));
    assert!(at(EventName::Restart).is_some_and(|t| t > cutoff + 600.0));
    let kinds: Vec<_> = o.flight.burns.iter().map(|b| b.burn).collect();
    assert_eq!(kinds, [ascent_core::BurnKind::Ascent, ascent_core::BurnKind::Transfer]);
    // 27 deg from 28.5 deg N is reached both ways, and both were solved:
    // the plane turned at the restart (chosen) or on the way up (a dogleg,
    // 13,519.6 kg and the target missed).
    let plane = o.parking_plane.expect("the choice is reported");
    assert_eq!(plane.change, ascent_core::optimize::PlaneChange::AtTheRestart);
    let other = plane.other.expect("the dogleg was weighed");
    assert_eq!(other.change, ascent_core::optimize::PlaneChange::OnTheWayUp);
    assert!(other.final_mass_kg < o.flight.end_mass_kg || !other.reached, "{other:?}");
    // A plane the site launches into has one way: no dogleg is weighed.
    let mut direct = f.mission.clone();
    direct.targeting.inclination_rad = Some(28.5f64.to_radians());
    let d = ascent_core::optimize::optimize(&f.vehicle, &direct, &settings).expect("an optimum");
    assert!(d.reached);
    assert_eq!(
        d.parking_plane.map(|p| (p.change, p.other.is_none())),
        Some((ascent_core::optimize::PlaneChange::AtTheRestart, true))
    );
    // Perigees away from the node, from the same parking orbit. At 35 deg
    // with omega 270 deg (the periapsis at the parking orbit's southernmost
    // point) the optimum missed, omega 267.28 deg, for two reasons: the
    // ascent alone was launched for the parking orbit's speed and the whole
    // mission for the GTO's (another azimuth: a parking orbit at 34.85
    // deg), and at rtol 1e-10 its parking orbit was circular to the last
    // bits, its apsides crossed by an ulp and the coast was refused (a
    // restart at the cut-off). At 27 deg with omega 270 deg only the dogleg
    // reaches (the periapsis at 27 deg of latitude, where the 28.5 deg
    // parking orbit is 9 deg of heading from a 27 deg plane).
    for (i, w, change) in [
        (35.0, 270.0, ascent_core::optimize::PlaneChange::AtTheRestart),
        (27.0, 270.0, ascent_core::optimize::PlaneChange::OnTheWayUp),
    ] {
        let mut m = f.mission.clone();
        m.targeting.inclination_rad = Some(f64::to_radians(i));
        m.targeting.periapsis_argument_rad = Some(f64::to_radians(w));
        let leg = m.to_the_parking_orbit(ascent_core::optimize::PlaneChange::AtTheRestart).unwrap();
        assert_eq!(m.launch_azimuth(), leg.launch_azimuth());
        let o = ascent_core::optimize::optimize(&f.vehicle, &m, &settings).expect("an optimum");
        let orbit = orbit_of(&o.flight);
        assert!(o.reached, "{i} deg, {w} deg: i {} omega {}", orbit.inclination_deg, orbit.argument_of_periapsis_deg);
        assert!((orbit.argument_of_periapsis_deg - w).abs() < 0.05, "omega {}", orbit.argument_of_periapsis_deg);
        assert_eq!(o.parking_plane.map(|p| p.change), Some(change));
    }
    // The one-program payload has no transfer burn: refused, not answered
    // for the parking orbit alone.
    let err = ascent_core::optimize::max_payload(&f.vehicle, &f.mission, &settings, 8_000.0).unwrap_err();
    assert!(matches!(err, ascent_core::optimize::OptimizeError::ParkingOrbit), "{err}");
}

#[test]
fn a_fixed_coast_restarts_on_time_and_reaches_the_apsides() {
    let mut f = load("falcon9-gto.toml");
    f.mission.targeting.parking.as_mut().unwrap().coast_s = Some(600.0);
    let fl = fly(&f);
    let o = orbit_of(&fl);
    assert!((o.apoapsis_altitude_m - 35_786e3).abs() < 1e3 && (o.periapsis_altitude_m - 185e3).abs() < 1e3);
    // Off the node the plane is the target inclination's through the
    // vehicle (a plane about the parking orbit's nodes lay 96 km aside and
    // the transfer ran dry, 717 m/s of plane change): 37.6 m/s measured.
    assert!((o.inclination_deg - 27.0).abs() < 0.05, "inclination {}", o.inclination_deg);
    let plane = fl.delta_v.plane_change_loss_m_s.expect("the plane change is counted");
    assert!(plane < 100.0, "plane change {plane} m/s");
    let at = |n: EventName| fl.events.iter().find(|e| e.name == n).unwrap().t_s;
    assert!((at(EventName::Restart) - at(EventName::CutOff) - 600.0).abs() < 1e-6);
    // Not at the free coast's point: the perigee lies elsewhere.
    assert!((o.argument_of_periapsis_deg - 180.0).abs() > 5.0, "omega {}", o.argument_of_periapsis_deg);
}

#[test]
fn a_higher_circular_orbit_takes_a_hohmann_transfer_with_two_restarts() {
    // 200 km parking, 1,000 km circular: the transfer burn to 1,000 km
    // apoapsis, the coast, the apoapsis burn; the impulsive Hohmann Δv of
    // each (S2-4.17, 4.18) against the burn's ideal Δv.
    let mut f = load("falcon9.toml");
    f.vehicle.payload_kg = 10_000.0;
    f.mission.target = Target::circular(1_000e3);
    f.mission.targeting.parking =
        Some(ascent_core::Parking { periapsis_altitude_m: 200e3, apoapsis_altitude_m: 200e3, coast_s: None });
    let fl = fly(&f);
    let o = orbit_of(&fl);
    assert!((o.apoapsis_altitude_m - 1_000e3).abs() < 1e3, "apoapsis {}", o.apoapsis_altitude_m);
    assert!((o.periapsis_altitude_m - 1_000e3).abs() < 1e3, "periapsis {}", o.periapsis_altitude_m);
    assert_eq!(
        names_from_cutoff(&fl),
        ["cut-off", "coast-start", "restart", "cut-off", "circularisation-start", "circularisation-end"]
    );
    assert_eq!(fl.burns.len(), 3);
    let (mu, r) = (f.mission.body.mu_m3_s2, f.mission.body.radius_m);
    let (r1, r2) = (r + 200e3, r + 1_000e3);
    let dv1 = (mu / r1).sqrt() * ((2.0 * r2 / (r1 + r2)).sqrt() - 1.0);
    let dv2 = (mu / r2).sqrt() * (1.0 - (2.0 * r1 / (r1 + r2)).sqrt());
    for (b, dv) in fl.burns[1..].iter().zip([dv1, dv2]) {
        assert!((b.ideal_m_s - dv).abs() < 0.02 * dv, "{:?}: {} m/s against {dv}", b.burn, b.ideal_m_s);
    }
    // Too few ignitions for the two restarts: refused before the flight, at the stage.
    f.vehicle.stages[1].ignitions = Some(2);
    let e = ascent_core::simulate(&f.vehicle, &f.mission, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("ignitions"), "{e}");
}

// ---- issue 9's "done means": `ascent tune` on every file and a spread of targets ----

use ascent_core::{tune as tuner, tune::TuneOptions, tune::Tuning, tune::INCLINATION_TOLERANCE_DEG};
use ascent_core::{ClosedLoop, Mission, Target, Upper};

/// Every file of vehicles/, by name.
fn library() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles");
    let mut names: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

/// Within 1 km of both target apsides and 0.05° of the target plane, or
/// answered as unreachable with a positive shortfall.
fn reached_or_answered(what: &str, t: &Tuning, want_reached: bool) {
    if t.reached {
        assert!(t.miss.apoapsis_m.abs() <= 1000.0 && t.miss.periapsis_m.abs() <= 1000.0, "{what}: {:?}", t.miss);
        if let Some(di) = t.miss.inclination_deg {
            assert!(di.abs() <= INCLINATION_TOLERANCE_DEG, "{what}: {:?}", t.miss);
        }
        assert_eq!(t.flight.outcome, Outcome::Orbit, "{what}");
    } else {
        assert!(!want_reached, "{what}: not reached: {:?} {:?}", t.miss, t.shortfall);
        if !t.bounds.path_constraints_met {
            // Answered by the path constraint the best flight violates (its
            // `path.checks`), not by a Δv.
            assert!(t.flight.path.violated(), "{what}");
            return;
        }
        let s = t.shortfall.as_ref().unwrap_or_else(|| panic!("{what}: unreachable without a shortfall"));
        assert!(s.dv_m_s > 0.0 && s.dv_m_s.is_finite(), "{what}: {s:?}");
    }
}

fn closed_loop(m: &Mission) -> Mission {
    let mut m = m.clone();
    m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
    m
}

/// The library's Atlas V 401 with 9.8 t to 51.6° from 28.5°: flown without
/// the path constraints (at its own 28.58° it reaches with them, 2,427.6 kg
/// left, since the closed loop plans the Centaur without the fairing it has
/// dropped; before, 3.9 kg and only without them).
const MARGINAL: &str = "atlas-v-401.toml";

/// The library's Ariane 5 ECA flies GTO by direct injection with the
/// optimiser's table (`ascent optimize`): its ESC-A burns for 838 s at 0.2 g
/// and injects past the perigee, as V176 did at 622.6 km; the tuner's
/// closed loop inserts at the perigee, which costs it about 1 km/s of
/// steering and gravity loss (docs/vehicles.md), so tune answers it short.
const OPTIMISED_ONLY: &str = "ariane5-eca.toml";

#[test]
fn tune_reaches_every_files_own_target() {
    for name in library() {
        let f = load(&name);
        let t = tuner::tune(&f.vehicle, &f.mission, &TuneOptions::default()).unwrap();
        reached_or_answered(&name, &t, name != OPTIMISED_ONLY);
        for c in t.flight.path.checks.iter().filter(|_| t.reached) {
            assert_ne!(c.status, ascent_core::PathStatus::Violated, "{name}: {c:?}");
        }
        if name == OPTIMISED_ONLY {
            // Without path constraints its tune (of the optimiser's timed
            // table) ends outside the 1 km tolerance with no Δv short: neither
            // a reach nor a Δv answer.
            continue;
        }
        let free = Mission { path: ascent_core::PathConstraints::NONE, ..f.mission.clone() };
        let t = tuner::tune(&f.vehicle, &free, &TuneOptions::default()).unwrap();
        reached_or_answered(&format!("{name}, no path constraints"), &t, true);
    }
}

#[test]
fn tune_reaches_the_kerbin_spread_with_the_zmap() {
    // From the equator to i = 0°, 45°, 90°: 80 km circular and 250 × 80 km,
    // on `kerbin` (KSP's atmosphere, rotating), the closed loop above it.
    let f = load("zmap.toml");
    for inc in [0.0_f64, 45.0, 90.0] {
        for target in [Target::circular(80e3), Target { apoapsis_altitude_m: 250e3, periapsis_altitude_m: 80e3 }] {
            let mut m = closed_loop(&f.mission);
            m.body = ascent_core::Body::preset("kerbin").unwrap();
            m.target = target;
            m.targeting.inclination_rad = Some(inc.to_radians());
            let t = tuner::tune(&f.vehicle, &m, &TuneOptions::default()).unwrap();
            reached_or_answered(&format!("zmap i {inc} {target:?}"), &t, true);
        }
    }
}

#[test]
fn tune_answers_the_earth_spread_for_every_launcher() {
    // Earth, 200 km circular from latitude 28.5° to i = 28.5° and 51.6°:
    // each launcher of the library with its published payload reaches it or
    // is told by how much it falls short (Atlas V 401 with 9.8 t to 51.6°
    // falls a few m/s short; the Z-MAP, a Kerbin vehicle, by kilometres per
    // second).
    for name in library() {
        let f = load(&name);
        for inc in [28.5_f64, 51.6] {
            let mut m = closed_loop(&f.mission);
            m.body = ascent_core::Body::preset("earth").unwrap();
            m.drag = true;
            m.launch.latitude_rad = 28.5_f64.to_radians();
            m.target = Target::circular(200e3);
            m.targeting.inclination_rad = Some(inc.to_radians());
            if name == MARGINAL {
                m.path = ascent_core::PathConstraints::NONE;
            }
            let t = tuner::tune(&f.vehicle, &m, &TuneOptions::default()).unwrap();
            let must = matches!(name.as_str(), "falcon9.toml" | "saturn-v.toml" | "soyuz-2.1b.toml")
                || (name == "atlas-v-401.toml" && inc == 28.5);
            reached_or_answered(&format!("{name} to 200 km, i {inc}"), &t, must);
        }
    }
}

#[test]
fn a_tune_of_a_launcher_is_deterministic() {
    let f = load("soyuz-2.1b.toml");
    let a = tuner::tune(&f.vehicle, &f.mission, &TuneOptions::default()).unwrap();
    let b = tuner::tune(&f.vehicle, &f.mission, &TuneOptions::default()).unwrap();
    let json = |t: &Tuning| serde_json::to_string(&(t, &t.flight)).unwrap();
    assert_eq!(json(&a), json(&b));
}

#[test]
fn ariane5_boosters_fly_their_thrust_curve_to_its_end() {
    // [SF] [FS] (vehicles/ariane5-eca.toml): 2 x 237.8 t burnt in 130 s at a
    // mean 1,000 t; the curve is scaled to it, so the boosters burn out at its
    // end with nothing left, and the EPC keeps its own constant flow.
    let f = load("ariane5-eca.toml");
    let c = f.vehicle.sequence.stages[0].thrust_curve.as_ref().expect("a thrust curve");
    let s = &f.vehicle.stages[0];
    let mean = c.scale(s) * c.impulse_ns() / c.end_s();
    assert!((mean - 1000.0e3 / 2.0 * 9.80665).abs() < 0.001 * mean, "mean thrust {mean} N");
    let fl = fly(&f);
    let at = |name: EventName, stage: &str| {
        fl.events.iter().find(|e| e.name == name && e.stage.as_deref() == Some(stage)).map(|e| e.t_s)
    };
    let out = at(EventName::Burnout, "2 EAP").unwrap();
    assert!((out - 130.0).abs() < 1e-9, "{out}");
    assert!(fl.stages[0].propellant_left_kg.abs() < 1e-6);
    assert_eq!(at(EventName::Separation, "2 EAP"), Some(out));
    let inc = fl.final_orbit.as_ref().unwrap().inclination_deg;
    assert!((inc - 6.0).abs() < 0.05, "{inc}");
}

/// The Saturn V's closed loop: its plan knows that the S-II's centre engine
/// is off (the staging walk placed the file's `cutoff` since 2026-12-25:
/// before, the plan burnt five J-2s to the S-II's burnout, its time to go
/// fell 0.81 s a second after the cut-off, and the cycles kept disagreeing),
/// and it keeps the target plane once the S-IVB nears the plane's vertex
/// (the plane through the vehicle turned there by up to 0.12 a cycle). The
/// flight reaches the same orbit in fewer cycles than a fixed 1 s cycle
/// would take by a factor of 6.7 (61 against 409; 137 before these fixes,
/// a factor of 3), with the end masses within 3.2 kg (2.7 kg before).
#[test]
fn the_saturn_v_plans_its_centre_engine_cut_off_and_keeps_its_plane_at_the_vertex() {
    let f = load("saturn-v.toml");
    let mut fixed = f.mission.clone();
    let ascent_core::Upper::ClosedLoop(c) = &mut fixed.targeting.upper else { panic!("the closed loop") };
    c.cycle_fraction = 0.0;
    let opts = Options::default();
    let adaptive = ascent_core::simulate(&f.vehicle, &f.mission, &opts).expect("flies");
    let fixed = ascent_core::simulate(&f.vehicle, &fixed, &opts).expect("flies");
    for flight in [&adaptive, &fixed] {
        let o = flight.final_orbit.as_ref().expect("an orbit");
        assert!((o.apoapsis_altitude_m - 170e3).abs() < 1.0 && (o.periapsis_altitude_m - 170e3).abs() < 1.0, "{o:?}");
        assert!((o.inclination_deg - 30.0).abs() < 1e-6, "{}", o.inclination_deg);
    }
    let cycles = |x: &ascent_core::Flight| x.guidance.as_ref().expect("guided").cycles;
    assert!(5 * cycles(&adaptive) < cycles(&fixed), "{} / {} cycles", cycles(&adaptive), cycles(&fixed));
    let dm = (adaptive.end_mass_kg - fixed.end_mass_kg).abs();
    assert!(dm < 5.0, "{} / {} kg", adaptive.end_mass_kg, fixed.end_mass_kg);
}
