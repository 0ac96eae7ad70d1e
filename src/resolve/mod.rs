//! The resolved command line: the raw flags of [`crate::args`], checked
//! once against the vehicle file and each other, become ONE validated
//! structure per command ([`Resolved`]): the loaded vehicle, the mission
//! with every flag applied and validated once, the solver, the search or
//! campaign settings, and the output [`Plan`] (format, `-o`, `--plot`,
//! where the summary goes). Each command takes its own structure and shares
//! this resolver with the others, never another command (ripgrep's
//! low-level and high-level argument layers are the model).
//!
//! [`resolve`] reads the inputs (the vehicle file, `montecarlo`'s
//! dispersions file); [`check`] resolves what needs no file against a
//! given vehicle (the fuzz target `cli_args`). Its parts: `plan` (the
//! output plan: `--json` and `--format` in one place) and `mission` (the
//! flags applied to the file's mission).

mod mission;
mod plan;

use mission::{flight_flags, mission_flags, path_flags};
pub use plan::{json_errors, Plan};
use plan::{plan, Formats, BUDGET, MONTECARLO, OPTIMIZE, PAYLOAD, SIMULATE, SWEEP, TUNE};

use crate::args::{
    BudgetArgs, CampaignArgs, Command, FlightArgs, Integrator, MissionArgs, MonteCarloArgs, OptimizeArgs, PathArgs,
    PayloadArgs, PayloadMethodArg, SearchArgs, Shard, SweepArgs, WorkArgs,
};
use crate::input::{self, Loaded, DISPERSIONS_FILE};
use crate::message::{bad, bad_flag, cut_in, echo, BadInput};
use anyhow::Result;
use ascent_core::budget::BudgetOptions;
use ascent_core::optimize::OptimizeOptions;
use ascent_core::payload::{PayloadMethod, PayloadOptions};
use ascent_core::tune::TuneOptions;
use ascent_core::Method;
use ascent_core::{
    batch, batch::load_dispersions, batch::Axis, batch::FieldPath, batch::Grid, batch::MonteCarlo, batch::Variants,
};
use ascent_core::{Mission, MissionError, Options};
use std::ops::Range;

/// A command line, resolved: what each command takes.
pub enum Resolved {
    /// `ascent simulate`.
    Simulate(Flying),
    /// `ascent budget`.
    Budget(Budget),
    /// `ascent sweep`.
    Sweep(Sweep),
    /// `ascent montecarlo`.
    MonteCarlo(Dispersed),
    /// `ascent tune`.
    Tune(Search<TuneOptions>),
    /// `ascent payload`.
    Payload(Search<PayloadOptions>),
    /// `ascent optimize`.
    Optimize(Optimizing),
}

/// `ascent optimize`: the flight optimised and the optimiser's settings.
pub struct Optimizing {
    /// The flight optimised (its mission's target).
    pub flying: Flying,
    /// The optimiser's settings.
    pub options: OptimizeOptions,
}

/// The loaded vehicle, the mission as flown and the output plan.
pub struct Setup {
    /// The vehicle file, `--payload` applied.
    pub loaded: Loaded,
    /// The file's mission with every flag applied, validated.
    pub mission: Mission,
    /// Where the result goes.
    pub plan: Plan,
}

/// The solver of a flight, and how the summary names it.
#[derive(Debug, Clone)]
pub struct Solver {
    /// The options with telemetry sampled at `--sample-interval`.
    pub sampled: Options,
    /// The integrator's name (`dopri5`).
    pub integrator: &'static str,
    /// `--rtol`.
    pub rtol: f64,
    /// The tolerance as the summary shows it (`rtol 1e-9`, `step 0.1 s`).
    pub tolerance: String,
}

impl Solver {
    /// The options without telemetry.
    pub fn unsampled(&self) -> Options {
        Options { sample_interval_s: None, ..self.sampled }
    }
}

/// A flying command (`simulate`; and `tune` and `payload` in [`Search`]).
pub struct Flying {
    /// Vehicle, mission, plan.
    pub setup: Setup,
    /// The solver.
    pub solver: Solver,
    /// The body flown around, as the vehicle file names it (`--body` or the file's).
    pub body_name: String,
    /// `--payload`, kg.
    pub payload_kg: Option<f64>,
    /// `simulate --drop-zones`, `--to-ground` (none elsewhere).
    pub extras: ascent_core::Extras,
    /// What counts as reached (`--tolerance`), and `--strict`.
    pub judge: crate::verdict::Judge,
}

/// `tune` (with [`TuneOptions`]) or `payload` (with [`PayloadOptions`]).
pub struct Search<O> {
    /// The flight searched around.
    pub flying: Flying,
    /// The search's options, validated.
    pub options: O,
    /// `--dry-run`, `--quiet`.
    pub work: WorkArgs,
}

/// `ascent budget`: the vehicle, the plan, and what is budgeted.
pub struct Budget {
    /// The vehicle file.
    pub loaded: Loaded,
    /// Where the result goes.
    pub plan: Plan,
    /// A target's budget, or the split of a given Δv.
    pub what: Budgeted,
}

/// What `ascent budget` budgets.
pub enum Budgeted {
    /// `--dv`: split this Δv (m/s) between the stages.
    Split(f64),
    /// The budget of the mission's target.
    Target {
        /// The file's mission with every flag applied, validated (boxed:
        /// a mission is large beside a Δv).
        mission: Box<Mission>,
        /// `--transfer-to`, `--inclination`.
        options: BudgetOptions,
    },
}

/// A campaign (`sweep`, `montecarlo`) of variants `V`.
pub struct Campaign<V> {
    /// Vehicle, mission, plan.
    pub setup: Setup,
    /// The flights' variants.
    pub variants: V,
    /// The solver options (telemetry off), validated.
    pub options: Options,
    /// `--shard`.
    pub shard: Option<Shard>,
    /// Worker threads (`--threads`, default: the machine's cores).
    pub threads: usize,
    /// `--dry-run`, `--quiet`.
    pub work: WorkArgs,
    /// The files of `montecarlo --wind-set`, in the order drawn from (empty without).
    pub wind_names: Vec<String>,
    /// A Monte Carlo's dispersions as its file declares them (empty for a
    /// sweep): the page lists them (read only with the `plot` feature).
    #[cfg_attr(not(feature = "plot"), allow(dead_code))]
    pub dispersions: Vec<batch::Dispersion>,
}

impl<V: Variants> Campaign<V> {
    /// The flights this process flies.
    pub fn range(&self) -> Range<u64> {
        let total = self.variants.len();
        match self.shard {
            // `parse_shard` checked K < N.
            Some(s) => batch::shard(total, s.k, s.n).unwrap_or(0..0),
            None => 0..total,
        }
    }
}

/// `ascent montecarlo`: the campaign over its dispersed draws, and their seed.
pub struct Dispersed {
    /// The campaign.
    pub campaign: Campaign<MonteCarlo>,
    /// `--seed`.
    pub seed: u64,
    /// `--drop-zones`: the footprints reported.
    pub drop_zones: bool,
}

/// `ascent sweep`: the campaign over its grid, and the grid's axes.
pub struct Sweep {
    /// The campaign.
    pub campaign: Campaign<Grid>,
    /// The axes, in `--vary` order.
    pub axes: Vec<Axis>,
}

/// Resolve a parsed command line: read its inputs and check every flag.
/// `None` for the commands that take no vehicle (`completions`, `man`).
pub fn resolve(command: &Command) -> Result<Option<Resolved>> {
    Ok(Some(match command {
        Command::Simulate(a) => {
            let mut f = maps(flying(&a.flight, &SIMULATE, None)?, &a.maps);
            f.setup.plan.iip_drag = a.iip_drag;
            f.extras = ascent_core::Extras { drop_zones: a.drop_zones, to_ground: a.to_ground };
            f.judge.tolerances = simulate_tolerances(a)?;
            Resolved::Simulate(f)
        }
        Command::Budget(a) => Resolved::Budget(budget(a, None)?),
        Command::Sweep(a) => Resolved::Sweep(sweep(a, None)?),
        Command::Montecarlo(a) => Resolved::MonteCarlo(montecarlo(a)?),
        Command::Tune(a) => Resolved::Tune(tune(&a.flight, &a.search, None)?),
        Command::Payload(a) => Resolved::Payload(payload(a, None)?),
        Command::Optimize(a) => Resolved::Optimize(optimizing(a, None)?),
        Command::Completions { .. } | Command::Man { .. } => return Ok(None),
    }))
}

/// Resolve what needs no file against `embedded` instead of the vehicle
/// the line names (nothing is read): the plan, the mission, the flight,
/// search and campaign settings, a sweep's grid. For the fuzz target.
pub fn check(command: &Command, embedded: &Loaded) -> Result<()> {
    let given = || Ok(embedded.clone());
    match command {
        Command::Simulate(a) => {
            flying(&a.flight, &SIMULATE, Some(&given))?;
            simulate_tolerances(a).map(drop)
        }
        Command::Budget(a) => budget(a, Some(&given)).map(drop),
        Command::Sweep(a) => sweep(a, Some(&given)).map(drop),
        Command::Montecarlo(a) => {
            let c = &a.campaign;
            setup(&c.mission, &c.path, plan_of_campaign(c, &MONTECARLO, a)?, Some(&given))?;
            campaign_options(c).map(drop)
        }
        Command::Tune(a) => tune(&a.flight, &a.search, Some(&given)).map(drop),
        Command::Payload(a) => payload(a, Some(&given)).map(drop),
        Command::Optimize(a) => optimizing(a, Some(&given)).map(drop),
        Command::Completions { .. } | Command::Man { .. } => Ok(()),
    }
}

/// Where the vehicle comes from: the file the line names (`None`), or a
/// given one ([`check`]).
type Source<'a> = Option<&'a dyn Fn() -> Result<Loaded>>;

/// The vehicle file (or `source`'s) with `--payload` applied.
fn load(m: &MissionArgs, source: Source<'_>) -> Result<Loaded> {
    let mut loaded = match source {
        Some(given) => given()?,
        None => input::load(m.vehicle.as_deref())?,
    };
    // A wind file is read only for a run ([`check`] reads no file).
    if let (Some(p), None) = (&m.wind, source) {
        input::wind(p, &mut loaded.file.mission)?;
    }
    if let Some(p) = m.payload {
        loaded.file.vehicle.payload_kg = p;
        if let Err(e) = loaded.file.vehicle.validate() {
            return bad_flag("--payload", p, format!("--payload {p} kg: {e}"));
        }
    }
    Ok(loaded)
}

/// The plan, the vehicle, and the mission with the mission flags applied
/// and validated.
fn setup(m: &MissionArgs, path: &PathArgs, plan: Plan, source: Source<'_>) -> Result<Setup> {
    let loaded = load(m, source)?;
    let mut mission = mission_flags(m, &loaded)?;
    path_flags(path, &mut mission)?;
    let mission = validated(mission, &loaded)?;
    Ok(Setup { loaded, mission, plan })
}

/// The mission, validated: the one check of the mission as flown.
fn validated(m: Mission, loaded: &Loaded) -> Result<Mission> {
    if let Err(e) = m.validate() {
        return bad(format!("{}: mission: {e}", loaded.source));
    }
    Ok(m)
}

/// The solver of `--integrator`, `--rtol`, `--step`, `--sample-interval`,
/// `--max-time`, validated as flown with telemetry (the sample interval is
/// checked whether or not a CSV is written).
pub fn solver(a: &FlightArgs) -> Result<Solver> {
    let sampled = Options {
        method: match a.integrator {
            Integrator::Dopri5 => Method::DormandPrince45,
            Integrator::Rk4 => Method::Rk4 { step_s: a.step },
            Integrator::Dop853 => Method::DormandPrince853,
        },
        rtol: a.rtol,
        max_step_s: 100.0,
        max_time_s: a.max_time,
        sample_interval_s: Some(a.sample_interval),
    };
    if let Err(e) = sampled.validate() {
        return bad(format!("option {e}"));
    }
    let integrator = match a.integrator {
        Integrator::Dopri5 => "dopri5",
        Integrator::Rk4 => "rk4",
        Integrator::Dop853 => "dop853",
    };
    let tolerance =
        if a.integrator == Integrator::Rk4 { format!("step {} s", a.step) } else { format!("rtol {:e}", a.rtol) };
    Ok(Solver { sampled, integrator, rtol: a.rtol, tolerance })
}

/// A flying command's setup: the plan, the vehicle, the mission with the
/// mission and flight flags applied and validated once, the solver.
fn flying(a: &FlightArgs, formats: &Formats, source: Source<'_>) -> Result<Flying> {
    let m = &a.mission;
    let plan = plan(m, formats, a.output.as_ref(), a.plot.as_ref(), None)?;
    let loaded = load(m, source)?;
    let mut mission = mission_flags(m, &loaded)?;
    flight_flags(a, &mut mission)?;
    let mission = validated(mission, &loaded)?;
    let solver = solver(a)?;
    let body_name = m.body.clone().unwrap_or_else(|| loaded.file.body_name.clone());
    Ok(Flying {
        setup: Setup { loaded, mission, plan },
        solver,
        body_name,
        payload_kg: m.payload,
        extras: Default::default(),
        judge: crate::verdict::Judge { strict: a.verdict.strict, ..Default::default() },
    })
}

/// The map outputs, `--kml` and `--geojson` (`simulate`, `optimize`, `payload`), in
/// the plan (claimed with `-o` and `--plot` when the outputs are opened).
fn maps(mut f: Flying, a: &crate::args::MapArgs) -> Flying {
    f.setup.plan.kml = a.kml.clone();
    f.setup.plan.geojson = a.geojson.clone();
    f
}

/// `simulate --tolerance` as the verdict's tolerances, checked.
fn simulate_tolerances(a: &crate::args::SimulateArgs) -> Result<ascent_core::Tolerances> {
    let tolerances = ascent_core::Tolerances { apsis_m: a.tolerance, ..Default::default() };
    tolerances.validate().or_else(|e| search_option_error(&e))?;
    Ok(tolerances)
}

/// The tuning search's options, from the search flags.
fn tune_options(s: &SearchArgs, solver: &Solver) -> TuneOptions {
    TuneOptions {
        tolerance_m: s.tolerance,
        max_flights: s.max_flights,
        reject_dynamic_pressure_pa: s.reject_q,
        reject_acceleration_g: s.reject_accel,
        solver: solver.unsampled(),
        threads: threads(s.threads),
    }
}

/// `--threads`, or the machine's cores.
fn threads(flag: Option<usize>) -> usize {
    flag.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

fn tune(a: &FlightArgs, s: &SearchArgs, source: Source<'_>) -> Result<Search<TuneOptions>> {
    let mut flying = flying(a, &TUNE, source)?;
    flying.judge.tolerances.apsis_m = s.tolerance;
    let options = tune_options(s, &flying.solver);
    if let Err(e) = options.validate() {
        search_option_error(&e)?;
    }
    Ok(Search { flying, options, work: s.work })
}

fn optimizing(a: &OptimizeArgs, source: Source<'_>) -> Result<Optimizing> {
    let mut flying = maps(flying(&a.flight, &OPTIMIZE, source)?, &a.maps);
    flying.judge.tolerances = ascent_core::optimize::REACHED;
    flying.judge.optimum = true;
    // The vertical rise is the mission's (`[mission.path] vertical_rise_s`,
    // 5 s when the file says nothing, `--vertical-rise` over both; off: none,
    // the pitch at lift-off free).
    let vertical_rise = flying.setup.mission.path.vertical_rise_s.unwrap_or(0.0);
    for (flag, n) in [("--knots", a.knots), ("--knots-last", a.knots_last)] {
        if !(1..=200).contains(&n) {
            return bad_flag(flag, n, format!("{flag} {n}: must be within 1 to 200"));
        }
    }
    let mut options = OptimizeOptions {
        vertical_rise_s: vertical_rise,
        knots_before: a.knots,
        knots_last: a.knots_last,
        ..Default::default()
    };
    options.sqp.max_iterations = a.max_iterations.clamp(1, 10_000);
    options.sqp.threads = threads(a.threads);
    Ok(Optimizing { flying, options })
}

fn payload(a: &PayloadArgs, source: Source<'_>) -> Result<Search<PayloadOptions>> {
    let mut flying = maps(flying(&a.flight, &PAYLOAD, source)?, &a.maps);
    flying.judge.tolerances.apsis_m = a.search.tolerance;
    let defaults = PayloadOptions::default();
    let options = PayloadOptions {
        method: match a.ascent {
            PayloadMethodArg::Optimal => PayloadMethod::Optimal,
            PayloadMethodArg::Tune => PayloadMethod::Tune,
        },
        // The optimiser's vertical rise is the mission's, as `optimize`'s.
        optimize: {
            let mut o = OptimizeOptions {
                vertical_rise_s: flying.setup.mission.path.vertical_rise_s.unwrap_or(0.0),
                ..defaults.optimize
            };
            o.sqp.threads = threads(a.search.threads);
            o
        },
        resolution_kg: a.resolution.unwrap_or(defaults.resolution_kg),
        relative_resolution: if a.resolution.is_some() { 0.0 } else { defaults.relative_resolution },
        max_tunes: a.max_tunes,
        tune: tune_options(&a.search, &flying.solver),
        budget: defaults.budget,
    };
    if let Err(e) = options.validate() {
        search_option_error(&e)?;
    }
    Ok(Search { flying, options, work: a.search.work })
}

/// A search option out of range (of `tune` or `payload`), named by its flag:
/// exit 2 with the flag, the value and the reason.
fn search_option_error(e: &MissionError) -> Result<()> {
    let flag = match e {
        MissionError::OutOfRange { field: "tolerance", .. } => "--tolerance",
        MissionError::OutOfRange { field: "max_flights", .. } => "--max-flights",
        MissionError::OutOfRange { field: "reject_q", .. } => "--reject-q",
        MissionError::OutOfRange { field: "reject_accel", .. } => "--reject-accel",
        MissionError::OutOfRange { field: "resolution", .. } => "--resolution",
        MissionError::OutOfRange { field: "max_tunes", .. } => "--max-tunes",
        _ => return bad(format!("option {e}")),
    };
    let value = e.value().map(ascent_core::fmt_num).unwrap_or_default();
    bad_flag(flag, &value, format!("{flag} {value}: {}", e.reason()))
}

fn budget(a: &BudgetArgs, source: Source<'_>) -> Result<Budget> {
    let plan = plan(&a.mission, &BUDGET, None, None, None)?;
    let loaded = load(&a.mission, source)?;
    if let Some(dv) = a.dv {
        let m = &a.mission;
        if m.target_altitude.is_some()
            || m.target_apoapsis.is_some()
            || m.target_periapsis.is_some()
            || a.transfer_to.is_some()
            || m.inclination.is_some()
        {
            return bad("--dv replaces the target: leave out --target-*, --transfer-to and --inclination");
        }
        return Ok(Budget { loaded, plan, what: Budgeted::Split(dv) });
    }
    let mission = validated(mission_flags(&a.mission, &loaded)?, &loaded)?;
    let options = BudgetOptions {
        transfer_to_altitude_m: a.transfer_to,
        inclination_rad: a.mission.inclination.map(f64::to_radians),
    };
    Ok(Budget { loaded, plan, what: Budgeted::Target { mission: Box::new(mission), options } })
}

/// The campaign's solver options (telemetry off), validated.
fn campaign_options(c: &CampaignArgs) -> Result<Options> {
    let options = Options { rtol: c.rtol, max_time_s: c.max_time, sample_interval_s: None, ..Options::default() };
    if let Err(e) = options.validate() {
        return Err(BadInput { message: format!("option {e}"), ..BadInput::default() }.into());
    }
    Ok(options)
}

fn plan_of_campaign(c: &CampaignArgs, formats: &Formats, mc: &MonteCarloArgs) -> Result<Plan> {
    let mut plan = plan(&c.mission, formats, c.output.as_ref(), c.plot.as_ref(), mc.summary_json.as_ref())?;
    plan.kml = mc.kml.clone();
    plan.geojson = mc.geojson.clone();
    Ok(plan)
}

fn campaign<V>(c: &CampaignArgs, setup: Setup, variants: V) -> Result<Campaign<V>> {
    let options = campaign_options(c)?;
    let threads = threads(c.threads);
    Ok(Campaign {
        setup,
        variants,
        options,
        shard: c.shard,
        threads,
        work: c.work,
        wind_names: Vec::new(),
        dispersions: Vec::new(),
    })
}

fn sweep(a: &SweepArgs, source: Source<'_>) -> Result<Sweep> {
    let c = &a.campaign;
    let plan = plan(&c.mission, &SWEEP, c.output.as_ref(), c.plot.as_ref(), None)?;
    let setup = setup(&c.mission, &c.path, plan, source)?;
    let mut fields = Vec::new();
    let mut axes = Vec::new();
    for v in &a.vary {
        let (f, axis) = parse_vary(v, &setup.loaded, &setup.mission)?;
        if fields.iter().any(|g: &FieldPath| g.as_str() == f.as_str()) {
            return bad_flag("--vary", v, format!("--vary {}: {} is varied twice", echo(v), echo(&f)));
        }
        fields.push(f);
        axes.push(axis);
    }
    let grid = Grid::new(fields, axes.clone()).map_err(|e| BadInput {
        message: format!("--vary: {e}"),
        field: Some("--vary".into()),
        value: Some(echo(a.vary.join(" "))),
        ..BadInput::default()
    })?;
    Ok(Sweep { campaign: campaign(c, setup, grid)?, axes })
}

/// Parse one `--vary` against the vehicle and mission.
fn parse_vary(text: &str, loaded: &Loaded, mission: &Mission) -> Result<(FieldPath, Axis)> {
    fn bad<T>(text: &str, msg: String) -> Result<T> {
        bad_flag("--vary", text, format!("--vary {}: {msg}", echo(text)))
    }
    let Some((path, spec)) = text.split_once('=') else {
        return bad(text, "expected FIELD=START:STOP:N".into());
    };
    let parts: Vec<&str> = spec.split(':').collect();
    let [start, stop, n] = parts[..] else {
        return bad(text, "expected FIELD=START:STOP:N (three numbers after =, separated by :)".into());
    };
    let num = |s: &str, what: &str| -> Result<f64> {
        match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => bad(text, format!("{what} = {}: not a finite number (in the unit the key names)", echo(s))),
        }
    };
    let (start, stop) = (num(start, "START")?, num(stop, "STOP")?);
    let n: u64 = match n.trim().parse() {
        Ok(n) if n >= 1 => n,
        _ => return bad(text, format!("N = {}: must be a whole number of at least 1", echo(n))),
    };
    let field = match FieldPath::resolve(path.trim(), &loaded.file.vehicle, mission) {
        Ok(f) => f,
        Err(e) => return bad(text, e.to_string()),
    };
    Ok((field, Axis { start, stop, n }))
}

fn montecarlo(a: &MonteCarloArgs) -> Result<Dispersed> {
    let c = &a.campaign;
    let plan = plan_of_campaign(c, &MONTECARLO, a)?;
    input::one_stdin(&[("VEHICLE", c.mission.vehicle.as_deref()), ("--dispersions", Some(&a.dispersions))])?;
    let setup = setup(&c.mission, &c.path, plan, None)?;
    let (text, shown) = input::read_input(&a.dispersions, &DISPERSIONS_FILE)?;
    // The loader's message may repeat a long value whole: cut here.
    let dispersions = load_dispersions(&text, &setup.loaded.file.vehicle, &setup.mission).map_err(|e| BadInput {
        message: match &e.value {
            Some(v) => cut_in(&format!("{shown}: {e}"), v),
            None => format!("{shown}: {e}"),
        },
        file: Some(shown.clone()),
        line: e.line,
        column: e.column,
        field: e.field.clone(),
        value: e.value.as_deref().map(echo),
    })?;
    let (winds, wind_names) = match &a.wind_set {
        Some(dir) => input::wind_set(dir, &setup.mission)?,
        None => (Vec::new(), Vec::new()),
    };
    let extras = ascent_core::Extras { drop_zones: a.drop_zones, ..Default::default() };
    let listed = dispersions.clone();
    let mc = MonteCarlo::new(dispersions, a.seed, a.flights)
        .map_err(|e| BadInput { message: e.to_string(), ..BadInput::default() })?
        .with_extras(extras)
        .with_wind_set(winds);
    let campaign = Campaign { wind_names, dispersions: listed, ..campaign(c, setup, mc)? };
    Ok(Dispersed { campaign, seed: a.seed, drop_zones: a.drop_zones })
}
