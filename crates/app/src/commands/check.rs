//! `hysfric check`.

use crate::cli::CheckArgs;
use crate::dispatch::describe_model;
use crate::error::AppError;

/// Validates a scene (or the default scene) and prints the model it would build.
pub fn check(args: CheckArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    print!("{}", describe_model(&scene)?);
    Ok(())
}
