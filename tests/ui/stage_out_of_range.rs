use gne_macros::game;

game! {
    pub struct G {
        params { horizon: usize }
        player p {
            state x: [2] over 0..=10;
            input u over 0..horizon;
            minimize x[11][0] * x[11][0];
            subject_to {
                for k in 0..horizon { u[k + 1] <= 1.0; }
            }
        }
    }
}

fn main() {}
