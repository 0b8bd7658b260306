//! `hysfric sweep`: many scenes in parallel (rayon), with a progress bar and ETA (indicatif),
//! resumable (a scene whose `summary.json` exists in the output directory is skipped; results
//! are written atomically, so an interrupted run leaves no half result), and the study-style
//! table (Markdown and CSV) of µ_force, µ_energy, µ0, h, the material's E', tan δ at v/λ, the
//! energy balance error and the steps in which the rubber crosses a contact.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::error::AppError;
use crate::output::write_atomic;
use crate::scene::Scene;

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

fn run_one(scene_file: &Path, dir: &Path, overrides: &[String]) -> Result<(), AppError> {
    crate::dispatch::run_scene(Scene::load(scene_file, overrides)?, dir).map(|_| ())
}

/// What a sweep did: its table (Markdown) and the scenes that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// The table, as written to `table.md`.
    pub table: String,
    /// Stems of the scenes that failed.
    pub failed: Vec<String>,
}

/// Runs the scenes with `jobs` parallel jobs into `out/<scene stem>/`, each with the
/// `--set`-style `overrides`; writes the table and returns it with the failed scenes.
pub fn sweep(files: &[PathBuf], out: &Path, jobs: usize, overrides: &[String]) -> Result<SweepOutcome, AppError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| AppError::Invalid(e.to_string()))?;
    let bar = ProgressBar::new(files.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} scenes, ETA {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let outcomes: Vec<(PathBuf, Result<bool, String>)> = pool.install(|| {
        files
            .par_iter()
            .map(|f| {
                let stem = f
                    .file_stem()
                    .map_or("scene".into(), |s| s.to_string_lossy().to_string());
                let dir = out.join(&stem);
                let r = if dir.join("summary.json").exists() {
                    Ok(false)
                } else {
                    bar.set_message(format!("running {stem}"));
                    isolated(|| run_one(f, &dir, overrides))
                };
                bar.inc(1);
                (f.clone(), r)
            })
            .collect()
    });
    bar.finish_with_message("done");
    let failed = outcomes
        .iter()
        .filter(|(_, r)| r.is_err())
        .map(|(f, _)| {
            f.file_stem()
                .map_or("scene".into(), |s| s.to_string_lossy().to_string())
        })
        .collect();
    Ok(SweepOutcome {
        table: table(&outcomes, out)?,
        failed,
    })
}

/// Runs one scene so that its failure, a panic included, stays its own: the panic's message
/// becomes the scene's error and the sweep goes on (the scene's state is its own, built
/// afresh by `run_one`).
fn isolated(run: impl FnOnce() -> Result<(), AppError>) -> Result<bool, String> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
        Ok(r) => r.map(|_| true).map_err(|e| e.to_string()),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(format!("panicked: {what} (a bug: please report it with the scene)"))
        }
    }
}

fn field(v: &serde_json::Value, k: &str) -> String {
    v.get(k).and_then(|x| x.as_f64()).map_or("–".into(), |x| {
        if x != 0.0 && x.abs() < 0.01 {
            format!("{x:.3e}")
        } else {
            format!("{x:.4}")
        }
    })
}

/// The study-style table from the summaries (Markdown; CSV written beside).
fn table(outcomes: &[(PathBuf, Result<bool, String>)], out: &Path) -> Result<String, AppError> {
    let mut md = String::from("| scene | µ_force | µ_energy | µ0 | h (µm) | contact fraction | E' at v/λ (MPa) | tan δ at v/λ | steady | balance error (fraction) | steps a contact | status |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mut csv = String::from("scene,mu_force,mu_energy,mu_semi_analytical,penetration_um,contact_fraction,storage_at_excitation_mpa,tan_delta_at_excitation,steady,energy_balance_error,steps_per_contact,status\n");
    for (f, r) in outcomes {
        let stem = f
            .file_stem()
            .map_or("scene".into(), |s| s.to_string_lossy().to_string());
        let summary = std::fs::read_to_string(out.join(&stem).join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        let status = match r {
            Ok(true) => "ran".to_string(),
            Ok(false) => "already done".to_string(),
            Err(e) => format!("failed: {}", e.replace('|', "/").replace(',', ";")),
        };
        let v = summary.unwrap_or(serde_json::Value::Null);
        let mu = if v.get("mu_force").is_some() {
            field(&v, "mu_force")
        } else {
            field(&v, "mu_spectral")
        };
        let cells = [
            mu,
            field(&v, "mu_energy"),
            field(&v, "mu_semi_analytical"),
            field(&v, "penetration_um"),
            field(&v, "contact_fraction"),
            field(&v, "storage_at_excitation_mpa"),
            field(&v, "tan_delta_at_excitation"),
            v.get("steady").map_or("–".into(), |s| s.to_string()),
            field(&v, "energy_balance_error"),
            field(&v, "steps_per_contact"),
        ];
        let _ = writeln!(md, "| {stem} | {} | {status} |", cells.join(" | "));
        let _ = writeln!(csv, "{stem},{},{status}", cells.join(","));
    }
    write_atomic(&out.join("table.md"), &md)?;
    write_atomic(&out.join("table.csv"), &csv)?;
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panicking scene is one failed row, not the end of the sweep.
    #[test]
    fn a_panicking_scene_is_isolated() {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r = isolated(|| panic!("index out of bounds"));
        std::panic::set_hook(hook);
        let err = r.unwrap_err();
        assert!(err.contains("panicked: index out of bounds"), "{err}");
        assert_eq!(isolated(|| Ok(())), Ok(true));
        let bad = AppError::Invalid("bad".into()).to_string();
        assert_eq!(isolated(|| Err(AppError::Invalid("bad".into()))), Err(bad));
    }
}
