//! `hysfric sweep`.

use crate::cli::SweepArgs;
use crate::error::AppError;
use crate::sweep::{collect_scenes, sweep as run_sweep};

/// Runs the scenes in parallel (`--jobs`, default the number of cores) and prints the table;
/// fails (exit code 2) when any scene failed, after the others have finished and the table
/// is written.
pub fn sweep(args: SweepArgs) -> Result<(), AppError> {
    let files = collect_scenes(&args.inputs)?;
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let outcome = run_sweep(&files, &args.out, jobs, &args.overrides)?;
    print!("{}", outcome.table);
    println!(
        "written   {}/table.md, {}/table.csv",
        args.out.display(),
        args.out.display()
    );
    if outcome.failed.is_empty() {
        return Ok(());
    }
    Err(AppError::Failed(format!(
        "{} of {} scenes failed ({}); the table says why; rerunning the sweep runs only the scenes without a summary",
        outcome.failed.len(),
        files.len(),
        outcome.failed.join(", ")
    )))
}
