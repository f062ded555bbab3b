//! `gearbox bode` and `gearbox sweep`, driven as a user would: JSON, CSV and SVG parsed and
//! checked against values derived by hand from the tiltrotor's parameters.

use std::path::{Path, PathBuf};

use gearbox::nalgebra::Complex;

use crate::common::gearbox;

/// A successful run's JSON; a successful run writes nothing on stderr (no progress bar when
/// stderr is not a terminal).
fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = gearbox(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert!(err.is_empty(), "{args:?}: stderr {err:?}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

/// A failing run: the exit code, one line on stderr (returned), nothing on stdout.
#[track_caller]
fn fails(args: &[&str], code: i32) -> String {
    let (c, out, err) = gearbox(args);
    assert_eq!(c, code, "{args:?}: stdout {out:?}, stderr {err:?}");
    assert_eq!(err.lines().count(), 1, "{args:?}: stderr {err:?}");
    assert!(err.starts_with("gearbox: "), "{err:?}");
    assert!(out.is_empty(), "{args:?}: stdout {out:?}");
    err
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearbox-bode-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn fs(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

// ---------------------------------------------------------------------------------------
// The tiltrotor by hand (report Table 1; states q1 = Ω1, q2 = θ1 − θ2, q3 = Ω3):
//   q1' = (Tm − k1 q2 − b1 q1)/J1,  q2' = q1 − ρ q3,  q3' = (ρ k1 q2 − c3 q3 − β q3³)/M,
//   ρ = R3/R2 = 1/2,  M = J2 ρ² + J3 = 3/4.
const J1: f64 = 2.0;
const J2: f64 = 1.0;
const J3: f64 = 0.5;
const K1: f64 = 1000.0;
const B1: f64 = 10.0;
const R2: f64 = 0.5;
const R3: f64 = 0.25;
const C3: f64 = 1.5;
const BETA: f64 = 5.0;

/// Ω3 at the equilibrium under Tm: Tm = B1 ρ Ω3 + (c3 Ω3 + β Ω3³)/ρ, by Newton.
fn omega3_eq(tm: f64) -> f64 {
    let rho = R3 / R2;
    let mut q = 0.0;
    for _ in 0..60 {
        let g = B1 * rho * q + (C3 * q + BETA * q.powi(3)) / rho - tm;
        let dg = B1 * rho + (C3 + 3.0 * BETA * q * q) / rho;
        q -= g / dg;
    }
    q
}

/// The twist channel Tm → q2 linearised at Tm = 1, from the equations above:
/// with d = (c3 + 3β Ω3²)/M, eliminating q3 and q1,
/// G(s) = (s + d)/J1 / [(s + B1/J1)(s(s + d) + ρ²K1/M) + (K1/J1)(s + d)].
fn twist_tf(s: Complex<f64>) -> Complex<f64> {
    let rho = R3 / R2;
    let m = J2 * rho * rho + J3;
    let q3 = omega3_eq(1.0);
    let d = (C3 + 3.0 * BETA * q3 * q3) / m;
    let num = (s + d) / J1;
    let den = (s + B1 / J1) * (s * (s + d) + rho * rho * K1 / m) + (s + d) * (K1 / J1);
    num / den
}

fn twist_mag(w: f64) -> f64 {
    twist_tf(Complex::new(0.0, w)).norm()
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

/// The rigid model's undamped elastic mode: √(K1 (1/J1 + ρ²/(J2ρ² + J3))) = 28.8675 rad/s.
fn rigid_undamped() -> f64 {
    let rho = R3 / R2;
    (K1 * (1.0 / J1 + rho * rho / (J2 * rho * rho + J3))).sqrt()
}

/// The mesh's effective mass 1/(R2²/J2 + R3²/J3) = 8/3 kg.
const M_EFF: f64 = 8.0 / 3.0;

// ---------------------------------------------------------------------------------------
// bode

#[test]
fn bode_twist_peak_and_magnitudes_against_the_hand_transfer_function() {
    let v = json(&["bode", "tiltrotor", "--at", "1", "--json"]);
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
    let w = fs(&v["w"]);
    let (mag, phase) = (fs(&v["mag_db"]), fs(&v["phase_deg"]));
    assert_eq!((w.len(), mag.len(), phase.len()), (400, 400, 400));
    assert_eq!((w[0], w[399]), (0.1, 1000.0));
    // Magnitude and phase at every grid frequency against the hand evaluation.
    for i in 0..w.len() {
        let g = twist_tf(Complex::new(0.0, w[i]));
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
    let (pw, pdb) = (f(&peaks[0]["w"]), f(&peaks[0]["mag_db"]));
    let w_hand = golden_max(twist_mag, 20.0, 40.0);
    assert!((pw - w_hand).abs() < 1e-6 * w_hand, "peak {pw} vs {w_hand}");
    assert!((pdb - 20.0 * twist_mag(w_hand).log10()).abs() < 1e-9);
    assert!((pw - 28.705).abs() < 1e-3, "{pw}");
    // ...and close to ωn√(1 − 2ζ²) of the dominant pair, from the hand denominator's
    // coefficients: den = J1·[…] = s³ + a2 s² + a1 s + a0 with the real pole −σ deflated,
    // (s + σ)(s² + 2ζωn s + ωn²).
    let rho = R3 / R2;
    let m = J2 * rho * rho + J3;
    let q3 = omega3_eq(1.0);
    let d = (C3 + 3.0 * BETA * q3 * q3) / m;
    let (a2, a1, a0) = (
        B1 / J1 + d,
        B1 / J1 * d + rho * rho * K1 / m + K1 / J1,
        B1 / J1 * rho * rho * K1 / m + K1 / J1 * d,
    );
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
    assert!((f(&v["equilibrium"]["x"][2]) - q3).abs() < 1e-12);
    assert_eq!(fs(&v["tf"]["den"]).len(), 4);
    assert!((f(&v["dc_gain"]) - twist_mag(0.0)).abs() < 1e-12);
}

#[test]
fn bode_grid_options_text_and_svg() {
    let dir = temp_dir("bode-svg");
    let svg = dir.join("bode.svg");
    let v = json(&[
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
        s(&svg),
        "--json",
    ]);
    let w = fs(&v["w"]);
    assert_eq!((w.len(), w[0], w[49]), (50, 1.0, 100.0));
    for k in 1..50 {
        // Logarithmic spacing: a constant ratio 100^(1/49).
        assert!((w[k] / w[k - 1] - 100f64.powf(1.0 / 49.0)).abs() < 1e-12);
        assert!((f(&v["mag_db"][k]) - 20.0 * twist_mag(w[k]).log10()).abs() < 1e-9);
    }
    assert_eq!(v["grid"]["auto"], false);
    // The chart: title with model, variant and output; two panels of 50 vertices; the peak
    // marked with its label.
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    assert!(
        texts
            .iter()
            .any(|t| t.contains("tiltrotor") && t.contains("rigid") && t.contains("twist")),
        "{texts:?}"
    );
    for want in ["Magnitude (dB)", "Phase (deg)", "Frequency (rad/s)"] {
        assert!(texts.iter().any(|t| t == want), "no {want:?} in {texts:?}");
    }
    let pw = f(&v["peaks"][0]["w"]);
    let label = format!("{pw:.2} rad/s, {:.1} dB", f(&v["peaks"][0]["mag_db"]));
    assert!(
        texts.contains(&label),
        "no peak label {label:?} in {texts:?}"
    );
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| n.attribute("points").unwrap().split_whitespace().count() == 50)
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
    let v = json(&[
        "bode",
        "tiltrotor",
        "--variant",
        "compliant",
        "--at",
        "1",
        "--json",
    ]);
    assert_eq!(f(&v["grid"]["to"]), 1e5);
    let v = json(&[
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
            s(&dir.join("x.svg")),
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

// ---------------------------------------------------------------------------------------
// sweep

const K_MESH_SWEEP: [&str; 15] = [
    "sweep",
    "tiltrotor",
    "--variant",
    "compliant",
    "--param",
    "k_mesh",
    "--from",
    "1e5",
    "--to",
    "1e9",
    "--points",
    "41",
    "--log",
    "--at",
    "1",
];

fn k_mesh_sweep(extra: &[&str]) -> serde_json::Value {
    let args: Vec<&str> = K_MESH_SWEEP.iter().chain(extra).copied().collect();
    json(&args)
}

#[test]
fn sweep_k_mesh_mesh_mode_follows_sqrt_k_over_m_eff_and_the_low_mode_stays() {
    let v = k_mesh_sweep(&["--json"]);
    assert_eq!(
        (&v["param"], &v["unit"], &v["scale"]),
        (&"k_mesh".into(), &"N/m".into(), &"log".into())
    );
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 41);
    let k: Vec<f64> = pts.iter().map(|p| f(&p["value"])).collect();
    assert_eq!((k[0], k[40]), (1e5, 1e9));
    for (i, ki) in k.iter().enumerate() {
        assert!(
            (ki / 10f64.powf(5.0 + i as f64 / 10.0) - 1.0).abs() < 1e-12,
            "{i}: {ki}"
        );
    }
    let und: Vec<Vec<f64>> = pts.iter().map(|p| fs(&p["undamped"])).collect();
    assert!(
        und.iter().all(|u| u.len() == 2),
        "two elastic modes (one rigid left out)"
    );
    // The mesh mode approaches √(k/m_eff), m_eff = 8/3 kg, from above; within 1 % at 1e9
    // (in fact within 1e-5), and the relative excess shrinks as k grows.
    let excess: Vec<f64> = und
        .iter()
        .zip(&k)
        .map(|(u, k)| u[1] / (k / M_EFF).sqrt() - 1.0)
        .collect();
    let top = und[40][1];
    println!(
        "k_mesh = 1e9: mesh mode {top} rad/s, √(k/m_eff) = {} rad/s, excess {:.3e}; lowest {} rad/s (rigid {})",
        (1e9 / M_EFF).sqrt(),
        excess[40],
        und[40][0],
        rigid_undamped()
    );
    assert!(excess[40].abs() < 0.01, "{}", excess[40]);
    assert!(excess[40] < 1e-5 && excess.iter().all(|&e| e > 0.0));
    assert!(excess.windows(2).all(|e| e[1] < e[0]), "{excess:?}");
    // The lowest elastic mode stays near the rigid model's 28.8675 rad/s: just below it (the
    // compliant mesh softens the train), converging to it as k grows.
    let w_rigid = rigid_undamped();
    assert!((w_rigid - 28.8675).abs() < 1e-4);
    assert!((und[40][0] / w_rigid - 1.0).abs() < 1e-5, "{}", und[40][0]);
    assert!(und.iter().all(|u| u[0] < w_rigid && u[0] > 0.98 * w_rigid));
    assert!(und.windows(2).all(|u| u[1][0] > u[0][0]));
    for (p, ki) in pts.iter().zip(&k) {
        // Damped modes: sorted by ωn, the Im > 0 member of each pair plus the real poles,
        // five poles in all; ζ of a real (stable) pole is 1.
        let modes = p["modes"].as_array().unwrap();
        let wn: Vec<f64> = modes.iter().map(|m| f(&m["wn"])).collect();
        assert!(wn.windows(2).all(|w| w[0] <= w[1]), "{wn:?}");
        let poles: usize = modes
            .iter()
            .map(|m| if m["oscillatory"] == true { 2 } else { 1 })
            .sum();
        assert_eq!(poles, 5);
        for m in modes {
            let (re, im) = (f(&m["re"]), f(&m["im"]));
            assert!((f(&m["wn"]) - re.hypot(im)).abs() <= 1e-12 * f(&m["wn"]));
            assert!((f(&m["zeta"]) + re / re.hypot(im)).abs() < 1e-12);
            assert_eq!(m["oscillatory"] == true, im > 0.0);
        }
        // The dominant pair stays at ωn ≈ 28.8, ζ ≈ 0.068.
        let pair = modes.iter().find(|m| m["oscillatory"] == true).unwrap();
        assert!((f(&pair["wn"]) - 28.8).abs() < 0.3, "{pair}");
        // The equilibrium (Ω1, Ω2, Ω3, θ1 − θ2, δ): the rigid model's speeds and twist, and
        // a mesh deflection carrying the shaft torque, k δ = K1 (θ1 − θ2)/R2.
        let x = fs(&p["equilibrium"]);
        assert_eq!(x.len(), 5);
        let q3 = omega3_eq(1.0);
        assert!((x[2] - q3).abs() < 1e-12 && (x[0] - R3 / R2 * q3).abs() < 1e-12);
        assert!((x[1] - x[0]).abs() < 1e-12);
        let force = K1 * x[3] / R2;
        assert!(
            (ki * x[4] / force - 1.0).abs() < 1e-9,
            "k = {ki}: δ = {}",
            x[4]
        );
    }
    // At the low end the mesh mode is overdamped (ζ = c/(2√(k m_eff)) > 1): four modes, one
    // of them a pair; at the top two pairs and the real pole.
    let count = |i: usize| pts[i]["modes"].as_array().unwrap().len();
    assert_eq!((count(0), count(40)), (4, 3));
}

#[test]
fn sweep_csv_and_svg() {
    let dir = temp_dir("sweep-files");
    let (csv_path, svg_path) = (dir.join("k.csv"), dir.join("k.svg"));
    let v = k_mesh_sweep(&["--json", "--csv", s(&csv_path), "--svg", s(&svg_path)]);
    let pts = v["points"].as_array().unwrap();
    // CSV: a header row with units, 41 data rows, the JSON's numbers exactly.
    let mut r = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header[0], "k_mesh [N/m]");
    assert_eq!(header[1], "speed(input) [rad/s]");
    for want in [
        "deflection(mesh) [m]",
        "undamped_1 [rad/s]",
        "undamped_2 [rad/s]",
        "wn_1 [rad/s]",
        "zeta_1 [-]",
    ] {
        assert!(
            header.iter().any(|h| h == want),
            "no {want:?} in {header:?}"
        );
    }
    assert!(
        header.iter().all(|h| h.ends_with(']') && h.contains(" [")),
        "{header:?}"
    );
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 41);
    for (row, p) in rows.iter().zip(pts) {
        assert_eq!(row.len(), header.len());
        let num = |c: usize| row[c].parse::<f64>().unwrap();
        assert_eq!(num(0), f(&p["value"]));
        assert_eq!(num(col("undamped_2 [rad/s]")), f(&p["undamped"][1]));
        assert_eq!(num(col("deflection(mesh) [m]")), f(&p["equilibrium"][4]));
        assert_eq!(num(col("wn_1 [rad/s]")), f(&p["modes"][0]["wn"]));
    }
    // Where a point has fewer damped modes than the most (overdamped mesh: 4 vs 3), cells
    // are empty.
    assert_eq!(&rows[40][col("zeta_4 [-]")], "");
    // SVG: axis labels, one solid polyline of 41 vertices per undamped mode, evenly spaced
    // in x (log axis over log-spaced values), the mesh mode rising to the right; the damped
    // ωn dashed.
    let text = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    for want in [
        "k_mesh (N/m)",
        "Natural frequency (rad/s)",
        "undamped mode 1",
        "undamped mode 2",
        "damped ωn, pair 1",
    ] {
        assert!(texts.iter().any(|t| t == want), "no {want:?} in {texts:?}");
    }
    assert!(
        texts
            .iter()
            .any(|t| t.contains("tiltrotor") && t.contains("compliant"))
    );
    let polylines: Vec<(bool, Vec<(f64, f64)>)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let pts = n
                .attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (n.attribute("stroke-dasharray").is_some(), pts)
        })
        .collect();
    let solid: Vec<&Vec<(f64, f64)>> = polylines
        .iter()
        .filter(|p| !p.0 && p.1.len() == 41)
        .map(|p| &p.1)
        .collect();
    assert_eq!(solid.len(), 2);
    for line in &solid {
        let dx: Vec<f64> = line.windows(2).map(|p| p[1].0 - p[0].0).collect();
        assert!(
            dx.iter().all(|d| (d - dx[0]).abs() < 1.5 && *d > 0.0),
            "{dx:?}"
        );
    }
    let rise = |l: &Vec<(f64, f64)>| l[0].1 - l[40].1; // SVG y grows downwards
    let (flat, mesh) = if rise(solid[0]) < rise(solid[1]) {
        (solid[0], solid[1])
    } else {
        (solid[1], solid[0])
    };
    assert!(
        rise(mesh) > 100.0 && rise(flat).abs() < 0.01 * rise(mesh),
        "{} {}",
        rise(mesh),
        rise(flat)
    );
    assert!(
        polylines.iter().any(|p| p.0 && p.1.len() == 41),
        "the dashed dominant pair"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_linear_spacing_and_text() {
    let v = json(&[
        "sweep",
        "tiltrotor",
        "--param",
        "k1",
        "--from",
        "500",
        "--to",
        "1500",
        "--points",
        "5",
        "--json",
    ]);
    assert_eq!(v["at"], 1.0, "the default operating torque");
    assert_eq!(v["variant"], "rigid");
    let k: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| f(&p["value"]))
        .collect();
    assert_eq!(k, [500.0, 750.0, 1000.0, 1250.0, 1500.0]);
    // The rigid model's one elastic mode is √(k1 (1/J1 + ρ²/M)): ∝ √k1.
    for (p, k1) in v["points"].as_array().unwrap().iter().zip(&k) {
        let w = f(&p["undamped"][0]);
        assert!(
            (w - rigid_undamped() * (k1 / K1).sqrt()).abs() < 1e-9 * w,
            "{w}"
        );
    }
    // Downwards works too, and the text output is a table.
    let (code, out, err) = gearbox(&[
        "sweep",
        "tiltrotor",
        "--param",
        "k1",
        "--from",
        "1500",
        "--to",
        "500",
        "--points",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err:?}");
    assert!(
        out.contains("sweep of k1 [N·m/rad]") && out.contains("28.867"),
        "{out}"
    );
    assert_eq!(out.lines().count(), 2 + 3, "{out}");
}

#[test]
fn sweep_usage_errors_are_one_line_exit_2() {
    let sweep = |extra: &[&'static str]| -> Vec<&'static str> {
        ["sweep", "tiltrotor", "--variant", "compliant"]
            .iter()
            .chain(extra)
            .copied()
            .collect()
    };
    let e = fails(
        &sweep(&[
            "--param", "nope", "--from", "1", "--to", "2", "--points", "3",
        ]),
        2,
    );
    assert!(e.contains("nope") && e.contains("k_mesh"), "{e}");
    let e = fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "1e9", "--points", "0",
        ]),
        2,
    );
    assert!(e.contains("--points"), "{e}");
    fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "1e9", "--points", "1",
        ]),
        2,
    );
    for (from, to) in [("0", "1e9"), ("-1e5", "1e9"), ("1e5", "0")] {
        let e = fails(
            &sweep(&[
                "--param", "k_mesh", "--from", from, "--to", to, "--points", "5", "--log",
            ]),
            2,
        );
        assert!(e.contains("--log"), "{e}");
    }
    fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "1e5", "--points", "5",
        ]),
        2,
    );
    fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "inf", "--points", "5",
        ]),
        2,
    );
    fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "1e6", "--points", "5", "--at", "nan",
        ]),
        2,
    );
    fails(
        &sweep(&[
            "--param", "k_mesh", "--from", "1e5", "--to", "1e6", "--points", "5", "--set",
            "k_mesh=1",
        ]),
        2,
    );
    // A value the model rejects: J1 = 0 (1, 0, −1), named with the parameter and the value,
    // before anything is computed or written.
    let dir = temp_dir("sweep-rejected");
    let csv = dir.join("j1.csv");
    let e = fails(
        &[
            "sweep",
            "tiltrotor",
            "--param",
            "j1",
            "--from",
            "1",
            "--to",
            "-1",
            "--points",
            "3",
            "--csv",
            s(&csv),
        ],
        2,
    );
    assert!(e.contains("`j1`") && e.contains("= 0"), "{e}");
    assert!(!csv.exists());
    // Negative damping.
    let e = fails(
        &[
            "sweep",
            "tiltrotor",
            "--param",
            "b1",
            "--from",
            "1",
            "--to",
            "-1",
            "--points",
            "2",
        ],
        2,
    );
    assert!(e.contains("`b1`") && e.contains("-1"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_failures_are_exit_1_naming_the_value_and_write_nothing() {
    // Unwritable outputs: one line, exit 1, no file (the folder is checked before the sweep).
    for flag in ["--svg", "--csv"] {
        let args: Vec<&str> = K_MESH_SWEEP
            .iter()
            .copied()
            .chain([flag, "/nonexistent/dir/x.svg"])
            .collect();
        let e = fails(&args, 1);
        assert!(e.contains("/nonexistent/dir/x.svg"), "{e}");
    }
    assert!(!Path::new("/nonexistent/dir/x.svg").exists());
    // A point without an equilibrium: with no drag on the output (c3 = β = 0) the train only
    // settles through B1; at B1 = 0 the constant torque has nothing to balance it. The
    // command fails with the value, writes no table and prints nothing.
    let dir = temp_dir("sweep-fail");
    let csv = dir.join("b1.csv");
    let e = fails(
        &[
            "sweep",
            "tiltrotor",
            "--param",
            "b1",
            "--from",
            "1",
            "--to",
            "0",
            "--points",
            "3",
            "--set",
            "c3=0",
            "--set",
            "beta=0",
            "--csv",
            s(&csv),
            "--json",
        ],
        1,
    );
    assert!(e.contains("b1 = 0") && e.contains("3/3"), "{e}");
    assert!(!csv.exists());
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty());
    // The same sweep stopping short of 0 succeeds (continuation from each previous point).
    let v = json(&[
        "sweep",
        "tiltrotor",
        "--param",
        "b1",
        "--from",
        "1",
        "--to",
        "0.25",
        "--points",
        "4",
        "--set",
        "c3=0",
        "--set",
        "beta=0",
        "--json",
    ]);
    for p in v["points"].as_array().unwrap() {
        // Tm = B1 Ω1 at equilibrium when the output gear has no drag.
        assert!((f(&p["value"]) * f(&p["equilibrium"][0]) - 1.0).abs() < 1e-12);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
