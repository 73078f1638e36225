//! The typed view of a primal vector (`profile`, and back with `primal`),
//! and the player constants.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::layout::block_field;
use crate::ir::{Game, Group, Var};
use crate::names::{camel, upper_snake};

/// `{Game}Profile`
pub fn profile_name(game: &Game) -> syn::Ident {
    format_ident!("{}Profile", game.name)
}

/// `{Game}{Player}Profile`
pub fn player_profile_name(game: &Game, group: &Group) -> syn::Ident {
    format_ident!("{}{}Profile", game.name, camel(&group.name.to_string()))
}

fn field_type(var: &Var) -> TokenStream {
    let dim = var.dim;
    match (var.stages.is_some(), var.vector) {
        (false, false) => quote!(f64),
        (false, true) => quote!([f64; #dim]),
        (true, false) => quote!(::std::vec::Vec<f64>),
        (true, true) => quote!(::std::vec::Vec<[f64; #dim]>),
    }
}

pub fn profile_types(game: &Game) -> TokenStream {
    let (vis, name) = (&game.vis, &game.name);
    let per_player = game.groups.iter().map(|group| {
        let pname = player_profile_name(game, group);
        let fields = group.vars.iter().map(|var| {
            let (vname, ty) = (&var.name, field_type(var));
            let doc = match &var.stages {
                None if var.vector => format!(" `{vname}`: {} components.", var.dim),
                None => format!(" `{vname}`."),
                Some(r) => format!(
                    " `{vname}`, one entry per stage of `{}` (entry `n` is stage `n` plus the range's start).",
                    r.text
                ),
            };
            quote!(#[doc = #doc] pub #vname: #ty)
        });
        let who = if group.index.is_some() { format!("`{}[i]`", group.name) } else { format!("`{}`", group.name) };
        let doc = format!(" The decision variables of player {who} of [`{name}`].");
        quote! {
            #[doc = #doc]
            #[derive(Debug, Clone, PartialEq)]
            #vis struct #pname {
                #(#fields,)*
            }
        }
    });
    let profile = profile_name(game);
    let fields = game.groups.iter().map(|group| {
        let (gname, pname) = (&group.name, player_profile_name(game, group));
        match &group.index {
            None => {
                let doc = format!(" Player `{gname}`.");
                quote!(#[doc = #doc] pub #gname: #pname)
            }
            Some((_, n)) => {
                let doc = format!(" Players `{gname}[0]` to `{gname}[{}]`.", n - 1);
                quote!(#[doc = #doc] pub #gname: [#pname; #n])
            }
        }
    });
    let doc =
        format!(" A primal vector of [`{name}`] read player by player (see `{name}::profile`).");
    quote! {
        #(#per_player)*
        #[doc = #doc]
        #[derive(Debug, Clone, PartialEq)]
        #vis struct #profile {
            #(#fields,)*
        }
    }
}

pub fn inherent_impl(game: &Game) -> TokenStream {
    let name = &game.name;
    let profile = profile_name(game);
    let name_str = name.to_string();
    let num_players: usize = game.groups.iter().map(|g| g.size()).sum();
    let mut consts = Vec::new();
    let mut name_arms = Vec::new();
    let mut read_fields = Vec::new();
    let mut write_code = Vec::new();
    for (g, group) in game.groups.iter().enumerate() {
        let gname = &group.name;
        let cname = format_ident!("{}", upper_snake(&gname.to_string()));
        let first = group.first_player;
        let pname = player_profile_name(game, group);
        match &group.index {
            None => {
                let doc = format!(" Index of player `{gname}` in the game's player list.");
                consts.push(quote!(#[doc = #doc] pub const #cname: usize = #first;));
                let s = gname.to_string();
                name_arms.push(quote!(#s => ::core::option::Option::Some(#first),));
            }
            Some((_, n)) => {
                let ids: Vec<usize> = (first..first + n).collect();
                let doc = format!(
                    " Indices of players `{gname}[0]` to `{gname}[{}]` in the game's player list.",
                    n - 1
                );
                consts.push(quote!(#[doc = #doc] pub const #cname: [usize; #n] = [#(#ids),*];));
                for (k, id) in ids.iter().enumerate() {
                    let s = format!("{gname}[{k}]");
                    name_arms.push(quote!(#s => ::core::option::Option::Some(#id),));
                }
            }
        }
        let reads = group.vars.iter().enumerate().map(|(v, var)| {
            let (vname, bf, dim) = (&var.name, block_field(g, v), var.dim);
            let value = match (var.stages.is_some(), var.vector) {
                (false, false) => quote!(x[__gne_layout.#bf[__gne_p].0]),
                (false, true) => quote!(::gne_core::__private::read_vector::<#dim>(x, __gne_layout.#bf[__gne_p].0)),
                (true, false) => quote!(::gne_core::__private::read_staged_scalar(x, __gne_layout.#bf[__gne_p])),
                (true, true) => quote!(::gne_core::__private::read_staged::<#dim>(x, __gne_layout.#bf[__gne_p])),
            };
            quote!(#vname: #value)
        });
        let reads: Vec<TokenStream> = reads.collect();
        let one = quote!(#pname { #(#reads),* });
        read_fields.push(match &group.index {
            None => quote!(#gname: { let __gne_p = 0usize; #one }),
            Some((_, n)) => {
                let ps = 0..*n;
                quote!(#gname: [#({ let __gne_p = #ps; #one }),*])
            }
        });
        let writes = group.vars.iter().enumerate().map(|(v, var)| {
            let (vname, bf, dim) = (&var.name, block_field(g, v), var.dim);
            let gname_s = gname.to_string();
            let vname_s = vname.to_string();
            let what = match &group.index {
                None => quote!(&::std::format!("{}.{}", #gname_s, #vname_s)),
                Some(_) => quote!(&::std::format!("{}[{}].{}", #gname_s, __gne_p, #vname_s)),
            };
            match (var.stages.is_some(), var.vector) {
                (false, false) => quote!(x[__gne_layout.#bf[__gne_p].0] = __gne_player.#vname;),
                (false, true) => quote! {
                    let __gne_at = __gne_layout.#bf[__gne_p].0;
                    x[__gne_at..__gne_at + #dim].copy_from_slice(&__gne_player.#vname);
                },
                (true, false) => quote!(::gne_core::__private::write_staged_scalar(&mut x, __gne_layout.#bf[__gne_p], &__gne_player.#vname, #what)?;),
                (true, true) => quote!(::gne_core::__private::write_staged::<#dim>(&mut x, __gne_layout.#bf[__gne_p], &__gne_player.#vname, #what)?;),
            }
        });
        let writes: Vec<TokenStream> = writes.collect();
        write_code.push(match &group.index {
            None => quote! {
                {
                    let __gne_p = 0usize;
                    let __gne_player = &profile.#gname;
                    #(#writes)*
                }
            },
            Some((_, n)) => quote! {
                for __gne_p in 0..#n {
                    let __gne_player = &profile.#gname[__gne_p];
                    #(#writes)*
                }
            },
        });
    }
    quote! {
        impl #name {
            #(#consts)*

            /// Number of players.
            pub const NUM_PLAYERS: usize = #num_players;

            /// The index of the player named `name` (as in
            /// `GameStructure::players`, e.g. `"car1"` or `"car[0]"`).
            pub fn player_index(name: &str) -> ::core::option::Option<usize> {
                match name {
                    #(#name_arms)*
                    _ => ::core::option::Option::None,
                }
            }

            /// Reads a primal vector `x` (laid out as `structure()` says)
            /// player by player and variable by variable.
            ///
            /// # Errors
            /// `GameError::Structure` if `x` has the wrong length, and the
            /// errors of `structure()` for invalid parameters.
            pub fn profile(&self, x: &[f64]) -> ::core::result::Result<#profile, ::gne_core::game::GameError> {
                let __gne_layout = __gne_layout(self)?;
                if x.len() != __gne_layout.num_vars {
                    return ::core::result::Result::Err(::gne_core::game::GameError::Structure(::std::format!(
                        "a primal vector of {} has {} entries, but {} were given",
                        #name_str, __gne_layout.num_vars, x.len()
                    )));
                }
                ::core::result::Result::Ok(#profile { #(#read_fields),* })
            }

            /// Writes a profile into a primal vector: the inverse of
            /// [`Self::profile`] (useful for initial guesses).
            ///
            /// # Errors
            /// `GameError::Structure` if a staged variable has the wrong
            /// number of stages, and the errors of `structure()`.
            pub fn primal(&self, profile: &#profile) -> ::core::result::Result<::std::vec::Vec<f64>, ::gne_core::game::GameError> {
                let __gne_layout = __gne_layout(self)?;
                let mut x = ::std::vec![0.0; __gne_layout.num_vars];
                #(#write_code)*
                ::core::result::Result::Ok(x)
            }
        }
    }
}
