//! `gearbox report`: every number of the report's Tables 2, 3 and 4 against its printed
//! digits, and the corrected analysis against independent routes (the closed-form
//! equilibrium of the cubic, implicit differentiation for the DC gain, the damped period
//! of the linearisation at each torque).

use std::sync::OnceLock;

use crate::common::tiltrotor as hand;
use crate::common::{assert_close, json, succeeds};
use gearbox::models::tiltrotor::{Params, Rigid};
use gearbox::study::{self, Study};
use gearbox::{EquilibriumOptions, dominant, equilibrium, linearize};

fn study() -> &'static Study {
    static S: OnceLock<Study> = OnceLock::new();
    S.get_or_init(|| study::run(&Params::default()).expect("the report's study runs"))
}

/// MATLAB's `%.5f`.
fn f5(v: f64) -> String {
    format!("{v:.5}")
}

#[test]
fn table2_equals_the_printed_digits() {
    let t = &study().table2;
    assert_eq!(
        [
            f5(t.tm_2.steady_state),
            f5(t.tm_2.overshoot),
            f5(t.tm_2.period)
        ],
        ["0.00083", "0.00122", "0.21635"]
    );
    assert_eq!(
        [
            f5(t.tm_30.steady_state),
            f5(t.tm_30.overshoot),
            f5(t.tm_30.period)
        ],
        ["0.02371", "0.00771", "0.21886"]
    );
}

#[test]
fn table3_equals_the_printed_digits_linear_columns_included() {
    let t = &study().table3;
    let col = |m: &study::Metrics| [f5(m.steady_state), f5(m.overshoot), f5(m.period)];
    assert_eq!(col(&t.tm_2.nonlinear), ["0.00083", "0.00122", "0.21635"]);
    assert_eq!(col(&t.tm_2.linear), ["-0.00000", "0.03010", "0.21836"]);
    assert_eq!(col(&t.tm_30.nonlinear), ["0.02371", "0.00771", "0.21886"]);
    assert_eq!(col(&t.tm_30.linear), ["-0.00001", "0.45152", "0.21836"]);
}

#[test]
fn table4_equals_the_printed_digits() {
    let t = &study().table4;
    // 0.5 s² + 1.151 s (− 5.279e−14, an exact zero here) over s³ + 7.301 s² + 844.8 s + 2817.
    assert_eq!(t.tf.num.len(), 3);
    assert_eq!(format!("{:.1}", t.tf.num[0]), "0.5");
    assert_eq!(format!("{:.3}", t.tf.num[1]), "1.151");
    assert_eq!(t.tf.num[2], 0.0);
    let d = &t.tf.den;
    assert_eq!(
        [
            format!("{:.0}", d[0]),
            format!("{:.3}", d[1]),
            format!("{:.1}", d[2]),
            format!("{:.0}", d[3])
        ],
        ["1", "7.301", "844.8", "2817"]
    );
    let mut poles: Vec<String> = t
        .poles
        .iter()
        .map(|p| format!("{:.4} {:+.4}i", p.re, p.im))
        .collect();
    poles.sort();
    assert_eq!(
        poles,
        ["-1.9567 +28.7707i", "-1.9567 -28.7707i", "-3.3878 +0.0000i"]
    );
    let mut zeros: Vec<(f64, f64)> = t.zeros.iter().map(|z| (z.re, z.im)).collect();
    zeros.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(format!("{:.4}", zeros[0].0), "-2.3011");
    assert_eq!(zeros[1], (0.0, 0.0), "the zero at the origin is exactly 0");
    assert_eq!(format!("{:.4}", t.natural_frequency), "3.3878");
    assert_eq!(t.damping_ratio, 1.0);
}

#[test]
fn ode45_report_runs_have_matlab_statistics() {
    let [a, b] = study().ode45_stats;
    assert_eq!((a.points, a.steps, a.failed), (357, 89, 13));
    assert_eq!((b.points, b.steps, b.failed), (245, 61, 0));
}

#[test]
fn corrected_steady_states_and_dc_gain_by_independent_routes() {
    let c = &study().corrected;
    // The equilibrium by hand (`common::tiltrotor::equilibrium`), and its slope for the gain.
    let at_1 = hand::equilibrium(1.0);
    let (y1, gain) = (at_1.q2, at_1.dq2_dtm);
    assert_close(c.twist_dc_gain, gain, 1e-10, gain, "twist DC gain");
    assert_eq!(format!("{:.3e}", c.twist_dc_gain), "4.084e-4");
    for (col, tm, lin, nonlin) in [
        (&c.tm_2, 2.0, "7.949e-4", "8.3007e-4"),
        (&c.tm_30, 30.0, "1.2230e-2", "2.37075e-2"),
    ] {
        let y = hand::equilibrium(tm).q2;
        assert_close(
            col.nonlinear_steady_state,
            y,
            1e-10,
            y,
            "nonlinear steady twist",
        );
        assert_close(
            col.linear_steady_state,
            y1 + gain * (tm - 1.0),
            1e-10,
            y,
            "linear steady twist",
        );
        let sig = lin.split('e').next().map_or(0, |m| m.len() - 2);
        assert_eq!(format!("{:.*e}", sig, col.linear_steady_state), lin);
        let sig = nonlin.split('e').next().map_or(0, |m| m.len() - 2);
        assert_eq!(format!("{:.*e}", sig, col.nonlinear_steady_state), nonlin);
    }
}

#[test]
fn corrected_dominant_pair_is_the_lightly_damped_one() {
    let d = &study().corrected.dominant;
    assert_eq!(format!("{:.3}", d.wn), "28.837");
    assert_eq!(format!("{:.4}", d.zeta), "0.0679");
    assert_eq!(
        format!("{:.4}", study().corrected.dominant_period),
        "0.2184"
    );
    // It is the pair with the smallest |Re p| among the report's three poles.
    let t4 = &study().table4;
    assert!(t4.poles.iter().all(|p| p.re.abs() >= d.re.abs() - 1e-12));
}

#[test]
fn accurate_periods_match_the_linearisation_at_each_torque() {
    // Independent route: the late, small oscillation about the equilibrium at Tm oscillates
    // at the damped frequency of the linearisation there. `printed`: the physical periods the
    // corrected analysis states, 0.2184 s at Tm = 2 (the dominant pair's damped period) and
    // about 0.246 s at Tm = 30 (where the report's 0.21886 s is ode45's step-size ripple).
    let c = &study().corrected;
    for (col, tm, printed) in [(&c.tm_2, 2.0, 0.2184), (&c.tm_30, 30.0, 0.246)] {
        let params = Params::default();
        let eq = equilibrium(&Rigid, &params, &[tm], &EquilibriumOptions::default()).unwrap();
        let ss = linearize(&Rigid, &params, &eq.x, &[tm], "twist").unwrap();
        let poles = ss.poles().unwrap();
        let wd = dominant(&poles).unwrap().wd();
        let period = 2.0 * std::f64::consts::PI / wd;
        assert_close(
            col.accurate_period,
            period,
            2e-3,
            period,
            &format!("accurate period at Tm = {tm}"),
        );
        assert_close(
            col.accurate_period,
            printed,
            2e-3,
            printed,
            "the stated physical period",
        );
    }
    // The report's 0.21886 s at Tm = 30 is not the physical period.
    assert!((c.tm_30.accurate_period - study().table2.tm_30.period).abs() > 0.02);
}

#[test]
fn report_json_has_the_documented_shape() {
    let v = json(&["report", "--json"]);
    for t in ["tm_2", "tm_30"] {
        for k in ["steady_state", "overshoot", "period"] {
            assert!(v["table2"][t][k].is_number(), "table2.{t}.{k}");
            assert!(
                v["table3"][t]["nonlinear"][k].is_number()
                    && v["table3"][t]["linear"][k].is_number()
            );
        }
        for k in [
            "linear_steady_state",
            "nonlinear_steady_state",
            "accurate_period",
        ] {
            assert!(v["corrected"][t][k].is_number(), "corrected.{t}.{k}");
        }
    }
    assert_eq!(v["table4"]["tf"]["den"].as_array().unwrap().len(), 4);
    assert_eq!(v["table4"]["poles"].as_array().unwrap().len(), 3);
    assert!(v["table4"]["zeros"][0]["re"].is_number());
    assert!(
        v["table4"]["natural_frequency"].is_number() && v["table4"]["damping_ratio"].is_number()
    );
    for k in ["re", "im", "wn", "zeta"] {
        assert!(v["corrected"]["dominant"][k].is_number());
    }
    assert!(v["corrected"]["twist_dc_gain"].is_number());
    assert!(v["corrected"]["notes"].as_array().unwrap().len() >= 3);
    // Unrounded: the JSON carries the full number, equal to the library's.
    assert_eq!(
        v["table2"]["tm_2"]["period"].as_f64().unwrap(),
        study().table2.tm_2.period
    );
}

#[test]
fn report_text_prints_the_tables_and_the_reasons() {
    let s = succeeds(&["report"]);
    for needle in [
        "Table 2",
        "Table 3",
        "Table 4",
        "0.21635",
        "0.45152",
        "-0.00000",
        "3.3878",
        "Corrected analysis",
        "row 2 of A",
        "closest to the imaginary axis",
        "ripple",
    ] {
        assert!(s.contains(needle), "missing {needle:?} in:\n{s}");
    }
}
