//! Maps from the unconstrained search variable `θ` to a parameter `p`, per parameter.
//!
//! Levenberg–Marquardt searches an unconstrained space. A positive parameter (an inertia, a
//! stiffness) or one with physical bounds (a damping ratio in `[0, 1]`) is searched through
//! a smooth map `p = g(θ)` defined on all of ℝ whose range is the allowed set, so every trial
//! point the problem sees is admissible. The problem keeps computing `J = ∂r/∂p`; the fit
//! converts it by the chain rule, column by column: `∂r/∂θ_j = ∂r/∂p_j · g_j'(θ_j)`.

use super::error::FitError;

/// How parameter `p` is searched (see the [module documentation](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Transform {
    /// `p = θ`: the parameter is unconstrained.
    #[default]
    None,
    /// `p = exp θ`, `dp/dθ = p`: the parameter stays positive, and the search steps in its
    /// logarithm, i.e. in relative changes, which suits parameters known only to an order of
    /// magnitude. The start must be `> 0`.
    Log,
    /// `p = lo + (hi − lo)(1 + sin θ)/2`, `dp/dθ = (hi − lo) cos θ / 2`: the parameter stays
    /// in `[lo, hi]`.
    ///
    /// The sine map (MINUIT's, James & Roos, *Comput. Phys. Commun.* 10, 1975) rather than
    /// the logistic `lo + (hi − lo)/(1 + e^{−θ})`: both keep every trial point inside, but the
    /// sine reaches a bound at finite `θ = ±π/2`, so an optimum on the bound is found in
    /// finitely many steps, whereas the logistic reaches it only as `θ → ±∞`, with a
    /// Jacobian column decaying like `e^{−|θ|}` on the way. The price is that the slope is zero
    /// on a bound: a start exactly on a bound is rejected (the search could not move it), and
    /// a fit that ends on a bound is reported with [`Warning::AtBound`](super::Warning::AtBound)
    /// (its linearised interval is not meaningful there).
    Bounded {
        /// Lower bound (finite, `< hi`).
        lo: f64,
        /// Upper bound (finite, `> lo`).
        hi: f64,
    },
}

impl Transform {
    /// `p = g(θ)`.
    pub fn p(&self, theta: f64) -> f64 {
        match *self {
            Transform::None => theta,
            Transform::Log => theta.exp(),
            Transform::Bounded { lo, hi } => {
                // Clamped: rounding in lo + w·(1 + sin θ)/2 may land one ulp outside.
                (lo + (hi - lo) * 0.5 * (1.0 + theta.sin())).clamp(lo, hi)
            }
        }
    }

    /// `θ = g⁻¹(p)`; for [`Transform::Bounded`] the principal branch `θ ∈ [−π/2, π/2]`.
    /// The caller checks the domain ([`Transform::check_start`]).
    pub fn theta(&self, p: f64) -> f64 {
        match *self {
            Transform::None => p,
            Transform::Log => p.ln(),
            Transform::Bounded { lo, hi } => {
                (2.0 * (p - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0).asin()
            }
        }
    }

    /// `dp/dθ = g'(θ)`.
    pub fn dp_dtheta(&self, theta: f64) -> f64 {
        match *self {
            Transform::None => 1.0,
            Transform::Log => theta.exp(),
            Transform::Bounded { lo, hi } => 0.5 * (hi - lo) * theta.cos(),
        }
    }

    /// Check that the transform is usable and `p0` (parameter `index`) lies in its domain:
    /// finite bounds with `lo < hi` and `lo < p0 < hi`, or `p0 > 0` for [`Transform::Log`].
    pub fn check_start(&self, index: usize, p0: f64) -> Result<(), FitError> {
        match *self {
            Transform::None => Ok(()),
            Transform::Log if p0 > 0.0 => Ok(()),
            Transform::Log => Err(FitError::NonPositiveLogStart { index, value: p0 }),
            Transform::Bounded { lo, hi } => {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    Err(FitError::InvalidBounds { index, lo, hi })
                } else if !(lo < p0 && p0 < hi) {
                    Err(FitError::StartOutsideBounds {
                        index,
                        value: p0,
                        lo,
                        hi,
                    })
                } else {
                    Ok(())
                }
            }
        }
    }

    /// The linearised interval `θ̂ ± h_θ` of the search variable mapped back to `p`, where
    /// `h_θ = h / |g'(θ̂)|` is the half-width `h` of the symmetric interval in `p` carried to
    /// `θ` (delta method). For [`Transform::Log`] this is `(p e^{−h/p}, p e^{h/p})`, positive
    /// and asymmetric; for [`Transform::Bounded`] the `θ` interval is clipped to the principal
    /// branch `[−π/2, π/2]`, so the result lies in `[lo, hi]`; for [`Transform::None`] it is
    /// `p ± h`.
    pub fn mapped_interval(&self, p: f64, h: f64) -> (f64, f64) {
        match *self {
            Transform::None => (p - h, p + h),
            Transform::Log => {
                let ht = h / p;
                (p * (-ht).exp(), p * ht.exp())
            }
            Transform::Bounded { .. } => {
                let t = self.theta(p);
                let slope = self.dp_dtheta(t).abs();
                let ht = if slope > 0.0 {
                    h / slope
                } else {
                    f64::INFINITY
                };
                if ht.is_nan() {
                    return (f64::NAN, f64::NAN);
                }
                let half_pi = std::f64::consts::FRAC_PI_2;
                let a = (t - ht).max(-half_pi);
                let b = (t + ht).min(half_pi);
                (self.p(a), self.p(b))
            }
        }
    }

    /// Whether `p` lies on a bound, to `1e-6` of the bounds' width (the search approaches a
    /// bound with the sine map's slope vanishing, so it stops near, not on it).
    pub(crate) fn at_bound(&self, p: f64) -> Option<f64> {
        match *self {
            Transform::Bounded { lo, hi } => {
                let tol = 1e-6 * (hi - lo);
                if p - lo <= tol {
                    Some(lo)
                } else if hi - p <= tol {
                    Some(hi)
                } else {
                    None
                }
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each map's derivative against a central difference, and θ(p(θ)) = θ on the principal
    /// branch.
    #[test]
    fn maps_invert_and_their_slopes_match_differences() {
        let maps = [
            Transform::None,
            Transform::Log,
            Transform::Bounded { lo: -2.0, hi: 5.0 },
        ];
        for map in maps {
            for theta in [-1.3, -0.2, 0.0, 0.7, 1.4] {
                let h = 1e-6;
                let fd = (map.p(theta + h) - map.p(theta - h)) / (2.0 * h);
                assert!(
                    (fd - map.dp_dtheta(theta)).abs() < 1e-8,
                    "{map:?} at {theta}"
                );
                assert!((map.theta(map.p(theta)) - theta).abs() < 1e-12, "{map:?}");
            }
        }
    }

    #[test]
    fn bounded_map_stays_inside_for_any_theta() {
        let map = Transform::Bounded { lo: 0.5, hi: 0.75 };
        for k in -1000..1000 {
            let p = map.p(k as f64 * 0.37);
            assert!((0.5..=0.75).contains(&p));
        }
        assert_eq!(map.p(std::f64::consts::FRAC_PI_2), 0.75);
        assert_eq!(map.p(-std::f64::consts::FRAC_PI_2), 0.5);
    }

    #[test]
    fn mapped_intervals() {
        // Log: exp(ln p ± h/p).
        let (a, b) = Transform::Log.mapped_interval(2.0, 1.0);
        assert!(
            (a - 2.0 * (-0.5_f64).exp()).abs() < 1e-15 && (b - 2.0 * 0.5_f64.exp()).abs() < 1e-15
        );
        // Bounded: a huge half-width is clipped to the bounds.
        let map = Transform::Bounded { lo: 0.0, hi: 1.0 };
        assert_eq!(map.mapped_interval(0.3, 1e9), (0.0, 1.0));
        // A small half-width is the symmetric one to first order.
        let (a, b) = map.mapped_interval(0.3, 1e-6);
        assert!((a - (0.3 - 1e-6)).abs() < 1e-11 && (b - (0.3 + 1e-6)).abs() < 1e-11);
    }

    #[test]
    fn start_checks_name_the_parameter() {
        let e = Transform::Log.check_start(2, 0.0).unwrap_err();
        assert!(
            matches!(e, FitError::NonPositiveLogStart { index: 2, .. }),
            "{e}"
        );
        let e = Transform::Bounded { lo: 1.0, hi: 0.0 }
            .check_start(1, 0.5)
            .unwrap_err();
        assert!(matches!(e, FitError::InvalidBounds { index: 1, .. }), "{e}");
        let e = Transform::Bounded { lo: 0.0, hi: 1.0 }
            .check_start(0, 1.0)
            .unwrap_err();
        assert!(e.to_string().contains("p0[0] = 1"), "{e}");
        assert!(
            Transform::Bounded {
                lo: 0.0,
                hi: f64::INFINITY
            }
            .check_start(0, 1.0)
            .is_err()
        );
    }
}
