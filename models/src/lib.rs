//! Concrete gear trains declared with `gear_train!`.
//!
//! * [`tiltrotor`]: the report's gearbox, variants `rigid`, `compliant`, `slip`;
//! * [`oscillator`]: one inertia on a spring to ground (ω = √(k/J));
//! * [`two_stage`]: a two-stage reduction with an idler and a flexible output shaft;
//! * [`planetary`]: one planetary stage (sun driven, ring fixed, three planets), variants
//!   `rigid` and `compliant`;
//! * [`spur_pair`]: a spur pair whose mesh stiffness varies with the mesh phase, with a
//!   transmission error (variant `compliant`);
//! * [`driveline`]: a rear-wheel-drive car in one gear with an `open` or `locked`
//!   differential;
//! * [`launch`]: the driveline with a friction clutch between engine and gearbox, for a
//!   launch;
//! * [`clutch_pair`]: an engine and a load joined by a friction clutch with stick–slip;
//! * [`backlash_pair`]: a gear pair whose compliant mesh has backlash;
//! * [`lossy_pair`]: a gear pair whose mesh efficiency follows the power flow;
//! * [`shaft10`], [`shaft50`], [`shaft200`], [`shaft1000`]: a motor, a flexible shaft
//!   discretised into 10, 50, 200 or 1000 lumped inertias (`chain`), and a rotor;
//! * [`tiltrotor_drive`]: a V-22-class tiltrotor's drive system, two governed engines,
//!   freewheels, proprotor gearboxes with a final planetary, the rotors, and the cross-wing
//!   interconnect shaft with its mid-wing gearbox (variants `rigid`, `compliant`).

mod backlash_pair_train;
mod chain_train;
mod clutch_pair_train;
mod driveline_train;
mod launch_train;
mod lossy_pair_train;
mod oscillator_train;
mod planetary_train;
mod spur_pair_train;
mod tiltrotor_drive_train;
mod tiltrotor_train;
mod two_stage_train;

pub use backlash_pair_train::backlash_pair;
pub use chain_train::{shaft10, shaft50, shaft200, shaft1000};
pub use clutch_pair_train::clutch_pair;
pub use driveline_train::driveline;
pub use launch_train::launch;
pub use lossy_pair_train::lossy_pair;
pub use oscillator_train::oscillator;
pub use planetary_train::planetary;
pub use spur_pair_train::spur_pair;
pub use tiltrotor_drive_train::tiltrotor_drive;
pub use tiltrotor_train::tiltrotor;
pub use two_stage_train::two_stage;

use gearbox_core::{Catalog, TrainInfo, VariantVisitor};

pub use gearbox_core::LookupError;

gearbox_core::catalog! {
    /// The built-in trains as a [`Catalog`], the one the `gearbox` command serves.
    pub struct Builtin {
        tiltrotor,
        oscillator,
        two_stage,
        planetary,
        spur_pair,
        driveline,
        launch,
        clutch_pair,
        backlash_pair,
        lossy_pair,
        shaft10,
        shaft50,
        shaft200,
        tiltrotor_drive,
    }
}

/// Every built-in train.
pub const TRAINS: &[TrainInfo] = Builtin::TRAINS;

/// The built-in train of this name.
pub fn train(name: &str) -> Result<&'static TrainInfo, LookupError> {
    let builtin: &'static Builtin = &Builtin;
    builtin.train(name)
}

/// Call `visitor` with the named variant of the named built-in model (the default variant
/// when `variant` is `None`).
pub fn visit<V: VariantVisitor>(
    model: &str,
    variant: Option<&str>,
    visitor: V,
) -> Result<V::Output, LookupError> {
    Builtin.visit(model, variant, visitor)
}
