//! Runtime support of the code that `game!` generates: checked index
//! arithmetic, bound bookkeeping with the statement behind each bound, and
//! reading and writing primal vectors by block. Kept here once instead of
//! in every expansion. Not a public API: it changes with the macro.

use crate::game::{GameError, GameSolution, SharedPenalty};

/// A variable block: `(offset in x, first stage, end stage)`.
pub type Block = (usize, usize, usize);

/// The next block of `dim` components per stage over `first..end`,
/// starting at `*offset`, which moves past it.
///
/// # Errors
/// [`GameError::Structure`] if the number of variables overflows `usize`.
pub fn block(offset: &mut usize, first: usize, end: usize, dim: usize) -> Result<Block, GameError> {
    let start = *offset;
    *offset = (end - first)
        .checked_mul(dim)
        .and_then(|len| start.checked_add(len))
        .ok_or_else(|| {
            GameError::Structure("the number of variables overflows usize".to_owned())
        })?;
    Ok((start, first, end))
}

/// Index in `x` of the first component of `stage` of `block`.
///
/// # Errors
/// [`GameError::Structure`] naming `what` if the block has no such stage.
pub fn stage_base(
    block: Block,
    stage: isize,
    dim: usize,
    what: &dyn Fn() -> String,
) -> Result<usize, GameError> {
    let (offset, first, end) = block;
    if stage < first as isize || stage >= end as isize {
        return Err(GameError::Structure(format!(
            "{}: stage {stage} is outside the stages {first}..{end} of the variable; \
             check the loop ranges against the variable's stages",
            what()
        )));
    }
    Ok(offset + (stage as usize - first) * dim)
}

/// A component index known only at runtime, checked against `dim`.
///
/// # Errors
/// [`GameError::Structure`] naming `what` if it is out of range.
pub fn component(j: isize, dim: usize, what: &dyn Fn() -> String) -> Result<usize, GameError> {
    if j < 0 || j >= dim as isize {
        return Err(GameError::Structure(format!(
            "{}: component {j} is out of range 0..{dim}",
            what()
        )));
    }
    Ok(j as usize)
}

/// An element must not read a variable twice.
///
/// # Errors
/// [`GameError::Structure`] naming `what` and the repeated variable.
pub fn distinct(vars: &[usize], what: &dyn Fn() -> String) -> Result<(), GameError> {
    for (n, v) in vars.iter().enumerate() {
        if vars[..n].contains(v) {
            return Err(GameError::Structure(format!(
                "{}: reads variable {v} twice (two references name the same stage for these \
                 parameters); write the term so that its references never coincide",
                what()
            )));
        }
    }
    Ok(())
}

/// Where each simple bound statement comes from: its text and the
/// parameters it reads (comma-separated, empty for literals).
pub type BoundSources = [(&'static str, &'static str)];

/// Box bounds being collected into `lower`/`upper`, with the statement that
/// set each one (for messages naming both sides of an empty box).
pub struct Bounds<'a> {
    lower: &'a mut [f64],
    upper: &'a mut [f64],
    lower_from: Vec<usize>,
    upper_from: Vec<usize>,
    sources: &'static BoundSources,
}

impl<'a> Bounds<'a> {
    /// Starts from no bounds (`-inf`, `+inf`) in `lower` and `upper`.
    pub fn new(lower: &'a mut [f64], upper: &'a mut [f64], sources: &'static BoundSources) -> Self {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
        let n = lower.len();
        Self {
            lower,
            upper,
            lower_from: vec![usize::MAX; n],
            upper_from: vec![usize::MAX; n],
            sources,
        }
    }

    /// A parameter error when a statement reads parameters, else a
    /// structure error.
    fn error(&self, source: usize, other: usize, reason: String) -> GameError {
        let params = [source, other]
            .iter()
            .filter_map(|s| self.sources.get(*s))
            .map(|s| s.1)
            .find(|p| !p.is_empty());
        match params {
            Some(name) => GameError::InvalidParameter {
                name: name.to_owned(),
                reason,
            },
            None => GameError::Structure(reason),
        }
    }

    /// Intersects the bounds of `index` with `[lower, upper]` from bound
    /// statement `source`.
    ///
    /// # Errors
    /// A NaN or wrong-signed infinite bound, or an empty box.
    pub fn apply(
        &mut self,
        index: usize,
        lower: Option<f64>,
        upper: Option<f64>,
        source: usize,
        what: &dyn Fn() -> String,
    ) -> Result<(), GameError> {
        if let Some(lo) = lower {
            if lo.is_nan() || lo == f64::INFINITY {
                let reason = format!(
                    "{}: the lower bound is {lo}; give a finite number (or -inf for none)",
                    what()
                );
                return Err(self.error(source, usize::MAX, reason));
            }
            if lo > self.lower[index] {
                self.lower[index] = lo;
                self.lower_from[index] = source;
            }
        }
        if let Some(hi) = upper {
            if hi.is_nan() || hi == f64::NEG_INFINITY {
                let reason = format!(
                    "{}: the upper bound is {hi}; give a finite number (or inf for none)",
                    what()
                );
                return Err(self.error(source, usize::MAX, reason));
            }
            if hi < self.upper[index] {
                self.upper[index] = hi;
                self.upper_from[index] = source;
            }
        }
        if self.lower[index] > self.upper[index] {
            let other = if self.lower_from[index] == source {
                self.upper_from[index]
            } else {
                self.lower_from[index]
            };
            let other_text = self.sources.get(other).map_or("", |s| s.0);
            let note = if other != source && !other_text.is_empty() {
                format!(" (the other bound comes from {other_text})")
            } else {
                String::new()
            };
            let reason = format!(
                "{}: the lower bound {} is above the upper bound {}{note}",
                what(),
                self.lower[index],
                self.upper[index]
            );
            return Err(self.error(source, other, reason));
        }
        Ok(())
    }
}

/// `lower` and `upper` must have one entry per variable of the game.
///
/// # Errors
/// [`GameError::LengthMismatch`] otherwise.
pub fn check_bounds_len(lower: &[f64], upper: &[f64], num_vars: usize) -> Result<(), GameError> {
    for (what, found) in [("lower bounds", lower.len()), ("upper bounds", upper.len())] {
        if found != num_vars {
            return Err(GameError::LengthMismatch {
                what,
                expected: num_vars,
                found,
            });
        }
    }
    Ok(())
}

/// `N` components of `x` from `at`.
pub fn read_vector<const N: usize>(x: &[f64], at: usize) -> [f64; N] {
    std::array::from_fn(|j| x[at + j])
}

/// Every stage of a block of `N` components.
pub fn read_staged<const N: usize>(x: &[f64], block: Block) -> Vec<[f64; N]> {
    (0..block.2 - block.1)
        .map(|n| read_vector::<N>(x, block.0 + n * N))
        .collect()
}

/// Every stage of a scalar block.
pub fn read_staged_scalar(x: &[f64], block: Block) -> Vec<f64> {
    x[block.0..block.0 + (block.2 - block.1)].to_vec()
}

/// Writes every stage of a block of `N` components.
///
/// # Errors
/// [`GameError::Structure`] naming `what` if `values` has the wrong number
/// of stages.
pub fn write_staged<const N: usize>(
    out: &mut [f64],
    block: Block,
    values: &[[f64; N]],
    what: &str,
) -> Result<(), GameError> {
    check_stages(values.len(), block, what)?;
    for (n, v) in values.iter().enumerate() {
        out[block.0 + n * N..block.0 + (n + 1) * N].copy_from_slice(v);
    }
    Ok(())
}

/// Writes every stage of a scalar block.
///
/// # Errors
/// As [`write_staged`].
pub fn write_staged_scalar(
    out: &mut [f64],
    block: Block,
    values: &[f64],
    what: &str,
) -> Result<(), GameError> {
    check_stages(values.len(), block, what)?;
    out[block.0..block.0 + values.len()].copy_from_slice(values);
    Ok(())
}

fn check_stages(found: usize, block: Block, what: &str) -> Result<(), GameError> {
    let expected = block.2 - block.1;
    if found != expected {
        return Err(GameError::Structure(format!(
            "{what} has {found} stages, the game expects {expected} (stages {}..{})",
            block.1, block.2
        )));
    }
    Ok(())
}

/// The penalty of a `shared soft(..)` row with weight `weight` (written
/// `text` in the game).
///
/// # Errors
/// [`GameError::InvalidParameter`] naming the weight if it is not finite
/// and positive.
pub fn penalty(exact: bool, weight: f64, text: &str) -> Result<SharedPenalty, GameError> {
    let p = if exact {
        SharedPenalty::Exact { weight }
    } else {
        SharedPenalty::Quadratic { weight }
    };
    p.validate().map_err(|_| GameError::InvalidParameter {
        name: text.to_owned(),
        reason: format!("the penalty weight `{text}` is {weight}; give a finite positive number"),
    })?;
    Ok(p)
}

/// Writes `penalty` at shared row `*row` and moves to the next row.
///
/// # Errors
/// [`GameError::LengthMismatch`] if `out` has fewer rows than the game.
pub fn push_penalty(
    out: &mut [SharedPenalty],
    row: &mut usize,
    penalty: SharedPenalty,
) -> Result<(), GameError> {
    let found = out.len();
    let slot = out.get_mut(*row).ok_or(GameError::LengthMismatch {
        what: "shared penalties (one per shared row)",
        expected: *row + 1,
        found,
    })?;
    *slot = penalty;
    *row += 1;
    Ok(())
}

/// `out` must have exactly the `rows` shared rows written.
///
/// # Errors
/// [`GameError::LengthMismatch`] otherwise.
pub fn check_penalty_rows(out: &[SharedPenalty], rows: usize) -> Result<(), GameError> {
    if out.len() != rows {
        return Err(GameError::LengthMismatch {
            what: "shared penalties (one per shared row)",
            expected: rows,
            found: out.len(),
        });
    }
    Ok(())
}

/// The `M` multipliers of element `element` in `solution` (zeros for an
/// element without multipliers in its system; `sigma` for a shared one).
///
/// # Errors
/// [`GameError::Structure`] if the solution has fewer elements.
pub fn element_multipliers<const M: usize>(
    solution: &GameSolution,
    element: usize,
) -> Result<[f64; M], GameError> {
    let layout = solution.layout();
    if element >= layout.num_elements() {
        return Err(other_shape(layout.num_elements(), element + 1));
    }
    let first = layout.element_mult(element);
    if first == crate::game::layout::NONE {
        return Ok([0.0; M]);
    }
    let z = solution.z();
    Ok(std::array::from_fn(|c| z[first + c]))
}

/// The game's statements made `elements` elements: the solution must have
/// as many.
///
/// # Errors
/// [`GameError::Structure`] otherwise.
pub fn check_element_count(solution: &GameSolution, elements: usize) -> Result<(), GameError> {
    let found = solution.layout().num_elements();
    if found != elements {
        return Err(other_shape(found, elements));
    }
    Ok(())
}

fn other_shape(found: usize, expected: usize) -> GameError {
    GameError::Structure(format!(
        "the solution has {found} elements, the game {expected} or more: read a solution with \
         the game (and shape) it was solved for"
    ))
}
