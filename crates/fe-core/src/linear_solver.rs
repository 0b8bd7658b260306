//! The `LinearSolver` port: "anything that takes a sparse matrix and a right-hand side".

use crate::sparse::CscMatrix;

/// A linear solve failed.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SolverError {
    /// The symbolic or numeric factorisation failed (singular or indefinite matrix).
    #[error("{solver}: factorisation failed: {reason} (is the model constrained? is any node in contact?)")]
    Factorisation {
        /// Solver name.
        solver: String,
        /// What the backend said.
        reason: String,
    },
    /// An iterative solver did not reach its tolerance.
    #[error("{solver}: no convergence after {iterations} iterations (relative residual {residual:.3e})")]
    NotConverged {
        /// Solver name.
        solver: String,
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
    },
    /// `solve` called before `factorize`, or with the wrong size.
    #[error("{0}")]
    Usage(String),
}

/// Statistics of one solve.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolveStats {
    /// Iterations (1 for a direct solver).
    pub iterations: usize,
    /// Relative residual ‖b − Ax‖/‖b‖ when the solver computed it (in the norm it used: the
    /// 2-norm for CG, the ∞-norm for GMRES), else 0.
    pub relative_residual: f64,
}

/// A linear solver for the symmetric tangent `K Δu = −R`.
///
/// The matrix is the *full* (both triangles) CSC matrix. **The sparsity pattern is fixed after
/// the first call to `factorize`**: later calls may only change the values, which lets a direct
/// solver keep its symbolic factorisation (ordering, elimination tree, supernodes).
pub trait LinearSolver: Send {
    /// Backend name.
    fn name(&self) -> &str;
    /// Prepares (factorises) `a` for the following solves.
    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError>;
    /// Solves `a x = b` with the last factorised `a`.
    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError>;
}

/// Relative residual ‖b − A x‖ / ‖b‖ (the absolute one for b = 0).
pub fn relative_residual(a: &CscMatrix, b: &[f64], x: &[f64]) -> f64 {
    let mut ax = vec![0.0; a.n];
    a.mul_vec(x, &mut ax);
    let num: f64 = ax.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum();
    let den: f64 = b.iter().map(|q| q * q).sum();
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        num.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The port without any backend: a diagonal solver honours factorise-then-solve and the
    /// residual helper measures it.
    struct Diagonal(Option<Vec<f64>>);

    impl LinearSolver for Diagonal {
        fn name(&self) -> &str {
            "diagonal"
        }
        fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
            let d: Option<Vec<f64>> = (0..a.n).map(|i| a.position(i, i).map(|k| a.values[k])).collect();
            match d {
                Some(d) if d.iter().all(|v| *v != 0.0) => {
                    self.0 = Some(d);
                    Ok(())
                }
                _ => Err(SolverError::Factorisation {
                    solver: "diagonal".into(),
                    reason: "zero or missing diagonal".into(),
                }),
            }
        }
        fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
            let d = self
                .0
                .as_ref()
                .ok_or_else(|| SolverError::Usage("solve before factorize".into()))?;
            x.iter_mut().zip(b).zip(d).for_each(|((x, b), d)| *x = b / d);
            Ok(SolveStats {
                iterations: 1,
                relative_residual: 0.0,
            })
        }
    }

    #[test]
    fn port_works_without_a_backend() {
        let mut a = CscMatrix::from_pattern(3, &[(0, 0), (1, 1), (2, 2)]);
        a.values.copy_from_slice(&[2.0, 4.0, 8.0]);
        let mut s = Diagonal(None);
        let mut x = vec![0.0; 3];
        assert!(matches!(s.solve(&[1.0; 3], &mut x), Err(SolverError::Usage(_))));
        s.factorize(&a).unwrap();
        s.solve(&[1.0, 1.0, 1.0], &mut x).unwrap();
        assert_eq!(x, vec![0.5, 0.25, 0.125]);
        assert_eq!(relative_residual(&a, &[1.0; 3], &x), 0.0);
        assert!((relative_residual(&a, &[1.0; 3], &[0.0; 3]) - 1.0).abs() < 1e-15);
    }
}
