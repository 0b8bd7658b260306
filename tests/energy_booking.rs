//! Booking a converged step's energies without the element kernels
//! (`CellModel::book_energies`, what the Newton solve does at its solution since session 15)
//! against the energy evaluation it replaces, on an indented viscoelastic cell sliding one step.

mod common;

use contact::Penalty;
use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::indentation::{indent, IndentationSettings};
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::{CellModel, CellParts, Evaluation};
use fe_core::solvers::FaerLu;
use fe_core::tangent_check::sliding_probe;
use fe_core::{CellState, StepLoad};

/// A cell (λ = 20 µm, 20 µm high) of the two-term rubber indented to 0.5 MPa on a sine of
/// amplitude 0.5 µm, frictionless penalty contact.
fn indented(volumetric: Volumetric) -> (CellModel, CellState) {
    let lambda = 20.0;
    let law = common::two_term_rubber();
    let mesh = CellMesh::build(&MeshSettings::new(lambda, 20.0, 0.5)).unwrap();
    let stiffness = contact::default_stiffness(10.0, fe_core::Constitutive::plane_strain_modulus(&law), 0.5);
    let parts = CellParts {
        mesh,
        law: Box::new(law),
        contact: Some(Box::new(Penalty::new(stiffness).unwrap())),
        surface: Box::new(surface::Sine::new(lambda, 0.5).unwrap()),
        volumetric,
        top: TopCondition::SharedVertical,
    };
    let mut model = CellModel::new(parts).unwrap();
    let (state, _) = indent(&mut model, &mut FaerLu::default(), 0.5, &IndentationSettings::default()).unwrap();
    (model, state)
}

/// The residual of the step after `step`, from `state` committed at `u`.
fn next_residual(model: &mut CellModel, mut state: CellState, step: &StepLoad, u: &[f64]) -> Vec<f64> {
    model.commit(&mut state, step, u);
    let next = StepLoad {
        shift: step.shift - 0.1,
        ..*step
    };
    let mut r = vec![0.0; u.len()];
    model.evaluate(&mut state, &next, u, &mut r, None, false).unwrap();
    r
}

/// The booked energies are the energy evaluation's to the bit (its stored energy, dissipation,
/// contact force and contact count), and so is the history it leaves: the next step's residual
/// from either committed state is the same to the bit. Under the mean dilatation every sum
/// runs in the kernel's order; under the full volumetric integration the stored energy
/// agrees to round-off.
#[test]
fn booked_energies_are_the_energy_evaluation() {
    for volumetric in [Volumetric::MeanDilatation, Volumetric::Full] {
        let (mut model, mut state) = indented(volumetric);
        let step = sliding_probe(&model, &mut state, 0.3, 1e-3);
        let u: Vec<f64> = state
            .u
            .iter()
            .enumerate()
            .map(|(i, v)| v + 1e-4 * ((i as f64) * 0.7).sin())
            .collect();
        let mut r = vec![0.0; u.len()];
        let (mut by_evaluation, mut by_booking) = (state.clone(), state.clone());
        let full: Evaluation = model
            .evaluate(&mut by_evaluation, &step, &u, &mut r, None, true)
            .unwrap();
        let stress_only = model.evaluate(&mut by_booking, &step, &u, &mut r, None, false).unwrap();
        assert!(!stress_only.has_energies);
        let booked = model
            .book_energies(&mut by_booking, &step, &stress_only)
            .expect("a viscoelastic cell books its energies");
        assert!(booked.has_energies && booked.dissipation > 0.0 && booked.stored_energy > 0.0);
        if volumetric == Volumetric::MeanDilatation {
            assert_eq!(booked.stored_energy, full.stored_energy);
        } else {
            assert!((booked.stored_energy - full.stored_energy).abs() <= 1e-12 * full.stored_energy);
        }
        assert_eq!(booked.dissipation, full.dissipation);
        assert_eq!(booked.contact_force, full.contact_force);
        assert_eq!(booked.nodes_in_contact, full.nodes_in_contact);
        assert_eq!(
            next_residual(&mut model, by_booking, &step, &u),
            next_residual(&mut model, by_evaluation, &step, &u),
            "{volumetric:?}: the booked history differs from the energy evaluation's"
        );
    }
}

/// Through a Newton solve (`fe_core::newton::solve` on a `CellStep`): the converged
/// evaluation's energies, booked from the last stress-only pass, are those of an energy
/// evaluation at the solution to the bit, and so is the committed history it leaves.
#[test]
fn newton_books_the_energies_of_its_solution() {
    use fe_core::newton::{solve, CellStep, NewtonSettings};
    let (mut model, mut state) = indented(Volumetric::MeanDilatation);
    let step = sliding_probe(&model, &mut state, 0.3, 1e-3);
    let mut u = state.u.clone();
    let settings = NewtonSettings {
        residual_tolerance: 1e-8 * state.load,
        increment_tolerance: 1e-6,
        ..NewtonSettings::default()
    };
    let mut solved = state.clone();
    let mut matrix = model.matrix();
    let c = {
        let mut system = CellStep {
            model: &mut model,
            state: &mut solved,
            load: step,
        };
        solve(&mut system, &mut FaerLu::default(), &mut matrix, &mut u, &[], &settings).unwrap()
    };
    assert!(c.iterations >= 2 && c.evaluation.has_energies, "{c:?}");
    let mut evaluated = state.clone();
    let mut r = vec![0.0; u.len()];
    let full = model.evaluate(&mut evaluated, &step, &u, &mut r, None, true).unwrap();
    assert_eq!(c.evaluation.stored_energy, full.stored_energy);
    assert_eq!(c.evaluation.dissipation, full.dissipation);
    assert!(full.dissipation > 0.0);
    assert_eq!(
        next_residual(&mut model, solved, &step, &u),
        next_residual(&mut model, evaluated, &step, &u),
        "the history Newton leaves differs from the energy evaluation's"
    );
}
