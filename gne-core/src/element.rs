//! Elements: small vector functions of a few variables, differentiated with
//! forward-mode dual numbers.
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

use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual2SVec64, DualNum, DualSVec64};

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
}

/// An element's output was not finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("element output {output} is not finite (value, derivative or input was NaN or infinite)")]
pub struct NonFiniteElement {
    /// Index of the first output whose value or derivatives were not finite.
    pub output: usize,
}

/// Preallocated storage for the result of one element evaluation.
///
/// Sized once for the largest element of a game (`max_vars`, `max_outputs`);
/// [`evaluate`] records the actual `K` and `M` of the element it evaluated.
/// Layout: the Jacobian is row-major (`output * K + var`), the Hessians are
/// stacked row-major matrices (`(output * K + i) * K + j`).
#[derive(Debug, Clone)]
pub struct ElementOutput {
    vars: usize,
    outputs: usize,
    values: Vec<f64>,
    jacobian: Vec<f64>,
    hessians: Vec<f64>,
}

impl ElementOutput {
    /// Storage for elements of at most `max_vars` variables and `max_outputs` outputs.
    pub fn new(max_vars: usize, max_outputs: usize) -> Self {
        Self {
            vars: 0,
            outputs: 0,
            values: vec![0.0; max_outputs],
            jacobian: vec![0.0; max_outputs * max_vars],
            hessians: vec![0.0; max_outputs * max_vars * max_vars],
        }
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

    /// `d2 output_c / d var_i d var_j`.
    pub fn hessian(&self, c: usize, i: usize, j: usize) -> f64 {
        self.hessians[(c * self.vars + i) * self.vars + j]
    }

    fn check_finite(&self, order: DerivativeOrder) -> Result<(), NonFiniteElement> {
        let (k, m) = (self.vars, self.outputs);
        for c in 0..m {
            let mut ok = self.values[c].is_finite();
            if order != DerivativeOrder::Value {
                ok &= self.jacobian[c * k..(c + 1) * k]
                    .iter()
                    .all(|v| v.is_finite());
            }
            if order == DerivativeOrder::Hessian {
                ok &= self.hessians[c * k * k..(c + 1) * k * k]
                    .iter()
                    .all(|v| v.is_finite());
            }
            if !ok {
                return Err(NonFiniteElement { output: c });
            }
        }
        Ok(())
    }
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
    out.vars = K;
    out.outputs = M;
    match order {
        DerivativeOrder::Value => {
            let v: [f64; K] = std::array::from_fn(|i| x[i]);
            let r = element.eval(&v);
            out.values[..M].copy_from_slice(&r);
        }
        DerivativeOrder::Gradient => {
            let v: [DualSVec64<K>; K] = std::array::from_fn(|i| {
                let mut d = DualSVec64::<K>::from_re(x[i]);
                d.eps = Derivative::derivative_generic(Const::<K>, U1, i);
                d
            });
            let r = element.eval(&v);
            for (c, rc) in r.iter().enumerate() {
                out.values[c] = rc.re;
                let row = &mut out.jacobian[c * K..(c + 1) * K];
                match &rc.eps.0 {
                    Some(g) => row.copy_from_slice(g.as_slice()),
                    None => row.fill(0.0),
                }
            }
        }
        DerivativeOrder::Hessian => {
            let v: [Dual2SVec64<K>; K] =
                std::array::from_fn(|i| Dual2SVec64::<K>::from_re(x[i]).derivative(i));
            let r = element.eval(&v);
            for (c, rc) in r.iter().enumerate() {
                out.values[c] = rc.re;
                let row = &mut out.jacobian[c * K..(c + 1) * K];
                match &rc.v1.0 {
                    Some(g) => row.copy_from_slice(g.as_slice()),
                    None => row.fill(0.0),
                }
                let hess = &mut out.hessians[c * K * K..(c + 1) * K * K];
                match &rc.v2.0 {
                    // Symmetric, so column-major storage reads the same row-major.
                    Some(h) => hess.copy_from_slice(h.as_slice()),
                    None => hess.fill(0.0),
                }
            }
        }
    }
    out.check_finite(order)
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

/// Adapts the nonlinear part of a [`SplitElementFn`] to [`ElementFn`].
struct NonlinearPart<'a, E, const L: usize>(&'a E);

impl<const N: usize, const L: usize, const M: usize, E: SplitElementFn<N, L, M>> ElementFn<N, M>
    for NonlinearPart<'_, E, L>
{
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; N]) -> [D; M] {
        self.0.eval_nonlinear(v)
    }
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
    let (nonlinear, linear) = x.split_at(N);
    // Evaluate the nonlinear part into the front of the buffers, then spread
    // it to the full width from the back so nothing is overwritten early.
    evaluate(&NonlinearPart::<E, L>(element), nonlinear, order, out)?;
    let a = element.linear_coefficients();
    out.vars = k;
    for c in 0..M {
        out.values[c] += (0..L).map(|j| a[c][j] * linear[j]).sum::<f64>();
    }
    if order == DerivativeOrder::Hessian {
        for c in (0..M).rev() {
            for i in (0..k).rev() {
                for j in (0..k).rev() {
                    out.hessians[(c * k + i) * k + j] = if i < N && j < N {
                        out.hessians[(c * N + i) * N + j]
                    } else {
                        0.0
                    };
                }
            }
        }
    }
    if order != DerivativeOrder::Value {
        for c in (0..M).rev() {
            for j in (0..k).rev() {
                out.jacobian[c * k + j] = if j < N {
                    out.jacobian[c * N + j]
                } else {
                    a[c][j - N]
                };
            }
        }
    }
    out.check_finite(order)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f(x, y, z) = [x^2 y + z, exp(x z) - y]`
    struct Poly;
    impl ElementFn<3, 2> for Poly {
        fn eval<D: DualNum<Primitive = f64> + Copy>(&self, v: &[D; 3]) -> [D; 2] {
            [v[0] * v[0] * v[1] + v[2], (v[0] * v[2]).exp() - v[1]]
        }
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
}
