//! Exact sensitivities of an equilibrium and of its damped modes to every parameter.
//!
//! **Equilibrium.** At `f(x_eq, u; p) = 0` the implicit function theorem gives
//! `∂x_eq/∂p_j = −A⁻¹ ∂f/∂p_j`, with `A = ∂f/∂x` at the equilibrium (one `Dual64` pass per
//! parameter for `∂f/∂p_j`, [`derivatives::sensitivity`](crate::derivatives::sensitivity)).
//!
//! **Linearisation.** `A(p) = f_x(x_eq(p), u; p)` has the total derivative
//! `dA/dp_j = ∂A/∂p_j + Σ_i ∂A/∂x_i · ∂x_eq,i/∂p_j`: the derivative of `f_x` along the
//! direction `(δx, δp) = (∂x_eq/∂p_j, e_j)`. Its column `k` is the mixed second derivative
//! `∂²f/∂x_k ∂(δx, δp)`, read from one `HyperDual64` pass with `ε₁` along `x_k` and `ε₂`
//! along the direction (`N` passes per parameter, each the cost of one right-hand side).
//!
//! **Eigenvalues.** For a simple eigenvalue `λ` with right and left eigenvectors `v`, `w`
//! (`A v = λ v`, `wᴴ A = λ wᴴ`), `∂λ/∂p = wᴴ (dA/dp) v / (wᴴ v)` (Wilkinson, *The Algebraic
//! Eigenvalue Problem*, 1965, §2.8). `v` and `w` are the right and left singular vectors of
//! the smallest singular value of `A − λI` (complex SVD). From `λ = σ + iω_d`:
//! `ω_n = |λ|`, `ζ = −σ/|λ|`, so
//!
//! ```text
//! ∂ω_n = Re(λ̄ ∂λ)/|λ|,   ∂ζ = −(∂σ·|λ| − σ·∂ω_n)/|λ|²,   elasticity = (p/ω_n)·∂ω_n/∂p.
//! ```
//!
//! **Repeated eigenvalues.** Where two eigenvalues nearly coincide (relative gap below
//! [`SensitivityOptions::repeated_gap`], or an eigenvalue condition number above
//! [`SensitivityOptions::max_condition`]) the eigenvalue is not differentiable in general and
//! `wᴴ v` is near zero: such a mode is flagged [`ModeSensitivity::repeated`] and its
//! derivatives are NaN rather than a meaningless number. A complex pair whose imaginary part
//! is that small (near the double real pole of critical damping) is flagged too.
//!
//! No finite differences: every derivative is the dual-number derivative of the model's
//! straight-line code, exact to rounding.

use nalgebra::{Complex, DMatrix, DVector};
use num_dual::HyperDual64;

use crate::Model;
use crate::derivatives::{jacobian_x, sensitivity};
use crate::equilibrium::{EquilibriumOptions, equilibrium};
use crate::error::AnalysisError;
use crate::linalg::eigenvalues::eigenvalues;
use crate::model::params::ParamSet;

pub(crate) const CTX: &str = "modal sensitivity";

/// Options of [`modal_sensitivity`].
#[derive(Clone, Debug)]
pub struct SensitivityOptions<const N: usize> {
    /// How the equilibrium is found. Default: [`EquilibriumOptions::default`].
    pub equilibrium: EquilibriumOptions<N>,
    /// Two eigenvalues `λ, μ` count as repeated when `|λ − μ| ≤ repeated_gap · max(|λ|,
    /// |μ|)`. Default `1e-8`.
    pub repeated_gap: f64,
    /// A mode also counts as repeated when the condition number `‖w‖‖v‖/|wᴴv|` of its
    /// eigenvalue exceeds this: a defective double eigenvalue (critical damping) is split
    /// by rounding into two at a relative gap of order `√eps ≈ 1.5e-8`, which the gap test
    /// alone may miss, but their `wᴴv` is of that order too. Default `1e6`.
    pub max_condition: f64,
}

impl<const N: usize> Default for SensitivityOptions<N> {
    fn default() -> Self {
        Self {
            equilibrium: EquilibriumOptions::default(),
            repeated_gap: 1e-8,
            max_condition: 1e6,
        }
    }
}

/// The sensitivities of one damped mode (a complex pair, given by its pole with `Im > 0`,
/// or a real pole); the vectors have one entry per parameter, in
/// [`ModalSensitivity::params`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeSensitivity {
    /// The pole `σ + iω_d` (`Im ≥ 0`).
    pub pole: Complex<f64>,
    /// Natural frequency `|λ|` (rad/s).
    pub wn: f64,
    /// Damping ratio `−σ/|λ|`.
    pub zeta: f64,
    /// `∂λ/∂p_j`.
    pub dpole: Vec<Complex<f64>>,
    /// `∂ω_n/∂p_j`.
    pub dwn: Vec<f64>,
    /// `∂ζ/∂p_j`.
    pub dzeta: Vec<f64>,
    /// `(p_j/ω_n)·∂ω_n/∂p_j`: the relative change of `ω_n` per relative change of `p_j`.
    pub elasticity: Vec<f64>,
    /// The eigenvalue nearly coincides with another (see the module documentation): the
    /// derivatives are NaN.
    pub repeated: bool,
}

/// Equilibrium and modal sensitivities of a model at constant inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalSensitivity {
    /// Parameter names ([`ParamSet::INFO`] order).
    pub params: Vec<&'static str>,
    /// Parameter values.
    pub values: Vec<f64>,
    /// The equilibrium state.
    pub x: Vec<f64>,
    /// `∂x_eq/∂p_j` per parameter.
    pub dx: Vec<(&'static str, Vec<f64>)>,
    /// One entry per real pole and per complex pair, in increasing `ω_n` (as
    /// [`damped_modes`](crate::damped_modes)).
    pub modes: Vec<ModeSensitivity>,
}

impl ModalSensitivity {
    /// The index of a parameter by name.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| *p == name)
    }
}

/// Equilibrium sensitivities `∂x_eq/∂p` and the sensitivities of every damped mode's pole,
/// `ω_n` and `ζ` to every parameter of the model, exact (see the module documentation).
///
/// Errors: those of [`equilibrium`](fn@equilibrium) and of
/// [`eigenvalues`]; [`AnalysisError::Singular`] if `A = ∂f/∂x` is
/// singular at the equilibrium (a free rigid-body mode: the equilibrium is not isolated and
/// has no derivative); [`AnalysisError::InvalidArgument`] for a `repeated_gap` that is not
/// finite and ≥ 0.
pub fn modal_sensitivity<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    opts: &SensitivityOptions<N>,
) -> Result<ModalSensitivity, AnalysisError> {
    if !(opts.repeated_gap.is_finite() && opts.repeated_gap >= 0.0) {
        return Err(AnalysisError::InvalidArgument {
            name: "repeated_gap",
            context: CTX,
            reason: format!("must be finite and ≥ 0, got {}", opts.repeated_gap),
        });
    }
    if opts.max_condition.is_nan() || opts.max_condition < 1.0 {
        return Err(AnalysisError::InvalidArgument {
            name: "max_condition",
            context: CTX,
            reason: format!("must be ≥ 1, got {}", opts.max_condition),
        });
    }
    let eq = equilibrium(model, params, u, &opts.equilibrium)?;
    let p = params.values();
    let names: Vec<&'static str> = M::Params::INFO.iter().map(|i| i.name).collect();
    let (_, a_s) = jacobian_x(model, &p, &eq.x, u);
    let a = DMatrix::from_column_slice(N, N, a_s.as_slice());
    let lu = a.clone().lu();
    let singular = AnalysisError::Singular {
        what: "Jacobian ∂f/∂x",
        context: "∂x_eq/∂p = −A⁻¹ ∂f/∂p",
        rcond: 0.0,
    };
    if !lu.is_invertible() {
        return Err(singular);
    }
    let mut dx = Vec::with_capacity(names.len());
    for name in &names {
        let fp = sensitivity(model, params, name, &eq.x, u)?;
        let rhs = DVector::from_iterator(N, fp.iter().map(|v| -v));
        let d = lu.solve(&rhs).ok_or(singular.clone())?;
        // `+ 0.0` turns the `−0` of `−A⁻¹·0` into `0`.
        dx.push((*name, d.iter().map(|v| v + 0.0).collect::<Vec<f64>>()));
    }
    let da: Vec<DMatrix<f64>> = dx
        .iter()
        .enumerate()
        .map(|(j, (_, d))| total_derivative_of_a(model, &p, eq.x.as_slice(), u, j, d))
        .collect();

    let modes = modes_of(&a, &da, &p, opts.repeated_gap, opts.max_condition)?;
    Ok(ModalSensitivity {
        params: names,
        values: p,
        x: eq.x.iter().copied().collect(),
        dx,
        modes,
    })
}

/// The damped modes of `a` with their sensitivities, given `dA/dp_j`, in increasing `ω_n`.
pub(crate) fn modes_of(
    a: &DMatrix<f64>,
    da: &[DMatrix<f64>],
    p: &[f64],
    gap: f64,
    max_condition: f64,
) -> Result<Vec<ModeSensitivity>, AnalysisError> {
    let poles = eigenvalues(a, "A", CTX)?;
    let mut modes: Vec<ModeSensitivity> = poles
        .iter()
        .enumerate()
        .filter(|(_, l)| l.im >= 0.0)
        .map(|(i, &l)| {
            let repeated = poles
                .iter()
                .enumerate()
                .any(|(k, &m)| k != i && (l - m).norm() <= gap * l.norm().max(m.norm()));
            mode_sensitivity(a, l, da, p, repeated, max_condition)
        })
        .collect();
    modes.sort_by(|x, y| x.wn.total_cmp(&y.wn));
    Ok(modes)
}

/// `dA/dp_j`: column `k` is `∂²f/∂x_k ∂(δx, e_j)` at the point, one `HyperDual64` pass per
/// column (`ε₁` along `x_k`, `ε₂` along `(δx, e_j)`).
fn total_derivative_of_a<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64],
    u: &[f64],
    j: usize,
    dxj: &[f64],
) -> DMatrix<f64> {
    let pd: Vec<HyperDual64> = p
        .iter()
        .enumerate()
        .map(|(i, &v)| HyperDual64::new(v, 0.0, if i == j { 1.0 } else { 0.0 }, 0.0))
        .collect();
    let ud: Vec<HyperDual64> = u.iter().map(|&v| HyperDual64::from(v)).collect();
    let mut da = DMatrix::zeros(N, N);
    for k in 0..N {
        let xd: [HyperDual64; N] = core::array::from_fn(|i| {
            HyperDual64::new(x[i], if i == k { 1.0 } else { 0.0 }, dxj[i], 0.0)
        });
        let f = model.rhs(&pd, &xd, &ud);
        for (i, fi) in f.iter().enumerate() {
            da[(i, k)] = fi.eps1eps2;
        }
    }
    da
}

/// The sensitivities of the eigenvalue `l` of `a`, given `dA/dp_j` for every parameter.
fn mode_sensitivity(
    a: &DMatrix<f64>,
    l: Complex<f64>,
    da: &[DMatrix<f64>],
    p: &[f64],
    repeated: bool,
    max_condition: f64,
) -> ModeSensitivity {
    let wn = l.norm();
    let zeta = if wn > 0.0 { -l.re / wn } else { f64::NAN };
    let nan = |n: usize| vec![f64::NAN; n];
    let np = da.len();
    let (v, w) = eigenvectors(a, l);
    let wv = w.dotc(&v);
    // v and w are unit vectors (singular vectors).
    let repeated = repeated || wv.norm() * max_condition <= 1.0 || wv.norm().is_nan();
    if repeated || wn == 0.0 {
        return ModeSensitivity {
            pole: l,
            wn,
            zeta,
            dpole: vec![Complex::new(f64::NAN, f64::NAN); np],
            dwn: nan(np),
            dzeta: nan(np),
            elasticity: nan(np),
            repeated,
        };
    }
    let mut dpole = Vec::with_capacity(np);
    let (mut dwn, mut dzeta, mut elasticity) = (
        Vec::with_capacity(np),
        Vec::with_capacity(np),
        Vec::with_capacity(np),
    );
    for (daj, &pj) in da.iter().zip(p) {
        let dac = daj.map(|x| Complex::new(x, 0.0));
        let dl = w.dotc(&(&dac * &v)) / wv;
        // A real eigenvalue of a real matrix stays real.
        let dl = if l.im == 0.0 {
            Complex::new(dl.re, 0.0)
        } else {
            dl
        };
        let dw = (l.conj() * dl).re / wn;
        dpole.push(dl);
        dwn.push(dw);
        // A real pole keeps `ζ = ±1`: its derivative is an exact zero.
        dzeta.push(if l.im == 0.0 {
            0.0
        } else {
            -(dl.re * wn - l.re * dw) / (wn * wn)
        });
        elasticity.push(pj / wn * dw);
    }
    ModeSensitivity {
        pole: l,
        wn,
        zeta,
        dpole,
        dwn,
        dzeta,
        elasticity,
        repeated,
    }
}

/// Right and left eigenvectors of `a` for its eigenvalue `l`: the right and left singular
/// vectors of the smallest singular value of `A − λI`.
fn eigenvectors(
    a: &DMatrix<f64>,
    l: Complex<f64>,
) -> (DVector<Complex<f64>>, DVector<Complex<f64>>) {
    let n = a.nrows();
    let shifted = DMatrix::from_fn(n, n, |i, k| {
        Complex::new(a[(i, k)], 0.0) - if i == k { l } else { Complex::new(0.0, 0.0) }
    });
    let svd = shifted.svd(true, true);
    let imin = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0, |(i, _)| i);
    let u = svd.u.expect("SVD computed with U");
    let vt = svd.v_t.expect("SVD computed with Vᴴ");
    let v = vt.row(imin).adjoint();
    let w = u.column(imin).into_owned();
    (v, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::modal::damped_modes;
    use crate::linear::test_models::{Rigid, TiltParams};

    fn sens(p: &TiltParams, tm: f64) -> ModalSensitivity {
        modal_sensitivity(&Rigid, p, &[tm], &SensitivityOptions::default()).unwrap()
    }

    /// `(ω_n, ζ)` of every damped mode, re-solved from scratch (equilibrium, Jacobian,
    /// eigenvalues) at the parameters `p`: the route of the central differences.
    fn modes_at(p: &TiltParams, tm: f64) -> Vec<(f64, f64)> {
        let eq = equilibrium(&Rigid, p, &[tm], &EquilibriumOptions::default()).unwrap();
        let (_, a) = jacobian_x(&Rigid, &p.values(), &eq.x, &[tm]);
        let a = DMatrix::from_column_slice(3, 3, a.as_slice());
        let poles = eigenvalues(&a, "A", "test").unwrap();
        damped_modes(&poles)
            .iter()
            .map(|m| (m.wn, m.zeta))
            .collect()
    }

    /// Central differences of `(ω_n, ζ)` of mode `mode` in parameter `name`, step `h`.
    fn central(name: &str, mode: usize, h: f64, tm: f64) -> (f64, f64) {
        let p0 = TiltParams::default();
        let (mut pp, mut pm) = (p0, p0);
        pp.set(name, p0.get(name).unwrap() + h).unwrap();
        pm.set(name, p0.get(name).unwrap() - h).unwrap();
        let (a, b) = (modes_at(&pp, tm)[mode], modes_at(&pm, tm)[mode]);
        ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h))
    }

    /// The closed form of the rigid tiltrotor's equilibrium (report (20)–(22)):
    /// `q1 = r q3`, `q2 = (Tm − B1 q1)/K1`, and `q3` the root of
    /// `g = R2 β q3³ + (R2 c3 + R3 B1 r) q3 − R3 Tm = 0`, `r = R3/R2`. By implicit
    /// differentiation `∂q3/∂B1 = −R3 r q3 / g'(q3)`, `∂q3/∂K1 = 0`.
    #[test]
    fn equilibrium_sensitivity_matches_the_closed_form() {
        let p = TiltParams::default();
        for tm in [1.0, 2.0, 30.0] {
            let s = sens(&p, tm);
            let [q1, q2, q3] = [s.x[0], s.x[1], s.x[2]];
            let r = p.r3 / p.r2;
            let gq = 3.0 * p.r2 * p.beta * q3 * q3 + p.r2 * p.c3 + p.r3 * p.b1 * r;
            // K1: only the twist moves.
            let dk = &s.dx[s.param_index("k1").unwrap()].1;
            let want_k = [0.0, -q2 / p.k1, 0.0];
            // B1.
            let dq3 = -p.r3 * r * q3 / gq;
            let dq1 = r * dq3;
            let want_b = [dq1, -(q1 + p.b1 * dq1) / p.k1, dq3];
            // β: ∂q3/∂β = −R2 q3³/g'.
            let dq3 = -p.r2 * q3.powi(3) / gq;
            let dq1 = r * dq3;
            let want_beta = [dq1, -p.b1 * dq1 / p.k1, dq3];
            let db = &s.dx[s.param_index("b1").unwrap()].1;
            let dbeta = &s.dx[s.param_index("beta").unwrap()].1;
            for (got, want) in [(dk, want_k), (db, want_b), (dbeta, want_beta)] {
                let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for i in 0..3 {
                    assert!(
                        (got[i] - want[i]).abs() <= 1e-12 * scale,
                        "Tm = {tm}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    /// `∂ω_n/∂K1` and `∂ζ/∂B1` (`∂ω_n/∂B1` for the real pole) of every mode against central differences of re-solved
    /// eigenvalues: the error falls ~100× per decade of `h` (truncation `O(h²)`) until
    /// rounding takes over (at `h ~ 1e-4 p`), and at its best is below `1e-7` relative.
    #[test]
    fn mode_sensitivity_matches_central_differences() {
        let tm = 1.0;
        let s = sens(&TiltParams::default(), tm);
        let (k1, b1) = (s.param_index("k1").unwrap(), s.param_index("b1").unwrap());
        for (m, mode) in s.modes.iter().enumerate() {
            assert!(!mode.repeated);
            // A real pole has ζ = 1 whatever the parameters: its ∂ζ is an exact zero, and
            // its ∂ω_n/∂B1 is checked instead.
            let oscillatory = mode.pole.im > 0.0;
            if !oscillatory {
                assert!(mode.dzeta.iter().all(|d| *d == 0.0), "{:?}", mode.dzeta);
            }
            let b1_check = if oscillatory {
                (mode.dzeta[b1], 1usize)
            } else {
                (mode.dwn[b1], 0usize)
            };
            for (name, idx, exact, pick) in [
                ("k1", k1, mode.dwn[k1], 0usize),
                ("b1", b1, b1_check.0, b1_check.1),
            ] {
                let p0 = s.values[idx];
                let errs: Vec<f64> = (1..=6)
                    .map(|e| {
                        let h = p0 * 10f64.powi(-e);
                        let (dw, dz) = central(name, m, h, tm);
                        let fd = if pick == 0 { dw } else { dz };
                        (fd - exact).abs() / exact.abs()
                    })
                    .collect();
                eprintln!(
                    "mode {m} ({:.4} rad/s) ∂/∂{name}: {exact:e}, errors {:?}",
                    mode.wn,
                    errs.iter().map(|e| format!("{e:.1e}")).collect::<Vec<_>>()
                );
                // Truncation regime: h = 1e-1 p, 1e-2 p, 1e-3 p.
                assert!(
                    errs[0] / errs[1] > 50.0 && errs[1] / errs[2] > 50.0,
                    "{errs:?}"
                );
                let best = errs.iter().copied().fold(f64::INFINITY, f64::min);
                assert!(best < 1e-7, "{errs:?}");
            }
        }
    }

    /// Two identical uncoupled oscillators (an exactly repeated pair) and a critically
    /// damped one (a defective double real pole) are flagged, with NaN derivatives; a
    /// distinct pair next to them is not.
    #[test]
    fn repeated_eigenvalues_are_flagged() {
        let osc = |k: f64, c: f64| [[0.0, 1.0], [-k, -c]];
        let block = |blocks: &[[[f64; 2]; 2]]| {
            let n = 2 * blocks.len();
            let mut a = DMatrix::zeros(n, n);
            for (b, m) in blocks.iter().enumerate() {
                for i in 0..2 {
                    for j in 0..2 {
                        a[(2 * b + i, 2 * b + j)] = m[i][j];
                    }
                }
            }
            a
        };
        let a = block(&[osc(4.0, 0.4), osc(4.0, 0.4), osc(9.0, 0.3)]);
        let da = vec![DMatrix::identity(6, 6)];
        let modes = modes_of(&a, &da, &[1.0], 1e-8, 1e6).unwrap();
        let flags: Vec<bool> = modes.iter().map(|m| m.repeated).collect();
        assert_eq!(flags, [true, true, false], "{modes:?}");
        assert!(modes[0].dwn[0].is_nan() && modes[0].dzeta[0].is_nan());
        // ∂λ/∂p for dA = I is exactly 1 for a simple eigenvalue.
        assert!((modes[2].dpole[0] - Complex::new(1.0, 0.0)).norm() < 1e-12);
        let a = block(&[osc(1.0, 2.0), osc(9.0, 0.3)]);
        let da = vec![DMatrix::identity(4, 4)];
        let modes = modes_of(&a, &da, &[1.0], 1e-8, 1e6).unwrap();
        assert!(
            modes.iter().filter(|m| m.wn < 2.0).all(|m| m.repeated),
            "{modes:?}"
        );
        assert!(!modes.last().unwrap().repeated);
        // By its condition number alone (no gap test).
        let modes = modes_of(&a, &da, &[1.0], 0.0, 1e6).unwrap();
        assert!(
            modes.iter().filter(|m| m.wn < 2.0).all(|m| m.repeated),
            "{modes:?}"
        );
    }
}
