//! Three cars on two lanes (paper, section "A simple example"; specs/examples.md).

use gne_macros::game;

game! {
    /// Three cars on two lanes (paper, section "A simple example").
    pub struct ThreeCars {
        params {
            /// Initial positions of the three cars.
            x0: [f64; 3],
            /// Time step.
            dt: f64,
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
        shared { car2.x <= car3.x; }
    }
}
