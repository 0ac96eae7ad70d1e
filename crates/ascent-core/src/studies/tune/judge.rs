//! How a flight is judged: the propellant left, the miss, the bounds.

use super::types::*;
use crate::flight::{self, Flight, FlightError, Outcome, Sample, TelemetrySink};
use crate::mission::{Mission, Options};
use crate::orbit::apsides;
use crate::roots::{self, Bracket};
use crate::staging;
use crate::vector::Vec3;
use crate::vehicle::Vehicle;
use std::ops::ControlFlow;

/// The target inclination of `mission`, deg (`target.inclination_deg`),
/// `None` when the mission flies a plane of its azimuth: the one place the
/// tuner reads it.
pub(super) fn target_inclination_deg(mission: &Mission) -> Option<f64> {
    mission.targeting.inclination_rad.map(f64::to_degrees)
}

/// Largest inclination miss that counts as reached, deg (issue 9: 0.05°).
pub const INCLINATION_TOLERANCE_DEG: f64 = 0.05;

/// Speed on a conic with apsides `r` and `r_other` at apsis `r`:
/// v = √(2μ·r_other / (r·(r + r_other))) (vis-viva, S2-2.20, at an apsis).
pub(super) fn apsis_speed(mu: f64, r: f64, r_other: f64) -> f64 {
    (2.0 * mu * r_other / (r * (r + r_other))).sqrt()
}

/// Impulsive Δv from the conic of apsides radii (`rp`, `ra`) to the target
/// apsides radii (`target_p`, `target_a`) by two tangential impulses, the
/// cheaper order of: at `rp` move the far apsis to `target_a`, then there
/// move the near one to `target_p`; or at `ra` move the near apsis to
/// `target_p`, then there the far one to `target_a`. m, m³/s² → m/s.
/// (Coplanar: a plane change, once there is an inclination target, is not in it.)
pub fn apsides_dv(mu: f64, rp: f64, ra: f64, target_p: f64, target_a: f64) -> f64 {
    let v = |r: f64, other: f64| apsis_speed(mu, r, other);
    let first = (v(rp, target_a) - v(rp, ra)).abs() + (v(target_a, target_p) - v(target_a, rp)).abs();
    let second = (v(ra, target_p) - v(ra, rp)).abs() + (v(target_p, target_a) - v(target_p, ra)).abs();
    first.min(second)
}

/// How far below every flight that ended in space a flight that ended on
/// the ground (or never lifted off, or ran out of time) ranks, kg of merit.
pub(super) const IMPACT_PENALTY_KG: f64 = 1e9;

/// A miss Δv beyond this is taken as this (a flight that fell back on the
/// pad has a near-radial conic whose apsis Δv is unbounded), m/s.
pub(super) const MAX_MISS_DV_M_S: f64 = 1e5;

/// Propellant left in the stages still attached at the end of `f`, kg.
pub fn propellant_left_kg(f: &Flight) -> f64 {
    f.propellant_left_kg()
}

/// The propellant that spending `dv_m_s` along `walk` takes at full throttle
/// in vacuum (Tsiolkovsky along the staging walk, S2-1.9), kg; `Err(missing)`
/// with the Δv the stages cannot give, m/s.
pub(super) fn propellant_for_dv(walk: staging::Burns<'_>, dv_m_s: f64) -> Result<f64, f64> {
    let mut remaining = dv_m_s;
    let mut spent = 0.0;
    // Every burn empties a stage: the walk ends after at most n burns.
    for b in walk {
        if remaining <= 0.0 {
            break;
        }
        let ve = b.exhaust_velocity_vac_m_s();
        if b.dv_vac_m_s >= remaining {
            return Ok(spent + b.mass_start_kg * (1.0 - (-remaining / ve).exp()));
        }
        remaining -= b.dv_vac_m_s;
        spent += b.propellant_kg;
    }
    if remaining <= 0.0 {
        Ok(spent)
    } else {
        Err(remaining)
    }
}

/// Ideal vacuum Δv of `v` from the pad with payload `payload_kg` (S2-1.9
/// along the staging walk), m/s.
pub(super) fn pad_dv(v: &Vehicle, payload_kg: f64) -> f64 {
    let mut w = v.clone();
    w.payload_kg = payload_kg;
    staging::burns(&w, &staging::pad_state(&w)).map(|b| b.dv_vac_m_s).sum()
}

/// The payload whose removal adds `dv_m_s` to the vehicle's ideal Δv from
/// the pad, kg; `None` when removing all of it does not.
pub fn payload_for_dv(v: &Vehicle, dv_m_s: f64) -> Option<f64> {
    if dv_m_s.is_nan() || dv_m_s <= 0.0 {
        return Some(0.0);
    }
    let p = v.payload_kg;
    let base = pad_dv(v, p);
    let f = |x: f64| Ok::<f64, ()>(pad_dv(v, p - x) - base - dv_m_s);
    let fb = f(p).ok()?;
    if fb < 0.0 || p <= 0.0 {
        return None;
    }
    let settings = roots::IllinoisSettings { x_tolerance: 1e-6 * p.max(1.0), ..roots::IllinoisSettings::default() };
    let root = roots::illinois(f, |y| y < 0.0, Bracket { a: 0.0, fa: -dv_m_s, b: p, fb }, &settings).ok()?;
    // The root lies in the final bracket; its upper end buys at least dv.
    Some(root.bracket.b)
}

/// The largest sensed acceleration (thrust and drag over mass) of a flight,
/// g0, from its samples. The peak comes just before an event (a burnout, a
/// throttle limit engaging), whose own sample shows the state after it; so
/// at an event the force of the last two samples since the event before
/// (one configuration of engines) is extrapolated linearly to the event's
/// time — never downwards — and divided by the mass at the event.
#[derive(Default)]
pub(super) struct PeakAcceleration {
    pub(super) peak_g: f64,
    /// (time s, force over g0 kg) of the last two samples with thrust
    /// since the last event, newest last.
    pub(super) history: [Option<(f64, f64)>; 2],
}

impl TelemetrySink for PeakAcceleration {
    fn sample(&mut self, s: &Sample) -> ControlFlow<()> {
        self.peak_g = self.peak_g.max(s.acceleration_g);
        if s.event.is_some() {
            if let [older, Some((t1, f1))] = self.history {
                let slope = match older {
                    Some((t0, f0)) if t1 > t0 => ((f1 - f0) / (t1 - t0)).max(0.0),
                    _ => 0.0,
                };
                if s.t_s > t1 && s.mass_kg > 0.0 {
                    let f = f1 + slope * (s.t_s - t1);
                    self.peak_g = self.peak_g.max(f / s.mass_kg);
                }
            }
            self.history = [None, None];
        }
        if s.thrust_n > 0.0 {
            self.history = [self.history[1], Some((s.t_s, s.acceleration_g * s.mass_kg))];
        }
        ControlFlow::Continue(())
    }

    fn ground_track(&self) -> bool {
        false
    }
}

/// The peak sensed acceleration of the flight of `vehicle` on `mission`, g0,
/// as the tuner judges [`TuneOptions::reject_acceleration_g`]: sampled at
/// `options.sample_interval_s` (1 s when `None`) and at every event.
pub fn peak_acceleration_g(vehicle: &Vehicle, mission: &Mission, options: &Options) -> Result<f64, FlightError> {
    let mut sink = PeakAcceleration::default();
    let sampled = Options { sample_interval_s: Some(options.sample_interval_s.unwrap_or(1.0)), ..*options };
    flight::simulate_with(vehicle, mission, &sampled, &mut sink)?;
    Ok(sink.peak_g)
}

/// How far flight `f` ended from `mission`'s target orbit, and what that
/// was measured on (its final orbit, or its end state's conic).
fn miss_of(mission: &Mission, f: &Flight) -> (ShortfallBasis, Miss) {
    let body = &mission.body;
    let mu = body.mu_m3_s2;
    let rt_a = body.radius_m + mission.target.apoapsis_altitude_m;
    let rt_p = body.radius_m + mission.target.periapsis_altitude_m;
    let (basis, rp, ra, incl) = match (&f.final_orbit, f.outcome) {
        (Some(o), Outcome::Orbit) => (
            ShortfallBasis::FinalOrbit,
            body.radius_m + o.periapsis_altitude_m,
            body.radius_m + o.apoapsis_altitude_m,
            o.inclination_deg,
        ),
        _ => {
            let r = Vec3::from(f.end_position_m);
            let v = Vec3::from(f.end_velocity_m_s);
            let energy = 0.5 * v.norm_squared() - mu / r.norm();
            let h = r.cross(&v).norm();
            let (rp, ra) = apsides(energy, h, mu);
            let incl = f.final_orbit.map_or(f64::NAN, |o| o.inclination_deg);
            (ShortfallBasis::EndState, rp, ra, incl)
        }
    };
    let mut dv = apsides_dv(mu, rp.max(1.0), ra, rt_p, rt_a);
    let target_incl = target_inclination_deg(mission);
    // A plane error costs the single-impulse plane change at the target
    // orbit's mean circular speed, 2·v·sin(Δi/2) (the isosceles velocity
    // triangle of a turn of the velocity by Δi at constant speed).
    if let (Some(i), true) = (target_incl, incl.is_finite()) {
        let v_circ = (2.0 * mu / (rt_a + rt_p)).sqrt();
        dv += 2.0 * v_circ * ((incl - i).to_radians().abs() / 2.0).sin();
    }
    // A flight that ran dry under the closed loop: its guidance knows the
    // Δv still to go along the planned path (losses to come included),
    // a better figure than the end state's conic.
    if let (Some(g), Outcome::OutOfPropellant) = (&f.guidance, f.outcome) {
        if g.dv_to_go_m_s.is_finite() && g.dv_to_go_m_s > 0.0 {
            dv = g.dv_to_go_m_s;
        }
    }
    if dv.is_nan() || dv > MAX_MISS_DV_M_S {
        dv = MAX_MISS_DV_M_S;
    }
    let miss = Miss {
        apoapsis_m: ra - rt_a,
        periapsis_m: rp - rt_p,
        inclination_deg: target_incl.map(|i| incl - i),
        dv_m_s: dv,
    };
    (basis, miss)
}

/// A flight and its judgement.
#[derive(Clone)]
pub(super) struct Judged {
    pub(super) flight: Flight,
    pub(super) merit: f64,
    pub(super) reached: bool,
    pub(super) propellant_kg: f64,
    pub(super) miss: Miss,
    pub(super) shortfall: Shortfall,
    pub(super) bounds: Bounds,
}

/// The judge: the fixed inputs of every candidate's evaluation.
pub(super) struct Judge<'a> {
    pub(super) vehicle: &'a Vehicle,
    pub(super) options: &'a TuneOptions,
    /// Penalty scale, kg: 1 % of the propellant loaded.
    pub(super) weight_kg: f64,
}

impl Judge<'_> {
    pub(super) fn judge(&self, mission: &Mission, f: Flight, peak_g: f64) -> Judged {
        let (basis, miss) = miss_of(mission, &f);
        let dv = miss.dv_m_s;
        let tol = self.options.tolerance_m;
        let excess = |m: f64| if m.is_finite() { (m.abs() - tol).max(0.0) / tol } else { 1e3 };
        let mut off = excess(miss.apoapsis_m) + excess(miss.periapsis_m);
        if let Some(di) = miss.inclination_deg {
            off += if di.is_finite() {
                (di.abs() - INCLINATION_TOLERANCE_DEG).max(0.0) / INCLINATION_TOLERANCE_DEG
            } else {
                1e3
            };
        }
        // A node named (with the inclination: the closed loop steers to the
        // plane): reached within the inclination's tolerance too.
        if let (Some(node), Some(_)) = (mission.targeting.node_rad, miss.inclination_deg) {
            let dn = f.final_orbit.filter(|_| f.outcome == Outcome::Orbit).map_or(f64::NAN, |o| {
                let d = (o.ascending_node_deg.to_radians() - node).rem_euclid(std::f64::consts::TAU);
                d.min(std::f64::consts::TAU - d).to_degrees()
            });
            off += if dn.is_finite() {
                (dn - INCLINATION_TOLERANCE_DEG).max(0.0) / INCLINATION_TOLERANCE_DEG
            } else {
                1e3
            };
        }
        let mut over = 0.0;
        if let (Some(limit), Some(q)) = (self.options.reject_dynamic_pressure_pa, f.max_q) {
            over += (q.q_pa / limit - 1.0).max(0.0);
        }
        if let Some(limit) = self.options.reject_acceleration_g {
            over += (peak_g / limit - 1.0).max(0.0);
        }
        // The mission's path constraints, each by its excess over its limit
        // as a fraction of it: a violation the search can descend.
        let path_excess = f.path.excess();
        let path_met = !f.path.violated();
        over += path_excess;
        let propellant_kg = propellant_left_kg(&f);
        // The propellant left after a fall to the ground, a lift-off that
        // never came or the time limit cannot be spent any more: such a
        // flight is short by the whole miss Δv, and ranks below every flight
        // that ended in space (IMPACT_PENALTY_KG), so a search never prefers
        // crashing early with full tanks.
        let usable =
            matches!(f.outcome, Outcome::Orbit | Outcome::Suborbital | Outcome::OutOfPropellant | Outcome::Escape);
        let spent = if usable { propellant_for_dv(f.end_walk(self.vehicle), dv) } else { Err(dv) };
        let (mut merit, short_dv) = match spent {
            Ok(spent) => (propellant_kg - spent, 0.0),
            Err(missing) => match payload_for_dv(self.vehicle, missing) {
                Some(p) => (-p, missing),
                // Past the whole payload: keep falling with the Δv missing.
                None => (-self.vehicle.payload_kg - missing, missing),
            },
        };
        if !usable {
            merit -= IMPACT_PENALTY_KG;
        }
        if !merit.is_finite() {
            merit = -MAX_MISS_DV_M_S - self.vehicle.payload_kg;
        }
        merit -= self.weight_kg * off.min(1e3);
        let violated = over > 0.0 || !path_met;
        if violated {
            merit = merit.min(0.0) - self.weight_kg * (1.0 + over.min(1e3));
        }
        let reached = f.outcome == Outcome::Orbit && off == 0.0 && !violated;
        let reason = if short_dv > 0.0 {
            ShortfallReason::DeltaV
        } else if violated {
            ShortfallReason::Constraints
        } else {
            ShortfallReason::Tolerance
        };
        let payload_kg = payload_for_dv(self.vehicle, short_dv);
        let shortfall = Shortfall { dv_m_s: short_dv, payload_kg, basis, reason };
        let bounds = Bounds {
            met: !violated,
            max_q_pa: f.max_q.map(|q| q.q_pa),
            reject_q_pa: self.options.reject_dynamic_pressure_pa,
            peak_acceleration_g: self.options.reject_acceleration_g.map(|_| peak_g),
            reject_acceleration_g: self.options.reject_acceleration_g,
            path_constraints_met: path_met,
        };
        Judged { flight: f, merit, reached, propellant_kg, miss, shortfall, bounds }
    }
}
