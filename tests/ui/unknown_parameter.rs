use gne_macros::game;

game! {
    pub struct G {
        params { horizon: usize }
        player p {
            var u: [2] over 0..horizon;
            minimize { for k in 0..horizn { u[k][0] * u[k][0] } }
        }
    }
}

fn main() {}
