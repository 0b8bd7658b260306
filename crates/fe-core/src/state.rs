//! What a cell carries from one step to the next ([`CellState`]) and what a step imposes on
//! it ([`StepLoad`]).
//!
//! A [`crate::model::CellModel`] holds what does not change during a run (mesh, unknowns,
//! laws, surface, sparsity pattern; its only mutable parts are the law's per-time-step
//! factors and the assembly timer); procedures own the state and pass each step's loads to
//! the model's evaluation, so that two procedures can drive one model without touching its
//! fields.

/// The committed state of the cell and the trial history of the last evaluation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellState {
    /// Free unknowns of the committed configuration, µm.
    pub u: Vec<f64>,
    /// Horizontal position of the rigid surface at the committed configuration, µm
    /// (`y = s(x − shift) − lift`; sliding moves it to −slid).
    pub shift: f64,
    /// Total downward load on the top at the committed configuration, µm·MPa.
    pub load: f64,
    /// Whether the Coulomb interface acted in the committed step.
    pub friction: bool,
    /// Whether it acted in full slip (the steady state, [`StepLoad::full_slip`]).
    pub full_slip: bool,
    /// Per face node, the augmented-Lagrange multiplier, MPa.
    pub multipliers: Vec<f64>,
    /// Per face node, the committed stick point of the Coulomb interface (x in the surface's
    /// own frame, µm); out of contact, the surface point under the node (so that a node coming
    /// into contact during sliding starts from the slip over its step); `None` before the
    /// interface acts.
    pub stick_points: Vec<Option<f64>>,
    /// Interface friction work so far (ALLFD), µm²·MPa.
    pub friction_work: f64,
    /// Values per element of the branch history (4 integration points × the law's length).
    pub(crate) history_slot: usize,
    /// History of the committed configuration, `history_slot` values per element.
    pub(crate) history_committed: Vec<f64>,
    /// History written by the last evaluation (the trial of the current step). An energy
    /// evaluation rewrites all of it, and a step is committed only after one; at a step
    /// boundary it holds the step before's values (the commit swaps the two buffers), which
    /// nothing reads, so a checkpoint leaves it out ([`CellState::restore_trial`] rebuilds it).
    #[serde(skip)]
    pub(crate) history_trial: Vec<f64>,
}

impl CellState {
    /// Rebuilds the trial history from the committed one (after a checkpoint is read).
    pub(crate) fn restore_trial(&mut self) {
        self.history_trial.clone_from(&self.history_committed);
    }

    /// Accepts the trial history of the last evaluation as converged: the buffers swap, so a
    /// step costs no copy of the history (21 MB a step on the default scene).
    pub(crate) fn commit_history(&mut self) {
        std::mem::swap(&mut self.history_committed, &mut self.history_trial);
    }
}

/// A constant out-of-balance force `scale · force` (µm·MPa per unknown) added to the residual,
/// with `scale · force·u` added to the potential: the homotopy of a staged solve (see
/// [`crate::procedures::staged::solve_in_stages`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualOffset<'a> {
    /// The force, one value per unknown.
    pub force: &'a [f64],
    /// Its scale.
    pub scale: f64,
}

/// What one step imposes on the cell: its time step, the surface position, the top load and
/// any extra forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepLoad<'a> {
    /// Time step of the increment, s (0: an instantaneous response).
    pub dt: f64,
    /// Horizontal position of the rigid surface, µm.
    pub shift: f64,
    /// Total downward load on the shared top unknown, µm·MPa (N/m).
    pub load: f64,
    /// Whether the Coulomb interface acts (the indentation runs frictionless: it imposes no
    /// tangential motion, and stick–slip chatter at the growing contact edge would only stall
    /// Newton there; sliding switches it on). Off in `StepLoad::default()`.
    pub friction: bool,
    /// Steady sliding in the surface frame: every contact node slips (the rubber flows past
    /// the surface in +x), so the Coulomb traction is `−µ p` along the surface tangent and
    /// no stick point is used. Off in `StepLoad::default()`.
    pub full_slip: bool,
    /// Nodal forces on the contact face (µm·MPa), aligned with the mesh's `bottom` nodes (a
    /// test load).
    pub face_forces: Option<&'a [[f64; 2]]>,
    /// A constant out-of-balance force (staged solves); `None` in every ordinary solve.
    pub offset: Option<ResidualOffset<'a>>,
}
