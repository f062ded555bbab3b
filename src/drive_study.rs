//! The tiltrotor drive-system study (`gearbox study tiltrotor_drive`): hover trim, an
//! asymmetric rotor load, one engine out, the modes and the Campbell diagram of the
//! `tiltrotor_drive` model.
//!
//! * **Trim.** The equilibrium of the rigid variant with both engines running, both rotor
//!   torque coefficients at the hover value, and the governors' reference set so that the
//!   rotors turn at the governed speed: with droop D the governors settle at `n_ref − D·τ`,
//!   so `n_ref = N·Ω_gov + D·τ_trim`, τ_trim the engine torque the trim needs (a closed form
//!   of the load: `τ = cq·Ω²/N + c_e·N·Ω`, N the overall ratio).
//! * **Asymmetric load.** The same with the left rotor's coefficient raised by a fraction:
//!   the interconnect carries the difference.
//! * **Engine out.** From the trim, the left engine's availability ramps from 1 to 0; the
//!   run (Rodas4 with the exact Jacobian, the freewheels' switching located as events)
//!   gives the rotor droop (minimum speed and when), the recovery time (from the start of
//!   the failure until the rotor speed stays within 10 % of the droop of its final value),
//!   the interconnect's peak torque and the freewheels' events.
//! * **Modes.** At the powered trim, in its consistent mode (both freewheels engaged: each
//!   engine joins its gearbox input as one constraint block, as a rigid mesh joins its
//!   gears): the undamped modes of the structure in that mode (rigid and compliant
//!   variants) and the damped ones (`Im λ/2π`, ζ) of the linearisation there. Another mode
//!   is given by name (`Setup::mode`, e.g. `fw_l=backward`, `fw_r=backward` for the engines
//!   detached): the undamped modes of the structure in it, listed beside the trim's.
//! * **Campbell.** The compliant variant trimmed at rotor speeds over the range (the torque
//!   coefficients held at hover, the reference set for each speed), each trim in its
//!   consistent mode: its damped frequencies, the undamped ones of the structure in the
//!   trims' mode, and the shaft and mesh orders per revolution of the left rotor
//!   (`gearbox_core::campbell`'s orders and crossings).

use nalgebra::SVector;
use serde::Serialize;

use std::collections::BTreeMap;

use gearbox_core::campbell::{crossings, damped_crossings, elastic_hz, orders_in_mode};
use gearbox_core::{
    Campbell, CampbellPoint, EquilibriumOptions, Method, ModeRequest, Model, OperatingPoint,
    ParamSet, Signal, SimOptions, SwitchMode, consistent_equilibrium, describe_mode, eigenvalues,
    linearize_mode, mode_map, simulate, structure_in_mode,
};
use gearbox_models::tiltrotor_drive::{Compliant, Params, Rigid};

/// What the study is run with.
#[derive(Clone, Debug, Serialize)]
pub struct Setup {
    /// Governed rotor speed in helicopter mode (rpm). Estimated: the V-22's commonly quoted
    /// 412 rpm (100 % Nr), not in the sources the model cites.
    pub hover_rpm: f64,
    /// Rotor speed in airplane mode (rpm), the low end of the Campbell range. Estimated: the
    /// commonly quoted 84 % Nr, 333 rpm.
    pub airplane_rpm: f64,
    /// Hover power per rotor (W). Estimated: a light hover, so one engine (4,586 kW) can
    /// carry both rotors; at full weight the V-22 cannot hover on one engine.
    pub hover_power: f64,
    /// The asymmetric case: the left rotor's torque coefficient raised by this fraction.
    pub asymmetry: f64,
    /// Engine failure: the left availability ramps 1 → 0 from `fail_at` over `fail_time` (s).
    pub fail_at: f64,
    /// Duration of the availability ramp (s).
    pub fail_time: f64,
    /// End of the engine-out run (s).
    pub t_end: f64,
    /// Campbell range (rpm) and number of operating points.
    pub campbell_range: (f64, f64),
    /// Operating points of the Campbell diagram.
    pub campbell_points: usize,
    /// Phases `ELEMENT=PHASE` of a further mode whose undamped modes are listed beside the
    /// trim's (e.g. `fw_l=backward`, `fw_r=backward`: the engines detached); the elements
    /// not named keep the trim's phase. Default: none (only the trim's mode).
    pub mode: Vec<String>,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            hover_rpm: 412.0,
            airplane_rpm: 333.0,
            hover_power: 2.0e6,
            asymmetry: 0.1,
            fail_at: 0.5,
            fail_time: 1.0,
            t_end: 30.0,
            campbell_range: (300.0, 450.0),
            campbell_points: 16,
            mode: Vec::new(),
        }
    }
}

/// Why the study failed.
#[derive(Debug, thiserror::Error)]
pub enum DriveError {
    /// A parameter is invalid.
    #[error(transparent)]
    Param(#[from] gearbox_core::ParamError),
    /// A requested mode names no element or phase of the model.
    #[error("--mode: {0}")]
    Mode(String),
    /// A step of the analysis failed.
    #[error("{what}: {why}")]
    Failed {
        /// Which step.
        what: &'static str,
        /// The error.
        why: String,
    },
}

fn failed(what: &'static str) -> impl FnOnce(String) -> DriveError {
    move |why| DriveError::Failed { what, why }
}

/// The overall ratio engine : rotor, and the interconnect's speed per engine speed.
pub fn ratios(p: &Params) -> (f64, f64) {
    let n = (p.r_g1 / p.r_in) * (p.r_g2 / p.r_p2) * (1.0 + p.r_r / p.r_s);
    (n, p.r_in / p.r_t)
}

/// A trimmed operating point: its state, inputs and the torques (N·m).
#[derive(Clone, Debug, Serialize)]
pub struct Trim {
    /// Left and right rotor torque coefficients (N·m·s²).
    pub cq: [f64; 2],
    /// The governors' reference (rad/s).
    pub n_ref: f64,
    /// Rotor speeds (rpm).
    pub rotor_rpm: [f64; 2],
    /// Engine speeds (rad/s).
    pub engine_speed: [f64; 2],
    /// Engine (governor) torques.
    pub engine_torque: [f64; 2],
    /// Freewheel torques.
    pub freewheel_torque: [f64; 2],
    /// Mast torques.
    pub mast_torque: [f64; 2],
    /// Rotor aerodynamic torques cq·Ω².
    pub rotor_torque: [f64; 2],
    /// Interconnect torque at the left tilt-axis gearbox (left to right).
    pub interconnect_torque: f64,
    /// The state.
    #[serde(skip)]
    pub x: Vec<f64>,
    /// The mode of the freewheels (both stuck, transmitting).
    #[serde(skip)]
    pub mode: SwitchMode,
}

/// Each body's speed at the kinematics of a rigid train turning with the input pinions at
/// `w_in` (planets from the rolling constraint).
fn body_speed(p: &Params, body: &str, w_in: f64) -> f64 {
    let g1 = w_in * p.r_in / p.r_g1;
    let g2 = g1 * p.r_p2 / p.r_g2;
    let carrier = g2 * p.r_s / (p.r_s + p.r_r);
    let rp = 0.5 * (p.r_r - p.r_s);
    let rc = p.r_s + rp;
    let planet = (rc * carrier - p.r_s * g2) / rp;
    let side = body.trim_end_matches(|c: char| c.is_ascii_digit());
    match side {
        s if s.starts_with("engine") || s.starts_with("input") => w_in,
        s if s.starts_with("gear1") => g1,
        s if s.starts_with("gear2") => g2,
        s if s.starts_with("mast") || s.starts_with("rotor") => carrier,
        s if s.starts_with("final") => planet,
        _ => w_in * p.r_in / p.r_t,
    }
}

/// A guess of the trim state: speeds at the kinematics, masts twisted by the load, the
/// integrals at the engine torque.
fn guess<M: Model<N>, const N: usize>(p: &Params, cq: [f64; 2], rotor: f64) -> SVector<f64, N> {
    let (n, _) = ratios(p);
    let w_in = rotor * n;
    let q = [cq[0] * rotor * rotor, cq[1] * rotor * rotor];
    let tau = 0.5 * (q[0] + q[1]) / n + p.c_e * w_in;
    SVector::from_fn(|i, _| {
        let s = M::STATES[i];
        if let Some(b) = s.strip_prefix("speed(").and_then(|r| r.strip_suffix(')')) {
            body_speed(p, b, w_in)
        } else if s == "deflection(mast_shaft_l)" {
            q[0] / p.k_mast
        } else if s == "deflection(mast_shaft_r)" {
            q[1] / p.k_mast
        } else if s.starts_with("integral(") {
            tau
        } else {
            0.0
        }
    })
}

/// The output of name `name` at a state in `mode`.
fn output<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    x: &[f64; N],
    u: &[f64],
    mode: &SwitchMode,
    name: &str,
) -> f64 {
    match m.output_index(name) {
        Some(i) => m.output_in(i, p, x, u, mode),
        None => f64::NAN,
    }
}

/// Parameters with the reference that trims the rotors at `rotor` rad/s under `cq`.
pub fn with_reference(p: &Params, cq: [f64; 2], rotor: f64) -> Params {
    let (n, _) = ratios(p);
    let tau = 0.5 * (cq[0] + cq[1]) * rotor * rotor / n + p.c_e * rotor * n;
    Params {
        n_ref: rotor * n + p.droop * tau,
        ..*p
    }
}

/// The trim of variant `m` under `cq` with both engines running.
pub fn trim<M: Model<N, Params = Params>, const N: usize>(
    m: &M,
    p: &Params,
    cq: [f64; 2],
    rotor: f64,
) -> Result<Trim, DriveError> {
    let u = [cq[0], cq[1], 1.0, 1.0];
    let opts = EquilibriumOptions::from_guess(guess::<M, N>(p, cq, rotor));
    // In the freewheels' stuck mode: the equilibrium on the mode's constraint manifold.
    let (eq, mode) =
        consistent_equilibrium(m, p, &u, &opts).map_err(|e| failed("trim")(e.to_string()))?;
    let pv = p.values();
    let x: [f64; N] = eq.x.into();
    let o = |name: &str| output(m, &pv, &x, &u, &mode, name);
    let rpm = |w: f64| w * 60.0 / std::f64::consts::TAU;
    let (wl, wr) = (o("rotor_speed_l"), o("rotor_speed_r"));
    Ok(Trim {
        cq,
        n_ref: p.n_ref,
        rotor_rpm: [rpm(wl), rpm(wr)],
        engine_speed: [o("engine_speed_l"), o("engine_speed_r")],
        engine_torque: [o("engine_torque_l"), o("engine_torque_r")],
        freewheel_torque: [o("freewheel_torque_l"), o("freewheel_torque_r")],
        mast_torque: [o("mast_torque_l"), o("mast_torque_r")],
        rotor_torque: [cq[0] * wl * wl, cq[1] * wr * wr],
        interconnect_torque: o("interconnect_torque"),
        x: x.to_vec(),
        mode,
    })
}

/// A switching event of the engine-out run.
#[derive(Clone, Debug, Serialize)]
pub struct DriveEvent {
    /// Time (s).
    pub t: f64,
    /// The element.
    pub element: String,
    /// What changed (`stick`, `release`, …).
    pub kind: String,
    /// Engine and gearbox-input speeds of the element's side at the event (rad/s).
    pub engine_speed: f64,
    /// The driven side's speed.
    pub input_speed: f64,
}

/// The engine-out transient.
#[derive(Clone, Debug, Serialize)]
pub struct EngineOut {
    /// Rotor speed before the failure (rpm).
    pub initial_rpm: f64,
    /// Minimum rotor speed (rpm) and when (s).
    pub min_rpm: f64,
    /// Time of the minimum.
    pub t_min: f64,
    /// Droop from the initial speed (%).
    pub droop_percent: f64,
    /// Rotor speed at the end of the run (rpm).
    pub final_rpm: f64,
    /// Time from the start of the failure until the rotor speed stays within 10 % of the
    /// droop of its final value (s).
    pub recovery_time: f64,
    /// Peak interconnect torque (N·m), its time (s), and its trim value.
    pub interconnect_peak: f64,
    /// Time of the peak.
    pub t_peak: f64,
    /// The surviving engine's torque at the end (N·m) and the whole load reflected to it.
    pub surviving_torque: f64,
    /// `Σ cq·Ω²/N + c_e·ω_e` at the end of the run.
    pub whole_load_reflected: f64,
    /// The surviving engine's peak torque and its limit (N·m).
    pub surviving_peak: f64,
    /// The limit `p_e/n_ref`.
    pub torque_limit: f64,
    /// Switching events.
    pub events: Vec<DriveEvent>,
    /// Energy balance over the run: stored energy change, ∫P_in, ∫P_diss (J).
    pub energy_change: f64,
    /// Input energy.
    pub input_energy: f64,
    /// Dissipated energy.
    pub dissipated_energy: f64,
    /// Solver steps.
    pub steps: usize,
    /// Samples of the run for the figures: t, rotor speeds L, R (rpm), engine speeds L, R
    /// (rad/s), engine torques L, R, interconnect torque, left gearbox input speed.
    #[serde(skip)]
    pub samples: Vec<[f64; 9]>,
}

/// The signals of the engine-out run.
pub fn engine_out_inputs(cq: [f64; 2], s: &Setup) -> Vec<Signal> {
    vec![
        Signal::Constant(cq[0]),
        Signal::Constant(cq[1]),
        Signal::Ramp {
            start: s.fail_at,
            end: s.fail_at + s.fail_time,
            from: 1.0,
            to: 0.0,
        },
        Signal::Constant(1.0),
    ]
}

/// One engine out from the trim `t0` (the rigid variant in the study).
pub fn engine_out<M: Model<N>, const N: usize>(
    m: &M,
    p: &Params,
    t0: &Trim,
    s: &Setup,
) -> Result<EngineOut, DriveError> {
    let pv = p.values();
    let x0 = SVector::<f64, N>::from_iterator(t0.x.iter().copied());
    let inputs = engine_out_inputs(t0.cq, s);
    let opts = SimOptions {
        method: Method::rodas(Some(1e-7), Some(1e-7)),
        ..SimOptions::default()
    };
    let traj = simulate(m, &pv, &inputs, 0.0, s.t_end, x0, &opts)
        .map_err(|e| failed("engine-out run")(e.to_string()))?;
    let (n, _) = ratios(p);
    let rpm = |w: f64| w * 60.0 / std::f64::consts::TAU;
    let idx = |name: &str| m.output_index(name).unwrap_or(usize::MAX);
    let names = [
        "rotor_speed_l",
        "rotor_speed_r",
        "engine_speed_l",
        "engine_speed_r",
        "engine_torque_l",
        "engine_torque_r",
        "interconnect_torque",
        "input_speed_l",
    ];
    let ids: Vec<usize> = names.iter().map(|n| idx(n)).collect();
    // Samples on a uniform grid from the dense output (for the figure, the metrics and the
    // energy integral, Simpson's rule).
    let k = 6000;
    let h = s.t_end / k as f64;
    let mut samples = Vec::with_capacity(k + 1);
    let (mut p_in, mut p_diss, mut energy) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=k {
        let t = (i as f64 * h).min(s.t_end);
        let Some((x, mode)) = traj.sample(t) else {
            continue;
        };
        let u: Vec<f64> = inputs.iter().map(|g| g.value(t)).collect();
        let xa: [f64; N] = x.into();
        let o = |j: usize| m.output_in(ids[j], &pv, &xa, &u, &mode);
        samples.push([t, rpm(o(0)), rpm(o(1)), o(2), o(3), o(4), o(5), o(6), o(7)]);
        let pw = m.power_in(&pv, &xa, &u, &mode);
        p_in.push(pw.input);
        p_diss.push(pw.dissipated);
        energy.push(m.energy(&pv, &xa));
    }
    let simpson = |f: &[f64]| -> f64 {
        let n = f.len() - 1;
        let mut sum = f[0] + f[n];
        for (i, v) in f.iter().enumerate().take(n).skip(1) {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * v;
        }
        sum * h / 3.0
    };
    let initial_rpm = samples[0][1];
    let (mut min_rpm, mut t_min) = (f64::INFINITY, 0.0);
    for r in &samples {
        if r[1] < min_rpm {
            min_rpm = r[1];
            t_min = r[0];
        }
    }
    let last = samples[samples.len() - 1];
    let final_rpm = last[1];
    let band = 0.1 * (initial_rpm - min_rpm).abs();
    let settled = samples
        .iter()
        .rposition(|r| (r[1] - final_rpm).abs() > band)
        .map_or(0.0, |i| samples[(i + 1).min(samples.len() - 1)][0]);
    let (mut peak, mut t_peak) = (0.0f64, 0.0);
    let mut surviving_peak = 0.0f64;
    for r in &samples {
        if r[7].abs() > peak.abs() {
            peak = r[7];
            t_peak = r[0];
        }
        surviving_peak = surviving_peak.max(r[6]);
    }
    let (wl, wr) = (
        last[1] * std::f64::consts::TAU / 60.0,
        last[2] * std::f64::consts::TAU / 60.0,
    );
    let whole = (t0.cq[0] * wl * wl + t0.cq[1] * wr * wr) / n + p.c_e * last[4];
    let events = traj
        .events
        .iter()
        .map(|e| {
            let side = if e.name.ends_with("_l") { "l" } else { "r" };
            let at = traj.sample(e.t);
            let sp = |b: &str| {
                at.as_ref().map_or(f64::NAN, |(x, mode)| {
                    let xa: [f64; N] = (*x).into();
                    let u: Vec<f64> = inputs.iter().map(|g| g.value(e.t)).collect();
                    m.output_in(idx(b), &pv, &xa, &u, mode)
                })
            };
            DriveEvent {
                t: e.t,
                element: e.name.to_string(),
                kind: e.kind.name().to_string(),
                engine_speed: sp(&format!("engine_speed_{side}")),
                input_speed: sp(&format!("input_speed_{side}")),
            }
        })
        .collect();
    Ok(EngineOut {
        initial_rpm,
        min_rpm,
        t_min,
        droop_percent: 100.0 * (initial_rpm - min_rpm) / initial_rpm,
        final_rpm,
        recovery_time: (settled - s.fail_at).max(0.0),
        interconnect_peak: peak,
        t_peak,
        surviving_torque: last[6],
        whole_load_reflected: whole,
        surviving_peak,
        torque_limit: p.p_e / p.n_ref,
        events,
        energy_change: energy[energy.len() - 1] - energy[0],
        input_energy: simpson(&p_in),
        dissipated_energy: simpson(&p_diss),
        steps: traj.stats.steps,
        samples,
    })
}

/// A damped mode of the linearisation: a pole `λ`.
#[derive(Clone, Debug, Serialize)]
pub struct DampedMode {
    /// Damped natural frequency `Im λ/2π` (Hz), the frequency the Campbell diagram plots
    /// (0 for a real pole).
    pub hz: f64,
    /// Undamped natural frequency of the pole `|λ|/2π` (Hz).
    pub natural_hz: f64,
    /// Damping ratio `−Re λ/|λ|`.
    pub zeta: f64,
    /// The pole's real and imaginary parts.
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
}

/// The inputs at a trim: the torque coefficients, both engines available.
fn trim_inputs(t: &Trim) -> [f64; 4] {
    [t.cq[0], t.cq[1], 1.0, 1.0]
}

/// The poles of the linearisation at a trim, in its mode (the freewheels engaged), reduced
/// to the mode's minimal states: a stuck element's slip is no state.
fn trim_poles<M: Model<N, Params = Params>, const N: usize>(
    m: &M,
    p: &Params,
    t: &Trim,
) -> Result<Vec<nalgebra::Complex<f64>>, DriveError> {
    let x = SVector::<f64, N>::from_iterator(t.x.iter().copied());
    let lin = linearize_mode(m, p, &x, &trim_inputs(t), "rotor_speed_l", &t.mode)
        .map_err(|e| failed("linearisation")(e.to_string()))?;
    eigenvalues(&lin.ss.a, "A", "modes").map_err(|e| failed("poles")(e.to_string()))
}

/// Modes of a variant at its trim.
#[derive(Clone, Debug, Serialize)]
pub struct Modes {
    /// The variant.
    pub variant: &'static str,
    /// Number of states.
    pub states: usize,
    /// The mode of the switching elements the modes are taken in, `{ELEMENT: PHASE}`.
    pub mode: BTreeMap<String, String>,
    /// The same in words (`fw_l stuck, fw_r stuck`).
    pub mode_text: String,
    /// Undamped natural frequencies of the elastic modes of the structure in the mode (Hz).
    pub undamped_hz: Vec<f64>,
    /// Poles of the linearisation at the trim, oscillatory ones once (Im > 0), and real
    /// ones; empty for a mode the trim is not in (its undamped modes only).
    pub damped: Vec<DampedMode>,
}

/// The undamped elastic frequencies (Hz) of `m`'s structure in `mode` at the inputs `u`,
/// ascending.
fn elastic_hz_in<M: Model<N>, const N: usize>(
    m: &M,
    pv: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Result<Vec<f64>, DriveError> {
    elastic_hz(&structure_in_mode(m, pv, u, mode))
        .map_err(|e| failed("undamped modes")(e.to_string()))
}

/// The damped modes of poles, by ascending `Im λ` (real poles at 0).
fn damped_modes(poles: &[nalgebra::Complex<f64>]) -> Vec<DampedMode> {
    let mut damped: Vec<DampedMode> = poles
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| DampedMode {
            hz: z.im / std::f64::consts::TAU,
            natural_hz: z.norm() / std::f64::consts::TAU,
            zeta: if z.norm() > 0.0 {
                -z.re / z.norm()
            } else {
                1.0
            },
            re: z.re,
            im: z.im,
        })
        .collect();
    damped.sort_by(|a, b| a.hz.total_cmp(&b.hz).then(a.re.total_cmp(&b.re)));
    damped
}

/// The modes of `m` at its trim `t`: in the trim's mode, or (`other`) the undamped modes of
/// the structure in the mode `other` makes of it.
fn modes_of<M: Model<N, Params = Params>, const N: usize>(
    m: &M,
    p: &Params,
    t: &Trim,
    other: Option<&ModeRequest>,
) -> Result<Modes, DriveError> {
    let pv = p.values();
    let u = trim_inputs(t);
    let mode = other.map_or(t.mode, |r| r.apply(&t.mode));
    let undamped_hz = elastic_hz_in(m, &pv, &u, &mode)?;
    let damped = match other {
        None => damped_modes(&trim_poles(m, p, t)?),
        Some(_) => Vec::new(),
    };
    Ok(Modes {
        variant: M::VARIANT,
        states: N,
        mode: mode_map::<M, N>(&mode),
        mode_text: describe_mode::<M, N>(&mode),
        undamped_hz,
        damped,
    })
}

/// The Campbell diagram of the compliant variant against the left rotor's speed: each
/// speed trimmed in its consistent mode; the undamped frequencies and the orders are those
/// of the structure in the first trim's mode (both freewheels engaged), and a speed whose
/// trim is in another mode is listed as failed, so that no figure mixes two.
pub fn campbell_diagram(p: &Params, cq: f64, s: &Setup) -> Result<Campbell, DriveError> {
    campbell_of(&Compliant, p, cq, s)
}

fn campbell_of<M: Model<N, Params = Params>, const N: usize>(
    m: &M,
    p: &Params,
    cq: f64,
    s: &Setup,
) -> Result<Campbell, DriveError> {
    let (lo, hi) = s.campbell_range;
    let rpms = gearbox_core::sweep_values(lo, hi, s.campbell_points, false);
    let pv = p.values();
    let mut points = Vec::new();
    let mut failed_at = Vec::new();
    let mut first: Option<OperatingPoint<N>> = None;
    for &rpm in &rpms {
        let w = rpm * std::f64::consts::TAU / 60.0;
        let pr = with_reference(p, [cq, cq], w);
        let t = match trim(m, &pr, [cq, cq], w) {
            Ok(t) => t,
            Err(e) => {
                failed_at.push((rpm, e.to_string()));
                continue;
            }
        };
        if let Some(f) = &first
            && f.mode != t.mode
        {
            failed_at.push((
                rpm,
                format!(
                    "the trim is in mode {}, not in the diagram's mode {}",
                    describe_mode::<M, N>(&t.mode),
                    describe_mode::<M, N>(&f.mode)
                ),
            ));
            continue;
        }
        let poles = trim_poles(m, &pr, &t)?;
        points.push(CampbellPoint::from_poles(rpm, pr.n_ref, &poles));
        if first.is_none() {
            first = Some(OperatingPoint {
                rpm,
                x: SVector::from_iterator(t.x.iter().copied()),
                u: trim_inputs(&t).to_vec(),
                mode: t.mode,
            });
        }
    }
    let Some(op) = first else {
        return Err(failed("Campbell diagram")(format!(
            "no trim over {lo}–{hi} rpm (first: {})",
            failed_at.first().map_or(String::new(), |f| f.1.clone())
        )));
    };
    let undamped_hz = elastic_hz_in(m, &pv, &op.u, &op.mode)?;
    let excitations = orders_in_mode(m, &pv, "rotor_l", &op.u, &op.mode, Some(&op))
        .map_err(|e| failed("orders")(e.to_string()))?;
    let harmonics = 1;
    let cr = crossings(&undamped_hz, &excitations, harmonics, (lo, hi));
    let dcr = damped_crossings(&points, &excitations, harmonics);
    Ok(Campbell {
        reference: "rotor_l".into(),
        mode: op.mode,
        undamped_hz,
        excitations,
        points,
        failed: failed_at,
        crossings: cr,
        damped_crossings: dcr,
    })
}

/// The whole study.
#[derive(Clone, Debug, Serialize)]
pub struct DriveStudy {
    /// What it was run with.
    pub setup: Setup,
    /// The overall ratio engine : rotor and the interconnect's speed per engine speed.
    pub ratio: f64,
    /// Interconnect speed per engine speed.
    pub interconnect_ratio: f64,
    /// Hover rotor torque coefficient (N·m·s²).
    pub cq_hover: f64,
    /// Symmetric hover trim.
    pub trim: Trim,
    /// Asymmetric load.
    pub asymmetric: Trim,
    /// The interconnect torque the closed form gives: half the load difference reflected.
    pub asymmetric_closed_form: f64,
    /// One engine out.
    pub engine_out: EngineOut,
    /// Modes of both variants at the trim, in its mode (both freewheels engaged).
    pub modes: Vec<Modes>,
    /// The undamped modes of both variants in the mode [`Setup::mode`] asks for (empty
    /// when it asks for none).
    pub requested_modes: Vec<Modes>,
    /// The Campbell diagram (compliant variant).
    #[serde(skip)]
    pub campbell: Campbell,
}

/// Run the study.
pub fn run(p: &Params, s: &Setup) -> Result<DriveStudy, DriveError> {
    p.validate()?;
    request(&Rigid, &s.mode)?;
    let (n, ic) = ratios(p);
    let w = s.hover_rpm * std::f64::consts::TAU / 60.0;
    let cq = s.hover_power / (w * w * w);
    let pr = with_reference(p, [cq, cq], w);
    let trim_sym = trim(&Rigid, &pr, [cq, cq], w)?;
    let cq_asym = [cq * (1.0 + s.asymmetry), cq];
    let asym = trim(&Rigid, &pr, cq_asym, w)?;
    let wr = asym.rotor_rpm[0] * std::f64::consts::TAU / 60.0;
    let closed = (cq_asym[1] - cq_asym[0]) * wr * wr / (2.0 * n * ic);
    let out = engine_out(&Rigid, &pr, &trim_sym, s)?;
    let compliant = trim(&Compliant, &pr, [cq, cq], w)?;
    let modes = vec![
        modes_of(&Rigid, &pr, &trim_sym, None)?,
        modes_of(&Compliant, &pr, &compliant, None)?,
    ];
    let requested_modes = if s.mode.is_empty() {
        Vec::new()
    } else {
        vec![
            modes_of(&Rigid, &pr, &trim_sym, Some(&request(&Rigid, &s.mode)?))?,
            modes_of(
                &Compliant,
                &pr,
                &compliant,
                Some(&request(&Compliant, &s.mode)?),
            )?,
        ]
    };
    let campbell = campbell_diagram(p, cq, s)?;
    Ok(DriveStudy {
        setup: s.clone(),
        ratio: n,
        interconnect_ratio: ic,
        cq_hover: cq,
        trim: trim_sym,
        asymmetric: asym,
        asymmetric_closed_form: closed,
        engine_out: out,
        modes,
        requested_modes,
        campbell,
    })
}

/// A mode of the compliant variant (the Campbell diagram's) as `{ELEMENT: PHASE}` and in
/// words.
pub fn compliant_mode(mode: &SwitchMode) -> (BTreeMap<String, String>, String) {
    names(&Compliant, mode)
}

fn names<M: Model<N>, const N: usize>(
    _: &M,
    mode: &SwitchMode,
) -> (BTreeMap<String, String>, String) {
    (mode_map::<M, N>(mode), describe_mode::<M, N>(mode))
}

/// The phases `specs` names, for the switching elements of `M`.
fn request<M: Model<N>, const N: usize>(
    _: &M,
    specs: &[String],
) -> Result<ModeRequest, DriveError> {
    ModeRequest::parse::<M, N>(specs).map_err(|e| DriveError::Mode(e.to_string()))
}
