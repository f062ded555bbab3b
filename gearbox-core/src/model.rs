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

/// The most switching elements (clutches, brakes, freewheels, lossy meshes, backlash
/// contacts) a train may have: a [`SwitchMode`] is a fixed array of this size.
pub const MAX_SWITCHES: usize = 32;

/// What kind of switching element a [`SwitchInfo`] describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SwitchKind {
    /// A friction clutch between two bodies, or a brake (a clutch to ground): kinetic and
    /// static torque capacities; stuck, sliding either way, or free (no capacity).
    Clutch,
    /// A one-way clutch: locked while the driving side would overrun the driven one, else
    /// free to overrun (with an optional drag and holding capacity in that direction).
    Freewheel,
    /// A rigid mesh with efficiencies by the direction of power flow, which can self-lock.
    Lossy,
    /// A contact with play (a compliant mesh or a shaft with backlash).
    Backlash,
}

/// A switching element of a variant, for the mode logic and listings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SwitchInfo {
    /// The element's name as declared.
    pub name: &'static str,
    /// Its kind.
    pub kind: SwitchKind,
    /// A backlash whose damping is limited by its spring torque (`contact: limited`);
    /// `false` for every other element.
    pub limited: bool,
}

/// The phase of one switching element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Phase {
    /// Sliding (clutch), rolling (lossy mesh) or in contact (backlash) in the positive sense:
    /// slip > 0, or deflection beyond +b/2.
    #[default]
    Forward,
    /// The same in the negative sense.
    Backward,
    /// Held: the slip is zero and the element is a rigid constraint whose torque is its
    /// multiplier (a locked clutch or freewheel, a self-locked lossy mesh).
    Stuck,
    /// Transmits nothing: a clutch without capacity, a backlash inside its gap.
    Free,
}

/// The discrete state of a variant: one [`Phase`] per switching element (in the order of
/// [`Model::SWITCHES`]) and a branch of its law within the phase: for a lossy mesh which
/// side drives (0: gear `a`, power flowing a → b; 1: gear `b`), for a backlash in contact
/// which piece of its contact law acts (0: spring plus damper; 1: clipped at zero, or, with
/// `contact: limited`, twice the spring torque; 2: clipped), so that the equations are smooth
/// within a mode and every kink is an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SwitchMode {
    len: u8,
    phase: [Phase; MAX_SWITCHES],
    branch: [u8; MAX_SWITCHES],
}

impl Default for SwitchMode {
    fn default() -> Self {
        SwitchMode::new(0)
    }
}

impl SwitchMode {
    /// `n` elements, all [`Phase::Forward`], gear `a` driving.
    pub fn new(n: usize) -> Self {
        SwitchMode {
            len: n.min(MAX_SWITCHES) as u8,
            phase: [Phase::Forward; MAX_SWITCHES],
            branch: [0; MAX_SWITCHES],
        }
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The phase of element `i` ([`Phase::Forward`] beyond the last).
    #[inline]
    pub fn phase(&self, i: usize) -> Phase {
        self.phase.get(i).copied().unwrap_or_default()
    }

    /// Set the phase of element `i`.
    pub fn set_phase(&mut self, i: usize, p: Phase) {
        if i < self.len() {
            self.phase[i] = p;
        }
    }

    /// Lossy mesh `i`: whether gear `a` drives (branch 0).
    #[inline]
    pub fn a_drives(&self, i: usize) -> bool {
        self.branch(i) == 0
    }

    /// Set which side of lossy mesh `i` drives.
    pub fn set_a_drives(&mut self, i: usize, a: bool) {
        self.set_branch(i, if a { 0 } else { 1 });
    }

    /// The branch of element `i`'s law (see the type's documentation).
    #[inline]
    pub fn branch(&self, i: usize) -> u8 {
        self.branch.get(i).copied().unwrap_or(0)
    }

    /// Set the branch of element `i`.
    pub fn set_branch(&mut self, i: usize, b: u8) {
        if i < self.len() {
            self.branch[i] = b;
        }
    }

    /// The phases, in element order.
    pub fn phases(&self) -> &[Phase] {
        &self.phase[..self.len()]
    }
}

/// What the mode logic needs of one switching element at a state, in a mode (see
/// [`Model::switch_values`]). Units are those of the element: N·m and rad/s for clutches,
/// brakes, freewheels and lossy meshes (referred to gear `a`), N or N·m and m or rad for a
/// backlash contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwitchValues {
    /// Clutch, brake, freewheel: the slip speed `w·Ω` (first body minus second); lossy
    /// mesh: the speed of gear `a` relative to its housing; backlash: the deflection.
    pub slip: f64,
    /// Its time derivative in this mode.
    pub slip_rate: f64,
    /// The torque the element transmits along its direction: the constraint torque when
    /// [`Phase::Stuck`], the friction torque when sliding; lossy mesh: the loss torque
    /// referred to gear `a` (the one stuck would need, when stuck); backlash: the contact
    /// force.
    pub force: f64,
    /// Kinetic (sliding) capacity at this slip speed, ≥ 0; backlash: the spring's part of
    /// the contact force.
    pub kinetic: f64,
    /// When stuck, the element holds while `lower ≤ force ≤ upper` (a clutch `±` its static
    /// capacity; a freewheel `[−overrun capacity, +∞)`; a lossy mesh the band its efficiencies
    /// allow for the torque gear `a` receives).
    pub lower: f64,
    /// See [`lower`](Self::lower).
    pub upper: f64,
    /// Clutch: engaged (static capacity > 0); otherwise free.
    pub engaged: bool,
    /// Lossy mesh: the torque gear `a` receives, whose sign along the motion decides which
    /// side drives; backlash: the damper's part of the contact force.
    pub drive: f64,
    /// Backlash: half the play.
    pub half_gap: f64,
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
