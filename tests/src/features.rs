//! Games that exercise the rest of the language: staged scalars, runtime
//! component indices, bounds from parameter arrays, fixed variables,
//! chained constraints that are elements, bounds in `shared`, and the
//! runtime checks of stage indices and of references that may coincide.

use gne_macros::game;

game! {
    /// One player with every kind of variable, one that follows it.
    pub struct Features {
        params { n: usize, m: usize, lim: [f64; 3], target: f64, offset: usize }
        player a {
            state x: [3] over 0..=n, x[0] = [0.0, 0.5, 1.0];
            input s over 0..n;
            var c;
            minimize {
                for k in 1..=n { for j in 0..3 { (x[k][j] - target) * (x[k][j] - target) } }
                for k in 0..n { s[k] * s[k] }
                c * c + x[m][1] * x[n][2];
            }
            subject_to {
                for k in 0..n { x[k + 1][0] == x[k][0] + s[k]; }
                for k in 1..=n { for j in 0..3 { -lim[j] <= x[k][j] <= lim[j]; } }
                c == 2.0;
                for k in 0..n { -1.0 <= s[k] + c <= 1.0; }
                x[offset + 1][1] <= 0.25;
            }
        }
        player b { var y; minimize (y - a.c) * (y - a.c); }
        shared { b.y <= 3.0; a.c + b.y <= 10.0; }
    }
}

game! {
    /// Two stage references that coincide when `m == n`: the element would
    /// read a variable twice, which the structure reports.
    pub struct Coincide {
        params { m: usize, n: usize }
        player a {
            state x: [2] over 0..=3;
            minimize { x[m][0] * x[n][0] + x[m][1]; x[m][0] * x[n][1]; }
        }
    }
}

game! {
    /// `x[m]` and `x[n]` read different components: they never name the
    /// same variable, even when `m == n`.
    pub struct Disjoint {
        params { m: usize, n: usize }
        player a {
            state x: [2] over 0..=3;
            minimize x[m][0] * x[n][1];
        }
    }
}
