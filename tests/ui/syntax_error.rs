use gne_macros::game;

game! {
    pub struct G {
        player p { var x; maximize x; }
    }
}

fn main() {}
