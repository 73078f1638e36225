use gne_macros::game;

// A syntax error in one block does not hide the errors of the others, and
// references to a player whose block is broken are not reported again.
game! {
    pub struct G {
        params { dt: f64 }
        player car1 { var x; maximize x; }
        player car2 { var x; minimize x * car1.x + y; }
        shared soft(quadratic) { car1.x <= car2.x; }
        shared { car2.x <= car3.x; }
    }
}

fn main() {}
