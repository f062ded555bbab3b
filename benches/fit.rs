//! Calibration with the exact residual Jacobian (trajectory sensitivities, one stiff solve
//! per evaluation) against the same fit with central-difference gradients (`1 + 2P`
//! solves per evaluation), side by side: the rigid tiltrotor's `k1` and `b1` fitted from
//! (600, 20) to a noisy 30 N·m step of the twist (300 samples over 3 s, σ = 6e-4 rad,
//! seeded). Before timing, each fit's simulations and evaluations are printed.
//!
//! `cargo bench --bench fit`

use criterion::{Criterion, criterion_group, criterion_main};
use gearbox::models::tiltrotor::{Params, Rigid};
use gearbox::nalgebra::SVector;
use gearbox::{
    Calibration, CalibrationOptions, Gradient, Measurement, Method, Model, ParamSet, RodasOptions,
    Signal, SimOptions, Transform, calibrate, simulate,
};
use std::hint::black_box;

/// SplitMix64, then Box–Muller: a seeded standard normal sequence.
fn normals(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (u1, u2) = (next().max(1e-300), next());
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect()
}

fn data() -> Measurement {
    let p = Params::default().values();
    let opts = SimOptions {
        method: Method::Rodas(RodasOptions::with_tolerances(1e-10, 1e-13)),
        ..SimOptions::default()
    };
    let traj = simulate(
        &Rigid,
        &p,
        &[Signal::Constant(30.0)],
        0.0,
        3.0,
        SVector::zeros(),
        &opts,
    )
    .expect("the reference run");
    let twist = Rigid.output_index("twist").expect("twist");
    let t: Vec<f64> = (1..=300).map(|i| 0.01 * i as f64).collect();
    let noise = normals(2026, t.len());
    let y = t
        .iter()
        .zip(&noise)
        .map(|(&ti, n)| {
            let x = traj.sample(ti).expect("inside the run").0;
            Rigid.output(twist, &p, &x.data.0[0]) + 6e-4 * n
        })
        .collect();
    Measurement { t, y }
}

fn fit(data: &Measurement, gradient: Gradient) -> Calibration {
    let mut p0 = Params::default().values();
    let (k1, b1) = (
        Params::index_of("k1").expect("k1"),
        Params::index_of("b1").expect("b1"),
    );
    p0[k1] = 600.0;
    p0[b1] = 20.0;
    calibrate(
        &Rigid,
        &p0,
        &[Signal::Constant(30.0)],
        0.0,
        data,
        Rigid.output_index("twist").expect("twist"),
        &[k1, b1],
        &[Transform::Log, Transform::Log],
        &CalibrationOptions {
            gradient,
            ..CalibrationOptions::default()
        },
    )
    .expect("the fit")
}

fn bench(c: &mut Criterion) {
    let d = data();
    for (name, g) in [
        ("exact", Gradient::Exact),
        ("central", Gradient::CentralDifference(1e-6)),
    ] {
        let r = fit(&d, g);
        eprintln!(
            "fit_tiltrotor_{name}: k1 = {:.3}, b1 = {:.4}, {} iterations, {} evaluations, {} simulations",
            r.fit.p[0], r.fit.p[1], r.fit.iterations, r.fit.evaluations, r.simulations
        );
    }
    let mut g = c.benchmark_group("fit");
    g.sample_size(20);
    g.bench_function("fit_tiltrotor_exact", |b| {
        b.iter(|| fit(black_box(&d), Gradient::Exact))
    });
    g.bench_function("fit_tiltrotor_central", |b| {
        b.iter(|| fit(black_box(&d), Gradient::CentralDifference(1e-6)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
