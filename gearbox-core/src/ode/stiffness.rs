//! Hairer's stiffness test for Dormand–Prince, run by dopri5 and (optionally) ode45.

use super::dormand_prince::Dp5Step;

/// Hairer's stiffness test for Dormand–Prince (Hairer & Wanner II, §IV.2; DOPRI5's
/// `nstiff`): `h·λ̃` with `λ̃ = ‖k₇ − k₆‖ / ‖y₁ − y₆‖` (stages 6 and 7 are both at `t + h`)
/// estimates `h` times the dominant eigenvalue; the method's stability boundary is about
/// 3.3. Tested every `every` accepted steps, then at every step while positive; 15 positive
/// tests (with no 6 negative in a row between them) mean the step size is pinned to the
/// stability boundary, so the problem is stiff for this solver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StiffnessTest {
    every: usize,
    positive: usize,
    negative: usize,
}

impl StiffnessTest {
    pub(crate) fn new(every: usize) -> Self {
        StiffnessTest {
            every: every.max(1),
            positive: 0,
            negative: 0,
        }
    }

    /// Call after each accepted step; `true` means "likely stiff".
    pub(crate) fn stiff_after<const N: usize>(
        &mut self,
        steps: usize,
        h: f64,
        trial: &Dp5Step<N>,
    ) -> bool {
        if !steps.is_multiple_of(self.every) && self.positive == 0 {
            return false;
        }
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..N {
            num += (trial.k[6][i] - trial.k[5][i]).powi(2);
            den += (trial.y_new[i] - trial.y_stage6[i]).powi(2);
        }
        let hlamb = if den > 0.0 {
            h.abs() * (num / den).sqrt()
        } else {
            0.0
        };
        if hlamb > 3.25 {
            self.negative = 0;
            self.positive += 1;
            self.positive == 15
        } else {
            self.negative += 1;
            if self.negative == 6 {
                self.positive = 0;
            }
            false
        }
    }
}
