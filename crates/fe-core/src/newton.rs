//! A small Newton–Raphson solver with backtracking line search, owned by hysfric.
//!
//! Convergence needs both the residual norm `‖R‖₂ ≤ residual_tolerance` and the last
//! increment `‖Δu‖∞ ≤ increment_tolerance` (or a residual a thousand times below its
//! tolerance, or an increment at round-off level with the residual within 100× its tolerance).
//!
//! Line search, two levels:
//! * always: the step is halved while the trial state cannot be evaluated (an inverted
//!   element, a non-finite residual), up to `max_line_search` times;
//! * `armijo = true`: also while `‖R(u + αΔu)‖ > (1 − α/4)‖R(u)‖`, keeping the best trial.
//!   Off by default: with contact, a full Newton step that brings new nodes into contact
//!   raises the residual for one iteration and then converges quadratically, where a
//!   residual-decrease line search creeps the contact edge forward one node per iteration.
//!
//! No hidden damping; one `debug` log row per iteration.

use std::time::Instant;

use crate::error::FeError;
use crate::linear_solver::LinearSolver;
use crate::model::{CellModel, Evaluation};
use crate::sparse::CscMatrix;

/// Newton settings; every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Iteration cap (default 25).
    pub max_iterations: usize,
    /// Absolute residual tolerance, µm·MPa (default 1e-9; callers scale it by the load).
    pub residual_tolerance: f64,
    /// Absolute increment tolerance, µm (default 1e-9).
    pub increment_tolerance: f64,
    /// Largest number of step halvings in the line search (default 8).
    pub max_line_search: usize,
    /// Residual-decrease (Armijo) line search (default off, see the module docs).
    pub armijo: bool,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            max_iterations: 25,
            residual_tolerance: 1e-9,
            increment_tolerance: 1e-9,
            max_line_search: 8,
            armijo: false,
        }
    }
}

/// A converged Newton solve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[must_use]
pub struct Converged {
    /// Iterations (linear solves) used.
    pub iterations: usize,
    /// Final residual norm, µm·MPa.
    pub residual_norm: f64,
    /// Energies and forces at the solution.
    pub evaluation: Evaluation,
    /// Seconds in factorisations.
    pub factorisation_seconds: f64,
    /// Seconds in triangular solves.
    pub solve_seconds: f64,
}

/// Residual with the prescribed unknowns zeroed (their reactions are not residuals).
fn masked_norm(r: &[f64], prescribed: &[usize]) -> f64 {
    let mut s: f64 = r.iter().map(|x| x * x).sum();
    for &p in prescribed {
        s -= r[p] * r[p];
    }
    s.max(0.0).sqrt()
}

/// Solves `R(u) = 0` from the initial guess in `u` (overwritten with the solution).
/// `prescribed` unknowns keep their value in `u` (Dirichlet).
pub fn solve(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    matrix: &mut CscMatrix,
    u: &mut [f64],
    prescribed: &[usize],
    settings: &NewtonSettings,
) -> Result<Converged, FeError> {
    let n = u.len();
    let mut r = vec![0.0; n];
    let mut r_trial = vec![0.0; n];
    let mut du = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut u_trial = vec![0.0; n];
    let mut stats = Converged::default();
    let mut eval = model.evaluate(u, &mut r, Some(matrix))?;
    let mut res = masked_norm(&r, prescribed);
    let mut inc = f64::INFINITY;
    for it in 0..=settings.max_iterations {
        let done = (res <= settings.residual_tolerance
            && (inc <= settings.increment_tolerance || res <= 1e-3 * settings.residual_tolerance))
            || (inc <= 1e-6 * settings.increment_tolerance && res <= 1e2 * settings.residual_tolerance);
        tracing::debug!(iteration = it, residual = res, increment = inc, "newton");
        if done || (it > 0 && res == 0.0) {
            stats.iterations = it;
            stats.residual_norm = res;
            stats.evaluation = eval;
            return Ok(stats);
        }
        if it == settings.max_iterations {
            break;
        }
        for &p in prescribed {
            matrix.constrain(p);
        }
        for i in 0..n {
            rhs[i] = -r[i];
        }
        for &p in prescribed {
            rhs[p] = 0.0;
        }
        let t0 = Instant::now();
        solver.factorize(matrix)?;
        let t1 = Instant::now();
        solver.solve(&rhs, &mut du)?;
        stats.factorisation_seconds += (t1 - t0).as_secs_f64();
        stats.solve_seconds += t1.elapsed().as_secs_f64();
        // Backtracking line search on ‖R‖.
        let mut alpha = 1.0;
        let mut best: Option<(f64, f64)> = None;
        for ls in 0..=settings.max_line_search {
            for i in 0..n {
                u_trial[i] = u[i] + alpha * du[i];
            }
            let trial = model.evaluate(&u_trial, &mut r_trial, None);
            if trial.is_ok() {
                let res_trial = masked_norm(&r_trial, prescribed);
                if res_trial.is_finite() {
                    if best.is_none_or(|(_, b)| res_trial < b) {
                        best = Some((alpha, res_trial));
                    }
                    if !settings.armijo
                        || res_trial <= (1.0 - 0.25 * alpha) * res
                        || res_trial <= settings.residual_tolerance
                    {
                        best = Some((alpha, res_trial));
                        break;
                    }
                }
            }
            if ls < settings.max_line_search {
                alpha *= 0.5;
            }
        }
        let Some((alpha, _)) = best else {
            return Err(FeError::NotConverged {
                iterations: it + 1,
                residual_norm: res,
                increment_norm: inc,
            });
        };
        for i in 0..n {
            u[i] += alpha * du[i];
        }
        inc = alpha * du.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        eval = model.evaluate(u, &mut r, Some(matrix))?;
        res = masked_norm(&r, prescribed);
    }
    Err(FeError::NotConverged {
        iterations: settings.max_iterations,
        residual_norm: res,
        increment_norm: inc,
    })
}
