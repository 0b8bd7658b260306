//! The sliding step's predictor: the field translated with the surface (exact in steady
//! sliding, [`crate::translation`]), plus, in steps shorter than half a face element, the last
//! step's unexplained change, translated and scaled to this increment.
//!
//! The unexplained change holds the field's evolution (the drag of the stuck face, the creep
//! of the mean indentation, the contact moving node by node) and the correction of the rows
//! whose shift is a fraction of their spacing (every row in a step shorter than an element,
//! the coarse rows deep in the block in any step). In steps of whole or half elements that
//! correction belongs to the shift's phase, which cycles through few values, and carrying it
//! to the next phase adds to the error instead of removing it: on the default scene (2 µm
//! steps, 0.25 µm face, 4 and 8 µm rows at depth) the predicted residual is 130 µm·MPa with it
//! and 65 without, and on B at 25 °C under `preset: Fast` (whole-element steps) it lifted the
//! face off the asperity in 9 of 95 steps, each then cut back; A+B at 25 °C on its 0.25 µm face
//! (0.22 µm steps, 0.89 of an element) took 13 448 Newton iterations and 37 cut-backs with it,
//! 8 054 and 5 without. In shorter steps the face's phase advances little from step to step,
//! and the change carried over is the contact's smooth node-by-node motion (A+B at 25 °C on a
//! 1 µm face, 0.22 µm steps: 14 028 Newton iterations with it, 22 793 without).

use crate::dofs::DofMap;
use crate::mesh::CellMesh;
use crate::model::CellModel;
use crate::procedures::increment::whole_spacings;
use crate::translation::RowTranslation;

/// What the predictor carries from step to step.
pub(crate) struct Predictor {
    translation: RowTranslation,
    /// The part of the last recorded step that the translation did not predict (the drag of
    /// the stuck face, the creep of the mean indentation, the approach to steady state), per
    /// µm slid.
    unexplained: Option<Vec<f64>>,
    /// Whether `unexplained` comes from a step of whole node spacings.
    record_is_whole: bool,
    /// Scratch: the translated rate.
    carried: Vec<f64>,
    /// A Coulomb interface: the first step starts from the stuck face dragged along.
    coulomb: bool,
}

/// The part of a [`Predictor`] that a checkpoint keeps.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct PredictorMemory {
    unexplained: Option<Vec<f64>>,
    record_is_whole: bool,
}

/// A step's prediction: the field translated with the surface, and the trial to start from.
pub(crate) struct Prediction {
    pub(crate) translated: Vec<f64>,
    pub(crate) trial: Vec<f64>,
}

impl Predictor {
    pub(crate) fn new(model: &CellModel, n: usize) -> Self {
        Self::remembering(model, n, PredictorMemory::default())
    }

    /// A predictor for `model` that starts from a checkpoint's `memory`.
    pub(crate) fn remembering(model: &CellModel, n: usize, memory: PredictorMemory) -> Self {
        Self::on_mesh(&model.mesh, n, model.has_interface_friction(), memory)
    }

    /// A predictor for `n` unknowns on `mesh` (`coulomb`: the interface has friction).
    fn on_mesh(mesh: &CellMesh, n: usize, coulomb: bool, memory: PredictorMemory) -> Self {
        Self {
            translation: RowTranslation::new(mesh),
            unexplained: memory.unexplained,
            record_is_whole: memory.record_is_whole,
            carried: vec![0.0; n],
            coulomb,
        }
    }

    /// What the predictor carries to the next step (the rest follows from the model).
    pub(crate) fn memory(&self) -> PredictorMemory {
        PredictorMemory {
            unexplained: self.unexplained.clone(),
            record_is_whole: self.record_is_whole,
        }
    }

    /// The prediction for the committed field `u` (unknowns of `dofs` on `mesh`) and a slide of
    /// `ds` µm on a face of nodes `spacing` µm apart.
    pub(crate) fn predict(&mut self, mesh: &CellMesh, dofs: &DofMap, u: &[f64], ds: f64, spacing: f64) -> Prediction {
        let mut translated = u.to_vec();
        self.translation.translate(mesh, dofs, u, -ds, &mut translated);
        let mut trial = translated.clone();
        let carries = ds < (0.5 - 1e-9) * spacing;
        if let Some(rate) = self.unexplained.as_ref().filter(|_| carries) {
            self.translation.translate(mesh, dofs, rate, -ds, &mut self.carried);
            trial.iter_mut().zip(&self.carried).for_each(|(t, c)| *t += ds * c);
        } else if self.coulomb && self.unexplained.is_none() {
            // The first step with a Coulomb interface starts from rest: the face sticks
            // and is dragged with the surface, the block shearing under it.
            trial.copy_from_slice(u);
            add_block_drag(mesh, dofs, &mut trial, -ds);
        }
        Prediction { translated, trial }
    }

    /// Records what the translation did not predict of a converged step of `ds` µm.
    ///
    /// A whole-spacing step's unexplained change is the field's evolution; a fractional step's
    /// also holds the correction of the face row's interpolation, which belongs to that shift
    /// only. So a fractional step does not replace a whole step's record (but it does replace
    /// a fractional one: on a flat Coulomb interface the first, cut-back steps carry the drag
    /// of the stuck face that the next ones need, when they are shorter than half an element).
    pub(crate) fn record(&mut self, solution: &[f64], translated: &[f64], ds: f64, spacing: f64) {
        let whole = whole_spacings(ds, spacing);
        if whole || !self.record_is_whole {
            self.record_is_whole = whole;
            self.unexplained = Some(solution.iter().zip(translated).map(|(a, b)| (a - b) / ds).collect());
        }
    }
}

/// Adds the simple shear `u_x += dx (1 − y/H)` of the block (face dragged by `dx` µm, top
/// held) to the free unknowns `u`.
fn add_block_drag(mesh: &CellMesh, dofs: &DofMap, u: &mut [f64], dx: f64) {
    let height = mesh.height;
    for (node, [_, y]) in mesh.nodes.iter().enumerate() {
        if let Some(d) = dofs.own(node, 0) {
            u[d] += dx * (1.0 - y / height);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dofs::TopCondition;
    use crate::mesh::MeshSettings;
    use std::f64::consts::TAU;

    #[test]
    fn the_last_change_is_carried_only_in_steps_shorter_than_half_an_element() {
        // λ = 20 µm, 40 µm high, 1 µm face elements; a smooth field decaying into depth.
        let mesh = CellMesh::build(&MeshSettings::new(20.0, 40.0, 1.0)).unwrap();
        let dofs = DofMap::new(&mesh, TopCondition::SharedVertical).unwrap();
        let n = dofs.n_free;
        let mut u = vec![0.0; n];
        for (node, [x, y]) in mesh.nodes.iter().enumerate() {
            for c in 0..2 {
                if let Some(d) = dofs.own(node, c) {
                    u[d] = 0.1 * (-TAU * y / 20.0).exp() * (TAU * x / 20.0 + c as f64).sin();
                }
            }
        }
        let mut p = Predictor::on_mesh(&mesh, n, false, PredictorMemory::default());
        // A recorded quarter-element step whose unexplained change is the rate r (per µm).
        let rate: Vec<f64> = u.iter().map(|v| 0.5 * v + 1e-3).collect();
        let solution: Vec<f64> = rate.iter().map(|r| 0.25 * r).collect();
        p.record(&solution, &vec![0.0; n], 0.25, 1.0);
        // Whole and half elements: the translated field alone.
        for ds in [1.0, 0.5, 2.0] {
            let pr = p.predict(&mesh, &dofs, &u, ds, 1.0);
            assert_eq!(pr.trial, pr.translated, "ds = {ds}");
        }
        // With a Coulomb interface and a record, no block drag either (that is the first step's).
        let mut coulomb = Predictor::on_mesh(&mesh, n, true, p.memory());
        let pr = coulomb.predict(&mesh, &dofs, &u, 1.0, 1.0);
        assert_eq!(pr.trial, pr.translated);
        // The first Coulomb step, without a record: the face dragged with the surface.
        let mut first = Predictor::on_mesh(&mesh, n, true, PredictorMemory::default());
        let pr = first.predict(&mesh, &dofs, &u, 1.0, 1.0);
        assert!(
            pr.trial.iter().zip(&u).any(|(t, v)| (t - v).abs() > 0.5),
            "the drag of the face"
        );
        // A quarter element: the translated field plus ds times the translated rate.
        let pr = p.predict(&mesh, &dofs, &u, 0.25, 1.0);
        let mut carried = vec![0.0; n];
        p.translation.translate(&mesh, &dofs, &rate, -0.25, &mut carried);
        assert!(carried.iter().any(|c| c.abs() > 1e-3));
        for (i, c) in carried.iter().enumerate() {
            let left = pr.trial[i] - pr.translated[i] - 0.25 * c;
            assert!(left.abs() < 1e-14, "unknown {i}: {left:e}");
        }
    }
}
