//! `hysfric sweep` on this machine: the study's tasks in parallel (rayon), with a progress
//! bar and ETA (indicatif). A task whose directory holds a complete summary of its scene is
//! done and skipped; one that failed before is reported, and rerun only with
//! `--retry-failed`; every other task runs. Each task runs isolated: its failure, a panic
//! included, is its own row and the others go on. Results are written atomically, so an
//! interrupted sweep leaves no half result and the next one picks up where it stopped.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::dispatch::run_scene_from;
use crate::error::AppError;
use crate::scene::Scene;

use super::collect::{collect, task_state, Collection, TaskState};
use super::manifest::{Manifest, Task};

/// The scene files named by `inputs` (directories give their `*.ron`, sorted).
pub fn collect_scenes(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, AppError> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut in_dir: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| AppError::Io {
                    path: p.clone(),
                    source,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == "ron"))
                .collect();
            in_dir.sort();
            files.extend(in_dir);
        } else if p.exists() {
            files.push(p.clone());
        } else {
            return Err(AppError::Invalid(format!(
                "{}: no such scene file or directory",
                p.display()
            )));
        }
    }
    if files.is_empty() {
        return Err(AppError::Invalid("no scene files (*.ron) found".into()));
    }
    Ok(files)
}

/// What one task did in this sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// It ran (and succeeded or failed: the table says).
    Ran,
    /// It was done already.
    AlreadyDone,
    /// It had failed before and was left so (no `--retry-failed`).
    FailedBefore,
    /// It was not started, or stopped at a checkpoint, because the sweep was interrupted.
    Interrupted,
    /// Its scene does not resolve (a syntax error, a missing file): nothing to run until it
    /// is fixed.
    Unresolvable,
}

/// What a sweep did: the collected study and each task's action.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// The table and the failed and missing tasks.
    pub collection: Collection,
    /// Each task's action, in task order.
    pub actions: Vec<Action>,
}

impl SweepOutcome {
    /// How many tasks took `action`.
    pub fn count(&self, action: Action) -> usize {
        self.actions.iter().filter(|a| **a == action).count()
    }

    /// `Err(SweepInterrupted)` when the sweep was interrupted with tasks unfinished.
    pub fn finished(&self) -> Result<(), AppError> {
        match self.count(Action::Interrupted) {
            0 => Ok(()),
            unfinished => Err(AppError::SweepInterrupted { unfinished }),
        }
    }
}

/// Runs the scenes with `jobs` parallel jobs into `out/<scene stem>/`, each with the
/// `--set`-style `overrides` (the study's manifest and resolved scenes go into `out` as
/// well); writes the table and returns it with what each task did.
pub fn sweep(
    files: &[PathBuf],
    out: &Path,
    jobs: usize,
    overrides: &[String],
    retry_failed: bool,
) -> Result<SweepOutcome, AppError> {
    sweep_points(files, out, jobs, overrides, retry_failed, None)
}

/// [`sweep`] with every scene run at each of `points` ([`super::points`]): a steady-state
/// scene's points in order, each from the previous one's converged state.
pub fn sweep_points(
    files: &[PathBuf],
    out: &Path,
    jobs: usize,
    overrides: &[String],
    retry_failed: bool,
    points: Option<(crate::steady_curve::Axis, &[f64])>,
) -> Result<SweepOutcome, AppError> {
    let specs = super::points::tasks(files, overrides, points)?;
    let manifest = Manifest::build_tasks(&specs, overrides, out)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| AppError::Invalid(e.to_string()))?;
    let bar = ProgressBar::new(manifest.tasks.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} scenes, ETA {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    // Units of work: a chain's tasks in order (each continuing from the previous one when
    // it ran here), every other task alone; units run in parallel.
    let mut units: Vec<Vec<&Task>> = Vec::new();
    for task in &manifest.tasks {
        match units.last_mut() {
            Some(unit) if task.chain.is_some() && unit[0].chain == task.chain => unit.push(task),
            _ => units.push(vec![task]),
        }
    }
    let mut actions: Vec<(usize, Action)> = pool.install(|| {
        units
            .par_iter()
            .flat_map_iter(|unit| {
                let mut previous: Option<(fe_core::CellState, f64)> = None;
                let mut done = Vec::with_capacity(unit.len());
                for task in unit {
                    let modulus = storage_at_excitation(out, task);
                    // Continue only from a neighbour of nearly the same stiffness: from a point
                    // much stiffer or softer the indentation is the better start.
                    let start = previous
                        .as_ref()
                        .filter(|(_, e)| modulus.is_some_and(|m| (m / e).max(e / m) <= CONTINUATION_RATIO))
                        .map(|(s, _)| s);
                    let action = match task_state(out, task) {
                        _ if task.error.is_some() => Action::Unresolvable,
                        TaskState::Done => Action::AlreadyDone,
                        TaskState::Failed(_) if !retry_failed => Action::FailedBefore,
                        _ if crate::interrupt::requested() => Action::Interrupted,
                        _ => {
                            bar.set_message(format!("running {}", task.name));
                            match run_task_from(out, task, start) {
                                Err(AppError::Interrupted { .. }) => Action::Interrupted,
                                Err(e) => {
                                    tracing::warn!("{}: {e}", task.name);
                                    previous = None;
                                    Action::Ran
                                }
                                Ok(state) => {
                                    previous = state.zip(modulus);
                                    Action::Ran
                                }
                            }
                        }
                    };
                    if action != Action::Ran {
                        // A point not solved here gives nothing to continue from.
                        previous = None;
                    }
                    bar.inc(1);
                    done.push((task.index, action));
                }
                done
            })
            .collect()
    });
    actions.sort_by_key(|(i, _)| *i);
    let actions: Vec<Action> = actions.into_iter().map(|(_, a)| a).collect();
    bar.finish_with_message("done");
    Ok(SweepOutcome {
        collection: collect(&manifest, out)?,
        actions,
    })
}

/// A chain's point continues from the previous one when their storage moduli at the
/// excitation frequency differ by at most this factor. Measured on A with joint40 (150, 25, 0,
/// −35 °C: moduli 2.0×, 1.4×, 5.8× apart): continuation took 2–4× the Newton iterations of the
/// indentation start; `hysfric steady-curve` found it halves them between close points.
pub const CONTINUATION_RATIO: f64 = 1.25;

/// The storage modulus (MPa) of `task`'s scene at its excitation frequency v/λ, `None` when
/// it cannot be had.
fn storage_at_excitation(dir: &Path, task: &Task) -> Option<f64> {
    let scene = Scene::load(&dir.join(task.scene.as_ref()?), &[]).ok()?;
    let surface = scene.surface.build_in(scene.base_dir.as_deref()).ok()?;
    let lv = scene.material.linear_viscoelastic(scene.base_dir.as_deref()).ok()?;
    let f = 1e3 * scene.loading.speed_mm_s / surface.period();
    lv.tensile_modulus(f, scene.temperature_c).ok().map(|e| e.storage)
}

/// Runs one task of the study in `dir`: its resolved scene into `dir/<name>/`, continuing
/// from the checkpoint an interrupted sweep left there, as a SLURM array task does
/// (`hysfric run DIR/scenes/NNNN.ron --out DIR/<name> --skip-done`, or `--resume DIR/<name>`);
/// a failure is recorded in the task's `summary.json` by [`run_scene`].
pub fn run_task(dir: &Path, task: &Task) -> Result<(), AppError> {
    run_task_from(dir, task, None).map(|_| ())
}

/// [`run_task`], a steady-state task starting from `start` (the previous point of its chain)
/// and giving its converged state; a continuation that fails is solved again from the
/// indentation.
fn run_task_from(
    dir: &Path,
    task: &Task,
    start: Option<&fe_core::CellState>,
) -> Result<Option<fe_core::CellState>, AppError> {
    let file = task.scene.as_ref().ok_or_else(|| {
        AppError::Invalid(format!(
            "{}: {}",
            task.source.display(),
            task.error.as_deref().unwrap_or("does not resolve")
        ))
    })?;
    let scene = Scene::load(&dir.join(file), &[])?;
    let out = dir.join(&task.name);
    match run_scene_from(scene.clone(), &out, crate::dispatch::Resume::IfFound, start) {
        Err(e) if start.is_some() && !matches!(e, AppError::Interrupted { .. }) => {
            tracing::warn!(
                "{}: continuing from the previous point failed ({e}); solving it from its indentation",
                task.name
            );
            run_scene_from(scene, &out, crate::dispatch::Resume::IfFound, None).map(|(_, s)| s)
        }
        r => r.map(|(_, s)| s),
    }
}
