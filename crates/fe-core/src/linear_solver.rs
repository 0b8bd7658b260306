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
    /// Relative residual ‖b − Ax‖/‖b‖ when the solver computed it, else 0.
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
