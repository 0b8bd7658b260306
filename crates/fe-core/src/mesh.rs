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
//!
//! The face columns are equal, or graded ([`crate::face_spacing`]): fine over the contact
//! patches, coarse between them. Every level (`layers_per_level` layers) then merges, left to
//! right, pairs of columns no wider than twice its finest one (a finest column always merges
//! with its right neighbour), so the fine zone coarsens into depth while the coarse columns
//! wait for it; layers are as thick as their finest column (the coarse columns at the face are
//! flat, aspect up to coarse/contact size), and the hanging node of an unequal pair sits where
//! it divides the coarse edge.

use crate::error::FeError;
use crate::face_spacing::{FaceColumns, FaceSpacing};

/// Most elements a cell may have: 2 · 10⁶ (the study's cells have 10³–10⁵; beyond this the
/// branch history of a 40-term rubber alone passes 10 GB).
pub const MAX_ELEMENTS: usize = 2_000_000;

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
    /// Equal face columns, or fine over given zones and coarse between them.
    pub face: FaceSpacing,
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
            face: FaceSpacing::Uniform,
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

/// A node on a coarse element edge: `u = (1 − t) u_a + t u_b` (`t = 1/2` on equal columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HangingNode {
    /// The constrained node.
    pub node: usize,
    /// The two edge end nodes.
    pub masters: [usize; 2],
    /// `t`: where the node divides the edge, the weight of `masters[1]`.
    pub weight: f64,
}

/// The periodic cell mesh.
#[derive(Debug, Clone)]
pub struct CellMesh {
    /// Node reference coordinates (µm), `x ∈ [x₀, x₀ + W)` with `x₀ = −W/2` on a uniform
    /// face (a graded one starts in the middle of a coarse gap, anywhere).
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
    /// Actual element size along the contact face (the finest column), µm.
    pub contact_size: f64,
    /// The widest face column, µm (the contact size on a uniform face).
    pub coarse_size: f64,
    /// Width of each face column, µm: column `j` runs from bottom node `j` to `j + 1`.
    pub face_widths: Vec<f64>,
    /// Number of element layers.
    pub layers: usize,
}

/// One layer of elements: its thickness and, per column, the face edge its left side stands
/// on (increasing; the last column closes on edge 0 one period on).
#[derive(Debug, Clone)]
struct Layer {
    thickness: f64,
    edges: Vec<usize>,
}

impl CellMesh {
    /// Builds the mesh, or says why the settings cannot give one.
    pub fn build(s: &MeshSettings) -> Result<Self, FeError> {
        validate(s)?;
        let face = face_columns(s)?;
        let x = face_edges(&face, s.width);
        let layers = plan_layers(s, &x)?;
        Ok(assemble_mesh(s, &layers, &face, &x))
    }

    /// Lengths of the contact face that each bottom node represents (µm), aligned with `bottom`:
    /// half of each neighbouring column.
    pub fn bottom_tributary_lengths(&self) -> Vec<f64> {
        let n = self.face_widths.len();
        (0..n)
            .map(|j| 0.5 * (self.face_widths[(j + n - 1) % n] + self.face_widths[j]))
            .collect()
    }

    /// Whether the face columns are all equal.
    pub fn is_uniform(&self) -> bool {
        self.coarse_size <= self.contact_size * (1.0 + 1e-9)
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
    let at_least_one = |v: f64| v.is_finite() && v >= 1.0;
    if s.layers_per_level == 0 || s.min_columns < 2 || !at_least_one(s.max_aspect) || !at_least_one(s.growth) {
        return Err(FeError::Mesh(format!(
            "layers_per_level ≥ 1, min_columns ≥ 2, and finite max_aspect ≥ 1 and growth ≥ 1 are required, got \
             {}, {}, {}, {}",
            s.layers_per_level, s.min_columns, s.max_aspect, s.growth
        )));
    }
    Ok(())
}

/// The face columns: equal ones ([`bottom_columns`]), or the grading's.
fn face_columns(s: &MeshSettings) -> Result<FaceColumns, FeError> {
    let uniform = || {
        let n = bottom_columns(s);
        FaceColumns {
            start: -0.5 * s.width,
            widths: vec![s.width / n as f64; n],
        }
    };
    match &s.face {
        FaceSpacing::Uniform => Ok(uniform()),
        FaceSpacing::Graded(g) => Ok(g.columns(s.width, s.contact_size)?.unwrap_or_else(uniform)),
    }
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

/// Reference `x` of the face column edges, unwrapped (`n + 1` of them, the last at
/// `start + W`).
fn face_edges(face: &FaceColumns, w: f64) -> Vec<f64> {
    let n = face.widths.len();
    let uniform = face.widths.iter().all(|&d| d == face.widths[0]);
    let mut edges = Vec::with_capacity(n + 1);
    let mut x = face.start;
    for j in 0..n {
        // Equal columns exactly at x₀ + W j/n (no running sum's round-off).
        edges.push(if uniform {
            face.start + w * j as f64 / n as f64
        } else {
            x
        });
        x += face.widths[j];
    }
    edges.push(face.start + w);
    edges
}

/// Widths of a layer's columns standing on `edges` of the face edges `x`.
fn column_widths<'a>(x: &'a [f64], edges: &'a [usize]) -> impl Iterator<Item = f64> + 'a {
    let n_face = x.len() - 1;
    (0..edges.len()).map(move |j| x[*edges.get(j + 1).unwrap_or(&n_face)] - x[edges[j]])
}

/// The next coarser row of columns, or `None`. From left to right a column merges with its
/// right neighbour when neither is wider than twice the row's finest column, or when it is
/// itself a finest column (so that none is left behind between wide ones); at least
/// `min_columns` remain. A row of equal columns halves only when their count is even, and
/// stays equal.
fn coarsened(x: &[f64], edges: &[usize], min_columns: usize) -> Option<Vec<usize>> {
    let widths: Vec<f64> = column_widths(x, edges).collect();
    let n = widths.len();
    let finest = widths.iter().copied().fold(f64::INFINITY, f64::min);
    let equal = widths.iter().all(|&d| (d - finest).abs() <= 1e-9 * finest);
    if equal && !n.is_multiple_of(2) {
        return None;
    }
    let limit = 2.0 * finest * (1.0 + 1e-9);
    let mut next = Vec::with_capacity(n);
    let narrow = |k: usize| widths[k] <= limit;
    let mut j = 0;
    let mut last_merged = false;
    while j < n {
        next.push(edges[j]);
        let finest_here = widths[j] <= finest * (1.0 + 1e-9);
        last_merged = j + 1 < n && ((narrow(j) && narrow(j + 1)) || finest_here);
        j += if last_merged { 2 } else { 1 };
    }
    // A narrow last column left alone before the seam joins its single left neighbour.
    if !last_merged && n >= 2 && narrow(n - 1) && next.len() >= 2 && next[next.len() - 2] == edges[n - 2] {
        next.pop();
    }
    (next.len() < n && next.len() >= min_columns).then_some(next)
}

fn plan_layers(s: &MeshSettings, x: &[f64]) -> Result<Vec<Layer>, FeError> {
    let finest = |edges: &[usize]| column_widths(x, edges).fold(f64::INFINITY, f64::min);
    let mut layers: Vec<Layer> = Vec::new();
    let mut edges: Vec<usize> = (0..x.len() - 1).collect();
    let mut in_level = 0;
    let mut elements = 0usize;
    let mut y = 0.0;
    let mut dx = finest(&edges);
    let mut thickness = dx;
    while y < s.height * (1.0 - 1e-12) {
        if in_level >= s.layers_per_level {
            if let Some(next) = coarsened(x, &edges, s.min_columns) {
                edges = next;
                in_level = 0;
                dx = finest(&edges);
            }
        }
        thickness = if coarsened(x, &edges, s.min_columns).is_some() {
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
        elements += edges.len();
        if elements > MAX_ELEMENTS {
            return Err(FeError::Mesh(format!(
                "the block would need more than {MAX_ELEMENTS} elements ({} layers down to {y:.4} of {} µm); \
                 use a coarser contact size, fewer layers per level, fewer columns at depth or a lower block",
                layers.len(),
                s.height
            )));
        }
        layers.push(Layer {
            thickness,
            edges: edges.clone(),
        });
        y += thickness;
        in_level += 1;
    }
    // Fit the top exactly at H: shrink the graded upper zone (or, without one, every layer).
    let excess = y - s.height;
    let upper: Vec<usize> = (0..layers.len())
        .filter(|&i| layers[i].thickness > finest(&layers[i].edges) * 1.000001)
        .collect();
    let zone: Vec<usize> = if upper.is_empty() {
        (0..layers.len()).collect()
    } else {
        upper
    };
    let zone_height: f64 = zone.iter().map(|&i| layers[i].thickness).sum();
    let scale = (zone_height - excess) / zone_height;
    zone.iter().for_each(|&i| layers[i].thickness *= scale);
    Ok(layers)
}

fn assemble_mesh(s: &MeshSettings, layers: &[Layer], face: &FaceColumns, x: &[f64]) -> CellMesh {
    let w = s.width;
    let n_face = x.len() - 1;
    let mut nodes = Vec::new();
    let mut elements = Vec::new();
    let mut hanging = Vec::new();
    // The row of nodes under the current layer: node id per face edge it stands on.
    let mut row_edges: Vec<usize> = (0..n_face).collect();
    let mut row: Vec<usize> = (0..n_face).collect();
    nodes.extend(x[..n_face].iter().map(|&xe| [xe, 0.0]));
    let bottom = row.clone();
    let mut y = 0.0;
    for layer in layers {
        let cols = layer.edges.len();
        // Position of each of the layer's edges in the row below.
        let mut below = Vec::with_capacity(cols + 1);
        let mut k = 0;
        for &e in &layer.edges {
            while row_edges[k] != e {
                k += 1;
            }
            below.push(k);
        }
        below.push(row_edges.len());
        let right_edge = |j: usize| *layer.edges.get(j + 1).unwrap_or(&n_face);
        let y_top = y + layer.thickness;
        let first = nodes.len();
        nodes.extend(layer.edges.iter().map(|&e| [x[e], y_top]));
        for j in 0..cols {
            let (xl, xr) = (x[layer.edges[j]], x[right_edge(j)]);
            let bl = row[below[j]];
            let br = row[below[j + 1] % row.len()];
            // A 2:1 transition: the row node between the element's bottom corners hangs.
            match below[j + 1] - below[j] {
                1 => {}
                2 => {
                    let m = below[j] + 1;
                    hanging.push(HangingNode {
                        node: row[m],
                        masters: [bl, br],
                        weight: (x[row_edges[m]] - xl) / (xr - xl),
                    });
                }
                _ => unreachable!("a layer merges at most two columns of the one below"),
            }
            elements.push(QuadElement {
                nodes: [bl, br, first + (j + 1) % cols, first + j],
                coords: [[xl, y], [xr, y], [xr, y_top], [xl, y_top]],
            });
        }
        row = (first..first + cols).collect();
        row_edges = layer.edges.clone();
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
        contact_size: face.widths.iter().copied().fold(f64::INFINITY, f64::min),
        coarse_size: face.widths.iter().copied().fold(0.0, f64::max),
        face_widths: face.widths.clone(),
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
            assert_eq!(h.weight, 0.5);
        }
        assert!(m.is_uniform());
        assert!(m.bottom_tributary_lengths().iter().all(|&l| (l - 0.25).abs() < 1e-12));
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

    fn graded(zones: Vec<[f64; 2]>, h: f64, coarse: f64) -> MeshSettings {
        let mut s = MeshSettings::new(100.0, 100.0, h);
        s.face = FaceSpacing::Graded(crate::face_spacing::FaceGrading {
            zones,
            coarse_size: coarse,
            growth: 1.25,
        });
        s
    }

    #[test]
    fn a_graded_face_is_fine_at_its_zones_and_coarsens_into_depth() {
        let zones = vec![[-0.6, 0.6], [30.0, 31.0]];
        let m = CellMesh::build(&graded(zones.clone(), 0.01, 0.7)).unwrap();
        let uniform = CellMesh::build(&MeshSettings::new(100.0, 100.0, 0.01)).unwrap();
        assert!((m.contact_size - 0.01).abs() < 1e-12 && m.coarse_size > 0.5);
        assert!(!m.is_uniform());
        // Areas add up to W·H, face lengths to W.
        let area: f64 = m
            .elements
            .iter()
            .map(|e| (e.coords[1][0] - e.coords[0][0]) * (e.coords[3][1] - e.coords[0][1]))
            .sum();
        assert!((area - 1e4).abs() < 1e-6, "area {area}");
        let face: f64 = m.bottom_tributary_lengths().iter().sum();
        assert!((face - 100.0).abs() < 1e-9);
        // The zones sit on fine columns.
        for (j, &n) in m.bottom.iter().enumerate() {
            let left = (m.nodes[n][0] + 50.0).rem_euclid(100.0) - 50.0;
            let right = left + m.face_widths[j];
            if zones.iter().any(|z| right.min(z[1]) - left.max(z[0]) > 1e-9) {
                assert!(
                    (m.face_widths[j] - 0.01).abs() < 1e-12,
                    "column {j} at {left} is {}",
                    m.face_widths[j]
                );
            }
        }
        // Columns coarsen into depth like the uniform mesh's: far fewer elements, and the
        // deepest rows as coarse as the uniform mesh's.
        assert!(
            m.elements.len() * 10 < uniform.elements.len(),
            "{} against {}",
            m.elements.len(),
            uniform.elements.len()
        );
        assert!(
            m.layers < uniform.layers + 10,
            "{} layers against {}",
            m.layers,
            uniform.layers
        );
        assert!(
            m.top.len() >= 16 && m.top.len() <= 2 * uniform.top.len(),
            "{} deep columns",
            m.top.len()
        );
        // A hanging node divides its coarse edge where it sits: a field linear in x is
        // reproduced.
        assert!(m.hanging.iter().any(|h| (h.weight - 0.5).abs() > 1e-3));
        for h in &m.hanging {
            let (a, b, n) = (m.nodes[h.masters[0]], m.nodes[h.masters[1]], m.nodes[h.node]);
            let bx = if b[0] < a[0] { b[0] + 100.0 } else { b[0] };
            let nx = if n[0] < a[0] { n[0] + 100.0 } else { n[0] };
            assert!(((1.0 - h.weight) * a[0] + h.weight * bx - nx).abs() < 1e-9);
        }
    }

    #[test]
    fn zones_covering_the_cell_give_the_uniform_mesh() {
        let wide = CellMesh::build(&graded(vec![[-50.0, 45.0]], 0.5, 2.0)).unwrap();
        let uniform = CellMesh::build(&MeshSettings::new(100.0, 100.0, 0.5)).unwrap();
        assert!(wide.is_uniform());
        assert_eq!(wide.nodes, uniform.nodes);
    }
}
