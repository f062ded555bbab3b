//! The events of a hybrid run: a change of one switching element's phase, and its kind.

#[cfg(doc)]
use crate::model::Model;
use crate::model::{Phase, SwitchKind};

/// What happened at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// A sliding element's slip reached zero and it stuck (a clutch or freewheel locked).
    Lock,
    /// A stuck element's torque reached its capacity and it started to slide.
    Breakaway,
    /// The slip reversed through zero without sticking.
    Reverse,
    /// A clutch got capacity (its pressure rose above zero).
    Engage,
    /// A clutch lost all capacity.
    Disengage,
    /// A backlash closed its gap.
    Contact,
    /// A backlash opened its gap.
    Release,
    /// The power flow through a lossy mesh reversed.
    PowerReversal,
}

impl EventKind {
    /// The name used in JSON and listings.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Lock => "lock",
            EventKind::Breakaway => "breakaway",
            EventKind::Reverse => "reverse",
            EventKind::Engage => "engage",
            EventKind::Disengage => "disengage",
            EventKind::Contact => "contact",
            EventKind::Release => "release",
            EventKind::PowerReversal => "power_reversal",
        }
    }

    /// The kind of a phase change of an element of `kind`.
    pub fn of(kind: SwitchKind, from: Phase, to: Phase) -> EventKind {
        use Phase::*;
        match (kind, from, to) {
            (SwitchKind::Backlash, Free, _) => EventKind::Contact,
            (SwitchKind::Backlash, _, Free) => EventKind::Release,
            (_, Free, _) => EventKind::Engage,
            (_, _, Free) => EventKind::Disengage,
            (_, Forward | Backward, Stuck) => EventKind::Lock,
            (_, Stuck, _) => EventKind::Breakaway,
            (SwitchKind::Lossy, a, b) if a == b => EventKind::PowerReversal,
            _ => EventKind::Reverse,
        }
    }
}

/// A change of one element's phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When.
    pub t: f64,
    /// The element (index into [`Model::SWITCHES`]).
    pub element: usize,
    /// Its name.
    pub name: &'static str,
    /// What happened.
    pub kind: EventKind,
    /// Phase before.
    pub from: Phase,
    /// Phase after.
    pub to: Phase,
    /// A lossy mesh's driving side before and after (`Some(true)`: gear `a` drives); `None`
    /// for the other kinds.
    pub a_drives: Option<(bool, bool)>,
}

impl Event {
    /// `forward (a drives) → forward (b drives)`, `slipping → stuck`: the change in words.
    pub fn change(&self, kind: SwitchKind) -> String {
        let word = |p: Phase, drives: Option<bool>| {
            let base = match (kind, p) {
                (SwitchKind::Backlash, Phase::Free) => "in gap",
                (SwitchKind::Backlash, _) | (SwitchKind::Lossy, _) => match p {
                    Phase::Forward => "forward",
                    Phase::Backward => "backward",
                    Phase::Stuck => "stuck",
                    Phase::Free => "free",
                },
                (_, Phase::Forward) => "slipping forward",
                (_, Phase::Backward) => "slipping backward",
                (_, Phase::Stuck) => "stuck",
                (_, Phase::Free) => "free",
            };
            let base = if kind == SwitchKind::Backlash && p != Phase::Free {
                format!("contact {base}")
            } else {
                base.to_string()
            };
            match drives {
                Some(a) if p != Phase::Stuck => {
                    format!("{base} ({} drives)", if a { "a" } else { "b" })
                }
                _ => base,
            }
        };
        format!(
            "{} → {}",
            word(self.from, self.a_drives.map(|d| d.0)),
            word(self.to, self.a_drives.map(|d| d.1))
        )
    }
}
