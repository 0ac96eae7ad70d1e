//! Launch vehicles: stages, engines, payload and aerodynamics (validated domain types).
//!
//! These types are built by [`crate::file`] from a vehicle file, or directly
//! by a library user through [`Vehicle::new`], which checks the invariants the
//! rest of the crate relies on (positive masses, Isp > 0, …).
//!
//! **Units:** kg, kg/s, m/s, m², Pa.

use crate::body::G0;
use crate::file::{echo, fmt_num};
use crate::mission::Problem;
use crate::sequence::Sequence;
use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// A group of identical engines.
///
/// Mass flow is constant at full throttle; thrust at ambient pressure p is
/// ṁ·v_e(p) (S0-8) with the effective exhaust velocity linear in pressure
/// between its vacuum and sea-level values:
/// v_e(p) = v_vac + (v_sl − v_vac)·p/p_sl, where p_sl is the body's surface
/// pressure (the seed's "1 atm"; SPEC.md replaces its time-linear S0-9 by this).
/// It never goes below zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Engine {
    /// Number of engines in the group.
    pub count: u32,
    /// Mass flow of one engine at full throttle, kg/s.
    pub mass_flow_kg_s: f64,
    /// Effective exhaust velocity at sea level (Isp_sl·g0), m/s.
    pub exhaust_velocity_sl_m_s: f64,
    /// Effective exhaust velocity in vacuum (Isp_vac·g0), m/s.
    pub exhaust_velocity_vac_m_s: f64,
}

impl Engine {
    /// An engine group from specific impulses in seconds (converted with g0 = 9.80665).
    pub fn from_isp(count: u32, mass_flow_kg_s: f64, isp_sl_s: f64, isp_vac_s: f64) -> Engine {
        Engine {
            count,
            mass_flow_kg_s,
            exhaust_velocity_sl_m_s: isp_sl_s * G0,
            exhaust_velocity_vac_m_s: isp_vac_s * G0,
        }
    }

    /// Total mass flow of the group at full throttle, kg/s.
    pub fn total_mass_flow(&self) -> f64 {
        self.count as f64 * self.mass_flow_kg_s
    }

    /// Effective exhaust velocity at ambient pressure `p_pa`, given the
    /// reference sea-level pressure `p_sl_pa`, m/s.
    pub fn exhaust_velocity(&self, p_pa: f64, p_sl_pa: f64) -> f64 {
        if p_sl_pa <= 0.0 {
            return self.exhaust_velocity_vac_m_s;
        }
        let v = self.exhaust_velocity_vac_m_s
            + (self.exhaust_velocity_sl_m_s - self.exhaust_velocity_vac_m_s) * p_pa / p_sl_pa;
        v.max(0.0)
    }

    /// Thrust of the whole group at full throttle and ambient pressure `p_pa`, N.
    pub fn thrust(&self, p_pa: f64, p_sl_pa: f64) -> f64 {
        self.total_mass_flow() * self.exhaust_velocity(p_pa, p_sl_pa)
    }

    /// The engine rules, reported at `place` (see [`Vehicle::validate`]).
    fn check(&self, place: &Place) -> Result<(), VehicleError> {
        if self.count == 0 || self.count > MAX_ENGINE_COUNT {
            return Err(VehicleError::Count { place: place.clone(), count: i64::from(self.count) });
        }
        let c = Checker { place };
        c.positive(Field::ExhaustVelocitySl, self.exhaust_velocity_sl_m_s)?;
        c.at_least(Field::ExhaustVelocitySl, self.exhaust_velocity_sl_m_s, MIN_EXHAUST_VELOCITY_M_S)?;
        c.positive(Field::ExhaustVelocityVac, self.exhaust_velocity_vac_m_s)?;
        c.at_least(Field::ExhaustVelocityVac, self.exhaust_velocity_vac_m_s, MIN_EXHAUST_VELOCITY_M_S)?;
        c.at_most(Field::ExhaustVelocityVac, self.exhaust_velocity_vac_m_s, MAX_EXHAUST_VELOCITY_M_S)?;
        if self.exhaust_velocity_sl_m_s > self.exhaust_velocity_vac_m_s {
            return Err(VehicleError::SeaLevelAboveVacuum {
                place: place.clone(),
                sl: self.exhaust_velocity_sl_m_s,
                vac: self.exhaust_velocity_vac_m_s,
            });
        }
        c.positive(Field::MassFlow, self.mass_flow_kg_s)?;
        c.at_least(Field::MassFlow, self.mass_flow_kg_s, MIN_MASS_FLOW_KG_S)?;
        let thrust = self.thrust(0.0, 1.0);
        if thrust > MAX_THRUST_N {
            return c.fail(Field::MassFlow, self.mass_flow_kg_s, Problem::ThrustTooLarge { thrust_n: thrust });
        }
        c.at_most(Field::MassFlow, self.mass_flow_kg_s, MAX_MASS_FLOW_KG_S)
    }
}

/// One stage: structure, propellant and engines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stage {
    /// Name, for messages and reports.
    pub name: String,
    /// Mass without propellant (structure, tanks, engines), kg.
    pub dry_mass_kg: f64,
    /// Usable propellant, kg.
    pub propellant_kg: f64,
    /// Engine groups.
    pub engines: Vec<Engine>,
    /// Ignites together with the next stage and separates at its own burnout
    /// (strap-on boosters).
    pub burns_with_next: bool,
    /// How many times the stage's engines can ignite (`None`: unlimited).
    /// The sequencer counts each ignition and each relight after a cut-off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ignitions: Option<u32>,
}

impl Stage {
    /// Wet mass, kg.
    pub fn wet_mass(&self) -> f64 {
        self.dry_mass_kg + self.propellant_kg
    }

    /// Total mass flow at full throttle, kg/s.
    pub fn mass_flow(&self) -> f64 {
        self.engines.iter().map(Engine::total_mass_flow).sum()
    }

    /// Thrust at full throttle and ambient pressure `p_pa` (reference `p_sl_pa`), N.
    pub fn thrust(&self, p_pa: f64, p_sl_pa: f64) -> f64 {
        self.engines.iter().map(|e| e.thrust(p_pa, p_sl_pa)).sum()
    }

    /// Mass-flow-weighted exhaust velocity at `p_pa` (S2-1.14), m/s.
    pub fn exhaust_velocity(&self, p_pa: f64, p_sl_pa: f64) -> f64 {
        self.thrust(p_pa, p_sl_pa) / self.mass_flow()
    }

    /// Burn time at full throttle, s.
    pub fn burn_time(&self) -> f64 {
        self.propellant_kg / self.mass_flow()
    }
}

/// Aerodynamic data: a drag coefficient (constant, or a table against Mach
/// number) and a reference area.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Aero {
    /// Drag coefficient C_x (C_d), dimensionless. With a table, the flight
    /// uses the table and the estimators this constant (a file that gives
    /// only a table gets the table's largest C_d here).
    pub drag_coefficient: f64,
    /// Reference area S, m² (S0-7: π·d²/4 from a diameter).
    pub reference_area_m2: f64,
    /// C_d against Mach number; empty for a constant C_d.
    #[serde(skip_serializing_if = "DragTable::is_empty")]
    pub drag_coefficient_table: DragTable,
}

impl Aero {
    /// A constant drag coefficient `drag_coefficient` on `reference_area_m2`.
    pub const fn constant(drag_coefficient: f64, reference_area_m2: f64) -> Aero {
        Aero { drag_coefficient, reference_area_m2, drag_coefficient_table: DragTable::NONE }
    }

    /// The drag coefficient at Mach number `mach`: the table's when there is
    /// one, else the constant.
    #[inline]
    pub fn drag_coefficient_at(&self, mach: f64) -> f64 {
        if self.drag_coefficient_table.is_empty() {
            self.drag_coefficient
        } else {
            self.drag_coefficient_table.at(mach)
        }
    }
}

/// Largest number of points of a drag table.
pub const MAX_DRAG_TABLE_POINTS: usize = 64;

/// A drag coefficient against Mach number: points (Mach, C_d) with strictly
/// increasing Mach, linear between them, held at the end values outside.
/// Fixed capacity ([`MAX_DRAG_TABLE_POINTS`]) so that [`Aero`] stays `Copy`
/// and a lookup allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragTable {
    len: usize,
    points: [[f64; 2]; MAX_DRAG_TABLE_POINTS],
}

impl Default for DragTable {
    fn default() -> Self {
        DragTable::NONE
    }
}

impl Serialize for DragTable {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.points().serialize(s)
    }
}

/// Why a drag table was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DragTableProblem {
    /// Fewer than two points.
    TooFewPoints,
    /// More than [`MAX_DRAG_TABLE_POINTS`].
    TooManyPoints,
    /// A Mach number that is negative or not finite.
    BadMach,
    /// A Mach number not above the one before it.
    MachNotIncreasing,
    /// A drag coefficient that is negative, not finite or above [`MAX_DRAG_COEFFICIENT`].
    BadDragCoefficient,
}

impl DragTableProblem {
    /// The rule, in words.
    pub fn text(self) -> String {
        match self {
            DragTableProblem::TooFewPoints => "give at least two points [mach, drag_coefficient]".into(),
            DragTableProblem::TooManyPoints => format!("at most {MAX_DRAG_TABLE_POINTS} points are accepted"),
            DragTableProblem::BadMach => "the Mach number must be finite and not negative".into(),
            DragTableProblem::MachNotIncreasing => "Mach numbers must increase strictly from point to point".into(),
            DragTableProblem::BadDragCoefficient => {
                format!("the drag coefficient must be finite, from 0 to {}", fmt_num(MAX_DRAG_COEFFICIENT))
            }
        }
    }
}

impl DragTable {
    /// No table.
    pub const NONE: DragTable = DragTable { len: 0, points: [[0.0; 2]; MAX_DRAG_TABLE_POINTS] };

    /// A table from points (Mach, C_d), checked ([`DragTable::check`]).
    pub fn new(points: &[[f64; 2]]) -> Result<DragTable, VehicleError> {
        DragTable::check(points)?;
        let mut t = DragTable::NONE;
        t.points[..points.len()].copy_from_slice(points);
        t.len = points.len();
        Ok(t)
    }

    /// The rules of a table: 2 to [`MAX_DRAG_TABLE_POINTS`] points, Mach
    /// finite, ≥ 0 and strictly increasing, C_d within the drag coefficient's bounds.
    pub fn check(points: &[[f64; 2]]) -> Result<(), VehicleError> {
        let fail = |point: usize, problem: DragTableProblem| {
            let [mach, cd] = points.get(point).copied().unwrap_or([f64::NAN; 2]);
            Err(VehicleError::DragTable { point, mach, cd, problem })
        };
        if points.len() < 2 {
            return fail(0, DragTableProblem::TooFewPoints);
        }
        if points.len() > MAX_DRAG_TABLE_POINTS {
            return fail(MAX_DRAG_TABLE_POINTS, DragTableProblem::TooManyPoints);
        }
        for (i, &[mach, cd]) in points.iter().enumerate() {
            if !(mach.is_finite() && mach >= 0.0) {
                return fail(i, DragTableProblem::BadMach);
            }
            if i > 0 && mach <= points[i - 1][0] {
                return fail(i, DragTableProblem::MachNotIncreasing);
            }
            if !(cd.is_finite() && (0.0..=MAX_DRAG_COEFFICIENT).contains(&cd)) {
                return fail(i, DragTableProblem::BadDragCoefficient);
            }
        }
        Ok(())
    }

    /// The points (Mach, C_d).
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points[..self.len]
    }

    /// Whether there is no table.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The largest C_d of the table (0 for none).
    pub fn max_drag_coefficient(&self) -> f64 {
        self.points().iter().fold(0.0, |m, p| m.max(p[1]))
    }

    /// C_d at Mach `mach`: linear between the points around it (found by
    /// binary search), held at the end values; 0 for an empty table.
    #[inline]
    pub fn at(&self, mach: f64) -> f64 {
        let p = self.points();
        let (Some(first), Some(last)) = (p.first(), p.last()) else {
            return 0.0;
        };
        // NaN (no air) falls here too: the first point.
        if mach.is_nan() || mach <= first[0] {
            return first[1];
        }
        if mach >= last[0] {
            return last[1];
        }
        // 1 ≤ i < len: p[i − 1][0] ≤ mach < p[i][0].
        let i = p.partition_point(|q| q[0] <= mach).clamp(1, p.len() - 1);
        let ([m0, c0], [m1, c1]) = (p[i - 1], p[i]);
        c0 + (c1 - c0) * (mach - m0) / (m1 - m0)
    }
}

/// A complete launch vehicle. Stages are listed in separation order:
/// `stages[0]` separates first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
    /// Name, for reports.
    pub name: String,
    /// Stages in separation order.
    pub stages: Vec<Stage>,
    /// Payload mass carried above the last stage, kg.
    pub payload_kg: f64,
    /// Aerodynamics.
    pub aero: Aero,
    /// Jettisons, throttle profiles, engine cut-offs and coasts (empty: none).
    #[serde(skip_serializing_if = "Sequence::is_empty")]
    pub sequence: Sequence,
}

/// Where in a vehicle a rule was broken.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Place {
    /// The vehicle as a whole (its lift-off mass).
    Vehicle,
    /// The `[payload]` table.
    Payload,
    /// The `[aero]` table.
    Aero,
    /// A stage: 0-based index and name.
    Stage {
        /// 0-based index in `stages` (the file's `[[stage]]` order).
        index: usize,
        /// The stage's name.
        name: String,
    },
    /// An engine group of a stage.
    Engine {
        /// 0-based stage index.
        stage: usize,
        /// The stage's name.
        name: String,
        /// 0-based index in the stage's `engines`.
        engine: usize,
    },
    /// A stage's `throttle_bucket`.
    Bucket {
        /// 0-based stage index.
        stage: usize,
        /// The stage's name.
        name: String,
    },
    /// The `cutoff` of an engine group of a stage.
    Cutoff {
        /// 0-based stage index.
        stage: usize,
        /// The stage's name.
        name: String,
        /// 0-based index in the stage's `engines`.
        engine: usize,
    },
    /// A `[[jettison]]`: 0-based index and name.
    Jettison {
        /// 0-based index in the file's `[[jettison]]` order.
        index: usize,
        /// The jettison's name.
        name: String,
    },
    /// The `at` condition of a `[[jettison]]`.
    JettisonAt {
        /// 0-based index in the file's `[[jettison]]` order.
        index: usize,
        /// The jettison's name.
        name: String,
    },
}

impl Place {
    /// The file key path of this place, 0-based indices in brackets as in the
    /// file's arrays: `stage[1]`, `stage[1].engines[0]`, `aero`, `payload`.
    pub fn path(&self) -> Option<String> {
        match self {
            Place::Vehicle => None,
            Place::Payload => Some("payload".into()),
            Place::Aero => Some("aero".into()),
            Place::Stage { index, .. } => Some(format!("stage[{index}]")),
            Place::Engine { stage, engine, .. } => Some(format!("stage[{stage}].engines[{engine}]")),
            Place::Bucket { stage, .. } => Some(format!("stage[{stage}].throttle_bucket")),
            Place::Cutoff { stage, engine, .. } => Some(format!("stage[{stage}].engines[{engine}].cutoff")),
            Place::Jettison { index, .. } => Some(format!("jettison[{index}]")),
            Place::JettisonAt { index, .. } => Some(format!("jettison[{index}].at")),
        }
    }
}

impl fmt::Display for Place {
    /// As in messages: `stage 2 "core": engine 1` (1-based, the way people count).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Vehicle => write!(f, "vehicle"),
            Place::Payload => write!(f, "payload"),
            Place::Aero => write!(f, "aero"),
            Place::Stage { index, name } => write!(f, "{}", stage_place(*index, name)),
            Place::Engine { stage, name, engine } => write!(f, "{}: engine {}", stage_place(*stage, name), engine + 1),
            Place::Bucket { stage, name } => write!(f, "{}: throttle_bucket", stage_place(*stage, name)),
            Place::Cutoff { stage, name, engine } => {
                write!(f, "{}: engine {}: cutoff", stage_place(*stage, name), engine + 1)
            }
            Place::Jettison { index, name } => write!(f, "jettison {} \"{}\"", index + 1, echo(name)),
            Place::JettisonAt { index, name } => write!(f, "jettison {} \"{}\": at", index + 1, echo(name)),
        }
    }
}

/// A broken vehicle invariant. [`Vehicle::validate`] is the one home of the
/// vehicle rules; the file loader reports these same errors, at the line and
/// column of the key ([`VehicleError::field`]) and in the units the file used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VehicleError {
    /// The vehicle has no stage.
    #[error("the vehicle has no [[stage]]")]
    NoStages,
    /// More stages than [`MAX_STAGES`].
    #[error("the vehicle has {count} stages: at most {MAX_STAGES} are accepted (run time grows with the square of the stage count)")]
    TooManyStages {
        /// How many stages the vehicle has.
        count: usize,
    },
    /// A number out of its range.
    #[error("{place}: {} = {}: {}", .field.key(), fmt_num(*.value), .problem.text(&|x| x))]
    Value {
        /// Which stage, engine group or table.
        place: Place,
        /// Which field.
        field: Field,
        /// The offending value, in the field's own unit.
        value: f64,
        /// What is wrong with it.
        problem: Problem,
    },
    /// A stage has no engine.
    #[error("{place}: has no engines (give engines = [{{ … }}])")]
    NoEngine {
        /// Which stage.
        place: Place,
    },
    /// An engine group of zero engines, or more than [`MAX_ENGINE_COUNT`].
    #[error("{place}: count = {count}: must be a whole number from 1 to {MAX_ENGINE_COUNT}")]
    Count {
        /// Which engine group.
        place: Place,
        /// The count given (a file may give any whole number).
        count: i64,
    },
    /// Sea-level exhaust velocity above the vacuum one.
    #[error("{place}: sea-level exhaust velocity {sl:.1} m/s exceeds the vacuum value {vac:.1} m/s")]
    SeaLevelAboveVacuum {
        /// Which engine group.
        place: Place,
        /// Sea-level exhaust velocity, m/s.
        sl: f64,
        /// Vacuum exhaust velocity, m/s.
        vac: f64,
    },
    /// A drag table that breaks a rule ([`DragTable::check`]).
    #[error("aero: drag_coefficient_table point {} = [{}, {}]: {}", .point + 1, fmt_num(*.mach), fmt_num(*.cd), .problem.text())]
    DragTable {
        /// 0-based index of the offending point.
        point: usize,
        /// Its Mach number (NaN when there is no such point).
        mach: f64,
        /// Its drag coefficient (NaN when there is no such point).
        cd: f64,
        /// Which rule.
        problem: DragTableProblem,
    },
    /// The last stage may not be marked as burning with a next one.
    #[error("{place}: burns_with_next = true, but it is the last stage")]
    LastStageBurnsWithNext {
        /// Which stage.
        place: Place,
    },
}

/// A field of a vehicle that a rule checks, named by its file key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `payload.mass_kg`.
    PayloadMass,
    /// `aero.drag_coefficient`.
    DragCoefficient,
    /// `aero.reference_area_m2` (a file may give `diameter_m` instead).
    ReferenceArea,
    /// A stage's `dry_mass_kg`.
    DryMass,
    /// A stage's `propellant_kg` (a file may give `wet_mass_kg` instead).
    Propellant,
    /// An engine's `mass_flow_kg_s` (a file may give `thrust_vac_n` instead).
    MassFlow,
    /// An engine's `exhaust_velocity_sl_m_s` (a file may give `isp_sl_s`).
    ExhaustVelocitySl,
    /// An engine's `exhaust_velocity_vac_m_s` (a file may give `isp_vac_s`).
    ExhaustVelocityVac,
    /// The lift-off mass (derived: the sum of every mass).
    LiftOffMass,
    /// A jettison's `mass_kg`.
    JettisonMass,
    /// A jettison's carrying `stage` (by index).
    JettisonStage,
    /// A jettison's `at.time_s`.
    AtTime,
    /// A jettison's `at.altitude_m`.
    AtAltitude,
    /// A jettison's `at.dynamic_pressure_pa`.
    AtDynamicPressure,
    /// A stage's `coast_before_s`.
    CoastBefore,
    /// A stage's `throttle` profile.
    ThrottleProfile,
    /// A throttle bucket's `level`.
    BucketLevel,
    /// A throttle bucket's `from_q_pa`.
    BucketFromQ,
    /// A throttle bucket's `to_q_pa`.
    BucketToQ,
    /// A throttle bucket's `from_s`.
    BucketFromTime,
    /// A throttle bucket's `to_s`.
    BucketToTime,
    /// An engine cut-off's `time_s`.
    CutoffTime,
    /// An engine cut-off's `acceleration_g`.
    CutoffAcceleration,
    /// A stage's `ignitions`.
    Ignitions,
}

impl Field {
    /// The file key (the struct field of the same name).
    pub fn key(self) -> &'static str {
        match self {
            Field::PayloadMass => "mass_kg",
            Field::DragCoefficient => "drag_coefficient",
            Field::ReferenceArea => "reference_area_m2",
            Field::DryMass => "dry_mass_kg",
            Field::Propellant => "propellant_kg",
            Field::MassFlow => "mass_flow_kg_s",
            Field::ExhaustVelocitySl => "exhaust_velocity_sl_m_s",
            Field::ExhaustVelocityVac => "exhaust_velocity_vac_m_s",
            Field::LiftOffMass => "lift-off mass",
            Field::JettisonMass => "mass_kg",
            Field::JettisonStage => "stage",
            Field::AtTime => "time_s",
            Field::AtAltitude => "altitude_m",
            Field::AtDynamicPressure => "dynamic_pressure_pa",
            Field::CoastBefore => "coast_before_s",
            Field::ThrottleProfile => "throttle",
            Field::BucketLevel => "level",
            Field::BucketFromQ => "from_q_pa",
            Field::BucketToQ => "to_q_pa",
            Field::BucketFromTime => "from_s",
            Field::BucketToTime => "to_s",
            Field::CutoffTime => "time_s",
            Field::CutoffAcceleration => "acceleration_g",
            Field::Ignitions => "ignitions",
        }
    }
}

impl VehicleError {
    /// Which stage, engine group or table the error is about.
    pub fn place(&self) -> Option<&Place> {
        match self {
            VehicleError::NoStages | VehicleError::TooManyStages { .. } => None,
            VehicleError::DragTable { .. } => Some(&Place::Aero),
            VehicleError::Value { place, .. }
            | VehicleError::NoEngine { place }
            | VehicleError::Count { place, .. }
            | VehicleError::SeaLevelAboveVacuum { place, .. }
            | VehicleError::LastStageBurnsWithNext { place } => Some(place),
        }
    }

    /// 0-based index of the stage the error is about, if any.
    pub fn stage(&self) -> Option<usize> {
        match self.place()? {
            Place::Stage { index, .. } => Some(*index),
            Place::Engine { stage, .. } | Place::Bucket { stage, .. } | Place::Cutoff { stage, .. } => Some(*stage),
            _ => None,
        }
    }

    /// The file key the error is about, without its table: `propellant_kg`.
    pub fn key(&self) -> Option<&'static str> {
        match self {
            VehicleError::NoStages | VehicleError::TooManyStages { .. } => Some("stage"),
            VehicleError::Value { field: Field::LiftOffMass, .. } => None,
            VehicleError::Value { field, .. } => Some(field.key()),
            VehicleError::NoEngine { .. } => Some("engines"),
            VehicleError::Count { .. } => Some("count"),
            VehicleError::SeaLevelAboveVacuum { .. } => Some("exhaust_velocity_sl_m_s"),
            VehicleError::LastStageBurnsWithNext { .. } => Some("burns_with_next"),
            VehicleError::DragTable { .. } => Some("drag_coefficient_table"),
        }
    }

    /// The file key path of the offending value, 0-based indices in brackets:
    /// `stage[2].engines[0].exhaust_velocity_vac_m_s`, `aero.reference_area_m2`,
    /// `stage` (for the stage list). `None` for a derived quantity.
    pub fn field(&self) -> Option<String> {
        if let VehicleError::DragTable { point, problem, .. } = self {
            return Some(match problem {
                DragTableProblem::TooFewPoints => "aero.drag_coefficient_table".into(),
                _ => format!("aero.drag_coefficient_table[{point}]"),
            });
        }
        let key = self.key()?;
        Some(match self.place().and_then(Place::path) {
            Some(p) => format!("{p}.{key}"),
            None => key.to_string(),
        })
    }

    /// The offending number, in the field's own unit, when there is one.
    pub fn value(&self) -> Option<f64> {
        match self {
            VehicleError::Value { value, .. } => Some(*value),
            VehicleError::Count { count, .. } => Some(*count as f64),
            VehicleError::SeaLevelAboveVacuum { sl, .. } => Some(*sl),
            VehicleError::TooManyStages { count } => Some(*count as f64),
            VehicleError::DragTable { problem: DragTableProblem::BadDragCoefficient, cd, .. } => Some(*cd),
            VehicleError::DragTable { mach, .. } if !mach.is_nan() => Some(*mach),
            _ => None,
        }
    }
}

/// How a stage is named in messages: `stage 2 "core"` (1-based; a long
/// name cut by [`echo`]).
pub fn stage_place(index: usize, name: &str) -> String {
    format!("stage {} \"{}\"", index + 1, echo(name))
}

/// Largest mass accepted anywhere, kg (the Saturn V was 2.9e6 kg).
pub const MAX_MASS_KG: f64 = 1e12;
/// Smallest dry mass and propellant of a stage accepted, kg (a milligram).
/// A smaller one is no vehicle, and its ratios overflow: a dry mass of
/// 1e-308 kg flew, but made the budget's structural parameter
/// 1 + propellant/dry infinite, an error naming no field. With
/// [`MAX_MASS_KG`] every mass ratio stays below 1e18, so every command
/// accepts the same vehicles.
pub const MIN_MASS_KG: f64 = 1e-6;
/// Largest propellant of a stage accepted, as a multiple of its dry mass
/// (real stages carry 5 to 30 times): beyond, the burnt-out mass (wet −
/// propellant) loses its digits to rounding; with a dry mass of 1e-6 kg and
/// 1e12 kg of propellant it came out 0 and the budget failed with "final
/// mass must be positive, got 0".
pub const MAX_PROPELLANT_RATIO: f64 = 1e6;
/// Smallest mass flow of one engine accepted, kg/s (a microgram a second;
/// an ion engine burns about 1e-6). With [`MIN_EXHAUST_VELOCITY_M_S`] the
/// thrust is at least 1e-9 N, so the budget's thrust-to-weight terms (the
/// square of weight/thrust) stay finite: a mass flow of 1e-300 kg/s made the
/// finite-thrust factor infinite.
pub const MIN_MASS_FLOW_KG_S: f64 = 1e-9;
/// Smallest exhaust velocity accepted, m/s (an Isp of 0.1 s).
pub const MIN_EXHAUST_VELOCITY_M_S: f64 = 1.0;
const TOO_SMALL_WHY: &str = "smaller values make the estimates' ratios overflow";
/// Largest exhaust velocity accepted, m/s (ion engines reach about 5e4).
pub const MAX_EXHAUST_VELOCITY_M_S: f64 = 1e6;
/// Largest thrust of one engine group accepted, N.
pub const MAX_THRUST_N: f64 = 1e12;
/// Largest mass flow of one engine accepted, kg/s (an F-1 burnt 2.6e3 kg/s);
/// with [`MAX_ENGINE_COUNT`] it keeps every stage's total mass flow finite.
pub const MAX_MASS_FLOW_KG_S: f64 = 1e9;
/// Largest drag coefficient accepted (dimensionless).
pub const MAX_DRAG_COEFFICIENT: f64 = 100.0;
/// Largest reference area accepted, m².
pub const MAX_AREA_M2: f64 = 1e6;
/// Largest number of engines in one group.
pub const MAX_ENGINE_COUNT: u32 = 10_000;
/// Largest number of stages: the flight's segment and event counts and the
/// budget's output grow with it (the budget's with its square), so a bound
/// keeps every accepted vehicle within the flight's own limits and in
/// reasonable time. Nine or twelve strap-ons written as stages is ordinary.
pub const MAX_STAGES: usize = 256;

struct Checker<'a> {
    place: &'a Place,
}

impl Checker<'_> {
    fn fail(&self, field: Field, value: f64, problem: Problem) -> Result<(), VehicleError> {
        Err(VehicleError::Value { place: self.place.clone(), field, value, problem })
    }

    fn positive(&self, field: Field, value: f64) -> Result<(), VehicleError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            self.fail(field, value, Problem::NotPositive)
        }
    }

    fn non_negative(&self, field: Field, value: f64) -> Result<(), VehicleError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            self.fail(field, value, Problem::Negative)
        }
    }

    /// The lower bounds of [`MIN_MASS_KG`], [`MIN_MASS_FLOW_KG_S`] and
    /// [`MIN_EXHAUST_VELOCITY_M_S`].
    fn at_least(&self, field: Field, value: f64, limit: f64) -> Result<(), VehicleError> {
        if value >= limit {
            Ok(())
        } else {
            self.fail(field, value, Problem::TooSmall { limit, why: TOO_SMALL_WHY })
        }
    }

    fn at_most(&self, field: Field, value: f64, limit: f64) -> Result<(), VehicleError> {
        if value <= limit {
            Ok(())
        } else {
            self.fail(field, value, Problem::TooLarge { limit })
        }
    }
}

impl Vehicle {
    /// Build a vehicle, checking every invariant.
    pub fn new(
        name: impl Into<String>,
        stages: Vec<Stage>,
        payload_kg: f64,
        aero: Aero,
    ) -> Result<Vehicle, VehicleError> {
        let v = Vehicle { name: name.into(), stages, payload_kg, aero, sequence: Sequence::default() };
        v.validate()?;
        Ok(v)
    }

    /// Check the invariants (also useful after editing a vehicle's fields in a
    /// sweep). This is the one home of the vehicle rules: the file loader and
    /// the estimators call it.
    pub fn validate(&self) -> Result<(), VehicleError> {
        if self.stages.is_empty() {
            return Err(VehicleError::NoStages);
        }
        if self.stages.len() > MAX_STAGES {
            return Err(VehicleError::TooManyStages { count: self.stages.len() });
        }
        let c = Checker { place: &Place::Aero };
        c.non_negative(Field::DragCoefficient, self.aero.drag_coefficient)?;
        c.at_most(Field::DragCoefficient, self.aero.drag_coefficient, MAX_DRAG_COEFFICIENT)?;
        // Zero (with a zero drag coefficient) is how a library user flies
        // without drag; a vehicle file gives a positive size (see `file`).
        c.non_negative(Field::ReferenceArea, self.aero.reference_area_m2)?;
        c.at_most(Field::ReferenceArea, self.aero.reference_area_m2, MAX_AREA_M2)?;
        if !self.aero.drag_coefficient_table.is_empty() {
            DragTable::check(self.aero.drag_coefficient_table.points())?;
        }
        let c = Checker { place: &Place::Payload };
        c.non_negative(Field::PayloadMass, self.payload_kg)?;
        c.at_most(Field::PayloadMass, self.payload_kg, MAX_MASS_KG)?;
        let n = self.stages.len();
        for (i, s) in self.stages.iter().enumerate() {
            let place = Place::Stage { index: i, name: s.name.clone() };
            let c = Checker { place: &place };
            c.positive(Field::DryMass, s.dry_mass_kg)?;
            c.at_least(Field::DryMass, s.dry_mass_kg, MIN_MASS_KG)?;
            c.at_most(Field::DryMass, s.dry_mass_kg, MAX_MASS_KG)?;
            c.positive(Field::Propellant, s.propellant_kg)?;
            c.at_least(Field::Propellant, s.propellant_kg, MIN_MASS_KG)?;
            c.at_most(Field::Propellant, s.propellant_kg, MAX_MASS_KG)?;
            if s.propellant_kg > MAX_PROPELLANT_RATIO * s.dry_mass_kg {
                let rule = format!(
                    "must be at most {} times dry_mass_kg = {} (a stage's final mass is lost in rounding beyond)",
                    fmt_num(MAX_PROPELLANT_RATIO),
                    fmt_num(s.dry_mass_kg)
                );
                return c.fail(Field::Propellant, s.propellant_kg, Problem::Rule(rule));
            }
            if s.burns_with_next && i + 1 == n {
                return Err(VehicleError::LastStageBurnsWithNext { place });
            }
            if let Some(n) = s.ignitions {
                if n < 1 {
                    return c.fail(
                        Field::Ignitions,
                        f64::from(n),
                        Problem::TooSmall { limit: 1.0, why: "a stage's engines must ignite at least once" },
                    );
                }
            }
            if s.engines.is_empty() {
                return Err(VehicleError::NoEngine { place });
            }
            for (j, e) in s.engines.iter().enumerate() {
                let place = Place::Engine { stage: i, name: s.name.clone(), engine: j };
                e.check(&place)?;
            }
        }
        self.sequence.validate(&self.stages)?;
        let m = self.lift_off_mass();
        if !m.is_finite() {
            return Err(VehicleError::Value {
                place: Place::Vehicle,
                field: Field::LiftOffMass,
                value: m,
                problem: Problem::NotFinite,
            });
        }
        Ok(())
    }

    /// Total mass on the pad, kg (with the masses it will jettison).
    pub fn lift_off_mass(&self) -> f64 {
        let m = self.payload_kg + self.stages.iter().map(Stage::wet_mass).sum::<f64>();
        if self.sequence.jettisons.is_empty() {
            m
        } else {
            m + self.sequence.jettison_mass_kg()
        }
    }

    /// The same vehicle with the event plan `sequence`, checked.
    pub fn with_sequence(mut self, sequence: Sequence) -> Result<Vehicle, VehicleError> {
        self.sequence = sequence;
        self.validate()?;
        Ok(self)
    }

    /// The burn groups in firing order: each is a half-open range of stage
    /// indices that ignite together (a run of `burns_with_next` stages and the
    /// stage after them).
    /// (The staging model's rule, walked from the pad: `staging::next_group`.)
    pub fn burn_groups(&self) -> Vec<std::ops::Range<usize>> {
        let mut fuel = crate::staging::pad_state(self);
        let mut groups = Vec::new();
        while let Some(g) = crate::staging::next_group(self, &fuel) {
            for f in &mut fuel[g.clone()] {
                f.ignited = true;
            }
            groups.push(g);
        }
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn swivel() -> Engine {
        Engine::from_isp(1, 68.51, 250.0, 320.0)
    }

    #[test]
    fn exhaust_velocity_is_linear_in_pressure() {
        let e = swivel();
        assert_relative_eq!(e.exhaust_velocity(0.0, 101_325.0), 320.0 * G0);
        assert_relative_eq!(e.exhaust_velocity(101_325.0, 101_325.0), 250.0 * G0, max_relative = 1e-15);
        assert_relative_eq!(e.exhaust_velocity(50_662.5, 101_325.0), 285.0 * G0, max_relative = 1e-15);
        // Far above sea-level pressure it is clamped at zero, never negative.
        assert_eq!(e.exhaust_velocity(1e9, 101_325.0), 0.0);
        assert_eq!(e.exhaust_velocity(1e5, 0.0), 320.0 * G0);
    }

    #[test]
    fn thrust_is_mass_flow_times_exhaust_velocity() {
        // KSP: Swivel vacuum thrust 215 kN, 167.97 kN at sea level (SPEC.md table).
        let e = swivel();
        assert_relative_eq!(e.thrust(0.0, 101_325.0), 215_000.0, max_relative = 1e-3);
        assert_relative_eq!(e.thrust(101_325.0, 101_325.0), 167_969.0, max_relative = 1e-3);
        let two = Engine { count: 2, ..e };
        assert_relative_eq!(two.thrust(0.0, 1.0), 2.0 * e.thrust(0.0, 1.0));
    }

    fn stage(name: &str, with_next: bool) -> Stage {
        Stage {
            name: name.into(),
            dry_mass_kg: 100.0,
            propellant_kg: 900.0,
            engines: vec![swivel()],
            burns_with_next: with_next,
            ignitions: None,
        }
    }

    fn aero() -> Aero {
        Aero::constant(0.5, 1.0)
    }

    #[test]
    fn burn_groups_follow_parallel_staging() {
        let v = Vehicle::new(
            "t",
            vec![stage("a", true), stage("b", true), stage("c", false), stage("d", false)],
            10.0,
            aero(),
        )
        .unwrap();
        assert_eq!(v.burn_groups(), vec![0..3, 3..4]);
        assert_relative_eq!(v.lift_off_mass(), 4010.0);
    }

    #[test]
    fn invariants_are_checked() {
        assert_eq!(Vehicle::new("t", vec![], 0.0, aero()), Err(VehicleError::NoStages));
        let mut s = stage("a", false);
        s.propellant_kg = -5.0;
        let err = Vehicle::new("t", vec![s], 0.0, aero()).unwrap_err();
        assert_eq!(err.to_string(), "stage 1 \"a\": propellant_kg = -5: must be a positive finite number");
        let mut s = stage("a", false);
        s.engines[0].mass_flow_kg_s = f64::NAN;
        assert!(Vehicle::new("t", vec![s], 0.0, aero()).is_err());
        let err = Vehicle::new("t", vec![stage("a", true)], 0.0, aero()).unwrap_err();
        assert!(matches!(err, VehicleError::LastStageBurnsWithNext { .. }));
        let mut s = stage("a", false);
        s.engines[0].exhaust_velocity_sl_m_s = 4000.0;
        assert!(matches!(
            Vehicle::new("t", vec![s], 0.0, aero()).unwrap_err(),
            VehicleError::SeaLevelAboveVacuum { .. }
        ));
    }
}
