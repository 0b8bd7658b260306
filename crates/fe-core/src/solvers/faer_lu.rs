//! Direct solver for non-symmetric tangents (a slipping Coulomb interface): faer's sparse LU
//! with COLAMD ordering; the symbolic analysis is done once (the pattern is fixed) and reused,
//! and so is the kept copy of the matrix that the refinement step multiplies by.
//! One step of iterative refinement follows each solve (DEPENDENCIES.md saw 2e-8 residuals
//! from the plain LU on large systems).

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::Mat;

use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// faer sparse LU (full matrix).
#[derive(Default)]
pub struct FaerLu {
    symbolic: Option<SymbolicLu<usize>>,
    lu: Option<Lu<usize, f64>>,
    matrix: Option<CscMatrix>,
}

fn error(reason: impl std::fmt::Display) -> SolverError {
    SolverError::Factorisation {
        solver: "faer-lu".into(),
        reason: reason.to_string(),
    }
}

impl LinearSolver for FaerLu {
    fn name(&self) -> &str {
        "faer-lu"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        let sym_a = SymbolicSparseColMatRef::new_checked(a.n, a.n, &a.col_ptr, None, &a.row_idx);
        if self.symbolic.is_none() {
            self.symbolic = Some(SymbolicLu::try_new(sym_a).map_err(|e| error(format!("{e:?}")))?);
        }
        let Some(sym) = &self.symbolic else {
            return Err(error("no symbolic factorisation"));
        };
        if a.values.iter().any(|v| !v.is_finite()) {
            return Err(error("matrix has non-finite entries"));
        }
        let mat = SparseColMatRef::new(sym_a, &a.values);
        self.lu = Some(Lu::try_new_with_symbolic(sym.clone(), mat).map_err(|e| error(format!("{e:?}")))?);
        // The matrix for the refinement step: its values copied into the kept copy when the
        // pattern is the same (a model's pattern is fixed), instead of a new clone each time.
        match &mut self.matrix {
            Some(m) if m.n == a.n && m.col_ptr == a.col_ptr && m.row_idx == a.row_idx => {
                m.values.copy_from_slice(&a.values)
            }
            kept => *kept = Some(a.clone()),
        }
        Ok(())
    }

    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        let (Some(lu), Some(a)) = (&self.lu, &self.matrix) else {
            return Err(SolverError::Usage(
                "faer-lu: solve before a successful factorize".into(),
            ));
        };
        let n = b.len();
        let rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        let sol = lu.solve(&rhs);
        for i in 0..n {
            x[i] = sol[(i, 0)];
        }
        // One step of iterative refinement.
        let mut ax = vec![0.0; n];
        a.mul_vec(x, &mut ax);
        let r = Mat::<f64>::from_fn(n, 1, |i, _| b[i] - ax[i]);
        let dx = lu.solve(&r);
        for i in 0..n {
            x[i] += dx[(i, 0)];
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(error("solution has non-finite entries (singular matrix)"));
        }
        Ok(SolveStats {
            iterations: 1,
            relative_residual: 0.0,
        })
    }
}
