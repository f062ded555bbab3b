//! Trajectory sensitivities (`gearbox::simulate_sensitivity`): the forward variational
//! equations solved with Rodas4 on the augmented system, against central differences of
//! tight solves by the ordinary simulation (another code path: `simulate` with `rodas`),
//! for the rigid and the stiff compliant tiltrotor, across an input's breakpoint; and the
//! step metrics' sensitivities against central differences of re-measured metrics.

use gearbox::models::{backlash_pair, tiltrotor};
use gearbox::nalgebra::SVector;
use gearbox::{
    Method, Model, ParamSet, RodasOptions, RodasSensitivityOptions, Signal, SimError, SimOptions,
    equilibrium_sensitivity, output_sensitivity, simulate, simulate_sensitivity,
};

/// The states of a tight ordinary solve (rodas, rtol 1e-12; atol 1e-18, below the
/// relative tolerance of the micron-sized mesh deflection) at `times`.
fn tight<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    inputs: &[Signal],
    times: &[f64],
) -> Vec<SVector<f64, N>> {
    let opts = SimOptions {
        method: Method::Rodas(RodasOptions::with_tolerances(1e-12, 1e-18)),
        ..SimOptions::default()
    };
    let tf = *times.last().unwrap();
    let traj = simulate(m, p, inputs, 0.0, tf, SVector::zeros(), &opts).unwrap();
    times.iter().map(|&t| traj.sample(t).unwrap().0).collect()
}

/// Sensitivities of `m` to the parameters `names` at `times` against central differences
/// of tight solves: each component within `1e-6` of the largest magnitude that sensitivity
/// reaches in that state over the run.
fn check<M: Model<N>, const N: usize>(m: M, names: &[&str], inputs: &[Signal], times: &[f64]) {
    let p = M::Params::default().values();
    let params: Vec<usize> = names
        .iter()
        .map(|n| M::Params::index_of(n).unwrap())
        .collect();
    let opts = RodasSensitivityOptions {
        rodas: RodasOptions {
            times: Some(times.to_vec()),
            ..RodasOptions::with_tolerances(1e-10, 1e-17)
        },
        scales: params.iter().map(|&j| p[j]).collect(),
        ..RodasSensitivityOptions::default()
    };
    let tf = *times.last().unwrap();
    let sens = simulate_sensitivity(
        &m,
        &p,
        inputs,
        0.0,
        tf,
        SVector::zeros(),
        None,
        &params,
        &opts,
    )
    .unwrap();
    assert_eq!(sens.t, times);
    let x = tight(&m, &p, inputs, times);
    for (j, xs) in sens.x.iter().enumerate() {
        for i in 0..N {
            let scale = x.iter().map(|v| v[i].abs()).fold(0.0, f64::max);
            assert!((xs[i] - x[j][i]).abs() <= 1e-8 * scale + 1e-14, "x");
        }
    }
    for (k, &pj) in params.iter().enumerate() {
        // Central differences at h and 2h, h = 1e-3·p, Richardson-extrapolated:
        // (4·D(h) − D(2h))/3 cancels the h² term (≈ 2e-6 relative here), leaving O(h⁴).
        let central = |h: f64| -> Vec<SVector<f64, N>> {
            let mut up = p.clone();
            up[pj] += h;
            let mut down = p.clone();
            down[pj] -= h;
            let (xu, xd) = (
                tight(&m, &up, inputs, times),
                tight(&m, &down, inputs, times),
            );
            xu.iter()
                .zip(&xd)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect()
        };
        let h = 1e-3 * p[pj];
        let (d1, d2) = (central(h), central(2.0 * h));
        let fd: Vec<SVector<f64, N>> = d1
            .iter()
            .zip(&d2)
            .map(|(a, b)| (a * 4.0 - b) / 3.0)
            .collect();
        for i in 0..N {
            let scale = fd.iter().map(|v| v[i].abs()).fold(0.0, f64::max);
            // The reference's resolution: the tight solves differ from the truth by
            // ≈ 1e-12 of the state's scale, not smoothly in the parameter (their steps
            // change), so the central difference resolves a sensitivity only down to
            // ≈ 1e-12·x_scale/(2h) = 5e-10·x_scale/p, ≈ 1e-9 after the extrapolation (held here with a
            // factor 3 to spare). Anything a parameter changes
            // appreciably (x_scale/p in size) is held to 1e-6; the floor shows only where
            // it barely moves a state (the mesh stiffness and damping and the speeds:
            // ∂ω/∂c_mesh ≈ 1e-12 rad/s per N·s/m, against x_scale/p ≈ 5e-4), where the
            // difference quotient itself scatters by ≈ 0.5 % with h and the tolerance while
            // the sensitivity is the same to 5 digits from rtol 1e-9 to 1e-12.
            let x_scale = x.iter().map(|v| v[i].abs()).fold(0.0, f64::max);
            let floor = 3e-9 * x_scale / p[pj];
            for (j, &t) in times.iter().enumerate() {
                let (a, b) = (sens.s[j][k][i], fd[j][i]);
                assert!(
                    (a - b).abs() <= 1e-6 * scale + floor,
                    "{}/{}: ∂{}/∂{} at t = {t}: {a:e} vs central difference {b:e} (scale {scale:e})",
                    M::TRAIN,
                    M::VARIANT,
                    M::STATES[i],
                    names[k]
                );
            }
        }
    }
}

fn grid(tf: f64, n: usize) -> Vec<f64> {
    (1..=n).map(|i| tf * i as f64 / n as f64).collect()
}

#[test]
fn rigid_tiltrotor_sensitivities_match_central_differences() {
    check(
        tiltrotor::Rigid,
        &["k1", "b1", "j1", "beta"],
        &[Signal::Constant(30.0)],
        &grid(2.0, 20),
    );
}

/// The compliant tiltrotor's mesh mode (≈ 7000 rad/s against the shaft's ≈ 30) makes it
/// stiff: the solver's steps follow the slow modes.
#[test]
fn compliant_tiltrotor_sensitivities_match_central_differences() {
    check(
        tiltrotor::Compliant,
        &["k1", "b1", "k_mesh", "c_mesh"],
        &[Signal::Constant(30.0)],
        &grid(0.5, 10),
    );
}

/// A step in the torque at 0.3 s: the state and its sensitivity carry across the piece
/// boundary continuously.
#[test]
fn sensitivities_carry_across_an_input_breakpoint() {
    check(
        tiltrotor::Rigid,
        &["k1", "j3"],
        &[Signal::Step {
            time: 0.3,
            before: 10.0,
            after: 30.0,
        }],
        &grid(1.0, 10),
    );
}

/// At the end of a long run the sensitivity of the output equals that of the steady state,
/// `h_x·∂x_eq/∂p` with `∂x_eq/∂p = −f_x⁻¹ f_p`; for the rigid tiltrotor's twist
/// (`q3 = T/k1` at rest under torque `T`... with drag the shaft carries the drag torque, so
/// the check is against the equilibrium sensitivity, a different computation).
#[test]
fn long_run_sensitivity_approaches_the_equilibrium_sensitivity() {
    let m = tiltrotor::Rigid;
    let p = tiltrotor::Params::default().values();
    let names = ["k1", "b1", "c3"];
    let params: Vec<usize> = names
        .iter()
        .map(|n| tiltrotor::Params::index_of(n).unwrap())
        .collect();
    let opts = RodasSensitivityOptions {
        rodas: RodasOptions {
            times: Some(vec![40.0]),
            ..RodasOptions::with_tolerances(1e-10, 1e-13)
        },
        ..RodasSensitivityOptions::default()
    };
    let u = [30.0];
    let s = simulate_sensitivity(
        &m,
        &p,
        &[Signal::Constant(u[0])],
        0.0,
        40.0,
        SVector::zeros(),
        None,
        &params,
        &opts,
    )
    .unwrap();
    let x_end = s.x[0];
    let eq = equilibrium_sensitivity(&m, &p, &u, &params, &x_end).unwrap();
    let twist = m.output_index("twist").unwrap();
    let (_, dy) = output_sensitivity(&m, &p, &params, twist, &x_end, &s.s[0]);
    let (_, dy_eq) = output_sensitivity(&m, &p, &params, twist, &x_end, &eq);
    for k in 0..names.len() {
        assert!(
            (dy[k] - dy_eq[k]).abs() <= 1e-6 * dy_eq[k].abs().max(1e-12),
            "d twist/d {}: {} vs {}",
            names[k],
            dy[k],
            dy_eq[k]
        );
    }
}

#[test]
fn a_switching_model_is_refused_with_a_reason() {
    let m = backlash_pair::Compliant;
    let p = backlash_pair::Params::default().values();
    let e = simulate_sensitivity(
        &m,
        &p,
        &[Signal::Constant(1.0)],
        0.0,
        0.1,
        SVector::zeros(),
        None,
        &[0],
        &RodasSensitivityOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, SimError::InvalidInput { what } if what.contains("mesh") && what.contains("events")),
        "{e}"
    );
}

/// `gearbox simulate --sensitivity k1,b1 --json`: the step metrics' sensitivities against
/// central differences of the metrics of tight runs at `p·(1 ± 1e-3)`; the steady twist's
/// against its closed form `∂(T_shaft/k1)/∂k1 = −twist/k1` (the shaft's torque at rest does
/// not depend on its stiffness). Over 0.8 s (three maxima): the time of a late, small
/// maximum is located on the solver's continuous output to ≈ its error over the curvature
/// there, which a difference quotient of the metric amplifies; the first three carry ≥ 5 %
/// of the first overshoot.
#[test]
fn simulate_reports_step_metric_sensitivities() {
    use crate::common::{num, quiet_json};
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "tiltrotor",
            "--torque",
            "30",
            "--solver",
            "stiff",
            "--rtol",
            "1e-10",
            "--atol",
            "1e-13",
            "--t-end",
            "0.8",
            "--json",
        ];
        args.extend_from_slice(extra);
        quiet_json(&args)
    };
    let v = run(&["--sensitivity", "k1,b1"]);
    let sm = &v["sensitivity"]["metrics"];
    let metric = |v: &serde_json::Value, name: &str| match name {
        "steady_state" => num(&v["metrics"]["stepinfo"]["steady_state"]),
        "max" => num(&v["metrics"]["period"]["peaks"]["max"]),
        "t_max" => num(&v["metrics"]["period"]["peaks"]["t_max"]),
        _ => num(&v["metrics"]["period"]["peaks"]["mean_period"]),
    };
    let y_ss = metric(&v, "steady_state");
    let k1 = 1000.0;
    let d = num(&sm["steady_state"]["k1"]);
    assert!((d + y_ss / k1).abs() < 1e-9 * y_ss / k1, "∂y_ss/∂k1 = {d}");
    for (param, value) in [("k1", k1), ("b1", 10.0)] {
        let h = 1e-3 * value;
        let up = run(&["--set", &format!("{param}={}", value + h)]);
        let down = run(&["--set", &format!("{param}={}", value - h)]);
        for name in ["steady_state", "max", "t_max", "mean_period"] {
            let fd = (metric(&up, name) - metric(&down, name)) / (2.0 * h);
            let exact = num(&sm[name][param]);
            assert!(
                (exact - fd).abs() <= 1e-4 * fd.abs() + 1e-9 * metric(&v, name).abs() / value,
                "∂{name}/∂{param}: {exact:e} vs central difference {fd:e}"
            );
        }
    }
}
