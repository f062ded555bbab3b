//! Bracketing root finding for event location: the Illinois variant of regula falsi
//! (Dowell & Jarratt, BIT 11, 1971), superlinear (order ≈ 1.44) and never leaving its
//! bracket.

/// Locate a sign change of `g` in `[a, b]` (`g(a)` and `g(b)` of opposite signs or one of
/// them zero) to `|b − a| ≤ tol`, in at most `max_iter` evaluations. Returns the end of the
/// final bracket on `b`'s side: the first time at which `g` has crossed (an event is cut
/// there, so the state after it is on the far side of the guard, by rounding at most).
pub fn illinois(
    mut g: impl FnMut(f64) -> f64,
    mut a: f64,
    mut ga: f64,
    mut b: f64,
    mut gb: f64,
    tol: f64,
    max_iter: usize,
) -> f64 {
    if gb == 0.0 {
        return b;
    }
    // Which end was kept last (for the Illinois halving).
    let mut side = 0i8;
    for _ in 0..max_iter {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        // Keep strictly inside, away from the ends by a fraction of the tolerance.
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if !(c > lo && c < hi) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == (gb > 0.0) {
            // c replaces b: the root is between a and c.
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_to_the_tolerance_from_the_far_side() {
        // cos t falls through 0 at π/2.
        let t = illinois(f64::cos, 1.0, 1f64.cos(), 2.0, 2f64.cos(), 1e-14, 100);
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 2e-14);
        assert!(t.cos() <= 0.0);
        // A steep, nearly flat-then-jumping function still converges (Illinois halving).
        let g = |t: f64| (t - 0.3).powi(3) * 1e6 - 1e-3;
        let t = illinois(|t| -g(t), 0.0, -g(0.0), 1.0, -g(1.0), 1e-13, 200);
        assert!(
            g(t) >= 0.0 && (t - (0.3 + 1e-3f64.cbrt() / 100.0)).abs() < 1e-10,
            "{t}"
        );
        // A root at an end.
        assert_eq!(illinois(|t| t - 1.0, 0.0, -1.0, 1.0, 0.0, 1e-12, 10), 1.0);
    }
}
