//! Event detection on a step's continuous extension: the guards of the mode sampled across
//! each accepted step, a sign change located by the Illinois method, and a guard that dips
//! below zero and back between two samples found from its slopes.
//!
//! **Samples.** The guards are evaluated at the step's start, at `points` interior points and
//! at its end, and at least every `spacing` (a sixteenth of the fastest input's
//! [`Signal::time_scale`](crate::Signal::time_scale)), so a guard driven by an oscillating
//! input on a long step of a stuck train is seen.
//!
//! **Dips.** Samples of equal sign do not show a guard that crosses zero and comes back
//! between them: a brief loss of contact of a backlash inside one explicit step, a slip that
//! reverses and recovers. Each sub-interval's guard slopes at both ends (one-sided
//! differences on the interpolant, which is a polynomial in `t`) tell whether it has an
//! interior minimum: falling at the start and rising at the end. Where one does, the minimum
//! is located by golden-section search on the interpolant; a negative minimum is a crossing
//! before it, located by the Illinois method between the sub-interval's start and the
//! minimum. A sub-interval whose guard falls and rises more than once is not resolved; the
//! samples make that rare.
//!
//! **Levels.** A mode is accepted with its guards `≥ 0` up to the decision's tolerance
//! ([`ModeOptions`](crate::ModeOptions)), so a guard may start a segment slightly negative
//! (a stuck element's torque at its limit by rounding). Such a guard fires when it has
//! fallen to twice its starting value: a torque that keeps rising past the limit ends the
//! mode, where a crossing of zero would never come.

use super::complementarity::{self, Exit};
use super::signal_plant::SignalPlant;
use crate::model::{Model, SwitchValues};
use crate::ode::{DenseStep, StepControl, StepObserver};
use crate::roots::illinois::illinois;

/// Guard samples per [`Signal::time_scale`](crate::Signal::time_scale) of the fastest input.
pub(crate) const GUARD_SAMPLES_PER_SCALE: f64 = 16.0;
/// Most guard samples in one step.
const MAX_GUARD_SAMPLES: usize = 4096;
/// The slope difference's offset, as a fraction of a sub-interval.
const SLOPE_OFFSET: f64 = 1e-6;
/// Golden-section iterations for a dip's minimum (the bracket shrinks by 0.618 each: 1e-9
/// of the sub-interval after 43).
const GOLDEN_ITERATIONS: usize = 43;

/// Watches a segment's steps for a guard changing sign.
pub(crate) struct Guards<'a, M: Model<N>, const N: usize> {
    plant: &'a SignalPlant<'a, M>,
    points: usize,
    /// The widest spacing of the guard samples (infinite without oscillating inputs).
    spacing: f64,
    tol: f64,
    /// The first guard crossing of the segment: its time and which guard.
    pub(crate) fired: Option<(f64, Exit)>,
    values: Vec<SwitchValues>,
    /// The level each guard fires at: 0, or twice a negative starting value (see the
    /// module docs); set at the segment's first step.
    level: Vec<f64>,
}

impl<'a, M: Model<N>, const N: usize> Guards<'a, M, N> {
    /// A watcher for one segment of `plant` in its mode.
    pub(crate) fn new(
        plant: &'a SignalPlant<'a, M>,
        points: usize,
        spacing: f64,
        tol: f64,
    ) -> Self {
        Guards {
            plant,
            points,
            spacing,
            tol,
            fired: None,
            values: vec![SwitchValues::default(); M::SWITCHES.len()],
            level: Vec::new(),
        }
    }

    /// Every guard value at `t` on the step's interpolant, less its level.
    fn at(&mut self, step: &DenseStep<N>, t: f64) -> Vec<f64> {
        let mut g = self.raw(step, t);
        for (g, l) in g.iter_mut().zip(&self.level) {
            *g -= l;
        }
        g
    }

    /// Every guard value at `t` on the step's interpolant.
    fn raw(&mut self, step: &DenseStep<N>, t: f64) -> Vec<f64> {
        let x = step.eval(t);
        let (u, n) = self.plant.u(t);
        self.plant.model.switch_values(
            self.plant.p,
            &x.data.0[0],
            &u[..n],
            &self.plant.mode,
            &mut self.values,
        );
        let mut g = Vec::with_capacity(2 * self.values.len());
        for (i, v) in self.values.iter().enumerate() {
            let mode = &self.plant.mode;
            let [a, b] = complementarity::guards(&M::SWITCHES[i], mode.phase(i), mode.branch(i), v);
            g.push(a);
            g.push(b);
        }
        g
    }

    /// Where guard `slot`, positive at `s0` and `s1`, falling after `s0` and rising before
    /// `s1`, is least in `[s0, s1]` (golden-section search), if it is negative there.
    fn dip(&mut self, step: &DenseStep<N>, slot: usize, s0: f64, s1: f64) -> Option<(f64, f64)> {
        const R: f64 = 0.618_033_988_749_894_8;
        let (mut a, mut b) = (s0, s1);
        let mut c = b - R * (b - a);
        let mut d = a + R * (b - a);
        let mut gc = self.at(step, c)[slot];
        let mut gd = self.at(step, d)[slot];
        for _ in 0..GOLDEN_ITERATIONS {
            if gc.min(gd) < 0.0 {
                break;
            }
            if gc < gd {
                b = d;
                d = c;
                gd = gc;
                c = b - R * (b - a);
                gc = self.at(step, c)[slot];
            } else {
                a = c;
                c = d;
                gc = gd;
                d = a + R * (b - a);
                gd = self.at(step, d)[slot];
            }
        }
        let (t, g) = if gc <= gd { (c, gc) } else { (d, gd) };
        (g < 0.0).then_some((t, g))
    }
}

impl<M: Model<N>, const N: usize> StepObserver<N> for Guards<'_, M, N> {
    fn accepted(&mut self, step: &DenseStep<N>) -> StepControl {
        if M::SWITCHES.is_empty() {
            return StepControl::Continue;
        }
        let (t0, t1) = (step.t0(), step.t1());
        if self.level.is_empty() {
            self.level = self
                .raw(step, t0)
                .iter()
                .map(|&g| 2.0 * g.min(0.0))
                .collect();
        }
        let mut prev_t = t0;
        let mut prev = self.at(step, t0);
        // Samples at most `spacing` apart (capped, so a huge step under a fast sine stays
        // bounded work; the step control keeps such steps rare).
        let needed = ((t1 - t0).abs() / self.spacing).ceil();
        let k = if needed.is_finite() {
            (self.points + 1).max((needed as usize).min(MAX_GUARD_SAMPLES))
        } else {
            self.points + 1
        };
        for j in 1..=k {
            let t = if j == k {
                t1
            } else {
                t0 + (t1 - t0) * (j as f64 / k as f64)
            };
            let g = self.at(step, t);
            let tol = self.tol * t.abs().max(1.0);
            // The earliest crossing among the guards that go from ≥ 0 to < 0 here.
            let mut best: Option<(f64, usize)> = None;
            for (slot, (&a, &b)) in prev.iter().zip(&g).enumerate() {
                if !(a >= 0.0 && b < 0.0) {
                    continue;
                }
                let mut gi = |s: f64| self.at(step, s)[slot];
                let ts = illinois(&mut gi, prev_t, a, t, b, tol, 200);
                if best.is_none_or(|(tb, _)| ts < tb) {
                    best = Some((ts, slot));
                }
            }
            // A guard positive at both samples that falls after the first and rises before
            // the second has a minimum between them: a crossing if it is negative.
            if prev.iter().zip(&g).any(|(&a, &b)| a > 0.0 && b >= 0.0) {
                let delta = SLOPE_OFFSET * (t - prev_t);
                let after = self.at(step, prev_t + delta);
                let before = self.at(step, t - delta);
                for slot in 0..g.len() {
                    let (a, b) = (prev[slot], g[slot]);
                    let dips = a > 0.0 && b >= 0.0 && after[slot] < a && before[slot] < b;
                    if !dips {
                        continue;
                    }
                    if let Some((tm, gm)) = self.dip(step, slot, prev_t, t) {
                        let mut gi = |s: f64| self.at(step, s)[slot];
                        let ts = illinois(&mut gi, prev_t, a, tm, gm, tol, 200);
                        if best.is_none_or(|(tb, _)| ts < tb) {
                            best = Some((ts, slot));
                        }
                    }
                }
            }
            if let Some((ts, slot)) = best {
                self.fired = Some((
                    ts,
                    Exit {
                        element: slot / 2,
                        slot: slot % 2,
                    },
                ));
                return StepControl::Stop { t: ts };
            }
            prev = g;
            prev_t = t;
        }
        StepControl::Continue
    }
}
