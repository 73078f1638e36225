//! Value expressions of costs and constraints: references to decision
//! variables become slot markers, parameters are read from the game, and
//! arithmetic between a dual number and an `f64` is written so that it
//! compiles with num-dual (which has `D op f64`, not `f64 op D`).
//!
//! The rule, per binary operator:
//! - dual op anything: as written (`x * dt`, with an integer literal made a
//!   float: `v * v / 2` becomes `v * v / 2.0`);
//! - constant + dual and constant * dual: the operands swap (`2.0 * x`
//!   becomes `x * 2.0`, exact in floating point);
//! - constant - dual, constant / dual: the constant is lifted,
//!   `D::from(c) - x`;
//! - constant op constant: plain `f64` arithmetic.
//!
//! A known integer (loop variable, player index, integer parameter) next to
//! a float or a dual is made an `f64` first (`k * x` is `x * (k as f64)`),
//! see [`super::convert`].
//!
//! Function and method calls are left alone: their arguments are passed as
//! written, and a call with a dual argument is taken to return a dual.

use proc_macro2::{Span, TokenStream};
use quote::{ToTokens, quote, quote_spanned};
use syn::spanned::Spanned;
use syn::visit_mut::VisitMut;
use syn::{BinOp, Expr, UnOp};

use super::convert::{float_literals, floatify, lift};
use super::scope::{Resolved, Scope, source_text};
use super::uses::{UsePiece, UseTable};
use super::{PlayerRef, PlayerValues, RefKey, ValueKind};
use crate::diag::Errors;

/// What kind of number an expression is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Class {
    /// Depends on decision variables: the dual-number type `D`.
    Dual,
    /// A floating-point constant.
    Float,
    /// An integer (loop variable, integer parameter).
    Int,
    /// An unsuffixed integer literal (becomes a float next to a float).
    IntLit,
    /// Something else (a user type, a call on constants).
    Other,
}

/// The shape of a value.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Shape {
    /// A number.
    Scalar,
    /// An array of `n` numbers.
    Vector(usize),
    /// Not known (a call's result, a user type).
    Unknown,
}

/// An analysed expression.
#[derive(Clone)]
pub struct Out {
    /// The rewritten expression.
    pub expr: Expr,
    /// Its number kind.
    pub class: Class,
    /// Its shape.
    pub shape: Shape,
    /// The use marker, if the expression is exactly one reference.
    pub bare: Option<syn::Ident>,
    /// What is known of a parameter-derived value's type.
    pub kind: Option<ValueKind>,
    /// An error was reported inside: no further checks.
    pub poisoned: bool,
}

impl Out {
    fn new(expr: Expr, class: Class, shape: Shape) -> Out {
        Out {
            expr,
            class,
            shape,
            bare: None,
            kind: None,
            poisoned: false,
        }
    }

    fn poisoned(expr: &Expr) -> Out {
        Out {
            poisoned: true,
            ..Out::new(expr.clone(), Class::Other, Shape::Unknown)
        }
    }

    /// Whether it can be an operand without parentheses.
    pub fn is_atomic(&self) -> bool {
        matches!(
            self.expr,
            Expr::Path(_)
                | Expr::Lit(_)
                | Expr::Call(_)
                | Expr::MethodCall(_)
                | Expr::Index(_)
                | Expr::Field(_)
                | Expr::Paren(_)
                | Expr::Verbatim(_)
                | Expr::Array(_)
                | Expr::Repeat(_)
        )
    }

    /// The expression wrapped in parentheses unless atomic.
    pub fn operand(self) -> Out {
        if self.is_atomic() {
            return self;
        }
        let expr = paren(self.expr.clone());
        Out { expr, ..self }
    }

    /// Tokens of the expression.
    pub fn tokens(&self) -> TokenStream {
        self.expr.to_token_stream()
    }
}

fn verbatim(tokens: TokenStream) -> Expr {
    Expr::Verbatim(tokens)
}

/// `(e)` with the parentheses at `e`'s span (so that errors inside point at
/// the user's tokens, not at the macro call).
pub fn paren(e: Expr) -> Expr {
    let span = e.span();
    Expr::Paren(syn::ExprParen {
        attrs: Vec::new(),
        paren_token: syn::token::Paren(span),
        expr: Box::new(e),
    })
}

/// Combines two scalar operands with the dual/f64 rule of the module docs.
pub fn arith(l: Out, op: BinOp, r: Out) -> Out {
    let binary = |l: Out, op: BinOp, r: Out, class: Class| {
        let expr = Expr::Binary(syn::ExprBinary {
            attrs: Vec::new(),
            left: Box::new(l.expr),
            op,
            right: Box::new(r.expr),
        });
        Out::new(expr, class, Shape::Scalar)
    };
    match (l.class, r.class) {
        (Class::Dual, Class::Dual) => binary(l, op, r, Class::Dual),
        (Class::Dual, _) => binary(l, op, floatify(r).operand(), Class::Dual),
        (_, Class::Dual) => match op {
            BinOp::Add(_) | BinOp::Mul(_) => binary(r, op, floatify(l).operand(), Class::Dual),
            _ => binary(lift(l), op, r, Class::Dual),
        },
        (a, b) => {
            let (l, r) = match (a, b) {
                (Class::IntLit | Class::Int, Class::Float) => (floatify(l), r),
                (Class::Float, Class::IntLit | Class::Int) => (l, floatify(r)),
                _ => (l, r),
            };
            let class = match (l.class, r.class) {
                (Class::Float, _) | (_, Class::Float) => Class::Float,
                // Literal arithmetic stays literal: `1 / 2` next to a float is `1.0 / 2.0`.
                (Class::IntLit, Class::IntLit) => Class::IntLit,
                (Class::Int | Class::IntLit, Class::Int | Class::IntLit) => Class::Int,
                _ => Class::Other,
            };
            binary(l, op, r, class)
        }
    }
}

/// Analyses the expressions of one statement.
pub struct Analyzer<'a, 's, 'g> {
    /// The names in scope.
    pub scope: &'a Scope<'s, 'g>,
    /// Errors found.
    pub errors: &'a mut Errors,
    /// The references read so far.
    pub uses: UseTable,
    /// `false` where only constants are allowed (bounds of a declaration).
    pub refs_allowed: bool,
    /// Parameters read by value expressions so far (for bound messages).
    pub params: Vec<String>,
    /// Differentiable parameters read where their derivative can be
    /// followed (see [`super::ParamUse`]).
    pub diff_reads: Vec<String>,
    /// Differentiable parameters read inside calls, casts and the like.
    pub opaque_reads: Vec<String>,
    /// A `%` on the element's variables or on a differentiable parameter:
    /// the parameter variant's hyper-dual numbers (num-dual's) have no
    /// remainder, so the element cannot be differentiated in a parameter.
    pub remainder: bool,
}

/// The methods of `f64` that `gne_core::parameter::ParamScalar` has too
/// (its `METHODS`): a parameter may be their receiver in a differentiated
/// element. The two lists are one list: `tests/tests/sensitivities.rs`
/// checks that they agree.
pub const PARAM_METHODS: &[&str] = &[
    "sqrt", "cbrt", "exp", "exp2", "ln", "log2", "log10", "sin", "cos", "tan", "asin", "acos",
    "atan", "sinh", "cosh", "tanh", "recip", "powi", "powf", "abs",
];

impl<'a, 's, 'g> Analyzer<'a, 's, 'g> {
    /// An analyzer for a statement in `scope`.
    pub fn new(scope: &'a Scope<'s, 'g>, errors: &'a mut Errors, refs_allowed: bool) -> Self {
        Analyzer {
            scope,
            errors,
            uses: UseTable::default(),
            refs_allowed,
            params: Vec::new(),
            diff_reads: Vec::new(),
            opaque_reads: Vec::new(),
            remainder: false,
        }
    }

    /// The differentiable parameters read so far, and how.
    pub fn param_use(&self) -> super::ParamUse {
        let mut opaque = self.opaque_reads.clone();
        if self.remainder {
            opaque.extend(self.diff_reads.iter().cloned());
        }
        opaque.sort();
        opaque.dedup();
        let mut reads: Vec<String> = self
            .diff_reads
            .iter()
            .filter(|p| !opaque.contains(p))
            .cloned()
            .collect();
        reads.sort();
        reads.dedup();
        super::ParamUse { reads, opaque }
    }

    /// Marks the differentiable parameters read since `mark` (a length of
    /// `diff_reads`) as read opaquely.
    fn opaque_since(&mut self, mark: usize) {
        let moved = self.diff_reads.split_off(mark);
        self.opaque_reads.extend(moved);
    }

    /// Analyses a value expression.
    pub fn value(&mut self, e: &Expr) -> Out {
        if let Some(out) = self.reference(e) {
            return out;
        }
        match e {
            Expr::Lit(l) => match &l.lit {
                syn::Lit::Int(i) if i.suffix().is_empty() => {
                    Out::new(e.clone(), Class::IntLit, Shape::Scalar)
                }
                syn::Lit::Int(i) if i.suffix().starts_with('f') => {
                    Out::new(e.clone(), Class::Float, Shape::Scalar)
                }
                syn::Lit::Int(_) => Out::new(e.clone(), Class::Int, Shape::Scalar),
                syn::Lit::Float(_) => Out::new(e.clone(), Class::Float, Shape::Scalar),
                _ => Out::new(e.clone(), Class::Other, Shape::Unknown),
            },
            Expr::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
                self.name(p.path.get_ident().expect("checked"), e)
            }
            Expr::Path(_) => Out::new(e.clone(), Class::Other, Shape::Unknown),
            Expr::Paren(p) => {
                let inner = self.value(&p.expr);
                let mut p = p.clone();
                *p.expr = inner.expr.clone();
                Out {
                    expr: Expr::Paren(p),
                    ..inner
                }
            }
            Expr::Group(g) => self.value(&g.expr),
            Expr::Unary(u) => {
                let inner = self.value(&u.expr);
                if inner.poisoned {
                    return inner;
                }
                if let UnOp::Neg(_) = u.op
                    && let Shape::Vector(n) = inner.shape
                {
                    self.errors.at(&u.expr, vector_arithmetic(&u.expr, n));
                    return Out::poisoned(e);
                }
                let mut un = u.clone();
                *un.expr = inner.expr.clone();
                let expr = Expr::Unary(un);
                let class = match u.op {
                    UnOp::Neg(_) | UnOp::Deref(_) => inner.class,
                    _ => Class::Other,
                };
                Out {
                    expr,
                    class,
                    bare: None,
                    kind: None,
                    ..inner
                }
            }
            Expr::Binary(b) => self.binary(b, e),
            Expr::Call(c) => {
                let mark = self.diff_reads.len();
                let args: Vec<Out> = c.args.iter().map(|a| self.value(a)).collect();
                if args.iter().any(|a| a.poisoned) {
                    return Out::poisoned(e);
                }
                let dual = args.iter().any(|a| a.class == Class::Dual);
                if dual && let Some(out) = self.kink_call(c, &args, e) {
                    return out;
                }
                // A user's function takes what it was written for.
                self.opaque_since(mark);
                let mut call = c.clone();
                for (slot, a) in call.args.iter_mut().zip(&args) {
                    *slot = a.expr.clone();
                }
                let expr = Expr::Call(call);
                Out::new(
                    expr,
                    if dual { Class::Dual } else { Class::Other },
                    Shape::Unknown,
                )
            }
            Expr::MethodCall(m) => {
                let mark = self.diff_reads.len();
                let recv = self.value(&m.receiver);
                if recv.class != Class::Dual
                    && !PARAM_METHODS.contains(&m.method.to_string().as_str())
                {
                    self.opaque_since(mark);
                }
                let mark = self.diff_reads.len();
                let args: Vec<Out> = m.args.iter().map(|a| self.value(a)).collect();
                self.opaque_since(mark);
                if recv.poisoned || args.iter().any(|a| a.poisoned) {
                    return Out::poisoned(e);
                }
                let dual = recv.class == Class::Dual || args.iter().any(|a| a.class == Class::Dual);
                let shape = if recv.class == Class::Dual && recv.shape == Shape::Scalar {
                    Shape::Scalar
                } else {
                    Shape::Unknown
                };
                let class = match (dual, recv.class) {
                    (true, _) => Class::Dual,
                    (false, Class::Float) => Class::Float,
                    _ => Class::Other,
                };
                let mut call = m.clone();
                *call.receiver = recv.operand().expr;
                for (slot, a) in call.args.iter_mut().zip(&args) {
                    *slot = a.expr.clone();
                }
                let expr = Expr::MethodCall(call);
                Out::new(expr, class, shape)
            }
            Expr::Index(ix) => {
                let base = self.value(&ix.expr);
                let index = self.scope.int_expr(&ix.index, self.errors);
                let Some(index) = index else {
                    return Out::poisoned(e);
                };
                if base.poisoned {
                    return base;
                }
                let mut ix = ix.clone();
                *ix.expr = base.expr.clone();
                *ix.index = verbatim(index.tokens.clone());
                let expr = Expr::Index(ix);
                match (&base.kind, base.class) {
                    (_, Class::Dual) => Out::new(expr, Class::Dual, Shape::Unknown),
                    (Some(ValueKind::Array(elem, _)), _) => {
                        let (class, shape) = kind_class(elem);
                        Out {
                            kind: Some((**elem).clone()),
                            ..Out::new(expr, class, shape)
                        }
                    }
                    _ => Out::new(expr, Class::Other, Shape::Unknown),
                }
            }
            Expr::Field(f) => {
                let base = self.value(&f.base);
                if base.poisoned {
                    return base;
                }
                let class = if base.class == Class::Dual {
                    Class::Dual
                } else {
                    Class::Other
                };
                let mut f = f.clone();
                *f.base = base.expr;
                Out::new(Expr::Field(f), class, Shape::Unknown)
            }
            Expr::Reference(r) => {
                let inner = self.value(&r.expr);
                let mut r = r.clone();
                *r.expr = inner.expr.clone();
                Out {
                    expr: Expr::Reference(r),
                    bare: None,
                    ..inner
                }
            }
            Expr::Cast(c) => {
                let mark = self.diff_reads.len();
                let inner = self.value(&c.expr);
                self.opaque_since(mark);
                if inner.poisoned {
                    return inner;
                }
                if inner.class == Class::Dual {
                    self.errors.at(
                        &c.expr,
                        "a decision variable cannot be cast: `as` would drop its derivatives",
                    );
                    return Out::poisoned(e);
                }
                let class = match type_kind(&c.ty) {
                    ValueKind::Float => Class::Float,
                    ValueKind::Int => Class::Int,
                    _ => Class::Other,
                };
                let mut c = c.clone();
                *c.expr = inner.expr;
                Out::new(Expr::Cast(c), class, Shape::Scalar)
            }
            Expr::Array(a) => {
                let mark = self.diff_reads.len();
                let elems: Vec<Out> = a.elems.iter().map(|x| self.value(x)).collect();
                if elems.iter().all(|x| x.class != Class::Dual) {
                    // `[p, 0.0]` would mix types; a dual array lifts every entry.
                    self.opaque_since(mark);
                }
                if elems.iter().any(|x| x.poisoned) {
                    return Out::poisoned(e);
                }
                for (x, out) in a.elems.iter().zip(&elems) {
                    if let Shape::Vector(n) = out.shape {
                        self.errors.at(x, format!("an array of arrays is not a vector: this element has {n} components"));
                        return Out::poisoned(e);
                    }
                }
                let n = elems.len();
                let dual = elems.iter().any(|x| x.class == Class::Dual);
                // Integers next to a float become floats; `[i, k]` stays as written.
                let float = elems.iter().any(|x| x.class == Class::Float);
                let mut arr = a.clone();
                for (slot, x) in arr.elems.iter_mut().zip(elems) {
                    *slot = if dual && x.class != Class::Dual {
                        lift(x).expr
                    } else if float {
                        floatify(x).expr
                    } else {
                        float_literals(x).expr
                    };
                }
                let expr = Expr::Array(arr);
                let class = if dual { Class::Dual } else { Class::Float };
                Out {
                    kind: Some(ValueKind::Array(Box::new(ValueKind::Float), Some(n))),
                    ..Out::new(expr, class, Shape::Vector(n))
                }
            }
            Expr::Repeat(r) => {
                let mark = self.diff_reads.len();
                let inner = float_literals(self.value(&r.expr));
                if inner.class != Class::Dual {
                    self.opaque_since(mark);
                }
                if inner.poisoned {
                    return inner;
                }
                let n = match &*r.len {
                    Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Int(i),
                        ..
                    }) => i.base10_parse::<usize>().ok(),
                    _ => None,
                };
                let mut rep = r.clone();
                *rep.expr = inner.expr.clone();
                let expr = Expr::Repeat(rep);
                let shape = n.map_or(Shape::Unknown, Shape::Vector);
                Out::new(expr, inner.class, shape)
            }
            _ => self.fallback(e),
        }
    }

    /// A name on its own: a parameter, a loop variable, or an error.
    fn name(&mut self, id: &syn::Ident, e: &Expr) -> Out {
        match self.scope.resolve(id) {
            Resolved::Loop | Resolved::Index => Out::new(e.clone(), Class::Int, Shape::Scalar),
            Resolved::Param(p) => {
                self.params.push(id.to_string());
                if p.diff.is_some() {
                    self.diff_reads.push(id.to_string());
                }
                let (class, shape) = kind_class(&p.kind);
                let expr = verbatim(quote_spanned!(id.span()=> __gne_game.#id));
                Out {
                    kind: Some(p.kind.clone()),
                    ..Out::new(expr, class, shape)
                }
            }
            Resolved::Player(g) => {
                let group = &self.scope.names.groups[g];
                let example = group
                    .vars
                    .first()
                    .map_or("x".to_string(), |v| v.name.to_string());
                let who = if group.index.is_some() {
                    format!("{id}[0]")
                } else {
                    id.to_string()
                };
                self.errors.at(
                    id,
                    format!(
                        "`{id}` is a player: name one of its variables, e.g. `{who}.{example}`"
                    ),
                );
                Out::poisoned(e)
            }
            Resolved::OwnVar(_) => unreachable!("references are matched before names"),
            Resolved::Unknown => {
                self.errors.at(id, self.scope.unknown_name_message(id));
                Out::poisoned(e)
            }
            Resolved::Unchecked => Out::new(e.clone(), Class::Other, Shape::Unknown),
        }
    }

    fn binary(&mut self, b: &syn::ExprBinary, e: &Expr) -> Out {
        let arithmetic = matches!(
            b.op,
            BinOp::Add(_) | BinOp::Sub(_) | BinOp::Mul(_) | BinOp::Div(_) | BinOp::Rem(_)
        );
        let comparison = matches!(
            b.op,
            BinOp::Lt(_) | BinOp::Gt(_) | BinOp::Le(_) | BinOp::Ge(_) | BinOp::Eq(_) | BinOp::Ne(_)
        );
        if comparison {
            let msg = if matches!(b.op, BinOp::Lt(_) | BinOp::Gt(_)) {
                "strict inequalities are not constraints: use `<=` or `>=`"
            } else {
                "a comparison inside an expression: write constraints as `a <= b`, `a >= b`, \
                 `a == b` or `lo <= e <= hi` at the top level of a statement"
            };
            self.errors.at(b.op, msg);
            return Out::poisoned(e);
        }
        let mark = self.diff_reads.len();
        let l = self.value(&b.left);
        let r = self.value(&b.right);
        if l.poisoned || r.poisoned {
            return Out::poisoned(e);
        }
        if matches!(b.op, BinOp::Rem(_))
            && (l.class == Class::Dual || r.class == Class::Dual || self.diff_reads.len() > mark)
        {
            self.remainder = true;
        }
        // `f64` and dual numbers have no `^`: it was meant as a power.
        if matches!(b.op, BinOp::BitXor(_))
            && [l.class, r.class]
                .iter()
                .any(|c| matches!(c, Class::Dual | Class::Float))
        {
            self.errors.at(b.op, xor_message(b));
            return Out::poisoned(e);
        }
        if !arithmetic {
            if matches!(b.op, BinOp::And(_) | BinOp::Or(_)) || is_assign(&b.op) {
                self.errors.at(
                    b.op,
                    "not an arithmetic operator: costs and constraints are numbers",
                );
                return Out::poisoned(e);
            }
            let mut bin = b.clone();
            let class = if l.class == Class::Dual || r.class == Class::Dual {
                Class::Dual
            } else {
                Class::Other
            };
            *bin.left = l.expr;
            *bin.right = r.expr;
            return Out::new(Expr::Binary(bin), class, Shape::Unknown);
        }
        for (side, out) in [(&b.left, &l), (&b.right, &r)] {
            if let Shape::Vector(n) = out.shape {
                self.errors.at(side, vector_arithmetic(side, n));
                return Out::poisoned(e);
            }
        }
        arith(l, b.op, r)
    }

    /// Any other expression (`if`, `match`, blocks, closures...): references
    /// and parameters are rewritten inside, nothing is reordered.
    fn fallback(&mut self, e: &Expr) -> Out {
        struct Rewrite<'r, 'a, 's, 'g> {
            an: &'r mut Analyzer<'a, 's, 'g>,
            poisoned: bool,
            dual: bool,
        }
        impl VisitMut for Rewrite<'_, '_, '_, '_> {
            fn visit_expr_mut(&mut self, node: &mut Expr) {
                // Unanalysed, so any `%` in it counts (see `remainder`).
                if let Expr::Binary(b) = node
                    && matches!(b.op, BinOp::Rem(_) | BinOp::RemAssign(_))
                {
                    self.an.remainder = true;
                }
                if let Some(out) = self.an.reference(node) {
                    self.poisoned |= out.poisoned;
                    self.dual = true;
                    *node = out.expr;
                    return;
                }
                if let Expr::Path(p) = node
                    && p.qself.is_none()
                    && let Some(id) = p.path.get_ident()
                    && let Resolved::Param(p) = self.an.scope.resolve(id)
                {
                    let diff = p.diff.is_some();
                    let id = id.clone();
                    self.an.params.push(id.to_string());
                    if diff {
                        self.an.opaque_reads.push(id.to_string());
                    }
                    *node = verbatim(quote_spanned!(id.span()=> __gne_game.#id));
                    return;
                }
                syn::visit_mut::visit_expr_mut(self, node);
            }
            fn visit_macro_mut(&mut self, _: &mut syn::Macro) {}
        }
        let mut expr = e.clone();
        let mut rw = Rewrite {
            an: self,
            poisoned: false,
            dual: false,
        };
        rw.visit_expr_mut(&mut expr);
        let (poisoned, dual) = (rw.poisoned, rw.dual);
        if poisoned {
            return Out::poisoned(e);
        }
        Out::new(
            expr,
            if dual { Class::Dual } else { Class::Other },
            Shape::Unknown,
        )
    }

    /// If `e` is a reference to a decision variable (`x`, `p[1]`, `x[k]`,
    /// `x[k][2]`, `car2.x`, `car[1 - i].x[k]`), records it and returns its
    /// marker; `None` if `e` is not a reference.
    pub fn reference(&mut self, e: &Expr) -> Option<Out> {
        let mut indices = Vec::new();
        let mut root = e;
        loop {
            match root {
                Expr::Index(ix) => {
                    indices.push(&*ix.index);
                    root = &ix.expr;
                }
                Expr::Group(g) => root = &g.expr,
                _ => break,
            }
        }
        indices.reverse();
        let (group, player, var, player_expr) = match root {
            Expr::Path(p) => {
                let id = p.path.get_ident()?;
                match self.scope.resolve(id) {
                    Resolved::OwnVar(v) => (
                        self.scope.group.expect("own variables need a player"),
                        None,
                        v,
                        id.to_token_stream(),
                    ),
                    _ => return None,
                }
            }
            Expr::Field(f) => {
                let syn::Member::Named(var_name) = &f.member else {
                    return None;
                };
                let (g, pidx, head) = match &*f.base {
                    Expr::Path(p) => {
                        let id = p.path.get_ident()?;
                        match self.scope.resolve(id) {
                            // Its block's syntax error is the one to report.
                            Resolved::Player(g) if self.scope.names.groups[g].broken => {
                                return Some(Out::poisoned(e));
                            }
                            Resolved::Player(g) => {
                                if self.scope.names.groups[g].index.is_some() {
                                    let at = f.base.to_token_stream();
                                    self.errors.at(
                                        &f.base,
                                        format!("`{id}` is a group of indexed players: say which, as in `{id}[0].{var_name}`"),
                                    );
                                    let _ = at;
                                    return Some(Out::poisoned(e));
                                }
                                (g, None, id.to_token_stream())
                            }
                            Resolved::OwnVar(_) => {
                                self.errors
                                    .at(id, format!("`{id}` is a variable, not a player"));
                                return Some(Out::poisoned(e));
                            }
                            Resolved::Unknown => {
                                self.errors
                                    .at(id, format!("unknown player or parameter `{id}`"));
                                return Some(Out::poisoned(e));
                            }
                            _ => return None,
                        }
                    }
                    Expr::Index(ix) => {
                        let Expr::Path(p) = &*ix.expr else {
                            return None;
                        };
                        let id = p.path.get_ident()?;
                        match self.scope.resolve(id) {
                            // Its block's syntax error is the one to report.
                            Resolved::Player(g) if self.scope.names.groups[g].broken => {
                                return Some(Out::poisoned(e));
                            }
                            Resolved::Player(g) => {
                                if self.scope.names.groups[g].index.is_none() {
                                    self.errors.at(
                                        &*ix.index,
                                        format!(
                                            "player `{id}` is not indexed: write `{id}.{var_name}`"
                                        ),
                                    );
                                    return Some(Out::poisoned(e));
                                }
                                (g, Some(&*ix.index), f.base.to_token_stream())
                            }
                            Resolved::Unknown => {
                                self.errors
                                    .at(id, format!("unknown player or parameter `{id}`"));
                                return Some(Out::poisoned(e));
                            }
                            _ => return None,
                        }
                    }
                    _ => return None,
                };
                let group = &self.scope.names.groups[g];
                let Some(v) = group.vars.iter().position(|v| v.name == *var_name) else {
                    let names: Vec<String> =
                        group.vars.iter().map(|v| format!("`{}`", v.name)).collect();
                    self.errors.at(
                        var_name,
                        format!(
                            "player `{}` has no variable `{var_name}` (its variables: {})",
                            group.name,
                            names.join(", ")
                        ),
                    );
                    return Some(Out::poisoned(e));
                };
                (g, Some(pidx), v, head)
            }
            _ => return None,
        };
        Some(self.resolved_reference(e, group, player, var, player_expr, &indices))
    }

    #[allow(clippy::too_many_arguments)]
    fn resolved_reference(
        &mut self,
        e: &Expr,
        group: usize,
        player: Option<Option<&Expr>>,
        var: usize,
        head: TokenStream,
        indices: &[&Expr],
    ) -> Out {
        let span = e.span();
        let groups = self.scope.names.groups;
        let g = &groups[group];
        let v = &g.vars[var];
        let text = source_text(&e.to_token_stream());
        if !self.refs_allowed {
            self.errors.at(e, format!("`{text}` is a decision variable; this must be a constant (parameters and literals)"));
            return Out::poisoned(e);
        }
        // Which player.
        let Some(player) = self.player_ref(e, group, player, &head) else {
            return Out::poisoned(e);
        };
        // Indices: [stage] then [component].
        let staged = v.stages.is_some();
        let max = usize::from(staged) + usize::from(v.vector);
        let name = &v.name;
        if staged && indices.is_empty() {
            let range = &v.stages.as_ref().expect("staged").text;
            self.errors.at(
                e,
                format!("`{text}` is staged over `{range}`: give a stage, as in `{name}[k]` or `{name}[0]`"),
            );
            return Out::poisoned(e);
        }
        if indices.len() > max {
            let what = match (staged, v.vector) {
                (false, false) => format!("`{name}` is a scalar and takes no index"),
                (false, true) => format!("`{name}` is a vector and takes one index (a component)"),
                (true, false) => {
                    format!("`{name}` is a scalar per stage and takes one index (the stage)")
                }
                (true, true) => format!("`{name}` takes a stage and a component: `{name}[k][j]`"),
            };
            self.errors
                .at(indices[max], format!("too many indices: {what}"));
            return Out::poisoned(e);
        }
        let mut stage = None;
        let mut rest = indices;
        if staged {
            let Some(s) = self.scope.int_expr(indices[0], self.errors) else {
                return Out::poisoned(e);
            };
            let range = v.stages.as_ref().expect("staged");
            if let Some(msg) =
                self.scope
                    .check_in_range(&s, &range.start, &range.end, range.inclusive)
            {
                self.errors.at(
                    indices[0],
                    format!(
                        "stage out of range: `{text}`: {msg}; `{name}` is over `{}`",
                        range.text
                    ),
                );
                return Out::poisoned(e);
            }
            stage = Some(s);
            rest = &indices[1..];
        }
        let mut piece = UsePiece::Whole;
        let mut shape = if v.vector {
            Shape::Vector(v.dim)
        } else {
            Shape::Scalar
        };
        if let Some(c) = rest.first() {
            let Some(ci) = self.scope.int_expr(c, self.errors) else {
                return Out::poisoned(e);
            };
            let zero = IntExprConst::make(0, c);
            let dim = IntExprConst::make(v.dim as i64, c);
            if let Some(k) = ci.affine.as_ref().and_then(|a| a.as_constant()) {
                if k < 0 || k as usize >= v.dim {
                    self.errors.at(
                        *c,
                        format!(
                            "component index {k} out of range: `{name}` has {} components (0..{})",
                            v.dim, v.dim
                        ),
                    );
                    return Out::poisoned(e);
                }
                piece = UsePiece::Component(k as usize);
            } else {
                if let Some(msg) = self.scope.check_in_range(&ci, &zero, &dim, false) {
                    self.errors.at(*c, format!("component index out of range: `{text}`: {msg}; `{name}` has {} components", v.dim));
                    return Out::poisoned(e);
                }
                piece = UsePiece::Dynamic(Box::new(ci));
            }
            shape = Shape::Scalar;
        }
        let key_text = {
            let stage_text = stage
                .as_ref()
                .map(|s| format!("[{}]", s.text))
                .unwrap_or_default();
            let who = if player.text.is_empty() {
                String::new()
            } else {
                format!("{}.", player.text)
            };
            format!("{who}{name}{stage_text}")
        };
        let key = RefKey {
            group,
            player,
            var,
            stage,
            text: key_text,
        };
        let marker = self.uses.add(key, piece, span);
        let _ = groups;
        Out {
            bare: Some(marker.clone()),
            ..Out::new(verbatim(marker.to_token_stream()), Class::Dual, shape)
        }
    }

    /// `max(a, b)`, `min(a, b)`, `abs(a)` with a dual argument: the
    /// functions of `gne_core::kinks`, constants made duals; `None` for any
    /// other call.
    fn kink_call(&mut self, c: &syn::ExprCall, args: &[Out], e: &Expr) -> Option<Out> {
        let Expr::Path(p) = &*c.func else {
            return None;
        };
        let name = p.path.get_ident()?;
        let arity = match name.to_string().as_str() {
            "max" | "min" => 2,
            "abs" => 1,
            _ => return None,
        };
        if args.len() != arity {
            self.errors.at(
                c,
                format!(
                    "`{name}` takes {arity} argument{}",
                    if arity == 1 { "" } else { "s" }
                ),
            );
            return Some(Out::poisoned(e));
        }
        if let Some((a, n)) = c.args.iter().zip(args).find_map(|(a, o)| match o.shape {
            Shape::Vector(n) => Some((a, n)),
            _ => None,
        }) {
            self.errors.at(
                a,
                format!("`{name}` takes numbers, but this is a vector of {n} components"),
            );
            return Some(Out::poisoned(e));
        }
        let args = args.iter().map(|a| {
            if a.class == Class::Dual {
                a.expr.clone()
            } else {
                lift(a.clone()).expr
            }
        });
        let span = name.span();
        let expr = verbatim(quote_spanned!(span=> ::gne_core::kinks::#name(#(#args),*)));
        Some(Out::new(expr, Class::Dual, Shape::Scalar))
    }

    /// The player-index values of the own player, if in a player's block.
    fn own_values(&mut self) -> Option<PlayerValues> {
        let g = &self.scope.names.groups[self.scope.group?];
        match &g.index {
            None => Some(PlayerValues::Const(0)),
            Some((i, _)) => {
                let envs = match self.scope.envs() {
                    Ok(envs) => envs,
                    Err(msg) => {
                        self.errors.at_span(proc_macro2::Span::call_site(), msg);
                        return None;
                    }
                };
                Some(normalize(
                    envs.iter().map(|env| env[&i.to_string()]).collect(),
                ))
            }
        }
    }

    fn player_ref(
        &mut self,
        e: &Expr,
        group: usize,
        player: Option<Option<&Expr>>,
        head: &TokenStream,
    ) -> Option<PlayerRef> {
        let g = &self.scope.names.groups[group];
        let text = match player {
            None => String::new(),
            Some(_) => source_text(head),
        };
        match player {
            // A bare own variable, or `car1.x` of a single player.
            None | Some(None) => {
                if g.index.is_none() {
                    return Some(PlayerRef {
                        values: PlayerValues::Const(0),
                        runtime: quote!(0usize),
                        text,
                    });
                }
                let (i, _) = g.index.as_ref().expect("indexed");
                let values = self.own_values()?;
                Some(PlayerRef {
                    values,
                    runtime: i.to_token_stream(),
                    text,
                })
            }
            Some(Some(index)) => {
                let n = g.size() as i64;
                let envs = match self.scope.envs() {
                    Ok(envs) => envs,
                    Err(msg) => {
                        self.errors.at(index, msg);
                        return None;
                    }
                };
                let mut values = Vec::with_capacity(envs.len());
                for env in envs {
                    match super::scope::const_eval(index, env) {
                        Ok(v) if (0..n).contains(&v) => values.push(v),
                        Ok(v) => {
                            let when = describe(env);
                            self.errors.at(
                                index,
                                format!("player index out of range: `{}` is {v}{when}, but `{}` has players 0..{n}", source_text(&index.to_token_stream()), g.name),
                            );
                            return None;
                        }
                        Err(super::scope::EvalError::Arithmetic) => {
                            self.errors
                                .at(index, "player index: division by zero or overflow");
                            return None;
                        }
                        Err(_) => {
                            self.errors.at(
                                index,
                                "a player index must be known at compile time: use integer literals, the player \
                                 index of the block, and loop variables over constant ranges",
                            );
                            return None;
                        }
                    }
                }
                let _ = e;
                let signed = self.scope.int_expr(index, self.errors)?.signed_tokens();
                Some(PlayerRef {
                    values: normalize(values),
                    runtime: quote!(((#signed) as usize)),
                    text,
                })
            }
        }
    }
}

/// `PerEnv` with one value everywhere is `Const`.
fn normalize(values: Vec<i64>) -> PlayerValues {
    match values.first() {
        Some(&v) if values.iter().all(|&w| w == v) => PlayerValues::Const(v),
        _ => PlayerValues::PerEnv(values),
    }
}

fn describe(env: &super::scope::Env) -> String {
    if env.is_empty() {
        return String::new();
    }
    let mut parts: Vec<String> = env.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    parts.sort();
    format!(" for {}", parts.join(", "))
}

/// A constant integer as an [`super::IntExpr`], for range checks.
struct IntExprConst;

impl IntExprConst {
    fn make(v: i64, at: &Expr) -> super::IntExpr {
        let lit = syn::LitInt::new(&v.to_string(), at.span());
        super::IntExpr {
            expr: syn::parse_quote!(#lit),
            tokens: lit.to_token_stream(),
            signed: Some(lit.to_token_stream()),
            affine: Some(super::affine::Affine::constant(v)),
            text: v.to_string(),
            params: Vec::new(),
        }
    }
}

fn is_assign(op: &BinOp) -> bool {
    matches!(
        op,
        BinOp::AddAssign(_)
            | BinOp::SubAssign(_)
            | BinOp::MulAssign(_)
            | BinOp::DivAssign(_)
            | BinOp::RemAssign(_)
            | BinOp::BitXorAssign(_)
            | BinOp::BitAndAssign(_)
            | BinOp::BitOrAssign(_)
            | BinOp::ShlAssign(_)
            | BinOp::ShrAssign(_)
    )
}

fn vector_arithmetic(side: &Expr, n: usize) -> String {
    let text = source_text(&side.to_token_stream());
    format!(
        "`{text}` is a vector of {n} components: arithmetic needs scalars; index a component \
         (e.g. `{text}[0]`) or pass the vector to a function"
    )
}

/// `x ^ 2` written for a power: the method to call instead, spelled with
/// the user's operands when they are simple enough to be read that way.
fn xor_message(b: &syn::ExprBinary) -> String {
    let start = "`^` is bitwise xor in Rust, not a power";
    let loose = |e: &Expr| matches!(e, Expr::Binary(_) | Expr::Unary(_) | Expr::Cast(_));
    let base = source_text(&b.left.to_token_stream());
    let exponent = source_text(&b.right.to_token_stream());
    if loose(&b.left) || loose(&b.right) {
        // `a * x ^ 2` is `(a * x) ^ 2`: spelling that back would mislead.
        let grouped = |e: &Expr, text: &str| {
            if loose(e) {
                format!("({text})")
            } else {
                text.to_string()
            }
        };
        return format!(
            "{start}, and it binds more loosely than `*` and `+`: `{base} ^ {exponent}` is \
             `{} ^ {}`; write a power as `x.powi(2)` (`powf` for a real exponent)",
            grouped(&b.left, &base),
            grouped(&b.right, &exponent),
        );
    }
    match &*b.right {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Float(_),
            ..
        }) => format!("{start}: write `{base}.powf({exponent})`"),
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(_),
            ..
        }) => format!("{start}: write `{base}.powi({exponent})` (`powf` for a real exponent)"),
        _ => format!(
            "{start}: write `{base}.powi(n)` for an integer power, `{base}.powf({exponent})` \
             for a real one"
        ),
    }
}

/// The class and shape of a parameter value of kind `k`.
pub fn kind_class(k: &ValueKind) -> (Class, Shape) {
    match k {
        ValueKind::Float => (Class::Float, Shape::Scalar),
        ValueKind::Int => (Class::Int, Shape::Scalar),
        ValueKind::Array(_, Some(n)) => (Class::Other, Shape::Vector(*n)),
        ValueKind::Array(_, None) | ValueKind::Other => (Class::Other, Shape::Unknown),
    }
}

/// What a type's spelling says.
pub fn type_kind(ty: &syn::Type) -> ValueKind {
    match ty {
        syn::Type::Path(p) if p.qself.is_none() => {
            match p.path.get_ident().map(|i| i.to_string()).as_deref() {
                Some("f64" | "f32") => ValueKind::Float,
                Some(
                    "usize" | "isize" | "u8" | "u16" | "u32" | "u64" | "u128" | "i8" | "i16"
                    | "i32" | "i64" | "i128",
                ) => ValueKind::Int,
                _ => ValueKind::Other,
            }
        }
        syn::Type::Array(a) => {
            let n = match &a.len {
                Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Int(i),
                    ..
                }) => i.base10_parse::<usize>().ok(),
                _ => None,
            };
            ValueKind::Array(Box::new(type_kind(&a.elem)), n)
        }
        syn::Type::Paren(p) => type_kind(&p.elem),
        syn::Type::Group(g) => type_kind(&g.elem),
        _ => ValueKind::Other,
    }
}

#[allow(dead_code)]
fn _span(_: Span) {}
