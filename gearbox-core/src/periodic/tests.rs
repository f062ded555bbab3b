//! Shooting, Floquet multipliers, harmonics and continuation against closed forms and
//! independent computations (eigenvalues of a constant matrix, a long simulation with
//! `dopri5`, first-order perturbation theory, the Mathieu instability band).

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix, SMatrix, SVector, Vector2, Vector3};

use super::*;
use crate::ode::dopri5::{Dopri5Options, dopri5};
use crate::{OdeSystem, eigenvalues};

/// `ẋ = A x + g(t)`.
struct Linear<const N: usize, G> {
    a: SMatrix<f64, N, N>,
    g: G,
}

impl<const N: usize, G: Fn(f64) -> SVector<f64, N>> OdeSystem<N> for Linear<N, G> {
    fn rhs(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.a * x + (self.g)(t)
    }
    fn jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.a
    }
}

/// `m ẍ + c ẋ + k x = f0 cos ωt` as `(x, v)`.
fn forced(m: f64, c: f64, k: f64, f0: f64, w: f64) -> Linear<2, impl Fn(f64) -> Vector2<f64>> {
    Linear {
        a: SMatrix::<f64, 2, 2>::new(0.0, 1.0, -k / m, -c / m),
        g: move |t: f64| Vector2::new(0.0, f0 / m * (w * t).cos()),
    }
}

/// `X = f0/(k − mω² + icω)`: the steady state is `Re(X e^{iωt})`.
fn forced_phasor(m: f64, c: f64, k: f64, f0: f64, w: f64) -> Complex<f64> {
    Complex::new(f0, 0.0) / Complex::new(k - m * w * w, c * w)
}

/// One mesh with parametric stiffness, `m ẍ + c ẋ + k0 (1 + ε cos ω_m t) x = F`, as `(x, v)`.
#[derive(Clone, Copy)]
struct Mesh {
    m: f64,
    c: f64,
    k0: f64,
    eps: f64,
    wm: f64,
    f: f64,
}

impl Mesh {
    /// `m = k0 = 1` (so `ω_n = 1`), `F = 1` (so `x_s = F/k0 = 1`), damping ratio `zeta`.
    fn unit(zeta: f64, eps: f64, wm: f64) -> Self {
        Self {
            m: 1.0,
            c: 2.0 * zeta,
            k0: 1.0,
            eps,
            wm,
            f: 1.0,
        }
    }
    fn stiffness(&self, t: f64) -> f64 {
        self.k0 * (1.0 + self.eps * (self.wm * t).cos())
    }
    fn period(&self) -> f64 {
        TAU / self.wm
    }
}

impl OdeSystem<2> for Mesh {
    fn rhs(&self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            x[1],
            (self.f - self.c * x[1] - self.stiffness(t) * x[0]) / self.m,
        )
    }
    fn jacobian(&self, t: f64, _x: &Vector2<f64>) -> SMatrix<f64, 2, 2> {
        SMatrix::<f64, 2, 2>::new(0.0, 1.0, -self.stiffness(t) / self.m, -self.c / self.m)
    }
}

/// The same mesh made autonomous by its phase `φ̇ = ω_m`: states `(φ, x, v)`.
struct CyclicMesh(Mesh);

impl OdeSystem<3> for CyclicMesh {
    fn rhs(&self, _t: f64, y: &Vector3<f64>) -> Vector3<f64> {
        let m = &self.0;
        let k = m.k0 * (1.0 + m.eps * y[0].cos());
        Vector3::new(m.wm, y[2], (m.f - m.c * y[2] - k * y[1]) / m.m)
    }
    fn jacobian(&self, _t: f64, y: &Vector3<f64>) -> SMatrix<f64, 3, 3> {
        let m = &self.0;
        let k = m.k0 * (1.0 + m.eps * y[0].cos());
        let dk = -m.k0 * m.eps * y[0].sin();
        SMatrix::<f64, 3, 3>::new(
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            -dk * y[1] / m.m,
            -k / m.m,
            -m.c / m.m,
        )
    }
}

/// `ẍ + c ẋ + x + β x³ = f0 cos ωt`, a hardening Duffing oscillator.
struct Duffing {
    c: f64,
    beta: f64,
    f0: f64,
    w: f64,
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        let acc = self.f0 * (self.w * t).cos() - self.c * x[1] - x[0] - self.beta * x[0].powi(3);
        Vector2::new(x[1], acc)
    }
    fn jacobian(&self, _t: f64, x: &Vector2<f64>) -> SMatrix<f64, 2, 2> {
        SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0 - 3.0 * self.beta * x[0] * x[0], -self.c)
    }
}

fn opts() -> ShootingOptions {
    ShootingOptions::default()
}

/// The distance from `z` to the nearest of `set`.
fn nearest(z: Complex<f64>, set: &[Complex<f64>]) -> f64 {
    set.iter()
        .map(|w| (w - z).norm())
        .fold(f64::INFINITY, f64::min)
}

/// A constant-coefficient system: the multipliers are `e^{λT}` for the eigenvalues `λ` of
/// `A` (computed here by the Schur form of `A`, not by integration). Two masses on springs
/// and dampers, the first forced by `sin ωt` (the forcing sets the period, not the
/// multipliers).
#[test]
fn multipliers_of_a_constant_system_are_exponentials_of_its_eigenvalues() {
    let (m1, m2, k1, k2, c1, c2) = (1.0, 0.5, 3.0, 2.0, 0.05, 0.02);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::new(
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -(k1 + k2) / m1, k2 / m1, -(c1 + c2) / m1, c2 / m1,
        k2 / m2, -k2 / m2, c2 / m2, -c2 / m2,
    );
    let w = 1.3;
    let sys = Linear {
        a,
        g: move |t: f64| SVector::<f64, 4>::new(0.0, 0.0, (w * t).sin() / m1, 0.0),
    };
    let t = TAU / w;
    let orbit = shoot(&sys, Period::Fixed(t), 0.0, SVector::zeros(), &opts()).unwrap();
    let lambda = eigenvalues(&DMatrix::from_column_slice(4, 4, a.as_slice()), "A", "test").unwrap();
    assert_eq!(orbit.multipliers.len(), 4);
    for l in &lambda {
        let mu = (l * t).exp();
        let d = nearest(mu, &orbit.multipliers);
        assert!(
            d < 1e-9,
            "e^(λT) = {mu} is {d:e} from {:?}",
            orbit.multipliers
        );
    }
    // The exponents are the eigenvalues up to multiples of 2πi/T (the principal logarithm
    // folds the imaginary parts into (−π/T, π/T]).
    for rho in orbit.exponents() {
        let folds = |l: &Complex<f64>| {
            let turns = (l.im - rho.im) * t / TAU;
            (l.re - rho.re).abs() < 1e-8 && (turns - turns.round()).abs() < 1e-8
        };
        assert!(lambda.iter().any(folds), "{rho} vs {lambda:?}");
    }
    assert_eq!(orbit.stability, Stability::Stable);
    let sorted = orbit
        .multipliers
        .windows(2)
        .all(|p| p[0].norm() >= p[1].norm());
    assert!(sorted);
}

/// `m ẍ + c ẋ + k x = F0 cos ωt`: the orbit is `Re(X e^{iωt})`, `X = F0/(k − mω² + icω)`,
/// and its first harmonic has amplitude `|X|` and phase `arg X`.
#[test]
fn forced_oscillator_orbit_and_first_harmonic_are_the_analytic_ones() {
    let (m, c, k, f0, w) = (2.0, 0.3, 5.0, 0.7, 1.9);
    let sys = forced(m, c, k, f0, w);
    let x = forced_phasor(m, c, k, f0, w);
    let orbit = shoot(&sys, Period::Fixed(TAU / w), 0.0, SVector::zeros(), &opts()).unwrap();
    assert!((orbit.x0[0] - x.re).abs() < 1e-10, "{}", orbit.x0);
    assert!((orbit.x0[1] - (-w * x.im)).abs() < 1e-10, "{}", orbit.x0);
    // Linear: one Newton step from any guess.
    assert_eq!(orbit.iterations, 1);
    let s = sample_orbit(&sys, &orbit, 128, &opts()).unwrap();
    let f = fourier(&s.component(0), 3).unwrap();
    assert!((f.harmonics[0].amplitude - x.norm()).abs() < 1e-10);
    assert!((f.harmonics[0].phase - x.arg()).abs() < 1e-9);
    assert!(f.mean.abs() < 1e-10 && f.harmonics[1].amplitude < 1e-10);
    assert!((peak_to_peak(&s.component(0)).unwrap() - 2.0 * x.norm()).abs() < 1e-6);
}

/// For small ε the mesh deflection is `x_s + ε x₁ + O(ε²)` with
/// `m ẍ₁ + c ẋ₁ + k0 x₁ = −k0 x_s cos ω_m t`, so the first harmonic is `ε x_s |H(iω_m)|`,
/// `H(iω) = k0/(k0 − mω² + icω)`, to relative order ε (the ε² term has no first harmonic,
/// so the first-harmonic error is O(ε³), relative O(ε²)).
#[test]
fn parametric_mesh_first_harmonic_to_first_order() {
    for eps in [0.01, 0.02] {
        let mesh = Mesh::unit(0.05, eps, 0.7);
        let orbit = shoot(
            &mesh,
            Period::Fixed(mesh.period()),
            0.0,
            SVector::zeros(),
            &opts(),
        )
        .unwrap();
        let s = sample_orbit(&mesh, &orbit, 64, &opts()).unwrap();
        let a1 = harmonic(&s.component(0), 1).unwrap().amplitude;
        let w = mesh.wm;
        let h = Complex::new(mesh.k0, 0.0) / Complex::new(mesh.k0 - mesh.m * w * w, mesh.c * w);
        let first_order = eps * (mesh.f / mesh.k0) * h.norm();
        let rel = (a1 - first_order).abs() / first_order;
        assert!(
            rel < 3.0 * eps,
            "ε = {eps}: {a1} vs {first_order} (rel {rel:e})"
        );
        // The closer agreement: relative O(ε²) (observed 0.46 ε²).
        assert!(rel < eps * eps, "ε = {eps}: rel {rel:e}");
        assert_eq!(orbit.stability, Stability::Stable);
    }
}

/// The edges of the principal parametric instability band, by bisection on ω_m with the
/// largest multiplier, against the first-order formula `2ω_n(1 ± √((ε/4)² − ζ²))`.
fn band_edges(eps: f64, zeta: f64) -> [(f64, f64); 2] {
    let radius = |wm: f64| {
        let mesh = Mesh::unit(zeta, eps, wm);
        shoot(
            &mesh,
            Period::Fixed(mesh.period()),
            0.0,
            SVector::zeros(),
            &opts(),
        )
        .unwrap()
        .spectral_radius()
    };
    let half = ((eps / 4.0).powi(2) - zeta * zeta).sqrt();
    let mut edges = [(0.0, 0.0); 2];
    for (e, sign) in edges.iter_mut().zip([-1.0, 1.0]) {
        // The band centre is unstable and 2(1 ± 3·half) outside it is stable.
        let (mut inside, mut outside) = (2.0, 2.0 * (1.0 + sign * 3.0 * half));
        assert!(radius(inside) > 1.0 && radius(outside) < 1.0);
        while (outside - inside).abs() > 1e-9 {
            let mid = 0.5 * (inside + outside);
            if radius(mid) > 1.0 {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        *e = (0.5 * (inside + outside), 2.0 * (1.0 + sign * half));
    }
    edges
}

/// Principal parametric resonance: unstable inside `2ω_n(1 ± √((ε/4)² − ζ²))`, stable
/// outside. The formula is first order in ε; the Mathieu tongue's second-order term
/// (`δ = 1/4 ± ε'/2 − ε'²/8` for `x'' + (δ + ε' cos τ)x = 0`) moves both undamped edges by
/// `−2ω_n ε²/64`, i.e. 3e-4 at ε = 0.1. The tolerance `ε²/8` leaves a factor 4 for that
/// term and the damping's share; halving ε must shrink the error (by about 4: asserted 2).
#[test]
fn principal_parametric_instability_band() {
    let zeta = 0.005;
    let mut worst = Vec::new();
    for eps in [0.1, 0.05] {
        let edges = band_edges(eps, zeta);
        let err = edges
            .iter()
            .map(|(found, formula)| (found - formula).abs())
            .fold(0.0, f64::max);
        assert!(
            err < eps * eps / 8.0,
            "ε = {eps}: edges {edges:?}, error {err:e}"
        );
        // The second-order term lowers both edges (observed 3.5e-4 at ε = 0.1, 1.0e-4 at
        // ε = 0.05, against 2ε²/64 = 3.1e-4 and 7.8e-5 undamped).
        assert!(
            edges.iter().all(|(found, formula)| found < formula),
            "{edges:?}"
        );
        worst.push(err);
        // The verdicts inside and outside.
        let (lo, hi) = (edges[0].0, edges[1].0);
        for (wm, want) in [
            (0.5 * (lo + hi), Stability::Unstable),
            (lo - 0.01, Stability::Stable),
            (hi + 0.01, Stability::Stable),
        ] {
            let mesh = Mesh::unit(zeta, eps, wm);
            let o = shoot(
                &mesh,
                Period::Fixed(mesh.period()),
                0.0,
                SVector::zeros(),
                &opts(),
            );
            assert_eq!(o.unwrap().stability, want, "ω_m = {wm}");
        }
    }
    assert!(worst[1] < worst[0] / 2.0, "errors {worst:?}");
}

/// The orbit is the cycle a long simulation settles on: `dopri5` at rtol 1e-12 over
/// `t > 27.7/(ζω_n)` (so that `e^{−ζω_n t} < 1e-12`), then `x(kT)` for the last periods.
#[test]
fn orbit_is_the_settled_cycle_of_a_long_simulation() {
    let mesh = Mesh::unit(0.05, 0.1, 1.5);
    let t = mesh.period();
    let orbit = shoot(&mesh, Period::Fixed(t), 0.0, SVector::zeros(), &opts()).unwrap();
    assert_eq!(orbit.stability, Stability::Stable);
    let settle = (1e12f64).ln() / (0.05 * 1.0);
    let k = (settle / t).ceil() as usize + 3;
    let times: Vec<f64> = (k - 3..=k).map(|j| j as f64 * t).collect();
    let dopts = Dopri5Options {
        times: Some(times.clone()),
        max_steps: 1_000_000,
        ..Dopri5Options::with_tolerances(1e-12, 1e-14)
    };
    let sim = dopri5(&mesh, 0.0, times[3], Vector2::zeros(), &dopts).unwrap();
    for x in &sim.x {
        let d = (x - orbit.x0).amax();
        assert!(d < 1e-8, "x(kT) = {x} vs x0 = {} ({d:e})", orbit.x0);
    }
}

/// The mesh with its phase as a state: the period found is `2π/ω_m`, the orbit is the
/// fixed-period one, and the two nontrivial multipliers are the fixed-period ones; the full
/// monodromy also has the trivial multiplier 1.
#[test]
fn cyclic_period_matches_the_fixed_period_orbit() {
    for (eps, wm) in [(0.1, 1.5), (0.3, 2.0)] {
        let mesh = Mesh::unit(0.05, eps, wm);
        let fixed = shoot(
            &mesh,
            Period::Fixed(mesh.period()),
            0.0,
            SVector::zeros(),
            &opts(),
        )
        .unwrap();
        let period = Period::Cyclic {
            state: 0,
            advance: TAU,
            guess: 1.1 * mesh.period(),
        };
        let cyc = shoot(&CyclicMesh(mesh), period, 0.0, Vector3::zeros(), &opts()).unwrap();
        assert!(
            (cyc.period - TAU / wm).abs() < 1e-10,
            "{} vs {}",
            cyc.period,
            TAU / wm
        );
        assert_eq!(cyc.x0[0], 0.0, "the section state is held");
        assert!((cyc.x0[1] - fixed.x0[0]).abs() < 1e-9 && (cyc.x0[2] - fixed.x0[1]).abs() < 1e-9);
        assert_eq!(cyc.multipliers.len(), 2);
        for mu in &fixed.multipliers {
            assert!(
                nearest(*mu, &cyc.multipliers) < 1e-9,
                "{mu} vs {:?}",
                cyc.multipliers
            );
        }
        assert_eq!(cyc.stability, fixed.stability);
        let full = floquet_multipliers(&cyc.monodromy).unwrap();
        assert!(nearest(Complex::new(1.0, 0.0), &full) < 1e-9, "{full:?}");
        assert!(cyc.iterations > 1, "the period is a nonlinear unknown");
    }
}

/// Two equal discs joined by a shaft, the first driven by `T0 cos ωt`, nothing to ground:
/// the common angle is free (multiplier exactly 1, with the common speed in a Jordan
/// block), so `Φ − I` is singular. The minimum-norm Newton step keeps the free component of
/// the guess, `θ1 + θ2`, and the rest is the analytic steady state:
/// `δ = θ1 − θ2 = Re(D e^{iωt})`, `D = (μT0/J)/(k − μω² + icω)` with `μ = J/2`, and the
/// common angle `θ_c = −T0/(2Jω²) cos ωt + const`.
#[test]
fn free_rotation_converges_to_the_nearest_orbit_and_is_marginal() {
    let (j, k, c, t0, w) = (0.5, 40.0, 0.4, 2.0, 5.0);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::new(
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -k / j, k / j, -c / j, c / j,
        k / j, -k / j, c / j, -c / j,
    );
    let sys = Linear {
        a,
        g: move |t: f64| SVector::<f64, 4>::new(0.0, 0.0, t0 / j * (w * t).cos(), 0.0),
    };
    let guess = SVector::<f64, 4>::new(0.3, 0.1, 0.0, 0.0);
    let orbit = shoot(&sys, Period::Fixed(TAU / w), 0.0, guess, &opts()).unwrap();
    let mu = j / 2.0;
    let d = Complex::new(mu * t0 / j, 0.0) / Complex::new(k - mu * w * w, c * w);
    let x = orbit.x0;
    assert!(
        (x[0] + x[1] - 0.4).abs() < 1e-12,
        "the free component moved: {x}"
    );
    let thc = 0.2; // (θ1 + θ2)/2 of the guess
    // θ_c(0) = thc, so θ1,2(0) = θ_c(0) ± δ(0)/2; speeds ω_c(0) ± δ̇(0)/2 with
    // ω_c(0) = T0/(2Jω)·sin 0 = 0.
    assert!((x[0] - (thc + d.re / 2.0)).abs() < 1e-10, "{x}");
    assert!((x[1] - (thc - d.re / 2.0)).abs() < 1e-10, "{x}");
    assert!((x[2] - (-w * d.im / 2.0)).abs() < 1e-10, "{x}");
    assert!((x[3] - (w * d.im / 2.0)).abs() < 1e-10, "{x}");
    assert_eq!(orbit.stability, Stability::Marginal);
    assert!(nearest(Complex::new(1.0, 0.0), &orbit.multipliers) < 1e-7);
}

#[test]
fn failures_are_typed_errors() {
    let duffing = Duffing {
        c: 0.1,
        beta: 1.0,
        f0: 5.0,
        w: 1.2,
    };
    let t = TAU / duffing.w;
    let few = ShootingOptions {
        max_iter: 1,
        ..opts()
    };
    let e = shoot(
        &duffing,
        Period::Fixed(t),
        0.0,
        Vector2::new(10.0, 0.0),
        &few,
    )
    .unwrap_err();
    match e {
        PeriodicError::NoConvergence {
            iterations,
            residual,
            tolerance,
            ..
        } => {
            assert_eq!(iterations, 1);
            assert!(residual > tolerance);
        }
        other => panic!("expected NoConvergence, got {other}"),
    }
    let lin = forced(1.0, 0.1, 1.0, 1.0, 1.0);
    let bad = [
        Period::Fixed(-1.0),
        Period::Fixed(f64::NAN),
        Period::Cyclic {
            state: 2,
            advance: TAU,
            guess: 1.0,
        },
        Period::Cyclic {
            state: 0,
            advance: 0.0,
            guess: 1.0,
        },
    ];
    for p in bad {
        let r = shoot(&lin, p, 0.0, Vector2::zeros(), &opts());
        assert!(
            matches!(r, Err(PeriodicError::InvalidInput { .. })),
            "{p:?}"
        );
    }
    let nan = Vector2::new(f64::NAN, 0.0);
    assert!(shoot(&lin, Period::Fixed(1.0), 0.0, nan, &opts()).is_err());
    // A blow-up inside the period (ẋ = x² + cos t from x = 2) is an integration error.
    let blow = crate::FnSystem {
        f: |t: f64, x: &SVector<f64, 1>| SVector::<f64, 1>::new(x[0] * x[0] + t.cos()),
        jac: |_t: f64, x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(2.0 * x[0]),
    };
    let e = shoot(
        &blow,
        Period::Fixed(TAU),
        0.0,
        SVector::<f64, 1>::new(2.0),
        &opts(),
    );
    assert!(matches!(e, Err(PeriodicError::Integration { .. })), "{e:?}");
}

/// A sweep of ω for the forced oscillator matches `|X(ω)|` at every point; on a Duffing
/// oscillator (where Newton needs several steps) the continued sweep needs fewer Newton
/// steps in total than cold starts from rest. (On a linear system both take exactly one
/// step per point.) A point that cannot be solved is recorded and the sweep goes on.
#[test]
fn continuation_over_the_forcing_frequency() {
    let (m, c, k, f0) = (1.0, 0.1, 1.0, 0.2);
    let values: Vec<f64> = (0..21).map(|i| 0.5 + 0.05 * i as f64).collect();
    let sweep = continuation(&values, 0.0, SVector::zeros(), &opts(), |w| {
        (forced(m, c, k, f0, w), Period::Fixed(TAU / w))
    });
    for p in &sweep {
        let orbit = p.orbit().unwrap();
        let s = sample_orbit(&forced(m, c, k, f0, p.value), orbit, 32, &opts()).unwrap();
        let a1 = harmonic(&s.component(0), 1).unwrap().amplitude;
        let exact = forced_phasor(m, c, k, f0, p.value).norm();
        assert!(
            (a1 - exact).abs() < 1e-9 * exact.max(1.0),
            "ω = {}",
            p.value
        );
    }

    let duffing = |w: f64| Duffing {
        c: 0.2,
        beta: 0.5,
        f0: 0.3,
        w,
    };
    let values: Vec<f64> = (0..11).map(|i| 0.5 + 0.03 * i as f64).collect();
    let warm = continuation(&values, 0.0, SVector::zeros(), &opts(), |w| {
        (duffing(w), Period::Fixed(TAU / w))
    });
    let warm_steps: usize = warm.iter().map(|p| p.orbit().unwrap().iterations).sum();
    let cold_steps: usize = values
        .iter()
        .map(|&w| {
            shoot(
                &duffing(w),
                Period::Fixed(TAU / w),
                0.0,
                SVector::zeros(),
                &opts(),
            )
            .unwrap()
            .iterations
        })
        .sum();
    assert!(
        warm_steps < cold_steps,
        "warm {warm_steps}, cold {cold_steps}"
    );
    // Same orbits either way (a unique stable orbit at these frequencies).
    for (p, &w) in warm.iter().zip(&values) {
        let cold = shoot(
            &duffing(w),
            Period::Fixed(TAU / w),
            0.0,
            SVector::zeros(),
            &opts(),
        );
        assert!((p.orbit().unwrap().x0 - cold.unwrap().x0).amax() < 1e-9);
    }

    // A value with no usable period fails alone; the next one continues from the last good.
    let values = [0.8, 0.85, -1.0, 0.9, 0.95];
    let sweep = continuation(&values, 0.0, SVector::zeros(), &opts(), |w| {
        (forced(m, c, k, f0, w), Period::Fixed(TAU / w))
    });
    assert!(matches!(
        sweep[2].result,
        Err(PeriodicError::InvalidInput { .. })
    ));
    assert!(
        sweep
            .iter()
            .enumerate()
            .all(|(i, p)| i == 2 || p.orbit().is_some())
    );
}

/// A cyclic sweep: the predicted period replaces the closure's guess.
#[test]
fn cyclic_continuation_predicts_the_period() {
    let values: Vec<f64> = (0..6).map(|i| 1.2 + 0.1 * i as f64).collect();
    let sweep = continuation(&values, 0.0, Vector3::zeros(), &opts(), |wm| {
        // A fair guess at the first value only; a useless one after it, which the
        // continuation replaces by its prediction.
        let guess = if wm == 1.2 { 1.1 * TAU / wm } else { 1.0 };
        let period = Period::Cyclic {
            state: 0,
            advance: TAU,
            guess,
        };
        (CyclicMesh(Mesh::unit(0.05, 0.1, wm)), period)
    });
    for p in &sweep {
        let o = p.orbit().unwrap();
        assert!((o.period - TAU / p.value).abs() < 1e-10, "{}", p.value);
    }
}
