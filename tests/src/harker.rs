//! Harker's game (Harker 1991; Facchinei and Kanzow 2007; specs/examples.md).

use gne_macros::game;

game! {
    /// Two players, one variable each, a shared capacity.
    pub struct Harker {
        params {
            /// Capacity of the shared constraint `x_1 + x_2 <= capacity` (15).
            capacity: f64,
        }
        player p1 {
            var x;
            minimize x * x + 8.0 / 3.0 * x * p2.x - 34.0 * x;
            subject_to { 0.0 <= x <= 10.0; }
        }
        player p2 {
            var x;
            minimize x * x + 5.0 / 4.0 * p1.x * x - 24.25 * x;
            subject_to { 0 <= x; x <= 10; }
        }
        shared { p1.x + p2.x <= capacity; }
    }
}
