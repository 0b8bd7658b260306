//! A solver for tangents that are symmetric but for a few rows: GMRES on `K`, preconditioned
//! by the LDLᵀ of its symmetric part.
//!
//! A slipping Coulomb interface couples each slipping node's tangential force to its normal
//! gap one way (`∂t/∂g = µ ∂p/∂g`), so the tangent is `K = Kₛ + Kₐ` with `Kₛ = (K + Kᵀ)/2`
//! and `Kₐ` nonzero only in the contact face's rows and columns. With `Kₛ` factorised by
//! [`FaerLdlt`] (two-way where that pays), GMRES on `K Kₛ⁻¹ y = b`, `x = Kₛ⁻¹ y`, meets an
//! operator `I + Kₐ Kₛ⁻¹` that differs from the identity by a matrix of rank at most the number
//! of unknowns `Kₐ` touches, and by little when `µ` is small: it ends in a few iterations.
//! (Saad, *Iterative Methods for Sparse Linear Systems*, 2nd ed., SIAM 2003, §9.3: right
//! preconditioning; the Arnoldi basis by modified Gram–Schmidt, the least-squares problem by
//! Givens rotations, §6.5.3.)
//!
//! The residual it reaches is checked on `K` itself; should GMRES not reach
//! [`SymmetricPartGmres::TOLERANCE`] in [`SymmetricPartGmres::MAX_ITERATIONS`], or should the
//! symmetric part not factorise, the matrix is factorised by [`FaerLu`] and solved by it;
//! after [`SymmetricPartGmres::FALLBACKS_TO_STAY`] such solves in a row the LU keeps the run.
//! Every step is a fixed sequence of operations: the results do not depend on the thread
//! count.

use super::{FaerLdlt, FaerLu};
use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// GMRES on `K`, preconditioned by the LDLᵀ of `(K + Kᵀ)/2`, with faer's LU as the fallback.
#[derive(Default)]
pub struct SymmetricPartGmres {
    ldlt: FaerLdlt,
    /// `(K + Kᵀ)/2` on `K`'s pattern (which is symmetric).
    symmetric: CscMatrix,
    /// For each stored entry, the position of its transpose.
    transpose: Vec<usize>,
    /// `K`, for the products, and its largest absolute row sum `‖K‖∞`.
    matrix: CscMatrix,
    matrix_norm: f64,
    lu: Option<FaerLu>,
    /// The LU holds the last matrix (the LDLᵀ of its symmetric part failed, or GMRES did).
    on_lu: bool,
    /// The Arnoldi basis (`MAX_ITERATIONS + 1` vectors) and scratch.
    basis: Vec<Vec<f64>>,
    work: Vec<f64>,
    preconditioned: Vec<f64>,
    /// A solve's residual, `K x` and correction.
    cycle: (Vec<f64>, Vec<f64>, Vec<f64>),
    factorised: bool,
    /// GMRES iterations over all solves, solves that fell back on the LU, and those in a row.
    iterations: usize,
    fallbacks: usize,
    fallbacks_in_a_row: usize,
    /// The LU solves every matrix from now on.
    lu_only: bool,
}

impl SymmetricPartGmres {
    /// The backward error `‖b − K x‖∞ / (‖K‖∞ ‖x‖∞ + ‖b‖∞)` a solve must reach: about 45
    /// machine epsilons, of the order of a direct solve's own residual. (A
    /// residual relative to `‖b‖` alone would ask an ill-conditioned `K` for more than its
    /// round-off allows, or let the error grow with its condition.)
    pub const TOLERANCE: f64 = 1e-14;
    /// The Arnoldi estimate a GMRES cycle aims at, relative to the cycle's right-hand side.
    const CYCLE_TOLERANCE: f64 = 1e-12;
    /// GMRES iterations in a cycle, and cycles, before the LU takes over.
    pub const MAX_ITERATIONS: usize = 40;
    const MAX_CYCLES: usize = 4;
    /// Solves in a row that fell back on the LU, after which the LU solves every matrix.
    pub const FALLBACKS_TO_STAY: usize = 3;

    /// GMRES iterations over all solves so far, and the solves that fell back on the LU.
    pub fn counts(&self) -> (usize, usize) {
        (self.iterations, self.fallbacks)
    }

    fn lu_solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        let lu = self.lu.get_or_insert_with(FaerLu::default);
        if !self.on_lu {
            lu.factorize(&self.matrix)?;
            self.on_lu = true;
        }
        lu.solve(b, x)
    }

    /// One GMRES(m) cycle from `x = 0`: the iterations taken.
    fn gmres(&mut self, b: &[f64], x: &mut [f64]) -> Result<usize, SolverError> {
        let n = b.len();
        let m = Self::MAX_ITERATIONS;
        let beta = norm(b);
        x.iter_mut().for_each(|v| *v = 0.0);
        if beta == 0.0 {
            return Ok(0);
        }
        self.basis.resize_with(m + 1, Vec::new);
        self.basis.iter_mut().for_each(|v| v.resize(n, 0.0));
        self.work.resize(n, 0.0);
        self.preconditioned.resize(n, 0.0);
        self.basis[0].iter_mut().zip(b).for_each(|(v, bi)| *v = bi / beta);
        // Hessenberg columns (after the rotations), the rotations and the rotated right side.
        let mut h: Vec<Vec<f64>> = Vec::with_capacity(m);
        let mut rotations: Vec<(f64, f64)> = Vec::with_capacity(m);
        let mut g = vec![0.0; m + 1];
        g[0] = beta;
        let mut k = 0;
        while k < m {
            self.ldlt.solve(&self.basis[k], &mut self.preconditioned)?;
            self.matrix.mul_vec(&self.preconditioned, &mut self.work);
            let mut column = vec![0.0; k + 2];
            for (i, c) in column.iter_mut().enumerate().take(k + 1) {
                let hik = dot(&self.work, &self.basis[i]);
                *c = hik;
                self.work
                    .iter_mut()
                    .zip(&self.basis[i])
                    .for_each(|(w, v)| *w -= hik * v);
            }
            let next = norm(&self.work);
            column[k + 1] = next;
            if next > 0.0 {
                self.basis[k + 1]
                    .iter_mut()
                    .zip(&self.work)
                    .for_each(|(v, w)| *v = w / next);
            }
            for (i, &(c, s)) in rotations.iter().enumerate() {
                let (a, b2) = (column[i], column[i + 1]);
                column[i] = c * a + s * b2;
                column[i + 1] = -s * a + c * b2;
            }
            let (a, b2) = (column[k], column[k + 1]);
            let r = a.hypot(b2);
            let (c, s) = if r > 0.0 { (a / r, b2 / r) } else { (1.0, 0.0) };
            column[k] = r;
            column[k + 1] = 0.0;
            rotations.push((c, s));
            g[k + 1] = -s * g[k];
            g[k] *= c;
            h.push(column);
            k += 1;
            if g[k].abs() <= Self::CYCLE_TOLERANCE * beta || next == 0.0 {
                break;
            }
        }
        // Back substitution for y, then x = Kₛ⁻¹ V y.
        let mut y = vec![0.0; k];
        for i in (0..k).rev() {
            let s: f64 = (i + 1..k).map(|j| h[j][i] * y[j]).sum();
            y[i] = (g[i] - s) / h[i][i];
        }
        self.work.iter_mut().for_each(|w| *w = 0.0);
        for (yi, v) in y.iter().zip(&self.basis) {
            self.work.iter_mut().zip(v).for_each(|(w, vi)| *w += yi * vi);
        }
        self.ldlt.solve(&self.work, x)?;
        Ok(k)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p * q).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

impl LinearSolver for SymmetricPartGmres {
    fn name(&self) -> &str {
        "ldlt-gmres"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        self.factorised = false;
        let same_pattern = self.matrix.n == a.n && self.matrix.col_ptr == a.col_ptr && self.matrix.row_idx == a.row_idx;
        if !same_pattern {
            // A new pattern: new analyses too.
            self.ldlt = FaerLdlt::default();
            self.lu = None;
            self.transpose = (0..a.n)
                .flat_map(|c| (a.col_ptr[c]..a.col_ptr[c + 1]).map(move |k| (k, c)))
                .map(|(k, c)| {
                    a.position(c, a.row_idx[k])
                        .ok_or_else(|| SolverError::Usage("ldlt-gmres: the tangent's pattern is not symmetric".into()))
                })
                .collect::<Result<_, _>>()?;
            self.matrix = a.clone();
            self.symmetric = a.clone();
        } else {
            self.matrix.values.copy_from_slice(&a.values);
        }
        for (k, s) in self.symmetric.values.iter_mut().enumerate() {
            *s = 0.5 * (a.values[k] + a.values[self.transpose[k]]);
        }
        let mut row_sums = vec![0.0; a.n];
        for (k, &r) in a.row_idx.iter().enumerate() {
            row_sums[r] += a.values[k].abs();
        }
        self.matrix_norm = row_sums.into_iter().fold(0.0, f64::max);
        self.on_lu = false;
        if self.lu_only {
            self.lu.get_or_insert_with(FaerLu::default).factorize(a)?;
            self.on_lu = true;
        } else if self.ldlt.factorize(&self.symmetric).is_err() {
            self.fallbacks += 1;
            let lu = self.lu.get_or_insert_with(FaerLu::default);
            lu.factorize(a)?;
            self.on_lu = true;
        }
        self.factorised = true;
        Ok(())
    }

    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        if !self.factorised {
            return Err(SolverError::Usage(
                "ldlt-gmres: solve before a successful factorize".into(),
            ));
        }
        if b.len() != self.matrix.n || x.len() != self.matrix.n {
            return Err(SolverError::Usage(format!(
                "ldlt-gmres: size {} expected, got {}",
                self.matrix.n,
                b.len()
            )));
        }
        if self.on_lu {
            return self.lu_solve(b, x);
        }
        // Restarted from the true residual: x += GMRES(b − K x).
        let n = b.len();
        let b_norm = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let (mut residual, mut correction, mut dx) = std::mem::take(&mut self.cycle);
        residual.clear();
        residual.extend_from_slice(b);
        correction.resize(n, 0.0);
        dx.resize(n, 0.0);
        x.iter_mut().for_each(|v| *v = 0.0);
        let outcome = self.cycles(b, x, b_norm, &mut residual, &mut correction, &mut dx);
        self.cycle = (residual, correction, dx);
        match outcome {
            Some(stats) => {
                self.fallbacks_in_a_row = 0;
                Ok(stats)
            }
            None => {
                self.fallbacks += 1;
                self.fallbacks_in_a_row += 1;
                if self.fallbacks_in_a_row >= Self::FALLBACKS_TO_STAY && !self.lu_only {
                    tracing::info!(
                        "ldlt-gmres: GMRES fell short {} solves in a row; faer's LU solves the rest of the run",
                        self.fallbacks_in_a_row
                    );
                    self.lu_only = true;
                }
                self.lu_solve(b, x)
            }
        }
    }
}

impl SymmetricPartGmres {
    /// GMRES cycles restarted from the true residual (`x += GMRES(b − K x)`) until it meets
    /// the tolerance; `None` if they do not.
    fn cycles(
        &mut self,
        b: &[f64],
        x: &mut [f64],
        b_norm: f64,
        residual: &mut [f64],
        correction: &mut [f64],
        dx: &mut [f64],
    ) -> Option<SolveStats> {
        let mut iterations = 0;
        for _ in 0..Self::MAX_CYCLES {
            match self.gmres(residual, dx) {
                Ok(k) if dx.iter().all(|v| v.is_finite()) => iterations += k,
                outcome => {
                    tracing::debug!(?outcome, "ldlt-gmres: GMRES failed, the LU solves");
                    return None;
                }
            }
            x.iter_mut().zip(dx.iter()).for_each(|(v, d)| *v += d);
            self.matrix.mul_vec(x, correction);
            residual
                .iter_mut()
                .zip(b.iter().zip(correction.iter()))
                .for_each(|(r, (bi, kx))| *r = bi - kx);
            if !residual.iter().chain(x.iter()).all(|v| v.is_finite()) {
                return None;
            }
            let r_norm = residual.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let x_norm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let scale = self.matrix_norm * x_norm + b_norm;
            if r_norm <= Self::TOLERANCE * scale {
                self.iterations += iterations;
                return Some(SolveStats {
                    iterations,
                    relative_residual: if b_norm > 0.0 { r_norm / b_norm } else { r_norm },
                });
            }
        }
        tracing::debug!(iterations, "ldlt-gmres: GMRES fell short, the LU solves");
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_solver::relative_residual;

    /// A periodic strip's SPD matrix (2 unknowns a node) with one-way couplings `µ k` from
    /// the bottom row's normal to its tangential unknowns, as a slipping Coulomb face adds.
    fn slipping_strip(nx: usize, ny: usize, mu: f64) -> CscMatrix {
        let node = |i: usize, j: usize| j * nx + i % nx;
        let mut entries: Vec<(usize, usize, f64)> = Vec::new();
        let ke = [
            [4.0, -1.0, -2.0, -1.0],
            [-1.0, 4.0, -1.0, -2.0],
            [-2.0, -1.0, 4.0, -1.0],
            [-1.0, -2.0, -1.0, 4.0],
        ];
        for j in 0..ny - 1 {
            for i in 0..nx {
                let nodes = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)];
                let k = (1.5 + ((i * 7 + j * 13) % 11) as f64 / 11.0) / 6.0;
                for (a, &p) in nodes.iter().enumerate() {
                    for (b, &q) in nodes.iter().enumerate() {
                        for c in 0..2 {
                            entries.push((2 * p + c, 2 * q + c, k * ke[a][b]));
                        }
                        entries.push((2 * p, 2 * q + 1, 0.0));
                        entries.push((2 * p + 1, 2 * q, 0.0));
                    }
                }
            }
        }
        // The face: a normal penalty 10, and the tangential row's one-way µ·10 on the normal
        // (the sign of the slip alternating along the face).
        for i in 0..nx {
            let (t, nrm) = (2 * node(i, 0), 2 * node(i, 0) + 1);
            entries.push((nrm, nrm, 10.0));
            entries.push((t, t, 0.5));
            let sign = if i % 3 == 0 { -1.0 } else { 1.0 };
            entries.push((t, nrm, sign * mu * 10.0));
            entries.push((nrm, t, 0.0));
        }
        let pairs: Vec<(usize, usize)> = entries.iter().map(|&(r, c, _)| (r, c)).collect();
        let mut a = CscMatrix::from_pattern(2 * nx * ny, &pairs);
        for (r, c, v) in entries {
            let k = a.position(r, c).unwrap();
            a.values[k] += v;
        }
        a
    }

    /// GMRES on the symmetric part's LDLᵀ solves the non-symmetric system to the tolerance
    /// in a few iterations, as the LU does.
    #[test]
    fn gmres_on_the_symmetric_part_solves_as_the_lu() {
        for mu in [0.025, 0.3] {
            let a = slipping_strip(80, 8, mu);
            let b: Vec<f64> = (0..a.n).map(|i| (0.3 * i as f64).cos()).collect();
            let mut s = SymmetricPartGmres::default();
            let mut lu = FaerLu::default();
            let (mut x, mut y) = (vec![0.0; a.n], vec![0.0; a.n]);
            s.factorize(&a).unwrap();
            let stats = s.solve(&b, &mut x).unwrap();
            println!("µ {mu}: {} GMRES iterations", stats.iterations);
            lu.factorize(&a).unwrap();
            lu.solve(&b, &mut y).unwrap();
            assert!(relative_residual(&a, &b, &x) < 1e-12, "µ {mu}");
            let largest = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(
                x.iter().zip(&y).all(|(p, q)| (p - q).abs() <= 1e-10 * largest),
                "µ {mu}"
            );
            assert_eq!(s.counts().1, 0, "µ {mu}: no fallback");
            // The first cycle's 1e-12 and a second one to round-off (a second cycle is
            // what µ = 0.3 takes).
            assert!(
                stats.iterations >= 2 && stats.iterations <= 2 * SymmetricPartGmres::MAX_ITERATIONS,
                "µ {mu}: {} iterations",
                stats.iterations
            );
        }
    }

    /// A matrix whose symmetric part is singular falls back on the LU.
    #[test]
    fn a_singular_symmetric_part_falls_back_on_the_lu() {
        // A skew matrix: its symmetric part is zero.
        let mut a = CscMatrix::from_pattern(2, &[(0, 0), (0, 1), (1, 0), (1, 1)]);
        a.values = vec![0.0, -1.0, 1.0, 0.0];
        let mut s = SymmetricPartGmres::default();
        let mut x = vec![0.0; 2];
        s.factorize(&a).unwrap();
        s.solve(&[1.0, 2.0], &mut x).unwrap();
        assert!(relative_residual(&a, &[1.0, 2.0], &x) < 1e-14);
        assert_eq!(s.counts().1, 1);
    }
}
