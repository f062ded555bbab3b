//! The ODE solvers and what they share.
//!
//! The solvers live one per file, named after the method: [`ode45`](mod@ode45)
//! (MATLAB-compatible Dormand–Prince 5(4)), [`dopri5`](mod@dopri5) (Hairer's DOPRI5 step
//! control, dense output and stiffness detection) and [`rodas`](mod@rodas) (the stiff
//! Rosenbrock method Rodas4 with the exact Jacobian). The Dormand–Prince tableau the first
//! two share is in [`dormand_prince`], the problem interface in [`system`], test problems
//! with reference values in [`reference_problems`].
//!
//! What every solver run shares, one file each: `solution.rs` ([`Solution`], [`Stats`]),
//! `error.rs` ([`SolveError`]), `dense_output.rs` (the continuous extension of each step,
//! [`DenseOutput`]), `checks.rs` (the input checks before the first step). What dopri5 and
//! rodas share after Hairer's codes: `start.rs` (`f(t0)` and the initial step),
//! `step_control.rs` (error norm, step-size control), `output.rs` (samples at every step or
//! at requested times). The stiffness test of dopri5 (and optionally ode45) is
//! `stiffness.rs`.
//!
//! **Observing the steps.** Each solver has an `*_observed` form
//! ([`ode45_observed`](ode45::ode45_observed), [`dopri5_observed`](dopri5::dopri5_observed),
//! [`rodas_observed`](rodas::rodas_observed)) that hands every accepted step's continuous
//! extension to a [`StepObserver`] (`observer.rs`), which may end the run inside that step
//! ([`StepControl::Stop`]): the hook a hybrid simulation locates its events with.

mod checks;
mod dense_output;
pub mod dopri5;
pub mod dormand_prince;
mod error;
mod observer;
#[cfg(test)]
mod observer_tests;
pub mod ode45;
mod output;
pub mod reference_problems;
pub mod rodas;
pub mod rodas_sensitivity;
mod solution;
mod start;
mod step_control;
mod stiffness;
pub mod system;

pub use dense_output::{DenseOutput, DenseStep, Interpolant};
pub use error::SolveError;
pub use observer::{NoObserver, StepControl, StepObserver};
pub use ode45::matlab_eps;
pub use solution::{Solution, Stats};
