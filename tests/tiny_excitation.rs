//! A periodic orbit whose excitation is tiny (issue 24): the spur pair with a mesh-stiffness
//! variation of one part in a million and no transmission error, meshing near its mesh
//! resonance, at t_p = 10 N·m. The mean speeds (hundreds of rad/s) are exact from the first
//! guess, the DTE's vibration is of 1e-11 m: a residual in mixed units is the speeds' and
//! accepted the guess at once (a first harmonic 9.4× too small). Judged per state, Newton
//! closes the deflection, and the first harmonic is the linear frequency response's.

use gearbox::models::spur_pair::{Compliant, Params};
use gearbox::nalgebra::{Complex, SMatrix, SVector};
use gearbox::periodic::harmonics::harmonic;
use gearbox::{DteOptions, Model, ParamSet, Period, Plant, frozen_state, sample_orbit, shoot};

/// The operating point: eps = 1e-6, e_te = 0, omega = 1266 rad/s, t_p = 10 N·m.
fn params() -> Params {
    Params {
        eps: 1e-6,
        e_te: 0.0,
        omega: 1266.0,
        ..Params::default()
    }
}

const T_P: f64 = 10.0;

/// The first harmonic of the DTE to first order in ε, by hand: the mesh force is
/// `k_m(1 + ε cos φ)δ + c_m δ̇` with `δ = δ_s + δ₁`, `δ_s = t_p/(r_p k_m)` the static
/// deflection, so to first order the variation acts as a force `ε k_m δ_s cos Ωt`
/// (`Ω = z_p ω`) on the linear pair
/// `j_p Ω̇_p = −r_p F`, `j_g Ω̇_g = −b_g Ω_g + r_g F`, `δ̇ = r_p Ω_p − r_g Ω_g`,
/// `F = k_m δ + c_m δ̇ + f`. Its amplitude is `|X_δ| ε k_m δ_s` with
/// `X = (iΩ I − A)⁻¹ B`. The ε² terms carry no first harmonic (they are the mean and the
/// second), so the error is relative O(ε²) = 1e-12.
fn linear_first_harmonic(p: &Params) -> f64 {
    let (jp, jg, rp, rg, k, c, b) = (p.j_p, p.j_g, p.r_p, p.r_g, p.k_m, p.c_m, p.b_g);
    // States (Ω_p, Ω_g, δ); F = k δ + c (r_p Ω_p − r_g Ω_g) + f.
    #[rustfmt::skip]
    let a = SMatrix::<f64, 3, 3>::new(
        -rp * c * rp / jp, rp * c * rg / jp, -rp * k / jp,
        rg * c * rp / jg, (-b - rg * c * rg) / jg, rg * k / jg,
        rp, -rg, 0.0,
    );
    let bvec = SVector::<f64, 3>::new(-rp / jp, rg / jg, 0.0);
    let w = p.z_p * p.omega;
    let m = SMatrix::<Complex<f64>, 3, 3>::from_fn(|i, j| {
        let d = if i == j {
            Complex::new(0.0, w)
        } else {
            Complex::new(0.0, 0.0)
        };
        d - Complex::new(a[(i, j)], 0.0)
    });
    let rhs = bvec.map(|v| Complex::new(v, 0.0));
    let x = m
        .lu()
        .solve(&rhs)
        .expect("iΩ is not an eigenvalue of the damped pair");
    let static_deflection = T_P / (rp * k);
    x[2].norm() * p.eps * k * static_deflection
}

#[test]
fn a_tiny_excitation_gives_the_linear_response_first_harmonic() {
    let p = params();
    let pv = p.values();
    let u = [T_P];
    let want = linear_first_harmonic(&p);
    // The resonance: Ω within a percent of the mesh mode, so the guess's DTE (constant)
    // is far from the orbit's.
    let me = 1.0 / (p.r_p * p.r_p / p.j_p + p.r_g * p.r_g / p.j_g);
    let wn = (p.k_m / me).sqrt();
    assert!(((p.z_p * p.omega) / wn - 1.0).abs() < 0.01);
    let phase = Compliant::STATES
        .iter()
        .position(|s| *s == "phase(mesh)")
        .unwrap();
    let dte = Compliant::STATES
        .iter()
        .position(|s| *s == "deflection(mesh)")
        .unwrap();
    let plant = Plant::new(Compliant, pv.clone(), u.to_vec());
    let guess = frozen_state(&Compliant, &pv, &u, &[phase]);
    let opts = DteOptions::default().shooting;
    let period = Period::Cyclic {
        state: phase,
        advance: std::f64::consts::TAU,
        guess: std::f64::consts::TAU / (p.z_p * p.omega),
    };
    let orbit = shoot(&plant, period, 0.0, guess, &opts).unwrap();
    assert!(orbit.iterations >= 1, "the guess is not the orbit");
    assert!(orbit.scaled_residual <= opts.tol);
    let s = sample_orbit(&plant, &orbit, 256, &opts).unwrap();
    let a1 = harmonic(&s.component(dte), 1).unwrap().amplitude;
    let rel = (a1 - want).abs() / want;
    assert!(
        rel < 1e-6,
        "first harmonic {a1:e} vs {want:e} (rel {rel:e})"
    );
}
