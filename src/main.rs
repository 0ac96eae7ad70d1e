//! `ascent`: fly a launch vehicle from the pad to orbit, and budget its Δv.
//! The program is the library's [`ascent::main`] (`src/lib.rs`); this file
//! only starts it.

use std::process::ExitCode;

// Closed standard descriptors are pointed at /dev/null before the Rust
// runtime's own check, which reopens a closed fd 1 without a trace (see
// `output::standard_fds`). Here, in the binary, so the linker keeps it.
#[cfg(any(target_os = "linux", target_os = "android", target_os = "freebsd"))]
#[used]
#[link_section = ".init_array"]
static STANDARD_FDS: extern "C" fn() = ascent::standard_fds;

fn main() -> ExitCode {
    ascent::main()
}
