//! # gne-macros
//!
//! `game!`: a declarative description of a (dynamic) game with private and
//! shared constraints, compiled to a `gne_core::game::Game`: every cost term
//! and constraint becomes a small element differentiated with dual numbers,
//! simple bounds become box bounds, and parameters stay runtime fields.
//!
//! ```
//! use gne_core::game::{ElementKind, Game};
//! use gne_macros::game;
//!
//! game! {
//!     /// Two players pulling one rope.
//!     pub struct Rope {
//!         params { target: f64 }
//!         player a { var x; minimize (x - target) * (x - target) + b.y; }
//!         player b { var y; minimize y * y - a.x * y; subject_to { -1.0 <= y <= 1.0; } }
//!         shared { a.x + b.y <= 2.0 * target; }
//!     }
//! }
//!
//! let game = Rope { target: 0.5 };
//! let s = game.structure().unwrap();
//! assert_eq!(s.num_vars(), 2);
//! assert_eq!((s.lower[1], s.upper[1]), (-1.0, 1.0)); // a simple bound
//! assert_eq!(s.num_shared(), 1);
//! assert_eq!(s.elements[0].kind, ElementKind::Cost { player: Rope::A });
//! ```
//!
//! The syntax and the semantics are described in `docs/guide.md`; the
//! expansion itself lives in the `gne-macros-codegen` crate, so that it can
//! be called on a token stream (see `docs/generated/`).

use proc_macro::TokenStream;

/// Declares a game; see the crate documentation and `docs/guide.md`.
#[proc_macro]
pub fn game(input: TokenStream) -> TokenStream {
    gne_macros_codegen::expand(input.into()).into()
}
