//! A parking orbit and its restart (`[mission.parking]`, issue 19 item 5):
//! the type, its rules, and the restarts it needs of the last stage.

use super::{at_most, check, fail, non_negative, positive, Mission, MissionError, Problem, Target, Upper};
use crate::check::fmt_num;
use crate::vehicle::{Field, Place, Vehicle, VehicleError};
use serde::Serialize;

/// A parking orbit (`[mission.parking]`, issue 19 item 5): the closed loop
/// flies the ascent to it and cuts off; the upper stage coasts and relights
/// (an ignition counted against `ignitions`) for the target. With the target's
/// periapsis at or below the parking apoapsis one transfer burn flies to the
/// target's apsides (a GTO); above it, the transfer burn flies to the
/// target's apoapsis and a third ignition at that apoapsis raises the
/// periapsis (a Hohmann transfer to a higher orbit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Parking {
    /// Periapsis altitude of the parking orbit, m.
    pub periapsis_altitude_m: f64,
    /// Apoapsis altitude of the parking orbit, m.
    pub apoapsis_altitude_m: f64,
    /// A fixed coast from the parking cut-off to the restart, s (`None`: the
    /// coast ends where the transfer burn puts the periapsis at the target's
    /// argument of periapsis, or at the next node when none is given).
    pub coast_s: Option<f64>,
}

impl Parking {
    /// Whether the target's periapsis lies above the parking orbit: the
    /// transfer goes to the target's apoapsis and a burn there raises the periapsis.
    pub fn two_burns(&self, target: &Target) -> bool {
        target.periapsis_altitude_m > self.apoapsis_altitude_m
    }

    /// Ignitions the upper stage needs: the ascent's, the transfer burn's,
    /// and with [`Parking::two_burns`] the apoapsis burn's.
    pub fn ignitions(&self, target: &Target) -> u32 {
        if self.two_burns(target) {
            3
        } else {
            2
        }
    }
}

/// The longest fixed coast in a parking orbit, s (ten days: beyond any
/// upper stage's life, and inside the flight's time limit's range).
pub const MAX_PARKING_COAST_S: f64 = 864_000.0;

/// Where a mission with a parking orbit turns to a target inclination the
/// site cannot launch into (issue 19 item 4): the choices the optimal
/// ascent weighs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlaneChange {
    /// The ascent flies to the parking orbit in the nearest plane the site
    /// reaches, and the transfer burn turns the rest (the closed loop's way).
    AtTheRestart,
    /// The ascent yaws into the target's plane (a dogleg), and the parking
    /// orbit lies in it.
    OnTheWayUp,
}

impl PlaneChange {
    /// In words.
    pub fn words(self) -> &'static str {
        match self {
            PlaneChange::AtTheRestart => "at the restart",
            PlaneChange::OnTheWayUp => "on the way up (a dogleg)",
        }
    }
}

impl Mission {
    /// The parking orbit: below the target, above the pad, flown by the
    /// closed loop without its own coast (or reached by a timed cut-off);
    /// a fixed coast not negative.
    pub(super) fn validate_parking(&self) -> Result<(), MissionError> {
        let Some(p) = self.targeting.parking else { return Ok(()) };
        let (peri, apo) = (p.periapsis_altitude_m, p.apoapsis_altitude_m);
        positive("parking.periapsis_m", peri)?;
        check(peri > self.launch.altitude_m, "parking.periapsis_m", peri, "must be above the launch site")?;
        positive("parking.apoapsis_m", apo)?;
        if peri > apo {
            let rule = format!("must not exceed apoapsis_m = {}", fmt_num(apo));
            return fail("parking.periapsis_m", peri, Problem::Rule(rule));
        }
        if apo > self.target.apoapsis_altitude_m {
            let rule =
                format!("must not exceed the target's apoapsis_m = {}", fmt_num(self.target.apoapsis_altitude_m));
            return fail("parking.apoapsis_m", apo, Problem::Rule(rule));
        }
        if let Some(c) = p.coast_s {
            non_negative("parking.coast_s", c)?;
            at_most("parking.coast_s", c, MAX_PARKING_COAST_S)?;
        }
        // A timed cut-off is the optimal ascent's into the parking orbit;
        // the closed loop flies the burns after it.
        match self.targeting.upper {
            Upper::ClosedLoop(c) if !c.coast => Ok(()),
            Upper::Timed(_) => Ok(()),
            _ => fail(
                "parking.apoapsis_m",
                apo,
                Problem::Rule(
                    "needs upper = { mode = \"closed-loop\" } without coast, or a timed cut-off into it (the closed loop flies each burn after it)".into(),
                ),
            ),
        }
    }

    /// The last stage's `ignitions` against the relights a parking orbit
    /// needs ([`Parking::ignitions`]): too few is the stage's error, at its key
    /// (the file loader and the flight both ask).
    pub fn check_restarts(&self, vehicle: &Vehicle) -> Result<(), VehicleError> {
        let (Some(p), Some((i, s))) = (self.targeting.parking, vehicle.stages.iter().enumerate().next_back()) else {
            return Ok(());
        };
        let need = p.ignitions(&self.target);
        match s.ignitions {
            Some(n) if n < need => Err(VehicleError::Value {
                place: Place::Stage { index: i, name: s.name.clone() },
                field: Field::Ignitions,
                value: f64::from(n),
                problem: Problem::TooSmall { limit: f64::from(need), why: RESTART_WHY },
            }),
            _ => Ok(()),
        }
    }

    /// The inclination the ascent to a parking orbit flies, rad: the
    /// target's, or, when the site cannot launch into it, the nearest the
    /// site reaches (due east or west), the plane change left to the
    /// transfer burn (issue 19 item 4). `None` without a target inclination.
    pub fn parking_inclination_rad(&self) -> Option<f64> {
        let i = self.targeting.inclination_rad?;
        let change = self.dogleg_rad();
        Some(if i < std::f64::consts::FRAC_PI_2 { i + change } else { i - change })
    }

    /// The ascent to the parking orbit as a mission of its own: the parking
    /// orbit its target, in the plane `change` puts it in (a targeted node
    /// kept), no argument of periapsis, no parking orbit. `None` without a
    /// parking orbit. The optimal ascent solves this one: with the parking
    /// orbit given, the transfer's Δv is fixed, so the most mass in the
    /// parking orbit is the most at the end.
    pub fn to_the_parking_orbit(&self, change: PlaneChange) -> Option<Mission> {
        let p = self.targeting.parking?;
        let mut leg = self.clone();
        leg.target =
            Target { apoapsis_altitude_m: p.apoapsis_altitude_m, periapsis_altitude_m: p.periapsis_altitude_m };
        leg.targeting.inclination_rad = match change {
            PlaneChange::AtTheRestart => self.parking_inclination_rad(),
            PlaneChange::OnTheWayUp => self.targeting.inclination_rad,
        };
        leg.targeting.periapsis_argument_rad = None;
        leg.targeting.parking = None;
        Some(leg)
    }
}

/// Why a parking orbit needs ignitions (the message's reason).
const RESTART_WHY: &str = "the parking orbit's restarts relight the last stage";
