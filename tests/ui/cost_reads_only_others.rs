use gne_macros::game;

// A cost term that reads none of its own player's variables has no gradient
// in them: it cannot change that player's decisions.
game! {
    pub struct G {
        player a { var x; minimize { x * x; b.y * b.y; } }
        player b { var y; minimize y * y - a.x * y; }
        players car[i] for i in 0..2 {
            var x; var v;
            minimize {
                -x + car[1 - i].x + v * v;
                car[1 - i].x * car[1 - i].x;
                car[1].x;
            }
        }
    }
}

fn main() {}
