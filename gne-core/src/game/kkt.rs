//! The KKT system of a game with shared-multiplier weights, as an [`Mcp`].
//!
//! For every active player `i`, the rows of its primal variables are
//!
//! ```text
//! grad_{x_i} [ J_i + mu_i' h_i + lambda_i' g_i + (A_i sigma)' s ]
//! ```
//!
//! and the multiplier rows are the constraints: `h(x)` for `mu` (free),
//! `-g(x) >= 0` for `lambda >= 0` and `-s(x) >= 0` for `sigma >= 0`. Players
//! that are not active keep their primal variables at given constants; their
//! private constraints and multipliers do not appear at all, and neither do
//! shared constraints that touch no active player.
//!
//! The sparsity pattern and, for every element, the storage slot of every
//! local contribution are computed once at construction; evaluation is a
//! gather, one element evaluation, and a scatter, with no allocation.

use std::sync::Arc;

use crate::element::{DerivativeOrder, ElementOutput};
use crate::float::all_finite;
use crate::mcp::{JacobianPattern, Mcp, natural_residual};
use crate::reserved::Reserved;
use crate::solver::{Solver, SolverSettings};

use super::layout::NONE;

use super::{
    ElementFailure, ElementKind, ElementSpec, Game, GameError, GameStructure, KktLayout,
    ParameterEntry, ParameterRead, SharedPenalty, SharedWeights,
};

/// A Hessian slot left out of the pattern because the element's spec
/// declares the variable linear ([`ElementSpec::linear_vars`]): a nonzero
/// there is an error in the spec.
const PRUNED: usize = usize::MAX - 1;
/// A slot left out of the pattern because probing the element
/// ([`DerivativeOrder::Sparsity`]) found the entry structurally zero. A
/// nonzero there (a branch the probe did not take) is left out of the
/// Jacobian and recorded, so that the next pattern includes it.
const PROBED: usize = usize::MAX - 2;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Cost,
    Equality,
    Inequality,
    Shared,
}

/// Precomputed scatter targets of one element.
#[derive(Debug, Clone)]
struct ElementPlan<K> {
    element: usize,
    key: K,
    role: Role,
    vars: Vec<usize>,
    outputs: usize,
    /// z index of the first multiplier (constraints only).
    first_mult: usize,
    /// Global shared row of the first output (shared elements only).
    shared_row: usize,
    /// Per local variable: the z row that receives this element's
    /// stationarity contribution, or `NONE`.
    holder_z: Vec<usize>,
    /// Per local variable: the player owning that row (for weights).
    holder_player: Vec<usize>,
    /// `k x k`: slot of `(holder row a, primal column b)`, `NONE` (a fixed
    /// variable), `PRUNED` (declared linear) or `PROBED` (structurally zero).
    hess_slots: Vec<usize>,
    /// The local variables with a stationarity row: `(a, holder_z[a])`.
    holders: Vec<(usize, usize)>,
    /// Their rows alone (`holder_z` when every variable has one).
    holder_rows: Vec<usize>,
    /// Constraint Jacobian entries in the pattern: `(c k + b, slot of
    /// (multiplier row c, primal column b))`. Compact lists rather than
    /// `m x k` slot tables: most entries of a dynamics element are
    /// structurally zero, and branching on each cost a third of the scatter.
    row_entries: Vec<(usize, usize)>,
    /// Their transposes in the pattern: holder row `a`, multiplier column `c`.
    col_entries: Vec<ColEntry>,
    /// Indices `c k + b` of every entry the probe found structurally zero:
    /// a nonzero there is a branch the probe did not take.
    probed_entries: Vec<usize>,
}

/// One entry `(holder row a, multiplier column c)` of an element's
/// transposed constraint Jacobian.
#[derive(Debug, Clone, Copy)]
struct ColEntry {
    /// `c k + a` in the element's Jacobian.
    index: usize,
    slot: usize,
    /// Index of its weight in `KktAssembly::weights`: the shared-multiplier
    /// weight for shared elements, the trailing 1 otherwise.
    weight: usize,
}

/// A cost term, kept for per-player cost evaluation.
#[derive(Debug, Clone)]
struct CostTerm<K> {
    element: usize,
    player: usize,
    key: K,
    vars: Vec<usize>,
}

/// Everything of a KKT system except the game reference: owned, so that a
/// solver can keep it across solves while the game's parameters change.
#[derive(Debug, Clone)]
pub(crate) struct KktAssembly<K> {
    /// Shared with the solutions solved on it (read-only after building).
    layout: Arc<KktLayout>,
    plans: Vec<ElementPlan<K>>,
    costs: Vec<CostTerm<K>>,
    labels: Vec<String>,
    num_players: usize,
    num_shared: usize,
    /// `num_players x num_shared`: whether player `p` holds shared row `r`.
    holds_shared: Vec<bool>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pattern: JacobianPattern,
    /// The pattern with every element dense, for the LU's column order.
    ordering_hint: JacobianPattern,
    /// Effective weights (row-major player x shared row): the caller's, or all
    /// ones when a single player is active.
    weights: Vec<f64>,
    x_full: Vec<f64>,
    x_local: Vec<f64>,
    out: ElementOutput,
    /// One multiplier-weighted Hessian row, summed over an element's outputs.
    hess_row: Vec<f64>,
    /// Per plan: the nonlinear set its last second-order evaluation found,
    /// expected again by the next ([`ElementOutput::expect_nonlinear`]).
    nonlinear_sets: Vec<u64>,
    last_error: Option<(usize, usize)>,
    /// The element's variable values at `last_error`.
    last_error_inputs: Reserved<f64>,
    /// Elements that wrote a nonzero outside their probed pattern (in
    /// increasing order, each once): their Jacobian entries there were left
    /// out.
    probe_violations: Vec<usize>,
    /// How each shared row of the game binds (by global shared row).
    penalties: Vec<SharedPenalty>,
    /// The sigma rows under a quadratic penalty, which add `sigma / w` to
    /// their residual.
    quadratic_rows: Vec<QuadraticRow>,
}

/// A sigma row `-s(x) + sigma / w` of a quadratically penalised shared row.
#[derive(Debug, Clone, Copy)]
struct QuadraticRow {
    /// The row (and column) in `z`.
    z: usize,
    /// Its diagonal entry in the Jacobian's values.
    diagonal: usize,
    /// `1 / w`.
    inverse_weight: f64,
}

/// The structural sparsity of one element, the union over the probe points:
/// per output, the variables it depends on and its nonlinear variables.
struct ProbedSparsity {
    depends: Vec<u64>,
    nonlinear: Vec<u64>,
}

impl ProbedSparsity {
    fn depends(&self, c: usize, b: usize) -> bool {
        self.depends[c] >> b & 1 == 1
    }

    /// Whether some output's Hessian can have entry `(a, b)`.
    fn hessian(&self, a: usize, b: usize) -> bool {
        self.nonlinear
            .iter()
            .any(|&s| s >> a & 1 == 1 && s >> b & 1 == 1)
    }
}

/// An element that takes part in a KKT system, before its slots are known.
struct Draft {
    element: usize,
    role: Role,
    /// Per local variable: the stationarity row it contributes to, or `NONE`.
    holder_z: Vec<usize>,
    /// Per local variable: its column in `z`, or `NONE` (a fixed variable).
    local_z: Vec<usize>,
    /// `None`: every entry may be nonzero.
    probed: Option<ProbedSparsity>,
}

impl Draft {
    /// Whether the Lagrangian Hessian of `el` can have entry `(a, b)`:
    /// both variables exist in `z`, neither is declared linear, and the
    /// probe (if any) found a second derivative there.
    fn hessian_entry<K>(&self, el: &ElementSpec<K>, a: usize, b: usize) -> bool {
        let nonlinear = el.vars.len() - el.linear_vars;
        self.holder_z[a] != NONE
            && self.local_z[b] != NONE
            && a < nonlinear
            && b < nonlinear
            && self.probed.as_ref().is_none_or(|p| p.hessian(a, b))
    }

    /// Whether output `c` can depend on local variable `b`.
    fn depends(&self, c: usize, b: usize) -> bool {
        self.probed.as_ref().is_none_or(|p| p.depends(c, b))
    }
}

/// Probes `el` ([`DerivativeOrder::Sparsity`]) at each of `points` (full
/// primal vectors) and returns the union of its sparsity, or `None` if it is
/// unknown (more than 64 variables).
fn probe_sparsity<G: Game>(
    game: &G,
    key: &G::Key,
    el: &ElementSpec<G::Key>,
    points: &[Vec<f64>],
    x_local: &mut [f64],
    out: &mut ElementOutput,
) -> Option<ProbedSparsity> {
    let k = el.vars.len();
    if k > 64 {
        return None;
    }
    let mut probed = ProbedSparsity {
        depends: vec![0; el.outputs],
        nonlinear: vec![0; el.outputs],
    };
    for point in points {
        for (b, &v) in el.vars.iter().enumerate() {
            x_local[b] = point[v];
        }
        // A value that is not finite here still has a valid structure.
        let _ = game.eval_element(key, &x_local[..k], DerivativeOrder::Sparsity, out);
        for c in 0..el.outputs {
            let (depends, nonlinear) = out.sparsity(c)?;
            probed.depends[c] |= depends;
            probed.nonlinear[c] |= nonlinear;
        }
    }
    Some(probed)
}

/// Where elements are probed for their sparsity: `x` projected onto the
/// bounds, and a second, generic point (so that a branch taken only at `x`,
/// e.g. at zero, does not decide the pattern alone).
fn probe_points(x: &[f64], lower: &[f64], upper: &[f64]) -> Vec<Vec<f64>> {
    let at_x = x
        .iter()
        .zip(lower.iter().zip(upper))
        .map(|(&v, (&l, &u))| v.clamp(l, u))
        .collect();
    let generic = x
        .iter()
        .zip(lower.iter().zip(upper))
        .enumerate()
        .map(|(i, (&v, (&l, &u)))| (v + 0.37 + 0.11 * (i % 7) as f64).clamp(l, u))
        .collect();
    vec![at_x, generic]
}

impl<K: Clone> KktAssembly<K> {
    /// The assembly for `structure`, with the pattern pruned to each
    /// element's probed sparsity except for the elements in `dense`.
    pub(crate) fn new<G: Game<Key = K>>(
        game: &G,
        structure: &GameStructure<K>,
        weights: &SharedWeights,
        active: &[usize],
        x_fixed: &[f64],
        dense: &[usize],
    ) -> Result<Self, GameError> {
        structure.validate()?;
        weights.check_shape(structure)?;
        let layout = KktLayout::new(structure, active)?;
        let n = structure.num_vars();
        if x_fixed.len() != n {
            return Err(GameError::LengthMismatch {
                what: "fixed primal point",
                expected: n,
                found: x_fixed.len(),
            });
        }
        let (max_vars, max_outputs) = structure.max_element_size();
        let points = probe_points(x_fixed, &structure.lower, &structure.upper);
        let mut x_local = vec![0.0; max_vars];
        let mut out = ElementOutput::new(max_vars, max_outputs);

        let owner: Vec<usize> = {
            let mut o = vec![0; n];
            for (p, pl) in structure.players.iter().enumerate() {
                o[pl.vars.clone()].fill(p);
            }
            o
        };

        // First pass: which elements take part, and their entries.
        let mut drafts = Vec::new();
        let mut entries: Vec<(usize, usize)> = (0..layout.dim()).map(|i| (i, i)).collect();
        // Every element dense: the pattern the LU's column order is computed
        // from (see `Solver::with_ordering_hint`).
        let mut block_entries = entries.clone();
        for (e, el) in structure.elements.iter().enumerate() {
            let local_z: Vec<usize> = el.vars.iter().map(|&v| layout.var_z_raw(v)).collect();
            // The player whose stationarity rows receive the element (`None`:
            // its active holders, for shared constraints).
            let (role, holder) = match el.kind {
                ElementKind::Cost { player } => (Role::Cost, Some(player)),
                ElementKind::Equality { player } => (Role::Equality, Some(player)),
                ElementKind::Inequality { player } => (Role::Inequality, Some(player)),
                ElementKind::Shared => (Role::Shared, None),
            };
            let holder_z: Vec<usize> = el
                .vars
                .iter()
                .zip(&local_z)
                .map(|(&v, &z)| {
                    let holds = match holder {
                        Some(p) => owner[v] == p,
                        None => structure.holds(e, owner[v]),
                    };
                    if z != NONE && holds { z } else { NONE }
                })
                .collect();
            let is_constraint = role != Role::Cost;
            if is_constraint && layout.element_mult(e) == NONE {
                continue; // an inactive player's constraint, or a shared one nobody active touches
            }
            if !is_constraint && holder_z.iter().all(|&z| z == NONE) {
                continue; // contributes to no active stationarity row
            }
            let probed = if dense.contains(&e) {
                None
            } else {
                probe_sparsity(game, &el.key, el, &points, &mut x_local, &mut out)
            };
            let d = Draft {
                element: e,
                role,
                holder_z,
                local_z,
                probed,
            };
            let k = el.vars.len();
            for a in 0..k {
                for b in 0..k {
                    if d.hessian_entry(el, a, b) {
                        entries.push((d.holder_z[a], d.local_z[b]));
                    }
                    if d.holder_z[a] != NONE && d.local_z[b] != NONE {
                        block_entries.push((d.holder_z[a], d.local_z[b]));
                    }
                }
            }
            if is_constraint {
                let first = layout.element_mult(e);
                for c in 0..el.outputs {
                    for b in 0..k {
                        if d.local_z[b] != NONE && d.depends(c, b) {
                            entries.push((first + c, d.local_z[b]));
                        }
                        if d.holder_z[b] != NONE && d.depends(c, b) {
                            entries.push((d.holder_z[b], first + c));
                        }
                        if d.local_z[b] != NONE {
                            block_entries.push((first + c, d.local_z[b]));
                        }
                        if d.holder_z[b] != NONE {
                            block_entries.push((d.holder_z[b], first + c));
                        }
                    }
                }
            }
            drafts.push(d);
        }
        let pattern = JacobianPattern::from_entries_merged(layout.dim(), &entries)?;
        let ordering_hint = JacobianPattern::from_entries_merged(layout.dim(), &block_entries)?;

        let slot = |r: usize, c: usize| -> usize {
            if r == NONE || c == NONE {
                NONE
            } else {
                pattern
                    .position(r, c)
                    .expect("every contribution is in the pattern")
            }
        };
        // A slot, or why there is none.
        let slot_or = |r: usize, c: usize, present: bool, absent: usize| -> usize {
            match (r == NONE || c == NONE, present) {
                (true, _) => NONE,
                (false, true) => slot(r, c),
                (false, false) => absent,
            }
        };
        let mut plans = Vec::with_capacity(drafts.len());
        for d in drafts {
            let el = &structure.elements[d.element];
            let (k, m) = (el.vars.len(), el.outputs);
            let nonlinear = k - el.linear_vars;
            let mut hess_slots = vec![NONE; k * k];
            for a in 0..k {
                for b in 0..k {
                    let absent = if a < nonlinear && b < nonlinear {
                        PROBED
                    } else {
                        PRUNED
                    };
                    hess_slots[a * k + b] = slot_or(
                        d.holder_z[a],
                        d.local_z[b],
                        d.hessian_entry(el, a, b),
                        absent,
                    );
                }
            }
            let first_mult = layout.element_mult(d.element);
            let holder_player: Vec<usize> = el.vars.iter().map(|&v| owner[v]).collect();
            let shared_row = layout.element_shared_row(d.element);
            let (mut row_entries, mut col_entries, mut probed_entries) =
                (Vec::new(), Vec::new(), Vec::new());
            if d.role != Role::Cost {
                let num_shared = structure.num_shared();
                let unit_weight = structure.players.len() * num_shared;
                for c in 0..m {
                    for (b, &owner_b) in holder_player.iter().enumerate() {
                        let index = c * k + b;
                        let present = d.depends(c, b);
                        if d.local_z[b] != NONE && present {
                            row_entries.push((index, slot(first_mult + c, d.local_z[b])));
                        }
                        if d.holder_z[b] != NONE && present {
                            col_entries.push(ColEntry {
                                index,
                                slot: slot(d.holder_z[b], first_mult + c),
                                weight: if d.role == Role::Shared {
                                    owner_b * num_shared + shared_row + c
                                } else {
                                    unit_weight
                                },
                            });
                        }
                        if (d.local_z[b] != NONE || d.holder_z[b] != NONE) && !present {
                            probed_entries.push(index);
                        }
                    }
                }
            }
            let holders: Vec<(usize, usize)> = (d.holder_z.iter().enumerate())
                .filter(|&(_, &r)| r != NONE)
                .map(|(a, &r)| (a, r))
                .collect();
            let holder_rows = holders.iter().map(|&(_, r)| r).collect();
            plans.push(ElementPlan {
                element: d.element,
                key: el.key.clone(),
                role: d.role,
                vars: el.vars.clone(),
                outputs: m,
                first_mult,
                shared_row,
                holder_player,
                holder_z: d.holder_z,
                holders,
                holder_rows,
                hess_slots,
                row_entries,
                col_entries,
                probed_entries,
            });
        }

        let costs = structure
            .elements
            .iter()
            .enumerate()
            .filter_map(|(e, el)| match el.kind {
                ElementKind::Cost { player } => Some(CostTerm {
                    element: e,
                    player,
                    key: el.key.clone(),
                    vars: el.vars.clone(),
                }),
                _ => None,
            })
            .collect();

        let (lower, upper) = layout.bounds(structure);
        let mut asm = Self {
            nonlinear_sets: vec![0; plans.len()],
            plans,
            costs,
            labels: structure.elements.iter().map(|e| e.label.clone()).collect(),
            num_players: structure.players.len(),
            num_shared: structure.num_shared(),
            holds_shared: holds_shared(structure),
            lower,
            upper,
            pattern,
            ordering_hint,
            weights: Vec::new(),
            x_full: vec![0.0; n],
            x_local,
            out,
            hess_row: vec![0.0; max_vars],
            last_error: None,
            last_error_inputs: Reserved::with_capacity(max_vars),
            probe_violations: Vec::new(),
            layout: Arc::new(layout),
            penalties: Vec::new(),
            quadratic_rows: Vec::new(),
        };
        asm.set_weights(weights)?;
        asm.set_fixed_primal(x_fixed)?;
        let mut penalties = vec![SharedPenalty::Hard; asm.num_shared];
        game.shared_penalties(&mut penalties)?;
        asm.set_penalties(&penalties)?;
        Ok(asm)
    }

    /// An empty stand-in, for moving an assembly in and out of a cache.
    pub(crate) fn placeholder() -> Self {
        Self {
            layout: Arc::new(KktLayout::empty()),
            plans: Vec::new(),
            costs: Vec::new(),
            labels: Vec::new(),
            num_players: 0,
            num_shared: 0,
            holds_shared: Vec::new(),
            lower: Vec::new(),
            upper: Vec::new(),
            pattern: JacobianPattern::dense(0),
            ordering_hint: JacobianPattern::dense(0),
            weights: Vec::new(),
            x_full: Vec::new(),
            x_local: Vec::new(),
            out: ElementOutput::new(0, 0),
            hess_row: Vec::new(),
            nonlinear_sets: Vec::new(),
            last_error: None,
            last_error_inputs: Reserved::default(),
            probe_violations: Vec::new(),
            penalties: Vec::new(),
            quadratic_rows: Vec::new(),
        }
    }

    /// Where everything lives in `z`.
    pub(crate) fn layout(&self) -> &KktLayout {
        &self.layout
    }

    /// The first element that failed in the last evaluation: its index, the
    /// output, and its variables' values there.
    pub(crate) fn last_failure(&self) -> Option<(usize, usize, &[f64])> {
        self.last_error
            .map(|(e, c)| (e, c, self.last_error_inputs.as_slice()))
    }

    /// Elements whose Jacobian had nonzeros outside their probed pattern
    /// since the assembly was built (see [`KktSystem::probe_violations`]).
    pub(crate) fn probe_violations(&self) -> &[usize] {
        &self.probe_violations
    }

    /// A solver for this assembly's pattern, with its ordering hint.
    pub(crate) fn solver(&self, settings: &SolverSettings) -> Result<Solver, GameError> {
        Ok(Solver::with_ordering_hint(
            &self.pattern,
            &self.ordering_hint,
            settings.clone(),
        )?)
    }

    /// Adopts the bounds of `structure`, of the shape this assembly was
    /// built for.
    pub(crate) fn update_bounds(&mut self, structure: &GameStructure<K>) {
        self.layout
            .write_bounds(structure, &mut self.lower, &mut self.upper);
        self.apply_penalties();
    }

    /// How every shared row of the game binds from now on (one entry per
    /// global shared row; rows outside this system are ignored).
    pub(crate) fn set_penalties(&mut self, penalties: &[SharedPenalty]) -> Result<(), GameError> {
        if penalties.len() != self.num_shared {
            return Err(GameError::LengthMismatch {
                what: "shared penalties (one per shared row)",
                expected: self.num_shared,
                found: penalties.len(),
            });
        }
        for p in penalties {
            p.validate()?;
        }
        self.penalties.clear();
        self.penalties.extend_from_slice(penalties);
        self.apply_penalties();
        Ok(())
    }

    /// The penalties in force, by global shared row.
    pub(crate) fn penalties(&self) -> &[SharedPenalty] {
        &self.penalties
    }

    /// Sigma bounds and quadratic rows from `penalties`.
    fn apply_penalties(&mut self) {
        self.quadratic_rows.clear();
        let first = self.layout.sigma_range().start;
        for (k, &row) in self.layout.sigma_shared_rows().iter().enumerate() {
            let z = first + k;
            self.upper[z] = f64::INFINITY;
            match self.penalties.get(row).copied().unwrap_or_default() {
                SharedPenalty::Hard => {}
                SharedPenalty::Exact { weight } => self.upper[z] = weight,
                SharedPenalty::Quadratic { weight } => self.quadratic_rows.push(QuadraticRow {
                    z,
                    diagonal: self
                        .pattern
                        .position(z, z)
                        .expect("every diagonal entry is in the pattern"),
                    inverse_weight: 1.0 / weight,
                }),
            }
        }
    }

    pub(crate) fn set_weights(&mut self, weights: &SharedWeights) -> Result<(), GameError> {
        if weights.num_players() != self.num_players || weights.num_shared() != self.num_shared {
            return Err(GameError::LengthMismatch {
                what: "shared weights (players x shared rows)",
                expected: self.num_players * self.num_shared,
                found: weights.num_players() * weights.num_shared(),
            });
        }
        self.weights.clear();
        if self.layout.active_players().len() == 1 {
            // A lone player's multiplier is its own, actual one.
            self.weights.resize(self.num_players * self.num_shared, 1.0);
        } else {
            self.weights.extend_from_slice(weights.values());
        }
        // The weight of every entry of a constraint that is not shared.
        self.weights.push(1.0);
        Ok(())
    }

    pub(crate) fn set_fixed_primal(&mut self, x: &[f64]) -> Result<(), GameError> {
        let n = self.x_full.len();
        if x.len() != n {
            return Err(GameError::LengthMismatch {
                what: "fixed primal point",
                expected: n,
                found: x.len(),
            });
        }
        for (v, &xv) in x.iter().enumerate() {
            if self.layout.z_of_var(v).is_none() && !xv.is_finite() {
                return Err(GameError::NonFiniteInput {
                    what: "fixed primal point",
                    index: v,
                });
            }
        }
        self.x_full.copy_from_slice(x);
        Ok(())
    }

    /// Copies the primal part of `z` into `x_full`.
    fn load_primal(&mut self, z: &[f64]) {
        for (zi, &zv) in z[self.layout.primal_range()].iter().enumerate() {
            let v = self.layout.var_of_z(zi).expect("primal entry");
            self.x_full[v] = zv;
        }
    }

    fn assemble<G: Game<Key = K>>(
        &mut self,
        game: &G,
        z: &[f64],
        f: &mut [f64],
        mut jac: Option<&mut [f64]>,
    ) {
        self.load_primal(z);
        f.fill(0.0);
        if let Some(j) = jac.as_deref_mut() {
            j.fill(0.0);
        }
        let order = if jac.is_some() {
            DerivativeOrder::Hessian
        } else {
            DerivativeOrder::Gradient
        };
        self.last_error = None;
        for p in 0..self.plans.len() {
            let plan = &self.plans[p];
            let k = plan.vars.len();
            for (b, &v) in plan.vars.iter().enumerate() {
                self.x_local[b] = self.x_full[v];
            }
            if order == DerivativeOrder::Hessian {
                self.out.expect_nonlinear(self.nonlinear_sets[p]);
            }
            let evaluated = game.eval_element(&plan.key, &self.x_local[..k], order, &mut self.out);
            if order == DerivativeOrder::Hessian {
                self.nonlinear_sets[p] = self.out.found_nonlinear();
            }
            if let Err(err) = evaluated {
                if self.last_error.is_none() {
                    self.last_error = Some((plan.element, err.output));
                    self.last_error_inputs.clear();
                    self.last_error_inputs.extend_from_slice(&self.x_local[..k]);
                }
                continue;
            }
            let out = &self.out;
            let mut outside_probe = false;
            let consistent = match jac.as_deref_mut() {
                Some(jac) => scatter_with_jacobian(
                    plan,
                    out,
                    z,
                    &self.weights,
                    self.num_shared,
                    &mut self.hess_row,
                    f,
                    Slots {
                        jac,
                        outside_probe: &mut outside_probe,
                    },
                ),
                None => {
                    scatter_residual(plan, out, z, &self.weights, self.num_shared, f);
                    Ok(())
                }
            };
            if let Err(output) = consistent
                && self.last_error.is_none()
            {
                self.last_error = Some((plan.element, output));
                self.last_error_inputs.clear();
                self.last_error_inputs.extend_from_slice(&self.x_local[..k]);
            }
            if outside_probe && let Err(at) = self.probe_violations.binary_search(&plan.element) {
                self.probe_violations.insert(at, plan.element);
            }
        }
        for row in &self.quadratic_rows {
            f[row.z] += row.inverse_weight * z[row.z];
            if let Some(j) = jac.as_deref_mut() {
                j[row.diagonal] += row.inverse_weight;
            }
        }
        if self.last_error.is_some() {
            // The solver sees NaN and reports a non-finite evaluation.
            f.fill(f64::NAN);
        }
    }

    /// `dF/dp` at `z` for one parameter entry into `df`, and the partial
    /// derivatives of the players' costs into `dcost`: each element's
    /// derivative in the parameter scattered as `assemble` scatters its
    /// value and gradient (`F` is linear in them for fixed `z`).
    fn parameter_derivative<G: Game<Key = K>>(
        &mut self,
        game: &G,
        z: &[f64],
        entry: ParameterEntry,
        name: &str,
        df: &mut [f64],
        dcost: &mut [f64],
    ) -> Result<(), GameError> {
        self.load_primal(z);
        df.fill(0.0);
        dcost.fill(0.0);
        // One element's derivative in the parameter, at `x_full`, into `out`.
        let eval = |game: &G,
                    x_full: &[f64],
                    x_local: &mut [f64],
                    out: &mut ElementOutput,
                    (key, vars, element): (&K, &[usize], usize)| {
            for (b, &v) in vars.iter().enumerate() {
                x_local[b] = x_full[v];
            }
            game.eval_element_parameter(key, &x_local[..vars.len()], entry, out)
                .map_err(|e| GameError::NonFiniteElement {
                    label: self.labels[element].clone(),
                    output: e.output,
                })
        };
        for plan in &self.plans {
            let read = eval(
                game,
                &self.x_full,
                &mut self.x_local,
                &mut self.out,
                (&plan.key, &plan.vars, plan.element),
            )?;
            let reason = match read {
                ParameterRead::NotRead => continue,
                ParameterRead::Read => {
                    scatter_residual(plan, &self.out, z, &self.weights, self.num_shared, df);
                    continue;
                }
                ParameterRead::Opaque => format!(
                    "element `{}` passes it to a function, a cast or an expression whose \
                     derivative the generated code does not follow, or takes a `%` of its \
                     variables or of a parameter",
                    self.labels[plan.element]
                ),
                ParameterRead::Unsupported => {
                    "the game provides no derivatives in parameters".to_owned()
                }
            };
            return Err(GameError::ParameterNotDifferentiable {
                name: name.to_owned(),
                reason,
            });
        }
        for term in &self.costs {
            let read = eval(
                game,
                &self.x_full,
                &mut self.x_local,
                &mut self.out,
                (&term.key, &term.vars, term.element),
            )?;
            if read == ParameterRead::Read {
                dcost[term.player] += self.out.value(0);
            }
        }
        Ok(())
    }

    /// Every player's directional derivative of its cost at `x` along `dx`.
    fn player_cost_directional<G: Game<Key = K>>(
        &mut self,
        game: &G,
        x: &[f64],
        dx: &[f64],
    ) -> Result<Vec<f64>, GameError> {
        self.sum_cost_terms(game, x, DerivativeOrder::Gradient, |vars, out| {
            (0..vars.len())
                .map(|b| out.jacobian(0, b) * dx[vars[b]])
                .sum()
        })
    }

    fn player_costs<G: Game<Key = K>>(
        &mut self,
        game: &G,
        x: &[f64],
    ) -> Result<Vec<f64>, GameError> {
        self.sum_cost_terms(game, x, DerivativeOrder::Value, |_, out| out.value(0))
    }

    /// Per player, the sum over its cost terms of `term(vars, output)`,
    /// each term evaluated at `x` to `order`.
    fn sum_cost_terms<G: Game<Key = K>>(
        &mut self,
        game: &G,
        x: &[f64],
        order: DerivativeOrder,
        term_value: impl Fn(&[usize], &ElementOutput) -> f64,
    ) -> Result<Vec<f64>, GameError> {
        let n = self.x_full.len();
        if x.len() != n {
            return Err(GameError::LengthMismatch {
                what: "primal point",
                expected: n,
                found: x.len(),
            });
        }
        let mut sums = vec![0.0; self.num_players];
        for term in &self.costs {
            for (b, &v) in term.vars.iter().enumerate() {
                self.x_local[b] = x[v];
            }
            let k = term.vars.len();
            game.eval_element(&term.key, &self.x_local[..k], order, &mut self.out)
                .map_err(|e| GameError::NonFiniteElement {
                    label: self.labels[term.element].clone(),
                    output: e.output,
                })?;
            sums[term.player] += term_value(&term.vars, &self.out);
        }
        Ok(sums)
    }
}

/// `num_players x num_shared`: whether player `p` holds shared row `r`.
fn holds_shared<K>(structure: &GameStructure<K>) -> Vec<bool> {
    let m = structure.num_shared();
    let mut holds = vec![false; structure.players.len() * m];
    let mut row = 0;
    for (e, el) in structure.elements.iter().enumerate() {
        if el.kind != ElementKind::Shared {
            continue;
        }
        for p in 0..structure.players.len() {
            if structure.holds(e, p) {
                holds[p * m + row..p * m + row + el.outputs].fill(true);
            }
        }
        row += el.outputs;
    }
    holds
}

/// Weight of output `c` of `plan` in the stationarity row of its local
/// variable `a`: the shared-multiplier weight `A_i` of the row's player for
/// shared constraints, `1` otherwise.
#[inline]
fn weight<K>(plan: &ElementPlan<K>, weights: &[f64], num_shared: usize, a: usize, c: usize) -> f64 {
    if plan.role == Role::Shared {
        weights[plan.holder_player[a] * num_shared + plan.shared_row + c]
    } else {
        1.0
    }
}

/// Adds one evaluated element (first derivatives) to `F`: the constraint
/// values to its multiplier rows, `J' y` (or the cost gradient) to the
/// stationarity rows.
fn scatter_residual<K>(
    plan: &ElementPlan<K>,
    out: &ElementOutput,
    z: &[f64],
    weights: &[f64],
    num_shared: usize,
    f: &mut [f64],
) {
    if plan.role == Role::Cost {
        for &(a, r) in &plan.holders {
            f[r] += out.jacobian(0, a);
        }
        return;
    }
    add_constraint_residual(plan, out, z, weights, num_shared, f);
}

/// The constraint part of [`scatter_residual`]: values to the multiplier
/// rows (negated for inequalities: `-g(x) >= 0`), `J' y` (weighted for
/// shared rows) to the stationarity rows. Returns the sign of the values.
fn add_constraint_residual<K>(
    plan: &ElementPlan<K>,
    out: &ElementOutput,
    z: &[f64],
    weights: &[f64],
    num_shared: usize,
    f: &mut [f64],
) -> f64 {
    let sign = if plan.role == Role::Equality {
        1.0
    } else {
        -1.0
    };
    let rows = out.jacobian_rows();
    let k = plan.vars.len();
    for c in 0..plan.outputs {
        let mrow = plan.first_mult + c;
        let y = z[mrow];
        f[mrow] = sign * out.value(c);
        let row = &rows[c * k..(c + 1) * k];
        if plan.role == Role::Shared {
            for &(a, r) in &plan.holders {
                f[r] += weight(plan, weights, num_shared, a, c) * y * row[a];
            }
        } else if plan.holder_rows.len() == k {
            // Every variable has a stationarity row (a dynamics stage):
            // the row and the holders side by side.
            for (&g, &r) in row.iter().zip(&plan.holder_rows) {
                f[r] += y * g;
            }
        } else {
            for &(a, r) in &plan.holders {
                f[r] += y * row[a];
            }
        }
    }
    sign
}

/// The Jacobian values being assembled, and whether an entry outside the
/// probed pattern was nonzero.
struct Slots<'a> {
    jac: &'a mut [f64],
    outside_probe: &'a mut bool,
}

impl Slots<'_> {
    /// Adds `v` at `slot`: a `NONE` slot (fixed variable) takes nothing, a
    /// `PROBED` one drops a nonzero and records it, a `PRUNED` one (declared
    /// linear) accepts only zeros.
    #[inline]
    fn add(&mut self, slot: usize, v: f64) -> Result<(), ()> {
        match slot {
            NONE => Ok(()),
            PROBED => {
                *self.outside_probe |= v != 0.0;
                Ok(())
            }
            PRUNED if v == 0.0 => Ok(()),
            PRUNED => Err(()),
            s => {
                self.jac[s] += v;
                Ok(())
            }
        }
    }
}

/// Adds one evaluated element (second derivatives) to `F` and its
/// Jacobian: as [`scatter_residual`], plus the constraint gradients to the
/// multiplier rows and columns and the (multiplier-weighted) Hessians to
/// the primal block. Only the element's nonlinear variables
/// ([`ElementOutput::hessian_vars`]) have second derivatives; for each of their rows the
/// weighted sum over outputs is formed in `hess_row` first and scattered
/// once (a dynamics element has 6 outputs: 6x fewer scattered adds).
///
/// `F` is always exact; a Jacobian entry outside the probed pattern is left
/// out (see [`Slots::add`]).
///
/// # Errors
/// The first output with a nonzero second derivative in a variable the
/// element's spec declares linear (that entry is not in the pattern).
#[allow(clippy::too_many_arguments)]
fn scatter_with_jacobian<K>(
    plan: &ElementPlan<K>,
    out: &ElementOutput,
    z: &[f64],
    weights: &[f64],
    num_shared: usize,
    hess_row: &mut [f64],
    f: &mut [f64],
    mut jac: Slots<'_>,
) -> Result<(), usize> {
    let k = plan.vars.len();
    let nonlinear = out.hessian_vars();
    let s = nonlinear.len();
    if plan.role == Role::Cost {
        for &(a, r) in &plan.holders {
            f[r] += out.jacobian(0, a);
        }
        let h = out.hessian_block(0);
        for (p, &a) in nonlinear.iter().enumerate() {
            if plan.holder_z[a] == NONE {
                continue;
            }
            for (&b, &v) in nonlinear.iter().zip(&h[p * s..(p + 1) * s]) {
                jac.add(plan.hess_slots[a * k + b], v)
                    .map_err(|()| 0usize)?;
            }
        }
        return Ok(());
    }
    let sign = add_constraint_residual(plan, out, z, weights, num_shared, f);
    let rows = out.jacobian_rows();
    for &(index, slot) in &plan.row_entries {
        jac.jac[slot] += sign * rows[index];
    }
    for e in &plan.col_entries {
        jac.jac[e.slot] += weights[e.weight] * rows[e.index];
    }
    let outside = (plan.probed_entries.iter()).fold(false, |o, &i| o | (rows[i] != 0.0));
    *jac.outside_probe |= outside;
    let acc = &mut hess_row[..s];
    let hessians = out.hessian_blocks();
    for (p, &a) in nonlinear.iter().enumerate() {
        if plan.holder_z[a] == NONE {
            continue;
        }
        acc.fill(0.0);
        // Row p of every output's block: `s * s` apart.
        let rows = hessians[p * s..].chunks(s).step_by(s.max(1));
        for (c, row) in rows.take(plan.outputs).enumerate() {
            let wy = weight(plan, weights, num_shared, a, c) * z[plan.first_mult + c];
            for (t, &v) in acc.iter_mut().zip(row) {
                *t += wy * v;
            }
        }
        for (q, (&b, &v)) in nonlinear.iter().zip(acc.iter()).enumerate() {
            if jac.add(plan.hess_slots[a * k + b], v).is_err() {
                // Name the first output that has the offending entry.
                let bad = (0..plan.outputs)
                    .find(|&c| out.hessian_block(c)[p * s + q] != 0.0)
                    .unwrap_or(0);
                return Err(bad);
            }
        }
    }
    Ok(())
}

/// The KKT system of a game (or of one player's best response) as a mixed
/// complementarity problem.
///
/// For every active player `i`, the rows of its primal variables are
/// `grad_{x_i} [J_i + mu_i' h_i + lambda_i' g_i + (A_i sigma)' s]`; the
/// multiplier rows are `h(x)` for `mu` (free), `-g(x) >= 0` for
/// `lambda >= 0` and `-s(x) >= 0` for `sigma >= 0`. Inactive players'
/// variables are constants; their private constraints and multipliers, and
/// shared constraints touching no active player, are left out. See
/// [`KktLayout`] for the layout of `z`.
///
/// The pattern and every element's scatter slots are computed at
/// construction; [`Mcp::residual`] (first derivatives only) and
/// [`Mcp::residual_and_jacobian`] (second derivatives) allocate nothing. An
/// element that is not finite makes all of `F` NaN, so the solver reports a
/// non-finite evaluation; [`KktSystem::last_element_error`] names it.
///
/// ```
/// use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput, NonFiniteElement};
/// use gne_core::game::*;
/// use gne_core::mcp::Mcp;
/// use num_dual::DualNum;
///
/// /// One player: min (x - 2)^2 subject to x <= 1 (a private inequality).
/// struct Toy;
/// struct Cost;
/// impl ElementFn<1, 1> for Cost {
///     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 1]) -> [D; 1] {
///         [(v[0] - 2.0) * (v[0] - 2.0)]
///     }
/// }
/// struct Cap;
/// impl ElementFn<1, 1> for Cap {
///     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 1]) -> [D; 1] {
///         [v[0] - 1.0]
///     }
/// }
/// impl Game for Toy {
///     type Key = usize;
///     fn structure(&self) -> Result<GameStructure<usize>, GameError> {
///         let el = |kind, key| ElementSpec { kind, key, vars: vec![0], outputs: 1, linear_vars: 0, label: format!("e{key}"), holders: Default::default() };
///         Ok(GameStructure {
///             players: vec![PlayerLayout { name: "p".into(), vars: 0..1 }],
///             blocks: vec![],
///             lower: vec![f64::NEG_INFINITY],
///             upper: vec![f64::INFINITY],
///             elements: vec![el(ElementKind::Cost { player: 0 }, 0), el(ElementKind::Inequality { player: 0 }, 1)],
///         })
///     }
///     fn eval_element(&self, key: &usize, x: &[f64], order: DerivativeOrder, out: &mut ElementOutput)
///         -> Result<(), NonFiniteElement> {
///         if *key == 0 { evaluate(&Cost, x, order, out) } else { evaluate(&Cap, x, order, out) }
///     }
/// }
///
/// let game = Toy;
/// let structure = game.structure().unwrap();
/// let weights = SharedWeights::normalized(&structure);
/// let mut kkt = KktSystem::full(&game, &structure, &weights).unwrap();
/// // z = [x, lambda]; at the solution x = 1, lambda = 2: F = [2(x-2) + lambda, -(x-1)] = 0.
/// let mut f = [0.0; 2];
/// kkt.residual(&[1.0, 2.0], &mut f);
/// assert_eq!(f, [0.0, 0.0]);
/// assert_eq!(kkt.layout().lambda_range(), 1..2);
/// ```
pub struct KktSystem<'g, G: Game> {
    game: &'g G,
    asm: KktAssembly<G::Key>,
}

impl<'g, G: Game> KktSystem<'g, G> {
    /// The KKT system of `game` with the players in `active` optimising and the
    /// others' primal variables held at their values in `x_fixed` (length
    /// `num_vars`; entries of active players are ignored). With a single
    /// active player the shared rows use weight 1, so that `sigma` is that
    /// player's actual multiplier.
    ///
    /// # Errors
    /// [`GameError::Structure`] for an inconsistent structure, weight shape
    /// errors, [`GameError::ActivePlayers`]/[`GameError::UnknownPlayer`] for
    /// a bad active set, and length or non-finite errors for `x_fixed`.
    pub fn new(
        game: &'g G,
        structure: &GameStructure<G::Key>,
        weights: &SharedWeights,
        active: &[usize],
        x_fixed: &[f64],
    ) -> Result<Self, GameError> {
        Ok(Self {
            game,
            asm: KktAssembly::new(game, structure, weights, active, x_fixed, &[])?,
        })
    }

    /// The KKT system of the whole game: every player active.
    ///
    /// # Errors
    /// As [`KktSystem::new`].
    pub fn full(
        game: &'g G,
        structure: &GameStructure<G::Key>,
        weights: &SharedWeights,
    ) -> Result<Self, GameError> {
        let all: Vec<usize> = (0..structure.players.len()).collect();
        let zeros = vec![0.0; structure.num_vars()];
        Self::new(game, structure, weights, &all, &zeros)
    }

    /// The KKT system of `player`'s own problem with the other players held
    /// at `x` (length `num_vars`): the best-response problem.
    ///
    /// # Errors
    /// As [`KktSystem::new`].
    pub fn best_response(
        game: &'g G,
        structure: &GameStructure<G::Key>,
        player: usize,
        x: &[f64],
    ) -> Result<Self, GameError> {
        let weights = SharedWeights::normalized(structure);
        Self::new(game, structure, &weights, &[player], x)
    }

    pub(crate) fn from_assembly(game: &'g G, asm: KktAssembly<G::Key>) -> Self {
        Self { game, asm }
    }

    pub(crate) fn into_assembly(self) -> KktAssembly<G::Key> {
        self.asm
    }

    /// Elements (indices into the structure's elements, ascending) whose
    /// second derivatives or constraint gradients were nonzero somewhere the
    /// element's probe ([`DerivativeOrder::Sparsity`]) found them
    /// structurally zero: a branch of the element the probe points did not
    /// take. Those entries were left out of the Jacobian (the residual is
    /// always exact, so a solve can still only succeed at a solution, but its
    /// Newton steps were inexact). [`GameSolver`](super::GameSolver)
    /// rebuilds its pattern with such elements dense.
    pub fn probe_violations(&self) -> &[usize] {
        self.asm.probe_violations()
    }

    /// The pattern the system's Jacobian would have if every element were
    /// dense: a better input for the sparse LU's column order than the exact
    /// pattern (see [`Solver::with_ordering_hint`]).
    pub fn ordering_hint(&self) -> &JacobianPattern {
        &self.asm.ordering_hint
    }

    /// A [`Solver`] for this system: its pattern, with [`Self::ordering_hint`].
    ///
    /// # Errors
    /// Invalid settings, or a failed symbolic analysis.
    pub fn solver(&self, settings: &SolverSettings) -> Result<Solver, GameError> {
        self.asm.solver(settings)
    }

    /// The game this system evaluates.
    pub fn game(&self) -> &'g G {
        self.game
    }

    /// Where everything lives in `z`.
    pub fn layout(&self) -> &KktLayout {
        &self.asm.layout
    }

    /// How each shared row of the game binds (by global shared row).
    pub fn penalties(&self) -> &[SharedPenalty] {
        self.asm.penalties()
    }

    /// Sets how each shared row binds, one entry per shared row of the game
    /// (rows outside this system are ignored); the pattern does not change.
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`], or an invalid weight
    /// ([`SharedPenalty::validate`]).
    pub fn set_shared_penalties(&mut self, penalties: &[SharedPenalty]) -> Result<(), GameError> {
        self.asm.set_penalties(penalties)
    }

    /// The layout, shared (for solutions, without a copy).
    pub(crate) fn shared_layout(&self) -> Arc<KktLayout> {
        Arc::clone(&self.asm.layout)
    }

    /// Replaces the shared weights (the pattern does not change).
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] if the weights do not fit the game.
    pub fn set_weights(&mut self, weights: &SharedWeights) -> Result<(), GameError> {
        self.asm.set_weights(weights)
    }

    /// Replaces the values at which inactive players' variables are held.
    ///
    /// # Errors
    /// Length and non-finite errors as in [`KktSystem::new`].
    pub fn set_fixed_primal(&mut self, x: &[f64]) -> Result<(), GameError> {
        self.asm.set_fixed_primal(x)
    }

    /// The full primal vector `x` (length `num_vars`) of `z`: active players'
    /// variables from `z`, the others' from the fixed values.
    ///
    /// # Panics
    /// If `z.len() != dim()`.
    pub fn full_primal(&self, z: &[f64]) -> Vec<f64> {
        assert_eq!(z.len(), self.asm.layout.dim(), "z length");
        self.scatter_primal(z, self.asm.x_full.clone())
    }

    /// `base` with the primal entries of `z` written at their variables.
    fn scatter_primal(&self, z: &[f64], mut base: Vec<f64>) -> Vec<f64> {
        for (zi, &zv) in self.asm.layout.primal(z).iter().enumerate() {
            base[self.asm.layout.var_of_z(zi).expect("primal entry")] = zv;
        }
        base
    }

    /// The actual shared multipliers `A_i sigma` of every player, one vector
    /// per player over all shared rows of the game (zero for rows not in this
    /// system and rows the player does not hold). With one active player they
    /// equal `sigma`.
    ///
    /// # Panics
    /// If `z.len() != dim()`.
    pub fn actual_shared_multipliers(&self, z: &[f64]) -> Vec<Vec<f64>> {
        assert_eq!(z.len(), self.asm.layout.dim(), "z length");
        let m = self.asm.num_shared;
        let sigma = self.asm.layout.sigma(z);
        (0..self.asm.num_players)
            .map(|p| {
                let mut actual = vec![0.0; m];
                for (k, &r) in self.asm.layout.sigma_shared_rows().iter().enumerate() {
                    if self.asm.holds_shared[p * m + r] {
                        actual[r] = self.asm.weights[p * m + r] * sigma[k];
                    }
                }
                actual
            })
            .collect()
    }

    /// The full primal direction of a direction `dz` of `z`: zero for the
    /// variables of inactive players.
    ///
    /// # Panics
    /// If `dz.len() != dim()`.
    pub(crate) fn full_primal_direction(&self, dz: &[f64]) -> Vec<f64> {
        assert_eq!(dz.len(), self.asm.layout.dim(), "dz length");
        self.scatter_primal(dz, vec![0.0; self.asm.x_full.len()])
    }

    /// `dF/dp` at `z` in one parameter entry (named `name` for messages),
    /// and the partial derivatives of the players' costs in it.
    ///
    /// # Errors
    /// [`GameError::ParameterNotDifferentiable`] where an element reads the
    /// parameter opaquely or the game provides no parameter derivatives;
    /// [`GameError::NonFiniteElement`].
    pub(crate) fn parameter_derivative(
        &mut self,
        z: &[f64],
        entry: ParameterEntry,
        name: &str,
    ) -> Result<(Vec<f64>, Vec<f64>), GameError> {
        let mut df = vec![0.0; self.asm.layout.dim()];
        let mut dcost = vec![0.0; self.asm.num_players];
        self.asm
            .parameter_derivative(self.game, z, entry, name, &mut df, &mut dcost)?;
        Ok((df, dcost))
    }

    /// Every player's directional derivative of its cost at `x` along `dx`.
    ///
    /// # Errors
    /// As [`KktSystem::player_costs`].
    pub(crate) fn player_cost_directional(
        &mut self,
        x: &[f64],
        dx: &[f64],
    ) -> Result<Vec<f64>, GameError> {
        self.asm.player_cost_directional(self.game, x, dx)
    }

    /// Every player's cost at the full primal point `x` (sum of its cost
    /// elements, evaluated for values only).
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] for a wrong length,
    /// [`GameError::NonFiniteElement`] if a cost term is not finite.
    pub fn player_costs(&mut self, x: &[f64]) -> Result<Vec<f64>, GameError> {
        self.asm.player_costs(self.game, x)
    }

    /// A cold start: primal variables at zero projected onto their bounds,
    /// multipliers zero.
    pub fn cold_start(&self) -> Vec<f64> {
        (0..self.asm.layout.dim())
            .map(|i| 0.0f64.clamp(self.asm.lower[i], self.asm.upper[i]))
            .collect()
    }

    /// A start from a full primal point `x` (length `num_vars`): the active
    /// players' variables projected onto their bounds, multipliers zero.
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] or [`GameError::NonFiniteInput`].
    pub fn start_from_primal(&self, x: &[f64]) -> Result<Vec<f64>, GameError> {
        let layout = &self.asm.layout;
        check_finite("primal start", x, layout.num_vars())?;
        let mut z = self.cold_start();
        for zi in layout.primal_range() {
            let v = layout.var_of_z(zi).expect("primal entry");
            z[zi] = x[v].clamp(self.asm.lower[zi], self.asm.upper[zi]);
        }
        Ok(z)
    }

    /// The natural residual `|z - mid(l, u, z - F(z))|_inf` of the system at `z`.
    ///
    /// # Panics
    /// If `z.len() != dim()`.
    pub fn natural_residual(&mut self, z: &[f64]) -> f64 {
        let mut f = vec![0.0; self.asm.layout.dim()];
        self.residual(z, &mut f);
        natural_residual(&self.asm.lower, &self.asm.upper, z, &f)
    }

    /// The label and output of the first element that failed to evaluate in
    /// the last call of [`Mcp::residual`] or [`Mcp::residual_and_jacobian`]:
    /// a value or derivative that was not finite, or a nonzero second
    /// derivative in a variable its [`ElementSpec`](super::ElementSpec)
    /// declares linear.
    pub fn last_element_error(&self) -> Option<(&str, usize)> {
        self.asm
            .last_error
            .map(|(e, c)| (self.asm.labels[e].as_str(), c))
    }

    /// As [`Self::last_element_error`], with the element's variables named
    /// (through `structure`, the one this system was built from) and their
    /// values at the failing evaluation.
    pub fn last_element_failure(
        &self,
        structure: &GameStructure<G::Key>,
    ) -> Option<ElementFailure> {
        let (element, output, inputs) = self.asm.last_failure()?;
        let spec = structure.elements.get(element)?;
        Some(ElementFailure {
            element,
            label: spec.label.clone(),
            output,
            inputs: spec
                .vars
                .iter()
                .zip(inputs)
                .map(|(&v, &value)| (structure.describe_var(v), value))
                .collect(),
        })
    }
}

pub(crate) fn check_finite(
    what: &'static str,
    v: &[f64],
    expected: usize,
) -> Result<(), GameError> {
    if v.len() != expected {
        return Err(GameError::LengthMismatch {
            what,
            expected,
            found: v.len(),
        });
    }
    // The vectorised pass first; the position only when there is one.
    if all_finite(v) {
        return Ok(());
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(GameError::NonFiniteInput { what, index }),
        None => Ok(()),
    }
}

impl<G: Game> Mcp for KktSystem<'_, G> {
    fn dim(&self) -> usize {
        self.asm.layout.dim()
    }

    fn lower(&self) -> &[f64] {
        &self.asm.lower
    }

    fn upper(&self) -> &[f64] {
        &self.asm.upper
    }

    fn pattern(&self) -> &JacobianPattern {
        &self.asm.pattern
    }

    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        self.asm.assemble(self.game, z, f, None);
    }

    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        self.asm.assemble(self.game, z, f, Some(jac));
    }
}
