use gne_macros::game;

game! {
    pub struct G {
        player p { var x: [3]; minimize x; }
    }
}

fn main() {}
