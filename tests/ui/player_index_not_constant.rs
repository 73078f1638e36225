use gne_macros::game;

game! {
    pub struct G {
        params { n: usize }
        players car[i] for i in 0..2 {
            var x;
            minimize x * x;
        }
        shared { for j in 0..n { car[j].x <= 1.0; } }
    }
}

fn main() {}
