//! `hysfric sweep`: a study run here, written as a SLURM job array, or collected.

use std::path::Path;

use crate::cli::SweepArgs;
use crate::error::AppError;
use crate::steady_curve::Axis;
use crate::study::collect::{collect, Collection};
use crate::study::local::{collect_scenes, sweep_points, Action};
use crate::study::manifest::Manifest;
use crate::study::slurm::{self, SlurmOptions};

/// Runs the study (`--jobs` in parallel, default the number of cores), or writes it as a
/// job array (`--slurm`), or collects one (`--collect`); prints the table. Fails (exit
/// code 2) when any scene failed, after the others have finished and the table is written.
pub fn sweep(args: SweepArgs) -> Result<(), AppError> {
    if let Some(dir) = &args.collect {
        return collect_study(dir, args.resubmit);
    }
    let files = collect_scenes(&args.inputs)?;
    if let Some(dir) = &args.slurm {
        return generate(&args, &files, dir);
    }
    let jobs = super::jobs(args.jobs);
    // Scenes run side by side: their bars or lines would interleave unnamed; the sweep logs
    // its tasks instead (-v).
    crate::progress::set_mode(crate::progress::Mode::Off);
    let outcome = sweep_points(
        &files,
        &args.out,
        jobs,
        &args.overrides,
        args.retry_failed,
        points(&args),
    )?;
    print!("{}", outcome.collection.table);
    outcome.finished()?;
    println!(
        "scenes    {} ran, {} already done, {} do not resolve, {} failed before and left so{}",
        outcome.count(Action::Ran),
        outcome.count(Action::AlreadyDone),
        outcome.count(Action::Unresolvable),
        outcome.count(Action::FailedBefore),
        if outcome.count(Action::FailedBefore) > 0 {
            " (rerun them with --retry-failed)"
        } else {
            ""
        }
    );
    println!(
        "written   {0}/table.md, {0}/table.csv, {0}/manifest.json",
        args.out.display()
    );
    verdict(
        &outcome.collection,
        "rerunning the sweep with --retry-failed reruns only the failed scenes",
    )
}

/// The sweep's points: `--temperatures` or `--speeds`, if given.
fn points(args: &SweepArgs) -> Option<(Axis, &[f64])> {
    if !args.temperatures.is_empty() {
        Some((Axis::Temperature, &args.temperatures))
    } else if !args.speeds.is_empty() {
        Some((Axis::Speed, &args.speeds))
    } else {
        None
    }
}

fn generate(args: &SweepArgs, files: &[std::path::PathBuf], dir: &Path) -> Result<(), AppError> {
    let hysfric = match &args.hysfric {
        Some(p) => std::path::absolute(p).map_err(|source| AppError::Io {
            path: p.clone(),
            source,
        })?,
        None => std::env::current_exe().map_err(|source| AppError::Io {
            path: "hysfric".into(),
            source,
        })?,
    };
    let options = SlurmOptions {
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        mem: args.mem.clone(),
        array_limit: args.array_limit,
        hysfric,
    };
    let (manifest, script) = slurm::generate_points(files, &args.overrides, points(args), dir, &options)?;
    println!(
        "written   {} ({} tasks) and {}",
        script.display(),
        manifest.tasks.len(),
        script.with_file_name("manifest.json").display()
    );
    let dir = script.parent().unwrap_or(dir);
    if args.submit {
        let id = slurm::submit(dir, None)?;
        println!("submitted job {id}; watch it with: squeue -r -j {id}");
    } else {
        println!("submit    sbatch {}   (or add --submit)", script.display());
    }
    println!("collect   hysfric sweep --collect {}", dir.display());
    Ok(())
}

fn collect_study(dir: &Path, resubmit: bool) -> Result<(), AppError> {
    let manifest = Manifest::load(dir)?;
    let c = collect(&manifest, dir)?;
    print!("{}", c.table);
    for (i, name, why) in &c.failed {
        println!("failed    {i:>4} {name}: {why}");
    }
    let queued = slurm::queued(dir);
    let (waiting, lost): (Vec<_>, Vec<_>) = c
        .missing
        .iter()
        .partition(|(i, _)| queued.as_ref().is_some_and(|q| q.contains(i)));
    let list = |v: &[&(usize, String)]| v.iter().map(|(_, n)| n.as_str()).collect::<Vec<_>>().join(", ");
    if !waiting.is_empty() {
        println!(
            "queued    {} still queued or running: {}",
            waiting.len(),
            list(&waiting)
        );
    }
    if !lost.is_empty() {
        let state = if queued.is_some() {
            "no longer queued (lost: killed, timed out or deleted)"
        } else {
            "without a result"
        };
        println!("missing   {} {state}: {}", lost.len(), list(&lost));
    }
    if resubmit {
        if queued.is_none() && dir.join(slurm::JOBS).exists() {
            return Err(AppError::Failed(
                "squeue did not answer, so tasks still running cannot be told from lost ones; nothing resubmitted \
                 (run --resubmit where squeue works)"
                    .into(),
            ));
        }
        let running = |i: &usize| queued.as_ref().is_some_and(|q| q.contains(i));
        let mut again: Vec<usize> = lost.iter().map(|(i, _)| *i).collect();
        // Failed tasks are rerun, except scenes that do not resolve (rerunning cannot help)
        // and tasks SLURM still runs (a retried one whose old summary says failed).
        again.extend(
            c.failed
                .iter()
                .filter(|(i, _, _)| manifest.tasks[*i].error.is_none() && !running(i))
                .map(|(i, _, _)| *i),
        );
        again.sort_unstable();
        if again.is_empty() {
            println!("resubmit  nothing to resubmit");
        } else {
            let id = slurm::submit(dir, Some(&again))?;
            println!(
                "submitted job {id} for {} tasks; watch it with: squeue -r -j {id}",
                again.len()
            );
        }
    }
    println!("written   {0}/table.md, {0}/table.csv", dir.display());
    verdict(
        &c,
        "hysfric sweep --collect DIR --resubmit submits only the failed and missing tasks",
    )
}

/// Ok when every task is done, else the count of failed and missing tasks and what to do.
fn verdict(c: &Collection, hint: &str) -> Result<(), AppError> {
    if c.is_complete() {
        return Ok(());
    }
    let names = |v: Vec<&String>| v.into_iter().map(String::as_str).collect::<Vec<_>>().join(", ");
    let failed = names(c.failed.iter().map(|(_, n, _)| n).collect());
    let missing = names(c.missing.iter().map(|(_, n)| n).collect());
    let total = c.tasks;
    let mut parts = Vec::new();
    if !c.failed.is_empty() {
        parts.push(format!("{} of {total} scenes failed ({failed})", c.failed.len()));
    }
    if !c.missing.is_empty() {
        parts.push(format!("{} of {total} have no result yet ({missing})", c.missing.len()));
    }
    Err(AppError::Failed(format!(
        "{}; the table says why; {hint}",
        parts.join(", ")
    )))
}
