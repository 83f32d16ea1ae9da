//! The model: validated parameters with their precomputed span stations and
//! phase nodes, and the two fidelities behind one interface (docs/model.md §4).
//! Every method of [`Model`] is here: forces and rates, the RK4 step (its
//! method in [`integration`](crate::integration)), the hover trim (its
//! Newton solver in [`trim`](crate::trim)) and the time-resolved model's
//! periodic hover orbit.
//!
//! - [`Fidelity::TimeResolved`]: forces at the current wing phase `psi`
//!   (a state, `dpsi/dt = 2 pi f`); the body oscillates within each wingbeat.
//! - [`Fidelity::Averaged`]: forces averaged over one wingbeat with the body
//!   state frozen, `F_bar = (1/2pi) ∫ F(psi) dpsi` (the phase state still
//!   advances, so outputs can show it, but the forces do not depend on it).

use crate::aerodynamics::AirRelativeMotion;
use crate::aerodynamics::{
    angle_of_attack, averaged_wing_forces, wing_forces, Forces, NodeFrame, Span, WingGeometry,
};
use crate::averaging::{PhaseNodes, PhaseTable};
use crate::body::{
    air_relative_motion, air_relative_motion_at, rigid_body_rates_at, Inputs, State, StateRate,
};
use crate::inflow::{Disk, Inflow};
use crate::integration::StepError;
use crate::kinematics::{
    wing_state, Controls, PitchWave, StrokeKinematics, StrokePlane, WingState,
};
use crate::params::{InducedInflow, ParamError, ParamField, Params};
use crate::real::Real;
use crate::trim::{HeaveControl, Trim, TrimError};
use heapless::Vec;

/// The most phase nodes whose wing kinematics a step caches (the analysis
/// and firmware rules fit).
pub const MAX_CACHED_PHASES: usize = crate::averaging::MAX_TABLED_PHASES;

/// The step-long frames of every tabled phase node.
pub(crate) type FramesAtNodes<T> = Vec<NodeFrame<T>, MAX_CACHED_PHASES>;

/// The averaged model's stroke angles at the phase nodes, `(sin phi, cos
/// phi)`, kept from one step to the next for the controls they were
/// computed for: they depend on the stroke amplitude and offset only (not
/// on the state, the frequency or the stroke plane), so a run whose
/// controls hold still evaluates them once. A step with the cache is bit for
/// bit the step without it.
#[derive(Clone, Debug, Default)]
pub(crate) struct NodeFrameCache<T> {
    /// The bits of `(Phi, phi_off)` the angles are for, if any.
    key: Option<(u64, u64)>,
    strokes: Vec<(T, T), MAX_CACHED_PHASES>,
}

/// Derived data: two caches compare equal whatever they hold (a simulation
/// steps the same with either).
impl<T> PartialEq for NodeFrameCache<T> {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl<T: Real> NodeFrameCache<T> {
    /// An empty cache (filled by the first step).
    pub(crate) fn new() -> Self {
        NodeFrameCache {
            key: None,
            strokes: Vec::new(),
        }
    }
}

/// Which force model drives the body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fidelity {
    /// Instantaneous quasi-steady forces at the current wing phase.
    TimeResolved,
    /// Wingbeat-averaged forces (the paper's analysis model).
    #[default]
    Averaged,
}

/// A validated insect with everything precomputed that the step functions need.
#[derive(Clone, Debug, PartialEq)]
pub struct Model<T> {
    params: Params<T>,
    span: Span<T>,
    phase_nodes: PhaseNodes<T>,
    phase_table: PhaseTable<T>,
    hinge_m: (T, T),
    pitch_wave: PitchWave<T>,
}

impl<T: Real> Model<T> {
    /// Validates `params` and precomputes the span stations and phase nodes.
    pub fn new(params: Params<T>) -> Result<Self, ParamError> {
        params.validate()?;
        let span = Span::new(&params.morphology, params.options.span)
            .ok_or(ParamError::OutOfRange(ParamField::SpanStations))?;
        let phase_nodes = PhaseNodes::new(params.options.phase)
            .ok_or(ParamError::OutOfRange(ParamField::PhasePoints))?;
        Ok(Self::assemble(params, span, phase_nodes))
    }

    /// [`Self::new`] with the quadrature rules computed at compile time only
    /// ([`crate::quadrature::TABULATED`]: the phase rules `FIRMWARE` and
    /// `ANALYSIS`, and the Drosophila preset's span with 3 or 8 Gauss-Jacobi
    /// stations, or the lumped wing): the same model as [`Self::new`], to
    /// the bit, where it succeeds. A firmware that builds its models only
    /// this way carries no quadrature arithmetic (Sturm bisection, `exp`,
    /// `ln Gamma`). Other rules are refused as out of range
    /// (`span_stations` or `phase_points`).
    pub fn new_tabulated(params: Params<T>) -> Result<Self, ParamError> {
        params.validate()?;
        let span = Span::new_tabulated(&params.morphology, params.options.span)
            .ok_or(ParamError::OutOfRange(ParamField::SpanStations))?;
        let phase_nodes = PhaseNodes::new_tabulated(params.options.phase)
            .ok_or(ParamError::OutOfRange(ParamField::PhasePoints))?;
        Ok(Self::assemble(params, span, phase_nodes))
    }

    /// The model of validated `params` with its quadratures: the derived
    /// geometry and the per-node kinematics table. Not inlined: the
    /// quadratures' construction and this assembly then do not share one
    /// frame (1.4 kB less stack while a model is built, on the Cortex-M4F).
    #[inline(never)]
    fn assemble(params: Params<T>, span: Span<T>, phase_nodes: PhaseNodes<T>) -> Self {
        let hinge_m = params.morphology.hinge.position_m();
        let pitch_wave = PitchWave::new(&params.wing_pitch);
        let phase_table = PhaseTable::new(&phase_nodes, &pitch_wave);
        Model {
            params,
            span,
            phase_nodes,
            phase_table,
            hinge_m,
            pitch_wave,
        }
    }

    /// Rebuilds a model from `params` and the span stations and phase nodes
    /// of an earlier model built from the same parameters (kept, e.g., in a
    /// C caller's memory), without recomputing the quadratures. Refused when
    /// `params` are invalid or the number of stations or nodes disagrees with
    /// `params.options` (`phase_nodes` is empty for the uniform rule); the
    /// node values themselves are taken as given.
    pub fn from_precomputed(
        params: Params<T>,
        stations: &[crate::aerodynamics::Station<T>],
        phase_nodes: &[(T, T)],
    ) -> Result<Self, ParamError> {
        use crate::params::{PhaseRule, SpanModel};
        params.validate()?;
        let expected_stations = match params.options.span {
            SpanModel::Lumped => 1,
            SpanModel::BladeElement { stations, .. } => usize::from(stations),
        };
        if stations.len() != expected_stations {
            return Err(ParamError::OutOfRange(ParamField::SpanStations));
        }
        let span = Span::from_stations(stations)
            .ok_or(ParamError::OutOfRange(ParamField::SpanStations))?;
        let phase_nodes = match params.options.phase {
            PhaseRule::Uniform { points } if phase_nodes.is_empty() && points > 0 => {
                PhaseNodes::Uniform(points)
            }
            PhaseRule::HalfStrokeGauss { points_per_half }
                if phase_nodes.len() == 2 * usize::from(points_per_half) =>
            {
                PhaseNodes::Stored(
                    Vec::from_slice(phase_nodes)
                        .map_err(|_| ParamError::OutOfRange(ParamField::PhasePoints))?,
                )
            }
            _ => return Err(ParamError::OutOfRange(ParamField::PhasePoints)),
        };
        Ok(Self::assemble(params, span, phase_nodes))
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &Params<T> {
        &self.params
    }

    /// The span stations of one wing.
    pub fn span(&self) -> &Span<T> {
        &self.span
    }

    /// The phase nodes of the stroke average.
    pub fn phase_nodes(&self) -> &PhaseNodes<T> {
        &self.phase_nodes
    }

    /// Body weight `m g` (N).
    pub fn weight_n(&self) -> T {
        self.params.morphology.mass_kg * self.params.environment.gravity_m_s2
    }

    /// Hinge position `(x_h, z_h)` in S (m).
    pub fn hinge_m(&self) -> (T, T) {
        self.hinge_m
    }

    pub(crate) fn geometry(&self, controls: &Controls<T>) -> WingGeometry<T> {
        self.geometry_in(StrokePlane::new(controls.stroke_plane_angle_rad))
    }

    /// The wing geometry in the stroke plane `plane`.
    #[inline(always)]
    pub(crate) fn geometry_in(&self, plane: StrokePlane<T>) -> WingGeometry<T> {
        WingGeometry {
            hinge_m: self.hinge_m,
            plane,
            air_density_kg_m3: self.params.environment.air_density_kg_m3,
        }
    }

    /// The wing-pitch waveform.
    pub(crate) fn pitch_wave(&self) -> &PitchWave<T> {
        &self.pitch_wave
    }

    /// Wing stroke and pitch angles at phase `psi` (rad) for `controls`.
    pub fn wing_state(&self, controls: &Controls<T>, phase_rad: T) -> WingState<T> {
        wing_state(controls, &self.pitch_wave, phase_rad)
    }

    /// Aerodynamic force and moment of both wings at wing phase `phase_rad`,
    /// for the body `state` (its own phase is ignored) and `inputs`.
    pub fn forces_at_phase(&self, state: &State<T>, inputs: &Inputs<T>, phase_rad: T) -> Forces<T> {
        let geometry = self.geometry(&inputs.controls);
        let motion = self.wing_motion(
            state,
            inputs,
            &geometry,
            crate::fastmath::sin_cos(state.theta_rad),
        );
        let wing = self.wing_state(&inputs.controls, phase_rad);
        wing_forces(&self.span, &geometry, &wing, &motion)
    }

    /// Force and moment of both wings for a known wing state, with
    /// `(sin theta, cos theta)` of `state`.
    #[inline]
    pub(crate) fn forces_for_wing(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
        wing: &WingState<T>,
        sin_cos_theta: (T, T),
    ) -> Forces<T> {
        let motion = self.wing_motion(state, inputs, geometry, sin_cos_theta);
        wing_forces(&self.span, geometry, wing, &motion)
    }

    /// The stroke-plane disk of `controls` (for the induced inflow).
    pub fn disk(&self, controls: &Controls<T>) -> Disk<T> {
        let plane = StrokePlane::new(controls.stroke_plane_angle_rad);
        let length = self.params.morphology.wing_length_m;
        Disk {
            area_m2: T::of(2.0) * controls.stroke_amplitude_rad * length * length,
            radius_m: length,
            sin_b: plane.sin,
            cos_b: plane.cos,
            hinge_m: self.hinge_m,
            air_density_kg_m3: self.params.environment.air_density_kg_m3,
        }
    }

    /// The induced inflow at `state` (zero when the option is off), solved
    /// against the wingbeat-mean thrust, with the mean forces at it.
    pub fn inflow(&self, state: &State<T>, inputs: &Inputs<T>) -> (Inflow<T>, Forces<T>) {
        let geometry = self.geometry(&inputs.controls);
        self.solve_inflow(state, inputs, &geometry)
    }

    fn solve_inflow(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
    ) -> (Inflow<T>, Forces<T>) {
        let mut frames = FramesAtNodes::new();
        let stroke = self.frames_at_nodes(&inputs.controls, &mut frames);
        self.solve_inflow_with(
            state,
            inputs,
            geometry,
            stroke.as_ref().map(|s| (s, &frames[..])),
        )
    }

    /// The inflow solve, with the node frames when the rule is tabled.
    fn solve_inflow_with(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
        tabled: Option<(&StrokeKinematics<T>, &[NodeFrame<T>])>,
    ) -> (Inflow<T>, Forces<T>) {
        let motion = air_relative_motion(state, &inputs.gust);
        let mean = |seen: &AirRelativeMotion<T>| match tabled {
            Some((stroke, frames)) => averaged_wing_forces(
                &self.span,
                geometry,
                stroke,
                self.phase_table.entries(),
                frames,
                seen,
            ),
            None => {
                let mut mean = Forces::default();
                self.phase_nodes.for_each(|psi, weight| {
                    let wing = self.wing_state(&inputs.controls, psi);
                    mean = mean.add_scaled(&wing_forces(&self.span, geometry, &wing, seen), weight);
                });
                mean
            }
        };
        self.disk(&inputs.controls).solve(
            self.params.options.inflow,
            &motion,
            self.weight_n(),
            mean,
        )
    }

    /// The air-relative motion the wings see: the body's through the gust,
    /// and with the induced inflow when the option is on (out of line: the
    /// common case without it stays a few instructions).
    #[inline(always)]
    fn wing_motion(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
        sin_cos_theta: (T, T),
    ) -> AirRelativeMotion<T> {
        let motion = air_relative_motion_at(state, &inputs.gust, sin_cos_theta);
        if self.params.options.inflow == InducedInflow::None {
            return motion;
        }
        self.with_induced_inflow(state, inputs, geometry, &motion)
    }

    /// `motion` with the induced inflow at `state` added.
    #[inline(never)]
    fn with_induced_inflow(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
        motion: &AirRelativeMotion<T>,
    ) -> AirRelativeMotion<T> {
        let (inflow, _) = self.solve_inflow(state, inputs, geometry);
        self.disk(&inputs.controls).apply(motion, &inflow)
    }

    /// Fills `frames` with the frames of every tabled phase node for
    /// `controls` (stroke angle and force rotation, the parts of the wing
    /// kinematics that depend on them) and returns the stroke kinematics, or
    /// `None` for rules too long to table. (Filled in place: the frames are
    /// most of a step's stack on a microcontroller, and a returned value
    /// would be copied.)
    pub(crate) fn frames_at_nodes(
        &self,
        controls: &Controls<T>,
        frames: &mut FramesAtNodes<T>,
    ) -> Option<StrokeKinematics<T>> {
        let entries = self.phase_table.entries();
        frames.clear();
        if entries.is_empty() {
            return None;
        }
        let stroke = StrokeKinematics::new(controls);
        let twins = self.phase_table.stroke_twins();
        for ((phase, weight), twin) in entries.iter().zip(twins) {
            // A mirrored node's stroke angle is its twin's, to the bit.
            let sin_cos_stroke = match frames.get(usize::from(*twin)) {
                Some(earlier) => (earlier.sin_stroke, earlier.cos_stroke),
                None => stroke.sin_cos(phase.cos_phase),
            };
            frames.push(NodeFrame::new(*weight, sin_cos_stroke)).ok()?;
        }
        Some(stroke)
    }

    /// [`Self::frames_at_nodes`] with the stroke angles' sines and cosines
    /// from `cache`, recomputed only when the stroke amplitude or offset
    /// differ (in any bit) from the cached ones: the same frames, to the bit.
    pub(crate) fn frames_at_nodes_cached(
        &self,
        controls: &Controls<T>,
        cache: &mut NodeFrameCache<T>,
        frames: &mut FramesAtNodes<T>,
    ) -> Option<StrokeKinematics<T>> {
        let key = (
            controls.stroke_amplitude_rad.to_f64().to_bits(),
            controls.stroke_offset_rad.to_f64().to_bits(),
        );
        if cache.key != Some(key) {
            let stroke = self.frames_at_nodes(controls, frames);
            cache.strokes.clear();
            for frame in frames.iter() {
                // Cannot fail: the same capacity.
                let _ = cache.strokes.push((frame.sin_stroke, frame.cos_stroke));
            }
            cache.key = Some(key);
            return stroke;
        }
        frames.clear();
        let entries = self.phase_table.entries();
        if entries.is_empty() {
            return None;
        }
        for ((_, weight), sin_cos_stroke) in entries.iter().zip(&cache.strokes) {
            frames.push(NodeFrame::new(*weight, *sin_cos_stroke)).ok()?;
        }
        Some(StrokeKinematics::new(controls))
    }

    /// Averaged force and moment from the phase table and the frames of
    /// [`Self::frames_at_nodes`], with `(sin theta, cos theta)` of `state`.
    #[inline]
    pub(crate) fn averaged_forces_for_frames(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        geometry: &WingGeometry<T>,
        stroke: &StrokeKinematics<T>,
        frames: &[NodeFrame<T>],
        sin_cos_theta: (T, T),
    ) -> Forces<T> {
        if self.params.options.inflow != InducedInflow::None {
            return self
                .solve_inflow_with(state, inputs, geometry, Some((stroke, frames)))
                .1;
        }
        let motion = air_relative_motion_at(state, &inputs.gust, sin_cos_theta);
        averaged_wing_forces(
            &self.span,
            geometry,
            stroke,
            self.phase_table.entries(),
            frames,
            &motion,
        )
    }

    /// Wingbeat-averaged force and moment for the frozen body `state`.
    #[inline(never)]
    pub fn averaged_forces(&self, state: &State<T>, inputs: &Inputs<T>) -> Forces<T> {
        let geometry = self.geometry(&inputs.controls);
        let mut frames = FramesAtNodes::new();
        if let Some(stroke) = self.frames_at_nodes(&inputs.controls, &mut frames) {
            let sin_cos_theta = crate::fastmath::sin_cos(state.theta_rad);
            return self.averaged_forces_for_frames(
                state,
                inputs,
                &geometry,
                &stroke,
                &frames,
                sin_cos_theta,
            );
        }
        if self.params.options.inflow != InducedInflow::None {
            return self.solve_inflow_with(state, inputs, &geometry, None).1;
        }
        let motion = air_relative_motion(state, &inputs.gust);
        let mut mean = Forces::default();
        self.phase_nodes.for_each(|psi, weight| {
            let wing = self.wing_state(&inputs.controls, psi);
            mean = mean.add_scaled(&wing_forces(&self.span, &geometry, &wing, &motion), weight);
        });
        mean
    }

    /// Aerodynamic force and moment of `fidelity` in `state`.
    pub fn forces(&self, fidelity: Fidelity, state: &State<T>, inputs: &Inputs<T>) -> Forces<T> {
        match fidelity {
            Fidelity::TimeResolved => self.forces_at_phase(state, inputs, state.phase_rad),
            Fidelity::Averaged => self.averaged_forces(state, inputs),
        }
    }

    /// State rates of `fidelity` (docs/model.md §5).
    pub fn rates(&self, fidelity: Fidelity, state: &State<T>, inputs: &Inputs<T>) -> StateRate<T> {
        let aero = self.forces(fidelity, state, inputs);
        self.rates_with_forces(state, inputs, &aero)
    }

    /// State rates for given aerodynamic forces.
    pub fn rates_with_forces(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        aero: &Forces<T>,
    ) -> StateRate<T> {
        let sin_cos_theta = crate::fastmath::sin_cos(state.theta_rad);
        self.rates_with_forces_at(state, inputs, aero, sin_cos_theta)
    }

    /// [`Self::rates_with_forces`] with `(sin theta, cos theta)` of `state`
    /// given (an RK4 stage computes them once for the forces and the body).
    #[inline]
    pub(crate) fn rates_with_forces_at(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
        aero: &Forces<T>,
        sin_cos_theta: (T, T),
    ) -> StateRate<T> {
        rigid_body_rates_at(
            &self.params.morphology,
            &self.params.environment,
            state,
            aero,
            inputs,
            sin_cos_theta,
        )
    }

    /// Angle of attack (rad) at the representative station `r2 R`, at the
    /// current wing phase of `state`; `None` where that element is at rest in
    /// the air.
    pub fn representative_angle_of_attack(
        &self,
        state: &State<T>,
        inputs: &Inputs<T>,
    ) -> Option<T> {
        let geometry = self.geometry(&inputs.controls);
        let motion = self.wing_motion(
            state,
            inputs,
            &geometry,
            crate::fastmath::sin_cos(state.theta_rad),
        );
        let wing = self.wing_state(&inputs.controls, state.phase_rad);
        let radius = self.params.morphology.r2 * self.params.morphology.wing_length_m;
        angle_of_attack(&geometry, &wing, &motion, radius)
    }

    /// Checks that a step may be taken from `state` with `inputs` and `dt`.
    #[inline]
    pub fn check_step(&self, state: &State<T>, inputs: &Inputs<T>, dt: T) -> Result<(), StepError> {
        crate::integration::check(state, inputs, dt)
    }

    /// [`Self::step`] with the averaged model's node frames kept in `cache`
    /// between steps (recomputed when the stroke amplitude or offset
    /// change): the same result, to the bit. One cache serves one model.
    /// (The simulation passes its memos to the step directly.)
    #[cfg(test)]
    pub(crate) fn step_cached(
        &self,
        fidelity: Fidelity,
        state: &mut State<T>,
        inputs: &Inputs<T>,
        dt: T,
        cache: &mut NodeFrameCache<T>,
    ) -> Result<(), StepError> {
        crate::integration::step_with_memo(
            self,
            fidelity,
            state,
            inputs,
            dt,
            &mut crate::integration::KinematicsMemo::default(),
            Some(cache),
        )
    }

    /// Advances `state` by one RK4 step of `dt` (s) under `fidelity`, with
    /// `inputs` held constant (docs/model.md §5, [`integration`](crate::integration)).
    /// On error the state is left untouched.
    #[inline]
    pub fn step(
        &self,
        fidelity: Fidelity,
        state: &mut State<T>,
        inputs: &Inputs<T>,
        dt: T,
    ) -> Result<(), StepError> {
        crate::integration::step(self, fidelity, state, inputs, dt)
    }

    /// Trims the averaged model in hover with the default heave control,
    /// the stroke amplitude (docs/model.md §6, [`trim`](crate::trim)).
    pub fn trim(&self) -> Result<Trim<T>, TrimError> {
        self.trim_with(HeaveControl::StrokeAmplitude)
    }

    /// Trims the averaged model in hover, balancing the weight with `heave`.
    pub fn trim_with(&self, heave: HeaveControl) -> Result<Trim<T>, TrimError> {
        crate::trim::solve(self, heave)
    }

    /// The time-resolved model's hover state at wing phase `phase_rad`: the
    /// point of the hover's periodic orbit whose wingbeat means of `u, w, q,
    /// theta` are zero, so the time-resolved fly oscillates about the averaged
    /// trim instead of drifting from it.
    ///
    /// Starting the flapping model at rest (`q = 0` at some phase) puts it off
    /// that orbit: the intra-wingbeat pitch-rate swing (about 30 rad/s peak to
    /// peak) then has a mean of several rad/s and the fly tumbles within a few
    /// wingbeats. The orbit point is found by fixed-point iteration: fly one
    /// wingbeat of `steps_per_beat` RK4 steps, subtract the wingbeat mean from
    /// the start, repeat (each pass shrinks the mean by about `|A| T`, i.e.
    /// tenfold; `iterations` of 6 reach about 1e-6 of the swing).
    // Set-up code with two callers (the haltere reset, a scenario): one
    // out-of-line copy.
    #[inline(never)]
    pub fn periodic_hover_state(
        &self,
        inputs: &Inputs<T>,
        phase_rad: T,
        steps_per_beat: u32,
        iterations: u32,
    ) -> Result<State<T>, StepError> {
        let steps = steps_per_beat.max(1);
        let dt = T::one() / (inputs.controls.frequency_hz * T::of(f64::from(steps)));
        let mut start = State {
            phase_rad,
            ..State::default()
        };
        let weight = T::one() / T::of(f64::from(steps));
        let half = T::of(0.5);
        for _ in 0..iterations {
            let mut state = start;
            let mut mean = [T::zero(); 4];
            for _ in 0..steps {
                let before = state;
                self.step(Fidelity::TimeResolved, &mut state, inputs, dt)?;
                let (a, b) = (before.to_array(), state.to_array());
                for (m, (x, y)) in mean.iter_mut().zip(a.iter().zip(b.iter())) {
                    *m += weight * half * (*x + *y);
                }
            }
            start.u_m_s -= mean[0];
            start.w_m_s -= mean[1];
            start.q_rad_s -= mean[2];
            start.theta_rad -= mean[3];
        }
        Ok(start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ModelOptions, PhaseRule, SpanModel, SpanRule};

    fn both_ways<T: Real>(options: ModelOptions) -> (Model<T>, Result<Model<T>, ParamError>) {
        let mut params = Params::<T>::drosophila();
        params.options = options;
        (Model::new(params).unwrap(), Model::new_tabulated(params))
    }

    #[test]
    fn tabulated_models_equal_the_computed_ones() {
        let lumped = ModelOptions {
            span: SpanModel::Lumped,
            ..ModelOptions::FIRMWARE
        };
        let analysis_phase_firmware_span = ModelOptions {
            phase: PhaseRule::ANALYSIS,
            ..ModelOptions::FIRMWARE
        };
        for options in [
            ModelOptions::FIRMWARE,
            ModelOptions::default(),
            lumped,
            analysis_phase_firmware_span,
        ] {
            let (computed, tabulated) = both_ways::<f32>(options);
            assert_eq!(Ok(computed), tabulated, "f32 {options:?}");
            let (computed, tabulated) = both_ways::<f64>(options);
            assert_eq!(Ok(computed), tabulated, "f64 {options:?}");
        }
    }

    fn cached_steps_equal_uncached_steps<T: Real>(phase: PhaseRule) {
        let mut params = Params::<T>::drosophila();
        params.options.phase = phase;
        let model = Model::new(params).unwrap();
        let hover = params.nominal_controls;
        let mut cache = NodeFrameCache::new();
        let mut cached = State {
            q_rad_s: T::of(2.0),
            u_m_s: T::of(0.05),
            ..State::default()
        };
        let mut uncached = cached;
        // Held, then each control changed (offset and amplitude change the
        // frames; frequency and stroke plane do not), then back.
        let changes: [fn(&mut Controls<T>); 6] = [
            |_| {},
            |_| {},
            |c| c.stroke_offset_rad += T::of(0.01),
            |c| c.stroke_amplitude_rad -= T::of(0.02),
            |c| c.frequency_hz += T::of(3.0),
            |c| c.stroke_plane_angle_rad += T::of(0.05),
        ];
        for (k, change) in changes.iter().chain(changes.iter().rev()).enumerate() {
            let mut controls = hover;
            change(&mut controls);
            let inputs = Inputs::with_controls(controls);
            let dt = T::of(1e-3);
            model
                .step_cached(Fidelity::Averaged, &mut cached, &inputs, dt, &mut cache)
                .unwrap();
            model
                .step(Fidelity::Averaged, &mut uncached, &inputs, dt)
                .unwrap();
            for (a, b) in cached.to_array().iter().zip(uncached.to_array().iter()) {
                assert_eq!(a.to_f64().to_bits(), b.to_f64().to_bits(), "step {k}");
            }
        }
    }

    #[test]
    fn a_step_with_cached_frames_is_the_step_without() {
        cached_steps_equal_uncached_steps::<f32>(PhaseRule::FIRMWARE);
        cached_steps_equal_uncached_steps::<f64>(PhaseRule::ANALYSIS);
        // A rule too long to table evaluates as it goes, cache or not.
        cached_steps_equal_uncached_steps::<f64>(PhaseRule::Uniform { points: 40 });
    }

    #[test]
    fn untabulated_rules_are_refused_by_name() {
        let five_stations = ModelOptions {
            span: SpanModel::BladeElement {
                stations: 5,
                rule: SpanRule::GaussJacobi,
            },
            ..ModelOptions::FIRMWARE
        };
        let legendre_span = ModelOptions {
            span: SpanModel::BladeElement {
                stations: 3,
                rule: SpanRule::GaussLegendre,
            },
            ..ModelOptions::FIRMWARE
        };
        let seven_phases = ModelOptions {
            phase: PhaseRule::HalfStrokeGauss { points_per_half: 7 },
            ..ModelOptions::FIRMWARE
        };
        let refused = ParamError::OutOfRange(ParamField::SpanStations);
        assert_eq!(both_ways::<f32>(five_stations).1, Err(refused));
        assert_eq!(both_ways::<f64>(legendre_span).1, Err(refused));
        let refused = ParamError::OutOfRange(ParamField::PhasePoints);
        assert_eq!(both_ways::<f32>(seven_phases).1, Err(refused));
        // Another insect's span is computed by Model::new only.
        let mut params = Params::<f32>::drosophila();
        params.options = ModelOptions::FIRMWARE;
        params.morphology.r1 = 0.49;
        assert!(Model::new(params).is_ok());
        assert_eq!(
            Model::new_tabulated(params),
            Err(ParamError::OutOfRange(ParamField::SpanStations))
        );
    }
}
