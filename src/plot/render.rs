//! The renderer: a [`FigureSpec`] laid out by [`layout::plan`], drawn with plotters.
//!
//! [`render`] converts the requested size to drawing units, asks the layout for the plot
//! areas, axes, legend and annotation boxes, then draws one plotters chart per panel on a
//! shared SVG canvas: grid, curves, zero line, frame, annotations, legend.
//!
//! plotters' SVG backend has no dash attribute and splits a dashed series into one
//! `<polyline>` per dash; here a dashed curve is drawn as one polyline with a sentinel
//! opacity, which [`finish`] replaces with `opacity="1" stroke-dasharray="…"`. It also sets
//! round line joins on every polyline (sharp oscillations otherwise show mitred spikes),
//! snaps grid lines and boxes to whole pixels, and sets the document's size: the drawing is
//! made `S` times larger than requested (see [`super::text::S`]) and shown at the requested
//! size through its `viewBox`, because plotters rounds every coordinate to an integer.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle};
use plotters::prelude::{ChartBuilder, DrawingArea, IntoDrawingArea, LineSeries, SVGBackend};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBAColor, RGBColor, ShapeStyle, WHITE};

use super::axis::Axis;
use super::error::PlotError;
use super::layout::{self, LEGEND_PAD, LEGEND_ROW, LEGEND_SAMPLE, NOTE_PAD, PanelPlan, Plan};
use super::spec::{Curve, FigureSpec, Panel};
use super::text::{self, DESC_PX, INK, LEGEND_PX, NOTE_PX, S, TICK_PX, TITLE_PX};

/// Line width of the curves, in units (CSS pixels times `S`).
const CURVE_WIDTH: u32 = 2 * S as u32;
/// Width of the grid, the frame, the axes and the boxes: one CSS pixel.
const THIN: u32 = S as u32;
/// Radius of a dot (annotations, mode-shape vertices).
const DOT: i32 = 4 * S;
/// Marks a dashed curve's colour until [`finish`] swaps it for a dash pattern: an opacity
/// that no other element uses, exactly representable so that it prints as written.
const DASH_ALPHA: f64 = 0.998046875;
const DASH_ATTR: &str = r#"opacity="0.998046875""#;
/// 9 px dashes, 5 px gaps.
const DASH_PATTERN: &str = r#"opacity="1" stroke-dasharray="36 20""#;

/// Frame, axis and tick colour.
const FRAME: RGBColor = RGBColor(64, 64, 64);

/// Draws `spec` as an SVG document of `width × height` pixels: layout, drawing, finish.
pub(crate) fn render(spec: &FigureSpec, width: u32, height: u32) -> Result<String, PlotError> {
    let too_small = PlotError::TooSmall { width, height };
    let units = |v: u32| {
        v.checked_mul(S as u32)
            .filter(|&u| i32::try_from(u).is_ok())
            .ok_or_else(|| too_small.clone())
    };
    let (uw, uh) = (units(width)?, units(height)?);
    let plan = layout::plan(spec, uw, uh).map_err(|_| too_small)?;
    let svg = draw(spec, &plan, (uw, uh))?;
    Ok(finish(svg, (width, height), (uw, uh)))
}

/// Draws `spec`, laid out as `plan`, on a canvas of `uw × uh` units: the title, then each
/// panel. The SVG is plotters' own, before [`finish`].
fn draw(spec: &FigureSpec, plan: &Plan, (uw, uh): (u32, u32)) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (uw, uh)).into_drawing_area();
        root.fill(&WHITE).map_err(backend)?;
        if !spec.title.is_empty() {
            let p0 = &plan.panels[0];
            // A title too long for the canvas is set smaller (down to 60 %).
            let fit = f64::from(uw) * 0.96 / text::width(&spec.title, TITLE_PX, true);
            let px = TITLE_PX * fit.clamp(0.6, 1.0);
            let style = text::style(px, true).pos(Pos::new(HPos::Center, VPos::Top));
            // Centred over the plot, unless that would push it off the canvas.
            let half = (text::width(&spec.title, px, true) / 2.0) as i32;
            let cx = ((p0.l + p0.r) / 2)
                .min(uw as i32 - half - 4 * S)
                .max(half.min(uw as i32 / 2));
            root.draw_text(&spec.title, &style, (cx, plan.title_top))
                .map_err(backend)?;
        }
        let last = spec.panels.len() - 1;
        for (i, (panel, pp)) in spec.panels.iter().zip(&plan.panels).enumerate() {
            let x_desc = (i == last).then_some(spec.x_desc.as_str());
            draw_panel(&root, (uw, uh), plan, panel, pp, x_desc)?;
        }
        root.present().map_err(backend)?;
    }
    Ok(svg)
}

/// Draws one panel: grid and axes, curves, zero line, frame, annotations, legend.
fn draw_panel(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    (uw, uh): (u32, u32),
    plan: &Plan,
    panel: &Panel,
    pp: &PanelPlan,
    x_desc: Option<&str>,
) -> Result<(), PlotError> {
    let bottom_area = if x_desc.is_some() {
        plan.bottom_area
    } else {
        0
    };
    let size = |v: i32| u32::try_from(v.max(0)).unwrap_or(0);
    let (uw, uh) = (uw as i32, uh as i32);
    let mut chart = ChartBuilder::on(root)
        .margin_top(size(pp.t))
        .margin_left(size(pp.l - plan.left_area))
        .margin_right(size(uw - pp.r))
        .margin_bottom(size(uh - pp.b - bottom_area))
        .y_label_area_size(size(plan.left_area))
        .x_label_area_size(size(bottom_area))
        .build_cartesian_2d(plan.x.clone(), pp.y.clone())
        .map_err(backend)?;

    let mut mesh = chart.configure_mesh();
    mesh.bold_line_style(RGBAColor(0, 0, 0, 0.13).stroke_width(THIN))
        .light_line_style(RGBAColor(0, 0, 0, 0.055).stroke_width(THIN))
        .axis_style(FRAME.stroke_width(THIN))
        .set_all_tick_mark_size(layout::TICK_LEN)
        .x_label_style(text::style(TICK_PX, false))
        .y_label_style(text::style(TICK_PX, false))
        .axis_desc_style(text::style(DESC_PX, false))
        .y_desc(panel.y_desc.as_str());
    if let Some(d) = x_desc {
        mesh.x_desc(d);
    }
    mesh.draw().map_err(backend)?;

    if panel.zero_line && pp.y.lo < 0.0 && pp.y.hi > 0.0 {
        let line = PathElement::new(
            vec![(plan.x.lo, 0.0), (plan.x.hi, 0.0)],
            RGBAColor(0, 0, 0, 0.45).stroke_width(THIN),
        );
        chart.draw_series(std::iter::once(line)).map_err(backend)?;
    }
    for c in &panel.curves {
        chart
            .draw_series(LineSeries::new(c.pts.iter().copied(), curve_style(c)))
            .map_err(backend)?;
        if c.dots {
            let dots = c
                .pts
                .iter()
                .map(|&p| Circle::new(p, DOT, c.colour.filled()));
            chart.draw_series(dots).map_err(backend)?;
        }
    }
    // The frame lies on plotters' axis lines, just outside the plot on the left and below.
    outline(
        root,
        (pp.l - 1, pp.t),
        (pp.r - 1, pp.b),
        FRAME.stroke_width(THIN),
    )?;
    if let Some(m) = &pp.y.multiplier {
        let style = text::style(TICK_PX, false).pos(Pos::new(HPos::Left, VPos::Bottom));
        root.draw_text(m, &style, (pp.l, pp.t - 4 * S))
            .map_err(backend)?;
    }
    draw_notes(root, &plan.x, panel, pp)?;
    draw_legend(root, panel, pp)
}

/// A white translucent box with a border (light grey, or `border`).
fn draw_box(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    rect: &layout::Rect,
    opacity: f64,
    border: Option<RGBColor>,
) -> Result<(), PlotError> {
    let crisp = |v: f64| layout::crisp_down(v as i32);
    let corners = [
        (crisp(rect.l), crisp(rect.t)),
        (crisp(rect.r), crisp(rect.b)),
    ];
    root.draw(&Rectangle::new(
        corners,
        RGBAColor(255, 255, 255, opacity).filled(),
    ))
    .map_err(backend)?;
    let border = match border {
        Some(RGBColor(r, g, b)) => RGBAColor(r, g, b, 0.9),
        None => RGBAColor(0, 0, 0, 0.3),
    };
    outline(root, corners[0], corners[1], border.stroke_width(THIN))
}

/// The outline of a rectangle, as four two-point polylines: plotters' SVG `<rect>` has no
/// stroke width (it would be a quarter pixel wide), and one closed polyline would look like
/// a curve to whoever counts the vertices of the curves.
fn outline(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    (l, t): (i32, i32),
    (r, b): (i32, i32),
    style: ShapeStyle,
) -> Result<(), PlotError> {
    let corners = [(l, t), (r, t), (r, b), (l, b), (l, t)];
    for w in corners.windows(2) {
        root.draw(&PathElement::new(w.to_vec(), style))
            .map_err(backend)?;
    }
    Ok(())
}

/// The dots and text boxes of a panel's annotations.
fn draw_notes(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    x: &Axis,
    panel: &Panel,
    pp: &PanelPlan,
) -> Result<(), PlotError> {
    for (note, rect) in panel.notes.iter().zip(&pp.notes) {
        let (cx, cy) = pp.pixel(x, (note.x, note.y));
        let c = (cx as i32, cy as i32);
        root.draw(&Circle::new(c, DOT + 2 * S, WHITE.filled()))
            .map_err(backend)?;
        root.draw(&Circle::new(c, DOT, note.colour.filled()))
            .map_err(backend)?;
        root.draw(&Circle::new(c, DOT, INK.stroke_width(THIN)))
            .map_err(backend)?;
        if note.text.is_empty() {
            continue;
        }
        draw_box(
            root,
            rect,
            0.85,
            (note.colour != INK).then_some(note.colour),
        )?;
        let style = text::style(NOTE_PX, false).pos(Pos::new(HPos::Left, VPos::Center));
        let at = ((rect.l + NOTE_PAD) as i32, ((rect.t + rect.b) / 2.0) as i32);
        root.draw_text(&note.text, &style, at).map_err(backend)?;
    }
    Ok(())
}

/// The legend box of a panel: a line sample and the label of each entry.
fn draw_legend(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel,
    pp: &PanelPlan,
) -> Result<(), PlotError> {
    let Some(lg) = &pp.legend else {
        return Ok(());
    };
    let r = lg.rect;
    draw_box(root, &r, 0.88, None)?;
    let style = text::style(LEGEND_PX, false).pos(Pos::new(HPos::Left, VPos::Center));
    for (row, &i) in lg.entries.iter().enumerate() {
        let c = &panel.curves[i];
        let y = (r.t + LEGEND_PAD * 0.75 + LEGEND_ROW * (row as f64 + 0.5)) as i32;
        let x0 = (r.l + LEGEND_PAD) as i32;
        let x1 = x0 + LEGEND_SAMPLE as i32;
        root.draw(&PathElement::new(vec![(x0, y), (x1, y)], curve_style(c)))
            .map_err(backend)?;
        if c.dots {
            root.draw(&Circle::new(((x0 + x1) / 2, y), DOT, c.colour.filled()))
                .map_err(backend)?;
        }
        root.draw_text(&c.label, &style, (x1 + 8 * S, y))
            .map_err(backend)?;
    }
    Ok(())
}

/// Colour and width of a curve; a dashed one carries the sentinel opacity.
fn curve_style(c: &Curve) -> ShapeStyle {
    let RGBColor(r, g, b) = c.colour;
    let alpha = if c.dashed { DASH_ALPHA } else { 1.0 };
    RGBAColor(r, g, b, alpha).stroke_width(CURVE_WIDTH)
}

/// The finishing touches plotters cannot make: the requested size in CSS pixels over the
/// `S` times larger drawing (`viewBox`), dash patterns for dashed curves, round joins for
/// every polyline, and crisp (pixel-snapped) grid lines, frames and boxes.
fn finish(svg: String, (width, height): (u32, u32), (uw, uh): (u32, u32)) -> String {
    let drawn = format!(r#"<svg width="{uw}" height="{uh}" viewBox="0 0 {uw} {uh}""#);
    let shown = format!(r#"<svg width="{width}" height="{height}" viewBox="0 0 {uw} {uh}""#);
    let svg = svg
        .replacen(&drawn, &shown, 1)
        .replace(DASH_ATTR, DASH_PATTERN)
        .replace(
            r#"<polyline fill="none""#,
            r#"<polyline fill="none" stroke-linejoin="round""#,
        )
        .replace("<line ", r#"<line shape-rendering="crispEdges" "#)
        .replace("<rect ", r#"<rect shape-rendering="crispEdges" "#);
    round_font_sizes(&svg)
}

/// `font-size="52.00000000000001"` (plotters divides by 1.24 what it was given) →
/// `font-size="52"`.
fn round_font_sizes(svg: &str) -> String {
    const KEY: &str = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(KEY) {
        let (head, tail) = rest.split_at(i + KEY.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        match tail[..end].parse::<f64>() {
            Ok(v) => out.push_str(&format!("{}", (v * 100.0).round() / 100.0)),
            Err(_) => out.push_str(&tail[..end]),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// A plotters error as text.
fn backend(e: impl std::fmt::Display) -> PlotError {
    PlotError::Backend(e.to_string())
}
