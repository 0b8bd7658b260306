//! Degrees of freedom: free unknowns, the shared top displacement, and hanging-node ties.
//!
//! Each nodal component maps to a linear combination of free unknowns (an empty combination
//! is a fixed zero). Top nodes have `u = 0` and share one vertical unknown (the "load zone
//! stays horizontal" of the reference study) or are clamped; hanging nodes interpolate
//! their two masters linearly along the edge.

use crate::error::FeError;
use crate::mesh::CellMesh;

/// Boundary condition on the top face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TopCondition {
    /// `u = 0`, one common vertical displacement carrying the total load.
    SharedVertical,
    /// `u = v = 0`.
    Clamped,
}

/// A nodal component as `Σ weight · unknown`.
pub type Combination = Vec<(usize, f64)>;

/// The map from nodal components to free unknowns.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Number of free unknowns.
    pub n_free: usize,
    /// Per node, the x and y components.
    pub node_dofs: Vec<[Combination; 2]>,
    /// The shared top vertical unknown, if any.
    pub top_vertical: Option<usize>,
}

impl DofMap {
    /// Numbers the unknowns of `mesh` under `top`.
    pub fn new(mesh: &CellMesh, top: TopCondition) -> Result<Self, FeError> {
        let n = mesh.nodes.len();
        let mut is_top = vec![false; n];
        mesh.top.iter().for_each(|&i| is_top[i] = true);
        let mut is_hanging = vec![false; n];
        mesh.hanging.iter().for_each(|h| is_hanging[h.node] = true);
        let mut node_dofs: Vec<[Combination; 2]> = vec![[Vec::new(), Vec::new()]; n];
        let mut next = 0;
        for i in 0..n {
            if !is_top[i] && !is_hanging[i] {
                node_dofs[i] = [vec![(next, 1.0)], vec![(next + 1, 1.0)]];
                next += 2;
            }
        }
        let top_vertical = match top {
            TopCondition::SharedVertical => {
                let t = next;
                next += 1;
                for &i in &mesh.top {
                    node_dofs[i][1] = vec![(t, 1.0)];
                }
                Some(t)
            }
            TopCondition::Clamped => None,
        };
        for h in &mesh.hanging {
            if h.masters.iter().any(|&m| is_hanging[m]) {
                return Err(FeError::Mesh(format!("hanging node {} has a hanging master", h.node)));
            }
            #[allow(clippy::needless_range_loop)] // c indexes two different nodes' components
            for c in 0..2 {
                let mut comb: Combination = Vec::new();
                for (&m, share) in h.masters.iter().zip([1.0 - h.weight, h.weight]) {
                    for &(d, w) in &node_dofs[m][c] {
                        match comb.iter_mut().find(|(e, _)| *e == d) {
                            Some(entry) => entry.1 += share * w,
                            None => comb.push((d, share * w)),
                        }
                    }
                }
                node_dofs[h.node][c] = comb;
            }
        }
        Ok(Self {
            n_free: next,
            node_dofs,
            top_vertical,
        })
    }

    /// The unknown that is component `c` of `node` by itself (weight 1), if any: not for a
    /// fixed component (no unknown) or a hanging node (a combination of its masters').
    #[inline]
    pub fn direct(&self, node: usize, c: usize) -> Option<usize> {
        match self.node_dofs[node][c].as_slice() {
            [(d, w)] if *w == 1.0 => Some(*d),
            _ => None,
        }
    }

    /// As [`DofMap::direct`], but not the top's shared vertical unknown: the unknown that
    /// belongs to this node alone.
    #[inline]
    pub fn own(&self, node: usize, c: usize) -> Option<usize> {
        self.direct(node, c).filter(|&d| Some(d) != self.top_vertical)
    }

    /// Displacement component `c` of `node` from the free unknowns `u`.
    #[inline]
    pub fn value(&self, node: usize, c: usize, u: &[f64]) -> f64 {
        self.node_dofs[node][c].iter().map(|&(d, w)| w * u[d]).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshSettings;

    #[test]
    fn dof_map_works() {
        let m = CellMesh::build(&MeshSettings::new(10.0, 20.0, 0.5)).unwrap();
        let d = DofMap::new(&m, TopCondition::SharedVertical).unwrap();
        let expected = 2 * (m.nodes.len() - m.top.len() - m.hanging.len()) + 1;
        assert_eq!(d.n_free, expected);
        // A uniform field u = (1, 2) on free dofs is reproduced on hanging nodes.
        let mut u = vec![0.0; d.n_free];
        for i in 0..m.nodes.len() {
            if let [a] = d.node_dofs[i][0].as_slice() {
                u[a.0] = 1.0;
            }
            if let [b] = d.node_dofs[i][1].as_slice() {
                u[b.0] = 2.0;
            }
        }
        for h in &m.hanging {
            assert!((d.value(h.node, 0, &u) - 1.0).abs() < 1e-14);
            assert!((d.value(h.node, 1, &u) - 2.0).abs() < 1e-14);
        }
        let top = m.top[0];
        assert_eq!(d.value(top, 0, &u), 0.0);
        assert_eq!(d.node_dofs[top][1], vec![(d.top_vertical.unwrap(), 1.0)]);
    }

    #[test]
    fn hanging_nodes_of_a_graded_mesh_interpolate_a_smooth_field_along_their_edge() {
        let mut s = MeshSettings::new(100.0, 50.0, 0.05);
        s.face = crate::face_spacing::FaceSpacing::Graded(crate::face_spacing::FaceGrading {
            zones: vec![[-1.0, 1.0]],
            coarse_size: 1.0,
            growth: 1.25,
        });
        let m = CellMesh::build(&s).unwrap();
        let d = DofMap::new(&m, TopCondition::Clamped).unwrap();
        // u₁ = sin(2πx/W) (periodic), set on the nodes that own their unknowns.
        let field = |x: f64| (std::f64::consts::TAU * x / 100.0).sin();
        let mut u = vec![0.0; d.n_free];
        for (i, p) in m.nodes.iter().enumerate() {
            if let Some(k) = d.own(i, 0) {
                u[k] = field(p[0]);
            }
        }
        let mut unequal = 0;
        for h in m.hanging.iter() {
            let [a, b] = h.masters;
            let linear = (1.0 - h.weight) * field(m.nodes[a][0]) + h.weight * field(m.nodes[b][0]);
            assert!((d.value(h.node, 0, &u) - linear).abs() < 1e-12);
            unequal += usize::from((h.weight - 0.5).abs() > 1e-3);
        }
        assert!(unequal > 0, "the graded mesh has hanging nodes off their edge's middle");
    }
}
