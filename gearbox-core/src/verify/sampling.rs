//! The random samples of a verification: parameters around their defaults, states and
//! inputs in their ranges, from a SplitMix64 generator (see the [module docs](super)).

use super::options::VerifyOptions;
use crate::model::Model;
use crate::model::params::{ParamKind, ParamSet};

/// SplitMix64 (Steele, Lea & Flood, 2014): small, fast, deterministic.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[a, b)`.
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// One sample's parameters, state and inputs.
pub(super) struct Point<const N: usize> {
    pub(super) p: Vec<f64>,
    pub(super) x: [f64; N],
    pub(super) u: Vec<f64>,
}

/// The samples of the module docs, deterministic in `opts.seed`.
pub(super) fn points<M: Model<N>, const N: usize>(opts: &VerifyOptions) -> Vec<Point<N>> {
    let info = <M::Params as ParamSet>::INFO;
    let defaults: Vec<f64> = info.iter().map(|i| i.default).collect();
    let mut rng = SplitMix(opts.seed);
    let ln_spread = opts.param_spread.ln();
    (0..opts.samples)
        .map(|_| {
            let mut p = defaults.clone();
            for _ in 0..100 {
                let draw: Vec<f64> = info
                    .iter()
                    .map(|i| {
                        if i.default != 0.0 {
                            i.default * (ln_spread * rng.uniform(-1.0, 1.0)).exp()
                        } else {
                            match i.kind {
                                ParamKind::Free => rng.uniform(-1.0, 1.0),
                                ParamKind::NonNegative => rng.unit(),
                                ParamKind::Positive => 1.0 - rng.unit(),
                            }
                        }
                    })
                    .collect();
                let valid = M::Params::from_values(&draw)
                    .map(|ps| ps.validate().is_ok())
                    .unwrap_or(false);
                if valid {
                    p = draw;
                    break;
                }
            }
            let x = core::array::from_fn(|i| {
                let v = rng.uniform(-opts.state_range, opts.state_range);
                if M::STATE_UNITS[i] == "m" {
                    v * opts.length_scale
                } else {
                    v
                }
            });
            let u = M::INPUTS
                .iter()
                .map(|_| rng.uniform(-opts.input_range, opts.input_range))
                .collect();
            Point { p, x, u }
        })
        .collect()
}
