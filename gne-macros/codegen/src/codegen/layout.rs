//! The layout of the primal vector, computed from the parameters: player
//! by player, variable by variable, stage-major.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::player_label;
use crate::ir::Game;

/// `g{group}_v{var}`: the `(offset, first stage, end stage)` of a variable
/// of every player of a group.
pub fn block_field(g: usize, v: usize) -> syn::Ident {
    format_ident!("g{}_v{}", g, v)
}

/// `g{group}_players`: the `(start, end)` of every player of a group.
pub fn players_field(g: usize) -> syn::Ident {
    format_ident!("g{}_players", g)
}

pub fn layout(game: &Game) -> TokenStream {
    let name = &game.name;
    let mut fields = Vec::new();
    let mut inits = Vec::new();
    let mut compute = Vec::new();
    let mut names = Vec::new();
    let mut players_code = Vec::new();
    let mut blocks_code = Vec::new();
    for (g, group) in game.groups.iter().enumerate() {
        let n = group.size();
        let pf = players_field(g);
        fields.push(quote!(#pf: [(usize, usize); #n]));
        names.push(pf.clone());
        inits.push(quote!(let mut #pf = [(0usize, 0usize); #n];));
        let p = match &group.index {
            Some((i, _)) => quote!(#i),
            None => quote!(__gne_p),
        };
        let (label, label_args) = player_label(group);
        let first_player = group.first_player;
        let mut per_var = Vec::new();
        let mut blocks_per_var = Vec::new();
        for (v, var) in group.vars.iter().enumerate() {
            let bf = block_field(g, v);
            fields.push(quote!(#bf: [(usize, usize, usize); #n]));
            names.push(bf.clone());
            inits.push(quote!(let mut #bf = [(0usize, 0usize, 0usize); #n];));
            let dim = var.dim;
            let vname = var.name.to_string();
            let stages = match &var.stages {
                None => quote!(),
                Some(r) => {
                    let (start, end) = (&r.start.tokens, &r.end.tokens);
                    let end = if r.inclusive {
                        quote!(::core::primitive::usize::checked_add(#end, 1).ok_or_else(|| ::gne_core::game::GameError::Structure(
                            ::std::string::String::from("a stage range overflows usize")))?)
                    } else {
                        quote!(#end)
                    };
                    let mut params: Vec<String> = r
                        .start
                        .params
                        .iter()
                        .chain(&r.end.params)
                        .cloned()
                        .collect();
                    params.sort();
                    params.dedup();
                    let params = params.join(", ");
                    let range_text = &r.text;
                    let pattern = format!(
                        "{label}.{vname} is over `{range_text}` = {{}}..{{}}, which has no stages"
                    );
                    let err = if params.is_empty() {
                        quote!(::gne_core::game::GameError::Structure(
                            ::std::format!(#pattern #(, #label_args)*, __gne_s0, __gne_s1)
                        ))
                    } else {
                        let pattern = format!("{pattern}; a horizon must be at least one stage");
                        quote!(::gne_core::game::GameError::InvalidParameter {
                            name: ::std::string::String::from(#params),
                            reason: ::std::format!(#pattern #(, #label_args)*, __gne_s0, __gne_s1),
                        })
                    };
                    quote! {
                        let __gne_s0: usize = #start;
                        let __gne_s1: usize = #end;
                        if __gne_s1 <= __gne_s0 {
                            return ::core::result::Result::Err(#err);
                        }
                    }
                }
            };
            let (first, end) = match &var.stages {
                None => (quote!(0), quote!(1)),
                Some(_) => (quote!(__gne_s0), quote!(__gne_s1)),
            };
            per_var.push(quote! {
                #stages
                #bf[#p] = ::gne_core::__private::block(&mut __gne_off, #first, #end, #dim)?;
            });
            blocks_per_var.push(quote! {
                let (offset, first, end) = self.#bf[#p];
                blocks.push(::gne_core::game::VariableBlock {
                    player: #first_player + #p,
                    name: ::std::string::String::from(#vname),
                    offset,
                    dim: #dim,
                    stages: first..end,
                });
            });
        }
        let body = quote! {
            let __gne_first = __gne_off;
            #(#per_var)*
            #pf[#p] = (__gne_first, __gne_off);
        };
        compute.push(player_loop_or_zero(group, &p, body));
        let player_body = quote! {
            let (start, end) = self.#pf[#p];
            players.push(::gne_core::game::PlayerLayout {
                name: ::std::format!(#label #(, #label_args)*),
                vars: start..end,
            });
        };
        players_code.push(player_loop_or_zero(group, &p, player_body));
        blocks_code.push(player_loop_or_zero(group, &p, quote!(#(#blocks_per_var)*)));
    }
    let num_players: usize = game.groups.iter().map(|g| g.size()).sum();
    quote! {
        /// Offsets of every variable block for the current parameters.
        struct __GneLayout {
            num_vars: usize,
            #(#fields,)*
        }

        impl __GneLayout {
            fn players(&self) -> ::std::vec::Vec<::gne_core::game::PlayerLayout> {
                let mut players = ::std::vec::Vec::with_capacity(#num_players);
                #(#players_code)*
                players
            }

            fn blocks(&self) -> ::std::vec::Vec<::gne_core::game::VariableBlock> {
                let mut blocks = ::std::vec::Vec::new();
                #(#blocks_code)*
                blocks
            }
        }

        fn __gne_layout(__gne_game: &#name) -> ::core::result::Result<__GneLayout, ::gne_core::game::GameError> {
            let mut __gne_off: usize = 0;
            #(#inits)*
            #(#compute)*
            ::core::result::Result::Ok(__GneLayout { num_vars: __gne_off, #(#names),* })
        }
    }
}

/// The body in `for i in 0..N` for an indexed group, with `__gne_p = 0` for
/// a single player.
fn player_loop_or_zero(
    group: &crate::ir::Group,
    p: &TokenStream,
    body: TokenStream,
) -> TokenStream {
    match &group.index {
        Some((_, n)) => quote! {
            for #p in 0..#n {
                #body
            }
        },
        None => quote! {
            {
                let #p = 0usize;
                #body
            }
        },
    }
}
