//! Campbell diagrams: natural frequencies against the speed of a body, with the excitation
//! lines of the shaft and mesh orders, and the speeds where they cross (critical speeds).
//!
//! * `orders.rs`: the orders of the train, each shaft's speed and each mesh's tooth-passing
//!   rate per revolution of the reference body, from the kinematics of its rigid-body
//!   rotation (or from an operating point where the kinematics have several freedoms);
//! * `operating_point.rs`: the steady operating point at a given reference speed, the
//!   equilibrium with one input (the drive) as an unknown;
//! * `crossings.rs`: where an excitation line `h·o·n/60` (Hz; order `o`, harmonic `h`,
//!   speed `n` in rpm) meets a natural frequency `f`: at `n = 60·f/(h·o)` exactly for the
//!   undamped modes (constant in speed), and by interpolation along the grid for the damped
//!   frequencies of the linearisation at each operating point (which move with speed where
//!   drag or friction depends on it).
//!
//! Orders are per revolution of the reference body: a shaft turning at `Ω_b` has order
//! `|Ω_b/Ω_ref|`, a mesh of `z` teeth on gear A in a housing H the order
//! `z·|Ω_A − Ω_H|/|Ω_ref|` (see [`crate::model::toothed`]).

mod crossings;
mod operating_point;
mod orders;

pub use crossings::{Crossing, crossings, damped_crossings};
pub use operating_point::{OperatingPoint, operating_point};
pub use orders::{Excitation, ExcitationKind, orders};

use nalgebra::SVector;

use crate::error::AnalysisError;
use crate::linalg::eigenvalues::eigenvalues;
use crate::linear::modal::{Normalization, undamped_modes};
use crate::model::{Model, derivatives};

/// Options of [`campbell`].
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellOptions {
    /// Reference speeds at which the operating point is solved and linearised (rpm), in
    /// increasing order. Default: none (give them, e.g. 61 points over the range).
    pub rpm: Vec<f64>,
    /// Harmonics of each order drawn and crossed: `1 ..= harmonics`. Default 3.
    pub harmonics: usize,
    /// The input solved for at each operating point (index into [`Model::INPUTS`]).
    /// Default 0, the first input.
    pub drive: usize,
    /// The other inputs' values at the operating points. Default: all zero.
    pub inputs: Vec<f64>,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        CampbellOptions {
            rpm: Vec::new(),
            harmonics: 3,
            drive: 0,
            inputs: Vec::new(),
        }
    }
}

/// The damped modes at one reference speed.
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellPoint {
    /// Reference speed (rpm).
    pub rpm: f64,
    /// The drive input that holds it.
    pub drive: f64,
    /// Damped natural frequencies `Im p/2π` of the oscillatory poles (Hz), ascending.
    pub damped_hz: Vec<f64>,
    /// Their damping ratios, in the same order.
    pub zeta: Vec<f64>,
}

impl CampbellPoint {
    /// The point at `rpm`, held by `drive`, from the poles of the linearisation there: one
    /// mode per pole with `Im p > 0`, `Im p/2π` Hz and `ζ = −Re p/|p|`, by ascending
    /// frequency.
    pub fn from_poles(rpm: f64, drive: f64, poles: &[nalgebra::Complex<f64>]) -> Self {
        let mut osc: Vec<(f64, f64)> = poles
            .iter()
            .filter(|z| z.im > 0.0)
            .map(|z| (z.im / std::f64::consts::TAU, -z.re / z.norm()))
            .collect();
        osc.sort_by(|a, b| a.0.total_cmp(&b.0));
        CampbellPoint {
            rpm,
            drive,
            damped_hz: osc.iter().map(|o| o.0).collect(),
            zeta: osc.iter().map(|o| o.1).collect(),
        }
    }
}

/// A Campbell diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Campbell {
    /// The reference body.
    pub reference: String,
    /// Undamped natural frequencies of the elastic modes (Hz), ascending.
    pub undamped_hz: Vec<f64>,
    /// The excitation orders (shafts, then meshes).
    pub excitations: Vec<Excitation>,
    /// Operating points where the equilibrium was found, with their damped modes.
    pub points: Vec<CampbellPoint>,
    /// Reference speeds where no operating point was found, with the reason.
    pub failed: Vec<(f64, String)>,
    /// Crossings of the undamped frequencies with every excitation line.
    pub crossings: Vec<Crossing>,
    /// Crossings of the damped frequencies (interpolated along the grid).
    pub damped_crossings: Vec<Crossing>,
}

/// The Campbell diagram of `model` against the speed of `body` over `opts.rpm`.
///
/// Errors: an unknown body or input, an empty grid, a structure without elastic modes, or
/// a train whose orders cannot be determined (no rigid-body rotation and no operating
/// point).
pub fn campbell<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    opts: &CampbellOptions,
) -> Result<Campbell, AnalysisError> {
    const CTX: &str = "campbell";
    if opts.rpm.is_empty() || opts.rpm.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(AnalysisError::InvalidArgument {
            name: "rpm",
            context: CTX,
            reason: "the speed grid must hold finite speeds > 0".into(),
        });
    }
    let modes = undamped_modes(&model.structure(p), Normalization::MaxAbs)?;
    let mut undamped_hz: Vec<f64> = modes
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.hz)
        .collect();
    undamped_hz.sort_by(f64::total_cmp);

    let mut points = Vec::new();
    let mut failed = Vec::new();
    let mut guess: Option<(SVector<f64, N>, f64)> = None;
    let mut first_op: Option<OperatingPoint<N>> = None;
    for &rpm in &opts.rpm {
        match operating_point(model, p, body, rpm, opts.drive, &opts.inputs, guess) {
            Ok(op) => {
                guess = Some((op.x, op.u[opts.drive]));
                let (_, a) = derivatives::jacobian_x(model, p, &op.x, &op.u);
                let a = nalgebra::DMatrix::from_fn(N, N, |i, j| a[(i, j)]);
                let poles = eigenvalues(&a, "A", CTX)?;
                points.push(CampbellPoint::from_poles(rpm, op.u[opts.drive], &poles));
                if first_op.is_none() {
                    first_op = Some(op);
                }
            }
            Err(e) => failed.push((rpm, e.to_string())),
        }
    }
    let excitations = orders(model, p, body, first_op.as_ref())?;
    let (lo, hi) = (opts.rpm[0], opts.rpm[opts.rpm.len() - 1]);
    let crossings = crossings(&undamped_hz, &excitations, opts.harmonics, (lo, hi));
    let damped_crossings = damped_crossings(&points, &excitations, opts.harmonics);
    Ok(Campbell {
        reference: body.to_string(),
        undamped_hz,
        excitations,
        points,
        failed,
        crossings,
        damped_crossings,
    })
}
