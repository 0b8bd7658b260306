//! `hysfric run`.

use crate::cli::RunArgs;
use crate::dispatch::run_scene;
use crate::error::AppError;

/// Runs a scene (or the default scene) with its estimator, writes the results into
/// `--out` (default `out/<scene name>`) and prints the summary.
pub fn run(args: RunArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    let dir = super::out_dir(args.out, &super::stem(args.scene.as_deref(), "default"));
    let outcome = run_scene(scene, &dir)?;
    print!("{}", outcome.report(&dir));
    Ok(())
}
