//! # ascent-core
//!
//! The physics core of the `ascent` rocket-ascent simulator: vehicles,
//! bodies and atmospheres, equations of motion, integrators with event
//! location, Keplerian orbits, the flight sequencer, and the textbook Δv
//! estimators of seed 002.
//!
//! Pure: no file or terminal I/O, no global state, no panics on any input —
//! every fallible call returns a `Result`. Units are SI (m, s, kg, N, Pa,
//! rad) inside; states are in the body-centred inertial frame.
//!
//! ```
//! use ascent_core::{file, flight, mission::Options};
//! let f = file::load_str(file::ZMAP_TOML)?;          // the seed's vehicle
//! let flight = flight::simulate(&f.vehicle, &f.mission, &Options::default())?;
//! let orbit = flight.final_orbit.expect("the seed's vehicle reaches orbit");
//! assert_eq!(flight.outcome, flight::Outcome::Orbit);
//! assert!(orbit.periapsis_altitude_m > 70e3); // above Kerbin's air
//! println!("{:?}: periapsis {:.0} m", flight.outcome, orbit.periapsis_altitude_m);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
// The core promises no undefined behaviour on any input; its fuzzing runs
// without AddressSanitizer on that account (fuzz/RESULTS.md).
#![forbid(unsafe_code)]

pub mod atmosphere;
pub mod body;
pub mod check;
pub mod constants;
pub mod dynamics;
pub mod environment;
pub mod estimate;
pub mod file;
pub mod flight;
pub mod gravity;
pub mod guidance;
pub mod integrate;
pub mod mission;
pub mod optimize;
pub mod orbit;
pub mod roots;
pub mod staging;
pub mod studies;
pub mod vehicle;

/// A 3-vector of f64 (positions in m, velocities in m/s, …).
pub type Vec3 = nalgebra::Vector3<f64>;
