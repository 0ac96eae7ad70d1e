//! How a declared number is read from and written to the built vehicle and
//! mission, in the key's unit (`_deg` in degrees, an Isp in seconds).
//!
//! A setter only writes the number: the variant is then checked by the one
//! home of the rules (`Vehicle::validate`, `Mission::validate`).

use super::{exponential_numbers, Access, BucketKey, CutoffKey, EngineKey, JettisonKey, TriggerKey};
use crate::atmosphere::Atmosphere;
use crate::body::G0;
use crate::mission::{Mission, Upper};
use crate::vehicle::sequence::{BucketWindow, CutoffAt, JettisonAt, StageEvents};
use crate::vehicle::trigger::Trigger;
use crate::vehicle::Vehicle;

/// Where a stage, engine or jettison key is: 0-based stage, engine-group
/// and jettison indices (ignored by the other keys).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Slot {
    /// Stage index.
    pub stage: usize,
    /// Engine-group index within the stage.
    pub engine: usize,
    /// Index of the `[[jettison]]`.
    pub jettison: usize,
}

impl Access {
    /// The number in `vehicle`/`mission`, in the key's unit
    /// (`body.atmosphere.density_factor` is 1 on the base); NaN when the
    /// slot or the variant has none.
    pub fn get(self, at: Slot, vehicle: &Vehicle, mission: &Mission) -> f64 {
        match self {
            Access::Payload => vehicle.payload_kg,
            Access::DragCoefficient => vehicle.aero.drag_coefficient,
            Access::ReferenceArea => vehicle.aero.reference_area_m2,
            Access::Diameter => (4.0 * vehicle.aero.reference_area_m2 / std::f64::consts::PI).sqrt(),
            Access::DryMass => vehicle.stages.get(at.stage).map_or(f64::NAN, |s| s.dry_mass_kg),
            Access::Propellant => vehicle.stages.get(at.stage).map_or(f64::NAN, |s| s.propellant_kg),
            Access::Engine(k) => {
                let Some(e) = vehicle.stages.get(at.stage).and_then(|s| s.engines.get(at.engine)) else {
                    return f64::NAN;
                };
                match k {
                    EngineKey::MassFlow => e.mass_flow_kg_s,
                    EngineKey::VeSl => e.exhaust_velocity_sl_m_s,
                    EngineKey::VeVac => e.exhaust_velocity_vac_m_s,
                    EngineKey::IspSl => e.exhaust_velocity_sl_m_s / G0,
                    EngineKey::IspVac => e.exhaust_velocity_vac_m_s / G0,
                    EngineKey::ThrustVac => e.mass_flow_kg_s * e.exhaust_velocity_vac_m_s,
                }
            }
            Access::WetMass => vehicle.stages.get(at.stage).map_or(f64::NAN, |s| s.dry_mass_kg + s.propellant_kg),
            Access::CoastBefore | Access::Bucket(_) | Access::Cutoff(_) | Access::Jettison(_) | Access::Trigger(_) => {
                self.sequence_number(at, vehicle)
            }
            Access::StageBallistic if at.stage < vehicle.stages.len() => vehicle.stage_ballistic_coefficient(at.stage),
            Access::StageBallistic => f64::NAN,
            _ => self.mission_number(mission),
        }
    }

    /// A number of the vehicle's event plan (a stage's coast, bucket and
    /// cut-offs, a jettison), in the key's unit; NaN where it has none.
    fn sequence_number(self, at: Slot, vehicle: &Vehicle) -> f64 {
        let events = vehicle.sequence.stage(at.stage);
        let bucket = events.and_then(|e| e.bucket);
        let cutoff = events.and_then(|e| e.cutoffs.iter().find(|c| c.engine == at.engine)).map(|c| c.at);
        let jettison = vehicle.sequence.jettisons.get(at.jettison);
        let nan = f64::NAN;
        match self {
            // A stage without events (the parser keeps none when all are default) coasts 0 s.
            Access::CoastBefore if at.stage < vehicle.stages.len() => events.map_or(0.0, |e| e.coast_before_s),
            Access::Bucket(k) => match (k, bucket.map(|b| (b.level, b.window))) {
                (BucketKey::Level, Some((level, _))) => level,
                (BucketKey::FromQ, Some((_, BucketWindow::DynamicPressure { from_pa, .. }))) => from_pa,
                (BucketKey::ToQ, Some((_, BucketWindow::DynamicPressure { to_pa, .. }))) => to_pa,
                (BucketKey::FromTime, Some((_, BucketWindow::Time { from_s, .. }))) => from_s,
                (BucketKey::ToTime, Some((_, BucketWindow::Time { to_s, .. }))) => to_s,
                _ => nan,
            },
            Access::Cutoff(k) => match (k, cutoff) {
                (CutoffKey::Time, Some(CutoffAt::Time(t))) => t,
                (CutoffKey::Acceleration, Some(CutoffAt::AccelerationG(a))) => a,
                _ => nan,
            },
            Access::Trigger(k) => match (k, events.and_then(|e| e.ignite), events.and_then(|e| e.separate)) {
                (TriggerKey::IgniteTime, Some(Trigger::Time(x)), _)
                | (TriggerKey::IgniteAltitude, Some(Trigger::Altitude(x)), _)
                | (TriggerKey::SeparateTime, _, Some(Trigger::Time(x))) => x,
                _ => nan,
            },
            Access::Jettison(k) => match (k, jettison.map(|j| (j.mass_kg, j.at))) {
                (JettisonKey::Mass, Some((m, _))) => m,
                (JettisonKey::Time, Some((_, JettisonAt::Time(t)))) => t,
                (JettisonKey::Altitude, Some((_, JettisonAt::Altitude(h)))) => h,
                (JettisonKey::DynamicPressure, Some((_, JettisonAt::DynamicPressureBelow(q)))) => q,
                (JettisonKey::Ballistic, Some(_)) => vehicle.jettison_ballistic_coefficient(at.jettison),
                _ => nan,
            },
            _ => nan,
        }
    }

    /// Write a number of the vehicle's event plan (see [`Access::sequence_number`]);
    /// nothing where the plan has no such number.
    fn set_sequence(self, at: Slot, vehicle: &mut Vehicle, value: f64) {
        if let Access::Jettison(k) = self {
            if k == JettisonKey::Ballistic {
                let s = &mut vehicle.sequence;
                if at.jettison < s.jettisons.len() {
                    if s.jettison_ballistic_kg_m2.len() <= at.jettison {
                        s.jettison_ballistic_kg_m2.resize(at.jettison + 1, None);
                    }
                    s.jettison_ballistic_kg_m2[at.jettison] = Some(value);
                }
                return;
            }
            let Some(j) = vehicle.sequence.jettisons.get_mut(at.jettison) else { return };
            match (k, &mut j.at) {
                (JettisonKey::Mass, _) => j.mass_kg = value,
                (JettisonKey::Time, JettisonAt::Time(t))
                | (JettisonKey::Altitude, JettisonAt::Altitude(t))
                | (JettisonKey::DynamicPressure, JettisonAt::DynamicPressureBelow(t)) => *t = value,
                _ => {}
            }
            return;
        }
        if at.stage >= vehicle.stages.len() {
            return;
        }
        let stages = &mut vehicle.sequence.stages;
        if matches!(self, Access::CoastBefore | Access::StageBallistic) && stages.len() <= at.stage {
            stages.resize(at.stage + 1, StageEvents::default());
        }
        let Some(events) = stages.get_mut(at.stage) else { return };
        match self {
            Access::CoastBefore => events.coast_before_s = value,
            Access::StageBallistic => events.ballistic_coefficient_kg_m2 = Some(value),
            Access::Bucket(k) => {
                let Some(b) = &mut events.bucket else { return };
                match (k, &mut b.window) {
                    (BucketKey::Level, _) => b.level = value,
                    (BucketKey::FromQ, BucketWindow::DynamicPressure { from_pa: x, .. })
                    | (BucketKey::ToQ, BucketWindow::DynamicPressure { to_pa: x, .. })
                    | (BucketKey::FromTime, BucketWindow::Time { from_s: x, .. })
                    | (BucketKey::ToTime, BucketWindow::Time { to_s: x, .. }) => *x = value,
                    _ => {}
                }
            }
            Access::Trigger(k) => match (k, &mut events.ignite, &mut events.separate) {
                (TriggerKey::IgniteTime, Some(Trigger::Time(x)), _)
                | (TriggerKey::IgniteAltitude, Some(Trigger::Altitude(x)), _)
                | (TriggerKey::SeparateTime, _, Some(Trigger::Time(x))) => *x = value,
                _ => {}
            },
            Access::Cutoff(k) => {
                let Some(c) = events.cutoffs.iter_mut().find(|c| c.engine == at.engine) else { return };
                match (k, &mut c.at) {
                    (CutoffKey::Time, CutoffAt::Time(x)) | (CutoffKey::Acceleration, CutoffAt::AccelerationG(x)) => {
                        *x = value
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }

    /// The number as the model holds it: radians for a `_deg` key (a
    /// writer writes the degrees that convert back to these very radians),
    /// else [`Access::get`].
    pub fn get_si(self, at: Slot, vehicle: &Vehicle, mission: &Mission) -> f64 {
        match self {
            Access::Latitude => mission.launch.latitude_rad,
            Access::Longitude => mission.launch.longitude_rad,
            Access::Azimuth => mission.launch.azimuth_rad,
            Access::Inclination => mission.targeting.inclination_rad.unwrap_or(f64::NAN),
            Access::Node => mission.targeting.node_rad.unwrap_or(f64::NAN),
            Access::Raan => mission.schedule.raan.map_or(f64::NAN, |r| r.raan_rad),
            Access::PeriapsisArgument => mission.targeting.periapsis_argument_rad.unwrap_or(f64::NAN),
            _ => self.get(at, vehicle, mission),
        }
    }

    /// A number of the mission (`mission.*` and `body.*` keys) as
    /// [`Access::get_si`] gives it, without a vehicle; `None` for a key of
    /// the vehicle or one the mission does not have.
    pub fn get_si_in(self, mission: &Mission) -> Option<f64> {
        let x = match self {
            Access::Latitude => mission.launch.latitude_rad,
            Access::Longitude => mission.launch.longitude_rad,
            Access::Azimuth => mission.launch.azimuth_rad,
            Access::Inclination => mission.targeting.inclination_rad.unwrap_or(f64::NAN),
            Access::Node => mission.targeting.node_rad.unwrap_or(f64::NAN),
            Access::Raan => mission.schedule.raan.map_or(f64::NAN, |r| r.raan_rad),
            Access::PeriapsisArgument => mission.targeting.periapsis_argument_rad.unwrap_or(f64::NAN),
            _ => self.mission_number(mission),
        };
        (!x.is_nan()).then_some(x)
    }

    /// A number of the mission, in the key's unit; NaN for the vehicle's.
    fn mission_number(self, mission: &Mission) -> f64 {
        let atm = exponential_numbers(&mission.body.atmosphere);
        let closed_loop = match mission.targeting.upper {
            Upper::ClosedLoop(c) => Some(c),
            Upper::Seed | Upper::Timed(_) => None,
        };
        let parking = mission.targeting.parking;
        match self {
            Access::Inclination => mission.targeting.inclination_rad.map_or(f64::NAN, f64::to_degrees),
            Access::Node => mission.targeting.node_rad.map_or(f64::NAN, f64::to_degrees),
            Access::Raan => mission.schedule.raan.map_or(f64::NAN, |r| r.raan_rad.to_degrees()),
            Access::WindowWidth => mission.schedule.window_s.unwrap_or(f64::NAN),
            Access::RaanMeanMotion => mission
                .schedule
                .raan
                .and_then(|r| r.mean_motion_rad_s)
                .map_or(f64::NAN, |n| n * 86_400.0 / std::f64::consts::TAU),
            Access::PeriapsisArgument => mission.targeting.periapsis_argument_rad.map_or(f64::NAN, f64::to_degrees),
            Access::EngageAltitude => closed_loop.and_then(|c| c.engage_altitude_m).unwrap_or(f64::NAN),
            Access::UpperCycle => closed_loop.map_or(f64::NAN, |c| c.cycle_s),
            Access::UpperCycleFraction => closed_loop.map_or(f64::NAN, |c| c.cycle_fraction),
            Access::UpperCutoff => match mission.targeting.upper {
                Upper::Timed(t) => t.cutoff_s,
                _ => f64::NAN,
            },
            Access::TargetApoapsis | Access::TargetAltitude => mission.target.apoapsis_altitude_m,
            Access::TargetPeriapsis => mission.target.periapsis_altitude_m,
            Access::ParkingApoapsis | Access::ParkingAltitude => parking.map_or(f64::NAN, |p| p.apoapsis_altitude_m),
            Access::ParkingPeriapsis => parking.map_or(f64::NAN, |p| p.periapsis_altitude_m),
            Access::ParkingCoast => parking.and_then(|p| p.coast_s).unwrap_or(f64::NAN),
            Access::Latitude => mission.launch.latitude_rad.to_degrees(),
            Access::Longitude => mission.launch.longitude_rad.to_degrees(),
            Access::LaunchAltitude => mission.launch.altitude_m,
            Access::Azimuth => mission.launch.azimuth_rad.to_degrees(),
            Access::Law(key) => mission.guidance.law().get(key).unwrap_or(f64::NAN),
            Access::MaxAcceleration => mission.throttle.max_acceleration_g.unwrap_or(f64::NAN),
            Access::MaxDynamicPressure => mission.throttle.max_dynamic_pressure_pa.unwrap_or(f64::NAN),
            Access::PathMaxQ => mission.path.max_q_pa.unwrap_or(f64::NAN),
            Access::PathMaxQAlpha => mission.path.max_q_alpha_pa_rad.unwrap_or(f64::NAN),
            Access::PathMaxAcceleration => mission.path.max_acceleration_g.unwrap_or(f64::NAN),
            Access::PathMinAltitude => mission.path.floor_m(&mission.body).unwrap_or(f64::NAN),
            Access::PathVerticalRise => mission.path.vertical_rise_s.unwrap_or(f64::NAN),
            Access::Gm => mission.body.mu_m3_s2,
            Access::Radius => mission.body.radius_m,
            Access::RotationPeriod => 2.0 * std::f64::consts::PI / mission.body.rotation_rate_rad_s,
            Access::J2 => mission.body.oblateness.map_or(f64::NAN, |o| o.j2),
            Access::J2Radius => mission.body.oblateness.map_or(f64::NAN, |o| o.reference_radius_m),
            Access::Flattening => mission.body.flattening.unwrap_or(f64::NAN),
            Access::DensityFactor => 1.0,
            Access::WindScale => mission.wind.scale,
            Access::Density => atm.map_or(f64::NAN, |a| a.0),
            Access::Pressure => atm.map_or(f64::NAN, |a| a.1),
            Access::ScaleHeight => atm.map_or(f64::NAN, |a| a.2),
            Access::AtmosphereTop => atm.map_or(f64::NAN, |a| a.3),
            Access::None
            | Access::Payload
            | Access::DragCoefficient
            | Access::ReferenceArea
            | Access::Diameter
            | Access::DryMass
            | Access::Propellant
            | Access::WetMass
            | Access::CoastBefore
            | Access::StageBallistic
            | Access::Bucket(_)
            | Access::Cutoff(_)
            | Access::Trigger(_)
            | Access::Jettison(_)
            | Access::Engine(_) => f64::NAN,
        }
    }

    /// Write an upper-stage mode's number (the mission's mode must have it).
    fn set_upper(self, mission: &mut Mission, value: f64) {
        match (&mut mission.targeting.upper, self) {
            (Upper::ClosedLoop(c), Access::UpperCycle) => c.cycle_s = value,
            (Upper::ClosedLoop(c), Access::UpperCycleFraction) => c.cycle_fraction = value,
            (Upper::ClosedLoop(c), Access::EngageAltitude) => c.engage_altitude_m = Some(value),
            (Upper::Timed(t), Access::UpperCutoff) => t.cutoff_s = value,
            _ => {}
        }
    }

    /// Write a number of the body's atmosphere (a factor multiplies `base`'s density).
    fn set_atmosphere(self, mission: &mut Mission, base: &Mission, value: f64) {
        match self {
            Access::DensityFactor => match (&mut mission.body.atmosphere, &base.body.atmosphere) {
                (Atmosphere::Exponential { surface_density_kg_m3, .. }, b) => {
                    *surface_density_kg_m3 = exponential_numbers(b).map_or(f64::NAN, |a| a.0) * value
                }
                (
                    Atmosphere::Us1976 { density_factor, .. } | Atmosphere::KerbinKsp { density_factor },
                    Atmosphere::Us1976 { density_factor: b, .. } | Atmosphere::KerbinKsp { density_factor: b },
                ) => *density_factor = b * value,
                _ => {}
            },
            Access::Density | Access::Pressure | Access::ScaleHeight | Access::AtmosphereTop => {
                if let Atmosphere::Exponential {
                    surface_density_kg_m3,
                    surface_pressure_pa,
                    scale_height_m,
                    top_altitude_m,
                } = &mut mission.body.atmosphere
                {
                    match self {
                        Access::Density => *surface_density_kg_m3 = value,
                        Access::Pressure => *surface_pressure_pa = value,
                        Access::ScaleHeight => *scale_height_m = value,
                        _ => *top_altitude_m = value,
                    }
                }
            }
            _ => {}
        }
    }

    /// Write a number of `[mission.launch]` (in the key's unit).
    fn set_launch(self, mission: &mut Mission, value: f64) {
        let l = &mut mission.launch;
        match self {
            Access::Latitude => l.latitude_rad = value.to_radians(),
            Access::Longitude => l.longitude_rad = value.to_radians(),
            Access::LaunchAltitude => l.altitude_m = value,
            Access::Azimuth => l.azimuth_rad = value.to_radians(),
            _ => {}
        }
    }

    /// Write a number of the launch's schedule (the mission must have the
    /// RAAN or the window it belongs to).
    fn set_schedule(self, mission: &mut Mission, value: f64) {
        let s = &mut mission.schedule;
        match (self, &mut s.raan) {
            (Access::Raan, Some(r)) => r.raan_rad = value.to_radians(),
            (Access::RaanMeanMotion, Some(r)) => r.mean_motion_rad_s = Some(value * std::f64::consts::TAU / 86_400.0),
            (Access::WindowWidth, _) if s.window_s.is_some() => s.window_s = Some(value),
            _ => {}
        }
    }

    /// Write a `[mission.path]` limit (switching it on).
    fn set_path(self, mission: &mut Mission, value: f64) {
        let p = &mut mission.path;
        match self {
            Access::PathMaxQ => p.max_q_pa = Some(value),
            Access::PathMaxQAlpha => p.max_q_alpha_pa_rad = Some(value),
            Access::PathMaxAcceleration => p.max_acceleration_g = Some(value),
            Access::PathMinAltitude => p.min_altitude = crate::mission::AltitudeFloor::Altitude(value),
            Access::PathVerticalRise => p.vertical_rise_s = Some(value),
            _ => {}
        }
    }

    /// The target angle (inclination, node, argument of periapsis) this key is.
    fn target_angle(self, mission: &mut Mission) -> Option<&mut Option<f64>> {
        let t = &mut mission.targeting;
        match self {
            Access::Inclination => Some(&mut t.inclination_rad),
            Access::Node => Some(&mut t.node_rad),
            Access::PeriapsisArgument => Some(&mut t.periapsis_argument_rad),
            _ => None,
        }
    }

    /// Write `value` (in the key's unit) into `vehicle`/`mission`. `base`
    /// is the unmodified mission, which a factor multiplies.
    pub fn set(self, at: Slot, vehicle: &mut Vehicle, mission: &mut Mission, base: &Mission, value: f64) {
        match self {
            Access::None => {}
            Access::Payload => vehicle.payload_kg = value,
            Access::DragCoefficient => vehicle.aero.drag_coefficient = value,
            Access::ReferenceArea => vehicle.aero.reference_area_m2 = value,
            Access::Diameter => vehicle.aero.reference_area_m2 = std::f64::consts::PI * value * value / 4.0,
            Access::DryMass | Access::Propellant => {
                if let Some(s) = vehicle.stages.get_mut(at.stage) {
                    *(if self == Access::DryMass { &mut s.dry_mass_kg } else { &mut s.propellant_kg }) = value;
                }
            }
            Access::Engine(k) => {
                let Some(e) = vehicle.stages.get_mut(at.stage).and_then(|s| s.engines.get_mut(at.engine)) else {
                    return;
                };
                match k {
                    EngineKey::MassFlow => e.mass_flow_kg_s = value,
                    EngineKey::VeSl => e.exhaust_velocity_sl_m_s = value,
                    EngineKey::VeVac => e.exhaust_velocity_vac_m_s = value,
                    EngineKey::IspSl => e.exhaust_velocity_sl_m_s = value * G0,
                    EngineKey::IspVac => e.exhaust_velocity_vac_m_s = value * G0,
                    EngineKey::ThrustVac => e.mass_flow_kg_s = value / e.exhaust_velocity_vac_m_s,
                }
            }
            Access::WetMass => {
                if let Some(s) = vehicle.stages.get_mut(at.stage) {
                    s.propellant_kg = value - s.dry_mass_kg;
                }
            }
            Access::CoastBefore
            | Access::StageBallistic
            | Access::Bucket(_)
            | Access::Cutoff(_)
            | Access::Trigger(_)
            | Access::Jettison(_) => self.set_sequence(at, vehicle, value),
            Access::Inclination | Access::Node | Access::PeriapsisArgument => {
                if let Some(a) = self.target_angle(mission) {
                    *a = Some(value.to_radians());
                }
            }
            Access::EngageAltitude | Access::UpperCycle | Access::UpperCycleFraction | Access::UpperCutoff => {
                self.set_upper(mission, value)
            }
            Access::TargetApoapsis => mission.target.apoapsis_altitude_m = value,
            Access::TargetPeriapsis => mission.target.periapsis_altitude_m = value,
            Access::TargetAltitude => {
                mission.target.apoapsis_altitude_m = value;
                mission.target.periapsis_altitude_m = value;
            }
            Access::ParkingApoapsis | Access::ParkingPeriapsis | Access::ParkingAltitude | Access::ParkingCoast => {
                let Some(p) = &mut mission.targeting.parking else { return };
                match self {
                    Access::ParkingApoapsis => p.apoapsis_altitude_m = value,
                    Access::ParkingPeriapsis => p.periapsis_altitude_m = value,
                    Access::ParkingCoast => p.coast_s = Some(value),
                    _ => (p.apoapsis_altitude_m, p.periapsis_altitude_m) = (value, value),
                }
            }
            Access::Latitude | Access::Longitude | Access::LaunchAltitude | Access::Azimuth => {
                self.set_launch(mission, value)
            }
            Access::Law(key) => {
                mission.guidance.law_mut().set(key, value);
            }
            Access::MaxAcceleration => mission.throttle.max_acceleration_g = Some(value),
            Access::MaxDynamicPressure => mission.throttle.max_dynamic_pressure_pa = Some(value),
            Access::PathMaxQ
            | Access::PathMaxQAlpha
            | Access::PathMaxAcceleration
            | Access::PathMinAltitude
            | Access::PathVerticalRise => self.set_path(mission, value),
            Access::Gm => mission.body.mu_m3_s2 = value,
            Access::Radius => mission.body.radius_m = value,
            // A period of ±inf (or a rate of 0) is no rotation; 0 s gives an
            // infinite rate, which the body's rule refuses.
            Access::RotationPeriod => mission.body.rotation_rate_rad_s = 2.0 * std::f64::consts::PI / value,
            Access::J2 | Access::J2Radius => {
                if let Some(o) = &mut mission.body.oblateness {
                    *(if self == Access::J2 { &mut o.j2 } else { &mut o.reference_radius_m }) = value;
                }
            }
            Access::Flattening => {
                if let Some(f) = &mut mission.body.flattening {
                    *f = value;
                }
            }
            Access::DensityFactor
            | Access::Density
            | Access::Pressure
            | Access::ScaleHeight
            | Access::AtmosphereTop => self.set_atmosphere(mission, base, value),
            Access::WindScale => mission.wind.scale = value,
            Access::Raan | Access::RaanMeanMotion | Access::WindowWidth => self.set_schedule(mission, value),
        }
    }
}
