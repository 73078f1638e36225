//! `shared soft(..)` blocks: the declared penalties, the penalised
//! equilibrium against the closed form of the three-car game, and the
//! runtime switch back to the hard game on the same compiled solver.
//!
//! With `D = x2(0) + dt - x3(0)`, car 2 plays `v2 = 1 - sigma` and car 3
//! `v3 = alpha sigma` (`dt = 1`); under a quadratic penalty of weight `w`
//! on `x2 <= x3`, `sigma = w max(x2 - x3, 0)`, so
//! `sigma = w D / (1 + w (1 + alpha))`; hard, `sigma = D / (1 + alpha)`.

use gne_core::game::{Game, GameError, GameSolver, SharedPenalty, SharedWeights, Start};
use gne_tests::soft::SoftThreeCars;

fn game(w: f64) -> SoftThreeCars {
    SoftThreeCars {
        x0: [0.0, 0.5, 0.75],
        dt: 1.0,
        w,
        wall: 3.0,
    }
}

const D: f64 = 0.5 + 1.0 - 0.75;

#[test]
fn the_game_declares_which_rows_are_soft_with_their_weights() {
    let g = game(20.0);
    let mut p = vec![SharedPenalty::Hard; g.structure().unwrap().num_shared()];
    g.shared_penalties(&mut p).unwrap();
    assert_eq!(
        p,
        [
            SharedPenalty::Hard,
            SharedPenalty::Quadratic { weight: 20.0 },
            SharedPenalty::Exact { weight: 6.0 },
        ]
    );
    // A bad weight names its parameter expression.
    let err = game(-1.0).shared_penalties(&mut p).unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, .. } if name == "w"),
        "{err}"
    );
    assert!(matches!(
        g.shared_penalties(&mut p[..2]),
        Err(GameError::LengthMismatch { .. })
    ));
}

#[test]
fn a_soft_block_gives_the_penalised_equilibrium_and_can_be_made_hard() {
    let alpha = 0.5;
    let w = 4.0;
    let mut solver = GameSolver::new(game(w));
    let s = solver.structure().unwrap().clone();
    let weights = SharedWeights::per_player(&s, &[1.0, 1.0, alpha]).unwrap();
    let soft = solver.solve(&weights, Start::Cold).unwrap();
    assert!(soft.is_solved() && soft.is_relaxed());
    let sigma = w * D / (1.0 + w * (1.0 + alpha));
    assert!((soft.sigma[1] - sigma).abs() < 1e-8, "{}", soft.sigma[1]);
    assert!(soft.sigma[0].abs() < 1e-10 && soft.sigma[2].abs() < 1e-10);
    // A new weight is a parameter update.
    solver.update_params(|g| g.w = 1e3).unwrap();
    let stiffer = solver.solve(&weights, Start::Full(soft.z())).unwrap();
    let sigma = 1e3 * D / (1.0 + 1e3 * (1.0 + alpha));
    assert!((stiffer.sigma[1] - sigma).abs() < 1e-8);
    // Every row hard: the game's own equilibrium.
    solver.soften_shared(Some(SharedPenalty::Hard)).unwrap();
    let hard = solver.solve(&weights, Start::Cold).unwrap();
    assert!(hard.is_solved() && !hard.is_relaxed());
    assert!((hard.sigma[1] - D / (1.0 + alpha)).abs() < 1e-8);
    assert!((hard.x[2] - hard.x[4]).abs() < 1e-8);
    assert_eq!(solver.rebuilds(), 1);
}
