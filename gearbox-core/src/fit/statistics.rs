//! What the data say about the fitted parameters: covariance, standard errors, 95 %
//! intervals, correlations, and whether each parameter is identifiable at all.
//!
//! All of it comes from the Jacobian `J = ∂r/∂p` at the optimum, in the original
//! parameters (whatever transform the search used), linearised: the Gauss–Newton
//! covariance `C = σ² (JᵀJ)⁻¹` with `σ² = 2·cost/(m − n) = ‖r‖²/(m − n)`, the unbiased
//! residual variance (Seber & Wild, *Nonlinear Regression*, 1989, §2.1).
//!
//! **Scaling.** Parameters have units, so `JᵀJ` is judged after scaling each column to unit
//! norm, `J_s = J S⁻¹` with `S = diag(‖J_j‖)`: its singular values then measure how well the
//! data separate the parameters, independently of their units. `(JᵀJ)⁻¹ = S⁻¹(J_sᵀJ_s)⁻¹S⁻¹`
//! with `(J_sᵀJ_s)⁻¹ = V Σ⁻² Vᵀ` from the SVD `J_s = U Σ Vᵀ`, never forming `JᵀJ` (whose
//! condition is the square of `J`'s).
//!
//! **Identifiability.** Two ways a parameter escapes the data, both reported as a
//! [`Warning`] and with an infinite standard error (and interval `(−∞, ∞)`), never the
//! finite number a pseudo-inverse would print:
//! * its column is numerically zero ([`Warning::ZeroSensitivity`]): the residuals do not
//!   depend on it. Judged by the relative sensitivity `‖J_j‖·|p_j|` (`‖J_j‖` when `p_j = 0`),
//!   the change of `r` per relative change of `p_j`, against the largest one: zero when below
//!   `10⁻¹²` of it;
//! * `J_sᵀJ_s` is near-singular ([`Warning::NearSingular`]): a singular value `σ_k` of `J_s`
//!   with `(σ_k/σ_max)² < singular_tol` (the ratio for `J_sᵀJ_s`, default `10⁻⁸`). Its right
//!   singular vector `v_k` is a direction in parameter space that the data cannot see; the
//!   parameters with `|v_k,j| ≥ 0.1` are the ones it moves, named in the warning (two of them:
//!   "the data cannot separate a and b"), and excluded from the pseudo-inverse.
//!
//! A pair of identifiable parameters with `|corr| > correlation_tol` (default `0.99`) is
//! reported as [`Warning::Correlated`]: the data determine a combination of the two far
//! better than each. This is a warning, not unidentifiability: its standard errors are finite
//! and honest (large).

use std::fmt;

use nalgebra::{DMatrix, DVector, SVD};

use super::error::FitError;
use super::student_t::{normal_quantile, student_t_quantile};
use super::transform::Transform;

/// A relative sensitivity below this fraction of the largest is a zero column.
const ZERO_COLUMN: f64 = 1e-12;

/// A parameter whose weight in a null vector reaches this is moved by it (unit vector).
const NULL_WEIGHT: f64 = 0.1;

/// How the residual variance `σ²` behind the covariance is obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ErrorScale {
    /// Estimated from the fit, `σ² = ‖r‖²/(m − n)`, with Student-t intervals on `m − n`
    /// degrees of freedom: the residuals are right up to a common unknown scale (unweighted,
    /// or weighted by relative weights). Needs `m > n`.
    #[default]
    Estimated,
    /// Known, `σ² = 1`, with normal (z) intervals: the residuals are already divided by their
    /// true standard deviations (see [`Weighted`](super::Weighted)).
    Known,
}

/// Something the data cannot tell about the parameters (see the
/// [module documentation](self)). Parameters are named by their index in `p0`;
/// [`Warning::describe`] puts names in.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// The residuals do not depend on parameter `index` (its Jacobian column is zero).
    ZeroSensitivity {
        /// The parameter.
        index: usize,
    },
    /// The scaled `JᵀJ` is near-singular: the data determine only combinations of these
    /// parameters, not each.
    NearSingular {
        /// The parameters the null direction moves (weight ≥ 0.1).
        params: Vec<usize>,
        /// `(σ_k/σ_max)²`, the ratio of the singular values of the scaled `JᵀJ`.
        ratio: f64,
    },
    /// Two identifiable parameters whose estimates are almost perfectly correlated.
    Correlated {
        /// First parameter.
        a: usize,
        /// Second parameter.
        b: usize,
        /// Their correlation.
        correlation: f64,
    },
    /// A bounded parameter ended on its bound (within `10⁻⁶` of the width): its linearised
    /// standard error and interval ignore the bound and mean little.
    AtBound {
        /// The parameter.
        index: usize,
        /// The bound it sits on.
        bound: f64,
    },
    /// `m = n`: no residual degrees of freedom, so `σ²` (and every standard error) is
    /// unknown (NaN), unless the scale is [`ErrorScale::Known`].
    NoDegreesOfFreedom,
}

impl Warning {
    /// Whether this warning makes a parameter unidentifiable
    /// ([`ZeroSensitivity`](Warning::ZeroSensitivity) or
    /// [`NearSingular`](Warning::NearSingular)).
    pub fn is_unidentifiable(&self) -> bool {
        matches!(
            self,
            Warning::ZeroSensitivity { .. } | Warning::NearSingular { .. }
        )
    }

    /// The message with the parameters named by `names` (by index; `p[i]` for an index
    /// without a name).
    pub fn describe(&self, names: &[&str]) -> String {
        let name = |i: usize| match names.get(i) {
            Some(n) => (*n).to_string(),
            None => format!("p[{i}]"),
        };
        match self {
            Warning::ZeroSensitivity { index } => format!(
                "{} is not identifiable: the residuals do not depend on it (zero Jacobian column)",
                name(*index)
            ),
            Warning::NearSingular { params, ratio } => {
                let list: Vec<String> = params.iter().map(|&i| name(i)).collect();
                if let [a, b] = list.as_slice() {
                    format!(
                        "the data cannot separate {a} and {b}: the scaled JᵀJ is near-singular \
                         (σ_min/σ_max = {ratio:.1e}); only a combination of them is determined"
                    )
                } else {
                    format!(
                        "{} are not identifiable: the scaled JᵀJ is near-singular \
                         (σ_min/σ_max = {ratio:.1e}); only a combination of them is determined",
                        list.join(", ")
                    )
                }
            }
            Warning::Correlated { a, b, correlation } => format!(
                "the data can hardly separate {} and {} (correlation {correlation:.4})",
                name(*a),
                name(*b)
            ),
            Warning::AtBound { index, bound } => format!(
                "{} ended on its bound {bound}: its linearised interval ignores the bound",
                name(*index)
            ),
            Warning::NoDegreesOfFreedom => "as many residuals as parameters: no degrees of \
                 freedom to estimate the residual variance, standard errors unknown"
                .to_string(),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&[]))
    }
}

/// The statistics of a fit at its optimum.
#[derive(Clone, Debug)]
pub(crate) struct Statistics {
    pub dof: usize,
    pub sigma2: f64,
    pub covariance: DMatrix<f64>,
    pub correlation: DMatrix<f64>,
    pub std_errors: Vec<f64>,
    pub ci95: Vec<(f64, f64)>,
    pub ci95_mapped: Vec<(f64, f64)>,
    pub condition: f64,
    pub warnings: Vec<Warning>,
}

/// Thresholds of the identifiability tests.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Thresholds {
    pub singular_tol: f64,
    pub correlation_tol: f64,
    pub scale: ErrorScale,
}

/// Covariance, intervals and identifiability from the residuals `r` and the Jacobian `J`
/// (`m × n`, `m ≥ n`, in the original parameters) at the optimum `p` (see the module
/// documentation).
pub(crate) fn statistics(
    r: &DVector<f64>,
    jac: &DMatrix<f64>,
    p: &[f64],
    transforms: &[Transform],
    th: Thresholds,
) -> Result<Statistics, FitError> {
    let (m, n) = jac.shape();
    let dof = m - n;
    let (sigma2, t) = match th.scale {
        ErrorScale::Estimated if dof > 0 => (
            r.norm_squared() / dof as f64,
            student_t_quantile(0.975, dof),
        ),
        ErrorScale::Estimated => (f64::NAN, f64::NAN),
        ErrorScale::Known => (1.0, normal_quantile(0.975)),
    };
    let mut warnings = Vec::new();
    if th.scale == ErrorScale::Estimated && dof == 0 {
        warnings.push(Warning::NoDegreesOfFreedom);
    }

    /* zero columns, by relative sensitivity */
    let norms: Vec<f64> = (0..n).map(|j| jac.column(j).norm()).collect();
    let relative: Vec<f64> = (0..n)
        .map(|j| norms[j] * if p[j] != 0.0 { p[j].abs() } else { 1.0 })
        .collect();
    let largest = relative.iter().fold(0.0_f64, |a, &b| a.max(b));
    let mut unidentifiable = vec![false; n];
    for j in 0..n {
        if norms[j] == 0.0 || relative[j] <= ZERO_COLUMN * largest {
            unidentifiable[j] = true;
            warnings.push(Warning::ZeroSensitivity { index: j });
        }
    }
    let active: Vec<usize> = (0..n).filter(|&j| !unidentifiable[j]).collect();

    /* SVD of the scaled Jacobian of the remaining parameters */
    let na = active.len();
    let mut inverse = DMatrix::zeros(na, na); // (J_sᵀJ_s)⁺ over the active parameters
    let mut condition = f64::INFINITY;
    if na > 0 {
        let scaled = DMatrix::from_fn(m, na, |i, k| jac[(i, active[k])] / norms[active[k]]);
        let svd =
            SVD::try_new(scaled, false, true, f64::EPSILON, 10_000).ok_or(FitError::SvdFailed {
                what: "column-scaled Jacobian",
                rows: m,
                cols: na,
            })?;
        let v = svd
            .v_t
            .as_ref()
            .map(|vt| vt.transpose())
            .ok_or(FitError::SvdFailed {
                what: "column-scaled Jacobian (no right singular vectors)",
                rows: m,
                cols: na,
            })?;
        let s = &svd.singular_values;
        let smax = s.max();
        if na == n && s.min() > 0.0 {
            condition = (smax / s.min()).powi(2);
        }
        for k in 0..na {
            let ratio = if smax > 0.0 {
                (s[k] / smax).powi(2)
            } else {
                0.0
            };
            if ratio < th.singular_tol || s[k] == 0.0 {
                let params: Vec<usize> = (0..na)
                    .filter(|&i| v[(i, k)].abs() >= NULL_WEIGHT)
                    .map(|i| active[i])
                    .collect();
                for &j in &params {
                    unidentifiable[j] = true;
                }
                warnings.push(Warning::NearSingular { params, ratio });
            } else {
                let vk = v.column(k);
                inverse += vk * vk.transpose() / (s[k] * s[k]);
            }
        }
    }

    /* covariance in p: σ² S⁻¹ (J_sᵀJ_s)⁺ S⁻¹, infinite/undefined for the unidentifiable */
    let mut covariance = DMatrix::from_element(n, n, f64::NAN);
    for (a, &i) in active.iter().enumerate() {
        for (b, &j) in active.iter().enumerate() {
            if !unidentifiable[i] && !unidentifiable[j] {
                covariance[(i, j)] = sigma2 * inverse[(a, b)] / (norms[i] * norms[j]);
            }
        }
    }
    for j in 0..n {
        if unidentifiable[j] {
            covariance[(j, j)] = f64::INFINITY;
        }
    }
    let std_errors: Vec<f64> = (0..n).map(|j| covariance[(j, j)].sqrt()).collect();
    let correlation = DMatrix::from_fn(n, n, |i, j| {
        if unidentifiable[i] || unidentifiable[j] {
            f64::NAN
        } else if i == j {
            if std_errors[i] > 0.0 { 1.0 } else { f64::NAN }
        } else {
            covariance[(i, j)] / (std_errors[i] * std_errors[j])
        }
    });
    for i in 0..n {
        for j in i + 1..n {
            let c = correlation[(i, j)];
            if c.abs() > th.correlation_tol {
                warnings.push(Warning::Correlated {
                    a: i,
                    b: j,
                    correlation: c,
                });
            }
        }
    }
    for (j, map) in transforms.iter().enumerate() {
        if let Some(bound) = map.at_bound(p[j]) {
            warnings.push(Warning::AtBound { index: j, bound });
        }
    }

    /* intervals */
    let half: Vec<f64> = std_errors.iter().map(|&se| t * se).collect();
    let ci95 = (0..n).map(|j| (p[j] - half[j], p[j] + half[j])).collect();
    let ci95_mapped = (0..n)
        .map(|j| transforms[j].mapped_interval(p[j], half[j]))
        .collect();
    Ok(Statistics {
        dof,
        sigma2,
        covariance,
        correlation,
        std_errors,
        ci95,
        ci95_mapped,
        condition,
        warnings,
    })
}
