//! `hysfric steady-curve`.

use crate::cli::SteadyCurveArgs;
use crate::error::AppError;
use crate::scene::Scene;
use crate::steady_curve::{self as curve, Axis};

/// µ(v) or µ(T) by continuation; prints one line per point.
pub fn steady_curve(args: SteadyCurveArgs) -> Result<(), AppError> {
    let scene = Scene::load(&args.scene, &args.overrides)?;
    let name = super::stem(Some(&args.scene), "scene");
    let dir = super::out_dir(args.out, &format!("{name}_steady_curve"));
    let (axis, values, unit) = if args.temperatures.is_empty() {
        (Axis::Speed, &args.speeds, "mm/s")
    } else {
        (Axis::Temperature, &args.temperatures, "°C")
    };
    let t = std::time::Instant::now();
    let points = curve::steady_curve(&scene, axis, values, !args.cold)?;
    for p in &points {
        println!(
            "{:>10} {unit}: µ_force {:.6}, µ_energy {:.6}, contact fraction {:.4}, {} Newton / {} GMRES iterations{}, {:.1} s",
            p.value,
            p.mu_force,
            p.mu_energy,
            p.contact_fraction,
            p.iterations,
            p.linear_iterations,
            if p.continued { " (continued)" } else { "" },
            p.wall_s
        );
    }
    curve::write_curve(&dir, axis, &points)?;
    println!(
        "{} points in {:.1} s; written {}/steady_curve.csv",
        points.len(),
        t.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}
