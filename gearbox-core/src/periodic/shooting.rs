//! Single shooting: Newton on the periodicity residual with the monodromy matrix, minimum-norm
//! steps and backtracking (the equations are in the [module documentation](super)).

use nalgebra::{Complex, DMatrix, DVector, SVD, SVector};

use super::floquet::{
    characteristic_exponents, floquet_multipliers, poincare_monodromy, spectral_radius, stability,
};
use super::variational::flow_with_monodromy;
use super::{Period, PeriodicError, ShootingOptions, Stability};
use crate::ode::dopri5::{Dopri5Options, dopri5};
use crate::ode::system::OdeSystem;

/// A converged periodic orbit with its monodromy matrix and Floquet multipliers.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicOrbit<const N: usize> {
    /// The state at `t0` on the orbit.
    pub x0: SVector<f64, N>,
    /// The start time (the phase of a non-autonomous orbit is tied to it).
    pub t0: f64,
    /// The period `T` (the given one for [`Period::Fixed`], the solved one for
    /// [`Period::Cyclic`]).
    pub period: f64,
    /// The period condition that was solved.
    pub condition: Period,
    /// The monodromy matrix `Φ = ∂x(t0 + T)/∂x0` (`N×N`) at the orbit.
    pub monodromy: DMatrix<f64>,
    /// The nontrivial Floquet multipliers, largest modulus first: all `N` eigenvalues of `Φ`
    /// for [`Period::Fixed`], the `N − 1` of the Poincaré map for [`Period::Cyclic`].
    pub multipliers: Vec<Complex<f64>>,
    /// The verdict from [`multipliers`](Self::multipliers).
    pub stability: Stability,
    /// Newton steps taken (`0` if the guess already met the tolerance).
    pub iterations: usize,
    /// `‖r‖₂` at the returned orbit (in the states' mixed units).
    pub residual: f64,
    /// The residual on the states' own scales, what Newton's convergence is judged by:
    /// the RMS of `rᵢ / (atol + rtol·max(|x0ᵢ|, |xᵢ(T)|))` (see [`scaled_residual`]).
    pub scaled_residual: f64,
}

impl<const N: usize> PeriodicOrbit<N> {
    /// The characteristic exponents `log(μ)/T` of the multipliers.
    pub fn exponents(&self) -> Vec<Complex<f64>> {
        characteristic_exponents(&self.multipliers, self.period)
    }

    /// The largest modulus of the multipliers.
    pub fn spectral_radius(&self) -> f64 {
        spectral_radius(&self.multipliers)
    }
}

/// The state over one period on a uniform grid, from [`sample_orbit`].
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSamples<const N: usize> {
    /// Times `t0 + jT/M`, `j = 0 … M−1` (the end of the period, equal to the start, left out).
    pub t: Vec<f64>,
    /// The states at those times.
    pub x: Vec<SVector<f64, N>>,
    /// The period `T`.
    pub period: f64,
}

impl<const N: usize> OrbitSamples<N> {
    /// State `i` at every sample.
    pub fn component(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|x| x[i]).collect()
    }

    /// Any function of the state (e.g. a mesh deflection `r₁θ₁ − r₂θ₂`) at every sample.
    pub fn signal(&self, f: impl Fn(&SVector<f64, N>) -> f64) -> Vec<f64> {
        self.x.iter().map(f).collect()
    }
}

/// `x(t0 + T)` and the monodromy matrix `Φ = ∂x(t0 + T)/∂x0` from `x0`, by the variational
/// equations (any state, not only a periodic one).
///
/// Errors: [`PeriodicError::InvalidInput`] for `T ≤ 0` or non-finite arguments,
/// [`PeriodicError::Integration`] if the flow cannot be integrated.
pub fn monodromy<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    x0: &SVector<f64, N>,
    period: f64,
    opts: &ShootingOptions,
) -> Result<(SVector<f64, N>, DMatrix<f64>), PeriodicError> {
    opts.check()?;
    check_start(t0, x0)?;
    check_period(period, "period")?;
    let flow = integrate(system, t0, x0, period, opts)?;
    Ok((flow.x, flow.phi))
}

/// A periodic orbit of `system` by single shooting from the guess `x0` at `t0`.
///
/// Newton on the shooting equations of the period condition (see the module
/// documentation): minimum-norm least-squares steps by the SVD, halved until the
/// [`scaled_residual`] decreases, until it is `≤ tol`. Then the monodromy's Floquet multipliers
/// (reduced to the Poincaré map for [`Period::Cyclic`]) and the [`Stability`] verdict.
///
/// Errors: [`PeriodicError::InvalidInput`] for unusable options, a non-positive period or
/// guess, a cyclic state out of range, a zero advance, a non-finite guess;
/// [`PeriodicError::Integration`] if the flow cannot be integrated from the guess;
/// [`PeriodicError::NoConvergence`] (with the residual and the iteration count) at the
/// iteration cap or when no step length decreases the residual;
/// [`PeriodicError::SvdFailed`], [`PeriodicError::TangentSection`], [`PeriodicError::Eigen`]
/// from the linear algebra.
pub fn shoot<S: OdeSystem<N>, const N: usize>(
    system: &S,
    period: Period,
    t0: f64,
    x0: SVector<f64, N>,
    opts: &ShootingOptions,
) -> Result<PeriodicOrbit<N>, PeriodicError> {
    opts.check()?;
    check_start(t0, &x0)?;
    let problem = Problem::new(system, period, t0, x0)?;
    let mut z = problem.initial_unknowns();
    let mut cur = problem.eval(&z, opts)?;
    let mut iterations = 0;
    loop {
        let weights = residual_weights(&cur, opts);
        let res = weighted_rms(&cur.r, &weights);
        let tolerance = opts.tol;
        if res <= tolerance {
            return problem.finish(cur, iterations, res, opts);
        }
        let fail = |reason| PeriodicError::NoConvergence {
            iterations,
            residual: res,
            tolerance,
            reason,
        };
        if iterations >= opts.max_iter {
            return Err(fail("iteration cap reached"));
        }
        let step = min_norm_step(&cur.jac, &(-&cur.r), opts.svd_cutoff)?;
        iterations += 1;
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_halvings {
            let trial = &z + &step * lambda;
            // An integration failure or a non-positive period counts as no decrease.
            if let Some(next) = problem.try_eval(&trial, opts)
                && weighted_rms(&next.r, &weights) < res
            {
                accepted = Some((trial, next));
                break;
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((trial, next)) => (z, cur) = (trial, next),
            None => {
                return Err(PeriodicError::NoConvergence {
                    iterations,
                    residual: res,
                    tolerance,
                    reason: "no step length along the Newton step decreases the residual",
                });
            }
        }
    }
}

/// The shooting residual on the states' own scales: the RMS of `rᵢ / skᵢ` with
/// `skᵢ = atol + rtol·max(|x0ᵢ|, |xᵢ(T)|)`, the weights of the integrator's error norm
/// (Hairer, Nørsett & Wanner I, II.4.11) at the tolerances of `opts`. A gear train's states
/// mix units and sizes (speeds of hundreds of rad/s, mesh deflections of microns): an
/// unweighted norm is the speeds', and accepts a deflection that has not closed at all.
/// `r` and `x0` are the residual and the start of one period, `x_end` its end.
pub fn scaled_residual(r: &[f64], x0: &[f64], x_end: &[f64], opts: &ShootingOptions) -> f64 {
    let w: Vec<f64> = x0
        .iter()
        .zip(x_end)
        .map(|(a, b)| 1.0 / (opts.atol + opts.rtol * a.abs().max(b.abs())))
        .collect();
    weighted_rms(&DVector::from_column_slice(r), &w)
}

/// `1/skᵢ` of [`scaled_residual`] at one iterate.
fn residual_weights<const N: usize>(e: &Eval<N>, opts: &ShootingOptions) -> Vec<f64> {
    e.x0.iter()
        .zip(e.x_end.iter())
        .map(|(a, b)| 1.0 / (opts.atol + opts.rtol * a.abs().max(b.abs())))
        .collect()
}

/// `sqrt(Σ (rᵢ wᵢ)² / n)`.
fn weighted_rms(r: &DVector<f64>, w: &[f64]) -> f64 {
    let n = r.len().max(1) as f64;
    (r.iter().zip(w).map(|(a, b)| (a * b).powi(2)).sum::<f64>() / n).sqrt()
}

/// One period of the orbit sampled at `m` uniform times `t0 + jT/m`, `j = 0 … m−1`, by
/// integrating again from `orbit.x0` with [`dopri5`] at the tolerances of `opts` (the
/// samples come from its dense output).
///
/// Errors: [`PeriodicError::InvalidInput`] for `m = 0`, [`PeriodicError::Integration`].
pub fn sample_orbit<S: OdeSystem<N>, const N: usize>(
    system: &S,
    orbit: &PeriodicOrbit<N>,
    m: usize,
    opts: &ShootingOptions,
) -> Result<OrbitSamples<N>, PeriodicError> {
    opts.check()?;
    if m == 0 {
        return Err(PeriodicError::InvalidInput {
            what: "sample_orbit: at least one sample is needed".into(),
        });
    }
    check_start(orbit.t0, &orbit.x0)?;
    check_period(orbit.period, "period")?;
    let (t0, t1) = (orbit.t0, orbit.t0 + orbit.period);
    let t: Vec<f64> = (0..m)
        .map(|j| t0 + orbit.period * j as f64 / m as f64)
        .collect();
    let dopts = Dopri5Options {
        max_step: opts.max_step,
        max_steps: opts.max_steps,
        times: Some(t.clone()),
        dense_output: false,
        ..Dopri5Options::with_tolerances(opts.rtol, opts.atol)
    };
    let sol = dopri5(system, t0, t1, orbit.x0, &dopts)
        .map_err(|source| PeriodicError::Integration { t0, t1, source })?;
    if sol.x.len() != m {
        return Err(PeriodicError::InvalidInput {
            what: format!(
                "sample_orbit: {} samples returned for {m} times",
                sol.x.len()
            ),
        });
    }
    Ok(OrbitSamples {
        t,
        x: sol.x,
        period: orbit.period,
    })
}

fn check_start<const N: usize>(t0: f64, x0: &SVector<f64, N>) -> Result<(), PeriodicError> {
    if !t0.is_finite() {
        return Err(PeriodicError::InvalidInput {
            what: format!("t0 = {t0} must be finite"),
        });
    }
    match x0.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(PeriodicError::InvalidInput {
            what: format!("x0[{i}] = {} is not finite", x0[i]),
        }),
        None => Ok(()),
    }
}

fn check_period(t: f64, what: &str) -> Result<(), PeriodicError> {
    if t.is_finite() && t > 0.0 {
        Ok(())
    } else {
        Err(PeriodicError::InvalidInput {
            what: format!("{what} = {t} must be finite and > 0"),
        })
    }
}

fn integrate<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    x0: &SVector<f64, N>,
    period: f64,
    opts: &ShootingOptions,
) -> Result<super::variational::Flow<N>, PeriodicError> {
    let t1 = t0 + period;
    flow_with_monodromy(system, t0, x0, t1, &opts.flow())
        .map_err(|source| PeriodicError::Integration { t0, t1, source })
}

/// The minimum-norm least-squares solution of `A Δ = b`: the SVD pseudo-inverse with
/// singular values `≤ cutoff · σ_max` treated as zero, after equilibrating the rows and the
/// columns of `A` to unit 2-norm.
///
/// The states of a gear train mix units (speeds of hundreds of rad/s, mesh deflections of
/// microns), so the columns of `Φ − I` differ by ten orders of magnitude and the cutoff,
/// taken on the raw matrix, would drop a slow but regular direction (a free rotation with
/// little drag) with the truly singular ones. Equilibrated, the cutoff judges directions,
/// not units; the minimum norm is then that of the scaled unknowns.
fn min_norm_step(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    cutoff: f64,
) -> Result<DVector<f64>, PeriodicError> {
    let n = a.nrows();
    let inv = |v: f64| {
        if v > 0.0 && v.is_finite() {
            1.0 / v
        } else {
            1.0
        }
    };
    let dr: Vec<f64> = (0..n).map(|i| inv(a.row(i).norm())).collect();
    let mut scaled = a.clone();
    for i in 0..n {
        for j in 0..a.ncols() {
            scaled[(i, j)] *= dr[i];
        }
    }
    let dc: Vec<f64> = (0..a.ncols())
        .map(|j| inv(scaled.column(j).norm()))
        .collect();
    for j in 0..a.ncols() {
        for i in 0..n {
            scaled[(i, j)] *= dc[j];
        }
    }
    let bs = DVector::from_fn(n, |i, _| b[i] * dr[i]);
    let svd = SVD::try_new(scaled, true, true, f64::EPSILON, 200 * n.max(1))
        .ok_or(PeriodicError::SvdFailed { n })?;
    let smax = svd.singular_values.max();
    if smax == 0.0 {
        return Ok(DVector::zeros(a.ncols()));
    }
    let y = svd
        .solve(&bs, cutoff * smax)
        .map_err(|_| PeriodicError::SvdFailed { n })?;
    Ok(DVector::from_fn(a.ncols(), |j, _| y[j] * dc[j]))
}

/// The shooting equations of one period condition.
struct Problem<'a, S, const N: usize> {
    system: &'a S,
    period: Period,
    t0: f64,
    /// The guess; for a cyclic condition its `state` entry is the section, held fixed.
    guess: SVector<f64, N>,
}

/// The residual, its Jacobian and what the verdict needs, at one value of the unknowns.
struct Eval<const N: usize> {
    x0: SVector<f64, N>,
    /// `x(t0 + T)`.
    x_end: SVector<f64, N>,
    period: f64,
    r: DVector<f64>,
    jac: DMatrix<f64>,
    phi: DMatrix<f64>,
    flow_end: SVector<f64, N>,
}

impl<'a, S: OdeSystem<N>, const N: usize> Problem<'a, S, N> {
    fn new(
        system: &'a S,
        period: Period,
        t0: f64,
        guess: SVector<f64, N>,
    ) -> Result<Self, PeriodicError> {
        match period {
            Period::Fixed(t) => check_period(t, "Period::Fixed")?,
            Period::Cyclic {
                state,
                advance,
                guess: t,
            } => {
                check_period(t, "Period::Cyclic guess")?;
                if state >= N {
                    return Err(PeriodicError::InvalidInput {
                        what: format!("cyclic state {state} is out of range (N = {N})"),
                    });
                }
                if !(advance.is_finite() && advance != 0.0) {
                    return Err(PeriodicError::InvalidInput {
                        what: format!("cyclic advance = {advance} must be finite and nonzero"),
                    });
                }
            }
        }
        Ok(Self {
            system,
            period,
            t0,
            guess,
        })
    }

    /// `z = x0` (fixed), or `x0` with entry `state` replaced by `T` (cyclic).
    fn initial_unknowns(&self) -> DVector<f64> {
        let mut z = DVector::from_column_slice(self.guess.as_slice());
        if let Period::Cyclic { state, guess, .. } = self.period {
            z[state] = guess;
        }
        z
    }

    /// `(x0, T)` from the unknowns.
    fn split(&self, z: &DVector<f64>) -> (SVector<f64, N>, f64) {
        let mut x0 = SVector::from_fn(|i, _| z[i]);
        match self.period {
            Period::Fixed(t) => (x0, t),
            Period::Cyclic { state, .. } => {
                x0[state] = self.guess[state];
                (x0, z[state])
            }
        }
    }

    fn eval(&self, z: &DVector<f64>, opts: &ShootingOptions) -> Result<Eval<N>, PeriodicError> {
        let (x0, period) = self.split(z);
        check_period(period, "the period in the Newton iteration")?;
        let flow = integrate(self.system, self.t0, &x0, period, opts)?;
        let mut r = DVector::from_column_slice((flow.x - x0).as_slice());
        let mut jac = &flow.phi - DMatrix::identity(N, N);
        let flow_end = self.system.rhs(self.t0 + period, &flow.x);
        if let Period::Cyclic { state, advance, .. } = self.period {
            r[state] -= advance;
            // ∂x(T)/∂T = f(T, x(T)) replaces the column of the held state.
            jac.set_column(state, &DVector::from_column_slice(flow_end.as_slice()));
        }
        if !(r.iter().chain(jac.iter()).all(|v| v.is_finite())) {
            return Err(PeriodicError::NonFiniteResidual { period });
        }
        Ok(Eval {
            x0,
            x_end: flow.x,
            period,
            r,
            jac,
            phi: flow.phi,
            flow_end,
        })
    }

    fn try_eval(&self, z: &DVector<f64>, opts: &ShootingOptions) -> Option<Eval<N>> {
        self.eval(z, opts).ok()
    }

    fn finish(
        &self,
        e: Eval<N>,
        iterations: usize,
        scaled_residual: f64,
        opts: &ShootingOptions,
    ) -> Result<PeriodicOrbit<N>, PeriodicError> {
        let multipliers = match self.period {
            Period::Fixed(_) => floquet_multipliers(&e.phi)?,
            Period::Cyclic { state, .. } => {
                floquet_multipliers(&poincare_monodromy(&e.phi, e.flow_end.as_slice(), state)?)?
            }
        };
        Ok(PeriodicOrbit {
            x0: e.x0,
            t0: self.t0,
            period: e.period,
            condition: self.period,
            monodromy: e.phi,
            stability: stability(&multipliers, opts.stability_tol),
            multipliers,
            iterations,
            residual: e.r.norm(),
            scaled_residual,
        })
    }
}
