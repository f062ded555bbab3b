//! Two solvers agree on a short step response from rest.

use gearbox::nalgebra::{DMatrix, SVector};
use gearbox::{
    Dopri5Options, Model, Ode45Options, Plant, RodasOptions, Solution, VariantVisitor, dopri5,
    eigenvalues, jacobian_x, ode45, rodas,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use super::{Draw, config, draw, every_variant};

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
        // A mesh with a transmission error is driven from rest by a forcing at the mesh
        // frequency that excites the mesh mode at once; the solvers' global error in the
        // speeds is then the deflection's absolute tolerance carried through the mesh
        // stiffness (1e-10 m × 2e8 N/m), not a multiple of the speeds' own tolerance, which
        // is what `agree` bounds. Those models are compared at tight tolerances in
        // `tests/mesh_excitation.rs`.
        if M::STATES.iter().any(|s| s.starts_with("phase(")) {
            return Ok(());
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

/// How much a hundredfold tighter tolerance must shrink a switching model's solver
/// difference where it exceeds [`SWITCHING_AGREE`] (a hundredfold for a solver whose error
/// is proportional to its tolerance; tenfold leaves room for the event locations).
const SWITCHING_CONVERGENCE: f64 = 10.0;

/// A model with switching elements: the hybrid simulation with ode45, dopri5 and rodas agree
/// at 8 points of a step response from rest, events located by each: within
/// [`SWITCHING_AGREE`] local tolerances, or, where the impacts amplified the difference
/// beyond that, convergently: at a hundredfold tighter tolerance the difference shrinks by
/// [`SWITCHING_CONVERGENCE`] at least. (A backlash pair with a light pinion and a
/// 7600 rad/s mesh mode rattles 23 times in 50 ms; every impact multiplies what the solvers
/// differed by, and dopri5 ended 2800 local tolerances from the tight solution, rodas 120,
/// both errors proportional to the tolerance.)
fn switching_solvers_agree<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    u: &[f64],
) -> Result<(), TestCaseError> {
    use gearbox::{Method, SimOptions, Trajectory, simulate};
    let signals: Vec<gearbox::Signal> = u.iter().map(|v| gearbox::Signal::Constant(*v)).collect();
    let run = |method: Method| {
        let opts = SimOptions {
            method,
            ..SimOptions::default()
        };
        simulate(m, p, &signals, 0.0, SWITCHING_SPAN, SVector::zeros(), &opts)
            .map_err(|e| TestCaseError::fail(format!("{}/{}: {e}", M::TRAIN, M::VARIANT)))
    };
    let solve = |name: &str, rtol: f64, atol: f64| {
        run(match name {
            "dopri5" => Method::Dopri5(Dopri5Options::with_tolerances(rtol, atol)),
            "ode45" => Method::Ode45(Ode45Options {
                rtol,
                atol,
                ..Ode45Options::default()
            }),
            _ => Method::Rodas(RodasOptions::with_tolerances(rtol, atol)),
        })
    };
    // The largest difference from dopri5 over the 8 points and the states, in units of the
    // local tolerance of `rtol` (of each state's peak), with where it is.
    let worst = |a: &Trajectory<N>, b: &Trajectory<N>, rtol: f64, atol: f64| {
        let peak: [f64; N] =
            core::array::from_fn(|i| b.x.iter().map(|x| x[i].abs()).fold(0.0, f64::max));
        let mut w = (0.0, 0.0, 0);
        for k in 1..=8 {
            let t = SWITCHING_SPAN * k as f64 / 8.0;
            let (xa, xb) = (a.sample(t).unwrap().0, b.sample(t).unwrap().0);
            for i in 0..N {
                let units = (xa[i] - xb[i]).abs() / (rtol * peak[i] + atol);
                if units > w.0 {
                    w = (units, t, i);
                }
            }
        }
        w
    };
    let d = solve("dopri5", RTOL, ATOL)?;
    for name in ["ode45", "rodas"] {
        let (units, t, i) = worst(&solve(name, RTOL, ATOL)?, &d, RTOL, ATOL);
        if units <= SWITCHING_AGREE {
            continue;
        }
        let (rt, at) = (RTOL / 100.0, ATOL / 100.0);
        let (tight, ..) = worst(&solve(name, rt, at)?, &solve("dopri5", rt, at)?, RTOL, ATOL);
        prop_assert!(
            tight <= units / SWITCHING_CONVERGENCE,
            "{}/{}: {name} and dopri5 differ by {units:.0} local tolerances in {} at t = {t}, \
             and by {tight:.0} at a hundredfold tighter tolerance (not convergent)",
            M::TRAIN,
            M::VARIANT,
            M::STATES[i]
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn two_solvers_agree_on_a_step_response(d in draw()) {
        every_variant(|| SolversAgree(&d))?;
    }
}

/// The draw that found the need for the convergence clause of [`switching_solvers_agree`]: a backlash
/// pair with a light pinion and a stiff mesh (mesh mode ≈ 7600 rad/s), 5.38 N·m.
#[test]
fn switching_solvers_agree_on_a_stiff_backlash_pair() {
    let mut param_exp = vec![0.0; super::max_params()];
    param_exp[..7].copy_from_slice(&[
        -0.9751373964913703,
        0.0,
        0.7286846452851081,
        -0.5437140352949436,
        0.8374123689251064,
        -0.018706695728875393,
        0.6421762232010624,
    ]);
    let d = Draw {
        param_exp,
        state: vec![0.0; super::max_states()],
        input: vec![0.2826338949117721; super::max_inputs()],
    };
    gearbox::models::visit("backlash_pair", Some("compliant"), SolversAgree(&d))
        .expect("backlash_pair/compliant is a model")
        .expect("the solvers agree");
}
