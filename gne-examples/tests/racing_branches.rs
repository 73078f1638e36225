//! On the curve the racing game has two families of equilibria — who takes
//! the inside — and both are found and certified (paper figure 3).

use gne_core::game::{
    CertificateSettings, Game, GameSolver, SharedWeights, Start, certify_solution,
};
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::{lane_rollout, zero_input_rollout};
use gne_examples::racing::sweep::{
    PlannedTrajectories, SweepTrack, branch_label, qualitative_initial_states,
};
use gne_examples::track::Track;

#[test]
fn both_curve_families_are_found_and_certified() {
    let track = Track::curve();
    let init = qualitative_initial_states(&track);
    let game = RacingGame::new(track, init, [3.0, 3.0], 10);
    let structure = game.structure().unwrap();
    let offset = 0.6 * game.half_width;
    let seeds = [
        lane_rollout(&game, [-offset, offset]).unwrap(),
        lane_rollout(&game, [offset, -offset]).unwrap(),
    ];
    let rollout = zero_input_rollout(&game).unwrap();
    let mut solver = GameSolver::new(game);
    let mut labels = Vec::new();
    // Which start leads where depends on the Newton path; over two alphas
    // and two starts both families must show up.
    for (alpha, seed) in [1.0, 20.0]
        .into_iter()
        .flat_map(|a| seeds.iter().map(move |s| (a, s)))
    {
        let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
        let s = solver.solve(&weights, Start::Primal(seed)).unwrap();
        if !s.is_solved() {
            continue;
        }
        let cert = certify_solution(
            solver.game(),
            &s,
            &CertificateSettings::default(),
            std::slice::from_ref(&rollout),
        )
        .unwrap();
        if cert.certified {
            labels.push((
                branch_label(
                    SweepTrack::Curve,
                    &PlannedTrajectories::of(solver.game(), &s).unwrap(),
                ),
                s.costs.clone(),
            ));
        }
    }
    let inside = |name: &str| labels.iter().any(|(l, _)| l == name);
    assert!(inside("car2_inside") && inside("car1_inside"), "{labels:?}");
    // In the family where car 2 dives inside it passes: its cost (progress
    // relative to car 1, negated) is the lower of the two families'.
    let cost2 = |name: &str| {
        labels
            .iter()
            .find(|(l, _)| l == name)
            .map(|(_, c)| c[1])
            .unwrap()
    };
    assert!(cost2("car2_inside") < cost2("car1_inside"), "{labels:?}");
}
