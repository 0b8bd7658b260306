//! Direct solver: faer's supernodal sparse LDLᵀ with AMD ordering. The symbolic analysis is
//! done at the first `factorize` and reused (the pattern is fixed); the numeric factor storage
//! and scratch are kept between factorisations, so a Newton iteration allocates nothing here.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// faer sparse LDLᵀ (reads the lower triangle).
#[derive(Default)]
pub struct FaerLdlt {
    symbolic: Option<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    factor_mem: Option<MemBuffer>,
    solve_mem: Option<MemBuffer>,
    n: usize,
    factorised: bool,
}

impl FaerLdlt {
    fn error(reason: impl std::fmt::Display) -> SolverError {
        SolverError::Factorisation {
            solver: "faer-ldlt".into(),
            reason: reason.to_string(),
        }
    }
}

impl LinearSolver for FaerLdlt {
    fn name(&self) -> &str {
        "faer-ldlt"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        let sym_a = SymbolicSparseColMatRef::new_checked(a.n, a.n, &a.col_ptr, None, &a.row_idx);
        let par = Par::Seq;
        if self.symbolic.is_none() || self.n != a.n {
            let sym = factorize_symbolic_cholesky(
                sym_a,
                Side::Lower,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams {
                    // Supernodal is about 2× faster than faer's automatic (simplicial) choice on these
                    // 2D meshes of 10⁴ unknowns (measured with `hysfric bench`).
                    supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                    ..Default::default()
                },
            )
            .map_err(|e| Self::error(format!("{e:?}")))?;
            self.l_values = vec![0.0; sym.len_val()];
            self.factor_mem = Some(MemBuffer::new(
                sym.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
            ));
            self.solve_mem = Some(MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, par)));
            self.symbolic = Some(sym);
            self.n = a.n;
        }
        let (Some(sym), Some(mem)) = (&self.symbolic, &mut self.factor_mem) else {
            return Err(Self::error("no symbolic factorisation"));
        };
        if a.values.iter().any(|v| !v.is_finite()) {
            self.factorised = false;
            return Err(Self::error("matrix has non-finite entries"));
        }
        let mat = SparseColMatRef::new(sym_a, &a.values);
        // A failed numeric factorisation leaves a partly overwritten factor: no solve from it.
        self.factorised = false;
        sym.factorize_numeric_ldlt(
            &mut self.l_values,
            mat,
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(mem),
            Default::default(),
        )
        .map_err(|e| Self::error(format!("{e:?}")))?;
        // A singular matrix leaves non-finite entries in the factor; they reach every solve,
        // whose result is checked, so the factor itself is not scanned (that scan took a
        // sixth of a factorisation's time on the default scene).
        self.factorised = true;
        Ok(())
    }

    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        let (Some(sym), Some(mem), true) = (&self.symbolic, &mut self.solve_mem, self.factorised) else {
            return Err(SolverError::Usage(
                "faer-ldlt: solve before a successful factorize".into(),
            ));
        };
        if b.len() != self.n || x.len() != self.n {
            return Err(SolverError::Usage(format!(
                "faer-ldlt: size {} expected, got {}",
                self.n,
                b.len()
            )));
        }
        x.copy_from_slice(b);
        let ldlt = LdltRef::<usize, f64>::new(sym, &self.l_values);
        let rhs = MatMut::from_column_major_slice_mut(x, self.n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(mem));
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Self::error("solution has non-finite entries (singular matrix)"));
        }
        Ok(SolveStats {
            iterations: 1,
            relative_residual: 0.0,
        })
    }
}
