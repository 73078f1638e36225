//! Receding-horizon starts for any staged game: a solution moved one stage
//! earlier, primal variables and multipliers alike.
//!
//! Which variable is "the same one, a stage later" comes from the variable
//! blocks (component `j` of block `b` at stage `k + 1`); which element is
//! "the same one, a stage later" is the element of the same kind and size
//! that reads exactly the shifted variables (the dynamics of stage `k + 1`,
//! the collision constraint at stage `k + 1`). Whatever has no successor
//! (the last stage) keeps its values: it repeats. [`SharedTail`] says what
//! a shared constraint's stage before the last takes.

use std::collections::HashMap;

use super::layout::NONE;
use super::{ElementKind, GameStructure, KktLayout};

/// What a receding-horizon shift puts in the stage before the last of a
/// shared constraint's multipliers
/// ([`GameSolver::shifted_start_with`](super::GameSolver::shifted_start_with)).
///
/// A shared constraint at the horizon's last stage binds only the last
/// inputs and no later stage, and its multiplier there is often unlike the
/// others (in the racing game's collision constraint it is zero where the
/// stages before it carry 0.5-1). Shifted like every other multiplier, that
/// terminal value lands on a stage that is now interior.
///
/// ```
/// use gne_core::game::SharedTail;
/// assert_eq!(SharedTail::default(), SharedTail::Shift);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SharedTail {
    /// Every stage takes the next stage's multipliers, the last repeats:
    /// the same rule as for every other multiplier.
    #[default]
    Shift,
    /// The stage before the last keeps its own multipliers (it repeats the
    /// stage before it after the shift) and the last keeps the terminal
    /// ones. On the racing game's closed loop (`gne study --races 100`,
    /// seeds 0-2) it takes 8% fewer Newton iterations than
    /// [`SharedTail::Shift`]; the same rule for the private multipliers took
    /// more (docs/performance.md, fourteenth round).
    KeepTerminal,
}

/// How a game's variables and elements move one stage on.
#[derive(Debug, Clone)]
pub(crate) struct StageShift {
    /// For each primal variable: the same component at the next stage, the
    /// variable itself if unstaged, `None` at a block's last stage.
    next_var: Vec<Option<usize>>,
    /// For each element: the one that reads the next stage's variables.
    next_element: Vec<Option<usize>>,
    /// For each element: its number of outputs (multipliers).
    outputs: Vec<usize>,
    /// For each element: it is a shared constraint.
    shared: Vec<bool>,
}

impl StageShift {
    pub(crate) fn new<K>(structure: &GameStructure<K>) -> Self {
        let n = structure.num_vars();
        let mut next_var: Vec<Option<usize>> = (0..n).map(Some).collect();
        for b in structure.blocks.iter().filter(|b| b.stages.len() > 1) {
            for k in b.stages.clone() {
                for j in 0..b.dim {
                    let v = b.index(k, j).expect("stage of the block");
                    next_var[v] = b.index(k + 1, j);
                }
            }
        }
        let mut by_reads: HashMap<(ElementKind, usize, &[usize]), usize> = HashMap::new();
        for (e, el) in structure.elements.iter().enumerate() {
            by_reads
                .entry((el.kind, el.outputs, el.vars.as_slice()))
                .or_insert(e);
        }
        let mut shifted = Vec::new();
        let next_element = structure
            .elements
            .iter()
            .map(|el| {
                shifted.clear();
                for &v in &el.vars {
                    shifted.push(next_var[v]?);
                }
                by_reads
                    .get(&(el.kind, el.outputs, shifted.as_slice()))
                    .copied()
            })
            .collect();
        Self {
            next_var,
            next_element,
            outputs: structure.elements.iter().map(|e| e.outputs).collect(),
            shared: structure
                .elements
                .iter()
                .map(|e| matches!(e.kind, ElementKind::Shared))
                .collect(),
        }
    }

    /// `z` (a KKT vector over `layout`) moved one stage earlier into `out`.
    pub(crate) fn apply(&self, layout: &KktLayout, z: &[f64], out: &mut [f64], tail: SharedTail) {
        out.copy_from_slice(z);
        for zi in layout.primal_range() {
            let v = layout.var_of_z(zi).expect("primal entry");
            if let Some(next) = self.next_var[v]
                && let Some(zn) = layout.z_of_var(next)
            {
                out[zi] = z[zn];
            }
        }
        for (e, next) in self.next_element.iter().enumerate() {
            let (m, Some(next)) = (layout.element_mult(e), *next) else {
                continue;
            };
            if tail == SharedTail::KeepTerminal
                && self.shared[e]
                && self.next_element[next].is_none()
            {
                continue;
            }
            let mn = layout.element_mult(next);
            if m == NONE || mn == NONE {
                continue;
            }
            let outputs = self.outputs[e];
            out[m..m + outputs].copy_from_slice(&z[mn..mn + outputs]);
        }
    }
}
