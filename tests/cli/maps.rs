//! `simulate --kml` and `--geojson` (issue 20): the KML parses as XML in
//! the KML 2.2 namespace with the ground track, the IIP track and the
//! placemarks; the GeoJSON passes RFC 7946's rules (`tools/check_geojson.py`,
//! Python's json); a track across the antimeridian is cut there; the map
//! outputs are claimed like every other output.

use crate::{ascent, repo};
use std::fs;
use std::path::Path;

const KML_NS: &str = "http://www.opengis.net/kml/2.2";

fn fly(dir: &Path, longitude: &str) {
    let out = ascent()
        .current_dir(dir)
        .args(["simulate", repo("vehicles/falcon9.toml").to_str().unwrap(), "--longitude", longitude])
        .args(["--sample-interval", "20s", "--kml", "a.kml", "--geojson", "a.geojson"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The `<coordinates>` of the placemark named `name`: one list per element.
fn coordinates(doc: &roxmltree::Document, name: &str) -> Vec<Vec<[f64; 3]>> {
    let mark = doc
        .descendants()
        .filter(|n| n.has_tag_name((KML_NS, "Placemark")))
        .find(|p| p.children().any(|c| c.has_tag_name((KML_NS, "name")) && c.text() == Some(name)))
        .unwrap_or_else(|| panic!("a placemark {name:?}"));
    mark.descendants()
        .filter(|n| n.has_tag_name((KML_NS, "coordinates")))
        .map(|c| {
            c.text()
                .unwrap_or("")
                .split_whitespace()
                .map(|t| {
                    let v: Vec<f64> = t.split(',').map(|x| x.parse().unwrap()).collect();
                    assert_eq!(v.len(), 3, "{t}");
                    [v[0], v[1], v[2]]
                })
                .collect()
        })
        .collect()
}

fn geojson_ok(path: &Path) -> serde_json::Value {
    let out = std::process::Command::new("python3").arg(repo("tools/check_geojson.py")).arg(path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

#[test]
fn the_kml_and_the_geojson_hold_the_track_the_iip_and_the_site() {
    let dir = tempfile::tempdir().unwrap();
    fly(dir.path(), "-80.6");
    let text = fs::read_to_string(dir.path().join("a.kml")).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the KML is well-formed XML");
    let root = doc.root_element();
    assert!(root.has_tag_name((KML_NS, "kml")), "the root is kml in the KML 2.2 namespace");
    let document = root.first_element_child().unwrap();
    assert!(document.has_tag_name((KML_NS, "Document")));
    let track = coordinates(&doc, "ground track");
    assert_eq!(track.len(), 1, "no antimeridian here: one line");
    let first = track[0][0];
    assert!((first[0] + 80.6).abs() < 1e-6 && (first[1] - 28.5).abs() < 1e-6, "{first:?}");
    assert!(track[0].iter().any(|p| p[2] > 150e3), "altitudes absolute, in metres");
    assert!(track[0].windows(2).all(|w| w[1][0] >= w[0][0] - 1e-6), "an easterly track");
    let modes: Vec<_> = doc.descendants().filter(|n| n.has_tag_name((KML_NS, "altitudeMode"))).collect();
    assert_eq!(modes[0].text(), Some("absolute"));
    assert!(!coordinates(&doc, "instantaneous impact point track (vacuum)").is_empty());
    assert_eq!(coordinates(&doc, "launch site"), vec![vec![[-80.6, 28.5, 0.0]]]);
    assert_eq!(coordinates(&doc, "end of flight").len(), 1);
    // The GeoJSON: the same points, RFC 7946's way.
    let g = geojson_ok(&dir.path().join("a.geojson"));
    let features = g["features"].as_array().unwrap();
    let names: Vec<&str> = features.iter().map(|f| f["properties"]["name"].as_str().unwrap()).collect();
    assert_eq!(names[..2], ["ground track", "instantaneous impact point track (vacuum)"]);
    assert_eq!(features[0]["geometry"]["type"], "LineString");
    let site = features.iter().find(|f| f["properties"]["name"] == "launch site").unwrap();
    assert_eq!(site["geometry"]["coordinates"], serde_json::json!([-80.6, 28.5, 0.0]));
}

#[test]
fn a_track_across_the_antimeridian_is_cut_there() {
    let dir = tempfile::tempdir().unwrap();
    fly(dir.path(), "175");
    let g = geojson_ok(&dir.path().join("a.geojson"));
    let track = &g["features"][0]["geometry"];
    assert_eq!(track["type"], "MultiLineString");
    let lines = track["coordinates"].as_array().unwrap();
    let end = lines[0].as_array().unwrap().last().unwrap();
    let start = &lines[1][0];
    assert_eq!((end[0].as_f64(), start[0].as_f64()), (Some(180.0), Some(-180.0)));
    assert_eq!(end[1], start[1], "the cut is one point on the line");
    let text = fs::read_to_string(dir.path().join("a.kml")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(coordinates(&doc, "ground track").len(), 2);
}

#[test]
fn map_outputs_are_claimed_like_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::copy(repo("vehicles/zmap.toml"), d.join("v.toml")).unwrap();
    let refused = |args: &[&str], says: &str| {
        let out = ascent().current_dir(d).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: wanted {says:?}, got {err}");
    };
    refused(&["simulate", "v.toml", "--kml", "./v.toml"], "--kml ./v.toml: this is the vehicle file v.toml");
    refused(&["simulate", "v.toml", "--geojson", "v.toml"], "--geojson v.toml: this is the vehicle file v.toml");
    refused(&["simulate", "-o", "a.csv", "--kml", "a.csv"], "--kml a.csv: is also the CSV output (-o)");
    refused(&["simulate", "--kml", "m", "--geojson", "m"], "--geojson m: is also the KML map output (--kml)");
    refused(&["simulate", "-o", "-", "--geojson", "-"], "--geojson -: the CSV already goes to stdout (-o -)");
    refused(&["simulate", "--kml", "nodir/a.kml"], "--kml nodir/a.kml: no such directory nodir");
    let mut names: Vec<_> = fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, ["v.toml"], "nothing written by a refused run");
    // To stdout, the summary goes to stderr.
    let out = ascent().current_dir(d).args(["simulate", "--geojson", "-"]).output().unwrap();
    assert!(out.status.success());
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("only the GeoJSON on stdout");
    assert_eq!(g["type"], "FeatureCollection");
    assert!(String::from_utf8_lossy(&out.stderr).contains("Outcome:"));
}

#[test]
fn iip_drag_adds_the_impact_point_with_drag_to_the_summary() {
    let json = |extra: &[&str]| -> serde_json::Value {
        let out = ascent()
            .args(["simulate", repo("vehicles/falcon9.toml").to_str().unwrap(), "--max-time", "154s", "--json"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let plain = json(&[]);
    assert!(plain.get("end_iip_drag").is_none(), "only when asked");
    let vacuum = plain["end_iip"]["range_m"].as_f64().unwrap();
    let with = json(&["--iip-drag"]);
    let drag = with["end_iip_drag"]["range_m"].as_f64().unwrap();
    // The first stage still attached at 154 s: drag takes a little off the vacuum's 788 km.
    assert!(drag < vacuum && drag > 0.99 * vacuum && vacuum > 700e3, "{drag} {vacuum}");
    assert_eq!(with["end_iip"], plain["end_iip"]);
    let out = ascent().args(["simulate", "--max-time", "60s", "--drag", "--iip-drag"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("impact point (vacuum):") && text.contains("impact point (with drag):"), "{text}");
}

#[test]
fn optimize_writes_the_optimal_flights_maps() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = ascent().current_dir(d).args(["optimize", "--kml", "o.kml", "--geojson", "o.geojson"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let g = geojson_ok(&d.join("o.geojson"));
    assert_eq!(g["features"][0]["properties"]["name"], "ground track");
    let text = fs::read_to_string(d.join("o.kml")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(coordinates(&doc, "launch site"), vec![vec![[0.0, 0.0, 0.0]]]);
    // Claimed like the optimal vehicle file.
    let out = ascent().current_dir(d).args(["optimize", "-o", "v.toml", "--kml", "./v.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--kml ./v.toml: is also the optimal vehicle file output (-o)")
    );
}

#[test]
fn drop_zones_are_in_the_summary_the_json_and_the_maps_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let f9 = repo("vehicles/falcon9.toml");
    let run = |extra: &[&str]| {
        let out = ascent()
            .current_dir(d)
            .args(["simulate", f9.to_str().unwrap(), "--longitude", "-80.6"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        out.stdout
    };
    let plain: serde_json::Value = serde_json::from_slice(&run(&["--json"])).unwrap();
    assert!(plain.get("drops").is_none() && plain.get("landing").is_none(), "only when asked");
    let with: serde_json::Value = serde_json::from_slice(&run(&["--json", "--drop-zones"])).unwrap();
    let drops = with["drops"].as_array().unwrap();
    let names: Vec<&str> = drops.iter().map(|x| x["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["first stage", "fairing"]);
    for x in drops {
        assert_eq!(x["fate"], "impact");
        assert!(x["range_m"].as_f64().unwrap() > 400e3 && x["cross_range_m"].as_f64().unwrap() < 20e3, "{x}");
    }
    let text = String::from_utf8(run(&["--drop-zones", "--kml", "a.kml", "--geojson", "a.geojson"])).unwrap();
    assert!(
        text.contains("Drop zones\n  first stage (separated at ") && text.contains("off the ground track"),
        "{text}"
    );
    let kml = fs::read_to_string(d.join("a.kml")).unwrap();
    let doc = roxmltree::Document::parse(&kml).unwrap();
    for name in ["first stage impact point", "fairing impact point"] {
        assert_eq!(coordinates(&doc, name).len(), 1, "{name}");
    }
    let geo = geojson_ok(&d.join("a.geojson"));
    let features = geo["features"].as_array().unwrap();
    assert!(features.iter().any(|f| f["properties"]["name"] == "fairing impact point"));
}

#[test]
fn a_sounding_rocket_flown_to_the_ground_says_where_it_landed() {
    let file = repo("tests/sounding.toml");
    let json = |extra: &[&str]| -> serde_json::Value {
        let out = ascent().args(["simulate", file.to_str().unwrap(), "--json"]).args(extra).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let plain = json(&[]);
    assert_eq!(plain["outcome"], "out-of-propellant");
    assert!(plain.get("landing").is_none());
    let down = json(&["--to-ground"]);
    assert_eq!(down["outcome"], "impact");
    let l = &down["landing"];
    assert!(l["t_s"].as_f64().unwrap() > plain["end_t_s"].as_f64().unwrap(), "{l}");
    // Downrange of the site (37.84 N, 75.48 W), east: short of the vacuum IIP at the end of the powered flight.
    let iip = plain["end_iip"]["range_m"].as_f64().unwrap();
    let range = l["range_m"].as_f64().unwrap();
    assert!(range > 0.5 * iip && range < iip + 1e3 && l["longitude_deg"].as_f64().unwrap() > -75.48, "{l} {iip}");
}
