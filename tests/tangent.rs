//! The assembled tangent against central differences of the assembled residual
//! (`fe_core::tangent_check`) on sliding states: elements, contact face, curvature and the
//! Coulomb interface in stick and slip, all at once.

mod common;

use contact::Penalty;
use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::indentation::{indent, IndentationSettings};
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::{CellModel, CellParts};
use fe_core::solvers::FaerLu;
use fe_core::tangent_check::{sliding_probe, tangent_check_ladder, TangentCheck};
use fe_core::{CellState, Constitutive, StepLoad};

/// A cell (λ = 20 µm, 20 µm high) indented to 0.5 MPa on a sine of amplitude 0.5 µm, with a
/// penalty contact of interface friction `mu`.
fn indented(law: Box<dyn Constitutive>, mu: f64) -> (CellModel, CellState) {
    let lambda = 20.0;
    let mesh = CellMesh::build(&MeshSettings::new(lambda, 20.0, 0.5)).unwrap();
    let stiffness = contact::default_stiffness(10.0, law.plane_strain_modulus(), 0.5);
    let parts = CellParts {
        mesh,
        law,
        contact: Some(Box::new(Penalty::new(stiffness).unwrap().with_friction(mu).unwrap())),
        surface: Box::new(surface::Sine::new(lambda, 0.5).unwrap()),
        volumetric: Volumetric::MeanDilatation,
        top: TopCondition::SharedVertical,
    };
    let mut model = CellModel::new(parts).unwrap();
    let (state, _) = indent(&mut model, &mut FaerLu::default(), 0.5, &IndentationSettings::default()).unwrap();
    (model, state)
}

fn check(model: &mut CellModel, state: &mut CellState, step: &StepLoad) -> Vec<TangentCheck> {
    // A perturbation of the indented field, so that the check is not at an equilibrium.
    let u: Vec<f64> = state
        .u
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-4 * ((i as f64) * 0.7).sin())
        .collect();
    let ladder = tangent_check_ladder(model, state, step, &u, &[1e-5, 1e-6, 1e-7]).unwrap();
    for c in &ladder {
        println!(
            "h = {:.0e} µm: relative error {:.3e} ({} nodes in contact, {} slipping)",
            c.step_um, c.relative_error, c.nodes_in_contact, c.nodes_slipping
        );
    }
    ladder
}

/// Measured: 2.2e−10 at h = 1e−5 µm with 2 of 21 contact nodes slipping, and with all 18
/// slipping; before the closest point's motion and the turning of the tangent entered the
/// Coulomb tangent, 1.1e−6 and 3.4e−7, flat in h.
#[test]
fn tangent_matches_finite_differences_with_coulomb_stick_and_slip() {
    for (ds, all_slip) in [(0.0005, false), (0.02, true)] {
        let law = Box::new(material::NeoHooke::new(1.5, 1500.0).unwrap());
        let (mut model, mut state) = indented(law, 0.3);
        let step = sliding_probe(&model, &mut state, ds, 1e-3);
        let ladder = check(&mut model, &mut state, &step);
        let best = ladder.iter().map(|c| c.relative_error).fold(f64::INFINITY, f64::min);
        let c = ladder[0];
        assert!(c.nodes_in_contact > 4 && c.nodes_slipping > 0);
        assert_eq!(c.nodes_slipping == c.nodes_in_contact, all_slip, "{c:?}");
        assert!(best < 5e-10, "tangent off by {best:e} (slide {ds} µm)");
    }
}

/// Measured: 2.1e−10 at h = 1e−5 µm (round-off above: 1.7e−9 at 1e−6, 2.0e−8 at 1e−7).
#[test]
fn tangent_matches_finite_differences_frictionless_viscoelastic() {
    let law = common::two_term_rubber();
    let (mut model, mut state) = indented(Box::new(law), 0.0);
    let step = sliding_probe(&model, &mut state, 0.3, 1e-3);
    let ladder = check(&mut model, &mut state, &step);
    let best = ladder.iter().map(|c| c.relative_error).fold(f64::INFINITY, f64::min);
    assert!(ladder[0].nodes_in_contact > 4);
    assert!(best < 5e-10, "tangent off by {best:e}");
}
