//! Readable names for the keys a campaign varies or reports
//! (`mission.guidance.tau_s` → "guidance tau (s)"): the unit from the key's
//! suffix, the words from its path, an index counted from 1. Generic: any
//! key of the vehicle-file schema reads, an unknown suffix stays a word.

/// Unit suffixes of the schema's keys, longest first, and the unit as printed.
const UNITS: &[(&str, &str)] = &[
    ("_pa_rad", "Pa·rad"),
    ("_rev_day", "rev/day"),
    ("_kg_m2", "kg/m²"),
    ("_kg_m3", "kg/m³"),
    ("_kg_s", "kg/s"),
    ("_m_s2", "m/s²"),
    ("_m_s", "m/s"),
    ("_kpa", "kPa"),
    ("_pct", "%"),
    ("_deg", "deg"),
    ("_rad", "rad"),
    ("_m2", "m²"),
    ("_km", "km"),
    ("_kg", "kg"),
    ("_kn", "kN"),
    ("_pa", "Pa"),
    ("_n", "N"),
    ("_s", "s"),
    ("_m", "m"),
    ("_g", "g0"),
];

/// The unit a key's suffix names (`mass_flow_kg_s` → `kg/s`), and the rest.
pub(super) fn unit_of(leaf: &str) -> (&str, Option<&'static str>) {
    for (suffix, unit) in UNITS {
        if let Some(rest) = leaf.strip_suffix(suffix).filter(|r| !r.is_empty()) {
            return (rest, Some(unit));
        }
    }
    (leaf, None)
}

/// A key's words and unit: `stages[1].propellant_kg` → ("stage 2
/// propellant", Some("kg")), `stage.core.dry_mass_kg` → ("core stage dry
/// mass", Some("kg")); the leading `mission.` is left out.
pub(super) fn words(key: &str) -> (String, Option<&'static str>) {
    let mut parts: Vec<&str> = key.split('.').collect();
    if parts.len() > 1 && parts[0] == "mission" {
        parts.remove(0);
    }
    let Some((leaf, path)) = parts.split_last() else { return (key.to_string(), None) };
    let (leaf, unit) = unit_of(leaf);
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < path.len() {
        let seg = path[i];
        match seg.split_once('[') {
            Some((name, rest)) => {
                let n = rest
                    .trim_end_matches(']')
                    .parse::<u64>()
                    .map_or(rest.trim_end_matches(']').to_string(), |n| (n + 1).to_string());
                let name = if name.len() > 3 { name.strip_suffix('s').unwrap_or(name) } else { name };
                out.push(format!("{} {n}", name.replace('_', " ")));
            }
            // A stage by name: `stage.core` → "core stage".
            None if seg == "stage" && i + 1 < path.len() => {
                let name = path[i + 1];
                out.push(if name.contains("stage") { name.to_string() } else { format!("{name} stage") });
                i += 1;
            }
            None => out.push(seg.replace('_', " ")),
        }
        i += 1;
    }
    out.push(leaf.replace('_', " "));
    (out.join(" "), unit)
}

/// A key as an axis names it: "payload mass (kg)".
pub(super) fn readable(key: &str) -> String {
    match words(key) {
        (w, Some(u)) => format!("{w} ({u})"),
        (w, None) => w,
    }
}

/// The most characters an axis label takes with the key beside it.
const AXIS_WITH_KEY: usize = 52;

/// An axis's label for a key: the readable name with the key as typed
/// after it, "guidance tau (s) [mission.guidance.tau_s]" (the name alone
/// when both would not fit, or when the key reads as it is).
pub(super) fn axis_label(key: &str) -> String {
    let name = readable(key);
    if name == key || name.chars().count() + key.chars().count() + 3 > AXIS_WITH_KEY {
        name
    } else {
        format!("{name} [{key}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_read_as_names_with_their_units() {
        for (key, want) in [
            ("payload.mass_kg", "payload mass (kg)"),
            ("mission.guidance.tau_s", "guidance tau (s)"),
            ("stages[1].propellant_kg", "stage 2 propellant (kg)"),
            ("stage[0].engines[0].mass_flow_kg_s", "stage 1 engine 1 mass flow (kg/s)"),
            ("stage.core.engines[0].isp_vac_s", "core stage engine 1 isp vac (s)"),
            ("stage.upper.dry_mass_kg", "upper stage dry mass (kg)"),
            ("aero.drag_coefficient", "aero drag coefficient"),
            ("aero.reference_area_m2", "aero reference area (m²)"),
            ("mission.target.apoapsis_m", "target apoapsis (m)"),
            ("mission.launch.azimuth_deg", "launch azimuth (deg)"),
            ("mission.path.max_q_alpha_pa_rad", "path max q alpha (Pa·rad)"),
            ("mission.throttle.max_acceleration_g", "throttle max acceleration (g0)"),
            ("mission.target.mean_motion_rev_day", "target mean motion (rev/day)"),
            ("jettison[0].ballistic_coefficient_kg_m2", "jettison 1 ballistic coefficient (kg/m²)"),
            ("stage[1].engines[0].exhaust_velocity_vac_m_s", "stage 2 engine 1 exhaust velocity vac (m/s)"),
            ("mission.path.max_q_pa", "path max q (Pa)"),
            ("x.thrust_kn", "x thrust (kN)"),
            ("x.q_kpa", "x q (kPa)"),
            ("x.share_pct", "x share (%)"),
            ("x.range_km", "x range (km)"),
            ("x.angle_rad", "x angle (rad)"),
            ("stage[0].engines[0].thrust_vac_n", "stage 1 engine 1 thrust vac (N)"),
            ("propellant_left_kg", "propellant left (kg)"),
            ("kick angle (deg)", "kick angle (deg)"),
        ] {
            assert_eq!(readable(key), want, "{key}");
        }
        assert_eq!(axis_label("mission.guidance.tau_s"), "guidance tau (s) [mission.guidance.tau_s]");
        assert_eq!(axis_label("kick angle (deg)"), "kick angle (deg)");
        // Too long with its key: the name alone (the page's title has the key).
        assert_eq!(axis_label("stage[0].engines[0].mass_flow_kg_s"), "stage 1 engine 1 mass flow (kg/s)");
    }
}
