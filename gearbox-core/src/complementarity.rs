//! The mode of the switching elements (DESIGN §9.3): which elements are stuck, which slide
//! and which way, decided together, and the guards that end a mode.
//!
//! A clutch at zero slip may stay stuck (its constraint torque inside the static band), or
//! start to slide either way (the slip then accelerating away from zero under the kinetic
//! torque); several such elements are coupled through the train, so the choice is a small
//! linear complementarity problem (Pfeiffer & Glocker, *Multibody Dynamics with Unilateral
//! Contacts*, 1996). It is solved by enumeration: every combination of the undecided
//! elements' candidate phases, fewest changes first, is tried with the model's own
//! dynamics in that mode ([`Model::switch_values`]), and the first consistent one is the
//! mode. Elements sliding with a clear slip keep their direction; one whose guard fired
//! leaves the phase it was in. Enumeration is exact and cannot cycle (Modelica's event
//! iteration can: MSL #1121, #1741); above [`ModeOptions::max_enumerated`] undecided
//! elements an active-set iteration takes over.

use thiserror::Error;

use crate::model::{MAX_SWITCHES, Model, Phase, SwitchKind, SwitchMode, SwitchValues};

/// Options of the mode decision. [`Default`] is what the simulation uses.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeOptions {
    /// A slip speed of at most `slip_tol · (1 + max |state|)` counts as zero (an event cuts
    /// a step where a slip crosses zero to about `1e-12` relative in time, so the slip left
    /// there is of rounding size). Default `1e-9`.
    pub slip_tol: f64,
    /// A stuck element's torque may exceed its band by this fraction of the band's size
    /// (with an absolute floor of the same size in N·m). Default `1e-9`.
    pub force_tol: f64,
    /// Most undecided elements enumerated (3ⁿ combinations); above, an active-set
    /// iteration. Default `8`.
    pub max_enumerated: usize,
}

impl Default for ModeOptions {
    fn default() -> Self {
        ModeOptions {
            slip_tol: 1e-9,
            force_tol: 1e-9,
            max_enumerated: 8,
        }
    }
}

/// No phase combination is consistent.
#[derive(Clone, Debug, Error, PartialEq)]
#[error(
    "no consistent mode of the switching elements at t = {t:e} ({elements}): every combination of stuck and sliding was tried"
)]
pub struct ModeError {
    /// Time of the decision.
    pub t: f64,
    /// The undecided elements, by name.
    pub elements: String,
}

/// An element forced out of its phase: its guard `slot` (0 or 1, see [`guards`]) fired.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Exit {
    /// The element, in [`Model::SWITCHES`] order.
    pub element: usize,
    /// The guard that fired.
    pub slot: usize,
}

/// Two guard slots per element: the mode lasts while every guard is `≥ 0`; an unused slot
/// is `+∞`. For a clutch: sliding forward `[slip, holding]`, backward `[−slip, holding]`,
/// stuck `[upper − torque, torque − lower]`, free `[−holding, ∞]`; a freewheel: overrunning
/// `[−slip, ∞]`, locked `[torque − lower, ∞]`; a backlash (slip = deflection d, h half the
/// play): in contact forward `[d − h, ∞]`, backward `[−h − d, ∞]`, in the gap `[h − d, h + d]`.
pub fn guards(kind: SwitchKind, phase: Phase, v: &SwitchValues) -> [f64; 2] {
    let inf = f64::INFINITY;
    match (kind, phase) {
        (SwitchKind::Clutch, Phase::Forward) => [v.slip, v.upper],
        (SwitchKind::Clutch, Phase::Backward) => [-v.slip, v.upper],
        (SwitchKind::Clutch, Phase::Stuck) => [v.upper - v.force, v.force - v.lower],
        (SwitchKind::Clutch, Phase::Free) => [-v.upper, inf],
        (SwitchKind::Freewheel, Phase::Backward) => [-v.slip, inf],
        (SwitchKind::Freewheel, _) => [v.force - v.lower, inf],
        (SwitchKind::Backlash, Phase::Forward) => [v.slip - v.half_gap, inf],
        (SwitchKind::Backlash, Phase::Backward) => [-v.half_gap - v.slip, inf],
        (SwitchKind::Backlash, _) => [v.half_gap - v.slip, v.half_gap + v.slip],
        (SwitchKind::Lossy, _) => [inf, inf],
    }
}

/// Every element's switch values in `mode`.
fn values<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
    mode: &SwitchMode,
) -> Vec<SwitchValues> {
    let mut out = vec![SwitchValues::default(); M::SWITCHES.len()];
    model.switch_values(p, x, u, mode, &mut out);
    out
}

/// The candidate phases of one element, most preferred first.
fn candidates(
    kind: SwitchKind,
    v: &SwitchValues,
    previous: Phase,
    exit: Option<usize>,
    zero: f64,
) -> Vec<Phase> {
    use Phase::*;
    let mut c: Vec<Phase> = match kind {
        SwitchKind::Clutch if !v.engaged => vec![Free],
        SwitchKind::Clutch if v.slip > zero => vec![Forward],
        SwitchKind::Clutch if v.slip < -zero => vec![Backward],
        SwitchKind::Clutch => vec![Stuck, Forward, Backward],
        SwitchKind::Freewheel if v.slip < -zero => vec![Backward],
        SwitchKind::Freewheel => vec![Stuck, Backward],
        SwitchKind::Backlash => {
            let h = v.half_gap;
            let d = v.slip;
            match (exit, previous) {
                (Some(0), Free) => vec![Forward],
                (Some(1), Free) => vec![Backward],
                (Some(_), _) => vec![Free],
                _ if d > h + zero => vec![Forward],
                _ if d < -h - zero => vec![Backward],
                _ if d.abs() < h - zero => vec![Free],
                // At the edge of the gap: the direction of motion decides.
                _ if d > 0.0 && v.slip_rate > 0.0 => vec![Forward],
                _ if d < 0.0 && v.slip_rate < 0.0 => vec![Backward],
                _ => vec![Free],
            }
        }
        SwitchKind::Lossy => vec![previous],
    };
    if let Some(slot) = exit {
        // The phase whose guard fired is left; a stuck clutch breaks away in the direction
        // of the limit it reached.
        let leave = match (previous, slot) {
            (Stuck, 0) if kind == SwitchKind::Clutch => vec![Stuck, Backward],
            (Stuck, 1) if kind == SwitchKind::Clutch => vec![Stuck, Forward],
            (Stuck, _) => vec![Stuck],
            (Forward | Backward, 0) => vec![previous],
            _ => Vec::new(),
        };
        if c.len() > 1 {
            c.retain(|p| !leave.contains(p));
        }
    }
    // The previous phase first, if it is still a candidate.
    if let Some(i) = c.iter().position(|p| *p == previous) {
        c[..=i].rotate_right(1);
    }
    c
}

/// Whether element `i` is consistent in its phase (for elements that were undecided).
fn consistent(phase: Phase, v: &SwitchValues, tol: f64) -> bool {
    match phase {
        Phase::Stuck => {
            let band = if v.upper.is_finite() && v.lower.is_finite() {
                v.upper - v.lower
            } else {
                v.force.abs()
            };
            let slack = tol * band.abs().max(1.0);
            v.force >= v.lower - slack && v.force <= v.upper + slack
        }
        Phase::Forward => v.slip_rate > 0.0,
        Phase::Backward => v.slip_rate < 0.0,
        Phase::Free => true,
    }
}

/// The mode at `(x, u)` (time `t`, for messages), given the mode before and the element
/// whose guard fired, if any.
pub fn decide<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
    t: f64,
    previous: &SwitchMode,
    exit: Option<Exit>,
    opts: &ModeOptions,
) -> Result<SwitchMode, ModeError> {
    let n = M::SWITCHES.len().min(MAX_SWITCHES);
    if n == 0 {
        return Ok(*previous);
    }
    let scale = 1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let zero = opts.slip_tol * scale;
    let v0 = values(model, p, x, u, previous);
    let cands: Vec<Vec<Phase>> = (0..n)
        .map(|i| {
            let e = exit.filter(|e| e.element == i).map(|e| e.slot);
            candidates(M::SWITCHES[i].kind, &v0[i], previous.phase(i), e, zero)
        })
        .collect();
    let undecided: Vec<usize> = (0..n).filter(|&i| cands[i].len() > 1).collect();
    let mut base = *previous;
    for i in 0..n {
        base.set_phase(i, cands[i][0]);
    }
    let check = |mode: &SwitchMode| -> bool {
        let v = values(model, p, x, u, mode);
        undecided
            .iter()
            .chain(exit.iter().map(|e| &e.element))
            .all(|&i| consistent(mode.phase(i), &v[i], opts.force_tol))
    };
    if undecided.is_empty() {
        return Ok(base);
    }
    if undecided.len() <= opts.max_enumerated {
        // Every combination, fewest departures from the preferred phases first.
        let sizes: Vec<usize> = undecided.iter().map(|&i| cands[i].len()).collect();
        let total: usize = sizes.iter().product();
        let mut combos: Vec<(usize, usize)> = (0..total)
            .map(|k| {
                let (mut r, mut cost) = (k, 0);
                for s in &sizes {
                    cost += r % s;
                    r /= s;
                }
                (cost, k)
            })
            .collect();
        combos.sort();
        for (_, k) in combos {
            let mut mode = base;
            let mut r = k;
            for (j, &i) in undecided.iter().enumerate() {
                mode.set_phase(i, cands[i][r % sizes[j]]);
                r /= sizes[j];
            }
            if check(&mode) {
                return Ok(mode);
            }
        }
    } else {
        // Active set: start from the preferred phases, free the worst violation each time.
        let mut mode = base;
        for _ in 0..4 * undecided.len() + 4 {
            if check(&mode) {
                return Ok(mode);
            }
            let v = values(model, p, x, u, &mode);
            let worst = undecided
                .iter()
                .copied()
                .filter(|&i| !consistent(mode.phase(i), &v[i], opts.force_tol))
                .max_by(|&a, &b| violation(&v[a]).total_cmp(&violation(&v[b])));
            let Some(i) = worst else { break };
            let next = match mode.phase(i) {
                Phase::Stuck if v[i].force > v[i].upper => Phase::Forward,
                Phase::Stuck => Phase::Backward,
                _ => Phase::Stuck,
            };
            if !cands[i].contains(&next) {
                break;
            }
            mode.set_phase(i, next);
        }
    }
    Err(ModeError {
        t,
        elements: undecided
            .iter()
            .map(|&i| M::SWITCHES[i].name)
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// How far a stuck element's torque is outside its band.
fn violation(v: &SwitchValues) -> f64 {
    (v.force - v.upper).max(v.lower - v.force).max(0.0)
}
