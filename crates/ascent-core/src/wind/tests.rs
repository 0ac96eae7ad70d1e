//! The wind profile: the meteorological convention, the interpolation and
//! its ends, the velocity and its rate (against a finite difference), the
//! neighbouring points, and the two file forms.

use super::*;

const R: f64 = 6_371_000.0;

fn profile() -> Wind {
    Wind::new(vec![
        WindPoint { altitude_m: 0.0, speed_m_s: 5.0, from_rad: 270f64.to_radians() },
        WindPoint { altitude_m: 10_000.0, speed_m_s: 40.0, from_rad: 300f64.to_radians() },
        WindPoint { altitude_m: 20_000.0, speed_m_s: 10.0, from_rad: 10f64.to_radians() },
    ])
}

#[test]
fn components_follow_the_meteorological_convention_and_hold_beyond_the_ends() {
    let w = profile();
    let t = w.table(R);
    // From the west: toward the east.
    let (e, n) = t.components(-50.0);
    assert!((e - 5.0).abs() < 1e-12 && n.abs() < 1e-12);
    let (e, n) = t.components(5_000.0);
    let (e1, n1) = (-40.0 * 300f64.to_radians().sin(), -40.0 * 300f64.to_radians().cos());
    assert!((e - 0.5 * (5.0 + e1)).abs() < 1e-12 && (n - 0.5 * n1).abs() < 1e-12);
    let (e, n) = t.components(1e6);
    assert!((e + 10.0 * 10f64.to_radians().sin()).abs() < 1e-12 && (n + 10.0 * 10f64.to_radians().cos()).abs() < 1e-12);
    assert_eq!(t.components(f64::NAN), t.components(0.0));
    let mut scaled = w.clone();
    scaled.scale = 2.0;
    assert_eq!(scaled.table(R).components(5_000.0), (2.0 * e_at(&t, 5_000.0), 2.0 * n_at(&t, 5_000.0)));
    assert!(WindTable::CALM.is_calm() && Wind::CALM.table(R).velocity(&Vec3::new(R, 0.0, 0.0)) == Vec3::zeros());
}

fn e_at(t: &WindTable, h: f64) -> f64 {
    t.components(h).0
}

fn n_at(t: &WindTable, h: f64) -> f64 {
    t.components(h).1
}

#[test]
fn the_velocity_is_horizontal_and_its_rate_is_its_derivative_along_the_path() {
    let w = profile();
    let t = w.table(R);
    let lat = 28.5f64.to_radians();
    let lon = 0.3f64;
    let r = Vec3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()) * (R + 7_000.0);
    let u = t.velocity(&r);
    assert!(u.dot(&r).abs() < 1e-9 * u.norm() * r.norm());
    let (e, n) = t.components(7_000.0);
    assert!((u.norm() - e.hypot(n)).abs() < 1e-9);
    // North is +z at the equator, east is +y on the x axis.
    let eq = Vec3::new(R + 1.0, 0.0, 0.0);
    let v_eq = t.velocity(&eq);
    let (e0, n0) = t.components(1.0);
    assert!((v_eq - Vec3::new(0.0, e0, n0)).norm() < 1e-12);
    let v = Vec3::new(300.0, -200.0, 500.0);
    let dt = 1e-3;
    let numeric = (t.velocity(&(r + v * dt)) - t.velocity(&(r - v * dt))) / (2.0 * dt);
    let rate = t.rate(&r, &v);
    assert!((numeric - rate).norm() < 1e-6 * rate.norm().max(1e-3), "{numeric:?} vs {rate:?}");
    // On the axis: no east, no wind.
    assert_eq!(t.velocity(&Vec3::new(0.0, 0.0, R)), Vec3::zeros());
}

#[test]
fn neighbours_skip_the_point_just_reached() {
    let w = profile();
    assert_eq!(w.neighbours(5_000.0), (Some(0.0), Some(10_000.0)));
    assert_eq!(w.neighbours(10_000.0), (Some(0.0), Some(20_000.0)));
    assert_eq!(w.neighbours(10_000.0 - 1e-6), (Some(0.0), Some(20_000.0)));
    assert_eq!(w.neighbours(-1.0), (None, Some(0.0)));
    assert_eq!(w.neighbours(3e4), (Some(20_000.0), None));
    assert!(w.table(R).is_knot(10_000.0) && !w.table(R).is_knot(10_000.5));
}

#[test]
fn plain_text_and_a_wyoming_sounding_are_read() {
    let p = parse_wind_text("# altitude speed from\n\n0 5 270 # surface\n1000,\t8, 280\n").unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[1], WindPoint { altitude_m: 1000.0, speed_m_s: 8.0, from_rad: 280f64.to_radians() });
    assert_eq!(
        parse_wind_text("0 5\n").unwrap_err(),
        WindTextError { line: 1, problem: WindTextProblem::NotThreeNumbers }
    );
    assert_eq!(parse_wind_text("0 5 270\n1 x 3\n").unwrap_err().line, 2);
    assert_eq!(parse_wind_text("# nothing\n").unwrap_err(), WindTextError { line: 0, problem: WindTextProblem::Empty });
    let sounding = "\
<PRE>
-----------------------------------------------------------------------------
   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
    hPa     m      C      C      %    g/kg    deg   knot     K      K      K 
-----------------------------------------------------------------------------
 1000.0    100
 1016.0      3   23.2   18.2     73  13.13    320      6  294.9  332.5  297.2
 1000.0    141   22.0   17.0     73  12.32    330     10  295.1  330.5  297.3
  925.0    820   18.6   12.6     68   9.86    340     19  298.5  327.2  300.3
  850.0   1538   14.0    8.0     67   7.99      0      0  301.0  324.7  302.4
</PRE><H3>Station information and sounding indices</H3><PRE>
";
    let s = parse_wind_text(sounding).unwrap();
    assert_eq!(s.len(), 4);
    assert_eq!(s[0].altitude_m, 3.0);
    assert!((s[1].speed_m_s - 10.0 * 1852.0 / 3600.0).abs() < 1e-12);
    assert_eq!(s[1].from_rad, 330f64.to_radians());
    assert_eq!(s[3].speed_m_s, 0.0);
}
