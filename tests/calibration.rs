//! Calibration (`gearbox::calibrate`, `gearbox fit`): a fit of the rigid tiltrotor's shaft
//! stiffness and input damping to a synthetic noisy step response (seeded Gaussian noise)
//! recovers the true values within the reported 95 % intervals; a parameter the data cannot
//! see is flagged; exact and central-difference gradients reach the same estimate.

use crate::common::Rng;
use gearbox::models::tiltrotor;
use gearbox::nalgebra::SVector;
use gearbox::{
    CalibrationOptions, Gradient, Measurement, Method, Model, ParamSet, RodasOptions, Signal,
    SimOptions, Transform, calibrate, simulate,
};

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut Rng) -> f64 {
    let (u1, u2) = (rng.unit().max(1e-300), rng.unit());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The twist of the rigid tiltrotor under a 30 N·m step at the default parameters, sampled
/// every 10 ms over 3 s, plus Gaussian noise of `sigma` (seeded).
fn noisy_step(seed: u64, sigma: f64) -> Measurement {
    let m = tiltrotor::Rigid;
    let p = tiltrotor::Params::default().values();
    let opts = SimOptions {
        method: Method::Rodas(RodasOptions::with_tolerances(1e-10, 1e-13)),
        ..SimOptions::default()
    };
    let traj = simulate(
        &m,
        &p,
        &[Signal::Constant(30.0)],
        0.0,
        3.0,
        SVector::zeros(),
        &opts,
    )
    .unwrap();
    let twist = m.output_index("twist").unwrap();
    let mut rng = Rng::new(seed);
    let t: Vec<f64> = (1..=300).map(|i| 0.01 * i as f64).collect();
    let y = t
        .iter()
        .map(|&ti| {
            let x = traj.sample(ti).unwrap().0;
            m.output(twist, &p, &x.data.0[0]) + sigma * normal(&mut rng)
        })
        .collect();
    Measurement { t, y }
}

fn index(name: &str) -> usize {
    tiltrotor::Params::index_of(name).unwrap()
}

#[test]
fn fit_of_k1_and_b1_recovers_the_truth_within_its_intervals() {
    let m = tiltrotor::Rigid;
    let truth = tiltrotor::Params::default().values();
    let (k1, b1) = (index("k1"), index("b1"));
    // Twist at rest ≈ 0.03 rad: noise of 2 % of it.
    let sigma = 6e-4;
    for seed in [1, 2, 3] {
        let data = noisy_step(seed, sigma);
        let mut p0 = truth.clone();
        p0[k1] = 600.0;
        p0[b1] = 20.0;
        let twist = m.output_index("twist").unwrap();
        let c = calibrate(
            &m,
            &p0,
            &[Signal::Constant(30.0)],
            0.0,
            &data,
            twist,
            &[k1, b1],
            &[Transform::Log, Transform::Log],
            &CalibrationOptions::default(),
        )
        .unwrap();
        let f = &c.fit;
        assert!(
            f.success(),
            "seed {seed}: {:?} {:?}",
            f.converged,
            f.warnings
        );
        for (k, &j) in [k1, b1].iter().enumerate() {
            let (lo, hi) = f.ci95[k];
            assert!(
                lo < truth[j] && truth[j] < hi,
                "seed {seed}: {} ∉ [{lo}, {hi}]",
                truth[j]
            );
            // The interval is informative: well inside ±10 % of the value.
            assert!(hi - lo < 0.2 * truth[j], "seed {seed}: [{lo}, {hi}]");
        }
        // The residual scale estimates the noise (m − n = 298 degrees of freedom: within
        // ±15 % with overwhelming probability).
        assert!(
            (f.sigma2.sqrt() / sigma - 1.0).abs() < 0.15,
            "σ̂ = {}",
            f.sigma2.sqrt()
        );
        assert_eq!(c.values[k1], f.p[0]);
    }
}

#[test]
fn a_parameter_the_data_cannot_see_is_flagged() {
    // The rigid variant has no mesh compliance: k_mesh does not enter its equations.
    let m = tiltrotor::Rigid;
    let p0 = tiltrotor::Params::default().values();
    let data = noisy_step(7, 6e-4);
    let c = calibrate(
        &m,
        &p0,
        &[Signal::Constant(30.0)],
        0.0,
        &data,
        m.output_index("twist").unwrap(),
        &[index("k1"), index("k_mesh")],
        &[Transform::Log, Transform::Log],
        &CalibrationOptions::default(),
    )
    .unwrap();
    assert!(!c.fit.identifiable(), "{:?}", c.fit.warnings);
    assert!(!c.fit.success());
    assert_eq!(c.fit.unidentifiable(), vec![1]);
    assert!(c.fit.std_errors[1].is_infinite());
    assert!(c.fit.std_errors[0].is_finite());
}

#[test]
fn exact_and_central_difference_gradients_reach_the_same_estimate_with_fewer_simulations() {
    let m = tiltrotor::Rigid;
    let truth = tiltrotor::Params::default().values();
    let (k1, b1) = (index("k1"), index("b1"));
    let data = noisy_step(11, 6e-4);
    let mut p0 = truth.clone();
    p0[k1] = 700.0;
    p0[b1] = 14.0;
    let run = |gradient| {
        calibrate(
            &m,
            &p0,
            &[Signal::Constant(30.0)],
            0.0,
            &data,
            m.output_index("twist").unwrap(),
            &[k1, b1],
            &[Transform::Log, Transform::Log],
            &CalibrationOptions {
                gradient,
                ..CalibrationOptions::default()
            },
        )
        .unwrap()
    };
    let (exact, fd) = (run(Gradient::Exact), run(Gradient::CentralDifference(1e-6)));
    for k in 0..2 {
        let se = exact.fit.std_errors[k];
        assert!((exact.fit.p[k] - fd.fit.p[k]).abs() < 1e-3 * se, "{k}");
    }
    assert!(
        exact.simulations < fd.simulations,
        "{} vs {}",
        exact.simulations,
        fd.simulations
    );
}

/// `gearbox fit` on a data file: the JSON estimates agree with the library's fit of the same
/// data, the SVG and CSV are written, and the intervals contain the truth.
#[test]
fn fit_command_reports_estimates_intervals_and_files() {
    use crate::common::{gearbox, num, quiet_json, temp_dir};
    let dir = temp_dir("fit");
    let data = noisy_step(5, 6e-4);
    let mut text = String::from("t [s],twist [rad]\n");
    for (t, y) in data.t.iter().zip(&data.y) {
        text.push_str(&format!("{t},{y}\n"));
    }
    let file = dir.join("step.csv");
    std::fs::write(&file, text).unwrap();
    let (svg, csv) = (dir.join("fit.svg"), dir.join("fit.csv"));
    let f = file.to_str().unwrap();
    let v = quiet_json(&[
        "fit",
        "tiltrotor",
        "--torque",
        "30",
        "--data",
        f,
        "--output",
        "twist",
        "--params",
        "k1,b1",
        "--set",
        "k1=600",
        "--set",
        "b1=20",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(v["success"], true);
    assert_eq!(v["samples"], 300);
    let truth = [1000.0, 10.0];
    for (k, name) in ["k1", "b1"].iter().enumerate() {
        let p = &v["params"][k];
        assert_eq!(p["name"], *name);
        let (lo, hi) = (num(&p["ci95"][0]), num(&p["ci95"][1]));
        assert!(lo < truth[k] && truth[k] < hi, "{name}: [{lo}, {hi}]");
        assert!(num(&p["std_error"]) > 0.0);
    }
    let rho = num(&v["correlation"][0][1]);
    assert!(rho.abs() < 1.0 && (rho - num(&v["correlation"][1][0])).abs() < 1e-12);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 301);
    // A parameter the data cannot see: the results are printed, flagged, and the status is 1.
    let (code, out, err) = gearbox(&[
        "fit",
        "tiltrotor",
        "--torque",
        "30",
        "--data",
        f,
        "--output",
        "twist",
        "--params",
        "k1,k_mesh",
        "--json",
    ]);
    assert_eq!(code, 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["identifiable"], false);
    assert!(v["params"][1]["std_error"].is_null());
    assert!(err.contains("k_mesh") && err.lines().count() == 1, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fit_command_refuses_bad_arguments_in_one_line() {
    use crate::common::{fails, temp_dir};
    let dir = temp_dir("fit-bad");
    let good = dir.join("good.csv");
    std::fs::write(&good, "t,y\n0.1,0.01\n0.2,0.02\n0.3,0.025\n").unwrap();
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t,y\n0.1,0.01\n0.2,abc\n").unwrap();
    let g = good.to_str().unwrap();
    let base = |data: &str, params: &str| {
        vec![
            "fit".to_string(),
            "tiltrotor".into(),
            "--torque".into(),
            "30".into(),
            "--data".into(),
            data.into(),
            "--output".into(),
            "twist".into(),
            "--params".into(),
            params.into(),
        ]
    };
    let run = |args: Vec<String>, needle: &str| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let err = fails(&a, 2);
        assert!(err.contains(needle), "{err}");
    };
    run(base(bad.to_str().unwrap(), "k1"), "bad.csv:3");
    run(
        base(dir.join("none.csv").to_str().unwrap(), "k1"),
        "none.csv",
    );
    run(base(g, "k9"), "k9");
    run(base(g, "k1,k1"), "twice");
    let mut a = base(g, "k1");
    a[7] = "speed".into();
    run(a, "speed");
    let mut a = base(g, "k1");
    a.extend(["--bound".into(), "b1=1..2".into()]);
    run(a, "not one of the fitted");
    let mut a = base(g, "k1");
    a.extend(["--bound".into(), "k1=5..2".into()]);
    run(a, "A < B");
    // Three samples cannot determine four parameters.
    run(base(g, "k1,b1,j1,j3"), "4");
    let _ = std::fs::remove_dir_all(&dir);
}
