//! The performance measurements of `gearbox bench` and `cargo bench --bench solvers`: the
//! same workloads, timed in-process as medians over repeated runs.
//!
//! Every workload returns a value that depends on its whole computation, passed through
//! [`std::hint::black_box`] so nothing is optimised away.

use std::hint::black_box;
use std::time::{Duration, Instant};

use nalgebra::SVector;

use gearbox_core::{
    Dopri5Options, JacobianPlan, Model, Ode45Options, OdeSystem, ParamSet, Plant, RodasOptions,
    dopri5, jacobian_x, ode45, rodas, sparse_jacobian,
};
use gearbox_models::tiltrotor::{Compliant, Params, Rigid};

use crate::study;

/// One named workload.
pub struct Workload {
    /// Name (stable: scripts read it).
    pub name: &'static str,
    /// What it measures.
    pub what: &'static str,
    /// Runs it once; the result is folded so the work cannot be skipped.
    pub run: Box<dyn FnMut() -> f64>,
}

/// The workloads, in a fixed order. `figures` adds the report with its figures, when the
/// caller can render them (the facade's `report_with_figures`).
pub fn workloads() -> Vec<Workload> {
    let p = Params::default().values();
    let q = [0.3, 0.01, 0.6];
    let x = SVector::from(q);
    let mut v: Vec<Workload> = Vec::new();
    {
        let p = p.clone();
        v.push(Workload {
            name: "rhs_rigid",
            what: "one f64 right-hand side of the rigid tiltrotor",
            // The whole result through black_box: a closure reading one entry lets the
            // optimiser drop the others' work when it inlines the call.
            run: Box::new(move || {
                black_box(Rigid.rhs(black_box(&p), black_box(&q), black_box(&[2.0])))[2]
            }),
        });
    }
    {
        let p = p.clone();
        let mut x = q;
        v.push(Workload {
            name: "rhs_rigid_chained",
            what: "one f64 right-hand side whose input depends on the previous one's output, as in a solver's stages (latency, not throughput)",
            run: Box::new(move || {
                let f = Rigid.rhs(black_box(&p), &x, &[2.0]);
                // x ← x + 1e-12·f keeps the state bounded while making each call wait for the last.
                for i in 0..3 {
                    x[i] += 1e-12 * f[i];
                }
                x[2]
            }),
        });
    }
    {
        let p = p.clone();
        v.push(Workload {
            name: "jacobian_rigid",
            what: "the exact dual-number 3×3 Jacobian of the rigid tiltrotor",
            run: Box::new(move || {
                // All nine entries kept (see rhs_rigid).
                black_box(jacobian_x(&Rigid, black_box(&p), black_box(&x), black_box(&[2.0])).1)
                    [(2, 2)]
            }),
        });
    }
    for (name, tm) in [("ode45_report_tm2", 2.0), ("ode45_report_tm30", 30.0)] {
        let p = p.clone();
        v.push(Workload {
            name,
            what: "the report's ode45 run (MATLAB defaults, [0, 5], Refine 4)",
            run: Box::new(move || {
                let plant = Plant::new(Rigid, p.clone(), vec![tm]);
                ode45(&plant, 0.0, 5.0, SVector::zeros(), &Ode45Options::matlab())
                    .map_or(f64::NAN, |s| s.x[s.x.len() - 1][1])
            }),
        });
    }
    {
        let p = p.clone();
        v.push(Workload {
            name: "dopri5_rigid_rtol1e-10",
            what: "dopri5 at rtol 1e-10 on the rigid tiltrotor, Tm = 30, [0, 5]",
            run: Box::new(move || {
                let plant = Plant::new(Rigid, p.clone(), vec![30.0]);
                let o = Dopri5Options {
                    dense_output: false,
                    ..Dopri5Options::with_tolerances(1e-10, 1e-12)
                };
                dopri5(&plant, 0.0, 5.0, SVector::zeros(), &o)
                    .map_or(f64::NAN, |s| s.x[s.x.len() - 1][1])
            }),
        });
    }
    {
        let p = p.clone();
        v.push(Workload {
            name: "dopri5_compliant_k1e8",
            what: "dopri5 on the compliant tiltrotor, k_mesh = 1e8, Tm = 30, [0, 5], rtol 1e-6, atol 1e-10",
            run: Box::new(move || {
                let plant = Plant::new(Compliant, p.clone(), vec![30.0]);
                let o = Dopri5Options { dense_output: false, stiffness_check: None, ..Dopri5Options::with_tolerances(1e-6, 1e-10) };
                dopri5(&plant, 0.0, 5.0, SVector::zeros(), &o).map_or(f64::NAN, |s| s.x[s.x.len() - 1][3])
            }),
        });
    }
    {
        let p = p.clone();
        v.push(Workload {
            name: "stiff_compliant_k1e8",
            what: "the stiff solver (Rodas4, exact Jacobian) on the same run",
            run: Box::new(move || {
                let plant = Plant::new(Compliant, p.clone(), vec![30.0]);
                let o = RodasOptions {
                    dense_output: false,
                    ..RodasOptions::with_tolerances(1e-6, 1e-10)
                };
                rodas(&plant, 0.0, 5.0, SVector::zeros(), &o)
                    .map_or(f64::NAN, |s| s.x[s.x.len() - 1][3])
            }),
        });
    }
    {
        // The spur pair's periodic orbit at 1500 rpm (one mesh period, 500 Hz) and its DTE
        // over 31 speeds, 1000–30000 rpm, continued from speed to speed.
        let sp = gearbox_models::spur_pair::Params::default().values();
        let mesh = gearbox_models::spur_pair::Compliant;
        let opts = gearbox_core::DteOptions::default();
        let omega = <gearbox_models::spur_pair::Params as ParamSet>::INFO
            .iter()
            .position(|i| i.name == "omega")
            .unwrap_or(0);
        let force = mesh.output_index("mesh_force");
        {
            let (sp, opts) = (sp.clone(), opts.clone());
            v.push(Workload {
                name: "periodic_spur_pair",
                what: "one shooting solve of the spur pair's orbit (4 states, the mesh phase cyclic), from its frozen-phase guess",
                run: Box::new(move || {
                    let plant = Plant::new(mesh, sp.clone(), vec![10.0]);
                    let guess = gearbox_core::frozen_state(&mesh, &sp, &[10.0], &[3]);
                    let period = gearbox_core::Period::Cyclic {
                        state: 3,
                        advance: std::f64::consts::TAU,
                        guess: 2e-3,
                    };
                    gearbox_core::shoot(&plant, period, 0.0, guess, &opts.shooting)
                        .map_or(f64::NAN, |o| o.x0[2])
                }),
            });
        }
        v.push(Workload {
            name: "dte_spur_pair_31",
            what: "the spur pair's DTE curve: 31 mean speeds, 1000-30000 rpm, orbits, Floquet multipliers and 256-sample harmonics",
            run: Box::new(move || {
                let speeds: Vec<f64> = (0..31)
                    .map(|i| (1000.0 + 29000.0 * i as f64 / 30.0) * std::f64::consts::TAU / 60.0)
                    .collect();
                let row = [(2usize, 1.0)];
                gearbox_core::dte_sweep(&mesh, &sp, &[10.0], 20.0, 3, omega, &row, force, &speeds, &opts)
                    .iter()
                    .filter_map(|(_, r)| r.as_ref().ok().map(|p| p.amplitude))
                    .sum()
            }),
        });
    }
    shaft_workloads(&mut v, gearbox_models::shaft200::Default, SHAFT200);
    shaft_workloads(&mut v, gearbox_models::shaft1000::Default, SHAFT1000);
    v.push(Workload {
        name: "report_figures",
        what: "the report computation with its figures and report.md rendered in memory",
        run: Box::new(|| {
            let params = Params::default();
            study::run(&params)
                .ok()
                .and_then(|s| {
                    let figs = crate::figures::report_figures(&s, &params).ok()?;
                    Some(
                        (crate::figures::report_markdown(&s, &figs).len()
                            + figs.iter().map(|f| f.svg.len()).sum::<usize>())
                            as f64,
                    )
                })
                .unwrap_or(f64::NAN)
        }),
    });
    for (name, threads, what) in [
        (
            "montecarlo_tiltrotor_100k",
            gearbox_core::parallel::available_threads(),
            "`gearbox montecarlo tiltrotor --samples 100000`: the report's ode45 step (Tm = 2), equilibrium and modes at Tm = 1, every parameter ±5 % uniform, all cores",
        ),
        (
            "montecarlo_tiltrotor_100k_serial",
            1,
            "the same 100 000 samples on one thread",
        ),
    ] {
        v.push(Workload {
            name,
            what,
            run: Box::new(move || montecarlo_tiltrotor(100_000, threads)),
        });
    }
    v.push(Workload {
        name: "report_tables",
        what: "the whole report computation (Tables 2-4 and the corrected analysis), no figures",
        run: Box::new(|| study::run(&Params::default()).map_or(f64::NAN, |s| s.table2.tm_2.period)),
    });
    v
}

/// Names and descriptions of one shaft model's workloads.
struct ShaftNames {
    rhs: (&'static str, &'static str),
    jacobian: (&'static str, &'static str),
    step: (&'static str, &'static str),
}

const SHAFT200: ShaftNames = ShaftNames {
    rhs: (
        "rhs_shaft200",
        "one f64 right-hand side of shaft200 (a 200-lump chain, 403 states)",
    ),
    jacobian: (
        "jacobian_shaft200",
        "the exact sparse Jacobian of shaft200 (its pattern coloured: one dual pass)",
    ),
    step: (
        "stiff_step_shaft200",
        "one Rodas4 step of shaft200 given its Jacobian: the banded LU of the iteration matrix and the six stages",
    ),
};

const SHAFT1000: ShaftNames = ShaftNames {
    rhs: (
        "rhs_shaft1000",
        "one f64 right-hand side of shaft1000 (a 1000-lump chain, 2003 states)",
    ),
    jacobian: (
        "jacobian_shaft1000",
        "the exact sparse Jacobian of shaft1000 (its pattern coloured: one dual pass)",
    ),
    step: (
        "stiff_step_shaft1000",
        "one Rodas4 step of shaft1000 given its Jacobian: the banded LU of the iteration matrix and the six stages",
    ),
};

/// A state of a shaft model away from rest: speeds near 10 rad/s, small twists.
fn shaft_state<const N: usize>() -> SVector<f64, N> {
    SVector::from_fn(|i, _| {
        let s = (i as f64 * 0.7).sin();
        if i < N / 2 + 1 { 10.0 + s } else { 1e-4 * s }
    })
}

/// The rhs, sparse Jacobian and banded stiff step of a shaft model (motor torque 50 N·m).
fn shaft_workloads<M: Model<N>, const N: usize>(v: &mut Vec<Workload>, m: M, names: ShaftNames) {
    let p = M::Params::default().values();
    let u = [50.0];
    let x = Box::new(shaft_state::<N>());
    let Some(plan) = JacobianPlan::of::<M, N>() else {
        return;
    };
    {
        let (p, x) = (p.clone(), x.clone());
        v.push(Workload {
            name: names.rhs.0,
            what: names.rhs.1,
            run: Box::new(move || m.rhs(black_box(&p), black_box(&x.data.0[0]), black_box(&u))[1]),
        });
    }
    {
        let (p, x) = (p.clone(), x.clone());
        let mut values = vec![0.0; plan.pattern.nnz()];
        v.push(Workload {
            name: names.jacobian.0,
            what: names.jacobian.1,
            run: Box::new(move || {
                sparse_jacobian(&m, black_box(&p), black_box(&x), &u, plan, &mut values);
                values[values.len() / 2]
            }),
        });
    }
    let plant = Plant::new(m, p.clone(), u.to_vec());
    let f0 = Box::new(plant.rhs(0.0, &x));
    let mut values = vec![0.0; plan.pattern.nnz()];
    sparse_jacobian(&m, &p, &x, &u, plan, &mut values);
    v.push(Workload {
        name: names.step.0,
        what: names.step.1,
        run: Box::new(move || {
            rodas::step_banded(&plant, 0.0, black_box(&x), &f0, plan, &values, None, 1e-4)
                .map_or(f64::NAN, |s| s.y_new[1])
        }),
    });
}

/// `gearbox montecarlo tiltrotor --samples N --threads T`'s computation (seed 1): the mean
/// steady-state twist, NaN if the study fails.
pub fn montecarlo_tiltrotor(samples: usize, threads: usize) -> f64 {
    let base = Params::default();
    let spec = gearbox_core::StepSpec {
        step: vec![study::TORQUES[0]],
        at: vec![study::TM_EQ],
        t_end: study::T_END,
        output: Rigid.output_index("twist").unwrap_or(0),
        method: gearbox_core::Method::Ode45(Ode45Options::matlab()),
        mode: Default::default(),
    };
    let vary = gearbox_core::montecarlo::vary_all(&base, 0.05);
    let opts = gearbox_core::MonteCarloOptions::new(samples, 1, threads);
    gearbox_core::monte_carlo(&Rigid, &base, &vary, &spec, &opts)
        .map_or(f64::NAN, |m| m.stats[0].mean)
}

/// A measurement: the median of `runs` timed runs.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Measurement {
    /// Workload name.
    pub name: &'static str,
    /// What it measures.
    pub what: &'static str,
    /// Median time of one run (ns).
    pub median_ns: f64,
    /// Number of timed runs (batches for fast workloads).
    pub runs: usize,
}

/// Time `f`: batches long enough to be timed (≥ 20 µs each), repeated until `budget` is
/// spent (at least 11 batches); the median batch time divided by the batch size. A workload
/// whose single warm-up run already takes the whole budget (a Monte Carlo study of a
/// second) is not repeated: that run is the measurement (`runs` 1).
pub fn measure(
    name: &'static str,
    what: &'static str,
    f: &mut dyn FnMut() -> f64,
    budget: Duration,
) -> Measurement {
    // Warm up, and size the batch.
    let mut batch = 1usize;
    loop {
        let t0 = Instant::now();
        for _ in 0..batch {
            black_box(f());
        }
        let took = t0.elapsed();
        if batch == 1 && took >= budget {
            return Measurement {
                name,
                what,
                median_ns: took.as_secs_f64() * 1e9,
                runs: 1,
            };
        }
        if took >= Duration::from_micros(20) || batch >= 1 << 24 {
            break;
        }
        batch *= 2;
    }
    let start = Instant::now();
    let mut times = Vec::new();
    while times.len() < 11 || (start.elapsed() < budget && times.len() < 100_000) {
        let t0 = Instant::now();
        for _ in 0..batch {
            black_box(f());
        }
        times.push(t0.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    times.sort_by(f64::total_cmp);
    Measurement {
        name,
        what,
        median_ns: times[times.len() / 2],
        runs: times.len() * batch,
    }
}

/// Solver statistics needed for the derived ratios: rhs evaluations of each ode45 report run.
pub fn ode45_rhs_evals(tm: f64) -> usize {
    let plant = Plant::new(Rigid, Params::default().values(), vec![tm]);
    ode45(&plant, 0.0, 5.0, SVector::zeros(), &Ode45Options::matlab())
        .map_or(0, |s| s.stats.rhs_evals)
}
