//! Wing kinematics (docs/model.md §2; paper eq. 1 and §2.1–2.2).
//!
//! Stroke angle and rate, at wing phase `psi` (rad):
//!
//! ```text
//! phi      = phi_off - Phi cos(psi)           (positive sweeps forward)
//! dphi/dt  = 2 pi f Phi sin(psi)              (downstroke 0 < psi < pi moves forward)
//! eta      = pi/2 - (pi/2 - alpha_0) tanh(C_r sin(psi + delta_r)) / tanh(C_r)
//! ```
//!
//! Stroke-plane axes P are S pitched nose-down by `beta`:
//! `x_P = (cos b, 0, sin b)`, `z_P = (-sin b, 0, cos b)`, upward normal `n = -z_P`.
//! Span `e_s = sin(phi) x_P + cos(phi) y_P`, stroke tangent
//! `e_t = cos(phi) x_P - sin(phi) y_P`, chord `e_c = cos(eta) e_t + sin(eta) n`.

use crate::params::{ParamError, ParamField, WingPitch};
use crate::real::Real;

/// The four control inputs of the paper (§2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Controls<T> {
    /// Wingbeat frequency `f` (Hz).
    pub frequency_hz: T,
    /// Stroke half-amplitude `Phi` (rad).
    pub stroke_amplitude_rad: T,
    /// Stroke-plane angle `beta` (rad), positive lowers the front of the plane.
    pub stroke_plane_angle_rad: T,
    /// Mean stroke angle `phi_off` (rad), positive forward.
    pub stroke_offset_rad: T,
}

impl<T: Real> Controls<T> {
    /// Admissible controls: all finite, `f > 0`, `0 <= Phi <= pi/2`,
    /// `|beta| <= pi/2`, `|phi_off| <= pi/2`.
    pub fn validate(&self) -> Result<(), ParamError> {
        use ParamField as F;
        let half_pi = T::frac_pi_2();
        let checks = [
            (self.frequency_hz, F::Frequency),
            (self.stroke_amplitude_rad, F::StrokeAmplitude),
            (self.stroke_plane_angle_rad, F::StrokePlaneAngle),
            (self.stroke_offset_rad, F::StrokeOffset),
        ];
        for (value, field) in checks {
            if !value.is_finite() {
                return Err(ParamError::NotFinite(field));
            }
        }
        if self.frequency_hz <= T::zero() {
            return Err(ParamError::NotPositive(F::Frequency));
        }
        if self.stroke_amplitude_rad < T::zero() || self.stroke_amplitude_rad > half_pi {
            return Err(ParamError::OutOfRange(F::StrokeAmplitude));
        }
        if self.stroke_plane_angle_rad.abs() > half_pi {
            return Err(ParamError::OutOfRange(F::StrokePlaneAngle));
        }
        if self.stroke_offset_rad.abs() > half_pi {
            return Err(ParamError::OutOfRange(F::StrokeOffset));
        }
        Ok(())
    }

    /// Element-wise sum, for control increments.
    pub fn plus(&self, delta: &Controls<T>) -> Controls<T> {
        Controls {
            frequency_hz: self.frequency_hz + delta.frequency_hz,
            stroke_amplitude_rad: self.stroke_amplitude_rad + delta.stroke_amplitude_rad,
            stroke_plane_angle_rad: self.stroke_plane_angle_rad + delta.stroke_plane_angle_rad,
            stroke_offset_rad: self.stroke_offset_rad + delta.stroke_offset_rad,
        }
    }

    /// The controls as an array in the order `(f, Phi, beta, phi_off)`.
    pub fn to_array(&self) -> [T; 4] {
        [
            self.frequency_hz,
            self.stroke_amplitude_rad,
            self.stroke_plane_angle_rad,
            self.stroke_offset_rad,
        ]
    }

    /// Controls from an array in the order `(f, Phi, beta, phi_off)`.
    pub fn from_array(values: [T; 4]) -> Self {
        let [frequency_hz, stroke_amplitude_rad, stroke_plane_angle_rad, stroke_offset_rad] =
            values;
        Controls {
            frequency_hz,
            stroke_amplitude_rad,
            stroke_plane_angle_rad,
            stroke_offset_rad,
        }
    }
}

/// Wing angles at one phase, with the sines and cosines the aerodynamics use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingState<T> {
    /// Stroke angle `phi` (rad).
    pub stroke_angle_rad: T,
    /// Stroke rate `dphi/dt` (rad/s).
    pub stroke_rate_rad_s: T,
    /// Wing pitch `eta` (rad): angle of the chord above the stroke tangent.
    pub pitch_rad: T,
    /// `sin(phi)`.
    pub sin_stroke: T,
    /// `cos(phi)`.
    pub cos_stroke: T,
    /// `sin(eta)`.
    pub sin_pitch: T,
    /// `cos(eta)`.
    pub cos_pitch: T,
}

/// Stroke-plane orientation: `sin(beta)`, `cos(beta)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokePlane<T> {
    /// `sin(beta)`.
    pub sin: T,
    /// `cos(beta)`.
    pub cos: T,
}

impl<T: Real> StrokePlane<T> {
    /// The stroke plane for the angle `beta` (rad).
    pub fn new(stroke_plane_angle_rad: T) -> Self {
        // The hot-path kernel: libm's single-precision sine is a
        // double-precision routine on a Cortex-M4F (and large in flash).
        let (sin, cos) = sin_cos_mostly_small(stroke_plane_angle_rad);
        StrokePlane { sin, cos }
    }
}

/// The wing-pitch waveform with its per-parameter constants precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchWave<T> {
    /// `pi/2 - alpha_0` (rad).
    half_range_rad: T,
    /// `C_r` (-).
    shape: T,
    /// `1 / tanh(C_r)` (-).
    inverse_tanh_shape: T,
    /// `(sin delta_r, cos delta_r)`.
    phase_shift: (T, T),
}

impl<T: Real> PitchWave<T> {
    /// The waveform of `pitch` (validated: `C_r > 0`).
    pub fn new(pitch: &WingPitch<T>) -> Self {
        PitchWave {
            half_range_rad: T::frac_pi_2() - pitch.mid_stroke_angle_of_attack_rad,
            shape: pitch.rotation_shape,
            inverse_tanh_shape: T::one() / crate::fastmath::tanh(pitch.rotation_shape),
            phase_shift: crate::fastmath::sin_cos(pitch.rotation_phase_rad),
        }
    }

    /// `C_r sin(psi + delta_r)` (-) at a phase given by its `(sin psi, cos psi)`.
    #[inline(always)]
    fn shape_argument(&self, sin_phase: T, cos_phase: T) -> T {
        let (sin_d, cos_d) = self.phase_shift;
        let shifted = sin_phase * cos_d + cos_phase * sin_d; // sin(psi + delta_r)
        self.shape * shifted
    }

    /// `(pi/2 - eta)` (rad) for `tanh(C_r sin(psi + delta_r))`.
    #[inline(always)]
    fn tilt_of_tanh(&self, shape_tanh: T) -> T {
        self.half_range_rad * shape_tanh * self.inverse_tanh_shape
    }

    /// `(pi/2 - eta)` (rad) at a phase given by its `(sin psi, cos psi)`.
    #[inline(always)]
    fn tilt_from_vertical(&self, sin_phase: T, cos_phase: T) -> T {
        self.tilt_of_tanh(crate::fastmath::tanh(
            self.shape_argument(sin_phase, cos_phase),
        ))
    }

    /// Wing pitch `eta(psi)` (rad).
    pub fn pitch_angle(&self, phase_rad: T) -> T {
        let (s, c) = crate::fastmath::sin_cos(phase_rad);
        T::frac_pi_2() - self.tilt_from_vertical(s, c)
    }
}

/// The parts of the wing state at one phase that do not depend on the
/// controls: the phase's sine and cosine and the wing pitch (whose waveform
/// is fixed by the parameters). Computed once per phase node at model
/// construction, they leave a step only the stroke angle to evaluate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseKinematics<T> {
    /// `sin(psi)`.
    pub sin_phase: T,
    /// `cos(psi)`.
    pub cos_phase: T,
    /// Wing pitch `eta` (rad).
    pub pitch_rad: T,
    /// `sin(eta)`.
    pub sin_pitch: T,
    /// `cos(eta)`.
    pub cos_pitch: T,
}

impl<T: Real> PhaseKinematics<T> {
    /// The control-independent wing kinematics at phase `psi` (rad).
    #[inline]
    pub fn new(wave: &PitchWave<T>, phase_rad: T) -> Self {
        let (sin_phase, cos_phase) = crate::fastmath::sin_cos(phase_rad);
        Self::from_sin_cos(wave, sin_phase, cos_phase)
    }

    /// The same from `(sin psi, cos psi)`.
    #[inline(always)]
    pub fn from_sin_cos(wave: &PitchWave<T>, sin_phase: T, cos_phase: T) -> Self {
        let tilt = wave.tilt_from_vertical(sin_phase, cos_phase);
        // eta = pi/2 - tilt: sin(eta) = cos(tilt), cos(eta) = sin(tilt).
        let (sin_tilt, cos_tilt) = crate::fastmath::sin_cos(tilt);
        PhaseKinematics {
            sin_phase,
            cos_phase,
            pitch_rad: T::frac_pi_2() - tilt,
            sin_pitch: cos_tilt,
            cos_pitch: sin_tilt,
        }
    }

    /// The wing state at this phase for `controls`, with the stroke angle's
    /// `(sin, cos)` given (see [`StrokeKinematics`]).
    #[inline(always)]
    pub fn wing_state(&self, stroke: &StrokeKinematics<T>, sin_cos_stroke: (T, T)) -> WingState<T> {
        let (sin_stroke, cos_stroke) = sin_cos_stroke;
        WingState {
            stroke_angle_rad: stroke.angle_rad(self.cos_phase),
            stroke_rate_rad_s: stroke.rate_amplitude_rad_s * self.sin_phase,
            pitch_rad: self.pitch_rad,
            sin_stroke,
            cos_stroke,
            sin_pitch: self.sin_pitch,
            cos_pitch: self.cos_pitch,
        }
    }
}

/// [`PhaseKinematics`] with the intermediate values the kinematics of a
/// nearby phase can be derived from ([`PhaseKinematics::seeded`],
/// [`PhaseKinematics::near`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeededPhaseKinematics<T> {
    /// The kinematics.
    pub kinematics: PhaseKinematics<T>,
    /// `C_r sin(psi + delta_r)` (-).
    shape_argument: T,
    /// `tanh(C_r sin(psi + delta_r))` (-).
    shape_tanh: T,
    /// `pi/2 - eta` (rad).
    tilt_rad: T,
}

/// Taylor coefficients of `tanh(x)/x` in `x^2` (Abramowitz & Stegun 4.5.64,
/// `2^2n (2^2n - 1) B_2n / (2n)!`), for `|x| <= 0.2`: `f32` takes the first
/// 5 (first omitted term below 2e-10), `f64` all 10 (below 1e-18).
#[allow(clippy::excessive_precision)]
const TANH_SERIES: [f64; 10] = [
    1.0,
    -0.333_333_333_333_333_33,
    0.133_333_333_333_333_33,
    -0.053_968_253_968_253_968,
    0.021_869_488_536_155_203,
    -0.008_863_235_529_902_197,
    0.003_592_128_036_572_481,
    -0.001_455_834_387_051_318_3,
    0.000_590_027_440_945_586,
    -0.000_239_129_114_243_552_48,
];

/// Largest `|x|` of [`TANH_SERIES`].
const TANH_SERIES_RANGE: f64 = 0.2;

/// `tanh(x)` for `|x| <= 0.2` by [`TANH_SERIES`].
#[inline(always)]
fn tanh_small<T: Real>(x: T) -> T {
    let terms = if T::eps().to_f64() < 1e-10 { 10 } else { 5 };
    let x2 = x * x;
    let mut sum = T::zero();
    for coefficient in TANH_SERIES.iter().take(terms).rev() {
        sum = sum * x2 + T::of(*coefficient);
    }
    x * sum
}

/// [`crate::fastmath::sin_cos`] out of line: one copy for the many calls
/// of a time-resolved step and the fallbacks of [`sin_cos_near`] (flash).
#[inline(never)]
pub(crate) fn sin_cos_outlined<T: Real>(x: T) -> (T, T) {
    crate::fastmath::sin_cos(x)
}

/// [`crate::fastmath::sin_cos`] to the bit, without its call and quadrant
/// reduction for `|x| <= 0.75` rad: there the nearest quarter turn is 0 and
/// the reduced argument is `x` itself, which its kernel takes inline
/// (attitudes, stroke-plane angles and half phase advances are mostly
/// that small). Otherwise [`sin_cos_outlined`].
#[inline(always)]
pub(crate) fn sin_cos_mostly_small<T: Real>(x: T) -> (T, T) {
    if x.abs() <= T::of(SMALL_ANGLE_RAD) {
        crate::fastmath::sin_cos_small(x)
    } else {
        sin_cos_outlined(x)
    }
}

/// Largest `|x|` (rad) [`sin_cos_mostly_small`] takes inline: `x 2/pi`
/// stays below 1/2 (0.4775), so its nearest integer is 0.
const SMALL_ANGLE_RAD: f64 = 0.75;

/// `(sin x, cos x)` from those of a nearby `base` (rad) by angle addition,
/// the difference by the short series when it is within 0.3 rad (else
/// directly): within a few roundings of [`crate::fastmath::sin_cos`]
/// (tested: 4e-7 absolute in `f32`, 4e-16 in `f64`, against `libm`).
#[inline(always)]
pub(crate) fn sin_cos_near<T: Real>(base_rad: T, sin_cos_base: (T, T), x: T) -> (T, T) {
    let delta = x - base_rad;
    if !(delta.abs() <= T::of(0.3)) {
        return sin_cos_outlined(x);
    }
    let (sin_base, cos_base) = sin_cos_base;
    let (sin_delta, cos_delta) = crate::fastmath::sin_cos_short(delta);
    (
        sin_base * cos_delta + cos_base * sin_delta,
        cos_base * cos_delta - sin_base * sin_delta,
    )
}

impl<T: Real> PhaseKinematics<T> {
    /// [`Self::from_sin_cos`] with its intermediate values (the same bits).
    #[inline(always)]
    pub fn seeded(wave: &PitchWave<T>, sin_phase: T, cos_phase: T) -> SeededPhaseKinematics<T> {
        let shape_argument = wave.shape_argument(sin_phase, cos_phase);
        let shape_tanh = crate::fastmath::tanh(shape_argument);
        let tilt_rad = wave.tilt_of_tanh(shape_tanh);
        Self::with_tilt(
            sin_phase,
            cos_phase,
            shape_argument,
            shape_tanh,
            tilt_rad,
            sin_cos_mostly_small(tilt_rad),
        )
    }

    /// The kinematics at a phase `(sin psi, cos psi)` near that of `base`,
    /// derived from it: `tanh(a)` from `tanh(a_0)` by `tanh(a_0 + b) =
    /// (tanh a_0 + tanh b) / (1 + tanh a_0 tanh b)` with `tanh b` by its
    /// series when `|b| <= 0.2`, and the tilt's sine and cosine by angle
    /// addition when within 0.3 rad of the base's (each else directly).
    /// Within a few roundings of [`Self::seeded`] (tested: 1e-6 `f32`,
    /// 2e-15 `f64`, in the angles' sines and cosines).
    #[inline(always)]
    pub fn near(
        wave: &PitchWave<T>,
        base: &SeededPhaseKinematics<T>,
        sin_phase: T,
        cos_phase: T,
    ) -> SeededPhaseKinematics<T> {
        let shape_argument = wave.shape_argument(sin_phase, cos_phase);
        let step = shape_argument - base.shape_argument;
        let shape_tanh = if step.abs() <= T::of(TANH_SERIES_RANGE) {
            let tanh_step = tanh_small(step);
            (base.shape_tanh + tanh_step) / (T::one() + base.shape_tanh * tanh_step)
        } else {
            crate::fastmath::tanh(shape_argument)
        };
        let tilt_rad = wave.tilt_of_tanh(shape_tanh);
        // sin(tilt) = cos(eta), cos(tilt) = sin(eta).
        let base_sin_cos = (base.kinematics.cos_pitch, base.kinematics.sin_pitch);
        let sin_cos_tilt = sin_cos_near(base.tilt_rad, base_sin_cos, tilt_rad);
        Self::with_tilt(
            sin_phase,
            cos_phase,
            shape_argument,
            shape_tanh,
            tilt_rad,
            sin_cos_tilt,
        )
    }

    #[inline(always)]
    fn with_tilt(
        sin_phase: T,
        cos_phase: T,
        shape_argument: T,
        shape_tanh: T,
        tilt_rad: T,
        (sin_tilt, cos_tilt): (T, T),
    ) -> SeededPhaseKinematics<T> {
        SeededPhaseKinematics {
            kinematics: PhaseKinematics {
                sin_phase,
                cos_phase,
                pitch_rad: T::frac_pi_2() - tilt_rad,
                sin_pitch: cos_tilt,
                cos_pitch: sin_tilt,
            },
            shape_argument,
            shape_tanh,
            tilt_rad,
        }
    }
}

/// The stroke angle's dependence on the controls, for many phases:
/// `phi = phi_off - Phi cos(psi)`, `dphi/dt = 2 pi f Phi sin(psi)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeKinematics<T> {
    /// `phi_off` (rad).
    pub offset_rad: T,
    /// `Phi` (rad).
    pub amplitude_rad: T,
    /// `2 pi f Phi` (rad/s).
    pub rate_amplitude_rad_s: T,
}

impl<T: Real> StrokeKinematics<T> {
    /// From the controls.
    #[inline(always)]
    pub fn new(controls: &Controls<T>) -> Self {
        StrokeKinematics {
            offset_rad: controls.stroke_offset_rad,
            amplitude_rad: controls.stroke_amplitude_rad,
            rate_amplitude_rad_s: T::two_pi()
                * controls.frequency_hz
                * controls.stroke_amplitude_rad,
        }
    }

    /// Stroke angle `phi` (rad) at a phase of cosine `cos_phase`.
    #[inline(always)]
    pub fn angle_rad(&self, cos_phase: T) -> T {
        self.offset_rad - self.amplitude_rad * cos_phase
    }

    /// `(sin phi, cos phi)` at a phase of cosine `cos_phase`.
    #[inline(always)]
    pub fn sin_cos(&self, cos_phase: T) -> (T, T) {
        crate::fastmath::sin_cos(self.angle_rad(cos_phase))
    }
}

/// The wing's stroke and pitch angles at phase `psi` (rad) for `controls`.
#[inline]
pub fn wing_state<T: Real>(
    controls: &Controls<T>,
    wave: &PitchWave<T>,
    phase_rad: T,
) -> WingState<T> {
    let phase = PhaseKinematics::new(wave, phase_rad);
    let stroke = StrokeKinematics::new(controls);
    phase.wing_state(&stroke, stroke.sin_cos(phase.cos_phase))
}

/// Wing pitch `eta(psi)` (rad) of the Berman-Wang-type waveform.
pub fn wing_pitch_angle<T: Real>(pitch: &WingPitch<T>, phase_rad: T) -> T {
    PitchWave::new(pitch).pitch_angle(phase_rad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    fn mostly_small_is_sin_cos<T: Real>() {
        let same = |x: T| {
            let (a, b) = (sin_cos_mostly_small(x), crate::fastmath::sin_cos(x));
            a.0.to_f64().to_bits() == b.0.to_f64().to_bits()
                && a.1.to_f64().to_bits() == b.1.to_f64().to_bits()
        };
        // Both sides of the inline range, its ends, and signed zeros.
        for i in -20_000..=20_000 {
            let x = T::of(f64::from(i) * 1e-4);
            assert!(same(x), "{:e}", x.to_f64());
        }
        for x in [0.75, -0.75, 0.749_999_9, 0.750_000_1, 0.0, -0.0, 1e-30, 3.0] {
            assert!(same(T::of(x)), "{x:e}");
        }
    }

    #[test]
    fn sin_cos_mostly_small_is_sin_cos_to_the_bit() {
        mostly_small_is_sin_cos::<f32>();
        mostly_small_is_sin_cos::<f64>();
    }

    /// The largest error of the derived kinematics (two derivations in a
    /// row, as a time-resolved step takes them) against `libm`, over
    /// phases and advances of 10 to 400 steps per wingbeat, for waveforms of
    /// the presets' shapes and beyond.
    fn worst_near_error<T: Real>() -> f64 {
        let mut worst = 0.0f64;
        for shape in [0.5, 2.4, 3.17193, 6.0] {
            let mut pitch = Params::<T>::drosophila().wing_pitch;
            pitch.rotation_shape = T::of(shape);
            pitch.rotation_phase_rad = T::of(0.2);
            let wave = PitchWave::new(&pitch);
            let exact = |psi: f64| {
                let half_range =
                    core::f64::consts::FRAC_PI_2 - pitch.mid_stroke_angle_of_attack_rad.to_f64();
                let shape = pitch.rotation_shape.to_f64();
                let shift = pitch.rotation_phase_rad.to_f64();
                let tilt =
                    half_range * libm::tanh(shape * libm::sin(psi + shift)) / libm::tanh(shape);
                (libm::cos(tilt), libm::sin(tilt))
            };
            for steps in [10.0, 40.0, 400.0] {
                let half = core::f64::consts::PI / steps;
                for i in 0..2000 {
                    let psi = 6.3 * f64::from(i) / 2000.0;
                    let (s0, c0) = crate::fastmath::sin_cos(T::of(psi));
                    let base = PhaseKinematics::seeded(&wave, s0, c0);
                    let (s1, c1) = crate::fastmath::sin_cos(T::of(psi + half));
                    let middle = PhaseKinematics::near(&wave, &base, s1, c1);
                    let (s2, c2) = crate::fastmath::sin_cos(T::of(psi + 2.0 * half));
                    let end = PhaseKinematics::near(&wave, &middle, s2, c2);
                    for (k, at) in [(&middle, psi + half), (&end, psi + 2.0 * half)] {
                        // The phase's own rounding in T moves the exact value.
                        let at = T::of(at).to_f64();
                        let (sin_eta, cos_eta) = exact(at);
                        worst = worst
                            .max((k.kinematics.sin_pitch.to_f64() - sin_eta).abs())
                            .max((k.kinematics.cos_pitch.to_f64() - cos_eta).abs());
                    }
                }
            }
        }
        worst
    }

    #[test]
    fn derived_phase_kinematics_are_within_the_stated_bound() {
        let worst32 = worst_near_error::<f32>();
        let worst64 = worst_near_error::<f64>();
        assert!(worst32 < 1e-6, "f32 {worst32:e}");
        assert!(worst64 < 2e-15, "f64 {worst64:e}");
    }

    #[test]
    fn seeded_kinematics_are_those_of_from_sin_cos() {
        let wave = PitchWave::new(&Params::<f64>::drosophila().wing_pitch);
        for i in 0..100 {
            let (s, c) = crate::fastmath::sin_cos(0.063 * f64::from(i));
            assert_eq!(
                PhaseKinematics::seeded(&wave, s, c).kinematics,
                PhaseKinematics::from_sin_cos(&wave, s, c)
            );
        }
    }

    #[test]
    fn the_tanh_series_matches_libm() {
        for i in -200..=200 {
            let x = 0.2 * f64::from(i) / 200.0;
            assert!((tanh_small(x) - libm::tanh(x)).abs() < 4e-17, "{x}");
            let x32 = x as f32;
            let exact = libm::tanh(f64::from(x32));
            assert!((f64::from(tanh_small(x32)) - exact).abs() < 6e-8, "{x}");
        }
    }
}
