//! The key enum: one variant per element template, carrying its indices.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::eval::index_vars;
use super::variant_name;
use crate::ir::Game;

/// `{Game}Key`
pub fn key_name(game: &Game) -> syn::Ident {
    format_ident!("{}Key", game.name)
}

pub fn key_enum(game: &Game) -> TokenStream {
    let (vis, name) = (&game.vis, &game.name);
    let key = key_name(game);
    let variants = game.elements.iter().map(|t| {
        let v = variant_name(game, &t.site);
        let who = match t.site.group {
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
        let loops: Vec<String> = t.site.loops.iter().map(|l| l.var.to_string()).collect();
        let at = if loops.is_empty() {
            String::new()
        } else {
            format!("[{}]", loops.join(", "))
        };
        let doc = format!(
            " `{who}{}[{}]{at}`: `{}`",
            t.site.section.label(),
            t.site.index,
            t.site.source
        );
        let vars = index_vars(game, t);
        if vars.is_empty() {
            quote!(#[doc = #doc] #v)
        } else {
            let fields = vars.iter().map(|f| {
                let d = format!(" Value of `{f}`.");
                quote!(#[doc = #d] #f: usize)
            });
            quote!(#[doc = #doc] #v { #(#fields),* })
        }
    });
    let doc = format!(
        " Identifies one element (cost term or constraint) of [`{name}`]: which statement, \
         and the values of its player index and loop variables."
    );
    quote! {
        #[doc = #doc]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #vis enum #key {
            #(#variants,)*
        }
    }
}
