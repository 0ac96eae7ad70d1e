//! The raw command line: the clap structures of every command's flags, as
//! the user typed them, parsed into numbers and names but not yet checked
//! against the vehicle file or each other. [`crate::resolve`] turns them into
//! the one validated structure each command takes (ripgrep's low-level and
//! high-level argument layers are the model). Nothing here reads a file.
//!
//! The flag sets compose by flattening: every command has the vehicle and
//! mission flags ([`MissionArgs`], `--json` and `--format` among them); the
//! flying commands the flight flags ([`FlightArgs`]); `tune` and `payload`
//! the search flags ([`SearchArgs`]); `sweep` and `montecarlo` the campaign
//! flags ([`CampaignArgs`]).

use crate::message::echo;
use crate::units;
use ascent_core::batch::MAX_FLIGHTS;
use ascent_core::payload::PayloadOptions;
use ascent_core::tune::TuneOptions;
use clap::{Args, CommandFactory, Parser, Subcommand, ValueEnum, ValueHint};
use std::path::PathBuf;

/// Rocket-ascent simulator: fly a staged launch vehicle from the pad of a
/// spherical, optionally rotating planet to orbit, and budget its Δv.
#[derive(Debug, Parser)]
#[command(name = "ascent", version, propagate_version = true)]
pub struct Cli {
    /// The command and its flags.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fly the vehicle to orbit: telemetry CSV, final orbit, events and the Δv budget.
    Simulate(SimulateArgs),
    /// Before any flight: the Δv the vehicle has, what the target needs, margin, payload, staging.
    Budget(BudgetArgs),
    /// Fly a grid of variants (--vary FIELD=START:STOP:N …) in parallel: one CSV row per flight.
    Sweep(SweepArgs),
    /// Fly N dispersed variants (--dispersions FILE -n N --seed S): per-flight CSV and a summary.
    Montecarlo(MonteCarloArgs),
    /// Tune the open-loop atmospheric phase for the target: the tuned flight, the tuning, `-o tuned.toml`.
    Tune(TuneArgs),
    /// The largest payload the tuned ascent still puts into the target orbit, beside the budget's estimate.
    Payload(PayloadArgs),
    /// The optimal ascent: the most mass in the target orbit by a pitch table over every phase and the cut-off time, `-o optimal.toml`.
    Optimize(OptimizeArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff), e.g. `ascent man | man -l -`.
    Man {
        /// Write every page instead, one per command (ascent.1,
        /// ascent-simulate.1, …), into this existing directory.
        #[arg(long, value_name = "DIR", value_hint = ValueHint::DirPath)]
        all: Option<PathBuf>,
    },
}

/// The command line: [`parse_command`] with every value's completion hint
/// ([`completion_hints`]), as the shell completions and the manual give it.
pub fn command() -> clap::Command {
    completion_hints(parse_command())
}

/// The command line as a run parses it: the derived one, with `tune`'s `-o`
/// described as the tuned vehicle file it writes (the flag is `simulate`'s,
/// flattened). Without the completion hints, which no parse reads: setting
/// them argument by argument rebuilds clap's key map each time, 8 million
/// instructions (41 % of a 20-flight Z-MAP sweep's) at every start.
pub fn parse_command() -> clap::Command {
    Cli::command()
        .mut_subcommand("tune", |c| c.mut_arg("output", |a| a.help(TUNE_OUTPUT_HELP).value_name("FILE")))
        .mut_subcommand("payload", |c| c.mut_arg("output", |a| a.help(PAYLOAD_OUTPUT_HELP).value_name("FILE")))
        .mut_subcommand("optimize", |c| c.mut_arg("output", |a| a.help(OPTIMIZE_OUTPUT_HELP).value_name("FILE")))
        .mut_subcommand("sweep", |c| c.mut_arg("json", |a| a.help(SWEEP_JSON_HELP)))
        .mut_subcommand("montecarlo", |c| c.mut_arg("json", |a| a.help(MONTECARLO_JSON_HELP)))
}

/// What a shell completes for each value of `cmd` and its subcommands: a
/// path (`PathBuf`) a file name; a value clap knows the possible values of
/// (the `ValueEnum`s, `--upper`, `--body`) those; any other value (a number,
/// a quantity, `--vary`'s FIELD=START:STOP:N) nothing, where clap's scripts
/// would otherwise offer file names.
fn completion_hints(cmd: clap::Command) -> clap::Command {
    let subcommands: Vec<String> = cmd.get_subcommands().map(|c| c.get_name().to_string()).collect();
    let mut cmd = cmd;
    for name in subcommands {
        cmd = cmd.mut_subcommand(name, completion_hints);
    }
    let ids: Vec<String> = cmd.get_arguments().map(|a| a.get_id().to_string()).collect();
    for id in ids {
        cmd = cmd.mut_arg(id, |a| {
            if !a.get_action().takes_values() || a.get_value_hint() != ValueHint::Unknown {
                return a;
            }
            if a.get_value_parser().type_id() == std::any::TypeId::of::<PathBuf>() {
                a.value_hint(ValueHint::FilePath)
            } else if a.get_possible_values().is_empty() {
                a.value_hint(ValueHint::Other)
            } else {
                a
            }
        });
    }
    cmd
}

/// `--body`'s values: any name (a preset, or the file's own `[body]`, which
/// only the file knows), with the core's presets ([`ascent_core::PRESETS`])
/// as the possible values a shell completes.
#[derive(Debug, Clone, Copy)]
pub struct BodyName;

impl clap::builder::TypedValueParser for BodyName {
    type Value = String;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<String, clap::Error> {
        clap::builder::StringValueParser::new().parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(ascent_core::PRESETS.iter().map(clap::builder::PossibleValue::new)))
    }
}

/// The vehicle and the mission flags every command has.
#[derive(Debug, Clone, Args)]
pub struct MissionArgs {
    /// Vehicle file (TOML). Without it, the seed's Z-MAP Satellite Launch Kit
    /// embedded in the binary (vehicles/zmap.toml).
    #[arg(value_hint = ValueHint::FilePath)]
    pub vehicle: Option<PathBuf>,

    /// Central body: kerbin, kerbin-seed, earth, kerbin-exponential, earth-exponential, or the name of the file's own [body].
    #[arg(long, value_parser = BodyName, value_name = "BODY", hide_possible_values = true)]
    pub body: Option<String>,

    /// Switch the body's rotation on (its own rate) ...
    #[arg(long, overrides_with = "no_rotation")]
    pub rotation: bool,

    /// ... or off.
    #[arg(long)]
    pub no_rotation: bool,

    /// The body's gravity field: spherical (the point mass) or j2 (with the body's J2: earth's, or the file's [body] j2). Default: the file's mission.gravity, else spherical.
    #[arg(long, value_name = "MODEL")]
    pub gravity: Option<GravityArg>,

    /// The ground heights, latitudes and impacts are measured over: sphere (of the body's radius) or ellipsoid (earth's WGS-84, or the file's [body] flattening). Default: the file's mission.ground, else sphere.
    #[arg(long, value_name = "SHAPE")]
    pub ground: Option<GroundArg>,

    /// Target circular orbit altitude, e.g. 80km (sets apoapsis and periapsis).
    #[arg(long, value_parser = units::parse_length, value_name = "ALT", allow_hyphen_values = true)]
    pub target_altitude: Option<f64>,

    /// Target apoapsis altitude, e.g. 250km.
    #[arg(long, value_parser = units::parse_length, value_name = "ALT", allow_hyphen_values = true)]
    pub target_apoapsis: Option<f64>,

    /// Target periapsis altitude, e.g. 80km.
    #[arg(long, value_parser = units::parse_length, value_name = "ALT", allow_hyphen_values = true)]
    pub target_periapsis: Option<f64>,

    /// Launch latitude in degrees (north positive).
    #[arg(long, value_parser = units::parse_degrees, value_name = "DEG", allow_hyphen_values = true)]
    pub latitude: Option<f64>,

    /// Launch longitude in degrees (east positive, -180 to 360): it places
    /// the ground track and the impact points, and changes nothing in the flight.
    #[arg(long, value_parser = units::parse_degrees, value_name = "DEG", allow_hyphen_values = true)]
    pub longitude: Option<f64>,

    /// Launch azimuth in degrees clockwise from north (90 = due east).
    #[arg(long, value_parser = units::parse_degrees, value_name = "DEG", allow_hyphen_values = true)]
    pub azimuth: Option<f64>,

    /// Target orbit inclination, degrees (0 to 180): the launch azimuth is
    /// solved from it with the rotation correction (replaces --azimuth);
    /// the closed-loop guidance steers to it.
    #[arg(long, value_parser = units::parse_inclination, value_name = "DEG", allow_hyphen_values = true)]
    pub inclination: Option<f64>,

    /// Launch southerly into the target inclination (default: northerly).
    #[arg(long)]
    pub southerly: bool,

    /// Payload mass, e.g. 1840kg or 1.84t (replaces the file's [payload]).
    #[arg(long, value_parser = units::parse_mass, value_name = "MASS", allow_hyphen_values = true)]
    pub payload: Option<f64>,

    /// Print the result as JSON (field names carry their units); errors too
    /// come as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,

    /// The result's format: text, json (the same as --json) or csv (the
    /// rows on stdout: simulate's telemetry, a campaign's flights). Default:
    /// text (sweep: csv).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<FormatArg>,

    /// Aerodynamic drag on (simulate: in the flight; budget: the drag-loss estimate, S2-4.27) ...
    #[arg(long, overrides_with = "no_drag")]
    pub drag: bool,

    /// ... or off (seed 000's final model). Default: the file's mission.
    #[arg(long)]
    pub no_drag: bool,

    /// Wind against altitude from FILE (replaces the file's
    /// [mission.wind]): a line per point, `altitude_m speed_m_s from_deg`
    /// (the direction it blows from, clockwise from north; `#` comments),
    /// or a University of Wyoming sounding's text list (HGHT, DRCT, SKNT).
    #[arg(long, value_name = "FILE")]
    pub wind: Option<PathBuf>,
}

/// The vacuum-phase guidance flags (of every flying command, in [`FlightArgs`]).
#[derive(Debug, Clone, Args)]
pub struct UpperArgs {
    /// Vacuum-phase guidance: `seed` (cut-off on apoapsis, coast,
    /// circularise) or `closed-loop` (to the target apsides and inclination
    /// in one burn). Default: the file's `[mission.upper]`, else seed.
    #[arg(long, value_parser = ascent_core::Upper::ALL, value_name = "MODE")]
    pub upper: Option<String>,

    /// Closed loop: altitude at which it takes over, e.g. 40km (default: the
    /// atmosphere's top).
    #[arg(long, value_parser = units::parse_length, value_name = "ALT", allow_hyphen_values = true)]
    pub engage_altitude: Option<f64>,

    /// Closed loop: insert into a transfer orbit, coast to its apoapsis and
    /// circularise there (cheaper for a high target).
    #[arg(long)]
    pub coast: bool,
}

/// A path limit on the command line: a quantity, or `off`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    /// `off`: the constraint switched off.
    Off,
    /// The limit, SI (Pa, Pa·rad, g0, m, s).
    On(f64),
}

impl Limit {
    /// `None` for off, else the value.
    pub fn value(self) -> Option<f64> {
        match self {
            Limit::Off => None,
            Limit::On(x) => Some(x),
        }
    }
}

fn off_or(s: &str, parse: impl Fn(&str) -> Result<f64, String>) -> Result<Limit, String> {
    if s.trim().eq_ignore_ascii_case("off") {
        Ok(Limit::Off)
    } else {
        parse(s).map(Limit::On).map_err(|e| format!("{e} (or off)"))
    }
}

fn parse_q_limit(s: &str) -> Result<Limit, String> {
    off_or(s, |s| units::parse_pressure(s).map_err(|e| e.to_string()))
}

fn parse_q_alpha_limit(s: &str) -> Result<Limit, String> {
    off_or(s, |s| units::parse_q_alpha(s).map_err(|e| e.to_string()))
}

fn parse_g_limit(s: &str) -> Result<Limit, String> {
    off_or(s, |s| units::parse_g(s).map_err(|e| e.to_string()))
}

fn parse_altitude_limit(s: &str) -> Result<Limit, String> {
    off_or(s, |s| units::parse_altitude(s).map_err(|e| e.to_string()))
}

fn parse_rise(s: &str) -> Result<Limit, String> {
    off_or(s, |s| units::parse_duration_or_seconds(s).map_err(|e| e.to_string()))
}

/// The path-constraint flags (issue 18) of the mission-taking commands
/// (`simulate`, `tune`, `payload`, `optimize`, `sweep`, `montecarlo`): each
/// replaces the file's `[mission.path]` key, `off` switches it off.
/// `simulate` only reports them; `tune` and `payload` do not accept a flight
/// that violates one. (`--max-q`/`--max-accel` are the throttle limits,
/// which throttle the engines; these judge the flight.)
#[derive(Debug, Clone, Args)]
pub struct PathArgs {
    /// Path constraint: the largest dynamic pressure, e.g. 35kPa, or off
    /// (default: the file's [mission.path], else 45kPa).
    #[arg(long, value_parser = parse_q_limit, value_name = "KPA|off", allow_hyphen_values = true)]
    pub path_max_q: Option<Limit>,

    /// Path constraint: the largest q·alpha (alpha between the thrust and
    /// the air-relative velocity), e.g. 5000Pa*rad, 5kPa*rad or 286kPa*deg, or off.
    #[arg(long, value_parser = parse_q_alpha_limit, value_name = "VALUE|off", allow_hyphen_values = true)]
    pub max_q_alpha: Option<Limit>,

    /// Path constraint: the largest sensed (thrust and drag) acceleration, e.g. 4 or 4g, or off.
    #[arg(long, value_parser = parse_g_limit, value_name = "G|off", allow_hyphen_values = true)]
    pub path_max_accel: Option<Limit>,

    /// Path constraint: the lowest altitude after the atmosphere's exit,
    /// e.g. 100km, or off (default: the atmosphere's top).
    #[arg(long, value_parser = parse_altitude_limit, value_name = "KM|off", allow_hyphen_values = true)]
    pub min_altitude: Option<Limit>,

    /// The vertical rise after lift-off, e.g. 5s (0s or off: none). Default:
    /// the file's [mission.path], else 5 s; optimize: 5 s unless given.
    #[arg(long, value_parser = parse_rise, value_name = "TIME|off", allow_hyphen_values = true)]
    pub vertical_rise: Option<Limit>,

    /// Switch every path constraint off (the flags above may switch some on again).
    #[arg(long)]
    pub no_path_constraints: bool,
}

/// `--gravity`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GravityArg {
    // (No doc comments: clap would list them.)
    Spherical,
    J2,
}

/// `--ground`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GroundArg {
    // (No doc comments: clap would list them.)
    Sphere,
    Ellipsoid,
}

/// `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    // (No doc comments: clap would list them, and lay out every help long.)
    // For people.
    Text,
    // For programs (field names carry their units).
    Json,
    // Rows: the telemetry or the per-flight rows, on stdout.
    Csv,
}

/// What flies each payload of `ascent payload`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PayloadMethodArg {
    /// The optimal ascent (`ascent optimize`): the same answer whatever program the file names.
    Optimal,
    /// The file's program family tuned, with its upper-stage mode (`ascent tune`).
    Tune,
}

/// Integrators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Integrator {
    /// Adaptive Dormand–Prince 5(4) with dense output.
    Dopri5,
    /// Classical fixed-step Runge–Kutta 4 (step set by --step).
    Rk4,
    /// Adaptive Dormand–Prince 8(5,3) (DOP853) with order-7 dense output: fewer evaluations at tight tolerances.
    Dop853,
}

/// Cut-off rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CutoffArg {
    /// Exact Keplerian apoapsis of the current state.
    Keplerian,
    /// Seed 000's flat-field estimate H = h + v²·sin²γ/(2g).
    FlatField,
}

/// Guidance programs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GuidanceArg {
    /// Seed 000's α(t) = (π/2)·exp(−t/τ) (set τ with --tau).
    Exponential,
    /// Vertical rise, pitch-over kick (--kick-speed, --kick-angle), then along the velocity.
    GravityTurn,
}

/// Options of `ascent simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub flight: FlightArgs,

    #[command(flatten)]
    pub maps: MapArgs,

    /// Also fly the end's coast out with drag (the vehicle's mass over its
    /// C_d·A as the ballistic coefficient): its impact point in the summary
    /// (`end_iip_drag`) beside the vacuum one.
    #[arg(long)]
    pub iip_drag: bool,

    /// Fly every separated stage and jettisoned part (fairing) to the
    /// ground with its own ballistic coefficient: where each comes down
    /// (time, place, speed, distance from the site and from the ground
    /// track), in the summary (`drops`) and the maps.
    #[arg(long)]
    pub drop_zones: bool,

    /// A flight that ends short of orbit (suborbital, out of propellant)
    /// coasts on to the ground, or to --max-time: the outcome says where it
    /// landed (`landing`).
    #[arg(long)]
    pub to_ground: bool,

    /// Largest miss of each target apsis that counts as reached, e.g. 1km (as `tune`'s).
    #[arg(long, value_parser = units::parse_length, default_value = "1km", value_name = "DIST", allow_hyphen_values = true)]
    pub tolerance: f64,
}

/// The map outputs of `simulate`, `optimize` and `payload` (its answer's flight).
#[derive(Debug, Clone, Args)]
pub struct MapArgs {
    /// Write the ground track, the impact-point track, the launch site and
    /// the end and impact points here as KML 2.2 ('-' for stdout).
    #[arg(long, value_name = "FILE.kml")]
    pub kml: Option<PathBuf>,

    /// Write the same map here as GeoJSON (RFC 7946; '-' for stdout).
    #[arg(long, value_name = "FILE.geojson")]
    pub geojson: Option<PathBuf>,
}

/// The flags of a flight (`simulate`, and the flights of `tune` and
/// `payload`): the mission, the guidance, `-o` and `--plot`, the solver.
#[derive(Debug, Clone, Args)]
pub struct FlightArgs {
    #[command(flatten)]
    pub mission: MissionArgs,

    #[command(flatten)]
    pub upper: UpperArgs,

    #[command(flatten)]
    pub path: PathArgs,

    #[command(flatten)]
    pub verdict: crate::verdict::StrictArgs,

    /// Write CSV telemetry here ('-' for stdout; the summary then goes to stderr).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Draw the flight on one SVG page here ('-' for stdout): trajectory to
    /// scale, panels against time, every event marked.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,

    /// Guidance program (default: the file's, else exponential).
    #[arg(long, value_enum)]
    pub guidance: Option<GuidanceArg>,

    /// Time constant τ of the exponential pitch program, e.g. 170s.
    #[arg(long, value_parser = units::parse_duration, value_name = "TIME", allow_hyphen_values = true)]
    pub tau: Option<f64>,

    /// Gravity turn: surface speed at which the pitch-over starts, e.g. 50m/s.
    #[arg(long, value_parser = units::parse_speed, value_name = "SPEED", allow_hyphen_values = true)]
    pub kick_speed: Option<f64>,

    /// Gravity turn: pitch-over angle from the vertical, degrees.
    #[arg(long, value_parser = units::parse_degrees, value_name = "DEG", allow_hyphen_values = true)]
    pub kick_angle: Option<f64>,

    /// Engine cut-off rule.
    #[arg(long, value_enum)]
    pub cutoff: Option<CutoffArg>,

    /// Throttle down to hold the thrust acceleration at or below this many g0, e.g. 4 or 4g.
    #[arg(long, value_parser = units::parse_g, value_name = "G", allow_hyphen_values = true)]
    pub max_accel: Option<f64>,

    /// Throttle down to hold the dynamic pressure near or below this, e.g. 30kPa or 30000Pa.
    #[arg(long, value_parser = units::parse_pressure_or_pa, value_name = "PRESSURE", allow_hyphen_values = true)]
    pub max_q: Option<f64>,

    /// Integrator.
    #[arg(long, visible_alias = "method", value_enum, default_value = "dopri5")]
    pub integrator: Integrator,

    /// Relative tolerance of the adaptive integrator.
    #[arg(long, value_parser = units::parse_positive, default_value = "1e-9", allow_hyphen_values = true)]
    pub rtol: f64,

    /// Step of the fixed-step RK4 integrator, e.g. 0.1s.
    #[arg(long, value_parser = units::parse_duration_or_seconds, default_value = "0.1s", value_name = "TIME", allow_hyphen_values = true)]
    pub step: f64,

    /// Telemetry sample interval, e.g. 1s (events are always recorded).
    #[arg(long, value_parser = units::parse_duration_or_seconds, default_value = "1s", value_name = "TIME", allow_hyphen_values = true)]
    pub sample_interval: f64,

    /// Give up after this much flight time, e.g. 2h.
    #[arg(long, value_parser = units::parse_duration_or_seconds, default_value = "86400s", value_name = "TIME", allow_hyphen_values = true)]
    pub max_time: f64,
}

/// Options of `ascent tune`: the flight flags of `simulate` (its `-o` is
/// the tuned vehicle file here) and the search's own.
#[derive(Debug, Clone, Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub flight: FlightArgs,

    #[command(flatten)]
    pub search: SearchArgs,
}

/// The flags of a tuning search (`tune`, and each tune of `payload`).
#[derive(Debug, Clone, Args)]
pub struct SearchArgs {
    /// Largest miss of each target apsis that counts as reached, e.g. 1km.
    #[arg(long, value_parser = units::parse_length, default_value = "1km", value_name = "DIST", allow_hyphen_values = true)]
    pub tolerance: f64,

    /// Largest number of flights the search may fly.
    #[arg(long, default_value_t = TuneOptions::default().max_flights, value_name = "N")]
    pub max_flights: usize,

    /// Reject flights whose maximum dynamic pressure exceeds this, e.g. 30kPa
    /// (a judgement: --max-q throttles instead).
    #[arg(long, value_parser = units::parse_pressure_or_pa, value_name = "PRESSURE", allow_hyphen_values = true)]
    pub reject_q: Option<f64>,

    /// Reject flights whose thrust acceleration exceeds this many g0
    /// (a judgement: --max-accel throttles instead).
    #[arg(long, value_parser = units::parse_g, value_name = "G", allow_hyphen_values = true)]
    pub reject_accel: Option<f64>,

    /// Worker threads for the independent flights (default: the machine's cores); the answer does not depend on it.
    #[arg(long, value_parser = parse_threads, value_name = "N")]
    pub threads: Option<usize>,

    #[command(flatten)]
    pub work: WorkArgs,
}

/// Options of `ascent optimize`: the flight flags of `simulate` (its `-o`
/// is the optimal vehicle file here) and the optimiser's own.
#[derive(Debug, Clone, Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub flight: FlightArgs,

    #[command(flatten)]
    pub maps: MapArgs,

    /// Pitch knots between the vertical rise and the last stage's ignition.
    #[arg(long, default_value_t = ascent_core::optimize::OptimizeOptions::default().knots_before, value_name = "N")]
    pub knots: usize,

    /// Pitch knots over the last stage's burn.
    #[arg(long, default_value_t = ascent_core::optimize::OptimizeOptions::default().knots_last, value_name = "N")]
    pub knots_last: usize,

    /// Largest number of SQP iterations.
    #[arg(long, default_value_t = ascent_core::optimize::OptimizeOptions::default().sqp.max_iterations, value_name = "N")]
    pub max_iterations: usize,

    /// Worker threads for the independent flights (default: the machine's cores); the answer does not depend on it.
    #[arg(long, value_parser = parse_threads, value_name = "N")]
    pub threads: Option<usize>,
}

/// Help of `-o` for `ascent optimize`.
pub const OPTIMIZE_OUTPUT_HELP: &str =
    "Write the optimal vehicle file here: the input with [mission] set to the optimal pitch table and timed cut-off ('-' for stdout; the summary then goes to stderr)";

/// Help of `-o` for `ascent tune` (the flag is `simulate`'s, whose help speaks of telemetry).
pub const TUNE_OUTPUT_HELP: &str =
    "Write the tuned vehicle file here: the input with [mission] set to the tuned flight ('-' for stdout; the summary then goes to stderr)";

/// Options of `ascent payload`: `tune`'s (the flight flags of `simulate`
/// and the search's own) and the payload search's.
#[derive(Debug, Clone, Args)]
pub struct PayloadArgs {
    #[command(flatten)]
    pub flight: FlightArgs,

    #[command(flatten)]
    pub search: SearchArgs,

    /// The answer's flight (the largest payload, its tuned or optimal ascent) on a map.
    #[command(flatten)]
    pub maps: MapArgs,

    /// Stop when the payload is known to this, e.g. 1kg (default: the larger of 1 kg and 0.1 %).
    #[arg(long, value_parser = units::parse_mass, value_name = "KG", allow_hyphen_values = true)]
    pub resolution: Option<f64>,

    /// Most tunes the payload search may fly.
    #[arg(long, default_value_t = PayloadOptions::default().max_tunes, value_name = "N")]
    pub max_tunes: usize,

    /// What flies each payload: the optimal ascent (default) or the file's program tuned
    /// (`--method` is the integrator's, so this is `--ascent`).
    #[arg(long, value_enum, default_value_t = PayloadMethodArg::Optimal, value_name = "HOW")]
    pub ascent: PayloadMethodArg,
}

/// Help of `-o` for `ascent payload`.
pub const PAYLOAD_OUTPUT_HELP: &str =
    "Write the tuned vehicle file carrying the payload found: the input with [payload] and [mission] set ('-' for stdout; the summary then goes to stderr)";

/// Options of `ascent budget`.
#[derive(Debug, Clone, Args)]
pub struct BudgetArgs {
    #[command(flatten)]
    pub mission: MissionArgs,

    /// Add a Hohmann transfer (S2-3.13..3.18) from the target orbit to a circular orbit at this altitude, e.g. 500km.
    #[arg(long, value_parser = units::parse_altitude, value_name = "ALT", allow_hyphen_values = true)]
    pub transfer_to: Option<f64>,

    /// Instead of a target: split this dv optimally between the file's stages (S2-5.30), e.g. 10km/s.
    #[arg(long, value_parser = units::parse_positive_speed, value_name = "SPEED", allow_hyphen_values = true)]
    pub dv: Option<f64>,
}

/// `--dry-run` and `--quiet`: the work estimate of `sweep`, `montecarlo`,
/// `tune` and `payload`.
#[derive(Debug, Clone, Copy, Args)]
pub struct WorkArgs {
    /// Only estimate the work: fly the first flights, print the flight count
    /// and the estimated CPU and wall time on stderr, and exit 0 without
    /// writing any output.
    #[arg(long)]
    pub dry_run: bool,

    /// Do not print the work estimate that precedes a run estimated to take
    /// more than a minute (--dry-run prints it regardless).
    #[arg(long)]
    pub quiet: bool,
}

/// A shard: the K-th (0-based) of N slices of the flights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub k: u64,
    /// Number of shards.
    pub n: u64,
}

/// `K/N` with 0 ≤ K < N.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s.split_once('/').ok_or("expected K/N, e.g. 0/4 (K from 0 to N-1)")?;
    let k: u64 = k.trim().parse().map_err(|_| format!("K = {}: not a whole number", echo(k)))?;
    let n: u64 = n.trim().parse().map_err(|_| format!("N = {}: not a whole number", echo(n)))?;
    if n == 0 || k >= n {
        return Err(format!("{k}/{n}: K must be from 0 to N-1 (0-based, as Slurm's and Kubernetes' indices)"));
    }
    Ok(Shard { k, n })
}

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=256).contains(&n) => Ok(n),
        _ => Err(format!("{}: must be a whole number from 1 to 256", echo(s))),
    }
}

/// The flags `sweep` and `montecarlo` share.
#[derive(Debug, Clone, Args)]
pub struct CampaignArgs {
    #[command(flatten)]
    pub mission: MissionArgs,

    #[command(flatten)]
    pub path: PathArgs,

    /// Write the per-flight CSV here ('-' for stdout).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Fly only the K-th of N contiguous slices of the flights (0-based K).
    /// The shards' CSVs, concatenated in shard order, are the unsharded CSV
    /// (the header is written by shard 0 only).
    #[arg(long, value_parser = parse_shard, value_name = "K/N")]
    pub shard: Option<Shard>,

    /// Worker threads (default: the machine's cores). The output does not depend on it.
    #[arg(long, value_parser = parse_threads, value_name = "N")]
    pub threads: Option<usize>,

    /// Relative tolerance of the integrator.
    #[arg(long, value_parser = units::parse_positive, default_value = "1e-9", allow_hyphen_values = true)]
    pub rtol: f64,

    /// Give up on a flight after this much flight time, e.g. 2h.
    #[arg(long, value_parser = units::parse_duration_or_seconds, default_value = "86400s", value_name = "TIME", allow_hyphen_values = true)]
    pub max_time: f64,

    /// Also draw the campaign page here (SVG, '-' for stdout): final orbits by
    /// outcome, histograms of the propellant margin and inclination, and the
    /// margin against a sweep's one or two parameters. Drawn from the rows the
    /// CSV gets, in flat memory; a shard draws the flights it flew.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub work: WorkArgs,
}

/// Options of `ascent sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub campaign: CampaignArgs,

    /// FIELD=START:STOP:N: N values of a numeric field of the vehicle or mission,
    /// by its vehicle-file key path in the key's unit (mission.guidance.tau_s=100:250:16,
    /// payload.mass_kg=1000:3000:11, stage[1].propellant_kg=…, stage.core.dry_mass_kg=…,
    /// stage[0].engines[0].isp_vac_s=…, mission.launch.latitude_deg=…). Repeat for a grid;
    /// the last --vary varies fastest.
    #[arg(long, required = true, value_name = "FIELD=START:STOP:N")]
    pub vary: Vec<String>,
}

/// `sweep --json`, as its `--help` says it.
pub const SWEEP_JSON_HELP: &str = "Print the campaign's summary as JSON on stdout (the grid, the flights \
    flown, their outcomes, where the rows went); the per-flight CSV goes to -o only, and without -o \
    it is not written. Errors too come as one JSON object on stdout.";

fn parse_count(s: &str) -> Result<u64, String> {
    match s.parse::<u64>() {
        Ok(n) if n <= MAX_FLIGHTS => Ok(n),
        _ => Err(format!("{}: must be a whole number from 0 to {MAX_FLIGHTS}", echo(s))),
    }
}

/// `montecarlo --json`, as its `--help` says it.
pub const MONTECARLO_JSON_HELP: &str = "Print the summary as JSON on stdout (the document --summary-json \
    writes) instead of the text; the per-flight CSV goes to -o. Errors too come as one JSON object on stdout.";

/// Options of `ascent montecarlo`.
#[derive(Debug, Clone, Args)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    pub campaign: CampaignArgs,

    /// The dispersions file (TOML, [[dispersion]] tables; see README, "Monte Carlo").
    #[arg(long, value_name = "FILE")]
    pub dispersions: PathBuf,

    /// Number of flights (of the whole campaign; a shard flies its slice).
    #[arg(short = 'n', long = "flights", value_parser = parse_count, value_name = "N")]
    pub flights: u64,

    /// Seed of the counter-based random stream.
    #[arg(long, value_name = "S")]
    pub seed: u64,

    /// Also write the summary as JSON here.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,

    /// Fly every separated stage and jettisoned part of every flight to the
    /// ground (as `simulate --drop-zones`): each item's impact footprint in
    /// the summary (mean point, east/north covariance, 1σ/2σ/3σ ellipses).
    #[arg(long)]
    pub drop_zones: bool,

    /// A directory of wind profile files (each as --wind's): every flight
    /// flies one drawn at random (from the seed and its index) in place of
    /// the mission's wind; mission.wind.scale still scales it.
    #[arg(long, value_name = "DIR")]
    pub wind_set: Option<PathBuf>,

    /// With --drop-zones: write the impact points and the 1σ/2σ/3σ ellipses
    /// (polygons) here as KML 2.2 ('-' for stdout).
    #[arg(long, value_name = "FILE.kml", requires = "drop_zones")]
    pub kml: Option<PathBuf>,

    /// With --drop-zones: the same map as GeoJSON (RFC 7946; '-' for stdout).
    #[arg(long, value_name = "FILE.geojson", requires = "drop_zones")]
    pub geojson: Option<PathBuf>,
}
