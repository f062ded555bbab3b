//! Modes by name: `ELEMENT=PHASE[:BRANCH]` requests, the mode as a map from element to phase,
//! and the check that an operating point can be in a mode.
//!
//! The phases are the engine's ([`Phase`]): `stuck`, `forward`, `backward`, `free`. A lossy
//! mesh's branch says which gear drives (`forward:a`, `forward:b`); a backlash contact's
//! which piece of its law acts (`forward:0`, `:1`, `:2`).

use std::collections::BTreeMap;

use crate::error::AnalysisError;
use crate::model::{Model, Phase, SwitchKind, SwitchMode, SwitchValues};

/// Phases fixed by name for some switching elements; the others are decided by the mode
/// logic at the operating point.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ModeRequest {
    entries: Vec<(usize, Phase, Option<u8>)>,
}

/// The name of a phase, as `--mode` takes it and the JSON prints it.
pub fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Stuck => "stuck",
        Phase::Forward => "forward",
        Phase::Backward => "backward",
        Phase::Free => "free",
    }
}

fn element_label(kind: SwitchKind, name: &str) -> String {
    let what = match kind {
        SwitchKind::Clutch => "clutch",
        SwitchKind::Freewheel => "freewheel",
        SwitchKind::Lossy => "lossy mesh",
        SwitchKind::Backlash => "backlash",
    };
    format!("{what} `{name}`")
}

impl ModeRequest {
    /// No element fixed.
    pub fn none() -> Self {
        Self::default()
    }

    /// Parse `ELEMENT=PHASE[:BRANCH]` requests against the switching elements of `M`.
    ///
    /// Errors: [`AnalysisError::Mode`] for an unknown element or phase, a phase the element
    /// does not have, a bad branch, or an element given twice.
    pub fn parse<M: Model<N>, const N: usize>(specs: &[String]) -> Result<Self, AnalysisError> {
        let mut entries: Vec<(usize, Phase, Option<u8>)> = Vec::new();
        for spec in specs {
            let (name, phase) = spec.split_once('=').ok_or_else(|| AnalysisError::Mode {
                element: format!("`{spec}`"),
                reason: "is not ELEMENT=PHASE (PHASE one of stuck, forward, backward, free)".into(),
            })?;
            let (name, phase) = (name.trim(), phase.trim());
            let i = M::SWITCHES
                .iter()
                .position(|s| s.name == name)
                .ok_or_else(|| AnalysisError::Mode {
                    element: format!("`{name}`"),
                    reason: if M::SWITCHES.is_empty() {
                        format!(
                            "is not a switching element: {} / {} has none",
                            M::TRAIN,
                            M::VARIANT
                        )
                    } else {
                        format!(
                            "is not a switching element of {} / {} (they are: {})",
                            M::TRAIN,
                            M::VARIANT,
                            M::SWITCHES
                                .iter()
                                .map(|s| s.name)
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    },
                })?;
            let info = M::SWITCHES[i];
            let label = element_label(info.kind, info.name);
            let (phase, branch) = match phase.split_once(':') {
                Some((p, b)) => (p.trim(), Some(b.trim())),
                None => (phase, None),
            };
            let ph = match phase {
                "stuck" => Phase::Stuck,
                "forward" => Phase::Forward,
                "backward" => Phase::Backward,
                "free" => Phase::Free,
                other => {
                    return Err(AnalysisError::Mode {
                        element: label,
                        reason: format!(
                            "has no phase `{other}` (phases: stuck, forward, backward, free)"
                        ),
                    });
                }
            };
            let allowed: &[Phase] = match info.kind {
                SwitchKind::Clutch => &[Phase::Stuck, Phase::Forward, Phase::Backward, Phase::Free],
                SwitchKind::Lossy => &[Phase::Stuck, Phase::Forward, Phase::Backward],
                SwitchKind::Freewheel => &[Phase::Stuck, Phase::Backward],
                SwitchKind::Backlash => &[Phase::Forward, Phase::Backward, Phase::Free],
            };
            if !allowed.contains(&ph) {
                return Err(AnalysisError::Mode {
                    element: label,
                    reason: format!(
                        "cannot be `{phase}` (its phases: {})",
                        allowed
                            .iter()
                            .map(|p| phase_name(*p))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                });
            }
            let branch = match (info.kind, branch) {
                (_, None) => None,
                (SwitchKind::Lossy, Some("a")) => Some(0),
                (SwitchKind::Lossy, Some("b")) => Some(1),
                (SwitchKind::Backlash, Some(b @ ("0" | "1" | "2")))
                    if ph != Phase::Free && (b != "2" || info.limited) =>
                {
                    b.parse().ok()
                }
                (_, Some(b)) => {
                    return Err(AnalysisError::Mode {
                        element: label,
                        reason: format!(
                            "has no branch `{b}` in phase {phase} (a lossy mesh: a or b, the gear that drives; a backlash in contact: 0 or 1, or 2 with contact: limited)"
                        ),
                    });
                }
            };
            if entries.iter().any(|(k, _, _)| *k == i) {
                return Err(AnalysisError::Mode {
                    element: label,
                    reason: "is given twice".into(),
                });
            }
            entries.push((i, ph, branch));
        }
        Ok(ModeRequest { entries })
    }

    /// Whether no element is fixed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Whether element `i` is fixed.
    pub fn fixes(&self, i: usize) -> bool {
        self.entries.iter().any(|(k, _, _)| *k == i)
    }

    /// Whether every one of `n` elements is fixed.
    pub fn is_complete(&self, n: usize) -> bool {
        (0..n).all(|i| self.fixes(i))
    }

    /// `mode` with the requested phases (and branches) set.
    pub fn apply(&self, mode: &SwitchMode) -> SwitchMode {
        let mut m = *mode;
        for &(i, ph, b) in &self.entries {
            m.set_phase(i, ph);
            m.set_branch(i, b.unwrap_or(0));
        }
        m
    }
}

/// The mode as a map from element name to phase (`{"clutch": "stuck"}`), a lossy mesh's
/// branch as `forward:b` when gear `b` drives, a backlash contact's as `forward:1`.
pub fn mode_map<M: Model<N>, const N: usize>(mode: &SwitchMode) -> BTreeMap<String, String> {
    M::SWITCHES
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let ph = phase_name(mode.phase(i));
            let b = mode.branch(i);
            let text = match s.kind {
                SwitchKind::Lossy if b == 1 && mode.phase(i) != Phase::Free => {
                    format!("{ph}:b")
                }
                SwitchKind::Backlash if b != 0 && mode.phase(i) != Phase::Free => {
                    format!("{ph}:{b}")
                }
                _ => ph.to_string(),
            };
            (s.name.to_string(), text)
        })
        .collect()
}

/// Check that the elements of `which` can be in their phase of `mode` at `(x, u)`: a stuck
/// element's torque within its holding band, a sliding one slipping in its direction.
///
/// Errors: [`AnalysisError::Mode`] naming the element, what it would transmit or how it
/// slips, and by how much it is out.
pub fn check_mode_holds<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
    mode: &SwitchMode,
    which: impl Fn(usize) -> bool,
) -> Result<(), AnalysisError> {
    let n = M::SWITCHES.len();
    let mut v = vec![SwitchValues::default(); n];
    model.switch_values(p, x, u, mode, &mut v);
    for (i, info) in M::SWITCHES.iter().enumerate() {
        if !which(i) {
            continue;
        }
        let sv = &v[i];
        let label = element_label(info.kind, info.name);
        match (info.kind, mode.phase(i)) {
            (SwitchKind::Backlash, _) => {}
            (_, Phase::Stuck) => {
                let tol = 1e-9
                    * sv.lower
                        .abs()
                        .max(sv.upper.abs())
                        .max(sv.force.abs())
                        .max(1.0);
                let (f, lo, hi) = (sv.force, sv.lower, sv.upper);
                if f > hi + tol || f < lo - tol {
                    let by = if f > hi { f - hi } else { lo - f };
                    return Err(AnalysisError::Mode {
                        element: label,
                        reason: format!(
                            "cannot be stuck here: it would transmit {f:.6e} N·m, outside what it holds [{lo:.6e}, {hi:.6e}] N·m by {by:.6e} N·m"
                        ),
                    });
                }
            }
            (_, ph @ (Phase::Forward | Phase::Backward)) => {
                let dir = if ph == Phase::Forward { 1.0 } else { -1.0 };
                let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                if dir * sv.slip < -1e-9 * scale {
                    return Err(AnalysisError::Mode {
                        element: label,
                        reason: format!(
                            "cannot slip {} here: its slip is {:.6e} rad/s",
                            phase_name(ph),
                            sv.slip
                        ),
                    });
                }
            }
            (_, Phase::Free) => {}
        }
    }
    Ok(())
}
