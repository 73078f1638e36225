use gne_macros::game;

game! {
    pub struct G {
        player p { var x: [3]; var y: [2]; minimize x[0] + y[0]; subject_to { x == y; } }
    }
}

fn main() {}
