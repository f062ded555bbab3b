//! Exact equilibrium and modal sensitivities (`gearbox::modal_sensitivity`, `gearbox
//! sensitivity`): against the oscillator's closed forms, the rigid tiltrotor's closed-form
//! equilibrium and central differences of re-solved eigenvalues.

use crate::common::{assert_close, fails, json, temp_dir};
use gearbox::models::{oscillator, tiltrotor};
use gearbox::{
    EquilibriumOptions, ModalSensitivity, Model, ParamSet, SensitivityOptions, damped_modes,
    eigenvalues, equilibrium, jacobian_x, modal_sensitivity,
};

fn sens<M: Model<N>, const N: usize>(m: M, p: &M::Params, u: &[f64]) -> ModalSensitivity {
    modal_sensitivity(&m, p, u, &SensitivityOptions::default()).unwrap()
}

/// `J θ̈ = T − k θ − c θ̇`: `ω_n = √(k/J)`, `ζ = c/(2√(kJ))`, `θ_eq = T/k`, so
/// `∂ω_n/∂k = 1/(2√(kJ))`, `∂ω_n/∂J = −ω_n/(2J)`, `∂ω_n/∂c = 0`, `∂ζ/∂c = 1/(2√(kJ))`,
/// `∂ζ/∂k = −ζ/(2k)`, `∂ζ/∂J = −ζ/(2J)`, `∂θ_eq/∂k = −T/k²`; to 1e-12 relative.
#[test]
fn oscillator_sensitivities_match_the_closed_forms() {
    for (j, k, c, t) in [
        (0.2, 500.0, 2.0, 3.0),
        (1.5, 40.0, 0.7, -2.0),
        (0.01, 1e5, 5.0, 10.0),
    ] {
        let p = oscillator::Params { j, k, c };
        let s = sens(oscillator::Default, &p, &[t]);
        let (ij, ik, ic) = (
            s.param_index("j").unwrap(),
            s.param_index("k").unwrap(),
            s.param_index("c").unwrap(),
        );
        let wn = (k / j).sqrt();
        let zeta = c / (2.0 * (k * j).sqrt());
        assert_eq!(s.modes.len(), 1, "one complex pair");
        let m = &s.modes[0];
        assert!(!m.repeated);
        let tol = 1e-12;
        assert_close(m.wn, wn, tol, 0.0, "ωn");
        assert_close(m.zeta, zeta, tol, 0.0, "ζ");
        assert_close(m.dwn[ik], 1.0 / (2.0 * (k * j).sqrt()), tol, 0.0, "∂ωn/∂k");
        assert_close(m.dwn[ij], -wn / (2.0 * j), tol, 0.0, "∂ωn/∂J");
        assert!(m.dwn[ic].abs() <= 1e-14 * wn / c, "∂ωn/∂c = {}", m.dwn[ic]);
        assert_close(m.dzeta[ic], 1.0 / (2.0 * (k * j).sqrt()), tol, 0.0, "∂ζ/∂c");
        assert_close(m.dzeta[ik], -zeta / (2.0 * k), tol, 0.0, "∂ζ/∂k");
        assert_close(m.dzeta[ij], -zeta / (2.0 * j), tol, 0.0, "∂ζ/∂J");
        // Elasticities: ωn ∝ k^½ J^-½.
        assert_close(m.elasticity[ik], 0.5, tol, 0.0, "elasticity k");
        assert_close(m.elasticity[ij], -0.5, tol, 0.0, "elasticity J");
        // Static deflection θ = T/k; the speed stays 0.
        let angle = oscillator::Default::STATES
            .iter()
            .position(|s| s.starts_with("deflection"))
            .unwrap();
        assert_close(s.x[angle], t / k, tol, 0.0, "θ_eq");
        assert_close(s.dx[ik].1[angle], -t / (k * k), tol, 0.0, "∂θ_eq/∂k");
        assert_eq!(s.dx[ij].1[angle], 0.0);
        assert_eq!(s.dx[ic].1[angle], 0.0);
    }
}

/// The generated rigid tiltrotor's `∂x_eq/∂p` against its closed-form equilibrium (report
/// (20)–(22)): `q1 = r q3`, `q2 = (Tm − B1 q1)/K1`, `g(q3) = R2 β q3³ + (R2 c3 + R3 B1 r) q3
/// − R3 Tm = 0`, differentiated implicitly in K1, B1, c3 and Tm-free parameters.
#[test]
fn rigid_tiltrotor_equilibrium_sensitivity_matches_the_closed_form() {
    let p = tiltrotor::Params::default();
    for tm in [1.0, 2.0, 30.0] {
        let s = sens(tiltrotor::Rigid, &p, &[tm]);
        let idx = |n: &str| s.param_index(n).unwrap();
        let [q1, q2, q3] = [s.x[0], s.x[1], s.x[2]];
        let r = p.r3 / p.r2;
        let gq = 3.0 * p.r2 * p.beta * q3 * q3 + p.r2 * p.c3 + p.r3 * p.b1 * r;
        // ∂q3/∂p = −g_p/g' for p in (B1, c3); K1 moves only the twist.
        let from_q3 = |dq3: f64, db1: f64| {
            let dq1 = r * dq3;
            [dq1, -(db1 * q1 + p.b1 * dq1) / p.k1, dq3]
        };
        let cases = [
            ("k1", [0.0, -q2 / p.k1, 0.0]),
            ("b1", from_q3(-p.r3 * r * q3 / gq, 1.0)),
            ("c3", from_q3(-p.r2 * q3 / gq, 0.0)),
        ];
        for (name, want) in cases {
            let got = &s.dx[idx(name)].1;
            let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for i in 0..3 {
                assert_close(
                    got[i],
                    want[i],
                    1e-12,
                    scale,
                    &format!("Tm = {tm}: ∂x{i}/∂{name}"),
                );
            }
        }
    }
}

/// `(ωn, ζ)` of mode `mode` re-solved from scratch at `name = value`.
fn resolved(name: &str, value: f64, mode: usize) -> (f64, f64) {
    let mut p = tiltrotor::Params::default();
    p.set(name, value).unwrap();
    let eq = equilibrium(
        &tiltrotor::Rigid,
        &p,
        &[1.0],
        &EquilibriumOptions::default(),
    )
    .unwrap();
    let (_, a) = jacobian_x(&tiltrotor::Rigid, &p.values(), &eq.x, &[1.0]);
    let a = gearbox::nalgebra::DMatrix::from_column_slice(3, 3, a.as_slice());
    let m = damped_modes(&eigenvalues(&a, "A", "test").unwrap())[mode];
    (m.wn, m.zeta)
}

/// ∂ωn/∂K1 and ∂ζ/∂B1 of the rigid tiltrotor's oscillatory mode at Tm = 1 against central
/// differences at h = 10⁻¹ … 10⁻⁶ of the parameter: the error falls 100× per decade
/// (truncation O(h²)) down to ≤ 1e-8 relative, where rounding takes over.
#[test]
fn rigid_tiltrotor_mode_sensitivity_matches_central_differences() {
    let s = sens(tiltrotor::Rigid, &tiltrotor::Params::default(), &[1.0]);
    let (mode, m) = s
        .modes
        .iter()
        .enumerate()
        .find(|(_, m)| m.pole.im > 0.0)
        .unwrap();
    for (name, pick) in [("k1", 0), ("b1", 1)] {
        let j = s.param_index(name).unwrap();
        let exact = if pick == 0 { m.dwn[j] } else { m.dzeta[j] };
        let p0 = s.values[j];
        let errs: Vec<f64> = (1..=6)
            .map(|e| {
                let h = p0 * 10f64.powi(-e);
                let (a, b) = (resolved(name, p0 + h, mode), resolved(name, p0 - h, mode));
                let fd = if pick == 0 {
                    (a.0 - b.0) / (2.0 * h)
                } else {
                    (a.1 - b.1) / (2.0 * h)
                };
                (fd - exact).abs() / exact.abs()
            })
            .collect();
        for w in errs[..3].windows(2) {
            let ratio = w[0] / w[1];
            assert!((50.0..200.0).contains(&ratio), "{name}: {errs:?}");
        }
        assert!(
            errs.iter().copied().fold(f64::INFINITY, f64::min) < 1e-8,
            "{name}: {errs:?}"
        );
    }
}

/// The command's JSON carries the same exact numbers: ∂ωn/∂k = 1/(2√(kJ)).
#[test]
fn cli_json_has_the_oscillator_derivatives() {
    let v = json(&[
        "sensitivity",
        "oscillator",
        "--at",
        "3",
        "--set",
        "c=2",
        "--json",
    ]);
    let (j, k, c) = (0.2_f64, 500.0_f64, 2.0_f64);
    let m = &v["modes"][0];
    assert_close(
        m["dwn"]["k"].as_f64().unwrap(),
        1.0 / (2.0 * (k * j).sqrt()),
        1e-12,
        0.0,
        "dwn.k",
    );
    assert_close(
        m["dzeta"]["c"].as_f64().unwrap(),
        1.0 / (2.0 * (k * j).sqrt()),
        1e-12,
        0.0,
        "dzeta.c",
    );
    assert_close(m["wn"].as_f64().unwrap(), (k / j).sqrt(), 1e-12, 0.0, "wn");
    assert_close(
        m["zeta"].as_f64().unwrap(),
        c / (2.0 * (k * j).sqrt()),
        1e-12,
        0.0,
        "zeta",
    );
    assert_close(
        m["elasticity"]["k"].as_f64().unwrap(),
        0.5,
        1e-12,
        0.0,
        "elasticity.k",
    );
    assert_eq!(m["repeated"], false);
    let dx = v["equilibrium"]["dx"]["k"].as_array().unwrap();
    let theta = dx
        .iter()
        .map(|d| d.as_f64().unwrap())
        .fold(0.0_f64, |a, d| if d.abs() > a.abs() { d } else { a });
    assert_close(theta, -3.0 / (k * k), 1e-12, 0.0, "dx.k");
}

#[test]
fn cli_text_ranks_and_svg_is_written() {
    let dir = temp_dir("sensitivity");
    let svg = dir.join("elasticities.svg");
    let out = crate::common::succeeds(&[
        "sensitivity",
        "tiltrotor",
        "--variant",
        "rigid",
        "--at",
        "1",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.contains("elasticity") && out.contains("(dominant)"),
        "{out}"
    );
    let doc = std::fs::read_to_string(&svg).unwrap();
    assert!(doc.starts_with("<svg") && doc.contains(">k1<"), "{doc}");
}

#[test]
fn cli_bad_input_is_one_line_exit_2() {
    fails(&["sensitivity", "nosuchmodel", "--at", "1"], 2);
    fails(
        &["sensitivity", "oscillator", "--at", "1", "--set", "nope=1"],
        2,
    );
    fails(&["sensitivity", "oscillator"], 2);
}
