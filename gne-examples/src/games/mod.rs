//! The paper's small games with known answers (`shared/specs/examples.md`),
//! written with `game!`, with their closed forms for checking.

pub mod harker;
pub mod three_cars;
