//! Errors of the app: each says what is wrong and how to fix it.

use std::path::PathBuf;

/// What went wrong in a command.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The scene file is not valid RON or has wrong keys.
    #[error("{origin}:{line}:{column}: {message}")]
    Scene {
        /// File (or "--set" / "default scene").
        origin: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A `--set key.path=value` override is malformed.
    #[error("--set {0}")]
    Override(String),
    /// The scene is valid RON but describes a model that cannot be built.
    #[error("invalid scene: {0}")]
    Invalid(String),
    /// A command that ran to its end with a failed result (scenes of a sweep, a tangent
    /// check): what failed and where to look.
    #[error("{0}")]
    Failed(String),
    /// The run was interrupted (Ctrl-C, SIGTERM) and stopped at a step boundary with a
    /// checkpoint; exit code 130.
    #[error("interrupted after {steps} sliding steps ({slid_um:.3} µm slid); the checkpoint is {}/checkpoint.bin: resume with the same scene and --resume {}", dir.display(), dir.display())]
    Interrupted {
        /// The run directory that holds the checkpoint.
        dir: std::path::PathBuf,
        /// Sliding steps done.
        steps: usize,
        /// Distance slid, µm.
        slid_um: f64,
    },
    /// A sweep was interrupted; exit code 130.
    #[error("the sweep was interrupted with {unfinished} scenes unfinished (those that were sliding kept a checkpoint); run the same sweep again to continue them")]
    SweepInterrupted {
        /// Scenes not started or stopped at a checkpoint.
        unfinished: usize,
    },
    /// The computation failed.
    #[error(transparent)]
    Fe(#[from] fe_core::FeError),
}

impl From<material::MaterialError> for AppError {
    fn from(e: material::MaterialError) -> Self {
        AppError::Invalid(format!("material: {e}"))
    }
}
impl From<surface::SurfaceError> for AppError {
    fn from(e: surface::SurfaceError) -> Self {
        AppError::Invalid(format!("surface: {e}"))
    }
}
impl From<contact::ContactError> for AppError {
    fn from(e: contact::ContactError) -> Self {
        AppError::Invalid(format!("contact: {e}"))
    }
}
