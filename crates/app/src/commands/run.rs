//! `hysfric run`.

use crate::cli::RunArgs;
use crate::dispatch::{is_done, run_scene, Resume};
use crate::error::AppError;
use crate::study::slurm::sh_quote;

/// Runs a scene (or the default scene) with its estimator, writes the results into
/// `--out` (default `out/<scene name>`) and prints the summary; with `--skip-done`, does
/// nothing when `--out` already holds a complete run of this very scene; with `--resume
/// DIR`, continues the interrupted run in DIR.
pub fn run(args: RunArgs) -> Result<(), AppError> {
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    let resume = match (&args.resume, args.resume_if_found) {
        (Some(_), _) => Resume::Required,
        (None, true) => Resume::IfFound,
        (None, false) => Resume::No,
    };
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
            again.extend(args.scene.iter().map(|p| sh_quote(&p.display().to_string())));
            again.extend(args.overrides.iter().map(|o| format!("--set {}", sh_quote(o))));
            again.push(format!("--resume {}", sh_quote(&dir.display().to_string())));
            eprintln!("resume    {}", again.join(" "));
            Err(e)
        }
        Err(e) => Err(e),
    }
}
