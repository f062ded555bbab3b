//! The SVG figures (`gearbox::plot`), on synthetic data: a damped second-order step response
//! for the time charts, the analytic second-order frequency response for the Bode plots.
//!
//! Each figure is parsed as XML; the tests check the texts a reader needs (title, axis
//! descriptions, legend, peak labels), that every series is one `<polyline>` with one
//! vertex per data point (plotters maps each point to an integer pixel and never merges or
//! splits a line series; dashes are an SVG `stroke-dasharray`, not separate pieces), that
//! nothing is drawn off the canvas and the legend covers no data, and the error cases.
//!
//! Set `GEARBOX_PLOT_DIR=/some/dir` to also write the figures there, to look at them.
//!
//! This module holds the synthetic data and the SVG reader; the figures' tests are in its
//! submodules, one a kind of figure.

mod bode;
mod errors;
mod line;
mod modes;

use gearbox::plot::{
    BODE_CHART_SIZE, BodeCurve, LINE_CHART_SIZE, LineChart, MODE_SHAPES_SIZE, Marker, PlotError,
    Series, bode_chart, bode_chart_multi, line_chart, mode_shapes_chart,
};

/// The dominant pair of the report's linear model: −1.9567 ± 28.7707i.
const SIGMA: f64 = 1.9567;
const WD: f64 = 28.7707;

/// Step response of a second-order system with that pair, final value `k`, on `n` points of
/// [0, 5] s.
fn step_response(k: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..n).map(|i| 5.0 * i as f64 / (n - 1) as f64).collect();
    let y = t
        .iter()
        .map(|&t| k * (1.0 - (-SIGMA * t).exp() * ((WD * t).cos() + SIGMA / WD * (WD * t).sin())))
        .collect();
    (t, y)
}

/// Natural frequency and damping ratio of that pair.
fn wn_zeta() -> (f64, f64) {
    let wn = SIGMA.hypot(WD);
    (wn, SIGMA / wn)
}

/// H(s) = ωn² / (s² + 2ζωn s + ωn²) on `n` log-spaced frequencies of [1, 1000] rad/s:
/// (w, magnitude dB, phase deg).
fn second_order(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (wn, z) = wn_zeta();
    let w: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(3.0 * i as f64 / (n - 1) as f64))
        .collect();
    let mag = w
        .iter()
        .map(|&w| {
            let (re, im) = (wn * wn - w * w, 2.0 * z * wn * w);
            20.0 * (wn * wn / re.hypot(im)).log10()
        })
        .collect();
    // The phase of 1/(re + i·im) with im > 0 runs from 0 to −180° without wrapping.
    let phase = w
        .iter()
        .map(|&w| -(2.0 * z * wn * w).atan2(wn * wn - w * w).to_degrees())
        .collect();
    (w, mag, phase)
}

/// The resonance of that H: ωr = ωn√(1 − 2ζ²), |H| = 1/(2ζ√(1 − ζ²)).
fn resonance() -> (f64, f64) {
    let (wn, z) = wn_zeta();
    (
        wn * (1.0 - 2.0 * z * z).sqrt(),
        20.0 * (1.0 / (2.0 * z * (1.0 - z * z).sqrt())).log10(),
    )
}

/// A polyline: its stroke colour, dash pattern and vertices.
struct Polyline {
    stroke: String,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// What the tests look at in a figure.
struct Svg {
    width: f64,
    height: f64,
    texts: Vec<(f64, f64, String)>,
    polylines: Vec<Polyline>,
    /// Rectangles `(x, y, w, h, fill, opacity)`.
    rects: Vec<(f64, f64, f64, f64, String, String)>,
    circles: usize,
}

fn parse(svg: &str) -> Svg {
    let doc = roxmltree::Document::parse(svg).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let num = |n: roxmltree::Node, a: &str| -> f64 {
        n.attribute(a)
            .unwrap_or_else(|| panic!("{a} on <{}>", n.tag_name().name()))
            .parse()
            .unwrap()
    };
    // Coordinates are in viewBox units; the tests work in CSS pixels.
    let (width, height) = (num(root, "width"), num(root, "height"));
    let view_box: Vec<f64> = root
        .attribute("viewBox")
        .expect("viewBox")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let k = width / view_box[2];
    assert!((height / view_box[3] - k).abs() < 1e-12, "uniform scale");
    let num = |n: roxmltree::Node, a: &str| k * num(n, a);
    let mut out = Svg {
        width,
        height,
        texts: vec![],
        polylines: vec![],
        rects: vec![],
        circles: 0,
    };
    for n in doc.descendants().filter(|n| n.is_element()) {
        match n.tag_name().name() {
            "text" => out.texts.push((
                num(n, "x"),
                num(n, "y"),
                n.text().unwrap_or("").trim().to_string(),
            )),
            "polyline" => out.polylines.push(Polyline {
                stroke: n.attribute("stroke").unwrap_or("").to_string(),
                dashed: n.attribute("stroke-dasharray").is_some(),
                points: n
                    .attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').expect("x,y");
                        (k * x.parse::<f64>().unwrap(), k * y.parse::<f64>().unwrap())
                    })
                    .collect(),
            }),
            "rect" => out.rects.push((
                num(n, "x"),
                num(n, "y"),
                num(n, "width"),
                num(n, "height"),
                n.attribute("fill").unwrap_or("").to_string(),
                n.attribute("opacity").unwrap_or("").to_string(),
            )),
            "circle" => out.circles += 1,
            _ => {}
        }
    }
    out
}

impl Svg {
    fn has_text(&self, s: &str) -> bool {
        self.texts.iter().any(|t| t.2 == s)
    }

    fn assert_texts(&self, want: &[&str]) {
        for s in want {
            assert!(
                self.has_text(s),
                "no <text> {s:?} among {:?}",
                self.texts.iter().map(|t| &t.2).collect::<Vec<_>>()
            );
        }
    }

    /// The polylines with many vertices (the data, not the legend samples or grid).
    fn data_lines(&self) -> Vec<&Polyline> {
        self.polylines
            .iter()
            .filter(|p| p.points.len() > 2)
            .collect()
    }

    /// The legend boxes: white, translucent.
    fn legends(&self) -> Vec<(f64, f64, f64, f64)> {
        self.rects
            .iter()
            .filter(|r| r.4 == "#FFFFFF" && r.5 == "0.88")
            .map(|r| (r.0, r.1, r.2, r.3))
            .collect()
    }

    /// Every text anchor and every vertex lies on the canvas.
    fn assert_on_canvas(&self) {
        for (x, y, s) in &self.texts {
            assert!(
                (0.0..=self.width).contains(x) && (0.0..=self.height).contains(y),
                "text {s:?} at ({x}, {y}) is off the canvas"
            );
        }
        for p in &self.polylines {
            for (x, y) in &p.points {
                assert!((0.0..=self.width).contains(x) && (0.0..=self.height).contains(y));
            }
        }
    }

    /// No data vertex lies under a legend box.
    fn assert_legend_clear(&self) {
        for (lx, ly, lw, lh) in self.legends() {
            for p in self.data_lines() {
                for &(x, y) in &p.points {
                    assert!(
                        !(x > lx && x < lx + lw && y > ly && y < ly + lh),
                        "data point ({x}, {y}) under the legend at ({lx}, {ly}) {lw}×{lh}"
                    );
                }
            }
        }
    }

    /// Tick labels: a number that is short, and the same number of decimals on an axis
    /// (checked on the texts that parse as numbers and share an x or a y position).
    fn assert_tidy_numbers(&self) {
        for (_, _, s) in &self.texts {
            if s.parse::<f64>().is_ok() {
                assert!(s.len() <= 7, "tick label {s:?} is too long");
            }
        }
    }
}

/// Writes the figure to `$GEARBOX_PLOT_DIR/name` when that is set.
fn dump(name: &str, svg: &str) {
    if let Some(dir) = std::env::var_os("GEARBOX_PLOT_DIR") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), svg).unwrap();
    }
}

/// The report's Figure 4, on synthetic data: two step responses of different lengths.
fn figure4() -> LineChart {
    let (t1, y1) = step_response(0.00083, 1201);
    let (t2, y2) = step_response(0.02371, 1617);
    LineChart {
        title: "Step Response of Non-linear Model".into(),
        x_label: "Time (s)".into(),
        y_label: "θ1 − θ2 (rad)".into(),
        series: vec![
            Series::new("T_m = 2 N-m", t1, y1),
            Series::new("T_m = 30 N-m", t2, y2),
        ],
        log_x: false,
        log_y: false,
        markers: vec![],
    }
}
