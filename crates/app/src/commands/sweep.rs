//! `hysfric sweep`.

use crate::cli::SweepArgs;
use crate::error::AppError;
use crate::sweep::{collect_scenes, sweep as run_sweep};

/// Runs the scenes in parallel (`--jobs`, default the number of cores) and prints the table.
pub fn sweep(args: SweepArgs) -> Result<(), AppError> {
    let files = collect_scenes(&args.inputs)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let table = run_sweep(&files, &args.out, jobs, &args.overrides)?;
    print!("{table}");
    println!(
        "written   {}/table.md, {}/table.csv",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}
