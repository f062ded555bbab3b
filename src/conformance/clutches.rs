//! CoupledClutches and Friction: inertias joined by friction clutches and braked to ground,
//! with exact stick–slip (`shared/msl/CoupledClutches.md`, `Friction.md`).
//!
//! A Modelica `Clutch(mu_pos = [0, mu], peak, cgeo, fn_max)` with input `f_normalized = f`
//! is a clutch with kinetic capacity `cgeo·mu·fn_max·f` and static capacity `peak` times
//! that (a capacity ≤ 0 is free, as Modelica's `fn ≤ 0`). The clutches are declared from
//! the body at flange_a to the one at flange_b, so their slip is `w_a − w_b = −w_rel`: the
//! mode columns take sign −1.

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.CoupledClutches: four unit inertias in a row,
    /// three clutches with their own normal-force signals, a sine torque on the first.
    pub train coupled_clutches {
        /// Inertia J1 [kg·m²]
        param j_1 = 1.0;
        /// Inertia J2 [kg·m²]
        param j_2 = 1.0;
        /// Inertia J3 [kg·m²]
        param j_3 = 1.0;
        /// Inertia J4 [kg·m²]
        param j_4 = 1.0;
        /// Sliding friction coefficient, mu_pos = [0, 0.5] [-]
        param mu = 0.5;
        /// Breakaway over sliding friction [-]
        param peak = 1.1;
        /// Geometry constant (friction radius × surfaces) [m]
        param cgeo = 1.0;
        /// Normal force at f_normalized = 1 [N]
        param fn_max = 20.0;

        /// Driving torque on J1 (sin1) [N·m]
        input tau;
        /// clutch1.f_normalized (sin2) [-]
        input f1;
        /// clutch2.f_normalized (step1) [-]
        input f2;
        /// clutch3.f_normalized (step2) [-]
        input f3;

        body j1 { inertia: j_1 }
        body j2 { inertia: j_2 }
        body j3 { inertia: j_3 }
        body j4 { inertia: j_4 }
        clutch clutch1: j1 -> j2 {
            kinetic: cgeo * mu * fn_max * f1,
            static: peak * cgeo * mu * fn_max * f1,
        }
        clutch clutch2: j2 -> j3 {
            kinetic: cgeo * mu * fn_max * f2,
            static: peak * cgeo * mu * fn_max * f2,
        }
        clutch clutch3: j3 -> j4 {
            kinetic: cgeo * mu * fn_max * f3,
            static: peak * cgeo * mu * fn_max * f3,
        }
        torque tau -> j1;
    }
}

/// The three clutches' columns, `phi_rel`/`w_rel` of `J(k+1) − Jk` and the mode flags.
const COUPLED_COLUMNS: &[(&str, Column)] = &[
    ("J1.phi", Column::Angle(&[(1.0, "speed(j1)")], 0.0)),
    ("J1.w", Column::Linear(&[(1.0, "speed(j1)")])),
    (
        "clutch1.phi_rel",
        Column::Angle(&[(1.0, "speed(j2)"), (-1.0, "speed(j1)")], 0.0),
    ),
    (
        "clutch1.w_rel",
        Column::Linear(&[(1.0, "speed(j2)"), (-1.0, "speed(j1)")]),
    ),
    (
        "clutch2.phi_rel",
        Column::Angle(&[(1.0, "speed(j3)"), (-1.0, "speed(j2)")], 0.0),
    ),
    (
        "clutch2.w_rel",
        Column::Linear(&[(1.0, "speed(j3)"), (-1.0, "speed(j2)")]),
    ),
    (
        "clutch3.phi_rel",
        Column::Angle(&[(1.0, "speed(j4)"), (-1.0, "speed(j3)")], 0.0),
    ),
    (
        "clutch3.w_rel",
        Column::Linear(&[(1.0, "speed(j4)"), (-1.0, "speed(j3)")]),
    ),
    ("clutch1.mode", mode("clutch1")),
    ("clutch1.startBackward", start("clutch1", false)),
    ("clutch1.startForward", start("clutch1", true)),
    ("clutch2.mode", mode("clutch2")),
    ("clutch2.startBackward", start("clutch2", false)),
    ("clutch2.startForward", start("clutch2", true)),
    ("clutch3.mode", mode("clutch3")),
    ("clutch3.startBackward", start("clutch3", false)),
    ("clutch3.startForward", start("clutch3", true)),
];

/// The mode of a clutch declared flange_a → flange_b.
const fn mode(element: &'static str) -> Column {
    Column::mode(element, -1.0)
}

/// A start flag of a clutch declared flange_a → flange_b.
const fn start(element: &'static str, forward: bool) -> Column {
    Column::start(element, forward, -1.0)
}

/// CoupledClutches, 0–1.5 s.
pub const COUPLED_CLUTCHES: Example = Example {
    name: "CoupledClutches",
    stop: 1.5,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_coupled_clutches,
};

fn run_coupled_clutches(times: &[f64]) -> Result<Table, ConformanceError> {
    use coupled_clutches::Default as Train;
    let p = coupled_clutches::Params::default().values();
    // sin2's phase is the MSL's literal 1.570796326794897 (π/2 to 16 digits).
    #[allow(clippy::approx_constant)]
    let signals = [
        // sin1: amplitude 10, f = 5 Hz.
        Signal::Sine {
            offset: 0.0,
            amplitude: 10.0,
            frequency: 5.0,
            phase: 0.0,
            start: 0.0,
        },
        // sin2: amplitude 1, f = 0.2 Hz, phase π/2.
        Signal::Sine {
            offset: 0.0,
            amplitude: 1.0,
            frequency: 0.2,
            phase: 1.570796326794897,
            start: 0.0,
        },
        // step1, step2: height 1 at T2 = 0.4 s, T3 = 0.9 s.
        Signal::Step {
            time: 0.4,
            before: 0.0,
            after: 1.0,
        },
        Signal::Step {
            time: 0.9,
            before: 0.0,
            after: 1.0,
        },
    ];
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("speed(j1)", 10.0),
            ("speed(j2)", 0.0),
            ("speed(j3)", 0.0),
            ("speed(j4)", 0.0),
        ]),
    )?;
    let tf = end_time(COUPLED_CLUTCHES.stop, times);
    let traj = simulate(
        &Train,
        &p,
        &signals,
        0.0,
        tf,
        x0,
        &super::dopri5(1e-10, 1e-12),
    )?;
    tabulate(&Train, &p, &traj, times, COUPLED_COLUMNS)
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.Friction: a motor inertia drives, through a
    /// clutch, a small inertia, a spring-damper and a braked load inertia; the sine motor
    /// torque is switched off and the brake applied at 0.5 s.
    pub train friction {
        /// Motor inertia, inertia3 [kg·m²]
        param j_3 = 1.0;
        /// Intermediate inertia, inertia2 [kg·m²]
        param j_2 = 0.05;
        /// Load inertia, inertia1 [kg·m²]
        param j_1 = 1.0;
        /// Spring stiffness [N·m/rad]
        param c = 160.0;
        /// Spring damping [N·m·s/rad]
        param d = 1.0;
        /// Sliding friction coefficient of clutch and brake [-]
        param mu = 0.5;
        /// Breakaway over sliding friction [-]
        param peak = 1.0;
        /// Geometry constant [m]
        param cgeo = 1.0;
        /// Clutch normal force at f_normalized = 1 [N]
        param fn_max_clutch = 160.0;
        /// Brake normal force at f_normalized = 1 [N]
        param fn_max_brake = 1600.0;

        /// Motor torque on inertia3 (sine × step2) [N·m]
        input tau;
        /// clutch.f_normalized (const) [-]
        input f_clutch;
        /// brake.f_normalized (step) [-]
        input f_brake;

        body inertia3 { inertia: j_3 }
        body inertia2 { inertia: j_2 }
        body inertia1 { inertia: j_1 }
        clutch clutch: inertia3 -> inertia2 {
            kinetic: cgeo * mu * fn_max_clutch * f_clutch,
            static: peak * cgeo * mu * fn_max_clutch * f_clutch,
        }
        shaft spring: inertia2 -> inertia1 { stiffness: c, damping: d }
        brake brake: inertia1 {
            kinetic: cgeo * mu * fn_max_brake * f_brake,
            static: peak * cgeo * mu * fn_max_brake * f_brake,
        }
        torque tau -> inertia3;
    }
}

/// Friction's columns: the clutch's `inertia2 − inertia3`, the spring's `inertia1 −
/// inertia2` (the negative of the shaft's deflection), the brake on inertia1's speed.
const FRICTION_COLUMNS: &[(&str, Column)] = &[
    (
        "clutch.phi_rel",
        Column::Angle(&[(1.0, "speed(inertia2)"), (-1.0, "speed(inertia3)")], 0.0),
    ),
    (
        "clutch.w_rel",
        Column::Linear(&[(1.0, "speed(inertia2)"), (-1.0, "speed(inertia3)")]),
    ),
    (
        "inertia3.phi",
        Column::Angle(&[(1.0, "speed(inertia3)")], 0.0),
    ),
    ("inertia3.w", Column::Linear(&[(1.0, "speed(inertia3)")])),
    (
        "spring.phi_rel",
        Column::Linear(&[(-1.0, "deflection(spring)")]),
    ),
    (
        "spring.w_rel",
        Column::Linear(&[(1.0, "speed(inertia1)"), (-1.0, "speed(inertia2)")]),
    ),
    ("brake.mode", Column::mode("brake", 1.0)),
    ("brake.startBackward", Column::start("brake", false, 1.0)),
    ("brake.startForward", Column::start("brake", true, 1.0)),
    ("clutch.mode", mode("clutch")),
    ("clutch.startBackward", start("clutch", false)),
    ("clutch.startForward", start("clutch", true)),
];

/// Friction, 0–3 s.
pub const FRICTION: Example = Example {
    name: "Friction",
    stop: 3.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_friction,
};

fn run_friction(times: &[f64]) -> Result<Table, ConformanceError> {
    use friction::Default as Train;
    let p = friction::Params::default().values();
    let start_time = 0.5;
    let signals = [
        // product: sine (amplitude 200, f = 50/π Hz) × step2 (1 − 1 at 0.5 s).
        Signal::Product(
            Box::new(Signal::Sine {
                offset: 0.0,
                amplitude: 200.0,
                frequency: 50.0 / std::f64::consts::PI,
                phase: 0.0,
                start: 0.0,
            }),
            Box::new(Signal::Step {
                time: start_time,
                before: 1.0,
                after: 0.0,
            }),
        ),
        // const: k = 1.
        Signal::Constant(1.0),
        // step: height 1 at 0.5 s.
        Signal::Step {
            time: start_time,
            before: 0.0,
            after: 1.0,
        },
    ];
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("speed(inertia3)", 100.0),
            ("speed(inertia2)", 90.0),
            ("speed(inertia1)", 90.0),
            ("deflection(spring)", 0.0),
        ]),
    )?;
    let tf = end_time(FRICTION.stop, times);
    let traj = simulate(
        &Train,
        &p,
        &signals,
        0.0,
        tf,
        x0,
        &super::dopri5(1e-10, 1e-12),
    )?;
    tabulate(&Train, &p, &traj, times, FRICTION_COLUMNS)
}
