//! The Unix side of `output`: descriptors, device and inode, modes and
//! owners, locks, signals and space reservation, through `libc`.

use std::fs::{File, Metadata, OpenOptions};
use std::io;
use std::os::fd::AsRawFd;
use std::os::unix::fs::{MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::Path;
use std::sync::atomic::{AtomicU8, Ordering};

pub const EBADF: i32 = libc::EBADF;
pub const EPIPE: i32 = libc::EPIPE;
pub const ENOTDIR: i32 = libc::ENOTDIR;

/// Bit `fd` set for each of fds 0, 1, 2 that was closed at start.
pub static CLOSED_AT_START: AtomicU8 = AtomicU8::new(0);

/// Point closed standard descriptors at `/dev/null`, so that no file
/// opened later becomes fd 0, 1 or 2, and note which were closed.
/// Runs before `main` (below), where the Rust runtime would already have
/// reopened them without a trace; again from `init` elsewhere.
pub extern "C" fn standard_fds() {
    for fd in 0..3 {
        // SAFETY: fcntl(F_GETFD) on any number only reads the table.
        if unsafe { libc::fcntl(fd, libc::F_GETFD) } == -1
            && io::Error::last_os_error().raw_os_error() == Some(libc::EBADF)
        {
            CLOSED_AT_START.fetch_or(1 << fd, Ordering::Relaxed);
            // SAFETY: a NUL-terminated path; the lowest free fd is `fd`.
            unsafe { libc::open(c"/dev/null".as_ptr(), libc::O_RDWR) };
        }
    }
}

// The binary (src/main.rs) runs `standard_fds` from `.init_array`, before
// the runtime's own check (which reopens a closed fd 1 silently): a
// `#[used]` static in this library could be dropped by the linker.

/// Whether `sig` was ignored (SIG_IGN) when the program started.
pub fn ignored(sig: i32) -> bool {
    // SAFETY: a zeroed sigaction is a valid out-parameter; a null new
    // action only reads the current one.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(sig, std::ptr::null(), &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN
    }
}

/// SIGXFSZ ignored: an oversize write fails with EFBIG instead.
pub fn ignore_file_size_signal() {
    // SAFETY: setting a signal's disposition to SIG_IGN.
    unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
}

/// Device and inode.
pub fn id(m: &Metadata) -> Option<(u64, u64)> {
    Some((m.dev(), m.ino()))
}

/// Device and inode of what stdin is.
pub fn stdin_id() -> Option<(u64, u64)> {
    use std::os::fd::AsFd;
    let fd = io::stdin().as_fd().try_clone_to_owned().ok()?;
    File::from(fd).metadata().ok().and_then(|m| id(&m))
}

/// How many names (hard links) the file has.
pub fn links(m: &Metadata) -> u64 {
    m.nlink()
}

/// A private temporary file (0600); otherwise the usual mode (0666 less umask).
pub fn private_mode(opts: &mut OpenOptions, private: bool) {
    if private {
        opts.mode(0o600);
    }
    opts.custom_flags(libc::O_CLOEXEC);
}

/// Errors that mean "no temporary file can be made in this directory".
pub fn cannot_make_here(e: &io::Error) -> bool {
    matches!(e.raw_os_error(), Some(libc::EACCES | libc::EPERM | libc::EROFS | libc::ENAMETOOLONG))
}

/// Give `file` the owner and mode of `m`; false if the owner cannot be kept.
pub fn copy_owner_and_mode(file: &File, m: &Metadata) -> bool {
    let Ok(mine) = file.metadata() else { return false };
    if (mine.uid(), mine.gid()) != (m.uid(), m.gid())
        && std::os::unix::fs::fchown(file, Some(m.uid()), Some(m.gid())).is_err()
    {
        return false;
    }
    file.set_permissions(std::fs::Permissions::from_mode(m.mode() & 0o7777)).is_ok()
}

/// An exclusive `flock`; `wait`: until it is free (else try once).
/// Where locks are not supported the file is used unlocked.
pub fn lock(f: &File, wait: bool) {
    let op = if wait { libc::LOCK_EX } else { libc::LOCK_EX | libc::LOCK_NB };
    loop {
        // SAFETY: flock on an open descriptor.
        let r = unsafe { libc::flock(f.as_raw_fd(), op) };
        if r == 0 || io::Error::last_os_error().raw_os_error() != Some(libc::EINTR) {
            return;
        }
    }
}

/// Reserve `len` bytes for `f` (its size becomes at least `len`).
/// A file system without `fallocate` is not an error.
pub fn reserve(f: &File, len: u64) -> io::Result<()> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        let Ok(len) = libc::off_t::try_from(len) else {
            return Err(io::Error::from_raw_os_error(libc::EFBIG));
        };
        loop {
            // SAFETY: fallocate on an open descriptor, mode 0.
            if unsafe { libc::fallocate(f.as_raw_fd(), 0, 0, len) } == 0 {
                return Ok(());
            }
            let e = io::Error::last_os_error();
            match e.raw_os_error() {
                Some(libc::EINTR) => continue,
                Some(libc::EOPNOTSUPP | libc::ENOSYS | libc::EINVAL) => return Ok(()),
                _ => return Err(e),
            }
        }
    }
    #[cfg(not(any(target_os = "linux", target_os = "android")))]
    {
        let _ = (f, len);
        Ok(())
    }
}

/// Whether no process has this PID.
pub fn process_is_gone(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else { return false };
    // SAFETY: signal 0 only checks that the process exists.
    pid > 0 && unsafe { libc::kill(pid, 0) } == -1 && io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// A regular file of this user that no process holds locked.
pub fn unlocked_and_mine(path: &Path) -> bool {
    let Ok(f) =
        OpenOptions::new().read(true).custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC).open(path)
    else {
        return false;
    };
    let Ok(m) = f.metadata() else { return false };
    // SAFETY: geteuid has no preconditions and cannot fail.
    let me = unsafe { libc::geteuid() };
    // SAFETY: flock on an open descriptor; the lock goes with `f`.
    m.is_file() && m.uid() == me && unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } == 0
}
