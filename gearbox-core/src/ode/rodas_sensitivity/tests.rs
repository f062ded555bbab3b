//! The sensitivity integrator against closed forms.

use nalgebra::{SMatrix, SVector, Vector1, Vector2};

use super::*;
use crate::ode::system::OdeSystem;

/// `ẋ = −a·x + b·sin(ω t)`, parameters `(a, b)`: `x(t)` and both sensitivities in closed form.
struct Forced {
    a: f64,
    b: f64,
    w: f64,
}

impl OdeSystem<1> for Forced {
    fn rhs(&self, t: f64, x: &SVector<f64, 1>) -> SVector<f64, 1> {
        Vector1::new(-self.a * x[0] + self.b * (self.w * t).sin())
    }
    fn jacobian(&self, _t: f64, _x: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(-self.a)
    }
    fn time_derivative(&self, t: f64, _x: &SVector<f64, 1>) -> Option<SVector<f64, 1>> {
        Some(Vector1::new(self.b * self.w * (self.w * t).cos()))
    }
}

impl SensitivitySystem<1> for Forced {
    fn parameters(&self) -> usize {
        2
    }
    fn sensitivity_rhs(
        &self,
        t: f64,
        x: &SVector<f64, 1>,
        k: usize,
        s: &SVector<f64, 1>,
    ) -> SVector<f64, 1> {
        let fp = if k == 0 { -x[0] } else { (self.w * t).sin() };
        Vector1::new(-self.a * s[0] + fp)
    }
    fn sensitivity_jacobian_product(
        &self,
        _t: f64,
        _x: &SVector<f64, 1>,
        k: usize,
        _s: &SVector<f64, 1>,
        v: &SVector<f64, 1>,
    ) -> SVector<f64, 1> {
        // ∂/∂x (−a s + f_p): −v for a (f_a = −x), 0 for b.
        Vector1::new(if k == 0 { -v[0] } else { 0.0 })
    }
    fn sensitivity_time_derivative(
        &self,
        t: f64,
        _x: &SVector<f64, 1>,
        k: usize,
        _s: &SVector<f64, 1>,
    ) -> Option<SVector<f64, 1>> {
        Some(Vector1::new(if k == 0 {
            0.0
        } else {
            self.w * (self.w * t).cos()
        }))
    }
}

/// `x(t)` of [`Forced`] from `x(0) = x0`.
fn forced_x(a: f64, b: f64, w: f64, x0: f64, t: f64) -> f64 {
    let d = a * a + w * w;
    let part = b * (a * (w * t).sin() - w * (w * t).cos()) / d;
    let c = x0 + b * w / d;
    c * (-a * t).exp() + part
}

#[test]
fn forced_decay_sensitivities_match_the_closed_form() {
    let (a, b, w) = (3.0, 2.0, 5.0);
    let sys = Forced { a, b, w };
    let times: Vec<f64> = (0..=20).map(|i| 0.1 * i as f64).collect();
    let opts = RodasSensitivityOptions {
        rodas: RodasOptions {
            times: Some(times.clone()),
            ..RodasOptions::with_tolerances(1e-10, 1e-12)
        },
        scales: vec![a, b],
        ..RodasSensitivityOptions::default()
    };
    let sol = rodas_sensitivity(
        &sys,
        0.0,
        2.0,
        Vector1::new(1.0),
        vec![Vector1::zeros(); 2],
        &opts,
    )
    .unwrap();
    assert_eq!(sol.t, times);
    for (j, &t) in times.iter().enumerate() {
        // The sensitivities of the closed form by central differences of it (smooth, so
        // h = 1e-5 is exact to ≈ 1e-10).
        let d = 1e-5;
        let da = (forced_x(a + d, b, w, 1.0, t) - forced_x(a - d, b, w, 1.0, t)) / (2.0 * d);
        // Linear in b: exactly the particular solution's coefficient.
        let db = forced_x(a, 1.0, w, 0.0, t);
        assert!(
            (sol.x[j][0] - forced_x(a, b, w, 1.0, t)).abs() < 1e-9,
            "x at {t}"
        );
        assert!(
            (sol.s[j][0][0] - da).abs() < 1e-8,
            "dx/da at {t}: {} vs {da}",
            sol.s[j][0][0]
        );
        assert!(
            (sol.s[j][1][0] - db).abs() < 1e-9,
            "dx/db at {t}: {} vs {db}",
            sol.s[j][1][0]
        );
    }
}

/// A stiff linear pair `ẋ = A x`, `A = [[−1 − k, k], [k, −c − k]]` with `k = 1e4` (a stiff
/// mode at ≈ −2k) and the parameter `c`, which moves the slow mode: `∂x/∂c` from the closed
/// form `e^{At}x₀` (A is symmetric: its eigen-decomposition) by a central difference in `c`.
struct StiffPair {
    k: f64,
    c: f64,
}

impl StiffPair {
    fn a(&self) -> SMatrix<f64, 2, 2> {
        SMatrix::<f64, 2, 2>::new(-1.0 - self.k, self.k, self.k, -self.c - self.k)
    }
}

impl OdeSystem<2> for StiffPair {
    fn rhs(&self, _t: f64, x: &SVector<f64, 2>) -> SVector<f64, 2> {
        self.a() * x
    }
    fn jacobian(&self, _t: f64, _x: &SVector<f64, 2>) -> SMatrix<f64, 2, 2> {
        self.a()
    }
}

impl SensitivitySystem<2> for StiffPair {
    fn parameters(&self) -> usize {
        1
    }
    fn sensitivity_rhs(
        &self,
        _t: f64,
        x: &SVector<f64, 2>,
        _k: usize,
        s: &SVector<f64, 2>,
    ) -> SVector<f64, 2> {
        self.a() * s + Vector2::new(0.0, -x[1])
    }
    fn sensitivity_jacobian_product(
        &self,
        _t: f64,
        _x: &SVector<f64, 2>,
        _k: usize,
        _s: &SVector<f64, 2>,
        v: &SVector<f64, 2>,
    ) -> SVector<f64, 2> {
        Vector2::new(0.0, -v[1])
    }
}

#[test]
fn stiff_pair_sensitivity_matches_the_matrix_exponential() {
    let (k, c) = (1e4, 2.0);
    let sys = StiffPair { k, c };
    let x0 = Vector2::new(1.0, 0.0);
    let opts = RodasSensitivityOptions {
        rodas: RodasOptions {
            times: Some(vec![0.5, 1.0]),
            autonomous: true,
            ..RodasOptions::with_tolerances(1e-9, 1e-12)
        },
        scales: vec![c],
        ..RodasSensitivityOptions::default()
    };
    let sol = rodas_sensitivity(&sys, 0.0, 1.0, x0, vec![Vector2::zeros()], &opts).unwrap();
    let exact = |c: f64, t: f64| {
        let e = StiffPair { k, c }.a().symmetric_eigen();
        let d = SMatrix::<f64, 2, 2>::from_diagonal(&e.eigenvalues.map(|l| (l * t).exp()));
        e.eigenvectors * d * e.eigenvectors.transpose() * x0
    };
    for (j, &t) in [0.5, 1.0].iter().enumerate() {
        let dc = 1e-4;
        let ds = (exact(c + dc, t) - exact(c - dc, t)) / (2.0 * dc);
        for i in 0..2 {
            let rel = (sol.s[j][0][i] - ds[i]).abs() / ds.amax();
            assert!(
                rel < 1e-6,
                "∂x{i}/∂c at {t}: {} vs {}",
                sol.s[j][0][i],
                ds[i]
            );
        }
    }
    // The stiff mode (λ ≈ −2k) does not limit the steps: an explicit method's stability
    // bound |hλ| ≲ 3.3 would take ≈ 6000 over the span.
    assert!(sol.stats.steps < 1000, "{} steps", sol.stats.steps);
}

#[test]
fn a_sensitivity_count_that_is_not_the_parameters_is_refused() {
    let sys = StiffPair { k: 1.0, c: 1.0 };
    let e = rodas_sensitivity(
        &sys,
        0.0,
        1.0,
        Vector2::new(1.0, 0.0),
        vec![],
        &RodasSensitivityOptions::default(),
    );
    assert!(matches!(e, Err(SolveError::InvalidInput { .. })), "{e:?}");
}
