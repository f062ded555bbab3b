//! A simulated run as a table in Modelica's conventions, sampled where the reference is.

use std::collections::HashMap;

use crate::tube::Table;
use crate::{EventKind, Model, Phase, SwitchMode, Trajectory};

use super::ConformanceError;

/// What one column of an example's table holds, in the train's own names.
///
/// Terms are `(coefficient, quantity)` with a quantity as [`Model::quantities`] names it
/// (`speed(BODY)`, `deflection(ELEMENT)`) or a state name. Modelica's two-flange
/// quantities are `flange_b − flange_a`; a gear train's shaft deflection is `θA − θB` and a
/// clutch's slip `speed(A) − speed(B)`, so a column may take them with coefficient −1.
#[derive(Clone, Copy, Debug)]
pub enum Column {
    /// `Σ c·q` at the sample time.
    Linear(&'static [(f64, &'static str)]),
    /// `start + ∫ Σ c·q dt` from the run's start: an absolute angle from the speeds.
    Angle(&'static [(f64, &'static str)], f64),
    /// A switching element's Modelica mode: `+1` forward, `−1` backward, `0` stuck, `2`
    /// free, with `sign = −1` when the element's slip is the negative of Modelica's `w_rel`
    /// (then forward and backward trade places).
    Mode {
        /// The element's name in the train.
        element: &'static str,
        /// `+1` or `−1`, see above.
        sign: f64,
    },
    /// The mode of several elements on one motion that together are one Modelica
    /// component (LossyGearDemo3's gear: a lossy mesh and two brakes): stuck (0) while any
    /// of them is stuck, else the first's [`Column::Mode`].
    GroupMode {
        /// The elements' names in the train, the first giving the direction.
        elements: &'static [&'static str],
        /// As for [`Column::Mode`].
        sign: f64,
    },
    /// Modelica's `startForward` (`forward`) or `startBackward`: 1 on the row just after
    /// a breakaway of the element in that direction of `w_rel`, 0 everywhere else.
    Start {
        /// The element's name in the train.
        element: &'static str,
        /// `startForward` if true, else `startBackward`.
        forward: bool,
        /// As for [`Column::Mode`].
        sign: f64,
    },
}

impl Column {
    /// [`Column::Mode`] of `element`.
    pub const fn mode(element: &'static str, sign: f64) -> Column {
        Column::Mode { element, sign }
    }

    /// [`Column::Start`] of `element`.
    pub const fn start(element: &'static str, forward: bool, sign: f64) -> Column {
        Column::Start {
            element,
            forward,
            sign,
        }
    }
}

/// Which side of an instant a row shows: a time that is an event (ours or the
/// reference's) has two rows, the state and mode just before and just after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Side {
    /// The limit from the left (the mode that ends here).
    Before,
    /// The limit from the right (the mode that starts here).
    After,
}

/// The rows to sample: every reference time (a time stamp repeated there gives a
/// `Before` and an `After` row, a single one an `After` row) and a `Before` and an
/// `After` row at each of our `events`, merged in time order without repeating a row.
pub fn sample_rows(reference: &[f64], events: &[f64]) -> Vec<(f64, Side)> {
    let mut rows: Vec<(f64, Side)> = Vec::with_capacity(reference.len() + 2 * events.len());
    for (k, &t) in reference.iter().enumerate() {
        let repeated = reference.get(k + 1) == Some(&t) || (k > 0 && reference[k - 1] == t);
        if repeated {
            rows.push((t, Side::Before));
        }
        rows.push((t, Side::After));
    }
    for &t in events {
        rows.push((t, Side::Before));
        rows.push((t, Side::After));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    rows.dedup();
    rows
}

/// The state and mode of `traj` at `t` from the `side` given (`None` outside the run).
fn locate<const N: usize>(
    traj: &Trajectory<N>,
    t: f64,
    side: Side,
) -> Option<(nalgebra::SVector<f64, N>, SwitchMode)> {
    let holds = |s: &&crate::hybrid::Segment<N>| s.t0 <= t && t <= s.t1 && !s.dense.is_empty();
    let seg = match side {
        Side::Before => traj.segments.iter().find(holds),
        Side::After => traj.segments.iter().rev().find(holds),
    }?;
    Some((seg.dense.eval(t)?, seg.mode))
}

/// Modelica's mode number of a phase, forward being `sign`.
fn mode_number(phase: Phase, sign: f64) -> f64 {
    match phase {
        Phase::Forward => sign,
        Phase::Backward => -sign,
        Phase::Stuck => 0.0,
        Phase::Free => 2.0,
    }
}

/// `traj` of `model` as a table with `columns`, named as given after `time`, sampled at
/// [`sample_rows`]`(times, our event times)`.
///
/// # Errors
/// [`ConformanceError::Column`] for a quantity or element the model does not have, or a
/// row outside the run.
pub fn tabulate<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    traj: &Trajectory<N>,
    times: &[f64],
    columns: &[(&str, Column)],
) -> Result<Table, ConformanceError> {
    let mut event_times: Vec<f64> = traj.events.iter().map(|e| e.t).collect();
    event_times.dedup();
    let rows = sample_rows(times, &event_times);
    let row_times: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let quantities: HashMap<&str, Vec<(usize, f64)>> = model
        .quantities(p)
        .into_iter()
        .chain(
            M::STATES
                .iter()
                .enumerate()
                .map(|(i, s)| (*s, vec![(i, 1.0)])),
        )
        .collect();
    let fail = |column: &str, what: String| ConformanceError::Column {
        column: column.to_string(),
        what,
    };
    // Each column as a row over the states (linear and angle columns).
    let combine = |column: &str, terms: &[(f64, &str)]| -> Result<[f64; N], ConformanceError> {
        let mut c = [0.0; N];
        for (k, q) in terms {
            let row = quantities.get(q).ok_or_else(|| {
                fail(
                    column,
                    format!("`{q}` is not a quantity of {} / {}", M::TRAIN, M::VARIANT),
                )
            })?;
            for (i, v) in row {
                c[*i] += k * v;
            }
        }
        Ok(c)
    };
    let element = |column: &str, name: &str| {
        M::SWITCHES
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| {
                fail(
                    column,
                    format!("`{name}` is not a switching element of {}", M::TRAIN),
                )
            })
    };
    let samples = rows
        .iter()
        .map(|&(t, side)| {
            locate(traj, t, side).ok_or_else(|| fail("time", format!("t = {t} is outside the run")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut integrals: HashMap<usize, Vec<f64>> = HashMap::new();
    let mut names = vec!["time".to_string()];
    let mut out = vec![row_times.clone()];
    for &(name, column) in columns {
        names.push(name.to_string());
        let values: Vec<f64> = match column {
            Column::Linear(terms) => {
                let c = combine(name, terms)?;
                samples
                    .iter()
                    .map(|(x, _)| c.iter().zip(x.iter()).map(|(a, b)| a * b).sum())
                    .collect()
            }
            Column::Angle(terms, start) => {
                let c = combine(name, terms)?;
                let mut v = vec![start; rows.len()];
                for (i, &ci) in c.iter().enumerate().filter(|(_, ci)| **ci != 0.0) {
                    let int = integrals
                        .entry(i)
                        .or_insert_with(|| traj.integral_at(i, &row_times));
                    for (vk, ik) in v.iter_mut().zip(int.iter()) {
                        *vk += ci * ik;
                    }
                }
                v
            }
            Column::Mode { element: e, sign } => {
                let i = element(name, e)?;
                samples
                    .iter()
                    .map(|(_, m)| mode_number(m.phase(i), sign))
                    .collect()
            }
            Column::GroupMode { elements, sign } => {
                let idx = elements
                    .iter()
                    .map(|e| element(name, e))
                    .collect::<Result<Vec<_>, _>>()?;
                samples
                    .iter()
                    .map(|(_, m)| {
                        if idx.iter().any(|&i| m.phase(i) == Phase::Stuck) {
                            0.0
                        } else {
                            idx.first()
                                .map_or(f64::NAN, |&i| mode_number(m.phase(i), sign))
                        }
                    })
                    .collect()
            }
            Column::Start {
                element: e,
                forward,
                sign,
            } => {
                let i = element(name, e)?;
                let wanted = if forward { sign } else { -sign };
                let starts: Vec<f64> = traj
                    .events
                    .iter()
                    .filter(|ev| ev.element == i && ev.kind == EventKind::Breakaway)
                    .filter(|ev| mode_number(ev.to, 1.0) == wanted)
                    .map(|ev| ev.t)
                    .collect();
                rows.iter()
                    .map(|&(t, side)| f64::from(side == Side::After && starts.contains(&t)))
                    .collect()
            }
        };
        out.push(values);
    }
    Ok(Table::new(names, out)?)
}
