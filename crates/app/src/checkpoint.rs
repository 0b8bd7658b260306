//! `checkpoint.bin`: the state of an interrupted transient run, from which
//! `hysfric run SCENE --resume DIR` continues to the same summary, bit for bit (timings
//! aside), as the uninterrupted run.
//!
//! It is written at a sliding step boundary: every `output.checkpoint_every` steps, and when
//! the run is interrupted. It holds the whole state: the cell state (the fields, the branch
//! history, the contact multipliers and stick points), the increment controller, the
//! predictor's memory and the sample history so far, with the indentation's report.
//!
//! The file is a magic line, a format version, the resolved-scene hash (64 hex digits, so
//! that a checkpoint is matched to its scene without decoding it) and the postcard encoding
//! (f64 as its 8 bytes, so nothing is rounded). It is streamed to a temporary file, synced
//! and renamed, so a kill or a crash leaves the previous checkpoint whole. A checkpoint of
//! another scene is refused by `--resume` and set aside by `--resume-if-found`. A complete
//! run removes it once its results are written.

use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use fe_core::indentation::IndentationReport;
use fe_core::sliding::{Boundary, SlideCheckpoint, SlideMonitor, SlidingReport};
use serde::{Deserialize, Serialize};

use crate::error::AppError;
pub use crate::output::fields::FieldBins;
use crate::output::HYSFRIC_VERSION;

/// The file's name in the run directory.
pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8] = b"hysfric checkpoint\n";
const HASH_LEN: usize = 64;
/// The checkpoint format; another is refused (with what to do).
pub const FORMAT: u32 = 6;

/// An interrupted transient run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunCheckpoint {
    /// The hysfric version that wrote it.
    pub hysfric_version: String,
    /// Wall-clock seconds the run had taken.
    pub elapsed_s: f64,
    /// The indentation's report.
    pub indentation: IndentationReport,
    /// The slide at its last step boundary.
    pub slide: SlideCheckpoint,
    /// The ParaView series' per-period dissipation record (none without field output).
    pub fields: Option<FieldBins>,
}

/// [`RunCheckpoint`] as written: borrowed, so that writing copies nothing (the same fields in
/// the same order, so postcard reads it back as a `RunCheckpoint`).
#[derive(Serialize)]
struct RunCheckpointRef<'a> {
    hysfric_version: &'a str,
    elapsed_s: f64,
    indentation: &'a IndentationReport,
    slide: &'a SlideCheckpoint,
    fields: Option<&'a FieldBins>,
}

/// `dir/checkpoint.bin`.
pub fn path(dir: &Path) -> PathBuf {
    dir.join(FILE)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> AppError + '_ {
    move |source| AppError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes a checkpoint of the scene with hash `scene_hash` into `dir` (created).
fn write(dir: &Path, scene_hash: &str, c: &RunCheckpointRef) -> Result<(), AppError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let (file, tmp) = (path(dir), dir.join("checkpoint.partial"));
    let out = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    let mut w = BufWriter::new(out);
    w.write_all(MAGIC).map_err(io(&tmp))?;
    w.write_all(&FORMAT.to_le_bytes()).map_err(io(&tmp))?;
    w.write_all(scene_hash.as_bytes()).map_err(io(&tmp))?;
    let w = postcard::to_io(c, w).map_err(|e| AppError::Failed(format!("cannot encode the checkpoint: {e}")))?;
    let out = w.into_inner().map_err(|e| AppError::Io {
        path: tmp.clone(),
        source: e.into_error(),
    })?;
    out.sync_all().map_err(io(&tmp))?;
    std::fs::rename(&tmp, &file).map_err(io(&file))
}

/// The scene hash of `dir/checkpoint.bin` and the rest of the file after it, checking the
/// magic line and the format.
fn open(dir: &Path) -> Result<(String, std::io::BufReader<std::fs::File>), AppError> {
    let file = path(dir);
    let bad = |why: String| AppError::Failed(format!("{}: {why}", file.display()));
    let mut r = std::io::BufReader::new(std::fs::File::open(&file).map_err(io(&file))?);
    let mut head = vec![0u8; MAGIC.len() + 4 + HASH_LEN];
    r.read_exact(&mut head)
        .map_err(|_| bad("not a hysfric checkpoint (too short)".into()))?;
    if &head[..MAGIC.len()] != MAGIC {
        return Err(bad("not a hysfric checkpoint".into()));
    }
    let v = &head[MAGIC.len()..MAGIC.len() + 4];
    let version = u32::from_le_bytes([v[0], v[1], v[2], v[3]]);
    if version != FORMAT {
        return Err(bad(format!(
            "checkpoint format {version}, this hysfric {HYSFRIC_VERSION} reads format {FORMAT}; run the scene again without --resume"
        )));
    }
    let hash = String::from_utf8(head[MAGIC.len() + 4..].to_vec()).map_err(|_| bad("damaged header".into()))?;
    Ok((hash, r))
}

/// Whether `dir` holds a readable checkpoint header of the scene with hash `scene_hash`.
pub fn matches(dir: &Path, scene_hash: &str) -> bool {
    path(dir).exists() && open(dir).is_ok_and(|(hash, _)| hash == scene_hash)
}

impl RunCheckpoint {
    /// Reads `dir/checkpoint.bin` of the scene with hash `scene_hash`.
    pub fn read(dir: &Path, scene_hash: &str) -> Result<Self, AppError> {
        let (hash, mut rest) = open(dir)?;
        let file = path(dir);
        if hash != scene_hash {
            let short = |h: &str| h.get(..12).unwrap_or(h).to_string();
            return Err(AppError::Failed(format!(
                "{}: it is a checkpoint of another scene (hash {}…, this scene's {}…): give the scene it was made from \
                 (with the same --set), or run without --resume to start afresh",
                file.display(),
                short(&hash),
                short(scene_hash)
            )));
        }
        let mut body = Vec::new();
        rest.read_to_end(&mut body).map_err(io(&file))?;
        let c: Self = postcard::from_bytes(&body)
            .map_err(|e| AppError::Failed(format!("{}: damaged ({e}); run without --resume", file.display())))?;
        if c.hysfric_version != HYSFRIC_VERSION {
            tracing::warn!(
                "{} was written by hysfric {}, this is {HYSFRIC_VERSION}: the resumed run continues with this version's code",
                file.display(),
                c.hysfric_version
            );
        }
        Ok(c)
    }
}

/// How a transient run keeps checkpoints and whether it resumes one.
#[derive(Debug, Clone)]
pub struct Checkpointing {
    /// The run directory (`checkpoint.bin` goes there).
    pub dir: PathBuf,
    /// A checkpoint every this many sliding steps (0: only when interrupted).
    pub every: usize,
    /// The resolved-scene hash the checkpoints carry.
    pub scene_hash: String,
    /// The checkpoint to resume.
    pub resume: Option<RunCheckpoint>,
}

/// Writes the checkpoints of a slide: periodic ones (a failed write is warned about and the
/// run goes on), and one on an interrupt, after which the slide stops (a failed write then
/// ends the run, as nothing would be kept).
pub(crate) struct Keeper<'a> {
    pub(crate) keep: &'a Checkpointing,
    pub(crate) indentation: &'a IndentationReport,
    /// When the run (this process's part of it) started.
    pub(crate) started: Instant,
    /// Wall-clock seconds of the run before it was resumed, s.
    pub(crate) prior_s: f64,
    /// Whether the boundary asked for is the interrupt's last.
    pub(crate) stopping: bool,
    /// The record up to the last converged step of a slide that failed.
    pub(crate) partial: Option<SlidingReport>,
    /// The field series' record at the boundary being checkpointed.
    pub(crate) fields: Option<FieldBins>,
}

impl SlideMonitor for Keeper<'_> {
    fn boundary(&mut self, steps: usize) -> Boundary {
        if crate::interrupt::requested() {
            self.stopping = true;
            Boundary::Stop
        } else if self.keep.every > 0 && steps.is_multiple_of(self.keep.every) {
            Boundary::Checkpoint
        } else {
            Boundary::Continue
        }
    }

    fn checkpoint(&mut self, slide: &SlideCheckpoint) -> Result<(), fe_core::FeError> {
        let c = RunCheckpointRef {
            hysfric_version: HYSFRIC_VERSION,
            elapsed_s: self.prior_s + self.started.elapsed().as_secs_f64(),
            indentation: self.indentation,
            slide,
            fields: self.fields.as_ref(),
        };
        match write(&self.keep.dir, &self.keep.scene_hash, &c) {
            Ok(()) => {
                tracing::info!(
                    steps = slide.report.steps,
                    slid_um = slide.slid_um(),
                    "checkpoint written"
                );
                Ok(())
            }
            Err(e) if self.stopping => Err(fe_core::FeError::Invalid(format!("the interrupt's checkpoint: {e}"))),
            Err(e) => {
                tracing::warn!("checkpoint not written ({e}); the run goes on, with nothing new to resume from");
                Ok(())
            }
        }
    }

    fn failed(&mut self, report: &SlidingReport) {
        self.partial = Some(report.clone());
    }
}
