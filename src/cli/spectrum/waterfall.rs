//! The run-up waterfall of `gearbox spectrum --waterfall`: short-time spectra over the
//! whole run, and the reference body's order slices on the same grid.

use gearbox::Model;
use gearbox::spectrum::{self as sp, OrderSlice, Slice, Uniform};

use super::{Args, Checked, MAX_POINTS, MAX_WATERFALL_SAMPLES, Reference, Sampler, failed};
use crate::cli::CliError;

/// The waterfall of the whole run: segments of `segment` seconds, sampled as finely as the
/// record (rounded to a power of two, at least 16 points).
pub(super) struct WaterfallRun {
    pub(super) slices: Vec<Slice>,
    pub(super) orders: Option<Vec<OrderSlice>>,
    /// The run's speed of the reference body on the waterfall's grid.
    pub(super) speed: Option<Uniform>,
    pub(super) segment_points: usize,
}

pub(super) fn waterfall_run<M: Model<N>, const N: usize>(
    s: &Sampler<'_, M, N>,
    a: &Args,
    c: &Checked,
    reference: Option<&Reference>,
) -> Result<WaterfallRun, CliError> {
    let dt_record = (a.t_end - c.from) / a.points as f64;
    let segment_points = ((c.segment / dt_record).ceil() as usize)
        .clamp(sp::MIN_POINTS, MAX_POINTS)
        .next_power_of_two();
    let dt = c.segment / segment_points as f64;
    let samples = (a.t_end / dt).floor() as usize;
    if samples > MAX_WATERFALL_SAMPLES {
        return Err(CliError::Usage(format!(
            "--segment {}: {samples} samples of the run at this resolution; give a longer segment or fewer --points",
            c.segment
        )));
    }
    let t1 = samples as f64 * dt;
    let window = a.window.window();
    let signal =
        sp::resample_fn(|t| s.output(t), 0.0, t1, samples).map_err(|e| failed("--waterfall", e))?;
    let slices = sp::waterfall(&signal, segment_points, a.overlap, window)
        .map_err(|e| failed("--waterfall", e))?;
    let (orders, speed) = match reference {
        Some(r) => {
            let speed = sp::resample_fn(|t| s.speed(&r.row, t), 0.0, t1, samples)
                .map_err(|e| failed("--waterfall", e))?;
            // A segment where the body stands still has no orders; the Hz waterfall stands.
            let orders =
                sp::order_waterfall(&signal, &speed.values, segment_points, a.overlap, window).ok();
            (orders, Some(speed))
        }
        None => (None, None),
    };
    Ok(WaterfallRun {
        slices,
        orders,
        speed,
        segment_points,
    })
}
