//! Receding-horizon starts for any staged game: a solution moved one stage
//! earlier, primal variables and multipliers alike.
//!
//! Which variable is "the same one, a stage later" comes from the variable
//! blocks (component `j` of block `b` at stage `k + 1`); which element is
//! "the same one, a stage later" is the element of the same kind and size
//! that reads exactly the shifted variables (the dynamics of stage `k + 1`,
//! the collision constraint at stage `k + 1`). Whatever has no successor
//! (the last stage) keeps its values: it repeats.

use std::collections::HashMap;

use super::layout::NONE;
use super::{ElementKind, GameStructure, KktLayout};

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
        }
    }

    /// `z` (a KKT vector over `layout`) moved one stage earlier into `out`.
    pub(crate) fn apply(&self, layout: &KktLayout, z: &[f64], out: &mut [f64]) {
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
            let mn = layout.element_mult(next);
            if m == NONE || mn == NONE {
                continue;
            }
            let outputs = self.outputs[e];
            out[m..m + outputs].copy_from_slice(&z[mn..mn + outputs]);
        }
    }
}
