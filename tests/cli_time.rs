//! `gearbox simulate` with input signals, initial states and an equilibrium start, its
//! `events` and `samples[].outputs`, on every model; bad signals and names are one-line
//! usage errors.

use crate::common::tiltrotor::{R2, R3};
use crate::common::{assert_close, gearbox, json};

#[test]
fn a_clutch_launch_reports_its_lock_and_the_shared_torque() {
    // Constant torques (c_l = 0): the lock at Δω₀/((T_k − T_e)/J_e + (T_k − T_l)/J_l) with
    // the defaults J_e 0.25, J_l 1.2, T_k 120, T_l 15 and T_e = 100, Δω₀ = 150.
    let v = json(&[
        "simulate",
        "clutch_pair",
        "--torque",
        "100",
        "--initial",
        "speed(engine)=150",
        "--set",
        "c_l=0",
        "--solver",
        "dopri5",
        "--rtol",
        "1e-11",
        "--atol",
        "1e-12",
        "--t-end",
        "2",
        "--json",
    ]);
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0]["element"], "clutch");
    assert_eq!(events[0]["kind"], "lock");
    let t_lock = 150.0 / ((120.0 - 100.0) / 0.25 + (120.0 - 15.0) / 1.2);
    assert_close(
        events[0]["t"].as_f64().unwrap(),
        t_lock,
        1e-9,
        1.0,
        "lock time",
    );
    // Every declared output at every sample, by name; after the lock the clutch carries
    // (J_l T_e + J_e T_l)/(J_e + J_l).
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), v["t"].as_array().unwrap().len());
    for s in samples {
        for name in ["engine_speed", "load_speed", "clutch_torque"] {
            assert!(s["outputs"][name].is_number(), "{s}");
        }
    }
    let last = samples.last().unwrap();
    let shared = (1.2 * 100.0 + 0.25 * 15.0) / (0.25 + 1.2);
    assert_close(
        last["outputs"]["clutch_torque"].as_f64().unwrap(),
        shared,
        1e-9,
        shared,
        "torque",
    );
    // Before the lock the clutch slides at its kinetic capacity.
    assert_eq!(samples[1]["outputs"]["clutch_torque"], 120.0);
    // The initial state: the engine at 150, the load at rest.
    assert_eq!(v["initial_state"], serde_json::json!([150.0, 0.0]));
}

#[test]
fn from_equilibrium_stays_there_and_times_sample_every_output() {
    let eq = json(&["linearize", "tiltrotor", "--at", "2", "--json"]);
    let x_eq: Vec<f64> = eq["equilibrium"]["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let v = json(&[
        "simulate",
        "tiltrotor",
        "--torque",
        "2",
        "--from-equilibrium",
        "--t-end",
        "1",
        "--times",
        "0.5,1",
        "--json",
    ]);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 2);
    for s in samples {
        for (xi, ei) in s["x"].as_array().unwrap().iter().zip(&x_eq) {
            assert_close(
                xi.as_f64().unwrap(),
                *ei,
                1e-9,
                ei.abs().max(1e-12),
                "state",
            );
        }
        assert_close(
            s["outputs"]["twist"].as_f64().unwrap(),
            x_eq[1],
            1e-9,
            x_eq[1],
            "twist",
        );
    }
    assert!(v["events"].as_array().unwrap().is_empty());
}

#[test]
fn signals_and_initial_states_run_on_every_model() {
    let models = json(&["models", "--json"]);
    for m in models["models"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let first = m["inputs"][0].as_str().unwrap();
        let input = format!("{first}=step(0.01, 0, 1) + sine(0, 0.5, 20)");
        for variant in m["variants"].as_array().unwrap() {
            let vname = variant["name"].as_str().unwrap();
            let states = variant["states"].as_array().unwrap();
            // A speed by its state name, the rest at rest.
            let initial = format!("{}=0.5", states[0].as_str().unwrap());
            if states.len() > 30 {
                // The lumped shafts of a hundred states and more: a short span, in text
                // (this is a debug build, and their JSON is megabytes).
                let (code, _, err) = gearbox(&[
                    "simulate",
                    name,
                    "--variant",
                    vname,
                    "--input",
                    &input,
                    "--initial",
                    &initial,
                    "--t-end",
                    "0.0002",
                ]);
                assert_eq!(code, 0, "{name}/{vname}: {err}");
                continue;
            }
            let v = json(&[
                "simulate",
                name,
                "--variant",
                vname,
                "--input",
                &input,
                "--initial",
                &initial,
                "--t-end",
                "0.02",
                "--solver",
                "stiff",
                "--json",
            ]);
            assert_eq!(v["initial_state"][0], 0.5, "{name}/{vname}");
            assert!(v["events"].is_array() && v["samples"][0]["outputs"].is_object());
        }
    }
}

#[test]
fn bad_signals_and_names_are_one_line_usage_errors() {
    for (args, says) in [
        (
            vec!["simulate", "tiltrotor", "--input", "tm=ramp(0, 1, 2)"],
            "ramp takes 4 arguments",
        ),
        (
            vec!["simulate", "tiltrotor", "--input", "tq=3"],
            "has no input `tq`",
        ),
        (
            vec!["simulate", "tiltrotor", "--torque", "1", "--input", "tm=2"],
            "set by --torque",
        ),
        (
            vec!["simulate", "tiltrotor", "--initial", "speed(gear9)=1"],
            "`speed(gear9)` is not a state",
        ),
        (
            vec!["simulate", "tiltrotor", "--initial", "speed(input)=fast"],
            "is not a number",
        ),
        (
            vec![
                "simulate",
                "tiltrotor",
                "--initial",
                "speed(gear2)=1",
                "--initial",
                "speed(gear3)=1",
            ],
            "contradict",
        ),
        (
            vec![
                "linearize",
                "tiltrotor",
                "--at",
                "1",
                "--input",
                "tm=sine(0, 1, 2)",
            ],
            "",
        ),
    ] {
        let (code, out, err) = gearbox(&args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    // The grammar of SIGNAL is in the help.
    let (code, out, _) = gearbox(&["simulate", "--help"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("ramp(start, end, from, to)") && out.contains("table:"),
        "{out}"
    );
}

#[test]
fn speeds_of_any_body_map_onto_their_block() {
    // Gear 2 of the rigid tiltrotor turns at (r3/r2) times gear 3's speed, the state.
    let v = json(&[
        "simulate",
        "tiltrotor",
        "--initial",
        "speed(gear2)=1",
        "--t-end",
        "0.01",
        "--json",
    ]);
    assert_close(
        v["initial_state"][2].as_f64().unwrap(),
        R2 / R3,
        1e-15,
        1.0,
        "speed(gear3)",
    );
    // A tyre deflection of the locked driveline, which closes a loop.
    let v = json(&[
        "simulate",
        "driveline",
        "--variant",
        "locked",
        "--initial",
        "deflection(tyre_r)=0.01",
        "--t-end",
        "0.01",
        "--solver",
        "stiff",
        "--json",
    ]);
    let x: Vec<f64> = v["initial_state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    // tyre_r = half_l − half_r + tyre_l (states 9, 10, 11 of 11).
    assert_close(x[8] - x[9] + x[10], 0.01, 1e-14, 0.01, "tyre_r");
}
