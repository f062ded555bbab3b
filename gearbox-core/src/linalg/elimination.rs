//! The linear solve the generated code uses for a constraint block with more than three
//! degrees of freedom: `M ν̇ = F` with `M` symmetric positive definite (the block's mass
//! matrix `TᵀJT`), generic over the dual type so that Jacobians stay exact.
//!
//! Gaussian elimination without pivoting, which is stable for a symmetric positive definite
//! matrix (its pivots are the `dᵢ` of `M = L D Lᵀ`, all positive; Golub & Van Loan,
//! *Matrix Computations*, 4th ed., §4.2). Blocks of one to three degrees of freedom are
//! solved in closed form by the generated code itself.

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
