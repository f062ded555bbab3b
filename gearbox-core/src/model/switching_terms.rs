//! The switching torques in words: where each clutch, brake, freewheel, lossy mesh and
//! backlash acts on the state equations, and what its torque is in a mode. The state
//! equations the generated code prints are those of the smooth elements; a switching
//! element adds its torque `T` along its slip `g·x` (on every speed equation with
//! `−gᵢ·T` in the generalized forces), and in a mode `T` is the constraint torque of a stuck
//! element (its slip held at zero), the kinetic capacity against a sliding one's slip, or 0.

use super::stuck_constraints::stuck_rows;
use super::switches::{Phase, SwitchKind, SwitchMode};
use super::variant::Model;

/// One switching element's part of the equations.
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchingTerm {
    /// The element's name.
    pub element: &'static str,
    /// Its slip over the state symbols (`q1 - q2`).
    pub slip: String,
    /// The generalized forces its torque enters, `(symbol, coefficient)`: `−gᵢ`.
    pub acts_on: Vec<(String, f64)>,
    /// In the mode: what its torque is, or the constraint it imposes.
    pub in_mode: String,
}

fn symbol(i: usize) -> String {
    format!("q{}", i + 1)
}

fn row_text(row: &[f64]) -> String {
    let mut out = String::new();
    for (i, &c) in row.iter().enumerate() {
        if c == 0.0 {
            continue;
        }
        let sign = if c < 0.0 { "-" } else { "+" };
        let mag = c.abs();
        let term = if (mag - 1.0).abs() < 1e-15 {
            symbol(i)
        } else {
            format!("{mag}*{}", symbol(i))
        };
        if out.is_empty() {
            out = if c < 0.0 { format!("-{term}") } else { term };
        } else {
            out.push_str(&format!(" {sign} {term}"));
        }
    }
    if out.is_empty() { "0".into() } else { out }
}

/// The switching terms of `model` in `mode` at parameters `p` and inputs `u`.
pub fn switching_terms<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Vec<SwitchingTerm> {
    let n = M::SWITCHES.len();
    // Every element's slip row, from a mode in which each is stuck (slips are linear).
    let mut all = SwitchMode::new(n);
    for i in 0..n {
        all.set_phase(i, Phase::Stuck);
    }
    let rows = stuck_rows(model, p, u, &all);
    M::SWITCHES
        .iter()
        .zip(rows)
        .enumerate()
        .map(|(i, (info, row))| {
            let slip = row_text(&row);
            let name = info.name;
            let t = format!("torque({name})");
            let in_mode = match (info.kind, mode.phase(i)) {
                (SwitchKind::Backlash, Phase::Free) => {
                    format!("in its gap: {t} = 0")
                }
                (SwitchKind::Backlash, ph) => format!(
                    "in contact {}: {t} = its contact law beyond the half gap",
                    if ph == Phase::Forward { "forward" } else { "backward" }
                ),
                (_, Phase::Stuck) => format!(
                    "stuck: constraint {slip} = 0 (its slip held at zero; one speed eliminated); {t} = λ, the constraint torque, solved with the block equations, while it stays within what the element holds (its static capacity)"
                ),
                (SwitchKind::Lossy, ph) => format!(
                    "rolling {}: {t} = the loss torque of the driving gear's efficiency",
                    if ph == Phase::Forward { "forward" } else { "backward" }
                ),
                (_, Phase::Forward) => {
                    format!("slipping forward ({slip} > 0): {t} = +its kinetic capacity")
                }
                (_, Phase::Backward) if info.kind == SwitchKind::Freewheel => {
                    format!("overrunning ({slip} < 0): {t} = 0")
                }
                (_, Phase::Backward) => {
                    format!("slipping backward ({slip} < 0): {t} = −its kinetic capacity")
                }
                (_, Phase::Free) => format!("free: {t} = 0"),
            };
            SwitchingTerm {
                element: name,
                acts_on: row
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c != 0.0)
                    .map(|(j, c)| (symbol(j), -c))
                    .collect(),
                slip,
                in_mode,
            }
        })
        .collect()
}
