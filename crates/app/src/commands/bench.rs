//! `hysfric bench`.

use std::time::Instant;

use crate::cli::BenchArgs;
use crate::error::AppError;
use crate::simulation::Simulation;

/// Runs a scene (finite element) `--repeat` times and prints the median wall time and the
/// last run's split.
pub fn bench(args: BenchArgs) -> Result<(), AppError> {
    if args.ladder {
        return ladder(&args);
    }
    if args.passes {
        return super::passes::passes(&args);
    }
    let scene = super::load(args.scene.as_deref(), &args.overrides)?;
    let mut walls = Vec::new();
    let mut last = None;
    for _ in 0..args.repeat {
        let t = Instant::now();
        let r = Simulation::new(scene.clone())?.run()?;
        walls.push(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    walls.sort_by(f64::total_cmp);
    if let Some(r) = last {
        let t = r.summary.timings;
        println!(
            "{} runs: median {:.4} s, min {:.4} s, max {:.4} s; {} DOFs, {} Newton iterations; last run: mesh {:.4}, assembly {:.4}, factorisation {:.4}, solve {:.4} s",
            walls.len(),
            walls[walls.len() / 2],
            walls[0],
            walls[walls.len() - 1],
            r.summary.dofs,
            r.summary.newton_iterations,
            t.mesh_s,
            t.assembly_s,
            t.factorisation_s,
            t.solve_s
        );
    }
    Ok(())
}

/// `hysfric bench --ladder`: writes the rung scenes, runs them as one local sweep and writes
/// the ladder's table and plot (`crate::ladder`).
fn ladder(args: &BenchArgs) -> Result<(), AppError> {
    use crate::ladder;
    let cells = match &args.scene {
        None => ladder::builtin_cells()
            .into_iter()
            .map(|mut c| {
                c.base.extend(args.overrides.iter().cloned());
                c
            })
            .collect(),
        Some(path) => vec![ladder::Cell {
            name: super::stem(Some(path), "scene"),
            file: Some(path.clone()),
            base: args.overrides.clone(),
        }],
    };
    let rungs = ladder::write_rung_scenes(&cells, &args.out)?;
    let files: Vec<std::path::PathBuf> = rungs.iter().map(|(f, _, _)| f.clone()).collect();
    let jobs = super::jobs(args.jobs);
    crate::progress::set_mode(crate::progress::Mode::Off);
    let outcome = crate::study::local::sweep_points(&files, &args.out, jobs, &[], false, None)?;
    let results: Vec<ladder::RungResult> = rungs
        .iter()
        .filter_map(|(file, cell, rung)| {
            let stem = file.file_stem()?.to_string_lossy().into_owned();
            ladder::read_result(&args.out.join(stem), cell, rung)
        })
        .collect();
    let mut command = String::from("hysfric bench --ladder");
    if let Some(s) = &args.scene {
        command.push_str(&format!(" {}", s.display()));
    }
    for o in &args.overrides {
        command.push_str(&format!(" --set '{o}'"));
    }
    command.push_str(&format!(" --out {}", args.out.display()));
    let md = ladder::markdown(&results, &command);
    crate::output::write_atomic(&args.out.join("ladder.md"), &md)?;
    crate::output::write_atomic(&args.out.join("ladder.csv"), &ladder::csv(&results))?;
    crate::output::write_atomic(
        &args.out.join("ladder.svg"),
        &crate::plots::render(&ladder::pareto(&results)),
    )?;
    print!("{md}");
    println!(
        "written   {0}/ladder.md, {0}/ladder.csv, {0}/ladder.svg ({1} of {2} rungs done)",
        args.out.display(),
        results.len(),
        rungs.len()
    );
    outcome.finished()?;
    if results.len() < rungs.len() {
        return Err(AppError::Invalid(format!(
            "{} of {} rungs failed; see {}/table.md",
            rungs.len() - results.len(),
            rungs.len(),
            args.out.display()
        )));
    }
    Ok(())
}
