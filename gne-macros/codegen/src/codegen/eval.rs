//! One struct per element template implementing `ElementFn<K, M>` (or
//! `SplitElementFn<N, L, M>` when its last slot enters linearly): it holds
//! the game (for its parameters) and the loop indices, binds the slots of
//! the local vector, and evaluates the user's expression.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::variant_name;
use crate::ir::{ElementTemplate, Game, LinearPart, SlotPiece};

/// `__Elem{Variant}`
pub fn element_struct_name(game: &Game, t: &ElementTemplate) -> syn::Ident {
    format_ident!("__Elem{}", variant_name(game, &t.site))
}

/// The index variables of a template: the player index, then the loops.
pub fn index_vars(game: &Game, t: &ElementTemplate) -> Vec<syn::Ident> {
    let mut vars = Vec::new();
    if let Some(g) = t.site.group
        && let Some((i, _)) = &game.groups[g].index
    {
        vars.push(i.clone());
    }
    vars.extend(t.site.loops.iter().map(|l| l.var.clone()));
    vars
}

pub fn element_structs(game: &Game) -> TokenStream {
    let name = &game.name;
    let items = game.elements.iter().map(|t| {
        let sname = element_struct_name(game, t);
        let vars = index_vars(game, t);
        let k = t.num_vars();
        let m = t.outputs;
        let n = t.nonlinear_vars();
        let bound = t.slots.len() - usize::from(t.linear.is_some());
        let mut offset = 0usize;
        let bindings: Vec<TokenStream> = t.slots[..bound].iter().map(|slot| {
            let b = &slot.binding;
            let code = match slot.piece {
                SlotPiece::Whole { scalar: true, .. } | SlotPiece::Component(_) => {
                    let o = offset;
                    quote!(let #b: D = __gne_v[#o];)
                }
                SlotPiece::Whole { dim, scalar: false } => {
                    let idx = (offset..offset + dim).map(|o| quote!(__gne_v[#o]));
                    quote!(let #b: [D; #dim] = [#(#idx),*];)
                }
            };
            offset += slot.piece.count();
            code
        }).collect();
        let body = &t.body;
        let doc = format!(" `{}`", t.site.source);
        // The same body over `ParamDual`s with parameters exchanged, see
        // `super::parameters`; `n` dual variables (the nonlinear ones).
        let param_eval = super::parameters::param_body(t).map(|param_body| {
            let locals = super::parameters::param_locals(game, t);
            quote! {
                impl #sname<'_> {
                    #[inline]
                    fn eval_param(
                        &self,
                        __gne_v: &[::gne_core::parameter::ParamDual<#n>; #n],
                        __gne_entry: ::gne_core::game::ParameterEntry,
                    ) -> [::gne_core::parameter::ParamDual<#n>; #m] {
                        // As the generic `eval`'s bound would: the methods of dual numbers.
                        use ::gne_core::num_dual::DualNum as _;
                        type D = ::gne_core::parameter::ParamDual<#n>;
                        let __gne_game: &#name = self.__gne_game;
                        #(let #vars: usize = self.#vars;)*
                        #(#bindings)*
                        #locals
                        #param_body
                    }
                }
            }
        });
        let imp = match t.linear {
            None => quote! {
                impl ::gne_core::element::ElementFn<#k, #m> for #sname<'_> {
                    #[inline]
                    fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(&self, __gne_v: &[D; #k]) -> [D; #m] {
                        let __gne_game: &#name = self.__gne_game;
                        #(let #vars: usize = self.#vars;)*
                        #(#bindings)*
                        #body
                    }
                }
            },
            // The last slot enters linearly: dual numbers only over the others.
            Some(LinearPart { vars: l, coefficient }) => {
                let coefficient = if coefficient > 0.0 { quote!(1.0) } else { quote!(-1.0) };
                quote! {
                    impl ::gne_core::element::SplitElementFn<#n, #l, #m> for #sname<'_> {
                        #[inline]
                        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(&self, __gne_v: &[D; #n]) -> [D; #m] {
                            let __gne_game: &#name = self.__gne_game;
                            #(let #vars: usize = self.#vars;)*
                            #(#bindings)*
                            #body
                        }

                        fn linear_coefficients(&self) -> [[f64; #l]; #m] {
                            ::core::array::from_fn(|__gne_c| {
                                ::core::array::from_fn(|__gne_j| if __gne_c == __gne_j { #coefficient } else { 0.0 })
                            })
                        }
                    }
                }
            }
        };
        quote! {
            #[doc = #doc]
            struct #sname<'a> {
                __gne_game: &'a #name,
                #(#vars: usize,)*
            }

            #imp
            #param_eval
        }
    });
    quote!(#(#items)*)
}
