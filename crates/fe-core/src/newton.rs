//! A small Newton–Raphson solver with backtracking line search, owned by hysfric.
//!
//! Convergence needs both the residual norm `‖R‖₂ ≤ residual_tolerance` and the last
//! increment `‖Δu‖∞ ≤ increment_tolerance` (or a residual a thousand times below its
//! tolerance, or an increment below a tenth of its tolerance with the residual within 100× its tolerance).
//! After a full step the increment test uses the error left after the step instead of the
//! step itself: with `ρ = ‖R_k‖/‖R_{k−1}‖ < 1` the contraction of the last step, the error
//! left is `‖Δu‖∞ ρ/(1 − ρ)` when the error falls with the residual (the geometric tail of a
//! linear rate ρ; ≈ `‖Δu‖∞ ρ` in the quadratic region). A Newton solve in its quadratic
//! region thus stops one iteration earlier, once the last step has met both tests; a slow
//! one (ρ > 1/2) is held to a tighter increment than before.
//!
//! Line search ([`LineSearch`]): the step is always halved while the trial state cannot be
//! evaluated (an inverted element, a non-finite residual), up to `max_line_search` times. On
//! top of that:
//! * `Energy` (default): backtrack until the total potential decreases,
//!   `Π(u + αΔu) ≤ Π(u) + 10⁻⁴ α R·Δu` (Armijo on the energy). The Newton direction of a
//!   symmetric positive-definite tangent is a descent direction of Π, and a step that brings
//!   new nodes into contact raises the residual but hardly the energy, so full steps are kept
//!   where a residual test would creep the contact edge forward one node per iteration.
//! * `Residual`: backtrack until `‖R(u + αΔu)‖ ≤ (1 − α/4)‖R(u)‖`, keeping the best trial.
//! * `None`: full Newton steps.
//!
//! Under a top load (the shared top displacement free), a trial that opens every contact node
//! of a state in contact is rejected like an unevaluable one: the cell would float, and the
//! next tangent would be singular in its vertical motion.
//!
//! Chord steps ([`NewtonSettings::chord_contraction`]). In the quadratic region the tangent
//! hardly changes over the last step (`‖Δu‖` is a few 10⁻⁴ of an element), and the step after
//! it reaches the tolerance with the factorisation it already has: a chord (modified Newton)
//! step contracts like `‖K_{k−1}⁻¹ (K_k − K_{k−1})‖ = O(‖Δu_{k−1}‖)`. Such a step is taken at
//! full length, its trial evaluated without a tangent, and accepted when it halves the
//! residual (and, under a top load, keeps some contact); otherwise, and whenever the next step
//! is not a chord step, the tangent is assembled at the iterate (a pass of its own after an
//! accepted chord step) and factorised as in plain Newton. A chord step that itself
//! contracted 100-fold may be followed by another on the same factorisation. The increment
//! test is the same (the error left after a full step at the contraction it showed).
//!
//! The last trial without its tangent. A full step whose residual, extrapolated at the last
//! step's quadratic rate (`‖R_k‖³/‖R_{k−1}‖²`), would be a tenth of the tolerance most likely
//! ends the solve, and its trial's tangent would never be used: its full-length trial is
//! evaluated without the tangent (a stress-only pass, about 0.6 of one with the tangent on the
//! default scene). Should it not end the solve, the tangent is assembled at that iterate as after
//! a chord step (or a chord step taken from it). The iterates are the same bits either way,
//! since the residual does not depend on whether the tangent was assembled with it.
//!
//! No hidden damping; one `debug` log row per iteration.

use std::time::Instant;

use crate::error::FeError;
use crate::linear_solver::{relative_residual, LinearSolver};
use crate::model::{CellModel, Evaluation};
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};

/// A nonlinear system Newton can solve: its residual, tangent and potential at a trial point.
pub trait NonlinearSystem {
    /// Residual (and tangent, with the system's pattern) at `u`; `energies = false` lets the
    /// system skip what only a converged state needs (see [`CellModel::evaluate`]).
    fn evaluate(
        &mut self,
        u: &[f64],
        residual: &mut [f64],
        tangent: Option<&mut CscMatrix>,
        energies: bool,
    ) -> Result<Evaluation, FeError>;
    /// `last` (the evaluation that was the system's last, without energies) with its energies,
    /// when the system can book them without evaluating again; `None` (the default): Newton
    /// evaluates at the solution with `energies = true`.
    fn book_energies(&mut self, _last: &Evaluation) -> Option<Evaluation> {
        None
    }
    /// Whether the residual is the gradient of [`Evaluation::potential`] (else an energy line
    /// search falls back to the residual test).
    fn has_potential(&self) -> bool;
    /// Whether a load drives the system with the unknowns in `prescribed` held (then a trial
    /// that loses every contact is rejected).
    fn force_controlled(&self, prescribed: &[usize]) -> bool;
}

/// One step of the cell: the model evaluated from a committed state under the step's loads.
pub struct CellStep<'m, 'a> {
    /// The model.
    pub model: &'m mut CellModel,
    /// The committed state (its trial history is written by every evaluation).
    pub state: &'m mut CellState,
    /// The step's loads.
    pub load: StepLoad<'a>,
}

impl NonlinearSystem for CellStep<'_, '_> {
    fn evaluate(
        &mut self,
        u: &[f64],
        residual: &mut [f64],
        tangent: Option<&mut CscMatrix>,
        energies: bool,
    ) -> Result<Evaluation, FeError> {
        self.model
            .evaluate(self.state, &self.load, u, residual, tangent, energies)
    }

    fn book_energies(&mut self, last: &Evaluation) -> Option<Evaluation> {
        self.model.book_energies(self.state, &self.load, last)
    }

    fn has_potential(&self) -> bool {
        // A Coulomb interface has no potential.
        !self.model.coulomb(&self.load)
    }

    fn force_controlled(&self, prescribed: &[usize]) -> bool {
        self.model.dofs.top_vertical.is_some_and(|t| !prescribed.contains(&t)) && self.load.load != 0.0
    }
}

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
    /// Line search (default `Energy`).
    pub line_search: LineSearch,
    /// Chord steps (see the module docs): after a full step with `‖R_k‖ ≤ chord_contraction
    /// ‖R_{k−1}‖`, when `chord_contraction ‖R_k‖` is within the residual tolerance, the next
    /// step reuses the last factorisation and its trial is evaluated without a tangent
    /// (default 0.01; 0: every step factorises the tangent at its own iterate).
    pub chord_contraction: f64,
    /// A step that the line search shortens below this length ends the solve as not
    /// converged (default 0: never). For a solve that is only worth finishing from within
    /// Newton's region of convergence, such as the indentation's direct attempt at the full
    /// load.
    pub min_step_length: f64,
    /// Evaluate without its tangent the full-step trial of a step that most likely ends the
    /// solve (see the module docs; default true). The iterates are the same either way.
    pub tangent_free_last_trial: bool,
}

/// Which test a Newton step must pass (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineSearch {
    /// Armijo decrease of the total potential.
    #[default]
    Energy,
    /// Decrease of the residual norm.
    Residual,
    /// Full steps (halved only when a trial state cannot be evaluated).
    None,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            max_iterations: 25,
            residual_tolerance: 1e-9,
            increment_tolerance: 1e-9,
            max_line_search: 8,
            line_search: LineSearch::Energy,
            chord_contraction: 0.01,
            min_step_length: 0.0,
            tangent_free_last_trial: true,
        }
    }
}

/// A converged Newton solve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[must_use]
pub struct Converged {
    /// Iterations (linear solves) used.
    pub iterations: usize,
    /// Of these, chord steps: solves with the factorisation of an earlier iterate's tangent.
    pub chord_iterations: usize,
    /// Full steps whose trial was evaluated without its tangent, since it most likely ended
    /// the solve (module docs).
    pub tangent_free_trials: usize,
    /// Final residual norm, µm·MPa.
    pub residual_norm: f64,
    /// Energies and forces at the solution.
    pub evaluation: Evaluation,
    /// Seconds in factorisations.
    pub factorisation_seconds: f64,
    /// Seconds in triangular solves.
    pub solve_seconds: f64,
    /// Accepted with the residual above its tolerance: the increment had stalled below a
    /// tenth of its tolerance with the residual within 100× of its own (the module docs'
    /// third test). Procedures count these and the run reports them.
    pub loose: bool,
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
    system: &mut dyn NonlinearSystem,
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
    // Without a potential (a Coulomb interface) there is no energy line search.
    let line_search = match settings.line_search {
        LineSearch::Energy if !system.has_potential() => LineSearch::Residual,
        other => other,
    };
    let mut eval = system.evaluate(u, &mut r, Some(matrix), false)?;
    let force_controlled = system.force_controlled(prescribed);
    let mut res = masked_norm(&r, prescribed);
    let mut res_before = f64::INFINITY;
    let mut inc = f64::INFINITY;
    let mut step_length = 0.0;
    // Whether `matrix` holds the tangent at `u` (false after a chord step), and whether the
    // solver holds a factorisation a chord step may reuse.
    let (mut tangent_at_u, mut factorised) = (true, false);
    for it in 0..=settings.max_iterations {
        // The error left after a full step (module docs).
        let rho = res / res_before;
        let left = if step_length == 1.0 && rho < 1.0 {
            inc * rho / (1.0 - rho)
        } else {
            inc
        };
        let done = (res <= settings.residual_tolerance
            && (left <= settings.increment_tolerance || res <= 1e-3 * settings.residual_tolerance))
            || (inc <= 0.1 * settings.increment_tolerance && res <= 1e2 * settings.residual_tolerance);
        tracing::debug!(
            iteration = it,
            residual = res,
            increment = inc,
            alpha = step_length,
            contact = eval.nodes_in_contact,
            "newton"
        );
        if done || (it > 0 && res == 0.0) {
            if !eval.has_energies {
                // The iterations skipped the energies: book them at the solution (from the
                // last evaluation, which was at `u`, when the system can).
                eval = match system.book_energies(&eval) {
                    Some(booked) => booked,
                    None => system.evaluate(u, &mut r_trial, None, true)?,
                };
            }
            stats.iterations = it;
            stats.residual_norm = res;
            stats.loose = res > settings.residual_tolerance;
            stats.evaluation = eval;
            return Ok(stats);
        }
        if it == settings.max_iterations {
            break;
        }
        // A chord step where the last full step contracted by the chord's rate, and that rate
        // would bring the residual within its tolerance (else the chord is a wasted pass).
        let chord_rate = settings.chord_contraction;
        if factorised
            && step_length == 1.0
            && res <= chord_rate * res_before
            && chord_rate * res <= settings.residual_tolerance
        {
            let chord = ChordStep {
                prescribed,
                force_controlled,
                start: &eval,
                residual_norm: res,
            };
            if let Some((trial, res_trial)) = chord.run(
                system,
                solver,
                u,
                &r,
                &mut du,
                &mut rhs,
                &mut u_trial,
                &mut r_trial,
                &mut stats,
            ) {
                u.copy_from_slice(&u_trial);
                std::mem::swap(&mut r, &mut r_trial);
                step_length = 1.0;
                inc = du.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                eval = trial;
                res_before = res;
                res = res_trial;
                tangent_at_u = false;
                stats.chord_iterations += 1;
                continue;
            }
        }
        if !tangent_at_u {
            tracing::debug!("newton tangent assembled at the iterate");
            eval = system.evaluate(u, &mut r, Some(matrix), false)?;
        }
        direction(solver, matrix, &r, prescribed, &mut du, &mut rhs, &mut stats)?;
        factorised = true;
        let search = LineSearchRun {
            kind: line_search,
            settings,
            prescribed,
            force_controlled,
            start: &eval,
            residual_norm: res,
            last_trial: settings.tangent_free_last_trial
                && ends_the_solve(res, res_before, step_length, settings.residual_tolerance),
        };
        let Some((alpha, trial, res_trial, with_tangent)) =
            search.run(system, matrix, u, &du, &r, &mut u_trial, &mut r_trial)?
        else {
            return Err(FeError::NotConverged {
                iterations: it + 1,
                residual_norm: res,
                increment_norm: inc,
            });
        };
        if alpha < settings.min_step_length {
            // The shortened step is not taken: the error describes the iterate `u` left.
            return Err(FeError::NotConverged {
                iterations: it + 1,
                residual_norm: res,
                increment_norm: inc,
            });
        }
        u.copy_from_slice(&u_trial);
        std::mem::swap(&mut r, &mut r_trial);
        step_length = alpha;
        inc = alpha * du.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        eval = trial;
        res_before = res;
        res = res_trial;
        tangent_at_u = with_tangent;
        stats.tangent_free_trials += usize::from(!with_tangent);
    }
    Err(FeError::NotConverged {
        iterations: settings.max_iterations,
        residual_norm: res,
        increment_norm: inc,
    })
}

/// Whether a full step from a residual `res` after `res_before` (and a last step of length
/// `step_length`) most likely ends the solve: the last step's quadratic rate,
/// `res (res/res_before)²`, brings it to a tenth of the tolerance (module docs).
fn ends_the_solve(res: f64, res_before: f64, step_length: f64, tolerance: f64) -> bool {
    step_length == 1.0 && res < res_before && res * (res / res_before).powi(2) <= 0.1 * tolerance
}

/// The Newton direction `K du = −R` (prescribed unknowns held), timed into `stats`.
fn direction(
    solver: &mut dyn LinearSolver,
    matrix: &mut CscMatrix,
    r: &[f64],
    prescribed: &[usize],
    du: &mut [f64],
    rhs: &mut [f64],
    stats: &mut Converged,
) -> Result<(), FeError> {
    for &p in prescribed {
        matrix.constrain(p);
    }
    newton_rhs(r, prescribed, rhs);
    let t0 = Instant::now();
    solver.factorize(matrix)?;
    let t1 = Instant::now();
    solver.solve(rhs, du)?;
    stats.factorisation_seconds += (t1 - t0).as_secs_f64();
    stats.solve_seconds += t1.elapsed().as_secs_f64();
    if tracing::enabled!(tracing::Level::DEBUG) {
        let lin = relative_residual(matrix, rhs, du);
        let slope: f64 = r.iter().zip(du.iter()).map(|(a, b)| a * b).sum();
        tracing::debug!(linear_residual = lin, slope, "newton direction");
    }
    Ok(())
}

/// The Newton right-hand side `−R` with the prescribed unknowns held (zero).
fn newton_rhs(r: &[f64], prescribed: &[usize], rhs: &mut [f64]) {
    rhs.iter_mut().zip(r).for_each(|(b, v)| *b = -v);
    for &p in prescribed {
        rhs[p] = 0.0;
    }
}

/// Whether `trial` opens every contact node of the state `start`, under a top load (module
/// docs: such a trial is rejected).
fn loses_contact(force_controlled: bool, start: &Evaluation, trial: &Evaluation) -> bool {
    force_controlled && start.nodes_in_contact > 0 && trial.nodes_in_contact == 0
}

/// One chord step from the iterate whose evaluation is `start` (see the module docs).
struct ChordStep<'a> {
    prescribed: &'a [usize],
    force_controlled: bool,
    start: &'a Evaluation,
    residual_norm: f64,
}

impl ChordStep<'_> {
    /// Solves `K du = −R` with the solver's last factorisation and evaluates `u + du` without a
    /// tangent, leaving it in `u_trial` and its residual in `r_trial`; returns the trial when it
    /// halves the residual without losing every contact, else `None` (also when the solve or
    /// the evaluation fails; `r_trial`, the trial history and `du` are then scratch).
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        system: &mut dyn NonlinearSystem,
        solver: &mut dyn LinearSolver,
        u: &[f64],
        r: &[f64],
        du: &mut [f64],
        rhs: &mut [f64],
        u_trial: &mut [f64],
        r_trial: &mut [f64],
        stats: &mut Converged,
    ) -> Option<(Evaluation, f64)> {
        newton_rhs(r, self.prescribed, rhs);
        let t0 = Instant::now();
        let solved = solver.solve(rhs, du);
        stats.solve_seconds += t0.elapsed().as_secs_f64();
        if solved.is_err() {
            // An iterative solver may miss its tolerance on this right-hand side: plain Newton
            // goes on from `u`.
            return None;
        }
        for i in 0..u.len() {
            u_trial[i] = u[i] + du[i];
        }
        let trial = system.evaluate(u_trial, r_trial, None, false).ok()?;
        let res_trial = masked_norm(r_trial, self.prescribed);
        let contact_lost = loses_contact(self.force_controlled, self.start, &trial);
        let halved = res_trial <= 0.5 * self.residual_norm;
        tracing::debug!(
            residual = res_trial,
            accepted = halved && !contact_lost,
            "newton chord step"
        );
        (halved && !contact_lost).then_some((trial, res_trial))
    }
}

/// One backtracking line search from the iterate whose evaluation is `start`.
struct LineSearchRun<'a> {
    kind: LineSearch,
    settings: &'a NewtonSettings,
    prescribed: &'a [usize],
    force_controlled: bool,
    start: &'a Evaluation,
    residual_norm: f64,
    /// The full step most likely ends the solve: its trial is evaluated without the tangent.
    last_trial: bool,
}

impl LineSearchRun<'_> {
    /// Halves the step along `du` from `u` until a trial passes (see the module docs); each
    /// trial is assembled with its tangent into `matrix`, so the accepted one needs no second
    /// assembly, except a `last_trial`'s full step. Without a passing trial, the one with the
    /// smallest residual is taken; `None` when no trial could be evaluated at all. Leaves the
    /// accepted trial in `u_trial` and its residual in `r_trial`, and says whether `matrix`
    /// holds its tangent.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        system: &mut dyn NonlinearSystem,
        matrix: &mut CscMatrix,
        u: &[f64],
        du: &[f64],
        r: &[f64],
        u_trial: &mut [f64],
        r_trial: &mut [f64],
    ) -> Result<Option<(f64, Evaluation, f64, bool)>, FeError> {
        let (settings, res, eval) = (self.settings, self.residual_norm, self.start);
        let slope: f64 = r.iter().zip(du).map(|(a, b)| a * b).sum();
        let mut alpha = 1.0;
        let mut best: Option<(f64, f64)> = None;
        for ls in 0..=settings.max_line_search {
            for i in 0..u.len() {
                u_trial[i] = u[i] + alpha * du[i];
            }
            let mut with_tangent = !(ls == 0 && self.last_trial);
            let tangent = if with_tangent { Some(&mut *matrix) } else { None };
            let mut evaluated = system.evaluate(u_trial, r_trial, tangent, false);
            if evaluated.is_err() && !with_tangent {
                // Not a reason to shorten the step: the trial is taken as every other one.
                with_tangent = true;
                evaluated = system.evaluate(u_trial, r_trial, Some(&mut *matrix), false);
            }
            if let Ok(trial) = evaluated {
                let res_trial = masked_norm(r_trial, self.prescribed);
                // Under a top load a state without contact is never nearer the solution, and
                // its tangent is singular in the cell's vertical motion: halve the step.
                let contact_lost = loses_contact(self.force_controlled, eval, &trial);
                if res_trial.is_finite() && !contact_lost {
                    if best.is_none_or(|(_, b)| res_trial < b) {
                        best = Some((alpha, res_trial));
                    }
                    let noise = 1e-11 * (eval.potential_scale + trial.potential_scale);
                    let accept = match self.kind {
                        LineSearch::None => true,
                        LineSearch::Residual => {
                            res_trial <= (1.0 - 0.25 * alpha) * res || res_trial <= settings.residual_tolerance
                        }
                        LineSearch::Energy => {
                            trial.potential <= eval.potential + 1e-4 * alpha * slope.min(0.0) + noise
                                || res_trial <= settings.residual_tolerance
                        }
                    };
                    if accept {
                        return Ok(Some((alpha, trial, res_trial, with_tangent)));
                    }
                }
            }
            if ls < settings.max_line_search {
                alpha *= 0.5;
            }
        }
        // No trial passed: take the one with the smallest residual.
        let Some((alpha, _)) = best else { return Ok(None) };
        for i in 0..u.len() {
            u_trial[i] = u[i] + alpha * du[i];
        }
        let trial = system.evaluate(u_trial, r_trial, Some(matrix), false)?;
        Ok(Some((alpha, trial, masked_norm(r_trial, self.prescribed), true)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_solver::{SolveStats, SolverError};

    /// A one-unknown system: residual `r(u)` and tangent `k(u)`.
    struct OneUnknown<R: Fn(f64) -> f64, K: Fn(f64) -> f64> {
        residual: R,
        tangent: K,
    }

    impl<R: Fn(f64) -> f64, K: Fn(f64) -> f64> NonlinearSystem for OneUnknown<R, K> {
        fn evaluate(
            &mut self,
            u: &[f64],
            residual: &mut [f64],
            tangent: Option<&mut CscMatrix>,
            _energies: bool,
        ) -> Result<Evaluation, FeError> {
            residual[0] = (self.residual)(u[0]);
            if let Some(t) = tangent {
                t.values[0] = (self.tangent)(u[0]);
            }
            Ok(Evaluation {
                has_energies: true,
                ..Evaluation::default()
            })
        }
        fn has_potential(&self) -> bool {
            false
        }
        fn force_controlled(&self, _prescribed: &[usize]) -> bool {
            false
        }
    }

    struct Scalar(f64);

    impl LinearSolver for Scalar {
        fn name(&self) -> &str {
            "scalar"
        }
        fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
            self.0 = a.values[0];
            FACTORISATIONS.with(|n| n.set(n.get() + 1));
            Ok(())
        }
        fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
            x[0] = b[0] / self.0;
            Ok(SolveStats::default())
        }
    }

    thread_local! {
        /// Factorisations by [`Scalar`] on this thread.
        static FACTORISATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
        /// Evaluations with a tangent by [`Observed`] on this thread.
        static TANGENTS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// A system whose evaluations with a tangent are counted in [`TANGENTS`], and whose
    /// evaluations without one (a chord or last trial's) fail with `stress_only_fails`.
    struct Observed<S> {
        inner: S,
        stress_only_fails: bool,
    }

    impl<S: NonlinearSystem> NonlinearSystem for Observed<S> {
        fn evaluate(
            &mut self,
            u: &[f64],
            residual: &mut [f64],
            tangent: Option<&mut CscMatrix>,
            energies: bool,
        ) -> Result<Evaluation, FeError> {
            if tangent.is_some() {
                TANGENTS.with(|n| n.set(n.get() + 1));
            } else if self.stress_only_fails && !energies {
                return Err(FeError::NotConverged {
                    iterations: 0,
                    residual_norm: f64::NAN,
                    increment_norm: f64::NAN,
                });
            }
            self.inner.evaluate(u, residual, tangent, energies)
        }
        fn has_potential(&self) -> bool {
            false
        }
        fn force_controlled(&self, _prescribed: &[usize]) -> bool {
            false
        }
    }

    /// `u + u³/2 = 3/2` (root 1) from 3 with full steps under `settings`: the solution, the
    /// solve's statistics and the factorisations it took (its tangents in [`TANGENTS`]). With
    /// `stress_only_fails`, every evaluation without a tangent (a chord trial's) fails.
    fn cubic(settings: &NewtonSettings, stress_only_fails: bool) -> (f64, Converged, usize) {
        let mut cubic = Observed {
            inner: OneUnknown {
                residual: |u: f64| u + 0.5 * u.powi(3) - 1.5,
                tangent: |u: f64| 1.0 + 1.5 * u * u,
            },
            stress_only_fails,
        };
        let mut u = [3.0];
        let mut matrix = CscMatrix::from_pattern(1, &[(0, 0)]);
        FACTORISATIONS.with(|n| n.set(0));
        TANGENTS.with(|n| n.set(0));
        let c = solve(&mut cubic, &mut Scalar(1.0), &mut matrix, &mut u, &[], settings).unwrap();
        (u[0], c, FACTORISATIONS.with(|n| n.get()))
    }

    /// `min_step_length`: `atan u = 0` from 3, where the full Newton step overshoots to −9.5 and
    /// the residual line search takes a quarter of it. With the default the solve converges;
    /// asked for steps of at least 0.3 it stops after that first, shortened step.
    #[test]
    fn a_shortened_step_ends_a_solve_that_asks_for_long_ones() {
        let run = |min_step_length: f64| {
            let mut atan = OneUnknown {
                residual: |u: f64| u.atan(),
                tangent: |u: f64| 1.0 / (1.0 + u * u),
            };
            let settings = NewtonSettings {
                residual_tolerance: 1e-12,
                increment_tolerance: 1e-12,
                min_step_length,
                ..Default::default()
            };
            let mut u = [3.0];
            let mut matrix = CscMatrix::from_pattern(1, &[(0, 0)]);
            let result = solve(&mut atan, &mut Scalar(1.0), &mut matrix, &mut u, &[], &settings);
            (result, u[0])
        };
        let (converged, root) = run(0.0);
        assert!(converged.is_ok() && root.abs() < 1e-12, "{converged:?} at {root}");
        // The first step is cut to a quarter: at least a quarter goes on, more stops.
        for min_step_length in [0.2, 0.25] {
            let (quarter, root) = run(min_step_length);
            assert!(quarter.is_ok() && root.abs() < 1e-12, "{min_step_length}: {quarter:?}");
        }
        let (stopped, at) = run(0.3);
        match stopped {
            Err(FeError::NotConverged {
                iterations: 1,
                residual_norm,
                ..
            }) => assert_eq!(residual_norm, 3.0f64.atan(), "the residual at the iterate left"),
            other => panic!("expected a stop after one iteration, got {other:?}"),
        }
        assert_eq!(at, 3.0, "the shortened step is not taken");
    }

    /// Chord steps: where the last step contracted the residual 100-fold and one more such
    /// contraction meets the tolerance, the solve reuses its factorisation for the last step
    /// (one factorisation fewer than plain Newton, the same error bound); a chord trial that
    /// cannot be used (here: every stress-only evaluation fails) leaves the plain Newton
    /// iterates, to the bit.
    #[test]
    fn a_chord_step_saves_the_last_factorisation() {
        let chord = NewtonSettings {
            residual_tolerance: 1e-6,
            increment_tolerance: 1e-9,
            line_search: LineSearch::None,
            ..NewtonSettings::default()
        };
        let plain = NewtonSettings {
            chord_contraction: 0.0,
            ..chord
        };
        let (u_plain, c_plain, f_plain) = cubic(&plain, false);
        let (u_chord, c_chord, f_chord) = cubic(&chord, false);
        assert_eq!(c_plain.chord_iterations, 0);
        assert_eq!(f_plain, c_plain.iterations);
        assert!(c_chord.chord_iterations >= 1, "{c_chord:?}");
        assert_eq!(f_chord + c_chord.chord_iterations, c_chord.iterations);
        assert!(f_chord < f_plain, "{f_chord} factorisations against {f_plain}");
        assert!(c_chord.residual_norm <= chord.residual_tolerance);
        for u in [u_plain, u_chord] {
            assert!((u - 1.0).abs() <= chord.increment_tolerance, "error {}", u - 1.0);
        }
        let (u_fallback, c_fallback, f_fallback) = cubic(&chord, true);
        assert_eq!((u_fallback, c_fallback.chord_iterations), (u_plain, 0));
        assert_eq!((c_fallback.iterations, f_fallback), (c_plain.iterations, f_plain));
    }

    /// The last trial without its tangent: on the cubic (full steps, chord steps off) the
    /// solve ends at the same iterate, to the bit, after the same iterations and
    /// factorisations, and assembles one tangent fewer: the last trial's, which it would not
    /// have used.
    #[test]
    fn the_last_trial_is_evaluated_without_its_tangent() {
        let run = |tangent_free_last_trial: bool| {
            let settings = NewtonSettings {
                residual_tolerance: 1e-6,
                increment_tolerance: 1e-9,
                line_search: LineSearch::None,
                chord_contraction: 0.0,
                tangent_free_last_trial,
                ..NewtonSettings::default()
            };
            let (u, c, factorisations) = cubic(&settings, false);
            (u, c, factorisations, TANGENTS.with(|n| n.get()))
        };
        let (u_plain, c_plain, f_plain, tangents_plain) = run(false);
        let (u, c, f, tangents) = run(true);
        assert_eq!(u, u_plain, "the iterate, to the bit");
        assert_eq!((c.iterations, f), (c_plain.iterations, f_plain));
        assert_eq!((c_plain.tangent_free_trials, c.tangent_free_trials), (0, 1));
        assert_eq!(
            tangents,
            tangents_plain - 1,
            "{tangents} tangents against {tangents_plain}"
        );
        assert_eq!(tangents_plain, c_plain.iterations + 1);
    }

    /// A chord step accepted short of the tolerance is followed by a Newton step at the tangent
    /// of its own point: on the cubic with a chord rate of 0.05 and a tolerance of 2.5e−4 the
    /// iterates are four Newton steps, one chord step on the fourth iterate's tangent and
    /// Newton steps from there, to the bit (a stale tangent after the chord step fails it).
    #[test]
    fn an_unfinished_chord_step_is_followed_by_its_own_tangent() {
        let settings = NewtonSettings {
            residual_tolerance: 2.5e-4,
            increment_tolerance: 1e-9,
            line_search: LineSearch::None,
            chord_contraction: 0.05,
            ..NewtonSettings::default()
        };
        let (u, c, factorisations) = cubic(&settings, false);
        let (r, k) = (|u: f64| u + 0.5 * u.powi(3) - 1.5, |u: f64| 1.0 + 1.5 * u * u);
        let mut x = 3.0f64;
        let mut tangents = Vec::new();
        for _ in 0..4 {
            tangents.push(k(x));
            x += -r(x) / k(x);
        }
        // The chord step reuses the fourth factorisation (the tangent at the third iterate).
        x += -r(x) / tangents[3];
        assert!(
            r(x).abs() > settings.residual_tolerance,
            "the chord step must fall short"
        );
        let mut newton_after = 0;
        while r(x).abs() > 1e-3 * settings.residual_tolerance {
            x += -r(x) / k(x);
            newton_after += 1;
        }
        assert_eq!(c.chord_iterations, 1, "{c:?}");
        assert_eq!(c.iterations, 4 + 1 + newton_after);
        assert_eq!(factorisations, 4 + newton_after);
        assert_eq!(u, x, "the iterates after the chord step");
    }

    /// The increment test on the error left after a step: exact Newton (quadratic) and a
    /// tangent 1.6× too stiff (linear, ρ ≈ 0.4) both stop with the error below the increment
    /// tolerance, exact Newton one iteration before its last increment met the tolerance.
    #[test]
    fn the_increment_test_bounds_the_error_left() {
        let settings = NewtonSettings {
            residual_tolerance: 1e-6,
            increment_tolerance: 1e-9,
            line_search: LineSearch::None,
            // Plain Newton: every step at its own tangent.
            chord_contraction: 0.0,
            ..NewtonSettings::default()
        };
        for k in [1.0, 1.6] {
            let mut u = [3.0];
            let mut matrix = CscMatrix::from_pattern(1, &[(0, 0)]);
            let c = solve(
                // `u + u³/2 = 3/2` (root 1), its tangent scaled by k.
                &mut OneUnknown {
                    residual: |u: f64| u + 0.5 * u.powi(3) - 1.5,
                    tangent: |u: f64| k * (1.0 + 1.5 * u * u),
                },
                &mut Scalar(1.0),
                &mut matrix,
                &mut u,
                &[],
                &settings,
            )
            .unwrap();
            assert!(
                (u[0] - 1.0).abs() <= settings.increment_tolerance,
                "k {k}: error {}",
                u[0] - 1.0
            );
            // Newton's own iterates from 3.0 to count the steps whose increment exceeds 1e-9.
            if k == 1.0 {
                let (mut x, mut big) = (3.0f64, 0);
                loop {
                    let dx = (x + 0.5 * x.powi(3) - 1.5) / (1.0 + 1.5 * x * x);
                    x -= dx;
                    big += 1;
                    if dx.abs() <= settings.increment_tolerance {
                        break;
                    }
                }
                assert_eq!(
                    c.iterations,
                    big - 1,
                    "exact Newton stops a step before its increment is tiny"
                );
            }
        }
    }

    /// A stalled increment with the residual within 100× of its tolerance is accepted and
    /// says so; above 100× it is not accepted.
    #[test]
    fn a_loose_acceptance_is_reported() {
        let settings = NewtonSettings {
            residual_tolerance: 1e-9,
            increment_tolerance: 1e-9,
            line_search: LineSearch::None,
            ..NewtonSettings::default()
        };
        let on_floor = |floor: f64| {
            let mut matrix = CscMatrix::from_pattern(1, &[(0, 0)]);
            solve(
                // A residual floor above the tolerance under a stiff tangent: the increments stall.
                &mut OneUnknown {
                    residual: |_| floor,
                    tangent: |_| 1e12,
                },
                &mut Scalar(1.0),
                &mut matrix,
                &mut [0.0],
                &[],
                &settings,
            )
        };
        let c = on_floor(5e-8).unwrap();
        assert!(c.loose && c.residual_norm > settings.residual_tolerance);
        assert!(!on_floor(5e-10).unwrap().loose);
        assert!(on_floor(5e-6).is_err());
    }
}
