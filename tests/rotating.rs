//! `gearbox campbell`, `dte` and `periodic` through the command line: their JSON against
//! closed forms (Campbell crossings, the first-order DTE of a parametrically excited mesh,
//! the principal instability band, the forced oscillator's steady state, Floquet
//! multipliers e^{λT}), their figures, and their usage errors.

use std::f64::consts::TAU;

use crate::common::{fails, json, num, nums, path_str, temp_dir};

/// The spur pair's defaults (models/src/spur_pair_train.rs).
struct Spur {
    j_p: f64,
    j_g: f64,
    r_p: f64,
    r_g: f64,
    z_p: f64,
    k: f64,
    c: f64,
}

const SPUR: Spur = Spur {
    j_p: 1.0e-3,
    j_g: 4.0e-3,
    r_p: 0.04,
    r_g: 0.08,
    z_p: 20.0,
    k: 2.0e8,
    c: 500.0,
};

impl Spur {
    /// The mesh's effective mass along the line of action, 1/(r_p²/J_p + r_g²/J_g).
    fn m(&self) -> f64 {
        1.0 / (self.r_p * self.r_p / self.j_p + self.r_g * self.r_g / self.j_g)
    }
    fn wn(&self) -> f64 {
        (self.k / self.m()).sqrt()
    }
    fn zeta(&self) -> f64 {
        self.c / (2.0 * (self.k * self.m()).sqrt())
    }
    /// |H(iω)| = k/|k − mω² + icω|, the mesh's dynamic amplification.
    fn h(&self, w: f64) -> f64 {
        let re = self.k - self.m() * w * w;
        self.k / (re * re + (self.c * w).powi(2)).sqrt()
    }
}

#[test]
fn campbell_json_crossings_are_sixty_f_over_h_times_the_order() {
    let v = json(&[
        "campbell",
        "planetary",
        "--variant",
        "compliant",
        "--speed-of",
        "sun",
        "--range",
        "100..25000",
        "--points",
        "11",
        "--json",
    ]);
    let modes = nums(&v["undamped_hz"]);
    let ex = v["excitations"].as_array().unwrap();
    let mesh = ex.iter().find(|e| e["name"] == "mesh(stage)").unwrap();
    // z_s·(1 − 1/G), G = 1 + z_r/z_s = 5: 20 per sun revolution.
    assert!((num(&mesh["order"]) - 20.0).abs() < 1e-12);
    let xs = v["crossings"].as_array().unwrap();
    assert!(!xs.is_empty());
    for x in xs {
        let (f, h, n) = (
            num(&x["mode_hz"]),
            num(&x["harmonic"]),
            num(&x["speed_rpm"]),
        );
        let order = ex
            .iter()
            .find(|e| e["name"] == x["excitation"])
            .map(|e| num(&e["order"]))
            .unwrap();
        assert!(modes.contains(&f));
        assert!((n - 60.0 * f / (h * order)).abs() <= 1e-9 * n, "{x}");
        assert!((100.0..=25_000.0).contains(&n));
    }
    // The mesh mode (the second) is crossed by the first mesh harmonic at 60·f/20 rpm.
    let f2 = modes[1];
    assert!(xs.iter().any(|x| x["excitation"] == "mesh(stage)"
        && num(&x["harmonic"]) == 1.0
        && (num(&x["speed_rpm"]) - 3.0 * f2).abs() < 1e-9 * f2));
    assert_eq!(v["points"].as_array().unwrap().len(), 11);
}

#[test]
fn campbell_svg_and_usage_errors() {
    let dir = temp_dir("campbell");
    let svg = dir.join("c.svg");
    json(&[
        "campbell",
        "planetary",
        "--speed-of",
        "sun",
        "--range",
        "100..3000",
        "--points",
        "5",
        "--svg",
        path_str(&svg),
        "--json",
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    assert!(text.contains("mesh(stage)"));
    let e = fails(
        &[
            "campbell",
            "planetary",
            "--speed-of",
            "sn",
            "--range",
            "1..2",
        ],
        2,
    );
    assert!(e.contains("did you mean") && e.contains("sun"), "{e}");
    let e = fails(
        &[
            "campbell",
            "planetary",
            "--speed-of",
            "sun",
            "--range",
            "5..1",
        ],
        2,
    );
    assert!(e.contains("A..B"), "{e}");
}

#[test]
fn dte_first_harmonic_is_eps_times_static_deflection_times_h_to_first_order() {
    // No transmission error, a small stiffness variation: x ≈ x_s + ε·x_s·|H(iω_m)|·cos(…).
    let s = SPUR;
    let (eps, torque) = (0.01, 10.0);
    let x_s = torque / s.r_p / s.k;
    let v = json(&[
        "dte",
        "spur_pair",
        "--mesh",
        "mesh",
        "--speeds",
        "1000..20000",
        "--points",
        "20",
        "--at",
        "10",
        "--set",
        "e_te=0",
        "--set",
        "eps=0.01",
        "--json",
    ]);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 20, "{}", v["failed"]);
    for p in pts {
        let w_m = TAU * num(&p["mesh_hz"]);
        let want = eps * x_s * s.h(w_m);
        let got = num(&p["amplitude"]);
        assert!(
            (got - want).abs() <= 3.0 * eps * want,
            "at {} Hz: {got:e} vs ε·x_s·|H| = {want:e}",
            num(&p["mesh_hz"])
        );
        assert!((num(&p["mean"]) - x_s).abs() <= 3.0 * eps * x_s);
        assert_eq!(p["stability"], "stable");
        assert!((num(&p["mesh_hz"]) - s.z_p * num(&p["speed"]) / TAU).abs() < 1e-9);
    }
}

#[test]
fn dte_principal_instability_band_is_near_twice_the_mesh_mode() {
    // ε = 0.2, ζ ≈ 0.03: unstable for ω_m within 2ω_n(1 ± √((ε/4)² − ζ²)) (to O(ε²)).
    let s = SPUR;
    let eps: f64 = 0.2;
    let half = ((eps / 4.0).powi(2) - s.zeta().powi(2)).sqrt();
    let (lo, hi) = (2.0 * s.wn() * (1.0 - half), 2.0 * s.wn() * (1.0 + half));
    let rpm = |w: f64| w / s.z_p * 60.0 / TAU;
    let range = format!("{}..{}", rpm(0.85 * lo), rpm(1.15 * hi));
    let v = json(&[
        "dte",
        "spur_pair",
        "--mesh",
        "mesh",
        "--speeds",
        &range,
        "--points",
        "61",
        "--at",
        "10",
        "--set",
        "e_te=0",
        "--json",
    ]);
    let mut inside = 0;
    for p in v["points"].as_array().unwrap() {
        let w = TAU * num(&p["mesh_hz"]);
        let unstable = p["stability"] == "unstable";
        // A margin of ε²/4 around the edges for the second-order terms.
        let m = eps * eps / 4.0 * 2.0 * s.wn();
        if w > lo + m && w < hi - m {
            assert!(unstable, "ω_m = {w} inside the band [{lo}, {hi}] is stable");
            inside += 1;
        } else if w < lo - m || w > hi + m {
            assert!(
                !unstable,
                "ω_m = {w} outside the band [{lo}, {hi}] is unstable"
            );
        }
    }
    assert!(inside >= 5);
    let bands = v["unstable_bands"].as_array().unwrap();
    assert_eq!(bands.len(), 1, "{bands:?}");
}

#[test]
fn dte_resonance_sits_at_the_mesh_mode_and_the_chart_is_drawn() {
    let s = SPUR;
    let dir = temp_dir("dte");
    let svg = dir.join("d.svg");
    let v = json(&[
        "dte",
        "spur_pair",
        "--mesh",
        "mesh",
        "--speeds",
        "3000..20000",
        "--points",
        "69",
        "--at",
        "10",
        "--json",
        "--svg",
        path_str(&svg),
    ]);
    let pts = v["points"].as_array().unwrap();
    let peak = pts
        .iter()
        .max_by(|a, b| num(&a["amplitude"]).total_cmp(&num(&b["amplitude"])))
        .unwrap();
    let f_n = s.wn() / TAU;
    // The grid spacing is 250 rpm = 83 Hz of mesh frequency.
    assert!(
        (num(&peak["mesh_hz"]) - f_n).abs() < 90.0,
        "peak at {}",
        peak["mesh_hz"]
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    let e = fails(
        &[
            "dte",
            "spur_pair",
            "--mesh",
            "mash",
            "--speeds",
            "1..2",
            "--at",
            "1",
        ],
        2,
    );
    assert!(e.contains("did you mean"), "{e}");
    let e = fails(
        &[
            "dte",
            "planetary",
            "--mesh",
            "stage",
            "--speeds",
            "1..2",
            "--at",
            "1",
        ],
        2,
    );
    assert!(e.contains("not excited"), "{e}");
}

#[test]
fn periodic_forced_oscillator_is_the_analytic_steady_state() {
    // J θ̈ + c θ̇ + k θ = sin(2π·3 t): amplitude 1/|k − Jω² + icω|, multipliers e^{λT}.
    let (j, k, c, f) = (0.2, 500.0, 1.0, 3.0);
    let w = TAU * f;
    let v = json(&[
        "periodic",
        "oscillator",
        "--set",
        "c=1",
        "--input",
        "torque=sine(0, 1, 3)",
        "--period",
        &(1.0 / f).to_string(),
        "--json",
    ]);
    let amp = num(&v["output"]["harmonics"][0]["amplitude"]);
    let want = 1.0 / ((k - j * w * w).powi(2) + (c * w).powi(2)).sqrt();
    assert!((amp - want).abs() <= 1e-9 * want, "{amp} vs {want}");
    // λ = −c/2J ± i√(k/J − (c/2J)²): |μ| = e^{−cT/2J}.
    let mu = (-c / (2.0 * j) / f).exp();
    for m in v["multipliers"].as_array().unwrap() {
        assert!((num(&m["abs"]) - mu).abs() <= 1e-9, "{m}");
    }
    assert_eq!(v["stability"], "stable");
    assert_eq!(v["condition"], "inputs");
}

#[test]
fn periodic_spur_pair_closes_one_mesh_period() {
    let s = SPUR;
    let v = json(&["periodic", "spur_pair", "--input", "t_p=10", "--json"]);
    let omega = 157.07963267948966;
    let t = TAU / (s.z_p * omega);
    assert!((num(&v["period"]) - t).abs() <= 1e-10 * t);
    assert_eq!(v["condition"], "phase");
    // The Poincaré map has N − 1 = 3 multipliers.
    assert_eq!(v["multipliers"].as_array().unwrap().len(), 3);
    let e = fails(
        &["periodic", "oscillator", "--input", "torque=sine(0, 1, 3)"],
        2,
    );
    assert!(e.contains("--period"), "{e}");
}
