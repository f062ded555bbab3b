//! Time charts (`line_chart`): texts, one polyline per series with every point, dashes,
//! markers, log axes, legends that cover no data, escaping and extreme values.

use super::*;

#[test]
fn line_chart_shows_title_labels_legend_and_every_point() {
    let c = figure4();
    let (w, h) = LINE_CHART_SIZE;
    let svg = line_chart(&c, w, h).unwrap();
    dump("figure4.svg", &svg);
    let s = parse(&svg);
    assert_eq!((s.width, s.height), (f64::from(w), f64::from(h)));
    s.assert_texts(&[
        "Step Response of Non-linear Model",
        "Time (s)",
        "θ1 − θ2 (rad)",
        "T_m = 2 N-m",
        "T_m = 30 N-m",
    ]);
    // Time ticks: whole seconds over exactly [0, 5].
    s.assert_texts(&["0", "1", "2", "3", "4", "5"]);
    let lines = s.data_lines();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].points.len(), 1201);
    assert_eq!(lines[1].points.len(), 1617);
    // Blue first, red second; the legend repeats them as two-point samples.
    assert_eq!(lines[0].stroke, "#005AC8");
    assert_eq!(lines[1].stroke, "#DC1E1E");
    let samples: Vec<_> = s.polylines.iter().filter(|p| p.points.len() == 2).collect();
    assert!(samples.iter().any(|p| p.stroke == "#005AC8"));
    assert!(samples.iter().any(|p| p.stroke == "#DC1E1E"));
    assert!(!lines.iter().any(|p| p.dashed));
    assert_eq!(s.legends().len(), 1);
    s.assert_on_canvas();
    s.assert_legend_clear();
    s.assert_tidy_numbers();
}

#[test]
fn data_keep_their_order_on_the_canvas() {
    // The first vertex is t = 0 at the left of the plot, the last t = 5 at the right; a
    // larger twist is higher up (smaller SVG y).
    let s = parse(&line_chart(&figure4(), 900, 560).unwrap());
    let red = &s.data_lines()[1].points;
    let (first, last) = (red[0], red[red.len() - 1]);
    assert!(first.0 < 150.0 && last.0 > 750.0, "{first:?} … {last:?}");
    assert!(last.1 < first.1, "the steady twist is above zero");
    let xs: Vec<f64> = red.iter().map(|p| p.0).collect();
    assert!(xs.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn dashed_series_is_one_polyline_with_a_dash_pattern() {
    let (t, y) = step_response(0.02371, 400);
    let (t2, y2) = step_response(0.021, 300);
    let c = LineChart {
        title: "Nonlinear and linearised".into(),
        x_label: "Time (s)".into(),
        y_label: "Twist (rad)".into(),
        series: vec![
            Series::new("nonlinear", t, y),
            Series::new("linearised", t2, y2).dashed().colour(0),
        ],
        log_x: false,
        log_y: false,
        markers: vec![],
    };
    let svg = line_chart(&c, 900, 560).unwrap();
    dump("dashed.svg", &svg);
    let s = parse(&svg);
    let lines = s.data_lines();
    assert_eq!(lines.len(), 2);
    assert!(!lines[0].dashed && lines[1].dashed);
    assert_eq!(lines[1].points.len(), 300);
    assert_eq!(
        lines[0].stroke, lines[1].stroke,
        "colour(0) is the first series' blue"
    );
    // The legend sample of the dashed series is dashed too.
    assert!(s.polylines.iter().any(|p| p.points.len() == 2 && p.dashed));
    assert!(
        !svg.contains("0.998046875"),
        "the dash sentinel is replaced"
    );
}

#[test]
fn markers_are_dots_with_their_labels() {
    let mut c = figure4();
    let (t, y) = (&c.series[1].x, &c.series[1].y);
    let (i, &ymax) = y
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    c.markers = vec![
        Marker {
            x: t[i],
            y: ymax,
            label: format!("peak {ymax:.4} rad"),
        },
        Marker {
            x: 4.5,
            y: 0.02371,
            label: "steady state".into(),
        },
    ];
    let svg = line_chart(&c, 900, 560).unwrap();
    dump("markers.svg", &svg);
    let s = parse(&svg);
    s.assert_texts(&[&format!("peak {ymax:.4} rad"), "steady state"]);
    assert!(s.circles >= 2);
    s.assert_on_canvas();
    s.assert_legend_clear();
}

#[test]
fn log_x_line_chart_labels_decades() {
    let x: Vec<f64> = (0..200)
        .map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 199.0))
        .collect();
    let y: Vec<f64> = x.iter().map(|x| 1.0 / (1.0 + x * x)).collect();
    let c = LineChart {
        title: "Sweep".into(),
        x_label: "Stiffness ratio (-)".into(),
        y_label: "Gain (-)".into(),
        series: vec![Series::new("", x, y)],
        log_x: true,
        log_y: false,
        markers: vec![Marker {
            x: 1.0,
            y: 0.5,
            label: "corner".into(),
        }],
    };
    let svg = line_chart(&c, 900, 560).unwrap();
    dump("logx.svg", &svg);
    let s = parse(&svg);
    s.assert_texts(&["0.1", "1", "10", "100", "corner"]);
    assert_eq!(s.data_lines()[0].points.len(), 200);
    assert!(s.legends().is_empty(), "an unlabelled series has no legend");
}

#[test]
fn tiny_values_are_labelled_with_a_common_factor() {
    let (t, y) = step_response(2e-5, 300);
    let c = LineChart {
        title: String::new(),
        x_label: "Time (s)".into(),
        y_label: "Twist (rad)".into(),
        series: vec![Series::new("small", t, y)],
        log_x: false,
        log_y: false,
        markers: vec![],
    };
    let s = parse(&line_chart(&c, 900, 560).unwrap());
    assert!(s.texts.iter().any(|t| t.2.starts_with("×10⁻")));
    s.assert_tidy_numbers();
}

#[test]
fn constant_and_single_point_series_are_drawn() {
    let c = LineChart {
        title: "flat".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        series: vec![
            Series::new("flat", vec![0.0, 1.0, 2.0], vec![3.0; 3]),
            Series::new("one point", vec![1.0], vec![3.0]),
        ],
        log_x: false,
        log_y: false,
        markers: vec![],
    };
    let s = parse(&line_chart(&c, 900, 560).unwrap());
    assert!(s.polylines.iter().any(|p| p.points.len() == 3));
    assert!(s.polylines.iter().any(|p| p.points.len() == 1));
}

#[test]
fn legend_makes_room_when_the_curves_fill_the_plot() {
    // Undamped oscillations reach every corner: the y range grows upwards instead.
    let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.005).collect();
    let series = (0..6)
        .map(|k| {
            let y = t
                .iter()
                .map(|&t| (2.0 * std::f64::consts::PI * (1.0 + k as f64 * 0.3) * t).sin())
                .collect();
            Series::new(
                format!("oscillator {k}: f = {:.1} Hz", 1.0 + k as f64 * 0.3),
                t.clone(),
                y,
            )
        })
        .collect();
    let c = LineChart {
        title: "Six undamped oscillators".into(),
        x_label: "Time (s)".into(),
        y_label: "Angle (rad)".into(),
        series,
        log_x: false,
        log_y: false,
        markers: vec![],
    };
    let svg = line_chart(&c, 900, 560).unwrap();
    dump("crowded.svg", &svg);
    let s = parse(&svg);
    assert_eq!(s.legends().len(), 1);
    assert_eq!(s.data_lines().len(), 6);
    s.assert_legend_clear();
    s.assert_on_canvas();
}

#[test]
fn markup_in_labels_is_escaped() {
    let mut c = figure4();
    c.title = "Twist <θ1 − θ2> & \"rate\"".into();
    c.series[0].label = "T < 3 & T > 1".into();
    let s = parse(&line_chart(&c, 900, 560).unwrap());
    s.assert_texts(&["Twist <θ1 − θ2> & \"rate\"", "T < 3 & T > 1"]);
}

#[test]
fn extreme_magnitudes_do_not_panic() {
    let (w, h) = LINE_CHART_SIZE;
    for (x, y) in [
        (vec![0.0, 1.0], vec![-1e300, 1e300]),
        (vec![0.0, 1.0], vec![-f64::MAX, f64::MAX]),
        (vec![-f64::MAX, f64::MAX], vec![f64::MAX, f64::MAX]),
        (vec![-1e307, 1e307], vec![0.0, 1.0]),
        (vec![0.0, 1.0], vec![1e-310, 3e-310]),
        (vec![1e-300, 1e300], vec![1.0, 2.0]),
    ] {
        let c = LineChart {
            title: "extreme".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series::new("s", x, y)],
            log_x: false,
            log_y: false,
            markers: vec![],
        };
        let svg = line_chart(&c, w, h).unwrap();
        parse(&svg);
        let mut log = c.clone();
        log.log_x = true;
        let _ = line_chart(&log, w, h).map(|svg| parse(&svg));
    }
    // A very long title is set smaller and stays on the canvas.
    let mut c = figure4();
    c.title = "A very long title that goes on and on ".repeat(4);
    let s = parse(&line_chart(&c, w, h).unwrap());
    s.assert_on_canvas();
}
