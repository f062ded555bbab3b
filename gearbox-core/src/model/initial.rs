//! Initial states by name: a state as [`Model::STATES`] lists it, `speed(BODY)` for any body
//! (mapped onto its block's speeds: a body joined to others turns at a combination of the
//! block's coordinates) or `deflection(ELEMENT)` for any spring; the rest 0.
//!
//! The values are linear equations on the states ([`Model::quantities`]); they are solved
//! together by least squares over the states they involve (minimum norm, so a block
//! coordinate no equation reaches stays 0), and must be consistent: two speeds of one rigid
//! cluster that disagree are an error, not a compromise.

use nalgebra::{DMatrix, DVector, SVector};
use thiserror::Error;

use crate::model::Model;

/// Why initial values could not be applied.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum InitialError {
    /// No state or quantity of that name.
    #[error("`{name}` is not a state or a named quantity of {model}{hint} ({known})")]
    Unknown {
        /// The name given.
        name: String,
        /// `; did you mean `x`?` when a known name is close, else empty.
        hint: String,
        /// The model.
        model: String,
        /// What may be named.
        known: String,
    },
    /// A value is not finite.
    #[error("initial value of `{name}` is not finite: {value}")]
    NotFinite {
        /// The name.
        name: String,
        /// The value.
        value: f64,
    },
    /// The values contradict each other.
    #[error(
        "the initial values {names} contradict each other (the bodies are joined, so their speeds are tied): off by {residual:e}"
    )]
    Inconsistent {
        /// The names given.
        names: String,
        /// The largest mismatch left.
        residual: f64,
    },
}

/// The state with the named values (every other state 0).
pub fn initial_state<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    values: &[(String, f64)],
) -> Result<SVector<f64, N>, InitialError> {
    initial_state_from(model, p, &SVector::zeros(), values)
}

/// `base` with the named values imposed: the states the values involve are changed as
/// little as possible (least squares), every other state keeps its value in `base` (an
/// equilibrium, say).
pub fn initial_state_from<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    base: &SVector<f64, N>,
    values: &[(String, f64)],
) -> Result<SVector<f64, N>, InitialError> {
    let rows = named_rows(model, p, values)?;
    let mut x = *base;
    if rows.is_empty() {
        return Ok(x);
    }
    // The states the equations involve.
    let mut cols: Vec<usize> = rows
        .iter()
        .flat_map(|(r, _)| r.iter().map(|(i, _)| *i))
        .collect();
    cols.sort_unstable();
    cols.dedup();
    let a = DMatrix::from_fn(rows.len(), cols.len(), |i, j| {
        rows[i]
            .0
            .iter()
            .filter(|(s, _)| *s == cols[j])
            .map(|(_, c)| c)
            .sum()
    });
    // The values as changes from the base.
    let b = DVector::from_iterator(
        rows.len(),
        rows.iter()
            .map(|(r, v)| v - r.iter().map(|(i, c)| c * base[*i]).sum::<f64>()),
    );
    let svd = a.clone().svd(true, true);
    let scale = b.amax().max(1.0);
    let sol = svd
        .solve(&b, 1e-12 * svd.singular_values.max().max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| DVector::zeros(cols.len()));
    let residual = (&a * &sol - &b).amax();
    if residual > 1e-9 * scale {
        return Err(InitialError::Inconsistent {
            names: values
                .iter()
                .map(|(n, v)| format!("{n}={v}"))
                .collect::<Vec<_>>()
                .join(", "),
            residual,
        });
    }
    for (j, &c) in cols.iter().enumerate() {
        x[c] += sol[j];
    }
    Ok(x)
}

/// The rows over the states of named values (`speed(BODY)`, `deflection(ELEMENT)` or a
/// state's name), each with its value: what [`initial_state_from`] imposes, and the speeds an
/// operating point pins.
pub fn named_rows<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    values: &[(String, f64)],
) -> Result<Vec<(Vec<(usize, f64)>, f64)>, InitialError> {
    let quantities = model.quantities(p);
    let mut rows: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
    for (name, value) in values {
        if !value.is_finite() {
            return Err(InitialError::NotFinite {
                name: name.clone(),
                value: *value,
            });
        }
        let row = match M::STATES.iter().position(|s| s == name) {
            Some(i) => vec![(i, 1.0)],
            None => match quantities.iter().find(|(q, _)| q == name) {
                Some((_, r)) => r.clone(),
                None => {
                    let mut known: Vec<&str> = M::STATES.to_vec();
                    known.extend(
                        quantities
                            .iter()
                            .map(|(q, _)| *q)
                            .filter(|q| !M::STATES.contains(q)),
                    );
                    return Err(InitialError::Unknown {
                        name: name.clone(),
                        hint: crate::model::catalog::hint(name, &known),
                        model: format!("{} / {}", M::TRAIN, M::VARIANT),
                        known: known.join(", "),
                    });
                }
            },
        };
        rows.push((row, *value));
    }
    Ok(rows)
}
