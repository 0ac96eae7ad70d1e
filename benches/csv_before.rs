//! The telemetry row writer as it was before its third pass (`zmij` digits
//! laid out as Rust's `{}`, one reused row buffer; the stage set and event
//! through `fmt` every row, a `memchr` for the exponent): the "before" that
//! the `csv` bench times beside the current writer (`src/export/csv.rs`) in
//! the same run, on the same rows.

#![allow(dead_code)]

use ascent_core::flight::{self, Sample};
use std::fmt::Write as FmtWrite;
use std::io::{self, BufWriter, Write};

/// Column names of the telemetry CSV, units in the names: the core's
/// telemetry schema, defined once there.
pub const CSV_HEADER: [&str; flight::COLUMN_COUNT] = flight::COLUMNS;

/// Writes the telemetry CSV: [`write_header`](Self::write_header) once, then
/// [`write_row`](Self::write_row) per sample in time order, then
/// [`finish`](Self::finish). Fields are quoted where the CSV needs it.
pub struct TelemetryWriter<W: Write> {
    out: BufWriter<W>,
    /// The row being built.
    row: Vec<u8>,
    /// Scratch text for the stage set and event cells.
    buf: String,
    digits: zmij::Buffer,
    /// Stage names, for the `event` column's `name:stage` labels.
    stage_names: Vec<String>,
}

impl<W: Write> TelemetryWriter<W> {
    /// A writer over `out` (buffered inside; nothing is written before the header).
    pub fn new(out: W, stage_names: Vec<String>) -> Self {
        TelemetryWriter {
            out: BufWriter::with_capacity(8 * 1024, out),
            row: Vec::with_capacity(512),
            buf: String::with_capacity(32),
            digits: zmij::Buffer::new(),
            stage_names,
        }
    }

    /// The header line.
    pub fn write_header(&mut self) -> io::Result<()> {
        self.row.clear();
        for (i, name) in CSV_HEADER.iter().enumerate() {
            if i > 0 {
                self.row.push(b',');
            }
            push_text(&mut self.row, name.as_bytes());
        }
        self.row.push(b'\n');
        self.out.write_all(&self.row)
    }

    /// One sample's row, its cells in the order of the core's schema: the
    /// leading cells (time, phase, stages, event) by kind, then the numbers
    /// straight from [`Sample::numbers`] (no [`Field`](ascent_core::flight::Field) array per row).
    pub fn write_row(&mut self, s: &Sample) -> io::Result<()> {
        self.row.clear();
        push_number(&mut self.row, &mut self.digits, s.t_s);
        self.row.push(b',');
        push_text(&mut self.row, s.phase.name().as_bytes());
        self.row.push(b',');
        self.buf.clear();
        let _ = FmtWrite::write_fmt(&mut self.buf, format_args!("{}", s.stages));
        push_text(&mut self.row, self.buf.as_bytes());
        self.row.push(b',');
        if let Some(e) = s.event {
            self.buf.clear();
            let _ = FmtWrite::write_fmt(&mut self.buf, format_args!("{}", e.name));
            if let Some(name) = e.stage.and_then(|i| self.stage_names.get(i)) {
                self.buf.push(':');
                self.buf.push_str(name);
            }
            push_text(&mut self.row, self.buf.as_bytes());
        }
        for x in s.numbers() {
            self.row.push(b',');
            push_number(&mut self.row, &mut self.digits, x);
        }
        self.row.push(b'\n');
        self.out.write_all(&self.row)
    }

    /// Flush what is buffered and give the output back.
    pub fn finish(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }
}

/// A text cell: as is, or quoted with inner quotes doubled when it holds a
/// delimiter, quote or line break (the `csv` crate's "necessary" quoting).
fn push_text(row: &mut Vec<u8>, text: &[u8]) {
    if text.iter().any(|&b| matches!(b, b',' | b'"' | b'\n' | b'\r')) {
        row.push(b'"');
        for &b in text {
            if b == b'"' {
                row.push(b'"');
            }
            row.push(b);
        }
        row.push(b'"');
    } else {
        row.extend_from_slice(text);
    }
}

/// A number cell: empty for NaN (not applicable), `inf`/`-inf`, else the
/// shortest round-trip decimal written out in full as Rust's `{}` does
/// (`1e21` as `1000000000000000000000`, `1e-7` as `0.0000001`, `1.0` as `1`,
/// `-0.0` as `-0`); the same text as `ascent_core::file::fmt_num` for
/// ordinary values.
fn push_number(row: &mut Vec<u8>, digits_buf: &mut zmij::Buffer, x: f64) {
    if x.is_nan() {
        return;
    }
    if x.is_infinite() {
        row.extend_from_slice(if x > 0.0 { b"inf" } else { b"-inf" });
        return;
    }
    if x.fract() == 0.0 && x.abs() < 1e15 {
        // Whole numbers (zero thrust, full throttle, round masses): their
        // digits, as `{}` prints them (`-0` for negative zero).
        push_integer(row, x);
        return;
    }
    if may_tie(x) {
        // Exactly halfway between two shortest decimals is possible: the formatter
        // rounds such ties to even, Rust's `{}` away from zero. Rare (values
        // with a short exact decimal expansion), so Rust formats these.
        let _ = Write::write_fmt(row, format_args!("{x}"));
        return;
    }
    let text = digits_buf.format_finite(x).as_bytes();
    if !text.contains(&b'e') {
        // the formatter's plain notation (|x| from 1e-5 to below 1e16): the digits and
        // point as `{}` writes them, but for a whole number's `.0`.
        row.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    // it writes d.ddd, ddd.d or d.ddde±x: split off the exponent, collect
    // the digits and where the decimal point falls among them.
    let (mantissa, exponent) = match text.iter().position(|&b| b == b'e') {
        Some(i) => (&text[..i], parse_exponent(&text[i + 1..])),
        None => (text, 0),
    };
    let mut digits = [0u8; 24];
    let mut n = 0usize;
    let mut point = mantissa.len() as i32;
    for &b in mantissa {
        if b == b'.' {
            point = n as i32;
        } else if n < digits.len() {
            digits[n] = b;
            n += 1;
        }
    }
    point += exponent;
    // Leading zeros move the point; trailing zeros after it are not printed.
    let lead = digits[..n].iter().take_while(|&&d| d == b'0').count();
    let digits = &digits[lead..n];
    point -= lead as i32;
    let mut len = digits.len();
    while len > 0 && digits[len - 1] == b'0' && (len as i32) > point {
        len -= 1;
    }
    let digits = &digits[..len];
    if negative {
        row.push(b'-');
    }
    if digits.is_empty() {
        row.push(b'0');
    } else if point <= 0 {
        row.extend_from_slice(b"0.");
        row.extend(std::iter::repeat_n(b'0', (-point) as usize));
        row.extend_from_slice(digits);
    } else if point as usize >= digits.len() {
        row.extend_from_slice(digits);
        row.extend(std::iter::repeat_n(b'0', point as usize - digits.len()));
    } else {
        let (int, frac) = digits.split_at(point as usize);
        row.extend_from_slice(int);
        row.push(b'.');
        row.extend_from_slice(frac);
    }
}

/// A whole number below 10¹⁵ in magnitude, as `{}` prints it.
fn push_integer(row: &mut Vec<u8>, x: f64) {
    if x.is_sign_negative() {
        row.push(b'-');
    }
    // Exact: |x| < 10¹⁵ < 2⁵³.
    let mut n = x.abs() as u64;
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    row.extend_from_slice(&digits[i..]);
}

/// Whether the exact binary value of `x` has a decimal expansion short enough
/// (about 19 significant digits or fewer) that it could lie exactly halfway
/// between two shortest round-trip decimals. A tie needs the shortest output
/// to have 16 or more digits and the exact value one more, ending in 5; a
/// value m·2^e (m odd) has about bits(m)·log₁₀2 + (−e)·log₁₀5 exact digits
/// when e < 0, and integers tie only from about 10¹⁵ on. Conservative: a
/// `true` only costs the slower formatter.
fn may_tie(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 { (fraction, -1074) } else { (fraction | (1u64 << 52), biased - 1075) };
    if m == 0 {
        return true;
    }
    let tz = m.trailing_zeros() as i32;
    let odd_bits = 64 - (m >> tz).leading_zeros() as i32;
    let e_low = e + tz;
    if e_low >= 0 {
        return x.abs() >= 1e15;
    }
    f64::from(odd_bits) * std::f64::consts::LOG10_2 + f64::from(-e_low) * (1.0 - std::f64::consts::LOG10_2) <= 19.5
}

/// The exponent the formatter wrote after its `e` (`-7`, `21`).
fn parse_exponent(text: &[u8]) -> i32 {
    let (sign, text) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * text.iter().fold(0i32, |acc, &b| acc * 10 + i32::from(b.wrapping_sub(b'0')))
}
