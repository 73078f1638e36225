//! Continuation over shared weights and runtime parameters follows known
//! branches of equilibria.

mod common;

use common::*;
use gne_core::game::{
    CertificateSettings, Game, GameSolver, GameSolverSettings, SharedWeights, Start, SweepPass,
    SweepSettings, continuation, multi_start, sweep,
};
use gne_core::solver::StepKind;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| (lo.ln() + (hi.ln() - lo.ln()) * k as f64 / (n - 1) as f64).exp())
        .collect()
}

#[test]
fn three_cars_sweep_follows_the_closed_form_both_ways() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let structure = solver.structure().unwrap().clone();
    let alphas = log_grid(1e-2, 1e2, 9);
    let weights: Vec<SharedWeights> = alphas
        .iter()
        .map(|&a| SharedWeights::per_player(&structure, &[1.0, 1.0, a]).unwrap())
        .collect();
    let settings = SweepSettings {
        cold_starts: true,
        ..Default::default()
    };
    let result = sweep(&mut solver, &weights, Start::Cold, &settings).unwrap();
    assert_eq!(result.points.len(), 3 * alphas.len());
    for point in &result.points {
        let (x, sigma) = three_cars_answer(alphas[point.index]);
        assert!(point.is_certified(), "alpha {}", alphas[point.index]);
        assert!(
            (point.solution.x[2] - x[2]).abs() < 1e-7
                && (point.solution.sigma[0] - sigma).abs() < 1e-7
        );
        assert_eq!(point.solution.weights, weights[point.index]);
    }
    // Warm starts come from the neighbour in each direction.
    let forward: Vec<_> = result.pass(SweepPass::Forward).collect();
    assert_eq!(forward[0].warm_start_from, None);
    assert!(
        forward
            .iter()
            .skip(1)
            .all(|p| p.warm_start_from == Some(p.index - 1))
    );
    let backward: Vec<_> = result.pass(SweepPass::Backward).collect();
    assert_eq!(backward[0].index, alphas.len() - 1);
    assert_eq!(backward[0].warm_start_from, Some(alphas.len() - 1));
    assert!(
        backward
            .iter()
            .skip(1)
            .all(|p| p.warm_start_from == Some(p.index + 1))
    );
    assert!(
        result
            .pass(SweepPass::Cold)
            .all(|p| p.warm_start_from.is_none())
    );
    assert_eq!(result.at(4).count(), 3);
    assert_eq!(solver.rebuilds(), 1);
    let json = serde_json::to_value(&result).unwrap();
    assert_eq!(json["points"][0]["pass"], "forward");
}

#[test]
fn harker_continuation_stays_on_the_segment() {
    let game = Harker;
    let structure = game.structure().unwrap();
    let alphas = log_grid(3.0, 50.0, 8);
    let weights: Vec<SharedWeights> = alphas
        .iter()
        .map(|&a| SharedWeights::per_player(&structure, &[1.0, a]).unwrap())
        .collect();
    // Start exactly on the segment at alpha = 3: t = 9.8, sigma = 2t/3 - 6.
    let t0 = harker_segment_t(3.0);
    assert!((t0 - 9.8).abs() < 1e-12);
    let z0 = [t0, 15.0 - t0, 2.0 * t0 / 3.0 - 6.0];
    let mut solver = GameSolver::new(Harker);
    let settings = SweepSettings {
        both_directions: true,
        ..Default::default()
    };
    solver.settings_mut().solver.record_log = true;
    let result = sweep(&mut solver, &weights, Start::Full(&z0), &settings).unwrap();
    // Continuation stays on its branch: no active-set steps in the passes,
    // and the solver's own setting is back afterwards.
    assert!(result.points.iter().all(|p| {
        p.solution
            .report
            .log
            .iter()
            .all(|r| r.step != StepKind::ActiveSet)
    }));
    assert_eq!(
        solver.settings().full_start_active_set_steps,
        GameSolverSettings::default().full_start_active_set_steps
    );
    // (Which is not vacuous: asked to keep them, the passes take some.)
    let keep = SweepSettings {
        active_set_steps: true,
        ..settings.clone()
    };
    let kept = sweep(&mut solver, &weights, Start::Full(&z0), &keep).unwrap();
    assert!(kept.points.iter().any(|p| {
        p.solution
            .report
            .log
            .iter()
            .any(|r| r.step == StepKind::ActiveSet)
    }));
    for point in result
        .pass(SweepPass::Forward)
        .chain(result.pass(SweepPass::Backward))
    {
        let t = harker_segment_t(alphas[point.index]);
        assert!(point.is_certified());
        assert!(
            (point.solution.x[0] - t).abs() < 1e-6
                && (point.solution.x[1] - (15.0 - t)).abs() < 1e-6,
            "alpha {}: {:?} vs t = {t}",
            alphas[point.index],
            point.solution.x
        );
    }
}

#[test]
fn continuation_follows_a_runtime_parameter_both_ways() {
    // Car 3's start x3(0) from 0.75 to 1.6: the lane constraint binds while
    // x2(0) + dt > x3(0), with sigma = (x2(0) + 1 - x3(0)) / (1 + alpha),
    // and is slack (sigma = 0) beyond.
    let mut solver = GameSolver::new(ThreeCars::default());
    let s = solver.structure().unwrap().clone();
    let alpha = 0.5;
    let weights = SharedWeights::per_player(&s, &[1.0, 1.0, alpha]).unwrap();
    let starts = [0.75, 1.0, 1.25, 1.6];
    let result = continuation(
        &mut solver,
        &starts,
        &weights,
        |g, &x3| g.x0[2] = x3,
        Start::Cold,
        &SweepSettings::default(),
    )
    .unwrap();
    assert_eq!(result.points.len(), 8);
    for p in &result.points {
        let sigma = ((0.5 + 1.0 - starts[p.index]) / (1.0 + alpha)).max(0.0);
        assert!(p.is_certified(), "{:?} {}", p.pass, p.index);
        assert!(
            (p.solution.sigma[0] - sigma).abs() < 1e-7,
            "{} {}",
            p.index,
            p.solution.sigma[0]
        );
    }
    // Each point after the first of a pass starts from its neighbour.
    let forward: Vec<_> = result
        .pass(SweepPass::Forward)
        .map(|p| p.warm_start_from)
        .collect();
    assert_eq!(forward, [None, Some(0), Some(1), Some(2)]);
    let backward: Vec<_> = result
        .pass(SweepPass::Backward)
        .map(|p| p.warm_start_from)
        .collect();
    assert_eq!(backward, [Some(3), Some(3), Some(2), Some(1)]);
    // The parameter stays at the last value the sweep set, and one compile
    // served every point.
    assert_eq!(solver.game().x0[2], 0.75);
    assert_eq!(solver.rebuilds(), 1);
}

#[test]
fn multi_start_keeps_each_distinct_equilibrium_once() {
    // Harker's game at alpha = 20 has three solutions (Harker 1991): (5, 9),
    // (10, 5) and (t, 15 - t) on the segment, t = 9.0795.
    let mut solver = GameSolver::new(Harker);
    let s = solver.structure().unwrap().clone();
    let weights = SharedWeights::per_player(&s, &[1.0, 20.0]).unwrap();
    let starts = [[5.5, 8.5], [9.9, 5.1], [4.0, 9.5], [9.1, 5.9], [9.95, 5.05]];
    let starts: Vec<Start<'_>> = starts.iter().map(|x| Start::Primal(x)).collect();
    let found = multi_start(
        &mut solver,
        &weights,
        &starts,
        Some(&CertificateSettings::default()),
    )
    .unwrap();
    let t = 9.0795;
    let want = [(5.0, 9.0), (10.0, 5.0), (t, 15.0 - t)];
    assert_eq!(
        found.len(),
        3,
        "{:?}",
        found.iter().map(|f| &f.solution.x).collect::<Vec<_>>()
    );
    for (f, (x1, x2)) in found.iter().zip(want) {
        assert!((f.solution.x[0] - x1).abs() < 1e-3 && (f.solution.x[1] - x2).abs() < 1e-3);
        assert!(f.certificate.as_ref().is_some_and(|c| c.certified));
    }
    assert_eq!(found[0].starts, [0, 2]);
    assert_eq!(found[1].starts, [1, 4]);
    assert_eq!(found[2].starts, [3]);
}
