//! Sensitivities of equilibria against independent truth: closed forms
//! (three cars, Harker's segment) and central finite differences of
//! re-solves at several step sizes (the racing game on both tracks, in a
//! weight and in an initial-state component).

use gne_core::game::{
    Game, GameSolution, GameSolver, GameSolverSettings, ParameterEntry, SensitivitySettings,
    SharedWeights, Start,
};
use gne_examples::games::harker::Harker;
use gne_examples::games::three_cars::ThreeCars;
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::track::Track;

/// A solver whose solves stop at a natural residual of 1e-13, so that
/// finite differences of re-solves are not noise.
fn tight<G: Game>(game: G) -> GameSolver<G> {
    let mut settings = GameSolverSettings::default();
    settings.solver.tolerance = 1e-13;
    GameSolver::with_settings(game, settings)
}

#[test]
fn three_cars_dx2_dalpha_is_the_closed_form() {
    // x2 = x3 = 1.5 - 0.75 / (1 + alpha): dx2/dalpha = 0.75 / (1 + alpha)^2.
    let mut solver = GameSolver::new(ThreeCars::default());
    for alpha in [0.1, 0.5, 1.0, 3.0, 10.0] {
        let weights =
            SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 1.0, alpha]).unwrap();
        let eq = solver.solve(&weights, Start::Cold).unwrap();
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        let d = sens.weight(2).unwrap();
        let want = 0.75 / (1.0 + alpha).powi(2);
        assert!(d.degenerate.is_empty());
        assert!(
            (d.dx[2] - want).abs() < 1e-10 * (1.0 + want),
            "alpha {alpha}: {} vs {want}",
            d.dx[2]
        );
        assert!((d.dx[4] - want).abs() < 1e-10 * (1.0 + want));
        // sigma = 0.75 / (1 + alpha): dsigma/dalpha = -0.75 / (1 + alpha)^2.
        let sigma_z = eq.layout().sigma_range().start;
        assert!((d.dz[sigma_z] + want).abs() < 1e-10);
        // The adjoint of phi = x2 gives the same number for every weight.
        let mut g = vec![0.0; d.dz.len()];
        g[eq.layout().z_of_var(2).unwrap()] = 1.0;
        let adjoint = sens.adjoint(&g).unwrap();
        let grads = sens.weight_gradient(&adjoint).unwrap();
        assert!((grads[2] - want).abs() < 1e-10, "{grads:?}");
        // Weights scale together: only ratios matter, so sum_i A_i dx/dA_i = 0.
        let all: f64 = (0..3).map(|p| weights.weight(p, 0) * grads[p]).sum();
        assert!(all.abs() < 1e-10, "{all}");
    }
}

/// The three-car game's derivatives in its declared parameters, from the
/// elements' dual numbers, against the closed form for any `x0`, `dt`:
/// `v2 = dt (1 - sigma)`, `v3 = alpha sigma dt` and the shared constraint
/// active give `sigma = (x0_2 - x0_3 + dt^2) / (dt^2 (1 + alpha))`, so
/// `x2 = x0_2 + dt^2 - (x0_2 - x0_3 + dt^2) / (1 + alpha)` and
/// `x1 = x0_1 + dt^2`.
#[test]
fn three_cars_parameter_derivatives_are_the_closed_form() {
    let game = ThreeCars {
        x0: [0.1, 0.5, 0.75],
        dt: 0.9,
    };
    let (x0, dt) = (game.x0, game.dt);
    let mut solver = GameSolver::new(game);
    for alpha in [0.5, 1.0, 3.0] {
        let weights =
            SharedWeights::per_player(solver.structure().unwrap(), &[1.0, 1.0, alpha]).unwrap();
        let eq = solver.solve(&weights, Start::Cold).unwrap();
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        let a = 1.0 + alpha;
        // x = [x1, v1, x2, v2, x3, v3]
        for (name, index, dx1, dx2) in [
            ("x0", 0, 1.0, 0.0),
            ("x0", 1, 0.0, 1.0 - 1.0 / a),
            ("x0", 2, 0.0, 1.0 / a),
            ("dt", 0, 2.0 * dt, 2.0 * dt - 2.0 * dt / a),
        ] {
            let d = sens.parameter_entry(name, index).unwrap();
            assert!(d.degenerate.is_empty());
            assert!(
                (d.dx[0] - dx1).abs() < 1e-10 && (d.dx[2] - dx2).abs() < 1e-10,
                "alpha {alpha}, {name}[{index}]: {:?} vs ({dx1}, {dx2})",
                d.dx
            );
            // Cars 2 and 3 stay together.
            assert!((d.dx[4] - dx2).abs() < 1e-10);
            // The differences of F agree to their O(h^2).
            let value = if name == "x0" { x0[index] } else { dt };
            let fd = sens
                .parameter(value, |g, v| match name {
                    "x0" => g.x0[index] = v,
                    _ => g.dt = v,
                })
                .unwrap();
            for j in 0..d.dx.len() {
                assert!(
                    (d.dx[j] - fd.dx[j]).abs() < 1e-7,
                    "{:?} vs {:?}",
                    d.dx,
                    fd.dx
                );
            }
            for p in 0..3 {
                assert!(
                    (d.dcost[p] - fd.dcost[p]).abs() < 1e-7,
                    "{:?} vs {:?}",
                    d.dcost,
                    fd.dcost
                );
            }
        }
    }
}

#[test]
fn harker_on_its_segment_against_the_closed_form() {
    // On the segment x = (t, 15 - t): sigma = 2t/3 - 6 and alpha sigma =
    // 3t/4 - 5.75, so alpha(t) = (3t/4 - 5.75) / (2t/3 - 6) and dt/dalpha = 1 / alpha'(t).
    let mut solver = GameSolver::new(Harker::default());
    let t = 9.5;
    let alpha = (0.75 * t - 5.75) / (2.0 * t / 3.0 - 6.0);
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, alpha]).unwrap();
    let eq = solver.solve(&weights, Start::Primal(&[9.4, 5.6])).unwrap();
    assert!((eq.x[0] - t).abs() < 1e-7, "{:?}", eq.x);
    let mut sens = solver
        .sensitivities(&eq, &SensitivitySettings::default())
        .unwrap();
    let d = sens.weight(1).unwrap();
    let (num, den) = (0.75 * t - 5.75, 2.0 * t / 3.0 - 6.0);
    let dalpha_dt = (0.75 * den - num * 2.0 / 3.0) / (den * den);
    assert!(
        (d.dx[0] - 1.0 / dalpha_dt).abs() < 1e-8,
        "{} vs {}",
        d.dx[0],
        1.0 / dalpha_dt
    );
    assert!((d.dx[1] + 1.0 / dalpha_dt).abs() < 1e-8);
    // J1 along the segment: dJ1/dt = dJ1/dx1 - dJ1/dx2.
    let dj1 = (2.0 * t + 8.0 / 3.0 * (15.0 - t) - 34.0) - 8.0 / 3.0 * t;
    assert!((d.dcost[0] - dj1 / dalpha_dt).abs() < 1e-7, "{:?}", d.dcost);
}

/// The max-norm relative error of `approx` against `exact`.
fn relative(approx: &[f64], exact: &[f64]) -> f64 {
    let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    approx
        .iter()
        .zip(exact)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()))
        / scale
}

/// Central differences of re-solves at `h` (warm from `eq`), in the
/// direction that `set(solver, value)` moves.
fn central_difference(
    solver: &mut GameSolver<RacingGame>,
    eq: &GameSolution,
    weights_at: &dyn Fn(&mut GameSolver<RacingGame>, f64) -> SharedWeights,
    value: f64,
    h: f64,
) -> Vec<f64> {
    let mut solve = |v: f64| {
        let w = weights_at(solver, v);
        let s = solver.solve(&w, Start::Full(&eq.report.z)).unwrap();
        assert!(s.is_solved(), "{:?}", s.report.status);
        s.x
    };
    let (plus, minus) = (solve(value + h), solve(value - h));
    let _ = weights_at(solver, value);
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect()
}

/// The position of a declared parameter in `Game::parameters`.
fn field<G: Game>(solver: &GameSolver<G>, name: &str) -> usize {
    solver
        .game()
        .parameters()
        .iter()
        .position(|p| p.name == name)
        .expect("declared")
}

fn racing(track: Track) -> (GameSolver<RacingGame>, Vec<f64>) {
    let init = qualitative_initial_states(&track);
    let mut solver = tight(RacingGame::new(track, init, [2.85, 3.0], 10));
    let rollout = zero_input_rollout(solver.game()).unwrap();
    let _ = solver.structure().unwrap();
    (solver, rollout)
}

fn check_racing(track: Track, alpha: f64) {
    let (mut solver, rollout) = racing(track);
    let weights = SharedWeights::per_player(solver.structure().unwrap(), &[1.0, alpha]).unwrap();
    let eq = solver.solve(&weights, Start::Primal(&rollout)).unwrap();
    assert!(eq.is_solved());
    // Car 2's initial progress `s` (state component 2 of `[v, e_psi, s, e_y,
    // X, Y]`): a parameter that moves a fixed variable, x[0] of its state.
    let v0 = solver.game().init[1][2];
    let (d_alpha, d_init) = {
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        assert!(
            sens.degenerate().is_empty(),
            "degenerate at {:?}",
            sens.degenerate()
        );
        let a = sens.weight(1).unwrap();
        let i = sens.parameter(v0, |g, v| g.init[1][2] = v).unwrap();
        // The same entry declared: `init[1][2]` is entry 6 + 2 of
        // `[[f64; 6]; 2]`, read by bounds only (differenced in both).
        let declared = sens.parameter_entry("init", 8).unwrap();
        let gap = declared
            .dx
            .iter()
            .zip(&i.dx)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(gap < 1e-9, "init[1][2] declared vs closure: {gap:e}");
        // `dt` reaches `rk4_step`, a function: no exact derivative there.
        let err = sens.parameter_entry("dt", 0).unwrap_err().to_string();
        assert!(
            err.contains("car[0].subject_to[0]") && err.contains("`dt`"),
            "{err}"
        );
        (a, i)
    };
    // Declared parameters read in arithmetic (the input weight in the costs,
    // the safety distance in the shared constraints), exactly.
    for name in ["beta_u", "d_safe"] {
        let exact = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap()
            .parameter_entry(name, 0)
            .unwrap();
        let value = solver
            .game()
            .parameter_value(ParameterEntry {
                field: field(&solver, name),
                index: 0,
            })
            .unwrap();
        let set = |s: &mut GameSolver<RacingGame>, v: f64| {
            let f = field(s, name);
            s.update_params(|g| {
                g.set_parameter_value(ParameterEntry { field: f, index: 0 }, v);
            })
            .unwrap();
            SharedWeights::per_player(s.structure().unwrap(), &[1.0, alpha]).unwrap()
        };
        let scale = exact.dx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let best = [1e-2, 1e-3, 1e-4, 1e-5]
            .iter()
            .map(|&h| {
                let fd = central_difference(&mut solver, &eq, &set, value, h * (1.0 + value));
                let err = fd
                    .iter()
                    .zip(&exact.dx)
                    .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
                err / scale.max(1e-3)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-6,
            "dx/d{name}: best relative error {best:e} (scale {scale:e})"
        );
    }
    let weights_alpha = |s: &mut GameSolver<RacingGame>, a: f64| {
        SharedWeights::per_player(s.structure().unwrap(), &[1.0, a]).unwrap()
    };
    // Several steps: a constraint that activates a little way off makes
    // the large steps cross a kink (on the curve, 1e-3 in v0 does).
    let best = [1e-2, 1e-3, 1e-4, 1e-5]
        .iter()
        .map(|&h| {
            relative(
                &central_difference(&mut solver, &eq, &weights_alpha, alpha, h),
                &d_alpha.dx,
            )
        })
        .fold(f64::INFINITY, f64::min);
    assert!(best < 1e-6, "dx/dalpha: best relative error {best:e}");
    let weights_init = |s: &mut GameSolver<RacingGame>, v: f64| {
        s.update_params(|g| g.init[1][2] = v).unwrap();
        SharedWeights::per_player(s.structure().unwrap(), &[1.0, alpha]).unwrap()
    };
    let best = [1e-2, 1e-3, 1e-4, 1e-5]
        .iter()
        .map(|&h| {
            relative(
                &central_difference(&mut solver, &eq, &weights_init, v0, h),
                &d_init.dx,
            )
        })
        .fold(f64::INFINITY, f64::min);
    assert!(best < 1e-6, "dx/dv0: best relative error {best:e}");
}

#[test]
fn racing_on_the_straight_against_differences_of_re_solves() {
    check_racing(Track::straight(), 1.0);
    check_racing(Track::straight(), 0.3);
}

#[test]
fn racing_on_the_curve_against_differences_of_re_solves() {
    check_racing(Track::curve(), 1.0);
}

mod edge_cases {
    use gne_core::game::{GameError, GameSolver, SensitivitySettings, SharedWeights, Start};
    use gne_core::solver::SolverError;
    use gne_macros::game;

    game! {
        /// `x` wants `t`, capped at 1: at `t = 1` the cap is weakly active.
        struct Capped {
            params { t: f64 }
            player p { var x; minimize (x - t) * (x - t); subject_to { x <= 1.0; } }
        }
    }

    game! {
        /// Linear costs on a shared budget: every split of `x + y = 1` is an
        /// equilibrium, so none is locally unique.
        struct Continuum {
            player p { var x; minimize -x; subject_to { x >= 0.0; } }
            player q { var y; minimize -y; subject_to { y >= 0.0; } }
            shared { p.x + q.y <= 1.0; }
        }
    }

    #[test]
    fn a_weakly_active_bound_is_reported_and_held() {
        let settings = SensitivitySettings::default();
        for (t, degenerate, slope) in [(0.5, false, 1.0), (1.0, true, 0.0), (2.0, false, 0.0)] {
            let mut solver = GameSolver::new(Capped { t });
            let w = SharedWeights::normalized(solver.structure().unwrap());
            let eq = solver.solve(&w, Start::Cold).unwrap();
            let mut sens = solver.sensitivities(&eq, &settings).unwrap();
            let d = sens.parameter(t, |g, v| g.t = v).unwrap();
            assert_eq!(!d.degenerate.is_empty(), degenerate, "t = {t}");
            // Held at the cap at t = 1: the right-sided derivative (0).
            assert!((d.dx[0] - slope).abs() < 1e-8, "t = {t}: {}", d.dx[0]);
        }
    }

    #[test]
    fn no_derivative_where_the_solution_is_not_isolated_or_not_solved() {
        let mut solver = GameSolver::new(Continuum {});
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver.solve(&w, Start::Primal(&[0.3, 0.5])).unwrap();
        assert!(eq.is_solved() && (eq.x[0] + eq.x[1] - 1.0).abs() < 1e-8);
        let err = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .err();
        assert!(
            matches!(
                err,
                Some(GameError::Solver(SolverError::SingularLinearization))
            ),
            "{err:?}"
        );
        // A solve stopped early is not a solution.
        solver.settings_mut().solver.max_iterations = 1;
        let early = solver.solve(&w, Start::Primal(&[5.0, -3.0])).unwrap();
        assert!(!early.is_solved());
        let err = solver
            .sensitivities(&early, &SensitivitySettings::default())
            .err();
        assert!(matches!(err, Some(GameError::NotSolved { .. })), "{err:?}");
    }
}

mod exact_parameters {
    use gne_core::game::{Derivative, GameSolver, SensitivitySettings, SharedWeights, Start};
    use gne_macros::game;

    game! {
        /// Two players pulled toward `t` and each other, sharing a budget.
        struct Pulled {
            params { t: f64 }
            player p { var x; minimize (x - t) * (x - t) + x * q.y; }
            player q { var y; minimize (y - 2.0 * t) * (y - 2.0 * t) * t; }
            shared { p.x + q.y <= 1.5 * t; }
        }
    }

    /// `Pulled`'s derivative `da` against `PulledFixed`'s `db` (whose `x` is
    /// `[x, t, y]`): the positions and both costs, to `tol`.
    fn assert_same_derivative(da: &Derivative, db: &Derivative, tol: f64) {
        for (ia, ib) in [(0, 0), (1, 2)] {
            assert!(
                (da.dx[ia] - db.dx[ib]).abs() < tol,
                "{:?} vs {:?}",
                da.dx,
                db.dx
            );
        }
        for p in 0..2 {
            assert!(
                (da.dcost[p] - db.dcost[p]).abs() < tol,
                "{:?} vs {:?}",
                da.dcost,
                db.dcost
            );
        }
    }

    game! {
        /// The same game with `t` a variable of `p` fixed by its bound: the
        /// elements' dual numbers differentiate in it.
        struct PulledFixed {
            params { t0: f64 }
            player p { var x, t; minimize (x - t) * (x - t) + x * q.y; subject_to { t == t0; } }
            player q { var y; minimize (y - 2.0 * p.t) * (y - 2.0 * p.t) * p.t; }
            shared { p.x + q.y <= 1.5 * p.t; }
        }
    }

    #[test]
    fn a_parameter_written_as_a_fixed_variable_gives_the_same_derivative() {
        let settings = SensitivitySettings::default();
        let mut a = GameSolver::new(Pulled { t: 0.8 });
        let w = SharedWeights::per_player(a.structure().unwrap(), &[1.0, 2.0]).unwrap();
        let eq = a.solve(&w, Start::Cold).unwrap();
        assert!(eq.is_solved() && eq.sigma[0] > 1e-3, "{:?}", eq.sigma);
        let da = a
            .sensitivities(&eq, &settings)
            .unwrap()
            .parameter(0.8, |g, v| g.t = v)
            .unwrap();

        let mut b = GameSolver::new(PulledFixed { t0: 0.8 });
        let eq_b = b.solve(&w, Start::Cold).unwrap();
        let db = b
            .sensitivities(&eq_b, &settings)
            .unwrap()
            .parameter(0.8, |g, v| g.t0 = v)
            .unwrap();
        // x = [x, t, y] in the second game.
        assert!((eq_b.x[0] - eq.x[0]).abs() < 1e-9 && (eq_b.x[2] - eq.x[1]).abs() < 1e-9);
        assert!(
            (db.dx[1] - 1.0).abs() < 1e-9,
            "the fixed variable moves with t0: {}",
            db.dx[1]
        );
        assert_same_derivative(&da, &db, 1e-7);
    }

    /// The macro's own derivative in `t` (`parameter_entry`) against the
    /// fixed-variable form, where the elements' duals differentiate in `t`
    /// as a variable: two exact routes, so they agree to rounding.
    #[test]
    fn the_declared_parameter_derivative_equals_the_fixed_variable_form() {
        let settings = SensitivitySettings::default();
        let mut a = GameSolver::new(Pulled { t: 0.8 });
        let w = SharedWeights::per_player(a.structure().unwrap(), &[1.0, 2.0]).unwrap();
        let eq = a.solve(&w, Start::Cold).unwrap();
        assert!(eq.is_solved() && eq.sigma[0] > 1e-3, "{:?}", eq.sigma);
        let mut sens = a.sensitivities(&eq, &settings).unwrap();
        let da = sens.parameter_entry("t", 0).unwrap();
        // The adjoint form gives the same number for phi = x.
        let mut g = vec![0.0; da.dz.len()];
        g[eq.layout().z_of_var(0).unwrap()] = 1.0;
        let adjoint = sens.adjoint(&g).unwrap();
        let dphi = sens.parameter_entry_gradient(&adjoint, "t", 0).unwrap();
        assert!((dphi - da.dx[0]).abs() < 1e-12, "{dphi} vs {}", da.dx[0]);

        let mut b = GameSolver::new(PulledFixed { t0: 0.8 });
        let eq_b = b.solve(&w, Start::Cold).unwrap();
        let db = b
            .sensitivities(&eq_b, &settings)
            .unwrap()
            .parameter(0.8, |g, v| g.t0 = v)
            .unwrap();
        assert_same_derivative(&da, &db, 1e-10);
    }

    game! {
        /// Parameters under every function a parameter may meet in a
        /// differentiated element: the methods of `ParamScalar`, a kink,
        /// integer arithmetic, an array entry; and under a user's function.
        struct Curvy {
            params { t: f64, c: [f64; 2], n: usize }
            player p {
                var x;
                minimize (x - t.sqrt()) * (x - t.sqrt()) + x * c[1].exp() * t.powi(2)
                    + max(x, t * 0.5) * c[0] + x * x * (n as f64) * t.ln().abs();
                subject_to { x >= c[0] * t.sin() - 2.0; }
            }
            player q {
                var y;
                minimize (y - c[0]) * (y - c[0]) / (1.0 + t) + y * p.x * t.tanh();
                subject_to { y <= 3.0 * c[1].cos().recip() + t.atan(); }
            }
        }
    }

    fn scaled<D: gne_core::num_dual::DualNum<Primitive = f64> + Copy>(x: D, s: f64) -> D {
        x * s
    }

    game! {
        /// `s` reaches a user's function in one term, `g` an `if`; `r` only
        /// arithmetic.
        struct Opaque {
            params { s: f64, r: f64, g: f64 }
            player p { var x; minimize scaled(x, s) * x + (x - r) * (x - r); }
            player q {
                var y;
                minimize (y - 1.0) * (y - 1.0) + if g > 0.0 { y * g } else { y * 0.0 };
            }
        }
    }

    game! {
        /// A parameter whose name is a keyword.
        struct Raw {
            params { r#type: f64 }
            player p { var x; minimize (x - r#type) * (x - r#type) * 2.0; }
        }
    }

    /// The derivative goes by the field's name without `r#`.
    #[test]
    fn a_raw_identifier_parameter_is_differentiated_by_its_name() {
        let mut solver = GameSolver::new(Raw { r#type: 0.7 });
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver.solve(&w, Start::Cold).unwrap();
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        assert!((sens.parameter_entry("type", 0).unwrap().dx[0] - 1.0).abs() < 1e-12);
    }

    game! {
        /// Box bounds that read a parameter, one active for each player.
        struct Capped {
            params { cap: [f64; 2], w: f64 }
            player a { var x; minimize (x - 5.0) * (x - 5.0) * w; subject_to { x <= cap[0]; } }
            player b { var y; minimize (y - a.x) * (y - a.x); subject_to { y >= cap[1]; } }
        }
    }

    /// `x = cap0` and `y = max(x, cap1)`: with `cap1 > cap0` both bounds
    /// hold, with `cap1 < cap0` only `a`'s, and `y` follows `x`. The bounds'
    /// rates come from differences of the bounds, `F`'s from the duals.
    #[test]
    fn parameters_read_by_box_bounds_move_the_held_components() {
        for (cap1, dy) in [(3.0, [0.0, 1.0]), (-1.0, [1.0, 0.0])] {
            let w = 1.5;
            let mut solver = GameSolver::new(Capped {
                cap: [2.0, cap1],
                w,
            });
            let weights = SharedWeights::normalized(solver.structure().unwrap());
            let eq = solver.solve(&weights, Start::Cold).unwrap();
            let mut sens = solver
                .sensitivities(&eq, &SensitivitySettings::default())
                .unwrap();
            for (index, dx, dy) in [(0, 1.0, dy[0]), (1, 0.0, dy[1])] {
                let d = sens.parameter_entry("cap", index).unwrap();
                assert!(
                    (d.dx[0] - dx).abs() < 1e-7 && (d.dx[1] - dy).abs() < 1e-7,
                    "cap1 = {cap1}, cap[{index}]: {:?}",
                    d.dx
                );
                // J_a = w (x - 5)^2: dJ_a/dcap0 = 2 w (cap0 - 5).
                let dja = if index == 0 {
                    2.0 * w * (2.0 - 5.0)
                } else {
                    0.0
                };
                assert!((d.dcost[0] - dja).abs() < 1e-7, "{:?}", d.dcost);
            }
            // `w` is read by a cost, not a bound: `x` stays at its cap.
            let d = sens.parameter_entry("w", 0).unwrap();
            assert!(d.dx.iter().all(|v| v.abs() < 1e-12), "{:?}", d.dx);
            assert!((d.dcost[0] - 9.0).abs() < 1e-7, "{:?}", d.dcost);
        }
    }

    game! {
        /// `w` weighs a soft shared constraint; `b` is its bound.
        struct Soft {
            params { w: f64, b: f64 }
            player p { var x; minimize (x - 2.0) * (x - 2.0); }
            player q { var y; minimize (y - 2.0) * (y - 2.0); }
            shared soft(quadratic = w) { p.x + q.y <= b; }
        }
    }

    /// Every entry of `Curvy`'s parameters: the exact derivative against
    /// central differences of tight re-solves (the truth) and against the
    /// differences of `F` (`parameter`).
    #[test]
    fn parameters_under_functions_kinks_and_arrays_match_re_solves() {
        use gne_core::game::{Game, GameSolverSettings, ParameterEntry};
        let mut settings = GameSolverSettings::default();
        settings.solver.tolerance = 1e-13;
        let game = Curvy {
            t: 1.7,
            c: [0.6, -0.4],
            n: 2,
        };
        let mut solver = GameSolver::with_settings(game, settings);
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver.solve(&w, Start::Cold).unwrap();
        assert!(eq.is_solved());
        let infos = solver.game().parameters();
        let names: Vec<_> = infos.iter().map(|p| (p.name, p.len)).collect();
        assert_eq!(
            names,
            [("t", 1), ("c", 2)],
            "an integer parameter is not differentiable"
        );
        for (field, name, index) in [(0, "t", 0), (1, "c", 0), (1, "c", 1)] {
            let entry = ParameterEntry { field, index };
            let value = solver.game().parameter_value(entry).unwrap();
            let exact = solver
                .sensitivities(&eq, &SensitivitySettings::default())
                .unwrap()
                .parameter_entry(name, index)
                .unwrap();
            assert!(exact.degenerate.is_empty());
            assert!(
                exact.dx.iter().any(|v| v.abs() > 1e-2),
                "{name}[{index}]: {:?}",
                exact.dx
            );
            let fd_f = solver
                .sensitivities(&eq, &SensitivitySettings::default())
                .unwrap()
                .parameter(value, |g, v| {
                    g.set_parameter_value(entry, v);
                })
                .unwrap();
            let h = 1e-4;
            let mut at = |v: f64| {
                solver
                    .update_params(|g| {
                        g.set_parameter_value(entry, v);
                    })
                    .unwrap();
                let s = solver.solve(&w, Start::Full(&eq.report.z)).unwrap();
                assert!(s.is_solved());
                s
            };
            let (plus, minus) = (at(value + h), at(value - h));
            at(value);
            for j in 0..2 {
                let fd = (plus.x[j] - minus.x[j]) / (2.0 * h);
                assert!(
                    (exact.dx[j] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{name}[{index}] x{j}: {} vs {fd}",
                    exact.dx[j]
                );
                assert!(
                    (exact.dx[j] - fd_f.dx[j]).abs() < 1e-7,
                    "{name}[{index}] x{j}: {} vs {}",
                    exact.dx[j],
                    fd_f.dx[j]
                );
                let fd_cost = (plus.costs[j] - minus.costs[j]) / (2.0 * h);
                assert!(
                    (exact.dcost[j] - fd_cost).abs() < 1e-6 * (1.0 + fd_cost.abs()),
                    "{name}[{index}] J{j}: {} vs {fd_cost}",
                    exact.dcost[j]
                );
            }
        }
    }

    #[test]
    fn parameters_the_elements_cannot_follow_are_refused_with_the_reason() {
        use gne_core::game::GameError;
        let mut solver = GameSolver::new(Opaque {
            s: 0.5,
            r: 1.0,
            g: 0.5,
        });
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver.solve(&w, Start::Cold).unwrap();
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        // x = r / (1 + s): dx/dr = 1 / 1.5.
        assert!((sens.parameter_entry("r", 0).unwrap().dx[0] - 1.0 / 1.5).abs() < 1e-12);
        let err = sens.parameter_entry("s", 0).unwrap_err();
        assert!(
            matches!(err, GameError::ParameterNotDifferentiable { .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("p.minimize[0]"), "{err}");
        // Inside an `if` the generated code does not follow it either.
        let err = sens.parameter_entry("g", 0).unwrap_err();
        assert!(err.to_string().contains("q.minimize[0]"), "{err}");
        // The differences of F still work: dx/ds = -r / (1 + s)^2.
        let d = sens.parameter(0.5, |g, v| g.s = v).unwrap();
        assert!((d.dx[0] + 1.0 / 2.25).abs() < 1e-8, "{}", d.dx[0]);
        let err = sens.parameter_entry("q", 0).unwrap_err();
        assert!(matches!(err, GameError::UnknownParameter { .. }), "{err:?}");
        assert!(
            err.to_string().contains("`s` (index 0), `r` (index 0)"),
            "{err}"
        );

        let mut solver = GameSolver::new(Soft { w: 10.0, b: 1.0 });
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver.solve(&w, Start::Cold).unwrap();
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        let err = sens.parameter_entry("w", 0).unwrap_err();
        assert!(err.to_string().contains("penalty weight"), "{err}");
        // The bound `b` is an element's: exact. Quadratic penalty: x = y,
        // 2 (x - 2) + s = 0, s = w (2 x - b): x = (4 + w b) / (2 + 2 w).
        let d = sens.parameter_entry("b", 0).unwrap();
        assert!((d.dx[0] - 10.0 / 22.0).abs() < 1e-10, "{}", d.dx[0]);
    }

    game! {
        /// `%` of a variable (p), of a parameter (q), and inside an `if` (w);
        /// `v` reads only `r`, with no `%`.
        struct Remainders {
            params { t: f64, u: f64, r: f64, c: f64 }
            player p { var x; minimize (x % 3.0 - t) * (x % 3.0 - t); }
            player q { var y; minimize (y - u % 2.0) * (y - u % 2.0); }
            player w {
                var z;
                minimize (z - c) * (z - c) + if c > 0.0 { (z % 5.0) * 0.0 } else { z * 0.0 };
            }
            player v { var s; minimize (s - r) * (s - r); }
        }
    }

    /// num-dual's hyper-dual numbers, which the exact parameter derivatives
    /// run on, have no remainder (it panics): an element with a `%` on its
    /// variables or a parameter is refused with the reason, the others stay
    /// exact, and the differences of `F` give the derivative.
    #[test]
    fn a_remainder_is_refused_not_a_panic() {
        use gne_core::game::GameError;
        let mut solver = GameSolver::new(Remainders {
            t: 0.5,
            u: 3.25,
            r: 0.75,
            c: 0.5,
        });
        let w = SharedWeights::normalized(solver.structure().unwrap());
        let eq = solver
            .solve(&w, Start::Primal(&[0.2, 1.0, 0.4, 0.0]))
            .unwrap();
        assert!(eq.is_solved(), "{:?}", eq.report.status);
        // x = t, y = u mod 2 = 1.25, z = c, s = r.
        for (i, x) in [0.5, 1.25, 0.5, 0.75].into_iter().enumerate() {
            assert!((eq.x[i] - x).abs() < 1e-8, "{:?}", eq.x);
        }
        let mut sens = solver
            .sensitivities(&eq, &SensitivitySettings::default())
            .unwrap();
        for (name, element) in [
            ("t", "p.minimize[0]"),
            ("u", "q.minimize[0]"),
            ("c", "w.minimize[0]"),
        ] {
            let err = sens.parameter_entry(name, 0).unwrap_err();
            assert!(
                matches!(err, GameError::ParameterNotDifferentiable { .. }),
                "{name}: {err:?}"
            );
            assert!(
                err.to_string().contains(element) && err.to_string().contains('%'),
                "{err}"
            );
        }
        assert!((sens.parameter_entry("r", 0).unwrap().dx[3] - 1.0).abs() < 1e-12);
        let d = sens.parameter(0.5, |g, v| g.t = v).unwrap();
        assert!((d.dx[0] - 1.0).abs() < 1e-8, "{:?}", d.dx);
        let d = sens.parameter(3.25, |g, v| g.u = v).unwrap();
        assert!((d.dx[1] - 1.0).abs() < 1e-8, "{:?}", d.dx);
    }

    /// `dx/dA_q` of `Pulled` under each way the budget can bind (hard,
    /// quadratic and exact penalties) against central differences of
    /// re-solves in `A_q`: the weight's right side is read from the
    /// Jacobian, the differences evaluate nothing of it.
    #[test]
    fn weight_derivatives_match_re_solves_for_hard_and_softened_budgets() {
        use gne_core::game::{GameSolverSettings, SharedPenalty};
        let settings = SensitivitySettings::default();
        let (t, a) = (0.8, 2.0);
        for penalty in [
            None,
            Some(SharedPenalty::Quadratic { weight: 10.0 }),
            Some(SharedPenalty::Exact { weight: 5.0 }),
        ] {
            let mut solver_settings = GameSolverSettings::default();
            solver_settings.solver.tolerance = 1e-13;
            let mut solver = GameSolver::with_settings(Pulled { t }, solver_settings);
            solver.soften_shared(penalty).unwrap();
            let structure = solver.structure().unwrap().clone();
            let solve = |solver: &mut GameSolver<Pulled>, a: f64| {
                let w = SharedWeights::per_player(&structure, &[1.0, a]).unwrap();
                let eq = solver.solve(&w, Start::Cold).unwrap();
                assert!(eq.is_solved(), "{penalty:?}, a = {a}");
                eq
            };
            let eq = solve(&mut solver, a);
            assert!(eq.sigma[0] > 1e-3, "{penalty:?}: the budget binds");
            let d = solver
                .sensitivities(&eq, &settings)
                .unwrap()
                .weight(1)
                .unwrap();
            assert!(d.degenerate.is_empty());
            assert!(
                d.dx.iter().any(|v| v.abs() > 1e-2),
                "{penalty:?}: {:?}",
                d.dx
            );
            for h in [1e-3, 1e-4] {
                let (plus, minus) = (solve(&mut solver, a + h), solve(&mut solver, a - h));
                for i in 0..2 {
                    let fd = (plus.x[i] - minus.x[i]) / (2.0 * h);
                    assert!(
                        (d.dx[i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{penalty:?}, h = {h}, x{i}: {} vs {fd}",
                        d.dx[i]
                    );
                }
            }
        }
    }
}

/// The macro decides which methods of a parameter it differentiates by its
/// own list; the runtime type must have each of them, and no more.
#[test]
fn the_macro_differentiates_exactly_the_methods_the_runtime_has() {
    let mut in_macro = gne_macros_codegen::ir::PARAM_METHODS.to_vec();
    let mut in_core = gne_core::parameter::METHODS.to_vec();
    in_macro.sort_unstable();
    in_core.sort_unstable();
    assert_eq!(in_macro, in_core);
}
