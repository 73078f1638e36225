use gne_macros::game;

game! {
    pub struct G {
        player car1 { var x; minimize x * x; }
        player car2 { var x; subject_to { x <= 1.0; } }
    }
}

fn main() {}
