//! A game compiled once: `game!`'s shape (the parameters its indices and
//! ranges read) and bounds (its bound statements alone) against what the
//! full structure says, and a `GameSolver` that keeps its compilation
//! across parameter updates and refuses a new shape.

use gne_core::game::{Game, GameError, GameSolver, SharedWeights, Start};
use gne_tests::features::Features;
use gne_tests::racing::{Racing, Track};

fn features() -> Features {
    Features {
        n: 3,
        m: 1,
        lim: [2.0, 0.5, 1.5],
        target: 0.3,
        offset: 0,
    }
}

fn racing(horizon: usize) -> Racing {
    Racing {
        horizon,
        dt: 0.1,
        beta_u: 0.1,
        d_safe: 0.4,
        v_max: [3.0, 2.85],
        init: [
            [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
            [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
        ],
        track: Track { kappa: 1.0 / 1.2 },
    }
}

/// `bounds()` must write exactly the structure's bounds.
fn assert_bounds_match<G: Game>(game: &G) {
    let s = game.structure().unwrap();
    let n = s.num_vars();
    let (mut lower, mut upper) = (vec![7.0; n], vec![-7.0; n]);
    game.bounds(&mut lower, &mut upper).unwrap();
    assert_eq!(lower, s.lower);
    assert_eq!(upper, s.upper);
}

#[test]
fn the_shape_is_the_parameters_that_indices_and_ranges_read() {
    let g = features();
    // `n` (stage ranges), `m` and `offset` (stage indices); not the
    // floating-point `lim` and `target`.
    assert_eq!(g.shape().unwrap().to_string(), "n = 3, m = 1, offset = 0");
    let mut h = features();
    h.lim = [1.0, 1.0, 1.0];
    h.target = -4.0;
    assert_eq!(g.shape().unwrap(), h.shape().unwrap());
    h.m = 2;
    assert_ne!(g.shape().unwrap(), h.shape().unwrap());
    assert_eq!(racing(10).shape().unwrap().to_string(), "horizon = 10");
}

#[test]
fn equal_shapes_have_equal_sparsity() {
    // The promise a compiled solver relies on, checked on the structures.
    let (a, mut b) = (features(), features());
    b.lim = [0.7, 0.2, 0.9];
    b.target = 1.0;
    let (sa, sb) = (a.structure().unwrap(), b.structure().unwrap());
    assert!(sa.same_sparsity(&sb));
    assert_eq!(
        sa.elements.iter().map(|e| &e.key).collect::<Vec<_>>(),
        sb.elements.iter().map(|e| &e.key).collect::<Vec<_>>()
    );
    let mut c = racing(6);
    c.init[1][2] = 3.0;
    c.v_max = [2.0, 2.5];
    assert!(
        racing(6)
            .structure()
            .unwrap()
            .same_sparsity(&c.structure().unwrap())
    );
    assert!(
        !racing(6)
            .structure()
            .unwrap()
            .same_sparsity(&racing(7).structure().unwrap())
    );
}

#[test]
fn generated_bounds_are_the_structures_bounds() {
    let mut g = features();
    assert_bounds_match(&g);
    g.lim = [0.1, 4.0, 0.0];
    assert_bounds_match(&g);
    let mut r = racing(5);
    assert_bounds_match(&r);
    r.init[0] = [2.0, 0.1, -1.0, 0.2, 3.0, 0.3];
    r.v_max = [1.0, f64::INFINITY];
    assert_bounds_match(&r);
}

#[test]
fn generated_bounds_report_the_errors_the_structure_reports() {
    let mut g = features();
    // `-lim <= x <= lim` with lim < 0 is an empty box.
    g.lim[1] = -1.0;
    let from_structure = g.structure().unwrap_err();
    let n = features().structure().unwrap().num_vars();
    let (mut lower, mut upper) = (vec![0.0; n], vec![0.0; n]);
    let from_bounds = g.bounds(&mut lower, &mut upper).unwrap_err();
    assert_eq!(from_structure, from_bounds);
    assert!(matches!(from_bounds, GameError::InvalidParameter { ref name, .. } if name == "lim"));
    // Slices of the wrong length.
    let mut short = vec![0.0; n - 1];
    assert!(matches!(
        features().bounds(&mut short, &mut upper),
        Err(GameError::LengthMismatch { .. })
    ));
}

#[test]
fn a_compiled_game_takes_new_initial_states_without_rebuilding() {
    let mut solver = GameSolver::new(racing(6));
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 0.5]).unwrap();
    let first = solver.solve(&weights, Start::Cold).unwrap();
    assert!(first.is_solved());
    let mut moved = racing(6);
    moved.init[0][2] = 1.3;
    moved.init[1][0] = 2.0;
    solver
        .update_params(|g| {
            g.init = moved.init;
        })
        .unwrap();
    let warm = solver.solve(&weights, Start::Primal(&first.x)).unwrap();
    assert!(warm.is_solved());
    assert_eq!(solver.rebuilds(), 1);
    // The same equilibrium as a solver compiled for the new state from
    // the same start, and it starts where the new state says.
    let mut fresh = GameSolver::new(moved);
    let reference = fresh.solve(&weights, Start::Primal(&first.x)).unwrap();
    assert!(reference.is_solved());
    let gap = warm
        .x
        .iter()
        .zip(&reference.x)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-9, "max gap {gap}");
    let x0 = warm.block("car[0]", "x").unwrap();
    assert_eq!(x0.get(0, 2), Some(1.3));
}

#[test]
fn a_new_horizon_is_refused_until_recompiled() {
    let mut solver = GameSolver::new(racing(4));
    let w4 = SharedWeights::normalized(solver.structure().unwrap());
    assert!(solver.solve(&w4, Start::Cold).unwrap().is_solved());
    let err = solver.update_params(|g| g.horizon = 5).unwrap_err();
    match &err {
        GameError::ShapeChanged { compiled, now } => {
            assert_eq!(compiled.to_string(), "horizon = 4");
            assert_eq!(now.to_string(), "horizon = 5");
        }
        other => panic!("expected ShapeChanged, got {other:?}"),
    }
    assert!(matches!(
        solver.solve(&w4, Start::Cold),
        Err(GameError::ShapeChanged { .. })
    ));
    solver.recompile().unwrap();
    assert_eq!(solver.rebuilds(), 2);
    let w5 = SharedWeights::normalized(solver.structure().unwrap());
    let sol = solver.solve(&w5, Start::Cold).unwrap();
    assert!(sol.is_solved());
    assert_eq!(sol.block("car[1]", "u").unwrap().block().stages, 0..5);
}

#[test]
fn a_bad_update_keeps_the_old_bounds_and_is_retried() {
    let mut solver = GameSolver::new(features());
    let good = solver.structure().unwrap().upper.clone();
    assert!(solver.update_params(|g| g.lim[0] = f64::NAN).is_err());
    // Every call reports it until the parameter is fixed.
    assert!(solver.structure().is_err());
    let weights = SharedWeights::normalized(&features().structure().unwrap());
    assert!(solver.solve(&weights, Start::Cold).is_err());
    solver.update_params(|g| g.lim[0] = 2.0).unwrap();
    assert_eq!(solver.structure().unwrap().upper, good);
    solver.game_mut().lim[2] = 0.25;
    let upper = &solver.structure().unwrap().upper;
    let x = features().structure().unwrap();
    let x = x.block("a", "x").unwrap();
    assert_eq!(upper[x.index(1, 2).unwrap()], 0.25);
}
