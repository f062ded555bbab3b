//! Every law function at 0, ±1e-300, ±1e-8, ±1, ±20, ±400, ±800, ±1e6: value and
//! derivatives on f64, `Dual64`, `DualSVec64` (with an unseeded direction that must stay an
//! exact 0), `HyperDual64` (second derivative) and `Dual3_64` (third), against the f64
//! function and its derivatives written out by hand.

use nalgebra::{Const, U1, Vector2};
use num_dual::{Derivative, Dual, Dual3_64, Dual64, DualNum, DualSVec64, HyperDual, HyperDual64};

use super::*;

const POINTS: [f64; 15] = [
    0.0, 1e-300, -1e-300, 1e-8, -1e-8, 1.0, -1.0, 20.0, -20.0, 400.0, -400.0, 800.0, -800.0, 1e6,
    -1e6,
];

/// What our function gives at `x` on each type: value, and the derivatives 1 to 3, with the
/// unseeded direction of the vector dual.
struct Ours {
    f64: f64,
    re: [f64; 5],
    d1: [f64; 3],
    d2: f64,
    d3: f64,
    unseeded: f64,
}

fn evaluate(
    x: f64,
    f: fn(f64) -> f64,
    f1: fn(Dual64) -> Dual64,
    fv: fn(DualSVec64<2>) -> DualSVec64<2>,
    fh: fn(HyperDual64) -> HyperDual64,
    f3: fn(Dual3_64) -> Dual3_64,
) -> Ours {
    let a = f1(Dual64::new(x, 1.0));
    let v = fv(DualSVec64::new(x, Derivative::some(Vector2::new(1.0, 0.0))));
    let ve = v.eps.unwrap_generic(Const::<2>, U1);
    let h = fh(HyperDual64::new(x, 1.0, 1.0, 0.0));
    let t = f3(Dual3_64::new(x, 1.0, 0.0, 0.0));
    Ours {
        f64: f(x),
        re: [a.re, v.re, h.re, t.re, f(x)],
        d1: [a.eps, ve[0], h.eps1],
        d2: h.eps1eps2,
        d3: t.v3,
        unseeded: ve[1],
    }
}

/// `got` matches the hand value `want`: relatively to 1e-13 where `want` is finite (a
/// zero exactly), equal where it is ±∞; nothing to compare where `want` is NaN (the
/// formula written by hand overflows to ∞/∞ where the true value is representable).
fn matches(got: f64, want: f64) -> bool {
    if want.is_nan() {
        return true;
    }
    if want.is_infinite() || want == 0.0 {
        return got == want;
    }
    (got - want).abs() <= 1e-13 * want.abs()
}

fn check(
    name: &str,
    ours: &dyn Fn(f64) -> Ours,
    hand: [fn(f64) -> f64; 4],
    domain: fn(f64) -> bool,
) {
    for x in POINTS {
        if !domain(x) {
            continue;
        }
        let o = ours(x);
        let want = hand.map(|h| h(x));
        let at = format!("{name} at {x:e}");
        assert!(
            matches(o.f64, want[0]),
            "{at}: f64 value {} vs {}",
            o.f64,
            want[0]
        );
        for re in o.re {
            // Equal as numbers (a zero's sign may differ: −0 + 0·δ is +0).
            let same = re == o.f64 || (re.is_nan() && o.f64.is_nan());
            assert!(same, "{at}: dual value {re} vs f64 {}", o.f64);
        }
        for d in o.d1 {
            assert!(matches(d, want[1]), "{at}: derivative {d} vs {}", want[1]);
        }
        assert!(
            matches(o.d2, want[2]),
            "{at}: second derivative {} vs {}",
            o.d2,
            want[2]
        );
        assert!(
            matches(o.d3, want[3]),
            "{at}: third derivative {} vs {}",
            o.d3,
            want[3]
        );
        if want[0].is_finite() {
            // A finite value: the direction the argument does not move is an exact 0, and no
            // derivative whose true value is representable is NaN.
            assert_eq!(o.unseeded, 0.0, "{at}: unseeded direction");
            for (k, (d, w)) in [o.d1[0], o.d2, o.d3].iter().zip(&want[1..]).enumerate() {
                assert!(
                    !(d.is_nan() && w.is_finite()),
                    "{at}: derivative {} NaN",
                    k + 1
                );
            }
        }
    }
}

macro_rules! table {
    ($name:expr, |$x:ident| $ours:expr, $hand:expr, $domain:expr) => {{
        fn ours<D: DualNum<Primitive = f64> + Copy>($x: D) -> D {
            $ours
        }
        check(
            $name,
            &|x| {
                evaluate(
                    x,
                    ours::<f64>,
                    ours::<Dual64>,
                    ours::<DualSVec64<2>>,
                    ours::<HyperDual64>,
                    ours::<Dual3_64>,
                )
            },
            $hand,
            $domain,
        );
    }};
}

fn everywhere(_: f64) -> bool {
    true
}

fn positive(x: f64) -> bool {
    x > 0.0
}

fn non_negative(x: f64) -> bool {
    x >= 0.0
}

fn non_zero(x: f64) -> bool {
    x != 0.0
}

/// `1/cosh²x`, as a user would write the derivative of `tanh`.
fn sech2(x: f64) -> f64 {
    1.0 / (x.cosh() * x.cosh())
}

#[test]
fn exponential_and_logarithm() {
    table!(
        "exp",
        |x| exp(x),
        [f64::exp, f64::exp, f64::exp, f64::exp],
        everywhere
    );
    table!(
        "ln",
        |x| ln(x),
        [
            f64::ln,
            |x| 1.0 / x,
            |x| -1.0 / (x * x),
            |x| 2.0 / (x * x * x)
        ],
        positive
    );
    table!(
        "recip",
        |x| recip(x),
        [
            |x| 1.0 / x,
            |x| -1.0 / (x * x),
            |x| 2.0 / (x * x * x),
            |x| -6.0 / (x * x * x * x)
        ],
        non_zero
    );
}

#[test]
fn roots_and_powers() {
    // √x: at 0 the one-sided limits +∞, −∞, +∞.
    table!(
        "sqrt",
        |x| sqrt(x),
        [
            f64::sqrt,
            |x| 0.5 / x.sqrt(),
            |x| -0.25 / (x * x.sqrt()),
            |x| 0.375 / (x * x * x.sqrt())
        ],
        non_negative
    );
    table!(
        "cbrt",
        |x| cbrt(x),
        [
            f64::cbrt,
            |x| 1.0 / (3.0 * x.cbrt() * x.cbrt()),
            |x| -2.0 / (9.0 * x * x.cbrt() * x.cbrt()),
            |x| 10.0 / (27.0 * x * x * x.cbrt() * x.cbrt())
        ],
        non_zero
    );
    table!(
        "powi(3)",
        |x| powi(x, 3),
        [|x| x * x * x, |x| 3.0 * x * x, |x| 6.0 * x, |_| 6.0],
        everywhere
    );
    table!(
        "powi(1)",
        |x| powi(x, 1),
        [|x| x, |_| 1.0, |_| 0.0, |_| 0.0],
        everywhere
    );
    table!(
        "powi(-2)",
        |x| powi(x, -2),
        [
            |x| 1.0 / (x * x),
            |x| -2.0 / (x * x * x),
            |x| 6.0 / (x * x * x * x),
            |x| -24.0 / (x * x * x * x * x)
        ],
        non_zero
    );
    // The Hertzian contact: at 0 value 0, derivative 0, second derivative +∞.
    table!(
        "powf(1.5)",
        |x| powf(x, 1.5),
        [
            |x| x.powf(1.5),
            |x| 1.5 * x.sqrt(),
            |x| 0.75 / x.sqrt(),
            |x| -0.375 / (x * x.sqrt())
        ],
        non_negative
    );
    table!(
        "powf(2.5)",
        |x| powf(x, 2.5),
        [
            |x| x.powf(2.5),
            |x| 2.5 * x * x.sqrt(),
            |x| 3.75 * x.sqrt(),
            |x| 1.875 / x.sqrt()
        ],
        non_negative
    );
    // An integer exponent as a real one: defined for negative x too.
    table!(
        "powf(2.0)",
        |x| powf(x, 2.0),
        [|x| x.powf(2.0), |x| 2.0 * x, |_| 2.0, |_| 0.0],
        everywhere
    );
    table!(
        "powf(0)",
        |x| powf(x, 0.0),
        [|_| 1.0, |_| 0.0, |_| 0.0, |_| 0.0],
        everywhere
    );
}

#[test]
fn trigonometric() {
    table!(
        "sin",
        |x| sin(x),
        [f64::sin, f64::cos, |x| -x.sin(), |x| -x.cos()],
        everywhere
    );
    table!(
        "cos",
        |x| cos(x),
        [f64::cos, |x| -x.sin(), |x| -x.cos(), f64::sin],
        everywhere
    );
    table!(
        "tan",
        |x| tan(x),
        [
            f64::tan,
            |x| 1.0 / (x.cos() * x.cos()),
            |x| 2.0 * x.sin() / x.cos().powi(3),
            |x| (2.0 + 4.0 * x.sin() * x.sin()) / x.cos().powi(4)
        ],
        everywhere
    );
    table!(
        "atan",
        |x| atan(x),
        [
            f64::atan,
            |x| 1.0 / (1.0 + x * x),
            |x| -2.0 * x / ((1.0 + x * x) * (1.0 + x * x)),
            |x| (6.0 * x * x - 2.0) / (1.0 + x * x).powi(3)
        ],
        everywhere
    );
}

#[test]
fn hyperbolic() {
    table!(
        "sinh",
        |x| sinh(x),
        [f64::sinh, f64::cosh, f64::sinh, f64::cosh],
        everywhere
    );
    table!(
        "cosh",
        |x| cosh(x),
        [f64::cosh, f64::sinh, f64::cosh, f64::sinh],
        everywhere
    );
    // tanh(800) = 1 with derivative 0, where num-dual's sinh/cosh gives NaN.
    table!(
        "tanh",
        |x| tanh(x),
        [
            f64::tanh,
            sech2,
            |x| -2.0 * x.tanh() * sech2(x),
            |x| sech2(x) * (4.0 * x.tanh() * x.tanh() - 2.0 * sech2(x))
        ],
        everywhere
    );
    let t = tanh(Dual64::new(800.0, 1.0));
    assert_eq!((t.re, t.eps), (1.0, 0.0));
    let naive = Dual64::new(800.0, 1.0).tanh();
    assert!(
        naive.eps.is_nan(),
        "num-dual's own tanh is safe now: {naive}"
    );
}

#[test]
fn sign_abs_min_max() {
    let sign = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    table!(
        "abs",
        |x| abs(x),
        [f64::abs, sign, |_| 0.0, |_| 0.0],
        everywhere
    );
    table!(
        "signum",
        |x| signum(x),
        [sign, |_| 0.0, |_| 0.0, |_| 0.0],
        everywhere
    );
    // ±0 give 0 in f64 and dual code alike (f64's own signum gives −1 at −0).
    for z in [0.0, -0.0] {
        assert_eq!(signum(z), 0.0);
        assert_eq!(signum(Dual64::new(z, 1.0)).re, 0.0);
        assert_eq!(abs(Dual64::new(z, 1.0)).eps, 0.0);
    }
    for x in POINTS {
        let (a, b) = (Dual64::new(x, 1.0), Dual64::new(0.5, 2.0));
        let (lo, hi) = (min(a, b), max(a, b));
        let (want_lo, want_hi) = if x < 0.5 {
            ((x, 1.0), (0.5, 2.0))
        } else {
            ((0.5, 2.0), (x, 1.0))
        };
        assert_eq!((lo.re, lo.eps), want_lo, "min at {x}");
        assert_eq!((hi.re, hi.eps), want_hi, "max at {x}");
        assert_eq!(min(x, 0.5), x.min(0.5));
        assert_eq!(max(x, 0.5), x.max(0.5));
    }
    assert_eq!(min(f64::NAN, 1.0), 1.0);
    assert_eq!(max(1.0, f64::NAN), 1.0);
}

/// `atan2(y, x)` and its partials `∂/∂y = x/(x²+y²)`, `∂/∂x = −y/(x²+y²)`, with one of the
/// arguments at each table point and the other ±1, and with both at each point.
#[test]
fn atan2_and_its_partials() {
    let mut pairs = Vec::new();
    for v in POINTS {
        for w in [1.0, -1.0] {
            pairs.extend([(v, w), (w, v)]);
        }
        pairs.push((v, v));
    }
    for (y, x) in pairs {
        let v = atan2(
            DualSVec64::new(y, Derivative::some(Vector2::new(1.0, 0.0))),
            DualSVec64::new(x, Derivative::some(Vector2::new(0.0, 1.0))),
        );
        let g = v.eps.unwrap_generic(Const::<2>, U1);
        assert_eq!(v.re.to_bits(), y.atan2(x).to_bits(), "atan2({y}, {x})");
        assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits());
        if x == 0.0 && y == 0.0 {
            assert_eq!((g[0], g[1]), (0.0, 0.0));
            continue;
        }
        // r² by scaling, so the hand formula itself does not overflow at 1e6 or 1e-300.
        let m = x.abs().max(y.abs());
        let (xs, ys) = (x / m, y / m);
        let r2 = xs * xs + ys * ys;
        let (dy, dx) = (xs / r2 / m, -ys / r2 / m);
        assert!(
            matches(g[0], dy) && matches(g[1], dx),
            "atan2({y}, {x}): {g:?} vs {dy}, {dx}"
        );
    }
}

/// `x^y` with the exponent a dual number: `∂/∂x = y·x^(y−1)`, `∂/∂y = xʸ·ln x`.
#[test]
fn power_with_a_dual_exponent() {
    for (x, y) in [(2.0, 1.5), (0.5, 3.0), (1e6, 0.5), (20.0, -2.0)] {
        let v = powd(
            DualSVec64::new(x, Derivative::some(Vector2::new(1.0, 0.0))),
            DualSVec64::new(y, Derivative::some(Vector2::new(0.0, 1.0))),
        );
        let g = v.eps.unwrap_generic(Const::<2>, U1);
        let f: f64 = x.powf(y);
        assert!(matches(v.re, f));
        assert!(matches(g[0], y * x.powf(y - 1.0)), "{x}^{y}: {g:?}");
        assert!(matches(g[1], f * x.ln()), "{x}^{y}: {g:?}");
    }
    // At x = 0 the exponent's derivative is 0 (0^y = 0 near y = 1.5), not 0·(−∞).
    let v = powd(Dual64::new(0.0, 0.0), Dual64::new(1.5, 1.0));
    assert_eq!((v.re, v.eps), (0.0, 0.0));
}

/// Nested duals (the mesh excitation's `Dual<D>`) get every order exactly; a nesting
/// deeper than the expansion carries falls back to num-dual.
#[test]
fn nested_duals() {
    // d²/dx² tanh at 1 on Dual<Dual64>, and on Dual<HyperDual64> the third derivative.
    let x = Dual::new(Dual64::new(1.0, 1.0), Dual64::new(1.0, 0.0));
    let t = tanh(x);
    let want2 = -2.0 * 1.0_f64.tanh() * sech2(1.0);
    assert!(matches(t.eps.eps, want2), "{t}");
    let x = Dual::new(
        HyperDual64::new(1.0, 1.0, 1.0, 0.0),
        HyperDual64::new(1.0, 0.0, 0.0, 0.0),
    );
    let t = tanh(x);
    let want3 = sech2(1.0) * (4.0 * 1.0_f64.tanh().powi(2) - 2.0 * sech2(1.0));
    assert!(matches(t.eps.eps1eps2, want3), "{t}");
    let deep: Dual<Dual<HyperDual64>> = Dual::from_re(Dual::from_re(HyperDual::from_re(0.3)));
    assert!(matches(tanh(deep).re.re.re, 0.3_f64.tanh()));
}
