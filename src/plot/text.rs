//! Fonts, colours and the text-width estimate used for layout.
//!
//! The SVG backend cannot measure text (the viewer's font does that), and plotters' own
//! estimate without a font engine is a fixed width per byte. Layout here uses per-character
//! advance widths of Arial (Liberation Sans has the same metrics), the first family the
//! figures ask for, rounded up a little so that a wider fallback font still fits.

use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor, TextStyle};

/// Font families, first choice first (an SVG `font-family` list).
const FAMILY: &str = "Arial, Helvetica, Liberation Sans, DejaVu Sans, sans-serif";

/// Drawing units per CSS pixel. plotters places everything at integer coordinates; drawing
/// on a canvas `S` times larger and declaring the SVG `viewBox` of that size with the
/// requested `width` and `height` gives curves quarter-pixel precision (no one-pixel stairs
/// on slowly varying curves). Every length in the layout is in these units.
pub(crate) const S: i32 = 4;
/// [`S`] as a float.
pub(crate) const SF: f64 = S as f64;

/// Title size (in units: CSS pixels times [`SF`]).
pub(crate) const TITLE_PX: f64 = 19.0 * SF;
/// Axis description size.
pub(crate) const DESC_PX: f64 = 15.0 * SF;
/// Tick label size.
pub(crate) const TICK_PX: f64 = 13.0 * SF;
/// Legend text size.
pub(crate) const LEGEND_PX: f64 = 13.0 * SF;
/// Annotation (marker label) size.
pub(crate) const NOTE_PX: f64 = 12.0 * SF;

/// Text colour.
pub(crate) const INK: RGBColor = RGBColor(34, 34, 34);

/// The series palette: blue and red first (the report's Figures 4 and 5 use `'b'` and
/// `'r'`), then colours that stay distinct from both; after the grey, six more for charts
/// of many lines (a Campbell diagram's orders).
pub(crate) const PALETTE: [RGBColor; 14] = [
    RGBColor(0, 90, 200),    // blue
    RGBColor(220, 30, 30),   // red
    RGBColor(0, 150, 70),    // green
    RGBColor(240, 140, 0),   // orange
    RGBColor(130, 60, 170),  // purple
    RGBColor(140, 86, 60),   // brown
    RGBColor(220, 90, 170),  // pink
    RGBColor(110, 110, 110), // grey
    RGBColor(0, 170, 190),   // cyan
    RGBColor(150, 150, 0),   // olive
    RGBColor(20, 30, 110),   // navy
    RGBColor(120, 0, 40),    // maroon
    RGBColor(100, 210, 60),  // light green
    RGBColor(200, 170, 0),   // gold
];

/// Palette colour `index`, wrapping around.
pub(crate) fn palette(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// A text style of `px` SVG pixels (plotters writes `font-size` as its size divided by 1.24,
/// so the size handed to it is scaled up by that factor).
pub(crate) fn style(px: f64, bold: bool) -> TextStyle<'static> {
    let font_style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    TextStyle::from(FontDesc::new(
        FontFamily::Name(FAMILY),
        px * 1.24,
        font_style,
    ))
    .color(&INK)
}

/// Estimated advance width of `text` at `px` pixels, bold text 8 % wider.
pub(crate) fn width(text: &str, px: f64, bold: bool) -> f64 {
    let em: f64 = text.chars().map(advance).sum();
    em * px * 1.06 * if bold { 1.08 } else { 1.0 }
}

/// Arial advance width of one character, in em.
fn advance(c: char) -> f64 {
    match c {
        'i' | 'j' | 'l' | '\'' | '|' => 0.22,
        ' ' | '.' | ',' | ':' | ';' | '/' | 'f' | 't' | 'I' | '!' | '\\' => 0.28,
        '(' | ')' | '[' | ']' | '-' | 'r' | '{' | '}' => 0.33,
        '⁰' | '¹' | '²' | '³' | '⁴' | '⁵' | '⁶' | '⁷' | '⁸' | '⁹' | '⁻' | '°' => {
            0.4
        }
        'm' | 'M' => 0.84,
        'w' => 0.72,
        'W' => 0.95,
        '0'..='9' | 'a'..='z' | '_' | '#' | '$' | '?' => 0.56,
        'A'..='Z' => 0.70,
        '=' | '+' | '<' | '>' | '×' | '−' | '·' | '~' => 0.58,
        _ => 0.62,
    }
}
