//! The expansion logic of the `game!` macro, as a normal library so that
//! tests and documentation can expand a game on a token stream.
//!
//! The pipeline, in the style of serde_derive:
//! 1. [`syntax`]: parse the structure (sections, players, declarations,
//!    loops); statements stay token streams.
//! 2. [`ir`]: resolve names, split relations, analyse expressions (shapes,
//!    dual or constant, references gathered into element slots), decide
//!    bounds versus elements, and collect *every* error, each at the user's
//!    tokens.
//! 3. `codegen`: generate the struct, the key enum, the `Game` implementation,
//!    the element structs and the typed profile.
//!
//! ```
//! let input: proc_macro2::TokenStream = quote::quote! {
//!     pub struct Tiny {
//!         params { target: f64 }
//!         player p { var x; minimize (x - target) * (x - target); }
//!     }
//! };
//! let code = gne_macros_codegen::expand(input).to_string();
//! assert!(code.contains("impl :: gne_core :: game :: Game for Tiny"));
//! ```
#![warn(missing_docs)]

mod codegen;
mod diag;
pub mod ir;
mod names;
pub mod syntax;

use proc_macro2::TokenStream;

/// Expands the body of a `game! { ... }` invocation; errors become
/// `compile_error!` invocations at the user's tokens.
pub fn expand(input: TokenStream) -> TokenStream {
    match try_expand(input) {
        Ok(tokens) => tokens,
        Err(e) => e.to_compile_error(),
    }
}

/// Expands the body of a `game! { ... }` invocation, or returns every error
/// found (combined).
///
/// # Errors
/// The syntax error, or all validation errors of the game.
pub fn try_expand(input: TokenStream) -> syn::Result<TokenStream> {
    let def = syntax::parse_game(input)?;
    let game = ir::lower(def)?;
    Ok(codegen::generate(&game))
}
