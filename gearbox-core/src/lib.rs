//! # gearbox-core
//!
//! What an engineer does with a gear-train model: the [`Model`] trait that `gear_train!`
//! generates, exact derivatives through num-dual ([`jacobian_x`], [`jacobian_u`],
//! [`sensitivity`]), solvers ([`ode45`] as MATLAB's, [`dopri5`], the stiff [`rodas`]),
//! equilibria, linearisation, transfer functions, poles and zeros, damping, Bode data, step
//! metrics and modal analysis. One algorithm per file, named after the math.
//!
//! ```
//! use gearbox_core::nalgebra::SVector;
//! use gearbox_core::*;
//!
//! gear_train! {
//!     /// One inertia on a damped torsional spring to ground.
//!     pub train rotor {
//!         /// Inertia [kg·m²]
//!         param j = 0.5;
//!         /// Stiffness [N·m/rad]
//!         param k = 200.0;
//!         /// Damping [N·m·s/rad]
//!         param c = 1.0;
//!         /// Torque [N·m]
//!         input t;
//!         body disc { inertia: j }
//!         shaft spring: disc -> ground { stiffness: k, damping: c }
//!         torque t -> disc;
//!         output angle = angle(disc);
//!     }
//! }
//!
//! let params = rotor::Params::default();
//! let m = rotor::Default;
//! // Simulate a unit step with MATLAB's ode45 defaults.
//! let plant = Plant::new(m, params.values(), vec![1.0]);
//! let sol = ode45(&plant, 0.0, 2.0, SVector::zeros(), &Ode45Options::matlab()).unwrap();
//! assert_eq!(sol.t.len(), 1 + 4 * sol.stats.steps); // Refine = 4 output
//! // Equilibrium and linearisation: the static deflection is T/k.
//! let eq = equilibrium(&m, &params, &[1.0], &EquilibriumOptions::default()).unwrap();
//! assert!((eq.x[1] - 1.0 / 200.0).abs() < 1e-12);
//! let ss = linearize(&m, &params, &eq.x, &[1.0], "angle").unwrap();
//! let tf = TransferFunction::from_state_space(&ss).unwrap();
//! // 1/(j s² + c s + k): ωn = √(k/j) = 20 rad/s, ζ = c/(2√(kj)) = 0.05.
//! let d = dominant(tf.poles()).unwrap();
//! assert!((d.wn - 20.0).abs() < 1e-9 && (d.zeta - 0.05).abs() < 1e-12);
//! assert!((tf.dc_gain() - 1.0 / 200.0).abs() < 1e-15);
//! ```

pub mod block_solve;
pub mod catalog;
pub mod complementarity;
pub mod constrained;
pub mod derivatives;
pub mod model;
pub mod params;
pub mod system;

// Solvers.
pub mod dopri5;
pub mod dormand_prince;
pub mod guards;
pub mod hybrid;
pub mod illinois;
pub mod initial;
pub mod lu;
pub mod ode45;
pub mod reference_problems;
pub mod rodas;
pub mod solver;
pub mod switching;

// Inputs.
pub mod signal;

// Linear analysis.
pub mod bode;
pub mod damp;
pub mod equilibrium;
pub mod error;
pub mod frequency_response;
pub mod linear_step;
pub mod linearize;
pub mod linearize_mode;
pub mod modal;
pub mod parameter_sweep;
pub mod polynomial;
pub mod step_metrics;
pub mod transfer_function;
pub mod verify;

// --- solver re-exports (solver work adds here) ---
pub use dopri5::{Dopri5Options, dopri5, dopri5_observed};
pub use ode45::{Ode45Options, ode45, ode45_observed};
pub use rodas::{RodasOptions, rodas, rodas_observed};
pub use solver::{
    DenseOutput, DenseStep, Interpolant, NoObserver, Solution, SolveError, Stats, StepControl,
    StepObserver,
};

// --- analysis re-exports (analysis work adds here) ---
pub use bode::{Bode, Resonance, auto_grid, bode, log_grid};
pub use damp::{PoleDamping, damp, dominant, dominant_by_report_method, dominant_pair};
pub use equilibrium::{Equilibrium, EquilibriumOptions, equilibrium, newton};
pub use error::AnalysisError;
pub use frequency_response::{FrequencyResponse, dc_gains, pole_grid};
pub use linear_step::{StepResponse, matlab_step_grid, report_step, step_response, zoh};
pub use linearize::{
    StateSpace, default_output, linearize, linearize_at_equilibrium, linearize_outputs,
};
pub use linearize_mode::{
    ModeLinearization, consistent_equilibrium, describe as describe_mode, equilibrium_in_mode,
    linearize_mode, linearize_mode_outputs,
};
pub use modal::{DampedMode, ModalAnalysis, Mode, Normalization, damped_modes, undamped_modes};
pub use parameter_sweep::{SweepError, SweepPoint, parameter_sweep, sweep_values};
pub use polynomial::{Polynomial, eigenvalues};
pub use step_metrics::report as report_metrics;
pub use step_metrics::{
    AccurateMetrics, AccurateOptions, Extremum, ReportMetrics, StepInfo, StepInfoOptions, accurate,
    accurate_with_slope, findpeaks, refine_grid, stepinfo,
};
pub use transfer_function::TransferFunction;

// --- verify re-exports ---
pub use verify::{
    EquationCheck, VerifyError, VerifyOptions, VerifyReport, verify_jacobian, verify_rhs,
};

pub use catalog::{Catalog, LookupError};
pub use derivatives::{
    energy_residual, energy_residual_in, jacobian_u, jacobian_u_in, jacobian_x, jacobian_x_in,
    output_row, rhs, sensitivity,
};
pub use model::{
    Equations, MAX_SWITCHES, Model, Phase, Power, Spring, Structure, SwitchInfo, SwitchKind,
    SwitchMode, SwitchValues, TrainInfo, VariantInfo, VariantVisitor,
};
pub use params::{ParamError, ParamInfo, ParamKind, ParamSet};
pub use signal::{Signal, SignalError, Table};

// --- switching and time ---
pub use complementarity::{ModeError, ModeOptions};
pub use hybrid::{
    Event, EventKind, Method, SignalPlant, SimError, SimOptions, Trajectory, simulate,
};
pub use initial::{InitialError, initial_state, initial_state_from};
pub use switching::natural_mode;
pub use system::{FnSystem, OdeSystem, Plant};

#[doc(no_inline)]
pub use nalgebra;
#[doc(no_inline)]
pub use num_dual;

/// Paths the generated code uses. Not public API.
#[doc(hidden)]
pub mod __private {
    pub use crate::block_solve::solve_spd;
    pub use crate::constrained::constrained;
    pub use crate::model::{
        Equations, Model, Phase, Power, Spring, Structure, SwitchInfo, SwitchKind, SwitchMode,
        SwitchValues, TrainInfo, VariantInfo, VariantVisitor,
    };
    pub use crate::params::{
        ParamError, ParamInfo, ParamKind, ParamSet, check_expression, check_param,
    };
    pub use crate::switching::{backlash_branch, natural_mode, natural_phase, switch_values_of};
    pub use core::{
        clone::Clone, default::Default, fmt::Debug, marker::Copy, option::Option, result::Result,
        stringify,
    };
    pub use gearbox_macros::gear_train_impl;
    pub use num_dual::{Dual64, DualNum};
    pub use std::{string::String, vec::Vec};
}

// The grammar reference is the macro's documentation, so that `gear_train!`'s page, here and
// re-exported by the `gearbox` facade, is the grammar itself (its examples run as doctests).
#[doc = include_str!("../../gearbox-macros/src/grammar.md")]
#[macro_export]
macro_rules! gear_train {
    ($($tt:tt)*) => {
        $crate::__private::gear_train_impl! { $crate; $($tt)* }
    };
}
