//! The flight on a map: the ground track (altitude absolute), the vacuum
//! instantaneous-impact-point track, the launch site and the end and impact
//! points, as KML 2.2 (`--kml`) and as GeoJSON (RFC 7946, `--geojson`).
//!
//! [`MapTrack`] is a telemetry sink's companion: it keeps the points of the
//! samples (thinned to at most [`MAX_POINTS`] by halving, so memory stays
//! bounded however fine the sampling) and writes both documents after the
//! flight. Longitudes are in [−180, 180]; a line that crosses the
//! antimeridian is cut there into parts (RFC 7946 §3.1.9), in GeoJSON a
//! MultiLineString and in KML a MultiGeometry. GeoJSON is written with
//! serde_json (already the JSON summary's writer; the documents are a few
//! fixed shapes, which the `geojson` crate would add a dependency for
//! without adding a check), KML by hand with every name escaped.

use ascent_core::{Flight, Mission, Sample};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Most points kept per track (beyond, every other point is dropped and the
/// stride doubles).
pub const MAX_POINTS: usize = 20_000;

/// A point: longitude and latitude (deg), altitude (m).
type Point = [f64; 3];

/// One line of points kept every `stride`-th sample.
#[derive(Debug, Default)]
struct Thinned {
    /// Parts split where a point is missing (an IIP that does not exist).
    parts: Vec<Vec<Point>>,
    stride: usize,
    seen: usize,
    kept: usize,
    gap: bool,
}

impl Thinned {
    fn push(&mut self, p: Option<Point>) {
        let stride = self.stride.max(1);
        let due = self.seen.is_multiple_of(stride);
        self.seen += 1;
        let Some(p) = p else {
            self.gap = true;
            return;
        };
        if !due {
            return;
        }
        if self.gap || self.parts.is_empty() {
            self.parts.push(Vec::new());
            self.gap = false;
        }
        let Some(part) = self.parts.last_mut() else { return };
        // Samples at one instant (the events of a staging) are one point.
        if part.last() == Some(&p) {
            return;
        }
        part.push(p);
        self.kept += 1;
        if self.kept > MAX_POINTS {
            for part in &mut self.parts {
                let mut k = 0;
                part.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
            }
            self.parts.retain(|p| !p.is_empty());
            self.kept = self.parts.iter().map(Vec::len).sum();
            self.stride = stride * 2;
        }
    }

    /// The parts, each cut where it crosses the antimeridian; parts of one
    /// point dropped (a line needs two).
    fn lines(&self) -> Vec<Vec<Point>> {
        let mut out = Vec::new();
        for part in &self.parts {
            let mut line: Vec<Point> = Vec::new();
            for &p in part {
                if let Some(&q) = line.last() {
                    let d = p[0] - q[0];
                    if d.abs() > 180.0 {
                        // Across ±180: the crossing latitude (and altitude)
                        // by linear interpolation in the unwrapped longitude.
                        let east = d < 0.0;
                        let edge = if east { 180.0 } else { -180.0 };
                        let p_unwrapped = if east { p[0] + 360.0 } else { p[0] - 360.0 };
                        let f = (edge - q[0]) / (p_unwrapped - q[0]);
                        let mid = |i: usize| q[i] + f * (p[i] - q[i]);
                        line.push([edge, mid(1), mid(2)]);
                        out.push(std::mem::take(&mut line));
                        line.push([-edge, mid(1), mid(2)]);
                    }
                }
                line.push(p);
            }
            out.push(line);
        }
        out.retain(|l| l.len() >= 2);
        out
    }
}

/// The points of a flight's map, fed one sample at a time.
#[derive(Debug, Default)]
pub struct MapTrack {
    ground: Thinned,
    iip: Thinned,
}

impl MapTrack {
    /// One telemetry sample.
    pub fn observe(&mut self, s: &Sample) {
        self.ground.push(Some([s.longitude_deg, s.latitude_deg, s.altitude_m]));
        let iip = s.iip_latitude_deg.is_finite().then_some([s.iip_longitude_deg, s.iip_latitude_deg, 0.0]);
        self.iip.push(iip);
    }
}

/// The named points of the map: the site, the end, the end's impact point.
fn placemarks(flight: &Flight, mission: &Mission) -> Vec<(String, Point)> {
    let lon0 = ((mission.launch.longitude_rad.to_degrees() + 180.0).rem_euclid(360.0)) - 180.0;
    let site = [lon0, mission.launch.latitude_rad.to_degrees(), mission.launch.altitude_m];
    let g = &flight.end_ground;
    let end = [g.longitude_deg, g.latitude_deg, flight.end_altitude_m];
    let mut v = vec![("launch site".to_string(), site), ("end of flight".to_string(), end)];
    if let Some(p) = &flight.end_iip {
        v.push(("impact point (vacuum IIP at the end)".into(), [p.longitude_deg, p.latitude_deg, 0.0]));
    }
    if let Some(p) = &flight.end_iip_drag {
        v.push(("impact point with drag (--iip-drag)".into(), [p.longitude_deg, p.latitude_deg, 0.0]));
    }
    // With --drop-zones: each item's impact (or re-entry) point.
    for d in flight.drops.iter().flatten() {
        if let Some(p) = &d.point {
            let what = super::text::drop_words(d);
            v.push((format!("{} {what} point", d.name), [p.longitude_deg, p.latitude_deg, p.altitude_m]));
        }
    }
    if let Some(p) = &flight.landing {
        v.push(("landing (--to-ground)".into(), [p.longitude_deg, p.latitude_deg, 0.0]));
    }
    v
}

/// A coordinate rounded as RFC 7946 §11.2 suggests (7 decimals of a degree
/// is about a centimetre), the altitude to a millimetre.
fn round(p: &Point) -> (f64, f64, f64) {
    let r = |x: f64, k: f64| (x * k).round() / k;
    (r(p[0], 1e7), r(p[1], 1e7), r(p[2], 1e3))
}

impl MapTrack {
    /// The GeoJSON FeatureCollection (RFC 7946: longitude first, WGS 84, no `crs`).
    pub fn geojson(&self, name: &str, flight: &Flight, mission: &Mission) -> String {
        let line = |lines: Vec<Vec<Point>>, with_alt: bool| -> Option<Value> {
            let coords: Vec<Vec<Value>> = lines
                .iter()
                .map(|l| {
                    l.iter()
                        .map(|p| {
                            let (x, y, z) = round(p);
                            if with_alt {
                                json!([x, y, z])
                            } else {
                                json!([x, y])
                            }
                        })
                        .collect()
                })
                .collect();
            match coords.len() {
                0 => None,
                1 => Some(json!({ "type": "LineString", "coordinates": coords[0] })),
                _ => Some(json!({ "type": "MultiLineString", "coordinates": coords })),
            }
        };
        let feature = |geometry: Value, what: &str| json!({ "type": "Feature", "geometry": geometry, "properties": { "name": what, "vehicle": name } });
        let mut features = Vec::new();
        if let Some(g) = line(self.ground.lines(), true) {
            features.push(feature(g, "ground track"));
        }
        if let Some(g) = line(self.iip.lines(), false) {
            features.push(feature(g, "instantaneous impact point track (vacuum)"));
        }
        for (what, p) in placemarks(flight, mission) {
            let (x, y, z) = round(&p);
            features.push(feature(json!({ "type": "Point", "coordinates": [x, y, z] }), &what));
        }
        let doc = json!({ "type": "FeatureCollection", "features": features });
        let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The KML 2.2 document.
    pub fn kml(&self, name: &str, flight: &Flight, mission: &Mission) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        s.push_str("<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
        let _ = writeln!(s, "<name>{}</name>", escape(name));
        let lines = |s: &mut String, what: &str, lines: Vec<Vec<Point>>, absolute: bool| {
            if lines.is_empty() {
                return;
            }
            let _ = writeln!(s, "<Placemark>\n<name>{}</name>\n<MultiGeometry>", escape(what));
            for l in lines {
                s.push_str("<LineString>\n");
                if absolute {
                    s.push_str("<altitudeMode>absolute</altitudeMode>\n");
                } else {
                    s.push_str("<tessellate>1</tessellate>\n<altitudeMode>clampToGround</altitudeMode>\n");
                }
                s.push_str("<coordinates>");
                for p in &l {
                    let (x, y, z) = round(p);
                    let _ = write!(s, "{x},{y},{z} ");
                }
                s.push_str("</coordinates>\n</LineString>\n");
            }
            s.push_str("</MultiGeometry>\n</Placemark>\n");
        };
        lines(&mut s, "ground track", self.ground.lines(), true);
        lines(&mut s, "instantaneous impact point track (vacuum)", self.iip.lines(), false);
        for (what, p) in placemarks(flight, mission) {
            let (x, y, z) = round(&p);
            let _ = writeln!(
                s,
                "<Placemark>\n<name>{}</name>\n<Point>\n<altitudeMode>absolute</altitudeMode>\n<coordinates>{x},{y},{z}</coordinates>\n</Point>\n</Placemark>",
                escape(&what)
            );
        }
        s.push_str("</Document>\n</kml>\n");
        s
    }
}

/// Text for XML character data and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // XML 1.0 has no way to write most control characters.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_escaped() {
        assert_eq!(escape("a<b>&\"c'\u{1}"), "a&lt;b&gt;&amp;&quot;c&apos;\u{fffd}");
    }

    #[test]
    fn a_line_across_the_antimeridian_is_cut_there() {
        let mut t = Thinned::default();
        for p in [[178.0, 0.0, 0.0], [179.0, 1.0, 0.0], [-179.0, 3.0, 0.0], [-178.0, 4.0, 0.0]] {
            t.push(Some(p));
        }
        let lines = t.lines();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].last().unwrap(), &[180.0, 2.0, 0.0]);
        assert_eq!(lines[1][0], [-180.0, 2.0, 0.0]);
        // Westward too.
        let mut w = Thinned::default();
        for p in [[-179.0, 0.0, 0.0], [179.0, 2.0, 0.0]] {
            w.push(Some(p));
        }
        let lines = w.lines();
        assert_eq!((lines[0].last().unwrap()[0], lines[1][0][0]), (-180.0, 180.0));
    }

    #[test]
    fn gaps_split_lines_and_thinning_bounds_the_points() {
        let mut t = Thinned::default();
        for i in 0..(5 * MAX_POINTS) {
            let p = (i % 1000 != 500).then_some([(i as f64) * 1e-5, 0.0, 0.0]);
            t.push(p);
        }
        assert!(t.kept <= MAX_POINTS + 1);
        assert!(t.parts.len() > 1);
    }
}
