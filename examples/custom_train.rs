//! The README's worked example: a program that depends on the facade `gearbox` alone
//! declares a new gear train, reads its generated equations, checks them against a hand
//! derivation, switches the mesh to compliant, and simulates, linearises, takes the Bode
//! plot and sweeps a parameter.
//!
//! `cargo run --release --example custom_train` (run by CI). Given arguments, the program is the
//! `gearbox` command for its own train instead (`gearbox::cli::main` over its catalog):
//! `cargo run --release --example custom_train -- simulate drive --variant compliant --solver stiff`.

use gearbox::nalgebra::SVector;
use gearbox::{
    EquilibriumOptions, Model, Ode45Options, ParamSet, Plant, RodasOptions, TransferFunction,
    VerifyOptions, bode, dominant, equilibrium, gear_train, linearize, log_grid, ode45,
    report_metrics, rodas, verify_rhs,
};

gear_train! {
    /// A motor, a single-stage reduction and a flexible shaft to a propeller.
    pub train drive {
        /// Motor inertia [kg·m²]
        param j_m = 0.01;
        /// Pinion radius [m]
        param r_p = 0.02;
        /// Gear radius [m]
        param r_g = 0.08;
        /// Gear inertia [kg·m²]
        param j_g = 0.05;
        /// Shaft stiffness [N·m/rad]
        param k_s = 400.0;
        /// Propeller inertia [kg·m²]
        param j_p = 0.5;
        /// Propeller drag [N·m·s²/rad²]
        param c_d = 0.002;
        /// Motor bearing damping [N·m·s/rad]
        param b_m = 0.001;
        /// Mesh contact stiffness [N/m]
        param k_c = 2.0e8;
        /// Mesh contact damping [N·s/m]
        param c_c = 300.0;

        /// Motor torque [N·m]
        input t_m;

        body motor { inertia: j_m }
        body gear { inertia: j_g }
        body prop { inertia: j_p }
        damper motor -> ground { damping: b_m }
        mesh reduction: motor(r_p) -> gear(r_g) { rigid, compliant { stiffness: k_c, damping: c_c } }
        shaft shaft: gear -> prop { stiffness: k_s }
        friction drag: prop = |w| c_d * w * w.abs();
        torque t_m -> motor;

        /// Shaft twist [rad]
        output twist = angle(gear) - angle(prop);
        /// Propeller speed [rad/s]
        output prop_speed = speed(prop);
    }
}

gearbox::catalog! {
    /// The trains of this program, for the command line.
    pub struct Trains { drive }
}

fn main() -> std::process::ExitCode {
    if std::env::args().len() > 1 {
        return gearbox::cli::main(Trains);
    }
    let params = drive::Params::default();
    params.validate().expect("defaults are valid");
    let p = params.values();

    /* 1. The generated equations. */
    let e = drive::Rigid.equations();
    println!("drive / rigid, states {:?}", drive::Rigid::STATES);
    for d in e.definitions.iter().chain(e.derivatives) {
        println!("  {d}");
    }

    /* 2. Check them against a derivation by hand. With ρ = r_p/r_g and the motor as the
     * cluster's representative, M = j_m + j_g ρ², the shaft deflection q3 = θ_gear − θ_prop:
     *   M q1' = t_m − b_m q1 − ρ k_s q3
     *   j_p q2' = k_s q3 − c_d q2 |q2|
     *   q3' = ρ q1 − q2                                                                   */
    // The parameters by name (the typed `drive::Params`), the states and the input by the
    // variant's generated index constants.
    use drive::Rigid as R;
    let hand = |p: &drive::Params, x: &[f64; 3], u: &[f64]| {
        let (q1, q2, q3) = (x[R::SPEED_MOTOR], x[R::SPEED_PROP], x[R::DEFLECTION_SHAFT]);
        let rho = p.r_p / p.r_g;
        let m = p.j_m + p.j_g * rho * rho;
        let mut f = [0.0; 3];
        f[R::SPEED_MOTOR] = (u[R::INPUT_T_M] - p.b_m * q1 - rho * p.k_s * q3) / m;
        f[R::SPEED_PROP] = (p.k_s * q3 - p.c_d * q2 * q2.abs()) / p.j_p;
        f[R::DEFLECTION_SHAFT] = rho * q1 - q2;
        f
    };
    let report = verify_rhs(&drive::Rigid, hand, &VerifyOptions::default()).expect("valid options");
    println!("{report}");
    report
        .ok()
        .expect("the generated equations equal the hand derivation");

    /* 3. Simulate a step of 0.5 N·m with MATLAB's ode45 defaults, and the report's metrics. */
    let plant = Plant::new(drive::Rigid, p.clone(), vec![0.5]);
    let sol =
        ode45(&plant, 0.0, 2.0, SVector::zeros(), &Ode45Options::matlab()).expect("simulation");
    let twist: Vec<f64> = sol.x.iter().map(|x| x[2]).collect();
    let m = report_metrics(&sol.t, &twist).expect("metrics");
    println!(
        "step 0.5 N·m: {} steps, twist steady {:.4e} rad, overshoot {:.4e}, period {:.4} s",
        sol.stats.steps, m.steady_state, m.overshoot, m.period
    );

    /* 4. Linearise at the equilibrium under 0.5 N·m: transfer function, dominant pole. */
    let eq = equilibrium(
        &drive::Rigid,
        &params,
        &[0.5],
        &EquilibriumOptions::default(),
    )
    .expect("equilibrium");
    let ss = linearize(&drive::Rigid, &params, &eq.x, &[0.5], "twist").expect("linearisation");
    let tf = TransferFunction::from_state_space(&ss).expect("transfer function");
    let d = dominant(tf.poles()).expect("poles");
    println!(
        "equilibrium {:?}; dominant pole {:.3} ± {:.3}i (wn {:.3} rad/s, zeta {:.4})",
        eq.x.as_slice(),
        d.pole.re,
        d.pole.im.abs(),
        d.wn,
        d.zeta
    );
    // At rest in steady rotation the shaft carries what the bearing leaves of the torque,
    // reflected through the gears: ρ k_s q3 = t_m − b_m Ω_motor, and the drag takes it:
    // k_s q3 = c_d Ω_prop², with Ω_prop = ρ Ω_motor.
    let (om, q3) = (eq.x[0], eq.x[2]);
    assert!((0.25 * 400.0 * q3 - (0.5 - 0.001 * om)).abs() < 1e-12);
    assert!((400.0 * q3 - 0.002 * (0.25 * om).powi(2)).abs() < 1e-12);

    /* 5. The Bode plot of the twist channel and its resonance. */
    let b = bode(&tf, &log_grid(1.0, 1000.0, 300).expect("grid")).expect("bode");
    for pk in &b.peaks {
        println!("resonance at {:.3} rad/s, {:.1} dB", pk.w, pk.mag_db);
    }

    /* 6. Switch the mesh to compliant: same declaration, the `Compliant` variant, stiff. */
    let plant = Plant::new(drive::Compliant, p.clone(), vec![0.5]);
    let stiff = rodas(
        &plant,
        0.0,
        2.0,
        SVector::zeros(),
        &RodasOptions::with_tolerances(1e-6, 1e-10),
    )
    .expect("stiff run");
    let last = stiff.x.last().expect("points");
    println!(
        "compliant mesh: {} steps, final twist {:.4e} rad (rigid {:.4e})",
        stiff.stats.steps,
        last[3],
        twist.last().copied().unwrap_or(f64::NAN)
    );

    /* 7. Sweep the shaft stiffness: the shaft mode rises as √k_s. */
    for k_s in [100.0, 400.0, 1600.0] {
        let mut sp = params.clone();
        sp.k_s = k_s;
        let modes = gearbox::undamped_modes(
            &drive::Rigid.structure(&sp.values()),
            gearbox::Normalization::MaxAbs,
        )
        .expect("modes");
        let w = modes.modes.iter().map(|m| m.omega).fold(0.0, f64::max);
        println!("k_s = {k_s:>6}: shaft mode {w:.3} rad/s");
    }
    std::process::ExitCode::SUCCESS
}
