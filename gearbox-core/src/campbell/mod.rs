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
//!
//! A train with switching elements is analysed in one mode, the operating points' (see
//! [`campbell`]): a stuck clutch joins its bodies as a rigid mesh does.
//!
//! ```
//! use gearbox_core::*;
//!
//! gear_train! {
//!     /// An engine driving a load through a friction clutch and a shaft.
//!     pub train launch {
//!         /// Engine inertia [kg·m²]
//!         param j_e = 0.2;
//!         /// Clutch disc inertia [kg·m²]
//!         param j_d = 0.05;
//!         /// Load inertia [kg·m²]
//!         param j_l = 1.0;
//!         /// Shaft stiffness [N·m/rad]
//!         param k = 1000.0;
//!         /// Load drag [N·m·s/rad]
//!         param c = 0.01;
//!         input t_e;
//!         body engine { inertia: j_e }
//!         body disc { inertia: j_d }
//!         body load { inertia: j_l }
//!         clutch clutch: engine -> disc { kinetic: 100.0, static: 120.0 }
//!         shaft shaft: disc -> load { stiffness: k, damping: 0.5 }
//!         friction drag: load = |w| c * w;
//!         torque t_e -> engine;
//!     }
//! }
//!
//! let p = ParamSet::values(&launch::Params::default());
//! let opts = CampbellOptions { rpm: vec![0.0, 1000.0, 2000.0], ..Default::default() };
//! let c = campbell(&launch::Default, &p, "engine", &opts).unwrap();
//! // Stuck at every speed: engine and disc one block, so one mode √(k(J₁ + J₂)⁻¹ + k/J₃).
//! assert_eq!(describe_mode::<launch::Default, 4>(&c.mode), "clutch stuck");
//! let w = (1000.0 / 0.25 + 1000.0 / 1.0f64).sqrt();
//! assert!((c.undamped_hz[0] - w / std::f64::consts::TAU).abs() < 1e-9);
//! assert_eq!((c.undamped_hz.len(), c.points.len()), (1, 3));
//! // At rest no torque holds it; at 1000 rpm the drag c·Ω.
//! assert_eq!(c.points[0].drive, 0.0);
//! assert!((c.points[1].drive - 0.01 * 1000.0 * std::f64::consts::TAU / 60.0).abs() < 1e-9);
//! // Asking for the stuck mode gives the same diagram.
//! let request = ModeRequest::parse::<launch::Default, 4>(&["clutch=stuck".into()]).unwrap();
//! let given = campbell(&launch::Default, &p, "engine", &CampbellOptions { mode: request, ..opts });
//! assert_eq!(given.unwrap(), c);
//! ```

mod crossings;
mod operating_point;
mod orders;

pub use crossings::{Crossing, crossings, damped_crossings};
pub use operating_point::{OperatingPoint, operating_point, operating_point_in_mode};
pub use orders::{Excitation, ExcitationKind, orders, orders_in_mode};

use nalgebra::{DMatrix, SVector};

use crate::error::AnalysisError;
use crate::linalg::eigenvalues::eigenvalues;
use crate::linear::modal::{Normalization, undamped_modes};
use crate::model::derivatives::jacobian_x_in;
use crate::model::stuck_constraints::{mode_elimination, structure_in_mode};
use crate::model::{Model, Structure, SwitchMode};
use crate::operating_point::ModeRequest;

/// Options of [`campbell`].
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellOptions {
    /// Reference speeds at which the operating point is solved and linearised (rpm, ≥ 0),
    /// in increasing order. Default: none (give them, e.g. 61 points over the range).
    pub rpm: Vec<f64>,
    /// Harmonics of each order drawn and crossed: `1 ..= harmonics`. Default 3.
    pub harmonics: usize,
    /// The input solved for at each operating point (index into [`Model::INPUTS`]).
    /// Default 0, the first input.
    pub drive: usize,
    /// The other inputs' values at the operating points. Default: all zero.
    pub inputs: Vec<f64>,
    /// Phases of switching elements fixed by name; the others are the ones the operating
    /// points are in. Default: none fixed.
    pub mode: ModeRequest,
    /// Newton's starting state at the first speed (scaled to it), one value per state;
    /// empty (the default): the least-norm state turning at the speed.
    pub guess: Vec<f64>,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        CampbellOptions {
            rpm: Vec::new(),
            harmonics: 3,
            drive: 0,
            inputs: Vec::new(),
            mode: ModeRequest::none(),
            guess: Vec::new(),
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
    /// The mode of the switching elements every frequency and order is taken in: the mode
    /// of the first operating point found (with the requested phases).
    pub mode: SwitchMode,
    /// Undamped natural frequencies of the elastic modes of the mode's structure (Hz),
    /// ascending.
    pub undamped_hz: Vec<f64>,
    /// The excitation orders (shafts, then meshes).
    pub excitations: Vec<Excitation>,
    /// Operating points where the equilibrium was found in the diagram's mode, with their
    /// damped modes.
    pub points: Vec<CampbellPoint>,
    /// Reference speeds where no operating point was found, or only one in another mode,
    /// with the reason.
    pub failed: Vec<(f64, String)>,
    /// Crossings of the undamped frequencies with every excitation line.
    pub crossings: Vec<Crossing>,
    /// Crossings of the damped frequencies (interpolated along the grid).
    pub damped_crossings: Vec<Crossing>,
}

/// The undamped elastic frequencies (Hz) of a structure, ascending.
pub fn elastic_hz(structure: &Structure) -> Result<Vec<f64>, AnalysisError> {
    let modes = undamped_modes(structure, Normalization::MaxAbs)?;
    let mut hz: Vec<f64> = modes
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.hz)
        .collect();
    hz.sort_by(f64::total_cmp);
    Ok(hz)
}

/// The poles of the linearisation of `model` at `(x, u)` in `mode`, on the mode's own states
/// (each stuck constraint eliminates one: `A_r = P A Q`).
pub fn poles_in_mode<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &SVector<f64, N>,
    u: &[f64],
    mode: &SwitchMode,
) -> Result<Vec<nalgebra::Complex<f64>>, AnalysisError> {
    if M::SWITCHES.is_empty() {
        let (_, a) = jacobian_x_in(model, p, x, u, None);
        return eigenvalues(&DMatrix::from_fn(N, N, |i, j| a[(i, j)]), "A", "campbell");
    }
    let (_, a) = jacobian_x_in(model, p, x, u, Some(mode));
    let e = mode_elimination(model, p, u, mode);
    let ar = DMatrix::from_fn(e.kept.len(), e.kept.len(), |r, c| {
        (0..N).map(|k| a[(e.kept[r], k)] * e.q[(k, c)]).sum()
    });
    eigenvalues(&ar, "A", "campbell")
}

/// The Campbell diagram of `model` against the speed of `body` over `opts.rpm`.
///
/// Every operating point is found in its mode (the phases `opts.mode` fixes, the rest from
/// the mode logic); the diagram's mode is the first point's, and the undamped frequencies,
/// the orders and every damped frequency are of that mode (a point found in another mode is
/// listed as failed, with the two modes). Without any point, the mode is the requested
/// phases with no other element stuck.
///
/// Errors: an unknown body or input, an empty grid or a negative speed, a structure without
/// elastic modes, or a train whose orders cannot be determined (several rigid-body
/// rotations in its mode and no turning operating point).
pub fn campbell<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    opts: &CampbellOptions,
) -> Result<Campbell, AnalysisError> {
    if opts.rpm.is_empty() || opts.rpm.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
        return Err(AnalysisError::InvalidArgument {
            name: "rpm",
            context: "campbell",
            reason: "the speed grid must hold finite speeds ≥ 0".into(),
        });
    }
    let sweep = sweep(model, p, body, opts)?;
    let inputs: Vec<f64> = (0..M::INPUTS.len())
        .map(|i| opts.inputs.get(i).copied().unwrap_or(0.0))
        .collect();
    let (mode, u) = match sweep.ops.first() {
        Some(op) => (op.mode, op.u.clone()),
        None => (opts.mode.apply(&SwitchMode::new(M::SWITCHES.len())), inputs),
    };
    let undamped_hz = elastic_hz(&structure_in_mode(model, p, &u, &mode))?;
    let turning = sweep.ops.iter().find(|op| op.rpm > 0.0);
    let excitations = orders_in_mode(model, p, body, &u, &mode, turning)?;
    let (lo, hi) = (opts.rpm[0], opts.rpm[opts.rpm.len() - 1]);
    let crossings = crossings(&undamped_hz, &excitations, opts.harmonics, (lo, hi));
    let damped_crossings = damped_crossings(&sweep.points, &excitations, opts.harmonics);
    Ok(Campbell {
        reference: body.to_string(),
        mode,
        undamped_hz,
        excitations,
        points: sweep.points,
        failed: sweep.failed,
        crossings,
        damped_crossings,
    })
}

/// The operating points of a sweep in one mode, their damped modes, and the speeds that
/// failed.
struct Sweep<const N: usize> {
    ops: Vec<OperatingPoint<N>>,
    points: Vec<CampbellPoint>,
    failed: Vec<(f64, String)>,
}

/// The operating points over `opts.rpm`, each from the previous one, kept where they are
/// in the first point's mode.
fn sweep<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    opts: &CampbellOptions,
) -> Result<Sweep<N>, AnalysisError> {
    let mut out = Sweep {
        ops: Vec::new(),
        points: Vec::new(),
        failed: Vec::new(),
    };
    let mut start: Option<(SVector<f64, N>, f64, Option<SwitchMode>)> =
        (opts.guess.len() == N).then(|| (SVector::from_column_slice(&opts.guess), 0.0, None));
    for &rpm in &opts.rpm {
        let at = (rpm, opts.drive, opts.inputs.as_slice());
        let op = match operating_point_in_mode(model, p, body, at, &opts.mode, start) {
            Ok(op) => op,
            Err(e @ (AnalysisError::InvalidArgument { .. } | AnalysisError::Param(_))) => {
                return Err(e);
            }
            Err(e) => {
                out.failed.push((rpm, e.to_string()));
                continue;
            }
        };
        start = Some((op.x, op.u[opts.drive], Some(op.mode)));
        if let Some(first) = out.ops.first()
            && first.mode != op.mode
        {
            out.failed.push((
                rpm,
                format!(
                    "the operating point is in mode {}, not in the diagram's mode {} (--mode fixes a phase)",
                    crate::hybrid::switching::describe_mode::<M, N>(&op.mode),
                    crate::hybrid::switching::describe_mode::<M, N>(&first.mode)
                ),
            ));
            continue;
        }
        let poles = poles_in_mode(model, p, &op.x, &op.u, &op.mode)?;
        out.points
            .push(CampbellPoint::from_poles(rpm, op.u[opts.drive], &poles));
        out.ops.push(op);
    }
    Ok(out)
}
