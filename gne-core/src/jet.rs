//! Forward-mode jets: fast dual numbers for the element derivatives.
//!
//! [`Jet1<K>`] carries a value and its gradient in `K` directions, and
//! [`Jet2<K>`] the value, gradient and Hessian. [`Probe<K>`] is a `Jet1`
//! that also finds which variables enter nonlinearly, and [`Probe2<K, C>`]
//! a `Probe` with the Hessian in its first `C` directions. All implement num-dual's
//! [`DualNum`], so every user function written generic over
//! `D: DualNum<Primitive = f64> + Copy` runs on them unchanged; they are what
//! [`evaluate`](crate::element::evaluate) uses.
//!
//! Why not num-dual's own `DualSVec64` / `Dual2SVec64`: those keep each
//! derivative part in an `Option` of an nalgebra matrix, so every operation
//! branches on presence and moves values through generic matrix code. On the
//! racing game's RK4 bicycle step a `Dual2SVec64<8>` product cost about
//! 0.4 us. Here the parts are plain arrays, every operation is a fixed-size
//! loop the compiler unrolls and vectorises, and a product forms the Hessian
//! in one pass: `h = a.h b + b.h a + a.g b.g' + b.g a.g'` (symmetric by
//! construction, since both outer products are added). Measured numbers are
//! in `docs/performance.md`.
//!
//! Comparisons look at the value only (as in num-dual), so code that
//! branches on values takes the same path as with `f64`.
//!
//! ```
//! use gne_core::jet::Jet2;
//! use num_dual::DualNum;
//!
//! // f(x, y) = x^2 sin(y)
//! let x = Jet2::<2>::variable(1.5, 0);
//! let y = Jet2::<2>::variable(0.3, 1);
//! let f = x * x * y.sin();
//! assert!((f.re - 1.5f64.powi(2) * 0.3f64.sin()).abs() < 1e-15);
//! assert!((f.grad[1] - 1.5f64.powi(2) * 0.3f64.cos()).abs() < 1e-15);
//! assert!((f.hess[0][1] - 2.0 * 1.5 * 0.3f64.cos()).abs() < 1e-15);
//! assert_eq!(f.hess[0][1], f.hess[1][0]);
//! ```

use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};

/// A value with its gradient in `K` directions (first-order forward mode).
#[derive(Clone, Copy)]
pub struct Jet1<const K: usize> {
    /// The value.
    pub re: f64,
    /// `d value / d v_i`.
    pub grad: [f64; K],
}

/// A value with its gradient and Hessian in `K` directions (second-order
/// forward mode). `hess` is symmetric.
#[derive(Clone, Copy)]
pub struct Jet2<const K: usize> {
    /// The value.
    pub re: f64,
    /// `d value / d v_i`.
    pub grad: [f64; K],
    /// `d2 value / d v_i d v_j`.
    pub hess: [[f64; K]; K],
}

impl<const K: usize> Jet1<K> {
    /// A constant (all derivatives zero).
    #[inline]
    pub fn constant(re: f64) -> Self {
        Self { re, grad: [0.0; K] }
    }

    /// The `i`-th independent variable at `re` (gradient `e_i`).
    #[inline]
    pub fn variable(re: f64, i: usize) -> Self {
        let mut j = Self::constant(re);
        j.grad[i] = 1.0;
        j
    }

    /// `f(self)` from `f0 = f(re)`, `f1 = f'(re)` (`f2` is unused here).
    #[inline]
    fn chain(&self, f0: f64, f1: f64, _f2: f64) -> Self {
        Self {
            re: f0,
            grad: first::chain(&self.grad, f1),
        }
    }

    /// `f(self, other)` from the value and first partials (second unused).
    #[inline]
    fn chain2(&self, other: &Self, f0: f64, partials: (f64, f64), _second: [f64; 3]) -> Self {
        Self {
            re: f0,
            grad: first::chain2(&self.grad, &other.grad, partials),
        }
    }

    #[inline]
    fn mul_jet(&self, other: &Self) -> Self {
        let (a, b) = (self.re, other.re);
        Self {
            re: a * b,
            grad: first::mul(&self.grad, &other.grad, a, b),
        }
    }

    #[inline]
    fn div_jet(&self, other: &Self) -> Self {
        let q = self.re / other.re;
        Self {
            re: q,
            grad: first::div(&self.grad, &other.grad, q, 1.0 / other.re),
        }
    }

    #[inline]
    fn combine(&self, other: &Self, sign: f64) -> Self {
        Self {
            re: self.re + sign * other.re,
            grad: first::combine(&self.grad, &other.grad, sign),
        }
    }

    #[inline]
    fn scaled(&self, s: f64) -> Self {
        Self {
            re: self.re * s,
            grad: first::scaled(&self.grad, s),
        }
    }

    #[inline]
    fn derivatives_zero(&self) -> bool {
        self.grad.iter().all(|&g| g == 0.0)
    }
}

impl<const K: usize> Jet2<K> {
    /// A constant (all derivatives zero).
    #[inline]
    pub fn constant(re: f64) -> Self {
        Self {
            re,
            grad: [0.0; K],
            hess: [[0.0; K]; K],
        }
    }

    /// The `i`-th independent variable at `re` (gradient `e_i`, Hessian 0).
    #[inline]
    pub fn variable(re: f64, i: usize) -> Self {
        let mut j = Self::constant(re);
        j.grad[i] = 1.0;
        j
    }

    /// `f(self)` from `f0 = f(re)`, `f1 = f'(re)`, `f2 = f''(re)`.
    #[inline]
    fn chain(&self, f0: f64, f1: f64, f2: f64) -> Self {
        Self {
            re: f0,
            grad: first::chain(&self.grad, f1),
            hess: second::chain(&self.hess, &self.grad, f1, f2),
        }
    }

    /// `f(a, b)` from the value, the partials `(fa, fb)` and the second
    /// partials `[faa, fab, fbb]`.
    #[inline]
    fn chain2(&self, other: &Self, f0: f64, partials: (f64, f64), second: [f64; 3]) -> Self {
        Self {
            re: f0,
            grad: first::chain2(&self.grad, &other.grad, partials),
            hess: second::chain2(
                (&self.hess, &self.grad),
                (&other.hess, &other.grad),
                partials,
                second,
            ),
        }
    }

    #[inline]
    fn mul_jet(&self, other: &Self) -> Self {
        let (a, b) = (self.re, other.re);
        Self {
            re: a * b,
            grad: first::mul(&self.grad, &other.grad, a, b),
            hess: second::mul((&self.hess, &self.grad), (&other.hess, &other.grad), a, b),
        }
    }

    #[inline]
    fn div_jet(&self, other: &Self) -> Self {
        let q = self.re / other.re;
        let inv = 1.0 / other.re;
        let grad = first::div(&self.grad, &other.grad, q, inv);
        Self {
            re: q,
            grad,
            hess: second::div(&self.hess, (&other.hess, &other.grad), &grad, q, inv),
        }
    }

    #[inline]
    fn combine(&self, other: &Self, sign: f64) -> Self {
        Self {
            re: self.re + sign * other.re,
            grad: first::combine(&self.grad, &other.grad, sign),
            hess: second::combine(&self.hess, &other.hess, sign),
        }
    }

    #[inline]
    fn scaled(&self, s: f64) -> Self {
        Self {
            re: self.re * s,
            grad: first::scaled(&self.grad, s),
            hess: second::scaled(&self.hess, s),
        }
    }

    #[inline]
    fn derivatives_zero(&self) -> bool {
        self.grad.iter().all(|&g| g == 0.0) && self.hess.iter().flatten().all(|&h| h == 0.0)
    }
}

/// Gradient rules, shared by every jet: results built with
/// `from_fn` rather than by copying an operand and overwriting it (a
/// `Jet2<8>` is 584 bytes, and the copy cost as much as the arithmetic).
mod first {
    #[inline]
    pub(super) fn chain<const K: usize>(g: &[f64; K], f1: f64) -> [f64; K] {
        std::array::from_fn(|i| f1 * g[i])
    }

    #[inline]
    pub(super) fn chain2<const K: usize>(
        a: &[f64; K],
        b: &[f64; K],
        (fa, fb): (f64, f64),
    ) -> [f64; K] {
        std::array::from_fn(|i| fa * a[i] + fb * b[i])
    }

    /// The gradient of `a b` from the operands' gradients and values.
    #[inline]
    pub(super) fn mul<const K: usize>(ga: &[f64; K], gb: &[f64; K], a: f64, b: f64) -> [f64; K] {
        std::array::from_fn(|i| ga[i] * b + gb[i] * a)
    }

    /// The gradient of `q = a / b`: `(a.g - q b.g) / b`, with `inv = 1 / b`.
    #[inline]
    pub(super) fn div<const K: usize>(ga: &[f64; K], gb: &[f64; K], q: f64, inv: f64) -> [f64; K] {
        std::array::from_fn(|i| (ga[i] - q * gb[i]) * inv)
    }

    #[inline]
    pub(super) fn combine<const K: usize>(a: &[f64; K], b: &[f64; K], sign: f64) -> [f64; K] {
        std::array::from_fn(|i| a[i] + sign * b[i])
    }

    #[inline]
    pub(super) fn scaled<const K: usize>(g: &[f64; K], s: f64) -> [f64; K] {
        std::array::from_fn(|i| g[i] * s)
    }
}

/// Hessian rules over `C` directions, from Hessians and the gradients in
/// the same directions; shared by [`Jet2`] and [`Probe2`].
mod second {
    type Hess<const C: usize> = [[f64; C]; C];

    /// The symmetric matrix with upper triangle `f(i, j)`, `i <= j`. Each
    /// rule below is symmetric in `(i, j)` in floating point too (its
    /// inputs are, and it adds the same products), so computing half and
    /// mirroring gives the same bits for fewer operations.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // (i, j) index two entries
    fn symmetric<const C: usize>(f: impl Fn(usize, usize) -> f64) -> Hess<C> {
        let mut h = [[0.0; C]; C];
        for i in 0..C {
            for j in i..C {
                let v = f(i, j);
                h[i][j] = v;
                h[j][i] = v;
            }
        }
        h
    }

    /// `f1 h + f2 g g'`.
    #[inline]
    pub(super) fn chain<const C: usize>(h: &Hess<C>, g: &[f64; C], f1: f64, f2: f64) -> Hess<C> {
        // f2 (g_i g_j), not (f2 g_i) g_j: exactly symmetric.
        symmetric(|i, j| f1 * h[i][j] + f2 * (g[i] * g[j]))
    }

    #[inline]
    pub(super) fn chain2<const C: usize>(
        (ha, a): (&Hess<C>, &[f64; C]),
        (hb, b): (&Hess<C>, &[f64; C]),
        (fa, fb): (f64, f64),
        [faa, fab, fbb]: [f64; 3],
    ) -> Hess<C> {
        symmetric(|i, j| {
            fa * ha[i][j]
                + fb * hb[i][j]
                + faa * (a[i] * a[j])
                + fab * (a[i] * b[j] + b[i] * a[j])
                + fbb * (b[i] * b[j])
        })
    }

    /// The Hessian of `a b`: `a.h b + b.h a + a.g b.g' + b.g a.g'`.
    #[inline]
    pub(super) fn mul<const C: usize>(
        (ha, ga): (&Hess<C>, &[f64; C]),
        (hb, gb): (&Hess<C>, &[f64; C]),
        a: f64,
        b: f64,
    ) -> Hess<C> {
        symmetric(|i, j| ha[i][j] * b + hb[i][j] * a + (ga[i] * gb[j] + gb[i] * ga[j]))
    }

    /// The Hessian of `q = a / b` from the quotient's gradient `gq`:
    /// `(a.h - q b.h - gq b.g' - b.g gq') / b`, with `inv = 1 / b`.
    #[inline]
    pub(super) fn div<const C: usize>(
        ha: &Hess<C>,
        (hb, gb): (&Hess<C>, &[f64; C]),
        gq: &[f64; C],
        q: f64,
        inv: f64,
    ) -> Hess<C> {
        symmetric(|i, j| (ha[i][j] - q * hb[i][j] - (gq[i] * gb[j] + gb[i] * gq[j])) * inv)
    }

    #[inline]
    pub(super) fn combine<const C: usize>(a: &Hess<C>, b: &Hess<C>, sign: f64) -> Hess<C> {
        std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + sign * b[i][j]))
    }

    #[inline]
    pub(super) fn scaled<const C: usize>(h: &Hess<C>, s: f64) -> Hess<C> {
        std::array::from_fn(|i| std::array::from_fn(|j| h[i][j] * s))
    }
}

/// A first-order jet that also records, structurally, which variables can
/// have nonzero second derivatives: the *nonlinear set* of the function at
/// this point (with the branches the values take here).
///
/// [`evaluate`](crate::element::evaluate) runs it once to get the values,
/// the Jacobian and the nonlinear set `S`, and then a [`Jet2`] over `S`
/// only: on the racing game's bicycle step on a straight, `S` holds 4 of
/// its 8 variables (speed, heading error, acceleration, steering; the
/// positions enter linearly), and a `Jet2<4>` costs a fraction of a
/// `Jet2<8>`. It behaves as a second-order type (`NDERIV = 2`) so that code
/// that branches on the order takes the same path as under [`Jet2`].
///
/// The rules: a sum or a scaling keeps the operands' sets, a product of two
/// non-constant operands adds both dependency sets (its Hessian has their
/// cross terms), and any other nonlinear function adds its argument's
/// dependencies. At most 64 variables.
#[derive(Clone, Copy)]
pub struct Probe<const K: usize> {
    /// The value.
    pub re: f64,
    /// `d value / d v_i`.
    pub grad: [f64; K],
    /// Bit `i`: the value depends on variable `i`.
    pub depends: u64,
    /// Bit `i`: a second derivative involving variable `i` may be nonzero.
    pub nonlinear: u64,
}

impl<const K: usize> Probe<K> {
    /// A constant.
    #[inline]
    pub fn constant(re: f64) -> Self {
        Self {
            re,
            grad: [0.0; K],
            depends: 0,
            nonlinear: 0,
        }
    }

    /// The `i`-th independent variable at `re` (`i < 64`).
    #[inline]
    pub fn variable(re: f64, i: usize) -> Self {
        let mut j = Self::constant(re);
        j.grad[i] = 1.0;
        j.depends = 1 << i;
        j
    }

    #[inline]
    fn sets(&self) -> Sets {
        Sets {
            depends: self.depends,
            nonlinear: self.nonlinear,
        }
    }

    #[inline]
    fn with(re: f64, grad: [f64; K], sets: Sets) -> Self {
        Self {
            re,
            grad,
            depends: sets.depends,
            nonlinear: sets.nonlinear,
        }
    }

    #[inline]
    fn chain(&self, f0: f64, f1: f64, _f2: f64) -> Self {
        Self::with(f0, first::chain(&self.grad, f1), self.sets().chain())
    }

    #[inline]
    fn chain2(&self, other: &Self, f0: f64, partials: (f64, f64), _second: [f64; 3]) -> Self {
        let grad = first::chain2(&self.grad, &other.grad, partials);
        Self::with(f0, grad, self.sets().chain2(other.sets()))
    }

    #[inline]
    fn mul_jet(&self, other: &Self) -> Self {
        let (a, b) = (self.re, other.re);
        let grad = first::mul(&self.grad, &other.grad, a, b);
        Self::with(a * b, grad, self.sets().product(other.sets(), false))
    }

    #[inline]
    fn div_jet(&self, other: &Self) -> Self {
        let q = self.re / other.re;
        let grad = first::div(&self.grad, &other.grad, q, 1.0 / other.re);
        Self::with(q, grad, self.sets().product(other.sets(), true))
    }

    #[inline]
    fn combine(&self, other: &Self, sign: f64) -> Self {
        let re = self.re + sign * other.re;
        let grad = first::combine(&self.grad, &other.grad, sign);
        Self::with(re, grad, self.sets().sum(other.sets()))
    }

    #[inline]
    fn scaled(&self, s: f64) -> Self {
        Self::with(self.re * s, first::scaled(&self.grad, s), self.sets())
    }

    #[inline]
    fn derivatives_zero(&self) -> bool {
        self.grad.iter().all(|&g| g == 0.0)
    }
}

/// The first `C` entries of `g` (zero beyond its length).
#[inline]
fn lead<const K: usize, const C: usize>(g: &[f64; K]) -> [f64; C] {
    std::array::from_fn(|i| if i < K { g[i] } else { 0.0 })
}

/// The structural sets a [`Probe`] or [`Probe2`] carries, and how each
/// operation combines them.
#[derive(Clone, Copy)]
struct Sets {
    depends: u64,
    nonlinear: u64,
}

impl Sets {
    /// A nonlinear function of one argument: its dependencies become nonlinear.
    #[inline]
    fn chain(self) -> Self {
        Self {
            depends: self.depends,
            nonlinear: self.nonlinear | self.depends,
        }
    }

    #[inline]
    fn chain2(self, other: Self) -> Self {
        let depends = self.depends | other.depends;
        Self {
            depends,
            nonlinear: self.nonlinear | other.nonlinear | depends,
        }
    }

    /// A product (or quotient, `quotient = true`): nonlinear in both
    /// operands' dependencies unless one of them is a constant (a quotient
    /// only if the divisor is).
    #[inline]
    fn product(self, other: Self, quotient: bool) -> Self {
        let depends = self.depends | other.depends;
        let cross = other.depends != 0 && (quotient || self.depends != 0);
        Self {
            depends,
            nonlinear: self.nonlinear | other.nonlinear | if cross { depends } else { 0 },
        }
    }

    #[inline]
    fn sum(self, other: Self) -> Self {
        Self {
            depends: self.depends | other.depends,
            nonlinear: self.nonlinear | other.nonlinear,
        }
    }
}

/// A [`Probe`] that also carries the Hessian in its first `C` gradient
/// directions: one pass gives the values, the whole Jacobian,
/// the nonlinear set, and the second derivatives among the variables seeded
/// in those leading directions. (With `C > K` the extra directions are
/// never seeded and stay zero.)
///
/// [`evaluate`](crate::element::evaluate) runs it with the nonlinear set
/// of the element's previous evaluation seeded first. If the new nonlinear
/// set lies inside it, the Hessian is complete (second derivatives in any
/// other variable are structurally zero) and the probe's separate
/// [`Jet2`] pass is saved; if not, that pass runs over the new set.
///
/// ```
/// use gne_core::jet::Probe2;
/// use num_dual::DualNum;
///
/// // f(x, y, z) = sin(x) y + 3 z, with x and y in the Hessian directions.
/// let x = Probe2::<3, 2>::seeded(0.5, 0, 0);
/// let y = Probe2::<3, 2>::seeded(2.0, 1, 1);
/// let z = Probe2::<3, 2>::seeded(1.0, 2, 2);
/// let f = x.sin() * y + z * 3.0;
/// assert_eq!(f.nonlinear, 0b011);
/// assert_eq!(f.grad[2], 3.0);
/// assert!((f.hess[0][1] - 0.5f64.cos()).abs() < 1e-15);
/// assert!((f.hess[0][0] + 2.0 * 0.5f64.sin()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy)]
pub struct Probe2<const K: usize, const C: usize> {
    /// The value.
    pub re: f64,
    /// `d value / d direction_i`.
    pub grad: [f64; K],
    /// `d2 value / d direction_i d direction_j` for `i, j < C`.
    pub hess: [[f64; C]; C],
    /// Bit `v`: the value depends on variable `v`.
    pub depends: u64,
    /// Bit `v`: a second derivative involving variable `v` may be nonzero.
    pub nonlinear: u64,
}

impl<const K: usize, const C: usize> Probe2<K, C> {
    /// A constant.
    #[inline]
    pub fn constant(re: f64) -> Self {
        Self {
            re,
            grad: [0.0; K],
            hess: [[0.0; C]; C],
            depends: 0,
            nonlinear: 0,
        }
    }

    /// Variable `var` (its bit in the sets, `var < 64`) at `re`, seeded in
    /// gradient direction `direction` (a Hessian direction if `< C`).
    #[inline]
    pub fn seeded(re: f64, var: usize, direction: usize) -> Self {
        let mut j = Self::constant(re);
        j.grad[direction] = 1.0;
        j.depends = 1 << var;
        j
    }

    /// The gradient in the Hessian directions (zero in those beyond `K`).
    #[inline]
    fn lead(&self) -> [f64; C] {
        lead(&self.grad)
    }

    #[inline]
    fn sets(&self) -> Sets {
        Sets {
            depends: self.depends,
            nonlinear: self.nonlinear,
        }
    }

    #[inline]
    fn with(re: f64, grad: [f64; K], hess: [[f64; C]; C], sets: Sets) -> Self {
        Self {
            re,
            grad,
            hess,
            depends: sets.depends,
            nonlinear: sets.nonlinear,
        }
    }

    #[inline]
    fn chain(&self, f0: f64, f1: f64, f2: f64) -> Self {
        let hess = second::chain(&self.hess, &self.lead(), f1, f2);
        Self::with(f0, first::chain(&self.grad, f1), hess, self.sets().chain())
    }

    #[inline]
    fn chain2(&self, other: &Self, f0: f64, partials: (f64, f64), second: [f64; 3]) -> Self {
        let grad = first::chain2(&self.grad, &other.grad, partials);
        let hess = second::chain2(
            (&self.hess, &self.lead()),
            (&other.hess, &other.lead()),
            partials,
            second,
        );
        Self::with(f0, grad, hess, self.sets().chain2(other.sets()))
    }

    #[inline]
    fn mul_jet(&self, other: &Self) -> Self {
        let (a, b) = (self.re, other.re);
        let grad = first::mul(&self.grad, &other.grad, a, b);
        let hess = second::mul(
            (&self.hess, &self.lead()),
            (&other.hess, &other.lead()),
            a,
            b,
        );
        Self::with(a * b, grad, hess, self.sets().product(other.sets(), false))
    }

    #[inline]
    fn div_jet(&self, other: &Self) -> Self {
        let q = self.re / other.re;
        let inv = 1.0 / other.re;
        let grad = first::div(&self.grad, &other.grad, q, inv);
        let hess = second::div(
            &self.hess,
            (&other.hess, &other.lead()),
            &lead(&grad),
            q,
            inv,
        );
        Self::with(q, grad, hess, self.sets().product(other.sets(), true))
    }

    #[inline]
    fn combine(&self, other: &Self, sign: f64) -> Self {
        let re = self.re + sign * other.re;
        let grad = first::combine(&self.grad, &other.grad, sign);
        let hess = second::combine(&self.hess, &other.hess, sign);
        Self::with(re, grad, hess, self.sets().sum(other.sets()))
    }

    #[inline]
    fn scaled(&self, s: f64) -> Self {
        let (grad, hess) = (first::scaled(&self.grad, s), second::scaled(&self.hess, s));
        Self::with(self.re * s, grad, hess, self.sets())
    }

    #[inline]
    fn derivatives_zero(&self) -> bool {
        self.grad.iter().all(|&g| g == 0.0) && self.hess.iter().flatten().all(|&h| h == 0.0)
    }
}

/// Everything num-dual's [`DualNum`] asks of a type, written once for both
/// jets (and the probe) in terms of their `constant`, `chain`, `chain2`, `mul_jet`,
/// `div_jet`, `combine` and `scaled`.
macro_rules! impl_jet {
    ([$($generics:tt)*] $jet:ty, $nderiv:expr) => {
        impl<$($generics)*> $jet {
            #[inline]
            fn add_re(mut self, r: f64) -> Self {
                self.re += r;
                self
            }
        }

        impl<$($generics)*> fmt::Debug for $jet {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.debug_struct(std::any::type_name::<Self>())
                    .field("re", &self.re)
                    .field("grad", &self.grad)
                    .finish_non_exhaustive()
            }
        }

        impl<$($generics)*> fmt::Display for $jet {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{} + {:?}ε", self.re, self.grad)
            }
        }

        /// By value only, as num-dual's duals: code that compares takes the
        /// branch the `f64` evaluation takes.
        impl<$($generics)*> PartialEq for $jet {
            #[inline]
            fn eq(&self, other: &Self) -> bool {
                self.re == other.re
            }
        }

        impl<$($generics)*> PartialEq<f64> for $jet {
            #[inline]
            fn eq(&self, other: &f64) -> bool {
                self.re == *other
            }
        }

        impl<$($generics)*> PartialOrd for $jet {
            #[inline]
            fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
                self.re.partial_cmp(&other.re)
            }
        }

        impl<$($generics)*> PartialOrd<f64> for $jet {
            #[inline]
            fn partial_cmp(&self, other: &f64) -> Option<std::cmp::Ordering> {
                self.re.partial_cmp(other)
            }
        }

        impl<$($generics)*> From<f64> for $jet {
            #[inline]
            fn from(re: f64) -> Self {
                Self::constant(re)
            }
        }

        impl<$($generics)*> Add for $jet {
            type Output = Self;
            #[inline]
            fn add(self, rhs: Self) -> Self {
                self.combine(&rhs, 1.0)
            }
        }
        impl<$($generics)*> Sub for $jet {
            type Output = Self;
            #[inline]
            fn sub(self, rhs: Self) -> Self {
                self.combine(&rhs, -1.0)
            }
        }
        impl<$($generics)*> Mul for $jet {
            type Output = Self;
            #[inline]
            fn mul(self, rhs: Self) -> Self {
                self.mul_jet(&rhs)
            }
        }
        impl<$($generics)*> Div for $jet {
            type Output = Self;
            #[inline]
            fn div(self, rhs: Self) -> Self {
                self.div_jet(&rhs)
            }
        }
        /// `a % b = a - b trunc(a / b)`, differentiated where `trunc` is constant.
        impl<$($generics)*> Rem for $jet {
            type Output = Self;
            #[inline]
            fn rem(self, rhs: Self) -> Self {
                let k = (self.re / rhs.re).trunc();
                let mut out = self.combine(&rhs, -k);
                out.re = self.re % rhs.re;
                out
            }
        }

        impl<'a, $($generics)*> Add<&'a $jet> for $jet {
            type Output = Self;
            #[inline]
            fn add(self, rhs: &'a Self) -> Self {
                self + *rhs
            }
        }
        impl<'a, $($generics)*> Sub<&'a $jet> for $jet {
            type Output = Self;
            #[inline]
            fn sub(self, rhs: &'a Self) -> Self {
                self - *rhs
            }
        }
        impl<'a, $($generics)*> Mul<&'a $jet> for $jet {
            type Output = Self;
            #[inline]
            fn mul(self, rhs: &'a Self) -> Self {
                self * *rhs
            }
        }
        impl<'a, $($generics)*> Div<&'a $jet> for $jet {
            type Output = Self;
            #[inline]
            fn div(self, rhs: &'a Self) -> Self {
                self / *rhs
            }
        }
        impl<'a, $($generics)*> Rem<&'a $jet> for $jet {
            type Output = Self;
            #[inline]
            fn rem(self, rhs: &'a Self) -> Self {
                self % *rhs
            }
        }

        impl<$($generics)*> Add<f64> for $jet {
            type Output = Self;
            #[inline]
            fn add(self, rhs: f64) -> Self {
                self.add_re(rhs)
            }
        }
        impl<$($generics)*> Sub<f64> for $jet {
            type Output = Self;
            #[inline]
            fn sub(self, rhs: f64) -> Self {
                self.add_re(-rhs)
            }
        }
        impl<$($generics)*> Mul<f64> for $jet {
            type Output = Self;
            #[inline]
            fn mul(self, rhs: f64) -> Self {
                self.scaled(rhs)
            }
        }
        impl<$($generics)*> Div<f64> for $jet {
            type Output = Self;
            #[inline]
            fn div(self, rhs: f64) -> Self {
                // A true division, not a product with 1 / rhs: values stay
                // bit-identical to the f64 evaluation.
                let mut out = self.scaled(1.0 / rhs);
                out.re = self.re / rhs;
                out
            }
        }
        /// `a % r`: the derivatives of `a` (the subtracted multiple of `r` is constant).
        impl<$($generics)*> Rem<f64> for $jet {
            type Output = Self;
            #[inline]
            fn rem(mut self, rhs: f64) -> Self {
                self.re %= rhs;
                self
            }
        }

        impl<$($generics)*> Neg for $jet {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                self.scaled(-1.0)
            }
        }

        impl<$($generics)*> AddAssign for $jet {
            #[inline]
            fn add_assign(&mut self, rhs: Self) {
                *self = *self + rhs;
            }
        }
        impl<$($generics)*> SubAssign for $jet {
            #[inline]
            fn sub_assign(&mut self, rhs: Self) {
                *self = *self - rhs;
            }
        }
        impl<$($generics)*> MulAssign for $jet {
            #[inline]
            fn mul_assign(&mut self, rhs: Self) {
                *self = *self * rhs;
            }
        }
        impl<$($generics)*> DivAssign for $jet {
            #[inline]
            fn div_assign(&mut self, rhs: Self) {
                *self = *self / rhs;
            }
        }
        impl<$($generics)*> RemAssign for $jet {
            #[inline]
            fn rem_assign(&mut self, rhs: Self) {
                *self = *self % rhs;
            }
        }
        impl<$($generics)*> AddAssign<f64> for $jet {
            #[inline]
            fn add_assign(&mut self, rhs: f64) {
                self.re += rhs;
            }
        }
        impl<$($generics)*> SubAssign<f64> for $jet {
            #[inline]
            fn sub_assign(&mut self, rhs: f64) {
                self.re -= rhs;
            }
        }
        impl<$($generics)*> MulAssign<f64> for $jet {
            #[inline]
            fn mul_assign(&mut self, rhs: f64) {
                *self = *self * rhs;
            }
        }
        impl<$($generics)*> DivAssign<f64> for $jet {
            #[inline]
            fn div_assign(&mut self, rhs: f64) {
                *self = *self / rhs;
            }
        }
        impl<$($generics)*> RemAssign<f64> for $jet {
            #[inline]
            fn rem_assign(&mut self, rhs: f64) {
                self.re %= rhs;
            }
        }

        impl<$($generics)*> Zero for $jet {
            #[inline]
            fn zero() -> Self {
                Self::constant(0.0)
            }
            #[inline]
            fn is_zero(&self) -> bool {
                self.re == 0.0 && self.derivatives_zero()
            }
        }

        impl<$($generics)*> One for $jet {
            #[inline]
            fn one() -> Self {
                Self::constant(1.0)
            }
        }

        impl<$($generics)*> Num for $jet {
            type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
            /// Parses a constant.
            fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
                f64::from_str_radix(s, radix).map(Self::constant)
            }
        }

        impl<$($generics)*> Signed for $jet {
            #[inline]
            fn abs(&self) -> Self {
                if self.re.is_sign_negative() {
                    -*self
                } else {
                    *self
                }
            }
            #[inline]
            fn abs_sub(&self, other: &Self) -> Self {
                if self.re > other.re {
                    *self - *other
                } else {
                    Self::zero()
                }
            }
            #[inline]
            fn signum(&self) -> Self {
                Self::constant(if self.re == 0.0 {
                    0.0
                } else {
                    self.re.signum()
                })
            }
            #[inline]
            fn is_positive(&self) -> bool {
                self.re > 0.0
            }
            #[inline]
            fn is_negative(&self) -> bool {
                self.re < 0.0
            }
        }

        impl<$($generics)*> Inv for $jet {
            type Output = Self;
            #[inline]
            fn inv(self) -> Self {
                DualNum::recip(&self)
            }
        }

        impl<$($generics)*> Sum for $jet {
            fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
                iter.fold(Self::zero(), |a, b| a + b)
            }
        }
        impl<'a, $($generics)*> Sum<&'a $jet> for $jet {
            fn sum<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
                iter.fold(Self::zero(), |a, b| a + *b)
            }
        }
        impl<$($generics)*> Product for $jet {
            fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
                iter.fold(Self::one(), |a, b| a * b)
            }
        }
        impl<'a, $($generics)*> Product<&'a $jet> for $jet {
            fn product<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
                iter.fold(Self::one(), |a, b| a * *b)
            }
        }

        impl<$($generics)*> FromPrimitive for $jet {
            fn from_i64(n: i64) -> Option<Self> {
                Some(Self::constant(n as f64))
            }
            fn from_u64(n: u64) -> Option<Self> {
                Some(Self::constant(n as f64))
            }
            fn from_f64(n: f64) -> Option<Self> {
                Some(Self::constant(n))
            }
        }

        impl<$($generics)*> DualStruct for $jet {
            type Real = f64;
            type Inner = f64;
            #[inline]
            fn re(&self) -> f64 {
                self.re
            }
            #[inline]
            fn from_inner(inner: &f64) -> Self {
                Self::constant(*inner)
            }
        }

        impl<$($generics)*> Mappable<Self> for $jet {
            type Output<O> = O;
            #[inline]
            fn map_dual<G: Fn(Self) -> O, O>(self, g: G) -> O {
                g(self)
            }
        }

        impl<$($generics)*> DualNum for $jet {
            type Primitive = f64;
            const NDERIV: usize = $nderiv;
            type InnerDual = f64;

            #[inline]
            fn from_re(re: f64) -> Self {
                Self::constant(re)
            }
            #[inline]
            fn scale(self, factor: &f64) -> Self {
                self.scaled(*factor)
            }
            #[inline]
            fn recip(&self) -> Self {
                let r = 1.0 / self.re;
                self.chain(r, -r * r, 2.0 * r * r * r)
            }
            #[inline]
            fn powi(&self, n: i32) -> Self {
                match n {
                    0 => Self::one(),
                    1 => *self,
                    2 => *self * *self,
                    _ => {
                        let x = self.re;
                        let p = x.powi(n - 2);
                        let n = f64::from(n);
                        self.chain(p * x * x, n * p * x, n * (n - 1.0) * p)
                    }
                }
            }
            #[inline]
            fn powf(&self, n: f64) -> Self {
                if n == 0.0 {
                    return Self::one();
                }
                if n == 1.0 {
                    return *self;
                }
                let x = self.re;
                if x == 0.0 {
                    // x^(n-2) x^2 would be inf * 0: take the powers one by one.
                    return self.chain(
                        x.powf(n),
                        n * x.powf(n - 1.0),
                        n * (n - 1.0) * x.powf(n - 2.0),
                    );
                }
                let p = x.powf(n - 2.0);
                self.chain(p * x * x, n * p * x, n * (n - 1.0) * p)
            }
            #[inline]
            fn sqrt(&self) -> Self {
                let s = self.re.sqrt();
                let f1 = 0.5 / s;
                self.chain(s, f1, -0.5 * f1 / self.re)
            }
            #[inline]
            fn cbrt(&self) -> Self {
                let c = self.re.cbrt();
                let f1 = c / (3.0 * self.re);
                self.chain(c, f1, -2.0 * f1 / (3.0 * self.re))
            }
            #[inline]
            fn exp(&self) -> Self {
                let e = self.re.exp();
                self.chain(e, e, e)
            }
            #[inline]
            fn exp2(&self) -> Self {
                let e = self.re.exp2();
                let l = std::f64::consts::LN_2;
                self.chain(e, e * l, e * l * l)
            }
            #[inline]
            fn exp_m1(&self) -> Self {
                let e = self.re.exp();
                self.chain(self.re.exp_m1(), e, e)
            }
            #[inline]
            fn ln(&self) -> Self {
                let r = 1.0 / self.re;
                self.chain(self.re.ln(), r, -r * r)
            }
            #[inline]
            fn log(&self, base: f64) -> Self {
                let f1 = 1.0 / (self.re * base.ln());
                self.chain(self.re.log(base), f1, -f1 / self.re)
            }
            #[inline]
            fn log2(&self) -> Self {
                let f1 = 1.0 / (self.re * std::f64::consts::LN_2);
                self.chain(self.re.log2(), f1, -f1 / self.re)
            }
            #[inline]
            fn log10(&self) -> Self {
                let f1 = 1.0 / (self.re * std::f64::consts::LN_10);
                self.chain(self.re.log10(), f1, -f1 / self.re)
            }
            #[inline]
            fn ln_1p(&self) -> Self {
                let r = 1.0 / (1.0 + self.re);
                self.chain(self.re.ln_1p(), r, -r * r)
            }
            #[inline]
            fn sin(&self) -> Self {
                let (s, c) = self.re.sin_cos();
                self.chain(s, c, -s)
            }
            #[inline]
            fn cos(&self) -> Self {
                let (s, c) = self.re.sin_cos();
                self.chain(c, -s, -c)
            }
            #[inline]
            fn tan(&self) -> Self {
                let t = self.re.tan();
                let sec2 = 1.0 + t * t;
                self.chain(t, sec2, 2.0 * t * sec2)
            }
            #[inline]
            fn sin_cos(&self) -> (Self, Self) {
                let (s, c) = self.re.sin_cos();
                (self.chain(s, c, -s), self.chain(c, -s, -c))
            }
            #[inline]
            fn asin(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (1.0 - x * x).sqrt();
                self.chain(x.asin(), f1, x * f1 * f1 * f1)
            }
            #[inline]
            fn acos(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (1.0 - x * x).sqrt();
                self.chain(x.acos(), -f1, -x * f1 * f1 * f1)
            }
            #[inline]
            fn atan(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (1.0 + x * x);
                self.chain(x.atan(), f1, -2.0 * x * f1 * f1)
            }
            #[inline]
            fn atan2(&self, other: Self) -> Self {
                let (y, x) = (self.re, other.re);
                let r2 = x * x + y * y;
                let q = 1.0 / (r2 * r2);
                self.chain2(
                    &other,
                    y.atan2(x),
                    (x / r2, -y / r2),
                    [-2.0 * x * y * q, (y * y - x * x) * q, 2.0 * x * y * q],
                )
            }
            #[inline]
            fn sinh(&self) -> Self {
                let (s, c) = (self.re.sinh(), self.re.cosh());
                self.chain(s, c, s)
            }
            #[inline]
            fn cosh(&self) -> Self {
                let (s, c) = (self.re.sinh(), self.re.cosh());
                self.chain(c, s, c)
            }
            #[inline]
            fn tanh(&self) -> Self {
                let t = self.re.tanh();
                let f1 = 1.0 - t * t;
                self.chain(t, f1, -2.0 * t * f1)
            }
            #[inline]
            fn asinh(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (x * x + 1.0).sqrt();
                self.chain(x.asinh(), f1, -x * f1 * f1 * f1)
            }
            #[inline]
            fn acosh(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (x * x - 1.0).sqrt();
                self.chain(x.acosh(), f1, -x * f1 * f1 * f1)
            }
            #[inline]
            fn atanh(&self) -> Self {
                let x = self.re;
                let f1 = 1.0 / (1.0 - x * x);
                self.chain(x.atanh(), f1, 2.0 * x * f1 * f1)
            }
            fn sph_j0(&self) -> Self {
                if self.re.abs() < f64::EPSILON {
                    Self::one() - *self * *self / 6.0
                } else {
                    self.sin() / *self
                }
            }
            fn sph_j1(&self) -> Self {
                if self.re.abs() < f64::EPSILON {
                    *self / 3.0
                } else {
                    let (s, c) = self.sin_cos();
                    (s - *self * c) / (*self * *self)
                }
            }
            fn sph_j2(&self) -> Self {
                if self.re.abs() < f64::EPSILON {
                    *self * *self / 15.0
                } else {
                    let (s, c) = self.sin_cos();
                    let x2 = *self * *self;
                    ((Self::constant(3.0) - x2) * s - *self * c * 3.0) / (x2 * *self)
                }
            }
        }
    };
}

impl_jet!([const K: usize] Jet1<K>, 1);
impl_jet!([const K: usize] Jet2<K>, 2);
impl_jet!([const K: usize] Probe<K>, 2);
impl_jet!([const K: usize, const C: usize] Probe2<K, C>, 2);

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    type D = Jet2<2>;

    /// Value, gradient and Hessian of `f` at `(x, y)` by central differences
    /// of the analytic first derivatives.
    fn check(name: &str, f: impl Fn(D, D) -> D, fx: impl Fn(f64, f64) -> f64, at: (f64, f64)) {
        let (x, y) = at;
        let j = f(D::variable(x, 0), D::variable(y, 1));
        assert!(
            (j.re - fx(x, y)).abs() < 1e-12 * (1.0 + j.re.abs()),
            "{name} value"
        );
        let h = 1e-4;
        let grad_at = |x: f64, y: f64| {
            let g = f(D::variable(x, 0), D::variable(y, 1)).grad;
            [g[0], g[1]]
        };
        let fd_grad = [
            (fx(x + h, y) - fx(x - h, y)) / (2.0 * h),
            (fx(x, y + h) - fx(x, y - h)) / (2.0 * h),
        ];
        for i in 0..2 {
            assert!(
                (j.grad[i] - fd_grad[i]).abs() < 1e-6 * (1.0 + fd_grad[i].abs()),
                "{name} grad[{i}]: {} vs {}",
                j.grad[i],
                fd_grad[i]
            );
        }
        let (gxp, gxm) = (grad_at(x + h, y), grad_at(x - h, y));
        let (gyp, gym) = (grad_at(x, y + h), grad_at(x, y - h));
        for i in 0..2 {
            let fd = [(gxp[i] - gxm[i]) / (2.0 * h), (gyp[i] - gym[i]) / (2.0 * h)];
            for k in 0..2 {
                assert!(
                    (j.hess[i][k] - fd[k]).abs() < 1e-6 * (1.0 + fd[k].abs()),
                    "{name} hess[{i}][{k}]: {} vs {}",
                    j.hess[i][k],
                    fd[k]
                );
            }
        }
        assert_eq!(j.hess[0][1], j.hess[1][0], "{name} symmetric");
    }

    #[test]
    fn every_operation_matches_finite_differences() {
        let at = (0.7, -0.4);
        check("mul", |x, y| x * y * x, |x, y| x * y * x, at);
        check("div", |x, y| x / (y + 2.0), |x, y| x / (y + 2.0), at);
        check("recip", |x, y| (x * y).recip(), |x, y| 1.0 / (x * y), at);
        check(
            "powi",
            |x, y| (x + y).powi(3),
            |x, y| (x + y).powi(3),
            (1.3, 0.2),
        );
        check(
            "powi-",
            |x, y| (x * y).powi(-2),
            |x, y| (x * y).powi(-2),
            at,
        );
        check(
            "powf",
            |x, y| (x - y).powf(1.7),
            |x, y| (x - y).powf(1.7),
            at,
        );
        check("sqrt", |x, y| (x * x + y * y).sqrt(), |x, y| x.hypot(y), at);
        check("cbrt", |x, y| (x - y).cbrt(), |x, y| (x - y).cbrt(), at);
        check("exp", |x, y| (x * y).exp(), |x, y| (x * y).exp(), at);
        check("exp2", |x, y| (x + y).exp2(), |x, y| (x + y).exp2(), at);
        check(
            "exp_m1",
            |x, y| (x * y).exp_m1(),
            |x, y| (x * y).exp_m1(),
            at,
        );
        check("ln", |x, y| (x - y).ln(), |x, y| (x - y).ln(), at);
        check("log", |x, y| (x - y).log(3.0), |x, y| (x - y).log(3.0), at);
        check("log2", |x, y| (x - y).log2(), |x, y| (x - y).log2(), at);
        check("log10", |x, y| (x - y).log10(), |x, y| (x - y).log10(), at);
        check("ln_1p", |x, y| (x * y).ln_1p(), |x, y| (x * y).ln_1p(), at);
        check("sin", |x, y| (x * y).sin(), |x, y| (x * y).sin(), at);
        check("cos", |x, y| (x * y).cos(), |x, y| (x * y).cos(), at);
        check("tan", |x, y| (x + y).tan(), |x, y| (x + y).tan(), at);
        check(
            "sin_cos",
            |x, y| {
                let (s, c) = (x * y).sin_cos();
                s * c
            },
            |x, y| (x * y).sin() * (x * y).cos(),
            at,
        );
        check("asin", |x, y| (x * y).asin(), |x, y| (x * y).asin(), at);
        check("acos", |x, y| (x * y).acos(), |x, y| (x * y).acos(), at);
        check("atan", |x, y| (x * y).atan(), |x, y| (x * y).atan(), at);
        check("atan2", |x, y| y.atan2(x), |x, y| y.atan2(x), at);
        check("sinh", |x, y| (x * y).sinh(), |x, y| (x * y).sinh(), at);
        check("cosh", |x, y| (x * y).cosh(), |x, y| (x * y).cosh(), at);
        check("tanh", |x, y| (x * y).tanh(), |x, y| (x * y).tanh(), at);
        check("asinh", |x, y| (x * y).asinh(), |x, y| (x * y).asinh(), at);
        check(
            "acosh",
            |x, y| (x - y + 1.0).acosh(),
            |x, y| (x - y + 1.0).acosh(),
            at,
        );
        check("atanh", |x, y| (x * y).atanh(), |x, y| (x * y).atanh(), at);
        check(
            "sph_j0",
            |x, y| (x - y).sph_j0(),
            |x, y| (x - y).sin() / (x - y),
            at,
        );
        check(
            "sph_j1",
            |x, y| (x - y).sph_j1(),
            |x, y| {
                let t = x - y;
                (t.sin() - t * t.cos()) / (t * t)
            },
            at,
        );
        check(
            "sph_j2",
            |x, y| (x - y).sph_j2(),
            |x, y| {
                let t = x - y;
                ((3.0 - t * t) * t.sin() - 3.0 * t * t.cos()) / (t * t * t)
            },
            at,
        );
        check("abs", |x, y| (x * y).abs(), |x, y| (x * y).abs(), at);
        check(
            "rem",
            |x, y| (x * 5.0) % (y - 1.0),
            |x, y| (x * 5.0) % (y - 1.0),
            at,
        );
        check(
            "scalar ops",
            |x, y| ((x + 1.0) * 2.0 - y) / 3.0,
            |x, y| ((x + 1.0) * 2.0 - y) / 3.0,
            at,
        );
        check("mul_add", |x, y| x.mul_add(y, x), |x, y| x * y + x, at);
        check(
            "powd",
            |x, y| (x + 1.0).powd(y),
            |x, y| (x + 1.0).powf(y),
            at,
        );
    }

    /// The first-order jet gives the same values and gradients as the
    /// second-order one on a composite function.
    #[test]
    fn first_order_agrees_with_second_order() {
        fn f<T: DualNum<Primitive = f64> + Copy>(x: T, y: T) -> T {
            (x * y).sin() / (y * y + 1.0) + x.powf(2.5) * y.atan2(x) - (x - y).exp().sqrt()
        }
        let (x, y) = (0.9, 0.35);
        let two = f(Jet2::<2>::variable(x, 0), Jet2::<2>::variable(y, 1));
        let one = f(Jet1::<2>::variable(x, 0), Jet1::<2>::variable(y, 1));
        assert_eq!(one.re, two.re);
        assert_eq!(one.re, f(x, y));
        for i in 0..2 {
            assert!((one.grad[i] - two.grad[i]).abs() < 1e-14);
        }
    }

    /// The probe's nonlinear set is exactly the set of variables with a
    /// nonzero Hessian row, on a function with linear, bilinear and
    /// nonlinear parts; its values and gradient are those of `Jet1`.
    #[test]
    fn probe_finds_the_nonlinear_variables() {
        fn f<T: DualNum<Primitive = f64> + Copy>(v: [T; 6]) -> [T; 3] {
            [
                v[0] * 2.0 + v[1] - v[5] / 4.0,               // linear
                v[0] * v[2] + v[3] * 3.0,                     // bilinear in 0, 2
                (v[4] - v[1] * 0.5).sin() + v[3] / v[5].re(), // nonlinear in 1, 4
            ]
        }
        let x = [0.3, -0.2, 1.1, 0.7, 0.4, 2.0];
        let probe = f::<Probe<6>>(std::array::from_fn(|i| Probe::variable(x[i], i)));
        let jet2 = f::<Jet2<6>>(std::array::from_fn(|i| Jet2::variable(x[i], i)));
        let jet1 = f::<Jet1<6>>(std::array::from_fn(|i| Jet1::variable(x[i], i)));
        assert_eq!(probe.map(|p| p.nonlinear), [0, 0b101, 0b10010]);
        assert_eq!(probe.map(|p| p.depends), [0b100011, 0b1101, 0b11010]);
        for c in 0..3 {
            assert_eq!(probe[c].re, jet1[c].re);
            assert_eq!(probe[c].grad, jet1[c].grad);
            for i in 0..6 {
                let row_nonzero = jet2[c].hess[i].iter().any(|&h| h != 0.0);
                assert_eq!(
                    row_nonzero,
                    probe[c].nonlinear >> i & 1 == 1,
                    "output {c} var {i}"
                );
            }
        }
        // A quotient by a non-constant is nonlinear in both.
        let q = Probe::<2>::variable(1.0, 0) / Probe::<2>::variable(2.0, 1);
        assert_eq!(q.nonlinear, 0b11);
        let r = Probe::<2>::variable(1.0, 0) / Probe::<2>::constant(2.0);
        assert_eq!(r.nonlinear, 0);
    }

    /// `Probe2` with every variable a Hessian direction is `Jet2` (values,
    /// gradients, Hessians, bit for bit) plus `Probe`'s sets, through every
    /// kind of operation; with fewer directions its Hessian is `Jet2`'s
    /// leading block.
    #[test]
    fn probe2_is_jet2_with_the_probes_sets() {
        fn f<T: DualNum<Primitive = f64> + Copy>(v: [T; 3]) -> [T; 3] {
            let [x, y, z] = v;
            [
                (x * y).sin() / (y * y + 1.0) + x.powf(2.5) * y.atan2(x) - (x - y).exp().sqrt(),
                x.tanh() * 2.0 - y.ln() * z + x.powi(3) / z - (x % 0.3),
                z * 4.0 - y + x.cbrt().abs() * y.recip(),
            ]
        }
        let x = [0.9, 0.35, 1.7];
        let jet2 = f(std::array::from_fn(|i| Jet2::<3>::variable(x[i], i)));
        let probe = f(std::array::from_fn(|i| Probe::<3>::variable(x[i], i)));
        let full = f(std::array::from_fn(|i| Probe2::<3, 3>::seeded(x[i], i, i)));
        let lead = f(std::array::from_fn(|i| Probe2::<3, 2>::seeded(x[i], i, i)));
        for c in 0..3 {
            assert_eq!(
                (full[c].re, full[c].grad, full[c].hess),
                (jet2[c].re, jet2[c].grad, jet2[c].hess)
            );
            assert_eq!(
                (full[c].depends, full[c].nonlinear),
                (probe[c].depends, probe[c].nonlinear)
            );
            for i in 0..2 {
                assert_eq!(lead[c].hess[i], [jet2[c].hess[i][0], jet2[c].hess[i][1]]);
            }
            assert_eq!(lead[c].grad, jet2[c].grad);
        }
        assert_eq!(probe[2].nonlinear, 0b011);
    }

    #[test]
    fn powf_at_zero_is_finite_where_the_derivatives_are() {
        let z = Jet2::<1>::variable(0.0, 0).powf(3.0);
        assert_eq!((z.re, z.grad[0], z.hess[0][0]), (0.0, 0.0, 0.0));
        let w = Jet2::<1>::variable(0.0, 0).powf(1.5);
        assert_eq!((w.re, w.grad[0]), (0.0, 0.0));
        assert!(w.hess[0][0].is_infinite());
    }

    #[test]
    fn comparisons_and_constants_use_the_value() {
        let a = Jet2::<2>::variable(1.0, 0);
        let b = Jet2::<2>::variable(2.0, 1);
        assert!(a < b && a < 1.5 && a == 1.0);
        // Equal values compare equal whatever their derivatives (as in num-dual).
        assert!(
            a == Jet2::<2>::constant(1.0) && Jet1::<2>::variable(1.0, 1) == Jet1::constant(1.0)
        );
        assert!(!Jet2::<2>::from(3.0).is_zero() && Jet2::<2>::zero().is_zero());
        assert!(!a.is_zero() && Jet2::<2>::constant(0.0).is_zero());
        let s: Jet2<2> = [a, b, a].iter().sum();
        assert_eq!((s.re, s.grad), (4.0, [2.0, 1.0]));
        let p: Jet2<2> = [a, b].into_iter().product();
        assert_eq!((p.re, p.grad, p.hess[0][1]), (2.0, [2.0, 1.0], 1.0));
        assert_eq!(Jet1::<2>::from_str_radix("2.5", 10).unwrap().re, 2.5);
    }
}
