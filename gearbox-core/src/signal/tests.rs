//! Values against hand-computed numbers, derivatives against the analytic ones and central
//! differences, breakpoints, tables and the CSV reader. Parser and printer: `tests/parse.rs`.

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::{Signal, SignalError, Table};

mod parse;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

macro_rules! assert_close {
    ($a:expr, $b:expr) => {
        assert_close!($a, $b, 1e-12)
    };
    ($a:expr, $b:expr, $tol:expr) => {{
        let (a, b): (f64, f64) = ($a, $b);
        assert!(close(a, b, $tol), "{} = {a}, expected {b}", stringify!($a));
    }};
}

/// A file under the system's temp directory holding `text`, its name unique per call.
pub(super) fn temp_file(name: &str, text: &str) -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "gearbox-signal-{}-{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn sine(offset: f64, amplitude: f64, frequency: f64, phase: f64, start: f64) -> Signal {
    Signal::Sine {
        offset,
        amplitude,
        frequency,
        phase,
        start,
    }
}

fn table(points: &[(f64, f64)]) -> Table {
    Table::new(points.iter().copied()).unwrap()
}

#[test]
fn constant_and_step_values() {
    assert_eq!(Signal::Constant(3.5).value(-7.0), 3.5);
    assert_eq!(Signal::Constant(3.5).derivative(1e9), 0.0);
    let s = Signal::Step {
        time: 0.5,
        before: -1.0,
        after: 20.0,
    };
    assert_eq!(s.value(0.4999), -1.0);
    assert_eq!(s.value(0.5), 20.0); // `after` from the step time on
    assert_eq!(s.value(3.0), 20.0);
    assert_eq!(s.value_and_derivative(0.5), (20.0, 0.0)); // a jump contributes nothing
}

#[test]
fn ramp_values_and_right_derivatives() {
    // from 10 at t = 1 to 30 at t = 3: slope 10.
    let s = Signal::Ramp {
        start: 1.0,
        end: 3.0,
        from: 10.0,
        to: 30.0,
    };
    for (t, v, d) in [
        (0.0, 10.0, 0.0),
        (1.0, 10.0, 10.0), // right-derivative at the start kink
        (2.0, 20.0, 10.0),
        (2.5, 25.0, 10.0),
        (3.0, 30.0, 0.0), // right-derivative at the end kink
        (4.0, 30.0, 0.0),
    ] {
        assert_eq!(s.value_and_derivative(t), (v, d), "t = {t}");
    }
}

#[test]
fn sine_values_match_modelica_sine_with_start_time() {
    // 1 + 2 sin(2π·0.25·(t − 1) + π/6) from t = 1 on.
    let s = sine(1.0, 2.0, 0.25, PI / 6.0, 1.0);
    assert_eq!(s.value_and_derivative(0.5), (1.0, 0.0));
    assert_close!(s.value(1.0), 2.0); // 1 + 2·sin(π/6)
    assert_close!(s.value(2.0), 1.0 + 3f64.sqrt()); // 1 + 2·sin(π/2 + π/6) = 1 + 2·cos(π/6)
    assert_close!(s.value(3.0), 0.0); // 1 + 2·sin(π + π/6) = 1 − 1
    // d/dt = 2·2π·0.25·cos(7π/6) = −π·√3/2
    assert_close!(s.derivative(3.0), -PI * 3f64.sqrt() / 2.0);
    // Right-derivative at the start: 2·2π·0.25·cos(π/6).
    assert_close!(s.derivative(1.0), PI * 3f64.sqrt() / 2.0);
}

#[test]
fn chirp_values_and_phase_continuity() {
    // f from 1 Hz to 3 Hz over 2 s: φ = 2π(t + t²/2) up to 2, then 8π + 2π·3·(t − 2).
    let s = Signal::Chirp {
        offset: 0.5,
        amplitude: 1.0,
        f0: 1.0,
        f1: 3.0,
        duration: 2.0,
    };
    assert_eq!(s.value_and_derivative(-0.1), (0.5, 0.0));
    assert_close!(s.value(0.0), 0.5);
    assert_close!(s.derivative(0.0), TAU); // amplitude·2π·f0
    assert_close!(s.value(0.5), 0.5 - 0.5f64.sqrt()); // sin(2π·0.625) = −√2/2
    assert_close!(s.derivative(1.0), -4.0 * PI); // cos(3π)·2π·(1 + 1)
    assert_close!(s.value(2.0), 0.5, 1e-12); // sin(8π)
    assert_close!(s.value(2.25), -0.5, 1e-12); // sin(8π + 1.5π) = −1
    assert_close!(s.derivative(2.5), -6.0 * PI, 1e-12); // cos(8π + 3π)·2π·3 = −6π
    // Phase and frequency continue across the end of the sweep.
    let (e, d) = (1e-9, 2.0);
    assert!((s.value(d - e) - s.value(d + e)).abs() < 1e-7);
    assert!((s.derivative(d - e) - s.derivative(d + e)).abs() < 1e-6);
}

#[test]
fn pulse_values_and_degenerate_widths() {
    let s = Signal::Pulse {
        start: 1.0,
        period: 2.0,
        width: 0.5,
        low: -1.0,
        high: 4.0,
    };
    for (t, v) in [
        (0.9, -1.0),
        (1.0, 4.0),
        (1.49, 4.0),
        (1.5, -1.0),
        (2.9, -1.0),
        (3.0, 4.0),
    ] {
        assert_eq!(s.value(t), v, "t = {t}");
    }
    assert_eq!(s.value(101.2), 4.0);
    assert_eq!(s.derivative(1.2), 0.0);
    let never = Signal::Pulse {
        start: 1.0,
        period: 2.0,
        width: 0.0,
        low: -1.0,
        high: 4.0,
    };
    assert!(never.is_constant() && never.value(1.0) == -1.0);
    assert!(never.breakpoints(0.0, 10.0).is_empty());
    let always = Signal::Pulse {
        start: 1.0,
        period: 2.0,
        width: 2.0,
        low: -1.0,
        high: 4.0,
    };
    assert_eq!(
        (always.value(0.5), always.value(1.0), always.value(2.999)),
        (-1.0, 4.0, 4.0)
    );
    assert_eq!(always.breakpoints(0.0, 10.0), vec![1.0]);
}

#[test]
fn pulse_lists_every_edge_and_is_right_continuous_at_each() {
    // A period that is not a binary fraction, over 1000 periods.
    let s = Signal::Pulse {
        start: 0.3,
        period: 0.1,
        width: 0.03,
        low: 0.0,
        high: 1.0,
    };
    let b = s.breakpoints(0.0, 100.25);
    assert_eq!(b.len(), 2 * 1000); // rises 0.3 + 0.1k, k = 0..999, and their falls
    assert!(b.windows(2).all(|w| w[0] < w[1]));
    for (i, &t) in b.iter().enumerate() {
        let next = b.get(i + 1).copied().unwrap_or(t + 0.01);
        let prev = if i == 0 { 0.0 } else { b[i - 1] };
        let after = s.value(0.5 * (t + next));
        assert_eq!(s.value(t), after, "value at edge {t} is the value after it");
        assert_ne!(
            s.value(0.5 * (prev + t)),
            after,
            "edge {t} changes the value"
        );
        assert_eq!(after, if i % 2 == 0 { 1.0 } else { 0.0 });
    }
    // A window in the middle gives the same edges as the full list.
    let mid = s.breakpoints(50.01, 50.35);
    let expected: Vec<f64> = b
        .iter()
        .copied()
        .filter(|&t| 50.01 < t && t < 50.35)
        .collect();
    assert_eq!(mid, expected);
    assert_eq!(mid.len(), 7); // falls 50.03, 50.13, 50.23, 50.33, rises 50.1, 50.2, 50.3
}

#[test]
fn table_interpolation_jumps_and_extrapolation() {
    let s = Signal::Table(table(&[(0.0, 0.0), (1.0, 10.0), (1.0, 20.0), (3.0, 0.0)]));
    for (t, v, d) in [
        (-1.0, 0.0, 0.0), // constant before the first point
        (0.0, 0.0, 10.0),
        (0.5, 5.0, 10.0),
        (1.0, 20.0, -10.0), // the jump's later value, and the next segment's slope
        (2.0, 10.0, -10.0),
        (3.0, 0.0, 0.0), // constant from the last point on
        (5.0, 0.0, 0.0),
    ] {
        assert_eq!(s.value_and_derivative(t), (v, d), "t = {t}");
    }
    assert_close!(s.value(0.999), 9.99);
    assert_eq!(s.breakpoints(-1.0, 4.0), vec![0.0, 1.0, 3.0]);
    assert_eq!(s.breakpoints(0.0, 3.0), vec![1.0]); // open interval
    let one = Signal::Table(table(&[(2.0, 7.0)]));
    assert_eq!((one.value(0.0), one.value(9.0)), (7.0, 7.0));
    assert!(one.is_constant() && one.breakpoints(0.0, 9.0).is_empty());
}

#[test]
fn table_new_rejects_bad_points() {
    let msg = |r: Result<Table, SignalError>| r.unwrap_err().to_string();
    assert_eq!(
        msg(Table::new([])),
        "a table needs at least one (time, value) point"
    );
    assert_eq!(
        msg(Table::new([(0.0, 1.0), (2.0, 1.0), (1.0, 3.0)])),
        "table point 3 (1, 3): the time is before the previous point's"
    );
    assert!(
        msg(Table::new([(0.0, f64::NAN)])).contains("point 1 (0, NaN): the value is not finite")
    );
    assert!(msg(Table::new([(f64::INFINITY, 0.0)])).contains("the time is not finite"));
}

#[test]
fn csv_reader_accepts_separators_headers_comments_and_quotes() {
    let comma = temp_file(
        "comma.csv",
        "time,value\n0,0\n1, 10\n# a comment\n\n1,20 # jump\n3,0\n",
    );
    let t = Table::from_csv(&comma).unwrap();
    assert_eq!(t.times(), [0.0, 1.0, 1.0, 3.0]);
    assert_eq!(t.values(), [0.0, 10.0, 20.0, 0.0]);
    assert_eq!(t.path(), Some(comma.as_path()));
    let semicolon = temp_file(
        "semi.csv",
        "\u{feff}\"t\";\"u [N·m]\"\r\n0;1.5\r\n2;-1e-3\r\n",
    );
    let t = Table::from_csv(semicolon).unwrap();
    assert_eq!(
        (t.times(), t.values()),
        (&[0.0, 2.0][..], &[1.5, -1e-3][..])
    );
    let spaces = temp_file("spaces.txt", "# no header\n 0\t 1\n0.5   2\n\"1\" \"3\"\n");
    let t = Table::from_csv(spaces).unwrap();
    assert_eq!(
        (t.times(), t.values()),
        (&[0.0, 0.5, 1.0][..], &[1.0, 2.0, 3.0][..])
    );
}

#[test]
fn csv_errors_name_the_file_and_the_line() {
    let err = |name: &str, text: &str| {
        let path = temp_file(name, text);
        let e = Table::from_csv(&path).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()), "{e}");
        e
    };
    let e = err("bad.csv", "time,value\n0,1\n1,abc\n");
    assert!(
        e.ends_with(":3: expected two numbers `time,value`, found `1,abc`"),
        "{e}"
    );
    let e = err("three.csv", "0,1\n1,2,3\n");
    assert!(
        e.ends_with(":2: expected two columns `time,value`, found `1,2,3`"),
        "{e}"
    );
    let e = err("back.csv", "0,1\n2,2\n# c\n1,3\n");
    assert!(
        e.ends_with(":4: the time is before the previous row's, found `1,3`"),
        "{e}"
    );
    let e = err("inf.csv", "0,1\n1,inf\n");
    assert!(
        e.ends_with(":2: the time and the value must be finite, found `1,inf`"),
        "{e}"
    );
    let e = err("empty.csv", "time,value\n# nothing\n");
    assert!(e.ends_with(": no `time,value` rows"), "{e}");
    // A header can only be the first row.
    let e = err("late-header.csv", "0,1\ntime,value\n");
    assert!(
        e.ends_with(":2: expected two numbers `time,value`, found `time,value`"),
        "{e}"
    );
    let missing = std::env::temp_dir().join("gearbox-signal-no-such-file.csv");
    let e = Table::from_csv(&missing).unwrap_err();
    assert!(matches!(e, SignalError::Io { .. }));
    assert!(
        e.to_string()
            .starts_with(&format!("cannot read table file `{}`: ", missing.display()))
    );
}

#[test]
fn sum_product_and_scale_follow_the_sum_and_product_rules() {
    let ramp = Signal::Ramp {
        start: 0.0,
        end: 2.0,
        from: 0.0,
        to: 4.0,
    }; // 2t on [0, 2]
    let wave = sine(1.0, 1.0, 1.0 / TAU, 0.0, 0.0); // 1 + sin t
    let t = 1.0;
    let sum = Signal::Sum(vec![ramp.clone(), wave.clone(), Signal::Constant(3.0)]);
    assert_close!(sum.value(t), 2.0 + 1.0 + t.sin() + 3.0);
    assert_close!(sum.derivative(t), 2.0 + t.cos());
    let product = Signal::Product(Box::new(ramp.clone()), Box::new(wave.clone()));
    assert_close!(product.value(t), 2.0 * t * (1.0 + t.sin()));
    assert_close!(
        product.derivative(t),
        2.0 * (1.0 + t.sin()) + 2.0 * t * t.cos()
    );
    let scale = Signal::Scale(-3.0, Box::new(wave));
    assert_eq!(
        scale.value_and_derivative(t),
        (-3.0 * (1.0 + t.sin()), -3.0 * t.cos())
    );
    assert_eq!(Signal::Sum(vec![]).value_and_derivative(t), (0.0, 0.0));
}

/// One signal of every kind, alone and combined.
fn zoo() -> Vec<Signal> {
    let step = Signal::Step {
        time: 0.5,
        before: 1.0,
        after: -2.0,
    };
    let ramp = Signal::Ramp {
        start: 0.2,
        end: 1.7,
        from: -3.0,
        to: 30.0,
    };
    let sine = sine(50.0, 300.0, 5.0, 0.3, 0.1);
    let chirp = Signal::Chirp {
        offset: 1.0,
        amplitude: 2.0,
        f0: 0.5,
        f1: 8.0,
        duration: 1.5,
    };
    let pulse = Signal::Pulse {
        start: 0.25,
        period: 0.5,
        width: 0.2,
        low: 1.0,
        high: 3.0,
    };
    let table = Signal::Table(table(&[(0.0, 1.0), (0.6, 4.0), (0.6, 2.0), (1.2, -1.0)]));
    let closure = Signal::closure(|t| ((3.0 * t).exp(), 3.0 * (3.0 * t).exp()));
    let b = |s: &Signal| Box::new(s.clone());
    vec![
        Signal::Constant(2.0),
        step.clone(),
        ramp.clone(),
        sine.clone(),
        chirp.clone(),
        pulse.clone(),
        table.clone(),
        closure.clone(),
        Signal::Sum(vec![
            ramp.clone(),
            sine.clone(),
            chirp.clone(),
            table.clone(),
        ]),
        Signal::Product(b(&sine), b(&ramp)),
        Signal::Product(b(&chirp), b(&table)),
        Signal::Product(b(&closure), b(&Signal::Scale(-0.5, b(&pulse)))),
        Signal::Scale(4.0, b(&Signal::Product(b(&step), b(&sine)))),
    ]
}

#[test]
fn derivatives_match_central_differences_away_from_breakpoints() {
    let h = 1e-6;
    for s in zoo() {
        let breaks = s.breakpoints(-1.0, 3.0);
        for i in 0..=400 {
            let t = -0.5 + 2.5 * f64::from(i) / 400.0 + 1.234e-4;
            if breaks.iter().any(|b| (b - t).abs() < 1e-4) {
                continue;
            }
            let (v, d) = s.value_and_derivative(t);
            assert_eq!(v, s.value(t));
            assert_eq!(d, s.derivative(t));
            let central = (s.value(t + h) - s.value(t - h)) / (2.0 * h);
            let scale = 1.0 + d.abs() + v.abs();
            assert!(
                (central - d).abs() <= 1e-6 * scale,
                "{s}: u'({t}) = {d}, central difference {central}"
            );
        }
    }
}

#[test]
fn breakpoints_of_each_kind_sorted_and_deduplicated() {
    let zoo = zoo();
    let b = |i: usize| zoo[i].breakpoints(-1.0, 3.0);
    assert!(b(0).is_empty()); // constant
    assert_eq!(b(1), [0.5]); // step
    assert_eq!(b(2), [0.2, 1.7]); // ramp start and end
    assert_eq!(b(3), [0.1]); // sine start
    assert_eq!(b(4), [0.0, 1.5]); // chirp start, and the end of its sweep
    let pulse: Vec<f64> = (0..6)
        .flat_map(|k| [0.25 + 0.5 * f64::from(k), 0.45 + 0.5 * f64::from(k)])
        .collect();
    assert_eq!(b(5).len(), pulse.len());
    assert!(b(5).iter().zip(&pulse).all(|(a, e)| (a - e).abs() < 1e-12));
    assert_eq!(b(6), [0.0, 0.6, 1.2]); // table knots, the jump once
    assert!(b(7).is_empty()); // a closure's are unknown
    assert_eq!(b(8), [0.0, 0.1, 0.2, 0.6, 1.2, 1.5, 1.7]); // the sum's parts, merged
    assert_eq!(b(9), [0.1, 0.2, 1.7]);
    assert_eq!(b(10), [0.0, 0.6, 1.2, 1.5]);
    assert_eq!(b(11), b(5));
    assert_eq!(b(12), [0.1, 0.5]);
    // Open interval: ends are left out; an empty or reversed interval has none.
    assert_eq!(zoo[2].breakpoints(0.2, 1.7), Vec::<f64>::new());
    assert_eq!(zoo[2].breakpoints(0.0, 1.0), [0.2]);
    assert!(zoo[8].breakpoints(1.0, 1.0).is_empty() && zoo[8].breakpoints(2.0, 0.0).is_empty());
    // Constant parts add none: a step that does not jump, a zero-amplitude sine, ×0.
    let flat = Signal::Sum(vec![
        Signal::Step {
            time: 0.5,
            before: 1.0,
            after: 1.0,
        },
        sine(0.0, 0.0, 3.0, 0.0, 0.7),
        Signal::Product(Box::new(zoo[2].clone()), Box::new(Signal::Constant(0.0))),
    ]);
    assert!(flat.is_constant() && flat.breakpoints(-1.0, 3.0).is_empty());
    // An infinite end: a pulse gives only its first rise, the others all of theirs.
    assert_eq!(zoo[5].breakpoints(0.0, f64::INFINITY), [0.25]);
    assert_eq!(
        zoo[2].breakpoints(f64::NEG_INFINITY, f64::INFINITY),
        [0.2, 1.7]
    );
}

#[test]
fn is_constant_judges_the_structure() {
    let zoo = zoo();
    assert!(zoo[0].is_constant());
    assert!(zoo[1..].iter().all(|s| !s.is_constant()));
    assert!(
        Signal::Ramp {
            start: 0.0,
            end: 1.0,
            from: 2.0,
            to: 2.0
        }
        .is_constant()
    );
    assert!(
        Signal::Chirp {
            offset: 1.0,
            amplitude: 0.0,
            f0: 1.0,
            f1: 2.0,
            duration: 1.0
        }
        .is_constant()
    );
    assert!(Signal::Scale(0.0, Box::new(zoo[3].clone())).is_constant());
    assert!(Signal::Sum(vec![]).is_constant());
    assert!(
        !Signal::Product(Box::new(zoo[3].clone()), Box::new(Signal::Constant(2.0))).is_constant()
    );
}

#[test]
fn closures_evaluate_compare_by_identity_and_debug_print() {
    let s = Signal::closure(|t| (t.sin(), t.cos()));
    assert_eq!(s.value_and_derivative(0.5), (0.5f64.sin(), 0.5f64.cos()));
    assert_eq!(s.value(0.5), 0.5f64.sin());
    assert_eq!(s.clone(), s); // the same Arc
    assert_ne!(Signal::closure(|t| (t.sin(), t.cos())), s);
    assert_eq!(format!("{s:?}"), "Closure(..)");
    assert_eq!(s.to_string(), "<closure>");
    let sum = Signal::Sum(vec![Signal::Constant(1.0), s]);
    assert_eq!(format!("{sum:?}"), "Sum([Constant(1.0), Closure(..)])");
    let step = Signal::Step {
        time: 1.0,
        before: 0.0,
        after: 2.0,
    };
    assert_eq!(
        format!("{step:?}"),
        "Step { time: 1.0, before: 0.0, after: 2.0 }"
    );
}
