//! The chain rule of a function of one variable on any dual number, from the function's
//! derivatives at the real part.
//!
//! A num-dual number `x` is its real part `x₀` plus an infinitesimal `δ = x − x₀` with
//! `δ^(K+1) = 0`, `K = D::NDERIV` (`0` for f64, `1` for `Dual64` and `DualSVec64`, `2` for
//! `HyperDual64` and `Dual<Dual64>`, `3` for `Dual<HyperDual64>`). So for any smooth `f`
//!
//! ```text
//! f(x) = f(x₀) + f′(x₀)·δ + f″(x₀)/2·δ² + f‴(x₀)/6·δ³      (terms of order > K vanish)
//! ```
//!
//! is exact, for every nesting of dual numbers at once. The derivatives are plain f64
//! numbers computed by the caller with formulas that stay finite wherever the mathematical
//! derivative is (`1 − tanh²` as `4e^{−2|x|}/(1 + e^{−2|x|})²`, never `1/cosh²`).
//!
//! An infinite coefficient (the derivative of `√x` at 0, of `x^1.5`'s second derivative at
//! 0) multiplies each part of `δ^k` so that `0·∞ = 0`: the directions in which the argument
//! does not move keep their exact zero, the others become `±∞`, and no NaN appears in
//! entries that do not depend on the argument.

use num_dual::DualNum;

/// The highest derivative order the expansion carries; deeper nestings fall back to
/// num-dual's own functions (exact, not guarded).
pub const MAX_ORDER: usize = 3;

/// `δ·c` with `0·(±∞) = 0` in every part of `δ`.
#[inline(always)]
fn times<D: DualNum<Primitive = f64> + Copy>(delta: D, c: f64) -> D {
    if c.is_finite() || c.is_nan() {
        delta * c
    } else {
        // Each part p becomes p·MAX (finite for |p| ≤ 1, else ±∞), then ·(±MAX): 0 stays 0,
        // any other part overflows to ±∞ with the sign of p·c.
        delta * f64::MAX * c.signum() * f64::MAX
    }
}

/// `f(x)` from `taylor(x₀, K) = [f(x₀), f′(x₀), f″(x₀), f‴(x₀)]` (entries above `K` unused,
/// and the closure need not compute them). For f64 this is `taylor(x, 0)[0]` and nothing
/// else: `K` is a constant of the type, so the branches fold away.
#[inline(always)]
pub fn lift<D, T, F>(x: D, taylor: T, fallback: F) -> D
where
    D: DualNum<Primitive = f64> + Copy,
    T: FnOnce(f64, usize) -> [f64; 4],
    F: FnOnce(D) -> D,
{
    let order = D::NDERIV;
    if order == 0 {
        return D::from(taylor(x.re(), 0)[0]);
    }
    if order > MAX_ORDER {
        return fallback(x);
    }
    let x0 = x.re();
    let c = taylor(x0, order);
    // δ·f′ + f: the scalar subtraction and addition touch the real part only, and only the
    // scaling touches every part, as num-dual's own chain rule does.
    let delta = x - x0;
    let mut r = times(delta, c[1]) + c[0];
    if order >= 2 {
        let d2 = delta * delta;
        r += times(d2, 0.5 * c[2]);
        if order >= 3 {
            r += times(d2 * delta, c[3] / 6.0);
        }
    }
    r
}

/// `x` with its real part replaced by `value` (the infinitesimal part kept): for a function
/// whose derivatives come from dual arithmetic but whose value is best taken from f64.
#[inline(always)]
pub fn with_value<D: DualNum<Primitive = f64> + Copy>(x: D, value: f64) -> D {
    x - x.re() + value
}
