//! Declaration mistakes are compile errors at the offending token (trybuild; refresh the
//! `.stderr` files with `TRYBUILD=overwrite cargo test --test integration ui` after a
//! toolchain change, and read each one).
//!
//! Each case marks the line of each of its mistakes with `//~ ERROR` (or `//~ 2 ERRORS` for
//! a line that holds two mistakes), and [`errors_only_at_the_mistakes`] holds every
//! `.stderr` to them: one error per mistake, none anywhere else (no follow-on errors).

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}

/// The number of errors each line of a case should have, from its `//~` markers.
fn marked_lines(source: &str) -> BTreeMap<usize, usize> {
    let mut marked = BTreeMap::new();
    for (i, line) in source.lines().enumerate() {
        let Some((_, marker)) = line.split_once("//~") else {
            continue;
        };
        let words: Vec<&str> = marker
            .split_whitespace()
            .map(|w| w.trim_end_matches(':'))
            .collect();
        let n = match words.as_slice() {
            ["ERROR", ..] => 1,
            [n, "ERRORS", ..] => n.parse().unwrap_or_else(|_| panic!("bad marker: {line}")),
            _ => panic!("a marker is `//~ ERROR` or `//~ N ERRORS`: {line}"),
        };
        marked.insert(i + 1, n);
    }
    marked
}

/// The number of errors a `.stderr` reports at each line of `file` (a diagnostic's first
/// `--> file:LINE:COL`; notes and warnings are not errors). An error located elsewhere, or
/// nowhere, counts at line 0, which no marker names.
fn error_lines(stderr: &str, file: &str) -> BTreeMap<usize, usize> {
    let mut found = BTreeMap::new();
    let mut pending = false;
    let mut record = |line: usize| *found.entry(line).or_insert(0) += 1;
    for l in stderr.lines() {
        // A diagnostic starts at column 0 with its level; source lines start with a number.
        let header = ["error", "warning", "note", "help"]
            .iter()
            .any(|level| l.starts_with(level));
        if header {
            if pending {
                record(0);
            }
            pending = l.starts_with("error");
            continue;
        }
        if pending && let Some(loc) = l.trim_start().strip_prefix("--> ") {
            let line = loc
                .strip_prefix(file)
                .and_then(|rest| rest.strip_prefix(':'))
                .and_then(|rest| rest.split(':').next())
                .and_then(|n| n.parse().ok())
                .unwrap_or(0);
            record(line);
            pending = false;
        }
    }
    if pending {
        record(0);
    }
    found
}

/// No follow-on errors: every error of every case is at a line that the case marks as a
/// mistake, and each mistake has exactly as many errors as its marker says.
#[test]
fn errors_only_at_the_mistakes() {
    let mut cases: Vec<_> = fs::read_dir("tests/ui")
        .expect("tests/ui")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty());
    let mut wrong = Vec::new();
    for case in &cases {
        let source = fs::read_to_string(case).expect("case");
        let stderr_path = case.with_extension("stderr");
        let stderr = fs::read_to_string(&stderr_path).unwrap_or_default();
        let file = Path::new("tests/ui").join(case.file_name().expect("name"));
        let file = file.to_str().expect("utf-8");
        let (marked, found) = (marked_lines(&source), error_lines(&stderr, file));
        if marked.is_empty() {
            wrong.push(format!("{file}: no `//~ ERROR` marker"));
        } else if marked != found {
            wrong.push(format!(
                "{file}: errors per line {found:?}, marked {marked:?} (line 0: elsewhere)"
            ));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn error_lines_are_read_from_headers_only() {
    let stderr = "error: body `a` is declared twice\n --> tests/ui/x.rs:9:14\n  |\n9 |  body a: b\n  |       ^\n\nwarning: unused\n --> tests/ui/x.rs:3:1\n\nerror[E0282]: type annotations needed\n  --> tests/ui/x.rs:12:5\n   |\nnote: first declared here\n --> tests/ui/x.rs:8:14\n\nerror: aborting\n";
    let found = error_lines(stderr, "tests/ui/x.rs");
    assert_eq!(found, BTreeMap::from([(0, 1), (9, 1), (12, 1)]));
    let marked = marked_lines("a\nb //~ ERROR\nc //~ 2 ERRORS: two clashes\n");
    assert_eq!(marked, BTreeMap::from([(2, 1), (3, 2)]));
}
