//! Where the steady state refines its contact face: over the patches of the small-strain
//! spectral estimate first (0.1–1 s), then, once, over the patches the finite-element contact
//! found, when they reach past the fine columns.
//!
//! In the surface frame a face node at reference `ξ` touches the surface at
//! `ξ + u₁(ξ) − shift`; with the surface following the face's mean `u₁` (the steady state's
//! gauge) the patches sit in `ξ` where the surface has them, up to `u₁`'s variation along the
//! face. Each zone is its patch widened by a quarter of the patch and four fine columns on
//! each side.

use fe_core::contact_assembly::ContactNode;
use fe_core::contact_geometry::Placement;
use fe_core::face_spacing::{FaceGrading, FaceSpacing};
use fe_core::mesh::CellMesh;
use fe_core::RoughSurface;
use material::linear_viscoelastic::LinearViscoelastic;
use postproc::contact_patch::summarize;

use crate::error::AppError;
use crate::scene::Scene;
use crate::wiring;

/// Where the face's fine zones came from (`summary.json`: `steady_state.face`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FacePlacement {
    /// Equal columns: the contact covers (nearly) the whole period, or the scene asked for it.
    Uniform,
    /// Fine over the spectral estimate's patches.
    Spectral,
    /// Re-placed over the finite-element patches.
    FiniteElement,
    /// Given by the caller (a continuation's face, graded over every point's patches).
    Given,
}

impl FacePlacement {
    /// The summary's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Spectral => "graded at the spectral patches",
            Self::FiniteElement => "graded at the FE patches (re-placed once)",
            Self::Given => "graded at every continuation point's spectral patches",
        }
    }
}

/// The face graded over `patches` (µm, `[left, right]`), or uniform when the scene's coarse size
/// is its contact size.
pub fn graded(scene: &Scene, surface: &dyn RoughSurface, patches: &[[f64; 2]]) -> FaceSpacing {
    let h = scene.mesh.contact_size();
    let coarse_size = wiring::coarse_face_size(scene, surface);
    if coarse_size <= h * (1.0 + 1e-9) || patches.is_empty() {
        return FaceSpacing::Uniform;
    }
    let zones = patches
        .iter()
        .map(|&[l, r]| {
            let margin = 0.25 * (r - l) + 4.0 * h;
            [l - margin, r + margin]
        })
        .collect();
    FaceSpacing::Graded(FaceGrading {
        zones,
        coarse_size,
        growth: wiring::FACE_GROWTH,
    })
}

/// The steady state's first face: graded over the spectral estimate's patches, or uniform when
/// the scene asks for it (coarse size = contact size) or the estimate fails (warned: the FE
/// contact then still re-places nothing, and the run is as accurate as a uniform face).
/// `known` are patches already found on a grid of the given points (the automatic
/// resolution's), used when that is the grid this face wants.
pub fn initial(
    scene: &Scene,
    linear: &LinearViscoelastic,
    surface: &dyn RoughSurface,
    known: Option<&(usize, Vec<[f64; 2]>)>,
) -> FaceSpacing {
    if wiring::coarse_face_size(scene, surface) <= scene.mesh.contact_size() * (1.0 + 1e-9) {
        return FaceSpacing::Uniform;
    }
    if let Some((points, patches)) = known.filter(|(points, _)| *points == patch_grid(scene, surface)) {
        tracing::debug!(
            points,
            "steady face: reusing the automatic resolution's spectral patches"
        );
        return graded(scene, surface, patches);
    }
    match spectral_patches(scene, linear, surface) {
        Ok(patches) => graded(scene, surface, &patches),
        Err(e) => {
            tracing::warn!("steady state: the spectral estimate that places the face's refinement failed ({e}); the face is uniform");
            FaceSpacing::Uniform
        }
    }
}

/// The spectral estimate's contact patches (µm) at the scene's speed and temperature, on a grid
/// of two points per fine face column (at least 4 096, at most 32 768 points).
pub fn spectral_patches(
    scene: &Scene,
    linear: &LinearViscoelastic,
    surface: &dyn RoughSurface,
) -> Result<Vec<[f64; 2]>, AppError> {
    let period = surface.period();
    let (sol, _) = crate::spectral_cmd::solve(
        scene,
        linear,
        patch_grid(scene, surface),
        scene.loading.speed_mm_s,
        scene.temperature_c,
        None,
    )?;
    let placement = Placement {
        shift: 0.0,
        lift: surface.max_height(),
    };
    let contact = summarize(&sol.contact_nodes(surface), period, surface, placement);
    Ok(contact.patches.iter().map(|p| [p.left, p.right]).collect())
}

/// The grid [`spectral_patches`] solves on: two points per fine face column, at least 4 096
/// and at most 32 768, a power of two.
pub fn patch_grid(scene: &Scene, surface: &dyn RoughSurface) -> usize {
    let points = (2.0 * surface.period() / scene.mesh.contact_size())
        .ceil()
        .clamp(4096.0, 32768.0) as usize;
    points.next_power_of_two()
}

/// The finite-element patches in reference `ξ`, µm: each run of face nodes in contact, from
/// half a column before its first node to half a column after its last.
pub fn fe_patches(mesh: &CellMesh, nodes: &[ContactNode]) -> Vec<[f64; 2]> {
    let n = nodes.len();
    let on: Vec<bool> = nodes.iter().map(|c| c.pressure > 0.0).collect();
    if n == 0 || on.iter().all(|&b| b) {
        return Vec::new();
    }
    let widths = &mesh.face_widths;
    let mut patches = Vec::new();
    for s in (0..n).filter(|&s| on[s] && !on[(s + n - 1) % n]) {
        let mut e = s;
        while on[(e + 1) % n] {
            e += 1;
        }
        let left = nodes[s].x_ref - 0.5 * widths[(s + n - 1) % n];
        let right = nodes[e % n].x_ref + if e >= n { mesh.width } else { 0.0 } + 0.5 * widths[e % n];
        patches.push([left, right]);
    }
    patches
}

/// Whether every face node in contact, and the two beyond each end of its patch, sit on fine
/// columns.
pub fn covers(mesh: &CellMesh, nodes: &[ContactNode]) -> bool {
    let n = nodes.len();
    let fine = mesh.contact_size * (1.0 + 1e-6);
    let tributary = mesh.bottom_tributary_lengths();
    (0..n)
        .filter(|&j| nodes[j].pressure > 0.0)
        .all(|j| (0..5).all(|k| tributary[(j + n + k - 2) % n] <= fine))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fe_core::mesh::MeshSettings;

    /// A face graded about `[-1, 1]` µm, with the nodes in `[from, to]` pressed.
    fn face(from: f64, to: f64) -> (CellMesh, Vec<ContactNode>) {
        let mut s = MeshSettings::new(100.0, 50.0, 0.05);
        s.face = FaceSpacing::Graded(FaceGrading {
            zones: vec![[-1.0, 1.0]],
            coarse_size: 1.0,
            growth: wiring::FACE_GROWTH,
        });
        let mesh = CellMesh::build(&s).expect("mesh");
        let nodes = mesh
            .bottom
            .iter()
            .zip(mesh.bottom_tributary_lengths())
            .map(|(&n, tributary)| {
                let x = mesh.nodes[n][0];
                let xw = (x + 50.0).rem_euclid(100.0) - 50.0;
                ContactNode {
                    x_ref: x,
                    position: [x, 0.0],
                    gap: 0.0,
                    pressure: if xw >= from && xw <= to { 1.0 } else { 0.0 },
                    force: [0.0, 0.0],
                    x_surface: x,
                    tributary,
                }
            })
            .collect();
        (mesh, nodes)
    }

    #[test]
    fn a_contact_inside_the_fine_columns_is_covered() {
        let (mesh, nodes) = face(-0.5, 0.5);
        assert!(covers(&mesh, &nodes));
        let p = fe_patches(&mesh, &nodes);
        assert_eq!(p.len(), 1);
        assert!((p[0][0] + 0.5).abs() < 0.05 && (p[0][1] - 0.5).abs() < 0.05, "{p:?}");
    }

    #[test]
    fn a_contact_past_the_fine_columns_is_found_and_re_placed() {
        let (mesh, nodes) = face(0.5, 3.0);
        assert!(!covers(&mesh, &nodes));
        let p = fe_patches(&mesh, &nodes);
        assert_eq!(p.len(), 1);
        assert!(p[0][0] < 0.55 && p[0][1] > 2.7 && p[0][1] < 3.5, "{p:?}");
        // Full contact has no patch to refine.
        let (mesh, nodes) = face(-60.0, 60.0);
        assert!(fe_patches(&mesh, &nodes).is_empty());
    }
}
