//! Graded, periodic quadrilateral mesh of one surface period of the rubber block.
//!
//! The block occupies `x ∈ [−W/2, W/2)`, `y ∈ [0, H]` in the reference configuration; the
//! contact face is `y = 0`. Near the contact the elements are square with the requested size;
//! every `layers_per_level` layers the element width doubles (2:1 transition with a hanging
//! node at the middle of each coarse element's bottom edge), so the element count grows like
//! `layers_per_level · (W/h)` instead of `(W/h)·(H/h)`. Once the columns can no longer be
//! halved, layer heights grow geometrically up to `max_aspect` times the element width, and
//! beyond one cell width from the contact (where only the uniform compression is left) up to a
//! quarter of their depth or four times that limit: a tall narrow cell (surface B:
//! 11 µm × 500 µm) then needs about 70 layers instead of 270.
//!
//! Periodicity is built into the topology: the last column of elements connects to the nodes
//! of the first column (paired lateral nodes have equal u and v by construction). Elements
//! keep their own (unwrapped) reference coordinates.

use crate::error::FeError;

/// Parameters of the cell mesh (µm).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSettings {
    /// Cell width = surface period, µm.
    pub width: f64,
    /// Block height, µm.
    pub height: f64,
    /// Requested element size along the contact face, µm.
    pub contact_size: f64,
    /// Layers of equal-size elements before the width doubles.
    pub layers_per_level: usize,
    /// Fewest element columns at depth.
    pub min_columns: usize,
    /// Largest element aspect ratio in the graded upper zone.
    pub max_aspect: f64,
    /// Geometric growth of layer heights in the upper zone.
    pub growth: f64,
}

impl MeshSettings {
    /// The defaults for a cell of `width` × `height` with contact element size `contact_size`.
    pub fn new(width: f64, height: f64, contact_size: f64) -> Self {
        Self {
            width,
            height,
            contact_size,
            layers_per_level: 4,
            min_columns: 16,
            max_aspect: 4.0,
            growth: 1.1,
        }
    }
}

/// A bilinear quadrilateral: node indices and reference coordinates, counter-clockwise
/// (bottom-left, bottom-right, top-right, top-left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadElement {
    /// Global node indices.
    pub nodes: [usize; 4],
    /// Reference coordinates (µm), unwrapped across the periodic seam.
    pub coords: [[f64; 2]; 4],
}

/// A node in the middle of a coarse element edge: `u = (u_a + u_b)/2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HangingNode {
    /// The constrained node.
    pub node: usize,
    /// The two edge end nodes.
    pub masters: [usize; 2],
}

/// The periodic cell mesh.
#[derive(Debug, Clone)]
pub struct CellMesh {
    /// Node reference coordinates (µm), `x ∈ [−W/2, W/2)`.
    pub nodes: Vec<[f64; 2]>,
    /// Elements.
    pub elements: Vec<QuadElement>,
    /// Hanging-node constraints.
    pub hanging: Vec<HangingNode>,
    /// Contact-face nodes (`y = 0`), in increasing x.
    pub bottom: Vec<usize>,
    /// Top-face nodes (`y = H`).
    pub top: Vec<usize>,
    /// Cell width, µm.
    pub width: f64,
    /// Block height, µm.
    pub height: f64,
    /// Actual element size along the contact face, µm.
    pub contact_size: f64,
    /// Number of element layers.
    pub layers: usize,
}

/// One layer of elements: its thickness and column count.
#[derive(Debug, Clone, Copy)]
struct Layer {
    thickness: f64,
    columns: usize,
}

impl CellMesh {
    /// Builds the mesh, or says why the settings cannot give one.
    pub fn build(s: &MeshSettings) -> Result<Self, FeError> {
        validate(s)?;
        let bottom_columns = bottom_columns(s);
        let layers = plan_layers(s, bottom_columns);
        Ok(assemble_mesh(s, &layers))
    }

    /// Lengths of the contact face that each bottom node represents (µm), aligned with `bottom`.
    pub fn bottom_tributary_lengths(&self) -> Vec<f64> {
        vec![self.contact_size; self.bottom.len()]
    }

    /// Largest aspect ratio of any element.
    pub fn max_aspect_ratio(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| {
                let dx = e.coords[1][0] - e.coords[0][0];
                let dy = e.coords[3][1] - e.coords[0][1];
                (dx / dy).max(dy / dx)
            })
            .fold(0.0, f64::max)
    }
}

fn validate(s: &MeshSettings) -> Result<(), FeError> {
    let positive = [
        ("width", s.width),
        ("height", s.height),
        ("contact_size", s.contact_size),
    ];
    for (name, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(FeError::Mesh(format!(
                "{name} must be a positive length in µm, got {v}"
            )));
        }
    }
    if s.contact_size > s.width / 4.0 {
        return Err(FeError::Mesh(format!(
            "contact element size {} µm is larger than a quarter of the cell width {} µm",
            s.contact_size, s.width
        )));
    }
    if s.width / s.contact_size > 1e5 {
        return Err(FeError::Mesh(format!(
            "contact element size {} µm gives more than 10^5 columns over {} µm; use a coarser mesh",
            s.contact_size, s.width
        )));
    }
    if s.layers_per_level == 0 || s.min_columns < 2 || s.max_aspect < 1.0 || s.growth < 1.0 {
        return Err(FeError::Mesh(
            "layers_per_level ≥ 1, min_columns ≥ 2, max_aspect ≥ 1 and growth ≥ 1 are required".into(),
        ));
    }
    Ok(())
}

/// Column count at the contact face: at least `W/h`, rounded up (≤ 5 % finer) to a multiple of
/// the largest power of two that still leaves `min_columns` columns after halving.
fn bottom_columns(s: &MeshSettings) -> usize {
    let exact = s.width / s.contact_size;
    let mut best = exact.ceil().max(1.0) as usize;
    for q in (1..20).rev() {
        let block = 1usize << q;
        let n = ((exact / block as f64).ceil() as usize) * block;
        if n / block >= s.min_columns && (n as f64) <= 1.05 * exact.max(1.0) {
            best = n;
            break;
        }
    }
    best
}

fn plan_layers(s: &MeshSettings, bottom_columns: usize) -> Vec<Layer> {
    let mut layers = Vec::new();
    let mut columns = bottom_columns;
    let mut in_level = 0;
    let mut y = 0.0;
    let mut thickness = s.width / columns as f64;
    let can_halve = |c: usize| c.is_multiple_of(2) && c / 2 >= s.min_columns;
    while y < s.height * (1.0 - 1e-12) {
        if in_level >= s.layers_per_level && can_halve(columns) {
            columns /= 2;
            in_level = 0;
        }
        let dx = s.width / columns as f64;
        thickness = if can_halve(columns) {
            dx
        } else {
            // Within one cell width of the contact the periodic part of the field lives (it
            // decays like e^{−2πy/W}): keep the aspect ratio. Deeper the state is a uniform
            // compression, and layers may grow to a quarter of their depth, at most four times
            // the aspect limit.
            let cap = if y >= s.width {
                (s.max_aspect * dx).max((0.25 * y).min(4.0 * s.max_aspect * dx))
            } else {
                s.max_aspect * dx
            };
            (thickness * s.growth).clamp(dx, cap)
        };
        layers.push(Layer { thickness, columns });
        y += thickness;
        in_level += 1;
    }
    // Fit the top exactly at H: shrink the graded upper zone (or, without one, every layer).
    let excess = y - s.height;
    let dx_of = |l: &Layer| s.width / l.columns as f64;
    let upper: Vec<usize> = (0..layers.len())
        .filter(|&i| layers[i].thickness > dx_of(&layers[i]) * 1.000001)
        .collect();
    let zone: Vec<usize> = if upper.is_empty() {
        (0..layers.len()).collect()
    } else {
        upper
    };
    let zone_height: f64 = zone.iter().map(|&i| layers[i].thickness).sum();
    let scale = (zone_height - excess) / zone_height;
    zone.iter().for_each(|&i| layers[i].thickness *= scale);
    layers
}

fn assemble_mesh(s: &MeshSettings, layers: &[Layer]) -> CellMesh {
    let w = s.width;
    let x0 = -0.5 * w;
    let mut nodes = Vec::new();
    let mut elements = Vec::new();
    let mut hanging = Vec::new();
    // Row 0: the contact face.
    let mut row_columns = layers[0].columns;
    let mut row: Vec<usize> = (0..row_columns).collect();
    nodes.extend((0..row_columns).map(|j| [x0 + w * j as f64 / row_columns as f64, 0.0]));
    let bottom = row.clone();
    let mut y = 0.0;
    for layer in layers {
        let cols = layer.columns;
        // A 2:1 transition: the odd nodes of the current row hang on the coarse elements above.
        let stride = row_columns / cols;
        debug_assert!(stride == 1 || stride == 2);
        if stride == 2 {
            for j in 0..cols {
                let m0 = row[2 * j];
                let m1 = row[(2 * j + 2) % row_columns];
                hanging.push(HangingNode {
                    node: row[2 * j + 1],
                    masters: [m0, m1],
                });
            }
        }
        let y_top = y + layer.thickness;
        let first = nodes.len();
        nodes.extend((0..cols).map(|j| [x0 + w * j as f64 / cols as f64, y_top]));
        let next: Vec<usize> = (first..first + cols).collect();
        let dx = w / cols as f64;
        for j in 0..cols {
            let xl = x0 + dx * j as f64;
            let xr = xl + dx;
            let bl = row[stride * j];
            let br = row[(stride * (j + 1)) % row_columns];
            let tr = next[(j + 1) % cols];
            let tl = next[j];
            elements.push(QuadElement {
                nodes: [bl, br, tr, tl],
                coords: [[xl, y], [xr, y], [xr, y_top], [xl, y_top]],
            });
        }
        row = next;
        row_columns = cols;
        y = y_top;
    }
    CellMesh {
        nodes,
        elements,
        hanging,
        bottom,
        top: row,
        width: w,
        height: s.height,
        contact_size: w / layers[0].columns as f64,
        layers: layers.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_mesh_works() {
        let m = CellMesh::build(&MeshSettings::new(100.0, 500.0, 0.25)).unwrap();
        assert_eq!(m.bottom.len(), 400);
        assert!((m.contact_size - 0.25).abs() < 1e-12);
        // Areas add up to W·H.
        let area: f64 = m
            .elements
            .iter()
            .map(|e| (e.coords[1][0] - e.coords[0][0]) * (e.coords[3][1] - e.coords[0][1]))
            .sum();
        assert!((area - 100.0 * 500.0).abs() < 1e-6, "area {area}");
        assert!(m.max_aspect_ratio() <= 16.0 + 1e-9);
        // Within one width of the contact the aspect ratio stays at its limit.
        for e in m.elements.iter().filter(|e| e.coords[3][1] <= 100.0) {
            let (w, h) = (e.coords[1][0] - e.coords[0][0], e.coords[3][1] - e.coords[0][1]);
            assert!(h / w <= 4.0 + 1e-9 && w / h <= 4.0 + 1e-9);
        }
        // A tall narrow cell (surface B) stays small.
        let b = CellMesh::build(&MeshSettings::new(11.11, 500.0, 0.25)).unwrap();
        assert!(b.layers < 90, "{} layers", b.layers);
        // Element count ~ layers_per_level · W/h · 2, far below (W/h)·(H/h) = 3.2e6.
        assert!(m.elements.len() < 6000, "{} elements", m.elements.len());
        let top_y = m.nodes[m.top[0]][1];
        assert!((top_y - 500.0).abs() < 1e-9);
        // Hanging nodes lie at the midpoint of their masters (up to the periodic seam).
        for h in &m.hanging {
            let (a, b, n) = (m.nodes[h.masters[0]], m.nodes[h.masters[1]], m.nodes[h.node]);
            let bx = if b[0] < a[0] { b[0] + 100.0 } else { b[0] };
            assert!((0.5 * (a[0] + bx) - n[0]).abs() < 1e-9 && (a[1] - n[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn element_count_grows_like_columns_not_area() {
        let n = |h: f64| {
            CellMesh::build(&MeshSettings::new(100.0, 500.0, h))
                .unwrap()
                .elements
                .len() as f64
        };
        let (coarse, fine) = (n(1.0), n(0.25));
        // Four times more columns: about four times more elements (not sixteen).
        assert!(fine / coarse < 5.0, "ratio {}", fine / coarse);
    }

    #[test]
    fn mesh_handles_errors() {
        assert!(CellMesh::build(&MeshSettings::new(100.0, 500.0, -1.0)).is_err());
        assert!(CellMesh::build(&MeshSettings::new(100.0, 0.0, 0.25)).is_err());
        assert!(CellMesh::build(&MeshSettings::new(1.0, 500.0, 0.5)).is_err());
    }
}
