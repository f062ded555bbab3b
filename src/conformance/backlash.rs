//! Backlash: an inertia on a plain spring-damper and one on an ElastoBacklash, both to
//! ground, released from 90° (`shared/msl/Backlash.md`). Only these two branches are in the
//! reference; the ElastoBacklash2 branch is not a comparison signal and is left out.
//!
//! ElastoBacklash is a shaft with `backlash: b` (the total play, free range ±b/2) and
//! `contact: limited` (the damping torque limited by the spring torque, so the torque is
//! continuous at contact and never pulls). Each element runs from the inertia to ground,
//! so its deflection `θ − 0` is Modelica's `phi_rel = flange_b − flange_a` with flange_a on
//! the fixed frame.

// The MSL writes b = π/4 as the literal 0.7853981633974483, and a parameter's default is
// a number.
#![allow(clippy::approx_constant)]

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.Backlash (the SpringDamper and ElastoBacklash
    /// branches): free decay of two inertias from a 90° deflection. Nothing drives them;
    /// the input `tau` (0 in the example) is there because a train must be driven.
    pub train backlash {
        /// Inertia of each branch [kg·m²]
        param j = 5.0;
        /// Spring stiffness [N·m/rad]
        param c = 20.0e3;
        /// Damping [N·m·s/rad]
        param d = 50.0;
        /// Total backlash of the ElastoBacklash, 45° [rad]
        param b = 0.7853981633974483;

        /// A torque on inertia1 (0 in the example) [N·m]
        input tau;

        body inertia1 { inertia: j }
        body inertia2 { inertia: j }
        shaft spring_damper: inertia1 -> ground { stiffness: c, damping: d }
        shaft elasto_backlash: inertia2 -> ground {
            stiffness: c, damping: d, backlash: b, contact: limited,
        }
        torque tau -> inertia1;
    }
}

const COLUMNS: &[(&str, Column)] = &[
    (
        "elastoBacklash.phi_rel",
        Column::Linear(&[(1.0, "deflection(elasto_backlash)")]),
    ),
    (
        "elastoBacklash.w_rel",
        Column::Linear(&[(1.0, "speed(inertia2)")]),
    ),
    (
        "springDamper.phi_rel",
        Column::Linear(&[(1.0, "deflection(spring_damper)")]),
    ),
    (
        "springDamper.w_rel",
        Column::Linear(&[(1.0, "speed(inertia1)")]),
    ),
];

/// Backlash, 0–1 s.
pub const BACKLASH: Example = Example {
    name: "Backlash",
    stop: 1.0,
    interval: 5e-4,
    compared: None,
    note: "the ElastoBacklash2 branch (not in the reference) is left out",
    run,
};

fn run(times: &[f64]) -> Result<Table, ConformanceError> {
    use backlash::Default as Train;
    let p = backlash::Params::default().values();
    let half_pi = std::f64::consts::FRAC_PI_2;
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("deflection(spring_damper)", half_pi),
            ("speed(inertia1)", 0.0),
            ("deflection(elasto_backlash)", half_pi),
            ("speed(inertia2)", 0.0),
        ]),
    )?;
    let tf = end_time(BACKLASH.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &[Signal::Constant(0.0)], 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, COLUMNS)
}
