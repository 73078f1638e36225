//! The Fischer-Burmeister reformulation `Phi(z) = 0` of an MCP, by bound
//! type, and an element `H = diag(alpha) + diag(beta) J` of its generalized
//! Jacobian.
//!
//! Internally the solver works with the *positive* convention
//! `fb(a, b) = a + b - sqrt(a^2 + b^2) = -phi(a, b)`, i.e. it stores `-Phi`.
//! The merit `|Phi|^2 / 2` and the Newton step `H d = -Phi` are unchanged by
//! the sign, but with this convention `alpha, beta >= 0` for every row, so
//! the proximal term `H + mu I` regularises in the right direction (for a
//! `P0` Jacobian, `diag(alpha) + mu I + diag(beta) J` is nonsingular).
//!
//! Rows by bound type (with `fb` as above; `F` is `F(z)`):
//! - free: `F`
//! - lower only: `fb(z - l, F)`
//! - upper only: `-fb(u - z, -F)`
//! - both: `fb(z - l, -fb(u - z, -F))`
//! - fixed: `z - l`

use crate::mcp::JacobianPattern;

/// The bound type of one variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BoundKind {
    Free,
    Lower,
    Upper,
    Both,
    Fixed,
}

impl BoundKind {
    /// Classifies finite / infinite bounds (already validated: `l <= u`).
    pub(crate) fn of(lower: f64, upper: f64) -> Self {
        match (lower.is_finite(), upper.is_finite()) {
            (false, false) => BoundKind::Free,
            (true, false) => BoundKind::Lower,
            (false, true) => BoundKind::Upper,
            (true, true) if lower == upper => BoundKind::Fixed,
            (true, true) => BoundKind::Both,
        }
    }

    /// A finite lower bound below the upper one.
    pub(crate) fn has_lower(self) -> bool {
        matches!(self, BoundKind::Lower | BoundKind::Both)
    }

    /// A finite upper bound above the lower one.
    pub(crate) fn has_upper(self) -> bool {
        matches!(self, BoundKind::Upper | BoundKind::Both)
    }
}

/// `sqrt(a^2 + b^2)`. The squares are summed directly when that sum can
/// neither overflow nor lose digits to underflow (every racing row), and
/// `f64::hypot` is called otherwise, so infinities and NaN behave as there.
/// `hypot` alone was 3-5% of a racing solve.
#[inline]
fn norm2d(a: f64, b: f64) -> f64 {
    let sum = a * a + b * b;
    if sum > 1e-290 && sum < 1e290 {
        sum.sqrt()
    } else {
        a.hypot(b)
    }
}

/// The (penalized) Fischer-Burmeister function in the positive convention:
/// `lambda (a + b - sqrt(a^2 + b^2)) + (1 - lambda) max(a, 0) max(b, 0)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NcpFunction {
    pub(crate) lambda: f64,
}

impl NcpFunction {
    /// The value, computed without cancellation: for `a + b > 0`,
    /// `a + b - r = 2ab / (a + b + r)`.
    #[inline]
    pub(crate) fn value(self, a: f64, b: f64) -> f64 {
        let r = norm2d(a, b);
        let s = a + b;
        let fb = if s > 0.0 {
            2.0 * a * b / (s + r)
        } else {
            s - r
        };
        if self.lambda == 1.0 {
            fb
        } else {
            self.lambda * fb + (1.0 - self.lambda) * a.max(0.0) * b.max(0.0)
        }
    }

    /// Partial derivatives `(d/da, d/db)`, both in `[0, 2]` (plus the
    /// penalty's nonnegative part); `None` at the kink `a = b = 0`.
    #[inline]
    pub(crate) fn partials(self, a: f64, b: f64) -> Option<(f64, f64)> {
        let r = norm2d(a, b);
        if r == 0.0 {
            return None;
        }
        let (mut pa, mut pb) = (1.0 - a / r, 1.0 - b / r);
        if self.lambda != 1.0 {
            let penalty = 1.0 - self.lambda;
            pa = self.lambda * pa + if a > 0.0 { penalty * b.max(0.0) } else { 0.0 };
            pb = self.lambda * pb + if b > 0.0 { penalty * a.max(0.0) } else { 0.0 };
        }
        Some((pa, pb))
    }

    /// The limit of the partials at `(0, 0)` approached along `(da, db)`
    /// (the penalty's gradient vanishes there). A zero direction gives the
    /// symmetric element `1 - 1/sqrt(2)`.
    #[inline]
    pub(crate) fn directional_partials(self, da: f64, db: f64) -> (f64, f64) {
        let s = norm2d(da, db);
        let (pa, pb) = if s > 0.0 && s.is_finite() {
            (1.0 - da / s, 1.0 - db / s)
        } else {
            let c = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
            (c, c)
        };
        (self.lambda * pa, self.lambda * pb)
    }
}

/// Bounds and bound types of the problem being solved, and the positive
/// row scaling `s` of `F` (the reformulation uses `s .* F`, which has the
/// same solutions), set once per solve.
#[derive(Debug, Clone, Default)]
pub(crate) struct Bounds {
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    pub(crate) kinds: Vec<BoundKind>,
    pub(crate) scale: Vec<f64>,
}

impl Bounds {
    pub(crate) fn with_dim(n: usize) -> Self {
        Self {
            lower: vec![0.0; n],
            upper: vec![0.0; n],
            kinds: vec![BoundKind::Free; n],
            scale: vec![1.0; n],
        }
    }

    pub(crate) fn set(&mut self, lower: &[f64], upper: &[f64]) {
        self.lower.copy_from_slice(lower);
        self.upper.copy_from_slice(upper);
        for ((k, &l), &u) in self.kinds.iter_mut().zip(lower).zip(upper) {
            *k = BoundKind::of(l, u);
        }
        self.scale.fill(1.0);
    }

    /// Scales row `i` of `F` by `1 / max(floor, |J_i|_inf)`, so that rows of
    /// very different magnitude weigh alike in the Fischer-Burmeister
    /// function (which, unlike the MCP, is not invariant under row scaling).
    pub(crate) fn scale_rows_by_jacobian(
        &mut self,
        pattern: &JacobianPattern,
        jac: &[f64],
        floor: f64,
    ) {
        self.scale.fill(floor);
        for (&row, &v) in pattern.row_indices().iter().zip(jac) {
            self.scale[row] = self.scale[row].max(v.abs());
        }
        for s in &mut self.scale {
            *s = if s.is_finite() { 1.0 / *s } else { 1.0 };
        }
    }

    /// Whether the row scaling is stale at a point with Jacobian `jac`: some
    /// row's scale `1 / max(floor, |J_i|_inf)` there differs from the
    /// current one by more than a factor `ratio` (either way). `norms` is
    /// scratch of length `n`.
    pub(crate) fn scaling_is_stale(
        &self,
        pattern: &JacobianPattern,
        jac: &[f64],
        floor: f64,
        ratio: f64,
        norms: &mut [f64],
    ) -> bool {
        norms.fill(floor);
        for (&row, &v) in pattern.row_indices().iter().zip(jac) {
            norms[row] = norms[row].max(v.abs());
        }
        // scale * norm is 1 for a fresh scaling; a NaN norm is not stale
        // (the caller reports non-finite Jacobians).
        self.scale
            .iter()
            .zip(norms.iter())
            .any(|(&s, &norm)| norm.is_finite() && (s * norm > ratio || s * norm * ratio < 1.0))
    }

    /// Projects `z` onto the box.
    pub(crate) fn project(&self, z: &mut [f64]) {
        for ((zi, &l), &u) in z.iter_mut().zip(&self.lower).zip(&self.upper) {
            *zi = zi.max(l).min(u);
        }
    }
}

/// A lower bound of the merit `|Phi(z)|^2 / 2` from the bounds alone,
/// whatever `F(z)` is: a row is at least `lambda` times the distance of
/// `z_i` below its lower bound, and `lambda^2 (2 - sqrt 2)` times the
/// distance above its upper bound (the factor of a two-sided box, used for
/// every upper bound). Both follow from `fb(a, b) <= min(a, b)`, and
/// `fb(a, b) >= (2 - sqrt 2) min(a, b)` for `a, b > 0`. Computed with a
/// relative margin of `1e-6` for rounding; NaN if some `z_i` is not finite.
pub(crate) fn merit_floor(ncp: NcpFunction, bounds: &Bounds, z: &[f64]) -> f64 {
    let below = ncp.lambda * (1.0 - 1e-6);
    let above = below * ncp.lambda * (2.0 - std::f64::consts::SQRT_2);
    let mut sum = 0.0;
    for ((&zi, &l), &u) in z.iter().zip(&bounds.lower).zip(&bounds.upper) {
        // Infinite bounds give 0; `zi * 0.0` keeps a NaN or infinite `zi`,
        // which `max` would hide.
        let v = below * (l - zi).max(0.0) + above * (zi - u).max(0.0);
        sum += v * v + zi * 0.0;
    }
    0.5 * sum
}

/// Writes `Phi(z)` (positive convention) into `phi`; returns the merit
/// `|Phi|^2 / 2` (non-finite if `f` is).
pub(crate) fn evaluate_phi(
    ncp: NcpFunction,
    bounds: &Bounds,
    z: &[f64],
    f: &[f64],
    phi: &mut [f64],
) -> f64 {
    let mut sum = 0.0;
    for i in 0..z.len() {
        let (l, u) = (bounds.lower[i], bounds.upper[i]);
        let fi = f[i] * bounds.scale[i];
        let v = match bounds.kinds[i] {
            BoundKind::Free => fi,
            BoundKind::Lower => ncp.value(z[i] - l, fi),
            BoundKind::Upper => -ncp.value(u - z[i], -fi),
            BoundKind::Both => ncp.value(z[i] - l, -ncp.value(u - z[i], -fi)),
            BoundKind::Fixed => z[i] - l,
        };
        phi[i] = v;
        sum += v * v;
    }
    0.5 * sum
}

/// Scratch for the degenerate rows of [`row_scalings`].
#[derive(Debug, Clone)]
pub(crate) struct DegenerateScratch {
    /// The direction `e` of De Luca, Facchinei and Kanzow: `+1` where `z` sits
    /// on its lower bound with `F = 0`, `-1` on the upper bound, else 0.
    direction: Vec<f64>,
    /// `J e`.
    jac_direction: Vec<f64>,
}

impl DegenerateScratch {
    pub(crate) fn with_dim(n: usize) -> Self {
        Self {
            direction: vec![0.0; n],
            jac_direction: vec![0.0; n],
        }
    }
}

/// Fills `alpha`, `beta` with `H = diag(alpha) + diag(beta) J`, an element of
/// the generalized Jacobian of `Phi` at `z`.
///
/// At a kink (`z` on a bound with `F = 0`) the row is the limit of the
/// Jacobian along `z + t e` (De Luca, Facchinei, Kanzow 1996), with `e` the
/// same direction for every kink, so `H` is well defined there. `Phi` is 0
/// in those rows, so `H' Phi` is the exact gradient of the merit whatever
/// element is chosen.
#[allow(clippy::too_many_arguments)]
pub(crate) fn row_scalings(
    ncp: NcpFunction,
    bounds: &Bounds,
    z: &[f64],
    f: &[f64],
    pattern: &JacobianPattern,
    jac: &[f64],
    alpha: &mut [f64],
    beta: &mut [f64],
    scratch: &mut DegenerateScratch,
) {
    let n = z.len();
    let mut any_kink = false;
    for i in 0..n {
        let (l, u) = (bounds.lower[i], bounds.upper[i]);
        let fi = f[i] * bounds.scale[i];
        let mut e = 0.0;
        let (a, b) = match bounds.kinds[i] {
            BoundKind::Free => (0.0, 1.0),
            BoundKind::Fixed => (1.0, 0.0),
            BoundKind::Lower => ncp.partials(z[i] - l, fi).unwrap_or_else(|| {
                e = 1.0;
                (0.0, 0.0)
            }),
            // d/dz of -fb(u - z, -F) = fb_a + fb_b J.
            BoundKind::Upper => ncp.partials(u - z[i], -fi).unwrap_or_else(|| {
                e = -1.0;
                (0.0, 0.0)
            }),
            BoundKind::Both => {
                let (a_in, b_in) = (u - z[i], -fi);
                match ncp.partials(a_in, b_in) {
                    None => {
                        e = -1.0;
                        (0.0, 0.0)
                    }
                    Some((pa, pb)) => {
                        let c = -ncp.value(a_in, b_in);
                        match ncp.partials(z[i] - l, c) {
                            // d/dz of fb(z - l, c), dc = pa dz + pb dF.
                            Some((qa, qc)) => (qa + qc * pa, qc * pb),
                            None => {
                                e = 1.0;
                                (0.0, 0.0)
                            }
                        }
                    }
                }
            }
        };
        alpha[i] = a;
        beta[i] = b;
        scratch.direction[i] = e;
        any_kink |= e != 0.0;
    }
    if any_kink {
        kink_row_scalings(ncp, bounds, z, f, pattern, jac, alpha, beta, scratch);
    }
    // The rows use s .* F, whose Jacobian is diag(s) J.
    for (b, &s) in beta.iter_mut().zip(&bounds.scale) {
        *b *= s;
    }
}

/// The rows of [`row_scalings`] at kinks, along the direction `e`.
#[allow(clippy::too_many_arguments)]
fn kink_row_scalings(
    ncp: NcpFunction,
    bounds: &Bounds,
    z: &[f64],
    f: &[f64],
    pattern: &JacobianPattern,
    jac: &[f64],
    alpha: &mut [f64],
    beta: &mut [f64],
    scratch: &mut DegenerateScratch,
) {
    let n = z.len();

    // J e, column by column over the kinks only.
    let je = &mut scratch.jac_direction;
    je.fill(0.0);
    let (col_ptrs, rows) = (pattern.col_ptrs(), pattern.row_indices());
    for j in 0..n {
        let e = scratch.direction[j];
        if e != 0.0 {
            for k in col_ptrs[j]..col_ptrs[j + 1] {
                je[rows[k]] += e * jac[k];
            }
        }
    }
    for i in 0..n {
        let e = scratch.direction[i];
        if e == 0.0 {
            continue;
        }
        let (l, u) = (bounds.lower[i], bounds.upper[i]);
        let (fi, t) = (f[i] * bounds.scale[i], je[i] * bounds.scale[i]);
        let (a, b) = match bounds.kinds[i] {
            // a = z - l moves by e = 1, b = F by t.
            BoundKind::Lower => ncp.directional_partials(1.0, t),
            // a = u - z moves by -e = 1, b = -F by -t.
            BoundKind::Upper => ncp.directional_partials(1.0, -t),
            BoundKind::Both if e < 0.0 => {
                // Inner kink at z = u, F = 0; outer at (u - l, 0) is smooth.
                let (pa, pb) = ncp.directional_partials(1.0, -t);
                let c = -ncp.value(u - z[i], -fi);
                let (qa, qc) = ncp.partials(z[i] - l, c).unwrap_or((0.0, 1.0));
                (qa + qc * pa, qc * pb)
            }
            BoundKind::Both => {
                // Outer kink at z = l, c = 0; the inner part is smooth.
                let (pa, pb) = ncp.partials(u - z[i], -fi).unwrap_or((0.0, 1.0));
                let dc = pa + pb * t;
                let (qa, qc) = ncp.directional_partials(1.0, dc);
                (qa + qc * pa, qc * pb)
            }
            BoundKind::Free | BoundKind::Fixed => (alpha[i], beta[i]),
        };
        alpha[i] = a;
        beta[i] = b;
    }
}

/// `g = H' Phi` with `H = diag(alpha) + diag(beta) J`: the gradient of the
/// merit. Column `j` of `J` gives `g_j`, so no transpose is needed.
pub(crate) fn merit_gradient(
    pattern: &JacobianPattern,
    jac: &[f64],
    alpha: &[f64],
    beta: &[f64],
    phi: &[f64],
    g: &mut [f64],
) {
    let (col_ptrs, rows) = (pattern.col_ptrs(), pattern.row_indices());
    for j in 0..g.len() {
        let mut s = alpha[j] * phi[j];
        for k in col_ptrs[j]..col_ptrs[j + 1] {
            let i = rows[k];
            s += jac[k] * beta[i] * phi[i];
        }
        g[j] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FB: NcpFunction = NcpFunction { lambda: 1.0 };

    #[test]
    fn norm2d_agrees_with_hypot_at_every_scale() {
        let scales = [1e-300, 1e-160, 1e-20, 1e-3, 1.0, 7.5, 1e20, 1e160, 1e300];
        for &x in &scales {
            for &y in &scales {
                for (a, b) in [(x, y), (-x, y), (x, -0.3 * y), (0.0, y)] {
                    let (fast, exact) = (norm2d(a, b), a.hypot(b));
                    assert!(
                        (fast - exact).abs() <= 4.0 * f64::EPSILON * exact,
                        "norm2d({a:e}, {b:e}) = {fast:e}, hypot {exact:e}"
                    );
                }
            }
        }
        assert_eq!(norm2d(0.0, 0.0), 0.0);
        assert_eq!(norm2d(f64::INFINITY, f64::NAN), f64::INFINITY);
        assert!(norm2d(1.0, f64::NAN).is_nan());
        assert_eq!(norm2d(f64::MAX, f64::MAX), f64::MAX.hypot(f64::MAX));
    }

    #[test]
    fn value_is_zero_exactly_on_complementary_pairs() {
        for &(a, b) in &[(0.0, 3.0), (2.0, 0.0), (0.0, 0.0)] {
            assert_eq!(FB.value(a, b), 0.0);
        }
        assert!(FB.value(1.0, 1.0) > 0.0);
        assert!(FB.value(-1.0, 2.0) < 0.0);
        assert!(FB.value(2.0, -1.0) < 0.0);
    }

    #[test]
    fn stable_form_keeps_relative_accuracy_for_large_arguments() {
        // a + b - sqrt(a^2 + b^2) for a = 1e8, b = 1e-8 is b (1 - O(1e-16));
        // the naive formula rounds it to 0.
        let v = FB.value(1e8, 1e-8);
        assert!((v - 1e-8).abs() < 1e-20, "{v}");
    }

    #[test]
    fn partials_match_finite_differences() {
        for lambda in [1.0, 0.9] {
            let ncp = NcpFunction { lambda };
            for &(a, b) in &[(0.3, -1.2), (2.0, 0.5), (-0.7, -0.1), (1e-3, 4.0)] {
                let (pa, pb) = ncp.partials(a, b).unwrap();
                let h = 1e-6;
                let fa = (ncp.value(a + h, b) - ncp.value(a - h, b)) / (2.0 * h);
                let fb = (ncp.value(a, b + h) - ncp.value(a, b - h)) / (2.0 * h);
                assert!((pa - fa).abs() < 1e-7 && (pb - fb).abs() < 1e-7, "{a} {b}");
            }
        }
        assert!(FB.partials(0.0, 0.0).is_none());
    }

    /// The floor is below the merit for every `F`, and tight where it
    /// should be: a point far outside its box has a merit of about the
    /// squared distance whatever `F` is.
    #[test]
    fn merit_floor_bounds_the_merit_from_below() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let inf = f64::INFINITY;
        let boxes = [
            (-inf, inf),
            (0.0, inf),
            (-inf, 1.0),
            (-1.0, 2.0),
            (0.5, 0.5),
        ];
        let n = 5;
        let mut bounds = Bounds::with_dim(n);
        let (lower, upper): (Vec<f64>, Vec<f64>) = boxes.iter().copied().unzip();
        bounds.set(&lower, &upper);
        let mut phi = vec![0.0; n];
        let mut tight = 0;
        for lambda in [1.0, 0.9, 0.5] {
            let ncp = NcpFunction { lambda };
            for _ in 0..20_000 {
                let scale = 10f64.powi(rng.random_range(-3..=6));
                let z: Vec<f64> = (0..n)
                    .map(|_| scale * rng.random_range(-1.0..1.0))
                    .collect();
                let f: Vec<f64> = (0..n)
                    .map(|_| 10f64.powi(rng.random_range(-3..=6)) * rng.random_range(-1.0..1.0))
                    .collect();
                bounds.scale = (0..n).map(|_| rng.random_range(0.1..10.0)).collect();
                let merit = evaluate_phi(ncp, &bounds, &z, &f, &mut phi);
                let floor = merit_floor(ncp, &bounds, &z);
                assert!(
                    floor <= merit,
                    "floor {floor:e} > merit {merit:e} at {z:?}, {f:?}"
                );
                tight += usize::from(lambda == 1.0 && floor > 0.3 * merit);
            }
        }
        assert!(tight > 1000, "the floor is rarely informative: {tight}");
        assert!(merit_floor(FB, &bounds, &[0.0, f64::NAN, 0.0, 0.0, 0.5]).is_nan());
        assert!(merit_floor(FB, &bounds, &[0.0, 1.0, -inf, 0.0, 0.5]).is_nan());
        assert_eq!(merit_floor(FB, &bounds, &[1e9, 3.0, 0.0, 0.0, 0.5]), 0.0);
    }
}
