//! End to end: games written with `game!`, solved by the game layer of
//! gne-core, checked against the hand-derived equilibria of
//! specs/examples.md and the best-response certificate; and, for every
//! example game, the assembled KKT function `F` against the costs and
//! constraints, and its Jacobian against finite differences of `F`.

#![allow(clippy::needless_range_loop)]

use gne_core::game::{
    CertificateSettings, Game, GameSolver, KktSystem, SharedWeights, Start, certify_solution,
};
use gne_core::mcp::Mcp;
use gne_examples::games::harker::Harker;
use gne_examples::games::three_cars::ThreeCars;
use gne_tests::check::{Points, check_kkt};
use gne_tests::features::Features;
use gne_tests::lifting::Lifting;
use gne_tests::racing::{Racing, Track};
use gne_tests::unicycles::Unicycles;

fn three_cars() -> ThreeCars {
    ThreeCars {
        x0: [0.0, 0.5, 0.75],
        dt: 1.0,
    }
}

/// `x_1 = 1`, `x_2 = x_3 = 1.5 - 0.75 / (1 + alpha)`,
/// `sigma = 0.75 / (1 + alpha)` (car 2 carries `sigma`, car 3 `alpha sigma`).
#[test]
fn three_cars_follow_the_closed_form_over_alpha() {
    let mut solver = GameSolver::new(three_cars());
    let structure = solver.structure().unwrap().clone();
    let mut previous: Option<Vec<f64>> = None;
    for n in 0..=16 {
        let alpha = 10f64.powf(-2.0 + 4.0 * n as f64 / 16.0);
        let weights = SharedWeights::per_player(&structure, &[1.0, 1.0, alpha]).unwrap();
        let start = match &previous {
            Some(z) => Start::Full(z),
            None => Start::Cold,
        };
        let sol = solver.solve(&weights, start).unwrap();
        assert!(sol.is_solved(), "alpha {alpha}: {:?}", sol.report.status);
        let p = solver.game().profile(&sol.x).unwrap();
        let sigma = 0.75 / (1.0 + alpha);
        let c = 1.5 - sigma;
        assert!(
            (p.car1.x - 1.0).abs() < 1e-7,
            "alpha {alpha}: x1 = {}",
            p.car1.x
        );
        assert!(
            (p.car2.x - c).abs() < 1e-7,
            "alpha {alpha}: x2 = {} vs {c}",
            p.car2.x
        );
        assert!(
            (p.car3.x - c).abs() < 1e-7,
            "alpha {alpha}: x3 = {} vs {c}",
            p.car3.x
        );
        assert!((p.car2.v - (c - 0.5)).abs() < 1e-7 && (p.car3.v - (c - 0.75)).abs() < 1e-7);
        assert!(
            (sol.sigma[0] - sigma).abs() < 1e-7,
            "alpha {alpha}: sigma {} vs {sigma}",
            sol.sigma[0]
        );
        assert!((sol.player_shared_multipliers(2)[0] - alpha * sigma).abs() < 1e-7);
        let cert =
            certify_solution(solver.game(), &sol, &CertificateSettings::default(), &[]).unwrap();
        assert!(cert.certified, "alpha {alpha}: {cert:?}");
        previous = Some(sol.z().to_vec());
    }
}

#[test]
fn harker_solutions() {
    let mut solver = GameSolver::new(Harker { capacity: 15.0 });
    let structure = solver.structure().unwrap().clone();
    // The normalized (variational) solution (5, 9), for any alpha.
    for alpha in [1.0, 0.3, 20.0] {
        let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
        let sol = solver.solve(&weights, Start::Primal(&[4.0, 8.0])).unwrap();
        assert!(sol.is_solved());
        assert!(
            (sol.x[0] - 5.0).abs() < 1e-7 && (sol.x[1] - 9.0).abs() < 1e-7,
            "alpha {alpha}: {:?}",
            sol.x
        );
    }
    // At alpha = 20, the end point (10, 5) and the interior point of the segment.
    let weights = SharedWeights::per_player(&structure, &[1.0, 20.0]).unwrap();
    let sol = solver
        .solve(&weights, Start::Primal(&[9.95, 5.05]))
        .unwrap();
    assert!(sol.is_solved());
    assert!(
        (sol.x[0] - 10.0).abs() < 1e-7 && (sol.x[1] - 5.0).abs() < 1e-7,
        "{:?}",
        sol.x
    );
    // alpha = (0.75 t - 5.75) / (2t/3 - 6) at t = 114.25 / (40/3 - 0.75).
    let t = 114.25 / (40.0 / 3.0 - 0.75);
    let sol = solver.solve(&weights, Start::Primal(&[9.1, 5.9])).unwrap();
    assert!(sol.is_solved());
    assert!(
        (sol.x[0] - t).abs() < 1e-6 && (sol.x[1] - (15.0 - t)).abs() < 1e-6,
        "{:?} vs t = {t}",
        sol.x
    );
    assert!(
        (sol.sigma[0] - (2.0 * t / 3.0 - 6.0)).abs() < 1e-6,
        "sigma {}",
        sol.sigma[0]
    );
    let cert = certify_solution(solver.game(), &sol, &CertificateSettings::default(), &[]).unwrap();
    assert!(cert.certified, "{cert:?}");
}

/// A random KKT point: primal variables in `[lo, hi]` (fixed ones at their
/// value), multipliers in `[0.1, 1]`.
fn random_z<G: Game>(
    game: &G,
    weights: &SharedWeights,
    pts: &mut Points,
    lo: f64,
    hi: f64,
) -> Vec<f64> {
    let s = game.structure().unwrap();
    let kkt = KktSystem::full(game, &s, weights).unwrap();
    let mut z = pts.vec(kkt.dim(), 0.1, 1.0);
    for v in 0..s.num_vars() {
        z[v] = if s.lower[v] == s.upper[v] {
            s.lower[v]
        } else {
            pts.uniform(lo, hi)
        };
    }
    z
}

#[test]
fn assembled_kkt_matches_costs_constraints_and_finite_differences() {
    let mut pts = Points::new(2024);
    let g = three_cars();
    let s = g.structure().unwrap();
    let w = SharedWeights::per_player(&s, &[1.0, 1.0, 3.0]).unwrap();
    assert_eq!(
        check_kkt(&g, &w, &random_z(&g, &w, &mut pts, -1.0, 1.0), 1e-6),
        6 + 3 + 1
    );

    let g = Harker { capacity: 15.0 };
    let s = g.structure().unwrap();
    let w = SharedWeights::per_player(&s, &[1.0, 0.5]).unwrap();
    assert_eq!(
        check_kkt(&g, &w, &random_z(&g, &w, &mut pts, 0.0, 10.0), 1e-6),
        3
    );

    let g = Lifting {
        a: 1.5,
        n: 3,
        c: [0.5, -2.0],
    };
    let w = SharedWeights::normalized(&g.structure().unwrap());
    assert_eq!(
        check_kkt(&g, &w, &random_z(&g, &w, &mut pts, -0.9, 0.9), 1e-6),
        3 + 2
    );

    let g = Features {
        n: 2,
        m: 1,
        lim: [2.0, 0.5, 1.5],
        target: 0.3,
        offset: 0,
    };
    let s = g.structure().unwrap();
    let w = SharedWeights::per_player(&s, &[1.0, 4.0]).unwrap();
    let n = check_kkt(&g, &w, &random_z(&g, &w, &mut pts, -0.4, 0.4), 1e-6);
    assert_eq!(n, s.num_vars() + 2 + 2 * 2 + 1);

    let g = Unicycles {
        horizon: 3,
        dt: 0.2,
        start: [[0.0, 0.0, 0.1], [1.0, 0.0, 1.2], [0.0, 1.0, -0.4]],
        goal: [[2.0, 2.0], [-1.0, 1.0], [1.0, -2.0]],
        effort: 0.1,
        max_speed: 1.5,
        clearance: 0.3,
    };
    let s = g.structure().unwrap();
    let w = SharedWeights::per_player(&s, &[1.0, 2.0, 0.5]).unwrap();
    let n = check_kkt(&g, &w, &random_z(&g, &w, &mut pts, -1.0, 1.0), 1e-5);
    assert_eq!(n, s.num_vars() + 3 * 3 * 3 + 3 * 3);

    let g = Racing {
        horizon: 3,
        dt: 0.1,
        beta_u: 0.1,
        d_safe: 0.4,
        v_max: [3.0, 3.0],
        init: [
            [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
            [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
        ],
        track: Track { kappa: 0.5 },
    };
    let s = g.structure().unwrap();
    let w = SharedWeights::per_player(&s, &[1.0, 0.2]).unwrap();
    let n = check_kkt(&g, &w, &random_z(&g, &w, &mut pts, 0.1, 1.0), 1e-5);
    assert_eq!(n, s.num_vars() + 2 * 3 * 6 + 3);
}

/// The racing game solves from a zero-input rollout, and changing the
/// horizon (a parameter) needs no recompilation, only a rebuilt structure.
#[test]
fn racing_game_solves_for_two_horizons() {
    for n in [5usize, 8] {
        let game = Racing {
            horizon: n,
            dt: 0.1,
            beta_u: 0.1,
            d_safe: 0.4,
            v_max: [3.0, 3.0],
            init: [
                [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
                [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
            ],
            track: Track { kappa: 0.0 },
        };
        // Start from the zero-input rollout (constant speed on a straight).
        let mut profile = game
            .profile(&vec![0.0; game.structure().unwrap().num_vars()])
            .unwrap();
        for i in 0..2 {
            let mut x = game.init[i];
            for k in 0..=n {
                profile.car[i].x[k] = x;
                x = gne_tests::racing::rk4_step(&game.track, &x, &[0.0, 0.0], game.dt);
            }
        }
        let x0 = game.primal(&profile).unwrap();
        let mut solver = GameSolver::new(game);
        let structure = solver.structure().unwrap().clone();
        let weights = SharedWeights::per_player(&structure, &[1.0, 1.0]).unwrap();
        let sol = solver.solve(&weights, Start::Primal(&x0)).unwrap();
        assert!(sol.is_solved(), "horizon {n}: {:?}", sol.report.status);
        let p = solver.game().profile(&sol.x).unwrap();
        for i in 0..2 {
            // Both cars accelerate at the limit, within the speed limit.
            assert!(
                p.car[i].u.iter().all(|u| u[0] > 0.0 && u[0] <= 2.1 + 1e-9),
                "{:?}",
                p.car[i].u
            );
            assert!(p.car[i].x.iter().all(|x| x[0] <= 3.0 + 1e-9));
            // The initial state is fixed by its bounds (up to round-off of the solver).
            for j in 0..6 {
                assert!((p.car[i].x[0][j] - solver.game().init[i][j]).abs() < 1e-12);
            }
        }
    }
}
