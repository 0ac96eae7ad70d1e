//! What the file-fed targets share: any bytes, if they are UTF-8 and load
//! as a vehicle file, are the file; else the input is not one (`None`).

use ascent_core::VehicleFile;

/// The vehicle file the bytes are, if they are one.
pub fn vehicle_file(data: &[u8]) -> Option<VehicleFile> {
    ascent_core::load_str(std::str::from_utf8(data).ok()?).ok()
}
