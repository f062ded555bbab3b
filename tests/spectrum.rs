//! `gearbox spectrum`: the peaks of a simulated output against the analytic steady state of
//! the oscillator, orders of a body's mean speed against the speed `simulate` reports, the
//! waterfall of a sweep, the files it writes, and its usage errors.

use std::f64::consts::TAU;

use crate::common::svg::{polylines, texts};
use crate::common::{assert_close, fails, gearbox, json, num, nums, path_str, temp_dir};

/// The oscillator's defaults (models/src/oscillator_train.rs): J = 0.2, k = 500.
const J: f64 = 0.2;
const K: f64 = 500.0;
/// The damping the tests set: ζ = c/(2√(kJ)) = 0.1, so the start-up transient decays as
/// e^{−ζωn·t} = e^{−5t} and is e^{−25} by t = 5.
const C: f64 = 2.0;

/// |H(i2πf)| of the angle per torque, 1/|k − Jω² + icω|.
fn receptance(f: f64) -> f64 {
    let w = TAU * f;
    1.0 / ((K - J * w * w).powi(2) + (C * w).powi(2)).sqrt()
}

/// The oscillator driven by `torque`, on [0, 10] s, spectrum over [5, 10] s at tight
/// tolerances (the solver's error far below the tolerance of the comparison).
fn oscillator(torque: &str, extra: &[&str]) -> serde_json::Value {
    let input = format!("torque={torque}");
    let mut args = vec![
        "spectrum",
        "oscillator",
        "--set",
        "c=2",
        "--input",
        &input,
        "--t-end",
        "10",
        "--from",
        "5",
        "--solver",
        "dopri5",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-13",
        "--json",
    ];
    args.extend_from_slice(extra);
    json(&args)
}

/// The peak nearest `f`.
fn peak_near(v: &serde_json::Value, f: f64) -> (f64, f64) {
    v["peaks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (num(&p["freq_hz"]), num(&p["amplitude"])))
        .min_by(|a, b| (a.0 - f).abs().total_cmp(&(b.0 - f).abs()))
        .unwrap()
}

#[test]
fn oscillator_peaks_are_the_forcing_times_the_receptance() {
    // 3 Hz on bin 15 of a 5 s record (df = 0.2 Hz), 13.7 Hz halfway between bins 68 and 69:
    // the interpolation undoes Hann's 15 % scalloping. The two tones are 53 bins apart, so
    // the leakage left is ~1/(π·53³)·(amplitude ratio 6) ≈ 1e-5 (gearbox_core::spectrum).
    let v = oscillator("sine(0, 1, 3) + sine(0, 0.4, 13.7)", &["--peaks", "2"]);
    assert_eq!(v["model"], "oscillator");
    assert_eq!(v["output"], "angle");
    assert_eq!(v["window"], "hann");
    assert_close(num(&v["df_hz"]), 0.2, 1e-12, 1.0, "df = 1/T");
    assert_eq!(num(&v["t_from"]), 5.0);
    assert_eq!(num(&v["t_to"]), 10.0);
    let (f, a) = (nums(&v["freq_hz"]), nums(&v["amplitude"]));
    assert_eq!(f.len(), 4096 / 2 + 1);
    assert_eq!(a.len(), f.len());
    assert_eq!(v["peaks"].as_array().unwrap().len(), 2);
    for (freq, amp) in [(3.0, 1.0), (13.7, 0.4)] {
        let (pf, pa) = peak_near(&v, freq);
        assert!((pf - freq).abs() < 1e-3 * 0.2, "{freq} Hz read {pf}");
        assert_close(
            pa,
            amp * receptance(freq),
            1e-4,
            0.0,
            "amplitude at the forcing",
        );
    }
    // The larger response first: 2.32e-3 rad at 3 Hz against 4.0e-4 at 13.7 Hz.
    assert!((num(&v["peaks"][0]["freq_hz"]) - 3.0).abs() < 1e-3);
    assert!(num(&v["dc"]).abs() < 1e-6);
    assert!(v["orders_of"].is_null() && v["peaks"][0].get("order").is_none());
}

#[test]
fn the_flat_top_window_reads_the_same_amplitudes() {
    let v = oscillator(
        "sine(0, 1, 3) + sine(0, 0.4, 13.7)",
        &["--window", "flattop", "--peaks", "2"],
    );
    assert_eq!(v["window"], "flattop");
    for (freq, amp) in [(3.0, 1.0), (13.7, 0.4)] {
        let (pf, pa) = peak_near(&v, freq);
        // Flat-top frequencies are ~100 times less sure than Hann's (its flat main lobe).
        assert!((pf - freq).abs() < 1e-2 * 0.2, "{freq} Hz read {pf}");
        assert_close(pa, amp * receptance(freq), 2e-4, 0.0, "flat-top amplitude");
    }
}

#[test]
fn tiltrotor_peak_in_orders_of_the_output_gear() {
    // A 3 Hz ripple on a steady 20 N·m: the output gear turns at about 1.2 rad/s, and the
    // ripple is at order f/(Ω̄/2π) of it.
    let sim = [
        "--input",
        "tm=20 + sine(0, 2, 3)",
        "--t-end",
        "20",
        "--solver",
        "dopri5",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-12",
    ];
    let mut args = vec![
        "spectrum",
        "tiltrotor",
        "--from",
        "10",
        "--orders-of",
        "gear3",
        "--json",
    ];
    args.extend_from_slice(&sim);
    let v = json(&args);
    let of = &v["orders_of"];
    assert_eq!(of["body"], "gear3");
    let mean = num(&of["mean_speed_rad_s"]);
    // The mean speed, independently: simulate's output_speed (= speed(gear3)) sampled on
    // its dense output over [10, 20] s, by Simpson's rule.
    let n = 400;
    let times: Vec<String> = (0..=n)
        .map(|i| format!("{}", 10.0 + 10.0 * i as f64 / n as f64))
        .collect();
    let times = times.join(",");
    let mut sargs = vec![
        "simulate",
        "tiltrotor",
        "--output",
        "output_speed",
        "--json",
        "--times",
        &times,
    ];
    sargs.extend_from_slice(&sim);
    let s = json(&sargs);
    let w: Vec<f64> = s["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| num(&x["outputs"]["output_speed"]))
        .collect();
    let h = 10.0 / n as f64;
    let simpson: f64 = (0..n / 2)
        .map(|i| w[2 * i] + 4.0 * w[2 * i + 1] + w[2 * i + 2])
        .sum::<f64>()
        * h
        / 3.0;
    assert_close(mean, simpson / 10.0, 1e-8, 0.0, "mean speed of gear3");
    assert_close(num(&of["reference_hz"]), mean / TAU, 1e-12, 0.0, "order 1");
    let p = &v["peaks"][0];
    assert!((num(&p["freq_hz"]) - 3.0).abs() < 1e-3, "{p}");
    assert_close(
        num(&p["order"]),
        num(&p["freq_hz"]) / (mean / TAU),
        1e-12,
        0.0,
        "order",
    );
    assert_close(
        num(&p["order"]),
        3.0 / (mean / TAU),
        1e-3,
        0.0,
        "order of 3 Hz",
    );
    let orders = nums(&v["order"]);
    assert_close(
        orders[1],
        num(&of["d_order"]),
        1e-12,
        0.0,
        "order resolution",
    );
}

#[test]
fn a_sweeps_waterfall_tracks_its_frequency_and_the_files_parse() {
    // A 2 → 12 Hz chirp over 10 s on the oscillator; 1 s segments (df = 1 Hz), in each of
    // which the forcing sweeps 1 Hz: the peak is the instantaneous frequency at the midpoint,
    // pulled by less than a quarter bin towards the resonance (7.96 Hz) by the receptance's
    // slope across the segment.
    let dir = temp_dir("spectrum-waterfall");
    let (svg, wf, csv) = (dir.join("s.svg"), dir.join("w.svg"), dir.join("s.csv"));
    let v = json(&[
        "spectrum",
        "oscillator",
        "--set",
        "c=2",
        "--input",
        "torque=chirp(0, 1, 2, 12, 10)",
        "--t-end",
        "10",
        "--waterfall",
        path_str(&wf),
        "--segment",
        "1",
        "--svg",
        path_str(&svg),
        "--log-y",
        "--csv",
        path_str(&csv),
        "--json",
    ]);
    let w = &v["waterfall"];
    assert_eq!(num(&w["df_hz"]), 1.0);
    let slices = w["slices"].as_array().unwrap();
    assert_eq!(slices.len(), 19, "1 s segments at half overlap over 10 s");
    for s in slices {
        let t = num(&s["t_mid"]);
        let f = num(&s["peak_freq_hz"]);
        assert!((f - (2.0 + t)).abs() < 0.25, "t = {t}: peak {f} Hz");
    }
    for path in [&svg, &wf] {
        let text = std::fs::read_to_string(path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert!(!polylines(&doc).is_empty(), "{}", path.display());
    }
    let doc_text = std::fs::read_to_string(&wf).unwrap();
    let doc = roxmltree::Document::parse(&doc_text).unwrap();
    // One trace per segment (solid), besides the axes' and frame's two-point lines.
    let traces = polylines(&doc)
        .into_iter()
        .filter(|(dashed, p)| !dashed && p.len() > 2)
        .count();
    assert!(traces >= 19, "{traces} traces");
    assert!(texts(&doc).iter().any(|t| t.starts_with("Time (s)")));
    let rows = std::fs::read_to_string(&csv).unwrap();
    let mut lines = rows.lines();
    assert_eq!(lines.next(), Some("frequency [Hz],amplitude [rad]"));
    assert_eq!(lines.count(), 4096 / 2 + 1);
}

#[test]
fn a_run_up_waterfall_with_order_lines() {
    // The tiltrotor run up by a torque ramp, a 2 Hz ripple on it; the waterfall in Hz with
    // gear3's order lines dashed over the traces.
    let dir = temp_dir("spectrum-runup");
    let wf = dir.join("runup.svg");
    let v = json(&[
        "spectrum",
        "tiltrotor",
        "--input",
        "tm=ramp(0, 10, 2, 40) + sine(0, 3, 2)",
        "--t-end",
        "10",
        "--orders-of",
        "gear3",
        "--order-lines",
        "4,8",
        "--waterfall",
        path_str(&wf),
        "--points",
        "1024",
        "--json",
    ]);
    let slices = v["waterfall"]["slices"].as_array().unwrap();
    assert!(!slices.is_empty());
    // The mean speed of each segment rises through the run-up.
    let speeds: Vec<f64> = slices.iter().map(|s| num(&s["mean_speed_rad_s"])).collect();
    assert!(speeds.windows(2).all(|p| p[1] > p[0]), "{speeds:?}");
    for s in slices {
        assert_close(
            num(&s["peak_order"]),
            num(&s["peak_freq_hz"]) / (num(&s["mean_speed_rad_s"]) / TAU),
            1e-12,
            0.0,
            "slice order",
        );
    }
    let text = std::fs::read_to_string(&wf).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let dashed = polylines(&doc).into_iter().filter(|(d, _)| *d).count();
    // Two order lines and their two legend samples.
    assert_eq!(dashed, 4);
    let t = texts(&doc);
    assert!(t.iter().any(|s| s == "order 4 of gear3") && t.iter().any(|s| s == "order 8 of gear3"));
}

#[test]
fn the_text_lists_the_peaks() {
    let (code, out, err) = gearbox(&[
        "spectrum",
        "oscillator",
        "--set",
        "c=2",
        "--input",
        "torque=sine(0, 1, 3)",
        "--peaks",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("hann window") && out.contains("peaks"),
        "{out}"
    );
    assert!(
        out.lines().any(|l| l.trim_start().starts_with("3.000")),
        "{out}"
    );
}

#[test]
fn bad_inputs_are_one_line_usage_errors() {
    let base = ["spectrum", "oscillator", "--input", "torque=sine(0, 1, 3)"];
    for (extra, needle) in [
        (&["--output", "twist"][..], "no output `twist`"),
        (
            &["--points", "1000"],
            "--points 1000 must be a power of two",
        ),
        (&["--points", "8"], "--points 8"),
        (&["--from", "6"], "--from 6"),
        (&["--from", "-1"], "--from -1"),
        (&["--orders-of", "wheel"], "no body `wheel` (bodies: rotor)"),
        (&["--window", "hamming"], "hamming"),
        (&["--threshold", "2"], "--threshold"),
        (&["--x-max", "0"], "--x-max"),
        (&["--waterfall", "w.svg", "--overlap", "1"], "--overlap 1"),
        (&["--waterfall", "w.svg", "--segment", "9"], "--segment 9"),
        (&["--waterfall", "w.svg", "--order-lines", "1,x"], "`x`"),
        (&["--t-end", "-1"], "--t-end"),
    ] {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let err = fails(&args, 2);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // A body that swings to and fro has no orders.
    let err = fails(
        &[
            "spectrum",
            "oscillator",
            "--input",
            "torque=sine(0, 1, 3)",
            "--orders-of",
            "rotor",
        ],
        2,
    );
    assert!(err.contains("does not turn"), "{err}");
    // An unwritable file is a failure (exit 1), before the run.
    let err = fails(
        &[
            "spectrum",
            "oscillator",
            "--svg",
            "/nonexistent-folder/s.svg",
        ],
        1,
    );
    assert!(err.contains("--svg"), "{err}");
}
