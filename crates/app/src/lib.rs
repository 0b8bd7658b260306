//! # hysfric (app) — the one place that wires a scene into concrete adapters
//!
//! `Scene` (RON, [`scene`]; `--set` patches through [`overrides`]) → [`wiring`] (material,
//! contact law, surface, solver adapters and the solver settings) → [`simulation::Simulation`]
//! (mesh, indentation, sliding) → [`output`] (the summary types, `summary.json`,
//! `contact_pressure.csv`). [`dispatch`] chooses the estimator (finite element or spectral) of a
//! scene; the command line is [`cli`] (parsing) and [`commands`] (one function per subcommand).
//! Unit conversions happen here and only here: scenes are in µm, MPa, mm/s, °C; the core works
//! in µm–MPa–s.

pub mod checkpoint;
pub mod cli;
pub mod commands;
pub mod curves;
pub mod dispatch;
pub mod error;
pub mod fit_cmd;
pub mod interrupt;
pub mod ladder;
pub mod output;
pub mod overrides;
pub mod plots;
pub mod preset;
pub mod progress;
pub mod resolution;
pub mod resolved;
pub mod scene;
pub mod simulation;
pub mod spectral_cmd;
pub mod steady_curve;
pub mod study;
pub mod tangent_cmd;
pub mod wiring;

pub use error::AppError;
pub use output::{RunResult, RunSummary, SlidingSummary};
pub use scene::Scene;
pub use simulation::Simulation;
