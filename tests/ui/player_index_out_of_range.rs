use gne_macros::game;

game! {
    pub struct G {
        players car[i] for i in 0..2 {
            var x;
            minimize -x + car[i + 1].x;
        }
    }
}

fn main() {}
