//! The compliant and slipping meshes converge to the rigid one as the contact stiffens
//! (O(1/k_mesh), damping ratio held) or the slip damping grows (O(1/c_mesh)); and the stiff
//! solver handles the stiff compliant case that explicit solvers crawl through.

use crate::common::tiltrotor::{P, effective_mesh_mass};
use gearbox::models::tiltrotor::{Compliant, Params, Rigid, Slip};
use gearbox::nalgebra::SVector;
use gearbox::{Dopri5Options, Model, ParamSet, Plant, RodasOptions, dopri5, jacobian_x, rodas};

const T: f64 = 2.0;
const TM: f64 = 30.0;

fn grid() -> Vec<f64> {
    (1..=80).map(|i| T * i as f64 / 80.0).collect()
}

fn rigid_twist() -> Vec<f64> {
    let p = Params::default().values();
    let sol = dopri5(
        &Plant::new(Rigid, p, vec![TM]),
        0.0,
        T,
        SVector::zeros(),
        &Dopri5Options {
            times: Some(grid()),
            ..Dopri5Options::with_tolerances(1e-11, 1e-14)
        },
    )
    .unwrap();
    sol.x.iter().map(|x| x[1]).collect()
}

/// The mesh damping that keeps the mesh mode at 5 % of critical.
fn c_for(k: f64, p: &Params) -> f64 {
    let m_eff = effective_mesh_mass(&P::from(&p.values()));
    0.1 * (k * m_eff).sqrt()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest twist difference from the rigid model of a variant (state 3 is the shaft
/// deflection in both the compliant and the slip variant), tight Rodas4 tolerances.
fn twist_error<M: Model<N>, const N: usize>(m: M, p: &Params, rigid: &[f64]) -> f64 {
    let sol = rodas(
        &Plant::new(m, p.values(), vec![TM]),
        0.0,
        T,
        SVector::zeros(),
        &RodasOptions {
            times: Some(grid()),
            ..RodasOptions::with_tolerances(1e-10, 1e-14)
        },
    )
    .unwrap();
    let twist: Vec<f64> = sol.x.iter().map(|x| x[3]).collect();
    max_diff(&twist, rigid)
}

/// Each tenfold increase divides the difference by about ten (slope −1 in log–log).
fn assert_first_order(errs: &[f64], what: &str) {
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (7.0..14.0).contains(&ratio),
            "{what} expected, ratios of {errs:?}"
        );
    }
}

#[test]
fn compliant_twist_converges_to_rigid_as_one_over_k_mesh() {
    let rigid = rigid_twist();
    let errs: Vec<f64> = [1e6, 1e7, 1e8]
        .iter()
        .map(|&k| {
            let mut p = Params::default();
            p.c_mesh = c_for(k, &p);
            p.k_mesh = k;
            twist_error(Compliant, &p, &rigid)
        })
        .collect();
    assert_first_order(&errs, "O(1/k)");
    assert!(errs[2] < 1e-3 * rigid.iter().fold(0.0f64, |m, v| m.max(v.abs())));
}

#[test]
fn slip_twist_converges_to_rigid_as_one_over_c_mesh() {
    let rigid = rigid_twist();
    let errs: Vec<f64> = [1e4, 1e5, 1e6]
        .iter()
        .map(|&c| {
            twist_error(
                Slip,
                &Params {
                    c_mesh: c,
                    ..Params::default()
                },
                &rigid,
            )
        })
        .collect();
    assert_first_order(&errs, "O(1/c)");
}

#[test]
fn compliant_eigenvalues_tend_to_rigid_ones_and_the_mesh_mode_to_sqrt_k_over_m_eff() {
    let p0 = Params::default();
    let rigid = {
        let (_, a) = jacobian_x(&Rigid, &p0.values(), &SVector::zeros(), &[0.0]);
        let mut ev: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        ev
    };
    for k in [1e8, 1e9] {
        let mut p = Params::default();
        p.c_mesh = c_for(k, &p);
        p.k_mesh = k;
        let (_, a) = jacobian_x(&Compliant, &p.values(), &SVector::zeros(), &[0.0]);
        let mut ev: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        for (s, r) in ev.iter().zip(&rigid) {
            assert!(
                (s - r).norm() < 2e3 / k * r.norm().max(1.0),
                "slow eigenvalue {s} vs rigid {r} at k = {k}"
            );
        }
        let m_eff = effective_mesh_mass(&P::from(&p.values()));
        let wn = ev[4].norm();
        assert!(
            (wn / (k / m_eff).sqrt() - 1.0).abs() < 0.01,
            "mesh mode {wn} vs {}",
            (k / m_eff).sqrt()
        );
    }
}

#[test]
fn stiff_solver_on_the_stiff_compliant_case() {
    // k_mesh = 1e8 with 5 % mesh damping, Tm = 30, [0, 5], rtol 1e-6, atol 1e-10.
    let p = Params::default();
    assert_eq!(p.k_mesh, 1e8);
    let times: Vec<f64> = (1..=10).map(|i| 0.5 * i as f64).collect();
    let plant = Plant::new(Compliant, p.values(), vec![TM]);
    let stiff = rodas(
        &plant,
        0.0,
        5.0,
        SVector::zeros(),
        &RodasOptions {
            times: Some(times.clone()),
            ..RodasOptions::with_tolerances(1e-6, 1e-10)
        },
    )
    .unwrap();
    assert!(stiff.stats.steps < 500, "{} steps", stiff.stats.steps);
    let reference = dopri5(
        &plant,
        0.0,
        5.0,
        SVector::zeros(),
        &Dopri5Options {
            times: Some(times),
            stiffness_check: None,
            max_steps: 1_000_000,
            ..Dopri5Options::with_tolerances(1e-10, 1e-14)
        },
    )
    .unwrap();
    for i in [0, 1, 2, 3] {
        let scale = reference.x.iter().map(|x| x[i].abs()).fold(0.0, f64::max);
        for (a, b) in stiff.x.iter().zip(&reference.x) {
            assert!(
                (a[i] - b[i]).abs() <= 1e-6 * scale,
                "state {} differs: {} vs {}",
                Compliant::STATES[i],
                a[i],
                b[i]
            );
        }
    }
    // dopri5 at the same tolerance needs tens of times more steps (about 12,700).
    let explicit = dopri5(
        &plant,
        0.0,
        5.0,
        SVector::zeros(),
        &Dopri5Options {
            stiffness_check: None,
            ..Dopri5Options::with_tolerances(1e-6, 1e-10)
        },
    )
    .unwrap();
    assert!(
        explicit.stats.steps > 20 * stiff.stats.steps,
        "dopri5 {} vs stiff {}",
        explicit.stats.steps,
        stiff.stats.steps
    );
}
