//! The elementary functions' value and first three derivatives at a real point, by formulas
//! that are finite wherever the mathematical derivative is and representable.
//!
//! Each `fn name(x, order) -> [f, f′, f″, f‴]` computes the entries up to `order` (the rest
//! are 0 and unused): with `order = 0`, the f64 value alone, which is what the f64 code
//! runs.

/// The sign with `signum(±0) = 0` (f64's `signum` gives ±1 at ±0), NaN for NaN.
#[inline(always)]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

#[inline(always)]
pub fn exp(x: f64, _order: usize) -> [f64; 4] {
    let e = x.exp();
    [e, e, e, e]
}

#[inline(always)]
pub fn ln(x: f64, order: usize) -> [f64; 4] {
    let mut c = [x.ln(), 0.0, 0.0, 0.0];
    if order >= 1 {
        let r = 1.0 / x;
        c[1] = r;
        c[2] = -r * r;
        c[3] = 2.0 * r * r * r;
    }
    c
}

/// `√x`; at `x = 0` the derivatives are the one-sided limits `+∞, −∞, +∞` (also at `−0`).
#[inline(always)]
pub fn sqrt(x: f64, order: usize) -> [f64; 4] {
    let s = x.sqrt();
    let mut c = [s, 0.0, 0.0, 0.0];
    if order >= 1 {
        if s == 0.0 {
            c[1] = f64::INFINITY;
            c[2] = f64::NEG_INFINITY;
            c[3] = f64::INFINITY;
        } else {
            c[1] = 0.5 / s;
            c[2] = -0.5 * c[1] / x;
            c[3] = -1.5 * c[2] / x;
        }
    }
    c
}

/// `∛x`, defined for every real `x`; at 0 the derivatives are infinite (`+∞`, then the
/// sign of the side the zero is on).
#[inline(always)]
pub fn cbrt(x: f64, order: usize) -> [f64; 4] {
    let r = x.cbrt();
    let mut c = [r, 0.0, 0.0, 0.0];
    if order >= 1 {
        let r2 = r * r;
        c[1] = 1.0 / (3.0 * r2);
        c[2] = -2.0 / (9.0 * r2 * r2 * r);
        c[3] = 10.0 / (27.0 * r2 * r2 * r2 * r2);
    }
    c
}

/// `xⁿ`: each derivative `n(n−1)…(n−k+1)·x^(n−k)` is exactly 0 when its coefficient is
/// (no `0·∞` at `x = 0`). Straight-line code, so that every `powi` has a constant exponent
/// after inlining and becomes multiplications (a loop over k left `x^(n−k)` to the
/// `__powidf2` library call).
#[inline(always)]
pub fn powi(x: f64, n: i32, order: usize) -> [f64; 4] {
    let mut c = [x.powi(n), 0.0, 0.0, 0.0];
    let nf = f64::from(n);
    if order >= 1 && n != 0 {
        c[1] = nf * x.powi(n - 1);
    }
    if order >= 2 && n != 0 && n != 1 {
        c[2] = nf * (nf - 1.0) * x.powi(n - 2);
    }
    if order >= 3 && n != 0 && n != 1 && n != 2 {
        c[3] = nf * (nf - 1.0) * (nf - 2.0) * x.powi(n - 3);
    }
    c
}

/// `xᵃ` for a real exponent: `x^1.5` at 0 is 0 with derivative 0 and second derivative
/// `+∞` (the one-sided limit); a derivative whose coefficient `a(a−1)…` is 0 is exactly 0.
#[inline(always)]
pub fn powf(x: f64, a: f64, order: usize) -> [f64; 4] {
    if a == 0.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let mut c = [x.powf(a), 0.0, 0.0, 0.0];
    let mut coef = 1.0;
    for (k, ck) in c.iter_mut().enumerate().take(order.min(3) + 1).skip(1) {
        coef *= a - (k - 1) as f64;
        *ck = if coef == 0.0 {
            0.0
        } else {
            coef * x.powf(a - k as f64)
        };
    }
    c
}

#[inline(always)]
pub fn recip(x: f64, order: usize) -> [f64; 4] {
    let r = 1.0 / x;
    let mut c = [r, 0.0, 0.0, 0.0];
    if order >= 1 {
        let r2 = r * r;
        c[1] = -r2;
        c[2] = 2.0 * r2 * r;
        c[3] = -6.0 * r2 * r2;
    }
    c
}

/// `sin x` (the value from `sin`, not `sin_cos`, so the dual's real part is f64's value to
/// the bit).
#[inline(always)]
pub fn sin(x: f64, order: usize) -> [f64; 4] {
    let s = x.sin();
    if order == 0 {
        return [s, 0.0, 0.0, 0.0];
    }
    let co = x.cos();
    [s, co, -s, -co]
}

#[inline(always)]
pub fn cos(x: f64, order: usize) -> [f64; 4] {
    let co = x.cos();
    if order == 0 {
        return [co, 0.0, 0.0, 0.0];
    }
    let s = x.sin();
    [co, -s, -co, s]
}

/// `tan x`, with `tan′ = 1 + tan²`, `tan″ = 2 tan (1 + tan²)`, `tan‴ = (1 + tan²)(2 + 6 tan²)`.
#[inline(always)]
pub fn tan(x: f64, order: usize) -> [f64; 4] {
    let t = x.tan();
    let mut c = [t, 0.0, 0.0, 0.0];
    if order >= 1 {
        let s = 1.0 + t * t;
        c[1] = s;
        c[2] = 2.0 * t * s;
        c[3] = s * (2.0 + 6.0 * t * t);
    }
    c
}

/// `atan x` with `s = 1/(1 + x²)`: `atan′ = s`, `atan″ = −2x·s²`, `atan‴ = (6 − 8s)·s²`
/// (from `x²s = 1 − s`, so nothing overflows for large `|x|`).
#[inline(always)]
pub fn atan(x: f64, order: usize) -> [f64; 4] {
    let mut c = [x.atan(), 0.0, 0.0, 0.0];
    if order >= 1 {
        let s = 1.0 / (1.0 + x * x);
        c[1] = s;
        c[2] = -2.0 * (x * s) * s;
        c[3] = (6.0 - 8.0 * s) * s * s;
    }
    c
}

#[inline(always)]
pub fn sinh(x: f64, order: usize) -> [f64; 4] {
    let s = x.sinh();
    if order == 0 {
        return [s, 0.0, 0.0, 0.0];
    }
    let co = x.cosh();
    [s, co, s, co]
}

#[inline(always)]
pub fn cosh(x: f64, order: usize) -> [f64; 4] {
    let co = x.cosh();
    if order == 0 {
        return [co, 0.0, 0.0, 0.0];
    }
    let s = x.sinh();
    [co, s, co, s]
}

/// `tanh x` with `sech²x = 4u/(1 + u)²`, `u = e^{−2|x|}`, which is finite for every `x`
/// (0 beyond |x| ≈ 373, where `cosh²` overflows), and `tanh″ = −2 tanh·sech²`,
/// `tanh‴ = 2 sech²·(2 tanh² − sech²)`.
#[inline(always)]
pub fn tanh(x: f64, order: usize) -> [f64; 4] {
    let t = x.tanh();
    let mut c = [t, 0.0, 0.0, 0.0];
    if order >= 1 {
        let u = (-2.0 * x.abs()).exp();
        let s = 4.0 * u / ((1.0 + u) * (1.0 + u));
        c[1] = s;
        c[2] = -2.0 * t * s;
        c[3] = 2.0 * s * (2.0 * t * t - s);
    }
    c
}

/// `|x|`, whose derivative is [`sign`] (0 at 0).
#[inline(always)]
pub fn abs(x: f64, _order: usize) -> [f64; 4] {
    [x.abs(), sign(x), 0.0, 0.0]
}

#[inline(always)]
pub fn signum(x: f64, _order: usize) -> [f64; 4] {
    [sign(x), 0.0, 0.0, 0.0]
}
