//! Sliding: after the indentation, the rigid surface is accelerated to −v under the cell and
//! then translated at constant speed, the viscoelastic history carried through; the run stops
//! once steady (the per-period mean of µ_force changes by less than `steady_tolerance` between
//! two periods) or after `max_periods`.
//!
//! Each step moves the surface by the slide increment, a whole number of face elements or a
//! whole fraction of one ([`snapped_increment`]: for whole elements the predictor, the field
//! translated with the surface, [`crate::translation`], is exact for the face; fractions
//! sample the contact force between node positions); a failed step is cut back to half as
//! many elements, a one-element step is first retried in stages ([`solve_in_stages`]), a
//! fractional one halved, and the increment is grown back by doubling after four clean steps. The top load stays
//! constant; the time step is the increment over the current speed. Recorded
//! per step: time, slide distance, contact forces, stored energy (ALLSE: strain + contact
//! springs), cumulative viscous dissipation (ALLCD), interface friction work (ALLFD, zero for a
//! frictionless interface), contact fraction and penetration (from the caller's `observe`);
//! and the external work: the surface's
//! `∫ F_x d(shift)` plus the top load's `∫ P d(−u_top)` (trapezoidal).

use crate::error::FeError;
use crate::friction_estimator::{SlidingHistory, SlidingSample};
use crate::linear_solver::LinearSolver;
use crate::model::CellModel;
use crate::newton::{self, NewtonSettings};
use crate::translation::RowTranslation;

/// Sliding settings (µm, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingSettings {
    /// Sliding speed, µm/s.
    pub speed: f64,
    /// Acceleration time, s (the speed ramps linearly from 0).
    pub acceleration_time: f64,
    /// Surface displacement per step, µm.
    pub slide_increment: f64,
    /// Largest number of periods of constant-speed sliding.
    pub max_periods: usize,
    /// Fewest periods of constant-speed sliding.
    pub min_periods: usize,
    /// Relative change of the per-period µ below which sliding is steady (default 0.005).
    pub steady_tolerance: f64,
    /// Relative residual tolerance (× total load).
    pub relative_tolerance: f64,
    /// Newton settings.
    pub newton: NewtonSettings,
}

/// What a sliding run recorded.
#[derive(Debug, Clone, Default)]
pub struct SlidingReport {
    /// Per-step record (acceleration and constant speed).
    pub history: SlidingHistory,
    /// Index of the first constant-speed sample.
    pub steady_start: usize,
    /// Steps.
    pub steps: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// Newton iterations of the attempts that failed and were cut back.
    pub failed_newton_iterations: usize,
    /// Cut-backs.
    pub cutbacks: usize,
    /// Steady state reached (else stopped at `max_periods`).
    pub steady: bool,
    /// Constant-speed periods slid.
    pub periods: f64,
    /// Per-period mean µ_force after each constant-speed period.
    pub period_mu: Vec<f64>,
    /// Seconds in factorisation and solves.
    pub factorisation_seconds: f64,
    /// Seconds in solves.
    pub solve_seconds: f64,
}

/// The slide increment actually used for a `requested` one (µm) on a contact face of node
/// spacing `spacing` (µm): a whole number of spacings when `requested` is at least one, else
/// the nearest whole fraction `spacing/m` of one.
///
/// Why whole spacings: translating the field by whole node spacings is a re-indexing of the
/// face nodes, so the predictor puts every contact node exactly on the moved surface. A
/// fractional shift interpolates the face row across the contact edges, where the curvature
/// of the deformed face jumps; the interpolant rings (surface B, λ = 11.11 µm, mesh 0.5 µm:
/// gaps off by ±0.01 µm, alternating node by node, 15× the penalty penetration), and the
/// penalty turns that into residuals of four times the load before the first iteration.
///
/// Why fractions below one: the node-to-surface contact force has a component that repeats
/// with every node entering the contact ("cogging", period one spacing). Steps of whole
/// spacings sample it at one phase only and alias it into the mean: surface B at mesh 0.5 µm
/// (six nodes in contact) gives µ_force 0.0263 with one-spacing steps and 0.0269 with a half
/// or a quarter (penalty factor 10; 0.0273 and 0.0274 at factor 100, README). A step of
/// `spacing/m` cycles the surface through m phases relative to the nodes.
pub fn snapped_increment(requested: f64, spacing: f64) -> f64 {
    if !(spacing > 0.0 && requested > 0.0) {
        return requested;
    }
    if requested >= spacing {
        (requested / spacing).round() * spacing
    } else {
        spacing / (spacing / requested).round()
    }
}

/// Newton on the step from the predictor `u`, directly (`stages` = 1) or through `stages`
/// problems `R(u) − (1 − k/stages) R(u_pred) = 0`, k = 1…stages, each started from the last
/// one's solution: the predictor's out-of-balance force is released in equal parts, like a
/// load in load steps. On surface B (λ = 11.11 µm) the friction force building up in the
/// acceleration shears the 500 µm block, and the face must roll over an asperity of 3 µm
/// curvature radius by tenths of a µm per step; a single Newton solve then overshoots into the
/// stiff penalty, where the released parts converge. Iterations and times are summed.
pub fn solve_in_stages(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    matrix: &mut crate::sparse::CscMatrix,
    u: &mut [f64],
    ns: &NewtonSettings,
    stages: usize,
) -> Result<newton::Converged, FeError> {
    if stages <= 1 {
        return newton::solve(model, solver, matrix, u, &[], ns);
    }
    let mut r0 = vec![0.0; u.len()];
    model.evaluate_with(u, &mut r0, None, false)?;
    r0.iter_mut().for_each(|r| *r = -*r);
    let mut total = newton::Converged::default();
    model.residual_offset = Some((r0, 1.0));
    for k in 1..=stages {
        let scale = 1.0 - k as f64 / stages as f64;
        if k == stages {
            model.residual_offset = None;
        } else if let Some(offset) = model.residual_offset.as_mut() {
            offset.1 = scale;
        }
        match newton::solve(model, solver, matrix, u, &[], ns) {
            Ok(c) => {
                total.iterations += c.iterations;
                total.factorisation_seconds += c.factorisation_seconds;
                total.solve_seconds += c.solve_seconds;
                total.residual_norm = c.residual_norm;
                total.evaluation = c.evaluation;
            }
            Err(e) => {
                model.residual_offset = None;
                return Err(e);
            }
        }
    }
    Ok(total)
}

/// Adds the simple shear `u_x += dx (1 − y/H)` of the block (face dragged by `dx` µm, top
/// held) to the free unknowns `u`.
fn add_block_drag(model: &CellModel, u: &mut [f64], dx: f64) {
    let height = model.mesh.height;
    for (node, [_, y]) in model.mesh.nodes.iter().enumerate() {
        if let Some(d) = model.dofs.own(node, 0) {
            u[d] += dx * (1.0 - y / height);
        }
    }
}

/// Whether `ds` is a whole number (≥ 1) of face node spacings.
fn whole_spacings(ds: f64, spacing: f64) -> bool {
    let n = (ds / spacing).round();
    n >= 1.0 && (ds - n * spacing).abs() <= 1e-9 * spacing
}

/// Measures `(contact fraction, penetration depth)` of the cell at `u`.
pub type ContactObserver<'a> = &'a dyn Fn(&CellModel, &[f64]) -> (f64, f64);

/// The state sliding starts from (the end of the indentation).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlidingStart {
    /// Time, s.
    pub time_s: f64,
    /// Stored energy, µm²·MPa.
    pub stored_energy: f64,
    /// Viscous dissipation so far, µm²·MPa.
    pub dissipation: f64,
}

/// Slides the indented cell (free unknowns `u`) at the top load already set in `model`.
pub fn slide(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    mut u: Vec<f64>,
    start: SlidingStart,
    s: &SlidingSettings,
    observe: ContactObserver,
) -> Result<(Vec<f64>, SlidingReport), FeError> {
    let (start_time, initial_stored, initial_dissipation) = (start.time_s, start.stored_energy, start.dissipation);
    if !(s.speed.is_finite() && s.speed > 0.0 && s.slide_increment > 0.0) {
        return Err(FeError::Invalid(
            "sliding needs a positive speed and slide increment".into(),
        ));
    }
    let top = model
        .dofs
        .top_vertical
        .ok_or_else(|| FeError::Invalid("sliding needs the shared-vertical top".into()))?;
    let total = model.load;
    let mut ns = s.newton;
    ns.residual_tolerance = s.relative_tolerance * total;
    // 10⁻⁵ of an element: far below what any output resolves, above the residual floor.
    ns.increment_tolerance = 1e-5 * model.mesh.contact_size;
    let period = model.surface.period();
    let mut matrix = model.matrix();
    let mut report = SlidingReport::default();
    // The Coulomb interface acts from here on; the stick points start where the nodes are.
    model.friction_active = true;
    model.commit_contact(&u);
    // State at the start: evaluate once for the forces and energies.
    let mut r = vec![0.0; u.len()];
    model.dt = 0.0;
    let e0 = model.evaluate(&u, &mut r, None)?;
    let (fraction0, penetration0) = observe(model, &u);
    let stored0 = if initial_stored > 0.0 {
        initial_stored
    } else {
        e0.stored_energy + e0.contact_energy
    };
    let mut sample = SlidingSample {
        time_s: start_time,
        slide_um: 0.0,
        force_x: e0.contact_force[0],
        force_y: e0.contact_force[1],
        stored_energy: stored0,
        viscous_dissipation: initial_dissipation,
        friction_work: 0.0,
        contact_fraction: fraction0,
        penetration_um: penetration0,
        // The start's external work is taken as what it holds stored and dissipated (the
        // caller's indentation: its few load increments do not resolve the stiffening
        // contact's force–displacement path well enough for a trapezoidal work sum).
        external_work: stored0 + initial_dissipation,
        top_displacement_um: u[top],
    };
    report.history.period_um = period;
    report.history.samples.push(sample);
    // Slide distance of the acceleration: v t_acc / 2.
    let acc_distance = 0.5 * s.speed * s.acceleration_time;
    let mut slid = 0.0;
    let mut time = start_time;
    let mut steady_slid = 0.0;
    let translation = RowTranslation::new(&model.mesh);
    let spacing = model.mesh.contact_size;
    let coulomb = model.contact.as_ref().is_some_and(|c| c.friction_coefficient() > 0.0);
    // The part of the last step that the translation did not predict (the drag of the stuck
    // face, the creep of the mean indentation, the approach to steady state), per µm slid.
    let mut unexplained: Option<Vec<f64>> = None;
    let mut record_is_whole = false;
    let mut carried = vec![0.0; u.len()];
    // The current increment: halved on a failed step, doubled back (up to the setting) after
    // four steps in a row that converged at the first attempt.
    let mut increment = s.slide_increment;
    let mut clean_steps = 0;
    let mut next_period_end = if acc_distance > 0.0 { f64::INFINITY } else { period };
    loop {
        let accelerating = slid < acc_distance - 1e-12;
        let mut ds = increment;
        if accelerating {
            ds = ds.min(acc_distance - slid);
        }
        let mut attempts = 0;
        // Stages the step's predictor residual is relaxed in (see `solve_in_stages`).
        let mut stages = 1;
        loop {
            // Time to slide ds: constant speed, or from the ramp s(t) = v t²/(2 t_acc).
            let dt = if slid + ds <= acc_distance + 1e-12 && s.acceleration_time > 0.0 {
                let t_of = |d: f64| (2.0 * d * s.acceleration_time / s.speed).sqrt();
                t_of(slid + ds) - t_of(slid)
            } else {
                ds / s.speed
            };
            model.placement.shift = -(slid + ds);
            model.dt = dt;
            // Predictor: the field translated with the surface (exact in steady sliding) plus
            // the last step's unexplained change, translated and scaled to this increment.
            let mut translated = u.clone();
            translation.translate(&model.mesh, &model.dofs, &u, -ds, &mut translated);
            let mut trial = translated.clone();
            if let Some(rate) = &unexplained {
                translation.translate(&model.mesh, &model.dofs, rate, -ds, &mut carried);
                trial.iter_mut().zip(&carried).for_each(|(t, c)| *t += ds * c);
            } else if coulomb {
                // The first step with a Coulomb interface starts from rest: the face sticks
                // and is dragged with the surface, the block shearing under it.
                trial.copy_from_slice(&u);
                add_block_drag(model, &mut trial, -ds);
            }
            match solve_in_stages(model, solver, &mut matrix, &mut trial, &ns, stages) {
                Ok(c) => {
                    tracing::debug!(
                        slid = slid + ds,
                        ds,
                        iterations = c.iterations,
                        attempts,
                        stages,
                        fx = c.evaluation.contact_force[0],
                        contact = c.evaluation.nodes_in_contact,
                        top = trial[top],
                        "sliding step"
                    );
                    report.newton_iterations += c.iterations;
                    report.factorisation_seconds += c.factorisation_seconds;
                    report.solve_seconds += c.solve_seconds;
                    let ev = c.evaluation;
                    let work = 0.5 * (sample.force_x + ev.contact_force[0]) * (-ds) + total * -(trial[top] - u[top]);
                    // A whole-spacing step's unexplained change is the field's evolution; a
                    // fractional step's also holds the correction of the face row's
                    // interpolation, which belongs to that shift only. So a fractional step
                    // does not replace a whole step's record (but it does replace a
                    // fractional one: on a flat Coulomb interface the first, cut-back steps
                    // carry the drag of the stuck face that the next ones need).
                    let whole = whole_spacings(ds, spacing);
                    if whole || !record_is_whole {
                        record_is_whole = whole;
                        unexplained = Some(trial.iter().zip(&translated).map(|(a, b)| (a - b) / ds).collect());
                    }
                    u = trial;
                    model.commit_history();
                    model.commit_contact(&u);
                    slid += ds;
                    time += dt;
                    let (fraction, penetration) = observe(model, &u);
                    sample = SlidingSample {
                        time_s: time,
                        slide_um: slid,
                        force_x: ev.contact_force[0],
                        force_y: ev.contact_force[1],
                        stored_energy: ev.stored_energy + ev.contact_energy,
                        viscous_dissipation: sample.viscous_dissipation + ev.dissipation,
                        friction_work: model.friction_work,
                        contact_fraction: fraction,
                        penetration_um: penetration,
                        external_work: sample.external_work + work,
                        top_displacement_um: u[top],
                    };
                    report.history.samples.push(sample);
                    report.steps += 1;
                    if attempts > 0 {
                        increment = ds;
                        clean_steps = 0;
                    } else {
                        clean_steps += 1;
                        if clean_steps >= 4 && increment < s.slide_increment {
                            increment = (2.0 * increment).min(s.slide_increment);
                            clean_steps = 0;
                        }
                    }
                    break;
                }
                Err(e) => {
                    tracing::debug!(slid, ds, stages, error = %e, "sliding step failed");
                    if let FeError::NotConverged { iterations, .. } = e {
                        report.failed_newton_iterations += iterations;
                    }
                    attempts += 1;
                    report.cutbacks += 1;
                    if attempts > 9 {
                        return Err(FeError::StepFailed {
                            procedure: "sliding".into(),
                            load_factor: slid / period,
                            cutbacks: report.cutbacks,
                            last_error: e.to_string(),
                        });
                    }
                    // Cut back to whole spacings while there are two or more (the predictor
                    // stays exact); a single spacing is first relaxed in 2 and 4 stages; only
                    // then does the increment go below a spacing.
                    let (whole, spacings) = (whole_spacings(ds, spacing), (ds / spacing).round());
                    if whole && spacings >= 2.0 {
                        ds = (0.5 * spacings).floor() * spacing;
                        stages = 1;
                    } else if whole && stages < 4 {
                        stages *= 2;
                    } else {
                        ds *= 0.5;
                        stages = 1;
                    }
                }
            }
        }
        if accelerating && slid >= acc_distance - 1e-12 {
            report.steady_start = report.history.samples.len() - 1;
            steady_slid = slid;
            next_period_end = slid + period;
        }
        if !accelerating && slid >= next_period_end - 1e-9 {
            let mu = report.history.last_period_force_mu().unwrap_or(0.0);
            report.period_mu.push(mu);
            let k = report.period_mu.len();
            tracing::info!(period = k, mu, "sliding period");
            if k >= s.min_periods.max(2) {
                let prev = report.period_mu[k - 2];
                if (mu - prev).abs() <= s.steady_tolerance * mu.abs() + 1e-6 {
                    report.steady = true;
                    break;
                }
            }
            if k >= s.max_periods {
                break;
            }
            next_period_end += period;
        }
    }
    report.periods = (slid - steady_slid) / period;
    Ok((u, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn increments_snap_to_whole_face_spacings_or_fractions() {
        let h = 11.11 / 23.0;
        assert!((snapped_increment(2.0, 0.25) - 2.0).abs() < 1e-15);
        assert!((snapped_increment(2.1, 0.25) - 2.0).abs() < 1e-12);
        assert!((snapped_increment(2.2, 0.25) - 2.25).abs() < 1e-12);
        // Below one spacing: the nearest whole fraction (B's λ/50 on a 0.5 µm mesh: h/2).
        assert!((snapped_increment(11.11 / 50.0, h) - 0.5 * h).abs() < 1e-15);
        assert!((snapped_increment(0.4, h) - h).abs() < 1e-15);
        assert!((snapped_increment(0.1, 0.25) - 0.25 / 3.0).abs() < 1e-15);
        assert!(whole_spacings(3.0 * h, h) && !whole_spacings(0.5 * h, h) && !whole_spacings(1.5 * h, h));
    }
}
