//! The model: what `gear_train!` generates and what is computed from it directly.
//!
//! * [`variant`]: the [`Model`] trait every generated variant implements, and its
//!   [`Power`] balance;
//! * [`switches`]: switching elements, their [`Phase`]s and the [`SwitchMode`] of a variant;
//! * [`structure`]: the mass matrix and linear springs for modal analysis;
//! * [`switching_terms`]: where the switching elements' torques act, in words;
//! * [`stuck_constraints`]: the constraints of a mode's stuck elements and the structure of
//!   the mode;
//! * [`info`]: readable equations and the listings of trains and variants;
//! * [`params`]: the generated parameter sets ([`ParamSet`](params::ParamSet)) and their
//!   validation;
//! * [`derivatives`]: exact Jacobians and sensitivities through num-dual;
//! * [`sparse_jacobian`]: the exact Jacobian of a large model in its sparsity pattern, by
//!   column colouring;
//! * [`initial`]: initial states by name (`speed(BODY)`, `deflection(ELEMENT)`);
//! * [`toothed`]: tooth counts and mesh frequencies.

pub mod catalog;
pub mod derivatives;
pub mod info;
pub mod initial;
pub mod laws;
pub mod params;
pub mod sparse_jacobian;
pub mod structure;
pub mod stuck_constraints;
pub mod switches;
pub mod switching_terms;
pub mod toothed;
pub mod variant;

pub use info::{Equations, TrainInfo, VariantInfo, VariantVisitor};
pub use laws::LawValue;
pub use structure::{Spring, Structure};
pub use switches::{MAX_SWITCHES, Phase, SwitchInfo, SwitchKind, SwitchMode, SwitchValues};
pub use toothed::{ToothedKind, ToothedMesh, mesh_frequencies};
pub use variant::{Model, Power};
