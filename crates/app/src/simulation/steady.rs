//! `procedure: SteadyState`: the steady sliding state in the surface frame
//! ([`fe_core::procedures::steady`]) and what it reports.

use fe_core::indentation::IndentationSettings;
use fe_core::procedures::steady::{SteadyCell, SteadyIteration, SteadySettings};
use fe_core::CellState;
use postproc::contact_patch::summarize;

use super::face::{self, FacePlacement};
use super::Simulation;
use crate::error::AppError;
use crate::output::{Estimates, RunResult, SteadySummary};
use crate::wiring;

impl Simulation {
    /// Solves the scene's steady sliding state and reports it.
    pub(super) fn run_steady(self) -> Result<RunResult, AppError> {
        self.run_steady_from(None).map(|(r, _)| r)
    }

    /// The steady state from `from` (continuation: a converged state of this mesh, whose face
    /// stays as it is) or from the indentation (the face re-placed once if the contact reaches
    /// past it); the result and the converged state.
    pub fn run_steady_from(mut self, from: Option<&CellState>) -> Result<(RunResult, CellState), AppError> {
        let speed = 1e3 * self.scene.loading.speed_mm_s; // µm/s
        let settings = steady_settings(&self.scene);
        let pressure = self.scene.loading.pressure_mpa;
        let mut progress = |it: &SteadyIteration| {
            let line = format!(
                "steady state: iteration {:>2}, residual {:.2e}, µ_force {:.6} ({} GMRES iterations, step {:.3})",
                it.iteration, it.relative_residual, it.mu_force, it.linear_iterations, it.step_length
            );
            // One line either way: the log's when info logs show, else the progress line.
            if tracing::enabled!(tracing::Level::INFO) {
                tracing::info!(
                    iteration = it.iteration,
                    residual = it.relative_residual,
                    mu_force = it.mu_force,
                    "{line}"
                );
            } else {
                crate::progress::note(&line);
            }
        };
        let mut placement = if self.model.mesh.is_uniform() {
            FacePlacement::Uniform
        } else if from.is_some() || self.given_face {
            FacePlacement::Given
        } else {
            FacePlacement::Spectral
        };
        let mut first_solve_s = 0.0;
        let (state, report, nodes) = loop {
            let solve_start = std::time::Instant::now();
            let (state, report) = {
                let mut cell = SteadyCell::new(&mut self.model, speed)?;
                cell.solve_from(self.solver.as_mut(), pressure, &settings, from, &mut progress)?
            };
            let nodes = self.model.contact_nodes(&state);
            let mesh = &self.model.mesh;
            if placement != FacePlacement::Spectral || face::covers(mesh, &nodes) {
                break (state, report, nodes);
            }
            // The FE contact reaches past the fine columns: refine where it is, once.
            let patches = face::fe_patches(mesh, &nodes);
            tracing::warn!(
                "steady state: the contact reaches past the fine face columns placed from the spectral estimate; \
                 re-placing them over the {} FE patches and solving again",
                patches.len()
            );
            first_solve_s = solve_start.elapsed().as_secs_f64();
            self.rebuild(face::graded(&self.scene, self.model.surface.as_ref(), &patches))?;
            // Full contact (or patches that cover the period) leaves a uniform face.
            placement = if self.model.mesh.is_uniform() {
                FacePlacement::Uniform
            } else {
                FacePlacement::FiniteElement
            };
        };
        if matches!(placement, FacePlacement::FiniteElement | FacePlacement::Given)
            && !face::covers(&self.model.mesh, &nodes)
        {
            tracing::warn!(
                "steady state: the re-placed fine face columns still do not cover the contact; refine with a smaller \
                 mesh.contact_size_um or make the face uniform (mesh.coarse_size_um = mesh.contact_size_um)"
            );
        }
        if let Some(dir) = self.fields_dir.as_deref() {
            let period = self.model.surface.period();
            let mut series = crate::output::fields::FieldSeries::new(dir, 0, period, 0.0, false);
            let per_period: Vec<f64> = report.element_dissipation.iter().map(|d| d * period).collect();
            series.snapshot(&self.model, &state, period / speed, &per_period)?;
        }
        let m = &self.model;
        let contact = summarize(&nodes, m.mesh.width, m.surface.as_ref(), m.placement(state.shift));
        let period = m.surface.period();
        let (f, semi) = wiring::semi_analytical(&self.scene, &self.linear, speed, period, self.scene.temperature_c)?;
        // The indicator is advice: its failure is warned about, not the run's.
        let stability = super::stability::indicator(&self.scene, &self.linear, period)
            .map_err(|e| tracing::warn!("steady state: the stability indicator's spectral estimate failed ({e})"))
            .ok();
        let narrowest = contact
            .patches
            .iter()
            .map(|p| p.right - p.left)
            .fold(f64::INFINITY, f64::min);
        let steady = SteadySummary {
            estimates: Estimates {
                mu_force: report.mu_force,
                mu_energy: report.mu_energy,
                mu_semi_analytical: semi.mu(contact.penetration_um),
                storage_at_excitation_mpa: semi.storage_mpa,
                tan_delta_at_excitation: semi.tan_delta,
                excitation_hz: f,
            },
            closure_error: (report.mu_energy - report.mu_force) / report.mu_force,
            interface_share: {
                let total = report.dissipation_force + report.interface_dissipation_force;
                if total > 0.0 {
                    report.interface_dissipation_force / total
                } else {
                    0.0
                }
            },
            elements_per_contact: if narrowest.is_finite() {
                narrowest / m.mesh.contact_size
            } else {
                0.0
            },
            dmu_dlnv: stability.map(|s| s.dmu_dlnv),
            stick_slip_ratio: stability.and_then(|s| s.ratio),
            face: placement.name(),
            coarse_size_um: m.mesh.coarse_size,
            face_columns: m.mesh.bottom.len(),
            first_placement_s: first_solve_s,
            start: if from.is_some() { "continuation" } else { "indentation" },
            iterations: report.iterations,
            linear_iterations: report.linear_iterations,
            residual_evaluations: report.residual_evaluations,
            relative_residual: report.relative_residual,
            gmres_s: report.krylov_seconds,
        };
        let mut ind = report.indentation.clone();
        ind.assembly_seconds = m.assembly_seconds();
        ind.factorisation_seconds += report.factorisation_seconds;
        ind.solve_seconds += report.krylov_seconds;
        ind.augmentations += report.augmentations;
        ind.loose_solves += usize::from(report.loose);
        let mut summary = self.summary(&contact, &ind, None);
        summary.procedure = "SteadyState";
        summary.steady_state = Some(steady);
        Ok((
            RunResult {
                summary,
                surface_line: super::surface_line(&self.model, &state),
                contact_nodes: nodes,
                history: Default::default(),
                indentation_nodes: Vec::new(),
                indentation_surface_line: Vec::new(),
                steady_from_um: 0.0,
            },
            state,
        ))
    }
}

/// The relative residual tolerance of the steady state's starting indentation.
const START_TOLERANCE: f64 = 1e-5;

/// The steady-state settings of a scene: its Newton tolerance and iteration limit, and the
/// starting indentation's settings.
pub(crate) fn steady_settings(scene: &crate::scene::Scene) -> SteadySettings {
    SteadySettings {
        relative_tolerance: scene.numerics.relative_tolerance,
        max_iterations: scene.numerics.max_iterations.max(40),
        indentation: IndentationSettings {
            // The start only: the steady Newton begins ~1e-2 away (the branches' memory), so
            // the indentation's last digits are wasted work.
            relative_tolerance: scene.numerics.relative_tolerance.max(START_TOLERANCE),
            ..wiring::indentation_settings(scene)
        },
        ..SteadySettings::default()
    }
}
