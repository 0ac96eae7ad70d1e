//! Field paths: a numeric field of the vehicle or mission named by its
//! vehicle-file key path (`payload.mass_kg`, `stage[1].propellant_kg`,
//! `stage.core.propellant_kg`, `stage[0].engines[0].isp_vac_s`,
//! `mission.guidance.tau_s`, `body.atmosphere.density_factor`, …), resolved
//! once to a typed setter.
//!
//! The keys and their getters and setters are the vehicle-file schema's
//! (`file::schema`): this module only parses the indices and names of a
//! path and says why a key the mission lacks cannot be varied.
//!
//! Values are in the unit the key names (`_deg` in degrees, `_s` of an Isp in
//! seconds); the setter converts to the model's SI/radian value. A setter
//! only writes the number: the variant is then checked by the one home of
//! the rules (`Vehicle::validate`, `Mission::validate`, through the flight).
//! A batch writes its fields in the order given, so `thrust_vac_n` listed
//! after `isp_vac_s` of the same engine keeps the new Isp's mass flow right.

use crate::atmosphere::Atmosphere;
use crate::check::echo;
use crate::file::schema::{self, Access, Slot};
use crate::mission::Mission;
use crate::vehicle::Vehicle;
use std::fmt;
use thiserror::Error;

/// A resolved field path: the path as the user wrote it and its setter.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPath {
    text: String,
    access: Access,
    at: Slot,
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
        let (access, at) = if let Some(rest) = path.strip_prefix("stage") {
            stage_setter(rest, vehicle).map_err(fail)?
        } else {
            match schema::fixed_numbers().into_iter().find(|(k, _)| k == path) {
                Some((_, a)) => (a, Slot::default()),
                None => return Err(fail("unknown field".into())),
            }
        };
        if let Some(reason) = inapplicable(access, mission) {
            return Err(fail(reason));
        }
        Ok(FieldPath { text: path.to_string(), access, at })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The field's value in `vehicle`/`mission`, in the unit its key names
    /// (`body.atmosphere.density_factor` is 1 on the base).
    pub fn get(&self, vehicle: &Vehicle, mission: &Mission) -> f64 {
        self.access.get(self.at, vehicle, mission)
    }

    /// Write `value` (in the key's unit) into `vehicle`/`mission`. `base` is
    /// the batch's unmodified mission, which a factor multiplies.
    pub fn set(&self, vehicle: &mut Vehicle, mission: &mut Mission, base: &Mission, value: f64) {
        self.access.set(self.at, vehicle, mission, base, value)
    }
}

/// Why a field the mission does not have cannot be varied.
fn inapplicable(a: Access, m: &Mission) -> Option<String> {
    let law = m.guidance.law();
    let exponential = schema::exponential_numbers(&m.body.atmosphere);
    match a {
        Access::Law(key) if law.get(key).is_none() => {
            let declared = schema::law_keys().into_iter().find(|l| l.key == key);
            let wanted = match declared {
                Some(l) if l.exclusive => format!("{} with {key}", l.program),
                Some(l) => l.program.to_string(),
                None => key.to_string(),
            };
            Some(format!("the mission's guidance program is {}, not {wanted}", law.program()))
        }
        Access::MaxAcceleration if m.throttle.max_acceleration_g.is_none() => {
            Some("the mission sets no throttle.max_acceleration_g".into())
        }
        Access::MaxDynamicPressure if m.throttle.max_dynamic_pressure_pa.is_none() => {
            Some("the mission sets no throttle.max_dynamic_pressure_pa".into())
        }
        Access::DensityFactor if matches!(m.body.atmosphere, Atmosphere::Vacuum) => {
            Some(format!("the body {} has no atmosphere", m.body.name))
        }
        Access::Density | Access::Pressure | Access::ScaleHeight | Access::AtmosphereTop if exponential.is_none() => {
            Some(format!(
                "the body {} has no atmosphere with this number (vacuum, or a tabulated model: vary body.atmosphere.density_factor)",
                m.body.name
            ))
        }
        _ => None,
    }
}

/// `[1].propellant_kg`, `.core.engines[0].isp_vac_s` → setter.
fn stage_setter(rest: &str, v: &Vehicle) -> Result<(Access, Slot), String> {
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
    if let Some((_, a)) = schema::stage_numbers().find(|(k, _)| *k == key) {
        return Ok((a, Slot { stage: index, engine: 0 }));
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
    match schema::engine_numbers().find(|(name, _)| *name == k) {
        Some((_, a)) => Ok((a, Slot { stage: index, engine: j })),
        None => Err(format!("an engine group has no numeric field `{}`", echo(k))),
    }
}

/// What exists, as one line for a message.
fn known(v: &Vehicle) -> String {
    let mut out: Vec<String> = schema::fixed_numbers().into_iter().map(|(k, _)| k).collect();
    // At most this many stage names (each cut by `echo`): a vehicle may
    // have up to 256 stages.
    const NAMES: usize = 8;
    let mut names: Vec<String> = v.stages.iter().take(NAMES).map(|s| echo(&s.name).into_owned()).collect();
    if v.stages.len() > NAMES {
        names.push(format!("… ({} stages)", v.stages.len()));
    }
    out.push(match v.stages.len().checked_sub(1) {
        None => "no stage fields (the vehicle has no stages)".to_string(),
        Some(last) => {
            let keys: Vec<String> = schema::stage_numbers().map(|(k, _)| format!("stage[I].{k}")).collect();
            format!("{} (I = 0 to {last}, or stage.NAME with NAME one of {})", keys.join(", "), names.join(", "))
        }
    });
    let keys: Vec<&str> = schema::engine_numbers().map(|(k, _)| k).collect();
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

    /// Every number the schema declares as a field path resolves, by index
    /// and by stage name, on a mission that has it, and reads back a set value.
    #[test]
    fn every_declared_number_is_a_field_path() {
        let text = format!(
            "{}\n[body]\nname = \"duna-like\"\ngm_m3_s2 = 3.0136e11\nradius_m = 320000.0\nrotation_period_s = 2e6\n\
             atmosphere = {{ density_kg_m3 = 0.15, pressure_pa = 6755.0, scale_height_m = 5700.0, top_m = 50000.0 }}\n",
            file::ZMAP_TOML.replace(
                "body = \"kerbin-seed\"",
                "body = \"duna-like\"\nthrottle = { max_acceleration_g = 4.0, max_dynamic_pressure_pa = 2e4 }"
            )
        );
        let z = file::load_str(&text).unwrap();
        let mut paths: Vec<String> = schema::fixed_numbers().into_iter().map(|(p, _)| p).collect();
        for (k, _) in schema::stage_numbers() {
            paths.push(format!("stage[1].{k}"));
            paths.push(format!("stage.core.{k}"));
        }
        for (k, _) in schema::engine_numbers() {
            paths.push(format!("stage[2].engines[0].{k}"));
            paths.push(format!("stage.upper.engines[0].{k}"));
        }
        let mut resolved = 0;
        for g in crate::mission::Guidance::registered() {
            let mission = Mission { guidance: g, ..z.mission.clone() };
            for p in &paths {
                let law_key = p.strip_prefix(schema::GUIDANCE);
                if law_key.is_some_and(|k| mission.guidance.law().get(k).is_none()) {
                    assert!(FieldPath::resolve(p, &z.vehicle, &mission).is_err(), "{p}");
                    continue;
                }
                let f = FieldPath::resolve(p, &z.vehicle, &mission).unwrap_or_else(|e| panic!("{e}"));
                let (mut v, mut m) = (z.vehicle.clone(), mission.clone());
                let x = f.get(&v, &m);
                assert!(x.is_finite(), "{p}");
                f.set(&mut v, &mut m, &mission, x * 1.25 + 1.0);
                let back = f.get(&v, &m);
                let want = if p.ends_with("density_factor") { 1.0 } else { x * 1.25 + 1.0 };
                assert!((back - want).abs() <= 1e-9 * want.abs(), "{p}: {back} != {want}");
                resolved += 1;
            }
        }
        assert!(resolved > 60, "{resolved}");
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
