//! The tiltrotor drive study against closed forms and symmetry: the trims by the torque
//! balance of each side (a freewheel passes what its engine's governor applies less the
//! engine's drag; a gearbox side passes its rotor's torque reflected by the overall ratio N
//! and the interconnect's reflected by its speed ratio), the engine-out run by its end state,
//! its freewheel event and its energy balance. No expected value is the program's output.

use gearbox::drive_study::{self, Setup};
use gearbox::models::tiltrotor_drive::{Params, Rigid};

fn hover() -> (Params, Setup, f64, f64) {
    let s = Setup::default();
    let w = s.hover_rpm * std::f64::consts::TAU / 60.0;
    let cq = s.hover_power / (w * w * w);
    (
        drive_study::with_reference(&Params::default(), [cq, cq], w),
        s,
        w,
        cq,
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn symmetric_trim_carries_no_interconnect_torque_and_the_engines_share_the_load() {
    let (p, _, w, cq) = hover();
    let (n, _) = drive_study::ratios(&p);
    let t = drive_study::trim(&Rigid, &p, [cq, cq], w).unwrap();
    let q = t.rotor_torque[0] + t.rotor_torque[1];
    assert!(
        t.interconnect_torque.abs() < 1e-9 * q / n,
        "{}",
        t.interconnect_torque
    );
    // The reference was set for the governed speed: the rotors turn at it.
    assert!(rel(t.rotor_rpm[0], 412.0) < 1e-9 && rel(t.rotor_rpm[1], 412.0) < 1e-9);
    for side in 0..2 {
        // Each freewheel passes half the total rotor torque reflected; the governor adds
        // the engine's drag c_e·ω_e; the mast carries its rotor's torque.
        assert!(rel(t.freewheel_torque[side], q / (2.0 * n)) < 1e-9, "{t:?}");
        let drag = p.c_e * t.engine_speed[side];
        assert!(rel(t.engine_torque[side], q / (2.0 * n) + drag) < 1e-9);
        assert!(rel(t.mast_torque[side], t.rotor_torque[side]) < 1e-9);
        // Q = cq·Ω² at Ω = the engine speed over N.
        let om = t.engine_speed[side] / n;
        assert!(rel(t.rotor_torque[side], cq * om * om) < 1e-12);
    }
}

#[test]
fn the_asymmetric_load_is_balanced_by_half_its_difference_reflected_to_the_shaft() {
    let (p, s, w, cq) = hover();
    let (n, ic) = drive_study::ratios(&p);
    let cq2 = [cq * (1.0 + s.asymmetry), cq];
    let t = drive_study::trim(&Rigid, &p, cq2, w).unwrap();
    // Equal droops: equal engine torques; the left side, τ − c_e·ω = Q_l/N + ic·T, and the
    // right, τ − c_e·ω = Q_r/N − ic·T, give T = (Q_r − Q_l)/(2·N·ic).
    assert!(rel(t.engine_torque[0], t.engine_torque[1]) < 1e-9);
    let want = (t.rotor_torque[1] - t.rotor_torque[0]) / (2.0 * n * ic);
    assert!(want < 0.0, "the heavier left rotor draws from the right");
    assert!(
        rel(t.interconnect_torque, want) < 1e-8,
        "{} vs {want}",
        t.interconnect_torque
    );
    assert!(
        rel(
            t.freewheel_torque[0] + t.freewheel_torque[1],
            (t.rotor_torque[0] + t.rotor_torque[1]) / n
        ) < 1e-9
    );
}

#[test]
fn engine_out_the_survivor_carries_the_whole_load_and_the_freewheel_overruns() {
    let (p, s, w, cq) = hover();
    let (n, _) = drive_study::ratios(&p);
    let t0 = drive_study::trim(&Rigid, &p, [cq, cq], w).unwrap();
    let o = drive_study::engine_out(&Rigid, &p, &t0, &s).unwrap();
    let last = o.samples[o.samples.len() - 1];
    // At the end (steady): the right engine's torque less its drag is both rotors' load
    // reflected, Σ cq·Ω²/N at the final rotor speeds.
    let om = |rpm: f64| rpm * std::f64::consts::TAU / 60.0;
    let load = cq * (om(last[1]).powi(2) + om(last[2]).powi(2)) / n;
    let drag = p.c_e * last[4];
    assert!(
        rel(last[6] - drag, load) < 1e-4,
        "{} vs {load}",
        last[6] - drag
    );
    // With droop D the survivor settles at n_ref − D·τ.
    assert!(rel(last[4], p.n_ref - p.droop * last[6]) < 1e-4);
    // The failed engine gives nothing.
    assert!(last[5].abs() < 1e-9);
    // The left freewheel releases once, while the failure ramps; at its event the engine
    // and the driven side turn together, after it the engine is slower.
    let fw: Vec<_> = o.events.iter().filter(|e| e.element == "fw_l").collect();
    assert!(!fw.is_empty(), "{:?}", o.events);
    let e = fw[0];
    assert!(
        e.t > s.fail_at && e.t < s.fail_at + s.fail_time + 1.0,
        "{}",
        e.t
    );
    assert!(
        (e.engine_speed - e.input_speed).abs() < 1e-6 * e.input_speed,
        "{e:?}"
    );
    let after = o.samples.iter().find(|r| r[0] > e.t + 0.1).unwrap();
    assert!(
        after[3] < after[8],
        "engine {} driven {}",
        after[3],
        after[8]
    );
    // The right freewheel stays locked: no event of its own.
    assert!(o.events.iter().all(|e| e.element != "fw_r"));
    // The rotors droop and recover: a minimum below the start, the end above the minimum.
    assert!(o.min_rpm < o.initial_rpm && o.final_rpm > o.min_rpm);
}

#[test]
fn energy_balances_across_the_engine_out_transient() {
    // E(t_end) − E(0) = ∫ P_in − ∫ P_diss, P_in the governors' τ·Ω (Simpson on the dense
    // output, 6000 intervals).
    let (p, s, w, cq) = hover();
    let t0 = drive_study::trim(&Rigid, &p, [cq, cq], w).unwrap();
    let o = drive_study::engine_out(&Rigid, &p, &t0, &s).unwrap();
    let net = o.input_energy - o.dissipated_energy;
    let err = (o.energy_change - net).abs();
    assert!(
        err <= 1e-5 * o.input_energy,
        "ΔE {} vs {net} (∫P_in {})",
        o.energy_change,
        o.input_energy
    );
    assert!(o.input_energy > 0.0 && o.dissipated_energy > 0.0);
}

#[test]
fn the_study_command_prints_its_json_and_rejects_other_models() {
    let out = crate::common::cli::command()
        .args(["study", "tiltrotor_drive", "--json", "--no-figures"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["trim", "asymmetric", "engine_out", "modes", "campbell"] {
        assert!(v.get(key).is_some(), "no `{key}`");
    }
    assert!(
        v["engine_out"]["events"]
            .as_array()
            .is_some_and(|e| !e.is_empty())
    );
    let out = crate::common::cli::command()
        .args(["study", "tiltrotor"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
