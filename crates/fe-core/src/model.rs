//! The periodic rubber cell as a nonlinear system: what it is built from ([`CellParts`]), its
//! unknowns and sparsity pattern, and its evaluation at a trial state under a step's loads.
//!
//! Residual convention: `R(u) = f_int(u) − f_contact(u) − f_ext`, with `f_ext` the downward
//! total load `P` on the shared top unknown; the tangent is `∂R/∂u` (symmetric for a
//! frictionless interface, non-symmetric with a Coulomb one). The element loop lives in [`crate::assembly`], the contact face in
//! [`crate::contact_assembly`]; the model itself holds no state of a run (see
//! [`crate::state`]).

use std::time::Instant;

use crate::assembly_plan::AssemblyPlan;
use crate::constitutive::Constitutive;
use crate::contact_geometry::Placement;
use crate::contact_law::ContactLaw;
use crate::dofs::{DofMap, TopCondition};
use crate::element::Volumetric;
use crate::error::FeError;
use crate::mesh::CellMesh;
use crate::rough_surface::RoughSurface;
use crate::scatter::Scatter;
use crate::shapes::ElementShapes;
use crate::sparse::CscMatrix;
use crate::state::{CellState, StepLoad};

/// Energies and forces of an evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluation {
    /// Stored strain energy, µm²·MPa.
    pub stored_energy: f64,
    /// Viscous dissipation of the step, µm²·MPa.
    pub dissipation: f64,
    /// Total contact force on the rubber, µm·MPa.
    pub contact_force: [f64; 2],
    /// Total incremental potential `Π = W_alg + Φ_contact − f_ext·u` (µm²·MPa) whose gradient
    /// is the residual (`W_alg`: the laws' [`crate::IsochoricResponse::potential`]; the stored
    /// energy for elastic laws).
    pub potential: f64,
    /// `Σ |terms of Π|`, the scale of its round-off.
    pub potential_scale: f64,
    /// Energy stored in the contact penalty springs, µm²·MPa.
    pub contact_energy: f64,
    /// `stored_energy` and `dissipation` were computed (see [`CellModel::evaluate`]).
    pub has_energies: bool,
    /// Face nodes carrying contact pressure.
    pub nodes_in_contact: usize,
}

/// Most branch-history values a model may hold (each of committed and trial): 4 · 10⁸, i.e.
/// 6.4 GB for both (the default scene holds 2 · 10⁶).
pub const MAX_HISTORY_VALUES: usize = 400_000_000;

/// Everything the cell model is built from.
pub struct CellParts {
    /// The mesh.
    pub mesh: CellMesh,
    /// The rubber.
    pub law: Box<dyn Constitutive>,
    /// The contact law (None: no contact, loads only).
    pub contact: Option<Box<dyn ContactLaw>>,
    /// The rigid surface.
    pub surface: Box<dyn RoughSurface>,
    /// Volumetric integration.
    pub volumetric: Volumetric,
    /// Top boundary condition.
    pub top: TopCondition,
}

/// The assembled periodic cell: mesh, unknowns, laws, surface and the fixed sparsity pattern.
pub struct CellModel {
    /// Mesh.
    pub mesh: CellMesh,
    /// Degrees of freedom.
    pub dofs: DofMap,
    /// Material law.
    pub law: Box<dyn Constitutive>,
    /// Contact law.
    pub contact: Option<Box<dyn ContactLaw>>,
    /// Rigid surface.
    pub surface: Box<dyn RoughSurface>,
    /// Vertical offset of the surface, µm (the asperity top at y = 0).
    pub(crate) lift: f64,
    pub(crate) volumetric: Volumetric,
    pub(crate) geometry: ElementShapes,
    pub(crate) element_scatter: Vec<Scatter>,
    pub(crate) node_scatter: Vec<Scatter>,
    /// The element loop's scatter in gather form.
    pub(crate) plan: AssemblyPlan,
    /// The element blocks of the last evaluation ([`crate::assembly_plan`]).
    pub(crate) blocks: Vec<f64>,
    /// Per element, the stored energy, potential and dissipation of the last evaluation.
    pub(crate) element_energies: Vec<[f64; 3]>,
    pub(crate) tributary: Vec<f64>,
    pattern: CscMatrix,
    /// History values per element (4 integration points × the law's length).
    pub(crate) history_len: usize,
    /// Per element, the viscous dissipation of the last evaluation with energies (or of the
    /// last booking, [`CellModel::book_energies`]), when tracked ([`CellModel::track_element_dissipation`]).
    pub(crate) element_dissipation: Option<Vec<f64>>,
    assembly_seconds: f64,
}

impl CellModel {
    /// Numbers the unknowns and builds the sparsity pattern.
    pub fn new(parts: CellParts) -> Result<Self, FeError> {
        let CellParts {
            mesh,
            law,
            contact,
            surface,
            volumetric,
            top,
        } = parts;
        if (surface.period() - mesh.width).abs() > 1e-9 * mesh.width {
            return Err(FeError::Invalid(format!(
                "cell width {} µm differs from the surface period {} µm",
                mesh.width,
                surface.period()
            )));
        }
        let history_values = 4 * law.history_len() * mesh.elements.len();
        if history_values > MAX_HISTORY_VALUES {
            return Err(FeError::Invalid(format!(
                "the branch history would take {:.1} GB ({} elements × 4 points × {} values, twice: committed \
                 and trial), more than the {:.1} GB allowed; use a coarser mesh, a lower block or fewer Prony terms",
                2.0 * 8.0 * history_values as f64 / 1e9,
                mesh.elements.len(),
                law.history_len(),
                2.0 * 8.0 * MAX_HISTORY_VALUES as f64 / 1e9
            )));
        }
        let dofs = DofMap::new(&mesh, top)?;
        let element_scatter: Vec<Scatter> = mesh
            .elements
            .iter()
            .map(|e| {
                let locals: Vec<&Vec<(usize, f64)>> = e
                    .nodes
                    .iter()
                    .flat_map(|&n| [&dofs.node_dofs[n][0], &dofs.node_dofs[n][1]])
                    .collect();
                Scatter::new(&locals)
            })
            .collect();
        let mut node_scatter: Vec<Scatter> = mesh
            .bottom
            .iter()
            .map(|&n| Scatter::new(&[&dofs.node_dofs[n][0], &dofs.node_dofs[n][1]]))
            .collect();
        let mut pairs: Vec<(usize, usize)> = element_scatter.iter().flat_map(|s| s.pairs()).collect();
        pairs.extend(node_scatter.iter().flat_map(|s| s.pairs()));
        pairs.extend((0..dofs.n_free).map(|i| (i, i)));
        let pattern = CscMatrix::from_pattern(dofs.n_free, &pairs);
        // The element tangents reach the matrix through the plan; only the face nodes' scatters
        // add matrix entries themselves.
        node_scatter.iter_mut().for_each(|s| s.locate(&pattern));
        let tributary = mesh.bottom_tributary_lengths();
        let geometry = ElementShapes::new(&mesh.elements);
        let plan = AssemblyPlan::new(&element_scatter, dofs.n_free, &pattern);
        let element_energies = vec![[0.0; 3]; geometry.len()];
        Ok(Self {
            history_len: 4 * law.history_len(),
            lift: surface.max_height(),
            mesh,
            dofs,
            law,
            contact,
            surface,
            volumetric,
            geometry,
            element_scatter,
            node_scatter,
            blocks: plan.buffer(),
            element_energies,
            plan,
            tributary,
            pattern,
            element_dissipation: None,
            assembly_seconds: 0.0,
        })
    }

    /// The undeformed, unloaded state: zero displacements, the surface at shift 0, virgin
    /// branch history, no multipliers and no stick points.
    pub fn initial_state(&self) -> CellState {
        let slot = self.history_slot();
        let mut history = vec![0.0; slot * self.mesh.elements.len()];
        if self.history_len > 0 {
            let hl = self.law.history_len();
            for chunk in history.chunks_mut(slot) {
                for gp in 0..4 {
                    self.law.init_history(&mut chunk[gp * hl..(gp + 1) * hl]);
                }
            }
        }
        let n_face = self.mesh.bottom.len();
        CellState {
            u: vec![0.0; self.dofs.n_free],
            shift: 0.0,
            load: 0.0,
            friction: false,
            full_slip: false,
            multipliers: vec![0.0; n_face],
            stick_points: vec![None; n_face],
            friction_work: 0.0,
            history_slot: slot,
            history_trial: history.clone(),
            history_committed: history,
        }
    }

    /// An empty matrix with the model's (fixed) sparsity pattern.
    pub fn matrix(&self) -> CscMatrix {
        self.pattern.clone()
    }

    /// Branch-history values stored per element (at least 1, so that the buffers index
    /// alike for laws without history).
    pub(crate) fn history_slot(&self) -> usize {
        self.history_len.max(1)
    }

    /// Number of free unknowns.
    pub fn size(&self) -> usize {
        self.dofs.n_free
    }

    /// Seconds spent assembling so far.
    pub fn assembly_seconds(&self) -> f64 {
        self.assembly_seconds
    }

    /// Books `seconds` of assembly done outside [`CellModel::evaluate`].
    pub(crate) fn add_assembly_seconds(&mut self, seconds: f64) {
        self.assembly_seconds += seconds;
    }

    /// Where the surface sits when shifted by `shift` µm.
    pub fn placement(&self, shift: f64) -> Placement {
        Placement { shift, lift: self.lift }
    }

    /// Residual (and tangent) at the trial displacements `u` from the committed `state` under
    /// `step`; writes the trial branch history into `state`. `tangent` must have the model's
    /// pattern. With `energies = false` a law may skip its stored energy and dissipation (a
    /// 40-term viscoelastic law spends most of its time there), which the Newton iterations do
    /// not need: their line search uses the potential.
    pub fn evaluate(
        &mut self,
        state: &mut CellState,
        step: &StepLoad,
        u: &[f64],
        residual: &mut [f64],
        mut tangent: Option<&mut CscMatrix>,
        energies: bool,
    ) -> Result<Evaluation, FeError> {
        let start = Instant::now();
        residual.iter_mut().for_each(|r| *r = 0.0);
        if let Some(k) = tangent.as_deref_mut() {
            k.clear();
        }
        self.law.prepare_time_step(step.dt);
        let mut per_element = self.element_dissipation.take();
        let assembled = self.assemble_elements(
            state,
            step.dt,
            u,
            residual,
            tangent.as_deref_mut(),
            energies,
            per_element.as_deref_mut().filter(|_| energies),
        );
        self.element_dissipation = per_element;
        let mut eval = assembled?;
        self.assemble_contact(state, step, u, residual, tangent, &mut eval);
        if let Some(ff) = step.face_forces {
            for (i, f) in ff.iter().enumerate() {
                self.node_scatter[i].add(&[-f[0], -f[1]], None, residual, None);
                let mut d = [0.0; 2];
                self.node_scatter[i].gather(u, &mut d);
                let w = f[0] * d[0] + f[1] * d[1];
                eval.potential -= w;
                eval.potential_scale += w.abs();
            }
        }
        if let Some(offset) = step.offset {
            for ((r, fi), ui) in residual.iter_mut().zip(offset.force).zip(u) {
                *r += offset.scale * fi;
                eval.potential += offset.scale * fi * ui;
            }
        }
        if let Some(t) = self.dofs.top_vertical {
            residual[t] += step.load;
            eval.potential += step.load * u[t];
            eval.potential_scale += (step.load * u[t]).abs();
        }
        self.assembly_seconds += start.elapsed().as_secs_f64();
        Ok(eval)
    }

    /// The evaluation `last` (the one that wrote the trial history of `state`: a stress-only
    /// evaluation under `step` at its solution) with the energies booked, without the element
    /// kernels ([`crate::Constitutive::book_step`]); afterwards the trial history is the one
    /// an energy evaluation at that state writes. `None` when the law cannot book: evaluate
    /// with `energies = true` instead. Call it once after that stress-only evaluation and
    /// before any other: it completes that evaluation's trial history and adds to its
    /// per-element energies.
    pub fn book_energies(&mut self, state: &mut CellState, step: &StepLoad, last: &Evaluation) -> Option<Evaluation> {
        if last.has_energies {
            return Some(*last);
        }
        let start = Instant::now();
        let [stored, dissipation] = self.book_elements(state, step.dt)?;
        self.assembly_seconds += start.elapsed().as_secs_f64();
        Some(Evaluation {
            stored_energy: stored,
            dissipation,
            has_energies: true,
            ..*last
        })
    }

    /// Accepts `u` as the converged configuration of `step`: the trial history becomes the
    /// committed one, the interface's stick points move and its friction work is booked
    /// ([`CellModel::commit_contact`]), and the surface position, top load and friction switch
    /// are recorded.
    pub fn commit(&self, state: &mut CellState, step: &StepLoad, u: &[f64]) {
        state.commit_history();
        self.commit_contact(state, step, u);
        state.u.copy_from_slice(u);
        state.shift = step.shift;
        state.load = step.load;
        state.friction = step.friction;
        state.full_slip = step.full_slip;
    }

    /// Displacement of every node, µm.
    pub fn nodal_displacements(&self, u: &[f64]) -> Vec<[f64; 2]> {
        (0..self.mesh.nodes.len())
            .map(|n| [self.dofs.value(n, 0, u), self.dofs.value(n, 1, u)])
            .collect()
    }
}
