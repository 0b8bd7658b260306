//! `Simulation::new(scene)?.run()?`: mesh, model, indentation, what the run reports.

use std::time::Instant;

use fe_core::indentation::{indent, IndentationSettings};
use fe_core::mesh::CellMesh;
use fe_core::model::{CellModel, ContactNode};
use fe_core::newton::LineSearch;
use fe_core::LinearSolver;
use postproc::closed_form;
use postproc::contact_patch::summarize;
use serde::Serialize;
use surface::SurfaceSpec;

use crate::error::AppError;
use crate::scene::{LineSearchSpec, Scene};
use crate::wiring;

/// Time split of a run, s.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq)]
pub struct Timings {
    /// Mesh and model set-up (numbering, sparsity pattern).
    pub mesh_s: f64,
    /// Element and contact assembly.
    pub assembly_s: f64,
    /// Sparse factorisations.
    pub factorisation_s: f64,
    /// Triangular solves.
    pub solve_s: f64,
}

/// The small-strain half-plane reference for a single sine (Westergaard), with the
/// instantaneous plane-strain modulus of the material.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct WestergaardReference {
    /// Full-contact pressure p*, MPa.
    pub full_contact_pressure_mpa: f64,
    /// Contact fraction 2a/λ.
    pub contact_fraction: f64,
    /// Penetration depth A(1 − cos 2πa/λ), µm.
    pub penetration_um: f64,
    /// (FE − Westergaard)/Westergaard of the contact fraction.
    pub contact_fraction_deviation: f64,
}

/// What a run reports (`summary.json`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Penetration depth, µm (DESIGN.md §4).
    pub penetration_um: f64,
    /// Total normal contact force / period, MPa.
    pub mean_pressure_mpa: f64,
    /// Largest nodal contact pressure, MPa.
    pub max_pressure_mpa: f64,
    /// Number of contact patches.
    pub contact_patches: usize,
    /// Free unknowns.
    pub dofs: usize,
    /// Elements.
    pub elements: usize,
    /// Nodes.
    pub nodes: usize,
    /// Contact element size used, µm.
    pub contact_size_um: f64,
    /// Load increments.
    pub steps: usize,
    /// Newton iterations in all.
    pub newton_iterations: usize,
    /// Cut-backs.
    pub cutbacks: usize,
    /// Augmented-Lagrange loops.
    pub augmentations: usize,
    /// Largest remaining penetration of a node into the surface, µm (the contact error).
    pub max_penetration_um: f64,
    /// Vertical displacement of the top, µm.
    pub top_displacement_um: f64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// Time split.
    pub timings: Timings,
    /// The surface, material, contact law and solver used.
    pub model: ModelDescription,
    /// Small-strain closed form, for a single sine.
    pub westergaard: Option<WestergaardReference>,
}

/// One line for each adapter of the run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelDescription {
    /// Surface.
    pub surface: String,
    /// Material.
    pub material: String,
    /// Contact law.
    pub contact: String,
    /// Linear solver.
    pub solver: String,
}

/// The result of a run: the summary and the final contact face.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The summary.
    pub summary: RunSummary,
    /// The contact face at the end.
    pub contact_nodes: Vec<ContactNode>,
}

/// A scene made ready to run.
pub struct Simulation {
    scene: Scene,
    model: CellModel,
    solver: Box<dyn LinearSolver>,
    start: Instant,
    mesh_s: f64,
}

impl Simulation {
    /// Validates the scene, builds the mesh and the model.
    pub fn new(scene: Scene) -> Result<Self, AppError> {
        let start = Instant::now();
        let surface = scene.surface.build()?;
        wiring::validate(&scene, surface.as_ref())?;
        let mesh = CellMesh::build(&wiring::mesh_settings(&scene, surface.period()))?;
        let model = CellModel::new(wiring::cell_parts(&scene, mesh)?)?;
        let solver = wiring::solver(&scene);
        let mesh_s = start.elapsed().as_secs_f64();
        Ok(Self {
            scene,
            model,
            solver,
            start,
            mesh_s,
        })
    }

    /// The model that would run (for `hysfric check`).
    pub fn model(&self) -> &CellModel {
        &self.model
    }

    /// The linear solver's name.
    pub fn solver_name(&self) -> &str {
        self.solver.name()
    }

    /// Indents the cell and reports.
    pub fn run(mut self) -> Result<RunResult, AppError> {
        let mut settings = IndentationSettings {
            relative_tolerance: self.scene.numerics.relative_tolerance,
            duration_s: self.scene.loading.indentation_time_s,
            ..Default::default()
        };
        settings.newton.max_iterations = self.scene.numerics.max_iterations;
        settings.newton.line_search = match self.scene.numerics.line_search {
            LineSearchSpec::Energy => LineSearch::Energy,
            LineSearchSpec::Residual => LineSearch::Residual,
            LineSearchSpec::None => LineSearch::None,
        };
        let (u, report) = indent(
            &mut self.model,
            self.solver.as_mut(),
            self.scene.loading.pressure_mpa,
            &settings,
        )?;
        let nodes = self.model.contact_nodes(&u);
        let m = &self.model;
        let contact = summarize(&nodes, m.mesh.width, m.surface.as_ref(), m.placement);
        let westergaard = match self.scene.surface {
            SurfaceSpec::Sine {
                wavelength_um,
                amplitude_um,
            } if amplitude_um > 0.0 => {
                let pstar = closed_form::westergaard_full_contact_pressure(
                    m.law.plane_strain_modulus(),
                    amplitude_um,
                    wavelength_um,
                );
                let a = closed_form::westergaard_half_width(self.scene.loading.pressure_mpa, pstar, wavelength_um);
                let fraction = 2.0 * a / wavelength_um;
                Some(WestergaardReference {
                    full_contact_pressure_mpa: pstar,
                    contact_fraction: fraction,
                    penetration_um: closed_form::westergaard_penetration(amplitude_um, a, wavelength_um),
                    contact_fraction_deviation: (contact.contact_fraction - fraction) / fraction,
                })
            }
            _ => None,
        };
        let summary = RunSummary {
            contact_fraction: contact.contact_fraction,
            penetration_um: contact.penetration_um,
            mean_pressure_mpa: contact.mean_pressure_mpa,
            max_pressure_mpa: contact.max_pressure_mpa,
            contact_patches: contact.patches.len(),
            dofs: m.size(),
            elements: m.mesh.elements.len(),
            nodes: m.mesh.nodes.len(),
            contact_size_um: m.mesh.contact_size,
            steps: report.steps,
            newton_iterations: report.newton_iterations,
            cutbacks: report.cutbacks,
            augmentations: report.augmentations,
            max_penetration_um: report.max_penetration,
            top_displacement_um: report.top_displacement,
            wall_s: self.start.elapsed().as_secs_f64(),
            timings: Timings {
                mesh_s: self.mesh_s,
                assembly_s: report.assembly_seconds,
                factorisation_s: report.factorisation_seconds,
                solve_s: report.solve_seconds,
            },
            model: ModelDescription {
                surface: m.surface.describe(),
                material: m.law.name(),
                contact: m.contact.as_ref().map_or("none".into(), |c| c.name()),
                solver: self.solver.name().to_string(),
            },
            westergaard,
        };
        Ok(RunResult {
            summary,
            contact_nodes: nodes,
        })
    }
}
