//! Shared test helpers: a small deterministic random generator and comparisons, the
//! harness that runs the built `gearbox` binary ([`cli`], its functions re-exported here),
//! a reader of the figures it writes ([`svg`]) and the hand-written tiltrotor of the report
//! ([`tiltrotor`]).

pub mod cli;
pub mod svg;
pub mod tiltrotor;

pub use cli::{fails, gearbox, json, num, nums, path_str, quiet_json, succeeds, temp_dir};

/// SplitMix64: deterministic, dependency-free random numbers for sampling.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    /// Log-uniform factor in [1/r, r].
    pub fn factor(&mut self, r: f64) -> f64 {
        r.powf(self.uniform(-1.0, 1.0))
    }
}

/// `|a − b| ≤ tol·scale`, with a message naming what differs.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64, scale: f64, what: &str) {
    let s = scale.max(a.abs()).max(b.abs()).max(f64::MIN_POSITIVE);
    assert!(
        (a - b).abs() <= tol * s,
        "{what}: {a} vs {b} (|diff| = {:e}, allowed {:e})",
        (a - b).abs(),
        tol * s
    );
}

/// Every parameter of a train multiplied by a random factor in [1/r, r] (positive
/// parameters stay positive, dampings non-negative).
pub fn random_params(defaults: &[f64], rng: &mut Rng, r: f64) -> Vec<f64> {
    defaults
        .iter()
        .map(|d| {
            if *d == 0.0 {
                rng.uniform(0.0, 1.0)
            } else {
                d * rng.factor(r)
            }
        })
        .collect()
}
