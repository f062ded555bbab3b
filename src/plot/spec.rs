//! The figure spec: what to draw, as plain data. Panels stacked over one shared x axis, each
//! with its y axis kind, curves, labelled dots and legend switch; no pixel positions yet.
//!
//! The chart functions ([`super::line`], [`super::bode`], [`super::modes`]) build a
//! [`FigureSpec`] from checked data; [`super::layout`] decides where everything goes from
//! it, and [`super::render`] draws it. This module imports nothing from the others.

use plotters::style::RGBColor;

/// The kind of the shared x axis.
#[derive(Clone, Debug)]
pub(crate) enum XKind {
    /// Linear, exactly the data range.
    Linear,
    /// Logarithmic in whole decades.
    Log,
    /// Named positions 0, 1, …, n − 1.
    Category(Vec<String>),
}

/// The kind of a panel's y axis.
#[derive(Clone, Copy, Debug)]
pub(crate) enum YKind {
    /// Linear with 1–2–5 steps.
    Linear,
    /// Degrees, with 15°/45°/90° steps.
    Degrees,
    /// Logarithmic in whole decades.
    Log,
}

/// One curve, checked.
#[derive(Clone, Debug)]
pub(crate) struct Curve {
    pub label: String,
    pub pts: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub dashed: bool,
    /// A dot at every point (mode shapes: few points, each one meaningful).
    pub dots: bool,
}

/// A labelled dot, checked.
#[derive(Clone, Debug)]
pub(crate) struct Note {
    pub x: f64,
    pub y: f64,
    pub text: String,
    pub colour: RGBColor,
}

/// One plot of a figure.
#[derive(Clone, Debug)]
pub(crate) struct Panel {
    pub y_kind: YKind,
    pub y_desc: String,
    pub curves: Vec<Curve>,
    pub notes: Vec<Note>,
    /// A darker line at y = 0 (and 0 kept in range).
    pub zero_line: bool,
    /// List the labelled curves in a legend.
    pub legend: bool,
}

/// Panels stacked top to bottom over one x axis; only the last shows the x tick labels and
/// the x description.
#[derive(Clone, Debug)]
pub(crate) struct FigureSpec {
    pub title: String,
    pub x_kind: XKind,
    pub x_desc: String,
    pub panels: Vec<Panel>,
}
