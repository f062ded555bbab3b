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

use gearbox::models::TRAINS;
use gearbox::nalgebra::{DMatrix, SVector};
use gearbox::{
    Dopri5Options, EquilibriumOptions, Model, Ode45Options, ParamKind, ParamSet, Phase, Plant,
    RodasOptions, Solution, VariantVisitor, dopri5, eigenvalues, energy_residual, equilibrium,
    jacobian_u, jacobian_x, jacobian_x_in, natural_mode, ode45, rodas,
};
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

/* ---------------------------------------------------------------- energy identity */

struct Energy<'a>(&'a Draw);

impl VariantVisitor for Energy<'_> {
    type Output = Result<(), TestCaseError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let x = SVector::from(self.0.state::<M, N>());
        let u = self.0.inputs::<M, N>();
        let (res, scale) = energy_residual(&m, &p, &x, &u);
        prop_assert!(
            res.abs() <= 1e-10 * scale,
            "{}/{}: energy residual {res:e}, scale {scale:e} at x = {x}, u = {u:?}",
            M::TRAIN,
            M::VARIANT
        );
        Ok(())
    }
}

/* ---------------------------------------------------- Jacobian vs central differences */

struct CentralDifferences<'a>(&'a Draw);

impl VariantVisitor for CentralDifferences<'_> {
    type Output = Result<(), TestCaseError>;
    /// Column `j` is differenced with the step `h_j = 1e-5·s_j` (`s_j` the state's scale).
    /// The error of the difference is truncation `h_j²/6·|∂³f/∂x_j³|` plus rounding
    /// `eps·|terms of f|/h_j`; both are far below `1e-7` of the row scale
    /// `R_i = Σ_k |A_ik| s_k` (the size of the row's linear variation over the sampled box),
    /// which is what `|A_ij − D_ij|·s_j` is compared with, except where `f` itself is far
    /// larger than its variation (a clutch's capacity under a large input): there the
    /// rounding bound `8·eps·|f_i|/h_j` is added.
    ///
    /// A switching model's natural `rhs` is not differentiable where a slip crosses zero
    /// (a clutch sticks there); both sides are taken in the fixed mode the state suggests
    /// ([`natural_mode`]), whose equations are smooth.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let x = SVector::from(self.0.state::<M, N>());
        let u = self.0.inputs::<M, N>();
        let s = Draw::state_scale::<M, N>();
        let mode = (!M::SWITCHES.is_empty()).then(|| natural_mode(&m, &p, &x.data.0[0], &u));
        let f = |x: &SVector<f64, N>| match &mode {
            Some(mode) => m.rhs_in(&p, &x.data.0[0], &u, mode),
            None => m.rhs(&p, &x.data.0[0], &u),
        };
        let (_, a) = jacobian_x_in(&m, &p, &x, &u, mode.as_ref());
        // A stuck element's row is the free row less its constraint force: terms that
        // cancel, to a rounding error of eps times their scale, the row's scale sliding.
        let sliding = mode.map(|mut mode| {
            for i in 0..M::SWITCHES.len() {
                if mode.phase(i) == Phase::Stuck {
                    mode.set_phase(i, Phase::Forward);
                }
            }
            jacobian_x_in(&m, &p, &x, &u, Some(&mode)).1
        });
        let floor = |i: usize| {
            sliding.as_ref().map_or(0.0, |b| {
                64.0 * f64::EPSILON * (0..N).map(|k| b[(i, k)].abs() * s[k]).sum::<f64>()
            })
        };
        for j in 0..N {
            let h = 1e-5 * s[j];
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let fp = f(&xp);
            let fm = f(&xm);
            // The difference's own rounding error, where `f` is large beside its variation
            // (a clutch capacity of an input drawn large).
            let rounding = |i: usize| 8.0 * f64::EPSILON * fp[i].abs().max(fm[i].abs()) / h;
            for i in 0..N {
                let d = (fp[i] - fm[i]) / (xp[j] - xm[j]);
                let row: f64 = (0..N).map(|k| a[(i, k)].abs() * s[k]).sum();
                prop_assert!(
                    (a[(i, j)] - d).abs() * s[j]
                        <= 1e-7 * row + floor(i) + rounding(i) * s[j] + f64::MIN_POSITIVE,
                    "{}/{}: ∂f[{}]/∂{}: dual {:e}, central difference {:e} (row scale {:e})",
                    M::TRAIN,
                    M::VARIANT,
                    M::STATES[i],
                    M::STATES[j],
                    a[(i, j)],
                    d,
                    row
                );
            }
        }
        Ok(())
    }
}

/* ------------------------------------------------------------------ equilibria, poles */

/// Models whose equilibrium under a positive constant torque certainly exists and is unique:
/// the tiltrotor (any variant: the input damper b1 and the oil drag c3 Ω + β Ω³, both
/// increasing in the speeds, balance any torque) and the oscillator (the spring to ground
/// balances it at x = (0, T/k)). The two-stage train's and the lumped shafts' exist too
/// (the rotor's quadratic drag, and the two-stage motor damper, balance the torque), but
/// the damped Newton iteration is not guaranteed to reach them, so there only a success is
/// checked (in practice they are found in every case).
fn equilibrium_must_exist(train: &str) -> bool {
    matches!(train, "tiltrotor" | "oscillator")
}

/// The absolute floor of the equilibrium residual test (SI units of `ẋ_i`): the
/// oscillator's `θ̇ = Ω` has the single term `Ω* = 0`, which Newton returns as `1e-33` or
/// `1e-30` rad/s, a relative residual of 1 and an absolute one of nothing.
const RESIDUAL_FLOOR: f64 = 1e-20;

/// `x*` with `f(x*, u) ≈ 0`, checked equation by equation against the scale of its terms,
/// `Σ_j |A_ij x*_j| + Σ_k |B_ik u_k|` (exactly the sum of the terms' magnitudes for the
/// linear terms, three times it for a cubic one), plus the absolute floor
/// [`RESIDUAL_FLOOR`] for an equation whose terms all vanish at the equilibrium.
///
/// Newton starts from rest, and if that fails, from every speed at 1 rad/s: a train whose
/// only grounding is a drag law with zero slope at rest (the lumped shafts' quadratic rotor
/// drag `c·Ω|Ω|`, with no damper to ground) has a singular `∂f/∂x` at `x = 0`.
fn solve_equilibrium<M: Model<N>, const N: usize>(
    m: &M,
    params: &M::Params,
    p: &[f64],
    u: &[f64],
) -> Result<Option<SVector<f64, N>>, TestCaseError> {
    let moving = SVector::from(core::array::from_fn(|i| {
        if M::STATE_UNITS[i] == "rad/s" {
            1.0
        } else {
            0.0
        }
    }));
    let solved = equilibrium(m, params, u, &EquilibriumOptions::default())
        .or_else(|_| equilibrium(m, params, u, &EquilibriumOptions::from_guess(moving)));
    let eq = match solved {
        Ok(eq) => eq,
        Err(e) => {
            prop_assert!(
                !equilibrium_must_exist(M::TRAIN),
                "{}/{}: no equilibrium found at u = {u:?}: {e}",
                M::TRAIN,
                M::VARIANT
            );
            return Ok(None);
        }
    };
    let (f, a) = jacobian_x(m, p, &eq.x, u);
    let b = jacobian_u(m, p, &eq.x, u);
    for i in 0..N {
        let scale: f64 = (0..N).map(|j| (a[(i, j)] * eq.x[j]).abs()).sum::<f64>()
            + (0..u.len()).map(|k| (b[(i, k)] * u[k]).abs()).sum::<f64>();
        prop_assert!(
            f[i].abs() <= 1e-10 * scale + RESIDUAL_FLOOR,
            "{}/{}: equilibrium residual of the {} equation {:e} (scale of its terms {scale:e}) \
             at x* = {}, u = {u:?}",
            M::TRAIN,
            M::VARIANT,
            M::STATES[i],
            f[i],
            eq.x
        );
    }
    Ok(Some(eq.x))
}

struct EquilibriumResidual<'a>(&'a Draw);

impl VariantVisitor for EquilibriumResidual<'_> {
    type Output = Result<(), TestCaseError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        // A model with switching elements has an equilibrium per mode (a clutch stuck or
        // slipping): `tests/switching.rs` checks those.
        if !M::SWITCHES.is_empty() {
            return Ok(());
        }
        let (params, p) = self.0.params::<M, N>()?;
        let u = self.0.positive_inputs::<M, N>();
        solve_equilibrium(&m, &params, &p, &u).map(|_| ())
    }
}

struct Poles<'a>(&'a Draw);

impl VariantVisitor for Poles<'_> {
    type Output = Result<(), TestCaseError>;
    /// Which models qualify (every pole strictly stable at a positive-torque equilibrium):
    /// * tiltrotor, all variants: b1 > 0 grounds the input, the linearised oil drag
    ///   c3 + 3βΩ3² > 0 grounds gear 3, and the shaft (and, compliant, the mesh spring with
    ///   c_mesh > 0; slip, the viscous contact) couple them, so no mode escapes damping;
    /// * oscillator: qualifies only with c > 0 (c = 0 is the undamped ±i√(k/J) pair, a
    ///   marginal mode); its zero default is drawn in [0.05, 1] here;
    /// * two_stage, both variants: the motor damper b_motor > 0, the output shaft's damping
    ///   c_shaft > 0, the linearised quadratic drag 2 c_aero |Ω| > 0 at the non-zero
    ///   equilibrium speed and (compliant) the mesh damping c_mesh2 > 0;
    /// * the lumped shafts (`shaft10`, …): the rotor's linearised drag 2 c_aero |Ω| > 0
    ///   grounds the train and every segment carries Kelvin–Voigt damping c_shaft > 0.
    ///
    /// No built-in model has a rigid-body or undamped mode under these draws, so none is
    /// skipped; a future model with one would fail here and belongs in `undamped` below.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let undamped: &[&str] = &[];
        // Switching models are linearised per mode (`tests/switching.rs`).
        if undamped.contains(&M::TRAIN) || !M::SWITCHES.is_empty() {
            return Ok(());
        }
        let (params, p) = self.0.params::<M, N>()?;
        let u = self.0.positive_inputs::<M, N>();
        let Some(x) = solve_equilibrium(&m, &params, &p, &u)? else {
            return Ok(());
        };
        let (_, a) = jacobian_x(&m, &p, &x, &u);
        let a = DMatrix::from_column_slice(N, N, a.as_slice());
        let poles = eigenvalues(&a, "A", "properties")
            .map_err(|e| TestCaseError::fail(format!("{}/{}: {e}", M::TRAIN, M::VARIANT)))?;
        for z in &poles {
            prop_assert!(
                z.re < 0.0,
                "{}/{}: pole {z} not in the open left half-plane at x* = {x}, u = {u:?} \
                 (poles {poles:?})",
                M::TRAIN,
                M::VARIANT
            );
        }
        Ok(())
    }
}

/* --------------------------------------------------------- solvers against each other */

/// Tolerances of every solver in the comparison.
const RTOL: f64 = 1e-8;
const ATOL: f64 = 1e-12;
/// The nominal span of a step response (s).
const SPAN: f64 = 0.5;
/// Stiff when `ρ(A)·SPAN` exceeds this (ρ the spectral radius at rest, so ρ > 500 rad/s):
/// an explicit solver would need thousands of steps over [`SPAN`], stability-limited or
/// resolving a hundred periods of a lightly damped mesh mode, whose accumulated error
/// would say more about the span than about the solvers.
const STIFF: f64 = 250.0;
/// A stiff step response is compared over this many fast time constants `1/ρ` (one or two
/// periods of the fastest mode: the mesh mode, or a lumped shaft's highest mode), which
/// keeps every solver cheap on it.
const FAST_SPAN: f64 = 10.0;
/// The bound on the difference of two solutions, in units of the local tolerance
/// `RTOL·peak + ATOL`, where `peak` is the largest magnitude reached by any state of the
/// same unit. The solvers control each step's error to that tolerance component by
/// component, but the global error of a small component is mostly error of a large one
/// carried over by the coupling (gear 2 barely moves during a stiff model's first
/// milliseconds, yet inherits the input speed's error through the shaft), hence the peak
/// over the unit. Over these short spans the global error is a modest multiple of the
/// local tolerance: at most 26 observed over 1500 random cases of every variant (two_stage
/// rigid over ten periods of its shaft mode; rodas against dopri5 at most 9).
const AGREE: f64 = 100.0;

/// `a` and `b` agree at 8 points of `[0, tf]` (from their continuous extensions) within
/// [`AGREE`] local tolerances.
fn agree<M: Model<N>, const N: usize>(
    a: (&str, &Solution<N>),
    b: (&str, &Solution<N>),
    tf: f64,
    u: &[f64],
) -> Result<(), TestCaseError> {
    let peak_of = |i: usize| {
        a.1.x
            .iter()
            .chain(&b.1.x)
            .map(|x| x[i].abs())
            .fold(0.0, f64::max)
    };
    let peak: [f64; N] = core::array::from_fn(|i| {
        (0..N)
            .filter(|&j| M::STATE_UNITS[j] == M::STATE_UNITS[i])
            .map(peak_of)
            .fold(0.0, f64::max)
    });
    let dense = |s: &(&str, &Solution<N>)| {
        s.1.dense
            .clone()
            .ok_or_else(|| TestCaseError::fail(format!("{}: no dense output", s.0)))
    };
    let (da, db) = (dense(&a)?, dense(&b)?);
    for k in 1..=8 {
        let t = tf * k as f64 / 8.0;
        let (xa, xb) = (da.eval(t).unwrap(), db.eval(t).unwrap());
        for i in 0..N {
            let bound = AGREE * (RTOL * peak[i] + ATOL);
            prop_assert!(
                (xa[i] - xb[i]).abs() <= bound,
                "{}/{}: {} and {} differ in {} at t = {t}: {:e} vs {:e} (|diff| {:e}, bound \
                 {bound:e}, u = {u:?})",
                M::TRAIN,
                M::VARIANT,
                a.0,
                b.0,
                M::STATES[i],
                xa[i],
                xb[i],
                (xa[i] - xb[i]).abs()
            );
        }
    }
    Ok(())
}

struct SolversAgree<'a>(&'a Draw);

impl VariantVisitor for SolversAgree<'_> {
    type Output = Result<(), TestCaseError>;
    /// A step from rest: `ode45` against `dopri5` always (over [`SPAN`], or over
    /// [`FAST_SPAN`]`/ρ` if stiff), and, if stiff, `rodas` against `dopri5` too.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let u = self.0.positive_inputs::<M, N>();
        if !M::SWITCHES.is_empty() {
            return switching_solvers_agree(&m, &p, &u);
        }
        let x0 = SVector::<f64, N>::zeros();
        let (_, a0) = jacobian_x(&m, &p, &x0, &u);
        let a0 = DMatrix::from_column_slice(N, N, a0.as_slice());
        let rho = eigenvalues(&a0, "A", "properties")
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let stiff = rho * SPAN > STIFF;
        let tf = if stiff { FAST_SPAN / rho } else { SPAN };
        let plant = Plant::new(m, p.clone(), u.clone());
        let fail = |what: &str, e: gearbox::SolveError| {
            TestCaseError::fail(format!("{}/{}: {what}: {e}", M::TRAIN, M::VARIANT))
        };
        // The explicit solvers' step is capped at 1/ρ, well inside their stability region
        // (|hλ| ≤ 1; its boundary is near 3.3), where the error estimate means what it says.
        // Left to grow to the boundary (small torques, where accuracy is cheap), DOPRI5's
        // global error on the compliant tiltrotor reached ≈ 50 local tolerances in gear 2's
        // speed (ode45's ≈ 5); with the cap both stay within ≈ 3.
        let h_max = (rho > 0.0).then(|| 1.0 / rho);
        let opts = Dopri5Options {
            max_step: h_max,
            ..Dopri5Options::with_tolerances(RTOL, ATOL)
        };
        let d = dopri5(&plant, 0.0, tf, x0, &opts).map_err(|e| fail("dopri5", e))?;
        let opts = Ode45Options {
            rtol: RTOL,
            atol: ATOL,
            max_step: h_max,
            dense_output: true,
            ..Ode45Options::default()
        };
        let o = ode45(&plant, 0.0, tf, x0, &opts).map_err(|e| fail("ode45", e))?;
        agree::<M, N>(("ode45", &o), ("dopri5", &d), tf, &u)?;
        if stiff {
            let opts = RodasOptions {
                autonomous: true,
                ..RodasOptions::with_tolerances(RTOL, ATOL)
            };
            let r = rodas(&plant, 0.0, tf, x0, &opts).map_err(|e| fail("rodas", e))?;
            agree::<M, N>(("rodas", &r), ("dopri5", &d), tf, &u)?;
        }
        Ok(())
    }
}

/// The span of a switching model's step response (s): a few events (a backlash rattles
/// hundreds of times in [`SPAN`], each impact amplifying the solvers' differences).
const SWITCHING_SPAN: f64 = 0.05;
/// The bound of a switching model's comparison, in the same units as [`AGREE`]: each event
/// restarts the solvers, and a contact amplifies what they differed by before it.
const SWITCHING_AGREE: f64 = 1000.0;

/// A model with switching elements: the hybrid simulation with ode45, dopri5 and rodas agree
/// at 8 points of a step response from rest, events located by each.
fn switching_solvers_agree<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    u: &[f64],
) -> Result<(), TestCaseError> {
    use gearbox::{Method, Signal, SimOptions, simulate};
    let signals: Vec<Signal> = u.iter().map(|v| Signal::Constant(*v)).collect();
    let run = |method: Method| {
        let opts = SimOptions {
            method,
            ..SimOptions::default()
        };
        simulate(m, p, &signals, 0.0, SWITCHING_SPAN, SVector::zeros(), &opts)
            .map_err(|e| TestCaseError::fail(format!("{}/{}: {e}", M::TRAIN, M::VARIANT)))
    };
    let d = run(Method::Dopri5(Dopri5Options::with_tolerances(RTOL, ATOL)))?;
    let others = [
        (
            "ode45",
            run(Method::Ode45(Ode45Options {
                rtol: RTOL,
                atol: ATOL,
                ..Ode45Options::default()
            }))?,
        ),
        (
            "rodas",
            run(Method::Rodas(RodasOptions::with_tolerances(RTOL, ATOL)))?,
        ),
    ];
    let peak: [f64; N] =
        core::array::from_fn(|i| d.x.iter().map(|x| x[i].abs()).fold(0.0, f64::max));
    for (name, o) in &others {
        for k in 1..=8 {
            let t = SWITCHING_SPAN * k as f64 / 8.0;
            let (xa, _) = o.sample(t).unwrap();
            let (xb, _) = d.sample(t).unwrap();
            for i in 0..N {
                let bound = SWITCHING_AGREE * (RTOL * peak[i] + ATOL);
                prop_assert!(
                    (xa[i] - xb[i]).abs() <= bound,
                    "{}/{}: {name} and dopri5 differ in {} at t = {t}: {:e} vs {:e}",
                    M::TRAIN,
                    M::VARIANT,
                    M::STATES[i],
                    xa[i],
                    xb[i]
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn energy_identity_holds(d in draw()) {
        every_variant(|| Energy(&d))?;
    }

    #[test]
    fn dual_jacobian_equals_central_differences(d in draw()) {
        every_variant(|| CentralDifferences(&d))?;
    }

    #[test]
    fn equilibrium_residual_is_at_rounding_level(d in draw()) {
        every_variant(|| EquilibriumResidual(&d))?;
    }

    #[test]
    fn poles_of_damped_models_are_in_the_open_left_half_plane(d in draw()) {
        every_variant(|| Poles(&d))?;
    }

    #[test]
    fn two_solvers_agree_on_a_step_response(d in draw()) {
        every_variant(|| SolversAgree(&d))?;
    }
}

#[test]
fn case_count_follows_proptest_cases() {
    // `cases()` is what every property above runs; the variable is read, not ignored.
    match std::env::var("PROPTEST_CASES") {
        Ok(v) => match v.trim().parse::<u32>() {
            Ok(n) => assert_eq!(cases(), n),
            Err(_) => assert_eq!(cases(), 256),
        },
        Err(_) => assert_eq!(cases(), 256),
    }
    assert_eq!(config().cases, cases());
}
