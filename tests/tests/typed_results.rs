//! Solutions read as the game's own types: the profile (variables by
//! player, name and stage) and the multipliers (by constraint statement),
//! against the three-car game's closed form and the racing game's layout.
//!
//! Three cars, `x0 = [0, 0.5, 0.75]`, `dt = 1`, car 3's weight `alpha`:
//! `sigma = 0.75 / (1 + alpha)`, and each car's dynamics multiplier is its
//! speed (`mu_i = v_i`: stationarity in `v_i` of `v_i^2 / 2 - mu_i v_i dt`
//! plus the shared term, which car 1 does not hold).

use gne_core::game::{GameSolver, KktRow, SharedWeights, Start};
use gne_examples::games::three_cars::ThreeCars;
use gne_tests::racing::Racing;

#[test]
fn three_cars_read_as_profiles_and_multipliers() {
    let game = ThreeCars {
        x0: [0.0, 0.5, 0.75],
        dt: 1.0,
    };
    let alpha = 0.25;
    let mut solver = GameSolver::new(game);
    let w = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 1.0, alpha]).unwrap();
    let sol = solver.solve(&w, Start::Cold).unwrap();
    assert!(sol.is_solved());
    let g = solver.game();
    let p = sol.profile(g).unwrap();
    let m = sol.multipliers(g).unwrap();
    let sigma = 0.75 / (1.0 + alpha);
    assert!((p.car2.x - (1.5 - sigma)).abs() < 1e-8);
    assert!((p.car3.x - (0.75 + alpha * sigma)).abs() < 1e-8);
    assert!((m.shared.shared_0[0] - sigma).abs() < 1e-8);
    for (mu, v) in [
        (&m.car1.subject_to_0, p.car1.v),
        (&m.car2.subject_to_0, p.car2.v),
        (&m.car3.subject_to_0, p.car3.v),
    ] {
        assert_eq!(mu.len(), 1);
        assert!((mu[0] - v).abs() < 1e-8, "mu {} v {v}", mu[0]);
    }
    // The profile writes back to the same primal vector.
    assert_eq!(g.primal(&p).unwrap(), sol.x);
}

#[test]
fn racing_multipliers_are_one_entry_per_stage_in_the_kkt_rows() {
    let n = 4;
    let game = Racing::example(n);
    let mut solver = GameSolver::new(game);
    let s = solver.structure().unwrap().clone();
    let w = SharedWeights::per_player(&s, &[1.0, 0.5]).unwrap();
    let sol = solver.solve(&w, Start::Cold).unwrap();
    assert!(sol.is_solved());
    let m = sol.multipliers(solver.game()).unwrap();
    let p = sol.profile(solver.game()).unwrap();
    assert_eq!(p.car[1].u.len(), n);
    assert_eq!(p.car[1].x.len(), n + 1);
    // Each KKT multiplier row, found through the layout, is where the
    // typed view says: dynamics stage k of car i, collision at stage k.
    let layout = sol.layout();
    let mut seen = 0;
    for r in layout.mu_range().start..layout.dim() {
        let value = sol.z()[r];
        match layout.row(&s, r) {
            KktRow::Equality {
                player,
                element,
                output,
            } => {
                let k = stage_of(&s.elements[element].label);
                assert_eq!(m.car[player].subject_to_0[k][output], value);
                seen += 1;
            }
            KktRow::Shared {
                element, output, ..
            } => {
                assert_eq!(output, 0);
                let k = stage_of(&s.elements[element].label);
                assert_eq!(m.shared.shared_0[k - 1], value);
                seen += 1;
            }
            other => panic!("unexpected row {other:?}"),
        }
    }
    assert_eq!(seen, 2 * 6 * n + n);
    // A solution of another shape is refused.
    let mut other = GameSolver::new(Racing::example(n + 1));
    let w5 = SharedWeights::normalized(other.structure().unwrap());
    let sol5 = other.solve(&w5, Start::Cold).unwrap();
    assert!(solver.game().multipliers(&sol5).is_err());
}

/// The `k` of a label such as `car[0].subject_to[0][k=3]`.
fn stage_of(label: &str) -> usize {
    let at = label.rfind("k=").expect("a staged element") + 2;
    label[at..].trim_end_matches(']').parse().unwrap()
}
