use gne_macros::game;

game! {
    pub struct G {
        player p { var x; minimize x * x; subject_to { 1.0 <= x >= 2.0; } }
    }
}

fn main() {}
