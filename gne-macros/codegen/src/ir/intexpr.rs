//! Integer expressions: stage and component indices, loop and stage
//! ranges, player indices. They may read loop variables, the player index,
//! parameters and literals, never decision variables.

use proc_macro2::TokenStream;
use quote::{ToTokens, quote, quote_spanned};
use syn::spanned::Spanned;
use syn::{BinOp, Expr, UnOp};

use super::ValueKind;
use super::affine::Affine;
use super::scope::{Resolved, Scope, source_text};
use crate::diag::Errors;

/// An analysed integer expression.
#[derive(Clone)]
pub struct IntExpr {
    /// The expression as written (for compile-time evaluation and spans).
    pub expr: Expr,
    /// A `usize` expression with parameters read from the game.
    pub tokens: TokenStream,
    /// The same computed in `isize` (so that `k - 1` at `k = 0` is an error,
    /// not an overflow), when every leaf is an integer.
    pub signed: Option<TokenStream>,
    /// The affine form, when it is one.
    pub affine: Option<Affine>,
    /// As written.
    pub text: String,
    /// Parameters it reads.
    pub params: Vec<String>,
}

impl IntExpr {
    /// An `isize` expression for runtime range checks.
    pub fn signed_tokens(&self) -> TokenStream {
        match &self.signed {
            Some(t) => t.clone(),
            None => {
                let t = &self.tokens;
                quote!(((#t) as isize))
            }
        }
    }
}

struct Node {
    tokens: TokenStream,
    signed: Option<TokenStream>,
    affine: Option<Affine>,
}

impl Scope<'_, '_> {
    /// Analyses an integer expression; reports errors and returns `None` if
    /// it is not a valid index.
    pub fn int_expr(&self, e: &Expr, errors: &mut Errors) -> Option<IntExpr> {
        let before = errors.count();
        let mut params = Vec::new();
        let node = self.int_node(e, errors, &mut params);
        if errors.count() > before {
            return None;
        }
        let node = node?;
        params.sort();
        params.dedup();
        Some(IntExpr {
            expr: e.clone(),
            tokens: node.tokens,
            signed: node.signed,
            affine: node.affine,
            text: source_text(&e.to_token_stream()),
            params,
        })
    }

    fn int_node(&self, e: &Expr, errors: &mut Errors, params: &mut Vec<String>) -> Option<Node> {
        match e {
            Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Int(i),
                ..
            }) => {
                let Ok(v) = i.base10_parse::<i64>() else {
                    errors.at(i, "integer literal too large for an index");
                    return None;
                };
                let unsuffixed = syn::LitInt::new(&v.to_string(), i.span());
                Some(Node {
                    tokens: i.to_token_stream(),
                    signed: Some(unsuffixed.to_token_stream()),
                    affine: Some(Affine::constant(v)),
                })
            }
            Expr::Lit(lit) => {
                errors.at(lit, "an index must be an integer");
                None
            }
            Expr::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
                let id = p.path.get_ident().expect("checked");
                match self.resolve(id) {
                    Resolved::Loop | Resolved::Index => Some(Node {
                        tokens: id.to_token_stream(),
                        signed: Some(quote_spanned!(id.span()=> (#id as isize))),
                        affine: Some(Affine::symbol(&id.to_string())),
                    }),
                    Resolved::Param(param) => {
                        params.push(id.to_string());
                        self.names.shape_params.borrow_mut().insert(id.to_string());
                        let tokens = quote_spanned!(id.span()=> __gne_game.#id);
                        match &param.kind {
                            ValueKind::Int => Some(Node {
                                signed: Some(quote_spanned!(id.span()=> (__gne_game.#id as isize))),
                                affine: Some(Affine::symbol(&id.to_string())),
                                tokens,
                            }),
                            ValueKind::Float => {
                                errors.at(
                                    id,
                                    format!(
                                        "`{id}` is a floating-point parameter; indices and ranges \
                                         need integers (usize parameters, loop variables, literals)"
                                    ),
                                );
                                None
                            }
                            _ => Some(Node {
                                tokens,
                                signed: None,
                                affine: None,
                            }),
                        }
                    }
                    Resolved::OwnVar(_) => {
                        errors.at(
                            id,
                            format!(
                                "`{id}` is a decision variable; an index or a range must not \
                                 depend on decision variables"
                            ),
                        );
                        None
                    }
                    Resolved::Player(_) => {
                        errors.at(id, format!("`{id}` is a player, not an integer"));
                        None
                    }
                    Resolved::Unknown => {
                        errors.at(id, self.unknown_name_message(id));
                        None
                    }
                    Resolved::Unchecked => Some(Node {
                        tokens: id.to_token_stream(),
                        signed: None,
                        affine: None,
                    }),
                }
            }
            Expr::Paren(p) => {
                let inner = self.int_node(&p.expr, errors, params)?;
                let t = &inner.tokens;
                Some(Node {
                    tokens: quote!((#t)),
                    signed: inner.signed.map(|s| quote!((#s))),
                    affine: inner.affine,
                })
            }
            Expr::Group(g) => self.int_node(&g.expr, errors, params),
            Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => {
                let inner = self.int_node(&u.expr, errors, params)?;
                let op = &u.op;
                let t = &inner.tokens;
                Some(Node {
                    tokens: quote!(#op #t),
                    signed: inner.signed.map(|s| quote!(#op #s)),
                    affine: inner.affine.and_then(|a| a.scale(-1)),
                })
            }
            Expr::Binary(b)
                if matches!(
                    b.op,
                    BinOp::Add(_) | BinOp::Sub(_) | BinOp::Mul(_) | BinOp::Div(_) | BinOp::Rem(_)
                ) =>
            {
                let l = self.int_node(&b.left, errors, params);
                let r = self.int_node(&b.right, errors, params);
                let (l, r) = (l?, r?);
                let op = &b.op;
                let affine = match (&b.op, &l.affine, &r.affine) {
                    (BinOp::Add(_), Some(a), Some(c)) => a.add(c),
                    (BinOp::Sub(_), Some(a), Some(c)) => a.sub(c),
                    (BinOp::Mul(_), Some(a), Some(c)) => match (a.as_constant(), c.as_constant()) {
                        (Some(f), _) => c.scale(f),
                        (_, Some(f)) => a.scale(f),
                        _ => None,
                    },
                    _ => None,
                };
                let (lt, rt) = (&l.tokens, &r.tokens);
                Some(Node {
                    tokens: quote!(#lt #op #rt),
                    signed: match (l.signed, r.signed) {
                        (Some(a), Some(c)) => Some(quote!(#a #op #c)),
                        _ => None,
                    },
                    affine,
                })
            }
            Expr::Index(ix) => {
                // A parameter array of integers, e.g. `n[i]`.
                let base = self.int_node(&ix.expr, errors, params);
                let index = self.int_node(&ix.index, errors, params);
                let (base, index) = (base?, index?);
                let (b, i) = (&base.tokens, &index.tokens);
                Some(Node {
                    tokens: quote!(#b[#i]),
                    signed: None,
                    affine: None,
                })
            }
            Expr::Field(f) => {
                if let Expr::Path(p) = &*f.base
                    && let Some(id) = p.path.get_ident()
                    && let Resolved::Player(_) = self.resolve(id)
                {
                    errors.at(
                        e,
                        "an index or a range must not depend on decision variables",
                    );
                    return None;
                }
                let base = self.int_node(&f.base, errors, params)?;
                let (b, m) = (&base.tokens, &f.member);
                Some(Node {
                    tokens: quote!(#b.#m),
                    signed: None,
                    affine: None,
                })
            }
            Expr::MethodCall(m) => {
                let recv = self.int_node(&m.receiver, errors, params);
                let mut args = Vec::new();
                for a in &m.args {
                    args.push(self.int_node(a, errors, params));
                }
                let recv = recv?;
                let args: Option<Vec<Node>> = args.into_iter().collect();
                let args: Vec<TokenStream> = args?.into_iter().map(|n| n.tokens).collect();
                let (r, name, tf) = (&recv.tokens, &m.method, &m.turbofish);
                Some(Node {
                    tokens: quote!(#r.#name #tf (#(#args),*)),
                    signed: None,
                    affine: None,
                })
            }
            Expr::Call(c) => {
                let mut args = Vec::new();
                for a in &c.args {
                    args.push(self.int_node(a, errors, params));
                }
                let args: Option<Vec<Node>> = args.into_iter().collect();
                let args: Vec<TokenStream> = args?.into_iter().map(|n| n.tokens).collect();
                let f = &c.func;
                Some(Node {
                    tokens: quote!(#f(#(#args),*)),
                    signed: None,
                    affine: None,
                })
            }
            Expr::Cast(c) => {
                let inner = self.int_node(&c.expr, errors, params)?;
                let (t, ty) = (&inner.tokens, &c.ty);
                Some(Node {
                    tokens: quote!(#t as #ty),
                    signed: None,
                    affine: None,
                })
            }
            Expr::Path(p) => Some(Node {
                tokens: p.to_token_stream(),
                signed: None,
                affine: None,
            }),
            other => {
                errors.at_span(
                    other.span(),
                    "unsupported index expression: use integer literals, loop variables, \
                     the player index, usize parameters and `+ - * / %`",
                );
                None
            }
        }
    }

    /// The message for a lowercase name that nothing declares.
    pub fn unknown_name_message(&self, id: &syn::Ident) -> String {
        let name = id.to_string();
        let owners = self.players_with_var(&name);
        match (self.own_group(), owners.is_empty()) {
            (None, false) => {
                let all: Vec<String> = owners.iter().map(|o| format!("`{o}.{name}`")).collect();
                format!(
                    "`{name}` needs a player in `shared`: write {}",
                    all.join(" or ")
                )
            }
            (Some(g), false) => format!(
                "player `{}` has no variable `{name}` (it is a variable of `{}`: write `{}.{name}`)",
                g.name, owners[0], owners[0]
            ),
            (Some(g), true) => format!(
                "unknown name `{name}`: not a variable of `{}`, a parameter or a loop variable",
                g.name
            ),
            (None, true) => {
                format!("unknown name `{name}`: not a parameter or a loop variable")
            }
        }
    }
}
