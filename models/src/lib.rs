//! Concrete gear trains declared with `gear_train!`.
//!
//! * [`tiltrotor`]: the report's gearbox, variants `rigid`, `compliant`, `slip`;
//! * [`oscillator`]: one inertia on a spring to ground (ω = √(k/J));
//! * [`two_stage`]: a two-stage reduction with an idler and a flexible output shaft;
//! * [`planetary`]: one planetary stage (sun driven, ring fixed, three planets), variants
//!   `rigid` and `compliant`;
//! * [`driveline`]: a rear-wheel-drive car in one gear with an `open` or `locked`
//!   differential;
//! * [`launch`]: the driveline with a friction clutch between engine and gearbox, for a
//!   launch;
//! * [`clutch_pair`]: an engine and a load joined by a friction clutch with stick–slip;
//! * [`backlash_pair`]: a gear pair whose compliant mesh has backlash;
//! * [`lossy_pair`]: a gear pair whose mesh efficiency follows the power flow;
//! * [`shaft10`], [`shaft50`], [`shaft200`]: a motor, a flexible shaft discretised into 10,
//!   50 or 200 lumped inertias (`chain`), and a rotor.

mod backlash_pair_train;
mod chain_train;
mod clutch_pair_train;
mod driveline_train;
mod launch_train;
mod lossy_pair_train;
mod oscillator_train;
mod planetary_train;
mod tiltrotor_train;
mod two_stage_train;

pub use backlash_pair_train::backlash_pair;
pub use chain_train::{shaft10, shaft50, shaft200};
pub use clutch_pair_train::clutch_pair;
pub use driveline_train::driveline;
pub use launch_train::launch;
pub use lossy_pair_train::lossy_pair;
pub use oscillator_train::oscillator;
pub use planetary_train::planetary;
pub use tiltrotor_train::tiltrotor;
pub use two_stage_train::two_stage;

use gearbox_core::{TrainInfo, VariantVisitor};

/// Every built-in train.
pub const TRAINS: &[TrainInfo] = &[
    tiltrotor::INFO,
    oscillator::INFO,
    two_stage::INFO,
    planetary::INFO,
    driveline::INFO,
    launch::INFO,
    clutch_pair::INFO,
    backlash_pair::INFO,
    lossy_pair::INFO,
    shaft10::INFO,
    shaft50::INFO,
    shaft200::INFO,
];

/// Why a model or variant name was not found.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LookupError {
    /// No train of that name.
    #[error("unknown model `{name}` (models: {known})")]
    Model {
        /// The name asked for.
        name: String,
        /// Known models.
        known: String,
    },
    /// The train has no variant of that name.
    #[error("model `{model}` has no variant `{name}` (variants: {known})")]
    Variant {
        /// The model.
        model: String,
        /// The name asked for.
        name: String,
        /// Known variants.
        known: String,
    },
}

/// The train of this name.
pub fn train(name: &str) -> Result<&'static TrainInfo, LookupError> {
    TRAINS
        .iter()
        .find(|t| t.name == name)
        .ok_or_else(|| LookupError::Model {
            name: name.to_string(),
            known: TRAINS.iter().map(|t| t.name).collect::<Vec<_>>().join(", "),
        })
}

/// Call `visitor` with the named variant of the named model (the default variant when
/// `variant` is `None`).
pub fn visit<V: VariantVisitor>(
    model: &str,
    variant: Option<&str>,
    visitor: V,
) -> Result<V::Output, LookupError> {
    let info = train(model)?;
    let v = variant.unwrap_or(info.variants[0].name);
    let out = match info.name {
        "tiltrotor" => tiltrotor::visit(v, visitor),
        "oscillator" => oscillator::visit(v, visitor),
        "two_stage" => two_stage::visit(v, visitor),
        "planetary" => planetary::visit(v, visitor),
        "driveline" => driveline::visit(v, visitor),
        "launch" => launch::visit(v, visitor),
        "clutch_pair" => clutch_pair::visit(v, visitor),
        "backlash_pair" => backlash_pair::visit(v, visitor),
        "lossy_pair" => lossy_pair::visit(v, visitor),
        "shaft10" => shaft10::visit(v, visitor),
        "shaft50" => shaft50::visit(v, visitor),
        "shaft200" => shaft200::visit(v, visitor),
        _ => None,
    };
    out.ok_or_else(|| LookupError::Variant {
        model: model.to_string(),
        name: v.to_string(),
        known: info
            .variants
            .iter()
            .map(|v| v.name)
            .collect::<Vec<_>>()
            .join(", "),
    })
}
