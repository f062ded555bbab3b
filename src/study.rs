//! The report's study (Sections 4–6) reproduced with the report-compatible methods, and
//! the corrected analysis beside it.
//!
//! Report-compatible: `ode45` with MATLAB's defaults from rest, the report's
//! `compute_metrics` (mean of the last 11 samples, max − steady, mean `findpeaks` spacing),
//! the linearisation at Tm_eq = 1 with the report's output matrix, `step(T*sys, 5)` on
//! MATLAB's grid, `tf`, `pole`, `zero`, and its dominant-pole pick.
//!
//! Corrected: the twist output `C = [0 1 0]`; steps applied as deviations from the
//! operating point; the dominant pole closest to the imaginary axis; steady states from the
//! equilibrium solve; periods from successive maxima of a tight-tolerance dense solution.

use nalgebra::{DMatrix, SVector};
use serde::Serialize;

use gearbox_core::{
    AccurateOptions, AnalysisError, Bode, Dopri5Options, EquilibriumOptions, Model, Ode45Options,
    ParamSet, Plant, PoleDamping, SolveError, StateSpace, TransferFunction, accurate_with_slope,
    dominant, dominant_by_report_method, dopri5, equilibrium, linearize, ode45, refine_grid,
    report_metrics, report_step,
};
use gearbox_models::tiltrotor::{Params, Rigid};

/// The report's step torques (N·m) and operating point.
pub const TORQUES: [f64; 2] = [2.0, 30.0];
/// The report's linearisation torque Tm_eq (N·m).
pub const TM_EQ: f64 = 1.0;
/// The report's time span (s).
pub const T_END: f64 = 5.0;

/// Why the study could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A parameter is invalid.
    #[error(transparent)]
    Param(#[from] gearbox_core::ParamError),
    /// A solver failed.
    #[error("simulation at Tm = {torque} N·m failed: {source}")]
    Solve {
        /// The step torque.
        torque: f64,
        /// The solver's error.
        source: SolveError,
    },
    /// A linear-analysis step failed.
    #[error("{what}: {source}")]
    Analysis {
        /// Which step.
        what: &'static str,
        /// The error.
        source: AnalysisError,
    },
}

fn analysis(what: &'static str) -> impl FnOnce(AnalysisError) -> StudyError {
    move |source| StudyError::Analysis { what, source }
}

/// The three numbers of the report's `compute_metrics`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Mean of the last 11 samples (rad).
    pub steady_state: f64,
    /// Maximum minus steady state (rad).
    pub overshoot: f64,
    /// Mean spacing of the `findpeaks` peaks (s); NaN below two peaks.
    pub period: f64,
}

/// Solver statistics of one report run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RunStats {
    /// Output points.
    pub points: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub failed: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

/// Table 2 (and the nonlinear columns of Table 3).
#[derive(Clone, Debug, Serialize)]
pub struct Table2 {
    /// Tm = 2 N·m.
    pub tm_2: Metrics,
    /// Tm = 30 N·m.
    pub tm_30: Metrics,
}

/// One torque of Table 3.
#[derive(Clone, Debug, Serialize)]
pub struct Table3Column {
    /// The nonlinear model (= Table 2).
    pub nonlinear: Metrics,
    /// The report's linear model: `step(T*sys, 5)` with its output matrix.
    pub linear: Metrics,
}

/// Table 3.
#[derive(Clone, Debug, Serialize)]
pub struct Table3 {
    /// Tm = 2 N·m.
    pub tm_2: Table3Column,
    /// Tm = 30 N·m.
    pub tm_30: Table3Column,
}

/// A complex number for JSON.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl From<nalgebra::Complex<f64>> for Complex {
    fn from(z: nalgebra::Complex<f64>) -> Self {
        Complex { re: z.re, im: z.im }
    }
}

/// Numerator and denominator coefficients, highest power first.
#[derive(Clone, Debug, Serialize)]
pub struct Tf {
    /// Numerator.
    pub num: Vec<f64>,
    /// Denominator.
    pub den: Vec<f64>,
}

/// Table 4: the report's transfer-function analysis, its own pick of the dominant pole.
#[derive(Clone, Debug, Serialize)]
pub struct Table4 {
    /// The transfer function of the report's channel.
    pub tf: Tf,
    /// Its poles.
    pub poles: Vec<Complex>,
    /// Its zeros (exact zeros shown as 0).
    pub zeros: Vec<Complex>,
    /// ωn of the pole the report picked (first after sorting by real part).
    pub natural_frequency: f64,
    /// ζ of that pole.
    pub damping_ratio: f64,
}

/// A pole with its natural frequency and damping ratio.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Pole {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// Natural frequency |p| (rad/s).
    pub wn: f64,
    /// Damping ratio −Re p/|p|.
    pub zeta: f64,
}

impl From<PoleDamping> for Pole {
    fn from(p: PoleDamping) -> Self {
        Pole {
            re: p.pole.re,
            im: p.pole.im,
            wn: p.wn,
            zeta: p.zeta,
        }
    }
}

/// The corrected numbers at one torque.
#[derive(Clone, Debug, Serialize)]
pub struct CorrectedColumn {
    /// Twist predicted by the linearised model: y_eq + DC gain·(Tm − Tm_eq) (rad).
    pub linear_steady_state: f64,
    /// Twist at the nonlinear model's equilibrium (rad).
    pub nonlinear_steady_state: f64,
    /// Median spacing of the successive maxima of the twist in a tight-tolerance solution,
    /// maxima below 100× the solver's tolerance ignored (s).
    pub accurate_period: f64,
    /// Largest twist minus the equilibrium twist, from that solution (rad).
    pub accurate_overshoot: f64,
    /// Maxima counted, and maxima ignored as below the solver's tolerance.
    pub maxima: usize,
}

/// The corrected analysis.
#[derive(Clone, Debug, Serialize)]
pub struct Corrected {
    /// The dominant pole pair: closest to the imaginary axis.
    pub dominant: Pole,
    /// Damped period 2π/Im p of the dominant pair (s).
    pub dominant_period: f64,
    /// DC gain of the twist channel, rad/(N·m).
    pub twist_dc_gain: f64,
    /// The twist transfer function.
    pub twist_tf: Tf,
    /// Tm = 2 N·m.
    pub tm_2: CorrectedColumn,
    /// Tm = 30 N·m.
    pub tm_30: CorrectedColumn,
    /// Equilibrium state at Tm_eq.
    pub equilibrium: Vec<f64>,
    /// What was wrong, and why, one sentence each.
    pub notes: Vec<String>,
}

/// A sampled response, for figures.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Times (s).
    pub t: Vec<f64>,
    /// Values.
    pub y: Vec<f64>,
}

/// Everything the figures need beyond the tables.
#[derive(Clone, Debug)]
pub struct Figures {
    /// Figure 4: nonlinear twist from ode45, per torque.
    pub nonlinear: [Trace; 2],
    /// Figure 5: the report's linear "twist" (its C), per torque.
    pub report_linear: [Trace; 2],
    /// Corrected: the linearised twist for the same experiment, per torque.
    pub corrected_linear: [Trace; 2],
    /// Corrected: the nonlinear twist, tight tolerance, on the same grid.
    pub accurate_nonlinear: [Trace; 2],
    /// The report's channel.
    pub report_ss: StateSpace,
    /// The twist channel.
    pub twist_ss: StateSpace,
    /// Transfer functions of both channels.
    pub report_tf: TransferFunction,
    /// The twist channel's transfer function.
    pub twist_tf: TransferFunction,
}

/// The whole study.
#[derive(Clone, Debug, Serialize)]
pub struct Study {
    /// Table 2.
    pub table2: Table2,
    /// Table 3.
    pub table3: Table3,
    /// Table 4.
    pub table4: Table4,
    /// The corrected analysis.
    pub corrected: Corrected,
    /// ode45 statistics of the two report runs.
    pub ode45_stats: [RunStats; 2],
    /// Data for the figures (not serialised).
    #[serde(skip)]
    pub figures: Figures,
}

fn metrics(m: &gearbox_core::ReportMetrics) -> Metrics {
    Metrics {
        steady_state: m.steady_state,
        overshoot: m.overshoot,
        period: m.period,
    }
}

fn coeffs(p: &gearbox_core::Polynomial) -> Vec<f64> {
    p.coeffs().to_vec()
}

/// The twist of the rigid tiltrotor from rest under a step torque, by ode45 with MATLAB's
/// defaults: the report's Section 4 run.
pub fn report_run(params: &Params, torque: f64) -> Result<gearbox_core::Solution<3>, StudyError> {
    let plant = Plant::new(Rigid, params.values(), vec![torque]);
    ode45(
        &plant,
        0.0,
        T_END,
        SVector::zeros(),
        &Ode45Options::matlab(),
    )
    .map_err(|source| StudyError::Solve { torque, source })
}

/// Run the study for the given parameters (the report's are `Params::default()`).
pub fn run(params: &Params) -> Result<Study, StudyError> {
    params.validate()?;
    let p = params.values();
    let twist = Rigid.output_index("twist").unwrap_or(0);

    /* Section 4: ode45 from rest */
    let mut nonlinear: [Trace; 2] = Default::default();
    let mut table2 = Vec::new();
    let mut stats = Vec::new();
    for (k, &tm) in TORQUES.iter().enumerate() {
        let sol = report_run(params, tm)?;
        let y: Vec<f64> = sol
            .x
            .iter()
            .map(|x| Rigid.output(twist, &p, &x.data.0[0]))
            .collect();
        let m = report_metrics(&sol.t, &y).map_err(analysis("Table 2 metrics"))?;
        table2.push(metrics(&m));
        stats.push(RunStats {
            points: sol.t.len(),
            steps: sol.stats.steps,
            failed: sol.stats.rejected,
            rhs_evals: sol.stats.rhs_evals,
        });
        nonlinear[k] = Trace { t: sol.t, y };
    }

    /* Section 5: linearisation at Tm_eq, the report's output matrix */
    let eq = equilibrium(&Rigid, params, &[TM_EQ], &EquilibriumOptions::default())
        .map_err(analysis("equilibrium at Tm_eq"))?;
    let twist_ss =
        linearize(&Rigid, params, &eq.x, &[TM_EQ], "twist").map_err(analysis("linearisation"))?;
    // The report's C = [1 0 −R3/R2] is row 2 of A: the derivative of the twist, C·A (and
    // D = C·B, zero here).
    let report_ss = StateSpace::new(
        twist_ss.a.clone(),
        twist_ss.b.clone(),
        &twist_ss.c * &twist_ss.a,
        &twist_ss.c * &twist_ss.b,
    )
    .map_err(analysis("the report's output matrix"))?;
    let mut report_linear: [Trace; 2] = Default::default();
    let mut linear = Vec::new();
    for (k, &tm) in TORQUES.iter().enumerate() {
        let r = report_step(&report_ss, tm, T_END).map_err(analysis("step(T*sys, 5)"))?;
        let m = report_metrics(&r.t, &r.y).map_err(analysis("Table 3 metrics"))?;
        linear.push(metrics(&m));
        report_linear[k] = Trace { t: r.t, y: r.y };
    }

    /* Section 6: transfer function */
    let report_tf = TransferFunction::from_state_space(&report_ss).map_err(analysis("tf(sys)"))?;
    let zeros = report_tf.zeros().map_err(analysis("zero(sys)"))?;
    let pick = dominant_by_report_method(report_tf.poles()).ok_or_else(|| {
        analysis("dominant pole")(AnalysisError::InvalidArgument {
            name: "poles",
            context: "report",
            reason: "no poles".into(),
        })
    })?;
    let table4 = Table4 {
        tf: Tf {
            num: coeffs(report_tf.num()),
            den: coeffs(report_tf.den()),
        },
        poles: report_tf.poles().iter().map(|&z| z.into()).collect(),
        zeros: zeros.iter().map(|&z| z.into()).collect(),
        natural_frequency: pick.wn,
        damping_ratio: pick.zeta,
    };

    /* Corrected analysis */
    let twist_tf = TransferFunction::from_state_space(&twist_ss)
        .map_err(analysis("twist transfer function"))?;
    let dom = dominant(twist_tf.poles()).ok_or_else(|| {
        analysis("dominant pole")(AnalysisError::InvalidArgument {
            name: "poles",
            context: "corrected",
            reason: "no poles".into(),
        })
    })?;
    let dc = twist_tf.dc_gain();
    let y_eq = Rigid.output(twist, &p, &eq.x.data.0[0]);
    let mut corrected_linear: [Trace; 2] = Default::default();
    let mut accurate_nonlinear: [Trace; 2] = Default::default();
    let mut columns = Vec::new();
    for (k, &tm) in TORQUES.iter().enumerate() {
        // The same experiment in the linear model: start at rest (δx0 = −x_eq), step the
        // input by Tm − Tm_eq.
        corrected_linear[k] = linear_from_rest(&twist_ss, &eq.x, y_eq, tm - TM_EQ, &nonlinear[k].t);
        let eq_tm = equilibrium(&Rigid, params, &[tm], &EquilibriumOptions::from_guess(eq.x))
            .map_err(analysis("equilibrium at Tm"))?;
        let y_ss = Rigid.output(twist, &p, &eq_tm.x.data.0[0]);
        let (acc, trace) = accurate_run(params, tm, y_ss)?;
        accurate_nonlinear[k] = trace;
        columns.push(CorrectedColumn {
            linear_steady_state: y_eq + dc * (tm - TM_EQ),
            nonlinear_steady_state: y_ss,
            accurate_period: acc.period,
            accurate_overshoot: acc.overshoot,
            maxima: acc.maxima.len(),
        });
    }
    let notes = vec![
        format!(
            "The report's output matrix C = [1 0 -R3/R2] is row 2 of A: it measures the twist rate dq2/dt, not the twist; hence the zero at s = 0, a DC gain of 0, linear steady states of -0.00000 and -0.00001, and overshoots (0.030, 0.45) that are peak twist rates in rad/s. With the twist C = [0 1 0] and the step applied as a deviation (Tm - {TM_EQ}) from the operating point, the linear steady twist is {:.4e} rad at Tm = 2 and {:.4e} rad at Tm = 30.",
            columns[0].linear_steady_state, columns[1].linear_steady_state
        ),
        format!(
            "The report's dominant pole is the fastest-decaying real pole ({:.4}, wn = {:.4}, zeta = 1) because it sorted by real part and took the first; the dominant pair is the one closest to the imaginary axis, {:.4} ± {:.4}i (wn = {:.3} rad/s, zeta = {:.4}, damped period {:.4} s), the oscillation seen in every response and the Bode peak.",
            pick.pole.re,
            pick.wn,
            dom.pole.re,
            dom.pole.im.abs(),
            dom.wn,
            dom.zeta,
            dom.damped_period()
        ),
        format!(
            "At Tm = 30 the oscillation decays below ode45's error after about one second, so the report's {:.5} s is the spacing of step-size ripple; successive maxima of a tight-tolerance solution give the physical period {:.4} s.",
            table2[1].period, columns[1].accurate_period
        ),
        format!(
            "The linearisation at Tm_eq = 1 predicts the steady twist well at Tm = 2 ({:.4e} against {:.4e} rad) but not at Tm = 30 ({:.4e} against {:.4e} rad): the cubic drag stiffens the operating point, so a linear model cannot stand in for large torques.",
            columns[0].linear_steady_state,
            columns[0].nonlinear_steady_state,
            columns[1].linear_steady_state,
            columns[1].nonlinear_steady_state
        ),
    ];
    let corrected = Corrected {
        dominant: dom.into(),
        dominant_period: dom.damped_period(),
        twist_dc_gain: dc,
        twist_tf: Tf {
            num: coeffs(twist_tf.num()),
            den: coeffs(twist_tf.den()),
        },
        tm_2: columns[0].clone(),
        tm_30: columns[1].clone(),
        equilibrium: eq.x.iter().copied().collect(),
        notes,
    };
    Ok(Study {
        table2: Table2 {
            tm_2: table2[0],
            tm_30: table2[1],
        },
        table3: Table3 {
            tm_2: Table3Column {
                nonlinear: table2[0],
                linear: linear[0],
            },
            tm_30: Table3Column {
                nonlinear: table2[1],
                linear: linear[1],
            },
        },
        table4,
        corrected,
        ode45_stats: [stats[0], stats[1]],
        figures: Figures {
            nonlinear,
            report_linear,
            corrected_linear,
            accurate_nonlinear,
            report_ss,
            twist_ss,
            report_tf,
            twist_tf,
        },
    })
}

/// The linearised model run through the nonlinear experiment: from rest (δx(0) = −x_eq)
/// under the input step δu, y = y_eq + C δx, exact at each time via one augmented
/// exponential [[A, B δu, A x0'], …]: here δx(t) = e^{At}(δx0) + ∫e^{Aτ}dτ B δu.
fn linear_from_rest(
    ss: &StateSpace,
    x_eq: &SVector<f64, 3>,
    y_eq: f64,
    du: f64,
    times: &[f64],
) -> Trace {
    let n = ss.a.nrows();
    // Augmented system z = [δx; 1]: ż = [[A, B δu], [0, 0]] z.
    let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(&ss.a);
    for i in 0..n {
        m[(i, n)] = ss.b[(i, 0)] * du;
    }
    let mut z0 = nalgebra::DVector::<f64>::zeros(n + 1);
    for i in 0..n {
        z0[i] = -x_eq[i];
    }
    z0[n] = 1.0;
    let y = times
        .iter()
        .map(|&t| {
            let z = (&m * t).exp() * &z0;
            y_eq + (0..n).map(|i| ss.c[(0, i)] * z[i]).sum::<f64>()
        })
        .collect();
    Trace {
        t: times.to_vec(),
        y,
    }
}

/// Tolerances of the accurate runs.
pub const ACCURATE_RTOL: f64 = 1e-10;
/// Absolute tolerance of the accurate runs.
pub const ACCURATE_ATOL: f64 = 1e-13;

/// A tight-tolerance dopri5 run with dense output, and the `accurate` metrics of its twist.
fn accurate_run(
    params: &Params,
    tm: f64,
    y_ss: f64,
) -> Result<(gearbox_core::AccurateMetrics, Trace), StudyError> {
    let p = params.values();
    let plant = Plant::new(Rigid, p.clone(), vec![tm]);
    let opts = Dopri5Options {
        dense_output: true,
        ..Dopri5Options::with_tolerances(ACCURATE_RTOL, ACCURATE_ATOL)
    };
    let sol = dopri5(&plant, 0.0, T_END, SVector::zeros(), &opts)
        .map_err(|source| StudyError::Solve { torque: tm, source })?;
    let dense = sol.dense.as_ref().ok_or_else(|| StudyError::Solve {
        torque: tm,
        source: SolveError::InvalidInput {
            what: "no dense output".into(),
        },
    })?;
    let twist = Rigid.output_index("twist").unwrap_or(0);
    let y = |t: f64| {
        dense
            .eval(t)
            .map_or(f64::NAN, |x| Rigid.output(twist, &p, &x.data.0[0]))
    };
    // The twist's exact slope: C·f(x(t)).
    let dy = |t: f64| {
        dense.eval(t).map_or(f64::NAN, |x| {
            let f = Rigid.rhs(&p, &x.data.0[0], &[tm]);
            Rigid.output(twist, &p, &f)
        })
    };
    let grid = refine_grid(&dense.breakpoints(), 4);
    // Maxima whose prominence is below what the solver resolves are ripple, not physics.
    let opts = AccurateOptions {
        min_prominence: 100.0 * (ACCURATE_ATOL + ACCURATE_RTOL * y_ss.abs()),
        ..AccurateOptions::default()
    };
    let m = accurate_with_slope(y, dy, &grid, y_ss, &opts).map_err(analysis("accurate metrics"))?;
    let trace = Trace {
        t: sol.t.clone(),
        y: sol
            .x
            .iter()
            .map(|x| Rigid.output(twist, &p, &x.data.0[0]))
            .collect(),
    };
    Ok((m, trace))
}

/// The Bode data of a channel on the report's frequency range, with its resonance peaks.
pub fn bode_of(tf: &TransferFunction, points: usize) -> Result<Bode, AnalysisError> {
    let w = gearbox_core::log_grid(0.1, 1000.0, points)?;
    gearbox_core::bode(tf, &w)
}
