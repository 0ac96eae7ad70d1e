//! The vehicle file format (TOML): raw serde types, and their validation
//! into [`Vehicle`] and [`Mission`].
//!
//! The core never opens files: [`load_str`] takes the text. Every key
//! carries its unit; unknown keys are errors. Errors name the table, field
//! and value, with the line and column of the value.
//!
//! See `README.md` ("The vehicle file") for the format with an example.

mod ctx;
mod curve;
mod eng;
mod error;
mod law_table;
mod located;
mod mission;
mod raw;
pub mod schema;
mod trigger;
mod vehicle;
mod window;

use crate::body::{Body, PRESETS};
use crate::check::truncate;
pub use crate::check::{echo, fmt_num, MAX_ECHO_CHARS};
use crate::mission::Mission;
use crate::vehicle::Vehicle;
use ctx::*;
pub use error::{line_col, LoadError};
use mission::*;
pub use mission::{custom_body_name, parse_cutoff, parse_direction};
use raw::*;
use std::collections::HashMap;
pub use vehicle::MAX_IGNITIONS;
use vehicle::*;

/// Seed 000's Z-MAP Satellite Launch Kit (`vehicles/zmap.toml`), embedded.
pub const ZMAP_TOML: &str = include_str!("../../vehicles/zmap.toml");

/// A loaded vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleFile {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The file's mission, with defaults for what it leaves out.
    pub mission: Mission,
    /// Name of the mission's body (a preset or the file's own `[body]`).
    pub body_name: String,
    /// Whether the body's rotation is on.
    pub rotation: bool,
    /// The file's own body, if it defines one.
    pub custom_body: Option<Body>,
}

/// Whether `name` (as a mission or `--body` writes it) means the file's own body `b`.
fn names_custom_body(b: &Body, name: &str) -> bool {
    b.name == name || b.name == custom_body_name(name)
}

impl VehicleFile {
    /// Look up a body by name: the file's own `[body]` first, then the presets.
    pub fn body(&self, name: &str, rotation: bool) -> Option<Body> {
        let b = match &self.custom_body {
            Some(b) if names_custom_body(b, name) => Some(b.clone()),
            _ => Body::preset(name),
        }?;
        Some(if rotation { b } else { b.without_rotation() })
    }
}

/// Parse and validate a vehicle file's text.
///
/// The loader parses, builds the [`Vehicle`], [`Body`] and [`Mission`], then
/// checks them with [`Vehicle::validate`], [`Body::validate`] and
/// [`Mission::validate`] (the one home of each rule), and reports an error
/// at the line and column of the key the user wrote, in the user's unit.
/// What stays here is the file's own grammar: which keys go together, which
/// are missing, and the names of programs and bodies.
///
/// ```
/// let f = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// assert_eq!(f.vehicle.stages.len(), 4);
/// // A mistake is located: line, column, the key's path and the value.
/// let bad = ascent_core::ZMAP_TOML.replace("mass_kg = 1840.0", "mass_kg = -1.0");
/// let e = ascent_core::load_str(&bad).unwrap_err();
/// assert_eq!((e.line, e.field.as_deref()), (Some(31), Some("payload.mass_kg")));
/// # Ok::<(), ascent_core::LoadError>(())
/// ```
pub fn load_str(text: &str) -> Result<VehicleFile, LoadError> {
    load_str_with(text, &|_| Err("this loader reads no files (ascent_core::load_str_with takes a reader)".into()))
}

/// [`load_str`] with `read` for the files the vehicle file names (a stage's
/// `thrust_curve = { file = "motor.eng" }`): it returns the file's text or
/// why it cannot (the core does no I/O; the binary reads relative to the
/// vehicle file).
///
/// ```
/// let text = ascent_core::ZMAP_TOML.replace(
///     "[[stage]]",
///     "[[stage]]\nthrust_curve = { file = \"m.eng\" }",
/// );
/// let e = ascent_core::load_str_with(&text, &|name| Err(format!("{name}: not here"))).unwrap_err();
/// assert!(e.message.contains("m.eng: not here"), "{e}");
/// ```
pub fn load_str_with(text: &str, read: &dyn Fn(&str) -> Result<String, String>) -> Result<VehicleFile, LoadError> {
    let mut ctx = Ctx { text, srcs: HashMap::new(), read };
    let raw: RawFile = toml::from_str(text).map_err(|e| parse_error(&ctx, text, &e))?;
    let vehicle = build_vehicle(&mut ctx, &raw)?;
    vehicle.validate().map_err(|e| ctx.vehicle_error(&e))?;
    let custom_body = match &raw.body {
        Some(b) => {
            let body = build_body(&mut ctx, b)?;
            body.validate().map_err(|e| ctx.mission_error(&e))?;
            Some(body)
        }
        None => None,
    };
    let default_mission = RawMission {
        body: None,
        rotation: None,
        gravity: None,
        ground: None,
        drag: None,
        cutoff: None,
        target: None,
        launch: None,
        guidance: None,
        throttle: None,
        upper: None,
        yaw: None,
        wind: None,
        path: None,
        parking: None,
        window: None,
    };
    let m = raw.mission.as_ref().unwrap_or(&default_mission);
    let (body_name, body_span) = match &m.body {
        Some(s) => (s.get_ref().clone(), Some(s.span())),
        None => (custom_body.as_ref().map_or("kerbin".to_string(), |b| b.name.clone()), None),
    };
    let rotation = m.rotation.unwrap_or(true);
    let found = match &custom_body {
        Some(b) if names_custom_body(b, &body_name) => Some(b.clone()),
        _ => Body::preset(&body_name),
    };
    let Some(body) = found else {
        let mut known: Vec<String> = PRESETS.iter().map(|s| s.to_string()).collect();
        if let Some(b) = &custom_body {
            known.push(b.name.clone());
        }
        let mut e = ctx.at(
            body_span,
            format!("mission: body = \"{}\": unknown body (known: {})", truncate(&body_name), known.join(", ")),
        );
        e.field = Some("mission.body".into());
        e.value = Some(truncate(&body_name));
        return Err(e);
    };
    let body = if rotation { body } else { body.without_rotation() };
    let body = with_gravity(&mut ctx, m.gravity.as_ref(), body)?;
    let body = with_ground(&mut ctx, m.ground.as_ref(), body)?;
    let mission = build_mission(&mut ctx, m, body)?;
    mission.validate().map_err(|e| ctx.mission_error(&e))?;
    mission.check_restarts(&vehicle).map_err(|e| ctx.vehicle_error(&e))?;
    Ok(VehicleFile { vehicle, mission, body_name, rotation, custom_body })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::Guidance;
    use approx::assert_relative_eq;

    #[test]
    fn the_embedded_zmap_loads() {
        let f = load_str(ZMAP_TOML).unwrap();
        assert_eq!(f.body_name, "kerbin-seed");
        assert!(!f.mission.drag);
        assert_relative_eq!(f.vehicle.lift_off_mass(), 20_980.0, max_relative = 0.01);
        assert_relative_eq!(f.vehicle.payload_kg, 1840.0);
        assert_relative_eq!(f.vehicle.aero.drag_coefficient, 0.52);
        assert_relative_eq!(f.vehicle.aero.reference_area_m2, std::f64::consts::PI * 5.14 * 5.14 / 4.0);
        assert_eq!(f.mission.guidance, Guidance::Exponential(crate::guidance::Exponential { tau_s: 170.0 }));
    }

    #[test]
    fn errors_carry_place_value_and_position() {
        let text = "[aero]\ndrag_coefficient = 0.5\ndiameter_m = 1.0\n[[stage]]\nname = \"core\"\ndry_mass_kg = 100.0\npropellant_kg = -5.0\nengines = [{ mass_flow_kg_s = 1.0, isp_sl_s = 200.0, isp_vac_s = 250.0 }]\n";
        let e = load_str(text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 7, column 17: stage 1 \"core\": propellant_kg = -5: must be a positive finite number"
        );
        let e = load_str("[aero]\ndrag_coefficient = 0.5\ndiameter_m = 1.0\nfoo = 1\n").unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("unknown field `foo`"), "{e}");
    }

    #[test]
    fn line_col_counts_characters() {
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("é\nx", 3), (2, 1));
    }

    #[test]
    fn the_guidance_tables_take_the_registered_laws_keys_each_once() {
        use crate::guidance::Upper;
        let fields = law_table::fields_of_type("RawGuidance").unwrap();
        assert_eq!(fields[0], "program");
        let mut kinds = std::collections::HashMap::new();
        for g in Guidance::registered() {
            for k in g.law().keys() {
                assert_eq!(fields.iter().filter(|f| **f == k.name).count(), 1, "{}", k.name);
                // The parser types a key's value by its declared kind: laws
                // that share a key share its kind.
                assert_eq!(*kinds.entry(k.name).or_insert(k.kind), k.kind, "{} has two kinds", k.name);
            }
        }
        let fields = law_table::fields_of_type("RawUpper").unwrap();
        assert_eq!(fields, ["mode", "engage_altitude_m", "cycle_s", "cycle_fraction", "coast", "cutoff_s"]);
        kinds.clear();
        for u in Upper::registered() {
            for k in u.law().keys() {
                assert!(fields.contains(&k.name), "{}", k.name);
                assert_eq!(*kinds.entry(k.name).or_insert(k.kind), k.kind, "{} has two kinds", k.name);
            }
        }
    }
}
