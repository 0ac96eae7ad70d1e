//! The readable text of a budget and of a Δv split: sections of rows, each
//! only formatting what the core's [`Budget`] and [`DvSplit`] hold.

use super::{esc, km, user_name};
use ascent_core::budget::{
    Budget, BurnPhase, DragNote, DvSplit, FiniteThrustBurn, MarginNote, PayloadNote, Required, RotationEstimate,
    RotationNote, StagingNote,
};
use ascent_core::payload::EstimateNote;
use ascent_core::Mission;
use std::borrow::Cow;
use std::fmt::Write as _;

/// The words of the budget's margin note (JSON `margin_note`).
pub fn margin_note_text(n: MarginNote) -> String {
    match n {
        MarginNote::AvailableMinusRequired => "available dv (first phase at the mean of sea-level and vacuum \
                                               exhaust velocity, later phases in vacuum) minus the required V_ch"
            .to_string(),
        MarginNote::CannotLiftOff { w_s } => {
            format!("the vehicle cannot lift off: W_s = {w_s:.4} <= 1 (thrust at the pad does not exceed weight)")
        }
    }
}

/// The words of why there is no staging comparison (JSON `staging_note`).
pub fn staging_note_text(n: &StagingNote) -> String {
    match n {
        StagingNote::NoPayload => "no payload: the S2-5.30 optimum is sized for a payload > 0".to_string(),
        StagingNote::CannotBeSized(e) => format!("the optimum cannot be sized: {e}"),
    }
}

/// The words of the drag estimate's note (JSON `required.drag.note`).
pub fn drag_note_text(n: DragNote) -> &'static str {
    match n {
        DragNote::Off => "drag off in this mission",
        DragNote::NoAtmosphere => "no atmosphere at the pad",
        DragNote::NoDragArea => "the vehicle has no drag area",
        DragNote::VerticalClimb => "vertical climb through the dense layers, lift-off mass",
    }
}

/// The words of the largest payload's note (JSON `max_payload.note`).
pub fn payload_note_text(n: PayloadNote) -> Cow<'static, str> {
    match n {
        PayloadNote::Bisection => {
            "bisection on the payload mass, recomputing the vehicle's dv and the target's V_ch".into()
        }
        PayloadNote::NoLiftOff => "cannot lift off even without payload (W_s <= 1)".into(),
        PayloadNote::NegativeMargin(m) => format!("even without payload the margin is negative ({m:.1} m/s)").into(),
    }
}

/// The words of why a payload search has no budget estimate
/// (JSON `estimate.note`; empty when there is an estimate).
pub fn estimate_note_text(n: Option<&EstimateNote>) -> Cow<'static, str> {
    match n {
        None => "".into(),
        Some(EstimateNote::Budget(n)) => payload_note_text(*n),
        Some(EstimateNote::Failed(e)) => e.to_string().into(),
    }
}

/// The words of the rotation estimate's note (JSON `required.rotation.note`).
pub fn rotation_note_text(n: RotationNote) -> &'static str {
    match n {
        RotationNote::Off => "rotation off",
        RotationNote::Pole => "launch from a pole: the surface does not move",
        RotationNote::Saving => "a saving (prograde launch)",
        RotationNote::Penalty => "a penalty (retrograde launch)",
    }
}

/// A budget phase as printed: its stages' names, each cut by [`user_name`],
/// joined by " + " (the core's `name`, whole, when it lists no stages).
fn phase_name(p: &ascent_core::budget::BurnPhase) -> Cow<'_, str> {
    if p.stages.is_empty() {
        return esc(&p.name);
    }
    Cow::Owned(p.stages.iter().map(|n| user_name(n)).collect::<Vec<_>>().join(" + "))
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
    budget_head(&mut s, source, n_stages, m, b);
    budget_available(&mut s, b);
    budget_required(&mut s, b, burn_label);
    budget_margin(&mut s, b);
    budget_staging(&mut s, b);
    s
}

/// The walk's assumption for the air-lit stages `names` lit by an altitude
/// (none: nothing is written), after the budget's text.
pub fn altitude_ignitions(s: &mut String, names: &[String]) {
    if names.is_empty() {
        return;
    }
    let _ = writeln!(s);
    for n in names {
        let _ = writeln!(
            s,
            "note: {} ignites at an altitude, which the budget cannot know ahead: its walk lights it at the first \
             burnout of another stage of its burn group",
            user_name(n)
        );
    }
}

/// The budget's head: the vehicle, the body, the target, the launch and the drag rule.
fn budget_head(s: &mut String, source: &str, n_stages: usize, m: &Mission, b: &Budget) {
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
}

/// What the vehicle has: its burn phases at full throttle and the effective Δv.
fn budget_available(s: &mut String, b: &Budget) {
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
        "  {:<16}{:>7}{:>7}{:>10}{:>10}{:>9}{:>9}{:>9}{:>9}{:>9}",
        "phase", "start", "burn", "m0", "m1", "ve vac", "dv vac", "dv SL", "T/W SL", "T/W vac"
    );
    let _ = writeln!(
        s,
        "  {:<16}{:>7}{:>7}{:>10}{:>10}{:>9}{:>9}{:>9}",
        "", "(s)", "(s)", "(kg)", "(kg)", "(m/s)", "(m/s)", "(m/s)"
    );
    for p in &b.phases {
        let _ = writeln!(
            s,
            "  {:<16}{:>7.2}{:>7.2}{:>10.1}{:>10.1}{:>9.1}{:>9.1}{:>9.1}{:>9.2}{:>9.2}",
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
        "  {:<16}{:>7}{:>7.2}{:>10}{:>10}{:>9}{:>9.1}{:>9.1}",
        "total", "", a.burn_time_s, "", "", "", a.dv_vacuum_m_s, a.dv_sea_level_m_s
    );
    let drops = at_phase_ends(b, |p| &p.separated);
    if !drops.is_empty() {
        wrapped(s, "separations (their dry mass drops between m1 and the next m0):", &drops);
    }
    let jettisons = at_phase_ends(b, |p| &p.jettisoned);
    if !jettisons.is_empty() {
        wrapped(s, "jettisons (their mass drops between m1 and the next m0):", &jettisons);
    }
    row(s, "effective dv, the figure the margin uses", "", &format!("{:.1}", a.dv_effective_m_s), "m/s", "");
    let _ = writeln!(s, "    (phase 1 at the mean of its SL and vacuum dv, later phases in vacuum)");
}

/// "NAME at T s" for each name `of` a phase lists, T the phase's end.
fn at_phase_ends(b: &Budget, of: impl Fn(&BurnPhase) -> &Vec<String>) -> Vec<String> {
    b.phases
        .iter()
        .flat_map(|p| {
            let t = p.start_time_s + p.burn_time_s;
            of(p).iter().map(move |n| format!("{} at {t:.1} s", user_name(n)))
        })
        .collect()
}

/// What the target needs: the lift-off, the start overload and the required V_ch.
fn budget_required(s: &mut String, b: &Budget, burn_label: &dyn Fn(&FiniteThrustBurn) -> String) {
    let _ = writeln!(s);
    let _ = writeln!(s, "What the target needs: characteristic velocity V_ch (seed 002's estimators)");
    let l = &b.lift_off;
    row(
        s,
        &format!("lift-off thrust, first group at {:.1} kPa", l.pressure_pa / 1000.0),
        "",
        &format!("{:.1}", l.thrust_n / 1000.0),
        "kN",
        &format!("on {:.1} kg", l.mass_kg),
    );
    row(s, "start overload W_s = (F/m0) R0^2/K", "(S2-4.11)", &format!("{:.3}", l.w_s), "", "");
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
        Some(r) => required_text(s, b, r, burn_label),
        None => {
            let _ = writeln!(
                s,
                "  the vehicle cannot lift off: W_s = {:.3} <= 1, thrust at the pad does not exceed weight",
                l.w_s
            );
        }
    }
}

/// The margin: available against required, and the largest payload.
fn budget_margin(s: &mut String, b: &Budget) {
    let _ = writeln!(s);
    let a = &b.available;
    let _ = writeln!(s, "Margin");
    row(s, "available dv (effective, as above)", "", &format!("{:.1}", a.dv_effective_m_s), "m/s", "");
    match (&b.required, b.margin_m_s, b.margin_all_vacuum_m_s) {
        (Some(r), Some(mg), Some(mv)) => {
            row(s, "required V_ch", "", &format!("{:.1}", r.v_ch_m_s), "m/s", "");
            let verdict = if mg >= 0.0 { "enough" } else { "NOT enough" };
            row(s, "margin = available - required", "", &signed(mg), "m/s", verdict);
            row(s, "margin with every phase in vacuum", "", &signed(mv), "m/s", "");
        }
        _ => {
            let _ = writeln!(s, "  no margin: the vehicle cannot lift off (W_s = {:.3} <= 1)", b.lift_off.w_s);
        }
    }
    let mp = &b.max_payload;
    match (mp.payload_kg, mp.margin_m_s) {
        (Some(p), Some(_)) => {
            row(
                s,
                "largest payload for a zero margin",
                "",
                &format!("{p:.1}"),
                "kg",
                &format!("now {:.1} kg", b.payload_kg),
            );
        }
        _ => {
            let _ = writeln!(s, "  largest payload for a zero margin: none ({})", esc(&payload_note_text(mp.note)));
        }
    }
}

/// The S2-5.30 stage split.
fn budget_staging(s: &mut String, b: &Budget) {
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
                s,
                "serial dv of the vehicle, sum I_s ln Z",
                "(S2-5.20)",
                &format!("{:.1}", st.serial_dv_m_s),
                "m/s",
                "",
            );
            row(
                s,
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
                s,
                "same dv and payload: optimum lift-off mass",
                "",
                &format!("{:.1}", st.optimal_lift_off_mass_kg),
                "kg",
                &format!("now {:.1} kg: {:+.1} kg", st.actual_lift_off_mass_kg, -st.lift_off_saving_kg),
            );
            row(
                s,
                "same dv and lift-off mass: optimum payload",
                "",
                &format!("{:.1}", st.optimal_payload_kg),
                "kg",
                &format!("now {:.1} kg: {:+.1} kg", st.actual_payload_kg, st.payload_gain_kg),
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  not applicable: {}",
                esc(&b.staging_note.as_ref().map_or("-".to_string(), staging_note_text))
            );
        }
    }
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
        row(s, "drag loss", "(S2-4.27)", &signed(0.0), "m/s", &esc(drag_note_text(d.note)));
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
    rotation_and_transfer(s, r);
    row(s, "V_ch with every manoeuvre impulsive", "", &format!("{:.1}", r.v_ch_impulsive_m_s), "m/s", "");
    finite_thrust_rows(s, r, burn_label);
    row(s, "required V_ch", "", &format!("{:.1}", r.v_ch_m_s), "m/s", "");
}

/// The rotation correction and the Hohmann transfer of the required V_ch.
fn rotation_and_transfer(s: &mut String, r: &Required) {
    let ro = &r.rotation;
    let comment = if ro.applied {
        format!(
            "{}; site at {:.1} m/s",
            if ro.correction_m_s <= 0.0 { "saving" } else { "penalty" },
            ro.surface_speed_site_m_s
        )
    } else {
        esc(rotation_note_text(ro.note)).into_owned()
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
    if ro.dogleg_rad > 0.0 {
        // With a parking orbit the restart burn turns the plane; without,
        // the budget's impulsive change at the periapsis.
        let (label, how, before, after) = if r.parking_transfer.is_some() {
            (
                "at the restart",
                "with the restart burn",
                "below the latitude the ascent flies i =",
                "the restart burn turns the plane:\n     sqrt(v1^2 + v2^2 - 2 v1 v2 cos di) less the burn's own dv",
            )
        } else {
            (
                "dogleg",
                "impulsive at P",
                "below the latitude no direct launch reaches the plane: the rotation is for i =",
                "2 V_P sin(di/2) at P is an upper bound: the flight yaws while slower",
            )
        };
        let plane = format!("plane change to {:.2} deg ({label})", target_inclination_deg(ro));
        row(s, &plane, "", &signed(ro.plane_change_m_s), "m/s", how);
        let due = if ro.inclination_rad < std::f64::consts::FRAC_PI_2 { "east" } else { "west" };
        let sep = if r.parking_transfer.is_some() { ", " } else { ",\n     " };
        let _ = writeln!(s, "    ({before} {:.2} deg{sep}due {due}; {after})", ro.inclination_deg);
    }
    if let Some(t) = &r.parking_transfer {
        row(
            s,
            &format!("from the parking orbit to {} apoapsis", km(t.arrival_altitude_m)),
            "(S2-4.18)",
            &signed(t.dv_total_m_s),
            "m/s",
            &format!("{:.1} at the restart + {:.1} at apoapsis, impulsive", t.dv1_m_s, t.dv2_m_s),
        );
        let _ = writeln!(
            s,
            "    (the ascent above is to the parking orbit [mission.parking]; transfer a = {}, {:.1} min)",
            km(t.transfer_semi_major_axis_m),
            t.transfer_time_s / 60.0
        );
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
}

/// The target inclination of a dogleg: the direct plane's less the change
/// (more on the retrograde side).
fn target_inclination_deg(ro: &RotationEstimate) -> f64 {
    let i = ro.inclination_rad;
    if i < std::f64::consts::FRAC_PI_2 { i - ro.dogleg_rad } else { i + ro.dogleg_rad }.to_degrees()
}

/// The finite-thrust corrections (S2-3.12) of the required V_ch, one row per burn.
fn finite_thrust_rows(s: &mut String, r: &Required, burn_label: &dyn Fn(&FiniteThrustBurn) -> String) {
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
    use ascent_core::EstimateError;

    /// The words of every note are the strings the core wrote before its
    /// notes were typed: `ascent budget`'s text and JSON keep them byte for byte.
    #[test]
    fn every_budget_note_keeps_its_old_words() {
        assert_eq!(
            margin_note_text(MarginNote::AvailableMinusRequired),
            "available dv (first phase at the mean of sea-level and vacuum exhaust velocity, later phases in \
             vacuum) minus the required V_ch"
        );
        assert_eq!(
            margin_note_text(MarginNote::CannotLiftOff { w_s: 0.05704 }),
            "the vehicle cannot lift off: W_s = 0.0570 <= 1 (thrust at the pad does not exceed weight)"
        );
        assert_eq!(
            staging_note_text(&StagingNote::NoPayload),
            "no payload: the S2-5.30 optimum is sized for a payload > 0"
        );
        let e = EstimateError::NonFinite { what: "x", value: f64::NAN };
        assert_eq!(
            staging_note_text(&StagingNote::CannotBeSized(e.clone())),
            format!("the optimum cannot be sized: {e}")
        );
        let drag =
            [DragNote::Off, DragNote::NoAtmosphere, DragNote::NoDragArea, DragNote::VerticalClimb].map(drag_note_text);
        assert_eq!(
            drag,
            [
                "drag off in this mission",
                "no atmosphere at the pad",
                "the vehicle has no drag area",
                "vertical climb through the dense layers, lift-off mass"
            ]
        );
        let rotation = [RotationNote::Off, RotationNote::Pole, RotationNote::Saving, RotationNote::Penalty]
            .map(rotation_note_text);
        assert_eq!(
            rotation,
            [
                "rotation off",
                "launch from a pole: the surface does not move",
                "a saving (prograde launch)",
                "a penalty (retrograde launch)"
            ]
        );
    }
}
