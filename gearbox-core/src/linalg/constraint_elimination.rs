//! Elimination of linear constraints `G x = 0` on a coordinate vector: each independent row
//! of `G` (reduced row echelon form, the pivot of a row its largest remaining entry) removes
//! one coordinate, and `x = Q z` over the kept coordinates `z` parametrises the constraint
//! manifold exactly (`G Q = 0`). The mode's stuck clutches, brakes and freewheels join
//! their bodies this way, as a rigid mesh joins its gears.

use nalgebra::DMatrix;

/// Rows whose largest entry is below this (relative to 1, the rows are slip coefficients)
/// after elimination are dependent on the earlier ones and dropped.
const DEPENDENT: f64 = 1e-12;

/// The parametrisation `x = Q z` of `G x = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintElimination {
    /// The kept coordinates, in increasing order.
    pub kept: Vec<usize>,
    /// The eliminated coordinates (one per independent row), in the order found.
    pub eliminated: Vec<usize>,
    /// `Q`, `n × kept.len()`: a kept coordinate is itself, an eliminated one the
    /// combination of the kept ones its row gives.
    pub q: DMatrix<f64>,
}

impl ConstraintElimination {
    /// No constraint: every coordinate kept, `Q = I`.
    pub fn identity(n: usize) -> Self {
        ConstraintElimination {
            kept: (0..n).collect(),
            eliminated: Vec::new(),
            q: DMatrix::identity(n, n),
        }
    }

    /// Whether nothing is eliminated.
    pub fn is_identity(&self) -> bool {
        self.eliminated.is_empty()
    }
}

/// Eliminate the constraints `rows` (each a row of `G` over `n` coordinates).
pub fn eliminate(rows: &[Vec<f64>], n: usize) -> ConstraintElimination {
    let mut pivots: Vec<usize> = Vec::new();
    let mut kept_rows: Vec<Vec<f64>> = Vec::new();
    for row in rows {
        let mut r = row.clone();
        r.resize(n, 0.0);
        for (k, &pv) in pivots.iter().enumerate() {
            let f = r[pv] / kept_rows[k][pv];
            if f != 0.0 {
                for j in 0..n {
                    r[j] -= f * kept_rows[k][j];
                }
            }
        }
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale <= DEPENDENT {
            continue;
        }
        let Some(pv) = (0..n)
            .filter(|j| !pivots.contains(j))
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()))
        else {
            continue;
        };
        for kr in kept_rows.iter_mut() {
            let f = kr[pv] / r[pv];
            if f != 0.0 {
                for j in 0..n {
                    kr[j] -= f * r[j];
                }
            }
        }
        pivots.push(pv);
        kept_rows.push(r);
    }
    let kept: Vec<usize> = (0..n).filter(|j| !pivots.contains(j)).collect();
    let mut q = DMatrix::<f64>::zeros(n, kept.len());
    for (col, &s) in kept.iter().enumerate() {
        q[(s, col)] = 1.0;
    }
    for (k, &pv) in pivots.iter().enumerate() {
        for (col, &s) in kept.iter().enumerate() {
            q[(pv, col)] = -kept_rows[k][s] / kept_rows[k][pv];
        }
    }
    ConstraintElimination {
        kept,
        eliminated: pivots,
        q,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_stuck_slips_leave_the_common_speed() {
        // x0 − x1 = 0, x1 − x2 = 0 over three speeds and one deflection: one speed and the
        // deflection remain, and every speed equals the kept one.
        let rows = vec![vec![1.0, -1.0, 0.0, 0.0], vec![0.0, 1.0, -1.0, 0.0]];
        let e = eliminate(&rows, 4);
        assert_eq!(e.kept.len(), 2);
        assert!(e.kept.contains(&3));
        let g = DMatrix::from_row_slice(2, 4, &[1.0, -1.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0]);
        assert!((&g * &e.q).amax() < 1e-15);
    }

    #[test]
    fn a_dependent_row_is_dropped() {
        let rows = vec![vec![1.0, -2.0], vec![-2.0, 4.0]];
        let e = eliminate(&rows, 2);
        assert_eq!(e.eliminated.len(), 1);
        assert_eq!(e.q.ncols(), 1);
        let z = &e.q * nalgebra::DVector::from_element(1, 1.0);
        assert!((z[0] - 2.0 * z[1]).abs() < 1e-15);
    }
}
