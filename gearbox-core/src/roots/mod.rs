//! Bracketing root finders for a scalar function, one per file.
//!
//! * [`brent`]: Brent's method, for the extrema of a step response and the peaks of a
//!   frequency response (roots of a slope);
//! * [`illinois`]: the Illinois variant of regula falsi, for events (a guard's sign change
//!   on a step's interpolant).

pub mod brent;
pub mod illinois;
