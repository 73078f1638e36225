//! The input a controller applies when its solve fails.

/// Remembers a controller's last successful plan and hands out its inputs
/// one period at a time when later solves fail, as the study's controllers
/// must: "a car whose solve fails applies the next input of its last
/// successful plan (zero input if it has none)". Past the end of the plan
/// the input is zero as well.
///
/// ```
/// use gne_examples::sim::FallbackPlan;
///
/// let mut plan = FallbackPlan::default();
/// assert_eq!(plan.next_input(), [0.0, 0.0]); // no plan yet
/// // Solved at period k: apply u_0, keep the rest.
/// plan.remember(&[[1.0, 0.1], [0.5, 0.2], [0.2, 0.3]]);
/// // Failed at k + 1 and k + 2: u_1, u_2; then the plan is used up.
/// assert_eq!(plan.next_input(), [0.5, 0.2]);
/// assert_eq!(plan.next_input(), [0.2, 0.3]);
/// assert_eq!(plan.next_input(), [0.0, 0.0]);
/// ```
#[derive(Debug, Clone, Default)]
pub struct FallbackPlan {
    inputs: Vec<[f64; 2]>,
    next: usize,
}

impl FallbackPlan {
    /// Stores the inputs `u_0 .. u_{N-1}` of a plan just solved, whose `u_0`
    /// is being applied now (so the next fallback is `u_1`). Reuses the
    /// buffer.
    pub fn remember(&mut self, inputs: &[[f64; 2]]) {
        self.inputs.clear();
        self.inputs.extend_from_slice(inputs);
        self.next = 1;
    }

    /// The input for a period whose solve failed: the next unused input of
    /// the remembered plan, or zero.
    pub fn next_input(&mut self) -> [f64; 2] {
        match self.inputs.get(self.next) {
            Some(u) => {
                self.next += 1;
                *u
            }
            None => [0.0, 0.0],
        }
    }

    /// Inputs of the remembered plan not handed out yet.
    pub fn remaining(&self) -> &[[f64; 2]] {
        self.inputs.get(self.next..).unwrap_or(&[])
    }
}
