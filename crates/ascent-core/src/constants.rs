//! Physical constants shared by the models: a leaf module that imports
//! nothing, so that the atmospheres, the bodies and the vehicles can all use
//! them without importing each other.

/// Standard gravity, used to convert specific impulse in seconds to exhaust
/// velocity in m/s (KSP uses the same value), m/s².
pub const G0: f64 = 9.80665;

/// Gravitational constant used by seed 000 (sic: 6.6·10⁻¹¹, not 6.674·10⁻¹¹), m³/(kg·s²).
pub const G_SEED_000: f64 = 6.6e-11;
