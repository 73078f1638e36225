use gne_macros::game;

game! {
    pub struct G {
        player p {
            var x: [2]; var y: [2];
            minimize x[0] * x[0] + y[1];
            subject_to { x <= y; }
        }
    }
}

fn main() {}
