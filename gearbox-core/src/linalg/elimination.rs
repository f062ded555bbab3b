//! Gaussian elimination without pivoting on small arrays of dual numbers, generic over the
//! dual type so that Jacobians through the solves stay exact. Without pivoting it is stable
//! for a symmetric positive definite matrix (its pivots are the `dᵢ` of `M = L D Lᵀ`, all
//! positive; Golub & Van Loan, *Matrix Computations*, 4th ed., §4.2), which every matrix
//! here is: a mass matrix.
//!
//! * [`solve_spd`]: one solve, the one the generated code uses for a constraint block with
//!   more than three degrees of freedom, `M ν̇ = F` with `M` the block's mass matrix `TᵀJT`
//!   (blocks of one to three degrees of freedom are solved in closed form by the generated
//!   code itself);
//! * `lu_in_place` and `lu_solve`: the same elimination kept as factors, for the several
//!   solves with the mass matrix of a mode with stuck elements
//!   ([`constrained`](crate::hybrid::constrained)).

use num_dual::DualNum;

/// Solve `m·x = f` for a symmetric positive definite `m` of size `K`.
pub fn solve_spd<D: DualNum<Primitive = f64> + Copy, const K: usize>(
    mut m: [[D; K]; K],
    mut f: [D; K],
) -> [D; K] {
    for c in 0..K {
        let pivot = m[c][c];
        let row_c = m[c];
        let fc = f[c];
        for r in c + 1..K {
            let l = m[r][c] / pivot;
            for (x, &v) in m[r].iter_mut().zip(&row_c).skip(c) {
                *x -= l * v;
            }
            f[r] -= l * fc;
        }
    }
    let mut x = f;
    for c in (0..K).rev() {
        let mut s = x[c];
        for k in c + 1..K {
            s -= m[c][k] * x[k];
        }
        x[c] = s / m[c][c];
    }
    x
}

/// Factor `m` in place, `m = L U` without pivoting (`L` unit lower, stored below the
/// diagonal), for repeated solves with [`lu_solve`].
// Inline, as it was in the module of its one caller (`constrained`, every evaluation of a
// mode with stuck elements): the move must not cost a call.
#[inline]
#[allow(clippy::needless_range_loop)] // rows r > c of a matrix whose row c is read
pub(crate) fn lu_in_place<D: DualNum<Primitive = f64> + Copy, const S: usize>(m: &mut [[D; S]; S]) {
    for c in 0..S {
        let pivot = m[c][c];
        let row_c = m[c];
        for r in c + 1..S {
            let l = m[r][c] / pivot;
            m[r][c] = l;
            for (x, &v) in m[r].iter_mut().zip(&row_c).skip(c + 1) {
                *x -= l * v;
            }
        }
    }
}

/// Solve `m·x = b` with `lu` the factors of [`lu_in_place`]`(m)`.
#[inline]
pub(crate) fn lu_solve<D: DualNum<Primitive = f64> + Copy, const S: usize>(
    lu: &[[D; S]; S],
    b: [D; S],
) -> [D; S] {
    let mut y = b;
    for r in 0..S {
        for c in 0..r {
            let v = lu[r][c] * y[c];
            y[r] -= v;
        }
    }
    for r in (0..S).rev() {
        for c in r + 1..S {
            let v = lu[r][c] * y[c];
            y[r] -= v;
        }
        y[r] /= lu[r][r];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn solves_a_symmetric_positive_definite_system() {
        // M = A Aᵀ + I for a fixed A, x known: f = M x.
        let a = [
            [1.0, 2.0, 0.5, -1.0],
            [0.0, 1.0, 3.0, 0.2],
            [2.0, -1.0, 1.0, 0.0],
            [0.3, 0.0, -2.0, 1.0],
        ];
        let mut m = [[0.0f64; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] =
                    (0..4).map(|k| a[i][k] * a[j][k]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x = [1.0, -2.0, 0.5, 3.0];
        let f: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| m[i][j] * x[j]).sum());
        let got = solve_spd(m, f);
        for i in 0..4 {
            assert!((got[i] - x[i]).abs() < 1e-12, "{got:?}");
        }
        // The derivative of x with respect to a scaling s of f (f·s) is x itself.
        let md: [[Dual64; 4]; 4] = m.map(|r| r.map(Dual64::from));
        let fd: [Dual64; 4] = f.map(|v| Dual64::new(v, v));
        let xd = solve_spd(md, fd);
        for i in 0..4 {
            assert!((xd[i].eps - x[i]).abs() < 1e-12);
        }
    }
}
