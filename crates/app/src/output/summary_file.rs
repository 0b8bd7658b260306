//! `summary.json` as written: a header saying whether the run completed, which hysfric ran
//! it and on which resolved scene (its hash), then the estimator's results, then the
//! resolved scene itself. A failed run writes the header with its error and the scene, so a
//! sweep or a cluster collector can tell "failed, and why" from "not run yet".

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::scene::Scene;

use super::write_atomic;

/// The hysfric version that writes the summaries.
pub const HYSFRIC_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The header of every `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The run finished and its results follow; `false`: it stopped with `error`.
    pub complete: bool,
    /// Why a run that did not complete stopped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The hysfric version that ran it.
    pub hysfric_version: String,
    /// The resolved-scene hash ([`Scene::hash`]).
    pub scene_hash: String,
}

impl Provenance {
    /// The header of a complete run of the scene with hash `scene_hash`.
    pub fn complete(scene_hash: &str) -> Self {
        Self {
            complete: true,
            error: None,
            hysfric_version: HYSFRIC_VERSION.into(),
            scene_hash: scene_hash.into(),
        }
    }

    /// The header of a run of that scene that stopped with `error`.
    pub fn failed(scene_hash: &str, error: &str) -> Self {
        Self {
            complete: false,
            error: Some(error.into()),
            ..Self::complete(scene_hash)
        }
    }

    /// The header of `dir/summary.json`, `None` when there is none or it cannot be read
    /// (an older summary without a header counts as none).
    pub fn read(dir: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
        serde_json::from_str(&text).ok()
    }
}

#[derive(Serialize)]
struct SummaryFile<'a, T: Serialize> {
    #[serde(flatten)]
    provenance: &'a Provenance,
    #[serde(flatten)]
    result: Option<&'a T>,
    scene: &'a Scene,
}

/// Writes `dir/summary.json` (atomically; `dir` created): the header, the results (none for
/// a failed run) and the resolved scene.
pub fn write_summary<T: Serialize>(
    dir: &Path,
    provenance: &Provenance,
    result: Option<&T>,
    scene: &Scene,
) -> Result<(), AppError> {
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let file = SummaryFile {
        provenance,
        result,
        scene,
    };
    let json = serde_json::to_string_pretty(&file).map_err(|e| AppError::Invalid(e.to_string()))?;
    write_atomic(&dir.join("summary.json"), &(json + "\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Result_ {
        mu_force: f64,
    }

    /// A complete and a failed summary read back as what was written, the results between
    /// the header and the scene.
    #[test]
    fn summaries_carry_their_header() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::default_scene(&[]).unwrap().resolved().unwrap();
        let ok = Provenance::complete("abc");
        write_summary(dir.path(), &ok, Some(&Result_ { mu_force: 0.0189 }), &scene).unwrap();
        assert_eq!(Provenance::read(dir.path()), Some(ok));
        let text = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["mu_force"], 0.0189);
        assert!(v["scene"]["surface"]["Sine"].is_object(), "{text}");
        let failed = Provenance::failed("abc", "contact search: gave up");
        write_summary::<Result_>(dir.path(), &failed, None, &scene).unwrap();
        assert_eq!(Provenance::read(dir.path()), Some(failed));
        assert!(Provenance::read(&dir.path().join("nowhere")).is_none());
    }
}
