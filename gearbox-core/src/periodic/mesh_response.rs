//! The periodic response of an excited mesh against its mean speed: the dynamic
//! transmission error (DTE) curve.
//!
//! A mesh declared with `phase: speed(PARAM)` runs its phase at `φ̇ = z·Ω̄`, `Ω̄` the
//! parameter. For each mean speed the periodic orbit is found by shooting with the phase as
//! the cyclic coordinate (one mesh period `T = 2π/(z·Ω̄)` advances it by 2π), continued from
//! the previous speed; along the orbit the DTE (the mesh deflection `r_A·θ_A − r_B·θ_B`) gives
//! its mean, its first mesh harmonic and its peak-to-peak, the Floquet multipliers the
//! stability (a parametric instability band of the mesh), and the contact force, where the
//! model names it as an output `torque(MESH)`, whether the teeth separate (a negative force:
//! the linear mesh law is then no longer the physics).

use nalgebra::SVector;

use super::continuation::ContinuationPoint;
use super::harmonics::{fourier, peak_to_peak};
use super::shooting::{sample_orbit, shoot};
use super::{Period, PeriodicError, ShootingOptions, Stability};
use crate::model::{Model, SwitchMode};
use crate::ode::system::Plant;

/// A first guess: the steady state with the phase frozen at 0 (the mean speeds and the
/// static deflection, which a free rotation with little drag would take many periods to
/// settle to), by Newton on `f(x) = 0` with the phase's equation replaced by `φ = 0`; zero if
/// that fails.
pub fn frozen_guess<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    phase_state: usize,
) -> SVector<f64, N> {
    frozen_state(model, p, u, &[phase_state])
}

/// The steady state of `model` at inputs `u` with the `frozen` states held at 0 (their
/// equations replaced by `x_i = 0`), by damped Newton from rest; zero if that fails. With no
/// state frozen, the equilibrium at `u` (a guess for the periodic orbit about it).
pub fn frozen_state<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    frozen: &[usize],
) -> SVector<f64, N> {
    let fj = |x: &SVector<f64, N>| {
        let (mut f, mut j) = crate::model::derivatives::jacobian_x(model, p, x, u);
        for &s in frozen {
            f[s] = x[s];
            for c in 0..N {
                j[(s, c)] = if c == s { 1.0 } else { 0.0 };
            }
        }
        (f, j)
    };
    crate::equilibrium::newton(fj, &crate::equilibrium::EquilibriumOptions::default())
        .map(|e| e.x)
        .unwrap_or_else(|_| SVector::zeros())
}

/// Options of [`dte_sweep`].
#[derive(Clone, Debug)]
pub struct DteOptions {
    /// Samples per mesh period for the harmonics and extrema. Default 256.
    pub samples: usize,
    /// The most cycles of the fastest undamped mode one mesh period may span (the
    /// variational equations are integrated explicitly, about a hundred steps per cycle at
    /// the default tolerances): a slower speed is reported as failed at once, naming the
    /// ratio, instead of running into the integrator's step cap. Default 500.
    pub max_cycles: f64,
    /// The shooting solver's options. Default [`ShootingOptions::default`] with the
    /// integration at `rtol` 1e-12 and `atol` 1e-18 (`rtol` of a micron, a mesh's static
    /// deflection: a vibration of picometres about it is integrated to 1e-6 of itself, at
    /// no cost in steps, which the speeds and the monodromy set). Newton's residual is
    /// judged per state on those scales (the deflection on its own, the mean speeds of
    /// hundreds of rad/s on `rtol`), so the orbit's DTE is closed however small the
    /// excitation.
    pub shooting: ShootingOptions,
}

impl Default for DteOptions {
    fn default() -> Self {
        DteOptions {
            samples: 256,
            max_cycles: 500.0,
            shooting: ShootingOptions {
                rtol: 1e-12,
                atol: 1e-18,
                ..ShootingOptions::default()
            },
        }
    }
}

/// The periodic response at one mean speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DtePoint {
    /// The mean speed (the parameter's value, rad/s).
    pub speed: f64,
    /// The mesh frequency z·Ω̄/2π (Hz).
    pub mesh_hz: f64,
    /// Mean of the DTE over a period (m).
    pub mean: f64,
    /// Amplitude of its first mesh harmonic (m).
    pub amplitude: f64,
    /// Amplitudes of harmonics 1, 2, 3 (m).
    pub harmonics: [f64; 3],
    /// Peak-to-peak (m).
    pub peak_to_peak: f64,
    /// Largest Floquet multiplier modulus.
    pub max_multiplier: f64,
    /// The nontrivial Floquet multipliers of the orbit, largest modulus first (the `N − 1`
    /// of the Poincaré map on the mesh phase: the trivial 1 along the flow removed).
    pub multipliers: Vec<nalgebra::Complex<f64>>,
    /// Floquet verdict.
    pub stability: Stability,
    /// Smallest contact force over the period, where the model has a `torque(MESH)` output.
    pub min_force: Option<f64>,
    /// Newton iterations of the shooting.
    pub iterations: usize,
}

/// One speed of a sweep: its response, or why the orbit was not found.
pub type DteResult = Result<DtePoint, String>;

/// The DTE of mesh `mesh` of `model` at each mean speed in `speeds` (rad/s, the imposed
/// speed parameter `speed_param`), inputs `u` constant; `deflection` is the row of the
/// mesh deflection over the states, `force_output` the index of an output that is the
/// mesh's contact force.
#[allow(clippy::too_many_arguments)]
pub fn dte_sweep<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    teeth: f64,
    phase_state: usize,
    speed_param: usize,
    deflection: &[(usize, f64)],
    force_output: Option<usize>,
    speeds: &[f64],
    opts: &DteOptions,
) -> Vec<(f64, DteResult)> {
    let build = |w: f64| {
        let mut pv = p.to_vec();
        pv[speed_param] = w;
        let period = std::f64::consts::TAU / (teeth * w);
        (
            Plant::new(*model, pv, u.to_vec()),
            Period::Cyclic {
                state: phase_state,
                advance: std::f64::consts::TAU,
                guess: period,
            },
        )
    };
    // Continuation by hand: the period of an imposed phase is known exactly, so only the
    // state is carried from the previous speed (the last good orbit's).
    let fastest = crate::linear::modal::undamped_modes(
        &model.structure(p),
        crate::linear::modal::Normalization::MaxAbs,
    )
    .ok()
    .and_then(|m| m.modes.iter().map(|m| m.hz).reduce(f64::max))
    .unwrap_or(0.0);
    let mut last: Option<SVector<f64, N>> = None;
    let points: Vec<ContinuationPoint<N>> = speeds
        .iter()
        .map(|&w| {
            let (plant, period) = build(w);
            let t = std::f64::consts::TAU / (teeth * w);
            if t * fastest > opts.max_cycles {
                return ContinuationPoint {
                    value: w,
                    result: Err(PeriodicError::InvalidInput {
                        what: format!(
                            "one mesh period ({t:.4e} s) spans {:.0} cycles of the fastest mode ({fastest:.1} Hz), more than the {} the shooting integrates: sweep higher speeds",
                            t * fastest,
                            opts.max_cycles
                        ),
                    }),
                };
            }
            let guess = last.unwrap_or_else(|| frozen_guess(model, &plant.p, u, phase_state));
            let mut result = shoot(&plant, period, 0.0, guess, &opts.shooting);
            if result.is_err() && last.is_some() {
                result = shoot(&plant, period, 0.0, SVector::zeros(), &opts.shooting);
            }
            if let Ok(o) = &result {
                last = Some(o.x0);
            }
            ContinuationPoint { value: w, result }
        })
        .collect();
    let mode = SwitchMode::default();
    points
        .into_iter()
        .map(|pt| {
            let w = pt.value;
            let r = pt.result.map_err(|e| e.to_string()).and_then(|orbit| {
                let (plant, _) = build(w);
                let s = sample_orbit(&plant, &orbit, opts.samples, &opts.shooting)
                    .map_err(|e| e.to_string())?;
                let y = s.signal(|x| deflection.iter().map(|&(i, c)| c * x[i]).sum());
                let f = fourier(&y, 3).map_err(|e| e.to_string())?;
                let amp = |k: usize| f.harmonics.get(k).map_or(0.0, |h| h.amplitude);
                let min_force = force_output.map(|o| {
                    s.x.iter()
                        .map(|x| model.output_in(o, &plant.p, &x.data.0[0], u, &mode))
                        .fold(f64::INFINITY, f64::min)
                });
                Ok(DtePoint {
                    speed: w,
                    mesh_hz: teeth * w / std::f64::consts::TAU,
                    mean: f.mean,
                    amplitude: amp(0),
                    harmonics: [amp(0), amp(1), amp(2)],
                    peak_to_peak: peak_to_peak(&y).map_err(|e| e.to_string())?,
                    max_multiplier: orbit.spectral_radius(),
                    multipliers: orbit.multipliers.clone(),
                    stability: orbit.stability,
                    min_force,
                    iterations: orbit.iterations,
                })
            });
            (w, r)
        })
        .collect()
}
