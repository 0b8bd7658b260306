//! Sliding: after the indentation, the rigid surface is accelerated to −v under the cell and
//! then translated at constant speed, the viscoelastic history carried through; the run stops
//! once steady (the per-period mean of µ_force changes by less than `steady_tolerance` between
//! two periods) or after `max_periods`.
//!
//! Each step moves the surface by the slide increment (cut back by halves when Newton fails,
//! and grown back by doubling after four clean steps; the predictor is the field translated with
//! the surface, [`crate::translation`])
//! at the constant top load; the time step is the increment over the current speed. Recorded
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
    /// Cut-backs.
    pub cutbacks: usize,
    /// Steady state reached (else stopped at `max_periods`).
    pub steady: bool,
    /// Constant-speed periods slid.
    pub periods: f64,
    /// External work of the whole sliding phase, µm²·MPa.
    pub external_work: f64,
    /// Per-period mean µ_force after each constant-speed period.
    pub period_mu: Vec<f64>,
    /// Seconds in factorisation and solves.
    pub factorisation_seconds: f64,
    /// Seconds in solves.
    pub solve_seconds: f64,
}

fn mean_mu(samples: &[SlidingSample]) -> f64 {
    let (mut fx, mut fy) = (0.0, 0.0);
    for w in samples.windows(2) {
        let ds = (w[1].slide_um - w[0].slide_um).abs();
        fx += 0.5 * (w[0].force_x + w[1].force_x) * ds;
        fy += 0.5 * (w[0].force_y + w[1].force_y) * ds;
    }
    if fy != 0.0 {
        -fx / fy
    } else {
        0.0
    }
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
    let mut sample = SlidingSample {
        time_s: start_time,
        slide_um: 0.0,
        force_x: e0.contact_force[0],
        force_y: e0.contact_force[1],
        stored_energy: if initial_stored > 0.0 {
            initial_stored
        } else {
            e0.stored_energy + e0.contact_energy
        },
        viscous_dissipation: initial_dissipation,
        friction_work: 0.0,
        contact_fraction: fraction0,
        penetration_um: penetration0,
    };
    report.history.period_um = period;
    report.history.samples.push(sample);
    // Slide distance of the acceleration: v t_acc / 2.
    let acc_distance = 0.5 * s.speed * s.acceleration_time;
    let mut slid = 0.0;
    let mut time = start_time;
    let mut steady_slid = 0.0;
    let translation = RowTranslation::new(&model.mesh);
    // The part of the last step that the translation did not predict (the drag of the stuck
    // face, the creep of the mean indentation, the approach to steady state), per µm slid.
    let mut unexplained: Option<Vec<f64>> = None;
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
            }
            match newton::solve(model, solver, &mut matrix, &mut trial, &[], &ns) {
                Ok(c) => {
                    report.newton_iterations += c.iterations;
                    report.factorisation_seconds += c.factorisation_seconds;
                    report.solve_seconds += c.solve_seconds;
                    let ev = c.evaluation;
                    let work = 0.5 * (sample.force_x + ev.contact_force[0]) * (-ds) + total * -(trial[top] - u[top]);
                    report.external_work += work;
                    unexplained = Some(trial.iter().zip(&translated).map(|(a, b)| (a - b) / ds).collect());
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
                    attempts += 1;
                    report.cutbacks += 1;
                    if attempts > 6 {
                        return Err(FeError::StepFailed {
                            procedure: "sliding".into(),
                            load_factor: slid / period,
                            cutbacks: report.cutbacks,
                            last_error: e.to_string(),
                        });
                    }
                    ds *= 0.5;
                }
            }
        }
        if accelerating && slid >= acc_distance - 1e-12 {
            report.steady_start = report.history.samples.len() - 1;
            steady_slid = slid;
            next_period_end = slid + period;
        }
        if !accelerating && slid >= next_period_end - 1e-9 {
            let start = report
                .history
                .samples
                .iter()
                .position(|x| x.slide_um >= next_period_end - period - 1e-9)
                .unwrap_or(0);
            let mu = mean_mu(&report.history.samples[start..]);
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
