//! The firmware's cold code, as non-generic `f32` functions: building a
//! model from its parameters and the scenario's eigenvalue lines.
//!
//! Generic code is compiled in the crate that instantiates it, at that
//! crate's optimization level. The firmware binary is optimized for speed
//! (the steps); this crate for size (the profile in the firmware's
//! Cargo.toml), so the set-up instantiated here costs less flash.
//!
//! What may live here: code that never reaches the steps' forces. A crate
//! optimized for size shares its generic instances, and the binary links
//! the shared copy of every `#[inline(never)]` generic function instead of
//! compiling its own: a trim or a step instantiated here would slow the
//! binary's steps (`Model::averaged_forces` and the RK4 steps are such
//! functions). Model construction and the eigen-solver reach none of them.
#![no_std]

use core::fmt::Write;
use dipteran_analysis::LinearModel;
use dipteran_core::{HaltereConfig, Model, ParamError, Params};

/// The reference scenario (`firmware/scenario.rs`), shared with the host
/// tests; the binary runs its parts.
#[allow(dead_code)]
#[path = "../../../scenario.rs"]
pub mod scenario;

/// `Model::new_tabulated(params)`: the model of validated `params` with the
/// compile-time quadratures.
#[inline(never)]
pub fn model(params: Params<f32>) -> Result<Model<f32>, ParamError> {
    Model::new_tabulated(params)
}

/// The scenario's `eig` and `eigh` lines of `linear` (`scenario::modes_lines`).
#[inline(never)]
pub fn modes_lines(
    out: &mut dyn Write,
    linear: &LinearModel<f32>,
    haltere: HaltereConfig<f32>,
) -> Result<(), scenario::ScenarioError> {
    scenario::modes_lines(out, linear, haltere)
}
