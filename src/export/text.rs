//! The readable text of a flight summary, a budget and a Δv split.
//!
//! Every string that came from the user's file (vehicle, stage and body
//! names, the file's path) goes through [`esc`], so a name with a newline or
//! a terminal escape cannot forge a line of the summary.

use ascent_core::estimate::budget::{Budget, DvSplit, FiniteThrustBurn, Required};
use ascent_core::flight::{self, Flight, GuidanceEnd, Sample};
use ascent_core::mission::{Cutoff, Guidance, KickTrigger, LaunchDirection, Mission, Upper};
use ascent_core::vehicle::Vehicle;
use std::borrow::Cow;
use std::cmp::Ordering;
use std::fmt::Write as _;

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
/// longer (`ascent_core::file::echo`: a 5 MB stage name printed four times
/// made a 20 MB budget), then [`esc`]. The JSON and CSV keep names whole
/// (they are data).
pub fn user_name(s: &str) -> Cow<'_, str> {
    match ascent_core::file::echo(s) {
        Cow::Borrowed(b) => esc(b),
        Cow::Owned(o) => Cow::Owned(esc(&o).into_owned()),
    }
}

/// A budget phase as printed: its stages' names, each cut by [`user_name`],
/// joined by " + " (the core's `name`, whole, when it lists no stages).
fn phase_name(p: &ascent_core::estimate::budget::Phase) -> Cow<'_, str> {
    if p.stages.is_empty() {
        return esc(&p.name);
    }
    Cow::Owned(p.stages.iter().map(|n| user_name(n)).collect::<Vec<_>>().join(" + "))
}

/// Format a length in km with sensible precision.
pub fn km(m: f64) -> String {
    if m.is_infinite() {
        "inf".into()
    } else {
        format!("{:.2} km", m / 1000.0)
    }
}

/// What the summary's "why" lines need from the telemetry, gathered one
/// sample at a time (so it can follow a stream of samples as well as a list).
#[derive(Debug, Clone, Default)]
pub struct Highlights {
    /// Highest sample: time, altitude, horizontal speed.
    top: Option<(f64, f64, f64)>,
    /// Best finite predicted apoapsis altitude seen, m.
    best_apoapsis_m: Option<f64>,
}

impl Highlights {
    /// Take one more sample into account.
    pub fn observe(&mut self, s: &Sample) {
        // The last of equal maxima wins, as `Iterator::max_by` does.
        if self.top.is_none_or(|(_, alt, _)| s.altitude_m.total_cmp(&alt) != Ordering::Less) {
            let horizontal = (s.speed_m_s.powi(2) - s.vertical_speed_m_s.powi(2)).max(0.0).sqrt();
            self.top = Some((s.t_s, s.altitude_m, horizontal));
        }
        if s.apoapsis_altitude_m.is_finite() {
            self.best_apoapsis_m =
                Some(self.best_apoapsis_m.map_or(s.apoapsis_altitude_m, |b| b.max(s.apoapsis_altitude_m)));
        }
    }
}

/// Whether the summary of this flight has "why" lines, which need the
/// telemetry's [`Highlights`].
pub fn needs_highlights(f: &Flight) -> bool {
    f.outcome != flight::Outcome::Orbit && f.outcome != flight::Outcome::NoLiftOff
}

/// How the flight was integrated, for the summary's last lines.
pub struct SolverSetting<'a> {
    /// `dopri5`, `dop853` or `rk4`.
    pub integrator: &'a str,
    /// `step 0.1 s` or `rtol 1e-9`.
    pub tolerance: String,
    /// Whether a telemetry CSV was written (else the summary says how to).
    pub csv_written: bool,
}

/// Plain-words reasons for a flight that did not reach orbit, from its budget and telemetry.
fn why(f: &Flight, h: &Highlights) -> Vec<String> {
    let mut out = Vec::new();
    let b = &f.delta_v;
    if f.outcome == flight::Outcome::NoLiftOff {
        return out;
    }
    if b.ideal_m_s > 0.0 {
        let pct = |x: f64| 100.0 * x / b.ideal_m_s;
        out.push(format!(
            "why: of {:.0} m/s of ideal dv, drag took {:.0} m/s ({:.0}%), gravity {:.0} m/s ({:.0}%), steering {:.0} m/s ({:.0}%)",
            b.ideal_m_s,
            b.drag_loss_m_s,
            pct(b.drag_loss_m_s),
            b.gravity_loss_m_s,
            pct(b.gravity_loss_m_s),
            b.steering_loss_m_s,
            pct(b.steering_loss_m_s)
        ));
    }
    if let Some((t, alt, horizontal)) = h.top {
        out.push(format!("highest point {} at t = {t:.1} s, {horizontal:.1} m/s horizontal speed there", km(alt)));
    }
    if f.cutoff.is_none() {
        let best = h.best_apoapsis_m.unwrap_or(f64::NEG_INFINITY);
        if best.is_finite() {
            out.push(format!(
                "the predicted apoapsis never reached the target {} (best {}): no cut-off",
                km(f.target_apoapsis_altitude_m),
                km(best)
            ));
        }
    }
    out
}

fn guidance_text(g: &Guidance) -> String {
    match g {
        Guidance::Exponential(ascent_core::guidance::Exponential { tau_s }) => {
            format!("exponential pitch program, tau = {tau_s} s (S0-10)")
        }
        Guidance::GravityTurn(ascent_core::guidance::GravityTurn { trigger, kick_angle_rad }) => {
            let t = match trigger {
                KickTrigger::Speed(v) => format!("at {v} m/s"),
                KickTrigger::Altitude(h) => format!("at {}", km(*h)),
            };
            format!("gravity turn, {:.2} deg kick {t}", kick_angle_rad.to_degrees())
        }
        Guidance::PitchTable(ascent_core::guidance::PitchTable { points, .. }) => {
            format!("pitch table ({} points)", points.len())
        }
    }
}

/// The text summary of a flight: what was flown, the outcome and orbit, the
/// events, the stages, max-Q, cut-off, circularisation, the Δv budget and the
/// solver's work. `highlights` feed the "why" lines of a flight that did not
/// reach orbit (see [`needs_highlights`]).
pub fn flight_summary(
    source: &str,
    vehicle: &Vehicle,
    m: &Mission,
    f: &Flight,
    highlights: &Highlights,
    solver: &SolverSetting<'_>,
) -> String {
    let mut s = String::new();
    let rot = if m.body.rotation_rate_rad_s != 0.0 { "rotating" } else { "no rotation" };
    let _ = writeln!(s, "{} ({})", user_name(&vehicle.name), esc(source));
    let _ = writeln!(
        s,
        "  lift-off mass {:.1} kg, payload {:.1} kg, {} stages",
        vehicle.lift_off_mass(),
        vehicle.payload_kg,
        vehicle.stages.len()
    );
    let _ = writeln!(
        s,
        "  body {} ({rot}), launch latitude {:.2} deg, azimuth {:.2} deg",
        user_name(&m.body.name),
        m.launch.latitude_rad.to_degrees(),
        m.launch_azimuth().unwrap_or(m.launch.azimuth_rad).to_degrees()
    );
    if let Some(i) = m.targeting.inclination_rad {
        let dir = match m.targeting.direction {
            LaunchDirection::Northerly => "northerly",
            LaunchDirection::Southerly => "southerly",
        };
        let _ = writeln!(
            s,
            "  target inclination {:.2} deg, {dir} launch: azimuth solved with the rotation correction",
            i.to_degrees()
        );
    }
    if let Upper::ClosedLoop(c) = m.targeting.upper {
        let engage = match c.engage_altitude_m {
            Some(h) => km(h),
            None => "the atmosphere's top".to_string(),
        };
        let _ = writeln!(
            s,
            "  vacuum phase: closed-loop guidance from {engage} (or where the apoapsis reaches the target), cycle {} s{}",
            c.cycle_s,
            if c.coast { "; transfer orbit, coast, circularise at apoapsis" } else { "" }
        );
    }
    let _ = writeln!(
        s,
        "  target apoapsis {} x periapsis {}, {}",
        km(m.target.apoapsis_altitude_m),
        km(m.target.periapsis_altitude_m),
        guidance_text(&m.guidance)
    );
    let cut = match m.cutoff {
        Cutoff::Keplerian => "Keplerian apoapsis",
        Cutoff::FlatField => "seed's flat-field apoapsis estimate",
    };
    let _ = writeln!(s, "  cut-off on the {cut}");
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
    let _ = writeln!(s);
    let _ = writeln!(s, "Outcome: {}", f.outcome_description);
    if let Some(o) = &f.final_orbit {
        if o.specific_energy_j_kg < 0.0 {
            let _ = writeln!(
                s,
                "  {}: apoapsis {}, periapsis {}, e {:.5}, i {:.2} deg, period {:.1} min",
                if f.outcome == flight::Outcome::Orbit { "final orbit" } else { "osculating orbit at the end" },
                km(o.apoapsis_altitude_m),
                km(o.periapsis_altitude_m),
                o.eccentricity,
                o.inclination_deg,
                o.period_s / 60.0
            );
            if f.outcome == flight::Outcome::Orbit {
                let _ = writeln!(
                    s,
                    "  against the target: apoapsis {:+.2} km, periapsis {:+.2} km",
                    (o.apoapsis_altitude_m - f.target_apoapsis_altitude_m) / 1000.0,
                    (o.periapsis_altitude_m - f.target_periapsis_altitude_m) / 1000.0
                );
            }
        } else {
            let _ =
                writeln!(s, "  open trajectory: e {:.4}, energy {:.1} J/kg", o.eccentricity, o.specific_energy_j_kg);
        }
    }
    let _ = writeln!(
        s,
        "  ended at t = {:.2} s, altitude {}, mass {:.1} kg",
        f.end_t_s,
        km(f.end_altitude_m),
        f.end_mass_kg
    );
    if f.outcome != flight::Outcome::Orbit {
        for line in why(f, highlights) {
            let _ = writeln!(s, "  {line}");
        }
    }
    let _ = writeln!(s);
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
    if let Some(q) = &f.max_q {
        let _ = writeln!(
            s,
            "Max-Q: {:.2} kPa at t = {:.2} s, altitude {}, surface speed {:.1} m/s",
            q.q_pa / 1000.0,
            q.t_s,
            km(q.altitude_m),
            q.surface_speed_m_s
        );
    }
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
        let mut line =
            format!("  miss: apoapsis {}, periapsis {}", miss(g.apoapsis_error_m), miss(g.periapsis_error_m));
        if let Some(di) = g.inclination_error_deg {
            let _ = write!(line, ", inclination {di:+.4} deg");
        }
        let _ = writeln!(s, "{line}");
        if g.ended_by == GuidanceEnd::OutOfPropellant {
            let _ = writeln!(s, "  short by about {:.1} m/s of dv", g.dv_to_go_m_s);
        }
    }
    if let Some(c) = &f.circularisation {
        let _ = writeln!(s, "Circularisation at apoapsis {}:", km(c.apoapsis_altitude_m));
        let burn = if c.impulsive_burn_time_s.is_finite() {
            format!("Tsiolkovsky burn time {:.1} s", c.impulsive_burn_time_s)
        } else {
            "more than the propellant left can give".to_string()
        };
        let _ =
            writeln!(s, "  seed's impulsive estimate (S0-14): dv = v* - v_a = {:.1} m/s, {burn}", c.impulsive_dv_m_s);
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
    let b = &f.delta_v;
    let _ = writeln!(s);
    let _ = writeln!(s, "Delta-v budget (m/s)");
    let _ = writeln!(s, "  ideal dv (integral of T/m)   {:>10.1}", b.ideal_m_s);
    let _ = writeln!(s, "  gravity loss                 {:>10.1}", b.gravity_loss_m_s);
    let _ = writeln!(s, "  drag loss                    {:>10.1}", b.drag_loss_m_s);
    let _ = writeln!(s, "  steering loss                {:>10.1}", b.steering_loss_m_s);
    let _ = writeln!(s, "  speed gained |v| - |v0|      {:>10.1}", b.speed_change_m_s);
    let _ = writeln!(s, "  residual (ideal - gained - losses) {:.2e}", b.residual_m_s);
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
    s
}
/// `+12.3` / `-4.0`: signed, one decimal.
fn signed(x: f64) -> String {
    format!("{x:+.1}")
}

/// One line of the "needs", "margin" and "split" sections: what it is, its
/// equation, the number, its unit and a short comment (kept within 100 columns).
fn row(s: &mut String, label: &str, eq: &str, num: &str, unit: &str, comment: &str) {
    let line = format!("  {label:<42}{eq:<11}{num:>9} {unit:<4} {comment}");
    let _ = writeln!(s, "{}", line.trim_end());
}

/// Comma-separated `items` after `head`, wrapped before 100 columns.
fn wrapped(s: &mut String, head: &str, items: &[String]) {
    let mut line = format!("  {head}");
    for (k, it) in items.iter().enumerate() {
        let piece = if k + 1 < items.len() { format!("{it},") } else { it.clone() };
        if line.len() + 1 + piece.len() > 98 {
            let _ = writeln!(s, "{line}");
            line = format!("    {piece}");
        } else {
            line.push(' ');
            line.push_str(&piece);
        }
    }
    let _ = writeln!(s, "{line}");
}

/// The text of a budget: what the vehicle has, what the target needs, the
/// margin and the S2-5.30 stage split. `burn_label` gives the short name of
/// a finite-thrust burn in its table.
pub fn budget(
    source: &str,
    n_stages: usize,
    m: &Mission,
    b: &Budget,
    burn_label: &dyn Fn(&FiniteThrustBurn) -> String,
) -> String {
    let mut s = String::new();
    let body = &m.body;
    let rot = if b.rotation {
        format!("rotating, equatorial surface speed {:.2} m/s", body.rotation_rate_rad_s * body.radius_m)
    } else {
        "no rotation".to_string()
    };
    let _ = writeln!(s, "{} ({})", user_name(&b.vehicle), esc(source));
    let _ = writeln!(s, "  body {}: {rot}", user_name(&b.body));
    let _ = writeln!(
        s,
        "  surface gravity mu/R^2 {:.3} m/s^2, surface pressure {:.3} kPa",
        body.surface_gravity(),
        body.atmosphere.surface_pressure() / 1000.0
    );
    let _ =
        writeln!(s, "  lift-off mass {:.1} kg, payload {:.1} kg, {n_stages} stages", b.lift_off_mass_kg, b.payload_kg);
    let _ = writeln!(
        s,
        "  target orbit: periapsis {} x apoapsis {}",
        km(b.target_periapsis_altitude_m),
        km(b.target_apoapsis_altitude_m)
    );
    let _ = writeln!(
        s,
        "  launch latitude {:.2} deg, azimuth {:.2} deg, pad altitude {}",
        m.launch.latitude_rad.to_degrees(),
        m.launch.azimuth_rad.to_degrees(),
        km(m.launch.altitude_m)
    );
    if b.drag {
        let _ = writeln!(s, "  drag ON: loss estimated by S2-4.27; leave it out with --no-drag");
    } else {
        let _ = writeln!(s, "  drag OFF (as in the seed's final model); include the estimate with --drag");
    }

    // What the vehicle has.
    let _ = writeln!(s);
    let _ = writeln!(s, "What the vehicle has: burn phases at full throttle, in time order");
    let _ = writeln!(s, "  dv = ve ln(m0/m1) (S2-1.9), ve = mass-flow weighted exhaust velocity of the burning");
    let _ = writeln!(
        s,
        "  engines (S2-1.14); SL = at the surface pressure of {}; T/W at ignition vs mu/R^2",
        user_name(&b.body)
    );
    let _ = writeln!(
        s,
        "  {:<16}{:>7}{:>7}{:>9}{:>9}{:>9}{:>9}{:>9}{:>9}{:>9}",
        "phase", "start", "burn", "m0", "m1", "ve vac", "dv vac", "dv SL", "T/W SL", "T/W vac"
    );
    let _ = writeln!(
        s,
        "  {:<16}{:>7}{:>7}{:>9}{:>9}{:>9}{:>9}{:>9}",
        "", "(s)", "(s)", "(kg)", "(kg)", "(m/s)", "(m/s)", "(m/s)"
    );
    for p in &b.phases {
        let _ = writeln!(
            s,
            "  {:<16}{:>7.2}{:>7.2}{:>9.1}{:>9.1}{:>9.1}{:>9.1}{:>9.1}{:>9.2}{:>9.2}",
            phase_name(p),
            p.start_time_s,
            p.burn_time_s,
            p.ignition_mass_kg,
            p.burnout_mass_kg,
            p.exhaust_velocity_vacuum_m_s,
            p.dv_vacuum_m_s,
            p.dv_sea_level_m_s,
            p.twr_sea_level,
            p.twr_vacuum
        );
    }
    let a = &b.available;
    let _ = writeln!(
        s,
        "  {:<16}{:>7}{:>7.2}{:>9}{:>9}{:>9}{:>9.1}{:>9.1}",
        "total", "", a.burn_time_s, "", "", "", a.dv_vacuum_m_s, a.dv_sea_level_m_s
    );
    let drops: Vec<String> = b
        .phases
        .iter()
        .flat_map(|p| {
            let t = p.start_time_s + p.burn_time_s;
            p.separated.iter().map(move |n| format!("{} at {t:.1} s", user_name(n)))
        })
        .collect();
    if !drops.is_empty() {
        wrapped(&mut s, "separations (their dry mass drops between m1 and the next m0):", &drops);
    }
    row(&mut s, "effective dv, the figure the margin uses", "", &format!("{:.1}", a.dv_effective_m_s), "m/s", "");
    let _ = writeln!(s, "    (phase 1 at the mean of its SL and vacuum dv, later phases in vacuum)");

    // What the target needs.
    let _ = writeln!(s);
    let _ = writeln!(s, "What the target needs: characteristic velocity V_ch (seed 002's estimators)");
    let l = &b.lift_off;
    row(
        &mut s,
        &format!("lift-off thrust, first group at {:.1} kPa", l.pressure_pa / 1000.0),
        "",
        &format!("{:.1}", l.thrust_n / 1000.0),
        "kN",
        &format!("on {:.1} kg", l.mass_kg),
    );
    row(&mut s, "start overload W_s = (F/m0) R0^2/K", "(S2-4.11)", &format!("{:.3}", l.w_s), "", "");
    // The book holds the thrust acceleration at W_s all the way; say which way
    // this vehicle departs from that.
    let weakest = b.phases.iter().skip(1).min_by(|a, c| a.twr_vacuum.total_cmp(&c.twr_vacuum));
    match weakest {
        Some(p) if p.twr_vacuum < l.w_s => {
            let _ =
                writeln!(s, "    (the book holds the thrust acceleration at W_s all the way; this vehicle's falls to");
            let _ = writeln!(
                s,
                "    {:.2} g at \"{}\" ignition (vacuum T/W), so expect the flight to need more than this)",
                p.twr_vacuum,
                phase_name(p)
            );
        }
        _ => {
            let _ = writeln!(
                s,
                "    (the book holds the thrust acceleration at W_s all the way; this vehicle's only grows"
            );
            let _ = writeln!(s, "    as it burns and stages, so the estimate errs on the safe side)");
        }
    }
    match &b.required {
        Some(r) => required_text(&mut s, b, r, burn_label),
        None => {
            let _ = writeln!(
                s,
                "  the vehicle cannot lift off: W_s = {:.3} <= 1, thrust at the pad does not exceed weight",
                l.w_s
            );
        }
    }

    // Margin.
    let _ = writeln!(s);
    let _ = writeln!(s, "Margin");
    row(&mut s, "available dv (effective, as above)", "", &format!("{:.1}", a.dv_effective_m_s), "m/s", "");
    match (&b.required, b.margin_m_s, b.margin_all_vacuum_m_s) {
        (Some(r), Some(mg), Some(mv)) => {
            row(&mut s, "required V_ch", "", &format!("{:.1}", r.v_ch_m_s), "m/s", "");
            let verdict = if mg >= 0.0 { "enough" } else { "NOT enough" };
            row(&mut s, "margin = available - required", "", &signed(mg), "m/s", verdict);
            row(&mut s, "margin with every phase in vacuum", "", &signed(mv), "m/s", "");
        }
        _ => {
            let _ = writeln!(s, "  no margin: the vehicle cannot lift off (W_s = {:.3} <= 1)", b.lift_off.w_s);
        }
    }
    let mp = &b.max_payload;
    match (mp.payload_kg, mp.margin_m_s) {
        (Some(p), Some(_)) => {
            row(
                &mut s,
                "largest payload for a zero margin",
                "",
                &format!("{p:.1}"),
                "kg",
                &format!("now {:.1} kg", b.payload_kg),
            );
        }
        _ => {
            let _ = writeln!(s, "  largest payload for a zero margin: none ({})", esc(&mp.note));
        }
    }

    // Staging.
    let _ = writeln!(s);
    let _ = writeln!(s, "Stage split by S2-5.30 (I_s (1 - Z/s) equal for all stages: minimum lift-off mass)");
    match &b.staging {
        Some(st) => {
            let _ = writeln!(
                s,
                "  each stage taken as a serial stage: I_s = its vacuum ve (S2-1.14), s = (dry + propellant)"
            );
            let _ = writeln!(s, "  / dry (S2-5.5); parallel boosters are approximated as a serial first stage");
            let _ = writeln!(
                s,
                "  {:<16}{:>9}{:>8}{:>9}{:>10}{:>9}{:>10}{:>10}{:>11}",
                "stage", "I_s", "s", "Z", "dv", "Z opt", "dv opt", "dry opt", "prop opt"
            );
            let _ = writeln!(
                s,
                "  {:<16}{:>9}{:>8}{:>9}{:>10}{:>9}{:>10}{:>10}{:>11}",
                "", "(m/s)", "S2-5.5", "S2-5.21", "(m/s)", "", "(m/s)", "(kg)", "(kg)"
            );
            for r in &st.stages {
                let _ = writeln!(
                    s,
                    "  {:<16}{:>9.1}{:>8.3}{:>9.4}{:>10.1}{:>9.4}{:>10.1}{:>10.1}{:>11.1}",
                    user_name(&r.name),
                    r.specific_impulse_m_s,
                    r.structural_parameter,
                    r.actual_z,
                    r.actual_dv_m_s,
                    r.optimal_z,
                    r.optimal_dv_m_s,
                    r.optimal_structure_mass_kg,
                    r.optimal_propellant_mass_kg
                );
            }
            row(
                &mut s,
                "serial dv of the vehicle, sum I_s ln Z",
                "(S2-5.20)",
                &format!("{:.1}", st.serial_dv_m_s),
                "m/s",
                "",
            );
            row(
                &mut s,
                "common value I_s (1 - Z/s) at the optimum",
                "(S2-5.30)",
                &format!("{:.1}", st.lagrange_value_m_s),
                "m/s",
                "",
            );
            let unused: Vec<String> =
                st.stages.iter().filter(|r| r.optimal_dv_m_s == 0.0).map(|r| user_name(&r.name).into_owned()).collect();
            if !unused.is_empty() {
                let _ = writeln!(
                    s,
                    "  {} get no dv at the optimum: their I_s (1 - 1/s) is below the common value, so",
                    unused.join(", ")
                );
                let _ = writeln!(s, "  S2-5.30 would leave them out (it weighs masses only, not thrust or lift-off)");
            }
            row(
                &mut s,
                "same dv and payload: optimum lift-off mass",
                "",
                &format!("{:.1}", st.optimal_lift_off_mass_kg),
                "kg",
                &format!("now {:.1} kg: {:+.1} kg", st.actual_lift_off_mass_kg, -st.lift_off_saving_kg),
            );
            row(
                &mut s,
                "same dv and lift-off mass: optimum payload",
                "",
                &format!("{:.1}", st.optimal_payload_kg),
                "kg",
                &format!("now {:.1} kg: {:+.1} kg", st.actual_payload_kg, st.payload_gain_kg),
            );
        }
        None => {
            let _ = writeln!(s, "  not applicable: {}", esc(b.staging_note.as_deref().unwrap_or("-")));
        }
    }
    s
}

fn required_text(s: &mut String, b: &Budget, r: &Required, burn_label: &dyn Fn(&FiniteThrustBurn) -> String) {
    row(
        s,
        "ballistic efficiency eta_b",
        "(S2-4.15)",
        &format!("{:.4}", r.eta_b),
        "",
        &format!("lower bound {:.4} (S2-4.13)", r.eta_b_lower_bound),
    );
    row(
        s,
        "gravity-turn radius ratio R/R0",
        "(S2-4.16)",
        &format!("{:.5}", r.turn_radius_ratio),
        "",
        &format!("R at {}", km(r.turn_altitude_m)),
    );
    row(
        s,
        "V_ch to circular speed at R, no drag",
        "(S2-4.9)",
        &format!("{:.1}", r.v_ch_turn_no_drag_m_s),
        "m/s",
        &format!("v_circ(R) = {:.1} m/s", r.turn_circular_speed_m_s),
    );
    let d = &r.drag;
    if d.applied {
        row(s, "drag loss, through Q_a in S2-4.9", "(S2-4.27)", &signed(d.loss_m_s), "m/s", "");
        let _ = writeln!(
            s,
            "    Q_a = (W_s - 1) (C_x/m) S_m rho0 g H^2 = {:.0} m^2/s^2 with C_x {}, S_m {:.2} m^2,",
            d.q_a_m2_s2, d.drag_coefficient, d.reference_area_m2
        );
        let _ = writeln!(
            s,
            "    rho0 {:.3} kg/m^3, H {}, m = lift-off mass (vertical climb through the dense layers)",
            d.density_kg_m3,
            d.scale_height_m.map_or("-".to_string(), km)
        );
    } else {
        row(s, "drag loss", "(S2-4.27)", &signed(0.0), "m/s", &esc(&d.note));
    }
    row(
        s,
        &format!("correction R -> periapsis {}", km(b.target_periapsis_altitude_m)),
        "(S2-4.17)",
        &signed(r.ellipse_dv1_m_s),
        "m/s",
        "impulsive",
    );
    row(
        s,
        &format!("apoapsis to {}, burn at periapsis", km(b.target_apoapsis_altitude_m)),
        "(S2-4.18)",
        &signed(r.ellipse_dv2_m_s),
        "m/s",
        "impulsive",
    );
    let ro = &r.rotation;
    let comment = if ro.applied {
        format!(
            "{}; site at {:.1} m/s",
            if ro.correction_m_s <= 0.0 { "saving" } else { "penalty" },
            ro.surface_speed_site_m_s
        )
    } else {
        esc(&ro.note).into_owned()
    };
    row(
        s,
        &format!("rotation of the body, i = {:.2} deg", ro.inclination_deg),
        "(S2-4.20)",
        &signed(ro.correction_m_s),
        "m/s",
        &comment,
    );
    if ro.applied {
        let src = if ro.inclination_given { "given by --inclination" } else { "from the azimuth and the site's speed" };
        let _ = writeln!(s, "    (i {src}; V_P = {:.1} m/s needed at periapsis, S2-4.21)", ro.pericentre_speed_m_s);
    }
    if let Some(t) = &r.transfer {
        row(
            s,
            &format!("Hohmann transfer to {} circular", km(t.arrival_altitude_m)),
            "(S2-3.18)",
            &signed(t.dv_total_m_s),
            "m/s",
            &format!("{:.1} + {:.1}, impulsive", t.dv1_m_s, t.dv2_m_s),
        );
        let _ = writeln!(
            s,
            "    (burns S2-3.16 at periapsis, S2-3.17 at {}; transfer a = {}, {:.1} min, S2-2.50)",
            km(t.arrival_altitude_m),
            km(t.transfer_semi_major_axis_m),
            t.transfer_time_s / 60.0
        );
    }
    row(s, "V_ch with every manoeuvre impulsive", "", &format!("{:.1}", r.v_ch_impulsive_m_s), "m/s", "");
    if r.finite_thrust.is_empty() {
        let _ = writeln!(s, "  finite-thrust correction (S2-3.12): no positive impulsive burn to correct");
    } else {
        let _ =
            writeln!(s, "  finite thrust: each impulsive burn times 1 + 0.0039 (g0/w_t)^2, w_t = vacuum thrust/mass");
        let _ = writeln!(s, "  of the phase flying it, at its start; g0 = K/r^2 where it is made:");
        let mut outside = false;
        let mut beyond = false;
        for f in &r.finite_thrust {
            let mut mark = String::new();
            if !f.within_book_range {
                mark.push_str(" (!)");
                outside = true;
            }
            if f.beyond_available {
                mark.push_str(" (*)");
                beyond = true;
            }
            row(
                s,
                &format!("  {} ({}), by {}", esc(&burn_label(f)), f.equation, user_name(&f.phase)),
                "(S2-3.12)",
                &signed(f.extra_m_s),
                "m/s",
                &format!("x{:.5}, w_t/g0 {:.2}{mark}", f.factor, f.thrust_acceleration_m_s2 / f.local_gravity_m_s2),
            );
        }
        if outside {
            let _ = writeln!(s, "    (!) w_t < 0.5 g0: beyond the range the book quotes S2-3.12 for; applied anyway");
        }
        if beyond {
            let _ =
                writeln!(s, "    (*) the burn starts beyond the vehicle's dv: the last phase's burnout state was used");
        }
    }
    row(s, "required V_ch", "", &format!("{:.1}", r.v_ch_m_s), "m/s", "");
}

/// The text of an optimal Δv split between the file's stages (S2-5.30).
pub fn dv_split(source: &str, vehicle: &str, d: &DvSplit) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{} ({})", user_name(vehicle), esc(source));
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Optimal split of dv = {:.1} m/s between the stages (S2-5.30), payload {:.1} kg",
        d.dv_m_s, d.payload_kg
    );
    let _ = writeln!(s, "  each stage of the file as a serial stage: I_s = its vacuum ve (S2-1.14), s = (dry +");
    let _ = writeln!(s, "  propellant) / dry (S2-5.5); masses by S2-5.16..5.29, each stage carries those above it");
    row(&mut s, "limit with no payload: sum I_s ln s", "(S2-5.10)", &format!("{:.1}", d.limit_m_s), "m/s", "");
    row(&mut s, "common value I_s (1 - Z/s)", "(S2-5.30)", &format!("{:.1}", d.lagrange_value_m_s), "m/s", "");
    let _ = writeln!(
        s,
        "  {:<12}{:>9}{:>7}{:>8}{:>9}{:>11}{:>9}{:>10}{:>10}{:>10}",
        "stage", "I_s", "s", "Z", "dv", "M_n", "M_n/m_PL", "stage", "dry", "prop"
    );
    let _ = writeln!(
        s,
        "  {:<12}{:>9}{:>7}{:>8}{:>9}{:>11}{:>9}{:>10}{:>10}{:>10}",
        "", "(m/s)", "S2-5.5", "S2-5.21", "(m/s)", "(kg)", "S2-5.26", "(kg)", "(kg)", "(kg)"
    );
    for r in &d.stages {
        let _ = writeln!(
            s,
            "  {:<12}{:>9.1}{:>7.3}{:>8.4}{:>9.1}{:>11.1}{:>9.3}{:>10.1}{:>10.1}{:>10.1}",
            user_name(&r.name),
            r.specific_impulse_m_s,
            r.structural_parameter,
            r.z,
            r.dv_m_s,
            r.mass_at_ignition_kg,
            r.mass_at_ignition_over_payload,
            r.stage_mass_kg,
            r.structure_mass_kg,
            r.propellant_mass_kg
        );
    }
    let _ = writeln!(s, "  (M_n: mass at ignition of stage n with all above it, S2-5.16, 5.22; stage = dry + prop,");
    let _ = writeln!(s, "  S2-5.23; dry S2-5.24; prop S2-5.25; payload-referred forms S2-5.26..5.29)");
    let unused: Vec<Cow<str>> = d.stages.iter().filter(|r| r.dv_m_s == 0.0).map(|r| user_name(&r.name)).collect();
    if !unused.is_empty() {
        let _ = writeln!(s, "  {} get no dv: S2-5.30 would leave them out", unused.join(", "));
    }
    row(&mut s, "lift-off mass M_1", "(S2-5.19)", &format!("{:.1}", d.lift_off_mass_kg), "kg", "");
    row(
        &mut s,
        "the file's vehicle, for comparison",
        "",
        &format!("{:.1}", d.actual_lift_off_mass_kg),
        "kg",
        &format!("for {:.1} m/s serial dv", d.actual_serial_dv_m_s),
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::file;
    use ascent_core::mission::{Options, Target};

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(esc("Z-MAP Kit"), "Z-MAP Kit");
        assert!(matches!(esc("Ünïcode ★"), Cow::Borrowed(_)));
        assert_eq!(esc("a\nOutcome: orbit reached"), "a\\nOutcome: orbit reached");
        assert_eq!(esc("\u{1b}[2K\r\t"), "\\u{1b}[2K\\r\\t");
        assert_eq!(esc("x\u{202e}y"), "x\\u{202e}y");
    }

    #[test]
    fn highlights_are_those_of_the_whole_list() {
        let f = file::load_str(file::ZMAP_TOML).unwrap();
        let mut m = f.mission.clone();
        m.target = Target::circular(2_000_000.0);
        let flight = flight::simulate(&f.vehicle, &m, &Options::default()).unwrap();
        assert!(needs_highlights(&flight));
        let s = &flight.samples;
        let top = s.iter().max_by(|a, b| a.altitude_m.total_cmp(&b.altitude_m)).unwrap();
        let best = s.iter().map(|s| s.apoapsis_altitude_m).filter(|a| a.is_finite()).fold(f64::NEG_INFINITY, f64::max);
        let mut h = Highlights::default();
        s.iter().for_each(|x| h.observe(x));
        let (t, alt, _) = h.top.unwrap();
        assert_eq!((t, alt), (top.t_s, top.altitude_m));
        assert_eq!(h.best_apoapsis_m, Some(best));
    }
}
