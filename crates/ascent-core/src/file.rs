//! The vehicle file format (TOML): raw serde types, and their validation
//! into [`Vehicle`] and [`Mission`].
//!
//! The core never opens files: [`load_str`] takes the text. Every key
//! carries its unit; unknown keys are errors. Errors name the table, field
//! and value, with the line and column of the value.
//!
//! See `README.md` ("The vehicle file") for the format with an example.

use crate::atmosphere::Atmosphere;
use crate::body::{Body, G0, PRESETS};
use crate::check::truncate;
pub use crate::check::{echo, fmt_num, MAX_ECHO_CHARS};
use crate::guidance::{Exponential, GravityTurn, PitchTable, ThrottleProfile};
use crate::mission::{
    ClosedLoop, Cutoff, Guidance, KickTrigger, LaunchDirection, LaunchSite, Mission, TableAxis, Target,
};
use crate::mission::{MissionError, Problem, MAX_PITCH_TABLE_POINTS};
use crate::mission::{Targeting, ThrottleLimits, Upper};
use crate::sequence::{
    BucketWindow, CutoffAt, EngineCutoff, Jettison, JettisonAt, Sequence, StageEvents, ThrottleBucket, MAX_JETTISONS,
    MAX_PROFILE_POINTS,
};
use crate::vehicle::{
    stage_place, Aero, DragTable, Engine, Field, Place, Stage, Vehicle, VehicleError, MAX_DRAG_TABLE_POINTS, MAX_STAGES,
};
use serde::Deserialize;
use std::collections::HashMap;
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// Seed 000's Z-MAP Satellite Launch Kit (`vehicles/zmap.toml`), embedded.
pub const ZMAP_TOML: &str = include_str!("../vehicles/zmap.toml");

/// A bad vehicle file: where, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadError {
    /// 1-based line of the offending value, when known.
    pub line: Option<usize>,
    /// 1-based column of the offending value, when known.
    pub column: Option<usize>,
    /// The file key path of the offending value as the user wrote it
    /// (`stage[1].engines[0].isp_vac_s`, `aero.diameter_m`; 0-based indices), when known.
    pub field: Option<String>,
    /// The offending value as text (as written, cut by [`echo`]), when known.
    pub value: Option<String>,
    /// What is wrong, naming the table, field and value.
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column {c}: {}", self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for LoadError {}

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

/// The name a file's own `[body]` is reported under: as written, or marked
/// as the file's when it is a built-in body's name (`kerbin (this file's)`).
pub fn custom_body_name(written: &str) -> String {
    if Body::is_preset_name(written) {
        format!("{written} (this file's)")
    } else {
        written.to_string()
    }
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: Option<String>,
    aero: Option<RawAero>,
    payload: Option<RawPayload>,
    stage: Option<Vec<Spanned<RawStage>>>,
    mission: Option<RawMission>,
    body: Option<Spanned<RawBody>>,
    jettison: Option<Vec<Spanned<RawJettison>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJettison {
    name: Option<String>,
    mass_kg: Option<Spanned<f64>>,
    stage: Option<Spanned<String>>,
    at: Option<Spanned<RawAt>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAt {
    time_s: Option<Spanned<f64>>,
    altitude_m: Option<Spanned<f64>>,
    dynamic_pressure_pa: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBucket {
    level: Option<Spanned<f64>>,
    from_q_pa: Option<Spanned<f64>>,
    to_q_pa: Option<Spanned<f64>>,
    from_s: Option<Spanned<f64>>,
    to_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCutoff {
    time_s: Option<Spanned<f64>>,
    acceleration_g: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAero {
    drag_coefficient: Option<Spanned<f64>>,
    /// Points [mach, drag_coefficient], Mach strictly increasing.
    drag_coefficient_table: Option<Spanned<Vec<Spanned<Vec<f64>>>>>,
    diameter_m: Option<Spanned<f64>>,
    reference_area_m2: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPayload {
    mass_kg: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStage {
    name: Option<String>,
    #[serde(default)]
    burns_with_next: bool,
    dry_mass_kg: Option<Spanned<f64>>,
    propellant_kg: Option<Spanned<f64>>,
    wet_mass_kg: Option<Spanned<f64>>,
    engines: Option<Vec<Spanned<RawEngine>>>,
    coast_before_s: Option<Spanned<f64>>,
    throttle: Option<Spanned<Vec<Vec<f64>>>>,
    throttle_bucket: Option<Spanned<RawBucket>>,
    ignitions: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEngine {
    count: Option<Spanned<i64>>,
    mass_flow_kg_s: Option<Spanned<f64>>,
    thrust_vac_n: Option<Spanned<f64>>,
    isp_sl_s: Option<Spanned<f64>>,
    isp_vac_s: Option<Spanned<f64>>,
    exhaust_velocity_sl_m_s: Option<Spanned<f64>>,
    exhaust_velocity_vac_m_s: Option<Spanned<f64>>,
    cutoff: Option<Spanned<RawCutoff>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMission {
    body: Option<Spanned<String>>,
    rotation: Option<bool>,
    drag: Option<bool>,
    cutoff: Option<Spanned<String>>,
    target: Option<RawTarget>,
    launch: Option<RawLaunch>,
    guidance: Option<Spanned<RawGuidance>>,
    throttle: Option<RawThrottle>,
    upper: Option<RawUpper>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUpper {
    mode: Spanned<String>,
    engage_altitude_m: Option<Spanned<f64>>,
    cycle_s: Option<Spanned<f64>>,
    coast: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTarget {
    apoapsis_m: Option<Spanned<f64>>,
    periapsis_m: Option<Spanned<f64>>,
    altitude_m: Option<Spanned<f64>>,
    inclination_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLaunch {
    latitude_deg: Option<Spanned<f64>>,
    altitude_m: Option<Spanned<f64>>,
    azimuth_deg: Option<Spanned<f64>>,
    direction: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGuidance {
    program: Spanned<String>,
    tau_s: Option<Spanned<f64>>,
    kick_speed_m_s: Option<Spanned<f64>>,
    kick_altitude_m: Option<Spanned<f64>>,
    kick_angle_deg: Option<Spanned<f64>>,
    by: Option<Spanned<String>>,
    points: Option<Spanned<Vec<Vec<f64>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawThrottle {
    max_acceleration_g: Option<Spanned<f64>>,
    max_dynamic_pressure_pa: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    name: Spanned<String>,
    gm_m3_s2: Spanned<f64>,
    radius_m: Spanned<f64>,
    rotation_period_s: Option<Spanned<f64>>,
    atmosphere: Option<RawAtmosphere>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAtmosphere {
    /// `exponential` (the default), `us1976` or `kerbin-ksp`.
    model: Option<Spanned<String>>,
    density_kg_m3: Option<Spanned<f64>>,
    pressure_pa: Option<Spanned<f64>>,
    scale_height_m: Option<Spanned<f64>>,
    top_m: Option<Spanned<f64>>,
}

/// Where a value of the validated model came from in the file: the key the
/// user wrote, its span and value, and how to show a limit in its unit.
struct Src {
    span: Range<usize>,
    /// The key as written (`diameter_m` where the model has `reference_area_m2`).
    key: &'static str,
    /// The value as written; `None` for a table (a stage, the points).
    value: Option<f64>,
    /// A limit in the model's unit, converted to the key's unit.
    to_user: Box<dyn Fn(f64) -> f64>,
    /// `wet_mass_kg` stands for the propellant: the dry mass it is measured from.
    wet_over_dry: Option<f64>,
}

struct Ctx<'a> {
    text: &'a str,
    /// File key path of each model value (as `VehicleError::field` and
    /// `MissionError::field` name it) → where the user wrote it.
    srcs: HashMap<String, Src>,
}

fn same(x: f64) -> f64 {
    x
}

impl Ctx<'_> {
    fn at(&self, span: Option<Range<usize>>, message: String) -> LoadError {
        let (line, column) = match span {
            Some(s) => {
                let (l, c) = line_col(self.text, s.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        LoadError { line, column, field: None, value: None, message }
    }

    /// An error at the key path `field` (with the value's text when it has one).
    fn at_field(&self, field: &str, message: String) -> LoadError {
        let src = self.srcs.get(field);
        let mut e = self.at(src.map(|s| s.span.clone()), message);
        e.field = Some(field.to_string());
        if let Some(s) = src.filter(|s| s.value.is_some()) {
            e.value = self.text.get(s.span.clone()).map(|t| truncate(t.trim()));
        }
        e
    }

    /// Remember that the model value at `path` is the file's `key`.
    fn note(&mut self, path: String, key: &'static str, v: &Spanned<f64>) {
        self.note_as(path, key, v, Box::new(same));
    }

    fn note_as(&mut self, path: String, key: &'static str, v: &Spanned<f64>, to_user: Box<dyn Fn(f64) -> f64>) {
        let src = Src { span: v.span(), key, value: Some(*v.get_ref()), to_user, wet_over_dry: None };
        self.srcs.insert(path, src);
    }

    fn note_table(&mut self, path: String, key: &'static str, span: Range<usize>) {
        self.srcs.insert(path, Src { span, key, value: None, to_user: Box::new(same), wet_over_dry: None });
    }

    /// The file's message for `problem` with `value` at the model key path
    /// `path` (`table.key`), in the words and unit the user wrote.
    fn value_error(&self, path: &str, place: &str, value: f64, problem: &Problem, period: bool) -> LoadError {
        let model_key = path.rsplit('.').next().unwrap_or(path);
        let Some(src) = self.srcs.get(path) else {
            return self.at(None, format!("{place}: {model_key} = {}: {}", fmt_num(value), problem.text(&same)));
        };
        let shown = src.value.unwrap_or(value);
        let reason = match (src.wet_over_dry, problem) {
            (Some(dry), Problem::NotPositive) if shown.is_finite() && shown > 0.0 => {
                format!("must exceed dry_mass_kg = {} (the stage needs propellant)", fmt_num(dry))
            }
            _ if period => problem.text_for_period(),
            _ => problem.text(&*src.to_user),
        };
        let user_path = match path.rsplit_once('.') {
            Some((table, _)) => format!("{table}.{}", src.key),
            None => src.key.to_string(),
        };
        let mut e = self.at_field(path, format!("{place}: {} = {}: {reason}", src.key, fmt_num(shown)));
        e.field = Some(user_path);
        e
    }

    fn vehicle_error(&self, e: &VehicleError) -> LoadError {
        let path = e.field();
        match e {
            VehicleError::Value { place, value, problem, .. } => match &path {
                Some(p) => self.value_error(p, &place.to_string(), *value, problem, false),
                None => self.at(None, e.to_string()),
            },
            VehicleError::TooManyStages { .. } => {
                let mut l = self.at_field(&format!("stage[{MAX_STAGES}]"), e.to_string());
                l.field = Some("stage".into());
                l
            }
            VehicleError::SeaLevelAboveVacuum { place, .. } => {
                let p = format!("{}.exhaust_velocity_sl_m_s", place.path().unwrap_or_default());
                let mut l = self.at_field(&p, e.to_string());
                l.field = self.user_path(&p);
                l
            }
            _ => match &path {
                Some(p) => self.at_field(p, e.to_string()),
                None => self.at(None, e.to_string()),
            },
        }
    }

    /// The model key path `p` with its last key as the user wrote it.
    fn user_path(&self, p: &str) -> Option<String> {
        let key = self.srcs.get(p).map_or_else(|| p.rsplit('.').next().unwrap_or(p), |s| s.key);
        Some(match p.rsplit_once('.') {
            Some((table, _)) => format!("{table}.{key}"),
            None => key.to_string(),
        })
    }

    fn mission_error(&self, e: &MissionError) -> LoadError {
        let Some(path) = e.field() else {
            return self.at(None, format!("mission: {e}"));
        };
        match e {
            MissionError::OutOfRange { value, problem, field } => {
                let table = path.rsplit_once('.').map_or("mission", |(t, _)| t);
                self.value_error(&path, table, *value, problem, *field == "body.rotation_rate_rad_s")
            }
            MissionError::BadPoint { index, reason } => {
                let mut l =
                    self.at_field("mission.guidance.points", format!("mission.guidance: points[{index}]: {reason}"));
                l.field = Some(path);
                l
            }
            MissionError::BadTable(reason) => {
                self.at_field("mission.guidance.points", format!("mission.guidance: points: {reason}"))
            }
        }
    }
}

/// 1-based line and column (in characters) of byte offset `pos` in `text`.
pub fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(text.len());
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The parser's message, with the `key = value` it concerns when the line
/// has one (and that key and value, for [`LoadError`]). Echoed keys and
/// values are cut ([`echo`]).
fn parse_message(text: &str, e: &toml::de::Error) -> (String, Option<String>, Option<String>) {
    let msg = e
        .message()
        .trim()
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected a whole number");
    // The parser quotes names in backticks (`unknown field `…``): cut long ones.
    let msg: String = msg
        .split('`')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { truncate(part) } else { part.to_string() })
        .collect::<Vec<_>>()
        .join("`");
    let Some(span) = e.span() else {
        return (msg, None, None);
    };
    let mut pos = span.start.min(text.len());
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = text[start..end].trim();
    match line.split_once('=') {
        Some((key, value)) if !key.trim().is_empty() && !key.contains('[') && !key.contains('{') => {
            let key = truncate(key.trim());
            let value = truncate(value.trim());
            (format!("{key} = {value}: {msg}"), Some(key), Some(value))
        }
        _ => (msg, None, None),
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
pub fn load_str(text: &str) -> Result<VehicleFile, LoadError> {
    let mut ctx = Ctx { text, srcs: HashMap::new() };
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
        drag: None,
        cutoff: None,
        target: None,
        launch: None,
        guidance: None,
        throttle: None,
        upper: None,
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
    let mission = build_mission(&mut ctx, m, body)?;
    mission.validate().map_err(|e| ctx.mission_error(&e))?;
    Ok(VehicleFile { vehicle, mission, body_name, rotation, custom_body })
}

fn parse_error(ctx: &Ctx, text: &str, e: &toml::de::Error) -> LoadError {
    let (message, key, value) = parse_message(text, e);
    let mut l = ctx.at(e.span(), message);
    l.field = key;
    l.value = value;
    l
}

/// A stage's `place` for structural messages, and its file path.
fn stage_of(i: usize, s: &RawStage) -> (String, String) {
    (stage_place(i, &stage_name(i, s)), format!("stage[{i}]"))
}

fn stage_name(i: usize, s: &RawStage) -> String {
    s.name.clone().unwrap_or_else(|| format!("stage {}", i + 1))
}

fn build_vehicle(ctx: &mut Ctx, raw: &RawFile) -> Result<Vehicle, LoadError> {
    let name = raw.name.clone().unwrap_or_else(|| "unnamed vehicle".into());
    let Some(aero) = &raw.aero else {
        return Err(ctx.at(None, "missing table [aero] (drag_coefficient and diameter_m or reference_area_m2)".into()));
    };
    let (drag_coefficient, drag_table) = aero_drag(ctx, aero)?;
    let area = match (&aero.diameter_m, &aero.reference_area_m2) {
        (Some(d), None) => {
            ctx.note_as(
                "aero.reference_area_m2".into(),
                "diameter_m",
                d,
                Box::new(|a: f64| (4.0 * a / std::f64::consts::PI).sqrt()),
            );
            let d = *d.get_ref();
            // A file's vehicle has a size (a zero area is the library's way
            // to fly without drag; a file says `drag = false`): the same
            // error as the validator's, for a value it would accept.
            if !(d.is_finite() && d > 0.0) {
                return Err(ctx.vehicle_error(&not_positive_area(d)));
            }
            std::f64::consts::PI * d * d / 4.0 // S0-7
        }
        (None, Some(a)) => {
            ctx.note("aero.reference_area_m2".into(), "reference_area_m2", a);
            let a = *a.get_ref();
            if !(a.is_finite() && a > 0.0) {
                return Err(ctx.vehicle_error(&not_positive_area(a)));
            }
            a
        }
        (Some(d), Some(_)) => {
            return Err(ctx.at(Some(d.span()), "aero: give diameter_m or reference_area_m2, not both".into()))
        }
        (None, None) => return Err(ctx.at(None, "aero: missing diameter_m or reference_area_m2".into())),
    };
    let payload = match &raw.payload {
        Some(p) => {
            ctx.note("payload.mass_kg".into(), "mass_kg", &p.mass_kg);
            *p.mass_kg.get_ref()
        }
        None => 0.0,
    };
    let raw_stages = raw.stage.as_deref().unwrap_or(&[]);
    let n = raw_stages.len();
    let mut stages = Vec::with_capacity(n.min(MAX_STAGES + 1));
    let mut stage_events = Vec::with_capacity(n.min(MAX_STAGES + 1));
    for (i, sp) in raw_stages.iter().enumerate() {
        let s = sp.get_ref();
        let (place, path) = stage_of(i, s);
        ctx.note_table(path.clone(), "stage", sp.span());
        ctx.note_table(format!("{path}.engines"), "engines", sp.span());
        ctx.note_table(format!("{path}.burns_with_next"), "burns_with_next", sp.span());
        if i >= MAX_STAGES {
            // The validator refuses the count; the rest need not be built.
            stages.push(Stage {
                name: stage_name(i, s),
                dry_mass_kg: 1.0,
                propellant_kg: 1.0,
                engines: Vec::new(),
                burns_with_next: false,
                ignitions: None,
            });
            break;
        }
        let here = Some(sp.span());
        let Some(dry) = &s.dry_mass_kg else {
            return Err(ctx.at(here, format!("{place}: missing dry_mass_kg")));
        };
        ctx.note(format!("{path}.dry_mass_kg"), "dry_mass_kg", dry);
        let dry_kg = *dry.get_ref();
        let prop_kg = match (&s.propellant_kg, &s.wet_mass_kg) {
            (Some(p), None) => {
                ctx.note(format!("{path}.propellant_kg"), "propellant_kg", p);
                *p.get_ref()
            }
            (None, Some(w)) => {
                let dry_shown = if dry_kg.is_finite() { dry_kg } else { 0.0 };
                ctx.note_as(format!("{path}.propellant_kg"), "wet_mass_kg", w, Box::new(move |x| x + dry_shown));
                if let Some(src) = ctx.srcs.get_mut(&format!("{path}.propellant_kg")) {
                    src.wet_over_dry = Some(dry_kg);
                }
                *w.get_ref() - dry_kg
            }
            (Some(p), Some(_)) => {
                return Err(ctx.at(Some(p.span()), format!("{place}: give propellant_kg or wet_mass_kg, not both")))
            }
            (None, None) => return Err(ctx.at(here, format!("{place}: missing propellant_kg (or wet_mass_kg)"))),
        };
        let raw_engines = s.engines.as_deref().unwrap_or(&[]);
        let mut engines = Vec::with_capacity(raw_engines.len());
        for (j, ep) in raw_engines.iter().enumerate() {
            let eplace = Place::Engine { stage: i, name: stage_name(i, s), engine: j };
            engines.push(build_engine(ctx, ep, &eplace)?);
        }
        stage_events.push(build_stage_events(ctx, i, s)?);
        let ignitions = match &s.ignitions {
            None => None,
            Some(n) => {
                let value = *n.get_ref();
                let key = format!("{path}.ignitions");
                ctx.srcs.insert(
                    key.clone(),
                    Src {
                        span: n.span(),
                        key: "ignitions",
                        value: Some(value as f64),
                        to_user: Box::new(same),
                        wet_over_dry: None,
                    },
                );
                if !(1..=i64::from(MAX_IGNITIONS)).contains(&value) {
                    let mut e = ctx.at_field(
                        &key,
                        format!("{place}: ignitions = {value}: must be a whole number from 1 to {MAX_IGNITIONS}"),
                    );
                    e.field = Some(key);
                    return Err(e);
                }
                u32::try_from(value).ok()
            }
        };
        stages.push(Stage {
            name: stage_name(i, s),
            dry_mass_kg: dry_kg,
            propellant_kg: prop_kg,
            engines,
            burns_with_next: s.burns_with_next,
            ignitions,
        });
    }
    let jettisons = build_jettisons(ctx, raw, &stages)?;
    if stage_events.iter().all(StageEvents::is_default) {
        stage_events.clear();
    }
    Ok(Vehicle {
        name,
        stages,
        payload_kg: payload,
        aero: Aero { drag_coefficient, reference_area_m2: area, drag_coefficient_table: drag_table },
        sequence: Sequence { jettisons, stages: stage_events },
    })
}

/// An error at `span` with its field path and value (for the file's own grammar).
fn grammar_error(ctx: &Ctx, span: Range<usize>, field: String, value: Option<String>, message: String) -> LoadError {
    let mut e = ctx.at(Some(span), message);
    e.field = Some(field);
    e.value = value;
    e
}

/// A stage's events: `coast_before_s`, `throttle`, `throttle_bucket`, and its
/// engines' `cutoff`s.
fn build_stage_events(ctx: &mut Ctx, i: usize, s: &RawStage) -> Result<StageEvents, LoadError> {
    let (place, path) = stage_of(i, s);
    let mut ev = StageEvents::default();
    if let Some(c) = &s.coast_before_s {
        ctx.note(format!("{path}.coast_before_s"), "coast_before_s", c);
        ev.coast_before_s = *c.get_ref();
    }
    if let Some(t) = &s.throttle {
        ctx.note_table(format!("{path}.throttle"), "throttle", t.span());
        let mut points = Vec::with_capacity(t.get_ref().len().min(MAX_PROFILE_POINTS + 1));
        for (k, p) in t.get_ref().iter().enumerate() {
            if p.len() != 2 {
                return Err(grammar_error(
                    ctx,
                    t.span(),
                    format!("{path}.throttle"),
                    None,
                    format!("{place}: throttle: point {k} must be a pair [t_s, level]"),
                ));
            }
            points.push((p[0], p[1]));
        }
        ev.throttle = Some(ThrottleProfile { points });
    }
    if let Some(b) = &s.throttle_bucket {
        let bpath = format!("{path}.throttle_bucket");
        let raw = b.get_ref();
        let Some(level) = &raw.level else {
            return Err(grammar_error(
                ctx,
                b.span(),
                format!("{bpath}.level"),
                None,
                format!("{place}: throttle_bucket: missing level (the throttle in the bucket, in (0, 1])"),
            ));
        };
        ctx.note(format!("{bpath}.level"), "level", level);
        let window = match (&raw.from_q_pa, &raw.to_q_pa, &raw.from_s, &raw.to_s) {
            (Some(f), to, None, None) => {
                ctx.note(format!("{bpath}.from_q_pa"), "from_q_pa", f);
                let to_pa = match to {
                    Some(t) => {
                        ctx.note(format!("{bpath}.to_q_pa"), "to_q_pa", t);
                        *t.get_ref()
                    }
                    None => {
                        ctx.note(format!("{bpath}.to_q_pa"), "from_q_pa", f);
                        *f.get_ref()
                    }
                };
                BucketWindow::DynamicPressure { from_pa: *f.get_ref(), to_pa }
            }
            (None, None, Some(f), Some(t)) => {
                ctx.note(format!("{bpath}.from_s"), "from_s", f);
                ctx.note(format!("{bpath}.to_s"), "to_s", t);
                BucketWindow::Time { from_s: *f.get_ref(), to_s: *t.get_ref() }
            }
            _ => {
                return Err(grammar_error(
                    ctx,
                    b.span(),
                    bpath,
                    None,
                    format!("{place}: throttle_bucket: give from_q_pa (and to_q_pa), or from_s and to_s"),
                ))
            }
        };
        ev.bucket = Some(ThrottleBucket { level: *level.get_ref(), window });
    }
    for (j, ep) in s.engines.as_deref().unwrap_or(&[]).iter().enumerate() {
        let Some(c) = &ep.get_ref().cutoff else {
            continue;
        };
        let cpath = format!("{path}.engines[{j}].cutoff");
        let at = match (&c.get_ref().time_s, &c.get_ref().acceleration_g) {
            (Some(t), None) => {
                ctx.note(format!("{cpath}.time_s"), "time_s", t);
                CutoffAt::Time(*t.get_ref())
            }
            (None, Some(a)) => {
                ctx.note(format!("{cpath}.acceleration_g"), "acceleration_g", a);
                CutoffAt::AccelerationG(*a.get_ref())
            }
            _ => {
                return Err(grammar_error(
                    ctx,
                    c.span(),
                    cpath,
                    None,
                    format!("{place}: engine {}: cutoff: give time_s or acceleration_g (one of them)", j + 1),
                ))
            }
        };
        ev.cutoffs.push(EngineCutoff { engine: j, at });
    }
    Ok(ev)
}

/// The `[[jettison]]` tables, their carrying stage found by name.
fn build_jettisons(ctx: &mut Ctx, raw: &RawFile, stages: &[Stage]) -> Result<Vec<Jettison>, LoadError> {
    let raw_j = raw.jettison.as_deref().unwrap_or(&[]);
    let mut out = Vec::with_capacity(raw_j.len().min(MAX_JETTISONS + 1));
    for (k, jp) in raw_j.iter().enumerate() {
        let j = jp.get_ref();
        let name = j.name.clone().unwrap_or_else(|| format!("jettison {}", k + 1));
        let place = Place::Jettison { index: k, name: name.clone() };
        let path = format!("jettison[{k}]");
        let Some(mass) = &j.mass_kg else {
            return Err(grammar_error(
                ctx,
                jp.span(),
                format!("{path}.mass_kg"),
                None,
                format!("{place}: missing mass_kg"),
            ));
        };
        ctx.note(format!("{path}.mass_kg"), "mass_kg", mass);
        let stage = match &j.stage {
            None => stages.len().saturating_sub(1),
            Some(sn) => match stages.iter().position(|s| s.name == *sn.get_ref()) {
                Some(i) => i,
                None => {
                    let names: Vec<String> = stages.iter().map(|s| format!("\"{}\"", truncate(&s.name))).collect();
                    return Err(grammar_error(
                        ctx,
                        sn.span(),
                        format!("{path}.stage"),
                        Some(truncate(sn.get_ref())),
                        format!(
                            "{place}: stage = \"{}\": no stage of that name (the stages: {})",
                            truncate(sn.get_ref()),
                            names.join(", ")
                        ),
                    ));
                }
            },
        };
        let apath = format!("{path}.at");
        let missing = |ctx: &Ctx, span: Range<usize>| {
            grammar_error(
                ctx,
                span,
                apath.clone(),
                None,
                format!("{place}: give at = {{ time_s = … }}, {{ altitude_m = … }} or {{ dynamic_pressure_pa = … }} (one of them)"),
            )
        };
        let Some(at) = &j.at else {
            return Err(missing(ctx, jp.span()));
        };
        let a = at.get_ref();
        let at = match (&a.time_s, &a.altitude_m, &a.dynamic_pressure_pa) {
            (Some(t), None, None) => {
                ctx.note(format!("{apath}.time_s"), "time_s", t);
                JettisonAt::Time(*t.get_ref())
            }
            (None, Some(h), None) => {
                ctx.note(format!("{apath}.altitude_m"), "altitude_m", h);
                JettisonAt::Altitude(*h.get_ref())
            }
            (None, None, Some(q)) => {
                ctx.note(format!("{apath}.dynamic_pressure_pa"), "dynamic_pressure_pa", q);
                JettisonAt::DynamicPressureBelow(*q.get_ref())
            }
            _ => return Err(missing(ctx, at.span())),
        };
        out.push(Jettison { name, mass_kg: *mass.get_ref(), stage, at });
        if out.len() > MAX_JETTISONS {
            break;
        }
    }
    Ok(out)
}

/// The `[aero]` drag: `drag_coefficient` (one number) or
/// `drag_coefficient_table` (points [mach, C_d]); with a table, the constant
/// the estimators use is its largest C_d.
fn aero_drag(ctx: &mut Ctx, aero: &RawAero) -> Result<(f64, DragTable), LoadError> {
    match (&aero.drag_coefficient, &aero.drag_coefficient_table) {
        (Some(cd), None) => {
            ctx.note("aero.drag_coefficient".into(), "drag_coefficient", cd);
            Ok((*cd.get_ref(), DragTable::NONE))
        }
        (Some(cd), Some(_)) => {
            let mut e =
                ctx.at(Some(cd.span()), "aero: give drag_coefficient or drag_coefficient_table, not both".into());
            e.field = Some("aero.drag_coefficient".into());
            Err(e)
        }
        (None, None) => {
            let mut e = ctx.at(None, "aero: missing drag_coefficient (or drag_coefficient_table)".into());
            e.field = Some("aero.drag_coefficient".into());
            Err(e)
        }
        (None, Some(table)) => {
            ctx.note_table("aero.drag_coefficient_table".into(), "drag_coefficient_table", table.span());
            let mut points = Vec::with_capacity(table.get_ref().len().min(MAX_DRAG_TABLE_POINTS + 1));
            for (i, p) in table.get_ref().iter().enumerate() {
                let path = format!("aero.drag_coefficient_table[{i}]");
                ctx.note_table(path.clone(), "drag_coefficient_table", p.span());
                let text = ctx.text.get(p.span()).map(|t| truncate(t.trim()));
                match p.get_ref().as_slice() {
                    &[mach, cd] => points.push([mach, cd]),
                    _ => {
                        let mut e = ctx.at(
                            Some(p.span()),
                            format!("aero: drag_coefficient_table point {}: give [mach, drag_coefficient]", i + 1),
                        );
                        e.field = Some(path);
                        e.value = text;
                        return Err(e);
                    }
                }
                if points.len() > MAX_DRAG_TABLE_POINTS {
                    break;
                }
            }
            match DragTable::new(&points) {
                Ok(t) => Ok((t.max_drag_coefficient(), t)),
                Err(err) => {
                    let mut e = ctx.vehicle_error(&err);
                    if let Some(src) = err.field().and_then(|f| ctx.srcs.get(&f)) {
                        e.value = ctx.text.get(src.span.clone()).map(|t| truncate(t.trim()));
                    }
                    Err(e)
                }
            }
        }
    }
}

fn not_positive_area(value: f64) -> VehicleError {
    VehicleError::Value { place: Place::Aero, field: Field::ReferenceArea, value, problem: Problem::NotPositive }
}

fn build_engine(ctx: &mut Ctx, ep: &Spanned<RawEngine>, place: &Place) -> Result<Engine, LoadError> {
    let e = ep.get_ref();
    let here = Some(ep.span());
    let path = place.path().unwrap_or_default();
    let count = match &e.count {
        Some(c) => {
            ctx.srcs.insert(
                format!("{path}.count"),
                Src {
                    span: c.span(),
                    key: "count",
                    value: Some(*c.get_ref() as f64),
                    to_user: Box::new(same),
                    wet_over_dry: None,
                },
            );
            // A count beyond u32 cannot reach the validator: give its error here.
            u32::try_from(*c.get_ref())
                .map_err(|_| ctx.vehicle_error(&VehicleError::Count { place: place.clone(), count: *c.get_ref() }))?
        }
        None => 1,
    };
    let (v_sl, v_vac) = match (&e.isp_sl_s, &e.isp_vac_s, &e.exhaust_velocity_sl_m_s, &e.exhaust_velocity_vac_m_s) {
        (Some(sl), Some(vac), None, None) => {
            ctx.note_as(format!("{path}.exhaust_velocity_sl_m_s"), "isp_sl_s", sl, Box::new(|v| v / G0));
            ctx.note_as(format!("{path}.exhaust_velocity_vac_m_s"), "isp_vac_s", vac, Box::new(|v| v / G0));
            (*sl.get_ref() * G0, *vac.get_ref() * G0)
        }
        (None, None, Some(sl), Some(vac)) => {
            ctx.note(format!("{path}.exhaust_velocity_sl_m_s"), "exhaust_velocity_sl_m_s", sl);
            ctx.note(format!("{path}.exhaust_velocity_vac_m_s"), "exhaust_velocity_vac_m_s", vac);
            (*sl.get_ref(), *vac.get_ref())
        }
        _ => {
            return Err(ctx.at(
                here,
                format!("{place}: give isp_sl_s and isp_vac_s (s), or exhaust_velocity_sl_m_s and exhaust_velocity_vac_m_s (m/s)"),
            ))
        }
    };
    let mdot = match (&e.mass_flow_kg_s, &e.thrust_vac_n) {
        (Some(m), None) => {
            ctx.note(format!("{path}.mass_flow_kg_s"), "mass_flow_kg_s", m);
            *m.get_ref()
        }
        (None, Some(t)) => {
            ctx.note_as(format!("{path}.mass_flow_kg_s"), "thrust_vac_n", t, Box::new(move |m| m * v_vac));
            *t.get_ref() / v_vac
        }
        (Some(m), Some(_)) => {
            return Err(ctx.at(Some(m.span()), format!("{place}: give mass_flow_kg_s or thrust_vac_n, not both")))
        }
        (None, None) => return Err(ctx.at(here, format!("{place}: missing mass_flow_kg_s (or thrust_vac_n)"))),
    };
    Ok(Engine { count, mass_flow_kg_s: mdot, exhaust_velocity_sl_m_s: v_sl, exhaust_velocity_vac_m_s: v_vac })
}

fn build_body(ctx: &mut Ctx, sp: &Spanned<RawBody>) -> Result<Body, LoadError> {
    let b = sp.get_ref();
    let name = b.name.get_ref().clone();
    let name_error = |ctx: &Ctx, why: &str| {
        let mut e = ctx.at(Some(b.name.span()), format!("body: name = \"{}\": {why}", truncate(&name)));
        e.field = Some("body.name".into());
        e.value = Some(truncate(&name));
        e
    };
    if name.trim().is_empty() {
        return Err(name_error(ctx, "must not be empty"));
    }
    // A file's own body named like a built-in one keeps flying where the
    // file names it (files that loaded before still load), but under a
    // distinct name, so no output passes it off as the built-in body.
    let name = custom_body_name(&name);
    ctx.note("body.gm_m3_s2".into(), "gm_m3_s2", &b.gm_m3_s2);
    ctx.note("body.radius_m".into(), "radius_m", &b.radius_m);
    let rotation = match &b.rotation_period_s {
        Some(p) => {
            ctx.note("body.rotation_rate_rad_s".into(), "rotation_period_s", p);
            let x = *p.get_ref();
            // The file's form of the rate: a period converts only when finite
            // and non-zero (the rate's own bounds are `Body::validate`'s).
            if !x.is_finite() || x == 0.0 {
                let mut e = ctx.at(
                    Some(p.span()),
                    format!(
                        "body: rotation_period_s = {}: must be finite and non-zero (negative for retrograde)",
                        fmt_num(x)
                    ),
                );
                e.field = Some("body.rotation_period_s".into());
                e.value = Some(fmt_num(x));
                return Err(e);
            }
            2.0 * std::f64::consts::PI / x
        }
        None => 0.0,
    };
    let atmosphere = match &b.atmosphere {
        None => Atmosphere::Vacuum,
        Some(a) => build_atmosphere(ctx, a)?,
    };
    Ok(Body {
        name,
        mu_m3_s2: *b.gm_m3_s2.get_ref(),
        radius_m: *b.radius_m.get_ref(),
        rotation_rate_rad_s: rotation,
        atmosphere,
    })
}

/// A `[body]`'s `atmosphere`: the exponential model from its four numbers
/// (the default, as before), or a named model (`us1976` with an optional
/// `top_m`, `kerbin-ksp`).
fn build_atmosphere(ctx: &mut Ctx, a: &RawAtmosphere) -> Result<Atmosphere, LoadError> {
    let model = a.model.as_ref().map_or("exponential", |m| m.get_ref().as_str());
    let model_span = a.model.as_ref().map(|m| m.span());
    let numbers = [
        ("density_kg_m3", &a.density_kg_m3),
        ("pressure_pa", &a.pressure_pa),
        ("scale_height_m", &a.scale_height_m),
        ("top_m", &a.top_m),
    ];
    // A key the model does not take is an error at that key.
    let refuse = |ctx: &Ctx, allowed: &[&str]| -> Result<(), LoadError> {
        for (key, v) in numbers.iter() {
            if let Some(v) = v.as_ref().filter(|_| !allowed.contains(key)) {
                let mut e =
                    ctx.at(Some(v.span()), format!("body.atmosphere: {key}: not a parameter of model = \"{model}\""));
                e.field = Some(format!("body.atmosphere.{key}"));
                e.value = Some(fmt_num(*v.get_ref()));
                return Err(e);
            }
        }
        Ok(())
    };
    match model {
        "exponential" => {
            let mut get = |key: &'static str, v: &Option<Spanned<f64>>| match v {
                Some(v) => {
                    ctx.note(format!("body.atmosphere.{key}"), key, v);
                    Ok(*v.get_ref())
                }
                None => {
                    let mut e = ctx.at(
                        None,
                        format!("body.atmosphere: missing {key} (an exponential atmosphere gives density_kg_m3, pressure_pa, scale_height_m and top_m)"),
                    );
                    e.field = Some(format!("body.atmosphere.{key}"));
                    Err(e)
                }
            };
            Ok(Atmosphere::Exponential {
                surface_density_kg_m3: get("density_kg_m3", &a.density_kg_m3)?,
                surface_pressure_pa: get("pressure_pa", &a.pressure_pa)?,
                scale_height_m: get("scale_height_m", &a.scale_height_m)?,
                top_altitude_m: get("top_m", &a.top_m)?,
            })
        }
        "us1976" => {
            refuse(ctx, &["top_m"])?;
            let top = match &a.top_m {
                Some(t) => {
                    ctx.note("body.atmosphere.top_m".into(), "top_m", t);
                    *t.get_ref()
                }
                None => crate::atmosphere::US76_DEFAULT_TOP_M,
            };
            Ok(Atmosphere::Us1976 { top_altitude_m: top, density_factor: 1.0 })
        }
        "kerbin-ksp" => {
            refuse(ctx, &[])?;
            Ok(Atmosphere::KERBIN_KSP)
        }
        other => {
            let mut e = ctx.at(
                model_span,
                format!(
                    "body.atmosphere: model = \"{}\": unknown (known: exponential, us1976, kerbin-ksp)",
                    truncate(other)
                ),
            );
            e.field = Some("body.atmosphere.model".into());
            e.value = Some(truncate(other));
            Err(e)
        }
    }
}

fn build_mission(ctx: &mut Ctx, m: &RawMission, body: Body) -> Result<Mission, LoadError> {
    let target = match &m.target {
        None => Target::circular(80_000.0),
        Some(t) => {
            if let Some(a) = &t.altitude_m {
                if t.apoapsis_m.is_some() || t.periapsis_m.is_some() {
                    return Err(ctx.at(
                        Some(a.span()),
                        "mission.target: give altitude_m, or apoapsis_m and periapsis_m, not both".into(),
                    ));
                }
                ctx.note("mission.target.apoapsis_m".into(), "altitude_m", a);
                ctx.note("mission.target.periapsis_m".into(), "altitude_m", a);
                Target::circular(*a.get_ref())
            } else {
                let Some(a) = &t.apoapsis_m else {
                    return Err(ctx.at(None, "mission.target: missing apoapsis_m (or altitude_m)".into()));
                };
                ctx.note("mission.target.apoapsis_m".into(), "apoapsis_m", a);
                let apo = *a.get_ref();
                let peri = match &t.periapsis_m {
                    Some(p) => {
                        ctx.note("mission.target.periapsis_m".into(), "periapsis_m", p);
                        *p.get_ref()
                    }
                    None => {
                        ctx.note("mission.target.periapsis_m".into(), "apoapsis_m", a);
                        apo
                    }
                };
                Target { apoapsis_altitude_m: apo, periapsis_altitude_m: peri }
            }
        }
    };
    let mut targeting = Targeting::default();
    if let Some(i) = m.target.as_ref().and_then(|t| t.inclination_deg.as_ref()) {
        ctx.note("mission.target.inclination_deg".into(), "inclination_deg", i);
        targeting.inclination_rad = Some(i.get_ref().to_radians());
    }
    if let Some(d) = m.launch.as_ref().and_then(|l| l.direction.as_ref()) {
        targeting.direction = parse_direction(d.get_ref()).ok_or_else(|| {
            let mut e = ctx.at(
                Some(d.span()),
                format!(
                    "mission.launch: direction = \"{}\": must be \"northerly\" or \"southerly\"",
                    truncate(d.get_ref())
                ),
            );
            e.field = Some("mission.launch.direction".into());
            e.value = Some(truncate(d.get_ref()));
            e
        })?;
    }
    if let Some(u) = &m.upper {
        targeting.upper = match u.mode.get_ref().as_str() {
            "seed" => {
                if u.coast.is_some() {
                    return Err(
                        ctx.at(Some(u.mode.span()), "mission.upper: coast belongs to mode = \"closed-loop\"".into())
                    );
                }
                if let Some(x) = u.engage_altitude_m.as_ref().or(u.cycle_s.as_ref()) {
                    return Err(ctx.at(
                        Some(x.span()),
                        "mission.upper: engage_altitude_m and cycle_s belong to mode = \"closed-loop\"".into(),
                    ));
                }
                Upper::Seed
            }
            "closed-loop" => {
                let mut c = ClosedLoop::default();
                if let Some(h) = &u.engage_altitude_m {
                    ctx.note("mission.upper.engage_altitude_m".into(), "engage_altitude_m", h);
                    c.engage_altitude_m = Some(*h.get_ref());
                }
                if let Some(t) = &u.cycle_s {
                    ctx.note("mission.upper.cycle_s".into(), "cycle_s", t);
                    c.cycle_s = *t.get_ref();
                }
                c.coast = u.coast.unwrap_or(false);
                Upper::ClosedLoop(c)
            }
            other => {
                let mut e = ctx.at(
                    Some(u.mode.span()),
                    format!("mission.upper: mode = \"{}\": must be \"seed\" or \"closed-loop\"", truncate(other)),
                );
                e.field = Some("mission.upper.mode".into());
                e.value = Some(truncate(other));
                return Err(e);
            }
        };
    }
    let mut launch = LaunchSite::default();
    if let Some(l) = &m.launch {
        if let Some(lat) = &l.latitude_deg {
            ctx.note("mission.launch.latitude_deg".into(), "latitude_deg", lat);
            launch.latitude_rad = lat.get_ref().to_radians();
        }
        if let Some(a) = &l.altitude_m {
            ctx.note("mission.launch.altitude_m".into(), "altitude_m", a);
            launch.altitude_m = *a.get_ref();
        }
        if let Some(a) = &l.azimuth_deg {
            ctx.note("mission.launch.azimuth_deg".into(), "azimuth_deg", a);
            launch.azimuth_rad = a.get_ref().to_radians();
        }
    }
    let guidance = match &m.guidance {
        None => Guidance::default(),
        Some(g) => build_guidance(ctx, g)?,
    };
    let mut throttle = ThrottleLimits::default();
    if let Some(t) = &m.throttle {
        if let Some(a) = &t.max_acceleration_g {
            ctx.note("mission.throttle.max_acceleration_g".into(), "max_acceleration_g", a);
            throttle.max_acceleration_g = Some(*a.get_ref());
        }
        if let Some(q) = &t.max_dynamic_pressure_pa {
            ctx.note("mission.throttle.max_dynamic_pressure_pa".into(), "max_dynamic_pressure_pa", q);
            throttle.max_dynamic_pressure_pa = Some(*q.get_ref());
        }
    }
    let cutoff = match &m.cutoff {
        None => Cutoff::Keplerian,
        Some(c) => parse_cutoff(c.get_ref()).ok_or_else(|| {
            let mut e = ctx.at(
                Some(c.span()),
                format!("mission: cutoff = \"{}\": must be \"keplerian\" or \"flat-field\"", truncate(c.get_ref())),
            );
            e.field = Some("mission.cutoff".into());
            e.value = Some(truncate(c.get_ref()));
            e
        })?,
    };
    Ok(Mission { body, launch, target, guidance, throttle, drag: m.drag.unwrap_or(true), cutoff, targeting })
}

/// Largest `ignitions` a stage may declare (a bound, so the count always fits).
pub const MAX_IGNITIONS: u32 = 1_000_000;

/// A launch direction by name: `northerly` or `southerly`.
pub fn parse_direction(s: &str) -> Option<LaunchDirection> {
    match s {
        "northerly" => Some(LaunchDirection::Northerly),
        "southerly" => Some(LaunchDirection::Southerly),
        _ => None,
    }
}

/// A cut-off rule by name: `keplerian` or `flat-field`.
pub fn parse_cutoff(s: &str) -> Option<Cutoff> {
    match s {
        "keplerian" => Some(Cutoff::Keplerian),
        "flat-field" => Some(Cutoff::FlatField),
        _ => None,
    }
}

fn build_guidance(ctx: &mut Ctx, sp: &Spanned<RawGuidance>) -> Result<Guidance, LoadError> {
    let g = sp.get_ref();
    let program = g.program.get_ref().as_str();
    let place = "mission.guidance";
    let given: [(&str, Option<Range<usize>>); 6] = [
        ("tau_s", g.tau_s.as_ref().map(|s| s.span())),
        ("kick_speed_m_s", g.kick_speed_m_s.as_ref().map(|s| s.span())),
        ("kick_altitude_m", g.kick_altitude_m.as_ref().map(|s| s.span())),
        ("kick_angle_deg", g.kick_angle_deg.as_ref().map(|s| s.span())),
        ("by", g.by.as_ref().map(|s| s.span())),
        ("points", g.points.as_ref().map(|s| s.span())),
    ];
    let only = |ctx: &Ctx, allowed: &[&str]| -> Result<(), LoadError> {
        for (key, span) in given.iter().cloned() {
            if let Some(span) = span {
                if !allowed.contains(&key) {
                    return Err(ctx.at(Some(span), format!("{place}: {key} does not apply to program = \"{program}\"")));
                }
            }
        }
        Ok(())
    };
    match program {
        "exponential" => {
            only(ctx, &["tau_s"])?;
            let tau = match &g.tau_s {
                Some(t) => {
                    ctx.note("mission.guidance.tau_s".into(), "tau_s", t);
                    *t.get_ref()
                }
                None => 170.0,
            };
            Ok(Guidance::Exponential(Exponential { tau_s: tau }))
        }
        "gravity-turn" => {
            only(ctx, &["kick_speed_m_s", "kick_altitude_m", "kick_angle_deg"])?;
            let trigger = match (&g.kick_speed_m_s, &g.kick_altitude_m) {
                (Some(v), None) => {
                    ctx.note("mission.guidance.kick_speed_m_s".into(), "kick_speed_m_s", v);
                    KickTrigger::Speed(*v.get_ref())
                }
                (None, Some(h)) => {
                    ctx.note("mission.guidance.kick_altitude_m".into(), "kick_altitude_m", h);
                    KickTrigger::Altitude(*h.get_ref())
                }
                (Some(v), Some(_)) => {
                    return Err(
                        ctx.at(Some(v.span()), format!("{place}: give kick_speed_m_s or kick_altitude_m, not both"))
                    )
                }
                (None, None) => KickTrigger::Speed(50.0),
            };
            let angle = match &g.kick_angle_deg {
                Some(a) => {
                    ctx.note("mission.guidance.kick_angle_deg".into(), "kick_angle_deg", a);
                    a.get_ref().to_radians()
                }
                None => 5f64.to_radians(),
            };
            Ok(Guidance::GravityTurn(GravityTurn { trigger, kick_angle_rad: angle }))
        }
        "pitch-table" => {
            only(ctx, &["by", "points"])?;
            let axis = match &g.by {
                None => TableAxis::Time,
                Some(b) => match b.get_ref().as_str() {
                    "time" => TableAxis::Time,
                    "altitude" => TableAxis::Altitude,
                    other => {
                        return Err(ctx.at(
                            Some(b.span()),
                            format!("{place}: by = \"{}\": must be \"time\" or \"altitude\"", truncate(other)),
                        ))
                    }
                },
            };
            let Some(pts) = &g.points else {
                return Err(ctx.at(Some(sp.span()), format!("{place}: missing points = [[x, pitch_deg], …]")));
            };
            ctx.note_table("mission.guidance.points".into(), "points", pts.span());
            let mut points = Vec::with_capacity(pts.get_ref().len().min(MAX_PITCH_TABLE_POINTS + 1));
            for (i, p) in pts.get_ref().iter().enumerate() {
                if p.len() != 2 {
                    return Err(ctx.at(
                        Some(pts.span()),
                        format!("{place}: points[{i}] must be a pair of finite numbers [x, pitch_deg]"),
                    ));
                }
                points.push((p[0], p[1].to_radians()));
            }
            Ok(Guidance::PitchTable(PitchTable { axis, points }))
        }
        other => Err(ctx.at(
            Some(g.program.span()),
            format!(
                "{place}: program = \"{}\": must be \"exponential\", \"gravity-turn\" or \"pitch-table\"",
                truncate(other)
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
}
