//! Near-incompressible locking: a sinusoidal normal traction `p0 cos kx` on the face of a
//! thick layer (the top clamped, 5 wavelengths away) has the half-plane solution
//! `v0 = 2 (1 − ν²) p0 / (E k)` (plane strain). The mean-dilatation element (Q1P0) gets it for
//! ν → ½; the plain displacement Q4 locks and comes out far too stiff.

use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::{CellModel, CellParts};
use fe_core::newton::{self, CellStep, NewtonSettings};
use fe_core::solvers::FaerLdlt;
use fe_core::StepLoad;
use std::f64::consts::TAU;

fn surface_amplitude(poisson: f64, volumetric: Volumetric) -> (f64, f64) {
    let (e, lambda, p0) = (10.0, 100.0, 1e-3);
    let k = TAU / lambda;
    let mesh = CellMesh::build(&MeshSettings::new(lambda, 500.0, 1.0)).unwrap();
    let tributary = mesh.bottom_tributary_lengths();
    let forces: Vec<[f64; 2]> = mesh
        .bottom
        .iter()
        .zip(&tributary)
        .map(|(&n, l)| [0.0, p0 * (k * mesh.nodes[n][0]).cos() * l])
        .collect();
    let parts = CellParts {
        mesh,
        law: Box::new(material::LinearElastic::new(e, poisson).unwrap()),
        contact: None,
        surface: Box::new(surface::Sine::new(lambda, 1.0).unwrap()),
        volumetric,
        top: TopCondition::Clamped,
    };
    let mut model = CellModel::new(parts).unwrap();
    let mut state = model.initial_state();
    let mut u = vec![0.0; model.size()];
    let mut matrix = model.matrix();
    let settings = NewtonSettings {
        residual_tolerance: 1e-8,
        increment_tolerance: 1e-12,
        ..Default::default()
    };
    let mut system = CellStep {
        model: &mut model,
        state: &mut state,
        load: StepLoad {
            face_forces: Some(&forces),
            ..StepLoad::default()
        },
    };
    let _ = newton::solve(
        &mut system,
        &mut FaerLdlt::default(),
        &mut matrix,
        &mut u,
        &[],
        &settings,
    )
    .unwrap();
    let disp = model.nodal_displacements(&u);
    // Amplitude of the cos kx component of v on the face.
    let n = model.mesh.bottom.len() as f64;
    let v0: f64 = model
        .mesh
        .bottom
        .iter()
        .map(|&i| disp[i][1] * (k * model.mesh.nodes[i][0]).cos())
        .sum::<f64>()
        * 2.0
        / n;
    let exact = 2.0 * (1.0 - poisson * poisson) * p0 / (e * k);
    (v0, exact)
}

#[test]
fn mean_dilatation_does_not_lock_where_plain_q4_does() {
    for nu in [0.3, 0.49, 0.4999] {
        let (q1p0, exact) = surface_amplitude(nu, Volumetric::MeanDilatation);
        let (q4, _) = surface_amplitude(nu, Volumetric::Full);
        println!(
            "ν = {nu}: exact {exact:.5e}, Q1P0 {:+.3} %, plain Q4 {:+.3} %",
            100.0 * (q1p0 / exact - 1.0),
            100.0 * (q4 / exact - 1.0)
        );
        assert!((q1p0 / exact - 1.0).abs() < 0.01, "Q1P0 at ν = {nu}: {q1p0} vs {exact}");
        if nu == 0.3 {
            assert!((q4 / exact - 1.0).abs() < 0.02, "plain Q4 should be fine at ν = 0.3");
        }
        if nu == 0.4999 {
            assert!(q4 < 0.7 * exact, "plain Q4 should lock at ν = {nu}: {q4} vs {exact}");
        }
    }
}
