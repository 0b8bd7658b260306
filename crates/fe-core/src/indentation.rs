//! Static indentation: press the cell onto the rigid surface until the top carries the mean
//! pressure `p` (total load `P = p·W`).
//!
//! 0. **Direct attempt**: the full load from a rigid translation by the estimated depth; if
//!    Newton converges within a few iterations, that is the answer.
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
use crate::newton::{self, Converged, NewtonSettings};
use crate::sparse::CscMatrix;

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
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IndentationReport {
    /// Converged load increments (including the contact search solves).
    pub steps: usize,
    /// Newton iterations (linear solves) in all.
    pub newton_iterations: usize,
    /// Cut-backs taken.
    pub cutbacks: usize,
    /// Augmentation loops done.
    pub augmentations: usize,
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
        self.factorisation_seconds += c.factorisation_seconds;
        self.solve_seconds += c.solve_seconds;
    }
}

/// Indents the cell to mean pressure `pressure` (MPa); returns the free unknowns.
pub fn indent(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    pressure: f64,
    settings: &IndentationSettings,
) -> Result<(Vec<f64>, IndentationReport), FeError> {
    let top = model
        .dofs
        .top_vertical
        .ok_or_else(|| FeError::Invalid("indentation needs the shared-vertical top condition".into()))?;
    if !(pressure.is_finite() && pressure > 0.0) {
        return Err(FeError::Invalid(format!(
            "pressure must be positive, got {pressure} MPa"
        )));
    }
    let assembly_before = model.assembly_seconds;
    model.friction_active = false;
    let total = pressure * model.mesh.width;
    let mut ns = settings.newton;
    ns.residual_tolerance = settings.relative_tolerance * total;
    ns.increment_tolerance = 1e-7 * model.mesh.contact_size;
    let mut report = IndentationReport::default();
    let mut matrix = model.matrix();
    let n = model.size();

    // 1. Find contact under displacement control.
    let (g, k) = (model.law.instantaneous_shear_modulus(), model.law.bulk_modulus());
    let column = pressure * model.mesh.height / (k + 4.0 * g / 3.0);
    let westergaard = 2.0 * pressure * model.mesh.width / (std::f64::consts::PI * model.law.plane_strain_modulus());
    let estimate = column + westergaard.min(model.surface.peak_to_valley());

    // 0. Direct attempt: the full load from the rigid translation by the estimated depth. The
    //    energy line search keeps each step a descent step; when it fails (within a few
    //    iterations), the stepped procedure below starts afresh.
    if settings.direct_attempt_iterations > 0 {
        let mut u = vec![0.0; n];
        rigid_translation(model, &mut u, -estimate);
        model.load = total;
        model.dt = settings.duration_s;
        let mut direct = ns;
        direct.max_iterations = settings.direct_attempt_iterations;
        match newton::solve(model, solver, &mut matrix, &mut u, &[], &direct) {
            Ok(c) => {
                report.add(&c);
                report.steps = 1;
                report.external_work = 0.5 * total * -u[top];
                report.dissipation = c.evaluation.dissipation;
                model.commit_history();
                model.commit_contact(&u);
                return finish(model, solver, &mut matrix, u, report, &ns, assembly_before);
            }
            Err(e) => {
                report.newton_iterations += settings.direct_attempt_iterations;
                tracing::debug!(error = %e, "direct attempt failed, stepping the load");
            }
        }
    }
    let mut delta = 0.02 * estimate;
    model.load = 0.0;
    model.dt = 0.05 * settings.duration_s;
    let mut u = vec![0.0; n];
    let mut reaction = 0.0;
    for attempt in 0..40 {
        rigid_translation(model, &mut u, -delta);
        let c = newton::solve(model, solver, &mut matrix, &mut u, &[top], &ns);
        let mut r = vec![0.0; n];
        match c {
            Ok(c) => {
                report.add(&c);
                model.evaluate(&u, &mut r, None)?;
                reaction = -r[top];
                tracing::debug!(attempt, delta, reaction, "contact search");
                if reaction >= total {
                    delta *= 0.5;
                } else if reaction <= 1e-6 * total {
                    delta *= 2.0;
                } else {
                    report.steps += 1;
                    report.external_work = 0.5 * reaction * -u[top];
                    report.dissipation = c.evaluation.dissipation;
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
    model.commit_history();
    model.commit_contact(&u);

    // 2. Force control from the reaction found to the full load.
    let mut factor = reaction / total;
    let mut increment = (1.0 - factor) / settings.initial_increments.max(1) as f64;
    while factor < 1.0 {
        let target = (factor + increment).min(1.0);
        model.load = target * total;
        model.dt = (target - factor) * settings.duration_s;
        let mut trial = u.clone();
        match newton::solve(model, solver, &mut matrix, &mut trial, &[], &ns) {
            Ok(c) => {
                report.add(&c);
                report.steps += 1;
                report.external_work += 0.5 * (factor + target) * total * -(trial[top] - u[top]);
                report.dissipation += c.evaluation.dissipation;
                u = trial;
                model.commit_history();
                model.commit_contact(&u);
                factor = target;
                if c.iterations <= 6 {
                    increment *= 1.5;
                }
            }
            Err(e) => {
                report.cutbacks += 1;
                increment *= 0.5;
                if report.cutbacks > settings.max_cutbacks {
                    return Err(FeError::StepFailed {
                        procedure: "indentation".into(),
                        load_factor: factor,
                        cutbacks: report.cutbacks,
                        last_error: e.to_string(),
                    });
                }
            }
        }
    }

    finish(model, solver, &mut matrix, u, report, &ns, assembly_before)
}

/// Augmented-Lagrange loops (if the law augments) and the final report.
fn finish(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    matrix: &mut CscMatrix,
    mut u: Vec<f64>,
    mut report: IndentationReport,
    ns: &NewtonSettings,
    assembly_before: f64,
) -> Result<(Vec<f64>, IndentationReport), FeError> {
    // 3. Augmented Lagrange: Uzawa loops until the penetration meets the tolerance and the
    //    multipliers have settled (relative change below MULTIPLIER_TOLERANCE), so that the
    //    answer does not depend on the penalty.
    report.max_penetration = max_penetration(model, &u);
    // Augmentation changes the contact forces at a fixed load: an instantaneous response.
    model.dt = 0.0;
    if let Some(tol) = model.contact.as_deref().and_then(|c| c.penetration_tolerance()) {
        let max_aug = model.contact.as_deref().map_or(0, |c| c.max_augmentations());
        loop {
            if report.augmentations >= max_aug {
                tracing::warn!(
                    penetration = report.max_penetration,
                    tolerance = tol,
                    "augmented Lagrange stopped at its loop limit"
                );
                break;
            }
            let (_, change) = model.augment(&u);
            let before = u.clone();
            let conv = newton::solve(model, solver, matrix, &mut u, &[], ns)?;
            report.add(&conv);
            if let Some(top) = model.dofs.top_vertical {
                report.external_work += model.load * -(u[top] - before[top]);
            }
            report.augmentations += 1;
            report.max_penetration = max_penetration(model, &u);
            if report.max_penetration <= tol && change <= MULTIPLIER_TOLERANCE {
                break;
            }
        }
        model.commit_history();
        model.commit_contact(&u);
    }
    if let Some(top) = model.dofs.top_vertical {
        report.top_displacement = u[top];
    }
    let mut r = vec![0.0; u.len()];
    let ev = model.evaluate(&u, &mut r, None)?;
    report.stored_energy = ev.stored_energy + ev.contact_energy;
    report.assembly_seconds = model.assembly_seconds - assembly_before;
    Ok((u, report))
}
/// Largest penetration (µm, ≥ 0) over the contact face at `u`.
pub fn max_penetration(model: &CellModel, u: &[f64]) -> f64 {
    model.contact_nodes(u).iter().fold(0.0f64, |m, n| m.max(-n.gap))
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
