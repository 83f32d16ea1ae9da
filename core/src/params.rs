//! Parameters: morphology, environment, wing-pitch waveform, nominal controls
//! and model options, with the *Drosophila melanogaster* preset of docs/model.md §9
//! as the default, and their validation.
//!
//! Validation rejects what would compute garbage: NaN or infinity anywhere,
//! non-positive mass, inertia, lengths, area, density or gravity, radii of
//! moments of area that no wing has (`0 < r1 < r2 < sqrt(r1) < 1`, the range in
//! which Ellington's beta chord distribution exists), a stroke amplitude
//! outside `(0, pi/2]`, and span or phase rules outside their supported sizes.

use crate::kinematics::Controls;
use crate::quadrature::MAX_NODES;
use crate::real::Real;
use crate::vocabulary::Value;

/// A parameter set of the core (docs/model.md §9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Preset {
    /// *Drosophila melanogaster* ([`Params::drosophila`]), the default.
    #[default]
    Drosophila,
    /// *Bombus terrestris* BB01 ([`Params::bumblebee`]).
    Bumblebee,
    /// A RoboBee-class microrobot ([`Params::robobee`]).
    Robobee,
}

impl Preset {
    /// Every preset, in code order.
    pub const ALL: [Preset; 3] = [Preset::Drosophila, Preset::Bumblebee, Preset::Robobee];
}

/// The rotation shape `C_r` whose peak pitch rate equals that of a `1 - cos`
/// rotation lasting 20 % of the period: `C_r / tanh(C_r) = 4 / (0.4 pi)`.
pub const ROTATION_SHAPE_20_PERCENT: f64 = 3.171_93;

/// `r1` of Ellington's (1984) relation `r2 = 0.929 r1^0.732` (-).
pub fn ellington_r1(r2: f64) -> f64 {
    libm::pow(r2 / 0.929, 1.0 / 0.732)
}

/// Wing and body shape of the insect (one wing; the other is its mirror image).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Morphology<T> {
    /// Body mass `m` (kg).
    pub mass_kg: T,
    /// Pitch moment of inertia about the CG `I_yy` (kg m^2).
    pub pitch_inertia_kg_m2: T,
    /// Wing length `R`, hinge to tip (m).
    pub wing_length_m: T,
    /// Area of one wing `S_w` (m^2).
    pub wing_area_m2: T,
    /// Nondimensional radius of the first moment of wing area `r1` (-).
    pub r1: T,
    /// Nondimensional radius of the second moment of wing area `r2` (-):
    /// `r2^2 = ∫ c_hat r_hat^2 dr_hat`.
    pub r2: T,
    /// Where the wing hinge sits relative to the CG.
    pub hinge: Hinge<T>,
}

/// Placement of the wing hinge in stability axes S (origin at the CG).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hinge<T> {
    /// On the body's long axis, `distance_m` ahead of the CG, the axis raised
    /// `body_angle_rad` (`xi`) above `x_S`: `x_h = l_h cos xi`, `z_h = -l_h sin xi`.
    BodyAxis {
        /// Hinge distance from the CG along the long axis `l_h` (m).
        distance_m: T,
        /// Body angle `xi` (rad), long axis above `x_S`.
        body_angle_rad: T,
    },
    /// At an explicit point `(x_h, z_h)` in S (m; `z` down), with the body
    /// angle still used for reporting `xi + theta`.
    At {
        /// Forward hinge position `x_h` (m).
        x_m: T,
        /// Downward hinge position `z_h` (m).
        z_m: T,
        /// Body angle `xi` (rad), for reporting only.
        body_angle_rad: T,
    },
}

impl<T: Real> Hinge<T> {
    /// Hinge position `(x_h, z_h)` in S (m).
    pub fn position_m(&self) -> (T, T) {
        match *self {
            Hinge::BodyAxis {
                distance_m,
                body_angle_rad,
            } => {
                let (sin, cos) = crate::fastmath::sin_cos(body_angle_rad);
                (distance_m * cos, -distance_m * sin)
            }
            Hinge::At { x_m, z_m, .. } => (x_m, z_m),
        }
    }

    /// Body angle `xi` (rad).
    pub fn body_angle_rad(&self) -> T {
        match *self {
            Hinge::BodyAxis { body_angle_rad, .. } | Hinge::At { body_angle_rad, .. } => {
                body_angle_rad
            }
        }
    }
}

/// The air and gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment<T> {
    /// Air density `rho` (kg/m^3).
    pub air_density_kg_m3: T,
    /// Gravitational acceleration `g` (m/s^2).
    pub gravity_m_s2: T,
}

/// Shape of the wing-pitch waveform (docs/model.md §2):
/// `eta = pi/2 - (pi/2 - alpha_0) tanh(C_r sin(psi + delta_r)) / tanh(C_r)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingPitch<T> {
    /// Mid-stroke geometric angle of attack `alpha_0` (rad).
    pub mid_stroke_angle_of_attack_rad: T,
    /// Rotation shape `C_r` (-): near 0 a sinusoid, large a square wave.
    pub rotation_shape: T,
    /// Rotation phase `delta_r` (rad): 0 symmetric, positive advanced.
    pub rotation_phase_rad: T,
}

/// How the force is integrated along the span (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpanModel {
    /// One station at `r = r2 R` carrying the whole wing area (the paper's eq. 2).
    Lumped,
    /// Blade elements at the nodes of a Gauss rule.
    BladeElement {
        /// Number of span stations (1 ..= [`MAX_SPAN_STATIONS`]).
        stations: u8,
        /// Which Gauss rule places the stations.
        rule: SpanRule,
    },
}

/// The Gauss rule used over the span in blade-element mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpanRule {
    /// Gauss-Jacobi nodes matched to the beta chord distribution: the chord is
    /// the weight function, so the hover force and moment (polynomials in `r`)
    /// are integrated exactly with 2 or more stations.
    GaussJacobi,
    /// Gauss-Legendre nodes with the chord evaluated at them: converges slowly
    /// because the beta chord has singular derivatives at both ends (about
    /// 1e-3 of the force at 8 stations).
    GaussLegendre,
}

/// How the stroke average over wing phase is computed (docs/model.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhaseRule {
    /// Gauss-Legendre on each half-stroke, split at stroke reversal
    /// (`psi = 0, pi`), where the integrand has its kinks.
    HalfStrokeGauss {
        /// Points per half-stroke (1 ..= [`MAX_PHASE_POINTS_PER_HALF`]).
        points_per_half: u8,
    },
    /// The uniform (rectangle = trapezoid on a periodic function) rule with
    /// `points` equally spaced phases; the reference rule uses 4096.
    Uniform {
        /// Number of phase points (1 ..= 65535).
        points: u16,
    },
}

impl PhaseRule {
    /// Analysis default: averaged forces within 1e-6 of `m g` (and the moment
    /// within 1e-6 `m g R`) of the 4096-point uniform rule, in hover and in a
    /// perturbed state (tested).
    pub const ANALYSIS: PhaseRule = PhaseRule::HalfStrokeGauss {
        points_per_half: 16,
    };
    /// Firmware setting: within 1e-4 of `m g` (and `m g R`) (tested; 7e-6
    /// in hover, 2e-5 at 0.2 m/s and 20 rad/s).
    pub const FIRMWARE: PhaseRule = PhaseRule::HalfStrokeGauss {
        points_per_half: 10,
    };
    /// The reference rule of docs/model.md §4: 4096 uniform points.
    pub const REFERENCE: PhaseRule = PhaseRule::Uniform { points: 4096 };
}

/// The air the wings' own wake drives through the stroke-plane disk
/// (docs/model.md §3, induced inflow). Off by default: the paper's model has
/// no wake.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InducedInflow {
    /// No induced velocity: the wings work in still air (the paper's model).
    #[default]
    None,
    /// A uniform momentum-theory downwash over the stroke-plane disk, in
    /// balance with the wingbeat-mean thrust at the current state.
    Uniform,
    /// The uniform downwash plus the fore-aft gradient of a skewed wake in
    /// edgewise motion (Pitt & Peters 1981): more downwash at the rear of the
    /// disk when the body moves forward through the air.
    Skewed,
}

/// Model switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelOptions {
    /// Span integration (default: blade elements, 8 Gauss-Jacobi stations).
    pub span: SpanModel,
    /// Stroke-average rule (default: [`PhaseRule::ANALYSIS`]).
    pub phase: PhaseRule,
    /// Induced inflow (default: none, the paper's model).
    pub inflow: InducedInflow,
}

/// The largest number of blade-element stations.
pub const MAX_SPAN_STATIONS: usize = 16;
/// The largest number of Gauss points per half-stroke.
pub const MAX_PHASE_POINTS_PER_HALF: usize = 32;

impl ModelOptions {
    /// The firmware preset: 3 Gauss-Jacobi span stations (exact in hover,
    /// where the integrand is a polynomial in `r`) and
    /// [`PhaseRule::FIRMWARE`]; averaged forces within 1e-4 of `m g` (and
    /// `m g R`) of the converged integral (16 stations, 4096 phases) up to
    /// 0.2 m/s and 20 rad/s (tested; 4e-5 measured there, 1.2e-5 at 0.05 m/s).
    pub const FIRMWARE: ModelOptions = ModelOptions {
        span: SpanModel::BladeElement {
            stations: 3,
            rule: SpanRule::GaussJacobi,
        },
        phase: PhaseRule::FIRMWARE,
        inflow: InducedInflow::None,
    };
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            span: SpanModel::BladeElement {
                stations: 8,
                rule: SpanRule::GaussJacobi,
            },
            phase: PhaseRule::ANALYSIS,
            inflow: InducedInflow::None,
        }
    }
}

/// The Drosophila preset's first moment of wing area `r1` (-): Ellington's
/// (1984) r2-r1 relation.
pub const DROSOPHILA_R1: f64 = 0.501;
/// The Drosophila preset's radius of gyration of wing area `r2` (-): Cheng
/// et al. 2009, `r2^2 = 0.313` (`0.5595^2 = 0.31304`).
pub const DROSOPHILA_R2: f64 = 0.5595;

/// Everything that defines one insect and one model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<T> {
    /// Body and wing shape.
    pub morphology: Morphology<T>,
    /// Air and gravity.
    pub environment: Environment<T>,
    /// Wing-pitch waveform.
    pub wing_pitch: WingPitch<T>,
    /// Nominal controls `f, Phi, beta, phi_off`: the starting point of trim.
    pub nominal_controls: Controls<T>,
    /// Fidelity switches.
    pub options: ModelOptions,
}

impl<T: Real> Params<T> {
    /// *Drosophila melanogaster* in hover (docs/model.md §9); every number's source
    /// is beside it.
    pub fn drosophila() -> Self {
        let deg = |d: f64| T::of(d.to_radians());
        Params {
            morphology: Morphology {
                // Fry et al. 2005; Canton S 1.10 ± 0.15 mg.
                mass_kg: T::of(1.0e-6),
                // Cheng & Deng 2011.
                pitch_inertia_kg_m2: T::of(5.06e-13),
                // 2.41 ± 0.16 mm, Canton S (Fry et al. 2005).
                wing_length_m: T::of(2.41e-3),
                // 2.00 ± 0.13 mm^2, Canton S (Fry et al. 2005).
                wing_area_m2: T::of(2.00e-6),
                r1: T::of(DROSOPHILA_R1),
                r2: T::of(DROSOPHILA_R2),
                hinge: Hinge::BodyAxis {
                    // Ristroph et al. 2013: 0.30–0.35 mm.
                    distance_m: T::of(0.3e-3),
                    // Fry et al. 2005: body angle 45 deg.
                    body_angle_rad: deg(45.0),
                },
            },
            environment: Environment {
                // Standard sea-level air.
                air_density_kg_m3: T::of(1.225),
                gravity_m_s2: T::of(9.81),
            },
            wing_pitch: WingPitch {
                // Sun & Tang 2002; Wu & Sun 2004.
                mid_stroke_angle_of_attack_rad: deg(40.0),
                // Berman-Wang wing-pitch shape.
                rotation_shape: T::of(2.4),
                rotation_phase_rad: T::zero(),
            },
            nominal_controls: Controls {
                // Fry et al. 2003.
                frequency_hz: T::of(218.0),
                // 150 deg peak to peak; trim adjusts it.
                stroke_amplitude_rad: deg(75.0),
                // Fry et al. 2005: horizontal (45 deg to the body).
                stroke_plane_angle_rad: T::zero(),
                stroke_offset_rad: T::zero(),
            },
            options: ModelOptions::default(),
        }
    }

    /// The bumble bee *Bombus terrestris* BB01 of Dudley & Ellington (1990),
    /// as Sun & Xiong (2005) flew it in CFD (docs/model.md §9). Numbers that
    /// the project could not confirm from the sources are marked so beside
    /// them.
    pub fn bumblebee() -> Self {
        let deg = |d: f64| T::of(d.to_radians());
        let wing_length_m = 13.2e-3;
        // Hinge 0.30 R ahead of the centre of mass along the long axis and
        // 0.23 R dorsal of it (unconfirmed), turned into S by the body angle.
        let body_angle = 57.5_f64.to_radians();
        let (along, dorsal) = (0.30 * wing_length_m, 0.23 * wing_length_m);
        let (sin_xi, cos_xi) = (libm::sin(body_angle), libm::cos(body_angle));
        let hinge_x_m = along * cos_xi - dorsal * sin_xi;
        let hinge_z_m = -(along * sin_xi + dorsal * cos_xi);
        Params {
            morphology: Morphology {
                // Dudley & Ellington 1990, BB01: 175 mg (unconfirmed: not read
                // from the paper's table).
                mass_kg: T::of(175e-6),
                // Fitted, not measured (unconfirmed).
                pitch_inertia_kg_m2: T::of(2.2e-9),
                // Dudley & Ellington 1990, BB01: 13.2 mm (unconfirmed).
                wing_length_m: T::of(wing_length_m),
                // Dudley & Ellington 1990, BB01: 52.9 mm^2 (unconfirmed).
                wing_area_m2: T::of(52.9e-6),
                // Ellington's (1984) relation r2 = 0.929 r1^0.732 for r2 = 0.55.
                r1: T::of(ellington_r1(0.55)),
                // Dudley & Ellington 1990: r2 = 0.55 (unconfirmed).
                r2: T::of(0.55),
                hinge: Hinge::At {
                    x_m: T::of(hinge_x_m),
                    z_m: T::of(hinge_z_m),
                    // Sun & Xiong 2005 (from Dudley & Ellington 1990):
                    // 57.5 deg (unconfirmed).
                    body_angle_rad: T::of(body_angle),
                },
            },
            environment: Environment {
                air_density_kg_m3: T::of(1.225),
                gravity_m_s2: T::of(9.81),
            },
            wing_pitch: WingPitch {
                // Not from the sources: Sun & Xiong trim this angle and its
                // value was not read. 25 deg lies mid-range of 20-30 deg, where
                // all eight figures of their CFD lie within 1.5x with the
                // skewed inflow (docs/analysis.md; at the fruit fly's 40 deg
                // X_u+ is 2.4x off).
                mid_stroke_angle_of_attack_rad: deg(25.0),
                // Rotation over 20 % of the period at each reversal (Sun &
                // Xiong 2005, unconfirmed): C_r / tanh(C_r) = 4 / (0.2 * 2 pi)
                // matches the peak pitch rate of their 1 - cos rotation.
                rotation_shape: T::of(ROTATION_SHAPE_20_PERCENT),
                rotation_phase_rad: T::zero(),
            },
            nominal_controls: Controls {
                // Sun & Xiong 2005: wingbeat period 6.4 ms (confirmed); 155 Hz.
                frequency_hz: T::of(155.0),
                // Dudley & Ellington 1990: 116 deg peak to peak
                // (unconfirmed); trim adjusts it.
                stroke_amplitude_rad: deg(58.0),
                // Horizontal: trim's starting point.
                stroke_plane_angle_rad: T::zero(),
                stroke_offset_rad: T::zero(),
            },
            options: ModelOptions::default(),
        }
    }

    /// A flapping-wing microrobot of the RoboBee class (Ma, Chirarattananon,
    /// Fuller & Wood 2013): an upright airframe under a horizontal stroke
    /// plane (docs/model.md §9). Numbers that the project could not confirm
    /// from the sources are marked so beside them.
    pub fn robobee() -> Self {
        let deg = |d: f64| T::of(d.to_radians());
        Params {
            morphology: Morphology {
                // Ma et al. 2013: 80 mg (confirmed).
                mass_kg: T::of(80e-6),
                // Estimate for an 80 mg, 15 mm-tall airframe (unconfirmed).
                pitch_inertia_kg_m2: T::of(1.4e-9),
                // Ma et al. 2013: 3 cm wingspan (confirmed), so about 15 mm
                // per wing (unconfirmed).
                wing_length_m: T::of(15e-3),
                // About 54 mm^2 per wing (unconfirmed).
                wing_area_m2: T::of(54e-6),
                // Ellington's (1984) relation for an assumed r2 = 0.55.
                r1: T::of(ellington_r1(0.55)),
                // Assumed, as an insect wing (unconfirmed).
                r2: T::of(0.55),
                hinge: Hinge::BodyAxis {
                    // Wings above the centre of mass on the upright airframe
                    // (estimate, unconfirmed).
                    distance_m: T::of(5e-3),
                    // Upright airframe.
                    body_angle_rad: deg(90.0),
                },
            },
            environment: Environment {
                air_density_kg_m3: T::of(1.225),
                gravity_m_s2: T::of(9.81),
            },
            wing_pitch: WingPitch {
                // Passive wing pitch; as the fruit fly (unconfirmed).
                mid_stroke_angle_of_attack_rad: deg(40.0),
                rotation_shape: T::of(2.4),
                rotation_phase_rad: T::zero(),
            },
            nominal_controls: Controls {
                // Ma et al. 2013: 120 Hz (confirmed).
                frequency_hz: T::of(120.0),
                // About 110 deg peak to peak (unconfirmed); trim adjusts it.
                stroke_amplitude_rad: deg(55.0),
                stroke_plane_angle_rad: T::zero(),
                stroke_offset_rad: T::zero(),
            },
            options: ModelOptions::default(),
        }
    }

    /// The parameters of `preset`.
    pub fn preset(preset: Preset) -> Self {
        match preset {
            Preset::Drosophila => Self::drosophila(),
            Preset::Bumblebee => Self::bumblebee(),
            Preset::Robobee => Self::robobee(),
        }
    }

    /// Checks every number against its range in the vocabulary
    /// ([`crate::vocabulary::FIELDS`]), then the relations between them (see
    /// the module doc).
    pub fn validate(&self) -> Result<(), ParamError> {
        use ParamField as F;
        let fields = [
            F::Mass,
            F::PitchInertia,
            F::WingLength,
            F::WingArea,
            F::R1,
            F::R2,
            F::AirDensity,
            F::Gravity,
            F::MidStrokeAngleOfAttack,
            F::RotationShape,
            F::RotationPhase,
            F::Frequency,
            F::StrokeAmplitude,
            F::StrokePlaneAngle,
            F::StrokeOffset,
        ];
        for field in fields {
            in_range(self.get(field), field)?;
        }
        match self.morphology.hinge {
            Hinge::BodyAxis { .. } => {
                in_range(self.get(F::HingeDistance), F::HingeDistance)?;
            }
            Hinge::At { .. } => {
                in_range(self.get(F::HingeX), F::HingeX)?;
                in_range(self.get(F::HingeZ), F::HingeZ)?;
            }
        }
        in_range(self.get(F::BodyAngle), F::BodyAngle)?;
        // The beta chord exists for 0 < r1 < r2 < sqrt(r1) (p, q > 0).
        let m = &self.morphology;
        if !(m.r2 > m.r1) || !(m.r2 * m.r2 < m.r1) {
            return Err(ParamError::MomentRadii);
        }
        self.nominal_controls.validate()?;
        self.options.validate()
    }
}

/// Checks a parameter's value against its descriptor's range: `NotFinite`,
/// `NotPositive` (a range `(0, max]` and a value `<= 0`, for magnitudes: an
/// angle is `OutOfRange`) or `OutOfRange`.
// Set-up code called for every parameter: one out-of-line copy.
#[inline(never)]
fn in_range(value: Option<Value>, field: ParamField) -> Result<(), ParamError> {
    let range = field.range();
    let x = value.map_or(f64::NAN, Value::as_f64);
    if !x.is_finite() {
        return Err(ParamError::NotFinite(field));
    }
    if range.contains(x) {
        return Ok(());
    }
    let magnitude = field.dimension() != crate::vocabulary::Dimension::Angle;
    if magnitude && range.min == 0.0 && range.min_exclusive && x <= 0.0 {
        Err(ParamError::NotPositive(field))
    } else {
        Err(ParamError::OutOfRange(field))
    }
}

impl Default for Params<f64> {
    fn default() -> Self {
        Self::drosophila()
    }
}

impl Default for Params<f32> {
    fn default() -> Self {
        Self::drosophila()
    }
}

impl ModelOptions {
    /// Checks the rule sizes.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let SpanModel::BladeElement { stations, .. } = self.span {
            if stations == 0 || usize::from(stations) > MAX_SPAN_STATIONS {
                return Err(ParamError::OutOfRange(ParamField::SpanStations));
            }
        }
        match self.phase {
            PhaseRule::HalfStrokeGauss { points_per_half } => {
                if points_per_half == 0
                    || usize::from(points_per_half) > MAX_PHASE_POINTS_PER_HALF
                    || usize::from(points_per_half) > MAX_NODES
                {
                    return Err(ParamError::OutOfRange(ParamField::PhasePoints));
                }
            }
            PhaseRule::Uniform { points } => {
                if points == 0 {
                    return Err(ParamError::OutOfRange(ParamField::PhasePoints));
                }
            }
        }
        Ok(())
    }
}

/// Names a parameter or control in an error: the vocabulary's id, whose
/// `Display` (and [`crate::vocabulary::FieldId::name`]) is the canonical name a
/// user can type.
pub use crate::vocabulary::FieldId as ParamField;

/// Why a parameter set was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamError {
    /// NaN or infinite.
    NotFinite(ParamField),
    /// Zero or negative where only positive values make sense.
    NotPositive(ParamField),
    /// Outside its admissible range (see the module doc).
    OutOfRange(ParamField),
    /// `r1`, `r2` admit no beta chord distribution: need `0 < r1 < r2 < sqrt(r1)`.
    MomentRadii,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ParamError::NotFinite(p) => write!(f, "parameter {p} is NaN or infinite"),
            ParamError::NotPositive(p) => write!(f, "parameter {p} must be positive"),
            ParamError::OutOfRange(p) => {
                write!(f, "parameter {p} is out of range {}", p.range())?;
                match p.dimension().unit() {
                    Some(u) if u != "1" => write!(f, " {u}"),
                    _ => Ok(()),
                }
            }
            ParamError::MomentRadii => {
                write!(f, "r1 and r2 must satisfy 0 < r1 < r2 < sqrt(r1)")
            }
        }
    }
}
