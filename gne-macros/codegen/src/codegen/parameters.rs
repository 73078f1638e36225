//! Derivatives in the game's parameters (`gne_core::parameter`): each
//! element's expression once more with the differentiable parameters it
//! reads (`f64`, `[f64; n]`, `[[f64; n]; m]`) as dual numbers
//! (`eval_param`), and the `Game` methods that list, read, set and
//! differentiate in them.
//!
//! The exchanged expression is the element's own body with
//! `__gne_game.p` replaced by a local `__gne_p_p` for the parameters it
//! reads in arithmetic: a `ParamScalar` takes the place of the `f64`
//! everywhere the body can hold one, so nothing else about the body
//! changes. Parameters read inside calls or casts are left as they are,
//! and differentiating in them reports `ParameterRead::Opaque`.

use proc_macro2::{TokenStream, TokenTree};
use quote::quote;

use crate::ir::{DiffParam, ElementTemplate, Game, Param};

/// The differentiable parameters, in declaration order (their field index).
pub fn diff_params(game: &Game) -> Vec<&Param> {
    game.params.iter().filter(|p| p.diff.is_some()).collect()
}

/// `let __gne_p_<name> = ..;` for each parameter `t` reads in arithmetic:
/// its value as `ParamScalar`s over the element's `n` dual variables,
/// seeded where `__gne_entry` names it (only what the element reads is
/// built).
pub fn param_locals(game: &Game, t: &ElementTemplate) -> TokenStream {
    let n = t.nonlinear_vars();
    let locals = diff_params(game)
        .into_iter()
        .enumerate()
        .filter(|(_, p)| t.param_use.reads.iter().any(|r| p.name == r))
        .map(|(f, p)| {
            let (id, local) = (&p.name, local_name(&p.name));
            let read = match p.diff.as_ref().expect("differentiable") {
                DiffParam::Scalar => quote!(scalar::<#n>(__gne_game.#id, #f, __gne_entry)),
                DiffParam::Array => quote!(array::<#n, _>(&__gne_game.#id, #f, __gne_entry)),
                DiffParam::Matrix => quote!(matrix::<#n, _, _>(&__gne_game.#id, #f, __gne_entry)),
            };
            quote!(let #local = ::gne_core::parameter::#read;)
        });
    quote!(#(#locals)*)
}

/// The local that holds parameter `name` in `eval_param`.
fn local_name(name: &proc_macro2::Ident) -> proc_macro2::Ident {
    // `r#type` would make an invalid identifier.
    let name = syn::ext::IdentExt::unraw(name);
    proc_macro2::Ident::new(&format!("__gne_p_{name}"), name.span())
}

/// The body of `t` with the parameters it reads in arithmetic read from
/// the locals of [`param_locals`]; `None` if it reads none.
pub fn param_body(t: &ElementTemplate) -> Option<TokenStream> {
    if t.param_use.reads.is_empty() {
        return None;
    }
    Some(exchange(t.body.clone(), &t.param_use.reads))
}

/// `__gne_game . p` to `__gne_p_p` for `p` in `reads`, in nested groups too.
fn exchange(tokens: TokenStream, reads: &[String]) -> TokenStream {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let mut out = Vec::with_capacity(trees.len());
    let mut i = 0;
    while i < trees.len() {
        match &trees[i] {
            TokenTree::Group(g) => {
                let mut group = proc_macro2::Group::new(g.delimiter(), exchange(g.stream(), reads));
                group.set_span(g.span());
                out.push(TokenTree::Group(group));
            }
            TokenTree::Ident(id)
                if id == "__gne_game"
                    && matches!(trees.get(i + 1), Some(TokenTree::Punct(p)) if p.as_char() == '.') =>
            {
                match trees.get(i + 2) {
                    Some(TokenTree::Ident(f)) if reads.iter().any(|r| f == r) => {
                        let mut local = local_name(f);
                        local.set_span(f.span());
                        out.push(TokenTree::Ident(local));
                        i += 3;
                        continue;
                    }
                    _ => out.push(trees[i].clone()),
                }
            }
            t => out.push(t.clone()),
        }
        i += 1;
    }
    out.into_iter().collect()
}

/// The field indices of the parameters named in `names`.
fn fields(game: &Game, names: &[String]) -> Vec<usize> {
    diff_params(game)
        .iter()
        .enumerate()
        .filter(|(_, p)| names.iter().any(|n| p.name == n))
        .map(|(f, _)| f)
        .collect()
}

/// The arm body of `eval_element_parameter` for template `t`, whose
/// element struct is built by `construct`.
pub fn parameter_arm(game: &Game, t: &ElementTemplate, construct: TokenStream) -> TokenStream {
    let opaque = fields(game, &t.param_use.opaque);
    let reads = fields(game, &t.param_use.reads);
    let (n, m) = (t.nonlinear_vars(), t.outputs);
    let evaluate = (!reads.is_empty()).then(|| {
        quote! {
            if [#(#reads),*].contains(&entry.field) {
                let __gne_e = #construct;
                ::gne_core::parameter::evaluate_parameter::<#n, #m>(
                    &x_local[..#n],
                    x_local.len(),
                    |__gne_v| __gne_e.eval_param(__gne_v, entry),
                    out,
                )?;
                return ::core::result::Result::Ok(::gne_core::game::ParameterRead::Read);
            }
        }
    });
    let opaque = (!opaque.is_empty()).then(|| {
        quote! {
            if [#(#opaque),*].contains(&entry.field) {
                return ::core::result::Result::Ok(::gne_core::game::ParameterRead::Opaque);
            }
        }
    });
    quote! {{
        #opaque
        #evaluate
        ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
    }}
}

/// `parameters`, `parameter_value` and `set_parameter_value` of `impl Game`
/// (nothing for a game without differentiable parameters: the defaults).
pub fn parameter_methods(game: &Game) -> TokenStream {
    let params = diff_params(game);
    if params.is_empty() {
        return quote!();
    }
    let weighted = |p: &Param| {
        game.elements
            .iter()
            .filter_map(|t| t.soft.as_ref())
            .any(|s| s.params.iter().any(|n| p.name == n))
    };
    let bounded = |p: &Param| {
        game.bounds
            .iter()
            .any(|b| b.params.iter().any(|n| p.name == n))
    };
    let infos = params.iter().map(|p| {
        let (id, penalty, in_bounds) = (&p.name, weighted(p), bounded(p));
        let text = syn::ext::IdentExt::unraw(&p.name).to_string();
        let len = match p.diff.as_ref().expect("differentiable") {
            DiffParam::Scalar => quote!(1),
            DiffParam::Array | DiffParam::Matrix => {
                let entries = flattened(quote!(self.#id), p, false);
                quote!(#entries.len())
            }
        };
        quote! {
            ::gne_core::game::ParameterInfo {
                name: #text, len: #len, penalty_weight: #penalty, in_bounds: #in_bounds,
            }
        }
    });
    let gets = params.iter().enumerate().map(|(f, p)| {
        let id = &p.name;
        match p.diff.as_ref().expect("differentiable") {
            DiffParam::Scalar => {
                quote!(#f if entry.index == 0 => ::core::option::Option::Some(self.#id),)
            }
            DiffParam::Array | DiffParam::Matrix => {
                let entries = flattened(quote!(self.#id), p, false);
                quote!(#f => #entries.get(entry.index).copied(),)
            }
        }
    });
    let sets = params.iter().enumerate().map(|(f, p)| {
        let id = &p.name;
        match p.diff.as_ref().expect("differentiable") {
            DiffParam::Scalar => quote!(#f if entry.index == 0 => { self.#id = value; true }),
            DiffParam::Array | DiffParam::Matrix => {
                let entries = flattened(quote!(self.#id), p, true);
                quote! {
                #f => match #entries.get_mut(entry.index) {
                    ::core::option::Option::Some(__gne_x) => { *__gne_x = value; true }
                    ::core::option::Option::None => false,
                },
                }
            }
        }
    });
    quote! {
        fn parameters(&self) -> ::std::vec::Vec<::gne_core::game::ParameterInfo> {
            ::std::vec::Vec::from([#(#infos),*])
        }

        fn parameter_value(&self, entry: ::gne_core::game::ParameterEntry) -> ::core::option::Option<f64> {
            match entry.field {
                #(#gets)*
                _ => ::core::option::Option::None,
            }
        }

        fn set_parameter_value(&mut self, entry: ::gne_core::game::ParameterEntry, value: f64) -> bool {
            match entry.field {
                #(#sets)*
                _ => false,
            }
        }
    }
}

/// The entries of an array or array-of-arrays parameter `place` as one
/// slice, row by row (`ParameterEntry::index` numbers them so).
fn flattened(place: TokenStream, p: &Param, mutable: bool) -> TokenStream {
    match (p.diff.as_ref(), mutable) {
        (Some(DiffParam::Matrix), false) => quote!(#place.as_flattened()),
        (Some(DiffParam::Matrix), true) => quote!(#place.as_flattened_mut()),
        _ => place,
    }
}
