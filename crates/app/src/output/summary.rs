//! What a run reports: the types of `summary.json` (field order is the file's key order) and
//! the result a run hands to the writers.

use fe_core::contact_assembly::ContactNode;
use serde::Serialize;

/// Time split of a run, s.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq)]
pub struct Timings {
    /// Mesh and model set-up (numbering, sparsity pattern).
    pub mesh_s: f64,
    /// Element and contact assembly.
    pub assembly_s: f64,
    /// Sparse factorisations.
    pub factorisation_s: f64,
    /// Triangular solves.
    pub solve_s: f64,
}

/// The small-strain half-plane reference for a single sine (Westergaard), with the
/// instantaneous plane-strain modulus of the material.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct WestergaardReference {
    /// Full-contact pressure p*, MPa.
    pub full_contact_pressure_mpa: f64,
    /// Contact fraction 2a/λ.
    pub contact_fraction: f64,
    /// Penetration depth A(1 − cos 2πa/λ), µm.
    pub penetration_um: f64,
    /// (FE − Westergaard)/Westergaard of the contact fraction.
    pub contact_fraction_deviation: f64,
}

/// Fewest slide steps a contact crossing should take: surface A at −35 °C (a contact 7 % of
/// the period) gives µ_force 0.0328 in 3.5 steps, 0.0351 in 14 and 0.0353 in 28 (the spectral
/// estimate 0.0354); surface B at 25 °C 0.0269 in 12 steps and 0.0269 in 23.
pub const MIN_STEPS_PER_CONTACT: f64 = 12.0;

/// The friction estimates and the material at the excitation, shared by both procedures'
/// summaries (flattened into `summary.json`: the same keys for both).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Estimates {
    /// µ from the reaction forces (transient: over the last whole period).
    pub mu_force: f64,
    /// µ from the dissipated energy (transient: the last period's work; steady state: the
    /// branches' work form `Σ ∮ Q_i : dE` per unit slide, with the interface's slip work).
    pub mu_energy: f64,
    /// The semi-analytical µ0 = π (E'/p̄) tan δ (h/λ)³.
    pub mu_semi_analytical: f64,
    /// E' at f = v/λ and the temperature, MPa.
    pub storage_at_excitation_mpa: f64,
    /// tan δ at f = v/λ and the temperature.
    pub tan_delta_at_excitation: f64,
    /// Excitation frequency v/λ, Hz.
    pub excitation_hz: f64,
}

/// What a sliding run adds to `summary.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SlidingSummary {
    /// µ_force, µ_energy, µ0 and the material at v/λ.
    #[serde(flatten)]
    pub estimates: Estimates,
    /// Steady state reached (else stopped at max_periods).
    pub steady: bool,
    /// Constant-speed periods slid.
    pub periods: f64,
    /// Per-period µ_force.
    pub period_mu_force: Vec<f64>,
    /// Stored energy at the end (ALLSE), µm²·MPa per unit depth.
    pub allse: f64,
    /// Viscous dissipation of the whole run (ALLCD).
    pub allcd: f64,
    /// Interface friction work (ALLFD).
    pub allfd: f64,
    /// External work of the whole run: the indentation's stored and dissipated energy at its
    /// end, plus the work of the moving surface and the top load while sliding.
    pub external_work: f64,
    /// (W_ext − ALLSE − ALLCD − ALLFD)/W_ext.
    pub energy_balance_error: f64,
    /// Sliding steps and Newton iterations.
    pub sliding_steps: usize,
    /// Newton iterations of the accepted sliding steps.
    pub sliding_newton_iterations: usize,
    /// Newton iterations spent in sliding attempts that failed and were cut back.
    pub sliding_failed_newton_iterations: usize,
    /// Mean slide increment actually used over the last whole period (the period over the
    /// steps in it), µm; below the requested one when steps were cut back.
    pub slide_increment_um: f64,
    /// Slide increment requested: `loading.slide_increment_um` (default λ_min/50) snapped to
    /// the face elements, µm.
    pub requested_slide_increment_um: f64,
    /// Steps in which a point of the rubber crosses a contact patch: the last period's mean
    /// patch width (contact fraction × period / patches at the end) over the slide increment
    /// actually used (`slide_increment_um`).
    /// Below [`MIN_STEPS_PER_CONTACT`] µ_force is low by several per cent (docs/paper-study.md, "Slide
    /// increment and narrow contacts").
    pub steps_per_contact: f64,
    /// The steps a crossing the run aims at and warns below: [`MIN_STEPS_PER_CONTACT`], 5
    /// under `preset: Fast` (`crate::resolution::Targets`).
    pub wanted_steps_per_contact: f64,
}

impl SlidingSummary {
    /// The slide increment (µm) that would cross a contact in `wanted_steps_per_contact`
    /// steps, when this run took fewer; `None` when it took enough.
    pub fn resolving_increment(&self) -> Option<f64> {
        (self.steps_per_contact < self.wanted_steps_per_contact)
            .then(|| self.slide_increment_um * self.steps_per_contact / self.wanted_steps_per_contact)
    }
}

/// What the steady-state procedure adds to `summary.json` (`procedure: SteadyState`): the
/// sliding keys that apply, and its own accuracy and cost.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SteadySummary {
    /// µ_force, µ_energy, µ0 and the material at v/λ.
    #[serde(flatten)]
    pub estimates: Estimates,
    /// (µ_energy − µ_force)/µ_force: the discretisation's energy closure.
    pub closure_error: f64,
    /// The Coulomb interface's slip work as a part of µ_energy's (0 when frictionless).
    pub interface_share: f64,
    /// Face elements across the narrowest contact patch.
    pub elements_per_contact: f64,
    /// `dµ/d ln v` of the small-strain spectral estimate at v/1.25 and 1.25 v: the stick–slip
    /// indicator (`null` if that estimate failed).
    pub dmu_dlnv: Option<f64>,
    /// Where µ falls with speed: `R = p̄ |dµ/d ln v| 2πH/(λ G''(v/λ))`, the friction's negative
    /// damping over the block's own; above 1 the steady state is likely unstable (stick–slip):
    /// check it with the transient. `null` where µ rises with speed.
    pub stick_slip_ratio: Option<f64>,
    /// The face columns: `uniform`, `graded at the spectral patches` or `graded at the FE
    /// patches (re-placed once)`.
    pub face: &'static str,
    /// The widest face column, µm (`contact_size_um` on a uniform face).
    pub coarse_size_um: f64,
    /// Face columns (contact nodes).
    pub face_columns: usize,
    /// Seconds of the first solve when the fine columns were re-placed from the FE contact
    /// (0 otherwise); included in the run's wall time.
    pub first_placement_s: f64,
    /// What the solve started from: `indentation` or `continuation` (the previous point of
    /// a sweep over temperatures or speeds, on the same mesh).
    pub start: &'static str,
    /// Newton iterations of the steady solve (the starting indentation's are in
    /// `newton_iterations`).
    pub iterations: usize,
    /// GMRES iterations in all.
    pub linear_iterations: usize,
    /// Residual evaluations (one element pass each in GMRES, two where the local tangent is
    /// assembled too).
    pub residual_evaluations: usize,
    /// Final ‖R‖₂/(p̄ W).
    pub relative_residual: f64,
    /// Seconds in GMRES (its residual evaluations and preconditioner solves).
    pub gmres_s: f64,
}

/// What a run reports (`summary.json`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// The sliding procedure: `Transient` or `SteadyState`.
    pub procedure: &'static str,
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Penetration depth, µm (DESIGN.md §4).
    pub penetration_um: f64,
    /// Total normal contact force / period, MPa.
    pub mean_pressure_mpa: f64,
    /// Largest nodal contact pressure, MPa.
    pub max_pressure_mpa: f64,
    /// Number of contact patches.
    pub contact_patches: usize,
    /// Free unknowns.
    pub dofs: usize,
    /// Elements.
    pub elements: usize,
    /// Nodes.
    pub nodes: usize,
    /// Contact element size used, µm.
    pub contact_size_um: f64,
    /// Load increments.
    pub steps: usize,
    /// Newton iterations in all.
    pub newton_iterations: usize,
    /// Of these, chord steps: solves with the factorisation of an earlier iterate
    /// (`fe_core::newton`); the others each factorised their tangent.
    pub chord_iterations: usize,
    /// Cut-backs.
    pub cutbacks: usize,
    /// Augmented-Lagrange loops.
    pub augmentations: usize,
    /// Newton solves (indentation and sliding steps) accepted with the residual above its
    /// tolerance, at most 100× it, because the increment had stalled; warned about when > 0.
    pub accepted_loose_steps: usize,
    /// Largest remaining penetration of a node into the surface, µm (the contact error).
    pub max_penetration_um: f64,
    /// Vertical displacement of the top, µm.
    pub top_displacement_um: f64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// Time split.
    pub timings: Timings,
    /// The surface, material, contact law and solver used.
    pub model: ModelDescription,
    /// Small-strain closed form, for a single sine.
    pub westergaard: Option<WestergaardReference>,
    /// Sliding results (speed > 0).
    #[serde(flatten)]
    pub sliding: Option<SlidingSummary>,
    /// Steady-state results (`procedure: SteadyState`).
    #[serde(flatten)]
    pub steady_state: Option<SteadySummary>,
    /// The face element size and slide increment used, where each came from and why
    /// (`crate::resolution`; `null` for runs built outside a scene's simulation).
    pub resolution: Option<crate::resolution::Resolution>,
}

impl RunSummary {
    /// The results that came out NaN or infinite; none may reach `summary.json` (serde_json
    /// would write them as `null`).
    pub fn non_finite(&self) -> Vec<&'static str> {
        let mut values = vec![
            ("contact_fraction", self.contact_fraction),
            ("penetration_um", self.penetration_um),
            ("mean_pressure_mpa", self.mean_pressure_mpa),
            ("max_pressure_mpa", self.max_pressure_mpa),
            ("max_penetration_um", self.max_penetration_um),
            ("top_displacement_um", self.top_displacement_um),
        ];
        if let Some(s) = &self.sliding {
            values.extend([
                ("mu_force", s.estimates.mu_force),
                ("mu_energy", s.estimates.mu_energy),
                ("mu_semi_analytical", s.estimates.mu_semi_analytical),
                ("allse", s.allse),
                ("allcd", s.allcd),
                ("allfd", s.allfd),
                ("external_work", s.external_work),
                ("energy_balance_error", s.energy_balance_error),
                ("steps_per_contact", s.steps_per_contact),
            ]);
            if s.period_mu_force.iter().any(|m| !m.is_finite()) {
                values.push(("period_mu_force", f64::NAN));
            }
        }
        if let Some(s) = &self.steady_state {
            values.extend([
                ("mu_force", s.estimates.mu_force),
                ("mu_energy", s.estimates.mu_energy),
                ("closure_error", s.closure_error),
            ]);
        }
        values
            .into_iter()
            .filter(|(_, v)| !v.is_finite())
            .map(|(k, _)| k)
            .collect()
    }
}

/// One line for each adapter of the run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelDescription {
    /// Surface.
    pub surface: String,
    /// Material.
    pub material: String,
    /// Contact law.
    pub contact: String,
    /// Linear solver.
    pub solver: String,
}

/// The result of a run: the summary, the final contact face and the sliding record.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The summary.
    pub summary: RunSummary,
    /// The contact face at the end.
    pub contact_nodes: Vec<ContactNode>,
    /// Per-step record of the sliding (empty for an indentation).
    pub history: fe_core::SlidingHistory,
    /// The contact face at the end of the indentation (empty when the run resumed a slide or
    /// solved the steady state).
    pub indentation_nodes: Vec<ContactNode>,
    /// Where the surface is at the end (`y = s(x − shift) − lift` sampled over the cell's
    /// period, µm) and at the end of the indentation.
    pub surface_line: Vec<(f64, f64)>,
    /// The surface at the end of the indentation (empty as `indentation_nodes`).
    pub indentation_surface_line: Vec<(f64, f64)>,
    /// Slide distance at which steady sliding starts (the end of the acceleration), µm.
    pub steady_from_um: f64,
}
