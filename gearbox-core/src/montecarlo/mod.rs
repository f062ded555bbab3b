//! Monte Carlo studies of a model's parameters: draw some parameters from distributions,
//! run the report's step and the operating point's modes for every sample on all cores, and
//! summarise each quantity by its mean, standard deviation, extremes and percentiles.
//!
//! * [`rng`](mod@rng): one generator per sample, seeded from the study's seed and the
//!   sample's index (xoshiro256++, Box–Muller), so results do not depend on the threads;
//! * [`distribution`](mod@distribution): `normal(MU,SIGMA)` and `uniform(A,B)`;
//! * [`sample`](mod@sample): what one sample computes (the step run and its metrics, the
//!   equilibrium and the damped modes at the operating point);
//! * [`statistics`](mod@statistics): mean, sample standard deviation, percentiles by linear
//!   interpolation between order statistics;
//! * [`study`](mod@study): the samples over threads, failures counted, the summaries.
//!
//! ```
//! use gearbox_core::*;
//! use gearbox_core::montecarlo::*;
//!
//! gear_train! {
//!     /// One inertia on a damped spring to ground.
//!     pub train rotor {
//!         /// Inertia [kg·m²]
//!         param j = 0.5;
//!         /// Stiffness [N·m/rad]
//!         param k = 200.0;
//!         /// Damping [N·m·s/rad]
//!         param c = 2.0;
//!         input t;
//!         body disc { inertia: j }
//!         shaft spring: disc -> ground { stiffness: k, damping: c }
//!         torque t -> disc;
//!         output angle = angle(disc);
//!     }
//! }
//!
//! // k uniform on [150, 250): the static deflection 1/k has the mean ln(250/150)/100.
//! let vary = [Vary { index: 1, dist: Distribution::uniform(150.0, 250.0).unwrap() }];
//! let spec = StepSpec {
//!     step: vec![1.0], at: vec![1.0], t_end: 2.0, output: 0,
//!     method: Method::Ode45(Ode45Options::matlab()),
//!     mode: Default::default(),
//! };
//! let opts = MonteCarloOptions::new(2000, 7, 2);
//! let mc = monte_carlo(&rotor::Default, &rotor::Params::default(), &vary, &spec, &opts).unwrap();
//! assert_eq!(mc.failures(), 0);
//! let ss = &mc.stats[0];
//! assert_eq!(mc.names[0], "steady_state");
//! let mean = (250.0f64 / 150.0).ln() / 100.0;
//! assert!((ss.mean - mean).abs() < 4.0 * ss.std / (2000f64).sqrt());
//! // Bit-identical on one thread.
//! let one = monte_carlo(&rotor::Default, &rotor::Params::default(), &vary, &spec,
//!                       &MonteCarloOptions::new(2000, 7, 1)).unwrap();
//! let bits = |m: &MonteCarlo| m.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
//! assert_eq!(bits(&one), bits(&mc));
//! ```

pub mod distribution;
pub mod rng;
pub mod sample;
pub mod statistics;
pub mod study;

pub use distribution::{Distribution, DistributionError};
pub use rng::SampleRng;
pub use sample::{
    STEP_QUANTITIES, SampleError, Scratch, StepSpec, evaluate, quantity_names, row_len,
};
pub use statistics::{Summary, percentile};
pub use study::{
    MonteCarlo, MonteCarloError, MonteCarloOptions, Vary, check_vary, monte_carlo, vary_all,
};
