//! Bad data are errors that say where, for every kind of figure.

use super::*;

#[test]
fn bad_data_are_errors_that_say_where() {
    let good = figure4();
    let (w, h) = LINE_CHART_SIZE;

    let mut c = good.clone();
    c.series.clear();
    assert!(matches!(
        line_chart(&c, w, h),
        Err(PlotError::NoData { .. })
    ));

    let mut c = good.clone();
    c.series[1].x.clear();
    c.series[1].y.clear();
    let e = line_chart(&c, w, h).unwrap_err();
    assert!(matches!(&e, PlotError::EmptySeries { series } if series.contains("T_m = 30")));

    let mut c = good.clone();
    c.series[0].y.pop();
    let e = line_chart(&c, w, h).unwrap_err();
    assert!(
        matches!(
            e,
            PlotError::LengthMismatch {
                x_len: 1201,
                y_len: 1200,
                ..
            }
        ),
        "{e}"
    );

    let mut c = good.clone();
    c.series[1].y[17] = f64::NAN;
    let e = line_chart(&c, w, h).unwrap_err();
    match &e {
        PlotError::NonFinite {
            series,
            coordinate,
            index,
            ..
        } => {
            assert!(series.contains("series 1") && series.contains("T_m = 30"));
            assert_eq!((*coordinate, *index), ("y", 17));
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("y[17] = NaN"), "{e}");

    let mut c = good.clone();
    c.series[0].x[3] = f64::INFINITY;
    assert!(matches!(
        line_chart(&c, w, h),
        Err(PlotError::NonFinite {
            coordinate: "x",
            index: 3,
            ..
        })
    ));

    let mut c = good.clone();
    c.log_x = true;
    let e = line_chart(&c, w, h).unwrap_err();
    assert!(
        matches!(e, PlotError::NonPositiveLog { index: 0, .. }),
        "t = 0 on a log axis"
    );

    let mut c = good.clone();
    c.markers.push(Marker {
        x: 1.0,
        y: f64::NEG_INFINITY,
        label: "bad".into(),
    });
    assert!(matches!(
        line_chart(&c, w, h),
        Err(PlotError::NonFinite { .. })
    ));

    assert!(matches!(
        line_chart(&good, 120, 80),
        Err(PlotError::TooSmall { .. })
    ));
    assert!(matches!(
        line_chart(&good, 0, 0),
        Err(PlotError::TooSmall { .. })
    ));
}

#[test]
fn bad_bode_and_mode_data_are_errors() {
    let (w, mag, phase) = second_order(50);
    let (bw, bh) = BODE_CHART_SIZE;
    assert!(matches!(
        bode_chart("", &w, &mag, &phase[1..], &[], bw, bh),
        Err(PlotError::LengthMismatch {
            what: "phase_deg",
            ..
        })
    ));
    let mut w0 = w.clone();
    w0[0] = 0.0;
    assert!(matches!(
        bode_chart("", &w0, &mag, &phase, &[], bw, bh),
        Err(PlotError::NonPositiveLog {
            coordinate: "w",
            index: 0,
            ..
        })
    ));
    assert!(matches!(
        bode_chart("", &w, &mag, &phase, &[(-1.0, 3.0)], bw, bh),
        Err(PlotError::NonPositiveLog { .. })
    ));
    assert!(matches!(
        bode_chart("", &w, &mag, &phase, &[(10.0, f64::NAN)], bw, bh),
        Err(PlotError::NonFinite { .. })
    ));
    assert!(matches!(
        bode_chart("", &[], &[], &[], &[], bw, bh),
        Err(PlotError::EmptySeries { .. })
    ));
    assert!(matches!(
        bode_chart_multi("", &[], bw, bh),
        Err(PlotError::NoData { .. })
    ));

    let coords = vec!["a".to_string(), "b".to_string()];
    let (mw, mh) = MODE_SHAPES_SIZE;
    let e = mode_shapes_chart("", &coords, &[("m".into(), vec![1.0])], mw, mh).unwrap_err();
    assert!(matches!(
        e,
        PlotError::LengthMismatch {
            what: "shape",
            x_len: 2,
            y_len: 1,
            ..
        }
    ));
    assert!(matches!(
        mode_shapes_chart("", &coords, &[("m".into(), vec![1.0, f64::NAN])], mw, mh),
        Err(PlotError::NonFinite {
            coordinate: "shape",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        mode_shapes_chart("", &[], &[], mw, mh),
        Err(PlotError::NoData { .. })
    ));
    assert!(matches!(
        mode_shapes_chart("", &coords, &[], mw, mh),
        Err(PlotError::NoData { .. })
    ));
}
