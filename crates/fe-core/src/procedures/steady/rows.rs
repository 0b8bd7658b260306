//! The reference rows of integration points along which the rubber flows in the surface frame.
//!
//! Every layer of the graded cell mesh is a row of axis-aligned rectangles, so its Gauss points
//! lie on two lines `ξ₂ = const`; a row holds the points of one such line in increasing `ξ₁`
//! (wrapped into the period), with the intervals between neighbours (the last across the
//! periodic seam) and the strip thickness it represents.

use crate::element::gauss_point_positions;
use crate::error::FeError;
use crate::mesh::CellMesh;

/// One row: its integration points `(element, Gauss point)` downstream order, their `ξ₁`, the
/// distinct interval lengths and which one each interval has.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// `(element, gp)` of each point, in increasing `ξ₁`.
    pub points: Vec<(usize, usize)>,
    /// `ξ₁` of each point (µm), in `[−W/2, W/2)`.
    pub positions: Vec<f64>,
    /// `ξ₂` of the row, µm.
    pub depth: f64,
    /// Distinct interval lengths, µm.
    pub spacings: Vec<f64>,
    /// Per interval (point k to k + 1, the last across the seam), its entry in `spacings`.
    pub interval_kind: Vec<u16>,
    /// Thickness of the strip the row represents: its points' area weights over `W`, µm.
    pub thickness: f64,
}

/// Groups the Gauss points of `mesh` into rows; `area_weight(e, gp)` is the point's quadrature
/// weight (µm²).
pub fn gauss_rows(mesh: &CellMesh, area_weight: impl Fn(usize, usize) -> f64) -> Result<Vec<Row>, FeError> {
    let w = mesh.width;
    let tol = 1e-9 * mesh.height.max(w);
    let mut points: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(4 * mesh.elements.len());
    for (e, el) in mesh.elements.iter().enumerate() {
        for (gp, x) in gauss_point_positions(&el.coords).iter().enumerate() {
            let xi = (x[0] + 0.5 * w).rem_euclid(w) - 0.5 * w;
            points.push((x[1], xi, e, gp));
        }
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut rows = Vec::new();
    let mut start = 0;
    while start < points.len() {
        let depth = points[start].0;
        let end = start
            + points[start..]
                .iter()
                .take_while(|p| (p.0 - depth).abs() <= tol)
                .count();
        // Within a row the depths differ by round-off: order by ξ₁ alone.
        points[start..end].sort_by(|a, b| a.1.total_cmp(&b.1));
        rows.push(row(&points[start..end], depth, w, &area_weight)?);
        start = end;
    }
    Ok(rows)
}

fn row(
    points: &[(f64, f64, usize, usize)],
    depth: f64,
    w: f64,
    area_weight: &impl Fn(usize, usize) -> f64,
) -> Result<Row, FeError> {
    let n = points.len();
    if n < 2 {
        return Err(FeError::Invalid(format!(
            "the integration points at depth {depth:.4} µm do not form a row (the steady state needs a \
             mesh of rectangular layers)"
        )));
    }
    let positions: Vec<f64> = points.iter().map(|p| p.1).collect();
    let mut spacings: Vec<f64> = Vec::new();
    let mut interval_kind = Vec::with_capacity(n);
    for k in 0..n {
        let dx = if k + 1 < n {
            positions[k + 1] - positions[k]
        } else {
            positions[0] + w - positions[k]
        };
        if dx <= 1e-12 * w {
            return Err(FeError::Invalid(format!(
                "two integration points coincide at ξ₁ = {:.4} µm, depth {depth:.4} µm",
                positions[k]
            )));
        }
        let kind = match spacings.iter().position(|&s| (s - dx).abs() <= 1e-9 * dx) {
            Some(i) => i,
            None => {
                spacings.push(dx);
                spacings.len() - 1
            }
        };
        let kind = u16::try_from(kind)
            .map_err(|_| FeError::Invalid(format!("a row at depth {depth:.4} µm has over 65 535 spacings")))?;
        interval_kind.push(kind);
    }
    let thickness = points.iter().map(|p| area_weight(p.2, p.3)).sum::<f64>() / w;
    Ok(Row {
        points: points.iter().map(|p| (p.2, p.3)).collect(),
        positions,
        depth,
        spacings,
        interval_kind,
        thickness,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::ElementGeometry;
    use crate::mesh::MeshSettings;

    #[test]
    fn every_point_is_in_one_row_and_the_rows_tile_the_cell() {
        let mesh = CellMesh::build(&MeshSettings::new(10.0, 20.0, 0.5)).unwrap();
        let geometry: Vec<ElementGeometry> = mesh.elements.iter().map(|e| ElementGeometry::new(&e.coords)).collect();
        let rows = gauss_rows(&mesh, |e, gp| geometry[e].det[gp]).unwrap();
        let total: usize = rows.iter().map(|r| r.points.len()).sum();
        assert_eq!(total, 4 * mesh.elements.len());
        let height: f64 = rows.iter().map(|r| r.thickness).sum();
        assert!((height - 20.0).abs() < 1e-9, "{height}");
        for r in &rows {
            let span: f64 = r.interval_kind.iter().map(|&k| r.spacings[k as usize]).sum();
            assert!((span - 10.0).abs() < 1e-9);
            assert!(r.positions.windows(2).all(|p| p[1] > p[0]));
            assert!(r.spacings.len() <= 2, "a uniform layer has two Gauss spacings");
        }
    }
}
