//! What the generated code costs: building the racing game's structure,
//! evaluating all its elements to second order, and assembling its KKT
//! residual and Jacobian, at the spec's horizon `N = 10`.
//!
//! `cargo bench -p gne-tests --bench elements`

use criterion::{Criterion, criterion_group, criterion_main};
use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{Game, KktSystem, SharedWeights};
use gne_core::mcp::Mcp;
use gne_tests::racing::{Racing, Track};

fn racing() -> Racing {
    Racing {
        horizon: 10,
        dt: 0.1,
        beta_u: 0.1,
        d_safe: 0.4,
        v_max: [3.0, 3.0],
        init: [
            [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
            [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
        ],
        track: Track { kappa: 1.0 / 1.2 },
    }
}

fn bench(c: &mut Criterion) {
    let game = racing();
    c.bench_function("racing_n10_structure", |b| {
        b.iter(|| game.structure().unwrap())
    });

    let s = game.structure().unwrap();
    let x: Vec<f64> = (0..s.num_vars())
        .map(|v| 0.1 + 0.01 * (v % 17) as f64)
        .collect();
    let mut out = ElementOutput::new(14, 6);
    let mut local = [0.0; 14];
    c.bench_function("racing_n10_all_elements_hessian", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for e in &s.elements {
                for (l, &v) in local.iter_mut().zip(&e.vars) {
                    *l = x[v];
                }
                game.eval_element(
                    &e.key,
                    &local[..e.vars.len()],
                    DerivativeOrder::Hessian,
                    &mut out,
                )
                .unwrap();
                sum += out.value(0);
            }
            sum
        })
    });

    let w = SharedWeights::normalized(&s);
    let mut kkt = KktSystem::full(&game, &s, &w).unwrap();
    let mut z = vec![0.5; kkt.dim()];
    z[..x.len()].copy_from_slice(&x);
    let mut f = vec![0.0; kkt.dim()];
    let mut jac = vec![0.0; kkt.pattern().nnz()];
    c.bench_function("racing_n10_kkt_residual_and_jacobian", |b| {
        b.iter(|| kkt.residual_and_jacobian(&z, &mut f, &mut jac))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
