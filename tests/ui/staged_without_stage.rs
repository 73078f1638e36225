use gne_macros::game;

game! {
    pub struct G {
        params { horizon: usize }
        player p {
            input u over 0..horizon;
            minimize u * u;
        }
    }
}

fn main() {}
