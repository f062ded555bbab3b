//! Quantiles of Student's t distribution (integer degrees of freedom) and of the normal
//! distribution, for the confidence intervals of a fit.
//!
//! A fit with `m` residuals and `n` parameters has `ν = m − n` degrees of freedom, always an
//! integer, so the two-sided probability `A(t|ν) = P(|T| ≤ t)` has a closed form as a finite
//! sum in `θ = atan(t/√ν)` (Abramowitz & Stegun, *Handbook of Mathematical Functions*, 1964,
//! 26.7.3–26.7.4):
//!
//! * `ν = 1`: `A = 2θ/π`;
//! * `ν` odd: `A = (2/π)[θ + sin θ cos θ (1 + ⅔ cos²θ + (2·4)/(3·5) cos⁴θ + … +
//!   (2·4⋯(ν−3))/(3·5⋯(ν−2)) cos^{ν−3}θ)]`;
//! * `ν` even: `A = sin θ (1 + ½ cos²θ + (1·3)/(2·4) cos⁴θ + … + (1·3⋯(ν−3))/(2·4⋯(ν−2))
//!   cos^{ν−2}θ)`.
//!
//! `A` increases with `θ ∈ [0, π/2)`, so the quantile is found by bisection on `θ` to
//! rounding level and `t = √ν tan θ`. Every term is positive, so the sum carries no
//! cancellation. Its cost grows like `ν`, so above `ν = 1000` the Cornish–Fisher expansion
//! about the normal quantile `z` takes over (A&S 26.7.5, four terms, error `O(ν⁻⁵)`, far
//! below `10⁻¹²` there):
//! `t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴` with `g₁ = (z³ + z)/4`,
//! `g₂ = (5z⁵ + 16z³ + 3z)/96`, `g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384`,
//! `g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160`.
//!
//! The normal quantile is Acklam's rational approximation (P. J. Acklam, "An algorithm for
//! computing the inverse normal cumulative distribution function", 2003; relative error below
//! `1.2·10⁻⁹`), polished by one Halley step on the normal tail probability `1 − Φ(x)`,
//! itself from the series `Φ(x) − ½ = φ(x) Σ x^{2k+1}/(1·3⋯(2k+1))` below `x = 3`
//! (A&S 26.2.11) and Laplace's continued fraction above (A&S 26.2.14).

use std::f64::consts::{FRAC_PI_2, PI};

/// Degrees of freedom above which the Cornish–Fisher expansion replaces the exact sum.
const CORNISH_FISHER_FROM: usize = 1000;

/// The `q` quantile of Student's t distribution with `dof` degrees of freedom: the `t` with
/// `P(T ≤ t) = q`. For a 95 % two-sided interval use `q = 0.975`.
///
/// Returns NaN for `dof = 0` (no distribution) or `q` outside `(0, 1)`.
///
/// ```
/// use gearbox_core::fit::student_t_quantile;
/// // ν = 1 is the Cauchy distribution: t = tan(π (q − ½)).
/// let t = student_t_quantile(0.975, 1);
/// assert!((t - (std::f64::consts::PI * 0.475).tan()).abs() < 1e-9);
/// assert!((student_t_quantile(0.975, 10) - 2.2281).abs() < 1e-4);
/// ```
pub fn student_t_quantile(q: f64, dof: usize) -> f64 {
    if dof == 0 || !(q > 0.0 && q < 1.0) {
        return f64::NAN;
    }
    if q < 0.5 {
        return -student_t_quantile(1.0 - q, dof);
    }
    if q == 0.5 {
        return 0.0;
    }
    if dof > CORNISH_FISHER_FROM {
        return cornish_fisher(normal_quantile(q), dof as f64);
    }
    // Solve A(θ) = 2q − 1 by bisection on θ ∈ [0, π/2).
    let target = 2.0 * q - 1.0;
    let (mut lo, mut hi) = (0.0_f64, FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if two_sided(mid, dof) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (dof as f64).sqrt() * (0.5 * (lo + hi)).tan()
}

/// `A(t|ν) = P(|T| ≤ t)` as a function of `θ = atan(t/√ν)` (A&S 26.7.3–26.7.4, see the
/// module documentation).
fn two_sided(theta: f64, dof: usize) -> f64 {
    let (s, c) = theta.sin_cos();
    let c2 = c * c;
    if dof % 2 == 1 {
        if dof == 1 {
            return 2.0 * theta / PI;
        }
        // 1 + ⅔c² + (2·4)/(3·5)c⁴ + …, (ν − 3)/2 terms after the first.
        let (mut term, mut sum) = (1.0, 1.0);
        for k in 1..=(dof - 3) / 2 {
            term *= (2 * k) as f64 / (2 * k + 1) as f64 * c2;
            sum += term;
        }
        2.0 / PI * (theta + s * c * sum)
    } else {
        // 1 + ½c² + (1·3)/(2·4)c⁴ + …, (ν − 2)/2 terms after the first.
        let (mut term, mut sum) = (1.0, 1.0);
        for k in 1..=(dof - 2) / 2 {
            term *= (2 * k - 1) as f64 / (2 * k) as f64 * c2;
            sum += term;
        }
        s * sum
    }
}

/// Cornish–Fisher expansion of the t quantile about the normal quantile `z` (A&S 26.7.5).
fn cornish_fisher(z: f64, nu: f64) -> f64 {
    let z2 = z * z;
    let g1 = (z2 + 1.0) * z / 4.0;
    let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    z + (g1 + (g2 + (g3 + g4 / nu) / nu) / nu) / nu
}

/// The `q` quantile of the standard normal distribution: Acklam's rational approximation
/// (relative error below `1.2·10⁻⁹`) refined by one Halley step on the tail probability
/// (see the [module documentation](self)), which brings it to rounding level. NaN for `q`
/// outside `(0, 1)`.
///
/// ```
/// use gearbox_core::fit::normal_quantile;
/// assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
/// ```
pub fn normal_quantile(q: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239e0,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838e0,
        -2.549732539343734e0,
        4.374664141464968e0,
        2.938163982698783e0,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996e0,
        3.754408661907416e0,
    ];
    const LOW: f64 = 0.02425;
    if !(q > 0.0 && q < 1.0) {
        return f64::NAN;
    }
    if q > 0.5 {
        // 1 − q is exact here (Sterbenz), and the lower tail keeps its relative accuracy.
        return -normal_quantile(1.0 - q);
    }
    if q == 0.5 {
        return 0.0;
    }
    let x = if q < LOW {
        // The tail in the variable √(−2 ln q).
        let s = (-2.0 * q.ln()).sqrt();
        (((((C[0] * s + C[1]) * s + C[2]) * s + C[3]) * s + C[4]) * s + C[5])
            / ((((D[0] * s + D[1]) * s + D[2]) * s + D[3]) * s + 1.0)
    } else {
        let x = q - 0.5;
        let r = x * x;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * x
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    // Halley on Φ(x) = q, x < 0: e = Φ(x) − q, u = e/φ(x), x ← x − u/(1 + x u/2).
    let e = upper_tail(-x) - q;
    let u = e * (2.0 * PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

/// The normal upper tail `Q(x) = 1 − Φ(x)` for `x ≥ 0`, to rounding level: below 3 from
/// the series `Φ(x) − ½ = φ(x) Σ x^{2k+1}/(1·3⋯(2k+1))` (A&S 26.2.11, positive terms),
/// from 3 on from Laplace's continued fraction
/// `Q(x) = φ(x)/(x + 1/(x + 2/(x + 3/(x + …))))` (A&S 26.2.14), evaluated backwards.
fn upper_tail(x: f64) -> f64 {
    let density = (-0.5 * x * x).exp() / (2.0 * PI).sqrt();
    if x < 3.0 {
        let (mut term, mut sum) = (x, x);
        let mut k = 1.0;
        while term > 1e-17 * sum {
            term *= x * x / (2.0 * k + 1.0);
            sum += term;
            k += 1.0;
        }
        0.5 - density * sum
    } else {
        let mut f = x;
        for k in (1..=300).rev() {
            f = x + k as f64 / f;
        }
        density / f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table values (A&S Table 26.10; R's `qt`): t₀.₉₇₅ for ν = 1, 2, 5, 10, 30, 120 and the
    /// normal limit.
    #[test]
    fn matches_table_values() {
        let table = [
            (1, 12.706_204_736),
            (2, 4.302_652_730),
            (5, 2.570_581_836),
            (10, 2.228_138_852),
            (30, 2.042_272_456),
            (120, 1.979_930_405),
        ];
        for (nu, t) in table {
            let got = student_t_quantile(0.975, nu);
            assert!((got - t).abs() < 1e-8, "ν = {nu}: {got} vs {t}");
        }
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((student_t_quantile(0.975, 1_000_000_000) - 1.959_963_985).abs() < 1e-8);
        // Other levels: t₀.₉₉₅,₂₀ = 2.845340 and t₀.₉₅,₄ = 2.131847 (R's `qt`).
        assert!((student_t_quantile(0.995, 20) - 2.845_340).abs() < 1e-6);
        assert!((student_t_quantile(0.95, 4) - 2.131_847).abs() < 1e-6);
    }

    /// Closed forms: ν = 1 is Cauchy, `t = tan(π(q − ½))`; ν = 2 has
    /// `t = (2q − 1)/√(2q(1 − q))`.
    #[test]
    fn matches_closed_forms_and_is_odd() {
        for q in [0.01, 0.2, 0.6, 0.9, 0.975, 0.999] {
            let cauchy = (PI * (q - 0.5)).tan();
            assert!((student_t_quantile(q, 1) - cauchy).abs() < 1e-9 * (1.0 + cauchy.abs()));
            let two = (2.0 * q - 1.0) / (2.0 * q * (1.0 - q)).sqrt();
            assert!((student_t_quantile(q, 2) - two).abs() < 1e-9 * (1.0 + two.abs()));
            for nu in [3, 7, 40] {
                assert_eq!(student_t_quantile(q, nu), -student_t_quantile(1.0 - q, nu));
            }
        }
        assert_eq!(student_t_quantile(0.5, 9), 0.0);
        assert!(student_t_quantile(0.975, 0).is_nan());
        assert!(student_t_quantile(1.0, 3).is_nan());
    }

    /// The exact sum and the Cornish–Fisher expansion agree where they meet, and already
    /// closely at ν = 100.
    #[test]
    fn cornish_fisher_joins_the_exact_sum() {
        for q in [0.9, 0.975, 0.995] {
            let z = normal_quantile(q);
            let exact = student_t_quantile(q, CORNISH_FISHER_FROM);
            let cf = cornish_fisher(z, CORNISH_FISHER_FROM as f64);
            assert!((exact - cf).abs() < 1e-9, "q = {q}: {exact} vs {cf}");
            let exact = student_t_quantile(q, 100);
            assert!((exact - cornish_fisher(z, 100.0)).abs() < 1e-7, "q = {q}");
        }
    }

    /// Φ(z(q)) = q, with Φ by Simpson's rule on the density (an independent route).
    #[test]
    fn normal_quantile_inverts_the_integrated_density() {
        let phi = |x: f64| {
            // Φ(x) = ½ + ∫₀ˣ e^{−s²/2}/√(2π) ds, composite Simpson with 20 000 panels.
            let n = 20_000;
            let h = x / n as f64;
            let f = |s: f64| (-0.5 * s * s).exp() / (2.0 * PI).sqrt();
            let mut sum = f(0.0) + f(x);
            for i in 1..n {
                sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
            }
            0.5 + sum * h / 3.0
        };
        for q in [0.001, 0.01, 0.02, 0.03, 0.3, 0.5, 0.7, 0.975, 0.99, 0.9999] {
            let z = normal_quantile(q);
            assert!(
                (phi(z) - q).abs() < 1e-9 * q.min(1.0 - q).max(1e-3),
                "q = {q}"
            );
        }
    }
}
