//! Making a constant operand the number type that the other operand needs:
//! an `f64` next to a float (`2` -> `2.0`, `k` -> `k as f64`), or a dual
//! number next to a dual (`D::from(c)`). num-dual has no arithmetic between
//! `D` and integers, and Rust none between `f64` and integers, so an integer
//! that the macro knows to be one (a loop variable, the player index, an
//! integer parameter) is converted rather than left to a type error.

use quote::quote_spanned;
use syn::spanned::Spanned;
use syn::{Expr, UnOp};

use super::expr::{Class, Out, paren};

/// Makes an integer constant an `f64`: unsuffixed literals (and arithmetic
/// of them) become float literals (`v * v / 2` divides by `2.0`, `1 / 2`
/// is `1.0 / 2.0`), any other integer `k` becomes `k as f64`. Other values
/// are returned as they are.
pub fn floatify(out: Out) -> Out {
    match out.class {
        Class::IntLit => float_literals(out),
        Class::Int => Out {
            expr: cast_to_f64(out.expr.clone()),
            class: Class::Float,
            ..out
        },
        _ => out,
    }
}

/// Turns unsuffixed integer literals into float literals (`2` -> `2.0`),
/// leaving every other value as it is.
pub fn float_literals(out: Out) -> Out {
    if out.class != Class::IntLit {
        return out;
    }
    match literals_to_float(&out.expr) {
        Some(expr) => Out {
            expr,
            class: Class::Float,
            ..out
        },
        None => out,
    }
}

/// `D::from(c)`, spanned at the constant.
pub fn lift(out: Out) -> Out {
    let out = floatify(out);
    let span = out.expr.span();
    let e = match &out.expr {
        Expr::Paren(p) => &*p.expr,
        e => e,
    };
    Out {
        expr: Expr::Verbatim(quote_spanned!(span=> D::from(#e))),
        class: Class::Dual,
        ..out
    }
}

/// An expression of integer literals with every literal a float, or `None`
/// if it holds anything else.
fn literals_to_float(e: &Expr) -> Option<Expr> {
    match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => {
            let f = syn::LitFloat::new(&format!("{}.0", i.base10_digits()), i.span());
            Some(syn::parse_quote!(#f))
        }
        Expr::Unary(u) => {
            let mut u = u.clone();
            *u.expr = literals_to_float(&u.expr)?;
            Some(Expr::Unary(u))
        }
        Expr::Paren(p) => {
            let mut p = p.clone();
            *p.expr = literals_to_float(&p.expr)?;
            Some(Expr::Paren(p))
        }
        Expr::Binary(b) => {
            let mut b = b.clone();
            *b.left = literals_to_float(&b.left)?;
            *b.right = literals_to_float(&b.right)?;
            Some(Expr::Binary(b))
        }
        _ => None,
    }
}

/// `k as f64`, spanned at `k`. A leading minus moves outside the cast
/// (`-k` -> `-(k as f64)`): `usize` has no negation, `f64` has.
fn cast_to_f64(e: Expr) -> Expr {
    match e {
        Expr::Unary(mut u) if matches!(u.op, UnOp::Neg(_)) => {
            *u.expr = paren(cast_to_f64(*u.expr));
            Expr::Unary(u)
        }
        Expr::Paren(mut p) => {
            *p.expr = cast_to_f64(*p.expr);
            Expr::Paren(p)
        }
        e => {
            let span = e.span();
            let e = paren_unless_atomic(e);
            syn::parse_quote_spanned!(span=> #e as f64)
        }
    }
}

/// `(e)` unless `e` binds tighter than `as` (a cast of `k + 1` is
/// `(k + 1) as f64`).
fn paren_unless_atomic(e: Expr) -> Expr {
    match e {
        Expr::Path(_)
        | Expr::Lit(_)
        | Expr::Call(_)
        | Expr::MethodCall(_)
        | Expr::Index(_)
        | Expr::Field(_)
        | Expr::Paren(_)
        | Expr::Verbatim(_)
        | Expr::Cast(_) => e,
        e => paren(e),
    }
}
