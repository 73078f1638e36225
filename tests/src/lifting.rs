//! A game whose cost terms exercise the f64/dual rule: constants on either
//! side of every operator, integer literals next to floats, parameters of
//! every kind, method calls, casts and vector variables.

use gne_macros::game;

game! {
    /// One player with cost terms written every which way.
    pub struct Lifting {
        params { a: f64, n: usize, c: [f64; 2] }
        player q {
            var x;
            var p: [2];
            minimize {
                2.0 * x;
                a - x;
                1.0 / (x + 3.0);
                3 * x * x / 2;
                c[0] * p[0] + c[1] * p[1];
                (a + 1.0) * p[1] * x;
                (n as f64) * x;
                -(a * p[0]);
                x.powi(2) * a + p[0].sin();
                p[1].exp() - 2.0 * a;
                a * 2 - p[0] / a;
                2.0 * a * x - 1.0;
            }
            subject_to {
                1.0 - x * x >= -p[0];
                p[0] + p[1] == 2.0 * x;
                p == [a, 0.5];
            }
        }
    }
}
