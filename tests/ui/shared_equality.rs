use gne_macros::game;

game! {
    pub struct G {
        player car1 { var x; minimize x * x; }
        player car2 { var x; minimize x * x; }
        shared { car1.x == car2.x; }
    }
}

fn main() {}
