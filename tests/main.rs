//! Integration tests of the whole: one test binary, so it links once.

mod common;

mod analytic;
mod bode;
mod calibration;
mod chain;
mod cli;
mod cli_time;
mod conformance;
mod convergence;
mod differential;
mod energy;
mod events;
mod figures;
mod jacobians;
mod mesh_excitation;
mod nonlinear_springs;
mod planetary;
mod plots;
mod properties;
mod readme;
mod report;
mod robustness;
mod rotating;
mod sensitivity;
mod simulate;
mod spectrum;
mod state_space;
mod sweep;
mod switching;
mod tiltrotor_equations;
mod trajectory_sensitivity;
mod ui;
mod usage_errors;
mod user_crate;
mod verify;
