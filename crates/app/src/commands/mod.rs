//! One function per subcommand, each taking its parsed arguments ([`crate::cli`]) and
//! printing what the command reports; errors go back to `main`, which prints them.

mod bench;
mod check;
mod curves;
mod example;
mod fit;
mod passes;
mod run;
mod spectral;
mod steady_curve;
mod sweep;

use std::path::{Path, PathBuf};

pub use bench::bench;
pub use check::check;
pub use curves::curves;
pub use example::example;
pub use fit::fit;
pub use passes::PASS_PARTS;
pub use run::run;
pub use spectral::spectral;
pub use sweep::sweep;

use crate::cli::Command;
use crate::error::AppError;
use crate::scene::Scene;

/// Runs the subcommand.
pub fn dispatch(command: Command) -> Result<(), AppError> {
    match command {
        Command::Run(a) => run(a),
        Command::Check(a) => check(a),
        Command::Curves(a) => curves(a),
        Command::Fit(a) => fit(a),
        Command::Spectral(a) => spectral(a),
        Command::Sweep(a) => sweep(a),
        Command::Bench(a) => bench(a),
        Command::SteadyCurve(a) => steady_curve::steady_curve(a),
        Command::Example(a) => example(a),
    }
}

/// The scene file with `--set` overrides, or without a file the built-in default scene.
fn load(scene: Option<&Path>, overrides: &[String]) -> Result<Scene, AppError> {
    match scene {
        Some(path) => Scene::load(path, overrides),
        None => Scene::default_scene(overrides),
    }
}

/// Parallel jobs: `requested`, else the number of cores.
fn jobs(requested: Option<u64>) -> usize {
    requested.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    )
}

/// The file stem of `path` as text, or `fallback`.
fn stem(path: Option<&Path>, fallback: &str) -> String {
    path.and_then(|p| p.file_stem())
        .map_or(fallback.into(), |n| n.to_string_lossy().to_string())
}

/// `out`, or `out/<name>` by default.
fn out_dir(out: Option<PathBuf>, name: &str) -> PathBuf {
    out.unwrap_or_else(|| PathBuf::from("out").join(name))
}
