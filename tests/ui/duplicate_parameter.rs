use gne_macros::game;

game! {
    pub struct G {
        params { dt: f64, horizon: usize, dt: f64 }
        player p { var x; minimize x * dt; }
    }
}

fn main() {}
