//! Equilibria `f(x, u) = 0` at constant inputs, by damped Newton with the exact Jacobian.
//!
//! * [`equilibrium`](fn@equilibrium): of the smooth model, retried from moved speeds when
//!   Newton fails at rest;
//! * [`in_mode`]: in a mode of the switching elements (stuck slips held at zero), and the
//!   equilibrium consistent with the mode decided there;
//! * [`newton`](mod@newton): the iteration itself (Armijo backtracking, the stopping rule, the
//!   typed failures), also for systems that are not a model.

pub mod in_mode;
pub mod newton;
pub mod not_finite;

pub use in_mode::{consistent_equilibrium, equilibrium_in_mode};
pub use newton::newton;

use nalgebra::SVector;

use crate::Model;
use crate::error::{AnalysisError, check_finite};
use crate::model::derivatives::jacobian_x;
use crate::model::params::ParamSet;

/// Options of the damped Newton iteration.
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumOptions<const N: usize> {
    /// Initial guess. Default: all zeros (the state at rest).
    pub x0: SVector<f64, N>,
    /// Relative step tolerance: converged when `‖Δ‖∞ ≤ xtol · ‖x + Δ‖∞`. Default `1e-12`.
    pub xtol: f64,
    /// Absolute residual tolerance: converged when `‖f(x)‖∞ ≤ ftol`. Default `0.0` (only an
    /// exactly zero residual; the step test decides otherwise, which keeps the test
    /// independent of the units of `f`).
    pub ftol: f64,
    /// Maximum Newton iterations (Jacobian evaluations). Default `50`.
    pub max_iter: usize,
    /// Maximum step halvings per iteration in the line search. Default `30` (`λ ≥ 2⁻³⁰`).
    pub max_halvings: usize,
}

impl<const N: usize> Default for EquilibriumOptions<N> {
    fn default() -> Self {
        Self {
            x0: SVector::zeros(),
            xtol: 1e-12,
            ftol: 0.0,
            max_iter: 50,
            max_halvings: 30,
        }
    }
}

impl<const N: usize> EquilibriumOptions<N> {
    /// Defaults with the given initial guess.
    pub fn from_guess(x0: SVector<f64, N>) -> Self {
        Self {
            x0,
            ..Self::default()
        }
    }
}

/// A converged equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium<const N: usize> {
    /// The state with `f(x, u) ≈ 0`.
    pub x: SVector<f64, N>,
    /// `‖f(x, u)‖∞` at `x`.
    pub residual: f64,
    /// Newton iterations used (Jacobian evaluations).
    pub iterations: usize,
}

/// Equilibrium of `model` at constant inputs `u`: damped Newton on `f(x, u; p) = 0` with the
/// exact Jacobian (see the module documentation for the iteration and the stopping rule).
///
/// When Newton fails from the given guess (a Jacobian singular at rest, as with purely
/// quadratic drag and no damper to ground, or no convergence), it is retried from the same
/// guess with every speed state (unit `rad/s`) moved to +1 and then to −1, so the drag laws
/// have a slope; the first error is returned if every start fails.
///
/// Errors: [`AnalysisError::InvalidArgument`] for a model with a mesh-phase state (no
/// equilibrium exists), [`AnalysisError::Param`] if `params` fail validation,
/// [`AnalysisError::NonFinite`] for a NaN/∞ input or initial guess,
/// [`AnalysisError::Dimension`] if `u` does not have one value per declared input, and the
/// Newton failures of [`newton`](fn@newton); a [`AnalysisError::NotFiniteEquations`] names
/// the rows by state and the declared laws that are NaN or ∞ at the point.
pub fn equilibrium<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    opts: &EquilibriumOptions<N>,
) -> Result<Equilibrium<N>, AnalysisError> {
    const CTX: &str = "equilibrium";
    params.validate()?;
    if let Some(s) = M::STATES.iter().find(|s| s.starts_with("phase(")) {
        return Err(AnalysisError::InvalidArgument {
            name: "model",
            context: CTX,
            reason: format!(
                "{}::{} has the mesh-phase state {s}, which turns with the mesh and never stands still: its steady state is periodic (see `gearbox periodic`)",
                M::TRAIN,
                M::VARIANT
            ),
        });
    }
    if u.len() != M::INPUTS.len() {
        return Err(AnalysisError::Dimension {
            context: CTX,
            what: "u",
            got: u.len().to_string(),
            expected: format!("{} (inputs {:?})", M::INPUTS.len(), M::INPUTS),
        });
    }
    check_finite(u, "u", CTX)?;
    let p = params.values();
    let first = match newton(|x| jacobian_x(model, &p, x, u), opts) {
        Ok(eq) => return Ok(eq),
        Err(e @ (AnalysisError::NonFinite { .. } | AnalysisError::InvalidArgument { .. })) => {
            return Err(e);
        }
        Err(e) => e,
    };
    for speed in [1.0, -1.0] {
        let mut guess = opts.clone();
        let mut moved = false;
        for i in 0..N {
            if M::STATE_UNITS[i] == "rad/s" {
                guess.x0[i] = speed;
                moved = true;
            }
        }
        if !moved {
            break;
        }
        if let Ok(eq) = newton(|x| jacobian_x(model, &p, x, u), &guess) {
            return Ok(eq);
        }
    }
    Err(not_finite::named(model, &p, u, first))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_models::{Rigid, TiltParams};
    use nalgebra::{Matrix1, Vector1, Vector3};

    /// Closed-form route: at equilibrium q1 = r q3 (r = R3/R2), K1 q2 = Tm − B1 q1, and
    /// K1 R2 R3 q2 = R2² (c3 q3 + β q3³). Eliminating q1, q2:
    /// R3 (Tm − B1 r q3) = R2 (c3 q3 + β q3³), i.e. the cubic
    /// R2 β q3³ + (R2 c3 + R3 B1 r) q3 − R3 Tm = 0, strictly increasing in q3, so it has one
    /// real root; found by bisection here.
    fn closed_form(p: &TiltParams, tm: f64) -> Vector3<f64> {
        let r = p.r3 / p.r2;
        let g =
            |q: f64| p.r2 * p.beta * q.powi(3) + (p.r2 * p.c3 + p.r3 * p.b1 * r) * q - p.r3 * tm;
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        while g(hi) <= 0.0 {
            hi *= 2.0;
        }
        assert!(g(lo) < 0.0 && g(hi) > 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let q3 = 0.5 * (lo + hi);
        let q1 = r * q3;
        let q2 = (tm - p.b1 * q1) / p.k1;
        Vector3::new(q1, q2, q3)
    }

    #[test]
    fn rigid_tiltrotor_equilibrium_matches_the_cubic() {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let x = closed_form(&p, 1.0);
        for i in 0..3 {
            assert!(
                (eq.x[i] - x[i]).abs() <= 1e-12 * x[i].abs(),
                "{} vs {}",
                eq.x,
                x
            );
        }
        assert!(eq.residual < 1e-14, "residual {}", eq.residual);
        assert!(eq.iterations < 10);
        // Also at the report's step torques.
        for tm in [2.0, 30.0] {
            let eq = equilibrium(&Rigid, &p, &[tm], &EquilibriumOptions::default()).unwrap();
            let x = closed_form(&p, tm);
            assert!((eq.x - x).amax() <= 1e-12 * x.amax(), "Tm = {tm}");
        }
    }

    #[test]
    fn zero_input_gives_the_state_at_rest_at_once() {
        let eq = equilibrium(
            &Rigid,
            &TiltParams::default(),
            &[0.0],
            &EquilibriumOptions::default(),
        )
        .unwrap();
        assert_eq!(eq.x, Vector3::zeros());
        assert_eq!(eq.iterations, 0);
    }

    #[test]
    fn undamped_train_under_torque_has_no_equilibrium() {
        // With b1 = c3 = β = 0 a constant torque accelerates the train forever: ∂f/∂x is
        // singular (the free rotation) and f = 0 has no solution for Tm ≠ 0.
        let p = TiltParams {
            b1: 0.0,
            c3: 0.0,
            beta: 0.0,
            ..TiltParams::default()
        };
        let e = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap_err();
        assert!(matches!(e, AnalysisError::Singular { .. }), "{e}");
        assert!(e.to_string().contains("Jacobian"), "{e}");
    }

    #[test]
    fn newton_finds_a_known_root_from_far_away() {
        // f(x) = atan(x) − 1 from x0 = 10: the full Newton step lands at x ≈ −37.6, where
        // |f| is larger; the damped iteration backtracks and converges to tan(1).
        let opts = EquilibriumOptions::from_guess(Vector1::new(10.0));
        let eq = newton(
            |x| {
                (
                    Vector1::new(x[0].atan() - 1.0),
                    Matrix1::new(1.0 / (1.0 + x[0] * x[0])),
                )
            },
            &opts,
        )
        .unwrap();
        assert!((eq.x[0] - 1.0_f64.tan()).abs() < 1e-14);
    }

    #[test]
    fn no_root_is_a_typed_non_convergence() {
        // f(x) = x² + 1 has no real root.
        let opts = EquilibriumOptions::from_guess(Vector1::new(0.5));
        let e = newton(
            |x| (Vector1::new(x[0] * x[0] + 1.0), Matrix1::new(2.0 * x[0])),
            &opts,
        )
        .unwrap_err();
        match e {
            AnalysisError::NoConvergence { residual, .. } => assert!(residual >= 1.0),
            other => panic!("expected NoConvergence, got {other}"),
        }
        assert!(e.to_string().contains("did not converge"));
    }

    #[test]
    fn singular_jacobian_and_bad_inputs_are_typed_errors() {
        // A free inertia under a constant torque: f = Tm/J, ∂f/∂x = 0.
        let opts = EquilibriumOptions::<1>::default();
        let e = newton(|_| (Vector1::new(0.5), Matrix1::new(0.0)), &opts).unwrap_err();
        assert!(matches!(e, AnalysisError::Singular { .. }), "{e}");

        let p = TiltParams::default();
        let e = equilibrium(&Rigid, &p, &[f64::NAN], &EquilibriumOptions::default()).unwrap_err();
        assert!(
            matches!(e, AnalysisError::NonFinite { what: "u", .. }),
            "{e}"
        );
        let e = equilibrium(&Rigid, &p, &[1.0, 2.0], &EquilibriumOptions::default()).unwrap_err();
        assert!(matches!(e, AnalysisError::Dimension { .. }), "{e}");
        let bad = TiltParams { k1: -1.0, ..p };
        let e = equilibrium(&Rigid, &bad, &[1.0], &EquilibriumOptions::default()).unwrap_err();
        assert!(matches!(e, AnalysisError::Param(_)), "{e}");
    }
}
