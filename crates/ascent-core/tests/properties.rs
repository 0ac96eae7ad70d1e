//! Property tests: random but valid vehicles and missions, and random or
//! mutated vehicle files, must never break the core.
//!
//! Each property runs a `proptest` `TestRunner` by hand (so it can tally the
//! outcomes and errors it saw and print them with `--nocapture`), with
//! failure persistence off so no file is written beside this one. A failing
//! case is shrunk and its minimal input printed in the panic message.
//!
//! `PROPTEST_CASES` is ignored (each property sets its own count);
//! Cases are drawn from a fixed seed, so every run of the test command sees
//! the same cases; `ASCENT_PROP_SEED=<n>` draws another set.
//! `ASCENT_PROP_SCALE=<factor>` multiplies every count (a soak run, best with
//! `--release`); `PROPTEST_RNG_SEED=<u64>` replays a run.
//!
//! **Bugs found here** (each has its reproducer in `regressions.rs`; all
//! fixed in the core since, and asserted here without workarounds): the
//! impact missed from a pad at 0 m and from a segment that starts below the
//! ground; a guidance pitched at lift-off keeping on the pad a vehicle that
//! can lift off; the RK4 mass singularity past burnout, its instability, and
//! an unstable RK4 step hidden by the spurious event it caused (RK4 now
//! refuses an unstable step with `IntegrateError::Unstable`, which is
//! accepted here); a bound radial path classified parabolic; a zero mass
//! after the last separation; the q-limiter's kink stepped over at loose
//! tolerance; the Δv residual where a radial flight stops under power.
//!
//! **Tolerances stated** where the specification asked for more: the Δv
//! identity at rtol ≤ 1e-8 is held to 1e-6·max(1, ideal) plus the error the
//! step-size control allows (`prop_delta_v_identity_at_tight_tolerance`,
//! `dv_identity_tolerance`: a hop that uses a tiny part of the vehicle's Δv
//! has an absolute tolerance above 1e-6 m/s); a second property checks that
//! the residual converges as integration error does. With a throttle limit
//! the mass may rise by the integration error of u = ∫throttle dt.

use ascent_core::Atmosphere;
use ascent_core::{Body, G0};

use ascent_core::{Aero, Engine, Stage, Vehicle};
use ascent_core::{
    ClosedLoop, Cutoff, Guidance, KickTrigger, LaunchDirection, LaunchSite, Mission, Options, TableAxis, Target,
    Targeting, ThrottleLimits, Upper,
};
use ascent_core::{Flight, FlightError, Outcome};
use ascent_core::{IntegrateError, Method};
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::{Duration, Instant};

// ---------------------------------------------------------------------------
// Running a property and tallying what it saw
// ---------------------------------------------------------------------------

/// What a property saw: a count per label, and the slowest case.
#[derive(Default)]
struct Tally {
    counts: BTreeMap<String, usize>,
    slowest: Duration,
}

impl Tally {
    fn note(&mut self, label: impl Into<String>) {
        *self.counts.entry(label.into()).or_default() += 1;
    }
}

/// Run `test` on `cases` values of `strategy`; panic with the shrunk minimal
/// input on failure; print the tally either way.
fn run_property<S, F>(name: &str, cases: u32, strategy: S, test: F)
where
    S: Strategy,
    S::Value: std::fmt::Debug,
    F: Fn(S::Value, &mut Tally) -> Result<(), TestCaseError>,
{
    // A fixed seed by default, so the test command gives the same verdict
    // on every run (CI must not flake); ASCENT_PROP_SEED=<n> explores others.
    // Seeds that found bugs are kept as tests of their own at the end.
    let seed: u64 = std::env::var("ASCENT_PROP_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    run_property_seeded(name, cases, seed, strategy, test);
}

/// [`run_property`] with `seed` instead of `ASCENT_PROP_SEED`'s (no
/// environment to set, so tests that keep a seed can run in parallel).
fn run_property_seeded<S, F>(name: &str, cases: u32, seed: u64, strategy: S, test: F)
where
    S: Strategy,
    S::Value: std::fmt::Debug,
    F: Fn(S::Value, &mut Tally) -> Result<(), TestCaseError>,
{
    let scale: f64 = std::env::var("ASCENT_PROP_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let cases = ((cases as f64 * scale).round() as u32).max(1);
    let config = ProptestConfig {
        cases,
        max_global_rejects: 1024 + cases,
        failure_persistence: None,
        max_shrink_iters: 2048,
        max_shrink_time: 60_000,
        ..ProptestConfig::default()
    };
    let mut runner = seeded_runner(config, seed);
    let tally = RefCell::new(Tally::default());
    let start = Instant::now();
    let result = runner.run(&strategy, |value| {
        let t0 = Instant::now();
        let r = test(value, &mut tally.borrow_mut());
        let dt = t0.elapsed();
        let mut t = tally.borrow_mut();
        t.slowest = t.slowest.max(dt);
        r
    });
    let t = tally.borrow();
    eprintln!(
        "{name}: {cases} cases in {:.2} s (slowest case {:.3} s); seen: {:?}",
        start.elapsed().as_secs_f64(),
        t.slowest.as_secs_f64(),
        t.counts
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// The runner of [`run_property`] for `ASCENT_PROP_SEED=seed`.
fn seeded_runner(config: ProptestConfig, seed: u64) -> TestRunner {
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    seed_bytes[8..16].copy_from_slice(&seed.rotate_left(29).to_le_bytes());
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes))
}

/// Check `test` on the draws `draws` (0-based, rejected ones counted) of the
/// run [`run_property`] makes with `ASCENT_PROP_SEED=seed`: the runner
/// draws every case from the seeded generator whatever the test does with
/// it, so the draws before `draws` are passed without flying them and draw
/// k is the same value as in that run. A seed that found a bug far into a
/// soak run is kept this way at the cost of a few flights.
fn run_seeded_draws<S, F>(seed: u64, draws: std::ops::Range<usize>, strategy: S, test: F)
where
    S: Strategy,
    S::Value: std::fmt::Debug,
    F: Fn(S::Value, &mut Tally) -> Result<(), TestCaseError>,
{
    let config = ProptestConfig {
        cases: draws.end as u32,
        failure_persistence: None,
        max_shrink_iters: 2048,
        ..ProptestConfig::default()
    };
    let mut runner = seeded_runner(config, seed);
    let drawn = std::cell::Cell::new(0usize);
    let flown = std::cell::Cell::new(0usize);
    let tally = RefCell::new(Tally::default());
    let result = runner.run(&strategy, |value| {
        let k = drawn.get();
        drawn.set(k + 1);
        // (A shrunk value comes after the last draw: it is checked too.)
        if k < draws.start {
            return Ok(());
        }
        let r = test(value, &mut tally.borrow_mut());
        if r.is_ok() {
            flown.set(flown.get() + 1);
        }
        r
    });
    if let Err(e) = result {
        panic!("seed {seed}, draws {draws:?}: {e}");
    }
    assert!(flown.get() > 0, "seed {seed}: no draw in {draws:?} was flown");
}

// ---------------------------------------------------------------------------
// Generators: vehicles
// ---------------------------------------------------------------------------

/// Log-uniform in [lo, hi].
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

#[derive(Debug, Clone)]
struct RawEngine {
    count: u32,
    v_vac: f64,
    /// v_sl = 500 + (v_vac − 500)·sl_fraction.
    sl_fraction: f64,
    /// Share of the burn group's thrust (relative weight).
    share: f64,
}

#[derive(Debug, Clone)]
struct RawStage {
    dry_kg: f64,
    propellant_kg: f64,
    engines: Vec<RawEngine>,
    burns_with_next: bool,
    /// Thrust-to-weight of the burn group this stage closes (ignored otherwise).
    twr: f64,
}

fn raw_engine() -> impl Strategy<Value = RawEngine> {
    (1u32..=9, 500.0f64..=4500.0, 0.0f64..=1.0, 0.05f64..=1.0)
        .prop_map(|(count, v_vac, sl_fraction, share)| RawEngine { count, v_vac, sl_fraction, share })
}

fn raw_stage() -> impl Strategy<Value = RawStage> {
    (
        log_range(10.0, 1e6),
        log_range(10.0, 1e6),
        prop::collection::vec(raw_engine(), 1..=3),
        prop::bool::weighted(0.3),
        log_range(0.3, 10.0),
    )
        .prop_map(|(dry_kg, propellant_kg, engines, burns_with_next, twr)| RawStage {
            dry_kg,
            propellant_kg,
            engines,
            burns_with_next,
            twr,
        })
}

/// A vehicle of 1–4 stages, optional boosters (`burns_with_next`, never on the
/// last stage), masses 10 kg–1e6 kg, exhaust velocities 500–4500 m/s, and each
/// burn group's thrust-to-weight (sea level for the first group, vacuum for
/// the others, against g0) in 0.3–10, so some do not lift off.
fn vehicle() -> impl Strategy<Value = Vehicle> {
    (
        prop::collection::vec(raw_stage(), 1..=4),
        prop_oneof![Just(0.0), log_range(1.0, 1e5)],
        0.0f64..=1.0,
        prop_oneof![Just(0.0), 0.0f64..=50.0],
    )
        .prop_map(|(raw, payload_kg, cd, area)| build_vehicle(&raw, payload_kg, cd, area))
}

fn build_vehicle(raw: &[RawStage], payload_kg: f64, cd: f64, area: f64) -> Vehicle {
    let n = raw.len();
    let mut stages: Vec<Stage> = raw
        .iter()
        .enumerate()
        .map(|(i, r)| Stage {
            name: format!("s{}", i + 1),
            dry_mass_kg: r.dry_kg,
            propellant_kg: r.propellant_kg,
            engines: Vec::new(),
            burns_with_next: r.burns_with_next && i + 1 < n,
            ignitions: None,
        })
        .collect();
    // Burn groups: a run of burns_with_next stages and the stage after them.
    let mut start = 0;
    let mut first_group = true;
    for end in 0..n {
        if stages[end].burns_with_next {
            continue;
        }
        let mass_above: f64 = payload_kg + stages[start..].iter().map(Stage::wet_mass).sum::<f64>();
        let thrust = raw[end].twr * mass_above * G0;
        let total_share: f64 = raw[start..=end].iter().flat_map(|r| r.engines.iter()).map(|e| e.share).sum();
        for k in start..=end {
            stages[k].engines = raw[k]
                .engines
                .iter()
                .map(|e| {
                    let v_sl = 500.0 + (e.v_vac - 500.0) * e.sl_fraction;
                    let v_ref = if first_group { v_sl } else { e.v_vac };
                    let per_engine = thrust * e.share / total_share / e.count as f64;
                    Engine {
                        count: e.count,
                        mass_flow_kg_s: per_engine / v_ref,
                        exhaust_velocity_sl_m_s: v_sl.min(e.v_vac),
                        exhaust_velocity_vac_m_s: e.v_vac,
                    }
                })
                .collect();
        }
        first_group = false;
        start = end + 1;
    }
    Vehicle::new("random", stages, payload_kg, Aero::constant(cd, area)).expect("the generator builds valid vehicles")
}

// ---------------------------------------------------------------------------
// Generators: missions and options
// ---------------------------------------------------------------------------

fn body() -> impl Strategy<Value = Body> {
    prop_oneof![
        Just(Body::kerbin()),
        Just(Body::kerbin_seed()),
        Just(Body::earth()),
        Just(Body::kerbin().without_rotation()),
        Just(Body::earth().without_rotation()),
        Just(Body { atmosphere: Atmosphere::Vacuum, ..Body::kerbin() }),
        Just(Body { atmosphere: Atmosphere::Vacuum, ..Body::kerbin() }.without_rotation()),
    ]
}

fn guidance() -> impl Strategy<Value = Guidance> {
    let trigger = prop_oneof![
        (0.0f64..=300.0).prop_map(KickTrigger::Speed),
        prop_oneof![Just(0.0), 0.0f64..=20_000.0].prop_map(KickTrigger::Altitude),
    ];
    let table =
        (prop::bool::ANY, -50.0f64..=200.0, prop::collection::vec((0.0f64..=1.0, -FRAC_PI_2..=FRAC_PI_2), 1..=6))
            .prop_map(|(by_time, x0, steps)| {
                let (axis, scale) = if by_time { (TableAxis::Time, 300.0) } else { (TableAxis::Altitude, 30_000.0) };
                let mut x = if by_time { x0 } else { x0 * 100.0 };
                let mut points = Vec::new();
                for (i, (dx, pitch)) in steps.into_iter().enumerate() {
                    if i > 0 {
                        x += 1e-3 * scale + dx * scale;
                    }
                    points.push((x, pitch));
                }
                Guidance::PitchTable(ascent_core::PitchTable { axis, points })
            });
    prop_oneof![
        log_range(10.0, 1000.0).prop_map(|tau_s| Guidance::Exponential(ascent_core::Exponential { tau_s })),
        (trigger, 0.5f64..=60.0).prop_map(|(trigger, deg)| Guidance::GravityTurn(ascent_core::GravityTurn {
            trigger,
            kick_angle_rad: deg.to_radians()
        })),
        table,
    ]
}

fn mission() -> impl Strategy<Value = Mission> {
    (
        body(),
        (-FRAC_PI_2..=FRAC_PI_2, prop_oneof![3 => Just(0.0), 1 => 0.0f64..=5000.0], -2.0 * PI..=4.0 * PI),
        (log_range(1.0, 1e8), prop_oneof![Just(1.0), 1e-4f64..=1.0]),
        guidance(),
        // (A q-limited flight can cost 1e5–2e6 right-hand-side evaluations, so the
        // limit is drawn less often than the others, to keep a debug run short.)
        (prop::option::of(0.5f64..=10.0), prop::option::weighted(0.25, log_range(500.0, 1e5))),
        prop::bool::ANY,
        prop_oneof![Just(Cutoff::Keplerian), Just(Cutoff::FlatField)],
        targeting(),
    )
        .prop_map(
            |(
                body,
                (latitude_rad, altitude_m, azimuth_rad),
                (above, peri_fraction),
                guidance,
                limits,
                drag,
                cutoff,
                (upper, inclination_fraction, southerly),
            )| {
                let apoapsis = altitude_m + above;
                // A reachable inclination: within [|φ|, π − |φ|] of the site's latitude φ.
                let lat = latitude_rad.abs();
                let inclination_rad = inclination_fraction.map(|u| lat + u * (PI - 2.0 * lat));
                let direction = if southerly { LaunchDirection::Southerly } else { LaunchDirection::Northerly };
                Mission {
                    body,
                    launch: LaunchSite { latitude_rad, longitude_rad: 0.0, altitude_m, azimuth_rad },
                    target: Target { apoapsis_altitude_m: apoapsis, periapsis_altitude_m: apoapsis * peri_fraction },
                    guidance,
                    throttle: ThrottleLimits { max_acceleration_g: limits.0, max_dynamic_pressure_pa: limits.1 },
                    drag,
                    cutoff,
                    targeting: Targeting {
                        inclination_rad,
                        direction,
                        upper,
                        node_rad: None,
                        periapsis_argument_rad: None,
                        parking: None,
                    },
                    yaw: Default::default(),
                    wind: Default::default(),
                    path: Default::default(),
                    schedule: Default::default(),
                }
            },
        )
}

/// The vacuum phase's guidance (the seed's sequence three times in four,
/// else the closed loop, at the atmosphere's top or an altitude, with or
/// without the coast), a target inclination as a fraction of the reachable
/// band (half the cases), and the launch direction.
fn targeting() -> impl Strategy<Value = (Upper, Option<f64>, bool)> {
    let closed = (
        prop::option::of(log_range(100.0, 3e5)),
        prop_oneof![Just(1.0), 0.2f64..=20.0],
        prop_oneof![Just(ascent_core::DEFAULT_CYCLE_FRACTION), Just(0.0), 0.0f64..=1.0],
        prop::bool::ANY,
    )
        .prop_map(|(engage_altitude_m, cycle_s, cycle_fraction, coast)| {
            Upper::ClosedLoop(ClosedLoop { engage_altitude_m, cycle_s, cycle_fraction, coast })
        });
    (prop_oneof![3 => Just(Upper::Seed), 1 => closed], prop::option::of(0.0f64..=1.0), prop::bool::ANY)
}

/// Whether `guidance` commands a pitch below the vertical at lift-off from a
/// pad at `altitude_m`.
fn pitched_at_lift_off(guidance: &Guidance, altitude_m: f64) -> bool {
    match guidance {
        Guidance::Exponential(..) => false,
        Guidance::GravityTurn(ascent_core::GravityTurn { trigger: KickTrigger::Speed(v), .. }) => *v <= 0.0,
        Guidance::GravityTurn(ascent_core::GravityTurn { trigger: KickTrigger::Altitude(h), .. }) => *h <= altitude_m,
        Guidance::PitchTable(ascent_core::PitchTable { axis, points }) => {
            let x = match axis {
                TableAxis::Time => 0.0,
                TableAxis::Altitude => altitude_m,
            };
            ascent_core::interpolate(points, x) < FRAC_PI_2
        }
    }
}

fn make_case(vehicle: Vehicle, mission: Mission, options: Options) -> Case {
    Case { vehicle, mission, options }
}

/// At most this many periodic samples per flight (the sample interval is
/// widened beyond 10 s on the longest flights), so a debug run stays short.
const MAX_SAMPLES: f64 = 2e4;

/// Options: DP45 at rtol 1e-10–1e-4 or RK4 at 0.05–2 s; samples every
/// 0.5–10 s or none; a time limit of 10 s–2e5 s (for RK4 at most 2e4 steps,
/// so a debug run stays short).
fn options() -> impl Strategy<Value = Options> {
    (
        prop_oneof![
            log_range(1e-10, 1e-4).prop_map(|rtol| (Method::DormandPrince45, rtol)),
            (0.05f64..=2.0).prop_map(|step_s| (Method::Rk4 { step_s }, 1e-9)),
        ],
        prop::option::of(0.5f64..=10.0),
        log_range(10.0, 2e5),
    )
        .prop_map(|((method, rtol), sample_interval_s, max_time)| {
            let max_time_s = match method {
                Method::Rk4 { step_s } => max_time.min(2e4 * step_s),
                Method::DormandPrince45 | Method::DormandPrince853 => max_time,
            };
            let sample_interval_s = sample_interval_s.map(|dt| dt.max(max_time_s / MAX_SAMPLES));
            Options { method, rtol, max_time_s, sample_interval_s, ..Options::default() }
        })
}

/// DP45 options tight enough for the Δv checks (rtol 1e-10–1e-8), with a
/// time limit of 10 s–2e4 s (these flights are flown at up to rtol 1e-12).
fn tight_options() -> impl Strategy<Value = Options> {
    (log_range(1e-10, 1e-8), prop::option::of(0.5f64..=10.0), log_range(10.0, 2e4)).prop_map(
        |(rtol, sample_interval_s, max_time_s)| Options {
            method: Method::DormandPrince45,
            rtol,
            max_time_s,
            sample_interval_s: sample_interval_s.map(|dt| dt.max(max_time_s / MAX_SAMPLES)),
            ..Options::default()
        },
    )
}

#[derive(Debug, Clone)]
struct Case {
    vehicle: Vehicle,
    mission: Mission,
    options: Options,
}

fn case() -> impl Strategy<Value = Case> {
    (vehicle(), mission(), options()).prop_map(|(vehicle, mission, options)| make_case(vehicle, mission, options))
}

fn tight_case() -> impl Strategy<Value = Case> {
    (vehicle(), mission(), tight_options()).prop_map(|(vehicle, mission, options)| make_case(vehicle, mission, options))
}

fn outcome_label(o: Outcome) -> &'static str {
    match o {
        Outcome::Orbit => "orbit",
        Outcome::Suborbital => "suborbital",
        Outcome::Impact => "impact",
        Outcome::OutOfPropellant => "out-of-propellant",
        Outcome::Escape => "escape",
        Outcome::TimeLimit => "time-limit",
        Outcome::NoLiftOff => "no-lift-off",
    }
}

/// The variant name at the start of a `Debug` rendering (`NonFinite { .. }` → `NonFinite`).
fn variant(debug: &str) -> String {
    debug.chars().take_while(|c| c.is_alphanumeric()).collect()
}

/// A label per error kind (by variant name, so new variants need no change here).
fn error_label(e: &FlightError) -> String {
    match e {
        FlightError::Integrate(i) => format!("error:integrate:{}", variant(&format!("{i:?}"))),
        other => format!("error:{}", variant(&format!("{other:?}"))),
    }
}

/// Simulate a generated case (whose inputs are valid by construction) and
/// tally the outcome; any error is a failure of the property: valid input
/// must fly.
fn fly(c: &Case, tally: &mut Tally) -> Result<Flight, TestCaseError> {
    prop_assert!(c.mission.validate().is_ok(), "generator: invalid mission {:?}", c.mission.validate());
    prop_assert!(c.options.validate().is_ok(), "generator: invalid options {:?}", c.options.validate());
    // What the case covers that found bugs before: a pad at 0 m, a guidance
    // pitched at lift-off.
    let pad0 = c.mission.launch.altitude_m == 0.0;
    match (pad0, pitched_at_lift_off(&c.mission.guidance, c.mission.launch.altitude_m)) {
        (true, true) => tally.note("case:pad at 0 m, pitched at lift-off"),
        (true, false) => tally.note("case:pad at 0 m, vertical at lift-off"),
        (false, true) => tally.note("case:pad above 0 m, pitched at lift-off"),
        (false, false) => {}
    }
    let closed = matches!(c.mission.targeting.upper, Upper::ClosedLoop(_));
    if closed {
        tally.note("case:closed loop");
    }
    match ascent_core::simulate(&c.vehicle, &c.mission, &c.options) {
        Ok(f) => {
            tally.note(outcome_label(f.outcome));
            if closed && f.guidance.is_some() {
                tally.note("case:closed loop engaged");
            }
            Ok(f)
        }
        Err(FlightError::Integrate(e @ IntegrateError::Unstable { .. }))
            if matches!(c.options.method, Method::Rk4 { .. }) =>
        {
            // A designed refusal: the fixed step is too large for the dynamics.
            tally.note("rk4 refused as unstable (case rejected)");
            Err(TestCaseError::reject(format!("{e}")))
        }
        Err(e) => {
            tally.note(error_label(&e));
            Err(TestCaseError::fail(format!("valid input gave an error: {e} ({e:?})")))
        }
    }
}

fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

// ---------------------------------------------------------------------------
// Properties of flights
// ---------------------------------------------------------------------------

/// `simulate` never panics on valid input, and returns `Ok` (an error on
/// valid input — an integration failure or too many events — fails too).
#[test]
fn prop_simulate_never_panics_and_flies_valid_input() {
    run_property("never-panics", 256, case(), |c, tally| fly(&c, tally).map(|_| ()));
}

/// Vertical full thrust per unit mass less the net gravity (gravity less the
/// centrifugal term of the rotating pad) at the first burnout of a flight
/// that never left the pad, m/s²: thrust of the stages ignited at t = 0 at the
/// pad's pressure (capped by the acceleration limit), mass of that event.
fn pad_lift_margin_at_first_burnout(c: &Case, f: &Flight) -> Result<f64, TestCaseError> {
    let b = &c.mission.body;
    let burnout = f.events.iter().find(|e| e.name == "burnout");
    let first_group = || c.vehicle.stages.iter().zip(&f.stages).filter(|(_, r)| r.ignition_t_s == Some(0.0));
    // A flight the time limit stopped on the pad has no burnout: its mass
    // there follows from the first group's propellant and flows.
    let m = match burnout {
        Some(b) => b.mass_kg,
        None => {
            let u = first_group().map(|(s, _)| s.propellant_kg / s.mass_flow()).fold(f64::INFINITY, f64::min);
            let flow: f64 = first_group().map(|(s, _)| s.mass_flow()).sum();
            c.vehicle.lift_off_mass() - flow * u
        }
    };
    let h = c.mission.launch.altitude_m;
    let (p, p_sl) = (b.atmosphere.pressure(h), b.atmosphere.surface_pressure());
    let thrust: f64 = c
        .vehicle
        .stages
        .iter()
        .zip(&f.stages)
        .filter(|(_, r)| r.ignition_t_s == Some(0.0))
        .map(|(s, _)| s.thrust(p, p_sl))
        .sum();
    let accel = match c.mission.throttle.max_acceleration_g {
        Some(a) => (thrust / m).min(a * G0),
        None => thrust / m,
    };
    let r = b.radius_m + h;
    let lat = c.mission.launch.latitude_rad;
    Ok(accel - b.mu_m3_s2 / (r * r) + b.rotation_rate_rad_s.powi(2) * r * lat.cos().powi(2))
}

/// The outcome is consistent with the flight: Orbit ⇒ periapsis above the
/// stable altitude and a closed orbit; NoLiftOff ⇒ no lift-off event, and
/// thrust never exceeded weight on the pad; Impact ⇒ on the ground; Escape ⇒
/// energy ≥ 0; and no flight goes below the ground (beyond the integration
/// tolerance of the position, 1 m + 10·rtol·R for DP45).
#[test]
fn prop_outcome_is_consistent() {
    run_property("outcome-consistent", 192, case(), |c, tally| {
        let f = fly(&c, tally)?;
        outcome_is_consistent(&c, &f)
    });
}

/// The draws of `ASCENT_PROP_SEED=11 ASCENT_PROP_SCALE=40` around the one
/// that found the skimmer (draw 5883: a pitched lift-off that sank 4.3 m
/// under the ground inside one step and flew on; the shrunk case is
/// `regress_a_sample_below_the_ground_before_a_late_impact` in
/// `regressions.rs`). A few flights instead of the 5900 before them.
#[test]
fn prop_outcome_is_consistent_seed_11_draw_5883() {
    run_seeded_draws(11, 5878..5890, case(), |c, tally| {
        let f = fly(&c, tally)?;
        outcome_is_consistent(&c, &f)
    });
}

/// The draws of `ASCENT_PROP_SEED=32 ASCENT_PROP_SCALE=40` around the first
/// that put a flight under the ground with no impact (draw 6825: RK4 at a
/// step longer than the burn, an event located 34 m under the ground and no
/// impact; the shrunk case is `regress_rk4_step_longer_than_the_burn_puts_an_event_under_the_ground`
/// in `regressions.rs`).
#[test]
fn prop_outcome_is_consistent_seed_32_draw_6825() {
    run_seeded_draws(32, 6820..6830, case(), |c, tally| {
        let f = fly(&c, tally)?;
        outcome_is_consistent(&c, &f)
    });
}

/// The checks of `prop_outcome_is_consistent` on one flight.
fn outcome_is_consistent(c: &Case, f: &Flight) -> Result<(), TestCaseError> {
    let stable = c.mission.body.atmosphere.stable_altitude();
    match f.outcome {
        Outcome::Orbit => {
            let o = f.final_orbit.ok_or_else(|| TestCaseError::fail("orbit without a final orbit"))?;
            prop_assert!(
                o.periapsis_altitude_m >= stable,
                "orbit with periapsis {} m below the stable altitude {} m",
                o.periapsis_altitude_m,
                stable
            );
            prop_assert!(o.specific_energy_j_kg < 0.0, "orbit with energy {}", o.specific_energy_j_kg);
        }
        Outcome::NoLiftOff => {
            prop_assert!(!f.events.iter().any(|e| e.name == "lift-off"), "no-lift-off with a lift-off event");
            // "Thrust never exceeded weight on the pad": the lift margin is
            // largest at the lowest pad mass, the first burnout.
            let margin = pad_lift_margin_at_first_burnout(c, f)?;
            prop_assert!(
                margin <= 1e-9,
                "no-lift-off, but on the pad thrust/mass exceeds gravity by {margin} m/s² (at the first burnout)"
            );
        }
        Outcome::Impact => {
            prop_assert!(f.end_altitude_m.abs() < 1.0, "impact at altitude {} m", f.end_altitude_m);
        }
        Outcome::Escape => {
            let o = f.final_orbit.ok_or_else(|| TestCaseError::fail("escape without a final orbit"))?;
            prop_assert!(o.specific_energy_j_kg >= 0.0, "escape with energy {}", o.specific_energy_j_kg);
        }
        Outcome::Suborbital | Outcome::OutOfPropellant | Outcome::TimeLimit => {}
    }
    // Whatever the outcome, the flight never goes below the ground: the
    // impact event ends it there.
    let lowest = f
        .samples
        .iter()
        .map(|s| (s.altitude_m, s.t_s))
        .chain(f.events.iter().map(|e| (e.altitude_m, e.t_s)))
        .chain([(f.end_altitude_m, f.end_t_s)])
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    let allowed = match c.options.method {
        Method::DormandPrince45 | Method::DormandPrince853 => 1.0 + 10.0 * c.options.rtol * c.mission.body.radius_m,
        Method::Rk4 { .. } => 1.0,
    };
    prop_assert!(
        lowest.0 >= -allowed,
        "the vehicle is {} m below the ground at t = {} s (outcome {:?}, allowed {allowed} m)",
        -lowest.0,
        lowest.1,
        f.outcome
    );
    Ok(())
}

fn finite(what: &str, x: f64) -> Result<(), TestCaseError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!("{what} = {x}")))
    }
}

/// No NaN or infinity anywhere except where documented: `pitch_deg` is NaN
/// exactly when the engines are off; apoapsis (and period, semi-major axis)
/// are +inf exactly for open orbits.
#[test]
fn prop_everything_is_finite_except_where_documented() {
    run_property("finite", 192, case(), |c, tally| {
        let f = fly(&c, tally)?;
        finite("end_t_s", f.end_t_s)?;
        finite("end_mass_kg", f.end_mass_kg)?;
        finite("end_altitude_m", f.end_altitude_m)?;
        for (i, s) in f.samples.iter().enumerate() {
            let at = |field: &str| format!("sample {i} (t = {} s, event {:?}) {field}", s.t_s, s.event);
            for (name, x) in [
                ("t_s", s.t_s),
                ("mass_kg", s.mass_kg),
                ("altitude_m", s.altitude_m),
                ("downrange_m", s.downrange_m),
                ("speed_m_s", s.speed_m_s),
                ("surface_speed_m_s", s.surface_speed_m_s),
                ("vertical_speed_m_s", s.vertical_speed_m_s),
                ("flight_path_angle_deg", s.flight_path_angle_deg),
                ("throttle", s.throttle),
                ("thrust_n", s.thrust_n),
                ("drag_n", s.drag_n),
                ("dynamic_pressure_pa", s.dynamic_pressure_pa),
                ("periapsis_altitude_m", s.periapsis_altitude_m),
                ("dv_ideal_m_s", s.dv_ideal_m_s),
                ("loss_gravity_m_s", s.loss_gravity_m_s),
                ("loss_drag_m_s", s.loss_drag_m_s),
                ("loss_steering_m_s", s.loss_steering_m_s),
                ("x_m", s.x_m),
                ("y_m", s.y_m),
                ("z_m", s.z_m),
                ("vx_m_s", s.vx_m_s),
                ("vy_m_s", s.vy_m_s),
                ("vz_m_s", s.vz_m_s),
            ] {
                finite(&at(name), x)?;
            }
            finite(&at("acceleration_g"), s.acceleration_g)?;
            prop_assert!(s.mass_kg > 0.0, "{} = {}", at("mass_kg"), s.mass_kg);
            // pitch: NaN exactly when there is no thrust.
            if s.thrust_n > 0.0 {
                finite(&at("pitch_deg (engines on)"), s.pitch_deg)?;
            } else {
                prop_assert!(s.pitch_deg.is_nan(), "{} = {} with no thrust", at("pitch_deg"), s.pitch_deg);
            }
            // apoapsis: finite, or +inf for an open orbit.
            let energy = 0.5 * (s.vx_m_s.powi(2) + s.vy_m_s.powi(2) + s.vz_m_s.powi(2))
                - c.mission.body.mu_m3_s2 / (s.x_m.powi(2) + s.y_m.powi(2) + s.z_m.powi(2)).sqrt();
            if s.apoapsis_altitude_m.is_infinite() {
                prop_assert!(
                    s.apoapsis_altitude_m > 0.0 && energy >= 0.0,
                    "{} = {} on a closed orbit (energy {energy})",
                    at("apoapsis_altitude_m"),
                    s.apoapsis_altitude_m
                );
            } else {
                finite(&at("apoapsis_altitude_m"), s.apoapsis_altitude_m)?;
            }
            prop_assert!((0.0..=1.0).contains(&s.throttle), "{} = {}", at("throttle"), s.throttle);
        }
        for (i, e) in f.events.iter().enumerate() {
            let at = |field: &str| format!("event {i} '{}' {field}", e.name);
            finite(&at("t_s"), e.t_s)?;
            finite(&at("altitude_m"), e.altitude_m)?;
            finite(&at("speed_m_s"), e.speed_m_s)?;
            finite(&at("mass_kg"), e.mass_kg)?;
        }
        for s in &f.stages {
            finite(&format!("stage {} propellant_left_kg", s.name), s.propellant_left_kg)?;
            for (name, t) in
                [("ignition", s.ignition_t_s), ("burnout", s.burnout_t_s), ("separation", s.separation_t_s)]
            {
                if let Some(t) = t {
                    finite(&format!("stage {} {name}_t_s", s.name), t)?;
                }
            }
        }
        let dv = &f.delta_v;
        for (name, x) in [
            ("ideal_m_s", dv.ideal_m_s),
            ("gravity_loss_m_s", dv.gravity_loss_m_s),
            ("drag_loss_m_s", dv.drag_loss_m_s),
            ("steering_loss_m_s", dv.steering_loss_m_s),
            ("speed_change_m_s", dv.speed_change_m_s),
            ("residual_m_s", dv.residual_m_s),
        ] {
            finite(&format!("delta_v.{name}"), x)?;
        }
        if let Some(o) = &f.final_orbit {
            finite("final_orbit.periapsis_altitude_m", o.periapsis_altitude_m)?;
            finite("final_orbit.eccentricity", o.eccentricity)?;
            finite("final_orbit.inclination_deg", o.inclination_deg)?;
            finite("final_orbit.specific_energy_j_kg", o.specific_energy_j_kg)?;
            if o.specific_energy_j_kg < 0.0 {
                finite("final_orbit.apoapsis_altitude_m (closed)", o.apoapsis_altitude_m)?;
                finite("final_orbit.period_s (closed)", o.period_s)?;
                finite("final_orbit.semi_major_axis_m (closed)", o.semi_major_axis_m)?;
            } else {
                prop_assert!(!o.apoapsis_altitude_m.is_nan() && !o.semi_major_axis_m.is_nan() && !o.period_s.is_nan());
            }
        }
        if let Some(q) = &f.max_q {
            for (name, x) in [("t_s", q.t_s), ("q_pa", q.q_pa), ("altitude_m", q.altitude_m)] {
                finite(&format!("max_q.{name}"), x)?;
            }
        }
        if let Some(cut) = &f.cutoff {
            finite("cutoff.t_s", cut.t_s)?;
            finite("cutoff.altitude_m", cut.altitude_m)?;
            finite("cutoff.speed_m_s", cut.speed_m_s)?;
            prop_assert!(!cut.keplerian_apoapsis_altitude_m.is_nan(), "cutoff.keplerian_apoapsis NaN");
            finite("cutoff.flat_field_apoapsis_altitude_m", cut.flat_field_apoapsis_altitude_m)?;
        }
        if let Some(circ) = &f.circularisation {
            finite("circularisation.apoapsis_altitude_m", circ.apoapsis_altitude_m)?;
            finite("circularisation.impulsive_dv_m_s", circ.impulsive_dv_m_s)?;
            finite("circularisation.planned_start_t_s", circ.planned_start_t_s)?;
            // impulsive_burn_time_s is NaN when the propellant left is not enough (flight.rs).
            if circ.impulsive_burn_time_s.is_nan() {
                tally.note("note:circularisation burn time NaN (not enough propellant)");
            }
        }
        Ok(())
    });
}

/// Time never goes backwards and stays within [0, max_time_s].
#[test]
fn prop_time_is_monotone_and_bounded() {
    run_property("time", 192, case(), |c, tally| {
        let f = fly(&c, tally)?;
        let t_max = c.options.max_time_s;
        prop_assert!((0.0..=t_max).contains(&f.end_t_s), "end_t_s {} outside [0, {t_max}]", f.end_t_s);
        for w in f.samples.windows(2) {
            prop_assert!(
                w[1].t_s >= w[0].t_s,
                "samples go back in time: {} ({:?}) then {} ({:?})",
                w[0].t_s,
                w[0].event,
                w[1].t_s,
                w[1].event
            );
        }
        for w in f.events.windows(2) {
            prop_assert!(
                w[1].t_s >= w[0].t_s,
                "events go back in time: {} '{}' then {} '{}'",
                w[0].t_s,
                w[0].name,
                w[1].t_s,
                w[1].name
            );
        }
        for s in &f.samples {
            prop_assert!((0.0..=t_max).contains(&s.t_s), "sample at {} s outside [0, {t_max}]", s.t_s);
            prop_assert!(s.t_s <= f.end_t_s, "sample at {} s after the end {} s", s.t_s, f.end_t_s);
        }
        for e in &f.events {
            prop_assert!((0.0..=t_max).contains(&e.t_s), "event '{}' at {} s outside [0, {t_max}]", e.name, e.t_s);
        }
        if let Some(last) = f.samples.last() {
            prop_assert_eq!(last.t_s, f.end_t_s, "the last sample is not at the end");
        }
        Ok(())
    });
}

/// Mass bookkeeping is exact: the end mass is the payload plus every stage
/// still attached (dry + propellant left) to 1e-12; propellant left is within
/// [0, loaded]; mass never rises, in samples or in events.
#[test]
fn prop_mass_bookkeeping_is_exact() {
    run_property("mass", 192, case(), |c, tally| {
        let f = fly(&c, tally)?;
        let v = &c.vehicle;
        prop_assert_eq!(f.stages.len(), v.stages.len());
        let attached: f64 = v
            .stages
            .iter()
            .zip(&f.stages)
            .filter(|(_, r)| r.separation_t_s.is_none())
            .map(|(s, r)| s.dry_mass_kg + r.propellant_left_kg)
            .sum();
        let expected = v.payload_kg + attached;
        prop_assert!(
            rel_diff(f.end_mass_kg, expected) <= 1e-12,
            "end mass {} kg, payload + attached stages {} kg (rel. diff {:e})",
            f.end_mass_kg,
            expected,
            rel_diff(f.end_mass_kg, expected)
        );
        for (s, r) in v.stages.iter().zip(&f.stages) {
            prop_assert_eq!(r.propellant_loaded_kg, s.propellant_kg);
            prop_assert!(
                r.propellant_left_kg >= 0.0 && r.propellant_left_kg <= r.propellant_loaded_kg,
                "stage {}: propellant left {} of {} kg",
                r.name,
                r.propellant_left_kg,
                r.propellant_loaded_kg
            );
        }
        let m0 = v.lift_off_mass();
        // At full throttle u = ∫throttle dt is exact (every stage of the
        // integrator sees throttle 1), so mass falls to rounding. With a
        // throttle limit, u carries integration error (DP45 tolerance
        // rtol·(100 s + |u|), |u| ≤ the flight time; DP45 has a negative
        // weight), and the mass m₀ − ṁ·u may rise by ṁ times that: allowed,
        // up to ten times, and counted.
        let limited =
            c.mission.throttle.max_acceleration_g.is_some() || c.mission.throttle.max_dynamic_pressure_pa.is_some();
        let max_flow = v
            .burn_groups()
            .into_iter()
            .map(|g| v.stages[g].iter().map(Stage::mass_flow).sum::<f64>())
            .fold(0.0, f64::max);
        let u_tolerance = match c.options.method {
            Method::DormandPrince45 | Method::DormandPrince853 => c.options.rtol * (100.0 + f.end_t_s),
            // No tolerance: at most one step's flow.
            Method::Rk4 { step_s } => 0.1 * step_s,
        };
        let rounding = 1e-12 * m0;
        let slack = if limited { rounding + 10.0 * max_flow * u_tolerance } else { rounding };
        let rises = f.samples.windows(2).filter(|w| w[1].mass_kg > w[0].mass_kg + rounding).count();
        if rises > 0 {
            tally.note("note:mass rose within the tolerance of u (throttle limited)");
        }
        for w in f.samples.windows(2) {
            prop_assert!(
                w[1].mass_kg <= w[0].mass_kg + slack,
                "sample mass rises from {} kg (t = {} s, {:?}) to {} kg (t = {} s, {:?})",
                w[0].mass_kg,
                w[0].t_s,
                w[0].event,
                w[1].mass_kg,
                w[1].t_s,
                w[1].event
            );
        }
        for w in f.events.windows(2) {
            prop_assert!(
                w[1].mass_kg <= w[0].mass_kg + slack,
                "event mass rises from {} kg ('{}' at {} s) to {} kg ('{}' at {} s)",
                w[0].mass_kg,
                w[0].name,
                w[0].t_s,
                w[1].mass_kg,
                w[1].name,
                w[1].t_s
            );
        }
        if let Some(first) = f.samples.first() {
            prop_assert!(rel_diff(first.mass_kg, m0) <= 1e-12, "first sample mass {} vs {m0}", first.mass_kg);
        }
        if let Some(last) = f.samples.last() {
            prop_assert!(
                rel_diff(last.mass_kg, f.end_mass_kg) <= 1e-12,
                "last sample mass {} vs end mass {}",
                last.mass_kg,
                f.end_mass_kg
            );
        }
        prop_assert!(f.end_mass_kg <= m0 * (1.0 + 1e-12) && f.end_mass_kg >= v.payload_kg);
        Ok(())
    });
}

/// The Δv identity ideal = speed change + gravity + drag + steering losses
/// holds to the integration error allowed at rtol ≤ 1e-8: the
/// specification's 1e-6·max(1, ideal) plus the bound of
/// [`dv_identity_tolerance`] (derived there from the step-size control).
///
/// (Was ignored with the bound 1e-6·max(1, ideal) alone, which no tolerance
/// can meet on a hop that spends a tiny part of the vehicle's Δv: one
/// step's absolute tolerance on the Δv integrals, rtol × the velocity
/// scale, is 2.4e-5 m/s at rtol 1e-8 on Kerbin, above 1e-6 m/s; see
/// `regress_dv_identity_bound_on_a_hop_that_uses_little_of_the_vehicles_dv`.
/// Measured on these 128 cases: at most 2.2·rtol·v_circ per step, 9 times
/// below the derived bound.)
#[test]
fn prop_delta_v_identity_at_tight_tolerance() {
    run_property("dv-identity", 128, tight_case(), |c, tally| {
        let f = fly(&c, tally)?;
        let dv = &f.delta_v;
        let bound = 1e-6 * dv.ideal_m_s.max(1.0) + dv_identity_tolerance(&c.mission.body, c.options.rtol, &f);
        prop_assert!(
            dv.residual_m_s.abs() <= bound,
            "residual {:e} m/s exceeds {:e} (ideal {} m/s, rtol {:e}, outcome {:?})",
            dv.residual_m_s,
            bound,
            dv.ideal_m_s,
            c.options.rtol,
            f.outcome
        );
        Ok(())
    });
}

/// The integration error the Δv identity may show, m/s. Each accepted step
/// of the adaptive methods keeps the RMS over the 11 state components of
/// e_i / (atol_i + rtol·|y_i|) at most 1, so one component's local error is
/// at most √11 of its tolerance; the velocity and Δv components have atol
/// ≤ rtol·v_circ (the flight scales them by the smaller of the surface
/// circular speed and the vehicle's Δv) and |y| ≤ 2·ideal (a loss or the
/// speed, which includes the pad's rotation below v_circ). The residual sums
/// four integrals and |v| (3 components, √3): per step at most
/// (4 + √3)·√11·rtol·(v_circ + 2·ideal). The integrals are quadratures (no
/// feedback), so local errors add: times the accepted steps, plus one per
/// recorded event for the state interpolated there.
fn dv_identity_tolerance(body: &Body, rtol: f64, f: &Flight) -> f64 {
    let v_circ = (body.mu_m3_s2 / body.radius_m).sqrt();
    let per_step = (4.0 + 3f64.sqrt()) * 11f64.sqrt() * rtol * (v_circ + 2.0 * f.delta_v.ideal_m_s);
    per_step * (f.solver.accepted_steps + f.events.len() as u64) as f64
}

/// The Δv residual is integration error and nothing else: flown again at a
/// hundredth of the tolerance (1e-12–1e-10), the residual falls at least
/// tenfold or below a floor (1e-6·max(1, ideal) + 1e-5 m/s, see below),
/// whenever both flights pass the same events (a different event sequence is
/// a different flight). Ideal Δv and steering loss are never negative.
#[test]
fn prop_delta_v_residual_is_integration_error() {
    run_property("dv-residual-converges", 64, tight_case(), |c, tally| {
        // (No telemetry: the budget is all this property needs.)
        let c = Case { options: Options { sample_interval_s: None, ..c.options }, ..c };
        let coarse = fly(&c, tally)?;
        let fine_options = Options { rtol: c.options.rtol / 100.0, ..c.options };
        let fine_case = Case { options: fine_options, ..c.clone() };
        let fine = fly(&fine_case, tally)?;
        let (a, b) = (&coarse.delta_v, &fine.delta_v);
        // Floor: the spec's 1e-6 relative, plus 1e-5 m/s for the speed floor of
        // the right-hand side: below |v| = MIN_SPEED_M_S (1e-6 m/s) the
        // losses are taken along the thrust (or up) instead of v̂, which costs
        // up to about 2e-6 m/s each time the speed passes through zero (a
        // radial up-and-down flight), whatever the tolerance.
        let floor = 1e-6 * b.ideal_m_s.max(1.0) + 1e-5;
        // (The drag loss may be negative: on a rotating body the co-rotating
        // air can push along the inertial velocity.)
        prop_assert!(a.ideal_m_s >= 0.0, "ideal dv {}", a.ideal_m_s);
        prop_assert!(a.steering_loss_m_s >= -floor, "steering loss {}", a.steering_loss_m_s);
        let same = coarse.events.len() == fine.events.len()
            && coarse.events.iter().zip(&fine.events).all(|(x, y)| x.name == y.name && x.stage == y.stage);
        if !same {
            tally.note("dv:event sequences differ, not compared");
            return Ok(());
        }
        if a.residual_m_s.abs() > floor {
            tally.note("dv:coarse residual above 1e-6 relative");
        }
        prop_assert!(
            b.residual_m_s.abs() <= (0.1 * a.residual_m_s.abs()).max(floor),
            "residual {:e} m/s at rtol {:e} but {:e} m/s at rtol {:e} (ideal {} m/s)",
            a.residual_m_s,
            c.options.rtol,
            b.residual_m_s,
            fine_case.options.rtol,
            b.ideal_m_s
        );
        Ok(())
    });
}

/// The ideal Δv cannot exceed what Tsiolkovsky allows with the vacuum exhaust
/// velocity for the propellant actually burnt.
///
/// Why this is a bound: with every burning engine at the same throttle τ,
/// T = τ·Σṁᵢ·v_e,i(p) ≤ τ·Σṁᵢ·v_vac,i (v_e falls linearly from v_vac as the
/// pressure rises, and is clamped at 0) while dm/dt = −τ·Σṁᵢ, so
/// dΔv_ideal = T/m dt ≤ v̄_vac·(−dm/m) with v̄_vac the mass-flow-weighted
/// vacuum exhaust velocity of the burning stages, which is at most the
/// largest stage value among them. Between two consecutive recorded events
/// at different times the burning set is fixed and the mass changes only by
/// burning (separations happen at event instants), so
/// ideal ≤ Σ_intervals max_{burning stages} v̄_vac·ln(m_before/m_after).
/// Asserted at rtol ≤ 1e-8 with a margin for integration error: 1e-6
/// relative, 1000 × the absolute tolerance of the Δv integral, and with a
/// throttle limit the error of u at the lowest mass (see below).
#[test]
fn prop_ideal_delta_v_within_tsiolkovsky_vacuum_bound() {
    let seed: u64 = std::env::var("ASCENT_PROP_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    ideal_delta_v_within_tsiolkovsky_vacuum_bound(seed);
}

fn ideal_delta_v_within_tsiolkovsky_vacuum_bound(seed: u64) {
    run_property_seeded("dv-tsiolkovsky", 128, seed, tight_case(), |c, tally| {
        let f = fly(&c, tally)?;
        let v = &c.vehicle;
        let stage_vvac: Vec<f64> = v
            .stages
            .iter()
            .map(|s| {
                s.engines.iter().map(|e| e.total_mass_flow() * e.exhaust_velocity_vac_m_s).sum::<f64>() / s.mass_flow()
            })
            .collect();
        // Timeline: (t, mass) at every event, then the end.
        let mut points: Vec<(f64, f64)> = f.events.iter().map(|e| (e.t_s, e.mass_kg)).collect();
        points.push((f.end_t_s, f.end_mass_kg));
        let mut bound = 0.0;
        for w in points.windows(2) {
            let ((ta, ma), (tb, mb)) = (w[0], w[1]);
            if tb <= ta || mb >= ma {
                continue;
            }
            let ve = v
                .stages
                .iter()
                .zip(&f.stages)
                .zip(&stage_vvac)
                .filter(|((_, r), _)| {
                    r.ignition_t_s.is_some_and(|t| t <= ta)
                        && r.burnout_t_s.is_none_or(|t| t >= tb)
                        && r.separation_t_s.is_none_or(|t| t >= tb)
                })
                .map(|(_, &ve)| ve)
                .fold(0.0, f64::max);
            prop_assert!(ve > 0.0, "mass fell from {ma} to {mb} kg over [{ta}, {tb}] s with no stage burning");
            bound += ve * (ma / mb).ln();
        }
        // With a throttle limit the burnout time carries the integration
        // error of u (tolerance rtol·(100 s + |u|)), which shifts the ideal Δv
        // by v_vac·ṁ·δu/m at the lowest mass: allowed, ten times over.
        let limited =
            c.mission.throttle.max_acceleration_g.is_some() || c.mission.throttle.max_dynamic_pressure_pa.is_some();
        let u_slack = if limited {
            let flow = v.stages.iter().map(Stage::mass_flow).sum::<f64>();
            let vmax = stage_vvac.iter().copied().fold(0.0, f64::max);
            let m_min = points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            10.0 * vmax * flow * c.options.rtol * (100.0 + f.end_t_s) / m_min
        } else {
            0.0
        };
        // Integration error of the ideal-Δv integral itself: its absolute
        // tolerance is rtol·v_circ(surface) per step, and the DP45 error
        // estimate is loose on the first long steps (100 s steps on a 12 s
        // pad burn overshoot by 6 atol at rtol 1e-8): allowed, 1000 times.
        let body = &c.mission.body;
        let atol_dv = c.options.rtol * (body.mu_m3_s2 / body.radius_m).sqrt();
        let ideal = f.delta_v.ideal_m_s;
        prop_assert!(
            ideal <= bound * (1.0 + 1e-6) + 1e3 * atol_dv + u_slack,
            "ideal dv {ideal} m/s exceeds the vacuum Tsiolkovsky bound {bound} m/s (excess {:e}, outcome {:?})",
            ideal - bound,
            f.outcome
        );
        Ok(())
    });
}

// ---------------------------------------------------------------------------
// Properties of the file loader
// ---------------------------------------------------------------------------

const REFERENCE_TOML: &str = include_str!("data/reference-flight.toml");

/// Load `text`; if it loads, fly it with a bounded time limit. Neither may
/// panic (the runner turns a panic into a failure with the shrunk input).
fn load_and_fly(text: &str, tally: &mut Tally) {
    match ascent_core::load_str(text) {
        Err(_) => tally.note("load:error"),
        Ok(f) => {
            tally.note("load:ok");
            let o = Options { max_time_s: 2e4, ..Options::default() };
            match ascent_core::simulate(&f.vehicle, &f.mission, &o) {
                Ok(fl) => tally.note(format!("fly:{}", outcome_label(fl.outcome))),
                Err(e) => tally.note(format!("fly:{}", error_label(&e))),
            }
        }
    }
}

/// Random text never panics the loader (nor a flight of what it loads).
#[test]
fn prop_load_str_random_text_never_panics() {
    let text = prop_oneof![
        any::<String>(),
        prop::collection::vec(any::<u8>(), 0..512).prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        // TOML-shaped noise: headers, keys, numbers, inline tables, arrays.
        concat!(
            "((\\[\\[?(aero|payload|stage|mission|body)\\]?\\]|",
            "[a-z_]{1,16} ?= ?(-?[0-9]{1,6}(\\.[0-9]{0,4})?(e-?[0-9]{1,3})?|nan|inf|-inf|true|false|",
            "\"[a-z-]{0,12}\"|\\{ ?[a-z_]{1,12} ?= ?[0-9.e+-]{1,8} ?\\}|\\[\\[[0-9, .-]{0,20}\\]\\]))\n){0,24}",
        ),
    ];
    run_property("load-random", 256, text, |s, tally| {
        load_and_fly(&s, tally);
        Ok(())
    });
}

/// One edit of a vehicle file.
#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    SetNumber(usize, f64),
    DuplicateTable(usize),
    InsertKey(usize, String, String),
}

fn edit() -> impl Strategy<Value = Edit> {
    let number = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e300),
        Just(-1.0),
        any::<f64>(),
        -1e6f64..1e6,
        log_range(1e-12, 1e12),
    ];
    let key = prop_oneof![
        Just("burns_with_next".to_string()),
        Just("propellant_kg".to_string()),
        Just("wet_mass_kg".to_string()),
        Just("count".to_string()),
        Just("altitude_m".to_string()),
        Just("periapsis_m".to_string()),
        Just("rotation".to_string()),
        Just("drag".to_string()),
        Just("cutoff".to_string()),
        Just("body".to_string()),
        Just("throttle".to_string()),
        Just("guidance".to_string()),
        "[a-z_]{1,12}",
    ];
    let value = prop_oneof![
        Just("true".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e400".to_string()),
        Just("\"flat-field\"".to_string()),
        Just("\"earth\"".to_string()),
        Just("{ max_acceleration_g = 0.001, max_dynamic_pressure_pa = 1e-9 }".to_string()),
        Just("{ program = \"gravity-turn\", kick_altitude_m = 1e9, kick_angle_deg = 89.999 }".to_string()),
        Just("{ program = \"pitch-table\", by = \"altitude\", points = [[0, -90], [1e-9, 90]] }".to_string()),
        Just("{ program = \"exponential\", tau_s = 1e-300 }".to_string()),
        Just("{ apoapsis_m = 1e11, periapsis_m = 1e-300 }".to_string()),
        Just("{ latitude_deg = 90, altitude_m = 1e9, azimuth_deg = -1e300 }".to_string()),
        Just("[{ count = 10000, thrust_vac_n = 1e300, isp_sl_s = 1e-300, isp_vac_s = 1e300 }]".to_string()),
        (-1e12f64..1e12).prop_map(|x| format!("{x:e}")),
        (-100i64..100_000).prop_map(|x| x.to_string()),
        "\"[a-z -]{0,10}\"",
    ];
    prop_oneof![
        1 => any::<usize>().prop_map(Edit::DeleteLine),
        3 => (any::<usize>(), number).prop_map(|(i, x)| Edit::SetNumber(i, x)),
        1 => any::<usize>().prop_map(Edit::DuplicateTable),
        2 => (any::<usize>(), key, value).prop_map(|(i, k, v)| Edit::InsertKey(i, k, v)),
    ]
}

/// Byte ranges of the numbers in `text` (runs of number characters that
/// parse as f64 and hold a digit).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let is_num = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-' | b'_');
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if is_num(b[i]) && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let mut j = i;
            while j < b.len() && is_num(b[j]) {
                j += 1;
            }
            let tok = &text[i..j];
            let boundary = j == b.len() || !(b[j].is_ascii_alphanumeric());
            if boundary && tok.bytes().any(|c| c.is_ascii_digit()) && tok.replace('_', "").parse::<f64>().is_ok() {
                spans.push((i, j));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

/// A number as TOML writes it (nan, inf, -inf, or an exponent form).
fn toml_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:e}")
    }
}

/// Index `raw` into a collection of `len` (> 0) items.
fn pick(raw: usize, len: usize) -> usize {
    raw % len
}

fn apply(text: &str, e: &Edit) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match e {
        Edit::DeleteLine(i) if !lines.is_empty() => {
            let k = pick(*i, lines.len());
            lines.iter().enumerate().filter(|&(j, _)| j != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n")
        }
        Edit::SetNumber(i, x) => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (a, b) = spans[pick(*i, spans.len())];
            format!("{}{}{}", &text[..a], toml_number(*x), &text[b..])
        }
        Edit::DuplicateTable(i) => {
            let headers: Vec<usize> = (0..lines.len()).filter(|&j| lines[j].trim_start().starts_with('[')).collect();
            if headers.is_empty() {
                return text.to_string();
            }
            let h = pick(*i, headers.len());
            let start = headers[h];
            let end = headers.get(h + 1).copied().unwrap_or(lines.len());
            let mut out: Vec<&str> = lines.clone();
            out.extend_from_slice(&lines[start..end]);
            out.join("\n")
        }
        Edit::InsertKey(i, k, v) => {
            let at = pick(*i, lines.len() + 1);
            let kv = format!("{k} = {v}");
            let mut out: Vec<&str> = lines.clone();
            out.insert(at, &kv);
            out.join("\n")
        }
        Edit::DeleteLine(_) => text.to_string(),
    }
}

/// Mutated versions of the embedded Z-MAP (and the reference flight file)
/// never panic the loader, nor a 2e4 s flight of what loads.
#[test]
fn prop_load_str_mutated_vehicle_files_never_panic() {
    let mutated = (prop::bool::weighted(0.75), prop::collection::vec(edit(), 1..=4));
    run_property("load-mutated", 256, mutated, |(zmap, edits), tally| {
        let mut text = if zmap { ascent_core::ZMAP_TOML } else { REFERENCE_TOML }.to_string();
        for e in &edits {
            text = apply(&text, e);
        }
        load_and_fly(&text, tally);
        Ok(())
    });
}

#[test]
fn mutation_helpers_find_numbers_and_edit() {
    let spans = number_spans("a = 1.5\nb = -2e3 # x9 c\nc = [[0, 90], [30, 70]]\nname = \"v2\"\n");
    assert_eq!(spans.len(), 6, "{spans:?}");
    let t = apply("x = 1.0\n", &Edit::SetNumber(0, f64::NAN));
    assert_eq!(t, "x = nan\n");
    assert!(ascent_core::load_str(ascent_core::ZMAP_TOML).is_ok());
    assert!(ascent_core::load_str(REFERENCE_TOML).is_ok());
}

/// Fixed (was: with this seed the Tsiolkovsky-bound property drew a valid
/// flight that stopped with `StepSizeUnderflow` at t ≈ 36.86 s, found when
/// the properties moved to a fixed seed and present before the
/// restructuring (6133791): a throttle-limit kink located a few ulps past a
/// step's start was redone into a step shorter than t's resolution. Such a
/// kink is now taken inside the step, see
/// `regress_a_kink_a_few_ulps_past_the_step_start_is_not_redone_into_an_underflow`
/// in `regressions.rs`.) The seed's 128 cases, run on every test command.
#[test]
fn dv_tsiolkovsky_seed_that_underflowed_a_step() {
    ideal_delta_v_within_tsiolkovsky_vacuum_bound(0x6173_6365_6e74);
}
