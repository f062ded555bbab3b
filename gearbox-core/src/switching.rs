//! Switching elements: what a phase means for each kind, and the values the mode logic
//! reads, from the numbers the generated code computes per element,
//! `[slip, slip rate, force, kinetic capacity, holding capacity]`.

use crate::model::{Phase, SwitchKind, SwitchValues};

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
/// `[slip, slip rate, force, kinetic, holding]`.
pub fn switch_values_of(kind: SwitchKind, v: [f64; 5]) -> SwitchValues {
    let [slip, slip_rate, force, kinetic, holding] = v;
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
