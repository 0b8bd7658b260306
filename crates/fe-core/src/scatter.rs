//! Scatter of local (element or node) values into the global system: every local value is a
//! linear combination of free unknowns (hanging-node ties and the shared top unknown make
//! some combinations longer than one term), `R += Tᵀ r`, `K += Tᵀ k T`.

use crate::sparse::CscMatrix;

/// How local degrees of freedom scatter into the global system.
#[derive(Debug, Clone)]
pub(crate) struct Scatter {
    /// Global unknowns touched.
    globals: Vec<usize>,
    /// `T[local][g]` (row-major, `n_local × globals.len()`).
    weights: Vec<f64>,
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
        let mut weights = vec![0.0; locals.len() * ng];
        for (l, comb) in locals.iter().enumerate() {
            for &(d, w) in comb.iter() {
                let g = globals.binary_search(&d).unwrap_or(0);
                weights[l * ng + g] += w;
            }
        }
        let direct = locals
            .iter()
            .map(|c| match c.as_slice() {
                [] => Some(None),
                [(d, w)] if *w == 1.0 => Some(globals.binary_search(d).ok()),
                _ => None,
            })
            .collect::<Option<Vec<Option<usize>>>>();
        let mut terms = Vec::new();
        let mut term_ptr = vec![0];
        for l in 0..locals.len() {
            terms.extend(
                weights[l * ng..(l + 1) * ng]
                    .iter()
                    .enumerate()
                    .filter(|(_, w)| **w != 0.0)
                    .map(|(g, w)| (g, *w)),
            );
            term_ptr.push(terms.len());
        }
        Self {
            globals,
            weights,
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

    /// Local values `x_l = Σ_g T[l][g] u[g]`.
    pub(crate) fn gather(&self, u: &[f64], out: &mut [f64]) {
        let ng = self.globals.len();
        if let Some(direct) = &self.direct {
            for (o, g) in out.iter_mut().zip(direct) {
                *o = g.map_or(0.0, |g| u[self.globals[g]]);
            }
            return;
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = (0..ng).map(|g| self.weights[l * ng + g] * u[self.globals[g]]).sum();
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
        let terms = |l: usize| &self.terms[self.term_ptr[l]..self.term_ptr[l + 1]];
        r_out.iter_mut().for_each(|v| *v = 0.0);
        for (l, rl) in r.iter().enumerate() {
            for &(g, w) in terms(l) {
                r_out[g] += w * rl;
            }
        }
        let Some(k) = k else { return };
        k_out.iter_mut().for_each(|v| *v = 0.0);
        for l in 0..nl {
            for &(gi, wi) in terms(l) {
                let row = &mut k_out[gi * ng..(gi + 1) * ng];
                for q in 0..nl {
                    let kw = wi * k[l * nl + q];
                    for &(gj, wj) in terms(q) {
                        row[gj] += kw * wj;
                    }
                }
            }
        }
    }

    /// `R += Tᵀ r`, `K += Tᵀ k T` (k is `nl × nl`, row-major).
    pub(crate) fn add(&self, r: &[f64], k: Option<&[f64]>, residual: &mut [f64], matrix: Option<&mut CscMatrix>) {
        let ng = self.globals.len();
        let nl = r.len();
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
        for g in 0..ng {
            residual[self.globals[g]] += (0..nl).map(|l| self.weights[l * ng + g] * r[l]).sum::<f64>();
        }
        if let (Some(k), Some(m)) = (k, matrix) {
            // kt = k T (nl × ng), then Tᵀ kt.
            let mut kt = [0.0; 8 * 16];
            for l in 0..nl {
                for g in 0..ng {
                    kt[l * ng + g] = (0..nl).map(|q| k[l * nl + q] * self.weights[q * ng + g]).sum();
                }
            }
            for gi in 0..ng {
                for gj in 0..ng {
                    let v: f64 = (0..nl).map(|l| self.weights[l * ng + gi] * kt[l * ng + gj]).sum();
                    m.values[self.positions[gi * ng + gj]] += v;
                }
            }
        }
    }
}
