//! Checking a generated model against equations derived by hand.
//!
//! A user who derived a train's state equations on paper writes them as a plain Rust
//! function of `(params, x, u)` (parameters in [`ParamSet::INFO`] order, states in
//! [`Model::STATES`] order, inputs in [`Model::INPUTS`] order) and asks [`verify_rhs`] to
//! compare it with the generated right-hand side at many random samples;
//! [`verify_jacobian`] does the same for a hand-derived Jacobian `∂f/∂x` against the exact
//! dual-number one ([`jacobian_x`]). The [`VerifyReport`] names every equation (and, for
//! the Jacobian, every variable) whose worst mismatch exceeds the tolerance, and the sample
//! where it was worst.
//!
//! ```
//! use gearbox_core::verify::{VerifyOptions, verify_jacobian, verify_rhs};
//!
//! gearbox_core::gear_train! {
//!     /// One inertia on a damped spring to ground.
//!     pub train spring_mass {
//!         /// Inertia [kg·m²]
//!         param j = 0.2;
//!         /// Stiffness [N·m/rad]
//!         param k = 500.0;
//!         /// Damping [N·m·s/rad]
//!         param c = 1.0;
//!         /// Torque [N·m]
//!         input torque;
//!         body rotor { inertia: j }
//!         shaft spring: rotor -> ground { stiffness: k, damping: c }
//!         torque torque -> rotor;
//!         output angle = angle(rotor);
//!     }
//! }
//! // A train without mesh variants has one, `default`.
//! use spring_mass::Default as SpringMass;
//! use gearbox_core::Model;
//! assert_eq!(SpringMass::STATES, ["speed(rotor)", "deflection(spring)"]);
//!
//! // By hand, with θ the spring's deflection: J ω̇ = T − k θ − c ω, θ̇ = ω.
//! let hand = |p: &[f64], x: &[f64; 2], u: &[f64]| {
//!     let (j, k, c) = (p[0], p[1], p[2]);
//!     [(u[0] - k * x[1] - c * x[0]) / j, x[0]]
//! };
//! let report = verify_rhs(&SpringMass, hand, &VerifyOptions::default()).expect("valid options");
//! assert!(report.passed, "{report}");
//! report.ok().unwrap();
//!
//! // A wrong sign on the spring torque is caught and named.
//! let wrong = |p: &[f64], x: &[f64; 2], u: &[f64]| {
//!     [(u[0] + p[1] * x[1] - p[2] * x[0]) / p[0], x[0]]
//! };
//! let report = verify_rhs(&SpringMass, wrong, &VerifyOptions::default()).expect("valid options");
//! assert!(!report.passed);
//! let err = report.ok().unwrap_err();
//! assert!(err.to_string().contains("equation for speed(rotor) differs"), "{err}");
//!
//! // The hand Jacobian, row = equation, column = variable.
//! let jac = |p: &[f64], _x: &[f64; 2], _u: &[f64]| [[-p[2] / p[0], -p[1] / p[0]], [1.0, 0.0]];
//! assert!(verify_jacobian(&SpringMass, jac, &VerifyOptions::default()).expect("valid options").passed);
//! ```
//!
//! # Sampling
//!
//! Each sample draws, from a SplitMix64 generator seeded with [`VerifyOptions::seed`]:
//!
//! * **parameters**: each declared default times a log-uniform factor in
//!   `[1/param_spread, param_spread]`, which keeps the sign, so `Positive` parameters stay
//!   positive and `NonNegative` ones non-negative. A parameter whose default is `0` has no
//!   scale to multiply: it is drawn uniformly in `[0, 1)` (`Free` ones in `[−1, 1)`). A draw
//!   that the generated [`ParamSet::validate`] rejects (an element value given as an
//!   expression of parameters out of range) is drawn again, up to 100 times, after which the
//!   declared defaults are used for that sample;
//! * **states**: uniform in `[−state_range, state_range]` in their SI unit (rad/s, rad), and
//!   states in metres (mesh deflections) additionally multiplied by `length_scale` (default
//!   `1e-5`: ±100 µm, where a mesh spring's force is of the order of the other torques);
//! * **inputs**: uniform in `[−input_range, input_range]`.
//!
//! The same options give the same samples for [`verify_rhs`] and [`verify_jacobian`].
//!
//! # The mismatch rule
//!
//! For each compared quantity `k` (an equation, or a Jacobian entry) with generated value
//! `g` and hand value `h` at a sample, the relative mismatch is
//!
//! ```text
//! rel = |g − h| / max(|g|, |h|, typical_k),   typical_k = RMS over the samples of max(|g|, |h|)
//! ```
//!
//! The floor `typical_k` is the typical magnitude of that quantity over all samples. It
//! keeps the rule robust to cancellation (a sample where the terms of an equation nearly
//! cancel, so that `g` and `h` are rounding noise of large terms, is judged against the
//! equation's usual size, not against its accidental near-zero value) and to zeros (an
//! equation or entry that is identically zero in both derivations has `rel = 0`; one that is
//! zero in one and not in the other has `rel = 1`). A non-finite value on either side counts
//! as `rel = ∞` unless both sides are the same infinity. The quantity passes when its worst
//! `rel` over all samples is at most [`VerifyOptions::tolerance`]. A wrong term is found as
//! long as its contribution exceeds `tolerance × typical_k` at some sample.

use core::fmt;

use nalgebra::SVector;
use thiserror::Error;

use crate::Model;
use crate::model::derivatives::jacobian_x;
use crate::model::params::{ParamKind, ParamSet};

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

/// SplitMix64 (Steele, Lea & Flood, 2014): small, fast, deterministic.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[a, b)`.
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// One sample's parameters, state and inputs.
struct Point<const N: usize> {
    p: Vec<f64>,
    x: [f64; N],
    u: Vec<f64>,
}

/// The samples of the module docs, deterministic in `opts.seed`.
fn points<M: Model<N>, const N: usize>(opts: &VerifyOptions) -> Vec<Point<N>> {
    let info = <M::Params as ParamSet>::INFO;
    let defaults: Vec<f64> = info.iter().map(|i| i.default).collect();
    let mut rng = SplitMix(opts.seed);
    let ln_spread = opts.param_spread.ln();
    (0..opts.samples)
        .map(|_| {
            let mut p = defaults.clone();
            for _ in 0..100 {
                let draw: Vec<f64> = info
                    .iter()
                    .map(|i| {
                        if i.default != 0.0 {
                            i.default * (ln_spread * rng.uniform(-1.0, 1.0)).exp()
                        } else {
                            match i.kind {
                                ParamKind::Free => rng.uniform(-1.0, 1.0),
                                ParamKind::NonNegative => rng.unit(),
                                ParamKind::Positive => 1.0 - rng.unit(),
                            }
                        }
                    })
                    .collect();
                let valid = M::Params::from_values(&draw)
                    .map(|ps| ps.validate().is_ok())
                    .unwrap_or(false);
                if valid {
                    p = draw;
                    break;
                }
            }
            let x = core::array::from_fn(|i| {
                let v = rng.uniform(-opts.state_range, opts.state_range);
                if M::STATE_UNITS[i] == "m" {
                    v * opts.length_scale
                } else {
                    v
                }
            });
            let u = M::INPUTS
                .iter()
                .map(|_| rng.uniform(-opts.input_range, opts.input_range))
                .collect();
            Point { p, x, u }
        })
        .collect()
}

/// `|g − h|` over the scale of the rule; `∞` when a value is non-finite (unless both are
/// the same infinity).
fn relative(g: f64, h: f64, typical: f64) -> f64 {
    if !(g.is_finite() && h.is_finite()) {
        return if g == h { 0.0 } else { f64::INFINITY };
    }
    let d = (g - h).abs();
    if d == 0.0 {
        return 0.0;
    }
    d / g.abs().max(h.abs()).max(typical)
}

/// Compare `values[sample][k] = (generated, hand)` for each quantity `k` named by `names`.
fn compare<const N: usize>(
    pts: &[Point<N>],
    values: &[Vec<(f64, f64)>],
    names: &[(&'static str, Option<&'static str>, usize, Option<usize>)],
    tolerance: f64,
) -> Vec<EquationCheck> {
    names
        .iter()
        .enumerate()
        .map(|(k, &(state, variable, row, column))| {
            let (mut sum, mut count) = (0.0, 0usize);
            for v in values {
                let (g, h) = v[k];
                if g.is_finite() && h.is_finite() {
                    let m = g.abs().max(h.abs());
                    sum += m * m;
                    count += 1;
                }
            }
            let typical = if count > 0 {
                (sum / count as f64).sqrt()
            } else {
                0.0
            };
            let (mut worst, mut at) = (-1.0_f64, 0usize);
            for (s, v) in values.iter().enumerate() {
                let r = relative(v[k].0, v[k].1, typical);
                if r > worst {
                    worst = r;
                    at = s;
                }
            }
            let pt = &pts[at];
            EquationCheck {
                state,
                variable,
                row,
                column,
                worst_relative: worst,
                typical,
                worst_sample: Sample {
                    index: at,
                    params: pt.p.clone(),
                    x: pt.x.to_vec(),
                    u: pt.u.clone(),
                    generated: values[at][k].0,
                    hand: values[at][k].1,
                },
                passed: worst <= tolerance,
            }
        })
        .collect()
}

fn report<M: Model<N>, const N: usize>(
    compared: Compared,
    equations: Vec<EquationCheck>,
    opts: &VerifyOptions,
) -> VerifyReport {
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

/// Compare the generated right-hand side of `model` with a hand-derived one,
/// `hand(params, x, u) -> ẋ`, at `opts.samples` random samples (see the module docs for the
/// sampling and the mismatch rule). One [`EquationCheck`] per state equation.
///
/// # Errors
/// [`VerifyError::InvalidOptions`] if the options are out of range
/// ([`VerifyOptions::check`]): a verification with no samples, or NaN ranges, would prove
/// nothing. A mismatch is not an error here: it is in the report (see [`VerifyReport::ok`]).
pub fn verify_rhs<M, const N: usize, F>(
    model: &M,
    hand: F,
    opts: &VerifyOptions,
) -> Result<VerifyReport, VerifyError>
where
    M: Model<N>,
    F: Fn(&[f64], &[f64; N], &[f64]) -> [f64; N],
{
    opts.check()?;
    let pts = points::<M, N>(opts);
    let values: Vec<Vec<(f64, f64)>> = pts
        .iter()
        .map(|pt| {
            let g = model.rhs(&pt.p, &pt.x, &pt.u);
            let h = hand(&pt.p, &pt.x, &pt.u);
            g.into_iter().zip(h).collect()
        })
        .collect();
    let names: Vec<_> = (0..N).map(|i| (M::STATES[i], None, i, None)).collect();
    let equations = compare(&pts, &values, &names, opts.tolerance);
    Ok(report::<M, N>(Compared::Rhs, equations, opts))
}

/// Compare the exact Jacobian `∂f/∂x` of `model` ([`jacobian_x`], dual numbers) with a
/// hand-derived one, `hand(params, x, u)[i][j] = ∂fᵢ/∂xⱼ` (row `i` = the equation of
/// `M::STATES[i]`, column `j` = the variable `M::STATES[j]`), entry by entry at the same
/// samples as [`verify_rhs`]. One [`EquationCheck`] per entry, row-major, each with its
/// `variable`; each entry has its own floor (entries of one row have different units).
///
/// # Errors
/// [`VerifyError::InvalidOptions`] if the options are out of range
/// ([`VerifyOptions::check`]).
pub fn verify_jacobian<M, const N: usize, H>(
    model: &M,
    hand: H,
    opts: &VerifyOptions,
) -> Result<VerifyReport, VerifyError>
where
    M: Model<N>,
    H: Fn(&[f64], &[f64; N], &[f64]) -> [[f64; N]; N],
{
    opts.check()?;
    let pts = points::<M, N>(opts);
    let values: Vec<Vec<(f64, f64)>> = pts
        .iter()
        .map(|pt| {
            let (_, a) = jacobian_x(model, &pt.p, &SVector::from(pt.x), &pt.u);
            let h = hand(&pt.p, &pt.x, &pt.u);
            (0..N * N)
                .map(|k| (a[(k / N, k % N)], h[k / N][k % N]))
                .collect()
        })
        .collect();
    let names: Vec<_> = (0..N * N)
        .map(|k| {
            let (i, j) = (k / N, k % N);
            (M::STATES[i], Some(M::STATES[j]), i, Some(j))
        })
        .collect();
    let equations = compare(&pts, &values, &names, opts.tolerance);
    Ok(report::<M, N>(Compared::Jacobian, equations, opts))
}
