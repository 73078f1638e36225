use gne_macros::game;

game! {
    pub struct G {
        players car[i] for i in 0..2 {
            var x;
            minimize -x + car[0].x * 2.0;
        }
    }
}

fn main() {}
