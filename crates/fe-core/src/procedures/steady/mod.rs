//! Steady sliding in the frame of the rigid surface: the periodic steady state of the
//! transient's slide, in one nonlinear solve.
//!
//! **Kinematics.** The surface moves at `−v` under the cell (as in [`crate::sliding`]); label
//! the rubber by `ξ = X + v t e₁`, its reference position relative to the surface. In steady
//! sliding the displacement is a periodic `u(ξ)`, `F = I + ∇_ξ u`, and the material rate of a
//! field is `v ∂/∂ξ₁` (exact at finite strain): the rubber flows downstream (+ξ₁) along its
//! reference rows `ξ₂ = const` while the contact stays where it is. The mesh, the unknowns,
//! the top (u₁ = 0, one shared u₂ carrying `p̄ W`) and the node-to-surface contact are the
//! transient's, the surface fixed at shift 0.
//!
//! **Branches.** Along a row `v ∂Q_i/∂ξ₁ + Q_i/τ_i = v e_i ∂S_iso/∂ξ₁` has the periodic
//! solution `Q_i = e_i (S_iso − w_i ∗ S_iso)` ([`kernel`]: exact for piecewise-linear `S_iso`,
//! the transient's update with `Δt = Δξ/v` closed around the period, stable for every
//! `W/(vτ)` from 1e−17 to 1e3), so the total stress is `S = S_iso − M` with the memory stress
//! `M = Σ e_i w_i ∗ S_iso` ([`memory`], [`law`]). The steady state is the transient's
//! `t → ∞` limit: every branch has relaxed to its row mean, the indentation's dent included.
//!
//! **Solver.** `M` couples each row non-locally, so the exact tangent is dense within a row
//! and non-symmetric. Newton–Krylov: each Newton step solves `J δu = −R` by restarted GMRES
//! ([`krylov`]), `J` applied by a directional difference of the residual without the contact
//! face plus the face's exact linearisation, preconditioned by the factorised local tangent
//! (`g A_iso + …` with `g` the points' own kernel weights; faer LDLᵀ for the frictionless
//! interface, LU with a Coulomb one), with a backtracking line search on `‖R‖`. The start
//! is the indentation of the elastic rubber whose modulus is the storage modulus at the
//! excitation `v/W`.
//!
//! **Friction.** `µ_force = −F_x/F_y` from the contact forces (the top's reaction); `µ_energy`
//! from the dissipation's work form per unit slide, `Σ_rows t ∮ Σ_i Q_i : dE`, over `F_y`
//! ([`Memory::dissipation_force`]), plus a Coulomb interface's slip work
//! (`interface_dissipation`: every contact node slips in steady sliding,
//! [`StepLoad::full_slip`]); the branches' stored energy is periodic and drops out.

pub mod kernel;
mod krylov;
pub mod law;
pub mod memory;
pub mod rows;

use std::time::Instant;

use faer::{Mat, Par};

use crate::error::FeError;
use crate::linear_solver::LinearSolver;
use crate::model::{CellModel, Evaluation};
use crate::procedures::indentation::{
    indent, max_penetration, IndentationReport, IndentationSettings, MULTIPLIER_TOLERANCE,
};
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};
use krylov::{ContactLinearisation, Jacobian, LocalTangent, Residual, RightPreconditioned};
use law::SteadyLaw;
pub use memory::Memory;

/// Settings of the steady-state solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadySettings {
    /// Residual tolerance relative to the total load `p̄ W` (default 1e−8).
    pub relative_tolerance: f64,
    /// Newton iterations allowed (default 40).
    pub max_iterations: usize,
    /// Relative GMRES tolerance of a Newton step (default 1e−3; tightened near convergence
    /// only as far as the Newton tolerance needs).
    pub linear_tolerance: f64,
    /// GMRES restart length (default 80).
    pub restart: usize,
    /// GMRES restart cycles allowed per Newton step (default 6).
    pub max_restarts: usize,
    /// The indentation that gives the start.
    pub indentation: IndentationSettings,
}

impl Default for SteadySettings {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-8,
            max_iterations: 40,
            linear_tolerance: 1e-3,
            restart: 80,
            max_restarts: 6,
            indentation: IndentationSettings::default(),
        }
    }
}

/// One Newton iteration, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteadyIteration {
    /// Newton iteration (0: the start).
    pub iteration: usize,
    /// `‖R‖₂ / (p̄ W)`.
    pub relative_residual: f64,
    /// `µ_force` so far.
    pub mu_force: f64,
    /// GMRES iterations of the step that led here.
    pub linear_iterations: usize,
    /// Line-search factor of that step.
    pub step_length: f64,
}

/// What the steady-state solve found and what it cost.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SteadyReport {
    /// `−F_x/F_y` from the contact forces.
    pub mu_force: f64,
    /// Dissipation per unit slide over `F_y`.
    pub mu_energy: f64,
    /// Contact force on the rubber (x, y), µm·MPa.
    pub contact_force: [f64; 2],
    /// The branches' dissipation per unit slide, µm·MPa.
    pub dissipation_force: f64,
    /// The Coulomb interface's slip work per unit slide, µm·MPa (0 when frictionless).
    pub interface_dissipation_force: f64,
    /// The branches' dissipation per unit slide of each element, µm·MPa (sums to
    /// `dissipation_force`).
    pub element_dissipation: Vec<f64>,
    /// Newton iterations.
    pub iterations: usize,
    /// GMRES iterations in all.
    pub linear_iterations: usize,
    /// Residual evaluations (one element pass each in GMRES, two where the local tangent is
    /// assembled too).
    pub residual_evaluations: usize,
    /// Augmented-Lagrange updates.
    pub augmentations: usize,
    /// Final `‖R‖₂ / (p̄ W)`.
    pub relative_residual: f64,
    /// Accepted with the residual above its tolerance (at most 100×: round-off floor).
    pub loose: bool,
    /// Smallest and largest local factor `g` (the preconditioner's modulus over G0).
    pub factor_range: (f64, f64),
    /// The starting factor (storage modulus at the excitation over the glassy one).
    pub initial_factor: f64,
    /// The iterations.
    pub history: Vec<SteadyIteration>,
    /// The starting indentation.
    pub indentation: IndentationReport,
    /// Seconds: the start, factorisations, GMRES (with its residual evaluations), all.
    pub indentation_seconds: f64,
    /// Seconds in factorisations of the local tangent.
    pub factorisation_seconds: f64,
    /// Seconds in GMRES.
    pub krylov_seconds: f64,
    /// Seconds of the whole solve.
    pub seconds: f64,
}

/// A cell set up for the steady state: the model, its law wrapped in the [`SteadyLaw`], and
/// the rows' memory.
pub struct SteadyCell<'m> {
    model: &'m mut CellModel,
    memory: Memory,
    initial_factor: f64,
}

/// `E'(ω)/E0` of the branches at `ω` (rad/s).
fn storage_fraction(fractions: &[f64], times: &[f64], omega: f64) -> f64 {
    let relaxed = 1.0 - fractions.iter().sum::<f64>();
    relaxed
        + fractions
            .iter()
            .zip(times)
            .map(|(e, t)| {
                let wt2 = (omega * t).powi(2);
                if wt2.is_finite() {
                    e * wt2 / (1.0 + wt2)
                } else {
                    *e
                }
            })
            .sum::<f64>()
}

impl<'m> SteadyCell<'m> {
    /// Sets `model` up for sliding at `speed_um_s` (µm/s): wraps its law in the
    /// [`SteadyLaw`] (the model keeps it; a model is set up once) and builds the rows.
    pub fn new(model: &'m mut CellModel, speed_um_s: f64) -> Result<Self, FeError> {
        if !(speed_um_s.is_finite() && speed_um_s > 0.0) {
            return Err(FeError::Invalid(format!(
                "the steady state needs a positive sliding speed (got {speed_um_s} µm/s)"
            )));
        }
        if model.law.name().starts_with(law::NAME_PREFIX) {
            return Err(FeError::Invalid(
                "this model is already set up for the steady state".into(),
            ));
        }
        let branches = model.law.maxwell_branches().unwrap_or(crate::MaxwellBranches {
            fractions: Vec::new(),
            times_s: Vec::new(),
        });
        let omega = 2.0 * std::f64::consts::PI * speed_um_s / model.mesh.width;
        let initial_factor = storage_fraction(&branches.fractions, &branches.times_s, omega);
        let inner = std::mem::replace(&mut model.law, Box::new(law::Placeholder));
        model.law = Box::new(SteadyLaw::new(inner, initial_factor));
        model.history_len = 4 * law::slot::LEN;
        let rows = rows::gauss_rows(&model.mesh, |e, gp| model.geometry.of(e).det[gp])?;
        let lengths: Vec<f64> = branches.times_s.iter().map(|t| speed_um_s * t).collect();
        let memory = Memory::new(rows, &branches.fractions, &lengths);
        Ok(Self {
            model,
            memory,
            initial_factor,
        })
    }

    /// The model (its law is the [`SteadyLaw`]).
    pub fn model(&self) -> &CellModel {
        self.model
    }

    /// The rows' memory.
    pub fn memory(&self) -> &Memory {
        &self.memory
    }

    /// Solves for the steady state at mean pressure `pressure` (MPa); `progress` sees every
    /// Newton iteration.
    pub fn solve(
        &mut self,
        solver: &mut dyn LinearSolver,
        pressure: f64,
        settings: &SteadySettings,
        progress: &mut dyn FnMut(&SteadyIteration),
    ) -> Result<(CellState, SteadyReport), FeError> {
        self.solve_from(solver, pressure, settings, None, progress)
    }

    /// As [`SteadyCell::solve`], but from `start` when given (continuation: the converged
    /// steady state of the same mesh at a neighbouring speed or temperature; its history is the
    /// previous law's, which the first evaluation overwrites) instead of the indentation.
    pub fn solve_from(
        &mut self,
        solver: &mut dyn LinearSolver,
        pressure: f64,
        settings: &SteadySettings,
        from: Option<&CellState>,
        progress: &mut dyn FnMut(&SteadyIteration),
    ) -> Result<(CellState, SteadyReport), FeError> {
        let start = Instant::now();
        let (mut state, indentation) = match from {
            Some(s) if s.u.len() == self.model.size() && s.multipliers.len() == self.model.mesh.bottom.len() => {
                (s.clone(), IndentationReport::default())
            }
            Some(_) => {
                return Err(FeError::Invalid(
                    "a continuation start must come from the same mesh (its unknowns differ)".into(),
                ))
            }
            None => indent(self.model, solver, pressure, &settings.indentation)?,
        };
        let mut report = SteadyReport {
            indentation_seconds: start.elapsed().as_secs_f64(),
            indentation,
            initial_factor: self.initial_factor,
            factor_range: self.memory.factor_range(),
            ..SteadyReport::default()
        };
        let load = pressure * self.model.mesh.width;
        // The surface position is the indentation's plus the face's mean motion since.
        // A Coulomb interface slips everywhere in steady sliding.
        let coulomb = self.model.has_interface_friction();
        let step = StepLoad {
            dt: 0.0,
            shift: state.shift - face_mean(self.model, &state.u),
            load,
            friction: coulomb,
            full_slip: coulomb,
            ..StepLoad::default()
        };
        let mut u = state.u.clone();
        let tolerance = self.model.contact.as_deref().and_then(|c| c.penetration_tolerance());
        let max_aug = self.model.contact.as_deref().map_or(0, |c| c.max_augmentations());
        let mut newton = Newton {
            model: self.model,
            memory: &self.memory,
            state: &mut state,
            step,
            settings,
            report: &mut report,
            progress,
        };
        newton.run(solver, &mut u)?;
        if let Some(tol) = tolerance {
            // Uzawa updates, each followed by a Newton solve, until the penetration meets the
            // law's tolerance and the multipliers have settled (as the indentation does).
            while newton.report.augmentations < max_aug {
                let at = gauged(newton.model, &step, &u);
                let (_, change) = newton.model.augment(newton.state, &at, &u);
                newton.run(solver, &mut u)?;
                newton.report.augmentations += 1;
                let at = gauged(newton.model, &step, &u);
                if max_penetration(newton.model, newton.state, &at, &u) <= tol && change <= MULTIPLIER_TOLERANCE {
                    break;
                }
            }
        }
        // The final evaluation at u: consistent trial S_iso, E and committed M.
        let mut r = vec![0.0; u.len()];
        let ev = evaluate(self.model, &self.memory, &mut state, &step, &u, &mut r, None)?;
        report.relative_residual = norm(&r) / load;
        report.contact_force = ev.contact_force;
        report.mu_force = -ev.contact_force[0] / ev.contact_force[1];
        report.dissipation_force = self.memory.dissipation_force(&state);
        report.element_dissipation = self
            .memory
            .dissipation_by_element(&state, self.model.mesh.elements.len());
        let at = gauged(self.model, &step, &u);
        report.interface_dissipation_force = interface_dissipation(self.model, &state, &at, &u);
        report.mu_energy = (report.dissipation_force + report.interface_dissipation_force) / ev.contact_force[1];
        state.u.copy_from_slice(&u);
        state.shift = at.shift;
        state.friction = coulomb;
        state.full_slip = coulomb;
        report.seconds = start.elapsed().as_secs_f64();
        Ok((state, report))
    }
}

/// The interface's slip work per unit slide (µm·MPa, a force): `Σ_j (−f_t,j) (t · ∂x/∂ξ₁)_j`
/// with `f_t` the node's tangential force along the surface tangent `t` and `∂x/∂ξ₁` the
/// face's current stretch (the rubber passes a fixed `ξ` at `v ∂x/∂ξ₁` in the surface frame).
fn interface_dissipation(model: &CellModel, state: &CellState, step: &StepLoad, u: &[f64]) -> f64 {
    if !model.coulomb(step) {
        return 0.0;
    }
    let nodes = model.contact_nodes_at(state, step, u);
    let n = nodes.len();
    let w = model.mesh.width;
    let placement = model.placement(step.shift);
    (0..n)
        .filter(|&j| nodes[j].pressure > 0.0)
        .map(|j| {
            let (prev, next) = (&nodes[(j + n - 1) % n], &nodes[(j + 1) % n]);
            // Unwrapped across the seam.
            let wrap = |k: usize| {
                if k == 0 && j == n - 1 {
                    w
                } else if k == n - 1 && j == 0 {
                    -w
                } else {
                    0.0
                }
            };
            let (wp, wn) = (wrap((j + n - 1) % n), wrap((j + 1) % n));
            let dxi = next.x_ref + wn - (prev.x_ref + wp);
            let stretch = [
                (next.position[0] + wn - prev.position[0] - wp) / dxi,
                (next.position[1] - prev.position[1]) / dxi,
            ];
            let slope = model.surface.slope(nodes[j].x_surface - placement.shift);
            let arc = (1.0 + slope * slope).sqrt();
            let t = [1.0 / arc, slope / arc];
            let f_t = nodes[j].force[0] * t[0] + nodes[j].force[1] * t[1];
            -f_t * (t[0] * stretch[0] + t[1] * stretch[1])
        })
        .sum()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `R(u)` with the memory consistent with `u`: an element pass for the trial `S_iso`, the rows'
/// memory, and the evaluation with it (and the local tangent).
fn evaluate(
    model: &mut CellModel,
    memory: &Memory,
    state: &mut CellState,
    step: &StepLoad,
    u: &[f64],
    r: &mut [f64],
    tangent: Option<&mut CscMatrix>,
) -> Result<Evaluation, FeError> {
    let step = gauged(model, step, u);
    model.evaluate(state, &step, u, r, None, false)?;
    memory.update(state);
    model.evaluate(state, &step, u, r, tangent, false)
}

/// `step` with the surface moved along with the face's mean displacement at `u` (the gauge,
/// [`face_mean`]).
fn gauged<'a>(model: &CellModel, step: &StepLoad<'a>, u: &[f64]) -> StepLoad<'a> {
    StepLoad {
        shift: step.shift + face_mean(model, u),
        ..*step
    }
}

/// The mean horizontal displacement of the contact face, µm.
///
/// The surface follows it (the gauge of the steady state). The cell is invariant under
/// relabelling its rows, `u(ξ) → u(ξ + a)` with the surface moved by `−a` (exactly for whole
/// element shifts), so the surface's position is free up to that symmetry. Tying it to the
/// face's mean translation keeps the contact where the face is: the relaxed mean shear that
/// carries the friction force through the block (`τ/G∞` with `G∞ = e∞ G0`, 3.3 µm at the face
/// of the default scene's 500 µm block) would otherwise drag the whole face along a fixed
/// surface, far outside the contact's linear range, and Newton would crawl (steps cut to 2 %).
///
/// The mean is over the face's length (each node weighted by its tributary length), so that a
/// graded face's fine columns do not outweigh the rest.
fn face_mean(model: &CellModel, u: &[f64]) -> f64 {
    let (bottom, tributary) = (&model.mesh.bottom, &model.tributary);
    let sum: f64 = bottom
        .iter()
        .zip(tributary)
        .map(|(&n, l)| l * model.dofs.value(n, 0, u))
        .sum();
    sum / model.mesh.width
}

/// The residual at trial displacements, for the Jacobian's differences.
struct TrialResidual<'a, 'b> {
    model: &'a mut CellModel,
    memory: &'a Memory,
    state: &'a mut CellState,
    step: StepLoad<'b>,
}

impl Residual for TrialResidual<'_, '_> {
    /// The smooth part: `R` less the contact face's forces (linearised exactly instead).
    fn residual(&mut self, u: &[f64], r: &mut [f64]) -> Result<(), FeError> {
        smooth_residual(self.model, self.memory, self.state, &self.step, u, r)
    }
}

/// `R(u)` less the contact face in one element pass: the elements with `M = 0` give the
/// instantaneous stress's forces and the trial `S_iso`, from which the rows' memory follows,
/// and the memory stress's forces `−∫ Bᵀ vec(F M)` are added after (`R` is linear in `M` at a
/// given `u`, and `S_iso` does not depend on it), with the top's load. The same residual as
/// [`evaluate`] less [`contact_part`], which takes two element passes and two face passes.
fn smooth_residual(
    model: &mut CellModel,
    memory: &Memory,
    state: &mut CellState,
    step: &StepLoad,
    u: &[f64],
    r: &mut [f64],
) -> Result<(), FeError> {
    debug_assert!(
        step.face_forces.is_none() && step.offset.is_none(),
        "no face forces in the steady state"
    );
    memory.clear(state);
    r.iter_mut().for_each(|v| *v = 0.0);
    model.law.prepare_time_step(step.dt);
    let start = Instant::now();
    let assembled = model.assemble_elements(state, step.dt, u, r, None, false, None);
    let mut seconds = start.elapsed().as_secs_f64();
    if assembled.is_ok() {
        memory.update(state);
        let start = Instant::now();
        let committed: &CellState = state;
        model.add_stress_forces(u, &|e, gp| Memory::stress_at(committed, e, gp), -1.0, r);
        seconds += start.elapsed().as_secs_f64();
        if let Some(t) = model.dofs.top_vertical {
            r[t] += step.load;
        }
    }
    // The element passes are assembly, as in `CellModel::evaluate`; the rows' memory is not.
    model.add_assembly_seconds(seconds);
    assembled.map(|_| ())
}

/// The contact face's residual at `u` (the surface gauged) and, with `tangent`, its tangent at
/// a fixed surface position.
fn contact_part(
    model: &CellModel,
    state: &CellState,
    step: &StepLoad,
    u: &[f64],
    rc: &mut [f64],
    tangent: Option<&mut CscMatrix>,
) {
    rc.iter_mut().for_each(|v| *v = 0.0);
    let at = gauged(model, step, u);
    let mut eval = Evaluation::default();
    model.assemble_contact(state, &at, u, rc, tangent, &mut eval);
}

/// The face's horizontal unknowns and their weights in [`face_mean`].
fn gauge_weights(model: &CellModel) -> Vec<(usize, f64)> {
    let w = model.mesh.width;
    model
        .mesh
        .bottom
        .iter()
        .zip(&model.tributary)
        .filter_map(|(&n, l)| model.dofs.own(n, 0).map(|d| (d, l / w)))
        .collect()
}

/// The Newton–Krylov iteration.
struct Newton<'a, 'b> {
    model: &'a mut CellModel,
    memory: &'a Memory,
    state: &'a mut CellState,
    step: StepLoad<'b>,
    settings: &'a SteadySettings,
    report: &'a mut SteadyReport,
    progress: &'a mut dyn FnMut(&SteadyIteration),
}

impl Newton<'_, '_> {
    /// Newton from `u` until `‖R‖ ≤ tol · p̄W`.
    fn run(&mut self, solver: &mut dyn LinearSolver, u: &mut [f64]) -> Result<(), FeError> {
        let n = u.len();
        let scale = self.step.load;
        let tol = self.settings.relative_tolerance * scale;
        let mut r = vec![0.0; n];
        let mut k = self.model.matrix();
        let mut ev = evaluate(self.model, self.memory, self.state, &self.step, u, &mut r, Some(&mut k))?;
        self.report.residual_evaluations += 1;
        let mut res = norm(&r);
        let mut last = SteadyIteration {
            iteration: self.report.iterations,
            relative_residual: res / scale,
            mu_force: -ev.contact_force[0] / ev.contact_force[1],
            ..SteadyIteration::default()
        };
        self.record(last);
        let mut iterations = 0;
        while res > tol {
            if iterations >= self.settings.max_iterations {
                return Err(FeError::Invalid(format!(
                    "the steady state did not converge in {} Newton iterations (relative residual {:.3e}, \
                     tolerance {:.1e}); raise numerics.max_iterations or run procedure: Transient",
                    iterations,
                    res / scale,
                    self.settings.relative_tolerance
                )));
            }
            iterations += 1;
            let t = Instant::now();
            solver.factorize(&k)?;
            self.report.factorisation_seconds += t.elapsed().as_secs_f64();
            let (du, linear) = self.newton_step(solver, u, &r, res, tol)?;
            // Backtracking on ‖R‖ (Armijo with c = 1e−4).
            let mut lambda = 1.0;
            let mut trial = vec![0.0; n];
            let mut r_trial = vec![0.0; n];
            loop {
                for i in 0..n {
                    trial[i] = u[i] + lambda * du[i];
                }
                let ok = evaluate(
                    self.model,
                    self.memory,
                    self.state,
                    &self.step,
                    &trial,
                    &mut r_trial,
                    None,
                );
                self.report.residual_evaluations += 1;
                tracing::debug!(lambda, trial = norm(&r_trial) / scale, "steady line search");
                if ok.is_ok() && norm(&r_trial) <= (1.0 - 1e-4 * lambda) * res {
                    break;
                }
                lambda *= 0.5;
                if lambda < 1e-3 {
                    if res <= 1e2 * tol {
                        // Round-off floor (a near-incompressible rubber's forces are K times
                        // its strains): accepted, counted and warned about, as the transient
                        // does.
                        self.report.loose = true;
                        tracing::warn!(
                            "the steady state stalled at relative residual {:.2e} (tolerance {:.1e}): accepted",
                            res / scale,
                            self.settings.relative_tolerance
                        );
                        return Ok(());
                    }
                    return Err(FeError::Invalid(format!(
                        "the steady-state Newton step found no descent at relative residual {:.3e} (GMRES {} \
                         iterations); the steady sliding state may not exist at these settings (stick–slip): run \
                         procedure: Transient",
                        res / scale,
                        linear
                    )));
                }
            }
            u.copy_from_slice(&trial);
            ev = evaluate(self.model, self.memory, self.state, &self.step, u, &mut r, Some(&mut k))?;
            self.report.residual_evaluations += 1;
            res = norm(&r);
            last = SteadyIteration {
                iteration: self.report.iterations + 1,
                relative_residual: res / scale,
                mu_force: -ev.contact_force[0] / ev.contact_force[1],
                linear_iterations: linear,
                step_length: lambda,
            };
            self.report.iterations += 1;
            self.record(last);
        }
        Ok(())
    }

    fn record(&mut self, it: SteadyIteration) {
        tracing::debug!(
            iteration = it.iteration,
            residual = it.relative_residual,
            mu_force = it.mu_force,
            gmres = it.linear_iterations,
            step = it.step_length,
            "steady-state Newton"
        );
        (self.progress)(&it);
        self.report.history.push(it);
    }

    /// GMRES on `J δu = −r` preconditioned by the factorised local tangent in `solver`.
    fn newton_step(
        &mut self,
        solver: &mut dyn LinearSolver,
        u: &[f64],
        r: &[f64],
        res: f64,
        tol: f64,
    ) -> Result<(Vec<f64>, usize), FeError> {
        let n = u.len();
        let t = Instant::now();
        // Inexact Newton: no tighter than the Newton tolerance needs.
        let rtol = self.settings.linear_tolerance.max(0.1 * tol / res).min(0.5);
        let b = Mat::<f64>::from_fn(n, 1, |i, _| -r[i]);
        let mut x = Mat::<f64>::zeros(n, 1);
        // The contact's tangent at u and the smooth part of the residual there.
        let mut kc = self.model.matrix();
        let mut r_smooth = vec![0.0; n];
        contact_part(self.model, self.state, &self.step, u, &mut r_smooth, Some(&mut kc));
        r_smooth.iter_mut().zip(r).for_each(|(s, ri)| *s = ri - *s);
        let contact = ContactLinearisation {
            tangent: &kc,
            gauge: gauge_weights(self.model),
        };
        let mut system = TrialResidual {
            model: self.model,
            memory: self.memory,
            state: self.state,
            step: self.step,
        };
        use faer::matrix_free::LinOp as _;
        let jac = Jacobian::new(&mut system, u, &r_smooth, Some(contact));
        let pre = LocalTangent::new(solver, n);
        let op = RightPreconditioned {
            jacobian: &jac,
            preconditioner: &pre,
        };
        let mut z = Mat::<f64>::zeros(n, 1);
        let b_norm = norm(r);
        let mut iterations = 0;
        let mut converged = false;
        let mut true_residual = f64::INFINITY;
        let mut mem = faer::dyn_stack::MemBuffer::new(faer::dyn_stack::StackReq::EMPTY);
        let mut az = Mat::<f64>::zeros(n, 1);
        // GMRES's own residual is the Arnoldi estimate, which the difference quotients' error
        // can carry far from the truth (measured: 3e−4 claimed, 480 true, on B with the 500 µm
        // block); every cycle ends with the true residual, and a step that would not descend
        // restarts from it.
        for _ in 0..self.settings.max_restarts {
            let cycle = faer_gmres::gmres(
                &op,
                b.as_ref(),
                z.as_mut(),
                self.settings.restart,
                rtol,
                0.0,
                None,
                Par::Seq,
            );
            iterations += match &cycle {
                Ok((_, it)) => *it,
                Err(_) => self.settings.restart,
            };
            op.apply(
                az.as_mut(),
                z.as_ref(),
                Par::Seq,
                faer::dyn_stack::MemStack::new(&mut mem),
            );
            true_residual = (0..n).map(|i| (az[(i, 0)] - b[(i, 0)]).powi(2)).sum::<f64>().sqrt() / b_norm;
            tracing::debug!(iterations, true_residual, claimed = ?cycle.as_ref().map(|c| c.0 / b_norm).ok(), "steady-state GMRES cycle");
            // A step whose true residual is below half the right-hand side still descends (the
            // line search takes it); near convergence the difference quotients' round-off is
            // itself of the order of a tiny right-hand side, and restarting there buys nothing.
            if true_residual <= rtol || (cycle.is_ok() && true_residual <= 0.5) {
                converged = true;
                break;
            }
        }
        pre.apply(
            x.as_mut(),
            z.as_ref(),
            Par::Seq,
            faer::dyn_stack::MemStack::new(&mut mem),
        );
        let (evaluations, failure) = jac.finish();
        self.report.residual_evaluations += evaluations;
        self.report.krylov_seconds += t.elapsed().as_secs_f64();
        if let Some(e) = failure {
            return Err(e);
        }
        if !converged {
            tracing::debug!(true_residual, "steady-state GMRES stopped above its tolerance");
        }
        self.report.linear_iterations += iterations;
        let du: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        if !du.iter().all(|v| v.is_finite()) {
            return Err(FeError::Invalid(
                "the steady-state Newton step is not finite (the local tangent failed as a preconditioner)".into(),
            ));
        }
        Ok((du, iterations))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix2, Matrix4};

    use super::*;
    use crate::constitutive::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};
    use crate::contact_law::{ContactLaw, NormalResponse};
    use crate::dofs::TopCondition;
    use crate::element::Volumetric;
    use crate::mesh::{CellMesh, MeshSettings};
    use crate::model::CellParts;
    use crate::rough_surface::RoughSurface;
    use crate::MaxwellBranches;

    /// Small-strain isotropic rubber (`σ = 2G dev ε` in plane strain, `U = K/2 (J − 1)²`)
    /// with two Maxwell branches: all the steady state needs of a law.
    struct TwoBranches;
    impl Constitutive for TwoBranches {
        fn name(&self) -> String {
            "two branches".into()
        }
        fn kinematics(&self) -> Kinematics {
            Kinematics::Small
        }
        fn isochoric(
            &self,
            f: &Matrix2<f64>,
            _dt: f64,
            _old: &[f64],
            _new: &mut [f64],
        ) -> Result<IsochoricResponse, ConstitutiveError> {
            let g = 2.0;
            let e = 0.5 * (f + f.transpose()) - Matrix2::identity();
            let tr = (e[(0, 0)] + e[(1, 1)]) / 3.0;
            let s = 2.0 * g * (e - tr * Matrix2::identity());
            let mut a = Matrix4::zeros();
            for (i, j) in [(0, 0), (3, 3)] {
                a[(i, j)] = 2.0 * g * (1.0 - 1.0 / 3.0);
            }
            a[(0, 3)] = -2.0 * g / 3.0;
            a[(3, 0)] = -2.0 * g / 3.0;
            for (i, j) in [(1, 1), (1, 2), (2, 1), (2, 2)] {
                a[(i, j)] = g;
            }
            Ok(IsochoricResponse::elastic(s, a, 0.0))
        }
        fn volumetric(&self, j: f64) -> VolumetricResponse {
            VolumetricResponse {
                energy: 50.0 * (j - 1.0).powi(2),
                pressure: 100.0 * (j - 1.0),
                stiffness: 100.0,
            }
        }
        fn instantaneous_shear_modulus(&self) -> f64 {
            2.0
        }
        fn bulk_modulus(&self) -> f64 {
            100.0
        }
        fn maxwell_branches(&self) -> Option<MaxwellBranches> {
            Some(MaxwellBranches {
                fractions: vec![0.5, 0.3],
                times_s: vec![1e-3, 1e-1],
            })
        }
    }

    struct Penalty;
    impl ContactLaw for Penalty {
        fn name(&self) -> String {
            "penalty".into()
        }
        fn normal(&self, gap: f64, _multiplier: f64) -> NormalResponse {
            if gap < 0.0 {
                NormalResponse {
                    pressure: -50.0 * gap,
                    stiffness: 50.0,
                }
            } else {
                NormalResponse {
                    pressure: 0.0,
                    stiffness: 0.0,
                }
            }
        }
    }

    struct Cosine;
    impl RoughSurface for Cosine {
        fn describe(&self) -> String {
            "cosine".into()
        }
        fn period(&self) -> f64 {
            10.0
        }
        fn shortest_wavelength(&self) -> f64 {
            10.0
        }
        fn height(&self, x: f64) -> f64 {
            0.2 * (std::f64::consts::TAU * x / 10.0).cos()
        }
        fn slope(&self, x: f64) -> f64 {
            -0.2 * std::f64::consts::TAU / 10.0 * (std::f64::consts::TAU * x / 10.0).sin()
        }
        fn second_derivative(&self, x: f64) -> f64 {
            -0.2 * (std::f64::consts::TAU / 10.0).powi(2) * (std::f64::consts::TAU * x / 10.0).cos()
        }
        fn max_height(&self) -> f64 {
            0.2
        }
    }

    /// The single-pass residual of GMRES equals the two-pass evaluation less the contact face
    /// (to round-off), at a displacement field whose memory stress is far from zero.
    #[test]
    fn single_pass_residual_is_the_two_pass_one_less_the_face() {
        let mesh = CellMesh::build(&MeshSettings::new(10.0, 8.0, 0.5)).unwrap();
        let mut model = CellModel::new(CellParts {
            mesh,
            law: Box::new(TwoBranches),
            contact: Some(Box::new(Penalty)),
            surface: Box::new(Cosine),
            volumetric: Volumetric::MeanDilatation,
            top: TopCondition::SharedVertical,
        })
        .unwrap();
        let cell = SteadyCell::new(&mut model, 1e3).unwrap();
        let n = cell.model.size();
        // A smooth field with an x-dependence (the rows' memory then varies along them).
        let mut u = vec![0.0; n];
        for (node, p) in cell.model.mesh.nodes.iter().enumerate() {
            let k = std::f64::consts::TAU / 10.0;
            let decay = (-k * p[1]).exp();
            for c in 0..2 {
                if let Some(d) = cell.model.dofs.own(node, c) {
                    u[d] = 0.01
                        * decay
                        * if c == 0 {
                            (k * p[0]).sin()
                        } else {
                            (k * p[0]).cos() - 1.0
                        };
                }
            }
        }
        let step = StepLoad {
            load: 10.0,
            ..StepLoad::default()
        };
        let mut state = cell.model.initial_state();
        let (mut two, mut face, mut one) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        evaluate(cell.model, &cell.memory, &mut state, &step, &u, &mut two, None).unwrap();
        contact_part(cell.model, &state, &step, &u, &mut face, None);
        let memory_scale: f64 = state
            .history_committed
            .chunks(state.history_slot)
            .map(|h| h[law::slot::MEMORY].abs())
            .fold(0.0, f64::max);
        assert!(memory_scale > 1e-3, "the memory stress matters: {memory_scale}");
        smooth_residual(cell.model, &cell.memory, &mut state, &step, &u, &mut one).unwrap();
        let scale = norm(&two);
        let worst = one
            .iter()
            .zip(two.iter().zip(&face))
            .map(|(a, (b, c))| (a - (b - c)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12 * scale, "worst {worst:e} against ‖R‖ {scale:e}");
    }
}
