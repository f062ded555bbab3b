//! Where excitation lines cross natural frequencies.

use super::CampbellPoint;
use super::orders::Excitation;

/// A critical speed: harmonic `harmonic` of an excitation order at a mode's frequency.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Crossing {
    /// The excitation's name (`shaft(…)`, `mesh(…)`).
    pub excitation: String,
    /// Harmonic of the order (1, 2, 3, …).
    pub harmonic: usize,
    /// The mode's frequency at the crossing (Hz).
    pub mode_hz: f64,
    /// The reference speed of the crossing (rpm).
    pub speed_rpm: f64,
    /// Index of the mode (ascending frequency, from 0).
    pub mode: usize,
    /// The excitation order (per revolution of the reference body).
    pub order: f64,
}

/// Crossings of constant frequencies `modes_hz` with the lines `h·o·n/60`, `h = 1 ..=
/// harmonics`: at `n = 60·f/(h·o)`, kept where `lo ≤ n ≤ hi`; sorted by speed.
pub fn crossings(
    modes_hz: &[f64],
    excitations: &[Excitation],
    harmonics: usize,
    (lo, hi): (f64, f64),
) -> Vec<Crossing> {
    let mut out = Vec::new();
    for e in excitations {
        if e.order.is_nan() || e.order <= 0.0 {
            continue;
        }
        for h in 1..=harmonics {
            for (mode, &f) in modes_hz.iter().enumerate() {
                let n = 60.0 * f / (h as f64 * e.order);
                if n >= lo && n <= hi {
                    out.push(Crossing {
                        excitation: e.name.clone(),
                        harmonic: h,
                        mode_hz: f,
                        speed_rpm: n,
                        mode,
                        order: e.order,
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}

/// Crossings of the damped frequencies along the grid (the k-th oscillatory mode of each
/// point, where consecutive points have the same number of them) with the excitation
/// lines, by linear interpolation of `f_k(n) − h·o·n/60` between the points where it changes
/// sign.
pub fn damped_crossings(
    points: &[CampbellPoint],
    excitations: &[Excitation],
    harmonics: usize,
) -> Vec<Crossing> {
    let mut out = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.damped_hz.len() != b.damped_hz.len() {
            continue;
        }
        for e in excitations {
            for h in 1..=harmonics {
                let line = |n: f64| h as f64 * e.order * n / 60.0;
                for k in 0..a.damped_hz.len() {
                    let ga = a.damped_hz[k] - line(a.rpm);
                    let gb = b.damped_hz[k] - line(b.rpm);
                    if ga == 0.0 || ga * gb < 0.0 {
                        let t = ga / (ga - gb);
                        let n = a.rpm + t * (b.rpm - a.rpm);
                        out.push(Crossing {
                            excitation: e.name.clone(),
                            harmonic: h,
                            mode_hz: line(n),
                            speed_rpm: n,
                            mode: k,
                            order: e.order,
                        });
                    }
                }
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}
