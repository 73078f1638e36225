use gne_macros::game;

game! {
    pub struct G {
        params { t: f64, a: f64 }
        player p {
            var x;
            minimize { (x - t) ^ 2; a * x ^ 2; }
            subject_to { x ^ 0.5 <= 1.0; }
        }
    }
}

fn main() {}
