//! The resolved scene and its hash: the one identity of "this very computation" that resume,
//! local sweeps and cluster sweeps share.
//!
//! Resolving a scene makes it stand alone: a `File(path: ..)` material is replaced by the
//! description it names (followed through nested files), a measured profile's path becomes
//! absolute, and the procedure key is written out (`Transient` when absent, finite-element
//! scenes only). Every other default is already applied by parsing (serde fills each
//! missing key); the keys that are `None` mean "computed from the others" (the slide
//! increment, the ramp, the steady face's coarse size) and stay so, as they are a
//! function of what is hashed.
//!
//! The hash is SHA-256 over the canonical (compact) RON of the resolved scene without its
//! output settings (`output.checkpoint_every` changes what is kept, not what is computed)
//! and without a measured profile's path, followed by the profile's bytes: editing a material
//! file or a profile changes it, moving the scene or the profile does not.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};
use surface::SurfaceSpec;

use crate::error::AppError;
use crate::scene::{EstimatorSpec, Scene};

impl Scene {
    /// The scene made to stand alone (see the module docs); resolving twice changes nothing.
    pub fn resolved(&self) -> Result<Scene, AppError> {
        let base = self.base_dir.as_deref();
        let (material, _) = self.material.resolve(base)?;
        let surface = match &self.surface {
            SurfaceSpec::Measured { path, harmonics } => SurfaceSpec::Measured {
                path: absolute(base, path)?,
                harmonics: *harmonics,
            },
            other => other.clone(),
        };
        let procedure = match self.estimator {
            EstimatorSpec::FiniteElement => Some(self.procedure()),
            EstimatorSpec::Spectral { .. } => self.procedure,
        };
        Ok(Scene {
            surface,
            material,
            procedure,
            ..self.clone()
        })
    }

    /// The canonical text of the resolved scene: compact RON, every key written, the output
    /// settings left out (at their defaults).
    pub fn canonical_ron(&self) -> Result<String, AppError> {
        canonical(self.resolved()?)
    }

    /// The resolved-scene hash, 64 hex digits (SHA-256 of [`Scene::canonical_ron`] and of
    /// the measured profile's bytes).
    pub fn hash(&self) -> Result<String, AppError> {
        let resolved = self.resolved()?;
        let mut hasher = Sha256::new();
        // A profile counts by its content, not by where it lies.
        let mut located = resolved.clone();
        if let SurfaceSpec::Measured { path, .. } = &mut located.surface {
            *path = PathBuf::new();
        }
        hasher.update(canonical(located)?.as_bytes());
        if let SurfaceSpec::Measured { path, .. } = &resolved.surface {
            let text = fe_core::input_file::read_text(path).map_err(|source| AppError::Io {
                path: path.clone(),
                source,
            })?;
            hasher.update(b"\nprofile\n");
            hasher.update(text.as_bytes());
        }
        Ok(hasher.finalize().iter().map(|b| format!("{b:02x}")).collect())
    }
}

/// Compact RON of `scene` as it is (already resolved), its output settings at their defaults.
fn canonical(scene: Scene) -> Result<String, AppError> {
    let computation = Scene {
        output: crate::scene::OutputSettings::default(),
        ..scene
    };
    material::spec::ron_options()
        .to_string(&computation)
        .map_err(|e| AppError::Invalid(format!("cannot write the scene as RON: {e}")))
}

/// `path` taken from `base` when relative, made absolute against the working directory.
fn absolute(base: Option<&Path>, path: &Path) -> Result<PathBuf, AppError> {
    let joined = match base {
        Some(d) if path.is_relative() => d.join(path),
        _ => path.to_path_buf(),
    };
    std::path::absolute(&joined).map_err(|source| AppError::Io { path: joined, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_dir() -> PathBuf {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper"))
    }

    /// Resolving inlines the material file, writes the procedure and is idempotent; the
    /// resolved scene's RON parses back to itself, so a task that loads it runs the same scene.
    #[test]
    fn resolving_inlines_files_and_round_trips() {
        let path = scene_dir().join("A_25C_joint40.ron");
        let scene = Scene::load(&path, &[]).unwrap();
        assert!(matches!(scene.material, material::spec::MaterialSpec::File { .. }));
        let r = scene.resolved().unwrap();
        assert!(!matches!(r.material, material::spec::MaterialSpec::File { .. }));
        assert_eq!(r.procedure, Some(crate::scene::Procedure::Transient));
        assert_eq!(r.resolved().unwrap(), r);
        let mut back = Scene::from_ron(&r.canonical_ron().unwrap(), "resolved").unwrap();
        back.base_dir = r.base_dir.clone();
        assert_eq!(back, r);
        assert_eq!(back.hash().unwrap(), scene.hash().unwrap());
    }

    /// The hash follows what is computed, not how it is written: a key set to its default
    /// keeps it, any change of value (or of a material file's content) changes it.
    #[test]
    fn hash_follows_the_computation() {
        let path = scene_dir().join("B_25C_joint40.ron");
        let h = Scene::load(&path, &[]).unwrap().hash().unwrap();
        assert_eq!(h.len(), 64);
        let same = Scene::load(&path, &["numerics.max_iterations=25".into()]).unwrap();
        assert_eq!(same.hash().unwrap(), h);
        let output = Scene::load(&path, &["output.checkpoint_every=7".into()]).unwrap();
        assert_eq!(output.hash().unwrap(), h, "output settings are not the computation");
        let other = Scene::load(&path, &["loading.pressure_mpa=0.5".into()]).unwrap();
        assert_ne!(other.hash().unwrap(), h);
        // The material inlined by hand is the same computation as the file reference.
        let scene = Scene::load(&path, &[]).unwrap();
        let mut inlined = scene.clone();
        inlined.material = scene.resolved().unwrap().material;
        assert_eq!(inlined.hash().unwrap(), h);
    }

    /// A measured profile's bytes enter the hash.
    #[test]
    fn hash_includes_the_profile_file() {
        let dir = tempfile::tempdir().unwrap();
        let profile = dir.path().join("p.csv");
        let write = |h: f64| {
            let mut t = String::from("x_um,height_um\n");
            for i in 0..64 {
                let x = i as f64 * 100.0 / 64.0;
                t.push_str(&format!("{x},{}\n", h * (2.0 * std::f64::consts::PI * x / 100.0).cos()));
            }
            std::fs::write(&profile, t).unwrap();
        };
        let text = "Scene(surface: Measured(path: \"p.csv\"), material: Elastic(youngs_mpa: 10.0, poisson: 0.49))";
        let mut scene = Scene::from_ron(text, "t").unwrap();
        scene.base_dir = Some(dir.path().to_path_buf());
        write(1.0);
        let a = scene.hash().unwrap();
        write(2.0);
        assert_ne!(scene.hash().unwrap(), a);
        // The same bytes elsewhere are the same computation.
        let moved = tempfile::tempdir().unwrap();
        std::fs::copy(&profile, moved.path().join("p.csv")).unwrap();
        let mut there = scene.clone();
        there.base_dir = Some(moved.path().to_path_buf());
        assert_eq!(there.hash().unwrap(), scene.hash().unwrap());
        let r = scene.resolved().unwrap();
        assert!(matches!(&r.surface, SurfaceSpec::Measured { path, .. } if path.is_absolute()));
    }
}
