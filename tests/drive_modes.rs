//! The modes and the Campbell diagram of the tiltrotor drive in the mode of its powered trim
//! (both freewheels engaged), and Campbell diagrams in a mode through the command line,
//! against mass and stiffness matrices built here by hand from the parameters.
//!
//! Coordinates by hand: one angle per constraint block, each gear measured in the direction
//! its mesh drives it (docs/mathematics.md §2, so a rigid mesh rolls as rₐθₐ = r_bθ_b and a
//! compliant one deflects by rₐθₐ − r_bθ_b). An engaged freewheel holds its engine and its
//! gearbox input together, so they are one block. A planetary set with its ring fixed rolls
//! as r_s(Ω_s − Ω_c) = −r_p(Ω_p − Ω_c), r_rΩ_c = r_p(Ω_p − Ω_c) (the planets' absolute
//! speeds), its planets orbit at r_c = (r_s + r_r)/2 with mass m_p, and a compliant one
//! acts along the lines of action on the base radii r·cos α, α = 20°. A chain of N lumps
//! has N + 1 springs of (N + 1)·k. Then M is the kinetic energy's matrix and
//! K = Σ k·wᵀw over the springs; the frequencies are √eig(M^{-1/2} K M^{-1/2})/2π.

use gearbox::drive_study::{self, Setup};
use gearbox::models::tiltrotor_drive::Params;
use gearbox::nalgebra::{DMatrix, SymmetricEigen};

use crate::common::{json, num, nums};

/// Undamped frequencies (Hz) of `K φ = ω² M φ`, ascending, the rigid-body ones (below
/// `1e-12` of the largest eigenvalue) left out.
fn elastic_hz(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let e = SymmetricEigen::new(m.clone());
    let inv_sqrt = &e.eigenvectors
        * DMatrix::from_diagonal(&e.eigenvalues.map(|v| 1.0 / v.sqrt()))
        * e.eigenvectors.transpose();
    let a = &inv_sqrt * k * &inv_sqrt;
    let a = (&a + a.transpose()) * 0.5;
    let mut w2: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().copied().collect();
    w2.sort_by(f64::total_cmp);
    let top = w2[n - 1];
    w2.iter()
        .filter(|&&v| v > 1e-12 * top)
        .map(|v| v.sqrt() / std::f64::consts::TAU)
        .collect()
}

/// M and K over named coordinates: inertias on the diagonal (or blocks), springs `k·wᵀw`.
struct Network {
    names: Vec<String>,
    m: DMatrix<f64>,
    k: DMatrix<f64>,
}

impl Network {
    fn new<S: AsRef<str>>(bodies: &[(S, f64)]) -> Self {
        let n = bodies.len();
        let m = DMatrix::from_fn(n, n, |i, j| if i == j { bodies[i].1 } else { 0.0 });
        Network {
            names: bodies.iter().map(|b| b.0.as_ref().to_string()).collect(),
            m,
            k: DMatrix::zeros(n, n),
        }
    }
    fn at(&self, name: &str) -> usize {
        self.names.iter().position(|n| *n == name).unwrap()
    }
    /// A spring of stiffness `k` on the deflection `Σ c·θ_name`.
    fn spring(&mut self, k: f64, w: &[(&str, f64)]) {
        for &(a, ca) in w {
            for &(b, cb) in w {
                let (i, j) = (self.at(a), self.at(b));
                self.k[(i, j)] += k * ca * cb;
            }
        }
    }
    /// A shaft of stiffness `k` from `a` to `b`.
    fn shaft(&mut self, k: f64, a: &str, b: &str) {
        self.spring(k, &[(a, 1.0), (b, -1.0)]);
    }
    /// A chain of three lumps through `nodes` (its ends and lumps): four springs of 4·k_ic.
    fn chain(&mut self, p: &Params, nodes: [&str; 5]) {
        for w in nodes.windows(2) {
            self.shaft(4.0 * p.k_ic, w[0], w[1]);
        }
    }
    fn hz(&self) -> Vec<f64> {
        elastic_hz(&self.m, &self.k)
    }
}

/// The planetary's radii: planet r_p = (r_r − r_s)/2, carrier r_c = r_s + r_p.
fn planet_radii(p: &Params) -> (f64, f64) {
    let rp = 0.5 * (p.r_r - p.r_s);
    (rp, p.r_s + rp)
}

/// Speeds per input-pinion speed in the rigid gearbox: gear 1, gear 2, carrier, planet,
/// tilt-axis gear.
fn rigid_ratios(p: &Params) -> [f64; 5] {
    let g1 = p.r_in / p.r_g1;
    let g2 = g1 * p.r_p2 / p.r_g2;
    let c = g2 * p.r_s / (p.r_s + p.r_r);
    let (rp, _) = planet_radii(p);
    let planet = c - p.r_s * (g2 - c) / rp;
    [g1, g2, c, planet, p.r_in / p.r_t]
}

/// The rigid variant with both freewheels engaged (`engaged`) or open (each engine its own
/// body, turning freely).
fn rigid_by_hand(p: &Params, engaged: bool) -> Network {
    let [g1, g2, c, pl, t] = rigid_ratios(p);
    let (_, rc) = planet_radii(p);
    let gearbox = p.j_in
        + p.j_g1 * g1 * g1
        + p.j_g2 * g2 * g2
        + (p.j_c + 4.0 * p.m_p * rc * rc) * c * c
        + 4.0 * p.j_p * pl * pl
        + p.j_t * t * t;
    let side = if engaged { gearbox + p.j_e } else { gearbox };
    let lump = p.j_ic / 3.0;
    let mut bodies = vec![
        ("L", side),
        ("R", side),
        ("rotor_l", p.j_rot),
        ("rotor_r", p.j_rot),
        ("icl1", lump),
        ("icl2", lump),
        ("icl3", lump),
        ("mid", 2.0 * p.j_m),
        ("icr1", lump),
        ("icr2", lump),
        ("icr3", lump),
    ];
    if !engaged {
        bodies.extend([("engine_l", p.j_e), ("engine_r", p.j_e)]);
    }
    let mut n = Network::new(&bodies);
    n.spring(p.k_mast, &[("L", c), ("rotor_l", -1.0)]);
    n.spring(p.k_mast, &[("R", c), ("rotor_r", -1.0)]);
    // The take-off gears turn at t × their input: the chain runs from t·θ_L to t·θ_R
    // through its lumps and the mid-wing block.
    let kc = 4.0 * p.k_ic;
    n.spring(kc, &[("L", t), ("icl1", -1.0)]);
    for (a, b) in [
        ("icl1", "icl2"),
        ("icl2", "icl3"),
        ("icl3", "mid"),
        ("mid", "icr1"),
        ("icr1", "icr2"),
        ("icr2", "icr3"),
    ] {
        n.shaft(kc, a, b);
    }
    n.spring(kc, &[("icr3", 1.0), ("R", -t)]);
    n
}

/// One side of the compliant gearbox (`s` = "l" or "r"), its engine on the input.
fn compliant_side(p: &Params, s: &str) -> Vec<(String, f64)> {
    let (_, rc) = planet_radii(p);
    let name = |b: &str| format!("{b}_{s}");
    let mut v = vec![
        (name("input"), p.j_e + p.j_in),
        (name("gear1"), p.j_g1),
        (name("gear2"), p.j_g2),
        (name("mast"), p.j_c + 4.0 * p.m_p * rc * rc),
        (name("tilt"), p.j_t),
        (name("rotor"), p.j_rot),
    ];
    for k in 1..=4 {
        v.push((name(&format!("p{k}")), p.j_p));
    }
    v
}

/// The springs of one compliant side.
fn compliant_springs(n: &mut Network, p: &Params, s: &str) {
    let b = |x: &str| format!("{x}_{s}");
    let (rp, rc) = planet_radii(p);
    let ca = (20.0f64).to_radians().cos();
    let (i, g1, g2, c) = (b("input"), b("gear1"), b("gear2"), b("mast"));
    n.spring(p.k_mesh, &[(&i, p.r_in), (&g1, -p.r_g1)]);
    n.spring(p.k_mesh, &[(&g1, p.r_p2), (&g2, -p.r_g2)]);
    n.spring(p.k_mesh, &[(&i, p.r_in), (&b("tilt"), -p.r_t)]);
    n.shaft(p.k_mast, &c, &b("rotor"));
    for k in 1..=4 {
        let pl = b(&format!("p{k}"));
        // Sun–planet: r_s θ_s + r_p θ_p − r_c θ_c; ring (fixed)–planet: −r_p θ_p − r_c θ_c.
        n.spring(
            p.k_mesh,
            &[(&g2, ca * p.r_s), (&pl, ca * rp), (&c, -ca * rc)],
        );
        n.spring(p.k_mesh, &[(&pl, -ca * rp), (&c, -ca * rc)]);
    }
}

/// The compliant variant with both freewheels engaged.
fn compliant_by_hand(p: &Params) -> Network {
    let lump = p.j_ic / 3.0;
    let mut bodies = compliant_side(p, "l");
    bodies.extend(compliant_side(p, "r"));
    for (b, j) in [
        ("icl1", lump),
        ("icl2", lump),
        ("icl3", lump),
        ("mid_l", p.j_m),
        ("mid_r", p.j_m),
        ("icr1", lump),
        ("icr2", lump),
        ("icr3", lump),
    ] {
        bodies.push((b.to_string(), j));
    }
    let mut n = Network::new(&bodies);
    compliant_springs(&mut n, p, "l");
    compliant_springs(&mut n, p, "r");
    n.chain(p, ["tilt_l", "icl1", "icl2", "icl3", "mid_l"]);
    n.spring(p.k_mesh, &[("mid_l", p.r_m), ("mid_r", -p.r_m)]);
    n.chain(p, ["mid_r", "icr1", "icr2", "icr3", "tilt_r"]);
    n
}

/// The orders per rotor revolution, by the names the Campbell diagram gives them: each
/// shaft group's speed and each mesh's tooth-passing rate over the rotor's (the carrier's).
fn orders_by_hand(p: &Params) -> Vec<(&'static str, f64)> {
    let [g1, g2, c, pl, t] = rigid_ratios(p);
    let per = |r: f64| r / c;
    vec![
        ("shaft(rotor_l, rotor_r, mast_l, mast_r)", 1.0),
        (
            "shaft(final_l_p1, final_l_p2, final_l_p3, final_l_p4, final_r_p1, final_r_p2, final_r_p3, final_r_p4)",
            per(pl).abs(),
        ),
        ("shaft(gear2_l, gear2_r)", per(g2)),
        ("shaft(gear1_l, gear1_r)", per(g1)),
        (
            "shaft(tilt_l, mid_l, mid_r, tilt_r, ic_l_1, ic_l_2, ic_l_3, ic_r_1, ic_r_2, ic_r_3)",
            per(t),
        ),
        ("shaft(engine_l, input_l, engine_r, input_r)", per(1.0)),
        ("mesh(bevel_l)", p.z_in * per(1.0)),
        ("mesh(spur_l)", p.z_p2 * per(g1)),
        // The sun's teeth pass the planets at z_s·(Ω_s − Ω_c).
        ("mesh(final_l)", p.z_s * per(g2 - c)),
        ("mesh(tilt_gear_l)", p.z_in * per(1.0)),
        ("mesh(midwing)", p.z_m * per(t)),
        ("mesh(tilt_gear_r)", p.z_in * per(1.0)),
        ("mesh(bevel_r)", p.z_in * per(1.0)),
        ("mesh(spur_r)", p.z_p2 * per(g1)),
        ("mesh(final_r)", p.z_s * per(g2 - c)),
    ]
}

fn assert_same_hz(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= 1e-7 * w, "{what}: {got:?} vs {want:?}");
    }
}

#[test]
fn the_trim_modes_are_those_of_the_drive_with_both_freewheels_engaged() {
    let p = Params::default();
    let s = drive_study::run(&p, &Setup::default()).unwrap();
    let rigid = &s.modes[0];
    let compliant = &s.modes[1];
    assert_eq!((rigid.variant, compliant.variant), ("rigid", "compliant"));
    for md in [rigid, compliant] {
        assert_eq!(md.mode["fw_l"], "stuck", "{}", md.mode_text);
        assert_eq!(md.mode["fw_r"], "stuck", "{}", md.mode_text);
    }
    assert_same_hz(&rigid.undamped_hz, &rigid_by_hand(&p, true).hz(), "rigid");
    assert_same_hz(
        &compliant.undamped_hz,
        &compliant_by_hand(&p).hz(),
        "compliant",
    );
    // The damped column is Im λ/2π, as the Campbell diagram plots, beside |λ|/2π.
    for d in &rigid.damped {
        assert!((d.hz - d.im / std::f64::consts::TAU).abs() <= 1e-12 * d.natural_hz);
        assert!(
            (d.natural_hz - d.re.hypot(d.im) / std::f64::consts::TAU).abs() <= 1e-12 * d.natural_hz
        );
    }
    // The engines-detached modes appear only when asked for.
    assert!(s.requested_modes.is_empty());
    let open = rigid_by_hand(&p, false).hz();
    assert!(
        (rigid.undamped_hz[1] - open[1]).abs() > 0.1 * open[1],
        "{:?} vs the engines detached {open:?}",
        rigid.undamped_hz
    );
}

#[test]
fn the_engines_detached_modes_are_given_by_mode() {
    let p = Params::default();
    let setup = Setup {
        mode: vec!["fw_l=backward".into(), "fw_r=backward".into()],
        ..Setup::default()
    };
    let s = drive_study::run(&p, &setup).unwrap();
    let r = &s.requested_modes[0];
    assert_eq!(r.variant, "rigid");
    assert_eq!(r.mode["fw_l"], "backward");
    assert_same_hz(&r.undamped_hz, &rigid_by_hand(&p, false).hz(), "detached");
    // The trim's own modes are unchanged by the request.
    assert_same_hz(
        &s.modes[0].undamped_hz,
        &rigid_by_hand(&p, true).hz(),
        "trim",
    );
    let bad = Setup {
        mode: vec!["fw_x=stuck".into()],
        ..Setup::default()
    };
    assert!(matches!(
        drive_study::run(&p, &bad),
        Err(drive_study::DriveError::Mode(_))
    ));
}

#[test]
fn every_campbell_crossing_is_an_engaged_mode_meeting_an_order() {
    let p = Params::default();
    let setup = Setup::default();
    let s = drive_study::run(&p, &setup).unwrap();
    let c = &s.campbell;
    let (_, text) = drive_study::compliant_mode(&c.mode);
    assert_eq!(text, "fw_l stuck, fw_r stuck");
    assert!(c.failed.is_empty(), "{:?}", c.failed);
    assert_eq!(c.points.len(), setup.campbell_points);
    let hz = compliant_by_hand(&p).hz();
    assert_same_hz(&c.undamped_hz, &hz, "Campbell");
    let orders = orders_by_hand(&p);
    assert_eq!(c.excitations.len(), orders.len());
    for (e, (name, o)) in c.excitations.iter().zip(&orders) {
        assert_eq!(e.name, *name);
        // (the orders come from the mode's rigid-body rotation, an eigenvector)
        assert!(
            (e.order - o).abs() <= 1e-9 * o,
            "{}: {} vs {o}",
            e.name,
            e.order
        );
    }
    // The first harmonic of each order meets each mode at n = 60·f/o.
    let (lo, hi) = setup.campbell_range;
    let mut want: Vec<(&str, f64)> = Vec::new();
    for (name, o) in &orders {
        for f in &hz {
            let n = 60.0 * f / o;
            if (lo..=hi).contains(&n) {
                want.push((name, n));
            }
        }
    }
    let key = |a: &(&str, f64), b: &(&str, f64)| a.0.cmp(b.0).then(a.1.total_cmp(&b.1));
    want.sort_by(key);
    let mut got: Vec<(&str, f64)> = c
        .crossings
        .iter()
        .map(|x| (x.excitation.as_str(), x.speed_rpm))
        .collect();
    got.sort_by(key);
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g.0, w.0);
        assert!((g.1 - w.1).abs() <= 1e-6 * w.1, "{g:?} vs {w:?}");
    }
}

/// The launch train (models/src/launch_train.rs, `open`) with its clutch stuck: engine and
/// disc one block, the gear pair one, the final drive with the open differential's case
/// and side gears a block of two speeds (the case at the sides' mean).
fn launch_stuck_by_hand() -> Vec<f64> {
    let (j_e, j_cd, j_g1, j_g2, r_1, r_2) = (0.2, 0.01, 0.005, 0.003, 0.03, 0.05);
    let (j_fp, r_fp, j_d, r_fr, j_sg) = (0.002, 0.025, 0.05, 0.0975, 0.002);
    let (k_c, k_p, k_h, j_w, k_t, j_v) = (1000.0, 10000.0, 5000.0, 1.2, 20000.0, 135.0);
    let g = r_1 / r_2;
    let f = r_fr / r_fp;
    let mut n = Network::new(&[
        ("engine", j_e + j_cd),
        ("g_in", j_g1 + j_g2 * g * g),
        ("side_l", j_sg),
        ("side_r", j_sg),
        ("wheel_l", j_w),
        ("wheel_r", j_w),
        ("vehicle", j_v),
    ]);
    // The case and the pinion turn at (θ_l + θ_r)/2 and f·(θ_l + θ_r)/2.
    let jc = 0.25 * (j_d + j_fp * f * f);
    let (l, r) = (n.at("side_l"), n.at("side_r"));
    for (a, b) in [(l, l), (l, r), (r, l), (r, r)] {
        n.m[(a, b)] += jc;
    }
    n.shaft(k_c, "engine", "g_in");
    n.spring(
        k_p,
        &[("g_in", g), ("side_l", -0.5 * f), ("side_r", -0.5 * f)],
    );
    n.shaft(k_h, "side_l", "wheel_l");
    n.shaft(k_h, "side_r", "wheel_r");
    n.shaft(k_t, "wheel_l", "vehicle");
    n.shaft(k_t, "wheel_r", "vehicle");
    n.hz()
}

#[test]
fn campbell_of_the_launch_in_its_stuck_clutch_mode_found_or_given() {
    let args = |extra: &[&'static str]| {
        let mut v = vec![
            "campbell",
            "launch",
            "--speed-of",
            "engine",
            "--range",
            "0..3000",
            "--points",
            "7",
            "--input",
            "engage=1",
            "--json",
        ];
        v.extend_from_slice(extra);
        v
    };
    let found = json(&args(&[]));
    let given = json(&args(&["--mode", "clutch=stuck"]));
    assert_eq!(found["mode"]["clutch"], "stuck");
    for key in ["mode", "undamped_hz", "excitations", "points", "crossings"] {
        assert_eq!(found[key], given[key], "{key}");
    }
    assert_eq!(found["points"].as_array().unwrap().len(), 7);
    assert!(found["failed"].as_array().unwrap().is_empty());
    let hz = nums(&found["undamped_hz"]);
    assert_same_hz(&hz, &launch_stuck_by_hand(), "launch, clutch stuck");
    // One rigid-body rotation in the mode: the engine's block turns at order 1, the gear
    // output at r_1/r_2, the wheels at r_1/r_2 · r_fp/r_fr.
    let orders: Vec<f64> = found["excitations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| num(&e["order"]))
        .collect();
    let want = [0.6 * 0.025 / 0.0975, 0.6, 1.0];
    assert_eq!(orders.len(), 3, "{orders:?}");
    for (o, w) in orders.iter().zip(want) {
        assert!((o - w).abs() <= 1e-9 * w, "{orders:?}");
    }
    // At 0 rpm the point is the rest state, held by no torque.
    let p0 = &found["points"][0];
    assert_eq!((num(&p0["rpm"]), num(&p0["drive"])), (0.0, 0.0));
}

#[test]
fn campbell_from_zero_rpm() {
    let v = json(&[
        "campbell",
        "planetary",
        "--variant",
        "compliant",
        "--speed-of",
        "sun",
        "--range",
        "0..40000",
        "--points",
        "5",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    assert_eq!(num(&points[0]["rpm"]), 0.0);
    assert!(!nums(&points[0]["damped_hz"]).is_empty());
    // Every crossing within the range, the lowest mode's with the mesh's third harmonic
    // (order 20) at 60·f/60 = f rpm among them.
    let f0 = nums(&v["undamped_hz"])[0];
    let xs = v["crossings"].as_array().unwrap();
    assert!(xs.iter().any(|x| x["excitation"] == "mesh(stage)"
        && num(&x["harmonic"]) == 3.0
        && (num(&x["speed_rpm"]) - f0).abs() <= 1e-9 * f0));
    for x in xs {
        assert!((0.0..=40000.0).contains(&num(&x["speed_rpm"])));
    }
    let e = crate::common::fails(
        &[
            "campbell",
            "planetary",
            "--speed-of",
            "sun",
            "--range=-5..10",
        ],
        2,
    );
    assert!(e.contains("≥ 0"), "{e}");
}
