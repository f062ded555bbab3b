//! The mismatch rule of the [module docs](super): each quantity's worst relative mismatch
//! over the samples, against the floor of its typical size.

use super::report::{EquationCheck, Sample};
use super::sampling::Point;

/// `|g − h|` over the scale of the rule; `∞` when a value is non-finite (unless both are
/// the same infinity).
fn relative(g: f64, h: f64, typical: f64) -> f64 {
    if !(g.is_finite() && h.is_finite()) {
        return if g == h { 0.0 } else { f64::INFINITY };
    }
    let d = (g - h).abs();
    if d == 0.0 {
        return 0.0;
    }
    d / g.abs().max(h.abs()).max(typical)
}

/// Compare `values[sample][k] = (generated, hand)` for each quantity `k` named by `names`.
pub(super) fn compare<const N: usize>(
    pts: &[Point<N>],
    values: &[Vec<(f64, f64)>],
    names: &[(&'static str, Option<&'static str>, usize, Option<usize>)],
    tolerance: f64,
) -> Vec<EquationCheck> {
    names
        .iter()
        .enumerate()
        .map(|(k, &(state, variable, row, column))| {
            let (mut sum, mut count) = (0.0, 0usize);
            for v in values {
                let (g, h) = v[k];
                if g.is_finite() && h.is_finite() {
                    let m = g.abs().max(h.abs());
                    sum += m * m;
                    count += 1;
                }
            }
            let typical = if count > 0 {
                (sum / count as f64).sqrt()
            } else {
                0.0
            };
            let (mut worst, mut at) = (-1.0_f64, 0usize);
            for (s, v) in values.iter().enumerate() {
                let r = relative(v[k].0, v[k].1, typical);
                if r > worst {
                    worst = r;
                    at = s;
                }
            }
            let pt = &pts[at];
            EquationCheck {
                state,
                variable,
                row,
                column,
                worst_relative: worst,
                typical,
                worst_sample: Sample {
                    index: at,
                    params: pt.p.clone(),
                    x: pt.x.to_vec(),
                    u: pt.u.clone(),
                    generated: values[at][k].0,
                    hand: values[at][k].1,
                },
                passed: worst <= tolerance,
            }
        })
        .collect()
}
