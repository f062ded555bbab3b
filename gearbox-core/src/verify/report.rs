//! What a verification reports: one check per equation (or Jacobian entry), the sample
//! where it was worst, and a readable table with a verdict.

use core::fmt;

use super::options::{VerifyError, VerifyOptions};
#[cfg(doc)]
use super::{verify_jacobian, verify_rhs};
use crate::model::Model;
use crate::model::params::ParamSet;

/// What a [`VerifyReport`] compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compared {
    /// The right-hand side `f(x, u; p)`, one check per equation ([`verify_rhs`]).
    Rhs,
    /// The state Jacobian `∂f/∂x`, one check per entry ([`verify_jacobian`]).
    Jacobian,
}

/// One random sample, with the compared values of one equation or entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Index of the sample, `0..samples`.
    pub index: usize,
    /// Parameter values in [`ParamSet::INFO`] order.
    pub params: Vec<f64>,
    /// State in [`Model::STATES`] order.
    pub x: Vec<f64>,
    /// Inputs in [`Model::INPUTS`] order.
    pub u: Vec<f64>,
    /// The generated value (of the equation, or of the Jacobian entry).
    pub generated: f64,
    /// The hand-derived value.
    pub hand: f64,
}

impl fmt::Display for Sample {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "sample {} (x = {:?}, u = {:?}): generated {}, hand {}",
            self.index, self.x, self.u, self.generated, self.hand
        )
    }
}

/// The comparison of one equation (or, for [`verify_jacobian`], one Jacobian entry) over
/// all samples.
#[derive(Clone, Debug, PartialEq)]
pub struct EquationCheck {
    /// The state whose equation this is (`M::STATES[row]`): the row.
    pub state: &'static str,
    /// For a Jacobian entry, the state it is differentiated by (`M::STATES[column]`).
    pub variable: Option<&'static str>,
    /// Index of the equation.
    pub row: usize,
    /// Index of the variable, for a Jacobian entry.
    pub column: Option<usize>,
    /// The worst relative mismatch over the samples (see the module docs for the rule).
    pub worst_relative: f64,
    /// The floor of the rule: RMS over the samples of `max(|generated|, |hand|)`.
    pub typical: f64,
    /// Where the mismatch was worst (the first such sample on a tie).
    pub worst_sample: Sample,
    /// `worst_relative ≤ tolerance`.
    pub passed: bool,
}

impl EquationCheck {
    /// "equation for speed(input)" or "∂(equation for speed(input))/∂deflection(shaft)".
    pub fn name(&self) -> String {
        match self.variable {
            None => format!("equation for {}", self.state),
            Some(v) => format!("Jacobian entry ∂(equation for {})/∂{v}", self.state),
        }
    }
}

/// The result of [`verify_rhs`] or [`verify_jacobian`]; its `Display` is a readable table
/// with a verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyReport {
    /// The train, `M::TRAIN`.
    pub train: &'static str,
    /// The variant, `M::VARIANT`.
    pub variant: &'static str,
    /// What was compared.
    pub compared: Compared,
    /// One check per equation (rhs) or per entry, row-major (Jacobian).
    pub equations: Vec<EquationCheck>,
    /// Every check passed.
    pub passed: bool,
    /// Number of samples.
    pub samples: usize,
    /// The tolerance applied.
    pub tolerance: f64,
    /// Parameter names, in the order of [`Sample::params`].
    pub param_names: Vec<&'static str>,
    /// State names, in the order of [`Sample::x`].
    pub state_names: Vec<&'static str>,
    /// Input names, in the order of [`Sample::u`].
    pub input_names: Vec<&'static str>,
}

impl VerifyReport {
    /// The report on `equations` of `M`, compared under `opts`.
    pub(crate) fn new<M: Model<N>, const N: usize>(
        compared: Compared,
        equations: Vec<EquationCheck>,
        opts: &VerifyOptions,
    ) -> Self {
        VerifyReport {
            train: M::TRAIN,
            variant: M::VARIANT,
            compared,
            passed: equations.iter().all(|e| e.passed),
            equations,
            samples: opts.samples,
            tolerance: opts.tolerance,
            param_names: <M::Params as ParamSet>::INFO
                .iter()
                .map(|i| i.name)
                .collect(),
            state_names: M::STATES.to_vec(),
            input_names: M::INPUTS.to_vec(),
        }
    }

    /// The checks that failed, in state (row-major) order.
    pub fn failures(&self) -> impl Iterator<Item = &EquationCheck> {
        self.equations.iter().filter(|e| !e.passed)
    }

    /// The check of the named state's equation (rhs), or of the entry of that equation
    /// with respect to `variable` (Jacobian: pass `Some(column state)`).
    pub fn check(&self, state: &str, variable: Option<&str>) -> Option<&EquationCheck> {
        self.equations
            .iter()
            .find(|e| e.state == state && e.variable == variable)
    }

    /// The largest relative mismatch over every check (0 if there are none).
    pub fn worst_relative(&self) -> f64 {
        self.equations
            .iter()
            .map(|e| e.worst_relative)
            .fold(0.0, |a, b| if b > a || b.is_nan() { b } else { a })
    }

    /// `Ok(())` if every check passed, else the first failing equation or entry as a
    /// [`VerifyError::Mismatch`].
    pub fn ok(&self) -> Result<(), VerifyError> {
        match self.failures().next() {
            None => Ok(()),
            Some(e) => Err(VerifyError::Mismatch {
                train: self.train,
                variant: self.variant,
                what: e.name(),
                state: e.state,
                variable: e.variable,
                worst_relative: e.worst_relative,
                tolerance: self.tolerance,
                failing: self.failures().count(),
                sample: Box::new(e.worst_sample.clone()),
            }),
        }
    }

    /// The report itself if every check passed, else the error of [`VerifyReport::ok`].
    pub fn into_result(self) -> Result<Self, VerifyError> {
        self.ok().map(|()| self)
    }

    fn named(names: &[&str], values: &[f64]) -> String {
        names
            .iter()
            .zip(values)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for VerifyReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.compared {
            Compared::Rhs => "right-hand side",
            Compared::Jacobian => "Jacobian ∂f/∂x (exact, dual numbers)",
        };
        writeln!(
            f,
            "{}/{}: generated {what} against the hand derivation",
            self.train, self.variant
        )?;
        writeln!(
            f,
            "{} samples; tolerance {:e} on |gen − hand| / max(|gen|, |hand|, typical)",
            self.samples, self.tolerance
        )?;
        let label = |e: &EquationCheck| match e.variable {
            None => e.state.to_string(),
            Some(v) => format!("{} / {v}", e.state),
        };
        let head = match self.compared {
            Compared::Rhs => "equation",
            Compared::Jacobian => "equation / variable",
        };
        let width = self
            .equations
            .iter()
            .map(|e| label(e).chars().count())
            .chain([head.len()])
            .max()
            .unwrap_or(0);
        writeln!(
            f,
            "  {head:<width$}  {:>14}  {:>12}  {:>7}  verdict",
            "worst relative", "typical", "sample"
        )?;
        for e in &self.equations {
            // The sample is only meaningful where the two sides differ at all.
            let at = if e.worst_relative > 0.0 {
                e.worst_sample.index.to_string()
            } else {
                "-".to_string()
            };
            writeln!(
                f,
                "  {:<width$}  {:>14.3e}  {:>12.3e}  {:>7}  {}",
                label(e),
                e.worst_relative,
                e.typical,
                at,
                if e.passed { "ok" } else { "DIFFERS" }
            )?;
        }
        let failing: Vec<&EquationCheck> = self.failures().collect();
        if failing.is_empty() {
            return write!(
                f,
                "PASSED: all {} {} agree (worst relative mismatch {:.3e})",
                self.equations.len(),
                match self.compared {
                    Compared::Rhs => "equations",
                    Compared::Jacobian => "Jacobian entries",
                },
                self.worst_relative()
            );
        }
        writeln!(
            f,
            "FAILED: {} of {} differ",
            failing.len(),
            self.equations.len()
        )?;
        for e in failing {
            let s = &e.worst_sample;
            writeln!(
                f,
                "{} differs: worst relative mismatch {:.3e} at sample {}: generated {}, hand {}",
                e.name(),
                e.worst_relative,
                s.index,
                s.generated,
                s.hand
            )?;
            writeln!(f, "    x: {}", Self::named(&self.state_names, &s.x))?;
            writeln!(f, "    u: {}", Self::named(&self.input_names, &s.u))?;
            writeln!(
                f,
                "    params: {}",
                Self::named(&self.param_names, &s.params)
            )?;
        }
        Ok(())
    }
}
