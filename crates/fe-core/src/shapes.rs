//! The elements' reference geometries, stored once per distinct shape.
//!
//! A graded cell mesh has a few dozen distinct element shapes (one per layer height and column
//! width) among thousands of elements, and the kernels are bound by the memory they read: with
//! one [`ElementGeometry`] per shape (424 bytes each) the geometry the element loop reads stays
//! in cache instead of streaming 1.6 MB a pass on the default scene. Shapes are told apart by
//! the exact bits of their corner coordinates relative to the first corner (a geometry is
//! translation-invariant: gradients, `det J0`, areas), so two elements share one only when
//! their relative corners are equal bit for bit; the shared geometry is then each element's
//! own to round-off (the relative corners are rounded differences).

use std::collections::HashMap;

use crate::element::ElementGeometry;
use crate::mesh::QuadElement;

/// Reference geometry of every element, one stored per distinct shape.
#[derive(Debug, Clone)]
pub struct ElementShapes {
    shapes: Vec<ElementGeometry>,
    shape_of: Vec<u32>,
}

/// Corner coordinates relative to the first corner, µm.
fn relative(coords: &[[f64; 2]; 4]) -> [[f64; 2]; 4] {
    std::array::from_fn(|a| [coords[a][0] - coords[0][0], coords[a][1] - coords[0][1]])
}

impl ElementShapes {
    /// The shapes of `elements`.
    pub fn new(elements: &[QuadElement]) -> Self {
        let mut index: HashMap<[[u64; 2]; 4], u32> = HashMap::new();
        let mut shapes = Vec::new();
        let shape_of = elements
            .iter()
            .map(|e| {
                let rel = relative(&e.coords);
                let key = rel.map(|c| c.map(f64::to_bits));
                *index.entry(key).or_insert_with(|| {
                    shapes.push(ElementGeometry::new(&rel));
                    (shapes.len() - 1) as u32
                })
            })
            .collect();
        Self { shapes, shape_of }
    }

    /// The geometry of element `e`.
    #[inline]
    pub fn of(&self, e: usize) -> &ElementGeometry {
        &self.shapes[self.shape_of[e] as usize]
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.shape_of.len()
    }

    /// Whether there are no elements.
    pub fn is_empty(&self) -> bool {
        self.shape_of.is_empty()
    }

    /// Number of distinct shapes.
    pub fn distinct(&self) -> usize {
        self.shapes.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{CellMesh, MeshSettings};

    /// A graded mesh has few shapes, and each element's shared geometry is its own: the same
    /// gradients and `det J0` as computed from its own corners, to round-off.
    #[test]
    fn shared_shapes_are_each_elements_own_geometry() {
        let mesh = CellMesh::build(&MeshSettings::new(100.0, 500.0, 0.25)).unwrap();
        let shapes = ElementShapes::new(&mesh.elements);
        assert_eq!(shapes.len(), mesh.elements.len());
        assert!(
            shapes.distinct() * 20 < mesh.elements.len(),
            "{} shapes of {} elements",
            shapes.distinct(),
            mesh.elements.len()
        );
        for (e, element) in mesh.elements.iter().enumerate() {
            let own = ElementGeometry::new(&element.coords);
            let shared = shapes.of(e);
            let scale = own.volume;
            assert!((shared.volume - own.volume).abs() <= 1e-12 * scale);
            for gp in 0..4 {
                assert!((shared.det[gp] - own.det[gp]).abs() <= 1e-12 * scale);
                for a in 0..4 {
                    for j in 0..2 {
                        let g = own.grad[gp][a][j];
                        assert!(
                            (shared.grad[gp][a][j] - g).abs() <= 1e-10 * (1.0 + g.abs()),
                            "element {e}"
                        );
                    }
                }
            }
        }
    }
}
