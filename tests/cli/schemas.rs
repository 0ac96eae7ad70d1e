//! The JSON as an interface (issue 21 item 3): every document carries its
//! `schema_version`; each command's output validates against its schema in
//! `schemas/` (draft 2020-12, checked by `tools/check_schemas.py` with
//! Python's `jsonschema`: no Rust validator builds from the registry this
//! project's lock holds, and `.ci/run` installs the Python one); and a
//! mission taken from `simulate --json` and written back as a vehicle file
//! flies the same flight, through the unit-named fields in the file's units.

use crate::{ascent, repo};
use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};

/// The documents of every command: (schema, file name, arguments, exit code).
const CASES: &[(&str, &str, &[&str], i32)] = &[
    ("simulate", "simulate.json", &["simulate", "--json"], 0),
    ("simulate", "simulate-falcon9.json", &["simulate", "vehicles/falcon9.toml", "--json"], 0),
    ("simulate", "simulate-j2.json", &["simulate", "vehicles/falcon9.toml", "--json", "--gravity", "j2"], 0),
    ("optimize", "optimize-j2.json", &["optimize", "vehicles/falcon9.toml", "--json", "--gravity", "j2"], 0),
    ("simulate", "simulate-delta.json", &["simulate", "vehicles/delta-iii-gto.toml", "--json"], 0),
    ("simulate", "simulate-falcon9-gto.json", &["simulate", "vehicles/falcon9-gto.toml", "--json"], 0),
    ("simulate", "simulate-window.json", &["simulate", "examples/soyuz-iss-window.toml", "--json"], 0),
    ("optimize", "optimize-window.json", &["optimize", "examples/soyuz-iss-window.toml", "--json"], 0),
    ("tune", "tune-window.json", &["tune", "examples/soyuz-iss-window.toml", "--json"], 0),
    (
        "simulate",
        "simulate-ellipsoid.json",
        &["simulate", "vehicles/falcon9.toml", "--json", "--ground", "ellipsoid"],
        0,
    ),
    (
        "simulate",
        "simulate-turn.json",
        &["simulate", "--json", "--guidance", "gravity-turn", "--min-altitude", "75km", "--integrator", "rk4"],
        0,
    ),
    ("simulate", "simulate-iip.json", &["simulate", "--json", "--iip-drag", "--body", "kerbin", "--drag"], 0),
    ("tune", "tune.json", &["tune", "--json"], 0),
    ("tune", "tune-turn.json", &["tune", "--json", "--guidance", "gravity-turn"], 0),
    ("optimize", "optimize.json", &["optimize", "--json"], 0),
    // Not reached: the shortfall objects (typed `null` only until stop 34,
    // which these documents broke).
    ("tune", "tune-unreachable.json", &["tune", "--json", "--body", "earth"], 0),
    ("payload", "payload-unreachable.json", &["payload", "--json", "--ascent", "tune", "--body", "earth"], 0),
    (
        "optimize",
        "optimize-infeasible.json",
        &[
            "optimize",
            "vehicles/delta-ii-7920.toml",
            "--json",
            "--target-altitude",
            "400km",
            "--inclination",
            "0",
            "--payload",
            "2544kg",
        ],
        1,
    ),
    ("payload", "payload.json", &["payload", "--json", "--ascent", "tune"], 0),
    ("budget", "budget.json", &["budget", "--json", "--transfer-to", "500km"], 0),
    ("budget", "budget-falcon9.json", &["budget", "vehicles/falcon9.toml", "--json"], 0),
    ("budget-split", "split.json", &["budget", "--json", "--dv", "5km/s"], 0),
    ("sweep", "sweep.json", &["sweep", "--json", "--vary", "mission.guidance.tau_s=150:200:3"], 0),
    (
        "montecarlo",
        "montecarlo.json",
        &["montecarlo", "--json", "--dispersions", "docs/campaigns/zmap-dispersions.toml", "-n", "8", "--seed", "3"],
        0,
    ),
    (
        "montecarlo",
        "montecarlo-footprint.json",
        &[
            "montecarlo",
            "vehicles/falcon9.toml",
            "--json",
            "--dispersions",
            "docs/campaigns/falcon9-dispersions.toml",
            "-n",
            "4",
            "--seed",
            "3",
            "--drop-zones",
            "--wind-set",
            "docs/campaigns/winds",
        ],
        0,
    ),
    ("error", "error-usage.json", &["simulate", "--json", "--no-such-flag"], 2),
    ("error", "error-input.json", &["simulate", "--json", "--tau", "-3s"], 2),
    ("error", "error-file.json", &["budget", "--json", "no-such-vehicle.toml"], 2),
];

/// Run every case into `dir`: (schema, path of its document).
fn documents(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let mut out = Vec::new();
    for &(schema, name, args, code) in CASES {
        let run = ascent().current_dir(repo("")).args(args).output().unwrap();
        assert_eq!(run.status.code(), Some(code), "{args:?}: {}", String::from_utf8_lossy(&run.stderr));
        let path = dir.join(name);
        fs::write(&path, &run.stdout).unwrap();
        out.push((schema, path));
    }
    out
}

fn jsonschema_available() -> bool {
    std::process::Command::new("python3")
        .args(["-c", "import jsonschema"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// `tools/check_schemas.py SCHEMA FILES…`: Ok, or its report.
fn check(schema: &str, files: &[PathBuf]) -> Result<(), String> {
    let out = std::process::Command::new("python3")
        .arg(repo("tools/check_schemas.py"))
        .arg(repo(&format!("schemas/{schema}.schema.json")))
        .args(files)
        .output()
        .unwrap();
    if out.status.success() {
        Ok(())
    } else {
        Err(format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
    }
}

#[test]
fn every_document_validates_against_its_commands_schema() {
    let dir = tempfile::tempdir().unwrap();
    let docs = documents(dir.path());
    for (_, path) in &docs {
        let v: Value = serde_json::from_slice(&fs::read(path).unwrap()).unwrap();
        assert_eq!(v["schema_version"], 1, "{}", path.display());
    }
    // Every schema in schemas/ has a case, and every case a schema.
    let mut schemas: Vec<String> = fs::read_dir(repo("schemas"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter_map(|n| n.strip_suffix(".schema.json").map(String::from))
        .collect();
    schemas.sort();
    let mut covered: Vec<String> = CASES.iter().map(|c| c.0.to_string()).collect();
    covered.sort();
    covered.dedup();
    assert_eq!(schemas, covered);
    if !jsonschema_available() {
        if std::env::var_os("CI").is_some() {
            panic!("CI is set but python3 cannot import jsonschema: the schemas cannot be checked");
        }
        eprintln!("skipped: python3 with jsonschema not found (pip install jsonschema)");
        return;
    }
    for schema in &schemas {
        let files: Vec<PathBuf> = docs.iter().filter(|d| d.0 == schema).map(|d| d.1.clone()).collect();
        check(schema, &files).unwrap_or_else(|e| panic!("{schema}: {e}"));
    }
    // The schemas have teeth: a document without its version, or with a
    // field renamed, or a number where a name is, fails.
    let original: Value = serde_json::from_slice(&fs::read(dir.path().join("simulate.json")).unwrap()).unwrap();
    let broken = |name: &str, edit: &dyn Fn(&mut Value)| {
        let mut v = original.clone();
        edit(&mut v);
        let path = dir.path().join(name);
        fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
        assert!(check("simulate", &[path]).is_err(), "{name} passed");
    };
    broken("no-version.json", &|v| {
        v.as_object_mut().unwrap().remove("schema_version");
    });
    broken("renamed.json", &|v| {
        let launch = v["mission"]["launch"].as_object_mut().unwrap();
        let lat = launch.remove("latitude_deg").unwrap();
        launch.insert("latitude".into(), lat);
    });
    broken("retyped.json", &|v| v["final_orbit"]["apoapsis_altitude_m"] = Value::from("high"));
}

/// The `[mission]` of a vehicle file from a flight's JSON document: the
/// unit-named fields in the file's units, under the file's keys. This is
/// the whole mapping: the JSON's names that differ from the file's are
/// `target.apoapsis_altitude_m` (`apoapsis_m`), `targeting` (the file's
/// `target` inclination and node, `launch.direction`, `upper`), the
/// guidance's `axis` (`by`) and `points_deg` (`points`), and the top-level
/// `body` and `rotation`.
fn mission_table(doc: &Value) -> toml::Table {
    let m = &doc["mission"];
    let mut mission = toml::Table::new();
    mission.insert("body".into(), doc["body"].as_str().unwrap().into());
    mission.insert("rotation".into(), doc["rotation"].as_bool().unwrap().into());
    mission.insert("drag".into(), m["drag"].as_bool().unwrap().into());
    mission.insert("cutoff".into(), m["cutoff"].as_str().unwrap().into());
    let numbers = |from: &Value, keys: &[(&str, &str)], off_is_false: bool| {
        let mut t = toml::Table::new();
        for (json, file) in keys {
            match &from[json] {
                Value::Number(x) => {
                    t.insert(file.to_string(), x.as_f64().unwrap().into());
                }
                Value::Null if off_is_false => {
                    t.insert(file.to_string(), false.into());
                }
                _ => {}
            }
        }
        t
    };
    let targeting = &m["targeting"];
    let mut target =
        numbers(&m["target"], &[("apoapsis_altitude_m", "apoapsis_m"), ("periapsis_altitude_m", "periapsis_m")], false);
    target.extend(numbers(
        targeting,
        &[
            ("inclination_deg", "inclination_deg"),
            ("ascending_node_deg", "ascending_node_deg"),
            ("argument_of_periapsis_deg", "argument_of_periapsis_deg"),
        ],
        false,
    ));
    mission.insert("target".into(), target.into());
    if targeting["parking"].is_object() {
        let keys =
            [("periapsis_altitude_m", "periapsis_m"), ("apoapsis_altitude_m", "apoapsis_m"), ("coast_s", "coast_s")];
        mission.insert("parking".into(), numbers(&targeting["parking"], &keys, false).into());
    }
    let l = &m["launch"];
    let mut launch = numbers(
        l,
        &[
            ("latitude_deg", "latitude_deg"),
            ("longitude_deg", "longitude_deg"),
            ("altitude_m", "altitude_m"),
            ("azimuth_deg", "azimuth_deg"),
        ],
        false,
    );
    if let Some(d) = targeting["direction"].as_str() {
        launch.insert("direction".into(), d.into());
    }
    mission.insert("launch".into(), launch.into());
    let g = &m["guidance"];
    let mut guidance = numbers(
        g,
        &[("tau_s", "tau_s"), ("kick_speed_m_s", "kick_speed_m_s"), ("kick_altitude_m", "kick_altitude_m")],
        false,
    );
    guidance.extend(numbers(g, &[("kick_angle_deg", "kick_angle_deg")], false));
    guidance.insert("program".into(), g["program"].as_str().unwrap().into());
    if let Some(axis) = g["axis"].as_str() {
        guidance.insert("by".into(), axis.into());
        guidance.insert("points".into(), pairs(&g["points_deg"]));
    }
    mission.insert("guidance".into(), guidance.into());
    if let Some(u) = targeting.get("upper") {
        let mut upper = numbers(
            u,
            &[("engage_altitude_m", "engage_altitude_m"), ("cycle_s", "cycle_s"), ("cutoff_s", "cutoff_s")],
            false,
        );
        upper.insert("mode".into(), u["mode"].as_str().unwrap().into());
        if let Some(c) = u["coast"].as_bool() {
            upper.insert("coast".into(), c.into());
        }
        mission.insert("upper".into(), upper.into());
    }
    let throttle = numbers(
        &m["throttle"],
        &[("max_acceleration_g", "max_acceleration_g"), ("max_dynamic_pressure_pa", "max_dynamic_pressure_pa")],
        false,
    );
    mission.insert("throttle".into(), throttle.into());
    let p = &m["path"];
    let mut path = numbers(
        p,
        &[
            ("max_q_pa", "max_q_pa"),
            ("max_q_alpha_pa_rad", "max_q_alpha_pa_rad"),
            ("max_acceleration_g", "max_acceleration_g"),
            ("vertical_rise_s", "vertical_rise_s"),
        ],
        true,
    );
    match (&p["min_altitude"], &p["min_altitude_m"]) {
        (Value::String(s), _) if s == "off" => {
            path.insert("min_altitude_m".into(), false.into());
        }
        (_, Value::Number(x)) => {
            path.insert("min_altitude_m".into(), x.as_f64().unwrap().into());
        }
        _ => {}
    }
    mission.insert("path".into(), path.into());
    if let Some(y) = m.get("yaw") {
        let mut yaw = toml::Table::new();
        yaw.insert("points".into(), pairs(&y["points_deg"]));
        mission.insert("yaw".into(), yaw.into());
    }
    mission
}

fn pairs(v: &Value) -> toml::Value {
    toml::Value::Array(
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| toml::Value::Array(p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap().into()).collect()))
            .collect(),
    )
}

fn flight(args: &[&str]) -> Value {
    let out = ascent().current_dir(repo("")).args(args).arg("--json").output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The Z-MAP kit flying a pitch table by altitude and a yaw schedule, which
/// no library file does.
const ZMAP_TABLE: &str = r#"
[mission.guidance]
program = "pitch-table"
by = "altitude"
points = [[0, 90], [1000, 80], [10000, 45.5], [40000, 20.25], [70000, 3]]

[mission.yaw]
points = [[0, 0], [60, 1.5], [120, -0.75]]
"#;

#[test]
fn a_mission_from_the_json_written_back_as_a_file_flies_the_same_flight() {
    let dir = tempfile::tempdir().unwrap();
    let zmap = fs::read_to_string(repo("vehicles/zmap.toml")).unwrap();
    let mut table_zmap: toml::Table = zmap.parse().unwrap();
    table_zmap.remove("mission");
    let table_file = dir.path().join("zmap-table.toml");
    fs::write(&table_file, toml::to_string(&table_zmap).unwrap() + ZMAP_TABLE).unwrap();
    let table_file = table_file.to_str().unwrap().to_string();
    let mut cases: Vec<Vec<String>> = [
        "zmap",
        "falcon9",
        "saturn-v",
        "soyuz-2.1b",
        "atlas-v-401",
        "delta-iii-gto",
        "delta-ii-7920",
        "delta-iv-heavy",
        "falcon9-gto",
        "ariane5-eca",
        "pslv-xl",
    ]
    .iter()
    .map(|v| vec![format!("vehicles/{v}.toml")])
    .collect();
    cases.push(vec![table_file, "--body".into(), "kerbin".into(), "--rotation".into(), "--drag".into()]);
    for flags in [
        "--guidance gravity-turn --kick-speed 60m/s --kick-angle 4.5 --min-altitude 75km --max-q 30kPa",
        "--upper closed-loop --inclination 12.5 --southerly --latitude -5.25 --longitude 200 --no-path-constraints",
    ] {
        cases.push(
            std::iter::once("vehicles/zmap.toml".to_string()).chain(flags.split(' ').map(String::from)).collect(),
        );
    }
    for (i, case) in cases.iter().enumerate() {
        let args: Vec<&str> = std::iter::once("simulate").chain(case.iter().map(String::as_str)).collect();
        let original = flight(&args);
        // The vehicle as its file gives it, the mission as the JSON does.
        let mut file: toml::Table = fs::read_to_string(repo("").join(&case[0])).unwrap().parse().unwrap();
        file.insert("mission".into(), mission_table(&original).into());
        let written = dir.path().join(format!("round-trip-{i}.toml"));
        fs::write(&written, toml::to_string(&file).unwrap()).unwrap();
        let again = flight(&["simulate", written.to_str().unwrap()]);
        let strip = |v: &Value| {
            let mut v = v.clone();
            v.as_object_mut().unwrap().remove("source");
            v
        };
        assert_eq!(strip(&again), strip(&original), "{case:?}: the round trip flies another flight");
    }
}
