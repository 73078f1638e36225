use gne_macros::game;

game! {
    pub struct G {
        params { dt: f64 }
        player p {
            var u: [2] over 0..4;
            minimize { for dt in 0..4 { u[dt][0] * u[dt][0] } }
        }
    }
}

fn main() {}
