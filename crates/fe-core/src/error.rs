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
    /// Inputs that do not fit together.
    #[error("{0}")]
    Invalid(String),
}
