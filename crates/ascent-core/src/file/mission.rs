//! The body, the atmosphere and the mission (target, launch, guidance,
//! throttle, upper stage) from the file.

use super::ctx::*;
use super::error::*;
use super::raw::*;
use crate::atmosphere::Atmosphere;
use crate::body::Body;
use crate::check::fmt_num;
use crate::check::truncate;
use crate::guidance::{Exponential, GravityTurn, Law, PitchTable};
use crate::mission::MAX_PITCH_TABLE_POINTS;
use crate::mission::{
    ClosedLoop, Cutoff, Guidance, KickTrigger, LaunchDirection, LaunchSite, Mission, TableAxis, Target,
};
use crate::mission::{Targeting, ThrottleLimits, Timed, Upper};
use std::ops::Range;
use toml::Spanned;

/// The name a file's own `[body]` is reported under: as written, or marked
/// as the file's when it is a built-in body's name (`kerbin (this file's)`).
pub fn custom_body_name(written: &str) -> String {
    if Body::is_preset_name(written) {
        format!("{written} (this file's)")
    } else {
        written.to_string()
    }
}

pub(super) fn build_body(ctx: &mut Ctx, sp: &Spanned<RawBody>) -> Result<Body, LoadError> {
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
pub(super) fn build_atmosphere(ctx: &mut Ctx, a: &RawAtmosphere) -> Result<Atmosphere, LoadError> {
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

pub(super) fn build_mission(ctx: &mut Ctx, m: &RawMission, body: Body) -> Result<Mission, LoadError> {
    let target = build_target(ctx, m.target.as_ref())?;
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
        targeting.upper = build_upper(ctx, u)?;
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

/// The target orbit: `altitude_m`, or `apoapsis_m` and `periapsis_m`
/// (80 km circular without a `[mission.target]`).
fn build_target(ctx: &mut Ctx, t: Option<&RawTarget>) -> Result<Target, LoadError> {
    let target = match t {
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
    Ok(target)
}

/// The vacuum phase's guidance of `[mission.upper]`.
fn build_upper(ctx: &mut Ctx, u: &RawUpper) -> Result<Upper, LoadError> {
    let upper = match u.mode.get_ref().as_str() {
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
            if let Some(x) = &u.cutoff_s {
                return Err(ctx.at(Some(x.span()), "mission.upper: cutoff_s belongs to mode = \"timed\"".into()));
            }
            Upper::Seed
        }
        "timed" => build_timed(ctx, u)?,
        "closed-loop" => {
            if let Some(x) = &u.cutoff_s {
                return Err(ctx.at(Some(x.span()), "mission.upper: cutoff_s belongs to mode = \"timed\"".into()));
            }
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
    Ok(upper)
}

/// `[mission.upper] mode = "timed"`: the cut-off time, required.
fn build_timed(ctx: &mut Ctx, u: &RawUpper) -> Result<Upper, LoadError> {
    if u.coast.is_some() || u.engage_altitude_m.is_some() || u.cycle_s.is_some() {
        return Err(ctx.at(
            Some(u.mode.span()),
            "mission.upper: coast, engage_altitude_m and cycle_s belong to mode = \"closed-loop\"".into(),
        ));
    }
    let Some(t) = &u.cutoff_s else {
        return Err(ctx.at(Some(u.mode.span()), "mission.upper: mode = \"timed\" needs cutoff_s".into()));
    };
    ctx.note("mission.upper.cutoff_s".into(), "cutoff_s", t);
    Ok(Upper::Timed(Timed { cutoff_s: *t.get_ref() }))
}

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

pub(super) fn build_guidance(ctx: &mut Ctx, sp: &Spanned<RawGuidance>) -> Result<Guidance, LoadError> {
    let g = sp.get_ref();
    let program = g.program.get_ref().as_str();
    let place = "mission.guidance";
    let spans = [
        g.tau_s.as_ref().map(|s| s.span()),
        g.kick_speed_m_s.as_ref().map(|s| s.span()),
        g.kick_altitude_m.as_ref().map(|s| s.span()),
        g.kick_angle_deg.as_ref().map(|s| s.span()),
        g.by.as_ref().map(|s| s.span()),
        g.points.as_ref().map(|s| s.span()),
    ];
    // One span per key: a field added to `RawGuidance` without its key is a type error here.
    let given: [(&str, Option<Range<usize>>); GUIDANCE_KEYS.len()] =
        std::array::from_fn(|i| (GUIDANCE_KEYS[i], spans[i].clone()));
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
            only(ctx, Exponential::default().keys())?;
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
            only(ctx, GravityTurn::default().keys())?;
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
            only(ctx, PitchTable { axis: TableAxis::Time, points: Vec::new() }.keys())?;
            build_pitch_table(ctx, sp)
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

/// The keys of `[mission.guidance]` the parser reads besides `program`, in
/// the order of `RawGuidance`'s fields; each is declared by a law
/// ([`crate::guidance::Law::keys`], checked by a test).
pub(super) const GUIDANCE_KEYS: [&str; 6] =
    ["tau_s", "kick_speed_m_s", "kick_altitude_m", "kick_angle_deg", "by", "points"];

/// The `by` and `points` of a pitch table.
fn build_pitch_table(ctx: &mut Ctx, sp: &Spanned<RawGuidance>) -> Result<Guidance, LoadError> {
    let g = sp.get_ref();
    let place = "mission.guidance";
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
