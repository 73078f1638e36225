use gne_macros::game;

game! {
    pub struct G {
        player car1 {
            var x;
            minimize -x + car2.x;
            subject_to { x <= car2.x + 1.0; }
        }
        player car2 { var x; minimize -x + car1.x; }
    }
}

fn main() {}
