//! Any bytes: if they are UTF-8 and load as a vehicle file, a bounded
//! `ascent tune` of it (16 flights of at most 2e4 s each) must return (a
//! tuning or a `TuneError`), never panic, and both must format.
#![no_main]

use ascent_core::Options;
use ascent_core::{tune::tune, tune::TuneOptions};
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some(f) = common::vehicle_file(data) else {
        return;
    };
    let options = TuneOptions {
        max_flights: 16,
        solver: Options { max_time_s: 2e4, ..Options::default() },
        ..TuneOptions::default()
    };
    match tune(&f.vehicle, &f.mission, &options) {
        Ok(t) => {
            let _ = format!("{t:?}");
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
