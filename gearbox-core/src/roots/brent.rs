//! Brent's root-finder (R. P. Brent, *Algorithms for Minimization without Derivatives*,
//! 1973, ch. 4, `zero`): bisection safeguarding inverse quadratic interpolation and the
//! secant, for a sign change bracketed in `[a, b]`.

/// Brent's root-finder (R. P. Brent, *Algorithms for Minimization without Derivatives*,
/// 1973, ch. 4, `zero`) on `[a, b]` with `f(a) = fa`, `f(b) = fb` of opposite signs.
pub(crate) fn brent_root<F: Fn(f64) -> f64>(
    f: &F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(m) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_roots() {
        let f = |x: f64| x * x - 2.0;
        let r = brent_root(&f, 0.0, 2.0, f(0.0), f(2.0), 1e-15);
        assert!((r - 2f64.sqrt()).abs() < 1e-15);
        let g = |x: f64| x.cos() - x;
        let r = brent_root(&g, 0.0, 1.0, g(0.0), g(1.0), 0.0);
        assert!(g(r).abs() < 1e-15);
    }
}
