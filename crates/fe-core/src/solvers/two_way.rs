//! The LDLᵀ of a bisected matrix on two threads: each side with the separator last, then the
//! separator's dense Schur complement.
//!
//! With the unknowns split into sides 0 and 1 and a separator `s`
//! ([`super::subtree_split`]),
//!
//! ```text
//!     ⎡A₀₀  0   A₀ₛ⎤
//! A = ⎢ 0  A₁₁  A₁ₛ⎥ ,   S = Aₛₛ − Aₛ₀ A₀₀⁻¹ A₀ₛ − Aₛ₁ A₁₁⁻¹ A₁ₛ .
//!     ⎣Aₛ₀ Aₛ₁  Aₛₛ⎦
//! ```
//!
//! Each side `k` is factorised as its own block `Mₖ = [Aₖₖ Aₖₛ; Aₛₖ Aₛₛ]` (in the whole
//! factor's order, the separator last), on its own thread. The trailing block of that factor,
//! `Lₛₛ Dₛₛ Lₛₛᵀ = Aₛₛ − Aₛₖ Aₖₖ⁻¹ Aₖₛ = Tₖ`, is rebuilt densely, so that `S = T₀ + T₁ − Aₛₛ`,
//! which is factorised (dense LDLᵀ). The leading part of `Mₖ`'s factor is `Aₖₖ`'s.
//!
//! A solve runs the forward substitution of each side over its own columns only, from a
//! right-hand side whose separator entries are zero, which leaves `−Aₛₖ Aₖₖ⁻¹ bₖ` there (the
//! factor's `Lₛₖ Lₖₖ⁻¹ = Aₛₖ Aₖₖ⁻¹`); the separator is solved with `S` for `bₛ` plus both
//! sides' entries; the backward substitution of each side then
//! reads the separator's solution (block Gaussian elimination, e.g. Davis, *Direct Methods
//! for Sparse Linear Systems*, SIAM 2006, §7.6).
//!
//! The arithmetic is the same whichever thread runs which side, and in the same order: the
//! results do not depend on the thread count. Without pivoting, as the whole factor; unlike
//! it, each side's trailing block `Tₖ` must factorise too. A zero or non-finite pivot there
//! or in `S` is an error, on which [`super::FaerLdlt`] factorises the matrix whole.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt;
use faer::linalg::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::triangular_solve;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLdltRef;
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par};

use super::ldlt_block::{error, LdltBlock};
use crate::linear_solver::SolverError;
use crate::sparse::CscMatrix;

/// One side: its block (side in AMD's order, then the separator) and its scratch.
struct Side {
    block: LdltBlock,
    /// Unknowns of the side proper (the block's leading columns).
    own: usize,
    /// The rebuilt trailing block `Tₖ` (lower triangle, `s × s`).
    trailing: Mat<f64>,
    /// The trailing factor's `L` (unit lower) and `D`, densely.
    l_trailing: Mat<f64>,
    ld_trailing: Mat<f64>,
    /// A right-hand side in the block's order, and a supernode's rows below its diagonal.
    rhs: Vec<f64>,
    tmp: Vec<f64>,
}

/// The two-way factor.
pub(super) struct TwoWay {
    sides: [Side; 2],
    separator: Vec<usize>,
    /// Positions of the separator block's lower entries in `A` (`(row, col, k)` local).
    separator_entries: Vec<(usize, usize, usize)>,
    /// `S`, then its dense LDLᵀ in place (`D` on the diagonal).
    schur: Mat<f64>,
    schur_mem: MemBuffer,
    /// The separator's right-hand side and solution.
    separator_rhs: Vec<f64>,
}

impl Side {
    fn new(a: &CscMatrix, side: &[usize], separator: &[usize]) -> Result<Self, SolverError> {
        let forward: Vec<usize> = side.iter().chain(separator).copied().collect();
        let block = LdltBlock::new(a, forward)?;
        let s = separator.len();
        Ok(Self {
            own: side.len(),
            rhs: vec![0.0; block.len()],
            tmp: Vec::new(),
            block,
            trailing: Mat::zeros(s, s),
            l_trailing: Mat::zeros(s, s),
            ld_trailing: Mat::zeros(s, s),
        })
    }

    /// Factorises the block and rebuilds its trailing block `Tₖ = Lₛₛ Dₛₛ Lₛₛᵀ`.
    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        self.block.factorize(a)?;
        self.rebuild()
    }

    /// Rebuilds the trailing block `Tₖ = Lₛₛ Dₛₛ Lₛₛᵀ` from the factor.
    fn rebuild(&mut self) -> Result<(), SolverError> {
        let own = self.own;
        let Some(sn) = self.block.supernodal() else {
            return Err(error("no supernodal factor"));
        };
        let factor = SupernodalLdltRef::<usize, f64>::new(sn, self.block.l_values());
        let (l, ld) = (&mut self.l_trailing, &mut self.ld_trailing);
        for s in 0..sn.n_supernodes() {
            let node = factor.supernode(s);
            let (start, size) = (node.start(), node.val().ncols());
            if start + size <= own {
                continue;
            }
            let val = node.val();
            for j in start.max(own) - start..size {
                let col = start + j - own;
                let d = val[(j, j)];
                l[(col, col)] = 1.0;
                ld[(col, col)] = d;
                for i in j + 1..size {
                    l[(start + i - own, col)] = val[(i, j)];
                    ld[(start + i - own, col)] = val[(i, j)] * d;
                }
                for (p, &row) in node.pattern().iter().enumerate() {
                    l[(row - own, col)] = val[(size + p, j)];
                    ld[(row - own, col)] = val[(size + p, j)] * d;
                }
            }
        }
        if !ld.col_iter().all(|c| c.iter().all(|v| v.is_finite())) {
            return Err(error("a side's trailing block has a non-finite pivot"));
        }
        triangular::matmul(
            self.trailing.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            ld.as_ref(),
            BlockStructure::TriangularLower,
            l.as_ref().transpose(),
            BlockStructure::UnitTriangularUpper,
            1.0,
            Par::Seq,
        );
        Ok(())
    }

    /// The forward substitution over the side's own columns, and the diagonal scaling of
    /// them: `rhs`'s separator entries, zero before, become `−Aₛₖ Aₖₖ⁻¹ bₖ`.
    fn forward(&mut self) -> Result<(), SolverError> {
        let (x, tmp) = (&mut self.rhs, &mut self.tmp);
        for node in own_supernodes(&self.block, self.own)? {
            let (start, m) = (node.start, node.m);
            triangular_solve::solve_unit_lower_triangular_in_place_with_conj(
                node.top(),
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x[start..start + m], m, 1),
                Par::Seq,
            );
            let below = node.below();
            tmp.clear();
            tmp.resize(below.nrows(), 0.0);
            let rows = tmp.len();
            matmul::matmul(
                MatMut::from_column_major_slice_mut(tmp, rows, 1),
                Accum::Replace,
                below,
                MatRef::from_column_major_slice(&x[start..start + m], m, 1),
                1.0,
                Par::Seq,
            );
            for (i, t) in tmp.iter().enumerate() {
                x[node.row_below(i)] -= t;
            }
            for j in 0..m {
                x[start + j] /= node.val[(j, j)];
            }
        }
        Ok(())
    }

    /// The backward substitution over the side's own columns, with the separator's solution
    /// in `rhs`'s separator entries.
    fn backward(&mut self) -> Result<(), SolverError> {
        let (x, tmp) = (&mut self.rhs, &mut self.tmp);
        for node in own_supernodes(&self.block, self.own)?.rev() {
            let (start, m) = (node.start, node.m);
            let below = node.below();
            tmp.clear();
            tmp.extend((0..below.nrows()).map(|i| x[node.row_below(i)]));
            let rows = tmp.len();
            matmul::matmul(
                MatMut::from_column_major_slice_mut(&mut x[start..start + m], m, 1),
                Accum::Add,
                below.transpose(),
                MatRef::from_column_major_slice(tmp, rows, 1),
                -1.0,
                Par::Seq,
            );
            triangular_solve::solve_unit_upper_triangular_in_place_with_conj(
                node.top().transpose(),
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x[start..start + m], m, 1),
                Par::Seq,
            );
        }
        Ok(())
    }
}

/// A supernode that holds some of a side's own columns: it starts at column `start`, has
/// `size` columns of which the first `m` are the side's, its values `val` (the diagonal
/// block, then the rows of `pattern`).
struct OwnSupernode<'a> {
    start: usize,
    size: usize,
    m: usize,
    val: MatRef<'a, f64>,
    pattern: &'a [usize],
}

impl<'a> OwnSupernode<'a> {
    /// The unit lower triangle of the side's `m` columns.
    fn top(&self) -> MatRef<'a, f64> {
        self.val.subrows(0, self.m).subcols(0, self.m)
    }

    /// The rest of the side's `m` columns: the diagonal block below row `m`, then the pattern.
    fn below(&self) -> MatRef<'a, f64> {
        self.val.subrows(self.m, self.val.nrows() - self.m).subcols(0, self.m)
    }

    /// The row of [`OwnSupernode::below`]'s entry `i`.
    fn row_below(&self, i: usize) -> usize {
        row_below(self.start, self.size, self.m, self.pattern, i)
    }
}

/// The supernodes of `block`'s factor that hold its first `own` columns, in the elimination
/// order (the forward substitution's; reversed, the backward one's).
fn own_supernodes(
    block: &LdltBlock,
    own: usize,
) -> Result<impl DoubleEndedIterator<Item = OwnSupernode<'_>>, SolverError> {
    let sn = block.supernodal().ok_or_else(|| error("no supernodal factor"))?;
    let factor = SupernodalLdltRef::<usize, f64>::new(sn, block.l_values());
    Ok((0..sn.n_supernodes())
        .map(move |s| factor.supernode(s))
        .filter(move |node| node.start() < own)
        .map(move |node| {
            let size = node.val().ncols();
            OwnSupernode {
                start: node.start(),
                size,
                m: size.min(own - node.start()),
                val: node.val(),
                pattern: node.pattern(),
            }
        }))
}

/// The row of entry `i` below a supernode's first `m` columns (the supernode starts at column
/// `start`, has `size` columns and the off-diagonal `pattern`): its diagonal block's rows
/// below column `m`, then the pattern.
fn row_below(start: usize, size: usize, m: usize, pattern: &[usize], i: usize) -> usize {
    if i < size - m {
        start + m + i
    } else {
        pattern[i - (size - m)]
    }
}

impl TwoWay {
    /// The symbolic analysis of both sides for `a`'s pattern: `sides` and `separator` are
    /// unknowns of `a` in their elimination order.
    pub(super) fn new(a: &CscMatrix, sides: [&[usize]; 2], separator: &[usize]) -> Result<Self, SolverError> {
        let sep = separator;
        let s = sep.len();
        let sides = [Side::new(a, sides[0], sep)?, Side::new(a, sides[1], sep)?];
        let separator_entries = (0..s)
            .flat_map(|c| (c..s).map(move |r| (r, c)))
            .filter_map(|(r, c)| a.position(sep[r], sep[c]).map(|k| (r, c, k)))
            .collect();
        Ok(Self {
            sides,
            separator: sep.to_vec(),
            separator_entries,
            schur: Mat::zeros(s, s),
            schur_mem: MemBuffer::new(ldlt::factor::cholesky_in_place_scratch::<f64>(
                s,
                Par::Seq,
                Default::default(),
            )),
            separator_rhs: vec![0.0; s],
        })
    }

    /// Whether a supernode of a side spans the side's last columns and the separator's first
    /// (the partial substitutions' case).
    #[cfg(test)]
    pub(super) fn straddles(&self) -> bool {
        self.sides.iter().any(|side| {
            let Some(sn) = side.block.supernodal() else {
                return false;
            };
            (0..sn.n_supernodes()).any(|s| sn.supernode_begin()[s] < side.own && side.own < sn.supernode_end()[s])
        })
    }

    /// The numeric factorisation of `a`'s values.
    pub(super) fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        let [first, second] = &mut self.sides;
        let (r0, r1) = rayon::join(|| first.factorize(a), || second.factorize(a));
        r0?;
        r1?;
        let s = self.separator.len();
        let (t0, t1) = (&self.sides[0].trailing, &self.sides[1].trailing);
        for j in 0..s {
            for i in j..s {
                self.schur[(i, j)] = t0[(i, j)] + t1[(i, j)];
            }
        }
        for &(r, c, k) in &self.separator_entries {
            self.schur[(r, c)] -= a.values[k];
        }
        ldlt::factor::cholesky_in_place(
            self.schur.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut self.schur_mem),
            Default::default(),
        )
        .map_err(|e| error(format!("separator: {e:?}")))?;
        match (0..s).all(|i| self.schur[(i, i)].is_finite()) {
            true => Ok(()),
            false => Err(error("separator: a non-finite pivot")),
        }
    }

    /// Solves `a x = b` with the last factorised `a`.
    pub(super) fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<(), SolverError> {
        let [first, second] = &mut self.sides;
        let load = |side: &mut Side| {
            let own = side.own;
            for (r, &g) in side.rhs.iter_mut().zip(&side.block.forward).take(own) {
                *r = b[g];
            }
            side.rhs[own..].iter_mut().for_each(|r| *r = 0.0);
            side.forward()
        };
        let (r0, r1) = rayon::join(|| load(first), || load(second));
        r0?;
        r1?;
        let s = self.separator.len();
        for (i, (r, &g)) in self.separator_rhs.iter_mut().zip(&self.separator).enumerate() {
            *r = b[g] + self.sides[0].rhs[self.sides[0].own + i] + self.sides[1].rhs[self.sides[1].own + i];
        }
        let schur = self.schur.as_ref();
        ldlt::solve::solve_in_place_with_conj(
            schur,
            schur.diagonal(),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.separator_rhs, s, 1),
            Par::Seq,
            MemStack::new(&mut []),
        );
        let xs = &self.separator_rhs;
        let [first, second] = &mut self.sides;
        let back = |side: &mut Side| {
            let own = side.own;
            side.rhs[own..].copy_from_slice(xs);
            side.backward()
        };
        let (r0, r1) = rayon::join(|| back(first), || back(second));
        r0?;
        r1?;
        for side in &self.sides {
            for (r, &g) in side.rhs.iter().zip(&side.block.forward).take(side.own) {
                x[g] = *r;
            }
        }
        for (v, &g) in xs.iter().zip(&self.separator) {
            x[g] = *v;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::linear_solver::{relative_residual, LinearSolver};
    use crate::mesh::{CellMesh, MeshSettings};
    use crate::solvers::FaerLdlt;
    use crate::sparse::CscMatrix;

    /// The bilinear diffusion matrix of `mesh`'s elements (two unknowns a node, coupled within
    /// the node; the element's unit-square matrix scaled by a coefficient that varies from
    /// element to element), its bottom row held by a spring: SPD, with the pattern of the
    /// cell's tangent (hanging nodes kept as nodes of their own).
    fn graded_cell(mesh: &CellMesh, scale: f64) -> CscMatrix {
        let ke = [
            [4.0, -1.0, -2.0, -1.0],
            [-1.0, 4.0, -1.0, -2.0],
            [-2.0, -1.0, 4.0, -1.0],
            [-1.0, -2.0, -1.0, 4.0],
        ];
        let mut entries: Vec<(usize, usize, f64)> = Vec::new();
        for (e, element) in mesh.elements.iter().enumerate() {
            let k = scale * (1.5 + (e % 11) as f64 / 11.0) / 6.0;
            for (a, &p) in element.nodes.iter().enumerate() {
                for (b, &q) in element.nodes.iter().enumerate() {
                    for c in 0..2 {
                        for d in 0..2 {
                            let w = if c == d { 1.0 } else { 0.3 };
                            entries.push((2 * p + c, 2 * q + d, k * w * ke[a][b]));
                        }
                    }
                }
            }
        }
        for &i in &mesh.bottom {
            for c in 0..2 {
                entries.push((2 * i + c, 2 * i + c, scale));
            }
        }
        let pairs: Vec<(usize, usize)> = entries.iter().map(|&(r, c, _)| (r, c)).collect();
        let mut a = CscMatrix::from_pattern(2 * mesh.nodes.len(), &pairs);
        for (r, c, v) in entries {
            let k = a.position(r, c).unwrap();
            a.values[k] += v;
        }
        a
    }

    fn rhs(n: usize) -> Vec<f64> {
        (0..n).map(|i| (0.37 * i as f64).sin() + 0.1).collect()
    }

    /// A graded periodic cell of 100 µm × 100 µm with a 1 µm face: 2 050 unknowns, whose
    /// two-way factor takes 0.73 of the whole one's work.
    fn cell_matrix(scale: f64) -> CscMatrix {
        let mesh = CellMesh::build(&MeshSettings::new(100.0, 100.0, 1.0)).unwrap();
        graded_cell(&mesh, scale)
    }

    /// The two-way factor of a cell solves as the whole one does, to round-off, also after
    /// new values on the same pattern.
    #[test]
    fn the_two_way_factor_solves_as_the_whole_one() {
        let mut two_way = FaerLdlt::default();
        let mut whole = FaerLdlt::whole();
        for scale in [1.0, 250.0] {
            let a = cell_matrix(scale);
            let b = rhs(a.n);
            let (mut x, mut y) = (vec![0.0; a.n], vec![0.0; a.n]);
            two_way.factorize(&a).unwrap();
            two_way.solve(&b, &mut x).unwrap();
            whole.factorize(&a).unwrap();
            whole.solve(&b, &mut y).unwrap();
            assert!(two_way.is_two_way() && !whole.is_two_way() && !two_way.fell_back());
            let largest = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let difference = x.iter().zip(&y).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(difference <= 1e-12 * largest, "{difference:e} of {largest:e}");
            assert!(relative_residual(&a, &b, &x) < 1e-13);
        }
    }

    /// The same bits on one thread and on two: each side's arithmetic does not depend on
    /// which thread runs it.
    #[test]
    fn the_two_way_factor_is_the_same_bits_on_one_and_two_threads() {
        let a = cell_matrix(3.0);
        let b = rhs(a.n);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut s = FaerLdlt::default();
                let mut x = vec![0.0; a.n];
                s.factorize(&a).unwrap();
                s.solve(&b, &mut x).unwrap();
                assert!(s.is_two_way());
                x
            })
        };
        let (one, two) = (on(1), on(2));
        assert!(one.iter().zip(&two).all(|(p, q)| p.to_bits() == q.to_bits()));
    }

    /// The cell's split has a supernode across a side's end and the separator's start, so the
    /// partial substitutions' straddling case is what the agreement above checks.
    #[test]
    fn a_side_has_a_supernode_across_the_separator() {
        let a = cell_matrix(1.0);
        let mut s = FaerLdlt::default();
        s.factorize(&a).unwrap();
        let split = s.split_for_test().expect("two-way");
        assert!(split.straddles());
    }

    /// An indefinite matrix whose side 0 has a singular trailing block `T₀` while `S` and the
    /// whole factor's pivots are regular: the two-way factor fails and the whole one solves.
    #[test]
    fn a_singular_trailing_block_falls_back_on_the_whole_factor() {
        // Unknowns 0 and 1 the sides, 2 and 3 the separator: T₀ = [[0, 1], [1, 3]] (a zero
        // first pivot), T₁ = [[5, 1], [1, 3]], S = [[4, 1], [1, 3]].
        let pairs = [
            (0, 0),
            (1, 1),
            (2, 2),
            (3, 3),
            (0, 2),
            (2, 0),
            (1, 2),
            (2, 1),
            (2, 3),
            (3, 2),
        ];
        let mut a = CscMatrix::from_pattern(4, &pairs);
        for (r, c, v) in [
            (0, 0, 1.0),
            (1, 1, -1.0),
            (2, 2, 1.0),
            (3, 3, 3.0),
            (0, 2, 1.0),
            (2, 0, 1.0),
        ]
        .into_iter()
        .chain([(1, 2, 2.0), (2, 1, 2.0), (2, 3, 1.0), (3, 2, 1.0)])
        {
            let k = a.position(r, c).unwrap();
            a.values[k] = v;
        }
        let mut s = FaerLdlt::forced_two_way(&a, [&[0], &[1]], &[2, 3]);
        let b = [1.0, 2.0, 3.0, 4.0];
        let mut x = [0.0; 4];
        s.factorize(&a).unwrap();
        assert!(s.fell_back());
        s.solve(&b, &mut x).unwrap();
        assert!(relative_residual(&a, &b, &x) < 1e-14);
    }

    /// A singular matrix is an error, not a panic or a silent answer.
    #[test]
    fn a_singular_matrix_is_an_error() {
        let mut a = cell_matrix(1.0);
        // Unknown 0 loses its column and row.
        for c in 0..a.n {
            for k in a.col_ptr[c]..a.col_ptr[c + 1] {
                if c == 0 || a.row_idx[k] == 0 {
                    a.values[k] = 0.0;
                }
            }
        }
        let mut s = FaerLdlt::default();
        let mut x = vec![0.0; a.n];
        let failed = s.factorize(&a).is_err() || s.solve(&rhs(a.n), &mut x).is_err();
        assert!(failed && s.is_two_way());
    }
}
