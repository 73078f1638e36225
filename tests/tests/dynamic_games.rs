//! Dynamic games: indexed players, staged variables over a runtime horizon
//! (two horizons, one compiled game), the initial state fixed by its
//! bounds, user-written generic dynamics with `sin`, `cos`, `atan`, `sqrt`,
//! shared constraints over player pairs, and parameter errors.

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{ElementKind, Game, GameError};
use gne_tests::check::{Points, check_element_derivatives, local};
use gne_tests::racing::{Racing, RacingKey, rk4_step};
use gne_tests::unicycles::{Unicycles, UnicyclesKey};

fn unicycles(horizon: usize) -> Unicycles {
    Unicycles {
        horizon,
        dt: 0.2,
        start: [[0.0, 0.0, 0.1], [1.0, 0.0, 1.2], [0.0, 1.0, -0.4]],
        goal: [[2.0, 2.0], [-1.0, 1.0], [1.0, -2.0]],
        effort: 0.1,
        max_speed: 1.5,
        clearance: 0.3,
    }
}

#[test]
fn one_compiled_game_takes_any_horizon() {
    for n in [4usize, 7] {
        let game = unicycles(n);
        let s = game.structure().unwrap();
        s.validate().unwrap();
        let per_player = 3 * (n + 1) + 2 * n;
        assert_eq!(s.num_vars(), 3 * per_player, "horizon {n}");
        for i in 0..3 {
            let name = format!("car[{i}]");
            assert_eq!(s.players[i].name, name);
            assert_eq!(s.players[i].vars, i * per_player..(i + 1) * per_player);
            let p = s.block(&name, "p").unwrap();
            assert_eq!(
                (p.offset, p.dim, p.stages.clone()),
                (i * per_player, 3, 0..n + 1)
            );
            let w = s.block(&name, "w").unwrap();
            assert_eq!(
                (w.offset, w.dim, w.stages.clone()),
                (i * per_player + 3 * (n + 1), 2, 0..n)
            );
            // The initial state is a primal variable fixed by its bounds.
            for j in 0..3 {
                let v = p.index(0, j).unwrap();
                assert_eq!(
                    (s.lower[v], s.upper[v]),
                    (game.start[i][j], game.start[i][j])
                );
            }
            // Later states are free; speeds bounded, steering free.
            for k in 0..n {
                let v = p.index(k + 1, 0).unwrap();
                assert_eq!((s.lower[v], s.upper[v]), (f64::NEG_INFINITY, f64::INFINITY));
                let (a, b) = (w.index(k, 0).unwrap(), w.index(k, 1).unwrap());
                assert_eq!((s.lower[a], s.upper[a]), (0.0, 1.5));
                assert_eq!((s.lower[b], s.upper[b]), (f64::NEG_INFINITY, f64::INFINITY));
            }
        }
        let count =
            |f: &dyn Fn(&ElementKind) -> bool| s.elements.iter().filter(|e| f(&e.kind)).count();
        assert_eq!(count(&|k| matches!(k, ElementKind::Cost { .. })), 3 * 2 * n);
        assert_eq!(count(&|k| matches!(k, ElementKind::Equality { .. })), 3 * n);
        assert_eq!(count(&|k| *k == ElementKind::Shared), 3 * n);
        for e in &s.elements {
            let (k, m) = match e.key {
                UnicyclesKey::CarMinimize0 { .. } => (2, 1),
                UnicyclesKey::CarMinimize1 { .. } => (2, 1),
                UnicyclesKey::CarSubjectTo0 { .. } => (8, 3),
                UnicyclesKey::Shared0 { .. } => (4, 1),
            };
            assert_eq!((e.vars.len(), e.outputs), (k, m), "{}", e.label);
        }
    }
}

#[test]
fn dynamics_and_shared_elements_read_the_right_variables() {
    let n = 5;
    let game = unicycles(n);
    let s = game.structure().unwrap();
    let block = |i: usize, name: &str| s.block(&format!("car[{i}]"), name).unwrap().clone();
    for e in &s.elements {
        match e.key {
            UnicyclesKey::CarSubjectTo0 { i, k } => {
                let (p, w) = (block(i, "p"), block(i, "w"));
                // `p[k + 1]` enters linearly, so it comes last: [p_k, w_k | p_{k+1}].
                let mut vars: Vec<usize> = (0..3).map(|j| p.index(k, j).unwrap()).collect();
                vars.extend((0..2).map(|j| w.index(k, j).unwrap()));
                vars.extend((0..3).map(|j| p.index(k + 1, j).unwrap()));
                assert_eq!(e.vars, vars, "{}", e.label);
                assert_eq!(e.kind, ElementKind::Equality { player: i });
                assert_eq!(e.label, format!("car[{i}].subject_to[0][k={k}]"));
            }
            UnicyclesKey::Shared0 { a, b, k } => {
                assert!(a < b && b < 3 && (1..=n).contains(&k), "{}", e.label);
                let (pa, pb) = (block(a, "p"), block(b, "p"));
                let vars = vec![
                    pa.index(k, 0).unwrap(),
                    pa.index(k, 1).unwrap(),
                    pb.index(k, 0).unwrap(),
                    pb.index(k, 1).unwrap(),
                ];
                assert_eq!(e.vars, vars, "{}", e.label);
                assert_eq!(e.label, format!("shared[0][a={a}, b={b}, k={k}]"));
            }
            _ => {}
        }
    }
    // Every pair appears once per stage.
    let mut pairs: Vec<(usize, usize)> = s
        .elements
        .iter()
        .filter_map(|e| match e.key {
            UnicyclesKey::Shared0 { a, b, k: 1 } => Some((a, b)),
            _ => None,
        })
        .collect();
    pairs.sort();
    assert_eq!(pairs, [(0, 1), (0, 2), (1, 2)]);
}

/// The dynamics element is `p_{k+1} - step(p_k, w_k)`, the cost terms the
/// smoothed distance and the effort, the shared element
/// `clearance - |p_a - p_b|`; all computed here by hand in `f64`.
#[test]
fn element_values_match_hand_computed_dynamics_and_costs() {
    let game = unicycles(3);
    let s = game.structure().unwrap();
    let mut pts = Points::new(5);
    let x = pts.vec(s.num_vars(), -1.0, 1.0);
    let mut out = ElementOutput::new(8, 3);
    for e in &s.elements {
        let v = local(&x, &e.vars);
        game.eval_element(&e.key, &v, DerivativeOrder::Value, &mut out)
            .unwrap();
        let expected: Vec<f64> = match e.key {
            UnicyclesKey::CarSubjectTo0 { .. } => {
                let (p, w, next) = (&v[0..3], &v[3..5], &v[5..8]);
                vec![
                    next[0] - (p[0] + w[0] * p[2].cos() * game.dt),
                    next[1] - (p[1] + w[0] * p[2].sin() * game.dt),
                    next[2] - (p[2] + w[1].atan() * game.dt),
                ]
            }
            UnicyclesKey::CarMinimize0 { i, .. } => {
                let (dx, dy) = (v[0] - game.goal[i][0], v[1] - game.goal[i][1]);
                vec![(dx * dx + dy * dy + 1e-3).sqrt()]
            }
            UnicyclesKey::CarMinimize1 { .. } => vec![game.effort * (v[0] * v[0] + v[1] * v[1])],
            UnicyclesKey::Shared0 { .. } => {
                let (dx, dy) = (v[0] - v[2], v[1] - v[3]);
                vec![game.clearance - (dx * dx + dy * dy).sqrt()]
            }
        };
        for (c, want) in expected.iter().enumerate() {
            assert!(
                (out.value(c) - want).abs() < 1e-14,
                "{} output {c}: {} vs {want}",
                e.label,
                out.value(c)
            );
        }
    }
}

#[test]
fn unicycle_derivatives_agree_with_finite_differences() {
    let mut pts = Points::new(17);
    for n in [2usize, 3] {
        let game = unicycles(n);
        let nv = game.structure().unwrap().num_vars();
        for _ in 0..3 {
            let x = pts.vec(nv, -1.0, 1.0);
            assert!(check_element_derivatives(&game, &x, 2e-6) > 0);
        }
    }
}

#[test]
fn racing_structure_follows_the_spec() {
    let n = 10;
    let game = Racing::example(n);
    let s = game.structure().unwrap();
    s.validate().unwrap();
    let per_player = 6 * (n + 1) + 2 * n;
    assert_eq!(s.num_vars(), 2 * per_player);
    assert_eq!(Racing::CAR, [0, 1]);
    for i in 0..2 {
        let x = s.block(&format!("car[{i}]"), "x").unwrap().clone();
        let u = s.block(&format!("car[{i}]"), "u").unwrap().clone();
        for j in 0..6 {
            let v = x.index(0, j).unwrap();
            assert_eq!((s.lower[v], s.upper[v]), (game.init[i][j], game.init[i][j]));
        }
        for k in 1..=n {
            let (speed, lateral) = (x.index(k, 0).unwrap(), x.index(k, 3).unwrap());
            assert_eq!((s.lower[speed], s.upper[speed]), (0.0, game.v_max[i]));
            assert_eq!((s.lower[lateral], s.upper[lateral]), (-0.55, 0.55));
        }
        for k in 0..n {
            let (a, d) = (u.index(k, 0).unwrap(), u.index(k, 1).unwrap());
            assert_eq!((s.lower[a], s.upper[a]), (-2.1, 2.1));
            assert_eq!((s.lower[d], s.upper[d]), (-0.436, 0.436));
        }
    }
    for e in &s.elements {
        let (k, m) = match e.key {
            RacingKey::CarMinimize0 { i } => {
                let own = s
                    .block(&format!("car[{i}]"), "x")
                    .unwrap()
                    .index(n, 2)
                    .unwrap();
                let other = s
                    .block(&format!("car[{}]", 1 - i), "x")
                    .unwrap()
                    .index(n, 2)
                    .unwrap();
                assert_eq!(e.vars, [own, other]);
                (2, 1)
            }
            RacingKey::CarMinimize1 { .. } => (2, 1),
            RacingKey::CarSubjectTo0 { .. } => (14, 6),
            RacingKey::Shared0 { .. } => (4, 1),
        };
        assert_eq!((e.vars.len(), e.outputs), (k, m), "{}", e.label);
    }
    assert_eq!(s.num_shared(), n);
}

#[test]
fn racing_dynamics_is_the_users_rk4_step() {
    let game = Racing::example(4);
    let s = game.structure().unwrap();
    let mut pts = Points::new(23);
    let mut out = ElementOutput::new(14, 6);
    let mut checked = 0;
    for e in &s.elements {
        if let RacingKey::CarSubjectTo0 { .. } = e.key {
            let v = pts.vec(14, 0.1, 1.0);
            game.eval_element(&e.key, &v, DerivativeOrder::Value, &mut out)
                .unwrap();
            // [x_k, u_k | x_{k+1}]: the linear next state comes last.
            let x: [f64; 6] = std::array::from_fn(|j| v[j]);
            let next: [f64; 6] = std::array::from_fn(|j| v[8 + j]);
            let step = rk4_step(&game.track, &x, &[v[6], v[7]], game.dt);
            for j in 0..6 {
                assert_eq!(out.value(j), next[j] - step[j], "{} output {j}", e.label);
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 2 * 4);
    let x = pts.vec(s.num_vars(), 0.1, 1.0);
    assert!(check_element_derivatives(&game, &x, 2e-6) > 0);
}

#[test]
fn invalid_parameters_are_reported_with_their_names() {
    let err = Racing::example(0).structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, reason } if name == "horizon" && reason.contains("no stages")),
        "{err}"
    );
    let mut game = Racing::example(3);
    game.v_max[1] = f64::NAN;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, reason } if name == "v_max" && reason.contains("NaN") && reason.contains("car[1]")),
        "{err}"
    );
    let mut game = unicycles(3);
    game.max_speed = -1.0;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, reason } if name == "max_speed" && reason.contains("above the upper bound")),
        "{err}"
    );
    // A fixed initial speed above the speed limit: the two bounds conflict.
    let mut game = Racing::example(3);
    game.v_max[0] = 1.0;
    game.init[0][0] = 1.5;
    let s = game.structure();
    assert!(
        s.is_ok(),
        "x[0] is not bounded by v_max (bounds start at k = 1)"
    );
    let mut game = unicycles(2);
    game.start[2][1] = f64::INFINITY;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, .. } if name == "start"),
        "{err}"
    );
}

#[test]
fn racing_profile_round_trip() {
    let game = Racing::example(3);
    let s = game.structure().unwrap();
    let x: Vec<f64> = (0..s.num_vars()).map(|v| v as f64).collect();
    let p = game.profile(&x).unwrap();
    for i in 0..2 {
        let xb = s.block(&format!("car[{i}]"), "x").unwrap();
        assert_eq!(p.car[i].x.len(), 4);
        assert_eq!(p.car[i].u.len(), 3);
        for k in 0..4 {
            for j in 0..6 {
                assert_eq!(p.car[i].x[k][j], x[xb.index(k, j).unwrap()]);
            }
        }
    }
    assert_eq!(game.primal(&p).unwrap(), x);
    let mut short = p.clone();
    short.car[1].u.pop();
    let err = game.primal(&short).unwrap_err();
    assert!(
        err.to_string()
            .contains("car[1].u has 2 stages, the game expects 3"),
        "{err}"
    );
}
