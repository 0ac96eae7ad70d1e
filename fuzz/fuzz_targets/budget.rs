//! Any bytes: if they are UTF-8 and load as a vehicle file, `ascent budget`'s
//! estimate of it (with and without a transfer to a higher orbit) must return
//! (Ok or an error), never panic, and its error must format.
#![no_main]

use ascent_core::{budget::budget, budget::BudgetOptions};
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some(f) = common::vehicle_file(data) else {
        return;
    };
    let plain = BudgetOptions::default();
    // A transfer to twice the body's radius above the surface: the S2-3.13 branch.
    let transfer = BudgetOptions { transfer_to_altitude_m: Some(f.mission.body.radius_m), ..BudgetOptions::default() };
    for options in [plain, transfer] {
        if options.validate(&f.mission).is_err() {
            continue;
        }
        match budget(&f.vehicle, &f.mission, &options) {
            Ok(b) => {
                let _ = format!("{b:?}");
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
