//! The campaign picture of the README, drawn from a real (small) campaign:
//! the embedded Z-MAP flown over a grid of gravity-turn kicks through the
//! core, each flight one [`CampaignPoint`]. With `ASCENT_PLOT_DUMP=DIR` the
//! test also writes DIR/campaign-gallery.svg (render it to PNG with
//! `rsvg-convert`); without it, it only checks the page. (The README's
//! campaign picture is a real `ascent sweep --plot`; see its Plots section.)

use super::campaign::{CampaignPlot, CampaignPoint, CampaignSetup};

use ascent_core::Flight;
use ascent_core::{Guidance, KickTrigger, Options};

/// Propellant left in the stages still attached at the end, kg (NaN when
/// the flight did not reach orbit: there is no margin to speak of).
pub fn margin_kg(f: &Flight) -> f64 {
    if f.outcome != ascent_core::Outcome::Orbit {
        return f64::NAN;
    }
    f.stages.iter().filter(|s| s.separation_t_s.is_none()).map(|s| s.propellant_left_kg).sum()
}

/// The point of one flight.
pub fn point<'a>(f: &Flight, params: &'a [f64]) -> CampaignPoint<'a> {
    let o = f.final_orbit;
    CampaignPoint {
        outcome: f.outcome.into(),
        apoapsis_m: o.map_or(f64::NAN, |o| o.apoapsis_altitude_m),
        periapsis_m: o.map_or(f64::NAN, |o| o.periapsis_altitude_m),
        inclination_deg: o.map_or(f64::NAN, |o| o.inclination_deg),
        margin_kg: margin_kg(f),
        params,
    }
}

#[test]
fn a_kick_sweep_of_the_zmap_draws_its_campaign_page() {
    let loaded = ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap();
    let options = Options { sample_interval_s: None, ..Options::default() };
    let setup = CampaignSetup {
        title: "Z-MAP with 2200 kg, gravity turn: kick speed × kick angle (121 flights)".into(),
        parameters: vec!["kick speed (m/s)".into(), "kick angle (deg)".into()],
        target_m: Some((loaded.mission.target.apoapsis_altitude_m, loaded.mission.target.periapsis_altitude_m)),
        footprint_radius_m: None,
        dispersions: Vec::new(),
    };
    let mut plot = CampaignPlot::new(setup);
    let mut outcomes = std::collections::HashSet::new();
    for i in 0..11 {
        for j in 0..11 {
            let (speed, angle) = (20.0 + 10.0 * i as f64, 1.0 + 1.5 * j as f64);
            let mut m = loaded.mission.clone();
            // 2200 kg of payload instead of the file's 1840 kg: the grid then
            // crosses orbit, impact and out-of-propellant (with the file's
            // payload every point reaches orbit since the weak-last-stage
            // circularisation was fixed).
            let mut vehicle = loaded.vehicle.clone();
            vehicle.payload_kg = 2200.0;
            m.guidance = Guidance::GravityTurn(ascent_core::GravityTurn {
                trigger: KickTrigger::Speed(speed),
                kick_angle_rad: angle.to_radians(),
            });
            let f = ascent_core::simulate_with(&vehicle, &m, &options, &mut ascent_core::Discard).unwrap();
            outcomes.insert(format!("{:?}", f.outcome));
            plot.push(&point(&f, &[speed, angle]));
        }
    }
    assert!(outcomes.len() >= 2, "the sweep crosses an outcome boundary: {outcomes:?}");
    let svg = plot.render().unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> =
        doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).map(str::trim).collect();
    for want in [
        "Final orbit of each flight",
        "Propellant margin (propellant_left_kg)",
        "Final inclination",
        "Final apoapsis",
        "Final periapsis",
        "Propellant margin (kg) over the sweep",
        "apoapsis altitude (km)",
        "kick angle (deg)",
        "orbit",
        "target",
    ] {
        assert!(texts.contains(&want), "{want:?} missing");
    }
    assert_eq!(svg, plot.render().unwrap(), "the same campaign draws the same bytes");
    if let Some(dir) = std::env::var_os("ASCENT_PLOT_DUMP") {
        std::fs::write(std::path::Path::new(&dir).join("campaign-gallery.svg"), &svg).unwrap();
    }
}
