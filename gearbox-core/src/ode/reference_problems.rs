//! Reference problems with reference values from independent sources, shared by the solver
//! tests and the benches.
//!
//! Each function returns a [`ReferenceProblem`]: the system (a named type with its exact
//! Jacobian), the initial value, and a table of `(t, y_ref)` with where the values come from.
//!
//! | problem | kind | reference |
//! |---|---|---|
//! | [`exponential_decay`] | non-stiff, N = 1 | analytic |
//! | [`harmonic_oscillator`] | non-stiff, N = 2 | analytic |
//! | [`arenstorf`] | non-stiff, N = 4 | periodic orbit, `y(T) = y(0)` (Hairer, Nørsett & Wanner I) |
//! | [`van_der_pol`] | stiff, N = 2 | Test Set for IVP Solvers, problem VDPOL |
//! | [`robertson`] | stiff, N = 3 | Test Set for IVP Solvers, problem ROBER |

// Clippy: reference values and initial data are kept digit for digit as published.
#![allow(clippy::excessive_precision)]

use nalgebra::{Matrix2, Matrix3, Matrix4, SMatrix, SVector, Vector1, Vector2, Vector3, Vector4};

use crate::OdeSystem;

/// A reference problem: `ẋ = f(t, x)`, `x(t0) = x0`, and reference values of `x`.
#[derive(Clone, Debug)]
pub struct ReferenceProblem<S, const N: usize> {
    /// Short name.
    pub name: &'static str,
    /// The system, with its exact Jacobian.
    pub system: S,
    /// Initial time.
    pub t0: f64,
    /// Initial state.
    pub x0: SVector<f64, N>,
    /// `(t, x_ref(t))`, increasing in `t`; the last entry is the end of the interval.
    pub reference: Vec<(f64, SVector<f64, N>)>,
    /// Where the reference values come from.
    pub source: &'static str,
    /// Whether explicit solvers are expected to be stability-limited on it.
    pub stiff: bool,
}

impl<S, const N: usize> ReferenceProblem<S, N> {
    /// The end of the interval (the last reference time).
    pub fn tf(&self) -> f64 {
        self.reference.last().map_or(self.t0, |r| r.0)
    }
}

/// `ẏ = −λ y`.
#[derive(Clone, Copy, Debug)]
pub struct ExponentialDecay {
    /// Decay rate λ.
    pub lambda: f64,
    /// Initial value `y(0)`, used by [`exact`](Self::exact).
    pub y0: f64,
}

impl ExponentialDecay {
    /// The analytic solution `y0·exp(−λt)`.
    pub fn exact(&self, t: f64) -> Vector1<f64> {
        Vector1::new(self.y0 * (-self.lambda * t).exp())
    }
}

impl OdeSystem<1> for ExponentialDecay {
    fn rhs(&self, _t: f64, x: &Vector1<f64>) -> Vector1<f64> {
        x * -self.lambda
    }
    fn jacobian(&self, _t: f64, _x: &Vector1<f64>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(-self.lambda)
    }
}

/// Exponential decay `ẏ = −y`, `y(0) = 1` on `[0, 5]`; reference: the analytic solution.
pub fn exponential_decay() -> ReferenceProblem<ExponentialDecay, 1> {
    let system = ExponentialDecay {
        lambda: 1.0,
        y0: 1.0,
    };
    let reference = [1.0, 2.5, 5.0]
        .iter()
        .map(|&t| (t, system.exact(t)))
        .collect();
    ReferenceProblem {
        name: "exponential decay",
        system,
        t0: 0.0,
        x0: Vector1::new(1.0),
        reference,
        source: "analytic: y(t) = exp(-t)",
        stiff: false,
    }
}

/// `ẋ = v`, `v̇ = −ω² x`.
#[derive(Clone, Copy, Debug)]
pub struct HarmonicOscillator {
    /// Angular frequency ω.
    pub omega: f64,
    /// Initial state `(x0, v0)`, used by [`exact`](Self::exact).
    pub x0: [f64; 2],
}

impl HarmonicOscillator {
    /// The analytic solution `x = x0 cos ωt + (v0/ω) sin ωt`, `v = ẋ`.
    pub fn exact(&self, t: f64) -> Vector2<f64> {
        let (s, c) = (self.omega * t).sin_cos();
        let [x0, v0] = self.x0;
        Vector2::new(x0 * c + v0 / self.omega * s, -x0 * self.omega * s + v0 * c)
    }
}

impl OdeSystem<2> for HarmonicOscillator {
    fn rhs(&self, _t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(x[1], -self.omega * self.omega * x[0])
    }
    fn jacobian(&self, _t: f64, _x: &Vector2<f64>) -> Matrix2<f64> {
        Matrix2::new(0.0, 1.0, -self.omega * self.omega, 0.0)
    }
}

/// Harmonic oscillator with ω = 1, `(x, v)(0) = (1, 0)` over five periods `[0, 10π]`;
/// reference: the analytic solution `(cos t, −sin t)`.
pub fn harmonic_oscillator() -> ReferenceProblem<HarmonicOscillator, 2> {
    let system = HarmonicOscillator {
        omega: 1.0,
        x0: [1.0, 0.0],
    };
    let tf = 10.0 * std::f64::consts::PI;
    let reference = [1.0, 2.0, tf]
        .iter()
        .map(|&t| (t, system.exact(t)))
        .collect();
    ReferenceProblem {
        name: "harmonic oscillator",
        system,
        t0: 0.0,
        x0: Vector2::new(1.0, 0.0),
        reference,
        source: "analytic: (cos t, -sin t)",
        stiff: false,
    }
}

/// The restricted three-body problem (earth, moon, satellite) in rotating coordinates,
/// states `(y1, y2, y1', y2')`:
///
/// ```text
/// y1'' = y1 + 2y2' − μ'(y1 + μ)/D1 − μ(y1 − μ')/D2
/// y2'' = y2 − 2y1' − μ'y2/D1 − μy2/D2
/// D1 = ((y1 + μ)² + y2²)^(3/2),   D2 = ((y1 − μ')² + y2²)^(3/2),   μ' = 1 − μ
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Arenstorf {
    /// Mass ratio μ.
    pub mu: f64,
}

impl OdeSystem<4> for Arenstorf {
    fn rhs(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        let (mu, mup) = (self.mu, 1.0 - self.mu);
        let a = y[0] + mu;
        let b = y[0] - mup;
        let d1 = (a * a + y[1] * y[1]).powf(1.5);
        let d2 = (b * b + y[1] * y[1]).powf(1.5);
        Vector4::new(
            y[2],
            y[3],
            y[0] + 2.0 * y[3] - mup * a / d1 - mu * b / d2,
            y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2,
        )
    }
    fn jacobian(&self, _t: f64, y: &Vector4<f64>) -> Matrix4<f64> {
        let (mu, mup) = (self.mu, 1.0 - self.mu);
        let a = y[0] + mu;
        let b = y[0] - mup;
        let y2 = y[1];
        let r1sq = a * a + y2 * y2;
        let r2sq = b * b + y2 * y2;
        let (d1, d2) = (r1sq.powf(1.5), r2sq.powf(1.5));
        let (p1, p2) = (r1sq.powf(2.5), r2sq.powf(2.5));
        /* ∂(a/D1)/∂y1 = 1/D1 − 3a²/r1⁵, ∂(a/D1)/∂y2 = −3a·y2/r1⁵, likewise for y2/D1 */
        let f3_y1 = 1.0 - mup * (1.0 / d1 - 3.0 * a * a / p1) - mu * (1.0 / d2 - 3.0 * b * b / p2);
        let cross = 3.0 * mup * a * y2 / p1 + 3.0 * mu * b * y2 / p2;
        let f4_y2 =
            1.0 - mup * (1.0 / d1 - 3.0 * y2 * y2 / p1) - mu * (1.0 / d2 - 3.0 * y2 * y2 / p2);
        Matrix4::new(
            0.0, 0.0, 1.0, 0.0, //
            0.0, 0.0, 0.0, 1.0, //
            f3_y1, cross, 0.0, 2.0, //
            cross, f4_y2, -2.0, 0.0,
        )
    }
}

/// The Arenstorf orbit: μ = 0.012277471, `y(0) = (0.994, 0, 0, −2.00158510637908252240537862224)`,
/// periodic with period `T = 17.0652165601579625588917206249`, so the reference is
/// `y(T) = y(0)`. Source: Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.0,
/// eq. (0.1) and Fig. 0.1 (also the driver of DOPRI5, `dr_dopri5.f`).
pub fn arenstorf() -> ReferenceProblem<Arenstorf, 4> {
    let x0 = Vector4::new(0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24);
    ReferenceProblem {
        name: "Arenstorf orbit",
        system: Arenstorf { mu: 0.012277471 },
        t0: 0.0,
        x0,
        reference: vec![(17.065_216_560_157_962_558_891_720_624_9, x0)],
        source: "Hairer, Norsett & Wanner, Solving ODEs I (2nd ed.), Sec. II.0, eq. (0.1): \
                 periodic orbit, y(T) = y(0)",
        stiff: false,
    }
}

/// Van der Pol in Liénard-scaled form: `y1' = y2`, `y2' = ((1 − y1²) y2 − y1)/ε`.
#[derive(Clone, Copy, Debug)]
pub struct VanDerPol {
    /// Stiffness parameter ε (μ = 1/√ε in the unscaled form).
    pub eps: f64,
}

impl OdeSystem<2> for VanDerPol {
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps)
    }
    fn jacobian(&self, _t: f64, y: &Vector2<f64>) -> Matrix2<f64> {
        Matrix2::new(
            0.0,
            1.0,
            (-2.0 * y[0] * y[1] - 1.0) / self.eps,
            (1.0 - y[0] * y[0]) / self.eps,
        )
    }
}

/// Stiff van der Pol, ε = 1e-6 (μ = 1000), `y(0) = (2, 0)` on `[0, 2]`. Reference
/// `y(2) = (1.706167732170483, −0.8928097010247975)`. Source: F. Mazzia, C. Magherini et
/// al., *Test Set for IVP Solvers*, Univ. of Bari (formerly CWI Amsterdam), problem VDPOL
/// (computed with RADAU in quadruple precision, rtol = atol = h0 = 1.1e-18); also Hairer &
/// Wanner, *Solving ODEs II*, §IV.10.
pub fn van_der_pol() -> ReferenceProblem<VanDerPol, 2> {
    ReferenceProblem {
        name: "van der Pol (eps = 1e-6)",
        system: VanDerPol { eps: 1e-6 },
        t0: 0.0,
        x0: Vector2::new(2.0, 0.0),
        reference: vec![(2.0, Vector2::new(1.706167732170483, -0.8928097010247975))],
        source: "Test Set for IVP Solvers (Mazzia & Magherini, Univ. Bari), problem VDPOL",
        stiff: true,
    }
}

/// Robertson's chemical kinetics.
#[derive(Clone, Copy, Debug, Default)]
pub struct Robertson;

impl OdeSystem<3> for Robertson {
    fn rhs(&self, _t: f64, y: &Vector3<f64>) -> Vector3<f64> {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        Vector3::new(-r1 + r2, r1 - r2 - r3, r3)
    }
    fn jacobian(&self, _t: f64, y: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::new(
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        )
    }
}

/// Robertson, `y(0) = (1, 0, 0)` on `[0, 1e11]`. Reference `y(1e11) = (0.2083340149701255e-7,
/// 0.8333360770334713e-13, 0.9999999791665050)`. Source: *Test Set for IVP Solvers*
/// (Mazzia & Magherini, Univ. Bari), problem ROBER; the problem is from Robertson (1966) and
/// Hairer & Wanner, *Solving ODEs II*, §IV.1.
pub fn robertson() -> ReferenceProblem<Robertson, 3> {
    ReferenceProblem {
        name: "Robertson",
        system: Robertson,
        t0: 0.0,
        x0: Vector3::new(1.0, 0.0, 0.0),
        reference: vec![(
            1e11,
            Vector3::new(
                0.2083340149701255e-7,
                0.8333360770334713e-13,
                0.9999999791665050,
            ),
        )],
        source: "Test Set for IVP Solvers (Mazzia & Magherini, Univ. Bari), problem ROBER",
        stiff: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every hand-written Jacobian against central differences.
    fn check_jacobian<S: OdeSystem<N>, const N: usize>(sys: &S, x: SVector<f64, N>) {
        let j = sys.jacobian(0.0, &x);
        for k in 0..N {
            let d = 1e-6 * x[k].abs().max(1e-3);
            let mut xp = x;
            let mut xm = x;
            xp[k] += d;
            xm[k] -= d;
            let col = (sys.rhs(0.0, &xp) - sys.rhs(0.0, &xm)) / (2.0 * d);
            for i in 0..N {
                let scale = j[(i, k)].abs().max(col[i].abs()).max(1e-8);
                assert!(
                    (j[(i, k)] - col[i]).abs() <= 1e-5 * scale,
                    "∂f{i}/∂x{k}: {} vs {}",
                    j[(i, k)],
                    col[i]
                );
            }
        }
    }

    #[test]
    fn jacobians_match_central_differences() {
        check_jacobian(&exponential_decay().system, Vector1::new(0.7));
        check_jacobian(&harmonic_oscillator().system, Vector2::new(0.3, -0.2));
        check_jacobian(&arenstorf().system, Vector4::new(0.5, 0.3, -0.2, 0.1));
        check_jacobian(&van_der_pol().system, Vector2::new(1.5, -0.6));
        check_jacobian(&robertson().system, Vector3::new(0.9, 2e-5, 0.1));
    }

    #[test]
    fn analytic_references_satisfy_their_equations() {
        // d/dt exact(t) = f(exact(t)) by central differences.
        let p = harmonic_oscillator();
        for t in [0.3, 2.0, 7.0] {
            let d = (p.system.exact(t + 1e-6) - p.system.exact(t - 1e-6)) / 2e-6;
            assert!((d - p.system.rhs(t, &p.system.exact(t))).amax() < 1e-8);
        }
        let p = exponential_decay();
        assert_eq!(p.system.exact(0.0), p.x0);
        assert_eq!(p.tf(), 5.0);
    }
}
