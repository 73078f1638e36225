//! A game with soft shared constraints: the three-car game of
//! `gne_examples::games::three_cars` with its lane constraint as a
//! penalty (see `tests/tests/soft_shared.rs`).

use gne_macros::game;

game! {
    /// The three-car game with the lane constraint as a penalty of weight `w`,
    /// quadratic or exact as `exact` says: the relaxed form of the game.
    pub struct SoftThreeCars {
        params {
            /// Initial positions of the three cars.
            x0: [f64; 3],
            /// Time step.
            dt: f64,
            /// Weight of the quadratic lane penalty.
            w: f64,
            /// Weight of the exact penalty on the (always satisfied) gap to
            /// a far wall.
            wall: f64,
        }
        player car1 {
            var x; var v;
            minimize -x + car2.x + v * v / 2.0;
            subject_to { x == x0[0] + v * dt; }
        }
        player car2 {
            var x; var v;
            minimize -x + car1.x + v * v / 2.0;
            subject_to { x == x0[1] + v * dt; }
        }
        player car3 {
            var x; var v;
            minimize -car1.x + car2.x + v * v / 2.0;
            subject_to { x == x0[2] + v * dt; }
        }
        shared { car1.x <= car3.x + 100.0; }
        shared soft(quadratic = w) { car2.x <= car3.x; }
        shared soft(exact = wall * 2.0) { car1.x + car2.x <= 50.0; }
    }
}
