//! Event detection: guards seen between a step's samples, events that agree between the
//! solvers, and no false events at a degenerate breakaway. A brief torque peak above a
//! stuck brake's capacity under a fast sine, a 0.1 ms loss of backlash contact inside one
//! explicit step, stick–slip under a sine, and a breakaway at the kinetic torque (zero slip
//! acceleration) against its closed-form time and slip.

use gearbox::models::clutch_pair;
use gearbox::nalgebra::SVector;
use gearbox::{EventKind, Method, Ode45Options, ParamSet, Signal, SimOptions, simulate};

use crate::common::assert_close;
use crate::switching::{braked, tight, with_tolerances};

#[test]
fn a_stuck_brake_sees_a_brief_torque_peak_above_its_capacity() {
    // Held, the disc's state is constant, so the solver's steps grow long; the torque
    // 1.02 T_s sin(2π t) exceeds the static capacity only for 6 % of each period, first at
    // t* = asin(1/1.02)/(2π). The guards are sampled finely enough to follow the sine.
    use braked::Default as Braked;
    let p = braked::Params::default();
    let v = p.values();
    let sine = Signal::Sine {
        offset: 0.0,
        amplitude: 1.02 * p.t_s,
        frequency: 1.0,
        phase: 0.0,
        start: 0.0,
    };
    let t_star = (1.0f64 / 1.02).asin() / (2.0 * std::f64::consts::PI);
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Braked,
            &v,
            std::slice::from_ref(&sine),
            0.0,
            1.0,
            SVector::zeros(),
            &tight(solver),
        )
        .unwrap();
        let first = traj
            .events
            .first()
            .unwrap_or_else(|| panic!("{solver}: the brake never broke away"));
        assert_eq!(
            first.kind,
            EventKind::Breakaway,
            "{solver}: {:?}",
            traj.events
        );
        assert_close(
            first.t,
            t_star,
            1e-10,
            1.0,
            &format!("{solver}: breakaway time"),
        );
    }
}

#[test]
fn stick_slip_under_a_sine_has_few_events_that_agree_between_solvers() {
    use clutch_pair::Default as Pair;
    let v = clutch_pair::Params::default().values();
    // The engine torque swings past the clutch's capacity both ways twice a second.
    let torque = Signal::Sine {
        offset: 20.0,
        amplitude: 200.0,
        frequency: 2.0,
        phase: 0.0,
        start: 0.0,
    };
    let mut runs = Vec::new();
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Pair,
            &v,
            std::slice::from_ref(&torque),
            0.0,
            3.0,
            SVector::zeros(),
            &with_tolerances(solver, 1e-12, 1e-12),
        )
        .unwrap();
        // At most four switches per period of the torque: no chattering.
        assert!(
            !traj.events.is_empty() && traj.events.len() <= 4 * 6,
            "{solver}: {} events",
            traj.events.len()
        );
        runs.push(
            traj.events
                .iter()
                .map(|e| (e.t, e.kind))
                .collect::<Vec<_>>(),
        );
    }
    for r in &runs[1..] {
        assert_eq!(r.len(), runs[0].len(), "{runs:?}");
        for ((ta, ka), (tb, kb)) in r.iter().zip(&runs[0]) {
            assert_eq!(ka, kb);
            assert!((ta - tb).abs() < 1e-8, "{ta} vs {tb}");
        }
    }
}

#[test]
fn a_brief_loss_of_contact_inside_one_step_is_found_by_every_solver() {
    use gearbox::models::backlash_pair;
    // A driven gear pair bouncing in its play: after its fifth impact the teeth separate for
    // 0.1 ms and strike again, shorter than one of dopri5's steps at these tolerances; the
    // deflection's samples at the step's ends and its middle are all in contact. The
    // reference is ode45 with its step capped at 5 µs, every sample inside the gap.
    let p = backlash_pair::Params {
        j1: 0.011755931162094344,
        r1: 0.07534139422226967,
        r2: 0.04398138193621315,
        k: 8407927.600768147,
        c: 403.27095573445854,
        b: 0.0008923919577989658,
        b2: 0.03781562501539867,
        ..backlash_pair::Params::default()
    };
    let v = p.values();
    let torque = [Signal::Constant(22.11397621273072)];
    let run = |opts: &SimOptions| {
        simulate(
            &backlash_pair::Compliant,
            &v,
            &torque,
            0.0,
            0.05,
            SVector::zeros(),
            opts,
        )
        .unwrap()
        .events
        .iter()
        .map(|e| (e.t, e.kind))
        .collect::<Vec<_>>()
    };
    let reference = run(&SimOptions {
        method: Method::Ode45(Ode45Options {
            rtol: 1e-10,
            atol: 1e-14,
            max_step: Some(5e-6),
            ..Ode45Options::default()
        }),
        ..SimOptions::default()
    });
    let gaps: Vec<f64> = reference
        .windows(2)
        .filter(|w| w[0].1 == EventKind::Release && w[1].1 == EventKind::Contact)
        .map(|w| w[1].0 - w[0].0)
        .collect();
    assert!(
        gaps.iter().any(|&g| g < 2e-4),
        "the reference has no brief gap: {reference:?}"
    );
    for (solver, points) in [("ode45", 3), ("dopri5", 3), ("dopri5", 0), ("stiff", 3)] {
        let events = run(&SimOptions {
            guard_points: points,
            ..with_tolerances(solver, 1e-8, 1e-12)
        });
        assert_eq!(
            events.len(),
            reference.len(),
            "{solver} with {points} interior samples: {events:?}"
        );
        for ((ta, ka), (tb, kb)) in events.iter().zip(&reference) {
            assert_eq!(ka, kb, "{solver}");
            assert!((ta - tb).abs() < 1e-7, "{solver}: {ta} vs {tb}");
        }
    }
}

#[test]
fn a_breakaway_at_the_kinetic_capacity_slides_on_without_a_false_lock() {
    use clutch_pair::Default as Pair;
    // The static capacity below the kinetic one: the clutch holds up to the kinetic torque
    // and breaks away there with zero slip acceleration (the kinetic torque it then
    // transmits is the torque it held), so the slip grows from zero as (t − t*)², slower
    // than any solver's error at first. Stuck, it transmits T_c = (J_l T_e + J_e T_l)/(J_e +
    // J_l); under T_e = ρ t it reaches t_k at t* = ((J_e + J_l) t_k − J_e T_l)/(J_l ρ), and
    // after it the slip is ρ (t − t*)² / (2 J_e).
    let p = clutch_pair::Params {
        c_l: 0.0,
        t_s: 60.0,
        ..clutch_pair::Params::default()
    };
    let v = p.values();
    let rho = 200.0;
    let t_star = ((p.j_e + p.j_l) * p.t_k - p.j_e * p.t_l0) / (p.j_l * rho);
    let t_end = 1.0;
    assert!(t_star < t_end);
    let ramp = Signal::Ramp {
        start: 0.0,
        end: 10.0,
        from: 0.0,
        to: 10.0 * rho,
    };
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &Pair,
            &v,
            std::slice::from_ref(&ramp),
            0.0,
            t_end,
            SVector::from([10.0, 10.0]),
            &with_tolerances(solver, 1e-8, 1e-12),
        )
        .unwrap();
        let kinds: Vec<EventKind> = traj.events.iter().map(|e| e.kind).collect();
        assert_eq!(kinds, [EventKind::Breakaway], "{solver}: {:?}", traj.events);
        assert_close(traj.events[0].t, t_star, 1e-9, 1.0, "breakaway time");
        let x = traj.x.last().unwrap();
        let slip = rho * (t_end - t_star).powi(2) / (2.0 * p.j_e);
        assert_close(x[0] - x[1], slip, 1e-6, slip, "slip at the end");
    }
}

#[test]
fn a_weak_clutch_breaking_away_in_a_driveline_slides_on_in_every_solver() {
    use gearbox::models::launch;
    // The launch driveline with a lightly engaged clutch whose static capacity is below its
    // kinetic one (so it breaks away at the kinetic torque, with zero slip acceleration).
    // A parameter set of the property tests, where the stiff solver's interpolant once put
    // the slip a rounding below zero right after the breakaway, and the clutch was taken
    // as locked again and held a torque above its capacity for the rest of the run.
    let p = launch::Params {
        j_cd: 0.006263311923971949,
        c_static: 0.887132567890384,
        k_c: 1412.7120620440699,
        c_c: 1.4487273006067538,
        j_g2: 0.0011527288515832113,
        k_p: 4742.216965920918,
        j_fp: 0.0028791238611231523,
        r_fp: 0.01611418747557038,
        r_fr: 0.033734014543269075,
        j_sg: 0.0016963484105619723,
        j_v: 174.29182470708986,
        c_a: 0.018167852451903072,
        ..launch::Params::default()
    };
    let v = p.values();
    let inputs = [
        Signal::Constant(35.940218560499),
        Signal::Constant(0.10765106169164596),
    ];
    let mut ends = Vec::new();
    for solver in ["ode45", "dopri5", "stiff"] {
        let traj = simulate(
            &launch::Open,
            &v,
            &inputs,
            0.0,
            0.05,
            SVector::zeros(),
            &with_tolerances(solver, 1e-8, 1e-12),
        )
        .unwrap();
        let kinds: Vec<EventKind> = traj.events.iter().map(|e| e.kind).collect();
        assert_eq!(kinds, [EventKind::Breakaway], "{solver}: {:?}", traj.events);
        ends.push(*traj.x.last().unwrap());
    }
    for x in &ends[1..] {
        for i in 0..x.len() {
            assert_close(x[i], ends[0][i], 1e-6, ends[0].amax(), "final state");
        }
    }
}
