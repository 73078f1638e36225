//! Runtime helpers of the generated code: index arithmetic with checks,
//! bound bookkeeping, and reading and writing primal vectors.

use proc_macro2::TokenStream;
use quote::quote;

use crate::ir::{BoundTarget, Game};

/// What of the helpers a game uses.
struct Uses {
    staged_refs: bool,
    runtime_components: bool,
    duplicates: bool,
    staged_vector: bool,
    staged_scalar: bool,
    vector: bool,
}

fn uses(game: &Game) -> Uses {
    let vars = || game.groups.iter().flat_map(|g| &g.vars);
    Uses {
        staged_refs: game
            .elements
            .iter()
            .flat_map(|t| &t.keys)
            .chain(game.bounds.iter().map(|b| &b.key))
            .any(|k| k.stage.is_some()),
        runtime_components: game
            .elements
            .iter()
            .any(|t| !t.runtime_components.is_empty())
            || game
                .bounds
                .iter()
                .any(|b| matches!(b.target, BoundTarget::Dynamic(..))),
        duplicates: game.elements.iter().any(|t| t.check_duplicates),
        staged_vector: vars().any(|v| v.stages.is_some() && v.vector),
        staged_scalar: vars().any(|v| v.stages.is_some() && !v.vector),
        vector: vars().any(|v| v.vector),
    }
}

pub fn helpers(game: &Game) -> TokenStream {
    let u = uses(game);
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
    let always_a = quote! {
        /// Where each simple bound comes from: (statement, parameters it reads).
        const __GNE_BOUND_SOURCES: [(&str, &str); #nsources] = [#(#sources),*];

                /// The next block of `dim` components per stage over `first..end`,
        /// starting at `*offset`: `(offset, first, end)`.
        fn __gne_block(
            offset: &mut usize,
            first: usize,
            end: usize,
            dim: usize,
        ) -> ::core::result::Result<(usize, usize, usize), ::gne_core::game::GameError> {
            let start = *offset;
            *offset = (end - first)
                .checked_mul(dim)
                .and_then(|len| start.checked_add(len))
                .ok_or_else(|| ::gne_core::game::GameError::Structure(
                    ::std::string::String::from("the number of variables overflows usize")))?;
            ::core::result::Result::Ok((start, first, end))
        }

    };
    let stage_base = (u.staged_refs).then(|| quote! {
        /// Index in `x` of the first component of `stage` of a block
        /// `(offset, first stage, end stage)`.
        fn __gne_stage_base(
            block: (usize, usize, usize),
            stage: isize,
            dim: usize,
            what: &dyn Fn() -> ::std::string::String,
        ) -> ::core::result::Result<usize, ::gne_core::game::GameError> {
            let (offset, first, end) = block;
            if stage < first as isize || stage >= end as isize {
                return ::core::result::Result::Err(::gne_core::game::GameError::Structure(::std::format!(
                    "{}: stage {} is outside the stages {}..{} of the variable; \
                     check the loop ranges against the variable's stages",
                    what(), stage, first, end
                )));
            }
            ::core::result::Result::Ok(offset + (stage as usize - first) * dim)
        }

    });
    let component = (u.runtime_components).then(|| quote! {
        /// A component index known only at runtime, checked against `dim`.
        fn __gne_component(
            j: isize,
            dim: usize,
            what: &dyn Fn() -> ::std::string::String,
        ) -> ::core::result::Result<usize, ::gne_core::game::GameError> {
            if j < 0 || j >= dim as isize {
                return ::core::result::Result::Err(::gne_core::game::GameError::Structure(::std::format!(
                    "{}: component {} is out of range 0..{}", what(), j, dim
                )));
            }
            ::core::result::Result::Ok(j as usize)
        }

    });
    let distinct = (u.duplicates).then(|| quote! {
        /// An element must not read a variable twice.
        fn __gne_distinct(
            vars: &[usize],
            what: &dyn Fn() -> ::std::string::String,
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            for (n, v) in vars.iter().enumerate() {
                if vars[..n].contains(v) {
                    return ::core::result::Result::Err(::gne_core::game::GameError::Structure(::std::format!(
                        "{}: reads variable {} twice (two references name the same stage for these \
                         parameters); write the term so that its references never coincide",
                        what(), v
                    )));
                }
            }
            ::core::result::Result::Ok(())
        }

    });
    let bounds = quote! {
        /// Box bounds being collected, with the statement that set each one.
        struct __GneBounds {
            lower: ::std::vec::Vec<f64>,
            upper: ::std::vec::Vec<f64>,
            lower_from: ::std::vec::Vec<usize>,
            upper_from: ::std::vec::Vec<usize>,
        }

        impl __GneBounds {
            fn new(n: usize) -> Self {
                __GneBounds {
                    lower: ::std::vec![f64::NEG_INFINITY; n],
                    upper: ::std::vec![f64::INFINITY; n],
                    lower_from: ::std::vec![usize::MAX; n],
                    upper_from: ::std::vec![usize::MAX; n],
                }
            }

            fn error(source: usize, other: usize, reason: ::std::string::String) -> ::gne_core::game::GameError {
                let params = [source, other]
                    .iter()
                    .filter_map(|s| __GNE_BOUND_SOURCES.get(*s))
                    .map(|s| s.1)
                    .find(|p| !p.is_empty());
                match params {
                    ::core::option::Option::Some(name) => ::gne_core::game::GameError::InvalidParameter {
                        name: name.to_string(),
                        reason,
                    },
                    ::core::option::Option::None => ::gne_core::game::GameError::Structure(reason),
                }
            }

            /// Intersects the bounds of `index` with `[lower, upper]`.
            fn apply(
                &mut self,
                index: usize,
                lower: ::core::option::Option<f64>,
                upper: ::core::option::Option<f64>,
                source: usize,
                what: &dyn Fn() -> ::std::string::String,
            ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
                if let ::core::option::Option::Some(lo) = lower {
                    if lo.is_nan() || lo == f64::INFINITY {
                        return ::core::result::Result::Err(Self::error(source, usize::MAX, ::std::format!(
                            "{}: the lower bound is {}; give a finite number (or -inf for none)", what(), lo
                        )));
                    }
                    if lo > self.lower[index] {
                        self.lower[index] = lo;
                        self.lower_from[index] = source;
                    }
                }
                if let ::core::option::Option::Some(hi) = upper {
                    if hi.is_nan() || hi == f64::NEG_INFINITY {
                        return ::core::result::Result::Err(Self::error(source, usize::MAX, ::std::format!(
                            "{}: the upper bound is {}; give a finite number (or inf for none)", what(), hi
                        )));
                    }
                    if hi < self.upper[index] {
                        self.upper[index] = hi;
                        self.upper_from[index] = source;
                    }
                }
                if self.lower[index] > self.upper[index] {
                    let other = if self.lower_from[index] == source { self.upper_from[index] } else { self.lower_from[index] };
                    let other_text = __GNE_BOUND_SOURCES.get(other).map_or("", |s| s.0);
                    let note = if other != source && !other_text.is_empty() {
                        ::std::format!(" (the other bound comes from {})", other_text)
                    } else {
                        ::std::string::String::new()
                    };
                    return ::core::result::Result::Err(Self::error(source, other, ::std::format!(
                        "{}: the lower bound {} is above the upper bound {}{}",
                        what(), self.lower[index], self.upper[index], note
                    )));
                }
                ::core::result::Result::Ok(())
            }
        }

    };
    let read_vector = (u.vector).then(|| {
        quote! {
            fn __gne_read_vector<const N: usize>(x: &[f64], at: usize) -> [f64; N] {
                ::core::array::from_fn(|j| x[at + j])
            }

        }
    });
    let read_staged = (u.staged_vector).then(|| quote! {
        fn __gne_read_staged<const N: usize>(x: &[f64], block: (usize, usize, usize)) -> ::std::vec::Vec<[f64; N]> {
            (0..block.2 - block.1).map(|n| __gne_read_vector::<N>(x, block.0 + n * N)).collect()
        }

    });
    let read_staged_scalar = (u.staged_scalar).then(|| quote! {
        fn __gne_read_staged_scalar(x: &[f64], block: (usize, usize, usize)) -> ::std::vec::Vec<f64> {
            x[block.0..block.0 + (block.2 - block.1)].to_vec()
        }

    });
    let write_staged = (u.staged_vector || u.staged_scalar).then(|| quote! {
        fn __gne_write_staged<const N: usize>(
            out: &mut [f64],
            block: (usize, usize, usize),
            values: &[[f64; N]],
            what: &str,
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            if values.len() != block.2 - block.1 {
                return ::core::result::Result::Err(::gne_core::game::GameError::Structure(::std::format!(
                    "{} has {} stages, the game expects {} (stages {}..{})",
                    what, values.len(), block.2 - block.1, block.1, block.2
                )));
            }
            for (n, v) in values.iter().enumerate() {
                out[block.0 + n * N..block.0 + (n + 1) * N].copy_from_slice(v);
            }
            ::core::result::Result::Ok(())
        }

    });
    let write_staged_scalar = (u.staged_scalar).then(|| quote! {
        fn __gne_write_staged_scalar(
            out: &mut [f64],
            block: (usize, usize, usize),
            values: &[f64],
            what: &str,
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            __gne_write_staged::<1>(out, block, &values.iter().map(|v| [*v]).collect::<::std::vec::Vec<_>>(), what)
        }
    });
    quote! {
        #always_a
        #stage_base
        #component
        #distinct
        #bounds
        #read_vector
        #read_staged
        #read_staged_scalar
        #write_staged
        #write_staged_scalar
    }
}
