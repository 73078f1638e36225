use gne_macros::game;

game! {
    pub struct G {
        player p { var x; minimize x * y; }
    }
}

fn main() {}
