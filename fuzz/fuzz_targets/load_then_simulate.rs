//! Any bytes: if they are UTF-8 and load as a vehicle file, a bounded flight
//! of it (2e4 s, samples every 10 s) must return (Ok or a `FlightError`),
//! never panic.
#![no_main]

use ascent_core::Options;
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some(f) = common::vehicle_file(data) else {
        return;
    };
    let options = Options { max_time_s: 2e4, sample_interval_s: Some(10.0), ..Options::default() };
    match ascent_core::simulate(&f.vehicle, &f.mission, &options) {
        Ok(flight) => {
            let _ = ascent_core::Summary::new(&flight, &ascent_core::Highlights::of(&flight.samples));
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
