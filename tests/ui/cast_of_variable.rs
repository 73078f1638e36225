use gne_macros::game;

game! {
    pub struct G {
        player p { var x; minimize (x as f64) * 2.0; }
    }
}

fn main() {}
