//! The certificate accepts the equilibria derived by hand and rejects
//! points that are not equilibria, including KKT points of non-convex games.

mod common;

use common::*;
use gne_core::game::{
    BestResponseStart, CertificateSettings, Game, GameError, GameSolver, SharedWeights, Start,
    certify_point, certify_solution,
};

#[test]
fn three_cars_equilibrium_set_is_exactly_c_in_075_to_15() {
    let game = ThreeCars::default();
    let settings = CertificateSettings::default();
    for c in [0.75, 0.8, 1.0, 1.125, 1.3, 1.45, 1.5] {
        let cert = certify_point(&game, &three_cars_point(c), &settings, &[]).unwrap();
        assert!(cert.certified, "c = {c}: {cert:#?}");
        assert!(cert.players.iter().all(|p| p.multipliers_estimated));
        assert!(cert.max_kkt_residual() < 1e-9, "c = {c}");
    }
    // Below 0.75 car 3 would be driving backwards: staying put is better by
    // (c - 0.75)^2 / 2, and its shared multiplier would have to be negative.
    let cert = certify_point(&game, &three_cars_point(0.6), &settings, &[]).unwrap();
    assert!(!cert.certified);
    let car3 = &cert.players[2];
    assert!(!car3.certified);
    assert!(
        (car3.improvement.unwrap() - 0.15f64.powi(2) / 2.0).abs() < 1e-7,
        "{car3:#?}"
    );
    // Stationarity in (x3, v3) is (mu3 - sigma3, v3 - mu3) with v3 = -0.15;
    // with sigma3 >= 0 the least-squares best is sigma3 = 0, mu3 = -0.075,
    // leaving 0.075 in both rows.
    assert!(
        (car3.kkt_residual - 0.075).abs() < 1e-7,
        "{}",
        car3.kkt_residual
    );
    assert!(cert.players[0].certified && cert.players[1].certified);
    // Above 1.5 car 2 overshoots its unconstrained optimum x2 = 1.5.
    let cert = certify_point(&game, &three_cars_point(1.6), &settings, &[]).unwrap();
    assert!(!cert.certified && !cert.players[1].certified);
    assert!((cert.players[1].improvement.unwrap() - 0.005).abs() < 1e-7);
}

#[test]
fn three_cars_solutions_are_certified_with_their_own_multipliers() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let structure = solver.structure().unwrap().clone();
    for alpha in [0.01, 0.2, 1.0, 5.0, 100.0] {
        let weights = SharedWeights::per_player(&structure, &[1.0, 1.0, alpha]).unwrap();
        let sol = solver.solve(&weights, Start::Cold).unwrap();
        let cert =
            certify_solution(solver.game(), &sol, &CertificateSettings::default(), &[]).unwrap();
        assert!(cert.certified, "alpha {alpha}: {cert:#?}");
        assert!(cert.players.iter().all(|p| !p.multipliers_estimated));
        assert!(cert.max_improvement() < 1e-8);
        // Every player was re-solved from the candidate, the cold start and
        // the random starts.
        for p in &cert.players {
            assert_eq!(p.best_responses.len(), 2 + 4);
            assert_eq!(p.best_responses[1].start, BestResponseStart::Cold);
            assert!(
                p.best_responses
                    .iter()
                    .all(|a| a.status.as_str() == "solved")
            );
        }
    }
}

#[test]
fn harker_solutions_are_certified_and_other_points_rejected() {
    let game = Harker;
    let structure = game.structure().unwrap();
    let settings = CertificateSettings::default();
    let mut solver = GameSolver::new(Harker);
    let normalized = SharedWeights::per_player(&structure, &[1.0, 1.0]).unwrap();
    let sol = solver.solve(&normalized, Start::Cold).unwrap();
    assert!(
        certify_solution(&game, &sol, &settings, &[])
            .unwrap()
            .certified
    );

    let alpha = 20.0;
    let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
    for start in [[5.5, 8.5], [9.9, 5.1], [9.1, 5.9]] {
        let sol = solver.solve(&weights, Start::Primal(&start)).unwrap();
        assert!(sol.is_solved());
        let cert = certify_solution(&game, &sol, &settings, &[]).unwrap();
        assert!(cert.certified, "{:?}: {cert:#?}", sol.x);
    }
    // The whole segment t in [9, 10] is an equilibrium set; t = 8 is not
    // (player 1 gains by moving to its unconstrained optimum 23/3).
    for t in [9.0, 9.5, 10.0] {
        assert!(
            certify_point(&game, &[t, 15.0 - t], &settings, &[])
                .unwrap()
                .certified,
            "t {t}"
        );
    }
    let cert = certify_point(&game, &[8.0, 7.0], &settings, &[]).unwrap();
    assert!(!cert.certified && !cert.players[0].certified);
    let expected = (8.0f64 - 23.0 / 3.0).powi(2); // J1 is a parabola with unit curvature
    assert!((cert.players[0].improvement.unwrap() - expected).abs() < 1e-7);
    // Infeasible points are rejected whatever the players think.
    let cert = certify_point(&game, &[10.0, 6.0], &settings, &[]).unwrap();
    assert!(!cert.certified);
    assert!((cert.violation.max - 1.0).abs() < 1e-12);
    assert_eq!(cert.violation.worst.as_deref(), Some("capacity[0]"));
}

#[test]
fn kkt_points_that_are_local_maxima_are_rejected() {
    let settings = CertificateSettings::default();
    // One player, min -x^2 on [-1, 1]: x = 0 is stationary but a maximum.
    let hill = NonConvex { two_players: false };
    let cert = certify_point(&hill, &[0.0], &settings, &[]).unwrap();
    assert!(cert.players[0].kkt_residual < 1e-12);
    assert!(!cert.certified);
    // The best response x = -1 is found to the solver's tolerance (1e-8 in
    // the natural residual; chord steps stop right below it), so J = -x^2 is
    // exact to about 2e-8.
    assert!((cert.players[0].improvement.unwrap() - 1.0).abs() < 1e-7);
    // The true equilibria x = +-1 are certified.
    assert!(
        certify_point(&hill, &[1.0], &settings, &[])
            .unwrap()
            .certified
    );
    assert!(
        certify_point(&hill, &[-1.0], &settings, &[])
            .unwrap()
            .certified
    );

    // Two players: the MCP solver stops at the KKT point (0, 0) ...
    let two = NonConvex { two_players: true };
    let mut solver = GameSolver::new(two.clone());
    let weights = SharedWeights::normalized(solver.structure().unwrap());
    let sol = solver.solve(&weights, Start::Primal(&[0.0, 0.0])).unwrap();
    assert!(sol.is_solved());
    assert_eq!(sol.x, vec![0.0, 0.0]);
    // ... which the certificate rejects for the first player only.
    let cert = certify_solution(&two, &sol, &settings, &[]).unwrap();
    assert!(!cert.certified);
    assert!(!cert.players[0].certified && cert.players[1].certified);
    assert!(cert.players[0].kkt_residual < 1e-12);

    // Without random starts, a caller-supplied start still finds the deviation.
    let few = CertificateSettings {
        random_starts: 0,
        ..settings.clone()
    };
    let cert = certify_solution(&two, &sol, &few, &[vec![0.5, 0.0]]).unwrap();
    assert!(!cert.players[0].certified);
    assert_eq!(cert.players[0].best_responses.len(), 3);
    assert_eq!(
        cert.players[0].best_responses[2].start,
        BestResponseStart::Extra(0)
    );
}

#[test]
fn certificates_serialize_and_check_their_inputs() {
    let game = ThreeCars::default();
    let settings = CertificateSettings::default();
    let cert = certify_point(&game, &three_cars_point(1.0), &settings, &[]).unwrap();
    let json = serde_json::to_value(&cert).unwrap();
    assert_eq!(json["certified"], true);
    assert_eq!(json["players"].as_array().unwrap().len(), 3);
    assert_eq!(json["players"][1]["name"], "car2");
    assert_eq!(
        json["players"][1]["best_responses"][0]["start"],
        "candidate"
    );

    assert!(matches!(
        certify_point(&game, &[1.0; 5], &settings, &[]),
        Err(GameError::LengthMismatch {
            expected: 6,
            found: 5,
            ..
        })
    ));
    assert!(matches!(
        certify_point(
            &game,
            &three_cars_point(1.0),
            &settings,
            &[vec![f64::NAN; 6]]
        ),
        Err(GameError::NonFiniteInput { .. })
    ));
    // A solution of another game does not fit.
    let mut harker = GameSolver::new(Harker);
    let w = SharedWeights::normalized(harker.structure().unwrap());
    let sol = harker.solve(&w, Start::Cold).unwrap();
    assert!(matches!(
        certify_solution(&game, &sol, &settings, &[]),
        Err(GameError::Structure(_))
    ));
}

#[test]
fn a_compiled_solver_certifies_as_the_free_function_does() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let s = solver.structure().unwrap().clone();
    let w = SharedWeights::per_player(&s, &[1.0, 1.0, 0.3]).unwrap();
    let eq = solver.solve(&w, Start::Cold).unwrap();
    let settings = CertificateSettings::default();
    let free = certify_solution(solver.game(), &eq, &settings, &[]).unwrap();
    let compiled = solver.certify(&eq, &settings, &[]).unwrap();
    assert!(compiled.certified);
    assert_eq!(compiled.max_improvement(), free.max_improvement());
    assert_eq!(compiled.max_kkt_residual(), free.max_kkt_residual());
    // After a parameter update the compiled structure has the new bounds.
    solver.update_params(|g| g.x0 = [0.0, 0.3, 0.9]).unwrap();
    let moved = solver.solve(&w, Start::Cold).unwrap();
    assert!(solver.certify(&moved, &settings, &[]).unwrap().certified);
}
