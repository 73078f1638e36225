//! Derivatives of elements in a parameter of the game, with the same dual
//! numbers as their derivatives in the variables.
//!
//! The KKT residual `F(z; p)` depends on a parameter `p` through the
//! elements that read it. Its derivative `dF/dp` needs, per element, the
//! derivative of the outputs in `p` and the mixed second derivatives
//! `d2 g / dx dp`: one forward pass over [`ParamDual`]s, hyper-dual numbers
//! with one direction per element variable and one for `p`
//! (`O(K)` per operation, like a first-order dual number, not `O(K^2)`).
//!
//! In the code that `game!` generates, a parameter read becomes a
//! [`ParamScalar`]: the parameter's value, carrying the `p` direction when it
//! is the parameter being differentiated. It behaves as an `f64` in every
//! place where the generated code can put one (arithmetic with `f64`, with
//! itself and with the element's dual numbers, comparisons, the usual
//! functions), so the element's expression is the same text with its
//! parameter reads exchanged. [`evaluate_parameter`] runs such an
//! expression and stores the result in an [`ElementOutput`]: the derivative
//! of output `c` in `p` as its *value*, `d2 g_c / dx_j dp` as its
//! *Jacobian* entry `(c, j)`. The KKT assembly scatters that exactly as it
//! scatters an ordinary evaluation, which gives `dF/dp` (see
//! [`crate::game::sensitivity`]).
//!
//! ```
//! use gne_core::element::ElementOutput;
//! use gne_core::parameter::{evaluate_parameter, ParamDual, ParamScalar};
//!
//! // g(x, y; t) = x * t * t + y, differentiated in t at t = 3.
//! let t = ParamScalar::<1>::seeded(3.0);
//! let mut out = ElementOutput::new(2, 1);
//! // x enters with duals; y (linear, coefficient 1) does not depend on t.
//! evaluate_parameter(&[2.0], 2, |v: &[ParamDual<1>; 1]| [v[0] * t * t], &mut out).unwrap();
//! assert_eq!(out.value(0), 2.0 * 2.0 * 3.0); // dg/dt = 2 x t
//! assert_eq!(out.jacobian(0, 0), 2.0 * 3.0); // d2g/dx dt = 2 t
//! assert_eq!(out.jacobian(0, 1), 0.0);
//! ```

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::{Const, SMatrix, U1};
use num_dual::{Derivative, DualNum, HyperDualVec};

use crate::element::{ElementOutput, NonFiniteElement};
use crate::game::ParameterEntry;

/// A hyper-dual number over `K` element variables (`eps1`) and one
/// parameter (`eps2`): the value, its gradient in the variables, its
/// derivative in the parameter and the mixed derivatives (`eps1eps2`).
pub type ParamDual<const K: usize> = HyperDualVec<f64, Const<K>, Const<1>>;

/// A parameter's value inside an element differentiated in a parameter: an
/// `f64` for arithmetic, carrying the parameter direction if it is the one
/// being differentiated (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamScalar<const K: usize>(pub ParamDual<K>);

impl<const K: usize> ParamScalar<K> {
    /// A parameter that is not being differentiated.
    pub fn constant(value: f64) -> Self {
        Self(ParamDual::from_re(value))
    }

    /// The parameter being differentiated, at `value`.
    pub fn seeded(value: f64) -> Self {
        Self(ParamDual::new(
            value,
            Derivative::none(),
            Derivative::some(SMatrix::<f64, 1, 1>::new(1.0)),
            Derivative::none(),
        ))
    }

    /// Its value.
    pub fn value(&self) -> f64 {
        self.0.re
    }
}

impl<const K: usize> From<f64> for ParamScalar<K> {
    fn from(value: f64) -> Self {
        Self::constant(value)
    }
}

impl<const K: usize> From<ParamScalar<K>> for ParamDual<K> {
    fn from(p: ParamScalar<K>) -> Self {
        p.0
    }
}

/// `ParamScalar op ParamScalar`, `ParamScalar op f64`, `f64 op ParamScalar`
/// (all `ParamScalar`), and with the element's dual numbers on either side
/// (a `ParamDual`).
macro_rules! arithmetic {
    ($($trait:ident $method:ident),*) => {$(
        impl<const K: usize> $trait for ParamScalar<K> {
            type Output = Self;
            #[inline]
            fn $method(self, rhs: Self) -> Self {
                Self(self.0.$method(rhs.0))
            }
        }
        impl<const K: usize> $trait<f64> for ParamScalar<K> {
            type Output = Self;
            #[inline]
            fn $method(self, rhs: f64) -> Self {
                Self(self.0.$method(rhs))
            }
        }
        impl<const K: usize> $trait<ParamScalar<K>> for f64 {
            type Output = ParamScalar<K>;
            #[inline]
            fn $method(self, rhs: ParamScalar<K>) -> ParamScalar<K> {
                ParamScalar(ParamDual::from_re(self).$method(rhs.0))
            }
        }
        impl<const K: usize> $trait<ParamDual<K>> for ParamScalar<K> {
            type Output = ParamDual<K>;
            #[inline]
            fn $method(self, rhs: ParamDual<K>) -> ParamDual<K> {
                self.0.$method(rhs)
            }
        }
        impl<const K: usize> $trait<ParamScalar<K>> for ParamDual<K> {
            type Output = ParamDual<K>;
            #[inline]
            fn $method(self, rhs: ParamScalar<K>) -> ParamDual<K> {
                self.$method(rhs.0)
            }
        }
    )*};
}
arithmetic!(Add add, Sub sub, Mul mul, Div div);

impl<const K: usize> Neg for ParamScalar<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self(-self.0)
    }
}

impl<const K: usize> PartialEq<f64> for ParamScalar<K> {
    fn eq(&self, other: &f64) -> bool {
        self.0.re == *other
    }
}

impl<const K: usize> PartialEq<ParamScalar<K>> for f64 {
    fn eq(&self, other: &ParamScalar<K>) -> bool {
        *self == other.0.re
    }
}

impl<const K: usize> PartialOrd for ParamScalar<K> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.0.re.partial_cmp(&other.0.re)
    }
}

impl<const K: usize> PartialOrd<f64> for ParamScalar<K> {
    fn partial_cmp(&self, other: &f64) -> Option<Ordering> {
        self.0.re.partial_cmp(other)
    }
}

impl<const K: usize> PartialOrd<ParamScalar<K>> for f64 {
    fn partial_cmp(&self, other: &ParamScalar<K>) -> Option<Ordering> {
        self.partial_cmp(&other.0.re)
    }
}

/// The functions of `f64` that a parameter can be the receiver of in an
/// element differentiated in a parameter. `game!` keeps this list
/// ([`METHODS`]); a parameter given to any other function or method is
/// reported as not differentiable there.
macro_rules! unary {
    ($($name:ident),*) => {
        impl<const K: usize> ParamScalar<K> {
            $(
                #[doc = concat!("`f64::", stringify!($name), "` with its derivatives.")]
                #[inline]
                pub fn $name(self) -> Self {
                    Self(self.0.$name())
                }
            )*
        }
        /// The methods a parameter can be the receiver of (see [`ParamScalar`]).
        pub const METHODS: &[&str] = &[$(stringify!($name),)* "powi", "powf", "abs"];
    };
}
unary!(
    sqrt, cbrt, exp, exp2, ln, log2, log10, sin, cos, tan, asin, acos, atan, sinh, cosh, tanh,
    recip
);

impl<const K: usize> ParamScalar<K> {
    /// `f64::powi` with its derivatives.
    #[inline]
    pub fn powi(self, n: i32) -> Self {
        Self(self.0.powi(n))
    }

    /// `f64::powf` with its derivatives (a constant exponent).
    #[inline]
    pub fn powf(self, n: f64) -> Self {
        Self(self.0.powf(n))
    }

    /// `f64::abs` with its derivatives (the derivative of `|p|` at `p = 0`
    /// is taken as 0 from both sides).
    #[inline]
    pub fn abs(self) -> Self {
        if self.0.re < 0.0 { -self } else { self }
    }
}

/// Parameter `field` of [`Game::parameters`](crate::game::Game::parameters)
/// as an element differentiated in `entry` reads it: `value`, seeded if
/// `entry` is this scalar.
///
/// ```
/// use gne_core::game::ParameterEntry;
/// use gne_core::parameter::{scalar, ParamScalar};
/// let entry = ParameterEntry { field: 1, index: 0 };
/// assert_eq!(scalar::<2>(3.0, 1, entry), ParamScalar::seeded(3.0));
/// assert_eq!(scalar::<2>(3.0, 0, entry), ParamScalar::constant(3.0));
/// ```
#[inline]
pub fn scalar<const K: usize>(value: f64, field: usize, entry: ParameterEntry) -> ParamScalar<K> {
    if entry.field == field && entry.index == 0 {
        ParamScalar::seeded(value)
    } else {
        ParamScalar::constant(value)
    }
}

/// As [`scalar`] for an array parameter: entry `entry.index` seeded if
/// `entry` names this field.
#[inline]
pub fn array<const K: usize, const L: usize>(
    values: &[f64; L],
    field: usize,
    entry: ParameterEntry,
) -> [ParamScalar<K>; L] {
    let seeded = (entry.field == field).then_some(entry.index);
    std::array::from_fn(|i| {
        if seeded == Some(i) {
            ParamScalar::seeded(values[i])
        } else {
            ParamScalar::constant(values[i])
        }
    })
}

/// As [`scalar`] for an array of arrays, its entries numbered row by row
/// (`[r][c]` is entry `r C + c`).
#[inline]
pub fn matrix<const K: usize, const R: usize, const C: usize>(
    values: &[[f64; C]; R],
    field: usize,
    entry: ParameterEntry,
) -> [[ParamScalar<K>; C]; R] {
    let seeded = (entry.field == field).then_some(entry.index);
    std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            if seeded == Some(r * C + c) {
                ParamScalar::seeded(values[r][c])
            } else {
                ParamScalar::constant(values[r][c])
            }
        })
    })
}

/// Evaluates `f`, an element's expression over its first `N` variables with
/// one parameter seeded ([`ParamScalar::seeded`]), at `x` (those `N`
/// values), and stores the derivative of every output in the parameter as
/// its value and `d2 g_c / dx_j dp` as the Jacobian entry `(c, j)`, for
/// `vars` variables in all: entries `N..vars` (variables that enter
/// linearly with constant coefficients) are zero.
///
/// # Errors
/// [`NonFiniteElement`] if a derivative is NaN or infinite.
///
/// # Panics
/// If `x.len() != N`, `vars < N` or `out` is too small (fixed by the game
/// structure, not by user input).
pub fn evaluate_parameter<const N: usize, const M: usize>(
    x: &[f64],
    vars: usize,
    f: impl FnOnce(&[ParamDual<N>; N]) -> [ParamDual<N>; M],
    out: &mut ElementOutput,
) -> Result<(), NonFiniteElement> {
    assert_eq!(x.len(), N, "element expects {N} dual variables");
    assert!(
        vars >= N && out.fits(vars, M),
        "element output buffer too small"
    );
    let v: [ParamDual<N>; N] = std::array::from_fn(|i| {
        ParamDual::new(
            x[i],
            Derivative::derivative_generic(Const::<N>, U1, i),
            Derivative::none(),
            Derivative::none(),
        )
    });
    let r = f(&v);
    out.store_parameter_derivative(vars, M, |c, row| {
        row[..N].copy_from_slice(r[c].eps1eps2.unwrap_generic(Const::<N>, U1).as_slice());
        row[N..].fill(0.0);
        r[c].eps2.unwrap_generic(U1, U1)[(0, 0)]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central difference of `g(t)`'s value and of `dg/dx` in `t`.
    fn check(g: impl Fn(ParamDual<1>, ParamScalar<1>) -> ParamDual<1>, x: f64, t: f64) {
        let mut out = ElementOutput::new(1, 1);
        let seeded = ParamScalar::seeded(t);
        evaluate_parameter(&[x], 1, |v: &[ParamDual<1>; 1]| [g(v[0], seeded)], &mut out).unwrap();
        let h = 1e-6;
        let at = |x: f64, t: f64| {
            let v = ParamDual::new(
                x,
                Derivative::derivative_generic(Const::<1>, U1, 0),
                Derivative::none(),
                Derivative::none(),
            );
            let r = g(v, ParamScalar::constant(t));
            (r.re, r.eps1.unwrap_generic(Const::<1>, U1)[0])
        };
        let (plus, minus) = (at(x, t + h), at(x, t - h));
        let dp = (plus.0 - minus.0) / (2.0 * h);
        let mixed = (plus.1 - minus.1) / (2.0 * h);
        assert!(
            (out.value(0) - dp).abs() < 1e-6 * (1.0 + dp.abs()),
            "{} vs {dp}",
            out.value(0)
        );
        assert!((out.jacobian(0, 0) - mixed).abs() < 1e-6 * (1.0 + mixed.abs()));
    }

    #[test]
    fn derivatives_in_the_parameter_match_differences() {
        check(|x, t| x * t * t + t.sin() * 2.0, 0.7, 1.3);
        check(|x, t| (x - t) * (x - t) / (1.0 + t), 0.2, 0.4);
        check(
            |x, t| x.sin() * (3.0 - t) + ParamDual::from(t.exp()),
            1.1,
            -0.5,
        );
        check(
            |x, t| x * (2.0 * t).powi(3) - ParamDual::from(t.sqrt()),
            0.3,
            2.0,
        );
    }

    #[test]
    fn an_unseeded_parameter_has_no_derivative_and_compares_as_its_value() {
        let mut out = ElementOutput::new(2, 1);
        let t = ParamScalar::<1>::constant(2.0);
        evaluate_parameter(&[1.5], 2, |v: &[ParamDual<1>; 1]| [v[0] * t], &mut out).unwrap();
        assert_eq!(
            (out.value(0), out.jacobian(0, 0), out.jacobian(0, 1)),
            (0.0, 0.0, 0.0)
        );
        assert!(t > 1.0 && 3.0 > t && t == 2.0 && t.abs() == 2.0 && (-t).abs() == 2.0);
    }

    #[test]
    fn a_non_finite_derivative_is_an_error() {
        let mut out = ElementOutput::new(1, 1);
        let t = ParamScalar::<1>::seeded(0.0);
        let r = evaluate_parameter(
            &[1.0],
            1,
            |v: &[ParamDual<1>; 1]| [v[0] * t.sqrt()],
            &mut out,
        );
        assert!(r.is_err());
    }
}
