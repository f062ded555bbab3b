//! Dense linear algebra, one factorisation per file.
//!
//! * [`lu`]: LU with partial pivoting on `f64` (the stiff solver's iteration matrices), on
//!   the stack for small systems and on the heap, with the same arithmetic, for large ones;
//! * [`elimination`]: Gaussian elimination without pivoting on small arrays of dual numbers
//!   (the generated code's symmetric positive definite block solves, the mass matrix of a
//!   mode with stuck elements), so that Jacobians through them stay exact;
//! * [`eigenvalues`]: eigenvalues of a real matrix (balancing, then the real Schur form),
//!   behind poles, zeros and polynomial roots.

pub mod eigenvalues;
pub mod elimination;
pub mod lu;
