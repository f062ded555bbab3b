//! Properties at one random point: the energy identity, the dual-number Jacobian against
//! central differences, and the sparse (coloured) Jacobian against the dense one.

use gearbox::nalgebra::SVector;
use gearbox::{
    JacobianPlan, Model, Phase, VariantVisitor, energy_residual, jacobian_x_in, natural_mode,
    sparse_jacobian_in,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use super::{Draw, config, draw, every_variant};

/* ---------------------------------------------------------------- energy identity */

struct Energy<'a>(&'a Draw);

impl VariantVisitor for Energy<'_> {
    type Output = Result<(), TestCaseError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let x = SVector::from(self.0.state::<M, N>());
        let u = self.0.inputs::<M, N>();
        let (res, scale) = energy_residual(&m, &p, &x, &u);
        prop_assert!(
            res.abs() <= 1e-10 * scale,
            "{}/{}: energy residual {res:e}, scale {scale:e} at x = {x}, u = {u:?}",
            M::TRAIN,
            M::VARIANT
        );
        Ok(())
    }
}

/* ---------------------------------------------------- Jacobian vs central differences */

struct CentralDifferences<'a>(&'a Draw);

impl VariantVisitor for CentralDifferences<'_> {
    type Output = Result<(), TestCaseError>;
    /// Column `j` is differenced with the step `h_j = 1e-5·s_j` (`s_j` the state's scale).
    /// The error of the difference is truncation `h_j²/6·|∂³f/∂x_j³|` plus rounding
    /// `eps·|terms of f|/h_j`; both are far below `1e-7` of the row scale
    /// `R_i = Σ_k |A_ik| s_k` (the size of the row's linear variation over the sampled box),
    /// which is what `|A_ij − D_ij|·s_j` is compared with, except where `f` itself is far
    /// larger than its variation (a clutch's capacity under a large input): there the
    /// rounding bound `8·eps·|f_i|/h_j` is added. Where `f_i` is a small difference of large
    /// terms (a governor's integral rate, `ki·e − (kp·e + I)·ki/kp`, with e of a thousand
    /// rad/s) its rounding is that of the terms, not of `f_i`; the difference's own error is
    /// then estimated as Richardson does, by `|D(h) − D(2h)|` (a factor 4 on it), which a
    /// wrong derivative does not pass: it leaves `D(h)` and `D(2h)` equal and far from `A`.
    ///
    /// A switching model's natural `rhs` is not differentiable where a slip crosses zero
    /// (a clutch sticks there); both sides are taken in the fixed mode the state suggests
    /// ([`natural_mode`]), whose equations are smooth.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let x = SVector::from(self.0.state::<M, N>());
        let u = self.0.inputs::<M, N>();
        let s = Draw::state_scale::<M, N>();
        let mode = (!M::SWITCHES.is_empty()).then(|| natural_mode(&m, &p, &x.data.0[0], &u));
        let f = |x: &SVector<f64, N>| match &mode {
            Some(mode) => m.rhs_in(&p, &x.data.0[0], &u, mode),
            None => m.rhs(&p, &x.data.0[0], &u),
        };
        let (_, a) = jacobian_x_in(&m, &p, &x, &u, mode.as_ref());
        // A stuck element's row is the free row less its constraint force: terms that
        // cancel, to a rounding error of eps times their scale, the row's scale sliding.
        let sliding = mode.map(|mut mode| {
            for i in 0..M::SWITCHES.len() {
                if mode.phase(i) == Phase::Stuck {
                    mode.set_phase(i, Phase::Forward);
                }
            }
            jacobian_x_in(&m, &p, &x, &u, Some(&mode)).1
        });
        let floor = |i: usize| {
            sliding.as_ref().map_or(0.0, |b| {
                64.0 * f64::EPSILON * (0..N).map(|k| b[(i, k)].abs() * s[k]).sum::<f64>()
            })
        };
        for j in 0..N {
            let h = 1e-5 * s[j];
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let fp = f(&xp);
            let fm = f(&xm);
            let (mut xp2, mut xm2) = (x, x);
            xp2[j] += 2.0 * h;
            xm2[j] -= 2.0 * h;
            let (fp2, fm2) = (f(&xp2), f(&xm2));
            // The difference's own rounding error, where `f` is large beside its variation
            // (a clutch capacity of an input drawn large).
            let rounding = |i: usize| 8.0 * f64::EPSILON * fp[i].abs().max(fm[i].abs()) / h;
            for i in 0..N {
                let d = (fp[i] - fm[i]) / (xp[j] - xm[j]);
                let d2 = (fp2[i] - fm2[i]) / (xp2[j] - xm2[j]);
                let estimate = 4.0 * (d - d2).abs();
                let row: f64 = (0..N).map(|k| a[(i, k)].abs() * s[k]).sum();
                prop_assert!(
                    (a[(i, j)] - d).abs() * s[j]
                        <= 1e-7 * row
                            + floor(i)
                            + (rounding(i) + estimate) * s[j]
                            + f64::MIN_POSITIVE,
                    "{}/{}: ∂f[{}]/∂{}: dual {:e}, central difference {:e} (row scale {:e})",
                    M::TRAIN,
                    M::VARIANT,
                    M::STATES[i],
                    M::STATES[j],
                    a[(i, j)],
                    d,
                    row
                );
            }
        }
        Ok(())
    }
}

/* ------------------------------------------------ sparse Jacobian vs the dense one */

struct SparseEqualsDense<'a>(&'a Draw);

impl VariantVisitor for SparseEqualsDense<'_> {
    type Output = Result<(), TestCaseError>;
    /// Every model declares its pattern; every entry of the dense Jacobian outside it is
    /// exactly zero, and the coloured Jacobian's entries equal the dense ones to rounding
    /// (the same derivatives of the same code, seeded several columns to a pass), in the
    /// model's own equations and, for a switching model, in the mode the state suggests
    /// and in every element sliding forward.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (_, p) = self.0.params::<M, N>()?;
        let x = SVector::from(self.0.state::<M, N>());
        let u = self.0.inputs::<M, N>();
        let plan = JacobianPlan::of::<M, N>();
        prop_assert!(plan.is_some(), "{}/{}: no pattern", M::TRAIN, M::VARIANT);
        let Some(plan) = plan else { return Ok(()) };
        let mut modes = vec![None];
        if !M::SWITCHES.is_empty() {
            let natural = natural_mode(&m, &p, &x.data.0[0], &u);
            let mut sliding = natural;
            for i in 0..M::SWITCHES.len() {
                sliding.set_phase(i, Phase::Forward);
            }
            modes = vec![Some(natural), Some(sliding)];
        }
        for mode in &modes {
            let (f, a) = jacobian_x_in(&m, &p, &x, &u, mode.as_ref());
            let mut values = vec![f64::NAN; plan.pattern.nnz()];
            let fs = sparse_jacobian_in(&m, &p, &x, &u, mode.as_ref(), plan, &mut values);
            prop_assert_eq!(fs, f);
            for i in 0..N {
                let row: f64 = (0..N).map(|k| a[(i, k)].abs()).sum();
                for j in 0..N {
                    let entry = plan.pattern.position(i, j).map(|k| values[k]);
                    match entry {
                        None => prop_assert!(
                            a[(i, j)] == 0.0,
                            "{}/{} {mode:?}: ∂f[{}]/∂{} = {:e} is outside the pattern",
                            M::TRAIN,
                            M::VARIANT,
                            M::STATES[i],
                            M::STATES[j],
                            a[(i, j)]
                        ),
                        Some(v) => prop_assert!(
                            (v - a[(i, j)]).abs() <= 4.0 * f64::EPSILON * row,
                            "{}/{} {mode:?}: ∂f[{}]/∂{}: coloured {v:e}, dense {:e}",
                            M::TRAIN,
                            M::VARIANT,
                            M::STATES[i],
                            M::STATES[j],
                            a[(i, j)]
                        ),
                    }
                }
            }
        }
        Ok(())
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sparse_jacobian_equals_the_dense_one(d in draw()) {
        every_variant(|| SparseEqualsDense(&d))?;
    }

    #[test]
    fn energy_identity_holds(d in draw()) {
        every_variant(|| Energy(&d))?;
    }

    #[test]
    fn dual_jacobian_equals_central_differences(d in draw()) {
        every_variant(|| CentralDifferences(&d))?;
    }
}
