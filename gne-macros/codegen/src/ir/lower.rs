//! Lowering the syntax to the IR: declarations, then every statement, with
//! all errors collected.

use std::collections::HashMap;

use proc_macro2::TokenStream;
use quote::{ToTokens, quote, quote_spanned};
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Ident};

use super::convert::floatify;
use super::expr::{Analyzer, Class, Out, Shape, arith, type_kind};
use super::holders::{resolve_holders, unheld};
use super::own_reads::{OwnRead, missing_own_read};
use super::scope::{Names, Scope, source_text};
use super::sugar::LetBinding;
use super::uses::{UsePiece, UseTable};
use super::{
    BoundTarget, BoundTemplate, BoundValue, DiffParam, ElemKind, ElementTemplate, Game, Group,
    LinearPart, Param, ParamUse, PlayerRef, PlayerValues, RefKey, Section, Site, SoftPenalty,
    StageRange, Var,
};
use crate::diag::Errors;
use crate::names::upper_snake;
use crate::syntax::{GameDef, Item, RelKind, Relation};

/// Names of associated constants the generated code defines itself.
const RESERVED_CONSTS: [&str; 1] = ["NUM_PLAYERS"];

/// Lowers a parsed game, reporting every error found.
pub fn lower(mut def: GameDef) -> syn::Result<Game> {
    let mut errors = Errors::default();
    std::mem::take(&mut def.errors)
        .into_iter()
        .for_each(|e| errors.push(e));
    if def.players.is_empty() && errors.count() == 0 {
        errors.at(
            &def.name,
            "a game needs at least one player: add `player name { var x; minimize <expression>; }`",
        );
    }
    let params = lower_params(&def, &mut errors);
    let mut groups = declare_groups(&def, &params, &mut errors);
    let (ranges, mut shape_params) = {
        let names = Names::new(&params, &groups);
        let ranges = stage_ranges(&def, &names, &mut errors);
        (ranges, names.shape_params.take())
    };
    for (g, vars) in ranges.into_iter().enumerate() {
        for (v, range) in vars.into_iter().enumerate() {
            groups[g].vars[v].stages = range;
        }
    }
    let names = Names::new(&params, &groups);
    let mut elements = Vec::new();
    let mut bounds = Vec::new();
    for (g, player) in def.players.iter().enumerate() {
        fixes(g, player, &names, &mut errors, &mut bounds);
        let mut walker = Walker {
            names: &names,
            errors: &mut errors,
            elements: &mut elements,
            bounds: &mut bounds,
            group: Some(g),
            section: Section::Minimize,
            counter: 0,
            soft: None,
            holders: None,
            statement: TokenStream::new(),
            lets: Vec::new(),
            players: None,
        };
        walker.items(&player.costs, &mut Vec::new());
        walker.section = Section::SubjectTo;
        walker.counter = 0;
        walker.items(&player.constraints, &mut Vec::new());
        if player.costs.is_empty() && !player.broken {
            errors.at(
                &player.name,
                format!(
                    "player `{}` has no cost: add `minimize <expression>;`",
                    player.name
                ),
            );
        }
    }
    let mut walker = Walker {
        names: &names,
        errors: &mut errors,
        elements: &mut elements,
        bounds: &mut bounds,
        group: None,
        section: Section::Shared,
        counter: 0,
        soft: None,
        holders: None,
        statement: TokenStream::new(),
        lets: Vec::new(),
        players: None,
    };
    for block in &def.shared {
        walker.soft = block
            .soft
            .as_ref()
            .and_then(|s| soft_penalty(s, walker.names, walker.errors));
        // After an error in the list the statements are still checked, as
        // constraints of their readers.
        walker.holders = block
            .holders
            .as_ref()
            .and_then(|list| resolve_holders(list, walker.names, walker.errors));
        walker.items(&block.items, &mut Vec::new());
    }
    errors.finish()?;
    shape_params.append(&mut names.shape_params.take());
    drop(names);
    let shape_params = params
        .iter()
        .filter(|p| shape_params.contains(&p.name.to_string()))
        .map(|p| p.name.clone())
        .collect();
    Ok(Game {
        shape_params,
        attrs: def.attrs,
        vis: def.vis,
        name: def.name,
        params,
        groups,
        elements,
        bounds,
    })
}

fn lower_params(def: &GameDef, errors: &mut Errors) -> Vec<Param> {
    let mut seen = HashMap::new();
    let mut params = Vec::new();
    for p in &def.params {
        let name = p.name.to_string();
        if seen.insert(name.clone(), ()).is_some() {
            errors.at(&p.name, format!("duplicate parameter `{name}`"));
            continue;
        }
        if name.starts_with("__gne") {
            errors.at(
                &p.name,
                "names starting with `__gne` are reserved for generated code",
            );
        }
        params.push(Param {
            attrs: p.attrs.clone(),
            name: p.name.clone(),
            ty: p.ty.clone(),
            kind: type_kind(&p.ty),
            diff: DiffParam::of_type(&p.ty),
        });
    }
    params
}

fn declare_groups(def: &GameDef, params: &[Param], errors: &mut Errors) -> Vec<Group> {
    let is_param = |name: &str| params.iter().any(|p| p.name == name);
    let mut groups: Vec<Group> = Vec::new();
    let mut first_player = 0;
    let mut consts: HashMap<String, String> = HashMap::new();
    for p in &def.players {
        let name = p.name.to_string();
        if groups.iter().any(|g| g.name == name) {
            errors.at(&p.name, format!("duplicate player `{name}`"));
        } else if is_param(&name) {
            errors.at(
                &p.name,
                format!("`{name}` is already a parameter: a name must mean one thing"),
            );
        } else {
            let c = upper_snake(&name);
            if RESERVED_CONSTS.contains(&c.as_str()) {
                errors.at(
                    &p.name,
                    format!(
                        "the player name `{name}` would clash with the generated constant `{c}`"
                    ),
                );
            } else if let Some(other) = consts.insert(c.clone(), name.clone()) {
                errors.at(
                    &p.name,
                    format!("players `{other}` and `{name}` would both get the constant `{c}`"),
                );
            }
        }
        let index = p.index.as_ref().map(|ix| {
            let iname = ix.var.to_string();
            if is_param(&iname) {
                errors.at(
                    &ix.var,
                    format!("the player index `{iname}` is already a parameter"),
                );
            }
            (ix.var.clone(), ix.count)
        });
        let mut vars: Vec<Var> = Vec::new();
        for v in &p.vars {
            let vname = v.name.to_string();
            if vars.iter().any(|w| w.name == vname) {
                errors.at(
                    &v.name,
                    format!("player `{name}` already has a variable `{vname}`"),
                );
                continue;
            }
            if is_param(&vname) {
                errors.at(
                    &v.name,
                    format!("`{vname}` is already a parameter: a name must mean one thing"),
                );
            } else if def.players.iter().any(|q| q.name == vname) {
                errors.at(
                    &v.name,
                    format!("`{vname}` is already a player: a name must mean one thing"),
                );
            } else if index.as_ref().is_some_and(|(i, _)| *i == vname) {
                errors.at(&v.name, format!("`{vname}` is already the player index"));
            }
            if vname.starts_with("__gne") {
                errors.at(
                    &v.name,
                    "names starting with `__gne` are reserved for generated code",
                );
            }
            let dim = match v.dim {
                Some((0, span)) => {
                    errors.at_span(span, "a variable needs at least one component");
                    1
                }
                Some((n, _)) => n,
                None => 1,
            };
            vars.push(Var {
                name: v.name.clone(),
                dim,
                vector: v.dim.is_some(),
                stages: None,
            });
        }
        if vars.is_empty() && p.vars.is_empty() && !p.broken {
            errors.at(
                &p.name,
                format!("player `{name}` has no decision variables: declare some with `var`, `state` or `input`"),
            );
        }
        let size = index.as_ref().map_or(1, |(_, n)| *n);
        groups.push(Group {
            name: p.name.clone(),
            index,
            first_player,
            vars,
            broken: p.broken,
        });
        first_player += size;
    }
    groups
}

/// The stage range of every staged variable (analysed once all names exist).
fn stage_ranges(def: &GameDef, names: &Names, errors: &mut Errors) -> Vec<Vec<Option<StageRange>>> {
    let mut out = Vec::new();
    for (g, p) in def.players.iter().enumerate() {
        let scope = Scope::new(names, Some(g), Vec::new());
        let group = &names.groups[g];
        let mut ranges = Vec::new();
        for var in &group.vars {
            let decl = p
                .vars
                .iter()
                .find(|d| d.name == var.name)
                .expect("declared");
            let Some(r) = &decl.stages else {
                ranges.push(None);
                continue;
            };
            let start = scope.int_expr(&r.start, errors);
            let end = scope.int_expr(&r.end, errors);
            let (Some(start), Some(end)) = (start, end) else {
                ranges.push(None);
                continue;
            };
            if let (Some(a), Some(b)) = (
                start.affine.as_ref().and_then(|a| a.as_constant()),
                end.affine.as_ref().and_then(|a| a.as_constant()),
            ) {
                let b = if r.inclusive { b + 1 } else { b };
                if b <= a {
                    errors.at(
                        &r.whole,
                        format!("`{}` has no stages: the range is empty", var.name),
                    );
                }
            }
            let text = source_text(&r.whole.to_token_stream());
            ranges.push(Some(StageRange {
                start,
                end,
                inclusive: r.inclusive,
                text,
            }));
        }
        out.push(ranges);
    }
    out
}

/// The own player of `group`, as a reference.
fn own_player(group: &Group) -> PlayerRef {
    match &group.index {
        None => PlayerRef {
            values: PlayerValues::Const(0),
            runtime: quote!(0usize),
            text: String::new(),
        },
        Some((i, n)) => PlayerRef {
            values: if *n == 1 {
                PlayerValues::Const(0)
            } else {
                PlayerValues::PerEnv((0..*n as i64).collect())
            },
            runtime: i.to_token_stream(),
            text: String::new(),
        },
    }
}

/// `x[0] = value` clauses: the stage is fixed by its bounds.
fn fixes(
    g: usize,
    player: &crate::syntax::PlayerDef,
    names: &Names,
    errors: &mut Errors,
    bounds: &mut Vec<BoundTemplate>,
) {
    let group = &names.groups[g];
    for (n, fix) in player.fixes.iter().enumerate() {
        let scope = Scope::new(names, Some(g), Vec::new());
        let Some(v) = group.vars.iter().position(|v| v.name == fix.var) else {
            errors.at(
                &fix.var,
                format!("player `{}` has no variable `{}`", group.name, fix.var),
            );
            continue;
        };
        let var = &group.vars[v];
        let Some(range) = &var.stages else {
            if player
                .vars
                .iter()
                .any(|d| d.name == fix.var && d.stages.is_some())
            {
                continue; // its range had an error, already reported
            }
            errors.at(
                &fix.var,
                format!(
                    "`{}` is not staged: `{}[stage] = value` fixes a stage; bound a variable in `subject_to` instead",
                    var.name, var.name
                ),
            );
            continue;
        };
        let Some(stage) = scope.int_expr(&fix.stage, errors) else {
            continue;
        };
        if let Some(msg) = scope.check_in_range(&stage, &range.start, &range.end, range.inclusive) {
            errors.at(
                &fix.stage,
                format!(
                    "stage out of range: {msg}; `{}` is over `{}`",
                    var.name, range.text
                ),
            );
            continue;
        }
        let mut an = Analyzer::new(&scope, errors, false);
        let value = an.value(&fix.value);
        let params = std::mem::take(&mut an.params);
        if value.poisoned {
            continue;
        }
        let target = if var.vector {
            BoundTarget::Whole(var.dim)
        } else {
            BoundTarget::Whole(1)
        };
        let Some(value) = bound_value(&value, var.vector, var.dim, &fix.value, errors) else {
            continue;
        };
        let text = format!("{}[{}]", var.name, stage.text);
        let source = format!("{text} = {}", source_text(&fix.value.to_token_stream()));
        bounds.push(BoundTemplate {
            site: Site {
                group: Some(g),
                section: Section::Declaration,
                index: n,
                loops: Vec::new(),
                source,
                players: None,
                case: None,
            },
            key: RefKey {
                group: g,
                player: own_player(group),
                var: v,
                stage: Some(stage),
                text,
            },
            target,
            lower: None,
            upper: None,
            fixed: Some(value),
            params: dedup(params),
        });
    }
}

fn dedup(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v.dedup();
    v
}

/// A constant bound value for a target that is a vector of `dim` (if
/// `vector`) or a scalar.
fn bound_value(
    out: &Out,
    vector: bool,
    dim: usize,
    at: &Expr,
    errors: &mut Errors,
) -> Option<BoundValue> {
    let out = floatify(out.clone());
    let array = match (vector, out.shape) {
        (true, Shape::Vector(n)) if n != dim => {
            errors.at(
                at,
                format!("this bound has {n} components, the variable {dim}"),
            );
            return None;
        }
        (true, Shape::Vector(n)) => Some(n),
        (true, Shape::Scalar) => None,
        (true, Shape::Unknown) => Some(dim),
        (false, Shape::Vector(n)) => {
            errors.at(
                at,
                format!("a bound of a scalar must be a number, not a vector of {n}"),
            );
            return None;
        }
        (false, _) => None,
    };
    Some(BoundValue {
        tokens: out.tokens(),
        array,
    })
}

/// Lowers the items of one block (see `items.rs` for loops, `let`, `if`).
pub(super) struct Walker<'a, 'g> {
    pub(super) names: &'a Names<'g>,
    pub(super) errors: &'a mut Errors,
    pub(super) elements: &'a mut Vec<ElementTemplate>,
    pub(super) bounds: &'a mut Vec<BoundTemplate>,
    pub(super) group: Option<usize>,
    pub(super) section: Section,
    /// Statements seen so far in the section (their labels' numbers).
    pub(super) counter: usize,
    /// The penalty of the `shared soft(..)` block being walked.
    pub(super) soft: Option<SoftPenalty>,
    /// The holders of the `shared(..)` block being walked.
    pub(super) holders: Option<Vec<usize>>,
    /// The tokens of the statement being lowered (for errors about all of it).
    pub(super) statement: TokenStream,
    /// The `let` bindings in scope.
    pub(super) lets: Vec<LetBinding>,
    /// The players of the group that the enclosing `if`s select (`None`: all).
    pub(super) players: Option<Vec<i64>>,
}

/// `soft(kind = weight)` of a shared block: the weight checked to be a
/// scalar expression of parameters.
fn soft_penalty(
    def: &crate::syntax::SoftDef,
    names: &Names,
    errors: &mut Errors,
) -> Option<SoftPenalty> {
    let scope = Scope::new(names, None, Vec::new());
    let mut an = Analyzer::new(&scope, errors, false);
    let weight = an.value(&def.weight);
    let params = dedup(std::mem::take(&mut an.params));
    if weight.poisoned {
        return None;
    }
    if weight.class == Class::Dual {
        errors.at(
            &def.weight,
            "a penalty weight must not read decision variables: give a parameter expression",
        );
        return None;
    }
    if let Shape::Vector(n) = weight.shape {
        errors.at(
            &def.weight,
            format!("a penalty weight is a number, not a vector of {n}"),
        );
        return None;
    }
    Some(SoftPenalty {
        exact: def.kind == "exact",
        weight: floatify(weight).tokens(),
        text: source_text(&def.weight.to_token_stream()),
        params,
    })
}

impl Walker<'_, '_> {
    pub(super) fn cost(&mut self, scope: &Scope, rel: Relation, site: Site) {
        if let Some(op) = rel.ops.first() {
            self.errors.at(
                &op.tokens,
                "a cost term is an expression, not a constraint: put constraints in `subject_to { .. }`",
            );
            return;
        }
        let mut an = Analyzer::new(scope, self.errors, true);
        let out = an.value(&rel.sides[0]);
        let uses = std::mem::take(&mut an.uses);
        let param_use = an.param_use();
        if out.poisoned {
            return;
        }
        if let Shape::Vector(n) = out.shape {
            self.errors.at(
                &rel.sides[0],
                format!(
                    "a cost must be a scalar: `{}` is a vector of {n} components",
                    site.source
                ),
            );
            return;
        }
        if out.class != Class::Dual {
            self.errors.at(
                &rel.sides[0],
                "this cost term reads no decision variable: it cannot change any choice",
            );
            return;
        }
        if let Some(message) = missing_own_read(scope, &uses, OwnRead::CostTerm) {
            self.errors.at(&rel.sides[0], message);
            return;
        }
        let e = out.tokens();
        self.element(
            scope,
            uses,
            param_use.clone(),
            site,
            ElemKind::Cost,
            1,
            quote!([#e]),
            Vec::new(),
        );
    }

    pub(super) fn constraint(&mut self, scope: &Scope, rel: Relation, site: Site) {
        let Relation { sides, ops, tokens } = rel;
        if ops.is_empty() {
            if let Expr::Binary(b) = &sides[0]
                && matches!(b.op, BinOp::Lt(_) | BinOp::Gt(_))
            {
                self.errors.at(
                    b.op,
                    "strict inequalities are not constraints: use `<=` or `>=`",
                );
                return;
            }
            self.errors.at(
                &tokens,
                "expected a constraint: `a == b`, `a <= b`, `a >= b` or `lo <= e <= hi`",
            );
            return;
        }
        for op in &ops {
            if op.kind == RelKind::Ne {
                self.errors.at(
                    &op.tokens,
                    "`!=` is not a constraint: use `==`, `<=` or `>=`",
                );
                return;
            }
        }
        if ops.len() > 2 {
            self.errors.at(
                &ops[2].tokens,
                "too many comparisons: a constraint is `a op b` or `lo <= e <= hi`",
            );
            return;
        }
        if ops.len() == 2 && !(ops[0].kind == ops[1].kind && ops[0].kind != RelKind::Eq) {
            self.errors.at(
                &ops[1].tokens,
                "malformed bound: a chained constraint is `lo <= e <= hi` or `hi >= e >= lo`; \
                 to mix `==` or directions, write two constraints",
            );
            return;
        }
        if ops.len() == 1 && ops[0].kind == RelKind::Eq && self.section == Section::Shared {
            self.errors.at(
                &ops[0].tokens,
                "shared constraints are inequalities (`<=`, `>=`): write an equality as a private \
                 constraint of one player, or as two inequalities",
            );
            return;
        }
        let mut an = Analyzer::new(scope, self.errors, true);
        let mut outs = Vec::new();
        let mut side_params = Vec::new();
        for s in &sides {
            let before = an.params.len();
            outs.push(an.value(s));
            side_params.push(an.params[before..].to_vec());
        }
        let uses = std::mem::take(&mut an.uses);
        let param_use = an.param_use();
        if outs.iter().any(|o| o.poisoned) {
            return;
        }
        if self.section == Section::SubjectTo
            && outs.iter().any(|o| o.class == Class::Dual)
            && let Some(message) = missing_own_read(scope, &uses, OwnRead::Constraint)
        {
            self.errors.at(&tokens, message);
            return;
        }
        let inequality = if self.section == Section::Shared {
            ElemKind::Shared
        } else {
            ElemKind::Inequality
        };
        if ops.len() == 2 {
            let (lo, e, hi) = if ops[0].kind == RelKind::Le {
                (0, 1, 2)
            } else {
                (2, 1, 0)
            };
            for outer in [lo, hi] {
                if outs[outer].class == Class::Dual {
                    self.errors.at(
                        &sides[outer],
                        format!(
                            "malformed bound: the outer sides of `lo <= e <= hi` must be constants \
                             (parameters and literals), but `{}` reads decision variables; write two constraints",
                            source_text(&sides[outer].to_token_stream())
                        ),
                    );
                    return;
                }
            }
            if let (Some(a), Some(b)) = (literal_value(&sides[lo]), literal_value(&sides[hi]))
                && a > b
            {
                self.errors.at(
                    &tokens,
                    format!("empty bounds: the lower bound {a:?} is above the upper bound {b:?}"),
                );
                return;
            }
            let params = dedup([side_params[lo].clone(), side_params[hi].clone()].concat());
            if outs[e].bare.is_some() {
                self.bound(
                    uses,
                    site,
                    &outs[e],
                    (Some((&outs[lo], &sides[lo])), Some((&outs[hi], &sides[hi]))),
                    None,
                    params,
                );
                return;
            }
            if outs[e].class != Class::Dual {
                self.errors
                    .at(&sides[e], "this constraint reads no decision variable");
                return;
            }
            if let Shape::Vector(n) = outs[e].shape {
                self.errors.at(&sides[e], vector_inequality(&sides[e], n));
                return;
            }
            let lo_part = arith(
                outs[lo].clone().operand(),
                BinOp::Sub(Default::default()),
                outs[e].clone().operand(),
            )
            .tokens();
            let hi_part = arith(
                outs[e].clone().operand(),
                BinOp::Sub(Default::default()),
                outs[hi].clone().operand(),
            )
            .tokens();
            self.element(
                scope,
                uses,
                param_use.clone(),
                site,
                inequality,
                2,
                quote!([#lo_part, #hi_part]),
                Vec::new(),
            );
            return;
        }
        let (l, r) = (&outs[0], &outs[1]);
        match ops[0].kind {
            RelKind::Eq => {
                let fixed = if l.bare.is_some() && r.class != Class::Dual {
                    Some((0, 1))
                } else if r.bare.is_some() && l.class != Class::Dual {
                    Some((1, 0))
                } else {
                    None
                };
                if let Some((v, c)) = fixed {
                    let params = dedup(side_params[c].clone());
                    self.bound(
                        uses,
                        site,
                        &outs[v],
                        (None, None),
                        Some((&outs[c], &sides[c])),
                        params,
                    );
                    return;
                }
                if l.class != Class::Dual && r.class != Class::Dual {
                    self.errors
                        .at(&tokens, "this constraint reads no decision variable");
                    return;
                }
                let outputs = match (l.shape, r.shape) {
                    (Shape::Vector(n), Shape::Vector(m)) if n != m => {
                        self.errors.at(
                            &tokens,
                            format!("the sides have different sizes: {n} and {m} components"),
                        );
                        return;
                    }
                    (Shape::Vector(n), Shape::Scalar) | (Shape::Scalar, Shape::Vector(n)) => {
                        self.errors.at(
                            &tokens,
                            format!("compares a vector of {n} components with a scalar"),
                        );
                        return;
                    }
                    (Shape::Vector(n), _) | (_, Shape::Vector(n)) => n,
                    _ => 1,
                };
                if outputs == 1
                    && !matches!(
                        (l.shape, r.shape),
                        (Shape::Vector(_), _) | (_, Shape::Vector(_))
                    )
                {
                    let d = arith(
                        l.clone().operand(),
                        BinOp::Sub(Default::default()),
                        r.clone().operand(),
                    )
                    .tokens();
                    let splits = scalar_splits(l, r);
                    self.element(
                        scope,
                        uses,
                        param_use.clone(),
                        site,
                        ElemKind::Equality,
                        1,
                        quote!([#d]),
                        splits,
                    );
                } else {
                    let body = vector_difference(l, r, outputs);
                    let splits = vector_splits(l, r, outputs);
                    self.element(
                        scope,
                        uses,
                        param_use.clone(),
                        site,
                        ElemKind::Equality,
                        outputs,
                        body,
                        splits,
                    );
                }
            }
            RelKind::Le | RelKind::Ge => {
                let (small, big) = if ops[0].kind == RelKind::Le {
                    (0, 1)
                } else {
                    (1, 0)
                };
                if outs[small].bare.is_some() && outs[big].class != Class::Dual {
                    let params = dedup(side_params[big].clone());
                    self.bound(
                        uses,
                        site,
                        &outs[small],
                        (None, Some((&outs[big], &sides[big]))),
                        None,
                        params,
                    );
                    return;
                }
                if outs[big].bare.is_some() && outs[small].class != Class::Dual {
                    let params = dedup(side_params[small].clone());
                    self.bound(
                        uses,
                        site,
                        &outs[big],
                        (Some((&outs[small], &sides[small])), None),
                        None,
                        params,
                    );
                    return;
                }
                for (s, o) in sides.iter().zip(&outs) {
                    if let Shape::Vector(n) = o.shape {
                        self.errors.at(s, vector_inequality(s, n));
                        return;
                    }
                }
                if outs[small].class != Class::Dual && outs[big].class != Class::Dual {
                    self.errors
                        .at(&tokens, "this constraint reads no decision variable");
                    return;
                }
                let g = arith(
                    outs[small].clone().operand(),
                    BinOp::Sub(Default::default()),
                    outs[big].clone().operand(),
                )
                .tokens();
                let splits = scalar_splits(&outs[small], &outs[big]);
                self.element(
                    scope,
                    uses,
                    param_use.clone(),
                    site,
                    inequality,
                    1,
                    quote!([#g]),
                    splits,
                );
            }
            RelKind::Ne => unreachable!("rejected above"),
        }
    }

    #[allow(clippy::type_complexity)]
    fn bound(
        &mut self,
        uses: UseTable,
        site: Site,
        var: &Out,
        (lower, upper): (Option<(&Out, &Expr)>, Option<(&Out, &Expr)>),
        fixed: Option<(&Out, &Expr)>,
        params: Vec<String>,
    ) {
        if self.soft.is_some() {
            // A bound is a box of the MCP, which has no penalty form.
            let at = lower.or(upper).or(fixed).map(|(_, e)| e);
            if let Some(at) = at {
                self.errors.at(
                    at,
                    "this constraint of a `shared soft(..)` block bounds a single variable, \
                     which makes it a box bound, and box bounds are always hard; move it to a \
                     plain `shared { .. }` or a `subject_to` block",
                );
            }
            return;
        }
        let marker = var.bare.as_ref().expect("bare reference");
        let (key, piece) = uses.key_of_marker(marker).expect("recorded");
        let v = &self.names.groups[key.group].vars[key.var];
        let (target, vector) = match piece {
            UsePiece::Whole if v.vector => (BoundTarget::Whole(v.dim), true),
            UsePiece::Whole => (BoundTarget::Whole(1), false),
            UsePiece::Component(c) => (BoundTarget::Component(*c), false),
            UsePiece::Dynamic(j) => (BoundTarget::Dynamic(j.clone(), v.dim), false),
        };
        let mut value = |side: Option<(&Out, &Expr)>| -> Result<Option<BoundValue>, ()> {
            match side {
                None => Ok(None),
                Some((out, at)) => bound_value(out, vector, v.dim, at, self.errors)
                    .map(Some)
                    .ok_or(()),
            }
        };
        let (Ok(lower), Ok(upper), Ok(fixed)) = (value(lower), value(upper), value(fixed)) else {
            return;
        };
        let key = key.clone();
        self.bounds.push(BoundTemplate {
            site,
            key,
            target,
            lower,
            upper,
            fixed,
            params,
        });
    }

    /// Records an element with `body` (of type `[D; outputs]`), or with the
    /// body of the first of `splits` whose reference has a slot of its own.
    #[allow(clippy::too_many_arguments)]
    fn element(
        &mut self,
        scope: &Scope,
        uses: UseTable,
        param_use: ParamUse,
        site: Site,
        kind: ElemKind,
        outputs: usize,
        body: TokenStream,
        splits: Vec<SplitCandidate>,
    ) {
        if kind == ElemKind::Shared
            && let Some(holders) = &self.holders
            && let Some(message) = unheld(scope, &uses, holders)
        {
            self.errors.at(&self.statement, message);
            return;
        }
        let Some(mut g) = uses.gather(scope, self.errors) else {
            return;
        };
        let total: usize = g.slots.iter().map(|s| s.piece.count()).sum();
        let mut body = body;
        let mut linear = None;
        for split in splits {
            if !uses.is_exclusive(&split.marker) {
                continue;
            }
            let slots = g.slots.clone();
            match g.move_to_end(&uses, &split.marker) {
                // One linear variable per output, and something nonlinear left.
                Some(vars) if vars == outputs && vars < total => {
                    body = split.body;
                    linear = Some(LinearPart {
                        vars,
                        coefficient: split.coefficient,
                    });
                    break;
                }
                _ => g.slots = slots,
            }
        }
        let body = g.substitute(body);
        self.elements.push(ElementTemplate {
            site,
            kind,
            keys: g.keys,
            slots: g.slots,
            outputs,
            body,
            check_duplicates: g.check_duplicates,
            runtime_components: g.runtime_components,
            linear,
            soft: self.soft.clone(),
            holders: self.holders.clone().filter(|_| kind == ElemKind::Shared),
            param_use,
        });
    }
}

/// A way to write a constraint element `l - r` with one bare reference
/// entering linearly (see [`LinearPart`]).
struct SplitCandidate {
    /// The marker of the reference.
    marker: Ident,
    /// Its coefficient in every output (`+1` or `-1`).
    coefficient: f64,
    /// The element without it: an expression of type `[D; M]` that does not
    /// read the reference.
    body: TokenStream,
}

/// `Some((marker, sign))` if `out` is a single decision-variable reference,
/// possibly negated or in parentheses (`x[k][0]`, `-(x[k][0])`): `out` is
/// then `sign` times that reference.
fn linear_reference(out: &Out) -> Option<(Ident, f64)> {
    if let Some(m) = &out.bare {
        return Some((m.clone(), 1.0));
    }
    fn walk(e: &Expr) -> Option<(Ident, f64)> {
        match e {
            Expr::Paren(p) => walk(&p.expr),
            Expr::Group(g) => walk(&g.expr),
            Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => {
                walk(&u.expr).map(|(m, sign)| (m, -sign))
            }
            Expr::Verbatim(tokens) => {
                let mut trees = tokens.clone().into_iter();
                match (trees.next(), trees.next()) {
                    (Some(proc_macro2::TokenTree::Ident(id)), None)
                        if id.to_string().starts_with("__gne_use_") =>
                    {
                        Some((id, 1.0))
                    }
                    _ => None,
                }
            }
            _ => None,
        }
    }
    if out.class != Class::Dual {
        return None;
    }
    walk(&out.expr)
}

/// The splits of a scalar element `l - r`: `sign v - r` or `l - sign v`.
fn scalar_splits(l: &Out, r: &Out) -> Vec<SplitCandidate> {
    let mut splits = Vec::new();
    if let Some((marker, sign)) = linear_reference(l)
        && r.class == Class::Dual
    {
        let r = r.clone().operand().tokens();
        splits.push(SplitCandidate {
            marker,
            coefficient: sign,
            body: quote!([-#r]),
        });
    }
    if let Some((marker, sign)) = linear_reference(r)
        && l.class == Class::Dual
    {
        let l = l.tokens();
        splits.push(SplitCandidate {
            marker,
            coefficient: -sign,
            body: quote!([#l]),
        });
    }
    splits
}

/// The splits of a vector equality `l == r` of `n` components: `v - r` or
/// `l - v` for a bare vector `v`.
fn vector_splits(l: &Out, r: &Out, n: usize) -> Vec<SplitCandidate> {
    let negated = array_literal(n, &quote!(-__gne_rhs[__gne_c]));
    let n = syn::Index::from(n);
    let mut splits = Vec::new();
    if let Some(marker) = &l.bare
        && r.class == Class::Dual
    {
        let (re, rs) = (r.tokens(), r.expr.span());
        let rhs = quote_spanned!(rs=> let __gne_rhs: [D; #n] = #re;);
        splits.push(SplitCandidate {
            marker: marker.clone(),
            coefficient: 1.0,
            body: quote! {
                #rhs
                #negated
            },
        });
    }
    if let Some(marker) = &r.bare
        && l.class == Class::Dual
    {
        let (le, ls) = (l.tokens(), l.expr.span());
        let lhs = quote_spanned!(ls=> let __gne_lhs: [D; #n] = #le;);
        splits.push(SplitCandidate {
            marker: marker.clone(),
            coefficient: -1.0,
            body: quote! {
                #lhs
                __gne_lhs
            },
        });
    }
    splits
}

pub(super) fn count_statements(items: &[Item]) -> usize {
    items
        .iter()
        .map(|i| match i {
            Item::Loop(l) => count_statements(&l.body),
            Item::If(c) => count_statements(&c.then) + count_statements(&c.otherwise),
            Item::Let(_) => 0,
            Item::Stmt(_) => 1,
        })
        .sum()
}

fn vector_inequality(side: &Expr, n: usize) -> String {
    format!(
        "an inequality between vectors: `{}` has {n} components; write one constraint per component \
         (or bound a bare variable, `lo <= x[k] <= hi`, with constant bounds)",
        source_text(&side.to_token_stream())
    )
}

/// `l - r` component by component, for an equality of vectors.
fn vector_difference(l: &Out, r: &Out, n: usize) -> TokenStream {
    let ty = |o: &Out| {
        if o.class == Class::Dual {
            quote!(D)
        } else {
            quote!(f64)
        }
    };
    let (lt, rt) = (ty(l), ty(r));
    let (le, re) = (l.tokens(), r.tokens());
    let at = |name: &str, o: &Out| Out {
        expr: syn::parse_str(&format!("{name}[__gne_c]")).expect("valid"),
        class: o.class,
        shape: Shape::Scalar,
        bare: None,
        kind: None,
        poisoned: false,
    };
    let d = arith(
        at("__gne_lhs", l),
        BinOp::Sub(Default::default()),
        at("__gne_rhs", r),
    )
    .tokens();
    let components = array_literal(n, &d);
    let n = syn::Index::from(n);
    // Spanned at the user's sides, so that a function returning the wrong
    // size is reported there.
    let (ls, rs) = (l.expr.span(), r.expr.span());
    let lhs = quote_spanned!(ls=> let __gne_lhs: [#lt; #n] = #le;);
    let rhs = quote_spanned!(rs=> let __gne_rhs: [#rt; #n] = #re;);
    quote! {
        #lhs
        #rhs
        #components
    }
}

/// `[{ let __gne_c = 0; body }, ..]` with `n` components: an array literal
/// rather than `core::array::from_fn`, which moves every element (a dual
/// number of 100-600 bytes) through a `memcpy` call.
fn array_literal(n: usize, body: &TokenStream) -> TokenStream {
    let components = (0..n).map(|c| quote!({ let __gne_c: usize = #c; #body }));
    quote!([#(#components),*])
}

/// The value of a literal number (`2.0`, `-1`, `(0.5)`).
fn literal_value(e: &Expr) -> Option<f64> {
    match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Float(f),
            ..
        }) => f.base10_parse().ok(),
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_parse::<i64>().ok().map(|v| v as f64),
        Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => literal_value(&u.expr).map(|v| -v),
        Expr::Paren(p) => literal_value(&p.expr),
        _ => None,
    }
}

#[allow(dead_code)]
fn _ident(_: &Ident) {}
