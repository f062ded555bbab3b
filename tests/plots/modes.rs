//! Mode-shape charts (`mode_shapes_chart`): the coordinates named, one line per mode, and
//! thinned tick labels for many coordinates.

use super::*;

#[test]
fn mode_shapes_chart_names_the_coordinates() {
    let coords: Vec<String> = ["θ1", "θ2", "θ3"].iter().map(|s| s.to_string()).collect();
    let modes = vec![
        ("mode 1: 0 rad/s (rigid)".to_string(), vec![1.0, 1.0, 1.0]),
        ("mode 2: 28.87 rad/s".to_string(), vec![1.0, -0.35, -0.8]),
        ("mode 3: 61.2 rad/s".to_string(), vec![-0.2, 1.0, -0.6]),
    ];
    let (w, h) = MODE_SHAPES_SIZE;
    let svg = mode_shapes_chart("Undamped mode shapes", &coords, &modes, w, h).unwrap();
    dump("modes.svg", &svg);
    let s = parse(&svg);
    s.assert_texts(&[
        "Undamped mode shapes",
        "θ1",
        "θ2",
        "θ3",
        "Normalised amplitude",
    ]);
    for (label, _) in &modes {
        assert!(s.has_text(label), "{label}");
    }
    // One polyline of three vertices per mode (plus the two-point legend samples and the
    // zero line), and a dot at every vertex.
    let three: Vec<_> = s.polylines.iter().filter(|p| p.points.len() == 3).collect();
    assert_eq!(three.len(), 3);
    assert!(s.circles >= 9);
    s.assert_on_canvas();
}

#[test]
fn many_coordinates_get_thinned_tick_labels() {
    // A 40-lump chain: 40 names cannot all be written under a 900 px axis.
    let coords: Vec<String> = (1..=40).map(|i| format!("deflection({i})")).collect();
    let shape: Vec<f64> = (0..40)
        .map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / 40.0).cos())
        .collect();
    let svg = mode_shapes_chart("Chain", &coords, &[("mode 1".into(), shape)], 900, 560).unwrap();
    dump("chain_modes.svg", &svg);
    let s = parse(&svg);
    let shown: Vec<&(f64, f64, String)> = s
        .texts
        .iter()
        .filter(|t| t.2.starts_with("deflection("))
        .collect();
    assert!(
        shown.len() >= 4 && shown.len() < 40,
        "{} labels",
        shown.len()
    );
    // Neighbouring labels are further apart than a label is wide (about 7 px a character).
    for w in shown.windows(2) {
        assert!(w[1].0 - w[0].0 > 7.0 * w[0].2.len() as f64);
    }
    assert_eq!(
        s.polylines.iter().filter(|p| p.points.len() == 40).count(),
        1
    );
}
