use gne_core::num_dual::DualNum;
use gne_macros::game;

fn step<D: DualNum<Primitive = f64> + Copy>(x: &[D; 2], u: D) -> [D; 3] {
    [x[0] + u, x[1], x[0]]
}

// A type error in the user's own code is reported at the user's tokens.
game! {
    pub struct G {
        params { horizon: usize }
        player p {
            state x: [2] over 0..=horizon;
            input u over 0..horizon;
            minimize { for k in 0..horizon { u[k] * u[k] } }
            subject_to { for k in 0..horizon { x[k + 1] == step(&x[k], u[k]); } }
        }
    }
}

fn main() {}
