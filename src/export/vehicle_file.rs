//! The tuned vehicle file of `ascent tune -o`: the user's file with its
//! `[mission]` (and `[payload]` when `--payload` was given) rewritten to the
//! mission that was flown, so that `ascent simulate` on it repeats the
//! flight exactly.
//!
//! Edited with `toml_edit` rather than serialised afresh, so every comment,
//! key order and layout outside the rewritten values stay as the user wrote
//! them. Numbers are written in Rust's shortest round-trip form, and angles
//! as the degrees whose conversion gives back the very radians flown.

use ascent_core::file::schema::{self, Kind};
use ascent_core::guidance::law::FileValue;
use ascent_core::mission::{Cutoff, LaunchDirection, Mission, Upper};
use toml_edit::{value, Array, DocumentMut, InlineTable, Item, Table, Value};

/// Degrees whose `to_radians()` is exactly `rad` (searched within a few
/// ulps of `rad.to_degrees()`; the nearest value if none is, which cannot
/// happen for radians that came from degrees).
pub fn degrees_for(rad: f64) -> f64 {
    let d = rad.to_degrees();
    if d.to_radians() == rad {
        return d;
    }
    let (mut lo, mut hi) = (d, d);
    for _ in 0..64 {
        lo = lo.next_down();
        hi = hi.next_up();
        if hi.to_radians() == rad {
            return hi;
        }
        if lo.to_radians() == rad {
            return lo;
        }
    }
    d
}

/// The mission's number at the declared key `path`, in the key's unit (a
/// `_deg` key as the degrees that give back the radians flown); NaN for a
/// path the schema does not declare (a test writes every declared one).
fn number(mission: &Mission, path: &str) -> Value {
    let Some(key) = schema::key(path) else { return f64::NAN.into() };
    let x = key.access.get_si_in(mission).unwrap_or(f64::NAN);
    match key.kind {
        Kind::Number { unit: "deg", .. } => degrees_for(x).into(),
        _ => x.into(),
    }
}

fn inline(pairs: &[(&str, Value)]) -> Item {
    let mut t = InlineTable::new();
    for (k, v) in pairs {
        t.insert(*k, v.clone());
    }
    value(t)
}

/// `[mission.guidance]`: the law's `program` and its own file keys.
fn guidance(mission: &Mission) -> Item {
    let law = mission.guidance.law();
    let mut guidance: Vec<(&str, Value)> = vec![("program", law.program().into())];
    for (key, v) in law.file_keys() {
        let v = match v {
            FileValue::Number(x) => Value::from(x),
            FileValue::Radians(rad) => Value::from(degrees_for(rad)),
            FileValue::Word(w) => Value::from(w),
            FileValue::AngleTable(points) => {
                let mut pts = Array::new();
                for (x, p) in points {
                    let mut pair = Array::new();
                    pair.push(x);
                    pair.push(degrees_for(p));
                    pts.push(pair);
                }
                Value::Array(pts)
            }
        };
        guidance.push((key, v));
    }
    inline(&guidance)
}

/// `[payload] mass_kg = p`, in the user's table when there is one.
fn set_payload(doc: &mut DocumentMut, p: f64) {
    let payload = doc.entry("payload").or_insert_with(toml_edit::table);
    match payload.as_table_like_mut() {
        Some(t) => {
            t.insert("mass_kg", value(p));
        }
        None => {
            let mut t = Table::new();
            t.insert("mass_kg", value(p));
            *payload = Item::Table(t);
        }
    }
}

/// The tuned file: `text` (the vehicle file as loaded) with its mission set
/// to `mission`. `body_name` is the body as the user selected it (a preset
/// or the file's own `[body]`); `payload_kg` rewrites `[payload]` when the
/// flight's payload came from the command line. `header` is a comment line
/// put at the top.
pub fn tuned(
    text: &str,
    mission: &Mission,
    body_name: &str,
    payload_kg: Option<f64>,
    header: &str,
) -> Result<String, toml_edit::TomlError> {
    let mut doc: DocumentMut = text.parse()?;
    if let Some(p) = payload_kg {
        set_payload(&mut doc, p);
    }
    let entry = doc.entry("mission").or_insert_with(toml_edit::table);
    if entry.as_table_like_mut().is_none() {
        *entry = toml_edit::table();
    }
    let Some(m) = entry.as_table_like_mut() else {
        // Set to a table just above.
        return Ok(doc.to_string());
    };
    m.insert("body", value(body_name));
    m.insert("rotation", value(mission.body.rotation_rate_rad_s != 0.0));
    m.insert("drag", value(mission.drag));
    m.insert(
        "cutoff",
        value(match mission.cutoff {
            Cutoff::Keplerian => "keplerian",
            Cutoff::FlatField => "flat-field",
        }),
    );
    let targeting = &mission.targeting;
    let mut target: Vec<(&str, Value)> = vec![
        ("apoapsis_m", number(mission, "mission.target.apoapsis_m")),
        ("periapsis_m", number(mission, "mission.target.periapsis_m")),
    ];
    if let Some(i) = targeting.inclination_rad {
        target.push(("inclination_deg", degrees_for(i).into()));
    }
    m.insert("target", inline(&target));
    let mut launch: Vec<(&str, Value)> = vec![
        ("latitude_deg", number(mission, "mission.launch.latitude_deg")),
        ("altitude_m", number(mission, "mission.launch.altitude_m")),
        ("azimuth_deg", number(mission, "mission.launch.azimuth_deg")),
    ];
    if targeting.direction == LaunchDirection::Southerly {
        launch.push(("direction", "southerly".into()));
    }
    m.insert("launch", inline(&launch));
    match targeting.upper {
        Upper::Seed => {
            m.remove("upper");
        }
        Upper::ClosedLoop(c) => {
            let mut upper: Vec<(&str, Value)> = vec![("mode", "closed-loop".into())];
            if let Some(h) = c.engage_altitude_m {
                upper.push(("engage_altitude_m", h.into()));
            }
            upper.push(("cycle_s", c.cycle_s.into()));
            if c.coast {
                upper.push(("coast", true.into()));
            }
            m.insert("upper", inline(&upper));
        }
        Upper::Timed(t) => {
            let upper: Vec<(&str, Value)> = vec![("mode", "timed".into()), ("cutoff_s", t.cutoff_s.into())];
            m.insert("upper", inline(&upper));
        }
    }
    m.insert("guidance", guidance(mission));
    let t = &mission.throttle;
    if t.max_acceleration_g.is_none() && t.max_dynamic_pressure_pa.is_none() {
        m.remove("throttle");
    } else {
        let mut pairs = Vec::new();
        for (key, set) in [
            ("max_acceleration_g", t.max_acceleration_g.is_some()),
            ("max_dynamic_pressure_pa", t.max_dynamic_pressure_pa.is_some()),
        ] {
            if set {
                pairs.push((key, number(mission, &format!("mission.throttle.{key}"))));
            }
        }
        m.insert("throttle", inline(&pairs));
    }
    let mut out = String::new();
    for line in header.lines() {
        out.push_str("# ");
        out.push_str(line);
        out.push('\n');
    }
    out.push_str(&doc.to_string());
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::mission::{Guidance, KickTrigger, TableAxis};

    #[test]
    fn degrees_round_trip_to_the_same_radians() {
        for k in 0..2000 {
            let d = k as f64 * 0.0137 - 13.0;
            let r = d.to_radians();
            assert_eq!(degrees_for(r).to_radians(), r, "{d}");
        }
    }

    #[test]
    fn the_tuned_file_loads_as_the_mission_flown() {
        let z = ascent_core::file::load_str(ascent_core::file::ZMAP_TOML).unwrap();
        let mut m = z.mission.clone();
        m.guidance = Guidance::GravityTurn(ascent_core::guidance::GravityTurn {
            trigger: KickTrigger::Speed(41.123456789012345),
            kick_angle_rad: 6.7301f64.to_radians(),
        });
        m.launch.azimuth_rad = 45.3f64.to_radians();
        m.throttle.max_dynamic_pressure_pa = Some(20_000.5);
        let text = tuned(ascent_core::file::ZMAP_TOML, &m, "kerbin-seed", Some(1234.5), "tuned\nby a test").unwrap();
        assert!(text.starts_with("# tuned\n# by a test\n"));
        // The user's comments are kept.
        assert!(text.contains("# Stage 1: LV-T45 \"Swivel\" on an FL-T800 tank."));
        let back = ascent_core::file::load_str(&text).unwrap();
        assert_eq!(back.mission, m);
        assert_eq!(back.vehicle.payload_kg, 1234.5);
    }

    /// The Z-MAP's vehicle part, without its `[mission]`.
    fn vehicle_only() -> String {
        let text = ascent_core::file::ZMAP_TOML;
        text[..text.find("[mission]").unwrap()].to_string()
    }

    #[test]
    fn a_file_without_a_mission_or_with_mission_subtables_gets_the_mission_flown() {
        let z = ascent_core::file::load_str(ascent_core::file::ZMAP_TOML).unwrap();
        let mut m = z.mission.clone();
        m.guidance = Guidance::PitchTable(ascent_core::guidance::PitchTable {
            axis: TableAxis::Altitude,
            points: vec![(0.0, 89.5f64.to_radians()), (1e4, 0.1f64.to_radians() / 3.0)],
        });
        m.cutoff = Cutoff::FlatField;
        m.target = ascent_core::mission::Target { apoapsis_altitude_m: 1.0e5 / 3.0 + 9e4, periapsis_altitude_m: 8e4 };
        let subtables = format!(
            "{}[mission]\nbody = \"kerbin-seed\"\ndrag = false\n\n[mission.target]\naltitude_m = 90000.0 # a comment\n\n\
             [mission.guidance]\nprogram = \"gravity-turn\"\nkick_speed_m_s = 40.0\nkick_angle_deg = 4.0\n\n\
             [mission.throttle]\nmax_acceleration_g = 4.0\n",
            vehicle_only()
        );
        for text in [vehicle_only(), subtables] {
            let out = tuned(&text, &m, "kerbin-seed", None, "t").unwrap();
            let back = ascent_core::file::load_str(&out).unwrap_or_else(|e| panic!("{e}\n{out}"));
            assert_eq!(back.mission, m, "{out}");
        }
    }

    /// Every declared number of `[mission]` (the laws' too): a file with it
    /// set to a value that is not the Z-MAP's loads, the writer writes the
    /// mission onto the plain Z-MAP, and the result loads as the same mission.
    #[test]
    fn every_mission_number_round_trips_through_the_writer() {
        let mut written = 0;
        for (path, access) in schema::fixed_numbers() {
            let Some(rest) = path.strip_prefix("mission.") else { continue };
            let guidance = match rest {
                "guidance.kick_altitude_m" => {
                    "{ program = \"gravity-turn\", kick_altitude_m = 900.0, kick_angle_deg = 4.0 }"
                }
                r if r.starts_with("guidance.kick_") => {
                    "{ program = \"gravity-turn\", kick_speed_m_s = 40.0, kick_angle_deg = 4.0 }"
                }
                _ => "{ program = \"exponential\", tau_s = 170.0 }",
            };
            let base = ascent_core::file::ZMAP_TOML.replace(
                "guidance = { program = \"exponential\", tau_s = 170.0 }",
                &format!(
                "guidance = {guidance}\nthrottle = {{ max_acceleration_g = 4.0, max_dynamic_pressure_pa = 20000.0 }}"
            ),
            );
            let nominal = ascent_core::file::load_str(&base).unwrap();
            let x = access.get_si_in(&nominal.mission).unwrap();
            let x = if matches!(schema::key(&path).map(|k| k.kind), Some(Kind::Number { unit: "deg", .. })) {
                x.to_degrees()
            } else {
                x
            };
            let v = if x == 0.0 {
                1.5
            } else if rest == "target.periapsis_m" {
                x * 0.97
            } else {
                x * 1.03 + 0.1
            };
            let mut doc: DocumentMut = base.parse().unwrap();
            let parts: Vec<&str> = rest.split('.').collect();
            let table = doc["mission"][parts[0]].as_table_like_mut().unwrap();
            if parts[1] == "altitude_m" && parts[0] == "target" {
                table.remove("apoapsis_m");
                table.remove("periapsis_m");
            }
            table.insert(parts[1], value(v));
            let first = ascent_core::file::load_str(&doc.to_string()).unwrap_or_else(|e| panic!("{path}: {e}"));
            assert_ne!(first.mission, nominal.mission, "{path}");
            let out = tuned(ascent_core::file::ZMAP_TOML, &first.mission, "kerbin-seed", None, "t").unwrap();
            let second = ascent_core::file::load_str(&out).unwrap_or_else(|e| panic!("{path}: {e}\n{out}"));
            assert_eq!(second.mission, first.mission, "{path}");
            written += 1;
        }
        assert!(written >= 12, "{written}");
    }

    #[test]
    fn a_file_that_is_not_toml_is_an_error_not_a_panic() {
        let z = ascent_core::file::load_str(ascent_core::file::ZMAP_TOML).unwrap();
        assert!(tuned("name = [", &z.mission, "kerbin-seed", None, "t").is_err());
    }
}
