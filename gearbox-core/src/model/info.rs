//! What a train and its variants say about themselves: the readable equations, the
//! listings of `gearbox models`, and the visitor that turns a variant's name into its type.

use super::params::ParamInfo;
use super::variant::Model;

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
    pub params: &'static [ParamInfo],
    /// Its inputs.
    pub inputs: &'static [&'static str],
    /// Its outputs.
    pub outputs: &'static [&'static str],
}
