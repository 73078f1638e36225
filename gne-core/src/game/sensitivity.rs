//! Sensitivities of an equilibrium: how a solution moves when the shared
//! weights `A_i` or a parameter of the game change.
//!
//! At a solution `z*` of the KKT system (an MCP with bounds `l <= z <= u`),
//! every component is *free* (`F_j(z*) = 0` inside its bounds) or *held* at
//! a bound (a fixed variable, or a bound with `F_j` of the right sign). If
//! the held set does not change under a small change of a parameter `p`
//! (strict complementarity), the implicit function theorem gives `dz/dp`
//! from one linear system with the matrix
//!
//! ```text
//! M = [ dF_free/dz ]     (rows of the Jacobian for free components)
//!     [ e_j'        ]     (rows of the identity for held ones)
//! M dz/dp = r,  r_free = -dF_free/dp,  r_held = d(bound)/dp
//! ```
//!
//! [`GameSolver::sensitivities`](super::GameSolver::sensitivities) factorizes
//! `M` once at the solution (in the solver's own memory and symbolic
//! analysis, with a pivot sequence of its own); every direction is then one
//! solve ([`Sensitivities::weight`], [`Sensitivities::parameter`]), and
//! [`Sensitivities::adjoint`] gives the gradient of a scalar function of the
//! solution with respect to every weight at the cost of one transposed
//! solve.
//!
//! **Degenerate solutions.** A component at its bound with `F_j` within
//! [`SensitivitySettings::active_tolerance`] of zero is *degenerate*: the
//! solution map has a kink there, with a one-sided derivative on each side.
//! The choice made here: a degenerate component is **held at its bound**.
//! That is the derivative in the directions of `p` that keep it there (for
//! an inequality multiplier at zero: the constraint stays inactive); it is
//! listed in [`Derivative::degenerate`], so that a caller can tell.
//!
//! How `dF/dp` is obtained:
//! - a weight: exactly, from the Jacobian at the solution (`F` is linear
//!   in the weights, and the Jacobian's `sigma` columns hold them, see
//!   `weight_rhs`): no evaluation;
//! - a declared parameter entry ([`Sensitivities::parameter_entry`]):
//!   exactly, from the elements' derivatives in it
//!   ([`Game::eval_element_parameter`], dual numbers as for the variables);
//! - any parameter of the game ([`Sensitivities::parameter`]): a central difference of `F` at the fixed
//!   solution (not of re-solves) with step
//!   [`SensitivitySettings::parameter_step`] `* (1 + |p|)`, which for smooth
//!   elements is exact to about `h^2`; a parameter that moves a bound (an
//!   initial state) moves the held components with it, exactly for bounds
//!   linear in `p`.

use super::kkt::check_finite;
use super::{Game, GameError, GameSolution, GameSolver, ParameterEntry, SharedWeights};
use crate::mcp::Mcp;

/// Tolerances of [`GameSolver::sensitivities`](super::GameSolver::sensitivities).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensitivitySettings {
    /// A component within `active_tolerance * (1 + |bound|)` of a bound is
    /// at it; there, `|F_j| <= active_tolerance` is degenerate. Default `1e-7`.
    pub active_tolerance: f64,
    /// Relative step of the central differences in a game parameter.
    /// Default `1e-5`.
    pub parameter_step: f64,
}

impl Default for SensitivitySettings {
    fn default() -> Self {
        Self {
            active_tolerance: 1e-7,
            parameter_step: 1e-5,
        }
    }
}

/// How a component of `z` sits at the solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ComponentState {
    /// Inside its bounds, `F_j = 0`.
    Free,
    /// At its lower bound with `F_j > 0`.
    AtLower,
    /// At its upper bound with `F_j < 0`.
    AtUpper,
    /// A fixed variable (`lower = upper`).
    Fixed,
    /// At a bound with `F_j` (numerically) zero: held at the bound.
    Degenerate,
}

/// The derivative of a solution in one direction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Derivative {
    /// `dz/dp` for the solution's MCP vector (its layout).
    pub dz: Vec<f64>,
    /// `dx/dp` for the full primal vector.
    pub dx: Vec<f64>,
    /// `d J_i / dp` for every player: the total derivative of its cost at
    /// the moving solution (including the cost's own dependence on `p`).
    pub dcost: Vec<f64>,
    /// The degenerate components of `z` (held at their bounds, see the
    /// module docs); empty where the solution is strictly complementary.
    pub degenerate: Vec<usize>,
}

/// The adjoint vector `y = M^-T g` of a scalar function of the solution
/// with gradient `g = d phi / dz` ([`Sensitivities::adjoint`]):
/// `d phi / dp = y' r_p` for every direction `p`.
#[derive(Debug, Clone, PartialEq)]
pub struct Adjoint {
    /// `M^-T g`.
    pub y: Vec<f64>,
}

/// The linearization of a solution, factorized once; borrows the solver.
pub struct Sensitivities<'s, G: Game> {
    solver: &'s mut GameSolver<G>,
    settings: SensitivitySettings,
    weights: SharedWeights,
    z: Vec<f64>,
    x: Vec<f64>,
    /// The Jacobian at the solution (pattern order).
    jac: Vec<f64>,
    states: Vec<ComponentState>,
    degenerate: Vec<usize>,
}

impl<G: Game> GameSolver<G> {
    /// The sensitivities of `solution` (a solved equilibrium of this
    /// solver's game for its current parameters): its linearization,
    /// factorized once. See the [module docs](crate::game::sensitivity) for
    /// the math and the choice at degenerate components.
    ///
    /// ```
    /// use gne_core::game::{GameSolver, SensitivitySettings, SharedWeights, Start};
    /// use gne_macros::game;
    /// game! {
    ///     /// Both want 1 and share `x + y <= 1`.
    ///     struct Split {
    ///         player p { var x; minimize (x - 1.0) * (x - 1.0); }
    ///         player q { var y; minimize (y - 1.0) * (y - 1.0); }
    ///         shared { p.x + q.y <= 1.0; }
    ///     }
    /// }
    /// // With weights (1, a): 2 (x - 1) + s = 0, 2 (y - 1) + a s = 0, x + y = 1,
    /// // so s = 2 / (1 + a) and y = 1 - a / (1 + a): dy/da = -1 / (1 + a)^2.
    /// let mut solver = GameSolver::new(Split {});
    /// let a = 3.0;
    /// let weights = SharedWeights::per_player(solver.structure()?, &[1.0, a])?;
    /// let eq = solver.solve(&weights, Start::Cold)?;
    /// let mut sens = solver.sensitivities(&eq, &SensitivitySettings::default())?;
    /// let d = sens.weight(1)?;
    /// assert!((d.dx[1] + 1.0 / 16.0).abs() < 1e-10 && d.degenerate.is_empty());
    /// # Ok::<(), gne_core::game::GameError>(())
    /// ```
    ///
    /// # Errors
    /// [`GameError::NotSolved`] for a solution that is not solved;
    /// [`GameError::LengthMismatch`] for a solution of another shape;
    /// [`GameError::Solver`] with [`SolverError::SingularLinearization`](crate::solver::SolverError::SingularLinearization)
    /// where the solution is not locally unique (then no derivative exists);
    /// errors of the game's elements.
    pub fn sensitivities(
        &mut self,
        solution: &GameSolution,
        settings: &SensitivitySettings,
    ) -> Result<Sensitivities<'_, G>, GameError> {
        if !solution.is_solved() {
            return Err(GameError::NotSolved {
                status: solution.report.status.as_str(),
            });
        }
        let z = solution.report.z.clone();
        let tol = settings.active_tolerance;
        let (jac, states) = self.with_compiled(&solution.weights, |system, solver| {
            check_finite("solution z", &z, system.dim())?;
            let mut f = vec![0.0; system.dim()];
            let mut jac = vec![0.0; system.pattern().nnz()];
            system.residual_and_jacobian(&z, &mut f, &mut jac);
            check_finite("KKT residual at the solution", &f, f.len())?;
            check_finite("KKT Jacobian at the solution", &jac, jac.len())?;
            let states = classify(&z, &f, system.lower(), system.upper(), tol);
            let free: Vec<bool> = states.iter().map(|&s| s == ComponentState::Free).collect();
            solver.factor_linearization(&jac, &free)?;
            Ok((jac, states))
        })?;
        let degenerate = (0..states.len())
            .filter(|&j| states[j] == ComponentState::Degenerate)
            .collect();
        Ok(Sensitivities {
            solver: self,
            settings: settings.clone(),
            weights: solution.weights.clone(),
            x: solution.x.clone(),
            z,
            jac,
            states,
            degenerate,
        })
    }
}

/// Which components are free, held or degenerate at `z`.
fn classify(z: &[f64], f: &[f64], lower: &[f64], upper: &[f64], tol: f64) -> Vec<ComponentState> {
    (0..z.len())
        .map(|j| {
            let (l, u) = (lower[j], upper[j]);
            if l == u {
                return ComponentState::Fixed;
            }
            let near = |b: f64| b.is_finite() && (z[j] - b).abs() <= tol * (1.0 + b.abs());
            if near(l) {
                if f[j] > tol {
                    ComponentState::AtLower
                } else {
                    ComponentState::Degenerate
                }
            } else if near(u) {
                if f[j] < -tol {
                    ComponentState::AtUpper
                } else {
                    ComponentState::Degenerate
                }
            } else {
                ComponentState::Free
            }
        })
        .collect()
}

impl<G: Game> Sensitivities<'_, G> {
    /// How every component of `z` sits at the solution.
    pub fn states(&self) -> &[ComponentState] {
        &self.states
    }

    /// The degenerate components of `z` (held at their bounds).
    pub fn degenerate(&self) -> &[usize] {
        &self.degenerate
    }

    /// The derivative with respect to player `player`'s weight: every one
    /// of its weights `A_player` (all shared rows) moving together, as
    /// `alpha` in the racing game.
    ///
    /// # Errors
    /// [`GameError::UnknownPlayer`]; solver errors.
    pub fn weight(&mut self, player: usize) -> Result<Derivative, GameError> {
        let r = self.weight_rhs(player)?;
        let zeros = vec![0.0; self.weights.num_players()];
        self.forward(r, &zeros)
    }

    /// The derivative with respect to a parameter of the game, now at
    /// `value`: `set(game, v)` sets it to `v`. The game is left with the
    /// parameter at `value`.
    ///
    /// ```
    /// use gne_core::game::{GameSolver, SensitivitySettings, SharedWeights, Start};
    /// use gne_macros::game;
    /// game! {
    ///     struct Target {
    ///         params { t: f64 }
    ///         player p { var x; minimize (x - t) * (x - t); subject_to { x <= 2.0; } }
    ///     }
    /// }
    /// let mut solver = GameSolver::new(Target { t: 1.0 });
    /// let weights = SharedWeights::normalized(solver.structure()?);
    /// let eq = solver.solve(&weights, Start::Cold)?;
    /// let mut sens = solver.sensitivities(&eq, &SensitivitySettings::default())?;
    /// let d = sens.parameter(1.0, |g, v| g.t = v)?;
    /// assert!((d.dx[0] - 1.0).abs() < 1e-8); // x = t while t < 2
    /// # Ok::<(), gne_core::game::GameError>(())
    /// ```
    ///
    /// # Errors
    /// Errors of the parameter update (a changed shape, invalid bounds; the
    /// parameter is set back first); element and solver errors.
    pub fn parameter(
        &mut self,
        value: f64,
        set: impl Fn(&mut G, f64),
    ) -> Result<Derivative, GameError> {
        let (r, dcost_partial) = self.parameter_rhs(value, &set)?;
        self.forward(r, &dcost_partial)
    }

    /// The derivative with respect to entry `index` (`0` for a scalar) of
    /// the game's parameter `name`, with `dF/dp` from the elements' own
    /// dual numbers ([`Game::eval_element_parameter`]): no differences of
    /// `F`, so exact where [`Sensitivities::parameter`] is exact to
    /// `O(h^2)`. Bounds that read the parameter (an initial state) are
    /// differenced, which is exact for bounds affine in it.
    ///
    /// ```
    /// use gne_core::game::{GameSolver, SensitivitySettings, SharedWeights, Start};
    /// use gne_macros::game;
    /// game! {
    ///     struct Target {
    ///         params { t: [f64; 2], w: f64 }
    ///         player p { var x; minimize w * (x - t[1]) * (x - t[1]) + x * t[0]; }
    ///     }
    /// }
    /// // 2 w (x - t1) + t0 = 0: x = t1 - t0 / (2 w), dx/dw = t0 / (2 w^2).
    /// let mut solver = GameSolver::new(Target { t: [1.0, 3.0], w: 2.0 });
    /// let weights = SharedWeights::normalized(solver.structure()?);
    /// let eq = solver.solve(&weights, Start::Cold)?;
    /// let mut sens = solver.sensitivities(&eq, &SensitivitySettings::default())?;
    /// assert!((sens.parameter_entry("w", 0)?.dx[0] - 1.0 / 8.0).abs() < 1e-12);
    /// assert!((sens.parameter_entry("t", 1)?.dx[0] - 1.0).abs() < 1e-12);
    /// assert!(sens.parameter_entry("t", 2).is_err()); // no such entry
    /// # Ok::<(), gne_core::game::GameError>(())
    /// ```
    ///
    /// # Errors
    /// [`GameError::UnknownParameter`] for a name or entry the game does not
    /// list in [`Game::parameters`];
    /// [`GameError::ParameterNotDifferentiable`] where an element reads it
    /// in a way the generated code cannot differentiate (a function call, a
    /// cast) or a penalty weight reads it: then use
    /// [`Sensitivities::parameter`]; element and solver errors.
    pub fn parameter_entry(&mut self, name: &str, index: usize) -> Result<Derivative, GameError> {
        let (r, dcost_partial) = self.parameter_entry_rhs(name, index)?;
        self.forward(r, &dcost_partial)
    }

    /// The adjoint of a scalar function `phi` of the solution with
    /// gradient `dphi_dz` (in the solution's layout): one transposed solve,
    /// after which [`Sensitivities::weight_gradient`] and
    /// [`Sensitivities::parameter_gradient`] give `d phi / dp` for any
    /// direction at the cost of forming its right-hand side.
    ///
    /// # Errors
    /// Wrong length or non-finite gradient; solver errors.
    pub fn adjoint(&mut self, dphi_dz: &[f64]) -> Result<Adjoint, GameError> {
        check_finite("gradient dphi/dz", dphi_dz, self.z.len())?;
        let mut y = dphi_dz.to_vec();
        self.solver.with_compiled(&self.weights, |_, solver| {
            Ok(solver.solve_linearization(&mut y, true)?)
        })?;
        Ok(Adjoint { y })
    }

    /// `d phi / dA_i` for every player `i`, from `phi`'s adjoint.
    ///
    /// # Errors
    /// As [`Sensitivities::weight`].
    pub fn weight_gradient(&mut self, adjoint: &Adjoint) -> Result<Vec<f64>, GameError> {
        (0..self.weights.num_players())
            .map(|p| Ok(dot(&adjoint.y, &self.weight_rhs(p)?)))
            .collect()
    }

    /// `d phi / dp` for a parameter (as in [`Sensitivities::parameter`]),
    /// from `phi`'s adjoint.
    ///
    /// # Errors
    /// As [`Sensitivities::parameter`].
    pub fn parameter_gradient(
        &mut self,
        adjoint: &Adjoint,
        value: f64,
        set: impl Fn(&mut G, f64),
    ) -> Result<f64, GameError> {
        let (r, _) = self.parameter_rhs(value, &set)?;
        Ok(dot(&adjoint.y, &r))
    }

    /// `d phi / dp` for a declared parameter entry (as in
    /// [`Sensitivities::parameter_entry`]), from `phi`'s adjoint.
    ///
    /// # Errors
    /// As [`Sensitivities::parameter_entry`].
    pub fn parameter_entry_gradient(
        &mut self,
        adjoint: &Adjoint,
        name: &str,
        index: usize,
    ) -> Result<f64, GameError> {
        let (r, _) = self.parameter_entry_rhs(name, index)?;
        Ok(dot(&adjoint.y, &r))
    }

    /// `r` for player `player`'s weight. `F` is linear in the weights: they
    /// enter only player `i`'s stationarity rows, as `A_i[r] sigma_r
    /// ds_r/dx_j`, whose Jacobian entry in the column of `sigma_r` is
    /// `A_i[r] ds_r/dx_j`. So `dF_j/dA_i[r] = J[j, sigma_r] sigma_r / A_i[r]`,
    /// read from the Jacobian at the solution without evaluating anything.
    /// (A lone active player's multipliers are its own: its `F` does not
    /// depend on the weights.)
    fn weight_rhs(&mut self, player: usize) -> Result<Vec<f64>, GameError> {
        let num_players = self.weights.num_players();
        if player >= num_players {
            return Err(GameError::UnknownPlayer {
                player,
                num_players,
            });
        }
        let (z, jac, weights) = (&self.z, &self.jac, &self.weights);
        let df = self.solver.with_compiled(weights, |system, _| {
            let layout = system.layout();
            let mut df = vec![0.0; z.len()];
            let rows = match layout.player_primal_range(player) {
                Some(rows) if layout.active_players().len() > 1 => rows,
                _ => return Ok(df),
            };
            let pattern = system.pattern();
            let (cp, ri) = (pattern.col_ptrs(), pattern.row_indices());
            let shared_rows = layout.sigma_shared_rows();
            for (k, col) in layout.sigma_range().enumerate() {
                let sigma = z[col];
                if sigma == 0.0 {
                    continue;
                }
                let scale = sigma / weights.weight(player, shared_rows[k]);
                for q in cp[col]..cp[col + 1] {
                    if rows.contains(&ri[q]) {
                        df[ri[q]] += jac[q] * scale;
                    }
                }
            }
            Ok(df)
        })?;
        Ok(self.rhs(|j| df[j], |_| 0.0))
    }

    /// `r` for a parameter, and the partial derivatives of the costs.
    fn parameter_rhs(
        &mut self,
        value: f64,
        set: &impl Fn(&mut G, f64),
    ) -> Result<(Vec<f64>, Vec<f64>), GameError> {
        let h = self.settings.parameter_step * (1.0 + value.abs());
        let (plus, minus) = self.evaluate_around(value, h, set, true)?;
        let d = |a: &[f64], b: &[f64], j: usize| (a[j] - b[j]) / (2.0 * h);
        let r = self.rhs(
            |j| d(&plus.f, &minus.f, j),
            |j| self.held_rate(j, &plus, &minus, h),
        );
        let dcost = (0..plus.costs.len())
            .map(|i| d(&plus.costs, &minus.costs, i))
            .collect();
        Ok((r, dcost))
    }

    /// `r` for a declared parameter entry, `dF/dp` from the elements' dual
    /// numbers, and the partial derivatives of the costs (exact too).
    fn parameter_entry_rhs(
        &mut self,
        name: &str,
        index: usize,
    ) -> Result<(Vec<f64>, Vec<f64>), GameError> {
        let (entry, value, in_bounds) = resolve_parameter(self.solver.game(), name, index)?;
        let z = &self.z;
        let (df, dcost) = self.solver.with_compiled(&self.weights, |system, _| {
            system.parameter_derivative(z, entry, name)
        })?;
        if !in_bounds {
            return Ok((self.rhs(|j| df[j], |_| 0.0), dcost));
        }
        // Only bounds are differenced (exact for bounds affine in the parameter).
        let h = self.settings.parameter_step * (1.0 + value.abs());
        let set = |g: &mut G, v: f64| {
            g.set_parameter_value(entry, v);
        };
        let (plus, minus) = self.evaluate_around(value, h, &set, false)?;
        let r = self.rhs(|j| df[j], |j| self.held_rate(j, &plus, &minus, h));
        Ok((r, dcost))
    }

    /// [`Self::evaluate_at`] at `value + h` and `value - h`, the parameter
    /// set back to `value` before any error is returned.
    fn evaluate_around(
        &mut self,
        value: f64,
        h: f64,
        set: &impl Fn(&mut G, f64),
        with_values: bool,
    ) -> Result<(Evaluated, Evaluated), GameError> {
        let both = self
            .evaluate_at(value + h, set, with_values)
            .and_then(|plus| Ok((plus, self.evaluate_at(value - h, set, with_values)?)));
        self.solver.update_params(|g| set(g, value))?;
        both
    }

    /// How the bound that holds component `j` moves, by central difference.
    fn held_rate(&self, j: usize, plus: &Evaluated, minus: &Evaluated, h: f64) -> f64 {
        let d = |a: &[f64], b: &[f64]| (a[j] - b[j]) / (2.0 * h);
        match self.states[j] {
            ComponentState::AtUpper => d(&plus.upper, &minus.upper),
            ComponentState::Degenerate
                if (self.z[j] - plus.upper[j]).abs() < (self.z[j] - plus.lower[j]).abs() =>
            {
                d(&plus.upper, &minus.upper)
            }
            _ => d(&plus.lower, &minus.lower),
        }
    }

    /// The bounds and (`with_values`) `F` and the costs at the solution
    /// with the parameter at `v`.
    fn evaluate_at(
        &mut self,
        v: f64,
        set: &impl Fn(&mut G, f64),
        with_values: bool,
    ) -> Result<Evaluated, GameError> {
        self.solver.update_params(|g| set(g, v))?;
        let (z, x) = (&self.z, &self.x);
        self.solver.with_compiled(&self.weights, |system, _| {
            let (mut f, mut costs) = (Vec::new(), Vec::new());
            if with_values {
                f = vec![0.0; system.dim()];
                system.residual(z, &mut f);
                check_finite("KKT residual with the parameter moved", &f, f.len())?;
                costs = system.player_costs(x)?;
            }
            Ok(Evaluated {
                f,
                lower: system.lower().to_vec(),
                upper: system.upper().to_vec(),
                costs,
            })
        })
    }

    /// The right-hand side from `dF/dp` on free rows and `d bound/dp` on
    /// held ones.
    fn rhs(&self, df: impl Fn(usize) -> f64, dbound: impl Fn(usize) -> f64) -> Vec<f64> {
        (0..self.z.len())
            .map(|j| match self.states[j] {
                ComponentState::Free => -df(j),
                _ => dbound(j),
            })
            .collect()
    }

    /// Solves `M dz = r` and completes the derivative.
    fn forward(&mut self, mut r: Vec<f64>, dcost_partial: &[f64]) -> Result<Derivative, GameError> {
        let x = &self.x;
        let (dx, dcost) = self.solver.with_compiled(&self.weights, |system, solver| {
            solver.solve_linearization(&mut r, false)?;
            let dx = system.full_primal_direction(&r);
            let grad = system.player_cost_directional(x, &dx)?;
            Ok((dx, grad))
        })?;
        let dcost = dcost
            .iter()
            .zip(dcost_partial)
            .map(|(a, b)| a + b)
            .collect();
        Ok(Derivative {
            dz: r,
            dx,
            dcost,
            degenerate: self.degenerate.clone(),
        })
    }
}

/// The entry `index` of the parameter `name`, its value, and whether a
/// bound reads it.
fn resolve_parameter<G: Game>(
    game: &G,
    name: &str,
    index: usize,
) -> Result<(ParameterEntry, f64, bool), GameError> {
    let params = game.parameters();
    let unknown = || GameError::UnknownParameter {
        name: name.to_owned(),
        index,
        known: if params.is_empty() {
            "none".to_owned()
        } else {
            let list: Vec<String> = params
                .iter()
                .map(|p| match p.len {
                    1 => format!("`{}` (index 0)", p.name),
                    n => format!("`{}` (index 0..{n})", p.name),
                })
                .collect();
            list.join(", ")
        },
    };
    let field = params
        .iter()
        .position(|p| p.name == name)
        .ok_or_else(unknown)?;
    if index >= params[field].len {
        return Err(unknown());
    }
    if params[field].penalty_weight {
        return Err(GameError::ParameterNotDifferentiable {
            name: name.to_owned(),
            reason: "a penalty weight of a `shared soft(..)` block reads it".to_owned(),
        });
    }
    let entry = ParameterEntry { field, index };
    let value = game.parameter_value(entry).ok_or_else(unknown)?;
    if !value.is_finite() {
        return Err(GameError::NonFiniteInput {
            what: "parameter value",
            index,
        });
    }
    Ok((entry, value, params[field].in_bounds))
}

/// The bounds, and optionally `F` and the costs, with a parameter moved.
struct Evaluated {
    f: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    costs: Vec<f64>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
