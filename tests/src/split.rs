//! One game written twice: [`Split`] with constraints whose one side is a
//! bare decision-variable reference (the macro evaluates those with dual
//! numbers over the other variables only, adding the reference linearly),
//! and [`Unsplit`] with every such reference passed through [`same`] (or a
//! vector spelled out as an array of its components), which hides it from
//! the macro, so that each element is evaluated with every variable dual. Everything else is identical: their elements must agree.
//!
//! Every form the split handles appears once: a whole vector on the left
//! and on the right of `==`, a constant component, a scalar, negated
//! references, `<=` and `>=`, a shared constraint, and a bare reference on
//! both sides.

use gne_core::num_dual::DualNum;
use gne_macros::game;

use crate::racing::{Track, rk4_step};

/// The identity: a reference passed through it is no longer bare.
pub fn same<T: Copy>(v: T) -> T {
    v
}

/// A nonlinear function of one position and the other car's, for the
/// shared constraint.
pub fn gap<D: DualNum<Primitive = f64> + Copy>(a: D, b: D) -> D {
    (a - b).sin() * 0.5
}

game! {
    /// Two cars with split-able constraints of every form.
    pub struct Split {
        params { horizon: usize, dt: f64, init: [[f64; 6]; 2], track: Track }
        players car[i] for i in 0..2 {
            state x: [6] over 0..=horizon, x[0] = init[i];
            input u: [2] over 0..horizon;
            var w;
            minimize {
                -x[horizon][2] + w * w;
                for k in 0..horizon { u[k][0] * u[k][0] + u[k][1] * u[k][1] }
            }
            subject_to {
                for k in 0..horizon - 1 { x[k + 1] == rk4_step(&track, &x[k], &u[k], dt); }
                rk4_step(&track, &x[horizon - 1], &u[horizon - 1], dt) == x[horizon];
                for k in 0..horizon { u[k][0] * u[k][1] + x[k][2].sin() <= -x[k + 1][3]; }
                w >= x[horizon][0] * x[horizon][0];
                -w <= u[0][0].cos();
                for k in 1..horizon { x[k][1] == -(x[k + 1][0] * x[k][0]); }
                (-(x[1][4])) >= x[1][5] * x[1][3];
                x[1][5] <= x[2][5];
            }
        }
        shared {
            for k in 1..=horizon { car[0].x[k][4] >= gap(car[1].x[k][4], car[0].x[k][5]); }
        }
    }
}

game! {
    /// [`Split`] with the bare references hidden in [`same`].
    pub struct Unsplit {
        params { horizon: usize, dt: f64, init: [[f64; 6]; 2], track: Track }
        players car[i] for i in 0..2 {
            state x: [6] over 0..=horizon, x[0] = init[i];
            input u: [2] over 0..horizon;
            var w;
            minimize {
                -x[horizon][2] + w * w;
                for k in 0..horizon { u[k][0] * u[k][0] + u[k][1] * u[k][1] }
            }
            subject_to {
                for k in 0..horizon - 1 {
                    [x[k + 1][0], x[k + 1][1], x[k + 1][2], x[k + 1][3], x[k + 1][4], x[k + 1][5]]
                        == rk4_step(&track, &x[k], &u[k], dt);
                }
                rk4_step(&track, &x[horizon - 1], &u[horizon - 1], dt)
                    == [x[horizon][0], x[horizon][1], x[horizon][2], x[horizon][3], x[horizon][4], x[horizon][5]];
                for k in 0..horizon { u[k][0] * u[k][1] + x[k][2].sin() <= -same(x[k + 1][3]); }
                same(w) >= x[horizon][0] * x[horizon][0];
                -same(w) <= u[0][0].cos();
                for k in 1..horizon { same(x[k][1]) == -(x[k + 1][0] * x[k][0]); }
                (-(same(x[1][4]))) >= x[1][5] * x[1][3];
                same(x[1][5]) <= same(x[2][5]);
            }
        }
        shared {
            for k in 1..=horizon { same(car[0].x[k][4]) >= gap(car[1].x[k][4], car[0].x[k][5]); }
        }
    }
}
