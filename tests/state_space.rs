//! Linear analysis from the state space: the frequency response of a 403-state model, the
//! state-space route against the transfer-function route, every channel of a MIMO
//! linearisation against a hand derivation, and a large model's text summary.

use gearbox::models::{driveline, shaft200, tiltrotor};
use gearbox::nalgebra::{Complex, DMatrix, SVector};
use gearbox::{
    EquilibriumOptions, FrequencyResponse, Model, ParamSet, TransferFunction, bode,
    linearize_at_equilibrium, log_grid,
};

use crate::common::{json, num, nums, succeeds};
use crate::differential::open_by_hand;

#[test]
fn bode_of_shaft200_from_the_state_space() {
    let v = json(&["bode", "shaft200", "--at", "1", "--json"]);
    assert!(v["tf"].is_null(), "no polynomial of degree 403");
    assert!(v["tf_error"].as_str().unwrap().contains("403 states"));
    // The twist's DC gain in closed form: at T = 1 the rotor runs at ω with
    // b ω + c_a ω² = T; the shaft carries T − b ω, so d(twist)/dT = (1 − b dω/dT)/k with
    // dω/dT = 1/(b + 2 c_a ω).
    let p = shaft200::Params::default();
    let (b, ca, k) = (p.b_motor, p.c_aero, p.k_shaft);
    let w = (-b + (b * b + 4.0 * ca).sqrt()) / (2.0 * ca);
    let g = (1.0 - b / (b + 2.0 * ca * w)) / k;
    assert!(
        (num(&v["dc_gain"]) - g).abs() < 1e-9 * g,
        "{} vs {g}",
        v["dc_gain"]
    );
    let mag = nums(&v["mag_db"]);
    assert_eq!(mag.len(), 400);
    assert!(mag.iter().all(|m| m.is_finite()));
    // The first resonance is the shaft's first mode (ζ ≈ 0.003: the peak sits within 1e-4
    // of the undamped frequency), which the lumped model puts near the continuous shaft's:
    // a free–free shaft with end inertias, ω ≈ √(k (1/J_motor + 1/J_rotor)) for a light
    // shaft, here 641 rad/s less the shaft's own inertia's share.
    let peak = num(&v["peaks"][0]["w"]);
    let modes = json(&["linearize", "shaft200", "--at", "1", "--json"]);
    let first = modes["modal"]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| num(&m["omega"]))
        .find(|&w| w > 1.0)
        .unwrap();
    assert!((peak - first).abs() < 1e-4 * first, "{peak} vs {first}");
    let light = (k * (1.0 / p.j_motor + 1.0 / p.j_rotor)).sqrt();
    assert!(first < light && first > 0.95 * light, "{first} vs {light}");
}

#[test]
fn state_space_and_transfer_function_routes_agree_on_the_tiltrotor() {
    for compliant in [false, true] {
        let p = tiltrotor::Params::default();
        let (ss, w) = if compliant {
            let opts = EquilibriumOptions::default();
            let lin = linearize_at_equilibrium(&tiltrotor::Compliant, &p, &[1.0], "twist", &opts);
            (lin.unwrap().1, log_grid(0.1, 1e5, 400).unwrap())
        } else {
            let opts = EquilibriumOptions::default();
            let lin = linearize_at_equilibrium(&tiltrotor::Rigid, &p, &[1.0], "twist", &opts);
            (lin.unwrap().1, log_grid(0.1, 1000.0, 400).unwrap())
        };
        let by_tf = bode(&TransferFunction::from_state_space(&ss).unwrap(), &w).unwrap();
        let fr = FrequencyResponse::new(&ss)
            .unwrap()
            .with_poles(&ss.poles().unwrap());
        let by_ss = fr.bode(0, 0, &w).unwrap();
        // The compliant model's characteristic polynomial spans many orders of magnitude
        // (the mesh mode near 6000 rad/s beside the 3 rad/s pole), which costs the
        // polynomial route digits near the mesh's antiresonance; the rigid one agrees to
        // 1e-9 dB. A third route, a dense complex LU of jωI − A, holds both to account.
        let tol = if compliant { 1e-5 } else { 1e-9 };
        for (k, &wk) in w.iter().enumerate() {
            let n = ss.n_states();
            let m = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, wk)
                - ss.a.map(Complex::from);
            let y = m.lu().solve(&ss.b.map(Complex::from)).unwrap();
            let direct = 20.0 * (ss.c.map(Complex::<f64>::from) * y)[(0, 0)].norm().log10();
            assert!(
                (direct - by_ss.mag_db[k]).abs() < 1e-10,
                "{wk}: {direct} vs {}",
                by_ss.mag_db[k]
            );
            assert!(
                (by_tf.mag_db[k] - by_ss.mag_db[k]).abs() < tol,
                "compliant {compliant}, w {}: {} vs {} dB",
                w[k],
                by_tf.mag_db[k],
                by_ss.mag_db[k]
            );
            assert!((by_tf.phase_deg[k] - by_ss.phase_deg[k]).abs() < 100.0 * tol);
        }
        assert_eq!(by_tf.peaks.len(), by_ss.peaks.len());
        for (a, b) in by_tf.peaks.iter().zip(&by_ss.peaks) {
            assert!((a.w - b.w).abs() < 1e-9 * a.w && (a.mag_db - b.mag_db).abs() < tol);
        }
    }
    // And the command's JSON is the state-space route on the same grid.
    let v = json(&["bode", "tiltrotor", "--at", "1", "--json"]);
    let w = nums(&v["w"]);
    let p = tiltrotor::Params::default();
    let opts = EquilibriumOptions::default();
    let (_, ss) = linearize_at_equilibrium(&tiltrotor::Rigid, &p, &[1.0], "twist", &opts).unwrap();
    let by_tf = bode(&TransferFunction::from_state_space(&ss).unwrap(), &w).unwrap();
    for (k, m) in nums(&v["mag_db"]).iter().enumerate() {
        assert!((m - by_tf.mag_db[k]).abs() < 1e-9);
    }
}

#[test]
fn mimo_linearize_of_the_driveline_gives_every_channel() {
    let v = json(&["linearize", "driveline", "--at", "100", "--json"]);
    let outputs: Vec<&str> = v["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o.as_str().unwrap())
        .collect();
    // The primary first (the model has no `twist`, so its first output), then the rest.
    assert_eq!(outputs, driveline::Open::OUTPUTS);
    let x: [f64; 13] = nums(&v["equilibrium"]["x"]).try_into().unwrap();
    let p = driveline::Params::default().values();
    // A and B by central differences of the hand derivation (linear but for the road's
    // c_a·w|w|, whose central difference is exact away from w = 0).
    let f = |x: &[f64; 13], u: f64| SVector::<f64, 13>::from(open_by_hand(&p, x, &[u]));
    let mut a = DMatrix::zeros(13, 13);
    for j in 0..13 {
        let h = 1e-4 * x[j].abs().max(1e-3);
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let col = (f(&xp, 100.0) - f(&xm, 100.0)) / (2.0 * h);
        a.set_column(j, &col);
    }
    let b = (f(&x, 100.01) - f(&x, 99.99)) / 0.02;
    let b = DMatrix::from_column_slice(13, 1, b.as_slice());
    // C by hand from the outputs' definitions over the states
    // [Ω_e, Ω_g1, Ω_fp, Ω_sl, Ω_wl, Ω_wr, Ω_v, d_c, d_p, d_hl, d_hr, d_tl, d_tr].
    let mut c = DMatrix::zeros(5, 13);
    c[(0, 9)] = 1.0; // halfshaft_twist_left
    c[(1, 10)] = 1.0; // halfshaft_twist_right
    c[(2, 6)] = 1.0; // vehicle_speed
    c[(3, 4)] = 1.0; // wheel_speed_difference
    c[(3, 5)] = -1.0;
    c[(4, 0)] = 1.0; // engine_speed
    let g0 = -(&c * a.lu().solve(&b).unwrap());
    let gains = &v["dc_gains"];
    for i in 0..5 {
        let got = num(&gains[i][0]);
        let scale = g0.column(0).amax();
        assert!(
            (got - g0[(i, 0)]).abs() <= 1e-6 * scale,
            "{}: {got} vs {}",
            outputs[i],
            g0[(i, 0)]
        );
    }
    // The same gains in closed form. Overall ratio N = (r_2/r_1)(r_fr/r_fp); at steady
    // state the engine turns N ω_v and (T − b_e N ω_v) N = c_r ω_v + c_a ω_v², so
    // dω_v/dT = N/(c_r + 2 c_a ω_v + b_e N²); each half shaft carries half the axle torque.
    let d = driveline::Params::default();
    let n = (d.r_2 / d.r_1) * (d.r_fr / d.r_fp);
    let wv = x[6];
    let gv = n / (d.c_r + 2.0 * d.c_a * wv + d.b_e * n * n);
    let twist = n * (1.0 - d.b_e * n * gv) / (2.0 * d.k_hl);
    for (i, want) in [(0, twist), (1, twist), (2, gv), (4, n * gv)] {
        let got = num(&gains[i][0]);
        assert!(
            (got - want).abs() < 1e-9 * want,
            "{}: {got} vs {want}",
            outputs[i]
        );
    }
    assert!(
        num(&gains[3][0]).abs() < 1e-12,
        "equal wheels: no difference"
    );
    // C has a row per output, in that order.
    assert_eq!(v["c"].as_array().unwrap().len(), 5);
    assert_eq!(v["output"], outputs[0]);
}

#[test]
fn a_large_models_text_is_a_summary() {
    let text = succeeds(&["linearize", "shaft200", "--at", "1"]);
    assert!(text.len() < 10_000, "{} bytes", text.len());
    assert!(text.contains("403 states") && text.contains("lowest 10 of 403 poles"));
    let all = succeeds(&["linearize", "shaft200", "--at", "1", "--all"]);
    assert!(
        all.len() > 100 * text.len(),
        "--all prints A: {} bytes",
        all.len()
    );
}
