//! `hysfric check`.

use crate::cli::CheckArgs;
use crate::dispatch::describe_model;
use crate::error::AppError;

/// Validates a scene (or the default scene) and prints the model it would build.
pub fn check(args: CheckArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    print!("{}", describe_model(&scene)?);
    if args.tangent {
        if matches!(scene.estimator, crate::scene::EstimatorSpec::Spectral { .. }) {
            return Err(AppError::Invalid(
                "--tangent checks the finite-element tangent; this scene uses the spectral estimator".into(),
            ));
        }
        let (text, ok) = crate::tangent_cmd::report(&crate::Simulation::new(scene)?.tangent_check()?);
        print!("{text}");
        if !ok {
            return Err(AppError::Failed(
                "the assembled tangent does not match its finite differences".into(),
            ));
        }
    }
    Ok(())
}
