//! Any bytes as a command line: split at NUL bytes into arguments (any bytes,
//! UTF-8 or not), parsed by the binary's own clap definition and resolved
//! (mission flags against the embedded default vehicle, the mission's rules,
//! the solver options: `ascent::resolve_args`). Nothing is read, written or
//! flown; parsing, resolving and rendering the message must never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::ffi::OsStr;
use std::os::unix::ffi::OsStrExt;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let args: Vec<&OsStr> =
        if data.is_empty() { Vec::new() } else { data.split(|&b| b == 0).map(OsStr::from_bytes).collect() };
    let _ = ascent::resolve_args(args);
});
