//! # gearbox-core
//!
//! What an engineer does with a gear-train model: the [`Model`] trait that `gear_train!`
//! generates, exact derivatives through num-dual ([`jacobian_x`], [`jacobian_u`],
//! [`sensitivity`]), solvers ([`ode45`](fn@ode45) as MATLAB's, [`dopri5`](fn@dopri5), the stiff
//! [`rodas`](fn@rodas)),
//! equilibria, linearisation, transfer functions, poles and zeros, damping, Bode data, step
//! metrics and modal analysis.
//!
//! One folder per job, one algorithm per file, named after the math; everything a user calls
//! is also re-exported here, flat:
//!
//! | folder | what lives there |
//! |---|---|
//! | [`model`](mod@model) | the [`Model`] trait, switching elements, parameters, exact derivatives, initial states |
//! | [`ode`](mod@ode) | the solvers ([`ode45`](mod@ode::ode45), [`dopri5`](mod@ode::dopri5), [`rodas`](mod@ode::rodas)), the Dormand–Prince tableau, what the solvers share |
//! | [`signal`](mod@signal) | input signals `u(t)` |
//! | [`hybrid`](mod@hybrid) | simulation with switching elements: modes, constraint torques, events |
//! | [`equilibrium`](mod@equilibrium) | equilibria by damped Newton, also in a mode |
//! | [`law_math`](mod@law_math) | the functions a law calls (`tanh`, `powf`, `min`, …), finite with exact derivatives on f64 and every dual number |
//! | [`campbell`](mod@campbell) | shaft and mesh orders, operating points at a speed, Campbell diagrams and critical speeds |
//! | [`linear`](mod@linear) | linearisation, transfer functions, polynomials, Bode, damping, modes, linear step responses |
//! | [`periodic`](mod@periodic) | periodic steady states by shooting, Floquet multipliers and stability, harmonics, continuation |
//! | [`spectrum`](mod@spectrum) | amplitude spectra: the FFT, windows, peaks between bins, orders, resampling, waterfalls |
//! | [`step_metrics`](mod@step_metrics) | metrics of a step response: the report's, MATLAB's `stepinfo`, accurate ones |
//! | [`fit`](mod@fit) | nonlinear least squares: Levenberg–Marquardt, parameter transforms, covariance, intervals, identifiability |
//! | [`verify`](mod@verify) | a model checked against equations derived by hand |
//! | [`montecarlo`](mod@montecarlo) | parameter studies by sampling: per-sample generators, distributions, the step run per sample, statistics |
//! | [`parallel`](mod@parallel) | work split over threads, results in the order of the work |
//! | [`linalg`](mod@linalg), [`roots`](mod@roots) | LU, elimination, eigenvalues; Brent and Illinois root finders |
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

// One folder per job (each `mod.rs` says what lives there).
pub mod campbell;
pub mod equilibrium;
pub mod error;
pub mod fit;
pub mod hybrid;
pub mod law_math;
pub mod linalg;
pub mod linear;
pub mod model;
pub mod montecarlo;
pub mod ode;
pub mod operating_point;
pub mod parallel;
pub mod periodic;
pub mod roots;
#[cfg(feature = "serde")]
pub mod serialize;
pub mod signal;
pub mod spectrum;
pub mod step_metrics;
pub mod verify;

// The module paths of the flat layout before the folders, so that code written against
// them (`gearbox_core::lu::Lu`, `gearbox::switching::natural_phase`,
// `gearbox::verify::Compared`, ...) still compiles. Hidden: the folders are the documented
// paths.
#[doc(hidden)]
pub use hybrid::{complementarity, constrained, switching, trajectory_sensitivity};
#[doc(hidden)]
pub use linalg::{elimination as block_solve, lu};
#[doc(hidden)]
pub use linear::{bode, damp, linearize, modal, step_response as linear_step, transfer_function};
pub use model::catalog;
#[doc(hidden)]
pub use model::{derivatives, initial, params};
#[doc(hidden)]
pub use ode as solver;
#[doc(hidden)]
pub use ode::{dopri5, dormand_prince, ode45, reference_problems, rodas, system};
#[doc(hidden)]
pub use roots::illinois;
/// Former `gearbox_core::linearize_mode`: the mode linearisation and the equilibria in a
/// mode.
#[doc(hidden)]
pub mod linearize_mode {
    pub use crate::equilibrium::{consistent_equilibrium, equilibrium_in_mode};
    pub use crate::hybrid::switching::describe_mode as describe;
    pub use crate::linear::linearize_mode::*;
}

/// Former `gearbox_core::polynomial`: polynomials and the eigenvalue routine behind their
/// roots.
#[doc(hidden)]
pub mod polynomial {
    pub use crate::linalg::eigenvalues::{ZERO_REL, balance, eigenvalues};
    pub use crate::linear::polynomial::*;
}

// --- the model: trait, parameters, exact derivatives, initial states ---
pub use model::catalog::{Catalog, LookupError};
pub use model::derivatives::{
    energy_residual, energy_residual_in, jacobian_u, jacobian_u_in, jacobian_x, jacobian_x_in,
    output_row, rhs, sensitivity,
};
pub use model::initial::{InitialError, initial_state, initial_state_from};
pub use model::params::{ParamError, ParamInfo, ParamKind, ParamSet};
pub use model::sparse_jacobian::{JacobianPlan, sparse_jacobian, sparse_jacobian_in};
pub use model::{
    Equations, LawValue, MAX_SWITCHES, Model, Phase, Power, Spring, Structure, SwitchInfo,
    SwitchKind, SwitchMode, SwitchValues, ToothedKind, ToothedMesh, TrainInfo, VariantInfo,
    VariantVisitor, mesh_frequencies,
};

// --- solvers ---
pub use ode::dopri5::{Dopri5Options, dopri5, dopri5_observed};
pub use ode::ode45::{Ode45Options, ode45, ode45_observed, ode45_reusing};
pub use ode::rodas::{RodasOptions, rodas, rodas_observed};
pub use ode::rodas_sensitivity::{
    RodasSensitivityOptions, SensitivitySolution, SensitivitySystem, rodas_sensitivity,
};
pub use ode::system::{FnSystem, OdeSystem, Plant};
pub use ode::{
    DenseOutput, DenseStep, Interpolant, NoObserver, Solution, SolveError, Stats, StepControl,
    StepObserver,
};

// --- inputs ---
pub use signal::{Signal, SignalError, Table};

// --- switching and time ---
pub use hybrid::complementarity::{ModeError, ModeOptions};
pub use hybrid::trajectory_sensitivity::{
    MetricSensitivity, PointSensitivity, SensitivityPlant, SensitivityTrajectory,
    equilibrium_sensitivity, metric_sensitivity, output_sensitivity, point_sensitivity,
    simulate_sensitivity,
};
pub use hybrid::{
    Event, EventKind, Method, SignalPlant, SimError, SimOptions, Trajectory, simulate,
};

// --- equilibria and linear analysis ---
pub use campbell::{
    Campbell, CampbellOptions, CampbellPoint, Crossing, Excitation, ExcitationKind, OperatingPoint,
    campbell, operating_point,
};
pub use equilibrium::{
    Equilibrium, EquilibriumOptions, consistent_equilibrium, equilibrium, equilibrium_in_mode,
    newton,
};
pub use error::AnalysisError;
pub use hybrid::switching::{describe_mode, natural_mode};
pub use linalg::eigenvalues::eigenvalues;
pub use linear::bode::{Bode, Resonance, auto_grid, bode, log_grid};
pub use linear::damp::{PoleDamping, damp, dominant, dominant_by_report_method, dominant_pair};
pub use linear::frequency_response::{FrequencyResponse, dc_gains, pole_grid};
pub use linear::linearize::{
    StateSpace, default_output, linearize, linearize_at_equilibrium, linearize_outputs,
};
pub use linear::linearize_mode::{
    ModeLinearization, linearize_at_point, linearize_mode, linearize_mode_outputs, modes_at_point,
};
pub use linear::modal::{
    DampedMode, ModalAnalysis, Mode, Normalization, damped_modes, undamped_modes,
};
pub use linear::parameter_sweep::{
    SweepError, SweepPoint, parameter_sweep, parameter_sweep_in, sweep_values,
};
pub use linear::parameter_sweep_parallel::{parameter_sweep_parallel, parameter_sweep_parallel_in};
pub use linear::polynomial::Polynomial;
pub use linear::sensitivity::{
    ModalSensitivity, ModeSensitivity, SensitivityOptions, modal_sensitivity,
};
pub use linear::sensitivity_in_mode::modal_sensitivity_in;
pub use linear::step_response::{StepResponse, matlab_step_grid, report_step, step_response, zoh};
pub use linear::transfer_function::TransferFunction;
pub use model::stuck_constraints::{ModeStructure, mode_structure, structure_in_mode};
pub use model::switching_terms::{SwitchingTerm, switching_terms};
pub use operating_point::{
    ModeRequest, OperatingPointKind, OperatingPointOptions, SteadyAcceleration, TimeRun,
    check_mode_holds, equilibrium_point, mode_map, operating_point as find_operating_point,
    phase_name, steady_acceleration,
};

// --- periodic steady states ---
pub use periodic::mesh_response::{DteOptions, DtePoint, dte_sweep, frozen_state};
pub use periodic::{
    ContinuationPoint, Fourier, Harmonic, OrbitSamples, Period, PeriodicError, PeriodicOrbit,
    ShootingOptions, Stability, floquet_multipliers, monodromy, sample_orbit, shoot,
};

// --- spectra ---
pub use spectrum::{
    OrderPeak, OrderSlice, OrderSpectrum, Peak, Slice, Spectrum, SpectrumError, SpectrumOptions,
    Uniform, Window, amplitude_spectrum, order_waterfall, resample_fn, resample_linear,
    uniform_times, waterfall,
};

// --- step metrics ---
pub use step_metrics::report as report_metrics;
pub use step_metrics::{
    AccurateMetrics, AccurateOptions, Extremum, ReportMetrics, StepInfo, StepInfoOptions, accurate,
    accurate_with_slope, findpeaks, refine_grid, stepinfo,
};

// --- Monte Carlo studies ---
pub use montecarlo::{
    Distribution, DistributionError, MonteCarlo, MonteCarloError, MonteCarloOptions, SampleError,
    StepSpec, Summary, Vary, monte_carlo,
};

// --- fitting parameters to data ---
pub use fit::{
    Calibration, CalibrationError, CalibrationOptions, Gradient, Measurement, calibrate,
};
pub use fit::{
    Convergence, ErrorScale, EvalError, FitError, FitResult, FnResiduals, LmOptions, Residuals,
    Transform, Warning, Weighted, levenberg_marquardt, normal_quantile, student_t_quantile,
};

// --- checking hand derivations ---
pub use verify::{
    ByParams, ByValues, EquationCheck, HandJacobian, HandRhs, VerifyError, VerifyOptions,
    VerifyReport, verify_jacobian, verify_rhs,
};

#[doc(no_inline)]
pub use nalgebra;
#[doc(no_inline)]
pub use num_dual;

/// Paths the generated code uses. Not public API.
#[doc(hidden)]
pub mod __private {
    pub use crate::hybrid::constrained::constrained;
    pub use crate::hybrid::switching::{
        backlash_branch, natural_mode, natural_phase, switch_values_of,
    };
    pub use crate::law_math as law;
    pub use crate::linalg::elimination::solve_spd;
    pub use crate::linalg::sparsity::Sparsity;
    pub use crate::model::params::{
        ParamError, ParamInfo, ParamKind, ParamSet, check_expression, check_param,
    };
    pub use crate::model::{
        Equations, LawValue, Model, Phase, Power, Spring, Structure, SwitchInfo, SwitchKind,
        SwitchMode, SwitchValues, ToothedKind, ToothedMesh, TrainInfo, VariantInfo, VariantVisitor,
    };
    pub use core::{
        clone::Clone, default::Default, fmt::Debug, marker::Copy, option::Option, result::Result,
        stringify,
    };
    pub use gearbox_macros::gear_train_impl;
    pub use num_dual::{Dual, Dual64, DualNum};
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
