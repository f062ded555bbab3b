//! [`parameter_sweep`] over threads: the values cut into contiguous chunks, one per thread,
//! each chunk a sweep of its own with continuation inside it.
//!
//! **Continuation per chunk.** The first value of each chunk starts Newton from rest, as the
//! first value of a serial sweep does; every later value of the chunk starts from the
//! previous value's equilibrium. Each chunk is therefore exactly the serial sweep of its
//! values, and the points differ from those of one serial sweep over all the values only
//! where Newton stops: the equilibria agree to Newton's tolerance (the `xtol` of
//! [`EquilibriumOptions`](crate::EquilibriumOptions), relative `1e-12`), the iteration counts
//! of a chunk's first point may differ. A model with several equilibria at one value could
//! converge to another one from rest than by continuation; a serial sweep (`threads = 1`) is
//! then the reference.
//!
//! With `threads = 1` this is [`parameter_sweep`] itself.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::parameter_sweep::{SweepError, SweepPoint, parameter_sweep_in};
#[cfg(any(test, doc))]
use super::parameter_sweep::parameter_sweep;
use crate::model::Model;
use crate::model::params::{ParamError, ParamSet};
use crate::operating_point::ModeRequest;
use crate::parallel::map_chunks;

/// Sweep `param` of `base` over `values` at the constant inputs `u` on `threads` threads
/// (see the module documentation); `on_point(done)` is called, from any of the threads,
/// with the number of points finished so far.
///
/// Errors: as [`parameter_sweep`]; every value is checked before any computation, and when
/// several chunks fail, the error of the first failed point in value order is returned,
/// with its index and the total among all the values.
pub fn parameter_sweep_parallel<M: Model<N>, const N: usize>(
    model: &M,
    base: &M::Params,
    param: &str,
    values: &[f64],
    u: &[f64],
    threads: usize,
    on_point: impl Fn(usize) + Sync,
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    parameter_sweep_parallel_in(
        model,
        base,
        param,
        values,
        u,
        &ModeRequest::none(),
        threads,
        on_point,
    )
}

/// [`parameter_sweep_parallel`] in the mode `mode` fixes (see
/// [`parameter_sweep_in`]).
///
/// Errors: as [`parameter_sweep_parallel`].
#[allow(clippy::too_many_arguments)]
pub fn parameter_sweep_parallel_in<M: Model<N>, const N: usize>(
    model: &M,
    base: &M::Params,
    param: &str,
    values: &[f64],
    u: &[f64],
    mode: &ModeRequest,
    threads: usize,
    on_point: impl Fn(usize) + Sync,
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    for &v in values {
        let mut p = base.clone();
        p.set(param, v)?;
        p.validate().map_err(|e: ParamError| SweepError::Param(e))?;
    }
    let done = AtomicUsize::new(0);
    let total = values.len();
    let chunks = map_chunks(total, threads, |range| {
        let start = range.start;
        parameter_sweep_in(model, base, param, &values[range], u, mode, |_| {
            on_point(done.fetch_add(1, Ordering::Relaxed) + 1);
        })
        .map_err(|e| match e {
            SweepError::Point {
                index,
                param,
                value,
                source,
                ..
            } => SweepError::Point {
                index: start + index,
                total,
                param,
                value,
                source,
            },
            e => e,
        })
    });
    let mut out = Vec::with_capacity(total);
    for c in chunks {
        out.extend(c?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_models::{Rigid, TiltParams};

    #[test]
    fn chunks_agree_with_the_serial_sweep() {
        let base = TiltParams::default();
        let values = crate::sweep_values(500.0, 2000.0, 13, false);
        let serial = parameter_sweep(&Rigid, &base, "k1", &values, &[1.0], |_| ()).unwrap();
        for threads in [1, 2, 5] {
            let par =
                parameter_sweep_parallel(&Rigid, &base, "k1", &values, &[1.0], threads, |_| ())
                    .unwrap();
            assert_eq!(par.len(), serial.len());
            for (a, b) in par.iter().zip(&serial) {
                assert_eq!(a.value, b.value);
                for i in 0..3 {
                    assert!((a.x[i] - b.x[i]).abs() <= 1e-10 * b.x[i].abs().max(1e-300));
                }
                for (ma, mb) in a.modes.iter().zip(&b.modes) {
                    assert!((ma.wn - mb.wn).abs() <= 1e-9 * mb.wn);
                }
            }
        }
        assert!(matches!(
            parameter_sweep_parallel(&Rigid, &base, "k1", &[1.0, -1.0], &[1.0], 2, |_| ()),
            Err(SweepError::Param(_))
        ));
    }
}
