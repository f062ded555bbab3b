//! Dual-number Jacobians against hand-derived analytic Jacobians and central differences.

use crate::common::tiltrotor::{P, compliant_jacobian, rigid_jacobian, rigid_rhs, slip_jacobian};
use crate::common::{Rng, assert_close, random_params};
use gearbox::models::tiltrotor::{Compliant, Params, Rigid, Slip};
use gearbox::nalgebra::{SMatrix, SVector};
use gearbox::{Model, ParamSet, jacobian_u, jacobian_x, sensitivity};

/// Central differences of the model's f64 rhs, step scaled to each coordinate.
fn central<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-6 * x[k].abs().max(1e-3);
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        let (fp, fm) = (m.rhs(p, &xp, u), m.rhs(p, &xm, u));
        for i in 0..N {
            j[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    j
}

fn check<M: Model<N>, const N: usize>(
    m: M,
    hand: impl Fn(&P, [f64; N]) -> [[f64; N]; N],
    seed: u64,
) {
    let mut rng = Rng::new(seed);
    let defaults = Params::default().values();
    for _ in 0..300 {
        let p = random_params(&defaults, &mut rng, 4.0);
        let mut x: [f64; N] = core::array::from_fn(|_| rng.uniform(-5.0, 5.0));
        if N == 5 {
            x[4] *= 1e-6;
        }
        let tm = rng.uniform(-40.0, 40.0);
        let (_, a) = jacobian_x(&m, &p, &SVector::from(x), &[tm]);
        let h = hand(&P::from(&p), x);
        let fd = central(&m, &p, &x, &[tm]);
        let scale = a.abs().max();
        for i in 0..N {
            for k in 0..N {
                assert_close(
                    a[(i, k)],
                    h[i][k],
                    1e-12,
                    h[i][k].abs(),
                    &format!("{} A[{i}][{k}] vs hand", M::VARIANT),
                );
                assert_close(
                    a[(i, k)],
                    fd[(i, k)],
                    1e-6,
                    scale,
                    &format!("{} A[{i}][{k}] vs central differences", M::VARIANT),
                );
            }
        }
        // B = ∂f/∂u: the torque enters only the input's speed equation, as 1/J1.
        let b = jacobian_u(&m, &p, &SVector::from(x), &[tm]);
        assert_eq!(b.shape(), (N, 1));
        for i in 0..N {
            let want = if i == 0 { 1.0 / p[0] } else { 0.0 };
            assert_close(
                b[(i, 0)],
                want,
                1e-14,
                want.abs(),
                &format!("{} B[{i}]", M::VARIANT),
            );
        }
    }
}

#[test]
fn rigid_jacobians_equal_hand_derivation_and_central_differences() {
    check(Rigid, rigid_jacobian, 30);
}

#[test]
fn compliant_jacobians_equal_hand_derivation_and_central_differences() {
    check(Compliant, compliant_jacobian, 31);
}

#[test]
fn slip_jacobians_equal_hand_derivation_and_central_differences() {
    check(Slip, slip_jacobian, 32);
}

#[test]
fn parameter_sensitivities_equal_hand_derivatives() {
    let mut rng = Rng::new(33);
    let defaults = Params::default().values();
    for _ in 0..300 {
        let pv = random_params(&defaults, &mut rng, 4.0);
        let params = Params::from_values(&pv).unwrap();
        let p = P::from(&pv);
        let q: [f64; 3] = core::array::from_fn(|_| rng.uniform(-5.0, 5.0));
        let tm = rng.uniform(-40.0, 40.0);
        let x = SVector::from(q);
        let den = p.den();
        let f = rigid_rhs(&p, q, tm).0;
        // ∂f/∂k1 = [−q2/J1, 0, R2R3·q2/den]
        let s = sensitivity(&Rigid, &params, "k1", &x, &[tm]).unwrap();
        let want = [-q[1] / p.j1, 0.0, p.r2 * p.r3 * q[1] / den];
        // ∂f/∂β = [0, 0, −R2²·q3³/den]
        let sb = sensitivity(&Rigid, &params, "beta", &x, &[tm]).unwrap();
        let want_b = [0.0, 0.0, -p.r2 * p.r2 * q[2].powi(3) / den];
        // ∂f/∂J1 = [−f[0]/J1, 0, 0], f the right-hand side (20)–(22)
        let sj = sensitivity(&Rigid, &params, "j1", &x, &[tm]).unwrap();
        let want_j = [-f[0] / p.j1, 0.0, 0.0];
        // ∂f/∂J3 = [0, 0, −f[2]·R2²/den]
        let s3 = sensitivity(&Rigid, &params, "j3", &x, &[tm]).unwrap();
        let want_3 = [0.0, 0.0, -f[2] * p.r2 * p.r2 / den];
        for i in 0..3 {
            assert_close(s[i], want[i], 1e-12, want[i].abs(), "∂f/∂k1");
            assert_close(sb[i], want_b[i], 1e-12, want_b[i].abs(), "∂f/∂beta");
            assert_close(sj[i], want_j[i], 1e-12, want_j[i].abs(), "∂f/∂j1");
            assert_close(s3[i], want_3[i], 1e-11, want_3[i].abs(), "∂f/∂j3");
        }
    }
    assert!(
        sensitivity(
            &Rigid,
            &Params::default(),
            "nope",
            &SVector::zeros(),
            &[1.0]
        )
        .is_err()
    );
}
