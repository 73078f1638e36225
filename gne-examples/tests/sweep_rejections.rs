//! The straight's second branch at large alpha: KKT points that the
//! certificate rejects only from other starts (local, not global,
//! equilibria), checked by certifying them again from the candidate alone.

use gne_core::game::{BestResponseStart, CertificateSettings, GameSolver, SharedWeights, Start};
use gne_examples::plot::{Verdict, sweep_cost_figure};
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::lane_rollout;
use gne_examples::racing::sweep::{
    PlannedTrajectories, Rejection, SweepConfig, SweepTrack, branch_label,
    qualitative_initial_states, run_sweep,
};

#[test]
fn the_straights_right_branch_at_large_alpha_is_a_local_equilibrium_only() {
    let config = SweepConfig {
        alpha_min: 7.0,
        alpha_max: 10.0,
        count: 2,
        ..SweepConfig::paper(SweepTrack::Straight)
    };
    let report = run_sweep(&config).unwrap();
    let right: Vec<_> = report
        .points
        .iter()
        .filter(|p| p.branch == "car2_right" && p.status.as_str() == "solved")
        .collect();
    assert!(!right.is_empty(), "the sweep finds the right branch");
    for p in &right {
        assert!(!p.certified);
        assert_eq!(p.rejection, Some(Rejection::LocalOnly), "alpha {}", p.alpha);
    }
    // The cost figure draws them (once per alpha: several starts land on
    // the branch) as rejected local equilibria, at one of their costs.
    let figure = sweep_cost_figure(&report);
    let branch = report.branches().iter().position(|b| b == "car2_right");
    for p in &right {
        let drawn: Vec<_> = figure
            .points
            .iter()
            .filter(|q| q.alpha == p.alpha && Some(q.branch) == branch)
            .collect();
        assert_eq!(drawn.len(), 1, "alpha {}", p.alpha);
        assert_eq!(drawn[0].verdict, Verdict::LocalOnly);
        assert!(
            right
                .iter()
                .any(|r| r.alpha == p.alpha && r.cost == drawn[0].costs)
        );
    }
    // Independently: from the candidate alone (no random, cold or extra
    // starts) no car improves, so the rejection needs another start.
    let only_candidate = CertificateSettings {
        random_starts: 0,
        ..CertificateSettings::default()
    };
    let alpha = right.iter().map(|p| p.alpha).fold(0.0, f64::max);
    let track = config.track.track();
    let init = qualitative_initial_states(&track);
    let mut solver = GameSolver::new(RacingGame::new(track, init, config.v_max, config.horizon));
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, alpha]).unwrap();
    // A direct solve from one of the sweep's lane-keeping seeds lands on
    // the same branch (checked by its label).
    let offset = 0.6 * solver.game().half_width;
    let seed = lane_rollout(solver.game(), [-offset, offset]).unwrap();
    let eq = solver.solve(&weights, Start::Primal(&seed)).unwrap();
    assert!(eq.is_solved());
    let traj = PlannedTrajectories::of(solver.game(), &eq).unwrap();
    assert_eq!(branch_label(config.track, &traj), "car2_right");
    let cert = solver.certify(&eq, &only_candidate, &[]).unwrap();
    for c in &cert.players {
        let from_candidate = c
            .best_responses
            .iter()
            .find(|a| a.start == BestResponseStart::Candidate)
            .unwrap();
        let allowed = 1e-6 * (1.0 + c.cost.abs());
        assert!(
            from_candidate.cost.is_some_and(|j| j >= c.cost - allowed),
            "car {}: the descent from the candidate improves: {from_candidate:?}",
            c.player + 1
        );
    }
    assert_ne!(Rejection::of(&cert), Some(Rejection::NotLocal));
}
