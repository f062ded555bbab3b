//! The mode of the switching elements: which elements are stuck, which slide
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

use crate::model::{MAX_SWITCHES, Model, Phase, SwitchInfo, SwitchKind, SwitchMode, SwitchValues};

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
/// play): in contact forward `[d − h, piece]`, backward `[−h − d, piece]` (the piece of the
/// contact law keeps its sign conditions), in the gap `[h − d, h + d]`;
/// a lossy mesh rolling forward `[slip, ±T]` (the torque gear a receives keeps the sign that
/// says which side drives), backward `[−slip, ∓T]`, stuck as a clutch.
pub fn guards(info: &SwitchInfo, phase: Phase, branch: u8, v: &SwitchValues) -> [f64; 2] {
    let inf = f64::INFINITY;
    let kind = info.kind;
    // Lossy mesh rolling: the slip keeps its sign, and so does the power flow.
    let drive = |dir: f64| {
        if branch == 0 {
            v.drive * dir
        } else {
            -v.drive * dir
        }
    };
    // Backlash in contact: the piece of its contact law keeps its conditions (spring part
    // `s`, damper part `d`, along the contact's direction).
    let piece = |dir: f64| {
        let (s, d) = (dir * v.kinetic, dir * v.drive);
        match (info.limited, branch) {
            (false, 0) => s + d,
            (false, _) => -(s + d),
            (true, 0) => (s + d).min(s - d),
            (true, 1) => (s + d).min(d - s),
            (true, _) => -(s + d),
        }
    };
    match (kind, phase) {
        (SwitchKind::Clutch, Phase::Forward) => [v.slip, v.upper],
        (SwitchKind::Clutch, Phase::Backward) => [-v.slip, v.upper],
        (SwitchKind::Clutch, Phase::Stuck) => [v.upper - v.force, v.force - v.lower],
        (SwitchKind::Clutch, Phase::Free) => [-v.upper, inf],
        (SwitchKind::Freewheel, Phase::Backward) => [-v.slip, inf],
        (SwitchKind::Freewheel, _) => [v.force - v.lower, inf],
        (SwitchKind::Backlash, Phase::Forward) => [v.slip - v.half_gap, piece(1.0)],
        (SwitchKind::Backlash, Phase::Backward) => [-v.half_gap - v.slip, piece(-1.0)],
        (SwitchKind::Backlash, _) => [v.half_gap - v.slip, v.half_gap + v.slip],
        (SwitchKind::Lossy, Phase::Forward) => [v.slip, drive(1.0)],
        (SwitchKind::Lossy, Phase::Backward) => [-v.slip, drive(-1.0)],
        (SwitchKind::Lossy, _) => [v.upper - v.force, v.force - v.lower],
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

/// A candidate: a phase and, for a lossy mesh, whether gear `a` drives.
type Candidate = (Phase, bool);

/// The candidate phases of one element, most preferred first (`holder`: another element
/// was stuck).
fn candidates(
    kind: SwitchKind,
    v: &SwitchValues,
    previous: Candidate,
    exit: Option<usize>,
    zero: f64,
    holder: bool,
) -> Vec<Candidate> {
    use Phase::*;
    let keep = previous.1;
    let plain = |p: Vec<Phase>| -> Vec<Candidate> { p.into_iter().map(|p| (p, keep)).collect() };
    let mut c: Vec<Candidate> = match kind {
        SwitchKind::Clutch if !v.engaged => plain(vec![Free]),
        SwitchKind::Clutch if v.slip > zero => plain(vec![Forward]),
        SwitchKind::Clutch if v.slip < -zero => plain(vec![Backward]),
        SwitchKind::Clutch => plain(vec![Stuck, Forward, Backward]),
        SwitchKind::Freewheel if v.slip < -zero => plain(vec![Backward]),
        SwitchKind::Freewheel => plain(vec![Stuck, Backward]),
        SwitchKind::Backlash => {
            let h = v.half_gap;
            let d = v.slip;
            plain(match (exit, previous.0) {
                (Some(0), Free) => vec![Forward],
                (Some(1), Free) => vec![Backward],
                // A kink of the contact law: the same contact on another piece.
                (Some(1), Forward | Backward) => vec![previous.0],
                (Some(_), _) => vec![Free],
                _ if d > h + zero => vec![Forward],
                _ if d < -h - zero => vec![Backward],
                _ if d.abs() < h - zero => vec![Free],
                // At the edge of the gap: the direction of motion decides.
                _ if d > 0.0 && v.slip_rate > 0.0 => vec![Forward],
                _ if d < 0.0 && v.slip_rate < 0.0 => vec![Backward],
                _ => vec![Free],
            })
        }
        SwitchKind::Lossy if v.slip > zero => vec![(Forward, keep), (Forward, !keep)],
        SwitchKind::Lossy if v.slip < -zero => vec![(Backward, keep), (Backward, !keep)],
        SwitchKind::Lossy => vec![
            (Stuck, keep),
            (Forward, true),
            (Forward, false),
            (Backward, true),
            (Backward, false),
        ],
    };
    // A held element (see `held`) whose slip crossed zero only drifted by rounding: it may
    // stay as it is.
    let drifted =
        exit == Some(0) && matches!(previous.0, Forward | Backward) && holder && held(v, zero);
    // A slip that crossed zero by no more than rounding while it accelerates away in its
    // direction did not reverse: a breakaway where the kinetic torque equals the holding
    // one starts with zero slip acceleration, so the slip grows from zero only as fast as
    // the excess torque, and a solver's interpolant may dip below zero by its error.
    let dir = match previous.0 {
        Forward => 1.0,
        Backward => -1.0,
        _ => 0.0,
    };
    let receding = exit == Some(0) && dir != 0.0 && v.slip.abs() <= zero && v.slip_rate * dir > 0.0;
    if let Some(slot) = exit
        && kind != SwitchKind::Backlash
        && !drifted
        && !receding
    {
        // The phase whose guard fired is left; a stuck element breaks away in the direction
        // of the limit it reached.
        // A locked freewheel's one guard is its lower limit (slot 1 of a clutch's pair).
        let slot = if kind == SwitchKind::Freewheel && previous.0 == Stuck {
            1
        } else {
            slot
        };
        let leave = |x: &Candidate| match (previous.0, slot) {
            (Stuck, 0) => x.0 == Stuck || x.0 == Backward,
            (Stuck, _) => x.0 == Stuck || x.0 == Forward,
            (Forward | Backward, 0) => x.0 == previous.0,
            // A lossy mesh's power flow reversed: the other side drives now.
            (Forward | Backward, _) if kind == SwitchKind::Lossy => *x == previous,
            _ => false,
        };
        if c.iter().any(|x| !leave(x)) {
            c.retain(|x| !leave(x));
        }
    }
    // The previous choice first, if it is still a candidate.
    if let Some(i) = c.iter().position(|x| *x == previous) {
        c[..=i].rotate_right(1);
    }
    c
}

/// Whether an element is consistent in its phase (for elements that were undecided).
///
/// `holder`: another element of the mode is stuck, so this one may be [`held`].
fn consistent(
    kind: SwitchKind,
    choice: Candidate,
    v: &SwitchValues,
    zero: f64,
    tol: f64,
    holder: bool,
) -> bool {
    let held = holder && held(v, zero);
    let (phase, a_drives) = choice;
    let dir = match phase {
        Phase::Forward => 1.0,
        Phase::Backward => -1.0,
        _ => 0.0,
    };
    if kind == SwitchKind::Lossy && dir != 0.0 {
        // The side that drives is the one whose torque pushes along the motion (a torque of
        // rounding size is either).
        let slack = tol * v.drive.abs().max(v.force.abs()).max(1.0);
        let drive_ok = if a_drives {
            v.drive * dir >= -slack
        } else {
            v.drive * dir <= slack
        };
        let moving_ok = v.slip.abs() > zero || v.slip_rate * dir > 0.0 || held;
        return drive_ok && moving_ok;
    }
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
        // Sliding with a clear slip is consistent whatever its rate (an element that
        // engages while slipping, say, or whose guard fired at a breakpoint); from zero
        // slip it must accelerate away in that direction, or be held there.
        Phase::Forward => v.slip > zero || (v.slip >= -zero && (v.slip_rate > 0.0 || held)),
        Phase::Backward => v.slip < -zero || (v.slip <= zero && (v.slip_rate < 0.0 || held)),
        Phase::Free => true,
    }
}

/// An element in a sliding phase at zero slip whose slip rate is of rounding size, while
/// another element is stuck, is held at zero by stuck elements on the same motion (a brake on a shaft that a
/// self-locked gear holds, two brakes on one body). Their rows are dependent, so the split
/// of the holding torque between them is not unique, and the constrained solve gives all
/// of it to one of them; this element then transmits its kinetic torque, the limit of its
/// band, and the others hold the rest: a consistent split whenever their bands allow it
/// (Modelica's friction elements take the same one, MSL LossyGearDemo2).
fn held(v: &SwitchValues, zero: f64) -> bool {
    v.slip.abs() <= zero && v.slip_rate.abs() <= zero
}

/// The mode at `(x, u)` (time `t`, for messages), given the mode before and the element
/// whose guard fired, if any.
#[allow(clippy::too_many_arguments)] // the state, inputs and history the decision reads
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
    let cands: Vec<Vec<Candidate>> = (0..n)
        .map(|i| {
            let e = exit.filter(|e| e.element == i).map(|e| e.slot);
            let prev = (previous.phase(i), previous.a_drives(i));
            // A backlash's branch follows from its state (below), not from a choice.
            let holder = (0..n).any(|j| j != i && previous.phase(j) == Phase::Stuck);
            candidates(M::SWITCHES[i].kind, &v0[i], prev, e, zero, holder)
        })
        .collect();
    let undecided: Vec<usize> = (0..n).filter(|&i| cands[i].len() > 1).collect();
    let set = |mode: &mut SwitchMode, i: usize, c: Candidate| {
        mode.set_phase(i, c.0);
        mode.set_a_drives(i, c.1);
    };
    let mut base = *previous;
    for (i, c) in cands.iter().enumerate() {
        set(&mut base, i, c[0]);
    }
    let check = |mode: &SwitchMode| -> bool {
        let v = values(model, p, x, u, mode);
        undecided
            .iter()
            .chain(exit.iter().map(|e| &e.element))
            .all(|&i| {
                let choice = (mode.phase(i), mode.a_drives(i));
                let holder = (0..n).any(|j| j != i && mode.phase(j) == Phase::Stuck);
                consistent(
                    M::SWITCHES[i].kind,
                    choice,
                    &v[i],
                    zero,
                    opts.force_tol,
                    holder,
                )
            })
    };
    if undecided.is_empty() {
        return Ok(with_backlash_branches(model, p, x, u, base));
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
                set(&mut mode, i, cands[i][r % sizes[j]]);
                r /= sizes[j];
            }
            if check(&mode) {
                return Ok(with_backlash_branches(model, p, x, u, mode));
            }
        }
    } else {
        // Active set: start from the preferred phases, free the worst violation each time.
        let mut mode = base;
        for _ in 0..4 * undecided.len() + 4 {
            if check(&mode) {
                return Ok(with_backlash_branches(model, p, x, u, mode));
            }
            let v = values(model, p, x, u, &mode);
            let worst = undecided
                .iter()
                .copied()
                .filter(|&i| {
                    let choice = (mode.phase(i), mode.a_drives(i));
                    let holder = (0..n).any(|j| j != i && mode.phase(j) == Phase::Stuck);
                    !consistent(
                        M::SWITCHES[i].kind,
                        choice,
                        &v[i],
                        zero,
                        opts.force_tol,
                        holder,
                    )
                })
                .max_by(|&a, &b| violation(&v[a]).total_cmp(&violation(&v[b])));
            let Some(i) = worst else { break };
            let next = match mode.phase(i) {
                Phase::Stuck if v[i].force > v[i].upper => Phase::Forward,
                Phase::Stuck => Phase::Backward,
                _ => Phase::Stuck,
            };
            let Some(&choice) = cands[i].iter().find(|c| c.0 == next) else {
                break;
            };
            set(&mut mode, i, choice);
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

/// The mode with every backlash in contact on the piece of its law its state gives.
fn with_backlash_branches<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
    mut mode: SwitchMode,
) -> SwitchMode {
    if !M::SWITCHES.iter().any(|s| s.kind == SwitchKind::Backlash) {
        return mode;
    }
    let v = values(model, p, x, u, &mode);
    for (i, info) in M::SWITCHES.iter().enumerate() {
        if info.kind != SwitchKind::Backlash {
            continue;
        }
        let dir = match mode.phase(i) {
            Phase::Forward => 1.0,
            Phase::Backward => -1.0,
            _ => {
                mode.set_branch(i, 0);
                continue;
            }
        };
        let b = super::switching::backlash_branch(info.limited, dir, v[i].kinetic, v[i].drive);
        mode.set_branch(i, b);
    }
    mode
}

/// How far a stuck element's torque is outside its band.
fn violation(v: &SwitchValues) -> f64 {
    (v.force - v.upper).max(v.lower - v.force).max(0.0)
}
