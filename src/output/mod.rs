//! Outputs that never lose or damage a file, the check that no output is
//! an input or another output, and standard streams whose failures are
//! reported.
//!
//! **Claims.** Every file a command reads (the vehicle file, the dispersions
//! file: [`claim_input`], called by `input::read_input`) and every output it
//! opens (`-o`, `--plot`, `--summary-json`: [`claim`]) is recorded for the
//! run. An output is refused (exit 2, the message naming both roles) when it
//! is an input or another output: the same device and inode after following
//! links (so a hard link, a symlink, `./x` and `sub/../x` are all caught),
//! or, for a file not there yet, the same directory and name. Two outputs on
//! stdout are refused too. The commands claim all their outputs before they
//! create any, and before any flight.
//!
//! **Opening** ([`create_for`]) depends on what stands at the path:
//! - `-`: standard output;
//! - a directory, or a path whose directory is missing: refused, exit 2;
//! - a device, FIFO or socket: written through, never replaced;
//! - a symlink: followed, so the target is replaced and the link kept;
//! - a regular file or nothing: written to a temporary file beside the
//!   target and renamed over it when complete, so a failed or interrupted
//!   run never leaves half a file. The temporary file gets the existing
//!   file's mode and owner.
//! - where renaming would lose something (a hard-linked target: its other
//!   names would keep the old contents; a writable file in a read-only
//!   directory; a file whose owner this user cannot give a new file), the
//!   output is **staged**: written whole to a private temporary file beside
//!   the target, or in `$TMPDIR` where that cannot be made, and only when
//!   complete copied into the target. The copy-in holds an exclusive `flock`
//!   on the target (concurrent writers take turns, and the last leaves its
//!   whole result), reserves the new size first (`fallocate`: a full disk
//!   or a file-size limit fails before a byte of the old content changes),
//!   then writes, truncates to the new length and `fsync`s. SIGINT, SIGTERM
//!   and SIGHUP are deferred during the copy-in (the cleanup thread below
//!   waits for it), so the file holds either its old content or the whole
//!   new one. Only SIGKILL or a crash of the machine inside the copy-in
//!   itself can leave a mix.
//!
//! **Temporary files** are named `.ascent-PID-N.tmp` and made with
//! `O_EXCL` (a name in use is retried with another N), and are locked
//! (`flock`) by the run that writes them. Before making one in a directory,
//! a run removes the files of that exact pattern there whose PID is no
//! longer running, that belong to this user and that nobody holds locked:
//! what a run killed by SIGKILL left.
//!
//! **Signals.** [`init`], first thing in `main`, installs the cleanup for
//! SIGINT, SIGTERM and SIGHUP, for those not ignored when the program
//! started (as GNU sort does: `nohup` and a script's background job keep
//! their run). On one of them it removes the pending temporary files and
//! ends the run by that signal. SIGXFSZ is ignored, so that a write beyond
//! the file-size limit is an error (`File too large`) that cleans up
//! instead of a death that leaves a temporary file.
//!
//! **Streams.** A write to stdout that fails is an error: a broken pipe
//! ([`is_broken_pipe`]) makes `main` end the run quietly with status 141
//! (128 + SIGPIPE, as a program killed by SIGPIPE); any other error, such
//! as a stdout closed when the program started (`>&-`; noticed on Linux
//! before the Rust runtime points fd 1 at `/dev/null`, so that no file
//! opened later can become fd 1), is one line on stderr and exit 1.
//! A closed or failing stderr has nowhere to report to and is ignored.
//!
//! Every message names the user's path, never the temporary file.

use crate::message::bad_flag;
use anyhow::{Context, Result};
use std::fs::{File, Metadata, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Temporary files not yet renamed into place or copied in: removed if a
/// signal ends the run. Held while a file is renamed or copied into place,
/// so a signal waits for that to finish.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Whether stdout (fd 1) was closed when the program started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

// ---------------------------------------------------------------- claims

/// What an output is, for messages and JSON errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Role {
    /// The flag's long name, the JSON error's `field` (`--output`).
    pub flag: &'static str,
    /// The flag as messages show it (`-o`).
    pub shown: &'static str,
    /// What it carries (`CSV`, `tuned vehicle file`, `page`, `JSON summary`).
    pub what: &'static str,
}

/// `-o` of `simulate`, `sweep` and `montecarlo`.
pub const CSV: Role = Role { flag: "--output", shown: "-o", what: "CSV" };
/// `-o` of `optimize`.
pub const OPTIMAL_VEHICLE: Role = Role { flag: "--output", shown: "-o", what: "optimal vehicle file" };
/// `-o` of `tune` and `payload`.
pub const TUNED_VEHICLE: Role = Role { flag: "--output", shown: "-o", what: "tuned vehicle file" };
/// `--plot`.
pub const PLOT: Role = Role { flag: "--plot", shown: "--plot", what: "page" };
/// `--kml` of `simulate`.
pub const KML: Role = Role { flag: "--kml", shown: "--kml", what: "KML map" };
/// `--geojson` of `simulate`.
pub const GEOJSON: Role = Role { flag: "--geojson", shown: "--geojson", what: "GeoJSON map" };
/// A page of `man --all DIR`.
pub const MAN_PAGE: Role = Role { flag: "--all", shown: "--all", what: "manual page" };
/// `--summary-json` of `montecarlo`.
pub const SUMMARY_JSON: Role = Role { flag: "--summary-json", shown: "--summary-json", what: "JSON summary" };

/// A file of this run: read, or to be written.
enum Claim {
    Input {
        /// `vehicle file`.
        what: &'static str,
        /// As the user named it (`stdin` for `-`).
        shown: String,
        /// Device and inode of what was read.
        id: Option<(u64, u64)>,
        /// Read from standard input.
        stdin: bool,
    },
    Output {
        role: Role,
        shown: String,
        /// `-`.
        stdout: bool,
        /// Device and inode, when the file exists.
        id: Option<(u64, u64)>,
        /// The directory (links resolved) and name it will have.
        key: Option<PathBuf>,
    },
}

static CLAIMS: Mutex<Vec<Claim>> = Mutex::new(Vec::new());

fn claims() -> MutexGuard<'static, Vec<Claim>> {
    CLAIMS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Record an input: `what` it is (`vehicle file`), the name shown for it,
/// and the metadata of the file as opened (`None` for stdin: its own is
/// taken, so `ascent simulate - < v.toml -o v.toml` is caught too).
pub fn claim_input(what: &'static str, shown: &str, meta: Option<&Metadata>) {
    let stdin = meta.is_none();
    let id = match meta {
        Some(m) => sys::id(m),
        None => sys::stdin_id(),
    };
    claims().push(Claim::Input { what, shown: shown.to_string(), id, stdin });
}

/// What the input already read from standard input is, if any (`vehicle file`).
pub fn stdin_input() -> Option<&'static str> {
    claims().iter().find_map(|c| match c {
        Claim::Input { what, stdin: true, .. } => Some(*what),
        _ => None,
    })
}

/// Claim `path` as the output of `role`: refused (exit 2) when it is an
/// input, another output, a directory, or in a directory that does not
/// exist. Nothing is created. Claiming the same path for the same role
/// again is a no-op ([`create_for`] claims what it opens).
pub fn claim(path: &Path, role: Role) -> Result<()> {
    let shown = path.display().to_string();
    let mut all = claims();
    let mine = |c: &Claim| matches!(c, Claim::Output { role: r, shown: s, .. } if *r == role && *s == shown);
    if all.iter().any(mine) {
        return Ok(());
    }
    // Messages cut a long path (issue 23: no value echoed whole); the claim
    // keeps it whole, to tell one path from another.
    let said = crate::message::echo(&shown);
    let refuse = |message: String| bad_flag(role.flag, &shown, message);
    if path.as_os_str() == "-" {
        for c in all.iter() {
            if let Claim::Output { role: other, stdout: true, .. } = c {
                return refuse(format!(
                    "{} -: the {} already goes to stdout ({} -)",
                    role.shown, other.what, other.shown
                ));
            }
        }
        all.push(Claim::Output { role, shown, stdout: true, id: None, key: None });
        return Ok(());
    }
    let target = follow_links(path);
    let existing = std::fs::metadata(&target).ok();
    let dir = parent_dir(&target);
    match &existing {
        Some(m) if m.is_dir() => return refuse(format!("{} {said}: is a directory", role.shown)),
        Some(_) => {}
        None => match std::fs::metadata(&dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return refuse(format!(
                    "{} {said}: {} is not a directory",
                    role.shown,
                    crate::message::echo(dir.display())
                ))
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound || e.raw_os_error() == Some(sys::ENOTDIR) => {
                return refuse(format!(
                    "{} {said}: no such directory {}",
                    role.shown,
                    crate::message::echo(dir.display())
                ))
            }
            // Not ours to judge (a directory this user may not search):
            // creating the file reports it.
            Err(_) => {}
        },
    }
    let id = existing.as_ref().and_then(sys::id);
    let key = std::fs::canonicalize(&dir).ok().zip(target.file_name()).map(|(d, n)| d.join(n));
    for c in all.iter() {
        match c {
            Claim::Input { what, shown: input, id: Some(i), .. } if id == Some(*i) => {
                return refuse(format!(
                    "{} {said}: this is the {what} {}; refusing to overwrite it",
                    role.shown,
                    crate::message::echo(input)
                ));
            }
            Claim::Output { role: other, id: oid, key: okey, stdout: false, .. }
                if (id.is_some() && id == *oid) || (key.is_some() && key == *okey) =>
            {
                return refuse(format!("{} {said}: is also the {} output ({})", role.shown, other.what, other.shown));
            }
            _ => {}
        }
    }
    all.push(Claim::Output { role, shown, stdout: false, id, key });
    Ok(())
}

/// The directory a path is in (`.` for a bare name).
fn parent_dir(p: &Path) -> PathBuf {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

// ---------------------------------------------------------------- outputs

/// An output being written: `Write` into it, then [`commit`](Output::commit).
/// Dropped without a commit, it leaves nothing behind and the target as it
/// was (a temporary file is removed).
pub struct Output {
    path: PathBuf,
    sink: Sink,
}

enum Sink {
    /// `-`.
    Stdout(io::Stdout),
    /// A temporary file beside the target, renamed over it.
    Replace { file: File, tmp: PathBuf, target: PathBuf, committed: bool },
    /// A private temporary file, copied into the target (opened here).
    Staged { file: File, tmp: PathBuf, target: File, committed: bool },
    /// A device, FIFO or socket, written through.
    Direct(File),
}

/// Claim ([`claim`]) and open the output of `role` at `path` (see the
/// module's rules).
pub fn create_for(path: &Path, role: Role) -> Result<Output> {
    claim(path, role)?;
    let shown = crate::message::echo(path.display());
    let output = |sink| Ok(Output { path: path.to_path_buf(), sink });
    if path.as_os_str() == "-" {
        return output(Sink::Stdout(io::stdout()));
    }
    let target = follow_links(path);
    let dir = parent_dir(&target);
    match std::fs::metadata(&target).ok() {
        Some(m) if !m.is_file() => {
            // A device, FIFO or socket: write through it.
            let file = OpenOptions::new().write(true).open(&target).with_context(|| format!("cannot write {shown}"))?;
            output(Sink::Direct(file))
        }
        Some(m) => {
            // Opening it for writing (without truncating) checks that the user
            // may write this file; it is also what a staged output is copied into.
            let direct =
                OpenOptions::new().write(true).open(&target).with_context(|| format!("cannot write {shown}"))?;
            if sys::links(&m) == 1 {
                match make_temp(&dir, true).with_context(|| format!("cannot create {shown}"))? {
                    Some((file, tmp)) if sys::copy_owner_and_mode(&file, &m) => {
                        return output(Sink::Replace { file, tmp, target, committed: false });
                    }
                    Some((file, tmp)) => {
                        drop(file);
                        forget_temp(&tmp, true);
                    }
                    None => {}
                }
            }
            // Hard-linked, read-only directory, or another owner: staged.
            let (file, tmp) = staging(&dir).with_context(|| format!("cannot write {shown}"))?;
            output(Sink::Staged { file, tmp, target: direct, committed: false })
        }
        None => match make_temp(&dir, false) {
            Ok(Some((file, tmp))) => output(Sink::Replace { file, tmp, target, committed: false }),
            Ok(None) => Err(io::Error::from(io::ErrorKind::PermissionDenied)).context(format!("cannot create {shown}")),
            Err(e) => Err(e).with_context(|| format!("cannot create {shown}")),
        },
    }
}

/// A private temporary file to stage an output in: beside the target, else
/// in `$TMPDIR`.
fn staging(dir: &Path) -> io::Result<(File, PathBuf)> {
    if let Some(t) = make_temp(dir, true)? {
        return Ok(t);
    }
    let tmpdir = std::env::temp_dir();
    match make_temp(&tmpdir, true) {
        Ok(Some(t)) => Ok(t),
        Ok(None) => Err(io::Error::new(
            io::ErrorKind::PermissionDenied,
            format!("no temporary file can be made beside it or in {}", tmpdir.display()),
        )),
        Err(e) => Err(io::Error::new(e.kind(), format!("cannot make a temporary file in {}: {e}", tmpdir.display()))),
    }
}

/// The path a chain of symlinks ends at (the path itself if it is not a link;
/// a dangling link's missing target, which is then created).
fn follow_links(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(t) if t.is_absolute() => p = t,
                Ok(t) => p = p.parent().map_or_else(|| t.clone(), |d| d.join(&t)),
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

/// The name of a temporary file of this run: `.ascent-PID-N.tmp`.
fn temp_name(pid: u32, n: u64) -> String {
    format!(".ascent-{pid}-{n}.tmp")
}

/// The PID in a name of [`temp_name`]'s exact pattern.
fn temp_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(".ascent-")?.strip_suffix(".tmp")?;
    let (pid, n) = rest.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.len() <= 20 && s.bytes().all(|b| b.is_ascii_digit());
    if !digits(pid) || !digits(n) {
        return None;
    }
    pid.parse().ok()
}

/// A number for a retried temporary name, unlike the last.
fn fresh_number() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos()));
    h.finish() >> 1
}

/// A new temporary file in `dir` (`private`: mode 0600 until it is given
/// its target's), locked and on the pending list. `Ok(None)`: no file can
/// be made in `dir` (read-only, not this user's).
fn make_temp(dir: &Path, private: bool) -> io::Result<Option<(File, PathBuf)>> {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    remove_stale(dir);
    let pid = std::process::id();
    let mut opts = OpenOptions::new();
    opts.read(true).write(true).create_new(true);
    sys::private_mode(&mut opts, private);
    // Under the lock: a signal finds the file made and listed, or not made.
    let mut pending = pending();
    for attempt in 0..64 {
        let n = if attempt == 0 { u64::from(COUNTER.fetch_add(1, Ordering::Relaxed)) } else { fresh_number() };
        let tmp = dir.join(temp_name(pid, n));
        match opts.open(&tmp) {
            Ok(f) => {
                sys::lock(&f, false);
                pending.push(tmp.clone());
                return Ok(Some((f, tmp)));
            }
            // Left by an earlier process of the same PID, or a race: another name.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) if sys::cannot_make_here(&e) => return Ok(None),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(io::ErrorKind::AlreadyExists, "no free temporary name"))
}

/// Remove what runs that died without cleaning up (SIGKILL) left in `dir`:
/// files named by [`temp_name`]'s exact pattern whose PID is gone, that are
/// this user's and that no process holds locked. Once per directory.
fn remove_stale(dir: &Path) {
    static DONE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    {
        let mut done = DONE.lock().unwrap_or_else(|e| e.into_inner());
        if done.iter().any(|d| d == dir) {
            return;
        }
        done.push(dir.to_path_buf());
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let me = std::process::id();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_pid) else { continue };
        if pid == me || !sys::process_is_gone(pid) {
            continue;
        }
        let path = entry.path();
        if sys::unlocked_and_mine(&path) {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// Take `tmp` off the pending list, removing the file if asked.
fn forget_temp(tmp: &Path, remove: bool) {
    let mut pending = pending();
    if remove {
        let _ = std::fs::remove_file(tmp);
    }
    pending.retain(|p| p != tmp);
}

/// Point closed standard descriptors (fds 0, 1, 2) at `/dev/null`, noting
/// which were closed, so that no file opened later becomes one of them. The
/// binary runs it before `main`; `init` (first thing in `main`) runs it again (idempotent).
pub extern "C" fn standard_fds() {
    sys::standard_fds();
}

/// Set up the process: note a stdout closed at start, install the cleanup
/// of temporary files for SIGINT, SIGTERM and SIGHUP (those not ignored at
/// start), and ignore SIGXFSZ (see the module's docs). First thing in `main`.
pub fn init() {
    standard_fds();
    if sys::CLOSED_AT_START.load(Ordering::Relaxed) & 2 != 0 {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
    sys::ignore_file_size_signal();
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let signals: Vec<i32> = [SIGINT, SIGTERM, SIGHUP].into_iter().filter(|s| !sys::ignored(*s)).collect();
    if signals.is_empty() {
        return;
    }
    // `signal-hook` runs this on its own thread, where removing files is
    // safe (a raw signal handler may not allocate or lock).
    if let Ok(mut signals) = signal_hook::iterator::Signals::new(&signals) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Held until the process ends: no rename or copy-in can start
                // after this, and one under way finishes first.
                let pending = pending();
                for p in pending.iter() {
                    let _ = std::fs::remove_file(p);
                }
                let _ = signal_hook::low_level::emulate_default_handler(sig);
                std::process::exit(128 + sig);
            }
        });
    }
}

/// Copy the `len` bytes of `src` into `dst` from its start and cut `dst`
/// there; the new size is reserved first, so running out of room fails
/// before the old content is touched.
fn copy_in(src: &mut File, dst: &mut File, len: u64) -> io::Result<()> {
    let old = dst.metadata()?.len();
    if len > old {
        if let Err(e) = sys::reserve(dst, len) {
            let _ = dst.set_len(old);
            return Err(e);
        }
    }
    src.seek(SeekFrom::Start(0))?;
    dst.seek(SeekFrom::Start(0))?;
    let copied = io::copy(&mut src.take(len), dst)?;
    if copied != len {
        return Err(io::Error::new(io::ErrorKind::UnexpectedEof, "the staged output shrank"));
    }
    dst.set_len(len)?;
    dst.sync_all()
}

impl Output {
    /// The path the user gave.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Finish the output: everything written reaches its place (the
    /// temporary file is renamed over the target, or copied into it).
    pub fn commit(mut self) -> Result<()> {
        let shown = crate::message::echo(self.path.display());
        match &mut self.sink {
            Sink::Stdout(out) => {
                if STDOUT_CLOSED.load(Ordering::Relaxed) {
                    return Err(stdout_closed()).context("cannot write to stdout");
                }
                out.flush().context("cannot write to stdout")
            }
            Sink::Direct(file) => file.flush().with_context(|| format!("cannot write {shown}")),
            Sink::Replace { file, tmp, target, committed } => {
                file.flush().with_context(|| format!("cannot write {shown}"))?;
                file.sync_all().ok();
                // Under the lock, so a signal either finds the temporary file
                // still pending (and removes it) or finds it renamed and gone
                // from the list.
                let mut pending = pending();
                let renamed = std::fs::rename(&*tmp, &*target);
                if renamed.is_ok() {
                    *committed = true;
                    pending.retain(|p| p != tmp);
                }
                drop(pending);
                renamed.with_context(|| format!("cannot write {shown}"))
            }
            Sink::Staged { file, tmp, target, committed } => {
                file.flush().with_context(|| format!("cannot write {shown}"))?;
                let len = file.stream_position().with_context(|| format!("cannot write {shown}"))?;
                // One writer at a time; a signal meanwhile ends the run as usual.
                sys::lock(target, true);
                // From here to the end of the copy a signal waits (its
                // cleanup takes this lock first).
                let mut pending = pending();
                let copied = copy_in(file, target, len);
                let _ = std::fs::remove_file(&*tmp);
                pending.retain(|p| p != tmp);
                *committed = true;
                drop(pending);
                copied.with_context(|| format!("cannot write {shown}"))
            }
        }
    }
}

fn stdout_closed() -> io::Error {
    io::Error::from_raw_os_error(sys::EBADF)
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Stdout(_) if STDOUT_CLOSED.load(Ordering::Relaxed) => Err(stdout_closed()),
            Sink::Stdout(out) => out.write(buf),
            Sink::Direct(file) | Sink::Replace { file, .. } | Sink::Staged { file, .. } => file.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Stdout(_) if STDOUT_CLOSED.load(Ordering::Relaxed) => Err(stdout_closed()),
            Sink::Stdout(out) => out.flush(),
            Sink::Direct(file) | Sink::Replace { file, .. } | Sink::Staged { file, .. } => file.flush(),
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        match &self.sink {
            Sink::Replace { tmp, committed: false, .. } | Sink::Staged { tmp, committed: false, .. } => {
                forget_temp(tmp, true)
            }
            _ => {}
        }
    }
}

/// Whether `e` is, or was caused by, a write to a pipe whose reader is gone
/// (`ascent … | head`): `main` ends such a run quietly with status 141.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(c);
        while let Some(err) = cause {
            if let Some(io) = err.downcast_ref::<io::Error>() {
                if io.kind() == io::ErrorKind::BrokenPipe || io.raw_os_error() == Some(sys::EPIPE) {
                    return true;
                }
                // The csv crate's errors, made io::Errors of kind Other.
                let inner = io.get_ref().and_then(|i| i.downcast_ref::<csv::Error>());
                if let Some(csv::ErrorKind::Io(i)) = inner.map(|c| c.kind()) {
                    if i.kind() == io::ErrorKind::BrokenPipe {
                        return true;
                    }
                }
            }
            cause = err.source();
        }
        false
    })
}

/// Write to stdout and flush. Any failure is an error: a broken pipe
/// ([`is_broken_pipe`]), a full disk, a stdout closed at start.
pub fn write_stdout(bytes: &[u8]) -> Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(stdout_closed()).context("cannot write to stdout");
    }
    let mut out = io::stdout().lock();
    out.write_all(bytes).and_then(|_| out.flush()).context("cannot write to stdout")
}

/// Write to stderr. A closed or failing stderr has nowhere left to report
/// to: the text is dropped rather than panicking as `eprint!` would.
pub fn write_stderr(bytes: &[u8]) {
    let mut err = io::stderr().lock();
    let _ = err.write_all(bytes).and_then(|_| err.flush());
}

#[cfg(unix)]
#[path = "sys_unix.rs"]
mod sys;
#[cfg(not(unix))]
#[path = "sys_other.rs"]
mod sys;

#[cfg(test)]
mod tests {
    use super::{temp_name, temp_pid};

    #[test]
    fn only_our_exact_temporary_names_are_recognised() {
        assert_eq!(temp_pid(&temp_name(4242, 7)), Some(4242));
        assert_eq!(temp_pid(".ascent-12-0.tmp"), Some(12));
        for other in
            [".ascent-12.tmp", ".ascent-12-0.tmp.bak", "x.ascent-12-0.tmp", ".ascent--0.tmp", ".ascent-1a-0.tmp"]
        {
            assert_eq!(temp_pid(other), None, "{other}");
        }
    }
}
