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
//! fractional one halved, and the increment is grown back by doubling after four clean steps
//! ([`crate::procedures::increment`]). The top load stays
//! constant; the time step is the increment over the current speed. Recorded
//! per step: time, slide distance, contact forces, stored energy (ALLSE: strain + contact
//! springs), cumulative viscous dissipation (ALLCD), interface friction work (ALLFD, zero for a
//! frictionless interface), contact fraction and penetration (from the caller's `observe`);
//! and the external work: the surface's
//! `∫ F_x d(shift)` plus the top load's `∫ P d(−u_top)` (trapezoidal).

use crate::error::FeError;
use crate::friction_estimator::{FrictionEstimator, SlidingSample};
use crate::linear_solver::LinearSolver;
use crate::model::{CellModel, Evaluation};
use crate::newton::{CellStep, Converged, NewtonSettings};
use crate::procedures::increment::{cut_back, IncrementControl};
use crate::procedures::predictor::{Predictor, PredictorMemory};
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};

pub use crate::procedures::increment::snapped_increment;
pub use crate::procedures::staged::solve_in_stages;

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
    /// Relative change of the per-period µ (of the steady test's estimator) below which
    /// sliding is steady (default 0.005).
    pub steady_tolerance: f64,
    /// Relative residual tolerance (× total load).
    pub relative_tolerance: f64,
    /// Newton's increment test of a sliding step: the error a step leaves, relative to the
    /// face element (× `mesh.contact_size`; [`DEFAULT_RELATIVE_INCREMENT_TOLERANCE`]).
    pub relative_increment_tolerance: f64,
    /// Newton settings.
    pub newton: NewtonSettings,
}

/// The default of [`SlidingSettings::relative_increment_tolerance`]: 10⁻⁵ of a face element,
/// far below what any output resolves and above the residual floor.
pub const DEFAULT_RELATIVE_INCREMENT_TOLERANCE: f64 = 1e-5;

/// What a sliding run recorded.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlidingReport {
    /// Per-step record (acceleration and constant speed).
    pub history: crate::friction_estimator::SlidingHistory,
    /// Index of the first constant-speed sample.
    pub steady_start: usize,
    /// Steps.
    pub steps: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// Of these, chord steps (solves with an earlier iterate's factorisation).
    pub chord_iterations: usize,
    /// Newton iterations of the attempts that failed and were cut back.
    pub failed_newton_iterations: usize,
    /// Cut-backs.
    pub cutbacks: usize,
    /// Steps accepted with the residual above its tolerance
    /// ([`crate::newton::Converged::loose`]).
    pub loose_steps: usize,
    /// Steady state reached (else stopped at `max_periods`).
    pub steady: bool,
    /// Constant-speed periods slid.
    pub periods: f64,
    /// Per-period µ of the steady test's estimator after each constant-speed period.
    pub period_mu: Vec<f64>,
    /// Seconds in factorisation and solves.
    pub factorisation_seconds: f64,
    /// Seconds in solves.
    pub solve_seconds: f64,
}

/// Measures `(contact fraction, penetration depth)` of the committed cell state.
pub type ContactObserver<'a> = &'a dyn Fn(&CellModel, &CellState) -> (f64, f64);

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

/// Slides the indented cell `state` at the top load it carries; `steady` is the estimator
/// whose per-period µ decides when sliding is steady (the reaction-force µ in hysfric).
pub fn slide(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    state: CellState,
    start: SlidingStart,
    s: &SlidingSettings,
    observe: ContactObserver,
    steady: &dyn FrictionEstimator,
) -> Result<(CellState, SlidingReport), FeError> {
    let begin = SlideBegin::Start(state, start);
    match slide_monitored(model, solver, begin, s, observe, steady, &mut Unmonitored)? {
        SlideEnd::Finished(state, report) => Ok((state, report)),
        SlideEnd::Stopped(_) => Err(FeError::Invalid("an unmonitored slide cannot stop".into())),
    }
}

/// Where a slide starts: the indented cell, or a checkpoint of an earlier slide of the same
/// model and settings.
#[derive(Debug, Clone)]
pub enum SlideBegin {
    /// The end of the indentation.
    Start(CellState, SlidingStart),
    /// A checkpoint ([`SlideMonitor::checkpoint`]).
    Resume(Box<SlideCheckpoint>),
}

/// How a slide ended.
#[derive(Debug, Clone)]
pub enum SlideEnd {
    /// Steady, or at `max_periods`: the final state and the record.
    Finished(CellState, SlidingReport),
    /// Stopped at a step boundary on the monitor's request, with the checkpoint it was given.
    Stopped(SlideCheckpoint),
}

/// What a slide does at a step boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Go on.
    Continue,
    /// Hand the monitor a checkpoint, then go on.
    Checkpoint,
    /// Hand the monitor a checkpoint and stop ([`SlideEnd::Stopped`]).
    Stop,
}

/// Watches a slide at each step boundary: decides whether to keep a checkpoint and whether to
/// stop (an interrupted run), and keeps the checkpoints it asks for.
pub trait SlideMonitor {
    /// After `steps` accepted sliding steps.
    fn boundary(&mut self, steps: usize) -> Boundary;
    /// Keeps `checkpoint` (writes it); an error stops the slide.
    fn checkpoint(&mut self, checkpoint: &SlideCheckpoint) -> Result<(), FeError>;
    /// The slide cannot go on: `report` is its record up to the last converged step (kept
    /// so that a failure loses nothing that was computed).
    fn failed(&mut self, _report: &SlidingReport) {}
    /// A step was accepted: `state` is its committed configuration and `sample` its record
    /// (for output written while sliding: field snapshots, progress).
    fn accepted(&mut self, _model: &CellModel, _state: &CellState, _sample: &SlidingSample) {}
}

/// The monitor of a slide that runs to its end.
pub struct Unmonitored;

impl SlideMonitor for Unmonitored {
    fn boundary(&mut self, _steps: usize) -> Boundary {
        Boundary::Continue
    }
    fn checkpoint(&mut self, _checkpoint: &SlideCheckpoint) -> Result<(), FeError> {
        Ok(())
    }
}

/// Everything a slide carries from one step boundary to the next. A slide resumed from it
/// with the same model and settings continues exactly as the uninterrupted one: the same
/// arithmetic on the same numbers, so the same results bit for bit (the model, the solver
/// and the predictor's translation operator are rebuilt from the scene).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlideCheckpoint {
    /// The committed cell state: fields, branch history, contact multipliers, stick points.
    pub state: CellState,
    /// The record so far (the sample history, counts and per-period µ).
    pub report: SlidingReport,
    predictor: PredictorMemory,
    increment: IncrementControl,
    sample: SlidingSample,
    slid: f64,
    time: f64,
    steady_slid: f64,
    next_period_end: f64,
}

impl SlideCheckpoint {
    /// Distance slid, µm.
    pub fn slid_um(&self) -> f64 {
        self.slid
    }
}

/// [`slide`] from `begin`, with `monitor` asked at every step boundary.
pub fn slide_monitored(
    model: &mut CellModel,
    solver: &mut dyn LinearSolver,
    begin: SlideBegin,
    s: &SlidingSettings,
    observe: ContactObserver,
    steady: &dyn FrictionEstimator,
    monitor: &mut dyn SlideMonitor,
) -> Result<SlideEnd, FeError> {
    if !(s.speed.is_finite() && s.speed > 0.0 && s.slide_increment > 0.0) {
        return Err(FeError::Invalid(
            "sliding needs a positive speed and slide increment".into(),
        ));
    }
    let top = model
        .dofs
        .top_vertical
        .ok_or_else(|| FeError::Invalid("sliding needs the shared-vertical top".into()))?;
    // Slide distance of the acceleration: v t_acc / 2.
    let acc_distance = 0.5 * s.speed * s.acceleration_time;
    let mut run = match begin {
        SlideBegin::Start(state, start) => {
            let mut run = Sliding::begin(model, solver, state, s, top, observe)?;
            run.record_start(start)?;
            run.next_period_end = if acc_distance > 0.0 { f64::INFINITY } else { run.period };
            run
        }
        SlideBegin::Resume(checkpoint) => Sliding::resume(model, solver, *checkpoint, s, top, observe)?,
    };
    loop {
        let accelerating = run.slid < acc_distance - 1e-12;
        let ds = if accelerating {
            run.increment.current.min(acc_distance - run.slid)
        } else {
            run.increment.current
        };
        if let Err(e) = run.step(ds, acc_distance) {
            monitor.failed(&run.report);
            return Err(e);
        }
        monitor.accepted(run.model, &run.state, &run.sample);
        if accelerating && run.slid >= acc_distance - 1e-12 {
            run.report.steady_start = run.report.history.samples.len() - 1;
            run.steady_slid = run.slid;
            run.next_period_end = run.slid + run.period;
        }
        if !accelerating && run.slid >= run.next_period_end - 1e-9 {
            if run.period_ended(steady) {
                break;
            }
            run.next_period_end += run.period;
        }
        match monitor.boundary(run.report.steps) {
            Boundary::Continue => {}
            Boundary::Checkpoint => monitor.checkpoint(&run.checkpoint())?,
            Boundary::Stop => {
                let checkpoint = run.checkpoint();
                monitor.checkpoint(&checkpoint)?;
                return Ok(SlideEnd::Stopped(checkpoint));
            }
        }
    }
    run.report.periods = (run.slid - run.steady_slid) / run.period;
    Ok(SlideEnd::Finished(run.state, run.report))
}

/// A running slide: the model, its state, the record and the step controls.
struct Sliding<'m, 'o> {
    model: &'m mut CellModel,
    solver: &'m mut dyn LinearSolver,
    state: CellState,
    settings: &'m SlidingSettings,
    observe: ContactObserver<'o>,
    matrix: CscMatrix,
    ns: NewtonSettings,
    report: SlidingReport,
    predictor: Predictor,
    increment: IncrementControl,
    /// The last recorded sample.
    sample: SlidingSample,
    /// Total top load, µm·MPa.
    total: f64,
    top: usize,
    period: f64,
    spacing: f64,
    slid: f64,
    time: f64,
    /// Slide distance where constant speed began, µm.
    steady_slid: f64,
    /// Slide distance at which the current constant-speed period ends, µm (∞ while
    /// accelerating).
    next_period_end: f64,
}

impl<'m, 'o> Sliding<'m, 'o> {
    fn begin(
        model: &'m mut CellModel,
        solver: &'m mut dyn LinearSolver,
        state: CellState,
        settings: &'m SlidingSettings,
        top: usize,
        observe: ContactObserver<'o>,
    ) -> Result<Self, FeError> {
        let total = state.load;
        let mut ns = settings.newton;
        ns.residual_tolerance = settings.relative_tolerance * total;
        ns.increment_tolerance = settings.relative_increment_tolerance * model.mesh.contact_size;
        let n = model.size();
        Ok(Self {
            matrix: model.matrix(),
            predictor: Predictor::new(model, n),
            period: model.surface.period(),
            spacing: model.mesh.contact_size,
            increment: IncrementControl::new(settings.slide_increment),
            model,
            solver,
            state,
            settings,
            observe,
            ns,
            report: SlidingReport::default(),
            sample: SlidingSample::default(),
            total,
            top,
            slid: 0.0,
            time: 0.0,
            steady_slid: 0.0,
            next_period_end: f64::INFINITY,
        })
    }

    /// The slide as it was at `c`.
    fn resume(
        model: &'m mut CellModel,
        solver: &'m mut dyn LinearSolver,
        c: SlideCheckpoint,
        settings: &'m SlidingSettings,
        top: usize,
        observe: ContactObserver<'o>,
    ) -> Result<Self, FeError> {
        // The shapes of the model's state, without building one (the history alone may take
        // gigabytes).
        let history_values = model.history_slot() * model.mesh.elements.len();
        let face = model.mesh.bottom.len();
        let shapes = [
            ("unknowns", c.state.u.len(), model.size()),
            ("history values", c.state.history_committed.len(), history_values),
            ("face multipliers", c.state.multipliers.len(), face),
            ("stick points", c.state.stick_points.len(), face),
        ];
        if let Some((what, have, want)) = shapes.into_iter().find(|(_, have, want)| have != want) {
            return Err(FeError::Invalid(format!(
                "the checkpoint has {have} {what}, the model {want}: it is of another model"
            )));
        }
        let mut state = c.state;
        state.restore_trial();
        let mut run = Self::begin(model, solver, state, settings, top, observe)?;
        run.predictor = Predictor::remembering(run.model, run.model.size(), c.predictor);
        run.report = c.report;
        run.increment = c.increment;
        run.sample = c.sample;
        run.slid = c.slid;
        run.time = c.time;
        run.steady_slid = c.steady_slid;
        run.next_period_end = c.next_period_end;
        Ok(run)
    }

    /// What the slide carries to its next step.
    fn checkpoint(&self) -> SlideCheckpoint {
        SlideCheckpoint {
            state: self.state.clone(),
            report: self.report.clone(),
            predictor: self.predictor.memory(),
            increment: self.increment,
            sample: self.sample,
            slid: self.slid,
            time: self.time,
            steady_slid: self.steady_slid,
            next_period_end: self.next_period_end,
        }
    }

    /// The first record: the Coulomb interface acts from here on (its stick points start
    /// where the nodes are), and the start's forces and energies.
    fn record_start(&mut self, start: SlidingStart) -> Result<(), FeError> {
        let load = StepLoad {
            dt: 0.0,
            shift: self.state.shift,
            load: self.total,
            friction: true,
            ..StepLoad::default()
        };
        let u = self.state.u.clone();
        self.model.commit_contact(&mut self.state, &load, &u);
        let mut r = vec![0.0; u.len()];
        let e0 = self.model.evaluate(&mut self.state, &load, &u, &mut r, None, true)?;
        let (fraction0, penetration0) = (self.observe)(self.model, &self.state);
        let stored0 = if start.stored_energy > 0.0 {
            start.stored_energy
        } else {
            e0.stored_energy + e0.contact_energy
        };
        self.time = start.time_s;
        self.sample = SlidingSample {
            time_s: start.time_s,
            slide_um: 0.0,
            force_x: e0.contact_force[0],
            force_y: e0.contact_force[1],
            stored_energy: stored0,
            viscous_dissipation: start.dissipation,
            friction_work: 0.0,
            contact_fraction: fraction0,
            penetration_um: penetration0,
            // The start's external work is taken as what it holds stored and dissipated (the
            // caller's indentation: its few load increments do not resolve the stiffening
            // contact's force–displacement path well enough for a trapezoidal work sum).
            external_work: stored0 + start.dissipation,
            top_displacement_um: u[self.top],
        };
        self.report.history.period_um = self.period;
        self.report.history.samples.push(self.sample);
        Ok(())
    }

    /// Time to slide from `slid` by `ds` µm: at constant speed, or on the ramp
    /// `s(t) = v t²/(2 t_acc)` while accelerating.
    fn time_step(&self, ds: f64, acc_distance: f64) -> f64 {
        let s = self.settings;
        if self.slid + ds <= acc_distance + 1e-12 && s.acceleration_time > 0.0 {
            let t_of = |d: f64| (2.0 * d * s.acceleration_time / s.speed).sqrt();
            t_of(self.slid + ds) - t_of(self.slid)
        } else {
            ds / s.speed
        }
    }

    /// One converged slide step of (at first) `ds` µm, cut back until it converges.
    fn step(&mut self, mut ds: f64, acc_distance: f64) -> Result<(), FeError> {
        let mut attempts = 0;
        let mut residuals = Vec::new();
        // Stages the step's predictor residual is relaxed in (see `solve_in_stages`).
        let mut stages = 1;
        loop {
            let load = StepLoad {
                dt: self.time_step(ds, acc_distance),
                shift: -(self.slid + ds),
                load: self.total,
                friction: true,
                ..StepLoad::default()
            };
            let mut prediction =
                self.predictor
                    .predict(&self.model.mesh, &self.model.dofs, &self.state.u, ds, self.spacing);
            let mut system = CellStep {
                model: self.model,
                state: &mut self.state,
                load,
            };
            let ns = self.ns;
            match solve_in_stages(
                &mut system,
                self.solver,
                &mut self.matrix,
                &mut prediction.trial,
                &ns,
                stages,
            ) {
                Ok(c) => {
                    tracing::debug!(
                        slid = self.slid + ds,
                        ds,
                        iterations = c.iterations,
                        tangent_free = c.tangent_free_trials,
                        attempts,
                        stages,
                        fx = c.evaluation.contact_force[0],
                        contact = c.evaluation.nodes_in_contact,
                        top = prediction.trial[self.top],
                        "sliding step"
                    );
                    self.predictor
                        .record(&prediction.trial, &prediction.translated, ds, self.spacing);
                    self.accept(&c, &load, &prediction.trial, ds);
                    self.increment.converged(ds, attempts);
                    return Ok(());
                }
                Err(e) => {
                    tracing::debug!(slid = self.slid, ds, stages, error = %e, "sliding step failed");
                    if let FeError::NotConverged { iterations, .. } = e {
                        self.report.failed_newton_iterations += iterations;
                    }
                    residuals.push(match e {
                        FeError::NotConverged { residual_norm, .. } => residual_norm,
                        _ => f64::NAN,
                    });
                    attempts += 1;
                    self.report.cutbacks += 1;
                    if attempts > 9 {
                        return Err(FeError::SlideFailed {
                            time_s: self.time,
                            slid_um: self.slid,
                            step: self.report.steps + 1,
                            periods: if self.next_period_end.is_finite() {
                                (self.slid - self.steady_slid) / self.period
                            } else {
                                0.0
                            },
                            cutbacks: self.report.cutbacks,
                            residuals,
                            last_error: e.to_string(),
                        });
                    }
                    (ds, stages) = cut_back(ds, self.spacing, stages);
                }
            }
        }
    }

    /// Commits a converged step of `ds` µm to `u` and books it: the energy ledger (the
    /// surface's `F_x ds` and the top load's work, trapezoidal) and the observed contact.
    fn accept(&mut self, c: &Converged, load: &StepLoad, u: &[f64], ds: f64) {
        self.report.newton_iterations += c.iterations;
        self.report.chord_iterations += c.chord_iterations;
        self.report.loose_steps += usize::from(c.loose);
        self.report.factorisation_seconds += c.factorisation_seconds;
        self.report.solve_seconds += c.solve_seconds;
        let ev: Evaluation = c.evaluation;
        let (top, total) = (self.top, self.total);
        let work = 0.5 * (self.sample.force_x + ev.contact_force[0]) * (-ds) + total * -(u[top] - self.state.u[top]);
        self.model.commit(&mut self.state, load, u);
        self.slid += ds;
        self.time += load.dt;
        let (fraction, penetration) = (self.observe)(self.model, &self.state);
        self.sample = SlidingSample {
            time_s: self.time,
            slide_um: self.slid,
            force_x: ev.contact_force[0],
            force_y: ev.contact_force[1],
            stored_energy: ev.stored_energy + ev.contact_energy,
            viscous_dissipation: self.sample.viscous_dissipation + ev.dissipation,
            friction_work: self.state.friction_work,
            contact_fraction: fraction,
            penetration_um: penetration,
            external_work: self.sample.external_work + work,
            top_displacement_um: u[top],
        };
        self.report.history.samples.push(self.sample);
        self.report.steps += 1;
    }

    /// At the end of a constant-speed period: books the period's µ and says whether sliding
    /// is steady (the µ of the last two periods within the tolerance) or at its period limit.
    fn period_ended(&mut self, steady: &dyn FrictionEstimator) -> bool {
        let s = self.settings;
        let mu = steady.mu(&self.report.history).unwrap_or(0.0);
        self.report.period_mu.push(mu);
        let k = self.report.period_mu.len();
        tracing::info!(period = k, mu, "sliding period");
        if k >= s.min_periods.max(2) {
            let prev = self.report.period_mu[k - 2];
            if (mu - prev).abs() <= s.steady_tolerance * mu.abs() + 1e-6 {
                self.report.steady = true;
                return true;
            }
        }
        k >= s.max_periods
    }
}
