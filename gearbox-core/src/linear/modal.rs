//! Modal analysis: undamped natural frequencies and mode shapes from a model's
//! [`Structure`], and damped modes from the poles.
//!
//! **Undamped modes.** In the speed coordinates `q` (one per rigid cluster, referred to its
//! representative body) the conservative part of the dynamics is `M q̈ + K q = 0` with
//!
//! ```text
//! M = diag(inertiaⱼ),   K = Σ_springs k · wᵀw
//! ```
//!
//! (`w` the spring's direction row: its deflection rate is `w·q̇`, its torque on the
//! coordinates `−wᵀ k d`). Modes solve the generalised symmetric eigenproblem
//! `K φ = ω² M φ`, reduced to the standard symmetric one with `M^{-1/2}`:
//! `(M^{-1/2} K M^{-1/2}) v = ω² v`, `φ = M^{-1/2} v` (Meirovitch, *Fundamentals of
//! Vibrations*, 2001, §7.8). Eigenvalues `ω² ≤ ZERO_REL · n · max ω²` are rigid-body modes,
//! reported with `ω = 0` and `rigid = true`: a train that is not tied to ground by a spring
//! has one (it can turn freely as a whole).
//!
//! **Damped modes** are the poles of the linearised model: a complex pair `σ ± jωd` is an
//! oscillatory mode with `ωn = |p|`, `ζ = −σ/|p|`, damped period `2π/ωd`; a real pole is an
//! overdamped (aperiodic) mode.

use core::f64::consts::PI;

use nalgebra::{Complex, DMatrix, SymmetricEigen};

use crate::error::AnalysisError;
use crate::linalg::eigenvalues::ZERO_REL;
use crate::linear::damp::PoleDamping;
use crate::model::Structure;

/// How mode shapes are scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Normalization {
    /// The largest-magnitude component is `+1`.
    #[default]
    MaxAbs,
    /// The component of this speed state (a state index, as in `Model::STATES`) is `+1`: the
    /// shape "referred to" that body. A mode with a node there (component below `1e-12` of
    /// its largest) falls back to [`Normalization::MaxAbs`] and says so in
    /// [`Mode::reference_is_node`].
    State(usize),
}

/// One undamped mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency `ω` (rad/s); exactly `0` for a rigid-body mode.
    pub omega: f64,
    /// `ω/2π` (Hz).
    pub hz: f64,
    /// Whether this is a rigid-body (zero-frequency) mode.
    pub rigid: bool,
    /// Mode shape over the speed states, in [`ModalAnalysis::speed_states`] order.
    pub shape: Vec<f64>,
    /// The chosen reference coordinate is a node of this mode, so the shape was scaled by
    /// its largest component instead.
    pub reference_is_node: bool,
}

/// The undamped modes of a structure, in increasing frequency (rigid-body modes first).
#[derive(Clone, Debug, PartialEq)]
pub struct ModalAnalysis {
    /// The coordinates of the shapes: state indices of the speed states.
    pub speed_states: Vec<usize>,
    /// The modes.
    pub modes: Vec<Mode>,
}

/// The mass matrix `M` over the speed coordinates (`diag(inertia)` unless a block has
/// several degrees of freedom).
pub fn mass_matrix(s: &Structure) -> DMatrix<f64> {
    s.mass.clone()
}

/// `K = Σ k wᵀw` over the speed coordinates.
pub fn stiffness_matrix(s: &Structure) -> DMatrix<f64> {
    let n = s.speed_states.len();
    let mut k = DMatrix::<f64>::zeros(n, n);
    for sp in &s.springs {
        for i in 0..n {
            for j in 0..n {
                k[(i, j)] += sp.stiffness * sp.w[i] * sp.w[j];
            }
        }
    }
    k
}

fn validate(s: &Structure) -> Result<(), AnalysisError> {
    const CTX: &str = "undamped modes";
    let n = s.speed_states.len();
    if s.inertia.len() != n {
        return Err(AnalysisError::Dimension {
            context: CTX,
            what: "inertia",
            got: s.inertia.len().to_string(),
            expected: format!("{n} (one per speed state)"),
        });
    }
    if let Some(i) = s.inertia.iter().position(|&j| !(j.is_finite() && j > 0.0)) {
        return Err(AnalysisError::InvalidArgument {
            name: "inertia",
            context: CTX,
            reason: format!(
                "the inertia of speed state {} must be finite and > 0, got {}",
                s.speed_states[i], s.inertia[i]
            ),
        });
    }
    if s.mass.nrows() != n || s.mass.ncols() != n {
        return Err(AnalysisError::Dimension {
            context: CTX,
            what: "mass matrix",
            got: format!("{}×{}", s.mass.nrows(), s.mass.ncols()),
            expected: format!("{n}×{n} (one row per speed state)"),
        });
    }
    if (0..n).any(|i| s.mass[(i, i)] != s.inertia[i])
        || (0..n).any(|i| {
            (0..i).any(|j| s.mass[(i, j)] != s.mass[(j, i)] || !s.mass[(i, j)].is_finite())
        })
    {
        return Err(AnalysisError::InvalidArgument {
            name: "mass",
            context: CTX,
            reason: "the mass matrix must be symmetric and finite, with `inertia` as its diagonal"
                .into(),
        });
    }
    let at = |sp: &crate::model::Spring| match sp.state {
        Some(st) => format!("spring at state {st}"),
        None => "spring closing a loop".into(),
    };
    for sp in &s.springs {
        if sp.w.len() != n {
            return Err(AnalysisError::Dimension {
                context: CTX,
                what: "spring direction w",
                got: format!("{} entries ({})", sp.w.len(), at(sp)),
                expected: format!("{n} (one per speed state)"),
            });
        }
        if !(sp.stiffness.is_finite() && sp.stiffness >= 0.0) || sp.w.iter().any(|v| !v.is_finite())
        {
            return Err(AnalysisError::InvalidArgument {
                name: "springs",
                context: CTX,
                reason: format!(
                    "{}: stiffness {} and direction {:?} must be finite, stiffness ≥ 0",
                    at(sp),
                    sp.stiffness,
                    sp.w
                ),
            });
        }
    }
    Ok(())
}

/// Undamped natural frequencies and mode shapes of `structure` (see the module
/// documentation).
///
/// Errors: [`AnalysisError::Dimension`] / [`AnalysisError::InvalidArgument`] for an
/// inconsistent structure (inertias not positive, a direction of the wrong length, a
/// non-finite or negative stiffness), or for a [`Normalization::State`] that is not a speed
/// state; [`AnalysisError::EigenFailed`] if the symmetric QR iteration does not converge.
pub fn undamped_modes(
    structure: &Structure,
    norm: Normalization,
) -> Result<ModalAnalysis, AnalysisError> {
    validate(structure)?;
    let n = structure.speed_states.len();
    let reference = match norm {
        Normalization::MaxAbs => None,
        Normalization::State(s) => Some(
            structure
                .speed_states
                .iter()
                .position(|&x| x == s)
                .ok_or_else(|| AnalysisError::InvalidArgument {
                    name: "norm",
                    context: "undamped modes",
                    reason: format!(
                        "state {s} is not a speed state (speed states: {:?})",
                        structure.speed_states
                    ),
                })?,
        ),
    };
    if n == 0 {
        return Ok(ModalAnalysis {
            speed_states: Vec::new(),
            modes: Vec::new(),
        });
    }
    let k = stiffness_matrix(structure);
    // Reduce K φ = ω² M φ to a standard symmetric problem: with M = L Lᵀ (Cholesky),
    // (L⁻¹ K L⁻ᵀ) v = ω² v and φ = L⁻ᵀ v. A diagonal M (every block of one degree of
    // freedom) has L = M^{1/2}, done by scaling.
    let diagonal = (0..n).all(|i| (0..n).all(|j| i == j || structure.mass[(i, j)] == 0.0));
    let (ks, back): (DMatrix<f64>, DMatrix<f64>) = if diagonal {
        let inv_sqrt: Vec<f64> = structure.inertia.iter().map(|m| 1.0 / m.sqrt()).collect();
        (
            DMatrix::from_fn(n, n, |i, j| inv_sqrt[i] * k[(i, j)] * inv_sqrt[j]),
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(inv_sqrt)),
        )
    } else {
        let chol = nalgebra::Cholesky::new(structure.mass.clone()).ok_or_else(|| {
            AnalysisError::InvalidArgument {
                name: "mass",
                context: "undamped modes",
                reason: "the mass matrix is not positive definite".into(),
            }
        })?;
        let l = chol.l();
        let linv = l.clone().try_inverse().ok_or(AnalysisError::EigenFailed {
            what: "Cholesky factor of M",
            n,
            context: "undamped modes",
        })?;
        let ks = &linv * &k * linv.transpose();
        let ks = (&ks + ks.transpose()) * 0.5;
        (ks, linv.transpose())
    };
    let eig =
        SymmetricEigen::try_new(ks, f64::EPSILON, 100 * n).ok_or(AnalysisError::EigenFailed {
            what: "M^{-1/2} K M^{-1/2}",
            n,
            context: "undamped modes",
        })?;
    let lam_max = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let tol = ZERO_REL * n as f64 * lam_max;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let modes = order
        .into_iter()
        .map(|c| {
            let lam = eig.eigenvalues[c];
            let rigid = lam <= tol;
            let omega = if rigid { 0.0 } else { lam.sqrt() };
            let mut shape: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| back[(i, j)] * eig.eigenvectors[(j, c)])
                        .sum()
                })
                .collect();
            let amax = shape.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let imax = shape.iter().position(|v| v.abs() == amax).unwrap_or(0);
            let (scale_by, reference_is_node) = match reference {
                Some(r) if shape[r].abs() > 1e-12 * amax => (shape[r], false),
                Some(_) => (shape[imax], true),
                None => (shape[imax], false),
            };
            shape.iter_mut().for_each(|v| *v /= scale_by);
            Mode {
                omega,
                hz: omega / (2.0 * PI),
                rigid,
                shape,
                reference_is_node,
            }
        })
        .collect();
    Ok(ModalAnalysis {
        speed_states: structure.speed_states.clone(),
        modes,
    })
}

/// One damped mode: a real pole or a conjugate pair (represented by its `Im > 0` member).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedMode {
    /// The pole (`Im ≥ 0`); serialized as the keys `re` and `im`.
    #[cfg_attr(
        feature = "serde",
        serde(flatten, with = "crate::serialize::complex_parts")
    )]
    pub pole: Complex<f64>,
    /// Natural frequency `|p|` (rad/s).
    pub wn: f64,
    /// Damping ratio `−Re p/|p|`.
    pub zeta: f64,
    /// Damped frequency `Im p` (rad/s); 0 for a real pole.
    pub wd: f64,
    /// Damped period `2π/ωd` (s); `+∞` for a real pole.
    pub period: f64,
    /// Whether the mode oscillates (a complex pair).
    pub oscillatory: bool,
}

/// The damped modes of a linear model from its poles: one entry per real pole and per
/// conjugate pair (poles with `Im < 0` are the partners and are skipped), in increasing
/// `ωn`.
pub fn damped_modes(poles: &[Complex<f64>]) -> Vec<DampedMode> {
    let mut out: Vec<DampedMode> = poles
        .iter()
        .filter(|p| p.im >= 0.0)
        .map(|&p| {
            let d = PoleDamping::of(p);
            DampedMode {
                pole: p,
                wn: d.wn,
                zeta: d.zeta,
                wd: p.im,
                period: d.damped_period(),
                oscillatory: p.im > 0.0,
            }
        })
        .collect();
    out.sort_by(|a, b| a.wn.total_cmp(&b.wn));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Model;
    use crate::equilibrium::{EquilibriumOptions, equilibrium};
    use crate::linear::linearize::linearize;
    use crate::linear::test_models::{Rigid, TiltParams};
    use crate::model::Spring;
    use crate::model::params::ParamSet;

    fn residual(s: &Structure, m: &Mode) -> f64 {
        let k = stiffness_matrix(s);
        let mm = mass_matrix(s);
        let phi = nalgebra::DVector::from_column_slice(&m.shape);
        (&k * &phi - &mm * &phi * (m.omega * m.omega)).amax()
    }

    #[test]
    fn rigid_tiltrotor_one_free_mode_one_elastic_mode() {
        let p = TiltParams::default();
        let s = Rigid.structure(&p.values());
        let modal = undamped_modes(&s, Normalization::MaxAbs).unwrap();
        assert_eq!(modal.speed_states, vec![0, 2]);
        assert_eq!(modal.modes.len(), 2);
        // Free rotation of the whole train: ω = 0, input turns at r = R3/R2 of gear 3.
        let r = p.r3 / p.r2;
        let m0 = &modal.modes[0];
        assert!(m0.rigid && m0.omega == 0.0);
        assert!(
            (m0.shape[0] - r).abs() < 1e-14 && (m0.shape[1] - 1.0).abs() < 1e-14,
            "{:?}",
            m0.shape
        );
        // Elastic: ω² = K1 (1/J1 + r²/Mc), Mc = J2 r² + J3 (two inertias on one spring
        // through the gear ratio).
        let mc = p.j2 * r * r + p.j3;
        let w2 = p.k1 * (1.0 / p.j1 + r * r / mc);
        let m1 = &modal.modes[1];
        assert!(!m1.rigid);
        assert!(
            (m1.omega * m1.omega - w2).abs() <= 1e-12 * w2,
            "{} vs {w2}",
            m1.omega * m1.omega
        );
        assert!((m1.hz - w2.sqrt() / (2.0 * PI)).abs() < 1e-12);
        assert!(residual(&s, m1) < 1e-10);
        // Its shape is M-orthogonal to the rigid mode: J1 r φ1 + Mc φ2 = 0.
        assert!((p.j1 * r * m1.shape[0] + mc * m1.shape[1]).abs() < 1e-13);
        // Referred to gear 3 (state 2): the rigid mode is [r, 1] again, the elastic one has
        // φ1/φ2 = −Mc/(J1 r).
        let modal = undamped_modes(&s, Normalization::State(2)).unwrap();
        let m1 = &modal.modes[1];
        assert_eq!(m1.shape[1], 1.0);
        assert!((m1.shape[0] + mc / (p.j1 * r)).abs() < 1e-13);
        assert!(matches!(
            undamped_modes(&s, Normalization::State(1)),
            Err(AnalysisError::InvalidArgument { .. })
        ));
    }

    #[test]
    fn two_mass_chain_against_the_analytic_modes() {
        // ground —k— m —k— m: ω² = (k/m)(3 ∓ √5)/2, shapes [1, φ] with φ = (1 ± √5)/2.
        let (k, m) = (400.0_f64, 4.0_f64);
        let s = Structure::new(
            vec![0, 1],
            vec![m, m],
            &[],
            vec![
                Spring {
                    state: Some(2),
                    stiffness: k,
                    w: vec![1.0, 0.0],
                },
                Spring {
                    state: Some(3),
                    stiffness: k,
                    w: vec![1.0, -1.0],
                },
            ],
        );
        let modal = undamped_modes(&s, Normalization::State(0)).unwrap();
        let sq5 = 5f64.sqrt();
        let expect = [
            ((3.0 - sq5) / 2.0, (1.0 + sq5) / 2.0),
            ((3.0 + sq5) / 2.0, (1.0 - sq5) / 2.0),
        ];
        for (mode, (w2, ratio)) in modal.modes.iter().zip(expect) {
            assert!(!mode.rigid);
            assert!((mode.omega * mode.omega - w2 * k / m).abs() < 1e-12 * w2 * k / m);
            assert_eq!(mode.shape[0], 1.0);
            assert!((mode.shape[1] - ratio).abs() < 1e-13, "{:?}", mode.shape);
        }
        // A single inertia on a spring to ground: ω = √(k/J).
        let s = Structure::new(
            vec![3],
            vec![2.0],
            &[],
            vec![Spring {
                state: Some(0),
                stiffness: 50.0,
                w: vec![1.0],
            }],
        );
        let modal = undamped_modes(&s, Normalization::MaxAbs).unwrap();
        assert!((modal.modes[0].omega - 5.0).abs() < 1e-14);
        // No springs: every mode is rigid.
        let s = Structure::new(vec![0, 1], vec![1.0, 2.0], &[], vec![]);
        assert!(
            undamped_modes(&s, Normalization::MaxAbs)
                .unwrap()
                .modes
                .iter()
                .all(|m| m.rigid && m.omega == 0.0)
        );
    }

    #[test]
    fn invalid_structures_are_typed_errors() {
        let bad = Structure::new(vec![0, 1], vec![1.0, 0.0], &[], vec![]);
        assert!(matches!(
            undamped_modes(&bad, Normalization::MaxAbs),
            Err(AnalysisError::InvalidArgument { .. })
        ));
        let bad = Structure::new(
            vec![0],
            vec![1.0],
            &[],
            vec![Spring {
                state: Some(1),
                stiffness: 1.0,
                w: vec![1.0, 2.0],
            }],
        );
        assert!(matches!(
            undamped_modes(&bad, Normalization::MaxAbs),
            Err(AnalysisError::Dimension { .. })
        ));
    }

    #[test]
    fn damped_modes_of_the_tiltrotor() {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let poles = linearize(&Rigid, &p, &eq.x, &[1.0], "twist")
            .unwrap()
            .poles()
            .unwrap();
        let modes = damped_modes(&poles);
        assert_eq!(modes.len(), 2);
        // The slow real pole −3.3878 (aperiodic) and the oscillatory pair near the undamped
        // elastic mode √833.3 = 28.87 rad/s.
        assert!(!modes[0].oscillatory && modes[0].zeta == 1.0 && modes[0].period.is_infinite());
        assert!((modes[0].wn - 3.3878).abs() < 5e-5);
        let osc = modes[1];
        assert!(osc.oscillatory);
        assert!((osc.period - 2.0 * PI / osc.wd).abs() < 1e-15);
        assert!((osc.period - 0.2184).abs() < 5e-5);
        let r = p.r3 / p.r2;
        let w_undamped = (p.k1 * (1.0 / p.j1 + r * r / (p.j2 * r * r + p.j3))).sqrt();
        assert!((osc.wn - w_undamped).abs() / w_undamped < 0.01);
    }
}
