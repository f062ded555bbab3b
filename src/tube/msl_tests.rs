//! The comparison on the MSL reference trajectories themselves, and against
//! `tube_compare.py`. The references are read from `GEARBOX_MSL_DIR` (default
//! `../shared/msl` next to the workspace); every test skips with a note without them.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::*;

fn msl_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("GEARBOX_MSL_DIR").map_or_else(
        || PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/msl")),
        PathBuf::from,
    );
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "note: skipped: no MSL references at {} (set GEARBOX_MSL_DIR)",
            dir.display()
        );
        None
    }
}

/// Every `*.csv` of the directory, by file name.
fn msl_tables(dir: &Path) -> Vec<(String, Table)> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("the MSL directory is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, Table::read_csv(p).unwrap_or_else(|e| panic!("{e}")))
        })
        .collect()
}

#[test]
fn every_msl_reference_reads_round_trips_and_passes_against_itself() {
    let Some(dir) = msl_dir() else { return };
    let tables = msl_tables(&dir);
    assert!(!tables.is_empty(), "no CSV files in {}", dir.display());
    for (name, table) in &tables {
        assert_eq!(table.names[0], "time", "{name}");
        assert!(
            table.time().len() > 1000,
            "{name}: {} rows",
            table.time().len()
        );
        let back = Table::parse_csv(&table.to_csv_string(), name).unwrap();
        assert_eq!(
            &back, table,
            "{name}: the written CSV reads back differently"
        );
        let results = compare(table, table, None, &TubeOptions::default());
        assert_eq!(results.len(), table.names.len() - 1);
        for r in &results {
            assert!(r.passed(), "{name}: {r}");
            assert_eq!((r.max_excess, r.max_abs_error), (0.0, 0.0), "{name}: {r}");
        }
    }
}

#[test]
fn one_sample_off_by_one_and_a_half_y_fails_exactly_its_signal() {
    let Some(dir) = msl_dir() else { return };
    let options = TubeOptions::default();
    for (file, reference) in msl_tables(&dir) {
        for k in 1..reference.names.len() {
            // At the signal's largest (even k: smallest) value, 1.5·Y further out is beyond
            // max ref + Y (min ref − Y) whatever the window around it holds.
            let column = &reference.columns[k];
            let up = k % 2 == 0;
            let pick = if up { f64::max } else { f64::min };
            let extreme = column.iter().copied().fold(column[0], pick);
            let i = column.iter().position(|&v| v == extreme).unwrap();
            let name = reference.names[k].as_str();
            let y_half = compare(&reference, &reference, Some(&[name]), &options)[0].y_halfheight;
            let mut result = reference.clone();
            result.columns[k][i] += if up { 1.5 * y_half } else { -1.5 * y_half };
            let results = compare(&reference, &result, None, &options);
            let failed: Vec<&str> = (results.iter().filter(|r| !r.passed()))
                .map(|r| r.name.as_str())
                .collect();
            assert_eq!(failed, [name], "{file}: row {i} of {name} moved by 1.5·Y");
            let r = &results[k - 1];
            assert_eq!(r.outside.len(), 1, "{file}: {r}");
            assert_eq!(r.outside[0].0, reference.time()[i]);
            assert!(r.max_excess > 0.49 * y_half && r.max_excess < 0.51 * y_half);
        }
    }
}

/// `tube_compare.py REFERENCE RESULT`'s standard output, or `None` without `python3`.
fn python_report(script: &Path, reference: &Path, result: &Path) -> Option<String> {
    let output = Command::new("python3")
        .arg(script)
        .arg(reference)
        .arg(result)
        .output()
        .ok()?;
    // Exit status 1 means "some signal failed"; anything else is a broken run.
    assert!(
        matches!(output.status.code(), Some(0 | 1)),
        "tube_compare.py: {}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    Some(String::from_utf8(output.stdout).expect("UTF-8 report"))
}

/// Signal name → passed, from the report's signal lines (both implementations' text).
fn verdicts(report: &str) -> Vec<(String, bool)> {
    report
        .lines()
        .filter(|l| !l.ends_with(" failed"))
        .map(|l| {
            let name = l.split([' ', ':']).next().unwrap().to_string();
            (name, l.ends_with("  ok"))
        })
        .collect()
}

#[test]
fn verdicts_equal_those_of_tube_compare_py_on_perturbed_coupled_clutches() {
    let Some(dir) = msl_dir() else { return };
    if Command::new("python3").arg("--version").output().is_err() {
        eprintln!("note: skipped: no python3 to run tube_compare.py");
        return;
    }
    let script = dir.join("tube_compare.py");
    let ref_path = dir.join("CoupledClutches.csv");
    let reference = Table::read_csv(&ref_path).unwrap();
    let options = TubeOptions::default();
    let time = reference.time();
    let k_of = |name: &str| reference.names.iter().position(|n| n == name).unwrap();
    let y_of =
        |name: &str| compare(&reference, &reference, Some(&[name]), &options)[0].y_halfheight;
    // The tube's upper bound at row i of a signal, as compare_signal computes it.
    let upper_at = |name: &str, i: usize| {
        let y = reference.column(name).unwrap();
        compare_signal(time, y, &[time[i]], &[f64::INFINITY], &options).outside[0].3
    };

    // (a) The reference grid, a few samples of a few columns moved by ±0.5·Y or ±1.5·Y
    // (an identically zero flag among them), one sample exactly on the tube's upper bound
    // (inside) and one a single ulp above it (outside).
    let mut same_grid = reference.clone();
    let moves: [(&str, &[(usize, f64)]); 7] = [
        ("J1.w", &[(500, 0.5), (1500, -0.5)]),
        ("clutch1.w_rel", &[(700, 1.5)]),
        ("clutch2.phi_rel", &[(100, -1.5), (2500, 0.5)]),
        ("clutch3.w_rel", &[(1200, 1.5), (1201, -1.5), (2000, -0.5)]),
        ("clutch1.mode", &[(1000, 0.5), (2400, -1.5)]),
        ("clutch1.startForward", &[(10, 1.5)]),
        ("clutch3.phi_rel", &[(2999, -1.5)]),
    ];
    for (name, at) in moves {
        let (k, y_half) = (k_of(name), y_of(name));
        for &(i, factor) in at {
            same_grid.columns[k][i] += factor * y_half;
        }
    }
    same_grid.columns[k_of("J1.phi")][800] = upper_at("J1.phi", 800);
    same_grid.columns[k_of("clutch2.w_rel")][900] = upper_at("clutch2.w_rel", 900).next_up();

    // (b) Another grid: the midpoints of the reference rows, the values interpolated, a few
    // moved by 1.5·Y, and clutch3.startForward left out.
    let mid_t: Vec<f64> = time.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let mut mid_names = Vec::new();
    let mut mid_columns = vec![mid_t.clone()];
    for (k, name) in reference.names.iter().enumerate().skip(1) {
        if name == "clutch3.startForward" {
            continue;
        }
        let y = &reference.columns[k];
        let mut column: Vec<f64> = y.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        if k % 3 == 0 {
            let i = (300 * k) % column.len();
            column[i] += 1.5 * y_of(name);
        }
        mid_names.push(name.clone());
        mid_columns.push(column);
    }
    let other_grid = Table::new(
        std::iter::once("time".to_string())
            .chain(mid_names)
            .collect(),
        mid_columns,
    )
    .unwrap();

    for (label, result) in [("same-grid", same_grid), ("midpoints", other_grid)] {
        let path = std::env::temp_dir().join(format!(
            "gearbox-tube-{}-CoupledClutches-{label}.csv",
            std::process::id()
        ));
        std::fs::write(&path, result.to_csv_string()).unwrap();
        let python = python_report(&script, &ref_path, &path);
        std::fs::remove_file(&path).unwrap();
        let Some(python) = python else {
            eprintln!("note: skipped: python3 did not run");
            return;
        };
        let rust = format_results(&compare(&reference, &result, None, &options));
        let (ours, theirs) = (verdicts(&rust), verdicts(&python));
        assert_eq!(
            ours, theirs,
            "{label}: verdicts differ\nRust:\n{rust}\nPython:\n{python}"
        );
        let failed = ours.iter().filter(|v| !v.1).count();
        assert!(
            failed > 0 && failed < ours.len(),
            "{label}: a trivial case\n{rust}"
        );
        // Not only the verdicts: the whole report, sample counts and %g numbers included.
        assert_eq!(rust, python, "{label}: reports differ");
        eprintln!("{label}: Rust and tube_compare.py agree:\n{rust}");
    }
}
