//! `hysfric sweep` on this machine: the study's tasks in parallel (rayon), with a progress
//! bar and ETA (indicatif). A task whose directory holds a complete summary of its scene is
//! done and skipped; one that failed before is reported, and rerun only with
//! `--retry-failed`; every other task runs. Each task runs isolated: its failure, a panic
//! included, is its own row and the others go on. Results are written atomically, so an
//! interrupted sweep leaves no half result and the next one picks up where it stopped.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::dispatch::run_scene;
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
    let manifest = Manifest::build(files, overrides, out)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| AppError::Invalid(e.to_string()))?;
    let bar = ProgressBar::new(manifest.tasks.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} scenes, ETA {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let actions: Vec<Action> = pool.install(|| {
        manifest
            .tasks
            .par_iter()
            .map(|task| {
                let action = match task_state(out, task) {
                    _ if task.error.is_some() => Action::Unresolvable,
                    TaskState::Done => Action::AlreadyDone,
                    TaskState::Failed(_) if !retry_failed => Action::FailedBefore,
                    _ if crate::interrupt::requested() => Action::Interrupted,
                    _ => {
                        bar.set_message(format!("running {}", task.name));
                        match run_task(out, task) {
                            Err(AppError::Interrupted { .. }) => Action::Interrupted,
                            Err(e) => {
                                tracing::warn!("{}: {e}", task.name);
                                Action::Ran
                            }
                            Ok(()) => Action::Ran,
                        }
                    }
                };
                bar.inc(1);
                action
            })
            .collect()
    });
    bar.finish_with_message("done");
    Ok(SweepOutcome {
        collection: collect(&manifest, out)?,
        actions,
    })
}

/// Runs one task of the study in `dir`: its resolved scene into `dir/<name>/`, continuing
/// from the checkpoint an interrupted sweep left there, as a SLURM array task does
/// (`hysfric run DIR/scenes/NNNN.ron --out DIR/<name> --skip-done`, or `--resume DIR/<name>`);
/// a failure is recorded in the task's `summary.json` by [`run_scene`].
pub fn run_task(dir: &Path, task: &Task) -> Result<(), AppError> {
    let file = task.scene.as_ref().ok_or_else(|| {
        AppError::Invalid(format!(
            "{}: {}",
            task.source.display(),
            task.error.as_deref().unwrap_or("does not resolve")
        ))
    })?;
    let scene = Scene::load(&dir.join(file), &[])?;
    run_scene(scene, &dir.join(&task.name), crate::dispatch::Resume::IfFound).map(|_| ())
}
