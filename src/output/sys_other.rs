//! The side of `output` for systems without Unix calls: no device and
//! inode, no locks or signals; every check that needs them is skipped.

use std::fs::{File, Metadata, OpenOptions};
use std::io;
use std::path::Path;
use std::sync::atomic::AtomicU8;

pub const EBADF: i32 = 9;
pub const EPIPE: i32 = 32;
pub const ENOTDIR: i32 = 20;
pub static CLOSED_AT_START: AtomicU8 = AtomicU8::new(0);

pub fn standard_fds() {}

pub fn ignored(_sig: i32) -> bool {
    false
}

pub fn ignore_file_size_signal() {}

pub fn id(_m: &Metadata) -> Option<(u64, u64)> {
    None
}

pub fn stdin_id() -> Option<(u64, u64)> {
    None
}

pub fn links(_m: &Metadata) -> u64 {
    1
}

pub fn private_mode(_opts: &mut OpenOptions, _private: bool) {}

pub fn cannot_make_here(e: &io::Error) -> bool {
    e.kind() == io::ErrorKind::PermissionDenied
}

pub fn copy_owner_and_mode(file: &File, m: &Metadata) -> bool {
    file.set_permissions(m.permissions()).is_ok()
}

pub fn lock(_f: &File, _wait: bool) {}

pub fn reserve(_f: &File, _len: u64) -> io::Result<()> {
    Ok(())
}

pub fn process_is_gone(_pid: u32) -> bool {
    false
}

pub fn unlocked_and_mine(_path: &Path) -> bool {
    false
}
