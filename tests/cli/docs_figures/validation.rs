//! VALIDATION.md: the figures of its section 6 that the binary prints (the
//! Falcon 9's drop zones; tools/validation.py writes that section). The rest
//! of the document is measured by tools/validation.py from the library's
//! examples and tests, not by the binary.

use super::{assert_quoted, grouped, json, n0};

#[test]
fn validation_drop_zones_quote_the_binary() {
    let v = json(&["simulate", "vehicles/falcon9.toml", "--longitude", "-80.6", "--drop-zones", "--json"]);
    let d = |i: usize, p: &str| n0(&v, &format!("/drops/{i}/{p}"));
    let ns = |x: f64| format!("{:.2} {}", x.abs(), if x < 0.0 { 'S' } else { 'N' });
    let ew = |x: f64| format!("{:.2} {}", x.abs(), if x < 0.0 { 'W' } else { 'E' });
    let quote = format!(
        "its first stage (beta {} kg/m2, the default) lands {:.0} km downrange at {}, {}, {:.1} km off the ground \
         track; the fairing (beta {:.0} kg/m2) {:.0} km downrange, further on and slower ({:.0} m/s).",
        grouped(d(0, "ballistic_coefficient_kg_m2"), 0),
        d(0, "range_m") / 1000.0,
        ns(d(0, "latitude_deg")),
        ew(d(0, "longitude_deg")),
        d(0, "cross_range_m") / 1000.0,
        d(1, "ballistic_coefficient_kg_m2"),
        d(1, "range_m") / 1000.0,
        d(1, "speed_m_s"),
    );
    assert_quoted("VALIDATION.md", std::slice::from_ref(&quote));
    // tools/validation.py writes the section: the same words there.
    let script = super::squash(&super::read("tools/validation.py"));
    assert!(script.contains(&super::squash(&quote)), "tools/validation.py's DROP_ZONES does not say {quote:?}");
}
