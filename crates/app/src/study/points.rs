//! A sweep over temperatures or speeds (`hysfric sweep SCENES --temperatures T1,T2,…` or
//! `--speeds V1,V2,…`): every scene becomes one task per point, named `<stem>_<point>` (`25C`,
//! `m35C`, `v10mm_s`). A steady-state scene's points form a *chain*: one mesh for all of them,
//! its face refined over the union of the points' spectral contact patches (written into each
//! point's scene as `mesh.face_patches_um`, so that every task stands alone with that mesh),
//! and a local sweep solves them in the order given, each from the previous point's converged
//! state (continuation), as `hysfric steady-curve` does.

use std::path::PathBuf;

use super::manifest::TaskSpec;
use crate::error::AppError;
use crate::resolution;
use crate::scene::{Procedure, Scene};
use crate::simulation::face;
use crate::steady_curve::Axis;

/// Most points of one sweep axis.
pub const MAX_POINTS: usize = 1000;

/// The name suffix of the point `value` on `axis`.
pub fn token(axis: Axis, value: f64) -> String {
    match axis {
        Axis::Temperature if value < 0.0 => format!("m{}C", -value),
        Axis::Temperature => format!("{value}C"),
        Axis::Speed => format!("v{value}mm_s"),
    }
}

/// The override that sets the point.
fn setting(axis: Axis, value: f64) -> String {
    match axis {
        Axis::Temperature => format!("temperature_c={value:?}"),
        Axis::Speed => format!("loading.speed_mm_s={value:?}"),
    }
}

/// The tasks of `files` over `points` (none: one task per file), with the study's
/// `overrides`.
pub fn tasks(
    files: &[PathBuf],
    overrides: &[String],
    points: Option<(Axis, &[f64])>,
) -> Result<Vec<TaskSpec>, AppError> {
    let Some((axis, values)) = points else {
        return Ok(files
            .iter()
            .map(|f| TaskSpec {
                source: f.clone(),
                ..TaskSpec::default()
            })
            .collect());
    };
    if values.is_empty() || values.len() > MAX_POINTS {
        return Err(AppError::Invalid(format!(
            "give 1 to {MAX_POINTS} temperatures or speeds, got {}",
            values.len()
        )));
    }
    if let Some(v) = values
        .iter()
        .find(|v| !v.is_finite() || (axis == Axis::Speed && **v <= 0.0))
    {
        return Err(AppError::Invalid(format!(
            "{v} is not a {}",
            if axis == Axis::Speed {
                "speed > 0 (mm/s)"
            } else {
                "temperature (°C)"
            }
        )));
    }
    let mut specs = Vec::with_capacity(files.len() * values.len());
    for (chain, file) in files.iter().enumerate() {
        let shared = shared_face(file, overrides, axis, values);
        for &v in values {
            let mut extra = vec![setting(axis, v)];
            if let Some(face) = &shared {
                extra.extend(face.iter().cloned());
            }
            specs.push(TaskSpec {
                source: file.clone(),
                extra,
                suffix: Some(token(axis, v)),
                chain: shared.is_some().then_some(chain),
            });
        }
    }
    Ok(specs)
}

/// For a steady-state scene without given face patches: the overrides that give every point
/// the union of their spectral patches (and, when the scene leaves the element size
/// automatic, the finest any point asks for) (`None` for a transient scene, a scene that does not
/// load, whose points then fail on their own, or when no point's estimate gives a patch).
fn shared_face(file: &std::path::Path, overrides: &[String], axis: Axis, values: &[f64]) -> Option<Vec<String>> {
    let scene = Scene::load(file, overrides).ok()?;
    if scene.procedure() != Procedure::SteadyState || scene.mesh.face_patches_um.is_some() {
        return None;
    }
    let surface = scene.surface.build_in(scene.base_dir.as_deref()).ok()?;
    let linear = scene.material.linear_viscoelastic(scene.base_dir.as_deref()).ok()?;
    let mut patches = Vec::new();
    for &v in values {
        let mut point = scene.clone();
        match axis {
            Axis::Temperature => point.temperature_c = v,
            Axis::Speed => point.loading.speed_mm_s = v,
        }
        match face::spectral_patches(&point, &linear, surface.as_ref()) {
            Ok(p) => patches.extend(p),
            Err(e) => tracing::warn!("{}: no spectral patches at {v} ({e})", file.display()),
        }
    }
    if patches.is_empty() {
        return None;
    }
    // One element size for the chain: the finest any point's own patches ask for.
    let size = scene
        .mesh
        .contact_size_um
        .is_none()
        .then(|| resolution::contact_size_for(&scene, surface.as_ref(), &patches).0);
    let patches = union(patches);
    let list: Vec<String> = patches.iter().map(|[l, r]| format!("({l:?}, {r:?})")).collect();
    let face = format!("mesh.face_patches_um=Some([{}])", list.join(", "));
    Some(match size {
        Some(h) => vec![face, format!("mesh.contact_size_um={h:?}")],
        None => vec![face],
    })
}

/// The union of `patches` as sorted, disjoint intervals.
fn union(mut patches: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    patches.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut merged: Vec<[f64; 2]> = Vec::with_capacity(patches.len());
    for p in patches {
        match merged.last_mut() {
            Some(last) if p[0] <= last[1] => last[1] = last[1].max(p[1]),
            _ => merged.push(p),
        }
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_patches_merge() {
        assert_eq!(
            union(vec![[3.0, 4.0], [-1.0, 1.0], [0.5, 2.0], [3.5, 3.7]]),
            vec![[-1.0, 2.0], [3.0, 4.0]]
        );
    }

    #[test]
    fn point_names_and_settings() {
        assert_eq!(token(Axis::Temperature, -35.0), "m35C");
        assert_eq!(token(Axis::Temperature, 25.0), "25C");
        assert_eq!(token(Axis::Speed, 0.1), "v0.1mm_s");
        assert_eq!(setting(Axis::Temperature, 25.0), "temperature_c=25.0");
    }

    /// A steady scene's points share one face (the union of their patches) and a chain; a
    /// transient scene's points stand alone.
    #[test]
    fn steady_points_form_a_chain_on_one_face() {
        let paper = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper"));
        let files = vec![paper.join("A_25C_joint40.ron")];
        let steady = tasks(
            &files,
            &["procedure=SteadyState".into()],
            Some((Axis::Temperature, &[25.0, -35.0])),
        )
        .unwrap();
        assert_eq!(steady.len(), 2);
        assert_eq!(steady[1].suffix.as_deref(), Some("m35C"));
        assert!(steady.iter().all(|t| t.chain == Some(0)));
        assert_eq!(steady[0].extra[1], steady[1].extra[1], "one face for both");
        assert_eq!(
            steady[0].extra[2], "mesh.contact_size_um=0.25",
            "one element size for both: the finest either asks for"
        );
        assert_eq!(steady[0].extra[2], steady[1].extra[2]);
        let scene = Scene::load(
            &files[0],
            &["procedure=SteadyState".to_string(), steady[1].extra[1].clone()],
        )
        .unwrap();
        let patches = scene.mesh.face_patches_um.unwrap();
        // A's contact at −35 °C lies inside its contact at 25 °C: one patch, the wider.
        assert_eq!(patches.len(), 1, "{patches:?}");
        assert!(patches[0].1 - patches[0].0 > 30.0, "{patches:?}");
        let transient = tasks(&files, &[], Some((Axis::Speed, &[1.0, 10.0]))).unwrap();
        assert!(transient.iter().all(|t| t.chain.is_none() && t.extra.len() == 1));
        assert!(tasks(&files, &[], Some((Axis::Speed, &[0.0]))).is_err());
    }
}
