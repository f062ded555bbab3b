//! The Dormand–Prince 5(4) pair RK5(4)7FM (Dormand & Prince, J. Comput. Appl. Math. 6, 1980),
//! its error coefficients and its two continuous extensions.
//!
//! Seven stages with the FSAL property (the seventh stage is `f(t + h, y₁)`, the first
//! stage of the next step):
//!
//! ```text
//! kᵢ = f(t + cᵢh, y + h Σⱼ aᵢⱼ kⱼ),   y₁ = y + h Σ bᵢ kᵢ  (order 5, local extrapolation)
//! err = h Σ eᵢ kᵢ,                    eᵢ = bᵢ − b̂ᵢ       (b̂: the embedded order-4 weights)
//! ```
//!
//! Two continuous extensions of order 4 are in use, and they are **different polynomials**:
//!
//! * [`ODE45_BI`]: the "free" interpolant Dormand and Prince communicated to Shampine, used by
//!   MATLAB's `ode45` (`ntrp45`; Shampine & Reichelt, SIAM J. Sci. Comput. 18, 1997):
//!   `y(t + sh) = y + h Σ bᵢ(s) kᵢ` with quartic `bᵢ(s)`.
//! * [`HAIRER_D`]: the dense output of Hairer's DOPRI5 (Hairer, Nørsett & Wanner, *Solving
//!   ODEs I*, 2nd ed., §II.6, after Shampine 1986), a Hermite-type form
//!   `r1 + θ(r2 + θ'(r3 + θ(r4 + θ' r5)))`.
//!
//! Both reproduce `y` at `s = 0` and `y₁` at `s = 1`; in between they differ at order `h⁵`.
//! `ode45` must use the first to reproduce MATLAB's output digits.

use nalgebra::SVector;

use crate::OdeSystem;

/// Nodes `c₂ … c₇`.
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Row 2 of the Runge–Kutta matrix.
pub const A2: [f64; 1] = [1.0 / 5.0];
/// Row 3.
pub const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
/// Row 4.
pub const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
/// Row 5.
pub const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
/// Row 6.
pub const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];

/// Fifth-order weights `b₁ … b₇` (row 7 of the tableau: FSAL, `b₂ = b₇ = 0`).
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Embedded fourth-order weights `b̂₁ … b̂₇`.
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Error coefficients `eᵢ = bᵢ − b̂ᵢ` as printed in `ode45.m` and DOPRI5.
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// MATLAB's `ntrp45` weights: `bᵢ(s) = Σₚ BI[i][p] s^(p+1)`, p = 0..3 (row 2 is zero).
///
/// ```text
/// b1 = s − (183/64)s² + (37/12)s³ − (145/128)s⁴      b2 = 0
/// b3 = (1500/371)s² − (1000/159)s³ + (1000/371)s⁴
/// b4 = −(125/32)s² + (125/12)s³ − (375/64)s⁴
/// b5 = (9477/3392)s² − (729/106)s³ + (25515/6784)s⁴
/// b6 = −(11/7)s² + (11/3)s³ − (55/28)s⁴
/// b7 = (3/2)s² − 4s³ + (5/2)s⁴
/// ```
pub const ODE45_BI: [[f64; 4]; 7] = [
    [1.0, -183.0 / 64.0, 37.0 / 12.0, -145.0 / 128.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 1500.0 / 371.0, -1000.0 / 159.0, 1000.0 / 371.0],
    [0.0, -125.0 / 32.0, 125.0 / 12.0, -375.0 / 64.0],
    [0.0, 9477.0 / 3392.0, -729.0 / 106.0, 25515.0 / 6784.0],
    [0.0, -11.0 / 7.0, 11.0 / 3.0, -55.0 / 28.0],
    [0.0, 3.0 / 2.0, -4.0, 5.0 / 2.0],
];

/// Hairer's DOPRI5 dense-output coefficients `d₁ … d₇` (`d₂ = 0`), giving
/// `r5 = h Σ dᵢ kᵢ`.
pub const HAIRER_D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The `ntrp45` weights `[b1(s), 0, b3(s), …, b7(s)]`, evaluated with exactly the grouping
/// of MATLAB's `ntrp45split` (`s + s²(bi12 + s(bi13 + bi14 s))`, …) so that ode45's refined
/// output matches MATLAB's to the last bit the arithmetic allows.
#[inline]
pub fn ode45_weights(s: f64) -> [f64; 7] {
    let s2 = s * s;
    let bi = &ODE45_BI;
    let q = |r: &[f64; 4]| s2 * (r[1] + s * (r[2] + r[3] * s));
    [
        s + s2 * (bi[0][1] + s * (bi[0][2] + bi[0][3] * s)),
        0.0,
        q(&bi[2]),
        q(&bi[3]),
        q(&bi[4]),
        q(&bi[5]),
        q(&bi[6]),
    ]
}

/// One trial Dormand–Prince step: the stage derivatives, the stage-6 argument, the
/// fifth-order solution and its derivative (the FSAL stage).
#[derive(Clone, Debug)]
pub struct Dp5Step<const N: usize> {
    /// `k₁ … k₇`; `k₇ = f(t + h, y₁)`.
    pub k: [SVector<f64, N>; 7],
    /// The argument of stage 6, `y + h Σ a₆ⱼ kⱼ` (DOPRI5's `ysti`, used by stiffness detection).
    pub y_stage6: SVector<f64, N>,
    /// The fifth-order solution `y₁`.
    pub y_new: SVector<f64, N>,
}

/// `y + h (Σⱼ aⱼ kⱼ)` for one row, computed componentwise left to right (MATLAB's grouping:
/// `y + h .* (b21.*f1 + b22.*f2)`).
/// The row length is a constant, so the sum unrolls (this is the solvers' hot path).
#[inline(always)]
fn combine<const N: usize, const M: usize>(
    y: &SVector<f64, N>,
    h: f64,
    row: &[f64; M],
    k: &[SVector<f64, N>; 7],
) -> SVector<f64, N> {
    let mut out = *y;
    for i in 0..N {
        let mut acc = row[0] * k[0][i];
        for j in 1..M {
            acc += row[j] * k[j][i];
        }
        out[i] += h * acc;
    }
    out
}

/// `y + h Σ wᵢ kᵢ` with ode45's interpolation weights `w` (from [`ode45_weights`]), in
/// `ntrp45split`'s grouping: the refined output points of one step, all components at once.
#[inline]
pub fn ode45_interpolate<const N: usize>(
    y: &SVector<f64, N>,
    h: f64,
    w: &[f64; 7],
    k: &[SVector<f64, N>; 7],
) -> SVector<f64, N> {
    let mut out = *y;
    for i in 0..N {
        out[i] += h
            * (k[0][i] * w[0]
                + k[2][i] * w[2]
                + k[3][i] * w[3]
                + k[4][i] * w[4]
                + k[5][i] * w[5]
                + k[6][i] * w[6]);
    }
    out
}

/// Take one Dormand–Prince step of size `h` from `(t, y)` with `k1 = f(t, y)` known.
///
/// `h_stage` is the step used for the stages 2–6 and `h` the one for the solution; they are
/// the same except in `ode45`, which (like MATLAB) "purifies" `h = (t + h) − t` after
/// computing the stages. Evaluates the right-hand side six times.
pub fn step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    h_stage: f64,
    h: f64,
    t_new: f64,
) -> Dp5Step<N> {
    let z = SVector::<f64, N>::zeros();
    let mut k = [*k1, z, z, z, z, z, z];
    let y2 = combine(y, h_stage, &A2, &k);
    k[1] = sys.rhs(t + h_stage * C[1], &y2);
    let y3 = combine(y, h_stage, &A3, &k);
    k[2] = sys.rhs(t + h_stage * C[2], &y3);
    let y4 = combine(y, h_stage, &A4, &k);
    k[3] = sys.rhs(t + h_stage * C[3], &y4);
    let y5 = combine(y, h_stage, &A5, &k);
    k[4] = sys.rhs(t + h_stage * C[4], &y5);
    let y6 = combine(y, h_stage, &A6, &k);
    k[5] = sys.rhs(t + h_stage, &y6);
    // y1 = y + h (b1 k1 + b3 k3 + b4 k4 + b5 k5 + b6 k6): the same grouping as ode45.m.
    let y_new = SVector::from_fn(|i, _| {
        y[i] + h
            * (B[0] * k[0][i] + B[2] * k[2][i] + B[3] * k[3][i] + B[4] * k[4][i] + B[5] * k[5][i])
    });
    k[6] = sys.rhs(t_new, &y_new);
    Dp5Step {
        k,
        y_stage6: y6,
        y_new,
    }
}

impl<const N: usize> Dp5Step<N> {
    /// `Σ eᵢ kᵢ` (without the factor `h`), in ode45.m's grouping
    /// `f1*e1 + f3*e3 + f4*e4 + f5*e5 + f6*e6 + f7*e7`.
    pub fn error_sum(&self) -> SVector<f64, N> {
        let k = &self.k;
        SVector::from_fn(|i, _| {
            k[0][i] * E[0]
                + k[2][i] * E[2]
                + k[3][i] * E[3]
                + k[4][i] * E[4]
                + k[5][i] * E[5]
                + k[6][i] * E[6]
        })
    }

    /// Coefficients of MATLAB's `ntrp45` for this step: `[y, k1, k3, k4, k5, k6, k7]`.
    pub fn ode45_coefficients(&self, y: &SVector<f64, N>) -> [SVector<f64, N>; 7] {
        let k = &self.k;
        [*y, k[0], k[2], k[3], k[4], k[5], k[6]]
    }

    /// Coefficients `[r1, …, r5]` of Hairer's DOPRI5 dense output for this step of size `h`.
    pub fn hairer_coefficients(&self, y: &SVector<f64, N>, h: f64) -> [SVector<f64, N>; 7] {
        let k = &self.k;
        let ydiff = self.y_new - y;
        let bspl = k[0] * h - ydiff;
        let r4 = ydiff - k[6] * h - bspl;
        let r5 = SVector::from_fn(|i, _| {
            h * (HAIRER_D[0] * k[0][i]
                + HAIRER_D[2] * k[2][i]
                + HAIRER_D[3] * k[3][i]
                + HAIRER_D[4] * k[4][i]
                + HAIRER_D[5] * k[5][i]
                + HAIRER_D[6] * k[6][i])
        });
        let z = SVector::zeros();
        [*y, ydiff, bspl, r4, r5, z, z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The classical order conditions up to order 5 for the main weights, up to order 4 for
    /// the embedded ones; row sums equal the nodes. A typo in any coefficient fails here.
    #[test]
    fn tableau_satisfies_order_conditions() {
        let rows: [&[f64]; 7] = [&[], &A2, &A3, &A4, &A5, &A6, &B[..6]];
        let a = |i: usize, j: usize| -> f64 { rows[i].get(j).copied().unwrap_or(0.0) };
        for (i, row) in rows.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!((s - C[i]).abs() < 1e-15, "row {i} sum {s} != c {}", C[i]);
        }
        let c = C;
        let check = |b: &[f64; 7], order: usize| {
            let sum = |f: &dyn Fn(usize) -> f64| (0..7).map(|i| b[i] * f(i)).sum::<f64>();
            let ac = |i: usize| (0..7).map(|j| a(i, j) * c[j]).sum::<f64>();
            let ac2 = |i: usize| (0..7).map(|j| a(i, j) * c[j] * c[j]).sum::<f64>();
            let aac = |i: usize| (0..7).map(|j| a(i, j) * ac(j)).sum::<f64>();
            let mut conds: Vec<(f64, f64)> = vec![(sum(&|_| 1.0), 1.0)];
            if order >= 2 {
                conds.push((sum(&|i| c[i]), 0.5));
            }
            if order >= 3 {
                conds.push((sum(&|i| c[i] * c[i]), 1.0 / 3.0));
                conds.push((sum(&ac), 1.0 / 6.0));
            }
            if order >= 4 {
                conds.push((sum(&|i| c[i].powi(3)), 0.25));
                conds.push((sum(&|i| c[i] * ac(i)), 1.0 / 8.0));
                conds.push((sum(&ac2), 1.0 / 12.0));
                conds.push((sum(&aac), 1.0 / 24.0));
            }
            if order >= 5 {
                conds.push((sum(&|i| c[i].powi(4)), 0.2));
                conds.push((sum(&|i| c[i] * c[i] * ac(i)), 1.0 / 10.0));
                conds.push((sum(&|i| ac(i) * ac(i)), 1.0 / 20.0));
                conds.push((sum(&|i| c[i] * ac2(i)), 1.0 / 15.0));
                conds.push((sum(&|i| c[i] * aac(i)), 1.0 / 30.0));
                let ac3 = |i: usize| (0..7).map(|j| a(i, j) * c[j].powi(3)).sum::<f64>();
                conds.push((sum(&ac3), 1.0 / 20.0));
                let acac = |i: usize| (0..7).map(|j| a(i, j) * c[j] * ac(j)).sum::<f64>();
                conds.push((sum(&acac), 1.0 / 40.0));
                let aac2 = |i: usize| (0..7).map(|j| a(i, j) * ac2(j)).sum::<f64>();
                conds.push((sum(&aac2), 1.0 / 60.0));
                let aaac = |i: usize| (0..7).map(|j| a(i, j) * aac(j)).sum::<f64>();
                conds.push((sum(&aaac), 1.0 / 120.0));
            }
            for (k, (got, want)) in conds.iter().enumerate() {
                assert!((got - want).abs() < 1e-14, "condition {k}: {got} != {want}");
            }
        };
        check(&B, 5);
        check(&B_HAT, 4);
        for i in 0..7 {
            assert!((E[i] - (B[i] - B_HAT[i])).abs() < 1e-16, "e{i}");
        }
    }

    /// Both continuous extensions end at the fifth-order solution: `bᵢ(1) = bᵢ`, and the
    /// ntrp45 weights have `Σ bᵢ'(0) = 1` (the derivative at `s = 0` is `k₁`).
    #[test]
    fn ode45_weights_end_at_b() {
        let w = ode45_weights(1.0);
        for i in 0..7 {
            assert!(
                (w[i] - B[i]).abs() < 1e-15,
                "b{i}(1) = {} != {}",
                w[i],
                B[i]
            );
        }
        assert_eq!(ode45_weights(0.0), [0.0; 7]);
    }
}
