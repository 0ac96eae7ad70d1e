//! Atmosphere models: density, pressure, temperature and speed of sound as
//! functions of geometric altitude; the rule of where an orbit is clear of
//! the atmosphere.
//!
//! **Units:** altitudes in m, density in kg/m³, pressure in Pa, temperature
//! in K, speeds in m/s.
//!
//! The models: [`Atmosphere::Exponential`] (isothermal, S0-6), the U.S.
//! Standard Atmosphere 1976 ([`us76`]) and Kerbin's curves from KSP ([`ksp`]).

pub mod ksp;
pub mod us76;

use crate::constants::G0;
use serde::Serialize;

/// Ratio of specific heats of air, used for the speed of sound of the
/// exponential models.
pub const AIR_GAMMA: f64 = 1.4;

/// Default top of the U.S. Standard Atmosphere 1976 as the flight uses it, m:
/// 400 000 ft (121.92 km), the entry interface of re-entry practice, where the
/// density (about 1.8·10⁻⁸ kg/m³) no longer matters to a launch or to one pass
/// of an orbit. The standard's table goes on to 1000 km; a file may raise the
/// top up to there (`top_m`).
pub const US76_DEFAULT_TOP_M: f64 = 121_920.0;

/// Density below which the air no longer matters to an orbit's classification,
/// kg/m³: 2·10⁻⁸, the U.S. Standard Atmosphere's density near 121 km (its
/// 120 km value is 2.222·10⁻⁸), i.e. at the entry interface. An orbit whose
/// periapsis is above the altitude where the model's density falls to this
/// value (and never above the model's top) is an orbit, not a suborbital arc;
/// see [`Atmosphere::stable_altitude`] and docs/equations.md, "Orbit or
/// suborbital".
pub const ORBIT_DENSITY_KG_M3: f64 = 2e-8;

/// Equivalent scale height of the U.S. Standard Atmosphere 1976, m: the height
/// of an exponential atmosphere with the same sea-level density and the same
/// column mass ∫ρ dz (from 0 to the default top), for estimators that need a
/// scale height (tested against the integral).
pub const US76_EQUIVALENT_SCALE_HEIGHT_M: f64 = 8454.0;
/// Equivalent scale height of KSP's Kerbin, m (as [`US76_EQUIVALENT_SCALE_HEIGHT_M`],
/// from 0 to 70 km; tested against the integral).
pub const KSP_KERBIN_EQUIVALENT_SCALE_HEIGHT_M: f64 = 6762.4;

/// The state of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Air {
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Temperature, K (0 where there is no air).
    pub temperature_k: f64,
    /// Speed of sound a = √(γ·R·T/M), m/s (0 where there is no air).
    pub speed_of_sound_m_s: f64,
}

/// A model of a body's atmosphere.
///
/// Above the top the atmosphere ends: density and pressure are zero
/// there, so the top is a (small) discontinuity that the flight sequencer
/// treats as an event.
///
/// Serialised (JSON) as `{ "model": …, … }`: the exponential model with its
/// four numbers; the tabulated models with the same four keys as the
/// exponential one (their surface density and pressure, equivalent scale
/// height and top), so a reader of the old keys finds them for every model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// No atmosphere at all.
    Vacuum,
    /// Isothermal exponential atmosphere ρ(h) = ρ0·exp(−h/H), p(h) = p0·exp(−h/H)
    /// (S0-6; S2-4.24). Both decay with the same scale height, as in an
    /// isothermal ideal gas. Its temperature is the one its scale height
    /// implies for air under standard gravity, T = g0·H·M/R, so its speed of
    /// sound is a = √(γ·g0·H) at every altitude (docs/equations.md,
    /// "Speed of sound and Mach number").
    Exponential {
        /// Density at the reference (zero) altitude, kg/m³.
        surface_density_kg_m3: f64,
        /// Pressure at the reference (zero) altitude, Pa.
        surface_pressure_pa: f64,
        /// Scale height H, m: the altitude over which ρ and p fall by a factor e.
        scale_height_m: f64,
        /// Altitude above which the atmosphere is taken to be vacuum, m.
        top_altitude_m: f64,
    },
    /// The U.S. Standard Atmosphere 1976 ([`us76`]): its seven layers to
    /// 86 km and its tabulated values above, vacuum above `top_altitude_m`.
    Us1976 {
        /// Altitude above which the atmosphere is taken to be vacuum, m
        /// (at most 1000 km, the standard's table top; default [`US76_DEFAULT_TOP_M`]).
        top_altitude_m: f64,
        /// Factor on the standard's density (1 for the standard itself): a
        /// density dispersion of a Monte Carlo campaign. Pressure, and so the
        /// engines' specific impulse, is the standard's.
        density_factor: f64,
    },
    /// Kerbin's atmosphere from KSP's own pressure and temperature curves
    /// ([`ksp`]), top at 70 km.
    KerbinKsp {
        /// Factor on KSP's density (1 for the game's own): a density
        /// dispersion of a Monte Carlo campaign; pressure is the game's.
        density_factor: f64,
    },
}

impl Serialize for Atmosphere {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let model = match self {
            Atmosphere::Vacuum => "vacuum",
            Atmosphere::Exponential { .. } => "exponential",
            Atmosphere::Us1976 { .. } => "us1976",
            Atmosphere::KerbinKsp { .. } => "kerbin-ksp",
        };
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("model", model)?;
        if let (Some(h), Some(top)) = (self.scale_height(), self.top()) {
            m.serialize_entry("surface_density_kg_m3", &self.surface_density())?;
            m.serialize_entry("surface_pressure_pa", &self.surface_pressure())?;
            m.serialize_entry("scale_height_m", &h)?;
            m.serialize_entry("top_altitude_m", &top)?;
        }
        m.end()
    }
}

impl Atmosphere {
    /// The U.S. Standard Atmosphere 1976 with its default top.
    pub const US1976: Atmosphere = Atmosphere::Us1976 { top_altitude_m: US76_DEFAULT_TOP_M, density_factor: 1.0 };

    /// KSP's Kerbin atmosphere as the game has it.
    pub const KERBIN_KSP: Atmosphere = Atmosphere::KerbinKsp { density_factor: 1.0 };

    /// Density at `altitude_m` (kg/m³); zero above the top and for vacuum.
    #[inline]
    pub fn density(&self, altitude_m: f64) -> f64 {
        self.density_pressure(altitude_m).0
    }

    /// Density and pressure at `altitude_m` (kg/m³, Pa).
    #[inline]
    pub fn density_pressure(&self, altitude_m: f64) -> (f64, f64) {
        let a = self.air(altitude_m);
        (a.density_kg_m3, a.pressure_pa)
    }

    /// Density, pressure, temperature and speed of sound at `altitude_m`;
    /// all zero above the top and for vacuum.
    ///
    /// ```
    /// use ascent_core::Atmosphere;
    /// let sea = Atmosphere::US1976.air(0.0);
    /// assert!((sea.pressure_pa - 101_325.0).abs() < 1.0);
    /// assert!((sea.temperature_k - 288.15).abs() < 1e-6);
    /// assert!((sea.speed_of_sound_m_s - 340.29).abs() < 0.01);
    /// assert!(Atmosphere::US1976.air(11_000.0).density_kg_m3 < 0.4 * sea.density_kg_m3);
    /// assert_eq!(Atmosphere::Vacuum.air(0.0).density_kg_m3, 0.0);
    /// ```
    // Always inlined: the right-hand side's call of it is the hot path (kept
    // out of line once the wind's calm test grew `derive`, a Z-MAP flight
    // took 2 % more instructions).
    #[inline(always)]
    pub fn air(&self, altitude_m: f64) -> Air {
        match *self {
            Atmosphere::Vacuum => Air::default(),
            Atmosphere::Exponential { surface_density_kg_m3, surface_pressure_pa, scale_height_m, top_altitude_m } => {
                if altitude_m >= top_altitude_m {
                    Air::default()
                } else {
                    // Below the sphere (only inside a trial step, or in the
                    // millimetre before the impact event) the exponential goes
                    // on, smoothly, down to one scale height, then stays.
                    // (×1/H: the reciprocal is worked out beside the altitude, not after it.)
                    let f = (-altitude_m.max(-scale_height_m) * (1.0 / scale_height_m)).exp();
                    Air {
                        density_kg_m3: surface_density_kg_m3 * f,
                        pressure_pa: surface_pressure_pa * f,
                        temperature_k: G0 * scale_height_m * us76::M0_KG_MOL / us76::R_STAR,
                        speed_of_sound_m_s: (AIR_GAMMA * G0 * scale_height_m).sqrt(),
                    }
                }
            }
            Atmosphere::Us1976 { top_altitude_m, density_factor } => {
                if altitude_m >= top_altitude_m {
                    Air::default()
                } else {
                    let (t, p, rho, _) = us76::state(altitude_m);
                    Air {
                        density_kg_m3: rho * density_factor,
                        pressure_pa: p,
                        temperature_k: t,
                        speed_of_sound_m_s: (us76::GAMMA * us76::R_STAR * t / us76::M0_KG_MOL).sqrt(),
                    }
                }
            }
            Atmosphere::KerbinKsp { density_factor } => {
                let (t, p, rho, _) = ksp::state(altitude_m);
                if rho <= 0.0 {
                    Air::default()
                } else {
                    Air {
                        density_kg_m3: rho * density_factor,
                        pressure_pa: p,
                        temperature_k: t,
                        speed_of_sound_m_s: (ksp::ADIABATIC_INDEX * ksp::GAS_CONSTANT * t / ksp::MOLAR_MASS_KG_MOL)
                            .sqrt(),
                    }
                }
            }
        }
    }

    /// The derivative of the density with altitude dρ/dh at `altitude_m`,
    /// kg/m⁴ (zero above the top and for vacuum).
    pub fn density_gradient(&self, altitude_m: f64) -> f64 {
        match *self {
            Atmosphere::Vacuum => 0.0,
            Atmosphere::Exponential { scale_height_m, .. } => {
                if altitude_m < -scale_height_m {
                    0.0
                } else {
                    -self.density(altitude_m) / scale_height_m
                }
            }
            Atmosphere::Us1976 { top_altitude_m, density_factor } => {
                if altitude_m >= top_altitude_m {
                    0.0
                } else {
                    us76::state(altitude_m).3 * density_factor
                }
            }
            Atmosphere::KerbinKsp { density_factor } => ksp::state(altitude_m).3 * density_factor,
        }
    }

    /// Pressure at `altitude_m` (Pa); zero above the top and for vacuum.
    #[inline]
    pub fn pressure(&self, altitude_m: f64) -> f64 {
        self.density_pressure(altitude_m).1
    }

    /// Pressure at zero altitude (Pa): the reference at which engines deliver
    /// their sea-level specific impulse. Zero for vacuum.
    pub fn surface_pressure(&self) -> f64 {
        match *self {
            Atmosphere::Vacuum => 0.0,
            Atmosphere::Exponential { surface_pressure_pa, .. } => surface_pressure_pa,
            Atmosphere::Us1976 { .. } | Atmosphere::KerbinKsp { .. } => self.pressure(0.0),
        }
    }

    /// Density at zero altitude (kg/m³); zero for vacuum.
    pub fn surface_density(&self) -> f64 {
        self.density(0.0)
    }

    /// The model's smooth continuation past its top: the same air below the
    /// top, and above it the model's own formulas carried on instead of the
    /// cut to vacuum (the exponential goes on decaying; the 1976 standard
    /// goes on into its tabulated thermosphere, up to the table's end).
    /// Kerbin's KSP curves already reach zero pressure with zero slope at
    /// their top, so they are returned as they are.
    ///
    /// For the equations of motion of a segment that lives below the top and
    /// ends where the vehicle rises through it: its trial steps may reach past
    /// the top, and the cut there (pressure and density jumping to zero) would
    /// make every step across it fail the error test, while no state past the
    /// top is kept (the event ends the segment there).
    pub fn continued_past_top(&self) -> Atmosphere {
        match *self {
            Atmosphere::Exponential { surface_density_kg_m3, surface_pressure_pa, scale_height_m, .. } => {
                Atmosphere::Exponential {
                    surface_density_kg_m3,
                    surface_pressure_pa,
                    scale_height_m,
                    top_altitude_m: f64::INFINITY,
                }
            }
            Atmosphere::Us1976 { top_altitude_m, density_factor } => {
                Atmosphere::Us1976 { top_altitude_m: top_altitude_m.max(us76::TABLE_TOP_M), density_factor }
            }
            Atmosphere::Vacuum | Atmosphere::KerbinKsp { .. } => *self,
        }
    }

    /// Altitude of the top of the atmosphere (m); `None` for vacuum.
    pub fn top(&self) -> Option<f64> {
        match *self {
            Atmosphere::Vacuum => None,
            Atmosphere::Exponential { top_altitude_m, .. } | Atmosphere::Us1976 { top_altitude_m, .. } => {
                Some(top_altitude_m)
            }
            Atmosphere::KerbinKsp { .. } => Some(ksp::TOP_M),
        }
    }

    /// The scale height (m); `None` for vacuum. For the tabulated models, the
    /// equivalent scale height (same surface density and column mass).
    pub fn scale_height(&self) -> Option<f64> {
        match *self {
            Atmosphere::Vacuum => None,
            Atmosphere::Exponential { scale_height_m, .. } => Some(scale_height_m),
            Atmosphere::Us1976 { .. } => Some(US76_EQUIVALENT_SCALE_HEIGHT_M),
            Atmosphere::KerbinKsp { .. } => Some(KSP_KERBIN_EQUIVALENT_SCALE_HEIGHT_M),
        }
    }

    /// Lowest periapsis altitude of an orbit (m): below it the path is
    /// suborbital. The lower of the model's top and the altitude where its
    /// density falls to [`ORBIT_DENSITY_KG_M3`] for the models whose density
    /// fades smoothly (exponential, US76); KSP's Kerbin has a hard edge and
    /// the game's own rule, its top (70 km); the surface for a vacuum body.
    pub fn stable_altitude(&self) -> f64 {
        match *self {
            Atmosphere::Vacuum => 0.0,
            Atmosphere::Exponential { surface_density_kg_m3, scale_height_m, top_altitude_m, .. } => {
                let faded = if surface_density_kg_m3 > ORBIT_DENSITY_KG_M3 {
                    scale_height_m * (surface_density_kg_m3 / ORBIT_DENSITY_KG_M3).ln()
                } else {
                    0.0
                };
                faded.min(top_altitude_m)
            }
            Atmosphere::Us1976 { top_altitude_m, .. } => {
                us76::altitude_of_density(ORBIT_DENSITY_KG_M3).min(top_altitude_m)
            }
            Atmosphere::KerbinKsp { .. } => ksp::TOP_M,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const KERBIN: Atmosphere = Atmosphere::Exponential {
        surface_density_kg_m3: 1.225,
        surface_pressure_pa: 101_325.0,
        scale_height_m: 5600.0,
        top_altitude_m: 70_000.0,
    };

    #[test]
    fn exponential_decays_by_e_per_scale_height() {
        assert_relative_eq!(KERBIN.density(0.0), 1.225);
        assert_relative_eq!(KERBIN.density(5600.0), 1.225 / std::f64::consts::E, max_relative = 1e-15);
        assert_relative_eq!(KERBIN.pressure(11_200.0), 101_325.0 * (-2.0f64).exp(), max_relative = 1e-15);
    }

    #[test]
    fn nothing_above_the_top_or_in_vacuum() {
        assert_eq!(KERBIN.density(70_000.0), 0.0);
        assert_eq!(KERBIN.pressure(1e6), 0.0);
        assert!(KERBIN.density(69_999.0) > 0.0);
        assert_eq!(Atmosphere::Vacuum.density_pressure(0.0), (0.0, 0.0));
        assert_eq!(Atmosphere::Vacuum.stable_altitude(), 0.0);
        assert_eq!(KERBIN.stable_altitude(), 70_000.0);
        // 5600 m · ln(1.225 / 2e-8) = 100.4 km: above the top, so the top rules.
        assert!(5600.0 * (1.225f64 / ORBIT_DENSITY_KG_M3).ln() > 70_000.0);
    }
}
