//! Clutches, brakes and freewheels with exact stick–slip, against closed forms: the lock-up
//! time of a clutch under constant torques and the torque it transmits after locking, a
//! brake holding below its static capacity, a freewheel overrunning, stick–slip under a
//! sinusoidal torque with a bounded number of events that agree between the solvers.

use gearbox::models::clutch_pair;
use gearbox::nalgebra::SVector;
use gearbox::{
    Dopri5Options, EventKind, Method, Model, Ode45Options, ParamSet, Phase, RodasOptions, Signal,
    SimOptions, simulate,
};

use crate::common::assert_close;

fn tight(method: &str) -> SimOptions {
    let method = match method {
        "ode45" => Method::Ode45(Ode45Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Ode45Options::default()
        }),
        "stiff" => Method::Rodas(RodasOptions::with_tolerances(1e-10, 1e-12)),
        _ => Method::Dopri5(Dopri5Options::with_tolerances(1e-10, 1e-12)),
    };
    SimOptions {
        method,
        ..SimOptions::default()
    }
}

#[test]
fn clutch_locks_at_the_closed_form_time_and_transmits_the_shared_torque() {
    use clutch_pair::Default as Pair;
    let mut p = clutch_pair::Params::default();
    p.c_l = 0.0; // constant load torque t_l0
    let v = p.values();
    let (t_e, dw0) = (40.0, 150.0);
    // The engine turns dw0 faster: it slides with T_k until the slip closes at
    // t* = Δω₀ / ((T_k − T_e)/J_e + (T_k − T_l)/J_l).
    let t_lock = dw0 / ((p.t_k - t_e) / p.j_e + (p.t_k - p.t_l0) / p.j_l);
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Pair,
            &v,
            &[Signal::Constant(t_e)],
            0.0,
            1.0,
            SVector::from([dw0, 0.0]),
            &tight(solver),
        )
        .unwrap();
        let locks: Vec<_> = traj
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Lock)
            .collect();
        assert_eq!(locks.len(), 1, "{solver}: {:?}", traj.events);
        assert_close(locks[0].t, t_lock, 1e-10, 1.0, "lock-up time");
        // After locking both turn together, the clutch carrying (J_l T_e + J_e T_l)/(J_e + J_l).
        let last = traj.x.len() - 1;
        let x = traj.x[last];
        // (the slip left at the lock is what the event's 1e-12 location in time leaves)
        assert_close(x[0], x[1], 1e-10, x[0].abs(), "common speed");
        let mode = traj.mode_at(last);
        assert_eq!(mode.phase(0), Phase::Stuck);
        let torque = Pair.output_in(2, &v, &x.data.0[0], &[t_e], &mode);
        let shared = (p.j_l * t_e + p.j_e * p.t_l0) / (p.j_e + p.j_l);
        assert_close(torque, shared, 1e-12, shared, "transmitted torque");
    }
}
