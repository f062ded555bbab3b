//! The MSL Rotational examples against their reference trajectories (read from
//! `GEARBOX_MSL_DIR`, default `../shared/msl`; skipped with a note without them), and the
//! column conventions of `gearbox::conformance` on small cases.

use std::path::PathBuf;

use gearbox::conformance::{
    Column, ConformanceError, EXAMPLES, Side, default_msl_dir, run_all, sample_rows, tabulate,
};
use gearbox::nalgebra::SVector;
use gearbox::tube::{Table, format_results};
use gearbox::{Dopri5Options, Method, ParamSet, Signal, SimOptions, simulate};

use crate::common::{assert_close, gearbox, temp_dir};

fn msl_dir() -> Option<PathBuf> {
    let dir = default_msl_dir();
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "note: skipped: no MSL references at {} (set GEARBOX_MSL_DIR)",
            dir.display()
        );
        None
    }
}

fn tight() -> SimOptions {
    SimOptions {
        method: Method::Dopri5(Dopri5Options::with_tolerances(1e-11, 1e-13)),
        ..SimOptions::default()
    }
}

#[test]
fn every_msl_example_stays_inside_the_tube() {
    let Some(dir) = msl_dir() else { return };
    let reports = run_all(&dir);
    assert_eq!(reports.len(), EXAMPLES.len());
    let mut failed = Vec::new();
    for r in &reports {
        if let Some(e) = &r.error {
            failed.push(format!("{}: {e}", r.name));
            continue;
        }
        assert!(!r.results.is_empty(), "{}: nothing compared", r.name);
        if !r.passed() {
            failed.push(format!("{}:\n{}", r.name, format_results(&r.results)));
        }
        // Our table has exactly the reference's columns, in its order.
        let reference = Table::read_csv(dir.join(format!("{}.csv", r.name))).unwrap();
        let ours = r.table.as_ref().unwrap();
        assert_eq!(ours.names, reference.names, "{}", r.name);
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn the_written_tables_pass_tube_compare_py() {
    let Some(dir) = msl_dir() else { return };
    let script = dir.join("tube_compare.py");
    let python = std::process::Command::new("python3")
        .arg("--version")
        .output();
    if !script.is_file() || python.is_err() {
        eprintln!("note: skipped: no python3 or no tube_compare.py");
        return;
    }
    let out = temp_dir("conformance");
    for r in run_all(&dir) {
        let ours = out.join(format!("{}.csv", r.name));
        std::fs::write(&ours, r.table.as_ref().unwrap().to_csv_string()).unwrap();
        let example = EXAMPLES.iter().find(|e| e.name == r.name).unwrap();
        let mut cmd = std::process::Command::new("python3");
        cmd.arg(&script)
            .arg(dir.join(format!("{}.csv", r.name)))
            .arg(&ours);
        if let Some(signals) = example.compared {
            cmd.arg("--signals").arg(signals.join(","));
        }
        let run = cmd.output().unwrap();
        let text = String::from_utf8_lossy(&run.stdout);
        assert!(run.status.success(), "{}:\n{text}", r.name);
        // The script's closing line agrees with ours.
        let last = text.lines().last().unwrap_or_default();
        assert_eq!(last, format!("{} passed, 0 failed", r.results.len()));
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn every_example_runs_on_its_own_grid_without_the_reference() {
    for e in EXAMPLES {
        let grid = e.grid();
        assert_eq!(grid.len(), (e.stop / e.interval).round() as usize + 1);
        assert_close(*grid.last().unwrap(), e.stop, 1e-12, 1.0, e.name);
        let t = (e.run)(&grid).unwrap_or_else(|err| panic!("{}: {err}", e.name));
        assert_eq!(t.names[0], "time");
        // The grid, plus two rows at each event of ours.
        assert!(t.time().len() >= grid.len(), "{}", e.name);
        assert!(t.time().windows(2).all(|w| w[0] <= w[1]), "{}", e.name);
        assert_eq!(EXAMPLES.iter().filter(|o| o.name == e.name).count(), 1);
    }
}

#[test]
fn rows_are_the_reference_times_with_both_sides_of_every_event() {
    // A reference event at 0.25 (repeated) and a final time repeated; our events at 0.25
    // (the same instant) and 0.6.
    let reference = [0.0, 0.25, 0.25, 0.5, 1.0, 1.0];
    let rows = sample_rows(&reference, &[0.25, 0.6]);
    use Side::{After, Before};
    assert_eq!(
        rows,
        [
            (0.0, After),
            (0.25, Before),
            (0.25, After),
            (0.5, After),
            (0.6, Before),
            (0.6, After),
            (1.0, Before),
            (1.0, After),
        ]
    );
}

gearbox::gear_train! {
    /// Two discs joined by a clutch declared from the first to the second, and a brake on
    /// the second.
    pub train pair {
        param j_a = 0.5;
        param j_b = 2.0;
        param t_k = 3.0;
        param t_s = 4.0;
        param t_brake = 30.0;
        param s_brake = 40.0;
        input t_a;
        input f_brake;
        body disc_a { inertia: j_a }
        body disc_b { inertia: j_b }
        clutch clutch: disc_a -> disc_b { kinetic: t_k, static: t_s }
        brake brake: disc_b { kinetic: t_brake * f_brake, static: s_brake * f_brake }
        torque t_a -> disc_a;
    }
}

#[test]
fn relative_quantities_and_modes_follow_modelica_flange_b_minus_flange_a() {
    use pair::Default as Pair;
    let p = pair::Params::default();
    let v = p.values();
    // disc_b turns faster, no torque, brake off: the clutch (slip = w_a − w_b < 0) slides
    // backward in our terms; Modelica's clutch from flange_a = disc_a to flange_b = disc_b
    // has w_rel = w_b − w_a > 0, forward sliding, mode +1.
    let (wa, wb) = (1.0, 5.0);
    let signals = [Signal::Constant(0.0), Signal::Constant(0.0)];
    let traj = simulate(
        &Pair,
        &v,
        &signals,
        0.0,
        0.1,
        SVector::from([wa, wb]),
        &tight(),
    )
    .unwrap();
    assert!(traj.events.is_empty(), "{:?}", traj.events);
    let columns = [
        (
            "clutch.phi_rel",
            Column::Angle(&[(1.0, "speed(disc_b)"), (-1.0, "speed(disc_a)")], 0.0),
        ),
        (
            "clutch.w_rel",
            Column::Linear(&[(1.0, "speed(disc_b)"), (-1.0, "speed(disc_a)")]),
        ),
        (
            "clutch.mode",
            Column::Mode {
                element: "clutch",
                sign: -1.0,
            },
        ),
        (
            "brake.mode",
            Column::Mode {
                element: "brake",
                sign: 1.0,
            },
        ),
    ];
    let times = [0.0, 0.05, 0.1];
    let t = tabulate(&Pair, &v, &traj, &times, &columns).unwrap();
    assert_eq!(
        t.names,
        [
            "time",
            "clutch.phi_rel",
            "clutch.w_rel",
            "clutch.mode",
            "brake.mode"
        ]
    );
    assert_eq!(t.time(), times);
    // Sliding with T_k: w_rel(t) = Δw − T_k (1/J_a + 1/J_b) t, phi_rel its integral.
    let rate = p.t_k * (1.0 / p.j_a + 1.0 / p.j_b);
    for (k, &tk) in times.iter().enumerate() {
        let w_rel = (wb - wa) - rate * tk;
        let phi_rel = (wb - wa) * tk - 0.5 * rate * tk * tk;
        assert_close(t.columns[2][k], w_rel, 1e-10, 1.0, "w_rel");
        assert_close(t.columns[1][k], phi_rel, 1e-10, 1.0, "phi_rel");
        assert_eq!(t.columns[3][k], 1.0, "clutch mode");
        assert_eq!(t.columns[4][k], 2.0, "a brake without capacity is free");
    }
    // A quantity the train does not have is an error naming the column.
    let bad = [("x", Column::Linear(&[(1.0, "speed(disc_c)")]))];
    let err = tabulate(&Pair, &v, &traj, &times, &bad).unwrap_err();
    assert!(
        matches!(&err, ConformanceError::Column { column, .. } if column == "x"),
        "{err}"
    );
}

#[test]
fn start_flags_mark_the_row_after_a_breakaway_and_modes_switch_there() {
    use pair::Default as Pair;
    let p = pair::Params::default();
    let v = p.values();
    // Both discs at rest with the brake applied; a torque on disc_a ramping to 2 T_s over
    // 1 s: the clutch breaks away at t* = 0.5 s and disc_a slides ahead (our slip > 0,
    // Modelica's w_rel = w_b − w_a < 0: backward), the brake holding disc_b.
    let ramp = Signal::Ramp {
        start: 0.0,
        end: 1.0,
        from: 0.0,
        to: 2.0 * p.t_s,
    };
    let traj = simulate(
        &Pair,
        &v,
        &[ramp, Signal::Constant(1.0)],
        0.0,
        1.0,
        SVector::zeros(),
        &tight(),
    )
    .unwrap();
    assert_eq!(traj.events.len(), 1, "{:?}", traj.events);
    let t_b = traj.events[0].t;
    assert_close(t_b, 0.5, 1e-10, 1.0, "breakaway");
    let columns = [
        (
            "clutch.mode",
            Column::Mode {
                element: "clutch",
                sign: -1.0,
            },
        ),
        (
            "clutch.startBackward",
            Column::Start {
                element: "clutch",
                forward: false,
                sign: -1.0,
            },
        ),
        (
            "clutch.startForward",
            Column::Start {
                element: "clutch",
                forward: true,
                sign: -1.0,
            },
        ),
        (
            "assembly.mode",
            Column::GroupMode {
                elements: &["clutch", "brake"],
                sign: -1.0,
            },
        ),
    ];
    let t = tabulate(&Pair, &v, &traj, &[0.0, 0.25, 0.75, 1.0], &columns).unwrap();
    // Rows 0, 0.25, t_b before, t_b after, 0.75, 1.
    assert_eq!(t.time(), [0.0, 0.25, t_b, t_b, 0.75, 1.0]);
    assert_eq!(t.columns[1], [0.0, 0.0, 0.0, -1.0, -1.0, -1.0]);
    assert_eq!(t.columns[2], [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(t.columns[3], [0.0; 6]);
    // The brake holds disc_b all along, so the assembly counts as stuck.
    assert_eq!(t.columns[4], [0.0; 6]);
}

gearbox::gear_train! {
    /// A disc on a shaft to a second disc.
    pub train twist {
        param j_a = 1.0;
        param j_b = 3.0;
        param k = 50.0;
        input t;
        body a { inertia: j_a }
        body b { inertia: j_b }
        shaft s: a -> b { stiffness: k }
        torque t -> a;
    }
}

#[test]
fn a_shaft_phi_rel_is_minus_its_deflection_and_angles_integrate_the_speeds() {
    use twist::Default as Twist;
    let v = twist::Params::default().values();
    let signals = [Signal::Sine {
        offset: 1.0,
        amplitude: 2.0,
        frequency: 3.0,
        phase: 0.0,
        start: 0.0,
    }];
    let d0 = 0.02;
    let traj = simulate(
        &Twist,
        &v,
        &signals,
        0.0,
        2.0,
        SVector::from([0.5, 0.0, d0]),
        &tight(),
    )
    .unwrap();
    let columns = [
        // Modelica's spring from a (flange_a) to b: phi_rel = phi_b − phi_a = −(θa − θb).
        ("s.phi_rel", Column::Linear(&[(-1.0, "deflection(s)")])),
        // The same from the speeds: φ_b(0) − φ_a(0) = −d0.
        (
            "s.phi_rel_integrated",
            Column::Angle(&[(1.0, "speed(b)"), (-1.0, "speed(a)")], -d0),
        ),
        ("a.phi", Column::Angle(&[(1.0, "speed(a)")], 0.3)),
    ];
    let times: Vec<f64> = (0..=40).map(|k| 0.05 * k as f64).collect();
    let t = tabulate(&Twist, &v, &traj, &times, &columns).unwrap();
    for k in 0..times.len() {
        assert_close(t.columns[1][k], t.columns[2][k], 1e-9, 1.0, "phi_rel");
    }
    assert_eq!(t.columns[3][0], 0.3, "an angle starts at its start value");
}

#[test]
fn the_conformance_command_reports_writes_and_rejects_a_missing_directory() {
    let (code, _, err) = gearbox(&["conformance", "--msl", "/nonexistent/msl"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.starts_with("gearbox: no MSL reference directory"),
        "{err}"
    );
    let Some(dir) = msl_dir() else { return };
    let dir = dir.to_string_lossy().into_owned();
    let (code, _, err) = gearbox(&["conformance", "--msl", &dir, "--example", "Nope"]);
    assert_eq!(code, 2, "{err}");
    let out = temp_dir("conformance-cli");
    let out_s = out.to_string_lossy().into_owned();
    let args = [
        "conformance",
        "--msl",
        &dir,
        "--example",
        "First",
        "--out",
        &out_s,
    ];
    let (code, text, err) = gearbox(&args);
    assert_eq!(code, 0, "{text}{err}");
    assert!(text.starts_with("First: passed"), "{text}");
    assert!(text.contains("damper.w_rel"), "{text}");
    let written = Table::read_csv(out.join("First.csv")).unwrap();
    assert_eq!(written.names[1], "damper.phi_rel");
    let (code, json, err) = gearbox(&[
        "conformance",
        "--msl",
        &dir,
        "--example",
        "Backlash",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["examples"][0]["name"], "Backlash");
    assert_eq!(v["examples"][0]["signals"].as_array().unwrap().len(), 4);
    assert_eq!(v["passed"], true);
    let _ = std::fs::remove_dir_all(&out);
}

// Engine cases the MSL examples exposed, on small trains.

gearbox::gear_train! {
    /// A disc held by two brakes, driven by a torque; a clutch to a second disc whose
    /// normal force is an input.
    pub train held {
        param j = 0.5;
        param j2 = 1.0;
        param s1 = 10.0;
        param s2 = 30.0;
        param t_c = 5.0;
        input t;
        input f;
        body disc { inertia: j }
        body other { inertia: j2 }
        brake brake1: disc { kinetic: s1 }
        brake brake2: disc { kinetic: s2 }
        clutch clutch: disc -> other { kinetic: t_c * f }
        torque t -> disc;
    }
}

#[test]
fn two_brakes_on_one_disc_hold_together_up_to_their_sum() {
    use gearbox::{EventKind, Phase};
    use held::Default as Held;
    let p = held::Params::default();
    let v = p.values();
    // A torque ramping to 2 (s1 + s2) over 1 s, the clutch free: each brake alone holds
    // less than half of what the pair holds, the disc starts to turn at t = 0.5 s.
    let ramp = Signal::Ramp {
        start: 0.0,
        end: 1.0,
        from: 0.0,
        to: 2.0 * (p.s1 + p.s2),
    };
    let traj = simulate(
        &Held,
        &v,
        &[ramp, Signal::Constant(0.0)],
        0.0,
        1.0,
        SVector::zeros(),
        &tight(),
    )
    .unwrap();
    let moving: Vec<f64> = traj
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Breakaway)
        .filter(|e| {
            let m = traj.sample(e.t).unwrap().1;
            m.phase(0) != Phase::Stuck && m.phase(1) != Phase::Stuck
        })
        .map(|e| e.t)
        .collect();
    assert_eq!(moving.len(), 1, "{:?}", traj.events);
    assert_close(moving[0], 0.5, 1e-10, 1.0, "breakaway of the pair");
    for (t, x) in traj.t.iter().zip(&traj.x) {
        if *t <= moving[0] {
            assert!(x[0].abs() < 1e-12, "turning at t = {t}: {}", x[0]);
        }
    }
    // Sliding after: J ω̇ = T(t) − s1 − s2, T = 2 (s1 + s2) t.
    let s = p.s1 + p.s2;
    let exact = (s * (1.0 - 0.25) - s * 0.5) / p.j;
    assert_close(
        traj.x.last().unwrap()[0],
        exact,
        1e-8,
        exact,
        "speed at 1 s",
    );
}

#[test]
fn a_clutch_disengages_when_its_normal_force_falls_through_zero_and_engages_slipping() {
    use gearbox::{EventKind, Phase};
    use held::Default as Held;
    let v = held::Params::default().values();
    // The other disc spins at 50 rad/s, the brakes hold the disc at rest; the clutch's
    // normal force is a cosine, positive until t = 0.25, plus a step that engages it
    // again at 0.6 while the discs still slip.
    let f = Signal::Sum(vec![
        Signal::Sine {
            offset: 0.0,
            amplitude: 1.0,
            frequency: 1.0,
            phase: std::f64::consts::FRAC_PI_2,
            start: 0.0,
        },
        Signal::Step {
            time: 0.6,
            before: 0.0,
            after: 2.0,
        },
    ]);
    let traj = simulate(
        &Held,
        &v,
        &[Signal::Constant(0.0), f],
        0.0,
        0.7,
        SVector::from([0.0, 50.0]),
        &tight(),
    )
    .unwrap();
    let clutch: Vec<_> = traj.events.iter().filter(|e| e.name == "clutch").collect();
    assert!(clutch.len() >= 2, "{:?}", traj.events);
    assert_eq!(
        (clutch[0].kind, clutch[0].to),
        (EventKind::Disengage, Phase::Free)
    );
    assert_close(clutch[0].t, 0.25, 1e-10, 1.0, "disengage");
    assert_eq!(clutch[1].kind, EventKind::Engage);
    assert_close(clutch[1].t, 0.6, 1e-10, 1.0, "engage");
}

#[test]
fn integral_at_agrees_with_the_integral_at_the_output_times() {
    use twist::Default as Twist;
    let v = twist::Params::default().values();
    let traj = simulate(
        &Twist,
        &v,
        &[Signal::Step {
            time: 0.3,
            before: 1.0,
            after: -2.0,
        }],
        0.0,
        1.0,
        SVector::from([0.5, 0.0, 0.0]),
        &tight(),
    )
    .unwrap();
    assert_eq!(traj.integral_at(0, &traj.t), traj.integral(0));
    // ∫ (ω_a − ω_b) dt is the deflection's change.
    let ends = [0.0, 0.3, 0.77, 1.0];
    let (a, b) = (traj.integral_at(0, &ends), traj.integral_at(1, &ends));
    for (k, &t) in ends.iter().enumerate() {
        let d = traj.sample(t).unwrap().0[2];
        assert_close(a[k] - b[k], d, 1e-9, 1.0, "deflection from the speeds");
    }
}
