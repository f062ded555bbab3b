//! # gearbox
//!
//! Torsional dynamics of gear trains. Declare a train once with [`gear_train!`]; the macro
//! derives the minimal states (rigid meshes eliminated into clusters with reflected
//! inertias, one deflection per spring) and generates the state equations, generic over
//! the scalar type, for every mesh treatment the declaration lists (`rigid`, `compliant`,
//! `slip`). Dual numbers then give exact Jacobians, and [`gearbox_core`] does the rest.
//!
//! The documentation of [`gear_train!`] is the grammar of the declaration language. The
//! mathematics the macro implements and the report study the first model comes from are
//! in [`docs`].
//!
//! ```
//! use gearbox::{gear_train, Model, ParamSet};
//!
//! gear_train! {
//!     /// A motor driving a load through one gear pair and a flexible shaft.
//!     pub train drive {
//!         /// Motor inertia [kg·m²]
//!         param j_m = 0.01;
//!         /// Load inertia [kg·m²]
//!         param j_l = 0.5;
//!         /// Pinion and gear radii [m]
//!         param r_p = 0.02;
//!         param r_g = 0.08;
//!         /// Gear inertia [kg·m²]
//!         param j_g = 0.05;
//!         /// Shaft stiffness [N·m/rad]
//!         param k = 400.0;
//!         /// Motor torque [N·m]
//!         input t_m;
//!
//!         body motor { inertia: j_m }
//!         body gear { inertia: j_g }
//!         body load { inertia: j_l }
//!         mesh pair: motor(r_p) -> gear(r_g);
//!         shaft shaft: gear -> load { stiffness: k }
//!         torque t_m -> motor;
//!         output twist = angle(gear) - angle(load);
//!     }
//! }
//!
//! // States: the motor cluster's speed, the load's speed, the shaft's deflection.
//! assert_eq!(drive::Rigid::STATES, ["speed(motor)", "speed(load)", "deflection(shaft)"]);
//! let p = drive::Params::default().values();
//! // At rest, a motor torque accelerates the cluster as T/M, M = j_m + j_g·(r_p/r_g)².
//! let f = drive::Rigid.rhs(&p, &[0.0, 0.0, 0.0], &[1.0]);
//! assert!((f[0] - 1.0 / (0.01 + 0.05 / 16.0)).abs() < 1e-12);
//! ```

extern crate self as gearbox;

pub mod bench;
pub mod cli;
pub mod conformance;
pub mod drive_study;
pub mod docs {
    //! The project's documents, the markdown files of `docs/` rendered here:
    //!
    //! * [`mathematics`]: what `gear_train!` derives and the engine computes (states,
    //!   constraint blocks, the deflection basis, the energy identity, modes, events);
    //! * [`tiltrotor_report`]: the source study, its equations and tables, and what
    //!   `gearbox report` corrects;
    //! * the grammar of the declaration language is the documentation of
    //!   [`gear_train!`](crate::gear_train).

    pub mod mathematics {
        #![doc = include_str!("../docs/mathematics.md")]
    }

    pub mod tiltrotor_report {
        #![doc = include_str!("../docs/tiltrotor-report.md")]
    }
}
pub mod figures;
pub mod output;
pub mod plot;
pub mod study;
pub mod tube;

pub use gearbox_core::*;
/// The built-in gear trains (the report's tiltrotor gearbox and others).
pub use gearbox_models as models;
#[doc(no_inline)]
pub use nalgebra;
#[doc(no_inline)]
pub use num_dual;
