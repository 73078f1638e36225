//! Cost of the racing model on the game's hot path: one RK4 stage of the
//! bicycle on the L-track, in `f64` and under the dual numbers
//! `gne_core::element::evaluate` seeds (14 variables: `x_k`, `u_k`, `x_{k+1}`).
//!
//! `naive` is the textbook evaluation for comparison: every logistic and
//! softplus term of the unrolled track (three laps) in dual arithmetic, and
//! `tan`/`atan`/`sin` of duals for the slip angle.

use criterion::{Criterion, criterion_group, criterion_main};
use gne_core::element::{DerivativeOrder, ElementFn, ElementOutput, evaluate};
use gne_examples::bicycle::{GAME_DT, initial_state, rk4_step};
use gne_examples::track::Track;
use num_dual::{Dual2SVec64, DualNum, DualSVec64};
use std::hint::black_box;

const K: usize = 14;

fn seeded2(z: &[f64; K]) -> [Dual2SVec64<K>; K] {
    std::array::from_fn(|i| Dual2SVec64::<K>::from_re(z[i]).derivative(i))
}

fn seeded1(z: &[f64; K]) -> [DualSVec64<K>; K] {
    std::array::from_fn(|i| DualSVec64::<K>::from_re(z[i]).derivative(i))
}

fn point(track: &Track) -> [f64; K] {
    // Near the first join, turning: the window holds a couple of joins.
    let b = track.boundaries()[0];
    let mut x = initial_state(track, b - 0.1, 0.2, 2.2);
    x[1] = 0.1;
    let next = rk4_step(track, &x, &[0.5, 0.2], GAME_DT);
    let mut z = [0.0; K];
    z[..6].copy_from_slice(&x);
    z[6] = 0.5;
    z[7] = 0.2;
    z[8..].copy_from_slice(&next);
    z
}

/// The dynamics element of the game: `x_{k+1} - rk4(x_k, u_k)`.
struct Dynamics<'a>(&'a Track);

impl ElementFn<K, 6> for Dynamics<'_> {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; K]) -> [D; 6] {
        let x = [v[0], v[1], v[2], v[3], v[4], v[5]];
        let f = rk4_step(self.0, &x, &[v[6], v[7]], GAME_DT);
        std::array::from_fn(|c| v[8 + c] - f[c])
    }
}

/// Textbook evaluation, for comparison only.
struct Naive {
    joins: Vec<(f64, f64)>,
    k_left: f64,
    f0: f64,
    w: f64,
}

impl Naive {
    fn new(track: &Track) -> Self {
        let segs = track.segments();
        let n = segs.len();
        let l = track.length();
        let mut joins = Vec::new();
        for lap in -1..=1 {
            let mut acc = 0.0;
            for i in 0..n {
                let jump = segs[i].curvature() - segs[(i + n - 1) % n].curvature();
                if jump != 0.0 {
                    joins.push((acc + lap as f64 * l, jump));
                }
                acc += segs[i].length;
            }
        }
        let mut me = Self {
            joins,
            k_left: segs[n - 1].curvature(),
            f0: 0.0,
            w: track.smoothing_width(),
        };
        me.f0 = me.big_f(0.0f64);
        me
    }

    fn big_f<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        let mut f = s * self.k_left;
        for &(b, j) in &self.joins {
            let z = (s - b) * (1.0 / self.w);
            let sp = if z.re() >= 0.0 {
                z + (-z).exp().ln_1p()
            } else {
                z.exp().ln_1p()
            };
            f += sp * (j * self.w);
        }
        f
    }

    fn kappa<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        let mut k = D::from(self.k_left);
        for &(b, j) in &self.joins {
            let z = (s - b) * (1.0 / self.w);
            k += ((-z).exp() + 1.0).recip() * j;
        }
        k
    }

    fn rhs<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 6], u: &[D; 2]) -> [D; 6] {
        let beta = (u[1].tan() * 0.5).atan();
        let kappa = self.kappa(x[2]);
        let theta = self.big_f(x[2]) - self.f0;
        let s_dot = x[0] * (x[1] + beta).cos() / (D::from(1.0) - x[3] * kappa);
        [
            u[0],
            x[0] / 0.13 * beta.sin() - kappa * s_dot,
            s_dot,
            x[0] * (x[1] + beta).sin(),
            x[0] * (theta + x[1] + beta).cos(),
            x[0] * (theta + x[1] + beta).sin(),
        ]
    }

    fn rk4<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 6], u: &[D; 2], dt: f64) -> [D; 6] {
        let add =
            |x: &[D; 6], k: &[D; 6], h: f64| -> [D; 6] { std::array::from_fn(|c| x[c] + k[c] * h) };
        let k1 = self.rhs(x, u);
        let k2 = self.rhs(&add(x, &k1, dt / 2.0), u);
        let k3 = self.rhs(&add(x, &k2, dt / 2.0), u);
        let k4 = self.rhs(&add(x, &k3, dt), u);
        std::array::from_fn(|c| x[c] + (k1[c] + k2[c] * 2.0 + k3[c] * 2.0 + k4[c]) * (dt / 6.0))
    }
}

fn bench_model(c: &mut Criterion) {
    let track = Track::l_track();
    let z = point(&track);
    let x: [f64; 6] = std::array::from_fn(|i| z[i]);
    let u = [z[6], z[7]];
    let d2 = seeded2(&z);
    let d1 = seeded1(&z);
    let (x2, u2) = ([d2[0], d2[1], d2[2], d2[3], d2[4], d2[5]], [d2[6], d2[7]]);
    let (x1, u1) = ([d1[0], d1[1], d1[2], d1[3], d1[4], d1[5]], [d1[6], d1[7]]);
    let naive = Naive::new(&track);

    let mut g = c.benchmark_group("rk4_step");
    g.bench_function("f64", |b| {
        b.iter(|| rk4_step(&track, black_box(&x), black_box(&u), GAME_DT))
    });
    g.bench_function("DualSVec64<14>", |b| {
        b.iter(|| rk4_step(&track, black_box(&x1), black_box(&u1), GAME_DT))
    });
    g.bench_function("Dual2SVec64<14>", |b| {
        b.iter(|| rk4_step(&track, black_box(&x2), black_box(&u2), GAME_DT))
    });
    // Only x_k and u_k feed the step: an element over those 8 variables.
    let d8: [Dual2SVec64<8>; 8] =
        std::array::from_fn(|i| Dual2SVec64::<8>::from_re(z[i]).derivative(i));
    let (x8, u8) = ([d8[0], d8[1], d8[2], d8[3], d8[4], d8[5]], [d8[6], d8[7]]);
    g.bench_function("Dual2SVec64<8>", |b| {
        b.iter(|| rk4_step(&track, black_box(&x8), black_box(&u8), GAME_DT))
    });
    g.bench_function("naive f64", |b| {
        b.iter(|| naive.rk4(black_box(&x), black_box(&u), GAME_DT))
    });
    g.bench_function("naive Dual2SVec64<14>", |b| {
        b.iter(|| naive.rk4(black_box(&x2), black_box(&u2), GAME_DT))
    });
    g.finish();

    let mut g = c.benchmark_group("dynamics element (evaluate)");
    let element = Dynamics(&track);
    let mut out = ElementOutput::new(K, 6);
    for (name, order) in [
        ("value", DerivativeOrder::Value),
        ("gradient", DerivativeOrder::Gradient),
        ("hessian", DerivativeOrder::Hessian),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| evaluate(&element, black_box(&z), order, &mut out).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("curvature_and_heading");
    let s = z[2];
    g.bench_function("f64", |b| {
        b.iter(|| track.curvature_and_heading(black_box(s)))
    });
    g.bench_function("Dual2SVec64<14>", |b| {
        b.iter(|| track.curvature_and_heading(black_box(d2[2])))
    });
    g.bench_function("naive Dual2SVec64<14>", |b| {
        b.iter(|| (naive.kappa(black_box(d2[2])), naive.big_f(black_box(d2[2]))))
    });
    g.finish();
}

criterion_group!(benches, bench_model);
criterion_main!(benches);
