//! The flags that change the mission, applied to the file's: the vehicle
//! and mission flags (body, rotation, target, launch site, inclination,
//! drag), the vacuum-phase guidance flags and the flight flags (guidance
//! program, cut-off, throttle). The result is validated by the caller,
//! once, as flown.

use crate::args::{CutoffArg, FlightArgs, GuidanceArg, MissionArgs, UpperArgs};
use crate::input::Loaded;
use crate::message::{bad, bad_flag, echo};
use anyhow::Result;
use ascent_core::body::PRESETS;
use ascent_core::guidance::{Exponential, GravityTurn};
use ascent_core::mission::{ClosedLoop, Cutoff, Guidance, KickTrigger, LaunchDirection, Mission, Target, Upper};

/// The file's mission with the mission flags applied (not yet validated).
pub(super) fn mission_flags(a: &MissionArgs, loaded: &Loaded) -> Result<Mission> {
    let f = &loaded.file;
    let mut m = f.mission.clone();
    let rotation = if a.rotation {
        true
    } else if a.no_rotation {
        false
    } else {
        f.rotation
    };
    let name = a.body.clone().unwrap_or_else(|| f.body_name.clone());
    match f.body(&name, rotation) {
        Some(b) => m.body = b,
        None => {
            let mut known: Vec<String> = PRESETS.iter().map(|s| s.to_string()).collect();
            if let Some(b) = &f.custom_body {
                known.push(b.name.clone());
            }
            let known: Vec<String> = known.iter().map(echo).collect();
            let message = format!("--body {}: unknown body (known: {})", echo(&name), known.join(", "));
            return bad_flag("--body", &name, message);
        }
    }
    if let Some(h) = a.target_altitude {
        if a.target_apoapsis.is_some() || a.target_periapsis.is_some() {
            return bad("--target-altitude cannot be combined with --target-apoapsis/--target-periapsis");
        }
        m.target = Target::circular(h);
    }
    if let Some(apo) = a.target_apoapsis {
        m.target.apoapsis_altitude_m = apo;
        if a.target_periapsis.is_none() && m.target.periapsis_altitude_m > apo {
            m.target.periapsis_altitude_m = apo;
        }
    }
    if let Some(p) = a.target_periapsis {
        m.target.periapsis_altitude_m = p;
    }
    if a.drag {
        m.drag = true;
    } else if a.no_drag {
        m.drag = false;
    }
    if let Some(lat) = a.latitude {
        m.launch.latitude_rad = lat.to_radians();
    }
    if let Some(az) = a.azimuth {
        if a.inclination.is_some() {
            return bad("--azimuth cannot be combined with --inclination (the azimuth is solved from it)");
        }
        m.launch.azimuth_rad = az.to_radians();
        // An azimuth on the command line replaces the file's inclination.
        m.targeting.inclination_rad = None;
    }
    if let Some(i) = a.inclination {
        m.targeting.inclination_rad = Some(i.to_radians());
    }
    if a.southerly {
        m.targeting.direction = LaunchDirection::Southerly;
    }
    if let (Some(i), Err(e)) = (a.inclination, m.launch_azimuth()) {
        let lat = m.launch.latitude_rad.to_degrees();
        let message = if (0.0..=180.0).contains(&i) {
            format!(
                "--inclination {i:.2} deg cannot be reached by a direct launch from latitude {lat:.2} deg: \
                 the inclination must be within {:.2} to {:.2} degrees",
                lat.abs(),
                180.0 - lat.abs()
            )
        } else {
            format!("--inclination {i}: {}", e.reason())
        };
        return bad_flag("--inclination", i, message);
    }
    Ok(m)
}

/// The vacuum-phase guidance flags applied to `m`.
fn upper_flags(a: &UpperArgs, m: &mut Mission) -> Result<()> {
    match a.upper.as_deref() {
        Some("seed") => {
            if a.engage_altitude.is_some() {
                return bad("--engage-altitude needs --upper closed-loop");
            }
            m.targeting.upper = Upper::Seed;
        }
        Some(_) if !matches!(m.targeting.upper, Upper::ClosedLoop(_)) => {
            m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
        }
        _ => {}
    }
    if a.coast {
        match &mut m.targeting.upper {
            Upper::ClosedLoop(c) => c.coast = true,
            Upper::Seed | Upper::Timed(_) => return bad("--coast needs --upper closed-loop"),
        }
    }
    if let Some(h) = a.engage_altitude {
        match &mut m.targeting.upper {
            Upper::ClosedLoop(c) => c.engage_altitude_m = Some(h),
            Upper::Seed | Upper::Timed(_) => return bad("--engage-altitude needs --upper closed-loop"),
        }
    }
    Ok(())
}

/// The flight flags (guidance, upper stage, cut-off, throttle) applied to `m`.
pub(super) fn flight_flags(a: &FlightArgs, m: &mut Mission) -> Result<()> {
    match a.guidance {
        Some(GuidanceArg::Exponential) if !matches!(m.guidance, Guidance::Exponential(..)) => {
            m.guidance = Guidance::default();
        }
        Some(GuidanceArg::GravityTurn) if !matches!(m.guidance, Guidance::GravityTurn(..)) => {
            m.guidance = Guidance::GravityTurn(GravityTurn {
                trigger: KickTrigger::Speed(50.0),
                kick_angle_rad: 5f64.to_radians(),
            });
        }
        _ => {}
    }
    if let Some(tau) = a.tau {
        match &mut m.guidance {
            Guidance::Exponential(Exponential { tau_s }) => *tau_s = tau,
            _ => return bad("--tau applies to the exponential program (add --guidance exponential)"),
        }
    }
    if a.kick_speed.is_some() || a.kick_angle.is_some() {
        match &mut m.guidance {
            Guidance::GravityTurn(GravityTurn { trigger, kick_angle_rad }) => {
                if let Some(v) = a.kick_speed {
                    *trigger = KickTrigger::Speed(v);
                }
                if let Some(a) = a.kick_angle {
                    *kick_angle_rad = a.to_radians();
                }
            }
            _ => return bad("--kick-speed/--kick-angle apply to the gravity turn (add --guidance gravity-turn)"),
        }
    }
    upper_flags(&a.upper, m)?;
    if let Some(c) = a.cutoff {
        m.cutoff = match c {
            CutoffArg::Keplerian => Cutoff::Keplerian,
            CutoffArg::FlatField => Cutoff::FlatField,
        };
    }
    if let Some(g) = a.max_accel {
        m.throttle.max_acceleration_g = Some(g);
    }
    if let Some(q) = a.max_q {
        m.throttle.max_dynamic_pressure_pa = Some(q);
    }
    Ok(())
}
