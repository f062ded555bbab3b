//! Frequency response from the state space: `G(jω) = C (jωI − A)⁻¹ B + D` for every
//! input–output channel, without polynomials.
//!
//! **Method.** `A` is reduced once to upper Hessenberg form by orthogonal similarity,
//! `A = Q H Qᵀ` (Householder reflections, backward stable), so that
//! `G(s) = (C Q) (sI − H)⁻¹ (Qᵀ B) + D`. At each frequency `sI − H` is still Hessenberg, and
//! Gaussian elimination with partial pivoting between adjacent rows factors it in `O(n²)`
//! (Laub's method, the one MATLAB's `freqresp` uses for state-space models). A 403-state
//! model costs about 10⁵ complex operations per frequency, where the transfer-function route
//! needs the characteristic polynomial, whose coefficients over- and underflow for large `n`
//! (`shaft50`'s span 10⁻³⁰⁰ to 10³⁰⁰).
//!
//! **Phase.** The principal angle of `G(jω)`, unwrapped along the grid: each value is moved by
//! the multiple of 360° nearest the previous one. A coarse grid could step over a lightly
//! damped pole pair, whose 180° turn then looks like no change, so the walk from one grid
//! point to the next also passes through the resonance frequencies `Im p` of the poles
//! given with [`FrequencyResponse::with_poles`], and where two neighbours differ by more than
//! 90° the interval is bisected (up to 30 times). The curve is then shifted so its first
//! value lies in `(−180°, 180°]` (MATLAB's `bode`).
//!
//! **Resonance peaks** are the grid's interior maxima of `|G|`, refined to the root of
//! `d|G(jω)|²/dω = 2 Re(conj(G) · j G′(jω))` with the exact
//! `G′(s) = −C (sI − A)⁻² B`, one more solve with the same factors.

use nalgebra::{Complex, DMatrix};

use crate::error::AnalysisError;
use crate::linear::bode::{Bode, Resonance, assemble, check_grid, log_grid};
use crate::linear::linearize::StateSpace;
use crate::linear::transfer_function::TransferFunction;
use crate::roots::brent::brent_root;

type C64 = Complex<f64>;

/// The most bisections between two grid points when unwrapping the phase.
const MAX_PHASE_BISECTIONS: usize = 30;

/// Largest model for which [`dc_gains`] falls back to the transfer-function route when `A`
/// is singular (its polynomial coefficients stay representable well beyond this).
pub const TF_FALLBACK_MAX_STATES: usize = 40;

/// A state-space model prepared for evaluation at many frequencies: `H = Qᵀ A Q` upper
/// Hessenberg, `C Q`, `Qᵀ B` and `D`.
#[derive(Clone, Debug)]
pub struct FrequencyResponse {
    h: DMatrix<f64>,
    cq: DMatrix<f64>,
    qb: DMatrix<f64>,
    d: DMatrix<f64>,
    /// Resonance frequencies the phase walk passes through, increasing.
    anchors: Vec<f64>,
}

impl FrequencyResponse {
    /// Reduce `ss` to Hessenberg form.
    ///
    /// Errors: the shape and finiteness errors of [`StateSpace::check`].
    pub fn new(ss: &StateSpace) -> Result<Self, AnalysisError> {
        ss.check("frequency response")?;
        let (q, h) = ss.a.clone().hessenberg().unpack();
        Ok(Self {
            cq: &ss.c * &q,
            qb: q.transpose() * &ss.b,
            h,
            d: ss.d.clone(),
            anchors: Vec::new(),
        })
    }

    /// The poles of the model (eigenvalues of `A`), whose frequencies `Im p > 0` the phase
    /// unwrapping then walks through (see the module documentation).
    pub fn with_poles(mut self, poles: &[C64]) -> Self {
        let mut w: Vec<f64> = poles
            .iter()
            .filter(|p| p.im > 0.0 && p.im.is_finite())
            .map(|p| p.im)
            .collect();
        w.sort_by(f64::total_cmp);
        w.dedup();
        self.anchors = w;
        self
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.h.nrows()
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.qb.ncols()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.cq.nrows()
    }

    /// `G(jω)`, every channel: `n_outputs × n_inputs`. A frequency at which `jωI − A` is
    /// exactly singular (an undamped pole on the axis) gives infinite entries.
    pub fn at(&self, w: f64) -> DMatrix<C64> {
        let (p, m) = (self.n_outputs(), self.n_inputs());
        let mut g = DMatrix::from_fn(p, m, |i, j| C64::new(self.d[(i, j)], 0.0));
        match HessenbergLu::new(&self.h, C64::new(0.0, w)) {
            Some(lu) => {
                for j in 0..m {
                    let mut y: Vec<C64> = self.qb.column(j).iter().map(|&v| v.into()).collect();
                    lu.solve(&mut y);
                    for i in 0..p {
                        g[(i, j)] += self.dot_c(i, &y);
                    }
                }
            }
            None => g.fill(C64::new(f64::INFINITY, 0.0)),
        }
        g
    }

    /// `G(jω)` and `dG/dω` of one channel.
    fn channel_with_slope(&self, output: usize, input: usize, w: f64) -> (C64, C64) {
        let s = C64::new(0.0, w);
        let d = C64::new(self.d[(output, input)], 0.0);
        match HessenbergLu::new(&self.h, s) {
            Some(lu) => {
                let mut y: Vec<C64> = self.qb.column(input).iter().map(|&v| v.into()).collect();
                lu.solve(&mut y);
                let g = self.dot_c(output, &y) + d;
                lu.solve(&mut y);
                // dG/dω = j G′(s), G′(s) = −C (sI − A)⁻² B.
                let dg = -C64::i() * self.dot_c(output, &y);
                (g, dg)
            }
            None => (C64::new(f64::INFINITY, 0.0), C64::new(0.0, 0.0)),
        }
    }

    fn dot_c(&self, output: usize, y: &[C64]) -> C64 {
        self.cq
            .row(output)
            .iter()
            .zip(y)
            .map(|(&c, &v)| v * c)
            .sum()
    }

    /// The Bode data of the channel `input → output` on the frequencies `w` (see the module
    /// documentation for the phase and the peaks).
    ///
    /// Errors: [`AnalysisError::InvalidGrid`] for an empty grid or a frequency that is not
    /// finite and positive; [`AnalysisError::Dimension`] for a channel the model lacks.
    pub fn bode(&self, output: usize, input: usize, w: &[f64]) -> Result<Bode, AnalysisError> {
        const CTX: &str = "bode (state space)";
        check_grid(w, CTX)?;
        if output >= self.n_outputs() || input >= self.n_inputs() {
            return Err(AnalysisError::Dimension {
                context: CTX,
                what: "channel",
                got: format!("output {output}, input {input}"),
                expected: format!("output < {}, input < {}", self.n_outputs(), self.n_inputs()),
            });
        }
        let g = |wk: f64| self.channel_with_slope(output, input, wk).0;
        let values: Vec<C64> = w.iter().map(|&wk| g(wk)).collect();
        let mag: Vec<f64> = values.iter().map(|v| v.norm()).collect();
        let mag_db = mag.iter().map(|m| 20.0 * m.log10()).collect();
        let principal = |v: C64| v.im.atan2(v.re).to_degrees();
        let mut phase_deg: Vec<f64> = Vec::with_capacity(w.len());
        for (k, v) in values.iter().enumerate() {
            if k == 0 {
                phase_deg.push(principal(*v));
                continue;
            }
            let (lo, hi) = (w[k - 1].min(w[k]), w[k - 1].max(w[k]));
            let (mut wp, mut pp) = (w[k - 1], phase_deg[k - 1]);
            let mut inner: Vec<f64> = self
                .anchors
                .iter()
                .copied()
                .filter(|&a| a > lo && a < hi)
                .collect();
            if w[k] < w[k - 1] {
                inner.reverse();
            }
            for a in inner {
                pp = unwrap_between(&g, wp, pp, a, principal(g(a)), 0);
                wp = a;
            }
            phase_deg.push(unwrap_between(&g, wp, pp, w[k], principal(*v), 0));
        }
        Ok(assemble(w, &mag, mag_db, phase_deg, |w0, w1, w2| {
            self.refine_peak(output, input, w0, w1, w2)
        }))
    }

    /// Refine a grid maximum at `w1` (neighbours `w0 < w1 < w2`) to the root of the slope
    /// of `|G|²`.
    fn refine_peak(&self, output: usize, input: usize, w0: f64, w1: f64, w2: f64) -> Resonance {
        let slope = |w: f64| {
            let (g, dg) = self.channel_with_slope(output, input, w);
            2.0 * (g.conj() * dg).re
        };
        let (f0, f2) = (slope(w0), slope(w2));
        let w = if f0 > 0.0 && f2 < 0.0 {
            brent_root(&slope, w0, w2, f0, f2, 0.0)
        } else {
            w1
        };
        let m = self.channel_with_slope(output, input, w).0.norm();
        Resonance {
            w,
            mag: m,
            mag_db: 20.0 * m.log10(),
        }
    }
}

/// The phase at `w1` (principal value `p1`) unwrapped against `p0` at `w0`, bisecting while
/// the step exceeds 90°.
fn unwrap_between<G: Fn(f64) -> C64>(
    g: &G,
    w0: f64,
    p0: f64,
    w1: f64,
    p1: f64,
    depth: usize,
) -> f64 {
    let near = p1 + 360.0 * ((p0 - p1) / 360.0).round();
    if (near - p0).abs() <= 90.0 || depth >= MAX_PHASE_BISECTIONS {
        return near;
    }
    let wm = 0.5 * (w0 + w1);
    if !(wm > w0 && wm < w1) {
        return near;
    }
    let gm = g(wm);
    let pm = unwrap_between(g, w0, p0, wm, gm.im.atan2(gm.re).to_degrees(), depth + 1);
    unwrap_between(g, wm, pm, w1, p1, depth + 1)
}

/// A default grid from the poles alone: `n` points over whole decades from one decade below
/// the smallest non-zero pole magnitude to one decade above the largest (`[0.1, 10]` rad/s
/// when every pole is at the origin). [`crate::auto_grid`] is the same rule over poles and
/// zeros, for a transfer function.
pub fn pole_grid(poles: &[C64], n: usize) -> Result<Vec<f64>, AnalysisError> {
    let nz: Vec<f64> = poles
        .iter()
        .map(|p| p.norm())
        .filter(|&m| m > 0.0)
        .collect();
    let (lo, hi) = if nz.is_empty() {
        (0.1, 10.0)
    } else {
        let mn = nz.iter().copied().fold(f64::INFINITY, f64::min);
        let mx = nz.iter().copied().fold(0.0, f64::max);
        (
            10f64.powf(mn.log10().floor() - 1.0),
            10f64.powf(mx.log10().ceil() + 1.0),
        )
    };
    log_grid(lo, hi, n)
}

/// The steady-state gain of every channel, `n_outputs × n_inputs`: `D − C A⁻¹ B` when `A`
/// is regular; when it is singular (a free rigid-body mode, an integrator), each channel's
/// limit `G(0)` by its transfer function ([`TransferFunction::dc_gain`]: a zero at the
/// origin cancelling the pole gives the finite limit, an uncancelled pole ±∞), for models
/// of at most [`TF_FALLBACK_MAX_STATES`] states; NaN beyond.
///
/// Errors: the shape and finiteness errors of [`StateSpace::check`].
pub fn dc_gains(ss: &StateSpace) -> Result<DMatrix<f64>, AnalysisError> {
    ss.check("dc gain")?;
    match ss.dc_gain() {
        Ok(g) => Ok(g),
        Err(AnalysisError::Singular { .. }) => {
            let (p, m) = (ss.n_outputs(), ss.n_inputs());
            let mut g = DMatrix::from_element(p, m, f64::NAN);
            if ss.n_states() <= TF_FALLBACK_MAX_STATES {
                for i in 0..p {
                    for j in 0..m {
                        let channel = ss.channel(i, j)?;
                        if let Ok(tf) = TransferFunction::from_state_space(&channel) {
                            g[(i, j)] = tf.dc_gain();
                        }
                    }
                }
            }
            Ok(g)
        }
        Err(e) => Err(e),
    }
}

/// LU factors of `sI − H` for an upper Hessenberg `H`, pivoting between adjacent rows.
struct HessenbergLu {
    n: usize,
    /// Row-major upper triangle after elimination.
    u: Vec<C64>,
    /// Per elimination step `k`: whether rows `k` and `k + 1` were swapped, and the
    /// multiplier subtracted from row `k + 1`.
    steps: Vec<(bool, C64)>,
}

impl HessenbergLu {
    /// Factor `sI − H`; `None` when a pivot is exactly zero.
    fn new(h: &DMatrix<f64>, s: C64) -> Option<Self> {
        let n = h.nrows();
        let mut u = vec![C64::new(0.0, 0.0); n * n];
        for i in 0..n {
            for j in i.saturating_sub(1)..n {
                u[i * n + j] = C64::new(-h[(i, j)], 0.0);
            }
            u[i * n + i] += s;
        }
        let mut steps = Vec::with_capacity(n.saturating_sub(1));
        for k in 0..n.saturating_sub(1) {
            let swap = u[(k + 1) * n + k].norm_sqr() > u[k * n + k].norm_sqr();
            if swap {
                for j in k..n {
                    u.swap(k * n + j, (k + 1) * n + j);
                }
            }
            let pivot = u[k * n + k];
            if pivot == C64::new(0.0, 0.0) {
                return None;
            }
            let l = u[(k + 1) * n + k] / pivot;
            u[(k + 1) * n + k] = C64::new(0.0, 0.0);
            for j in k + 1..n {
                let v = u[k * n + j];
                u[(k + 1) * n + j] -= l * v;
            }
            steps.push((swap, l));
        }
        if n > 0 && u[(n - 1) * n + n - 1] == C64::new(0.0, 0.0) {
            return None;
        }
        Some(Self { n, u, steps })
    }

    /// Overwrite `y` with `(sI − H)⁻¹ y`.
    fn solve(&self, y: &mut [C64]) {
        let n = self.n;
        for (k, &(swap, l)) in self.steps.iter().enumerate() {
            if swap {
                y.swap(k, k + 1);
            }
            let v = y[k];
            y[k + 1] -= l * v;
        }
        for i in (0..n).rev() {
            let row = &self.u[i * n..(i + 1) * n];
            let v = y[i]
                - row[i + 1..]
                    .iter()
                    .zip(&y[i + 1..])
                    .map(|(&u, &yj)| u * yj)
                    .sum::<C64>();
            y[i] = v / row[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::bode::bode;

    /// `ωn²/(s² + 2ζωn s + ωn²)` in controllable form.
    fn second_order(zeta: f64, wn: f64) -> StateSpace {
        StateSpace::siso(
            &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn],
            &[0.0, 1.0],
            &[wn * wn, 0.0],
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn second_order_against_the_closed_form() {
        let (zeta, wn) = (0.05, 28.837);
        let fr = FrequencyResponse::new(&second_order(zeta, wn)).unwrap();
        for w in [0.1, 1.0, 10.0, wn, 100.0, 1e4] {
            let s = C64::new(0.0, w);
            let exact = wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
            let g = fr.at(w)[(0, 0)];
            assert!(
                (g - exact).norm() <= 1e-13 * exact.norm(),
                "{w}: {g} vs {exact}"
            );
        }
        let w = log_grid(wn / 100.0, wn * 100.0, 200).unwrap();
        let b = fr.bode(0, 0, &w).unwrap();
        let wr = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
        let mr = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
        assert_eq!(b.peaks.len(), 1);
        assert!((b.peaks[0].w - wr).abs() <= 1e-10 * wr);
        assert!((b.peaks[0].mag - mr).abs() <= 1e-12 * mr);
        // Phase from 0° to −180°, through −90° at ωn.
        assert!(b.phase_deg[0].abs() < 1.0 && (b.phase_deg[199] + 180.0).abs() < 1.0);
        let at_wn = fr.bode(0, 0, &[wn]).unwrap();
        assert!((at_wn.phase_deg[0] + 90.0).abs() < 1e-10);
    }

    #[test]
    fn a_coarse_grid_keeps_every_turn_of_the_phase() {
        // Four lightly damped pairs in series: the phase falls by 720°, and a three-point
        // grid across them must still end there.
        let mut a = DMatrix::zeros(8, 8);
        let mut b = DMatrix::zeros(8, 1);
        let mut c = DMatrix::zeros(1, 8);
        for (k, wn) in [1.0_f64, 3.0, 10.0, 30.0].into_iter().enumerate() {
            let i = 2 * k;
            a[(i, i + 1)] = 1.0;
            a[(i + 1, i)] = -wn * wn;
            a[(i + 1, i + 1)] = -0.02 * wn;
            if k > 0 {
                a[(i + 1, i - 2)] = wn * wn; // driven by the previous stage's position
            }
        }
        b[(1, 0)] = 1.0;
        c[(0, 6)] = 1.0;
        let ss = StateSpace::new(a, b, c, DMatrix::zeros(1, 1)).unwrap();
        let fr = FrequencyResponse::new(&ss)
            .unwrap()
            .with_poles(&ss.poles().unwrap());
        let p = fr.bode(0, 0, &[0.01, 5.0, 1000.0]).unwrap().phase_deg;
        assert!(p[0].abs() < 1.0, "{p:?}");
        assert!((p[2] + 720.0).abs() < 1.0, "{p:?}");
    }

    #[test]
    fn mimo_channels_equal_their_siso_transfer_functions() {
        // Two masses on springs, two inputs, two outputs: each channel by the polynomial
        // route must agree with the Hessenberg solve.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 1.0, 0.0, 0.0, -3.0, -0.2, 1.0, 0.1, 0.0, 0.0, 0.0, 1.0, 2.0, 0.2, -5.0, -0.4,
            ],
        );
        let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
        let c = DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.5]);
        let d = DMatrix::from_row_slice(2, 2, &[0.0, 0.1, 0.0, 0.0]);
        let ss = StateSpace::new(a, b, c, d).unwrap();
        let fr = FrequencyResponse::new(&ss).unwrap();
        let w = log_grid(0.05, 50.0, 60).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                let ch = ss.channel(i, j).unwrap();
                let tf = TransferFunction::from_state_space(&ch).unwrap();
                let by_tf = bode(&tf, &w).unwrap();
                let by_ss = fr.bode(i, j, &w).unwrap();
                for k in 0..w.len() {
                    assert!((by_tf.mag_db[k] - by_ss.mag_db[k]).abs() < 1e-9);
                    assert!((by_tf.phase_deg[k] - by_ss.phase_deg[k]).abs() < 1e-8);
                }
                let g0 = dc_gains(&ss).unwrap()[(i, j)];
                assert!((g0 - tf.dc_gain()).abs() <= 1e-12 * g0.abs().max(1.0));
            }
        }
    }

    #[test]
    fn singular_a_falls_back_to_the_channel_limit() {
        // A free mass (ẋ1 = x2, ẋ2 = u): 1/s² from force to position; the output y = u
        // (C = 0, D = 1) has G(s) = 1 though A is singular.
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[1.0, 0.0]),
        )
        .unwrap();
        let g = dc_gains(&ss).unwrap();
        assert_eq!(g[(0, 0)], 1.0, "C = 0: G(s) = D");
        assert_eq!(g[(1, 0)], f64::INFINITY, "1/s² from force to position");
    }
}
