//! The step metrics of a run's output. By default the accurate ones: `stepinfo`'s rise,
//! settling, overshoot and peak against the equilibrium of the final inputs, and the damped
//! period twice, from the dominant oscillatory pair of the linearisation at that equilibrium
//! (`2π/ωd`, exact for the small motion about it) and from the output's maxima refined on the
//! dense output (their median spacing; maxima below the solver's tolerance are ripple, not
//! oscillation). `--metrics report` prints the report's method instead (its
//! `compute_metrics`: the mean of the last 10 % as the steady value, the mean spacing of
//! the grid's peaks as the period). The JSON always has both.

use serde_json::json;

use super::Run;
use gearbox::{
    AccurateMetrics, AccurateOptions, Model, PoleDamping, ReportMetrics, StepInfo, StepInfoOptions,
    accurate, dominant_pair, linearize, report_metrics, stepinfo,
};

/// Which metrics the text leads with.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Which {
    /// stepinfo against the final equilibrium; the damped period from the dominant pair and
    /// from refined peaks.
    #[default]
    Accurate,
    /// The report's compute_metrics (its Tables 2 and 3).
    Report,
}

/// Every metric of the output.
pub struct Metrics {
    pub report: Option<ReportMetrics>,
    pub stepinfo: Option<StepInfo>,
    /// The dominant oscillatory pair at the final equilibrium.
    pub pair: Option<PoleDamping>,
    /// The refined extrema of the dense output.
    pub peaks: Option<AccurateMetrics>,
}

/// The metrics of `r`'s first output; `mt`, `my` its samples with strictly increasing times.
pub fn compute<M: Model<N>, const N: usize>(
    m: &M,
    params: &M::Params,
    r: &Run<N>,
    mt: &[f64],
    my: &[f64],
) -> Metrics {
    let p = gearbox::ParamSet::values(params);
    // The report's metrics need 11 samples at least (a very short run has fewer).
    let report = report_metrics(mt, my).ok();
    let stepinfo = stepinfo(mt, my, r.y_final, &StepInfoOptions::default()).ok();
    // The linearisation about the final equilibrium (a model without switching elements:
    // one in a mode has its own linearisation, `gearbox linearize`).
    let pair = match &r.x_final {
        Some(x) if M::SWITCHES.is_empty() => {
            linearize(m, params, x, &r.u_end, M::OUTPUTS[r.output])
                .ok()
                .and_then(|ss| ss.poles().ok())
                .and_then(|poles| dominant_pair(&poles))
        }
        _ => None,
    };
    let y = |t: f64| match r.traj.sample(t) {
        Some((x, mode)) => {
            let u: Vec<f64> = r.signals.iter().map(|s| s.value(t)).collect();
            m.output_in(r.output, &p, &x.data.0[0], &u, &mode)
        }
        None => f64::NAN,
    };
    let opts = AccurateOptions {
        min_prominence: r.atol + r.rtol * r.y_final.abs(),
        ..AccurateOptions::default()
    };
    let peaks = accurate(y, mt, r.y_final, &opts).ok();
    Metrics {
        report,
        stepinfo,
        pair,
        peaks,
    }
}

/// NaN and infinities as `null`.
fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}

/// `metrics` of `simulate --json`: `stepinfo`, `period{pair, peaks}`, `report`.
pub fn json(mx: &Metrics, y_final: f64) -> serde_json::Value {
    // stepinfo's fields, and the final value it was measured against.
    let stepinfo = mx.stepinfo.map(|s| {
        let mut v = json!(s);
        v["steady_state"] = json!(y_final);
        v
    });
    let pair = mx.pair.map(|d| {
        json!({"period": 2.0 * std::f64::consts::PI / d.pole.im, "wn": d.wn, "zeta": d.zeta,
               "re": d.pole.re, "im": d.pole.im})
    });
    let peaks = mx.peaks.as_ref().map(|a| {
        json!({"period": num(a.period), "mean_period": num(a.mean_period), "maxima": a.maxima.len(),
               "ignored": a.ignored.len(), "max": a.max, "t_max": a.t_max})
    });
    json!({
        "report": mx.report.as_ref().map(|rep| json!({"steady_state": rep.steady_state, "overshoot": rep.overshoot, "period": rep.period,
                   "peaks": rep.peak_times.iter().zip(&rep.peak_values).map(|(t, y)| json!({"t": t, "y": y})).collect::<Vec<_>>()})),
        "stepinfo": stepinfo,
        "period": {"pair": pair, "peaks": peaks},
    })
}

/// The metrics as text lines, led by the chosen kind.
pub fn lines(mx: &Metrics, y_final: f64, which: Which) -> Vec<String> {
    let mut out = Vec::new();
    if which == Which::Report {
        if let Some(rep) = &mx.report {
            out.push(format!(
                "report metrics:   steady {:.6e}, overshoot {:.6e}, period {:.6} s ({} peaks)",
                rep.steady_state,
                rep.overshoot,
                rep.period,
                rep.peak_times.len()
            ));
        }
        return out;
    }
    if let Some(s) = mx.stepinfo {
        out.push(format!(
            "stepinfo:         rise {:.4} s, settling {:.4} s, overshoot {:.2} %, peak {:.6e} at {:.4} s (final {:.6e})",
            s.rise_time, s.settling_time, s.overshoot, s.peak, s.peak_time, y_final
        ));
    }
    let mut period = Vec::new();
    if let Some(d) = mx.pair {
        period.push(format!(
            "{:.6} s from the dominant pair at the final equilibrium (wn {:.4} rad/s, zeta {:.4})",
            2.0 * std::f64::consts::PI / d.pole.im,
            d.wn,
            d.zeta
        ));
    }
    if let Some(a) = &mx.peaks
        && a.period.is_finite()
    {
        let mut text = format!("{:.6} s from {} refined maxima", a.period, a.maxima.len());
        if let Some(d) = mx.pair {
            let linear = 2.0 * std::f64::consts::PI / d.pole.im;
            let off = (a.period - linear).abs() / linear;
            if off > 0.05 {
                text.push_str(&format!(
                    " ({:.0} % off the pair: maxima at the solver's error level; tighten --rtol)",
                    100.0 * off
                ));
            }
        }
        period.push(text);
    }
    if !period.is_empty() {
        out.push(format!("damped period:    {}", period.join("; ")));
    }
    out
}
