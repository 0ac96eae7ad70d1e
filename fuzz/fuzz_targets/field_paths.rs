//! Any bytes as `ascent sweep --vary`'s field path and value: the first byte
//! picks one of the repository's vehicle files, the next eight are the value
//! (an f64, any bits), the rest is the path text. Resolving the path, reading
//! the field, writing the value and validating the variant must never panic.
#![no_main]

use ascent_core::batch::FieldPath;
use ascent_core::VehicleFile;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// The repository's vehicles, loaded once (a file that does not load is a
/// bug of the repository, not of the fuzzed input: skipped).
fn vehicles() -> &'static [VehicleFile] {
    static FILES: OnceLock<Vec<VehicleFile>> = OnceLock::new();
    FILES.get_or_init(|| {
        [
            include_str!("../../vehicles/zmap.toml"),
            include_str!("../../vehicles/falcon9.toml"),
            include_str!("../../vehicles/saturn-v.toml"),
            include_str!("../../vehicles/atlas-v-401.toml"),
            include_str!("../../vehicles/soyuz-2.1b.toml"),
            include_str!("../../tests/data/events-zmap.toml"),
            include_str!("../../tests/data/custom-body-named-like-preset.toml"),
        ]
        .iter()
        .filter_map(|t| ascent_core::load_str(t).ok())
        .collect()
    })
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 9 {
        return;
    }
    let files = vehicles();
    let f = &files[usize::from(data[0]) % files.len()];
    let value = f64::from_le_bytes(data[1..9].try_into().unwrap_or([0; 8]));
    let Ok(path) = std::str::from_utf8(&data[9..]) else {
        return;
    };
    match FieldPath::resolve(path, &f.vehicle, &f.mission) {
        Ok(field) => {
            let _ = field.get(&f.vehicle, &f.mission);
            let (mut vehicle, mut mission) = (f.vehicle.clone(), f.mission.clone());
            field.set(&mut vehicle, &mut mission, &f.mission, value);
            let _ = field.get(&vehicle, &mission);
            if let Err(e) = vehicle.validate() {
                let _ = e.to_string();
            }
            if let Err(e) = mission.validate() {
                let _ = e.to_string();
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
