//! Linearization of the averaged model about a hover trim (docs/model.md §6).
//!
//! ```text
//! dx/dt = A x + B c,   x = (u, w, q, theta)  (m/s, m/s, rad/s, rad)
//!                      c = (f, Phi, beta, phi_off)  (Hz, rad, rad, rad)
//! ```
//!
//! `x` and `c` are perturbations from hover (`u = w = q = theta = 0`) at the
//! trimmed controls. Both matrices are central differences of the averaged
//! model's rates ([`Model::rates`] with
//! [`Fidelity::Averaged`](dipteran_core::Fidelity::Averaged); the forces are
//! evaluated once per point and give the derivatives too), column by column:
//!
//! ```text
//! A[:, j] = (rates(x + h_j e_j) - rates(x - h_j e_j)) / (2 h_j)
//! ```
//!
//! ## Step
//!
//! `h_j = eps^(1/3) * L_j`, where `L_j` is the scale over which the rates
//! change nonlinearly. Central differences have truncation error
//! `~ (h/L)^2` and rounding error `~ eps / (h/L)` (relative to the rates);
//! `h/L = eps^(1/3)` balances them at about `eps^(2/3)` (4e-11 in `f64`,
//! 2e-5 in `f32`). The scales ([`LinearizationSteps::natural`]):
//!
//! - `u, w`: the reference speed `U = 4 Phi f r2 R` (mean wing speed at `r2`,
//!   about 1.5 m/s for the default fly): the forces depend on the body
//!   velocity through its ratio to the wing speed;
//! - `q`: `U / R` (about 640 rad/s): a pitch rate moves the wing elements at
//!   `q r`, which matters relative to `U`;
//! - `theta, beta, phi_off, Phi`: 1 rad (trigonometric dependence);
//! - `f`: the trimmed frequency (forces scale with `f^2`).
//!
//! The accuracy is tested against Richardson extrapolation of a halved step
//! (`tests/analysis_linear.rs`).
//!
//! ## Derivatives
//!
//! [`Derivatives`] are the dimensional aerodynamic stability and control
//! derivatives (`X_u = dX/du`, ... force or moment per unit state or control,
//! not divided by mass or inertia), differenced from the same evaluations.
//! [`NondimensionalDerivatives`] are them in the Sun & Xiong (2005)
//! convention of docs/model.md §6.

use dipteran_core::aerodynamics::Forces;
use dipteran_core::body::{Inputs, State, StateRate};
use dipteran_core::kinematics::Controls;
use dipteran_core::model::Model;
use dipteran_core::real::Real;
use dipteran_core::trim::Trim;
use nalgebra::Matrix4;

/// Linear model `dx/dt = A x + B c` about a trim; `x = (u, w, q, theta)` in
/// (m/s, m/s, rad/s, rad), `c = (f, Phi, beta, phi_off)` in (Hz, rad, rad, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearModel<T: Real> {
    /// State matrix `A` (1/s, with the units of `dx_i/dt` per unit `x_j`).
    pub a: Matrix4<T>,
    /// Control matrix `B` (units of `dx_i/dt` per unit `c_j`).
    pub b: Matrix4<T>,
    /// The trim the model is linearized about.
    pub trim: Trim<T>,
}

/// Finite-difference steps of [`LinearModel::with_steps`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearizationSteps<T> {
    /// Steps of `(u, w, q, theta)` (m/s, m/s, rad/s, rad).
    pub state: [T; 4],
    /// Steps of `(f, Phi, beta, phi_off)` (Hz, rad, rad, rad).
    pub control: [T; 4],
}

impl<T: Real> LinearizationSteps<T> {
    /// `eps^(1/3)` times each variable's natural scale (module docs), for the
    /// model `model` trimmed at `controls`.
    pub fn natural(model: &Model<T>, controls: &Controls<T>) -> Self {
        let k = T::eps().cbrt();
        let speed = reference_speed(model, controls);
        let rate = speed / model.params().morphology.wing_length_m;
        LinearizationSteps {
            state: [k * speed, k * speed, k * rate, k],
            control: [k * controls.frequency_hz, k, k, k],
        }
    }

    /// Every step multiplied by `factor` (-).
    pub fn scaled(&self, factor: T) -> Self {
        LinearizationSteps {
            state: self.state.map(|h| h * factor),
            control: self.control.map(|h| h * factor),
        }
    }
}

/// Reference speed `U = 2 (2 Phi) f r2 R` (m/s): the mean wing speed at `r2`.
pub fn reference_speed<T: Real>(model: &Model<T>, controls: &Controls<T>) -> T {
    let m = &model.params().morphology;
    T::of(4.0) * controls.stroke_amplitude_rad * controls.frequency_hz * m.r2 * m.wing_length_m
}

/// Dimensional aerodynamic derivatives about a trim: force or moment of both
/// wings per unit state or control (not divided by mass or inertia).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derivatives<T> {
    /// Stability derivatives: rows `(X, Z, M)`, columns `(u, w, q)`:
    /// `X_u, X_w` in N s/m, `X_q` in N s/rad, `Z_*` likewise, `M_u, M_w` in
    /// N s, `M_q` in N m s/rad. (No `theta` column: the aerodynamic forces do
    /// not depend on attitude in still air.)
    pub stability: [[T; 3]; 3],
    /// Control derivatives: rows `(X, Z, M)`, columns `(f, Phi, beta,
    /// phi_off)`: forces in N/Hz and N/rad, the moment in N m/Hz and N m/rad.
    pub control: [[T; 4]; 3],
}

impl<T: Real> Derivatives<T> {
    /// `X_u` (N s/m).
    pub fn x_u(&self) -> T {
        self.stability[0][0]
    }
    /// `X_w` (N s/m).
    pub fn x_w(&self) -> T {
        self.stability[0][1]
    }
    /// `X_q` (N s/rad).
    pub fn x_q(&self) -> T {
        self.stability[0][2]
    }
    /// `Z_u` (N s/m).
    pub fn z_u(&self) -> T {
        self.stability[1][0]
    }
    /// `Z_w` (N s/m).
    pub fn z_w(&self) -> T {
        self.stability[1][1]
    }
    /// `Z_q` (N s/rad).
    pub fn z_q(&self) -> T {
        self.stability[1][2]
    }
    /// `M_u` (N s).
    pub fn m_u(&self) -> T {
        self.stability[2][0]
    }
    /// `M_w` (N s).
    pub fn m_w(&self) -> T {
        self.stability[2][1]
    }
    /// `M_q` (N m s/rad).
    pub fn m_q(&self) -> T {
        self.stability[2][2]
    }
}

/// Reference quantities of the nondimensional derivatives (Sun & Xiong 2005,
/// docs/model.md §6), from the trimmed `Phi` and `f`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct References<T> {
    /// Reference speed `U = 4 Phi f r2 R` (m/s).
    pub speed_m_s: T,
    /// Reference length: the mean chord `c_mean = S_w / R` (m).
    pub length_m: T,
    /// Reference time: the wingbeat period `T = 1/f` (s).
    pub time_s: T,
    /// Reference force `1/2 rho U^2 (2 S_w)` (N).
    pub force_n: T,
    /// Reference moment: the reference force times `c_mean` (N m).
    pub moment_n_m: T,
}

/// The derivatives of [`Derivatives`] nondimensionalized as in docs/model.md §6:
/// `u+ = u/U`, `q+ = q T`, forces over `1/2 rho U^2 (2 S_w)`, the moment over
/// that times `c_mean`, angles in rad, frequency per unit `f T`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NondimensionalDerivatives<T> {
    /// The reference quantities used.
    pub references: References<T>,
    /// Rows `(X+, Z+, M+)`, columns `(u+, w+, q+)` (-).
    pub stability: [[T; 3]; 3],
    /// Rows `(X+, Z+, M+)`, columns `(f T, Phi, beta, phi_off)` (-).
    pub control: [[T; 4]; 3],
    /// `m+ = m / (1/2 rho U (2 S_w) T)` (-).
    pub mass: T,
    /// `I+ = I_yy / (1/2 rho U^2 (2 S_w) c_mean T^2)` (-).
    pub inertia: T,
    /// `g+ = g T / U` (-).
    pub gravity: T,
}

impl<T: Real> LinearModel<T> {
    /// The linear model of `model` about `trim` (hover at the trimmed
    /// controls), with the natural steps of [`LinearizationSteps::natural`].
    pub fn of(model: &Model<T>, trim: &Trim<T>) -> Self {
        let steps = LinearizationSteps::natural(model, &trim.controls);
        Self::with_steps(model, trim, &steps)
    }

    /// The linear model of `model` about `trim` with the given
    /// finite-difference steps.
    pub fn with_steps(model: &Model<T>, trim: &Trim<T>, steps: &LinearizationSteps<T>) -> Self {
        let (a, b, _) = differences(model, trim, steps);
        LinearModel { a, b, trim: *trim }
    }
}

impl<T: Real> Derivatives<T> {
    /// The dimensional aerodynamic derivatives of `model` about `trim`
    /// (natural steps).
    pub fn of(model: &Model<T>, trim: &Trim<T>) -> Self {
        let steps = LinearizationSteps::natural(model, &trim.controls);
        differences(model, trim, &steps).2
    }

    /// These derivatives (taken about `trim`) in the nondimensional
    /// convention of docs/model.md §6.
    pub fn nondimensional(&self, model: &Model<T>, trim: &Trim<T>) -> NondimensionalDerivatives<T> {
        let r = References::of(model, trim);
        let m = &model.params().morphology;
        let g = model.params().environment.gravity_m_s2;
        // Per unit of (u+, w+, q+): multiply by (U, U, 1/T).
        let state_scale = [r.speed_m_s, r.speed_m_s, T::one() / r.time_s];
        // Per unit of (f T, Phi, beta, phi_off): multiply by (1/T, 1, 1, 1).
        let control_scale = [T::one() / r.time_s, T::one(), T::one(), T::one()];
        let row_scale = [r.force_n, r.force_n, r.moment_n_m];
        let mut out = NondimensionalDerivatives {
            references: r,
            mass: m.mass_kg / (r.force_n / r.speed_m_s * r.time_s),
            inertia: m.pitch_inertia_kg_m2 / (r.moment_n_m * r.time_s * r.time_s),
            gravity: g * r.time_s / r.speed_m_s,
            ..NondimensionalDerivatives::default()
        };
        for (((row, crow), (drow, dcrow)), ref_row) in out
            .stability
            .iter_mut()
            .zip(out.control.iter_mut())
            .zip(self.stability.iter().zip(self.control.iter()))
            .zip(row_scale.iter())
        {
            for ((v, d), s) in row.iter_mut().zip(drow.iter()).zip(state_scale.iter()) {
                *v = *d * *s / *ref_row;
            }
            for ((v, d), s) in crow.iter_mut().zip(dcrow.iter()).zip(control_scale.iter()) {
                *v = *d * *s / *ref_row;
            }
        }
        out
    }
}

impl<T: Real> References<T> {
    /// The reference quantities of docs/model.md §6 for `model` at `trim`.
    pub fn of(model: &Model<T>, trim: &Trim<T>) -> Self {
        let m = &model.params().morphology;
        let speed = reference_speed(model, &trim.controls);
        let chord = m.wing_area_m2 / m.wing_length_m;
        let force = T::of(0.5)
            * model.params().environment.air_density_kg_m3
            * speed
            * speed
            * T::of(2.0)
            * m.wing_area_m2;
        References {
            speed_m_s: speed,
            length_m: chord,
            time_s: T::one() / trim.controls.frequency_hz,
            force_n: force,
            moment_n_m: force * chord,
        }
    }
}

/// Central differences of the averaged rates and forces of `model` about
/// hover at `trim.controls`: `(A, B, derivatives)`.
// Cold analysis code: one out-of-line copy (an inlined, unrolled copy per
// caller costs a microcontroller kilobytes of flash).
#[inline(never)]
fn differences<T: Real>(
    model: &Model<T>,
    trim: &Trim<T>,
    steps: &LinearizationSteps<T>,
) -> (Matrix4<T>, Matrix4<T>, Derivatives<T>) {
    let hover = State::<T>::default();
    let base = trim.controls;
    let evaluate = |state: &State<T>, controls: &Controls<T>| -> (Forces<T>, StateRate<T>) {
        let inputs = Inputs::with_controls(*controls);
        let forces = model.averaged_forces(state, &inputs);
        let rates = model.rates_with_forces(state, &inputs, &forces);
        (forces, rates)
    };
    let column = |plus: (Forces<T>, StateRate<T>),
                  minus: (Forces<T>, StateRate<T>),
                  h: T|
     -> ([T; 4], [T; 3]) {
        let two_h = T::of(2.0) * h;
        let (fp, rp) = plus;
        let (fm, rm) = minus;
        (
            [
                (rp.u_m_s2 - rm.u_m_s2) / two_h,
                (rp.w_m_s2 - rm.w_m_s2) / two_h,
                (rp.q_rad_s2 - rm.q_rad_s2) / two_h,
                (rp.theta_rad_s - rm.theta_rad_s) / two_h,
            ],
            [
                (fp.x_n - fm.x_n) / two_h,
                (fp.z_n - fm.z_n) / two_h,
                (fp.m_n_m - fm.m_n_m) / two_h,
            ],
        )
    };
    let state_at = |j: usize, v: T| -> State<T> {
        let mut s = hover;
        match j {
            0 => s.u_m_s = v,
            1 => s.w_m_s = v,
            2 => s.q_rad_s = v,
            _ => s.theta_rad = v,
        }
        s
    };
    let controls_at = |j: usize, v: T| -> Controls<T> {
        let mut c = base;
        match j {
            0 => c.frequency_hz += v,
            1 => c.stroke_amplitude_rad += v,
            2 => c.stroke_plane_angle_rad += v,
            _ => c.stroke_offset_rad += v,
        }
        c
    };
    let mut a = Matrix4::<T>::zeros();
    let mut b = Matrix4::<T>::zeros();
    let mut derivatives = Derivatives::default();
    for (j, h) in steps.state.iter().enumerate() {
        let (rates, forces) = column(
            evaluate(&state_at(j, *h), &base),
            evaluate(&state_at(j, -*h), &base),
            *h,
        );
        for (i, r) in rates.iter().enumerate() {
            if let Some(entry) = a.get_mut((i, j)) {
                *entry = *r;
            }
        }
        for (row, f) in derivatives.stability.iter_mut().zip(forces.iter()) {
            if let Some(entry) = row.get_mut(j) {
                *entry = *f;
            }
        }
    }
    for (j, h) in steps.control.iter().enumerate() {
        let (rates, forces) = column(
            evaluate(&hover, &controls_at(j, *h)),
            evaluate(&hover, &controls_at(j, -*h)),
            *h,
        );
        for (i, r) in rates.iter().enumerate() {
            if let Some(entry) = b.get_mut((i, j)) {
                *entry = *r;
            }
        }
        for (row, f) in derivatives.control.iter_mut().zip(forces.iter()) {
            if let Some(entry) = row.get_mut(j) {
                *entry = *f;
            }
        }
    }
    (a, b, derivatives)
}

impl<T: Real> LinearModel<T> {
    /// Entry `(i, j)` of `A` (zero out of range).
    pub fn a_at(&self, i: usize, j: usize) -> T {
        self.a.get((i, j)).copied().unwrap_or_else(T::zero)
    }

    /// Entry `(i, j)` of `B` (zero out of range).
    pub fn b_at(&self, i: usize, j: usize) -> T {
        self.b.get((i, j)).copied().unwrap_or_else(T::zero)
    }

    /// `A` as rows, `[[T; 4]; 4]`.
    pub fn a_rows(&self) -> [[T; 4]; 4] {
        rows_of(&self.a)
    }

    /// `B` as rows, `[[T; 4]; 4]`.
    pub fn b_rows(&self) -> [[T; 4]; 4] {
        rows_of(&self.b)
    }

    /// The nondimensional state matrix `A+` for `x+ = (u/U, w/U, q T,
    /// theta)`, `t+ = t/T`: `A+ = D A D^-1 T` with `D = diag(1/U, 1/U, T, 1)`.
    /// Its eigenvalues are those of `A` times `T`.
    pub fn a_nondimensional(&self, references: &References<T>) -> Matrix4<T> {
        let t = references.time_s;
        let u = references.speed_m_s;
        let d = [T::one() / u, T::one() / u, t, T::one()];
        let mut out = self.a;
        for (j, dj) in d.iter().enumerate() {
            for (i, di) in d.iter().enumerate() {
                if let Some(entry) = out.get_mut((i, j)) {
                    *entry = *entry * *di / *dj * t;
                }
            }
        }
        out
    }
}

/// A matrix's rows.
pub(crate) fn rows_of<T: Real>(m: &Matrix4<T>) -> [[T; 4]; 4] {
    let mut out = [[T::zero(); 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = m.get((i, j)).copied().unwrap_or_else(T::zero);
        }
    }
    out
}
