//! Splitting a statement at its top-level comparison operators.
//!
//! Rust (and syn) reject chained comparisons such as `lo <= e <= hi`, so a
//! statement is split at the token level first: every `==`, `<=`, `>=` and
//! `!=` outside brackets separates two sides, and each side is then parsed
//! as an ordinary Rust expression.

use proc_macro2::{Spacing, TokenStream, TokenTree};
use quote::ToTokens;
use syn::Expr;

/// A comparison operator between two sides of a constraint.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum RelKind {
    /// `==`
    Eq,
    /// `<=`
    Le,
    /// `>=`
    Ge,
    /// `!=` (never valid; kept to report it well)
    Ne,
}

/// An operator with its tokens (for spans).
pub struct RelOp {
    /// Which operator.
    pub kind: RelKind,
    /// The operator's two punctuation tokens.
    pub tokens: TokenStream,
}

/// `side op side (op side)*`, as written.
pub struct Relation {
    /// The sides, parsed as Rust expressions (one more than `ops`).
    pub sides: Vec<Expr>,
    /// The operators between the sides.
    pub ops: Vec<RelOp>,
    /// The whole statement, for spans and messages.
    pub tokens: TokenStream,
}

/// Splits `tokens` at top-level comparison operators and parses each side.
pub fn split_relation(tokens: &TokenStream) -> syn::Result<Relation> {
    let trees: Vec<TokenTree> = tokens.clone().into_iter().collect();
    let mut sides_tokens = vec![TokenStream::new()];
    let mut ops = Vec::new();
    let mut i = 0;
    while i < trees.len() {
        if let Some(kind) = operator_at(&trees, i) {
            let mut op_tokens = TokenStream::new();
            op_tokens.extend([trees[i].clone(), trees[i + 1].clone()]);
            ops.push(RelOp {
                kind,
                tokens: op_tokens,
            });
            sides_tokens.push(TokenStream::new());
            i += 2;
        } else {
            sides_tokens
                .last_mut()
                .expect("never empty")
                .extend([trees[i].clone()]);
            i += 1;
        }
    }
    let mut sides = Vec::with_capacity(sides_tokens.len());
    for (n, side) in sides_tokens.into_iter().enumerate() {
        if side.is_empty() {
            let at = if n == 0 {
                &ops[0].tokens
            } else {
                &ops[n - 1].tokens
            };
            let which = if n == 0 { "left of" } else { "right of" };
            return Err(syn::Error::new_spanned(
                at,
                format!("missing expression {which} `{}`", at.to_token_stream()),
            ));
        }
        sides.push(syn::parse2::<Expr>(side)?);
    }
    Ok(Relation {
        sides,
        ops,
        tokens: tokens.clone(),
    })
}

/// `==`, `<=`, `>=` or `!=` starting at `trees[i]`, unless part of a longer
/// operator such as `<<=` or `>>=`. (The second `=` may be joint to a
/// following sign, as in `x==-1.0`.)
fn operator_at(trees: &[TokenTree], i: usize) -> Option<RelKind> {
    let TokenTree::Punct(first) = &trees[i] else {
        return None;
    };
    if first.spacing() != Spacing::Joint {
        return None;
    }
    let TokenTree::Punct(second) = trees.get(i + 1)? else {
        return None;
    };
    if second.as_char() != '=' {
        return None;
    }
    if i > 0
        && let TokenTree::Punct(prev) = &trees[i - 1]
        && prev.spacing() == Spacing::Joint
        && matches!(prev.as_char(), '<' | '>' | '=' | '!')
    {
        return None;
    }
    match first.as_char() {
        '=' => Some(RelKind::Eq),
        '<' => Some(RelKind::Le),
        '>' => Some(RelKind::Ge),
        '!' => Some(RelKind::Ne),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn splits_chains_and_keeps_brackets_whole() {
        let r = split_relation(&quote!(-2.1 <= u[k][0] <= f(a <= b))).unwrap();
        assert_eq!(r.sides.len(), 3);
        assert_eq!(
            r.ops.iter().map(|o| o.kind).collect::<Vec<_>>(),
            [RelKind::Le, RelKind::Le]
        );
        let r = split_relation(&quote!(x == x0[0] + v * dt)).unwrap();
        assert_eq!(r.ops[0].kind, RelKind::Eq);
        assert_eq!(r.sides[1].to_token_stream().to_string(), "x0 [0] + v * dt");
        let r = split_relation(&quote!(a >= b)).unwrap();
        assert_eq!(r.ops[0].kind, RelKind::Ge);
        let r = split_relation(&quote!(a + b)).unwrap();
        assert!(r.ops.is_empty());
    }

    #[test]
    fn missing_sides_are_errors() {
        let e = split_relation(&quote!(<= x)).err().unwrap();
        assert!(e.to_string().contains("missing expression left of"));
        assert!(split_relation(&quote!(x <=)).is_err());
    }
}
