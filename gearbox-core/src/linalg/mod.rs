//! Linear algebra, one algorithm per file.
//!
//! * [`lu`]: LU with partial pivoting on `f64` (the stiff solver's iteration matrices), on
//!   the stack for small systems and on the heap, with the same arithmetic, for large ones;
//! * [`elimination`]: Gaussian elimination without pivoting on small arrays of dual numbers
//!   (the generated code's symmetric positive definite block solves, the mass matrix of a
//!   mode with stuck elements), so that Jacobians through them stay exact;
//! * [`eigenvalues`]: eigenvalues of a real matrix (balancing, then the real Schur form),
//!   behind poles, zeros and polynomial roots;
//! * [`sparsity`]: sparsity patterns in compressed rows (a model's state Jacobian);
//! * [`constraint_elimination`]: the parametrisation `x = Q z` of linear constraints
//!   `G x = 0` (a mode's stuck elements);
//! * [`colouring`]: the column colouring that computes a sparse Jacobian in few passes;
//! * [`cuthill_mckee`]: the reverse Cuthill–McKee ordering, which narrows a sparse matrix's
//!   band;
//! * [`banded_lu`]: LU with partial pivoting of a banded matrix (the stiff solver's iteration
//!   matrix of a large sparse model).

pub mod banded_lu;
pub mod colouring;
pub mod constraint_elimination;
pub mod cuthill_mckee;
pub mod eigenvalues;
pub mod elimination;
pub mod lu;
pub mod sparsity;
