//! SimpleGearShift: a two-speed automatic shift with a planetary set, a brake on the ring
//! and a clutch between sun and ring (`shared/msl/SimpleGearShift.md`).
//!
//! Modelica's IdealPlanetary `(1 + r)·carrier = sun + r·ring`, `r` = ring teeth / sun teeth,
//! is a rigid planetary set with pitch radii proportional to the teeth (50, 75) and
//! massless planets. Its ring is massless too; a body needs an inertia, so the ring here
//! is a body of negligible inertia, 1e-6 kg·m² (the load's is 10). The clutch runs from
//! the sun (Modelica's flange_a) to the ring, so its slip is `−w_rel`.

use super::{Column, ConformanceError, Example, end_time, named, tabulate};
use crate::tube::Table;
use crate::{ParamSet, Signal, initial_state, simulate};

crate::gear_train! {
    /// Modelica.Mechanics.Rotational.Examples.SimpleGearShift: first gear (ring braked,
    /// ratio 0.4) until 2 s, then the brake released and the clutch engaged over 0.1 s
    /// (direct drive); a quadratic speed-dependent drag on the load.
    pub train simple_gear_shift {
        /// Engine inertia [kg·m²]
        param j_engine = 1.0;
        /// Load inertia [kg·m²]
        param j_load = 10.0;
        /// Ring inertia, massless in Modelica (negligible here) [kg·m²]
        param j_ring = 1.0e-6;
        /// Sun teeth [-]
        param z_sun = 50.0;
        /// Ring teeth [-]
        param z_ring = 75.0;
        /// Sliding friction coefficient of clutch and brake [-]
        param mu = 0.5;
        /// Breakaway over sliding friction [-]
        param peak = 1.0;
        /// Geometry constant of clutch and brake [m]
        param cgeo = 2.0;
        /// Normal force at f_normalized = 1, clutch and brake [N]
        param fn_max = 100.0;
        /// Nominal load torque, tau_nominal (a load: negative) [N·m]
        param tau_nominal = -20.0;
        /// Speed of the nominal load torque (100 rpm) [rad/s]
        param w_nominal = 10.471975511966;

        /// Engine torque (torqueStep) [N·m]
        input tau;
        /// clutch.f_normalized (ramp) [-]
        input f_clutch;
        /// brake.f_normalized (1 − ramp) [-]
        input f_brake;

        body engine { inertia: j_engine }
        body ring { inertia: j_ring }
        body load { inertia: j_load }
        planetary ideal_planetary {
            sun: engine(z_sun), ring: ring(z_ring), carrier: load,
            planets: 3, planet_inertia: 0.0, planet_mass: 0.0,
            rigid,
        }
        clutch clutch: engine -> ring {
            kinetic: cgeo * mu * fn_max * f_clutch,
            static: peak * cgeo * mu * fn_max * f_clutch,
        }
        brake brake: ring {
            kinetic: cgeo * mu * fn_max * f_brake,
            static: peak * cgeo * mu * fn_max * f_brake,
        }
        // QuadraticSpeedDependentTorque with TorqueDirection = true: the torque on the
        // load is tau_nominal·(w/w_nominal)² whatever the direction of w.
        friction quadratic_load: load = |w| -tau_nominal * (w / w_nominal) * (w / w_nominal);
        torque tau -> engine;
    }
}

const COLUMNS: &[(&str, Column)] = &[
    (
        "clutch.phi_rel",
        Column::Angle(&[(1.0, "speed(ring)"), (-1.0, "speed(engine)")], 0.0),
    ),
    (
        "clutch.w_rel",
        Column::Linear(&[(1.0, "speed(ring)"), (-1.0, "speed(engine)")]),
    ),
    ("engine.phi", Column::Angle(&[(1.0, "speed(engine)")], 0.0)),
    ("engine.w", Column::Linear(&[(1.0, "speed(engine)")])),
    ("load.phi", Column::Angle(&[(1.0, "speed(load)")], 0.0)),
    ("load.w", Column::Linear(&[(1.0, "speed(load)")])),
    ("brake.mode", Column::mode("brake", 1.0)),
    ("brake.startBackward", Column::start("brake", false, 1.0)),
    ("brake.startForward", Column::start("brake", true, 1.0)),
    ("clutch.mode", Column::mode("clutch", -1.0)),
    ("clutch.startBackward", Column::start("clutch", false, -1.0)),
    ("clutch.startForward", Column::start("clutch", true, -1.0)),
];

/// SimpleGearShift, 0–5 s.
pub const SIMPLE_GEAR_SHIFT: Example = Example {
    name: "SimpleGearShift",
    stop: 5.0,
    interval: 5e-3,
    compared: None,
    note: "the massless ring is a body of negligible inertia (1e-6 kg·m²)",
    run,
};

fn run(times: &[f64]) -> Result<Table, ConformanceError> {
    use simple_gear_shift::Rigid as Train;
    let p = simple_gear_shift::Params::default().values();
    // ramp: height 1 over 0.1 s from 2 s; the brake gets const1 − ramp.
    let ramp = Signal::Ramp {
        start: 2.0,
        end: 2.1,
        from: 0.0,
        to: 1.0,
    };
    let signals = [
        // torqueStep: offsetTorque 0, stepTorque 20 at 0.5 s.
        Signal::Step {
            time: 0.5,
            before: 0.0,
            after: 20.0,
        },
        ramp.clone(),
        Signal::Sum(vec![
            Signal::Constant(1.0),
            Signal::Scale(-1.0, Box::new(ramp)),
        ]),
    ];
    // Fixed: the load at rest at 0, the clutch's phi_rel and w_rel 0 (engine = ring).
    let x0 = initial_state(
        &Train,
        &p,
        &named(&[
            ("speed(load)", 0.0),
            ("speed(engine)", 0.0),
            ("speed(ring)", 0.0),
        ]),
    )?;
    let tf = end_time(SIMPLE_GEAR_SHIFT.stop, times);
    let opts = super::dopri5(1e-10, 1e-12);
    let traj = simulate(&Train, &p, &signals, 0.0, tf, x0, &opts)?;
    tabulate(&Train, &p, &traj, times, COLUMNS)
}
