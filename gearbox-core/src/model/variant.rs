//! The trait every generated gear-train variant implements.
//!
//! A gear train declared with `gear_train!` yields one type per mesh treatment (its
//! *variants*). Each implements [`Model`] with its state dimension `N` as a const generic,
//! so solvers and Jacobians work on stack vectors of known size.
//!
//! The right-hand side is written once, generic over the scalar `D`: `f64` for simulation,
//! `DualSVec64<N>` for the state Jacobian, `Dual64` for a parameter sensitivity.

use num_dual::DualNum;

use super::info::Equations;
use super::params::ParamSet;
use super::structure::Structure;
use super::switches::{SwitchInfo, SwitchMode, SwitchValues};

/// Power balance terms of a model at one state (see [`Model::power`]).
///
/// The energy identity every generated model satisfies is
/// `dE/dt = input - dissipated`, with `E` from [`Model::energy`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Power<D> {
    /// Power delivered by the torque inputs, `Σ u·Ω` over the driven bodies (W).
    pub input: D,
    /// Power removed by dampers, damped shafts and meshes, slipping contacts and friction (W).
    pub dissipated: D,
}

/// A generated gear-train variant with `N` states.
///
/// Implemented by the code `gear_train!` generates; the methods are also callable by hand.
/// `p` is the parameter vector in the order of [`ParamSet::INFO`] (see
/// [`ParamSet::values`]), `x` the state, `u` the inputs in the order of [`Model::INPUTS`].
pub trait Model<const N: usize>: Copy + Default + core::fmt::Debug + Send + Sync + 'static {
    /// The train's parameter struct (shared by all its variants).
    type Params: ParamSet;

    /// The train's name, e.g. `"tiltrotor"`.
    const TRAIN: &'static str;
    /// The variant's name, e.g. `"rigid"`.
    const VARIANT: &'static str;
    /// State names in state order, e.g. `"speed(input)"`, `"deflection(shaft)"`.
    const STATES: [&'static str; N];
    /// SI unit of each state.
    const STATE_UNITS: [&'static str; N];
    /// Input names, in the order `u` is passed.
    const INPUTS: &'static [&'static str];
    /// Output names, in the order of [`Model::output`]'s index.
    const OUTPUTS: &'static [&'static str];
    /// SI unit of each output.
    const OUTPUT_UNITS: &'static [&'static str];

    /// The state equations `ẋ = f(x, u; p)`.
    fn rhs<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; N], u: &[D]) -> [D; N];

    /// Output `index` (a linear combination of angles and speeds, so `D = 0`).
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, index: usize, p: &[D], x: &[D; N]) -> D;

    /// Stored energy: kinetic `½ΣJᵢΩᵢ²` over all bodies plus `½Σk d²` over all springs (J).
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; N]) -> D;

    /// Input and dissipated power, computed element by element from the declaration.
    fn power<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; N], u: &[D]) -> Power<D>;

    /// The equations as readable text.
    fn equations(&self) -> Equations;

    /// Reflected inertias and linear springs, for undamped modal analysis.
    fn structure(&self, p: &[f64]) -> Structure;

    /// Named linear quantities of the state, each a row over the states: `speed(BODY)` for
    /// every body (a body joined to others turns at a combination of its block's
    /// coordinates) and `deflection(ELEMENT)` for every spring (one that closes a loop is a
    /// combination of the deflection states). Initial states are given by these names.
    fn quantities(&self, p: &[f64]) -> Vec<(&'static str, Vec<(usize, f64)>)> {
        let _ = p;
        Vec::new()
    }

    /// The meshes and planetary sets declared with tooth counts, at parameters `p` (see
    /// [`mesh_frequencies`](super::toothed::mesh_frequencies)); empty without any.
    fn meshes(&self, p: &[f64]) -> Vec<super::toothed::ToothedMesh> {
        let _ = p;
        Vec::new()
    }

    /// The structural sparsity of the state Jacobian: the states each equation reads, in
    /// every mode of the switching elements (`gear_train!` derives it; an entry outside it
    /// is structurally zero). `None`: not known, every entry may be nonzero (the default, for
    /// hand-written models). Large models use it for the Jacobian by column colouring and
    /// the stiff solver's banded LU ([`JacobianPlan`](super::sparse_jacobian::JacobianPlan)).
    const SPARSITY: Option<crate::linalg::sparsity::Sparsity> = None;

    /// The switching elements (clutches, brakes, freewheels, lossy meshes, backlash
    /// contacts), in declaration order; empty for a smooth model.
    const SWITCHES: &'static [SwitchInfo] = &[];

    /// The state equations in `mode`: sliding elements with their kinetic torque, stuck ones
    /// as constraints whose torques are solved together, backlash contacts by their phase.
    /// For a smooth model the same as [`rhs`](Self::rhs).
    #[inline]
    fn rhs_in<D: DualNum<Primitive = f64> + Copy>(
        &self,
        p: &[D],
        x: &[D; N],
        u: &[D],
        mode: &SwitchMode,
    ) -> [D; N] {
        let _ = mode;
        self.rhs(p, x, u)
    }

    /// Input and dissipated power in `mode`.
    fn power_in<D: DualNum<Primitive = f64> + Copy>(
        &self,
        p: &[D],
        x: &[D; N],
        u: &[D],
        mode: &SwitchMode,
    ) -> Power<D> {
        let _ = mode;
        self.power(p, x, u)
    }

    /// Output `index` in `mode` (an element's transmitted torque depends on it).
    fn output_in<D: DualNum<Primitive = f64> + Copy>(
        &self,
        index: usize,
        p: &[D],
        x: &[D; N],
        u: &[D],
        mode: &SwitchMode,
    ) -> D {
        let _ = (u, mode);
        self.output(index, p, x)
    }

    /// The values the mode logic needs of every switching element, in `mode`, written to
    /// `out` (one per [`SWITCHES`](Self::SWITCHES) entry).
    fn switch_values(
        &self,
        p: &[f64],
        x: &[f64; N],
        u: &[f64],
        mode: &SwitchMode,
        out: &mut [SwitchValues],
    ) {
        let _ = (p, x, u, mode, out);
    }

    /// Every declared friction and spring law evaluated alone at the state: its argument,
    /// value and slope (to name the law behind a NaN or ∞ in `f` or its Jacobian). Empty for
    /// a model written by hand.
    fn laws(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> Vec<super::laws::LawValue> {
        let _ = (p, x, u);
        Vec::new()
    }

    /// Index of the named output, if declared.
    fn output_index(&self, name: &str) -> Option<usize> {
        Self::OUTPUTS.iter().position(|o| *o == name)
    }

    /// Index of the named input, if declared.
    fn input_index(&self, name: &str) -> Option<usize> {
        Self::INPUTS.iter().position(|o| *o == name)
    }
}
