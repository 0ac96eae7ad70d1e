//! The gravity turn: a vertical rise, a pitch-over "kick" at a speed or
//! altitude, a fixed pitch until the flight-path angle has come down to it,
//! then thrust along the velocity (air-relative inside the atmosphere,
//! inertial above it). Each switch is a located event of the flight.

use super::law::{
    check, non_negative, positive, Caption, Cue, FileValue, Key, KeyError, Keys, Law, LawError, Moment, Parameter,
    Tunable, TuneContext, Watch,
};
use super::{KickTrigger, Steer, TurnMode};
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// The gravity turn. Serialised with the file's keys beside the older
/// fields: `kick_speed_m_s` or `kick_altitude_m` beside `trigger`,
/// `kick_angle_deg` beside `kick_angle_rad`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityTurn {
    /// When the pitch-over starts.
    pub trigger: KickTrigger,
    /// Tilt from the vertical held until the velocity has turned as far, rad.
    pub kick_angle_rad: f64,
}

impl Serialize for GravityTurn {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Wire {
            trigger: KickTrigger,
            #[serde(skip_serializing_if = "Option::is_none")]
            kick_speed_m_s: Option<f64>,
            #[serde(skip_serializing_if = "Option::is_none")]
            kick_altitude_m: Option<f64>,
            kick_angle_rad: f64,
            kick_angle_deg: f64,
        }
        let (kick_speed_m_s, kick_altitude_m) = match self.trigger {
            KickTrigger::Speed(v) => (Some(v), None),
            KickTrigger::Altitude(h) => (None, Some(h)),
        };
        Wire {
            trigger: self.trigger,
            kick_speed_m_s,
            kick_altitude_m,
            kick_angle_rad: self.kick_angle_rad,
            kick_angle_deg: super::file_degrees(self.kick_angle_rad),
        }
        .serialize(s)
    }
}

impl Default for GravityTurn {
    fn default() -> Self {
        GravityTurn { trigger: KickTrigger::Speed(50.0), kick_angle_rad: 5f64.to_radians() }
    }
}

impl GravityTurn {
    /// The law from its keys: the kick at `kick_speed_m_s` or
    /// `kick_altitude_m` (50 m/s when neither is given; the parser refuses
    /// both, [`Law::alternatives`]), tilted `kick_angle_deg` (5°).
    pub fn read(keys: &mut dyn Keys) -> Result<GravityTurn, KeyError> {
        let d = GravityTurn::default();
        let trigger = match (keys.number("kick_speed_m_s"), keys.number("kick_altitude_m")) {
            (Some(v), _) => KickTrigger::Speed(v),
            (None, Some(h)) => KickTrigger::Altitude(h),
            (None, None) => d.trigger,
        };
        let kick_angle_rad = keys.number("kick_angle_deg").map_or(d.kick_angle_rad, f64::to_radians);
        Ok(GravityTurn { trigger, kick_angle_rad })
    }
}

impl Law for GravityTurn {
    fn program(&self) -> &'static str {
        "gravity-turn"
    }

    fn keys(&self) -> &'static [Key] {
        const KEYS: [Key; 3] =
            [Key::number("kick_speed_m_s"), Key::number("kick_altitude_m"), Key::number("kick_angle_deg")];
        &KEYS
    }

    fn alternatives(&self) -> &'static [&'static str] {
        &["kick_speed_m_s", "kick_altitude_m"]
    }

    fn steer(&self, turn: TurnMode, inside_atmosphere: bool, has_atmosphere: bool) -> Steer<'_> {
        match turn {
            TurnMode::Vertical => Steer::Vertical,
            TurnMode::PitchOver => Steer::FixedPitch(FRAC_PI_2 - self.kick_angle_rad),
            TurnMode::Follow => {
                if inside_atmosphere || !has_atmosphere {
                    Steer::SurfacePrograde
                } else {
                    Steer::Prograde
                }
            }
        }
    }

    fn next_event(&self, now: &Moment) -> Option<(Watch, Cue)> {
        match now.turn {
            TurnMode::Vertical => match self.trigger {
                KickTrigger::Speed(v) => Some((Watch::SurfaceSpeedUp(v), Cue::Kick)),
                KickTrigger::Altitude(h) => Some((Watch::AltitudeUp(h), Cue::Kick)),
            },
            TurnMode::PitchOver => Some((Watch::FlightPathAngleDown(FRAC_PI_2 - self.kick_angle_rad), Cue::CaughtUp)),
            TurnMode::Follow => None,
        }
    }

    fn kicked_on_the_pad(&self, pad_altitude_m: f64) -> bool {
        match self.trigger {
            KickTrigger::Speed(v) => v <= 0.0,
            KickTrigger::Altitude(h) => h <= pad_altitude_m,
        }
    }

    fn validate(&self) -> Result<(), LawError> {
        match self.trigger {
            KickTrigger::Speed(v) => non_negative("guidance.kick_speed_m_s", v)?,
            KickTrigger::Altitude(h) => non_negative("guidance.kick_altitude_m", h)?,
        }
        let deg = self.kick_angle_rad.to_degrees();
        positive("guidance.kick_angle_deg", deg)?;
        check(self.kick_angle_rad < FRAC_PI_2, "guidance.kick_angle_deg", deg, "must be below 90")
    }

    fn parameters(&self) -> Vec<Parameter> {
        let trigger = match self.trigger {
            KickTrigger::Speed(v) => Parameter { name: "kick_speed_m_s".into(), value: v },
            KickTrigger::Altitude(h) => Parameter { name: "kick_altitude_m".into(), value: h },
        };
        vec![trigger, Parameter { name: "kick_angle_deg".into(), value: self.kick_angle_rad.to_degrees() }]
    }

    fn file_keys(&self) -> Vec<(&'static str, FileValue)> {
        let kick = match self.trigger {
            KickTrigger::Speed(v) => ("kick_speed_m_s", FileValue::Number(v)),
            KickTrigger::Altitude(h) => ("kick_altitude_m", FileValue::Number(h)),
        };
        vec![kick, ("kick_angle_deg", FileValue::Radians(self.kick_angle_rad))]
    }

    fn set(&mut self, name: &str, value: f64) -> bool {
        match (name, &mut self.trigger) {
            ("kick_speed_m_s", KickTrigger::Speed(v)) => *v = value,
            ("kick_altitude_m", KickTrigger::Altitude(h)) => *h = value,
            ("kick_angle_deg", _) => self.kick_angle_rad = value.to_radians(),
            _ => return false,
        }
        true
    }

    fn choose(&mut self, name: &str, value: f64) -> bool {
        match name {
            "kick_speed_m_s" => self.trigger = KickTrigger::Speed(value),
            "kick_altitude_m" => self.trigger = KickTrigger::Altitude(value),
            _ => return self.set(name, value),
        }
        true
    }

    /// Kick speed ∈ [5, 300] m/s (log) or kick altitude ∈ pad + [50, 20 000]
    /// m (log); kick angle ∈ [0.1°, 45°] (log: the knife edge is relative).
    fn tunables(&self, ctx: &TuneContext) -> Vec<Tunable> {
        let trigger = match self.trigger {
            KickTrigger::Altitude(_) => {
                let pad = ctx.pad_altitude_m;
                Tunable { name: "kick_altitude_m".into(), lower: pad + 50.0, upper: pad + 20_000.0, log: true }
            }
            KickTrigger::Speed(_) => Tunable { name: "kick_speed_m_s".into(), lower: 5.0, upper: 300.0, log: true },
        };
        vec![trigger, Tunable { name: "kick_angle_deg".into(), lower: 0.1, upper: 45.0, log: true }]
    }

    fn caption(&self) -> Vec<Caption> {
        let mut c = vec![
            Caption::Text("gravity turn, "),
            Caption::Fixed(self.kick_angle_rad.to_degrees(), 2),
            Caption::Text(" deg kick at "),
        ];
        match self.trigger {
            KickTrigger::Speed(v) => c.extend([Caption::Number(v), Caption::Text(" m/s")]),
            KickTrigger::Altitude(h) => c.push(Caption::Altitude(h)),
        }
        c
    }
}
