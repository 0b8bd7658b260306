//! Scatter of local (element or node) values into the global system: every local value is a
//! linear combination of free unknowns (hanging-node ties and the shared top unknown make
//! some combinations longer than one term), `R += Tᵀ r`, `K += Tᵀ k T`.

use crate::sparse::CscMatrix;

/// Most local values of a scatter: a quad's 8.
const MAX_LOCALS: usize = 8;
/// Most global unknowns of a scatter: each of 8 local values tied to at most two.
const MAX_GLOBALS: usize = 16;

/// How local degrees of freedom scatter into the global system.
#[derive(Debug, Clone)]
pub(crate) struct Scatter {
    /// Global unknowns touched.
    globals: Vec<usize>,
    /// Position in the CSC values of (globals[i], globals[j]), row-major.
    positions: Vec<usize>,
    /// Every local value is one global unknown with weight 1 (no ties): `direct[l]` is the
    /// index into `globals` of local `l`, or `None` for a fixed local value.
    direct: Option<Vec<Option<usize>>>,
    /// `T`'s nonzeros `(index into globals, weight)`, local by local:
    /// `terms[term_ptr[l]..term_ptr[l + 1]]`.
    terms: Vec<(usize, f64)>,
    term_ptr: Vec<usize>,
}

impl Scatter {
    pub(crate) fn new(locals: &[&Vec<(usize, f64)>]) -> Self {
        let mut globals: Vec<usize> = locals.iter().flat_map(|c| c.iter().map(|&(d, _)| d)).collect();
        globals.sort_unstable();
        globals.dedup();
        let ng = globals.len();
        assert!(
            locals.len() <= MAX_LOCALS && ng <= MAX_GLOBALS,
            "a scatter of {} local values over {ng} unknowns",
            locals.len()
        );
        let direct = locals
            .iter()
            .map(|c| match c.as_slice() {
                [] => Some(None),
                [(d, w)] if *w == 1.0 => Some(globals.binary_search(d).ok()),
                _ => None,
            })
            .collect::<Option<Vec<Option<usize>>>>();
        // T's nonzeros, a row of T at a time (repeated unknowns of one combination merged).
        let mut terms = Vec::new();
        let mut term_ptr = vec![0];
        for comb in locals {
            let mut row = [0.0; MAX_GLOBALS];
            for &(d, w) in comb.iter() {
                row[globals.binary_search(&d).unwrap_or(0)] += w;
            }
            terms.extend(
                row[..ng]
                    .iter()
                    .enumerate()
                    .filter(|(_, w)| **w != 0.0)
                    .map(|(g, w)| (g, *w)),
            );
            term_ptr.push(terms.len());
        }
        Self {
            globals,
            positions: Vec::new(),
            direct,
            terms,
            term_ptr,
        }
    }

    pub(crate) fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.globals
            .iter()
            .flat_map(move |&r| self.globals.iter().map(move |&c| (r, c)))
    }

    pub(crate) fn locate(&mut self, m: &CscMatrix) {
        let g = &self.globals;
        self.positions = g
            .iter()
            .flat_map(|&r| g.iter().map(move |&c| m.position(r, c).unwrap_or(0)))
            .collect();
    }

    /// `T`'s nonzeros in row `l`: `(index into globals, weight)`.
    fn terms(&self, l: usize) -> &[(usize, f64)] {
        &self.terms[self.term_ptr[l]..self.term_ptr[l + 1]]
    }

    /// Local values `x_l = Σ_g T[l][g] u[g]`.
    pub(crate) fn gather(&self, u: &[f64], out: &mut [f64]) {
        if let Some(direct) = &self.direct {
            for (o, g) in out.iter_mut().zip(direct) {
                *o = g.map_or(0.0, |g| u[self.globals[g]]);
            }
            return;
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = self.terms(l).iter().map(|&(g, w)| w * u[self.globals[g]]).sum();
        }
    }

    /// The global unknowns of the local values when every one is a single unknown of weight 1
    /// (`None` for a fixed local value), or `None` when some are tied combinations.
    pub(crate) fn direct_globals(&self) -> Option<Vec<Option<usize>>> {
        self.direct
            .as_ref()
            .map(|d| d.iter().map(|g| g.map(|g| self.globals[g])).collect())
    }

    /// The global unknowns touched, ascending.
    pub(crate) fn globals(&self) -> &[usize] {
        &self.globals
    }

    /// `Tᵀ r` into `r_out` (`ng` values) and, given `k`, `Tᵀ k T` into `k_out` (`ng × ng`,
    /// row-major): the values that [`Scatter::add`] adds on its tied path, from `T`'s nonzeros
    /// only (a hanging node's value is a combination of two unknowns).
    pub(crate) fn transform(&self, r: &[f64], k: Option<&[f64]>, r_out: &mut [f64], k_out: &mut [f64]) {
        let ng = self.globals.len();
        let nl = r.len();
        r_out.iter_mut().for_each(|v| *v = 0.0);
        for (l, rl) in r.iter().enumerate() {
            for &(g, w) in self.terms(l) {
                r_out[g] += w * rl;
            }
        }
        let Some(k) = k else { return };
        k_out.iter_mut().for_each(|v| *v = 0.0);
        for l in 0..nl {
            for &(gi, wi) in self.terms(l) {
                let row = &mut k_out[gi * ng..(gi + 1) * ng];
                for q in 0..nl {
                    let kw = wi * k[l * nl + q];
                    for &(gj, wj) in self.terms(q) {
                        row[gj] += kw * wj;
                    }
                }
            }
        }
    }

    /// `R += Tᵀ r`, `K += Tᵀ k T` (k is `nl × nl`, row-major); adding to a matrix needs the
    /// positions of [`Scatter::locate`].
    pub(crate) fn add(&self, r: &[f64], k: Option<&[f64]>, residual: &mut [f64], matrix: Option<&mut CscMatrix>) {
        let ng = self.globals.len();
        let nl = r.len();
        debug_assert!(
            matrix.is_none() || self.positions.len() == ng * ng,
            "a scatter adds to a matrix only after locate"
        );
        if let Some(direct) = &self.direct {
            for (l, g) in direct.iter().enumerate() {
                if let Some(g) = g {
                    residual[self.globals[*g]] += r[l];
                }
            }
            if let (Some(k), Some(m)) = (k, matrix) {
                for (l, gl) in direct.iter().enumerate() {
                    let Some(gl) = gl else { continue };
                    for (q, gq) in direct.iter().enumerate() {
                        if let Some(gq) = gq {
                            m.values[self.positions[gl * ng + gq]] += k[l * nl + q];
                        }
                    }
                }
            }
            return;
        }
        let (mut r_out, mut k_out) = ([0.0; MAX_GLOBALS], [0.0; MAX_GLOBALS * MAX_GLOBALS]);
        self.transform(r, k, &mut r_out[..ng], &mut k_out[..ng * ng]);
        for (g, v) in r_out[..ng].iter().enumerate() {
            residual[self.globals[g]] += v;
        }
        if let (Some(_), Some(m)) = (k, matrix) {
            for (p, v) in self.positions.iter().zip(&k_out[..ng * ng]) {
                m.values[*p] += v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Tᵀ r` and `Tᵀ k T` on `T`'s nonzeros are the dense products with `T` written out, and
    /// `gather` is `T u`.
    #[test]
    fn the_tie_transform_is_the_dense_product() {
        let c = |v: &[(usize, f64)]| v.to_vec();
        let locals = [
            c(&[(3, 1.0)]),
            c(&[(9, 1.0)]),
            c(&[(5, 0.5), (3, 0.5)]),
            c(&[(7, 0.3), (9, 0.7)]),
            c(&[(5, 1.0)]),
            c(&[]),
            c(&[(1, 1.0)]),
            c(&[(1, 1.0)]),
        ];
        let sc = Scatter::new(&locals.iter().collect::<Vec<_>>());
        let globals = sc.globals().to_vec();
        assert_eq!(globals, vec![1, 3, 5, 7, 9]);
        let ng = globals.len();
        let mut t = vec![[0.0; 5]; 8];
        for (l, comb) in locals.iter().enumerate() {
            for &(d, w) in comb {
                t[l][globals.iter().position(|&g| g == d).unwrap()] += w;
            }
        }
        let r: Vec<f64> = (0..8).map(|i| (i as f64 * 0.37).sin()).collect();
        let k: Vec<f64> = (0..64).map(|i| (i as f64 * 0.11).cos()).collect();
        let (mut r_out, mut k_out) = (vec![0.0; ng], vec![0.0; ng * ng]);
        sc.transform(&r, Some(&k), &mut r_out, &mut k_out);
        for g in 0..ng {
            let want: f64 = (0..8).map(|l| t[l][g] * r[l]).sum();
            assert!((r_out[g] - want).abs() < 1e-14, "r[{g}]");
            for h in 0..ng {
                let want: f64 = (0..8)
                    .flat_map(|l| (0..8).map(move |q| (l, q)))
                    .map(|(l, q)| t[l][g] * k[l * 8 + q] * t[q][h])
                    .sum();
                assert!((k_out[g * ng + h] - want).abs() < 1e-13, "K[{g}][{h}]");
            }
        }
        let u: Vec<f64> = (0..10).map(|i| i as f64 * 1.5 - 2.0).collect();
        let mut local = [0.0; 8];
        sc.gather(&u, &mut local);
        for l in 0..8 {
            let want: f64 = (0..ng).map(|g| t[l][g] * u[globals[g]]).sum();
            assert!((local[l] - want).abs() < 1e-14, "x[{l}]");
        }
    }
}
