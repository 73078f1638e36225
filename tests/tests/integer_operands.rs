//! Integers (loop variables, the player index, integer parameters) next to
//! a float or a dual number are converted to `f64` by `game!` (`k * x[k]`
//! is `x[k] * (k as f64)`), and arithmetic of integer literals next to one
//! is float arithmetic (`1 / 2 * x` is `x * 0.5`).

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::Game;
use gne_macros::game;
use gne_tests::check::{Points, check_element_derivatives, local};

game! {
    /// Every way an integer meets a float or a dual number.
    pub struct Ints {
        params { n: usize, dt: f64, w: [f64; 2] }
        players car[i] for i in 0..2 {
            var x over 0..3;
            minimize {
                for k in 0..3 { k * x[k] + x[k] * k }
                for k in 0..3 { (i + 1) * dt * x[k] }
                n - x[0];
                x[1] / n - -i * x[1];
                1 / 2 * x[2] * (w[i] + i);
            }
            subject_to {
                for k in 0..3 { x[k] <= k + n; }
                for k in 1..3 { x[k] - x[k - 1] >= -k * dt; }
            }
        }
    }
}

fn ints() -> Ints {
    Ints {
        n: 4,
        dt: 0.25,
        w: [1.5, -2.0],
    }
}

#[test]
fn integers_next_to_floats_are_floats() {
    let game = ints();
    let s = game.structure().unwrap();
    s.validate().unwrap();
    let (n, dt) = (game.n as f64, game.dt);
    let mut pts = Points::new(7);
    let point = pts.vec(s.num_vars(), -1.0, 1.0);
    let mut out = ElementOutput::new(2, 2);
    for e in &s.elements {
        let v = local(&point, &e.vars);
        game.eval_element(&e.key, &v, DerivativeOrder::Value, &mut out)
            .unwrap();
        let want = match e.key {
            IntsKey::CarMinimize0 { k, .. } => 2.0 * k as f64 * v[0],
            IntsKey::CarMinimize1 { i, .. } => (i + 1) as f64 * dt * v[0],
            IntsKey::CarMinimize2 { .. } => n - v[0],
            IntsKey::CarMinimize3 { i } => v[0] / n + i as f64 * v[0],
            IntsKey::CarMinimize4 { i } => 0.5 * v[0] * (game.w[i] + i as f64),
            // x[k] - x[k - 1] >= -k dt  ->  -k dt - (x[k] - x[k - 1]) <= 0
            IntsKey::CarSubjectTo1 { k, .. } => -(k as f64) * dt - (v[0] - v[1]),
        };
        assert!(
            (out.value(0) - want).abs() < 1e-15,
            "{}: {} vs {want}",
            e.label,
            out.value(0)
        );
    }
    assert!(check_element_derivatives(&game, &point, 1e-6) > 0);
    // `x[k] <= k + n` is a bound of every stage.
    for p in ["car[0]", "car[1]"] {
        let x = s.block(p, "x").unwrap();
        for k in 0..3 {
            let v = x.index(k, 0).unwrap();
            assert_eq!(s.upper[v], k as f64 + n, "{p}.x[{k}]");
        }
    }
}
