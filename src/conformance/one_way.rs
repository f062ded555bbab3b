//! OneWayClutch and OneWayClutchDisengaged: two inertias joined by Modelica's OneWayClutch,
//! a freewheel in parallel with a friction clutch (`shared/msl/OneWayClutch.md`,
//! `OneWayClutchDisengaged.md`).
//!
//! The OneWayClutch is a freewheel from the input inertia to the output one: locked while
//! the input would overrun the output (holding any torque in the driving direction),
//! overrunning when the output turns faster (Modelica's `w_rel = w_out − w_in > 0`). Its
//! drag while overrunning is the clutch's sliding torque `cgeo·mu·fn`, and its holding
//! capacity against the driving direction Modelica's `tau0_max`: `peak·cgeo·mu·fn` while
//! engaged, `1e-4·cgeo·mu·fn_max` while the normal force is zero.

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.OneWayClutch (and, with the clutch never
    /// engaged and a load torque, OneWayClutchDisengaged).
    pub train one_way_clutch {
        /// Input inertia [kg·m²]
        param j_in = 1.0;
        /// Output inertia [kg·m²]
        param j_out = 1.0;
        /// Sliding friction coefficient, mu_pos = [0, 0.5] [-]
        param mu = 0.5;
        /// Breakaway over sliding friction [-]
        param peak = 25.0;
        /// Geometry constant [m]
        param cgeo = 1.0;
        /// Normal force at f_normalized = 1 [N]
        param fn_max = 3.0;

        /// Driving torque on inertiaIn [N·m]
        input tau_in;
        /// Torque on inertiaOut [N·m]
        input tau_out;
        /// oneWayClutch.f_normalized [-]
        input f;

        body inertia_in { inertia: j_in }
        body inertia_out { inertia: j_out }
        freewheel one_way_clutch: inertia_in -> inertia_out {
            kinetic: cgeo * mu * fn_max * f,
            // tau0_max = peak2·tau0 with peak2 = max(peak, 1 + 1e-4) = peak here;
            // tau0_max_low without normal force.
            static: if f > 0.0 {
                peak * cgeo * mu * fn_max * f
            } else {
                1.0e-4 * cgeo * mu * fn_max
            },
        }
        torque tau_in -> inertia_in;
        torque tau_out -> inertia_out;
    }
}

const COLUMNS: &[(&str, Column)] = &[
    (
        "inertiaIn.phi",
        Column::Angle(&[(1.0, "speed(inertia_in)")], 0.0),
    ),
    ("inertiaIn.w", Column::Linear(&[(1.0, "speed(inertia_in)")])),
    (
        "oneWayClutch.phi_rel",
        Column::Angle(
            &[(1.0, "speed(inertia_out)"), (-1.0, "speed(inertia_in)")],
            0.0,
        ),
    ),
    (
        "oneWayClutch.w_rel",
        Column::Linear(&[(1.0, "speed(inertia_out)"), (-1.0, "speed(inertia_in)")]),
    ),
];

/// The fixed starts of both examples: the input turning backward at 0.5 rad/s, the output
/// at rest, both at angle 0.
const INITIAL: &[(&str, f64)] = &[("speed(inertia_in)", -0.5), ("speed(inertia_out)", 0.0)];

fn run_with(signals: &[Signal; 3], stop: f64, times: &[f64]) -> Result<Table, ConformanceError> {
    use one_way_clutch::Default as Train;
    let p = one_way_clutch::Params::default().values();
    let x0 = initial_state(&Train, &p, &named(INITIAL))?;
    let tf = end_time(stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, signals, 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, COLUMNS)
}

/// OneWayClutch, 0–2 s.
pub const ONE_WAY_CLUTCH: Example = Example {
    name: "OneWayClutch",
    stop: 2.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_engaged,
};

fn run_engaged(times: &[f64]) -> Result<Table, ConformanceError> {
    let signals = [
        // signalTorque: amplitude 10, f = 3 Hz.
        Signal::Sine {
            offset: 0.0,
            amplitude: 10.0,
            frequency: 3.0,
            phase: 0.0,
            start: 0.0,
        },
        Signal::Constant(0.0),
        // signalEngagement: amplitude 1, width 50 % of the period 1.3 s, from 0.3 s.
        Signal::Pulse {
            start: 0.3,
            period: 1.3,
            width: 0.5 * 1.3,
            low: 0.0,
            high: 1.0,
        },
    ];
    run_with(&signals, ONE_WAY_CLUTCH.stop, times)
}

/// OneWayClutchDisengaged, 0–2 s.
pub const ONE_WAY_CLUTCH_DISENGAGED: Example = Example {
    name: "OneWayClutchDisengaged",
    stop: 2.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_disengaged,
};

fn run_disengaged(times: &[f64]) -> Result<Table, ConformanceError> {
    let tau_constant = -0.3;
    let signals = [
        // signalTorque: amplitude 10, offset −tau_constant, f = 2 Hz.
        Signal::Sine {
            offset: -tau_constant,
            amplitude: 10.0,
            frequency: 2.0,
            phase: 0.0,
            start: 0.0,
        },
        // torqueLoad: ConstantTorque(tau_constant).
        Signal::Constant(tau_constant),
        // signalEngagement: Constant(k = 0).
        Signal::Constant(0.0),
    ];
    run_with(&signals, ONE_WAY_CLUTCH_DISENGAGED.stop, times)
}
