//! The accelerations of a mode with stuck elements: `M a = F − Hᵀλ` with `G a = 0` for the
//! rows of the stuck elements, whose torques are the multipliers `λ` of their constraints,
//! generic over the dual type so that the Jacobian of a mode is exact. `G` is the rows of
//! the stuck elements' slips; `H` is the same but where a lossy mesh passes a torque on
//! with its efficiency (`H = G` otherwise).
//!
//! By the Schur complement (the "Delassus" matrix of contact mechanics; Pfeiffer & Glocker,
//! *Multibody Dynamics with Unilateral Contacts*, 1996, ch. 5): with `a₀ = M⁻¹F` and
//! `Y = M⁻¹Hᵀ`, the multipliers solve `(G Y) λ = G a₀` and `a = a₀ − Y λ`. `M` is the block
//! diagonal mass matrix (a lossy block's entry reduced by its loss), factored by Gaussian
//! elimination without pivoting; `G Y` is solved with partial pivoting, and a row that is a
//! combination of the others (two clutches that close a loop once both are stuck) gets no
//! multiplier of its own: its share of the torque is carried by the rows it depends on.

use num_dual::DualNum;

use crate::linalg::elimination::{lu_in_place, lu_solve};

/// Relative size of a pivot of `W M⁻¹ Wᵀ` below which its row counts as dependent.
const DEPENDENT: f64 = 1e-12;

fn dot<D: DualNum<Primitive = f64> + Copy, const S: usize>(a: &[D; S], b: &[D; S]) -> D {
    let mut s = D::from(0.0);
    for (x, y) in a.iter().zip(b) {
        s += *x * *y;
    }
    s
}

/// Accelerations `a` and multipliers `λ` (zero for inactive rows) of
/// `M a = F − Hᵀλ`, `G a = 0` over the active rows of `g` and `h`.
pub fn constrained<D: DualNum<Primitive = f64> + Copy, const S: usize, const C: usize>(
    mass: [[D; S]; S],
    force: [D; S],
    g: [[D; S]; C],
    h: [[D; S]; C],
    active: [bool; C],
) -> ([D; S], [D; C]) {
    let w = g;
    let mut lu = mass;
    lu_in_place(&mut lu);
    let a0 = lu_solve(&lu, force);
    let zero = D::from(0.0);
    let mut y = [[zero; S]; C];
    for c in 0..C {
        if active[c] {
            y[c] = lu_solve(&lu, h[c]);
        }
    }
    // The Delassus system over the active rows, with partial pivoting.
    let idx: Vec<usize> = (0..C).filter(|&c| active[c]).collect();
    let m = idx.len();
    let mut d: Vec<Vec<D>> = idx
        .iter()
        .map(|&i| idx.iter().map(|&j| dot(&w[i], &y[j])).collect())
        .collect();
    let mut r: Vec<D> = idx.iter().map(|&i| dot(&w[i], &a0)).collect();
    let scale = (0..m).fold(0.0f64, |s, i| s.max(d[i][i].re().abs()));
    // Row-echelon form: the pivot row of each column, or none for a dependent column.
    let mut pivot_of: Vec<Option<usize>> = vec![None; m];
    let mut used = vec![false; m];
    for col in 0..m {
        let best = (0..m)
            .filter(|&i| !used[i])
            .max_by(|&a, &b| d[a][col].re().abs().total_cmp(&d[b][col].re().abs()));
        let Some(p) = best else { break };
        if d[p][col].re().abs() <= DEPENDENT * scale.max(f64::MIN_POSITIVE) {
            continue;
        }
        used[p] = true;
        pivot_of[col] = Some(p);
        for i in 0..m {
            if used[i] {
                continue;
            }
            let f = d[i][col] / d[p][col];
            #[allow(clippy::needless_range_loop)] // row i less f times row p, both of `d`
            for k in col..m {
                let v = d[p][k];
                d[i][k] -= f * v;
            }
            let rv = r[p];
            r[i] -= f * rv;
        }
    }
    // Back substitution (a dependent column's multiplier is zero).
    let mut lam_active = vec![zero; m];
    for col in (0..m).rev() {
        let Some(p) = pivot_of[col] else { continue };
        let mut s = r[p];
        for k in col + 1..m {
            s -= d[p][k] * lam_active[k];
        }
        lam_active[col] = s / d[p][col];
    }
    let mut lam = [zero; C];
    let mut a = a0;
    for (k, &c) in idx.iter().enumerate() {
        lam[c] = lam_active[k];
        for (ai, yi) in a.iter_mut().zip(&y[c]) {
            *ai -= *yi * lam_active[k];
        }
    }
    (a, lam)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stuck_clutch_joins_two_inertias() {
        // J1 a1 = T − λ, J2 a2 = −L + λ, a1 = a2 (w = e1 − e2): a = (T − L)/(J1 + J2),
        // λ = (J2 T + J1 L)/(J1 + J2).
        let (j1, j2, t, l) = (0.25f64, 1.2f64, 40.0f64, 15.0f64);
        let w = [[1.0, -1.0]];
        let (a, lam) = constrained([[j1, 0.0], [0.0, j2]], [t, -l], w, w, [true]);
        let acc = (t - l) / (j1 + j2);
        assert!((a[0] - acc).abs() < 1e-14 && (a[1] - acc).abs() < 1e-14);
        assert!((lam[0] - (j2 * t + j1 * l) / (j1 + j2)).abs() < 1e-13);
        // Inactive: the free accelerations.
        let (a, lam) = constrained(
            [[j1, 0.0], [0.0, j2]],
            [t, -l],
            [[1.0, -1.0]],
            [[1.0, -1.0]],
            [false],
        );
        assert_eq!((a[0], a[1], lam[0]), (t / j1, -l / j2, 0.0));
    }

    #[test]
    fn two_coupled_and_a_redundant_constraint() {
        // Three unit inertias in a row, both clutches stuck: all move as one.
        let m = [[1.0f64, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]];
        let f = [6.0, 0.0, 0.0];
        let w = [[1.0, -1.0, 0.0], [0.0, 1.0, -1.0], [1.0, 0.0, -1.0]];
        let (a, lam) = constrained(m, f, w, w, [true, true, false]);
        for ai in a {
            assert!((ai - 1.0).abs() < 1e-14, "{a:?}");
        }
        // λ1 passes what J2 and J3 need (5), λ2 what J3 needs (3).
        assert!(
            (lam[0] - 5.0).abs() < 1e-13 && (lam[1] - 3.0).abs() < 1e-13,
            "{lam:?}"
        );
        // The third row is their sum: with all three active the motion is the same.
        let (a, lam) = constrained(m, f, w, w, [true, true, true]);
        for ai in a {
            assert!((ai - 1.0).abs() < 1e-13, "{a:?}");
        }
        // The torques still transmit 5 across the first gap and 3 across the second.
        assert!((lam[0] + lam[2] - 5.0).abs() < 1e-12 && (lam[1] + lam[2] - 3.0).abs() < 1e-12);
    }
}
