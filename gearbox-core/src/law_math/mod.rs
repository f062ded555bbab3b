//! The functions a law may call, safe on f64 and on every dual number.
//!
//! `gear_train!` rewrites the method calls of a law or element value (`w.tanh()`,
//! `d.powf(1.5)`, `a.min(b)`) into calls of these functions, generic over
//! `D: DualNum<Primitive = f64> + Copy`. Each returns, for f64, the f64 function itself
//! (the derivative code folds away on the type), and for a dual number the exact chain
//! rule from derivatives computed on the real part by formulas that stay finite wherever
//! the mathematical derivative is ([`taylor`]). num-dual's own functions are exact but
//! build some derivatives from terms that overflow or meet `0·∞`: its `tanh` is
//! `sinh/cosh`, NaN in the derivative from |x| ≈ 356 and in the value from 710; its
//! `powf(1.5)` at 0 computes `0^(−1.5)·0³`; its `sqrt` at 0 spreads NaN into every partial
//! derivative, also those the argument does not depend on.
//!
//! Choices where the mathematical function has no derivative (all documented at the
//! function): `signum(±0) = 0` and `abs′(0) = 0`, the same in f64 and dual code; `min`/`max`
//! take the first argument at a tie; an infinite derivative (`√x` at 0) is `±∞` exactly in
//! the directions in which the argument moves and 0 in the others; `atan2(0, 0)` has f64's
//! value and zero derivatives.

pub mod elementary;
pub mod taylor;

#[cfg(test)]
mod tests;

use num_dual::DualNum;

use taylor::{lift, with_value};

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident;)*) => {$(
        $(#[$doc])*
        #[inline(always)]
        pub fn $name<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
            lift(x, elementary::$name, |x| x.$name())
        }
    )*};
}

unary! {
    /// `eˣ`.
    exp;
    /// `ln x` (NaN for x < 0, −∞ at 0).
    ln;
    /// `√x`; at 0 the derivative is `+∞` along the directions the argument moves, 0 along
    /// the others.
    sqrt;
    /// `∛x` (every real x).
    cbrt;
    /// `1/x`.
    recip;
    /// `sin x`.
    sin;
    /// `cos x`.
    cos;
    /// `tan x`.
    tan;
    /// `atan x`.
    atan;
    /// `sinh x`.
    sinh;
    /// `cosh x`.
    cosh;
    /// `tanh x`, with the derivative `sech²x` finite for every x (0 at ±800).
    tanh;
}

/// `|x|`, its derivative [`signum`]`(x)`: 0 at 0.
#[inline(always)]
pub fn abs<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
    lift(x, elementary::abs, |x| {
        if x.re() == 0.0 {
            x * 0.0
        } else {
            x * elementary::sign(x.re())
        }
    })
}

/// The sign: 1, −1, or 0 at ±0 (f64's `signum` gives −1 at −0; this is the same in f64 and
/// dual code), NaN for NaN; derivative 0.
#[inline(always)]
pub fn signum<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
    D::from(elementary::sign(x.re()))
}

/// `xⁿ` for an integer exponent (no `0·∞` at 0: `x³`'s derivatives at 0 are 0, 0, 6).
#[inline(always)]
pub fn powi<D: DualNum<Primitive = f64> + Copy>(x: D, n: i32) -> D {
    lift(x, |x0, k| elementary::powi(x0, n, k), |x| x.powi(n))
}

/// `xᵃ` for a constant real exponent: `x^1.5` at 0 is 0 with derivative 0.
#[inline(always)]
pub fn powf<D: DualNum<Primitive = f64> + Copy>(x: D, a: f64) -> D {
    lift(x, |x0, k| elementary::powf(x0, a, k), |x| x.powf(a))
}

/// `xʸ` for an exponent that is itself a value of type `D` (a parameter):
/// `x^y = x^{y₀}·exp((y − y₀)·ln x)`, exact for x > 0; for x ≤ 0 (where `xʸ` is real only
/// for integer `y₀`) the exponent's own derivative is taken as 0.
#[inline(always)]
pub fn powd<D: DualNum<Primitive = f64> + Copy>(x: D, y: D) -> D {
    let y0 = y.re();
    let base = powf(x, y0);
    if D::NDERIV == 0 || x.re() <= 0.0 || x.re().is_nan() {
        return base;
    }
    base * exp((y - y0) * ln(x))
}

/// `atan2(y, x)`, the angle of the point (x, y): its value is f64's `atan2`; its
/// derivatives are those of `atan(y/x)` where `|x| ≥ |y|` and of `−atan(x/y)` elsewhere,
/// so the quotient stays within ±1. At (0, 0) the derivatives are 0.
#[inline(always)]
pub fn atan2<D: DualNum<Primitive = f64> + Copy>(y: D, x: D) -> D {
    let (y0, x0) = (y.re(), x.re());
    let value = y0.atan2(x0);
    if D::NDERIV == 0 || (x0 == 0.0 && y0 == 0.0) {
        return D::from(value);
    }
    if x0.abs() >= y0.abs() {
        with_value(atan(y / x), value)
    } else {
        with_value(-atan(x / y), value)
    }
}

/// The smaller of `a` and `b` by value (their real parts), with its derivatives; at a tie,
/// `a`. A NaN argument is ignored, as f64's `min` does.
#[inline(always)]
pub fn min<D: DualNum<Primitive = f64> + Copy>(a: D, b: D) -> D {
    if b.re() < a.re() || a.re().is_nan() {
        b
    } else {
        a
    }
}

/// The larger of `a` and `b` by value (their real parts), with its derivatives; at a tie,
/// `a`. A NaN argument is ignored, as f64's `max` does.
#[inline(always)]
pub fn max<D: DualNum<Primitive = f64> + Copy>(a: D, b: D) -> D {
    if b.re() > a.re() || a.re().is_nan() {
        b
    } else {
        a
    }
}
