//! The crate's vector type: a leaf every room may import (re-exported at the
//! root as `ascent_core::Vec3`).

/// A 3-vector of f64 (positions in m, velocities in m/s, …).
pub type Vec3 = nalgebra::Vector3<f64>;
