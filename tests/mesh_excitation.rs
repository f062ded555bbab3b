//! Teeth, mesh orders and mesh excitation: the generated equations of the excited spur pair
//! against a hand derivation, its exact Jacobian against central differences, the energy
//! balance with the excitation's power, and the planetary's mesh order and Campbell
//! crossings against their closed forms.

use gearbox::models::{planetary, spur_pair};
use gearbox::nalgebra::SVector;
use gearbox::{CampbellOptions, Model, ParamSet, campbell, energy_residual, jacobian_x};

/// The spur pair's equations written out by hand: δ_e = δ + e(φ), force
/// F = k·(1 + ε cos φ)·δ_e + c·(δ̇ + e'(φ)·φ̇), φ̇ = z_p·Ω̄.
fn spur_by_hand(p: &spur_pair::Params, x: &[f64; 4], t_p: f64) -> [f64; 4] {
    let [wp, wg, d, phi] = *x;
    let rate = p.r_p * wp - p.r_g * wg;
    let phir = p.z_p * p.omega;
    let e = p.e_te * phi.sin();
    let de = p.e_te * phi.cos();
    let f = p.k_m * (1.0 + p.eps * phi.cos()) * (d + e) + p.c_m * (rate + de * phir);
    [
        (t_p - p.r_p * f) / p.j_p,
        (p.r_g * f - p.b_g * wg) / p.j_g,
        rate,
        phir,
    ]
}

fn states() -> Vec<[f64; 4]> {
    vec![
        [150.0, 74.0, 1.3e-6, 0.4],
        [-20.0, 31.0, -2.0e-6, 2.9],
        [400.0, 201.0, 4.0e-7, 17.3],
    ]
}

#[test]
fn spur_pair_equals_its_hand_derivation() {
    let p = spur_pair::Params::default();
    let v = p.values();
    for x in states() {
        let got = spur_pair::Compliant.rhs(&v, &x, &[7.5]);
        let want = spur_by_hand(&p, &x, 7.5);
        for i in 0..4 {
            let tol = 1e-12 * want[i].abs().max(1.0);
            assert!(
                (got[i] - want[i]).abs() <= tol,
                "{}: {} vs {}",
                spur_pair::Compliant::STATES[i],
                got[i],
                want[i]
            );
        }
    }
}

#[test]
fn spur_pair_jacobian_equals_central_differences() {
    let p = spur_pair::Params::default().values();
    for x in states() {
        let xs = SVector::from(x);
        let (_, jac) = jacobian_x(&spur_pair::Compliant, &p, &xs, &[7.5]);
        for j in 0..4 {
            let h = 1e-6 * x[j].abs().max(1e-9);
            let (mut a, mut b) = (x, x);
            a[j] += h;
            b[j] -= h;
            let fa = spur_pair::Compliant.rhs(&p, &a, &[7.5]);
            let fb = spur_pair::Compliant.rhs(&p, &b, &[7.5]);
            for i in 0..4 {
                let fd = (fa[i] - fb[i]) / (2.0 * h);
                let scale = fd.abs().max(jac[(i, j)].abs()).max(1e-3);
                assert!(
                    (fd - jac[(i, j)]).abs() <= 1e-5 * scale,
                    "∂f{i}/∂x{j}: dual {} vs central {fd}",
                    jac[(i, j)]
                );
            }
        }
    }
}

#[test]
fn spur_pair_energy_balance_counts_the_excitation_power() {
    // dE/dt = P_in − P_diss with P_in including (v'(φ)·E(δ_e) + F·e'(φ))·φ̇: the identity
    // at states where the stiffness and the error vary fast.
    let p = spur_pair::Params::default().values();
    for x in states() {
        let (res, scale) = energy_residual(&spur_pair::Compliant, &p, &SVector::from(x), &[7.5]);
        assert!(
            res.abs() <= 1e-10 * scale,
            "energy residual {res} (scale {scale})"
        );
    }
}

#[test]
fn planetary_mesh_order_is_z_s_times_one_minus_one_over_g() {
    let p = planetary::Params::default();
    let v = p.values();
    let g = 1.0 + p.z_r / p.z_s;
    let want = p.z_s * (1.0 - 1.0 / g);
    for variant in ["rigid", "compliant"] {
        let orders = match variant {
            "rigid" => gearbox::campbell::orders(&planetary::Rigid, &v, "sun", None),
            _ => gearbox::campbell::orders(&planetary::Compliant, &v, "sun", None),
        }
        .unwrap();
        let mesh = orders.iter().find(|o| o.name == "mesh(stage)").unwrap();
        assert!(
            (mesh.order - want).abs() <= 1e-12 * want,
            "{variant}: mesh order {} vs z_s(1 − 1/G) = {want}",
            mesh.order
        );
        let carrier = orders.iter().find(|o| o.name.contains("carrier")).unwrap();
        assert!((carrier.order - 1.0 / g).abs() <= 1e-12);
    }
    // The mesh frequency from the ring side is the same: z_r·|Ω_r − Ω_c| with the ring fixed
    // is z_r·Ω_c = z_r·Ω_s/G.
    assert!((p.z_r / g - want).abs() <= 1e-12 * want);
}

#[test]
fn campbell_crossings_are_the_mode_frequency_times_sixty_over_the_order() {
    let p = planetary::Params::default().values();
    let opts = CampbellOptions {
        rpm: gearbox::sweep_values(50.0, 30_000.0, 31, false),
        ..CampbellOptions::default()
    };
    let c = campbell(&planetary::Compliant, &p, "sun", &opts).unwrap();
    assert!(!c.crossings.is_empty());
    for x in &c.crossings {
        let f = c.undamped_hz[x.mode];
        assert_eq!(x.mode_hz, f);
        let want = f * 60.0 / (x.order * x.harmonic as f64);
        assert!((x.speed_rpm - want).abs() <= 1e-12 * want, "{x:?}");
        assert!((50.0..=30_000.0).contains(&x.speed_rpm));
    }
    // The mesh order crosses the mesh mode: the second undamped mode within range.
    assert!(
        c.crossings
            .iter()
            .any(|x| x.excitation == "mesh(stage)" && x.mode == 1 && x.harmonic == 1)
    );
    // Every operating point holds the sun at its speed.
    assert_eq!(c.points.len(), 31);
}

gearbox::gear_train! {
    /// A pinion on a torque driving a gear through a mesh whose phase follows the pinion's
    /// angle (`phase: angle`), with a stiffness law of the deflection: the phase is a state
    /// with φ̇ = z·Ω_pinion and the excitation's power keeps the energy balance.
    pub train angle_phase {
        param j1 = 2.0e-3;
        param j2 = 8.0e-3;
        param r1 = 0.03;
        param r2 = 0.06;
        param z1 = 15.0;
        param z2 = 30.0;
        param k = 1.0e8;
        param k3 = 1.0e19;
        param c = 300.0;
        param eps = 0.15;
        param e1 = 2.0e-6;
        param b = 0.2;
        input t;
        body pinion { inertia: j1 }
        body gear { inertia: j2 }
        mesh m: pinion(r1) -> gear(r2) {
            teeth: z1 -> z2,
            compliant {
                stiffness: |d| k * d + k3 * d.powi(3), damping: c,
                variation: |phi| 1.0 + eps * phi.cos() + 0.3 * eps * (2.0 * phi).sin(),
                error: |phi| e1 * (phi.sin() + 0.2 * (3.0 * phi).cos()),
            },
        }
        damper gear -> ground { damping: b }
        torque t -> pinion;
        output dte = deflection(m);
    }
}

#[test]
fn an_angle_phase_is_a_state_at_z_times_the_gear_speed_and_the_energy_balance_holds() {
    use angle_phase::Compliant as A;
    assert_eq!(A::STATES[3], "phase(m)");
    let p = angle_phase::Params::default();
    let v = p.values();
    for x in [[120.0, 59.0, 1.0e-6, 0.3], [-40.0, -21.0, -3.0e-6, 11.0]] {
        let f = A.rhs(&v, &x, &[3.0]);
        assert!((f[3] - p.z1 * x[0]).abs() <= 1e-12 * f[3].abs());
        // The hand force: v(φ)·s(δ + e) + c·(δ̇ + e'(φ)·φ̇).
        let phi = x[3];
        let vf = 1.0 + p.eps * phi.cos() + 0.3 * p.eps * (2.0 * phi).sin();
        let e = p.e1 * (phi.sin() + 0.2 * (3.0 * phi).cos());
        let de = p.e1 * (phi.cos() - 0.6 * (3.0 * phi).sin());
        let de_ = x[2] + e;
        let rate = p.r1 * x[0] - p.r2 * x[1];
        let force = vf * (p.k * de_ + p.k3 * de_.powi(3)) + p.c * (rate + de * p.z1 * x[0]);
        let want0 = (3.0 - p.r1 * force) / p.j1;
        assert!(
            (f[0] - want0).abs() <= 1e-10 * want0.abs(),
            "{} vs {want0}",
            f[0]
        );
        let (res, scale) = energy_residual(&A, &v, &SVector::from(x), &[3.0]);
        assert!(
            res.abs() <= 1e-10 * scale,
            "energy residual {res} (scale {scale})"
        );
    }
    let m = A.meshes(&v);
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].phase_state, Some(3));
    assert_eq!(m[0].imposed_speed, None);
}

#[test]
fn spur_pair_explicit_and_stiff_solvers_agree_at_tight_tolerances() {
    // A step of 10 N·m from rest over 20 mesh-mode periods (5 ms): dopri5 and the stiff
    // Rodas4, both at rtol 1e-10 and atol 1e-15 (the deflection is of microns), agree to
    // 1e-6 of each state's peak (the global error a few hundred local tolerances at most).
    use gearbox::{Dopri5Options, Plant, RodasOptions, dopri5, rodas};
    let p = spur_pair::Params::default().values();
    let plant = Plant::new(spur_pair::Compliant, p, vec![10.0]);
    let x0 = SVector::zeros();
    let d = dopri5(
        &plant,
        0.0,
        5e-3,
        x0,
        &Dopri5Options::with_tolerances(1e-10, 1e-15),
    )
    .unwrap();
    let r = rodas(
        &plant,
        0.0,
        5e-3,
        x0,
        &RodasOptions::with_tolerances(1e-10, 1e-15),
    )
    .unwrap();
    let (dd, rd) = (d.dense.unwrap(), r.dense.unwrap());
    for i in 0..4 {
        let peak = d.x.iter().map(|x| x[i].abs()).fold(0.0, f64::max);
        for k in 1..=10 {
            let t = 5e-3 * k as f64 / 10.0;
            let (a, b) = (dd.eval(t).unwrap()[i], rd.eval(t).unwrap()[i]);
            assert!(
                (a - b).abs() <= 1e-6 * peak,
                "{} at t = {t}: dopri5 {a:e} vs rodas {b:e} (peak {peak:e})",
                spur_pair::Compliant::STATES[i]
            );
        }
    }
}
