//! Each validation rule lives once, in `Vehicle::validate`, `Body::validate`
//! and `Mission::validate`: a vehicle or mission built by hand gets the same
//! error (same field, same words) as the equivalent vehicle file, which adds
//! only the line and column of the key the user wrote.

use ascent_core::Atmosphere;
use ascent_core::Body;
use ascent_core::{fmt_num, load_str, LoadError};
use ascent_core::{Aero, Engine, Place, Stage, Vehicle, VehicleError, MAX_STAGES};
use ascent_core::{Guidance, Mission, MissionError, TableAxis, MAX_PITCH_TABLE_POINTS};

const ENGINE: &str = "{ mass_flow_kg_s = 50.0, exhaust_velocity_sl_m_s = 2700.0, exhaust_velocity_vac_m_s = 3000.0 }";

fn file(aero: &str, stages: &[String], rest: &str) -> String {
    format!("[aero]\ndrag_coefficient = 0.3\n{aero}\n{}\n{rest}", stages.join("\n"))
}

fn stage_text(name: &str, body: &str) -> String {
    format!("[[stage]]\nname = \"{name}\"\n{body}")
}

fn good_stage_text() -> String {
    stage_text("core", &format!("dry_mass_kg = 1000.0\npropellant_kg = 9000.0\nengines = [{ENGINE}]"))
}

fn engine() -> Engine {
    Engine { count: 1, mass_flow_kg_s: 50.0, exhaust_velocity_sl_m_s: 2700.0, exhaust_velocity_vac_m_s: 3000.0 }
}

fn stage() -> Stage {
    Stage {
        name: "core".into(),
        dry_mass_kg: 1000.0,
        propellant_kg: 9000.0,
        engines: vec![engine()],
        burns_with_next: false,
        ignitions: None,
    }
}

fn vehicle(stages: Vec<Stage>, area: f64) -> Vehicle {
    Vehicle { name: "t".into(), stages, payload_kg: 0.0, aero: Aero::constant(0.3, area), sequence: Default::default() }
}

fn load_err(text: &str) -> LoadError {
    match load_str(text) {
        Ok(_) => panic!("the file loaded:\n{text}"),
        Err(e) => e,
    }
}

/// The file's error is the validator's, at a line and column.
fn same_vehicle_error(text: &str, v: &Vehicle) -> (LoadError, VehicleError) {
    let l = load_err(text);
    let e = v.validate().unwrap_err();
    assert_eq!(l.message, e.to_string(), "same message");
    assert_eq!(l.field, e.field(), "same field");
    (l, e)
}

#[test]
fn a_stage_value_out_of_range() {
    let text = file(
        "reference_area_m2 = 2.0",
        &[stage_text("core", &format!("dry_mass_kg = 1000.0\npropellant_kg = -5.0\nengines = [{ENGINE}]"))],
        "",
    );
    let v = vehicle(vec![Stage { propellant_kg: -5.0, ..stage() }], 2.0);
    let (l, e) = same_vehicle_error(&text, &v);
    assert_eq!(e.to_string(), "stage 1 \"core\": propellant_kg = -5: must be a positive finite number");
    assert_eq!(e.field().as_deref(), Some("stage[0].propellant_kg"));
    assert_eq!(e.stage(), Some(0));
    assert_eq!((l.line, l.column), (Some(7), Some(17)));
    assert_eq!(l.value.as_deref(), Some("-5.0"));
}

#[test]
fn an_engine_value_beyond_the_physical_range() {
    let big = "{ mass_flow_kg_s = 50.0, exhaust_velocity_sl_m_s = 2000.0, exhaust_velocity_vac_m_s = 9.6e229 }";
    let text = file(
        "reference_area_m2 = 2.0",
        &[
            good_stage_text(),
            stage_text("upper", &format!("dry_mass_kg = 100.0\npropellant_kg = 900.0\nengines = [{ENGINE}, {big}]")),
        ],
        "",
    );
    let bad = Engine { exhaust_velocity_sl_m_s: 2000.0, exhaust_velocity_vac_m_s: 9.6e229, ..engine() };
    let upper = Stage {
        name: "upper".into(),
        dry_mass_kg: 100.0,
        propellant_kg: 900.0,
        engines: vec![engine(), bad],
        ..stage()
    };
    let (l, e) = same_vehicle_error(&text, &vehicle(vec![stage(), upper], 2.0));
    assert_eq!(
        e.to_string(),
        "stage 2 \"upper\": engine 2: exhaust_velocity_vac_m_s = 9.6e229: beyond the physical range (at most 1000000)"
    );
    assert_eq!(e.field().as_deref(), Some("stage[1].engines[1].exhaust_velocity_vac_m_s"));
    assert_eq!(e.place(), Some(&Place::Engine { stage: 1, name: "upper".into(), engine: 1 }));
    assert_eq!(l.line, Some(13));
}

#[test]
fn a_thrust_too_large_names_the_mass_flow() {
    let huge = "{ mass_flow_kg_s = 1e300, exhaust_velocity_sl_m_s = 2700.0, exhaust_velocity_vac_m_s = 3000.0 }";
    let text = file(
        "reference_area_m2 = 2.0",
        &[stage_text("core", &format!("dry_mass_kg = 1000.0\npropellant_kg = 9000.0\nengines = [{huge}]"))],
        "",
    );
    let v = vehicle(vec![Stage { engines: vec![Engine { mass_flow_kg_s: 1e300, ..engine() }], ..stage() }], 2.0);
    let (_, e) = same_vehicle_error(&text, &v);
    assert!(e.to_string().contains("mass_flow_kg_s = 1e300: the group's vacuum thrust 3e303 N"), "{e}");
}

#[test]
fn aero_engine_count_and_staging_rules() {
    // Reference area.
    let text = file("reference_area_m2 = 2e6", &[good_stage_text()], "");
    let (_, e) = same_vehicle_error(&text, &vehicle(vec![stage()], 2e6));
    assert_eq!(e.field().as_deref(), Some("aero.reference_area_m2"));
    // Engine count.
    let zero = ENGINE.replace("{ ", "{ count = 0, ");
    let text = file(
        "reference_area_m2 = 2.0",
        &[stage_text("core", &format!("dry_mass_kg = 1000.0\npropellant_kg = 9000.0\nengines = [{zero}]"))],
        "",
    );
    let v = vehicle(vec![Stage { engines: vec![Engine { count: 0, ..engine() }], ..stage() }], 2.0);
    let (_, e) = same_vehicle_error(&text, &v);
    assert_eq!(e.to_string(), "stage 1 \"core\": engine 1: count = 0: must be a whole number from 1 to 10000");
    // The last stage cannot burn with a next one.
    let text = file(
        "reference_area_m2 = 2.0",
        &[stage_text(
            "core",
            &format!("burns_with_next = true\ndry_mass_kg = 1000.0\npropellant_kg = 9000.0\nengines = [{ENGINE}]"),
        )],
        "",
    );
    let (l, _) = same_vehicle_error(&text, &vehicle(vec![Stage { burns_with_next: true, ..stage() }], 2.0));
    assert_eq!((l.line, l.column), (Some(4), Some(1)));
    // No stage at all.
    let text = file("reference_area_m2 = 2.0", &[], "");
    same_vehicle_error(&text, &vehicle(vec![], 2.0));
}

#[test]
fn the_stage_count_is_bounded_at_load_time() {
    let n = MAX_STAGES + 1;
    let strap_on = stage_text(
        "booster",
        &format!("burns_with_next = true\ndry_mass_kg = 100.0\npropellant_kg = 900.0\nengines = [{ENGINE}]"),
    );
    let mut texts = vec![strap_on; n - 1];
    texts.push(good_stage_text());
    let text = file("reference_area_m2 = 2.0", &texts, "");
    let booster =
        Stage { name: "booster".into(), dry_mass_kg: 100.0, propellant_kg: 900.0, burns_with_next: true, ..stage() };
    let mut stages = vec![booster; n - 1];
    stages.push(stage());
    let (l, e) = same_vehicle_error(&text, &vehicle(stages.clone(), 2.0));
    assert_eq!(e, VehicleError::TooManyStages { count: n });
    assert!(l.line.is_some());
    // One fewer is accepted.
    stages.remove(0);
    assert!(vehicle(stages, 2.0).validate().is_ok());
}

fn mission(body: Body) -> Mission {
    let text = file("reference_area_m2 = 2.0", &[good_stage_text()], "");
    let mut m = load_str(&text).unwrap().mission;
    m.body = body;
    m
}

/// A mission error: same field, value and reason as the file's, which names
/// the table and key (`mission.target: apoapsis_m = …`).
fn same_mission_error(text: &str, m: &Mission) -> (LoadError, MissionError) {
    let l = load_err(text);
    let e = m.validate().unwrap_err();
    assert_eq!(l.field, e.field(), "same field");
    let field = e.field().unwrap();
    let (table, key) = field.rsplit_once('.').unwrap();
    let shown = match e.value() {
        Some(v) => format!("{table}: {key} = {}: {}", fmt_num(v), e.reason()),
        None => format!("{table}: {key}: {}", e.reason()),
    };
    assert_eq!(l.message, shown, "same words");
    (l, e)
}

#[test]
fn mission_rules_are_the_validators() {
    let base = file("reference_area_m2 = 2.0", &[good_stage_text()], "");
    let m = mission(Body::kerbin());
    // Target below the pad.
    let text = format!("{base}[mission]\ntarget = {{ apoapsis_m = -5000.0 }}\n");
    let mut hand = m.clone();
    hand.target.apoapsis_altitude_m = -5000.0;
    hand.target.periapsis_altitude_m = -5000.0;
    let (l, e) = same_mission_error(&text, &hand);
    assert_eq!(e.to_string(), "target.apoapsis_m = -5000: must be above the launch site");
    assert_eq!(l.message, "mission.target: apoapsis_m = -5000: must be above the launch site");
    // Latitude in degrees, as written.
    let text = format!("{base}[mission]\nlaunch = {{ latitude_deg = 95.0 }}\n");
    let mut hand = m.clone();
    hand.launch.latitude_rad = 95f64.to_radians();
    let (l, _) = same_mission_error(&text, &hand);
    assert_eq!(l.message, "mission.launch: latitude_deg = 95: must be within ±90°");
    // A pitch table too long for the flight.
    let n = MAX_PITCH_TABLE_POINTS + 1;
    let pts: Vec<String> = (0..n).map(|i| format!("[{i}.0, 45.0]")).collect();
    let text = format!("{base}[mission]\nguidance = {{ program = \"pitch-table\", points = [{}] }}\n", pts.join(", "));
    let mut hand = m.clone();
    hand.guidance = Guidance::PitchTable(ascent_core::PitchTable {
        axis: TableAxis::Time,
        points: (0..n).map(|i| (i as f64, 0.5)).collect(),
    });
    let (_, e) = same_mission_error(&text, &hand);
    assert!(e.reason().contains("at most 10000"), "{e}");
}

#[test]
fn custom_bodies_are_bounded_physically() {
    let base = file("reference_area_m2 = 2.0", &[good_stage_text()], "");
    let body = |atm: &str| format!("{base}[body]\nname = \"tiny\"\ngm_m3_s2 = 3.5316e12\nradius_m = 600000.0\n{atm}");
    let mut hand = Body::kerbin();
    hand.name = "tiny".into();
    hand.rotation_rate_rad_s = 0.0;
    // A surface density beyond any gas.
    let text = body(
        "atmosphere = { density_kg_m3 = 1e300, pressure_pa = 101325.0, scale_height_m = 5600.0, top_m = 70000.0 }\n",
    );
    let mut b = hand.clone();
    b.atmosphere = Atmosphere::Exponential {
        surface_density_kg_m3: 1e300,
        surface_pressure_pa: 101_325.0,
        scale_height_m: 5600.0,
        top_altitude_m: 70_000.0,
    };
    let (l, _) = same_mission_error(&text, &mission(b));
    assert_eq!(l.field.as_deref(), Some("body.atmosphere.density_kg_m3"));
    // A top on the pad.
    let text =
        body("atmosphere = { density_kg_m3 = 1.2, pressure_pa = 101325.0, scale_height_m = 5600.0, top_m = 0.001 }\n");
    assert!(load_err(&text).message.contains("top_m = 0.001: must be at least 100"));
    // A rotation faster than break-up: the file names the period it was given.
    let text = body("rotation_period_s = 1e-300\n");
    let l = load_err(&text);
    assert_eq!(l.field.as_deref(), Some("body.rotation_period_s"));
    assert!(l.message.starts_with("body: rotation_period_s = 1e-300: must be at least 1553.9 s"), "{l}");
    let mut b = hand.clone();
    b.rotation_rate_rad_s = 2.0 * std::f64::consts::PI / 1e-300;
    let e = b.validate().unwrap_err();
    assert_eq!(e.field().as_deref(), Some("body.rotation_rate_rad_s"));
    assert!(e.reason().starts_with("must be within ±0.00404"), "{e}");
    // Every preset passes.
    for name in ascent_core::PRESETS {
        assert!(Body::preset(name).unwrap().validate().is_ok());
    }
    // A custom body named like a preset still loads (files that loaded
    // before keep loading) and flies where the file names it, but under a
    // distinct name: nothing reports it as the built-in body.
    let text = format!("{base}[body]\nname = \"earth\"\ngm_m3_s2 = 3.5316e12\nradius_m = 600000.0\n");
    let f = load_str(&text).expect("a custom body named like a preset loads");
    assert_eq!(f.mission.body.name, "earth (this file's)");
    assert_eq!(f.mission.body.radius_m, 600000.0);
    let b = f.body("earth", false).unwrap();
    assert_eq!((b.name.as_str(), b.mu_m3_s2), ("earth (this file's)", 3.5316e12));
    assert_eq!(f.body("earth (this file's)", false).unwrap().radius_m, 600000.0);
    assert_eq!(f.body("kerbin", false).unwrap().name, "kerbin");
}

#[test]
fn the_estimators_rule_is_in_the_mission_too() {
    let mut m = mission(Body::kerbin());
    m.launch.altitude_m = 5000.0;
    m.target.periapsis_altitude_m = 1000.0;
    assert!(m.validate().is_ok(), "a flight may aim below a high pad");
    let e = m.validate_for_estimate().unwrap_err();
    assert_eq!(e.to_string(), "target.periapsis_m = 1000: must be at or above the launch site");
}

#[test]
fn load_errors_carry_field_and_value_and_echo_little() {
    let text = file("diameter_m = 1200.0", &[good_stage_text()], "");
    let l = load_err(&text);
    assert_eq!(l.message, "aero: diameter_m = 1200: beyond the physical range (at most 1128.37)");
    assert_eq!(l.field.as_deref(), Some("aero.diameter_m"));
    assert_eq!(l.value.as_deref(), Some("1200.0"));
    assert_eq!((l.line, l.column), (Some(3), Some(14)));
    // 1128.37 itself is accepted: the bound shown is on the accepted side.
    assert!(load_str(&file("diameter_m = 1128.37", &[good_stage_text()], "")).is_ok());
    let key = "k".repeat(100_000);
    let l = load_err(&format!("{key} = 1\n"));
    assert!(l.message.len() < 400, "{} bytes", l.message.len());
}

#[test]
fn extreme_numbers_print_in_scientific_notation() {
    assert_eq!(fmt_num(1e300), "1e300");
    assert_eq!(fmt_num(-2.5e-7), "-2.5e-7");
    assert_eq!(fmt_num(1e13), "1e13");
    assert_eq!(fmt_num(999_999_999.0), "999999999");
    assert_eq!(fmt_num(80_000.0), "80000");
    assert_eq!(fmt_num(0.5), "0.5");
    assert_eq!(fmt_num(0.0), "0");
    assert_eq!(fmt_num(0.0001), "0.0001");
    assert_eq!(fmt_num(f64::NEG_INFINITY), "-inf");
    for x in [1e300, 3.0400615e303, 1.25e-9] {
        assert_eq!(fmt_num(x).parse::<f64>().unwrap(), x, "round-trips");
    }
}
