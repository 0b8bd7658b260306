//! The sliding step's predictor: the field translated with the surface (exact in steady
//! sliding, [`crate::translation`]) plus the last step's unexplained change, translated and
//! scaled to this increment.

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
        Self {
            translation: RowTranslation::new(&model.mesh),
            unexplained: memory.unexplained,
            record_is_whole: memory.record_is_whole,
            carried: vec![0.0; n],
            coulomb: model.has_interface_friction(),
        }
    }

    /// What the predictor carries to the next step (the rest follows from the model).
    pub(crate) fn memory(&self) -> PredictorMemory {
        PredictorMemory {
            unexplained: self.unexplained.clone(),
            record_is_whole: self.record_is_whole,
        }
    }

    /// The prediction for the committed field `u` and a slide of `ds` µm.
    pub(crate) fn predict(&mut self, model: &CellModel, u: &[f64], ds: f64) -> Prediction {
        let mut translated = u.to_vec();
        self.translation
            .translate(&model.mesh, &model.dofs, u, -ds, &mut translated);
        let mut trial = translated.clone();
        if let Some(rate) = &self.unexplained {
            self.translation
                .translate(&model.mesh, &model.dofs, rate, -ds, &mut self.carried);
            trial.iter_mut().zip(&self.carried).for_each(|(t, c)| *t += ds * c);
        } else if self.coulomb {
            // The first step with a Coulomb interface starts from rest: the face sticks
            // and is dragged with the surface, the block shearing under it.
            trial.copy_from_slice(u);
            add_block_drag(model, &mut trial, -ds);
        }
        Prediction { translated, trial }
    }

    /// Records what the translation did not predict of a converged step of `ds` µm.
    ///
    /// A whole-spacing step's unexplained change is the field's evolution; a fractional step's
    /// also holds the correction of the face row's interpolation, which belongs to that shift
    /// only. So a fractional step does not replace a whole step's record (but it does replace
    /// a fractional one: on a flat Coulomb interface the first, cut-back steps carry the drag
    /// of the stuck face that the next ones need).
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
fn add_block_drag(model: &CellModel, u: &mut [f64], dx: f64) {
    let height = model.mesh.height;
    for (node, [_, y]) in model.mesh.nodes.iter().enumerate() {
        if let Some(d) = model.dofs.own(node, 0) {
            u[d] += dx * (1.0 - y / height);
        }
    }
}
