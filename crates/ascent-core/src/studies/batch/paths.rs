//! Field paths: a numeric field of the vehicle or mission named by its
//! vehicle-file key path (`payload.mass_kg`, `stage[1].propellant_kg`,
//! `stage.core.propellant_kg`, `stage[0].engines[0].isp_vac_s`,
//! `mission.guidance.tau_s`, `body.atmosphere.density_factor`, …), resolved
//! once to a typed setter.
//!
//! Values are in the unit the key names (`_deg` in degrees, `_s` of an Isp in
//! seconds); the setter converts to the model's SI/radian value. A setter
//! only writes the number: the variant is then checked by the one home of
//! the rules (`Vehicle::validate`, `Mission::validate`, through the flight).
//! A batch writes its fields in the order given, so `thrust_vac_n` listed
//! after `isp_vac_s` of the same engine keeps the new Isp's mass flow right.

use crate::atmosphere::Atmosphere;
use crate::body::G0;
use crate::check::echo;
use crate::mission::Mission;
use crate::vehicle::Vehicle;
use std::fmt;
use thiserror::Error;

/// A resolved field path: the path as the user wrote it and its setter.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPath {
    text: String,
    setter: Setter,
}

/// Which engine field of an engine group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EngineKey {
    MassFlow,
    VeSl,
    VeVac,
    IspSl,
    IspVac,
    /// Vacuum thrust of one engine: sets the mass flow, keeping the exhaust velocity.
    ThrustVac,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Setter {
    Payload,
    DragCoefficient,
    ReferenceArea,
    Diameter,
    DryMass(usize),
    Propellant(usize),
    Engine(usize, usize, EngineKey),
    TargetApoapsis,
    TargetPeriapsis,
    TargetAltitude,
    Latitude,
    LaunchAltitude,
    Azimuth,
    /// A parameter of the guidance law: its key under `[mission.guidance]`,
    /// and the program (and trigger) that has it, for the message.
    Law {
        key: &'static str,
        wanted: &'static str,
    },
    MaxAcceleration,
    MaxDynamicPressure,
    Gm,
    Radius,
    RotationPeriod,
    Density,
    DensityFactor,
    Pressure,
    ScaleHeight,
    AtmosphereTop,
}

/// A path that names no numeric field of this vehicle and mission.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{}: {reason}; fields: {known}", echo(.path))]
pub struct PathError {
    /// The path as written (cut by [`echo`] when shown).
    pub path: String,
    /// Why it does not resolve.
    pub reason: String,
    /// What exists, as one line (`payload.mass_kg, aero.drag_coefficient, …`).
    pub known: String,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

const ENGINE_KEYS: [(&str, EngineKey); 6] = [
    ("mass_flow_kg_s", EngineKey::MassFlow),
    ("exhaust_velocity_sl_m_s", EngineKey::VeSl),
    ("exhaust_velocity_vac_m_s", EngineKey::VeVac),
    ("isp_sl_s", EngineKey::IspSl),
    ("isp_vac_s", EngineKey::IspVac),
    ("thrust_vac_n", EngineKey::ThrustVac),
];

const FIXED: [(&str, Setter); 23] = [
    ("payload.mass_kg", Setter::Payload),
    ("aero.drag_coefficient", Setter::DragCoefficient),
    ("aero.reference_area_m2", Setter::ReferenceArea),
    ("aero.diameter_m", Setter::Diameter),
    ("mission.target.apoapsis_m", Setter::TargetApoapsis),
    ("mission.target.periapsis_m", Setter::TargetPeriapsis),
    ("mission.target.altitude_m", Setter::TargetAltitude),
    ("mission.launch.latitude_deg", Setter::Latitude),
    ("mission.launch.altitude_m", Setter::LaunchAltitude),
    ("mission.launch.azimuth_deg", Setter::Azimuth),
    ("mission.guidance.tau_s", Setter::Law { key: "tau_s", wanted: "exponential" }),
    (
        "mission.guidance.kick_speed_m_s",
        Setter::Law { key: "kick_speed_m_s", wanted: "gravity-turn with kick_speed_m_s" },
    ),
    (
        "mission.guidance.kick_altitude_m",
        Setter::Law { key: "kick_altitude_m", wanted: "gravity-turn with kick_altitude_m" },
    ),
    ("mission.guidance.kick_angle_deg", Setter::Law { key: "kick_angle_deg", wanted: "gravity-turn" }),
    ("mission.throttle.max_acceleration_g", Setter::MaxAcceleration),
    ("mission.throttle.max_dynamic_pressure_pa", Setter::MaxDynamicPressure),
    ("body.gm_m3_s2", Setter::Gm),
    ("body.radius_m", Setter::Radius),
    ("body.rotation_period_s", Setter::RotationPeriod),
    ("body.atmosphere.density_kg_m3", Setter::Density),
    ("body.atmosphere.density_factor", Setter::DensityFactor),
    ("body.atmosphere.pressure_pa", Setter::Pressure),
    ("body.atmosphere.scale_height_m", Setter::ScaleHeight),
];

impl FieldPath {
    /// Resolve `path` against `vehicle` and `mission` (the base a batch flies).
    ///
    /// Stages are named by 0-based index (`stage[1]`) or by name
    /// (`stage.core`); engine groups by 0-based index (`engines[0]`). A
    /// field of a guidance program, atmosphere or throttle limit the mission
    /// does not have is an error (varying `tau_s` of a gravity turn would
    /// fly nothing different).
    pub fn resolve(path: &str, vehicle: &Vehicle, mission: &Mission) -> Result<FieldPath, PathError> {
        let fail = |reason: String| PathError { path: path.to_string(), reason, known: known(vehicle) };
        let setter = if let Some(rest) = path.strip_prefix("stage") {
            stage_setter(rest, vehicle).map_err(fail)?
        } else if path == "body.atmosphere.top_m" {
            Setter::AtmosphereTop
        } else {
            match FIXED.iter().find(|(k, _)| *k == path) {
                Some((_, s)) => *s,
                None => return Err(fail("unknown field".into())),
            }
        };
        if let Some(reason) = inapplicable(setter, mission) {
            return Err(fail(reason));
        }
        Ok(FieldPath { text: path.to_string(), setter })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The field's value in `vehicle`/`mission`, in the unit its key names
    /// (`body.atmosphere.density_factor` is 1 on the base).
    pub fn get(&self, vehicle: &Vehicle, mission: &Mission) -> f64 {
        let atm = atmosphere(mission);
        match self.setter {
            Setter::Payload => vehicle.payload_kg,
            Setter::DragCoefficient => vehicle.aero.drag_coefficient,
            Setter::ReferenceArea => vehicle.aero.reference_area_m2,
            Setter::Diameter => (4.0 * vehicle.aero.reference_area_m2 / std::f64::consts::PI).sqrt(),
            Setter::DryMass(i) => vehicle.stages.get(i).map_or(f64::NAN, |s| s.dry_mass_kg),
            Setter::Propellant(i) => vehicle.stages.get(i).map_or(f64::NAN, |s| s.propellant_kg),
            Setter::Engine(i, j, k) => {
                let Some(e) = vehicle.stages.get(i).and_then(|s| s.engines.get(j)) else { return f64::NAN };
                match k {
                    EngineKey::MassFlow => e.mass_flow_kg_s,
                    EngineKey::VeSl => e.exhaust_velocity_sl_m_s,
                    EngineKey::VeVac => e.exhaust_velocity_vac_m_s,
                    EngineKey::IspSl => e.exhaust_velocity_sl_m_s / G0,
                    EngineKey::IspVac => e.exhaust_velocity_vac_m_s / G0,
                    EngineKey::ThrustVac => e.mass_flow_kg_s * e.exhaust_velocity_vac_m_s,
                }
            }
            Setter::TargetApoapsis | Setter::TargetAltitude => mission.target.apoapsis_altitude_m,
            Setter::TargetPeriapsis => mission.target.periapsis_altitude_m,
            Setter::Latitude => mission.launch.latitude_rad.to_degrees(),
            Setter::LaunchAltitude => mission.launch.altitude_m,
            Setter::Azimuth => mission.launch.azimuth_rad.to_degrees(),
            Setter::Law { key, .. } => mission.guidance.law().get(key).unwrap_or(f64::NAN),
            Setter::MaxAcceleration => mission.throttle.max_acceleration_g.unwrap_or(f64::NAN),
            Setter::MaxDynamicPressure => mission.throttle.max_dynamic_pressure_pa.unwrap_or(f64::NAN),
            Setter::Gm => mission.body.mu_m3_s2,
            Setter::Radius => mission.body.radius_m,
            Setter::RotationPeriod => 2.0 * std::f64::consts::PI / mission.body.rotation_rate_rad_s,
            Setter::DensityFactor => 1.0,
            Setter::Density => atm.map_or(f64::NAN, |a| a.0),
            Setter::Pressure => atm.map_or(f64::NAN, |a| a.1),
            Setter::ScaleHeight => atm.map_or(f64::NAN, |a| a.2),
            Setter::AtmosphereTop => atm.map_or(f64::NAN, |a| a.3),
        }
    }

    /// Write `value` (in the key's unit) into `vehicle`/`mission`. `base` is
    /// the batch's unmodified mission, which a factor multiplies.
    pub fn set(&self, vehicle: &mut Vehicle, mission: &mut Mission, base: &Mission, value: f64) {
        match self.setter {
            Setter::Payload => vehicle.payload_kg = value,
            Setter::DragCoefficient => vehicle.aero.drag_coefficient = value,
            Setter::ReferenceArea => vehicle.aero.reference_area_m2 = value,
            Setter::Diameter => vehicle.aero.reference_area_m2 = std::f64::consts::PI * value * value / 4.0,
            Setter::DryMass(i) => {
                if let Some(s) = vehicle.stages.get_mut(i) {
                    s.dry_mass_kg = value;
                }
            }
            Setter::Propellant(i) => {
                if let Some(s) = vehicle.stages.get_mut(i) {
                    s.propellant_kg = value;
                }
            }
            Setter::Engine(i, j, k) => {
                let Some(e) = vehicle.stages.get_mut(i).and_then(|s| s.engines.get_mut(j)) else { return };
                match k {
                    EngineKey::MassFlow => e.mass_flow_kg_s = value,
                    EngineKey::VeSl => e.exhaust_velocity_sl_m_s = value,
                    EngineKey::VeVac => e.exhaust_velocity_vac_m_s = value,
                    EngineKey::IspSl => e.exhaust_velocity_sl_m_s = value * G0,
                    EngineKey::IspVac => e.exhaust_velocity_vac_m_s = value * G0,
                    EngineKey::ThrustVac => e.mass_flow_kg_s = value / e.exhaust_velocity_vac_m_s,
                }
            }
            Setter::TargetApoapsis => mission.target.apoapsis_altitude_m = value,
            Setter::TargetPeriapsis => mission.target.periapsis_altitude_m = value,
            Setter::TargetAltitude => {
                mission.target.apoapsis_altitude_m = value;
                mission.target.periapsis_altitude_m = value;
            }
            Setter::Latitude => mission.launch.latitude_rad = value.to_radians(),
            Setter::LaunchAltitude => mission.launch.altitude_m = value,
            Setter::Azimuth => mission.launch.azimuth_rad = value.to_radians(),
            Setter::Law { key, .. } => {
                mission.guidance.law_mut().set(key, value);
            }
            Setter::MaxAcceleration => mission.throttle.max_acceleration_g = Some(value),
            Setter::MaxDynamicPressure => mission.throttle.max_dynamic_pressure_pa = Some(value),
            Setter::Gm => mission.body.mu_m3_s2 = value,
            Setter::Radius => mission.body.radius_m = value,
            // A period of ±inf (or a rate of 0) is no rotation; 0 s gives an
            // infinite rate, which the body's rule refuses.
            Setter::RotationPeriod => mission.body.rotation_rate_rad_s = 2.0 * std::f64::consts::PI / value,
            Setter::DensityFactor => match (&mut mission.body.atmosphere, &base.body.atmosphere) {
                (Atmosphere::Exponential { surface_density_kg_m3, .. }, b) => {
                    *surface_density_kg_m3 = atmosphere_of(b).map_or(f64::NAN, |a| a.0) * value
                }
                (
                    Atmosphere::Us1976 { density_factor, .. } | Atmosphere::KerbinKsp { density_factor },
                    Atmosphere::Us1976 { density_factor: b, .. } | Atmosphere::KerbinKsp { density_factor: b },
                ) => *density_factor = b * value,
                _ => {}
            },
            Setter::Density | Setter::Pressure | Setter::ScaleHeight | Setter::AtmosphereTop => {
                let base_density = atmosphere(base).map_or(f64::NAN, |a| a.0);
                if let Atmosphere::Exponential {
                    surface_density_kg_m3,
                    surface_pressure_pa,
                    scale_height_m,
                    top_altitude_m,
                } = &mut mission.body.atmosphere
                {
                    match self.setter {
                        Setter::Density => *surface_density_kg_m3 = value,
                        Setter::DensityFactor => *surface_density_kg_m3 = base_density * value,
                        Setter::Pressure => *surface_pressure_pa = value,
                        Setter::ScaleHeight => *scale_height_m = value,
                        _ => *top_altitude_m = value,
                    }
                }
            }
        }
    }
}

/// (density, pressure, scale height, top) of an exponential atmosphere.
fn atmosphere(m: &Mission) -> Option<(f64, f64, f64, f64)> {
    atmosphere_of(&m.body.atmosphere)
}

/// (density, pressure, scale height, top) of an exponential atmosphere.
fn atmosphere_of(a: &Atmosphere) -> Option<(f64, f64, f64, f64)> {
    match *a {
        Atmosphere::Exponential { surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m } => {
            Some((surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m))
        }
        // The tabulated models (US76, KSP's curves) have no free numbers to vary.
        Atmosphere::Vacuum | Atmosphere::Us1976 { .. } | Atmosphere::KerbinKsp { .. } => None,
    }
}

/// Why a field the mission does not have cannot be varied.
fn inapplicable(s: Setter, m: &Mission) -> Option<String> {
    let law = m.guidance.law();
    match s {
        Setter::Law { key, wanted } if law.get(key).is_none() => {
            Some(format!("the mission's guidance program is {}, not {wanted}", law.program()))
        }
        Setter::MaxAcceleration if m.throttle.max_acceleration_g.is_none() => {
            Some("the mission sets no throttle.max_acceleration_g".into())
        }
        Setter::MaxDynamicPressure if m.throttle.max_dynamic_pressure_pa.is_none() => {
            Some("the mission sets no throttle.max_dynamic_pressure_pa".into())
        }
        Setter::DensityFactor if matches!(m.body.atmosphere, Atmosphere::Vacuum) => {
            Some(format!("the body {} has no atmosphere", m.body.name))
        }
        Setter::Density | Setter::Pressure | Setter::ScaleHeight | Setter::AtmosphereTop if atmosphere(m).is_none() => {
            Some(format!(
                "the body {} has no atmosphere with this number (vacuum, or a tabulated model: vary body.atmosphere.density_factor)",
                m.body.name
            ))
        }
        _ => None,
    }
}

/// `[1].propellant_kg`, `.core.engines[0].isp_vac_s` → setter.
fn stage_setter(rest: &str, v: &Vehicle) -> Result<Setter, String> {
    let n = v.stages.len();
    let (index, rest) = if let Some(r) = rest.strip_prefix('[') {
        let (num, r) = r.split_once(']').ok_or("expected stage[INDEX]")?;
        let i: usize = num.parse().map_err(|_| format!("stage index `{}` is not a whole number", echo(num)))?;
        if i >= n {
            return Err(match n.checked_sub(1) {
                None => format!("no stage[{i}]: the vehicle has no stages"),
                Some(last) => format!("no stage[{i}]: the vehicle has {n} stages (0 to {last})"),
            });
        }
        (i, r)
    } else if let Some(r) = rest.strip_prefix('.') {
        // The longest stage name that the path continues with `.`.
        let found = v
            .stages
            .iter()
            .enumerate()
            .filter(|(_, s)| r.strip_prefix(s.name.as_str()).is_some_and(|t| t.starts_with('.')))
            .max_by_key(|(_, s)| s.name.len());
        match found {
            Some((i, s)) => (i, &r[s.name.len()..]),
            None => return Err("no stage of that name".into()),
        }
    } else {
        return Err("unknown field".into());
    };
    let key = rest.strip_prefix('.').ok_or("expected a key after the stage")?;
    match key {
        "dry_mass_kg" => return Ok(Setter::DryMass(index)),
        "propellant_kg" => return Ok(Setter::Propellant(index)),
        _ => {}
    }
    let r =
        key.strip_prefix("engines[").ok_or_else(|| format!("stage[{index}] has no numeric field `{}`", echo(key)))?;
    let (num, r) = r.split_once(']').ok_or("expected engines[INDEX]")?;
    let j: usize = num.parse().map_err(|_| format!("engine index `{}` is not a whole number", echo(num)))?;
    let m = v.stages.get(index).map_or(0, |s| s.engines.len());
    if j >= m {
        return Err(format!("no stage[{index}].engines[{j}]: the stage has {m} engine groups"));
    }
    let k = r.strip_prefix('.').ok_or("expected a key after the engine group")?;
    match ENGINE_KEYS.iter().find(|(name, _)| *name == k) {
        Some((_, key)) => Ok(Setter::Engine(index, j, *key)),
        None => Err(format!("an engine group has no numeric field `{}`", echo(k))),
    }
}

/// What exists, as one line for a message.
fn known(v: &Vehicle) -> String {
    let mut out: Vec<String> = FIXED.iter().map(|(k, _)| k.to_string()).collect();
    out.push("body.atmosphere.top_m".into());
    // At most this many stage names (each cut by `echo`): a vehicle may
    // have up to 256 stages.
    const NAMES: usize = 8;
    let mut names: Vec<String> = v.stages.iter().take(NAMES).map(|s| echo(&s.name).into_owned()).collect();
    if v.stages.len() > NAMES {
        names.push(format!("… ({} stages)", v.stages.len()));
    }
    out.push(match v.stages.len().checked_sub(1) {
        None => "no stage fields (the vehicle has no stages)".to_string(),
        Some(last) => format!(
            "stage[I].dry_mass_kg, stage[I].propellant_kg (I = 0 to {last}, or stage.NAME with NAME one of {})",
            names.join(", ")
        ),
    });
    let keys: Vec<&str> = ENGINE_KEYS.iter().map(|(k, _)| *k).collect();
    out.push(format!("stage[I].engines[J].{{{}}}", keys.join(", ")));
    out.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::file;

    fn zmap() -> file::VehicleFile {
        file::load_str(file::ZMAP_TOML).unwrap()
    }

    #[test]
    fn a_vehicle_without_stages_has_no_stage_fields_and_no_panic() {
        // Was: `n - 1` with n = 0, a subtraction overflow under overflow
        // checks and "0 to 18446744073709551615" in release.
        let z = zmap();
        let v = Vehicle { stages: vec![], ..z.vehicle };
        for p in ["stage[0].dry_mass_kg", "stage[18446744073709551615].propellant_kg", "stage[0].engines[0].isp_vac_s"]
        {
            let e = FieldPath::resolve(p, &v, &z.mission).unwrap_err();
            assert!(e.reason.ends_with("the vehicle has no stages"), "{e}");
            assert!(!e.to_string().contains("18446744073709551615 stages"), "{e}");
            assert!(e.known.contains("no stage fields"), "{}", e.known);
        }
        assert!(FieldPath::resolve("stage.core.dry_mass_kg", &v, &z.mission).is_err());
    }

    #[test]
    fn a_stage_without_engines_has_no_engine_fields() {
        let z = zmap();
        let mut v = z.vehicle.clone();
        v.stages[0].engines.clear();
        let e = FieldPath::resolve("stage[0].engines[0].isp_vac_s", &v, &z.mission).unwrap_err();
        assert!(e.reason.contains("the stage has 0 engine groups"), "{e}");
    }

    #[test]
    fn long_paths_and_names_are_cut_in_messages() {
        let z = zmap();
        let mut v = z.vehicle.clone();
        let long = "n".repeat(1_000_000);
        for s in &mut v.stages {
            s.name = long.clone();
        }
        for p in [
            format!("stage[{long}].dry_mass_kg"),
            format!("stage[0].{long}"),
            format!("stage[0].engines[{long}].isp_vac_s"),
            format!("stage[0].engines[0].{long}"),
            long.clone(),
        ] {
            let e = FieldPath::resolve(&p, &v, &z.mission).unwrap_err();
            assert_eq!(e.path.len(), p.len(), "the error keeps the path whole");
            let shown = e.to_string();
            assert!(shown.len() < 4_000, "{} bytes", shown.len());
            assert!(shown.contains(" bytes)"), "{}", &shown[..200]);
        }
    }
}
