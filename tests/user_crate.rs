//! A crate of a user's own, outside this repository, that depends on the facade, declares a
//! train and gets every `gearbox` command for it from `gearbox::cli::main`: built with
//! cargo, its binary is run as a user would run it and its JSON checked against the train's
//! hand derivation.
//!
//! The train: a motor drives a gear through a pinion (ratio n = r_g / r_p = 3), a flexible
//! shaft (k, c) joins the gear to a load, a bearing damper c_l holds the load, and torques
//! t_m on the motor and t_l on the load drive it. With the motor reflected to the gear,
//! M = j_g + n² j_m, the states (speed of the gear cluster Ω, speed of the load ω, shaft
//! deflection θ) obey
//!
//! ```text
//! M Ω' = n t_m − k θ − c (Ω − ω)
//! j_l ω' = t_l + k θ + c (Ω − ω) − c_l ω
//! θ' = Ω − ω
//! ```
//!
//! so the steady state under (t_m, t_l) is ω = (n t_m + t_l)/c_l, θ = n t_m / k, and the
//! undamped shaft mode is ω₀² = k (1/M + 1/j_l).
//!
//! The crate is built in release into this repository's own target folder with a copy of its
//! `Cargo.lock`, so it reuses the compiled dependencies of `cargo build --release` (and CI's
//! later release commands reuse what it built).

use std::path::{Path, PathBuf};
use std::process::Command;

use gearbox::nalgebra::{Complex, DMatrix};

use crate::common::{num, nums};

const MAIN: &str = r#"//! A user's crate: its own train and the whole `gearbox` command line for it.

use gearbox::{catalog, gear_train};

gear_train! {
    /// A motor, a pinion and gear, a flexible shaft and a load on a bearing.
    pub train rig {
        param j_m = 0.01;
        param r_p = 0.02;
        param r_g = 0.06;
        param j_g = 0.04;
        param k = 300.0;
        param c = 0.5;
        param j_l = 0.2;
        param c_l = 2.0;
        input t_m;
        input t_l;
        body motor { inertia: j_m }
        body gear { inertia: j_g }
        body load { inertia: j_l }
        mesh pair: motor(r_p) -> gear(r_g);
        shaft s: gear -> load { stiffness: k, damping: c }
        damper bearing: load -> ground { damping: c_l }
        torque t_m -> motor;
        torque t_l -> load;
        output twist = angle(gear) - angle(load);
        output load_speed = speed(load);
    }
}

catalog! {
    /// The trains of this crate.
    pub struct Trains { rig }
}

fn main() -> std::process::ExitCode {
    gearbox::cli::main(Trains)
}
"#;

/// The rig's parameters as `MAIN` declares them.
const N_RATIO: f64 = 0.06 / 0.02;
const J_M: f64 = 0.01;
const J_G: f64 = 0.04;
const K: f64 = 300.0;
const C: f64 = 0.5;
const J_L: f64 = 0.2;
const C_L: f64 = 2.0;

/// The hand state-space model about any operating point (the rig is linear), in the state
/// order (Ω_gear-cluster, ω_load, θ): A, B (inputs t_m, t_l), C (twist, load_speed).
fn hand_model() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let m = J_G + N_RATIO * N_RATIO * J_M;
    let a = DMatrix::from_row_slice(
        3,
        3,
        &[
            -C / m,
            C / m,
            -K / m,
            C / J_L,
            -(C + C_L) / J_L,
            K / J_L,
            1.0,
            -1.0,
            0.0,
        ],
    );
    let b = DMatrix::from_row_slice(3, 2, &[N_RATIO / m, 0.0, 0.0, 1.0 / J_L, 0.0, 0.0]);
    let c = DMatrix::from_row_slice(2, 3, &[0.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
    (a, b, c)
}

/// Build the crate once (per test run) and return its binary.
fn binary() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
            let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
            let target = tmp.parent().expect("target folder").to_path_buf();
            let dir = tmp.join("user_crate");
            std::fs::create_dir_all(dir.join("src")).unwrap();
            let manifest = format!(
                "[package]\nname = \"my-rig\"\nversion = \"0.1.0\"\nedition = \"2024\"\npublish = false\n\n\
                 [dependencies]\ngearbox = {{ path = {:?} }}\n\n[workspace]\n",
                repo.display().to_string()
            );
            write_if_changed(&dir.join("Cargo.toml"), &manifest);
            write_if_changed(&dir.join("src/main.rs"), MAIN);
            let lock = std::fs::read_to_string(repo.join("Cargo.lock")).unwrap();
            if !dir.join("Cargo.lock").exists() {
                std::fs::write(dir.join("Cargo.lock"), lock).unwrap();
            }
            let out = Command::new(env!("CARGO"))
                .args(["build", "--release", "--quiet"])
                .current_dir(&dir)
                .env("CARGO_TARGET_DIR", &target)
                .output()
                .expect("run cargo");
            assert!(
                out.status.success(),
                "the user crate does not build:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            target.join("release").join("my-rig")
        })
        .clone()
}

fn write_if_changed(path: &Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).unwrap();
    }
}

/// Run the user's binary: exit code, stdout, stderr.
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(binary())
        .args(args)
        .output()
        .expect("run my-rig");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

#[test]
fn a_users_crate_gets_every_command_for_its_own_train() {
    // models: the user's train, and only it.
    let v = json(&["models", "--json"]);
    let models = v["models"].as_array().unwrap();
    assert_eq!(models.len(), 1);
    assert_eq!(models[0]["name"], "rig");
    assert_eq!(
        nums(
            &models[0]["params"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["default"].clone())
                .collect()
        ),
        [J_M, 0.02, 0.06, J_G, K, C, J_L, C_L]
    );
    let states: Vec<String> = models[0]["variants"][0]["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    // The hand model's order: the gear cluster, the load, the shaft.
    let idx = |name: &str| states.iter().position(|s| s == name).unwrap();
    let (i_cluster, i_load, i_shaft) = (
        states
            .iter()
            .position(|s| s == "speed(motor)" || s == "speed(gear)")
            .unwrap(),
        idx("speed(load)"),
        idx("deflection(s)"),
    );
    // The cluster's speed is its first body's: the motor turns n times the gear.
    let cluster_scale = if states[i_cluster] == "speed(motor)" {
        N_RATIO
    } else {
        1.0
    };

    // simulate: a step of both torques, tight tolerances, to the steady state (30 time
    // constants of the slow pole J_total / c_l).
    let v = json(&[
        "simulate", "rig", "--input", "t_m=1", "--input", "t_l=0.5", "--solver", "stiff", "--rtol",
        "1e-9", "--atol", "1e-12", "--t-end", "12", "--times", "12", "--json",
    ]);
    let s = &v["samples"][0];
    let omega = (N_RATIO * 1.0 + 0.5) / C_L;
    assert!(
        (num(&s["outputs"]["load_speed"]) - omega).abs() < 1e-7,
        "{s}"
    );
    assert!(
        (num(&s["outputs"]["twist"]) - N_RATIO / K).abs() < 1e-9,
        "{s}"
    );
    let x = nums(&s["x"]);
    assert!((x[i_cluster] - omega * cluster_scale).abs() < 1e-6, "{s}");
    assert!((x[i_load] - omega).abs() < 1e-7 && (x[i_shaft] - N_RATIO / K).abs() < 1e-9);

    // linearize: every channel's DC gain against −C A⁻¹ B of the hand model, and the shaft
    // mode against ω₀² = k (1/M + 1/j_l).
    let v = json(&[
        "linearize",
        "rig",
        "--at",
        "1",
        "--input",
        "t_l=0.5",
        "--json",
    ]);
    assert_eq!(v["outputs"], serde_json::json!(["twist", "load_speed"]));
    let (a, b, c) = hand_model();
    let g0 = -(&c * a.clone().lu().solve(&b).unwrap());
    let gains = &v["dc_gains"];
    for i in 0..2 {
        for j in 0..2 {
            let got = num(&gains[i][j]);
            assert!(
                (got - g0[(i, j)]).abs() <= 1e-12 * g0[(i, j)].abs().max(1e-3),
                "channel {i},{j}: {got} vs {}",
                g0[(i, j)]
            );
        }
    }
    // The hand gains in closed form: twist n/k and 0, load speed n/c_l and 1/c_l.
    assert!((g0[(0, 0)] - N_RATIO / K).abs() < 1e-15 && g0[(0, 1)].abs() < 1e-15);
    assert!((g0[(1, 0)] - N_RATIO / C_L).abs() < 1e-14 && (g0[(1, 1)] - 1.0 / C_L).abs() < 1e-14);
    let m = J_G + N_RATIO * N_RATIO * J_M;
    let w0 = (K * (1.0 / m + 1.0 / J_L)).sqrt();
    let modes = v["modal"]["modes"].as_array().unwrap();
    let shaft = modes.iter().map(|md| num(&md["omega"])).fold(0.0, f64::max);
    assert!((shaft - w0).abs() < 1e-9 * w0, "{shaft} vs {w0}");

    // bode: every channel of the state-space route against the hand G(jω).
    let v = json(&[
        "bode",
        "rig",
        "--at",
        "1",
        "--output",
        "twist,load_speed",
        "--all-channels",
        "--from",
        "1",
        "--to",
        "1000",
        "--points",
        "50",
        "--json",
    ]);
    let w = nums(&v["w"]);
    let channels = v["channels"].as_array().unwrap();
    assert_eq!(channels.len(), 4);
    for ch in channels {
        let i = ["twist", "load_speed"]
            .iter()
            .position(|o| ch["output"] == *o)
            .unwrap();
        let j = ["t_m", "t_l"]
            .iter()
            .position(|u| ch["input"] == *u)
            .unwrap();
        let mag = ch["mag_db"].as_array().unwrap();
        for (k, &wk) in w.iter().enumerate() {
            let s = Complex::new(0.0, wk);
            let m = DMatrix::<Complex<f64>>::identity(3, 3) * s - a.map(Complex::from);
            let y = m.lu().solve(&b.map(Complex::from)).unwrap();
            let g = (c.map(Complex::<f64>::from) * y)[(i, j)];
            let db = 20.0 * g.norm().log10();
            assert!(
                (num(&mag[k]) - db).abs() < 1e-9,
                "{} / {} at {wk}: {} vs {db}",
                ch["output"],
                ch["input"],
                mag[k]
            );
        }
    }

    // sweep: the shaft mode over k by the same closed form.
    let v = json(&[
        "sweep", "rig", "--param", "k", "--from", "100", "--to", "1000", "--points", "4", "--at",
        "1", "--json",
    ]);
    for p in v["points"].as_array().unwrap() {
        let k = num(&p["value"]);
        let w0 = (k * (1.0 / m + 1.0 / J_L)).sqrt();
        let und = nums(&p["undamped"]);
        let top = und.iter().copied().fold(0.0, f64::max);
        assert!((top - w0).abs() < 1e-9 * w0, "k = {k}: {top} vs {w0}");
    }

    // Usage errors name the user's binary and train.
    let (code, out, err) = run(&["simulate", "rg"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(
        err.trim_end(),
        "my-rig: unknown model `rg`; did you mean `rig`? (models: rig)"
    );
}
