//! LossyGearDemo1, 2 and 3: two inertias joined by Modelica's LossyGear, which can
//! self-lock (`shared/msl/LossyGear.md`, `LossyGearDemo1.md`, `LossyGearDemo2.md`,
//! `LossyGearDemo3.md`).
//!
//! A LossyGear with `ratio = i` and a one-row `lossTable = [0, η1, η2, 0, 0]` is a lossy
//! mesh with radii 1 and `i` and efficiencies `forward: η1, backward: η2`: the loss, the
//! driving side and the self-locking band are Modelica's quadrants (see
//! `gearbox_core::switching::switch_values_of`). Demo2's BearingFriction is a brake with
//! the kinetic law `tau_pos(|w|)` and static capacity `peak·tau_pos(0)`.
//!
//! Demo3's bearing friction `tau_bf1`, `tau_bf2` is not part of the lossy mesh, but with
//! constant table values it is two Coulomb frictions outside an ideal-efficiency mesh: a
//! brake `ta` on the shaft of flange_a and `tb` on flange_b's. With gear a driving, the
//! torque reaching the mesh is `Ta − ta` and the loss referred to a is
//! `(1 − η1)·Ta + η1·ta + tb/i` (quadrant 1: `tau_bf1 = η1·ta + tb/i`); with b driving it
//! is `(1 − 1/η2)·Ta + ta/η2 + tb/i` (quadrant 2: `tau_bf2 = ta/η2 + tb/i`). Solving for
//! `ta` gives Modelica's own split, `ta = tau_bf_a = (tau_bf1 − tau_bf2)/(η1 − 1/η2)`,
//! and the side that drives is decided by the sign of `Ta − tau_bf_a`, as in Modelica.

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.LossyGearDemo1: a sine drive torque and a
    /// ramped load torque on two inertias joined by a lossy gear (i = 2, η = 0.5 both
    /// ways) that takes every mode.
    pub train lossy_gear_demo1 {
        /// Inertia1 [kg·m²]
        param j_1 = 1.0;
        /// Inertia2 [kg·m²]
        param j_2 = 1.5;
        /// Gear ratio φa/φb [-]
        param ratio = 2.0;
        /// Mesh efficiency, flange_a driving (eta_mf1) [-]
        param eta_mf1 = 0.5;
        /// Mesh efficiency, flange_b driving (eta_mf2) [-]
        param eta_mf2 = 0.5;

        /// Torque on Inertia1 (DriveSine) [N·m]
        input tau1;
        /// Torque on Inertia2 (load ramp) [N·m]
        input tau2;

        body inertia1 { inertia: j_1 }
        body inertia2 { inertia: j_2 }
        mesh gear: inertia1(1.0) -> inertia2(ratio) {
            lossy { forward: eta_mf1, backward: eta_mf2 },
        }
        torque tau1 -> inertia1;
        torque tau2 -> inertia2;
    }
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.LossyGearDemo2: LossyGearDemo1 with Coulomb
    /// bearing friction on the input shaft, tau_pos = [0, 0.5; 1, 1].
    pub train lossy_gear_demo2 {
        /// Inertia1 [kg·m²]
        param j_1 = 1.0;
        /// Inertia2 [kg·m²]
        param j_2 = 1.5;
        /// Gear ratio φa/φb [-]
        param ratio = 2.0;
        /// Mesh efficiency, flange_a driving (eta_mf1) [-]
        param eta_mf1 = 0.5;
        /// Mesh efficiency, flange_b driving (eta_mf2) [-]
        param eta_mf2 = 0.5;
        /// Bearing friction at rest, tau_pos(0) [N·m]
        param tau_0 = 0.5;
        /// Bearing friction growth with speed, from tau_pos(1) = 1 [N·m·s/rad]
        param tau_slope = 0.5;
        /// Breakaway over sliding friction [-]
        param peak = 1.0;

        /// Torque on the input shaft (DriveSine) [N·m]
        input tau1;
        /// Torque on Inertia2 (load ramp) [N·m]
        input tau2;

        body inertia1 { inertia: j_1 }
        body inertia2 { inertia: j_2 }
        brake bearing_friction: inertia1 {
            kinetic: |w| tau_0 + tau_slope * w,
            static: peak * tau_0,
        }
        mesh gear: inertia1(1.0) -> inertia2(ratio) {
            lossy { forward: eta_mf1, backward: eta_mf2 },
        }
        torque tau1 -> inertia1;
        torque tau2 -> inertia2;
    }
}

const DEMO_COLUMNS: &[(&str, Column)] = &[
    (
        "Inertia2.phi",
        Column::Angle(&[(1.0, "speed(inertia2)")], 0.0),
    ),
    ("Inertia2.w", Column::Linear(&[(1.0, "speed(inertia2)")])),
    ("gear.mode", Column::mode("gear", 1.0)),
];

const DEMO2_COLUMNS: &[(&str, Column)] = &[
    (
        "Inertia2.phi",
        Column::Angle(&[(1.0, "speed(inertia2)")], 0.0),
    ),
    ("Inertia2.w", Column::Linear(&[(1.0, "speed(inertia2)")])),
    (
        "bearingFriction.mode",
        Column::mode("bearing_friction", 1.0),
    ),
    (
        "bearingFriction.startBackward",
        Column::start("bearing_friction", false, 1.0),
    ),
    (
        "bearingFriction.startForward",
        Column::start("bearing_friction", true, 1.0),
    ),
    ("gear.mode", Column::mode("gear", 1.0)),
];

/// Demo1's and Demo2's signals: DriveSine (amplitude 10, f = 1 Hz) on Inertia1, the load
/// ramp (height 5 over 2 s from −10) on Inertia2.
fn demo_signals() -> [Signal; 2] {
    [
        Signal::Sine {
            offset: 0.0,
            amplitude: 10.0,
            frequency: 1.0,
            phase: 0.0,
            start: 0.0,
        },
        Signal::Ramp {
            start: 0.0,
            end: 2.0,
            from: -10.0,
            to: -5.0,
        },
    ]
}

/// LossyGearDemo1, 0–0.5 s.
pub const LOSSY_GEAR_DEMO1: Example = Example {
    name: "LossyGearDemo1",
    stop: 0.5,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_demo1,
};

fn run_demo1(times: &[f64]) -> Result<Table, ConformanceError> {
    use lossy_gear_demo1::Lossy as Train;
    let p = lossy_gear_demo1::Params::default().values();
    let x0 = initial_state(&Train, &p, &named(&[("speed(inertia2)", 0.0)]))?;
    let tf = end_time(LOSSY_GEAR_DEMO1.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &demo_signals(), 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, DEMO_COLUMNS)
}

/// LossyGearDemo2, 0–0.5 s; its mode columns are solver-specific (the split of a holding
/// torque between the stuck bearing and the stuck gear is not unique), so only
/// Inertia2.phi and Inertia2.w are compared.
pub const LOSSY_GEAR_DEMO2: Example = Example {
    name: "LossyGearDemo2",
    stop: 0.5,
    interval: 5e-4,
    compared: Some(&["Inertia2.phi", "Inertia2.w"]),
    note: "mode columns not compared: the stuck split between bearing and gear is not unique",
    run: run_demo2,
};

fn run_demo2(times: &[f64]) -> Result<Table, ConformanceError> {
    use lossy_gear_demo2::Lossy as Train;
    let p = lossy_gear_demo2::Params::default().values();
    let x0 = initial_state(&Train, &p, &named(&[("speed(inertia2)", 0.0)]))?;
    let tf = end_time(LOSSY_GEAR_DEMO2.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &demo_signals(), 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, DEMO2_COLUMNS)
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.LossyGearDemo3: two tiny inertias coasting
    /// through a 1:1 lossy gear with bearing friction (lossTable = [0, 0.25, 0.25, 0.625,
    /// 2.5]) stop and stay locked; a 1 N·m step at 0.5 s does not break them loose. The
    /// bearing friction is the two brakes `bearing_a`, `bearing_b` (see the module).
    pub train lossy_gear_demo3 {
        /// Inertia1 [kg·m²]
        param j_1 = 0.001;
        /// Inertia2 [kg·m²]
        param j_2 = 0.001;
        /// Gear ratio φa/φb [-]
        param ratio = 1.0;
        /// Mesh efficiency, flange_a driving (eta_mf1) [-]
        param eta_mf1 = 0.25;
        /// Mesh efficiency, flange_b driving (eta_mf2) [-]
        param eta_mf2 = 0.25;
        /// Bearing friction referred to flange_a, flange_a driving (tau_bf1) [N·m]
        param tau_bf1 = 0.625;
        /// Bearing friction referred to flange_a, flange_b driving (tau_bf2) [N·m]
        param tau_bf2 = 2.5;

        /// Torque on Inertia1 (step) [N·m]
        input tau1;
        /// Torque on Inertia2 (step1) [N·m]
        input tau2;

        body inertia1 { inertia: j_1 }
        body inertia2 { inertia: j_2 }
        // ta = (tau_bf1 − tau_bf2)/(η1 − 1/η2) on flange_a's shaft, tb/i = tau_bf1 − η1·ta
        // on flange_b's (in its own units, times the ratio).
        brake bearing_a: inertia1 {
            kinetic: (tau_bf1 - tau_bf2) / (eta_mf1 - 1.0 / eta_mf2),
        }
        brake bearing_b: inertia2 {
            kinetic: ratio * (tau_bf1 - eta_mf1 * (tau_bf1 - tau_bf2) / (eta_mf1 - 1.0 / eta_mf2)),
        }
        mesh gear: inertia1(1.0) -> inertia2(ratio) {
            lossy { forward: eta_mf1, backward: eta_mf2 },
        }
        torque tau1 -> inertia1;
        torque tau2 -> inertia2;
    }
}

/// Demo3's columns: its gear is the mesh and the two brakes together.
const DEMO3_COLUMNS: &[(&str, Column)] = &[
    (
        "Inertia2.phi",
        Column::Angle(&[(1.0, "speed(inertia2)")], 0.0),
    ),
    ("Inertia2.w", Column::Linear(&[(1.0, "speed(inertia2)")])),
    (
        "gear.mode",
        Column::GroupMode {
            elements: &["gear", "bearing_a", "bearing_b"],
            sign: 1.0,
        },
    ),
];

/// LossyGearDemo3, 0–1 s.
pub const LOSSY_GEAR_DEMO3: Example = Example {
    name: "LossyGearDemo3",
    stop: 1.0,
    interval: 5e-4,
    compared: None,
    note: "the gear's bearing friction is two brakes beside a lossy mesh (equivalent for a one-row loss table)",
    run: run_demo3,
};

fn run_demo3(times: &[f64]) -> Result<Table, ConformanceError> {
    use lossy_gear_demo3::Lossy as Train;
    let p = lossy_gear_demo3::Params::default().values();
    // step: height 0; step1: height 1 at 0.5 s.
    let signals = [
        Signal::Step {
            time: 0.0,
            before: 0.0,
            after: 0.0,
        },
        Signal::Step {
            time: 0.5,
            before: 0.0,
            after: 1.0,
        },
    ];
    let x0 = initial_state(&Train, &p, &named(&[("speed(inertia2)", 10.0)]))?;
    let tf = end_time(LOSSY_GEAR_DEMO3.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &signals, 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, DEMO3_COLUMNS)
}
