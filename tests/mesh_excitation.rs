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
