use gne_macros::game;

game! {
    pub struct G {
        params { horizon: usize }
        player p {
            var q: [3];
            state x: [6] over 0..=horizon;
            minimize q[3] * q[0] + x[1][6];
        }
    }
}

fn main() {}
