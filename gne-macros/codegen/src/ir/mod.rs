//! The intermediate representation of a game: names resolved, references
//! gathered into element slots, shapes and dual-ness decided, everything
//! validated. Code generation reads only this.

pub mod affine;
mod convert;
mod expr;
mod holders;
mod intexpr;
mod items;
mod lower;
mod own_reads;
mod ranges;
mod scope;
mod sugar;
mod uses;

pub use expr::PARAM_METHODS;
pub use intexpr::IntExpr;
pub use lower::lower;
pub use scope::Env;

use proc_macro2::TokenStream;
use syn::{Attribute, Ident, Type, Visibility};

/// A validated game.
pub struct Game {
    /// Attributes and docs of the struct.
    pub attrs: Vec<Attribute>,
    /// Visibility of the struct.
    pub vis: Visibility,
    /// The struct's name.
    pub name: Ident,
    /// Runtime parameters (fields of the struct).
    pub params: Vec<Param>,
    /// The parameters read by an index or a range (they fix the game's
    /// shape), in declaration order.
    pub shape_params: Vec<Ident>,
    /// Players: single players are groups of one.
    pub groups: Vec<Group>,
    /// Cost terms and constraints that become elements.
    pub elements: Vec<ElementTemplate>,
    /// Simple bounds and fixed stages (box bounds of the MCP).
    pub bounds: Vec<BoundTemplate>,
}

/// A runtime parameter.
pub struct Param {
    /// Docs and attributes of the field.
    pub attrs: Vec<Attribute>,
    /// Name.
    pub name: Ident,
    /// Declared type.
    pub ty: Type,
    /// What the macro knows about the type.
    pub kind: ValueKind,
    /// Whether elements can be differentiated in it: an `f64`, or an array
    /// or array of arrays of them.
    pub diff: Option<DiffParam>,
}

/// A parameter that elements can be differentiated in (see
/// `gne_core::parameter`).
#[derive(Clone)]
pub enum DiffParam {
    /// `f64`.
    Scalar,
    /// `[f64; n]`.
    Array,
    /// `[[f64; n]; m]`, its entries numbered row by row.
    Matrix,
}

impl DiffParam {
    /// The kind of a parameter of type `ty`, if it is differentiable.
    pub fn of_type(ty: &Type) -> Option<DiffParam> {
        let is_f64 =
            |t: &Type| matches!(t, Type::Path(p) if p.qself.is_none() && p.path.is_ident("f64"));
        match ty {
            t if is_f64(t) => Some(DiffParam::Scalar),
            Type::Array(a) if is_f64(&a.elem) => Some(DiffParam::Array),
            Type::Array(a) => match &*a.elem {
                Type::Array(r) if is_f64(&r.elem) => Some(DiffParam::Matrix),
                _ => None,
            },
            Type::Paren(p) => DiffParam::of_type(&p.elem),
            Type::Group(g) => DiffParam::of_type(&g.elem),
            _ => None,
        }
    }
}

/// What the macro can tell about a parameter's type from its spelling.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueKind {
    /// `f64` or `f32`.
    Float,
    /// A primitive integer type.
    Int,
    /// `[T; n]`.
    Array(Box<ValueKind>, Option<usize>),
    /// Anything else (a user type).
    Other,
}

/// A player, or a group of indexed players written once.
pub struct Group {
    /// Name (`car1`, or `car` for `car[i]`).
    pub name: Ident,
    /// The index variable and the number of players, for indexed players.
    pub index: Option<(Ident, usize)>,
    /// Index of the group's first player among all players.
    pub first_player: usize,
    /// Decision variables, in declaration order.
    pub vars: Vec<Var>,
    /// Its block had a syntax error (reported): references to it are not
    /// checked, so that the one error does not cause others.
    pub broken: bool,
}

impl Group {
    /// Number of players in the group.
    pub fn size(&self) -> usize {
        self.index.as_ref().map_or(1, |(_, n)| *n)
    }
}

/// A decision variable of a player.
pub struct Var {
    /// Name.
    pub name: Ident,
    /// Components per stage.
    pub dim: usize,
    /// Declared with `[n]` (an array per stage), rather than a scalar.
    pub vector: bool,
    /// The stages, for staged variables.
    pub stages: Option<StageRange>,
}

/// The stages of a staged variable.
#[derive(Clone)]
pub struct StageRange {
    /// First stage.
    pub start: IntExpr,
    /// End of the range as written.
    pub end: IntExpr,
    /// `..=`
    pub inclusive: bool,
    /// The range as written (`0..=horizon`).
    pub text: String,
}

/// A `for` loop around a template.
#[derive(Clone)]
pub struct LoopIr {
    /// Loop variable.
    pub var: Ident,
    /// Start.
    pub start: IntExpr,
    /// End as written.
    pub end: IntExpr,
    /// `..=`
    pub inclusive: bool,
}

/// Where a template comes from: which block, which statement, which loops.
pub struct Site {
    /// The player group, or `None` for the `shared` block.
    pub group: Option<usize>,
    /// Which section.
    pub section: Section,
    /// Index of the statement in its section (source order).
    pub index: usize,
    /// Enclosing loops, outermost first.
    pub loops: Vec<LoopIr>,
    /// The statement as written.
    pub source: String,
    /// The players of its group it applies to (group-relative, increasing;
    /// `None`: all), as selected by `if` items.
    pub players: Option<Vec<usize>>,
    /// For a statement split into several templates (its structure depends
    /// on the player index or a loop variable): this template's number and
    /// the compile-time environments it applies to, each a list of
    /// (name, value) pairs.
    pub case: Option<(usize, Vec<EnvPairs>)>,
}

/// A compile-time environment as (name, value) pairs in name order.
pub type EnvPairs = Vec<(String, i64)>;

/// The block a statement is written in.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Section {
    /// `minimize`
    Minimize,
    /// `subject_to`
    SubjectTo,
    /// `shared`
    Shared,
    /// A `x[0] = value` clause of a declaration.
    Declaration,
}

impl Section {
    /// The name used in labels and key variants.
    pub fn label(self) -> &'static str {
        match self {
            Section::Minimize => "minimize",
            Section::SubjectTo => "subject_to",
            Section::Shared => "shared",
            Section::Declaration => "declaration",
        }
    }
}

/// What an element means.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ElemKind {
    /// A cost term.
    Cost,
    /// Private equalities `h = 0`.
    Equality,
    /// Private inequalities `g <= 0`.
    Inequality,
    /// Shared inequalities `s <= 0`.
    Shared,
}

/// The player index of a reference, as known at compile time.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlayerValues {
    /// The same player in every case.
    Const(i64),
    /// One value per enumerated environment of the player index and the
    /// constant-range loop variables.
    PerEnv(Vec<i64>),
}

impl PlayerValues {
    /// The value in environment `env` (an index into the scope's environments).
    pub fn at(&self, env: usize) -> i64 {
        match self {
            PlayerValues::Const(v) => *v,
            PlayerValues::PerEnv(values) => values[env],
        }
    }
}

/// Which player of a group a reference reads.
#[derive(Clone)]
pub struct PlayerRef {
    /// Compile-time values.
    pub values: PlayerValues,
    /// A `usize` expression computing it at runtime (group-relative).
    pub runtime: TokenStream,
    /// As written (`car[1 - i]`, `car1`).
    pub text: String,
}

/// A (block, stage) that an element reads: one player's variable at one stage.
#[derive(Clone)]
pub struct RefKey {
    /// The player group.
    pub group: usize,
    /// Which player of the group.
    pub player: PlayerRef,
    /// Index of the variable in the group.
    pub var: usize,
    /// The stage, for staged variables.
    pub stage: Option<IntExpr>,
    /// As written (`car[1 - i].x[k + 1]`).
    pub text: String,
}

/// A piece of an element's local vector.
#[derive(Clone)]
pub struct Slot {
    /// Which reference.
    pub key: usize,
    /// What of it is gathered.
    pub piece: SlotPiece,
    /// The local binding in the generated `eval`.
    pub binding: Ident,
}

/// What part of a (block, stage) a slot gathers.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SlotPiece {
    /// All `dim` components (an array binding), or the scalar itself.
    Whole {
        /// Number of components.
        dim: usize,
        /// The variable is a scalar (binding of type `D`, not `[D; 1]`).
        scalar: bool,
    },
    /// One constant component (a scalar binding).
    Component(usize),
}

impl SlotPiece {
    /// Number of local variables.
    pub fn count(self) -> usize {
        match self {
            SlotPiece::Whole { dim, .. } => dim,
            SlotPiece::Component(_) => 1,
        }
    }
}

/// A cost term or constraint, instantiated for every iteration of its loops
/// (and every player of its group).
pub struct ElementTemplate {
    /// Where it comes from.
    pub site: Site,
    /// What it means.
    pub kind: ElemKind,
    /// The (block, stage) references, in order of first appearance.
    pub keys: Vec<RefKey>,
    /// The local vector, slot by slot.
    pub slots: Vec<Slot>,
    /// Number of outputs `M`.
    pub outputs: usize,
    /// The body of `eval` after the slot bindings: an expression of type `[D; M]`.
    pub body: TokenStream,
    /// Two references might coincide for some parameters: check at runtime.
    pub check_duplicates: bool,
    /// Component indices only known at runtime: `(key, index, dim)`, checked
    /// when the structure is built, so that `eval` never indexes out of range.
    pub runtime_components: Vec<(usize, IntExpr, usize)>,
    /// The constraint is `+-v - f(..)` (or `f(..) -+ v`) for a bare reference
    /// `v` that `f` does not read: `v` is the last slot, and `body` computes
    /// only the nonlinear part `f` over the other slots.
    pub linear: Option<LinearPart>,
    /// For a shared constraint of a `shared soft(..)` block: its penalty.
    pub soft: Option<SoftPenalty>,
    /// For a shared constraint of a `shared(..)` block: its holders (global
    /// player indices, increasing); `None`: every player who reads it.
    pub holders: Option<Vec<usize>>,
    /// How it reads the differentiable parameters.
    pub param_use: ParamUse,
}

/// Which differentiable parameters an element reads, and how.
#[derive(Clone, Default)]
pub struct ParamUse {
    /// Read only where the generated code can follow their derivative
    /// (arithmetic, the functions of `gne_core::parameter::METHODS`, the
    /// kinks): the element's parameter variant reads them as dual numbers.
    pub reads: Vec<String>,
    /// Read (also) inside a call, a cast or another expression whose
    /// derivative is unknown: no exact derivative in them.
    pub opaque: Vec<String>,
}

/// The penalty of a soft shared constraint.
#[derive(Clone)]
pub struct SoftPenalty {
    /// `exact` (L1) rather than `quadratic`.
    pub exact: bool,
    /// The weight, an `f64` expression of parameters.
    pub weight: TokenStream,
    /// The weight as written.
    pub text: String,
    /// The parameters the weight reads.
    pub params: Vec<String>,
}

/// The linear part of a split element: its last slot (`L` local variables)
/// enters output `c` as `coefficient * v_c`, with `L == M`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearPart {
    /// Number of linear local variables `L` (the last slot's size).
    pub vars: usize,
    /// `+1.0` or `-1.0`: the coefficient of linear variable `c` in output `c`
    /// (every other coefficient is zero).
    pub coefficient: f64,
}

impl ElementTemplate {
    /// Number of local variables `K`.
    pub fn num_vars(&self) -> usize {
        self.slots.iter().map(|s| s.piece.count()).sum()
    }

    /// Number of local variables that enter nonlinearly (`K - L` for a split
    /// element, `K` otherwise): the slots before the linear one.
    pub fn nonlinear_vars(&self) -> usize {
        self.num_vars() - self.linear.map_or(0, |l| l.vars)
    }
}

/// What of a variable a bound applies to.
#[derive(Clone)]
pub enum BoundTarget {
    /// The whole stage vector (or the scalar).
    Whole(usize),
    /// One component known at compile time.
    Component(usize),
    /// One component known at runtime.
    Dynamic(Box<IntExpr>, usize),
}

/// A simple bound `lo <= v <= hi` (or `v == c`) on a bare variable.
pub struct BoundTemplate {
    /// Where it comes from.
    pub site: Site,
    /// The variable reference.
    pub key: RefKey,
    /// What of it is bounded.
    pub target: BoundTarget,
    /// The lower bound.
    pub lower: Option<BoundValue>,
    /// The upper bound.
    pub upper: Option<BoundValue>,
    /// `v == c`: one value for both (evaluated once).
    pub fixed: Option<BoundValue>,
    /// Parameters that the bound values read, for error messages.
    pub params: Vec<String>,
}

/// A bound value: an `f64` expression, or an array of them.
pub struct BoundValue {
    /// The expression (parameters rewritten).
    pub tokens: TokenStream,
    /// A scalar (broadcast to a whole vector) or an array.
    pub array: Option<usize>,
}
