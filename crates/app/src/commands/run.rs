//! `hysfric run`.

use crate::cli::RunArgs;
use crate::dispatch::{is_done, run_scene};
use crate::error::AppError;

/// Runs a scene (or the default scene) with its estimator, writes the results into
/// `--out` (default `out/<scene name>`) and prints the summary; with `--skip-done`, does
/// nothing when `--out` already holds a complete run of this very scene; with `--resume
/// DIR`, continues the interrupted run in DIR.
pub fn run(args: RunArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    let resume = args.resume.is_some();
    let dir = match args.resume {
        Some(dir) => dir,
        None => super::out_dir(args.out, &super::stem(args.scene.as_deref(), "default")),
    };
    if args.skip_done {
        let hash = scene.hash()?;
        if is_done(&dir, &hash) {
            println!(
                "done      {} already holds a complete run of this scene (hash {}); nothing to do",
                dir.display(),
                &hash[..12]
            );
            return Ok(());
        }
    }
    match run_scene(scene, &dir, resume) {
        Ok(outcome) => {
            print!("{}", outcome.report(&dir));
            Ok(())
        }
        Err(e @ AppError::Interrupted { .. }) => {
            let mut again = vec!["hysfric run".to_string()];
            again.extend(args.scene.iter().map(|p| p.display().to_string()));
            again.extend(args.overrides.iter().map(|o| format!("--set '{o}'")));
            again.push(format!("--resume {}", dir.display()));
            eprintln!("resume    {}", again.join(" "));
            Err(e)
        }
        Err(e) => Err(e),
    }
}
