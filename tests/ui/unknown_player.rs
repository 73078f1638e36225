use gne_macros::game;

game! {
    pub struct G {
        player car1 { var x; minimize -x + cra2.x; }
        player car2 { var x; minimize -x + car1.x; }
    }
}

fn main() {}
