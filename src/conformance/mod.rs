//! The Modelica Standard Library's Rotational examples, rebuilt as gear trains and compared
//! with the Modelica Association's reference trajectories by the MAP-LIB tube ([`tube`]).
//!
//! Each example is a `gear_train!` with the MSL parameters as its defaults and a function
//! that runs it with the signals and the `fixed = true` initial values its description
//! (`shared/msl/<Example>.md`) gives, and returns a [`Table`] with exactly the reference
//! CSV's columns in Modelica's conventions ([`Column`]): `phi_rel = flange_b − flange_a`,
//! mode `−1/0/+1/2`, `startForward`/`startBackward` 1 only on the row right after a
//! breakaway, absolute angles as the time integral of the speed where a train keeps no
//! angle. It is sampled at the reference's own time stamps plus two rows (before, after)
//! at each of our events ([`tabulate`]). [`run_all`] compares every example against
//! `<dir>/<Example>.csv`; the reference files are read, never copied into the project.
//!
//! Where a Modelica component has no gear-train element of its own the example says how it
//! is expressed ([`Example::note`]): a massless flange or ring is a body of negligible
//! inertia, LossyGearDemo3's bearing friction two brakes beside the lossy mesh. The
//! Rotational examples without a stored reference, and why they are not reproduced, are in
//! [`NOT_REPRODUCED`].

pub mod backlash;
pub mod clutches;
pub mod gear_shift;
pub mod lossy;
pub mod one_way;
pub mod smooth;
mod table;

use std::path::{Path, PathBuf};

use crate::tube::{self, SignalResult, Table, TubeError, TubeOptions};
use crate::{Dopri5Options, InitialError, Method, SimError, SimOptions};

pub use table::{Column, Side, sample_rows, tabulate};

/// Why an example could not be run or compared.
#[derive(Debug, thiserror::Error)]
pub enum ConformanceError {
    /// The simulation failed.
    #[error("simulation failed: {0}")]
    Sim(#[from] SimError),
    /// The initial values do not fit the train.
    #[error("initial state: {0}")]
    Initial(#[from] InitialError),
    /// The reference could not be read, or our table is malformed.
    #[error("{0}")]
    Tube(#[from] TubeError),
    /// A column names a quantity or switching element the train does not have.
    #[error("column `{column}`: {what}")]
    Column {
        /// The column's name.
        column: String,
        /// What is wrong.
        what: String,
    },
}

/// One MSL example as the project reproduces it.
#[derive(Clone, Copy, Debug)]
pub struct Example {
    /// The example's name, the stem of its reference file (`CoupledClutches`).
    pub name: &'static str,
    /// StopTime of the experiment \[s\].
    pub stop: f64,
    /// The reference's output interval (the model's Interval × 0.5) \[s\].
    pub interval: f64,
    /// The signals compared (`None`: every column of the reference).
    pub compared: Option<&'static [&'static str]>,
    /// Where the train departs from the Modelica model, if anywhere.
    pub note: &'static str,
    /// Runs the example and samples it at these times (non-decreasing; a repeated time is
    /// the instant before and after an event, as in the reference).
    pub run: fn(&[f64]) -> Result<Table, ConformanceError>,
}

impl Example {
    /// The equidistant grid `0, interval, …, stop` (the reference's, without its event
    /// rows), for a run without the reference at hand.
    pub fn grid(&self) -> Vec<f64> {
        let n = (self.stop / self.interval).round() as usize;
        (0..=n).map(|k| k as f64 * self.interval).collect()
    }
}

/// Every example the engine's elements cover, in the order of `shared/msl/README.md`.
pub const EXAMPLES: &[Example] = &[
    clutches::COUPLED_CLUTCHES,
    clutches::FRICTION,
    backlash::BACKLASH,
    smooth::FIRST,
    smooth::FIRST_GROUNDED,
    lossy::LOSSY_GEAR_DEMO1,
    lossy::LOSSY_GEAR_DEMO2,
    lossy::LOSSY_GEAR_DEMO3,
    one_way::ONE_WAY_CLUTCH,
    one_way::ONE_WAY_CLUTCH_DISENGAGED,
    smooth::GENERATION_OF_FMUS,
    smooth::ELASTIC_BEARING,
    gear_shift::SIMPLE_GEAR_SHIFT,
];

/// The other Rotational examples `shared/msl/README.md` names, not reproduced, with the
/// reason (none of them has a reference in the directory).
pub const NOT_REPRODUCED: &[(&str, &str)] = &[
    (
        "HeatLosses",
        "its reference (>= 4 MiB) is not stored, so there is nothing to compare with (its \
         LossyGear's two-row loss table is interpolated in speed; the lossy mesh's \
         efficiencies are constant)",
    ),
    (
        "RollingWheel",
        "not a gear train: an ideal rolling wheel drives a translational mass",
    ),
    (
        "EddyCurrentBrake",
        "a speed- and temperature-dependent brake torque with a heat capacitor feeding back",
    ),
];

/// The verdict on one example.
#[derive(Debug)]
pub struct ExampleReport {
    /// The example's name.
    pub name: &'static str,
    /// The tube verdict per compared signal (empty when `error` is set).
    pub results: Vec<SignalResult>,
    /// Why the example could not be run or compared.
    pub error: Option<ConformanceError>,
    /// Our table, when the run succeeded.
    pub table: Option<Table>,
    /// The example's departures from the Modelica model ([`Example::note`]).
    pub note: &'static str,
}

impl ExampleReport {
    /// Run and every compared signal inside the tube.
    pub fn passed(&self) -> bool {
        self.error.is_none() && self.results.iter().all(SignalResult::passed)
    }

    /// The largest distance of one of our samples outside the tube, over the compared
    /// signals (0 when all are inside, infinite when the run failed).
    pub fn worst_excess(&self) -> f64 {
        if self.error.is_some() {
            return f64::INFINITY;
        }
        self.results
            .iter()
            .map(|r| r.max_excess)
            .fold(0.0, f64::max)
    }
}

/// The directory of the MSL references: `GEARBOX_MSL_DIR` if set, else `shared/msl` next
/// to the workspace.
pub fn default_msl_dir() -> PathBuf {
    std::env::var_os("GEARBOX_MSL_DIR").map_or_else(
        || PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/msl")),
        PathBuf::from,
    )
}

/// Runs `example` at the time stamps of `<dir>/<name>.csv` and compares it with the tube.
pub fn run_example(example: &Example, dir: &Path) -> ExampleReport {
    let mut report = ExampleReport {
        name: example.name,
        results: Vec::new(),
        error: None,
        table: None,
        note: example.note,
    };
    let path = dir.join(format!("{}.csv", example.name));
    let outcome = Table::read_csv(&path)
        .map_err(ConformanceError::from)
        .and_then(|reference| {
            let ours = (example.run)(reference.time())?;
            let results =
                tube::compare(&reference, &ours, example.compared, &TubeOptions::default());
            Ok((ours, results))
        });
    match outcome {
        Ok((ours, results)) => {
            report.table = Some(ours);
            report.results = results;
        }
        Err(e) => report.error = Some(e),
    }
    report
}

/// Every example of [`EXAMPLES`] against its reference in `dir`.
pub fn run_all(dir: &Path) -> Vec<ExampleReport> {
    EXAMPLES.iter().map(|e| run_example(e, dir)).collect()
}

/// Dormand–Prince with these tolerances and steps of at most 10 ms. No example is stiff
/// (the fastest mode, the ElasticBearing housing on its bearing, is 141 rad/s); the step
/// cap is for the guards: they are sampled at a few points of each step, and where every
/// element is stuck the state is constant and the steps would grow to the whole span,
/// stepping over a torque that leaves its band and comes back (LossyGearDemo2 at
/// rtol 1e-8 misses the gear's breakaway at 0.2304 s so).
fn dopri5(rtol: f64, atol: f64) -> SimOptions {
    SimOptions {
        method: Method::Dopri5(Dopri5Options {
            max_step: Some(1e-2),
            ..Dopri5Options::with_tolerances(rtol, atol)
        }),
        ..SimOptions::default()
    }
}

/// The run's end: the example's stop time or the reference's last time stamp.
fn end_time(stop: f64, times: &[f64]) -> f64 {
    times.last().copied().unwrap_or(stop).max(stop)
}

/// `(name, value)` pairs for [`crate::initial_state`].
fn named(values: &[(&str, f64)]) -> Vec<(String, f64)> {
    values.iter().map(|(n, v)| (n.to_string(), *v)).collect()
}
