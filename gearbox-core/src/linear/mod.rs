//! Linear analysis at an operating point: the state-space model and what is read from it.
//!
//! * [`linearize`]: the state-space model `(A, B, C, D)` of a model at a point;
//! * [`linearize_mode`]: the same in a mode of the switching elements, on its own states;
//! * [`transfer_function`]: the SISO transfer function, its poles, zeros and DC gain;
//! * [`polynomial`]: real polynomials in MATLAB's convention and their roots;
//! * [`bode`]: frequency response of a transfer function and resonance peaks;
//! * [`frequency_response`]: the frequency response of every channel from the state space;
//! * [`parameter_sweep`]: equilibria and modes over a parameter, by continuation;
//! * [`parameter_sweep_parallel`]: the same over threads, continuation within contiguous chunks;
//! * [`damp`]: natural frequency and damping ratio of poles, the dominant pole;
//! * [`modal`]: undamped modes from the structure, damped modes from the poles;
//! * [`sensitivity`]: exact sensitivities of the equilibrium and the damped modes to the
//!   parameters;
//! * [`sensitivity_in_mode`]: the same in a mode of the switching elements;
//! * [`step_response`]: step responses of the linear model, exact at the samples.

pub mod bode;
pub mod damp;
pub mod frequency_response;
pub mod linearize;
pub mod linearize_mode;
pub mod modal;
pub mod parameter_sweep;
pub mod parameter_sweep_parallel;
pub mod polynomial;
pub mod sensitivity;
pub mod sensitivity_in_mode;
pub mod step_response;
#[cfg(test)]
pub(crate) mod test_models;
pub mod transfer_function;
