//! The README is true: every `gearbox` command it shows runs and exits 0, and its worked
//! example is the one CI compiles and runs (`examples/custom_train.rs`). The `cargo`
//! commands it shows are run by `.ci/run`.

use std::process::Stdio;

use crate::common::cli::command;
use crate::common::temp_dir;

const README: &str = include_str!("../README.md");
const EXAMPLE: &str = include_str!("../examples/custom_train.rs");
const CI: &str = include_str!("../.ci/run");

/// Lines of the README's ```sh blocks.
fn sh_lines() -> Vec<&'static str> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in README.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            inside = t == "```sh";
            continue;
        }
        if inside && !t.is_empty() {
            out.push(t);
        }
    }
    out
}

#[test]
fn every_gearbox_command_in_the_readme_runs() {
    let dir = temp_dir("readme");
    let lines = sh_lines();
    assert!(lines.len() >= 8, "{lines:?}");
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    for line in lines {
        let cmd = line.split("  #").next().unwrap_or(line).trim();
        let args = shell_words(cmd);
        assert_eq!(
            args[0], "gearbox",
            "a README command that is not gearbox: {cmd}"
        );
        let out = command()
            .args(&args[1..])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "`{cmd}` failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // The committed figures are what their commands draw.
    for fig in FIGURES {
        let made = std::fs::read_to_string(dir.join(fig)).unwrap();
        let committed =
            std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(fig))
                .unwrap();
        same_drawing(&made, &committed, fig);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The figures the README shows, each written by one of its commands.
const FIGURES: [&str; 3] = ["docs/launch.svg", "docs/rattle.svg", "docs/lossy_pair.svg"];

/// A command line split as a POSIX shell splits it: on blanks outside quotes, `'…'` and
/// `"…"` kept whole.
fn shell_words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quote: Option<char> = None;
    let mut in_word = false;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                in_word = true;
            }
            (None, c) if c.is_whitespace() => {
                if in_word {
                    out.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (None, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    assert!(quote.is_none(), "unbalanced quote in `{line}`");
    if in_word {
        out.push(word);
    }
    out
}

/// Two SVG documents draw the same: the same text with every number equal to within 2
/// pixels of the drawing (a last-digit difference of a libm on another machine may move a
/// vertex by one).
fn same_drawing(a: &str, b: &str, what: &str) {
    let tokens = |s: &str| -> Vec<String> {
        let mut out = Vec::new();
        let mut cur = String::new();
        let mut num = false;
        for c in s.chars() {
            let digit = c.is_ascii_digit() || (num && c == '.');
            if digit != num && !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            num = digit;
            cur.push(c);
        }
        out.push(cur);
        out
    };
    let (ta, tb) = (tokens(a), tokens(b));
    assert_eq!(
        ta.len(),
        tb.len(),
        "{what}: the figure differs from the committed one; regenerate it with its README command"
    );
    for (x, y) in ta.iter().zip(&tb) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(p), Ok(q)) => assert!(
                (p - q).abs() <= 2.0,
                "{what}: {x} vs {y}: the figure differs from the committed one; regenerate it with its README command"
            ),
            _ => assert_eq!(
                x, y,
                "{what}: the figure differs from the committed one; regenerate it with its README command"
            ),
        }
    }
}

#[test]
fn shell_words_splits_as_a_shell_does() {
    assert_eq!(
        shell_words("gearbox simulate m --input t='ramp(0, 1, 0, 30)' --initial \"speed(a)=2\""),
        [
            "gearbox",
            "simulate",
            "m",
            "--input",
            "t=ramp(0, 1, 0, 30)",
            "--initial",
            "speed(a)=2"
        ]
    );
}

#[test]
fn every_figure_the_readme_shows_is_drawn_by_a_readme_command() {
    for fig in FIGURES {
        assert!(
            README.contains(&format!("]({fig})")),
            "README does not show {fig}"
        );
        assert!(
            sh_lines()
                .iter()
                .any(|l| l.contains(&format!("--svg {fig}"))),
            "no README command draws {fig}"
        );
    }
}

/// The README's hand derivations are the ones the tests check with `verify_rhs`, and its
/// declarations of the switching elements are lines of declarations that compile.
#[test]
fn the_readme_tutorials_quote_the_tested_code() {
    let planetary = include_str!("planetary.rs");
    let differential = include_str!("differential.rs");
    for (file, name, text) in [
        ("tests/planetary.rs", "rigid_by_hand", planetary),
        ("tests/differential.rs", "locked_by_hand", differential),
    ] {
        let start = text.find(&format!("pub fn {name}")).unwrap();
        let end = start + text[start..].find("\n}\n").unwrap() + 2;
        assert!(
            README.contains(&text[start..end]),
            "README's {name} differs from {file}"
        );
    }
    let planetary_model = include_str!("../models/src/planetary_train.rs");
    let block = README
        .split("```rust\n")
        .find(|b| b.starts_with("planetary stage {"))
        .expect("README shows the planetary set");
    let block = &block[..block.find("```").unwrap()];
    for line in block.lines().filter(|l| !l.trim().is_empty()) {
        assert!(
            planetary_model.contains(line.trim()),
            "README's planetary line `{line}` is not in models/src/planetary_train.rs"
        );
    }
    let sources = [
        include_str!("../gearbox-macros/src/grammar.md"),
        include_str!("../models/src/lossy_pair_train.rs"),
    ]
    .concat();
    let at = README.find("## Switching").unwrap();
    let block = README[at..].split("```rust\n").nth(1).unwrap();
    let block = &block[..block.find("```").unwrap()];
    for line in block.lines().filter(|l| !l.trim().is_empty()) {
        assert!(
            sources.contains(line.trim()),
            "README's switching line `{line}` is in no compiled declaration"
        );
    }
}

/// The README's SIGNAL grammar is the one `simulate --help` prints.
#[test]
fn the_readme_signal_grammar_is_the_parsers() {
    let g = gearbox::Signal::grammar();
    let rules = &g[..g.find("NUMBER :=").unwrap()];
    for line in rules.lines().filter(|l| !l.trim().is_empty()) {
        assert!(
            README.contains(line),
            "README lacks the grammar line `{line}`"
        );
    }
}

#[test]
fn the_readme_worked_example_is_the_one_ci_runs() {
    let decl =
        &EXAMPLE[EXAMPLE.find("gear_train! {").unwrap()..EXAMPLE.find("\nfn main()").unwrap()];
    assert!(
        README.contains(decl.trim_end()),
        "README's declaration differs from examples/custom_train.rs"
    );
    assert!(CI.contains("cargo run --release --example custom_train"));
}

#[test]
fn the_readme_cargo_commands_are_in_ci() {
    for cmd in [
        "cargo test --workspace --release",
        "cargo run --release -- report",
        "cargo run --release --example custom_train",
    ] {
        assert!(README.contains(cmd), "README lacks {cmd}");
        assert!(CI.contains(cmd), ".ci/run does not run {cmd}");
    }
    // Every `cargo bench --bench NAME` the README quotes is run (in test mode) by CI.
    for part in README.split("cargo bench").skip(1) {
        for name in part
            .split_whitespace()
            .collect::<Vec<_>>()
            .windows(2)
            .filter(|w| w[0] == "--bench")
            .map(|w| w[1].trim_matches(|c: char| !c.is_alphanumeric() && c != '_'))
        {
            assert!(
                CI.contains(&format!("--bench {name}")),
                ".ci/run does not run bench {name}"
            );
        }
    }
}
