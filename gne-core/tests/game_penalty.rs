//! Soft shared constraints against the closed form of the three-car game.
//!
//! With `D = x2(0) + dt - x3(0)` (the lane gap car 2 would close at full
//! speed), car 2 plays `v2 = 1 - sigma` and car 3 `v3 = alpha sigma`, so
//! `x2 - x3 = D - (1 + alpha) sigma`. Hard: `sigma = D / (1 + alpha)`.
//! Quadratic penalty of weight `w`: `sigma = w max(x2 - x3, 0)`, hence
//! `sigma = w D / (1 + w (1 + alpha))`. Exact penalty of weight `w`:
//! `sigma = min(D / (1 + alpha), w)`.

mod common;

use common::*;
use gne_core::game::{
    CertificateSettings, GameError, GameSolver, SharedPenalty, SharedWeights, Start,
    certify_solution,
};

const D: f64 = 0.5 + 1.0 - 0.75;

fn solver_and_weights(alpha: f64) -> (GameSolver<ThreeCars>, SharedWeights) {
    let mut solver = GameSolver::new(ThreeCars::default());
    let s = solver.structure().unwrap().clone();
    (
        solver,
        SharedWeights::per_player(&s, &[1.0, 1.0, alpha]).unwrap(),
    )
}

#[test]
fn a_quadratic_penalty_gives_the_penalised_equilibrium() {
    for alpha in [0.25, 1.0, 4.0] {
        let (mut solver, weights) = solver_and_weights(alpha);
        for w in [0.5, 10.0, 1e4] {
            solver
                .soften_shared(Some(SharedPenalty::Quadratic { weight: w }))
                .unwrap();
            let sol = solver.solve(&weights, Start::Cold).unwrap();
            assert!(sol.is_solved() && sol.is_relaxed());
            let sigma = w * D / (1.0 + w * (1.0 + alpha));
            assert!((sol.sigma[0] - sigma).abs() < 1e-8, "alpha {alpha} w {w}");
            let (x2, x3) = (sol.x[2], sol.x[4]);
            assert!((x2 - x3 - D / (1.0 + w * (1.0 + alpha))).abs() < 1e-8);
            // Car 3's actual multiplier is alpha sigma, as in the hard game.
            assert!((sol.player_shared_multipliers(2)[0] - alpha * sigma).abs() < 1e-8);
        }
        // Hard again: the closed form of the game itself, on the same
        // compiled solver.
        solver.soften_shared(None).unwrap();
        let hard = solver.solve(&weights, Start::Cold).unwrap();
        assert!(hard.is_solved() && !hard.is_relaxed());
        assert!((hard.sigma[0] - D / (1.0 + alpha)).abs() < 1e-8);
        assert_eq!(solver.rebuilds(), 1);
    }
}

#[test]
fn an_exact_penalty_caps_the_multiplier_and_is_exact_above_it() {
    let alpha = 1.0;
    let (mut solver, weights) = solver_and_weights(alpha);
    let hard_sigma = D / (1.0 + alpha);
    for w in [0.1, 0.3, 1.0, 50.0] {
        solver
            .soften_shared(Some(SharedPenalty::Exact { weight: w }))
            .unwrap();
        let sol = solver.solve(&weights, Start::Cold).unwrap();
        assert!(sol.is_solved() && sol.is_relaxed());
        let sigma = hard_sigma.min(w);
        assert!(
            (sol.sigma[0] - sigma).abs() < 1e-8,
            "w {w}: {}",
            sol.sigma[0]
        );
        let gap = sol.x[2] - sol.x[4];
        let want = (D - (1.0 + alpha) * w).max(0.0);
        assert!((gap - want).abs() < 1e-8, "w {w}: gap {gap}, want {want}");
    }
}

#[test]
fn relaxed_solutions_are_never_certified_and_bad_weights_are_refused() {
    let (mut solver, weights) = solver_and_weights(1.0);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        for p in [
            SharedPenalty::Quadratic { weight: bad },
            SharedPenalty::Exact { weight: bad },
        ] {
            assert!(matches!(
                solver.soften_shared(Some(p)),
                Err(GameError::InvalidParameter { .. })
            ));
        }
    }
    assert_eq!(solver.shared_override(), None);
    solver
        .soften_shared(Some(SharedPenalty::Exact { weight: 100.0 }))
        .unwrap();
    // Feasible and with the hard game's multiplier, but still relaxed.
    let sol = solver.solve(&weights, Start::Cold).unwrap();
    assert!(sol.is_relaxed());
    let cert = certify_solution(solver.game(), &sol, &CertificateSettings::default(), &[]);
    assert!(matches!(cert, Err(GameError::Relaxed)), "{cert:?}");
    // The softening survives a parameter update.
    solver.update_params(|g| g.x0[2] = 1.0).unwrap();
    let moved = solver.solve(&weights, Start::Cold).unwrap();
    assert!(moved.is_relaxed());
    assert!((moved.sigma[0] - (0.5 + 1.0 - 1.0) / 2.0).abs() < 1e-8);
}
