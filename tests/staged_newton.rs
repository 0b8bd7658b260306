//! The staged Newton solve of a sliding step (`fe_core::sliding::solve_in_stages`): releasing
//! the predictor's out-of-balance force in parts must end at the same equilibrium as one
//! direct solve, and the constant offset force it uses must enter the potential consistently
//! (the energy line search relies on `∂Π/∂u = R`).

use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::{CellModel, CellParts};
use fe_core::newton::{CellStep, NewtonSettings};
use fe_core::sliding::solve_in_stages;
use fe_core::solvers::FaerLdlt;
use fe_core::{ResidualOffset, StepLoad};
use std::f64::consts::TAU;

/// A neo-Hookean cell (λ = 20 µm, 40 µm high, clamped top) under a cosine face load large
/// enough for a nonlinear response (surface displacement ≈ 15 % of the wavelength's scale).
fn loaded_cell() -> (CellModel, Vec<[f64; 2]>) {
    let lambda = 20.0;
    let k = TAU / lambda;
    let mesh = CellMesh::build(&MeshSettings::new(lambda, 40.0, 1.0)).unwrap();
    let tributary = mesh.bottom_tributary_lengths();
    let forces: Vec<[f64; 2]> = mesh
        .bottom
        .iter()
        .zip(&tributary)
        .map(|(&n, l)| {
            let x = mesh.nodes[n][0];
            [0.3 * (k * x).sin() * l, 0.6 * (k * x).cos() * l]
        })
        .collect();
    let parts = CellParts {
        mesh,
        law: Box::new(material::NeoHooke::new(0.5, 500.0).unwrap()),
        contact: None,
        surface: Box::new(surface::Sine::new(lambda, 1.0).unwrap()),
        volumetric: Volumetric::MeanDilatation,
        top: TopCondition::Clamped,
    };
    (CellModel::new(parts).unwrap(), forces)
}

/// The face load as a step load.
fn face_load(forces: &[[f64; 2]]) -> StepLoad<'_> {
    StepLoad {
        face_forces: Some(forces),
        ..StepLoad::default()
    }
}

fn settings() -> NewtonSettings {
    NewtonSettings {
        residual_tolerance: 1e-10,
        increment_tolerance: 1e-12,
        ..Default::default()
    }
}

#[test]
fn staged_solve_reaches_the_direct_solution() {
    let (mut model, forces) = loaded_cell();
    let mut state = model.initial_state();
    let mut matrix = model.matrix();
    let mut direct = vec![0.0; model.size()];
    let mut system = CellStep {
        model: &mut model,
        state: &mut state,
        load: face_load(&forces),
    };
    let d = solve_in_stages(
        &mut system,
        &mut FaerLdlt::default(),
        &mut matrix,
        &mut direct,
        &settings(),
        1,
    )
    .unwrap();
    let peak = direct.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 1.0, "the load must deform the cell nonlinearly, peak {peak} µm");
    for stages in [2, 4] {
        let mut staged = vec![0.0; direct.len()];
        let s = solve_in_stages(
            &mut system,
            &mut FaerLdlt::default(),
            &mut matrix,
            &mut staged,
            &settings(),
            stages,
        )
        .unwrap();
        let diff = staged
            .iter()
            .zip(&direct)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "{stages} stages: {} iterations (direct {}), max |Δu| {diff:.2e} µm of peak {peak:.3} µm",
            s.iterations, d.iterations
        );
        assert!(
            diff < 1e-7 * peak,
            "{stages} stages end {diff:e} µm from the direct solution"
        );
        assert!(system.load.offset.is_none(), "the offset must not outlive the solve");
        assert!(s.iterations >= stages, "each stage is a Newton solve");
    }
}

#[test]
fn residual_offset_enters_the_potential_consistently() {
    let (mut model, forces) = loaded_cell();
    let mut state = model.initial_state();
    let n = model.size();
    let offset: Vec<f64> = (0..n).map(|i| 0.01 * ((i as f64) * 0.37).sin()).collect();
    let load = StepLoad {
        offset: Some(ResidualOffset {
            force: &offset,
            scale: 0.6,
        }),
        ..face_load(&forces)
    };
    let u: Vec<f64> = (0..n).map(|i| 0.05 * ((i as f64) * 0.11).cos()).collect();
    let dir: Vec<f64> = (0..n).map(|i| ((i as f64) * 0.73).sin()).collect();
    let mut r = vec![0.0; n];
    let e0 = model.evaluate(&mut state, &load, &u, &mut r, None, true).unwrap();
    let slope: f64 = r.iter().zip(&dir).map(|(a, b)| a * b).sum();
    let h = 1e-6;
    let shifted = |s: f64| -> Vec<f64> { u.iter().zip(&dir).map(|(a, b)| a + s * b).collect() };
    let mut scratch = vec![0.0; n];
    let pp = model
        .evaluate(&mut state, &load, &shifted(h), &mut scratch, None, true)
        .unwrap()
        .potential;
    let pm = model
        .evaluate(&mut state, &load, &shifted(-h), &mut scratch, None, true)
        .unwrap()
        .potential;
    let fd = (pp - pm) / (2.0 * h);
    println!(
        "dΠ/ds: finite difference {fd:.8e}, R·d {slope:.8e} (Π = {:.4e})",
        e0.potential
    );
    assert!((fd - slope).abs() < 1e-6 * slope.abs().max(1.0));
}
