//! The Rodas4 method itself: its coefficients, the six stages with a factorised iteration
//! matrix, and one step (see the [solver's documentation](super) for the method).

// Clippy: the Rodas4 coefficients are kept digit for digit as published in rodas.f.
#![allow(clippy::excessive_precision)]

use nalgebra::{SMatrix, SVector};

use crate::linalg::lu::{HeapLu, Lu, STACK_LU_MAX, Solve, shifted};
use crate::ode::error::SolveError;
use crate::ode::system::OdeSystem;

/* Rodas4 coefficients: RODAS with METH = 1 (Hairer & Wanner II, §IV.7), in the transformed
 * form of rodas.f. αᵢ = C2..C4, γᵢ = D1..D4, aᵢⱼ = Aij, cᵢⱼ = Cij. */
const GAMMA: f64 = 0.25;
const C2: f64 = 0.386;
const C3: f64 = 0.21;
const C4: f64 = 0.63;
const D1: f64 = 0.25;
const D2: f64 = -0.1043;
const D3: f64 = 0.1035;
const D4: f64 = -0.3620000000000023e-01;
const A21: f64 = 0.1544000000000000e+01;
const A31: f64 = 0.9466785280815826e+00;
const A32: f64 = 0.2557011698983284e+00;
const A41: f64 = 0.3314825187068521e+01;
const A42: f64 = 0.2896124015972201e+01;
const A43: f64 = 0.9986419139977817e+00;
const A51: f64 = 0.1221224509226641e+01;
const A52: f64 = 0.6019134481288629e+01;
const A53: f64 = 0.1253708332932087e+02;
const A54: f64 = -0.6878860361058950e+00;
const C21: f64 = -0.5668800000000000e+01;
const C31: f64 = -0.2430093356833875e+01;
const C32: f64 = -0.2063599157091915e+00;
const C41: f64 = -0.1073529058151375e+00;
const C42: f64 = -0.9594562251023355e+01;
const C43: f64 = -0.2047028614809616e+02;
const C51: f64 = 0.7496443313967647e+01;
const C52: f64 = -0.1024680431464352e+02;
const C53: f64 = -0.3399990352819905e+02;
const C54: f64 = 0.1170890893206160e+02;
const C61: f64 = 0.8083246795921522e+01;
const C62: f64 = -0.7981132988064893e+01;
const C63: f64 = -0.3152159432874371e+02;
const C64: f64 = 0.1631930543123136e+02;
const C65: f64 = -0.6058818238834054e+01;
/* continuous output */
const DD21: f64 = 0.1012623508344586e+02;
const DD22: f64 = -0.7487995877610167e+01;
const DD23: f64 = -0.3480091861555747e+02;
const DD24: f64 = -0.7992771707568823e+01;
const DD25: f64 = 0.1025137723295662e+01;
const DD31: f64 = -0.6762803392801253e+00;
const DD32: f64 = 0.6087714651680015e+01;
const DD33: f64 = 0.1643084320892478e+02;
const DD34: f64 = 0.2476722511418386e+02;
const DD35: f64 = -0.6594389125716872e+01;

/// One Rodas4 step: the solution, the embedded error vector and the stage values.
#[derive(Clone, Debug)]
pub struct RodasStep<const N: usize> {
    /// The fourth-order solution `y₁`.
    pub y_new: SVector<f64, N>,
    /// The error estimate `u₆` (fourth minus third order).
    pub err: SVector<f64, N>,
    /// The transformed stage values `u₁ … u₅`.
    pub u: [SVector<f64, N>; 5],
}

impl<const N: usize> RodasStep<N> {
    /// Coefficients `[y, y₁, r₃, r₄]` of the continuous output.
    pub(super) fn dense_coefficients(&self, y: &SVector<f64, N>) -> [SVector<f64, N>; 7] {
        let u = &self.u;
        let r3 = u[0] * DD21 + u[1] * DD22 + u[2] * DD23 + u[3] * DD24 + u[4] * DD25;
        let r4 = u[0] * DD31 + u[1] * DD32 + u[2] * DD33 + u[3] * DD34 + u[4] * DD35;
        let z = SVector::zeros();
        [*y, self.y_new, r3, r4, z, z, z]
    }
}

/// The six stages with a factorised iteration matrix `lu = I/(γh) − J`; five evaluations.
#[allow(clippy::too_many_arguments)]
pub(super) fn stages<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    fx: Option<&SVector<f64, N>>,
    lu: &impl Solve<N>,
    h: f64,
) -> RodasStep<N> {
    let hfx = |d: f64| -> SVector<f64, N> { fx.map_or_else(SVector::zeros, |fx| fx * (h * d)) };
    let u1 = lu.solve(&(f0 + hfx(D1)));
    let f2 = sys.rhs(t + C2 * h, &(y + u1 * A21));
    let u2 = lu.solve(&(f2 + hfx(D2) + u1 * (C21 / h)));
    let f3 = sys.rhs(t + C3 * h, &(y + u1 * A31 + u2 * A32));
    let u3 = lu.solve(&(f3 + hfx(D3) + (u1 * C31 + u2 * C32) / h));
    let f4 = sys.rhs(t + C4 * h, &(y + u1 * A41 + u2 * A42 + u3 * A43));
    let u4 = lu.solve(&(f4 + hfx(D4) + (u1 * C41 + u2 * C42 + u3 * C43) / h));
    let y5 = y + u1 * A51 + u2 * A52 + u3 * A53 + u4 * A54;
    let f5 = sys.rhs(t + h, &y5);
    let u5 = lu.solve(&(f5 + (u1 * C51 + u2 * C52 + u3 * C53 + u4 * C54) / h));
    let y6 = y5 + u5;
    let f6 = sys.rhs(t + h, &y6);
    let u6 = lu.solve(&(f6 + (u1 * C61 + u2 * C62 + u3 * C63 + u4 * C64 + u5 * C65) / h));
    RodasStep {
        y_new: y6 + u6,
        err: u6,
        u: [u1, u2, u3, u4, u5],
    }
}

/// The iteration matrix `I/(γh) − J`.
pub(super) fn iteration_matrix<const N: usize>(
    jac: &SMatrix<f64, N, N>,
    h: f64,
) -> SMatrix<f64, N, N> {
    shifted(jac, 1.0 / (GAMMA * h))
}

/// Factorise `I/(γh) − J` (on the stack up to [`STACK_LU_MAX`] states, on the heap above)
/// and run the six stages; `None` if the matrix is singular.
#[allow(clippy::too_many_arguments)]
pub(super) fn attempt<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    fx: Option<&SVector<f64, N>>,
    jac: &SMatrix<f64, N, N>,
    h: f64,
) -> Option<RodasStep<N>> {
    if const { N <= STACK_LU_MAX } {
        let lu = Lu::factor(iteration_matrix(jac, h))?;
        Some(stages(sys, t, y, f0, fx, &lu, h))
    } else {
        let lu = HeapLu::<N>::factor_shifted(jac, 1.0 / (GAMMA * h))?;
        Some(stages(sys, t, y, f0, fx, &lu, h))
    }
}

/// Take one Rodas4 step of size `h` from `(t, y)` with `f0 = f(t, y)`, `jac = ∂f/∂y(t, y)`
/// and optionally `fx = ∂f/∂t(t, y)` (a fixed-step hook for order tests and custom drivers).
///
/// # Errors
/// [`SolveError::SingularMatrix`] if `I/(γh) − J` cannot be factorised.
pub fn step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    jac: &SMatrix<f64, N, N>,
    fx: Option<&SVector<f64, N>>,
    h: f64,
) -> Result<RodasStep<N>, SolveError> {
    attempt(sys, t, y, f0, fx, jac, h).ok_or(SolveError::SingularMatrix { t, h })
}
