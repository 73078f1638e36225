//! Starts for a longer horizon from a solution of a shorter one: the same
//! game with another horizon, its primal variables and multipliers carried
//! over stage by stage.
//!
//! Which variable is "the same one" is the variable block's component `j`
//! at a stage; which element is "the same one" is the element of the same
//! kind and size that reads the same components at the same relative
//! stages (the dynamics of a stage, the collision constraint of a stage).
//! The stages of the longer horizon that the shorter one does not have
//! repeat its last stage. (Lined up at the horizons' ends instead, so that
//! the costates of the terminal cost keep their terminal values, the
//! racing game's long solves took more iterations and failed more often:
//! docs/performance.md, sixteenth round.)

use std::collections::HashMap;

use super::layout::NONE;
use super::{ElementKind, GameError, GameSolution, GameStructure, KktLayout};

/// The stage of `short` (a nonempty range of stages) that stage `k` of a
/// longer horizon takes: `k` itself, or the last where `short` ends before.
fn stage_in(k: usize, short: &std::ops::Range<usize>) -> usize {
    k.clamp(short.start, short.end - 1)
}

/// Where a primal variable sits: block, component, stage.
type Place = (usize, usize, usize);

/// Every primal variable's place.
fn places<K>(structure: &GameStructure<K>) -> Vec<Place> {
    let mut out = vec![(usize::MAX, 0, 0); structure.num_vars()];
    for (b, block) in structure.blocks.iter().enumerate() {
        for k in block.stages.clone() {
            for j in 0..block.dim {
                let v = block.index(k, j).expect("stage of the block");
                out[v] = (b, j, k);
            }
        }
    }
    out
}

/// What makes elements "the same one at another stage": kind, outputs and
/// the places read, stages relative to the first.
type Family = (ElementKind, usize, Vec<(usize, usize, usize)>);

/// Each element's family and first stage read.
fn families<K>(structure: &GameStructure<K>, places: &[Place]) -> Vec<(Family, usize)> {
    structure
        .elements
        .iter()
        .map(|el| {
            let first = el.vars.iter().map(|&v| places[v].2).min().unwrap_or(0);
            let reads = el
                .vars
                .iter()
                .map(|&v| {
                    let (b, j, k) = places[v];
                    (b, j, k - first)
                })
                .collect();
            ((el.kind, el.outputs, reads), first)
        })
        .collect()
}

/// The stage range of each family's first stages.
fn stage_ranges(families: &[(Family, usize)]) -> HashMap<&Family, std::ops::Range<usize>> {
    let mut out: HashMap<&Family, std::ops::Range<usize>> = HashMap::new();
    for (family, first) in families {
        let r = out.entry(family).or_insert(*first..*first + 1);
        r.start = r.start.min(*first);
        r.end = r.end.max(*first + 1);
    }
    out
}

/// How a KKT vector of a game at a shorter horizon carries over to the
/// same game at a longer one: which entry of the longer vector takes which
/// entry of the shorter. Built once for a pair of structures
/// ([`GameSolver::horizon_extension`](super::GameSolver::horizon_extension)),
/// applied to each solution of the shorter game with
/// [`HorizonExtension::apply`] (matching the elements by family hashes every
/// element; on the racing ladder 10 to 80 that took 15% of the climb when it
/// was done at every start).
#[derive(Debug, Clone)]
pub struct HorizonExtension {
    /// `(entry of the longer vector, entry of the shorter)`.
    copies: Vec<(usize, usize)>,
    /// The layout of the shorter solutions it applies to.
    short_layout: KktLayout,
    /// Length of the longer vector.
    long_dim: usize,
}

impl HorizonExtension {
    /// The map from `short` over `short_layout` to `long` over
    /// `long_layout`. Entries of `long` with no counterpart in `short` are
    /// left zero.
    pub(crate) fn new<K>(
        short: &GameStructure<K>,
        short_layout: &KktLayout,
        long: &GameStructure<K>,
        long_layout: &KktLayout,
    ) -> Result<Self, GameError> {
        let same_blocks = short.blocks.len() == long.blocks.len()
            && short
                .blocks
                .iter()
                .zip(&long.blocks)
                .all(|(s, l)| s.player == l.player && s.name == l.name && s.dim == l.dim);
        let fits = short_layout.num_vars() == short.num_vars()
            && short_layout.num_elements() == short.elements.len();
        if !fits {
            return Err(GameError::Structure(
                "the shorter solution does not belong to the structure given with it: pass the \
                 structure of the solver that found it"
                    .into(),
            ));
        }
        if !same_blocks || short.players.len() != long.players.len() {
            return Err(GameError::Structure(
                "the solution to extend belongs to another game: extend a solution of the same \
                 game with another horizon"
                    .into(),
            ));
        }
        let mut copies = Vec::with_capacity(long_layout.dim());
        for (b, block) in long.blocks.iter().enumerate() {
            let from = &short.blocks[b];
            if from.stages.is_empty() {
                continue;
            }
            for k in block.stages.clone() {
                let ks = stage_in(k, &from.stages);
                for j in 0..block.dim {
                    let v = block.index(k, j).expect("stage of the block");
                    let vs = from.index(ks, j).expect("stage of the block");
                    if let (Some(zl), Some(zs)) =
                        (long_layout.z_of_var(v), short_layout.z_of_var(vs))
                    {
                        copies.push((zl, zs));
                    }
                }
            }
        }
        let short_families = families(short, &places(short));
        let long_families = families(long, &places(long));
        let short_ranges = stage_ranges(&short_families);
        let mut by_stage: HashMap<(&Family, usize), usize> = HashMap::new();
        for (e, (family, first)) in short_families.iter().enumerate() {
            by_stage.entry((family, *first)).or_insert(e);
        }
        for (e, (family, first)) in long_families.iter().enumerate() {
            let Some(range) = short_ranges.get(family) else {
                continue;
            };
            let Some(&es) = by_stage.get(&(family, stage_in(*first, range))) else {
                continue;
            };
            let (m, ms) = (long_layout.element_mult(e), short_layout.element_mult(es));
            if m == NONE || ms == NONE {
                continue;
            }
            copies.extend((0..long.elements[e].outputs).map(|o| (m + o, ms + o)));
        }
        Ok(Self {
            copies,
            short_layout: short_layout.clone(),
            long_dim: long_layout.dim(),
        })
    }

    /// The full start of the longer game from `shorter`, a solution of the
    /// shorter game this map was built for.
    ///
    /// # Errors
    /// [`GameError::Structure`] for a solution of another layout (another
    /// game, horizon or set of active players); the errors of non-finite
    /// values in it ([`GameError::NonFiniteInput`]).
    pub fn apply(&self, shorter: &GameSolution) -> Result<Vec<f64>, GameError> {
        if shorter.layout() != &self.short_layout {
            return Err(GameError::Structure(
                "the solution to extend is not one of the shorter game this extension was built \
                 for: build it from the structure of the solver that found the solution"
                    .into(),
            ));
        }
        let z_short = shorter.z();
        super::kkt::check_finite("extended start z", z_short, self.short_layout.dim())?;
        let mut z = vec![0.0; self.long_dim];
        for &(long, short) in &self.copies {
            z[long] = z_short[short];
        }
        Ok(z)
    }
}
