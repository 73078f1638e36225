//! An MCP from closures, for hand-written problems and tests.

use super::{JacobianPattern, Mcp, McpError, validate_bounds};

/// An [`Mcp`] given by two closures: `residual(z, f)` and
/// `jacobian(z, values)`, the latter writing the values in pattern order.
///
/// ```
/// use gne_core::mcp::{ClosureMcp, JacobianPattern, Mcp};
/// // F(z) = z - 1 on z >= 0: the solution is z = 1.
/// let mut p = ClosureMcp::new(
///     vec![0.0],
///     vec![f64::INFINITY],
///     JacobianPattern::dense(1),
///     |z: &[f64], f: &mut [f64]| f[0] = z[0] - 1.0,
///     |_z: &[f64], jac: &mut [f64]| jac[0] = 1.0,
/// )
/// .unwrap();
/// let mut f = [0.0];
/// p.residual(&[3.0], &mut f);
/// assert_eq!(f[0], 2.0);
/// ```
pub struct ClosureMcp<R, J> {
    lower: Vec<f64>,
    upper: Vec<f64>,
    pattern: JacobianPattern,
    residual: R,
    jacobian: J,
}

impl<R, J> ClosureMcp<R, J>
where
    R: FnMut(&[f64], &mut [f64]),
    J: FnMut(&[f64], &mut [f64]),
{
    /// Builds the problem after checking the bounds against each other and the
    /// pattern's dimension.
    ///
    /// # Errors
    /// [`McpError`] for mismatched lengths, NaN or inverted bounds.
    pub fn new(
        lower: Vec<f64>,
        upper: Vec<f64>,
        pattern: JacobianPattern,
        residual: R,
        jacobian: J,
    ) -> Result<Self, McpError> {
        validate_bounds(&lower, &upper)?;
        if pattern.dim() != lower.len() {
            return Err(McpError::LengthMismatch {
                what: "Jacobian pattern dimension",
                expected: lower.len(),
                found: pattern.dim(),
            });
        }
        Ok(Self {
            lower,
            upper,
            pattern,
            residual,
            jacobian,
        })
    }
}

impl<R, J> Mcp for ClosureMcp<R, J>
where
    R: FnMut(&[f64], &mut [f64]),
    J: FnMut(&[f64], &mut [f64]),
{
    fn dim(&self) -> usize {
        self.lower.len()
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        (self.residual)(z, f)
    }
    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        (self.residual)(z, f);
        (self.jacobian)(z, jac)
    }
}
