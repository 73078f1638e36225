use gne_macros::game;

game! {
    pub struct G {
        params { dt: f64 }
        player p { var dt; minimize dt * dt; }
    }
}

fn main() {}
