//! The expansion logic of the `game!` macro, as a normal library so that
//! tests and documentation can expand a game on a token stream.
#![warn(missing_docs)]

use proc_macro2::TokenStream;

/// Expands the body of a `game! { ... }` invocation.
pub fn expand(input: TokenStream) -> TokenStream {
    let _ = input;
    TokenStream::new()
}
