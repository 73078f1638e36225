use gne_macros::game;

game! {
    pub struct G {
        params { a: f64 }
    }
}

fn main() {}
