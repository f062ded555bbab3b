//! Hybrid simulation: models whose switching elements (clutches, brakes, freewheels, lossy
//! meshes, backlash contacts) change phase during a run.
//!
//! The run is cut into segments at the signals' breakpoints (a step's jump, a table's kink)
//! and at events (a guard of the current mode changing sign), each integrated by one of the
//! three solvers in one mode; between segments the mode is decided again.
//!
//! **Events.** After each accepted step the guards of the mode
//! ([`complementarity::guards`]) are evaluated on the step's continuous extension at its
//! start, at [`SimOptions::guard_points`] interior points and at its end, and a guard that
//! crosses and comes back between two samples is found from its slopes there (`guards.rs`);
//! a sign change is located by the Illinois method
//! ([`illinois`](crate::roots::illinois::illinois)) to [`SimOptions::event_tol`] relative in
//! time, the step is cut there, the mode switched, and the solver restarted from that state.
//! Speeds and deflections are continuous across a switch; only the mode changes.
//!
//! * [`switching`]: what a phase means for each kind of element, the values the mode logic
//!   reads, the natural mode of a state, a mode in words;
//! * [`constrained`]: the accelerations of a mode with stuck elements and their torques
//!   (the multipliers of their constraints);
//! * [`complementarity`]: the mode decision, and the guards that end a mode;
//! * `guards.rs`: event detection on a step's continuous extension;
//! * [`signal_plant`]: a model with input signals in one mode, as an ODE;
//! * [`events`], [`trajectory`]: what a run returns;
//! * [`simulate`](mod@simulate): the segment loop.

pub mod complementarity;
pub mod constrained;
pub mod events;
mod guards;
pub mod signal_plant;
pub mod simulate;
pub mod switching;
pub mod trajectory;
pub mod trajectory_sensitivity;

pub use events::{Event, EventKind};
pub use signal_plant::{MAX_INPUTS, SignalPlant};
pub use simulate::{Method, SimError, SimOptions, simulate};
pub use trajectory::{Segment, Trajectory};
