//! The batch API (`studies::batch`): rows independent of the thread count
//! and of the range split, each row the flight `ascent_core::simulate_with` flies
//! on a freshly edited copy, field paths in the keys' units, invalid variants
//! as rows, the counter-based stream, shards and the dispersions file.

use ascent_core::Discard;
use ascent_core::Options;
use ascent_core::VehicleFile;
use ascent_core::{
    batch, batch::Axis, batch::FieldPath, batch::FlightNumbers, batch::Grid, batch::MonteCarlo, batch::RowOutcome,
    batch::Variants,
};
use std::ops::ControlFlow;

fn zmap() -> VehicleFile {
    ascent_core::load_str(ascent_core::ZMAP_TOML).unwrap()
}

/// Every row of `range`, owned: (index, inputs, outcome, numbers).
type Row = (u64, Vec<f64>, RowOutcome, Option<FlightNumbers>);

fn collect(z: &VehicleFile, v: &dyn Variants, range: std::ops::Range<u64>, threads: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    let n = batch::run(&z.vehicle, &z.mission, &Options::default(), v, range.clone(), threads, &mut |r| {
        rows.push((r.index, r.inputs.to_vec(), r.outcome.clone(), r.numbers));
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(n, range.end - range.start);
    rows
}

fn path(z: &VehicleFile, p: &str) -> FieldPath {
    FieldPath::resolve(p, &z.vehicle, &z.mission).unwrap()
}

fn grid(z: &VehicleFile) -> Grid {
    Grid::new(
        vec![path(z, "stage.core.propellant_kg"), path(z, "mission.guidance.tau_s"), path(z, "payload.mass_kg")],
        vec![
            Axis { start: 3000.0, stop: 4200.0, n: 3 },
            Axis { start: 120.0, stop: 220.0, n: 3 },
            Axis { start: -100.0, stop: 2400.0, n: 3 },
        ],
    )
    .unwrap()
}

#[test]
fn rows_do_not_depend_on_threads_or_on_how_the_range_is_split() {
    let z = zmap();
    let g = grid(&z);
    assert_eq!(g.len(), 27);
    let one = collect(&z, &g, 0..27, 1);
    let three = collect(&z, &g, 0..27, 3);
    assert_eq!(one, three);
    let mut split = collect(&z, &g, 0..10, 2);
    split.extend(collect(&z, &g, 10..27, 2));
    assert_eq!(one, split);
    assert!(one.iter().enumerate().all(|(i, r)| r.0 == i as u64));
}

#[test]
fn each_row_is_the_flight_of_a_freshly_edited_vehicle() {
    // The worker's copy is rewritten flight after flight: every row must be
    // what a fresh copy with just that variant's values flies.
    let z = zmap();
    let g = grid(&z);
    let rows = collect(&z, &g, 0..27, 2);
    let mut invalid = 0;
    for (i, inputs, outcome, numbers) in &rows {
        let mut v = z.vehicle.clone();
        v.stages[1].propellant_kg = inputs[0];
        v.payload_kg = inputs[2];
        let mut m = z.mission.clone();
        m.guidance = ascent_core::Guidance::Exponential(ascent_core::Exponential { tau_s: inputs[1] });
        let options = Options { sample_interval_s: None, ..Options::default() };
        match ascent_core::simulate_with(&v, &m, &options, &mut Discard) {
            Ok(f) => {
                assert_eq!(*outcome, RowOutcome::Flown(f.outcome), "row {i}");
                assert_eq!(*numbers, Some(FlightNumbers::of(&f)), "row {i}");
            }
            Err(e) => {
                invalid += 1;
                assert_eq!(outcome.name(), "invalid", "row {i}");
                assert!(outcome.reason().unwrap().contains("mass_kg = -100"), "{e}");
                assert_eq!(*numbers, None);
            }
        }
    }
    assert_eq!(invalid, 9, "a payload of -100 kg is invalid in a third of the grid");
    // The sweep reaches several outcomes, so the comparison above means something.
    let names: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.2.name()).collect();
    assert!(names.len() >= 3, "{names:?}");
}

#[test]
fn field_paths_are_in_the_keys_units_and_name_stages_by_index_or_name() {
    let z = zmap();
    let (mut v, mut m) = (z.vehicle.clone(), z.mission.clone());
    let by_name = path(&z, "stage.upper.engines[0].isp_vac_s");
    let by_index = path(&z, "stage[2].engines[0].isp_vac_s");
    assert!((by_name.get(&v, &m) - 3383.3 / 9.80665).abs() < 1e-9);
    by_index.set(&mut v, &mut m, &z.mission, 350.0);
    assert!((v.stages[2].engines[0].exhaust_velocity_vac_m_s - 350.0 * 9.80665).abs() < 1e-9);
    assert!((by_name.get(&v, &m) - 350.0).abs() < 1e-12);
    let lat = path(&z, "mission.launch.latitude_deg");
    lat.set(&mut v, &mut m, &z.mission, 28.5);
    assert!((m.launch.latitude_rad - 28.5f64.to_radians()).abs() < 1e-15);
    let thrust = path(&z, "stage[1].engines[0].thrust_vac_n");
    thrust.set(&mut v, &mut m, &z.mission, 200_000.0);
    let e = v.stages[1].engines[0];
    assert!((e.mass_flow_kg_s * e.exhaust_velocity_vac_m_s - 200_000.0).abs() < 1e-6);
    let alt = path(&z, "mission.target.altitude_m");
    alt.set(&mut v, &mut m, &z.mission, 120e3);
    assert_eq!((m.target.apoapsis_altitude_m, m.target.periapsis_altitude_m), (120e3, 120e3));

    let err = |p: &str| FieldPath::resolve(p, &z.vehicle, &z.mission).unwrap_err().to_string();
    assert!(err("stage[4].dry_mass_kg").contains("the vehicle has 4 stages"));
    assert!(err("stage.core.mass").contains("no numeric field `mass`"));
    assert!(err("aero.cd").contains("unknown field"));
    // An airless body has no density to disperse.
    let mut airless = z.mission.clone();
    airless.body.atmosphere = ascent_core::Atmosphere::Vacuum;
    let e = FieldPath::resolve("body.atmosphere.density_factor", &z.vehicle, &airless).unwrap_err();
    assert!(e.to_string().contains("has no atmosphere"), "{e}");
    assert!(err("mission.throttle.max_acceleration_g").contains("sets no throttle.max_acceleration_g"));
}

#[test]
fn the_density_factor_multiplies_the_base_density() {
    let z = zmap();
    let mut m0 = z.mission.clone();
    m0.body = ascent_core::Body::preset("kerbin").unwrap();
    let f = FieldPath::resolve("body.atmosphere.density_factor", &z.vehicle, &m0).unwrap();
    let (mut v, mut m) = (z.vehicle.clone(), m0.clone());
    f.set(&mut v, &mut m, &m0, 1.1);
    f.set(&mut v, &mut m, &m0, 1.2);
    let rho = |m: &ascent_core::Mission| m.body.atmosphere.density(0.0);
    assert!((rho(&m) / rho(&m0) - 1.2).abs() < 1e-12, "a factor of the base, not compounded");
}

#[test]
fn the_stream_is_counter_based_and_uniform() {
    // Any (seed, index, draw) is made alone, and changing one counter changes it.
    let u = batch::uniform(7, 123, 2, 0);
    assert_eq!(u, batch::uniform(7, 123, 2, 0));
    for other in [batch::uniform(8, 123, 2, 0), batch::uniform(7, 124, 2, 0), batch::uniform(7, 123, 3, 0)] {
        assert_ne!(u, other);
    }
    let n = 200_000;
    let (mut sum, mut sum2, mut low) = (0.0, 0.0, 0);
    for i in 0..n {
        let x = batch::uniform(1, i, 0, 0);
        assert!(x > 0.0 && x < 1.0);
        sum += x;
        sum2 += x * x;
        low += usize::from(x < 0.1);
    }
    let mean = sum / n as f64;
    let var = sum2 / n as f64 - mean * mean;
    assert!((mean - 0.5).abs() < 0.003, "{mean}");
    assert!((var - 1.0 / 12.0).abs() < 0.002, "{var}");
    assert!((low as f64 / n as f64 - 0.1).abs() < 0.003);
}

#[test]
fn monte_carlo_draws_depend_on_seed_and_index_only() {
    let z = zmap();
    let text = "[[dispersion]]\nfield = \"payload.mass_kg\"\nkind = \"normal\"\nsigma = 0.01\nrelative = true\n\
                [[dispersion]]\nfield = \"mission.guidance.tau_s\"\nkind = \"truncated-normal\"\nsigma = 4.0\nmin = -2.0\nmax = 6.0\n";
    let d = batch::load_dispersions(text, &z.vehicle, &z.mission).unwrap();
    let mc = MonteCarlo::new(d.clone(), 11, 1000).unwrap();
    let nominal = [z.vehicle.payload_kg, 170.0];
    let mut a = [0.0; 2];
    let mut b = [0.0; 2];
    mc.values(500, &nominal, &mut a).unwrap();
    mc.values(3, &nominal, &mut b).unwrap();
    mc.values(500, &nominal, &mut b).unwrap();
    assert_eq!(a, b);
    let mut taus = Vec::new();
    for i in 0..1000 {
        mc.values(i, &nominal, &mut a).unwrap();
        assert!((168.0..=176.0).contains(&a[1]), "{a:?}");
        taus.push(a[1]);
    }
    // Truncated on [-2, 6] with mean 0: more mass below the mean's right than past 4.
    let below = taus.iter().filter(|&&t| t < 170.0).count();
    assert!(below > 300 && below < 600, "{below}");
    let other = MonteCarlo::new(d, 12, 1000).unwrap();
    other.values(500, &nominal, &mut b).unwrap();
    mc.values(500, &nominal, &mut a).unwrap();
    assert_ne!(a, b);
}

#[test]
fn shards_partition_the_range_in_order() {
    for total in [0u64, 1, 7, 100, u64::MAX / 3] {
        for n in [1u64, 2, 3, 8, 13] {
            let mut next = 0;
            for k in 0..n {
                let r = batch::shard(total, k, n).unwrap();
                assert_eq!(r.start, next);
                assert!(r.end - r.start <= total / n + 1);
                next = r.end;
            }
            assert_eq!(next, total);
        }
    }
    assert!(batch::shard(10, 3, 3).is_err());
    assert!(batch::shard(10, 0, 0).is_err());
}

#[test]
fn a_bad_batch_is_an_error_not_a_row() {
    let z = zmap();
    let tau = path(&z, "mission.guidance.tau_s");
    assert!(Grid::new(vec![tau.clone()], vec![Axis { start: 1.0, stop: 2.0, n: 0 }]).is_err());
    assert!(Grid::new(vec![tau.clone()], vec![Axis { start: f64::NAN, stop: 2.0, n: 2 }]).is_err());
    let big = Axis { start: 1.0, stop: 2.0, n: 1_000_000 };
    let tau2 = path(&z, "payload.mass_kg");
    let tau3 = path(&z, "aero.drag_coefficient");
    assert!(matches!(
        Grid::new(vec![tau.clone(), tau2, tau3], vec![big; 3]),
        Err(batch::BatchError::TooManyFlights { .. })
    ));
    let g = Grid::new(vec![tau], vec![Axis { start: 150.0, stop: 160.0, n: 2 }]).unwrap();
    let mut never = |_: &batch::CampaignRow<'_>| ControlFlow::Continue(());
    let bad = Options { rtol: -1.0, ..Options::default() };
    assert!(batch::run(&z.vehicle, &z.mission, &bad, &g, 0..2, 1, &mut never).is_err());
    assert!(batch::run(&z.vehicle, &z.mission, &Options::default(), &g, 0..3, 1, &mut never).is_err());
    // The consumer may stop the batch.
    let mut first = |_: &batch::CampaignRow<'_>| ControlFlow::Break(());
    assert_eq!(batch::run(&z.vehicle, &z.mission, &Options::default(), &g, 0..2, 2, &mut first).unwrap(), 1);
}

/// A grid over τ that counts the flights it is asked to build.
struct Counted {
    grid: Grid,
    built: std::sync::atomic::AtomicU64,
}

impl batch::Variants for Counted {
    fn fields(&self) -> &[batch::FieldPath] {
        self.grid.fields()
    }
    fn len(&self) -> u64 {
        self.grid.len()
    }
    fn values(&self, index: u64, nominal: &[f64], out: &mut [f64]) -> Result<(), String> {
        self.built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.grid.values(index, nominal, out)
    }
}

#[test]
fn a_consumer_that_stops_stops_the_flights_within_a_chunk_per_thread() {
    // Issue 23: `ascent sweep … | head -1` flew a whole wave (1024 flights
    // per thread) before the consumer saw its first row, and so flew them
    // after the pipe was gone.
    let z = zmap();
    let tau = path(&z, "mission.guidance.tau_s");
    let n = 20_000;
    for threads in [1, 2, 3] {
        let v = Counted {
            grid: Grid::new(vec![tau.clone()], vec![Axis { start: 150.0, stop: 190.0, n }]).unwrap(),
            built: Default::default(),
        };
        let mut seen = Vec::new();
        let mut first_three = |row: &batch::CampaignRow<'_>| {
            seen.push(row.index);
            if seen.len() == 3 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let handed = batch::run(&z.vehicle, &z.mission, &Options::default(), &v, 0..n, threads, &mut first_three);
        assert_eq!(handed.unwrap(), 3);
        assert_eq!(seen, [0, 1, 2], "in index order");
        let flown = v.built.load(std::sync::atomic::Ordering::Relaxed);
        // At most the lookahead window of chunks ahead of the rows handed on
        // (the break comes in the first chunk), whatever the scheduler does:
        // a bound, not a race (it failed at 112 of 96 on a loaded machine
        // when only the workers' next look at a stop flag bounded it).
        let bound = if threads == 1 { 3 } else { batch::LOOKAHEAD * threads * batch::CHUNK };
        assert!(flown <= bound as u64, "{threads} threads: {flown} flights flown, at most {bound}");
    }
}

#[test]
fn a_grid_whose_count_overflows_says_so() {
    let z = zmap();
    let fields =
        vec![path(&z, "mission.guidance.tau_s"), path(&z, "payload.mass_kg"), path(&z, "aero.drag_coefficient")];
    // 2^22 × 2^22 × 2^22 = 2^66 flights: more than a u64 holds.
    let axis = Axis { start: 1.0, stop: 2.0, n: 1 << 22 };
    let e = Grid::new(fields.clone(), vec![axis; 3]).unwrap_err();
    assert_eq!(e, batch::BatchError::CountOverflow);
    let text = e.to_string();
    assert!(text.contains("more than 18446744073709551615 flights") && text.contains("overflows"), "{text}");
    // 10^18 fits, and is refused as what it is.
    let big = Axis { start: 1.0, stop: 2.0, n: 1_000_000 };
    let e = Grid::new(fields, vec![big; 3]).unwrap_err();
    assert_eq!(e, batch::BatchError::TooManyFlights { count: 1_000_000_000_000_000_000 });
    assert!(e.to_string().starts_with("1000000000000000000 flights"), "{e}");
}
