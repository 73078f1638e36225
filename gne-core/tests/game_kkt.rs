//! The KKT assembly against independent truth: finite differences of the
//! residual for the Jacobian, hand-written formulas for the residual, and
//! hand-counted layouts.

mod common;

use common::*;
use gne_core::game::{Game, GameError, KktRow, KktSystem, SharedWeights};
use gne_core::mcp::Mcp;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Dense Jacobian of the assembled sparse values.
fn dense_jacobian<M: Mcp>(mcp: &mut M, z: &[f64]) -> Vec<Vec<f64>> {
    let n = mcp.dim();
    let mut f = vec![0.0; n];
    let mut values = vec![f64::NAN; mcp.pattern().nnz()];
    mcp.residual_and_jacobian(z, &mut f, &mut values);
    let mut dense = vec![vec![0.0; n]; n];
    for (k, (r, c)) in mcp.pattern().entries().enumerate() {
        dense[r][c] = values[k];
    }
    dense
}

/// Central differences of `residual()` (first order only).
fn fd_jacobian<M: Mcp>(mcp: &mut M, z: &[f64]) -> Vec<Vec<f64>> {
    let n = mcp.dim();
    let h = 1e-6;
    let mut jac = vec![vec![0.0; n]; n];
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        let mut zp = z.to_vec();
        let mut zm = z.to_vec();
        zp[c] += h;
        zm[c] -= h;
        mcp.residual(&zp, &mut fp);
        mcp.residual(&zm, &mut fm);
        for r in 0..n {
            jac[r][c] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    jac
}

fn check_jacobian<M: Mcp>(mcp: &mut M, z: &[f64]) {
    let n = mcp.dim();
    let exact = dense_jacobian(mcp, z);
    let fd = fd_jacobian(mcp, z);
    // The residual of the Hessian pass equals that of the gradient pass.
    let (mut f1, mut f2) = (vec![0.0; n], vec![0.0; n]);
    let mut values = vec![0.0; mcp.pattern().nnz()];
    mcp.residual(z, &mut f1);
    mcp.residual_and_jacobian(z, &mut f2, &mut values);
    for r in 0..n {
        assert!(
            (f1[r] - f2[r]).abs() <= 1e-12 * (1.0 + f1[r].abs()),
            "row {r}: {} vs {}",
            f1[r],
            f2[r]
        );
        for c in 0..n {
            let tol = 1e-5 * (1.0 + exact[r][c].abs());
            assert!(
                (exact[r][c] - fd[r][c]).abs() <= tol,
                "J[{r}][{c}] = {} but finite differences give {}",
                exact[r][c],
                fd[r][c]
            );
            if mcp.pattern().position(r, c).is_none() {
                assert!(
                    fd[r][c].abs() < 1e-7,
                    "nonzero J[{r}][{c}] = {} outside the pattern",
                    fd[r][c]
                );
            }
        }
    }
}

fn random_z(rng: &mut ChaCha8Rng, kkt: &KktSystem<'_, Zoo>) -> Vec<f64> {
    let layout = kkt.layout();
    let mut z = vec![0.0; layout.dim()];
    for v in &mut z[layout.primal_range()] {
        *v = rng.random_range(-1.2..1.2);
    }
    for v in &mut z[layout.mu_range()] {
        *v = rng.random_range(-2.0..2.0);
    }
    for v in &mut z[layout.lambda_range().start..] {
        *v = rng.random_range(0.1..2.0);
    }
    z
}

fn zoo_weights(structure: &gne_core::game::GameStructure<ZooKey>) -> SharedWeights {
    assert_eq!(structure.num_shared(), 4);
    SharedWeights::from_rows(
        structure,
        &[
            vec![0.7, 1.3, 2.0, 0.4],
            vec![3.0, 0.25, 1.5, 0.9],
            vec![0.5, 2.5, 0.3, 1.7],
        ],
    )
    .unwrap()
}

#[test]
fn jacobian_matches_finite_differences_with_all_players_active() {
    let game = Zoo { p: 0.8 };
    let structure = game.structure().unwrap();
    let weights = zoo_weights(&structure);
    let mut kkt = KktSystem::full(&game, &structure, &weights).unwrap();
    // Hand count: 7 primal, mu = 2 + 1, lambda = 1 + 2, sigma = 2 + 1 + 1.
    assert_eq!(kkt.layout().dim(), 17);
    assert_eq!(kkt.layout().sigma_range(), 13..17);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..5 {
        let z = random_z(&mut rng, &kkt);
        check_jacobian(&mut kkt, &z);
    }
}

#[test]
fn jacobian_matches_finite_differences_with_a_subset_active() {
    let game = Zoo { p: -1.1 };
    let structure = game.structure().unwrap();
    let weights = zoo_weights(&structure);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let x_fixed: Vec<f64> = (0..7).map(|_| rng.random_range(-1.0..1.0)).collect();
    // Players 0 and 2 active, player 1 held fixed.
    let mut kkt = KktSystem::new(&game, &structure, &weights, &[2, 0], &x_fixed).unwrap();
    // 3 + 2 primal, mu = 2 + 1, lambda = 2 (player 2 only), sigma = 4.
    assert_eq!(kkt.layout().dim(), 14);
    assert_eq!(kkt.layout().active_players(), &[0, 2]);
    assert_eq!(kkt.layout().z_of_var(3), None);
    assert_eq!(kkt.layout().z_of_var(5), Some(3));
    for _ in 0..5 {
        let z = random_z(&mut rng, &kkt);
        check_jacobian(&mut kkt, &z);
    }
    // A single active player: the shared row touching only player 2 drops out.
    let mut br = KktSystem::new(&game, &structure, &weights, &[1], &x_fixed).unwrap();
    assert_eq!(br.layout().dim(), 2 + 1 + 3);
    assert_eq!(br.layout().sigma_shared_rows(), &[0, 1, 2]);
    for _ in 0..5 {
        let z = random_z(&mut rng, &br);
        check_jacobian(&mut br, &z);
    }
}

/// `F` of the three cars written out by hand from the paper's Lagrangians.
fn three_cars_f(z: &[f64], alpha: f64) -> Vec<f64> {
    let (x, mu, sigma) = (&z[0..6], &z[6..9], z[9]);
    let x0 = [0.0, 0.5, 0.75];
    vec![
        -1.0 + mu[0],
        x[1] - mu[0],
        -1.0 + mu[1] + sigma,
        x[3] - mu[1],
        mu[2] - alpha * sigma,
        x[5] - mu[2],
        x[0] - x0[0] - x[1],
        x[2] - x0[1] - x[3],
        x[4] - x0[2] - x[5],
        -(x[2] - x[4]),
    ]
}

#[test]
fn three_cars_residual_matches_hand_derivation() {
    let game = ThreeCars::default();
    let structure = game.structure().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for alpha in [0.01, 0.5, 1.0, 7.0, 100.0] {
        let weights = SharedWeights::per_player(&structure, &[1.0, 1.0, alpha]).unwrap();
        let mut kkt = KktSystem::full(&game, &structure, &weights).unwrap();
        assert_eq!(kkt.layout().dim(), 10);
        let mut f = vec![0.0; 10];
        for _ in 0..3 {
            let z: Vec<f64> = (0..10).map(|_| rng.random_range(-2.0..2.0)).collect();
            kkt.residual(&z, &mut f);
            let expected = three_cars_f(&z, alpha);
            for r in 0..10 {
                assert!((f[r] - expected[r]).abs() < 1e-14, "alpha {alpha}, row {r}");
            }
        }
        // The analytic equilibrium zeroes F (multipliers: mu_i = v_i).
        let (x, sigma) = three_cars_answer(alpha);
        let z: Vec<f64> = x.iter().copied().chain([x[1], x[3], x[5], sigma]).collect();
        assert!(kkt.natural_residual(&z) < 1e-14);
        let actual = kkt.actual_shared_multipliers(&z);
        assert!((actual[1][0] - sigma).abs() < 1e-15);
        assert!((actual[2][0] - alpha * sigma).abs() < 1e-15);
    }
}

#[test]
fn rows_are_described_by_player_and_element() {
    let game = ThreeCars::default();
    let structure = game.structure().unwrap();
    let kkt = KktSystem::full(&game, &structure, &SharedWeights::normalized(&structure)).unwrap();
    let layout = kkt.layout();
    assert_eq!(
        layout.row(&structure, 3),
        KktRow::Stationarity { player: 1, var: 3 }
    );
    assert_eq!(
        layout.row(&structure, 8),
        KktRow::Equality {
            player: 2,
            element: 5,
            output: 0
        }
    );
    assert_eq!(
        layout.row(&structure, 9),
        KktRow::Shared {
            element: 6,
            output: 0,
            shared_row: 0
        }
    );
    assert_eq!(layout.player_primal_range(2), Some(4..6));
    assert_eq!(layout.player_mu_range(1), 7..8);
    assert_eq!(layout.player_lambda_range(1), 9..9);
    let (lower, upper) = (kkt.lower(), kkt.upper());
    assert_eq!(lower[7], f64::NEG_INFINITY); // mu free
    assert_eq!((lower[9], upper[9]), (0.0, f64::INFINITY)); // sigma >= 0
}

#[test]
fn best_response_holds_the_others_fixed() {
    let game = ThreeCars::default();
    let structure = game.structure().unwrap();
    let x = [1.0, 1.0, 1.2, 0.7, 0.9, 0.15];
    let mut br = KktSystem::best_response(&game, &structure, 2, &x).unwrap();
    // Car 3: z = [x3, v3, mu3, sigma].
    assert_eq!(br.layout().dim(), 4);
    let z = [1.0, 0.3, 0.2, 0.5];
    let mut f = [0.0; 4];
    br.residual(&z, &mut f);
    let expected = [0.2 - 0.5, 0.3 - 0.2, 1.0 - 0.75 - 0.3, -(1.2 - 1.0)];
    for r in 0..4 {
        assert!(
            (f[r] - expected[r]).abs() < 1e-15,
            "row {r}: {} vs {}",
            f[r],
            expected[r]
        );
    }
    assert_eq!(br.full_primal(&z), vec![1.0, 1.0, 1.2, 0.7, 1.0, 0.3]);
    // Car 1 is not touched by the lane constraint: no sigma at all.
    let br1 = KktSystem::best_response(&game, &structure, 0, &x).unwrap();
    assert_eq!(br1.layout().sigma_range().len(), 0);
}

#[test]
fn player_costs_and_starts() {
    let game = ThreeCars::default();
    let structure = game.structure().unwrap();
    let mut kkt =
        KktSystem::full(&game, &structure, &SharedWeights::normalized(&structure)).unwrap();
    let x = [1.0, 1.0, 1.25, 0.75, 1.1, 0.35];
    let costs = kkt.player_costs(&x).unwrap();
    let expected = [
        -1.0 + 1.25 + 0.5,
        -1.25 + 1.0 + 0.75 * 0.75 / 2.0,
        -1.0 + 1.25 + 0.35 * 0.35 / 2.0,
    ];
    for p in 0..3 {
        assert!((costs[p] - expected[p]).abs() < 1e-15);
    }
    let harker = Harker;
    let hs = harker.structure().unwrap();
    let kkt = KktSystem::full(&harker, &hs, &SharedWeights::normalized(&hs)).unwrap();
    // Cold start: zero projected onto [0, 10]; from a primal point: clamped.
    assert_eq!(kkt.cold_start(), vec![0.0, 0.0, 0.0]);
    assert_eq!(
        kkt.start_from_primal(&[12.0, 3.0]).unwrap(),
        vec![10.0, 3.0, 0.0]
    );
    assert!(matches!(
        kkt.start_from_primal(&[f64::NAN, 1.0]),
        Err(GameError::NonFiniteInput { index: 0, .. })
    ));
}

#[test]
fn non_finite_elements_poison_the_residual() {
    let game = Zoo { p: f64::NAN };
    let structure = game.structure().unwrap();
    let mut kkt =
        KktSystem::full(&game, &structure, &SharedWeights::normalized(&structure)).unwrap();
    let z = vec![0.5; kkt.layout().dim()];
    let mut f = vec![0.0; z.len()];
    kkt.residual(&z, &mut f);
    assert!(f.iter().all(|v| v.is_nan()));
    assert_eq!(kkt.last_element_error(), Some(("a.cost", 0)));
    let err = kkt.player_costs(&[0.1; 7]).unwrap_err();
    assert_eq!(
        err,
        GameError::NonFiniteElement {
            label: "a.cost".into(),
            output: 0
        }
    );
}
