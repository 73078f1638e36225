use gne_macros::game;

game! {
    pub struct G {
        players car[i] for i in 0..2 { var x; minimize x * x; }
        shared { car.x <= 1.0; }
    }
}

fn main() {}
