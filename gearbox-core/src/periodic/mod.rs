//! Periodic steady states by shooting, their Floquet multipliers and stability, their
//! harmonics, and their continuation over a parameter.
//!
//! # The mathematics
//!
//! **Shooting** (Keller, *Numerical Solution of Two Point Boundary Value Problems*, 1976;
//! Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., 2010, §7.3). A periodic
//! orbit of `ẋ = f(t, x)` is a zero of the residual `r(x0) = x(t0 + T; t0, x0) − x0`. Newton's
//! iteration on `r` needs `∂r/∂x0 = Φ − I`, with the **monodromy matrix**
//! `Φ = ∂x(t0 + T)/∂x0` from the variational equations `Φ̇ = J(t, x(t)) Φ`, `Φ(t0) = I`
//! (`J = ∂f/∂x`, the system's exact Jacobian), integrated together with `x`
//! (`variational.rs`). Two period conditions ([`Period`]):
//!
//! * [`Period::Fixed`]`(T)`: a non-autonomous system with known period (periodic inputs, a
//!   mesh stiffness varying at a known frequency). Unknowns `x0`; equations `r(x0) = 0`.
//! * [`Period::Cyclic`]` { state: s, advance: a, guess }`: an autonomous system with a cyclic
//!   coordinate `x_s` (a mesh phase, a gear angle the excitation is 2π-periodic in) that
//!   advances by `a` per period; `T` is unknown. The section `x_s(t0) = x0_s` (held at its
//!   given value, a Poincaré section) removes the freedom of shifting the orbit in time.
//!   Unknowns `(x0_i for i ≠ s, T)`; equations `x_i(T) − x0_i = 0` for `i ≠ s` and
//!   `x_s(T) − x0_s − a = 0`. The Jacobian has `Φ − I` in the columns `i ≠ s` and
//!   `∂x(T)/∂T = f(T, x(T))` in column `s`.
//!
//! **Neutral directions.** A free rotation (a gear angle that appears nowhere in `f`) has
//! multiplier exactly 1: `Φ − I` is singular and the orbits form a family. Each Newton step
//! is therefore the minimum-norm least-squares solution of `(∂r/∂z) Δ = −r`, by the SVD with
//! singular values below `svd_cutoff · σ_max` treated as zero, so the iteration converges to
//! the member of the family nearest the guess. The step is halved (at most `max_halvings`
//! times) until the residual decreases. **Convergence** is judged per state on its own scale,
//! as the integrator judges its error: the RMS of `rᵢ / (atol + rtol·max(|x0ᵢ|, |xᵢ(T)|))`
//! must be `≤ tol` ([`scaled_residual`]). The states of a gear train mix units and sizes
//! (mean speeds of hundreds of rad/s, a mesh's vibration of picometres): a plain `‖r‖₂`
//! is the speeds', and would accept a guess whose deflection has not closed at all.
//!
//! **Floquet multipliers** ([`floquet`](mod@floquet)): the eigenvalues of `Φ` (Floquet's
//! theorem: `Φ = e^{TR}`); a perturbation is multiplied by them once per period. For
//! [`Period::Cyclic`] the trivial multiplier 1 along the flow is removed by the Poincaré
//! reduction `P = (I − f e_sᵀ / f_s) Φ` with row and column `s` deleted, and the `N − 1`
//! multipliers of `P` are reported; for [`Period::Fixed`] all `N` of `Φ`. The verdict
//! [`Stability`] comes from the largest modulus: `Unstable` above `1 + stability_tol`,
//! `Stable` below `1 − stability_tol`, `Marginal` between.
//!
//! # What lives here
//!
//! | file | what |
//! |---|---|
//! | `shooting.rs` | [`shoot`], [`PeriodicOrbit`], [`sample_orbit`] |
//! | `variational.rs` | the flow with its variational equations (an adaptive Dormand–Prince 5(4) on `N + N²` states) |
//! | [`floquet`](mod@floquet) | multipliers, exponents, the Poincaré reduction, the verdict |
//! | [`harmonics`](mod@harmonics) | mean, harmonics, peak-to-peak of one sampled period |
//! | [`continuation`](mod@continuation) | a sweep over a parameter with secant prediction |
//! | `error.rs` | [`PeriodicError`] |
//!
//! Limitation: the integration is explicit, so a stiff system (a very stiff mesh with light
//! inertias) costs many steps per period; there is no stiff variational integrator yet.
//!
//! ```
//! use gearbox_core::nalgebra::{SMatrix, SVector, Vector2};
//! use gearbox_core::*;
//!
//! // m ẍ + c ẋ + k x = F cos ωt: the steady amplitude is F/|k − mω² + icω|.
//! let (m, c, k, f0, w) = (1.0, 0.1, 4.0, 1.0, 1.5);
//! let sys = FnSystem {
//!     f: move |t: f64, x: &Vector2<f64>| Vector2::new(x[1], (f0 * (w * t).cos() - c * x[1] - k * x[0]) / m),
//!     jac: move |_t: f64, _x: &Vector2<f64>| SMatrix::<f64, 2, 2>::new(0.0, 1.0, -k / m, -c / m),
//! };
//! let period = Period::Fixed(std::f64::consts::TAU / w);
//! let orbit = shoot(&sys, period, 0.0, SVector::zeros(), &ShootingOptions::default()).unwrap();
//! assert_eq!(orbit.stability, Stability::Stable);
//! let samples = sample_orbit(&sys, &orbit, 64, &ShootingOptions::default()).unwrap();
//! let a1 = periodic::harmonics::harmonic(&samples.component(0), 1).unwrap().amplitude;
//! let exact = f0 / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt();
//! assert!((a1 - exact).abs() < 1e-9);
//! ```

pub mod continuation;
mod error;
pub mod floquet;
pub mod harmonics;
pub mod mesh_response;
mod shooting;
mod variational;

#[cfg(test)]
mod tests;

pub use continuation::{ContinuationPoint, continuation};
pub use error::PeriodicError;
pub use floquet::{
    STABILITY_TOL, Stability, characteristic_exponents, floquet_multipliers, poincare_monodromy,
    spectral_radius, stability,
};
pub use harmonics::{Fourier, Harmonic, extrema, fourier, harmonic, mean, peak_to_peak};
pub use shooting::{OrbitSamples, PeriodicOrbit, monodromy, sample_orbit, scaled_residual, shoot};

/// The period condition of [`shoot`] (see the module documentation).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Period {
    /// A known period `T > 0` of a non-autonomous system.
    Fixed(f64),
    /// An autonomous system whose state `state` advances by `advance` per period; the period
    /// is unknown, `guess > 0` starts Newton. `x0[state]` is held at its given value (the
    /// Poincaré section).
    Cyclic {
        /// Index of the cyclic state.
        state: usize,
        /// Its advance per period (e.g. `2π` for a phase), nonzero.
        advance: f64,
        /// Initial guess of the period.
        guess: f64,
    },
}

/// Options of [`shoot`]: the integration of the flow with its variational equations and the
/// Newton iteration.
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingOptions {
    /// Relative tolerance of the integration, applied alike to `x` and to `Φ`. Default
    /// `1e-10`.
    pub rtol: f64,
    /// Absolute tolerance of the integration. Default `1e-12`.
    pub atol: f64,
    /// Largest integration step. Default `None`: the period.
    pub max_step: Option<f64>,
    /// Step attempts per integration of one period. Default `100_000`.
    pub max_steps: usize,
    /// Newton tolerance on the [`scaled_residual`]: converged when the RMS over the states
    /// of `rᵢ / (atol + rtol·max(|x0ᵢ|, |xᵢ(T)|))` is `≤ tol`, every state closing to
    /// about its own integration tolerance. Default `1`. Newton solves the *discrete*
    /// shooting equations (`Φ` is the derivative of the computed flow), which it can drive
    /// to rounding level; how close the orbit is to the exact one is then the
    /// integration's global error, set by `rtol` and `atol`.
    pub tol: f64,
    /// Newton steps (monodromy evaluations after the first). Default `25`.
    pub max_iter: usize,
    /// Step halvings per Newton step when `‖r‖₂` does not decrease. Default `20`.
    pub max_halvings: usize,
    /// Relative singular-value cutoff of the minimum-norm Newton step: singular values
    /// `≤ svd_cutoff · σ_max` of the shooting Jacobian are treated as zero. Default `1e-8`,
    /// well above the integration error of `Φ` (so an exactly neutral direction is
    /// recognised) and well below any physical damping per period.
    pub svd_cutoff: f64,
    /// Tolerance of the [`Stability`] verdict around modulus 1. Default
    /// [`STABILITY_TOL`] (`1e-6`).
    pub stability_tol: f64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            max_step: None,
            max_steps: 100_000,
            tol: 1.0,
            max_iter: 25,
            max_halvings: 20,
            svd_cutoff: 1e-8,
            stability_tol: STABILITY_TOL,
        }
    }
}

impl ShootingOptions {
    fn check(&self) -> Result<(), PeriodicError> {
        let positive = [
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("tol", self.tol),
            ("svd_cutoff", self.svd_cutoff),
            ("stability_tol", self.stability_tol),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(PeriodicError::InvalidInput {
                    what: format!("{name} = {v} must be finite and > 0"),
                });
            }
        }
        if let Some(h) = self.max_step
            && !(h.is_finite() && h > 0.0)
        {
            return Err(PeriodicError::InvalidInput {
                what: format!("max_step = {h} must be finite and > 0"),
            });
        }
        Ok(())
    }

    fn flow(&self) -> variational::FlowOptions {
        variational::FlowOptions {
            rtol: self.rtol,
            atol: self.atol,
            max_step: self.max_step,
            max_steps: self.max_steps,
        }
    }
}
