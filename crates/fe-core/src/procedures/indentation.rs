//! Static indentation: press the cell onto the rigid surface until the top carries the mean
//! pressure `p` (total load `P = p·W`).
//!
//! 0. **Direct attempt**: the full load from a rigid translation by the estimated depth; if
//!    Newton converges within a few iterations, none of its steps cut by the line search to an
//!    eighth or less, that is the answer (else it is dropped at that step).
//! 1. **Find contact** (displacement control): the top is lowered by a trial depth δ, with the
//!    whole block translated rigidly as the initial guess; δ is halved while the reaction
//!    exceeds `P` and doubled while nothing touches. A force-controlled start would be singular:
//!    before contact nothing holds the block vertically.
//! 2. **Load** (force control): the load factor goes from the reaction found to 1 in
//!    increments that grow after easy steps and are halved (cut-back) after a failed one.
//! 3. **Augment** (augmented Lagrange only): Uzawa updates of the contact multipliers, each
//!    followed by a Newton solve, until the largest penetration meets the law's tolerance and
//!    the multipliers change by less than [`MULTIPLIER_TOLERANCE`].

use crate::error::FeError;
use crate::linear_solver::LinearSolver;
use crate::model::CellModel;
use crate::newton::{self, CellStep, Converged, NewtonSettings};
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};

/// The direct attempt ends at a step the line search cuts below this: to an eighth or less.
const DIRECT_MIN_STEP: f64 = 0.2;

/// Relative change of the contact multipliers below which the Uzawa loop has settled.
pub const MULTIPLIER_TOLERANCE: f64 = 1e-3;

/// Load-stepping settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndentationSettings {
    /// Increments planned for the force-controlled phase (default 4).
    pub initial_increments: usize,
    /// Cut-backs allowed before giving up (default 12).
    pub max_cutbacks: usize,
    /// Newton iterations allowed for the direct attempt at the full load (default 8; 0 = skip).
    pub direct_attempt_iterations: usize,
    /// Duration of the indentation, s (default 0.2): each increment's time step is its share
    /// of the load (for rate-dependent laws).
    pub duration_s: f64,
    /// Relative residual tolerance, scaled by the total load (default 1e-8).
    pub relative_tolerance: f64,
    /// Newton settings (tolerances are overwritten from the load and mesh scales).
    pub newton: NewtonSettings,
}

impl Default for IndentationSettings {
    fn default() -> Self {
        Self {
            initial_increments: 4,
            max_cutbacks: 12,
            direct_attempt_iterations: 8,
            duration_s: 0.2,
            relative_tolerance: 1e-8,
            newton: NewtonSettings::default(),
        }
    }
}

/// What the indentation did and how long it took.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IndentationReport {
    /// Converged load increments (including the contact search solves).
    pub steps: usize,
    /// Newton iterations (linear solves) in all.
    pub newton_iterations: usize,
    /// Of these, chord steps (solves with an earlier iterate's factorisation).
    pub chord_iterations: usize,
    /// Cut-backs taken.
    pub cutbacks: usize,
    /// Augmentation loops done.
    pub augmentations: usize,
    /// Newton solves accepted with the residual above its tolerance ([`Converged::loose`]).
    pub loose_solves: usize,
    /// Largest penetration at the end, µm.
    pub max_penetration: f64,
    /// Vertical displacement of the top at the end, µm.
    pub top_displacement: f64,
    /// Seconds in assembly, factorisation and triangular solves.
    pub assembly_seconds: f64,
    /// Seconds in factorisation.
    pub factorisation_seconds: f64,
    /// Seconds in solves.
    pub solve_seconds: f64,
    /// Work of the top load (trapezoidal over the increments), µm²·MPa.
    pub external_work: f64,
    /// Viscous dissipation during the indentation, µm²·MPa.
    pub dissipation: f64,
    /// Stored energy at the end (strain + contact springs), µm²·MPa.
    pub stored_energy: f64,
}

impl IndentationReport {
    fn add(&mut self, c: &Converged) {
        self.newton_iterations += c.iterations;
        self.chord_iterations += c.chord_iterations;
        self.factorisation_seconds += c.factorisation_seconds;
        self.solve_seconds += c.solve_seconds;
        self.loose_solves += usize::from(c.loose);
    }
}

/// Indents the cell to mean pressure `pressure` (MPa) from its initial state; returns the
/// indented state (the surface at shift 0, the load `pressure · width` on the top).
pub fn indent(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    pressure: f64,
    settings: &IndentationSettings,
) -> Result<(CellState, IndentationReport), FeError> {
    let top = model
        .dofs
        .top_vertical
        .ok_or_else(|| FeError::Invalid("indentation needs the shared-vertical top condition".into()))?;
    if !(pressure.is_finite() && pressure > 0.0) {
        return Err(FeError::Invalid(format!(
            "pressure must be positive, got {pressure} MPa"
        )));
    }
    let mut run = Indentation {
        state: model.initial_state(),
        total: pressure * model.mesh.width,
        top,
        ns: settings.newton,
        report: IndentationReport::default(),
        matrix: model.matrix(),
        assembly_before: model.assembly_seconds(),
        model,
        solver,
    };
    run.ns.residual_tolerance = settings.relative_tolerance * run.total;
    run.ns.increment_tolerance = 1e-7 * run.model.mesh.contact_size;
    let estimate = run.depth_estimate(pressure);
    if run.direct_attempt(estimate, settings)? {
        return run.finish();
    }
    let reaction = run.find_contact(estimate, settings)?;
    run.load_to_full(reaction, settings)?;
    run.finish()
}

/// A running indentation: the model, its state and what has been reported so far.
struct Indentation<'m> {
    model: &'m mut CellModel,
    solver: &'m mut dyn LinearSolver,
    state: CellState,
    matrix: CscMatrix,
    /// Total load, µm·MPa.
    total: f64,
    /// The shared top unknown.
    top: usize,
    ns: NewtonSettings,
    report: IndentationReport,
    assembly_before: f64,
}

/// A frictionless step of the indentation at load `load` (µm·MPa) over `dt` (s).
fn step(load: f64, dt: f64) -> StepLoad<'static> {
    StepLoad {
        dt,
        load,
        ..StepLoad::default()
    }
}

impl Indentation<'_> {
    /// Newton on one step from `u` (overwritten), with the unknowns `prescribed` held.
    fn solve(
        &mut self,
        load: &StepLoad,
        u: &mut [f64],
        prescribed: &[usize],
        ns: &NewtonSettings,
    ) -> Result<Converged, FeError> {
        let mut system = CellStep {
            model: self.model,
            state: &mut self.state,
            load: *load,
        };
        newton::solve(&mut system, self.solver, &mut self.matrix, u, prescribed, ns)
    }

    /// The depth (µm) the load should press the block in: the column's compression plus
    /// Westergaard's contact depth, at most the peak-to-valley height.
    fn depth_estimate(&self, pressure: f64) -> f64 {
        let model = &self.model;
        let (g, k) = (model.law.instantaneous_shear_modulus(), model.law.bulk_modulus());
        let column = pressure * model.mesh.height / (k + 4.0 * g / 3.0);
        let westergaard = 2.0 * pressure * model.mesh.width / (std::f64::consts::PI * model.law.plane_strain_modulus());
        column + westergaard.min(model.surface.peak_to_valley())
    }

    /// 0. Direct attempt: the full load from the rigid translation by the estimated depth. The
    ///    energy line search keeps each step a descent step; when it fails (within a few
    ///    iterations), the stepped procedure starts afresh. Returns whether it converged.
    fn direct_attempt(&mut self, estimate: f64, settings: &IndentationSettings) -> Result<bool, FeError> {
        if settings.direct_attempt_iterations == 0 {
            return Ok(false);
        }
        let mut u = vec![0.0; self.model.size()];
        rigid_translation(self.model, &mut u, -estimate);
        let load = step(self.total, settings.duration_s);
        let mut direct = self.ns;
        direct.max_iterations = settings.direct_attempt_iterations;
        // Worth finishing only from within Newton's region of convergence: a step the line
        // search cuts to an eighth or less says the start is outside it (the default scene:
        // the first step was cut to 1/16, and the attempt's 8 iterations took 42 trials; A+B
        // at −45 °C converges after a first step cut to a quarter).
        direct.min_step_length = DIRECT_MIN_STEP;
        match self.solve(&load, &mut u, &[], &direct) {
            Ok(c) => {
                self.report.add(&c);
                self.report.steps = 1;
                self.report.external_work = 0.5 * self.total * -u[self.top];
                self.report.dissipation = c.evaluation.dissipation;
                self.model.commit(&mut self.state, &load, &u);
                Ok(true)
            }
            Err(e) => {
                self.report.newton_iterations += match e {
                    FeError::NotConverged { iterations, .. } => iterations,
                    _ => settings.direct_attempt_iterations,
                };
                tracing::debug!(error = %e, "direct attempt failed, stepping the load");
                Ok(false)
            }
        }
    }

    /// 1. Find contact under displacement control: the top lowered by a trial depth, halved
    ///    while the reaction exceeds the load and doubled while nothing touches. Returns the
    ///    reaction found (µm·MPa), with its state committed.
    fn find_contact(&mut self, estimate: f64, settings: &IndentationSettings) -> Result<f64, FeError> {
        let (n, top, total) = (self.model.size(), self.top, self.total);
        let mut delta = 0.02 * estimate;
        let load = step(0.0, 0.05 * settings.duration_s);
        let mut u = vec![0.0; n];
        let mut reaction = 0.0;
        let ns = self.ns;
        for attempt in 0..40 {
            rigid_translation(self.model, &mut u, -delta);
            let mut r = vec![0.0; n];
            match self.solve(&load, &mut u, &[top], &ns) {
                Ok(c) => {
                    self.report.add(&c);
                    self.model.evaluate(&mut self.state, &load, &u, &mut r, None, true)?;
                    reaction = -r[top];
                    tracing::debug!(attempt, delta, reaction, "contact search");
                    if reaction >= total {
                        delta *= 0.5;
                    } else if reaction <= 1e-6 * total {
                        delta *= 2.0;
                    } else {
                        self.report.steps += 1;
                        self.report.external_work = 0.5 * reaction * -u[top];
                        self.report.dissipation = c.evaluation.dissipation;
                        break;
                    }
                }
                Err(e) => {
                    tracing::debug!(attempt, delta, error = %e, "contact search failed");
                    delta *= 0.5;
                }
            }
            if attempt == 39 {
                return Err(FeError::StepFailed {
                    procedure: "contact search".into(),
                    load_factor: 0.0,
                    cutbacks: attempt,
                    last_error: "no trial depth gave a reaction between 0 and the load".into(),
                });
            }
        }
        self.model.commit(&mut self.state, &load, &u);
        Ok(reaction)
    }

    /// 2. Force control from the reaction found to the full load, in increments that grow
    ///    after easy steps and are halved after a failed one.
    fn load_to_full(&mut self, reaction: f64, settings: &IndentationSettings) -> Result<(), FeError> {
        let (top, total, ns) = (self.top, self.total, self.ns);
        let mut factor = reaction / total;
        let mut increment = (1.0 - factor) / settings.initial_increments.max(1) as f64;
        let mut u = self.state.u.clone();
        while factor < 1.0 {
            let target = (factor + increment).min(1.0);
            let load = step(target * total, (target - factor) * settings.duration_s);
            let mut trial = u.clone();
            match self.solve(&load, &mut trial, &[], &ns) {
                Ok(c) => {
                    self.report.add(&c);
                    self.report.steps += 1;
                    self.report.external_work += 0.5 * (factor + target) * total * -(trial[top] - u[top]);
                    self.report.dissipation += c.evaluation.dissipation;
                    u = trial;
                    self.model.commit(&mut self.state, &load, &u);
                    factor = target;
                    if c.iterations <= 6 {
                        increment *= 1.5;
                    }
                }
                Err(e) => {
                    self.report.cutbacks += 1;
                    increment *= 0.5;
                    if self.report.cutbacks > settings.max_cutbacks {
                        return Err(FeError::StepFailed {
                            procedure: "indentation".into(),
                            load_factor: factor,
                            cutbacks: self.report.cutbacks,
                            last_error: e.to_string(),
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// 3. Augmented Lagrange (if the law augments): Uzawa loops until the penetration meets
    ///    the tolerance and the multipliers have settled (relative change below
    ///    [`MULTIPLIER_TOLERANCE`]), so that the answer does not depend on the penalty; then
    ///    the final report.
    fn finish(mut self) -> Result<(CellState, IndentationReport), FeError> {
        // Augmentation changes the contact forces at a fixed load: an instantaneous response.
        let load = step(self.total, 0.0);
        let mut u = self.state.u.clone();
        self.report.max_penetration = max_penetration(self.model, &self.state, &load, &u);
        if let Some(tol) = self.model.contact.as_deref().and_then(|c| c.penetration_tolerance()) {
            let max_aug = self.model.contact.as_deref().map_or(0, |c| c.max_augmentations());
            let ns = self.ns;
            loop {
                if self.report.augmentations >= max_aug {
                    tracing::warn!(
                        penetration = self.report.max_penetration,
                        tolerance = tol,
                        "augmented Lagrange stopped at its loop limit"
                    );
                    break;
                }
                let (_, change) = self.model.augment(&mut self.state, &load, &u);
                let before = u[self.top];
                let conv = self.solve(&load, &mut u, &[], &ns)?;
                self.report.add(&conv);
                self.report.external_work += self.total * -(u[self.top] - before);
                self.report.augmentations += 1;
                self.report.max_penetration = max_penetration(self.model, &self.state, &load, &u);
                if self.report.max_penetration <= tol && change <= MULTIPLIER_TOLERANCE {
                    break;
                }
            }
            self.model.commit(&mut self.state, &load, &u);
        }
        self.report.top_displacement = u[self.top];
        let mut r = vec![0.0; u.len()];
        let ev = self.model.evaluate(&mut self.state, &load, &u, &mut r, None, true)?;
        self.report.stored_energy = ev.stored_energy + ev.contact_energy;
        self.report.assembly_seconds = self.model.assembly_seconds() - self.assembly_before;
        Ok((self.state, self.report))
    }
}

/// Largest penetration (µm, ≥ 0) over the contact face at `u` under `step`.
pub fn max_penetration(model: &CellModel, state: &CellState, step: &StepLoad, u: &[f64]) -> f64 {
    model
        .contact_nodes_at(state, step, u)
        .iter()
        .fold(0.0f64, |m, n| m.max(-n.gap))
}

/// Sets `u` to a rigid vertical translation `dy` of the whole block.
fn rigid_translation(model: &CellModel, u: &mut [f64], dy: f64) {
    u.iter_mut().for_each(|v| *v = 0.0);
    for n in 0..model.mesh.nodes.len() {
        if let Some(d) = model.dofs.direct(n, 1) {
            u[d] = dy;
        }
    }
}
