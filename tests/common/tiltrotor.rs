//! The report's tiltrotor gearbox, written out once by hand for every test that checks the
//! generated `gearbox::models::tiltrotor` against it (`/work/shared/report`, "Tiltrotor
//! gearbox": Table 1, equations (1), (11) and (20)–(22)).
//!
//! States of the rigid model: q1 = Ω1 (the input's speed), q2 = θ1 − θ2 (the shaft's twist),
//! q3 = Ω3 (gear 3's speed). The compliant and slipping meshes are this project's extension
//! of the report's rigid contact; their equations below are derived here, by hand, from the
//! same free-body diagrams.
//!
//! Two kinds of function: those taking a [`P`] hold for any parameter set (the tests draw
//! random ones); those without one are the report's operating points, on Table 1's values.

use gearbox::nalgebra::Complex;

/// Input inertia J1 (N·m·s²/rad), Table 1.
pub const J1: f64 = 2.0;
/// Intermediate gear inertia J2 (N·m·s²/rad), Table 1.
pub const J2: f64 = 1.0;
/// Output gear inertia J3 (N·m·s²/rad), Table 1.
pub const J3: f64 = 0.5;
/// Shaft stiffness K1 (N·m/rad), Table 1.
pub const K1: f64 = 1000.0;
/// Rotational damping B1 at the input (N·m·s/rad), Table 1.
pub const B1: f64 = 10.0;
/// Gear 2 radius R2 (m), Table 1.
pub const R2: f64 = 0.5;
/// Gear 3 radius R3 (m), Table 1.
pub const R3: f64 = 0.25;
/// The linear coefficient of gear 3's oil drag T_nl = 1.5 Ω3 + β Ω3³ (N·m·s/rad), eq. (1).
pub const C3: f64 = 1.5;
/// The cubic coefficient β of that drag (N·m·s³/rad³), Table 1.
pub const BETA: f64 = 5.0;

/// The speed ratio ρ = Ω2/Ω3 = R3/R2 = 1/2 (eq. (9)).
pub const RHO: f64 = R3 / R2;
/// The {gear 2, gear 3} cluster's inertia seen at gear 3: M = J2 ρ² + J3 = 3/4.
pub const M: f64 = J2 * RHO * RHO + J3;
/// The mesh's effective mass 1/(R2²/J2 + R3²/J3) = 8/3 kg with Table 1's values
/// ([`effective_mesh_mass`] of them).
pub const M_EFF: f64 = 8.0 / 3.0;

/// The model's parameters by name, in the order of `tiltrotor::Params::values()`.
pub struct P {
    pub j1: f64,
    pub j2: f64,
    pub j3: f64,
    pub k1: f64,
    pub b1: f64,
    pub r2: f64,
    pub r3: f64,
    pub c3: f64,
    pub beta: f64,
    pub k_mesh: f64,
    pub c_mesh: f64,
}

impl P {
    pub fn from(v: &[f64]) -> P {
        P {
            j1: v[0],
            j2: v[1],
            j3: v[2],
            k1: v[3],
            b1: v[4],
            r2: v[5],
            r3: v[6],
            c3: v[7],
            beta: v[8],
            k_mesh: v[9],
            c_mesh: v[10],
        }
    }

    /// The oil drag on gear 3, T_nld = c3·Ω3 + β·Ω3³ (eq. (11), c3 = 1.5 in the report).
    pub fn t_nld(&self, omega3: f64) -> f64 {
        self.c3 * omega3 + self.beta * omega3.powi(3)
    }

    /// The denominator of (22): J2 R3² + J3 R2².
    pub fn den(&self) -> f64 {
        self.j2 * self.r3 * self.r3 + self.j3 * self.r2 * self.r2
    }
}

/// Report equations (20)–(22), with T_nld = c3·q3 + β·q3³ (eq. 11, c3 = 1.5 in the report):
///   (20) q1' = −(B1/J1) q1 − (K1/J1) q2 + Tm/J1
///   (21) q2' = q1 − (R3/R2) q3
///   (22) q3' = K1 R2 R3 / (J2 R3² + J3 R2²) q2 − R2² / (J2 R3² + J3 R2²) T_nld
/// Returns the right-hand side and, per equation, the sum of the magnitudes of its terms
/// (the scale for a relative comparison that cancellation cannot fool).
pub fn rigid_rhs(p: &P, q: [f64; 3], tm: f64) -> ([f64; 3], [f64; 3]) {
    let t_nld = p.t_nld(q[2]);
    let den = p.den();
    let t1 = [-p.b1 / p.j1 * q[0], -p.k1 / p.j1 * q[1], tm / p.j1];
    let t2 = [q[0], -p.r3 / p.r2 * q[2]];
    let t3 = [p.k1 * p.r2 * p.r3 / den * q[1], -p.r2 * p.r2 / den * t_nld];
    let f = [t1.iter().sum(), t2.iter().sum(), t3.iter().sum()];
    let s = [
        t1.iter().map(|t| t.abs()).sum(),
        t2.iter().map(|t| t.abs()).sum(),
        t3.iter().map(|t| t.abs()).sum(),
    ];
    (f, s)
}

/// ∂f/∂x of (20)–(22), by hand.
pub fn rigid_jacobian(p: &P, q: [f64; 3]) -> [[f64; 3]; 3] {
    let den = p.den();
    [
        [-p.b1 / p.j1, -p.k1 / p.j1, 0.0], // from (20)
        [1.0, 0.0, -p.r3 / p.r2],          // from (21)
        [
            0.0,
            p.k1 * p.r2 * p.r3 / den,
            -p.r2 * p.r2 / den * (p.c3 + 3.0 * p.beta * q[2] * q[2]),
        ], // from (22)
    ]
}

/// The rigid model's stored energy E = ½J1Ω1² + ½J2Ω2² + ½J3Ω3² + ½K1q2², with
/// Ω2 = (R3/R2)Ω3.
pub fn rigid_energy(p: &P, q: [f64; 3]) -> f64 {
    let w2 = p.r3 / p.r2 * q[2];
    0.5 * (p.j1 * q[0] * q[0] + p.j2 * w2 * w2 + p.j3 * q[2] * q[2] + p.k1 * q[1] * q[1])
}

/// The rigid model's dissipated power B1Ω1² + (c3Ω3 + βΩ3³)Ω3.
pub fn rigid_dissipation(p: &P, q: [f64; 3]) -> f64 {
    p.b1 * q[0] * q[0] + (p.c3 * q[2] + p.beta * q[2].powi(3)) * q[2]
}

/// Compliant mesh, derived by hand. States x = [Ω1, Ω2, Ω3, q = θ1 − θ2, δ = R2θ2 − R3θ3].
/// The contact force along the line of action is F = k_mesh·δ + c_mesh·δ̇ with
/// δ̇ = R2Ω2 − R3Ω3; it acts on gear 2 as −R2·F and on gear 3 as +R3·F:
///   J1 Ω̇1 = Tm − K1 q − B1 Ω1
///   J2 Ω̇2 = K1 q − R2 F
///   J3 Ω̇3 = R3 F − (c3 Ω3 + β Ω3³)
///   q̇ = Ω1 − Ω2,   δ̇ = R2 Ω2 − R3 Ω3
/// Returns the right-hand side and the magnitudes of its terms, as [`rigid_rhs`].
pub fn compliant_rhs(p: &P, x: [f64; 5], tm: f64) -> ([f64; 5], [f64; 5]) {
    let dd = p.r2 * x[1] - p.r3 * x[2];
    let f = p.k_mesh * x[4] + p.c_mesh * dd;
    let fs =
        (p.k_mesh * x[4]).abs() + (p.c_mesh * p.r2 * x[1]).abs() + (p.c_mesh * p.r3 * x[2]).abs();
    let t_nld = p.t_nld(x[2]);
    let ts = (p.c3 * x[2]).abs() + (p.beta * x[2].powi(3)).abs();
    (
        [
            (tm - p.k1 * x[3] - p.b1 * x[0]) / p.j1,
            (p.k1 * x[3] - p.r2 * f) / p.j2,
            (p.r3 * f - t_nld) / p.j3,
            x[0] - x[1],
            dd,
        ],
        [
            (tm.abs() + (p.k1 * x[3]).abs() + (p.b1 * x[0]).abs()) / p.j1,
            ((p.k1 * x[3]).abs() + p.r2 * fs) / p.j2,
            (p.r3 * fs + ts) / p.j3,
            x[0].abs() + x[1].abs(),
            (p.r2 * x[1]).abs() + (p.r3 * x[2]).abs(),
        ],
    )
}

/// ∂f/∂x of the compliant variant, by hand (of [`compliant_rhs`]).
pub fn compliant_jacobian(p: &P, x: [f64; 5]) -> [[f64; 5]; 5] {
    let (r2, r3, km, cm) = (p.r2, p.r3, p.k_mesh, p.c_mesh);
    [
        [-p.b1 / p.j1, 0.0, 0.0, -p.k1 / p.j1, 0.0],
        [
            0.0,
            -r2 * cm * r2 / p.j2,
            r2 * cm * r3 / p.j2,
            p.k1 / p.j2,
            -r2 * km / p.j2,
        ],
        [
            0.0,
            r3 * cm * r2 / p.j3,
            (-r3 * cm * r3 - p.c3 - 3.0 * p.beta * x[2] * x[2]) / p.j3,
            0.0,
            r3 * km / p.j3,
        ],
        [1.0, -1.0, 0.0, 0.0, 0.0],
        [0.0, r2, -r3, 0.0, 0.0],
    ]
}

/// Slipping mesh, derived by hand: the contact transmits F = c_mesh·(R2Ω2 − R3Ω3) only,
/// no spring, so no deflection state. States x = [Ω1, Ω2, Ω3, q = θ1 − θ2]: the compliant
/// mesh's equations for them with k_mesh = 0 (δ then enters nowhere).
pub fn slip_rhs(p: &P, x: [f64; 4], tm: f64) -> ([f64; 4], [f64; 4]) {
    let no_spring = P { k_mesh: 0.0, ..*p };
    let (f, s) = compliant_rhs(&no_spring, [x[0], x[1], x[2], x[3], 0.0], tm);
    ([f[0], f[1], f[2], f[3]], [s[0], s[1], s[2], s[3]])
}

/// ∂f/∂x of the slipping variant, by hand (of [`slip_rhs`]): the compliant mesh's Jacobian
/// without δ's row and column, which alone hold k_mesh.
pub fn slip_jacobian(p: &P, x: [f64; 4]) -> [[f64; 4]; 4] {
    let a = compliant_jacobian(p, [x[0], x[1], x[2], x[3], 0.0]);
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j]))
}

/// The mesh's effective mass 1/(R2²/J2 + R3²/J3): the inertia the contact's line of action
/// sees between the two gears.
pub fn effective_mesh_mass(p: &P) -> f64 {
    1.0 / (p.r2 * p.r2 / p.j2 + p.r3 * p.r3 / p.j3)
}

/// The rigid model's equilibrium under a constant torque Tm > 0 with Table 1's values, by
/// hand (there Ω1 = (R3/R2)·Ω3).
pub struct Equilibrium {
    /// The twist θ1 − θ2.
    pub q2: f64,
    /// Ω3.
    pub q3: f64,
    /// d q2 / d Tm there: the twist's DC gain linearised at Tm.
    pub dq2_dtm: f64,
}

/// The equilibrium by hand: q1 = (R3/R2)·q3, K1·q2 = Tm − B1·q1 and K1·R2·R3·q2 = R2²·T(q3)
/// give Tm = (R2/R3)·T(q3) + B1·(R3/R2)·q3 with T(q3) = c3·q3 + β·q3³, increasing in q3:
/// solved by bisection on [0, 100] rad/s. The twist follows from q2 = (R2/R3)·T(q3)/K1 (it
/// alone scales as 1/K1), its slope by implicit differentiation.
pub fn equilibrium(tm: f64) -> Equilibrium {
    let t = |q3: f64| C3 * q3 + BETA * q3.powi(3);
    let g = |q3: f64| (R2 / R3) * t(q3) + B1 * (R3 / R2) * q3 - tm;
    let (mut lo, mut hi) = (0.0, 100.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 { hi = mid } else { lo = mid }
    }
    let q3 = 0.5 * (lo + hi);
    let q2 = (R2 / R3) * t(q3) / K1;
    // Implicit differentiation: dTm/dq3 and dq2/dq3.
    let dtm = (R2 / R3) * (C3 + 3.0 * BETA * q3 * q3) + B1 * R3 / R2;
    let dq2 = (R2 / R3) * (C3 + 3.0 * BETA * q3 * q3) / K1;
    Equilibrium {
        q2,
        q3,
        dq2_dtm: dq2 / dtm,
    }
}

/// Gear 3's linearised drag per unit of the cluster's inertia at the equilibrium under Tm:
/// d = (c3 + 3β Ω3²)/M.
pub fn drag_rate(tm: f64) -> f64 {
    let q3 = equilibrium(tm).q3;
    (C3 + 3.0 * BETA * q3 * q3) / M
}

/// The twist channel Tm → q2 linearised at the equilibrium under `tm`, from (20)–(22):
/// with d = [`drag_rate`], eliminating q3 and q1,
/// G(s) = (s + d)/J1 / [(s + B1/J1)(s(s + d) + ρ²K1/M) + (K1/J1)(s + d)].
pub fn twist_tf(tm: f64, s: Complex<f64>) -> Complex<f64> {
    let d = drag_rate(tm);
    let num = (s + d) / J1;
    let den = (s + B1 / J1) * (s * (s + d) + RHO * RHO * K1 / M) + (s + d) * (K1 / J1);
    num / den
}

/// The coefficients (a2, a1, a0) of the denominator of [`twist_tf`] times J1, the monic
/// s³ + a2 s² + a1 s + a0: the characteristic polynomial of the linearisation under `tm`.
pub fn twist_den(tm: f64) -> (f64, f64, f64) {
    let d = drag_rate(tm);
    (
        B1 / J1 + d,
        B1 / J1 * d + RHO * RHO * K1 / M + K1 / J1,
        B1 / J1 * RHO * RHO * K1 / M + K1 / J1 * d,
    )
}

/// The rigid model's undamped elastic mode: √(K1 (1/J1 + ρ²/(J2ρ² + J3))) = 28.8675 rad/s.
pub fn rigid_undamped() -> f64 {
    (K1 * (1.0 / J1 + RHO * RHO / M)).sqrt()
}
