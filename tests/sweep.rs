//! `gearbox sweep`, driven as a user would: JSON, CSV and SVG parsed and checked against
//! values derived by hand from the report's tiltrotor (`common::tiltrotor`).

use std::path::Path;

use crate::common::tiltrotor::{K1, M_EFF, R2, R3, equilibrium, rigid_undamped};
use crate::common::{fails, gearbox, num, nums, path_str, quiet_json, svg, temp_dir};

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
    quiet_json(&args)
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
    let k: Vec<f64> = pts.iter().map(|p| num(&p["value"])).collect();
    assert_eq!((k[0], k[40]), (1e5, 1e9));
    for (i, ki) in k.iter().enumerate() {
        assert!(
            (ki / 10f64.powf(5.0 + i as f64 / 10.0) - 1.0).abs() < 1e-12,
            "{i}: {ki}"
        );
    }
    let und: Vec<Vec<f64>> = pts.iter().map(|p| nums(&p["undamped"])).collect();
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
        let wn: Vec<f64> = modes.iter().map(|m| num(&m["wn"])).collect();
        assert!(wn.windows(2).all(|w| w[0] <= w[1]), "{wn:?}");
        let poles: usize = modes
            .iter()
            .map(|m| if m["oscillatory"] == true { 2 } else { 1 })
            .sum();
        assert_eq!(poles, 5);
        for m in modes {
            let (re, im) = (num(&m["re"]), num(&m["im"]));
            assert!((num(&m["wn"]) - re.hypot(im)).abs() <= 1e-12 * num(&m["wn"]));
            assert!((num(&m["zeta"]) + re / re.hypot(im)).abs() < 1e-12);
            assert_eq!(m["oscillatory"] == true, im > 0.0);
        }
        // The dominant pair stays at ωn ≈ 28.8, ζ ≈ 0.068.
        let pair = modes.iter().find(|m| m["oscillatory"] == true).unwrap();
        assert!((num(&pair["wn"]) - 28.8).abs() < 0.3, "{pair}");
        // The equilibrium (Ω1, Ω2, Ω3, θ1 − θ2, δ): the rigid model's speeds and twist, and
        // a mesh deflection carrying the shaft torque, k δ = K1 (θ1 − θ2)/R2.
        let x = nums(&p["equilibrium"]);
        assert_eq!(x.len(), 5);
        let q3 = equilibrium(1.0).q3;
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
    let v = k_mesh_sweep(&[
        "--json",
        "--csv",
        path_str(&csv_path),
        "--svg",
        path_str(&svg_path),
    ]);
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
        let cell = |c: usize| row[c].parse::<f64>().unwrap();
        assert_eq!(cell(0), num(&p["value"]));
        assert_eq!(cell(col("undamped_2 [rad/s]")), num(&p["undamped"][1]));
        assert_eq!(cell(col("deflection(mesh) [m]")), num(&p["equilibrium"][4]));
        assert_eq!(cell(col("wn_1 [rad/s]")), num(&p["modes"][0]["wn"]));
    }
    // Where a point has fewer damped modes than the most (overdamped mesh: 4 vs 3), cells
    // are empty.
    assert_eq!(&rows[40][col("zeta_4 [-]")], "");
    // SVG: axis labels, one solid polyline of 41 vertices per undamped mode, evenly spaced
    // in x (log axis over log-spaced values), the mesh mode rising to the right; the damped
    // ωn dashed.
    let text = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let texts = svg::texts(&doc);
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
    let polylines = svg::polylines(&doc);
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
    let v = quiet_json(&[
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
        .map(|p| num(&p["value"]))
        .collect();
    assert_eq!(k, [500.0, 750.0, 1000.0, 1250.0, 1500.0]);
    // The rigid model's one elastic mode is √(k1 (1/J1 + ρ²/M)): ∝ √k1.
    for (p, k1) in v["points"].as_array().unwrap().iter().zip(&k) {
        let w = num(&p["undamped"][0]);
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
            path_str(&csv),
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
            path_str(&csv),
            "--json",
        ],
        1,
    );
    assert!(e.contains("b1 = 0") && e.contains("3/3"), "{e}");
    assert!(!csv.exists());
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty());
    // The same sweep stopping short of 0 succeeds (continuation from each previous point).
    let v = quiet_json(&[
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
        assert!((num(&p["value"]) * num(&p["equilibrium"][0]) - 1.0).abs() < 1e-12);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
