//! The generated tiltrotor variants against equations written out by hand (the fixture
//! `common::tiltrotor`): the report's (20)–(22) for `rigid`, and the derivation of the
//! compliant and slipping meshes.

use crate::common::tiltrotor::{P, compliant_rhs, effective_mesh_mass, rigid_rhs, slip_rhs};
use crate::common::{Rng, assert_close, random_params};
use gearbox::models::tiltrotor::{self, Compliant, Params, Rigid, Slip};
use gearbox::{Model, ParamSet};

/// The generated variant against a hand derivation at `samples` random parameter sets
/// (defaults × [1/5, 5]), states (±10; mesh deflections, in m, ±10 µm) and torques (±50),
/// each equation to 1e-12 of the magnitude of its terms.
fn check_against_hand<M: Model<N>, const N: usize>(
    m: M,
    seed: u64,
    samples: usize,
    hand: impl Fn(&P, [f64; N], f64) -> ([f64; N], [f64; N]),
) {
    let mut rng = Rng::new(seed);
    let defaults = Params::default().values();
    for _ in 0..samples {
        let p = random_params(&defaults, &mut rng, 5.0);
        let x: [f64; N] = core::array::from_fn(|i| {
            let v = rng.uniform(-10.0, 10.0);
            if M::STATE_UNITS[i] == "m" {
                v * 1e-6
            } else {
                v
            }
        });
        let tm = rng.uniform(-50.0, 50.0);
        let got = m.rhs(&p, &x, &[tm]);
        let (want, scale) = hand(&P::from(&p), x, tm);
        for i in 0..N {
            assert_close(
                got[i],
                want[i],
                1e-12,
                scale[i],
                &format!(
                    "{} equation of {} at x = {x:?}, tm = {tm}",
                    M::VARIANT,
                    M::STATES[i]
                ),
            );
        }
    }
}

#[test]
fn rigid_equals_report_equations_20_to_22() {
    check_against_hand(Rigid, 20, 2000, rigid_rhs);
}

#[test]
fn rigid_at_the_report_parameters() {
    // A point worked by hand: q = (1, 0.1, 2), Tm = 3 with Table 1's values.
    // q1' = (3 − 100 − 10)/2; q2' = 1 − 0.5·2; q3' = (125/0.1875)·0.1 − (0.25/0.1875)·43.
    let p = Params::default().values();
    let f = Rigid.rhs(&p, &[1.0, 0.1, 2.0], &[3.0]);
    assert_close(f[0], -53.5, 1e-15, 1.0, "q1'");
    assert_close(f[1], 0.0, 1e-15, 1.0, "q2'");
    assert_close(
        f[2],
        125.0 / 0.1875 * 0.1 - 0.25 / 0.1875 * 43.0,
        1e-14,
        1.0,
        "q3'",
    );
}

#[test]
fn compliant_equals_hand_derivation() {
    check_against_hand(Compliant, 21, 1000, compliant_rhs);
}

#[test]
fn slip_equals_hand_derivation() {
    check_against_hand(Slip, 22, 1000, slip_rhs);
}

#[test]
fn variants_have_the_specified_states_in_order() {
    assert_eq!(
        Rigid::STATES,
        ["speed(input)", "deflection(shaft)", "speed(gear3)"]
    );
    assert_eq!(
        Compliant::STATES,
        [
            "speed(input)",
            "speed(gear2)",
            "speed(gear3)",
            "deflection(shaft)",
            "deflection(mesh)"
        ]
    );
    assert_eq!(
        Slip::STATES,
        [
            "speed(input)",
            "speed(gear2)",
            "speed(gear3)",
            "deflection(shaft)"
        ]
    );
    assert_eq!(tiltrotor::VARIANTS, ["rigid", "compliant", "slip"]);
    let names: Vec<&str> = <Params as ParamSet>::INFO.iter().map(|i| i.name).collect();
    assert_eq!(
        names,
        [
            "j1", "j2", "j3", "k1", "b1", "r2", "r3", "c3", "beta", "k_mesh", "c_mesh"
        ]
    );
    assert_eq!(Rigid::INPUTS, ["tm"]);
    assert!(Rigid::OUTPUTS.contains(&"twist"));
}

#[test]
fn twist_output_is_theta1_minus_theta2_in_every_variant() {
    let p = Params::default().values();
    let i = Rigid.output_index("twist").unwrap();
    assert_eq!(Rigid.output(i, &p, &[3.0, 0.25, 7.0]), 0.25);
    assert_eq!(Compliant.output(i, &p, &[3.0, 1.0, 7.0, 0.25, 1e-6]), 0.25);
    assert_eq!(Slip.output(i, &p, &[3.0, 1.0, 7.0, 0.25]), 0.25);
}

#[test]
fn mesh_damping_default_is_five_percent_of_critical() {
    let p = P::from(&Params::default().values());
    let m_eff = effective_mesh_mass(&p);
    assert_close(m_eff, 8.0 / 3.0, 1e-15, 1.0, "m_eff");
    let zeta = p.c_mesh / (2.0 * (p.k_mesh * m_eff).sqrt());
    assert_close(zeta, 0.05, 1e-12, 1.0, "mesh damping ratio");
    assert_eq!(p.k_mesh, 1e8);
}

#[test]
fn validate_names_the_bad_parameter() {
    let mut p = Params::default();
    assert!(p.validate().is_ok());
    p.j2 = -1.0;
    let e = p.validate().unwrap_err().to_string();
    assert!(
        e.contains("`j2`") && e.contains("inertia of body `gear2`"),
        "{e}"
    );
    let p = Params {
        r3: 0.0,
        ..Params::default()
    };
    assert!(p.validate().unwrap_err().to_string().contains("`r3`"));
    let p = Params {
        k_mesh: f64::NAN,
        ..Params::default()
    };
    assert!(p.validate().unwrap_err().to_string().contains("not finite"));
    let p = Params {
        b1: -0.5,
        ..Params::default()
    };
    assert!(
        p.validate()
            .unwrap_err()
            .to_string()
            .contains("must not be negative")
    );
    let mut p = Params::default();
    assert!(
        p.set("k9", 1.0)
            .unwrap_err()
            .to_string()
            .contains("unknown parameter `k9`")
    );
    p.set("k1", 2500.0).unwrap();
    assert_eq!(p.k1, 2500.0);
    // A free coefficient (the friction law's) may be negative; it is not a stiffness.
    p.beta = -1.0;
    assert!(p.validate().is_ok());
}
