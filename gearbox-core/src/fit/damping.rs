//! Nielsen's update of the Levenberg–Marquardt damping `λ` from the gain ratio.
//!
//! After a step with gain ratio `ρ` (actual over predicted reduction of the cost):
//! * accepted: `λ ← λ · max(⅓, 1 − (2ρ − 1)³)`, `ν ← 2`: a step the linear model predicted
//!   well (`ρ ≈ 1`) divides `λ` by 3, towards Gauss–Newton; a mediocre one (`ρ ≈ ½`) keeps
//!   it; the cubic makes the change smooth in `ρ`, which avoids the oscillation of
//!   Marquardt's original "×10 or ÷10";
//! * rejected: `λ ← λ ν`, `ν ← 2ν`: consecutive rejections raise `λ` ever faster (×2, ×4,
//!   ×8, …), so a region the model describes badly, or where the problem cannot be
//!   evaluated, is left after a few trials.
//!
//! H. B. Nielsen, "Damping parameter in Marquardt's method", IMM-REP-1999-05, DTU, 1999;
//! K. Madsen, H. B. Nielsen & O. Tingleff, *Methods for Non-Linear Least Squares Problems*,
//! 2nd ed., 2004, §3.2.

/// The damping `λ` and its growth factor `ν` on rejection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Damping {
    /// `λ`, relative to the diagonal of `JᵀJ` under Moré's scaling.
    pub lambda: f64,
    nu: f64,
}

impl Damping {
    /// Start at `λ₀`, `ν = 2`.
    pub fn new(lambda0: f64) -> Self {
        Self {
            lambda: lambda0,
            nu: 2.0,
        }
    }

    /// After an accepted step with gain ratio `rho`. `λ` stays positive (it can only shrink
    /// by a third per step, but a long run of good steps must not reach zero, where a
    /// rank-deficient `J` would make the step undefined).
    pub fn accept(&mut self, rho: f64) {
        let factor = (1.0 / 3.0_f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
        self.lambda = (self.lambda * factor).max(f64::MIN_POSITIVE);
        self.nu = 2.0;
    }

    /// After a rejected step (or one not worth evaluating).
    pub fn reject(&mut self) {
        self.lambda *= self.nu;
        self.nu *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nielsen_update() {
        let mut d = Damping::new(1.0);
        d.accept(1.0); // 1 − 1³ = 0 → the floor ⅓
        assert_eq!(d.lambda, 1.0 / 3.0);
        d.accept(0.5); // 1 − 0³ = 1: unchanged
        assert_eq!(d.lambda, 1.0 / 3.0);
        d.accept(0.25); // 1 − (−½)³ = 9/8
        assert!((d.lambda - 3.0 / 8.0).abs() < 1e-15);
        // Rejections: ×2, ×4, ×8, then an acceptance resets ν.
        let mut d = Damping::new(1.0);
        for expected in [2.0, 8.0, 64.0] {
            d.reject();
            assert_eq!(d.lambda, expected);
        }
        d.accept(0.5);
        d.reject();
        assert_eq!(d.lambda, 128.0);
    }
}
