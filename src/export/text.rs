//! The readable text of a flight summary, a budget and a Δv split (the
//! last two in `text/budget.rs`).
//!
//! Every string that came from the user's file (vehicle, stage and body
//! names, the file's path) goes through [`esc`], so a name with a newline or
//! a terminal escape cannot forge a line of the summary.

use ascent_core::budget::ImpulsiveBurn;
use ascent_core::law::Caption;
use ascent_core::Vehicle;
use ascent_core::{Cutoff, LaunchDirection, Mission};
use ascent_core::{Flight, GuidanceEnd, Reason, Summary};
use std::borrow::Cow;
use std::fmt::Write as _;

mod budget;
mod path;
pub use budget::{
    altitude_ignitions, budget, drag_note_text, dv_split, margin_note_text, rotation_note_text, staging_note_text,
};
pub use budget::{estimate_note_text, payload_note_text};
pub use path::path_block;

/// A user string made safe for a terminal: control characters (newline,
/// escape, ...) and the bidirectional overrides are written as Rust escapes
/// (`\n`, `\u{1b}`); everything else, including non-ASCII names, is kept.
pub fn esc(s: &str) -> Cow<'_, str> {
    let bad = |c: char| c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
    if !s.chars().any(bad) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if bad(c) {
            let _ = write!(out, "{}", c.escape_default());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// A name from the user's file (vehicle, stage, body, jettison) as the
/// summary prints it: cut to its first 80 characters and its length when
/// longer (`ascent_core::echo`: a 5 MB stage name printed four times
/// made a 20 MB budget), then [`esc`]. The JSON and CSV keep names whole
/// (they are data).
pub fn user_name(s: &str) -> Cow<'_, str> {
    match ascent_core::echo(s) {
        Cow::Borrowed(b) => esc(b),
        Cow::Owned(o) => Cow::Owned(esc(&o).into_owned()),
    }
}

/// Format a length in km with sensible precision.
pub fn km(m: f64) -> String {
    if m.is_infinite() {
        "inf".into()
    } else {
        format!("{:.2} km", m / 1000.0)
    }
}

/// What the summary's "why" lines need from the telemetry (the core's).
pub use ascent_core::Highlights;

/// How the flight was integrated, for the summary's last lines.
pub struct SolverSetting<'a> {
    /// `dopri5`, `dop853` or `rk4`.
    pub integrator: &'a str,
    /// `step 0.1 s` or `rtol 1e-9`.
    pub tolerance: String,
    /// Whether a telemetry CSV was written (else the summary says how to).
    pub csv_written: bool,
}

/// The outcome of a flight in plain words (the JSON's `outcome_description`).
pub fn outcome_text(o: ascent_core::Outcome) -> &'static str {
    use ascent_core::Outcome;
    match o {
        Outcome::Orbit => "orbit reached",
        Outcome::Suborbital => "suborbital: periapsis inside the atmosphere or below the surface",
        Outcome::Impact => "impact: the vehicle hit the ground",
        Outcome::OutOfPropellant => "out of propellant before a stable orbit",
        Outcome::Escape => "escape: the trajectory is open (energy >= 0)",
        Outcome::TimeLimit => "time limit reached",
        Outcome::NoLiftOff => "does not lift off: thrust never exceeds weight",
    }
}

/// An impulsive burn of the budget in plain words (the budget JSON's
/// `burn`): only the intermediate orbit names its radius `radius_m`.
pub fn impulsive_burn_text(kind: ImpulsiveBurn, radius_m: f64) -> String {
    match kind {
        ImpulsiveBurn::IntermediateOrbit => format!("onto the intermediate orbit R x P at {radius_m:.0} m"),
        ImpulsiveBurn::Apoapsis => "apoapsis to A, at P".to_string(),
        ImpulsiveBurn::PlaneChange => "plane change below the latitude, at P".to_string(),
        ImpulsiveBurn::TransferDeparture => "transfer burn 1, at P".to_string(),
        ImpulsiveBurn::TransferArrival => "transfer burn 2, circularise".to_string(),
        ImpulsiveBurn::ParkingDeparture => "the restart in the parking orbit, to the target's apoapsis".to_string(),
        ImpulsiveBurn::ParkingArrival => "at the target's apoapsis, periapsis to the target's".to_string(),
    }
}

/// A reason of the summary in plain words.
fn reason_text(r: &Reason) -> String {
    match *r {
        Reason::Losses { ideal_dv_m_s, drag_loss_m_s, gravity_loss_m_s, steering_loss_m_s, plane_change_loss_m_s } => {
            let pct = |x: f64| 100.0 * x / ideal_dv_m_s;
            let plane = match plane_change_loss_m_s {
                Some(p) => format!(" (the plane change {p:.0} m/s of it)"),
                None => String::new(),
            };
            format!(
                "why: of {:.0} m/s of ideal dv, drag took {:.0} m/s ({:.0}%), gravity {:.0} m/s ({:.0}%), steering {:.0} m/s ({:.0}%){plane}",
                ideal_dv_m_s,
                drag_loss_m_s,
                pct(drag_loss_m_s),
                gravity_loss_m_s,
                pct(gravity_loss_m_s),
                steering_loss_m_s,
                pct(steering_loss_m_s)
            )
        }
        Reason::HighestPoint { t_s, altitude_m, horizontal_speed_m_s } => {
            format!(
                "highest point {} at t = {t_s:.1} s, {horizontal_speed_m_s:.1} m/s horizontal speed there",
                km(altitude_m)
            )
        }
        Reason::ApoapsisShort { target_apoapsis_altitude_m, best_apoapsis_altitude_m } => format!(
            "the predicted apoapsis never reached the target {} (best {}): no cut-off",
            km(target_apoapsis_altitude_m),
            km(best_apoapsis_altitude_m)
        ),
    }
}

/// A law's caption (`Law::caption`, `UpperLaw::caption`): its words, its
/// numbers in this writer's forms.
fn caption(pieces: &[Caption]) -> String {
    let mut s = String::new();
    for piece in pieces {
        match *piece {
            Caption::Text(t) => s.push_str(t),
            Caption::Number(x) => {
                let _ = write!(s, "{x}");
            }
            Caption::Fixed(x, decimals) => {
                let _ = write!(s, "{x:.decimals$}");
            }
            Caption::Altitude(h) => s.push_str(&km(h)),
        }
    }
    s
}

/// The text summary of a flight: what was flown, the outcome and orbit, the
/// events, the stages, max-Q, cut-off, circularisation, the Δv budget and the
/// solver's work. The `summary` ([`Summary::new`]) gives the "why" lines of a
/// flight that did not reach orbit and its miss against the target.
pub fn flight_summary(
    source: &str,
    vehicle: &Vehicle,
    m: &Mission,
    f: &Flight,
    summary: &Summary,
    verdict: &ascent_core::Verdict,
    solver: &SolverSetting<'_>,
) -> String {
    let mut s = String::new();
    what_was_flown(&mut s, source, vehicle, m);
    outcome_section(&mut s, f, summary, verdict, m.targeting.inclination_rad);
    events_and_stages(&mut s, f);
    flight_reports(&mut s, f);
    budget_and_solver(&mut s, f, solver);
    s
}

/// The summary's head: the vehicle, the body and launch, the target, the
/// guidance, the cut-off rule and the drag model.
fn what_was_flown(s: &mut String, source: &str, vehicle: &Vehicle, m: &Mission) {
    let rot = if m.body.rotation_rate_rad_s != 0.0 { "rotating" } else { "no rotation" };
    // The field only when it is not the sphere's (the line stays as it was).
    let rot = if m.body.flown_oblateness().is_some() { format!("{rot}, J2 gravity") } else { rot.to_string() };
    let _ = writeln!(s, "{} ({})", user_name(&vehicle.name), esc(source));
    let _ = writeln!(
        s,
        "  lift-off mass {:.1} kg, payload {:.1} kg, {} stages",
        vehicle.lift_off_mass(),
        vehicle.payload_kg,
        vehicle.stages.len()
    );
    // The longitude only when the file or --longitude gives one (the line
    // stays as it was at the default 0).
    let lon = m.launch.longitude_rad;
    let lon = if lon != 0.0 { format!(", longitude {:.2} deg", lon.to_degrees()) } else { String::new() };
    let _ = writeln!(
        s,
        "  body {} ({rot}), launch latitude {:.2} deg{lon}, azimuth {:.2} deg",
        user_name(&m.body.name),
        m.launch.latitude_rad.to_degrees(),
        m.launch_azimuth().unwrap_or(m.launch.azimuth_rad).to_degrees()
    );
    if let Some(i) = m.targeting.inclination_rad {
        let dir = match m.targeting.direction {
            LaunchDirection::Northerly => "northerly",
            LaunchDirection::Southerly => "southerly",
        };
        let dogleg = m.dogleg_rad();
        if dogleg > 0.0 {
            let closed = matches!(m.targeting.upper, ascent_core::Upper::ClosedLoop(_));
            // A timed cut-off into a parking orbit (the optimal ascent's):
            // its program may yaw on the way up (the optimiser's dogleg
            // choice) or not; the closed loop's transfer turns the rest.
            let timed = matches!(m.targeting.upper, ascent_core::Upper::Timed(_));
            let steer = if closed && m.targeting.parking.is_some() {
                "the ascent flies to the parking orbit due east or west and the transfer burn turns the plane"
            } else if timed && m.targeting.parking.is_some() {
                "the ascent flies its program (and [mission.yaw]) to the parking orbit and the transfer burn turns the rest of the plane"
            } else if closed {
                "the closed loop turns the plane on the way up"
            } else if !m.yaw.is_empty() {
                "the yaw table ([mission.yaw]) turns the plane"
            } else {
                "but this flight never yaws (no closed loop, no [mission.yaw]): it stays in the launch plane"
            };
            let _ = writeln!(
                s,
                "  target inclination {:.2} deg, {:.2} deg below the latitude: launched due {}, a dogleg;\n    {steer}",
                i.to_degrees(),
                dogleg.to_degrees(),
                if i < std::f64::consts::FRAC_PI_2 { "east" } else { "west" }
            );
        } else {
            let _ = writeln!(
                s,
                "  target inclination {:.2} deg, {dir} launch: azimuth solved with the rotation correction",
                i.to_degrees()
            );
        }
    }
    if let Some(upper) = m.targeting.upper.law().caption() {
        let then = match (m.targeting.upper, m.targeting.parking) {
            (ascent_core::Upper::Timed(_), Some(_)) => {
                ", into the parking orbit; the closed loop flies the burns after the restart"
            }
            _ => "",
        };
        let _ = writeln!(s, "  vacuum phase: {}{then}", caption(&upper));
    }
    let _ = writeln!(
        s,
        "  target apoapsis {} x periapsis {}, {}",
        km(m.target.apoapsis_altitude_m),
        km(m.target.periapsis_altitude_m),
        caption(&m.guidance.law().caption())
    );
    if let Some(p) = m.targeting.parking {
        let coast = match (p.coast_s, m.targeting.periapsis_argument_rad) {
            (Some(t), _) => format!("a fixed {t:.1} s coast"),
            (None, Some(w)) => format!("the coast free: the transfer burn ends at u = {:.2} deg", w.to_degrees()),
            (None, None) => "the coast free: the transfer burn ends at the next node".into(),
        };
        let hohmann = if p.two_burns(&m.target) { "; a burn at the transfer's apoapsis" } else { "" };
        let _ = writeln!(
            s,
            "  parking orbit {} x {}, then a restart: {coast}{hohmann}",
            km(p.apoapsis_altitude_m),
            km(p.periapsis_altitude_m)
        );
    }
    let cut = match m.cutoff {
        Cutoff::Keplerian => "Keplerian apoapsis",
        Cutoff::FlatField => "seed's flat-field apoapsis estimate",
    };
    let _ = writeln!(s, "  cut-off on the {cut}");
    drag_line(s, vehicle, m);
    let _ = writeln!(s);
}

/// The summary's drag line: on (constant or against Mach) or off.
fn drag_line(s: &mut String, vehicle: &Vehicle, m: &Mission) {
    if m.drag && !vehicle.aero.drag_coefficient_table.is_empty() {
        let t = vehicle.aero.drag_coefficient_table.points();
        let lo = t.iter().fold(f64::INFINITY, |a, p| a.min(p[1]));
        let _ = writeln!(
            s,
            "  drag ON: C_d {lo} to {} against Mach ({} points) x area {:.2} m^2",
            vehicle.aero.drag_coefficient_table.max_drag_coefficient(),
            t.len(),
            vehicle.aero.reference_area_m2
        );
    } else if m.drag {
        let _ = writeln!(
            s,
            "  drag ON: C_d {} x area {:.2} m^2",
            vehicle.aero.drag_coefficient, vehicle.aero.reference_area_m2
        );
    } else {
        let _ = writeln!(s, "  drag OFF (as in the seed's final model); turn it on with --drag");
    }
}

/// The outcome, the final orbit (against the target), the end state and
/// the "why" lines.
fn outcome_section(
    s: &mut String,
    f: &Flight,
    summary: &Summary,
    verdict: &ascent_core::Verdict,
    inclination_rad: Option<f64>,
) {
    let _ = writeln!(s, "Outcome: {}", outcome_text(f.outcome));
    if let Some(o) = &f.final_orbit {
        if o.specific_energy_j_kg < 0.0 {
            let _ = writeln!(
                s,
                "  {}: apoapsis {}, periapsis {}, e {:.5}, i {:.2} deg, period {:.1} min",
                match (f.outcome == ascent_core::Outcome::Orbit, o.j2.is_some()) {
                    (true, false) => "final orbit",
                    (true, true) => "final orbit (osculating elements at the end)",
                    (false, _) => "osculating orbit at the end",
                },
                km(o.apoapsis_altitude_m),
                km(o.periapsis_altitude_m),
                o.eccentricity,
                o.inclination_deg,
                o.period_s / 60.0
            );
            if let Some(j) = &o.j2 {
                let sso = j.sun_synchronous_inclination_deg.map_or_else(
                    || "none for this a and e (|cos i| > 1)".to_string(),
                    |i| format!("{i:.2} deg for this a and e"),
                );
                let _ = writeln!(
                    s,
                    "  J2: nodal regression {:+.3} deg/day; sun-synchronous inclination {sso}",
                    j.nodal_regression_deg_day
                );
            }
            if let Some(miss) = &summary.against_target {
                against_target(s, f, o.inclination_deg, miss, inclination_rad);
            }
        } else {
            let _ =
                writeln!(s, "  open trajectory: e {:.4}, energy {:.1} J/kg", o.eccentricity, o.specific_energy_j_kg);
        }
    }
    if let Some(l) = &f.launch {
        launch_line(s, l);
    }
    let _ = writeln!(
        s,
        "  ended at t = {:.2} s, altitude {}, mass {:.1} kg",
        f.end_t_s,
        km(f.end_altitude_m),
        f.end_mass_kg
    );
    // With --iip-drag only (the lines are new): where the end's coast comes down.
    if let Some(d) = &f.end_iip_drag {
        let g = &f.end_ground;
        let _ = writeln!(
            s,
            "  over {:.4} deg, {:.4} deg (latitude, longitude), {} flown",
            g.latitude_deg,
            g.longitude_deg,
            km(g.downrange_m)
        );
        for (what, p) in [("vacuum", f.end_iip.as_ref()), ("with drag", Some(d))] {
            let Some(p) = p else { continue };
            let _ = writeln!(
                s,
                "  impact point ({what}): {:.4} deg, {:.4} deg, {} from the site, in {:.1} s",
                p.latitude_deg,
                p.longitude_deg,
                km(p.range_m),
                p.time_of_flight_s
            );
        }
    }
    if let Some(l) = &f.landing {
        let _ = writeln!(
            s,
            "  landed at t = {:.1} s: {:.4} deg, {:.4} deg (latitude, longitude), {:.1} m/s, {} from the site",
            l.t_s,
            l.latitude_deg,
            l.longitude_deg,
            l.speed_m_s,
            km(l.range_m)
        );
    }
    if f.outcome != ascent_core::Outcome::Orbit {
        for r in &summary.reasons {
            let _ = writeln!(s, "  {}", reason_text(r));
        }
    }
    let _ = writeln!(s, "  {}", esc(&verdict.sentence()));
    let _ = writeln!(s);
    drops(s, f);
}

/// What a drop's point is, in words: `impact`, `re-entry`.
/// The final orbit against the target: the apsides, the inclination's miss
/// only where it shows (a plane the flight did not turn to: a dogleg it
/// never yawed for), the node's where the mission names one.
fn against_target(s: &mut String, f: &Flight, i_deg: f64, miss: &ascent_core::TargetMiss, i_rad: Option<f64>) {
    let plane = match i_rad.map(|i| i_deg - i.to_degrees()) {
        Some(d) if d.abs() >= 0.005 => format!(", inclination {d:+.2} deg"),
        _ => String::new(),
    };
    let node = match f.launch.as_ref().and_then(|l| l.node_miss_deg) {
        Some(d) => format!(", node {d:+.3} deg"),
        None => String::new(),
    };
    let _ = writeln!(
        s,
        "  against the target: apoapsis {:+.2} km, periapsis {:+.2} km{plane}{node}",
        miss.apoapsis_m / 1000.0,
        miss.periapsis_m / 1000.0
    );
}

/// The launch: its time (solved in the window or given), the pass, and the
/// node reached against the target's, in the target's frame.
fn launch_line(s: &mut String, l: &ascent_core::LaunchReport) {
    let when = match (&l.launch_time_utc, l.window) {
        (Some(t), true) => format!("{t}, {:.1} s after the window opens", l.launch_delay_s),
        (Some(t), false) => t.clone(),
        (None, true) => format!("{:.1} s after the window opens", l.launch_delay_s),
        (None, false) => "at t = 0".to_string(),
    };
    let pass = match l.pass {
        ascent_core::LaunchDirection::Northerly => "northerly",
        ascent_core::LaunchDirection::Southerly => "southerly",
    };
    let frame = if l.node_frame == "inertial" { "right ascension" } else { "from the site's meridian at t = 0" };
    let node = l.node_deg.map_or_else(|| "none (no orbit)".to_string(), |n| format!("{n:.3} deg"));
    let _ = writeln!(
        s,
        "  launch: {when}, {pass} pass; ascending node {node} ({frame}), target {:.3} deg",
        l.target_node_deg
    );
}

pub fn drop_words(d: &ascent_core::Drop) -> &'static str {
    match d.fate {
        ascent_core::DropFate::Impact => "impact",
        ascent_core::DropFate::ReEntry => "re-entry",
        ascent_core::DropFate::Orbiting => "orbiting",
        ascent_core::DropFate::Aloft => "still aloft at the time limit",
    }
}

/// The "Drop zones" block (with --drop-zones only).
fn drops(s: &mut String, f: &Flight) {
    let Some(drops) = &f.drops else { return };
    let _ = writeln!(s, "Drop zones");
    if drops.is_empty() {
        let _ = writeln!(s, "  nothing separated");
    }
    for d in drops {
        let head = format!(
            "{} (separated at {:.1} s, beta {:.0} kg/m2)",
            user_name(&d.name),
            d.separation_t_s,
            d.ballistic_coefficient_kg_m2
        );
        match &d.point {
            Some(p) => {
                let _ = writeln!(
                    s,
                    "  {head}: {} at t = {:.1} s, {:.4} deg, {:.4} deg, {}{:.1} m/s, {} from the site, {} off the ground track",
                    drop_words(d),
                    p.t_s,
                    p.latitude_deg,
                    p.longitude_deg,
                    if p.altitude_m > 0.0 { format!("altitude {}, ", km(p.altitude_m)) } else { String::new() },
                    p.speed_m_s,
                    km(p.range_m),
                    km(p.cross_range_m)
                );
            }
            None => {
                let _ = writeln!(s, "  {head}: {}", drop_words(d));
            }
        }
    }
    let _ = writeln!(s);
}

/// The event and stage tables.
fn events_and_stages(s: &mut String, f: &Flight) {
    let _ = writeln!(s, "Events");
    let _ = writeln!(
        s,
        "  {:>10}  {:<22} {:<12} {:>13} {:>11} {:>11}",
        "t (s)", "event", "stage", "altitude (km)", "speed (m/s)", "mass (kg)"
    );
    for e in &f.events {
        // A jettison or an engine cut-off names what it dropped or shut down.
        let name = match &e.item {
            Some(item) => format!("{} ({})", e.name.as_str(), user_name(item)),
            None => e.name.as_str().to_string(),
        };
        let _ = writeln!(
            s,
            "  {:>10.3}  {:<22} {:<12} {:>13.3} {:>11.1} {:>11.1}",
            e.t_s,
            name,
            user_name(e.stage.as_deref().unwrap_or("")),
            e.altitude_m / 1000.0,
            e.speed_m_s,
            e.mass_kg
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "Stages");
    let _ = writeln!(
        s,
        "  {:<14} {:>12} {:>12} {:>12} {:>14}",
        "stage", "loaded (kg)", "left (kg)", "burnout (s)", "separated (s)"
    );
    let t = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
    for (i, st) in f.stages.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:<14} {:>12.1} {:>12.1} {:>12} {:>14}",
            format!("{} {}", i + 1, user_name(&st.name)),
            st.propellant_loaded_kg,
            st.propellant_left_kg,
            t(st.burnout_t_s),
            t(st.separation_t_s)
        );
    }
    let _ = writeln!(s);
}

/// Max-Q, the cut-off, the closed-loop guidance and the circularisation.
fn flight_reports(s: &mut String, f: &Flight) {
    if let Some(q) = &f.max_q {
        let _ = writeln!(
            s,
            "Max-Q: {:.2} kPa at t = {:.2} s, altitude {}, surface speed {:.1} m/s{}",
            q.q_pa / 1000.0,
            q.t_s,
            km(q.altitude_m),
            q.surface_speed_m_s,
            q.airspeed_m_s.map_or(String::new(), |a| format!(", airspeed {a:.1} m/s"))
        );
    }
    path_block(s, &f.path);
    if let Some(c) = &f.cutoff {
        let _ = writeln!(
            s,
            "Cut-off: t = {:.3} s at {}, {:.1} m/s; Keplerian apoapsis {}, seed's flat-field estimate {}",
            c.t_s,
            km(c.altitude_m),
            c.speed_m_s,
            km(c.keplerian_apoapsis_altitude_m),
            km(c.flat_field_apoapsis_altitude_m)
        );
    }
    if let Some(g) = &f.guidance {
        guidance_report(s, g);
    }
    if let Some(c) = &f.circularisation {
        circularisation_report(s, c);
    }
}

/// The closed-loop guidance's lines.
fn guidance_report(s: &mut String, g: &ascent_core::GuidanceReport) {
    let ended = match g.ended_by {
        GuidanceEnd::TargetReached => "target reached",
        GuidanceEnd::OutOfPropellant => "out of propellant",
        GuidanceEnd::Aborted => "aborted (impact or time limit)",
    };
    let _ = writeln!(
        s,
        "Closed-loop guidance: engaged at t = {:.2} s, {}; {} cycles; ended: {ended}",
        g.engaged_at_s,
        km(g.engaged_altitude_m),
        g.cycles
    );
    let miss = |x: Option<f64>| x.map_or("-".to_string(), |m| format!("{m:+.1} m"));
    let mut line = format!("  miss: apoapsis {}, periapsis {}", miss(g.apoapsis_error_m), miss(g.periapsis_error_m));
    if let Some(di) = g.inclination_error_deg {
        let _ = write!(line, ", inclination {di:+.4} deg");
    }
    let _ = writeln!(s, "{line}");
    if g.ended_by == GuidanceEnd::OutOfPropellant {
        let _ = writeln!(s, "  short by about {:.1} m/s of dv", g.dv_to_go_m_s);
    }
}

/// The circularisation's lines: the impulsive estimate and the burn flown.
fn circularisation_report(s: &mut String, c: &ascent_core::CircularisationReport) {
    let _ = writeln!(s, "Circularisation at apoapsis {}:", km(c.apoapsis_altitude_m));
    let burn = if c.impulsive_burn_time_s.is_finite() {
        format!("Tsiolkovsky burn time {:.1} s", c.impulsive_burn_time_s)
    } else {
        "more than the propellant left can give".to_string()
    };
    let _ = writeln!(s, "  seed's impulsive estimate (S0-14): dv = v* - v_a = {:.1} m/s, {burn}", c.impulsive_dv_m_s);
    match (c.start_t_s, c.end_t_s, c.finite_dv_m_s) {
        (Some(a), Some(b), Some(dv)) => {
            let _ = writeln!(
                s,
                "  finite burn flown: t = {a:.2} -> {b:.2} s ({:.1} s), ideal dv {dv:.1} m/s, ended: {}",
                b - a,
                c.ended_by.map_or("-", |e| e.as_str())
            );
        }
        (Some(a), _, _) => {
            let _ = writeln!(s, "  finite burn started at t = {a:.2} s and did not finish");
        }
        _ => {
            let _ = writeln!(s, "  the burn did not start");
        }
    }
}

/// The Δv budget and the solver's work.
/// Each burn of a multi-burn mission (a parking orbit): its window, Δv and losses.
fn burns(s: &mut String, f: &Flight) {
    if f.burns.is_empty() {
        return;
    }
    let _ = writeln!(s, "  per burn          from (s)    to (s)   ideal  gravity   drag  steering  ends at u (deg)");
    for b in &f.burns {
        let name = match b.burn {
            ascent_core::BurnKind::Ascent => "ascent",
            ascent_core::BurnKind::Transfer => "transfer",
            ascent_core::BurnKind::Apoapsis => "apoapsis",
        };
        let _ = writeln!(
            s,
            "    {name:<12} {:>10.1} {:>9.1} {:>7.1} {:>8.1} {:>6.1} {:>9.1} {:>16.2}",
            b.start_t_s,
            b.end_t_s,
            b.ideal_m_s,
            b.gravity_loss_m_s,
            b.drag_loss_m_s,
            b.steering_loss_m_s,
            b.end_argument_of_latitude_deg
        );
    }
}

fn budget_and_solver(s: &mut String, f: &Flight, solver: &SolverSetting<'_>) {
    let b = &f.delta_v;
    let _ = writeln!(s);
    let _ = writeln!(s, "Delta-v budget (m/s)");
    let _ = writeln!(s, "  ideal dv (integral of T/m)   {:>10.1}", b.ideal_m_s);
    let _ = writeln!(s, "  gravity loss                 {:>10.1}", b.gravity_loss_m_s);
    let _ = writeln!(s, "  drag loss                    {:>10.1}", b.drag_loss_m_s);
    let _ = writeln!(s, "  steering loss                {:>10.1}", b.steering_loss_m_s);
    if let Some(p) = b.plane_change_loss_m_s {
        let _ = writeln!(s, "    of which plane change      {p:>10.1}");
    }
    let _ = writeln!(s, "  speed gained |v| - |v0|      {:>10.1}", b.speed_change_m_s);
    let _ = writeln!(s, "  residual (ideal - gained - losses) {:.2e}", b.residual_m_s);
    burns(s, f);
    let _ = writeln!(s);
    let st = &f.solver;
    let integrator = solver.integrator;
    let tol = &solver.tolerance;
    let _ = writeln!(
        s,
        "Solver: {integrator} {tol}: {} right-hand-side evaluations, {} accepted and {} rejected steps",
        st.rhs_evaluations, st.accepted_steps, st.rejected_steps
    );
    if !solver.csv_written {
        let _ = writeln!(s, "(write the telemetry CSV with -o FILE)");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(esc("Z-MAP Kit"), "Z-MAP Kit");
        assert!(matches!(esc("Ünïcode ★"), Cow::Borrowed(_)));
        assert_eq!(esc("a\nOutcome: orbit reached"), "a\\nOutcome: orbit reached");
        assert_eq!(esc("\u{1b}[2K\r\t"), "\\u{1b}[2K\\r\\t");
        assert_eq!(esc("x\u{202e}y"), "x\\u{202e}y");
    }

    #[test]
    fn every_outcome_has_its_own_words() {
        use ascent_core::Outcome::*;
        let all = [Orbit, Suborbital, Impact, OutOfPropellant, Escape, TimeLimit, NoLiftOff];
        let words: std::collections::HashSet<&str> = all.iter().map(|o| outcome_text(*o)).collect();
        assert_eq!(words.len(), all.len());
        assert_eq!(outcome_text(Orbit), "orbit reached");
    }
}
