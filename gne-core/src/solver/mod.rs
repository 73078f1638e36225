//! The semismooth Newton solver for mixed complementarity problems.
//!
//! The MCP `l <= z <= u ⟂ F(z)` is rewritten as the nonsmooth equation
//! `Phi(z) = 0` with the Fischer-Burmeister function
//! `phi(a, b) = sqrt(a^2 + b^2) - a - b` (optionally the penalized variant of
//! Chen, Chen and Kanzow), one row per variable by bound type:
//!
//! | bounds            | row                                 |
//! |-------------------|-------------------------------------|
//! | free              | `-F`                                |
//! | lower only        | `phi(z - l, F)`                     |
//! | upper only        | `phi(u - z, -F)`                    |
//! | both (`l < u`)    | `phi(z - l, phi(u - z, -F))`        |
//! | fixed (`l = u`)   | `l - z`                             |
//!
//! Each iteration solves `H d = -Phi` with `H = D_a + D_b J` an element of the
//! generalized Jacobian (well defined at kinks, where `z` is on a bound with
//! `F = 0`), by sparse LU: the column order is computed once per pattern,
//! and each factorization reuses the previous pivot sequence while it stays
//! accurate (a threshold partial pivoting LU chooses a new one otherwise).
//! A singular or non-descent system is regularised (`H + mu I`); if that
//! fails, the step is `-grad psi` for the merit `psi = |Phi|^2 / 2`. An
//! Armijo (optionally non-monotone) line search on `psi` globalises the
//! method. It stops when the natural residual
//! [`natural_residual`](crate::mcp::natural_residual) is within the tolerance.
//!
//! Start with [`Solver::new`] and [`Solver::solve`]; see `docs/solver.md`.

#[doc(hidden)]
pub mod bench_hook;
mod error;
mod fischer;
mod interior;
mod linear;
mod lowrank;
mod newton;
mod pivoting;
mod refactor;
mod report;
mod settings;

pub use error::SolverError;
pub use newton::Solver;
pub use report::{Attempt, IterationRecord, SolveReport, SolveStatus, StepKind};
pub use settings::{Method, Reformulation, Restart, RestartPoint, SolverSettings};
