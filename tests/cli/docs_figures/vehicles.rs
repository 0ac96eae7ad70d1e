//! docs/vehicles.md: the summary table, each vehicle's **Flight** and
//! **Budget** paragraphs (cheap: `simulate`, `budget`), and the payloads by
//! flight (heavy: `payload`, run by .ci/run).

use super::{after, grouped, json, n0, run};
use serde_json::Value;

const DOC: &str = "docs/vehicles.md";

/// The figures of one `simulate --json` flight, formatted as the document writes them.
struct Flight(Value);

impl Flight {
    fn of(file: &str) -> Flight {
        Flight(json(&["simulate", &format!("vehicles/{file}.toml"), "--json"]))
    }
    fn n(&self, p: &str) -> f64 {
        n0(&self.0, p)
    }
    fn km(&self, p: &str, d: usize) -> String {
        grouped(self.n(p) / 1000.0, d)
    }
    /// "A × P km" with `d` decimals.
    fn orbit(&self, d: usize) -> String {
        format!(
            "{} × {} km",
            self.km("/final_orbit/apoapsis_altitude_m", d),
            self.km("/final_orbit/periapsis_altitude_m", d)
        )
    }
    fn incl(&self) -> String {
        format!("{:.2}°", self.n("/final_orbit/inclination_deg"))
    }
    fn left(&self, stage: usize, d: usize) -> String {
        grouped(self.n(&format!("/stages/{stage}/propellant_left_kg")), d)
    }
    fn max_q(&self) -> String {
        format!("Max Q {:.1} kPa at {:.1} s", self.n("/max_q/q_pa") / 1000.0, self.n("/max_q/t_s"))
    }
    /// "Ideal Δv I m/s: gravity G, steering S, drag D m/s" (I with `d` decimals).
    fn losses(&self, d: usize) -> String {
        let g = |p: &str| grouped(self.n(&format!("/delta_v/{p}")), 0);
        format!(
            "Ideal Δv {} m/s: gravity {}, steering {}, drag {} m/s",
            grouped(self.n("/delta_v/ideal_m_s"), d),
            g("gravity_loss_m_s"),
            g("steering_loss_m_s"),
            g("drag_loss_m_s")
        )
    }
    /// "orbit, A × P km, i = I°, cut-off … at H km and V m/s, `tail`".
    fn orbit_at_cutoff(&self, tail: &str) -> String {
        format!(
            "orbit, {}, i = {}, {} at {} km and {} m/s, {tail}",
            self.orbit(2),
            self.incl(),
            self.cutoff(),
            self.km("/cutoff/altitude_m", 1),
            grouped(self.n("/cutoff/speed_m_s"), 0)
        )
    }

    fn cutoff(&self) -> String {
        format!("cut-off at {} s", grouped(self.n("/cutoff/t_s"), 1))
    }
    /// The time of the `nth` event called `name`.
    fn event(&self, name: &str, nth: usize) -> f64 {
        let events = self.0["events"].as_array().expect("events");
        let e = events.iter().filter(|e| e["name"] == name).nth(nth).unwrap_or_else(|| panic!("no event {name}"));
        e["t_s"].as_f64().unwrap()
    }
}

impl Flight {
    /// (time, altitude in km) of the `nth` event called `name`.
    fn at(&self, name: &str, nth: usize) -> (f64, f64) {
        let events = self.0["events"].as_array().expect("events");
        let e = events.iter().filter(|e| e["name"] == name).nth(nth).unwrap_or_else(|| panic!("no event {name}"));
        (e["t_s"].as_f64().unwrap(), e["altitude_m"].as_f64().unwrap() / 1000.0)
    }
    /// "T s at H km" of an event, with `dt` and `dh` decimals.
    fn when(&self, name: &str, nth: usize, dt: usize, dh: usize) -> String {
        let (t, h) = self.at(name, nth);
        format!("{t:.dt$} s at {h:.dh$} km")
    }
}

/// The events tables' "flown at (time, altitude)" column.
#[test]
fn vehicle_event_tables_quote_the_binary() {
    let mut q = Vec::new();
    let f = Flight::of("falcon9");
    q.push(format!(
        "| {}; {} (max Q {:.1} kPa at {:.1} s, inside) |",
        f.when("throttle-step", 0, 1, 2),
        f.when("throttle-step", 1, 1, 2),
        f.n("/max_q/q_pa") / 1000.0,
        f.n("/max_q/t_s")
    ));
    q.push(format!("| {} (the bucket's", f.when("burnout", 0, 1, 1)));
    let ((t0, h0), (t1, h1)) = (f.at("burnout", 0), f.at("ignition", 1));
    q.push(format!("| {t0:.1} → {t1:.1} s, {h0:.1} → {h1:.1} km |"));
    q.push(format!("| {} |", f.when("jettison", 0, 1, 1)));
    let f = Flight::of("saturn-v");
    q.push(format!("| {} |", f.when("engine-cutoff", 0, 1, 1)));
    q.push(format!("| {} |", f.when("burnout", 0, 1, 1)));
    q.push(format!("| {} |", f.when("jettison", 0, 1, 1)));
    let (t, _) = f.at("ignition", 1);
    q.push(format!("| {} ({:.1} s after S-II ignition", f.when("jettison", 1, 1, 1), f.at("jettison", 1).0 - t));
    q.push(format!("| {} |", f.when("engine-cutoff", 1, 1, 1)));
    q.push(format!("| {} |", f.when("burnout", 1, 1, 1)));
    let f = Flight::of("soyuz-2.1b");
    q.push(format!("| {} |", f.when("burnout", 0, 1, 1)));
    q.push(format!("| {} |", f.when("jettison", 0, 1, 1)));
    q.push(format!("| {} |", f.when("burnout", 1, 1, 1)));
    q.push(format!("| {} |", f.when("jettison", 1, 1, 1)));
    let f = Flight::of("atlas-v-401");
    q.push(format!("| {} |", f.when("throttle-step", 0, 2, 1)));
    q.push(format!("| {} (the full-flow", f.when("burnout", 0, 2, 1)));
    let ((t0, h0), (t1, h1)) = (f.at("burnout", 0), f.at("ignition", 1));
    q.push(format!("| {t0:.2} → {t1:.2} s, {h0:.1} → {h1:.1} km |"));
    q.push(format!("| {} |", f.when("jettison", 0, 1, 1)));
    let (t, h) = f.at("apex", 0);
    q.push(format!(
        "today the booster burns out at {:.1} km, the closed loop takes the Centaur up to an apex of {h:.1} km at \
         {t:.0} s and down to its cut-off at {} km at {} s",
        f.at("burnout", 0).1,
        f.km("/cutoff/altitude_m", 1),
        grouped(f.n("/cutoff/t_s"), 1)
    ));
    q.extend(pslv_event_rows());
    super::assert_quoted(DOC, &q);
}

/// The PSLV-XL's events table: the strap-ons' ignitions, burnouts and held
/// separations, the core's curve end, the heat shield, the upper stages.
fn pslv_event_rows() -> Vec<String> {
    let f = Flight::of("pslv-xl");
    let mut q = vec![format!("| lift-off at {:.2} s |", f.event("lift-off", 0))];
    for (name, nth) in [
        ("ignition", 2),
        ("burnout", 0),
        ("separation", 0),
        ("burnout", 1),
        ("separation", 1),
        ("burnout", 2),
        ("jettison", 0),
        ("burnout", 3),
        ("burnout", 4),
    ] {
        q.push(format!("| {} |", f.when(name, nth, 2, 1)));
    }
    q.push(format!("at 110 km {:.0} s before PSLV-C52 dropped its heat shield", 176.6 - f.event("jettison", 0)));
    // Where the spent stages and the heat shield come down.
    let drops = json(&["simulate", "vehicles/pslv-xl.toml", "--drop-zones", "--json"]);
    let at = |i: usize| {
        let d = &drops["drops"][i];
        let (lat, lon) = (n0(d, "/latitude_deg"), n0(d, "/longitude_deg"));
        let ns = if lat < 0.0 { "S" } else { "N" };
        format!("{:.2}° {ns}, {lon:.2}° E", lat.abs())
    };
    q.push(format!("the ground-lit set at {}, the PS1 at {}, the heat shield at {}", at(0), at(2), at(3)));
    let ps2 = n0(&drops["drops"][4], "/latitude_deg");
    q.push(format!("PS2 at {:.2}° {}", ps2.abs(), if ps2 < 0.0 { "S" } else { "N" }));
    q
}

/// `budget` text's figure after `label`, formatted with `d` decimals.
fn b(text: &str, label: &str, d: usize) -> String {
    grouped(after(text, label), d)
}

/// The budget's total vacuum Δv (the phases table's `total` row).
fn vacuum_dv(text: &str) -> String {
    let row = text.lines().find(|l| l.trim_start().starts_with("total ")).expect("a total row");
    grouped(row.split_whitespace().nth(2).unwrap().parse().unwrap(), 1)
}

fn budget(file: &str) -> String {
    run(&["budget", &format!("vehicles/{file}.toml")])
}

#[test]
fn vehicle_flight_paragraphs_quote_the_binary() {
    let mut q = Vec::new();
    let f = Flight::of("falcon9");
    q.push(f.orbit_at_cutoff(&format!("{} kg of usable second-stage propellant left", f.left(1, 0))));
    q.push(f.losses(1));
    q.push(format!("the flight needs {} m/s", grouped(f.n("/delta_v/ideal_m_s"), 0)));
    let f = Flight::of("saturn-v");
    q.push(format!(
        "orbit, {}, i = {}, {} with **{} kg in orbit",
        f.orbit(2),
        f.incl(),
        f.cutoff(),
        grouped(f.n("/end_mass_kg"), 0)
    ));
    q.push(format!("{}. {}", f.max_q(), f.losses(0)));
    q.push(format!(
        "top ({:.1} s, {:.2} km)",
        f.n("/guidance/engaged_at_s"),
        f.n("/guidance/engaged_altitude_m") / 1000.0
    ));
    let f = Flight::of("soyuz-2.1b");
    q.push(format!("orbit, {}, i = {}, {} (payload", f.orbit(2), f.incl(), f.cutoff()));
    q.push(format!("{} km, {} kg of usable Block I propellant left", f.km("/cutoff/altitude_m", 1), f.left(2, 0)));
    q.push(format!("{} (72 s", f.max_q()));
    q.push(f.losses(1));
    let f = Flight::of("atlas-v-401");
    q.push(format!("orbit, {}, i = {}, {} kg of Centaur propellant left", f.orbit(2), f.incl(), f.left(1, 1)));
    q.push(format!("{}.", f.cutoff()));
    q.push(format!("{} (no bucket", f.max_q()));
    q.push(f.losses(0));
    let f = Flight::of("falcon9-gto");
    let (seco, restart, end) = (f.event("cut-off", 0), f.event("restart", 0), f.event("cut-off", 1));
    q.push(format!(
        "orbit, {}, i {}, ω {:.2}°, {} kg of usable propellant left; SECO-1 at {} s, the restart at {} s (a {:.1} min coast",
        f.orbit(2),
        f.incl(),
        f.n("/final_orbit/argument_of_periapsis_deg"),
        f.left(1, 1),
        grouped(seco, 1),
        grouped(restart, 1),
        (restart - seco) / 60.0
    ));
    q.push(format!("{} (a {:.1} s burn", f.cutoff(), end - restart));
    let f = Flight::of("delta-ii-7920");
    q.push(format!("orbit, {}, i = {}, with the published payload and {} kg", f.orbit(1), f.incl(), f.left(3, 1)));
    q.push(format!("{}: no throttle", f.max_q()));
    q.push(f.losses(0));
    let f = Flight::of("delta-iv-heavy");
    q.push(format!("{} kg of DCSS propellant left. {}.", f.left(2, 1), f.max_q()));
    // The file's cutoff_s counts from lift-off (README, "upper").
    let f = Flight::of("ariane5-eca");
    let (t, h) = f.at("cut-off", 0);
    let events = f.0["events"].as_array().unwrap();
    let speed = events.iter().find(|e| e["name"] == "cut-off").unwrap()["speed_m_s"].as_f64().unwrap();
    q.push(format!(
        "its timed cut-off at {} s, at {h:.1} km and {} m/s",
        grouped(t - f.event("lift-off", 0), 1),
        grouped(speed, 1)
    ));
    let f = Flight::of("pslv-xl");
    q.push(f.orbit_at_cutoff(&format!("{} kg of the PS4's 2,500 kg left", f.left(5, 1))));
    q.push(format!("{}: the solids fly at full thrust", f.max_q()));
    let plane = grouped(f.n("/delta_v/plane_change_loss_m_s"), 0);
    q.push(format!("{}; {plane} m/s of the steering is the plane change", f.losses(0)));
    q.push(format!("which the flight pays {plane} m/s for"));
    q.push(format!("the closed loop engaged at {:.1} s", f.n("/guidance/engaged_at_s")));
    let j2 = run(&["simulate", "vehicles/pslv-xl.toml", "--gravity", "j2"]);
    q.push(format!("gives {:.2} deg as the sun-synchronous", after(&j2, "sun-synchronous inclination")));
    super::assert_quoted(DOC, &q);
}

#[test]
fn vehicle_budget_paragraphs_quote_the_binary() {
    let mut q = Vec::new();
    let t = budget("falcon9");
    q.push(format!(
        "{} m/s of effective Δv; margin {} m/s; **largest payload {} kg",
        b(&t, "effective dv, the figure the margin uses", 1),
        b(&t, "margin = available - required", 1),
        b(&t, "largest payload for a zero margin", 0)
    ));
    q.push(format!(
        "W_s = {} all the way, which at this low W_s gives a ballistic efficiency of {} (S2-4.15) and {} m/s to circular speed",
        b(&t, "(S2-4.11)", 3),
        b(&t, "(S2-4.15)", 4),
        b(&t, "(S2-4.9)", 0)
    ));
    let t = budget("saturn-v");
    q.push(format!(
        "{} m/s of vacuum Δv ({} effective); V_ch = {} m/s; margin {} m/s; largest payload {} kg",
        vacuum_dv(&t),
        b(&t, "effective dv, the figure the margin uses", 1),
        b(&t, "required V_ch", 1),
        b(&t, "margin = available - required", 1),
        b(&t, "largest payload for a zero margin", 0)
    ));
    let t = budget("soyuz-2.1b");
    q.push(format!(
        "{} m/s of effective Δv; V_ch = {} m/s to circular speed; margin {} m/s; **largest payload {} kg",
        b(&t, "effective dv, the figure the margin uses", 1),
        b(&t, "(S2-4.9)", 1),
        b(&t, "margin = available - required", 1),
        b(&t, "largest payload for a zero margin", 0)
    ));
    q.push(format!("W_s = {}, the Block I", b(&t, "(S2-4.11)", 3)));
    let t = budget("atlas-v-401");
    q.push(format!(
        "{} m/s of vacuum Δv ({} effective;",
        vacuum_dv(&t),
        b(&t, "effective dv, the figure the margin uses", 1)
    ));
    q.push(format!(
        "V_ch = {} m/s; margin {} m/s; largest payload {} kg",
        b(&t, "required V_ch", 1),
        b(&t, "margin = available - required", 1),
        b(&t, "largest payload for a zero margin", 1)
    ));
    q.push(format!("W_s = {} is the lowest", b(&t, "(S2-4.11)", 3)));
    let t = budget("falcon9-gto");
    q.push(format!("a largest payload of {} kg against", b(&t, "largest payload for a zero margin", 0)));
    let t = budget("delta-ii-7920");
    q.push(format!(
        "{} m/s of vacuum Δv, a largest payload of {} kg",
        vacuum_dv(&t),
        b(&t, "largest payload for a zero margin", 0)
    ));
    let t = budget("delta-iv-heavy");
    q.push(format!("(margin {} m/s with the published payload)", b(&t, "margin = available - required", 0)));
    let t = budget("pslv-xl");
    q.push(format!(
        "{} m/s of vacuum Δv ({} effective); V_ch = {} m/s; margin +{} m/s; largest payload {} kg. W_s = {}",
        vacuum_dv(&t),
        b(&t, "effective dv, the figure the margin uses", 1),
        b(&t, "required V_ch", 1),
        b(&t, "margin = available - required", 1),
        b(&t, "largest payload for a zero margin", 1),
        b(&t, "(S2-4.11)", 3)
    ));
    q.push(format!("| {} kg |\n| Electron", b(&t, "largest payload for a zero margin", 0)));
    super::assert_quoted(DOC, &q);
}

/// The summary table: the orbit and the mass in orbit (Saturn V), the orbit
/// and the propellant left (Atlas V, Delta II, Delta IV Heavy, Ariane 5,
/// Falcon 9, Soyuz).
#[test]
fn vehicle_summary_table_quotes_the_binary() {
    let mut quotes = Vec::new();
    let s = Flight::of("saturn-v");
    let (o, m) = (s.orbit(1), grouped(s.n("/end_mass_kg"), 0));
    quotes.push(format!("| reaches {o}; {m} kg in orbit |"));
    quotes.push(format!("{m} kg in a {o} orbit"));
    let s = Flight::of("atlas-v-401");
    let (o, left) = (s.orbit(1), s.left(1, 1));
    quotes.push(format!("| reaches {o} with it, {left} kg of propellant left |"));
    quotes.push(format!("| orbit {o}, {left} kg left |"));
    let s = Flight::of("delta-ii-7920");
    let (o, left) = (s.orbit(1), s.left(3, 1));
    quotes.push(format!("| reaches {o}, i 28.70°, with it, {left} kg of propellant left;"));
    quotes.push(format!("| orbit {o}, i 28.70°, {left} kg left;"));
    let s = Flight::of("delta-iv-heavy");
    let (o, left) = (s.orbit(1), s.left(2, 1));
    quotes.push(format!("| reaches {o}, i 28.53°, with it, {left} kg left;"));
    quotes.push(format!("orbit {o}, i 28.53°, with the published 28,790 kg"));
    quotes.push(format!("and {left} kg of DCSS propellant left"));
    let s = Flight::of("ariane5-eca");
    let (o, left) = (s.orbit(1), s.left(2, 1));
    quotes.push(format!("| orbit {o}, i 6.00°, {left} kg left (the optimiser's table"));
    quotes.push(format!("| reaches {o}, i 6.00°, with it, {left} kg left (the optimiser's table);"));
    quotes.push(format!("| reaches {} with 22.8 t;", Flight::of("falcon9").orbit(1)));
    quotes.push(format!("| reaches a {}, 51.6° orbit with it;", Flight::of("soyuz-2.1b").orbit(1)));
    let s = Flight::of("falcon9");
    quotes.push(format!("| orbit {} with 22.8 t ({} kg usable propellant left)", s.orbit(1), s.left(1, 0)));
    let s = Flight::of("soyuz-2.1b");
    quotes.push(format!("| orbit {}, i 51.6°, {} kg usable left;", s.orbit(1), s.left(2, 0)));
    let s = Flight::of("pslv-xl");
    let (o, i, left) = (s.orbit(2), s.incl(), s.left(5, 1));
    quotes.push(format!("| reaches {o}, i {i}, with it, {left} kg left;"));
    quotes.push(format!("| orbit {o}, i {i}, {left} kg left (the dogleg flown);"));
    super::assert_quoted(DOC, &quotes);
}

/// The README's table of library vehicles: the flight's orbit and
/// propellant left, the budget's largest payload.
#[test]
fn readme_vehicle_table_quotes_the_binary() {
    let lp = |file: &str| b(&budget(file), "largest payload for a zero margin", 1);
    let mut q = Vec::new();
    let f = Flight::of("falcon9");
    q.push(format!("| orbit, {}, i {}, {} kg left (1 % residuals", f.orbit(2), f.incl(), f.left(1, 1)));
    q.push(format!("docs/vehicles.md) | {} kg |", lp("falcon9")));
    let f = Flight::of("saturn-v");
    q.push(format!(
        "| orbit, {}, i {:.1}°, {} kg in orbit (+4.9 %) with {:.1} t still in the S-IVB",
        f.orbit(1),
        f.n("/final_orbit/inclination_deg"),
        grouped(f.n("/end_mass_kg"), 0),
        f.n("/stages/2/propellant_left_kg") / 1000.0
    ));
    q.push(format!("| {} kg above the S-IVB |", lp("saturn-v")));
    for (file, stage, d) in [
        ("soyuz-2.1b", 2, 2),
        ("atlas-v-401", 1, 1),
        ("delta-ii-7920", 3, 1),
        ("delta-iv-heavy", 2, 1),
        ("pslv-xl", 5, 2),
    ] {
        let f = Flight::of(file);
        q.push(format!("| orbit, {}, i {}, {} kg left | {} kg |", f.orbit(d), f.incl(), f.left(stage, 1), lp(file)));
    }
    // The Ariane 5's budget has no largest payload: its margin is negative
    // even without one (the VEB and the ESC-A's unburnt 632 kg on its dry mass).
    let none = "largest payload for a zero margin: none";
    assert!(budget("ariane5-eca").contains(none), "the Ariane 5's budget no longer says {none:?}");
    let f = Flight::of("ariane5-eca");
    q.push(format!("| orbit, {}, i {}, {} kg left | none |", f.orbit(1), f.incl(), f.left(2, 1)));
    let f = Flight::of("falcon9-gto");
    let coast = (f.event("restart", 0) - f.event("cut-off", 0)) / 60.0;
    q.push(format!("a {coast:.1} min coast, the restart |"));
    q.push(format!(
        "| orbit, {}, i {}, ω {:.2}°, {} kg left | {} kg |",
        f.orbit(1),
        f.incl(),
        f.n("/final_orbit/argument_of_periapsis_deg"),
        f.left(1, 1),
        lp("falcon9-gto")
    ));
    super::assert_quoted("README.md", &q);
}

/// `ascent payload vehicles/FILE.toml ARGS --json`: (payload, optimisations, flights).
fn payload(file: &str, args: &[&str]) -> (f64, f64, f64) {
    let path = format!("vehicles/{file}.toml");
    let mut a = vec!["payload", path.as_str(), "--json"];
    a.extend_from_slice(args);
    let v = json(&a);
    (n0(&v, "/payload_kg"), n0(&v, "/tunes"), n0(&v, "/flights_flown"))
}

/// "+7.7" or "−3.2": `p` against `published`, in per cent, one decimal.
fn pct(p: f64, published: f64) -> String {
    let x = (p / published - 1.0) * 100.0;
    if x < 0.0 {
        format!("−{:.1}", -x)
    } else {
        format!("+{x:.1}")
    }
}

/// The payloads by flight: the README's table of the library and
/// docs/vehicles.md's sections and tables (a `payload` run each: heavy).
#[test]
#[ignore = "heavy: run by .ci/run"]
fn vehicle_payloads_quote_the_binary() {
    let kg = |x: f64| grouped(x, 1);
    let tune = ["--ascent", "tune"];
    let (mut readme, mut doc) = (Vec::new(), Vec::new());
    for (file, published) in [("falcon9", 22800.0), ("soyuz-2.1b", 8180.0), ("atlas-v-401", 9797.0)] {
        let (p, t, fl) = payload(file, &[]);
        let (pt, ..) = payload(file, &tune);
        readme.push(format!("| {} kg ({} %", kg(p), pct(p, published)));
        readme.push(format!("| {} kg | {t} / {} /", kg(pt), grouped(fl, 0)));
        match file {
            "falcon9" => {
                doc.push(format!("{} kg now ({} %;", kg(p), pct(p, 22800.0)));
                doc.push(format!("`ascent payload` {} kg ({} %;", grouped(p, 0), pct(p, 22800.0)));
                doc.push(format!("`ascent payload` {} kg ({} %) |", grouped(p, 0), pct(p, 22800.0)));
                doc.push(format!("({} kg against 22,800 kg", kg(pt)));
                doc.push(format!("already {} % over its published figure", pct(pt, 22800.0)));
                doc.push(format!("the LEO file's {} %", pct(pt, 22800.0)));
                doc.push(format!("(2,068 kg, at the table's 24,867.9 kg; {} % today)", pct(p, 22800.0)));
            }
            "soyuz-2.1b" => {
                doc.push(format!("{} kg now ({} %;", kg(p), pct(p, 8180.0)));
                doc.push(format!("`ascent payload` {} kg ({} %", grouped(p, 0), pct(p, 8180.0)));
                doc.push(format!("\"8.25 tonnes\" maximum, {} %.", pct(p, 8250.0)));
                doc.push(format!("(494 kg, at the table's 8,674.0 kg; {} % today)", pct(p, 8180.0)));
            }
            _ => doc.push(format!("{} kg now; the optimal ascent's {} kg", kg(pt), kg(p))),
        }
    }
    super::assert_quoted("README.md", &readme);
    super::assert_quoted(DOC, &doc);
}

/// The same for the Saturn V, the Falcon 9 to GTO and the Delta IV Heavy
/// (a test of its own, so that the two halves run side by side).
#[test]
#[ignore = "heavy: run by .ci/run"]
fn more_vehicle_payloads_quote_the_binary() {
    let kg = |x: f64| grouped(x, 1);
    let tune = ["--ascent", "tune"];
    let (mut readme, mut doc) = (Vec::new(), Vec::new());
    let (p, t, fl) = payload("saturn-v", &[]);
    let (pt, ..) = payload("saturn-v", &tune);
    readme.push(format!(
        "| {} kg above the S-IVB; in orbit with its 15,200 kg dry: {} kg ({} %) | {} kg | {t} / {} /",
        kg(p),
        kg(p + 15200.0),
        pct(p + 15200.0, 141136.0),
        kg(pt),
        grouped(fl, 0)
    ));
    let (pt, ..) = payload("falcon9-gto", &tune);
    let (p, t, fl) = payload("falcon9-gto", &[]);
    readme.push(format!("| {} kg ({} %: the ascent to the parking orbit optimised", kg(p), pct(p, 8300.0)));
    readme.push(format!("| {} kg ({} %: the plane turned to 27°", kg(pt), pct(pt, 8300.0)));
    readme.push(format!("| {t} / {} / ", grouped(fl, 0)));
    doc.push(format!("{} kg, {} % over the published 8,300 kg", kg(pt), pct(pt, 8300.0)));
    doc.push(format!("`ascent payload --ascent tune` {} kg ({} %", kg(pt), pct(pt, 8300.0)));
    doc.push(format!("(`ascent payload vehicles/falcon9-gto.toml`)\n{} kg, {} %", kg(p), pct(p, 8300.0)));
    let (p, t, fl) = payload("delta-iv-heavy", &[]);
    readme.push(format!("| {} kg ({} %: reserves", kg(p), pct(p, 28790.0)));
    readme.push(format!("| not measured | {t} / {} /", grouped(fl, 0)));
    doc.push(format!("`ascent payload` {} kg ({} %, below)", kg(p), pct(p, 28790.0)));
    doc.push(format!("(`ascent payload`): {} kg, **{} %** on the published", kg(p), pct(p, 28790.0)));
    super::assert_quoted("README.md", &readme);
    super::assert_quoted(DOC, &doc);
}

/// The two slowest payloads (Delta II, Ariane 5: about a minute of CPU together).
#[test]
#[ignore = "heavy: run by .ci/run"]
fn slow_vehicle_payloads_quote_the_binary() {
    let kg = |x: f64| grouped(x, 1);
    let mut doc = Vec::new();
    let (p, ..) = payload("delta-ii-7920", &[]);
    doc.push(format!("{} kg with the optimal ascent, **{} %** on the published 5,089 kg", kg(p), pct(p, 5089.0)));
    doc.push(format!("`ascent payload` {} kg ({} %)", grouped(p, 0), pct(p, 5089.0)));
    let v = json(&["payload", "vehicles/ariane5-eca.toml", "--json"]);
    let p = n0(&v, "/payload_kg");
    doc.push(format!(
        "`ascent payload` on this file answers {} kg, with {} kg of propellant left, **{} %** on the 9,402 kg of V176",
        kg(p),
        kg(n0(&v, "/margin/propellant_left_kg")),
        pct(p, 9402.0)
    ));
    doc.push(format!("`ascent payload` {} kg ({} %, below)", kg(p), pct(p, 9402.0)));
    doc.push(format!("by flight {} kg ({} %, its section)", kg(p), pct(p, 9402.0)));
    // The search leaves no more propellant than its resolution would carry
    // (it once answered 3,290.7 kg with 7,403.4 kg left: its optimum dipped
    // under the floor after the atmosphere's exit, so every heavier probe
    // was judged not reached).
    let (left_kg, resolution_kg) = (n0(&v, "/margin/payload_equivalent_kg"), n0(&v, "/resolution_kg"));
    assert!(
        left_kg <= resolution_kg,
        "the answer leaves {left_kg} kg of payload's worth, resolution {resolution_kg} kg"
    );
    super::assert_quoted(DOC, &doc);
}

/// The PSLV-XL's payloads: with its dogleg (`--ascent tune`), without it
/// (the same search on the file less its yaw table), and the optimal
/// ascent's, which drops it (`payload`, and `optimize` at fixed payloads).
/// About 90 s of CPU (the debug build with its optimised physics crate).
#[test]
#[ignore = "heavy: run by .ci/run"]
fn pslv_payloads_quote_the_binary() {
    let kg = |x: f64| grouped(x, 1);
    let (mut readme, mut doc) = (Vec::new(), Vec::new());
    let (pt, t, fl) = payload("pslv-xl", &["--ascent", "tune"]);
    doc.push(format!(
        "**{} kg, {} %** on the published 1,750 kg ({t} tunes, {} flights",
        kg(pt),
        pct(pt, 1750.0),
        grouped(fl, 0)
    ));
    doc.push(format!("`ascent payload --ascent tune` {} kg ({} %, the dogleg flown;", kg(pt), pct(pt, 1750.0)));
    doc.push(format!("`ascent payload --ascent tune` {} kg ({} %); without", kg(pt), pct(pt, 1750.0)));
    readme.push(format!("| {} kg ({} %: the dogleg flown) |", kg(pt), pct(pt, 1750.0)));
    let dir = tempfile::tempdir().unwrap();
    let text = super::read("vehicles/pslv-xl.toml");
    let direct: String = text.lines().filter(|l| !l.starts_with("yaw = ")).map(|l| format!("{l}\n")).collect();
    assert!(direct.len() < text.len(), "the file has a yaw table");
    let path = dir.path().join("pslv-direct.toml");
    std::fs::write(&path, direct).unwrap();
    let v = json(&["payload", path.to_str().unwrap(), "--ascent", "tune", "--json"]);
    let pd = n0(&v, "/payload_kg");
    doc.push(format!("the same search carries {} kg: the dogleg costs {} kg", kg(pd), grouped(pd - pt, 0)));
    let v = json(&["payload", "vehicles/pslv-xl.toml", "--json"]);
    let (p, left) = (n0(&v, "/payload_kg"), n0(&v, "/margin/propellant_left_kg"));
    doc.push(format!("answers {} kg with {} kg of propellant left", kg(p), kg(left)));
    let (t, fl) = (n0(&v, "/tunes"), grouped(n0(&v, "/flights_flown"), 0));
    doc.push(format!("({t} optimisations, {fl} flights,"));
    doc.push(format!("{} % on the published figure with the dogleg's", pct(p, 1750.0)));
    doc.push(format!("without the dogleg {} kg by the optimal ascent", kg(p)));
    readme.push(format!(
        "| {} kg, {} kg left ({} %: the optimal ascent drops the dogleg",
        kg(p),
        kg(left),
        pct(p, 1750.0)
    ));
    readme.push(format!("| {t} / {fl} / "));
    // Nothing left unexplained (the search once answered 1,846.9 kg with
    // 470.4 kg left, its heavier probes' optimisations short of their optima).
    let (spare, resolution) = (n0(&v, "/margin/payload_equivalent_kg"), n0(&v, "/resolution_kg"));
    assert!(spare <= resolution, "{spare} kg of payload's worth left, resolution {resolution} kg");
    super::assert_quoted("README.md", &readme);
    super::assert_quoted(DOC, &doc);
}

/// Full-flow burn time of `stage` by the budget's walk: the sum of its
/// phases' burns (a phase is split where something is jettisoned).
fn full_flow(text: &str, stage: &str) -> f64 {
    text.lines()
        .skip_while(|l| !l.trim_start().starts_with("phase "))
        .take_while(|l| !l.trim_start().starts_with("total "))
        .filter_map(|l| {
            let rest = l.trim_start().strip_prefix(stage)?;
            let cells: Vec<&str> = rest.split_whitespace().collect();
            (cells.len() == 9).then(|| cells[1].parse::<f64>().unwrap())
        })
        .sum()
}

/// The mass models' full-flow burn times (the budget's walk).
#[test]
fn vehicle_model_burn_times_quote_the_binary() {
    // "| T s full flow (T / published) |"
    let ratio = |t: &str, stage: &str, published: f64, words: &str| {
        let x = full_flow(t, stage);
        format!("| {x:.1} s{words} ({:.3}) |", x / published)
    };
    let mut q = Vec::new();
    let t = budget("falcon9");
    q.push(ratio(&t, "first stage", 162.0, " full flow"));
    q.push(format!("full flow {:.1} s; 162 s published", full_flow(&t, "first stage")));
    q.push(ratio(&t, "second stage", 397.0, " full flow"));
    let t = budget("saturn-v");
    q.push(ratio(&t, "S-IC", 168.0, " full flow"));
    q.push(ratio(&t, "S-IVB", 165.0 + 335.0, ""));
    let t = budget("soyuz-2.1b");
    q.push(ratio(&t, "boosters + core", 117.7, " full flow"));
    let t = budget("atlas-v-401");
    q.push(ratio(&t, "booster", 253.0, " full flow"));
    q.push(format!("(the full-flow {:.2} s + 11.3 × 0.53 s)", full_flow(&t, "booster")));
    super::assert_quoted(DOC, &q);
}
