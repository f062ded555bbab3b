//! The trait every generated gear-train variant implements.
//!
//! A gear train declared with `gear_train!` yields one type per mesh treatment (its
//! *variants*). Each implements [`Model`] with its state dimension `N` as a const generic,
//! so solvers and Jacobians work on stack vectors of known size.
//!
//! The right-hand side is written once, generic over the scalar `D`: `f64` for simulation,
//! `DualSVec64<N>` for the state Jacobian, `Dual64` for a parameter sensitivity.

use nalgebra::DMatrix;
use num_dual::DualNum;

use crate::params::ParamSet;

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

/// Readable form of a variant's generated equations (what `gearbox equations` prints).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Equations {
    /// `(symbol, meaning)` for every state, e.g. `("q2", "deflection(shaft) = angle(input) - angle(gear2)")`.
    pub states: &'static [(&'static str, &'static str)],
    /// Auxiliary definitions used by the equations (reflected inertias, element forces).
    pub definitions: &'static [&'static str],
    /// One line per state, `q1' = …`, in state order.
    pub derivatives: &'static [&'static str],
    /// One line per declared output, `twist = …`, in the state symbols.
    pub outputs: &'static [&'static str],
}

/// One linear spring of a variant's structure: its deflection state, stiffness and direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Index of the deflection state in the state vector; `None` for a spring that closes a
    /// loop (its deflection is a combination of the deflection states).
    pub state: Option<usize>,
    /// Stiffness (N·m/rad for shafts, N/m for meshes).
    pub stiffness: f64,
    /// Rate of the deflection as a row over the speed states: `ḋ = Σ w[j]·x[speed_states[j]]`.
    pub w: Vec<f64>,
}

/// The conservative mechanical structure of a variant, for undamped modal analysis: the
/// mass matrix over the speed states and the linear springs between them.
///
/// With `M = mass` and `K = Σ k·wᵀw` (over every spring, also those that close loops), the
/// undamped modes solve `K φ = ω² M φ`. `M` is diagonal when every block of the train has
/// one degree of freedom (then `M = diag(inertia)`); a planetary set or a differential with
/// several free members couples its coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// Indices of the speed states (block coordinates), in state order.
    pub speed_states: Vec<usize>,
    /// The diagonal of [`mass`](Self::mass): each speed state's own reflected inertia.
    pub inertia: Vec<f64>,
    /// The symmetric, positive definite mass matrix over the speed states (kinetic energy
    /// `½ νᵀ M ν`).
    pub mass: DMatrix<f64>,
    /// The linear springs (shafts, springs to ground, compliant meshes).
    pub springs: Vec<Spring>,
}

impl Structure {
    /// A structure from its diagonal inertias, the off-diagonal mass entries `(i, j, m_ij)`
    /// (`i < j`, mirrored) and the springs.
    pub fn new(
        speed_states: Vec<usize>,
        inertia: Vec<f64>,
        off_diagonal: &[(usize, usize, f64)],
        springs: Vec<Spring>,
    ) -> Self {
        let n = inertia.len();
        let mut mass = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&inertia));
        for &(i, j, m) in off_diagonal {
            if i < n && j < n {
                mass[(i, j)] = m;
                mass[(j, i)] = m;
            }
        }
        Structure {
            speed_states,
            inertia,
            mass,
            springs,
        }
    }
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

    /// Index of the named output, if declared.
    fn output_index(&self, name: &str) -> Option<usize> {
        Self::OUTPUTS.iter().position(|o| *o == name)
    }

    /// Index of the named input, if declared.
    fn input_index(&self, name: &str) -> Option<usize> {
        Self::INPUTS.iter().position(|o| *o == name)
    }
}

/// A variant of any state dimension, passed to [`VariantVisitor::visit`]: the generated
/// `visit` function of a train turns a variant *name* into a call with the concrete type,
/// so the command line can dispatch on strings while every analysis stays monomorphic.
pub trait VariantVisitor {
    /// What the visit returns.
    type Output;
    /// Called with the concrete variant.
    fn visit<M: Model<N>, const N: usize>(self, model: M) -> Self::Output;
}

/// Description of a variant, for listings (`gearbox models`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VariantInfo {
    /// Variant name.
    pub name: &'static str,
    /// State names in order.
    pub states: &'static [&'static str],
    /// One-line description of the mesh treatment.
    pub doc: &'static str,
}

/// Description of a declared train, for listings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainInfo {
    /// Train name.
    pub name: &'static str,
    /// The train's doc comment.
    pub doc: &'static str,
    /// Its variants, the first being the default.
    pub variants: &'static [VariantInfo],
    /// Its parameters with defaults and units.
    pub params: &'static [crate::params::ParamInfo],
    /// Its inputs.
    pub inputs: &'static [&'static str],
    /// Its outputs.
    pub outputs: &'static [&'static str],
}
