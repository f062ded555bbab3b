//! Property tests (proptest) over random physical parameter sets, for every variant of
//! every built-in model (`gearbox::models::TRAINS`, dispatched with a visitor as in
//! `energy.rs`).
//!
//! Parameters are the declared defaults times log-uniform factors in `[1/3, 3]` drawn by
//! proptest, which keeps `Positive` parameters positive and `NonNegative` ones
//! non-negative; a parameter whose default is 0 (the oscillator's damping `c`) is drawn in
//! `[0.05, 1]` if `NonNegative` (so that the damped-model properties apply to it) and in
//! `[−1, 1]` if `Free`. States are uniform in ±10 (rad/s, rad), and ±100 µm for states in
//! metres (mesh deflections).
//!
//! Properties:
//! * the energy identity `dE/dt = P_in − P_diss` at random states and inputs;
//! * the dual-number Jacobian equals central differences;
//! * at a positive constant torque the equilibrium solve, where it succeeds, leaves a
//!   residual at rounding level, and it does succeed for the tiltrotor (every variant) and
//!   the oscillator, whose equilibria exist;
//! * every pole of the linearisation at that equilibrium is in the open left half-plane
//!   (all the built-in models are damped there: see `poles_…` for why each qualifies);
//! * two solvers agree on a short step response from rest, within a bound that follows
//!   from their tolerances: `ode45` against `dopri5` where the step response is not stiff,
//!   `rodas` against `dopri5` over a span of a few fast periods where it is.
//!
//! # Number of cases
//!
//! 256 per property, or the value of the `PROPTEST_CASES` environment variable:
//!
//! ```text
//! PROPTEST_CASES=2000 cargo test --release --test integration properties
//! ```
//!
//! (proptest's own `Config::default()` reads `PROPTEST_CASES`, but `Config::with_cases(n)`
//! then overrides it with `n`, so [`cases`] reads the variable itself.) Failure persistence
//! is off: a failing case prints its minimal input, and writing `proptest-regressions/`
//! files into the source tree is left to whoever reproduces it. `PROPTEST_RNG_SEED` fixes
//! the random seed.
//!
//! This module holds the draw, the configuration and the loop over every variant; the
//! properties are in its submodules: `pointwise` (energy identity, Jacobian), `equilibria`
//! (residual, poles) and `solvers`.

mod equilibria;
mod pointwise;
mod solvers;

use gearbox::models::TRAINS;
use gearbox::{Model, ParamKind, ParamSet, VariantVisitor};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Cases per property: `PROPTEST_CASES` if set (and a number), else 256.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(256)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::with_cases(cases())
    }
}

/// Parameter factors lie in `[1/SPREAD, SPREAD]`.
const SPREAD: f64 = 3.0;
/// States lie in `±STATE_RANGE` (rad/s, rad).
const STATE_RANGE: f64 = 10.0;
/// Extra factor for states in metres.
const LENGTH_SCALE: f64 = 1e-5;

/// One proptest draw, in normalised form so that shrinking moves towards the defaults
/// (exponent 0) and towards rest.
#[derive(Clone, Debug)]
struct Draw {
    /// Per parameter, in `[−1, 1]`: the factor is `SPREAD^e`.
    param_exp: Vec<f64>,
    /// Per state, in `[−1, 1]`, times the state's scale.
    state: Vec<f64>,
    /// Per input, in `[−1, 1]`.
    input: Vec<f64>,
}

fn max_params() -> usize {
    TRAINS.iter().map(|t| t.params.len()).max().unwrap()
}

fn max_states() -> usize {
    TRAINS
        .iter()
        .flat_map(|t| t.variants.iter().map(|v| v.states.len()))
        .max()
        .unwrap()
}

fn max_inputs() -> usize {
    TRAINS.iter().map(|t| t.inputs.len()).max().unwrap()
}

fn draw() -> impl Strategy<Value = Draw> {
    (
        prop::collection::vec(-1.0..=1.0f64, max_params()),
        prop::collection::vec(-1.0..=1.0f64, max_states()),
        prop::collection::vec(-1.0..=1.0f64, max_inputs()),
    )
        .prop_map(|(param_exp, state, input)| Draw {
            param_exp,
            state,
            input,
        })
}

impl Draw {
    /// The parameter values of `M`'s train (see the module docs).
    fn params<M: Model<N>, const N: usize>(&self) -> Result<(M::Params, Vec<f64>), TestCaseError> {
        let p: Vec<f64> = <M::Params as ParamSet>::INFO
            .iter()
            .zip(&self.param_exp)
            .map(|(i, &e)| match (i.default == 0.0, i.kind) {
                (false, _) => i.default * SPREAD.powf(e),
                (true, ParamKind::Free) => e,
                (true, _) => 0.05 + 0.95 * 0.5 * (e + 1.0),
            })
            .collect();
        let set = M::Params::from_values(&p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // A relation between parameters (a planet radius (r_r − r_s)/2 > 0) can fail for a
        // draw of independent factors: such a draw is not a valid train, so it is skipped;
        // every other validation error is a failure.
        let check = set.validate();
        prop_assume!(!matches!(
            check,
            Err(gearbox::ParamError::Expression { .. })
        ));
        prop_assert!(check.is_ok(), "{}: {:?}", M::TRAIN, check);
        Ok((set, p))
    }

    /// The scale of each state: `STATE_RANGE`, times `LENGTH_SCALE` in metres.
    fn state_scale<M: Model<N>, const N: usize>() -> [f64; N] {
        core::array::from_fn(|i| {
            if M::STATE_UNITS[i] == "m" {
                STATE_RANGE * LENGTH_SCALE
            } else {
                STATE_RANGE
            }
        })
    }

    fn state<M: Model<N>, const N: usize>(&self) -> [f64; N] {
        let s = Self::state_scale::<M, N>();
        core::array::from_fn(|i| self.state[i] * s[i])
    }

    /// Inputs in `±50` N·m.
    fn inputs<M: Model<N>, const N: usize>(&self) -> Vec<f64> {
        (0..M::INPUTS.len()).map(|k| 50.0 * self.input[k]).collect()
    }

    /// Positive inputs, log-uniform in `[0.1, 50]` N·m.
    fn positive_inputs<M: Model<N>, const N: usize>(&self) -> Vec<f64> {
        (0..M::INPUTS.len())
            .map(|k| 0.1 * 500f64.powf(0.5 * (self.input[k] + 1.0)))
            .collect()
    }
}

/// Variants with more states than this are left out of the per-case properties: the
/// lumped-shaft models of the scaling study (`shaft50`, `shaft200`: 103 and 403 states).
/// One case of them is O(N³) work (the dense dual Jacobian, eigenvalues, LU factors),
/// seconds in a debug build, and their `DualSVec64<N>` state and `N × N` Jacobian
/// (1.3 MB each at N = 403) overflow a test thread's 2 MB stack. The check is made on
/// [`gearbox::VariantInfo::states`] before visiting, because a debug build reserves the
/// whole frame of the monomorphised visitor on entry, even if it returned at once.
const MAX_STATES: usize = 32;

/// Run a visitor (made afresh by `make`) on every variant of every model with at most
/// [`MAX_STATES`] states.
fn every_variant<V>(make: impl Fn() -> V) -> Result<(), TestCaseError>
where
    V: VariantVisitor<Output = Result<(), TestCaseError>>,
{
    let mut n = 0;
    for info in TRAINS {
        for v in info
            .variants
            .iter()
            .filter(|v| v.states.len() <= MAX_STATES)
        {
            gearbox::models::visit(info.name, Some(v.name), make())
                .map_err(|e| TestCaseError::fail(e.to_string()))??;
            n += 1;
        }
    }
    prop_assert!(n >= 6, "only {n} variants visited");
    Ok(())
}

#[test]
fn case_count_follows_proptest_cases() {
    // `cases()` is what every property of the submodules runs; the variable is read, not
    // ignored.
    match std::env::var("PROPTEST_CASES") {
        Ok(v) => match v.trim().parse::<u32>() {
            Ok(n) => assert_eq!(cases(), n),
            Err(_) => assert_eq!(cases(), 256),
        },
        Err(_) => assert_eq!(cases(), 256),
    }
    assert_eq!(config().cases, cases());
}
