//! `Simulation::new(scene)?.run()?`: mesh, model, indentation, sliding, what the run reports.

use std::time::Instant;

use fe_core::face_spacing::FaceSpacing;
use fe_core::indentation::{indent, IndentationReport};
use fe_core::mesh::CellMesh;
use fe_core::model::CellModel;
use fe_core::sliding::{
    slide_monitored, SlideBegin, SlideEnd, SlideMonitor, SlidingReport, SlidingSettings, Unmonitored,
};
use fe_core::LinearSolver;
use fe_core::SlidingHistory;
use fe_core::{CellState, FrictionEstimator};
use postproc::closed_form;
use postproc::contact_patch::{summarize, ContactSummary};
use postproc::friction::{period_mean, EnergyEstimator, ForceEstimator};
use surface::SurfaceSpec;

pub use crate::checkpoint::Checkpointing;
use crate::checkpoint::Keeper;
use crate::error::AppError;
use crate::output::fields::FieldSeries;
use crate::output::{ModelDescription, RunResult, RunSummary, SlidingSummary, Timings, WestergaardReference};
use crate::progress::SlideProgress;
use crate::scene::Scene;
use crate::wiring;

pub(crate) mod face;
mod stability;
mod steady;

/// A scene made ready to run.
pub struct Simulation {
    scene: Scene,
    model: CellModel,
    solver: Box<dyn LinearSolver>,
    start: Instant,
    mesh_s: f64,
    /// The material's small-strain functions (E', tan δ at the excitation).
    linear: material::linear_viscoelastic::LinearViscoelastic,
    /// |E*| at the loading frequency, MPa (contact penalty and closed-form reference).
    loading_modulus: f64,
    /// Wall-clock seconds of the run before it was resumed.
    prior_s: f64,
    /// Where ParaView files go (none: not written).
    fields_dir: Option<std::path::PathBuf>,
    /// The face columns were given (a continuation's shared face, `mesh.face_patches_um`):
    /// the steady state does not re-place them.
    given_face: bool,
    /// The face element size and slide increment used, and why (`crate::resolution`).
    resolution: crate::resolution::Resolution,
    /// The material the law is built from: the scene's, resolved, with the preset's band
    /// fold (`crate::preset::band_material`).
    law_material: material::spec::MaterialSpec,
}

impl Simulation {
    /// Validates the scene, builds the mesh and the model.
    pub fn new(scene: Scene) -> Result<Self, AppError> {
        Self::build(scene, None)
    }

    /// As [`Simulation::new`] with the face columns `face` (a continuation's shared face).
    pub fn with_face(scene: Scene, face: FaceSpacing) -> Result<Self, AppError> {
        Self::build(scene, Some(face))
    }

    fn build(scene: Scene, given: Option<FaceSpacing>) -> Result<Self, AppError> {
        let start = Instant::now();
        let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
        wiring::validate(&scene, surface.as_ref())?;
        let law = wiring::material(&scene)?;
        wiring::validate_pressure(&scene, law.plane_strain_modulus())?;
        let linear = scene.material.linear_viscoelastic(scene.base_dir.as_deref())?;
        let resolution = crate::resolution::choose(&scene, &linear, surface.as_ref());
        tracing::info!("resolution: {}", resolution.reason);
        if let Some(hint) = resolution.under_resolved() {
            tracing::warn!("{hint}");
        }
        let scene = resolution.applied_to(scene);
        let (law_material, band) = crate::preset::band_material(&scene, surface.as_ref())?;
        let mut resolution = resolution;
        if let Some(b) = band {
            resolution.reason.push_str("; ");
            resolution.reason.push_str(&b.describe());
            tracing::info!("{}", b.describe());
            resolution.prony_band = Some(b);
        }
        let increment_tolerance = crate::preset::sliding_increment_tolerance(&scene);
        let slides = scene.procedure() == crate::scene::Procedure::Transient && scene.loading.speed_mm_s > 0.0;
        if slides && increment_tolerance != fe_core::sliding::DEFAULT_RELATIVE_INCREMENT_TOLERANCE {
            let said = format!("a sliding step's Newton increment test at {increment_tolerance:e} of a face element");
            tracing::info!("{said}");
            resolution.reason.push_str("; ");
            resolution.reason.push_str(&said);
        }
        let law = match band {
            Some(_) => law_material.build(scene.temperature_c, None)?,
            None => law,
        };
        let loading_modulus = wiring::penalty_modulus(&scene, &linear, law.as_ref(), surface.as_ref())?;
        let steady = scene.procedure() == crate::scene::Procedure::SteadyState;
        let given_face = given.is_some() || (steady && scene.mesh.face_patches_um.is_some());
        let face = match (given, &scene.mesh.face_patches_um) {
            (Some(f), _) => f,
            (None, Some(patches)) if steady => {
                let patches: Vec<[f64; 2]> = patches.iter().map(|&(l, r)| [l, r]).collect();
                face::graded(&scene, surface.as_ref(), &patches)
            }
            (None, _) if steady => face::initial(&scene, &linear, surface.as_ref(), resolution.patches.as_ref()),
            (None, _) => FaceSpacing::Uniform,
        };
        let mesh = CellMesh::build(&wiring::mesh_settings(&scene, surface.period(), face))?;
        let model = CellModel::new(wiring::cell_parts(&scene, mesh, surface, law, loading_modulus)?)?;
        let solver = wiring::solver(&scene);
        let mesh_s = start.elapsed().as_secs_f64();
        Ok(Self {
            scene,
            model,
            solver,
            start,
            mesh_s,
            linear,
            loading_modulus,
            prior_s: 0.0,
            fields_dir: None,
            given_face,
            resolution,
            law_material,
        })
    }

    /// Rebuilds the mesh and the model with the face columns `face` (the steady state's
    /// re-placed refinement).
    fn rebuild(&mut self, face: FaceSpacing) -> Result<(), AppError> {
        let surface = self.scene.surface.build_in(self.scene.base_dir.as_deref())?;
        let law = self.law_material.build(self.scene.temperature_c, None)?;
        let mesh = CellMesh::build(&wiring::mesh_settings(&self.scene, surface.period(), face))?;
        let parts = wiring::cell_parts(&self.scene, mesh, surface, law, self.loading_modulus)?;
        self.model = CellModel::new(parts)?;
        self.solver = wiring::solver(&self.scene);
        Ok(())
    }

    /// Writes ParaView files of the run into `dir` (`output::fields`): the end of the
    /// indentation, every `output.vtk_every` sliding steps and the last step.
    pub fn with_fields(mut self, dir: &std::path::Path) -> Self {
        self.model.track_element_dissipation();
        self.fields_dir = Some(dir.to_path_buf());
        self
    }

    /// The field series of this run (`resumed`: keep an earlier run's entries).
    fn field_series(&self, s: &SlidingSettings, resumed: bool) -> Option<FieldSeries> {
        let dir = self.fields_dir.as_deref()?;
        Some(FieldSeries::new(
            dir,
            self.scene.output.vtk_every,
            self.model.surface.period(),
            acceleration_distance(s),
            resumed,
        ))
    }

    /// The scene being run.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The model and the solver, for procedures run outside [`Simulation::run`].
    pub(crate) fn model_and_solver(&mut self) -> (&mut CellModel, &mut dyn LinearSolver) {
        (&mut self.model, self.solver.as_mut())
    }

    /// The model that would run (for `hysfric check`).
    pub fn model(&self) -> &CellModel {
        &self.model
    }

    /// The linear solver's name.
    pub fn solver_name(&self) -> &str {
        self.solver.name()
    }

    /// Indents the cell, slides it when the scene has a speed, and reports; with
    /// `procedure: SteadyState` solves for the steady sliding state instead.
    pub fn run(self) -> Result<RunResult, AppError> {
        self.run_kept(None)
    }

    /// [`Simulation::run`] keeping checkpoints while sliding as `keep` says, and resuming
    /// its checkpoint when it has one (the steady-state procedure keeps none).
    pub fn run_kept(mut self, keep: Option<Checkpointing>) -> Result<RunResult, AppError> {
        if self.scene.procedure() == crate::scene::Procedure::SteadyState {
            return self.run_steady();
        }
        let resumed = keep.as_ref().and_then(|k| k.resume.clone());
        let s = wiring::sliding_settings(&self.scene, self.model.surface.as_ref(), self.model.mesh.contact_size);
        let mut fields = self.field_series(&s, resumed.is_some());
        let mut indentation_view = (Vec::new(), Vec::new());
        let (mut state, mut report, begin) = match resumed {
            Some(c) => {
                tracing::info!(slid_um = c.slide.slid_um(), "resuming the slide from its checkpoint");
                self.prior_s = c.elapsed_s;
                if let Some(f) = fields.as_mut() {
                    f.resume_at(c.slide.report.steps, c.slide.slid_um(), c.fields.clone());
                }
                (
                    c.slide.state.clone(),
                    c.indentation,
                    Some(SlideBegin::Resume(Box::new(c.slide))),
                )
            }
            None => {
                let settings = wiring::indentation_settings(&self.scene);
                let (state, report) = indent(
                    &mut self.model,
                    self.solver.as_mut(),
                    self.scene.loading.pressure_mpa,
                    &settings,
                )?;
                crate::progress::note(&format!(
                    "indented: {} increments, {} Newton iterations, {:.1} s",
                    report.steps,
                    report.newton_iterations,
                    self.start.elapsed().as_secs_f64()
                ));
                if let Some(f) = fields.as_mut() {
                    // Field output never stops a run: a snapshot that cannot be written warns.
                    if let Err(e) = f.snapshot(&self.model, &state, self.scene.loading.indentation_time_s, &[]) {
                        tracing::warn!("could not write the indentation's field snapshot: {e}");
                    }
                }
                indentation_view = (self.model.contact_nodes(&state), surface_line(&self.model, &state));
                (state, report, None)
            }
        };
        let mut slid = None;
        if self.scene.loading.speed_mm_s > 0.0 {
            let begin = begin.unwrap_or_else(|| SlideBegin::Start(state, self.sliding_start(&report)));
            let (slid_state, sr) = self.slide(begin, &report, &s, keep.as_ref(), fields.as_mut())?;
            if let Some(f) = fields.as_mut() {
                let time = sr.history.samples.last().map_or(0.0, |x| x.time_s);
                if let Err(e) = f.finish(&self.model, &slid_state, time) {
                    tracing::warn!("could not write the last field snapshot: {e}");
                }
            }
            state = slid_state;
            report.steps += sr.steps;
            report.newton_iterations += sr.newton_iterations;
            report.chord_iterations += sr.chord_iterations;
            report.cutbacks += sr.cutbacks;
            report.loose_solves += sr.loose_steps;
            report.factorisation_seconds += sr.factorisation_seconds;
            report.solve_seconds += sr.solve_seconds;
            slid = Some((sr, s));
        }
        report.assembly_seconds = self.model.assembly_seconds();
        let nodes = self.model.contact_nodes(&state);
        let contact = self.final_contact(&nodes, state.shift, slid.as_ref().map(|(sr, _)| &sr.history));
        let sliding = match &slid {
            Some((sr, s)) => Some(self.sliding_summary(sr, s, &contact)?),
            None => None,
        };
        let summary = self.summary(&contact, &report, sliding);
        if summary.accepted_loose_steps > 0 {
            tracing::warn!(
                "{} Newton solves were accepted with the residual above its tolerance (at most 100×, the \
                 increment having stalled; summary.json: accepted_loose_steps); lower \
                 numerics.relative_tolerance only if the results must be tighter than that residual",
                summary.accepted_loose_steps
            );
        }
        Ok(RunResult {
            summary,
            contact_nodes: nodes,
            history: slid.map(|(sr, _)| sr.history).unwrap_or_default(),
            indentation_nodes: indentation_view.0,
            surface_line: surface_line(&self.model, &state),
            indentation_surface_line: indentation_view.1,
            steady_from_um: acceleration_distance(&s),
        })
    }

    /// The contact at the end; when sliding, its fraction and penetration are the steady
    /// averages over the last period.
    fn final_contact(
        &self,
        nodes: &[fe_core::contact_assembly::ContactNode],
        shift: f64,
        history: Option<&SlidingHistory>,
    ) -> ContactSummary {
        let m = &self.model;
        let mut contact = summarize(nodes, m.mesh.width, m.surface.as_ref(), m.placement(shift));
        if let Some(h) = history {
            contact.contact_fraction = period_mean(h, |s| s.contact_fraction).unwrap_or(contact.contact_fraction);
            contact.penetration_um = period_mean(h, |s| s.penetration_um).unwrap_or(contact.penetration_um);
        }
        contact
    }

    /// What the run reports, from the final contact, the run's counts and the sliding results.
    fn summary(
        &self,
        contact: &ContactSummary,
        report: &IndentationReport,
        sliding: Option<SlidingSummary>,
    ) -> RunSummary {
        let m = &self.model;
        RunSummary {
            procedure: "Transient",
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
            chord_iterations: report.chord_iterations,
            cutbacks: report.cutbacks,
            augmentations: report.augmentations,
            accepted_loose_steps: report.loose_solves,
            max_penetration_um: report.max_penetration,
            top_displacement_um: report.top_displacement,
            wall_s: self.prior_s + self.start.elapsed().as_secs_f64(),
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
            westergaard: self.westergaard(contact.contact_fraction),
            sliding,
            steady_state: None,
            resolution: Some(self.resolution.clone()),
        }
    }

    /// The small-strain closed form for a single sine, with the rubber's modulus at the loading
    /// frequency (for a viscoelastic rubber the glassy modulus would be meaningless here);
    /// `fe_contact_fraction` is the run's, for the deviation.
    fn westergaard(&self, fe_contact_fraction: f64) -> Option<WestergaardReference> {
        let SurfaceSpec::Sine {
            wavelength_um,
            amplitude_um,
        } = self.scene.surface
        else {
            return None;
        };
        if amplitude_um <= 0.0 || amplitude_um.is_nan() {
            return None;
        }
        let pstar = closed_form::westergaard_full_contact_pressure(self.loading_modulus, amplitude_um, wavelength_um);
        let a = closed_form::westergaard_half_width(self.scene.loading.pressure_mpa, pstar, wavelength_um);
        let fraction = 2.0 * a / wavelength_um;
        Some(WestergaardReference {
            full_contact_pressure_mpa: pstar,
            contact_fraction: fraction,
            penetration_um: closed_form::westergaard_penetration(amplitude_um, a, wavelength_um),
            contact_fraction_deviation: (fe_contact_fraction - fraction) / fraction,
        })
    }

    /// Where sliding starts after the indentation `ind`.
    fn sliding_start(&self, ind: &IndentationReport) -> fe_core::sliding::SlidingStart {
        fe_core::sliding::SlidingStart {
            time_s: self.scene.loading.indentation_time_s,
            stored_energy: ind.stored_energy,
            dissipation: ind.dissipation,
        }
    }

    /// Acceleration and steady sliding from `begin`, checkpointed as `keep` says; a run
    /// interrupted at a step boundary ends in [`AppError::Interrupted`] after its checkpoint
    /// is written (the caller removes the checkpoint once the results are written).
    fn slide(
        &mut self,
        begin: SlideBegin,
        ind: &IndentationReport,
        s: &SlidingSettings,
        keep: Option<&Checkpointing>,
        fields: Option<&mut FieldSeries>,
    ) -> Result<(CellState, SlidingReport), AppError> {
        let observe = |m: &CellModel, st: &CellState| {
            let c = summarize(
                &m.contact_nodes(st),
                m.mesh.width,
                m.surface.as_ref(),
                m.placement(st.shift),
            );
            (c.contact_fraction, c.penetration_um)
        };
        let _sliding = keep.is_some().then(crate::interrupt::Sliding::begin);
        let mut unmonitored = Unmonitored;
        let mut keeper = keep.map(|keep| Keeper {
            keep,
            indentation: ind,
            started: self.start,
            prior_s: self.prior_s,
            stopping: false,
            partial: None,
            fields: None,
        });
        let period = self.model.surface.period();
        let acc = 0.5 * s.speed * s.acceleration_time;
        let mut monitor = RunMonitor {
            keeper: keeper.as_mut(),
            unmonitored: &mut unmonitored,
            fields,
            progress: SlideProgress::new(period, acc, acc + s.min_periods.max(2) as f64 * period),
        };
        let end = slide_monitored(
            &mut self.model,
            self.solver.as_mut(),
            begin,
            s,
            &observe,
            &ForceEstimator,
            &mut monitor,
        );
        drop(monitor);
        match end {
            Ok(SlideEnd::Finished(state, report)) => Ok((state, report)),
            Ok(SlideEnd::Stopped(c)) => Err(AppError::Interrupted {
                dir: keep.map_or_else(Default::default, |k| k.dir.clone()),
                steps: c.report.steps,
                slid_um: c.slid_um(),
            }),
            Err(e) => {
                // Keep what was computed: the history up to the last converged step.
                if let Some((k, report)) = keeper.and_then(|k| k.partial.map(|r| (k.keep, r))) {
                    match crate::output::write_history(&k.dir, &report.history) {
                        Ok(()) => tracing::warn!(
                            "the slide failed after {} steps; their history is in {}/history.csv",
                            report.steps,
                            k.dir.display()
                        ),
                        Err(w) => tracing::warn!("could not keep the partial history: {w}"),
                    }
                }
                // A slide that fails on an unresolved contact says so (the likely cause).
                match (&e, self.resolution.under_resolved()) {
                    (fe_core::FeError::SlideFailed { .. }, Some(hint)) => Err(AppError::Failed(format!("{e}; {hint}"))),
                    _ => Err(e.into()),
                }
            }
        }
    }

    /// The estimators and the energy balance of a sliding run `sr` made with settings `s`, and
    /// how well its slide increment resolves the final `contact` (warns when too coarsely).
    fn sliding_summary(
        &self,
        sr: &SlidingReport,
        s: &SlidingSettings,
        contact: &ContactSummary,
    ) -> Result<SlidingSummary, AppError> {
        let period = self.model.surface.period();
        let (f, semi) = wiring::semi_analytical(&self.scene, &self.linear, s.speed, period, self.scene.temperature_c)?;
        let est = |x: Option<fe_core::FrictionEstimate>| x.map_or(f64::NAN, |e| e.mu);
        let last = sr.history.samples.last().copied().unwrap_or_default();
        // The history's cumulative external work: the indentation's stored and dissipated
        // energy at its end, plus the surface's and the top load's work over every step.
        let external = last.external_work;
        let (allse, allcd, allfd) = (last.stored_energy, last.viscous_dissipation, last.friction_work);
        let used = used_increment(&sr.history).unwrap_or(s.slide_increment);
        let patch_width = contact.contact_fraction * self.model.mesh.width / contact.patches.len().max(1) as f64;
        let summary = SlidingSummary {
            estimates: crate::output::Estimates {
                mu_force: est(ForceEstimator.estimate(&sr.history)),
                mu_energy: est(EnergyEstimator.estimate(&sr.history)),
                mu_semi_analytical: est(semi.estimate(&sr.history)),
                storage_at_excitation_mpa: semi.storage_mpa,
                tan_delta_at_excitation: semi.tan_delta,
                excitation_hz: f,
            },
            steady: sr.steady,
            periods: sr.periods,
            period_mu_force: sr.period_mu.clone(),
            allse,
            allcd,
            allfd,
            external_work: external,
            energy_balance_error: (external - allse - allcd - allfd) / external,
            sliding_steps: sr.steps,
            sliding_newton_iterations: sr.newton_iterations,
            sliding_failed_newton_iterations: sr.failed_newton_iterations,
            slide_increment_um: used,
            requested_slide_increment_um: s.slide_increment,
            steps_per_contact: patch_width / used,
            wanted_steps_per_contact: crate::resolution::Targets::of_scene(&self.scene).steps_per_contact,
        };
        if let Some(resolving) = summary.resolving_increment() {
            tracing::warn!(
                "the rubber crosses a contact patch in {:.1} slide steps of {:.4} µm (fewer than \
                 {}): µ_force may be several per cent low; set loading.slide_increment_um \
                 to at most {resolving:.3}",
                summary.steps_per_contact,
                summary.wanted_steps_per_contact,
                summary.slide_increment_um
            );
        }
        Ok(summary)
    }
}

/// The slide of the acceleration ramp, `v t_acc / 2` (µm; 0 for an indentation, whose
/// settings have no speed).
fn acceleration_distance(s: &SlidingSettings) -> f64 {
    let d = 0.5 * s.speed * s.acceleration_time;
    if d.is_finite() {
        d
    } else {
        0.0
    }
}

/// The surface under the cell in `state`, sampled at 1024 intervals over the period, µm.
pub(crate) fn surface_line(model: &CellModel, state: &CellState) -> Vec<(f64, f64)> {
    let grid = crate::output::fields::surface_grid(model, state, 1024);
    grid.points.iter().map(|p| (p[0], p[1])).collect()
}

/// The slide's monitor in a run: checkpoints and interrupts (`inner`), field snapshots and
/// progress.
struct RunMonitor<'a, 'k> {
    keeper: Option<&'a mut Keeper<'k>>,
    unmonitored: &'a mut Unmonitored,
    fields: Option<&'a mut FieldSeries>,
    progress: SlideProgress,
}

impl RunMonitor<'_, '_> {
    fn inner(&mut self) -> &mut dyn SlideMonitor {
        match self.keeper.as_deref_mut() {
            Some(k) => k,
            None => self.unmonitored,
        }
    }
}

impl SlideMonitor for RunMonitor<'_, '_> {
    fn boundary(&mut self, steps: usize) -> fe_core::sliding::Boundary {
        self.inner().boundary(steps)
    }
    fn checkpoint(&mut self, checkpoint: &fe_core::sliding::SlideCheckpoint) -> Result<(), fe_core::FeError> {
        // The field series' record goes into the checkpoint with the slide's.
        let bins = self.fields.as_deref().map(FieldSeries::bins);
        if let Some(k) = self.keeper.as_deref_mut() {
            k.fields = bins;
        }
        self.inner().checkpoint(checkpoint)
    }
    fn failed(&mut self, report: &SlidingReport) {
        self.inner().failed(report);
    }
    fn accepted(&mut self, model: &CellModel, state: &CellState, sample: &fe_core::SlidingSample) {
        if let Some(f) = self.fields.as_deref_mut() {
            f.accepted(model, state, sample);
        }
        self.progress.step(sample);
        self.inner().accepted(model, state, sample);
    }
}

/// The mean slide increment actually used over the last whole period, µm: the distance of the
/// steps that end in it (the first of which may start before it) over their number (cut-backs
/// make it smaller than the requested one); `None` when the record is shorter than a period.
fn used_increment(history: &SlidingHistory) -> Option<f64> {
    let samples = &history.samples;
    let last = samples.last()?;
    let start = last.slide_um - history.period_um;
    let k = samples.iter().rposition(|s| s.slide_um <= start + 1e-9)?;
    let steps = samples.len() - 1 - k;
    (steps > 0).then(|| (last.slide_um - samples[k].slide_um) / steps as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fe_core::SlidingSample;

    fn history(steps: &[f64], period: f64) -> SlidingHistory {
        let mut slid = 0.0;
        let mut samples = vec![SlidingSample::default()];
        for ds in steps {
            slid += ds;
            samples.push(SlidingSample {
                slide_um: slid,
                ..SlidingSample::default()
            });
        }
        SlidingHistory {
            period_um: period,
            samples,
        }
    }

    /// A period that is not a whole number of increments (11.11 µm in 1.932 µm steps, 5.75 a
    /// period) reports the increment itself; a cut-back in the last period lowers the mean.
    #[test]
    fn used_increment_is_the_mean_step_of_the_last_period() {
        let ds = 1.932;
        let h = history(&[ds; 20], 11.11);
        assert!((used_increment(&h).unwrap() - ds).abs() < 1e-12);
        let mut steps = vec![ds; 20];
        steps.extend([0.5 * ds, 0.5 * ds, ds, ds, ds, ds]);
        let mean = used_increment(&history(&steps, 11.11)).unwrap();
        assert!(mean < ds && mean > 0.8 * ds, "{mean}");
        assert!(
            used_increment(&history(&[ds; 3], 11.11)).is_none(),
            "shorter than a period"
        );
    }
}
