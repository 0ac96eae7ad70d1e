//! The telemetry row writer as it was before the reused-byte-buffer writer
//! (csv crate, one `write!` per number into a String): the baseline the
//! `csv` bench times beside the current writer, on the same rows.

#![allow(dead_code)]

use ascent_core::{Cell, Sample};
use std::fmt::Write as _;
use std::io::{self, Write};

/// Column names of the telemetry CSV, units in the names: the core's
/// telemetry schema, defined once there.
pub const CSV_HEADER: [&str; ascent_core::COLUMN_COUNT] = ascent_core::COLUMNS;

/// Writes the telemetry CSV: [`write_header`](Self::write_header) once, then
/// [`write_row`](Self::write_row) per sample in time order, then
/// [`finish`](Self::finish). Fields are quoted where the CSV needs it.
pub struct TelemetryWriter<W: Write> {
    out: csv::Writer<W>,
    buf: String,
    /// Stage names, for the `event` column's `name:stage` labels.
    stage_names: Vec<String>,
}

impl<W: Write> TelemetryWriter<W> {
    /// A writer over `out` (buffered inside; nothing is written before the header).
    pub fn new(out: W, stage_names: Vec<String>) -> Self {
        TelemetryWriter { out: csv::Writer::from_writer(out), buf: String::with_capacity(32), stage_names }
    }

    /// The header line.
    pub fn write_header(&mut self) -> io::Result<()> {
        self.out.write_record(CSV_HEADER)?;
        Ok(())
    }

    /// One sample's row, its cells in the order of the core's schema.
    pub fn write_row(&mut self, s: &Sample) -> io::Result<()> {
        for f in s.cells() {
            match f {
                Cell::Number(x) => self.num(x)?,
                Cell::Phase(p) => self.out.write_field(p.name())?,
                Cell::Stages(set) => {
                    self.buf.clear();
                    let _ = write!(self.buf, "{set}");
                    self.out.write_field(self.buf.as_bytes())?;
                }
                Cell::Event(None) => self.out.write_field("")?,
                Cell::Event(Some(e)) => {
                    self.buf.clear();
                    let _ = write!(self.buf, "{}", e.name);
                    if let Some(name) = e.stage.and_then(|i| self.stage_names.get(i)) {
                        self.buf.push(':');
                        self.buf.push_str(name);
                    }
                    self.out.write_field(self.buf.as_bytes())?;
                }
            }
        }
        self.out.write_record(None::<&[u8]>)?;
        Ok(())
    }

    /// Flush what is buffered and give the output back.
    pub fn finish(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }

    /// A number field: empty for NaN (not applicable), else as the user would
    /// write it (`inf`, `-inf`, or Rust's shortest round-trip decimal), the
    /// same text as `ascent_core::fmt_num`.
    fn num(&mut self, x: f64) -> io::Result<()> {
        self.buf.clear();
        if x.is_nan() {
        } else if x.is_infinite() {
            self.buf.push_str(if x > 0.0 { "inf" } else { "-inf" });
        } else {
            let _ = write!(self.buf, "{x}");
        }
        self.out.write_field(self.buf.as_bytes())?;
        Ok(())
    }
}
