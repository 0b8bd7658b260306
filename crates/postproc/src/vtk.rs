//! VTK XML files for ParaView: an unstructured grid (`.vtu`, ASCII, VTK file format 1.0)
//! and a time collection (`.pvd`) that plays a sequence of them.
//!
//! The writer checks the shape of every field against the grid before it writes a byte,
//! and writes non-finite values as 0 (VTK's ASCII reader does not read `NaN`), counting them.

use std::fmt::Write as _;

/// VTK cell type of a bilinear quadrilateral.
pub const VTK_QUAD: u8 = 9;
/// VTK cell type of a polyline.
pub const VTK_POLY_LINE: u8 = 4;

/// A named field with `components` values per point or cell.
#[derive(Debug, Clone, PartialEq)]
pub struct VtkField {
    /// Name shown in ParaView.
    pub name: String,
    /// Values per entry (1 scalar, 3 vector, 6 symmetric tensor xx yy zz xy yz xz).
    pub components: usize,
    /// `components × entries` values.
    pub values: Vec<f64>,
}

impl VtkField {
    /// A scalar field.
    pub fn scalar(name: &str, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values,
        }
    }

    /// A 3-vector field from in-plane vectors (z = 0).
    pub fn planar_vector(name: &str, values: impl IntoIterator<Item = [f64; 2]>) -> Self {
        Self {
            name: name.into(),
            components: 3,
            values: values.into_iter().flat_map(|[x, y]| [x, y, 0.0]).collect(),
        }
    }
}

/// An unstructured grid: points, cells (each a list of point indices with its VTK type) and
/// point and cell data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UnstructuredGrid {
    /// Point coordinates.
    pub points: Vec<[f64; 3]>,
    /// Cells: point indices and the VTK cell type.
    pub cells: Vec<(Vec<usize>, u8)>,
    /// Fields at the points.
    pub point_data: Vec<VtkField>,
    /// Fields on the cells.
    pub cell_data: Vec<VtkField>,
}

/// A grid that cannot be written.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum VtkError {
    /// A field's length does not match the grid.
    #[error("VTK field '{name}' has {len} values, expected {expected} ({entries} {on} × {components})")]
    FieldLength {
        /// Field name.
        name: String,
        /// Its number of values.
        len: usize,
        /// `entries × components`.
        expected: usize,
        /// Points or cells.
        entries: usize,
        /// "points" or "cells".
        on: &'static str,
        /// Components.
        components: usize,
    },
    /// A cell names a point that does not exist.
    #[error("VTK cell {cell} names point {point}, but the grid has {points} points")]
    CellPoint {
        /// The cell.
        cell: usize,
        /// The point index.
        point: usize,
        /// Number of points.
        points: usize,
    },
}

impl UnstructuredGrid {
    fn check(&self) -> Result<(), VtkError> {
        for (fields, entries, on) in [
            (&self.point_data, self.points.len(), "points"),
            (&self.cell_data, self.cells.len(), "cells"),
        ] {
            for f in fields {
                if f.values.len() != entries * f.components {
                    return Err(VtkError::FieldLength {
                        name: f.name.clone(),
                        len: f.values.len(),
                        expected: entries * f.components,
                        entries,
                        on,
                        components: f.components,
                    });
                }
            }
        }
        for (c, (ids, _)) in self.cells.iter().enumerate() {
            if let Some(&p) = ids.iter().find(|&&p| p >= self.points.len()) {
                return Err(VtkError::CellPoint {
                    cell: c,
                    point: p,
                    points: self.points.len(),
                });
            }
        }
        Ok(())
    }

    /// The `.vtu` text, and how many non-finite values were written as 0.
    pub fn to_vtu(&self) -> Result<(String, usize), VtkError> {
        self.check()?;
        let mut non_finite = 0;
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
        s.push_str("  <UnstructuredGrid>\n");
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            self.points.len(),
            self.cells.len()
        );
        s.push_str("      <Points>\n");
        data_array(
            &mut s,
            "Points",
            3,
            self.points.iter().flatten().copied(),
            &mut non_finite,
        );
        s.push_str("      </Points>\n");
        s.push_str("      <Cells>\n");
        let _ = writeln!(
            s,
            "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
        );
        integers(&mut s, self.cells.iter().flat_map(|(ids, _)| ids.iter().copied()));
        s.push_str("        </DataArray>\n");
        s.push_str("        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
        integers(
            &mut s,
            self.cells.iter().scan(0, |o, (ids, _)| {
                *o += ids.len();
                Some(*o)
            }),
        );
        s.push_str("        </DataArray>\n");
        s.push_str("        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
        integers(&mut s, self.cells.iter().map(|(_, t)| *t as usize));
        s.push_str("        </DataArray>\n");
        s.push_str("      </Cells>\n");
        for (tag, fields) in [("PointData", &self.point_data), ("CellData", &self.cell_data)] {
            let _ = writeln!(s, "      <{tag}>");
            for f in fields {
                data_array(&mut s, &f.name, f.components, f.values.iter().copied(), &mut non_finite);
            }
            let _ = writeln!(s, "      </{tag}>");
        }
        s.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
        Ok((s, non_finite))
    }
}

/// Escapes `&`, `<`, `>` and `"` for XML (and HTML) text or an attribute value: the one
/// escape the VTK files, the plots' fallbacks and the reports share.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn data_array(s: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>, bad: &mut usize) {
    let _ = writeln!(
        s,
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{components}\" format=\"ascii\">",
        escape(name)
    );
    let mut line = 0;
    s.push_str("          ");
    for v in values {
        let v = if v.is_finite() {
            v
        } else {
            *bad += 1;
            0.0
        };
        let _ = write!(s, "{v:.9e} ");
        line += 1;
        if line % (components.max(1) * 4) == 0 {
            s.push_str("\n          ");
        }
    }
    s.push_str("\n        </DataArray>\n");
}

fn integers(s: &mut String, values: impl Iterator<Item = usize>) {
    s.push_str("          ");
    for (i, v) in values.enumerate() {
        let _ = write!(s, "{v} ");
        if (i + 1) % 16 == 0 {
            s.push_str("\n          ");
        }
    }
    s.push('\n');
}

/// One dataset of a `.pvd` collection.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// Time, s.
    pub time_s: f64,
    /// Part index (several datasets at one time: the cell and the surface).
    pub part: usize,
    /// File name relative to the `.pvd`.
    pub file: String,
}

/// The `.pvd` text listing `entries` (ParaView opens it and plays the datasets in time order).
pub fn pvd(entries: &[PvdEntry]) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n");
    for e in entries {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{:.9e}\" part=\"{}\" file=\"{}\"/>",
            e.time_s,
            e.part,
            escape(&e.file)
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> UnstructuredGrid {
        UnstructuredGrid {
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            cells: vec![(vec![0, 1, 2, 3], VTK_QUAD)],
            point_data: vec![VtkField::scalar("p<x>", vec![1.0, 2.0, f64::NAN, 4.0])],
            cell_data: vec![VtkField::scalar("s", vec![5.0])],
        }
    }

    #[test]
    fn writes_counts_offsets_and_escaped_names() {
        let (text, bad) = square().to_vtu().unwrap();
        assert_eq!(bad, 1, "the NaN is written as 0 and counted");
        assert!(text.contains("NumberOfPoints=\"4\" NumberOfCells=\"1\""));
        assert!(text.contains("Name=\"p&lt;x&gt;\""));
        let offsets = text.split("Name=\"offsets\"").nth(1).unwrap();
        assert!(offsets.split_whitespace().nth(1) == Some("4"), "{offsets}");
    }

    #[test]
    fn refuses_a_field_of_the_wrong_length_and_a_missing_point() {
        let mut g = square();
        g.cell_data[0].values.push(1.0);
        assert!(matches!(g.to_vtu(), Err(VtkError::FieldLength { expected: 1, .. })));
        let mut g = square();
        g.cells[0].0[3] = 9;
        assert!(matches!(g.to_vtu(), Err(VtkError::CellPoint { point: 9, .. })));
    }

    #[test]
    fn pvd_lists_every_entry() {
        let text = pvd(&[
            PvdEntry {
                time_s: 0.2,
                part: 0,
                file: "cell_0000.vtu".into(),
            },
            PvdEntry {
                time_s: 0.2,
                part: 1,
                file: "surface_0000.vtu".into(),
            },
        ]);
        assert_eq!(text.matches("<DataSet ").count(), 2);
        assert!(text.contains("part=\"1\" file=\"surface_0000.vtu\""));
    }
}
