//! # gne-core
//!
//! Generalized Nash equilibria of games with shared constraints, normalized
//! and non-normalized.
//!
//! - [`element`]: cost terms and constraints as small vector functions,
//!   differentiated with forward-mode dual numbers.
//! - [`jet`]: the fast first- and second-order dual numbers behind it.
//! - [`kinks`]: `max`, `min`, `abs` of dual numbers, and smoothed versions.
//! - [`game`]: the game model, its KKT system with shared-multiplier weights,
//!   equilibria and certificates.
//! - [`mcp`]: mixed complementarity problems: bounds, `F`, sparse Jacobian.
//! - [`solver`]: a sparse semismooth Newton method for MCPs.
#![warn(missing_docs)]

#[doc(hidden)]
pub mod __private;
pub mod element;
mod float;
pub mod game;
pub mod jet;
pub mod kinks;
pub mod mcp;
pub mod parameter;
mod reserved;
pub mod solver;

pub use num_dual;
