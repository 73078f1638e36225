use gne_macros::game;

game! {
    pub struct G {
        player p { var x; var v, x; minimize x * x + v * v; }
    }
}

fn main() {}
