//! Hover trim of the averaged model (docs/model.md §6).
//!
//! At hover (`u = w = q = theta = 0`) solve
//!
//! ```text
//! X_bar = 0,   Z_bar + m g = 0,   M_bar = 0
//! ```
//!
//! for `phi_off`, `beta` and one heave control (`Phi` by default, or `f`).
//! Newton's method on the residuals scaled by `m g` (forces) and `m g R`
//! (moment), with a central-difference Jacobian (step `eps^(1/3)` times the
//! variable's scale, which balances truncation and rounding error) and a
//! backtracking line search. The starting heave control comes from the
//! `Z ∝ Phi^2` (or `f^2`) scaling of mean lift. Solutions must keep
//! `0 < Phi <= pi/2` and the stroke within `|phi_off| + Phi <= pi/2`.

use crate::aerodynamics::Forces;
use crate::body::{Inputs, State};
use crate::kinematics::Controls;
use crate::model::Model;
use crate::real::Real;

/// Which control balances the weight.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeaveControl {
    /// Stroke amplitude `Phi` (the default).
    #[default]
    StrokeAmplitude,
    /// Wingbeat frequency `f`.
    Frequency,
}

/// Which trim a flapping simulation flies about.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TrimKind {
    /// The averaged model's hover trim (the default; the time-resolved model
    /// flown from it drifts slightly, its wingbeat-mean force being off by
    /// about 0.25 % of the weight).
    #[default]
    Averaged,
    /// The periodic trim of the time-resolved model itself: one wingbeat
    /// returns to its start with no mean motion (computed by
    /// `dipteran_analysis::periodic_trim`; time-resolved fidelity only).
    Periodic,
}

/// A hover trim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim<T> {
    /// Trimmed controls.
    pub controls: Controls<T>,
    /// Residual force and moment at the trim: `X_bar`, `Z_bar + m g`, `M_bar`
    /// (N, N, N m).
    pub residual: Forces<T>,
    /// Largest scaled residual: `max(|X|, |Z + m g|) / (m g)`, `|M| / (m g R)` (-).
    pub relative_residual: T,
    /// Newton iterations used.
    pub iterations: u32,
}

/// Why no trim was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimError {
    /// Even the largest admissible heave control (`Phi = pi/2`, or the
    /// frequency limit) does not lift the weight.
    InsufficientLift,
    /// The stroke would reach past `|phi| = 90 deg`.
    StrokeOutOfRange,
    /// Newton stalled; the best relative residual reached is given.
    NotConverged {
        /// Best relative residual reached (-).
        relative_residual: f64,
    },
}

impl core::fmt::Display for TrimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TrimError::InsufficientLift => {
                write!(
                    f,
                    "no trim: the wings cannot lift the weight within Phi <= 90 deg"
                )
            }
            TrimError::StrokeOutOfRange => {
                write!(f, "no trim: the stroke would reach past |phi| = 90 deg")
            }
            TrimError::NotConverged { relative_residual } => {
                write!(
                    f,
                    "trim did not converge (relative residual {relative_residual:e})"
                )
            }
        }
    }
}

/// Largest frequency trim may use (Hz): ten times the nominal.
const FREQUENCY_LIMIT_FACTOR: f64 = 10.0;
const MAX_ITERATIONS: u32 = 40;

/// The hover residual at `controls`: the averaged forces plus the weight
/// (N, N m), and those scaled by the weight and by the weight times the wing
/// length (the quantities the trim drives to zero). Not inlined: the solver
/// calls it from several places, and set-up code need not be copied there.
#[inline(never)]
fn residual_at<T: Real>(model: &Model<T>, controls: &Controls<T>) -> (Forces<T>, [T; 3]) {
    let weight = model.weight_n();
    let moment_scale = weight * model.params().morphology.wing_length_m;
    let f = model.averaged_forces(&State::default(), &Inputs::with_controls(*controls));
    let r = Forces {
        x_n: f.x_n,
        z_n: f.z_n + weight,
        m_n_m: f.m_n_m,
    };
    (r, [r.x_n / weight, r.z_n / weight, r.m_n_m / moment_scale])
}

/// Trims the averaged model of `model` in hover, balancing the weight with
/// `heave` (behind [`Model::trim`] and [`Model::trim_with`]).
pub(crate) fn solve<T: Real>(model: &Model<T>, heave: HeaveControl) -> Result<Trim<T>, TrimError> {
    let nominal = model.params().nominal_controls;
    let weight = model.weight_n();
    let residual_of = |controls: &Controls<T>| residual_at(model, controls);
    let norm = |r: &[T; 3]| r.iter().fold(T::zero(), |acc, v| acc.max(v.abs()));
    let frequency_limit = nominal.frequency_hz * T::of(FREQUENCY_LIMIT_FACTOR);

    // Unknowns y = (phi_off, beta, heave control); start from the lift scaling.
    let mut start = nominal;
    let (lift0, _) = residual_of(&Controls {
        stroke_offset_rad: T::zero(),
        stroke_plane_angle_rad: T::zero(),
        ..nominal
    });
    let lift = -(lift0.z_n - weight);
    if !(lift > T::zero()) {
        return Err(TrimError::InsufficientLift);
    }
    let scale = (weight / lift).sqrt();
    match heave {
        HeaveControl::StrokeAmplitude => {
            start.stroke_amplitude_rad = (nominal.stroke_amplitude_rad * scale).min(T::frac_pi_2())
        }
        HeaveControl::Frequency => {
            start.frequency_hz = (nominal.frequency_hz * scale).min(frequency_limit)
        }
    }
    start.stroke_offset_rad = T::zero();
    start.stroke_plane_angle_rad = T::zero();

    let to_vector = |c: &Controls<T>| -> [T; 3] {
        let h = match heave {
            HeaveControl::StrokeAmplitude => c.stroke_amplitude_rad,
            HeaveControl::Frequency => c.frequency_hz,
        };
        [c.stroke_offset_rad, c.stroke_plane_angle_rad, h]
    };
    let from_vector = |y: [T; 3]| -> Controls<T> {
        let [offset, plane, h] = y;
        let mut c = Controls {
            stroke_offset_rad: offset,
            stroke_plane_angle_rad: plane,
            ..start
        };
        match heave {
            HeaveControl::StrokeAmplitude => c.stroke_amplitude_rad = h,
            HeaveControl::Frequency => c.frequency_hz = h,
        }
        c
    };
    // Keep iterates where the model is defined.
    let project = |y: [T; 3]| -> [T; 3] {
        let [offset, plane, h] = y;
        let h = match heave {
            HeaveControl::StrokeAmplitude => h.max(T::of(1e-3)).min(T::frac_pi_2()),
            HeaveControl::Frequency => h
                .max(nominal.frequency_hz * T::of(1e-2))
                .min(frequency_limit),
        };
        let amplitude = match heave {
            HeaveControl::StrokeAmplitude => h,
            HeaveControl::Frequency => start.stroke_amplitude_rad,
        };
        let reach = T::frac_pi_2() - amplitude;
        let plane_limit = T::frac_pi_2() * T::of(0.5);
        [
            offset.max(-reach).min(reach),
            plane.max(-plane_limit).min(plane_limit),
            h,
        ]
    };
    let cbrt_eps = T::eps().cbrt();
    let steps = [
        cbrt_eps,
        cbrt_eps,
        match heave {
            HeaveControl::StrokeAmplitude => cbrt_eps,
            HeaveControl::Frequency => cbrt_eps * nominal.frequency_hz,
        },
    ];
    let target = T::eps() * T::of(64.0);
    let accept = T::eps().sqrt();

    let mut y = project(to_vector(&start));
    let (mut residual, mut scaled) = residual_of(&from_vector(y));
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS && norm(&scaled) > target {
        iterations += 1;
        // Central-difference Jacobian, column by column.
        let mut jacobian = [[T::zero(); 3]; 3];
        for (column, step) in steps.iter().enumerate() {
            let mut plus = y;
            let mut minus = y;
            if let (Some(p), Some(m)) = (plus.get_mut(column), minus.get_mut(column)) {
                *p += *step;
                *m -= *step;
            }
            let (_, rp) = residual_of(&from_vector(plus));
            let (_, rm) = residual_of(&from_vector(minus));
            for (row, (a, b)) in jacobian.iter_mut().zip(rp.iter().zip(rm.iter())) {
                if let Some(entry) = row.get_mut(column) {
                    *entry = (*a - *b) / (T::of(2.0) * *step);
                }
            }
        }
        let Some(delta) = solve3(&jacobian, &scaled) else {
            break;
        };
        // Backtracking: accept the first step length that lowers the residual.
        let mut length = T::one();
        let mut improved = false;
        for _ in 0..12 {
            let candidate = project([
                y[0] - length * delta[0],
                y[1] - length * delta[1],
                y[2] - length * delta[2],
            ]);
            let (r, s) = residual_of(&from_vector(candidate));
            if norm(&s) < norm(&scaled) {
                y = candidate;
                residual = r;
                scaled = s;
                improved = true;
                break;
            }
            length *= T::of(0.5);
        }
        if !improved {
            break;
        }
    }
    let relative_residual = norm(&scaled);
    if relative_residual <= accept && relative_residual.is_finite() {
        return Ok(Trim {
            controls: from_vector(y),
            residual,
            relative_residual,
            iterations,
        });
    }
    // Classify the failure by where the iterate got stuck.
    let controls = from_vector(y);
    let at_limit = |value: T, limit: T| value >= limit * (T::one() - T::of(1e-6));
    let heave_limited = match heave {
        HeaveControl::StrokeAmplitude => at_limit(controls.stroke_amplitude_rad, T::frac_pi_2()),
        HeaveControl::Frequency => at_limit(controls.frequency_hz, frequency_limit),
    };
    if heave_limited && scaled[1] > T::zero() {
        return Err(TrimError::InsufficientLift);
    }
    let reach = controls.stroke_offset_rad.abs() + controls.stroke_amplitude_rad;
    if at_limit(reach, T::frac_pi_2()) {
        return Err(TrimError::StrokeOutOfRange);
    }
    Err(TrimError::NotConverged {
        relative_residual: relative_residual.to_f64(),
    })
}

/// Solves the 3x3 system `a x = b` by Cramer's rule; `None` if singular.
fn solve3<T: Real>(a: &[[T; 3]; 3], b: &[T; 3]) -> Option<[T; 3]> {
    let det3 = |m: &[[T; 3]; 3]| -> T {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(a);
    if !(det.abs() > T::zero()) || !det.is_finite() {
        return None;
    }
    let mut x = [T::zero(); 3];
    for (column, out) in x.iter_mut().enumerate() {
        let mut m = *a;
        for (row, value) in m.iter_mut().zip(b.iter()) {
            if let Some(entry) = row.get_mut(column) {
                *entry = *value;
            }
        }
        *out = det3(&m) / det;
    }
    Some(x)
}
