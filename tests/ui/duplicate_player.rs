use gne_macros::game;

game! {
    pub struct G {
        player car { var x; minimize x * x; }
        player car { var y; minimize y * y; }
    }
}

fn main() {}
