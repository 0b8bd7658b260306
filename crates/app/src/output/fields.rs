//! ParaView output of a run: `DIR/vtk/cell_NNNN.vtu` (the deformed cell) and
//! `DIR/vtk/surface_NNNN.vtu` (the rigid surface over the period) at the end of the
//! indentation, every `output.vtk_every` sliding steps and at the last step, listed with
//! their times in `DIR/run.pvd` (ParaView opens it and plays the slide).
//!
//! The cell is one period wide; the nodes on its periodic seam are written twice (once on
//! each side) so that it closes, and hanging nodes carry their constrained displacements.
//! Points are at the current (deformed) positions, µm; `displacement_um` warps them back.
//!
//! Fields. Points: `displacement_um`; `contact_pressure_mpa`, `gap_um` and the nodal
//! `contact_force_um_mpa` (N/m, the surface's force on the rubber) on the contact face (0
//! elsewhere, and on a seam node's second copy, so that the forces sum to the total),
//! `on_face` (1 on it). Cells: `cauchy_stress_mpa` (xx, yy, zz, xy, yz, xz),
//! `pressure_mpa` (−tr σ/3), `von_mises_mpa`, and `dissipation_mj_m3`: the viscous
//! dissipation per reference volume (MPa = MJ/m³) over the last whole period of steady
//! sliding (before the first period ends, what the period being slid has dissipated so far;
//! 0 at the end of the indentation; in the steady-state procedure, one period of the steady
//! state). The
//! per-period record ([`FieldBins`]) is kept in the checkpoint, so a resumed run writes the
//! same fields as the uninterrupted one.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fe_core::model::CellModel;
use fe_core::{CellState, SlidingSample};
use postproc::vtk::{pvd, PvdEntry, UnstructuredGrid, VtkField, VTK_POLY_LINE, VTK_QUAD};

use super::write_atomic;
use crate::error::AppError;

/// Subdirectory of the run directory that holds the `.vtu` files.
pub const VTK_DIR: &str = "vtk";
/// The time collection.
pub const PVD_FILE: &str = "run.pvd";

/// The `.vtu` grid of the cell in the committed configuration of `state`, with
/// `dissipation` (per element, µm²·MPa per unit depth) spread over each element's reference
/// area.
pub fn cell_grid(model: &CellModel, state: &CellState, dissipation: &[f64]) -> Result<UnstructuredGrid, AppError> {
    let mesh = &model.mesh;
    let u = model.nodal_displacements(&state.u);
    let mut points: Vec<usize> = (0..mesh.nodes.len()).collect();
    let mut reference: Vec<[f64; 2]> = mesh.nodes.clone();
    let mut seam: HashMap<usize, usize> = HashMap::new();
    let tol = 1e-9 * mesh.width;
    let cells = mesh
        .elements
        .iter()
        .map(|el| {
            let ids = el
                .nodes
                .iter()
                .zip(&el.coords)
                .map(|(&n, x)| {
                    if (x[0] - mesh.nodes[n][0]).abs() <= tol {
                        n
                    } else {
                        *seam.entry(n).or_insert_with(|| {
                            points.push(n);
                            reference.push(*x);
                            points.len() - 1
                        })
                    }
                })
                .collect();
            (ids, VTK_QUAD)
        })
        .collect();
    let stresses = model.element_stresses(state)?;
    let nodes = model.contact_nodes(state);
    let mut face = vec![None; mesh.nodes.len()];
    for (i, &n) in mesh.bottom.iter().enumerate() {
        face[n] = nodes.get(i).map(|c| (c.pressure, c.gap, c.force));
    }
    let point_field = |f: &dyn Fn(usize) -> f64| points.iter().map(|&n| f(n)).collect::<Vec<f64>>();
    let areas: Vec<f64> = mesh.elements.iter().map(|e| quad_area(&e.coords)).collect();
    Ok(UnstructuredGrid {
        points: points
            .iter()
            .zip(&reference)
            .map(|(&n, x)| [x[0] + u[n][0], x[1] + u[n][1], 0.0])
            .collect(),
        cells,
        point_data: vec![
            VtkField::planar_vector("displacement_um", points.iter().map(|&n| u[n])),
            VtkField::scalar("contact_pressure_mpa", point_field(&|n| face[n].map_or(0.0, |f| f.0))),
            VtkField::scalar("gap_um", point_field(&|n| face[n].map_or(0.0, |f| f.1))),
            VtkField::planar_vector(
                "contact_force_um_mpa",
                points.iter().enumerate().map(|(i, &n)| match face[n] {
                    Some(f) if i < mesh.nodes.len() => f.2,
                    _ => [0.0; 2],
                }),
            ),
            VtkField::scalar("on_face", point_field(&|n| f64::from(u8::from(face[n].is_some())))),
        ],
        cell_data: vec![
            VtkField {
                name: "cauchy_stress_mpa".into(),
                components: 6,
                values: stresses
                    .iter()
                    .flat_map(|s| [s.cauchy[0], s.cauchy[1], s.cauchy[3], s.cauchy[2], 0.0, 0.0])
                    .collect(),
            },
            VtkField::scalar("pressure_mpa", stresses.iter().map(|s| s.pressure).collect()),
            VtkField::scalar("von_mises_mpa", stresses.iter().map(|s| s.von_mises).collect()),
            VtkField::scalar(
                "dissipation_mj_m3",
                dissipation.iter().zip(&areas).map(|(d, a)| d / a).collect(),
            ),
        ],
    })
}

/// Shoelace area of a quad, µm².
fn quad_area(x: &[[f64; 2]; 4]) -> f64 {
    0.5 * (0..4)
        .map(|a| x[a][0] * x[(a + 1) % 4][1] - x[(a + 1) % 4][0] * x[a][1])
        .sum::<f64>()
}

/// The rigid surface `y = s(x − shift) − lift` over the cell's period, as one polyline of
/// `n` segments, with its height as a point field.
pub fn surface_grid(model: &CellModel, state: &CellState, n: usize) -> UnstructuredGrid {
    let mesh = &model.mesh;
    let x0 = mesh.nodes.iter().map(|x| x[0]).fold(f64::INFINITY, f64::min);
    let placement = model.placement(state.shift);
    let points: Vec<[f64; 3]> = (0..=n)
        .map(|i| {
            let x = x0 + mesh.width * i as f64 / n as f64;
            [x, model.surface.height(x - placement.shift) - placement.lift, 0.0]
        })
        .collect();
    UnstructuredGrid {
        point_data: vec![VtkField::scalar("height_um", points.iter().map(|p| p[1]).collect())],
        cells: vec![((0..=n).collect(), VTK_POLY_LINE)],
        points,
        cell_data: Vec::new(),
    }
}

/// The per-period dissipation record of a field series, kept in a checkpoint so that a
/// resumed run's dissipation field is the uninterrupted run's.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FieldBins {
    /// The period being slid (−1: the acceleration) and its per-element dissipation so far.
    pub current: (i64, Vec<f64>),
    /// The last whole period's.
    pub complete: Option<Vec<f64>>,
    /// Snapshots written when the checkpoint was taken (a resumed run drops later ones, which
    /// it writes again).
    pub snapshots: usize,
}

/// The `.vtu` series of one run and its per-period dissipation record.
pub struct FieldSeries {
    dir: PathBuf,
    every: usize,
    period_um: f64,
    /// Slide distance at which the steady periods start (the end of the acceleration), µm.
    steady_from_um: f64,
    entries: Vec<PvdEntry>,
    written: usize,
    steps: usize,
    last_slide_um: f64,
    /// The period that is being slid (−1: the acceleration) and its dissipation so far.
    bin: (i64, Vec<f64>),
    /// The last whole period's dissipation.
    complete: Option<Vec<f64>>,
    last_written_step: Option<usize>,
}

impl FieldSeries {
    /// A series in `dir` with a snapshot every `every` sliding steps (0: only the end of the
    /// indentation and the last step), for periods of `period_um` counted from
    /// `steady_from_um` of slide. Keeps the entries of an earlier `run.pvd` in `dir` when
    /// `resumed` (its `.vtu` files stay; [`FieldSeries::resume_at`] restores the record).
    pub fn new(dir: &Path, every: usize, period_um: f64, steady_from_um: f64, resumed: bool) -> Self {
        let entries = if resumed {
            read_pvd(&dir.join(PVD_FILE))
        } else {
            Vec::new()
        };
        let written = entries.iter().filter(|e| e.part == 0).count();
        Self {
            dir: dir.to_path_buf(),
            every,
            period_um,
            steady_from_um,
            entries,
            written,
            steps: 0,
            last_slide_um: 0.0,
            bin: (-1, Vec::new()),
            complete: None,
            last_written_step: None,
        }
    }

    /// Writes a snapshot of `state` at `time_s` with element dissipation `dissipation`.
    pub fn snapshot(
        &mut self,
        model: &CellModel,
        state: &CellState,
        time_s: f64,
        dissipation: &[f64],
    ) -> Result<(), AppError> {
        let vtk = self.dir.join(VTK_DIR);
        std::fs::create_dir_all(&vtk).map_err(|source| AppError::Io {
            path: vtk.clone(),
            source,
        })?;
        let k = self.written;
        let zeros;
        let dissipation = if dissipation.len() == model.mesh.elements.len() {
            dissipation
        } else {
            zeros = vec![0.0; model.mesh.elements.len()];
            &zeros
        };
        let mut listed = Vec::with_capacity(2);
        for (part, name, grid) in [
            (0, format!("cell_{k:04}.vtu"), cell_grid(model, state, dissipation)?),
            (1, format!("surface_{k:04}.vtu"), surface_grid(model, state, 1024)),
        ] {
            let (text, non_finite) = grid.to_vtu().map_err(|e| AppError::Failed(e.to_string()))?;
            if non_finite > 0 {
                tracing::warn!("{name}: {non_finite} non-finite field values written as 0");
            }
            write_atomic(&vtk.join(&name), &text)?;
            listed.push(PvdEntry {
                time_s,
                part,
                file: format!("{VTK_DIR}/{name}"),
            });
        }
        // Listed only once both files are there.
        self.entries.extend(listed);
        self.written += 1;
        write_atomic(&self.dir.join(PVD_FILE), &pvd(&self.entries))
    }

    /// Books an accepted sliding step: its element dissipation into its period, and a
    /// snapshot every `every` steps (a failure to write one only warns).
    pub fn accepted(&mut self, model: &CellModel, state: &CellState, sample: &SlidingSample) {
        self.steps += 1;
        let middle = 0.5 * (self.last_slide_um + sample.slide_um);
        self.last_slide_um = sample.slide_um;
        let period = if middle < self.steady_from_um {
            -1
        } else {
            ((middle - self.steady_from_um) / self.period_um).floor() as i64
        };
        if period != self.bin.0 {
            let finished = std::mem::take(&mut self.bin.1);
            if self.bin.0 >= 0 {
                self.complete = Some(finished);
            }
            self.bin.0 = period;
        }
        if let Some(d) = model.element_dissipation() {
            if self.bin.1.len() != d.len() {
                self.bin.1 = vec![0.0; d.len()];
            }
            self.bin.1.iter_mut().zip(d).for_each(|(b, x)| *b += x);
        }
        if self.every > 0 && self.steps.is_multiple_of(self.every) {
            let d = self.period_dissipation(sample.slide_um);
            if let Err(e) = self.snapshot(model, state, sample.time_s, &d) {
                tracing::warn!("could not write the field snapshot: {e}");
            }
            self.last_written_step = Some(self.steps);
        }
    }

    /// The dissipation of the last whole period at slide `slid_um`: the current period when it
    /// has just ended, else the last complete one (before any, what was booked so far).
    fn period_dissipation(&self, slid_um: f64) -> Vec<f64> {
        let end = self.steady_from_um + (self.bin.0 + 1) as f64 * self.period_um;
        if self.bin.0 >= 0 && slid_um >= end - 1e-6 * self.period_um {
            return self.bin.1.clone();
        }
        self.complete.clone().unwrap_or_else(|| self.bin.1.clone())
    }

    /// The snapshot of the last step (unless the series just wrote it).
    pub fn finish(&mut self, model: &CellModel, state: &CellState, time_s: f64) -> Result<(), AppError> {
        if self.steps > 0 && self.last_written_step == Some(self.steps) {
            return Ok(());
        }
        let d = self.period_dissipation(self.last_slide_um);
        self.snapshot(model, state, time_s, &d)
    }

    /// Restarts the step count at `steps` and the slide at `slid_um` with the dissipation
    /// record `bins` (a resumed slide).
    pub fn resume_at(&mut self, steps: usize, slid_um: f64, bins: Option<FieldBins>) {
        self.steps = steps;
        self.last_slide_um = slid_um;
        if let Some(b) = bins {
            self.bin = b.current;
            self.complete = b.complete;
            if b.snapshots < self.written {
                // Snapshots after the checkpoint: the resumed run writes them again.
                self.entries.truncate(2 * b.snapshots);
                for k in b.snapshots..self.written {
                    for part in ["cell", "surface"] {
                        let _ = std::fs::remove_file(self.dir.join(VTK_DIR).join(format!("{part}_{k:04}.vtu")));
                    }
                }
                self.written = b.snapshots;
                if let Err(e) = write_atomic(&self.dir.join(PVD_FILE), &pvd(&self.entries)) {
                    tracing::warn!("could not rewrite {PVD_FILE}: {e}");
                }
            }
        }
    }

    /// The dissipation record now (for a checkpoint).
    pub fn bins(&self) -> FieldBins {
        FieldBins {
            current: self.bin.clone(),
            complete: self.complete.clone(),
            snapshots: self.written,
        }
    }

    /// Number of snapshots written.
    pub fn snapshots(&self) -> usize {
        self.written
    }
}

/// Number of cell snapshots in `dir/vtk`.
pub fn count(dir: &Path) -> usize {
    std::fs::read_dir(dir.join(VTK_DIR)).map_or(0, |entries| {
        entries
            .flatten()
            .filter(|e| {
                let n = e.file_name().to_string_lossy().into_owned();
                n.starts_with("cell_") && n.ends_with(".vtu")
            })
            .count()
    })
}

/// Removes the `.vtu` files an earlier run wrote into `dir/vtk` (only the names this module
/// writes; the directory goes when it is left empty).
pub fn clear(dir: &Path) -> Result<(), AppError> {
    let vtk = dir.join(VTK_DIR);
    let Ok(entries) = std::fs::read_dir(&vtk) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if (name.starts_with("cell_") || name.starts_with("surface_")) && name.ends_with(".vtu") {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|source| AppError::Io { path, source })?;
        }
    }
    let _ = std::fs::remove_dir(&vtk);
    Ok(())
}

/// The entries of a `run.pvd` this module wrote (none if it is missing or not ours).
fn read_pvd(path: &Path) -> Vec<PvdEntry> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let attr = |line: &str, key: &str| -> Option<String> {
        let start = line.find(&format!("{key}=\""))? + key.len() + 2;
        let len = line[start..].find('"')?;
        Some(line[start..start + len].to_string())
    };
    text.lines()
        .filter(|l| l.trim_start().starts_with("<DataSet "))
        .filter_map(|l| {
            Some(PvdEntry {
                time_s: attr(l, "timestep")?.parse().ok()?,
                part: attr(l, "part")?.parse().ok()?,
                file: attr(l, "file")?,
            })
        })
        .collect()
}
