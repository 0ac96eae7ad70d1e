//! Where the flight is over the ground of a spherical, rotating body: the
//! latitude and longitude of the point below the vehicle, the heading and
//! speed of its ground-relative motion, the distance flown over the ground
//! ([`Track`], summed along the ground track) and the vacuum instantaneous
//! impact point ([`ImpactPoint`], from `orbit::impact_on_sphere`).
//!
//! The inertial frame's z axis is the spin axis and its x axis the launch
//! site's meridian at t = 0, so the body-fixed position at t is the
//! inertial one turned by −ω·t about z, and the east longitude is the site's
//! longitude plus its azimuth angle there (docs/equations.md, "Geodetic
//! telemetry"). On a sphere the geodetic latitude is the geocentric one; on
//! the ellipsoid ([`Figure`]) the latitude is geodetic, the heading and the
//! ground speed are in the plane normal to the ellipsoid, the distances are
//! the ellipsoid's, and the impact point is where the conic meets the
//! ellipsoid (docs/equations.md, "The ellipsoid").

use crate::figure::Figure;
use crate::orbit::impact_on_sphere;
use crate::vector::Vec3;
use serde::Serialize;

/// The point below the vehicle and its motion over the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ground {
    /// Latitude of the point below the vehicle, deg (north positive).
    pub latitude_deg: f64,
    /// East longitude on the rotating body, deg, in [−180, 180).
    pub longitude_deg: f64,
    /// Heading of the ground-relative velocity's horizontal part, deg
    /// clockwise from north in [0, 360) (`None` when it is not moving over
    /// the ground: on the pad).
    pub heading_deg: Option<f64>,
    /// Horizontal ground-relative speed, m/s.
    pub ground_speed_m_s: f64,
    /// Distance flown over the ground (the surface arc of the ground track), m.
    pub downrange_m: f64,
}

impl Ground {
    /// Not worked out (every number NaN, no heading).
    pub(crate) const UNKNOWN: Ground = Ground {
        latitude_deg: f64::NAN,
        longitude_deg: f64::NAN,
        heading_deg: None,
        ground_speed_m_s: f64::NAN,
        downrange_m: f64::NAN,
    };
}

/// The instantaneous impact point: where the vehicle would come down on
/// the rotating sphere if the thrust stopped now, coasting in vacuum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactPoint {
    /// Latitude, deg.
    pub latitude_deg: f64,
    /// East longitude on the rotating body at the impact time, deg, in [−180, 180).
    pub longitude_deg: f64,
    /// Great-circle distance from the launch site over the surface, m.
    pub range_m: f64,
    /// Time from now to the impact, s.
    pub time_of_flight_s: f64,
}

/// The distance flown over the ground so far: the great-circle arcs between
/// the body-fixed points below consecutive integrator step ends, summed
/// (`advance`), plus the arc from the last step end to the present point (`at`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Track {
    /// Summed to the last step end, m.
    distance_m: f64,
    /// The body-fixed unit vector below the vehicle at the last step end.
    last: Vec3,
}

impl Track {
    /// A track starting at the site (body-fixed up vector `site0`).
    pub(super) fn new(site0: Vec3) -> Track {
        Track { distance_m: 0.0, last: site0 }
    }

    /// The distance flown to the point below `r` at `t`, m, over the ground `fig`.
    pub(super) fn at(&self, omega: f64, fig: &Figure, t: f64, r: &Vec3) -> f64 {
        self.distance_m + step_distance(fig, &self.last, &body_fixed(omega, t, r))
    }

    /// Move the track's end to `r` at `t` (an accepted step's end).
    pub(super) fn advance(&mut self, omega: f64, fig: &Figure, t: f64, r: &Vec3) {
        let u = body_fixed(omega, t, r);
        if u.iter().all(|x| x.is_finite()) {
            self.distance_m += step_distance(fig, &self.last, &u);
            self.last = u;
        }
    }
}

/// The distance over the ground `fig` between the points below the unit
/// vectors `a` and `b`, a step apart, m.
fn step_distance(fig: &Figure, a: &Vec3, b: &Vec3) -> f64 {
    if fig.is_sphere() {
        fig.equatorial_radius_m() * step_angle(a, b)
    } else {
        fig.distance(a, b)
    }
}

/// The body-fixed unit vector of inertial `r` at `t`: turned by −ω·t about z.
pub(super) fn body_fixed(omega: f64, t: f64, r: &Vec3) -> Vec3 {
    let turn = omega * t;
    if turn == 0.0 {
        return r / r.norm();
    }
    let (s, c) = turn.sin_cos();
    Vec3::new(c * r.x + s * r.y, -s * r.x + c * r.y, r.z) / r.norm()
}

/// The angle between two unit vectors, rad (atan2 of the sine and cosine:
/// accurate at small and large angles alike).
pub(super) fn angle(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The angle between two unit vectors a step apart, rad: from the chord c
/// = |a − b| as 2·asin(c/2), by its series c + c³/24 + 3c⁵/640 + 5c⁷/7168
/// below c = 0.05 (the next term, 105c⁹/884736, is below 5·10⁻¹⁵ of it
/// there: the rounding), [`angle`] above. Cheaper than the general form at
/// every step end.
fn step_angle(a: &Vec3, b: &Vec3) -> f64 {
    let c = (a - b).norm();
    if c < 0.05 {
        let c2 = c * c;
        c * (1.0 + c2 * (1.0 / 24.0 + c2 * (3.0 / 640.0 + c2 * (5.0 / 7168.0))))
    } else {
        angle(a, b)
    }
}

/// The distance over the ground `fig` between the points below the unit
/// vectors `a` and `b`, m: R times their angle on the sphere.
pub(super) fn surface_distance(fig: &Figure, a: &Vec3, b: &Vec3) -> f64 {
    if fig.is_sphere() {
        fig.equatorial_radius_m() * angle(a, b)
    } else {
        fig.distance(a, b)
    }
}

/// An angle in degrees brought into [−180, 180).
pub(super) fn wrap_deg(x: f64) -> f64 {
    (x + 180.0).rem_euclid(360.0) - 180.0
}

/// Latitude (geodetic on the ellipsoid) and east longitude (deg) on the
/// rotating body `fig` of inertial `r` at `t`, the site at `longitude0_rad`.
pub(super) fn lat_lon(fig: &Figure, omega: f64, longitude0_rad: f64, t: f64, r: &Vec3) -> (f64, f64) {
    let lat = if fig.is_sphere() { (r.z / r.norm()).clamp(-1.0, 1.0).asin() } else { fig.geodetic(r).0 };
    let lat = lat.to_degrees();
    let lon = (longitude0_rad + r.y.atan2(r.x) - omega * t).to_degrees();
    (lat, wrap_deg(lon))
}

/// The unit normal to the ground `fig` through `r`: r/|r| on the sphere,
/// the ellipsoid's normal at the geodetic latitude on the ellipsoid.
pub(super) fn normal(fig: &Figure, r: &Vec3) -> Vec3 {
    if fig.is_sphere() {
        return r / r.norm();
    }
    let (phi, _) = fig.geodetic(r);
    let p = r.x.hypot(r.y);
    let (cx, sy) = if p > 0.0 { (r.x / p, r.y / p) } else { (1.0, 0.0) };
    Vec3::new(phi.cos() * cx, phi.cos() * sy, phi.sin())
}

/// Where the vehicle at (`r`, `v`) is over the ground `fig` at `t`.
pub(super) fn ground(
    fig: &Figure,
    (omega, longitude0_rad): (f64, f64),
    t: f64,
    (r, v): (&Vec3, &Vec3),
    distance_m: f64,
) -> Ground {
    let (latitude_deg, longitude_deg) = lat_lon(fig, omega, longitude0_rad, t, r);
    let up = normal(fig, r);
    let v_ground = v - Vec3::new(-omega * r.y, omega * r.x, 0.0);
    let horizontal = v_ground - up * v_ground.dot(&up);
    let speed = horizontal.norm();
    // East is z × up; at a pole (no east) the x axis turned with the body stands in.
    let z_up = Vec3::z().cross(&up);
    let east = if z_up.norm() > 1e-12 {
        z_up.normalize()
    } else {
        let (s, c) = (omega * t).sin_cos();
        Vec3::new(-s, c, 0.0)
    };
    let north = up.cross(&east);
    let heading =
        (speed > 1e-6).then(|| horizontal.dot(&east).atan2(horizontal.dot(&north)).to_degrees().rem_euclid(360.0));
    Ground { latitude_deg, longitude_deg, heading_deg: heading, ground_speed_m_s: speed, downrange_m: distance_m }
}

/// The vacuum instantaneous impact point of (`r`, `v`) at `t` on the ground
/// `fig` turning at `omega`, the site at `longitude0_rad` with its
/// body-fixed up vector `site0`; `None` when the coast never comes down.
///
/// On the ellipsoid the conic is cut by the sphere through the ground below
/// the last cut, and again, until the radius moves by less than 0.1 mm (the
/// FAA handbook's iteration on the impact radius: the ground's radius
/// changes by at most 21 km pole to equator, so it converges in 3 to 5
/// passes). The latitude below the impact does not turn with the body, so
/// no pass needs the time of flight.
pub(super) fn impact_point(
    (mu, fig, omega): (f64, &Figure, f64),
    (longitude0_rad, site0): (f64, &Vec3),
    t: f64,
    (r, v): (&Vec3, &Vec3),
) -> Option<ImpactPoint> {
    let mut hit = impact_on_sphere(mu, fig.equatorial_radius_m(), r, v)?;
    if !fig.is_sphere() {
        for _ in 0..50 {
            let p = hit.position_m;
            let (now, ground) = (p.norm(), fig.radius_toward(&(p / p.norm())));
            if (now - ground).abs() < 1e-4 {
                break;
            }
            hit = impact_on_sphere(mu, ground, r, v)?;
        }
    }
    let at = t + hit.time_of_flight_s;
    let (latitude_deg, longitude_deg) = lat_lon(fig, omega, longitude0_rad, at, &hit.position_m);
    let below = body_fixed(omega, at, &hit.position_m);
    let range_m = surface_distance(fig, &below, site0);
    Some(ImpactPoint { latitude_deg, longitude_deg, range_m, time_of_flight_s: hit.time_of_flight_s })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn longitudes_wrap_into_the_half_open_range() {
        for (x, w) in [(0.0, 0.0), (180.0, -180.0), (-180.0, -180.0), (359.0, -1.0), (-190.0, 170.0), (540.0, -180.0)] {
            assert!((wrap_deg(x) - w).abs() < 1e-12, "{x} -> {}", wrap_deg(x));
        }
    }

    #[test]
    fn heading_and_place_on_a_turning_sphere() {
        let (omega, r0) = (7.292e-5, 6.371e6);
        // Due north at the equator, a quarter turn after t = 0: the site (lon 10°)
        // has turned under the inertial point.
        let t = std::f64::consts::FRAC_PI_2 / omega;
        let r = Vec3::new(0.0, r0, 0.0);
        let v = Vec3::new(-omega * r0, omega * r0, 0.0) + Vec3::new(0.0, 0.0, 100.0);
        let g = ground(&Figure::sphere(r0), (omega, 10f64.to_radians()), t, (&r, &v), 0.0);
        assert!(g.latitude_deg.abs() < 1e-9 && (g.longitude_deg - 10.0).abs() < 1e-9, "{g:?}");
        assert!((g.ground_speed_m_s - 100.0).abs() < 1e-6 && g.heading_deg.unwrap().abs() < 1e-6, "{g:?}");
        // Due east: 90°; west: 270°.
        let east =
            ground(&Figure::sphere(r0), (0.0, 0.0), 0.0, (&Vec3::new(r0, 0.0, 0.0), &Vec3::new(0.0, 5.0, 0.0)), 0.0);
        let west =
            ground(&Figure::sphere(r0), (0.0, 0.0), 0.0, (&Vec3::new(r0, 0.0, 0.0), &Vec3::new(0.0, -5.0, 0.0)), 0.0);
        assert!((east.heading_deg.unwrap() - 90.0).abs() < 1e-9 && (west.heading_deg.unwrap() - 270.0).abs() < 1e-9);
    }

    #[test]
    fn the_step_angle_is_the_angle() {
        for th in [0.0f64, 1e-9, 1e-5, 1e-3, 1e-2, 0.0499, 0.0501, 0.3, 3.0] {
            let (a, b) = (Vec3::x(), Vec3::new(th.cos(), th.sin(), 0.0));
            assert!((step_angle(&a, &b) - th).abs() <= 1e-13 * th.max(1e-6), "{th}: {}", step_angle(&a, &b));
        }
    }

    #[test]
    fn the_track_sums_arcs_past_half_the_circumference() {
        let r0 = 1000.0;
        let mut track = Track::new(Vec3::x());
        let n = 300;
        for k in 1..=n {
            let a = 1.5 * std::f64::consts::TAU * k as f64 / n as f64;
            track.advance(0.0, &Figure::sphere(r0), 0.0, &Vec3::new(a.cos(), a.sin(), 0.0));
        }
        let flown = track.at(0.0, &Figure::sphere(r0), 0.0, &Vec3::new(-1.0, 0.0, 0.0));
        assert!((flown - 1.5 * std::f64::consts::TAU * r0).abs() < 1e-9 * r0, "{flown}");
    }
}
