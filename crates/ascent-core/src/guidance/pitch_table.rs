//! A pitch table: pitch interpolated linearly in a table of (time s or
//! altitude m, pitch rad), held constant beyond its ends. Each point is a
//! breakpoint the flight steps to.

use super::law::{Caption, Cue, FileValue, Key, KeyError, KeyKind, Keys, Law, LawError, Moment, Parameter};
use super::law::{Tunable, TuneContext, Watch};
use super::{Steer, TableAxis, TurnMode};
use crate::check::fmt_num;
use serde::Serialize;

/// Largest number of points in a pitch table: each point is a breakpoint the
/// flight steps to, so the table sizes the flight's segment limit.
pub const MAX_PITCH_TABLE_POINTS: usize = 10_000;

/// The pitch table. Serialised as `axis`, `points` (pitch in radians) and
/// `points_deg` (in the file's degrees: `[mission.guidance] points`).
#[derive(Debug, Clone, PartialEq)]
pub struct PitchTable {
    /// The table's abscissa.
    pub axis: TableAxis,
    /// (abscissa, pitch rad), abscissae strictly increasing.
    pub points: Vec<(f64, f64)>,
}

impl Serialize for PitchTable {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Wire<'a> {
            axis: TableAxis,
            points: &'a [(f64, f64)],
            points_deg: Vec<(f64, f64)>,
        }
        Wire { axis: self.axis, points: &self.points, points_deg: super::degrees_of(&self.points) }.serialize(s)
    }
}

/// The index of a `points[i].pitch_deg` parameter.
fn knot(name: &str) -> Option<usize> {
    name.strip_prefix("points[")?.strip_suffix("].pitch_deg")?.parse().ok()
}

/// The words of `by`, in the order of [`TableAxis`].
const AXES: [&str; 2] = ["time", "altitude"];

impl PitchTable {
    /// The law from its keys: `by` (`time` when not given) and `points`
    /// (`[x, pitch_deg]` pairs, needed).
    pub fn read(keys: &mut dyn Keys) -> Result<PitchTable, KeyError> {
        let axis = match keys.word("by").as_deref() {
            None | Some("time") => TableAxis::Time,
            Some("altitude") => TableAxis::Altitude,
            Some(_) => return Err(KeyError::UnknownWord("by")),
        };
        let points = keys.pairs("points")?.ok_or(KeyError::Missing("points"))?;
        Ok(PitchTable { axis, points: points.into_iter().map(|(x, p)| (x, p.to_radians())).collect() })
    }
}

impl Law for PitchTable {
    fn program(&self) -> &'static str {
        "pitch-table"
    }

    fn keys(&self) -> &'static [Key] {
        &[
            Key { name: "by", kind: KeyKind::Word(&AXES) },
            Key { name: "points", kind: KeyKind::Pairs("x", "pitch_deg") },
        ]
    }

    fn steer(&self, _turn: TurnMode, _inside: bool, _has_atmosphere: bool) -> Steer<'_> {
        Steer::Table(self.axis, self.points.as_slice())
    }

    fn next_event(&self, now: &Moment) -> Option<(Watch, Cue)> {
        let at = match self.axis {
            TableAxis::Time => now.since_liftoff_s,
            TableAxis::Altitude => now.altitude_m,
        };
        // The next breakpoint: tables are strictly increasing.
        let next = self.points.partition_point(|(x, _)| *x <= at);
        let &(x, _) = self.points.get(next)?;
        let watch = match self.axis {
            TableAxis::Time => Watch::SinceLiftoff(x),
            TableAxis::Altitude => Watch::AltitudeUp(x),
        };
        Some((watch, Cue::TableBreak))
    }

    fn breakpoints(&self) -> usize {
        self.points.len()
    }

    fn validate(&self) -> Result<(), LawError> {
        let points = &self.points;
        if points.is_empty() {
            return Err(LawError::BadTable("must not be empty".into()));
        }
        if points.len() > MAX_PITCH_TABLE_POINTS {
            return Err(LawError::BadTable(format!(
                "{} points: at most {MAX_PITCH_TABLE_POINTS} are accepted (each point is a breakpoint of the flight)",
                points.len()
            )));
        }
        for (i, &(x, p)) in points.iter().enumerate() {
            if !x.is_finite() || !p.is_finite() {
                return Err(LawError::BadPoint {
                    index: i,
                    reason: "must be a pair of finite numbers [x, pitch_deg]".into(),
                });
            }
            if p.abs() > std::f64::consts::FRAC_PI_2 + 1e-12 {
                return Err(LawError::BadPoint {
                    index: i,
                    reason: format!("pitch {}: must be within ±90 degrees", fmt_num(p.to_degrees())),
                });
            }
            if i > 0 && x <= points[i - 1].0 {
                return Err(LawError::BadPoint { index: i, reason: format!("{} does not increase", fmt_num(x)) });
            }
        }
        Ok(())
    }

    fn parameters(&self) -> Vec<Parameter> {
        let pitch = |(i, p): (usize, &(f64, f64))| Parameter {
            name: format!("points[{i}].pitch_deg"),
            value: p.1.to_degrees(),
        };
        self.points.iter().enumerate().map(pitch).collect()
    }

    fn file_keys(&self) -> Vec<(&'static str, FileValue)> {
        let by = match self.axis {
            TableAxis::Time => AXES[0],
            TableAxis::Altitude => AXES[1],
        };
        vec![("by", FileValue::Word(by)), ("points", FileValue::AngleTable(self.points.clone()))]
    }

    fn get(&self, name: &str) -> Option<f64> {
        self.points.get(knot(name)?).map(|p| p.1.to_degrees())
    }

    fn set(&mut self, name: &str, value: f64) -> bool {
        match knot(name).and_then(|i| self.points.get_mut(i)) {
            Some(p) => {
                p.1 = value.to_radians();
                true
            }
            None => false,
        }
    }

    /// Each knot's pitch ∈ [0°, 90°].
    fn tunables(&self, _ctx: &TuneContext) -> Vec<Tunable> {
        (0..self.points.len())
            .map(|i| Tunable { name: format!("points[{i}].pitch_deg"), lower: 0.0, upper: 90.0, log: false })
            .collect()
    }

    fn knots(&self) -> Option<Vec<f64>> {
        Some(self.points.iter().map(|p| p.0).collect())
    }

    fn caption(&self) -> Vec<Caption> {
        vec![Caption::Text("pitch table ("), Caption::Number(self.points.len() as f64), Caption::Text(" points)")]
    }
}
