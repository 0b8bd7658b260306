//! Steady-sliding predictor: once sliding is steady the cell's displacement field travels with
//! the surface, `u(X, t + Δt) = u(X − Δs, t)` for a surface displacement `Δs` (µm) in the
//! step (the surface profile is `y = s(x − shift)`, see [`crate::contact_geometry`]).
//!
//! Every horizontal row of mesh nodes is periodic with the cell and (in the graded mesh)
//! uniformly spaced, so the translated field is the row's trigonometric interpolant sampled at
//! `X − Δs`: exact for a shift by whole node spacings, spectrally accurate for the smooth field
//! at depth. (A linear interpolant's error in the coarse rows, amplified by the bulk modulus,
//! left residuals of the order of the load; a time extrapolation of the nodal values puts the
//! contact edges, which move by several elements per step, in the wrong place.)

use crate::dofs::DofMap;
use crate::mesh::CellMesh;

/// The node rows of a cell mesh, for translating nodal fields along x.
#[derive(Debug, Clone)]
pub struct RowTranslation {
    /// Node indices of each row (hanging nodes left out), in increasing reference x.
    rows: Vec<Vec<usize>>,
    /// Cell width (period), µm.
    width: f64,
}

impl RowTranslation {
    /// Groups the nodes of `mesh` (but its hanging nodes) into rows of equal reference y.
    pub fn new(mesh: &CellMesh) -> Self {
        let tolerance = 1e-9 * mesh.height.max(mesh.width);
        // Hanging nodes follow their masters, so a row is sampled at its other nodes only.
        let mut hanging = vec![false; mesh.nodes.len()];
        mesh.hanging.iter().for_each(|h| hanging[h.node] = true);
        let mut order: Vec<usize> = (0..mesh.nodes.len()).filter(|&n| !hanging[n]).collect();
        order.sort_by(|&a, &b| {
            let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
            pa[1].total_cmp(&pb[1]).then(pa[0].total_cmp(&pb[0]))
        });
        let mut rows: Vec<Vec<usize>> = Vec::new();
        let mut row_y = f64::NEG_INFINITY;
        for n in order {
            let y = mesh.nodes[n][1];
            if y - row_y > tolerance {
                rows.push(Vec::new());
                row_y = y;
            }
            if let Some(row) = rows.last_mut() {
                row.push(n);
            }
        }
        Self {
            rows,
            width: mesh.width,
        }
    }

    /// Writes into `out` the free unknowns `u` translated by `shift` µm (`out` starts as a copy
    /// of `u`: unknowns that are not one node's own component, such as the shared top
    /// displacement, keep their value). Rows of uniformly spaced nodes are shifted by their
    /// trigonometric interpolant (exact for whole-node shifts and band-limited fields), other
    /// rows by linear interpolation.
    pub fn translate(&self, mesh: &CellMesh, dofs: &DofMap, u: &[f64], shift: f64, out: &mut [f64]) {
        out.copy_from_slice(u);
        let mut values: Vec<[f64; 2]> = Vec::new();
        let mut xs: Vec<f64> = Vec::new();
        let mut kernel: Vec<f64> = Vec::new();
        for row in &self.rows {
            let n = row.len();
            if n < 2 {
                continue;
            }
            values.clear();
            xs.clear();
            for &node in row {
                xs.push(mesh.nodes[node][0]);
                values.push([dofs.value(node, 0, u), dofs.value(node, 1, u)]);
            }
            let spacing = self.width / n as f64;
            let uniform = xs.windows(2).all(|w| ((w[1] - w[0]) / spacing - 1.0).abs() < 1e-6);
            let sigma = shift / spacing;
            let whole = sigma.round();
            if uniform && (sigma - whole).abs() <= 1e-9 {
                // A shift by whole spacings: the kernel is a unit impulse (its other samples
                // are sin(πk) at round-off), so the values move by `whole` nodes, in O(n).
                let j = (whole as i64).rem_euclid(n as i64) as usize;
                for (m, &node) in row.iter().enumerate() {
                    assign(dofs, node, values[(m + n - j) % n], out);
                }
            } else if uniform {
                // v'[m] = Σ_j v[m − j] K(j − σ), σ = shift/spacing, K the periodic
                // (Dirichlet) interpolation kernel of n samples.
                kernel.clear();
                kernel.extend((0..n).map(|j| dirichlet(n, j as f64 - sigma)));
                for (m, &node) in row.iter().enumerate() {
                    let mut v = [0.0; 2];
                    for (j, k) in kernel.iter().enumerate() {
                        let src = &values[(m + n - j) % n];
                        v[0] += k * src[0];
                        v[1] += k * src[1];
                    }
                    assign(dofs, node, v, out);
                }
            } else {
                let x0 = xs[0];
                for &node in row {
                    // Sample point, wrapped into [x0, x0 + W).
                    let x = (mesh.nodes[node][0] - shift - x0).rem_euclid(self.width) + x0;
                    let k = xs.partition_point(|&xk| xk <= x).saturating_sub(1);
                    let (xa, va) = (xs[k], values[k]);
                    let (xb, vb) = if k + 1 < n {
                        (xs[k + 1], values[k + 1])
                    } else {
                        (x0 + self.width, values[0])
                    };
                    let t = if xb > xa { (x - xa) / (xb - xa) } else { 0.0 };
                    assign(dofs, node, std::array::from_fn(|c| va[c] + t * (vb[c] - va[c])), out);
                }
            }
        }
    }
}

/// Writes the nodal displacement `v` into the node's own unknowns (not into shared ones).
fn assign(dofs: &DofMap, node: usize, v: [f64; 2], out: &mut [f64]) {
    for (c, value) in v.into_iter().enumerate() {
        if let Some(d) = dofs.own(node, c) {
            out[d] = value;
        }
    }
}

/// The periodic interpolation kernel of `n` uniform samples at `tau` samples from a node:
/// `(1/n)[1 + 2 Σ_{k=1}^{⌈n/2⌉−1} cos(2πkτ/n) + cos(πτ) (n even)]`; 1 at τ = 0, 0 at the other
/// nodes. In closed form `sin(πτ) / (n sin(πτ/n))` for odd `n` and `sin(πτ) / (n tan(πτ/n))`
/// for even `n` (the periodic sinc); within 1e−6 of a multiple of `n`, where both vanish, the
/// sum itself ([`dirichlet_sum`]).
fn dirichlet(n: usize, tau: f64) -> f64 {
    let nf = n as f64;
    let x = std::f64::consts::PI * tau / nf;
    let s = x.sin();
    if s.abs() < 1e-6 {
        return dirichlet_sum(n, tau);
    }
    let denominator = if n.is_multiple_of(2) { nf * s / x.cos() } else { nf * s };
    (std::f64::consts::PI * tau).sin() / denominator
}

/// [`dirichlet`] as its sum of `⌈n/2⌉` cosines.
fn dirichlet_sum(n: usize, tau: f64) -> f64 {
    let nf = n as f64;
    let mut sum = 1.0;
    for k in 1..n.div_ceil(2) {
        sum += 2.0 * (std::f64::consts::TAU * k as f64 * tau / nf).cos();
    }
    if n.is_multiple_of(2) {
        sum += (std::f64::consts::PI * tau).cos();
    }
    sum / nf
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dofs::TopCondition;
    use crate::mesh::MeshSettings;

    /// The closed-form kernel equals its sum of cosines, odd and even `n`, at fractional
    /// shifts, at the nodes and next to a multiple of `n`.
    #[test]
    fn closed_form_kernel_is_the_sum() {
        for n in [2usize, 3, 7, 8, 64, 400, 401] {
            // Near a multiple of n: inside the sum's fallback (1e−9) and just outside it, where
            // the closed form is evaluated at a small sine (1e−4 of a sample: sin ≈ 3e−4/n).
            let nf = n as f64;
            for tau in [
                0.0,
                0.3,
                -0.3,
                1.0,
                2.5,
                -7.25,
                nf - 1e-9,
                nf + 0.37,
                3.0 * nf + 1e-7,
                nf + 1e-4,
                2.0 * nf - 1e-3,
            ] {
                let (a, b) = (dirichlet(n, tau), dirichlet_sum(n, tau));
                assert!((a - b).abs() < 1e-9, "n {n}, τ {tau}: {a} against {b}");
            }
        }
    }

    /// A band-limited periodic field is translated exactly by any shift (the trigonometric row
    /// interpolants; the hanging nodes follow their masters).
    #[test]
    fn translation_of_a_periodic_field() {
        let m = CellMesh::build(&MeshSettings::new(10.0, 20.0, 0.25)).unwrap();
        assert!(!m.hanging.is_empty());
        let d = DofMap::new(&m, TopCondition::SharedVertical).unwrap();
        let k = std::f64::consts::TAU / m.width;
        let field = |x: f64, y: f64, shift: f64| {
            let decay = (-k * y).exp();
            [decay * (k * (x - shift)).sin(), decay * (k * (x - shift)).cos()]
        };
        let mut u = vec![0.0; d.n_free];
        for (n, p) in m.nodes.iter().enumerate() {
            for (c, value) in field(p[0], p[1], 0.0).into_iter().enumerate() {
                if let [(i, 1.0)] = d.node_dofs[n][c].as_slice() {
                    u[*i] = value;
                }
            }
        }
        let t = RowTranslation::new(&m);
        let mut out = vec![0.0; d.n_free];
        for shift in [0.75, -1.3, 7.0] {
            t.translate(&m, &d, &u, shift, &mut out);
            let mut worst: f64 = 0.0;
            for (n, p) in m.nodes.iter().enumerate() {
                for (c, value) in field(p[0], p[1], shift).into_iter().enumerate() {
                    if let [(i, 1.0)] = d.node_dofs[n][c].as_slice() {
                        if Some(*i) == d.top_vertical {
                            continue; // shared, not translated
                        }
                        worst = worst.max((out[*i] - value).abs());
                    }
                }
            }
            assert!(worst < 1e-10, "shift {shift}: error {worst:e}");
        }
    }

    /// A shift by whole node spacings moves any field's face values by that many nodes,
    /// exactly (bit for bit), whatever the field.
    #[test]
    fn a_whole_spacing_shift_moves_the_face_values_exactly() {
        let m = CellMesh::build(&MeshSettings::new(10.0, 20.0, 0.25)).unwrap();
        let d = DofMap::new(&m, TopCondition::SharedVertical).unwrap();
        let u: Vec<f64> = (0..d.n_free).map(|i| ((i * 7919) % 113) as f64 / 17.0 - 3.0).collect();
        let t = RowTranslation::new(&m);
        let mut out = vec![0.0; d.n_free];
        let shift = 3.0 * 0.25;
        t.translate(&m, &d, &u, shift, &mut out);
        let face = &t.rows[0];
        let n = face.len();
        assert_eq!(n, 40);
        for (k, &node) in face.iter().enumerate() {
            let source = face[(k + n - 3) % n];
            for c in 0..2 {
                assert_eq!(d.value(node, c, &out), d.value(source, c, &u), "node {node}");
            }
        }
    }
}
