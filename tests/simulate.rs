//! `gearbox simulate` and `gearbox linearize`, parsed from their JSON: the time series
//! (`t`, `states`, `output`, solver `stats`, step-response `metrics`), samples at requested
//! times, and the linearisation (equilibrium, A, B, C, D, transfer function, poles,
//! dominant pair, DC gain).

use crate::common::tiltrotor::{self, K1, equilibrium};
use crate::common::{assert_close, json, num, succeeds};

#[test]
fn simulate_json_with_a_parameter_override() {
    let v = json(&[
        "simulate",
        "tiltrotor",
        "--torque",
        "30",
        "--set",
        "k1=2500",
        "--json",
    ]);
    let t = v["t"].as_array().unwrap();
    let states = v["states"].as_array().unwrap();
    let out = v["output"].as_array().unwrap();
    assert_eq!(t.len(), states.len());
    assert_eq!(t.len(), out.len());
    assert_eq!(states[0].as_array().unwrap().len(), 3);
    assert_eq!(v["stats"]["points"].as_u64().unwrap() as usize, t.len());
    assert_eq!(
        t.len(),
        1 + 4 * v["stats"]["steps"].as_u64().unwrap() as usize,
        "Refine = 4 output"
    );
    for k in ["steps", "failed", "rhs_evals", "jacobian_evals", "points"] {
        assert!(v["stats"][k].is_u64(), "stats.{k}");
    }
    for k in ["steady_state", "overshoot", "period", "peaks"] {
        assert!(!v["metrics"]["report"][k].is_null(), "metrics.report.{k}");
    }
    // With K1 = 2500 the steady twist is T_nld-determined: K1·q2 = (R2/R3)·T(q3); the
    // equilibrium does not depend on where K1 sits, only q2 scales as 1/K1 (hand route:
    // Tm = (R2/R3)T(q3) + B1(R3/R2)q3 at Tm = 30, by bisection with Table 1's K1, rescaled).
    let q2 = equilibrium(30.0).q2 * K1 / 2500.0;
    let y_final = v["metrics"]["stepinfo"]["steady_state"].as_f64().unwrap();
    assert_close(y_final, q2, 1e-9, q2, "steady twist with k1 = 2500");
}

#[test]
fn simulate_samples_at_requested_times() {
    let v = json(&[
        "simulate",
        "oscillator",
        "--torque",
        "1",
        "--solver",
        "dopri5",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-12",
        "--times",
        "0.1,0.25,1",
        "--json",
    ]);
    let s = v["samples"].as_array().unwrap();
    assert_eq!(s.len(), 3);
    // Undamped oscillator from rest under a torque T: θ(t) = (T/k)(1 − cos ωt), ω = √(k/J).
    let (j, k) = (0.2f64, 500.0f64);
    let w = (k / j).sqrt();
    for (sample, t) in s.iter().zip([0.1, 0.25, 1.0]) {
        assert_eq!(sample["t"].as_f64().unwrap(), t);
        let theta = sample["x"][1].as_f64().unwrap();
        let want = (1.0 / k) * (1.0 - (w * t).cos());
        assert_close(theta, want, 1e-7, 1.0 / k, &format!("θ({t})"));
    }
}

#[test]
fn linearize_json_per_design() {
    let v = json(&["linearize", "tiltrotor", "--at", "1", "--json"]);
    assert_eq!(v["equilibrium"]["x"].as_array().unwrap().len(), 3);
    assert_eq!(v["a"].as_array().unwrap().len(), 3);
    assert_eq!(v["b"].as_array().unwrap().len(), 3);
    assert_eq!(v["c"][0].as_array().unwrap().len(), 3);
    assert_eq!(
        v["c"][0][1].as_f64().unwrap(),
        1.0,
        "the twist is the shaft deflection state"
    );
    assert_eq!(v["d"][0][0].as_f64().unwrap(), 0.0);
    assert_eq!(v["tf"]["den"].as_array().unwrap().len(), 4);
    assert_eq!(v["poles"].as_array().unwrap().len(), 3);
    for k in ["re", "im", "wn", "zeta"] {
        assert!(v["poles"][0][k].is_number() && v["dominant"][k].is_number());
    }
    assert!(v["zeros"].is_array());
    assert_eq!(
        format!("{:.3e}", v["dc_gain"].as_f64().unwrap()),
        "4.084e-4"
    );
    assert_eq!(
        format!("{:.3}", v["dominant"]["wn"].as_f64().unwrap()),
        "28.837"
    );
    // A (20)–(22) entry by hand: ∂q̇1/∂q2 = −K1/J1 = −500.
    assert_eq!(v["a"][0][1].as_f64().unwrap(), -500.0);
}

#[test]
fn linearize_oscillator_undamped_mode_is_sqrt_k_over_j() {
    let v = json(&[
        "linearize",
        "oscillator",
        "--at",
        "0",
        "--set",
        "c=0.5",
        "--json",
    ]);
    let modes = v["modal"]["modes"].as_array().unwrap();
    let w = modes
        .iter()
        .map(|m| m["omega"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_close(w, (500.0f64 / 0.2).sqrt(), 1e-12, 50.0, "√(k/J)");
}

#[test]
fn linearize_a_hundred_state_model_reports_poles_and_dc_gain() {
    // 103 states: the numerator polynomial overflows, so the zeros are reported as not
    // computed, while the poles (eigenvalues of A) and the DC gain (D − C·A⁻¹·B) stand.
    let v = json(&["linearize", "shaft50", "--at", "1", "--json"]);
    assert_eq!(v["poles"].as_array().unwrap().len(), 103);
    assert!(
        v["poles"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["re"].as_f64().unwrap() < 0.0),
        "a damped model"
    );
    assert!(v["dc_gain"].as_f64().is_some_and(f64::is_finite));
}

#[test]
fn simulate_leads_with_the_accurate_metrics() {
    use gearbox::nalgebra::Complex;
    // The damped period of the dominant pair at the final equilibrium: the pair must be a
    // root of the hand characteristic polynomial of (20)–(22) linearised at Tm = 30, and the
    // period 2π/ωd (the corrected 0.246 s of the report's Tm = 30 column).
    let v = json(&[
        "simulate",
        "tiltrotor",
        "--torque",
        "30",
        "--solver",
        "dopri5",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-12",
        "--json",
    ]);
    let pair = &v["metrics"]["period"]["pair"];
    let l = Complex::new(num(&pair["re"]), num(&pair["im"]));
    let (a2, a1, a0) = tiltrotor::twist_den(30.0);
    let p = l * l * l + a2 * l * l + a1 * l + a0;
    assert!(p.norm() < 1e-9 * l.norm().powi(3), "{l} is not a root: {p}");
    let period = num(&pair["period"]);
    assert!((period - 2.0 * std::f64::consts::PI / l.im).abs() < 1e-15);
    assert!((period - 0.2461).abs() < 5e-5, "{period}");
    // The refined maxima of a tight run give the same period to the amplitude's nonlinear
    // shift (under 1 %), where the report's grid peaks of a default ode45 run do not.
    let peaks = num(&v["metrics"]["period"]["peaks"]["period"]);
    assert!(
        (peaks - period).abs() < 0.01 * period,
        "{peaks} vs {period}"
    );
    // The text leads with stepinfo and the damped period; the report's method on request.
    let text = succeeds(&["simulate", "tiltrotor", "--torque", "30"]);
    assert!(text.contains("stepinfo:") && text.contains("damped period:    0.2461"));
    assert!(
        text.contains("tighten --rtol"),
        "ode45's ripple maxima are flagged: {text}"
    );
    assert!(!text.contains("report metrics"));
    let text = succeeds(&[
        "simulate",
        "tiltrotor",
        "--torque",
        "30",
        "--metrics",
        "report",
    ]);
    // The report's Table 2, Tm = 30 column, to its printed digits.
    let line = text
        .lines()
        .find(|l| l.contains("report metrics:"))
        .unwrap();
    let field = |name: &str| -> f64 {
        let rest = &line[line.find(name).unwrap() + name.len()..];
        rest.trim_start()
            .split([',', ' '])
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert_eq!(format!("{:.5}", field("steady")), "0.02371");
    assert_eq!(format!("{:.5}", field("overshoot")), "0.00771");
    assert_eq!(format!("{:.5}", field("period")), "0.21886");
}
