//! Bode plots (`bode_chart`, `bode_chart_multi`): two panels, decades, the peak label, a
//! legend for several curves, and the shape of the report's Figure 6.

use super::*;

#[test]
fn bode_chart_has_two_panels_and_labels_the_peak() {
    let (w, mag, phase) = second_order(500);
    let (wr, mr) = resonance();
    let (width, height) = BODE_CHART_SIZE;
    let svg = bode_chart(
        "Bode Plot of the System",
        &w,
        &mag,
        &phase,
        &[(wr, mr)],
        width,
        height,
    )
    .unwrap();
    dump("bode.svg", &svg);
    let s = parse(&svg);
    let peak = format!("{wr:.2} rad/s, {mr:.1} dB");
    s.assert_texts(&[
        "Bode Plot of the System",
        "Magnitude (dB)",
        "Phase (deg)",
        "Frequency (rad/s)",
        &peak,
    ]);
    // Decades on the frequency axis (labelled once, under the phase panel); phase in
    // multiples of 45°.
    s.assert_texts(&["1", "10", "100", "1000", "0", "-90", "-180"]);
    assert_eq!(s.texts.iter().filter(|t| t.2 == "100").count(), 1);
    let lines = s.data_lines();
    assert_eq!(lines.len(), 2);
    assert!(lines.iter().all(|p| p.points.len() == 500));
    // The magnitude panel is above the phase panel.
    let mean_y = |p: &Polyline| p.points.iter().map(|q| q.1).sum::<f64>() / 500.0;
    assert!(mean_y(lines[0]) < mean_y(lines[1]));
    assert!(s.legends().is_empty());
    s.assert_on_canvas();
    s.assert_tidy_numbers();
}

#[test]
fn bode_chart_multi_has_a_legend_and_one_line_per_curve_and_panel() {
    let (w, mag, phase) = second_order(400);
    let (wr, mr) = resonance();
    // A second channel: s·H(s)/ωn, the rate, on its own frequency grid.
    let (wn, _) = wn_zeta();
    let w2: Vec<f64> = w.iter().step_by(2).copied().collect();
    let mag2: Vec<f64> = w
        .iter()
        .zip(&mag)
        .step_by(2)
        .map(|(w, m)| m + 20.0 * (w / wn).log10())
        .collect();
    let phase2: Vec<f64> = phase.iter().step_by(2).map(|p| p + 90.0).collect();
    let curves = [
        BodeCurve {
            label: "report channel (twist rate)".into(),
            w: w2.clone(),
            mag_db: mag2,
            phase_deg: phase2,
            peaks: vec![(wn, 20.0 * (1.0 / (2.0 * wn_zeta().1)).log10())],
        },
        BodeCurve {
            label: "twist".into(),
            w,
            mag_db: mag,
            phase_deg: phase,
            peaks: vec![(wr, mr)],
        },
    ];
    let (width, height) = BODE_CHART_SIZE;
    let svg = bode_chart_multi("Two channels", &curves, width, height).unwrap();
    dump("bode_multi.svg", &svg);
    let s = parse(&svg);
    s.assert_texts(&["Two channels", "report channel (twist rate)", "twist"]);
    let lines = s.data_lines();
    assert_eq!(lines.len(), 4);
    let counts: Vec<usize> = lines.iter().map(|p| p.points.len()).collect();
    assert_eq!(counts, [200, 400, 200, 400]);
    assert_eq!(s.legends().len(), 1);
    assert!(s.texts.iter().filter(|t| t.2.ends_with(" dB")).count() == 2);
    s.assert_on_canvas();
    s.assert_legend_clear();
}

#[test]
fn report_figure6_shape_rate_channel() {
    // The report's Table 4 transfer function (0.5s² + 1.151s) / (s³ + 7.301s² + 844.8s + 2817):
    // +20 dB/decade below the resonance, phase from +90° to −90°.
    let w: Vec<f64> = (0..=600)
        .map(|i| 10f64.powf(-1.0 + 4.0 * i as f64 / 600.0))
        .collect();
    let h = |w: f64| {
        let (nr, ni) = (-0.5 * w * w, 1.151 * w);
        let (dr, di) = (-7.301 * w * w + 2817.0, -w * w * w + 844.8 * w);
        let d2 = dr * dr + di * di;
        ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2)
    };
    let mag: Vec<f64> = w
        .iter()
        .map(|&w| {
            let (r, i) = h(w);
            20.0 * r.hypot(i).log10()
        })
        .collect();
    let mut phase: Vec<f64> = w
        .iter()
        .map(|&w| {
            let (r, i) = h(w);
            i.atan2(r).to_degrees()
        })
        .collect();
    for k in 1..phase.len() {
        while phase[k] - phase[k - 1] > 180.0 {
            phase[k] -= 360.0;
        }
        while phase[k] - phase[k - 1] < -180.0 {
            phase[k] += 360.0;
        }
    }
    let k = (1..mag.len() - 1)
        .find(|&k| mag[k] > mag[k - 1] && mag[k] >= mag[k + 1])
        .unwrap();
    let svg = bode_chart(
        "Bode Plot of the System",
        &w,
        &mag,
        &phase,
        &[(w[k], mag[k])],
        900,
        720,
    )
    .unwrap();
    dump("figure6.svg", &svg);
    let s = parse(&svg);
    s.assert_texts(&[
        "0.1",
        "1",
        "10",
        "100",
        "1000",
        &format!("{:.2} rad/s, {:.1} dB", w[k], mag[k]),
    ]);
    assert!((28.0..29.5).contains(&w[k]));
    s.assert_on_canvas();
}
