//! The closed loop of the vacuum phase (`[mission.upper] mode =
//! "closed-loop"`): its settings, keys, rules and words. The guidance's
//! mathematics is `peg.rs`; the flight flies it in `flight/closed_loop.rs`.

use super::law::Parameter;
use super::law::{check, non_negative, positive, Caption, FileValue, Key, KeyError, KeyKind, Keys, LawError};
use super::upper::UpperLaw;
use serde::Serialize;

/// Settings of the closed-loop upper-stage guidance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClosedLoop {
    /// Altitude at which the closed loop takes over from the open-loop
    /// program, m; `None`: the atmosphere's top (half the target periapsis
    /// altitude on an airless body). It also takes over, whatever the
    /// altitude, when the Keplerian apoapsis reaches the target apoapsis
    /// (where the seed's sequence would cut the engines).
    pub engage_altitude_m: Option<f64>,
    /// Guidance cycle: the solution is updated this often, s (at least this
    /// often with `cycle_fraction`).
    pub cycle_s: f64,
    /// While two cycles' commands agree, the cycle doubles, up to this
    /// fraction of the time to go (0: every cycle is `cycle_s`); in the
    /// last 20 s, up to the freeze 4 s before the cut-off.
    pub cycle_fraction: f64,
    /// Insert into a transfer orbit instead (periapsis where the ascent is
    /// heading: its apoapsis at engage, not below the atmosphere's top or the
    /// vehicle, at most the target periapsis; apoapsis at the target's), coast
    /// to its apoapsis and circularise there with the seed's burn: cheaper
    /// for a high target.
    pub coast: bool,
}

/// The default `cycle_fraction`: cycles lengthen to a tenth of the time to
/// go while their solutions agree. Measured on the library's closed-loop
/// files against a fixed 1 s cycle (BENCHMARKS.md, "The guidance's
/// cadence"): the same misses (≤ 0.23 m) and end masses within 2.8 kg,
/// with 2–8 times fewer right-hand sides.
pub const DEFAULT_CYCLE_FRACTION: f64 = 0.1;

impl Default for ClosedLoop {
    fn default() -> Self {
        ClosedLoop { engage_altitude_m: None, cycle_s: 1.0, cycle_fraction: DEFAULT_CYCLE_FRACTION, coast: false }
    }
}

impl ClosedLoop {
    /// The mode from its keys: `engage_altitude_m` (the atmosphere's top
    /// when not given), `cycle_s` (1 s), `cycle_fraction` (0.1), `coast`
    /// (false).
    pub fn read(keys: &mut dyn Keys) -> Result<ClosedLoop, KeyError> {
        let d = ClosedLoop::default();
        Ok(ClosedLoop {
            engage_altitude_m: keys.number("engage_altitude_m"),
            cycle_s: keys.number("cycle_s").unwrap_or(d.cycle_s),
            cycle_fraction: keys.number("cycle_fraction").unwrap_or(d.cycle_fraction),
            coast: keys.flag("coast").unwrap_or(d.coast),
        })
    }
}

impl UpperLaw for ClosedLoop {
    fn mode(&self) -> &'static str {
        "closed-loop"
    }

    fn keys(&self) -> &'static [Key] {
        const KEYS: [Key; 4] = [
            Key::number("engage_altitude_m"),
            Key::number("cycle_s"),
            Key::number("cycle_fraction"),
            Key { name: "coast", kind: KeyKind::Flag },
        ];
        &KEYS
    }

    fn validate(&self) -> Result<(), LawError> {
        if let Some(h) = self.engage_altitude_m {
            non_negative("upper.engage_altitude_m", h)?;
        }
        positive("upper.cycle_s", self.cycle_s)?;
        check(self.cycle_s <= 100.0, "upper.cycle_s", self.cycle_s, "must be at most 100 s")?;
        check(self.cycle_s >= 0.01, "upper.cycle_s", self.cycle_s, "must be at least 0.01 s")?;
        non_negative("upper.cycle_fraction", self.cycle_fraction)?;
        check(
            self.cycle_fraction <= 1.0,
            "upper.cycle_fraction",
            self.cycle_fraction,
            "must be at most 1 (the time to go)",
        )
    }

    fn parameters(&self) -> Vec<Parameter> {
        let mut p = Vec::new();
        if let Some(h) = self.engage_altitude_m {
            p.push(Parameter { name: "engage_altitude_m".into(), value: h });
        }
        p.push(Parameter { name: "cycle_s".into(), value: self.cycle_s });
        p.push(Parameter { name: "cycle_fraction".into(), value: self.cycle_fraction });
        p
    }

    fn file_keys(&self) -> Option<Vec<(&'static str, FileValue)>> {
        let mut k = Vec::new();
        if let Some(h) = self.engage_altitude_m {
            k.push(("engage_altitude_m", FileValue::Number(h)));
        }
        k.push(("cycle_s", FileValue::Number(self.cycle_s)));
        if self.cycle_fraction != DEFAULT_CYCLE_FRACTION {
            k.push(("cycle_fraction", FileValue::Number(self.cycle_fraction)));
        }
        if self.coast {
            k.push(("coast", FileValue::Flag(true)));
        }
        Some(k)
    }

    fn caption(&self) -> Option<Vec<Caption>> {
        let mut c = vec![Caption::Text("closed-loop guidance from ")];
        c.push(match self.engage_altitude_m {
            Some(h) => Caption::Altitude(h),
            None => Caption::Text("the atmosphere's top"),
        });
        c.extend([
            Caption::Text(" (or where the apoapsis reaches the target), cycle "),
            Caption::Number(self.cycle_s),
            Caption::Text(" s"),
        ]);
        if self.cycle_fraction > 0.0 {
            c.extend([
                Caption::Text(", up to "),
                Caption::Number(self.cycle_fraction),
                Caption::Text(" of the time to go while the solutions agree"),
            ]);
        }
        if self.coast {
            c.push(Caption::Text("; transfer orbit, coast, circularise at apoapsis"));
        }
        Some(c)
    }
}
