//! `ascent simulate`: fly the vehicle, write telemetry, print the summary.

use crate::cli::{bad, Loaded, MissionArgs, UpperArgs};
use crate::export::{self, text};
use crate::output;
use crate::units;
use anyhow::{Context, Result};
use ascent_core::flight::{self, Sample};
use ascent_core::integrate::Method;
use ascent_core::mission::{Cutoff, Guidance, KickTrigger, Mission, Options};
use ascent_core::studies::tune::Tuning;
use clap::{Args, ValueEnum};
use std::ops::ControlFlow;
use std::path::PathBuf;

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
    pub mission: MissionArgs,

    #[command(flatten)]
    pub upper: UpperArgs,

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

impl SimulateArgs {
    pub(crate) fn apply(&self, m: &mut Mission) -> Result<()> {
        match self.guidance {
            Some(GuidanceArg::Exponential) if !matches!(m.guidance, Guidance::Exponential(..)) => {
                m.guidance = Guidance::default();
            }
            Some(GuidanceArg::GravityTurn) if !matches!(m.guidance, Guidance::GravityTurn(..)) => {
                m.guidance = Guidance::GravityTurn(ascent_core::guidance::GravityTurn {
                    trigger: KickTrigger::Speed(50.0),
                    kick_angle_rad: 5f64.to_radians(),
                });
            }
            _ => {}
        }
        if let Some(tau) = self.tau {
            match &mut m.guidance {
                Guidance::Exponential(ascent_core::guidance::Exponential { tau_s }) => *tau_s = tau,
                _ => return bad("--tau applies to the exponential program (add --guidance exponential)"),
            }
        }
        if self.kick_speed.is_some() || self.kick_angle.is_some() {
            match &mut m.guidance {
                Guidance::GravityTurn(ascent_core::guidance::GravityTurn { trigger, kick_angle_rad }) => {
                    if let Some(v) = self.kick_speed {
                        *trigger = KickTrigger::Speed(v);
                    }
                    if let Some(a) = self.kick_angle {
                        *kick_angle_rad = a.to_radians();
                    }
                }
                _ => return bad("--kick-speed/--kick-angle apply to the gravity turn (add --guidance gravity-turn)"),
            }
        }
        self.upper.apply(m)?;
        if let Some(c) = self.cutoff {
            m.cutoff = match c {
                CutoffArg::Keplerian => Cutoff::Keplerian,
                CutoffArg::FlatField => Cutoff::FlatField,
            };
        }
        if let Some(a) = self.max_accel {
            m.throttle.max_acceleration_g = Some(a);
        }
        if let Some(q) = self.max_q {
            m.throttle.max_dynamic_pressure_pa = Some(q);
        }
        Ok(())
    }

    /// The solver options; telemetry is sampled only when `sampled`.
    pub(crate) fn options(&self, sampled: bool) -> Options {
        Options {
            method: match self.integrator {
                Integrator::Dopri5 => Method::DormandPrince45,
                Integrator::Rk4 => Method::Rk4 { step_s: self.step },
                Integrator::Dop853 => Method::DormandPrince853,
            },
            rtol: self.rtol,
            max_step_s: 100.0,
            max_time_s: self.max_time,
            sample_interval_s: sampled.then_some(self.sample_interval),
        }
    }
}

/// Run `ascent simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let loaded = args.mission.load()?;
    let mut mission = args.mission.mission(&loaded)?;
    args.apply(&mut mission)?;
    if let Err(e) = mission.validate() {
        return bad(format!("{}: mission: {e}", loaded.source));
    }
    // Validated as flown with -o: the sample interval is checked either way.
    if let Err(e) = args.options(true).validate() {
        return bad(format!("option {e}"));
    }
    let vehicle = &loaded.file.vehicle;
    let Outputs { file: output, mut plot, to_stdout } = args.open_outputs(&loaded, &mission, output::CSV)?;
    let shown = output.as_ref().map(|o| o.path().display().to_string()).unwrap_or_default();
    let cannot_write = |e: std::io::Error| anyhow::Error::new(e).context(format!("cannot write {shown}"));
    // Samples are made at the interval whether or not a CSV is written (the
    // summary's "why" lines read their highlights), and streamed: each row is
    // written as the flight makes it and nothing is kept, so memory stays flat
    // in flight length and sample count.
    let options = args.options(true);
    let names: Vec<String> = vehicle.stages.iter().map(|s| s.name.clone()).collect();
    let mut writer = output.map(|o| export::csv::TelemetryWriter::new(o, names));
    if let Some(w) = writer.as_mut() {
        w.write_header().map_err(cannot_write)?;
    }
    let mut highlights = text::Highlights::default();
    let mut write_error = None;
    let mut sink = |s: &Sample| {
        highlights.observe(s);
        if let Some(p) = plot.as_mut() {
            p.observe(s);
        }
        if let Some(w) = writer.as_mut() {
            if let Err(e) = w.write_row(s) {
                write_error = Some(e);
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    };
    let result = flight::simulate_with(vehicle, &mission, &options, &mut sink);
    if let Some(e) = write_error {
        return Err(cannot_write(e));
    }
    let flight = result.context("simulation failed")?;

    // Telemetry first: if it cannot be written, no summary claims success.
    if let Some(w) = writer {
        w.finish().map_err(cannot_write)?.commit()?;
    }
    if let Some(p) = plot {
        p.finish(&flight)?;
    }
    let text = summary(args, &loaded, &mission, &flight, highlights, args.output.is_some(), None)?;
    print_summary(&text, to_stdout)
}

/// The outputs of a flying command (`simulate`, `tune`, `payload`): `-o`
/// and `--plot`, opened by [`SimulateArgs::open_outputs`].
pub struct Outputs {
    /// `-o FILE`.
    pub file: Option<output::Output>,
    /// `--plot FILE.svg`.
    pub plot: Option<plot::Plot>,
    /// Whether either goes to stdout (the summary then goes to stderr).
    pub to_stdout: bool,
}

impl SimulateArgs {
    /// Open `-o` (whose contents are `role`'s: the CSV, or `tune`'s tuned
    /// vehicle file) and `--plot` before any work. Both are claimed first
    /// ([`output::claim`]): a path that is an input or the other output, or
    /// cannot be written, is refused before anything is created, and nothing
    /// is left there if the work fails.
    pub fn open_outputs(&self, loaded: &Loaded, mission: &Mission, role: output::Role) -> Result<Outputs> {
        if let Some(path) = &self.output {
            output::claim(path, role)?;
        }
        if let Some(path) = &self.plot {
            plot::claim(path)?;
        }
        let file = match &self.output {
            Some(path) => Some(output::create_for(path, role)?),
            None => None,
        };
        let plot = match &self.plot {
            Some(path) => Some(plot::open(path, loaded, mission)?),
            None => None,
        };
        let dash = |p: &Option<PathBuf>| p.as_ref().is_some_and(|p| p.as_os_str() == "-");
        Ok(Outputs { file, plot, to_stdout: dash(&self.output) || dash(&self.plot) })
    }
}

/// The summary on stdout, or on stderr when an output took stdout.
pub fn print_summary(text: &str, to_stdout: bool) -> Result<()> {
    if to_stdout {
        output::write_stderr(text.as_bytes());
        Ok(())
    } else {
        output::write_stdout(text.as_bytes())
    }
}

/// `--plot`: the flight page, opened before the flight (refused like `-o`),
/// fed every sample, written after it. `tune --plot` uses it as is:
/// [`open`](plot::open), [`Plot::observe`](plot::Plot::observe) in the
/// sink, [`Plot::finish`](plot::Plot::finish) with the flight.
pub mod plot {
    use crate::cli::{bad_flag, Loaded};
    use crate::output::{self, Output};
    use anyhow::Result;
    use ascent_core::flight::{Flight, Sample};
    use ascent_core::mission::Mission;
    use std::path::Path;

    /// Where the page goes and what it is built from.
    pub struct Plot {
        out: Output,
        #[cfg(feature = "plot")]
        page: crate::export::plot::flight::FlightPlot,
    }

    /// Claim the plot's output ([`output::claim`]; refused without the
    /// `plot` feature).
    pub fn claim(path: &Path) -> Result<()> {
        if !cfg!(feature = "plot") {
            let shown = path.display().to_string();
            return bad_flag("--plot", &shown, "--plot: this ascent was built without its `plot` feature");
        }
        output::claim(path, output::PLOT)
    }

    /// Claim ([`claim`]) and open the plot's output.
    pub fn open(path: &Path, loaded: &Loaded, mission: &Mission) -> Result<Plot> {
        claim(path)?;
        let out = output::create_for(path, output::PLOT)?;
        #[cfg(feature = "plot")]
        let page = {
            let vehicle = &loaded.file.vehicle;
            let names = vehicle.stages.iter().map(|s| s.name.clone()).collect();
            let title = format!("{} ({})", crate::cli::echo(&vehicle.name), loaded.source);
            crate::export::plot::flight::FlightPlot::new(title, &mission.body, names)
        };
        #[cfg(not(feature = "plot"))]
        let _ = (loaded, mission);
        Ok(Plot {
            out,
            #[cfg(feature = "plot")]
            page,
        })
    }

    impl Plot {
        /// One telemetry sample.
        pub fn observe(&mut self, _s: &Sample) {
            #[cfg(feature = "plot")]
            self.page.observe(_s);
        }

        /// Draw the page and write it through the safe output.
        pub fn finish(self, _flight: &Flight) -> Result<()> {
            #[cfg(feature = "plot")]
            {
                let svg = self.page.render(_flight)?;
                crate::export::plot::write_page(self.out, &svg)
            }
            #[cfg(not(feature = "plot"))]
            {
                drop(self.out);
                Ok(())
            }
        }
    }
}

/// The summary of `flight` as `ascent simulate` prints it (text, or JSON
/// with `--json`), with `tuning` added when given (`ascent tune`);
/// `csv_written` says whether telemetry went to a CSV file.
pub(crate) fn summary(
    args: &SimulateArgs,
    loaded: &Loaded,
    mission: &Mission,
    flight: &flight::Flight,
    highlights: text::Highlights,
    csv_written: bool,
    tuning: Option<&Tuning>,
) -> Result<String> {
    let vehicle = &loaded.file.vehicle;
    let integrator = match args.integrator {
        Integrator::Dopri5 => "dopri5",
        Integrator::Rk4 => "rk4",
        Integrator::Dop853 => "dop853",
    };
    Ok(if args.mission.json {
        export::json::flight_summary(&loaded.source, vehicle, mission, integrator, args.rtol, flight, tuning)?
    } else {
        let highlights = if text::needs_highlights(flight) { highlights } else { text::Highlights::default() };
        let solver = text::SolverSetting {
            integrator,
            tolerance: if args.integrator == Integrator::Rk4 {
                format!("step {} s", args.step)
            } else {
                format!("rtol {:e}", args.rtol)
            },
            csv_written,
        };
        let mut t = text::flight_summary(&loaded.source, vehicle, mission, flight, &highlights, &solver);
        if let Some(tuning) = tuning {
            t.push_str(&export::tuning::text(tuning));
        }
        t
    })
}
