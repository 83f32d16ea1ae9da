//! The model's one vocabulary: a descriptor for every parameter, input, state
//! and output that a face (the CLI, the C ABI, the FMU) exposes.
//!
//! Each [`Descriptor`] gives one canonical name (snake_case, with the SI unit
//! as a suffix where a reader could doubt it), the role, the value kind (with
//! the one encoding of each enumeration), the unit and its [`Dimension`], the
//! valid [`Range`] (validation and the FMU's `min`/`max` use it), a
//! description and the source of the default. Defaults are never copied: they
//! are read from the presets ([`Params::drosophila`],
//! [`HaltereConfig::drosophila_default`], [`SimulationConfig::drosophila`])
//! through the same getters a face uses.
//!
//! [`FieldId`] is the descriptor's position in [`FIELDS`] (`#[repr(u16)]`, so
//! the C ABI can hand it out as a field id); [`crate::params::ParamField`] is
//! the same type, so every error names the key a user can type.
//!
//! The bounds of the integration ([`MIN_INTERNAL_STEP_S`],
//! [`MAX_INTERNAL_STEP_S`], [`MIN_STEPS_PER_WINGBEAT`], [`MAX_STEPS_PER_CALL`])
//! are here so that every face refuses the same things for the same reasons.

use crate::body::{ExternalLoads, Gust};
use crate::haltere::{ControlChannel, HaltereConfig, MAX_DELAY_STEPS};
use crate::kinematics::Controls;
use crate::model::Fidelity;
use crate::params::{
    Hinge, InducedInflow, ModelOptions, Params, PhaseRule, Preset, SpanModel, SpanRule,
    MAX_PHASE_POINTS_PER_HALF, MAX_SPAN_STATIONS,
};
use crate::real::Real;
use crate::simulation::Disturbances;
use crate::trim::{HeaveControl, TrimKind};
use core::f64::consts::{FRAC_PI_2, PI};
use core::fmt;

/// The smallest internal step (s): a 218 Hz wingbeat in about 4,600 steps.
/// Finer steps resolve nothing more of the model (RK4's error at 1/40 of a
/// wingbeat is already below 1e-6 of the motion) and only add round-off and
/// unbounded work per call.
pub const MIN_INTERNAL_STEP_S: f64 = 1e-6;

/// The largest internal step (s): RK4's stability limit on the real axis is
/// `2.785 / |lambda|`, about 2.8/146 s = 19 ms for the fastest mode of the
/// default fly with the haltere on (`lambda = -146.4 1/s`); 5 ms keeps a
/// margin of almost 4 for faster (smaller, stiffer-gained) flies.
pub const MAX_INTERNAL_STEP_S: f64 = 5e-3;

/// The fewest internal steps per wingbeat of the time-resolved model: its
/// forces change sign twice a wingbeat, so it must resolve the wingbeat.
pub const MIN_STEPS_PER_WINGBEAT: u32 = 10;

/// The most internal steps one advance (`fmi2DoStep`, `sim_advance`) may
/// take: bounds one call to a few seconds of host time (an averaged step
/// costs about 17 µs, so 200,000 steps about 3.5 s).
pub const MAX_STEPS_PER_CALL: u32 = 200_000;

/// The largest wingbeat frequency any face accepts (Hz): above the fastest
/// insect wingbeats (about 1 kHz in midges); the trim may go up to 10 times
/// the nominal frequency, still finite.
pub const MAX_FREQUENCY_HZ: f64 = 5000.0;

/// The largest gust, velocity perturbation and initial velocity (m/s).
/// The default fly's mean wing speed `U = 4 Phi f r2 R` is 1.35 m/s and its
/// tip speed about 3.8 m/s: 10 m/s is several times either, beyond which the
/// hover model says nothing; any finite velocity gives finite forces
/// (quadratic in the speed), so the bound only keeps the model in its domain.
pub const MAX_SPEED_M_S: f64 = 10.0;

/// The largest initial pitch rate (rad/s): `q R` at 1000 rad/s is 2.4 m/s for
/// the default fly, comparable with the wing speed (the intra-wingbeat
/// pitch-rate swing of the flapping model is 33 rad/s peak to peak).
pub const MAX_PITCH_RATE_RAD_S: f64 = 1000.0;

/// The largest external force (N): 0.1 N is 10,000 times the default fly's
/// weight (9.8e-6 N) and 10 times that of a 1 g flapper; finite forces keep
/// one step finite (a divergence is reported by the step, not as NaN).
pub const MAX_EXTERNAL_FORCE_N: f64 = 0.1;

/// The largest external moment (N m): 1e-3 N m is 40,000 times the default
/// fly's weight times its wing length (2.4e-8 N m).
pub const MAX_EXTERNAL_MOMENT_N_M: f64 = 1e-3;

/// Physical dimension of a value: which unit it is written in and which unit
/// suffixes a face may accept for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// A pure number (unit `1`).
    Dimensionless,
    /// A count or an index (integer, no unit).
    Count,
    /// An enumeration or a switch (no unit).
    Choice,
    /// Mass (kg).
    Mass,
    /// Length (m).
    Length,
    /// Area (m^2).
    Area,
    /// Moment of inertia (kg m^2).
    Inertia,
    /// Density (kg/m^3).
    Density,
    /// Acceleration (m/s^2).
    Acceleration,
    /// Time (s).
    Time,
    /// Frequency (Hz).
    Frequency,
    /// Angle (rad).
    Angle,
    /// Angular rate (rad/s).
    AngularRate,
    /// Velocity (m/s).
    Velocity,
    /// Force (N).
    Force,
    /// Moment (N m).
    Moment,
}

/// A unit a value may be written in: its symbol and the factor to the SI unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitSymbol {
    /// The symbol as typed after a number, e.g. `deg`.
    pub symbol: &'static str,
    /// Multiply by this to get the SI unit of the dimension.
    pub to_si: f64,
}

const fn unit(symbol: &'static str, to_si: f64) -> UnitSymbol {
    UnitSymbol { symbol, to_si }
}

const DEG_TO_RAD: f64 = PI / 180.0;
const MASS_UNITS: [UnitSymbol; 2] = [unit("kg", 1.0), unit("mg", 1e-6)];
const LENGTH_UNITS: [UnitSymbol; 2] = [unit("m", 1.0), unit("mm", 1e-3)];
const AREA_UNITS: [UnitSymbol; 2] = [unit("m2", 1.0), unit("mm2", 1e-6)];
const INERTIA_UNITS: [UnitSymbol; 1] = [unit("kg.m2", 1.0)];
const DENSITY_UNITS: [UnitSymbol; 1] = [unit("kg/m3", 1.0)];
const ACCELERATION_UNITS: [UnitSymbol; 1] = [unit("m/s2", 1.0)];
const TIME_UNITS: [UnitSymbol; 2] = [unit("s", 1.0), unit("ms", 1e-3)];
const FREQUENCY_UNITS: [UnitSymbol; 1] = [unit("Hz", 1.0)];
const ANGLE_UNITS: [UnitSymbol; 2] = [unit("rad", 1.0), unit("deg", DEG_TO_RAD)];
const ANGULARRATE_UNITS: [UnitSymbol; 2] = [unit("rad/s", 1.0), unit("deg/s", DEG_TO_RAD)];
const VELOCITY_UNITS: [UnitSymbol; 2] = [unit("m/s", 1.0), unit("mm/s", 1e-3)];
const FORCE_UNITS: [UnitSymbol; 1] = [unit("N", 1.0)];
const MOMENT_UNITS: [UnitSymbol; 1] = [unit("N.m", 1.0)];

impl Dimension {
    /// The SI unit as FMI writes it (`kg.m2`, `rad/s`, `1`), or `None` for
    /// counts and choices.
    pub const fn unit(self) -> Option<&'static str> {
        use Dimension::*;
        Some(match self {
            Dimensionless => "1",
            Count | Choice => return None,
            Mass => "kg",
            Length => "m",
            Area => "m2",
            Inertia => "kg.m2",
            Density => "kg/m3",
            Acceleration => "m/s2",
            Time => "s",
            Frequency => "Hz",
            Angle => "rad",
            AngularRate => "rad/s",
            Velocity => "m/s",
            Force => "N",
            Moment => "N.m",
        })
    }

    /// The unit a reader prefers to see, with the factor from the SI unit to
    /// it (degrees for angles and angular rates), if different from the SI unit.
    pub const fn display_unit(self) -> Option<UnitSymbol> {
        match self {
            Dimension::Angle => Some(unit("deg", 1.0 / DEG_TO_RAD)),
            Dimension::AngularRate => Some(unit("deg/s", 1.0 / DEG_TO_RAD)),
            _ => None,
        }
    }

    /// The unit suffixes a number of this dimension may carry (the SI unit
    /// first).
    pub const fn accepted_units(self) -> &'static [UnitSymbol] {
        use Dimension::*;
        match self {
            Dimensionless | Count | Choice => &[],
            Mass => &MASS_UNITS,
            Length => &LENGTH_UNITS,
            Area => &AREA_UNITS,
            Inertia => &INERTIA_UNITS,
            Density => &DENSITY_UNITS,
            Acceleration => &ACCELERATION_UNITS,
            Time => &TIME_UNITS,
            Frequency => &FREQUENCY_UNITS,
            Angle => &ANGLE_UNITS,
            AngularRate => &ANGULARRATE_UNITS,
            Velocity => &VELOCITY_UNITS,
            Force => &FORCE_UNITS,
            Moment => &MOMENT_UNITS,
        }
    }

    /// The exponents of kg, m, s and rad of the SI unit (FMI `BaseUnit`).
    pub const fn base_unit_exponents(self) -> [i8; 4] {
        use Dimension::*;
        match self {
            Dimensionless | Count | Choice => [0, 0, 0, 0],
            Mass => [1, 0, 0, 0],
            Length => [0, 1, 0, 0],
            Area => [0, 2, 0, 0],
            Inertia => [1, 2, 0, 0],
            Density => [1, -3, 0, 0],
            Acceleration => [0, 1, -2, 0],
            Time => [0, 0, 1, 0],
            Frequency => [0, 0, -1, 0],
            Angle => [0, 0, 0, 1],
            AngularRate => [0, 0, -1, 1],
            Velocity => [0, 1, -1, 0],
            Force => [1, 1, -2, 0],
            Moment => [1, 2, -2, 0],
        }
    }

    /// Every dimension, in declaration order.
    pub const ALL: [Dimension; 16] = [
        Dimension::Dimensionless,
        Dimension::Count,
        Dimension::Choice,
        Dimension::Mass,
        Dimension::Length,
        Dimension::Area,
        Dimension::Inertia,
        Dimension::Density,
        Dimension::Acceleration,
        Dimension::Time,
        Dimension::Frequency,
        Dimension::Angle,
        Dimension::AngularRate,
        Dimension::Velocity,
        Dimension::Force,
        Dimension::Moment,
    ];

    /// A lower-case name of the dimension, for messages.
    pub const fn name(self) -> &'static str {
        use Dimension::*;
        match self {
            Dimensionless => "a pure number",
            Count => "a count",
            Choice => "a choice",
            Mass => "a mass",
            Length => "a length",
            Area => "an area",
            Inertia => "a moment of inertia",
            Density => "a density",
            Acceleration => "an acceleration",
            Time => "a time",
            Frequency => "a frequency",
            Angle => "an angle",
            AngularRate => "an angular rate",
            Velocity => "a velocity",
            Force => "a force",
            Moment => "a moment",
        }
    }
}

/// Why a number with a unit was not understood.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitError {
    /// The text is not a number (with an optional unit).
    NotANumber,
    /// The number is NaN or infinite.
    NotFinite,
    /// The unit is a known one, but not of this dimension (e.g. `Hz` for a mass).
    WrongDimension {
        /// The unit found.
        unit: &'static str,
        /// The dimension expected.
        expected: Dimension,
    },
    /// The value needs an explicit unit (its name names none).
    UnitRequired {
        /// The dimension expected.
        expected: Dimension,
    },
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::NotANumber => write!(f, "not a number with a known unit"),
            UnitError::NotFinite => write!(f, "not finite"),
            UnitError::WrongDimension { unit, expected } => {
                write!(f, "'{unit}' is not a unit of {}", expected.name())?;
                write_accepted(f, *expected)
            }
            UnitError::UnitRequired { expected } => {
                write!(f, "{} needs a unit", expected.name())?;
                write_accepted(f, *expected)
            }
        }
    }
}

fn write_accepted(f: &mut fmt::Formatter<'_>, dimension: Dimension) -> fmt::Result {
    let units = dimension.accepted_units();
    if units.is_empty() {
        return write!(f, " (write the number without a unit)");
    }
    write!(f, " (use ")?;
    for (i, u) in units.iter().enumerate() {
        if i > 0 {
            write!(f, " or ")?;
        }
        write!(f, "{}", u.symbol)?;
    }
    write!(f, ")")
}

/// Parses `text` as a finite number with an optional unit of `dimension`
/// (`"45deg"`, `"1.1 mg"`, `"0.3"`), giving the value in the SI unit. A unit
/// of another dimension is refused. With `unit_required` a bare number is
/// refused for dimensions that have units (used where the name a value is
/// given under carries no unit, e.g. `theta=5`).
pub fn parse_quantity(
    text: &str,
    dimension: Dimension,
    unit_required: bool,
) -> Result<f64, UnitError> {
    let t = text.trim();
    // The longest known symbol that ends the text (`mm/s` before `m/s`, `s`).
    let mut found: Option<(UnitSymbol, Dimension)> = None;
    for d in Dimension::ALL {
        for u in d.accepted_units() {
            if t.ends_with(u.symbol) && found.is_none_or(|(f, _)| u.symbol.len() > f.symbol.len()) {
                found = Some((*u, d));
            }
        }
    }
    let (number, factor) = match found {
        Some((u, d)) => {
            let number = t.get(..t.len() - u.symbol.len()).unwrap_or("");
            if number.trim().parse::<f64>().is_err() {
                return Err(UnitError::NotANumber);
            }
            if d != dimension {
                return Err(UnitError::WrongDimension {
                    unit: u.symbol,
                    expected: dimension,
                });
            }
            (number, u.to_si)
        }
        None => {
            if unit_required && !dimension.accepted_units().is_empty() {
                if t.parse::<f64>().is_ok() {
                    return Err(UnitError::UnitRequired {
                        expected: dimension,
                    });
                }
                return Err(UnitError::NotANumber);
            }
            (t, 1.0)
        }
    };
    let value: f64 = number.trim().parse().map_err(|_| UnitError::NotANumber)?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite);
    }
    let si = value * factor;
    if si.is_finite() {
        Ok(si)
    } else {
        Err(UnitError::NotFinite)
    }
}

/// A closed or half-open interval of admissible values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Whether `min` itself is excluded (e.g. a mass must be positive).
    pub min_exclusive: bool,
    /// Whether `max` itself is excluded.
    pub max_exclusive: bool,
}

impl Range {
    const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_exclusive: false,
            max_exclusive: false,
        }
    }
    const fn positive(max: f64) -> Range {
        Range {
            min: 0.0,
            max,
            min_exclusive: true,
            max_exclusive: false,
        }
    }
    const fn open(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_exclusive: true,
            max_exclusive: true,
        }
    }
    const fn symmetric(max: f64) -> Range {
        Range::closed(-max, max)
    }
    /// Everything finite (outputs).
    const UNBOUNDED: Range = Range::closed(f64::MIN, f64::MAX);

    /// Whether `value` lies in the range (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.min_exclusive {
            value > self.min
        } else {
            value >= self.min
        };
        let below = if self.max_exclusive {
            value < self.max
        } else {
            value <= self.max
        };
        above && below
    }

    /// Whether the range is the whole finite line (no restriction).
    pub fn is_unbounded(&self) -> bool {
        self.min == f64::MIN && self.max == f64::MAX
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_unbounded() {
            return write!(f, "(-inf, inf)");
        }
        write!(
            f,
            "{}{}, {}{}",
            if self.min_exclusive { "(" } else { "[" },
            self.min,
            self.max,
            if self.max_exclusive { ")" } else { "]" }
        )
    }
}

/// One value of an enumeration: its integer code (the same in every face)
/// and its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumValue {
    /// The code (FMU Integer value, C enum value).
    pub code: i32,
    /// The name (CLI value, JSON string), snake_case.
    pub name: &'static str,
    /// What it means.
    pub description: &'static str,
}

const fn ev(code: i32, name: &'static str, description: &'static str) -> EnumValue {
    EnumValue {
        code,
        name,
        description,
    }
}

/// [`Fidelity`]: the force model.
pub const FIDELITY_VALUES: [EnumValue; 2] = [
    ev(
        0,
        "averaged",
        "wingbeat-averaged forces (the paper's analysis model)",
    ),
    ev(
        1,
        "time_resolved",
        "instantaneous forces at the current wing phase (flapping)",
    ),
];
/// [`SpanRule`]: the Gauss rule over the span.
pub const SPAN_RULE_VALUES: [EnumValue; 2] = [
    ev(
        0,
        "gauss_jacobi",
        "Gauss-Jacobi nodes matched to the beta chord",
    ),
    ev(
        1,
        "gauss_legendre",
        "Gauss-Legendre nodes, chord evaluated at them",
    ),
];
/// The kind of [`PhaseRule`]: how the stroke average is computed.
pub const PHASE_RULE_VALUES: [EnumValue; 2] = [
    ev(0, "half_stroke_gauss", "Gauss-Legendre on each half-stroke"),
    ev(1, "uniform", "equally spaced phases over the wingbeat"),
];
/// [`InducedInflow`]: the wake's downwash through the stroke-plane disk.
pub const INDUCED_INFLOW_VALUES: [EnumValue; 3] = [
    ev(0, "none", "no induced velocity: the wings work in still air (the paper's model)"),
    ev(
        1,
        "uniform",
        "uniform momentum-theory downwash over the stroke-plane disk, in balance with the mean thrust",
    ),
    ev(
        2,
        "skewed",
        "uniform downwash plus the fore-aft gradient of the skewed wake (Pitt & Peters)",
    ),
];
/// [`Preset`]: the parameter sets of the core (CLI `--preset`, C
/// `dipteran_preset`, the FMU's `.ssv` files).
pub const PRESET_VALUES: [EnumValue; 3] = [
    ev(
        0,
        "drosophila",
        "Drosophila melanogaster, the fruit fly (the default)",
    ),
    ev(
        1,
        "bumblebee",
        "Bombus terrestris BB01 (Dudley & Ellington 1990; Sun & Xiong 2005)",
    ),
    ev(
        2,
        "robobee",
        "a RoboBee-class flapping-wing microrobot (Ma et al. 2013)",
    ),
];
/// [`HeaveControl`]: which control balances the weight in trim.
pub const HEAVE_CONTROL_VALUES: [EnumValue; 2] = [
    ev(
        0,
        "stroke_amplitude",
        "trim solves for the stroke amplitude Phi",
    ),
    ev(1, "frequency", "trim solves for the wingbeat frequency f"),
];
/// [`TrimKind`]: which trim a flapping simulation flies about.
pub const TRIM_KIND_VALUES: [EnumValue; 2] = [
    ev(0, "averaged", "the averaged model's hover trim"),
    ev(
        1,
        "periodic",
        "the periodic trim of the time-resolved model (fidelity = time_resolved only)",
    ),
];
/// [`ControlChannel`]: the control a feedback acts on (codes are
/// [`ControlChannel::index`], the position in `(f, Phi, beta, phi_off)`).
pub const CONTROL_CHANNEL_VALUES: [EnumValue; 4] = [
    ev(0, "frequency", "wingbeat frequency f"),
    ev(1, "stroke_amplitude", "stroke amplitude Phi"),
    ev(2, "stroke_plane_angle", "stroke-plane angle beta"),
    ev(3, "stroke_offset", "mean stroke angle phi_off"),
];

/// The encoding of an enumeration type of the core, defined once.
pub trait Encoded: Sized + Copy {
    /// Every value with its code and name.
    const VALUES: &'static [EnumValue];
    /// This value's code.
    fn code(self) -> i32;
    /// The value of `code`, if any.
    fn from_code(code: i32) -> Option<Self>;
    /// This value's name.
    fn value_name(self) -> &'static str {
        let code = self.code();
        Self::VALUES
            .iter()
            .find(|v| v.code == code)
            .map_or("?", |v| v.name)
    }
    /// The value named `name`, if any.
    fn from_name(name: &str) -> Option<Self> {
        Self::VALUES
            .iter()
            .find(|v| v.name == name)
            .and_then(|v| Self::from_code(v.code))
    }
}

/// Implements [`Encoded`] for an enumeration from one list of
/// `Variant = code` pairs, so that the two directions cannot disagree.
macro_rules! encoded {
    ($ty:ident, $values:ident, [$($variant:ident = $code:literal),+ $(,)?]) => {
        impl Encoded for $ty {
            const VALUES: &'static [EnumValue] = &$values;
            fn code(self) -> i32 {
                match self {
                    $($ty::$variant => $code,)+
                }
            }
            fn from_code(code: i32) -> Option<Self> {
                match code {
                    $($code => Some($ty::$variant),)+
                    _ => None,
                }
            }
        }
    };
}

encoded!(Fidelity, FIDELITY_VALUES, [Averaged = 0, TimeResolved = 1]);
encoded!(
    SpanRule,
    SPAN_RULE_VALUES,
    [GaussJacobi = 0, GaussLegendre = 1]
);
encoded!(
    InducedInflow,
    INDUCED_INFLOW_VALUES,
    [None = 0, Uniform = 1, Skewed = 2]
);
encoded!(
    Preset,
    PRESET_VALUES,
    [Drosophila = 0, Bumblebee = 1, Robobee = 2]
);
encoded!(
    HeaveControl,
    HEAVE_CONTROL_VALUES,
    [StrokeAmplitude = 0, Frequency = 1]
);
encoded!(TrimKind, TRIM_KIND_VALUES, [Averaged = 0, Periodic = 1]);
encoded!(
    ControlChannel,
    CONTROL_CHANNEL_VALUES,
    [
        Frequency = 0,
        StrokeAmplitude = 1,
        StrokePlaneAngle = 2,
        StrokeOffset = 3
    ]
);

/// The code of a phase rule's kind (see [`PHASE_RULE_VALUES`]).
pub fn phase_rule_code(rule: PhaseRule) -> i32 {
    match rule {
        PhaseRule::HalfStrokeGauss { .. } => 0,
        PhaseRule::Uniform { .. } => 1,
    }
}

/// The value kind of a descriptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number (`f32`/`f64` in the core, FMI `Real`).
    Real,
    /// An integer (FMI `Integer`).
    Integer,
    /// A switch (FMI `Boolean`).
    Boolean,
    /// One of named values, carried as its integer code (FMI `Integer`).
    Enumeration(&'static [EnumValue]),
}

/// What a value is to a running model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Set before a run; fixed during it.
    Parameter,
    /// A nominal control that trim always solves for: reported, not settable.
    SolvedByTrim,
    /// A control increment about trim, changeable between steps.
    ControlInput,
    /// A gust or an external load, changeable between steps.
    DisturbanceInput,
    /// A state of the rigid body (read-only).
    State,
    /// Computed at initialization from the parameters (the trim, the step in use).
    Calculated,
    /// Computed from the state and inputs at any time (read-only).
    Output,
}

/// Which part of the configuration a descriptor belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// Body and wing shape ([`crate::params::Morphology`]).
    Morphology,
    /// Air and gravity.
    Environment,
    /// Wing-pitch waveform.
    WingPitch,
    /// Nominal controls (the starting point of trim).
    NominalControls,
    /// Span and phase quadrature.
    ModelOptions,
    /// How the model is trimmed.
    Trim,
    /// Fidelity and internal step of a simulation.
    Integration,
    /// The haltere loop.
    Haltere,
    /// Initial perturbation from hover.
    InitialState,
    /// Control increments about trim.
    ControlIncrements,
    /// Gusts and external loads.
    Disturbances,
    /// Rigid-body states.
    State,
    /// Outputs of a running simulation.
    Outputs,
    /// The trim and step computed at initialization.
    Calculated,
}

impl Group {
    /// Whether the group's values live in [`Params`].
    pub fn in_params(self) -> bool {
        matches!(
            self,
            Group::Morphology
                | Group::Environment
                | Group::WingPitch
                | Group::NominalControls
                | Group::ModelOptions
        )
    }
}

/// Whether trim computes a nominal control, so that setting it has no effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolvedByTrim {
    /// Never: the value is used as given.
    Never,
    /// Always (the stroke-plane angle and the mean stroke angle).
    Always,
    /// When this is the heave control (the stroke amplitude or the frequency).
    WithHeaveControl(HeaveControl),
}

/// A value outside the range that is accepted with a special meaning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sentinel {
    /// The value (e.g. 0).
    pub value: f64,
    /// What it means.
    pub meaning: &'static str,
}

/// A value of some descriptor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A real, in the SI unit of the descriptor.
    Real(f64),
    /// An integer, or an enumeration's code.
    Integer(i32),
    /// A switch.
    Boolean(bool),
}

impl Value {
    /// The value as a real number (integers and switches as 0/1).
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(b) => f64::from(u8::from(b)),
        }
    }
}

/// One entry of the vocabulary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Descriptor {
    /// Which entry (its position in [`FIELDS`]).
    pub id: FieldId,
    /// The canonical name: CLI key, FMU variable, C field, JSON key.
    pub name: &'static str,
    /// The symbol of the paper and docs/model.md, e.g. `I_yy`.
    pub symbol: &'static str,
    /// What the value is to a running model.
    pub role: Role,
    /// Where it lives.
    pub group: Group,
    /// Value kind.
    pub kind: Kind,
    /// Physical dimension (its unit and the accepted unit suffixes).
    pub dimension: Dimension,
    /// Admissible values (in the SI unit).
    pub range: Range,
    /// A value outside the range accepted with a special meaning, if any.
    pub sentinel: Option<Sentinel>,
    /// Whether trim computes it.
    pub solved_by_trim: SolvedByTrim,
    /// What it is.
    pub description: &'static str,
    /// Where the default comes from (literature, or how it is derived).
    pub source: &'static str,
}

impl Descriptor {
    /// The SI unit as FMI writes it, if any.
    pub fn unit(&self) -> Option<&'static str> {
        self.dimension.unit()
    }

    /// The preferred display unit (degrees for angles), if different.
    pub fn display_unit(&self) -> Option<UnitSymbol> {
        self.dimension.display_unit()
    }

    /// The default value, read from the presets ([`SimulationConfig::drosophila`]
    /// and [`Disturbances::default`]); `None` for states and outputs.
    pub fn default_value(&self) -> Option<Value> {
        if self.group.in_params() {
            return Params::<f64>::drosophila().get(self.id);
        }
        match self.role {
            Role::Parameter => SimulationConfig::<f64>::drosophila().get(self.id),
            Role::ControlInput | Role::DisturbanceInput => {
                Disturbances::<f64>::default().get(self.id)
            }
            _ => None,
        }
    }

    /// Whether a face may set it (before a run or between steps), given the
    /// heave control of the trim.
    pub fn settable(&self, heave: HeaveControl) -> bool {
        let by_role = matches!(
            self.role,
            Role::Parameter | Role::ControlInput | Role::DisturbanceInput
        );
        by_role
            && match self.solved_by_trim {
                SolvedByTrim::Never => true,
                SolvedByTrim::Always => false,
                SolvedByTrim::WithHeaveControl(h) => h != heave,
            }
    }

    /// The enumeration's values (empty for other kinds).
    pub fn enum_values(&self) -> &'static [EnumValue] {
        match self.kind {
            Kind::Enumeration(values) => values,
            _ => &[],
        }
    }

    /// Checks `value` against the kind, the range (or sentinel) and the
    /// enumeration's codes.
    pub fn check(&self, value: Value) -> Result<(), FieldError> {
        let id = self.id;
        let x = match (self.kind, value) {
            (Kind::Real, Value::Real(x)) => {
                if !x.is_finite() {
                    return Err(FieldError::NotFinite(id));
                }
                x
            }
            (Kind::Integer, Value::Integer(i)) => f64::from(i),
            (Kind::Boolean, Value::Boolean(_)) => return Ok(()),
            (Kind::Enumeration(values), Value::Integer(i)) => {
                return if values.iter().any(|v| v.code == i) {
                    Ok(())
                } else {
                    Err(FieldError::NotAnEnumValue(id, i))
                };
            }
            _ => return Err(FieldError::WrongKind(id)),
        };
        if self.range.contains(x) || self.sentinel.is_some_and(|s| s.value == x) {
            Ok(())
        } else {
            Err(FieldError::OutOfRange(id))
        }
    }
}

/// Why a value was refused; names the field by its canonical name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldError {
    /// The value is of another kind (a real given for an integer...).
    WrongKind(FieldId),
    /// NaN or infinite.
    NotFinite(FieldId),
    /// Outside the descriptor's range.
    OutOfRange(FieldId),
    /// An integer that is no code of the enumeration.
    NotAnEnumValue(FieldId, i32),
    /// Computed by trim: setting it would have no effect.
    SolvedByTrim(FieldId),
    /// A state, output or calculated value.
    ReadOnly(FieldId),
    /// The field is not part of the structure it was asked of.
    NotHere(FieldId),
    /// The value would have no effect in the configuration as it is; the
    /// text says what to set first.
    NoEffect(FieldId, &'static str),
}

impl FieldError {
    /// The field at fault.
    pub fn field(self) -> FieldId {
        match self {
            FieldError::WrongKind(f)
            | FieldError::NotFinite(f)
            | FieldError::OutOfRange(f)
            | FieldError::NotAnEnumValue(f, _)
            | FieldError::SolvedByTrim(f)
            | FieldError::ReadOnly(f)
            | FieldError::NotHere(f)
            | FieldError::NoEffect(f, _) => f,
        }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.field().descriptor();
        match self {
            FieldError::WrongKind(_) => write!(f, "{} takes {}", d.name, kind_name(d.kind)),
            FieldError::NotFinite(_) => write!(f, "{} is NaN or infinite", d.name),
            FieldError::OutOfRange(_) => {
                write!(f, "{} is out of range {}", d.name, d.range)?;
                if let Some(u) = d.unit() {
                    write!(f, " {u}")?;
                }
                if let Some(s) = d.sentinel {
                    write!(f, " (or {} = {})", s.value, s.meaning)?;
                }
                Ok(())
            }
            FieldError::NotAnEnumValue(_, code) => {
                write!(f, "{} has no value {code} (", d.name)?;
                for (i, v) in d.enum_values().iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{} = {}", v.code, v.name)?;
                }
                write!(f, ")")
            }
            FieldError::SolvedByTrim(_) => {
                write!(f, "{} is computed by trim", d.name)?;
                match d.solved_by_trim {
                    SolvedByTrim::WithHeaveControl(HeaveControl::StrokeAmplitude) => write!(
                        f,
                        " (heave_control = stroke_amplitude); to fix it, set heave_control = \
                         frequency, and trim solves for frequency_hz instead"
                    ),
                    SolvedByTrim::WithHeaveControl(HeaveControl::Frequency) => write!(
                        f,
                        " (heave_control = frequency); to fix it, set heave_control = \
                         stroke_amplitude, and trim solves for stroke_amplitude_rad instead"
                    ),
                    _ => write!(
                        f,
                        "; to change the applied value, set its increment {} (an input about trim)",
                        increment_of(d.id).map_or("?", |i| i.name())
                    ),
                }
            }
            FieldError::ReadOnly(_) => write!(f, "{} is computed by the model (read-only)", d.name),
            FieldError::NotHere(_) => write!(f, "{} cannot be set here", d.name),
            FieldError::NoEffect(_, why) => write!(f, "{} would have no effect: {why}", d.name),
        }
    }
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "a real number",
        Kind::Integer => "an integer",
        Kind::Boolean => "true or false",
        Kind::Enumeration(_) => "one of its named values",
    }
}

/// The control increment (an input) that moves the applied value of a
/// nominal control, if `id` is one.
pub fn increment_of(id: FieldId) -> Option<FieldId> {
    use FieldId as F;
    match id {
        F::Frequency => Some(F::FrequencyIncrement),
        F::StrokeAmplitude => Some(F::StrokeAmplitudeIncrement),
        F::StrokePlaneAngle => Some(F::StrokePlaneAngleIncrement),
        F::StrokeOffset => Some(F::StrokeOffsetIncrement),
        _ => None,
    }
}

/// The id of every descriptor; the discriminant is the position in
/// [`FIELDS`] and the C ABI's field id. Its `Display` is the canonical name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u16)]
#[allow(missing_docs)] // each variant is documented by its row of FIELDS
pub enum FieldId {
    Mass,
    PitchInertia,
    WingLength,
    WingArea,
    R1,
    R2,
    HingeDistance,
    BodyAngle,
    HingeX,
    HingeZ,
    AirDensity,
    Gravity,
    MidStrokeAngleOfAttack,
    RotationShape,
    RotationPhase,
    Frequency,
    StrokeAmplitude,
    StrokePlaneAngle,
    StrokeOffset,
    SpanStations,
    SpanRule,
    PhaseRule,
    PhasePoints,
    HeaveControl,
    Fidelity,
    InternalStep,
    HaltereEnabled,
    HaltereChannel,
    HaltereRateGain,
    HaltereAttitudeGain,
    HaltereDelaySteps,
    InitialU,
    InitialW,
    InitialQ,
    InitialTheta,
    FrequencyIncrement,
    StrokeAmplitudeIncrement,
    StrokePlaneAngleIncrement,
    StrokeOffsetIncrement,
    GustHorizontal,
    GustVertical,
    ExternalForceX,
    ExternalForceZ,
    ExternalMoment,
    U,
    W,
    Q,
    Theta,
    X,
    Z,
    Phase,
    BodyAttitude,
    AeroForceX,
    AeroForceZ,
    AeroMoment,
    StrokeAngle,
    AngleOfAttack,
    AppliedFrequency,
    AppliedStrokeAmplitude,
    AppliedStrokePlaneAngle,
    AppliedStrokeOffset,
    TrimFrequency,
    TrimStrokeAmplitude,
    TrimStrokePlaneAngle,
    TrimStrokeOffset,
    TrimResidual,
    InternalStepUsed,
    InducedInflow,
    TrimKind,
}

/// Number of descriptors.
pub const FIELD_COUNT: usize = FIELDS.len();

impl FieldId {
    /// The descriptor.
    pub fn descriptor(self) -> &'static Descriptor {
        // Always in range: FIELDS has one row per id, in id order (tested).
        FIELDS.get(self as usize).unwrap_or(&UNKNOWN)
    }
    /// The canonical name, e.g. `"mass_kg"`.
    pub fn name(self) -> &'static str {
        self.descriptor().name
    }
    /// The id of the canonical name `name`.
    pub fn from_name(name: &str) -> Option<FieldId> {
        FIELDS.iter().find(|d| d.name == name).map(|d| d.id)
    }
    /// The id with discriminant `code` (the C ABI's field id).
    pub fn from_code(code: u32) -> Option<FieldId> {
        FIELDS.get(usize::try_from(code).ok()?).map(|d| d.id)
    }
}

impl fmt::Display for FieldId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

static UNKNOWN: Descriptor = row(
    FieldId::Mass,
    "?",
    "?",
    Role::Output,
    Group::Outputs,
    Kind::Real,
    Dimension::Dimensionless,
    Range::UNBOUNDED,
    "not in the table",
    "",
);

#[allow(clippy::too_many_arguments)]
const fn row(
    id: FieldId,
    name: &'static str,
    symbol: &'static str,
    role: Role,
    group: Group,
    kind: Kind,
    dimension: Dimension,
    range: Range,
    description: &'static str,
    source: &'static str,
) -> Descriptor {
    Descriptor {
        id,
        name,
        symbol,
        role,
        group,
        kind,
        dimension,
        range,
        sentinel: None,
        solved_by_trim: SolvedByTrim::Never,
        description,
        source,
    }
}

const fn trimmed(mut d: Descriptor, by: SolvedByTrim) -> Descriptor {
    d.solved_by_trim = by;
    d
}

const fn with_sentinel(mut d: Descriptor, value: f64, meaning: &'static str) -> Descriptor {
    d.sentinel = Some(Sentinel { value, meaning });
    d
}

use Dimension as D;
use FieldId as F;
use Group as G;
use Role as R;

const P: Role = R::Parameter;
const REAL: Kind = Kind::Real;
const INT: Kind = Kind::Integer;

/// Parameter of the morphology, environment, wing pitch.
#[allow(clippy::too_many_arguments)]
const fn par(
    id: FieldId,
    name: &'static str,
    symbol: &'static str,
    group: Group,
    dimension: Dimension,
    range: Range,
    description: &'static str,
    source: &'static str,
) -> Descriptor {
    row(
        id,
        name,
        symbol,
        P,
        group,
        REAL,
        dimension,
        range,
        description,
        source,
    )
}

/// A read-only real (state, output, calculated).
#[allow(clippy::too_many_arguments)]
const fn out(
    id: FieldId,
    name: &'static str,
    symbol: &'static str,
    role: Role,
    group: Group,
    dimension: Dimension,
    description: &'static str,
    source: &'static str,
) -> Descriptor {
    row(
        id,
        name,
        symbol,
        role,
        group,
        REAL,
        dimension,
        Range::UNBOUNDED,
        description,
        source,
    )
}

/// The vocabulary, in [`FieldId`] order.
pub static FIELDS: [Descriptor; 69] = TABLE;

/// The range and dimension of every field, apart from the names and texts:
/// what validation needs, so that firmware that validates parameters does
/// not link the descriptions. Stored small (flash): each distinct range once
/// in [`RANGES`], and per field, in [`FieldId`] order, the index of its
/// range and its dimension.
struct Limits {
    range_index: [u8; 69],
    dimension: [Dimension; 69],
}

impl Range {
    /// Bit-for-bit equality (const; the table's bounds are never NaN).
    const fn same_as(&self, other: &Range) -> bool {
        self.min.to_bits() == other.min.to_bits()
            && self.max.to_bits() == other.max.to_bits()
            && self.min_exclusive == other.min_exclusive
            && self.max_exclusive == other.max_exclusive
    }
}

/// Where `TABLE[i]`'s range first occurs among the distinct ranges in table
/// order, and how many distinct ranges precede `TABLE[i]` (when `i` is
/// `TABLE.len()`: how many there are).
#[allow(clippy::indexing_slicing)] // i, j < TABLE.len(), at compile time
const fn distinct_position(i: usize) -> (usize, usize) {
    let mut distinct = 0;
    let mut j = 0;
    while j < i && j < TABLE.len() {
        // Is TABLE[j] the first of its range?
        let mut k = 0;
        while k < j && !TABLE[k].range.same_as(&TABLE[j].range) {
            k += 1;
        }
        if k == j {
            if i < TABLE.len() && TABLE[j].range.same_as(&TABLE[i].range) {
                return (distinct, distinct);
            }
            distinct += 1;
        }
        j += 1;
    }
    (distinct, distinct)
}

/// The number of distinct ranges in the vocabulary.
const DISTINCT_RANGES: usize = distinct_position(TABLE.len()).1;

/// Each distinct range of the vocabulary once, in table order.
static RANGES: [Range; DISTINCT_RANGES] = {
    let mut ranges = [Range::UNBOUNDED; DISTINCT_RANGES];
    let mut i = 0;
    while i < TABLE.len() {
        let (at, _) = distinct_position(i);
        #[allow(clippy::indexing_slicing)] // i < TABLE.len(); at < DISTINCT_RANGES
        {
            ranges[at] = TABLE[i].range;
        }
        i += 1;
    }
    ranges
};

static LIMITS: Limits = {
    let mut limits = Limits {
        range_index: [0; 69],
        dimension: [Dimension::Dimensionless; 69],
    };
    let mut i = 0;
    while i < TABLE.len() {
        let (at, _) = distinct_position(i);
        assert!(at < 256, "range indices are bytes");
        #[allow(clippy::indexing_slicing)] // i < 69 = TABLE.len(), checked at compile time
        {
            limits.range_index[i] = at as u8;
            limits.dimension[i] = TABLE[i].dimension;
        }
        i += 1;
    }
    limits
};

impl FieldId {
    /// The admissible range (the descriptor's, without linking the texts).
    pub fn range(self) -> Range {
        LIMITS
            .range_index
            .get(self as usize)
            .and_then(|&at| RANGES.get(usize::from(at)))
            .copied()
            .unwrap_or(Range::UNBOUNDED)
    }
    /// The dimension (the descriptor's, without linking the texts).
    pub fn dimension(self) -> Dimension {
        LIMITS
            .dimension
            .get(self as usize)
            .copied()
            .unwrap_or(Dimension::Dimensionless)
    }
}

const TABLE: [Descriptor; 69] = [
    // Morphology. Ranges: from the smallest flying insects to a 1 kg flapping
    // robot; the quasi-steady model says nothing beyond, and finite bounds
    // keep f32 far from overflow.
    par(F::Mass, "mass_kg", "m", G::Morphology, D::Mass, Range::positive(1.0),
        "Body mass", "Fry et al. 2005 (Canton S, 1.10 ± 0.15 mg)"),
    par(F::PitchInertia, "pitch_inertia_kg_m2", "I_yy", G::Morphology, D::Inertia, Range::positive(1.0),
        "Pitch moment of inertia about the centre of mass", "Cheng & Deng 2011"),
    par(F::WingLength, "wing_length_m", "R", G::Morphology, D::Length, Range::positive(1.0),
        "Wing length, hinge to tip", "Fry et al. 2005 (Canton S, 2.41 ± 0.16 mm)"),
    par(F::WingArea, "wing_area_m2", "S_w", G::Morphology, D::Area, Range::positive(1.0),
        "Area of one wing", "Fry et al. 2005 (Canton S, 2.00 ± 0.13 mm^2)"),
    par(F::R1, "r1", "r1", G::Morphology, D::Dimensionless, Range::open(0.0, 1.0),
        "Nondimensional radius of the first moment of wing area; 0 < r1 < r2 < sqrt(r1) (the beta chord exists)",
        "Ellington 1984, r2-r1 relation"),
    par(F::R2, "r2", "r2", G::Morphology, D::Dimensionless, Range::open(0.0, 1.0),
        "Nondimensional radius of the second moment of wing area", "Cheng et al. 2009 (r2^2 = 0.313)"),
    par(F::HingeDistance, "hinge_distance_m", "l_h", G::Morphology, D::Length, Range::closed(0.0, 1.0),
        "Wing hinge distance from the centre of mass along the body's long axis (sets the hinge on the body axis)",
        "Ristroph et al. 2013 (0.30-0.35 mm)"),
    par(F::BodyAngle, "body_angle_rad", "xi", G::Morphology, D::Angle, Range::symmetric(PI),
        "Body angle: long axis above the stability x axis", "Fry et al. 2005 (45 deg)"),
    par(F::HingeX, "hinge_x_m", "x_h", G::Morphology, D::Length, Range::symmetric(1.0),
        "Forward hinge position in stability axes (sets an explicit hinge point, z_h kept)",
        "derived: l_h cos xi"),
    par(F::HingeZ, "hinge_z_m", "z_h", G::Morphology, D::Length, Range::symmetric(1.0),
        "Downward hinge position in stability axes (sets an explicit hinge point, x_h kept)",
        "derived: -l_h sin xi"),
    // Environment: from high-altitude air to water.
    par(F::AirDensity, "air_density_kg_m3", "rho", G::Environment, D::Density, Range::positive(2000.0),
        "Air density", "standard sea-level air"),
    par(F::Gravity, "gravity_m_s2", "g", G::Environment, D::Acceleration, Range::positive(100.0),
        "Gravitational acceleration", "standard gravity (rounded)"),
    // Wing pitch.
    par(F::MidStrokeAngleOfAttack, "mid_stroke_angle_of_attack_rad", "alpha_0", G::WingPitch, D::Angle,
        Range::closed(0.0, PI), "Mid-stroke geometric angle of attack", "Sun & Tang 2002; Wu & Sun 2004"),
    par(F::RotationShape, "rotation_shape", "C_r", G::WingPitch, D::Dimensionless, Range::positive(1.0e6),
        "Wing-rotation shape: near 0 a sinusoid, large a square wave (1e4 is one to rounding)",
        "Berman & Wang 2007 wing-pitch shape"),
    par(F::RotationPhase, "rotation_phase_rad", "delta_r", G::WingPitch, D::Angle, Range::symmetric(PI),
        "Wing-rotation phase: 0 symmetric, positive advanced", "symmetric rotation"),
    // Nominal controls.
    trimmed(par(F::Frequency, "frequency_hz", "f", G::NominalControls, D::Frequency,
        Range::positive(MAX_FREQUENCY_HZ),
        "Wingbeat frequency (held by trim unless heave_control = frequency)", "Fry et al. 2003"),
        SolvedByTrim::WithHeaveControl(HeaveControl::Frequency)),
    trimmed(par(F::StrokeAmplitude, "stroke_amplitude_rad", "Phi", G::NominalControls, D::Angle,
        Range::positive(FRAC_PI_2),
        "Stroke half-amplitude (held by trim when heave_control = frequency)",
        "150 deg peak to peak"),
        SolvedByTrim::WithHeaveControl(HeaveControl::StrokeAmplitude)),
    trimmed(row(F::StrokePlaneAngle, "stroke_plane_angle_rad", "beta", R::SolvedByTrim, G::NominalControls,
        REAL, D::Angle, Range::symmetric(FRAC_PI_2),
        "Stroke-plane angle, positive lowers the front of the plane: trim solves for it",
        "Fry et al. 2005 (horizontal; trim's starting point)"),
        SolvedByTrim::Always),
    trimmed(row(F::StrokeOffset, "stroke_offset_rad", "phi_off", R::SolvedByTrim, G::NominalControls,
        REAL, D::Angle, Range::symmetric(FRAC_PI_2),
        "Mean stroke angle, positive forward: trim solves for it", "trim's starting point"),
        SolvedByTrim::Always),
    // Model options.
    row(F::SpanStations, "span_stations", "n_span", P, G::ModelOptions, INT, D::Count,
        Range::closed(0.0, MAX_SPAN_STATIONS as f64),
        "Blade-element stations along the span; 0 = one lumped station at r2 R (the paper's eq. 2)",
        "8 Gauss-Jacobi stations: the hover force is exact from 2"),
    row(F::SpanRule, "span_rule", "", P, G::ModelOptions, Kind::Enumeration(&SPAN_RULE_VALUES),
        D::Choice, Range::closed(0.0, 1.0),
        "Span quadrature of the blade elements (no effect with span_stations = 0)",
        "Gauss-Jacobi: matched to the beta chord"),
    row(F::PhaseRule, "phase_rule", "", P, G::ModelOptions, Kind::Enumeration(&PHASE_RULE_VALUES),
        D::Choice, Range::closed(0.0, 1.0), "Stroke-average rule",
        "Gauss per half-stroke: within 1e-6 of m g of the 4096-point uniform rule"),
    row(F::PhasePoints, "phase_points", "n_phase", P, G::ModelOptions, INT, D::Count,
        Range::closed(1.0, 65535.0),
        "Stroke-average points: per half-stroke (half_stroke_gauss, at most 32) or in total (uniform)",
        "16 per half-stroke (PhaseRule::ANALYSIS)"),
    // Trim.
    row(F::HeaveControl, "heave_control", "", P, G::Trim, Kind::Enumeration(&HEAVE_CONTROL_VALUES),
        D::Choice, Range::closed(0.0, 1.0),
        "Control that trim uses to balance the weight (the other one is held)",
        "stroke amplitude: the paper's trim"),
    // Integration.
    row(F::Fidelity, "fidelity", "", P, G::Integration, Kind::Enumeration(&FIDELITY_VALUES),
        D::Choice, Range::closed(0.0, 1.0), "Force model", "averaged: the paper's analysis model"),
    with_sentinel(row(F::InternalStep, "internal_step_s", "h", P, G::Integration, REAL, D::Time,
        Range::closed(MIN_INTERNAL_STEP_S, MAX_INTERNAL_STEP_S),
        "Fixed internal RK4 step; the time-resolved model needs at least 10 steps per wingbeat",
        "0: 1 ms averaged, 1/40 wingbeat time-resolved"),
        0.0, "the fidelity's default"),
    // Haltere.
    row(F::HaltereEnabled, "haltere_enabled", "", P, G::Haltere, Kind::Boolean, D::Choice,
        Range::closed(0.0, 1.0), "Haltere feedback on, or the bare airframe",
        "off: the default experiment shows the bare airframe"),
    row(F::HaltereChannel, "haltere_channel", "", P, G::Haltere,
        Kind::Enumeration(&CONTROL_CHANNEL_VALUES), D::Choice, Range::closed(0.0, 3.0),
        "Control the haltere loop acts on", "mean stroke angle (flies correct pitch through it)"),
    row(F::HaltereRateGain, "haltere_rate_gain_s", "K_q", P, G::Haltere, REAL, D::Time,
        Range::symmetric(1.0),
        "Haltere pitch-rate gain: channel increment = -K_q q (s for angle channels; Hz per rad/s on frequency)",
        "geometric mean of the stabilizing range with a one-wingbeat delay"),
    row(F::HaltereAttitudeGain, "haltere_attitude_gain", "K_theta", P, G::Haltere, REAL,
        D::Dimensionless, Range::symmetric(100.0),
        "Haltere pitch-attitude gain: channel increment = -K_theta theta (channel units per rad)",
        "none (the haltere senses rate)"),
    row(F::HaltereDelaySteps, "haltere_delay_steps", "", P, G::Haltere, INT, D::Count,
        Range::closed(0.0, MAX_DELAY_STEPS as f64),
        "Haltere sensing delay of the averaged model, in internal steps (the time-resolved model senses the last wingbeat's mean)",
        "none"),
    // Initial perturbation (added to hover, or to the periodic orbit).
    row(F::InitialU, "u0_m_s", "u_0", P, G::InitialState, REAL, D::Velocity,
        Range::symmetric(MAX_SPEED_M_S), "Initial forward velocity perturbation", "hover"),
    row(F::InitialW, "w0_m_s", "w_0", P, G::InitialState, REAL, D::Velocity,
        Range::symmetric(MAX_SPEED_M_S), "Initial downward velocity perturbation", "hover"),
    row(F::InitialQ, "q0_rad_s", "q_0", P, G::InitialState, REAL, D::AngularRate,
        Range::symmetric(MAX_PITCH_RATE_RAD_S), "Initial pitch-rate perturbation", "hover"),
    row(F::InitialTheta, "theta0_rad", "theta_0", P, G::InitialState, REAL, D::Angle,
        Range::symmetric(PI), "Initial pitch-attitude perturbation (nose up)",
        "the default experiment: released 1 deg nose up"),
    // Control increments about trim. The applied controls (trim + increment +
    // haltere) are checked against the controls' admissible ranges at each
    // step: f > 0, 0 <= Phi <= pi/2, |beta|, |phi_off| <= pi/2.
    row(F::FrequencyIncrement, "delta_frequency_hz", "d_f", R::ControlInput, G::ControlIncrements,
        REAL, D::Frequency, Range::symmetric(MAX_FREQUENCY_HZ),
        "Wingbeat frequency increment about trim (the applied frequency must stay positive)", "none"),
    row(F::StrokeAmplitudeIncrement, "delta_stroke_amplitude_rad", "d_Phi", R::ControlInput,
        G::ControlIncrements, REAL, D::Angle, Range::symmetric(FRAC_PI_2),
        "Stroke half-amplitude increment about trim (the applied amplitude must stay in [0, pi/2])", "none"),
    row(F::StrokePlaneAngleIncrement, "delta_stroke_plane_angle_rad", "d_beta", R::ControlInput,
        G::ControlIncrements, REAL, D::Angle, Range::symmetric(PI),
        "Stroke-plane angle increment about trim (the applied angle must stay in [-pi/2, pi/2])", "none"),
    row(F::StrokeOffsetIncrement, "delta_stroke_offset_rad", "d_phi_off", R::ControlInput,
        G::ControlIncrements, REAL, D::Angle, Range::symmetric(PI),
        "Mean stroke angle increment about trim (the applied angle must stay in [-pi/2, pi/2])", "none"),
    // Disturbances.
    row(F::GustHorizontal, "gust_horizontal_m_s", "u_g", R::DisturbanceInput, G::Disturbances, REAL,
        D::Velocity, Range::symmetric(MAX_SPEED_M_S),
        "Horizontal wind velocity (Earth axes, blowing forward)", "calm air"),
    row(F::GustVertical, "gust_vertical_m_s", "w_g", R::DisturbanceInput, G::Disturbances, REAL,
        D::Velocity, Range::symmetric(MAX_SPEED_M_S),
        "Vertical wind velocity (Earth axes, blowing down)", "calm air"),
    row(F::ExternalForceX, "external_force_x_n", "X_ext", R::DisturbanceInput, G::Disturbances, REAL,
        D::Force, Range::symmetric(MAX_EXTERNAL_FORCE_N),
        "External force along the stability x axis (forward)", "none"),
    row(F::ExternalForceZ, "external_force_z_n", "Z_ext", R::DisturbanceInput, G::Disturbances, REAL,
        D::Force, Range::symmetric(MAX_EXTERNAL_FORCE_N),
        "External force along the stability z axis (down)", "none"),
    row(F::ExternalMoment, "external_moment_n_m", "M_ext", R::DisturbanceInput, G::Disturbances, REAL,
        D::Moment, Range::symmetric(MAX_EXTERNAL_MOMENT_N_M), "External pitching moment (nose up)", "none"),
    // States.
    out(F::U, "u_m_s", "u", R::State, G::State, D::Velocity,
        "Forward velocity of the centre of mass (stability axes), perturbation from hover", ""),
    out(F::W, "w_m_s", "w", R::State, G::State, D::Velocity,
        "Downward velocity of the centre of mass (stability axes)", ""),
    out(F::Q, "q_rad_s", "q", R::State, G::State, D::AngularRate, "Pitch rate (nose up)", ""),
    out(F::Theta, "theta_rad", "theta", R::State, G::State, D::Angle,
        "Pitch attitude from hover (nose up)", ""),
    out(F::X, "x_m", "x", R::State, G::State, D::Length, "Forward position (Earth axes)", ""),
    out(F::Z, "z_m", "z", R::State, G::State, D::Length, "Downward position (Earth axes)", ""),
    out(F::Phase, "phase_rad", "psi", R::State, G::State, D::Angle,
        "Wing phase in [0, 2 pi); 0 starts the downstroke", ""),
    // Outputs.
    out(F::BodyAttitude, "body_attitude_rad", "xi + theta", R::Output, G::Outputs, D::Angle,
        "Body angle plus pitch attitude: the long axis above the horizontal", ""),
    out(F::AeroForceX, "aero_force_x_n", "X", R::Output, G::Outputs, D::Force,
        "Aerodynamic force of both wings along x (averaged or instantaneous per fidelity)", ""),
    out(F::AeroForceZ, "aero_force_z_n", "Z", R::Output, G::Outputs, D::Force,
        "Aerodynamic force of both wings along z (down)", ""),
    out(F::AeroMoment, "aero_moment_n_m", "M", R::Output, G::Outputs, D::Moment,
        "Aerodynamic pitching moment of both wings about the centre of mass", ""),
    out(F::StrokeAngle, "stroke_angle_rad", "phi", R::Output, G::Outputs, D::Angle,
        "Wing stroke angle phi_off - Phi cos(psi) (positive forward)", ""),
    out(F::AngleOfAttack, "angle_of_attack_rad", "alpha", R::Output, G::Outputs, D::Angle,
        "Angle of attack at the station r2 R (0 where that element is at rest in the air)", ""),
    out(F::AppliedFrequency, "applied_frequency_hz", "f", R::Output, G::Outputs, D::Frequency,
        "Wingbeat frequency applied (trim + increment + haltere)", ""),
    out(F::AppliedStrokeAmplitude, "applied_stroke_amplitude_rad", "Phi", R::Output, G::Outputs, D::Angle,
        "Stroke half-amplitude applied (trim + increment + haltere)", ""),
    out(F::AppliedStrokePlaneAngle, "applied_stroke_plane_angle_rad", "beta", R::Output, G::Outputs,
        D::Angle, "Stroke-plane angle applied (trim + increment + haltere)", ""),
    out(F::AppliedStrokeOffset, "applied_stroke_offset_rad", "phi_off", R::Output, G::Outputs, D::Angle,
        "Mean stroke angle applied (trim + increment + haltere)", ""),
    // Calculated at initialization.
    out(F::TrimFrequency, "trim_frequency_hz", "f_trim", R::Calculated, G::Calculated, D::Frequency,
        "Trimmed wingbeat frequency", "hover trim"),
    out(F::TrimStrokeAmplitude, "trim_stroke_amplitude_rad", "Phi_trim", R::Calculated, G::Calculated,
        D::Angle, "Trimmed stroke half-amplitude", "hover trim"),
    out(F::TrimStrokePlaneAngle, "trim_stroke_plane_angle_rad", "beta_trim", R::Calculated,
        G::Calculated, D::Angle, "Trimmed stroke-plane angle", "hover trim"),
    out(F::TrimStrokeOffset, "trim_stroke_offset_rad", "phi_off_trim", R::Calculated, G::Calculated,
        D::Angle, "Trimmed mean stroke angle", "hover trim"),
    out(F::TrimResidual, "trim_relative_residual", "", R::Calculated, G::Calculated, D::Dimensionless,
        "Largest trim residual, scaled by m g (forces) and m g R (moment)", "hover trim"),
    out(F::InternalStepUsed, "internal_step_used_s", "h", R::Calculated, G::Calculated, D::Time,
        "Internal integration step in use", "internal_step_s or the fidelity's default"),
    // Model options added after the first release of the table (ids are
    // stable: a new field takes the next id).
    row(F::InducedInflow, "induced_inflow", "v_i", P, G::ModelOptions,
        Kind::Enumeration(&INDUCED_INFLOW_VALUES), D::Choice, Range::closed(0.0, 2.0),
        "Induced inflow of the wake through the stroke-plane disk (momentum theory), or none",
        "none: the paper's model has no wake"),
    // Trim, appended after the outputs so that the earlier field ids (the C
    // ABI's) keep their values.
    row(F::TrimKind, "trim_kind", "", P, G::Trim, Kind::Enumeration(&TRIM_KIND_VALUES),
        D::Choice, Range::closed(0.0, 1.0),
        "Trim a flapping simulation flies about and starts on: averaged, or the time-resolved model's periodic trim (fidelity = time_resolved only)",
        "averaged: the paper's trim"),
];

/// Everything a running simulation is configured with, beyond [`Params`]:
/// the face-level configuration that [`Simulation`](crate::Simulation) is
/// built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationConfig<T> {
    /// The insect and model options.
    pub params: Params<T>,
    /// Which control trim uses to balance the weight.
    pub heave_control: HeaveControl,
    /// Which trim the simulation flies about ([`TrimKind::Periodic`] only
    /// with [`Fidelity::TimeResolved`], see [`SimulationConfig::check_trim_kind`]).
    pub trim_kind: TrimKind,
    /// Force model.
    pub fidelity: Fidelity,
    /// Internal step (s); 0 = [`crate::Simulation::default_step_s`].
    pub internal_step_s: T,
    /// Haltere loop.
    pub haltere: HaltereConfig<T>,
    /// Initial perturbation from hover `(u, w, q, theta)` (m/s, m/s, rad/s, rad).
    pub initial_perturbation: [T; 4],
}

impl<T: Real> SimulationConfig<T> {
    /// The default experiment: the *Drosophila* preset, trimmed by stroke
    /// amplitude, averaged forces at the default step, the default haltere
    /// gains with the loop off (the bare airframe), released 1 degree nose up.
    pub fn drosophila() -> Self {
        SimulationConfig {
            params: Params::drosophila(),
            heave_control: HeaveControl::default(),
            trim_kind: TrimKind::default(),
            fidelity: Fidelity::default(),
            internal_step_s: T::zero(),
            haltere: HaltereConfig {
                enabled: false,
                ..HaltereConfig::drosophila_default()
            },
            initial_perturbation: [T::zero(), T::zero(), T::zero(), T::of(DEG_TO_RAD)],
        }
    }

    /// The default experiment with the parameters of `preset` (the rest as
    /// [`Self::drosophila`]: the haltere gain is the fruit fly's).
    pub fn preset(preset: Preset) -> Self {
        SimulationConfig {
            params: Params::preset(preset),
            ..Self::drosophila()
        }
    }

    /// The value of `id`: its own fields, or [`Params::get`].
    pub fn get(&self, id: FieldId) -> Option<Value> {
        if id.descriptor().group.in_params() {
            return self.params.get(id);
        }
        let r = |x: T| Some(Value::Real(x.to_f64()));
        let [u, w, q, theta] = self.initial_perturbation;
        match id {
            F::HeaveControl => Some(Value::Integer(self.heave_control.code())),
            F::Fidelity => Some(Value::Integer(self.fidelity.code())),
            F::TrimKind => Some(Value::Integer(self.trim_kind.code())),
            F::InternalStep => r(self.internal_step_s),
            F::HaltereEnabled => Some(Value::Boolean(self.haltere.enabled)),
            F::HaltereChannel => Some(Value::Integer(self.haltere.channel.code())),
            F::HaltereRateGain => r(self.haltere.rate_gain),
            F::HaltereAttitudeGain => r(self.haltere.attitude_gain),
            F::HaltereDelaySteps => Some(Value::Integer(i32::from(self.haltere.delay_steps))),
            F::InitialU => r(u),
            F::InitialW => r(w),
            F::InitialQ => r(q),
            F::InitialTheta => r(theta),
            _ => None,
        }
    }

    /// Sets `id` to `value` after checking it against its descriptor; on error
    /// nothing changes. A nominal control that trim computes with this
    /// configuration's heave control is refused ([`FieldError::SolvedByTrim`]).
    pub fn set(&mut self, id: FieldId, value: Value) -> Result<(), FieldError> {
        let d = id.descriptor();
        if d.group.in_params() {
            if !d.settable(self.heave_control) {
                return Err(refusal(d));
            }
            return self.params.set(id, value);
        }
        if d.role != Role::Parameter {
            return Err(refusal(d));
        }
        d.check(value)?;
        let real = T::of(value.as_f64());
        let code = match value {
            Value::Integer(i) => i,
            _ => 0,
        };
        match id {
            F::HeaveControl => {
                self.heave_control =
                    HeaveControl::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?
            }
            F::Fidelity => {
                self.fidelity =
                    Fidelity::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?
            }
            F::TrimKind => {
                self.trim_kind =
                    TrimKind::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?
            }
            F::InternalStep => self.internal_step_s = real,
            F::HaltereEnabled => self.haltere.enabled = matches!(value, Value::Boolean(true)),
            F::HaltereChannel => {
                self.haltere.channel =
                    ControlChannel::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?
            }
            F::HaltereRateGain => self.haltere.rate_gain = real,
            F::HaltereAttitudeGain => self.haltere.attitude_gain = real,
            F::HaltereDelaySteps => {
                self.haltere.delay_steps =
                    u8::try_from(code).map_err(|_| FieldError::OutOfRange(id))?
            }
            F::InitialU | F::InitialW | F::InitialQ | F::InitialTheta => {
                let index = id as usize - F::InitialU as usize;
                if let Some(slot) = self.initial_perturbation.get_mut(index) {
                    *slot = real;
                }
            }
            _ => return Err(FieldError::NotHere(id)),
        }
        Ok(())
    }

    /// The internal step for a trimmed wingbeat frequency (s): the parameter,
    /// or the fidelity's default when it is 0; refused (naming
    /// `internal_step_s`) when outside [`MIN_INTERNAL_STEP_S`],
    /// [`MAX_INTERNAL_STEP_S`] or, time-resolved, coarser than
    /// [`MIN_STEPS_PER_WINGBEAT`] steps per wingbeat.
    pub fn internal_step_for(&self, frequency_hz: T) -> Result<T, FieldError> {
        let step = if self.internal_step_s == T::zero() {
            crate::Simulation::default_step_s(self.fidelity, frequency_hz)
        } else {
            self.internal_step_s
        };
        check_internal_step(self.fidelity, step.to_f64(), frequency_hz.to_f64())?;
        Ok(step)
    }

    /// Checks that the trim kind suits the fidelity (see [`check_trim_kind`]):
    /// the configuration's one cross-field rule that depends on the order of
    /// setting, so faces call it once all values are set.
    pub fn check_trim_kind(&self) -> Result<(), FieldError> {
        check_trim_kind(self.trim_kind, self.fidelity)
    }
}

/// Why [`TrimKind::Periodic`] is refused with the averaged fidelity.
pub const PERIODIC_TRIM_NEEDS_TIME_RESOLVED: &str =
    "the periodic trim is a trim of the time-resolved model (the averaged model's own trim is \
     already its periodic one); set fidelity = time_resolved, or trim_kind = averaged";

/// Checks that `trim_kind` suits `fidelity`: [`TrimKind::Periodic`] needs
/// [`Fidelity::TimeResolved`]; refused naming `trim_kind` otherwise.
pub fn check_trim_kind(trim_kind: TrimKind, fidelity: Fidelity) -> Result<(), FieldError> {
    if trim_kind == TrimKind::Periodic && fidelity == Fidelity::Averaged {
        return Err(FieldError::NoEffect(
            F::TrimKind,
            PERIODIC_TRIM_NEEDS_TIME_RESOLVED,
        ));
    }
    Ok(())
}

/// Checks an internal step (s) for `fidelity` at `frequency_hz`: within
/// [[`MIN_INTERNAL_STEP_S`], [`MAX_INTERNAL_STEP_S`]] and, time-resolved, at
/// least [`MIN_STEPS_PER_WINGBEAT`] steps per wingbeat.
pub fn check_internal_step(
    fidelity: Fidelity,
    step_s: f64,
    frequency_hz: f64,
) -> Result<(), FieldError> {
    if !F::InternalStep.range().contains(step_s) {
        return Err(FieldError::OutOfRange(F::InternalStep));
    }
    if fidelity == Fidelity::TimeResolved
        && !(step_s * frequency_hz * f64::from(MIN_STEPS_PER_WINGBEAT) <= 1.0)
    {
        return Err(FieldError::OutOfRange(F::InternalStep));
    }
    Ok(())
}

impl<T: Real> Default for SimulationConfig<T> {
    fn default() -> Self {
        Self::drosophila()
    }
}

fn refusal(d: &Descriptor) -> FieldError {
    match d.role {
        Role::Parameter | Role::SolvedByTrim if d.solved_by_trim != SolvedByTrim::Never => {
            FieldError::SolvedByTrim(d.id)
        }
        Role::Parameter | Role::ControlInput | Role::DisturbanceInput => FieldError::NotHere(d.id),
        _ => FieldError::ReadOnly(d.id),
    }
}

impl<T: Real> Params<T> {
    /// The value of `id` in these parameters, or `None` if `id` is not a
    /// parameter of [`Params`].
    pub fn get(&self, id: FieldId) -> Option<Value> {
        let r = |x: T| Some(Value::Real(x.to_f64()));
        let m = &self.morphology;
        let (hinge_x, hinge_z) = m.hinge.position_m();
        let c = &self.nominal_controls;
        match id {
            F::Mass => r(m.mass_kg),
            F::PitchInertia => r(m.pitch_inertia_kg_m2),
            F::WingLength => r(m.wing_length_m),
            F::WingArea => r(m.wing_area_m2),
            F::R1 => r(m.r1),
            F::R2 => r(m.r2),
            F::HingeDistance => r(match m.hinge {
                Hinge::BodyAxis { distance_m, .. } => distance_m,
                Hinge::At { x_m, z_m, .. } => (x_m * x_m + z_m * z_m).sqrt(),
            }),
            F::BodyAngle => r(m.hinge.body_angle_rad()),
            F::HingeX => r(hinge_x),
            F::HingeZ => r(hinge_z),
            F::AirDensity => r(self.environment.air_density_kg_m3),
            F::Gravity => r(self.environment.gravity_m_s2),
            F::MidStrokeAngleOfAttack => r(self.wing_pitch.mid_stroke_angle_of_attack_rad),
            F::RotationShape => r(self.wing_pitch.rotation_shape),
            F::RotationPhase => r(self.wing_pitch.rotation_phase_rad),
            F::Frequency => r(c.frequency_hz),
            F::StrokeAmplitude => r(c.stroke_amplitude_rad),
            F::StrokePlaneAngle => r(c.stroke_plane_angle_rad),
            F::StrokeOffset => r(c.stroke_offset_rad),
            F::SpanStations => Some(Value::Integer(match self.options.span {
                SpanModel::Lumped => 0,
                SpanModel::BladeElement { stations, .. } => i32::from(stations),
            })),
            F::SpanRule => Some(Value::Integer(match self.options.span {
                SpanModel::Lumped => SpanRule::GaussJacobi.code(),
                SpanModel::BladeElement { rule, .. } => rule.code(),
            })),
            F::PhaseRule => Some(Value::Integer(phase_rule_code(self.options.phase))),
            F::PhasePoints => Some(Value::Integer(match self.options.phase {
                PhaseRule::HalfStrokeGauss { points_per_half } => i32::from(points_per_half),
                PhaseRule::Uniform { points } => i32::from(points),
            })),
            F::InducedInflow => Some(Value::Integer(self.options.inflow.code())),
            _ => None,
        }
    }

    /// Sets parameter `id` to `value` after checking it against its
    /// descriptor (kind, finiteness, range); on error nothing changes.
    /// Relations between parameters (`r1 < r2 < sqrt(r1)`, the phase points
    /// of a half-stroke rule) are checked by [`Params::validate`].
    ///
    /// The hinge is either on the body axis (`hinge_distance_m`,
    /// `body_angle_rad`) or an explicit point (`hinge_x_m`, `hinge_z_m`):
    /// setting one of the pair switches to its form, keeping the other
    /// coordinate of the current hinge.
    pub fn set(&mut self, id: FieldId, value: Value) -> Result<(), FieldError> {
        let d = id.descriptor();
        if !d.group.in_params() {
            return Err(FieldError::NotHere(id));
        }
        d.check(value)?;
        let v = T::of(value.as_f64());
        let code = match value {
            Value::Integer(i) => i,
            _ => 0,
        };
        let mut next = *self;
        let m = &mut next.morphology;
        let xi = m.hinge.body_angle_rad();
        let (hinge_x, hinge_z) = m.hinge.position_m();
        let c = &mut next.nominal_controls;
        match id {
            F::Mass => m.mass_kg = v,
            F::PitchInertia => m.pitch_inertia_kg_m2 = v,
            F::WingLength => m.wing_length_m = v,
            F::WingArea => m.wing_area_m2 = v,
            F::R1 => m.r1 = v,
            F::R2 => m.r2 = v,
            F::HingeDistance => {
                m.hinge = Hinge::BodyAxis {
                    distance_m: v,
                    body_angle_rad: xi,
                }
            }
            F::BodyAngle => {
                m.hinge = match m.hinge {
                    Hinge::BodyAxis { distance_m, .. } => Hinge::BodyAxis {
                        distance_m,
                        body_angle_rad: v,
                    },
                    Hinge::At { x_m, z_m, .. } => Hinge::At {
                        x_m,
                        z_m,
                        body_angle_rad: v,
                    },
                }
            }
            F::HingeX => {
                m.hinge = Hinge::At {
                    x_m: v,
                    z_m: hinge_z,
                    body_angle_rad: xi,
                }
            }
            F::HingeZ => {
                m.hinge = Hinge::At {
                    x_m: hinge_x,
                    z_m: v,
                    body_angle_rad: xi,
                }
            }
            F::AirDensity => next.environment.air_density_kg_m3 = v,
            F::Gravity => next.environment.gravity_m_s2 = v,
            F::MidStrokeAngleOfAttack => next.wing_pitch.mid_stroke_angle_of_attack_rad = v,
            F::RotationShape => next.wing_pitch.rotation_shape = v,
            F::RotationPhase => next.wing_pitch.rotation_phase_rad = v,
            F::Frequency => c.frequency_hz = v,
            F::StrokeAmplitude => c.stroke_amplitude_rad = v,
            F::StrokePlaneAngle => c.stroke_plane_angle_rad = v,
            F::StrokeOffset => c.stroke_offset_rad = v,
            F::SpanStations => {
                let n = u8::try_from(code).map_err(|_| FieldError::OutOfRange(id))?;
                let rule = match next.options.span {
                    SpanModel::BladeElement { rule, .. } => rule,
                    SpanModel::Lumped => SpanRule::GaussJacobi,
                };
                next.options.span = if n == 0 {
                    SpanModel::Lumped
                } else {
                    SpanModel::BladeElement { stations: n, rule }
                };
            }
            F::SpanRule => {
                let rule = SpanRule::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?;
                match next.options.span {
                    SpanModel::BladeElement { stations, .. } => {
                        next.options.span = SpanModel::BladeElement { stations, rule };
                    }
                    // The lumped wing reads as the default rule; another
                    // rule would be accepted and then ignored.
                    SpanModel::Lumped if rule != SpanRule::GaussJacobi => {
                        return Err(FieldError::NoEffect(
                            id,
                            "the lumped wing (span_stations = 0) has no span rule; \
                             set span_stations to 1 or more first",
                        ));
                    }
                    SpanModel::Lumped => {}
                }
            }
            F::PhaseRule => {
                let points = match next.options.phase {
                    PhaseRule::HalfStrokeGauss { points_per_half } => u16::from(points_per_half),
                    PhaseRule::Uniform { points } => points,
                };
                next.options.phase = phase_rule(code, points).ok_or(FieldError::OutOfRange(id))?;
            }
            F::PhasePoints => {
                let points = u16::try_from(code).map_err(|_| FieldError::OutOfRange(id))?;
                let rule = phase_rule_code(next.options.phase);
                next.options.phase = phase_rule(rule, points).ok_or(FieldError::OutOfRange(id))?;
            }
            F::InducedInflow => {
                next.options.inflow =
                    InducedInflow::from_code(code).ok_or(FieldError::NotAnEnumValue(id, code))?;
            }
            _ => return Err(FieldError::NotHere(id)),
        }
        *self = next;
        Ok(())
    }
}

/// The phase rule of kind `code` with `points` (per half-stroke or in total);
/// `None` if the kind is unknown or the points exceed the rule's limit.
fn phase_rule(code: i32, points: u16) -> Option<PhaseRule> {
    match code {
        0 => {
            let per_half = u8::try_from(points).ok()?;
            (usize::from(per_half) <= MAX_PHASE_POINTS_PER_HALF).then_some(
                PhaseRule::HalfStrokeGauss {
                    points_per_half: per_half,
                },
            )
        }
        1 => Some(PhaseRule::Uniform { points }),
        _ => None,
    }
}

impl<T: Real> Disturbances<T> {
    /// The value of input `id`, or `None` if it is not a control increment,
    /// gust or external load.
    pub fn get(&self, id: FieldId) -> Option<Value> {
        let r = |x: T| Some(Value::Real(x.to_f64()));
        let c = &self.control_increments;
        match id {
            F::FrequencyIncrement => r(c.frequency_hz),
            F::StrokeAmplitudeIncrement => r(c.stroke_amplitude_rad),
            F::StrokePlaneAngleIncrement => r(c.stroke_plane_angle_rad),
            F::StrokeOffsetIncrement => r(c.stroke_offset_rad),
            F::GustHorizontal => r(self.gust.horizontal_m_s),
            F::GustVertical => r(self.gust.vertical_m_s),
            F::ExternalForceX => r(self.external.force_x_n),
            F::ExternalForceZ => r(self.external.force_z_n),
            F::ExternalMoment => r(self.external.moment_n_m),
            _ => None,
        }
    }

    /// Sets input `id` after checking it against its descriptor; on error
    /// nothing changes. (Whether trim plus the increments stays admissible is
    /// checked at the step, against the controls' ranges.)
    pub fn set(&mut self, id: FieldId, value: Value) -> Result<(), FieldError> {
        let d = id.descriptor();
        if !matches!(d.role, Role::ControlInput | Role::DisturbanceInput) {
            return Err(refusal(d));
        }
        d.check(value)?;
        let v = T::of(value.as_f64());
        let c: &mut Controls<T> = &mut self.control_increments;
        let g: &mut Gust<T> = &mut self.gust;
        let e: &mut ExternalLoads<T> = &mut self.external;
        match id {
            F::FrequencyIncrement => c.frequency_hz = v,
            F::StrokeAmplitudeIncrement => c.stroke_amplitude_rad = v,
            F::StrokePlaneAngleIncrement => c.stroke_plane_angle_rad = v,
            F::StrokeOffsetIncrement => c.stroke_offset_rad = v,
            F::GustHorizontal => g.horizontal_m_s = v,
            F::GustVertical => g.vertical_m_s = v,
            F::ExternalForceX => e.force_x_n = v,
            F::ExternalForceZ => e.force_z_n = v,
            F::ExternalMoment => e.moment_n_m = v,
            _ => return Err(FieldError::NotHere(id)),
        }
        Ok(())
    }
}

impl ModelOptions {
    /// The field of these options that `id` names, as a value (see [`Params::get`]).
    pub fn get_field(&self, id: FieldId) -> Option<Value> {
        let mut p = Params::<f64>::drosophila();
        p.options = *self;
        match id {
            F::SpanStations | F::SpanRule | F::PhaseRule | F::PhasePoints | F::InducedInflow => {
                p.get(id)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_in_id_order_with_unique_names() {
        for (i, d) in FIELDS.iter().enumerate() {
            assert_eq!(d.id as usize, i, "{}", d.name);
            assert_eq!(FieldId::from_name(d.name), Some(d.id));
            assert_eq!(FieldId::from_code(i as u32), Some(d.id));
            assert!(!d.description.is_empty(), "{}", d.name);
            assert_eq!(d.id.range(), d.range, "{}", d.name);
            assert_eq!(d.id.dimension(), d.dimension, "{}", d.name);
        }
        for (i, a) in FIELDS.iter().enumerate() {
            for b in FIELDS.iter().skip(i + 1) {
                assert_ne!(a.name, b.name);
            }
        }
        assert_eq!(FieldId::from_code(FIELD_COUNT as u32), None);
    }

    #[test]
    fn names_are_snake_case_and_unit_suffixes_match_the_dimension() {
        for d in &FIELDS {
            assert!(
                d.name
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_'),
                "{}",
                d.name
            );
            let suffix = match d.dimension {
                D::Mass => Some("_kg"),
                D::Length => Some("_m"),
                D::Area => Some("_m2"),
                D::Inertia => Some("_kg_m2"),
                D::Density => Some("_kg_m3"),
                D::Acceleration => Some("_m_s2"),
                D::Time => Some("_s"),
                D::Frequency => Some("_hz"),
                D::Angle => Some("_rad"),
                D::AngularRate => Some("_rad_s"),
                D::Velocity => Some("_m_s"),
                D::Force => Some("_n"),
                D::Moment => Some("_n_m"),
                D::Dimensionless | D::Count | D::Choice => None,
            };
            if let Some(s) = suffix {
                assert!(d.name.ends_with(s), "{} should end in {s}", d.name);
            }
        }
    }

    #[test]
    fn every_settable_value_has_a_default_inside_its_range() {
        for d in &FIELDS {
            let default = d.default_value();
            match d.role {
                Role::State | Role::Output | Role::Calculated => assert!(default.is_none()),
                _ => {
                    let v = default.unwrap_or_else(|| panic!("{} has no default", d.name));
                    assert_eq!(d.check(v), Ok(()), "{} default {v:?}", d.name);
                }
            }
        }
    }

    #[test]
    fn defaults_are_the_presets() {
        let p = Params::<f64>::drosophila();
        assert_eq!(
            F::Mass.descriptor().default_value(),
            Some(Value::Real(p.morphology.mass_kg))
        );
        assert_eq!(
            F::HaltereRateGain.descriptor().default_value(),
            Some(Value::Real(
                HaltereConfig::<f64>::drosophila_default().rate_gain
            ))
        );
        assert_eq!(
            F::Fidelity.descriptor().default_value(),
            Some(Value::Integer(0))
        );
        assert_eq!(
            F::InitialTheta.descriptor().default_value(),
            Some(Value::Real(1f64.to_radians()))
        );
    }

    #[test]
    fn get_set_round_trips_every_parameter_in_both_precisions() {
        let mut config = SimulationConfig::<f64>::drosophila();
        config.heave_control = HeaveControl::StrokeAmplitude;
        // (Setting the explicit hinge point switches the hinge's form.)
        let explicit_hinge = [F::HingeX, F::HingeZ];
        for d in FIELDS
            .iter()
            .filter(|d| d.role == Role::Parameter && !explicit_hinge.contains(&d.id))
        {
            let Some(v) = config.get(d.id) else {
                panic!("{} has no getter", d.name)
            };
            if d.settable(config.heave_control) {
                assert_eq!(config.set(d.id, v), Ok(()), "{}", d.name);
                assert_eq!(config.get(d.id), Some(v), "{}", d.name);
            }
        }
        assert_eq!(config, SimulationConfig::drosophila());
        let mut p32 = Params::<f32>::drosophila();
        p32.set(F::Mass, Value::Real(1.5e-6)).unwrap();
        assert_eq!(p32.morphology.mass_kg, 1.5e-6f32);
    }

    #[test]
    fn a_span_rule_for_the_lumped_wing_is_refused_not_ignored() {
        let mut config = SimulationConfig::<f64>::drosophila();
        config.set(F::SpanStations, Value::Integer(0)).unwrap();
        let lumped = config;
        // The default rule is what the lumped wing reads as: accepted.
        config.set(F::SpanRule, Value::Integer(0)).unwrap();
        assert_eq!(config, lumped);
        // Another rule would be ignored: refused, naming what to set first.
        match config.set(F::SpanRule, Value::Integer(1)) {
            Err(e @ FieldError::NoEffect(F::SpanRule, _)) => {
                use core::fmt::Write;
                let mut text: heapless::String<256> = heapless::String::new();
                write!(text, "{e}").unwrap();
                assert!(text.starts_with("span_rule would have no effect"), "{text}");
                assert!(text.contains("span_stations"), "{text}");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(config, lumped);
        // With blade elements the rule takes effect.
        config.set(F::SpanStations, Value::Integer(8)).unwrap();
        config.set(F::SpanRule, Value::Integer(1)).unwrap();
        assert_eq!(config.get(F::SpanRule), Some(Value::Integer(1)));
    }

    #[test]
    fn set_refuses_bad_values_and_changes_nothing() {
        let mut config = SimulationConfig::<f64>::drosophila();
        let before = config;
        let cases = [
            (F::Mass, Value::Real(0.0), FieldError::OutOfRange(F::Mass)),
            (
                F::Mass,
                Value::Real(f64::NAN),
                FieldError::NotFinite(F::Mass),
            ),
            (F::Mass, Value::Integer(1), FieldError::WrongKind(F::Mass)),
            (
                F::Fidelity,
                Value::Integer(2),
                FieldError::NotAnEnumValue(F::Fidelity, 2),
            ),
            (
                F::SpanStations,
                Value::Integer(17),
                FieldError::OutOfRange(F::SpanStations),
            ),
            (
                F::InternalStep,
                Value::Real(1e-9),
                FieldError::OutOfRange(F::InternalStep),
            ),
            (
                F::StrokeOffset,
                Value::Real(0.1),
                FieldError::SolvedByTrim(F::StrokeOffset),
            ),
            (
                F::StrokeAmplitude,
                Value::Real(1.0),
                FieldError::SolvedByTrim(F::StrokeAmplitude),
            ),
            (F::Theta, Value::Real(0.1), FieldError::ReadOnly(F::Theta)),
            (
                F::GustVertical,
                Value::Real(1.0),
                FieldError::NotHere(F::GustVertical),
            ),
        ];
        for (id, value, expected) in cases {
            assert_eq!(config.set(id, value), Err(expected), "{id}");
            assert_eq!(config, before);
        }
        // The other heave control frees the amplitude and fixes the frequency.
        config.set(F::HeaveControl, Value::Integer(1)).unwrap();
        assert_eq!(config.set(F::StrokeAmplitude, Value::Real(1.0)), Ok(()));
        assert_eq!(
            config.set(F::Frequency, Value::Real(200.0)),
            Err(FieldError::SolvedByTrim(F::Frequency))
        );
        // Zero is the internal step's sentinel.
        assert_eq!(config.set(F::InternalStep, Value::Real(0.0)), Ok(()));
        let mut d = Disturbances::<f64>::default();
        assert_eq!(
            d.set(F::GustHorizontal, Value::Real(1e154)),
            Err(FieldError::OutOfRange(F::GustHorizontal))
        );
        assert_eq!(d, Disturbances::default());
    }

    #[test]
    fn errors_name_the_canonical_key_and_say_what_to_set_instead() {
        use core::fmt::Write;
        let mut s: heapless::String<256> = heapless::String::new();
        write!(s, "{}", FieldError::OutOfRange(F::Mass)).unwrap();
        assert_eq!(s.as_str(), "mass_kg is out of range (0, 1] kg");
        s.clear();
        write!(s, "{}", FieldError::SolvedByTrim(F::StrokePlaneAngle)).unwrap();
        assert!(s.contains("delta_stroke_plane_angle_rad"), "{s}");
        s.clear();
        write!(s, "{}", FieldError::SolvedByTrim(F::StrokeAmplitude)).unwrap();
        assert!(s.contains("heave_control = frequency"), "{s}");
    }

    #[test]
    fn units_are_checked_against_the_dimension() {
        assert_eq!(parse_quantity("1.1e-6kg", D::Mass, false), Ok(1.1e-6));
        assert_eq!(parse_quantity(" 1.1 mg ", D::Mass, false), Ok(1.1e-6 * 1.0));
        assert!(matches!(
            parse_quantity("1Hz", D::Mass, false),
            Err(UnitError::WrongDimension { unit: "Hz", .. })
        ));
        assert!((parse_quantity("45deg", D::Angle, false).unwrap() - PI / 4.0).abs() < 1e-15);
        assert!(matches!(
            parse_quantity("45deg", D::Velocity, false),
            Err(UnitError::WrongDimension { .. })
        ));
        assert_eq!(parse_quantity("5mm/s", D::Velocity, false), Ok(5e-3));
        assert_eq!(parse_quantity("5ms", D::Time, false), Ok(5e-3));
        assert_eq!(parse_quantity("-2", D::Angle, false), Ok(-2.0));
        assert_eq!(
            parse_quantity("5", D::Angle, true),
            Err(UnitError::UnitRequired { expected: D::Angle })
        );
        assert_eq!(parse_quantity("5", D::Count, true), Ok(5.0));
        assert_eq!(
            parse_quantity("nan", D::Mass, false),
            Err(UnitError::NotFinite)
        );
        assert_eq!(
            parse_quantity("kg", D::Mass, false),
            Err(UnitError::NotANumber)
        );
        assert!(parse_quantity("1e308mg", D::Mass, false).is_ok_and(|x| x.is_finite()));
        assert_eq!(parse_quantity("1e308", D::Mass, false), Ok(1e308));
        assert_eq!(
            parse_quantity("1e309", D::Mass, false),
            Err(UnitError::NotFinite)
        );
    }

    #[test]
    fn enumeration_codes_round_trip_and_keep_the_fmu_encoding() {
        fn check<E: Encoded + PartialEq + core::fmt::Debug>() {
            for v in E::VALUES {
                let e = E::from_code(v.code).unwrap();
                assert_eq!(e.code(), v.code);
                assert_eq!(e.value_name(), v.name);
                assert_eq!(E::from_name(v.name), Some(e));
            }
            assert_eq!(E::from_code(-1), None);
        }
        check::<Fidelity>();
        check::<SpanRule>();
        check::<HeaveControl>();
        check::<TrimKind>();
        check::<ControlChannel>();
        assert_eq!(Fidelity::Averaged.code(), 0);
        assert_eq!(Fidelity::TimeResolved.code(), 1);
        for c in [
            ControlChannel::Frequency,
            ControlChannel::StrokeAmplitude,
            ControlChannel::StrokePlaneAngle,
            ControlChannel::StrokeOffset,
        ] {
            assert_eq!(c.code() as usize, c.index());
        }
    }

    #[test]
    fn integration_bounds_follow_from_the_physics() {
        // (The RK4 limit against the modes is checked in tests/vocabulary_faces.rs.)
        // The time-resolved default step (1/40 wingbeat) is admissible.
        assert!(check_internal_step(Fidelity::TimeResolved, 1.0 / (40.0 * 218.0), 218.0).is_ok());
        assert!(check_internal_step(Fidelity::TimeResolved, 1.0 / (5.0 * 218.0), 218.0).is_err());
        assert!(check_internal_step(Fidelity::Averaged, 1e-3, 218.0).is_ok());
        assert!(check_internal_step(Fidelity::Averaged, 1e-7, 218.0).is_err());
        let beat_steps = 1.0 / (218.0 * MIN_INTERNAL_STEP_S);
        assert!((4000.0..5000.0).contains(&beat_steps));
    }

    #[test]
    fn periodic_trim_kind_is_refused_for_the_averaged_fidelity_naming_trim_kind() {
        use core::fmt::Write;
        let mut config = SimulationConfig::<f64>::drosophila();
        config.set(F::TrimKind, Value::Integer(1)).unwrap();
        assert_eq!(config.trim_kind, TrimKind::Periodic);
        let e = config.check_trim_kind().unwrap_err();
        assert_eq!(e.field(), F::TrimKind);
        let mut text: heapless::String<256> = heapless::String::new();
        write!(text, "{e}").unwrap();
        assert!(text.starts_with("trim_kind "), "{text}");
        assert!(text.contains("set fidelity = time_resolved"), "{text}");
        config.set(F::Fidelity, Value::Integer(1)).unwrap();
        assert_eq!(config.check_trim_kind(), Ok(()));
        assert_eq!(
            config.set(F::TrimKind, Value::Integer(2)),
            Err(FieldError::NotAnEnumValue(F::TrimKind, 2))
        );
        assert_eq!(config.trim_kind, TrimKind::Periodic);
    }
}
