//! The options of a verification (the sampling and the tolerance) and why one fails.

use thiserror::Error;

use super::report::Sample;
#[cfg(doc)]
use super::{verify_jacobian, verify_rhs};

/// Options of [`verify_rhs`] and [`verify_jacobian`] (the module docs describe the
/// sampling and the mismatch rule).
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyOptions {
    /// Number of random samples (parameter set, state and inputs). Default `1000`.
    pub samples: usize,
    /// Seed of the SplitMix64 generator: the same seed gives the same samples.
    /// Default `0x5EED_6EA2_B0C5`.
    pub seed: u64,
    /// Parameters are `default × f`, `f` log-uniform in `[1/param_spread, param_spread]`.
    /// Default `3.0`; must be finite and `≥ 1` (`1` keeps the defaults).
    pub param_spread: f64,
    /// States are uniform in `[−state_range, state_range]` (rad/s, rad). Default `10.0`;
    /// must be finite and `≥ 0`.
    pub state_range: f64,
    /// Extra factor for states in metres (mesh deflections). Default `1e-5`; must be finite
    /// and `≥ 0`.
    pub length_scale: f64,
    /// Inputs are uniform in `[−input_range, input_range]`. Default `50.0`; must be finite
    /// and `≥ 0`.
    pub input_range: f64,
    /// Largest relative mismatch accepted. Default `1e-10`; must be `≥ 0` (not NaN).
    pub tolerance: f64,
    /// The mode to verify in, `ELEMENT=PHASE` per switching element (`clutch=stuck`); the
    /// elements not named are in their natural phase at each sample (the smooth model's
    /// equations where there are none). In a mode with stuck elements the samples lie on
    /// the mode's constraints (each stuck slip zero), and a hand derivation of the locked
    /// train is compared with the declaration's equations in that mode. Default: none.
    pub mode: Vec<String>,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        Self {
            samples: 1000,
            seed: 0x5EED_6EA2_B0C5,
            param_spread: 3.0,
            state_range: 10.0,
            length_scale: 1e-5,
            input_range: 50.0,
            tolerance: 1e-10,
            mode: Vec::new(),
        }
    }
}

impl VerifyOptions {
    /// Check the options, naming the first one out of range
    /// ([`VerifyError::InvalidOptions`]).
    pub fn check(&self) -> Result<(), VerifyError> {
        let bad = |what: String| Err(VerifyError::InvalidOptions { what });
        if self.samples == 0 {
            return bad("samples must be at least 1".into());
        }
        if !(self.param_spread.is_finite() && self.param_spread >= 1.0) {
            return bad(format!(
                "param_spread = {} must be finite and ≥ 1",
                self.param_spread
            ));
        }
        for (name, v) in [
            ("state_range", self.state_range),
            ("length_scale", self.length_scale),
            ("input_range", self.input_range),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{name} = {v} must be finite and ≥ 0"));
            }
        }
        if self.tolerance.is_nan() || self.tolerance < 0.0 {
            return bad(format!("tolerance = {} must be ≥ 0", self.tolerance));
        }
        Ok(())
    }
}

/// Why a verification failed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum VerifyError {
    /// An equation (or Jacobian entry) of the hand derivation differs from the generated one.
    #[error(
        "{train}/{variant}: {what} differs: worst relative mismatch {worst_relative:.3e} \
         (tolerance {tolerance:e}) at {sample}{}",
        if *failing > 1 { format!(" ({failing} checks differ, this is the first)") } else { String::new() }
    )]
    Mismatch {
        /// The train.
        train: &'static str,
        /// The variant.
        variant: &'static str,
        /// "equation for speed(input)", or the Jacobian entry.
        what: String,
        /// The state whose equation differs.
        state: &'static str,
        /// For a Jacobian entry, the variable (column state).
        variable: Option<&'static str>,
        /// Its worst relative mismatch.
        worst_relative: f64,
        /// The tolerance.
        tolerance: f64,
        /// How many checks failed in all.
        failing: usize,
        /// Where it was worst.
        sample: Box<Sample>,
    },
    /// A [`VerifyOptions`] field is out of range.
    #[error("invalid verify options: {what}")]
    InvalidOptions {
        /// Which field, and why.
        what: String,
    },
}
