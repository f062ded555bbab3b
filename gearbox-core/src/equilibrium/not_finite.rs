//! The error of equations that are not finite at a Newton iterate: which rows of `f` and
//! of its Jacobian are NaN or ∞, by state name, and which declared laws are not finite
//! there (instead of a "singular" Jacobian with a condition estimate of 0).

use nalgebra::{SMatrix, SVector};

use crate::Model;
use crate::error::AnalysisError;

/// The rows `i` with `f[i]` or an entry of row `i` of `j` not finite.
pub fn rows<const N: usize>(f: &SVector<f64, N>, j: &SMatrix<f64, N, N>) -> Vec<usize> {
    (0..N)
        .filter(|&i| !f[i].is_finite() || (0..N).any(|k| !j[(i, k)].is_finite()))
        .collect()
}

/// `Err` naming the rows of `f`/`j` at `x` that are not finite (as `f[i]`, `x[k]`), if any.
pub fn check<const N: usize>(
    x: &SVector<f64, N>,
    f: &SVector<f64, N>,
    j: &SMatrix<f64, N, N>,
) -> Result<(), AnalysisError> {
    let bad = rows(f, j);
    if bad.is_empty() {
        return Ok(());
    }
    let names: Vec<String> = (0..N).map(|i| format!("x[{i}]")).collect();
    Err(AnalysisError::NotFiniteEquations {
        reason: describe(&names, &bad, x, f, j),
        rows: bad,
        x: x.as_slice().to_vec(),
    })
}

/// The rows' equations with their non-finite entries: `the equation of speed(w) is not
/// finite at speed(w) = 800: f = NaN, ∂f/∂speed(w) = NaN`.
fn describe<const N: usize>(
    names: &[String],
    bad: &[usize],
    x: &SVector<f64, N>,
    f: &SVector<f64, N>,
    j: &SMatrix<f64, N, N>,
) -> String {
    let rows: Vec<String> = bad
        .iter()
        .map(|&i| {
            let mut entries = vec![format!("{} = {}", names[i], number(x[i]))];
            if !f[i].is_finite() {
                entries.push(format!("f = {}", f[i]));
            }
            entries.extend(
                (0..N)
                    .filter(|&k| !j[(i, k)].is_finite())
                    .map(|k| format!("∂f/∂{} = {}", names[k], j[(i, k)])),
            );
            format!("the equation of {} ({})", names[i], entries.join(", "))
        })
        .collect();
    format!("{} is not finite", rows.join("; "))
}

/// A state value as an engineer reads it: plain between 1e-4 and 1e6, else with an
/// exponent.
fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `error` with the model's state names and the declared laws that are not finite at the
/// point, if it is a [`AnalysisError::NotFiniteEquations`]; any other error unchanged.
pub fn named<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    error: AnalysisError,
) -> AnalysisError {
    let AnalysisError::NotFiniteEquations { rows, x, .. } = &error else {
        return error;
    };
    let Ok(xs) = <[f64; N]>::try_from(x.as_slice()) else {
        return error;
    };
    let xv = SVector::from(xs);
    let (f, j) = crate::model::derivatives::jacobian_x(model, p, &xv, u);
    let names: Vec<String> = M::STATES.iter().map(|s| s.to_string()).collect();
    let laws: Vec<String> = model
        .laws(p, &xs, u)
        .iter()
        .filter(|l| !l.is_finite())
        .map(|l| {
            format!(
                "{} `{}` (|{}| {}) is not finite at {} = {}: value {}, slope {}",
                l.kind,
                l.name,
                l.var,
                l.text,
                l.argument,
                number(l.at),
                l.value,
                l.slope
            )
        })
        .collect();
    let culprit = if laws.is_empty() {
        "no declared friction or spring law is itself NaN or ∞ there (an element value, a \
         division or the sum of the terms is)"
            .to_string()
    } else {
        laws.join("; ")
    };
    AnalysisError::NotFiniteEquations {
        reason: format!(
            "{} / {}: {culprit}; {}",
            M::TRAIN,
            M::VARIANT,
            describe(&names, rows, &xv, &f, &j)
        ),
        rows: rows.clone(),
        x: x.clone(),
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix2, Vector2};

    use crate::equilibrium::{EquilibriumOptions, newton};
    use crate::error::AnalysisError;

    #[test]
    fn rows_that_are_not_finite_are_named_not_called_singular() {
        // f = (x₀ − 1, ln x₁) from (0, 0): row 1 is −∞ with slope 1/x₁ = ∞.
        let opts = EquilibriumOptions::from_guess(Vector2::new(0.0, 0.0));
        let fj = |x: &Vector2<f64>| {
            (
                Vector2::new(x[0] - 1.0, x[1].ln()),
                Matrix2::new(1.0, 0.0, 0.0, 1.0 / x[1]),
            )
        };
        let e = newton(fj, &opts).unwrap_err();
        match &e {
            AnalysisError::NotFiniteEquations { rows, x, .. } => {
                assert_eq!(
                    (rows.as_slice(), x.as_slice()),
                    ([1].as_slice(), [0.0, 0.0].as_slice())
                );
            }
            other => panic!("expected NotFiniteEquations, got {other}"),
        }
        let m = e.to_string();
        assert!(
            m.contains("the equation of x[1] (x[1] = 0, f = -inf, ∂f/∂x[1] = inf) is not finite"),
            "{m}"
        );
    }
}
