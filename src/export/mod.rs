//! One writer per output format, from a `&Flight`, a `&Budget` or a
//! `&DvSplit`: [`text`] for people, [`csv`] for the telemetry, [`json`] for
//! programs, [`plot`] for pictures (SVG). The commands only decide which to call and where it goes.

pub mod campaign;
pub mod csv;
pub mod json;
pub mod payload;
#[cfg(feature = "plot")]
pub mod plot;
pub mod text;
pub mod tuning;
pub mod vehicle_file;
