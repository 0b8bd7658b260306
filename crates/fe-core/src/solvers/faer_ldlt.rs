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
    permuted: Option<Permuted>,
    l_values: Vec<f64>,
    factor_mem: Option<MemBuffer>,
    solve_mem: Option<MemBuffer>,
    n: usize,
    factorised: bool,
}

/// The lower triangle of `P A Pᵀ` (its values gathered from `A` at `source`) and the
/// permutation (`forward[new] = old`).
struct Permuted {
    forward: Vec<usize>,
    lower: CscMatrix,
    source: Vec<usize>,
    /// Scratch: a right-hand side in the permuted order.
    rhs: Vec<f64>,
}

impl Permuted {
    /// The lower triangle of `P A Pᵀ` for `a`'s pattern (both triangles), with
    /// `inverse[old] = new`.
    fn new(a: &CscMatrix, forward: Vec<usize>, inverse: &[usize]) -> Self {
        let pairs: Vec<(usize, usize)> = (0..a.n)
            .flat_map(|c| a.row_idx[a.col_ptr[c]..a.col_ptr[c + 1]].iter().map(move |&r| (r, c)))
            .filter(|&(r, c)| r >= c)
            .map(|(r, c)| (inverse[r].max(inverse[c]), inverse[r].min(inverse[c])))
            .collect();
        let lower = CscMatrix::from_pattern(a.n, &pairs);
        let source = (0..a.n)
            .flat_map(|c| {
                lower.row_idx[lower.col_ptr[c]..lower.col_ptr[c + 1]]
                    .iter()
                    .map(move |&r| (r, c))
            })
            .map(|(r, c)| {
                a.position(forward[r], forward[c])
                    .expect("the permuted triangle's entries are the matrix's")
            })
            .collect();
        Self {
            forward,
            lower,
            source,
            rhs: vec![0.0; a.n],
        }
    }

    /// The upper triangle's pattern (the transpose of the lower one): what faer's symbolic
    /// analysis reads in the identity order, whatever side it is told.
    fn upper_pattern(&self) -> CscMatrix {
        let l = &self.lower;
        let pairs: Vec<(usize, usize)> = (0..l.n)
            .flat_map(|c| l.row_idx[l.col_ptr[c]..l.col_ptr[c + 1]].iter().map(move |&r| (c, r)))
            .collect();
        CscMatrix::from_pattern(l.n, &pairs)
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
        self.permuted = Some(permuted);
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
        let (Some(sym), Some(mem), Some(permuted)) = (&self.symbolic, &mut self.factor_mem, &mut self.permuted) else {
            return Err(Self::error("no symbolic factorisation"));
        };
        for (v, &k) in permuted.lower.values.iter_mut().zip(&permuted.source) {
            *v = a.values[k];
        }
        let lower = &permuted.lower;
        let pattern = SymbolicSparseColMatRef::new_checked(lower.n, lower.n, &lower.col_ptr, None, &lower.row_idx);
        let mat = SparseColMatRef::new(pattern, &lower.values);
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
        let (Some(sym), Some(mem), Some(permuted), true) =
            (&self.symbolic, &mut self.solve_mem, &mut self.permuted, self.factorised)
        else {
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
