//! What every command shares:
//!
//! - the "bad input" error, [`BadInput`] (exit 2, and the parts of a
//!   `--json` error: file, line, column, field, value), made by [`bad`] and
//!   [`bad_flag`]; and [`echo`], through which every message that repeats a
//!   user's value cuts a long one;
//! - reading an input file safely, [`read_input`]: a regular file of at
//!   most its [`InputKind`]'s size, or standard input once ([`one_stdin`]),
//!   claimed as an input so that no output may overwrite it; [`load`] reads
//!   and validates the vehicle file with it (`montecarlo` its dispersions
//!   file, with its own `InputKind`);
//! - the vehicle and mission flags, [`MissionArgs`] (flattened into every
//!   command's flags; `--json` is one of them), resolved against the loaded
//!   file into a validated `Mission`; and the vacuum-phase guidance flags,
//!   [`UpperArgs`] (`simulate`, and `tune` and `payload` through it).

use crate::output;
use crate::units;
use anyhow::Result;
use ascent_core::body::PRESETS;
use ascent_core::file::{self, VehicleFile};
use ascent_core::mission::{ClosedLoop, LaunchDirection, Mission, Target, Upper};
use clap::Args;
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Bad input or usage: the message goes to stderr and the exit code is 2.
/// The optional parts say where it is, for `--json` errors.
#[derive(Debug, Default)]
pub struct BadInput {
    /// The whole message.
    pub message: String,
    /// The file at fault, as the user named it.
    pub file: Option<String>,
    /// 1-based line in that file.
    pub line: Option<usize>,
    /// 1-based column in that file.
    pub column: Option<usize>,
    /// The field or flag at fault.
    pub field: Option<String>,
    /// The value at fault, as written, cut by [`echo`] when long (so that
    /// a JSON error object stays small).
    pub value: Option<String>,
}

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for BadInput {}

/// Return a bad-input error.
pub fn bad<T>(msg: impl Into<String>) -> Result<T> {
    Err(BadInput { message: msg.into(), ..BadInput::default() }.into())
}

/// A value the user gave, as every message of the binary echoes it: whole
/// up to 80 characters, else cut with its full length noted
/// ([`ascent_core::file::echo`], which the core's loader uses too). A 100 kB
/// `--vary` or `--body` would otherwise be printed whole, and more than once.
/// A value already cut (by this or by the core) is returned as it is, so a
/// value cut twice still notes its first length.
pub fn echo(value: impl fmt::Display) -> String {
    let text = value.to_string();
    if is_cut(&text) {
        return text;
    }
    match file::echo(&text) {
        std::borrow::Cow::Borrowed(_) => text,
        std::borrow::Cow::Owned(cut) => cut,
    }
}

/// Whether `text` is what [`file::echo`] makes of a long value: its first
/// [`file::MAX_ECHO_CHARS`] characters, then `… (N bytes)`.
fn is_cut(text: &str) -> bool {
    let Some((end, _)) = text.char_indices().nth(file::MAX_ECHO_CHARS) else { return false };
    let Some(n) = text[end..].strip_prefix("… (").and_then(|t| t.strip_suffix(" bytes)")) else { return false };
    !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())
}

/// `message` with every occurrence of `value` cut as [`echo`] cuts it: for
/// a message made elsewhere (the core's loaders, clap) that repeats the
/// value whole.
pub fn cut_in(message: &str, value: &str) -> String {
    let cut = echo(value);
    if cut == value {
        message.to_string()
    } else {
        message.replace(value, &cut)
    }
}

/// Return a bad-input error about a flag and its value. The value is
/// recorded cut ([`echo`]); `msg` must echo it through [`echo`] too.
pub fn bad_flag<T>(flag: &str, value: impl fmt::Display, msg: impl Into<String>) -> Result<T> {
    Err(BadInput {
        message: msg.into(),
        field: Some(flag.to_string()),
        value: Some(echo(value)),
        ..BadInput::default()
    }
    .into())
}

/// The longest input path shown whole in a message, bytes (Linux's
/// PATH_MAX: a longer one cannot be opened).
const MAX_PATH_SHOWN: usize = 4096;

/// The most a vehicle file may hold, bytes.
pub const MAX_VEHICLE_BYTES: u64 = 16 * 1024 * 1024;

/// The vehicle and the mission flags shared by `simulate` and `budget`.
#[derive(Debug, Clone, Args)]
pub struct MissionArgs {
    /// Vehicle file (TOML). Without it, the seed's Z-MAP Satellite Launch Kit
    /// embedded in the binary (vehicles/zmap.toml).
    pub vehicle: Option<PathBuf>,

    /// Central body: kerbin, kerbin-seed, earth, kerbin-exponential, earth-exponential, or the name of the file's own [body].
    #[arg(long)]
    pub body: Option<String>,

    /// Switch the body's rotation on (its own rate) ...
    #[arg(long, overrides_with = "no_rotation")]
    pub rotation: bool,

    /// ... or off.
    #[arg(long)]
    pub no_rotation: bool,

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

    /// Aerodynamic drag on (simulate: in the flight; budget: the drag-loss estimate, S2-4.27) ...
    #[arg(long, overrides_with = "no_drag")]
    pub drag: bool,

    /// ... or off (seed 000's final model). Default: the file's mission.
    #[arg(long)]
    pub no_drag: bool,
}

/// A loaded vehicle file and the name to show for it.
pub struct Loaded {
    /// The file's contents.
    pub file: VehicleFile,
    /// Where it came from (`vehicles/x.toml` or `embedded zmap.toml`).
    pub source: String,
    /// The text the file was loaded from (`ascent tune -o` edits it,
    /// keeping the user's comments and layout).
    pub text: String,
}

/// Read and validate the vehicle file (or the embedded default; `-` is
/// standard input), with [`read_input`].
pub fn load(path: Option<&Path>) -> Result<Loaded> {
    let (text, source) = match path {
        None => (file::ZMAP_TOML.to_string(), "embedded zmap.toml".to_string()),
        Some(p) => read_input(p, &VEHICLE_FILE)?,
    };
    match file::load_str(&text) {
        Ok(f) => Ok(Loaded { file: f, source, text }),
        Err(e) => Err(BadInput {
            message: format!("{source}: {e}"),
            file: Some(source.clone()),
            line: e.line,
            column: e.column,
            field: e.field.clone(),
            value: e.value.clone(),
        }
        .into()),
    }
}

/// A kind of input file: what it is called and the most it may hold.
pub struct InputKind {
    /// `vehicle file`.
    pub what: &'static str,
    /// The flag that names it (`--dispersions`), or `None` for the vehicle argument.
    pub flag: Option<&'static str>,
    /// The most it may hold, bytes (a multiple of 1 MiB).
    pub max_bytes: u64,
}

/// The vehicle file.
pub const VEHICLE_FILE: InputKind = InputKind { what: "vehicle file", flag: None, max_bytes: MAX_VEHICLE_BYTES };

/// The text of an input file (`-`: standard input) and the name to show for
/// it. Only a regular file is read, and at most `kind.max_bytes` of it: a
/// directory, device or FIFO is refused before anything is read from it
/// (opened non-blocking and checked again once open, so a FIFO swapped in
/// meanwhile cannot hang the run). The file is claimed as an input
/// ([`output::claim_input`]): no output of the run may be it. Standard
/// input is read once: a second input `-` is refused.
pub fn read_input(p: &Path, kind: &InputKind) -> Result<(String, String)> {
    let (bytes, shown) = if p.as_os_str() == "-" {
        if let Some(first) = output::stdin_input() {
            let flag = kind.flag.unwrap_or("VEHICLE");
            return bad_flag(
                flag,
                "-",
                format!("{flag} -: standard input is already read as the {first}; give the {} as a file", kind.what),
            );
        }
        let mut bytes = Vec::new();
        let stdin = std::io::stdin().lock();
        if let Err(e) = stdin.take(kind.max_bytes + 1).read_to_end(&mut bytes) {
            return bad_file("stdin", format!("stdin: cannot read: {e}"));
        }
        output::claim_input(kind.what, "stdin", None);
        (bytes, "stdin".to_string())
    } else {
        // A path longer than any the system opens (PATH_MAX) is cut too.
        let mut shown = p.display().to_string();
        if shown.len() > MAX_PATH_SHOWN {
            shown = echo(&shown);
        }
        (read_regular(p, &shown, kind)?, shown)
    };
    if bytes.len() as u64 > kind.max_bytes {
        return bad_file(&shown, too_big(&shown, kind));
    }
    match String::from_utf8(bytes) {
        Ok(t) => Ok((t, shown)),
        Err(_) => bad_file(&shown, format!("{shown}: not UTF-8 text")),
    }
}

/// Refuse, before anything is read, more than one of `inputs` (each its
/// flag, or `VEHICLE` for the vehicle argument, and path) being `-`:
/// standard input can be read only once.
pub fn one_stdin(inputs: &[(&str, Option<&Path>)]) -> Result<()> {
    let dashes: Vec<&str> =
        inputs.iter().filter(|(_, p)| p.is_some_and(|p| p.as_os_str() == "-")).map(|(f, _)| *f).collect();
    if let [first, second, ..] = dashes[..] {
        return bad_flag(
            second,
            "-",
            format!("{second} - and {first} -: standard input can be read only once; give one of them as a file"),
        );
    }
    Ok(())
}

fn bad_file<T>(file: &str, message: String) -> Result<T> {
    Err(BadInput { message, file: Some(file.to_string()), ..BadInput::default() }.into())
}

fn too_big(shown: &str, kind: &InputKind) -> String {
    format!("{shown}: larger than {} MiB, the most a {} may hold", kind.max_bytes >> 20, kind.what)
}

/// The bytes of a regular file, at most one more than the cap.
fn read_regular(p: &Path, shown: &str, kind: &InputKind) -> Result<Vec<u8>> {
    let not_regular = |m: &std::fs::Metadata| {
        format!("{shown}: not a regular file ({}); give a {}, or - for standard input", file_kind(m), kind.what)
    };
    let meta = match std::fs::metadata(p) {
        Ok(m) => m,
        Err(e) => return bad_file(shown, format!("{shown}: cannot read: {e}")),
    };
    if !meta.is_file() {
        return bad_file(shown, not_regular(&meta));
    }
    if meta.len() > kind.max_bytes {
        return bad_file(shown, too_big(shown, kind));
    }
    // Non-blocking, so that a FIFO swapped in since the check cannot hang the
    // open; the type is checked again on the opened file.
    let mut opts = std::fs::OpenOptions::new();
    opts.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.custom_flags(libc::O_NONBLOCK);
    }
    let f = match opts.open(p) {
        Ok(f) => f,
        Err(e) => return bad_file(shown, format!("{shown}: cannot read: {e}")),
    };
    let opened = match f.metadata() {
        Ok(m) if m.is_file() => m,
        Ok(m) => return bad_file(shown, not_regular(&m)),
        Err(e) => return bad_file(shown, format!("{shown}: cannot read: {e}")),
    };
    output::claim_input(kind.what, shown, Some(&opened));
    let mut bytes = Vec::new();
    if let Err(e) = f.take(kind.max_bytes + 1).read_to_end(&mut bytes) {
        return bad_file(shown, format!("{shown}: cannot read: {e}"));
    }
    Ok(bytes)
}

fn file_kind(m: &std::fs::Metadata) -> &'static str {
    let t = m.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a file"
}

impl MissionArgs {
    /// The vehicle file (see [`load`]) with `--payload` applied.
    pub fn load(&self) -> Result<Loaded> {
        let mut loaded = load(self.vehicle.as_deref())?;
        if let Some(p) = self.payload {
            loaded.file.vehicle.payload_kg = p;
            if let Err(e) = loaded.file.vehicle.validate() {
                return bad_flag("--payload", p, format!("--payload {p} kg: {e}"));
            }
        }
        Ok(loaded)
    }

    /// The file's mission with these flags applied; the result is validated.
    pub fn mission(&self, loaded: &Loaded) -> Result<Mission> {
        let f = &loaded.file;
        let mut m = f.mission.clone();
        let rotation = if self.rotation {
            true
        } else if self.no_rotation {
            false
        } else {
            f.rotation
        };
        let name = self.body.clone().unwrap_or_else(|| f.body_name.clone());
        match f.body(&name, rotation) {
            Some(b) => m.body = b,
            None => {
                let mut known: Vec<String> = PRESETS.iter().map(|s| s.to_string()).collect();
                if let Some(b) = &f.custom_body {
                    known.push(b.name.clone());
                }
                let known: Vec<String> = known.iter().map(echo).collect();
                let message = format!("--body {}: unknown body (known: {})", echo(&name), known.join(", "));
                return bad_flag("--body", &name, message);
            }
        }
        if let Some(h) = self.target_altitude {
            if self.target_apoapsis.is_some() || self.target_periapsis.is_some() {
                return bad("--target-altitude cannot be combined with --target-apoapsis/--target-periapsis");
            }
            m.target = Target::circular(h);
        }
        if let Some(a) = self.target_apoapsis {
            m.target.apoapsis_altitude_m = a;
            if self.target_periapsis.is_none() && m.target.periapsis_altitude_m > a {
                m.target.periapsis_altitude_m = a;
            }
        }
        if let Some(p) = self.target_periapsis {
            m.target.periapsis_altitude_m = p;
        }
        if self.drag {
            m.drag = true;
        } else if self.no_drag {
            m.drag = false;
        }
        if let Some(lat) = self.latitude {
            m.launch.latitude_rad = lat.to_radians();
        }
        if let Some(az) = self.azimuth {
            if self.inclination.is_some() {
                return bad("--azimuth cannot be combined with --inclination (the azimuth is solved from it)");
            }
            m.launch.azimuth_rad = az.to_radians();
            // An azimuth on the command line replaces the file's inclination.
            m.targeting.inclination_rad = None;
        }
        if let Some(i) = self.inclination {
            m.targeting.inclination_rad = Some(i.to_radians());
        }
        if self.southerly {
            m.targeting.direction = LaunchDirection::Southerly;
        }
        if let (Some(i), Err(e)) = (self.inclination, m.launch_azimuth()) {
            let lat = m.launch.latitude_rad.to_degrees();
            let message = if (0.0..=180.0).contains(&i) {
                format!(
                    "--inclination {i:.2} deg cannot be reached by a direct launch from latitude {lat:.2} deg: \
                     the inclination must be within {:.2} to {:.2} degrees",
                    lat.abs(),
                    180.0 - lat.abs()
                )
            } else {
                format!("--inclination {i}: {}", e.reason())
            };
            return bad_flag("--inclination", i, message);
        }
        if let Err(e) = m.validate() {
            return bad(format!("{}: mission: {e}", loaded.source));
        }
        Ok(m)
    }
}

/// The vacuum-phase guidance flags (`simulate`, and `tune` reuses them).
#[derive(Debug, Clone, Args)]
pub struct UpperArgs {
    /// Vacuum-phase guidance: `seed` (cut-off on apoapsis, coast,
    /// circularise) or `closed-loop` (to the target apsides and inclination
    /// in one burn). Default: the file's `[mission.upper]`, else seed.
    #[arg(long, value_parser = ["seed", "closed-loop"], value_name = "MODE")]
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

impl UpperArgs {
    /// Apply the flags to `m` (validate afterwards).
    pub fn apply(&self, m: &mut Mission) -> Result<()> {
        match self.upper.as_deref() {
            Some("seed") => {
                if self.engage_altitude.is_some() {
                    return bad("--engage-altitude needs --upper closed-loop");
                }
                m.targeting.upper = Upper::Seed;
            }
            Some(_) if !matches!(m.targeting.upper, Upper::ClosedLoop(_)) => {
                m.targeting.upper = Upper::ClosedLoop(ClosedLoop::default());
            }
            _ => {}
        }
        if self.coast {
            match &mut m.targeting.upper {
                Upper::ClosedLoop(c) => c.coast = true,
                Upper::Seed => return bad("--coast needs --upper closed-loop"),
            }
        }
        if let Some(h) = self.engage_altitude {
            match &mut m.targeting.upper {
                Upper::ClosedLoop(c) => c.engage_altitude_m = Some(h),
                Upper::Seed => return bad("--engage-altitude needs --upper closed-loop"),
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{cut_in, echo};

    #[test]
    fn echo_cuts_once_and_keeps_the_first_length() {
        assert_eq!(echo("mars"), "mars");
        let long = "é".repeat(50_000);
        let cut = echo(&long);
        assert!(cut.ends_with("… (100000 bytes)") && cut.chars().count() < 100, "{cut}");
        // Cut again (a value the core has cut already): unchanged.
        assert_eq!(echo(&cut), cut);
        assert_eq!(cut_in(&format!("kind = \"{long}\": unknown"), &long), format!("kind = \"{cut}\": unknown"));
        assert_eq!(cut_in("short", "mars"), "short");
    }
}
