use gne_macros::game;

game! {
    pub struct G {
        params { a: f64 }
        player p { var x; minimize { x * x; a * 2.0; } subject_to { a <= 1.0; } }
    }
}

fn main() {}
