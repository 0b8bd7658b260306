//! One supernodal LDLᵀ factor of a principal submatrix of `A`, in an order fixed beforehand.
//!
//! The block holds `forward[local] = global`: its rows and columns are those unknowns of `A`,
//! in that order. The lower triangle of the block is laid out once, with for each of its
//! values the position of that value in `A`; faer factorises it in the identity order, so a
//! numeric factorisation only gathers the values (a sixth of a millisecond on the default
//! scene) instead of faer's permutation, which rebuilds the permuted pattern as well every
//! time. With every unknown in AMD's order this is the whole factor ([`super::FaerLdlt`]);
//! with one half of the unknowns and the separator last it is one side of the two-way
//! factorisation ([`super::two_way`]).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use super::subtree_split::{supernode_work, SubtreeSplit, Supernodes};
use crate::linear_solver::SolverError;
use crate::sparse::CscMatrix;

/// The solver name in errors.
const NAME: &str = "faer-ldlt";

/// A factorisation error of this backend.
pub(super) fn error(reason: impl std::fmt::Display) -> SolverError {
    SolverError::Factorisation {
        solver: NAME.into(),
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

/// The pattern of `a`'s principal submatrix on `unknowns` (`unknowns[local] = global`), as
/// `(row, column)` pairs in local indices: both triangles, or the lower one.
fn sub_pattern(a: &CscMatrix, unknowns: &[usize], lower_only: bool) -> Vec<(usize, usize)> {
    let mut local = vec![usize::MAX; a.n];
    unknowns.iter().enumerate().for_each(|(l, &g)| local[g] = l);
    unknowns
        .iter()
        .enumerate()
        .flat_map(|(c, &g)| {
            a.row_idx[a.col_ptr[g]..a.col_ptr[g + 1]]
                .iter()
                .map(|&r| local[r])
                .filter(move |&r| r != usize::MAX && (!lower_only || r >= c))
                .map(move |r| (r, c))
        })
        .collect()
}

/// AMD's order of the principal submatrix of `a` on `unknowns` (global indices, returned in
/// AMD's order).
pub(super) fn amd_order(a: &CscMatrix, unknowns: &[usize]) -> Result<Vec<usize>, SolverError> {
    let sub = CscMatrix::from_pattern(unknowns.len(), &sub_pattern(a, unknowns, false));
    let sym = SymbolicSparseColMatRef::new_checked(sub.n, sub.n, &sub.col_ptr, None, &sub.row_idx);
    let ordered = factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Amd, params())
        .map_err(|e| error(format!("{e:?}")))?;
    Ok(match ordered.perm() {
        Some(p) => p.arrays().0.iter().map(|&l| unknowns[l]).collect(),
        None => unknowns.to_vec(),
    })
}

/// The factor of one principal submatrix.
pub(super) struct LdltBlock {
    /// `forward[local] = global`.
    pub(super) forward: Vec<usize>,
    /// The block's lower triangle (values gathered from `A` at `source`).
    lower: CscMatrix,
    source: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    factor_mem: MemBuffer,
    solve_mem: MemBuffer,
}

impl LdltBlock {
    /// The symbolic factorisation of `a`'s principal submatrix on `forward`, in that order.
    pub(super) fn new(a: &CscMatrix, forward: Vec<usize>) -> Result<Self, SolverError> {
        let pairs = sub_pattern(a, &forward, true);
        let m = forward.len();
        let lower = CscMatrix::from_pattern(m, &pairs);
        let source = (0..m)
            .flat_map(|c| {
                lower.row_idx[lower.col_ptr[c]..lower.col_ptr[c + 1]]
                    .iter()
                    .map(move |&r| (r, c))
            })
            .map(|(r, c)| {
                a.position(forward[r], forward[c])
                    .expect("the block's entries are the matrix's")
            })
            .collect();
        // faer's symbolic analysis reads the upper triangle in the identity order, whatever
        // side it is told: the transpose of the lower one.
        let upper_pairs: Vec<(usize, usize)> = pairs.iter().map(|&(r, c)| (c, r)).collect();
        let upper = CscMatrix::from_pattern(m, &upper_pairs);
        let symbolic = factorize_symbolic_cholesky(
            SymbolicSparseColMatRef::new_checked(m, m, &upper.col_ptr, None, &upper.row_idx),
            Side::Upper,
            SymmetricOrdering::Identity,
            params(),
        )
        .map_err(|e| error(format!("{e:?}")))?;
        let par = Par::Seq;
        Ok(Self {
            forward,
            lower,
            source,
            l_values: vec![0.0; symbolic.len_val()],
            factor_mem: MemBuffer::new(symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default())),
            solve_mem: MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, par)),
            symbolic,
        })
    }

    /// Number of unknowns.
    pub(super) fn len(&self) -> usize {
        self.forward.len()
    }

    /// The numeric factorisation of the block's values in `a` (`a`'s pattern is the one
    /// analysed). A failed one leaves a partly overwritten factor.
    pub(super) fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        for (v, &k) in self.lower.values.iter_mut().zip(&self.source) {
            *v = a.values[k];
        }
        let lower = &self.lower;
        let pattern = SymbolicSparseColMatRef::new_checked(lower.n, lower.n, &lower.col_ptr, None, &lower.row_idx);
        let mat = SparseColMatRef::new(pattern, &lower.values);
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                mat,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.factor_mem),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| error(format!("{e:?}")))
    }

    /// Solves with the whole block in place, `x` in the block's order.
    pub(super) fn solve_in_place(&mut self, x: &mut [f64]) {
        let ldlt = LdltRef::<usize, f64>::new(&self.symbolic, &self.l_values);
        let n = x.len();
        let rhs = MatMut::from_column_major_slice_mut(x, n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut self.solve_mem));
    }

    /// The supernodal structure (`None` only if faer chose a simplicial factor, which the
    /// analysis forbids).
    pub(super) fn supernodal(&self) -> Option<&SymbolicSupernodalCholesky<usize>> {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => Some(s),
            SymbolicCholeskyRaw::Simplicial(_) => None,
        }
    }

    /// The numeric factor's values (supernode by supernode, column-major).
    pub(super) fn l_values(&self) -> &[f64] {
        &self.l_values
    }

    /// Two independent halves of the factor's elimination tree and their separator, as
    /// columns of this block ([`SubtreeSplit`]).
    pub(super) fn subtree_split(&self) -> Option<SubtreeSplit> {
        let sn = self.supernodal()?;
        let ns = sn.n_supernodes();
        let begin: Vec<usize> = (0..ns).map(|s| sn.supernode_begin()[s]).chain([self.len()]).collect();
        let patterns: Vec<&[usize]> = (0..ns).map(|s| sn.supernode(s).pattern()).collect();
        SubtreeSplit::find(&Supernodes {
            begin: &begin,
            patterns: &patterns,
        })
    }

    /// The factorisation's work measure, [`supernode_work`] summed over the supernodes.
    pub(super) fn work(&self) -> f64 {
        let Some(sn) = self.supernodal() else {
            return f64::INFINITY;
        };
        (0..sn.n_supernodes())
            .map(|s| {
                let size = sn.supernode_end()[s] - sn.supernode_begin()[s];
                supernode_work(size, sn.supernode(s).pattern().len())
            })
            .sum()
    }
}
