//! The Modelica Association's tube comparison: does a simulated trajectory stay inside the
//! tube around a reference trajectory?
//!
//! This is the check that passed the Modelica Standard Library's v4.0.0 reference results
//! (MAP-LIB_ReferenceResults, `compare_passed.log`: CSV Compare 2.0.3, CsvTreeCompare,
//! tolerance 2e-3), as restated by `tube_compare.py` next to the references (the directory
//! described in `shared/msl/README.md`), which in turn follows the "Rectangle" tube and the
//! legacy base of `modelica-tools/csv-compare` v2.0.3. For each reference signal y(t):
//!
//! ```text
//! baseX = max(t_max − t_min, |t_min|, 1e-12)        X = tol·baseX   (half-width in time)
//! baseY = max(y_max − y_min, |y_min|, nominal)      Y = tol·baseY   (half-height in value)
//! tube(t) = [ min ref(s) − Y, max ref(s) + Y ]  over |s − t| ≤ X
//! ```
//!
//! with `ref` the piecewise-linear reference (a repeated time stamp is a vertical segment:
//! both values count), tol = 2e-3 and nominal = 1e-12 by default ([`TubeOptions`]). Every
//! result sample with t ≤ t_ref_end + X must lie inside; one outside fails the signal.
//! [`compare_signal`] states the algorithm and its cost.
//!
//! [`Table`] reads and writes the MSL CSV format; [`compare`] matches signals by name;
//! [`format_results`] prints the report `tube_compare.py` prints.
//!
//! Where this departs from `tube_compare.py` (the verdicts are otherwise the same, bit for
//! bit): a NaN result sample is outside the tube, and a requested signal that is not in
//! the reference fails instead of counting as passed. Like the script and unlike
//! csv-compare, a signal missing from the result fails.
//!
//! ```
//! use gearbox::tube::{compare, format_results, Table, TubeOptions};
//!
//! let names = vec!["time".to_string(), "w".to_string()];
//! // A ramp from 0 to 2 over 2 s: X = Y = 2e-3·2 = 4e-3.
//! let reference = Table::new(names.clone(), vec![vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 2.0]])?;
//! // At t = 1 the tube is [1 − X − Y, 1 + X + Y] = [0.992, 1.008].
//! let close = Table::new(names.clone(), vec![vec![1.0], vec![1.007]])?;
//! let far = Table::new(names, vec![vec![1.0], vec![1.009]])?;
//! let options = TubeOptions::default();
//! assert!(compare(&reference, &close, None, &options)[0].passed());
//! let verdict = compare(&reference, &far, None, &options);
//! assert!(!verdict[0].passed());
//! assert!(format_results(&verdict).ends_with("FAIL (1 samples outside, first at t=1)\n0 passed, 1 failed\n"));
//! # Ok::<(), gearbox::tube::TubeError>(())
//! ```

mod compare;
mod summary;
mod table;
mod window;

#[cfg(test)]
mod msl_tests;

pub use compare::{Missing, SignalResult, TubeOptions, compare, compare_signal};
pub use summary::{Tally, format_g, format_results, tally};
pub use table::{Table, TubeError};
