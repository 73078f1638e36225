//! Game-specific runtime data of the generated code: where each simple
//! bound comes from. The runtime helpers themselves live once in
//! `gne_core::__private`.

use proc_macro2::TokenStream;
use quote::quote;

use crate::ir::Game;

pub fn helpers(game: &Game) -> TokenStream {
    let sources = game.bounds.iter().map(|b| {
        let who = match b.site.group {
            Some(g) => {
                let gr = &game.groups[g];
                if gr.index.is_some() {
                    format!("{}[i].", gr.name)
                } else {
                    format!("{}.", gr.name)
                }
            }
            None => String::new(),
        };
        let desc = format!("{who}{} `{}`", b.site.section.label(), b.site.source);
        let params = b.params.join(", ");
        quote!((#desc, #params))
    });
    let nsources = game.bounds.len();
    quote! {
        /// Where each simple bound comes from: (statement, parameters it reads).
        static __GNE_BOUND_SOURCES: [(&str, &str); #nsources] = [#(#sources),*];
    }
}
