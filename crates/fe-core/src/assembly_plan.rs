//! The element loop's scatter in gather form.
//!
//! The element kernels run in parallel and write each element's local block into one
//! preallocated buffer: its 8 residual values and 8 × 8 tangent, and for an element with tied
//! unknowns (a hanging node, the shared top unknown in a combination) also `Tᵀ r` and
//! `Tᵀ k T` over the global unknowns it touches ([`crate::scatter::Scatter::transform`]).
//! Every residual entry and every matrix entry then sums the block values that land on it, in
//! parallel over the entries, each entry's contributions in element order (and within an
//! element in the order of the serial scatter). So the sums, and the results, do not depend on
//! the thread count, and there is no write conflict and no collected `Vec` of element outputs.

use rayon::prelude::*;

use crate::scatter::Scatter;
use crate::sparse::CscMatrix;

/// Marks a fixed local value (no global unknown).
const FIXED: u32 = u32::MAX;
/// Values of one element's local block: 8 residual values, then the 8 × 8 tangent (row-major).
pub(crate) const BLOCK: usize = 8 + 64;
/// Entries summed per parallel task.
const CHUNK: usize = 4096;

/// Where every element's block values go (built once per model).
#[derive(Debug, Clone)]
pub(crate) struct AssemblyPlan {
    /// Per element, the global unknown of each local value (`FIXED` for a fixed one); only
    /// meaningful for elements without tied unknowns.
    local_dofs: Vec<[u32; 8]>,
    /// Per element, whether it has tied unknowns.
    tied_flag: Vec<bool>,
    /// Elements with tied unknowns, ascending; their transformed blocks (`ng` residual values,
    /// then `ng × ng` tangent) follow the local blocks in this order.
    pub(crate) tied: Vec<usize>,
    /// Length of the buffer: the local blocks, then the tied blocks.
    buffer_len: usize,
    /// `residual_sources[residual_ptr[i]..residual_ptr[i + 1]]`: buffer positions summed into
    /// residual entry `i`.
    residual_ptr: Vec<usize>,
    residual_sources: Vec<u32>,
    /// The same for every value of the model's matrix pattern.
    value_ptr: Vec<usize>,
    value_sources: Vec<u32>,
}

/// Sorts `(target, source)` contributions by target, keeping their order within a target (a
/// counting sort), into the pointer and source arrays of `targets` entries.
fn group(targets: usize, contributions: &[(usize, u32)]) -> (Vec<usize>, Vec<u32>) {
    let mut ptr = vec![0usize; targets + 1];
    for &(t, _) in contributions {
        ptr[t + 1] += 1;
    }
    for i in 0..targets {
        ptr[i + 1] += ptr[i];
    }
    let mut next = ptr.clone();
    let mut sources = vec![0u32; contributions.len()];
    for &(t, s) in contributions {
        sources[next[t]] = s;
        next[t] += 1;
    }
    (ptr, sources)
}

impl AssemblyPlan {
    /// The plan for elements scattering through `scatters` into a system of `n` unknowns with
    /// the matrix pattern `pattern`.
    pub(crate) fn new(scatters: &[Scatter], n: usize, pattern: &CscMatrix) -> Self {
        let mut local_dofs = Vec::with_capacity(scatters.len());
        let mut tied_flag = Vec::with_capacity(scatters.len());
        let mut tied = Vec::new();
        let mut offset = scatters.len() * BLOCK;
        let mut residual = Vec::new();
        let mut values = Vec::new();
        let position = |r: usize, c: usize| {
            pattern
                .position(r, c)
                .expect("the model's pattern holds every pair of an element's unknowns")
        };
        for (e, sc) in scatters.iter().enumerate() {
            let base = e * BLOCK;
            if let Some(direct) = sc.direct_globals() {
                let mut dofs = [FIXED; 8];
                for (d, g) in dofs.iter_mut().zip(&direct) {
                    *d = g.map_or(FIXED, |g| g as u32);
                }
                local_dofs.push(dofs);
                tied_flag.push(false);
                for (l, gl) in direct.iter().enumerate() {
                    if let Some(gl) = gl {
                        residual.push((*gl, (base + l) as u32));
                    }
                }
                for (l, gl) in direct.iter().enumerate() {
                    let Some(gl) = gl else { continue };
                    for (q, gq) in direct.iter().enumerate() {
                        if let Some(gq) = gq {
                            values.push((position(*gl, *gq), (base + 8 + l * 8 + q) as u32));
                        }
                    }
                }
            } else {
                local_dofs.push([FIXED; 8]);
                tied_flag.push(true);
                let globals = sc.globals();
                let ng = globals.len();
                tied.push(e);
                for (g, &gg) in globals.iter().enumerate() {
                    residual.push((gg, (offset + g) as u32));
                }
                for (gi, &ri) in globals.iter().enumerate() {
                    for (gj, &cj) in globals.iter().enumerate() {
                        values.push((position(ri, cj), (offset + ng + gi * ng + gj) as u32));
                    }
                }
                offset += ng + ng * ng;
            }
        }
        assert!(offset < FIXED as usize, "assembly buffer exceeds u32 indexing");
        let (residual_ptr, residual_sources) = group(n, &residual);
        let (value_ptr, value_sources) = group(pattern.nnz(), &values);
        Self {
            local_dofs,
            tied_flag,
            tied,
            buffer_len: offset,
            residual_ptr,
            residual_sources,
            value_ptr,
            value_sources,
        }
    }

    /// Writes each tied element's `Tᵀ r` (and with `tangent` `Tᵀ k T`) from its local block in
    /// `buffer` into its transformed block there, in parallel.
    pub(crate) fn transform_tied(&self, scatters: &[Scatter], buffer: &mut [f64], tangent: bool) {
        let (blocks, mut rest) = buffer.split_at_mut(self.local_dofs.len() * BLOCK);
        let mut outputs = Vec::with_capacity(self.tied.len());
        for &e in &self.tied {
            let ng = scatters[e].globals().len();
            let (this, tail) = rest.split_at_mut(ng + ng * ng);
            outputs.push((e, this.split_at_mut(ng)));
            rest = tail;
        }
        let blocks: &[f64] = blocks;
        outputs.par_iter_mut().for_each(|(e, (r_out, k_out))| {
            let block = &blocks[*e * BLOCK..(*e + 1) * BLOCK];
            let k = tangent.then(|| &block[8..]);
            scatters[*e].transform(&block[..8], k, r_out, k_out);
        });
    }

    /// A buffer for the element blocks.
    pub(crate) fn buffer(&self) -> Vec<f64> {
        vec![0.0; self.buffer_len]
    }

    /// Local values of element `e` from the global unknowns `u`, when it has no tied unknowns.
    #[inline]
    pub(crate) fn gather_direct(&self, e: usize, u: &[f64]) -> Option<[f64; 8]> {
        if self.tied_flag[e] {
            return None;
        }
        let dofs = &self.local_dofs[e];
        Some(std::array::from_fn(|l| {
            if dofs[l] == FIXED {
                0.0
            } else {
                u[dofs[l] as usize]
            }
        }))
    }

    /// Adds to `residual` (and to the values of `matrix`, with the plan's pattern) the sums of
    /// the element blocks in `buffer` (onto zeroed targets: the serial scatter's bits).
    pub(crate) fn sum_into(&self, buffer: &[f64], residual: &mut [f64], matrix: Option<&mut CscMatrix>) {
        sum_entries(&self.residual_ptr, &self.residual_sources, buffer, residual);
        if let Some(m) = matrix {
            debug_assert_eq!(m.values.len() + 1, self.value_ptr.len(), "a matrix of another pattern");
            sum_entries(&self.value_ptr, &self.value_sources, buffer, &mut m.values);
        }
    }
}

/// `target[i] += Σ buffer[sources[ptr[i]..ptr[i + 1]]]`, summed in order, in parallel over `i`.
fn sum_entries(ptr: &[usize], sources: &[u32], buffer: &[f64], target: &mut [f64]) {
    target.par_chunks_mut(CHUNK).enumerate().for_each(|(c, chunk)| {
        let first = c * CHUNK;
        for (k, t) in chunk.iter_mut().enumerate() {
            let i = first + k;
            *t += sources[ptr[i]..ptr[i + 1]]
                .iter()
                .fold(0.0, |s, &j| s + buffer[j as usize]);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    type Locals = Vec<Vec<(usize, f64)>>;
    /// Residual and matrix values.
    type Sums = (Vec<f64>, Vec<f64>);

    /// The serial scatter's and the gather form's residual and matrix values for elements with
    /// the given local-to-global combinations (`n` unknowns), and the plan.
    fn both(elements: &[Locals], n: usize) -> (Sums, Sums, AssemblyPlan) {
        let mut scatters: Vec<Scatter> = elements
            .iter()
            .map(|l| Scatter::new(&l.iter().collect::<Vec<_>>()))
            .collect();
        let mut pairs: Vec<(usize, usize)> = scatters.iter().flat_map(|s| s.pairs()).collect();
        pairs.extend((0..n).map(|i| (i, i)));
        let pattern = CscMatrix::from_pattern(n, &pairs);
        scatters.iter_mut().for_each(|s| s.locate(&pattern));
        let plan = AssemblyPlan::new(&scatters, n, &pattern);
        // Values with many significant bits, so that another summation order shows.
        let value =
            |e: usize, i: usize| (((e * 131 + i * 17) % 23) as f64 / 7.0 - 1.3) * (1.0 + 0.1 * (i as f64).sqrt());
        let mut buffer = plan.buffer();
        let (mut serial_r, mut serial_k) = (vec![0.0; n], pattern.clone());
        for (e, sc) in scatters.iter().enumerate() {
            let r: Vec<f64> = (0..8).map(|i| value(e, i)).collect();
            let k: Vec<f64> = (0..64).map(|i| value(e, 8 + i)).collect();
            sc.add(&r, Some(&k), &mut serial_r, Some(&mut serial_k));
            buffer[e * BLOCK..e * BLOCK + 8].copy_from_slice(&r);
            buffer[e * BLOCK + 8..(e + 1) * BLOCK].copy_from_slice(&k);
        }
        plan.transform_tied(&scatters, &mut buffer, true);
        let (mut r, mut k) = (vec![0.0; n], pattern.clone());
        plan.sum_into(&buffer, &mut r, Some(&mut k));
        ((serial_r, serial_k.values), (r, k.values), plan)
    }

    /// One quad's locals from its four nodes' (u, v) unknowns (`None`: fixed).
    fn quad(nodes: [[Option<usize>; 2]; 4]) -> Locals {
        nodes
            .iter()
            .flat_map(|n| n.iter().map(|d| d.map_or_else(Vec::new, |d| vec![(d, 1.0)])))
            .collect()
    }

    /// Three quads in a strip sharing edges, with a fixed value and the shared top unknown
    /// twice in one element: the gather form sums in the serial scatter's order, bit for bit.
    #[test]
    fn the_gather_form_is_the_serial_scatter_bit_for_bit() {
        let node = |i: usize| [Some(2 * i), Some(2 * i + 1)];
        let top = |i: usize| [Some(2 * i), Some(16)];
        let elements = [
            quad([node(0), node(1), top(5), top(4)]),
            quad([node(1), node(2), top(6), top(5)]),
            quad([[None, Some(5)], node(3), top(7), top(6)]),
        ];
        let ((serial_r, serial_k), (r, k), plan) = both(&elements, 17);
        assert!(plan.tied.is_empty());
        assert_eq!(r, serial_r);
        assert_eq!(k, serial_k);
        assert!(k.iter().filter(|v| **v != 0.0).count() > 100);
        let u: Vec<f64> = (0..17).map(|i| i as f64).collect();
        assert_eq!(
            plan.gather_direct(2, &u),
            Some([0.0, 5.0, 6.0, 7.0, 14.0, 16.0, 12.0, 16.0])
        );
    }

    /// With a hanging node tied to two unknowns the tied element's transform sums in its own
    /// order: the same values to round-off.
    #[test]
    fn the_gather_form_of_a_tied_element_is_the_serial_scatter() {
        let c = |v: &[(usize, f64)]| v.to_vec();
        let direct = vec![
            c(&[(0, 1.0)]),
            c(&[(1, 1.0)]),
            c(&[(2, 1.0)]),
            c(&[(3, 1.0)]),
            c(&[(4, 1.0)]),
            c(&[]),
            c(&[(5, 1.0)]),
            c(&[(5, 1.0)]),
        ];
        let tied = vec![
            c(&[(2, 1.0)]),
            c(&[(3, 1.0)]),
            c(&[(6, 0.5), (2, 0.5)]),
            c(&[(7, 0.3), (3, 0.7)]),
            c(&[(6, 1.0)]),
            c(&[(7, 1.0)]),
            c(&[(4, 1.0)]),
            c(&[(5, 1.0)]),
        ];
        let ((serial_r, serial_k), (r, k), plan) = both(&[direct, tied], 8);
        assert_eq!(plan.tied.len(), 1);
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-14 * (1.0 + y.abs()));
        assert!(close(&r, &serial_r), "{r:?} against {serial_r:?}");
        assert!(close(&k, &serial_k));
        assert!(serial_k.iter().filter(|v| **v != 0.0).count() > 40);
        assert_eq!(plan.gather_direct(1, &[0.0; 8]), None);
    }
}
