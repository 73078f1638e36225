use gne_macros::game;

game! {
    pub struct G {
        params { w: f64 }
        player a { var x; minimize x * x; }
        player b { var y; minimize y * y; }
        shared soft(exact = w) { a.x + b.y <= 1.0; b.y <= 3.0; }
    }
}

fn main() {}
