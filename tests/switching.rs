//! Clutches, brakes and freewheels with exact stick–slip, against closed forms: the lock-up
//! time of a clutch under constant torques and the torque it transmits after locking, a
//! brake holding below its static capacity, a freewheel overrunning, the backlash
//! oscillator's period, the lossy pair in both power-flow directions, the energy identity
//! and the linearisation in every mode. Event detection itself is in `events.rs`.

use gearbox::models::clutch_pair;
use gearbox::nalgebra::SVector;
use gearbox::{
    Dopri5Options, EventKind, Method, Model, Ode45Options, ParamSet, Phase, RodasOptions, Signal,
    SimOptions, simulate,
};

use crate::common::assert_close;

pub(crate) fn tight(method: &str) -> SimOptions {
    with_tolerances(method, 1e-10, 1e-12)
}

pub(crate) fn with_tolerances(method: &str, rtol: f64, atol: f64) -> SimOptions {
    let method = match method {
        "ode45" => Method::Ode45(Ode45Options {
            rtol,
            atol,
            ..Ode45Options::default()
        }),
        "stiff" => Method::Rodas(RodasOptions::with_tolerances(rtol, atol)),
        _ => Method::Dopri5(Dopri5Options::with_tolerances(rtol, atol)),
    };
    SimOptions {
        method,
        ..SimOptions::default()
    }
}

#[test]
fn clutch_locks_at_the_closed_form_time_and_transmits_the_shared_torque() {
    use clutch_pair::Default as Pair;
    // A constant load torque t_l0.
    let p = clutch_pair::Params {
        c_l: 0.0,
        ..clutch_pair::Params::default()
    };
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

#[test]
fn a_static_capacity_below_the_kinetic_one_holds_the_kinetic_torque() {
    use clutch_pair::Default as Pair;
    // After the lock the clutch must carry (J_l T_e + J_e T_l)/(J_e + J_l) ≈ 35.7 N·m: more
    // than this static capacity, less than the kinetic one. A clutch holds at least what it
    // transmits sliding, so it stays locked (taken literally, it could neither stick nor
    // slide on: the kinetic torque would reverse the slip at once).
    let p = clutch_pair::Params {
        c_l: 0.0,
        t_s: 30.0,
        ..clutch_pair::Params::default()
    };
    let v = p.values();
    let t_e = 40.0;
    let shared = (p.j_l * t_e + p.j_e * p.t_l0) / (p.j_e + p.j_l);
    assert!(p.t_s < shared && shared < p.t_k);
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Pair,
            &v,
            &[Signal::Constant(t_e)],
            0.0,
            1.0,
            SVector::from([150.0, 0.0]),
            &tight(solver),
        )
        .unwrap();
        let kinds: Vec<EventKind> = traj.events.iter().map(|e| e.kind).collect();
        assert_eq!(kinds, [EventKind::Lock], "{solver}: {:?}", traj.events);
        let last = traj.x.len() - 1;
        let mode = traj.mode_at(last);
        assert_eq!(mode.phase(0), Phase::Stuck);
        let torque = Pair.output_in(2, &v, &traj.x[last].data.0[0], &[t_e], &mode);
        assert_close(torque, shared, 1e-12, shared, "transmitted torque");
    }
}

gearbox::gear_train! {
    /// An inertia on a torsional spring to ground with backlash, undamped.
    pub train rattle {
        param j = 0.05;
        param k = 2000.0;
        param b = 0.02;
        input t;
        body disc { inertia: j }
        shaft spring: disc -> ground { stiffness: k, backlash: b }
        torque t -> disc;
        output angle = deflection(spring);
    }
}

#[test]
fn backlash_oscillator_has_the_piecewise_linear_period() {
    use rattle::Default as Rattle;
    assert_eq!(Rattle::STATES, ["speed(disc)", "deflection(spring)"]);
    let p = rattle::Params::default();
    let wn = (p.k / p.j).sqrt();
    for amplitude in [0.011, 0.02, 0.1] {
        // Released from rest at the amplitude A > b/2: a half sine in contact on each side
        // and a free flight across the gap at the contact speed ωn (A − b/2) each way.
        let period = 2.0 * std::f64::consts::PI / wn + 2.0 * p.b / (wn * (amplitude - p.b / 2.0));
        for solver in ["dopri5", "stiff", "ode45"] {
            let traj = simulate(
                &Rattle,
                &p.values(),
                &[Signal::Constant(0.0)],
                0.0,
                3.2 * period,
                SVector::from([0.0, amplitude]),
                &with_tolerances(solver, 1e-13, 1e-15),
            )
            .unwrap();
            let contacts: Vec<f64> = traj
                .events
                .iter()
                .filter(|e| e.kind == EventKind::Contact && e.to == Phase::Forward)
                .map(|e| e.t)
                .collect();
            assert!(
                contacts.len() >= 3,
                "{solver} A = {amplitude}: {:?}",
                traj.events
            );
            for w in contacts.windows(2) {
                assert_close(
                    w[1] - w[0],
                    period,
                    1e-9,
                    period,
                    &format!("{solver}, A = {amplitude}: backlash period"),
                );
            }
            // Undamped: the energy is kept (the contact releases where the spring is unloaded).
            let e0 = Rattle.energy(&p.values(), &[0.0, amplitude]);
            let x = traj.x.last().unwrap();
            let e1 = Rattle.energy(&p.values(), &x.data.0[0]);
            assert_close(e1, e0, 1e-8, e0, "energy");
        }
    }
}

#[test]
fn lossy_pair_steady_speeds_and_time_constants_in_both_directions() {
    use gearbox::models::lossy_pair::{self, Lossy};
    let p = lossy_pair::Params::default();
    let rho = p.r_a / p.r_b;
    // Rolling with gear a driving, the cut mesh passes η_f of its torque:
    // (η J_a + J_b ρ²) ν̇ = η (t_a − c_a ν) + ρ t_b − c_b ρ² ν, and gear b driving
    // (η = 1/η_b) the same with ((1/η_b) J_a + J_b ρ²): the efficiency also scales the
    // reflected inertia of the driving side.
    for (t_a, t_b, eta) in [(2.0, 0.0, p.eta_f), (0.0, 8.0, 1.0 / p.eta_b)] {
        let m = eta * p.j_a + p.j_b * rho * rho;
        let c = eta * p.c_a + p.c_b * rho * rho;
        let w_ss = (eta * t_a + rho * t_b) / c;
        let tau = m / c;
        let traj = simulate(
            &Lossy,
            &p.values(),
            &[Signal::Constant(t_a), Signal::Constant(t_b)],
            0.0,
            3.0,
            SVector::zeros(),
            &tight("dopri5"),
        )
        .unwrap();
        // No switch after the start: it rolls forward all along.
        assert!(traj.events.is_empty(), "{:?}", traj.events);
        let mode = traj.mode_at(0);
        assert_eq!(mode.phase(0), Phase::Forward);
        assert_eq!(mode.a_drives(0), t_a > 0.0);
        for (t, x) in traj.t.iter().zip(&traj.x) {
            let exact = w_ss * (1.0 - (-t / tau).exp());
            assert_close(x[0], exact, 1e-8, w_ss, "speed of gear a");
        }
    }
}

gearbox::gear_train! {
    /// A disc held by a brake, driven by a torque.
    pub train braked {
        param j = 0.5;
        param t_k = 30.0;
        param t_s = 40.0;
        input t;
        body disc { inertia: j }
        brake brake: disc { kinetic: t_k, static: t_s }
        torque t -> disc;
        output speed = speed(disc);
        output brake_torque = torque(brake);
    }
}

#[test]
fn a_brake_holds_below_its_static_capacity_and_breaks_away_at_it() {
    use braked::Default as Braked;
    let p = braked::Params::default();
    let v = p.values();
    // Below the static capacity it holds, carrying the whole torque.
    let traj = simulate(
        &Braked,
        &v,
        &[Signal::Constant(0.9 * p.t_s)],
        0.0,
        2.0,
        SVector::zeros(),
        &tight("dopri5"),
    )
    .unwrap();
    assert!(traj.events.is_empty());
    assert!(traj.x.iter().all(|x| x[0] == 0.0));
    let mode = traj.mode_at(0);
    assert_eq!(mode.phase(0), Phase::Stuck);
    assert_close(
        Braked.output_in(1, &v, &[0.0], &[0.9 * p.t_s], &mode),
        0.9 * p.t_s,
        1e-14,
        p.t_s,
        "holding torque",
    );
    // A ramp 0 → 2 T_s over 1 s breaks it away at t = 0.5 s, then it slides with T_k:
    // J ω̇ = T(t) − T_k, ω(t) = (T_s (t² − t*²) − T_k (t − t*))/J after t* = 0.5.
    let ramp = Signal::Ramp {
        start: 0.0,
        end: 1.0,
        from: 0.0,
        to: 2.0 * p.t_s,
    };
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Braked,
            &v,
            std::slice::from_ref(&ramp),
            0.0,
            1.0,
            SVector::zeros(),
            &tight(solver),
        )
        .unwrap();
        assert_eq!(traj.events.len(), 1, "{solver}: {:?}", traj.events);
        let e = &traj.events[0];
        assert_eq!((e.kind, e.to), (EventKind::Breakaway, Phase::Forward));
        assert_close(e.t, 0.5, 1e-11, 1.0, "breakaway time");
        let w = traj.x.last().unwrap()[0];
        let exact = (p.t_s * (1.0 - 0.25) - p.t_k * 0.5) / p.j;
        assert_close(w, exact, 1e-8, exact, "speed at 1 s");
    }
}

gearbox::gear_train! {
    /// A driver and a driven disc through a freewheel, each with drag.
    pub train one_way {
        param j1 = 0.1;
        param j2 = 0.8;
        param c1 = 0.5;
        param c2 = 0.4;
        input t;
        body driver { inertia: j1 }
        body driven { inertia: j2 }
        freewheel fw: driver -> driven;
        damper d1: driver -> ground { damping: c1 }
        damper d2: driven -> ground { damping: c2 }
        torque t -> driver;
    }
}

#[test]
fn a_freewheel_drives_then_overruns() {
    use one_way::Default as OneWay;
    let p = one_way::Params::default();
    let v = p.values();
    // Driven while the torque acts (locked, λ ≥ 0); when it is cut at t = 1 the driver
    // (c1/j1 = 5/s) would slow faster than the driven disc (c2/j2 = 0.5/s), so the
    // freewheel releases at once and the driven disc overruns: each then decays alone.
    let torque = Signal::Step {
        time: 1.0,
        before: 10.0,
        after: 0.0,
    };
    let traj = simulate(
        &OneWay,
        &v,
        &[torque],
        0.0,
        3.0,
        SVector::zeros(),
        &tight("dopri5"),
    )
    .unwrap();
    assert_eq!(traj.events.len(), 1, "{:?}", traj.events);
    assert_eq!(traj.events[0].t, 1.0);
    assert_eq!(
        (traj.events[0].from, traj.events[0].to),
        (Phase::Stuck, Phase::Backward)
    );
    // Locked: (J1 + J2) ω̇ = T − (c1 + c2) ω from rest.
    let (j, c) = (p.j1 + p.j2, p.c1 + p.c2);
    let w1 = 10.0 / c * (1.0 - (-c / j).exp());
    let x_end = traj.x.last().unwrap();
    assert_close(
        x_end[0],
        w1 * (-(p.c1 / p.j1) * 2.0).exp(),
        1e-8,
        w1,
        "driver",
    );
    assert_close(
        x_end[1],
        w1 * (-(p.c2 / p.j2) * 2.0).exp(),
        1e-8,
        w1,
        "driven",
    );
}

/// Every combination of phases of `M`'s switching elements (and, for a lossy mesh, both
/// drive directions).
fn every_mode<M: Model<N>, const N: usize>() -> Vec<gearbox::SwitchMode> {
    let n = M::SWITCHES.len();
    let choices = [
        (Phase::Forward, true),
        (Phase::Forward, false),
        (Phase::Backward, true),
        (Phase::Backward, false),
        (Phase::Stuck, true),
        (Phase::Free, true),
    ];
    let mut out = Vec::new();
    let total = choices.len().pow(n as u32);
    for k in 0..total {
        let mut m = gearbox::SwitchMode::new(n);
        let mut r = k;
        for i in 0..n {
            let (ph, a) = choices[r % choices.len()];
            m.set_phase(i, ph);
            m.set_a_drives(i, a);
            r /= choices.len();
        }
        out.push(m);
    }
    out
}

/// The energy identity dE/dt = P_in − P_diss in every mode, at states on and off the stuck
/// elements' constraints (off them, a stuck element's constraint torque times its slip counts
/// as dissipated), a backlash's phase matching its deflection (its stored energy is that of
/// the deflection).
fn energy_in_every_mode<M: Model<N>, const N: usize>(m: M, states: &[[f64; N]], inputs: &[f64]) {
    let p = <M::Params as Default>::default().values();
    for mode in every_mode::<M, N>() {
        for x in states {
            let mut sv = vec![gearbox::SwitchValues::default(); M::SWITCHES.len()];
            m.switch_values(&p, x, inputs, &mode, &mut sv);
            let matches = M::SWITCHES.iter().zip(&sv).enumerate().all(|(i, (s, v))| {
                s.kind != gearbox::SwitchKind::Backlash
                    || gearbox::switching::natural_phase(s.kind, v.slip, 0.0, v.half_gap)
                        == mode.phase(i)
            });
            if !matches {
                continue;
            }
            let (r, scale) =
                gearbox::energy_residual_in(&m, &p, &SVector::from(*x), inputs, Some(&mode));
            assert!(
                r.abs() <= 1e-12 * scale.max(1e-300),
                "{} / {}: mode {:?} at {x:?}: residual {r:e} of {scale:e}",
                M::TRAIN,
                M::VARIANT,
                mode.phases()
            );
        }
    }
}

#[test]
fn the_energy_identity_holds_in_every_mode() {
    use gearbox::models::{backlash_pair, lossy_pair};
    // Clutch pair: speeds equal (on the stuck constraint) and apart.
    energy_in_every_mode(clutch_pair::Default, &[[30.0, 30.0], [50.0, -3.0]], &[60.0]);
    // Lossy pair: its one speed.
    energy_in_every_mode(lossy_pair::Lossy, &[[12.0], [-4.0], [0.0]], &[1.5, -2.0]);
    // Backlash pair: inside the gap, in contact either side.
    energy_in_every_mode(
        backlash_pair::Compliant,
        &[[3.0, 1.0, 0.0], [2.0, -1.0, 2.0e-4], [-1.0, 4.0, -2.5e-4]],
        &[5.0],
    );
    energy_in_every_mode(braked::Default, &[[0.0], [7.0]], &[12.0]);
    energy_in_every_mode(one_way::Default, &[[5.0, 5.0], [2.0, 6.0]], &[3.0]);
}

#[test]
fn linearisation_in_a_mode_is_on_the_modes_own_states() {
    use gearbox::models::lossy_pair::{self, Lossy};
    use gearbox::{EquilibriumOptions, consistent_equilibrium, linearize_mode};
    // Clutch pair at a torque the clutch holds: stuck, one state, (J_e + J_l) ω̇ = T − T_l0 − c_l ω.
    let p = clutch_pair::Params::default();
    let (eq, mode) = consistent_equilibrium(
        &clutch_pair::Default,
        &p,
        &[40.0],
        &EquilibriumOptions::default(),
    )
    .unwrap();
    assert_eq!(mode.phase(0), Phase::Stuck);
    assert_close(
        eq.x[0],
        (40.0 - p.t_l0) / p.c_l,
        1e-12,
        1.0,
        "equilibrium speed",
    );
    let lin = linearize_mode(
        &clutch_pair::Default,
        &p,
        &eq.x,
        &[40.0],
        "engine_speed",
        &mode,
    )
    .unwrap();
    assert_eq!(lin.states.len(), 1);
    let j = p.j_e + p.j_l;
    assert_close(lin.ss.a[(0, 0)], -p.c_l / j, 1e-14, 1.0, "A");
    assert_close(lin.ss.b[(0, 0)], 1.0 / j, 1e-14, 1.0, "B");
    // Slipping (engine faster): two states, the engine's free (its torque against the kinetic
    // capacity, no drag), the load's with its drag.
    let mut slipping = mode;
    slipping.set_phase(0, Phase::Forward);
    let x = SVector::from([100.0, 20.0]);
    let lin = linearize_mode(
        &clutch_pair::Default,
        &p,
        &x,
        &[40.0],
        "load_speed",
        &slipping,
    )
    .unwrap();
    assert_eq!(lin.states, vec![0, 1]);
    assert_eq!(lin.ss.a[(0, 0)], 0.0);
    assert_close(lin.ss.a[(1, 1)], -p.c_l / p.j_l, 1e-14, 1.0, "load pole");
    // The clutch torque output in the stuck mode: D is the share of the engine torque it
    // passes on, J_l/(J_e + J_l).
    let lin = linearize_mode(
        &clutch_pair::Default,
        &p,
        &eq.x,
        &[40.0],
        "clutch_torque",
        &mode,
    )
    .unwrap();
    assert_close(
        lin.ss.d[(0, 0)],
        p.j_l / j,
        1e-12,
        1.0,
        "D of the clutch torque",
    );
    // Lossy pair rolling with gear a driving: τ = (η J_a + J_b ρ²)/(η c_a + c_b ρ²).
    let q = lossy_pair::Params::default();
    let (eq, mode) =
        consistent_equilibrium(&Lossy, &q, &[2.0, 0.0], &EquilibriumOptions::default()).unwrap();
    assert!(mode.a_drives(0) && mode.phase(0) == Phase::Forward);
    let lin = linearize_mode(&Lossy, &q, &eq.x, &[2.0, 0.0], "speed_a", &mode).unwrap();
    let rho = q.r_a / q.r_b;
    let tau = (q.eta_f * q.j_a + q.j_b * rho * rho) / (q.eta_f * q.c_a + q.c_b * rho * rho);
    assert_close(lin.ss.a[(0, 0)], -1.0 / tau, 1e-12, 1.0, "lossy pole");
}
