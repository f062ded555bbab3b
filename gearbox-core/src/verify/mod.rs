//! Checking a generated model against equations derived by hand.
//!
//! A user who derived a train's state equations on paper writes them as a plain Rust
//! function of `(params, x, u)` (parameters as the train's typed struct, `p.k`, or as values
//! in [`ParamSet::INFO`] order; states in [`Model::STATES`] order and inputs in
//! [`Model::INPUTS`] order, by name with the variant's constants `x[Variant::SPEED_ROTOR]`,
//! `u[Variant::INPUT_TORQUE]`) and asks [`verify_rhs`] to
//! compare it with the generated right-hand side at many random samples;
//! [`verify_jacobian`] does the same for a hand-derived Jacobian `∂f/∂x` against the exact
//! dual-number one ([`jacobian_x`](crate::jacobian_x)). The [`VerifyReport`] names every equation (and, for
//! the Jacobian, every variable) whose worst mismatch exceeds the tolerance, and the sample
//! where it was worst.
//!
//! ```
//! use gearbox_core::verify::{VerifyOptions, verify_jacobian, verify_rhs};
//!
//! gearbox_core::gear_train! {
//!     /// One inertia on a damped spring to ground.
//!     pub train spring_mass {
//!         /// Inertia [kg·m²]
//!         param j = 0.2;
//!         /// Stiffness [N·m/rad]
//!         param k = 500.0;
//!         /// Damping [N·m·s/rad]
//!         param c = 1.0;
//!         /// Torque [N·m]
//!         input torque;
//!         body rotor { inertia: j }
//!         shaft spring: rotor -> ground { stiffness: k, damping: c }
//!         torque torque -> rotor;
//!         output angle = angle(rotor);
//!     }
//! }
//! // A train without mesh variants has one, `default`.
//! use spring_mass::Default as SpringMass;
//! use gearbox_core::Model;
//! assert_eq!(SpringMass::STATES, ["speed(rotor)", "deflection(spring)"]);
//!
//! // By hand, with θ the spring's deflection: J ω̇ = T − k θ − c ω, θ̇ = ω.
//! let hand = |p: &[f64], x: &[f64; 2], u: &[f64]| {
//!     let (j, k, c) = (p[0], p[1], p[2]);
//!     [(u[0] - k * x[1] - c * x[0]) / j, x[0]]
//! };
//! let report = verify_rhs(&SpringMass, hand, &VerifyOptions::default()).expect("valid options");
//! assert!(report.passed, "{report}");
//! report.ok().unwrap();
//!
//! // The same with the parameters by name and the states by their generated constants.
//! let typed = |p: &spring_mass::Params, x: &[f64; 2], u: &[f64]| {
//!     let (w, theta) = (x[SpringMass::SPEED_ROTOR], x[SpringMass::DEFLECTION_SPRING]);
//!     [(u[SpringMass::INPUT_TORQUE] - p.k * theta - p.c * w) / p.j, w]
//! };
//! assert!(verify_rhs(&SpringMass, typed, &VerifyOptions::default()).expect("valid options").passed);
//!
//! // A wrong sign on the spring torque is caught and named.
//! let wrong = |p: &[f64], x: &[f64; 2], u: &[f64]| {
//!     [(u[0] + p[1] * x[1] - p[2] * x[0]) / p[0], x[0]]
//! };
//! let report = verify_rhs(&SpringMass, wrong, &VerifyOptions::default()).expect("valid options");
//! assert!(!report.passed);
//! let err = report.ok().unwrap_err();
//! assert!(err.to_string().contains("equation for speed(rotor) differs"), "{err}");
//!
//! // The hand Jacobian, row = equation, column = variable.
//! let jac = |p: &[f64], _x: &[f64; 2], _u: &[f64]| [[-p[2] / p[0], -p[1] / p[0]], [1.0, 0.0]];
//! assert!(verify_jacobian(&SpringMass, jac, &VerifyOptions::default()).expect("valid options").passed);
//! ```
//!
//! # Sampling
//!
//! Each sample draws, from a SplitMix64 generator seeded with [`VerifyOptions::seed`]:
//!
//! * **parameters**: each declared default times a log-uniform factor in
//!   `[1/param_spread, param_spread]`, which keeps the sign, so `Positive` parameters stay
//!   positive and `NonNegative` ones non-negative. A parameter whose default is `0` has no
//!   scale to multiply: it is drawn uniformly in `[0, 1)` (`Free` ones in `[−1, 1)`). A draw
//!   that the generated [`ParamSet::validate`] rejects (an element value given as an
//!   expression of parameters out of range) is drawn again, up to 100 times, after which the
//!   declared defaults are used for that sample;
//! * **states**: uniform in `[−state_range, state_range]` in their SI unit (rad/s, rad), and
//!   states in metres (mesh deflections) additionally multiplied by `length_scale` (default
//!   `1e-5`: ±100 µm, where a mesh spring's force is of the order of the other torques);
//! * **inputs**: uniform in `[−input_range, input_range]`.
//!
//! The same options give the same samples for [`verify_rhs`] and [`verify_jacobian`].
//!
//! # The mismatch rule
//!
//! For each compared quantity `k` (an equation, or a Jacobian entry) with generated value
//! `g` and hand value `h` at a sample, the relative mismatch is
//!
//! ```text
//! rel = |g − h| / max(|g|, |h|, typical_k),   typical_k = RMS over the samples of max(|g|, |h|)
//! ```
//!
//! The floor `typical_k` is the typical magnitude of that quantity over all samples. It
//! keeps the rule robust to cancellation (a sample where the terms of an equation nearly
//! cancel, so that `g` and `h` are rounding noise of large terms, is judged against the
//! equation's usual size, not against its accidental near-zero value) and to zeros (an
//! equation or entry that is identically zero in both derivations has `rel = 0`; one that is
//! zero in one and not in the other has `rel = 1`). A non-finite value on either side counts
//! as `rel = ∞` unless both sides are the same infinity. The quantity passes when its worst
//! `rel` over all samples is at most [`VerifyOptions::tolerance`]. A wrong term is found as
//! long as its contribution exceeds `tolerance × typical_k` at some sample.

mod compare;
mod options;
mod report;
mod sampling;

pub use options::{VerifyError, VerifyOptions};
pub use report::{Compared, EquationCheck, Sample, VerifyReport};

use nalgebra::SVector;

use crate::Model;
use crate::hybrid::switching::natural_mode;
use crate::model::SwitchMode;
use crate::model::derivatives::jacobian_x_in;
use crate::model::params::ParamSet;
use crate::model::stuck_constraints::mode_elimination;
use crate::operating_point::ModeRequest;
use compare::compare;
use sampling::Point;
use sampling::points;

/// Compare the generated right-hand side of `model` with a hand-derived one,
/// `hand(params, x, u) -> ẋ`, at `opts.samples` random samples (see the module docs for the
/// sampling and the mismatch rule). One [`EquationCheck`] per state equation.
///
/// # Errors
/// [`VerifyError::InvalidOptions`] if the options are out of range
/// ([`VerifyOptions::check`]): a verification with no samples, or NaN ranges, would prove
/// nothing. A mismatch is not an error here: it is in the report (see [`VerifyReport::ok`]).
pub fn verify_rhs<M, const N: usize, F, How>(
    model: &M,
    hand: F,
    opts: &VerifyOptions,
) -> Result<VerifyReport, VerifyError>
where
    M: Model<N>,
    F: HandRhs<M, N, How>,
{
    opts.check()?;
    let request = request::<M, N>(opts)?;
    let pts = in_mode(model, points::<M, N>(opts), &request);
    let values: Vec<Vec<(f64, f64)>> = pts
        .iter()
        .map(|pt| {
            let g = match &request {
                Some(r) => model.rhs_in(&pt.p, &pt.x, &pt.u, &mode_of(model, pt, r)),
                None => model.rhs(&pt.p, &pt.x, &pt.u),
            };
            let h = hand.eval(&pt.p, &pt.x, &pt.u);
            g.into_iter().zip(h).collect()
        })
        .collect();
    let names: Vec<_> = (0..N).map(|i| (M::STATES[i], None, i, None)).collect();
    let equations = compare(&pts, &values, &names, opts.tolerance);
    Ok(VerifyReport::new::<M, N>(Compared::Rhs, equations, opts))
}

/// Compare the exact Jacobian `∂f/∂x` of `model` ([`jacobian_x`](crate::jacobian_x), dual numbers) with a
/// hand-derived one, `hand(params, x, u)[i][j] = ∂fᵢ/∂xⱼ` (row `i` = the equation of
/// `M::STATES[i]`, column `j` = the variable `M::STATES[j]`), entry by entry at the same
/// samples as [`verify_rhs`]. One [`EquationCheck`] per entry, row-major, each with its
/// `variable`; each entry has its own floor (entries of one row have different units).
///
/// # Errors
/// [`VerifyError::InvalidOptions`] if the options are out of range
/// ([`VerifyOptions::check`]).
pub fn verify_jacobian<M, const N: usize, H, How>(
    model: &M,
    hand: H,
    opts: &VerifyOptions,
) -> Result<VerifyReport, VerifyError>
where
    M: Model<N>,
    H: HandJacobian<M, N, How>,
{
    opts.check()?;
    let request = request::<M, N>(opts)?;
    let pts = in_mode(model, points::<M, N>(opts), &request);
    let values: Vec<Vec<(f64, f64)>> = pts
        .iter()
        .map(|pt| {
            let mode = request.as_ref().map(|r| mode_of(model, pt, r));
            let (_, a) = jacobian_x_in(model, &pt.p, &SVector::from(pt.x), &pt.u, mode.as_ref());
            let h = hand.eval(&pt.p, &pt.x, &pt.u);
            (0..N * N)
                .map(|k| (a[(k / N, k % N)], h[k / N][k % N]))
                .collect()
        })
        .collect();
    let names: Vec<_> = (0..N * N)
        .map(|k| {
            let (i, j) = (k / N, k % N);
            (M::STATES[i], Some(M::STATES[j]), i, Some(j))
        })
        .collect();
    let equations = compare(&pts, &values, &names, opts.tolerance);
    Ok(VerifyReport::new::<M, N>(
        Compared::Jacobian,
        equations,
        opts,
    ))
}

/// The parameters of a hand derivation as values in declaration order: `|p: &[f64], x, u|`.
#[derive(Clone, Copy, Debug)]
pub enum ByValues {}

/// The parameters of a hand derivation as the train's typed struct, fields by name:
/// `|p: &drive::Params, x, u|`.
#[derive(Clone, Copy, Debug)]
pub enum ByParams {}

/// A hand-derived right-hand side [`verify_rhs`] accepts: a function of `(params, x, u)`
/// whose parameters are either the values in declaration order (`&[f64]`, [`ByValues`]) or
/// the train's typed parameter struct (`&M::Params`, [`ByParams`]). States and inputs are
/// indexed in [`Model::STATES`] and [`Model::INPUTS`] order, by name with the variant's
/// generated constants (`x[Rigid::SPEED_MOTOR]`, `u[Rigid::INPUT_T_M]`). A closure names
/// its parameter type (`|p: &[f64], x: &[f64; 3], u: &[f64]|` or `|p: &drive::Params, …|`):
/// the two forms are told apart by it, so an unannotated `|p, x, u|` does not compile.
pub trait HandRhs<M: Model<N>, const N: usize, How> {
    /// The hand function at one sample.
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [f64; N];
}

impl<M: Model<N>, const N: usize, F> HandRhs<M, N, ByValues> for F
where
    F: Fn(&[f64], &[f64; N], &[f64]) -> [f64; N],
{
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [f64; N] {
        self(p, x, u)
    }
}

impl<M: Model<N>, const N: usize, F> HandRhs<M, N, ByParams> for F
where
    F: Fn(&M::Params, &[f64; N], &[f64]) -> [f64; N],
{
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [f64; N] {
        // The samples hold one value per declared parameter, so this cannot fail; a NaN
        // result would be reported as a mismatch, never a panic.
        match <M::Params as ParamSet>::from_values(p) {
            Ok(params) => self(&params, x, u),
            Err(_) => [f64::NAN; N],
        }
    }
}

/// A hand-derived Jacobian [`verify_jacobian`] accepts, with the parameters as values or as
/// the typed struct (see [`HandRhs`]).
pub trait HandJacobian<M: Model<N>, const N: usize, How> {
    /// The hand Jacobian at one sample, row = equation, column = variable.
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [[f64; N]; N];
}

impl<M: Model<N>, const N: usize, F> HandJacobian<M, N, ByValues> for F
where
    F: Fn(&[f64], &[f64; N], &[f64]) -> [[f64; N]; N],
{
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [[f64; N]; N] {
        self(p, x, u)
    }
}

impl<M: Model<N>, const N: usize, F> HandJacobian<M, N, ByParams> for F
where
    F: Fn(&M::Params, &[f64; N], &[f64]) -> [[f64; N]; N],
{
    fn eval(&self, p: &[f64], x: &[f64; N], u: &[f64]) -> [[f64; N]; N] {
        match <M::Params as ParamSet>::from_values(p) {
            Ok(params) => self(&params, x, u),
            Err(_) => [[f64::NAN; N]; N],
        }
    }
}

/// The mode request of the options (`None` without one).
fn request<M: Model<N>, const N: usize>(
    opts: &VerifyOptions,
) -> Result<Option<ModeRequest>, VerifyError> {
    if opts.mode.is_empty() {
        return Ok(None);
    }
    ModeRequest::parse::<M, N>(&opts.mode)
        .map(Some)
        .map_err(|e| VerifyError::InvalidOptions {
            what: e.to_string(),
        })
}

/// A sample's mode: its natural phases with the requested ones.
fn mode_of<M: Model<N>, const N: usize>(model: &M, pt: &Point<N>, r: &ModeRequest) -> SwitchMode {
    r.apply(&natural_mode(model, &pt.p, &pt.x, &pt.u))
}

/// The samples moved onto the constraints of the mode's stuck elements (`x = Q x_kept`).
fn in_mode<M: Model<N>, const N: usize>(
    model: &M,
    pts: Vec<Point<N>>,
    request: &Option<ModeRequest>,
) -> Vec<Point<N>> {
    let Some(r) = request else {
        return pts;
    };
    pts.into_iter()
        .map(|mut pt| {
            let mode = mode_of(model, &pt, r);
            let e = mode_elimination(model, &pt.p, &pt.u, &mode);
            if !e.is_identity() {
                let kept: Vec<f64> = e.kept.iter().map(|&k| pt.x[k]).collect();
                for i in 0..N {
                    pt.x[i] = (0..kept.len()).map(|c| e.q[(i, c)] * kept[c]).sum();
                }
            }
            pt
        })
        .collect()
}
