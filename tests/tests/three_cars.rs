//! The three-car game written with `game!`: its structure, and its elements
//! against the hand-derived costs and constraints.

#![allow(clippy::needless_range_loop)]

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{ElementKind, Game, GameError, PlayerLayout};
use gne_examples::games::three_cars::{ThreeCars, ThreeCarsCar1Profile, ThreeCarsKey};
use gne_tests::check::{Points, check_element_derivatives, local};

fn paper() -> ThreeCars {
    ThreeCars {
        x0: [0.0, 0.5, 0.75],
        dt: 1.0,
    }
}

#[test]
fn structure_is_the_hand_derived_layout() {
    let s = paper().structure().unwrap();
    s.validate().unwrap();
    assert_eq!(s.num_vars(), 6);
    let names: Vec<(&str, std::ops::Range<usize>)> = s
        .players
        .iter()
        .map(|p: &PlayerLayout| (p.name.as_str(), p.vars.clone()))
        .collect();
    assert_eq!(names, [("car1", 0..2), ("car2", 2..4), ("car3", 4..6)]);
    for (p, car) in ["car1", "car2", "car3"].iter().enumerate() {
        let x = s.block(car, "x").unwrap();
        let v = s.block(car, "v").unwrap();
        assert_eq!(
            (x.player, x.offset, x.dim, x.stages.clone()),
            (p, 2 * p, 1, 0..1)
        );
        assert_eq!(
            (v.player, v.offset, v.dim, v.stages.clone()),
            (p, 2 * p + 1, 1, 0..1)
        );
    }
    // No simple bounds in this game.
    assert!(s.lower.iter().all(|l| *l == f64::NEG_INFINITY));
    assert!(s.upper.iter().all(|u| *u == f64::INFINITY));
    // x1 = 0, v1 = 1, x2 = 2, v2 = 3, x3 = 4, v3 = 5; variables in order of
    // first appearance in each statement, except that a bare reference the
    // other side does not read (`x == ..`, `car2.x <= ..`) enters linearly
    // and comes last.
    let expected: [(ElementKind, ThreeCarsKey, &[usize], &str); 7] = [
        (
            ElementKind::Cost { player: 0 },
            ThreeCarsKey::Car1Minimize0,
            &[0, 2, 1],
            "car1.minimize[0]",
        ),
        (
            ElementKind::Equality { player: 0 },
            ThreeCarsKey::Car1SubjectTo0,
            &[1, 0],
            "car1.subject_to[0]",
        ),
        (
            ElementKind::Cost { player: 1 },
            ThreeCarsKey::Car2Minimize0,
            &[2, 0, 3],
            "car2.minimize[0]",
        ),
        (
            ElementKind::Equality { player: 1 },
            ThreeCarsKey::Car2SubjectTo0,
            &[3, 2],
            "car2.subject_to[0]",
        ),
        (
            ElementKind::Cost { player: 2 },
            ThreeCarsKey::Car3Minimize0,
            &[0, 2, 5],
            "car3.minimize[0]",
        ),
        (
            ElementKind::Equality { player: 2 },
            ThreeCarsKey::Car3SubjectTo0,
            &[5, 4],
            "car3.subject_to[0]",
        ),
        (
            ElementKind::Shared,
            ThreeCarsKey::Shared0,
            &[4, 2],
            "shared[0]",
        ),
    ];
    assert_eq!(s.elements.len(), expected.len());
    for (el, (kind, key, vars, label)) in s.elements.iter().zip(expected) {
        assert_eq!(el.kind, kind, "{label}");
        assert_eq!(el.key, key, "{label}");
        assert_eq!(el.vars, vars, "{label}");
        assert_eq!(el.outputs, 1, "{label}");
        assert_eq!(el.label, label);
    }
    assert_eq!(s.num_shared(), 1);
}

/// Values, gradients and Hessians of every element, derived by hand.
#[test]
fn elements_match_the_hand_derived_costs_and_constraints() {
    let game = ThreeCars {
        x0: [0.1, 0.5, 0.75],
        dt: 0.7,
    };
    let s = game.structure().unwrap();
    let [x1, v1, x2, v2, x3, v3] = [0.3, -0.4, 1.1, 0.9, 1.4, 0.2];
    let x = [x1, v1, x2, v2, x3, v3];
    let dt = game.dt;
    // (value, gradient in the element's variable order, nonzero Hessian diagonal entry)
    let expected: [(f64, Vec<f64>, Option<usize>); 7] = [
        (-x1 + x2 + v1 * v1 / 2.0, vec![-1.0, 1.0, v1], Some(2)),
        (x1 - 0.1 - v1 * dt, vec![-dt, 1.0], None),
        (-x2 + x1 + v2 * v2 / 2.0, vec![-1.0, 1.0, v2], Some(2)),
        (x2 - 0.5 - v2 * dt, vec![-dt, 1.0], None),
        (-x1 + x2 + v3 * v3 / 2.0, vec![-1.0, 1.0, v3], Some(2)),
        (x3 - 0.75 - v3 * dt, vec![-dt, 1.0], None),
        (x2 - x3, vec![-1.0, 1.0], None),
    ];
    let mut out = ElementOutput::new(3, 1);
    for (el, (value, grad, hess)) in s.elements.iter().zip(expected) {
        game.eval_element(
            &el.key,
            &local(&x, &el.vars),
            DerivativeOrder::Hessian,
            &mut out,
        )
        .unwrap();
        assert!(
            (out.value(0) - value).abs() < 1e-15,
            "{}: {} vs {value}",
            el.label,
            out.value(0)
        );
        let k = el.vars.len();
        for j in 0..k {
            assert!(
                (out.jacobian(0, j) - grad[j]).abs() < 1e-15,
                "{} d/d{j}",
                el.label
            );
            for i in 0..k {
                let h = if Some(i) == hess && i == j { 1.0 } else { 0.0 };
                assert_eq!(out.hessian(0, i, j), h, "{} d2/d{i}d{j}", el.label);
            }
        }
    }
}

#[test]
fn derivatives_agree_with_finite_differences() {
    let mut pts = Points::new(7);
    for _ in 0..5 {
        let game = ThreeCars {
            x0: [pts.uniform(-1.0, 1.0), pts.uniform(-1.0, 1.0), 0.3],
            dt: pts.uniform(0.1, 2.0),
        };
        let x = pts.vec(6, -2.0, 2.0);
        assert_eq!(check_element_derivatives(&game, &x, 1e-6), 7);
    }
}

#[test]
fn parameters_are_runtime_values() {
    let mut game = paper();
    let s = game.structure().unwrap();
    let el = &s.elements[1]; // car1: x - (x0[0] + v dt), variables [v, x]
    let mut out = ElementOutput::new(2, 1);
    let at = [3.0, 2.0];
    game.eval_element(&el.key, &at, DerivativeOrder::Gradient, &mut out)
        .unwrap();
    assert_eq!((out.value(0), out.jacobian(0, 0)), (2.0 - 3.0, -1.0));
    game.dt = 0.25;
    game.x0[0] = 1.0;
    game.eval_element(&el.key, &at, DerivativeOrder::Gradient, &mut out)
        .unwrap();
    assert_eq!(
        (out.value(0), out.jacobian(0, 0)),
        (2.0 - 1.0 - 0.75, -0.25)
    );
}

#[test]
fn profile_reads_and_writes_the_primal_vector() {
    let game = paper();
    let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let p = game.profile(&x).unwrap();
    assert_eq!(p.car1, ThreeCarsCar1Profile { x: 1.0, v: 2.0 });
    assert_eq!(
        (p.car2.x, p.car2.v, p.car3.x, p.car3.v),
        (3.0, 4.0, 5.0, 6.0)
    );
    assert_eq!(game.primal(&p).unwrap(), x);
    let err = game.profile(&x[..5]).unwrap_err();
    assert!(
        matches!(err, GameError::Structure(ref m) if m.contains("has 6 entries, but 5")),
        "{err}"
    );
}

#[test]
fn player_constants_match_the_structure() {
    let s = paper().structure().unwrap();
    assert_eq!(ThreeCars::NUM_PLAYERS, s.players.len());
    for (index, name) in [
        (ThreeCars::CAR1, "car1"),
        (ThreeCars::CAR2, "car2"),
        (ThreeCars::CAR3, "car3"),
    ] {
        assert_eq!(s.players[index].name, name);
        assert_eq!(ThreeCars::player_index(name), Some(index));
    }
    assert_eq!(ThreeCars::player_index("car4"), None);
}
