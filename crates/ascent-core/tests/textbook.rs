//! Validation against PUBLISHED textbook worked examples.
//!
//! Every expected number below was read in a retrieved source whose address
//! is given in the test: the worked solution itself, a test suite quoting the
//! book's answer, or the book author's companion code run on the example
//! (labelled as such). Nothing here was produced by this crate.
//! Each published quantity is compared at the precision it is printed to:
//! half a unit of its last printed digit, unless a comment explains why the
//! book's last digit cannot be reproduced from the book's own inputs.
//!
//! | test | source | quantities |
//! |---|---|---|
//! | [`val_vallado_ex2_1_kepler_elliptic`] | Vallado, *Fundamentals of Astrodynamics and Applications*, Example 2-1 (4th ed. 2013 p. 66; 5th ed. 2022 pp. 66-68) | E (and the companion code's E, ν) |
//! | [`val_vallado_ex2_2_kepler_parabolic`] | Vallado, Example 2-2 (5th ed. p. 70), companion notebook | B |
//! | [`val_vallado_ex2_3_kepler_hyperbolic`] | Vallado, Example 2-3 (5th ed. pp. 71-72) | H, ν |
//! | [`val_vallado_ex2_5_rv2coe`] | Vallado, Example 2-5 (5th ed. pp. 116-118) | p, a, e, i, Ω, ω, ν |
//! | [`val_vallado_ex6_1_hohmann`] | Vallado, Example 6-1 | Δv_a, Δv_b, Δv total, transfer time |
//! | [`val_curtis_ex4_3_rv2coe`] | Curtis, *Orbital Mechanics for Engineering Students*, Example 4.3 (Algorithm 4.2) | h, i, e, Ω, ω, θ |
//! | [`val_curtis_ex11_optimal_staging_lagrange`] | Curtis, three-stage optimal staging example (Example 11.5 / 11.7, by edition) | η, n_i, m_i, λ_i, m_0 |
//!
//! The element examples also compare the right ascension of the ascending
//! node Ω and the argument of periapsis ω that both books print.
//!
//! Units: the books work in km, km/s and km³/s²; the library takes SI, so
//! every input is converted at the boundary with [`KM`].

use ascent_core::impulsive::hohmann;
use ascent_core::Vec3;
use ascent_core::{
    eccentric_anomaly, eccentric_to_true_anomaly, hyperbolic_anomaly, hyperbolic_to_true_anomaly,
    mean_anomaly_elliptic, mean_anomaly_hyperbolic, Conic, ConicKind, Elements,
};
use ascent_core::{multistage::optimal_split, multistage::StageDesign};

/// Metres per kilometre.
const KM: f64 = 1.0e3;

/// Asserts |ours − published| ≤ `half_unit` (half a unit of the last digit
/// the source prints, in the same units) and prints the comparison, so that
/// `cargo test -- --nocapture` shows the relative error of every case.
fn assert_printed(what: &str, ours: f64, published: f64, half_unit: f64) {
    let diff = (ours - published).abs();
    let rel = diff / published.abs();
    println!("{what}: published {published}, ours {ours}, |diff| {diff:.3e} (rel {rel:.2e}), allowed {half_unit:.1e}");
    // Machine-readable line for tools/validation.py (VALIDATION.md).
    println!("VALIDATION|textbook|{what}|{published}|{ours}|{rel:.2e}");
    assert!(
        diff <= half_unit,
        "{what}: published {published}, ours {ours}, |diff| {diff:e} exceeds half a unit of the last printed digit \
         ({half_unit:e})"
    );
}

/// Angle difference wrapped to (−180°, 180°], degrees.
fn wrap_deg(a: f64) -> f64 {
    let d = a.rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

// ---------------------------------------------------------------------------
// Kepler's equation
// ---------------------------------------------------------------------------

/// Vallado, *Fundamentals of Astrodynamics and Applications*, Example 2-1
/// "Using Kepler's equation": GIVEN M = 235.4°, e = 0.4; FIND E.
///
/// * E = 220.512 074 767 522° — the book's value (4th ed., 2013, p. 66) as
///   recorded in the test suite of SatelliteToolboxBase.jl,
///   <https://github.com/JuliaSpace/SatelliteToolboxBase.jl>, file `test/orbit/anomalies.jl`.
///   Printed to 12 decimals of a degree: compared at 5e-13°.
/// * The author's own companion notebook for the example (5th ed., 2022,
///   pp. 66-68),
///   <https://github.com/Giuiba/fundamentals-of-astrodynamics>, file
///   `software/python/notebooks/Example_2-1.ipynb`,
///   prints its last Newton iterate E = 3.8486617450971616 rad and the
///   true anomaly ν = −152.84° (2 decimals). These are program output of the
///   book's Algorithm 2, not book text; they are compared as a cross-check.
///
/// No physical constant enters.
#[test]
fn val_vallado_ex2_1_kepler_elliptic() {
    let e = 0.4;
    let m = 235.4_f64.to_radians();
    let ea = eccentric_anomaly(e, m).unwrap();
    assert_printed("Vallado 2-1 E (deg)", ea.to_degrees(), 220.512_074_767_522, 5e-13);
    // Companion code's last Newton iterate, 3.8486617450971616 rad: it stops
    // when its float step rounds to zero, 8.0e-15 rad short of the root (a
    // 40-digit evaluation of the root gives 3.848 661 745 097 169 7 rad, which
    // is also what the book's 220.512 074 767 522° is, to its 12 decimals).
    // So it is compared at its own convergence, 1e-14 rad, not at 16 digits.
    assert_printed("Vallado 2-1 E (rad, companion code)", ea, 3.848_661_745_097_161_6, 1e-14);
    let nu = eccentric_to_true_anomaly(e, ea).unwrap();
    assert_printed("Vallado 2-1 nu (deg, companion code)", wrap_deg(nu.to_degrees()), -152.84, 5e-3);
    // Round trip through the library's M(E).
    assert_printed("Vallado 2-1 M back (deg)", mean_anomaly_elliptic(e, ea).unwrap().to_degrees(), 235.4, 1e-12);
}

/// Vallado, Example 2-2 "Using Kepler's equation for parabolic orbits"
/// (5th ed., 2022, p. 70): GIVEN Δt = 53.7874 min, p = 25 512 km, e = 1;
/// FIND B = tan(ν/2) (Barker's equation, B + B³/3 = 2·√(μ/p³)·Δt).
///
/// Source: the author's companion notebook for the example,
/// <https://github.com/Giuiba/fundamentals-of-astrodynamics>, file
/// `software/python/notebooks/Example_2-2.ipynb`,
/// which prints B = 0.8178 (4 decimals) and the same B multiplied by 180/π
/// as "46.8537 deg" (B is dimensionless; the notebook only prints it that
/// way, which gives two more digits of B: ±5e-5 of 46.8537 is ±8.7e-7 of B).
///
/// Constant: μ = 398 600.4415 km³/s², the companion code's `MU`.
/// It is not printed, but the notebook's printed parabolic mean motion
/// n_p = 0.000 309 871 849 308 495 6 rad/s is reproduced by exactly this value
/// (398 600.4418 would give …4942 5). B is insensitive to the difference
/// (2e-10).
#[test]
fn val_vallado_ex2_2_kepler_parabolic() {
    let mu = 398_600.441_5 * KM * KM * KM;
    let p = 25_512.0 * KM;
    let dt = 53.7874 * 60.0;
    // A parabola with focal parameter p has pericentre p/2.
    let conic = Conic::from_pericentre_eccentricity(0.5 * p, 1.0).unwrap();
    let nu = conic.true_anomaly_at_time(mu, dt).unwrap();
    let b = (0.5 * nu).tan();
    assert_printed("Vallado 2-2 B", b, 0.8178, 5e-5);
    assert_printed("Vallado 2-2 B*180/pi", b.to_degrees(), 46.8537, 5e-5);
    // Round trip: the time of flight back from the true anomaly.
    assert_printed("Vallado 2-2 dt back (s)", conic.time_since_pericentre(mu, nu).unwrap(), dt, 1e-9 * dt);
}

/// Vallado, Example 2-3 "Using Kepler's equation for hyperbolic orbits"
/// (5th ed., 2022, pp. 71-72): GIVEN M = 235.4° (used as 4.108 505 059 rad),
/// e = 2.4; FIND H.
///
/// Source: the author's companion notebook,
/// <https://github.com/Giuiba/fundamentals-of-astrodynamics>, file
/// `software/python/notebooks/Example_2-3.ipynb`:
/// its Newton iterations end at H = 1.601 376 144 9(325) after a last step of
/// 2.2e-10. The book's own figure, 1.601 376 144 9 (Table 2-3; 1.601 376 144
/// in the text), is what third-party test suites quote as well (e.g. Tudat's
/// unit test citing "Vallado, 2004"; its repository was not identified here).
/// Compared at 10 decimals (5e-11). The notebook also prints the true anomaly
/// ν = 1.6056 rad (4 decimals).
///
/// No physical constant enters.
#[test]
fn val_vallado_ex2_3_kepler_hyperbolic() {
    let e = 2.4;
    let m = 235.4_f64.to_radians();
    let h = hyperbolic_anomaly(e, m).unwrap();
    assert_printed("Vallado 2-3 H", h, 1.601_376_144_9, 5e-11);
    let nu = hyperbolic_to_true_anomaly(e, h).unwrap();
    assert_printed("Vallado 2-3 nu (rad, companion code)", nu, 1.6056, 5e-5);
    assert_printed("Vallado 2-3 M back", mean_anomaly_hyperbolic(e, h).unwrap(), m, 1e-14 * m);
}

// ---------------------------------------------------------------------------
// Elements from a state vector
// ---------------------------------------------------------------------------

/// Vallado, Example 2-5 "Finding the orbital elements with RV2COE"
/// (5th ed., 2022, pp. 116-118; 4th ed., 2013, p. 114 per the citations
/// below): r = 6524.834 I + 6862.875 J + 6448.296 K km,
/// v = 4.901327 I + 5.533756 J − 1.976341 K km/s.
///
/// Published answers as quoted by independent test suites that cite the
/// example, e.g. <https://github.com/helgee/plyades>, file
/// `plyades/tests/test_orbit.py`: a = 36 127.343 km, e = 0.832 853,
/// i = 87.870°, Ω = 227.89°, ω = 53.38°, ν = 92.335°. The semi-parameter
/// p = 11 067.79 km is from the author's repository
/// <https://github.com/Giuiba/fundamentals-of-astrodynamics>, file
/// `software/python/notebooks/Example_2-6.ipynb`, whose Example 2-6 starts
/// from Example 2-5's answers (p = 11 067.79 km, e = 0.83285, i = 87.87°,
/// Ω = 227.89°, ω = 53.38°, ν = 92.335°). The same repository's notebook for
/// Example 2-5 itself (file `software/python/notebooks/Example_2-5.ipynb`),
/// i.e. the author's software run on the example, prints p = 11 067.80 km,
/// a = 36 127.34 km, e = 0.8329, i = 87.87°, ν = 92.34°.
///
/// Constant: μ = 398 600.4418 km³/s² (4th ed.). The 5th edition's companion
/// code uses 398 600.4415 (see Example 2-2); that moves p by 8e-6 km and a
/// by 1.4e-4 km, far below everything discussed here.
///
/// Not computed by the library: Ω = 227.89° and ω = 53.38°.
///
/// **Where the published figures cannot be reproduced to their last digit**,
/// and why this is the figures' rounding and not a constant:
///
/// * i: quoted as 87.870°, but i = acos(h_K/|h|) depends only on r and v (no
///   μ), and the given r, v yield 87.8691°. The author's own software and his
///   Example 2-6 both give 87.87°: the trailing 0 is not significant.
///   Compared at 2 decimals.
/// * p (11 067.79 km) and a (36 127.343 km): from the given r, v they are
///   11 067.798 km and 36 127.338 km (rel. 7.5e-7 and 1.5e-7). No single μ
///   fixes both (p would need μ ≈ 398 600.74, a μ ≈ 398 600.43), so the
///   published figures carry rounding from the worked solution (the book's
///   intermediate values are not available here to locate it). The author's
///   own code agrees with us at the digits it prints (11 067.80, 36 127.34),
///   so p and a are compared to those, and the residual from the longer
///   published figures is bounded at 1e-6 relative.
#[test]
fn val_vallado_ex2_5_rv2coe() {
    let mu = 398_600.441_8 * KM * KM * KM;
    let r = Vec3::new(6524.834, 6862.875, 6448.296) * KM;
    let v = Vec3::new(4.901327, 5.533756, -1.976341) * KM;
    let el = Elements::from_state(mu, &r, &v).unwrap();
    assert_eq!(el.kind, ConicKind::Elliptic);

    // At the book's printed precision.
    assert_printed("Vallado 2-5 e", el.eccentricity, 0.832_853, 5e-7);
    assert_printed("Vallado 2-5 nu (deg)", el.true_anomaly_rad.to_degrees(), 92.335, 5e-4);
    // i: printed 87.870, significant to 2 decimals (see above).
    assert_printed("Vallado 2-5 i (deg)", el.inclination_rad.to_degrees(), 87.87, 5e-3);
    // p and a: at the digits the author's code prints (see above).
    assert_printed("Vallado 2-5 p (km, companion code)", el.semi_latus_rectum_m / KM, 11_067.80, 5e-3);
    assert_printed("Vallado 2-5 a (km, companion code)", el.semi_major_axis_m / KM, 36_127.34, 5e-3);
    // The book's longer figures: the documented rounding residual, bounded.
    assert_printed("Vallado 2-5 p (km, book)", el.semi_latus_rectum_m / KM, 11_067.79, 1e-6 * 11_067.79);
    assert_printed("Vallado 2-5 a (km, book)", el.semi_major_axis_m / KM, 36_127.343, 1e-6 * 36_127.343);
    // The companion code's 4-decimal eccentricity, for completeness.
    assert_printed("Vallado 2-5 e (companion code)", el.eccentricity, 0.8329, 5e-5);
    // Node and periapsis angles, printed by the same example (same sources).
    // Ω depends only on the direction of r × v (no μ): the given r and v give
    // 227.8983°, which rounds to 227.90; the published 227.89 is that value
    // truncated to two decimals (like i = 87.870 for 87.8691 above), so it is
    // compared within one unit of its last digit.
    assert_printed("Vallado 2-5 RAAN (deg)", el.raan_rad.to_degrees(), 227.89, 1e-2);
    assert_printed("Vallado 2-5 argp (deg)", el.argument_of_periapsis_rad.to_degrees(), 53.38, 5e-3);
}

/// Curtis, *Orbital Mechanics for Engineering Students*, Example 4.3 (an
/// edition where this is Algorithm 4.2; the 2nd edition calls it 4.1): "Given the state vector
/// r = −6045 I − 3490 J + 2500 K (km), v = −3.457 I + 6.618 J + 2.533 K (km/s),
/// find the orbital elements h, i, Ω, e, ω and θ using Algorithm 4.2."
/// Worked solution read at <https://holooly.com/?p=1906973>:
/// h = 58 310 km²/s, i = 153.2°, Ω = 255.3°, e = 0.1712, ω = 20.07°,
/// θ = 28.45°, and v_r > 0 (θ in the first half of the orbit).
///
/// Constant: μ = 398 600 km³/s², the value of Curtis's own script for this
/// algorithm (`coe_from_sv_test.m`,
/// <https://github.com/beluej123/OrbMechKeeby_Curtis>, file
/// `MATLAB Test Scripts/coe_from_sv_test.m`).
/// h and i do not depend on μ at all.
///
/// Not computed by the library: Ω = 255.3° and ω = 20.07°.
#[test]
fn val_curtis_ex4_3_rv2coe() {
    let mu = 398_600.0 * KM * KM * KM;
    let r = Vec3::new(-6045.0, -3490.0, 2500.0) * KM;
    let v = Vec3::new(-3.457, 6.618, 2.533) * KM;
    let el = Elements::from_state(mu, &r, &v).unwrap();
    assert_eq!(el.kind, ConicKind::Elliptic);
    assert_printed("Curtis 4.3 h (km^2/s)", el.angular_momentum_m2_s / (KM * KM), 58_310.0, 5.0);
    assert_printed("Curtis 4.3 i (deg)", el.inclination_rad.to_degrees(), 153.2, 5e-2);
    assert_printed("Curtis 4.3 e", el.eccentricity, 0.1712, 5e-5);
    assert_printed("Curtis 4.3 theta (deg)", el.true_anomaly_rad.to_degrees(), 28.45, 5e-3);
    assert_printed("Curtis 4.3 RAAN (deg)", el.raan_rad.to_degrees(), 255.3, 5e-2);
    assert_printed("Curtis 4.3 omega (deg)", el.argument_of_periapsis_rad.to_degrees(), 20.07, 5e-3);
    assert!(r.dot(&v) > 0.0 && el.true_anomaly_rad > 0.0, "v_r > 0: flying away from perigee");
}

// ---------------------------------------------------------------------------
// Hohmann transfer
// ---------------------------------------------------------------------------

/// Vallado, Example 6-1 "Hohmann transfer": from a circular orbit at
/// 191.344 11 km altitude to the geosynchronous altitude 35 781.348 57 km.
///
/// Published: Δv_a = 2.457 038 km/s, Δv_b = 1.478 187 km/s,
/// τ_trans = 5.256 713 h, read in
/// <https://github.com/dandmadp/urania>, file `tests/core/test_maneuvers.py`,
/// and Δv total = 3.935 224 km/s with the same τ_trans in poliastro's test
/// <https://github.com/poliastro/poliastro>, file `tests/test_maneuver.py`,
/// both citing the example. Compared at 6 decimals (5e-7 km/s, 5e-7 h).
///
/// Constants: R⊕ = 6378.137 km (Vallado's companion `ex6_1.m`, e.g. the copy
/// in <https://github.com/jorgepiloto/astrodynamics>, file `matlab/ex6_1.m`,
/// sets `re = 6378.137`) and μ = 398 600.4418 km³/s² (as in the urania test).
/// With the 5th edition's 398 600.4415 the speeds move by ≤ 1e-9 km/s and the
/// time by 2e-9 h: no change at 6 decimals.
/// (poliastro uses R⊕ = 6378.1366 km, which moves the total by 1.5e-7 km/s:
/// also within the printed precision.)
#[test]
fn val_vallado_ex6_1_hohmann() {
    let mu = 398_600.441_8 * KM * KM * KM;
    let re = 6378.137 * KM;
    let h = hohmann(mu, re + 191.344_11 * KM, re + 35_781.348_57 * KM).unwrap();
    assert_printed("Vallado 6-1 dv_a (km/s)", h.dv1_m_s / KM, 2.457_038, 5e-7);
    assert_printed("Vallado 6-1 dv_b (km/s)", h.dv2_m_s / KM, 1.478_187, 5e-7);
    assert_printed("Vallado 6-1 dv total (km/s)", h.dv_total_m_s / KM, 3.935_224, 5e-7);
    assert_printed("Vallado 6-1 tau_trans (h)", h.transfer_time_s / 3600.0, 5.256_713, 5e-7);
}

// ---------------------------------------------------------------------------
// Optimal staging by Lagrange multiplier
// ---------------------------------------------------------------------------

/// Curtis, *Orbital Mechanics for Engineering Students*, the optimal-staging
/// example of Chapter 11: "Find the optimal mass for a three-stage launch
/// vehicle which is required to lift a 5000 kg payload to a speed of
/// 10 km/s", with Isp = 400, 350, 300 s (c = 3.924, 3.434, 2.943 km/s) and
/// ε = 0.10, 0.15, 0.20. Worked solution read at
/// <https://holooly.com/?p=644922> (labelled Example/Question 11.5) and
/// <https://holooly.com/?p=591281> (the same example labelled 11.7 in
/// another edition): η = 0.4668, n = 4.541, 2.507, 1.361,
/// m₁ = 165 700 kg, m₂ = 18 070 kg, m₃ = 2477 kg, λ = 0.1542, 0.4139, 2.018,
/// m₀ = 191 200 kg.
///
/// Mapping to the library (seed 002, S2-5.5 and S2-5.30):
/// * structural parameter s = (m_t + m_p)/m_t = 1/ε;
/// * Curtis's stage mass ratio n_i is the Tsiolkovsky number Z_i;
/// * Curtis's optimum n_i = (c_i·η − 1)/(c_i·ε_i·η) is Z_i = s_i(1 − C/c_i)
///   with C = 1/η, i.e. the library's Lagrange value C = c_i(1 − Z_i/s_i) is
///   1/η (η in s/km, C in km/s);
/// * step mass m_i is the library's stage mass, payload ratio
///   λ_i = (mass above stage i)/m_i.
///
/// Constant: g₀ = 9.81 m/s², as the printed c_i = 3.924 km/s = 400 s ×
/// 9.81 m/s² show. With g₀ = 9.80665 the vehicle would come out at
/// m₀ = 191 527 kg and m₂ = 18 091 kg, outside the printed precision: the
/// book's g₀ must be used.
#[test]
fn val_curtis_ex11_optimal_staging_lagrange() {
    let g0 = 9.81;
    let stages: Vec<StageDesign> = [(400.0, 0.10), (350.0, 0.15), (300.0, 0.20)]
        .iter()
        .map(|&(isp_s, eps): &(f64, f64)| StageDesign {
            specific_impulse_m_s: isp_s * g0,
            structural_parameter: 1.0 / eps,
        })
        .collect();
    let payload = 5000.0;
    let opt = optimal_split(&stages, 10.0 * KM, payload).unwrap();
    let veh = &opt.vehicle;

    // η = 1/C, in s/km as Curtis prints it.
    let eta_s_per_km = KM / opt.lagrange_value_m_s;
    assert_printed("Curtis 11 eta (s/km)", eta_s_per_km, 0.4668, 5e-5);

    let n = [4.541, 2.507, 1.361];
    let m = [(165_700.0, 50.0), (18_070.0, 5.0), (2477.0, 0.5)];
    let lambda = [(0.1542, 5e-5), (0.4139, 5e-5), (2.018, 5e-4)];
    for (i, st) in veh.stages.iter().enumerate() {
        assert_printed(&format!("Curtis 11 n{}", i + 1), st.z, n[i], 5e-4);
        assert_printed(&format!("Curtis 11 m{} (kg)", i + 1), st.stage_mass_kg, m[i].0, m[i].1);
        assert_printed(
            &format!("Curtis 11 lambda{}", i + 1),
            st.upper_mass_kg / st.stage_mass_kg,
            lambda[i].0,
            lambda[i].1,
        );
    }
    assert_printed("Curtis 11 m0 (kg)", veh.lift_off_mass_kg, 191_200.0, 50.0);
    // The constraint the multiplier enforces: the stages deliver 10 km/s.
    assert_printed("Curtis 11 v_bo (km/s)", veh.total_dv_m_s / KM, 10.0, 1e-9);
    // And every stage sits at the same Lagrange value (the optimum condition).
    for (st, sm) in stages.iter().zip(&veh.stages) {
        let c = st.specific_impulse_m_s * (1.0 - sm.z / st.structural_parameter);
        assert_printed("Curtis 11 common Lagrange value (m/s)", c, opt.lagrange_value_m_s, 1e-9 * c);
    }
    // Guard against a silent change of stage order (index 0 = first stage).
    assert!(veh.stages[0].stage_mass_kg > veh.stages[1].stage_mass_kg);
}
