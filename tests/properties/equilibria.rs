//! Equilibria under a positive constant torque, and the poles of the linearisation there.

use gearbox::nalgebra::{DMatrix, SVector};
use gearbox::{
    EquilibriumOptions, Model, VariantVisitor, eigenvalues, equilibrium, jacobian_u, jacobian_x,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use super::{Draw, config, draw, every_variant};

/* ------------------------------------------------------------------ equilibria, poles */

/// Models whose equilibrium under a positive constant torque certainly exists and is unique:
/// the tiltrotor (any variant: the input damper b1 and the oil drag c3 Ω + β Ω³, both
/// increasing in the speeds, balance any torque) and the oscillator (the spring to ground
/// balances it at x = (0, T/k)). The two-stage train's and the lumped shafts' exist too
/// (the rotor's quadratic drag, and the two-stage motor damper, balance the torque), but
/// the damped Newton iteration is not guaranteed to reach them, so there only a success is
/// checked (in practice they are found in every case).
fn equilibrium_must_exist(train: &str) -> bool {
    matches!(train, "tiltrotor" | "oscillator")
}

/// The absolute floor of the equilibrium residual test (SI units of `ẋ_i`): the
/// oscillator's `θ̇ = Ω` has the single term `Ω* = 0`, which Newton returns as `1e-33` or
/// `1e-30` rad/s, a relative residual of 1 and an absolute one of nothing.
const RESIDUAL_FLOOR: f64 = 1e-20;

/// `x*` with `f(x*, u) ≈ 0`, checked equation by equation against the scale of its terms,
/// `Σ_j |A_ij x*_j| + Σ_k |B_ik u_k|` (exactly the sum of the terms' magnitudes for the
/// linear terms, three times it for a cubic one), plus the absolute floor
/// [`RESIDUAL_FLOOR`] for an equation whose terms all vanish at the equilibrium.
///
/// Newton starts from rest, and if that fails, from every speed at 1 rad/s: a train whose
/// only grounding is a drag law with zero slope at rest (the lumped shafts' quadratic rotor
/// drag `c·Ω|Ω|`, with no damper to ground) has a singular `∂f/∂x` at `x = 0`.
fn solve_equilibrium<M: Model<N>, const N: usize>(
    m: &M,
    params: &M::Params,
    p: &[f64],
    u: &[f64],
) -> Result<Option<SVector<f64, N>>, TestCaseError> {
    let moving = SVector::from(core::array::from_fn(|i| {
        if M::STATE_UNITS[i] == "rad/s" {
            1.0
        } else {
            0.0
        }
    }));
    let solved = equilibrium(m, params, u, &EquilibriumOptions::default())
        .or_else(|_| equilibrium(m, params, u, &EquilibriumOptions::from_guess(moving)));
    let eq = match solved {
        Ok(eq) => eq,
        Err(e) => {
            prop_assert!(
                !equilibrium_must_exist(M::TRAIN),
                "{}/{}: no equilibrium found at u = {u:?}: {e}",
                M::TRAIN,
                M::VARIANT
            );
            return Ok(None);
        }
    };
    let (f, a) = jacobian_x(m, p, &eq.x, u);
    let b = jacobian_u(m, p, &eq.x, u);
    for i in 0..N {
        let scale: f64 = (0..N).map(|j| (a[(i, j)] * eq.x[j]).abs()).sum::<f64>()
            + (0..u.len()).map(|k| (b[(i, k)] * u[k]).abs()).sum::<f64>();
        prop_assert!(
            f[i].abs() <= 1e-10 * scale + RESIDUAL_FLOOR,
            "{}/{}: equilibrium residual of the {} equation {:e} (scale of its terms {scale:e}) \
             at x* = {}, u = {u:?}",
            M::TRAIN,
            M::VARIANT,
            M::STATES[i],
            f[i],
            eq.x
        );
    }
    Ok(Some(eq.x))
}

struct EquilibriumResidual<'a>(&'a Draw);

impl VariantVisitor for EquilibriumResidual<'_> {
    type Output = Result<(), TestCaseError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        // A model with switching elements has an equilibrium per mode (a clutch stuck or
        // slipping): `tests/switching.rs` checks those.
        if !M::SWITCHES.is_empty() {
            return Ok(());
        }
        let (params, p) = self.0.params::<M, N>()?;
        let u = self.0.positive_inputs::<M, N>();
        solve_equilibrium(&m, &params, &p, &u).map(|_| ())
    }
}

struct Poles<'a>(&'a Draw);

impl VariantVisitor for Poles<'_> {
    type Output = Result<(), TestCaseError>;
    /// Which models qualify (every pole strictly stable at a positive-torque equilibrium):
    /// * tiltrotor, all variants: b1 > 0 grounds the input, the linearised oil drag
    ///   c3 + 3βΩ3² > 0 grounds gear 3, and the shaft (and, compliant, the mesh spring with
    ///   c_mesh > 0; slip, the viscous contact) couple them, so no mode escapes damping;
    /// * oscillator: qualifies only with c > 0 (c = 0 is the undamped ±i√(k/J) pair, a
    ///   marginal mode); its zero default is drawn in [0.05, 1] here;
    /// * two_stage, both variants: the motor damper b_motor > 0, the output shaft's damping
    ///   c_shaft > 0, the linearised quadratic drag 2 c_aero |Ω| > 0 at the non-zero
    ///   equilibrium speed and (compliant) the mesh damping c_mesh2 > 0;
    /// * the lumped shafts (`shaft10`, …): the rotor's linearised drag 2 c_aero |Ω| > 0
    ///   grounds the train and every segment carries Kelvin–Voigt damping c_shaft > 0.
    ///
    /// No built-in model has a rigid-body or undamped mode under these draws, so none is
    /// skipped; a future model with one would fail here and belongs in `undamped` below.
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let undamped: &[&str] = &[];
        // Switching models are linearised per mode (`tests/switching.rs`).
        if undamped.contains(&M::TRAIN) || !M::SWITCHES.is_empty() {
            return Ok(());
        }
        let (params, p) = self.0.params::<M, N>()?;
        let u = self.0.positive_inputs::<M, N>();
        let Some(x) = solve_equilibrium(&m, &params, &p, &u)? else {
            return Ok(());
        };
        let (_, a) = jacobian_x(&m, &p, &x, &u);
        let a = DMatrix::from_column_slice(N, N, a.as_slice());
        let poles = eigenvalues(&a, "A", "properties")
            .map_err(|e| TestCaseError::fail(format!("{}/{}: {e}", M::TRAIN, M::VARIANT)))?;
        // A pole below the eigenvalue routine's resolution (`ZERO_REL·n·‖A‖`, large for the
        // stiff compliant models: a slow drag pole of 1e-5 beside a mesh mode of 6e4 rad/s)
        // comes back as an exact 0. It is no rigid-body mode if A is regular: then the
        // routine cannot resolve its sign, and it is not a counterexample.
        let regular = {
            let lu = a.clone().lu();
            let d = lu.u().diagonal().map(f64::abs);
            d.min() > N as f64 * f64::EPSILON * d.max()
        };
        for z in poles
            .iter()
            .filter(|z| !(z.re == 0.0 && z.im == 0.0 && regular))
        {
            prop_assert!(
                z.re < 0.0,
                "{}/{}: pole {z} not in the open left half-plane at x* = {x}, u = {u:?} \
                 (poles {poles:?})",
                M::TRAIN,
                M::VARIANT
            );
        }
        Ok(())
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn equilibrium_residual_is_at_rounding_level(d in draw()) {
        every_variant(|| EquilibriumResidual(&d))?;
    }

    #[test]
    fn poles_of_damped_models_are_in_the_open_left_half_plane(d in draw()) {
        every_variant(|| Poles(&d))?;
    }
}
