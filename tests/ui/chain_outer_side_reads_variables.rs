use gne_macros::game;

game! {
    pub struct G {
        player p { var x; var v; minimize x * x + v; subject_to { x <= v <= 3.0; } }
    }
}

fn main() {}
