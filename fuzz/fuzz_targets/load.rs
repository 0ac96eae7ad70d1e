//! Any bytes: if they are UTF-8, `ascent_core::load_str` must return (Ok or a
//! `LoadError`), never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = ascent_core::load_str(text) {
            // The message is part of the contract too: formatting it must not panic.
            let _ = e.to_string();
        }
    }
});
