//! A game compiled once: `game!`'s shape (the parameters its indices and
//! ranges read) and bounds (its bound statements alone) against what the
//! full structure says, and a `GameSolver` that keeps its compilation
//! across parameter updates and refuses a new shape.

use gne_core::game::{Game, GameError, GameSolver, KktRow, SharedTail, SharedWeights, Start};
use gne_tests::features::Features;
use gne_tests::racing::{Racing, RacingKey};

fn features() -> Features {
    Features {
        n: 3,
        m: 1,
        lim: [2.0, 0.5, 1.5],
        target: 0.3,
        offset: 0,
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
    assert_eq!(
        Racing::example(10).shape().unwrap().to_string(),
        "horizon = 10"
    );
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
    let mut c = Racing::example(6);
    c.init[1][2] = 3.0;
    c.v_max = [2.0, 2.5];
    assert!(
        Racing::example(6)
            .structure()
            .unwrap()
            .same_sparsity(&c.structure().unwrap())
    );
    assert!(
        !Racing::example(6)
            .structure()
            .unwrap()
            .same_sparsity(&Racing::example(7).structure().unwrap())
    );
}

#[test]
fn generated_bounds_are_the_structures_bounds() {
    let mut g = features();
    assert_bounds_match(&g);
    g.lim = [0.1, 4.0, 0.0];
    assert_bounds_match(&g);
    let mut r = Racing::example(5);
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
    let mut solver = GameSolver::new(Racing::example(6));
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 0.5]).unwrap();
    let first = solver.solve(&weights, Start::Cold).unwrap();
    assert!(first.is_solved());
    let mut moved = Racing::example(6);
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
    let mut solver = GameSolver::new(Racing::example(4));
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

/// The KKT row of each multiplier: `(element, output) -> row`.
fn multiplier_rows<K>(
    s: &gne_core::game::GameStructure<K>,
    layout: &gne_core::game::KktLayout,
) -> std::collections::HashMap<(usize, usize), usize> {
    (layout.mu_range().start..layout.dim())
        .map(|r| {
            let (e, c) = match layout.row(s, r) {
                KktRow::Equality {
                    element, output, ..
                }
                | KktRow::Inequality {
                    element, output, ..
                }
                | KktRow::Shared {
                    element, output, ..
                } => (element, output),
                KktRow::Stationarity { .. } => unreachable!("after the primal rows"),
            };
            ((e, c), r)
        })
        .collect()
}

/// The element with `key`, if the structure has it.
fn element_of<K: PartialEq>(s: &gne_core::game::GameStructure<K>, key: &K) -> Option<usize> {
    s.elements.iter().position(|e| &e.key == key)
}

#[test]
fn a_shifted_start_moves_every_stage_and_multiplier_one_stage_on() {
    let n = 5;
    let mut solver = GameSolver::new(Racing::example(n));
    let s = solver.structure().unwrap().clone();
    let w = SharedWeights::per_player(&s, &[1.0, 0.5]).unwrap();
    let first = solver.solve(&w, Start::Cold).unwrap();
    assert!(first.is_solved());
    let z = solver.shifted_start(&first).unwrap();
    let (old, layout) = (first.z(), first.layout());
    // Every stage of every block takes the next stage's value; the last
    // stage repeats.
    for b in &s.blocks {
        for k in b.stages.clone() {
            for j in 0..b.dim {
                let v = b.index(k, j).unwrap();
                let from = b.index(k + 1, j).unwrap_or(v);
                assert_eq!(
                    z[layout.z_of_var(v).unwrap()],
                    old[layout.z_of_var(from).unwrap()],
                    "{}",
                    s.describe_var(v)
                );
            }
        }
    }
    // Multipliers: the dynamics of stage k take those of stage k + 1, the
    // collision constraint at k those at k + 1, found by key here.
    let row_of = multiplier_rows(&s, layout);
    let mut checked = 0;
    for (e, el) in s.elements.iter().enumerate() {
        let next = match el.key {
            RacingKey::CarSubjectTo0 { i, k } if k + 1 < n => {
                element_of(&s, &RacingKey::CarSubjectTo0 { i, k: k + 1 })
            }
            RacingKey::Shared0 { k } if k < n => element_of(&s, &RacingKey::Shared0 { k: k + 1 }),
            _ => Some(e),
        };
        let next = next.expect("the next stage's element exists");
        for c in 0..el.outputs {
            if let Some(&r) = row_of.get(&(e, c)) {
                assert_eq!(z[r], old[row_of[&(next, c)]], "{}", el.label);
                checked += 1;
            }
        }
    }
    assert_eq!(
        checked,
        2 * 6 * n + n,
        "every dynamics and collision multiplier"
    );
    // From the shifted start, with the initial state where the plan said
    // the cars would be, the solve is short.
    let x1 = |car: usize| {
        let b = first.block(&format!("car[{car}]"), "x").unwrap();
        let s = b.stage(1).unwrap();
        std::array::from_fn(|j| s[j])
    };
    solver.update_params(|g| g.init = [x1(0), x1(1)]).unwrap();
    let warm = solver.solve(&w, Start::Shifted(&first)).unwrap();
    assert!(warm.is_solved());
    assert!(
        warm.report.iterations <= 6,
        "{} iterations",
        warm.report.iterations
    );
}

/// `SharedTail::KeepTerminal` changes exactly one thing: the shared
/// constraint's stage before the last keeps its own multiplier instead of
/// taking the last stage's; everything else is the plain shift.
#[test]
fn keeping_the_shared_terminal_changes_only_the_stage_before_the_last() {
    let n = 5;
    let mut solver = GameSolver::new(Racing::example(n));
    let s = solver.structure().unwrap().clone();
    let w = SharedWeights::per_player(&s, &[1.0, 0.5]).unwrap();
    let mut first = solver.solve(&w, Start::Cold).unwrap();
    assert!(first.is_solved());
    // Distinct multipliers everywhere, so that every move shows.
    for (r, z) in first.report.z.iter_mut().enumerate() {
        *z = 1.0 + r as f64;
    }
    let plain = solver.shifted_start(&first).unwrap();
    let kept = solver
        .shifted_start_with(&first, SharedTail::KeepTerminal)
        .unwrap();
    let (old, layout) = (first.z(), first.layout());
    let mut changed = Vec::new();
    for r in 0..layout.dim() {
        if plain[r] == kept[r] {
            continue;
        }
        let KktRow::Shared { element, .. } = layout.row(&s, r) else {
            panic!("row {r} ({:?}) differs", layout.row(&s, r));
        };
        changed.push(s.elements[element].key);
        assert_eq!(kept[r], old[r], "keeps its own value");
    }
    // The collision constraint binds at stages 1..=n; stage n - 1 keeps its
    // own multiplier.
    assert_eq!(changed, vec![RacingKey::Shared0 { k: n - 1 }]);
    let row = |k: usize| {
        let e = element_of(&s, &RacingKey::Shared0 { k }).unwrap();
        (layout.sigma_range())
            .find(|&r| matches!(layout.row(&s, r), KktRow::Shared { element, .. } if element == e))
            .unwrap()
    };
    assert_eq!(kept[row(n)], old[row(n)], "the last stage repeats");
    assert_eq!(plain[row(n - 1)], old[row(n)], "the plain shift moves it");
}

/// A start for a longer horizon takes every stage's values from the same
/// stage of the shorter solution, and the stages past its end from its
/// last stage: variables by block and component, multipliers by element
/// key (the dynamics of stage k, the collision constraint at stage k).
#[test]
fn an_extended_start_keeps_every_stage_and_repeats_the_last() {
    let (short_n, long_n) = (3, 6);
    let mut short = GameSolver::new(Racing::example(short_n));
    let ss = short.structure().unwrap().clone();
    let w = SharedWeights::per_player(&ss, &[1.0, 0.5]).unwrap();
    let mut first = short.solve(&w, Start::Cold).unwrap();
    assert!(first.is_solved());
    // Distinct values everywhere, so that every move shows.
    for (r, z) in first.report.z.iter_mut().enumerate() {
        *z = 1.0 + r as f64;
    }
    let mut long = GameSolver::new(Racing::example(long_n));
    let ls = long.structure().unwrap().clone();
    let z = long.extended_start(&ss, &first).unwrap();
    let long_layout = gne_core::game::KktLayout::new(&ls, &[0, 1]).unwrap();
    assert_eq!(z.len(), long_layout.dim());
    let (old, layout) = (first.z(), first.layout());
    for (b, block) in ls.blocks.iter().enumerate() {
        let from = &ss.blocks[b];
        for k in block.stages.clone() {
            let ks = k.min(from.stages.end - 1);
            for j in 0..block.dim {
                let v = block.index(k, j).unwrap();
                let vs = from.index(ks, j).unwrap();
                assert_eq!(
                    z[long_layout.z_of_var(v).unwrap()],
                    old[layout.z_of_var(vs).unwrap()],
                    "{}",
                    ls.describe_var(v)
                );
            }
        }
    }
    let rows = |s: &gne_core::game::GameStructure<RacingKey>, l: &gne_core::game::KktLayout| {
        let by_key = multiplier_rows(s, l).into_iter();
        by_key
            .map(|((e, c), r)| ((s.elements[e].key, c), r))
            .collect::<std::collections::HashMap<_, _>>()
    };
    let (short_rows, long_rows) = (rows(&ss, layout), rows(&ls, &long_layout));
    let mut checked = 0;
    for (&(key, c), &r) in &long_rows {
        let from = match key {
            RacingKey::CarSubjectTo0 { i, k } => RacingKey::CarSubjectTo0 {
                i,
                k: k.min(short_n - 1),
            },
            RacingKey::Shared0 { k } => RacingKey::Shared0 { k: k.min(short_n) },
            other => panic!("{other:?} has no multipliers"),
        };
        assert_eq!(z[r], old[short_rows[&(from, c)]], "{key:?}");
        checked += 1;
    }
    assert_eq!(
        checked,
        2 * 6 * long_n + long_n,
        "every dynamics and collision multiplier"
    );
    // A structure that is not the solution's is refused.
    assert!(long.extended_start(&ls, &first).is_err());
    // The map built once gives the same start, and refuses a solution of
    // another game (here the longer game's own).
    let extension = long.horizon_extension(&ss).unwrap();
    assert_eq!(extension.apply(&first).unwrap(), z);
    let w_long = SharedWeights::per_player(&ls, &[1.0, 0.5]).unwrap();
    let own = long.solve(&w_long, Start::Cold).unwrap();
    assert!(extension.apply(&own).is_err());
}
