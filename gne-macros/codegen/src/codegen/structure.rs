//! `impl Game`: `structure()` (layout, box bounds, element specs with
//! their global variable indices), `shape()` (the parameters indices and
//! ranges read), `bounds()` (the bound statements alone) and
//! `eval_element()` (dispatch on the key).

use proc_macro2::TokenStream;
use quote::quote;

use super::eval::{element_struct_name, index_vars};
use super::key::key_name;
use super::layout::block_field;
use super::parameters;
use super::{site_label, variant_name, wrap_loops};
use crate::ir::{BoundTarget, BoundTemplate, ElemKind, ElementTemplate, Game, RefKey, SlotPiece};

pub fn game_impl(game: &Game) -> TokenStream {
    let name = &game.name;
    let key = key_name(game);
    let bounds = game
        .bounds
        .iter()
        .enumerate()
        .map(|(n, b)| bound_code(game, n, b));
    let elements = game.elements.iter().map(|t| element_code(game, t));
    // `Key::Variant { i, k }` (or `Key::Variant`) and the element struct's name.
    let key_pattern = |t: &ElementTemplate| {
        let v = variant_name(game, &t.site);
        let vars = index_vars(game, t);
        let pattern = if vars.is_empty() {
            quote!(#key::#v)
        } else {
            quote!(#key::#v { #(#vars),* })
        };
        (pattern, element_struct_name(game, t), vars)
    };
    let arms = game.elements.iter().map(|t| {
        let (pattern, s, vars) = key_pattern(t);
        let evaluate = if t.linear.is_some() {
            quote!(evaluate_split)
        } else {
            quote!(evaluate)
        };
        quote! {
            #pattern => ::gne_core::element::#evaluate(
                &#s { __gne_game: self, #(#vars),* }, x_local, order, out,
            ),
        }
    });
    let parameter_arms = game.elements.iter().map(|t| {
        let (pattern, s, vars) = key_pattern(t);
        let arm = parameters::parameter_arm(game, t, quote!(#s { __gne_game: self, #(#vars),* }));
        quote!(#pattern => #arm)
    });
    let parameter_methods = parameters::parameter_methods(game);
    let eval_parameter = (!parameters::diff_params(game).is_empty()).then(|| {
        quote! {
            fn eval_element_parameter(
                &self,
                key: &#key,
                x_local: &[f64],
                entry: ::gne_core::game::ParameterEntry,
                out: &mut ::gne_core::element::ElementOutput,
            ) -> ::core::result::Result<::gne_core::game::ParameterRead, ::gne_core::element::NonFiniteElement> {
                match *key {
                    #(#parameter_arms)*
                }
            }
        }
    });
    let nelements = game.elements.len();
    let shape = game.shape_params.iter().map(|p| {
        let text = p.to_string();
        quote!(.with(#text, &self.#p))
    });
    let penalties = shared_penalties(game);
    quote! {
        /// Evaluates every simple bound statement into `__gne_bounds`.
        fn __gne_write_bounds(
            __gne_game: &#name,
            __gne_layout: &__GneLayout,
            __gne_bounds: &mut ::gne_core::__private::Bounds<'_>,
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            #(#bounds)*
            ::core::result::Result::Ok(())
        }

        impl ::gne_core::game::Game for #name {
            type Key = #key;

            fn structure(&self) -> ::core::result::Result<::gne_core::game::GameStructure<#key>, ::gne_core::game::GameError> {
                let __gne_game = self;
                let __gne_layout = __gne_layout(self)?;
                let mut lower = ::std::vec![0.0; __gne_layout.num_vars];
                let mut upper = ::std::vec![0.0; __gne_layout.num_vars];
                __gne_write_bounds(
                    self,
                    &__gne_layout,
                    &mut ::gne_core::__private::Bounds::new(&mut lower, &mut upper, &__GNE_BOUND_SOURCES),
                )?;
                let mut __gne_elements = ::std::vec::Vec::with_capacity(#nelements);
                #(#elements)*
                ::core::result::Result::Ok(::gne_core::game::GameStructure {
                    players: __gne_layout.players(),
                    blocks: __gne_layout.blocks(),
                    lower,
                    upper,
                    elements: __gne_elements,
                })
            }

            fn shape(&self) -> ::core::result::Result<::gne_core::game::GameShape, ::gne_core::game::GameError> {
                ::core::result::Result::Ok(::gne_core::game::GameShape::new() #(#shape)*)
            }

            #penalties

            fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) -> ::core::result::Result<(), ::gne_core::game::GameError> {
                let __gne_layout = __gne_layout(self)?;
                ::gne_core::__private::check_bounds_len(lower, upper, __gne_layout.num_vars)?;
                __gne_write_bounds(
                    self,
                    &__gne_layout,
                    &mut ::gne_core::__private::Bounds::new(lower, upper, &__GNE_BOUND_SOURCES),
                )
            }

            fn eval_element(
                &self,
                key: &#key,
                x_local: &[f64],
                order: ::gne_core::element::DerivativeOrder,
                out: &mut ::gne_core::element::ElementOutput,
            ) -> ::core::result::Result<(), ::gne_core::element::NonFiniteElement> {
                match *key {
                    #(#arms)*
                }
            }

            #parameter_methods
            #eval_parameter
        }
    }
}

/// `Game::shared_penalties` for a game with `shared soft(..)` blocks: every
/// shared row in element order, soft or hard (nothing for a game without
/// soft blocks: the default, all hard, is right).
fn shared_penalties(game: &Game) -> TokenStream {
    let shared = || game.elements.iter().filter(|t| t.kind == ElemKind::Shared);
    if shared().all(|t| t.soft.is_none()) {
        return quote!();
    }
    let rows = shared().map(|t| {
        let m = t.outputs;
        let penalty = match &t.soft {
            None => quote!(::gne_core::game::SharedPenalty::Hard),
            Some(s) => {
                let (exact, weight, text) = (s.exact, &s.weight, &s.text);
                quote!(::gne_core::__private::penalty(#exact, #weight, #text)?)
            }
        };
        let body = quote! {
            let __gne_penalty = #penalty;
            for _ in 0..#m {
                ::gne_core::__private::push_penalty(out, &mut __gne_row, __gne_penalty)?;
            }
        };
        wrap_loops(game, &t.site, body)
    });
    quote! {
        fn shared_penalties(
            &self,
            out: &mut [::gne_core::game::SharedPenalty],
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            let __gne_game = self;
            let mut __gne_row: usize = 0;
            #(#rows)*
            ::gne_core::__private::check_penalty_rows(out, __gne_row)
        }
    }
}

/// `stage_base(..)?`: the index of the first component of a reference.
fn base_index(game: &Game, key: &RefKey) -> TokenStream {
    let field = block_field(key.group, key.var);
    let p = &key.player.runtime;
    let dim = game.groups[key.group].vars[key.var].dim;
    match &key.stage {
        Some(s) => {
            let stage = s.signed_tokens();
            quote!(::gne_core::__private::stage_base(__gne_layout.#field[#p], #stage, #dim, &__gne_what)?)
        }
        None => quote!(__gne_layout.#field[#p].0),
    }
}

fn bound_code(game: &Game, n: usize, b: &BoundTemplate) -> TokenStream {
    let label = site_label(game, &b.site);
    let text = format!(" (`{}`)", b.key.text);
    let base = base_index(game, &b.key);
    let value = |v: &Option<crate::ir::BoundValue>, name: &str| -> (TokenStream, Option<usize>) {
        match v {
            None => (quote!(), None),
            Some(v) => {
                let id = quote::format_ident!("{}", name);
                let t = &v.tokens;
                let code = match v.array {
                    Some(d) => quote!(let #id: [f64; #d] = #t;),
                    None => quote!(let #id: f64 = #t;),
                };
                (code, v.array)
            }
        }
    };
    let (lo_code, lo_arr, hi_code, hi_arr, lo_name, hi_name) = match &b.fixed {
        Some(_) => {
            let (c, a) = value(&b.fixed, "__gne_value");
            (
                c,
                a,
                quote!(),
                a,
                Some(quote!(__gne_value)),
                Some(quote!(__gne_value)),
            )
        }
        None => {
            let (lc, la) = value(&b.lower, "__gne_lower");
            let (hc, ha) = value(&b.upper, "__gne_upper");
            (
                lc,
                la,
                hc,
                ha,
                b.lower.as_ref().map(|_| quote!(__gne_lower)),
                b.upper.as_ref().map(|_| quote!(__gne_upper)),
            )
        }
    };
    let pick = |name: &Option<TokenStream>, arr: Option<usize>, j: TokenStream| match name {
        None => quote!(::core::option::Option::None),
        Some(id) => match arr {
            Some(_) => quote!(::core::option::Option::Some(#id[#j])),
            None => quote!(::core::option::Option::Some(#id)),
        },
    };
    let apply = match &b.target {
        BoundTarget::Whole(1) if lo_arr.is_none() && hi_arr.is_none() => {
            let (lo, hi) = (
                pick(&lo_name, None, quote!(0)),
                pick(&hi_name, None, quote!(0)),
            );
            quote!(__gne_bounds.apply(__gne_at, #lo, #hi, #n, &__gne_what)?;)
        }
        BoundTarget::Whole(d) => {
            let (lo, hi) = (
                pick(&lo_name, lo_arr, quote!(__gne_j)),
                pick(&hi_name, hi_arr, quote!(__gne_j)),
            );
            quote! {
                for __gne_j in 0..#d {
                    __gne_bounds.apply(__gne_at + __gne_j, #lo, #hi, #n, &__gne_what)?;
                }
            }
        }
        BoundTarget::Component(c) => {
            let (lo, hi) = (
                pick(&lo_name, None, quote!(0)),
                pick(&hi_name, None, quote!(0)),
            );
            quote!(__gne_bounds.apply(__gne_at + #c, #lo, #hi, #n, &__gne_what)?;)
        }
        BoundTarget::Dynamic(j, d) => {
            let (lo, hi) = (
                pick(&lo_name, None, quote!(0)),
                pick(&hi_name, None, quote!(0)),
            );
            let j = j.signed_tokens();
            quote! {
                let __gne_c = ::gne_core::__private::component(#j, #d, &__gne_what)?;
                __gne_bounds.apply(__gne_at + __gne_c, #lo, #hi, #n, &__gne_what)?;
            }
        }
    };
    let body = quote! {
        let __gne_what = || ::std::format!("{}{}", #label, #text);
        let __gne_at: usize = #base;
        #lo_code
        #hi_code
        #apply
    };
    wrap_loops(game, &b.site, body)
}

fn element_code(game: &Game, t: &ElementTemplate) -> TokenStream {
    let key = key_name(game);
    let label = site_label(game, &t.site);
    let k = t.num_vars();
    let m = t.outputs;
    let gathers = t.slots.iter().map(|slot| {
        let base = base_index(game, &t.keys[slot.key]);
        match slot.piece {
            SlotPiece::Whole { dim: 1, .. } => quote!(__gne_vars.push(#base);),
            SlotPiece::Whole { dim, .. } => quote! {
                let __gne_b: usize = #base;
                __gne_vars.extend(__gne_b..__gne_b + #dim);
            },
            SlotPiece::Component(c) => quote! {
                let __gne_b: usize = #base;
                __gne_vars.push(__gne_b + #c);
            },
        }
    });
    let components = t.runtime_components.iter().map(|(_, j, dim)| {
        let j = j.signed_tokens();
        quote!(::gne_core::__private::component(#j, #dim, &__gne_what)?;)
    });
    let distinct = t
        .check_duplicates
        .then(|| quote!(::gne_core::__private::distinct(&__gne_vars, &__gne_what)?;));
    let player = match t.site.group {
        Some(g) => {
            let first = game.groups[g].first_player;
            match &game.groups[g].index {
                Some((i, _)) => quote!(#first + #i),
                None => quote!(#first),
            }
        }
        None => quote!(),
    };
    let kind = match t.kind {
        ElemKind::Cost => quote!(::gne_core::game::ElementKind::Cost { player: #player }),
        ElemKind::Equality => quote!(::gne_core::game::ElementKind::Equality { player: #player }),
        ElemKind::Inequality => {
            quote!(::gne_core::game::ElementKind::Inequality { player: #player })
        }
        ElemKind::Shared => quote!(::gne_core::game::ElementKind::Shared),
    };
    let v = variant_name(game, &t.site);
    let vars = index_vars(game, t);
    let key_value = if vars.is_empty() {
        quote!(#key::#v)
    } else {
        quote!(#key::#v { #(#vars),* })
    };
    let linear_vars = t.linear.as_ref().map_or(0, |l| l.vars);
    let holders = match &t.holders {
        None => quote!(::gne_core::game::Holders::Readers),
        Some(list) => quote!(::gne_core::game::Holders::Players(::std::vec![#(#list),*])),
    };
    let body = quote! {
        let __gne_what = || #label;
        let mut __gne_vars = ::std::vec::Vec::with_capacity(#k);
        #(#gathers)*
        #(#components)*
        #distinct
        __gne_elements.push(::gne_core::game::ElementSpec {
            kind: #kind,
            key: #key_value,
            vars: __gne_vars,
            outputs: #m,
            linear_vars: #linear_vars,
            label: __gne_what(),
            holders: #holders,
        });
    };
    wrap_loops(game, &t.site, body)
}
