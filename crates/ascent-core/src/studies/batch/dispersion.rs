//! Monte Carlo dispersions: the TOML file that declares them, and the
//! counter-based random stream that draws them, so that flight i's inputs
//! depend only on (seed, i) — never on the thread that flies it or on the
//! flights before it (docs/equations.md, "Counter-based random stream").
//!
//! ```toml
//! [[dispersion]]
//! field = "stage[0].engines[0].mass_flow_kg_s"
//! kind = "normal"             # normal | uniform | truncated-normal
//! sigma = 0.01                # normal and truncated-normal
//! relative = true             # deviations are fractions of the nominal value
//!
//! [[dispersion]]
//! field = "mission.guidance.tau_s"
//! kind = "uniform"
//! min = -5.0                  # uniform and truncated-normal: bounds of the deviation
//! max = 5.0
//! ```
//!
//! Every number is a deviation d from the nominal value x₀ of the field (the
//! vehicle file's, with the command's flags): the flight flies x₀·(1 + d)
//! with `relative = true`, x₀ + d otherwise (in the key's unit). `mean`
//! (default 0) shifts a normal or truncated normal.
//!
//! Which fields may be dispersed, and how a value is set, is the
//! vehicle-file schema's (`file::schema`), through [`FieldPath`]: every
//! numeric key it declares as a field path.

use super::paths::FieldPath;
use crate::check::fmt_num;
use crate::file::{line_col, LoadError};
use crate::mission::Mission;
use crate::vehicle::Vehicle;
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// The most dispersions a file may declare.
pub const MAX_DISPERSIONS: usize = 1000;

/// The most draws a truncated normal makes before giving up on a flight
/// (the bounds rule makes the chance of needing more below 1e-170).
pub const MAX_TRUNCATED_TRIES: u32 = 10_000;

/// The distribution of a deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with this mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (≥ 0).
        sigma: f64,
    },
    /// Uniform on [min, max).
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound (> min).
        max: f64,
    },
    /// Normal restricted to [min, max] (by rejection: the density inside the
    /// bounds is the normal's, renormalised).
    TruncatedNormal {
        /// Mean of the untruncated normal.
        mean: f64,
        /// Its standard deviation (> 0).
        sigma: f64,
        /// Lower bound (≤ mean).
        min: f64,
        /// Upper bound (≥ mean, max − min ≥ sigma/10).
        max: f64,
    },
}

/// One declared dispersion.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    /// The field it disperses.
    pub field: FieldPath,
    /// The deviation's distribution.
    pub distribution: Distribution,
    /// Deviations are fractions of the nominal value.
    pub relative: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    dispersion: Option<Vec<Spanned<RawDispersion>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDispersion {
    field: Spanned<String>,
    kind: Spanned<String>,
    sigma: Option<Spanned<f64>>,
    mean: Option<Spanned<f64>>,
    min: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    #[serde(default)]
    relative: bool,
}

fn error(
    text: &str,
    span: Option<Range<usize>>,
    field: Option<String>,
    value: Option<String>,
    message: String,
) -> LoadError {
    let (line, column) = match span {
        Some(s) => {
            let (l, c) = line_col(text, s.start);
            (Some(l), Some(c))
        }
        None => (None, None),
    };
    LoadError { line, column, field, value, message }
}

/// Parse a dispersions file and resolve its fields against `vehicle` and
/// `mission`. Errors carry the line, column, key path
/// (`dispersion[2].sigma`) and value.
///
/// ```
/// let z = ascent_core::load_str(ascent_core::ZMAP_TOML)?;
/// let text = "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsigma = 20.0\n";
/// let d = ascent_core::batch::load_dispersions(text, &z.vehicle, &z.mission)?;
/// assert_eq!(d.len(), 1);
/// # Ok::<(), ascent_core::LoadError>(())
/// ```
pub fn load_dispersions(text: &str, vehicle: &Vehicle, mission: &Mission) -> Result<Vec<Dispersion>, LoadError> {
    let raw: RawFile = toml::from_str(text).map_err(|e| {
        error(text, e.span(), None, None, e.message().trim().replace("expected f64", "expected a number"))
    })?;
    let list = raw.dispersion.unwrap_or_default();
    if list.is_empty() {
        return Err(error(text, None, Some("dispersion".into()), None, "no [[dispersion]] declared".into()));
    }
    if list.len() > MAX_DISPERSIONS {
        return Err(error(
            text,
            None,
            Some("dispersion".into()),
            Some(list.len().to_string()),
            format!("{} dispersions: at most {MAX_DISPERSIONS} are accepted", list.len()),
        ));
    }
    let mut out: Vec<Dispersion> = Vec::with_capacity(list.len());
    for (i, d) in list.iter().enumerate() {
        let d = d.get_ref();
        let here = |key: &str| format!("dispersion[{i}].{key}");
        let num = |key: &str, v: &Spanned<f64>, reason: &str| {
            error(
                text,
                Some(v.span()),
                Some(here(key)),
                Some(fmt_num(*v.get_ref())),
                format!("dispersion[{i}]: {key} = {}: {reason}", fmt_num(*v.get_ref())),
            )
        };
        let path = d.field.get_ref();
        let field = FieldPath::resolve(path, vehicle, mission).map_err(|e| {
            error(
                text,
                Some(d.field.span()),
                Some(here("field")),
                Some(path.clone()),
                format!("dispersion[{i}]: field = \"{}\": {}; fields: {}", e.path, e.reason, e.known),
            )
        })?;
        if out.iter().any(|o| o.field.as_str() == path) {
            return Err(error(
                text,
                Some(d.field.span()),
                Some(here("field")),
                Some(path.clone()),
                format!("dispersion[{i}]: field = \"{path}\": dispersed twice"),
            ));
        }
        for v in [&d.sigma, &d.mean, &d.min, &d.max].into_iter().flatten() {
            if !v.get_ref().is_finite() {
                let key = ["sigma", "mean", "min", "max"]
                    .into_iter()
                    .zip([&d.sigma, &d.mean, &d.min, &d.max])
                    .find(|(_, o)| o.as_ref().is_some_and(|o| o.span() == v.span()))
                    .map_or("value", |(k, _)| k);
                return Err(num(key, v, "must be a finite number"));
            }
        }
        let distribution = distribution(text, i, d)?;
        out.push(Dispersion { field, distribution, relative: d.relative });
    }
    Ok(out)
}

/// The distribution of dispersion `i`: its kind and the keys that kind takes.
fn distribution(text: &str, i: usize, d: &RawDispersion) -> Result<Distribution, LoadError> {
    let here = |key: &str| format!("dispersion[{i}].{key}");
    let num = |key: &str, v: &Spanned<f64>, reason: &str| {
        error(
            text,
            Some(v.span()),
            Some(here(key)),
            Some(fmt_num(*v.get_ref())),
            format!("dispersion[{i}]: {key} = {}: {reason}", fmt_num(*v.get_ref())),
        )
    };
    let missing = |key: &str| {
        error(
            text,
            Some(d.kind.span()),
            Some(here(key)),
            None,
            format!("dispersion[{i}]: kind = \"{}\" needs {key}", d.kind.get_ref()),
        )
    };
    let mean = d.mean.as_ref().map_or(0.0, |m| *m.get_ref());
    let unused = |key: &str, v: &Option<Spanned<f64>>| match v {
        Some(v) => Err(num(key, v, &format!("does not apply to kind = \"{}\"", d.kind.get_ref()))),
        None => Ok(()),
    };
    let distribution = match d.kind.get_ref().as_str() {
        "normal" => {
            unused("min", &d.min)?;
            unused("max", &d.max)?;
            let s = d.sigma.as_ref().ok_or_else(|| missing("sigma"))?;
            if *s.get_ref() < 0.0 {
                return Err(num("sigma", s, "must be zero or positive"));
            }
            Distribution::Normal { mean, sigma: *s.get_ref() }
        }
        "uniform" => {
            unused("sigma", &d.sigma)?;
            unused("mean", &d.mean)?;
            let lo = d.min.as_ref().ok_or_else(|| missing("min"))?;
            let hi = d.max.as_ref().ok_or_else(|| missing("max"))?;
            if hi.get_ref() <= lo.get_ref() {
                return Err(num("max", hi, &format!("must exceed min = {}", fmt_num(*lo.get_ref()))));
            }
            Distribution::Uniform { min: *lo.get_ref(), max: *hi.get_ref() }
        }
        "truncated-normal" => {
            let s = d.sigma.as_ref().ok_or_else(|| missing("sigma"))?;
            let lo = d.min.as_ref().ok_or_else(|| missing("min"))?;
            let hi = d.max.as_ref().ok_or_else(|| missing("max"))?;
            let sigma = *s.get_ref();
            if sigma <= 0.0 {
                return Err(num("sigma", s, "must be positive"));
            }
            if *lo.get_ref() > mean {
                return Err(num("min", lo, &format!("must be at most the mean {}", fmt_num(mean))));
            }
            if *hi.get_ref() < mean {
                return Err(num("max", hi, &format!("must be at least the mean {}", fmt_num(mean))));
            }
            if hi.get_ref() - lo.get_ref() < sigma / 10.0 {
                return Err(num("max", hi, "max − min must be at least sigma/10 (else almost every draw is rejected)"));
            }
            Distribution::TruncatedNormal { mean, sigma, min: *lo.get_ref(), max: *hi.get_ref() }
        }
        other => {
            return Err(error(
                text,
                Some(d.kind.span()),
                Some(here("kind")),
                Some(other.to_string()),
                format!("dispersion[{i}]: kind = \"{other}\": must be normal, uniform or truncated-normal"),
            ))
        }
    };
    Ok(distribution)
}

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The counter-based stream: the `k`-th uniform number in (0, 1) of draw
/// `j` of flight `index` under `seed`, a keyed hash of the four counters.
/// No state: any flight's numbers can be made alone, in any order.
pub fn uniform(seed: u64, index: u64, j: u64, k: u64) -> f64 {
    const W: u64 = 0x9e37_79b9_7f4a_7c15;
    let h = mix(mix(mix(mix(seed ^ W).wrapping_add(index)).wrapping_add(j.wrapping_mul(W))) ^ k);
    // The top 53 bits, centred in their interval: never 0, never 1.
    ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// A standard normal number from the uniforms (k, k + 1) of draw `j` (Box–Muller).
fn standard_normal(seed: u64, index: u64, j: u64, k: u64) -> f64 {
    let u1 = uniform(seed, index, j, k);
    let u2 = uniform(seed, index, j, k + 1);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

impl Distribution {
    /// Deviation number `j` of flight `index`; `None` when a truncated
    /// normal found no value inside its bounds in [`MAX_TRUNCATED_TRIES`].
    pub fn draw(&self, seed: u64, index: u64, j: u64) -> Option<f64> {
        match *self {
            Distribution::Normal { mean, sigma } => Some(mean + sigma * standard_normal(seed, index, j, 0)),
            Distribution::Uniform { min, max } => Some(min + (max - min) * uniform(seed, index, j, 0)),
            Distribution::TruncatedNormal { mean, sigma, min, max } => (0..u64::from(MAX_TRUNCATED_TRIES))
                .map(|t| mean + sigma * standard_normal(seed, index, j, 2 * t))
                .find(|x| (min..=max).contains(x)),
        }
    }
}

impl Dispersion {
    /// The value flight `index` flies (dispersion number `j` of the file),
    /// from the nominal value `nominal`.
    pub fn value(&self, nominal: f64, seed: u64, index: u64, j: u64) -> Option<f64> {
        let d = self.distribution.draw(seed, index, j)?;
        Some(if self.relative { nominal * (1.0 + d) } else { nominal + d })
    }
}
