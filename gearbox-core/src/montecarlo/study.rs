//! The Monte Carlo study: draw the varied parameters of every sample, evaluate the samples
//! on several threads, and summarise every quantity.
//!
//! **Reproducible.** Sample `i` draws its parameters, in the order of the [`Vary`] list, from
//! its own generator [`SampleRng::for_sample`]`(seed, i)`, and its evaluation depends on
//! nothing else; the threads take blocks of samples as they become free but every result is
//! stored at its sample's index. The result is bit-identical for any number of threads.
//!
//! **Failures.** A sample whose drawn parameters the model rejects (a normal draw of a
//! negative inertia) or whose evaluation fails (see [`SampleError`]) is counted in
//! [`MonteCarlo::failed`], its values NaN; the first such sample's error is kept. Only a study
//! in which every sample fails is an error ([`MonteCarloError::AllFailed`]).

use thiserror::Error;

use super::distribution::Distribution;
use super::rng::SampleRng;
use super::sample::{SampleError, Scratch, StepSpec, evaluate, quantity_names, row_len};
use super::statistics::Summary;
use crate::model::Model;
use crate::model::params::{ParamError, ParamSet};
use crate::parallel::{map_blocks, map_chunks};

/// One varied parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// Its index in the model's parameters ([`ParamSet::INFO`]).
    pub index: usize,
    /// Its distribution.
    pub dist: Distribution,
}

/// How many samples, from which seed, on how many threads.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarloOptions {
    /// Number of samples (≥ 1).
    pub samples: usize,
    /// The study's seed.
    pub seed: u64,
    /// Threads (≥ 1; more than there are blocks is the same as as many as blocks).
    pub threads: usize,
    /// Most samples per block handed to a thread. Default 64: large enough that handing out
    /// blocks costs nothing against the samples' work. A small study uses smaller blocks, at
    /// least four per thread (`min(block, ⌈samples/(4·threads)⌉)`), so that every thread
    /// gets work.
    pub block: usize,
}

impl MonteCarloOptions {
    /// `samples` samples from `seed` on `threads` threads, blocks of 64.
    pub fn new(samples: usize, seed: u64, threads: usize) -> Self {
        MonteCarloOptions {
            samples,
            seed,
            threads,
            block: 64,
        }
    }
}

/// Why a study could not run.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MonteCarloError {
    /// No samples asked for.
    #[error("a Monte Carlo study needs at least one sample")]
    NoSamples,
    /// A varied parameter's index is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// A parameter is varied twice.
    #[error("parameter `{0}` is varied twice")]
    Twice(&'static str),
    /// A uniform distribution whose support the model rejects at an end.
    #[error("--vary {name}={dist}: the end {end} is rejected: {source}")]
    Support {
        /// The parameter.
        name: &'static str,
        /// Its distribution.
        dist: Distribution,
        /// The end rejected.
        end: f64,
        /// Why.
        source: ParamError,
    },
    /// Every sample failed.
    #[error("all {samples} samples failed; the first (sample {index}): {source}")]
    AllFailed {
        /// The number of samples.
        samples: usize,
        /// The first failed sample's index.
        index: usize,
        /// Its error.
        source: SampleError,
    },
}

/// The result of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarlo {
    /// The varied parameters' names, in the order of the [`Vary`] list.
    pub params: Vec<&'static str>,
    /// The quantities' names (see [`quantity_names`]), modes that no sample has left out.
    pub names: Vec<String>,
    /// The drawn values, `params.len()` per sample, sample after sample.
    pub draws: Vec<f64>,
    /// The quantities, `names.len()` per sample, sample after sample; NaN where a sample
    /// failed or a quantity does not exist for it.
    pub values: Vec<f64>,
    /// Whether each sample failed.
    pub failed: Vec<bool>,
    /// The first failed sample and its error.
    pub first_failure: Option<(usize, SampleError)>,
    /// The statistics of each quantity (in the order of `names`), over its finite values.
    pub stats: Vec<Summary>,
    /// The statistics of each varied parameter's draws (in the order of `params`).
    pub param_stats: Vec<Summary>,
}

impl MonteCarlo {
    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.failed.len()
    }

    /// Number of failed samples.
    pub fn failures(&self) -> usize {
        self.failed.iter().filter(|f| **f).count()
    }

    /// The values of quantity `name` over the samples (NaN where absent), if it exists.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        let w = self.names.len();
        Some(self.values.iter().skip(j).step_by(w).copied().collect())
    }
}

/// Every parameter of `base` that is not zero, uniform within `±fraction` of its value
/// (`fraction` in `(0, 1)`; `uniform(v(1 − f), v(1 + f))`, the ends swapped for a negative
/// value), in declaration order. A parameter at zero has no relative spread and stays fixed.
pub fn vary_all<P: ParamSet>(base: &P, fraction: f64) -> Vec<Vary> {
    base.values()
        .iter()
        .enumerate()
        .filter_map(|(index, &v)| {
            let (a, b) = (v * (1.0 - fraction), v * (1.0 + fraction));
            let dist = Distribution::uniform(a.min(b), a.max(b)).ok()?;
            Some(Vary { index, dist })
        })
        .collect()
}

/// Check the varied parameters: each one once, each uniform's ends accepted by the model
/// (with every other parameter at `base`).
///
/// Errors: [`MonteCarloError::Param`] for an index out of range, [`MonteCarloError::Twice`],
/// [`MonteCarloError::Support`].
pub fn check_vary<P: ParamSet>(base: &P, vary: &[Vary]) -> Result<(), MonteCarloError> {
    let values = base.values();
    for (i, v) in vary.iter().enumerate() {
        let info = P::INFO.get(v.index).ok_or(ParamError::Length {
            expected: P::INFO.len(),
            got: v.index + 1,
        })?;
        if vary[..i].iter().any(|w| w.index == v.index) {
            return Err(MonteCarloError::Twice(info.name));
        }
        if let Some((a, b)) = v.dist.support() {
            for end in [a, b] {
                let mut p = values.clone();
                p[v.index] = end;
                P::from_values(&p)
                    .and_then(|p| p.validate())
                    .map_err(|source| MonteCarloError::Support {
                        name: info.name,
                        dist: v.dist,
                        end,
                        source,
                    })?;
            }
        }
    }
    Ok(())
}

/// Run the study: `opts.samples` samples of `model` with the parameters `base`, those of
/// `vary` drawn, each evaluated as [`evaluate`] does with `spec`.
///
/// Errors: [`MonteCarloError::NoSamples`], the errors of [`check_vary`],
/// [`MonteCarloError::AllFailed`].
pub fn monte_carlo<M: Model<N>, const N: usize>(
    model: &M,
    base: &M::Params,
    vary: &[Vary],
    spec: &StepSpec,
    opts: &MonteCarloOptions,
) -> Result<MonteCarlo, MonteCarloError> {
    if opts.samples == 0 {
        return Err(MonteCarloError::NoSamples);
    }
    check_vary(base, vary)?;
    let (n, nv, w) = (opts.samples, vary.len(), row_len::<N>());
    let base_values = base.values();
    struct Block {
        draws: Vec<f64>,
        values: Vec<f64>,
        failed: Vec<bool>,
        first: Option<(usize, SampleError)>,
    }
    let block = opts.block.min(n.div_ceil(4 * opts.threads.max(1))).max(1);
    let blocks = map_blocks(
        n,
        block,
        opts.threads,
        || Scratch::new(*model, base_values.clone(), spec),
        |scratch, range| {
            let len = range.len();
            let mut b = Block {
                draws: Vec::with_capacity(len * nv),
                values: vec![f64::NAN; len * w],
                failed: vec![false; len],
                first: None,
            };
            for (k, i) in range.enumerate() {
                let mut rng = SampleRng::for_sample(opts.seed, i as u64);
                scratch.plant.p.copy_from_slice(&base_values);
                for v in vary {
                    let x = v.dist.sample(&mut rng);
                    scratch.plant.p[v.index] = x;
                    b.draws.push(x);
                }
                let out = &mut b.values[k * w..(k + 1) * w];
                if let Err(e) = evaluate::<M, N>(spec, scratch, out) {
                    out.fill(f64::NAN);
                    b.failed[k] = true;
                    if b.first.is_none() {
                        b.first = Some((i, e));
                    }
                }
            }
            b
        },
    );
    let mut draws = Vec::with_capacity(n * nv);
    let mut all = Vec::with_capacity(n * w);
    let mut failed = Vec::with_capacity(n);
    let mut first_failure = None;
    for b in blocks {
        draws.extend_from_slice(&b.draws);
        all.extend_from_slice(&b.values);
        failed.extend_from_slice(&b.failed);
        if first_failure.is_none() {
            first_failure = b.first;
        }
    }
    if failed.iter().all(|f| *f) {
        let (index, source) = first_failure.expect("a failed sample has its error");
        return Err(MonteCarloError::AllFailed {
            samples: n,
            index,
            source,
        });
    }
    // Keep the quantities some sample has (a mode slot no sample fills is left out).
    let names_all = quantity_names::<M, N>();
    let keep: Vec<usize> = (0..w)
        .filter(|&j| !names_all[j].starts_with("mode") || (0..n).any(|i| !all[i * w + j].is_nan()))
        .collect();
    let names: Vec<String> = keep.iter().map(|&j| names_all[j].clone()).collect();
    let nk = keep.len();
    let mut values = Vec::with_capacity(n * nk);
    for i in 0..n {
        values.extend(keep.iter().map(|&j| all[i * w + j]));
    }
    // The summaries of the quantities' and the draws' columns, the columns shared out
    // among the threads (each column's summary is computed on one thread, in one order).
    let summaries = map_chunks(nk + nv, opts.threads, |cols| {
        let mut column = Vec::with_capacity(n);
        cols.map(|c| {
            let (data, width, j) = if c < nk {
                (&values, nk, c)
            } else {
                (&draws, nv, c - nk)
            };
            column.clear();
            column.extend(
                data.iter()
                    .skip(j)
                    .step_by(width)
                    .copied()
                    .filter(|x| x.is_finite()),
            );
            Summary::of_vec(&mut column)
        })
        .collect::<Vec<_>>()
    });
    let mut summaries = summaries.into_iter().flatten();
    let stats = summaries.by_ref().take(nk).collect();
    let param_stats = summaries.collect();
    Ok(MonteCarlo {
        params: vary.iter().map(|v| M::Params::INFO[v.index].name).collect(),
        names,
        draws,
        values,
        failed,
        first_failure,
        stats,
        param_stats,
    })
}
