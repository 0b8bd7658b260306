//! `hysfric spectral`.

use std::time::Instant;

use crate::cli::SpectralArgs;
use crate::error::AppError;
use crate::scene::Scene;
use crate::spectral_cmd::{master_curves, parse_speeds, SpectralSummary};

/// Friction master curves µ(v, T) of a scene with the spectral estimator; prints the largest
/// µ of each temperature.
pub fn spectral(args: SpectralArgs) -> Result<(), AppError> {
    let scene = Scene::load(&args.scene, &args.overrides)?;
    let name = super::stem(Some(&args.scene), "scene");
    let dir = super::out_dir(args.out, &format!("{name}_spectral"));
    let speeds = parse_speeds(&args.speeds, args.count)?;
    let t = Instant::now();
    let all = master_curves(&scene, args.points, &speeds, &args.temperatures.temps, &dir)?;
    for temp in &args.temperatures.temps {
        let best = all
            .iter()
            .filter(|r| r.temperature_c == *temp)
            .fold(None::<&SpectralSummary>, |b, r| match b {
                Some(b) if b.mu_spectral >= r.mu_spectral => Some(b),
                _ => Some(r),
            });
        if let Some(b) = best {
            println!("{temp:>7} °C: µ max {:.4e} at {:.3e} mm/s", b.mu_spectral, b.speed_mm_s);
        }
    }
    println!(
        "{} solves of {} points in {:.2} s; written {}/mu_curves.csv, mu_curves.svg",
        all.len(),
        args.points,
        t.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}
