//! Switching trains through the analyses, against hand derivations: the launch driveline
//! with its clutch stuck (locked poles, undamped modes, DC gains, a Bode channel and the
//! equilibrium from the hand-written linear model of the locked driveline), a slipping
//! clutch's linearisation (the kinetic torque's derivative: zero for a constant capacity,
//! the law's slope for a speed-dependent one), steady accelerations against ΣT / J and the
//! inertial loads, and the CLI's mode and operating-point options.

use gearbox::models::launch;
use gearbox::nalgebra::{Complex, DMatrix, DVector, SVector};
use gearbox::{
    ModeRequest, Model, Normalization, OperatingPointKind, OperatingPointOptions, ParamSet,
    find_operating_point, linearize_at_point, modes_at_point,
};

use crate::common::cli::{fails, json, num, nums};

const T_E: f64 = 100.0;

/// The locked launch (open differential) written out by hand: speeds
/// ν = [Ω_E (engine and disc), Ω_gin, Ω_fp, Ω_sl, Ω_wl, Ω_wr, Ω_v], deflections
/// [d_c, d_p, d_hl, d_hr, d_tl, d_tr]; rigid meshes Ω_gout = ρ Ω_gin (ρ = r_1/r_2),
/// Ω_case = σ Ω_fp (σ = r_fp/r_fr); the open differential Ω_sr = 2Ω_case − Ω_sl.
struct Locked {
    m: DMatrix<f64>,
    w: DMatrix<f64>,
    k: DVector<f64>,
    c: DVector<f64>,
    rho: f64,
    sigma: f64,
}

fn locked(p: &launch::Params) -> Locked {
    let rho = p.r_1 / p.r_2;
    let sigma = p.r_fp / p.r_fr;
    let mut m = DMatrix::zeros(7, 7);
    m[(0, 0)] = p.j_e + p.j_cd;
    m[(1, 1)] = p.j_g1 + rho * rho * p.j_g2;
    // Ω_fp, Ω_sl with Ω_case = σΩ_fp and Ω_sr = 2σΩ_fp − Ω_sl.
    m[(2, 2)] = p.j_fp + sigma * sigma * p.j_d + 4.0 * sigma * sigma * p.j_sg;
    m[(2, 3)] = -2.0 * sigma * p.j_sg;
    m[(3, 2)] = -2.0 * sigma * p.j_sg;
    m[(3, 3)] = 2.0 * p.j_sg;
    m[(4, 4)] = p.j_w;
    m[(5, 5)] = p.j_w;
    m[(6, 6)] = p.j_v;
    #[rustfmt::skip]
    let w = DMatrix::from_row_slice(6, 7, &[
        1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,          // damper spring: disc − g_in
        0.0, rho, -1.0, 0.0, 0.0, 0.0, 0.0,          // propshaft: g_out − pinion
        0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0,          // half_l: side_l − wheel_l
        0.0, 0.0, 2.0 * sigma, -1.0, 0.0, -1.0, 0.0, // half_r: side_r − wheel_r
        0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0,          // tyre_l
        0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0,          // tyre_r
    ]);
    Locked {
        m,
        w,
        k: DVector::from_vec(vec![p.k_c, p.k_p, p.k_hl, p.k_hr, p.k_t, p.k_t]),
        c: DVector::from_vec(vec![p.c_c, p.c_p, p.c_h, p.c_h, p.c_t, p.c_t]),
        rho,
        sigma,
    }
}

/// The vehicle speed at the locked equilibrium: t_e = b_e Ω_v/(σρ) + σρ (c_r Ω_v + c_a Ω_v²).
fn vehicle_speed(p: &launch::Params, l: &Locked) -> f64 {
    let g = l.sigma * l.rho;
    let (a, b, c) = (g * p.c_a, p.b_e / g + g * p.c_r, -T_E);
    (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
}

/// The hand linear model `ẋ = A x + B t_e` at the locked equilibrium (x = [ν; d]).
fn hand_state_space(p: &launch::Params, l: &Locked) -> (DMatrix<f64>, DVector<f64>) {
    let v = vehicle_speed(p, l);
    let minv = l.m.clone().try_inverse().unwrap();
    let kd = DMatrix::from_diagonal(&l.k);
    let cd = DMatrix::from_diagonal(&l.c);
    let mut damping = l.w.transpose() * &cd * &l.w;
    damping[(0, 0)] += p.b_e;
    damping[(6, 6)] += p.c_r + 2.0 * p.c_a * v.abs();
    let mut a = DMatrix::zeros(13, 13);
    a.view_mut((0, 0), (7, 7)).copy_from(&(-&minv * damping));
    a.view_mut((0, 7), (7, 6))
        .copy_from(&(-&minv * l.w.transpose() * kd));
    a.view_mut((7, 0), (6, 7)).copy_from(&l.w);
    let mut b = DVector::zeros(13);
    b.rows_mut(0, 7).copy_from(&minv.column(0));
    (a, b)
}

fn sorted_poles(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut p: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    p.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    p
}

fn stuck_point() -> (launch::Params, gearbox::operating_point::OperatingPoint<14>) {
    let p = launch::Params::default();
    let op = find_operating_point(
        &launch::Open,
        &p,
        &[T_E, 1.0],
        &OperatingPointOptions::default(),
    )
    .unwrap();
    (p, op)
}

#[test]
fn the_launch_at_its_equilibrium_is_in_the_stuck_mode() {
    let (_, op) = stuck_point();
    assert_eq!(op.mode.phase(0), gearbox::Phase::Stuck);
    let asked = find_operating_point(
        &launch::Open,
        &launch::Params::default(),
        &[T_E, 1.0],
        &OperatingPointOptions {
            mode: ModeRequest::parse::<launch::Open, 14>(&["clutch=stuck".into()]).unwrap(),
            ..OperatingPointOptions::default()
        },
    )
    .unwrap();
    assert_eq!(asked.mode, op.mode);
    assert_eq!(asked.x, op.x);
}

#[test]
fn locked_equilibrium_poles_and_dc_gains_match_the_hand_derivation() {
    let (p, op) = stuck_point();
    let l = locked(&p);
    let v = vehicle_speed(&p, &l);
    let i_v = launch::Open::STATES
        .iter()
        .position(|s| *s == "speed(vehicle)")
        .unwrap();
    assert!((op.x[i_v] - v).abs() < 1e-9 * v, "{} vs {v}", op.x[i_v]);
    let lin = linearize_at_point(
        &launch::Open,
        &p,
        &op,
        &["vehicle_speed", "halfshaft_twist_left"],
    )
    .unwrap();
    assert_eq!(lin.ss.n_states(), 13);
    let (a, b) = hand_state_space(&p, &l);
    let hand = sorted_poles(&a);
    let got = {
        let mut g = lin.ss.poles().unwrap();
        g.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
        g
    };
    assert_eq!(hand.len(), got.len());
    for (h, g) in hand.iter().zip(&got) {
        assert!(
            (h - g).norm() <= 1e-7 * h.norm().max(1.0),
            "pole {g} vs hand {h}"
        );
    }
    // DC gains: all relative speeds zero; Ω_v = σρ Ω_E, and the half shaft carries half the
    // road torque, (c_r Ω_v + c_a Ω_v²)/2.
    let g = l.sigma * l.rho;
    let dv = g / (p.b_e + g * g * (p.c_r + 2.0 * p.c_a * v));
    let dtwist = (p.c_r + 2.0 * p.c_a * v) / 2.0 * dv / p.k_hl;
    let gains = gearbox::dc_gains(&lin.ss).unwrap();
    assert!(
        (gains[(0, 0)] - dv).abs() < 1e-9 * dv,
        "{} vs {dv}",
        gains[(0, 0)]
    );
    assert!((gains[(1, 0)] - dtwist).abs() < 1e-9 * dtwist);
    // The hand model's own DC gain agrees (−C A⁻¹ B with C picking Ω_v).
    let x_dc = a.clone().lu().solve(&(-&b)).unwrap();
    assert!((x_dc[6] - dv).abs() < 1e-9 * dv);
    // A Bode channel: |G(jω)| of vehicle_speed / t_e at a few frequencies.
    let fr = gearbox::FrequencyResponse::new(&lin.ss).unwrap();
    for &w in &[0.3, 3.0, 17.6, 28.0, 120.0] {
        let mut m = DMatrix::<Complex<f64>>::zeros(13, 13);
        for i in 0..13 {
            for j in 0..13 {
                m[(i, j)] = Complex::new(-a[(i, j)], 0.0);
            }
            m[(i, i)] += Complex::new(0.0, w);
        }
        let bc = b.map(|v| Complex::new(v, 0.0));
        let xh = m.lu().solve(&bc).unwrap();
        let bode = fr.bode(0, 0, &[w]).unwrap();
        let db = 20.0 * xh[6].norm().log10();
        assert!(
            (bode.mag_db[0] - db).abs() < 1e-8,
            "at {w}: {} vs {db}",
            bode.mag_db[0]
        );
    }
}

#[test]
fn locked_undamped_modes_match_the_hand_eigenproblem() {
    let (p, op) = stuck_point();
    let l = locked(&p);
    let k = l.w.transpose() * DMatrix::from_diagonal(&l.k) * &l.w;
    // K φ = ω² M φ by M^{-1/2} (M is symmetric positive definite).
    let chol = l.m.clone().cholesky().unwrap();
    let linv = chol.l().try_inverse().unwrap();
    let s = &linv * k * linv.transpose();
    let mut hand: Vec<f64> = s
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|e| e.max(0.0).sqrt())
        .collect();
    hand.sort_by(f64::total_cmp);
    let modal = modes_at_point(&launch::Open, &p.values(), &op, Normalization::MaxAbs).unwrap();
    assert_eq!(modal.modes.len(), 7);
    assert!(modal.modes[0].rigid);
    for (h, m) in hand.iter().zip(&modal.modes).skip(1) {
        assert!((h - m.omega).abs() < 1e-9 * h, "{} vs hand {h}", m.omega);
    }
}

gearbox::gear_train! {
    /// Two inertias joined by a clutch whose kinetic torque depends on the slip speed.
    pub train slip_pair {
        param j_a = 0.3;
        param j_b = 0.7;
        param t0 = 40.0;
        param mu1 = 0.05;
        param b_b = 0.2;
        input t_a;
        input engage;
        body a { inertia: j_a }
        body b { inertia: j_b }
        clutch c: a -> b { kinetic: |w| (t0 + mu1 * w) * engage, static: 1.2 * t0 * engage }
        damper drag: b -> ground { damping: b_b }
        torque t_a -> a;
        output slip = speed(a) - speed(b);
    }
}

#[test]
fn a_slipping_clutch_linearises_with_its_kinetic_torques_slope() {
    let p = slip_pair::Params::default();
    let opts = |mode: &str| OperatingPointOptions::<2> {
        kind: OperatingPointKind::State,
        mode: ModeRequest::parse::<slip_pair::Default, 2>(&[mode.into()]).unwrap(),
        at_state: vec![("speed(a)".into(), 50.0), ("speed(b)".into(), 10.0)],
        ..OperatingPointOptions::default()
    };
    let op =
        find_operating_point(&slip_pair::Default, &p, &[30.0, 1.0], &opts("c=forward")).unwrap();
    let lin = linearize_at_point(&slip_pair::Default, &p, &op, &["slip"]).unwrap();
    let a = &lin.ss.a;
    let b = &lin.ss.b;
    // T_k = (t0 + mu1·w)·engage at w = Ω_a − Ω_b = 40: ∂T_k/∂Ω_a = mu1, ∂T_k/∂Ω_b = −mu1,
    // ∂T_k/∂engage = t0 + mu1·w. j_a Ω̇_a = t_a − T_k; j_b Ω̇_b = T_k − b_b Ω_b.
    let w = 40.0;
    let ia = slip_pair::Default::STATES
        .iter()
        .position(|s| *s == "speed(a)")
        .unwrap();
    let ib = 1 - ia;
    let want = [
        (ia, ia, -p.mu1 / p.j_a),
        (ia, ib, p.mu1 / p.j_a),
        (ib, ia, p.mu1 / p.j_b),
        (ib, ib, (-p.mu1 - p.b_b) / p.j_b),
    ];
    for (i, j, v) in want {
        assert!(
            (a[(i, j)] - v).abs() < 1e-12,
            "A[{i},{j}] = {} vs {v}",
            a[(i, j)]
        );
    }
    assert!((b[(ia, 0)] - 1.0 / p.j_a).abs() < 1e-12);
    assert!((b[(ia, 1)] + (p.t0 + p.mu1 * w) / p.j_a).abs() < 1e-12);
    assert!((b[(ib, 1)] - (p.t0 + p.mu1 * w) / p.j_b).abs() < 1e-12);
    // With a constant capacity (mu1 = 0) the slip does not enter: A is the drag alone.
    let mut p0 = p.clone();
    p0.mu1 = 0.0;
    let op0 =
        find_operating_point(&slip_pair::Default, &p0, &[30.0, 1.0], &opts("c=forward")).unwrap();
    let a0 = linearize_at_point(&slip_pair::Default, &p0, &op0, &["slip"])
        .unwrap()
        .ss
        .a;
    assert_eq!(a0[(ia, ia)], 0.0);
    assert_eq!(a0[(ia, ib)], 0.0);
    assert!((a0[(ib, ib)] + p.b_b / p.j_b).abs() < 1e-15);
    // Backward is not a phase this state can be in.
    let e = find_operating_point(&slip_pair::Default, &p, &[30.0, 1.0], &opts("c=backward"))
        .unwrap_err();
    assert!(e.to_string().contains("cannot slip backward"), "{e}");
}

gearbox::gear_train! {
    /// A motor driving a load through a shaft, a gear pair and a second shaft; no ground.
    pub train free_chain {
        param j1 = 0.5;
        param jg1 = 0.05;
        param jg2 = 0.2;
        param j3 = 2.0;
        param r1 = 0.04;
        param r2 = 0.1;
        param k1 = 2000.0;
        param k2 = 5000.0;
        param c1 = 0.3;
        param c2 = 0.4;
        input t;
        body motor { inertia: j1 }
        body g1 { inertia: jg1 }
        body g2 { inertia: jg2 }
        body load { inertia: j3 }
        shaft s1: motor -> g1 { stiffness: k1, damping: c1 }
        mesh pair: g1(r1) -> g2(r2);
        shaft s2: g2 -> load { stiffness: k2, damping: c2 }
        torque t -> motor;
        output load_speed = speed(load);
    }
}

fn state(names: &[&str], name: &str) -> usize {
    names.iter().position(|s| *s == name).unwrap()
}

#[test]
fn steady_acceleration_of_a_free_chain_is_the_torque_over_the_reflected_inertia() {
    let p = free_chain::Params::default();
    let t = 12.0;
    let op = find_operating_point(
        &free_chain::Rigid,
        &p,
        &[t],
        &OperatingPointOptions {
            kind: OperatingPointKind::Accelerating,
            at_state: vec![("speed(motor)".into(), 30.0)],
            ..OperatingPointOptions::default()
        },
    )
    .unwrap();
    let rho = p.r1 / p.r2;
    let j_ref = p.j1 + p.jg1 + rho * rho * (p.jg2 + p.j3);
    let alpha = t / j_ref;
    let s = free_chain::Rigid::STATES;
    let rates = op.acceleration.unwrap();
    assert!((rates[state(&s, "speed(motor)")] - alpha).abs() < 1e-12 * alpha);
    assert!((op.x[state(&s, "speed(motor)")] - 30.0).abs() < 1e-12);
    // The shafts carry the inertial loads downstream of them.
    let d1 = (t - p.j1 * alpha) / p.k1;
    let d2 = p.j3 * rho * alpha / p.k2;
    assert!((op.x[state(&s, "deflection(s1)")] - d1).abs() < 1e-12 * d1);
    assert!((op.x[state(&s, "deflection(s2)")] - d2).abs() < 1e-12 * d2);
}

#[test]
fn steady_acceleration_of_the_locked_launch_from_rest() {
    let p = launch::Params::default();
    let op = find_operating_point(
        &launch::Open,
        &p,
        &[T_E, 1.0],
        &OperatingPointOptions {
            kind: OperatingPointKind::Accelerating,
            mode: ModeRequest::parse::<launch::Open, 14>(&["clutch=stuck".into()]).unwrap(),
            ..OperatingPointOptions::default()
        },
    )
    .unwrap();
    let l = locked(&p);
    let (rho, sigma) = (l.rho, l.sigma);
    let g = sigma * rho;
    let wheel_side = p.j_d + 2.0 * p.j_sg + 2.0 * p.j_w + p.j_v;
    let j_ref = p.j_e + p.j_cd + p.j_g1 + rho * rho * (p.j_g2 + p.j_fp) + g * g * wheel_side;
    let alpha = T_E / j_ref;
    let s = launch::Open::STATES;
    let rates = op.acceleration.unwrap();
    assert!((rates[state(&s, "speed(engine)")] - alpha).abs() < 1e-10 * alpha);
    assert!((rates[state(&s, "speed(vehicle)")] - g * alpha).abs() < 1e-10 * alpha);
    let loads = [
        (
            "deflection(damper_spring)",
            (T_E - (p.j_e + p.j_cd) * alpha) / p.k_c,
        ),
        (
            "deflection(propshaft)",
            (p.j_fp + sigma * sigma * wheel_side) * rho * alpha / p.k_p,
        ),
        (
            "deflection(half_l)",
            (p.j_w + p.j_v / 2.0) * g * alpha / p.k_hl,
        ),
        ("deflection(tyre_r)", p.j_v / 2.0 * g * alpha / p.k_t),
    ];
    for (name, want) in loads {
        let got = op.x[state(&s, name)];
        assert!((got - want).abs() < 1e-9 * want, "{name}: {got} vs {want}");
    }
}

#[test]
fn at_time_linearises_at_the_state_simulate_reports() {
    let common = [
        "launch",
        "--input",
        "t_e=100",
        "--input",
        "engage=ramp(0,1,0,0.5)",
        "--solver",
        "stiff",
        "--t-end",
        "3",
    ];
    let sim = json(&[&["simulate"], &common[..], &["--times", "2.5", "--json"]].concat());
    let x_sim = nums(&sim["samples"][0]["x"]);
    let lin = json(&[&["linearize"], &common[..], &["--at-time", "2.5", "--json"]].concat());
    let x_lin = nums(&lin["operating_point"]["x"]);
    assert_eq!(lin["operating_point"]["kind"], "time");
    assert_eq!(num(&lin["operating_point"]["t"]), 2.5);
    for (a, b) in x_sim.iter().zip(&x_lin) {
        assert!((a - b).abs() <= 1e-10 * a.abs().max(1.0), "{a} vs {b}");
    }
    // The Jacobian there, in the mode reached, from the library at simulate's state.
    let p = launch::Params::default();
    let x = SVector::<f64, 14>::from_column_slice(&x_sim);
    let u = [100.0, 1.0];
    let mode = gearbox::ModeRequest::none();
    let op = find_operating_point(
        &launch::Open,
        &p,
        &u,
        &OperatingPointOptions {
            kind: OperatingPointKind::State,
            mode,
            at_state: launch::Open::STATES
                .iter()
                .zip(x.iter())
                .map(|(n, v)| (n.to_string(), *v))
                .collect(),
            ..OperatingPointOptions::default()
        },
    )
    .unwrap();
    let want = linearize_at_point(&launch::Open, &p, &op, &["halfshaft_twist_left"]).unwrap();
    let a: Vec<Vec<f64>> = lin["a"].as_array().unwrap().iter().map(nums).collect();
    for (i, row) in a.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            let w = want.ss.a[(i, j)];
            assert!(
                (v - w).abs() <= 1e-10 * w.abs().max(1.0),
                "A[{i},{j}] {v} vs {w}"
            );
        }
    }
}

#[test]
fn the_launch_through_the_commands_in_its_stuck_mode_both_ways() {
    for cmd in [
        &[
            "linearize",
            "launch",
            "--input",
            "t_e=100",
            "--input",
            "engage=1",
            "--json",
        ][..],
        &[
            "bode",
            "launch",
            "--input",
            "t_e=100",
            "--input",
            "engage=1",
            "--json",
            "--output",
            "vehicle_speed",
        ],
        &[
            "sweep", "launch", "--param", "k_p", "--from", "5000", "--to", "20000", "--points",
            "3", "--at", "100", "--input", "engage=1", "--json",
        ],
    ] {
        let found = json(cmd);
        let asked = json(&[cmd, &["--mode", "clutch=stuck"]].concat());
        assert_eq!(found["mode"]["clutch"], "stuck", "{cmd:?}");
        for key in ["poles", "a", "mag_db", "points"] {
            assert_eq!(found.get(key), asked.get(key), "{cmd:?}: {key}");
        }
    }
    // Monte Carlo and sensitivities: the whole report is the same both ways.
    for cmd in [
        &[
            "montecarlo",
            "launch",
            "--samples",
            "6",
            "--vary",
            "k_p=normal(10000,500)",
            "--torque",
            "100",
            "--at",
            "100",
            "--input",
            "engage=1",
            "--solver",
            "stiff",
            "--t-end",
            "1",
            "--output",
            "vehicle_speed",
            "--json",
        ][..],
        &[
            "sensitivity",
            "launch",
            "--input",
            "t_e=100",
            "--input",
            "engage=1",
            "--json",
        ],
    ] {
        let found = json(cmd);
        let asked = json(&[cmd, &["--mode", "clutch=stuck"]].concat());
        assert_eq!(found, asked, "{cmd:?}");
    }
}

#[test]
fn mode_and_operating_point_mistakes_are_one_line_errors() {
    let base = [
        "linearize",
        "launch",
        "--input",
        "t_e=100",
        "--input",
        "engage=1",
    ];
    let e = fails(&[&base[..], &["--mode", "clutsh=stuck"]].concat(), 2);
    assert!(
        e.contains("`clutsh` is not a switching element") && e.contains("clutch"),
        "{e}"
    );
    let e = fails(&[&base[..], &["--mode", "clutch=locked"]].concat(), 2);
    assert!(e.contains("has no phase `locked`"), "{e}");
    // 100 N·m into a clutch of 0.1 × 250 × 1.25 = 31.25 N·m static capacity.
    let e = fails(
        &[
            "linearize",
            "launch",
            "--input",
            "t_e=100",
            "--input",
            "engage=0.1",
            "--mode",
            "clutch=stuck",
        ],
        2,
    );
    assert!(e.contains("cannot be stuck") && e.contains("3.125"), "{e}");
    let e = fails(
        &[&base[..], &["--at-time", "7", "--t-end", "5"]].concat(),
        2,
    );
    assert!(e.contains("--at-time 7 is outside the run [0, 5]"), "{e}");
    let e = fails(&[&base[..], &["--guess", "speed(wheel_x)=3"]].concat(), 2);
    assert!(e.contains("--guess") && e.contains("wheel_x"), "{e}");
}

/// The locked launch derived by hand, in the declaration's states (q1 engine, q2 disc,
/// q3 g_in, q4 fd_pinion, q5 side_l, q6 wheel_l, q7 wheel_r, q8 vehicle, q9–q14 the
/// deflections of damper_spring, propshaft, half_l, half_r, tyre_l, tyre_r): engine and disc
/// turn together (q1 = q2) as one inertia j_e + j_cd.
fn locked_launch_by_hand(p: &launch::Params, q: &[f64; 14], u: &[f64]) -> [f64; 14] {
    let (rho, sigma) = (p.r_1 / p.r_2, p.r_fp / p.r_fr);
    let t_c = p.k_c * q[8] + p.c_c * (q[1] - q[2]);
    let t_p = p.k_p * q[9] + p.c_p * (rho * q[2] - q[3]);
    let w_sr = 2.0 * sigma * q[3] - q[4];
    let t_hl = p.k_hl * q[10] + p.c_h * (q[4] - q[5]);
    let t_hr = p.k_hr * q[11] + p.c_h * (w_sr - q[6]);
    let t_tl = p.k_t * q[12] + p.c_t * (q[5] - q[7]);
    let t_tr = p.k_t * q[13] + p.c_t * (q[6] - q[7]);
    let road = p.c_r * q[7] + p.c_a * q[7] * q[7].abs();
    let engine = (u[0] - p.b_e * q[0] - t_c) / (p.j_e + p.j_cd);
    // The differential block over (Ω_fp, Ω_sl): Ω_case = σΩ_fp, Ω_sr = 2σΩ_fp − Ω_sl.
    let m11 = p.j_fp + sigma * sigma * p.j_d + 4.0 * sigma * sigma * p.j_sg;
    let m12 = -2.0 * sigma * p.j_sg;
    let m22 = 2.0 * p.j_sg;
    let f1 = t_p - 2.0 * sigma * t_hr;
    let f2 = -t_hl + t_hr;
    let det = m11 * m22 - m12 * m12;
    [
        engine,
        engine,
        (t_c - rho * t_p) / (p.j_g1 + rho * rho * p.j_g2),
        (m22 * f1 - m12 * f2) / det,
        (m11 * f2 - m12 * f1) / det,
        (t_hl - t_tl) / p.j_w,
        (t_hr - t_tr) / p.j_w,
        (t_tl + t_tr - road) / p.j_v,
        q[1] - q[2],
        rho * q[2] - q[3],
        q[4] - q[5],
        w_sr - q[6],
        q[5] - q[7],
        q[6] - q[7],
    ]
}

#[test]
fn a_hand_derivation_of_the_locked_launch_verifies_in_the_stuck_mode() {
    use gearbox::{VerifyOptions, verify_rhs};
    let hand = |p: &launch::Params, q: &[f64; 14], u: &[f64]| locked_launch_by_hand(p, q, u);
    let stuck = VerifyOptions {
        samples: 300,
        mode: vec!["clutch=stuck".into()],
        ..VerifyOptions::default()
    };
    let report = verify_rhs(&launch::Open, hand, &stuck).unwrap();
    assert!(report.ok().is_ok(), "{report}");
    // In the natural mode the clutch slips, and the locked derivation does not hold.
    let natural = VerifyOptions {
        samples: 50,
        ..VerifyOptions::default()
    };
    let report = verify_rhs(&launch::Open, hand, &natural).unwrap();
    assert!(report.ok().is_err());
    let bad = VerifyOptions {
        mode: vec!["clutch=glued".into()],
        ..VerifyOptions::default()
    };
    assert!(verify_rhs(&launch::Open, hand, &bad).is_err());
}

#[test]
fn equations_in_the_stuck_mode_show_the_constraint() {
    let out = crate::common::cli::succeeds(&["equations", "launch", "--mode", "clutch=stuck"]);
    assert!(out.contains("in the mode clutch stuck"), "{out}");
    assert!(out.contains("constraint q1 - q2 = 0"), "{out}");
    let natural = crate::common::cli::succeeds(&["equations", "launch"]);
    assert!(natural.contains("switching torques are not in the lines above"));
    assert!(natural.contains("torque(clutch) along slip q1 - q2  (acts on q1: -1, q2: +1)"));
    let j = json(&["equations", "launch", "--mode", "clutch=forward", "--json"]);
    assert_eq!(j["mode"]["clutch"], "forward");
    assert_eq!(j["switching"][0]["slip"], "q1 - q2");
}

#[test]
fn sensitivities_of_the_locked_launch_match_central_differences_of_the_hand_model() {
    let p = launch::Params::default();
    let (s, mode) = gearbox::modal_sensitivity_in(
        &launch::Open,
        &p,
        &[T_E, 1.0],
        &ModeRequest::none(),
        &gearbox::SensitivityOptions::default(),
    )
    .unwrap();
    assert_eq!(mode.phase(0), gearbox::Phase::Stuck);
    let i_v = launch::Open::STATES
        .iter()
        .position(|s| *s == "speed(vehicle)")
        .unwrap();
    let speed = |c_a: f64| {
        let q = launch::Params { c_a, ..p.clone() };
        vehicle_speed(&q, &locked(&q))
    };
    let h = 1e-6 * p.c_a;
    let fd = (speed(p.c_a + h) - speed(p.c_a - h)) / (2.0 * h);
    let (_, dx) = s.dx.iter().find(|(n, _)| *n == "c_a").unwrap();
    assert!(
        (dx[i_v] - fd).abs() < 1e-6 * fd.abs(),
        "{} vs {fd}",
        dx[i_v]
    );
    // The shuffle mode's ωn against the hand model's poles at k_t ± h.
    let shuffle = |k_t: f64| {
        let q = launch::Params { k_t, ..p.clone() };
        let (a, _) = hand_state_space(&q, &locked(&q));
        sorted_poles(&a)
            .into_iter()
            .filter(|z| z.im > 1.0)
            .map(|z| z.norm())
            .fold(f64::INFINITY, f64::min)
    };
    let h = 1e-5 * p.k_t;
    let fd = (shuffle(p.k_t + h) - shuffle(p.k_t - h)) / (2.0 * h);
    let md = s
        .modes
        .iter()
        .filter(|m| m.pole.im > 1.0)
        .min_by(|a, b| a.wn.total_cmp(&b.wn))
        .unwrap();
    let k = s.param_index("k_t").unwrap();
    assert!(
        (md.dwn[k] - fd).abs() < 1e-5 * fd.abs(),
        "{} vs {fd}",
        md.dwn[k]
    );
}
