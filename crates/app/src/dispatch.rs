//! The one place that chooses the estimator of a scene: the finite-element cell or the
//! spectral half-plane solver (`estimator: Spectral(..)`). `run`, `check` and `sweep` go
//! through here.

use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use crate::checkpoint::RunCheckpoint;
use crate::error::AppError;
use crate::output::{human_summary, write_run, write_summary, Provenance, RunResult};
use crate::scene::{EstimatorSpec, Scene};
use crate::simulation::{Checkpointing, Simulation};
use crate::spectral_cmd::{self, SpectralSummary};

/// What running a scene gave.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// A finite-element run.
    FiniteElement(Box<RunResult>, Vec<String>),
    /// A spectral steady-sliding solve.
    Spectral(SpectralSummary, Vec<String>),
}

/// Runs `scene` with its estimator and writes the results into `dir`: `summary.json` (the
/// header with `complete: true` and the scene hash, the results, the resolved scene),
/// `contact_pressure.csv`, and `history.csv` or `deformed_profile.csv`.
///
/// The scene runs resolved ([`Scene::resolved`]), so a sweep task loading the resolved file
/// runs the very same computation. A transient run keeps `dir/checkpoint.bin` while it
/// slides (every `output.checkpoint_every` steps and on an interrupt, which ends in
/// [`AppError::Interrupted`]); with `resume` it continues from that checkpoint, which must be
/// of this scene ([`Resume`]). A run that fails, a panic included (a bug, and its message
/// says so), records its error in a `summary.json` with `complete: false` before the error is
/// returned; so does a scene that cannot be resolved or a checkpoint that cannot be read.
pub fn run_scene(scene: Scene, dir: &Path, resume: Resume) -> Result<Outcome, AppError> {
    run_scene_from(scene, dir, resume, None).map(|(o, _)| o)
}

/// [`run_scene`], a steady-state scene starting from `start` when given (the converged state
/// of the previous point of a sweep, on the same mesh) and returning its converged state.
pub fn run_scene_from(
    scene: Scene,
    dir: &Path,
    resume: Resume,
    start: Option<&fe_core::CellState>,
) -> Result<(Outcome, Option<fe_core::CellState>), AppError> {
    let scene = scene.resolved()?;
    let hash = scene.hash()?;
    let checkpoint = match resume {
        Resume::No => Ok(None),
        Resume::Required => RunCheckpoint::read(dir, &hash).map(Some),
        Resume::IfFound if crate::checkpoint::matches(dir, &hash) => {
            RunCheckpoint::read(dir, &hash).map(Some).or_else(|e| {
                tracing::warn!("{e}; starting afresh");
                Ok(None)
            })
        }
        Resume::IfFound => {
            if crate::checkpoint::path(dir).exists() {
                tracing::warn!(
                    "{} is not a checkpoint of this scene; starting afresh (it will be overwritten)",
                    crate::checkpoint::path(dir).display()
                );
            }
            Ok(None)
        }
    };
    let resume = match checkpoint {
        Ok(c) => c,
        Err(e) => {
            record_failure(dir, &hash, &scene, &e);
            return Err(e);
        }
    };
    if resume.is_none() {
        clear_outputs(dir)?;
    }
    let keep = Checkpointing {
        dir: dir.to_path_buf(),
        every: scene.output.checkpoint_every,
        resume,
        scene_hash: hash.clone(),
    };
    let outcome = match catch_unwind(AssertUnwindSafe(|| run_resolved(&scene, keep, dir, start))) {
        Ok(r) => r,
        Err(panic) => Err(AppError::Failed(panic_message(panic.as_ref()))),
    };
    match &outcome {
        // An interrupted run is not a failure: its checkpoint says where it stands.
        Ok(_) | Err(AppError::Interrupted { .. }) => {}
        Err(e) => record_failure(dir, &hash, &scene, e),
    }
    outcome
}

/// The files a run writes (a fresh run removes them first, so that no earlier run's file is
/// left beside the new results; other files in the directory are not touched).
pub const OUTPUTS: [&str; 12] = [
    "summary.json",
    "contact_pressure.csv",
    "history.csv",
    "deformed_profile.csv",
    "checkpoint.bin",
    crate::output::fields::PVD_FILE,
    "mu_history.svg",
    "contact_pressure.svg",
    "deformed_face.svg",
    "deformed_profile.svg",
    "report.md",
    "report.html",
];

fn clear_outputs(dir: &Path) -> Result<(), AppError> {
    crate::output::fields::clear(dir)?;
    for name in OUTPUTS {
        let file = dir.join(name);
        if file.exists() {
            if name == crate::checkpoint::FILE {
                tracing::warn!(
                    "starting afresh: {} of an interrupted run is removed (--resume {} would have continued it)",
                    file.display(),
                    dir.display()
                );
            }
            std::fs::remove_file(&file).map_err(|source| AppError::Io { path: file, source })?;
        }
    }
    Ok(())
}

/// Whether and how a run continues from `DIR/checkpoint.bin`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resume {
    /// Start afresh (a checkpoint there is overwritten).
    No,
    /// Continue from it; it must be a readable checkpoint of this scene.
    Required,
    /// Continue from it when it is a readable checkpoint of this scene, else start afresh
    /// (sweep and SLURM tasks: a stale checkpoint must not block a task for good).
    IfFound,
}

/// Writes the `complete: false` summary of a run of `scene` that stopped with `e`.
fn record_failure(dir: &Path, hash: &str, scene: &Scene, e: &AppError) {
    let failed = Provenance::failed(hash, &e.to_string());
    if let Err(w) = write_summary::<()>(dir, &failed, None, scene) {
        tracing::warn!("could not record the failure in {}: {w}", dir.display());
    }
}

/// Whether `dir` already holds a complete run of the scene with hash `hash`.
pub fn is_done(dir: &Path, hash: &str) -> bool {
    Provenance::read(dir).is_some_and(|p| p.complete && p.scene_hash == hash)
}

fn run_resolved(
    scene: &Scene,
    keep: Checkpointing,
    dir: &Path,
    start: Option<&fe_core::CellState>,
) -> Result<(Outcome, Option<fe_core::CellState>), AppError> {
    let done = Provenance::complete(&keep.scene_hash);
    if let EstimatorSpec::Spectral { points } = scene.estimator {
        let (summary, plots) = spectral_cmd::run_with_plots(scene, points, dir)?;
        let mut written: Vec<String> = ["summary.json", "contact_pressure.csv", "deformed_profile.csv"]
            .into_iter()
            .map(String::from)
            .collect();
        written.extend(plots.iter().map(|(n, _)| n.clone()));
        written.extend(["report.md".to_string(), "report.html".to_string()]);
        crate::output::report::write_spectral(dir, scene, &summary, &plots, &written)?;
        write_summary(dir, &done, Some(&summary), scene)?;
        return Ok((Outcome::Spectral(summary, written), None));
    }
    let mut simulation = Simulation::new(scene.clone())?;
    if scene.output.vtk {
        simulation = simulation.with_fields(dir);
    }
    let (result, state) = if scene.procedure() == crate::scene::Procedure::SteadyState {
        let (r, st) = simulation.run_steady_from(start)?;
        (r, Some(st))
    } else {
        (simulation.run_kept(Some(keep))?, None)
    };
    if let Err(e) = refuse_non_finite(&result) {
        // The field snapshots written while it ran go too: nothing but the failure is left.
        let _ = crate::output::fields::clear(dir);
        let _ = std::fs::remove_file(dir.join(crate::output::fields::PVD_FILE));
        return Err(e);
    }
    let mut written = write_run(dir, &result)?;
    let snapshots = crate::output::fields::count(dir);
    if snapshots > 0 {
        written.push(format!(
            "{} + {}/ ({snapshots} snapshot{})",
            crate::output::fields::PVD_FILE,
            crate::output::fields::VTK_DIR,
            if snapshots == 1 { "" } else { "s" }
        ));
    }
    let plots = crate::plots::run::write(
        dir,
        &result,
        scene.loading.pressure_mpa,
        scene.surface.build_in(scene.base_dir.as_deref())?.period(),
    )?;
    written.extend(plots.iter().map(|(n, _)| n.clone()));
    written.extend(["report.md".to_string(), "report.html".to_string()]);
    written.insert(0, "summary.json".into());
    crate::output::report::write(dir, scene, &result, &plots, &written)?;
    write_summary(dir, &done, Some(&result.summary), scene)?;
    // Only now is the checkpoint not needed: the results are written.
    let file = crate::checkpoint::path(dir);
    if file.exists() {
        std::fs::remove_file(&file).map_err(|source| AppError::Io { path: file, source })?;
    }
    Ok((Outcome::FiniteElement(Box::new(result), written), state))
}

/// Stops a run whose results hold a NaN or an infinity, naming them, before anything is
/// written: no output file may carry one.
fn refuse_non_finite(result: &RunResult) -> Result<(), AppError> {
    let mut bad: Vec<String> = result.summary.non_finite().iter().map(|k| k.to_string()).collect();
    if let Some(i) = result.history.samples.iter().position(|s| !s.is_finite()) {
        bad.push(format!("the history from sample {i}"));
    }
    if bad.is_empty() {
        return Ok(());
    }
    Err(AppError::Failed(format!(
        "the run's {} came out NaN or infinite; nothing is written but this failure (a bug or a solve that \
         went unstable: please report the scene)",
        bad.join(", ")
    )))
}

/// A panic's message as an error: what panicked, and that it is a bug to report.
pub fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    format!("panicked: {what} (a bug: please report it with the scene)")
}

impl Outcome {
    /// The lines `hysfric run` prints after writing into `dir`.
    pub fn report(&self, dir: &Path) -> String {
        let mut out = String::new();
        match self {
            Outcome::Spectral(r, written) => {
                let _ = writeln!(
                    out,
                    "spectral  µ = {:.5e}, contact fraction {:.4}, penetration {:.4} µm, max pressure {:.4} MPa ({} points, {} active-set iterations, {:.3} s)",
                    r.mu_spectral, r.contact_fraction, r.penetration_um, r.max_pressure_mpa, r.points, r.active_set_iterations, r.wall_s
                );
                let _ = writeln!(out, "written   {}/{}", dir.display(), written.join(", "));
            }
            Outcome::FiniteElement(result, written) => {
                out.push_str(&human_summary(result));
                let _ = writeln!(out, "written   {}/{}", dir.display(), written.join(", "));
            }
        }
        out
    }
}

/// What `hysfric check` prints: the model `scene` would build with its estimator (validating
/// the scene on the way).
pub fn describe_model(scene: &Scene) -> Result<String, AppError> {
    let mut out = String::new();
    if let EstimatorSpec::Spectral { points } = scene.estimator {
        let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
        let lv = spectral_cmd::material(scene)?;
        postproc::spectral::SpectralSettings {
            points,
            ..Default::default()
        }
        .validate()
        .map_err(|e| AppError::Invalid(e.to_string()))?;
        let _ = writeln!(out, "scene is valid (spectral estimator)");
        let _ = writeln!(out, "surface   {}", surface.describe());
        let _ = writeln!(
            out,
            "material  G0 = {:.4} MPa, K = {} MPa, {} Prony terms",
            lv.shear,
            lv.bulk,
            lv.prony.len()
        );
        let _ = writeln!(out, "grid      {points} points over {} µm", surface.period());
    } else {
        let sim = Simulation::new(scene.clone())?;
        let m = sim.model();
        let _ = writeln!(out, "scene is valid");
        let _ = writeln!(out, "surface   {}", m.surface.describe());
        let _ = writeln!(out, "material  {}", m.law.name());
        let _ = writeln!(
            out,
            "contact   {}",
            m.contact.as_ref().map_or("none".into(), |c| c.name())
        );
        let _ = writeln!(out, "solver    {}", sim.solver_name());
        let _ = writeln!(
            out,
            "mesh      {} elements, {} nodes ({} hanging), {} layers, contact element {:.4} µm, max aspect {:.2}",
            m.mesh.elements.len(),
            m.mesh.nodes.len(),
            m.mesh.hanging.len(),
            m.mesh.layers,
            m.mesh.contact_size,
            m.mesh.max_aspect_ratio()
        );
        let _ = writeln!(out, "unknowns  {} DOFs", m.size());
    }
    let _ = writeln!(
        out,
        "loading   p = {} MPa, v = {} mm/s, T = {} °C",
        scene.loading.pressure_mpa, scene.loading.speed_mm_s, scene.temperature_c
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic becomes an error that says what panicked and that it is a bug.
    #[test]
    fn a_panic_becomes_a_bug_report() {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let text = catch_unwind(|| panic!("index out of bounds")).unwrap_err();
        let formatted = catch_unwind(|| panic!("row {} of {}", 3, 2)).unwrap_err();
        std::panic::set_hook(hook);
        let m = panic_message(text.as_ref());
        assert!(m.starts_with("panicked: index out of bounds (a bug"), "{m}");
        assert!(panic_message(formatted.as_ref()).contains("row 3 of 2"));
    }

    /// A NaN in any result stops the run before it is written, naming the result.
    #[test]
    fn non_finite_results_are_refused_by_name() {
        let scene =
            Scene::default_scene(&["mesh.contact_size_um=1.0".into(), "loading.speed_mm_s=0.0".into()]).unwrap();
        let mut result = Simulation::new(scene).unwrap().run().unwrap();
        assert!(result.summary.non_finite().is_empty());
        assert!(refuse_non_finite(&result).is_ok());
        result.summary.penetration_um = f64::NAN;
        result.summary.max_pressure_mpa = f64::INFINITY;
        assert_eq!(result.summary.non_finite(), ["penetration_um", "max_pressure_mpa"]);
        let e = refuse_non_finite(&result).unwrap_err().to_string();
        assert!(
            e.contains("penetration_um, max_pressure_mpa came out NaN or infinite"),
            "{e}"
        );
    }

    /// A run that fails records it in summary.json, with the scene's hash.
    #[test]
    fn a_failed_run_leaves_its_error() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::default_scene(&[
            "estimator=Spectral(points: 256)".into(),
            "loading.pressure_mpa=1e6".into(),
        ])
        .unwrap();
        let hash = scene.hash().unwrap();
        let err = run_scene(scene, dir.path(), Resume::No).unwrap_err();
        let p = Provenance::read(dir.path()).unwrap();
        assert_eq!(p, Provenance::failed(&hash, &err.to_string()));
        assert!(!is_done(dir.path(), &hash));
    }
}
