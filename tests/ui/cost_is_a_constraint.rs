use gne_macros::game;

game! {
    pub struct G {
        player p { var x; minimize x <= 1.0; }
    }
}

fn main() {}
