//! Errors of the finite-element core.

use crate::constitutive::ConstitutiveError;
use crate::linear_solver::SolverError;

/// What went wrong in the core; every variant says what to change.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum FeError {
    /// Mesh parameters that cannot give a valid mesh.
    #[error("mesh: {0}")]
    Mesh(String),
    /// A point law failed in an element.
    #[error("element {element}, integration point {point}: {source}")]
    Constitutive {
        /// Element index.
        element: usize,
        /// Integration point (0..4; 4 = element-level volumetric part).
        point: usize,
        /// The law's error.
        source: ConstitutiveError,
    },
    /// The linear solver failed.
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// Newton did not converge.
    #[error(
        "Newton did not converge in {iterations} iterations (residual {residual_norm:.3e}, increment {increment_norm:.3e}); \
         try smaller load steps or a softer contact penalty"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Final residual norm, µm·MPa.
        residual_norm: f64,
        /// Final increment norm (max), µm.
        increment_norm: f64,
    },
    /// The load-stepping procedure gave up.
    #[error("{procedure}: gave up at load factor {load_factor:.4} after {cutbacks} cut-backs: {last_error}")]
    StepFailed {
        /// Which procedure.
        procedure: String,
        /// Load factor reached.
        load_factor: f64,
        /// Cut-backs made.
        cutbacks: usize,
        /// Why the last attempt failed.
        last_error: String,
    },
    /// A sliding step failed at every cut-back.
    #[error(
        "sliding: gave up at t = {time_s:.6e} s, {slid_um:.4} µm slid (step {step}, {periods:.2} periods at speed) after \
         {cutbacks} cut-backs; residual of each failed attempt [{shown}] µm·MPa; last: {last_error}",
        shown = show_residuals(.residuals)
    )]
    SlideFailed {
        /// Time reached, s.
        time_s: f64,
        /// Distance slid, µm.
        slid_um: f64,
        /// The step that failed (1-based).
        step: usize,
        /// Constant-speed periods slid so far.
        periods: f64,
        /// Cut-backs in the whole slide.
        cutbacks: usize,
        /// Final residual norm of each failed attempt of the step (NaN: the attempt failed
        /// before a residual, e.g. in the linear solver).
        residuals: Vec<f64>,
        /// Why the last attempt failed.
        last_error: String,
    },
    /// Inputs that do not fit together.
    #[error("{0}")]
    Invalid(String),
}

/// `1.234e-3, NaN, …`: residual norms as the error message shows them.
fn show_residuals(residuals: &[f64]) -> String {
    residuals
        .iter()
        .map(|r| format!("{r:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
