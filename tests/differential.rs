//! Differentials and spring loops against hand derivations: the open differential's equal
//! torque split and its wheels-against-each-other mode, the locked one, two shafts in
//! parallel, and the `driveline` model's `open` (13 states) and `locked` (11 states, its
//! springs closing a loop) variants written out by hand.

use gearbox::models::driveline;
use gearbox::verify::{VerifyOptions, verify_rhs};
use gearbox::{Model, Normalization, ParamSet, energy_residual, undamped_modes};

use crate::common::assert_close;

gearbox::gear_train! {
    /// A differential driven at its case, each side gear on a spring to ground.
    pub train diff_test {
        param j_d = 0.3;
        param j_l = 0.02;
        param j_r = 0.05;
        param k = 400.0;
        input t;
        body case { inertia: j_d }
        body left { inertia: j_l }
        body right { inertia: j_r }
        differential d { case: case, left: left, right: right, open, locked }
        shaft sl: left -> ground { stiffness: k }
        shaft sr: right -> ground { stiffness: k }
        torque t -> case;
        output spread = speed(left) - speed(right);
        output case_speed = speed(case);
    }
}

#[test]
fn open_differential_splits_the_torque_equally() {
    use diff_test::Open;
    // Coordinates: the case and the left side (the right one is 2 Ω_case − Ω_left).
    assert_eq!(Open::STATES[..2], ["speed(case)", "speed(left)"]);
    let p = diff_test::Params::default();
    let v = p.values();
    // At rest, a torque T on the case: with Ω_r = 2Ω_c − Ω_l the kinetic energy is
    // ½[J_d Ω_c² + J_l Ω_l² + J_r (2Ω_c − Ω_l)²], so M = [[J_d + 4J_r, −2J_r], [−2J_r, J_l + J_r]]
    // and F = [T, 0]. The case passes on T − J_d Ω̇_c, and each side gear gets half of it:
    // J_l Ω̇_l = J_r Ω̇_r = (T − J_d Ω̇_c)/2, whatever the side inertias.
    let t = 3.0;
    let x = [0.0; 4];
    let d = Open.rhs(&v, &x, &[t]);
    let m = [
        [p.j_d + 4.0 * p.j_r, -2.0 * p.j_r],
        [-2.0 * p.j_r, p.j_l + p.j_r],
    ];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let (a_case, a_left) = (m[1][1] * t / det, -m[1][0] * t / det);
    assert_close(d[0], a_case, 1e-14, a_case, "case acceleration");
    assert_close(d[1], a_left, 1e-14, a_left, "left acceleration");
    let a_right = 2.0 * d[0] - d[1];
    let half = (t - p.j_d * d[0]) / 2.0;
    assert_close(p.j_l * d[1], half, 1e-14, t, "torque on the left side gear");
    assert_close(
        p.j_r * a_right,
        half,
        1e-14,
        t,
        "torque on the right side gear",
    );
    let s = Open.structure(&v);
    for (i, row) in m.iter().enumerate() {
        for (j, &mij) in row.iter().enumerate() {
            assert_close(s.mass[(i, j)], mij, 1e-14, 1.0, "mass matrix");
        }
    }
}

gearbox::gear_train! {
    /// An open differential with equal sides on equal springs: the symmetric and the
    /// antisymmetric mode.
    pub train diff_sym {
        param j_d = 0.3;
        param j_s = 0.04;
        param k = 400.0;
        input t;
        body case { inertia: j_d }
        body left { inertia: j_s }
        body right { inertia: j_s }
        differential d { case: case, left: left, right: right, open, locked }
        shaft sl: left -> ground { stiffness: k }
        shaft sr: right -> ground { stiffness: k }
        torque t -> case;
    }
}

#[test]
fn wheels_against_each_other_with_the_case_still() {
    let p = diff_sym::Params::default();
    let v = p.values();
    let modal = undamped_modes(&diff_sym::Open.structure(&v), Normalization::MaxAbs).unwrap();
    // Coordinates (Ω_case, Ω_left). The antisymmetric mode Ω_l = −Ω_r has the case still
    // (Ω_c = (Ω_l + Ω_r)/2 = 0) and ω² = k/J_s; the symmetric one (Ω_l = Ω_r = Ω_c) has
    // ω² = 2k/(J_d + 2J_s).
    let anti = (p.k / p.j_s).sqrt();
    let sym = (2.0 * p.k / (p.j_d + 2.0 * p.j_s)).sqrt();
    let mut ws: Vec<f64> = modal.modes.iter().map(|m| m.omega).collect();
    ws.sort_by(f64::total_cmp);
    assert_close(ws[0], sym, 1e-12, sym, "symmetric mode");
    assert_close(ws[1], anti, 1e-12, anti, "antisymmetric mode");
    let m = modal
        .modes
        .iter()
        .find(|m| (m.omega - anti).abs() < 1e-9 * anti)
        .unwrap();
    assert!(m.shape[0].abs() < 1e-12, "the case moves: {:?}", m.shape);
    // The locked differential: one body J_d + 2J_s on two springs, ω² = 2k/(J_d + 2J_s).
    let locked = undamped_modes(&diff_sym::Locked.structure(&v), Normalization::MaxAbs).unwrap();
    assert_eq!(locked.modes.len(), 1);
    assert_close(locked.modes[0].omega, sym, 1e-12, sym, "locked mode");
    assert_eq!(diff_sym::Locked::STATES[0], "speed(case)");
}

gearbox::gear_train! {
    /// Two shafts in parallel between a grounded hub and a rotor.
    pub train parallel {
        param j_a = 0.5;
        param j_b = 0.2;
        param k0 = 800.0;
        param k1 = 300.0;
        param k2 = 500.0;
        param c2 = 0.7;
        input t;
        body a { inertia: j_a }
        body b { inertia: j_b }
        shaft s0: a -> ground { stiffness: k0 }
        shaft s1: a -> b { stiffness: k1 }
        shaft s2: a -> b { stiffness: k2, damping: c2 }
        torque t -> a;
        output twist2 = deflection(s2);
    }
}

gearbox::gear_train! {
    /// The same with one shaft of the summed stiffness.
    pub train single {
        param j_a = 0.5;
        param j_b = 0.2;
        param k0 = 800.0;
        param k = 800.0;
        param c = 0.7;
        input t;
        body a { inertia: j_a }
        body b { inertia: j_b }
        shaft s0: a -> ground { stiffness: k0 }
        shaft s1: a -> b { stiffness: k, damping: c }
        torque t -> a;
    }
}

#[test]
fn two_shafts_in_parallel_equal_one_of_the_summed_stiffness() {
    use parallel::Default as Par;
    // A loop: s2's deflection equals s1's, so it is not a state.
    assert_eq!(
        Par::STATES,
        ["speed(a)", "speed(b)", "deflection(s0)", "deflection(s1)"]
    );
    let pv = parallel::Params::default().values();
    let sv = single::Params::default().values();
    for x in [[1.0, -2.0, 0.01, 0.03], [0.0, 3.0, -0.2, 0.1]] {
        let f = Par.rhs(&pv, &x, &[2.0]);
        let g = single::Default.rhs(&sv, &x, &[2.0]);
        for i in 0..4 {
            assert_close(f[i], g[i], 1e-14, 1.0, "parallel vs single");
        }
        // Energy ½k1 d² + ½k2 d² = ½(k1 + k2) d², and the identity holds with the loop.
        assert_close(
            Par.energy(&pv, &x),
            single::Default.energy(&sv, &x),
            1e-14,
            1.0,
            "energy",
        );
        let (r, scale) = energy_residual(&Par, &pv, &nalgebra::SVector::from(x), &[2.0]);
        assert!(r.abs() < 1e-12 * scale, "energy residual {r} of {scale}");
        assert_close(Par.output(0, &pv, &x), x[3], 1e-15, 1.0, "deflection of s2");
    }
    let e = Par.equations();
    assert!(
        e.definitions
            .iter()
            .any(|d| d.starts_with("deflection(s2) = q4")),
        "{:?}",
        e.definitions
    );
    // The modes: both springs count in K.
    let w1: Vec<f64> = undamped_modes(&Par.structure(&pv), Normalization::MaxAbs)
        .unwrap()
        .modes
        .iter()
        .map(|m| m.omega)
        .collect();
    let w2: Vec<f64> = undamped_modes(&single::Default.structure(&sv), Normalization::MaxAbs)
        .unwrap()
        .modes
        .iter()
        .map(|m| m.omega)
        .collect();
    for (a, b) in w1.iter().zip(&w2) {
        assert_close(*a, *b, 1e-12, *b, "mode frequency");
    }
}

/// The driveline's parameters by name (declaration order).
#[allow(dead_code)]
struct D {
    j_e: f64,
    b_e: f64,
    k_c: f64,
    c_c: f64,
    j_g1: f64,
    r_1: f64,
    j_g2: f64,
    r_2: f64,
    k_p: f64,
    c_p: f64,
    j_fp: f64,
    r_fp: f64,
    j_d: f64,
    r_fr: f64,
    j_sg: f64,
    k_hl: f64,
    k_hr: f64,
    c_h: f64,
    j_w: f64,
    k_t: f64,
    c_t: f64,
    j_v: f64,
    c_r: f64,
    c_a: f64,
}

impl D {
    fn of(p: &[f64]) -> D {
        D {
            j_e: p[0],
            b_e: p[1],
            k_c: p[2],
            c_c: p[3],
            j_g1: p[4],
            r_1: p[5],
            j_g2: p[6],
            r_2: p[7],
            k_p: p[8],
            c_p: p[9],
            j_fp: p[10],
            r_fp: p[11],
            j_d: p[12],
            r_fr: p[13],
            j_sg: p[14],
            k_hl: p[15],
            k_hr: p[16],
            c_h: p[17],
            j_w: p[18],
            k_t: p[19],
            c_t: p[20],
            j_v: p[21],
            c_r: p[22],
            c_a: p[23],
        }
    }
}

/// The open variant by hand. States [Ω_e, Ω_g1, Ω_fp, Ω_sl, Ω_wl, Ω_wr, Ω_v, d_c, d_p, d_hl,
/// d_hr, d_tl, d_tr]. Gearbox: Ω_g2 = ρ2 Ω_g1, ρ2 = r_1/r_2; final drive: Ω_case = ρd Ω_fp,
/// ρd = r_fp/r_fr; open differential: Ω_sr = 2Ω_case − Ω_sl. The block (fp, sl) has the
/// kinetic energy ½[J_fp Ω_fp² + J_d ρd² Ω_fp² + J_sg Ω_sl² + J_sg (2ρd Ω_fp − Ω_sl)²], so
/// M = [[J_fp + J_d ρd² + 4J_sg ρd², −2J_sg ρd], [−2J_sg ρd, 2J_sg]] and the half shafts
/// act on it with F_fp = T_p − 2ρd T_hr, F_sl = −T_hl + T_hr.
pub fn open_by_hand(p: &[f64], x: &[f64; 13], u: &[f64]) -> [f64; 13] {
    let d = D::of(p);
    let [we, wg, wfp, wsl, wwl, wwr, wv, dc, dp, dhl, dhr, dtl, dtr] = *x;
    let (r2, rd) = (d.r_1 / d.r_2, d.r_fp / d.r_fr);
    let wsr = 2.0 * rd * wfp - wsl;
    let t_c = d.k_c * dc + d.c_c * (we - wg);
    let t_p = d.k_p * dp + d.c_p * (r2 * wg - wfp);
    let t_hl = d.k_hl * dhl + d.c_h * (wsl - wwl);
    let t_hr = d.k_hr * dhr + d.c_h * (wsr - wwr);
    let t_tl = d.k_t * dtl + d.c_t * (wwl - wv);
    let t_tr = d.k_t * dtr + d.c_t * (wwr - wv);
    let m11 = d.j_fp + d.j_d * rd * rd + 4.0 * d.j_sg * rd * rd;
    let m12 = -2.0 * d.j_sg * rd;
    let m22 = 2.0 * d.j_sg;
    let (f1, f2) = (t_p - 2.0 * rd * t_hr, -t_hl + t_hr);
    let det = m11 * m22 - m12 * m12;
    [
        (u[0] - d.b_e * we - t_c) / d.j_e,
        (t_c - r2 * t_p) / (d.j_g1 + d.j_g2 * r2 * r2),
        (m22 * f1 - m12 * f2) / det,
        (m11 * f2 - m12 * f1) / det,
        (t_hl - t_tl) / d.j_w,
        (t_hr - t_tr) / d.j_w,
        (t_tl + t_tr - d.c_r * wv - d.c_a * wv * wv.abs()) / d.j_v,
        we - wg,
        r2 * wg - wfp,
        wsl - wwl,
        wsr - wwr,
        wwl - wv,
        wwr - wv,
    ]
}

/// The locked variant by hand. States [Ω_e, Ω_g1, Ω_fp, Ω_wl, Ω_wr, Ω_v, d_c, d_p, d_hl,
/// d_hr, d_tl]: both side gears turn with the case (ρd Ω_fp), so the two half shafts, the
/// two tyres and the vehicle close a loop and the right tyre's deflection is
/// d_tr = d_hl − d_hr + d_tl (the angles of the sides being equal).
pub fn locked_by_hand(p: &[f64], x: &[f64; 11], u: &[f64]) -> [f64; 11] {
    let d = D::of(p);
    let [we, wg, wfp, wwl, wwr, wv, dc, dp, dhl, dhr, dtl] = *x;
    let (r2, rd) = (d.r_1 / d.r_2, d.r_fp / d.r_fr);
    let dtr = dhl - dhr + dtl;
    let ws = rd * wfp;
    let t_c = d.k_c * dc + d.c_c * (we - wg);
    let t_p = d.k_p * dp + d.c_p * (r2 * wg - wfp);
    let t_hl = d.k_hl * dhl + d.c_h * (ws - wwl);
    let t_hr = d.k_hr * dhr + d.c_h * (ws - wwr);
    let t_tl = d.k_t * dtl + d.c_t * (wwl - wv);
    let t_tr = d.k_t * dtr + d.c_t * (wwr - wv);
    let m_fp = d.j_fp + (d.j_d + 2.0 * d.j_sg) * rd * rd;
    [
        (u[0] - d.b_e * we - t_c) / d.j_e,
        (t_c - r2 * t_p) / (d.j_g1 + d.j_g2 * r2 * r2),
        (t_p - rd * t_hl - rd * t_hr) / m_fp,
        (t_hl - t_tl) / d.j_w,
        (t_hr - t_tr) / d.j_w,
        (t_tl + t_tr - d.c_r * wv - d.c_a * wv * wv.abs()) / d.j_v,
        we - wg,
        r2 * wg - wfp,
        ws - wwl,
        ws - wwr,
        wwl - wv,
    ]
}

#[test]
fn driveline_variants_equal_their_hand_derivations() {
    assert_eq!(driveline::Open::STATES.len(), 13);
    assert_eq!(driveline::Locked::STATES.len(), 11);
    let o = verify_rhs(&driveline::Open, open_by_hand, &VerifyOptions::default()).unwrap();
    assert!(o.passed, "{o}");
    let l = verify_rhs(
        &driveline::Locked,
        locked_by_hand,
        &VerifyOptions::default(),
    )
    .unwrap();
    assert!(l.passed, "{l}");
}

#[test]
fn driveline_wheel_speed_difference_needs_the_open_differential() {
    let v = driveline::Params::default().values();
    // Locked: the wheels are tied to the case through the half shafts; a difference of
    // wheel speeds is the output's own combination of the wheel speeds.
    let mut x = [0.0; 11];
    x[3] = 2.0;
    x[4] = 1.5;
    assert_close(
        driveline::Locked.output(3, &v, &x),
        0.5,
        1e-15,
        1.0,
        "locked",
    );
    // Open: the block (fd_pinion, side_l) has two degrees of freedom.
    let s = driveline::Open.structure(&v);
    assert!(s.mass[(2, 3)] != 0.0, "{:?}", s.mass);
}
