//! LU factorisation with partial pivoting, `P A = L U` (unit lower `L`), for the iteration
//! matrices `I/(γh) − J` of the stiff solver [`rodas`](mod@crate::ode::rodas).
//!
//! A small partial-pivoting Doolittle routine on `SMatrix` (the algorithm of nalgebra's `LU`
//! and of Hairer's DEC). nalgebra's `LU` on a const-generic `SMatrix<f64, N, N>` requires the
//! bound `Const<N>: DimMin<Const<N>, Output = Const<N>>`, which would leak into the signature
//! of every generic caller; this one needs no bounds, allocates nothing, and reports a zero or
//! non-finite pivot as singular.
//!
//! **Large systems.** Up to [`STACK_LU_MAX`] states the matrix and its factors live on the
//! stack ([`Lu`]). Above, they are built and factorised on the heap, row-major (`HeapLu`,
//! the same operations in the same order, so the same factors): a step holds several
//! `N × N` matrices, and at 399 states (a 200-lump chain) each is 1.3 MB, more than a
//! thread's stack allows in an unoptimised build. The solver chooses at monomorphisation
//! (`if const`), so small systems run exactly the stack code.

use nalgebra::{SMatrix, SVector};

/// LU factorisation with partial pivoting, `P A = L U` (unit lower `L`), on the stack.
#[derive(Clone, Copy, Debug)]
pub struct Lu<const N: usize> {
    lu: SMatrix<f64, N, N>,
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorise `a`; `None` if a pivot is zero or not finite (the matrix is singular to
    /// working precision, or contains NaN/inf).
    #[inline]
    pub fn factor(mut a: SMatrix<f64, N, N>) -> Option<Self> {
        let mut perm: [usize; N] = core::array::from_fn(|i| i);
        for k in 0..N {
            let mut p = k;
            let mut big = a[(k, k)].abs();
            for i in k + 1..N {
                let v = a[(i, k)].abs();
                if v > big || v.is_nan() {
                    big = v;
                    p = i;
                }
            }
            if !(big > 0.0 && big.is_finite()) {
                return None;
            }
            if p != k {
                a.swap_rows(k, p);
                perm.swap(k, p);
            }
            let pivot = a[(k, k)];
            for i in k + 1..N {
                let l = a[(i, k)] / pivot;
                a[(i, k)] = l;
                if l != 0.0 {
                    for j in k + 1..N {
                        let akj = a[(k, j)];
                        a[(i, j)] -= l * akj;
                    }
                }
            }
        }
        Some(Self { lu: a, perm })
    }

    /// Solve `A x = b`.
    #[inline]
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = SVector::<f64, N>::from_fn(|i, _| b[self.perm[i]]);
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[(i, j)] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= self.lu[(i, j)] * x[j];
            }
            x[i] = s / self.lu[(i, i)];
        }
        x
    }
}

/// Largest dimension whose iteration matrix is factorised on the stack ([`Lu`]); larger
/// systems use a heap-allocated, row-major factorisation with the same arithmetic.
pub const STACK_LU_MAX: usize = 32;

/// The shifted matrix `d·I − J` (with `d = 1/(γh)`, the iteration matrix of a Rosenbrock
/// step), on the stack.
#[inline]
pub(crate) fn shifted<const N: usize>(jac: &SMatrix<f64, N, N>, d: f64) -> SMatrix<f64, N, N> {
    let mut m = -jac;
    for i in 0..N {
        m[(i, i)] += d;
    }
    m
}

/// What a solver's stages need of a factorised iteration matrix.
pub(crate) trait Solve<const N: usize> {
    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N>;
}

impl<const N: usize> Solve<N> for Lu<N> {
    #[inline]
    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        Lu::solve(self, b)
    }
}

/// [`Lu`] of a shifted matrix `d·I − J` (a Rosenbrock or implicit method's iteration
/// matrix), built and factorised on the heap, row-major (the row operations of the
/// elimination run along contiguous memory). Same pivoting and the same operations in the
/// same order as [`Lu::factor`] of [`shifted`], hence the same factors.
pub(crate) struct HeapLu<const N: usize> {
    /// Row-major `N × N`.
    lu: Vec<f64>,
    perm: Vec<usize>,
}

impl<const N: usize> HeapLu<N> {
    /// Factorise `d·I − J` (`None`: singular, as [`Lu::factor`]).
    pub(crate) fn factor_shifted(jac: &SMatrix<f64, N, N>, d: f64) -> Option<Self> {
        let mut a = vec![0.0; N * N];
        for i in 0..N {
            for j in 0..N {
                a[i * N + j] = -jac[(i, j)];
            }
            a[i * N + i] += d;
        }
        Self::factor(a)
    }

    /// Factorise the row-major matrix `a`.
    fn factor(mut a: Vec<f64>) -> Option<Self> {
        let mut perm: Vec<usize> = (0..N).collect();
        for k in 0..N {
            let mut p = k;
            let mut big = a[k * N + k].abs();
            for i in k + 1..N {
                let v = a[i * N + k].abs();
                if v > big || v.is_nan() {
                    big = v;
                    p = i;
                }
            }
            if !(big > 0.0 && big.is_finite()) {
                return None;
            }
            if p != k {
                for j in 0..N {
                    a.swap(k * N + j, p * N + j);
                }
                perm.swap(k, p);
            }
            let (upper, lower) = a.split_at_mut((k + 1) * N);
            let row_k = &upper[k * N..];
            let pivot = row_k[k];
            for row_i in lower.chunks_exact_mut(N) {
                let l = row_i[k] / pivot;
                row_i[k] = l;
                if l != 0.0 {
                    for j in k + 1..N {
                        row_i[j] -= l * row_k[j];
                    }
                }
            }
        }
        Some(Self { lu: a, perm })
    }
}

impl<const N: usize> Solve<N> for HeapLu<N> {
    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let lu = &self.lu;
        let mut x = SVector::<f64, N>::from_fn(|i, _| b[self.perm[i]]);
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                s -= lu[i * N + j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= lu[i * N + j] * x[j];
            }
            x[i] = s / lu[i * N + i];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic, non-symmetric test Jacobian whose iteration matrix needs pivoting.
    fn test_jacobian<const N: usize>() -> SMatrix<f64, N, N> {
        let mut z: u64 = 0x2545_F491_4F6C_DD1D;
        SMatrix::from_fn(|i, j| {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            let u = (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            if i == j { 50.0 * u } else { 10.0 * u }
        })
    }

    fn heap_equals_stack<const N: usize>() {
        let jac = test_jacobian::<N>();
        let b = SVector::<f64, N>::from_fn(|i, _| (i as f64 + 1.0).sin());
        // d = 1/(γh) for Rodas4's γ = 1/4 and h = 1e-3, 0.05, 1.
        for d in [4000.0, 80.0, 4.0] {
            let stack = Lu::factor(shifted(&jac, d)).unwrap();
            let heap = HeapLu::<N>::factor_shifted(&jac, d).unwrap();
            assert_eq!(stack.perm.to_vec(), heap.perm, "N = {N}, d = {d}");
            for i in 0..N {
                for j in 0..N {
                    assert_eq!(stack.lu[(i, j)], heap.lu[i * N + j], "N = {N}, ({i}, {j})");
                }
            }
            assert_eq!(Solve::solve(&stack, &b), Solve::solve(&heap, &b));
        }
    }

    #[test]
    fn heap_factorisation_equals_the_stack_one_exactly() {
        heap_equals_stack::<5>();
        heap_equals_stack::<40>();
        // Singular on both paths: J = d·I makes the shifted matrix zero.
        let d = 8.0;
        let jac = SMatrix::<f64, 40, 40>::identity() * d;
        assert!(HeapLu::<40>::factor_shifted(&jac, d).is_none());
        assert!(Lu::factor(shifted(&jac, d)).is_none());
    }

    #[test]
    fn lu_solves_and_detects_singularity() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let b = nalgebra::Vector3::new(1.0, 2.0, 3.0);
        let x = Lu::factor(a).unwrap().solve(&b);
        assert!((a * x - b).amax() < 1e-14);
        let s = SMatrix::<f64, 3, 3>::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(Lu::factor(s).is_none());
        let mut n = a;
        n[(1, 1)] = f64::NAN;
        assert!(Lu::factor(n).is_none());
    }
}
