use gne_macros::game;

game! {
    pub struct G {
        player p { var x; minimize x * x; subject_to { x < 1.0; } }
    }
}

fn main() {}
