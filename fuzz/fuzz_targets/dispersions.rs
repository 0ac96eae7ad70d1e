//! Any bytes as a Monte Carlo dispersions file against the Z-MAP: the first
//! byte picks the vehicle (the Z-MAP or the Falcon 9), the rest is the file.
//! Loading it, and drawing and applying every dispersion for a few flights,
//! must never panic.
#![no_main]

use ascent_core::batch::load_dispersions;
use ascent_core::VehicleFile;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn vehicles() -> &'static [VehicleFile] {
    static FILES: OnceLock<Vec<VehicleFile>> = OnceLock::new();
    FILES.get_or_init(|| {
        [include_str!("../../vehicles/zmap.toml"), include_str!("../../vehicles/falcon9.toml")]
            .iter()
            .filter_map(|t| ascent_core::load_str(t).ok())
            .collect()
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let files = vehicles();
    let f = &files[usize::from(pick) % files.len()];
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    match load_dispersions(text, &f.vehicle, &f.mission) {
        Ok(dispersions) => {
            for index in 0..4u64 {
                let (mut vehicle, mut mission) = (f.vehicle.clone(), f.mission.clone());
                for (j, d) in (0u64..).zip(dispersions.iter()) {
                    let nominal = d.field.get(&vehicle, &mission);
                    if let Some(v) = d.value(nominal, 7, index, j) {
                        d.field.set(&mut vehicle, &mut mission, &f.mission, v);
                    }
                }
                let _ = vehicle.validate();
                let _ = mission.validate();
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
