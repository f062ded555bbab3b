//! Switching elements: what a phase means for each kind, the values the mode logic reads
//! (from the numbers the generated code computes per element, `[slip, slip rate, force,
//! kinetic capacity, holding capacity]`), the mode a state suggests, and a mode in words.

use crate::model::{Model, Phase, SwitchKind, SwitchMode, SwitchValues};

/// The branch of a backlash's contact law in contact `dir` (+1 forward, −1 backward) from
/// its spring and damper parts (signed): 0 spring plus damper; 1 clipped (or, `limited`,
/// twice the spring's: its damper exceeds its spring); 2 clipped (`limited`).
pub fn backlash_branch(limited: bool, dir: f64, spring: f64, damper: f64) -> u8 {
    let (s, d) = (dir * spring, dir * damper);
    match (limited, s + d > 0.0) {
        (false, true) => 0,
        (false, false) => 1,
        (true, false) => 2,
        (true, true) if d <= s => 0,
        (true, true) => 1,
    }
}

/// The phase a state suggests without history: sliding in the direction of the slip, stuck
/// at zero slip, free without capacity (a clutch); a freewheel is locked unless overrun.
pub fn natural_phase(kind: SwitchKind, slip: f64, kinetic: f64, holding: f64) -> Phase {
    match kind {
        SwitchKind::Clutch => {
            if holding <= 0.0 && kinetic <= 0.0 {
                Phase::Free
            } else if slip > 0.0 {
                Phase::Forward
            } else if slip < 0.0 {
                Phase::Backward
            } else {
                Phase::Stuck
            }
        }
        SwitchKind::Freewheel => {
            if slip < 0.0 {
                Phase::Backward
            } else {
                Phase::Stuck
            }
        }
        SwitchKind::Backlash => {
            // `holding` is the half gap.
            if slip > holding {
                Phase::Forward
            } else if slip < -holding {
                Phase::Backward
            } else {
                Phase::Free
            }
        }
        SwitchKind::Lossy => {
            if slip > 0.0 {
                Phase::Forward
            } else if slip < 0.0 {
                Phase::Backward
            } else {
                Phase::Stuck
            }
        }
    }
}

/// The [`SwitchValues`] of one element from the generated numbers
/// `[slip, slip rate, force, kinetic, holding, extra]`. A lossy mesh gives
/// `[speed of gear a, its rate, loss torque at a, torque a receives, η_f, η_b]`: stuck, its
/// loss must lie between `(1 − 1/η_b)·T` and `(1 − η_f)·T` (ordered) for the torque `T` gear
/// `a` receives (Modelica's LossyGear: the limits of driving forward and backward).
pub fn switch_values_of(kind: SwitchKind, v: [f64; 6]) -> SwitchValues {
    let [slip, slip_rate, force, kinetic, holding, extra] = v;
    if kind == SwitchKind::Lossy {
        let (t, eta_f, eta_b) = (kinetic, holding, extra);
        let (a, b) = ((1.0 - eta_f) * t, (1.0 - 1.0 / eta_b) * t);
        return SwitchValues {
            slip,
            slip_rate,
            force,
            kinetic: 0.0,
            lower: a.min(b),
            upper: a.max(b),
            engaged: true,
            drive: t,
            half_gap: 0.0,
        };
    }
    if kind == SwitchKind::Backlash {
        // [d, ḋ, contact force, spring part, half gap, damper part].
        return SwitchValues {
            slip,
            slip_rate,
            force,
            kinetic,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            engaged: true,
            drive: extra,
            half_gap: holding,
        };
    }
    let (lower, upper, engaged, half_gap) = match kind {
        SwitchKind::Clutch => (-holding, holding, holding > 0.0, 0.0),
        SwitchKind::Freewheel => (-holding, f64::INFINITY, true, 0.0),
        SwitchKind::Backlash => (f64::NEG_INFINITY, f64::INFINITY, true, holding),
        SwitchKind::Lossy => (f64::NEG_INFINITY, f64::INFINITY, true, 0.0),
    };
    SwitchValues {
        slip,
        slip_rate,
        force,
        kinetic,
        lower,
        upper,
        engaged,
        drive: 0.0,
        half_gap,
    }
}

/// The mode a state suggests without history: every element in its
/// [`natural_phase`] from the values at `x`, branches at 0. A fixed mode to start the mode
/// logic from, or to differentiate a switching model in (its natural `rhs` is not smooth
/// where a slip crosses zero).
pub fn natural_mode<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
) -> SwitchMode {
    let n = M::SWITCHES.len();
    let mut mode = SwitchMode::new(n);
    let mut v = vec![SwitchValues::default(); n];
    model.switch_values(p, x, u, &mode, &mut v);
    for (i, info) in M::SWITCHES.iter().enumerate() {
        let holding = if info.kind == SwitchKind::Backlash {
            v[i].half_gap
        } else {
            v[i].upper.max(0.0)
        };
        mode.set_phase(
            i,
            natural_phase(info.kind, v[i].slip, v[i].kinetic, holding),
        );
    }
    mode
}

/// A mode in words: `clutch stuck, mesh rolling forward (a drives)`.
pub fn describe_mode<M: Model<N>, const N: usize>(mode: &SwitchMode) -> String {
    M::SWITCHES
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let phase = match (s.kind, mode.phase(i)) {
                (SwitchKind::Backlash, Phase::Free) => "in its gap".to_string(),
                (SwitchKind::Backlash, Phase::Forward) => "in contact forward".into(),
                (SwitchKind::Backlash, Phase::Backward) => "in contact backward".into(),
                (SwitchKind::Lossy, Phase::Forward | Phase::Backward) => format!(
                    "rolling {} ({} drives)",
                    if mode.phase(i) == Phase::Forward {
                        "forward"
                    } else {
                        "backward"
                    },
                    if mode.a_drives(i) { "a" } else { "b" }
                ),
                (_, Phase::Forward) => "slipping forward".into(),
                (_, Phase::Backward) => "slipping backward".into(),
                (_, Phase::Stuck) => "stuck".into(),
                (_, Phase::Free) => "free".into(),
            };
            format!("{} {phase}", s.name)
        })
        .collect::<Vec<_>>()
        .join(", ")
}
