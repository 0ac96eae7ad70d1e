//! Kerbin's atmosphere as Kerbal Space Program 1.x defines it: the game's
//! `pressureCurve` and `temperatureCurve` of Kerbin (float curves: cubic
//! Hermite splines through keys with in- and out-tangents), density from the
//! ideal gas law ρ = p·M/(R·T) with Kerbin's molar mass, top at 70 km.
//!
//! **Units:** altitudes in m, pressure in Pa (the game's curve is in kPa),
//! temperature in K, density in kg/m³.
//!
//! Source of the keys: Kerbin's body definition in the stock game (KSP 1.x),
//! as transcribed by the community — the kOS library "Kerbin Atmospheric
//! Curves" by Ren0k (temperature curve, molar mass 0.0289644002914429 kg/mol,
//! adiabatic index 1.4, atmosphere depth 70 000 m, sea-level pressure
//! 101.325 kPa and density 1.22497705725583 kg/m³) and the pressure keys
//! "from Kittopia Dumps" (Kittopia Tech, the mod that dumps the stock
//! planets' configuration) as several public projects transcribe them, in
//! Python, C++, C and Rust, all identical (`kerbinPressureKeys`,
//! `kerbinTempBaseKeys`; the temperature keys equal Ren0k's). We use the base
//! temperature curve only: the game adds a time-of-day and latitude offset
//! (its `temperatureSunMultCurve` and latitude curves), which a trajectory
//! model without a Sun cannot carry; the game's own quoted sea-level density
//! is that of the base curve (288.15 K).

/// A float-curve key: x, y, in-tangent, out-tangent (dy/dx).
pub type Key = (f64, f64, f64, f64);

/// Kerbin's `pressureCurve`: altitude (m), pressure (kPa), tangents (kPa/m).
pub const PRESSURE_KPA: [Key; 21] = [
    (0.0, 101.325, 0.0, -0.01501631),
    (1241.025, 84.02916, -0.01289846, -0.01289826),
    (2439.593, 69.68138, -0.01107876, -0.01107859),
    (3597.11, 57.78001, -0.009515483, -0.009515338),
    (4714.942, 47.90862, -0.00817254, -0.008172415),
    (5794.409, 39.72148, -0.00701892, -0.007018813),
    (6836.791, 32.93169, -0.006027969, -0.006027877),
    (7843.328, 27.30109, -0.005176778, -0.0051767),
    (8815.22, 22.63206, -0.004445662, -0.004445578),
    (10786.42, 15.3684, -0.003016528, -0.00301646),
    (12101.4, 11.87313, -0.002329273, -0.00232922),
    (13417.05, 9.172798, -0.001798594, -0.001798554),
    (16678.47, 4.842261, -0.0009448537, -0.0009448319),
    (21143.1, 2.050097, -0.0003894095, -0.0003894005),
    (26977.92, 0.6905929, -0.0001252565, -0.0001252534),
    (33593.82, 0.2201734, -3.626878e-5, -3.626788e-5),
    (42081.87, 0.05768469, -9.063159e-6, -9.062975e-6),
    (49312.13, 0.01753794, -3.029397e-6, -3.029335e-6),
    (56669.95, 0.004591824, -8.827175e-7, -8.826996e-7),
    (62300.84, 0.001497072, -3.077091e-7, -3.077031e-7),
    (70000.0, 0.0, 0.0, 0.0),
];

/// Kerbin's `temperatureCurve`: altitude (m), temperature (K), tangents (K/m).
pub const TEMPERATURE_K: [Key; 9] = [
    (0.0, 288.15, 0.0, -0.008125),
    (8815.22, 216.65, -0.008096968, 0.0),
    (16050.39, 216.65, 0.0, 0.001242164),
    (25729.23, 228.65, 0.001237475, 0.003464929),
    (37879.44, 270.65, 0.00344855, 0.0),
    (41129.24, 270.65, 0.0, -0.003444189),
    (57440.13, 214.65, -0.003422425, -0.002444589),
    (68797.88, 186.946, -0.002433851, 0.0),
    (70000.0, 186.946, 0.0, 0.0),
];

/// Kerbin's atmospheric molar mass, kg/mol (the game's `atmosphereMolarMass`).
pub const MOLAR_MASS_KG_MOL: f64 = 0.028_964_400_291_442_9;
/// The game's ideal gas constant, J/(mol·K) (KSP's `PhysicsGlobals.IdealGasConstant`).
pub const GAS_CONSTANT: f64 = 8.314_459_8;
/// Kerbin's adiabatic index γ (the game's `adiabaticIndex`).
pub const ADIABATIC_INDEX: f64 = 1.4;
/// Top of Kerbin's atmosphere, m (the game's `atmosphereDepth`): a hard edge.
pub const TOP_M: f64 = 70_000.0;

/// The curve's value and slope at `x`: cubic Hermite between the two keys
/// around x (the left key's out-tangent, the right key's in-tangent), held
/// at the end values outside the keys (as the game's curves clamp).
pub fn hermite(keys: &[Key], x: f64) -> (f64, f64) {
    let (Some(first), Some(last)) = (keys.first(), keys.last()) else {
        return (0.0, 0.0);
    };
    if x <= first.0 {
        return (first.1, 0.0);
    }
    if x >= last.0 {
        return (last.1, 0.0);
    }
    // Binary search: index of the first key beyond x (1 ≤ i < len here).
    let i = keys.partition_point(|k| k.0 <= x).clamp(1, keys.len() - 1);
    segment(keys, i, x)
}

/// The cubic Hermite piece between keys `i − 1` and `i` at `x`: value and slope.
#[inline]
fn segment(keys: &[Key], i: usize, x: f64) -> (f64, f64) {
    let (x0, y0, _, m0) = keys[i - 1];
    let (x1, y1, m1, _) = keys[i];
    let w = x1 - x0;
    let t = (x - x0) / w;
    let (t2, t3) = (t * t, t * t * t);
    let y = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * w * m0
        + (t3 - t2) * w * m1
        + (-2.0 * t3 + 3.0 * t2) * y1;
    let dy = ((6.0 * t2 - 6.0 * t) * y0 + (-6.0 * t2 + 6.0 * t) * y1) / w
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (3.0 * t2 - 2.0 * t) * m1;
    (y, dy)
}

/// Width of the altitude buckets of the curves' key index, m (below the
/// closest two keys' spacing, 1,035 m, so a bucket holds at most one key).
const BUCKET_M: f64 = 500.0;
/// Buckets from 0 m to the top.
const BUCKETS: usize = (TOP_M / BUCKET_M) as usize + 1;

/// For each altitude bucket [k·BUCKET_M, (k + 1)·BUCKET_M), the index of the
/// first key beyond its start: where [`hermite`]'s binary search would begin
/// to look, so that the index costs a load and a comparison or two (the
/// right-hand side asks for the air at every evaluation).
const fn bucket_starts<const N: usize>(keys: &[Key; N]) -> [u8; BUCKETS] {
    let mut out = [0u8; BUCKETS];
    let mut k = 0;
    while k < BUCKETS {
        let x = k as f64 * BUCKET_M;
        let mut i = 0;
        while i < N && keys[i].0 <= x {
            i += 1;
        }
        out[k] = i as u8;
        k += 1;
    }
    out
}

const PRESSURE_BUCKETS: [u8; BUCKETS] = bucket_starts(&PRESSURE_KPA);
const TEMPERATURE_BUCKETS: [u8; BUCKETS] = bucket_starts(&TEMPERATURE_K);

/// [`hermite`] by the bucket index `starts` of `keys`: the same key, so the
/// same value to the bit.
#[inline]
fn hermite_indexed(keys: &[Key], starts: &[u8; BUCKETS], x: f64) -> (f64, f64) {
    let (Some(first), Some(last)) = (keys.first(), keys.last()) else {
        return (0.0, 0.0);
    };
    if x <= first.0 {
        return (first.1, 0.0);
    }
    if x >= last.0 || x.is_nan() {
        return hermite(keys, x);
    }
    let mut i = starts[((x / BUCKET_M) as usize).min(BUCKETS - 1)] as usize;
    while i < keys.len() && keys[i].0 <= x {
        i += 1;
    }
    segment(keys, i.clamp(1, keys.len() - 1), x)
}

/// Temperature (K), pressure (Pa), density (kg/m³) and dρ/dh (kg/m⁴) at
/// altitude `h_m`; all zero at and above the 70 km top.
pub fn state(h_m: f64) -> (f64, f64, f64, f64) {
    if h_m >= TOP_M {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (p_kpa, dp_kpa) = hermite_indexed(&PRESSURE_KPA, &PRESSURE_BUCKETS, h_m);
    let (t, dt) = hermite_indexed(&TEMPERATURE_K, &TEMPERATURE_BUCKETS, h_m);
    let (p, dp) = if p_kpa > 0.0 { (1000.0 * p_kpa, 1000.0 * dp_kpa) } else { (0.0, 0.0) };
    let k = MOLAR_MASS_KG_MOL / GAS_CONSTANT;
    let rho = p * k / t;
    // ρ = k·p/T ⇒ dρ/dh = k·(p'·T − p·T')/T².
    let drho = k * (dp * t - p * dt) / (t * t);
    (t, p, rho, drho)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bucket index finds the binary search's key: the same value and
    /// slope to the bit, on a fine grid and at every key and its neighbours.
    #[test]
    fn the_bucket_index_is_the_binary_search_to_the_bit() {
        for (keys, starts) in [(&PRESSURE_KPA[..], &PRESSURE_BUCKETS), (&TEMPERATURE_K[..], &TEMPERATURE_BUCKETS)] {
            let mut xs: Vec<f64> = (-10..=71_000).map(|i| f64::from(i) * 0.999_7).collect();
            for k in keys {
                xs.extend([k.0, k.0.next_up(), k.0.next_down(), k.0 + 1e-9, k.0 - 1e-9]);
            }
            xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, TOP_M, 69_999.999_999]);
            for x in xs {
                let (a, b) = (hermite(keys, x), hermite_indexed(keys, starts, x));
                assert!(a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits(), "{x}: {a:?} against {b:?}");
            }
        }
    }
}
