//! `gearbox bode`, driven as a user would: JSON and SVG parsed and checked against the
//! transfer function derived by hand from the report's tiltrotor (`common::tiltrotor`).

use std::path::Path;

use gearbox::nalgebra::Complex;

use crate::common::tiltrotor::{equilibrium, twist_den, twist_tf};
use crate::common::{fails, gearbox, num, nums, path_str, quiet_json, svg, temp_dir};

/// |G(jω)| of the twist channel linearised at Tm = 1.
fn twist_mag(w: f64) -> f64 {
    twist_tf(1.0, Complex::new(0.0, w)).norm()
}

/// The maximum of |G(jω)| on [a, b] by golden-section search (unimodal there).
fn golden_max(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if g(c) > g(d) {
            b = d;
        } else {
            a = c;
        }
    }
    (a + b) / 2.0
}

#[test]
fn bode_twist_peak_and_magnitudes_against_the_hand_transfer_function() {
    let v = quiet_json(&["bode", "tiltrotor", "--at", "1", "--json"]);
    assert_eq!(
        (&v["model"], &v["variant"], &v["output"], &v["input"]),
        (
            &"tiltrotor".into(),
            &"rigid".into(),
            &"twist".into(),
            &"tm".into()
        )
    );
    // The default grid: auto_grid, whole decades around the poles and zeros: 0.1 .. 1000.
    assert_eq!(v["grid"]["auto"], true);
    let w = nums(&v["w"]);
    let (mag, phase) = (nums(&v["mag_db"]), nums(&v["phase_deg"]));
    assert_eq!((w.len(), mag.len(), phase.len()), (400, 400, 400));
    assert_eq!((w[0], w[399]), (0.1, 1000.0));
    // Magnitude and phase at every grid frequency against the hand evaluation.
    for i in 0..w.len() {
        let g = twist_tf(1.0, Complex::new(0.0, w[i]));
        let db = 20.0 * g.norm().log10();
        assert!(
            (mag[i] - db).abs() < 1e-9,
            "w = {}: {} vs {db} dB",
            w[i],
            mag[i]
        );
        let dphi = (phase[i] - g.arg().to_degrees()).rem_euclid(360.0);
        assert!(
            dphi.min(360.0 - dphi) < 1e-8,
            "w = {}: phase {}",
            w[i],
            phase[i]
        );
    }
    // Unwrapped from 0° at low frequency to −180° (relative degree 2), no jumps.
    assert!(phase[0].abs() < 1.0 && (phase[399] + 180.0).abs() < 1.0);
    assert!(phase.windows(2).all(|p| (p[1] - p[0]).abs() < 30.0));
    // One resonance peak near 28.7 rad/s: the maximum of the hand |G(jω)|...
    let peaks = v["peaks"].as_array().unwrap();
    assert_eq!(peaks.len(), 1, "{peaks:?}");
    let (pw, pdb) = (num(&peaks[0]["w"]), num(&peaks[0]["mag_db"]));
    let w_hand = golden_max(twist_mag, 20.0, 40.0);
    assert!((pw - w_hand).abs() < 1e-6 * w_hand, "peak {pw} vs {w_hand}");
    assert!((pdb - 20.0 * twist_mag(w_hand).log10()).abs() < 1e-9);
    assert!((pw - 28.705).abs() < 1e-3, "{pw}");
    // ...and close to ωn√(1 − 2ζ²) of the dominant pair, from the hand denominator's
    // coefficients: den = J1·[…] = s³ + a2 s² + a1 s + a0 with the real pole −σ deflated,
    // (s + σ)(s² + 2ζωn s + ωn²).
    let q3 = equilibrium(1.0).q3;
    let (a2, a1, a0) = twist_den(1.0);
    let mut sigma = 0.0;
    for _ in 0..100 {
        let p = -sigma;
        let (g, dg) = (((p + a2) * p + a1) * p + a0, (3.0 * p + 2.0 * a2) * p + a1);
        sigma += g / dg;
    }
    let (two_zw, wn2) = (a2 - sigma, a0 / sigma);
    let (wn, zeta) = (wn2.sqrt(), two_zw / (2.0 * wn2.sqrt()));
    assert!(
        (wn - 28.837).abs() < 1e-3 && (zeta - 0.0679).abs() < 1e-4,
        "{wn} {zeta}"
    );
    let estimate = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
    assert!(
        (pw - estimate).abs() < 1e-3 * estimate,
        "{pw} vs ωn√(1−2ζ²) = {estimate}"
    );
    // The equilibrium and the transfer function are reported alongside.
    assert!((num(&v["equilibrium"]["x"][2]) - q3).abs() < 1e-12);
    assert_eq!(nums(&v["tf"]["den"]).len(), 4);
    assert!((num(&v["dc_gain"]) - twist_mag(0.0)).abs() < 1e-12);
}

#[test]
fn bode_grid_options_text_and_svg() {
    let dir = temp_dir("bode-svg");
    let svg = dir.join("bode.svg");
    let v = quiet_json(&[
        "bode",
        "tiltrotor",
        "--at",
        "1",
        "--from",
        "1",
        "--to",
        "100",
        "--points",
        "50",
        "--svg",
        path_str(&svg),
        "--json",
    ]);
    let w = nums(&v["w"]);
    assert_eq!((w.len(), w[0], w[49]), (50, 1.0, 100.0));
    for k in 1..50 {
        // Logarithmic spacing: a constant ratio 100^(1/49).
        assert!((w[k] / w[k - 1] - 100f64.powf(1.0 / 49.0)).abs() < 1e-12);
        assert!((num(&v["mag_db"][k]) - 20.0 * twist_mag(w[k]).log10()).abs() < 1e-9);
    }
    assert_eq!(v["grid"]["auto"], false);
    // The chart: title with model, variant and output; two panels of 50 vertices; the peak
    // marked with its label.
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let texts = svg::texts(&doc);
    assert!(
        texts
            .iter()
            .any(|t| t.contains("tiltrotor") && t.contains("rigid") && t.contains("twist")),
        "{texts:?}"
    );
    for want in ["Magnitude (dB)", "Phase (deg)", "Frequency (rad/s)"] {
        assert!(texts.iter().any(|t| t == want), "no {want:?} in {texts:?}");
    }
    let pw = num(&v["peaks"][0]["w"]);
    let label = format!("{pw:.2} rad/s, {:.1} dB", num(&v["peaks"][0]["mag_db"]));
    assert!(
        texts.contains(&label),
        "no peak label {label:?} in {texts:?}"
    );
    let lines = svg::polylines(&doc)
        .iter()
        .filter(|p| p.1.len() == 50)
        .count();
    assert_eq!(lines, 2);
    // Text output: the peak in the summary.
    let (code, out, err) = gearbox(&["bode", "tiltrotor", "--at", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("resonance peaks") && out.contains("28.705"),
        "{out}"
    );
    // Other outputs and variants: the compliant model's grid reaches past its mesh mode.
    let v = quiet_json(&[
        "bode",
        "tiltrotor",
        "--variant",
        "compliant",
        "--at",
        "1",
        "--json",
    ]);
    assert_eq!(num(&v["grid"]["to"]), 1e5);
    let v = quiet_json(&[
        "bode",
        "tiltrotor",
        "--at",
        "1",
        "--output",
        "output_speed",
        "--json",
    ]);
    assert_eq!(v["output"], "output_speed");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bode_usage_errors_are_one_line_exit_2() {
    let base = ["bode", "tiltrotor", "--at", "1"];
    let with =
        |extra: &[&'static str]| -> Vec<&str> { base.iter().chain(extra).copied().collect() };
    for extra in [
        &["--points", "0"][..],
        &["--points", "1"],
        &["--from", "10", "--to", "1"],
        &["--from", "5", "--to", "5"],
        &["--from", "0"],
        &["--from", "-1"],
        &["--to", "inf"],
        &["--from", "NaN"],
        &["--to", "0.01"], // below the automatic lower end 0.1
        &["--output", "nope"],
        &["--set", "j1=0"],
    ] {
        fails(&with(extra), 2);
    }
    let e = fails(&["bode", "tiltrotor", "--at", "nan"], 2);
    assert!(e.contains("--at"), "{e}");
    let e = fails(&with(&["--points", "0"]), 2);
    assert!(e.contains("--points"), "{e}");
}

#[test]
fn bode_unwritable_svg_is_exit_1_and_leaves_no_file() {
    let e = fails(
        &[
            "bode",
            "tiltrotor",
            "--at",
            "1",
            "--svg",
            "/nonexistent/dir/x.svg",
        ],
        1,
    );
    assert!(e.contains("/nonexistent/dir/x.svg"), "{e}");
    assert!(!Path::new("/nonexistent/dir/x.svg").exists());
    // A destination that is a folder: the rename fails, the temporary file is removed.
    let dir = temp_dir("bode-dir");
    std::fs::create_dir(dir.join("x.svg")).unwrap();
    fails(
        &[
            "bode",
            "tiltrotor",
            "--at",
            "1",
            "--svg",
            path_str(&dir.join("x.svg")),
        ],
        1,
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["x.svg"], "{left:?}");
    assert!(dir.join("x.svg").is_dir());
    let _ = std::fs::remove_dir_all(&dir);
}
