//! Layout: where the plots, the legend and the annotation boxes go, decided from a
//! [`FigureSpec`] before anything is drawn. The result, a [`Plan`] in drawing units (plot
//! areas, axes with their ticks and labels, legend and annotation boxes), is what
//! [`super::render`] draws; this module knows nothing of plotters' drawing.
//!
//! The vertical layout is fixed by the font sizes (title, a strip above each panel for an
//! axis factor, the x tick labels and description under the last panel). The left label
//! area is as wide as the widest y tick label of any panel, so that stacked panels line up.
//! Then, for each panel, the legend goes to the corner whose box crosses the fewest curve
//! segments (upper right first) and each annotation to the side of its dot that covers the
//! least; when no corner is free, or an annotation near the top does not fit, the panel's y
//! range is extended upwards by the height it needs and the layout is redone (twice at most).

use super::axis::Axis;
use super::error::PlotError;
use super::spec::{FigureSpec, Panel, XKind, YKind};
use super::text::{self, DESC_PX, LEGEND_PX, NOTE_PX, S, SF, TICK_PX, TITLE_PX};

/// Outer margins, in units (CSS pixels times `S`).
const MARGIN_TOP: i32 = 12 * S;
const MARGIN_LEFT: i32 = 12 * S;
const MARGIN_BOTTOM: i32 = 10 * S;
/// Space above each plot (room for a `×10ⁿ` axis factor).
const PANEL_TOP: i32 = 20 * S;
/// Gap between stacked panels, besides `PANEL_TOP`.
const PANEL_GAP: i32 = 6 * S;
/// Distance from the axis to its tick labels (plotters: twice the tick length).
pub(crate) const TICK_LEN: i32 = 5 * S;
const LABEL_DIST: i32 = 2 * TICK_LEN;
/// Margin added to each end of a y range, as a fraction of the data span, so that curves
/// stay off the frame.
const PAD: f64 = 0.03;
/// An end of a y range moves out to the next tick when that widens the range by at most
/// this fraction; otherwise the frame ends between ticks.
const SNAP: f64 = 0.06;
/// Smallest plot, below which the figure is refused as too small.
const MIN_PLOT: i32 = 60 * S;

/// Legend geometry.
pub(crate) const LEGEND_PAD: f64 = 8.0 * SF;
pub(crate) const LEGEND_SAMPLE: f64 = 30.0 * SF;
pub(crate) const LEGEND_ROW: f64 = LEGEND_PX * 1.6;
const LEGEND_INSET: f64 = 8.0 * SF;

/// Annotation box padding and distance from its dot.
pub(crate) const NOTE_PAD: f64 = 5.0 * SF;
const NOTE_OFFSET: f64 = 7.0 * SF;

/// A rectangle in canvas pixels; `r` and `b` are exclusive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub l: f64,
    pub t: f64,
    pub r: f64,
    pub b: f64,
}

impl Rect {
    fn inflate(self, d: f64) -> Rect {
        Rect {
            l: self.l - d,
            t: self.t - d,
            r: self.r + d,
            b: self.b + d,
        }
    }

    fn overlaps(&self, o: &Rect) -> bool {
        self.l < o.r && o.l < self.r && self.t < o.b && o.t < self.b
    }

    fn inside(&self, o: &Rect) -> bool {
        self.l >= o.l && self.r <= o.r && self.t >= o.t && self.b <= o.b
    }

    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.l && x <= self.r && y >= self.t && y <= self.b
    }

    /// Does the segment from `p` to `q` cross the rectangle? (Liang–Barsky clipping.)
    fn crossed_by(&self, p: (f64, f64), q: (f64, f64)) -> bool {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let mut t0: f64 = 0.0;
        let mut t1: f64 = 1.0;
        for (num, den) in [
            (p.0 - self.l, -dx),
            (self.r - p.0, dx),
            (p.1 - self.t, -dy),
            (self.b - p.1, dy),
        ] {
            if den == 0.0 {
                if num < 0.0 {
                    return false;
                }
            } else {
                let t = num / den;
                if den < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// The legend of a panel: its box and the curves listed, in order.
#[derive(Clone, Debug)]
pub(crate) struct LegendPlan {
    pub rect: Rect,
    pub entries: Vec<usize>,
}

/// Where one panel goes.
#[derive(Clone, Debug)]
pub(crate) struct PanelPlan {
    /// Plot area in canvas pixels (`r`, `b` exclusive).
    pub l: i32,
    pub t: i32,
    pub r: i32,
    pub b: i32,
    /// The y axis.
    pub y: Axis,
    /// The legend, if the panel has one.
    pub legend: Option<LegendPlan>,
    /// The box of each annotation, in the order of `Panel::notes`.
    pub notes: Vec<Rect>,
}

impl PanelPlan {
    /// Pixel of a data point, as plotters maps it.
    pub fn pixel(&self, x: &Axis, (vx, vy): (f64, f64)) -> (f64, f64) {
        (
            f64::from(x.pixel(vx, (self.l, self.r - 1))),
            f64::from(self.y.pixel(vy, (self.b - 1, self.t))),
        )
    }

    fn area(&self) -> Rect {
        Rect {
            l: f64::from(self.l),
            t: f64::from(self.t),
            r: f64::from(self.r),
            b: f64::from(self.b),
        }
    }
}

/// The whole figure's layout.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    /// Shared x axis.
    pub x: Axis,
    /// Width of the y label area (tick labels and description) left of the plots.
    pub left_area: i32,
    /// Height of the x label area under the last plot.
    pub bottom_area: i32,
    /// Top edge of the title.
    pub title_top: i32,
    /// The panels, top to bottom.
    pub panels: Vec<PanelPlan>,
}

/// Lays out `spec` on a `width × height` canvas.
pub(crate) fn plan(spec: &FigureSpec, width: u32, height: u32) -> Result<Plan, PlotError> {
    let too_small = PlotError::TooSmall { width, height };
    let (w, h) = (
        i32::try_from(width).map_err(|_| too_small.clone())?,
        i32::try_from(height).map_err(|_| too_small.clone())?,
    );
    let n = spec.panels.len() as i32;
    let title_h = if spec.title.is_empty() {
        0
    } else {
        (TITLE_PX * 1.3).ceil() as i32
    };
    let bottom_area = LABEL_DIST + (TICK_PX * 1.15).ceil() as i32 + 8 * S + (DESC_PX * 1.25) as i32;
    let top = MARGIN_TOP + title_h;
    let avail = h - top - MARGIN_BOTTOM - bottom_area - n * PANEL_TOP - (n - 1) * PANEL_GAP;
    let ph = if n > 0 { avail / n } else { 0 };
    if ph < MIN_PLOT {
        return Err(too_small);
    }
    let tops: Vec<i32> = (0..n)
        .map(|i| crisp_up(top + PANEL_TOP + i * (ph + PANEL_TOP + PANEL_GAP)))
        .collect();

    let mut reserve = vec![0.0_f64; spec.panels.len()];
    let mut attempt = 0;
    loop {
        let ys: Vec<Axis> = spec
            .panels
            .iter()
            .zip(&reserve)
            .map(|(p, &res)| y_axis(p, ph, res))
            .collect();
        let widest = ys
            .iter()
            .flat_map(|a| a.labels.iter())
            .map(|s| text::width(s, TICK_PX, false))
            .fold(0.0, f64::max);
        let left_area = (DESC_PX * 1.3 + 10.0 * SF + widest).ceil() as i32 + LABEL_DIST;
        // The frame's left side, at l − 1, on a pixel centre.
        let l = crisp_up(MARGIN_LEFT + left_area - 1) + 1;

        // The x axis depends on the plot width, which depends on how far the last tick label
        // sticks out on the right: two passes settle it.
        let mut right_margin = 24 * S;
        let mut x = x_axis(spec, w - right_margin - l);
        for _ in 0..2 {
            let r = w - right_margin;
            let overhang = match (x.major.last(), x.labels.last()) {
                (Some(&v), Some(s)) => {
                    let px = f64::from(x.pixel(v, (l, r - 1)));
                    px + text::width(s, TICK_PX, false) / 2.0 + 6.0 * SF - f64::from(r)
                }
                _ => 0.0,
            };
            let need = (24 * S).max(right_margin + overhang.ceil() as i32);
            if need <= right_margin {
                break;
            }
            right_margin = need;
            x = x_axis(spec, w - right_margin - l);
        }
        let r = crisp_down(w - right_margin - 1) + 1;
        if r - l < MIN_PLOT {
            return Err(too_small);
        }

        let mut panels = vec![];
        let mut more = false;
        for (i, (panel, y)) in spec.panels.iter().zip(ys).enumerate() {
            let mut pp = PanelPlan {
                l,
                t: tops[i],
                r,
                b: crisp_down(tops[i] + ph),
                y,
                legend: None,
                notes: vec![],
            };
            let extra = place(panel, &x, &mut pp);
            if extra > 0.0 && attempt < 2 {
                reserve[i] = (reserve[i] + extra).min(0.6 * f64::from(ph));
                more = true;
            }
            panels.push(pp);
        }
        if !more {
            return Ok(Plan {
                x,
                left_area,
                bottom_area,
                title_top: MARGIN_TOP,
                panels,
            });
        }
        attempt += 1;
    }
}

/// The smallest `u ≥ v` at the centre of a CSS pixel, where a line one pixel wide is crisp.
pub(crate) fn crisp_up(v: i32) -> i32 {
    v + (S / 2 - v).rem_euclid(S)
}

/// The largest `u ≤ v` at the centre of a CSS pixel.
pub(crate) fn crisp_down(v: i32) -> i32 {
    v - (v - S / 2).rem_euclid(S)
}

/// The shared x axis over every panel's curves and annotations.
fn x_axis(spec: &FigureSpec, plot_w: i32) -> Axis {
    let max_ticks = (plot_w / (85 * S)).max(2) as usize;
    let xs = spec.panels.iter().flat_map(|p| {
        p.curves
            .iter()
            .flat_map(|c| c.pts.iter().map(|p| p.0))
            .chain(p.notes.iter().map(|n| n.x))
    });
    let (lo, hi) = bounds(xs);
    match &spec.x_kind {
        XKind::Linear => Axis::linear(lo, hi, max_ticks, 0.0),
        XKind::Log => Axis::log10(lo, hi, (plot_w / (50 * S)).max(2) as usize),
        XKind::Category(names) => {
            // Names centred on their ticks need their width plus a gap between ticks.
            let widest = names
                .iter()
                .map(|s| text::width(s, TICK_PX, false))
                .fold(0.0, f64::max);
            let spacing = f64::from(plot_w) / names.len().max(1) as f64;
            let stride = ((widest + 12.0 * SF) / spacing).ceil().max(1.0) as usize;
            Axis::category(names, stride)
        }
    }
}

/// A panel's y axis: the data range padded by [`PAD`] (an end at exactly zero is kept, a
/// step response starts on the axis), each end moved out to the next tick when that is
/// close ([`SNAP`]), with `reserve` units kept free above the highest value.
fn y_axis(panel: &Panel, ph: i32, reserve: f64) -> Axis {
    let ys = panel
        .curves
        .iter()
        .flat_map(|c| c.pts.iter().map(|p| p.1))
        .chain(panel.notes.iter().map(|n| n.y))
        .chain(panel.zero_line.then_some(0.0));
    let (mut lo, mut hi) = bounds(ys);
    if matches!(panel.y_kind, YKind::Log) {
        // Whole decades around the data, no linear padding; with room reserved (a legend
        // that no corner fits), the top rises until that fraction of the height is free
        // above the data.
        let (lo, hi) = if lo > 0.0 { (lo, hi) } else { (1.0, 10.0) };
        let f = (reserve / f64::from(ph)).clamp(0.0, 0.6);
        let (a, b) = (lo.log10().floor(), hi.log10());
        let top = if f > 0.0 {
            10f64.powf((b - f * a) / (1.0 - f))
        } else {
            hi
        };
        return Axis::log10(lo, top, (ph / (45 * S)).max(2) as usize);
    }
    let span = hi - lo;
    if lo != 0.0 {
        lo -= PAD * span;
    }
    if hi != 0.0 {
        hi += PAD * span;
    }
    let max_ticks = (ph / (45 * S)).max(2) as usize;
    let make = |lo: f64, hi: f64| match panel.y_kind {
        YKind::Linear => Axis::linear(lo, hi, max_ticks, SNAP),
        YKind::Degrees => Axis::degrees(lo, hi, max_ticks, SNAP),
        YKind::Log => Axis::log10(lo, hi, max_ticks),
    };
    let f = (reserve / f64::from(ph)).clamp(0.0, 0.6);
    let mut top = hi;
    let mut a = make(lo, top);
    for _ in 0..8 {
        if f == 0.0 || a.hi - hi >= f * (a.hi - a.lo) * (1.0 - 1e-9) {
            break;
        }
        // The top that leaves a fraction f free above `hi` if the axis ended exactly there.
        top = (hi - f * a.lo) / (1.0 - f);
        top = top.max(a.hi + (a.hi - a.lo) * 1e-6);
        a = make(lo, top);
    }
    a
}

/// Smallest and largest of finite values (0, 1 when there are none).
fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo <= hi { (lo, hi) } else { (0.0, 1.0) }
}

/// Places the legend and the annotations of one panel. Returns the headroom in pixels the
/// panel should get above its data for a better placement (0 when all is well).
fn place(panel: &Panel, x: &Axis, pp: &mut PanelPlan) -> f64 {
    let area = pp.area();
    let segments: Vec<((f64, f64), (f64, f64))> = panel
        .curves
        .iter()
        .flat_map(|c| {
            let px: Vec<(f64, f64)> = c.pts.iter().map(|&p| pp.pixel(x, p)).collect();
            let pairs: Vec<_> = if px.len() == 1 {
                vec![(px[0], px[0])]
            } else {
                px.windows(2).map(|w| (w[0], w[1])).collect()
            };
            pairs
        })
        .collect();
    let dots: Vec<(f64, f64)> = panel
        .notes
        .iter()
        .map(|n| pp.pixel(x, (n.x, n.y)))
        .collect();
    let crossings = |r: &Rect| {
        let r = r.inflate(3.0 * SF);
        segments
            .iter()
            .filter(|(p, q)| r.crossed_by(*p, *q))
            .count()
            + 10 * dots
                .iter()
                .filter(|&&d| r.inflate(6.0 * SF).contains(d))
                .count()
    };
    let mut extra: f64 = 0.0;

    // Legend.
    let entries: Vec<usize> = (0..panel.curves.len())
        .filter(|&i| panel.legend && !panel.curves[i].label.is_empty())
        .collect();
    if !entries.is_empty() {
        let text_w = entries
            .iter()
            .map(|&i| text::width(&panel.curves[i].label, LEGEND_PX, false))
            .fold(0.0, f64::max);
        let lw = (LEGEND_PAD * 2.0 + LEGEND_SAMPLE + 8.0 + text_w).ceil();
        let lh = (LEGEND_PAD * 1.5 + LEGEND_ROW * entries.len() as f64).ceil();
        let (il, ir) = (area.l + LEGEND_INSET, area.r - LEGEND_INSET - lw);
        let (it, ib) = (area.t + LEGEND_INSET, area.b - LEGEND_INSET - lh);
        let corners = [(ir, it), (il, it), (ir, ib), (il, ib)];
        let mut best: Option<(usize, Rect)> = None;
        for (cx, cy) in corners {
            let rect = Rect {
                l: cx,
                t: cy,
                r: cx + lw,
                b: cy + lh,
            };
            let c = crossings(&rect);
            if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                best = Some((c, rect));
            }
        }
        if let Some((c, rect)) = best {
            if c > 0 {
                extra = extra.max(lh + LEGEND_INSET + 8.0 * SF - headroom(pp, x, panel));
            }
            pp.legend = Some(LegendPlan { rect, entries });
        }
    }

    // Annotations, in order, each avoiding the legend, the earlier boxes and the dots.
    let mut boxes: Vec<Rect> = vec![];
    for (note, &(px, py)) in panel.notes.iter().zip(&dots) {
        if note.text.is_empty() {
            // A bare dot: no box to place.
            boxes.push(Rect {
                l: px,
                t: py,
                r: px,
                b: py,
            });
            continue;
        }
        let bw = (text::width(&note.text, NOTE_PX, false) + 2.0 * NOTE_PAD).ceil();
        let bh = (NOTE_PX * 1.25 + 2.0 * NOTE_PAD * 0.6).ceil();
        let d = NOTE_OFFSET;
        let candidates = [
            (px + d, py - d - bh),              // above right
            (px - d - bw, py - d - bh),         // above left
            (px - bw / 2.0, py - 2.0 * d - bh), // above
            (px + 1.5 * d, py - bh / 2.0),      // right
            (px - 1.5 * d - bw, py - bh / 2.0), // left
            (px + d, py + d),                   // below right
            (px - d - bw, py + d),              // below left
            (px - bw / 2.0, py + 2.0 * d),      // below
        ];
        let inner = area.inflate(-3.0 * SF);
        let mut best: Option<(f64, Rect)> = None;
        for (k, (cx, cy)) in candidates.into_iter().enumerate() {
            let rect = Rect {
                l: cx,
                t: cy,
                r: cx + bw,
                b: cy + bh,
            };
            let mut score = 100.0 * crossings(&rect) as f64 + 0.01 * k as f64;
            if !rect.inside(&inner) {
                score += 1e4;
            }
            if let Some(lg) = &pp.legend
                && lg.rect.inflate(2.0 * SF).overlaps(&rect)
            {
                score += 1e4;
            }
            score += 1e4
                * boxes
                    .iter()
                    .filter(|b| b.inflate(2.0 * SF).overlaps(&rect))
                    .count() as f64;
            if best.as_ref().is_none_or(|(s, _)| score < *s) {
                best = Some((score, rect));
            }
        }
        if let Some((score, rect)) = best {
            // Covering a curve or leaving the plot: room above the dot fixes it when the
            // dot is near the top (a resonance peak usually is).
            if score >= 100.0 && py - area.t < bh + 3.0 * d {
                extra = extra.max(bh + 3.0 * d - (py - area.t));
            }
            boxes.push(rect);
        }
    }
    pp.notes = boxes;
    extra
}

/// Free pixels between the top of the plot and the highest data point of the panel.
fn headroom(pp: &PanelPlan, x: &Axis, panel: &Panel) -> f64 {
    let top = panel
        .curves
        .iter()
        .flat_map(|c| c.pts.iter())
        .map(|&p| pp.pixel(x, p).1)
        .fold(f64::INFINITY, f64::min);
    if top.is_finite() {
        (top - f64::from(pp.t)).max(0.0)
    } else {
        0.0
    }
}
