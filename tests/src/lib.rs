//! Example games written with `game!`, shared by the integration tests in
//! `tests/tests/` (and by the drift check of `docs/generated/`).
#![warn(missing_docs)]

pub mod racing;
pub mod three_cars;
