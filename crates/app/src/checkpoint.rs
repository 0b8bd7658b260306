//! `checkpoint.bin`: the state of an interrupted transient run, from which
//! `hysfric run SCENE --resume DIR` continues to the same summary, bit for bit (timings
//! aside), as the uninterrupted run.
//!
//! It is written at a sliding step boundary: every `output.checkpoint_every` steps, and when
//! the run is interrupted. It holds the whole state: the cell state (the fields, the branch
//! history, the contact multipliers and stick points), the increment controller, the
//! predictor's memory and the sample history so far, with the indentation's report. The file
//! is a magic line, a format version and the postcard encoding (f64 as its 8 bytes, so
//! nothing is rounded); it is written to a temporary file and renamed, so a kill leaves the
//! previous checkpoint whole. It carries the resolved-scene hash and is refused for another
//! scene. A complete run removes it.

use std::path::{Path, PathBuf};

use fe_core::indentation::IndentationReport;
use fe_core::sliding::SlideCheckpoint;
use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::output::HYSFRIC_VERSION;

/// The file's name in the run directory.
pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8] = b"hysfric checkpoint\n";
/// The checkpoint format; another is refused (with what to do).
pub const FORMAT: u32 = 1;

/// An interrupted transient run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunCheckpoint {
    /// The resolved-scene hash of the run.
    pub scene_hash: String,
    /// The hysfric version that wrote it.
    pub hysfric_version: String,
    /// Wall-clock seconds the run had taken.
    pub elapsed_s: f64,
    /// The indentation's report.
    pub indentation: IndentationReport,
    /// The slide at its last step boundary.
    pub slide: SlideCheckpoint,
}

/// `dir/checkpoint.bin`.
pub fn path(dir: &Path) -> PathBuf {
    dir.join(FILE)
}

impl RunCheckpoint {
    /// Writes it to `dir/checkpoint.bin` atomically (`dir` created).
    pub fn write(&self, dir: &Path) -> Result<(), AppError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| AppError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let body =
            postcard::to_stdvec(self).map_err(|e| AppError::Invalid(format!("cannot encode the checkpoint: {e}")))?;
        let mut bytes = Vec::with_capacity(MAGIC.len() + 4 + body.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FORMAT.to_le_bytes());
        bytes.extend_from_slice(&body);
        let (file, tmp) = (path(dir), dir.join("checkpoint.partial"));
        std::fs::write(&tmp, &bytes).map_err(io(&tmp))?;
        std::fs::rename(&tmp, &file).map_err(io(&file))
    }

    /// Reads `dir/checkpoint.bin` of the scene with hash `scene_hash`.
    pub fn read(dir: &Path, scene_hash: &str) -> Result<Self, AppError> {
        let file = path(dir);
        let bytes = std::fs::read(&file).map_err(|source| AppError::Io {
            path: file.clone(),
            source,
        })?;
        let bad = |why: String| AppError::Failed(format!("{}: {why}", file.display()));
        let body = bytes
            .strip_prefix(MAGIC)
            .ok_or_else(|| bad("not a hysfric checkpoint".into()))?;
        let (version, body) = body.split_at_checked(4).ok_or_else(|| bad("truncated".into()))?;
        let version = u32::from_le_bytes([version[0], version[1], version[2], version[3]]);
        if version != FORMAT {
            return Err(bad(format!(
                "checkpoint format {version}, this hysfric {HYSFRIC_VERSION} reads format {FORMAT}; run the scene again without --resume"
            )));
        }
        let checkpoint: Self =
            postcard::from_bytes(body).map_err(|e| bad(format!("damaged ({e}); run without --resume")))?;
        if checkpoint.scene_hash != scene_hash {
            return Err(bad(format!(
                "it is a checkpoint of another scene (hash {}…, this scene's {}…): give the scene it was made from \
                 (with the same --set), or run without --resume to start afresh",
                &checkpoint.scene_hash[..checkpoint.scene_hash.len().min(12)],
                &scene_hash[..scene_hash.len().min(12)]
            )));
        }
        Ok(checkpoint)
    }
}
