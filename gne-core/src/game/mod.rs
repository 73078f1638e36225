//! The game layer: games with private and shared constraints, their KKT
//! systems with shared-multiplier weights `A_i`, equilibria and certificates.
//!
//! - [`model`]: the [`Game`] trait and its [`GameStructure`].
//! - [`SharedWeights`]: the weights `A_i` that select a (non-)normalized GNE.
//! - [`KktSystem`]: the modified KKT conditions as an MCP, with [`KktLayout`]
//!   describing where everything lives in `z`.
//! - [`GameSolver`]: solves a game repeatedly (new parameters, weights, warm
//!   starts) with one symbolic analysis; returns a [`GameSolution`].
//! - [`Certificate`]: per-player KKT residuals and best-response re-solves,
//!   which reject stationary points that are not equilibria.
//! - [`sweep()`]: continuation over a list of weights, warm-starting each solve
//!   from its neighbour, in both directions.
//!
//! A whole round trip on Harker's game (two players, one variable each in
//! `[0, 10]`, shared `x_1 + x_2 <= 15`), written by hand:
//!
//! ```
//! use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput, NonFiniteElement};
//! use gne_core::game::*;
//! use num_dual::DualNum;
//!
//! /// `own^2 + c own other - b own`, variables `[own, other]`.
//! struct Cost(f64, f64);
//! impl ElementFn<2, 1> for Cost {
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 2]) -> [D; 1] {
//!         [v[0] * v[0] + v[0] * v[1] * self.0 - v[0] * self.1]
//!     }
//! }
//! struct Capacity;
//! impl ElementFn<2, 1> for Capacity {
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 2]) -> [D; 1] {
//!         [v[0] + v[1] - 15.0]
//!     }
//! }
//!
//! struct Harker;
//! impl Game for Harker {
//!     type Key = u8;
//!     fn structure(&self) -> Result<GameStructure<u8>, GameError> {
//!         let el = |kind, key, vars: [usize; 2]| ElementSpec {
//!             kind, key, vars: vars.to_vec(), outputs: 1, linear_vars: 0, label: format!("e{key}"),
//!             holders: Default::default(),
//!         };
//!         Ok(GameStructure {
//!             players: vec![
//!                 PlayerLayout { name: "p1".into(), vars: 0..1 },
//!                 PlayerLayout { name: "p2".into(), vars: 1..2 },
//!             ],
//!             blocks: vec![],
//!             lower: vec![0.0; 2],
//!             upper: vec![10.0; 2],
//!             elements: vec![
//!                 el(ElementKind::Cost { player: 0 }, 0, [0, 1]),
//!                 el(ElementKind::Cost { player: 1 }, 1, [1, 0]),
//!                 el(ElementKind::Shared, 2, [0, 1]),
//!             ],
//!         })
//!     }
//!     fn eval_element(&self, key: &u8, x: &[f64], order: DerivativeOrder, out: &mut ElementOutput)
//!         -> Result<(), NonFiniteElement> {
//!         match key {
//!             0 => evaluate(&Cost(8.0 / 3.0, 34.0), x, order, out),
//!             1 => evaluate(&Cost(1.25, 24.25), x, order, out),
//!             _ => evaluate(&Capacity, x, order, out),
//!         }
//!     }
//! }
//!
//! let mut solver = GameSolver::new(Harker);
//! let structure = solver.structure()?.clone();
//! // Player 2 carries 20 times player 1's shared multiplier.
//! let weights = SharedWeights::per_player(&structure, &[1.0, 20.0])?;
//! let sol = solver.solve(&weights, Start::Primal(&[9.9, 5.1]))?;
//! assert!(sol.is_solved());
//! assert!((sol.x[0] - 10.0).abs() < 1e-6 && (sol.x[1] - 5.0).abs() < 1e-6);
//! // Player 2's actual shared multiplier is 20 sigma.
//! assert!((sol.player_shared_multipliers(1)[0] - 20.0 * sol.sigma[0]).abs() < 1e-12);
//! // Each player's own problem, re-solved with the other held fixed, agrees.
//! let cert = certify_solution(solver.game(), &sol, &CertificateSettings::default(), &[])?;
//! assert!(cert.certified);
//! # Ok::<(), GameError>(())
//! ```

mod bounded_lsq;
mod certificate;
mod error;
mod extend;
mod feasibility;
mod kkt;
pub(crate) mod layout;
pub mod model;
mod penalty;
mod reference;
pub mod sensitivity;
mod shape;
mod shift;
mod solution;
mod solve;
mod sweep;
mod validate;
mod weights;

pub use certificate::{
    BestResponseAttempt, BestResponseStart, Certificate, CertificateSettings, DeviationSearch,
    PlayerCertificate, certify_point, certify_solution,
};
pub use error::GameError;
pub use extend::HorizonExtension;
pub use feasibility::{Violation, constraint_violation};
pub use kkt::KktSystem;
pub use layout::{KktLayout, KktRow};
pub use model::{
    ElementKind, ElementSpec, Game, GameStructure, Holders, ParameterEntry, ParameterInfo,
    ParameterRead, PlayerLayout, TypedGame, VariableBlock,
};
pub use penalty::SharedPenalty;
pub use sensitivity::{Adjoint, ComponentState, Derivative, Sensitivities, SensitivitySettings};
pub use shape::{GameShape, ShapeValue};
pub use shift::SharedTail;
pub use solution::{BlockValues, ElementFailure, GameSolution};
pub use solve::{GameSolver, GameSolverSettings, Start, solve_game};
pub use sweep::{
    FoundPoint, Sweep, SweepPass, SweepPoint, SweepSettings, continuation, multi_start, same_point,
    sweep,
};
pub use weights::SharedWeights;

pub(crate) use validate::{copy_bounds, validate_bounds};
