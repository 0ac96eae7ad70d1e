//! Every registered law, ascent and vacuum phase, round-trips through its
//! reader and its file keys: parse → write → parse gives the law again.

use crate::file::{load_str, VehicleFile, ZMAP_TOML};
use crate::guidance::law::FileValue;
use crate::guidance::{ClosedLoop, Exponential, GravityTurn, Guidance, KickTrigger, PitchTable, TableAxis, Upper};
use toml::{Table, Value};

/// Degrees whose `to_radians()` is exactly `rad` (as the file writer of
/// the binary writes a `_deg` key).
fn degrees_for(rad: f64) -> f64 {
    let (mut lo, mut hi) = (rad.to_degrees(), rad.to_degrees());
    for _ in 0..64 {
        if hi.to_radians() == rad {
            return hi;
        }
        if lo.to_radians() == rad {
            return lo;
        }
        lo = lo.next_down();
        hi = hi.next_up();
    }
    panic!("no degrees give back {rad} rad")
}

fn value(v: FileValue) -> Value {
    match v {
        FileValue::Number(x) => Value::Float(x),
        FileValue::Radians(rad) => Value::Float(degrees_for(rad)),
        FileValue::Word(w) => Value::String(w.into()),
        FileValue::Flag(b) => Value::Boolean(b),
        FileValue::AngleTable(points) => Value::Array(
            points
                .into_iter()
                .map(|(x, p)| Value::Array(vec![Value::Float(x), Value::Float(degrees_for(p))]))
                .collect(),
        ),
    }
}

fn table(selector: &str, name: &str, keys: Vec<(&'static str, FileValue)>) -> Value {
    let mut t = Table::new();
    t.insert(selector.into(), Value::String(name.into()));
    for (k, v) in keys {
        t.insert(k.into(), value(v));
    }
    Value::Table(t)
}

/// The Z-MAP file flying `guidance` and `upper`, written with their file keys, loaded.
fn written(guidance: &Guidance, upper: &Upper) -> VehicleFile {
    let mut doc: Table = toml::from_str(ZMAP_TOML).unwrap();
    let m = doc.entry("mission").or_insert_with(|| Value::Table(Table::new())).as_table_mut().unwrap();
    let law = guidance.law();
    m.insert("guidance".into(), table("program", law.program(), law.file_keys()));
    m.remove("upper");
    if let Some(keys) = upper.law().file_keys() {
        m.insert("upper".into(), table("mode", upper.law().mode(), keys));
    }
    let text = toml::to_string(&doc).unwrap();
    load_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn laws() -> Vec<Guidance> {
    vec![
        Guidance::default(),
        Guidance::Exponential(Exponential { tau_s: 123.456_789 }),
        Guidance::GravityTurn(GravityTurn::default()),
        Guidance::GravityTurn(GravityTurn { trigger: KickTrigger::Speed(41.123_456_789), kick_angle_rad: 0.1 }),
        Guidance::GravityTurn(GravityTurn {
            trigger: KickTrigger::Altitude(900.5),
            kick_angle_rad: 7.3f64.to_radians(),
        }),
        Guidance::PitchTable(PitchTable { axis: TableAxis::Time, points: vec![(0.0, 1.5), (60.0, 0.5)] }),
        Guidance::PitchTable(PitchTable {
            axis: TableAxis::Altitude,
            points: vec![(0.0, std::f64::consts::FRAC_PI_2), (10_000.0, 0.7), (60_000.0, 0.0)],
        }),
    ]
}

fn uppers() -> Vec<Upper> {
    vec![
        Upper::Seed,
        Upper::ClosedLoop(ClosedLoop::default()),
        Upper::ClosedLoop(ClosedLoop {
            engage_altitude_m: Some(30_000.5),
            cycle_s: 2.5,
            cycle_fraction: 0.25,
            coast: true,
        }),
        Upper::Timed(crate::mission::Timed { cutoff_s: 250.25 }),
    ]
}

#[test]
fn every_registered_law_round_trips_through_its_reader_and_file_keys() {
    let (laws, uppers) = (laws(), uppers());
    for name in Guidance::ALL {
        assert!(laws.iter().any(|g| g.law().program() == name), "{name} has no value in this test");
    }
    for name in Upper::ALL {
        assert!(uppers.iter().any(|u| u.law().mode() == name), "{name} has no value in this test");
    }
    for (i, g) in laws.iter().enumerate() {
        let u = &uppers[i % uppers.len()];
        let once = written(g, u);
        assert_eq!(&once.mission.guidance, g);
        assert_eq!(&once.mission.targeting.upper, u);
        let twice = written(&once.mission.guidance, &once.mission.targeting.upper);
        assert_eq!(twice.mission, once.mission);
    }
    for u in &uppers {
        let once = written(&Guidance::default(), u);
        assert_eq!(&once.mission.targeting.upper, u);
    }
}

#[test]
fn the_seed_mode_reads_when_named() {
    let text = format!("{ZMAP_TOML}\n[mission.upper]\nmode = \"seed\"\n");
    assert_eq!(load_str(&text).unwrap().mission.targeting.upper, Upper::Seed);
}
