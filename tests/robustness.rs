//! Bad and extreme input never panics, hangs or loses a file: a generated barrage of
//! argument sets against the binary, and interrupted writes.

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::common::cli::command;
use crate::common::{Rng, temp_dir};

/// Bound on any single invocation (the slowest valid ones take well under a second).
const BOUND: Duration = Duration::from_secs(20);

struct Outcome {
    code: i32,
    stderr: String,
    elapsed: Duration,
}

fn run(dir: &Path, args: &[String]) -> Outcome {
    let start = Instant::now();
    let mut child = command()
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut stderr)
                .unwrap();
            return Outcome {
                code: status.code().unwrap_or(-1),
                stderr,
                elapsed: start.elapsed(),
            };
        }
        if start.elapsed() > BOUND {
            let _ = child.kill();
            panic!("{args:?} did not finish within {BOUND:?}");
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

const JUNK: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "-1",
    "abc",
    "",
    "1,2",
    "0x10",
    "1e",
    "--",
    "9999999999999999999999",
    "½",
];
const MODELS: &[&str] = &[
    "tiltrotor",
    "oscillator",
    "two_stage",
    "helicopter",
    "",
    "TILTROTOR",
];
const VARIANTS: &[&str] = &[
    "rigid",
    "compliant",
    "slip",
    "default",
    "stiff",
    "",
    "RIGID",
];
const PARAMS: &[&str] = &[
    "j1", "j2", "j3", "k1", "b1", "r2", "r3", "c3", "beta", "k_mesh", "c_mesh", "k", "j", "c",
    "zz", "",
];
const SOLVERS: &[&str] = &["ode45", "dopri5", "stiff", "rodas", "euler", ""];
const OUTPUTS: &[&str] = &["twist", "output_speed", "angle", "nope"];

fn pick<'a>(rng: &mut Rng, xs: &[&'a str]) -> &'a str {
    xs[(rng.next_u64() % xs.len() as u64) as usize]
}

fn number(rng: &mut Rng) -> String {
    match rng.next_u64() % 4 {
        0 => pick(rng, JUNK).to_string(),
        1 => format!("{}", rng.uniform(-100.0, 100.0)),
        2 => format!("{:e}", 10f64.powf(rng.uniform(-12.0, 15.0))),
        _ => format!("{}", (rng.next_u64() % 50) as f64),
    }
}

/// One generated argument set: a command with random, often wrong, flags.
fn arguments(rng: &mut Rng) -> Vec<String> {
    let mut a: Vec<String> = Vec::new();
    let cmd = pick(
        rng,
        &[
            "models",
            "equations",
            "simulate",
            "linearize",
            "sensitivity",
            "bode",
            "sweep",
            "report",
            "frobnicate",
            "",
            "--help",
            "--version",
        ],
    );
    a.push(cmd.to_string());
    if matches!(
        cmd,
        "equations" | "simulate" | "linearize" | "sensitivity" | "bode" | "sweep"
    ) {
        a.push(pick(rng, MODELS).to_string());
    }
    let n_flags = rng.next_u64() % 6;
    for _ in 0..n_flags {
        match rng.next_u64() % 14 {
            0 => a.extend(["--variant".into(), pick(rng, VARIANTS).into()]),
            1 | 2 => a.extend([
                "--set".into(),
                format!("{}={}", pick(rng, PARAMS), number(rng)),
            ]),
            3 => a.extend(["--torque".into(), number(rng)]),
            4 => a.extend(["--at".into(), number(rng)]),
            5 => a.extend(["--solver".into(), pick(rng, SOLVERS).into()]),
            6 => a.extend(["--t-end".into(), number(rng)]),
            7 => a.extend(["--rtol".into(), number(rng)]),
            8 => a.extend(["--output".into(), pick(rng, OUTPUTS).into()]),
            9 => a.push("--json".into()),
            10 => a.extend(["--times".into(), format!("{},{}", number(rng), number(rng))]),
            11 => a.extend([
                "--param".into(),
                pick(rng, PARAMS).into(),
                "--from".into(),
                number(rng),
                "--to".into(),
                number(rng),
                "--points".into(),
                format!("{}", rng.next_u64() % 60),
            ]),
            12 => a.push(format!("--{}", pick(rng, &["bogus", "jsn", "set", "out"]))),
            _ => a.push(number(rng)),
        }
    }
    a
}

/// The cases the issue names, always included.
fn named_cases() -> Vec<Vec<String>> {
    let v = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    vec![
        v(&[
            "simulate",
            "tiltrotor",
            "--variant",
            "compliant",
            "--torque",
            "30",
            "--set",
            "k_mesh=1e15",
        ]),
        v(&[
            "simulate",
            "tiltrotor",
            "--variant",
            "compliant",
            "--torque",
            "30",
            "--set",
            "k_mesh=1e15",
            "--solver",
            "dopri5",
        ]),
        v(&["simulate", "tiltrotor", "--torque", "2", "--t-end", "1e7"]),
        v(&[
            "simulate",
            "tiltrotor",
            "--torque",
            "2",
            "--t-end",
            "1e7",
            "--solver",
            "stiff",
        ]),
        v(&["simulate", "tiltrotor", "--torque", "2", "--set", "j1=-2"]),
        v(&["simulate", "tiltrotor", "--torque", "2", "--set", "j1=0"]),
        v(&["simulate", "tiltrotor", "--torque", "NaN"]),
        v(&["simulate", "tiltrotor", "--torque", "1e308"]),
        v(&["linearize", "tiltrotor", "--at", "1e308"]),
        v(&["linearize", "tiltrotor", "--at", "1", "--set", "k1=inf"]),
        v(&["simulate", "oscillator", "--torque", "1", "--t-end", "1e7"]),
        v(&["report", "--set", "r2=0"]),
        v(&["report", "--set", "beta=1e308"]),
        v(&["equations", "tiltrotor", "--variant", "slip", "--json"]),
        v(&[
            "simulate",
            "two_stage",
            "--torque",
            "1e6",
            "--solver",
            "stiff",
        ]),
        v(&[
            "campbell",
            "planetary",
            "--speed-of",
            "sun",
            "--range",
            "1e-300..1e300",
        ]),
        v(&[
            "campbell",
            "tiltrotor",
            "--speed-of",
            "gear3",
            "--range",
            "NaN..5",
        ]),
        v(&[
            "campbell",
            "oscillator",
            "--speed-of",
            "rotor",
            "--range",
            "1..100",
        ]),
        v(&[
            "dte",
            "spur_pair",
            "--mesh",
            "mesh",
            "--speeds",
            "1e3..1e12",
            "--points",
            "5",
            "--at",
            "10",
        ]),
        v(&[
            "dte",
            "spur_pair",
            "--mesh",
            "mesh",
            "--speeds",
            "10..20",
            "--at",
            "1e300",
        ]),
        v(&[
            "dte",
            "spur_pair",
            "--mesh",
            "mesh",
            "--speeds",
            "20000..30000",
            "--at",
            "1",
            "--set",
            "c_m=0",
            "--points",
            "3",
        ]),
        v(&["periodic", "spur_pair", "--input", "t_p=1e300"]),
        v(&[
            "periodic",
            "tiltrotor",
            "--input",
            "tm=sine(0, 1, 3)",
            "--period",
            "1e-300",
        ]),
        v(&["periodic", "clutch_pair", "--period", "1"]),
        v(&[
            "spectrum",
            "oscillator",
            "--input",
            "torque=sine(0, 1, 3)",
            "--points",
            "1024",
            "--t-end",
            "1e-9",
        ]),
    ]
}

#[test]
fn two_hundred_bad_or_extreme_argument_sets() {
    let dir = temp_dir("robust-fuzz");
    let mut rng = Rng::new(2026);
    let mut cases = named_cases();
    while cases.len() < 240 {
        cases.push(arguments(&mut rng));
    }
    let mut codes = [0usize; 3];
    for args in &cases {
        let o = run(&dir, args);
        assert!(
            !o.stderr.contains("panicked"),
            "{args:?} panicked: {}",
            o.stderr
        );
        assert!(
            matches!(o.code, 0..=2),
            "{args:?}: exit code {} ({})",
            o.code,
            o.stderr
        );
        codes[o.code as usize] += 1;
        let help = args
            .iter()
            .any(|a| a == "--help" || a == "--version" || a.is_empty() && args.len() == 1);
        if o.code != 0 && !help {
            assert_eq!(
                o.stderr.trim_end().lines().count(),
                1,
                "{args:?}: stderr is not one line:\n{}",
                o.stderr
            );
            // A message says what is wrong, not only that something is: never clap's first
            // line cut before the list it introduces.
            let line = o.stderr.trim_end();
            assert!(
                !line.ends_with(':') && line.len() > "gearbox: ".len() + 10,
                "{args:?}: a message that does not name the problem: {line:?}"
            );
        }
        assert!(o.elapsed < BOUND, "{args:?} took {:?}", o.elapsed);
    }
    // The barrage exercises all three outcomes.
    assert!(codes.iter().all(|&c| c > 0), "exit codes 0/1/2: {codes:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failed_write_leaves_the_previous_file_intact() {
    let dir = temp_dir("robust-fail");
    let csv = dir.join("run.csv");
    let good = command()
        .args(["simulate", "oscillator", "--torque", "1", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(good.status.success());
    let before = std::fs::read(&csv).unwrap();
    // Now a different run whose write fails halfway.
    let bad = command()
        .args(["simulate", "tiltrotor", "--torque", "2", "--csv"])
        .arg(&csv)
        .env("GEARBOX_FAULT_WRITE", "fail")
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("run.csv"), "{err}");
    assert_eq!(
        std::fs::read(&csv).unwrap(),
        before,
        "the previous file is intact"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "no temporary file left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_killed_mid_write_leaves_the_previous_file_intact() {
    let dir = temp_dir("robust-kill");
    let out = dir.join("report");
    let good = command()
        .args(["report", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert!(good.status.success());
    let md = out.join("report.md");
    let before = std::fs::read(&md).unwrap();
    let fig = std::fs::read(out.join("figure4.svg")).unwrap();
    // Stall every write halfway, then kill the process while it is stalled.
    let mut child = command()
        .args(["report", "--set", "k1=2500", "--out"])
        .arg(&out)
        .env("GEARBOX_FAULT_WRITE", "stall")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let tmp_seen = loop {
        let tmp = std::fs::read_dir(&out)
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"));
        if tmp || start.elapsed() > Duration::from_secs(20) {
            break tmp;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(tmp_seen, "the run reached its first write");
    assert_eq!(
        std::fs::read(out.join("figure4.svg")).unwrap(),
        fig,
        "figure intact"
    );
    assert_eq!(std::fs::read(&md).unwrap(), before, "report.md intact");
    let _ = std::fs::remove_dir_all(&dir);
}
