//! Example games written with `game!`, shared by the integration tests in
//! `tests/tests/` (and by the drift check of `docs/generated/`), and the
//! independent checks those tests run on them.
#![warn(missing_docs)]
// Index loops read like the formulas they check.
#![allow(clippy::needless_range_loop)]

pub mod check;
pub mod features;
pub mod lifting;
pub mod racing;
pub mod soft;
pub mod split;
pub mod unicycles;
