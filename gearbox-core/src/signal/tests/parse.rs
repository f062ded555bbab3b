//! The parser on the documented examples, every literal form and every error; the printer's
//! round trip on hand-picked and random signals; the parser on noise.

use std::f64::consts::PI;
use std::path::Path;

use super::super::{Signal, SignalError, Table};
use super::temp_file;

fn parse(text: &str) -> Result<Signal, SignalError> {
    Signal::parse(text, Path::new("."))
}

fn ok(text: &str) -> Signal {
    parse(text).unwrap_or_else(|e| panic!("`{text}`: {e}"))
}

fn err(text: &str) -> String {
    match parse(text) {
        Ok(s) => panic!("`{text}` parsed as {s:?}"),
        Err(e) => e.to_string(),
    }
}

fn b(s: Signal) -> Box<Signal> {
    Box::new(s)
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

fn c(v: f64) -> Signal {
    Signal::Constant(v)
}

#[test]
fn parses_the_documented_examples() {
    let step = |time, before, after| Signal::Step {
        time,
        before,
        after,
    };
    assert_eq!(ok("30"), c(30.0));
    assert_eq!(ok("step(0.5, 0, 20)"), step(0.5, 0.0, 20.0));
    assert_eq!(
        ok("ramp(0, 1, 0, 30)"),
        Signal::Ramp {
            start: 0.0,
            end: 1.0,
            from: 0.0,
            to: 30.0
        }
    );
    assert_eq!(ok("sine(50, 300, 5)"), sine(50.0, 300.0, 5.0, 0.0, 0.0));
    assert_eq!(
        ok("sine(0, 200, 15.915494309189533) * step(0.5, 1, 0)"),
        Signal::Product(
            b(sine(0.0, 200.0, 15.915494309189533, 0.0, 0.0)),
            b(step(0.5, 1.0, 0.0))
        )
    );
    assert_eq!(
        ok("0.3 + sine(0, 10, 2)"),
        Signal::Sum(vec![c(0.3), sine(0.0, 10.0, 2.0, 0.0, 0.0)])
    );
    let file = temp_file("profile.csv", "time,torque\n0,0\n1,30\n");
    let dir = file.parent().unwrap();
    let table = Signal::Table(Table::from_csv(&file).unwrap());
    assert_eq!(Signal::parse("table:profile.csv", dir).unwrap(), table);
    let s = Signal::parse("2*table:profile.csv + 1", dir).unwrap();
    assert_eq!(
        s,
        Signal::Sum(vec![Signal::Scale(2.0, b(table.clone())), c(1.0)])
    );
    assert_eq!(s.value(0.5), 31.0);
    // The printed path is the file read, so it reads back from the current directory.
    let printed = s.to_string();
    assert_eq!(printed, format!("2 * table:{} + 1", file.display()));
    assert_eq!(ok(&printed), s);
    // A quoted path, and a path ended by `)`.
    assert_eq!(
        Signal::parse("(table:\"profile.csv\")*2", dir).unwrap(),
        Signal::Product(b(table.clone()), b(c(2.0)))
    );
    assert_eq!(
        Signal::parse("-(table:profile.csv)", dir).unwrap(),
        Signal::Scale(-1.0, b(table))
    );
}

#[test]
fn numbers_in_every_literal_form() {
    for (text, v) in [
        ("30", 30.0),
        ("-2.5", -2.5),
        ("1e-3", 1e-3),
        ("1E3", 1e3),
        ("2.5e+2", 250.0),
        (".5", 0.5),
        ("5.", 5.0),
        ("1_000.5", 1000.5),
        ("2f64", 2.0),
        ("1.5e-2f64", 0.015),
        ("pi", PI),
        ("-pi", -PI),
        ("--2", 2.0),
        ("- 2", -2.0),
        ("const(-3)", -3.0),
        ("4.9e-324", 4.9e-324),
    ] {
        assert_eq!(ok(text), c(v), "`{text}`");
    }
}

#[test]
fn arithmetic_builds_the_documented_trees() {
    let s = || sine(0.0, 1.0, 1.0, 0.0, 0.0);
    let r = || Signal::Ramp {
        start: 0.0,
        end: 1.0,
        from: 0.0,
        to: 30.0,
    };
    for (text, tree) in [
        ("sine(0,1,1) - 2", Signal::Sum(vec![s(), c(-2.0)])),
        (
            "1 - sine(0,1,1)",
            Signal::Sum(vec![c(1.0), Signal::Scale(-1.0, b(s()))]),
        ),
        (
            "1 + 2 - 3 + 4",
            Signal::Sum(vec![c(1.0), c(2.0), c(-3.0), c(4.0)]),
        ),
        (
            "(1 + 2) + 3",
            Signal::Sum(vec![Signal::Sum(vec![c(1.0), c(2.0)]), c(3.0)]),
        ),
        ("-sine(0,1,1)", Signal::Scale(-1.0, b(s()))),
        ("-(2)", Signal::Scale(-1.0, b(c(2.0)))),
        ("2 * sine(0,1,1)", Signal::Scale(2.0, b(s()))),
        ("-2 * sine(0,1,1)", Signal::Scale(-2.0, b(s()))),
        ("sine(0,1,1) * 2", Signal::Product(b(s()), b(c(2.0)))),
        ("(2) * sine(0,1,1)", Signal::Product(b(c(2.0)), b(s()))),
        ("const(2) * sine(0,1,1)", Signal::Product(b(c(2.0)), b(s()))),
        ("sine(0,1,1) / 4", Signal::Scale(0.25, b(s()))),
        (
            "sine(0,1,1) * ramp(0,1,0,30)",
            Signal::Product(b(s()), b(r())),
        ),
        (
            "2 * 3 * ramp(0,1,0,30)",
            Signal::Product(b(Signal::Scale(2.0, b(c(3.0)))), b(r())),
        ),
        (
            "2 * (3 * ramp(0,1,0,30))",
            Signal::Scale(2.0, b(Signal::Scale(3.0, b(r())))),
        ),
        ("sine(1, 2, 3, 0.5)", sine(1.0, 2.0, 3.0, 0.5, 0.0)),
        ("sine(1, 2, 3, 0.5, 4)", sine(1.0, 2.0, 3.0, 0.5, 4.0)),
        (
            "sine(0, 1, 100 / (2 * pi))",
            sine(0.0, 1.0, 1.0 / (2.0 * PI) * 100.0, 0.0, 0.0),
        ),
        (
            "chirp(1, 2, 0.5, 8, 1.5) + pulse(0.25, 0.5, 0.2, 1, 3)",
            Signal::Sum(vec![
                Signal::Chirp {
                    offset: 1.0,
                    amplitude: 2.0,
                    f0: 0.5,
                    f1: 8.0,
                    duration: 1.5,
                },
                Signal::Pulse {
                    start: 0.25,
                    period: 0.5,
                    width: 0.2,
                    low: 1.0,
                    high: 3.0,
                },
            ]),
        ),
        (
            "pulse(0, 1, 0, 0, 1)",
            Signal::Pulse {
                start: 0.0,
                period: 1.0,
                width: 0.0,
                low: 0.0,
                high: 1.0,
            },
        ),
        (
            "pulse(0, 1, 1, 0, 1)",
            Signal::Pulse {
                start: 0.0,
                period: 1.0,
                width: 1.0,
                low: 0.0,
                high: 1.0,
            },
        ),
        (
            " \t step ( 1 , 2 , 3 ) ",
            Signal::Step {
                time: 1.0,
                before: 2.0,
                after: 3.0,
            },
        ),
    ] {
        assert_eq!(ok(text), tree, "`{text}`");
    }
}

#[test]
fn parse_errors_say_what_and_where() {
    let any = "a number, `pi`, a call, `table:PATH`, `-` or `(`";
    for (text, message) in [
        ("", format!("column 1: expected {any}, found the end of the text")),
        ("1 +", format!("column 4: expected {any}, found the end of the text")),
        ("step(,)", format!("column 6: expected {any}, found `,`")),
        ("1 2", "column 3: expected an operator (+ - * /) or the end of the text, found `2`".into()),
        ("pi(1)", "column 3: expected an operator (+ - * /) or the end of the text, found `(`".into()),
        ("(1 + 2", "column 7: expected `+`, `-`, `*`, `/` or `)`, found the end of the text".into()),
        ("step(0, 1 1)", "column 11: expected `,` or `)` after an argument, found `1`".into()),
        ("step(0, 1, 2", "column 13: expected `,` or `)` after an argument, found the end of the text".into()),
        ("ramp(0, 1, 30)", "column 1: ramp takes 4 arguments (start, end, from, to), got 3".into()),
        (
            "2 * sine(1, 2)",
            "column 5: sine takes 3 to 5 arguments (offset, amplitude, freq_hz [, phase_rad \
             [, start]]), got 2"
                .into(),
        ),
        ("step(1)", "column 1: step takes 3 arguments (time, before, after), got 1".into()),
        ("chirp(1,2,3,4)", "column 1: chirp takes 5 arguments (offset, amplitude, f0_hz, f1_hz, duration), got 4".into()),
        ("pulse()", "column 1: pulse takes 5 arguments (start, period, width, low, high), got 0".into()),
        ("const()", "column 1: const takes 1 argument (value), got 0".into()),
        (
            "sin(1, 2, 3)",
            "column 1: unknown function `sin`; the functions are step, ramp, sine, chirp, pulse and const".into(),
        ),
        (
            "1 + x",
            "column 5: unknown name `x`; expected a number, `pi`, a call such as `step(…)`, or `table:PATH`".into(),
        ),
        ("1 + @", "column 5: unexpected character `@`".into()),
        ("1.2.3", "column 1: `1.2.3` is not a number".into()),
        ("3x + 1", "column 1: `3x` is not a number".into()),
        ("2 * 1e", "column 5: `1e` is not a number".into()),
        ("1f32", "column 1: `1f32` is not a number".into()),
        ("1e999", "column 1: `1e999` is not a finite number".into()),
        ("step(0, inf, 1)", "column 9: `inf` is not a finite number".into()),
        ("NaN", "column 1: `NaN` is not a finite number".into()),
        ("ramp(0, 1e308 * 10, 0, 1)", "column 9: `1e308 * 10` is not a finite number".into()),
        ("1 / 1e-320", "column 5: `1e-320` is not a finite number".into()),
        ("ramp(1, 1, 0, 5)", "column 1: end must be greater than start in `ramp(1, 1, 0, 5)`".into()),
        ("ramp(2, 1, 0, 5)", "column 1: end must be greater than start in `ramp(2, 1, 0, 5)`".into()),
        ("pulse(0, 0, 0, 0, 1)", "column 1: period must be positive in `pulse(0, 0, 0, 0, 1)`".into()),
        ("1+pulse(0, 1, 2, 0, 1)", "column 3: width must lie in [0, period] in `pulse(0, 1, 2, 0, 1)`".into()),
        ("pulse(0, 1, -0.1, 0, 1)", "column 1: width must lie in [0, period] in `pulse(0, 1, -0.1, 0, 1)`".into()),
        ("chirp(0, 1, 1, 2, 0)", "column 1: duration must be positive in `chirp(0, 1, 1, 2, 0)`".into()),
        ("step(sine(0,1,1), 0, 1)", "column 6: the arguments of step are numbers, not `sine(0,1,1)`".into()),
        ("1 / sine(0, 1, 1)", "column 5: `/` divides only by a number, not by `sine(0, 1, 1)`".into()),
        ("1 / (1 - 1)", "column 5: division by zero (`(1 - 1)`)".into()),
        ("table:", "column 1: `table:` needs a file path, e.g. `table:profile.csv`".into()),
        ("1 + table:\"a b.csv", "column 5: the quoted path has no closing `\"`".into()),
        // Columns count characters: each no-break space is two bytes.
        ("1\u{a0}+\u{a0}x", "column 5: unknown name `x`; expected a number, `pi`, a call such as `step(…)`, or `table:PATH`".into()),
    ] {
        assert_eq!(err(text), message, "`{text}`");
    }
    let e = Signal::parse("1 + table:no-such.csv", Path::new("/no-such-dir")).unwrap_err();
    assert!(matches!(e, SignalError::Io { .. }));
    assert!(
        e.to_string()
            .starts_with("cannot read table file `/no-such-dir/no-such.csv`: "),
        "{e}"
    );
    let bad = temp_file("bad.csv", "0,0\n1,x\n");
    let e = Signal::parse("table:bad.csv", bad.parent().unwrap())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "{}:2: expected two numbers `time,value`, found `1,x`",
            bad.display()
        )
    );
}

#[test]
fn nesting_is_limited_instead_of_overflowing_the_stack() {
    let deep =
        |open: &str, close: &str, n: usize| format!("{}1{}", open.repeat(n), close.repeat(n));
    assert_eq!(ok(&deep("(", ")", 60)), c(1.0));
    assert!(err(&deep("(", ")", 150)).contains("nested deeper than 100 levels"));
    assert!(err(&deep("(", "", 100_000)).contains("nested deeper than 100 levels"));
    assert!(err(&deep("-", "", 150)).contains("nested deeper than 100 levels"));
    assert!(err(&deep("sine(0,1,", ")", 150)).contains("nested deeper than 100 levels"));
    assert!(err(&format!("{}1", "1*".repeat(150))).contains("nested deeper than 100 levels"));
    // Long flat sums are fine: they do not nest.
    let long = vec!["1"; 10_000].join(" + ");
    assert_eq!(ok(&long).value(0.0), 10_000.0);
}

#[test]
fn display_prints_the_parseable_form() {
    let s = || sine(0.0, 1.0, 1.0, 0.0, 0.0);
    let r = || Signal::Ramp {
        start: 0.0,
        end: 1.0,
        from: 0.0,
        to: 30.0,
    };
    for (signal, text) in [
        (Signal::Scale(-1.0, b(s())), "-sine(0, 1, 1)"),
        (Signal::Sum(vec![c(1.0), c(-2.0)]), "1 - 2"),
        (
            Signal::Sum(vec![s(), Signal::Scale(-1.0, b(r()))]),
            "sine(0, 1, 1) - ramp(0, 1, 0, 30)",
        ),
        (
            Signal::Sum(vec![s(), Signal::Scale(-2.0, b(r()))]),
            "sine(0, 1, 1) + -2 * ramp(0, 1, 0, 30)",
        ),
        (
            Signal::Product(b(c(2.0)), b(s())),
            "const(2) * sine(0, 1, 1)",
        ),
        (
            Signal::Scale(0.25, b(Signal::Sum(vec![c(1.0), s()]))),
            "0.25 * (1 + sine(0, 1, 1))",
        ),
        (Signal::Scale(-1.0, b(c(2.0))), "-1 * 2"),
        (
            Signal::Sum(vec![Signal::Sum(vec![c(1.0), c(2.0)]), c(3.0)]),
            "(1 + 2) + 3",
        ),
        (sine(1.0, 2.0, 3.0, 0.5, 0.0), "sine(1, 2, 3, 0.5)"),
        (sine(1.0, 2.0, 3.0, 0.0, 4.0), "sine(1, 2, 3, 0, 4)"),
        (
            Signal::Chirp {
                offset: 1.0,
                amplitude: 2.0,
                f0: 0.5,
                f1: 8.0,
                duration: 1.5,
            },
            "chirp(1, 2, 0.5, 8, 1.5)",
        ),
        (
            Signal::Pulse {
                start: 0.25,
                period: 0.5,
                width: 0.2,
                low: 1.0,
                high: 3.0,
            },
            "pulse(0.25, 0.5, 0.2, 1, 3)",
        ),
        (c(1e-7), "1e-7"),
        (c(1.5e20), "1.5e20"),
        (c(-0.0), "-0"),
        (c(0.1 + 0.2), "0.30000000000000004"),
        (Signal::Sum(vec![]), "0"),
        (Signal::Sum(vec![s()]), "sine(0, 1, 1)"),
    ] {
        assert_eq!(signal.to_string(), text);
    }
    // A table built in code prints as the same function written with ramps and steps.
    let t = Signal::Table(Table::new([(0.0, 1.0), (1.0, 3.0), (1.0, 2.0), (4.0, 2.5)]).unwrap());
    assert_eq!(
        t.to_string(),
        "1 + ramp(0, 1, 0, 2) + step(1, 0, -1) + ramp(1, 4, 0, 0.5)"
    );
    let back = ok(&t.to_string());
    for i in -4..=24 {
        let x = f64::from(i) * 0.25;
        assert!((back.value(x) - t.value(x)).abs() < 1e-14, "t = {x}");
        assert!(
            (back.derivative(x) - t.derivative(x)).abs() < 1e-14,
            "t = {x}"
        );
    }
    assert_eq!(back.breakpoints(-1.0, 5.0), t.breakpoints(-1.0, 5.0));
}

/// xorshift64*: a reproducible stream without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Numbers of every shape the printer must get right.
    fn number(&mut self) -> f64 {
        match self.below(7) {
            0 => self.below(11) as f64 - 5.0,
            1 => 2000.0 * self.unit() - 1000.0,
            2 => (self.unit() - 0.5) * 10f64.powi(self.below(61) as i32 - 30),
            3 => -0.0,
            4 => PI,
            5 => -1.0,
            _ => 0.1,
        }
    }
    fn positive(&mut self) -> f64 {
        let x = self.number().abs();
        if x > 0.0 { x } else { 0.5 }
    }
}

/// A random signal without tables or closures, as the parser accepts them (sums of ≥ 2).
fn random_signal(rng: &mut Rng, depth: usize) -> Signal {
    let pick = if depth == 0 {
        rng.below(6)
    } else {
        rng.below(9)
    };
    let n = |rng: &mut Rng| rng.number();
    match pick {
        0 => c(n(rng)),
        1 => Signal::Step {
            time: n(rng),
            before: n(rng),
            after: n(rng),
        },
        2 => {
            let start = n(rng);
            Signal::Ramp {
                start,
                end: 2.0 * start.abs() + rng.positive(),
                from: n(rng),
                to: n(rng),
            }
        }
        3 => {
            let phase = if rng.below(2) == 0 { 0.0 } else { n(rng) };
            let start = if rng.below(2) == 0 { 0.0 } else { n(rng) };
            sine(n(rng), n(rng), n(rng), phase, start)
        }
        4 => Signal::Chirp {
            offset: n(rng),
            amplitude: n(rng),
            f0: n(rng),
            f1: n(rng),
            duration: rng.positive(),
        },
        5 => {
            let period = rng.positive();
            let width = period * [0.0, 1.0, 0.25, rng.unit()][rng.below(4)];
            Signal::Pulse {
                start: n(rng),
                period,
                width,
                low: n(rng),
                high: n(rng),
            }
        }
        6 => Signal::Sum(
            (0..2 + rng.below(3))
                .map(|_| random_signal(rng, depth - 1))
                .collect(),
        ),
        7 => Signal::Product(
            b(random_signal(rng, depth - 1)),
            b(random_signal(rng, depth - 1)),
        ),
        _ => Signal::Scale(n(rng), b(random_signal(rng, depth - 1))),
    }
}

#[test]
fn display_round_trips_through_the_parser() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..3000 {
        let s = random_signal(&mut rng, 4);
        let text = s.to_string();
        let back = parse(&text).unwrap_or_else(|e| panic!("`{text}` does not parse: {e}"));
        assert_eq!(back, s, "`{text}`");
    }
}

/// Parses `text`; whatever it gives must be usable: evaluable, and printed it reads back.
fn survives(text: &str) {
    if let Ok(s) = parse(text) {
        let _ = (
            s.value(0.3),
            s.derivative(0.3),
            s.breakpoints(-1.0, 1.0),
            s.is_constant(),
        );
        let printed = s.to_string();
        assert_eq!(
            parse(&printed).ok(),
            Some(s),
            "`{text}` printed as `{printed}`"
        );
    }
}

#[test]
fn the_parser_returns_on_noise_and_on_broken_inputs() {
    let valid = [
        "30",
        "step(0.5, 0, 20)",
        "ramp(0, 1, 0, 30)",
        "sine(50, 300, 5)",
        "sine(0, 200, 15.915494309189533) * step(0.5, 1, 0)",
        "0.3 + sine(0, 10, 2)",
        "2*table:profile.csv + 1",
        "chirp(1, 2, 0.5, 8, 1.5) - -pulse(0.25, 0.5, 0.2, 1, 3) / 2e0",
        "sine(1, 2, 3, pi / 2, 1_0.5f64)",
    ];
    for text in valid {
        let chars: Vec<char> = text.chars().collect();
        for i in 0..=chars.len() {
            survives(&chars[..i].iter().collect::<String>()); // every truncation
            let mut cut = chars.clone();
            if i < cut.len() {
                cut.remove(i); // every one-character deletion
                survives(&cut.iter().collect::<String>());
            }
        }
    }
    let pieces = [
        "step(", "ramp(", "sine(", "chirp(", "pulse(", "const(", "table:", "pi", "(", ")", ",",
        "+", "-", "*", "/", " ", "0", "1", "2.5", "1e3", "1e-3", "1e999", "_", ".", "e", "x", "\"",
        "é", "\u{a0}", "inf", "nan", "f64", "#", ";",
    ];
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..20_000 {
        let text: String = (0..rng.below(24))
            .map(|_| pieces[rng.below(pieces.len())])
            .collect();
        survives(&text);
    }
    for _ in 0..5_000 {
        let bytes: Vec<u8> = (0..rng.below(40)).map(|_| rng.next() as u8).collect();
        survives(&String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn grammar_text_documents_every_call() {
    let g = Signal::grammar();
    for piece in [
        "expr   := term (('+' | '-') term)*",
        "step(time, before, after)",
        "ramp(start, end, from, to)",
        "sine(offset, amplitude, freq_hz [, phase_rad [, start]])",
        "chirp(offset, amplitude, f0_hz, f1_hz, duration)",
        "pulse(start, period, width, low, high)",
        "const(v)",
        "'table:' PATH",
        "quoted path",
    ] {
        assert!(g.contains(piece), "grammar lacks `{piece}`");
    }
}
