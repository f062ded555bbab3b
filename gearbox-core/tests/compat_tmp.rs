#![allow(unused_imports)]
use gearbox_core::__private::*;
use gearbox_core::block_solve::solve_spd;
use gearbox_core::bode::{Bode, Resonance, auto_grid, bode, log_grid};
use gearbox_core::complementarity::{Exit, ModeError, ModeOptions, decide, guards};
use gearbox_core::constrained::constrained;
use gearbox_core::damp::{PoleDamping, damp, dominant, dominant_by_report_method};
use gearbox_core::derivatives::{
    CHUNK, ONE_PASS_MAX, energy_residual, energy_residual_in, jacobian_u, jacobian_u_in,
    jacobian_x, jacobian_x_chunked, jacobian_x_in, jacobian_x_one_pass, output_row, rhs,
    sensitivity,
};
use gearbox_core::dopri5::{Dopri5Options, dopri5, dopri5_observed};
use gearbox_core::dormand_prince::{
    A2, A3, A4, A5, A6, B, B_HAT, C, Dp5Step, E, HAIRER_D, ODE45_BI, ode45_interpolate,
    ode45_weights, step,
};
use gearbox_core::equilibrium::{Equilibrium, EquilibriumOptions, equilibrium, newton};
use gearbox_core::error::AnalysisError;
use gearbox_core::hybrid::{
    Event, EventKind, MAX_INPUTS, Method, Segment, SignalPlant, SimError, SimOptions, Trajectory,
    simulate,
};
use gearbox_core::illinois::illinois;
use gearbox_core::initial::{InitialError, initial_state, initial_state_from};
use gearbox_core::linear_step::{StepResponse, matlab_step_grid, report_step, step_response, zoh};
use gearbox_core::linearize::{StateSpace, linearize, linearize_at_equilibrium};
use gearbox_core::linearize_mode::{
    ModeLinearization, consistent_equilibrium, describe, equilibrium_in_mode, linearize_mode,
};
use gearbox_core::lu::{Lu, STACK_LU_MAX};
use gearbox_core::modal::{
    DampedMode, ModalAnalysis, Mode, Normalization, damped_modes, mass_matrix, stiffness_matrix,
    undamped_modes,
};
use gearbox_core::model::{
    Equations, MAX_SWITCHES, Model, Phase, Power, Spring, Structure, SwitchInfo, SwitchKind,
    SwitchMode, SwitchValues, TrainInfo, VariantInfo, VariantVisitor,
};
use gearbox_core::ode45::{Ode45Options, ode45, ode45_observed};
use gearbox_core::params::{
    ParamError, ParamInfo, ParamKind, ParamSet, check_expression, check_param,
};
use gearbox_core::polynomial::{Polynomial, ZERO_REL, balance, eigenvalues};
use gearbox_core::reference_problems::{
    Arenstorf, ExponentialDecay, HarmonicOscillator, ReferenceProblem, Robertson, VanDerPol,
    arenstorf, exponential_decay, harmonic_oscillator, robertson, van_der_pol,
};
use gearbox_core::rodas::{
    Lu as RLu, RodasOptions, RodasStep, STACK_LU_MAX as RMAX, rodas, rodas_observed, step as rstep,
};
use gearbox_core::signal::{Signal, SignalError, Table};
use gearbox_core::solver::{
    DenseOutput, DenseStep, Interpolant, NoObserver, Solution, SolveError, Stats, StepControl,
    StepObserver, matlab_eps,
};
use gearbox_core::step_metrics::{
    AccurateMetrics, AccurateOptions, Extremum, ReportMetrics, StepInfo, StepInfoOptions, accurate,
    accurate_with_slope, findpeaks, refine_grid, report, stepinfo,
};
use gearbox_core::switching::{backlash_branch, natural_mode, natural_phase, switch_values_of};
use gearbox_core::system::{FnSystem, OdeSystem, Plant};
use gearbox_core::transfer_function::TransferFunction;
use gearbox_core::verify::{
    Compared, EquationCheck, Sample, VerifyError, VerifyOptions, VerifyReport, verify_jacobian,
    verify_rhs,
};
use gearbox_core::*;
