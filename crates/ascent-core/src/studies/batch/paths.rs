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
use crate::file::schema::{self, Access, Slot, TriggerKey};
use crate::mission::{Mission, Upper};
use crate::vehicle::sequence::{BucketWindow, CutoffAt, JettisonAt};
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
        } else if let Some(rest) = path.strip_prefix("jettison") {
            jettison_setter(rest, vehicle).map_err(fail)?
        } else {
            match schema::fixed_numbers().into_iter().find(|(k, _)| k == path) {
                Some((_, a)) => (a, Slot::default()),
                None => return Err(fail("unknown field".into())),
            }
        };
        if let Some(reason) = inapplicable(access, mission).or_else(|| absent(access, at, vehicle, mission)) {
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
        Access::Inclination if m.targeting.inclination_rad.is_none() => {
            Some("the mission sets no target.inclination_deg (it flies launch.azimuth_deg)".into())
        }
        Access::Node if m.targeting.node_rad.is_none() => Some("the mission sets no target.ascending_node_deg".into()),
        Access::Raan if m.schedule.raan.is_none() => Some("the mission sets no target.raan_deg".into()),
        Access::RaanMeanMotion if m.schedule.raan.is_none_or(|r| r.mean_motion_rad_s.is_none()) => {
            Some("the mission sets no target.mean_motion_rev_day".into())
        }
        Access::WindowWidth if m.schedule.window_s.is_none() => Some("the mission sets no [mission.window]".into()),
        Access::PeriapsisArgument if m.targeting.periapsis_argument_rad.is_none() => {
            Some("the mission sets no target.argument_of_periapsis_deg".into())
        }
        Access::EngageAltitude | Access::UpperCycle | Access::UpperCycleFraction if !matches!(m.targeting.upper, Upper::ClosedLoop(_)) => {
            Some(format!("the mission's upper-stage mode is {}, not closed-loop", m.targeting.upper.law().mode()))
        }
        Access::UpperCutoff if !matches!(m.targeting.upper, Upper::Timed(_)) => {
            Some(format!("the mission's upper-stage mode is {}, not timed", m.targeting.upper.law().mode()))
        }
        Access::EngageAltitude if matches!(m.targeting.upper, Upper::ClosedLoop(c) if c.engage_altitude_m.is_none()) => {
            Some("the mission sets no upper.engage_altitude_m (the closed loop engages at the atmosphere's top)".into())
        }
        Access::ParkingPeriapsis | Access::ParkingApoapsis | Access::ParkingAltitude | Access::ParkingCoast
            if m.targeting.parking.is_none() =>
        {
            Some("the mission has no parking orbit ([mission.parking])".into())
        }
        Access::ParkingCoast if m.targeting.parking.is_some_and(|p| p.coast_s.is_none()) => {
            Some("the parking orbit's coast is free (the mission sets no parking.coast_s)".into())
        }
        Access::J2 | Access::J2Radius if m.body.oblateness.is_none() => {
            Some(format!("the body {} has no J2 value", m.body.name))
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

/// Why a number of a stage's events, an engine group's cut-off or a
/// jettison that the vehicle does not have cannot be varied.
fn absent(a: Access, at: Slot, v: &Vehicle, m: &Mission) -> Option<String> {
    let (i, j, k) = (at.stage, at.engine, at.jettison);
    let events = v.sequence.stage(i);
    match a {
        Access::Bucket(_) if !a.get(at, v, m).is_nan() => None,
        Access::Bucket(_) => Some(match events.and_then(|e| e.bucket) {
            None => format!("stage[{i}] has no throttle_bucket"),
            Some(b) => match b.window {
                BucketWindow::DynamicPressure { .. } => {
                    format!("the throttle_bucket of stage[{i}] is by dynamic pressure (from_q_pa, to_q_pa)")
                }
                BucketWindow::Time { .. } => format!("the throttle_bucket of stage[{i}] is by time (from_s, to_s)"),
            },
        }),
        Access::Cutoff(_) if !a.get(at, v, m).is_nan() => None,
        Access::Cutoff(_) => Some(match events.and_then(|e| e.cutoffs.iter().find(|c| c.engine == j)) {
            None => format!("stage[{i}].engines[{j}] has no cutoff"),
            Some(c) => match c.at {
                CutoffAt::Time(_) => format!("the cutoff of stage[{i}].engines[{j}] is by time_s"),
                CutoffAt::AccelerationG(_) => format!("the cutoff of stage[{i}].engines[{j}] is by acceleration_g"),
            },
        }),
        Access::Trigger(_) if !a.get(at, v, m).is_nan() => None,
        Access::Trigger(k) => Some(match k {
            TriggerKey::IgniteTime => format!("stage[{i}] has no ignite.time_s"),
            TriggerKey::IgniteAltitude => format!("stage[{i}] has no ignite.altitude_m"),
            TriggerKey::SeparateTime => format!("stage[{i}] has no separate.time_s"),
        }),
        Access::Jettison(_) if !a.get(at, v, m).is_nan() => None,
        Access::Jettison(_) => Some(match v.sequence.jettisons.get(k).map(|j| j.at) {
            None => format!("no jettison[{k}]"),
            Some(JettisonAt::Time(_)) => format!("jettison[{k}] is at time_s"),
            Some(JettisonAt::Altitude(_)) => format!("jettison[{k}] is at altitude_m"),
            Some(JettisonAt::DynamicPressureBelow(_)) => format!("jettison[{k}] is at dynamic_pressure_pa"),
        }),
        _ => None,
    }
}

/// `[0].mass_kg`, `.fairing.at.altitude_m` → setter.
fn jettison_setter(rest: &str, v: &Vehicle) -> Result<(Access, Slot), String> {
    let js = &v.sequence.jettisons;
    let n = js.len();
    let (index, rest) = if let Some(r) = rest.strip_prefix('[') {
        let (num, r) = r.split_once(']').ok_or("expected jettison[INDEX]")?;
        let k: usize = num.parse().map_err(|_| format!("jettison index `{}` is not a whole number", echo(num)))?;
        if k >= n {
            return Err(match n.checked_sub(1) {
                None => format!("no jettison[{k}]: the vehicle has no jettisons"),
                Some(last) => format!("no jettison[{k}]: the vehicle has {n} jettisons (0 to {last})"),
            });
        }
        (k, r)
    } else if let Some(r) = rest.strip_prefix('.') {
        let found = js
            .iter()
            .enumerate()
            .filter(|(_, j)| r.strip_prefix(j.name.as_str()).is_some_and(|t| t.starts_with('.')))
            .max_by_key(|(_, j)| j.name.len());
        match found {
            Some((k, j)) => (k, &r[j.name.len()..]),
            None => return Err("no jettison of that name".into()),
        }
    } else {
        return Err("unknown field".into());
    };
    let key = rest.strip_prefix('.').ok_or("expected a key after the jettison")?;
    match schema::jettison_numbers().find(|(k, _)| *k == key) {
        Some((_, a)) => Ok((a, Slot { jettison: index, ..Slot::default() })),
        None => Err(format!("jettison[{index}] has no numeric field `{}`", echo(key))),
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
        return Ok((a, Slot { stage: index, ..Slot::default() }));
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
        Some((_, a)) => Ok((a, Slot { stage: index, engine: j, ..Slot::default() })),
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
    if let Some(last) = v.sequence.jettisons.len().checked_sub(1) {
        let keys: Vec<&str> = schema::jettison_numbers().map(|(k, _)| k).collect();
        out.push(format!("jettison[K].{{{}}} (K = 0 to {last}, or jettison.NAME)", keys.join(", ")));
    }
    out.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::file;

    fn zmap() -> file::VehicleFile {
        file::load_str(file::ZMAP_TOML).unwrap()
    }

    /// The Z-MAP with its own body and throttle limits, a target
    /// inclination and the closed-loop upper stage, and on the core stage
    /// a coast, a bucket and (on the upper's engines) a cut-off, and a
    /// jettison: `alt` picks each one's other form (bucket by time, cut-off
    /// by acceleration, jettison by time; 2: by dynamic pressure).
    fn everything(alt: usize) -> file::VehicleFile {
        use crate::vehicle::sequence::*;
        let text = format!(
            "{}\n[body]\nname = \"duna-like\"\ngm_m3_s2 = 3.0136e11\nradius_m = 320000.0\nrotation_period_s = 2e6\nj2 = 2e-3\nflattening = 0.006\n\
             atmosphere = {{ density_kg_m3 = 0.15, pressure_pa = 6755.0, scale_height_m = 5700.0, top_m = 50000.0 }}\n",
            file::ZMAP_TOML.replace(
                "body = \"kerbin-seed\"",
                "body = \"duna-like\"\nthrottle = { max_acceleration_g = 4.0, max_dynamic_pressure_pa = 2e4 }"
            )
        );
        let mut z = file::load_str(&text).unwrap();
        z.mission.targeting.inclination_rad = Some(10f64.to_radians());
        z.mission.targeting.node_rad = Some(100f64.to_radians());
        if alt == 1 {
            // The node as a RAAN at an epoch, and a window.
            z.mission.targeting.node_rad = None;
            let raan =
                crate::mission::Raan { raan_rad: 100f64.to_radians(), epoch_s: 0.0, mean_motion_rad_s: Some(1e-3) };
            let s =
                crate::mission::Schedule { time_s: Some(0.0), window_s: Some(3600.0), pass: None, raan: Some(raan) };
            z.mission.schedule = s;
        }
        z.mission.targeting.periapsis_argument_rad = Some(50f64.to_radians());
        z.mission.path.max_acceleration_g = Some(6.0);
        z.mission.targeting.upper = if alt == 2 {
            Upper::Timed(crate::mission::Timed { cutoff_s: 200.0 })
        } else {
            let parking =
                crate::mission::Parking { periapsis_altitude_m: 6e4, apoapsis_altitude_m: 7e4, coast_s: Some(1e2) };
            z.mission.targeting.parking = Some(parking);
            Upper::ClosedLoop(crate::mission::ClosedLoop { engage_altitude_m: Some(4e4), ..Default::default() })
        };
        let window = match alt {
            0 => BucketWindow::DynamicPressure { from_pa: 2e4, to_pa: 1.5e4 },
            _ => BucketWindow::Time { from_s: 10.0, to_s: 30.0 },
        };
        use crate::vehicle::trigger::Trigger;
        let core = StageEvents {
            coast_before_s: 5.0,
            bucket: Some(ThrottleBucket { level: 0.7, window }),
            ignite: Some(if alt == 1 { Trigger::Altitude(5e3) } else { Trigger::Time(10.0) }),
            separate: Some(Trigger::Time(40.0)),
            ..Default::default()
        };
        let at = if alt == 0 { CutoffAt::Time(30.0) } else { CutoffAt::AccelerationG(5.0) };
        let upper = StageEvents { cutoffs: vec![EngineCutoff { engine: 0, at }], ..Default::default() };
        z.vehicle.sequence.stages = vec![StageEvents::default(), core, upper];
        let at = [JettisonAt::Altitude(6e4), JettisonAt::Time(100.0), JettisonAt::DynamicPressureBelow(500.0)][alt];
        z.vehicle.sequence.jettisons = vec![Jettison { name: "fairing".into(), mass_kg: 100.0, stage: 2, at }];
        z
    }

    /// Every number the schema declares as a field path resolves, by index
    /// and by stage or jettison name, on a mission that has it, and reads
    /// back a set value; on one that has it in another form, it is an error.
    #[test]
    fn every_declared_number_is_a_field_path() {
        let mut paths: Vec<String> = schema::fixed_numbers().into_iter().map(|(p, _)| p).collect();
        for (k, _) in schema::stage_numbers() {
            paths.push(format!("stage[1].{k}"));
            paths.push(format!("stage.core.{k}"));
        }
        for (k, _) in schema::engine_numbers() {
            paths.push(format!("stage[2].engines[0].{k}"));
            paths.push(format!("stage.upper.engines[0].{k}"));
        }
        for (k, _) in schema::jettison_numbers() {
            paths.push(format!("jettison[0].{k}"));
            paths.push(format!("jettison.fairing.{k}"));
        }
        let (mut resolved, mut refused) = (0, 0);
        let mut reached = std::collections::BTreeSet::new();
        for alt in 0..3 {
            let z = everything(alt);
            let mut laws = crate::mission::Guidance::registered();
            laws.push(crate::mission::Guidance::GravityTurn(crate::guidance::GravityTurn {
                trigger: crate::mission::KickTrigger::Altitude(1e3),
                ..Default::default()
            }));
            for g in laws {
                let mission = Mission { guidance: g, ..z.mission.clone() };
                for p in &paths {
                    let f = match FieldPath::resolve(p, &z.vehicle, &mission) {
                        Ok(f) => f,
                        Err(e) => {
                            // Refused only for a form this mission or vehicle does not have.
                            let form = [
                                "guidance",
                                "throttle_bucket",
                                "cutoff",
                                "jettison",
                                "upper",
                                "parking",
                                "j2",
                                "ignite",
                                "raan_deg",
                                "mean_motion",
                                "ascending_node_deg",
                                "window",
                            ];
                            assert!(form.iter().any(|w| p.contains(w)), "{e}");
                            assert!(!e.reason.contains("unknown"), "{e}");
                            refused += 1;
                            continue;
                        }
                    };
                    let (mut v, mut m) = (z.vehicle.clone(), mission.clone());
                    let x = f.get(&v, &m);
                    assert!(x.is_finite(), "{p}");
                    f.set(&mut v, &mut m, &mission, x * 1.25 + 1.0);
                    let back = f.get(&v, &m);
                    let want = if p.ends_with("density_factor") { 1.0 } else { x * 1.25 + 1.0 };
                    assert!((back - want).abs() <= 1e-9 * want.abs(), "{p}: {back} != {want}");
                    assert!(v != z.vehicle || m != mission || p.ends_with("density_factor"), "{p} set nothing");
                    reached.insert(p.clone());
                    resolved += 1;
                }
            }
        }
        let unreached: Vec<_> = paths.iter().filter(|p| !reached.contains(*p)).collect();
        assert!(unreached.is_empty(), "{unreached:?}");
        assert!(resolved > 150 && refused > 20, "{resolved} {refused}");
    }

    #[test]
    fn a_number_the_vehicle_has_in_another_form_says_which() {
        let z = everything(0);
        for (p, why) in [
            ("stage[1].throttle_bucket.from_s", "the throttle_bucket of stage[1] is by dynamic pressure"),
            ("stage[0].throttle_bucket.level", "stage[0] has no throttle_bucket"),
            ("stage[2].engines[0].cutoff.acceleration_g", "the cutoff of stage[2].engines[0] is by time_s"),
            ("stage[1].engines[0].cutoff.time_s", "stage[1].engines[0] has no cutoff"),
            ("jettison[0].at.time_s", "jettison[0] is at altitude_m"),
            ("jettison[1].mass_kg", "no jettison[1]: the vehicle has 1 jettisons (0 to 0)"),
            ("jettison.nose.mass_kg", "no jettison of that name"),
        ] {
            let e = FieldPath::resolve(p, &z.vehicle, &z.mission).unwrap_err();
            assert!(e.reason.starts_with(why), "{p}: {e}");
            assert!(e.known.contains("jettison[K].{mass_kg, at.time_s"), "{}", e.known);
        }
        let plain = zmap();
        for (p, why) in [
            ("mission.target.inclination_deg", "the mission sets no target.inclination_deg"),
            ("mission.upper.cycle_s", "the mission's upper-stage mode is seed"),
            ("jettison[0].mass_kg", "no jettison[0]: the vehicle has no jettisons"),
        ] {
            let e = FieldPath::resolve(p, &plain.vehicle, &plain.mission).unwrap_err();
            assert!(e.reason.starts_with(why), "{p}: {e}");
            assert!(!e.known.contains("jettison[K]"), "{}", e.known);
        }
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
