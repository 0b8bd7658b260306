//! `DIR/manifest.json`: the tasks of a study, each with its source scene, its resolved scene
//! file (`DIR/scenes/NNNN.ron`), its output directory and its resolved-scene hash. Paths in
//! the manifest are relative to `DIR`, so the directory can move (or be mounted elsewhere on
//! a cluster's nodes) as a whole.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::output::{write_atomic, HYSFRIC_VERSION};
use crate::scene::Scene;

/// Names of the study directory's own entries, which no task directory may take (nor any
/// name ending in `.partial`, the atomic writes' temporary files).
const RESERVED: [&str; 9] = [
    "scenes",
    "logs",
    "manifest.json",
    "table.md",
    "table.csv",
    "jobs.txt",
    "sweep.sbatch",
    "report.html",
    "mu_temperature.svg",
];

/// Whether a task may not be named `name`.
fn reserved(name: &str) -> bool {
    RESERVED.contains(&name) || name.ends_with(".partial")
}

/// The manifest's format version; a manifest of another format is refused.
pub const MANIFEST_FORMAT: u32 = 1;

/// One scene of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// Position in the study: the SLURM array index and the `NNNN` of its scene file.
    pub index: usize,
    /// The task's output directory under `DIR` and its row in the table: the scene file's
    /// stem (with `-NNNN` appended when two scenes share a stem).
    pub name: String,
    /// The scene file as given.
    pub source: PathBuf,
    /// The resolved scene file, relative to `DIR`; `None` when the scene does not resolve.
    pub scene: Option<PathBuf>,
    /// The resolved-scene hash ([`Scene::hash`]).
    pub hash: Option<String>,
    /// Why the scene does not resolve (a syntax error, a missing material file, …).
    pub error: Option<String>,
    /// The chain the task belongs to: the points of one scene over temperatures or speeds in
    /// the steady state, which a local sweep runs in order, each from the previous one's
    /// converged state (continuation). `None`: the task runs on its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<usize>,
}

/// One task to make: a scene file, the overrides of this task alone (after the study's), the
/// suffix of its name and its chain.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TaskSpec {
    /// The scene file.
    pub source: PathBuf,
    /// `--set`-style overrides of this task, applied after the study's.
    pub extra: Vec<String>,
    /// Appended to the scene file's stem, with `_`, to name the task.
    pub suffix: Option<String>,
    /// See [`Task::chain`].
    pub chain: Option<usize>,
}

/// The tasks of a study and how they were made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: u32,
    /// The hysfric version that resolved the scenes.
    pub hysfric_version: String,
    /// The `--set` overrides applied to every scene.
    pub overrides: Vec<String>,
    /// The tasks, in index order.
    pub tasks: Vec<Task>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> AppError + '_ {
    move |source| AppError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The file name of task `index`'s resolved scene.
pub fn scene_file_name(index: usize) -> String {
    format!("{index:04}.ron")
}

impl Manifest {
    /// Resolves every scene of `files` with `overrides` into `dir/scenes/NNNN.ron` and writes
    /// `dir/manifest.json`; a scene that does not resolve is a task with its error. Older
    /// resolved scene files beyond the new tasks are removed.
    pub fn build(files: &[PathBuf], overrides: &[String], dir: &Path) -> Result<Self, AppError> {
        let specs: Vec<TaskSpec> = files
            .iter()
            .map(|f| TaskSpec {
                source: f.clone(),
                ..TaskSpec::default()
            })
            .collect();
        Self::build_tasks(&specs, overrides, dir)
    }

    /// [`Manifest::build`] of the tasks `specs`.
    pub fn build_tasks(specs: &[TaskSpec], overrides: &[String], dir: &Path) -> Result<Self, AppError> {
        let scenes = dir.join("scenes");
        std::fs::create_dir_all(&scenes).map_err(io(&scenes))?;
        let mut names = std::collections::HashSet::new();
        let mut tasks = Vec::with_capacity(specs.len());
        for (index, spec) in specs.iter().enumerate() {
            let source = &spec.source;
            let stem = source
                .file_stem()
                .map_or("scene".into(), |s| s.to_string_lossy().to_string());
            let stem = match &spec.suffix {
                Some(x) => format!("{stem}_{x}"),
                None => stem,
            };
            let all: Vec<String> = overrides.iter().chain(&spec.extra).cloned().collect();
            let name = if !reserved(&stem) && names.insert(stem.clone()) {
                stem
            } else {
                format!("{stem}-{index:04}")
            };
            names.insert(name.clone());
            let file = PathBuf::from("scenes").join(scene_file_name(index));
            let task = match resolve(source, &all) {
                Ok((text, hash)) => {
                    let header = format!(
                        "// hysfric {HYSFRIC_VERSION} study task {index}: {} resolved{}\n// scene hash {hash}\n",
                        source.display(),
                        if all.is_empty() {
                            String::new()
                        } else {
                            format!(" with --set {}", all.join(" --set "))
                        }
                    );
                    write_atomic(&dir.join(&file), &(header + &text + "\n"))?;
                    Task {
                        index,
                        name,
                        source: source.clone(),
                        scene: Some(file),
                        hash: Some(hash),
                        error: None,
                        chain: spec.chain,
                    }
                }
                Err(e) => Task {
                    index,
                    name,
                    source: source.clone(),
                    scene: None,
                    hash: None,
                    error: Some(e.to_string()),
                    chain: spec.chain,
                },
            };
            tasks.push(task);
        }
        remove_stale_scenes(&scenes, specs.len())?;
        let manifest = Self {
            format: MANIFEST_FORMAT,
            hysfric_version: HYSFRIC_VERSION.into(),
            overrides: overrides.to_vec(),
            tasks,
        };
        let json = serde_json::to_string_pretty(&manifest).map_err(|e| AppError::Invalid(e.to_string()))?;
        write_atomic(&dir.join("manifest.json"), &(json + "\n"))?;
        Ok(manifest)
    }

    /// Reads `dir/manifest.json`.
    pub fn load(dir: &Path) -> Result<Self, AppError> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let manifest: Self = serde_json::from_str(&text).map_err(|e| {
            AppError::Invalid(format!(
                "{}: not a study manifest ({e}); make one with `hysfric sweep SCENES --out DIR` or `--slurm DIR`",
                path.display()
            ))
        })?;
        for (position, t) in manifest.tasks.iter().enumerate() {
            let single =
                Path::new(&t.name).components().count() == 1 && !t.name.contains(['/', '\\']) && t.name != "..";
            if t.index != position || !single {
                return Err(AppError::Invalid(format!(
                    "{}: task {position} ({:?}, index {}) is not a task of this layout; regenerate the study",
                    path.display(),
                    t.name,
                    t.index
                )));
            }
        }
        if manifest.format != MANIFEST_FORMAT {
            return Err(AppError::Invalid(format!(
                "{}: manifest format {} (this hysfric reads format {MANIFEST_FORMAT}); regenerate the study",
                path.display(),
                manifest.format
            )));
        }
        Ok(manifest)
    }
}

/// The resolved scene's pretty RON and its hash.
fn resolve(source: &Path, overrides: &[String]) -> Result<(String, String), AppError> {
    let scene = Scene::load(source, overrides)?.resolved()?;
    let hash = scene.hash()?;
    let text = material::spec::ron_options()
        .to_string_pretty(&scene, ron::ser::PrettyConfig::default())
        .map_err(|e| AppError::Invalid(format!("cannot write the scene as RON: {e}")))?;
    Ok((text, hash))
}

/// Removes `NNNN.ron` files of `scenes` numbered `count` or more (an earlier, larger study).
fn remove_stale_scenes(scenes: &Path, count: usize) -> Result<(), AppError> {
    for entry in std::fs::read_dir(scenes).map_err(io(scenes))?.flatten() {
        let path = entry.path();
        let index = path
            .file_stem()
            .and_then(|s| s.to_str())
            .filter(|_| path.extension().is_some_and(|e| e == "ron"))
            .and_then(|s| s.parse::<usize>().ok());
        if index.is_some_and(|i| i >= count) {
            std::fs::remove_file(&path).map_err(io(&path))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The manifest names every scene, resolved files load back to the same hash, shared
    /// stems get distinct names, a broken scene is a task with its error, and a smaller
    /// study removes the larger one's extra scene files.
    #[test]
    fn manifest_resolves_every_scene() {
        let dir = tempfile::tempdir().unwrap();
        let paper = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper"));
        let bad = dir.path().join("bad.ron");
        std::fs::write(&bad, "Scene(").unwrap();
        let files = vec![
            paper.join("A_25C_joint40.ron"),
            paper.join("B_25C_joint40.ron"),
            paper.join("A_25C_joint40.ron"),
            bad,
        ];
        let set = vec!["mesh.contact_size_um=1.0".to_string()];
        let study = dir.path().join("study");
        let m = Manifest::build(&files, &set, &study).unwrap();
        assert_eq!(Manifest::load(&study).unwrap(), m);
        let names: Vec<&str> = m.tasks.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["A_25C_joint40", "B_25C_joint40", "A_25C_joint40-0002", "bad"]);
        for t in &m.tasks[..3] {
            let scene = Scene::load(&study.join(t.scene.as_ref().unwrap()), &[]).unwrap();
            assert_eq!(Some(scene.hash().unwrap()), t.hash);
            assert_eq!(scene.mesh.contact_size_um, Some(1.0));
        }
        assert_eq!(m.tasks[0].hash, m.tasks[2].hash);
        assert!(m.tasks[3].error.as_deref().is_some_and(|e| e.contains("bad.ron")));
        Manifest::build(&files[..1], &set, &study).unwrap();
        assert!(study.join("scenes/0000.ron").exists());
        assert!(!study.join("scenes/0001.ron").exists());
    }
}
