//! The examples without switching: First and FirstGrounded (a drive train with an ideal
//! gear), GenerationOfFMUs (three two-inertia variants) and ElasticBearing (a gear whose
//! housing is an inertia on a spring-damper to ground); `shared/msl/First.md`,
//! `FirstGrounded.md`, `GenerationOfFMUs.md`, `ElasticBearing.md`.
//!
//! Modelica's ideal gear `ratio = φa/φb` is a rigid mesh with radii 1 and `ratio` (the
//! report's convention `ra·θa = rb·θb`).

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.First: a motor inertia driven by a sine
    /// torque, an ideal gear 10:1 whose support is connected to the fixed frame, a gear
    /// inertia with viscous damping to ground, an elastic shaft to a load inertia.
    pub train first {
        /// Motor inertia, Jmotor [kg·m²]
        param j_motor = 0.1;
        /// Gear-side inertia, inertia2 [kg·m²]
        param j_2 = 2.0;
        /// Load inertia, Jload [kg·m²]
        param j_load = 2.0;
        /// Gear ratio φa/φb [-]
        param ratio = 10.0;
        /// Shaft stiffness [N·m/rad]
        param c = 1.0e4;
        /// Bearing damping [N·m·s/rad]
        param damping = 10.0;

        /// Motor torque (sine) [N·m]
        input tau;

        body inertia1 { inertia: j_motor }
        body inertia2 { inertia: j_2 }
        body inertia3 { inertia: j_load }
        mesh ideal_gear: inertia1(1.0) -> inertia2(ratio) on ground;
        damper damper: inertia2 -> ground { damping: damping }
        shaft spring: inertia2 -> inertia3 { stiffness: c }
        torque tau -> inertia1;
    }
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.FirstGrounded: First with the torque source
    /// and the gear implicitly grounded (`useSupport = false`): the mesh has no housing.
    pub train first_grounded {
        /// Motor inertia, Jmotor [kg·m²]
        param j_motor = 0.1;
        /// Gear-side inertia, inertia2 [kg·m²]
        param j_2 = 2.0;
        /// Load inertia, Jload [kg·m²]
        param j_load = 2.0;
        /// Gear ratio φa/φb [-]
        param ratio = 10.0;
        /// Shaft stiffness [N·m/rad]
        param c = 1.0e4;
        /// Bearing damping [N·m·s/rad]
        param damping = 10.0;

        /// Motor torque (sine) [N·m]
        input tau;

        body inertia1 { inertia: j_motor }
        body inertia2 { inertia: j_2 }
        body inertia3 { inertia: j_load }
        mesh ideal_gear: inertia1(1.0) -> inertia2(ratio);
        damper damper: inertia2 -> ground { damping: damping }
        shaft spring: inertia2 -> inertia3 { stiffness: c }
        torque tau -> inertia1;
    }
}

/// First's columns: the damper from inertia2 (flange_a) to ground (flange_b), so
/// `phi_rel = −inertia2.phi`; inertia3 = inertia2 − the shaft's deflection.
const FIRST_COLUMNS: &[(&str, Column)] = &[
    (
        "damper.phi_rel",
        Column::Angle(&[(-1.0, "speed(inertia2)")], 0.0),
    ),
    ("damper.w_rel", Column::Linear(&[(-1.0, "speed(inertia2)")])),
    (
        "inertia3.phi",
        Column::Angle(&[(1.0, "speed(inertia3)")], 0.0),
    ),
    ("inertia3.w", Column::Linear(&[(1.0, "speed(inertia3)")])),
];

/// First's sine: amplitude 10 N·m, f = 5 Hz.
fn first_signals() -> [Signal; 1] {
    [Signal::Sine {
        offset: 0.0,
        amplitude: 10.0,
        frequency: 5.0,
        phase: 0.0,
        start: 0.0,
    }]
}

/// First's fixed starts: inertia2 at rest at 0, the shaft untwisted, inertia3 at rest.
const FIRST_INITIAL: &[(&str, f64)] = &[
    ("speed(inertia2)", 0.0),
    ("deflection(spring)", 0.0),
    ("speed(inertia3)", 0.0),
];

/// First, 0–1 s.
pub const FIRST: Example = Example {
    name: "First",
    stop: 1.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_first,
};

fn run_first(times: &[f64]) -> Result<Table, ConformanceError> {
    let p = first::Params::default().values();
    run_first_like(first::Rigid, &p, times, FIRST.stop)
}

/// First or FirstGrounded: the same train, its gear housed on the ground or without a
/// housing (which is the ground's), the same starts, inputs and columns.
fn run_first_like<M: crate::Model<3>>(
    train: M,
    p: &[f64],
    times: &[f64],
    stop: f64,
) -> Result<Table, ConformanceError> {
    let x0 = initial_state(&train, p, &named(FIRST_INITIAL))?;
    let tf = end_time(stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&train, p, &first_signals(), 0.0, tf, x0, &opts)?;
    tabulate(&train, p, &traj, times, FIRST_COLUMNS)
}

/// FirstGrounded, 0–1 s (its reference is byte-identical to First's).
pub const FIRST_GROUNDED: Example = Example {
    name: "FirstGrounded",
    stop: 1.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_first_grounded,
};

fn run_first_grounded(times: &[f64]) -> Result<Table, ConformanceError> {
    let p = first_grounded::Params::default().values();
    run_first_like(first_grounded::Rigid, &p, times, FIRST_GROUNDED.stop)
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.GenerationOfFMUs, mechanically: (1) two
    /// inertias coupled rigidly, (2) two inertias on a spring-damper, (3) two inertias on a
    /// spring, each driven by the same sine torque on its first inertia.
    pub train generation_of_fmus {
        /// First inertia of each variant [kg·m²]
        param j_a = 1.1;
        /// Second inertia of each variant [kg·m²]
        param j_b = 2.2;
        /// Spring stiffness [N·m/rad]
        param c = 1.0e4;
        /// Damping of variant 2 [N·m·s/rad]
        param d = 100.0;

        /// Driving torque (sine1) [N·m]
        input tau;

        body direct_inertia { inertia: j_a }
        body inverse_inertia { inertia: j_b }
        mesh coupling: direct_inertia(1.0) -> inverse_inertia(1.0);
        body inertia2a { inertia: j_a }
        body inertia2b { inertia: j_b }
        shaft spring_damper: inertia2a -> inertia2b { stiffness: c, damping: d }
        body inertia3a { inertia: j_a }
        body inertia3b { inertia: j_b }
        shaft spring: inertia3a -> inertia3b { stiffness: c }
        torque tau -> direct_inertia;
        torque tau -> inertia2a;
        torque tau -> inertia3a;
    }
}

const FMU_COLUMNS: &[(&str, Column)] = &[
    (
        "directInertia.inertia.phi",
        Column::Angle(&[(1.0, "speed(direct_inertia)")], 0.0),
    ),
    (
        "directInertia.inertia.w",
        Column::Linear(&[(1.0, "speed(direct_inertia)")]),
    ),
    (
        "inertia2a.phi",
        Column::Angle(&[(1.0, "speed(inertia2a)")], 0.0),
    ),
    ("inertia2a.w", Column::Linear(&[(1.0, "speed(inertia2a)")])),
    (
        "inertia2b.phi",
        Column::Angle(&[(1.0, "speed(inertia2b)")], 0.0),
    ),
    ("inertia2b.w", Column::Linear(&[(1.0, "speed(inertia2b)")])),
    (
        "inertia3a.phi",
        Column::Angle(&[(1.0, "speed(inertia3a)")], 0.0),
    ),
    ("inertia3a.w", Column::Linear(&[(1.0, "speed(inertia3a)")])),
    (
        "inertia3b.phi",
        Column::Angle(&[(1.0, "speed(inertia3b)")], 0.0),
    ),
    ("inertia3b.w", Column::Linear(&[(1.0, "speed(inertia3b)")])),
];

/// GenerationOfFMUs, 0–1 s.
pub const GENERATION_OF_FMUS: Example = Example {
    name: "GenerationOfFMUs",
    stop: 1.0,
    interval: 5e-4,
    compared: None,
    note: "",
    run: run_generation_of_fmus,
};

fn run_generation_of_fmus(times: &[f64]) -> Result<Table, ConformanceError> {
    use generation_of_fmus::Rigid as Train;
    let p = generation_of_fmus::Params::default().values();
    // sine1: amplitude 10, f = 2 Hz; everything starts at rest at 0.
    let signals = [Signal::Sine {
        offset: 0.0,
        amplitude: 10.0,
        frequency: 2.0,
        phase: 0.0,
        start: 0.0,
    }];
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("speed(direct_inertia)", 0.0),
            ("speed(inertia2a)", 0.0),
            ("speed(inertia2b)", 0.0),
            ("deflection(spring_damper)", 0.0),
            ("speed(inertia3a)", 0.0),
            ("speed(inertia3b)", 0.0),
            ("deflection(spring)", 0.0),
        ]),
    )?;
    let tf = end_time(GENERATION_OF_FMUS.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &signals, 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, FMU_COLUMNS)
}

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.ElasticBearing: a ramp torque on a shaft, an
    /// ideal gear 3:1 whose housing is an inertia mounted on a spring-damper to ground, an
    /// elastic shaft to a load. Modelica's gear output flange is massless; a body needs an
    /// inertia, so here it is a body of negligible inertia (1e-6 kg·m², reflected 1e-7 of
    /// the input shaft's) riding in the mesh's cluster.
    pub train elastic_bearing {
        /// Input shaft inertia [kg·m²]
        param j_shaft = 1.0;
        /// Load inertia [kg·m²]
        param j_load = 50.0;
        /// Housing inertia [kg·m²]
        param j_housing = 5.0;
        /// Gear ratio φa/φb, relative to the housing [-]
        param ratio = 3.0;
        /// Output shaft stiffness [N·m/rad]
        param c = 1.0e3;
        /// Bearing stiffness, housing to ground [N·m/rad]
        param c_bearing = 1.0e5;
        /// Bearing damping [N·m·s/rad]
        param d_bearing = 5.0;

        /// The gear's output flange, massless in Modelica (negligible here) [kg·m²]
        param j_flange = 1.0e-6;

        /// Driving torque (ramp) [N·m]
        input tau;

        body shaft { inertia: j_shaft }
        body gear_out { inertia: j_flange }
        body housing { inertia: j_housing }
        body load { inertia: j_load }
        mesh ideal_gear: shaft(1.0) -> gear_out(ratio) on housing;
        shaft spring: gear_out -> load { stiffness: c }
        shaft spring_damper: housing -> ground { stiffness: c_bearing, damping: d_bearing }
        torque tau -> shaft;
    }
}

/// ElasticBearing's columns: the springDamper from ground (flange_a) to the housing
/// (flange_b), so its `phi_rel` is the housing's angle, the shaft's deflection here.
const BEARING_COLUMNS: &[(&str, Column)] = &[
    ("load.phi", Column::Angle(&[(1.0, "speed(load)")], 0.0)),
    ("load.w", Column::Linear(&[(1.0, "speed(load)")])),
    ("shaft.phi", Column::Angle(&[(1.0, "speed(shaft)")], 0.0)),
    ("shaft.w", Column::Linear(&[(1.0, "speed(shaft)")])),
    (
        "springDamper.phi_rel",
        Column::Linear(&[(1.0, "deflection(spring_damper)")]),
    ),
    (
        "springDamper.w_rel",
        Column::Linear(&[(1.0, "speed(housing)")]),
    ),
];

/// ElasticBearing, 0–10 s.
pub const ELASTIC_BEARING: Example = Example {
    name: "ElasticBearing",
    stop: 10.0,
    interval: 5e-3,
    compared: None,
    note: "the gear's massless output flange is a body of negligible inertia (1e-6 kg·m²)",
    run: run_elastic_bearing,
};

fn run_elastic_bearing(times: &[f64]) -> Result<Table, ConformanceError> {
    use elastic_bearing::Rigid as Train;
    let p = elastic_bearing::Params::default().values();
    // ramp: height 100 over 5 s from 0.
    let signals = [Signal::Ramp {
        start: 0.0,
        end: 5.0,
        from: 0.0,
        to: 100.0,
    }];
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("speed(shaft)", 0.0),
            ("deflection(spring)", 0.0),
            ("speed(load)", 0.0),
            ("deflection(spring_damper)", 0.0),
            ("speed(housing)", 0.0),
        ]),
    )?;
    let tf = end_time(ELASTIC_BEARING.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &signals, 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, BEARING_COLUMNS)
}
