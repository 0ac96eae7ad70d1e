//! What the target needs: the start overload on the pad, the gravity turn
//! with the drag loss, the corrections onto the target ellipse, the rotation
//! of the body, the optional transfer, and the finite-thrust factor on the
//! impulsive burns (see the budget's module docs).

use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

use super::super::{drag, finite, gravity_turn, impulsive, rotation, tsiolkovsky, Result};
use super::available::{first_group, flows, BurnPhase};
use super::notes::{DragNote, RotationNote};
use super::BudgetOptions;
use crate::mission::Mission;
use crate::vehicle::Vehicle;

/// The finite-thrust factor (S2-3.12) is quoted by the book for thrust
/// accelerations down to about half the local gravity.
const BOOK_MIN_ACCELERATION_RATIO: f64 = 0.5;

/// The state on the pad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiftOff {
    /// Radius of the pad R0 (body radius + pad altitude), m.
    pub launch_radius_m: f64,
    /// Gravity at the pad K/R0², m/s².
    pub gravity_m_s2: f64,
    /// Ambient pressure at the pad, Pa.
    pub pressure_pa: f64,
    /// Thrust of the first burn group at the pad's pressure, N.
    pub thrust_n: f64,
    /// Lift-off mass m_0, kg.
    pub mass_kg: f64,
    /// Thrust acceleration w = F/m_0, m/s².
    pub thrust_acceleration_m_s2: f64,
    /// Start overload W_s = w·R0²/K (S2-4.11).
    pub w_s: f64,
    /// Whether W_s > 1 (thrust exceeds weight).
    pub can_lift_off: bool,
}

/// The drag-loss estimate (S2-4.22…4.27).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragEstimate {
    /// Whether a drag loss was included.
    pub applied: bool,
    /// Why (or why not); worded by the binary, not serialised.
    #[serde(skip)]
    pub note: DragNote,
    /// Air density at the pad ρ0, kg/m³ (0 without atmosphere).
    pub density_kg_m3: f64,
    /// Scale height H, m (`None` without atmosphere).
    pub scale_height_m: Option<f64>,
    /// Drag coefficient C_x of the vehicle.
    pub drag_coefficient: f64,
    /// Reference (midsection) area S_m, m².
    pub reference_area_m2: f64,
    /// Work of drag per unit mass Q_a (S2-4.27), m²/s²; 0 when not applied.
    pub q_a_m2_s2: f64,
    /// What Q_a adds to V_ch through (S2-4.9), m/s.
    pub loss_m_s: f64,
}

/// The rotation correction (S2-4.20, generalised to a launch latitude).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RotationEstimate {
    /// Whether the body rotates (a correction was computed).
    pub applied: bool,
    /// What was done; worded by the binary, not serialised.
    #[serde(skip)]
    pub note: RotationNote,
    /// Orbit inclination used, rad.
    pub inclination_rad: f64,
    /// Orbit inclination used, degrees.
    pub inclination_deg: f64,
    /// Whether the inclination was given (true) or derived from the launch
    /// latitude and azimuth (false): cos i = cos φ·sin β_i with β_i the
    /// inertial azimuth of the flight's velocity (docs/equations.md, "Launch
    /// azimuth from the target inclination").
    pub inclination_given: bool,
    /// Launch latitude φ, degrees.
    pub latitude_deg: f64,
    /// Equatorial surface speed V_r = ω·R, m/s (signed: negative for a
    /// retrograde-rotating body).
    pub surface_speed_equator_m_s: f64,
    /// Surface speed at the launch site V_r·cos φ, m/s.
    pub surface_speed_site_m_s: f64,
    /// Speed needed at the target's pericentre V_P (S2-4.21, corrected), m/s.
    pub pericentre_speed_m_s: f64,
    /// ΔV_ch (S2-4.20 generalised), m/s; negative is a saving.
    pub correction_m_s: f64,
    /// The inclination change no direct launch makes, rad: the inclination
    /// below the latitude (or above 180° − latitude). The correction above is
    /// for the nearest plane a direct launch reaches (due east or west); the
    /// change is the budget's plane-change burn ([`ImpulsiveBurn::PlaneChange`]).
    pub dogleg_rad: f64,
    /// That change made impulsively at the target's periapsis,
    /// 2·V_P·sin(Δi/2), m/s (0 without one): an upper bound of the flight's
    /// dogleg, which yaws while the speed is still low. With a parking
    /// orbit, the change made with the restart burn (the flight turns the
    /// plane there): what it adds to that burn, √(v₁² + v₂² − 2·v₁·v₂·cos Δi)
    /// − |v₂ − v₁|, with v₁ the parking orbit's speed and v₂ the transfer's.
    pub plane_change_m_s: f64,
}

/// A Hohmann transfer from the target orbit to a circular orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Transfer {
    /// Radius where the first burn is made (the target's periapsis), m.
    pub departure_radius_m: f64,
    /// Altitude of the arrival circular orbit, m.
    pub arrival_altitude_m: f64,
    /// Radius of the arrival circular orbit, m.
    pub arrival_radius_m: f64,
    /// Semi-major axis of the transfer ellipse (S2-3.13), m.
    pub transfer_semi_major_axis_m: f64,
    /// First burn, at the departure radius, m/s (S2-3.16 for a circular
    /// target; from the target's own speed at its periapsis otherwise).
    pub dv1_m_s: f64,
    /// Second burn, at the arrival radius (S2-3.17), m/s.
    pub dv2_m_s: f64,
    /// dv1 + dv2 (S2-3.18), m/s.
    pub dv_total_m_s: f64,
    /// Half the period of the transfer ellipse (S2-2.50), s.
    pub transfer_time_s: f64,
}

/// Which impulsive burn after the ascent (serialised in snake case:
/// `"intermediate_orbit"`, `"apoapsis"`, `"transfer_departure"`,
/// `"transfer_arrival"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpulsiveBurn {
    /// From the turn's circle at R onto the intermediate orbit R × P (S2-4.17).
    IntermediateOrbit,
    /// At P, raising (or lowering) the apoapsis to A (S2-4.18).
    Apoapsis,
    /// First burn of the Hohmann transfer, at the target's periapsis (S2-3.16).
    TransferDeparture,
    /// Second burn of the Hohmann transfer, circularising at arrival (S2-3.17).
    TransferArrival,
    /// From the parking orbit's periapsis onto the transfer to the target's
    /// apoapsis (S2-4.18's form: the speed of the new ellipse at that periapsis).
    ParkingDeparture,
    /// At the target's apoapsis, raising the periapsis to the target's (S2-4.18's form).
    ParkingArrival,
    /// The plane change a direct launch cannot make (an inclination below the
    /// site's latitude): impulsive at the target's periapsis,
    /// Δv = 2·V_P·sin(Δi/2) — an upper bound, since the flight's dogleg yaws
    /// while the speed is still low.
    PlaneChange,
}

impl ImpulsiveBurn {
    /// The equation its impulsive value comes from, e.g. `"S2-4.17"`.
    pub fn equation(self) -> &'static str {
        match self {
            ImpulsiveBurn::IntermediateOrbit => "S2-4.17",
            ImpulsiveBurn::Apoapsis => "S2-4.18",
            ImpulsiveBurn::TransferDeparture => "S2-3.16",
            ImpulsiveBurn::TransferArrival => "S2-3.17",
            ImpulsiveBurn::ParkingDeparture | ImpulsiveBurn::ParkingArrival => "S2-4.18",
            ImpulsiveBurn::PlaneChange => "2V sin(di/2)",
        }
    }
}

/// The finite-thrust factor (S2-3.12) applied to one impulsive burn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FiniteThrustBurn {
    /// Which burn (the front end words it: the binary's JSON `burn`).
    pub kind: ImpulsiveBurn,
    /// Where its impulsive value comes from.
    pub equation: &'static str,
    /// Radius of the burn, m.
    pub radius_m: f64,
    /// Impulsive (infinite-thrust) value, m/s.
    pub impulsive_dv_m_s: f64,
    /// The burn phase that flies it.
    pub phase: String,
    /// Vacuum thrust acceleration w_t at the start of the burn, m/s².
    pub thrust_acceleration_m_s2: f64,
    /// Local gravity g0 = K/r² at the burn, m/s².
    pub local_gravity_m_s2: f64,
    /// V_ch/V_ch∞ (S2-3.12).
    pub factor: f64,
    /// (factor − 1)·impulsive value: what finite thrust adds, m/s.
    pub extra_m_s: f64,
    /// Whether w_t ≥ 0.5·g0, the range the book quotes the factor for.
    pub within_book_range: bool,
    /// Whether the burn would start beyond the vehicle's effective Δv (the
    /// last phase's burnout state was used).
    pub beyond_available: bool,
}

/// What the target needs: the characteristic velocity V_ch and its parts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Required {
    /// Target periapsis radius P, m.
    pub periapsis_radius_m: f64,
    /// Target apoapsis radius A, m.
    pub apoapsis_radius_m: f64,
    /// Ballistic efficiency η_b (S2-4.15).
    pub eta_b: f64,
    /// Vertical-climb bound 1 − 1/W_s (S2-4.13); the upper bound is 1 (S2-4.14).
    pub eta_b_lower_bound: f64,
    /// R/R0 (S2-4.16).
    pub turn_radius_ratio: f64,
    /// Radius R where the turn reaches local circular speed, m.
    pub turn_radius_m: f64,
    /// R − (body radius): altitude of R, m.
    pub turn_altitude_m: f64,
    /// Circular speed √(K/R), m/s.
    pub turn_circular_speed_m_s: f64,
    /// V_ch to the circular orbit at R without drag (S2-4.9, Q_a = 0), m/s.
    pub v_ch_turn_no_drag_m_s: f64,
    /// The drag-loss estimate.
    pub drag: DragEstimate,
    /// V_ch to the circular orbit at R with the drag work (S2-4.9), m/s.
    pub v_ch_turn_m_s: f64,
    /// Correction from R onto the orbit R × P (S2-4.17), impulsive, m/s;
    /// negative when P < R (earlier cut-off).
    pub ellipse_dv1_m_s: f64,
    /// Burn at P raising (or lowering) the apoapsis to A (S2-4.18), impulsive, m/s.
    pub ellipse_dv2_m_s: f64,
    /// The rotation correction.
    pub rotation: RotationEstimate,
    /// The optional Hohmann transfer.
    pub transfer: Option<Transfer>,
    /// With a parking orbit (`[mission.parking]`): the ascent above is to
    /// the parking orbit, and this transfer from its periapsis to the target
    /// (the burn raising the apoapsis, S2-4.18's form; then the burn at the
    /// target's apoapsis raising the periapsis to the target's, zero when the
    /// transfer's periapsis is the target's). Absent from the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parking_transfer: Option<Transfer>,
    /// The finite-thrust factor on each impulsive burn (see the module docs).
    pub finite_thrust: Vec<FiniteThrustBurn>,
    /// Σ of the finite-thrust extras, m/s.
    pub finite_thrust_extra_m_s: f64,
    /// V_ch with every manoeuvre impulsive, m/s.
    pub v_ch_impulsive_m_s: f64,
    /// The required characteristic velocity, m/s: V_ch(S2-4.9 with Q_a) +
    /// corrections (S2-4.17, 4.18) + rotation (S2-4.20) + transfer (S2-3.18),
    /// with the finite-thrust factors applied.
    pub v_ch_m_s: f64,
}

/// The state on the pad: the first group's thrust at the pad's pressure and
/// the start overload W_s (S2-4.11).
pub(super) fn lift_off(vehicle: &Vehicle, mission: &Mission) -> Result<LiftOff> {
    let body = &mission.body;
    let mu = body.mu_m3_s2;
    let p_sl = body.atmosphere.surface_pressure();
    let r0 = body.radius_m + mission.launch.altitude_m;
    let g_pad = mu / (r0 * r0);
    let p_pad = body.atmosphere.pressure(mission.launch.altitude_m);
    let first = first_group(vehicle)?;
    let thrust = tsiolkovsky::combined_thrust(&flows(&first, p_pad, p_sl))?;
    let m0 = vehicle.lift_off_mass();
    let accel = finite("lift-off thrust acceleration", thrust / m0)?;
    let w_s = gravity_turn::start_overload(accel, mu, r0)?;
    Ok(LiftOff {
        launch_radius_m: r0,
        gravity_m_s2: g_pad,
        pressure_pa: p_pad,
        thrust_n: thrust,
        mass_kg: m0,
        thrust_acceleration_m_s2: accel,
        w_s,
        can_lift_off: w_s > 1.0,
    })
}

fn drag_estimate(vehicle: &Vehicle, mission: &Mission, lift_off: &LiftOff) -> Result<DragEstimate> {
    let atm = &mission.body.atmosphere;
    let rho = atm.density(mission.launch.altitude_m);
    let h = atm.scale_height();
    let cx = vehicle.aero.drag_coefficient;
    let area = vehicle.aero.reference_area_m2;
    let mut d = DragEstimate {
        applied: false,
        note: DragNote::Off,
        density_kg_m3: rho,
        scale_height_m: h,
        drag_coefficient: cx,
        reference_area_m2: area,
        q_a_m2_s2: 0.0,
        loss_m_s: 0.0,
    };
    d.note = if !mission.drag {
        DragNote::Off
    } else if h.is_none() || rho <= 0.0 {
        DragNote::NoAtmosphere
    } else if cx <= 0.0 || area <= 0.0 {
        DragNote::NoDragArea
    } else {
        d.q_a_m2_s2 =
            drag::drag_loss(lift_off.w_s, cx, lift_off.mass_kg, area, rho, lift_off.gravity_m_s2, h.unwrap_or(0.0))?;
        d.applied = true;
        DragNote::VerticalClimb
    };
    Ok(d)
}

fn rotation_estimate(mission: &Mission, options: &BudgetOptions, v_p: f64) -> Result<RotationEstimate> {
    let body = &mission.body;
    let phi = mission.launch.latitude_rad;
    let pole = phi.abs() >= FRAC_PI_2;
    let (inclination, given) = match options.inclination_rad.or(mission.targeting.inclination_rad) {
        Some(i) => (i, true),
        None if pole => (FRAC_PI_2, false),
        None => {
            // The plane the flight flies: the surface azimuth Az, with the
            // site's eastward speed v_s added, gives the inertial azimuth β_i
            // of a velocity of v_p (docs/equations.md, "Launch azimuth from
            // the target inclination", inverted); cos i = cos φ·sin β_i.
            let az = mission.launch.azimuth_rad;
            let v_s = body.rotation_rate_rad_s * body.radius_m * phi.cos();
            let disc = (v_p * v_p - (v_s * az.cos()).powi(2)).max(0.0);
            let along = -v_s * az.sin() + disc.sqrt();
            let beta_i = (v_s + along * az.sin()).atan2(along * az.cos());
            let c = (phi.cos() * beta_i.sin()).clamp(-1.0, 1.0);
            // Rounding must not push i below |φ| (unreachable).
            (c.acos().clamp(phi.abs(), PI - phi.abs()), false)
        }
    };
    // Below the latitude the direct launch flies the nearest plane (due east
    // or west) and the rest is a plane change.
    let direct = if pole { inclination } else { inclination.clamp(phi.abs(), PI - phi.abs()) };
    let dogleg = (direct - inclination).abs();
    let inclination = direct;
    let v_r = body.rotation_rate_rad_s * body.radius_m;
    let site = if pole { 0.0 } else { v_r * phi.cos() };
    let mut r = RotationEstimate {
        applied: false,
        note: RotationNote::Off,
        inclination_rad: inclination,
        inclination_deg: inclination.to_degrees(),
        inclination_given: given,
        latitude_deg: phi.to_degrees(),
        surface_speed_equator_m_s: v_r,
        surface_speed_site_m_s: site,
        pericentre_speed_m_s: v_p,
        correction_m_s: 0.0,
        dogleg_rad: dogleg,
        plane_change_m_s: 2.0 * v_p * (0.5 * dogleg).sin(),
    };
    if body.rotation_rate_rad_s == 0.0 {
        r.note = RotationNote::Off;
    } else if pole {
        r.applied = true;
        r.note = RotationNote::Pole;
    } else {
        // A body rotating the other way is the mirror case: i -> π − i.
        let (v_r_abs, i_eff) = if v_r >= 0.0 { (v_r, inclination) } else { (-v_r, PI - inclination) };
        r.correction_m_s = rotation::rotation_correction(v_p, v_r_abs, phi, i_eff)?;
        r.applied = true;
        r.note = if r.correction_m_s <= 0.0 { RotationNote::Saving } else { RotationNote::Penalty };
    }
    Ok(r)
}

/// The periapsis and apoapsis radii the ascent is budgeted to, m: the
/// target's, or with a parking orbit the parking orbit's (the transfer follows).
fn ascent_apsides(mission: &Mission) -> (f64, f64) {
    let r = mission.body.radius_m;
    match mission.targeting.parking {
        Some(pk) => (r + pk.periapsis_altitude_m, r + pk.apoapsis_altitude_m),
        None => (r + mission.target.periapsis_altitude_m, r + mission.target.apoapsis_altitude_m),
    }
}

/// What a plane change of `di` rad adds to the restart burn `t` from a
/// parking orbit whose speed there is `v1`, m/s: the vector difference of
/// the two velocities at the node, √(v₁² + v₂² − 2·v₁·v₂·cos Δi), less the
/// burn's own |v₂ − v₁|.
fn with_the_restart(t: &Transfer, v1: f64, di: f64) -> f64 {
    let raise = t.arrival_radius_m >= t.departure_radius_m;
    let v2 = if raise { v1 + t.dv1_m_s } else { (v1 - t.dv1_m_s).max(0.0) };
    let combined = (v1 * v1 + v2 * v2 - 2.0 * v1 * v2 * di.cos()).max(0.0).sqrt();
    (combined - t.dv1_m_s).max(0.0)
}

/// The transfer from the parking orbit P × A (radii) to the target: at P onto
/// the ellipse P × A_t, then at A_t onto the target's ellipse P_t × A_t.
/// Each burn is the difference of the two ellipses' speeds at the common
/// apsis (S2-4.21 corrected, as S2-4.18), so a circular parking orbit to a
/// circular target is the Hohmann transfer of S2-3.16…3.18.
fn from_parking(mission: &Mission, p: f64, a: f64) -> Result<Transfer> {
    let body = &mission.body;
    let mu = body.mu_m3_s2;
    let pt = body.radius_m + mission.target.periapsis_altitude_m;
    let at = body.radius_m + mission.target.apoapsis_altitude_m;
    let (lo, hi) = (p.min(at), p.max(at));
    let v_dep = rotation::pericentre_speed(mu, p, a)?;
    let v_transfer = rotation::pericentre_speed(mu, lo, hi)?;
    let dv1 = (v_transfer - v_dep).abs();
    // Speeds at the apoapsis A_t: the transfer's and the target's (h / A_t).
    let v_arrive = v_transfer * lo / hi;
    let v_target = rotation::pericentre_speed(mu, pt.min(at), at.max(pt))? * pt.min(at) / at.max(pt);
    let dv2 = (v_target - v_arrive).abs();
    let sma = 0.5 * (lo + hi);
    Ok(Transfer {
        departure_radius_m: p,
        arrival_altitude_m: at - body.radius_m,
        arrival_radius_m: at,
        transfer_semi_major_axis_m: sma,
        dv1_m_s: dv1,
        dv2_m_s: dv2,
        dv_total_m_s: dv1 + dv2,
        transfer_time_s: std::f64::consts::PI * (sma * sma * sma / mu).sqrt(),
    })
}

fn transfer(mission: &Mission, altitude_m: f64) -> Result<Transfer> {
    let body = &mission.body;
    let mu = body.mu_m3_s2;
    let p = body.radius_m + mission.target.periapsis_altitude_m;
    let a = body.radius_m + mission.target.apoapsis_altitude_m;
    let r2 = body.radius_m + altitude_m;
    let h = impulsive::hohmann(mu, p, r2)?;
    // The target's own speed at P (S2-4.21 corrected); for a circular target
    // it is the circular speed and dv1 is exactly (S2-3.16).
    let v_target = rotation::pericentre_speed(mu, p, a)?;
    let v_transfer = if p <= r2 { h.v_pericentre_m_s } else { h.v_apocentre_m_s };
    let dv1 = if a == p { h.dv1_m_s } else { (v_transfer - v_target).abs() };
    Ok(Transfer {
        departure_radius_m: p,
        arrival_altitude_m: altitude_m,
        arrival_radius_m: r2,
        transfer_semi_major_axis_m: h.transfer_semi_major_axis_m,
        dv1_m_s: dv1,
        dv2_m_s: h.dv2_m_s,
        dv_total_m_s: dv1 + h.dv2_m_s,
        transfer_time_s: h.transfer_time_s,
    })
}

/// The phase flying the Δv at cumulative effective Δv `d`: its name, the
/// mass there, the phase's vacuum thrust, and whether `d` lies beyond all.
fn state_at(phases: &[BurnPhase], d: f64) -> (String, f64, f64, bool) {
    let mut start = 0.0;
    for p in phases {
        let end = start + p.dv_effective_m_s;
        if d < end {
            let ln = (p.ignition_mass_kg / p.burnout_mass_kg).ln();
            let ve = if ln > 0.0 { p.dv_effective_m_s / ln } else { p.exhaust_velocity_vacuum_m_s };
            let m = p.ignition_mass_kg * (-(d - start).max(0.0) / ve).exp();
            return (p.name.clone(), m, p.thrust_vacuum_n, false);
        }
        start = end;
    }
    match phases.last() {
        Some(p) => (p.name.clone(), p.burnout_mass_kg, p.thrust_vacuum_n, true),
        None => (String::new(), 1.0, 0.0, true),
    }
}

/// The impulsive burns after the ascent, in order: (kind, Δv m/s, radius m).
fn impulsive_burns(
    launch: &gravity_turn::EllipticLaunch,
    rot: &RotationEstimate,
    p: f64,
    [parking, transfer]: [&Option<Transfer>; 2],
) -> Vec<(ImpulsiveBurn, f64, f64)> {
    let mut burns: Vec<(ImpulsiveBurn, f64, f64)> = vec![
        (ImpulsiveBurn::IntermediateOrbit, launch.dv_ch1_m_s, launch.turn.radius_m),
        (ImpulsiveBurn::Apoapsis, launch.dv_ch2_m_s, p),
    ];
    if rot.dogleg_rad > 0.0 {
        burns.push((ImpulsiveBurn::PlaneChange, rot.plane_change_m_s, p));
    }
    for (t, kinds) in [
        (parking, (ImpulsiveBurn::ParkingDeparture, ImpulsiveBurn::ParkingArrival)),
        (transfer, (ImpulsiveBurn::TransferDeparture, ImpulsiveBurn::TransferArrival)),
    ] {
        if let Some(t) = t {
            burns.push((kinds.0, t.dv1_m_s, t.departure_radius_m));
            burns.push((kinds.1, t.dv2_m_s, t.arrival_radius_m));
        }
    }
    burns
}

pub(super) fn required(
    vehicle: &Vehicle,
    mission: &Mission,
    options: &BudgetOptions,
    lift_off: &LiftOff,
    phases: &[BurnPhase],
) -> Result<Required> {
    let body = &mission.body;
    let mu = body.mu_m3_s2;
    let r0 = lift_off.launch_radius_m;
    let w_s = lift_off.w_s;
    let (p, a) = ascent_apsides(mission);
    let mut drag = drag_estimate(vehicle, mission, lift_off)?;
    let launch = gravity_turn::launch_to_ellipse(mu, r0, w_s, p, a, drag.q_a_m2_s2)?;
    let no_drag = gravity_turn::gravity_turn_circular(mu, r0, w_s, 0.0)?;
    drag.loss_m_s = launch.turn.v_ch_m_s - no_drag.v_ch_m_s;
    let (eta_lower, _) = gravity_turn::ballistic_efficiency_bounds(w_s)?;
    let v_p = rotation::pericentre_speed(mu, p, a)?;
    let mut rot = rotation_estimate(mission, options, v_p)?;
    let transfer = match options.transfer_to_altitude_m {
        Some(h) => Some(transfer(mission, h)?),
        None => None,
    };
    let parking_transfer = mission.targeting.parking.map(|_| from_parking(mission, p, a)).transpose()?;
    if let Some(t) = &parking_transfer {
        rot.plane_change_m_s = with_the_restart(t, v_p, rot.dogleg_rad);
    }

    let burns = impulsive_burns(&launch, &rot, p, [&parking_transfer, &transfer]);
    let mut cum = (launch.turn.v_ch_m_s + rot.correction_m_s).max(0.0);
    let mut v_ch = launch.turn.v_ch_m_s + rot.correction_m_s;
    let mut v_imp = v_ch;
    let mut finite_thrust = Vec::new();
    let mut extra_total = 0.0;
    for (kind, dv, radius) in burns {
        v_imp += dv;
        if dv <= 0.0 {
            v_ch += dv;
            cum = (cum + dv).max(0.0);
            continue;
        }
        let (phase, m, thrust, beyond) = state_at(phases, cum);
        let w_t = thrust / m;
        let g0 = mu / (radius * radius);
        let factor = impulsive::finite_thrust_factor(g0, w_t)?;
        let burn = dv * factor;
        let extra = burn - dv;
        extra_total += extra;
        v_ch += burn;
        cum += burn;
        finite_thrust.push(FiniteThrustBurn {
            kind,
            equation: kind.equation(),
            radius_m: radius,
            impulsive_dv_m_s: dv,
            phase,
            thrust_acceleration_m_s2: w_t,
            local_gravity_m_s2: g0,
            factor,
            extra_m_s: extra,
            within_book_range: w_t >= BOOK_MIN_ACCELERATION_RATIO * g0,
            beyond_available: beyond,
        });
    }
    Ok(Required {
        periapsis_radius_m: p,
        apoapsis_radius_m: a,
        eta_b: launch.turn.eta_b,
        eta_b_lower_bound: eta_lower,
        turn_radius_ratio: launch.turn.radius_ratio,
        turn_radius_m: launch.turn.radius_m,
        turn_altitude_m: launch.turn.radius_m - body.radius_m,
        turn_circular_speed_m_s: launch.turn.circular_speed_m_s,
        v_ch_turn_no_drag_m_s: no_drag.v_ch_m_s,
        drag,
        v_ch_turn_m_s: launch.turn.v_ch_m_s,
        ellipse_dv1_m_s: launch.dv_ch1_m_s,
        ellipse_dv2_m_s: launch.dv_ch2_m_s,
        rotation: rot,
        transfer,
        parking_transfer,
        finite_thrust,
        finite_thrust_extra_m_s: extra_total,
        v_ch_impulsive_m_s: finite("characteristic velocity", v_imp)?,
        v_ch_m_s: finite("characteristic velocity", v_ch)?,
    })
}

#[cfg(test)]
mod tests {
    use super::{DragNote, ImpulsiveBurn};
    use crate::body::Body;
    use crate::estimate::budget::test_support::*;
    use crate::estimate::budget::MarginNote;
    use crate::estimate::budget::{budget, BudgetOptions};
    use crate::estimate::gravity_turn::characteristic_velocity_circular;
    use crate::estimate::{drag, impulsive, rotation};
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn zmap_phases_and_required() {
        let (v, m) = zmap();
        let b = budget(&v, &m, &BudgetOptions::default()).unwrap();
        let names: Vec<&str> = b.phases.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["boosters + core", "core", "upper", "kick"]);
        // Boosters: 5625 kg at 2 x 118.71 kg/s.
        assert_relative_eq!(b.phases[0].burn_time_s, 5625.0 / 237.42, max_relative = 1e-12);
        let r = b.required.as_ref().unwrap();
        // V_ch of the turn is (S2-4.9) with η_b and R of (S2-4.15, 4.16).
        let k = m.body.mu_m3_s2;
        let r0 = m.body.radius_m;
        let v = characteristic_velocity_circular(k, r0, r.turn_radius_m, r.eta_b, 0.0).unwrap();
        assert_relative_eq!(r.v_ch_turn_m_s, v, max_relative = 1e-14);
        assert_eq!(r.rotation.correction_m_s, 0.0); // kerbin-seed: no rotation
        assert!(!r.drag.applied && r.drag.note == DragNote::Off);
        // Parts add up.
        let parts = r.v_ch_turn_m_s + r.ellipse_dv1_m_s + r.ellipse_dv2_m_s + r.rotation.correction_m_s;
        assert_relative_eq!(r.v_ch_impulsive_m_s, parts, max_relative = 1e-14);
        assert_relative_eq!(r.v_ch_m_s, r.v_ch_impulsive_m_s + r.finite_thrust_extra_m_s, max_relative = 1e-14);
        for f in &r.finite_thrust {
            assert!(f.factor >= 1.0 && f.extra_m_s >= 0.0);
        }
        let margin = b.margin_m_s.unwrap();
        assert_relative_eq!(margin, b.available.dv_effective_m_s - r.v_ch_m_s, max_relative = 1e-14);
        assert!(margin > 0.0, "the Z-MAP reaches 80 km on the seed's Kerbin, margin {margin}");
        assert!(b.margin_all_vacuum_m_s.unwrap() > margin);
    }

    #[test]
    fn rotation_drag_and_transfer() {
        let (v, mut m) = zmap();
        m.body = Body::kerbin();
        let b = budget(&v, &m, &BudgetOptions::default()).unwrap();
        let r = b.required.as_ref().unwrap();
        // Due east from the equator: i = 0, the saving is the surface speed.
        assert!(r.rotation.inclination_rad.abs() < 1e-12);
        assert_relative_eq!(r.rotation.correction_m_s, -Body::kerbin().surface_speed(0.0), max_relative = 1e-9);
        // Due west: a penalty of the same size.
        let mut west = m.clone();
        west.launch.azimuth_rad = 1.5 * PI;
        let bw = budget(&v, &west, &BudgetOptions::default()).unwrap();
        let rw = bw.required.as_ref().unwrap();
        assert_relative_eq!(rw.rotation.inclination_rad, PI, max_relative = 1e-12);
        assert_relative_eq!(rw.rotation.correction_m_s, Body::kerbin().surface_speed(0.0), max_relative = 1e-9);
        // Without rotation: zero.
        let mut still = m.clone();
        still.body = Body::kerbin().without_rotation();
        let bs = budget(&v, &still, &BudgetOptions::default()).unwrap();
        assert_eq!(bs.required.unwrap().rotation.correction_m_s, 0.0);
        // An inclination below the latitude: the direct launch's plane (due
        // east, i = φ) and the rest as an impulsive plane change at V_P.
        let mut north = m.clone();
        north.launch.latitude_rad = 0.5;
        let opts = BudgetOptions { inclination_rad: Some(0.3), ..Default::default() };
        let dog = budget(&v, &north, &opts).unwrap();
        let rd = dog.required.as_ref().unwrap();
        assert_relative_eq!(rd.rotation.inclination_rad, 0.5, max_relative = 1e-12);
        assert_relative_eq!(rd.rotation.dogleg_rad, 0.2, max_relative = 1e-12);
        let east = budget(&v, &north, &BudgetOptions { inclination_rad: Some(0.5), ..Default::default() }).unwrap();
        assert_eq!(east.required.as_ref().unwrap().rotation.dogleg_rad, 0.0);
        let plane = rd.finite_thrust.iter().find(|b| b.kind == ImpulsiveBurn::PlaneChange).unwrap();
        let v_p = rd.rotation.pericentre_speed_m_s;
        assert_relative_eq!(plane.impulsive_dv_m_s, 2.0 * v_p * 0.1f64.sin(), max_relative = 1e-12);
        // V_ch grows by that burn (with its finite-thrust factor) over the
        // same launch into i = φ.
        let grown = rd.v_ch_m_s - east.required.as_ref().unwrap().v_ch_m_s;
        assert_relative_eq!(grown, plane.impulsive_dv_m_s * plane.factor, max_relative = 1e-9);
        // With a parking orbit the restart burn turns the plane: the change
        // costs what it adds to that burn's Δv, the vector difference of the
        // parking orbit's speed and the transfer's at the node (far less
        // than 2·V_P·sin(Δi/2) alone).
        let mut parked = north.clone();
        parked.target = crate::Target { periapsis_altitude_m: 80e3, apoapsis_altitude_m: 2_000e3 };
        parked.targeting.parking =
            Some(crate::Parking { periapsis_altitude_m: 80e3, apoapsis_altitude_m: 80e3, coast_s: None });
        parked.targeting.upper = crate::Upper::ClosedLoop(crate::ClosedLoop::default());
        let bp = budget(&v, &parked, &opts).unwrap();
        let rp = bp.required.as_ref().unwrap();
        let t = rp.parking_transfer.as_ref().unwrap();
        let v1 = rp.rotation.pericentre_speed_m_s;
        let v2 = v1 + t.dv1_m_s;
        let combined = (v1 * v1 + v2 * v2 - 2.0 * v1 * v2 * 0.2f64.cos()).sqrt();
        assert_relative_eq!(rp.rotation.plane_change_m_s, combined - t.dv1_m_s, max_relative = 1e-12);
        assert!(rp.rotation.plane_change_m_s < 2.0 * v1 * 0.1f64.sin());

        // Drag on: Q_a of (S2-4.27) inside (S2-4.9), a positive loss.
        let mut dragged = m.clone();
        dragged.drag = true;
        let bd = budget(&v, &dragged, &BudgetOptions::default()).unwrap();
        let rd = bd.required.as_ref().unwrap();
        assert!(rd.drag.applied && rd.drag.q_a_m2_s2 > 0.0 && rd.drag.loss_m_s > 0.0);
        let q = drag::drag_loss(
            bd.lift_off.w_s,
            0.52,
            v.lift_off_mass(),
            v.aero.reference_area_m2,
            // The body's own surface density and (equivalent) scale height:
            // KSP's curves since `kerbin` flies them (6762.4 m, not 5600 m).
            Body::kerbin().atmosphere.surface_density(),
            Body::kerbin().surface_gravity(),
            Body::kerbin().atmosphere.scale_height().unwrap(),
        )
        .unwrap();
        assert_relative_eq!(rd.drag.q_a_m2_s2, q, max_relative = 1e-12);
        assert_relative_eq!(rd.v_ch_turn_m_s - rd.v_ch_turn_no_drag_m_s, rd.drag.loss_m_s, max_relative = 1e-12);
        // No atmosphere: no drag even when it is switched on.
        let mut airless_drag = dragged.clone();
        airless_drag.body = airless(Body::kerbin());
        let ba = budget(&v, &airless_drag, &BudgetOptions::default()).unwrap();
        assert!(!ba.required.unwrap().drag.applied);

        // Hohmann to 500 km from the circular 80 km target.
        let opts = BudgetOptions { transfer_to_altitude_m: Some(500e3), ..Default::default() };
        let bt = budget(&v, &m, &opts).unwrap();
        let t = bt.required.as_ref().unwrap().transfer.unwrap();
        let h = impulsive::hohmann(m.body.mu_m3_s2, 680e3, 1100e3).unwrap();
        assert_relative_eq!(t.dv_total_m_s, h.dv_total_m_s, max_relative = 1e-12);
        assert_relative_eq!(t.dv1_m_s, h.dv1_m_s, max_relative = 1e-12);
        let rt = bt.required.as_ref().unwrap();
        assert_eq!(rt.finite_thrust.len(), 4);
        assert!(bt.margin_m_s.unwrap() < b.margin_m_s.unwrap() - t.dv_total_m_s + 1e-6);
    }

    #[test]
    fn a_parking_orbit_adds_its_transfer_to_what_the_target_needs() {
        // 80 km parking, 500 km circular target: the ascent is budgeted to
        // the parking orbit and the transfer is the Hohmann of S2-3.16…3.18.
        let (v, mut m) = zmap();
        m.target = crate::mission::Target::circular(500e3);
        let direct = budget(&v, &m, &BudgetOptions::default()).unwrap().required.unwrap();
        assert!(direct.parking_transfer.is_none());
        m.targeting.upper = crate::mission::Upper::ClosedLoop(Default::default());
        m.targeting.parking =
            Some(crate::mission::Parking { periapsis_altitude_m: 80e3, apoapsis_altitude_m: 80e3, coast_s: None });
        let r = budget(&v, &m, &BudgetOptions::default()).unwrap().required.unwrap();
        let t = r.parking_transfer.unwrap();
        let h = impulsive::hohmann(m.body.mu_m3_s2, 680e3, 1100e3).unwrap();
        assert_relative_eq!(t.dv1_m_s, h.dv1_m_s, max_relative = 1e-12);
        assert_relative_eq!(t.dv2_m_s, h.dv2_m_s, max_relative = 1e-12);
        assert_relative_eq!(r.periapsis_radius_m, 680e3);
        let kinds: Vec<_> = r.finite_thrust.iter().map(|b| b.kind).collect();
        assert!(kinds.contains(&ImpulsiveBurn::ParkingDeparture) && kinds.contains(&ImpulsiveBurn::ParkingArrival));
        // A GTO-like target whose periapsis is the parking orbit's: one burn.
        m.target = crate::mission::Target { periapsis_altitude_m: 80e3, apoapsis_altitude_m: 2_000e3 };
        let t = budget(&v, &m, &BudgetOptions::default()).unwrap().required.unwrap().parking_transfer.unwrap();
        assert!(t.dv2_m_s.abs() < 1e-9 && t.dv1_m_s > 0.0, "{t:?}");
    }

    #[test]
    fn transfer_from_an_elliptical_target() {
        let v = two_stage(500.0);
        let mut m = mission(airless(Body::kerbin()), 100e3);
        m.target.apoapsis_altitude_m = 300e3;
        let opts = BudgetOptions { transfer_to_altitude_m: Some(800e3), ..Default::default() };
        let t = budget(&v, &m, &opts).unwrap().required.unwrap().transfer.unwrap();
        let mu = m.body.mu_m3_s2;
        let (p, a, r2) = (700e3, 900e3, 1400e3);
        let h = impulsive::hohmann(mu, p, r2).unwrap();
        let v_target = rotation::pericentre_speed(mu, p, a).unwrap();
        assert_relative_eq!(t.dv1_m_s, h.v_pericentre_m_s - v_target, max_relative = 1e-12);
        assert_relative_eq!(t.dv2_m_s, h.dv2_m_s, max_relative = 1e-12);
    }

    #[test]
    fn cannot_lift_off_is_a_result() {
        let v = vehicle(vec![stage("weak", 1000.0, 9000.0, vec![engine(1, 10.0, 2800.0, 3200.0)], false)], 500.0);
        let m = mission(Body::kerbin(), 80e3);
        let b = budget(&v, &m, &BudgetOptions::default()).unwrap();
        assert!(b.lift_off.w_s <= 1.0 && !b.lift_off.can_lift_off);
        assert!(b.required.is_none());
        assert!(b.margin_m_s.is_none() && b.margin_all_vacuum_m_s.is_none());
        assert!(matches!(b.margin_note, MarginNote::CannotLiftOff { .. }));
        assert!(b.max_payload.payload_kg.is_none());
        assert_eq!(b.max_payload.note, crate::estimate::budget::PayloadNote::NoLiftOff);
        // The vehicle's own Δv is still reported, finite.
        assert!(b.available.dv_vacuum_m_s.is_finite() && b.available.dv_vacuum_m_s > 0.0);
        assert!(b.staging.is_some());
    }

    #[test]
    fn impulsive_burns_are_typed() {
        let (v, m) = zmap();
        let opts = BudgetOptions { transfer_to_altitude_m: Some(500e3), ..Default::default() };
        let r = budget(&v, &m, &opts).unwrap().required.unwrap();
        let kinds: Vec<ImpulsiveBurn> = r.finite_thrust.iter().map(|f| f.kind).collect();
        use ImpulsiveBurn::*;
        assert_eq!(kinds, [IntermediateOrbit, Apoapsis, TransferDeparture, TransferArrival]);
        for f in &r.finite_thrust {
            assert_eq!(f.equation, f.kind.equation());
        }
        assert_eq!(r.finite_thrust[0].radius_m, r.turn_radius_m);
        assert_eq!(r.finite_thrust[1].equation, "S2-4.18");
    }
}
