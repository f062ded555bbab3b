//! Planetary gear sets against hand derivations: the speed ratio and the reduced inertia of
//! the `planetary` model, a set with all three members free (its 2×2 mass matrix), the
//! compliant set's mode structure for 3, 4 and 5 planets, and the compliant model's slow
//! modes tending to the rigid one's as the mesh stiffness grows.

use gearbox::models::planetary;
use gearbox::verify::{VerifyOptions, verify_rhs};
use gearbox::{Model, Normalization, ParamSet, undamped_modes};

use crate::common::assert_close;

/// The `planetary` model's parameters by name (declaration order), for the hand equations.
struct P {
    j_s: f64,
    j_c: f64,
    j_p: f64,
    m_p: f64,
    r_s: f64,
    r_r: f64,
    k_sh: f64,
    c_sh: f64,
    j_l: f64,
    b_s: f64,
    b_l: f64,
    c_l: f64,
}

impl P {
    fn of(p: &[f64]) -> P {
        // j_s j_c j_p m_p r_s r_r alpha k_sp k_rp c_sp c_rp k_sh c_sh j_l b_s b_l c_l
        P {
            j_s: p[0],
            j_c: p[1],
            j_p: p[2],
            m_p: p[3],
            r_s: p[4],
            r_r: p[5],
            k_sh: p[11],
            c_sh: p[12],
            j_l: p[13],
            b_s: p[14],
            b_l: p[15],
            c_l: p[16],
        }
    }
    /// Carrier speed per sun speed with the ring fixed: rolling at both pitch points gives
    /// (r_s + r_r) Ω_c = r_s Ω_s.
    fn rho_c(&self) -> f64 {
        self.r_s / (self.r_s + self.r_r)
    }
    /// A planet's absolute speed per sun speed: r_s Ω_s + r_p Ω_p − r_c Ω_c = 0 with
    /// r_p = (r_r − r_s)/2, r_c = (r_s + r_r)/2, i.e. Ω_p = −r_s/(r_r − r_s)·Ω_s.
    fn rho_p(&self) -> f64 {
        -self.r_s / (self.r_r - self.r_s)
    }
    fn r_c(&self) -> f64 {
        0.5 * (self.r_s + self.r_r)
    }
    /// Reduced inertia at the sun: the sun, the carrier, three planets spinning at their
    /// absolute speed, and their orbital mass on the carrier arm.
    fn m_sun(&self) -> f64 {
        let (rc, rp) = (self.rho_c(), self.rho_p());
        self.j_s
            + self.j_c * rc * rc
            + 3.0 * self.j_p * rp * rp
            + 3.0 * self.m_p * (self.r_c() * rc).powi(2)
    }
}

/// The rigid variant by hand, states [Ω_s, δ = θ_c − θ_l, Ω_l]:
///
/// ```text
/// T_sh = k_sh δ + c_sh (ρ_c Ω_s − Ω_l)
/// M Ω̇_s = t_in − b_s Ω_s − ρ_c T_sh
/// δ̇     = ρ_c Ω_s − Ω_l
/// J_l Ω̇_l = T_sh − b_l Ω_l − c_l Ω_l |Ω_l|
/// ```
pub fn rigid_by_hand(p: &[f64], x: &[f64; 3], u: &[f64]) -> [f64; 3] {
    let q = P::of(p);
    let rc = q.rho_c();
    let t_sh = q.k_sh * x[1] + q.c_sh * (rc * x[0] - x[2]);
    [
        (u[0] - q.b_s * x[0] - rc * t_sh) / q.m_sun(),
        rc * x[0] - x[2],
        (t_sh - q.b_l * x[2] - q.c_l * x[2] * x[2].abs()) / q.j_l,
    ]
}

#[test]
fn rigid_planetary_equals_its_hand_derivation() {
    let report = verify_rhs(&planetary::Rigid, rigid_by_hand, &VerifyOptions::default()).unwrap();
    assert!(report.passed, "{report}");
}

#[test]
fn speed_ratio_and_reduced_inertia_at_the_sun() {
    let p = planetary::Params::default();
    let v = p.values();
    let q = P::of(&v);
    // Ring fixed: the reduction is 1 + r_r/r_s = 5.
    let x = [1.0, 0.0, 0.0];
    let carrier = planetary::Rigid.output(2, &v, &x);
    assert_close(
        1.0 / carrier,
        1.0 + p.r_r / p.r_s,
        1e-14,
        1.0,
        "sun/carrier speed",
    );
    assert_close(1.0 / carrier, 5.0, 1e-14, 1.0, "reduction at the defaults");
    // The reduced inertia: ½ M Ω_s² is the kinetic energy at Ω_s = 1 (no spring deflected).
    let m = 2.0 * planetary::Rigid.energy(&v, &x);
    assert_close(m, q.m_sun(), 1e-14, 1.0, "reduced inertia at the sun");
    let s = planetary::Rigid.structure(&v);
    assert_close(s.inertia[0], q.m_sun(), 1e-14, 1.0, "structure inertia");
    // The two usual mistakes give other numbers: the planets' spin relative to the carrier,
    // and no orbital mass.
    let (rc, rp) = (q.rho_c(), q.rho_p());
    let relative_spin = q.m_sun() - 3.0 * q.j_p * rp * rp + 3.0 * q.j_p * (rp - rc).powi(2);
    let no_orbit = q.m_sun() - 3.0 * q.m_p * (q.r_c() * rc).powi(2);
    for (wrong, what) in [
        (relative_spin, "relative planet spin"),
        (no_orbit, "no orbital mass"),
    ] {
        assert!(
            (wrong - m).abs() > 1e-3 * m,
            "{what} should differ: {wrong} vs {m}"
        );
    }
    // Numbers at the defaults: ρ_c = 0.2, ρ_p = −1/3, r_c = 0.0625.
    let by_numbers = 3e-4 + 4e-3 * 0.04 + 3.0 * 6e-5 / 9.0 + 3.0 * 0.25 * (0.0625f64 * 0.2).powi(2);
    assert_close(m, by_numbers, 1e-14, 1.0, "reduced inertia in numbers");
}

gearbox::gear_train! {
    /// A planetary set with all three members free, torques on each.
    pub train free_set {
        param j_s = 0.01;
        param j_r = 0.2;
        param j_c = 0.05;
        param j_p = 0.002;
        param m_p = 0.4;
        param r_s = 0.03;
        param r_r = 0.09;
        input t_s;
        input t_r;
        input t_c;
        body sun { inertia: j_s }
        body ring { inertia: j_r }
        body carrier { inertia: j_c }
        planetary set {
            sun: sun(r_s), ring: ring(r_r), carrier: carrier,
            planets: 4, planet_inertia: j_p, planet_mass: m_p,
        }
        torque t_s -> sun;
        torque t_r -> ring;
        torque t_c -> carrier;
        output carrier_speed = speed(carrier);
    }
}

/// Two degrees of freedom, coordinates (Ω_s, Ω_r): Ω_c = a Ω_s + b Ω_r with
/// a = r_s/(r_s + r_r), b = r_r/(r_s + r_r); a planet's absolute speed
/// Ω_p = (r_c Ω_c − r_s Ω_s)/r_p = pa Ω_s + pb Ω_r. With N planets,
/// `M = diag(J_s, J_r) + (J_c + N m_p r_c²)[a b]ᵀ[a b] + N J_p [pa pb]ᵀ[pa pb]`, and the
/// generalized forces are `F = [t_s + a t_c, t_r + b t_c]`; M ν̇ = F.
fn free_set_mass(p: &[f64]) -> [[f64; 2]; 2] {
    let (j_s, j_r, j_c, j_p, m_p, r_s, r_r) = (p[0], p[1], p[2], p[3], p[4], p[5], p[6]);
    let n = 4.0;
    let (r_p, r_c) = (0.5 * (r_r - r_s), 0.5 * (r_s + r_r));
    let (a, b) = (r_s / (r_s + r_r), r_r / (r_s + r_r));
    let (pa, pb) = ((r_c * a - r_s) / r_p, r_c * b / r_p);
    let jc = j_c + n * m_p * r_c * r_c;
    [
        [
            j_s + jc * a * a + n * j_p * pa * pa,
            jc * a * b + n * j_p * pa * pb,
        ],
        [
            jc * a * b + n * j_p * pa * pb,
            j_r + jc * b * b + n * j_p * pb * pb,
        ],
    ]
}

fn free_set_by_hand(p: &[f64], _x: &[f64; 2], u: &[f64]) -> [f64; 2] {
    let (r_s, r_r) = (p[5], p[6]);
    let (a, b) = (r_s / (r_s + r_r), r_r / (r_s + r_r));
    let m = free_set_mass(p);
    let f = [u[0] + a * u[2], u[1] + b * u[2]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        (m[1][1] * f[0] - m[0][1] * f[1]) / det,
        (m[0][0] * f[1] - m[1][0] * f[0]) / det,
    ]
}

#[test]
fn a_set_with_three_free_members_has_its_two_by_two_mass_matrix() {
    use free_set::Rigid as Free;
    assert_eq!(Free::STATES, ["speed(sun)", "speed(ring)"]);
    let report = verify_rhs(&Free, free_set_by_hand, &VerifyOptions::default()).unwrap();
    assert!(report.passed, "{report}");
    let p = free_set::Params::default().values();
    let s = Free.structure(&p);
    let m = free_set_mass(&p);
    for i in 0..2 {
        for j in 0..2 {
            assert_close(s.mass[(i, j)], m[i][j], 1e-14, m[0][0], "mass matrix entry");
        }
    }
    // The carrier turns at the weighted mean of sun and ring.
    let w = Free.output(0, &p, &[3.0, -1.0]);
    assert_close(w, (0.03 * 3.0 - 0.09) / 0.12, 1e-15, 1.0, "carrier speed");
    // The equations show the block's mass matrix and its generalized forces.
    let e = Free.equations();
    assert!(
        e.definitions.iter().any(|d| d.starts_with("M_sun_ring = ")),
        "{:?}",
        e.definitions
    );
    assert!(
        e.definitions.iter().any(|d| d.starts_with("F_sun = ")),
        "{:?}",
        e.definitions
    );
}

/// A compliant planetary set with `$n` planets, the ring on a torsional support.
macro_rules! supported_ring {
    ($name:ident, $n:literal) => {
        gearbox::gear_train! {
            pub train $name {
                param j_s = 0.002;
                param j_r = 0.05;
                param j_c = 0.01;
                param j_p = 1.0e-4;
                param m_p = 0.3;
                param r_s = 0.03;
                param r_r = 0.1;
                param k_sp = 2.0e8;
                param k_rp = 3.5e8;
                param k_ring = 1.0e6;
                param alpha = 0.35;
                input t;
                body sun { inertia: j_s }
                body ring { inertia: j_r }
                body carrier { inertia: j_c }
                planetary set {
                    sun: sun(r_s), ring: ring(r_r), carrier: carrier,
                    planets: $n, planet_inertia: j_p, planet_mass: m_p,
                    compliant { sun_stiffness: k_sp, ring_stiffness: k_rp, pressure_angle: alpha },
                }
                shaft support: ring -> ground { stiffness: k_ring }
                torque t -> sun;
            }
        }
    };
}
supported_ring!(ring3, 3);
supported_ring!(ring4, 4);
supported_ring!(ring5, 5);

/// Planet modes: N − 1 modes in which only the planets move, at
/// ω² = (k_sp + k_rp)·r_bp²/J_p with r_bp = r_p cos α (with sun, ring and carrier still, a
/// planet's two contacts deflect by ±r_bp θ_p, and the planets' net force on each member
/// vanishes when Σ θ_p = 0); every other mode moves all planets alike.
fn check_modes<M: Model<N>, const N: usize>(m: M, planets: usize) {
    let p = <M::Params as Default>::default().values();
    let (j_p, r_s, r_r, k_sp, k_rp, alpha) = (p[3], p[5], p[6], p[7], p[8], p[10]);
    let r_bp = 0.5 * (r_r - r_s) * alpha.cos();
    let w_planet = ((k_sp + k_rp) * r_bp * r_bp / j_p).sqrt();
    let modal = undamped_modes(&m.structure(&p), Normalization::MaxAbs).unwrap();
    // Speed states: sun, ring, carrier, then the planets.
    assert_eq!(modal.speed_states.len(), 3 + planets);
    let mut planet_modes = 0;
    for mode in &modal.modes {
        let amax = mode.shape.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if (mode.omega - w_planet).abs() <= 1e-9 * w_planet {
            planet_modes += 1;
            for (i, v) in mode.shape[..3].iter().enumerate() {
                assert!(
                    v.abs() <= 1e-9 * amax,
                    "planet mode moves member {i}: {:?}",
                    mode.shape
                );
            }
        } else {
            let first = mode.shape[3];
            for v in &mode.shape[3..] {
                assert!(
                    (v - first).abs() <= 1e-8 * amax,
                    "{planets} planets, mode at {} rad/s: planets differ {:?}",
                    mode.omega,
                    mode.shape
                );
            }
        }
    }
    assert_eq!(
        planet_modes,
        planets - 1,
        "{planets} planets: {:?}",
        modal.modes.iter().map(|m| m.omega).collect::<Vec<_>>()
    );
}

#[test]
fn compliant_sets_have_n_minus_one_planet_modes() {
    check_modes(ring3::Compliant, 3);
    check_modes(ring4::Compliant, 4);
    check_modes(ring5::Compliant, 5);
}

#[test]
fn compliant_slow_modes_tend_to_the_rigid_ones_as_the_meshes_stiffen() {
    // The rigid variant's elastic mode (the output shaft against the reduced inertia).
    let rigid = {
        let p = planetary::Params::default().values();
        let modal = undamped_modes(&planetary::Rigid.structure(&p), Normalization::MaxAbs).unwrap();
        modal.modes.iter().find(|m| !m.rigid).unwrap().omega
    };
    let mut errors = Vec::new();
    for k in [1e8, 1e9, 1e10, 1e11] {
        let p = planetary::Params {
            k_sp: k,
            k_rp: k,
            ..planetary::Params::default()
        };
        let modal = undamped_modes(
            &planetary::Compliant.structure(&p.values()),
            Normalization::MaxAbs,
        )
        .unwrap();
        let slow = modal.modes.iter().find(|m| !m.rigid).unwrap().omega;
        errors.push((slow - rigid).abs() / rigid);
    }
    // From below (the meshes soften the train), and O(1/k): a factor ≈ 10 per decade.
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((8.0..12.0).contains(&ratio), "errors {errors:?}");
    }
    assert!(errors[3] < 1e-4, "{errors:?}");
}
