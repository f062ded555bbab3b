//! Linearisation at an operating point: the state-space model `(A, B, C, D)`.
//!
//! For `ẋ = f(x, u)`, `y = g(x)` near `(x_eq, u_eq)`, deviations `δx = x − x_eq`,
//! `δu = u − u_eq`, `δy = y − g(x_eq)` obey, to first order,
//!
//! ```text
//! δẋ = A δx + B δu,   δy = C δx + D δu,
//! A = ∂f/∂x,  B = ∂f/∂u,  C = ∂g/∂x,  D = 0
//! ```
//!
//! (`D = 0` because declared outputs are combinations of angles and speeds, never of inputs).
//! `A` comes from one `DualSVec64<N>` pass, `B` from one `Dual64` pass per input, `C` from a
//! dual pass through the output ([`crate::jacobian_x`], [`crate::jacobian_u`],
//! [`crate::output_row`]): exact derivatives, no finite differences. This is what MATLAB's
//! `jacobian` + `subs` does symbolically in the report's Listing 2.
//!
//! Note the report's own `C = [1 0 −R3/R2]` is not the twist: it is row 2 of `A`, the twist
//! *rate* `q̇2 = q1 − (R3/R2) q3`. The twist is `C = [0 1 0]`.

use nalgebra::{Complex, DMatrix, SVector};

use crate::Model;
use crate::equilibrium::{Equilibrium, EquilibriumOptions, equilibrium};
use crate::error::{AnalysisError, check_finite};
use crate::linalg::eigenvalues::eigenvalues;
use crate::model::derivatives::{jacobian_u, jacobian_x, output_row};
use crate::model::params::ParamSet;

/// A continuous-time linear state-space model `ẋ = A x + B u`, `y = C x + D u`
/// (MATLAB's `ss(A, B, C, D)`).
///
/// The fields are public for reading; build with [`StateSpace::new`], which checks shapes and
/// finiteness. Routines taking a `StateSpace` re-check the shapes, so a hand-edited one cannot
/// cause a panic.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix, `n × n`.
    pub a: DMatrix<f64>,
    /// Input matrix, `n × m`.
    pub b: DMatrix<f64>,
    /// Output matrix, `p × n`.
    pub c: DMatrix<f64>,
    /// Feedthrough, `p × m`.
    pub d: DMatrix<f64>,
}

impl StateSpace {
    /// A state-space model from user matrices.
    ///
    /// Errors: [`AnalysisError::Dimension`] unless `A` is `n × n`, `B` is `n × m`, `C` is
    /// `p × n`, `D` is `p × m`; [`AnalysisError::NonFinite`] for a NaN/∞ entry.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, AnalysisError> {
        let ss = Self { a, b, c, d };
        ss.check("StateSpace::new")?;
        Ok(ss)
    }

    /// A SISO model from row-major slices: `a` is `n·n` values, `b` and `c` are `n` values.
    pub fn siso(a: &[f64], b: &[f64], c: &[f64], d: f64) -> Result<Self, AnalysisError> {
        let n = b.len();
        if a.len() != n * n || c.len() != n {
            return Err(AnalysisError::Dimension {
                context: "StateSpace::siso",
                what: "a / c",
                got: format!("{} / {} values", a.len(), c.len()),
                expected: format!("{} / {} values (n = {n} from b)", n * n, n),
            });
        }
        Self::new(
            DMatrix::from_row_slice(n, n, a),
            DMatrix::from_column_slice(n, 1, b),
            DMatrix::from_row_slice(1, n, c),
            DMatrix::from_element(1, 1, d),
        )
    }

    /// Check shapes and finiteness; `context` names the caller in the error.
    pub fn check(&self, context: &'static str) -> Result<(), AnalysisError> {
        let n = self.a.nrows();
        let m = self.b.ncols();
        let p = self.c.nrows();
        let shape = |x: &DMatrix<f64>| format!("{}×{}", x.nrows(), x.ncols());
        let want = [
            ("A", &self.a, (n, n)),
            ("B", &self.b, (n, m)),
            ("C", &self.c, (p, n)),
            ("D", &self.d, (p, m)),
        ];
        for (what, mat, (r, c)) in want {
            if mat.shape() != (r, c) {
                return Err(AnalysisError::Dimension {
                    context,
                    what,
                    got: shape(mat),
                    expected: format!("{r}×{c}"),
                });
            }
        }
        for (what, mat) in [
            ("A", &self.a),
            ("B", &self.b),
            ("C", &self.c),
            ("D", &self.d),
        ] {
            if let Some(k) = mat.iter().position(|v| !v.is_finite()) {
                let (rows, cols) = mat.shape();
                let (i, j) = (k % rows, k / rows);
                return Err(AnalysisError::NonFinite {
                    what,
                    index: i * cols + j,
                    value: mat[k],
                    context,
                });
            }
        }
        Ok(())
    }

    /// Number of states `n`.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs `m`.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs `p`.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Whether the model has one input and one output.
    pub fn is_siso(&self) -> bool {
        self.n_inputs() == 1 && self.n_outputs() == 1
    }

    /// [`AnalysisError::NotSiso`] unless SISO; `context` names the caller.
    pub fn require_siso(&self, context: &'static str) -> Result<(), AnalysisError> {
        if self.is_siso() {
            Ok(())
        } else {
            Err(AnalysisError::NotSiso {
                context,
                b_rows: self.b.nrows(),
                b_cols: self.b.ncols(),
                c_rows: self.c.nrows(),
                c_cols: self.c.ncols(),
            })
        }
    }

    /// The SISO channel `input → output`: the same `A`, column `input` of `B`, row `output`
    /// of `C`, entry `(output, input)` of `D`.
    ///
    /// Errors: [`AnalysisError::Dimension`] for a channel the model lacks.
    pub fn channel(&self, output: usize, input: usize) -> Result<Self, AnalysisError> {
        if output >= self.n_outputs() || input >= self.n_inputs() {
            return Err(AnalysisError::Dimension {
                context: "StateSpace::channel",
                what: "channel",
                got: format!("output {output}, input {input}"),
                expected: format!("output < {}, input < {}", self.n_outputs(), self.n_inputs()),
            });
        }
        Self::new(
            self.a.clone(),
            self.b.columns(input, 1).into_owned(),
            self.c.rows(output, 1).into_owned(),
            self.d.view((output, input), (1, 1)).into_owned(),
        )
    }

    /// The same dynamics with another output: `C` and `D` replaced (e.g. the report's
    /// `C = [1 0 −R3/R2]`, or the twist `C = [0 1 0]`).
    pub fn with_output(&self, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self, AnalysisError> {
        Self::new(self.a.clone(), self.b.clone(), c, d)
    }

    /// The poles: eigenvalues of `A` (MATLAB's `pole(sys)` / `eig(A)`), with rounding-level
    /// parts as exact zeros (see [`eigenvalues`]).
    pub fn poles(&self) -> Result<Vec<Complex<f64>>, AnalysisError> {
        self.check("StateSpace::poles")?;
        eigenvalues(&self.a, "A", "poles")
    }

    /// Steady-state gain matrix `G(0) = D − C A⁻¹ B` (MATLAB's `dcgain` for a model without a
    /// pole at the origin).
    ///
    /// Errors: [`AnalysisError::Singular`] if `A` is singular to working precision (a pole at
    /// `s = 0`: a free rigid-body mode or an integrator). For a SISO channel,
    /// [`crate::TransferFunction::dc_gain`] handles that case (cancelling a zero at the
    /// origin, or returning ±∞).
    pub fn dc_gain(&self) -> Result<DMatrix<f64>, AnalysisError> {
        const CTX: &str = "dc_gain = D − C A⁻¹ B";
        self.check(CTX)?;
        let n = self.n_states();
        if n == 0 {
            return Ok(self.d.clone());
        }
        let lu = self.a.clone().lu();
        let u = lu.u();
        let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
        for i in 0..n {
            lo = lo.min(u[(i, i)].abs());
            hi = hi.max(u[(i, i)].abs());
        }
        let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
        let singular = AnalysisError::Singular {
            what: "A",
            context: CTX,
            rcond,
        };
        if rcond <= n as f64 * f64::EPSILON {
            return Err(singular);
        }
        let x = lu.solve(&self.b).ok_or(singular)?;
        Ok(&self.d - &self.c * x)
    }
}

/// Linearise `model` at `(x_eq, u_eq)` with the named output: `A = ∂f/∂x`, `B = ∂f/∂u` (all
/// inputs, in [`Model::INPUTS`] order), `C = ∂y/∂x` of that output, `D = 0`.
///
/// `x_eq` need not be an equilibrium (the Jacobians exist anywhere), but the linear model
/// describes deviations only about one; see [`linearize_at_equilibrium`].
///
/// Errors: [`AnalysisError::UnknownOutput`], [`AnalysisError::Param`],
/// [`AnalysisError::Dimension`] (wrong number of inputs), [`AnalysisError::NonFinite`].
pub fn linearize<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    x_eq: &SVector<f64, N>,
    u_eq: &[f64],
    output_name: &str,
) -> Result<StateSpace, AnalysisError> {
    linearize_outputs(model, params, x_eq, u_eq, &[output_name])
}

/// [`linearize`] with several outputs (every input–output channel at once): `C` has one row
/// per name, in order; `D = 0`. All declared outputs: `&M::OUTPUTS`.
///
/// Errors: as [`linearize`]; [`AnalysisError::Dimension`] for an empty list.
pub fn linearize_outputs<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    x_eq: &SVector<f64, N>,
    u_eq: &[f64],
    outputs: &[&str],
) -> Result<StateSpace, AnalysisError> {
    const CTX: &str = "linearize";
    params.validate()?;
    let indices = output_indices(model, outputs)?;
    if u_eq.len() != M::INPUTS.len() {
        return Err(AnalysisError::Dimension {
            context: CTX,
            what: "u_eq",
            got: u_eq.len().to_string(),
            expected: format!("{} (inputs {:?})", M::INPUTS.len(), M::INPUTS),
        });
    }
    check_finite(x_eq.as_slice(), "x_eq", CTX)?;
    check_finite(u_eq, "u_eq", CTX)?;
    let p = params.values();
    let (_, a) = jacobian_x(model, &p, x_eq, u_eq);
    let b = jacobian_u(model, &p, x_eq, u_eq);
    let mut c = DMatrix::zeros(indices.len(), N);
    for (row, &index) in indices.iter().enumerate() {
        let r = output_row(model, &p, index, x_eq);
        for j in 0..N {
            c[(row, j)] = r[j];
        }
    }
    StateSpace::new(
        DMatrix::from_iterator(N, N, a.iter().copied()),
        b,
        c,
        DMatrix::zeros(indices.len(), M::INPUTS.len()),
    )
}

/// The output an analysis shows when none is named: `twist` where declared (the report's
/// channel), else the model's first; `None` for a model without outputs.
pub fn default_output<M: Model<N>, const N: usize>(model: &M) -> Option<usize> {
    model
        .output_index("twist")
        .or(if M::OUTPUTS.is_empty() { None } else { Some(0) })
}

/// The indices of the named outputs; an unknown name, or no name at all, is an error.
pub(crate) fn output_indices<M: Model<N>, const N: usize>(
    model: &M,
    outputs: &[&str],
) -> Result<Vec<usize>, AnalysisError> {
    if outputs.is_empty() {
        return Err(AnalysisError::Dimension {
            context: "linearize",
            what: "outputs",
            got: "none".into(),
            expected: format!("at least one of {}", M::OUTPUTS.join(", ")),
        });
    }
    outputs
        .iter()
        .map(|name| {
            model
                .output_index(name)
                .ok_or_else(|| AnalysisError::UnknownOutput {
                    name: name.to_string(),
                    known: M::OUTPUTS.join(", "),
                })
        })
        .collect()
}

/// Solve the equilibrium at constant inputs `u_eq` ([`equilibrium`]) and linearise there.
pub fn linearize_at_equilibrium<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u_eq: &[f64],
    output_name: &str,
    opts: &EquilibriumOptions<N>,
) -> Result<(Equilibrium<N>, StateSpace), AnalysisError> {
    let eq = equilibrium(model, params, u_eq, opts)?;
    let ss = linearize(model, params, &eq.x, u_eq, output_name)?;
    Ok((eq, ss))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_models::{Rigid, TiltParams};
    use crate::model::derivatives::energy_residual;
    use nalgebra::Vector3;

    /// The hand model is itself checked: the energy identity holds at a random-ish state.
    #[test]
    fn hand_model_satisfies_the_energy_identity() {
        let p = TiltParams::default().values();
        for x in [Vector3::new(0.3, -0.01, 1.7), Vector3::new(-2.0, 0.05, 0.4)] {
            let (res, scale) = energy_residual(&Rigid, &p, &x, &[7.0]);
            assert!(res.abs() <= 1e-13 * scale, "{res} vs {scale}");
        }
    }

    /// A, B, C against the hand-derived Jacobian of (20)–(22) at an arbitrary state:
    /// ∂q̇1/∂q = [−B1/J1, −K1/J1, 0], ∂q̇2/∂q = [1, 0, −R3/R2],
    /// ∂q̇3/∂q = [0, K1R2R3/den, −R2²(c3 + 3β q3²)/den], B = [1/J1, 0, 0]ᵀ.
    #[test]
    fn jacobians_match_the_hand_derivation() {
        let p = TiltParams::default();
        let x = Vector3::new(0.06, 9.4e-4, 0.123);
        let ss = linearize(&Rigid, &p, &x, &[1.0], "twist").unwrap();
        let den = p.j2 * p.r3 * p.r3 + p.j3 * p.r2 * p.r2;
        let expect_a = [
            [-p.b1 / p.j1, -p.k1 / p.j1, 0.0],
            [1.0, 0.0, -p.r3 / p.r2],
            [
                0.0,
                p.k1 * p.r2 * p.r3 / den,
                -p.r2 * p.r2 * (p.c3 + 3.0 * p.beta * x[2] * x[2]) / den,
            ],
        ];
        for (i, row) in expect_a.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                assert!(
                    (ss.a[(i, j)] - e).abs() <= 1e-14 * e.abs().max(1.0),
                    "A[{i}{j}]"
                );
            }
        }
        assert_eq!(ss.b.as_slice(), &[1.0 / p.j1, 0.0, 0.0]);
        assert_eq!(ss.c.as_slice(), &[0.0, 1.0, 0.0]);
        assert_eq!(ss.d.as_slice(), &[0.0]);
        // The report's output: C = [1 0 −R3/R2] = row 2 of A.
        let ss = linearize(&Rigid, &p, &x, &[1.0], "twist_rate").unwrap();
        assert_eq!(ss.c.as_slice(), &[1.0, 0.0, -0.5]);
    }

    #[test]
    fn linearize_errors() {
        let p = TiltParams::default();
        let x = Vector3::zeros();
        let e = linearize(&Rigid, &p, &x, &[1.0], "speed").unwrap_err();
        assert!(e.to_string().contains("twist, twist_rate"), "{e}");
        let e = linearize(
            &Rigid,
            &p,
            &Vector3::new(f64::NAN, 0.0, 0.0),
            &[1.0],
            "twist",
        )
        .unwrap_err();
        assert!(
            matches!(e, AnalysisError::NonFinite { what: "x_eq", .. }),
            "{e}"
        );
        let e = StateSpace::siso(&[1.0, 2.0, 3.0], &[1.0, 0.0], &[1.0, 0.0], 0.0).unwrap_err();
        assert!(matches!(e, AnalysisError::Dimension { .. }), "{e}");
        let e = StateSpace::new(
            DMatrix::zeros(2, 2),
            DMatrix::zeros(3, 1),
            DMatrix::zeros(1, 2),
            DMatrix::zeros(1, 1),
        )
        .unwrap_err();
        assert!(e.to_string().contains("B is 3×1, expected 2×1"), "{e}");
    }

    #[test]
    fn dc_gain_of_a_singular_a_is_a_typed_error() {
        // A free inertia: ẋ = u/J, A = [0].
        let ss = StateSpace::siso(&[0.0], &[0.5], &[1.0], 0.0).unwrap();
        let e = ss.dc_gain().unwrap_err();
        assert!(
            matches!(e, AnalysisError::Singular { what: "A", .. }),
            "{e}"
        );
        // A first-order lag k/(τs + 1): A = −1/τ, B = k/τ, C = 1, DC gain k.
        let ss = StateSpace::siso(&[-0.5], &[1.5], &[1.0], 0.0).unwrap();
        assert!((ss.dc_gain().unwrap()[(0, 0)] - 3.0).abs() < 1e-15);
    }
}
