//! Direct solver: faer's supernodal sparse LDLᵀ with AMD ordering. The symbolic analysis is
//! done at the first `factorize` and reused (the pattern is fixed); the numeric factor storage
//! and scratch are kept between factorisations, so a Newton iteration allocates nothing here.
//!
//! The fill-reducing permutation `P` is applied here, once for the pattern: the lower triangle
//! of `P A Pᵀ` is laid out at the first factorisation with, for each of its values, the
//! position of that value in `A`, and faer factorises it in the identity order. Each
//! factorisation then gathers the values (a sixth of a millisecond on the default scene)
//! instead of faer's permutation, which rebuilds the permuted pattern as well every time (3 %
//! of the default scene's samples, serial). Results are faer's own bit for bit: the same
//! values in the same positions of the same supernodes.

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
    permuted: Permuted,
    l_values: Vec<f64>,
    factor_mem: Option<MemBuffer>,
    solve_mem: Option<MemBuffer>,
    n: usize,
    factorised: bool,
}

/// The lower triangle of `P A Pᵀ`: its pattern, where each value comes from in `A`, and the
/// permutation (`forward[new] = old`).
#[derive(Default)]
struct Permuted {
    forward: Vec<usize>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    source: Vec<usize>,
    values: Vec<f64>,
    /// Scratch: a right-hand side in the permuted order.
    rhs: Vec<f64>,
}

impl Permuted {
    /// The lower triangle of `P A Pᵀ` for the lower triangle of `a`'s pattern, with
    /// `inverse[old] = new`, rows sorted within each column.
    fn new(a: &CscMatrix, forward: Vec<usize>, inverse: &[usize]) -> Self {
        let n = a.n;
        let mut entries: Vec<(usize, usize, usize)> = Vec::with_capacity(a.nnz() / 2 + n);
        for c in 0..n {
            for k in a.col_ptr[c]..a.col_ptr[c + 1] {
                let r = a.row_idx[k];
                if r >= c {
                    let (pr, pc) = (inverse[r], inverse[c]);
                    entries.push((pr.min(pc), pr.max(pc), k));
                }
            }
        }
        entries.sort_unstable();
        let mut col_ptr = vec![0; n + 1];
        for &(c, _, _) in &entries {
            col_ptr[c + 1] += 1;
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        Self {
            forward,
            col_ptr,
            row_idx: entries.iter().map(|e| e.1).collect(),
            source: entries.iter().map(|e| e.2).collect(),
            values: vec![0.0; entries.len()],
            rhs: vec![0.0; n],
        }
    }

    /// The upper triangle's pattern (the transpose of the lower one): what faer's symbolic
    /// analysis reads in the identity order, whatever side it is told.
    fn upper_pattern(&self) -> CscMatrix {
        let n = self.col_ptr.len() - 1;
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|c| {
                self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]]
                    .iter()
                    .map(move |&r| (c, r))
            })
            .collect();
        CscMatrix::from_pattern(n, &pairs)
    }
}

impl FaerLdlt {
    fn error(reason: impl std::fmt::Display) -> SolverError {
        SolverError::Factorisation {
            solver: "faer-ldlt".into(),
            reason: reason.to_string(),
        }
    }

    fn params() -> CholeskySymbolicParams<'static> {
        CholeskySymbolicParams {
            // Supernodal is about 2× faster than faer's automatic (simplicial) choice on these
            // 2D meshes of 10⁴ unknowns (measured with `hysfric bench`).
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        }
    }

    /// The AMD ordering of `a`'s pattern, the permuted lower triangle and its symbolic
    /// factorisation in the identity order, with the factor storage and scratch.
    fn analyse(&mut self, a: &CscMatrix, par: Par) -> Result<(), SolverError> {
        let sym_a = SymbolicSparseColMatRef::new_checked(a.n, a.n, &a.col_ptr, None, &a.row_idx);
        let ordered = factorize_symbolic_cholesky(sym_a, Side::Lower, SymmetricOrdering::Amd, Self::params())
            .map_err(|e| Self::error(format!("{e:?}")))?;
        let (forward, inverse): (Vec<usize>, Vec<usize>) = match ordered.perm() {
            Some(p) => {
                let (f, i) = p.arrays();
                (f.to_vec(), i.to_vec())
            }
            None => ((0..a.n).collect(), (0..a.n).collect()),
        };
        let permuted = Permuted::new(a, forward, &inverse);
        let upper = permuted.upper_pattern();
        let sym = factorize_symbolic_cholesky(
            SymbolicSparseColMatRef::new_checked(a.n, a.n, &upper.col_ptr, None, &upper.row_idx),
            Side::Upper,
            SymmetricOrdering::Identity,
            Self::params(),
        )
        .map_err(|e| Self::error(format!("{e:?}")))?;
        self.l_values = vec![0.0; sym.len_val()];
        self.factor_mem = Some(MemBuffer::new(
            sym.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
        ));
        self.solve_mem = Some(MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, par)));
        self.symbolic = Some(sym);
        self.permuted = permuted;
        self.n = a.n;
        Ok(())
    }
}

impl LinearSolver for FaerLdlt {
    fn name(&self) -> &str {
        "faer-ldlt"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        let par = Par::Seq;
        if self.symbolic.is_none() || self.n != a.n {
            self.analyse(a, par)?;
        }
        if a.values.iter().any(|v| !v.is_finite()) {
            self.factorised = false;
            return Err(Self::error("matrix has non-finite entries"));
        }
        let permuted = &mut self.permuted;
        for (v, &k) in permuted.values.iter_mut().zip(&permuted.source) {
            *v = a.values[k];
        }
        let (Some(sym), Some(mem)) = (&self.symbolic, &mut self.factor_mem) else {
            return Err(Self::error("no symbolic factorisation"));
        };
        let n = permuted.col_ptr.len() - 1;
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &permuted.col_ptr, None, &permuted.row_idx);
        let mat = SparseColMatRef::new(pattern, &permuted.values);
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
        let permuted = &mut self.permuted;
        for (r, &old) in permuted.rhs.iter_mut().zip(&permuted.forward) {
            *r = b[old];
        }
        let ldlt = LdltRef::<usize, f64>::new(sym, &self.l_values);
        let rhs = MatMut::from_column_major_slice_mut(&mut permuted.rhs, self.n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(mem));
        for (r, &old) in permuted.rhs.iter().zip(&permuted.forward) {
            x[old] = *r;
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Self::error("solution has non-finite entries (singular matrix)"));
        }
        Ok(SolveStats {
            iterations: 1,
            relative_residual: 0.0,
        })
    }
}
