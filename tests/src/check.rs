//! Independent checks of a game: element derivatives against finite
//! differences of element values, and the assembled KKT function `F` and
//! its Jacobian against Lagrangians built from the element values alone.

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{ElementKind, Game, GameStructure, KktRow, KktSystem, SharedWeights};
use gne_core::mcp::Mcp;

/// The values of the variables an element touches.
pub fn local(x: &[f64], vars: &[usize]) -> Vec<f64> {
    vars.iter().map(|&v| x[v]).collect()
}

/// Output values of element `e` at the full point `x`.
pub fn element_values<G: Game>(
    game: &G,
    s: &GameStructure<G::Key>,
    e: usize,
    x: &[f64],
) -> Vec<f64> {
    let el = &s.elements[e];
    let mut out = ElementOutput::new(el.vars.len(), el.outputs);
    game.eval_element(
        &el.key,
        &local(x, &el.vars),
        DerivativeOrder::Value,
        &mut out,
    )
    .unwrap_or_else(|err| panic!("{}: {err}", el.label));
    out.values().to_vec()
}

/// Checks every element's Jacobian and Hessians at `x` against central
/// differences of its values (and of its Jacobian), and that the three
/// evaluation orders agree on the values. Returns the number of elements.
pub fn check_element_derivatives<G: Game>(game: &G, x: &[f64], tol: f64) -> usize {
    let s = game.structure().expect("structure");
    let h = 1e-6;
    for el in &s.elements {
        let (k, m) = (el.vars.len(), el.outputs);
        let x0 = local(x, &el.vars);
        let mut out = ElementOutput::new(k, m);
        game.eval_element(&el.key, &x0, DerivativeOrder::Hessian, &mut out)
            .unwrap();
        let hess = out.clone();
        let mut first = ElementOutput::new(k, m);
        game.eval_element(&el.key, &x0, DerivativeOrder::Gradient, &mut first)
            .unwrap();
        let mut value = ElementOutput::new(k, m);
        game.eval_element(&el.key, &x0, DerivativeOrder::Value, &mut value)
            .unwrap();
        assert_eq!(
            (hess.vars(), hess.outputs()),
            (k, m),
            "{}: K and M",
            el.label
        );
        for c in 0..m {
            let scale = 1.0 + hess.value(c).abs();
            assert!(
                (value.value(c) - hess.value(c)).abs() <= 1e-12 * scale,
                "{}: value orders",
                el.label
            );
            assert!(
                (first.value(c) - hess.value(c)).abs() <= 1e-12 * scale,
                "{}: value orders",
                el.label
            );
        }
        for j in 0..k {
            let mut xp = x0.clone();
            let mut xm = x0.clone();
            xp[j] += h;
            xm[j] -= h;
            let (mut op, mut om) = (ElementOutput::new(k, m), ElementOutput::new(k, m));
            game.eval_element(&el.key, &xp, DerivativeOrder::Gradient, &mut op)
                .unwrap();
            game.eval_element(&el.key, &xm, DerivativeOrder::Gradient, &mut om)
                .unwrap();
            for c in 0..m {
                let fd = (op.value(c) - om.value(c)) / (2.0 * h);
                let ad = hess.jacobian(c, j);
                assert!(
                    (fd - ad).abs() <= tol * (1.0 + ad.abs()),
                    "{}: d out{c} / d var{j}: AD {ad}, FD {fd}",
                    el.label
                );
                assert!(
                    (first.jacobian(c, j) - ad).abs() <= 1e-12 * (1.0 + ad.abs()),
                    "{}: gradient orders",
                    el.label
                );
                for i in 0..k {
                    let fd = (op.jacobian(c, i) - om.jacobian(c, i)) / (2.0 * h);
                    let ad = hess.hessian(c, i, j);
                    assert!(
                        (fd - ad).abs() <= tol * (1.0 + ad.abs()),
                        "{}: d2 out{c} / d var{i} d var{j}: AD {ad}, FD {fd}",
                        el.label
                    );
                }
            }
        }
    }
    s.elements.len()
}

/// Player `p`'s Lagrangian `J_p + mu' h_p + lambda' g_p + (A_p sigma)' s`
/// at `x`, from element values only, with the multipliers read from `z`.
fn lagrangian<G: Game>(
    game: &G,
    s: &GameStructure<G::Key>,
    kkt: &KktSystem<'_, G>,
    weights: &SharedWeights,
    p: usize,
    x: &[f64],
    z: &[f64],
) -> f64 {
    let mut total = 0.0;
    for (e, el) in s.elements.iter().enumerate() {
        if el.kind == (ElementKind::Cost { player: p }) {
            total += element_values(game, s, e, x)[0];
        }
    }
    let layout = kkt.layout();
    for r in layout.mu_range().start..layout.dim() {
        match layout.row(s, r) {
            KktRow::Equality {
                player,
                element,
                output,
            }
            | KktRow::Inequality {
                player,
                element,
                output,
            } if player == p => {
                total += z[r] * element_values(game, s, element, x)[output];
            }
            KktRow::Shared {
                element,
                output,
                shared_row,
            } => {
                let el = &s.elements[element];
                if el.vars.iter().any(|&v| s.owner(v) == Some(p)) {
                    total += weights.weight(p, shared_row)
                        * z[r]
                        * element_values(game, s, element, x)[output];
                }
            }
            _ => {}
        }
    }
    total
}

/// Checks the assembled `F` of the full KKT system at `z` against the
/// Lagrangians and constraints built from element values (finite
/// differences for the stationarity rows), and the Jacobian against finite
/// differences of `F`, entry by entry (entries outside the pattern must be
/// zero). Returns the dimension of `z`.
pub fn check_kkt<G: Game>(game: &G, weights: &SharedWeights, z: &[f64], tol: f64) -> usize {
    let s = game.structure().expect("structure");
    let mut kkt = KktSystem::full(game, &s, weights).expect("kkt system");
    let n = kkt.dim();
    assert_eq!(z.len(), n, "z has the KKT dimension");
    let mut f = vec![0.0; n];
    let mut jac = vec![0.0; kkt.pattern().nnz()];
    kkt.residual_and_jacobian(z, &mut f, &mut jac);
    let layout = kkt.layout().clone();
    let x = layout.primal(z).to_vec();
    let h = 1e-6;
    for r in 0..n {
        let expected = match layout.row(&s, r) {
            KktRow::Stationarity { player, var } => {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[var] += h;
                xm[var] -= h;
                (lagrangian(game, &s, &kkt, weights, player, &xp, z)
                    - lagrangian(game, &s, &kkt, weights, player, &xm, z))
                    / (2.0 * h)
            }
            KktRow::Equality {
                element, output, ..
            } => element_values(game, &s, element, &x)[output],
            KktRow::Inequality {
                element, output, ..
            }
            | KktRow::Shared {
                element, output, ..
            } => -element_values(game, &s, element, &x)[output],
        };
        assert!(
            (f[r] - expected).abs() <= tol * (1.0 + expected.abs()),
            "F[{r}] ({:?}): assembled {}, from the elements {expected}",
            layout.row(&s, r),
            f[r]
        );
    }
    // J against finite differences of F.
    let pattern = kkt.pattern().clone();
    for col in 0..n {
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[col] += h;
        zm[col] -= h;
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        kkt.residual(&zp, &mut fp);
        kkt.residual(&zm, &mut fm);
        for row in 0..n {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            let ad = pattern.position(row, col).map_or(0.0, |at| jac[at]);
            assert!(
                (fd - ad).abs() <= tol * (1.0 + ad.abs()),
                "J[{row}, {col}]: assembled {ad}, finite differences {fd} (in pattern: {})",
                pattern.position(row, col).is_some()
            );
        }
    }
    n
}

/// A deterministic pseudo-random number in `[lo, hi)` (SplitMix64), so that
/// test points are reproducible without a dependency.
pub struct Points(u64);

impl Points {
    /// A generator with seed `seed`.
    pub fn new(seed: u64) -> Self {
        Points(seed)
    }

    /// The next number in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` numbers in `[lo, hi)`.
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}
