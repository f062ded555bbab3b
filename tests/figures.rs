//! `gearbox report --out DIR` and `gearbox simulate --csv --svg`: the files, parsed.

use gearbox::models::tiltrotor::Params;

use crate::common::svg::{self, texts};
use crate::common::{path_str, succeeds, temp_dir};

/// Vertex counts of the data polylines (legend samples and frame pieces have 2 points).
fn polylines(doc: &roxmltree::Document) -> Vec<usize> {
    svg::polylines(doc)
        .iter()
        .map(|p| p.1.len())
        .filter(|&k| k > 2)
        .collect()
}

#[test]
fn report_writes_every_figure_and_report_md() {
    let dir = temp_dir("figures-report");
    succeeds(&["report", "--out", path_str(&dir)]);
    let study = gearbox::study::run(&Params::default()).unwrap();
    let n2 = study.figures.nonlinear[0].t.len();
    let n30 = study.figures.nonlinear[1].t.len();
    assert_eq!((n2, n30), (357, 245));
    let expect: [(&str, &[&str], Vec<usize>); 7] = [
        (
            "figure4.svg",
            &[
                "Step Response of Non-linear Model",
                "Time (s)",
                "θ1 − θ2 (rad)",
                "T_m = 2 N-m",
                "T_m = 30 N-m",
            ],
            vec![n2, n30],
        ),
        (
            "figure5.svg",
            &[
                "Step Response of Linearized Model",
                "Time (s)",
                "T_m = 2 N-m",
                "T_m = 30 N-m",
            ],
            vec![study.figures.report_linear[0].t.len(); 2],
        ),
        (
            "figure6.svg",
            &[
                "Bode Plot of the System",
                "Frequency (rad/s)",
                "Magnitude (dB)",
                "Phase (deg)",
            ],
            vec![400, 400],
        ),
        (
            "corrected_twist_tm2.svg",
            &[
                "nonlinear (ode45)",
                "linearised at T_m = 1",
                "θ1 − θ2 (rad)",
            ],
            vec![n2, n2],
        ),
        (
            "corrected_twist_tm30.svg",
            &["nonlinear (ode45)", "linearised at T_m = 1"],
            vec![n30, n30],
        ),
        (
            "corrected_bode.svg",
            &[
                "twist θ1 − θ2 (corrected)",
                "report's C (twist rate)",
                "Magnitude (dB)",
            ],
            vec![400, 400, 400, 400],
        ),
        (
            "mode_shapes.svg",
            &[
                "Undamped mode shapes (compliant mesh)",
                "speed(input)",
                "speed(gear2)",
                "speed(gear3)",
                "mode 2: 28.87 rad/s",
            ],
            vec![3, 3, 3],
        ),
    ];
    for (file, labels, counts) in expect {
        let text =
            std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{file} is not well-formed XML: {e}"));
        let t = texts(&doc);
        for l in labels {
            assert!(
                t.iter().any(|s| s.contains(l)),
                "{file}: no text {l:?} in {t:?}"
            );
        }
        let mut got = polylines(&doc);
        let mut want = counts.clone();
        // Mode shapes of 3 coordinates have 3-point lines; nothing else in that file has more than 2.
        got.sort();
        want.sort();
        assert_eq!(got, want, "{file}: data polylines");
    }
    // Figure 6 marks the resonance near 28.8 rad/s.
    let f6 = std::fs::read_to_string(dir.join("figure6.svg")).unwrap();
    assert!(f6.contains("28.84 rad/s"), "peak label");
    // report.md has every table number.
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for n in [
        "0.00083",
        "0.00122",
        "0.21635",
        "0.02371",
        "0.00771",
        "0.21886",
        "-0.00000",
        "0.03010",
        "0.21836",
        "-0.00001",
        "0.45152",
        "0.5 s^2",
        "1.1505 s",
        "7.3011 s^2",
        "844.8387 s",
        "2817.1984",
        "-1.9567 + 28.7707i",
        "-3.3878",
        "-2.3011",
        "0.0000",
        "3.3878 rad/s",
        "| 1 |",
        "28.837",
        "0.0679",
        "4.0840e-4",
        "7.9494e-4",
        "1.2230e-2",
        "8.30067e-4",
        "2.37075e-2",
        "0.2184",
        "0.2461",
        "figure4.svg",
        "figure6.svg",
        "corrected_bode.svg",
    ] {
        assert!(md.contains(n), "report.md lacks {n:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_writes_csv_with_units_and_an_svg() {
    let dir = temp_dir("figures-simulate");
    let (csv, svg) = (dir.join("run.csv"), dir.join("run.svg"));
    succeeds(&[
        "simulate",
        "tiltrotor",
        "--torque",
        "2",
        "--csv",
        path_str(&csv),
        "--svg",
        path_str(&svg),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with(
            "t [s],speed(input) [rad/s],deflection(shaft) [rad],speed(gear3) [rad/s],twist"
        ),
        "{header}"
    );
    assert_eq!(lines.count(), 357, "one row per ode45 output point");
    let doc_text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&doc_text).unwrap();
    assert_eq!(polylines(&doc), vec![357]);
    assert!(texts(&doc).iter().any(|t| t.contains("Time (s)")));
    let _ = std::fs::remove_dir_all(&dir);
}
