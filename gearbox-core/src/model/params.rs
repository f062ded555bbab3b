//! Parameter sets: the generated parameter struct of each train implements [`ParamSet`].

use thiserror::Error;

/// What a parameter is, which decides what `validate` requires of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// Used as an inertia, radius or stiffness: must be finite and > 0.
    Positive,
    /// Used as a damping coefficient: must be finite and ≥ 0.
    NonNegative,
    /// Any finite value.
    Free,
}

/// One declared parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    /// Name as declared (and as `--set NAME=VALUE` takes it).
    pub name: &'static str,
    /// Declared default value.
    pub default: f64,
    /// SI unit, from the `[unit]` in the parameter's doc comment ("" if none).
    pub unit: &'static str,
    /// The doc comment, without the unit.
    pub doc: &'static str,
    /// What validation requires.
    pub kind: ParamKind,
    /// Where it is used, e.g. "inertia of body `input`" (for error messages).
    pub role: &'static str,
}

/// Why a parameter set was rejected.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ParamError {
    /// The name is not a parameter of this train.
    #[error("unknown parameter `{name}`{hint} (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// `; did you mean `x`?` when a declared name is close, else empty.
        hint: String,
        /// The declared names, comma-separated.
        known: String,
    },
    /// NaN or infinite.
    #[error("parameter `{name}` = {value} is not finite")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// An inertia, radius or stiffness that is zero or negative.
    #[error("parameter `{name}` = {value} must be positive: it is the {role}")]
    NonPositive {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Where it is used.
        role: &'static str,
    },
    /// A damping coefficient that is negative.
    #[error("parameter `{name}` = {value} must not be negative: it is the {role}")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Where it is used.
        role: &'static str,
    },
    /// An element value given as an expression of parameters evaluates out of range.
    #[error("the {role} evaluates to {value} (= {expr}); it must be {requirement}")]
    Expression {
        /// Where it is used.
        role: &'static str,
        /// The expression as declared.
        expr: &'static str,
        /// Its value.
        value: f64,
        /// "positive" or "non-negative".
        requirement: &'static str,
    },
    /// A parameter vector of the wrong length.
    #[error("expected {expected} parameter values, got {got}")]
    Length {
        /// Declared parameter count.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// The parameters of a train: a struct with one `f64` field per declared parameter.
pub trait ParamSet: Clone + core::fmt::Debug + Default + PartialEq + Send + Sync + 'static {
    /// Every parameter, in the order of [`ParamSet::values`].
    const INFO: &'static [ParamInfo];

    /// The values in declaration order (the `p` that [`crate::Model::rhs`] takes).
    fn values(&self) -> Vec<f64>;

    /// Build from values in declaration order (not validated).
    fn from_values(values: &[f64]) -> Result<Self, ParamError>;

    /// Check every value: finite; inertias, radii and stiffnesses positive; dampings
    /// non-negative; element values given as expressions in range.
    fn validate(&self) -> Result<(), ParamError>;

    /// Index of the named parameter.
    fn index_of(name: &str) -> Result<usize, ParamError> {
        Self::INFO
            .iter()
            .position(|i| i.name == name)
            .ok_or_else(|| ParamError::Unknown {
                name: name.to_string(),
                hint: crate::model::catalog::hint(
                    name,
                    &Self::INFO.iter().map(|i| i.name).collect::<Vec<_>>(),
                ),
                known: Self::INFO
                    .iter()
                    .map(|i| i.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Value of the named parameter.
    fn get(&self, name: &str) -> Result<f64, ParamError> {
        let i = Self::index_of(name)?;
        Ok(self.values()[i])
    }

    /// Set the named parameter (not validated: call [`ParamSet::validate`] after).
    fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let i = Self::index_of(name)?;
        let mut v = self.values();
        v[i] = value;
        *self = Self::from_values(&v)?;
        Ok(())
    }
}

/// Validation shared by the generated `validate`: checks one parameter against its kind.
pub fn check_param(info: &ParamInfo, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NonFinite {
            name: info.name,
            value,
        });
    }
    match info.kind {
        ParamKind::Positive if value <= 0.0 => Err(ParamError::NonPositive {
            name: info.name,
            value,
            role: info.role,
        }),
        ParamKind::NonNegative if value < 0.0 => Err(ParamError::Negative {
            name: info.name,
            value,
            role: info.role,
        }),
        _ => Ok(()),
    }
}

/// Validation shared by the generated `validate`: checks an element value that is an
/// expression of parameters (e.g. an inertia `2.0 * j1`).
pub fn check_expression(
    role: &'static str,
    expr: &'static str,
    value: f64,
    positive: bool,
) -> Result<(), ParamError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(ParamError::Expression {
            role,
            expr,
            value,
            requirement: if positive { "positive" } else { "non-negative" },
        })
    }
}
