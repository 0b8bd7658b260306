//! `hysfric bench`.

use std::time::Instant;

use crate::cli::BenchArgs;
use crate::error::AppError;
use crate::simulation::Simulation;

/// Runs a scene (finite element) `--repeat` times and prints the median wall time and the
/// last run's split.
pub fn bench(args: BenchArgs) -> Result<(), AppError> {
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
