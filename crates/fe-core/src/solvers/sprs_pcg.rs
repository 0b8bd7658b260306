//! Iterative solver: conjugate gradients with a Jacobi (diagonal) preconditioner on an sprs
//! matrix. Cheap in memory, but slow on the ill-conditioned near-incompressible tangents
//! (K/G ~ 10³): it is offered for experiments and large meshes, not as the default.

use sprs::prod::mul_acc_mat_vec_csr;
use sprs::CsMat;

use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// Jacobi-preconditioned CG (symmetric positive-definite matrices only).
pub struct SprsPcg {
    matrix: Option<CsMat<f64>>,
    inverse_diagonal: Vec<f64>,
    /// Relative residual target ‖b − Ax‖/‖b‖.
    pub tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl SprsPcg {
    /// A solver with relative tolerance `tolerance` and at most `max_iterations` iterations.
    pub fn new(tolerance: f64, max_iterations: usize) -> Self {
        Self {
            matrix: None,
            inverse_diagonal: Vec::new(),
            tolerance,
            max_iterations,
        }
    }
}

impl Default for SprsPcg {
    fn default() -> Self {
        Self::new(1e-10, 100_000)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl LinearSolver for SprsPcg {
    fn name(&self) -> &str {
        "sprs-pcg"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        // A symmetric matrix in CSC is the same matrix in CSR.
        let m = CsMat::try_new((a.n, a.n), a.col_ptr.clone(), a.row_idx.clone(), a.values.clone()).map_err(|e| {
            SolverError::Factorisation {
                solver: "sprs-pcg".into(),
                reason: format!("invalid matrix: {:?}", e.3),
            }
        })?;
        self.inverse_diagonal = a
            .diagonal()
            .iter()
            .map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 })
            .collect();
        self.matrix = Some(m);
        Ok(())
    }

    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        let Some(a) = &self.matrix else {
            return Err(SolverError::Usage("sprs-pcg: solve before factorize".into()));
        };
        let n = b.len();
        x.iter_mut().for_each(|v| *v = 0.0);
        let b_norm = dot(b, b).sqrt();
        if b_norm == 0.0 {
            return Ok(SolveStats::default());
        }
        let mut r = b.to_vec();
        let mut z: Vec<f64> = r.iter().zip(&self.inverse_diagonal).map(|(r, d)| r * d).collect();
        let mut p = z.clone();
        let mut ap = vec![0.0; n];
        let mut rz = dot(&r, &z);
        for it in 1..=self.max_iterations {
            ap.iter_mut().for_each(|v| *v = 0.0);
            mul_acc_mat_vec_csr(a.view(), &p[..], &mut ap[..]);
            let pap = dot(&p, &ap);
            if pap <= 0.0 {
                return Err(SolverError::Factorisation {
                    solver: "sprs-pcg".into(),
                    reason: "matrix is not positive definite".into(),
                });
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            let res = dot(&r, &r).sqrt() / b_norm;
            if res <= self.tolerance {
                return Ok(SolveStats {
                    iterations: it,
                    relative_residual: res,
                });
            }
            for i in 0..n {
                z[i] = r[i] * self.inverse_diagonal[i];
            }
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        Err(SolverError::NotConverged {
            solver: "sprs-pcg".into(),
            iterations: self.max_iterations,
            residual: dot(&r, &r).sqrt() / b_norm,
        })
    }
}
