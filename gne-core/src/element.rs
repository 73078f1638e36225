//! Elements: small vector functions of a few variables, differentiated with
//! forward-mode dual numbers ([`crate::jet`]).
//!
//! Every cost term and constraint of a game is an *element*: a function
//! `R^K -> R^M` of only the `K` variables it really touches (a dynamics stage
//! touches one state, one input and the next state; a collision constraint two
//! positions). Elements are written once, generic over the dual-number type,
//! by implementing [`ElementFn`]; [`evaluate`] then computes the values, the
//! `M x K` Jacobian and, when asked, the `M` Hessians (`K x K` each) in a
//! single forward pass over static-size dual numbers, writing into a
//! preallocated [`ElementOutput`]. Nothing is allocated per evaluation.
//!
//! ```
//! use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput};
//! use num_dual::DualNum;
//!
//! /// `f(a, b) = [a * b, sin(a)]`
//! struct Product;
//! impl ElementFn<2, 2> for Product {
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 2]) -> [D; 2] {
//!         [v[0] * v[1], v[0].sin()]
//!     }
//! }
//!
//! let mut out = ElementOutput::new(2, 2);
//! evaluate(&Product, &[3.0, 4.0], DerivativeOrder::Hessian, &mut out).unwrap();
//! assert_eq!(out.value(0), 12.0);
//! assert_eq!(out.jacobian(0, 1), 3.0); // d(ab)/db = a
//! assert_eq!(out.hessian(0, 0, 1), 1.0); // d2(ab)/da db = 1
//! assert!((out.hessian(1, 0, 0) + 3.0f64.sin()).abs() < 1e-15);
//! ```

use num_dual::DualNum;

use crate::float::{all_finite, all_finite_parts};
use crate::jet::{Jet1, Jet2, Probe, Probe2};
use crate::reserved::Reserved;

/// A vector function of `K` variables with `M` outputs, generic over the
/// dual-number type so that it can be evaluated for values, gradients and
/// Hessians alike.
///
/// With num-dual 0.15 the bound is `DualNum<Primitive = f64> + Copy`; write
/// `x * 2.0` rather than `2.0 * x` (only the dual number has the operator).
pub trait ElementFn<const K: usize, const M: usize> {
    /// Evaluates the element at `v`.
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; K]) -> [D; M];
}

/// How many derivatives [`evaluate`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DerivativeOrder {
    /// Values only (plain `f64` evaluation).
    Value,
    /// Values and the `M x K` Jacobian.
    Gradient,
    /// Values, Jacobian and one `K x K` Hessian per output.
    Hessian,
    /// Values, Jacobian and the *structural* sparsity at this point: for each
    /// output, the variables it depends on and those that can have nonzero
    /// second derivatives ([`ElementOutput::sparsity`]), found by propagating
    /// dependency sets through the function (with the branches its values
    /// take here). The KKT assembly probes each element once with this to
    /// leave structural zeros out of the Jacobian's pattern.
    Sparsity,
}

/// An element's output was not finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("element output {output} is not finite (value, derivative or input was NaN or infinite)")]
pub struct NonFiniteElement {
    /// Index of the first output whose value or derivatives were not finite.
    pub output: usize,
}

/// Marks a variable outside an output's nonlinear set.
const OUTSIDE: usize = usize::MAX;

/// Elements with at most this many dual variables are differentiated to
/// second order in one pass; larger ones first find their nonlinear set
/// with a [`Probe`] (see [`evaluate`]).
const DIRECT_SECOND_ORDER: usize = 4;

/// Preallocated storage for the result of one element evaluation.
///
/// Sized once for the largest element of a game (`max_vars`, `max_outputs`);
/// [`evaluate`] records the actual `K` and `M` of the element it evaluated.
/// Layout: the Jacobian is row-major (`output * K + var`). Second
/// derivatives are stored only among the element's *nonlinear variables*
/// [`hessian_vars`](Self::hessian_vars) (`S`, ascending; every second
/// derivative involving another variable is zero): stacked row-major
/// `|S| x |S|` matrices, see [`hessian_block`](Self::hessian_block).
#[derive(Debug, Clone)]
pub struct ElementOutput {
    vars: usize,
    outputs: usize,
    hessian_vars: Reserved<usize>,
    /// Per variable: its position in `hessian_vars`, or `OUTSIDE`.
    hessian_position: Vec<usize>,
    values: Vec<f64>,
    jacobian: Vec<f64>,
    hessians: Vec<f64>,
    /// Per output, after [`DerivativeOrder::Sparsity`]: bit `j` of `.0` if the
    /// output depends on variable `j`, of `.1` if a second derivative
    /// involving `j` can be nonzero. Empty if unknown (more than 64 variables,
    /// or another order).
    sparsity: Reserved<(u64, u64)>,
    /// The nonlinear set the next [`DerivativeOrder::Hessian`] evaluation
    /// expects (bits of variables; 0: none), see [`Self::expect_nonlinear`].
    expected_nonlinear: u64,
    /// The nonlinear set found by the last such evaluation (0 if unknown).
    found_nonlinear: u64,
}

impl ElementOutput {
    /// Storage for elements of at most `max_vars` variables and `max_outputs` outputs.
    pub fn new(max_vars: usize, max_outputs: usize) -> Self {
        Self {
            vars: 0,
            outputs: 0,
            hessian_vars: Reserved::with_capacity(max_vars),
            hessian_position: vec![OUTSIDE; max_vars],
            values: vec![0.0; max_outputs],
            jacobian: vec![0.0; max_outputs * max_vars],
            hessians: vec![0.0; max_outputs * max_vars * max_vars],
            sparsity: Reserved::with_capacity(max_outputs),
            expected_nonlinear: 0,
            found_nonlinear: 0,
        }
    }

    /// Tells the next [`DerivativeOrder::Hessian`] evaluation which
    /// variables (bits) are expected to enter nonlinearly, typically what
    /// [`found_nonlinear`](Self::found_nonlinear) returned for the same
    /// element last time. Elements of more than 4
    /// variables then take one pass instead of two whenever the expectation
    /// holds (a superset is fine); a wrong one costs the second pass, never
    /// accuracy. The expectation is used once.
    ///
    /// ```
    /// use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput};
    /// use num_dual::DualNum;
    ///
    /// // Nonlinear in v[0] and v[1] only.
    /// struct F;
    /// impl ElementFn<6, 1> for F {
    ///     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 6]) -> [D; 1] {
    ///         [v[0].sin() * v[1] + v[2] + v[3] + v[4] + v[5]]
    ///     }
    /// }
    /// let mut out = ElementOutput::new(6, 1);
    /// let x = [0.5, 2.0, 0.0, 0.0, 0.0, 0.0];
    /// evaluate(&F, &x, DerivativeOrder::Hessian, &mut out).unwrap();
    /// assert_eq!(out.found_nonlinear(), 0b11);
    /// let first = out.hessian(0, 0, 1);
    /// out.expect_nonlinear(out.found_nonlinear());
    /// evaluate(&F, &x, DerivativeOrder::Hessian, &mut out).unwrap();
    /// assert_eq!((out.hessian(0, 0, 1), out.hessian_vars()), (first, &[0, 1][..]));
    /// ```
    pub fn expect_nonlinear(&mut self, vars: u64) {
        self.expected_nonlinear = vars;
    }

    /// The variables (bits) that entered the last
    /// [`DerivativeOrder::Hessian`] evaluation nonlinearly, if it was of an
    /// element with more than 4 and at most 64
    /// variables (0 otherwise, and after other orders).
    pub fn found_nonlinear(&self) -> u64 {
        self.found_nonlinear
    }

    /// Output `c`'s structural sparsity from the last
    /// [`DerivativeOrder::Sparsity`] evaluation: `(depends, nonlinear)`, where
    /// bit `j` of `depends` is set if the output depends on variable `j` and
    /// bit `j` of `nonlinear` if a second derivative involving `j` can be
    /// nonzero (so its Hessian lies in `nonlinear x nonlinear`). `None` after
    /// another order, or for elements of more than 64 variables.
    ///
    /// ```
    /// use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput};
    /// use num_dual::DualNum;
    ///
    /// /// `[a * b, c]`
    /// struct F;
    /// impl ElementFn<3, 2> for F {
    ///     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 3]) -> [D; 2] {
    ///         [v[0] * v[1], v[2]]
    ///     }
    /// }
    /// let mut out = ElementOutput::new(3, 2);
    /// evaluate(&F, &[1.0, 0.0, 2.0], DerivativeOrder::Sparsity, &mut out).unwrap();
    /// assert_eq!(out.sparsity(0), Some((0b011, 0b011)));
    /// assert_eq!(out.sparsity(1), Some((0b100, 0)));
    /// ```
    pub fn sparsity(&self, c: usize) -> Option<(u64, u64)> {
        self.sparsity.get(c).copied()
    }

    /// Whether an element with `vars` variables and `outputs` outputs fits.
    pub fn fits(&self, vars: usize, outputs: usize) -> bool {
        outputs <= self.values.len()
            && outputs * vars <= self.jacobian.len()
            && outputs * vars * vars <= self.hessians.len()
    }

    /// Number of variables `K` of the last evaluated element.
    pub fn vars(&self) -> usize {
        self.vars
    }

    /// Number of outputs `M` of the last evaluated element.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// The variables `S` among which second derivatives may be nonzero
    /// (ascending; empty after an evaluation below [`DerivativeOrder::Hessian`]).
    pub fn hessian_vars(&self) -> &[usize] {
        &self.hessian_vars
    }

    /// Value of output `c`.
    pub fn value(&self, c: usize) -> f64 {
        self.values[c]
    }

    /// All output values of the last evaluation.
    pub fn values(&self) -> &[f64] {
        &self.values[..self.outputs]
    }

    /// `d output_c / d var_j`.
    pub fn jacobian(&self, c: usize, j: usize) -> f64 {
        self.jacobian[c * self.vars + j]
    }

    /// The whole Jacobian, row-major: entry `(c, j)` at `c * vars() + j`.
    pub fn jacobian_rows(&self) -> &[f64] {
        &self.jacobian[..self.outputs * self.vars]
    }

    /// `d2 output_c / d var_i d var_j` (zero outside [`hessian_vars`](Self::hessian_vars)).
    pub fn hessian(&self, c: usize, i: usize, j: usize) -> f64 {
        let (p, q) = (self.hessian_position[i], self.hessian_position[j]);
        if p == OUTSIDE || q == OUTSIDE {
            return 0.0;
        }
        let s = self.hessian_vars.len();
        self.hessians[(c * s + p) * s + q]
    }

    /// Every output's second derivatives among [`hessian_vars`](Self::hessian_vars):
    /// the blocks of [`hessian_block`](Self::hessian_block), one after another.
    pub fn hessian_blocks(&self) -> &[f64] {
        let s = self.hessian_vars.len();
        &self.hessians[..self.outputs * s * s]
    }

    /// Output `c`'s second derivatives among [`hessian_vars`](Self::hessian_vars):
    /// row-major `|S| x |S|`, entry `(p, q)` for variables `S[p]`, `S[q]`.
    pub fn hessian_block(&self, c: usize) -> &[f64] {
        let s = self.hessian_vars.len();
        &self.hessians[c * s * s..(c + 1) * s * s]
    }

    /// Checks everything the last evaluation wrote, one pass per part:
    /// `v * 0` is 0 for finite `v` and NaN otherwise, so a sum of them is 0
    /// exactly when every entry is finite (four lanes, so that it
    /// vectorises). Only on failure is the first bad output searched for.
    fn check_finite(&self, order: DerivativeOrder) -> Result<(), NonFiniteElement> {
        let (k, m) = (self.vars, self.outputs);
        let s2 = self.hessian_vars.len().pow(2);
        let part = |c: usize| {
            let hess = if order == DerivativeOrder::Hessian {
                &self.hessians[c * s2..(c + 1) * s2]
            } else {
                &[]
            };
            let jac = if order == DerivativeOrder::Value {
                &[]
            } else {
                &self.jacobian[c * k..(c + 1) * k]
            };
            (jac, hess)
        };
        let len_j = if order == DerivativeOrder::Value {
            0
        } else {
            m * k
        };
        let len_h = if order == DerivativeOrder::Hessian {
            m * s2
        } else {
            0
        };
        if all_finite_parts(&[
            &self.values[..m],
            &self.jacobian[..len_j],
            &self.hessians[..len_h],
        ]) {
            return Ok(());
        }
        let output = (0..m)
            .find(|&c| {
                let (jac, hess) = part(c);
                !(self.values[c].is_finite() && all_finite(jac) && all_finite(hess))
            })
            .unwrap_or(0);
        Err(NonFiniteElement { output })
    }

    /// Stores a derivative in a parameter ([`crate::parameter`]): for each
    /// of `outputs` outputs, `row(c, jacobian_row)` writes `d2 g_c / dx dp`
    /// over `vars` variables and returns `d g_c / dp`, stored as the value.
    /// No second derivatives.
    pub(crate) fn store_parameter_derivative(
        &mut self,
        vars: usize,
        outputs: usize,
        mut row: impl FnMut(usize, &mut [f64]) -> f64,
    ) -> Result<(), NonFiniteElement> {
        self.vars = vars;
        self.outputs = outputs;
        self.set_hessian_vars(0, vars);
        self.sparsity.clear();
        self.found_nonlinear = 0;
        for c in 0..outputs {
            self.values[c] = row(c, &mut self.jacobian[c * vars..(c + 1) * vars]);
        }
        self.check_finite(DerivativeOrder::Gradient)
    }

    /// Writes the values and (unless `order` is `Value`) the Jacobian rows of
    /// `r`, outputs over `N` dual variables followed by `L` linear variables
    /// with coefficients `a` at `linear`.
    fn store_first_order<const N: usize, const L: usize, const M: usize>(
        &mut self,
        r: &[impl FirstOrder<N>; M],
        a: &[[f64; L]; M],
        linear: &[f64],
        order: DerivativeOrder,
    ) {
        let k = N + L;
        self.vars = k;
        self.outputs = M;
        for (c, (rc, ac)) in r.iter().zip(a).enumerate() {
            let linear_part: f64 = ac.iter().zip(linear).map(|(a, x)| a * x).sum();
            self.values[c] = rc.value() + linear_part;
            if order != DerivativeOrder::Value {
                let row = &mut self.jacobian[c * k..(c + 1) * k];
                row[..N].copy_from_slice(rc.gradient());
                row[N..].copy_from_slice(ac);
            }
        }
    }

    /// Sets the nonlinear set to the variables of the bits of `mask`.
    fn set_hessian_vars(&mut self, mask: u64, vars: usize) {
        self.hessian_vars.clear();
        self.hessian_position[..vars].fill(OUTSIDE);
        for i in 0..vars {
            if mask >> i & 1 == 1 {
                self.hessian_position[i] = self.hessian_vars.len();
                self.hessian_vars.push(i);
            }
        }
    }

    /// Sets the nonlinear set to the first `n` variables.
    fn set_leading_hessian_vars(&mut self, n: usize) {
        self.hessian_vars.clear();
        self.hessian_vars.extend(0..n);
        self.hessian_position[..n].copy_from_slice(&self.hessian_vars);
        self.hessian_position[n..self.vars].fill(OUTSIDE);
    }

    /// Stores the leading `|S| x |S|` block of each jet's Hessian (the jets
    /// were seeded with the nonlinear variables in the leading directions).
    fn store_hessians<'a, const C: usize>(
        &mut self,
        hessians: impl Iterator<Item = &'a [[f64; C]; C]>,
    ) {
        let s = self.hessian_vars.len();
        for (c, hess) in hessians.enumerate() {
            let block = &mut self.hessians[c * s * s..(c + 1) * s * s];
            for (dst, row) in block.chunks_exact_mut(s.max(1)).zip(hess) {
                dst.copy_from_slice(&row[..s]);
            }
        }
    }
}

/// The value and gradient of a first-order (or richer) jet.
trait FirstOrder<const N: usize> {
    fn value(&self) -> f64;
    fn gradient(&self) -> &[f64; N];
}

/// Plain values: [`ElementOutput::store_first_order`] reads no gradient
/// for [`DerivativeOrder::Value`]; this one is all zeros.
impl<const N: usize> FirstOrder<N> for (f64, [f64; N]) {
    fn value(&self) -> f64 {
        self.0
    }
    fn gradient(&self) -> &[f64; N] {
        &self.1
    }
}

macro_rules! first_order {
    ($($jet:ident),*) => {$(
        impl<const N: usize> FirstOrder<N> for $jet<N> {
            fn value(&self) -> f64 {
                self.re
            }
            fn gradient(&self) -> &[f64; N] {
                &self.grad
            }
        }
    )*};
}
first_order!(Jet1, Jet2, Probe);

/// Evaluates `f` to `order` at `x` (length `N`) and stores the result, with
/// `L` trailing linear variables (coefficients `a`, values `linear`).
///
/// Second order: elements of at most [`DIRECT_SECOND_ORDER`] variables (or
/// more than 64) in one [`Jet2<N>`] pass. Larger ones with an expected
/// nonlinear set of at most 8 variables ([`ElementOutput::expect_nonlinear`])
/// in one [`Probe2`] pass seeded with it, if the set found lies inside it.
/// Otherwise in two: a [`Probe`] for the values, the Jacobian and the
/// nonlinear set `S`, then a [`Jet2`] seeded only with `S` (4, 6 or 8
/// directions); a `Jet2<N>` only if `S` is larger.
fn evaluate_parts<const N: usize, const L: usize, const M: usize, F>(
    f: F,
    x: &[f64],
    a: &[[f64; L]; M],
    linear: &[f64],
    order: DerivativeOrder,
    out: &mut ElementOutput,
) -> Result<(), NonFiniteElement>
where
    F: Evaluator<N, M>,
{
    out.sparsity.clear();
    let expected = std::mem::take(&mut out.expected_nonlinear) & low_bits(N);
    out.found_nonlinear = 0;
    match order {
        DerivativeOrder::Sparsity if N + L <= 64 => {
            let v: [Probe<N>; N] = std::array::from_fn(|i| Probe::variable(x[i], i));
            let probe = f.run(&v);
            out.store_first_order::<N, L, M>(&probe, a, linear, order);
            out.set_hessian_vars(0, N + L);
            for (p, ac) in probe.iter().zip(a) {
                // A linear variable with a nonzero coefficient is a dependency.
                let linear_bits = ac
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c != 0.0)
                    .fold(0u64, |m, (l, _)| m | 1 << (N + l));
                out.sparsity.push((p.depends | linear_bits, p.nonlinear));
            }
        }
        DerivativeOrder::Sparsity => {
            // Too many variables for the masks: values and Jacobian only,
            // sparsity unknown (treated as dense).
            let v: [Jet1<N>; N] = std::array::from_fn(|i| Jet1::variable(x[i], i));
            out.store_first_order::<N, L, M>(&f.run(&v), a, linear, order);
            out.set_hessian_vars(0, N + L);
        }
        DerivativeOrder::Value => {
            let v: [f64; N] = std::array::from_fn(|i| x[i]);
            let r = f.run(&v).map(|v| (v, [0.0; N]));
            out.store_first_order::<N, L, M>(&r, a, linear, order);
            out.set_hessian_vars(0, N + L);
        }
        DerivativeOrder::Gradient => {
            let v: [Jet1<N>; N] = std::array::from_fn(|i| Jet1::variable(x[i], i));
            out.store_first_order::<N, L, M>(&f.run(&v), a, linear, order);
            out.set_hessian_vars(0, N + L);
        }
        DerivativeOrder::Hessian if N <= DIRECT_SECOND_ORDER || N > 64 => {
            let v: [Jet2<N>; N] = std::array::from_fn(|i| Jet2::variable(x[i], i));
            let r = f.run(&v);
            out.store_first_order::<N, L, M>(&r, a, linear, order);
            out.set_leading_hessian_vars(N);
            out.store_hessians(r.iter().map(|rc| &rc.hess));
        }
        DerivativeOrder::Hessian if expected != 0 && expected.count_ones() <= 8 => {
            match expected.count_ones() {
                1..=4 => hessians_as_expected::<N, 4, L, M, F>(&f, x, a, linear, expected, out),
                5..=6 if N >= 6 => {
                    hessians_as_expected::<N, 6, L, M, F>(&f, x, a, linear, expected, out)
                }
                _ if N >= 8 => {
                    hessians_as_expected::<N, 8, L, M, F>(&f, x, a, linear, expected, out)
                }
                _ => hessians_as_expected::<N, N, L, M, F>(&f, x, a, linear, expected, out),
            }
        }
        DerivativeOrder::Hessian => {
            let v: [Probe<N>; N] = std::array::from_fn(|i| Probe::variable(x[i], i));
            let probe = f.run(&v);
            out.store_first_order::<N, L, M>(&probe, a, linear, order);
            let mask = probe.iter().fold(0, |m, p| m | p.nonlinear);
            hessians_over(&f, x, mask, out);
        }
    }
    out.check_finite(order)
}

/// The low `n` bits set.
fn low_bits(n: usize) -> u64 {
    if n >= 64 { u64::MAX } else { (1 << n) - 1 }
}

/// Sets `out`'s nonlinear set to `mask` and fills its Hessians with a
/// `Jet2` pass over it (as few directions as fit).
fn hessians_over<const N: usize, const M: usize, F: Evaluator<N, M>>(
    f: &F,
    x: &[f64],
    mask: u64,
    out: &mut ElementOutput,
) {
    out.found_nonlinear = mask;
    out.set_hessian_vars(mask, out.vars);
    match mask.count_ones() {
        0 => {}
        1..=4 => hessians_over_subset::<N, 4, M, F>(f, x, out),
        5..=6 if N > 6 => hessians_over_subset::<N, 6, M, F>(f, x, out),
        7..=8 if N > 8 => hessians_over_subset::<N, 8, M, F>(f, x, out),
        _ => hessians_over_subset::<N, N, M, F>(f, x, out),
    }
}

/// Second order in one [`Probe2`] pass with the `expected` nonlinear set
/// (at most `C` variables) seeded in the leading directions, the other
/// variables after them. If the set found lies inside the expected one, the
/// Hessians among the expected variables are complete; otherwise a `Jet2`
/// pass over the set found follows.
fn hessians_as_expected<const N: usize, const C: usize, const L: usize, const M: usize, F>(
    f: &F,
    x: &[f64],
    a: &[[f64; L]; M],
    linear: &[f64],
    expected: u64,
    out: &mut ElementOutput,
) where
    F: Evaluator<N, M>,
{
    // direction[i]: the expected variables first, in increasing order.
    let mut direction = [0usize; N];
    let (mut lead, mut rest) = (0, expected.count_ones() as usize);
    for (i, d) in direction.iter_mut().enumerate() {
        let slot = if expected >> i & 1 == 1 {
            &mut lead
        } else {
            &mut rest
        };
        *d = *slot;
        *slot += 1;
    }
    // Filled in place (see `hessians_over_subset`).
    let mut v = [Probe2::<N, C>::constant(0.0); N];
    for (i, vi) in v.iter_mut().enumerate() {
        vi.re = x[i];
        vi.grad[direction[i]] = 1.0;
        vi.depends = 1 << i;
    }
    let r = f.run(&v);
    let k = N + L;
    out.vars = k;
    out.outputs = M;
    for (c, (rc, ac)) in r.iter().zip(a).enumerate() {
        let linear_part: f64 = ac.iter().zip(linear).map(|(a, x)| a * x).sum();
        out.values[c] = rc.re + linear_part;
        let row = &mut out.jacobian[c * k..(c + 1) * k];
        for (dst, &d) in row[..N].iter_mut().zip(&direction) {
            *dst = rc.grad[d];
        }
        row[N..].copy_from_slice(ac);
    }
    let found = r.iter().fold(0, |m, p| m | p.nonlinear);
    if found & !expected != 0 {
        hessians_over(f, x, found, out);
        return;
    }
    out.set_hessian_vars(expected, k);
    out.store_hessians(r.iter().map(|rc| &rc.hess));
    out.found_nonlinear = found;
}

/// Second derivatives among `out`'s nonlinear set from a `Jet2<C>` pass in
/// which only those variables are seeded (the others are constants: their
/// second derivatives are structurally zero).
fn hessians_over_subset<const N: usize, const C: usize, const M: usize, F>(
    f: &F,
    x: &[f64],
    out: &mut ElementOutput,
) where
    F: Evaluator<N, M>,
{
    // Filled in place: `array::from_fn` moves each 100-200 byte jet through
    // a `memcpy` call (a quarter of the KKT evaluation on the racing game).
    let mut v = [Jet2::<C>::constant(0.0); N];
    for (i, vi) in v.iter_mut().enumerate() {
        vi.re = x[i];
        let p = out.hessian_position[i];
        if p != OUTSIDE {
            vi.grad[p] = 1.0;
        }
    }
    out.store_hessians(f.run(&v).iter().map(|rc| &rc.hess));
}

/// A function generic over the dual type (an element or its nonlinear part).
trait Evaluator<const N: usize, const M: usize> {
    fn run<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; N]) -> [D; M];
}

/// Evaluates `element` at `x` (length `K`) to the requested order.
///
/// Derivatives that an output does not depend on are written as zeros.
///
/// # Errors
/// [`NonFiniteElement`] if a value or derivative is NaN or infinite; the
/// output buffer then holds what was computed.
///
/// # Panics
/// If `x.len() != K` or `out` is too small for `K` and `M`: both are fixed by
/// the game structure, not by user input, so this is a programming error.
pub fn evaluate<const K: usize, const M: usize, E: ElementFn<K, M>>(
    element: &E,
    x: &[f64],
    order: DerivativeOrder,
    out: &mut ElementOutput,
) -> Result<(), NonFiniteElement> {
    assert_eq!(x.len(), K, "element expects {K} variables");
    assert!(
        out.fits(K, M),
        "element output buffer too small for {K} vars, {M} outputs"
    );
    struct Whole<'a, E>(&'a E);
    impl<const K: usize, const M: usize, E: ElementFn<K, M>> Evaluator<K, M> for Whole<'_, E> {
        fn run<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; K]) -> [D; M] {
            self.0.eval(v)
        }
    }
    evaluate_parts(Whole(element), x, &[[0.0; 0]; M], &[], order, out)
}

/// An element whose last `L` variables enter linearly with constant
/// coefficients: `g(v) = f(v[..N]) + A v[N..]`.
///
/// The typical case is a dynamics constraint `x_{k+1} = f(x_k, u_k)`: the
/// next state appears only as `x_{k+1} - f(..)`, so only the `N` variables of
/// `x_k, u_k` need dual numbers. Second-order dual numbers cost `O(K^2)` per
/// operation, so leaving the linear part out is the single biggest saving
/// for such elements. [`evaluate_split`] writes the same [`ElementOutput`]
/// as [`evaluate`] would for the whole `N + L` variables.
pub trait SplitElementFn<const N: usize, const L: usize, const M: usize> {
    /// The nonlinear part `f`, of the first `N` variables.
    fn eval_nonlinear<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; N]) -> [D; M];
    /// The coefficients `A` (`M x L`) of the linear part.
    fn linear_coefficients(&self) -> [[f64; L]; M];
}

/// Evaluates a [`SplitElementFn`] at `x` (length `N + L`) to the requested
/// order: dual numbers over the first `N` variables only, the linear part
/// added exactly.
///
/// # Errors
/// [`NonFiniteElement`] if a value or derivative is NaN or infinite.
///
/// # Panics
/// If `x.len() != N + L` or `out` is too small (a programming error, as for
/// [`evaluate`]).
///
/// ```
/// use gne_core::element::{evaluate_split, DerivativeOrder, ElementOutput, SplitElementFn};
/// use num_dual::DualNum;
///
/// /// `next - a * a` for variables `[a, next]`.
/// struct Step;
/// impl SplitElementFn<1, 1, 1> for Step {
///     fn eval_nonlinear<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 1]) -> [D; 1] {
///         [-(v[0] * v[0])]
///     }
///     fn linear_coefficients(&self) -> [[f64; 1]; 1] {
///         [[1.0]]
///     }
/// }
/// let mut out = ElementOutput::new(2, 1);
/// evaluate_split(&Step, &[3.0, 10.0], DerivativeOrder::Hessian, &mut out).unwrap();
/// assert_eq!(out.value(0), 1.0);
/// assert_eq!((out.jacobian(0, 0), out.jacobian(0, 1)), (-6.0, 1.0));
/// assert_eq!((out.hessian(0, 0, 0), out.hessian(0, 1, 1)), (-2.0, 0.0));
/// ```
pub fn evaluate_split<const N: usize, const L: usize, const M: usize, E>(
    element: &E,
    x: &[f64],
    order: DerivativeOrder,
    out: &mut ElementOutput,
) -> Result<(), NonFiniteElement>
where
    E: SplitElementFn<N, L, M>,
{
    let k = N + L;
    assert_eq!(x.len(), k, "element expects {k} variables");
    assert!(
        out.fits(k, M),
        "element output buffer too small for {k} vars, {M} outputs"
    );
    struct Nonlinear<'a, E, const L: usize>(&'a E);
    impl<const N: usize, const L: usize, const M: usize, E: SplitElementFn<N, L, M>> Evaluator<N, M>
        for Nonlinear<'_, E, L>
    {
        fn run<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; N]) -> [D; M] {
            self.0.eval_nonlinear(v)
        }
    }
    // Dual numbers over the first N variables only; the linear part's
    // values and Jacobian columns are written straight into place.
    let (nonlinear, linear) = x.split_at(N);
    let a = element.linear_coefficients();
    evaluate_parts(
        Nonlinear::<E, L>(element),
        nonlinear,
        &a,
        linear,
        order,
        out,
    )
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// `f(x, y, z) = [x^2 y + z, exp(x z) - y]`
    struct Poly;
    impl ElementFn<3, 2> for Poly {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 3]) -> [D; 2] {
            [v[0] * v[0] * v[1] + v[2], (v[0] * v[2]).exp() - v[1]]
        }
    }

    #[test]
    fn sparsity_is_structural_not_value_based() {
        // At y = 0 and x = 0 every derivative of x^2 y vanishes but the
        // structure does not: both outputs depend on all three variables.
        let mut out = ElementOutput::new(3, 2);
        evaluate(&Poly, &[0.0, 0.0, 0.0], DerivativeOrder::Sparsity, &mut out).unwrap();
        assert_eq!(out.sparsity(0), Some((0b111, 0b011)));
        assert_eq!(out.sparsity(1), Some((0b111, 0b101)));
        assert_eq!(out.value(0), 0.0);
        // Another order leaves it unknown.
        evaluate(&Poly, &[0.0, 0.0, 0.0], DerivativeOrder::Hessian, &mut out).unwrap();
        assert_eq!(out.sparsity(0), None);
    }

    /// A constant output: no derivative is ever seeded into it.
    struct Constant;
    impl ElementFn<2, 1> for Constant {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, _v: &[D; 2]) -> [D; 1] {
            [D::from(7.0)]
        }
    }

    #[test]
    fn derivatives_match_hand_computed_values() {
        let (x, y, z) = (0.7, -1.3, 0.4);
        let mut out = ElementOutput::new(3, 2);
        evaluate(&Poly, &[x, y, z], DerivativeOrder::Hessian, &mut out).unwrap();
        let e = (x * z).exp();
        assert!((out.value(0) - (x * x * y + z)).abs() < 1e-14);
        assert!((out.value(1) - (e - y)).abs() < 1e-14);
        let jac = [[2.0 * x * y, x * x, 1.0], [z * e, -1.0, x * e]];
        let h0 = [
            [2.0 * y, 2.0 * x, 0.0],
            [2.0 * x, 0.0, 0.0],
            [0.0, 0.0, 0.0],
        ];
        let h1 = [
            [z * z * e, 0.0, e + x * z * e],
            [0.0, 0.0, 0.0],
            [e + x * z * e, 0.0, x * x * e],
        ];
        for j in 0..3 {
            for c in 0..2 {
                assert!((out.jacobian(c, j) - jac[c][j]).abs() < 1e-13);
            }
            for i in 0..3 {
                assert!((out.hessian(0, i, j) - h0[i][j]).abs() < 1e-13);
                assert!((out.hessian(1, i, j) - h1[i][j]).abs() < 1e-13);
            }
        }
        // The first-order pass agrees with the second-order one.
        let mut first = ElementOutput::new(3, 2);
        evaluate(&Poly, &[x, y, z], DerivativeOrder::Gradient, &mut first).unwrap();
        for c in 0..2 {
            for j in 0..3 {
                assert_eq!(first.jacobian(c, j), out.jacobian(c, j));
            }
        }
    }

    #[test]
    fn constant_outputs_get_zero_derivatives() {
        let mut out = ElementOutput::new(2, 1);
        // Dirty the buffer first: zeros must be written, not left over.
        evaluate(&Poly2, &[1.0, 2.0], DerivativeOrder::Hessian, &mut out).unwrap();
        evaluate(&Constant, &[1.0, 2.0], DerivativeOrder::Hessian, &mut out).unwrap();
        assert_eq!(out.value(0), 7.0);
        assert_eq!((out.jacobian(0, 0), out.jacobian(0, 1)), (0.0, 0.0));
        assert_eq!(out.hessian(0, 1, 1), 0.0);
    }

    struct Poly2;
    impl ElementFn<2, 1> for Poly2 {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 2]) -> [D; 1] {
            [v[0] * v[1] * v[1]]
        }
    }

    struct Log;
    impl ElementFn<1, 1> for Log {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 1]) -> [D; 1] {
            [v[0].ln()]
        }
    }

    #[test]
    fn non_finite_outputs_are_reported() {
        let mut out = ElementOutput::new(1, 1);
        let err = evaluate(&Log, &[-1.0], DerivativeOrder::Gradient, &mut out).unwrap_err();
        assert_eq!(err.output, 0);
        assert!(evaluate(&Log, &[2.0], DerivativeOrder::Value, &mut out).is_ok());
    }

    /// `[next0 - x y, next1 + 2 next0 - sin x]` over `[x, y | next0, next1]`.
    struct Split;
    impl SplitElementFn<2, 2, 2> for Split {
        fn eval_nonlinear<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 2]) -> [D; 2] {
            [-(v[0] * v[1]), -v[0].sin()]
        }
        fn linear_coefficients(&self) -> [[f64; 2]; 2] {
            [[1.0, 0.0], [2.0, 1.0]]
        }
    }

    /// The same function with every variable dual.
    struct Whole;
    impl ElementFn<4, 2> for Whole {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 4]) -> [D; 2] {
            [v[2] - v[0] * v[1], v[3] + v[2] * 2.0 - v[0].sin()]
        }
    }

    #[test]
    fn split_evaluation_equals_whole_evaluation() {
        let x = [0.3, -1.7, 2.5, 0.9];
        for order in [
            DerivativeOrder::Value,
            DerivativeOrder::Gradient,
            DerivativeOrder::Hessian,
        ] {
            let (mut split, mut whole) = (ElementOutput::new(4, 2), ElementOutput::new(4, 2));
            // Dirty the split buffer first: every entry must be rewritten.
            evaluate(
                &Whole,
                &[9.0, 9.0, 9.0, 9.0],
                DerivativeOrder::Hessian,
                &mut split,
            )
            .unwrap();
            evaluate_split(&Split, &x, order, &mut split).unwrap();
            evaluate(&Whole, &x, order, &mut whole).unwrap();
            assert_eq!(split.vars(), 4);
            for c in 0..2 {
                assert!((split.value(c) - whole.value(c)).abs() < 1e-15);
                if order == DerivativeOrder::Value {
                    continue;
                }
                for i in 0..4 {
                    assert!((split.jacobian(c, i) - whole.jacobian(c, i)).abs() < 1e-15);
                    if order == DerivativeOrder::Hessian {
                        for j in 0..4 {
                            assert!(
                                (split.hessian(c, i, j) - whole.hessian(c, i, j)).abs() < 1e-15
                            );
                        }
                    }
                }
            }
        }
    }

    /// Nonlinear in the variables `set` (coupled in a ring), linear in the rest.
    struct Ring<const K: usize> {
        set: Vec<usize>,
    }
    impl<const K: usize> ElementFn<K, 2> for Ring<K> {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; K]) -> [D; 2] {
            let s = self.set.len();
            let mut ring = D::from(0.0);
            for t in 0..s {
                ring += (v[self.set[t]] * v[self.set[(t + 1) % s]]).sin();
            }
            let mut linear = D::from(0.0);
            for (i, vi) in v.iter().enumerate() {
                linear += *vi * (i as f64 + 1.0);
            }
            [ring + linear, v[self.set[0]].exp() - linear * 0.5]
        }
    }

    /// Every route through `evaluate` (direct, probe then `Jet2<4>`,
    /// `Jet2<8>` or `Jet2<K>`, nonlinear sets in any position) gives the
    /// Hessians of an all-directions `Jet2<K>` evaluation.
    fn check_ring<const K: usize>(set: &[usize]) {
        check_ring_expecting::<K>(set, 0);
    }

    /// As `check_ring`, with `expected` as the nonlinear set expected (bits).
    fn check_ring_expecting<const K: usize>(set: &[usize], expected: u64) {
        let ring = Ring::<K> { set: set.to_vec() };
        let x: [f64; K] = std::array::from_fn(|i| 0.1 + 0.37 * i as f64);
        let mut out = ElementOutput::new(K, 2);
        out.expect_nonlinear(expected);
        evaluate(&ring, &x, DerivativeOrder::Hessian, &mut out).unwrap();
        let reference = ring.eval(&std::array::from_fn(|i| Jet2::<K>::variable(x[i], i)));
        if K > DIRECT_SECOND_ORDER {
            let mask = set.iter().fold(0u64, |m, &i| m | 1 << i);
            assert_eq!(out.found_nonlinear(), mask, "K = {K}, set {set:?}");
            // The expected set is used if it holds the true one and fits.
            let used = if mask & !expected == 0 && expected.count_ones() <= 8 {
                expected
            } else {
                mask
            };
            let vars: Vec<usize> = (0..K).filter(|&i| used >> i & 1 == 1).collect();
            assert_eq!(
                out.hessian_vars(),
                vars,
                "K = {K}, set {set:?}, expected {expected:b}"
            );
        }
        for (c, r) in reference.iter().enumerate() {
            assert_eq!(out.value(c), r.re);
            for i in 0..K {
                assert_eq!(out.jacobian(c, i), r.grad[i]);
                for j in 0..K {
                    let (got, want) = (out.hessian(c, i, j), r.hess[i][j]);
                    assert!(
                        (got - want).abs() <= 1e-14 * (1.0 + want.abs()),
                        "K = {K}, set {set:?}: H{c}[{i}][{j}] = {got}, want {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_first_order_evaluation_leaves_no_stale_second_derivatives() {
        let mut out = ElementOutput::new(3, 2);
        evaluate(&Poly, &[0.7, -1.3, 0.4], DerivativeOrder::Hessian, &mut out).unwrap();
        assert!(!out.hessian_vars().is_empty() && out.hessian(0, 0, 0) != 0.0);
        evaluate(
            &Poly,
            &[0.7, -1.3, 0.4],
            DerivativeOrder::Gradient,
            &mut out,
        )
        .unwrap();
        assert!(out.hessian_vars().is_empty());
        assert_eq!(out.hessian(0, 0, 0), 0.0);
    }

    #[test]
    fn every_second_order_route_matches_a_full_jet() {
        check_ring::<3>(&[0, 2]); // direct
        check_ring::<8>(&[1, 4, 6]); // probe, Jet2<4>
        check_ring::<8>(&[0, 1, 2, 3, 6, 7]); // probe, Jet2<6>
        check_ring::<8>(&[0, 1, 2, 3, 4, 6, 7]); // probe, Jet2<8> = Jet2<K>
        check_ring::<12>(&[11, 2, 5, 7, 9]); // probe, Jet2<8>
        check_ring::<12>(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 10]); // probe, Jet2<12>
    }

    /// One `Probe2` pass when the expected nonlinear set holds the true
    /// one (exactly or a superset, in any bucket of directions), the probe
    /// and a `Jet2` pass when it misses a variable or is too large: the
    /// same values, Jacobian and Hessians every time.
    #[test]
    fn an_expected_nonlinear_set_changes_the_route_not_the_result() {
        check_ring_expecting::<8>(&[1, 4, 6], 0b0101_0010); // exact, Probe2<8, 4>
        check_ring_expecting::<8>(&[1, 4, 6], 0b0111_0011); // superset, Probe2<8, 6>
        check_ring_expecting::<8>(&[1, 4, 6], 0b1111_1111); // superset, Probe2<8, 8>
        check_ring_expecting::<8>(&[1, 4, 6], 0b0001_0010); // misses 6: Jet2<4> again
        check_ring_expecting::<5>(&[0, 2, 4], 0b1_1111); // Probe2<5, 5>
        check_ring_expecting::<12>(&[11, 2, 5, 7, 9], 0b1110_1010_0100); // Probe2<12, 6>
        check_ring_expecting::<12>(&[11, 2], 0b1111_1111_1111); // 12 expected: two passes
        check_ring_expecting::<12>(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 10], 0b101_1111_1111); // too many
        // Bits beyond the element's variables are ignored.
        check_ring_expecting::<8>(&[1, 4, 6], 0b0101_0010 | 1 << 40);
    }

    /// An expectation is used once: the next evaluation without one takes
    /// the probe's two passes, and a first-order evaluation reports none.
    #[test]
    fn an_expectation_is_used_once() {
        let ring = Ring::<8> { set: vec![1, 4, 6] };
        let x: [f64; 8] = std::array::from_fn(|i| 0.2 + 0.3 * i as f64);
        let mut out = ElementOutput::new(8, 2);
        out.expect_nonlinear(0xff);
        evaluate(&ring, &x, DerivativeOrder::Hessian, &mut out).unwrap();
        assert_eq!(out.hessian_vars().len(), 8);
        evaluate(&ring, &x, DerivativeOrder::Hessian, &mut out).unwrap();
        assert_eq!(out.hessian_vars(), &[1, 4, 6]);
        out.expect_nonlinear(0xff);
        evaluate(&ring, &x, DerivativeOrder::Gradient, &mut out).unwrap();
        assert_eq!(out.found_nonlinear(), 0);
        evaluate(&ring, &x, DerivativeOrder::Hessian, &mut out).unwrap();
        assert_eq!(out.hessian_vars(), &[1, 4, 6]);
    }
}
