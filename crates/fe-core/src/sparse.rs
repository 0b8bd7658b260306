//! Compressed-sparse-column matrix with a fixed pattern, refilled each Newton iteration.

/// A square CSC matrix (full, both triangles) whose pattern is built once per mesh.
#[derive(Debug, Clone, Default)]
pub struct CscMatrix {
    /// Dimension.
    pub n: usize,
    /// Column pointers (`n + 1`).
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column.
    pub row_idx: Vec<usize>,
    /// Values, aligned with `row_idx`.
    pub values: Vec<f64>,
}

impl CscMatrix {
    /// Pattern from (row, col) pairs (duplicates merged), values zero.
    pub fn from_pattern(n: usize, pairs: &[(usize, usize)]) -> Self {
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(r, c) in pairs {
            cols[c].push(r);
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(pairs.len());
        col_ptr.push(0);
        for col in cols.iter_mut() {
            col.sort_unstable();
            col.dedup();
            row_idx.extend_from_slice(col);
            col_ptr.push(row_idx.len());
        }
        let nnz = row_idx.len();
        Self {
            n,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
        }
    }

    /// Position of entry (row, col) in `values`, if it is in the pattern.
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        let (a, b) = (self.col_ptr[col], self.col_ptr[col + 1]);
        self.row_idx[a..b].binary_search(&row).ok().map(|k| a + k)
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Zeroes all values, keeping the pattern.
    pub fn clear(&mut self) {
        self.values.iter_mut().for_each(|v| *v = 0.0);
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for (c, xc) in x.iter().enumerate().take(self.n) {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.row_idx[k]] += self.values[k] * xc;
            }
        }
    }

    /// Diagonal entries (0 where absent).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n)
            .map(|i| self.position(i, i).map_or(0.0, |k| self.values[k]))
            .collect()
    }

    /// Replaces row and column `i` by the identity (a prescribed degree of freedom).
    pub fn constrain(&mut self, i: usize) {
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                if c == i || self.row_idx[k] == i {
                    self.values[k] = if c == self.row_idx[k] { 1.0 } else { 0.0 };
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_and_product_work() {
        let mut a = CscMatrix::from_pattern(3, &[(0, 0), (1, 0), (0, 1), (1, 1), (2, 2), (1, 0)]);
        assert_eq!(a.nnz(), 5);
        for (r, c, v) in [(0, 0, 2.0), (1, 0, -1.0), (0, 1, -1.0), (1, 1, 2.0), (2, 2, 3.0)] {
            let k = a.position(r, c).unwrap();
            a.values[k] = v;
        }
        assert!(a.position(2, 0).is_none());
        let mut y = vec![0.0; 3];
        a.mul_vec(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![0.0, 3.0, 9.0]);
        a.constrain(1);
        a.mul_vec(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![2.0, 2.0, 9.0]);
    }
}
