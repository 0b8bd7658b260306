//! Studies: many scenes run as one sweep, on this machine ([`local`], rayon) or as a SLURM
//! job array ([`slurm`]), sharing one layout of the study directory `DIR`:
//!
//! - `DIR/manifest.json` ([`manifest`]): each task's source scene, its resolved scene file,
//!   its output directory and its resolved-scene hash;
//! - `DIR/scenes/NNNN.ron`: the resolved scenes, every `--set` applied and every file inlined,
//!   so a task on another node runs exactly what the manifest names;
//! - `DIR/<name>/summary.json` and the run's other files, one directory per task;
//! - `DIR/table.md`, `DIR/table.csv` ([`collect`]): the study table, built from whatever
//!   has finished, the same for both paths.
//!
//! A task whose directory holds a complete summary with the same hash is done and is never
//! run again; a summary of another hash is never reused.

pub mod collect;
pub mod local;
pub mod manifest;
pub mod points;
pub mod slurm;
