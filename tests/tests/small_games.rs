//! Harker's game and a game exercising the f64/dual rule: structures,
//! simple bounds, and element values against hand-derived formulas.

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{ElementKind, Game};
use gne_examples::games::harker::Harker;
use gne_tests::check::{Points, check_element_derivatives, local};
use gne_tests::lifting::Lifting;

#[test]
fn harker_structure_bounds_and_elements() {
    let game = Harker { capacity: 15.0 };
    let s = game.structure().unwrap();
    s.validate().unwrap();
    assert_eq!(s.num_vars(), 2);
    // `0.0 <= x <= 10.0` for p1 and `0 <= x; x <= 10;` for p2 are simple bounds.
    assert_eq!(s.lower, [0.0, 0.0]);
    assert_eq!(s.upper, [10.0, 10.0]);
    let kinds: Vec<(ElementKind, Vec<usize>)> = s
        .elements
        .iter()
        .map(|e| (e.kind, e.vars.clone()))
        .collect();
    assert_eq!(
        kinds,
        [
            (ElementKind::Cost { player: 0 }, vec![0, 1]),
            (ElementKind::Cost { player: 1 }, vec![1, 0]),
            (ElementKind::Shared, vec![0, 1]),
        ]
    );
    let (x1, x2) = (3.0, 4.5);
    let x = [x1, x2];
    let mut out = ElementOutput::new(2, 1);
    // J1 = x1^2 + 8/3 x1 x2 - 34 x1 over (x1, x2)
    game.eval_element(
        &s.elements[0].key,
        &local(&x, &s.elements[0].vars),
        DerivativeOrder::Hessian,
        &mut out,
    )
    .unwrap();
    let c1 = 8.0 / 3.0;
    assert!((out.value(0) - (x1 * x1 + c1 * x1 * x2 - 34.0 * x1)).abs() < 1e-12);
    assert!((out.jacobian(0, 0) - (2.0 * x1 + c1 * x2 - 34.0)).abs() < 1e-12);
    assert!((out.jacobian(0, 1) - c1 * x1).abs() < 1e-12);
    assert_eq!((out.hessian(0, 0, 0), out.hessian(0, 1, 1)), (2.0, 0.0));
    assert!((out.hessian(0, 0, 1) - c1).abs() < 1e-15);
    // J2 = x2^2 + 5/4 x1 x2 - 24.25 x2 over (x2, x1)
    game.eval_element(
        &s.elements[1].key,
        &local(&x, &s.elements[1].vars),
        DerivativeOrder::Hessian,
        &mut out,
    )
    .unwrap();
    assert!((out.value(0) - (x2 * x2 + 1.25 * x1 * x2 - 24.25 * x2)).abs() < 1e-12);
    assert!((out.jacobian(0, 0) - (2.0 * x2 + 1.25 * x1 - 24.25)).abs() < 1e-12);
    assert!((out.hessian(0, 0, 1) - 1.25).abs() < 1e-15);
    // s = x1 + x2 - capacity, with the capacity read at runtime.
    let game = Harker { capacity: 12.5 };
    game.eval_element(&s.elements[2].key, &x, DerivativeOrder::Gradient, &mut out)
        .unwrap();
    assert_eq!(
        (out.value(0), out.jacobian(0, 0), out.jacobian(0, 1)),
        (x1 + x2 - 12.5, 1.0, 1.0)
    );
}

/// Every cost term of `Lifting` compiles whatever side its constants are
/// on, and evaluates to the formula as written.
#[test]
fn lifting_terms_evaluate_as_written() {
    let (a, n, c) = (1.5, 4usize, [2.0, -1.0]);
    let game = Lifting { a, n, c };
    let s = game.structure().unwrap();
    s.validate().unwrap();
    // x at 0, p at 1..3; `p == [a, 0.5]` fixes p by its bounds.
    assert_eq!(s.lower, [f64::NEG_INFINITY, a, 0.5]);
    assert_eq!(s.upper, [f64::INFINITY, a, 0.5]);
    let (x, p0, p1) = (0.7, 0.3, -0.2);
    let point = [x, p0, p1];
    // (variables, value, gradient) of each term, by hand.
    let expected: Vec<(Vec<usize>, f64, Vec<f64>)> = vec![
        (vec![0], 2.0 * x, vec![2.0]),
        (vec![0], a - x, vec![-1.0]),
        (
            vec![0],
            1.0 / (x + 3.0),
            vec![-1.0 / ((x + 3.0) * (x + 3.0))],
        ),
        (vec![0], 1.5 * x * x, vec![3.0 * x]),
        (vec![1, 2], c[0] * p0 + c[1] * p1, vec![c[0], c[1]]),
        (
            vec![2, 0],
            (a + 1.0) * p1 * x,
            vec![(a + 1.0) * x, (a + 1.0) * p1],
        ),
        (vec![0], n as f64 * x, vec![n as f64]),
        (vec![1], -(a * p0), vec![-a]),
        (
            vec![0, 1],
            x * x * a + p0.sin(),
            vec![2.0 * a * x, p0.cos()],
        ),
        (vec![2], p1.exp() - 2.0 * a, vec![p1.exp()]),
        (vec![1], a * 2.0 - p0 / a, vec![-1.0 / a]),
        (vec![0], 2.0 * a * x - 1.0, vec![2.0 * a]),
        // constraints: 1 - x^2 >= -p0  ->  g = -p0 - (1 - x^2) <= 0
        (vec![0, 1], -p0 - (1.0 - x * x), vec![2.0 * x, -1.0]),
        // p0 + p1 == 2 x  ->  h = p0 + p1 - 2x
        (vec![1, 2, 0], p0 + p1 - 2.0 * x, vec![1.0, 1.0, -2.0]),
    ];
    assert_eq!(s.elements.len(), expected.len());
    let mut out = ElementOutput::new(3, 1);
    for (n, (el, (vars, value, grad))) in s.elements.iter().zip(expected).enumerate() {
        let kind = match n {
            0..=11 => ElementKind::Cost { player: 0 },
            12 => ElementKind::Inequality { player: 0 },
            _ => ElementKind::Equality { player: 0 },
        };
        assert_eq!(el.kind, kind, "{}", el.label);
        assert_eq!(el.vars, vars, "{}", el.label);
        game.eval_element(
            &el.key,
            &local(&point, &el.vars),
            DerivativeOrder::Gradient,
            &mut out,
        )
        .unwrap();
        assert!(
            (out.value(0) - value).abs() < 1e-14,
            "{}: {} vs {value}",
            el.label,
            out.value(0)
        );
        for (j, g) in grad.iter().enumerate() {
            assert!(
                (out.jacobian(0, j) - g).abs() < 1e-14,
                "{}: d/d{j} {} vs {g}",
                el.label,
                out.jacobian(0, j)
            );
        }
    }
    let mut pts = Points::new(3);
    for _ in 0..5 {
        assert_eq!(
            check_element_derivatives(&game, &pts.vec(3, -0.9, 0.9), 1e-6),
            14
        );
    }
}

#[test]
fn harker_derivatives_agree_with_finite_differences() {
    let mut pts = Points::new(11);
    for _ in 0..5 {
        let game = Harker {
            capacity: pts.uniform(10.0, 20.0),
        };
        assert_eq!(
            check_element_derivatives(&game, &pts.vec(2, 0.0, 10.0), 1e-6),
            3
        );
    }
}

/// Harker's game with weight 2 on player 2 from the corner `(10, 5)` and
/// near it: the merit has a plateau there (about `7.3e-3`, not a
/// solution) and Newton wanders over it with steps of `1e-4..0.5`. The
/// first attempt must not claim a solution; a restart (and a cold start)
/// then finds the only equilibrium, `(5, 9)`.
///
/// Whether the short-step stall test ends the wandering attempt before its
/// iteration limit depends on rounding (with libm's `hypot` in the
/// Fischer-Burmeister norm it stalled at iteration 91; with `sqrt(a^2 +
/// b^2)` it runs to 100), so that is not asserted. What ends such an
/// attempt early by design is the progress watchdog, tested below.
#[test]
fn harker_from_the_corner_fails_then_restarts_to_the_equilibrium() {
    use gne_core::game::{GameSolver, SharedWeights, Start};
    use gne_core::solver::SolveStatus;
    let mut solver = GameSolver::new(Harker { capacity: 15.0 });
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 2.0]).unwrap();
    for start in [[10.0, 5.0], [9.9, 5.1]] {
        let solved = solver.solve(&weights, Start::Primal(&start)).unwrap();
        let attempts = &solved.report.attempts;
        eprintln!("{start:?}: {attempts:?}");
        assert!(solved.is_solved(), "from {start:?}: {attempts:?}");
        assert!((solved.x[0] - 5.0).abs() < 1e-6 && (solved.x[1] - 9.0).abs() < 1e-6);
        assert!(attempts.len() >= 2);
        assert_ne!(attempts[0].status, SolveStatus::Solved);
        assert!(attempts[0].residual > 0.1, "{attempts:?}");
    }
    // Without restarts the first attempt is the answer, and it says it
    // failed. With the progress watchdog on, it ends as soon as the best
    // residual stops halving over 20 iterations, long before the limit.
    solver.settings_mut().solver.restarts.clear();
    let stuck = solver.solve(&weights, Start::Primal(&[10.0, 5.0])).unwrap();
    assert!(!stuck.is_solved());
    assert!(stuck.report.residual > 0.1);
    assert_eq!(stuck.report.attempts.len(), 1);
    solver.settings_mut().solver.progress_iterations = 20;
    let watched = solver.solve(&weights, Start::Primal(&[10.0, 5.0])).unwrap();
    assert_eq!(watched.report.status, SolveStatus::Stalled);
    assert!(
        watched.report.iterations < 50,
        "{:?}",
        watched.report.attempts
    );
    assert!(watched.report.residual > 0.1);
    solver.settings_mut().solver.progress_iterations = 0;
    let cold = solver.solve(&weights, Start::Cold).unwrap();
    assert!(cold.is_solved());
    assert!((cold.x[0] - 5.0).abs() < 1e-6 && (cold.x[1] - 9.0).abs() < 1e-6);
}
